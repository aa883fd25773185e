"""Solid volume of a slab of a sphere pack whose spheres may overlap slightly.

A physics engine's spheres overlap by small amounts, so the sum of the spheres' slab
volumes (`porepack.measure.spheres.slab_solid_volume`) counts every lens twice. By
inclusion-exclusion the union volume in the slab ``z0 .. z1`` is::

    sum_i V_i  -  sum_{i<j} V_ij  +  sum_{i<j<k} V_ijk  -  ...

with ``V_i`` the exact cap volume of sphere ``i`` in the slab and ``V_ij`` the volume of
the lens of the pair ``(i, j)`` (minimum image in x and y) inside the slab.
`union_slab_volume` returns the first two sums; by the Bonferroni inequalities that is a
lower bound of the union volume, short of it by at most ``sum V_ijk`` over mutually
overlapping triples, and each ``V_ijk`` is at most the smallest of the triple's three
lenses: `UnionVolume.error_bound` is that sum. This is the 3D counterpart of shapely's
union area for disks.

Lens volumes: a lens wholly inside the slab has the closed form
``pi (r1 + r2 - d)^2 (d^2 + 2 d (r1 + r2) - 3 (r1 - r2)^2) / (12 d)`` (`lens_volume`). A
lens cut by a slab plane is integrated over z by adaptive quadrature
(``scipy.integrate.quad``, absolute tolerance ``1e-13 r^3``): its section at height z is
the intersection of the two disks of radii ``sqrt(r_i^2 - (z - z_i)^2)`` at the
horizontal distance of the centres, whose area is closed form (`disk_intersection_area`);
the integrand is analytic between the break points given to ``quad`` (the spheres' poles
and the lowest and highest points of their intersection circle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from porepack.domain import Box
from porepack.errors import InputError
from porepack.measure.spheres import slab_solid_volume
from porepack.neighbours import pairs_within

__all__ = [
    "UnionVolume",
    "disk_intersection_area",
    "lens_slab_volume",
    "lens_volume",
    "overlapping_pairs",
    "union_slab_porosity",
    "union_slab_volume",
]

#: Absolute tolerance of the lens quadrature, relative to the cube of the smaller radius.
QUAD_TOL = 1e-13


def disk_intersection_area(a: float, b: float, h: float) -> float:
    """Area common to two disks of radii ``a`` and ``b`` whose centres are ``h`` apart.

    Examples
    --------
    >>> round(disk_intersection_area(1.0, 1.0, 0.0), 12) == round(math.pi, 12)
    True
    >>> disk_intersection_area(1.0, 1.0, 2.0)
    0.0
    """
    if a <= 0.0 or b <= 0.0 or h >= a + b:
        return 0.0
    if h <= abs(a - b):
        m = min(a, b)
        return math.pi * m * m
    ca = min(1.0, max(-1.0, (h * h + a * a - b * b) / (2.0 * h * a)))
    cb = min(1.0, max(-1.0, (h * h + b * b - a * a) / (2.0 * h * b)))
    k = (-h + a + b) * (h + a - b) * (h - a + b) * (h + a + b)
    return a * a * math.acos(ca) + b * b * math.acos(cb) - 0.5 * math.sqrt(max(k, 0.0))


def lens_volume(r1: float, r2: float, d: float) -> float:
    """Volume common to two spheres of radii ``r1``, ``r2`` whose centres are ``d`` apart.

    Examples
    --------
    Two unit spheres one radius apart share ``5 pi / 12``:

    >>> round(lens_volume(1.0, 1.0, 1.0) / math.pi, 12)
    0.416666666667
    """
    if d >= r1 + r2:
        return 0.0
    if d <= abs(r1 - r2):
        m = min(r1, r2)
        return 4.0 / 3.0 * math.pi * m**3
    s = r1 + r2 - d
    return math.pi * s * s * (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 - r2) ** 2) / (12.0 * d)


def _lens_z_range(h: float, dz: float, r1: float, r2: float) -> tuple[float, float, list[float]]:
    """z range of a proper lens (sphere 1 at height 0, sphere 2 at ``dz``) and its kinks."""
    d = math.hypot(h, dz)
    # intersection circle: centre at distance t from centre 1 along the axis, radius rho
    t = (d * d + r1 * r1 - r2 * r2) / (2.0 * d)
    rho = math.sqrt(max(r1 * r1 - t * t, 0.0))
    nz = dz / d
    zc = t * nz
    half = rho * math.sqrt(max(1.0 - nz * nz, 0.0))
    lo_c, hi_c = zc - half, zc + half
    # a pole of one sphere inside the other bounds the lens beyond the circle
    top1_in = h * h + (r1 - dz) ** 2 < r2 * r2
    top2_in = h * h + (dz + r2) ** 2 < r1 * r1
    bot1_in = h * h + (-r1 - dz) ** 2 < r2 * r2
    bot2_in = h * h + (dz - r2) ** 2 < r1 * r1
    hi = r1 if top1_in else (dz + r2 if top2_in else hi_c)
    lo = -r1 if bot1_in else (dz - r2 if bot2_in else lo_c)
    return lo, hi, [lo_c, hi_c]


def lens_slab_volume(
    p1: tuple[float, float, float],
    r1: float,
    p2: tuple[float, float, float],
    r2: float,
    z0: float,
    z1: float,
) -> float:
    """Volume of the lens of two spheres that lies between the planes ``z0 < z1``.

    ``p1`` and ``p2`` are the centres (no wrapping: give the minimum image).

    Examples
    --------
    A slab bounded by the mid-plane of a vertical lens holds half of it:

    >>> v = lens_slab_volume((0, 0, 0), 1.0, (0, 0, 1.0), 1.0, 0.5, 9.0)
    >>> round(v / lens_volume(1.0, 1.0, 1.0), 12)
    0.5
    """
    from scipy.integrate import quad

    if not z1 > z0:
        raise InputError(f"the slab needs z0 < z1 (got {z0:g}, {z1:g})")
    h = math.hypot(p2[0] - p1[0], p2[1] - p1[1])
    za, zb = float(p1[2]), float(p2[2])
    dz = zb - za
    d = math.hypot(h, dz)
    if d >= r1 + r2:
        return 0.0
    if d <= abs(r1 - r2):  # the smaller sphere lies inside the other: its exact caps
        zs, rs = (za, r1) if r1 <= r2 else (zb, r2)
        return slab_solid_volume(np.array([zs]), np.array([rs]), z0, z1)
    lo, hi, kinks = _lens_z_range(h, dz, r1, r2)
    a, b = max(lo, z0 - za), min(hi, z1 - za)
    if not b > a:
        return 0.0
    if a <= lo and b >= hi:
        return lens_volume(r1, r2, d)

    def area(z: float) -> float:
        s1 = r1 * r1 - z * z
        s2 = r2 * r2 - (z - dz) ** 2
        if s1 <= 0.0 or s2 <= 0.0:
            return 0.0
        return disk_intersection_area(math.sqrt(s1), math.sqrt(s2), h)

    points = sorted({k for k in (*kinks, -r1, r1, dz - r2, dz + r2) if a < k < b})
    scale = min(r1, r2) ** 3
    value, _ = quad(
        area, a, b, points=points or None, epsabs=QUAD_TOL * scale, epsrel=1e-12, limit=200
    )
    return float(value)


def overlapping_pairs(
    x: np.ndarray, y: np.ndarray, z: np.ndarray, r: np.ndarray, width: float
) -> tuple[np.ndarray, np.ndarray]:
    """Pairs ``i < j`` of spheres that overlap (minimum image in x and y) and their offsets.

    Returns ``(pairs, offsets)``: an ``(m, 2)`` index array, sorted, and the ``(m, 3)``
    minimum-image vector from centre ``i`` to centre ``j`` (`porepack.neighbours`).
    """
    box = Box(width)
    centres = np.column_stack([x, y, z])
    i, j, _ = pairs_within(centres, r, box)
    off = box.separation(centres[j], centres[i])
    hit = np.linalg.norm(off, axis=1) < r[i] + r[j]
    return np.column_stack([i[hit], j[hit]]), off[hit]


@dataclass(frozen=True)
class UnionVolume:
    """The solid volume of a slab by caps minus lenses (see the module docstring).

    ``volume`` = ``caps - lenses``; the union volume lies in ``[volume, volume +
    error_bound]``. ``pairs`` and ``triples`` count the overlapping pairs and the mutually
    overlapping triples met in the slab.
    """

    volume: float
    caps: float
    lenses: float
    error_bound: float
    pairs: int
    triples: int


def union_slab_volume(
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    *,
    width: float,
    window: tuple[float, float],
) -> UnionVolume:
    """Union volume of the spheres in the slab ``window`` of a periodic box of side ``width``.

    Examples
    --------
    Two unit spheres one radius apart, the slab holding both whole:

    >>> import numpy as np
    >>> u = union_slab_volume(np.array([2.0, 3.0]), np.array([2.0, 2.0]), np.array([5.0, 5.0]),
    ...                       np.ones(2), width=10.0, window=(0.0, 10.0))
    >>> round(u.volume / math.pi, 12), u.error_bound
    (2.25, 0.0)
    """
    z0, z1 = float(window[0]), float(window[1])
    if not z1 > z0:
        raise InputError(f"the window needs z0 < z1 (got {z0:g}, {z1:g})")
    x, y, z, r = (np.asarray(a, dtype=float) for a in (x, y, z, r))
    caps = slab_solid_volume(z, r, z0, z1)
    near = np.flatnonzero((z + r > z0) & (z - r < z1))
    pairs, off = overlapping_pairs(x[near], y[near], z[near], r[near], width)
    lens = np.empty(pairs.shape[0])
    for k, ((i, j), o) in enumerate(zip(pairs.tolist(), off.tolist(), strict=True)):
        gi, gj = near[i], near[j]
        zi = float(z[gi])
        lens[k] = lens_slab_volume(
            (0.0, 0.0, zi), float(r[gi]), (o[0], o[1], zi + o[2]), float(r[gj]), z0, z1
        )
    bound, triples = _triple_bound(pairs, lens)
    total = math.fsum(lens.tolist())  # exactly rounded: the same for any order of the pairs
    return UnionVolume(
        volume=caps - total,
        caps=caps,
        lenses=total,
        error_bound=bound,
        pairs=int(pairs.shape[0]),
        triples=triples,
    )


def _triple_bound(pairs: np.ndarray, lens: np.ndarray) -> tuple[float, int]:
    """Sum over mutually overlapping triples of their smallest lens, and their number."""
    vol: dict[tuple[int, int], float] = {}
    nbrs: dict[int, set[int]] = {}
    for (i, j), v in zip(pairs.tolist(), lens.tolist(), strict=True):
        a, b = (i, j) if i < j else (j, i)
        vol[(a, b)] = v
        nbrs.setdefault(a, set()).add(b)
        nbrs.setdefault(b, set()).add(a)
    smallest = [
        min(vab, vol[(a, c)], vol[(b, c)])
        for (a, b), vab in vol.items()
        for c in nbrs[a] & nbrs[b]
        if c > b
    ]
    return math.fsum(smallest), len(smallest)


def union_slab_porosity(
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    *,
    width: float,
    window: tuple[float, float],
) -> float:
    """Porosity of the slab ``window`` from the lens-corrected union volume."""
    u = union_slab_volume(x, y, z, r, width=width, window=window)
    return 1.0 - u.volume / (width * width * (window[1] - window[0]))
