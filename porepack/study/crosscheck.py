"""Cross-check a physics engine against the native rule on the same particle streams.

"Cross-check" is the one name of this comparison in porepack (``porepack validate`` writes
it as ``comparison.csv`` and ``comparison.json``, `porepack.io.comparison`). For one seed
(`crosscheck_seed`): the porosity of the native pack (exact, and via the shapely
union), of the engine pack (via the union, so overlaps the engine allows are not counted
twice; for spheres the "union" is caps minus exact lens volumes,
`porepack.measure.overlaps3d`), all in one window common to both packs; how many leading
grains the two packs place at the same spot (within ``prefix_tol`` of the radius) before
they first diverge, and the position error over that prefix; the engine's worst and
median overlap; the grains that did not come to rest; the run time of each engine.

Over seeds (`aggregate`): the mean porosity difference engine - native with a Student-t
confidence interval, so a user sees whether the rule is statistically indistinguishable
from mechanics for that PSD. Positions are expected to diverge within a few grains (a grain
rolls along the floor, or leaves a pivot before its equator when it has speed), so the
verdict rests on porosity statistics; the prefix is reported, not demanded.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from porepack.engines import Engine, EngineRun, NativeEngine
from porepack.errors import InputError
from porepack.measure import default_window, porosity
from porepack.measure.invariants import overlaps
from porepack.measure.overlaps3d import union_slab_porosity
from porepack.measure.union import DEFAULT_AREA_TOL, union_porosity
from porepack.packing import Packing
from porepack.stream import ParticleStream

__all__ = [
    "PREFIX_TOL",
    "Aggregate",
    "SeedCrossCheck",
    "aggregate",
    "common_window",
    "crosscheck_runs",
    "crosscheck_seed",
    "displacement",
    "prefix_agreement",
    "union_porosity_of",
]

#: Two packs place a grain "at the same spot" when the centres differ by less than this
#: fraction of its radius.
PREFIX_TOL = 0.01


#: The length of each row of centre differences, by their number of columns: ``hypot`` in
#: the plane, the 2-norm in space (as the comparisons have always measured them).
_LENGTHS = {
    2: lambda d: np.hypot(d[:, 0], d[:, 1]),
    3: lambda d: np.linalg.norm(d, axis=1),
}


def displacement(a: Packing, b: Packing) -> np.ndarray:
    """Distance between the positions of grain ``i`` in ``a`` and in ``b``, over its radius.

    Over the first ``min(a.n, b.n)`` grains (both packs are in stream order); the
    horizontal differences use the minimum image of ``a``'s domain.
    """
    m = min(a.n, b.n)
    d = b.centres[:m] - a.centres[:m]
    d[:, :-1] = a.domain.minimum_image(d[:, :-1])
    return np.asarray(_LENGTHS[d.shape[1]](d) / a.r[:m])


def _union_of_spheres(packing: Packing, window: tuple[float, float], area_tol: float) -> float:
    return union_slab_porosity(
        packing.x, packing.y, packing.heights, packing.r, width=packing.width, window=window
    )


def _union_of_disks(packing: Packing, window: tuple[float, float], area_tol: float) -> float:
    return union_porosity(packing, window, area_tol=area_tol)


#: The porosity with each overlap counted once, by the dimension of the pack.
_UNIONS = {2: _union_of_disks, 3: _union_of_spheres}


def union_porosity_of(
    packing: Packing, window: tuple[float, float], *, area_tol: float = DEFAULT_AREA_TOL
) -> float:
    """Porosity of a pack whose grains may overlap, each overlap counted once.

    Disks: the shapely union area (`porepack.measure.union.union_porosity`, polygon
    tolerance ``area_tol``). Spheres: caps minus the exact lens volumes of overlapping
    pairs (`porepack.measure.overlaps3d.union_slab_porosity`; ``area_tol`` unused).
    """
    return _UNIONS[packing.dim](packing, window, area_tol)


def prefix_agreement(a: Packing, b: Packing, tol: float = PREFIX_TOL) -> tuple[int, float, float]:
    """Leading grains placed at the same spot, and the worst and mean error over them.

    Returns ``(prefix, worst, mean)``: the number of leading grains whose positions differ
    by less than ``tol`` radii, and the largest and mean relative position error over those
    grains (0 for an empty prefix).

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.engines.native.deposition import deposit_sequence
    >>> a = deposit_sequence(np.array([5.0, 9.0]), np.ones(2), width=20, height=9)
    >>> prefix_agreement(a, a)
    (2, 0.0, 0.0)
    """
    err = displacement(a, b)
    off = np.flatnonzero(~(err < tol))
    prefix = int(off[0]) if off.size else int(err.size)
    if prefix == 0:
        return 0, 0.0, 0.0
    head = err[:prefix]
    return prefix, float(head.max()), float(head.mean())


def common_window(a: Packing, b: Packing) -> tuple[float, float]:
    """The bulk window inside both packs: the larger ``y0`` and the smaller ``y1``."""
    try:
        wa, wb = default_window(a), default_window(b)
    except InputError as exc:
        raise InputError(f"{exc} (--window Y0,Y1)") from None
    y0, y1 = max(wa[0], wb[0]), min(wa[1], wb[1])
    if not y1 > y0:
        raise InputError(
            f"the two packs have no common bulk window ({wa} and {wb}); deposit taller "
            "packs or give an explicit window (--window Y0,Y1)"
        )
    return y0, y1


@dataclass(frozen=True)
class SeedCrossCheck:
    """The cross-check of one stream (see the module docstring).

    Porosities are of the same ``window``; ``phi_native`` is exact, ``phi_native_union``
    and ``phi_engine_union`` are shapely union areas. Position errors and overlaps are in
    units of the radius (of the smaller grain for overlaps).
    """

    seed: int
    engine: str
    n_native: int
    n_engine: int
    window: tuple[float, float]
    phi_native: float
    phi_native_union: float
    phi_engine_union: float
    prefix: int
    prefix_error_max: float
    prefix_error_mean: float
    overlap_max: float
    overlap_median: float
    unsettled: int
    seconds_native: float
    seconds_engine: float

    @property
    def difference(self) -> float:
        """Engine minus native porosity (engine by union, native exact)."""
        return self.phi_engine_union - self.phi_native

    @property
    def union_bias(self) -> float:
        """Native porosity by union minus exact: the polygon measurement's own error."""
        return self.phi_native_union - self.phi_native

    def to_dict(self) -> dict[str, object]:
        """A flat, JSON-serialisable record (the CSV row), differences included."""
        d = asdict(self)
        d["window_y0"], d["window_y1"] = d.pop("window")
        d["difference"] = self.difference
        d["union_bias"] = self.union_bias
        return d


