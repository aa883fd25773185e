"""Property-based tests of the native engine over streams hypothesis generates itself.

Every pack is checked by `porepack.study.stress.pack_problems`: no overlap beyond 1e-9 of the
smaller radius, every disk supported, x in [0, L), finite numbers, the stop rule, and at
most `porepack.study.stress.EVENT_BOUND` fall and roll events per disk. The streams are
deliberately hard: size ratios up to 100 (and 999 at the PSD's positivity limit), every
length scaled by 1e-6 or 1e6, many disks dropped at exactly the same x, x = 0 and x just
below L, drops exactly on top of a disk or exactly tangent to two, perfect floor rows, and
strips at the minimum width 4 d_max. The hand-made regression scenes at the end are the
failures the stress campaign found (docs/stress.md).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from porepack import deposit_sequence, deposit_stream, simulate
from porepack.domain import Strip
from porepack.engines.native import disk_kernel as kernel
from porepack.errors import DepositionError
from porepack.measure.invariants import check_packing
from porepack.packing import FLOOR, NONE, WALL, Packing
from porepack.psd import make_psd
from porepack.stream import ParticleStream
from porepack.study.stress import EVENT_BOUND, StressConfig, pack_problems, run_campaign
from porepack.study.stress_scenarios import make_scenario

SETTINGS = settings(
    max_examples=50,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
SCALES = st.sampled_from([1e-6, 1.0, 1e6])
BOUNDARIES = st.sampled_from(["periodic", "walls"])
#: Width in units of the minimum 4 d_max: exactly the minimum, or a little more.
WIDTH_FACTOR = st.one_of(st.just(1.0), st.floats(1.0, 3.0))


def just_below(width: float) -> float:
    return float(np.nextafter(width, 0.0))


def deposit_and_check(
    x: np.ndarray,
    r: np.ndarray,
    tie: np.ndarray,
    *,
    width: float,
    boundary: str,
    height: float = 1e300,
) -> Packing:
    """Deposit a given sequence and assert every invariant of the pack."""
    p = deposit_sequence(x, r, tie, width=width, height=height, boundary=boundary)
    assert pack_problems(p, height=height, length=x.size) == []
    assert np.array_equal(p.r, r[: p.n])
    assert p.events is not None and p.events.max() <= EVENT_BOUND
    return p


@st.composite
def ties(draw: st.DrawFn, n: int) -> np.ndarray:
    coins = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    return np.where(np.array(coins, dtype=bool), 1, -1).astype(np.int8)


# ------------------------------------------------------------------------ PSD streams


@SETTINGS
@given(
    law=st.sampled_from(["weighted-normal", "truncated-normal"]),
    s=st.one_of(st.sampled_from([0.0, 0.49, 0.499]), st.floats(0.0, 0.499)),
    scale=SCALES,
    boundary=BOUNDARIES,
    factor=WIDTH_FACTOR,
    seed=st.integers(0, 2**32 - 1),
    stop_by_height=st.booleans(),
)
def test_psd_streams_satisfy_the_invariants(
    law: str, s: float, scale: float, boundary: str, factor: float, seed: int,
    stop_by_height: bool,
) -> None:  # fmt: skip
    """Extreme PSDs (sigma = 0 up to the positivity limit) at extreme scales."""
    psd = make_psd(law, scale, s * scale)
    width = 8.0 * psd.rmax * factor
    n = 300
    # about the height 300 disks reach, so both stop rules occur
    height = 0.5 * n * math.pi * psd.mu**2 / width if stop_by_height else 1e300
    p = deposit_stream(
        ParticleStream(seed=seed, psd=psd, domain=Strip(width, boundary)),
        height=height,
        max_grains=n,
    )
    assert pack_problems(p, height=height, max_grains=n) == []
    assert np.all((p.r >= psd.rmin) & (p.r <= psd.rmax))
    assert p.stop == ("height" if p.n < n else p.stop)


@SETTINGS
@given(
    ratio=st.one_of(st.just(100.0), st.floats(1.0, 100.0)),
    small=st.floats(0.05, 0.95),
    mixture=st.sampled_from(["two-size", "uniform", "log-uniform"]),
    scale=SCALES,
    boundary=BOUNDARIES,
    factor=WIDTH_FACTOR,
    seed=st.integers(0, 2**32 - 1),
)
def test_size_ratios_up_to_100(
    ratio: float, small: float, mixture: str, scale: float, boundary: str, factor: float,
    seed: int,
) -> None:  # fmt: skip
    """Hand-built radius arrays: two sizes, uniform or log-uniform, ratio up to 100."""
    rng = np.random.default_rng(seed)
    n = 400
    if mixture == "two-size":
        r = np.where(rng.random(n) < small, 1.0, ratio)
    elif mixture == "uniform":
        r = rng.uniform(1.0, ratio, n)
    else:
        r = np.exp(rng.uniform(0.0, math.log(ratio), n))
    width = 8.0 * float(r.max()) * factor * scale
    x = np.minimum(rng.random(n) * width, just_below(width))
    tie = np.where(rng.random(n) < 0.5, -1, 1).astype(np.int8)
    deposit_and_check(x, r * scale, tie, width=width, boundary=boundary)


# ---------------------------------------------------------------- degenerate streams


@st.composite
def lattice_streams(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Drops on a few exact lattice sites, x = 0 and x just below L; radii from a small set."""
    radii = draw(st.sampled_from([(1.0,), (1.0, 2.0), (1.0, 3.0, 0.5), (1.0, 100.0)]))
    scale = draw(SCALES)
    width = 8.0 * max(radii) * draw(WIDTH_FACTOR) * scale
    m = draw(st.integers(2, 24))
    n = draw(st.integers(1, 120))
    sites = draw(st.lists(st.integers(0, m + 1), min_size=n, max_size=n))
    sizes = draw(st.lists(st.integers(0, len(radii) - 1), min_size=n, max_size=n))
    x = np.array(
        [0.0 if k == 0 else just_below(width) if k == m + 1 else k * width / (m + 1)
         for k in sites]
    )  # fmt: skip
    r = np.array(radii)[sizes] * scale
    return x, r, draw(ties(n)), width


