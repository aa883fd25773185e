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
    "REC_COLUMNS",
    "STATUS_CONTINUE",
    "STATUS_EVENTS",
    "STATUS_GRID",
    "STATUS_HEIGHT",
    "STATUS_MAX_GRAINS",
    "STATUS_NAN",
    "STATUS_PATHS",
    "deposit_spheres_chunk",
    "no_record",
    "project",
]

#: A sphere whose descent takes more events than this is an error.
MAX_EVENTS = 10_000
#: A support force (per unit weight) at or below this does not push.
MU_TOL = 1e-12
#: A descent direction shorter than this (gravity has length 1) is no motion: a balance.
D_TOL = 1e-10
#: Normals of a support pair (``1 - cos^2``) or triple (the determinant) at or below this
#: are degenerate: two exactly opposite or parallel, three in one plane, as on lattices,
#: where rounding of the normals (about 1e-15 at large coordinates) would otherwise make
#: up forces. The projection then takes the subsets that do not need them.
DEGENERATE = 1e-9
#: The same for three normals (their determinant): three supports with normals within
#: about 1e-6 of one plane would need forces of 1e6 weights to hold a sphere, which only
#: rounding on a lattice produces (normals exactly in one horizontal plane, off by 1e-7).
DEGENERATE_TRIPLE = 1e-6
#: Support forces above ``MU_MAX`` weights come only from near-degenerate normals: a
#: sphere squeezed between two spheres at their equators (exactly horizontal contacts on
#: a lattice, tilted by rounding) is not held by them.
MU_MAX = 1e4
#: Where no active set passes `MU_TOL` and `ADM_TOL` (degenerate normals), forces of three
#: supports down to ``-RELAX_MU`` balancing gravity still make a rest.
RELAX_MU = 1e-6
#: A direction moves into a contact when its normal component is below ``-ADM_TOL``.
ADM_TOL = 1e-12
#: Tolerance in radians for a contact right where an arc starts.
ANGLE_TOL = 1e-10
#: Relative height tolerance for a contact at the current height of a falling sphere.
HEIGHT_TOL = 1e-10
#: A contact whose overlap, were it passed, would stay below ``GRAZE_TOL`` of the smaller
#: radius holds nothing (the path only grazes it) and is passed.
GRAZE_TOL = 1e-12
#: Spheres entered within ``TIE_TOL`` (arc key, about radians) of the first entry along
#: an arc, or met within ``TIE_TOL`` of the radius below the highest contact of a fall,
#: are touched at the same event: the projection must see them all (on lattices the
#: motion after a contact can be tangent to a second sphere touched at the same point
#: and curve into it).
TIE_TOL = 1e-9
#: A sphere within ``TOUCH_TOL`` of ``r + r_k`` of sphere ``k`` still touches it.
TOUCH_TOL = 1e-10
_EPS = 2.220446049250313e-16

STATUS_CONTINUE = 0
STATUS_HEIGHT = 1
STATUS_MAX_GRAINS = 2
STATUS_GRID = 3
STATUS_PATHS = 4
STATUS_EVENTS = -1
STATUS_NAN = -2

_FLOOR = -1
_NONE = -3

_EV_CONTACT = 0
_EV_FLOOR = 1
_EV_RELEASE = 2
_EV_BOTTOM = 3

#: Columns of a path record row: grain, kind, start (x, y, z), end (x, y, z), arc centre
#: (x, y, z), arc radius, e1 (3), e2 (3), cos and sin of the start and end angles (see
#: docs/films.md); kinds as in `porepack.engines.native.paths`.
REC_COLUMNS = 22
_REC_LINE = 0.0
_REC_ARC = 1.0


def no_record() -> np.ndarray:
    """The record buffer of a deposition that records no paths: zero rows."""
    return np.empty((0, REC_COLUMNS))


@njit(cache=True, error_model="numpy")
def _write_line(
    rec: np.ndarray,
    row: int,
    grain: int,
    x0: float,
    y0: float,
    z0: float,
    x1: float,
    y1: float,
    z1: float,
) -> None:
    """Write a straight segment into row ``row`` of the record buffer."""
    rec[row, :] = 0.0
    rec[row, 0] = grain
    rec[row, 1] = _REC_LINE
    rec[row, 2] = x0
    rec[row, 3] = y0
    rec[row, 4] = z0
    rec[row, 5] = x1
    rec[row, 6] = y1
    rec[row, 7] = z1


@njit(cache=True, error_model="numpy")
def _write_arc(
    rec: np.ndarray,
    row: int,
    grain: int,
    x0: float,
    y0: float,
    z0: float,
    x1: float,
    y1: float,
    z1: float,
    o: np.ndarray,
    Q: float,
    e1: np.ndarray,
    e2: np.ndarray,
    c0: float,
    s0: float,
    c1: float,
    s1: float,
) -> None:
    """Write an arc ``o + Q (cos t e1 + sin t e2)`` into row ``row`` of the record buffer."""
    _write_line(rec, row, grain, x0, y0, z0, x1, y1, z1)
    rec[row, 1] = _REC_ARC
    for k in range(3):
        rec[row, 8 + k] = o[k]
        rec[row, 12 + k] = e1[k]
        rec[row, 15 + k] = e2[k]
    rec[row, 11] = Q
    rec[row, 18] = c0
    rec[row, 19] = s0
    rec[row, 20] = c1
    rec[row, 21] = s1


