"""The steepest admissible descent of a sphere on its contacts, and which supports an arc
keeps (checked to second order where the descent is tangent to a touched sphere).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from porepack.engines.native.sphere_kernel.periodic import periodic_difference
from porepack.engines.native.sphere_kernel.tolerances import (
    ADM_TOL,
    DEGENERATE,
    DEGENERATE_TRIPLE,
    MU_MAX,
    MU_TOL,
    RELAX_MU,
)

__all__ = ["curves_into", "held_both_ways", "project", "second_order_supports", "triple_forces"]


@njit(cache=True, error_model="numpy")
def triple_forces(normals: np.ndarray, i: int, j: int, k: int) -> tuple[bool, float, float, float]:
    """Forces ``mu`` with ``N mu = e_z`` for the normals ``i, j, k`` (Cramer's rule).

    Returns ``(False, 0, 0, 0)`` when the three are degenerate (`DEGENERATE_TRIPLE`).
    """
    ax, ay, az = normals[i, 0], normals[i, 1], normals[i, 2]
    bx, by, bz = normals[j, 0], normals[j, 1], normals[j, 2]
    cx, cy, cz = normals[k, 0], normals[k, 1], normals[k, 2]
    det = ax * (by * cz - bz * cy) - bx * (ay * cz - az * cy) + cx * (ay * bz - az * by)
    if abs(det) <= DEGENERATE_TRIPLE:
        return False, 0.0, 0.0, 0.0
    return (
        True,
        (bx * cy - by * cx) / det,
        (cx * ay - cy * ax) / det,
        (ax * by - ay * bx) / det,
    )


@njit(cache=True, error_model="numpy")
def project(normals: np.ndarray, m: int) -> tuple[int, float, float, float]:
    """Steepest admissible descent for ``m <= 8`` contact normals ``normals[:m]``.

    Minimises ``|g + sum_k mu_k n_k|`` over ``mu >= 0`` (``g = -e_z``) by exhaustive active
    sets, the smallest first. Returns ``(mask, dx, dy, dz)``: the bit mask of the supports
    whose force is positive (bit ``k`` for ``normals[k]``) and the descent direction
    ``d* = g + sum mu_k n_k``, zero when the forces balance gravity.
    """
    # no support: free fall, when no normal points up
    ok = True
    for k in range(m):
        if normals[k, 2] > ADM_TOL:
            ok = False
            break
    if ok:
        return 0, 0.0, 0.0, -1.0
    best_mask = 0
    best_viol = np.inf
    relaxed = -1
    bdx = 0.0
    bdy = 0.0
    bdz = -1.0
    for size in range(1, min(m, 3) + 1):
        for mask in range(1, 1 << m):
            cnt = 0
            for k in range(m):
                cnt += mask >> k & 1
            if cnt != size:
                continue
            # not literals: they would type a first compilation of triple_forces
            i0 = int(np.int64(-1))
            i1 = i0
            i2 = i0
            for k in range(m):
                if mask >> k & 1:
                    if i0 < 0:
                        i0 = k
                    elif i1 < 0:
                        i1 = k
                    else:
                        i2 = k
            dx = 0.0
            dy = 0.0
            dz = -1.0
            if size == 1:
                mu0 = normals[i0, 2]
                if mu0 <= MU_TOL:
                    continue
                dx += mu0 * normals[i0, 0]
                dy += mu0 * normals[i0, 1]
                dz += mu0 * normals[i0, 2]
            elif size == 2:
                c = (
                    normals[i0, 0] * normals[i1, 0]
                    + normals[i0, 1] * normals[i1, 1]
                    + normals[i0, 2] * normals[i1, 2]
                )
                det = 1.0 - c * c
                if det <= DEGENERATE:
                    continue
                mu0 = (normals[i0, 2] - c * normals[i1, 2]) / det
                mu1 = (normals[i1, 2] - c * normals[i0, 2]) / det
                if mu0 <= MU_TOL or mu1 <= MU_TOL or max(mu0, mu1) > MU_MAX:
                    continue
                dx += mu0 * normals[i0, 0] + mu1 * normals[i1, 0]
                dy += mu0 * normals[i0, 1] + mu1 * normals[i1, 1]
                dz += mu0 * normals[i0, 2] + mu1 * normals[i1, 2]
            else:
                # three independent normals: the forces balance gravity exactly, e_z = N mu
                ok, mu0, mu1, mu2 = triple_forces(normals, i0, i1, i2)
                if not ok or max(mu0, mu1, mu2) > MU_MAX:
                    continue
                if min(mu0, mu1, mu2) >= -RELAX_MU and relaxed < 0:
                    relaxed = mask
                if mu0 <= MU_TOL or mu1 <= MU_TOL or mu2 <= MU_TOL:
                    continue
                dz = 0.0
            # the worst move into a touched sphere outside the subset
            viol = 0.0
            if size < 3:
                for k in range(m):
                    into = -(normals[k, 0] * dx + normals[k, 1] * dy + normals[k, 2] * dz)
                    if into > viol and not (mask >> k & 1):
                        viol = into
            if viol <= ADM_TOL:
                return mask, dx, dy, dz
            if viol < best_viol and dz <= 0.0:
                best_viol = viol
                best_mask = mask
                bdx = dx
                bdy = dy
                bdz = dz
    # no subset qualifies to the tolerance: only when normals are degenerate (two exactly
    # opposite, coplanar triples, a sphere caged by many at a lattice site), where rounding
    # decides. Gravity within the cone of three of them up to RELAX_MU is a rest; else the
    # subset whose forces push and whose descent moves least into the others
    if relaxed >= 0:
        return relaxed, 0.0, 0.0, 0.0
    return best_mask, bdx, bdy, bdz


@njit(cache=True, error_model="numpy")
def held_both_ways(normals: np.ndarray, m: int, mask: int, e2: np.ndarray) -> bool:
    """Leave a balance along ``e2``, or ``-e2`` if that moves into a touched sphere.

    Flips ``e2`` when needed; True when both ways are blocked (the sphere is held).
    """
    for flip in range(2):
        blocked = False
        for i in range(m):
            into = normals[i, 0] * e2[0] + normals[i, 1] * e2[1] < -ADM_TOL
            if into and not (mask >> i & 1):
                blocked = True
        if not blocked:
            return False
        if flip == 0:
            e2[0] = -e2[0]
            e2[1] = -e2[1]
    return True


@njit(cache=True, error_model="numpy")
def curves_into(
    a: int,
    b: int,
    k: int,
    px: float,
    py: float,
    pz: float,
    r: float,
    pos: np.ndarray,
    width: float,
) -> bool:
    """Whether the roll on ``a`` (``b < 0``) or in the groove of ``a, b`` from ``(px, py,
    pz)`` curves into sphere ``k``, touched there with the motion tangent to it.

    Along the arc ``f(t) = |c(t) - c_k|^2 - R_k^2 = A cos t + B sin t + C``; where ``f``
    and ``f'`` vanish, ``f'' = C - f = C``, so the arc enters ``k`` at once when ``C < 0``.
    """
    Ra = r + pos[a, 3]
    ox = 0.0
    oy = 0.0
    oz = 0.0
    arc_radius = Ra
    if b >= 0:
        bx = periodic_difference(pos[b, 0] - pos[a, 0], width)
        by = periodic_difference(pos[b, 1] - pos[a, 1], width)
        bz = pos[b, 2] - pos[a, 2]
        D = math.sqrt(bx * bx + by * by + bz * bz)
        Rb = r + pos[b, 3]
        sa = (Ra * Ra - Rb * Rb + D * D) / (2.0 * D)
        arc_radius = math.sqrt(max(0.0, Ra * Ra - sa * sa))
        ox = sa * bx / D
        oy = sa * by / D
        oz = sa * bz / D
    wx = ox - periodic_difference(pos[k, 0] - pos[a, 0], width)
    wy = oy - periodic_difference(pos[k, 1] - pos[a, 1], width)
    wz = oz - (pos[k, 2] - pos[a, 2])
    Rk = r + pos[k, 3]
    C = wx * wx + wy * wy + wz * wz + arc_radius * arc_radius - Rk * Rk
    return -1e-9 * Rk * Rk > C


@njit(cache=True, error_model="numpy")
def second_order_supports(
    touch: np.ndarray,
    normals: np.ndarray,
    m: int,
    mask: int,
    a: int,
    b: int,
    dx: float,
    dy: float,
    dz: float,
    px: float,
    py: float,
    pz: float,
    r: float,
    pos: np.ndarray,
    width: float,
) -> tuple[int, int]:
    """The supports of the next arc, checked to second order.

    The projection's direction ``d`` can be tangent to a touched sphere ``k`` outside the
    active set (symmetric scenes: the active set is then not unique, ``d`` is). If the arc
    of ``(a, b)`` curves into ``k``, the arc keeps ``k`` instead: the groove of ``k`` with
    one of the supports whose two forces push and which curves into no other tangent
    sphere. Returns the supports ``(a, b)`` of the arc to run.
    """
    dn = math.sqrt(dx * dx + dy * dy + dz * dz)
    if dn == 0.0:
        return a, b
    for i in range(m):
        k = touch[i]
        if mask >> i & 1:
            continue
        tangent = abs(normals[i, 0] * dx + normals[i, 1] * dy + normals[i, 2] * dz) <= 1e-9 * dn
        if not (tangent and curves_into(a, b, k, px, py, pz, r, pos, width)):
            continue
        for keep in (a, b):
            if keep < 0:
                continue
            # the forces of the pair (keep, k) must push
            ik = -1
            for q in range(m):
                if touch[q] == keep:
                    ik = q
            c = (
                normals[ik, 0] * normals[i, 0]
                + normals[ik, 1] * normals[i, 1]
                + normals[ik, 2] * normals[i, 2]
            )
            det = 1.0 - c * c
            if det <= DEGENERATE:
                continue
            if (normals[ik, 2] - c * normals[i, 2]) / det < -MU_TOL:
                continue
            if (normals[i, 2] - c * normals[ik, 2]) / det < -MU_TOL:
                continue
            good = True
            for q in range(m):
                kq = touch[q]
                if kq in (keep, k):
                    continue
                tq = abs(normals[q, 0] * dx + normals[q, 1] * dy + normals[q, 2] * dz) <= 1e-9 * dn
                if tq and curves_into(keep, k, kq, px, py, pz, r, pos, width):
                    good = False
            if good:
                return keep, k
    return a, b