@SETTINGS
@given(stream=lattice_streams(), boundary=BOUNDARIES)
def test_lattice_drops_with_exact_ties(
    stream: tuple[np.ndarray, np.ndarray, np.ndarray, float], boundary: str
) -> None:
    x, r, tie, width = stream
    deposit_and_check(x, r, tie, width=width, boundary=boundary)


@SETTINGS
@given(
    where=st.sampled_from(["zero", "just below L", "middle", "anywhere"]),
    anywhere=st.floats(0.0, 1.0, exclude_max=True),
    radii=st.sampled_from([(1.0,), (1.0, 2.0), (1.0, 10.0), (1.0, 100.0)]),
    scale=SCALES,
    boundary=BOUNDARIES,
    factor=WIDTH_FACTOR,
    data=st.data(),
)
def test_vertical_stacks_at_one_x(
    where: str, anywhere: float, radii: tuple[float, ...], scale: float, boundary: str,
    factor: float, data: st.DataObject,
) -> None:  # fmt: skip
    """Every disk dropped at exactly the same x: the exactly-on-top tie, again and again."""
    width = 8.0 * max(radii) * factor * scale
    x0 = {"zero": 0.0, "just below L": just_below(width), "middle": 0.5 * width}.get(
        where, anywhere * width
    )
    n = data.draw(st.integers(2, 150))
    sizes = data.draw(st.lists(st.integers(0, len(radii) - 1), min_size=n, max_size=n))
    r = np.array(radii)[sizes] * scale
    tie = data.draw(ties(n))
    p = deposit_and_check(np.full(n, x0), r, tie, width=width, boundary=boundary)
    if len(radii) == 1 and boundary == "periodic":
        assert p.y[1] == pytest.approx(p.y[0], rel=1e-12)  # disk 1 rolls off disk 0