@njit(cache=True, error_model="numpy")
def _image(d: float, width: float) -> float:
    """Minimum-image difference in a periodic direction (`porepack.domain.minimum_image`)."""
    return minimum_image(d, width, True)


@njit(cache=True, error_model="numpy")
def _wrap(x: float, width: float) -> float:
    """A periodic coordinate wrapped into ``[0, width)`` (`porepack.domain.wrap`)."""
    return wrap(x, width, True)


@njit(cache=True, error_model="numpy")
def _triple_forces(nrm: np.ndarray, i: int, j: int, k: int) -> tuple[bool, float, float, float]:
    """Forces ``mu`` with ``N mu = e_z`` for the normals ``i, j, k`` (Cramer's rule).

    Returns ``(False, 0, 0, 0)`` when the three are degenerate (`DEGENERATE_TRIPLE`).
    """
    ax, ay, az = nrm[i, 0], nrm[i, 1], nrm[i, 2]
    bx, by, bz = nrm[j, 0], nrm[j, 1], nrm[j, 2]
    cx, cy, cz = nrm[k, 0], nrm[k, 1], nrm[k, 2]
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
def project(nrm: np.ndarray, m: int) -> tuple[int, float, float, float]:
    """Steepest admissible descent for ``m <= 8`` contact normals ``nrm[:m]``.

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
            # not literals: they would type a first compilation of _triple_forces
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
                mu0 = nrm[i0, 2]
                if mu0 <= MU_TOL:
                    continue
                dx += mu0 * nrm[i0, 0]
                dy += mu0 * nrm[i0, 1]
                dz += mu0 * nrm[i0, 2]
            elif size == 2:
                c = nrm[i0, 0] * nrm[i1, 0] + nrm[i0, 1] * nrm[i1, 1] + nrm[i0, 2] * nrm[i1, 2]
                det = 1.0 - c * c
                if det <= DEGENERATE:
                    continue
                mu0 = (nrm[i0, 2] - c * nrm[i1, 2]) / det
                mu1 = (nrm[i1, 2] - c * nrm[i0, 2]) / det
                if mu0 <= MU_TOL or mu1 <= MU_TOL or max(mu0, mu1) > MU_MAX:
                    continue
                dx += mu0 * nrm[i0, 0] + mu1 * nrm[i1, 0]
                dy += mu0 * nrm[i0, 1] + mu1 * nrm[i1, 1]
                dz += mu0 * nrm[i0, 2] + mu1 * nrm[i1, 2]
            else:
                # three independent normals: the forces balance gravity exactly, e_z = N mu
                ok, mu0, mu1, mu2 = _triple_forces(nrm, i0, i1, i2)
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
                    into = -(nrm[k, 0] * dx + nrm[k, 1] * dy + nrm[k, 2] * dz)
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
    pos: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    coltop: np.ndarray,
    width: float,
    cw: float,
    rmax: float,
    best: float,
    bj: int,
    tie_k: np.ndarray,
    tie_key: np.ndarray,
    ntie: int,
) -> tuple[int, float, int]:
    """First contact of a sphere falling vertically from ``(px, py, pz)`` in one size class.

    ``head``, ``coltop``, ``cw`` and ``rmax`` are the grid of one class of settled spheres
    and its largest radius; ``(bj, best)`` is the highest contact found so far (``(-1,
    -inf)`` at first). Returns the highest contact ``(j, z)`` with this class included: the
    sphere it lands on and the height of its centre then, and the number of spheres met
    within `TIE_TOL` of the radius below the highest so far (recorded in ``tie_k`` with
    their heights in ``tie_key``). Spheres ``skip[:nskip]`` are ignored (those it just
    left).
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
        return bj, best, ntie
    if pz < (top + 1) * cw:
        top = math.floor(pz / cw)
    limit = pz + HEIGHT_TOL * r
    for k in range(top, -1, -1):
        if best >= (k + 1) * cw + reach:
            break
        for cy in range(cy0, cy1 + 1):
            cyw = cy % ncols
            sy = py - (cy - cyw) // ncols * width
            for cx in range(cx0, cx1 + 1):
                cxw = cx % ncols
                sx = px - (cx - cxw) // ncols * width
                j = head[k, cyw, cxw]
                while j >= 0:
                    dx = sx - pos[j, 0]
                    dy = sy - pos[j, 1]
                    contact = r + pos[j, 3]
                    q = contact * contact - dx * dx - dy * dy
                    small = min(r, pos[j, 3])
                    if q > 2.0 * contact * GRAZE_TOL * small + 16.0 * _EPS * contact * contact:
                        zc = pos[j, 2] + math.sqrt(q)
                        # ties go to the lower index, so the cell layout never matters
                        if zc <= limit and zc >= best - TIE_TOL * r:
                            passed = False
                            for s in range(nskip):
                                if skip[s] == j:
                                    passed = True
                            if not passed and ntie < tie_k.shape[0]:
                                tie_k[ntie] = j
                                tie_key[ntie] = zc
                                ntie += 1
                            if not passed and (zc > best or (zc == best and j < bj)):
                                best = zc
                                bj = j
                    j = link[j]
    return bj, best, ntie


