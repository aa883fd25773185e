"""What the physics replays (pymunk for disks, Bullet for spheres) share.

Both engines drop the particles of a stream one by one into a physics scene, block by
block, record where each came to rest, warn when some never did, and check their
parameters the same way. The scene itself (the physics) is each engine's own.
"""

from __future__ import annotations

import heapq
import math
import time
import warnings
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass, field, fields
from typing import Any, ClassVar, Protocol, TypeVar

import numpy as np

from porepack.checks import check_integer, check_max_grains, check_number, check_positive
from porepack.engines.base import EngineRun
from porepack.errors import InputError
from porepack.packing import Packing
from porepack.stream import BLOCK_SIZE, ParticleStream

__all__ = [
    "ReplayConfig",
    "ReplayInput",
    "ReplayScene",
    "ReplayTrace",
    "Source",
    "config_from_params",
    "engine_run",
    "pop_buried",
    "replay_blocks",
    "warn_unsettled",
]

#: ``source(start, count)``: the next ``count`` particles from ``start`` as arrays, the
#: drop coordinates first, then the radii, then the tie-break (disks: ``x, r, tie``;
#: spheres: ``x, y, r, theta``).
Source = Callable[[int, int], tuple[np.ndarray, ...]]

Config = TypeVar("Config", bound="ReplayConfig")


class ReplayConfig:
    """Checks and serialisation shared by the frozen parameter dataclasses of the replays.

    A subclass names its engine in ``engine`` (the messages say ``"<engine> parameter
    ..."``) and the parameters that may be infinite and serialise as None in
    ``inf_as_none``.
    """

    engine: ClassVar[str]
    inf_as_none: ClassVar[tuple[str, ...]] = ()
    __dataclass_fields__: ClassVar[dict[str, Any]]  # a subclass is a dataclass
    dt: float
    max_time: float

    def check(self, name: str, ok: Callable[[float], bool], rule: str) -> None:
        """Raise `InputError` unless parameter ``name`` is a number, not NaN, with ``ok``."""
        value = getattr(self, name)
        number = check_number(f"{self.engine} parameter {name}", value)
        if math.isnan(number) or not ok(number):
            raise InputError(f"{self.engine} parameter {name} = {value!r} is invalid; {rule}")

    def check_counts(self, *names: str) -> None:
        """Raise `InputError` unless every named parameter is an integer >= 1."""
        for name in names:
            check_integer(f"{self.engine} parameter {name}", getattr(self, name), low=1)

    def check_max_time(self) -> None:
        """Raise `InputError` if ``max_time`` is shorter than one rest check ``dt``."""
        if self.max_time < self.dt:
            raise InputError(
                f"{self.engine} parameter max_time = {self.max_time!r} is shorter than dt = "
                f"{self.dt!r}; give max_time >= dt"
            )

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The parameter names."""
        return tuple(f.name for f in fields(cls))

    def to_dict(self) -> dict[str, Any]:
        """The parameters as a JSON-serialisable dict (infinite depths as None)."""
        d = asdict(self)
        for name in self.inf_as_none:
            if math.isinf(d[name]):
                d[name] = None
        return d


def config_from_params(config: type[Config], params: dict[str, Any]) -> Config:
    """A ``config`` with the given parameters (the rest default); unknown names are an error."""
    unknown = sorted(set(params) - set(config.names()))
    if unknown:
        raise InputError(
            f"unknown {config.engine} parameter(s) {', '.join(unknown)}; known: "
            f"{', '.join(config.names())}"
        )
    return config(**params)


@dataclass(frozen=True)
class ReplayInput:
    """The particles of one replay, where it stops, and what its pack records of them.

    ``unit`` (the mean radius) is the length unit of the scene; ``rmax`` the largest
    radius; ``length`` the number of particles of a given sequence (None for a stream).
    """

    source: Source
    length: int | None
    height: float
    max_grains: int
    unit: float
    rmax: float
    psd: Any = None
    seed: int | None = None

    @classmethod
    def of_stream(
        cls, stream: ParticleStream, *, height: float, max_grains: int | None
    ) -> ReplayInput:
        """The particles of ``stream``, in units of its PSD's mean radius."""
        psd = stream.psd
        return cls(
            source=stream.take,
            length=None,
            height=check_positive("height", height),
            max_grains=check_max_grains(max_grains),
            unit=float(psd.mean()),
            rmax=float(psd.rmax),
            psd=psd,
            seed=stream.seed,
        )

    @classmethod
    def of_sequence(
        cls, *columns: np.ndarray, height: float, max_grains: int | None
    ) -> ReplayInput:
        """A checked sequence: the coordinate columns, the radii, the tie-breaks.

        The unit is the sequence's mean radius.
        """
        rs = columns[-2]

        def source(start: int, count: int) -> tuple[np.ndarray, ...]:
            sl = slice(start, start + count)
            return tuple(c[sl] for c in columns)

        return cls(
            source=source,
            length=columns[0].size,
            height=check_positive("height", height),
            max_grains=check_max_grains(max_grains),
            unit=float(rs.mean()),
            rmax=float(rs.max()),
        )


