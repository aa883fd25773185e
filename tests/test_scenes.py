"""Hand-built scenes with exact answers for the deposition rule.

The rule is stated in docs/method.md ("The deposition rule").
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack import deposit_sequence
from porepack.measure.invariants import check_packing
from porepack.packing import FLOOR, NONE, WALL


def drop(x, r, tie=None, *, width=40.0, height=1e9, boundary="periodic"):
    p = deposit_sequence(
        np.asarray(x, float), np.asarray(r, float), tie, width=width, height=height,
        boundary=boundary,
    )  # fmt: skip
    assert check_packing(p).ok(), check_packing(p)
    return p


def test_disk_on_the_floor():
    p = drop([5.0], [1.0])
    assert (p.x[0], p.y[0]) == (5.0, 1.0)
    assert p.support.tolist() == [[FLOOR, NONE]]
    assert p.stop == "stream_end"


def test_equal_disk_dropped_off_centre_rolls_to_the_floor_beside_it():
    p = drop([10.0, 10.5], [1.0, 1.0])
    # it rolls over the top of disk 0 and reaches the floor exactly at the equator
    assert p.x[1] == pytest.approx(12.0, abs=1e-12)
    assert p.y[1] == 1.0
    assert p.support[1].tolist() == [FLOOR, NONE]


def test_rolls_left_when_dropped_left_of_centre():
    p = drop([10.0, 9.9], [1.0, 1.0])
    assert p.x[1] == pytest.approx(8.0, abs=1e-12)


def test_disk_between_two_floor_disks_rests_at_the_two_support_position():
    p = drop([10.0, 12.5, 11.2], [1.0, 1.0, 1.0])
    assert p.x[2] == pytest.approx(11.25, abs=1e-12)
    assert p.y[2] == pytest.approx(1.0 + math.sqrt(4.0 - 1.25**2), abs=1e-12)
    assert sorted(p.support[2].tolist()) == [0, 1]


def test_unequal_two_support_position_is_the_circle_intersection():
    # floor disks r=2 at x=10 and r=1 at x=13.5; a disk r=1.5 between them
    p = drop([10.0, 13.5, 12.0], [2.0, 1.0, 1.5])
    x, y = p.x[2], p.y[2]
    assert math.hypot(x - 10.0, y - 2.0) == pytest.approx(3.5, abs=1e-12)
    assert math.hypot(x - 13.5, y - 1.0) == pytest.approx(2.5, abs=1e-12)
    assert 10.0 < x < 13.5


def test_disk_rolling_to_the_pivot_equator_falls_again():
    # a small disk rolls over a big floor disk, leaves it at its equator, falls to the floor
    p = drop([10.0, 10.5], [3.0, 1.0])
    assert p.x[1] == pytest.approx(14.0, abs=1e-12)
    assert p.y[1] == 1.0
    assert p.events[1] >= 3  # fall, roll to the equator, fall to the floor


def test_fall_again_lands_on_a_lower_disk_and_rolls_on():
    # a unit disk leaves a big floor disk (r=3 at x=10) at its equator (14, 3), falls onto
    # a small floor disk (r=0.5 at x=15.2) at height 0.5 + sqrt(1.5^2 - 1.2^2) = 1.4, rolls
    # left on it and reaches the floor at x = 15.2 - sqrt(1.5^2 - 0.5^2)
    p = drop([10.0, 15.2, 10.5], [3.0, 0.5, 1.0])
    assert p.x[2] == pytest.approx(15.2 - math.sqrt(2.0), abs=1e-12)
    assert p.y[2] == 1.0
    assert p.events[2] == 4  # fall, roll to the equator, fall, roll to the floor


def test_big_disk_rolling_off_a_small_floor_disk_reaches_the_floor_before_the_equator():
    p = drop([10.0, 10.5], [1.0, 3.0])
    assert p.y[1] == 3.0
    assert p.x[1] == pytest.approx(10.0 + math.sqrt(16.0 - 4.0), abs=1e-12)
    assert p.support[1].tolist() == [FLOOR, NONE]


def test_exactly_on_top_the_tie_break_decides():
    right = drop([10.0, 10.0], [1.0, 1.0], np.array([1, 1]))
    left = drop([10.0, 10.0], [1.0, 1.0], np.array([1, -1]))
    assert right.x[1] == pytest.approx(12.0, abs=1e-12)
    assert left.x[1] == pytest.approx(8.0, abs=1e-12)


def test_a_disk_crossing_x0_lands_against_a_disk_near_the_far_edge():
    p = drop([39.5, 0.3], [1.0, 1.0], width=40.0)
    # disk 1 lands on disk 0 across the seam and rolls to the floor on the far side
    assert p.x[1] == pytest.approx(1.5, abs=1e-12)
    assert p.y[1] == 1.0


def test_two_supports_across_the_seam():
    p = drop([39.5, 1.5, 0.5], [1.0, 1.0, 1.0], width=40.0)
    assert p.x[2] == pytest.approx(0.5, abs=1e-12)
    assert p.y[2] == pytest.approx(1.0 + math.sqrt(3.0), abs=1e-12)
    assert sorted(p.support[2].tolist()) == [0, 1]


def test_seam_scene_equals_the_shifted_scene():
    shifted = drop([19.5, 21.5, 20.5], [1.0, 1.0, 1.0], width=40.0)
    seam = drop([39.5, 1.5, 0.5], [1.0, 1.0, 1.0], width=40.0)
    assert np.allclose(np.mod(seam.x + 20.0, 40.0), shifted.x, atol=1e-12)
    assert np.allclose(seam.y, shifted.y, atol=1e-12)


def test_walls_stop_a_disk_against_the_wall():
    p = drop([2.0, 1.5], [1.0, 1.0], boundary="walls")
    assert p.x[1] == 1.0
    assert p.y[1] == pytest.approx(1.0 + math.sqrt(3.0), abs=1e-12)
    assert p.support[1].tolist() == [0, WALL]


def test_walls_right_side_and_drop_clipped_into_the_strip():
    p = drop([39.99, 39.99], [1.0, 1.0], np.array([1, 1]), boundary="walls")
    # the first disk is dropped touching the right wall, the second lands on top of it and
    # its tie-break pushes it into the wall: it rests there, on disk 0 and the wall
    assert p.x.tolist() == [39.0, 39.0]
    assert p.y[1] == pytest.approx(3.0)
    assert p.support[1].tolist() == [0, WALL]


def test_periodic_has_no_walls():
    p = drop([2.0, 1.5], [1.0, 1.0])
    assert p.x[1] == 0.0  # rolled across x = 0 and wrapped, exactly
    assert p.y[1] == 1.0


def test_between_contact_rests_on_both():
    p = drop([10.0, 13.0, 10.2], [1.0, 1.0, 1.0])
    assert sorted(p.support[2].tolist()) == [0, 1]
    assert p.x[2] == pytest.approx(11.5, abs=1e-12)


def test_contact_beyond_the_new_disk_makes_it_the_pivot():
    # rolling right on disk 0 (r=1 at x=10) the disk touches a small floor disk (r=0.3 at
    # x=11.3) with its centre beyond it (x=11.95 > 11.3), so it rolls on over that disk
    # and reaches the floor at x = 11.3 + sqrt(1.3^2 - 0.7^2)
    p = drop([10.0, 11.3, 10.2], [1.0, 0.3, 1.0])
    assert p.x[2] == pytest.approx(11.3 + math.sqrt(1.69 - 0.49), abs=1e-12)
    assert p.y[2] == 1.0
    assert p.events[2] == 3  # fall, roll on disk 0 to disk 1, roll on disk 1 to the floor


def test_stop_rule_includes_the_first_disk_above_the_target():
    x = np.full(10, 10.0)
    r = np.ones(10)
    tie = np.ones(10, dtype=int)
    p = deposit_sequence(x, r, tie, width=40.0, height=2.5)
    # disk 0 on the floor (y=1), disk 1 rolls off to x=12 (y=1), disk 2 between (y>2.5)
    assert p.stop == "height"
    assert p.n == 3
    assert p.y[-1] > 2.5 and p.y[:-1].max() <= 2.5


def test_max_grains_stops_early():
    p = deposit_sequence(np.arange(1.0, 30.0), np.ones(29), width=40.0, height=1e6, max_grains=5)
    assert p.n == 5 and p.stop == "max_grains"


def test_floor_row_of_equal_disks():
    x = np.arange(1.0, 40.0, 2.0)
    p = drop(x, np.ones(x.size))
    assert np.all(p.y == 1.0)
    assert np.array_equal(p.x, x)
