"""Collective settling: how far grains move after they first came to rest, and what it does.

An engine in collective mode (``settle="collective"``, ``docs/collective-design.md``)
records where each grain first came to rest (`EngineRun.rest_centres`) and where it is at
the end (the packing). `displacements` is the distance between the two in radii (minimum
image across periodic sides), in 2D and 3D alike; `displacement_stats` summarises it.

For one stream, `settling_seed` builds three packs (the rule, the frozen replay and the
collective replay), measures their porosity in one window common to all three
(`porepack.study.crosscheck.crosscheck_runs`, so an engine pack is measured by its union) and
returns a `SettlingComparison`; `aggregate_settling` gives the mean porosity differences
over seeds with Student-t intervals and the pooled displacement statistics.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, replace

import numpy as np

from porepack.engines import Engine, EngineRun, NativeEngine
from porepack.errors import InputError
from porepack.measure import default_window
from porepack.measure.union import DEFAULT_AREA_TOL
from porepack.packing import Packing
from porepack.stream import ParticleStream
from porepack.study.crosscheck import crosscheck_runs

__all__ = [
    "MOVED_LEVELS",
    "DisplacementStats",
    "SettlingAggregate",
    "SettlingComparison",
    "aggregate_settling",
    "bulk_displacements",
    "displacement_stats",
    "displacements",
    "mean_interval",
    "settling_seed",
]

#: A grain "moved" when its displacement exceeds these fractions of its radius.
MOVED_LEVELS = (0.01, 0.1)


def displacements(run: EngineRun) -> np.ndarray:
    """Distance from each grain's rest centre to its final centre, in units of its radius.

    Horizontal differences take the minimum image of the run's domain. A run without
    ``rest_centres`` (an engine that freezes settled grains) has all displacements 0.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.engines.base import EngineRun
    >>> from porepack.engines.native.deposition import deposit_sequence
    >>> p = deposit_sequence(np.array([1.0, 9.0]), np.ones(2), width=20, height=9)
    >>> rest = np.column_stack((p.x, p.y)) + [[19.5, 0.0], [0.0, 0.2]]
    >>> displacements(EngineRun("demo", p, 0.0, rest_centres=rest)).round(6).tolist()
    [0.5, 0.2]
    """
    p = run.packing
    if run.rest_centres is None:
        return np.zeros(p.n)
    final = p.centres
    rest = np.asarray(run.rest_centres, dtype=float)
    if rest.shape != final.shape:
        raise InputError(
            f"rest_centres has shape {rest.shape}, the pack {final.shape}; an engine must "
            "give one rest centre per grain"
        )
    d = final - rest
    horizontal = d.shape[1] - 1
    d[:, :horizontal] = np.asarray(p.domain.minimum_image(d[:, :horizontal]))
    return np.asarray(np.sqrt((d * d).sum(axis=1)) / p.r)


def bulk_displacements(run: EngineRun, window: tuple[float, float]) -> np.ndarray:
    """The displacements of the grains that first came to rest inside ``window``.

    The window bounds the vertical coordinate of the rest centre (``y`` of disks, ``z``
    of spheres), so the floor layer and the rough top are left out as in the porosity.
    """
    d = displacements(run)
    rest = run.packing.centres if run.rest_centres is None else np.asarray(run.rest_centres)
    height = rest[:, -1]
    return d[(height >= window[0]) & (height <= window[1])]


@dataclass(frozen=True)
class DisplacementStats:
    """Summary of displacements in radii: quantiles, maximum, fractions that moved.

    ``moved_001`` and ``moved_01`` are the fractions of grains displaced by more than
    0.01 and 0.1 radii (`MOVED_LEVELS`).
    """

    n: int
    median: float
    p90: float
    p99: float
    max: float
    moved_001: float
    moved_01: float

    def to_dict(self, prefix: str = "") -> dict[str, float | int]:
        """A flat record, every key with ``prefix``."""
        return {f"{prefix}{k}": v for k, v in asdict(self).items()}


def displacement_stats(d: np.ndarray) -> DisplacementStats:
    """The `DisplacementStats` of an array of displacements (radii).

    Examples
    --------
    >>> s = displacement_stats(np.array([0.0, 0.005, 0.05, 0.5]))
    >>> s.max, s.moved_001, s.moved_01
    (0.5, 0.5, 0.25)
    """
    d = np.asarray(d, dtype=float)
    if d.size == 0:
        raise InputError("no displacements to summarise: the pack is empty")
    lo, hi = MOVED_LEVELS
    q50, q90, q99 = np.percentile(d, [50.0, 90.0, 99.0])
    return DisplacementStats(
        n=int(d.size),
        median=float(q50),
        p90=float(q90),
        p99=float(q99),
        max=float(d.max()),
        moved_001=float(np.mean(d > lo)),
        moved_01=float(np.mean(d > hi)),
    )


@dataclass(frozen=True)
class SettlingComparison:
    """The three packs of one stream: the rule, the frozen and the collective replay.

    Porosities are of one ``window`` common to the three packs (the rule's exact, the
    engine packs' by union); ``displacement`` summarises how far the collective pack's
    grains moved after they first came to rest, ``displacement_bulk`` the same for the
    grains that first came to rest inside the window (`bulk_displacements`).
    ``hold_creep_median`` and ``hold_creep_max`` are how far the grains still dynamic at
    the end moved while the pile was held with nothing dropped (radii; None when the
    collective replay was not held, engine parameter ``hold_time``).
    """

    seed: int
    engine: str
    freeze_depth: float
    n_native: int
    n_frozen: int
    n_collective: int
    window: tuple[float, float]
    phi_native: float
    phi_frozen: float
    phi_collective: float
    unsettled_frozen: int
    unsettled_collective: int
    overlap_max_collective: float
    seconds_frozen: float
    seconds_collective: float
    displacement: DisplacementStats
    displacement_bulk: DisplacementStats
    hold_creep_median: float | None = None
    hold_creep_max: float | None = None

    @property
    def collective_minus_native(self) -> float:
        """Collective replay minus the rule."""
        return self.phi_collective - self.phi_native

    @property
    def collective_minus_frozen(self) -> float:
        """Collective replay minus the frozen replay of the same stream."""
        return self.phi_collective - self.phi_frozen

    @property
    def frozen_minus_native(self) -> float:
        """Frozen replay minus the rule (the cross-check of ``docs/validation.md``)."""
        return self.phi_frozen - self.phi_native

    def to_dict(self) -> dict[str, object]:
        """A flat, JSON-serialisable record (the CSV row)."""
        d = asdict(self)
        d.pop("displacement")
        d.pop("displacement_bulk")
        d["window_y0"], d["window_y1"] = d.pop("window")
        d["freeze_depth"] = None if math.isinf(self.freeze_depth) else self.freeze_depth
        for name in ("collective_minus_native", "collective_minus_frozen", "frozen_minus_native"):
            d[name] = getattr(self, name)
        return {
            **d,
            **self.displacement.to_dict("displacement_"),
            **self.displacement_bulk.to_dict("displacement_bulk_"),
        }


def _window3(a: Packing, b: Packing, c: Packing) -> tuple[float, float]:
    """The bulk window common to three packs."""
    try:
        ws = [default_window(p) for p in (a, b, c)]
    except InputError as exc:
        raise InputError(f"{exc} (--window Y0,Y1)") from None
    y0, y1 = max(w[0] for w in ws), min(w[1] for w in ws)
    if not y1 > y0:
        raise InputError(
            f"the three packs have no common bulk window ({ws}); deposit taller packs or "
            "give an explicit window (--window Y0,Y1)"
        )
    return y0, y1


def compare_settling(
    native: EngineRun,
    frozen: EngineRun,
    collective: EngineRun,
    *,
    seed: int,
    area_tol: float = DEFAULT_AREA_TOL,
    window: tuple[float, float] | None = None,
) -> SettlingComparison:
    """Compare the three replays of one stream (see `SettlingComparison`)."""
    w = window or _window3(native.packing, frozen.packing, collective.packing)
    fz = crosscheck_runs(native, frozen, seed=seed, area_tol=area_tol, window=w)
    co = crosscheck_runs(native, collective, seed=seed, area_tol=area_tol, window=w)
    info = getattr(collective, "info", {})
    config = info.get("config", {})
    depth = config.get("freeze_depth")
    return SettlingComparison(
        seed=int(seed),
        engine=collective.engine,
        freeze_depth=math.inf if depth is None else float(depth),
        n_native=native.packing.n,
        n_frozen=frozen.packing.n,
        n_collective=collective.packing.n,
        window=(float(w[0]), float(w[1])),
        phi_native=fz.phi_native,
        phi_frozen=fz.phi_engine_union,
        phi_collective=co.phi_engine_union,
        unsettled_frozen=fz.unsettled,
        unsettled_collective=co.unsettled,
        overlap_max_collective=co.overlap_max,
        seconds_frozen=frozen.seconds,
        seconds_collective=collective.seconds,
        displacement=displacement_stats(displacements(collective)),
        displacement_bulk=displacement_stats(bulk_displacements(collective, w)),
        hold_creep_median=info.get("hold_creep_median"),
        hold_creep_max=info.get("hold_creep_max"),
    )


def settling_seed(
    stream: ParticleStream,
    collective: Engine,
    *,
    height: float,
    frozen: Engine | None = None,
    area_tol: float = DEFAULT_AREA_TOL,
) -> tuple[SettlingComparison, EngineRun, EngineRun, EngineRun]:
    """Replay ``stream`` by the rule, frozen and collectively; compare the three packs.

    ``frozen`` defaults to ``collective`` with ``settle="frozen"`` (its config replaced).
    Returns the comparison and the native, frozen and collective runs.
    """
    if frozen is None:
        frozen = frozen_twin(collective)
    native = NativeEngine().replay(stream, height=height)
    fz = frozen.replay(stream, height=height)
    co = collective.replay(stream, height=height)
    row = compare_settling(native, fz, co, seed=stream.seed, area_tol=area_tol)
    return row, native, fz, co


def frozen_twin(engine: Engine) -> Engine:
    """The same engine and parameters with ``settle="frozen"``."""
    config = getattr(engine, "config", None)
    if config is None or not hasattr(config, "settle"):
        raise InputError(f"engine {engine.name!r} has no settle option; use pymunk or bullet")
    return type(engine)(config=replace(config, settle="frozen"))  # type: ignore[call-arg]


def mean_interval(
    values: Sequence[float] | np.ndarray, confidence: float
) -> tuple[float, float | None, float | None, float | None]:
    """Mean, standard deviation and Student-t interval of the mean (None for one value)."""
    from scipy import stats

    v = np.asarray(values, dtype=float)
    mean = float(v.mean())
    if v.size < 2:
        return mean, None, None, None
    sd = float(v.std(ddof=1))
    half = float(stats.t.ppf(0.5 + 0.5 * confidence, v.size - 1)) * sd / math.sqrt(v.size)
    return mean, sd, mean - half, mean + half


@dataclass(frozen=True)
class SettlingAggregate:
    """Collective settling over seeds: porosity differences with intervals, displacements.

    Each ``*_mean`` difference has its standard deviation over seeds and Student-t
    interval at ``confidence`` (None for one seed); ``displacement`` pools the
    displacements of every grain of every seed, ``displacement_bulk`` (None unless given)
    those of the grains that first came to rest in each seed's window.
    """

    n_seeds: int
    confidence: float
    phi_native_mean: float
    phi_frozen_mean: float
    phi_collective_mean: float
    collective_minus_native: tuple[float, float | None, float | None, float | None]
    collective_minus_frozen: tuple[float, float | None, float | None, float | None]
    frozen_minus_native: tuple[float, float | None, float | None, float | None]
    unsettled_collective: int
    seconds_collective: float
    displacement: DisplacementStats
    displacement_bulk: DisplacementStats | None = None
    hold_creep_max: float | None = None

    def to_dict(self) -> dict[str, object]:
        """A flat, JSON-serialisable record."""
        d: dict[str, object] = {
            "n_seeds": self.n_seeds,
            "confidence": self.confidence,
            "phi_native_mean": self.phi_native_mean,
            "phi_frozen_mean": self.phi_frozen_mean,
            "phi_collective_mean": self.phi_collective_mean,
        }
        for name in ("collective_minus_native", "collective_minus_frozen", "frozen_minus_native"):
            mean, sd, lo, hi = getattr(self, name)
            d.update({f"{name}_mean": mean, f"{name}_sd": sd, f"{name}_ci_low": lo,
                      f"{name}_ci_high": hi})  # fmt: skip
        d["unsettled_collective"] = self.unsettled_collective
        d["seconds_collective"] = self.seconds_collective
        d["hold_creep_max"] = self.hold_creep_max
        d.update(self.displacement.to_dict("displacement_"))
        if self.displacement_bulk is not None:
            d.update(self.displacement_bulk.to_dict("displacement_bulk_"))
        return d


def aggregate_settling(
    rows: Sequence[SettlingComparison],
    displacement_arrays: Sequence[np.ndarray],
    *,
    bulk_arrays: Sequence[np.ndarray] | None = None,
    confidence: float = 0.95,
) -> SettlingAggregate:
    """Aggregate the comparisons of several seeds (see `SettlingAggregate`)."""
    if not rows:
        raise InputError("nothing to aggregate: no seeds were compared")
    if not 0.0 < confidence < 1.0:
        raise InputError(f"confidence must lie in (0, 1) (got {confidence!r})")

    def diff(name: str) -> tuple[float, float | None, float | None, float | None]:
        return mean_interval([getattr(row, name) for row in rows], confidence)

    creep = [row.hold_creep_max for row in rows if row.hold_creep_max is not None]

    return SettlingAggregate(
        n_seeds=len(rows),
        confidence=confidence,
        phi_native_mean=float(np.mean([row.phi_native for row in rows])),
        phi_frozen_mean=float(np.mean([row.phi_frozen for row in rows])),
        phi_collective_mean=float(np.mean([row.phi_collective for row in rows])),
        collective_minus_native=diff("collective_minus_native"),
        collective_minus_frozen=diff("collective_minus_frozen"),
        frozen_minus_native=diff("frozen_minus_native"),
        unsettled_collective=int(sum(row.unsettled_collective for row in rows)),
        seconds_collective=float(sum(row.seconds_collective for row in rows)),
        displacement=displacement_stats(np.concatenate(list(displacement_arrays))),
        displacement_bulk=None
        if bulk_arrays is None
        else displacement_stats(np.concatenate(list(bulk_arrays))),
        hold_creep_max=max(creep) if creep else None,
    )
