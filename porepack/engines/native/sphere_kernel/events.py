"""The arc of a roll and its events: the circle of one or two supports, where it ends, the
contacts kept after an event, and the exact rest on three spheres.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from porepack.engines.native.codes import (
    EVENT_BOTTOM,
    EVENT_FLOOR,
    EVENT_RELEASE,
)
from porepack.engines.native.sphere_kernel.periodic import periodic_difference, periodic_wrap
from porepack.engines.native.sphere_kernel.projection import triple_forces
from porepack.engines.native.sphere_kernel.tolerances import (
    MU_MAX,
    RELAX_MU,
    TOUCH_TOL,
)

__all__ = [
    "ARC_AT_BOTTOM",
    "ARC_DEGENERATE",
    "ARC_MOVES",
    "arc_circle",
    "arc_ends",
    "horizontal_unit",
    "overlaps_touched",
    "rest_on_three",
    "retouch",
    "settle_on_three",
]


@njit(cache=True, error_model="numpy")
def horizontal_unit(x: float, y: float) -> tuple[float, float, float]:
    """The horizontal unit vector along ``(x, y)`` and its length (``(1, 0, 0)`` at 0)."""
    n = math.sqrt(x * x + y * y)
    if n == 0.0:
        return 1.0, 0.0, 0.0
    return x / n, y / n, n


ARC_MOVES = 0
ARC_AT_BOTTOM = 1
ARC_DEGENERATE = 2


@njit(cache=True, error_model="numpy")
def arc_circle(
    a: int,
    b: int,
    vx: float,
    vy: float,
    vz: float,
    r: float,
    balance: bool,
    thx: float,
    thy: float,
    pos: np.ndarray,
    width: float,
    offset: np.ndarray,
    e1: np.ndarray,
    e2: np.ndarray,
) -> tuple[int, float, float, float, float]:
    """The arc of a roll on ``a`` (``b < 0``) or in the groove of ``a`` and ``b``.

    ``(vx, vy, vz)`` is the centre relative to ``a``. Fills ``offset`` (the circle's centre
    relative to ``a``), ``e1`` and ``e2`` (``e2`` horizontal, pointing downhill) and
    returns ``(code, arc_radius, rel_a, rel_b, forced)``: `ARC_MOVES`, `ARC_AT_BOTTOM` (a
    balance at the lowest point of a groove) or `ARC_DEGENERATE` (a vertical groove axis);
    the circle's radius; the values of ``cos t`` where the forces on ``a`` and ``b``
    vanish (-2: never); and +-1 when a balance is left in the stream's direction
    ``(thx, thy)`` (else 0).
    """
    Ra = r + pos[a, 3]
    forced = 0.0
    if b < 0:
        hx, hy, rho = horizontal_unit(vx, vy)
        if balance or rho <= 1e-10 * Ra:
            hx = thx
            hy = thy
            forced = 1.0
        offset[0] = 0.0
        offset[1] = 0.0
        offset[2] = 0.0
        e1[0] = 0.0
        e1[1] = 0.0
        e1[2] = 1.0
        e2[0] = hx
        e2[1] = hy
        e2[2] = 0.0
        # the force on a falls to zero at its equator
        return ARC_MOVES, Ra, 0.0, -2.0, forced
    Rb = r + pos[b, 3]
    bx = periodic_difference(pos[b, 0] - pos[a, 0], width)
    by = periodic_difference(pos[b, 1] - pos[a, 1], width)
    bz = pos[b, 2] - pos[a, 2]
    D = math.sqrt(bx * bx + by * by + bz * bz)
    ux = bx / D
    uy = by / D
    uz = bz / D
    sa = (Ra * Ra - Rb * Rb + D * D) / (2.0 * D)
    arc_radius = math.sqrt(max(0.0, Ra * Ra - sa * sa))
    offset[0] = sa * ux
    offset[1] = sa * uy
    offset[2] = sa * uz
    sw = math.sqrt(ux * ux + uy * uy)
    if sw <= 1e-12:
        return ARC_DEGENERATE, arc_radius, -2.0, -2.0, 0.0
    # e1: the upward direction in the circle's plane; e2 = u x e1, horizontal
    e1[0] = -uz * ux / sw
    e1[1] = -uz * uy / sw
    e1[2] = sw
    e2[0] = -uy / sw
    e2[1] = ux / sw
    e2[2] = 0.0
    wx = vx - offset[0]
    wy = vy - offset[1]
    wz = vz - offset[2]
    cs = wx * e1[0] + wy * e1[1] + wz * e1[2]
    sn = wx * e2[0] + wy * e2[1]
    if balance:
        if cs < 0.0:
            return ARC_AT_BOTTOM, arc_radius, -2.0, -2.0, 0.0
        # the top of the groove circle: leave it on the stream's side
        forced = 1.0 if thx * e2[0] + thy * e2[1] >= 0.0 else -1.0
        sn = 0.0
    if sn < 0.0 or forced < 0.0:
        e2[0] = -e2[0]
        e2[1] = -e2[1]
    # force on a (b): alpha + beta cos t, positive now; zero at cos t = -alpha/beta
    cg = (sa * (sa - D) + arc_radius * arc_radius) / (Ra * Rb)
    al_a = sa * uz / Ra - cg * (sa - D) * uz / Rb
    be_a = arc_radius * sw * (1.0 / Ra - cg / Rb)
    al_b = (sa - D) * uz / Rb - cg * sa * uz / Ra
    be_b = arc_radius * sw * (1.0 / Rb - cg / Ra)
    rel_a = -al_a / be_a if be_a > 0.0 else -2.0
    rel_b = -al_b / be_b if be_b > 0.0 else -2.0
    return ARC_MOVES, arc_radius, rel_a, rel_b, forced


@njit(cache=True, error_model="numpy")
def arc_ends(
    vx: float,
    vy: float,
    vz: float,
    r: float,
    az: float,
    offset: np.ndarray,
    arc_radius: float,
    e1: np.ndarray,
    e2: np.ndarray,
    rel_a: float,
    rel_b: float,
) -> tuple[float, float, float, float, int, int]:
    """Start and end of an arc before any contact: ``(cos t0, sin t0, cos t1, sin t1, ev,
    which)``, the end being the floor, a force vanishing (``which`` 0 for ``a``, 1 for
    ``b``, else -1) or the circle's lowest point."""
    wx = vx - offset[0]
    wy = vy - offset[1]
    wz = vz - offset[2]
    # where the arc starts: (cos t0, sin t0) with sin t0 >= 0 (e2 points downhill)
    cs0 = wx * e1[0] + wy * e1[1] + wz * e1[2]
    sn0 = wx * e2[0] + wy * e2[1] + wz * e2[2]
    h0 = math.sqrt(cs0 * cs0 + sn0 * sn0)
    if h0 > 0.0:
        cs0 /= h0
        sn0 /= h0
    else:
        cs0 = 1.0
        sn0 = 0.0
    if sn0 < 0.0:
        sn0 = 0.0
        cs0 = 1.0 if cs0 >= 0.0 else -1.0
    cos_end = -1.0
    ev = EVENT_BOTTOM
    which = -1
    cz = arc_radius * e1[2]
    if cz > 0.0:
        cf = (r - az - offset[2]) / cz
        if cf > cos_end:
            cos_end = cf
            ev = EVENT_FLOOR
    if rel_a > cos_end and rel_a < cs0 + 1e-15:
        cos_end = rel_a
        ev = EVENT_RELEASE
        which = 0
    if rel_b > cos_end and rel_b < cs0 + 1e-15:
        cos_end = rel_b
        ev = EVENT_RELEASE
        which = 1
    if cos_end >= cs0:
        return cs0, sn0, cs0, sn0, ev, which
    return cs0, sn0, cos_end, math.sqrt(max(0.0, 1.0 - cos_end * cos_end)), ev, which