@njit(cache=True, error_model="numpy")
def _extent(
    p: float, a1: float, a2: float, c0: float, s0: float, c1: float, s1: float
) -> tuple[float, float]:
    """Range of ``p + a1 cos t + a2 sin t`` over an arc of at most ``pi`` from ``t0`` to
    ``t1``, given by their cosines and sines: the end values, and the amplitude where the
    derivative changes sign inside (at most once on such an arc)."""
    v0 = p + a1 * c0 + a2 * s0
    v1 = p + a1 * c1 + a2 * s1
    lo = min(v0, v1)
    hi = max(v0, v1)
    g0 = a2 * c0 - a1 * s0
    g1 = a2 * c1 - a1 * s1
    if g0 > 0.0 >= g1:
        hi = p + math.sqrt(a1 * a1 + a2 * a2)
    elif g0 < 0.0 <= g1:
        lo = p - math.sqrt(a1 * a1 + a2 * a2)
    return lo, hi


@njit(cache=True, error_model="numpy")
def arc_key(cd: float, sd: float) -> float:
    """Monotone stand-in for the angle ``d`` in ``[0, pi]`` from ``(cos d, sin d)``.

    ``sin d`` up to a right angle, ``2 - sin d`` beyond: exact near 0, where ties between
    contacts need it, and free of trigonometry.
    """
    return sd if cd >= 0.0 else 2.0 - sd