@SETTINGS
@given(
    m=st.integers(4, 30),
    scale=SCALES,
    boundary=BOUNDARIES,
    data=st.data(),
)
def test_perfect_floor_row_and_drops_on_tops_and_gaps(
    m: int, scale: float, boundary: str, data: st.DataObject
) -> None:
    """m equal disks fill the floor exactly; then drops exactly on a disk's top, exactly on
    a gap (tangent to two disks at once) or anywhere."""
    width = 2.0 * m * scale
    row = (2.0 * np.arange(m) + 1.0) * scale
    n = data.draw(st.integers(1, 120))
    kinds = data.draw(st.lists(st.sampled_from(["top", "gap", "any"]), min_size=n, max_size=n))
    picks = data.draw(st.lists(st.integers(0, m - 1), min_size=n, max_size=n))
    anys = data.draw(st.lists(st.floats(0.0, 1.0, exclude_max=True), min_size=n, max_size=n))
    drops = np.array(
        [(2 * k + 1) * scale if kind == "top" else 2 * k * scale if kind == "gap" else a * width
         for kind, k, a in zip(kinds, picks, anys, strict=True)]
    )  # fmt: skip
    x = np.concatenate([row, np.minimum(drops, just_below(width))])
    r = np.full(x.size, scale)
    tie = data.draw(ties(x.size))
    p = deposit_and_check(x, r, tie, width=width, boundary=boundary)
    # the row is a perfect floor row, and nothing below it moved
    assert np.array_equal(p.y[:m], np.full(m, scale))
    np.testing.assert_allclose(p.x[:m], row, rtol=1e-14)  # (walls may clip by an ulp)
    # a drop exactly on a gap lands tangent to both neighbours at once and rests on both
    first = m
    if kinds[0] == "gap" and (boundary == "periodic" or picks[0] > 0):
        assert p.y[first] == pytest.approx((1.0 + math.sqrt(3.0)) * scale, rel=1e-12)
        assert sorted(p.support[first].tolist()) == sorted(
            [picks[0] - 1, picks[0]] if picks[0] > 0 else [0, m - 1]
        )


@SETTINGS
@given(
    r1=st.floats(1.0, 100.0),
    r2=st.floats(1.0, 100.0),
    r3=st.floats(1.0, 100.0),
    gap=st.floats(0.0, 1.0),
    scale=SCALES,
)
def test_landing_exactly_tangent_to_two_disks_at_once(
    r1: float, r2: float, r3: float, gap: float, scale: float
) -> None:
    """A disk dropped at the exact x where it touches two floor disks at once."""
    # floor disks 1 and 2 a gap apart (less than the third disk's diameter)
    width = 8.0 * max(r1, r2, r3) * 2.0
    x1 = 0.25 * width
    x2 = x1 + r1 + r2 + gap * 2.0 * r3
    # the two-contact position: intersection of circles of radii r1 + r3 and r2 + r3
    a, b = r1 + r3, r2 + r3
    dx, dy = x2 - x1, r2 - r1
    d = math.hypot(dx, dy)
    along = (a * a - b * b + d * d) / (2.0 * d)
    if a * a - along * along <= 0.0:
        return  # the gap is wider than the third disk: it falls through to the floor
    h = math.sqrt(a * a - along * along)
    cx = x1 + (along * dx - h * dy) / d
    cy = r1 + (along * dy + h * dx) / d
    if not (x1 < cx < x2 and cy > r3 and min(cy - r1, cy - r2) > 1e-5 * (r3 + max(r1, r2))):
        # the fall meets a disk higher up first, or the floor, or both contacts are at the
        # disks' equators (a grazing pass: the disk falls through the gap)
        return
    x = np.array([x1, x2, cx]) * scale
    r = np.array([r1, r2, r3]) * scale
    p = deposit_and_check(x, r, np.array([1, 1, 1]), width=width * scale, boundary="periodic")
    assert sorted(p.support[2].tolist()) == [0, 1]
    assert p.x[2] == pytest.approx(cx * scale, rel=1e-9)
    assert p.y[2] == pytest.approx(cy * scale, rel=1e-9)


