"""Porosity as the union area of polygonal disks (shapely), independent of the exact sum.

The exact band porosity of `porepack.measure.exact` assumes no two disks overlap. A physics
engine lets disks overlap by up to its collision slop, and the overlaps must not be counted
twice; this module measures the solid area of a window as the area of the *union* of the
disks (and of their ghost copies across a periodic seam) inside the window box
``[0, L] x [y0, y1]``, with every disk replaced by the regular ``4 q``-gon inscribed in it
(shapely's ``buffer`` of its centre with ``quad_segs = q``).

Resolution. A ``4 q``-gon has ``(2q / pi) sin(pi / (2q))`` of the disk's area, so its
relative deficit is about ``pi^2 / (24 q^2)``; at shapely's default ``q = 8`` that is
``6.4e-3`` of the solid, a porosity bias of about ``+0.005``, as large as the effects being
measured. `quad_segs_for` picks the smallest ``q`` whose deficit is within an area
tolerance; the default ``1e-4`` (``q = 65``) bounds the bias by ``1e-4`` of the solid.

Cost. A full ``union_all`` of 10^4 disks takes seconds and grows with the pack. The union
area is computed by inclusion-exclusion instead, which needs polygons only where disks
overlap or cross the box: an isolated disk inside the box adds the ``4 q``-gon area in
closed form, a disk crossing the box adds its clipped polygon, an overlapping pair
subtracts the area of its lens, a triangle of mutually overlapping disks adds back its
triple intersection. Four mutually overlapping disks (never seen with engine-sized
overlaps) make their overlap component fall back to ``union_all``. So the cost follows the
overlaps, not the pack. (In an engine pack almost every contact overlaps by some 1e-3
radii, so the overlap graph percolates through the pack and unioning its connected groups
would again be a union of the whole pack.) Overlaps below 1e-9 of the smaller radius, the
rounding of touching disks in a native pack, are ignored: their lens area is below 1e-13
of a disk.

``shapely.coverage_union_all`` assumes non-overlapping input and returns the plain sum of
areas for overlapping disks, and ``shapely.make_valid`` in its default mode returns a
wrong area for a collection of overlapping disks; neither is used here, and the tests show
both.
"""

from __future__ import annotations

import math
from collections import defaultdict
from typing import TYPE_CHECKING

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from porepack.domain import Strip
from porepack.errors import InputError
from porepack.measure import default_window
from porepack.neighbours import pairs_within
from porepack.optional import require

if TYPE_CHECKING:
    from porepack.packing import Packing

__all__ = [
    "DEFAULT_AREA_TOL",
    "area_factor",
    "quad_segs_for",
    "union_porosity",
    "union_solid_area",
    "with_ghosts",
]

#: Default relative area tolerance of a polygonal disk.
DEFAULT_AREA_TOL = 1e-4
#: Overlaps below this fraction of the smaller radius are rounding, not overlap.
_TOUCH = 1e-9


def area_factor(quad_segs: int) -> float:
    """Area of the inscribed ``4 q``-gon over the disk's area, ``(2q/pi) sin(pi/(2q))``.

    Examples
    --------
    >>> round(area_factor(8), 5)
    0.99359
    """
    q = int(quad_segs)
    if q < 1:
        raise InputError(f"quad_segs must be >= 1 (got {quad_segs!r})")
    return (2.0 * q / math.pi) * math.sin(math.pi / (2.0 * q))


def quad_segs_for(area_tol: float) -> int:
    """Smallest ``q`` whose ``4 q``-gon misses at most ``area_tol`` of a disk's area.

    Examples
    --------
    >>> quad_segs_for(1e-4), quad_segs_for(1e-6)
    (65, 642)
    """
    tol = float(area_tol)
    if not (math.isfinite(tol) and 0.0 < tol < 1.0):
        raise InputError(f"area tolerance must lie in (0, 1) (got {area_tol!r})")
    q = max(1, math.ceil(math.pi / math.sqrt(24.0 * tol)) - 2)
    while 1.0 - area_factor(q) > tol:
        q += 1
    return q


