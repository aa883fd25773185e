"""Randomized stress campaigns of the native deposition engine, disks and spheres.

A campaign deposits many streams drawn from deliberately hard families (extreme PSDs,
extreme scales, degenerate drop positions, strips or boxes at the minimum width, both
boundaries in 2D) and checks every pack against the invariants of the rule
(docs/method.md): no overlap beyond a relative tolerance, every grain supported, centres
inside the domain, finite numbers, the stop rule, and a bounded number of fall and roll
events per grain. It reports the worst overlap, the worst support residual, the events
per grain and every failure. ``StressConfig(dim=3)`` runs the sphere families. The streams
themselves are `porepack.study.stress_scenarios`.

Stream ``i`` of a campaign depends only on ``(seed, i)`` (`make_scenario`), so a failure
can be replayed alone: ``porepack stress --seed S --start i --streams 1`` (with
``--dim 3`` for spheres).

This module does no I/O; ``porepack stress`` (`porepack.cli.stress`) prints and writes.

Examples
--------
>>> report = run_campaign(StressConfig(streams=4, disks=100, seed=1))
>>> report.streams, report.failures
(4, ())
>>> report.worst_overlap <= 1e-9 and report.worst_support <= 1e-9
True
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from porepack.checks import check_integer, check_positive, check_seed
from porepack.measure.invariants import check_packing
from porepack.packing import Packing
from porepack.study.stress_scenarios import Scenario, families, make_scenario, stress_dimension

__all__ = [
    "EVENT_BOUND",
    "Failure",
    "StreamResult",
    "StressConfig",
    "StressReport",
    "pack_problems",
    "run_campaign",
    "run_scenario",
]

#: Largest number of fall and roll events a grain's descent may take in a stress pack.
#: (The kernel's own hard limit, `porepack.engines.native.disk_kernel.MAX_EVENTS`, is far
#: larger; a descent above this bound is reported as a failure long before that.)
EVENT_BOUND = 1000


@dataclass(frozen=True, kw_only=True)
class StressConfig:
    """What a stress campaign runs.

    Parameters
    ----------
    streams : int
        Number of streams.
    disks : int
        Disks per stream (the deposition's ``max_grains``, or the sequence length); a
        stream may stop earlier at its target height.
    seed : int
        Campaign seed; stream ``i`` depends only on ``(seed, i)``.
    start : int
        Index of the first stream (to replay part of a campaign).
    tol : float
        Relative tolerance of overlaps and support contacts.
    dim : {2, 3}
        Disks on strips (2) or spheres in boxes (3); ``disks`` then counts spheres.
    """

    streams: int = 10_000
    disks: int = 2000
    seed: int = 0
    start: int = 0
    tol: float = 1e-9
    dim: int = 2

    def __post_init__(self) -> None:
        for name, low in (("streams", 1), ("disks", 2), ("start", 0)):
            object.__setattr__(self, name, check_integer(name, getattr(self, name), low=low))
        object.__setattr__(self, "seed", check_seed(self.seed))
        object.__setattr__(self, "tol", check_positive("tol", self.tol))
        stress_dimension(self.dim)  # InputError for a dim other than 2 or 3

    @property
    def grain(self) -> str:
        """The campaign's grain ("disk" or "sphere")."""
        return stress_dimension(self.dim).grain

    @property
    def grains(self) -> str:
        """The campaign's grains ("disks" or "spheres")."""
        return stress_dimension(self.dim).grains


def pack_problems(
    packing: Packing,
    *,
    height: float,
    max_grains: int | None = None,
    length: int | None = None,
    tol: float = 1e-9,
) -> list[str]:
    """Every invariant a deposited pack breaks, as messages (empty when it is sound).

    Checks: no overlap beyond ``tol`` of the smaller radius, every support contact closes
    to ``tol`` and two disk supports straddle the disk (spheres: the rule of
    `check_packing`), finite numbers, x in ``[0, L)`` (spheres: x and y, and ``z >= r``),
    the stop rule (``"height"``: only the last grain is above ``height``; ``"max_grains"``:
    exactly ``max_grains`` grains, none above; ``"stream_end"``: the whole sequence of
    ``length`` grains, none above) and at most `EVENT_BOUND` events per grain. The
    messages say "disks" or "spheres".

    Parameters
    ----------
    packing : Packing
        The pack.
    height : float
        Target height of the deposition.
    max_grains : int, optional
        The deposition's disk limit.
    length : int, optional
        Length of the given sequence (None for an endless stream).
    tol : float
        Relative tolerance.
    """
    out: list[str] = []
    p = packing
    kind = stress_dimension(p.dim)
    grains, last = kind.grains, kind.grain
    top = p.heights
    if not (np.isfinite(p.centres).all() and np.isfinite(p.r).all()):
        out.append("non-finite coordinate")
    check = check_packing(p)
    if not check.worst_overlap <= tol:
        out.append(f"overlap {check.worst_overlap:.3g} of the smaller radius")
    if not check.worst_support <= tol:
        out.append(f"support residual {check.worst_support:.3g}")
    if check.unsupported.size:
        out.append(f"{check.unsupported.size} unsupported {grains}, first {check.unsupported[0]}")
    if check.outside.size:
        out.append(f"{check.outside.size} {grains} {kind.outside}, first {check.outside[0]}")
    n = p.n
    below = bool(np.all(top[:-1] <= height)) if n else True
    if p.stop == "height":
        if not (n and top[-1] > height and below):
            out.append(f"stop rule: 'height' but the last {last} is not the only one above")
    elif p.stop == "max_grains":
        if n != max_grains or not (below and top[-1] <= height):
            out.append(f"stop rule: 'max_grains' with {n} {grains} (limit {max_grains})")
    elif n != length or not (below and top[-1] <= height):
        out.append(f"stop rule: 'stream_end' with {n} of {length} {grains}")
    if p.events is not None and n and not 1 <= p.events.min() <= p.events.max() <= EVENT_BOUND:
        out.append(
            f"events per {last} in [{p.events.min()}, {p.events.max()}], "
            f"outside [1, {EVENT_BOUND}]"
        )
    return out


@dataclass(frozen=True)
class Failure:
    """A stream that failed: its description and what went wrong."""

    index: int
    family: str
    description: str
    message: str


@dataclass(frozen=True, kw_only=True)
class StreamResult:
    """What one stress stream gave: its grains, worst values, events and failure."""

    index: int
    family: str
    disks: int
    worst_overlap: float
    worst_support: float
    events_sum: int
    events_max: int
    failure: Failure | None


def run_scenario(scenario: Scenario, *, tol: float = 1e-9) -> StreamResult:
    """Deposit one stress stream and check it; any exception is a failure, not raised."""
    worst_overlap = worst_support = 0.0
    events_sum = events_max = n = 0
    message = ""
    try:
        p = scenario.deposit()
        n = p.n
        length = None if scenario.stream is not None else scenario.disks
        problems = pack_problems(
            p, height=scenario.height, max_grains=scenario.disks, length=length, tol=tol
        )
        check = check_packing(p)
        worst_overlap, worst_support = check.worst_overlap, check.worst_support
        if p.events is not None and n:
            events_sum, events_max = int(p.events.sum()), int(p.events.max())
        if scenario.r is not None and not np.array_equal(p.r, scenario.r[:n]):
            problems.append("the pack's radii are not the stream's")
        message = "; ".join(problems)
    except Exception as exc:  # a failure of any kind is the campaign's finding
        message = f"{type(exc).__name__}: {exc}"
    failure = (
        Failure(scenario.index, scenario.family, scenario.describe(), message) if message else None
    )
    return StreamResult(
        index=scenario.index,
        family=scenario.family,
        disks=n,
        worst_overlap=worst_overlap,
        worst_support=worst_support,
        events_sum=events_sum,
        events_max=events_max,
        failure=failure,
    )


@dataclass(frozen=True, kw_only=True)
class StressReport:
    """What a campaign found.

    Attributes
    ----------
    config : StressConfig
        The campaign.
    streams, disks : int
        Streams run and disks deposited in total.
    worst_overlap, worst_support : float
        Largest relative overlap and support residual over all packs.
    worst_overlap_stream, worst_support_stream : int
        The streams they occurred in (-1 when zero).
    events_mean : float
        Mean fall and roll events per disk.
    events_max : int
        Largest events of one disk.
    per_family : dict
        ``{family: (streams, disks)}``.
    failures : tuple of Failure
        Every failed stream.
    seconds : float
        Wall time of the campaign.
    sound_disks : int
        Disks (spheres) of the streams that did not fail.
    sound_worst_overlap, sound_worst_support : float
        The worst values over the streams that did not fail.
    """

    config: StressConfig
    streams: int
    disks: int
    worst_overlap: float
    worst_support: float
    worst_overlap_stream: int
    worst_support_stream: int
    events_mean: float
    events_max: int
    per_family: dict[str, tuple[int, int]]
    failures: tuple[Failure, ...]
    seconds: float
    sound_disks: int = 0
    sound_worst_overlap: float = 0.0
    sound_worst_support: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable record of the report."""
        return {
            "config": {
                "streams": self.config.streams,
                "disks": self.config.disks,
                "seed": self.config.seed,
                "start": self.config.start,
                "tol": self.config.tol,
                "dim": self.config.dim,
            },
            "streams": self.streams,
            "disks": self.disks,
            "worst_overlap": self.worst_overlap,
            "worst_overlap_stream": self.worst_overlap_stream,
            "worst_support": self.worst_support,
            "worst_support_stream": self.worst_support_stream,
            "events_mean": self.events_mean,
            "events_max": self.events_max,
            "per_family": {k: list(v) for k, v in self.per_family.items()},
            "failures": [
                {
                    "index": f.index,
                    "family": f.family,
                    "stream": f.description,
                    "message": f.message,
                }
                for f in self.failures
            ],
            "seconds": self.seconds,
            "sound_disks": self.sound_disks,
            "sound_worst_overlap": self.sound_worst_overlap,
            "sound_worst_support": self.sound_worst_support,
        }


def run_campaign(
    config: StressConfig, *, progress: Callable[[int, int], None] | None = None
) -> StressReport:
    """Run the streams ``config.start`` to ``config.start + config.streams - 1``.

    Parameters
    ----------
    config : StressConfig
        The campaign.
    progress : callable, optional
        Called as ``progress(done, total)`` after each stream.
    """
    start = time.perf_counter()
    disks = events_sum = events_max = 0
    worst_overlap = worst_support = 0.0
    sound_disks = 0
    sound_overlap = sound_support = 0.0
    wo_stream = ws_stream = -1
    per_family = {name: (0, 0) for name in families(config.dim)}
    failures: list[Failure] = []
    for k in range(config.streams):
        index = config.start + k
        try:
            scenario = make_scenario(config.seed, index, config.disks, dim=config.dim)
        except Exception as exc:  # a stream the generator cannot build is a failure too
            failures.append(Failure(index, "?", f"stream {index}", f"{type(exc).__name__}: {exc}"))
            continue
        res = run_scenario(scenario, tol=config.tol)
        disks += res.disks
        events_sum += res.events_sum
        events_max = max(events_max, res.events_max)
        if res.worst_overlap > worst_overlap:
            worst_overlap, wo_stream = res.worst_overlap, index
        if res.worst_support > worst_support:
            worst_support, ws_stream = res.worst_support, index
        streams, disks_done = per_family[res.family]
        per_family[res.family] = (streams + 1, disks_done + res.disks)
        if res.failure is not None:
            failures.append(res.failure)
        else:
            sound_disks += res.disks
            sound_overlap = max(sound_overlap, res.worst_overlap)
            sound_support = max(sound_support, res.worst_support)
        if progress is not None:
            progress(k + 1, config.streams)
    return StressReport(
        config=config,
        streams=config.streams,
        disks=disks,
        worst_overlap=worst_overlap,
        worst_support=worst_support,
        worst_overlap_stream=wo_stream,
        worst_support_stream=ws_stream,
        events_mean=events_sum / disks if disks else 0.0,
        events_max=events_max,
        per_family=per_family,
        failures=tuple(failures),
        seconds=time.perf_counter() - start,
        sound_disks=sound_disks,
        sound_worst_overlap=sound_overlap,
        sound_worst_support=sound_support,
    )
