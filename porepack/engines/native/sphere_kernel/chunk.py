"""The chunk loop of the sphere kernel: a block of stream particles, one by one, to rest."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from porepack.engines.native.codes import (
    EVENT_BOTTOM,
    EVENT_CONTACT,
    EVENT_FLOOR,
    FLOOR,
    MAX_EVENTS,
    NONE,
    STATUS_CONTINUE,
    STATUS_EVENTS,
    STATUS_GRID,
    STATUS_HEIGHT,
    STATUS_MAX_GRAINS,
    STATUS_NAN,
    STATUS_PATHS,
)
from porepack.engines.native.sphere_kernel.events import (
    ARC_AT_BOTTOM,
    ARC_DEGENERATE,
    arc_circle,
    arc_ends,
    rest_on_three,
    retouch,
    settle_on_three,
)
from porepack.engines.native.sphere_kernel.grid import (
    arc_contact,
    arc_key,
    class_of,
    fall,
    file_at_rest,
)
from porepack.engines.native.sphere_kernel.path_rows import write_arc, write_line
from porepack.engines.native.sphere_kernel.periodic import periodic_difference, periodic_wrap
from porepack.engines.native.sphere_kernel.projection import (
    held_both_ways,
    project,
    second_order_supports,
)
from porepack.engines.native.sphere_kernel.tolerances import (
    D_TOL,
    TIE_TOL,
)

__all__ = ["deposit_spheres_chunk"]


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
    head: np.ndarray,
    coltop: np.ndarray,
    layout: np.ndarray,
    sizes: np.ndarray,
    n: int,
    width: float,
    height: float,
    max_grains: int,
    path_rows: np.ndarray,
    n_path_rows: int,
) -> tuple[int, int, int, int, int]:
    """Deposit stream particles ``(xs, ys, rs, thetas)`` one by one onto ``n`` spheres.

    The state arrays ``pos`` (rows ``x, y, z, r``: one cache line holds what a
    candidate's test reads), ``support``, ``events`` and ``link`` must have room for
    ``n + len(xs)`` spheres. Settled spheres sit in the grid of their factor-2 size class
    (``head``, ``coltop``, ``layout``, ``sizes``: see `porepack.engines.native.sphere_kernel.
    grid`), so that a search reaches into each class only as far as its largest sphere
    requires.

    Returns ``(n, status, consumed, layers, n_path_rows)`` as the disk kernel does: the new
    count, why it returned (`STATUS_CONTINUE`, `STATUS_HEIGHT`, `STATUS_MAX_GRAINS`, `STATUS_GRID`
    when particle ``consumed`` rests above the grid of its class, which must grow to
    ``layers`` layers (the class: `class_of` its radius) before the call is repeated from
    that particle, `STATUS_PATHS` when
    the path rows are full at particle ``consumed``, or an error `STATUS_EVENTS` /
    `STATUS_NAN` for particle ``consumed - 1``), how many particles it took and the rows of
    ``path_rows`` written so far.

    ``path_rows`` receives the path of every sphere, one row of `PATH_COLUMNS` per fall, arc and
    final settle, from row ``n_path_rows`` on; a buffer of zero rows (`no_path_rows`) traces
    nothing. Tracing changes no result.
    """
    nclass = layout.shape[0]
    class_top = np.full(nclass, -1, dtype=np.int64)  # top layer of each class
    for c in range(nclass):
        start = layout[c, 3]
        for i in range(start, start + layout[c, 0] * layout[c, 0]):
            class_top[c] = max(class_top[c], coltop[i])
    touch = np.empty(8, dtype=np.int64)  # spheres touched now
    left = np.empty(8, dtype=np.int64)  # supports just released at a tangent
    skip = np.empty(16, dtype=np.int64)
    late = np.empty(8, dtype=np.int64)
    tie_k = np.empty(16, dtype=np.int64)  # spheres touched at the same event
    tie_key = np.empty(16)
    tie_class = np.empty(16, dtype=np.int64)
    normals = np.empty((8, 3))
    offset = np.empty(3)
    e1 = np.empty(3)
    e2 = np.empty(3)
    arc_centre = np.empty(3)
    tracing = path_rows.shape[0] > 0
    p = 0
    while p < xs.shape[0]:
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
        s0 = int(np.int64(NONE))
        s1 = s0
        s2 = s0
        rows_before = n_path_rows
        ties_full = False
        while True:
            nev += 1
            if nev > MAX_EVENTS:
                return n, STATUS_EVENTS, p + 1, 0, n_path_rows
            if nt == 0:
                for s in range(nleft):
                    skip[s] = left[s]
                j, zc, ntie = fall(
                    px, py, pz, r, skip, nleft, pos, link, head, coltop, layout, sizes,
                    class_top, width, tie_k, tie_key, tie_class,
                )  # fmt: skip
                if ntie < 0:
                    ties_full = True
                    break
                if j < 0 or zc <= r:
                    j = int(np.int64(-1))
                    zc = r
                if tracing:
                    if n_path_rows >= path_rows.shape[0]:
                        return n, STATUS_PATHS, p, 0, rows_before
                    write_line(path_rows, n_path_rows, n, px, py, pz, px, py, zc)
                    n_path_rows += 1
                pz = zc
                nleft = zero
                if j < 0:
                    s0 = FLOOR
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
                ux = periodic_difference(px - pos[k, 0], width)
                uy = periodic_difference(py - pos[k, 1], width)
                uz = pz - pos[k, 2]
                un = math.sqrt(ux * ux + uy * uy + uz * uz)
                normals[i, 0] = ux / un
                normals[i, 1] = uy / un
                normals[i, 2] = uz / un
            mask, dx, dy, dz = project(normals, m)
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
                px, py, pz, s0, s1, s2 = rest_on_three(
                    touch, normals, m, px, py, pz, r, s0, s1, s2, pos, width
                )
                if tracing:
                    if n_path_rows >= path_rows.shape[0]:
                        return n, STATUS_PATHS, p, 0, rows_before
                    write_line(path_rows, n_path_rows, n, qx, qy, qz, px, py, pz)
                    n_path_rows += 1
                break
            if not balance and na <= 2 and m > na:
                a, b = second_order_supports(
                    touch, normals, m, mask, a, b, dx, dy, dz, px, py, pz, r, pos, width
                )
            # the arc: origin at support a
            ax = pos[a, 0]
            ay = pos[a, 1]
            az = pos[a, 2]
            vx = periodic_difference(px - ax, width)
            vy = periodic_difference(py - ay, width)
            vz = pz - az
            code, arc_radius, rel_a, rel_b, forced = arc_circle(
                a, b, vx, vy, vz, r, balance, thx, thy, pos, width, offset, e1, e2
            )
            if code == ARC_AT_BOTTOM:
                s0 = min(a, b)
                s1 = max(a, b)
                break
            if code == ARC_DEGENERATE:
                return n, STATUS_NAN, p + 1, 0, n_path_rows
            if forced != 0.0 and held_both_ways(normals, m, mask, e2):
                # held from both sides: at rest on its supports and a blocker
                s0 = a
                s1 = b if b >= 0 else NONE
                for i in range(m):
                    k = touch[i]
                    if k != a and k != b:
                        if s1 == NONE:
                            s1 = k
                        elif s2 == NONE:
                            s2 = k
                if s2 != NONE:
                    qx, qy, qz = px, py, pz
                    px, py, pz = settle_on_three(px, py, pz, r, s0, s1, s2, pos, width)
                    if tracing:
                        if n_path_rows >= path_rows.shape[0]:
                            return n, STATUS_PATHS, p, 0, rows_before
                        write_line(path_rows, n_path_rows, n, qx, qy, qz, px, py, pz)
                        n_path_rows += 1
                break
            cs0, sn0, cs1, sn1, ev, which = arc_ends(
                vx, vy, vz, r, az, offset, arc_radius, e1, e2, rel_a, rel_b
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
                ax, ay, az, offset, arc_radius, e1, e2, cs0, sn0, cs1, sn1, r, skip, ns, late, nl,
                pos, link, head, coltop, layout, sizes, class_top, width, tie_k, tie_key,
                tie_class,
            )  # fmt: skip
            if ntie < 0:
                ties_full = True
                break
            if hit >= 0:
                ev = EVENT_CONTACT
                released = int(np.int64(-1))
            qx, qy, qz = px, py, pz
            px = periodic_wrap(ax + offset[0] + arc_radius * (ct * e1[0] + st * e2[0]), width)
            py = periodic_wrap(ay + offset[1] + arc_radius * (ct * e1[1] + st * e2[1]), width)
            pz = az + offset[2] + arc_radius * (ct * e1[2] + st * e2[2])
            if ev == EVENT_FLOOR:
                pz = r
            if tracing:
                if n_path_rows >= path_rows.shape[0]:
                    return n, STATUS_PATHS, p, 0, rows_before
                arc_centre[0] = ax + offset[0]
                arc_centre[1] = ay + offset[1]
                arc_centre[2] = az + offset[2]
                write_arc(
                    path_rows, n_path_rows, n, qx, qy, qz, px, py, pz, arc_centre, arc_radius,
                    e1, e2, cs0, sn0, ct, st,
                )  # fmt: skip
                n_path_rows += 1
            if ev == EVENT_FLOOR:
                s0 = FLOOR
                break
            if ev == EVENT_BOTTOM:
                s0 = min(a, b)
                s1 = max(a, b)
                break
            nt, nleft = retouch(touch, nt, left, released, a, b, hit, px, py, pz, r, pos, width)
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
        if ties_full:
            # more near ties than the lists hold: enlarge them and repeat the particle
            # (nothing of it is filed yet)
            grown = 2 * tie_k.shape[0]
            tie_k = np.empty(grown, dtype=np.int64)
            tie_key = np.empty(grown)
            tie_class = np.empty(grown, dtype=np.int64)
            n_path_rows = rows_before
            continue
        if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(pz)):
            return n, STATUS_NAN, p + 1, 0, n_path_rows
        c = class_of(r, sizes)
        lay = file_at_rest(
            n, px, py, pz, r, s0, s1, s2, nev, pos, support, events, link, head, coltop,
            layout, sizes, c,
        )  # fmt: skip
        if lay < 0:
            # the grid is too low: the caller grows it and calls again from this particle
            return n, STATUS_GRID, p, -lay, rows_before
        class_top[c] = max(class_top[c], lay)
        n += 1
        if pz > height:
            return n, STATUS_HEIGHT, p + 1, 0, n_path_rows
        if n >= max_grains:
            return n, STATUS_MAX_GRAINS, p + 1, 0, n_path_rows
        p += 1
    return n, STATUS_CONTINUE, xs.shape[0], 0, n_path_rows