def with_ghosts(
    x: np.ndarray, y: np.ndarray, r: np.ndarray, width: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The disks plus copies shifted by ``+-width`` of those crossing ``x = 0`` or ``x = L``.

    The periodic strip's own `porepack.domain.Strip.ghost_copies`.
    """
    xs, ys, rs = Strip(width).ghost_copies(x, y, r)
    return xs, ys, rs


def _triangles(pairs: np.ndarray) -> np.ndarray:
    """All triangles ``(i, j, k)``, ``i < j < k``, of the graph with edges ``pairs``."""
    nbrs: defaultdict[int, set[int]] = defaultdict(set)
    for a, b in pairs.tolist():
        nbrs[a].add(b)
        nbrs[b].add(a)
    tri = []
    for a, b in pairs.tolist():
        i, j = (a, b) if a < b else (b, a)
        for k in nbrs[i] & nbrs[j]:
            if k > j:
                tri.append((i, j, k))
    return np.asarray(tri, dtype=np.int64).reshape(-1, 3)


def _has_quad(tri: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """Vertices of 4-cliques (a triangle plus a vertex adjacent to all three)."""
    if tri.size == 0:
        return np.empty(0, dtype=np.int64)
    nbrs: defaultdict[int, set[int]] = defaultdict(set)
    for a, b in pairs.tolist():
        nbrs[a].add(b)
        nbrs[b].add(a)
    bad: set[int] = set()
    for i, j, k in tri.tolist():
        common = nbrs[i] & nbrs[j] & nbrs[k]
        if common:
            bad.update((i, j, k, *common))
    return np.asarray(sorted(bad), dtype=np.int64)


def union_solid_area(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    *,
    width: float,
    window: tuple[float, float],
    periodic: bool = True,
    quad_segs: int | None = None,
) -> float:
    """Area of the union of polygonal disks inside the box ``[0, width] x window``.

    Parameters
    ----------
    x, y, r : numpy.ndarray
        Disk centres and radii.
    width : float
        Strip width; on a periodic strip ghost copies across the seam are included.
    window : tuple of float
        ``(y0, y1)``.
    periodic : bool
        Periodic strip (ghosts) or walls (none).
    quad_segs : int, optional
        Segments per quarter circle; `quad_segs_for` of `DEFAULT_AREA_TOL` by default.

    Examples
    --------
    Two unit disks overlapping by half a radius, fully inside the box:

    >>> import numpy as np
    >>> a = union_solid_area(np.array([2.0, 3.5]), np.array([2.0, 2.0]), np.ones(2),
    ...                      width=6.0, window=(0.0, 4.0), periodic=False, quad_segs=256)
    >>> lens = 2 * np.arccos(0.75) - 0.75 * np.sqrt(1 - 0.75**2) * 2
    >>> bool(abs(a - (2 * np.pi - lens)) < 1e-3)
    True
    """
    shapely = require("shapely")
    q = quad_segs_for(DEFAULT_AREA_TOL) if quad_segs is None else int(quad_segs)
    y0, y1 = (float(v) for v in window)
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    r = np.asarray(r, dtype=float)
    if periodic:
        x, y, r = with_ghosts(x, y, r, width)
    near = (y + r > y0) & (y - r < y1) & (x + r > 0.0) & (x - r < width)
    x, y, r = x[near], y[near], r[near]
    n = x.size
    if n == 0:
        return 0.0
    factor = area_factor(q)
    box = shapely.box(0.0, y0, width, y1)

    # the ghosts stand for the periodic images, so the pairs are those of the plane
    i, j, distance = pairs_within(np.c_[x, y], r, Strip(width, "walls"))
    overlap = distance - (r[i] + r[j]) < -_TOUCH * np.minimum(r[i], r[j])
    pairs = np.column_stack([i[overlap], j[overlap]])

    inside = (x - r >= 0.0) & (x + r <= width) & (y - r >= y0) & (y + r <= y1)
    in_pair = np.zeros(n, dtype=bool)
    in_pair[pairs.ravel()] = True
    need = ~inside | in_pair
    # every sum exactly rounded (math.fsum), so the area does not depend on the order
    area = math.fsum((factor * math.pi * r[~need] ** 2).tolist())
    idx = np.flatnonzero(need)
    polys = np.empty(n, dtype=object)
    polys[idx] = shapely.buffer(shapely.points(x[idx], y[idx]), r[idx], quad_segs=q)

    tri = _triangles(pairs)
    quad = _has_quad(tri, pairs)
    if quad.size:
        # components holding a 4-clique are unioned outright
        graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
        _, label = connected_components(graph, directed=False)
        hard = np.isin(label, np.unique(label[quad]))
        for lab in np.unique(label[hard]):
            members = np.flatnonzero(label == lab)
            area += float(
                shapely.area(shapely.intersection(shapely.union_all(polys[members]), box))
            )
        keep = ~hard
        pairs = pairs[keep[pairs[:, 0]]]
        tri = tri[keep[tri[:, 0]]] if tri.size else tri
        idx = idx[keep[idx]]

    area += math.fsum(shapely.area(shapely.intersection(polys[idx], box)).tolist())
    if pairs.size:
        lens = shapely.intersection(polys[pairs[:, 0]], polys[pairs[:, 1]])
        area -= math.fsum(shapely.area(shapely.intersection(lens, box)).tolist())
    if tri.size:
        triple = shapely.intersection(
            shapely.intersection(polys[tri[:, 0]], polys[tri[:, 1]]), polys[tri[:, 2]]
        )
        area += math.fsum(shapely.area(shapely.intersection(triple, box)).tolist())
    return area


def union_porosity(
    packing: Packing,
    window: tuple[float, float] | None = None,
    *,
    area_tol: float = DEFAULT_AREA_TOL,
) -> float:
    """Porosity of a window from the union area of the pack's polygonal disks.

    Parameters
    ----------
    packing : Packing
        Any pack (native or engine-built).
    window : tuple of float, optional
        ``(y0, y1)``; the pack's default bulk window when omitted.
    area_tol : float
        Relative area a polygonal disk may miss; sets ``quad_segs``.

    Examples
    --------
    >>> import porepack
    >>> p = porepack.simulate(mu=1.0, sigma=0.2, width=30.0, height=20.0, seed=2)
    >>> w = porepack.default_window(p)
    >>> bool(abs(union_porosity(p, w) - porepack.porosity(p, w)) < 1e-4)
    True
    """
    if window is None:
        window = default_window(packing)
    y0, y1 = (float(v) for v in window)
    if not (math.isfinite(y0) and math.isfinite(y1) and y1 > y0):
        raise InputError(f"window needs finite y0 < y1 (got {window!r})")
    solid = union_solid_area(
        packing.x,
        packing.y,
        packing.r,
        width=packing.width,
        window=(y0, y1),
        periodic=packing.boundary == "periodic",
        quad_segs=quad_segs_for(area_tol),
    )
    return 1.0 - solid / (packing.width * (y1 - y0))
