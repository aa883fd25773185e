"""The one neighbour search: pairs of grains near each other, and grains near given points.

Convention
----------
Centres are ``(n, dim)`` arrays, the height in the last column (`Packing.centres`).
Distances are between centres: minimum images along the domain's periodic axes (x on a
periodic strip, x and y in a box, by `porepack.domain`'s own minimum image) and plain
differences along the others (the height; x on a strip with walls). A pair ``(i, j)``
always has ``i < j``, and pairs come sorted by ``i`` then ``j``. The *surface gap* of a
pair is ``distance - (r_i + r_j)``: negative when the grains overlap, zero when they touch.
Grains with a non-finite coordinate or radius are never found; the indices returned are
those of the arrays given.

The search is scipy's `scipy.spatial.cKDTree`: coordinates are wrapped into ``[0, L)``
along the periodic axes and the tree gets the period ``L`` there (``boxsize``) and none
(``0``) along the others, so it finds neighbours across a seam or a corner. The tree only
proposes candidates, within a slightly larger distance; every distance returned and every
test against it is computed here, so the result does not depend on the tree's rounding.
Images are unambiguous while the search distance is below half the width (the domain's
`check_width`, four largest diameters, ensures it for contacts and overlaps).

Examples
--------
Two disks touching across the seam of a periodic strip of width 10:

>>> import numpy as np
>>> from porepack.domain import Strip
>>> i, j, distance = pairs_within(np.array([[0.5, 1.0], [9.5, 1.0]]), np.ones(2), Strip(10.0))
>>> i.tolist(), j.tolist(), distance.tolist()
([0], [1], [1.0])
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from porepack.domain import Domain
from porepack.errors import InputError

__all__ = ["neighbours_of", "pairs_within"]

#: Relative margin of the tree's candidate search over the exact test made here.
_MARGIN = 1e-9


def _tree(points: np.ndarray, domain: Domain, axes: int) -> cKDTree:
    """A tree of the first ``axes`` coordinates of finite ``points``, wrapped by the domain
    and periodic (``boxsize`` L) along its periodic axes, unbounded (0) along the others."""
    periodic = domain.periodic_axes[:axes]
    boxsize = [domain.width if flag else 0.0 for flag in periodic]
    wrapped = domain.wrap_points(points)[:, :axes]
    return cKDTree(wrapped, boxsize=boxsize if any(periodic) else None)


def pairs_within(
    centres: np.ndarray, radii: np.ndarray, domain: Domain, *, gap: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pairs of grains whose surfaces are at most ``gap`` apart.

    Parameters
    ----------
    centres : numpy.ndarray
        ``(n, dim)`` centres, the height last.
    radii : numpy.ndarray
        ``(n,)`` radii.
    domain : Domain
        The strip or box the grains live in (its periodic axes and width).
    gap : float
        Largest surface gap ``distance - (r_i + r_j)`` of a pair returned; 0 finds the
        touching and overlapping pairs, a negative value only those overlapping by more.

    Returns
    -------
    i, j : numpy.ndarray
        int64 indices of the pairs, ``i < j``, sorted by ``i`` then ``j``.
    distance : numpy.ndarray
        The centre distance of each pair (minimum image).
    """
    pts = domain.check_points(centres, "centres")
    r = np.asarray(radii, dtype=float)
    if r.shape != (pts.shape[0],):
        raise InputError(f"radii has shape {r.shape}, expected ({pts.shape[0]},)")
    if not np.isfinite(gap):
        raise InputError(f"gap must be a finite number (got {gap!r})")
    keep = np.flatnonzero(np.isfinite(pts).all(axis=1) & np.isfinite(r))
    empty = np.empty(0, np.int64)
    reach = 2.0 * float(np.max(r[keep])) + gap if keep.size >= 2 else -1.0
    if reach < 0.0:
        return empty, empty.copy(), np.empty(0)
    tree = _tree(pts[keep], domain, domain.dim)
    found = tree.query_pairs(reach * (1.0 + _MARGIN) + _MARGIN, output_type="ndarray")
    if keep.size < pts.shape[0]:
        found = keep[found]  # increasing, so i < j still holds
    i, j = found[:, 0].astype(np.int64), found[:, 1].astype(np.int64)
    distance = domain.distance(pts[i], pts[j])
    hit = np.flatnonzero(distance - (r[i] + r[j]) <= gap)
    order = hit[np.argsort(i[hit] * pts.shape[0] + j[hit], kind="stable")]
    return i[order], j[order], distance[order]


def neighbours_of(
    points: np.ndarray,
    centres: np.ndarray,
    domain: Domain,
    within: float | np.ndarray,
    *,
    horizontal: bool = False,
) -> list[np.ndarray]:
    """For each point, the indices of the centres at most ``within`` from it.

    Parameters
    ----------
    points : numpy.ndarray
        ``(m, dim)`` query points.
    centres : numpy.ndarray
        ``(n, dim)`` centres searched.
    domain : Domain
        The strip or box of both.
    within : float or numpy.ndarray
        Largest centre distance, one for all points or one per point.
    horizontal : bool
        Measure the distance across the horizontal axes only (the columns above and below
        a point), e.g. to find what a vertical fall can meet.

    Returns
    -------
    list of numpy.ndarray
        One sorted int64 index array per point.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.domain import Box
    >>> c = np.array([[0.2, 9.9, 1.0], [5.0, 5.0, 1.0], [9.9, 0.1, 8.0]])
    >>> [a.tolist() for a in neighbours_of(np.array([[0.0, 0.0, 1.0]]), c, Box(10.0), 0.5)]
    [[0]]
    >>> neighbours_of(np.array([[0.0, 0.0, 1.0]]), c, Box(10.0), 0.5, horizontal=True)[0]
    array([0, 2])
    """
    q = domain.check_points(points, "points")
    pts = domain.check_points(centres, "centres")
    reach = np.broadcast_to(np.asarray(within, dtype=float), (q.shape[0],))
    if not np.isfinite(reach).all():
        raise InputError("within must be finite distances")
    axes = domain.dim - 1 if horizontal else domain.dim
    keep = np.flatnonzero(np.isfinite(pts).all(axis=1))
    out = [np.empty(0, np.int64) for _ in range(q.shape[0])]
    ask = np.flatnonzero(np.isfinite(q).all(axis=1) & (reach >= 0.0))
    if keep.size == 0 or ask.size == 0:
        return out
    tree = _tree(pts[keep], domain, axes)
    wrapped = domain.wrap_points(q[ask])[:, :axes]
    radius = reach[ask] * (1.0 + _MARGIN) + _MARGIN
    for row, cand in zip(ask, tree.query_ball_point(wrapped, radius), strict=True):
        idx = keep[np.asarray(cand, dtype=np.int64)]
        if idx.size:
            d = np.linalg.norm(domain.separation(pts[idx], q[row])[:, :axes], axis=1)
            idx = np.sort(idx[d <= reach[row]])
        out[row] = idx.astype(np.int64)
    return out
