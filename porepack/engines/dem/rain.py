"""The rain protocol of the DEM engine: grains released at a rate, many in flight at once.

Grain ``i`` of the sequence is released at time ``i / (rate * A)`` (``A = L**(dim - 1)``,
the floor's area; ``rate`` in grains per unit area per unit time), at rest, at its drop
point, ``release_gap`` largest diameters above the highest grain top at that moment
(raised by one largest diameter at a time while it would overlap a grain in flight).
Every grain is dynamic until its top lies more than ``freeze_depth`` largest diameters
below the surface (the lowest column top; a column is raised by a grain when it is first
slower than the rest speed); it is then frozen where it is. Releases stop after the
first grain slower than the rest speed with its centre above ``height`` (or
``max_grains``, or the end of a sequence); the grains released so far then settle. The
rule is the limit of ``rate -> 0`` with infinite friction and no momentum. See
docs/dem-design.md.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from porepack.domain import Box, Strip
from porepack.engines.dem.band import Band
from porepack.engines.dem.collective import _hold, _Pile
from porepack.engines.dem.frozen import CLOCK_EVERY, DemResult, RestCriterion, Source
from porepack.engines.dem.material import Material, contact_time, normal_damping, stiffness
from porepack.engines.dem.session import LammpsSession

__all__ = ["replay_rain"]

_BLOCK = 256


def _release_height(pile: _Pile, x: np.ndarray, radii: np.ndarray, drop: np.ndarray,
                    r: float, base: float, step: float) -> float:  # fmt: skip
    """Lowest of ``base, base + step, ...`` at which a grain at ``drop`` overlaps none of
    the grains at ``x``."""
    z = base
    if radii.size == 0:
        return z
    d = pile.band.domain.minimum_image(x[:, :-1] - drop)
    rho2 = (d * d).sum(axis=1)
    while True:
        dz = x[:, -1] - z
        if ((rho2 + dz * dz) > (radii + r) ** 2).all():
            return z
        z += step


def replay_rain(
    source: Source,
    *,
    domain: Strip | Box,
    rmax: float,
    height: float,
    max_grains: int,
    length: int | None,
    material: Material,
    rest: RestCriterion,
    rate: float,
    freeze_depth: float = 1.0,
    release_gap: float = 1.0,
    hold_time: float = 0.0,
) -> DemResult:
    """Rain ``source`` onto ``domain`` (scene units) at ``rate`` grains per unit area per
    unit time; ``rest_centres`` hold each grain's centre when it was first at rest."""
    dim, dmax = domain.dim, 2.0 * rmax
    kn = stiffness(material, dim=dim, rmax=rmax, dynamic_depth=freeze_depth * dmax + dmax)
    gamma_roll = material.tangential_damping * normal_damping(material, kn, 1.0)
    interval = 1.0 / (rate * domain.width ** (dim - 1))
    band = Band(domain=domain, rmax=rmax)
    radii: list[float] = []
    final: list[np.ndarray] = []
    rest_at: dict[int, np.ndarray] = {}
    clocks: list[float] = []
    clock, cpu = time.perf_counter(), time.process_time()
    stop, released, t, next_release, exhausted = "stream_end", 0, 0.0, 0.0, False
    pending: list[tuple[np.ndarray, float]] = []
    with LammpsSession(
        dim=dim, width=domain.width, top=min(height, 20.0 * rmax) + 12.0 * rmax,
        material=material, kn=kn, gamma_roll=gamma_roll, skin=rest.skin * rmax, bottom=-rmax,
    ) as session:  # fmt: skip
        pile = _Pile(session, band, rmax)
        dt, rmin, releasing, calm = 0.0, np.inf, True, 0
        while True:
            x, speed = pile.positions()
            # grains now at rest for the first time raise the surface
            for k, g in enumerate(pile.grains):
                if g not in rest_at and speed[k] < rest.rest_speed:
                    rest_at[g] = x[k].copy()
                    band.raise_columns(x[k], radii[g])
                    if releasing and x[k][-1] > height:
                        stop, releasing = "height", False
            dyn_r = np.array([radii[g] for g in pile.grains])
            keep = (x[:, -1] + dyn_r >= band.surface() - freeze_depth * dmax) | np.array(
                [g not in rest_at for g in pile.grains], dtype=bool
            )
            for g, c in zip(pile.grains, x, strict=True):
                final[g] = c
            if not keep.all():
                pile.freeze(keep, x, dyn_r)
                low = min((final[g][-1] - radii[g] for g in pile.grains), default=0.0)
                pile.prune(low - 2.0 * dmax)
                x, speed = pile.positions()
                dyn_r = np.array([radii[g] for g in pile.grains])
            while releasing and t >= next_release:
                if not pending and not exhausted:
                    count = _BLOCK if length is None else min(_BLOCK, length - released)
                    if count <= 0:
                        exhausted = True
                    else:
                        cols = source(released, count)
                        drops = np.stack(cols[: dim - 1], axis=-1)
                        pending = [(drops[k], float(cols[dim - 1][k])) for k in range(count)]
                        pending.reverse()
                if not pending:
                    releasing = False
                    break
                drop, r = pending.pop()
                if r < rmin:  # two dynamic grains: m_eff is at least half the smaller mass
                    rmin = r
                    dt = material.dt_fraction * contact_time(material, kn, 0.5 * r**dim, rmax)
                # above the highest top of the grains at rest, clear of those in flight
                top = band.top()
                z = _release_height(pile, x, dyn_r, drop, r, top + release_gap * dmax + r, dmax)
                session.raise_top(z + 4.0 * rmax)
                g = len(radii)
                radii.append(r)
                final.append(np.append(drop, z))
                pile.add(g, np.append(drop, z), r)
                x = np.vstack([x, np.append(drop, z)])
                dyn_r = np.append(dyn_r, r)
                released += 1
                next_release += interval
                if released % CLOCK_EVERY == 0:
                    clocks.append(time.perf_counter() - clock)
                if released >= max_grains:
                    stop, releasing = "max_grains", False
            if not releasing:
                calm = calm + 1 if float(speed.max(initial=0.0)) < rest.rest_speed else 0
                if calm >= rest.calm_checks or t > next_release + rest.max_time:
                    break
            if not pile.grains:
                break
            steps = max(1, round(rest.check_time / dt))
            session.timestep(dt)
            session.run(steps)
            t += steps * dt
        seconds, cpu_seconds = time.perf_counter() - clock, time.process_time() - cpu
        held = _hold(pile, radii, hold_time, session, band)
        x, _ = pile.positions()
        for g, c in zip(pile.grains, x, strict=True):
            final[g] = c
        total_steps = session.steps
    centres = np.array(final).reshape(-1, dim)
    centres[:, :-1] = domain.wrap(centres[:, :-1])
    never = [g for g in range(len(radii)) if g not in rest_at]
    rest_centres = np.array([rest_at.get(g, centres[g]) for g in range(len(radii))])
    info: dict[str, Any] = {
        "kn": kn, "steps": total_steps, "unsettled": len(never), "seconds": seconds,
        "cpu_seconds": cpu_seconds, "clock_every": CLOCK_EVERY, "clock": clocks,
        "rate": rate, "time": t, "freeze_depth": freeze_depth,
        "material": material.to_dict(), "rest": rest.__dict__.copy(), **held,
    }  # fmt: skip
    return DemResult(
        centres=centres, radii=np.array(radii), stop=stop, unsettled=never, info=info,
        rest_centres=rest_centres.reshape(-1, dim),
    )  # fmt: skip
