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
from porepack.engines.native.sphere_kernel.grid import arc_contact, arc_key, fall, file_at_rest
from porepack.engines.native.sphere_kernel.path_rows import trace_arc, trace_line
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


@njit(cache=True, error_model="numpy", inline="always")
def _top_layer(coltop: np.ndarray) -> int:
    """The highest occupied layer of a grid (-1 when empty)."""
    top = int(np.int64(-1))
    for cy in range(coltop.shape[0]):
        for cx in range(coltop.shape[1]):
            top = max(top, coltop[cy, cx])
    return top


@njit(cache=True, error_model="numpy", inline="always")
def _fall_onto(
    px: float,
    py: float,
    pz: float,
    r: float,
    skip: np.ndarray,
    nskip: int,
    pos: np.ndarray,
    link: np.ndarray,
    small_head: np.ndarray,
    small_coltop: np.ndarray,
    small_cell: float,
    small_rmax: float,
    large_head: np.ndarray,
    large_coltop: np.ndarray,
    large_cell: float,
    large_rmax: float,
    width: float,
    tie_k: np.ndarray,
    tie_key: np.ndarray,
    touch: np.ndarray,
) -> tuple[int, float, int]:
    """A vertical fall from ``(px, py, pz)`` through both grids: ``(j, z, nt)``, the sphere
    landed on (-1: the floor, at ``z = r``) and the spheres touched there (``touch[:nt]``:
    ``j`` and those met at the same height)."""
    j, zc, ntie = fall(
        px, py, pz, r, skip, nskip, pos, link, small_head, small_coltop, width, small_cell,
        small_rmax, -np.inf, int(np.int64(-1)), tie_k, tie_key, int(np.int64(0)),
    )  # fmt: skip
    j, zc, ntie = fall(
        px, py, pz, r, skip, nskip, pos, link, large_head, large_coltop, width, large_cell,
        large_rmax, zc, j, tie_k, tie_key, ntie,
    )  # fmt: skip
    if j < 0 or zc <= r:
        return int(np.int64(-1)), r, int(np.int64(0))
    touch[0] = j
    nt = 1
    for i in range(ntie):
        k = tie_k[i]
        if k != j and tie_key[i] >= zc - TIE_TOL * r and nt < touch.shape[0]:
            touch[nt] = k
            nt += 1
    return j, zc, nt


@njit(cache=True, error_model="numpy", inline="always")
def _unit_normals(
    touch: np.ndarray,
    m: int,
    px: float,
    py: float,
    pz: float,
    pos: np.ndarray,
    width: float,
    normals: np.ndarray,
) -> None:
    """Fill ``normals[:m]`` with the unit normals of the touched spheres ``touch[:m]``.

    Unit: a sphere touched within a tie's tolerance is not quite at ``r + r_k``, and the
    projection's formulas assume unit vectors.
    """
    for i in range(m):
        k = touch[i]
        ux = periodic_difference(px - pos[k, 0], width)
        uy = periodic_difference(py - pos[k, 1], width)
        uz = pz - pos[k, 2]
        un = math.sqrt(ux * ux + uy * uy + uz * uz)
        normals[i, 0] = ux / un
        normals[i, 1] = uy / un
        normals[i, 2] = uz / un


@njit(cache=True, error_model="numpy", inline="always")
def _active(mask: int, touch: np.ndarray, m: int) -> tuple[int, int, int, int]:
    """The supports in ``mask``: their number and the first three (-1 where absent)."""
    na = 0
    first = int(np.int64(-1))
    second = first
    third = first
    for i in range(m):
        if mask >> i & 1:
            if first < 0:
                first = touch[i]
            elif second < 0:
                second = touch[i]
            elif third < 0:
                third = touch[i]
            na += 1
    return na, first, second, third


@njit(cache=True, error_model="numpy", inline="always")
def _held_supports(touch: np.ndarray, m: int, a: int, b: int) -> tuple[int, int, int]:
    """The supports of a sphere held from both sides: ``a``, ``b`` and the first blockers."""
    s1 = b if b >= 0 else NONE
    s2 = int(np.int64(NONE))
    for i in range(m):
        k = touch[i]
        if k != a and k != b:
            if s1 == NONE:
                s1 = k
            elif s2 == NONE:
                s2 = k
    return a, s1, s2


