"""The one base of the physics replays (pymunk in 2D, Bullet and MuJoCo in 3D, and the next).

A physics replay drops the particles of a stream one by one into a physics scene, block by
block, in units of the mean radius: each grain starts ``start_gap`` radii above its first
contact under its drop point, is stepped until it rests (or ``max_time`` passes), is read
back and kept (static, or dynamic in collective settling); the first grain resting above
the height ends the replay. Settled grains are indexed by column (`GrainIndex`), from
which come the exact start height, the column tops and the band below which pieces leave
the scene. The run records where each grain first came to rest (`ReplayTrace`), warns
when some never did, may hold the finished pile still to measure its creep, and returns
the pack with what the engine measured (`EngineRun`).

All of that is written here once. An engine writes two classes:

- a `ReplayScene` subclass, its world: `ReplayScene.build` (floor, walls, solver),
  `ReplayScene.release` (a dynamic grain at rest at its start), `ReplayScene.advance`
  (one ``dt`` of physics), `ReplayScene.still` (its rest test, checked every ``dt``),
  `ReplayScene.contacts` and `ReplayScene.read` (the grain's contacts and wrapped centre),
  `ReplayScene.keep` (the settled grain made static, or left dynamic), and where it
  needs them `ReplayScene.supported`, `ReplayScene.remove_buried`, `ReplayScene.close`,
  `ReplayScene.info` and the collective hooks (`ReplayScene.collective`,
  `ReplayScene.hold_time`, `ReplayScene.dynamic_keys`, `ReplayScene.advance_pack`,
  `ReplayScene.sync_index`);
- a `ReplayEngine` subclass, a frozen dataclass with its ``config`` (a `ReplayConfig`
  dataclass), the dimensions it replays and `ReplayEngine.make_scene`.
"""

from __future__ import annotations

import time
import warnings
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

import numpy as np

from porepack.checks import check_positive, check_sequence, check_sphere_sequence
from porepack.domain import Domain
from porepack.engines.base import EngineRun
from porepack.engines.grain_index import GrainIndex, minimum_image_exact
from porepack.engines.replay_config import ReplayConfig, ReplayInput
from porepack.errors import InputError
from porepack.packing import NONE, Packing
from porepack.stream import BLOCK_SIZE, ParticleStream

__all__ = [
    "ReplayEngine",
    "ReplayScene",
    "ReplayTrace",
    "UnsettledGrainWarning",
    "replay_blocks",
]

#: The check of a given sequence of each dimension: ``(*coordinates, r) -> columns``.
_SEQUENCE_CHECK: dict[int, Callable[..., tuple[np.ndarray, ...]]] = {
    2: check_sequence,
    3: check_sphere_sequence,
}


class UnsettledGrainWarning(UserWarning):
    """Some grains did not come to rest within ``max_time`` and were frozen where they were."""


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