def crosscheck_runs(
    native: EngineRun,
    engine: EngineRun,
    *,
    seed: int,
    area_tol: float = DEFAULT_AREA_TOL,
    window: tuple[float, float] | None = None,
) -> SeedCrossCheck:
    """Compare two replays of one stream (native first)."""
    a, b = native.packing, engine.packing
    w = common_window(a, b) if window is None else (float(window[0]), float(window[1]))
    prefix, worst, mean = prefix_agreement(a, b)
    _, ov = overlaps(b)
    return SeedCrossCheck(
        seed=int(seed),
        engine=engine.engine,
        n_native=a.n,
        n_engine=b.n,
        window=w,
        phi_native=porosity(a, w),
        phi_native_union=union_porosity_of(a, w, area_tol=area_tol),
        phi_engine_union=union_porosity_of(b, w, area_tol=area_tol),
        prefix=prefix,
        prefix_error_max=worst,
        prefix_error_mean=mean,
        overlap_max=float(ov.max()) if ov.size else 0.0,
        overlap_median=float(np.median(ov)) if ov.size else 0.0,
        unsettled=int(engine.unsettled.size),
        seconds_native=native.seconds,
        seconds_engine=engine.seconds,
    )


def crosscheck_seed(
    stream: ParticleStream,
    engine: Engine,
    *,
    height: float,
    area_tol: float = DEFAULT_AREA_TOL,
) -> tuple[SeedCrossCheck, EngineRun, EngineRun]:
    """Replay ``stream`` natively and with ``engine``; return the comparison and both runs.

    Both replay on the stream's domain; the native side is
    `porepack.engines.native.deposition.deposit_stream` of the same stream.
    """
    native = NativeEngine().replay(stream, height=height)
    other = engine.replay(stream, height=height)
    return crosscheck_runs(native, other, seed=stream.seed, area_tol=area_tol), native, other