# --------------------------------------------------------------------- the checker


def test_pack_problems_finds_broken_packs() -> None:
    """The checker the properties rely on does flag every kind of broken pack."""
    good = deposit_sequence(np.array([10.0, 12.5, 11.2]), np.ones(3), width=40.0, height=9.0)
    assert pack_problems(good, height=9.0, length=3) == []

    def broken(**changes: object) -> Packing:
        fields = {
            "x": good.x, "y": good.y, "r": good.r, "support": good.support,
            "width": good.width, "height": good.height, "stop": good.stop,
            "events": good.events,
        } | changes  # fmt: skip
        return Packing(**fields)  # type: ignore[arg-type]

    cases = {
        "overlap": broken(x=np.array([10.0, 11.0, 11.2])),
        "support residual": broken(y=np.array([1.0, 1.0, 2.9])),
        "unsupported": broken(support=np.array([[FLOOR, NONE], [FLOOR, NONE], [0, NONE]])),
        "outside": broken(x=np.array([10.0, 12.5, 40.5])),
        "non-finite": broken(y=np.array([1.0, 1.0, np.nan])),
        "stop rule": broken(stop="height"),
        "events": broken(events=np.array([1, 1, EVENT_BOUND + 1])),
    }
    for what, p in cases.items():
        problems = " ".join(pack_problems(p, height=9.0, length=3))
        assert what in problems, (what, problems)
    assert "stop rule" in " ".join(pack_problems(good, height=9.0, length=4))


