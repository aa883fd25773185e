"""The kernels' path rows read into `porepack.paths.Paths`, one reader per row layout.

The disk kernel writes `porepack.engines.native.disk_kernel.PATH_COLUMNS` columns per
segment, the sphere kernel `porepack.engines.native.sphere_kernel.PATH_COLUMNS`; the
first fall of each grain starts at an infinite height and is given its drop height
(`porepack.paths.drop_heights`).
"""

from __future__ import annotations

import numpy as np

from porepack.domain import nearest_image
from porepack.paths import ARC, Paths, drop_heights

__all__ = ["disk_paths", "sphere_paths"]


def _offsets(grain: np.ndarray, n: int) -> np.ndarray:
    counts = np.bincount(grain.astype(np.int64), minlength=n)[:n]
    return np.concatenate(([0], np.cumsum(counts))).astype(np.int64)


def disk_paths(
    rows: np.ndarray,
    heights: np.ndarray,
    r: np.ndarray,
    *,
    width: float,
    periodic: bool,
    d_max: float,
) -> Paths:
    """The paths of a pack of disks from the disk kernel's path rows.

    Rows (`porepack.engines.native.disk_kernel.PATH_COLUMNS`): grain, kind, start ``(x, y)``,
    end ``(x, y)``, pivot centre ``(x, y)``, roll side; in deposition order. The first
    fall of each grain starts at ``y = inf`` and is given its drop height
    (`drop_heights`).
    """
    n = int(r.shape[0])
    rec = np.asarray(rows, dtype=float)
    grain = rec[:, 0].astype(np.int64)
    offsets = _offsets(grain, n)
    start = rec[:, 2:4].copy()
    end = rec[:, 4:6].copy()
    centre = rec[:, 6:8].copy()
    drop = drop_heights(heights, r, d_max)
    first = offsets[:-1][offsets[:-1] < offsets[1:]]
    start[first, 1] = np.where(np.isinf(start[first, 1]), drop[grain[first]], start[first, 1])
    m = rec.shape[0]
    kind = rec[:, 1].astype(np.int8)
    arc = kind == ARC
    u0 = start - centre
    u1 = end - centre
    if periodic:
        u0[:, 0] = nearest_image(u0[:, 0], width)
        u1[:, 0] = nearest_image(u1[:, 0], width)
    t0 = np.arctan2(u0[:, 1], u0[:, 0])
    dt = (np.arctan2(u1[:, 1], u1[:, 0]) - t0 + np.pi) % (2.0 * np.pi) - np.pi
    radius = np.where(arc, np.hypot(u0[:, 0], u0[:, 1]), 0.0)
    return Paths(
        dim=2, width=float(width), periodic=bool(periodic), offsets=offsets, kind=kind,
        start=start, end=end, centre=centre, radius=radius,
        e1=np.tile([1.0, 0.0], (m, 1)), e2=np.tile([0.0, 1.0], (m, 1)),
        t0=np.where(arc, t0, 0.0), t1=np.where(arc, t0 + dt, 0.0),
    )  # fmt: skip


def sphere_paths(
    rows: np.ndarray, z: np.ndarray, r: np.ndarray, *, width: float, d_max: float
) -> Paths:
    """The paths of a pack of spheres from the sphere kernel's path rows.

    Rows (`porepack.engines.native.sphere_kernel.PATH_COLUMNS`): grain, kind, start, end,
    arc centre, ``Q``, ``e1``, ``e2``, ``cos t0, sin t0, cos t1, sin t1``.
    """
    n = int(r.shape[0])
    rec = np.asarray(rows, dtype=float)
    grain = rec[:, 0].astype(np.int64)
    offsets = _offsets(grain, n)
    start = rec[:, 2:5].copy()
    drop = drop_heights(z, r, d_max)
    first = offsets[:-1][offsets[:-1] < offsets[1:]]
    start[first, 2] = np.where(np.isinf(start[first, 2]), drop[grain[first]], start[first, 2])
    kind = rec[:, 1].astype(np.int8)
    arc = kind == ARC
    t0 = np.arctan2(rec[:, 19], rec[:, 18])
    dt = (np.arctan2(rec[:, 21], rec[:, 20]) - t0) % (2.0 * np.pi)
    dt = np.where(dt > 1.5 * np.pi, dt - 2.0 * np.pi, dt)  # a rounding-sized step back
    return Paths(
        dim=3, width=float(width), periodic=True, offsets=offsets, kind=kind, start=start,
        end=rec[:, 5:8].copy(), centre=rec[:, 8:11].copy(),
        radius=np.where(arc, rec[:, 11], 0.0), e1=rec[:, 12:15].copy(),
        e2=rec[:, 15:18].copy(), t0=np.where(arc, t0, 0.0), t1=np.where(arc, t0 + dt, 0.0),
    )  # fmt: skip