@dataclass(frozen=True)
class Aggregate:
    """Porosity differences over seeds, with a confidence interval of their mean.

    ``ci_low``/``ci_high`` bound the mean of ``difference`` (engine by union minus native
    exact) at the level ``confidence`` (Student t over seeds; None for one seed).
    ``indistinguishable`` says whether the interval contains 0.
    """

    n_seeds: int
    confidence: float
    phi_native_mean: float
    phi_engine_mean: float
    difference_mean: float
    difference_sd: float | None
    ci_low: float | None
    ci_high: float | None
    union_bias_max: float
    prefix_min: int
    prefix_median: float
    prefix_error_max: float
    overlap_max: float
    overlap_median: float
    unsettled: int
    seconds_native: float
    seconds_engine: float
    disks_native: int
    disks_engine: int

    @property
    def indistinguishable(self) -> bool | None:
        """True when the confidence interval of the mean difference contains 0."""
        if self.ci_low is None or self.ci_high is None:
            return None
        return self.ci_low <= 0.0 <= self.ci_high

    def to_dict(self) -> dict[str, object]:
        """A JSON-serialisable record."""
        d = asdict(self)
        d["indistinguishable"] = self.indistinguishable
        return d


def aggregate(rows: Sequence[SeedCrossCheck], *, confidence: float = 0.95) -> Aggregate:
    """Aggregate seed comparisons (see `Aggregate`).

    Examples
    --------
    >>> import dataclasses
    >>> base = SeedCrossCheck(0, "pymunk", 10, 10, (0.0, 1.0), 0.2, 0.2, 0.21, 3, 0.0,
    ...                       0.0, 0.0, 0.0, 0, 0.1, 0.2)
    >>> rows = [dataclasses.replace(base, seed=seed, phi_engine_union=0.2 + d)
    ...         for seed, d in enumerate([0.018, 0.02, 0.022])]
    >>> agg = aggregate(rows)
    >>> round(agg.difference_mean, 6), agg.indistinguishable
    (0.02, False)
    """
    from scipy import stats

    if not rows:
        raise InputError("nothing to aggregate: no seeds were compared")
    if not 0.0 < confidence < 1.0:
        raise InputError(f"confidence must lie in (0, 1) (got {confidence!r})")
    d = np.array([row.difference for row in rows])
    n = d.size
    mean = float(d.mean())
    low: float | None
    high: float | None
    sd_out: float | None
    if n > 1:
        sd = float(d.std(ddof=1))
        half = float(stats.t.ppf(0.5 + 0.5 * confidence, n - 1)) * sd / math.sqrt(n)
        low, high, sd_out = mean - half, mean + half, sd
    else:
        low = high = sd_out = None
    prefixes = np.array([row.prefix for row in rows])
    return Aggregate(
        n_seeds=n,
        confidence=confidence,
        phi_native_mean=float(np.mean([row.phi_native for row in rows])),
        phi_engine_mean=float(np.mean([row.phi_engine_union for row in rows])),
        difference_mean=mean,
        difference_sd=sd_out,
        ci_low=low,
        ci_high=high,
        union_bias_max=float(max(abs(row.union_bias) for row in rows)),
        prefix_min=int(prefixes.min()),
        prefix_median=float(np.median(prefixes)),
        prefix_error_max=float(max(row.prefix_error_max for row in rows)),
        overlap_max=float(max(row.overlap_max for row in rows)),
        overlap_median=float(np.median([row.overlap_median for row in rows])),
        unsettled=int(sum(row.unsettled for row in rows)),
        seconds_native=float(sum(row.seconds_native for row in rows)),
        seconds_engine=float(sum(row.seconds_engine for row in rows)),
        disks_native=int(sum(row.n_native for row in rows)),
        disks_engine=int(sum(row.n_engine for row in rows)),
    )
