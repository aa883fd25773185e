"""Exact porosity of a pack of non-overlapping spheres in horizontal slabs, and its top surface.

A sphere of radius ``r`` centred at height ``z`` has the volume
``V_below(u) = pi (r + u)^2 (2 r - u) / 3``, ``u = clip(t - z, -r, r)``, below the plane
``z = t`` (a spherical cap). The box is periodic in x and y, so every sphere's whole
horizontal cross-section lies in the box (its images fill what crosses a seam), and the
solid volume between the planes ``z0 < z1`` is the sum of ``V_below(z1 - z) - V_below(z0 -
z)`` over the spheres; with no overlaps that is exact, and the porosity is
``1 - solid / (L^2 (z1 - z0))``. Cost O(N).

The top surface is the upper envelope ``max_k z_k + sqrt(r_k^2 - rho_k^2)`` over the
periodic square (``rho_k`` the minimum-image horizontal distance to sphere ``k``; the floor
``z = 0`` where no sphere is above). `top_surface_minimum` brackets its lowest point by a
branch and bound over square cells (see there); the bulk window hangs from it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Final

import numpy as np
from numba import njit

from porepack.domain import minimum_image_mod, wrap
from porepack.errors import InputError
from porepack.measure.exact import (
    _check_window,
    _scaled,
    _scaled_window,
    _slice_solid,
    length_units,
)

__all__ = [
    "SURFACE_TOL",
    "SurfaceMinimum",
    "slab_porosity",
    "slab_profile",
    "slab_solid_volume",
    "sphere_bulk_window",
    "top_surface_minimum",
    "volume_below",
]

#: Width, relative to the mean radius, to which `top_surface_minimum` brackets the minimum.
SURFACE_TOL: Final[float] = 1e-9
#: Nodes per side of the first grid of `top_surface_minimum`, at most.
_MAX_GRID: Final[int] = 2048
#: Cells the branch and bound may refine at one level before it stops (bracket then wider).
_MAX_CELLS: Final[int] = 1 << 20
#: Refinement levels at most (each halves the cell side).
_MAX_LEVELS: Final[int] = 64


def volume_below(t: np.ndarray | float, z: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Volume of each sphere ``(z, r)`` that lies below the horizontal plane at height ``t``.

    Examples
    --------
    >>> import numpy as np
    >>> v = volume_below(0.0, np.array([0.0, 0.0]), np.array([1.0, 2.0]))
    >>> bool(np.allclose(v, [2 * np.pi / 3, 16 * np.pi / 3]))
    True
    """
    u = np.clip(np.asarray(t, dtype=float) - z, -r, r)
    return np.pi * (r + u) ** 2 * (2.0 * r - u) / 3.0


def slab_solid_volume(z: np.ndarray, r: np.ndarray, z0: float, z1: float) -> float:
    """Total sphere volume between the planes ``z = z0`` and ``z = z1`` (``z0 < z1``)."""
    z = np.asarray(z, dtype=float)
    r = np.asarray(r, dtype=float)
    near = (z + r > z0) & (z - r < z1)
    zn, rn = z[near], r[near]
    return float(np.sum(volume_below(z1, zn, rn) - volume_below(z0, zn, rn)))


def slab_porosity(
    z: np.ndarray, r: np.ndarray, width: float, window: tuple[float, float]
) -> float:
    """Porosity of the slab ``window = (z0, z1)`` of a periodic box of side ``width``.

    Examples
    --------
    One sphere of radius 1 per unit cell of side 2 (a simple cubic layer), slab through
    its whole height:

    >>> import numpy as np
    >>> phi = slab_porosity(np.array([1.0]), np.array([1.0]), 2.0, (0.0, 2.0))
    >>> bool(np.isclose(phi, 1 - np.pi / 6))
    True
    """
    z0, z1 = _check_window(window)
    e = length_units(r)
    if e:
        zs, rs = _scaled(e, z, r)
        return slab_porosity(zs, rs, math.ldexp(width, e), _scaled_window(window, e))
    return 1.0 - slab_solid_volume(z, r, z0, z1) / (width * width * (z1 - z0))


