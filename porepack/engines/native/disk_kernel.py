"""The deposition kernel: fall, roll with infinite friction, rest.

The rule is stated in docs/method.md ("The deposition rule").

One compiled function, `deposit_chunk`, settles a chunk of stream particles onto the pack
held in preallocated state arrays. Neighbour search uses a uniform grid of square cells at
least one largest diameter wide, stored as per-cell_width linked lists (``head``/``link``) with
the highest occupied row of each column (``coltop``): a fall scans its three columns from
the top down and stops as soon as no lower row can hold a higher contact, and a roll scans
only the cells around its arc. Cost per disk does not grow with the pack.

Every function here is compiled with numba (``cache=True``); each also runs as plain
Python through its ``py_func`` attribute, the twin the tests compare against.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from porepack.domain import minimum_image, wrap
from porepack.engines.native.codes import (
    EVENT_CONTACT,
    EVENT_FLOOR,
    EVENT_RELEASE,
    EVENT_WALL,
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
    WALL,
)
from porepack.paths import ARC, LINE

__all__ = [
    "PATH_COLUMNS",
    "deposit_chunk",
    "fall",
    "no_path_rows",
    "on_top",
    "roll",
]

#: Tolerance (in arc-key units, about radians) for a contact right where the arc starts.
ANGLE_TOL = 1e-9
#: Relative height tolerance for a contact at the current height of a falling disk.
HEIGHT_TOL = 1e-10
#: A falling disk passes a disk it would meet within about ``sqrt(GRAZE_TOL)`` radians of
#: that disk's equator, or within the rounding of the x difference: such a grazing touch
#: holds nothing (the disk would roll to the equator at once and fall on), and passing it
#: costs an overlap of at most ``GRAZE_TOL / 2`` of the contact distance. Without this a
#: disk sliding down a vertical column of exactly tangent disks took two events per disk.
GRAZE_TOL = 1e-12
#: A disk whose centre is within ``TOP_TOL`` of its radius (plus the rounding of the x
#: difference) of straight above another disk's centre is exactly on top of it.
TOP_TOL = 1e-10
_EPS = 2.220446049250313e-16

_SQRT2 = math.sqrt(2.0)

#: Columns of a path row: grain, kind, start (x, y), end (x, y), pivot centre (x,
#: y), roll side (see docs/films.md); kinds as in `porepack.paths`.
PATH_COLUMNS = 9


def no_path_rows() -> np.ndarray:
    """The path rows of a deposition that traces no paths: zero rows."""
    return np.empty((0, PATH_COLUMNS))


@njit(cache=True, error_model="numpy")
def _column(x: float, cell_width: float, ncols: int) -> int:
    c = int(x // cell_width)
    if c < 0:
        return 0
    if c >= ncols:
        return ncols - 1
    return c


@njit(cache=True, error_model="numpy", inline="always")
def on_top(dx: float, r: float, x1: float, x2: float) -> bool:
    """True when the x difference ``dx = x1 - x2`` of a disk of radius ``r`` above another
    is zero to `TOP_TOL` of ``r`` and the rounding of the coordinates."""
    return abs(dx) <= TOP_TOL * r + 8.0 * _EPS * (abs(x1) + abs(x2))


@njit(cache=True, error_model="numpy")
def fall(
    px: float,
    py: float,
    r: float,
    exclude: int,
    X: np.ndarray,
    Y: np.ndarray,
    R: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    coltop: np.ndarray,
    width: float,
    periodic: bool,
    cell_width: float,
    rmax: float,
) -> tuple[int, float]:
    """First contact of a disk falling vertically from ``(px, py)``.

    Returns ``(j, y)``: the disk ``j`` it lands on and the height of its centre then, or
    ``(-1, r)`` when it reaches the floor first. Disk ``exclude`` is ignored (the pivot it
    just left at its equator).
    """
    ncols = coltop.shape[0]
    c = _column(px, cell_width, ncols)
    top = -1
    for dc in range(-1, 2):
        col = c + dc
        if periodic:
            col %= ncols
        elif col < 0 or col >= ncols:
            continue
        if coltop[col] > top:
            top = coltop[col]
    if top < 0:
        return -1, r
    if py < (top + 1) * cell_width:
        top = int(py // cell_width)
    limit = py + HEIGHT_TOL * r
    best = -np.inf
    bj = -1
    for k in range(top, -1, -1):
        if best >= (k + 1) * cell_width + r + rmax:
            break
        for dc in range(-1, 2):
            col = c + dc
            if periodic:
                col %= ncols
            elif col < 0 or col >= ncols:
                continue
            j = head[k, col]
            while j >= 0:
                if j != exclude:
                    dx = minimum_image(px - X[j], width, periodic)
                    contact = r + R[j]
                    q = contact * contact - dx * dx
                    if q > contact * (GRAZE_TOL * contact + 8.0 * _EPS * (abs(px) + abs(X[j]))):
                        yc = Y[j] + math.sqrt(q)
                        if yc <= limit and yc > best:
                            best = yc
                            bj = j
                j = link[j]
    if bj < 0 or best <= r:
        return -1, r
    return bj, best


@njit(cache=True, error_model="numpy", inline="always")
def arc_key(u: float, v: float, R1: float) -> float:
    """Monotone stand-in for the arc angle of the point ``(u, v)`` on a circle of radius R1.

    ``u`` is the offset in the rolling direction and ``v`` the height above the pivot
    centre; the angle from the top, ``atan2(u, v)``, is replaced by ``u / R1`` (its sine)
    up to 45 degrees and by ``sqrt(2) - v / R1`` beyond, which keeps a slope of at least
    0.7 everywhere and needs no trigonometry. The equator has the key ``sqrt(2)``; points
    more than 90 degrees behind the top get ``-inf``.
    """
    if u <= v:
        if u < 0.0 and v < 0.0:
            return -np.inf
        return u / R1
    return _SQRT2 - v / R1


@njit(cache=True, error_model="numpy")
def roll(
    a: int,
    side: int,
    px: float,
    py: float,
    r: float,
    X: np.ndarray,
    Y: np.ndarray,
    R: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    toprow: int,
    width: float,
    periodic: bool,
    cell_width: float,
    rmax: float,
) -> tuple[int, int, float, float]:
    """Roll a disk at ``(px, py)`` on pivot ``a`` in direction ``side`` to the first event.

    The centre moves on the circle of radius ``r + R[a]`` about the pivot, downhill towards
    ``side`` (+1: larger x). Returns ``(kind, b, x, y)``: the event (`EVENT_CONTACT` with the disk
    ``b`` touched, `EVENT_FLOOR`, `EVENT_WALL` or `EVENT_RELEASE`) and the centre
    there. Ties go to a wall, then the floor, then a disk, then the equator (see
    docs/method.md).
    """
    ncols = head.shape[1]
    nrows = head.shape[0]
    ax = X[a]
    ay = Y[a]
    R1 = r + R[a]
    u0 = side * minimum_image(px - ax, width, periodic)
    v0 = py - ay
    if v0 <= 0.0:
        return EVENT_RELEASE, -1, wrap(ax + side * R1, width, periodic), ay
    key0 = arc_key(u0, v0, R1)

    # the floor, reachable before the equator when the pivot centre is below y = r
    key_floor = np.inf
    u_floor = 0.0
    if r >= ay:
        u_floor = math.sqrt(max(0.0, R1 * R1 - (r - ay) * (r - ay)))
        key_floor = max(key0, arc_key(u_floor, r - ay, R1))
    # the wall on the side the disk rolls to
    key_wall = np.inf
    xw = 0.0
    v_wall = 0.0
    if not periodic:
        xw = width - r if side > 0 else r
        uw = side * (xw - ax)
        if uw < R1:
            v_wall = math.sqrt(max(0.0, R1 * R1 - uw * uw))
            key_wall = max(key0, arc_key(uw, v_wall, R1))
    key_end = min(_SQRT2, key_floor, key_wall)

    # bounding box of the arc up to key_end, grown by the reach of a contact
    reach = r + rmax
    u_far = R1
    v_low = 0.0
    if key_end == key_floor:
        u_far = u_floor
        v_low = r - ay
    elif key_end == key_wall:
        u_far = side * (xw - ax)
        v_low = v_wall
    if side > 0:
        xlo = ax + u0 - reach
        xhi = ax + u_far + reach
    else:
        xlo = ax - u_far - reach
        xhi = ax - u0 + reach
    ylo = ay + v_low - reach
    yhi = py + reach
    klo = max(0, int(ylo // cell_width))
    khi = min(nrows - 1, toprow, int(yhi // cell_width))
    clo = int(xlo // cell_width)
    chi = int(xhi // cell_width)
    if periodic:
        if chi - clo + 1 > ncols:
            chi = clo + ncols - 1
    else:
        clo = max(0, clo)
        chi = min(ncols - 1, chi)

    best = _SQRT2
    kind = EVENT_RELEASE
    bb = -1
    bx = 0.0
    by = 0.0
    lower = key0 - ANGLE_TOL
    for cc in range(clo, chi + 1):
        col = cc % ncols if periodic else cc
        for k in range(klo, khi + 1):
            j = head[k, col]
            while j >= 0:
                if j != a:
                    vx = minimum_image(X[j] - ax, width, periodic)
                    vy = Y[j] - ay
                    R2 = r + R[j]
                    d2 = vx * vx + vy * vy
                    sr = R1 + R2
                    dr = R1 - R2
                    if d2 < sr * sr and d2 > dr * dr:
                        d = math.sqrt(d2)
                        along = (R1 * R1 - R2 * R2 + d2) / (2.0 * d)
                        h2 = R1 * R1 - along * along
                        h = math.sqrt(h2) if h2 > 0.0 else 0.0
                        # the intersection where the arc enters the disk j
                        qx = (along * vx - side * h * vy) / d
                        qy = (along * vy + side * h * vx) / d
                        key = arc_key(side * qx, qy, R1)
                        if key >= lower and key <= best:
                            best = key
                            kind = EVENT_CONTACT
                            bb = j
                            bx = qx
                            by = qy
                j = link[j]

    if key_wall <= best and key_wall <= key_floor:
        return EVENT_WALL, -1, xw, ay + v_wall
    if key_floor <= best:
        return EVENT_FLOOR, -1, wrap(ax + side * u_floor, width, periodic), r
    if kind == EVENT_CONTACT:
        return EVENT_CONTACT, bb, wrap(ax + bx, width, periodic), ay + by
    return EVENT_RELEASE, -1, wrap(ax + side * R1, width, periodic), ay


@njit(cache=True, error_model="numpy", inline="always")
def _write(
    path_rows: np.ndarray,
    row: int,
    grain: int,
    kind: float,
    x0: float,
    y0: float,
    x1: float,
    y1: float,
    cx: float,
    cy: float,
    side: float,
) -> None:
    """Write one path segment into row ``row`` of the path rows."""
    path_rows[row, 0] = grain
    path_rows[row, 1] = kind
    path_rows[row, 2] = x0
    path_rows[row, 3] = y0
    path_rows[row, 4] = x1
    path_rows[row, 5] = y1
    path_rows[row, 6] = cx
    path_rows[row, 7] = cy
    path_rows[row, 8] = side


@njit(cache=True, error_model="numpy")
def deposit_chunk(
    xs: np.ndarray,
    rs: np.ndarray,
    ties: np.ndarray,
    X: np.ndarray,
    Y: np.ndarray,
    R: np.ndarray,
    support: np.ndarray,
    events: np.ndarray,
    link: np.ndarray,
    head: np.ndarray,
    coltop: np.ndarray,
    n: int,
    width: float,
    periodic: bool,
    cell_width: float,
    rmax: float,
    height: float,
    max_grains: int,
    path_rows: np.ndarray,
    n_path_rows: int,
) -> tuple[int, int, int, int, int]:
    """Deposit stream particles ``(xs, rs, ties)`` one by one onto a pack of ``n`` disks.

    The state arrays ``X, Y, R, support, events, link`` must have room for
    ``n + len(xs)`` disks. Returns ``(n, status, consumed, rows, n_path_rows)``: the new disk
    count, why it returned (`STATUS_CONTINUE` when the chunk is used up, `STATUS_HEIGHT`,
    `STATUS_MAX_GRAINS`, `STATUS_GRID` when particle ``consumed`` comes to rest above the
    grid, which must then grow to at least ``rows`` rows before the call is repeated from
    that particle, `STATUS_PATHS` when the path rows are full at particle ``consumed``,
    which must then grow before the call is repeated from it, or an error
    `STATUS_EVENTS` / `STATUS_NAN` for particle ``consumed - 1``), how many particles it
    took and the number of rows of ``path_rows`` written so far.

    ``path_rows`` receives the path of every disk, one row of `PATH_COLUMNS` per fall and roll,
    from row ``n_path_rows`` on; a buffer of zero rows (`no_path_rows`) traces nothing. Tracing
    changes no result.
    """
    # int(np.int64(-1)), not -1: a literal would type the first calls of `fall` and `roll`
    # with Literal[int] arguments and compile each of them twice
    toprow = int(np.int64(-1))
    ncols = coltop.shape[0]
    tracing = path_rows.shape[0] > 0
    for c in range(ncols):
        if coltop[c] > toprow:
            toprow = coltop[c]
    for p in range(xs.shape[0]):
        r = rs[p]
        px = xs[p]
        if not periodic:
            px = min(max(px, r), width - r)
        py = np.inf
        exclude = int(np.int64(-1))
        nev = 0
        rows_before = n_path_rows
        s1 = NONE
        s2 = NONE
        settled = False
        while not settled:
            nev += 1
            if nev > MAX_EVENTS:
                return n, STATUS_EVENTS, p + 1, 0, n_path_rows
            a, yc = fall(
                px, py, r, exclude, X, Y, R, link, head, coltop, width, periodic, cell_width, rmax
            )
            if tracing:
                if n_path_rows >= path_rows.shape[0]:
                    return n, STATUS_PATHS, p, 0, rows_before
                _write(path_rows, n_path_rows, n, LINE, px, py, px, yc, 0.0, 0.0, 0.0)
                n_path_rows += 1
            py = yc
            if a < 0:
                s1 = FLOOR
                break
            ux = minimum_image(px - X[a], width, periodic)
            side = int(ties[p]) if on_top(ux, r, px, X[a]) else (1 if ux > 0.0 else -1)
            while True:
                nev += 1
                if nev > MAX_EVENTS:
                    return n, STATUS_EVENTS, p + 1, 0, n_path_rows
                qx0 = px
                qy0 = py
                kind, b, px, py = roll(
                    a,
                    side,
                    px,
                    py,
                    r,
                    X,
                    Y,
                    R,
                    link,
                    head,
                    toprow,
                    width,
                    periodic,
                    cell_width,
                    rmax,
                )
                if tracing:
                    if n_path_rows >= path_rows.shape[0]:
                        return n, STATUS_PATHS, p, 0, rows_before
                    _write(
                        path_rows, n_path_rows, n, ARC, qx0, qy0, px, py, X[a], Y[a], float(side)
                    )
                    n_path_rows += 1
                if kind == EVENT_CONTACT:
                    vx = minimum_image(X[b] - X[a], width, periodic)
                    qx = minimum_image(px - X[a], width, periodic)
                    ux = minimum_image(px - X[b], width, periodic)
                    # Exactly on top of b, the coin decides: back towards a it is
                    # blocked and the disk rests on both, else it rolls on over b.
                    # Exactly on top of a (its coin's roll was blocked by b at once) it
                    # rests on both. Else it rests when its centre lies between a and b.
                    # (Deciding these tops by the sign of a rounding-sized x difference
                    # made a disk hop between a and b without moving, never settling.)
                    if on_top(ux, r, px, X[b]):
                        rest = ties[p] * vx < 0.0
                        side = int(ties[p])
                    else:
                        rest = on_top(qx, r, px, X[a]) or min(0.0, vx) < qx < max(0.0, vx)
                        side = 1 if ux > 0.0 else -1
                    if rest:
                        s1 = a
                        s2 = b
                        settled = True
                        break
                    a = b
                elif kind == EVENT_FLOOR:
                    s1 = FLOOR
                    settled = True
                    break
                elif kind == EVENT_WALL:
                    s1 = a
                    s2 = WALL
                    settled = True
                    break
                else:
                    exclude = a
                    break
        if not (math.isfinite(px) and math.isfinite(py)):
            return n, STATUS_NAN, p + 1, 0, n_path_rows
        row = int(py // cell_width)
        if row >= head.shape[0]:
            # the grid is too low: the caller grows it and calls again from this particle
            # (settling it once more costs nothing next to compiling a grid copy here)
            return n, STATUS_GRID, p, row + 1, rows_before
        X[n] = px
        Y[n] = py
        R[n] = r
        support[n, 0] = s1
        support[n, 1] = s2
        events[n] = nev
        col = _column(px, cell_width, ncols)
        link[n] = head[row, col]
        head[row, col] = n
        if row > coltop[col]:
            coltop[col] = row
        if row > toprow:
            toprow = row
        n += 1
        if py > height:
            return n, STATUS_HEIGHT, p + 1, 0, n_path_rows
        if n >= max_grains:
            return n, STATUS_MAX_GRAINS, p + 1, 0, n_path_rows
    return n, STATUS_CONTINUE, xs.shape[0], 0, n_path_rows
