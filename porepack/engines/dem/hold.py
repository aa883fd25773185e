"""The hold test: the top of a finished pack made dynamic and held with nothing added.

The grains of the band (the settled grains within ``band_depth`` largest diameters of
the surface) become dynamic over a frozen base (the grains up to two largest diameters
below them); they settle under their own weight until the largest speed is below the
rest speed (the move this takes is reported), and are then held ``hold_time`` more time
units. How far each moves meanwhile, in radii, is the creep: a DEM pile at rest creeps
less than 1e-3 r (median) and 0.05 r (max).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from porepack.engines.dem.band import Band
from porepack.engines.dem.material import Material, contact_time
from porepack.engines.dem.session import LammpsSession

__all__ = ["hold_band"]


def _moves(band: Band, a: np.ndarray, b: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Distances from ``a`` to ``b`` (minimum image), in radii ``r``."""
    d = b - a
    d[:, :-1] = band.domain.minimum_image(d[:, :-1])
    return np.sqrt((d * d).sum(axis=1)) / r


def hold_band(
    session: LammpsSession,
    band: Band,
    *,
    material: Material,
    kn: float,
    rmax: float,
    check_time: float,
    rest_speed: float,
    max_time: float,
    hold_time: float,
) -> dict[str, Any]:
    """Settle the band's grains dynamic over a frozen base, hold them; the statistics."""
    n, dim = band.n, band.dim
    top = np.flatnonzero(band.in_scene[:n])
    if top.size == 0 or hold_time <= 0:
        return {}
    low = float((band.centres[top, -1] - band.radii[top]).min())
    rest = np.setdiff1d(np.arange(n), top)
    base = rest[band.centres[rest, -1] + band.radii[rest] > low - 4.0 * rmax]
    session.clear()
    session.add_many(band.centres[base], band.radii[base], group="settled")
    r = band.radii[top]
    ids = np.array(session.add_many(band.centres[top], r, group="mobile"))
    # two dynamic grains: m_eff is at least half the smallest mass
    dt = material.dt_fraction * contact_time(material, kn, 0.5 * float(r.min()) ** dim, rmax)
    session.timestep(dt)
    steps = max(1, round(check_time / dt))
    start, _, _ = session.state(ids)
    t = 0.0
    speed = np.inf
    while t < max_time and speed >= rest_speed:
        session.run(steps)
        t += steps * dt
        _, v, _ = session.state(ids)
        speed = float(np.sqrt((v * v).sum(axis=1)).max())
    settled, _, _ = session.state(ids)
    session.run(max(1, round(hold_time / dt)))
    end, _, _ = session.state(ids)
    moved = _moves(band, start, settled, r)
    creep = _moves(band, settled, end, r)
    return {
        "hold_grains": int(top.size),
        "hold_time": float(hold_time),
        "hold_settle_time": t,
        "hold_settle_speed": speed,
        "hold_settle_move_median": float(np.median(moved)),
        "hold_settle_move_max": float(moved.max()),
        "hold_creep_median": float(np.median(creep)),
        "hold_creep_max": float(creep.max()),
    }