@njit(cache=True, error_model="numpy")
def retouch(
    touch: np.ndarray,
    nt: int,
    left: np.ndarray,
    released: int,
    a: int,
    b: int,
    hit: int,
    px: float,
    py: float,
    pz: float,
    r: float,
    pos: np.ndarray,
    width: float,
) -> tuple[int, int]:
    """The spheres touched after an event: the supports kept, the others still in contact,
    the sphere ``hit`` (if any); the released support goes to ``left``. Returns
    ``(nt, nleft)``."""
    nleft = 0
    keep = 0
    for i in range(nt):
        k = touch[i]
        if k == released:
            left[nleft] = k
            nleft += 1
            continue
        if k != a and k != b:
            ddx = periodic_difference(px - pos[k, 0], width)
            ddy = periodic_difference(py - pos[k, 1], width)
            ddz = pz - pos[k, 2]
            Rk = r + pos[k, 3]
            if ddx * ddx + ddy * ddy + ddz * ddz > (Rk * (1.0 + TOUCH_TOL)) ** 2:
                continue
        touch[keep] = k
        keep += 1
    if hit >= 0 and keep < touch.shape[0]:
        for i in range(keep):
            if touch[i] == hit:
                return keep, nleft
        touch[keep] = hit
        keep += 1
    return keep, nleft


