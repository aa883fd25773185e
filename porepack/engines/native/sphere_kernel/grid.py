"""The neighbour grids of settled spheres, one per factor-2 size class: contact searches of a
fall and of an arc, and filing a sphere at rest.

All classes share two flat arrays: ``head`` (int32, class ``j``'s cells from offset
``layout[j, 2]``, index ``(layer * ncols + row) * ncols + column``) and ``coltop`` (int64,
the top layer of each column, from ``layout[j, 3]``), with ``layout[j] = (ncols, layers,
head offset, coltop offset)`` and ``sizes[j] = (cell side, largest radius)``; the model is
in docs/broad-psd-design.md, section 2.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from porepack.engines.native.codes import NONE
from porepack.engines.native.sphere_kernel.tolerances import (
    _EPS,
    ANGLE_TOL,
    GRAZE_TOL,
    HEIGHT_TOL,
    TIE_TOL,
)

#: Angle (radians) past the earliest entry found so far up to which an arc is still searched
#: in the other classes: far more than the `TIE_TOL` of a near tie in arc keys needs
#: (about ``sqrt(2 TIE_TOL)``, where the key is flattest, at a right angle).
ARC_MARGIN = 1e-3

__all__ = [
    "ARC_MARGIN",
    "arc_contact",
    "arc_extent",
    "arc_key",
    "cell_range",
    "class_of",
    "fall",
    "file_at_rest",
    "sort_by_class",
]


@njit(cache=True, error_model="numpy")
def class_of(r: float, sizes: np.ndarray) -> int:
    """The size class of radius ``r``: the first ``j`` with ``r <= sizes[j, 1]`` (the last
    class if none)."""
    j = 0
    last = sizes.shape[0] - 1
    while j < last and r > sizes[j, 1]:
        j += 1
    return j


@njit(cache=True, error_model="numpy")
def sort_by_class(
    tie_k: np.ndarray, tie_key: np.ndarray, tie_class: np.ndarray, ntie: int
) -> None:
    """Sort the first ``ntie`` near ties by class, stably (an insertion sort: a few entries)."""
    for i in range(1, ntie):
        k = tie_k[i]
        key = tie_key[i]
        cls = tie_class[i]
        m = i
        while m > 0 and tie_class[m - 1] > cls:
            tie_k[m] = tie_k[m - 1]
            tie_key[m] = tie_key[m - 1]
            tie_class[m] = tie_class[m - 1]
            m -= 1
        tie_k[m] = k
        tie_key[m] = key
        tie_class[m] = cls


@njit(cache=True, error_model="numpy")
def _compact(tie_k: np.ndarray, tie_key: np.ndarray, tie_class: np.ndarray, ntie: int,
             sign: float, bound: float) -> int:  # fmt: skip
    """Keep the entries with ``sign * key >= bound`` (``sign`` 1 or -1: negation is exact),
    in their order; returns how many are left. A flag argument instead would be typed as a
    literal and compile the function twice."""
    m = 0
    for i in range(ntie):
        if sign * tie_key[i] >= bound:
            tie_k[m] = tie_k[i]
            tie_key[m] = tie_key[i]
            tie_class[m] = tie_class[i]
            m += 1
    return m


@njit(cache=True, error_model="numpy")
def cell_range(lo: float, hi: float, cell_width: float, n: int) -> tuple[int, int]:
    """Cell index range ``[c0, c1]`` (unwrapped) covering ``[lo, hi]``, at most ``n`` cells."""
    c0 = math.floor(lo / cell_width)
    c1 = math.floor(hi / cell_width)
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
    layout: np.ndarray,
    sizes: np.ndarray,
    class_top: np.ndarray,
    width: float,
    tie_k: np.ndarray,
    tie_key: np.ndarray,
    tie_class: np.ndarray,
) -> tuple[int, float, int]:
    """First contact of a sphere falling vertically from ``(px, py, pz)``.

    ``head``, ``coltop``, ``layout``, ``sizes`` are the grids (module docstring),
    ``class_top`` the top layer of each class. Returns ``(j, z, ntie)``: the sphere it lands
    on (-1 if none) and the height of its centre then, and the number of spheres met within
    `TIE_TOL` of the radius below the highest contact (in ``tie_k``, their heights in
    ``tie_key``, their classes in ``tie_class``, sorted by class, stably), or -1 when more
    than the lists hold are (the caller enlarges them and repeats). Spheres
    ``skip[:nskip]`` are ignored (those it just left). The classes are searched from the
    coarsest down (the large spheres give the highest contacts, which cut the layers of the
    finer classes); a class whose top cannot come within `TIE_TOL` of the highest contact
    so far is left unread.
    """
    nclass = sizes.shape[0]
    bj = -1
    best = -np.inf
    ntie = int(np.int64(0))  # not Literal[int](0): _compact compiles once
    limit = pz + HEIGHT_TOL * r
    for step in range(nclass):
        c = nclass - 1 - step
        cell_width = sizes[c, 0]
        reach = r + sizes[c, 1]
        top = class_top[c]
        if top < 0 or best - TIE_TOL * r >= (top + 1) * cell_width + reach:
            continue
        ncols = layout[c, 0]
        hoff = layout[c, 2]
        coff = layout[c, 3]
        cx0, cx1 = cell_range(px - reach, px + reach, cell_width, ncols)
        cy0, cy1 = cell_range(py - reach, py + reach, cell_width, ncols)
        top = -1
        for cy in range(cy0, cy1 + 1):
            for cx in range(cx0, cx1 + 1):
                t = coltop[coff + cy % ncols * ncols + cx % ncols]
                if t > top:
                    top = t
        if top < 0:
            continue
        if pz < (top + 1) * cell_width:
            top = math.floor(pz / cell_width)
        for k in range(top, -1, -1):
            # no sphere of layer k or below can come within TIE_TOL r of the highest contact
            if best - TIE_TOL * r >= (k + 1) * cell_width + reach:
                break
            for cy in range(cy0, cy1 + 1):
                cyw = cy % ncols
                sy = py - (cy - cyw) // ncols * width
                row = hoff + (k * ncols + cyw) * ncols
                for cx in range(cx0, cx1 + 1):
                    cxw = cx % ncols
                    sx = px - (cx - cxw) // ncols * width
                    j = head[row + cxw]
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
                                if not passed and ntie == tie_k.shape[0]:
                                    ntie = _compact(
                                        tie_k, tie_key, tie_class, ntie, 1.0, best - TIE_TOL * r
                                    )
                                    if ntie == tie_k.shape[0]:
                                        return bj, best, -1
                                if not passed:
                                    tie_k[ntie] = j
                                    tie_key[ntie] = zc
                                    tie_class[ntie] = c
                                    ntie += 1
                                if not passed and (zc > best or (zc == best and j < bj)):
                                    best = zc
                                    bj = j
                        j = link[j]
    sort_by_class(tie_k, tie_key, tie_class, ntie)
    return bj, best, ntie


@njit(cache=True, error_model="numpy")
def arc_extent(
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
    offset: np.ndarray,
    arc_radius: float,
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
    coltop: np.ndarray,
    layout: np.ndarray,
    sizes: np.ndarray,
    class_top: np.ndarray,
    width: float,
    tie_k: np.ndarray,
    tie_key: np.ndarray,
    tie_class: np.ndarray,
) -> tuple[int, float, float, int]:
    """First sphere the arc ``o + offset + arc_radius (cos t e1 + sin t e2)`` enters.

    ``t0 <= t <= t1``; ``o = (ox, oy, oz)`` is the centre of the first support.

    The ends are given by ``(c0, s0) = (cos t0, sin t0)`` and ``(c1, s1)``, with
    ``0 <= t1 - t0 <= pi``. Returns ``(k, cos t, sin t, ntie)``: the sphere entered first
    and the point of entry, or ``(-1, c1, s1, ntie)`` when no sphere is entered before
    ``t1``, searching the grids ``head``, ``coltop``, ``layout``, ``sizes`` (``class_top``:
    the top layer of each class). Every sphere entered up to `TIE_TOL` after the earliest
    entry is recorded in ``tie_k, tie_key, tie_class`` (``ntie`` of them, sorted by class,
    stably; -1 when the lists are too short: the caller enlarges them and repeats), so
    that the caller can take all spheres touched at the event. Spheres ``skip[:nskip]`` are
    ignored (the supports of the arc and those it just left at a tangent); spheres
    ``late[:nlate]`` (touched at ``t0`` and being left) count only when entered again
    strictly later. The classes are searched from the sphere's own, then the coarser, then
    the finer ones, each only up to `ARC_MARGIN` past the earliest entry found so far.
    """
    own = class_of(r, sizes)
    nclass = sizes.shape[0]
    bk = -1
    bc = c1
    bs = s1
    ntie = int(np.int64(0))  # not Literal[int](0): _compact compiles once
    # the end of the arc still searched
    ec = c1
    es = s1
    turn_c = math.cos(ARC_MARGIN)
    turn_s = math.sin(ARC_MARGIN)
    for step in range(nclass):
        c = own + step if own + step < nclass else nclass - 1 - step
        if class_top[c] < 0:
            continue
        if bk >= 0:
            # the entry turned on by ARC_MARGIN, if that is short of the end and of t0 + pi
            nc = bc * turn_c - bs * turn_s
            ns = bs * turn_c + bc * turn_s
            if ns * c0 - nc * s0 >= 0.0 and arc_key(nc * c0 + ns * s0, ns * c0 - nc * s0) < (
                arc_key(ec * c0 + es * s0, es * c0 - ec * s0)
            ):
                ec = nc
                es = ns
        ncols = layout[c, 0]
        nlay = layout[c, 1]
        hoff = layout[c, 2]
        coff = layout[c, 3]
        cell_width = sizes[c, 0]
        reach = r + sizes[c, 1]
        xlo, xhi = arc_extent(
            ox + offset[0], arc_radius * e1[0], arc_radius * e2[0], c0, s0, ec, es
        )
        ylo, yhi = arc_extent(
            oy + offset[1], arc_radius * e1[1], arc_radius * e2[1], c0, s0, ec, es
        )
        zlo, zhi = arc_extent(
            oz + offset[2], arc_radius * e1[2], arc_radius * e2[2], c0, s0, ec, es
        )
        cx0, cx1 = cell_range(xlo - reach, xhi + reach, cell_width, ncols)
        cy0, cy1 = cell_range(ylo - reach, yhi + reach, cell_width, ncols)
        k0 = max(0, math.floor((zlo - reach) / cell_width))
        k1 = min(nlay - 1, class_top[c], math.floor((zhi + reach) / cell_width))
        if k1 < k0:
            continue
        # the arc's bounding box relative to o
        bx0 = xlo - ox
        bx1 = xhi - ox
        by0 = ylo - oy
        by1 = yhi - oy
        bz0 = zlo - oz
        bz1 = zhi - oz
        pz_rel = offset[2] + oz
        # the normal of the circle's plane
        nx = e1[1] * e2[2] - e1[2] * e2[1]
        ny = e1[2] * e2[0] - e1[0] * e2[2]
        nz = e1[0] * e2[1] - e1[1] * e2[0]
        best = arc_key(bc * c0 + bs * s0, bs * c0 - bc * s0)
        for cy in range(cy0, cy1 + 1):
            cyw = cy % ncols
            # the periodic image of a cell's spheres the arc can reach: shifted by whole widths
            sy = offset[1] - ((cy - cyw) // ncols * width - oy)
            for cx in range(cx0, cx1 + 1):
                cxw = cx % ncols
                sx = offset[0] - ((cx - cxw) // ncols * width - ox)
                # the cells above the column's top are empty
                for lay in range(k0, min(k1, coltop[coff + cyw * ncols + cxw]) + 1):
                    k = head[hoff + (lay * ncols + cyw) * ncols + cxw]
                    while k >= 0:
                        # c_k - o must lie within Rk of the arc's bounding box, and the sphere
                        # must straddle the circle's plane: all tests in one branch (each of
                        # them alone is a coin flip for the branch predictor)
                        nxt = link[k]
                        Rk = r + pos[k, 3]
                        wx = sx - pos[k, 0]
                        wy = sy - pos[k, 1]
                        wz = pz_rel - pos[k, 2]
                        qx = offset[0] - wx
                        qy = offset[1] - wy
                        qz = offset[2] - wz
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
                        # w = offset - c_k, relative to the origin o
                        w2 = wx * wx + wy * wy + wz * wz
                        A = 2.0 * arc_radius * (wx * e1[0] + wy * e1[1] + wz * e1[2])
                        B = 2.0 * arc_radius * (wx * e2[0] + wy * e2[1] + wz * e2[2])
                        C = w2 + arc_radius * arc_radius - Rk * Rk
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
                            if use and key <= best + TIE_TOL and ntie == tie_k.shape[0]:
                                ntie = _compact(
                                    tie_k, tie_key, tie_class, ntie, -1.0, -(best + TIE_TOL)
                                )
                                if ntie == tie_k.shape[0]:
                                    return bk, bc, bs, -1
                            if use and key <= best + TIE_TOL:
                                tie_k[ntie] = k
                                tie_key[ntie] = key
                                tie_class[ntie] = c
                                ntie += 1
                            if use and (key < best or (key == best and (bk < 0 or k < bk))):
                                best = key
                                bc = ce
                                bs = se
                                bk = k
                        k = link[k]
    sort_by_class(tie_k, tie_key, tie_class, ntie)
    return bk, bc, bs, ntie


@njit(cache=True, error_model="numpy")
def file_at_rest(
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
    layout: np.ndarray,
    sizes: np.ndarray,
    c: int,
) -> int:
    """Record sphere ``n`` at rest and file it in the grid of its class ``c``; returns its
    layer, or minus the number of layers the class needs when it has too few (nothing is
    written then)."""
    cell_width = sizes[c, 0]
    lay = math.floor(pz / cell_width)
    if lay >= layout[c, 1]:
        return -(lay + 1)
    pos[n, 0] = px
    pos[n, 1] = py
    pos[n, 2] = pz
    pos[n, 3] = r
    # supports in increasing index order, NONE last
    if s1 != NONE and s0 > s1:
        s0, s1 = s1, s0
    if s2 != NONE:
        if s1 > s2:
            s1, s2 = s2, s1
        if s0 > s1:
            s0, s1 = s1, s0
    support[n, 0] = s0
    support[n, 1] = s1
    support[n, 2] = s2
    events[n] = nev
    ncols = layout[c, 0]
    cx = min(math.floor(px / cell_width), ncols - 1)
    cy = min(math.floor(py / cell_width), ncols - 1)
    cell = layout[c, 2] + (lay * ncols + cy) * ncols + cx
    link[n] = head[cell]
    head[cell] = n
    column = layout[c, 3] + cy * ncols + cx
    if lay > coltop[column]:
        coltop[column] = lay
    return lay
