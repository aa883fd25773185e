"""The frozen protocol of the DEM engine: only the falling grain moves.

Each grain of the sequence is released at rest just above its first contact, integrated
by LAMMPS until it is at rest (or ``max_time``), and then frozen where it stopped
(`fix freeze`, its pairs with other frozen grains excluded). Settled grains buried deeper
than ``band_depth`` largest diameters below the surface are deleted from LAMMPS in
batches. The drop loop is the replay base's (`porepack.engines.replay.replay_blocks`):
`_FrozenScene` is the DEM's `ReplayScene` (its rest test counts ``calm_checks`` checks of
``check_time``; its hold is `hold_band`). See docs/dem-design.md.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from porepack.domain import Box, Strip
from porepack.engines.dem.band import Band
from porepack.engines.dem.hold import hold_band
from porepack.engines.dem.material import (
    Material,
    contact_time,
    normal_damping,
    stiffness,
)
from porepack.engines.dem.session import LammpsSession
from porepack.engines.replay import ReplayScene, ReplayTrace, replay_blocks
from porepack.engines.replay_config import ReplayConfig, ReplayInput

__all__ = ["DemResult", "RestCriterion", "replay_frozen"]

#: ``source(start, count)``: the drop coordinates (``dim - 1`` arrays), then the radii,
#: then the tie-break, of particles ``start .. start + count - 1`` (scene units).
Source = Callable[[int, int], tuple[np.ndarray, ...]]

_BLOCK = 256

#: The run's ``info["clock"]`` holds the wall-clock time after every this many grains.
CLOCK_EVERY = 100


@dataclass(frozen=True, kw_only=True)
class RestCriterion:
    """When a moving grain is at rest, and how a drop starts (scene units)."""

    start_gap: float = 0.02
    check_time: float = 0.2
    rest_speed: float = 1e-3
    rest_move: float = 1e-3
    calm_checks: int = 2
    max_time: float = 100.0
    band_depth: float = 3.0
    skin: float = 0.2


@dataclass
class DemResult:
    """Centres ``(n, dim)`` and radii (scene units) of the replayed grains, and what was
    measured on the way; ``rest_centres`` (collective protocol) where each first came to
    rest."""

    centres: np.ndarray
    radii: np.ndarray
    stop: str
    unsettled: list[int] = field(default_factory=list)
    info: dict[str, Any] = field(default_factory=dict)
    rest_centres: np.ndarray | None = None


class _LocalScene:
    """The settled grains LAMMPS holds: those a grain moving near a point can touch.

    Around horizontal point ``p`` and height ``h`` the scene holds the settled grains of
    the band within ``reach = r + 2 rmax`` of ``p`` whose top lies above ``h - reach``.
    It stays valid while the moving grain is within ``rmax / 2`` of ``p`` horizontally,
    above ``h - rmax / 2`` and slower than ``rmax / 2`` per check: every grain it can
    touch before the next check (within ``r + rmax`` of its centre) is then present.
    """

    def __init__(self, session: LammpsSession, band: Band, rmax: float) -> None:
        self.session = session
        self.band = band
        self.rmax = rmax
        self.present: dict[int, int] = {}  # grain number -> LAMMPS id
        self.point = np.zeros(band.dim - 1)
        self.height = 0.0
        self.rebuilds = 0

    def centre_on(self, centre: np.ndarray, r: float) -> None:
        """Hold the settled grains a grain of radius ``r`` at ``centre`` can reach."""
        self.point = np.array(centre[:-1], dtype=float)
        self.height = float(centre[-1])
        reach = r + 2.0 * self.rmax
        want = self.band.near(self.point, reach, self.height - reach).tolist()
        keep = {j: self.present.pop(j) for j in want if j in self.present}
        self.session.delete(self.present.values())
        new = [j for j in want if j not in keep]
        ids = self.session.add_many(self.band.centres[new], self.band.radii[new], group="settled")
        keep.update(zip(new, ids, strict=True))
        self.present = keep
        self.rebuilds += 1

    def valid(self, centre: np.ndarray, travel: float) -> bool:
        """Whether the scene holds every grain a grain at ``centre`` can touch before it
        has moved by ``travel``."""
        half = 0.5 * self.rmax
        d = self.band.domain.minimum_image(centre[:-1] - self.point)
        near = (d * d).sum() < half**2 and centre[-1] > self.height - half
        return bool(near and travel < half)


@dataclass(frozen=True)
class _FrozenConfig(ReplayConfig):
    """The rest test of the replay base in the DEM's terms: a check every ``check_time``
    (``dt``), at rest after ``calm_checks`` calm checks (counted by the scene, so
    ``rest_time`` is 0), given up on after ``max_time``."""

    engine: ClassVar[str] = "lammps"
    dt: float
    max_time: float
    rest_time: float
    start_gap: float


@dataclass(kw_only=True)
class _FrozenScene(ReplayScene):
    """The frozen protocol on the replay base: one LAMMPS session, the falling grain
    integrated over the local scene of settled grains (`_LocalScene`), frozen where it
    rests. The band's index is the scene's."""

    material: Material
    rest: RestCriterion
    hold_for: float
    height: float
    band: Band = field(init=False)
    kn: float = field(init=False)
    worst: float = 0.0
    held: dict[str, Any] = field(default_factory=dict)
    clocks: dict[str, list[float]] = field(default_factory=dict)
    _session: LammpsSession = field(init=False)
    _local: _LocalScene = field(init=False)
    _state: tuple[int, float, int, int, bool, np.ndarray] = field(init=False)
    _bury: bool = False
    _clock: tuple[float, float] = (0.0, 0.0)
    _seconds: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        super().__post_init__()
        self.band = Band(domain=self.domain, rmax=self.rmax, index=self.index)
        self.kn = stiffness(self.material, dim=self.domain.dim, rmax=self.rmax)
        self.clocks = {"clock": [], "cpu_clock": [], "step_clock": []}

    def build(self) -> None:
        rmax, material = self.rmax, self.material
        gamma_roll = material.tangential_damping * normal_damping(material, self.kn, 1.0)
        top = min(self.height, 20.0 * rmax) + 8.0 * rmax
        self._session = LammpsSession(
            dim=self.domain.dim, width=self.domain.width, top=top, material=material,
            kn=self.kn, gamma_roll=gamma_roll, skin=self.rest.skin * rmax, bottom=-rmax,
        ).__enter__()  # fmt: skip
        self._local = _LocalScene(self._session, self.band, rmax)
        self._clock = (time.perf_counter(), time.process_time())

    def start_height(self, point: Sequence[float], r: float) -> float:
        """The base's start height, after the grains the last one buried left the band
        (not after the last grain: the hold test starts from the band it left)."""
        if self._bury:
            self.band.pop_buried(self.rest.band_depth)
            self._bury = False
        return self.band.start_height(np.asarray(point, dtype=float), r)

    def release(self, i: int, centre: tuple[float, ...], r: float) -> None:
        start = np.asarray(centre, dtype=float)
        session = self._session
        session.raise_top(float(start[-1]) + 4.0 * self.rmax)
        self._local.centre_on(start, r)
        ident = session.add(start, r, group="mobile")
        # one moving grain: every contact's m_eff is its own mass
        dt = self.material.dt_fraction * contact_time(
            self.material, self.kn, r**self.domain.dim, self.rmax
        )
        session.timestep(dt)
        steps = max(1, round(self.rest.check_time / dt))
        prev, _, _ = session.state(np.array([ident]))
        self._state = (ident, r, steps, 0, False, prev[0])

    def advance(self) -> None:
        ident, r, steps, calm, _, prev = self._state
        rest, session = self.rest, self._session
        session.run(steps)
        x, v, _ = session.state(np.array([ident]))
        # the centre's speed only: a grain may spin about a contact normal where it rests
        speed = float(np.sqrt((v * v).sum()))
        if not self._local.valid(x[0], speed * rest.check_time):
            self._local.centre_on(x[0], r)
        d = x[0] - prev
        d[:-1] = self.domain.minimum_image(d[:-1])
        still = speed < rest.rest_speed and float(np.sqrt((d * d).sum())) < rest.rest_move * r
        self._state = (ident, r, steps, calm + 1 if still else 0, still, x[0])

    def still(self) -> bool:
        return self._state[4]

    def supported(self) -> bool:
        return self._state[3] >= self.rest.calm_checks

    def contacts(self) -> int:
        _, r, _, _, _, x = self._state
        near = self.index.near(x[:-1], r)
        gap = self.index.distance(self.index.pos[near], x) - self.index.rad[near] - r
        return int((gap < 0.0).sum()) + int(x[-1] < r)

    def read(self) -> tuple[float, ...]:
        centre = np.array(self._state[5], dtype=float)
        centre[:-1] = self.domain.wrap(centre[:-1])
        return tuple(float(c) for c in centre)

    def keep(self, i: int, centre: tuple[float, ...], r: float) -> None:
        self._session.delete([self._state[0]])
        self.band.add(np.asarray(centre), r)
        self.worst = max(self.worst, self.band.worst_overlap(i))
        self._bury = True
        if self.index.count % CLOCK_EVERY == 0:
            self.clocks["clock"].append(time.perf_counter() - self._clock[0])
            self.clocks["cpu_clock"].append(time.process_time() - self._clock[1])
            self.clocks["step_clock"].append(self._session.steps)

    def hold(self) -> np.ndarray | None:
        """The DEM's own hold test (`hold_band`); its statistics go to `info`."""
        self._seconds = (
            time.perf_counter() - self._clock[0], time.process_time() - self._clock[1]
        )  # fmt: skip
        rest = self.rest
        self.held = hold_band(
            self._session, self.band, material=self.material, kn=self.kn, rmax=self.rmax,
            check_time=rest.check_time, rest_speed=rest.rest_speed, max_time=rest.max_time,
            hold_time=self.hold_for,
        )  # fmt: skip
        self.steps = self._session.steps
        return None

    def close(self) -> None:
        if hasattr(self, "_session"):
            self._session.close()


