"""The pack invariants (porepack.measure.invariants) on hand-built packs of both dimensions."""

from __future__ import annotations

import numpy as np
import pytest

from porepack.measure.invariants import check_packing, overlaps
from porepack.packing import FLOOR, NONE, WALL, Packing


def _disks(x, y, r, support, boundary="periodic", width=10.0):
    return Packing(
        x=np.array(x), y=np.array(y), r=np.array(r), support=np.array(support),
        width=width, height=5.0, boundary=boundary,
    )  # fmt: skip


def test_an_overlap_across_the_seam_is_measured_relative_to_the_smaller_radius():
    p = _disks([0.4, 9.4], [1.0, 0.5], [1.0, 0.5], [[FLOOR, NONE], [FLOOR, NONE]])
    pairs, rel = overlaps(p)
    assert pairs.tolist() == [[0, 1]]
    d = np.hypot(1.0, 0.5)
    assert rel[0] == pytest.approx((1.5 - d) / 0.5, rel=1e-14)
    walls = _disks([0.4, 9.4], [1.0, 0.5], [1.0, 0.5], [[FLOOR, NONE], [FLOOR, NONE]], "walls")
    assert overlaps(walls)[0].shape == (0, 2)


def test_a_disk_on_two_touching_disks_is_supported_and_one_below_the_floor_is_outside():
    h = np.sqrt(3.0)
    good = _disks([1.0, 3.0, 2.0], [1.0, 1.0, 1.0 + h], [1.0] * 3,
                  [[FLOOR, NONE], [FLOOR, NONE], [0, 1]])  # fmt: skip
    check = check_packing(good)
    assert check.ok() and check.worst_support < 1e-15
    sunk = _disks([1.0, 5.0], [1.0, 0.5], [1.0, 1.0], [[FLOOR, NONE], [FLOOR, NONE]])
    assert check_packing(sunk).outside.tolist() == [1]


def test_a_wall_support_needs_walls():
    support = [[FLOOR, NONE], [0, WALL]]
    x, y = [1.0, 1.0], [1.0, 3.0]
    assert check_packing(_disks(x, y, [1.0, 1.0], support, "periodic")).unsupported.tolist() == [1]
    walls = check_packing(_disks(x, y, [1.0, 1.0], support, "walls"))
    assert walls.unsupported.size == 0 and walls.worst_support < 1e-15


def test_a_sphere_on_three_across_the_corner_is_supported():
    # three floor spheres around the corner (0, 0) of the box, at angles 90, 210 and 330
    # degrees and horizontal distance sqrt(2), wrapped; a fourth at the corner on them
    s = np.sqrt(2.0)
    angle = np.radians([90.0, 210.0, 330.0])
    x = np.append(np.mod(s * np.cos(angle), 10.0), 0.0)
    y = np.append(np.mod(s * np.sin(angle), 10.0), 0.0)
    z = np.array([1.0, 1.0, 1.0, 1.0 + np.sqrt(4.0 - 2.0)])
    sup = np.array([[FLOOR, NONE, NONE]] * 3 + [[0, 1, 2]])
    p = Packing(x=x, y=y, z=z, r=np.ones(4), support=sup, width=10.0, height=5.0)
    check = check_packing(p)
    assert check.ok(), check
    assert check.worst_support < 1e-14
    lower = Packing(x=x, y=y, z=z - [0, 0, 0, 0.1], r=np.ones(4), support=sup, width=10.0,
                    height=5.0)  # fmt: skip
    assert overlaps(lower)[0].tolist() == [[0, 3], [1, 3], [2, 3]]
    assert not check_packing(lower).ok()