def slab_profile(
    z: np.ndarray,
    r: np.ndarray,
    width: float,
    thickness: float,
    *,
    top: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Porosity in horizontal slabs of the given thickness from the floor up.

    Exact (the cap formula per slab); each sphere is evaluated only in the slabs it spans,
    as for disks (`porepack.measure.exact.slice_porosity`).

    Returns
    -------
    edges : numpy.ndarray
        Slab edges, ``len(phi) + 1`` values starting at 0.
    phi : numpy.ndarray
        Porosity of each slab.
    """
    if not np.isfinite(thickness) or thickness <= 0:
        raise InputError(f"slice thickness must be a positive number (got {thickness!r})")
    z = np.asarray(z, dtype=float)
    r = np.asarray(r, dtype=float)
    e = length_units(r)
    if e:
        zs, rs = _scaled(e, z, r)
        edges, phi = slab_profile(
            zs, rs, math.ldexp(width, e), math.ldexp(thickness, e),
            top=None if top is None else math.ldexp(top, e),
        )  # fmt: skip
        return np.ldexp(edges, -e), phi
    if top is None:
        top = float(np.max(z + r)) if z.size else thickness
    nslices = max(1, int(np.ceil(top / thickness)))
    edges = thickness * np.arange(nslices + 1, dtype=float)
    solid = _slice_solid(z, r, edges, volume_below)
    return edges, 1.0 - solid / (width * width * thickness)


# --------------------------------------------------------------------------- top surface


@dataclass(frozen=True)
class SurfaceMinimum:
    """The lowest point of a pack's top surface, bracketed: ``lower <= min <= upper``.

    Attributes
    ----------
    lower : float
        A rigorous lower bound of the minimum height (up to floating-point rounding).
    upper : float
        The surface height at ``(x, y)``, a point where it is lowest found.
    x, y : float
        Where the surface has the height ``upper``.
    """

    lower: float
    upper: float
    x: float
    y: float

    @property
    def error(self) -> float:
        """Width of the bracket, ``upper - lower``."""
        return self.upper - self.lower


@njit(cache=True)
def _mod(i: int, n: int) -> int:
    return ((i % n) + n) % n


@njit(cache=True)
def _paint(
    x: np.ndarray, y: np.ndarray, z: np.ndarray, r: np.ndarray, width: float, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """Surface heights at the nodes ``(i s, j s)`` and lower bounds on the cells of side ``s``.

    ``s = width / n``. A cap is concave over its disk, so over a cell its disk contains it
    is at least its value at the cell's corner farthest from the centre; the largest such
    value (or the floor, 0) bounds the surface over the cell from below.
    """
    s = width / n
    env = np.zeros((n, n))
    low = np.zeros((n, n))
    for k in range(x.shape[0]):
        rr = r[k] * r[k]
        i_lo = math.ceil((x[k] - r[k]) / s)
        i_hi = math.floor((x[k] + r[k]) / s)
        j_lo = math.ceil((y[k] - r[k]) / s)
        j_hi = math.floor((y[k] + r[k]) / s)
        for i in range(i_lo, i_hi + 1):
            dx = i * s - x[k]
            ii = _mod(i, n)
            for j in range(j_lo, j_hi + 1):
                dy = j * s - y[k]
                q = rr - dx * dx - dy * dy
                if q >= 0.0:
                    v = z[k] + math.sqrt(q)
                    jj = _mod(j, n)
                    if v > env[ii, jj]:
                        env[ii, jj] = v
                    # the cell whose lower-left corner is this node
                    if i < i_hi and j < j_hi:
                        fx = max(dx * dx, (dx + s) * (dx + s))
                        fy = max(dy * dy, (dy + s) * (dy + s))
                        qc = rr - fx - fy
                        if qc >= 0.0:
                            vc = z[k] + math.sqrt(qc)
                            if vc > low[ii, jj]:
                                low[ii, jj] = vc
    return env, low


def _columns(x: np.ndarray, y: np.ndarray, width: float, nc: int) -> tuple[np.ndarray, np.ndarray]:
    """The spheres sorted into ``nc x nc`` columns: ``(start, order)``, column ``a nc + b``
    holding ``order[start[c]:start[c + 1]]`` (numpy: nothing to compile)."""
    cs = width / nc
    a = np.clip((x / cs).astype(np.int64), 0, nc - 1)
    b = np.clip((y / cs).astype(np.int64), 0, nc - 1)
    col = a * nc + b
    order = np.argsort(col, kind="stable")
    start = np.zeros(nc * nc + 1, np.int64)
    np.cumsum(np.bincount(col, minlength=nc * nc), out=start[1:])
    return start, order


@njit(cache=True)
def _refine(
    x0: np.ndarray,
    y0: np.ndarray,
    s: float,
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    width: float,
    nc: int,
    start: np.ndarray,
    order: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For cells ``[x0, x0 + s] x [y0, y0 + s]``: lowest corner height, its corner, lower bound."""
    m = x0.shape[0]
    best = np.empty(m)
    corner = np.empty(m, np.int64)
    low = np.zeros(m)
    cs = width / nc
    # the 3 x 3 columns around the cell's centre, each once (all of them when nc < 3)
    na = 3 if nc >= 3 else nc
    vals = np.empty(4)
    for c in range(m):
        vals[:] = 0.0
        cx = x0[c] + 0.5 * s
        cy = y0[c] + 0.5 * s
        a0 = math.floor(cx / cs)
        b0 = math.floor(cy / cs)
        for ia in range(na):
            a = _mod(a0 - 1 + ia, nc) if nc >= 3 else ia
            for ib in range(na):
                b = _mod(b0 - 1 + ib, nc) if nc >= 3 else ib
                cell = a * nc + b
                for t in range(start[cell], start[cell + 1]):
                    k = order[t]
                    rr = r[k] * r[k]
                    dx0 = minimum_image_mod(x0[c] - x[k], width)
                    dy0 = minimum_image_mod(y0[c] - y[k], width)
                    for q4 in range(4):
                        dx = dx0 + s * (q4 // 2)
                        dy = dy0 + s * (q4 % 2)
                        q = rr - dx * dx - dy * dy
                        if q >= 0.0:
                            v = z[k] + math.sqrt(q)
                            if v > vals[q4]:
                                vals[q4] = v
                    fx = max(dx0 * dx0, (dx0 + s) * (dx0 + s))
                    fy = max(dy0 * dy0, (dy0 + s) * (dy0 + s))
                    qc = rr - fx - fy
                    if qc >= 0.0:
                        vc = z[k] + math.sqrt(qc)
                        if vc > low[c]:
                            low[c] = vc
        j = 0
        for q4 in range(1, 4):
            if vals[q4] < vals[j]:
                j = q4
        best[c] = vals[j]
        corner[c] = j
    return best, corner, low


def top_surface_minimum(
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    width: float,
    *,
    tol: float | None = None,
) -> SurfaceMinimum:
    """Lowest point of the top surface of spheres in a periodic box, within ``tol``.

    The surface is ``max_k z_k + sqrt(r_k^2 - rho_k^2)`` (0, the floor, where no sphere
    is above). A first grid of square cells of side at most a quarter of the mean radius
    gives the surface at the nodes (an upper bound of the minimum) and, per cell, a lower
    bound: a cap is concave, so over a cell inside its disk it is at least its value at the
    farthest corner. Spheres whose top lies below the smallest cell bound cannot shape the
    surface and are dropped; then the cells whose bound is below the best node by more than
    ``tol`` are split in four, again and again (branch and bound), until none is left. The
    result brackets the true minimum: ``lower <= min <= upper`` with ``upper - lower <=
    tol`` unless more than about a million cells had to be refined at once (a minimum
    along a curve), when the bracket is what the cells reached.

    Parameters
    ----------
    x, y, z, r : numpy.ndarray
        Centres (``x, y`` in ``[0, width)``) and radii.
    width : float
        Side of the box.
    tol : float, optional
        Width of the bracket; `SURFACE_TOL` times the mean radius by default.

    Examples
    --------
    Spheres of radius 1 on a square lattice of spacing 1.2, overlapping so that they cover
    the floor: the lowest point is the hollow between four, ``z + sqrt(1 - 0.72)``.

    >>> import numpy as np
    >>> g = (np.arange(10) + 0.5) * 1.2
    >>> x, y = (a.ravel() for a in np.meshgrid(g, g))
    >>> m = top_surface_minimum(x, y, np.full(100, 3.0), np.ones(100), 12.0)
    >>> bool(abs(m.upper - (3 + np.sqrt(0.28))) < 1e-8 and m.error <= 1e-9)
    True
    """
    x, y, z, r = (np.ascontiguousarray(a, dtype=float) for a in (x, y, z, r))
    width = float(width)
    if x.size == 0:
        return SurfaceMinimum(0.0, 0.0, 0.0, 0.0)
    if tol is None:
        tol = SURFACE_TOL * float(np.mean(r))
    n = max(4, min(_MAX_GRID, math.ceil(4.0 * width / float(np.mean(r)))))
    s = width / n
    env, low = _paint(x, y, z, r, width, n)
    flat = int(np.argmin(env))
    upper = float(env.flat[flat])
    px, py = (flat // n) * s, (flat % n) * s
    floor_low = float(low.min())
    keep = np.flatnonzero(low.ravel() < upper - tol)
    lower = float(np.min(low.ravel()[low.ravel() >= upper - tol], initial=upper))
    if keep.size:
        top = z + r >= floor_low  # the others lie below the surface everywhere
        xs, ys, zs, rs = x[top], y[top], z[top], r[top]
        # columns at least r_max + s wide: a cell's covering spheres lie in its 3 x 3
        nc = max(1, int(width // (float(np.max(rs)) + s)))
        start, order = _columns(xs, ys, width, nc)
        cx, cy, clow = (keep // n) * s, (keep % n) * s, low.ravel()[keep]
        for _ in range(_MAX_LEVELS):
            if cx.size == 0 or 4 * cx.size > _MAX_CELLS:
                break
            s *= 0.5
            cx = np.concatenate([cx, cx + s, cx, cx + s])
            cy = np.concatenate([cy, cy, cy + s, cy + s])
            best, corner, clow = _refine(cx, cy, s, xs, ys, zs, rs, width, nc, start, order)
            j = int(np.argmin(best))
            if best[j] < upper:
                upper = float(best[j])
                px = float(cx[j] + s * (corner[j] // 2))
                py = float(cy[j] + s * (corner[j] % 2))
            go = clow < upper - tol
            lower = min(lower, float(np.min(clow[~go], initial=upper)))
            cx, cy, clow = cx[go], cy[go], clow[go]
        lower = min(lower, float(np.min(clow, initial=upper)))
    return SurfaceMinimum(
        min(lower, upper), upper, float(wrap(px, width, True)), float(wrap(py, width, True))
    )


def sphere_bulk_window(
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    width: float,
    d_max: float,
    *,
    probe: float = 0.0,
) -> tuple[float, float]:
    """Default measurement window of spheres: ``(2 d_max, lowest top surface - d_max)``.

    The top surface is the one a grain of radius ``probe`` meets coming down vertically:
    the lowest point its bottom can reach, ``min over (x, y) of max_k z_k + sqrt((r_k +
    probe)^2 - rho_k^2) - probe``. With ``probe = 0`` it is the bare upper envelope of the
    spheres, whose lowest point sits at the bottom of the deepest needle-thin line of sight
    between them; `porepack.measure.pack.default_window` uses the smallest radius of the
    PSD, so the surface is the one the deposition itself sees (no grain reaches deeper).
    The lowest point is the lower end of `top_surface_minimum`'s bracket, so the window
    stays at least ``d_max`` below it. Raises `InputError` when the pack is too shallow to
    have a bulk.
    """
    z0 = 2.0 * d_max
    r = np.asarray(r, dtype=float)
    e = length_units(r)  # the surface squares lengths: find it in scaled units
    xs, ys, zs, rs = _scaled(e, x, y, z, r + probe) if e else (x, y, z, r + probe)
    tol = SURFACE_TOL * float(np.mean(np.ldexp(r, e))) if r.size else None
    low = top_surface_minimum(xs, ys, zs, rs, math.ldexp(width, e), tol=tol).lower
    z1 = math.ldexp(low, -e) - probe - d_max
    if z1 <= z0:
        raise InputError(
            f"the pack is too shallow for the default bulk window (z0 = 2 d_max = {z0:g}, "
            f"lowest top - d_max = {z1:g}); deposit a taller pack or give an explicit window"
        )
    return z0, z1
