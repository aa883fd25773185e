"""The collective protocol of the DEM engine: settled grains stay dynamic near the surface.

Each grain of the sequence is released at rest just above its first contact (with the
frozen grains and the dynamic ones where they are now) and the drop ends when every
dynamic grain is at rest. A dynamic grain whose top lies more than ``freeze_depth``
largest diameters below the surface (the lowest column top, columns raised by each grain
where it first came to rest) is then frozen where it is. LAMMPS holds the dynamic grains
and the frozen ones up to two largest diameters below the lowest of them. See
docs/dem-design.md.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from porepack.domain import Box, Strip
from porepack.engines.dem.band import Band
from porepack.engines.dem.frozen import _BLOCK, CLOCK_EVERY, DemResult, RestCriterion, Source
from porepack.engines.dem.material import Material, contact_time, normal_damping, stiffness
from porepack.engines.dem.session import LammpsSession
from porepack.engines.grain_index import fall_height

__all__ = ["replay_collective"]


class _Pile:
    """The dynamic grains (stream numbers, LAMMPS ids) and the frozen base in LAMMPS."""

    def __init__(self, session: LammpsSession, band: Band, rmax: float) -> None:
        self.session = session
        self.band = band
        self.rmax = rmax
        self.grains: list[int] = []  # stream numbers of the dynamic grains
        self.ids: list[int] = []  # their LAMMPS ids
        self.base: dict[int, int] = {}  # band number -> LAMMPS id of frozen grains held

    def positions(self) -> tuple[np.ndarray, np.ndarray]:
        """Centres and speeds of the dynamic grains."""
        if not self.ids:
            return np.zeros((0, self.band.dim)), np.zeros(0)
        x, v, _ = self.session.state(np.array(self.ids, dtype=np.int64))
        return x, np.sqrt((v * v).sum(axis=1))

    def add(self, grain: int, centre: np.ndarray, r: float) -> None:
        """A new dynamic grain."""
        self.grains.append(grain)
        self.ids.append(self.session.add(centre, r, group="mobile"))

    def freeze(self, keep: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> list[int]:
        """Freeze the dynamic grains not in ``keep`` (a mask) where they are; their stream
        numbers. Frozen grains join the band and stay in LAMMPS as settled grains."""
        gone = [k for k in range(len(self.grains)) if not keep[k]]
        ids = [self.ids[k] for k in gone]
        self.session.regroup(ids, "settled")
        for k in gone:
            self.base[self.band.add(centres[k], float(radii[k]))] = self.ids[k]
        frozen = [self.grains[k] for k in gone]
        self.grains = [g for g, k in zip(self.grains, keep, strict=True) if k]
        self.ids = [i for i, k in zip(self.ids, keep, strict=True) if k]
        return frozen

    def prune(self, floor: float) -> None:
        """Delete from LAMMPS the frozen grains whose top lies below ``floor``."""
        c, r = self.band.centres, self.band.radii
        drop = [j for j in self.base if c[j, -1] + r[j] < floor]
        self.session.delete(self.base.pop(j) for j in drop)


def replay_collective(
    source: Source,
    *,
    domain: Strip | Box,
    rmax: float,
    height: float,
    max_grains: int,
    length: int | None,
    material: Material,
    rest: RestCriterion,
    freeze_depth: float = 1.0,
    hold_time: float = 0.0,
) -> DemResult:
    """Replay ``source`` on ``domain`` (scene units) with the grains near the surface
    dynamic. Stop rule as `replay_frozen`; ``rest_centres`` are filled."""
    dim = domain.dim
    dmax = 2.0 * rmax
    depth = freeze_depth * dmax
    kn = stiffness(material, dim=dim, rmax=rmax, dynamic_depth=depth + dmax)
    gamma_roll = material.tangential_damping * normal_damping(material, kn, 1.0)
    band = Band(domain=domain, rmax=rmax)
    final: list[np.ndarray] = []
    rest_centres: list[np.ndarray] = []
    radii: list[float] = []
    unsettled: list[int] = []
    clocks: list[float] = []
    clock, cpu = time.perf_counter(), time.process_time()
    stop = "stream_end"
    with LammpsSession(
        dim=dim, width=domain.width, top=min(height, 20.0 * rmax) + 8.0 * rmax,
        material=material, kn=kn, gamma_roll=gamma_roll, skin=rest.skin * rmax,
        bottom=-rmax,
    ) as session:  # fmt: skip
        pile = _Pile(session, band, rmax)
        i, done = 0, False
        while not done:
            count = _BLOCK if length is None else min(_BLOCK, length - i)
            if count <= 0:
                break
            cols = source(i, count)
            drops = np.stack(cols[: dim - 1], axis=-1)
            for k in range(count):
                r = float(cols[dim - 1][k])
                radii.append(r)
                final.append(np.zeros(dim))
                x, _ = pile.positions()
                dyn_r = np.array([radii[g] for g in pile.grains])
                z0 = max(
                    band.start_height(drops[k], r), fall_height(domain, x, dyn_r, drops[k], r)
                )
                start = np.append(drops[k], z0 + rest.start_gap * r)
                session.raise_top(float(start[-1]) + 4.0 * rmax)
                pile.add(i, start, r)
                rmin = min(radii[g] for g in pile.grains)
                dt = material.dt_fraction * contact_time(material, kn, 0.5 * rmin**dim, rmax)
                session.timestep(dt)
                settled, x = _settle(pile, dt, rest)
                if not settled:
                    unsettled.append(i)
                here = x[-1].copy()
                here[:-1] = domain.wrap(here[:-1])
                rest_centres.append(here)
                band.raise_columns(here, r)
                dyn_r = np.array([radii[g] for g in pile.grains])
                keep = x[:, -1] + dyn_r >= band.surface() - depth
                keep[-1] = True  # the grain just dropped stays dynamic for one drop
                for g, c in zip(pile.grains, x, strict=True):
                    final[g] = c
                pile.freeze(keep, x, dyn_r)
                if pile.grains:
                    low = float(min(final[g][-1] - radii[g] for g in pile.grains))
                    pile.prune(low - 2.0 * dmax)
                i += 1
                if i % CLOCK_EVERY == 0:
                    clocks.append(time.perf_counter() - clock)
                if here[-1] > height:
                    stop, done = "height", True
                elif i >= max_grains:
                    stop, done = "max_grains", True
                if done:
                    break
        seconds, cpu_seconds = time.perf_counter() - clock, time.process_time() - cpu
        held = _hold(pile, radii, hold_time, session, band)
        x, _ = pile.positions()
        for g, c in zip(pile.grains, x, strict=True):
            final[g] = c
        steps = session.steps
    centres = np.array(final).reshape(-1, dim)
    centres[:, :-1] = domain.wrap(centres[:, :-1])
    info: dict[str, Any] = {
        "kn": kn, "steps": steps, "unsettled": len(unsettled), "seconds": seconds,
        "cpu_seconds": cpu_seconds, "clock_every": CLOCK_EVERY, "clock": clocks,
        "freeze_depth": freeze_depth, "dynamic_at_end": len(pile.grains),
        "material": material.to_dict(), "rest": rest.__dict__.copy(), **held,
    }  # fmt: skip
    return DemResult(
        centres=centres,
        radii=np.array(radii),
        stop=stop,
        unsettled=unsettled,
        info=info,
        rest_centres=np.array(rest_centres).reshape(-1, dim),
    )


def _settle(pile: _Pile, dt: float, rest: RestCriterion) -> tuple[bool, np.ndarray]:
    """Run until every dynamic grain is slower than the rest speed at ``calm_checks``
    checks in a row (or ``max_time``); whether they were, and their centres."""
    steps = max(1, round(rest.check_time / dt))
    calm, t = 0, 0.0
    x, _ = pile.positions()
    while t < rest.max_time:
        pile.session.run(steps)
        t += steps * dt
        x, speed = pile.positions()
        calm = calm + 1 if float(speed.max()) < rest.rest_speed else 0
        if calm >= rest.calm_checks:
            return True, x
    return False, x


def _hold(
    pile: _Pile, radii: list[float], hold_time: float, session: LammpsSession, band: Band
) -> dict[str, Any]:
    """Hold the dynamic grains ``hold_time`` with nothing added; their creep in radii."""
    if hold_time <= 0 or not pile.grains:
        return {}
    before, _ = pile.positions()
    session.run(max(1, round(hold_time / float(session.lmp.extract_global("dt")))))
    after, _ = pile.positions()
    d = after - before
    d[:, :-1] = band.domain.minimum_image(d[:, :-1])
    creep = np.sqrt((d * d).sum(axis=1)) / np.array([radii[g] for g in pile.grains])
    return {
        "hold_grains": len(pile.grains),
        "hold_time": float(hold_time),
        "hold_creep_median": float(np.median(creep)),
        "hold_creep_max": float(creep.max()),
    }
