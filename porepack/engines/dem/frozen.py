"""The frozen protocol of the DEM engine: only the falling grain moves.

Each grain of the sequence is released at rest just above its first contact, integrated
by LAMMPS until it is at rest (or ``max_time``), and then frozen where it stopped
(`fix freeze`, its pairs with other frozen grains excluded). Settled grains buried deeper
than ``band_depth`` largest diameters below the surface are deleted from LAMMPS in
batches. See docs/dem-design.md.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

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


def _drop_at_rest(
    session: LammpsSession,
    ident: int,
    r: float,
    dt: float,
    rest: RestCriterion,
    scene: _LocalScene,
) -> tuple[np.ndarray, bool, float]:
    """Run until grain ``ident`` is at rest; its centre, whether it rested, the time."""
    steps = max(1, round(rest.check_time / dt))
    ids = np.array([ident])
    domain = scene.band.domain
    prev, _, _ = session.state(ids)
    calm, t = 0, 0.0
    while t < rest.max_time:
        session.run(steps)
        t += steps * dt
        x, v, _ = session.state(ids)
        # the centre's speed only: a grain may spin about a contact normal where it rests
        speed = float(np.sqrt((v * v).sum()))
        if not scene.valid(x[0], speed * rest.check_time):
            scene.centre_on(x[0], r)
        d = x[0] - prev[0]
        d[:-1] = domain.minimum_image(d[:-1])
        still = speed < rest.rest_speed and float(np.sqrt((d * d).sum())) < rest.rest_move * r
        calm = calm + 1 if still else 0
        prev = x
        if calm >= rest.calm_checks:
            return x[0], True, t
    return prev[0], False, t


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
    """Replay ``source`` on ``domain`` (scene units) with only the falling grain moving.

    Stops after the first grain whose centre comes to rest above ``height``, after
    ``max_grains`` grains, or at the end of a sequence of ``length`` particles. With
    ``hold_time > 0`` the hold test (`hold_band`) follows; its statistics go to ``info``.
    """
    dim = domain.dim
    kn = stiffness(material, dim=dim, rmax=rmax)
    gamma_roll = material.tangential_damping * normal_damping(material, kn, 1.0)
    top = min(height, 20.0 * rmax) + 8.0 * rmax
    band = Band(domain=domain, rmax=rmax)
    unsettled: list[int] = []
    clocks: list[float] = []  # wall-clock seconds after every CLOCK_EVERY grains
    cpu_clocks: list[float] = []  # CPU seconds of this process, likewise
    step_clock: list[int] = []  # time steps so far, likewise
    worst = 0.0
    stop = "stream_end"
    clock = time.perf_counter()
    cpu = time.process_time()
    with LammpsSession(
        dim=dim, width=domain.width, top=top, material=material, kn=kn,
        gamma_roll=gamma_roll, skin=rest.skin * rmax, bottom=-rmax,
    ) as session:  # fmt: skip
        scene = _LocalScene(session, band, rmax)
        i = 0
        done = False
        while not done:
            count = _BLOCK if length is None else min(_BLOCK, length - i)
            if count <= 0:
                break
            cols = source(i, count)
            drops = np.stack(cols[: dim - 1], axis=-1)
            radii = cols[dim - 1]
            for k in range(count):
                r = float(radii[k])
                start = np.append(drops[k], band.start_height(drops[k], r) + rest.start_gap * r)
                session.raise_top(float(start[-1]) + 4.0 * rmax)
                scene.centre_on(start, r)
                ident = session.add(start, r, group="mobile")
                # one moving grain: every contact's m_eff is its own mass
                dt = material.dt_fraction * contact_time(material, kn, r**dim, rmax)
                session.timestep(dt)
                centre, settled, _ = _drop_at_rest(session, ident, r, dt, rest, scene)
                if not settled:
                    unsettled.append(i)
                session.delete([ident])
                band.add(centre, r)
                worst = max(worst, band.worst_overlap(i))
                i += 1
                if i % CLOCK_EVERY == 0:
                    clocks.append(time.perf_counter() - clock)
                    cpu_clocks.append(time.process_time() - cpu)
                    step_clock.append(session.steps)
                if centre[-1] > height:
                    stop, done = "height", True
                elif i >= max_grains:
                    stop, done = "max_grains", True
                if done:
                    break
                band.pop_buried(rest.band_depth)
        seconds, cpu_seconds = time.perf_counter() - clock, time.process_time() - cpu
        held = hold_band(
            session, band, material=material, kn=kn, rmax=rmax, check_time=rest.check_time,
            rest_speed=rest.rest_speed, max_time=rest.max_time, hold_time=hold_time,
        )  # fmt: skip
        steps = session.steps
    n = band.n
    return DemResult(
        centres=band.centres[:n].copy(),
        radii=band.radii[:n].copy(),
        stop=stop,
        unsettled=unsettled,
        info={
            "kn": kn,
            "steps": steps,
            "scene_rebuilds": scene.rebuilds,
            "worst_overlap": worst,
            "unsettled": len(unsettled),
            "seconds": seconds,
            "clock_every": CLOCK_EVERY,
            "clock": clocks,
            "cpu_clock": cpu_clocks,
            "step_clock": step_clock,
            "cpu_seconds": cpu_seconds,
            "material": material.to_dict(),
            "rest": rest.__dict__.copy(),
            **held,
        },
    )