def test_a_disk_that_cannot_settle_is_an_error_not_a_hang(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Past the event limit the deposition stops with a message naming the particle."""
    # the plain-Python twin reads the limit at run time, so a tiny limit can be tried
    monkeypatch.setattr(kernel, "MAX_EVENTS", 2)
    monkeypatch.setattr(kernel, "deposit_chunk", kernel.deposit_chunk.py_func)
    # disk 1 falls on disk 0, rolls to its equator and falls again: more than 2 events
    with pytest.raises(DepositionError, match=r"particle 1 \(x=10\.5.*more than 2 events"):
        deposit_sequence(np.array([10.0, 10.5]), np.array([3.0, 1.0]), width=40.0, height=1e9)


def test_a_small_campaign_has_no_failures() -> None:
    report = run_campaign(StressConfig(streams=60, disks=300, seed=11))
    assert report.failures == ()
    assert report.disks > 60 * 100
    assert report.worst_overlap <= 1e-9 and report.worst_support <= 1e-9
    assert 1.0 <= report.events_mean <= report.events_max <= EVENT_BOUND
    assert sum(streams for streams, _ in report.per_family.values()) == 60


def test_campaign_streams_are_reproducible() -> None:
    a, b = make_scenario(5, 17, 200), make_scenario(5, 17, 200)
    assert a.describe() == b.describe()
    pa, pb = a.deposit(), b.deposit()
    assert np.array_equal(pa.x, pb.x) and np.array_equal(pa.y, pb.y)
    assert make_scenario(5, 18, 200).describe() != a.describe()


@pytest.mark.slow
def test_a_long_campaign_has_no_failures() -> None:
    report = run_campaign(StressConfig(streams=3000, disks=1000, seed=2026))
    assert report.failures == (), report.failures[:3]
    assert report.disks > 2_000_000
    assert report.worst_overlap <= 1e-9 and report.worst_support <= 1e-9


# ------------------------------------------------- regressions found by the campaign


def test_blocked_exactly_on_top_rests_instead_of_hopping_forever() -> None:
    """Stress campaign seed 0: a disk rolling on disk 2 meets disk 1 exactly on its top,
    with its coin pointing back at disk 2. It used to hop between the two (and fall from
    disk 2's equator back onto disk 1's top) until the event limit; it rests on both."""
    x = np.array([100.0, 300.0, 100.0, 268.85874803087825])
    r = np.full(4, 100.0)
    tie = np.array([1, 1, -1, -1])
    p = deposit_and_check(x, r, tie, width=1000.0, boundary="walls")
    assert p.support[2].tolist() == [0, WALL]  # on disk 0, against the wall
    assert (p.x[3], p.y[3]) == (300.0, 300.0)  # exactly on top of disk 1
    assert sorted(p.support[3].tolist()) == [1, 2]
    assert p.events[3] <= 3


def test_blocked_on_top_with_rounding_noise_rests() -> None:
    """Stress campaign seed 1, stream 1736 (periodic, all dropped just below L): the same
    blocked top, but the disk sits a few ulps off the top of disk 1, so the exact sign
    tests flipped at every hop and it never settled."""
    width = 21.08552041839156
    x = np.full(6, 21.085520418391557)
    r = np.array([1.0, 1.0, 2.0, 1.0, 2.0, 1.0])
    tie = np.array([1, 1, -1, -1, 1, 1])
    p = deposit_and_check(x, r, tie, width=width, boundary="periodic")
    assert p.x[5] == pytest.approx(p.x[1], abs=1e-12)  # on top of disk 1
    assert p.y[5] == pytest.approx(3.0, abs=1e-12)
    assert p.events[5] <= 10


def test_sliding_down_a_column_of_tangent_disks_takes_few_events() -> None:
    """A column of equal disks against the left wall, and a disk rolling off its top: it
    falls past the column tangent to every disk of it. Each grazing touch used to count
    as a landing, a roll to the equator and a fall, two events per column disk."""
    n, a = 60, 1.9  # (with unit disks the x differences are exact and nothing grazes)
    tie = np.full(n + 1, -1)
    tie[-1] = 1  # the last disk rolls away from the wall, off the column
    r = np.full(n + 1, a)
    p = deposit_and_check(np.zeros(n + 1), r, tie, width=40.0 * a, boundary="walls")
    assert np.array_equal(p.x[:n], np.full(n, a))
    assert p.y[:n] == pytest.approx(a * (2.0 * np.arange(n) + 1.0), rel=1e-12)
    assert p.x[n] == pytest.approx(3.0 * a, rel=1e-12) and p.y[n] == a
    assert p.events[n] <= 4


def test_a_huge_finite_height_does_not_overflow() -> None:
    """width * height beyond the float range made the capacity estimate inf (OverflowError)."""
    p = simulate(mu=1.0, sigma=0.2, width=40.0, height=1e308, max_grains=50, seed=1)
    assert p.n == 50 and p.stop == "max_grains"
    assert check_packing(p).ok()


def test_the_stress_command_reports_a_failure_and_how_to_rerun_it(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from porepack.cli import app as cli
    from porepack.study.stress_scenarios import Scenario

    real = Scenario.deposit

    def deposit(self: Scenario) -> Packing:
        if self.index == 1:
            raise DepositionError("particle 7 took more than 10000 events")
        return real(self)

    monkeypatch.setattr(Scenario, "deposit", deposit)
    assert cli.main(["stress", "--streams", "3", "--disks", "50", "--seed", "4"]) == 1
    out = capsys.readouterr().out
    assert "failures        1" in out
    assert "FAILED stream 1 (" in out and "particle 7 took more than 10000 events" in out
    assert "[rerun: porepack stress --seed 4 --start 1 --streams 1 --disks 50]" in out