@dataclass
class ReplayTrace:
    """What a replay records grain by grain: where each first came to rest (scene units).

    Radii are kept as given (the stream's units); ``clock`` holds the wall-clock time
    since ``start`` after every ``clock_every`` grains.
    """

    start: float
    clock_every: int
    dim: int
    centres: list[tuple[float, ...]] = field(default_factory=list)
    r: list[float] = field(default_factory=list)
    contacts: list[int] = field(default_factory=list)
    settle_time: list[float] = field(default_factory=list)
    unsettled: list[int] = field(default_factory=list)
    clock: list[float] = field(default_factory=list)

    @property
    def n(self) -> int:
        """Grains settled so far."""
        return len(self.r)

    def add(
        self, centre: tuple[float, ...], r: float, contacts: int, settled: bool, t: float
    ) -> None:
        """Record the next grain where it came to rest (or was frozen)."""
        if not settled:
            self.unsettled.append(self.n)
        self.centres.append(centre)
        self.r.append(r)
        self.contacts.append(contacts)
        self.settle_time.append(t)
        if self.n % self.clock_every == 0:
            self.clock.append(time.perf_counter() - self.start)

    def rest(self) -> np.ndarray:
        """The rest centres, shape ``(n, dim)``, in scene units."""
        return np.asarray(self.centres, dtype=float).reshape(self.n, self.dim)


class ReplayScene(Protocol):
    """The physics scene a replay drops grains into."""

    def place(
        self, i: int, point: tuple[float, ...], r: float
    ) -> tuple[tuple[float, ...], int, bool, float]:
        """Drop grain ``i`` at ``point`` and settle it: ``(centre, contacts, settled, time)``."""
        ...

    def after_drop(self, trace: ReplayTrace) -> None:
        """Work once the drop is recorded in ``trace``."""
        ...


def replay_blocks(scene: ReplayScene, trace: ReplayTrace, job: ReplayInput) -> str:
    """Drop the particles of ``job`` block by block; returns the stop reason.

    Coordinates and radii are divided by ``job.unit`` for the scene; the first grain
    resting above ``job.height`` ends the replay.
    """
    source, length, max_grains = job.source, job.length, job.max_grains
    unit = job.unit
    height = job.height / unit
    taken = 0
    while True:
        count = BLOCK_SIZE if length is None else min(BLOCK_SIZE, length - taken)
        count = min(count, max_grains - trace.n)
        if count <= 0:
            return "stream_end" if length is not None and taken == length else "max_grains"
        *coords, rs, _ = source(taken, count)
        taken += count
        scaled = [(c / unit).tolist() for c in coords]
        for *point, r, r_given in zip(*scaled, (rs / unit).tolist(), rs.tolist(), strict=True):
            centre, contacts, settled, t = scene.place(trace.n, tuple(point), r)
            trace.add(centre, r_given, contacts, settled, t)
            scene.after_drop(trace)
            if centre[-1] > height:
                return "height"


def warn_unsettled(
    unsettled: list[int], n: int, max_time: float, *, noun: str, category: type[Warning]
) -> None:
    """Warn (``category``) when grains (``noun``) were frozen before they came to rest.

    Called from an engine's ``_run``, so the warning points at the caller of ``replay``.
    """
    if unsettled:
        warnings.warn(
            f"{len(unsettled)} of {n} {noun}s did not come to rest within max_time = "
            f"{max_time:g} and were frozen where they were (first: {noun} {unsettled[0]})",
            category,
            stacklevel=4,
        )


def pop_buried(
    heap: list[tuple[float, int]], coltop: np.ndarray, depth: float, rmax: float
) -> Iterator[int]:
    """Pop, lowest first, the keys of ``(top, key)`` entries buried below the band.

    An entry is buried when its top lies more than ``depth`` largest diameters
    (``2 rmax``) below the lowest column top; ``depth = inf`` buries none.
    """
    if math.isinf(depth):
        return
    limit = float(coltop.min()) - depth * 2.0 * rmax
    while heap and heap[0][0] < limit:
        yield heapq.heappop(heap)[1]


def engine_run(
    engine: str,
    trace: ReplayTrace,
    packing: Packing,
    seconds: float,
    *,
    config: ReplayConfig,
    unit: float,
    steps: int,
    removed: int,
    engine_info: dict[str, Any],
    rest_centres: np.ndarray | None,
    last_info: dict[str, Any] | None = None,
) -> EngineRun:
    """The `EngineRun` of a replay; ``info`` holds the parameters, the unit, the physics
    steps, every grain's settle time, the statics removed below the band, then
    ``engine_info``, the wall clock of the trace, and ``last_info``."""
    return EngineRun(
        engine=engine,
        packing=packing,
        seconds=seconds,
        unsettled=np.asarray(trace.unsettled, dtype=np.int64),
        contacts=np.asarray(trace.contacts, dtype=np.int64),
        info={
            "config": config.to_dict(),
            "unit": unit,
            "steps": steps,
            "settle_time": np.asarray(trace.settle_time),
            "removed_statics": removed,
            **engine_info,
            "clock_every": trace.clock_every,
            "clock": trace.clock,
            **(last_info or {}),
        },
        rest_centres=rest_centres,
    )
