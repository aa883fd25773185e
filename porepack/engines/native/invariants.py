"""Geometric invariants every deposited pack satisfies (docs/method.md, the rule).

`check_packing` measures, for any `Packing` of disks or spheres, the worst overlap between
two grains, the worst residual of a support contact, and lists the grains that break a
rule. For spheres the rule is: on the floor at ``z = r``, or on three spheres whose contact
forces balance gravity with no force negative (the centre's horizontal projection inside
the triangle of the three support centres), or, where a fourth sphere blocks the way, on
two with balanced forces. The tests and
the stress campaign use it; it is also a cheap sanity check for packs read from files.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from porepack.packing import FLOOR, NONE, WALL, Packing

__all__ = ["PackCheck", "check_packing", "overlaps"]


@dataclass(frozen=True)
class PackCheck:
    """What `check_packing` found.

    Attributes
    ----------
    worst_overlap : float
        Largest overlap of two disks divided by the smaller radius (0 when none overlap).
    worst_support : float
        Largest gap or overlap of a support contact, divided by the smaller radius.
    unsupported : numpy.ndarray
        Indices of disks whose support record breaks the rule.
    outside : numpy.ndarray
        Indices of disks with a non-finite coordinate or x outside the strip.
    """

    worst_overlap: float
    worst_support: float
    unsupported: np.ndarray
    outside: np.ndarray

    def ok(self, tol: float = 1e-9) -> bool:
        """True when every invariant holds to the relative tolerance ``tol``."""
        return (
            self.worst_overlap <= tol
            and self.worst_support <= tol
            and self.unsupported.size == 0
            and self.outside.size == 0
        )


def _sphere_overlaps(packing: Packing) -> tuple[np.ndarray, np.ndarray]:
    assert packing.z is not None
    x, y, z, r = packing.x, packing.y, packing.z, packing.r
    keep = np.flatnonzero(np.isfinite(x) & np.isfinite(y) & np.isfinite(z) & np.isfinite(r))
    if keep.size < 2:
        return np.empty((0, 2), dtype=np.int64), np.empty(0)
    x, y, z, r = x[keep], y[keep], z[keep], r[keep]
    box = packing.domain
    rmax = float(np.max(r))
    zmin = float(np.min(z - r))
    span = float(np.max(z) - zmin) + 4.0 * rmax + 1.0
    pts = np.c_[box.wrap(x), box.wrap(y), z - zmin + rmax]
    tree = cKDTree(pts, boxsize=[packing.width, packing.width, 2.0 * span])
    pairs = tree.query_pairs(2.0 * rmax, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    d = np.c_[box.minimum_image(x[i] - x[j]), box.minimum_image(y[i] - y[j]), z[i] - z[j]]
    gap = np.linalg.norm(d, axis=1) - (r[i] + r[j])
    rel = -gap / np.minimum(r[i], r[j])
    hit = rel > 0
    return keep[pairs[hit]], rel[hit]


def overlaps(packing: Packing) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of grains closer than the sum of their radii and their relative overlaps.

    Returns ``(pairs, overlap)``: an ``(m, 2)`` index array and the overlap of each pair
    divided by the smaller radius (positive values only).
    """
    if packing.dim == 3:
        return _sphere_overlaps(packing)
    x, y, r = packing.x, packing.y, packing.r
    # disks with a non-finite coordinate are `check_packing`'s "outside"; the tree needs
    # finite data, so they are left out here (and the pairs mapped back)
    keep = np.flatnonzero(np.isfinite(x) & np.isfinite(y) & np.isfinite(r))
    if keep.size < 2:
        return np.empty((0, 2), dtype=np.int64), np.empty(0)
    if keep.size < packing.n:
        x, y, r = x[keep], y[keep], r[keep]
    L = packing.width
    periodic = packing.boundary == "periodic"
    ymin = float(np.min(y - r))
    span = float(np.max(y) - ymin) + 4.0 * float(np.max(r)) + 1.0
    yy = y - ymin + float(np.max(r))
    if periodic:
        tree = cKDTree(np.c_[packing.strip.wrap(x), yy], boxsize=[L, 2.0 * span])
    else:
        tree = cKDTree(np.c_[x, yy])
    pairs = tree.query_pairs(2.0 * float(np.max(r)), output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    dx = packing.strip.minimum_image(x[i] - x[j])
    gap = np.hypot(dx, y[i] - y[j]) - (r[i] + r[j])
    rel = -gap / np.minimum(r[i], r[j])
    hit = rel > 0
    pairs = pairs[hit]
    return (keep[pairs] if keep.size < packing.n else pairs), rel[hit]


def _normals(packing: Packing, ii: np.ndarray, aa: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit normals from spheres ``aa`` to spheres ``ii`` and the relative contact residuals."""
    assert packing.z is not None
    box = packing.domain
    x, y, z, r = packing.x, packing.y, packing.z, packing.r
    d = np.c_[box.minimum_image(x[ii] - x[aa]), box.minimum_image(y[ii] - y[aa]), z[ii] - z[aa]]
    dist = np.linalg.norm(d, axis=1)
    residual = np.abs(dist - r[ii] - r[aa]) / np.minimum(r[ii], r[aa])
    return d / (r[ii] + r[aa])[:, None], residual


def _forces_balance(N: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Whether ``e_z = N mu`` has a solution ``mu >= 0`` for each stack of normals ``N``.

    ``N`` is ``(m, 3, k)``: the unit normals of each sphere's ``k`` supports as columns.
    Least squares (the pseudo-inverse, which also takes coplanar normals: a sphere on top
    of one support with two side contacts in one vertical plane) settles most rows; a row
    whose least-squares forces pull is decided by non-negative least squares.
    """
    ez = np.array([0.0, 0.0, 1.0])
    mu = np.linalg.pinv(N) @ ez
    residual = np.linalg.norm(np.einsum("mdk,mk->md", N, mu) - ez, axis=1)
    ok = (mu.min(axis=1) >= -tol) & (residual <= tol)
    if not ok.all():
        from scipy.optimize import nnls

        for row in np.flatnonzero(~ok):
            ok[row] = nnls(N[row], ez)[1] <= tol
    return ok


def _check_spheres(packing: Packing) -> PackCheck:
    assert packing.z is not None
    n = packing.n
    x, y, z, r = packing.x, packing.y, packing.z, packing.r
    L = packing.width
    finite = np.isfinite(x) & np.isfinite(y) & np.isfinite(z) & np.isfinite(r)
    outside = np.flatnonzero(
        ~finite | (x < 0) | (x >= L) | (y < 0) | (y >= L) | (z < r * (1.0 - 1e-12))
    )
    _, rel = overlaps(packing)
    worst_overlap = float(rel.max()) if rel.size else 0.0
    sup = packing.support
    idx = np.arange(n)
    bad = np.zeros(n, dtype=bool)
    residual = np.zeros(n)
    earlier = (sup >= 0) & (sup < idx[:, None])
    floor = (sup[:, 0] == FLOOR) & (sup[:, 1] == NONE) & (sup[:, 2] == NONE)
    residual[floor] = np.abs(z[floor] - r[floor]) / r[floor]
    three = earlier.all(axis=1)
    two = earlier[:, 0] & earlier[:, 1] & (sup[:, 2] == NONE)
    for sel, k in ((three, 3), (two, 2)):
        if not np.any(sel):
            continue
        ii = idx[sel]
        normals = []
        for c in range(k):
            nrm, res = _normals(packing, ii, sup[sel, c])
            normals.append(nrm)
            residual[ii] = np.maximum(residual[ii], res)
        N = np.stack(normals, axis=2)  # (m, 3, k): the normals as columns
        # forces mu >= 0 with N mu = e_z (least squares for two supports)
        ok = _forces_balance(N)
        bad[ii[~ok]] = True
    bad |= ~(floor | three | two)
    return PackCheck(
        worst_overlap=worst_overlap,
        worst_support=float(residual.max()) if n else 0.0,
        unsupported=np.flatnonzero(bad),
        outside=outside,
    )


def check_packing(packing: Packing) -> PackCheck:
    """Measure overlaps, support residuals and rule violations of a pack."""
    if packing.dim == 3:
        return _check_spheres(packing)
    n = packing.n
    x, y, r = packing.x, packing.y, packing.r
    L = packing.width
    strip = packing.strip
    finite = np.isfinite(x) & np.isfinite(y) & np.isfinite(r)
    outside = np.flatnonzero(~finite | (x < 0) | (x >= L))
    _, rel = overlaps(packing)
    worst_overlap = float(rel.max()) if rel.size else 0.0

    s1, s2 = packing.support[:, 0], packing.support[:, 1]
    idx = np.arange(n)
    bad = np.zeros(n, dtype=bool)
    residual = np.zeros(n)

    floor = (s1 == FLOOR) & (s2 == NONE)
    residual[floor] = np.abs(y[floor] - r[floor]) / r[floor]

    def contact(a: np.ndarray, sel: np.ndarray) -> np.ndarray:
        ii = idx[sel]
        aa = a[sel]
        dist = np.hypot(strip.minimum_image(x[aa] - x[ii]), y[aa] - y[ii])
        return np.abs(dist - r[ii] - r[aa]) / np.minimum(r[ii], r[aa])

    valid_a = (s1 >= 0) & (s1 < idx)
    two = valid_a & (s2 >= 0) & (s2 < idx)
    if np.any(two):
        res = np.maximum(contact(s1, two), contact(s2, two))
        residual[two] = res
        ii = idx[two]
        da = strip.minimum_image(x[s1[two]] - x[ii])
        db = strip.minimum_image(x[s2[two]] - x[ii])
        # a disk on top of one support (da or db zero, to 1e-9 of its radius plus the
        # rounding of the coordinates) is held by it and the other
        slack = 1e-9 * r[ii] + 16.0 * np.finfo(float).eps * (np.abs(x[ii]) + L)
        on_top = np.minimum(np.abs(da), np.abs(db)) <= slack
        bad[ii[~((da * db < 0) | on_top)]] = True

    wall = valid_a & (s2 == WALL)
    if np.any(wall):
        ii = idx[wall]
        if packing.boundary != "walls":
            bad[ii] = True
        else:
            side = np.minimum(np.abs(x[ii] - r[ii]), np.abs(L - r[ii] - x[ii])) / r[ii]
            residual[wall] = np.maximum(contact(s1, wall), side)

    bad |= ~(floor | two | wall)
    worst_support = float(residual.max()) if n else 0.0
    return PackCheck(
        worst_overlap=worst_overlap,
        worst_support=worst_support,
        unsupported=np.flatnonzero(bad),
        outside=outside,
    )