@njit(cache=True, error_model="numpy", inline="always")
def _held_rest(
    touch: np.ndarray,
    m: int,
    a: int,
    b: int,
    px: float,
    py: float,
    pz: float,
    r: float,
    pos: np.ndarray,
    width: float,
) -> tuple[float, float, float, int, int, int]:
    """The rest of a sphere held from both sides: its supports ``a``, ``b`` and the first
    blockers, the centre re-solved onto three of them exactly when there are three."""
    s0, s1, s2 = _held_supports(touch, m, a, b)
    if s2 != NONE:
        px, py, pz = settle_on_three(px, py, pz, r, s0, s1, s2, pos, width)
    return px, py, pz, s0, s1, s2


@njit(cache=True, error_model="numpy", inline="always")
def _arc_point(
    ax: float,
    ay: float,
    az: float,
    offset: np.ndarray,
    arc_radius: float,
    e1: np.ndarray,
    e2: np.ndarray,
    ct: float,
    st: float,
    width: float,
) -> tuple[float, float, float]:
    """The point ``a + offset + arc_radius (cos t e1 + sin t e2)`` of an arc about support
    ``a``, wrapped into the box."""
    px = periodic_wrap(ax + offset[0] + arc_radius * (ct * e1[0] + st * e2[0]), width)
    py = periodic_wrap(ay + offset[1] + arc_radius * (ct * e1[1] + st * e2[1]), width)
    return px, py, az + offset[2] + arc_radius * (ct * e1[2] + st * e2[2])


@njit(cache=True, error_model="numpy", inline="always")
def _skip_lists(
    touch: np.ndarray,
    nt: int,
    a: int,
    b: int,
    left: np.ndarray,
    nleft: int,
    skip: np.ndarray,
    late: np.ndarray,
) -> tuple[int, int]:
    """The spheres an arc's contact search skips (``skip``: the supports and those just
    released) and those it counts only when entered later (``late``: touched, being left).
    Returns their counts."""
    # not literals: inlined, a literal 0 would type a first compilation of arc_contact
    ns = int(np.int64(0))
    nl = ns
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
    return ns, nl


@njit(cache=True, error_model="numpy", inline="always")
def _touch_ties(
    touch: np.ndarray, nt: int, tie_k: np.ndarray, tie_key: np.ndarray, ntie: int, key: float
) -> int:
    """Add to ``touch[:nt]`` the spheres entered within `TIE_TOL` of ``key`` along an arc;
    returns the new count."""
    for i in range(ntie):
        k = tie_k[i]
        if tie_key[i] <= key + TIE_TOL and nt < touch.shape[0]:
            known = False
            for q in range(nt):
                if touch[q] == k:
                    known = True
            if not known:
                touch[nt] = k
                nt += 1
    return nt