@njit(cache=True, error_model="numpy")
def arc_contact(
    ox: float,
    oy: float,
    oz: float,
    P: np.ndarray,
    Q: float,
    e1: np.ndarray,
    e2: np.ndarray,
    c0: float,
    s0: float,
    c1: float,
    s1: float,
    r: float,
    skip: np.ndarray,
    nskip: int,
    late: np.ndarray,
    nlate: int,
    pos: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    toplayer: int,
    width: float,
    cw: float,
    rmax: float,
    bk: int,
    bc: float,
    bs: float,
    tie_k: np.ndarray,
    tie_key: np.ndarray,
    ntie: int,
) -> tuple[int, float, float, int]:
    """First sphere the arc ``o + P + Q (cos t e1 + sin t e2)``, ``t0 <= t <= t1``, enters.

    The ends are given by ``(c0, s0) = (cos t0, sin t0)`` and ``(c1, s1)``, with
    ``0 <= t1 - t0 <= pi``. Returns ``(k, cos t, sin t)`` at the entry, or ``(-1, c1, s1)``
    when no sphere is entered before ``t1``, searching one size class (its grid ``head``,
    ``cw`` and largest radius ``rmax``) on top of the earliest entry ``(bk, bc, bs)`` found
    so far (``(-1, c1, s1)`` at first). Every sphere entered up to `TIE_TOL` after the
    earliest entry so far is recorded in ``tie_k, tie_key`` (``ntie`` of them, returned
    updated), so that the caller can take all spheres touched at the event. Spheres
    ``skip[:nskip]`` are ignored (the supports of the arc and those it just left at a
    tangent); spheres ``late[:nlate]`` (touched at ``t0`` and being left) count only when
    entered again strictly later.
    """
    ncols = head.shape[1]
    nlay = head.shape[0]
    reach = r + rmax
    if toplayer < 0:
        return bk, bc, bs, ntie
    xlo, xhi = _extent(ox + P[0], Q * e1[0], Q * e2[0], c0, s0, c1, s1)
    ylo, yhi = _extent(oy + P[1], Q * e1[1], Q * e2[1], c0, s0, c1, s1)
    zlo, zhi = _extent(oz + P[2], Q * e1[2], Q * e2[2], c0, s0, c1, s1)
    cx0, cx1 = _cells(xlo - reach, xhi + reach, cw, ncols)
    cy0, cy1 = _cells(ylo - reach, yhi + reach, cw, ncols)
    k0 = max(0, math.floor((zlo - reach) / cw))
    k1 = min(nlay - 1, toplayer, math.floor((zhi + reach) / cw))
    # the arc's bounding box relative to o
    bx0 = xlo - ox
    bx1 = xhi - ox
    by0 = ylo - oy
    by1 = yhi - oy
    bz0 = zlo - oz
    bz1 = zhi - oz
    pz_rel = P[2] + oz
    # the normal of the circle's plane
    nx = e1[1] * e2[2] - e1[2] * e2[1]
    ny = e1[2] * e2[0] - e1[0] * e2[2]
    nz = e1[0] * e2[1] - e1[1] * e2[0]
    best = arc_key(bc * c0 + bs * s0, bs * c0 - bc * s0)
    for cy in range(cy0, cy1 + 1):
        cyw = cy % ncols
        # the periodic image of a cell's spheres the arc can reach: shifted by whole widths
        sy = P[1] - ((cy - cyw) // ncols * width - oy)
        for cx in range(cx0, cx1 + 1):
            cxw = cx % ncols
            sx = P[0] - ((cx - cxw) // ncols * width - ox)
            for lay in range(k0, k1 + 1):
                k = head[lay, cyw, cxw]
                while k >= 0:
                    # c_k - o must lie within Rk of the arc's bounding box, and the sphere
                    # must straddle the circle's plane: all tests in one branch (each of
                    # them alone is a coin flip for the branch predictor)
                    nxt = link[k]
                    Rk = r + pos[k, 3]
                    wx = sx - pos[k, 0]
                    wy = sy - pos[k, 1]
                    wz = pz_rel - pos[k, 2]
                    qx = P[0] - wx
                    qy = P[1] - wy
                    qz = P[2] - wz
                    wn = wx * nx + wy * ny + wz * nz
                    inside = (
                        (qx >= bx0 - Rk)
                        & (qx <= bx1 + Rk)
                        & (qy >= by0 - Rk)
                        & (qy <= by1 + Rk)
                        & (qz >= bz0 - Rk)
                        & (qz <= bz1 + Rk)
                        & (wn * wn < Rk * Rk)
                    )
                    if not inside:
                        k = nxt
                        continue
                    # w = P - c_k, relative to the origin o
                    w2 = wx * wx + wy * wy + wz * wz
                    A = 2.0 * Q * (wx * e1[0] + wy * e1[1] + wz * e1[2])
                    B = 2.0 * Q * (wx * e2[0] + wy * e2[1] + wz * e2[2])
                    C = w2 + Q * Q - Rk * Rk
                    M2 = A * A + B * B
                    # an entering root needs the circle to cross the sphere: |C| < M, and
                    # min f = C - M below minus the graze
                    g = 2.0 * Rk * GRAZE_TOL * min(r, pos[k, 3])
                    if C * C < M2 and (C + g <= 0.0 or (C + g) * (C + g) < M2):
                        sq = math.sqrt(M2 - C * C)
                        # the point of the circle where f = A cos + B sin + C turns < 0
                        inv = 1.0 / M2
                        ce = (-C * A - B * sq) * inv
                        se = (-C * B + A * sq) * inv
                        cd = ce * c0 + se * s0
                        sd = se * c0 - ce * s0
                        use = True
                        if sd < 0.0:
                            # behind the start: only a contact right at it counts
                            if sd >= -ANGLE_TOL and cd > 0.0:
                                sd = 0.0
                                ce = c0
                                se = s0
                            else:
                                use = False
                        key = arc_key(cd, sd)
                        if use:
                            for s in range(nskip):
                                if skip[s] == k:
                                    use = False
                        if use:
                            for s in range(nlate):
                                if late[s] == k and sd <= ANGLE_TOL and cd > 0.0:
                                    use = False
                        if use and key <= best + TIE_TOL and ntie < tie_k.shape[0]:
                            tie_k[ntie] = k
                            tie_key[ntie] = key
                            ntie += 1
                        if use and (key < best or (key == best and (bk < 0 or k < bk))):
                            best = key
                            bc = ce
                            bs = se
                            bk = k
                    k = link[k]
    return bk, bc, bs, ntie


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
    ax = _image(pos[i0, 0] - px, width)
    ay = _image(pos[i0, 1] - py, width)
    az = pos[i0, 2] - pz
    bx = _image(pos[i1, 0] - px, width)
    by = _image(pos[i1, 1] - py, width)
    bz = pos[i1, 2] - pz
    cx = _image(pos[i2, 0] - px, width)
    cy = _image(pos[i2, 1] - py, width)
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
    return _wrap(px + ux, width), _wrap(py + uy, width), pz + uz


@njit(cache=True, error_model="numpy")
def _unit_h(x: float, y: float) -> tuple[float, float, float]:
    """The horizontal unit vector along ``(x, y)`` and its length (``(1, 0, 0)`` at 0)."""
    n = math.sqrt(x * x + y * y)
    if n == 0.0:
        return 1.0, 0.0, 0.0
    return x / n, y / n, n


_MOVE = 0
_BOTTOM = 1
_DEGENERATE = 2


@njit(cache=True, error_model="numpy")
def _circle(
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
    P: np.ndarray,
    e1: np.ndarray,
    e2: np.ndarray,
) -> tuple[int, float, float, float, float]:
    """The arc of a roll on ``a`` (``b < 0``) or in the groove of ``a`` and ``b``.

    ``(vx, vy, vz)`` is the centre relative to ``a``. Fills ``P`` (the circle's centre
    relative to ``a``), ``e1`` and ``e2`` (``e2`` horizontal, pointing downhill) and
    returns ``(code, Q, rel_a, rel_b, forced)``: `_MOVE`, `_BOTTOM` (a balance at the
    lowest point of a groove) or `_DEGENERATE` (a vertical groove axis); the circle's
    radius; the values of ``cos t`` where the forces on ``a`` and ``b`` vanish (-2: never);
    and +-1 when a balance is left in the stream's direction ``(thx, thy)`` (else 0).
    """
    Ra = r + pos[a, 3]
    forced = 0.0
    if b < 0:
        hx, hy, rho = _unit_h(vx, vy)
        if balance or rho <= 1e-10 * Ra:
            hx = thx
            hy = thy
            forced = 1.0
        P[0] = 0.0
        P[1] = 0.0
        P[2] = 0.0
        e1[0] = 0.0
        e1[1] = 0.0
        e1[2] = 1.0
        e2[0] = hx
        e2[1] = hy
        e2[2] = 0.0
        # the force on a falls to zero at its equator
        return _MOVE, Ra, 0.0, -2.0, forced
    Rb = r + pos[b, 3]
    bx = _image(pos[b, 0] - pos[a, 0], width)
    by = _image(pos[b, 1] - pos[a, 1], width)
    bz = pos[b, 2] - pos[a, 2]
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
        return _DEGENERATE, Q, -2.0, -2.0, 0.0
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
            return _BOTTOM, Q, -2.0, -2.0, 0.0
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
    return _MOVE, Q, rel_a, rel_b, forced


@njit(cache=True, error_model="numpy")
def _held(nrm: np.ndarray, m: int, mask: int, e2: np.ndarray) -> bool:
    """Leave a balance along ``e2``, or ``-e2`` if that moves into a touched sphere.

    Flips ``e2`` when needed; True when both ways are blocked (the sphere is held).
    """
    for flip in range(2):
        blocked = False
        for i in range(m):
            into = nrm[i, 0] * e2[0] + nrm[i, 1] * e2[1] < -ADM_TOL
            if into and not (mask >> i & 1):
                blocked = True
        if not blocked:
            return False
        if flip == 0:
            e2[0] = -e2[0]
            e2[1] = -e2[1]
    return True


@njit(cache=True, error_model="numpy")
def _arc_ends(
    vx: float,
    vy: float,
    vz: float,
    r: float,
    az: float,
    P: np.ndarray,
    Q: float,
    e1: np.ndarray,
    e2: np.ndarray,
    rel_a: float,
    rel_b: float,
) -> tuple[float, float, float, float, int, int]:
    """Start and end of an arc before any contact: ``(cos t0, sin t0, cos t1, sin t1, ev,
    which)``, the end being the floor, a force vanishing (``which`` 0 for ``a``, 1 for
    ``b``, else -1) or the circle's lowest point."""
    wx = vx - P[0]
    wy = vy - P[1]
    wz = vz - P[2]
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
    ev = _EV_BOTTOM
    which = -1
    cz = Q * e1[2]
    if cz > 0.0:
        cf = (r - az - P[2]) / cz
        if cf > cos_end:
            cos_end = cf
            ev = _EV_FLOOR
    if rel_a > cos_end and rel_a < cs0 + 1e-15:
        cos_end = rel_a
        ev = _EV_RELEASE
        which = 0
    if rel_b > cos_end and rel_b < cs0 + 1e-15:
        cos_end = rel_b
        ev = _EV_RELEASE
        which = 1
    if cos_end >= cs0:
        return cs0, sn0, cs0, sn0, ev, which
    return cs0, sn0, cos_end, math.sqrt(max(0.0, 1.0 - cos_end * cos_end)), ev, which


@njit(cache=True, error_model="numpy")
def _retouch(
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
            ddx = _image(px - pos[k, 0], width)
            ddy = _image(py - pos[k, 1], width)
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
def _store(
    n: int,
    px: float,
    py: float,
    pz: float,
    r: float,
    s0: int,
    s1: int,
    s2: int,
    nev: int,
    pos: np.ndarray,
    support: np.ndarray,
    events: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    coltop: np.ndarray,
    cw: float,
) -> int:
    """Record sphere ``n`` at rest and file it in its grid; returns its layer, or minus the
    number of layers the grid needs when it is too low (nothing is written then)."""
    lay = math.floor(pz / cw)
    if lay >= head.shape[0]:
        return -(lay + 1)
    pos[n, 0] = px
    pos[n, 1] = py
    pos[n, 2] = pz
    pos[n, 3] = r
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
    ncols = coltop.shape[0]
    cx = min(math.floor(px / cw), ncols - 1)
    cy = min(math.floor(py / cw), ncols - 1)
    link[n] = head[lay, cy, cx]
    head[lay, cy, cx] = n
    if lay > coltop[cy, cx]:
        coltop[cy, cx] = lay
    return lay


@njit(cache=True, error_model="numpy")
def _overlaps_touched(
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
        dx = _image(px - pos[k, 0], width)
        dy = _image(py - pos[k, 1], width)
        dz = pz - pos[k, 2]
        Rk = r + pos[k, 3]
        if dx * dx + dy * dy + dz * dz < (Rk * (1.0 - TOUCH_TOL)) ** 2:
            return True
    return False


@njit(cache=True, error_model="numpy")
def _rest(
    touch: np.ndarray,
    nrm: np.ndarray,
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
    if m <= 3 or not _overlaps_touched(touch, m, qx, qy, qz, r, pos, width):
        return qx, qy, qz, s0, s1, s2
    for i in range(m):
        for j in range(i + 1, m):
            for k in range(j + 1, m):
                ok, mu0, mu1, mu2 = _triple_forces(nrm, i, j, k)
                if not ok or min(mu0, mu1, mu2) < -RELAX_MU or max(mu0, mu1, mu2) > MU_MAX:
                    continue
                t0, t1, t2 = touch[i], touch[j], touch[k]
                ux, uy, uz = settle_on_three(px, py, pz, r, t0, t1, t2, pos, width)
                if not _overlaps_touched(touch, m, ux, uy, uz, r, pos, width):
                    return ux, uy, uz, t0, t1, t2
    return qx, qy, qz, s0, s1, s2


@njit(cache=True, error_model="numpy")
def _curves_into(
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
    Q = Ra
    if b >= 0:
        bx = _image(pos[b, 0] - pos[a, 0], width)
        by = _image(pos[b, 1] - pos[a, 1], width)
        bz = pos[b, 2] - pos[a, 2]
        D = math.sqrt(bx * bx + by * by + bz * bz)
        Rb = r + pos[b, 3]
        sa = (Ra * Ra - Rb * Rb + D * D) / (2.0 * D)
        Q = math.sqrt(max(0.0, Ra * Ra - sa * sa))
        ox = sa * bx / D
        oy = sa * by / D
        oz = sa * bz / D
    wx = ox - _image(pos[k, 0] - pos[a, 0], width)
    wy = oy - _image(pos[k, 1] - pos[a, 1], width)
    wz = oz - (pos[k, 2] - pos[a, 2])
    Rk = r + pos[k, 3]
    C = wx * wx + wy * wy + wz * wz + Q * Q - Rk * Rk
    return -1e-9 * Rk * Rk > C


@njit(cache=True, error_model="numpy")
def _second_order(
    touch: np.ndarray,
    nrm: np.ndarray,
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
        tangent = abs(nrm[i, 0] * dx + nrm[i, 1] * dy + nrm[i, 2] * dz) <= 1e-9 * dn
        if not (tangent and _curves_into(a, b, k, px, py, pz, r, pos, width)):
            continue
        for keep in (a, b):
            if keep < 0:
                continue
            # the forces of the pair (keep, k) must push
            ik = -1
            for q in range(m):
                if touch[q] == keep:
                    ik = q
            c = nrm[ik, 0] * nrm[i, 0] + nrm[ik, 1] * nrm[i, 1] + nrm[ik, 2] * nrm[i, 2]
            det = 1.0 - c * c
            if det <= DEGENERATE:
                continue
            if (nrm[ik, 2] - c * nrm[i, 2]) / det < -MU_TOL:
                continue
            if (nrm[i, 2] - c * nrm[ik, 2]) / det < -MU_TOL:
                continue
            good = True
            for q in range(m):
                kq = touch[q]
                if kq in (keep, k):
                    continue
                tq = abs(nrm[q, 0] * dx + nrm[q, 1] * dy + nrm[q, 2] * dz) <= 1e-9 * dn
                if tq and _curves_into(keep, k, kq, px, py, pz, r, pos, width):
                    good = False
            if good:
                return keep, k
    return a, b


@njit(cache=True, error_model="numpy")
def deposit_spheres_chunk(
    xs: np.ndarray,
    ys: np.ndarray,
    rs: np.ndarray,
    thetas: np.ndarray,
    pos: np.ndarray,
    support: np.ndarray,
    events: np.ndarray,
    link: np.ndarray,
    head0: np.ndarray,
    coltop0: np.ndarray,
    head1: np.ndarray,
    coltop1: np.ndarray,
    n: int,
    width: float,
    cw0: float,
    rmax0: float,
    cw1: float,
    rmax1: float,
    height: float,
    max_spheres: int,
    rec: np.ndarray,
    nrec: int,
) -> tuple[int, int, int, int, int]:
    """Deposit stream particles ``(xs, ys, rs, thetas)`` one by one onto ``n`` spheres.

    The state arrays ``pos`` (rows ``x, y, z, r``: one cache line holds what a
    candidate's test reads), ``support``, ``events`` and ``link`` must have room for
    ``n + len(xs)`` spheres. Settled spheres sit in one of two grids by size: radii up to
    ``rmax0`` in ``head0`` (cells ``cw0`` wide), larger ones up to ``rmax1`` in ``head1``
    (cells ``cw1``), so that a search reaches only as far as the largest sphere of each
    class requires; with one size class the second grid stays empty.

    Returns ``(n, status, consumed, layers, nrec)`` as the disk kernel does: the new count,
    why it returned (`STATUS_CONTINUE`, `STATUS_HEIGHT`, `STATUS_MAX_GRAINS`, `STATUS_GRID`
    when particle ``consumed`` rests above the grid of its class, which must grow to
    ``layers`` layers before the call is repeated from that particle, `STATUS_PATHS` when
    the record buffer is full at particle ``consumed``, or an error `STATUS_EVENTS` /
    `STATUS_NAN` for particle ``consumed - 1``), how many particles it took and the rows of
    ``rec`` written so far.

    ``rec`` records the path of every sphere, one row of `REC_COLUMNS` per fall, arc and
    final settle, from row ``nrec`` on; a buffer of zero rows (`no_record`) records
    nothing. Recording changes no result.
    """
    top0 = int(np.int64(-1))
    top1 = int(np.int64(-1))
    for cy in range(coltop0.shape[0]):
        for cx in range(coltop0.shape[1]):
            top0 = max(top0, coltop0[cy, cx])
    for cy in range(coltop1.shape[0]):
        for cx in range(coltop1.shape[1]):
            top1 = max(top1, coltop1[cy, cx])
    touch = np.empty(8, dtype=np.int64)  # spheres touched now
    left = np.empty(8, dtype=np.int64)  # supports just released at a tangent
    skip = np.empty(16, dtype=np.int64)
    late = np.empty(8, dtype=np.int64)
    tie_k = np.empty(16, dtype=np.int64)  # spheres touched at the same event
    tie_key = np.empty(16)
    nrm = np.empty((8, 3))
    P = np.empty(3)
    e1 = np.empty(3)
    e2 = np.empty(3)
    o = np.empty(3)
    recording = rec.shape[0] > 0
    for p in range(xs.shape[0]):
        r = rs[p]
        px = xs[p]
        py = ys[p]
        pz = np.inf
        thx = math.cos(thetas[p])
        thy = math.sin(thetas[p])
        # int(np.int64(...)), not literals: a literal would type the first calls of the
        # helpers with Literal[int] arguments and compile each of them twice
        zero = int(np.int64(0))
        nt = zero
        nleft = zero
        nev = zero
        s0 = int(np.int64(_NONE))
        s1 = s0
        s2 = s0
        rec_start = nrec
        while True:
            nev += 1
            if nev > MAX_EVENTS:
                return n, STATUS_EVENTS, p + 1, 0, nrec
            if nt == 0:
                for s in range(nleft):
                    skip[s] = left[s]
                j, zc, ntie = fall(
                    px, py, pz, r, skip, nleft, pos, link, head0, coltop0, width, cw0,
                    rmax0, -np.inf, int(np.int64(-1)), tie_k, tie_key, zero,
                )  # fmt: skip
                j, zc, ntie = fall(
                    px, py, pz, r, skip, nleft, pos, link, head1, coltop1, width, cw1,
                    rmax1, zc, j, tie_k, tie_key, ntie,
                )  # fmt: skip
                if j < 0 or zc <= r:
                    j = int(np.int64(-1))
                    zc = r
                if recording:
                    if nrec >= rec.shape[0]:
                        return n, STATUS_PATHS, p, 0, rec_start
                    _write_line(rec, nrec, n, px, py, pz, px, py, zc)
                    nrec += 1
                pz = zc
                nleft = zero
                if j < 0:
                    s0 = _FLOOR
                    break
                touch[0] = j
                nt = 1
                # the spheres met at the same height are touched too
                for i in range(ntie):
                    k = tie_k[i]
                    if k != j and tie_key[i] >= zc - TIE_TOL * r and nt < touch.shape[0]:
                        touch[nt] = k
                        nt += 1
            # normals of all the touched spheres (at most eight are kept)
            m = nt
            for i in range(m):
                # unit normals: a sphere touched within a tie's tolerance is not quite at
                # r + r_k, and the projection's formulas assume unit vectors
                k = touch[i]
                ux = _image(px - pos[k, 0], width)
                uy = _image(py - pos[k, 1], width)
                uz = pz - pos[k, 2]
                un = math.sqrt(ux * ux + uy * uy + uz * uz)
                nrm[i, 0] = ux / un
                nrm[i, 1] = uy / un
                nrm[i, 2] = uz / un
            mask, dx, dy, dz = project(nrm, m)
            na = 0
            a = int(np.int64(-1))
            b = a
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
                qx, qy, qz = px, py, pz
                px, py, pz, s0, s1, s2 = _rest(
                    touch, nrm, m, px, py, pz, r, s0, s1, s2, pos, width
                )
                if recording:
                    if nrec >= rec.shape[0]:
                        return n, STATUS_PATHS, p, 0, rec_start
                    _write_line(rec, nrec, n, qx, qy, qz, px, py, pz)
                    nrec += 1
                break
            if not balance and na <= 2 and m > na:
                a, b = _second_order(
                    touch, nrm, m, mask, a, b, dx, dy, dz, px, py, pz, r, pos, width
                )
            # the arc: origin at support a
            ax = pos[a, 0]
            ay = pos[a, 1]
            az = pos[a, 2]
            vx = _image(px - ax, width)
            vy = _image(py - ay, width)
            vz = pz - az
            code, Q, rel_a, rel_b, forced = _circle(
                a, b, vx, vy, vz, r, balance, thx, thy, pos, width, P, e1, e2
            )
            if code == _BOTTOM:
                s0 = min(a, b)
                s1 = max(a, b)
                break
            if code == _DEGENERATE:
                return n, STATUS_NAN, p + 1, 0, nrec
            if forced != 0.0 and _held(nrm, m, mask, e2):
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
                if s2 != _NONE:
                    qx, qy, qz = px, py, pz
                    px, py, pz = settle_on_three(px, py, pz, r, s0, s1, s2, pos, width)
                    if recording:
                        if nrec >= rec.shape[0]:
                            return n, STATUS_PATHS, p, 0, rec_start
                        _write_line(rec, nrec, n, qx, qy, qz, px, py, pz)
                        nrec += 1
                break
            cs0, sn0, cs1, sn1, ev, which = _arc_ends(
                vx, vy, vz, r, az, P, Q, e1, e2, rel_a, rel_b
            )
            released = a if which == 0 else (b if which == 1 else int(np.int64(-1)))
            # spheres skipped by the contact search: the supports and those just released
            ns = zero
            nl = zero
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
            hit, ct, st, ntie = arc_contact(
                ax, ay, az, P, Q, e1, e2, cs0, sn0, cs1, sn1, r, skip, ns, late, nl,
                pos, link, head0, top0, width, cw0, rmax0, int(np.int64(-1)), cs1, sn1,
                tie_k, tie_key, zero,
            )  # fmt: skip
            hit, ct, st, ntie = arc_contact(
                ax, ay, az, P, Q, e1, e2, cs0, sn0, cs1, sn1, r, skip, ns, late, nl,
                pos, link, head1, top1, width, cw1, rmax1, hit, ct, st, tie_k, tie_key, ntie,
            )  # fmt: skip
            if hit >= 0:
                ev = _EV_CONTACT
                released = int(np.int64(-1))
            qx, qy, qz = px, py, pz
            px = _wrap(ax + P[0] + Q * (ct * e1[0] + st * e2[0]), width)
            py = _wrap(ay + P[1] + Q * (ct * e1[1] + st * e2[1]), width)
            pz = az + P[2] + Q * (ct * e1[2] + st * e2[2])
            if ev == _EV_FLOOR:
                pz = r
            if recording:
                if nrec >= rec.shape[0]:
                    return n, STATUS_PATHS, p, 0, rec_start
                o[0] = ax + P[0]
                o[1] = ay + P[1]
                o[2] = az + P[2]
                _write_arc(rec, nrec, n, qx, qy, qz, px, py, pz, o, Q, e1, e2, cs0, sn0, ct, st)
                nrec += 1
            if ev == _EV_FLOOR:
                s0 = _FLOOR
                break
            if ev == _EV_BOTTOM:
                s0 = min(a, b)
                s1 = max(a, b)
                break
            nt, nleft = _retouch(touch, nt, left, released, a, b, hit, px, py, pz, r, pos, width)
            if hit >= 0:
                # the spheres entered at the same point of the arc are touched too
                hit_key = arc_key(ct * cs0 + st * sn0, st * cs0 - ct * sn0)
                for i in range(ntie):
                    k = tie_k[i]
                    if tie_key[i] <= hit_key + TIE_TOL and nt < touch.shape[0]:
                        known = False
                        for q in range(nt):
                            if touch[q] == k:
                                known = True
                        if not known:
                            touch[nt] = k
                            nt += 1
        if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(pz)):
            return n, STATUS_NAN, p + 1, 0, nrec
        big = r > rmax0
        lay = _store(
            n, px, py, pz, r, s0, s1, s2, nev, pos, support, events, link,
            head1 if big else head0, coltop1 if big else coltop0, cw1 if big else cw0,
        )  # fmt: skip
        if lay < 0:
            # the grid is too low: the caller grows it and calls again from this particle
            return n, STATUS_GRID, p, -lay, rec_start
        if big:
            top1 = max(top1, lay)
        else:
            top0 = max(top0, lay)
        n += 1
        if pz > height:
            return n, STATUS_HEIGHT, p + 1, 0, nrec
        if n >= max_spheres:
            return n, STATUS_MAX_GRAINS, p + 1, 0, nrec
    return n, STATUS_CONTINUE, xs.shape[0], 0, nrec
