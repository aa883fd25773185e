"""Geometric invariants every deposited pack satisfies (docs/method.md, the rule).

`check_packing` measures, for any `Packing` of disks or spheres, the worst overlap between
two grains, the worst residual of a support contact, and lists the grains that break a
rule. Common to both dimensions: a grain lies in its domain (finite, horizontally in
``[0, L)``, not below the floor), no two grains overlap, a grain on the floor has its
centre at height ``r``, and every support touches. What holds a grain is the rule of its
dimension. Disks: on the floor, on two earlier disks on either side of its centre (or on
top of one), or, between walls, on one disk and a side wall. Spheres: on the floor, or on
three spheres whose contact forces balance gravity with no force negative (the centre's
horizontal projection inside the triangle of the three support centres), or, where a
fourth sphere blocks the way, on two with balanced forces. The tests and the stress
campaign use it; it is also a cheap sanity check for packs read from files.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from porepack.neighbours import pairs_within
from porepack.packing import FLOOR, NONE, WALL, Packing

__all__ = ["PackCheck", "check_packing", "contact_residuals", "overlaps"]


@dataclass(frozen=True)
class PackCheck:
    """What `check_packing` found.

    Attributes
    ----------
    worst_overlap : float
        Largest overlap of two grains divided by the smaller radius (0 when none overlap).
    worst_support : float
        Largest gap or overlap of a support contact, divided by the smaller radius.
    unsupported : numpy.ndarray
        Indices of grains whose support record breaks the rule.
    outside : numpy.ndarray
        Indices of grains with a non-finite coordinate or radius, a horizontal coordinate
        outside ``[0, L)`` or a centre below height ``r`` (by more than ``1e-12 r``).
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


def overlaps(packing: Packing) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of grains closer than the sum of their radii and their relative overlaps.

    Returns ``(pairs, overlap)``: an ``(m, 2)`` index array, ``i < j`` sorted, and the
    overlap of each pair divided by the smaller radius (positive values only). Grains with
    a non-finite coordinate are `check_packing`'s "outside" and are left out here.
    """
    r = packing.r
    i, j, distance = pairs_within(packing.centres, r, packing.domain)
    rel = -(distance - (r[i] + r[j])) / np.minimum(r[i], r[j])
    hit = rel > 0
    return np.column_stack([i[hit], j[hit]]), rel[hit]


def contact_residuals(packing: Packing, ii: np.ndarray, aa: np.ndarray) -> np.ndarray:
    """``|distance - (r_i + r_a)|`` of grains ``ii`` and ``aa``, over the smaller radius."""
    r = packing.r
    c = packing.centres
    dist = packing.domain.distance(c[ii], c[aa])
    return np.asarray(np.abs(dist - r[ii] - r[aa]) / np.minimum(r[ii], r[aa]))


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


#: A dimension's support rule: ``(held, bad, residual)`` of a pack, where ``held`` marks
#: the grains whose support record is of a shape the rule knows (besides the floor),
#: ``bad`` those it refuses and ``residual`` the worst relative contact residual of each.
SupportRule = Callable[[Packing], tuple[np.ndarray, np.ndarray, np.ndarray]]


def _disk_supports(packing: Packing) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Two earlier disks on either side of the centre (or one under it), or a disk and a
    wall of a strip with walls."""
    n, x, r, L, strip = packing.n, packing.x, packing.r, packing.width, packing.domain
    s1, s2 = packing.support[:, 0], packing.support[:, 1]
    idx = np.arange(n)
    bad = np.zeros(n, dtype=bool)
    residual = np.zeros(n)
    valid_a = (s1 >= 0) & (s1 < idx)
    two = valid_a & (s2 >= 0) & (s2 < idx)
    if np.any(two):
        ii = idx[two]
        residual[two] = np.maximum(
            contact_residuals(packing, ii, s1[two]), contact_residuals(packing, ii, s2[two])
        )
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
        if strip.periodic:
            bad[ii] = True
        else:
            side = np.minimum(np.abs(x[ii] - r[ii]), np.abs(L - r[ii] - x[ii])) / r[ii]
            residual[wall] = np.maximum(contact_residuals(packing, ii, s1[wall]), side)
    return two | wall, bad, residual


def _sphere_supports(packing: Packing) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Three earlier spheres, or two, whose contact forces balance gravity."""
    n, r = packing.n, packing.r
    sup = packing.support
    idx = np.arange(n)
    bad = np.zeros(n, dtype=bool)
    residual = np.zeros(n)
    earlier = (sup >= 0) & (sup < idx[:, None])
    three = earlier.all(axis=1)
    two = earlier[:, 0] & earlier[:, 1] & (sup[:, 2] == NONE)
    c = packing.centres
    for sel, k in ((three, 3), (two, 2)):
        if not np.any(sel):
            continue
        ii = idx[sel]
        normals = []
        for col in range(k):
            aa = sup[sel, col]
            normals.append(packing.domain.separation(c[ii], c[aa]) / (r[ii] + r[aa])[:, None])
            residual[ii] = np.maximum(residual[ii], contact_residuals(packing, ii, aa))
        N = np.stack(normals, axis=2)  # (m, 3, k): the normals as columns
        # forces mu >= 0 with N mu = e_z (least squares for two supports)
        bad[ii[~_forces_balance(N)]] = True
    return three | two, bad, residual


#: The support rule of each dimension.
SUPPORT_RULES: dict[int, SupportRule] = {2: _disk_supports, 3: _sphere_supports}


def check_packing(packing: Packing) -> PackCheck:
    """Measure overlaps, support residuals and rule violations of a pack."""
    n, r, h = packing.n, packing.r, packing.heights
    inside = packing.domain.inside(packing.centres) & np.isfinite(r)
    outside = np.flatnonzero(~inside | (h < r * (1.0 - 1e-12)))
    _, rel = overlaps(packing)
    worst_overlap = float(rel.max()) if rel.size else 0.0
    sup = packing.support
    floor = (sup[:, 0] == FLOOR) & (sup[:, 1:] == NONE).all(axis=1)
    held, bad, residual = SUPPORT_RULES[packing.dim](packing)
    residual[floor] = np.abs(h[floor] - r[floor]) / r[floor]
    bad |= ~(floor | held)
    return PackCheck(
        worst_overlap=worst_overlap,
        worst_support=float(residual.max()) if n else 0.0,
        unsupported=np.flatnonzero(bad),
        outside=outside,
    )