@njit(cache=True, error_model="numpy", inline="always")
def _arc_contact_both(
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
    small_head: np.ndarray,
    small_top: int,
    small_cell: float,
    small_rmax: float,
    large_head: np.ndarray,
    large_top: int,
    large_cell: float,
    large_rmax: float,
    width: float,
    tie_k: np.ndarray,
    tie_key: np.ndarray,
) -> tuple[int, float, float, int]:
    """The first sphere of either grid the arc enters (`arc_contact` on each in turn)."""
    hit, ct, st, ntie = arc_contact(
        ox, oy, oz, offset, arc_radius, e1, e2, c0, s0, c1, s1, r, skip, nskip, late, nlate,
        pos, link, small_head, small_top, width, small_cell, small_rmax, int(np.int64(-1)), c1,
        s1, tie_k, tie_key, int(np.int64(0)),
    )  # fmt: skip
    return arc_contact(
        ox, oy, oz, offset, arc_radius, e1, e2, c0, s0, c1, s1, r, skip, nskip, late, nlate,
        pos, link, large_head, large_top, width, large_cell, large_rmax, hit, ct, st, tie_k,
        tie_key, ntie,
    )  # fmt: skip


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
    small_head: np.ndarray,
    small_coltop: np.ndarray,
    large_head: np.ndarray,
    large_coltop: np.ndarray,
    n: int,
    width: float,
    small_cell: float,
    small_rmax: float,
    large_cell: float,
    large_rmax: float,
    height: float,
    max_grains: int,
    path_rows: np.ndarray,
    n_path_rows: int,
) -> tuple[int, int, int, int, int]:
    """Deposit stream particles ``(xs, ys, rs, thetas)`` one by one onto ``n`` spheres.

    The state arrays ``pos`` (rows ``x, y, z, r``: one cache line holds what a
    candidate's test reads), ``support``, ``events`` and ``link`` must have room for
    ``n + len(xs)`` spheres. Settled spheres sit in one of two grids by size: radii up to
    ``small_rmax`` in ``small_head`` (cells ``small_cell`` wide), larger ones up to
    ``large_rmax`` in ``large_head`` (cells ``large_cell``), so that a search reaches only
    as far as the largest sphere of each class requires; with one size class the second
    grid stays empty.

    Returns ``(n, status, consumed, layers, n_path_rows)`` as the disk kernel does: the new
    count, why it returned (`STATUS_CONTINUE`, `STATUS_HEIGHT`, `STATUS_MAX_GRAINS`,
    `STATUS_GRID` when particle ``consumed`` rests above the grid of its class, which must
    grow to ``layers`` layers before the call is repeated from that particle,
    `STATUS_PATHS` when the path rows are full at particle ``consumed``, or an error
    `STATUS_EVENTS` / `STATUS_NAN` for particle ``consumed - 1``), how many particles it
    took and the rows of ``path_rows`` written so far.

    ``path_rows`` receives the path of every sphere, one row of `PATH_COLUMNS` per fall,
    arc and final settle, from row ``n_path_rows`` on; a buffer of zero rows
    (`no_path_rows`) traces nothing. Tracing changes no result.
    """
    small_top = _top_layer(small_coltop)
    large_top = _top_layer(large_coltop)
    touch = np.empty(8, dtype=np.int64)  # spheres touched now
    left = np.empty(8, dtype=np.int64)  # supports just released at a tangent
    skip = np.empty(16, dtype=np.int64)
    late = np.empty(8, dtype=np.int64)
    tie_k = np.empty(16, dtype=np.int64)  # spheres touched at the same event
    tie_key = np.empty(16)
    normals = np.empty((8, 3))
    offset = np.empty(3)
    e1 = np.empty(3)
    e2 = np.empty(3)
    # int(np.int64(...)), not literals: a literal would type the first calls of the
    # helpers with Literal[int] arguments and compile each of them twice
    zero = int(np.int64(0))
    none = int(np.int64(NONE))
    for p in range(xs.shape[0]):
        r = rs[p]
        px = xs[p]
        py = ys[p]
        pz = np.inf
        thx = math.cos(thetas[p])
        thy = math.sin(thetas[p])
        nt = nleft = nev = zero
        s0 = s1 = s2 = none
        rows_before = n_path_rows
        while True:
            nev += 1
            if nev > MAX_EVENTS:
                return n, STATUS_EVENTS, p + 1, 0, n_path_rows
            if nt == 0:
                for s in range(nleft):
                    skip[s] = left[s]
                j, zc, nt = _fall_onto(
                    px, py, pz, r, skip, nleft, pos, link, small_head, small_coltop,
                    small_cell, small_rmax, large_head, large_coltop, large_cell, large_rmax,
                    width, tie_k, tie_key, touch,
                )  # fmt: skip
                n_path_rows = trace_line(path_rows, n_path_rows, n, px, py, pz, px, py, zc)
                if n_path_rows < 0:
                    return n, STATUS_PATHS, p, 0, rows_before
                pz = zc
                nleft = zero
                if j < 0:
                    s0 = FLOOR
                    break
            # the normals of all the touched spheres (at most eight are kept)
            _unit_normals(touch, nt, px, py, pz, pos, width, normals)
            mask, dx, dy, dz = project(normals, nt)
            na, a, b, c = _active(mask, touch, nt)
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
                qx, qy, qz = px, py, pz
                px, py, pz, s0, s1, s2 = rest_on_three(
                    touch, normals, nt, px, py, pz, r, a, b, c, pos, width
                )
                n_path_rows = trace_line(path_rows, n_path_rows, n, qx, qy, qz, px, py, pz)
                if n_path_rows < 0:
                    return n, STATUS_PATHS, p, 0, rows_before
                break
            if not balance and na <= 2 and nt > na:
                a, b = second_order_supports(
                    touch, normals, nt, mask, a, b, dx, dy, dz, px, py, pz, r, pos, width
                )
            # the arc: origin at support a
            ax, ay, az = pos[a, 0], pos[a, 1], pos[a, 2]
            vx, vy = periodic_difference(px - ax, width), periodic_difference(py - ay, width)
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
            if forced != 0.0 and held_both_ways(normals, nt, mask, e2):
                # held from both sides: at rest on its supports and a blocker
                qx, qy, qz = px, py, pz
                px, py, pz, s0, s1, s2 = _held_rest(touch, nt, a, b, px, py, pz, r, pos, width)
                if s2 != NONE:
                    n_path_rows = trace_line(path_rows, n_path_rows, n, qx, qy, qz, px, py, pz)
                    if n_path_rows < 0:
                        return n, STATUS_PATHS, p, 0, rows_before
                break
            cs0, sn0, cs1, sn1, ev, which = arc_ends(
                vx, vy, vz, r, az, offset, arc_radius, e1, e2, rel_a, rel_b
            )
            released = a if which == 0 else (b if which == 1 else int(np.int64(-1)))
            ns, nl = _skip_lists(touch, nt, a, b, left, nleft, skip, late)
            hit, ct, st, ntie = _arc_contact_both(
                ax, ay, az, offset, arc_radius, e1, e2, cs0, sn0, cs1, sn1, r, skip, ns, late,
                nl, pos, link, small_head, small_top, small_cell, small_rmax, large_head,
                large_top, large_cell, large_rmax, width, tie_k, tie_key,
            )  # fmt: skip
            if hit >= 0:
                ev = EVENT_CONTACT
                released = int(np.int64(-1))
            qx, qy, qz = px, py, pz
            px, py, pz = _arc_point(ax, ay, az, offset, arc_radius, e1, e2, ct, st, width)
            if ev == EVENT_FLOOR:
                pz = r
            n_path_rows = trace_arc(
                path_rows, n_path_rows, n, qx, qy, qz, px, py, pz, ax + offset[0],
                ay + offset[1], az + offset[2], arc_radius, e1, e2, cs0, sn0, ct, st,
            )  # fmt: skip
            if n_path_rows < 0:
                return n, STATUS_PATHS, p, 0, rows_before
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
                nt = _touch_ties(touch, nt, tie_k, tie_key, ntie, hit_key)
        if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(pz)):
            return n, STATUS_NAN, p + 1, 0, n_path_rows
        big = r > small_rmax
        lay = file_at_rest(
            n, px, py, pz, r, s0, s1, s2, nev, pos, support, events, link,
            large_head if big else small_head, large_coltop if big else small_coltop,
            large_cell if big else small_cell,
        )  # fmt: skip
        if lay < 0:
            # the grid is too low: the caller grows it and calls again from this particle
            return n, STATUS_GRID, p, -lay, rows_before
        if big:
            large_top = max(large_top, lay)
        else:
            small_top = max(small_top, lay)
        n += 1
        if pz > height:
            return n, STATUS_HEIGHT, p + 1, 0, n_path_rows
        if n >= max_grains:
            return n, STATUS_MAX_GRAINS, p + 1, 0, n_path_rows
    return n, STATUS_CONTINUE, xs.shape[0], 0, n_path_rows