def replay_frozen(
    source: Source,
    *,
    domain: Strip | Box,
    rmax: float,
    height: float,
    max_grains: int,
    length: int | None,
    material: Material,
    rest: RestCriterion,
    hold_time: float = 0.0,
) -> DemResult:
    """Replay ``source`` on ``domain`` (scene units) with only the falling grain moving,
    by the drop loop of the replay base (`replay_blocks`).

    Stops after the first grain whose centre comes to rest above ``height``, after
    ``max_grains`` grains, or at the end of a sequence of ``length`` particles. With
    ``hold_time > 0`` the hold test (`hold_band`) follows; its statistics go to ``info``.
    """
    cfg = _FrozenConfig(
        dt=rest.check_time, max_time=rest.max_time, rest_time=0.0, start_gap=rest.start_gap
    )
    scene = _FrozenScene(
        cfg=cfg, domain=domain, rmax=rmax, material=material, rest=rest, hold_for=hold_time,
        height=height,
    )  # fmt: skip
    trace = ReplayTrace(start=time.perf_counter(), clock_every=CLOCK_EVERY, dim=domain.dim)
    job = ReplayInput(
        source=source, length=length, height=height, max_grains=max_grains, unit=1.0,
        rmax=rmax,
    )  # fmt: skip
    try:
        scene.build()
        stop = replay_blocks(scene, trace, job)
        scene.hold()
    finally:
        scene.close()
    band, n = scene.band, scene.band.n
    return DemResult(
        centres=band.centres[:n].copy(),
        radii=band.radii[:n].copy(),
        stop=stop,
        unsettled=list(trace.unsettled),
        info={
            "kn": scene.kn,
            "steps": scene.steps,
            "scene_rebuilds": scene._local.rebuilds,
            "worst_overlap": scene.worst,
            "unsettled": len(trace.unsettled),
            "seconds": scene._seconds[0],
            "clock_every": CLOCK_EVERY,
            **scene.clocks,
            "cpu_seconds": scene._seconds[1],
            "material": material.to_dict(),
            "rest": rest.__dict__.copy(),
            **scene.held,
        },
    )
