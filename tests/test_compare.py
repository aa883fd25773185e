"""The engine comparison's statistics and window, pinned on hand-made rows and packs
(porepack.study.crosscheck; no physics engine needed)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from porepack.errors import InputError
from porepack.measure import default_window, porosity
from porepack.packing import FLOOR, NONE, Packing
from porepack.study.crosscheck import SeedCrossCheck, aggregate, common_window

BASE = SeedCrossCheck(
    seed=0, engine="pymunk", n_native=10, n_engine=10, window=(0.0, 1.0), phi_native=0.2,
    phi_native_union=0.2, phi_engine_union=0.2, prefix=3, prefix_error_max=0.0,
    prefix_error_mean=0.0, overlap_max=0.0, overlap_median=0.0, unsettled=0,
    seconds_native=0.1, seconds_engine=0.2,
)  # fmt: skip

#: Student t quantiles t(0.975, dof) from the standard tables (4 decimals there; these
#: are the exact values to 12 digits).
T975 = {1: 12.7062047362, 2: 4.30265272975, 4: 2.7764451052}


def rows_with(differences: list[float]) -> list[SeedCrossCheck]:
    return [
        dataclasses.replace(BASE, seed=k, phi_engine_union=0.2 + d)
        for k, d in enumerate(differences)
    ]


@pytest.mark.parametrize(
    "differences",
    [[0.018, 0.02, 0.022], [0.01, -0.002], [0.003, -0.001, 0.004, 0.0, -0.002]],
)
def test_interval_of_the_mean_difference_uses_the_t_quantile(differences):
    agg = aggregate(rows_with(differences))
    n = len(differences)
    mean = sum(differences) / n
    sd = math.sqrt(sum((d - mean) ** 2 for d in differences) / (n - 1))
    half = T975[n - 1] * sd / math.sqrt(n)
    assert agg.n_seeds == n
    assert agg.difference_mean == pytest.approx(mean, abs=1e-15)
    assert agg.difference_sd == pytest.approx(sd, rel=1e-9)
    assert agg.ci_low == pytest.approx(mean - half, rel=1e-9, abs=1e-15)
    assert agg.ci_high == pytest.approx(mean + half, rel=1e-9, abs=1e-15)


def test_verdict_follows_the_t_interval_not_a_normal_one():
    # two seeds, differences 0.01 and 0.002: mean 0.006, sd 0.008 / sqrt 2, so sd / sqrt n
    # = 0.004; the t interval (half width 12.7 x 0.004 = 0.051) contains 0, a z = 1 or
    # z = 1.96 interval (half width 0.004 or 0.0078) would not and would call them different
    agg = aggregate(rows_with([0.01, 0.002]))
    assert agg.ci_low < 0.0 < agg.ci_high
    assert agg.indistinguishable is True
    assert agg.to_dict()["indistinguishable"] is True
    # three tightly grouped seeds far from 0 are distinguishable
    assert aggregate(rows_with([0.018, 0.02, 0.022])).indistinguishable is False


def test_a_wider_confidence_widens_the_interval_by_the_quantile_ratio():
    rows = rows_with([0.003, -0.001, 0.004, 0.0, -0.002])
    a95, a99 = aggregate(rows), aggregate(rows, confidence=0.99)
    t99 = 4.60409487135  # t(0.995, 4), tables: 4.604
    ratio = (a99.ci_high - a99.ci_low) / (a95.ci_high - a95.ci_low)
    assert ratio == pytest.approx(t99 / T975[4], rel=1e-9)


def test_one_seed_has_no_interval():
    agg = aggregate(rows_with([0.01]))
    assert agg.ci_low is None and agg.ci_high is None and agg.difference_sd is None
    assert agg.indistinguishable is None


def test_aggregate_rejects_nothing_and_a_bad_level():
    with pytest.raises(InputError, match="no seeds"):
        aggregate([])
    with pytest.raises(InputError, match=r"confidence must lie in \(0, 1\)"):
        aggregate(rows_with([0.0, 0.1]), confidence=1.0)


# --------------------------------------------------------------------- the common window


def lattice(rows: int, per_row: int, radius: float) -> Packing:
    """Equal disks on a triangular lattice tiling a periodic strip of width 2 r per_row."""
    x, y = [], []
    for k in range(rows):
        for i in range(per_row):
            x.append((2 * i + 1 + (k % 2)) * radius)
            y.append(radius + k * math.sqrt(3.0) * radius)
    n = len(x)
    return Packing(
        x=np.array(x), y=np.array(y), r=np.full(n, radius),
        support=np.tile([FLOOR, NONE], (n, 1)), width=2.0 * radius * per_row,
        height=max(y),
    )  # fmt: skip


def test_common_window_is_the_higher_floor_and_the_lower_top():
    tall_small = lattice(rows=40, per_row=10, radius=1.0)  # bulk about [4, 66.5]
    short_big = lattice(rows=12, per_row=8, radius=1.5)  # bulk about [6, 27.1]
    wa, wb = default_window(tall_small), default_window(short_big)
    assert wa[0] == pytest.approx(4.0) and wb[0] == pytest.approx(6.0)  # 2 d_max
    assert wb[1] < wa[1]
    for a, b in ((tall_small, short_big), (short_big, tall_small)):
        y0, y1 = common_window(a, b)
        assert y0 == wb[0]  # the floor layer of the bigger disks
        assert y1 == wb[1]  # the top of the shorter pack
        # the window is bulk in both packs: both measure the lattice porosity there
        ideal = 1.0 - math.pi / (2.0 * math.sqrt(3.0))
        assert porosity(a, (y0, y1)) == pytest.approx(ideal, abs=0.02)
        assert porosity(b, (y0, y1)) == pytest.approx(ideal, abs=0.02)


def test_packs_without_a_common_window_are_an_input_error():
    # both bulk windows exist, but one lies entirely below the other
    low = lattice(rows=9, per_row=10, radius=1.0)  # bulk about [4, 12.9]
    high_floor = lattice(rows=30, per_row=4, radius=4.0)  # bulk starts at 2 d_max = 16
    with pytest.raises(InputError, match="no common bulk window"):
        common_window(low, high_floor)
