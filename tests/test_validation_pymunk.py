"""Regression tests of the pymunk engine against the native rule (porepack.validation).

The tolerances come from ``python benchmarks/engine_tolerances.py`` (default parameters,
24 seeds of the streams below: mu = 1, sigma = 0.2, width 40, height 30), which printed::

    mean diff -0.00118  sd 0.00434  95% CI [-0.00302, +0.00065]  |diff| max 0.01608
    mean of seeds 0-3 -0.00090  prefix min 1 (seeds 0-3: 5)  overlap max 1.13e-02
    unsettled 0  union bias max 8.0e-05
    floor depth max 8.6e-03 (seeds 0-3: 4.4e-03)

and from the campaign in ``validation/engine/`` (README there). The default time step
dt = 0.2 (pymunk step 0.1) lets disks sink deeper into each other and into the floor than
dt = 0.1 did (overlap max 5.63e-03, sd 0.00384 then), which the tolerances below follow.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.domain import Strip
from porepack.engines.pymunk_replay import PymunkConfig, PymunkEngine, UnsettledDiskWarning
from porepack.measure.invariants import overlaps
from porepack.measure.union import union_porosity
from porepack.packing import NONE
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.compare import aggregate, compare_seed, prefix_agreement

pytest.importorskip("pymunk")
pytest.importorskip("shapely")

PSD = WeightedNormalPSD(1.0, 0.2)
WIDTH, HEIGHT = 40.0, 30.0
SEEDS = (0, 1, 2, 3)
#: 3 standard errors of the mean of 4 seeds: 3 * 0.00434 / sqrt(4), rounded up
POROSITY_TOL = 0.007
#: seeds 0-3 agree on their first 9, 7, 7, 5 disks
PREFIX_MIN = 3
#: measured worst overlap 1.13e-2 of the smaller radius over 24 seeds, 1.02e-2 on seeds 0-3
#: (slop 1e-3 of the mean radius plus impact penetration); twice the measurement, rounded up
OVERLAP_MAX = 0.023
#: deepest a disk sinks into the floor or a wall: measured 4.4e-3 on seeds 0-3, 8.6e-3 on
#: 24 seeds, 3.1e-3 in the walls test (slop 1e-3 of the mean radius, plus impact and the
#: resting penetration of a pymunk step 0.1); rounded up from the 24-seed worst
FLOOR_DEPTH = 1e-2


@pytest.fixture(scope="module")
def comparisons():
    engine = PymunkEngine()
    return [
        compare_seed(ParticleStream(seed, PSD, WIDTH), engine, height=HEIGHT) for seed in SEEDS
    ]


def test_the_first_disks_land_where_the_rule_puts_them(comparisons) -> None:
    for row, _, _ in comparisons:
        assert row.prefix >= PREFIX_MIN, row
        assert row.prefix_error_max < 0.01


def test_porosity_is_within_the_measured_tolerance_of_the_rule(comparisons) -> None:
    agg = aggregate([row for row, _, _ in comparisons])
    assert abs(agg.difference_mean) < POROSITY_TOL, agg
    # the union measurement of the native pack is within its polygon tolerance
    assert agg.union_bias_max <= 1e-4


def test_every_disk_settles_and_overlaps_stay_small(comparisons) -> None:
    for row, _, run in comparisons:
        assert row.unsettled == 0 and run.unsettled.size == 0
        assert row.overlap_max < OVERLAP_MAX
        p = run.packing
        assert ((p.x >= 0) & (p.x < WIDTH)).all()
        assert (p.y - p.r >= -FLOOR_DEPTH).all()  # never through the floor
        assert (p.support == NONE).all()
        assert run.contacts is not None and (run.contacts >= 1).all()


def test_the_pack_stops_at_the_first_disk_above_height(comparisons) -> None:
    for _, _, run in comparisons:
        p = run.packing
        assert p.stop == "height" and p.y[-1] > HEIGHT and (p.y[:-1] <= HEIGHT).all()
        _, r, _ = ParticleStream(run.packing.seed, PSD, WIDTH).take(0, p.n)
        assert np.array_equal(p.r, r)  # the same particles, in the same order


def test_a_disk_reaches_its_neighbours_across_the_periodic_seam(comparisons) -> None:
    # disks near x = 0 touch disks near x = L: minimum-image gaps near zero exist
    p = comparisons[0][2].packing
    left, right = np.flatnonzero(p.x < 2.0), np.flatnonzero(p.x > WIDTH - 2.0)
    dx = p.x[left][:, None] + WIDTH - p.x[right][None, :]
    gap = np.hypot(dx, p.y[left][:, None] - p.y[right][None, :])
    gap -= p.r[left][:, None] + p.r[right][None, :]
    assert (np.abs(gap) < 0.01).sum() >= 3
    assert gap.min() > -OVERLAP_MAX


def test_the_same_stream_in_other_units_gives_the_same_pack() -> None:
    x, r, _ = ParticleStream(7, PSD, 20.0).take(0, 2000)
    phis = []
    for scale in (1e-3, 1.0, 1e3):
        run = PymunkEngine().replay_sequence(x * scale, r * scale, width=20.0 * scale,
                                             height=14.0 * scale)  # fmt: skip
        p = run.packing
        phis.append(union_porosity(p, (4.8 * scale, 10.0 * scale)))
        assert run.unsettled.size == 0
    # measured: equal to 6e-11 (the scene runs in units of the mean radius)
    assert max(phis) - min(phis) < 1e-9


def test_keeping_only_the_reachable_band_does_not_change_the_pack() -> None:
    stream = ParticleStream(0, PSD, 16.0)
    banded = PymunkEngine().replay(stream, height=40.0)
    full = PymunkEngine(PymunkConfig(band_depth=math.inf)).replay(stream, height=40.0)
    assert banded.info["removed_statics"] > 100  # the band really was trimmed
    assert banded.info["max_statics"] < 0.4 * full.info["max_statics"]
    a, b = banded.packing, full.packing
    # measured: identical up to disk 93, then 5.8e-4 radii apart at most (the spatial
    # index orders the contacts differently, which changes the last bits)
    prefix, _, _ = prefix_agreement(a, b, tol=1e-3)
    assert a.n == b.n and prefix == a.n
    w = (6.0, 30.0)
    assert union_porosity(a, w) == pytest.approx(union_porosity(b, w), abs=1e-5)


def test_walls_hold_the_disks_inside_the_strip() -> None:
    stream = ParticleStream(2, PSD, Strip(20.0, "walls"))
    run = PymunkEngine().replay(stream, height=12.0)
    p = run.packing
    assert p.boundary == "walls" and run.unsettled.size == 0
    assert (p.x - p.r >= -FLOOR_DEPTH).all() and (p.x + p.r <= 20.0 + FLOOR_DEPTH).all()
    assert (p.x < p.r + 0.01).any() and (p.x > 20.0 - p.r - 0.01).any()  # some touch a wall
    _, ov = overlaps(p)
    assert ov.max() < OVERLAP_MAX


def test_a_lone_disk_rests_on_the_floor() -> None:
    run = PymunkEngine().replay_sequence(np.array([5.0]), np.array([1.0]), width=20.0,
                                         height=9.0)  # fmt: skip
    p = run.packing
    assert p.stop == "stream_end" and run.unsettled.size == 0
    # measured: 3.3e-3 below the floor contact (resting penetration of a pymunk step 0.1)
    assert p.x[0] == pytest.approx(5.0, abs=1e-6) and p.y[0] == pytest.approx(1.0, abs=5e-3)
    assert run.contacts is not None and run.contacts.tolist() == [1]


def test_a_disk_that_cannot_settle_in_time_is_frozen_and_counted() -> None:
    engine = PymunkEngine(PymunkConfig(max_time=0.2, dt=0.1))
    with pytest.warns(UnsettledDiskWarning, match="did not come to rest within max_time"):
        run = engine.replay(ParticleStream(0, PSD, 20.0), height=3.0)
    assert run.unsettled.size > 0
    assert np.all(np.asarray(run.info["settle_time"])[run.unsettled] >= 0.2 - 1e-12)


def test_the_same_stream_gives_the_same_pack_bit_for_bit() -> None:
    stream = ParticleStream(5, PSD, 20.0)
    a = PymunkEngine().replay(stream, height=8.0).packing
    b = PymunkEngine().replay(stream, height=8.0).packing
    assert a.n == b.n and np.array_equal(a.x, b.x) and np.array_equal(a.y, b.y)