@njit(cache=True, error_model="numpy")
def settle_on_three(
    px: float,
    py: float,
    pz: float,
    r: float,
    i0: int,
    i1: int,
    i2: int,
    pos: np.ndarray,
    width: float,
) -> tuple[float, float, float]:
    """The centre touching spheres ``i0, i1, i2`` exactly, next to ``(px, py, pz)``.

    Two Newton steps on ``|c - c_k|^2 = (r + r_k)^2`` from a point within rounding of the
    answer; returns the point unchanged if the three centres are degenerate.
    """
    # coordinates relative to the current point
    ax = periodic_difference(pos[i0, 0] - px, width)
    ay = periodic_difference(pos[i0, 1] - py, width)
    az = pos[i0, 2] - pz
    bx = periodic_difference(pos[i1, 0] - px, width)
    by = periodic_difference(pos[i1, 1] - py, width)
    bz = pos[i1, 2] - pz
    cx = periodic_difference(pos[i2, 0] - px, width)
    cy = periodic_difference(pos[i2, 1] - py, width)
    cz = pos[i2, 2] - pz
    ra = r + pos[i0, 3]
    rb = r + pos[i1, 3]
    rc = r + pos[i2, 3]
    ux = 0.0
    uy = 0.0
    uz = 0.0
    for _ in range(2):
        # J d = F with rows J_k = 2 (u - c_k), F_k = |u - c_k|^2 - R_k^2 (Cramer's rule)
        a0, a1, a2 = 2.0 * (ux - ax), 2.0 * (uy - ay), 2.0 * (uz - az)
        b0, b1, b2 = 2.0 * (ux - bx), 2.0 * (uy - by), 2.0 * (uz - bz)
        c0, c1, c2 = 2.0 * (ux - cx), 2.0 * (uy - cy), 2.0 * (uz - cz)
        fa = 0.25 * (a0 * a0 + a1 * a1 + a2 * a2) - ra * ra
        fb = 0.25 * (b0 * b0 + b1 * b1 + b2 * b2) - rb * rb
        fc = 0.25 * (c0 * c0 + c1 * c1 + c2 * c2) - rc * rc
        m0 = b1 * c2 - b2 * c1
        m1 = b2 * c0 - b0 * c2
        m2 = b0 * c1 - b1 * c0
        det = a0 * m0 + a1 * m1 + a2 * m2
        if abs(det) <= 1e-300:
            return px, py, pz
        # the inverse's columns are (b x c, c x a, a x b) / det
        n0 = c1 * a2 - c2 * a1
        n1 = c2 * a0 - c0 * a2
        n2 = c0 * a1 - c1 * a0
        o0 = a1 * b2 - a2 * b1
        o1 = a2 * b0 - a0 * b2
        o2 = a0 * b1 - a1 * b0
        ux -= (m0 * fa + n0 * fb + o0 * fc) / det
        uy -= (m1 * fa + n1 * fb + o1 * fc) / det
        uz -= (m2 * fa + n2 * fb + o2 * fc) / det
    if not (abs(ux) + abs(uy) + abs(uz) <= 1e-3 * r):
        return px, py, pz
    return periodic_wrap(px + ux, width), periodic_wrap(py + uy, width), pz + uz


@njit(cache=True, error_model="numpy")
def overlaps_touched(
    touch: np.ndarray,
    m: int,
    px: float,
    py: float,
    pz: float,
    r: float,
    pos: np.ndarray,
    width: float,
) -> bool:
    """Whether a centre overlaps any of the touched spheres by more than `TOUCH_TOL`."""
    for i in range(m):
        k = touch[i]
        dx = periodic_difference(px - pos[k, 0], width)
        dy = periodic_difference(py - pos[k, 1], width)
        dz = pz - pos[k, 2]
        Rk = r + pos[k, 3]
        if dx * dx + dy * dy + dz * dz < (Rk * (1.0 - TOUCH_TOL)) ** 2:
            return True
    return False


@njit(cache=True, error_model="numpy")
def rest_on_three(
    touch: np.ndarray,
    normals: np.ndarray,
    m: int,
    px: float,
    py: float,
    pz: float,
    r: float,
    s0: int,
    s1: int,
    s2: int,
    pos: np.ndarray,
    width: float,
) -> tuple[float, float, float, int, int, int]:
    """The rest on three supports ``s0, s1, s2``, re-solved onto them exactly.

    With four or more spheres touched (a sphere caged on a lattice), re-solving onto one
    triple can push the centre into another touched sphere by the tolerance those were
    touched to; then the first other triple whose forces hold the sphere (non-negative to
    `RELAX_MU`, at most `MU_MAX`) and whose exact rest overlaps none is taken.
    """
    qx, qy, qz = settle_on_three(px, py, pz, r, s0, s1, s2, pos, width)
    if m <= 3 or not overlaps_touched(touch, m, qx, qy, qz, r, pos, width):
        return qx, qy, qz, s0, s1, s2
    for i in range(m):
        for j in range(i + 1, m):
            for k in range(j + 1, m):
                ok, mu0, mu1, mu2 = triple_forces(normals, i, j, k)
                if not ok or min(mu0, mu1, mu2) < -RELAX_MU or max(mu0, mu1, mu2) > MU_MAX:
                    continue
                t0, t1, t2 = touch[i], touch[j], touch[k]
                ux, uy, uz = settle_on_three(px, py, pz, r, t0, t1, t2, pos, width)
                if not overlaps_touched(touch, m, ux, uy, uz, r, pos, width):
                    return ux, uy, uz, t0, t1, t2
    return qx, qy, qz, s0, s1, s2