@dataclass(kw_only=True)
class ReplayScene(ABC):
    """The world of one replay, in scene units (the mean radius, ``g = 1``).

    ``domain`` is the stream's domain in scene units, ``rmax`` the largest radius;
    ``index`` holds the settled grains; ``steps`` counts the engine's time steps and
    ``removed`` the grains that left the band. The drop (`place`), the rest loop
    (`run_to_rest`), the band (`drop_buried`) and the hold (`hold`) are written here; the
    module docstring lists what an engine writes.
    """

    cfg: ReplayConfig
    domain: Domain
    rmax: float
    index: GrainIndex = field(init=False)
    steps: int = 0
    removed: int = 0

    def __post_init__(self) -> None:
        self.index = GrainIndex(domain=self.domain, rmax=self.rmax)

    # -- what an engine writes ------------------------------------------------------------

    @abstractmethod
    def build(self) -> None:
        """Make the world: floor, side walls if any, solver settings."""

    @abstractmethod
    def release(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """Put grain ``i`` at rest at ``centre``, dynamic, and start its rest test."""

    @abstractmethod
    def advance(self) -> None:
        """Step the world by one ``dt`` (wrapping what left the domain)."""

    @abstractmethod
    def still(self) -> bool:
        """Whether the drop is still this ``dt`` (the engine's rest test)."""

    @abstractmethod
    def contacts(self) -> int:
        """Contacts of the dropped grain (floor and walls included)."""

    @abstractmethod
    def read(self) -> tuple[float, ...]:
        """The dropped grain's centre, wrapped into the domain."""

    @abstractmethod
    def keep(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """Keep settled grain ``i`` at ``centre``: store it in the index and make it static
        (or leave it dynamic in collective settling)."""

    def supported(self) -> bool:
        """Whether a still drop may rest (asked once it has been still ``rest_time``)."""
        return True

    def remove_buried(self, key: int) -> int:
        """Take the piece ``key`` buried below the band out of the world; returns how many
        grains it held. By default a key is one grain, taken out of the index only."""
        self.index.discard(key)
        return 1

    def close(self) -> None:
        """Release the world (nothing by default)."""
        return

    def info(self) -> dict[str, Any]:
        """The engine's own diagnostics for ``EngineRun.info``."""
        return {}

    @property
    def collective(self) -> bool:
        """Whether settled grains stay dynamic (then they move after they first rested)."""
        return False

    @property
    def hold_time(self) -> float:
        """How long the finished pile is held (0: not held)."""
        return 0.0

    def dynamic_keys(self) -> list[int]:
        """Indices of the settled grains still dynamic (none by default)."""
        return []

    def advance_pack(self) -> None:
        """Step the world by one ``dt`` with nothing dropped (the hold)."""
        self.advance()

    def sync_index(self) -> None:
        """Bring the index's centres of the dynamic grains up to date (nothing by default:
        an engine that keeps them current, or has none)."""
        return

    def creep_norm(self, d: np.ndarray) -> np.ndarray:
        """Lengths of the displacements ``d`` (rows) during the hold."""
        return np.asarray(np.sqrt((d * d).sum(axis=1)))

    # -- written once -----------------------------------------------------------------------

    def start_height(self, point: Sequence[float], r: float) -> float:
        """Centre height where a vertical fall at ``point`` first touches the pack."""
        return self.index.start_height(point, r)

    def place(
        self, i: int, point: tuple[float, ...], r: float
    ) -> tuple[tuple[float, ...], int, bool, float]:
        """Drop grain ``i`` at ``point`` (kept off the walls), run it to rest and keep it.

        Returns ``(centre, contacts, settled, time)``.
        """
        if not self.domain.periodic:
            w = self.domain.width
            point = tuple(min(max(v, r), w - r) for v in point)
        height = self.start_height(point, r) + self.cfg.start_gap * r
        self.release(i, (*point, height), r)
        settled, t = self.run_to_rest()
        contacts = self.contacts()
        centre = self.read()
        self.keep(i, centre, r)
        return centre, contacts, settled, t

    def run_to_rest(self) -> tuple[bool, float]:
        """Advance, checking every ``dt``, until the drop rests or ``max_time`` passes.

        The drop rests once it has been `still` for ``rest_time`` and is `supported`.
        Returns ``(settled, time)``.
        """
        cfg = self.cfg
        quiet = 0.0
        t = 0.0
        while t < cfg.max_time:
            self.advance()
            t += cfg.dt
            if self.still():
                quiet += cfg.dt
                if quiet >= cfg.rest_time and self.supported():
                    return True, t
            else:
                quiet = 0.0
        return False, t

    def drop_buried(self, depth: float) -> None:
        """Take out of the world the pieces buried more than ``depth`` largest diameters
        below the lowest column top (`GrainIndex.buried`)."""
        for key in self.index.buried(depth):
            self.removed += self.remove_buried(key)

    def hold(self) -> np.ndarray | None:
        """Hold the grains still dynamic for `hold_time`, nothing dropped; returns how far
        each moved meanwhile, in radii (minimum image), or None if nothing is held."""
        keys = self.dynamic_keys()
        if self.hold_time <= 0.0 or not keys:
            return None
        index = self.index
        self.sync_index()
        before = index.pos[keys].copy()
        t = 0.0
        while t < self.hold_time:
            self.advance_pack()
            t += self.cfg.dt
        self.sync_index()
        d = index.pos[keys] - before
        h = index.horizontal
        d[:, :h] = minimum_image_exact(self.domain, d[:, :h])
        return np.asarray(self.creep_norm(d) / index.rad[keys])

    def replay(self, trace: ReplayTrace, job: ReplayInput) -> str:
        """Drop the particles of ``job``, recording them in ``trace``; the stop reason."""
        return replay_blocks(self, trace, job)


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
            if centre[-1] > height:
                return "height"


def _dims_text(dims: Sequence[int]) -> str:
    return " and ".join(f"{d}D" for d in dims)


class ReplayEngine(ABC):
    """`replay` and `replay_sequence` of a physics replay, and the run they share.

    A subclass is a frozen dataclass with a ``config`` field and says which dimensions it
    replays (``dims``), what (``replays``, e.g. ``"disks on a strip"``, and the hint for the
    other dimension, ``dimension_hint``), which warning says grains did not rest
    (``unsettled_warning``), how often the run records its clock (``clock_every``), and
    writes `make_scene`.
    """

    config: ReplayConfig
    dims: ClassVar[tuple[int, ...]]
    replays: ClassVar[str]
    dimension_hint: ClassVar[str]
    unsettled_warning: ClassVar[type[UserWarning]] = UnsettledGrainWarning
    clock_every: ClassVar[int] = 1000

    @property
    def name(self) -> str:
        """The engine's registry name (its config's ``engine``)."""
        return self.config.engine

    @abstractmethod
    def make_scene(self, domain: Domain, rmax: float) -> ReplayScene:
        """The world of one replay in ``domain`` (scene units), largest radius ``rmax``."""

    def replay(
        self,
        stream: ParticleStream,
        *,
        height: float,
        max_grains: int | None = None,
    ) -> EngineRun:
        """Replay ``stream`` on its domain until a grain comes to rest above ``height``."""
        domain = stream.domain
        if domain.dim not in self.dims:
            raise InputError(
                f"{self.name} is a {_dims_text(self.dims)} engine and replays "
                f"{self.replays}, not the {domain.grains} of a {domain.kind}; "
                f"{self.dimension_hint}"
            )
        domain.check_width(2.0 * stream.psd.rmax)
        return self._run(
            ReplayInput.of_stream(stream, height=height, max_grains=max_grains), domain
        )

    def replay_sequence(
        self,
        *columns: np.ndarray,
        width: float,
        height: float,
        boundary: str = "periodic",
        max_grains: int | None = None,
    ) -> EngineRun:
        """Replay given drops: the drop coordinates (``x`` on a strip, ``x, y`` in a box),
        then the radii, in the sequence's units (the scene's unit is its mean radius)."""
        dim = len(columns)
        if dim not in self.dims:
            wanted = " or ".join(", ".join(Domain.case(d).axes[:-1]) + " and r" for d in self.dims)
            raise InputError(
                f"{self.name} replays {self.replays}: give {wanted} (got {dim} arrays)"
            )
        domain = Domain.of(dim, check_positive("width", width), boundary)  # type: ignore[arg-type]
        checked = _SEQUENCE_CHECK[dim](*columns, width=domain.width)
        domain.check_width(2.0 * float(checked[-2].max()))
        job = ReplayInput.of_sequence(*checked, height=height, max_grains=max_grains)
        return self._run(job, domain)

    def _run(self, job: ReplayInput, domain: Domain) -> EngineRun:
        """Replay ``job`` on ``domain``: the scene, the drops, the hold, the pack."""
        start_clock = time.perf_counter()
        unit = job.unit
        scene = self.make_scene(replace(domain, width=domain.width / unit), job.rmax / unit)
        trace = ReplayTrace(start=start_clock, clock_every=self.clock_every, dim=domain.dim)
        try:
            scene.build()
            stop = scene.replay(trace, job)
            creep = scene.hold()
            scene.sync_index()
        finally:
            scene.close()
        _warn_unsettled(self, trace, domain.grain)
        packing = _packing(domain, job, trace, scene.index.pos[: trace.n] * unit, stop)
        held: dict[str, Any] = {}
        if creep is not None:
            held = {
                "hold_grains": int(creep.size),
                "hold_creep_median": float(np.median(creep)),
                "hold_creep_max": float(creep.max()),
            }
        rest = None
        if scene.collective:
            rest = _wrapped(domain, trace.rest() * unit)
        return EngineRun(
            engine=self.name,
            packing=packing,
            seconds=time.perf_counter() - start_clock,
            unsettled=np.asarray(trace.unsettled, dtype=np.int64),
            contacts=np.asarray(trace.contacts, dtype=np.int64),
            info={
                "config": self.config.to_dict(),
                "unit": unit,
                "steps": scene.steps,
                "settle_time": np.asarray(trace.settle_time),
                "removed_statics": scene.removed,
                **scene.info(),
                **held,
                "clock_every": trace.clock_every,
                "clock": trace.clock,
            },
            rest_centres=rest,
        )


def _warn_unsettled(engine: ReplayEngine, trace: ReplayTrace, noun: str) -> None:
    """Warn when grains (``noun``) were frozen before they came to rest.

    Called from `ReplayEngine._run`, so the warning points at the caller of ``replay``.
    """
    unsettled = trace.unsettled
    if unsettled:
        warnings.warn(
            f"{len(unsettled)} of {trace.n} {noun}s did not come to rest within max_time = "
            f"{engine.config.max_time:g} and were frozen where they were (first: {noun} "
            f"{unsettled[0]})",
            engine.unsettled_warning,
            stacklevel=4,
        )


def _wrapped(domain: Domain, centres: np.ndarray) -> np.ndarray:
    """``centres`` (rows, the stream's units) with their horizontal coordinates wrapped."""
    h = domain.dim - 1
    centres[:, :h] = np.asarray(domain.wrap(centres[:, :h]))
    return centres


def _packing(
    domain: Domain, job: ReplayInput, trace: ReplayTrace, final: np.ndarray, stop: str
) -> Packing:
    """The pack of a replay: the grains of ``trace`` at their ``final`` centres (rows, the
    stream's units), wrapped into the domain; supports ``NONE`` (contacts are measured)."""
    end = _wrapped(domain, final)
    n, dim = end.shape
    return Packing(
        **dict(zip(domain.axes, end.T, strict=True)),
        r=np.asarray(trace.r),
        support=np.full((n, dim), NONE, dtype=np.int32),
        width=domain.width,
        height=job.height,
        boundary=domain.boundary,
        psd=job.psd,
        seed=job.seed,
        stop=stop,  # type: ignore[arg-type]
    )
