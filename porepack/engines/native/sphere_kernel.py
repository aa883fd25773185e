"""The sphere deposition kernel: fall, roll on one or two supports, rest.

The rule is stated in docs/method.md ("Spheres"): a sphere moves along the steepest
admissible descent, the projection of gravity onto the directions that move into none of
the spheres it touches. `project` computes it by exhaustive active sets over at most four
contact normals; the motion it gives is a vertical fall (no active support), a roll on
the meridian of one support, or a roll down the groove circle of two. Both rolls are arcs
of a circle ``c(t) = o + P + Q (cos t e1 + sin t e2)`` run from ``t0`` towards ``t = pi``
(its lowest point), with ``e2`` horizontal, so that every event is closed-form: a new
sphere touched (a root of ``A cos t + B sin t + C``), the floor, a support whose force
falls to zero (a value of ``cos t``), or the lowest point.

Neighbour search uses a uniform grid of cubic cells, ``head[layer, row, column]`` with
per-cell linked lists (``link``) and the highest occupied layer of each column
(``coltop``); a fall scans the columns under the sphere from the top down and stops as
soon as no lower layer can hold a higher contact, and a roll scans the cells of its arc's
bounding box grown by the reach of a contact. Cost per sphere does not grow with the pack.

Every function is compiled with numba (``cache=True``); each also runs as plain Python
through its ``py_func`` attribute, the twin the tests compare against.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from porepack.domain import minimum_image, wrap

__all__ = [
    "D_TOL",
    "MAX_EVENTS",
    "MU_TOL",
    "STATUS_CONTINUE",
    "STATUS_EVENTS",
    "STATUS_GRID",
    "STATUS_HEIGHT",
    "STATUS_MAX_DISKS",
    "STATUS_NAN",
    "deposit_spheres_chunk",
    "project",
]

#: A sphere whose descent takes more events than this is an error.
MAX_EVENTS = 10_000
#: A support force (per unit weight) at or below this does not push.
MU_TOL = 1e-12
#: A descent direction shorter than this (gravity has length 1) is no motion: a balance.
D_TOL = 1e-10
#: A direction moves into a contact when its normal component is below ``-ADM_TOL``.
ADM_TOL = 1e-12
#: Tolerance in radians for a contact right where an arc starts.
ANGLE_TOL = 1e-10
#: Relative height tolerance for a contact at the current height of a falling sphere.
HEIGHT_TOL = 1e-10
#: A contact whose overlap, were it passed, would stay below ``GRAZE_TOL`` of the smaller
#: radius holds nothing (the path only grazes it) and is passed.
GRAZE_TOL = 1e-12
#: A sphere within ``TOUCH_TOL`` of ``r + r_k`` of sphere ``k`` still touches it.
TOUCH_TOL = 1e-12
_EPS = 2.220446049250313e-16
_TWO_PI = 2.0 * math.pi

STATUS_CONTINUE = 0
STATUS_HEIGHT = 1
STATUS_MAX_DISKS = 2
STATUS_GRID = 3
STATUS_EVENTS = -1
STATUS_NAN = -2

_FLOOR = -1
_NONE = -3

_EV_CONTACT = 0
_EV_FLOOR = 1
_EV_RELEASE = 2
_EV_BOTTOM = 3


@njit(cache=True, error_model="numpy")
def project(nrm: np.ndarray, m: int) -> tuple[int, float, float, float]:
    """Steepest admissible descent for ``m <= 4`` contact normals ``nrm[:m]``.

    Minimises ``|g + sum_k mu_k n_k|`` over ``mu >= 0`` (``g = -e_z``) by exhaustive active
    sets, the smallest first. Returns ``(mask, dx, dy, dz)``: the bit mask of the supports
    whose force is positive (bit ``k`` for ``nrm[k]``) and the descent direction
    ``d* = g + sum mu_k n_k``, zero when the forces balance gravity.
    """
    # no support: free fall, when no normal points up
    ok = True
    for k in range(m):
        if nrm[k, 2] > ADM_TOL:
            ok = False
            break
    if ok:
        return 0, 0.0, 0.0, -1.0
    best_mask = -1
    bdx = 0.0
    bdy = 0.0
    bdz = 0.0
    for size in range(1, min(m, 3) + 1):
        for mask in range(1, 1 << m):
            # popcount of a mask below 16
            cnt = (mask & 1) + ((mask >> 1) & 1) + ((mask >> 2) & 1) + ((mask >> 3) & 1)
            if cnt != size:
                continue
            i0 = -1
            i1 = -1
            i2 = -1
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
            valid = True
            if size == 1:
                mu0 = nrm[i0, 2]
                if mu0 <= MU_TOL:
                    continue
                dx += mu0 * nrm[i0, 0]
                dy += mu0 * nrm[i0, 1]
                dz += mu0 * nrm[i0, 2]
            elif size == 2:
                c = nrm[i0, 0] * nrm[i1, 0] + nrm[i0, 1] * nrm[i1, 1] + nrm[i0, 2] * nrm[i1, 2]
                det = 1.0 - c * c
                if det <= 1e-14:
                    continue
                mu0 = (nrm[i0, 2] - c * nrm[i1, 2]) / det
                mu1 = (nrm[i1, 2] - c * nrm[i0, 2]) / det
                if mu0 <= MU_TOL or mu1 <= MU_TOL:
                    continue
                dx += mu0 * nrm[i0, 0] + mu1 * nrm[i1, 0]
                dy += mu0 * nrm[i0, 1] + mu1 * nrm[i1, 1]
                dz += mu0 * nrm[i0, 2] + mu1 * nrm[i1, 2]
            else:
                # three independent normals: the forces balance gravity exactly, e_z = N mu
                ax, ay, az = nrm[i0, 0], nrm[i0, 1], nrm[i0, 2]
                bx, by, bz = nrm[i1, 0], nrm[i1, 1], nrm[i1, 2]
                cx, cy, cz = nrm[i2, 0], nrm[i2, 1], nrm[i2, 2]
                det = (
                    ax * (by * cz - bz * cy) - bx * (ay * cz - az * cy) + cx * (ay * bz - az * by)
                )
                if abs(det) <= 1e-14:
                    continue
                # Cramer's rule for N mu = (0, 0, 1)
                mu0 = (bx * cy - by * cx) / det
                mu1 = (cx * ay - cy * ax) / det
                mu2 = (ax * by - ay * bx) / det
                if mu0 <= MU_TOL or mu1 <= MU_TOL or mu2 <= MU_TOL:
                    continue
                dz = 0.0
            if size < 3:
                for k in range(m):
                    if not (mask >> k & 1):
                        if nrm[k, 0] * dx + nrm[k, 1] * dy + nrm[k, 2] * dz < -ADM_TOL:
                            valid = False
                            break
            if valid:
                best_mask = mask
                bdx = dx
                bdy = dy
                bdz = dz
                break
        if best_mask >= 0:
            break
    if best_mask < 0:
        # no subset qualifies only when the normals are degenerate: treat as a balance
        # on all of them (the caller rests or reports)
        return (1 << m) - 1, 0.0, 0.0, 0.0
    return best_mask, bdx, bdy, bdz


@njit(cache=True, error_model="numpy", inline="always")
def _cells(lo: float, hi: float, cw: float, n: int) -> tuple[int, int]:
    """Cell index range ``[c0, c1]`` (unwrapped) covering ``[lo, hi]``, at most ``n`` cells."""
    c0 = math.floor(lo / cw)
    c1 = math.floor(hi / cw)
    if c1 - c0 + 1 > n:
        c1 = c0 + n - 1
    return c0, c1


@njit(cache=True, error_model="numpy")
def fall(
    px: float,
    py: float,
    pz: float,
    r: float,
    skip: np.ndarray,
    nskip: int,
    X: np.ndarray,
    Y: np.ndarray,
    Z: np.ndarray,
    R: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    coltop: np.ndarray,
    width: float,
    cw: float,
    rmax: float,
) -> tuple[int, float]:
    """First contact of a sphere falling vertically from ``(px, py, pz)``.

    Returns ``(j, z)``: the sphere ``j`` it lands on and the height of its centre then, or
    ``(-1, r)`` when it reaches the floor first. Spheres ``skip[:nskip]`` are ignored (those
    it just left).
    """
    ncols = coltop.shape[0]
    reach = r + rmax
    cx0, cx1 = _cells(px - reach, px + reach, cw, ncols)
    cy0, cy1 = _cells(py - reach, py + reach, cw, ncols)
    top = -1
    for cy in range(cy0, cy1 + 1):
        for cx in range(cx0, cx1 + 1):
            t = coltop[cy % ncols, cx % ncols]
            if t > top:
                top = t
    if top < 0:
        return -1, r
    if pz < (top + 1) * cw:
        top = int(pz // cw)
    limit = pz + HEIGHT_TOL * r
    best = -np.inf
    bj = -1
    for k in range(top, -1, -1):
        if best >= (k + 1) * cw + reach:
            break
        for cy in range(cy0, cy1 + 1):
            for cx in range(cx0, cx1 + 1):
                j = head[k, cy % ncols, cx % ncols]
                while j >= 0:
                    dx = minimum_image(px - X[j], width, True)
                    dy = minimum_image(py - Y[j], width, True)
                    contact = r + R[j]
                    q = contact * contact - dx * dx - dy * dy
                    small = min(r, R[j])
                    if q > 2.0 * contact * GRAZE_TOL * small + 16.0 * _EPS * contact * contact:
                        zc = Z[j] + math.sqrt(q)
                        if zc <= limit and zc > best:
                            passed = False
                            for s in range(nskip):
                                if skip[s] == j:
                                    passed = True
                            if not passed:
                                best = zc
                                bj = j
                    j = link[j]
    if bj < 0 or best <= r:
        return -1, r
    return bj, best


@njit(cache=True, error_model="numpy", inline="always")
def _extent(p: float, a1: float, a2: float, t0: float, t1: float) -> tuple[float, float]:
    """Range of ``p + a1 cos t + a2 sin t`` over ``t`` in ``[t0, t1]`` (``t1 - t0 <= pi``)."""
    v0 = p + a1 * math.cos(t0) + a2 * math.sin(t0)
    v1 = p + a1 * math.cos(t1) + a2 * math.sin(t1)
    lo = min(v0, v1)
    hi = max(v0, v1)
    amp = math.sqrt(a1 * a1 + a2 * a2)
    if amp > 0.0:
        phi = math.atan2(a2, a1)  # the maximum; the minimum is at phi + pi
        for target in (phi, phi + math.pi):
            s = target - t0
            s -= _TWO_PI * math.floor(s / _TWO_PI)
            if s <= t1 - t0:
                if target == phi:
                    hi = p + amp
                else:
                    lo = p - amp
    return lo, hi


@njit(cache=True, error_model="numpy")
def arc_contact(
    ox: float,
    oy: float,
    oz: float,
    P: np.ndarray,
    Q: float,
    e1: np.ndarray,
    e2: np.ndarray,
    t0: float,
    t1: float,
    r: float,
    skip: np.ndarray,
    nskip: int,
    late: np.ndarray,
    nlate: int,
    X: np.ndarray,
    Y: np.ndarray,
    Z: np.ndarray,
    R: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    toplayer: int,
    width: float,
    cw: float,
    rmax: float,
) -> tuple[int, float]:
    """First sphere the arc ``o + P + Q (cos t e1 + sin t e2)``, ``t0 <= t <= t1``, enters.

    Returns ``(k, t)``, or ``(-1, t1)`` when no sphere is entered before ``t1``. Spheres
    ``skip[:nskip]`` are ignored (the supports of the arc and those it just left at a
    tangent); spheres ``late[:nlate]`` (touched at ``t0`` and being left) count only when
    entered again strictly later.
    """
    ncols = head.shape[1]
    nlay = head.shape[0]
    reach = r + rmax
    xlo, xhi = _extent(ox + P[0], Q * e1[0], Q * e2[0], t0, t1)
    ylo, yhi = _extent(oy + P[1], Q * e1[1], Q * e2[1], t0, t1)
    zlo, zhi = _extent(oz + P[2], Q * e1[2], Q * e2[2], t0, t1)
    cx0, cx1 = _cells(xlo - reach, xhi + reach, cw, ncols)
    cy0, cy1 = _cells(ylo - reach, yhi + reach, cw, ncols)
    k0 = max(0, int((zlo - reach) // cw))
    k1 = min(nlay - 1, toplayer, int((zhi + reach) // cw))
    best = t1
    bk = -1
    for lay in range(k0, k1 + 1):
        for cy in range(cy0, cy1 + 1):
            for cx in range(cx0, cx1 + 1):
                k = head[lay, cy % ncols, cx % ncols]
                while k >= 0:
                    # w = P - c_k, relative to the origin o
                    wx = P[0] - minimum_image(X[k] - ox, width, True)
                    wy = P[1] - minimum_image(Y[k] - oy, width, True)
                    wz = P[2] - (Z[k] - oz)
                    Rk = r + R[k]
                    w2 = wx * wx + wy * wy + wz * wz
                    lim = Q + Rk
                    if w2 < lim * lim:
                        A = 2.0 * Q * (wx * e1[0] + wy * e1[1] + wz * e1[2])
                        B = 2.0 * Q * (wx * e2[0] + wy * e2[1] + wz * e2[2])
                        C = w2 + Q * Q - Rk * Rk
                        M = math.sqrt(A * A + B * B)
                        small = min(r, R[k])
                        # an entering root needs min f = C - M < 0 beyond the graze
                        if M > 0.0 and -2.0 * Rk * GRAZE_TOL * small > C - M and C + M > 0.0:
                            te = math.atan2(B, A) + math.acos(max(-1.0, min(1.0, -C / M)))
                            te -= _TWO_PI * math.floor((te - (t0 - ANGLE_TOL)) / _TWO_PI)
                            use = True
                            for s in range(nskip):
                                if skip[s] == k:
                                    use = False
                            if use:
                                for s in range(nlate):
                                    if late[s] == k and te <= t0 + ANGLE_TOL:
                                        use = False
                            if use and te <= best:
                                best = te
                                bk = k
                    k = link[k]
    return bk, best


@njit(cache=True, error_model="numpy")
def settle_on_three(
    px: float,
    py: float,
    pz: float,
    r: float,
    i0: int,
    i1: int,
    i2: int,
    X: np.ndarray,
    Y: np.ndarray,
    Z: np.ndarray,
    R: np.ndarray,
    width: float,
) -> tuple[float, float, float]:
    """The centre touching spheres ``i0, i1, i2`` exactly, next to ``(px, py, pz)``.

    Two Newton steps on ``|c - c_k|^2 = (r + r_k)^2`` from a point within rounding of the
    answer; returns the point unchanged if the three centres are degenerate.
    """
    # coordinates relative to the current point
    cx = np.empty(3)
    cy = np.empty(3)
    cz = np.empty(3)
    rr = np.empty(3)
    for c, k in enumerate((i0, i1, i2)):
        cx[c] = minimum_image(X[k] - px, width, True)
        cy[c] = minimum_image(Y[k] - py, width, True)
        cz[c] = Z[k] - pz
        rr[c] = r + R[k]
    ux = 0.0
    uy = 0.0
    uz = 0.0
    for _ in range(2):
        # J d = F with rows J_k = 2 (u - c_k), F_k = |u - c_k|^2 - R_k^2
        a = np.empty((3, 3))
        f = np.empty(3)
        for c in range(3):
            a[c, 0] = 2.0 * (ux - cx[c])
            a[c, 1] = 2.0 * (uy - cy[c])
            a[c, 2] = 2.0 * (uz - cz[c])
            f[c] = (ux - cx[c]) ** 2 + (uy - cy[c]) ** 2 + (uz - cz[c]) ** 2 - rr[c] ** 2
        det = (
            a[0, 0] * (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1])
            - a[0, 1] * (a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0])
            + a[0, 2] * (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0])
        )
        if abs(det) <= 1e-30:
            return px, py, pz
        d0 = (
            f[0] * (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1])
            - a[0, 1] * (f[1] * a[2, 2] - a[1, 2] * f[2])
            + a[0, 2] * (f[1] * a[2, 1] - a[1, 1] * f[2])
        ) / det
        d1 = (
            a[0, 0] * (f[1] * a[2, 2] - a[1, 2] * f[2])
            - f[0] * (a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0])
            + a[0, 2] * (a[1, 0] * f[2] - f[1] * a[2, 0])
        ) / det
        d2 = (
            a[0, 0] * (a[1, 1] * f[2] - f[1] * a[2, 1])
            - a[0, 1] * (a[1, 0] * f[2] - f[1] * a[2, 0])
            + f[0] * (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0])
        ) / det
        ux -= d0
        uy -= d1
        uz -= d2
    if not (abs(ux) + abs(uy) + abs(uz) <= 1e-6 * r):
        return px, py, pz
    return wrap(px + ux, width, True), wrap(py + uy, width, True), pz + uz


@njit(cache=True, error_model="numpy", inline="always")
def _unit_h(x: float, y: float) -> tuple[float, float, float]:
    n = math.sqrt(x * x + y * y)
    return x / n, y / n, n


@njit(cache=True, error_model="numpy")
def deposit_spheres_chunk(
    xs: np.ndarray,
    ys: np.ndarray,
    rs: np.ndarray,
    thetas: np.ndarray,
    X: np.ndarray,
    Y: np.ndarray,
    Z: np.ndarray,
    R: np.ndarray,
    support: np.ndarray,
    events: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    coltop: np.ndarray,
    n: int,
    width: float,
    cw: float,
    rmax: float,
    height: float,
    max_spheres: int,
) -> tuple[int, int, int, int]:
    """Deposit stream particles ``(xs, ys, rs, thetas)`` one by one onto ``n`` spheres.

    The state arrays ``X, Y, Z, R, support, events, link`` must have room for
    ``n + len(xs)`` spheres. Returns ``(n, status, consumed, layers)`` as the disk kernel
    does: the new count, why it returned (`STATUS_CONTINUE`, `STATUS_HEIGHT`,
    `STATUS_MAX_DISKS`, `STATUS_GRID` when particle ``consumed`` rests above the grid,
    which must grow to ``layers`` layers before the call is repeated from that particle,
    or an error `STATUS_EVENTS` / `STATUS_NAN` for particle ``consumed - 1``) and how many
    particles it took.
    """
    ncols = coltop.shape[0]
    toplayer = int(np.int64(-1))
    for cy in range(ncols):
        for cx in range(ncols):
            if coltop[cy, cx] > toplayer:
                toplayer = coltop[cy, cx]
    touch = np.empty(8, dtype=np.int64)  # spheres touched now
    left = np.empty(8, dtype=np.int64)  # supports just released at a tangent
    skip = np.empty(16, dtype=np.int64)
    late = np.empty(8, dtype=np.int64)
    nrm = np.empty((4, 3))
    P = np.empty(3)
    e1 = np.empty(3)
    e2 = np.empty(3)
    for p in range(xs.shape[0]):
        r = rs[p]
        px = xs[p]
        py = ys[p]
        pz = np.inf
        thx = math.cos(thetas[p])
        thy = math.sin(thetas[p])
        nt = 0
        nleft = 0
        nev = 0
        s0 = _NONE
        s1 = _NONE
        s2 = _NONE
        while True:
            nev += 1
            if nev > MAX_EVENTS:
                return n, STATUS_EVENTS, p + 1, 0
            if nt == 0:
                for s in range(nleft):
                    skip[s] = left[s]
                j, zc = fall(
                    px, py, pz, r, skip, nleft, X, Y, Z, R, link, head, coltop, width, cw, rmax
                )
                pz = zc
                nleft = 0
                if j < 0:
                    s0 = _FLOOR
                    break
                touch[0] = j
                nt = 1
            # normals of the touched spheres (at most four take part)
            m = min(nt, 4)
            for i in range(m):
                k = touch[i]
                Rk = r + R[k]
                nrm[i, 0] = minimum_image(px - X[k], width, True) / Rk
                nrm[i, 1] = minimum_image(py - Y[k], width, True) / Rk
                nrm[i, 2] = (pz - Z[k]) / Rk
            mask, dx, dy, dz = project(nrm, m)
            na = 0
            a = -1
            b = -1
            for i in range(m):
                if mask >> i & 1:
                    if a < 0:
                        a = touch[i]
                    elif b < 0:
                        b = touch[i]
                    na += 1
            balance = dx * dx + dy * dy + dz * dz <= D_TOL * D_TOL
            if na == 0:
                # free fall: everything touched is left behind
                for i in range(nt):
                    left[i] = touch[i]
                nleft = nt
                nt = 0
                continue
            if na >= 3 and balance:
                # at rest on three (or on an edge of their triangle with a fourth sphere)
                c = 0
                for i in range(m):
                    if mask >> i & 1 and c < 3:
                        if c == 0:
                            s0 = touch[i]
                        elif c == 1:
                            s1 = touch[i]
                        else:
                            s2 = touch[i]
                        c += 1
                px, py, pz = settle_on_three(px, py, pz, r, s0, s1, s2, X, Y, Z, R, width)
                break
            # the arc: origin at support a
            ax = X[a]
            ay = Y[a]
            az = Z[a]
            vx = minimum_image(px - ax, width, True)
            vy = minimum_image(py - ay, width, True)
            vz = pz - az
            Ra = r + R[a]
            forced = 0.0  # +1 / -1: a balance left in the stream's direction
            if na == 1:
                hx, hy, rho = _unit_h(vx, vy)
                if balance or rho <= 1e-10 * Ra:
                    hx = thx
                    hy = thy
                    forced = 1.0
                P[0] = 0.0
                P[1] = 0.0
                P[2] = 0.0
                Q = Ra
                e1[0] = 0.0
                e1[1] = 0.0
                e1[2] = 1.0
                e2[0] = hx
                e2[1] = hy
                e2[2] = 0.0
                # the force on a falls to zero at its equator
                rel_a = 0.0
                rel_b = -2.0
            else:
                Rb = r + R[b]
                bx = minimum_image(X[b] - ax, width, True)
                by = minimum_image(Y[b] - ay, width, True)
                bz = Z[b] - az
                D = math.sqrt(bx * bx + by * by + bz * bz)
                ux = bx / D
                uy = by / D
                uz = bz / D
                sa = (Ra * Ra - Rb * Rb + D * D) / (2.0 * D)
                Q = math.sqrt(max(0.0, Ra * Ra - sa * sa))
                P[0] = sa * ux
                P[1] = sa * uy
                P[2] = sa * uz
                sw = math.sqrt(ux * ux + uy * uy)
                if sw <= 1e-12:
                    return n, STATUS_NAN, p + 1, 0
                # e1: the upward direction in the circle's plane; e2 = u x e1, horizontal
                e1[0] = -uz * ux / sw
                e1[1] = -uz * uy / sw
                e1[2] = sw
                e2[0] = -uy / sw
                e2[1] = ux / sw
                e2[2] = 0.0
                wx = vx - P[0]
                wy = vy - P[1]
                wz = vz - P[2]
                cs = wx * e1[0] + wy * e1[1] + wz * e1[2]
                sn = wx * e2[0] + wy * e2[1]
                if balance:
                    if cs < 0.0:
                        # the lowest point of the groove: at rest on two
                        s0 = min(a, b)
                        s1 = max(a, b)
                        break
                    # the top of the groove circle: leave it on the stream's side
                    forced = 1.0 if thx * e2[0] + thy * e2[1] >= 0.0 else -1.0
                    sn = 0.0
                if sn < 0.0 or forced < 0.0:
                    e2[0] = -e2[0]
                    e2[1] = -e2[1]
                # force on a (b): alpha + beta cos t, positive now; zero at cos t = -alpha/beta
                cg = (sa * (sa - D) + Q * Q) / (Ra * Rb)
                al_a = sa * uz / Ra - cg * (sa - D) * uz / Rb
                be_a = Q * sw * (1.0 / Ra - cg / Rb)
                al_b = (sa - D) * uz / Rb - cg * sa * uz / Ra
                be_b = Q * sw * (1.0 / Rb - cg / Ra)
                rel_a = -al_a / be_a if be_a > 0.0 else -2.0
                rel_b = -al_b / be_b if be_b > 0.0 else -2.0
            if forced != 0.0:
                # a balance: the forced direction must not move into a touched sphere
                tx = e2[0]
                ty = e2[1]
                blocked = False
                for i in range(m):
                    if not (mask >> i & 1):
                        if nrm[i, 0] * tx + nrm[i, 1] * ty < -ADM_TOL:
                            blocked = True
                if blocked:
                    e2[0] = -tx
                    e2[1] = -ty
                    blocked = False
                    for i in range(m):
                        if not (mask >> i & 1):
                            if nrm[i, 0] * e2[0] + nrm[i, 1] * e2[1] < -ADM_TOL:
                                blocked = True
                    if blocked:
                        # held from both sides: at rest on its supports and a blocker
                        s0 = a
                        s1 = b if b >= 0 else _NONE
                        for i in range(m):
                            k = touch[i]
                            if k != a and k != b:
                                if s1 == _NONE:
                                    s1 = k
                                elif s2 == _NONE:
                                    s2 = k
                        break
            wx = vx - P[0]
            wy = vy - P[1]
            wz = vz - P[2]
            t0 = math.atan2(
                wx * e2[0] + wy * e2[1] + wz * e2[2], wx * e1[0] + wy * e1[1] + wz * e1[2]
            )
            if t0 < 0.0:
                t0 = 0.0
            # the end of the arc before any contact: floor, a release, or the lowest point
            cos_end = -1.0
            ev = _EV_BOTTOM
            released = -1
            cz = Q * e1[2]
            if cz > 0.0:
                cf = (r - az - P[2]) / cz
                if cf > cos_end:
                    cos_end = cf
                    ev = _EV_FLOOR
            c0 = math.cos(t0)
            for which in range(2):
                rel = rel_a if which == 0 else rel_b
                if rel > cos_end and rel < c0 + 1e-15:
                    cos_end = rel
                    ev = _EV_RELEASE
                    released = a if which == 0 else b
            if cos_end > c0:
                cos_end = c0
            t1 = math.acos(max(-1.0, min(1.0, cos_end)))
            if t1 < t0:
                t1 = t0
            # spheres skipped by the contact search: the supports and those just released
            ns = 0
            nl = 0
            for i in range(nt):
                k = touch[i]
                if k in (a, b):
                    skip[ns] = k
                    ns += 1
                else:
                    late[nl] = k
                    nl += 1
            for i in range(nleft):
                skip[ns] = left[i]
                ns += 1
            hit, th = arc_contact(
                ax, ay, az, P, Q, e1, e2, t0, t1, r, skip, ns, late, nl,
                X, Y, Z, R, link, head, toplayer, width, cw, rmax,
            )  # fmt: skip
            if hit >= 0:
                ev = _EV_CONTACT
                released = -1
                t = max(th, t0)
            else:
                t = t1
            ct = math.cos(t)
            st = math.sin(t)
            if ev == _EV_FLOOR:
                ct = cos_end
                st = math.sqrt(max(0.0, 1.0 - ct * ct))
            px = wrap(ax + P[0] + Q * (ct * e1[0] + st * e2[0]), width, True)
            py = wrap(ay + P[1] + Q * (ct * e1[1] + st * e2[1]), width, True)
            pz = az + P[2] + Q * (ct * e1[2] + st * e2[2])
            if ev == _EV_FLOOR:
                pz = r
                s0 = _FLOOR
                break
            if ev == _EV_BOTTOM:
                s0 = min(a, b)
                s1 = max(a, b)
                break
            # the spheres still touched: the supports kept, the others still in contact
            nleft = 0
            keep = 0
            for i in range(nt):
                k = touch[i]
                if k == released:
                    left[nleft] = k
                    nleft += 1
                    continue
                if k != a and k != b:
                    ddx = minimum_image(px - X[k], width, True)
                    ddy = minimum_image(py - Y[k], width, True)
                    ddz = pz - Z[k]
                    Rk = r + R[k]
                    if ddx * ddx + ddy * ddy + ddz * ddz > (Rk * (1.0 + TOUCH_TOL)) ** 2:
                        continue
                touch[keep] = k
                keep += 1
            nt = keep
            if ev == _EV_CONTACT:
                known = False
                for i in range(nt):
                    if touch[i] == hit:
                        known = True
                if not known and nt < 8:
                    touch[nt] = hit
                    nt += 1
        if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(pz)):
            return n, STATUS_NAN, p + 1, 0
        lay = int(pz // cw)
        if lay >= head.shape[0]:
            return n, STATUS_GRID, p, lay + 1
        X[n] = px
        Y[n] = py
        Z[n] = pz
        R[n] = r
        # supports in increasing index order, NONE last
        if s1 != _NONE and s0 > s1:
            s0, s1 = s1, s0
        if s2 != _NONE:
            if s1 > s2:
                s1, s2 = s2, s1
            if s0 > s1:
                s0, s1 = s1, s0
        support[n, 0] = s0
        support[n, 1] = s1
        support[n, 2] = s2
        events[n] = nev
        cx = int(px // cw)
        cy = int(py // cw)
        if cx >= ncols:
            cx = ncols - 1
        if cy >= ncols:
            cy = ncols - 1
        link[n] = head[lay, cy, cx]
        head[lay, cy, cx] = n
        if lay > coltop[cy, cx]:
            coltop[cy, cx] = lay
        if lay > toplayer:
            toplayer = lay
        n += 1
        if pz > height:
            return n, STATUS_HEIGHT, p + 1, 0
        if n >= max_spheres:
            return n, STATUS_MAX_DISKS, p + 1, 0
    return n, STATUS_CONTINUE, xs.shape[0], 0
