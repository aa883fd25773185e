"""Contacts of a pack: which grains touch, and how many neighbours each one has.

Two grains ``i < j`` touch when the distance of their centres differs from ``r_i + r_j``
by at most ``tol`` times the smaller radius; differences are minimum images in the
periodic directions (x on a periodic strip, x and y in a box), so contacts across a seam
or a corner count. Contacts with the floor (``height = r`` within ``tol r``) and, on a
strip with walls, with a side wall are listed apart. Works for disks and spheres alike; a
uniform grid of cells at least one contact distance wide keeps the cost O(N).

Examples
--------
>>> import numpy as np
>>> from porepack.packing import NONE, Packing
>>> p = Packing(x=np.array([1.0, 3.0, 2.0]), y=np.array([1.0, 1.0, 1.0 + 3**0.5]),
...             r=np.ones(3), support=np.full((3, 2), NONE), width=8.0, height=4.0)
>>> c = contact_list(p)
>>> c.pairs.tolist(), c.floor.tolist()
([[0, 1], [0, 2], [1, 2]], [0, 1])
>>> coordination_numbers(p).tolist()
[2, 2, 2]
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from porepack.checks import check_positive
from porepack.packing import Packing

__all__ = ["Contacts", "contact_list", "coordination_numbers"]


@dataclass(frozen=True, eq=False)
class Contacts:
    """The contacts of a pack (see `contact_list`).

    Attributes
    ----------
    pairs : numpy.ndarray
        ``(m, 2)`` int64, the touching pairs ``i < j``, sorted.
    floor : numpy.ndarray
        Indices of the grains touching the floor, sorted.
    walls : numpy.ndarray
        Indices of the disks touching a side wall (a strip with walls; empty otherwise).
    n : int
        Number of grains of the pack.
    """

    pairs: np.ndarray
    floor: np.ndarray
    walls: np.ndarray
    n: int

    def coordination(
        self, *, include_floor: bool = False, include_walls: bool = False
    ) -> np.ndarray:
        """Contacts per grain: grains touched, plus the floor and walls if asked."""
        count = np.bincount(self.pairs.ravel(), minlength=self.n)
        if include_floor:
            count[self.floor] += 1
        if include_walls:
            count[self.walls] += 1
        return count.astype(np.int64)


@njit(cache=True)
def _axis(v: np.ndarray, length: float, periodic: bool, cell: float) -> tuple[np.ndarray, int]:
    """Cell index of each coordinate along one axis and the number of cells."""
    if periodic:
        ncell = max(1, int(length // cell))
        size = length / ncell
        idx = np.empty(v.shape[0], np.int64)
        for k in range(v.shape[0]):
            idx[k] = min(max(int(v[k] // size), 0), ncell - 1)
        return idx, ncell
    lo = v.min()
    ncell = int((v.max() - lo) // cell) + 1
    idx = np.empty(v.shape[0], np.int64)
    for k in range(v.shape[0]):
        idx[k] = min(int((v[k] - lo) // cell), ncell - 1)
    return idx, ncell


@njit(cache=True)
def _neighbours(c: int, ncell: int, periodic: bool, out: np.ndarray) -> int:
    """Write the neighbouring cells of cell ``c`` along one axis, each once, into ``out``."""
    if periodic and ncell < 3:
        for e in range(ncell):
            out[e] = e
        return ncell
    m = 0
    for d in range(-1, 2):
        e = c + d
        if periodic:
            out[m] = (e + ncell) % ncell
            m += 1
        elif 0 <= e < ncell:
            out[m] = e
            m += 1
    return m


@njit(cache=True)
def _pairs(
    pos: np.ndarray, r: np.ndarray, lengths: np.ndarray, periodic: np.ndarray, tol: float
) -> np.ndarray:
    """Touching pairs ``i < j`` of balls ``pos`` (n, 3), radii ``r``.

    The balls are sorted by cell and copied, so that the scan over the 3 x 3 x 3
    neighbouring cells reads contiguous memory.
    """
    n = r.shape[0]
    cell = 2.0 * r.max() * (1.0 + tol) * (1.0 + 1e-12) + 1e-300
    ia, na = _axis(pos[:, 0], lengths[0], periodic[0], cell)
    ib, nb = _axis(pos[:, 1], lengths[1], periodic[1], cell)
    ic, nc = _axis(pos[:, 2], lengths[2], periodic[2], cell)
    key = (ia * nb + ib) * nc + ic
    order = np.argsort(key, kind="mergesort")
    start = np.zeros(na * nb * nc + 1, np.int64)
    for k in range(n):
        start[key[k] + 1] += 1
    start = np.cumsum(start)
    p = np.empty((n, 3))
    rs = np.empty(n)
    for t in range(n):
        p[t] = pos[order[t]]
        rs[t] = r[order[t]]
    oa = np.empty(3, np.int64)
    ob = np.empty(3, np.int64)
    oc = np.empty(3, np.int64)
    found = np.empty((4 * n + 16, 2), np.int64)  # grown by doubling when full
    m = 0
    for u in range(n):
        i = order[u]
        ma = _neighbours(ia[i], na, periodic[0], oa)
        mb = _neighbours(ib[i], nb, periodic[1], ob)
        mc = _neighbours(ic[i], nc, periodic[2], oc)
        for ka in range(ma):
            for kb in range(mb):
                for kc in range(mc):
                    cid = (oa[ka] * nb + ob[kb]) * nc + oc[kc]
                    for v in range(start[cid], start[cid + 1]):
                        if order[v] <= i:
                            continue
                        d2 = 0.0
                        for ax in range(3):
                            d = p[v, ax] - p[u, ax]
                            if periodic[ax]:
                                half = 0.5 * lengths[ax]
                                if d >= half:
                                    d -= lengths[ax]
                                elif d < -half:
                                    d += lengths[ax]
                                if d >= half or d < -half:  # centres outside [0, L)
                                    d = (d + half) % lengths[ax] - half
                            d2 += d * d
                        gap = math.sqrt(d2) - (rs[u] + rs[v])
                        if abs(gap) <= tol * min(rs[u], rs[v]):
                            if m == found.shape[0]:
                                grown = np.empty((2 * m, 2), np.int64)
                                grown[:m] = found
                                found = grown
                            found[m, 0] = i
                            found[m, 1] = order[v]
                            m += 1
    return found[:m].copy()


def contact_list(packing: Packing, *, tol: float = 1e-9) -> Contacts:
    """The contacts of a pack of disks or spheres, within ``tol`` of the smaller radius.

    Parameters
    ----------
    packing : Packing
        A pack of disks (periodic strip or walls) or spheres (periodic box).
    tol : float
        Relative tolerance: ``|distance - (r_i + r_j)| <= tol min(r_i, r_j)`` for a
        pair, ``|height - r| <= tol r`` for the floor, ``|x - r|`` or ``|L - x - r| <= tol
        r`` for a wall.

    Returns
    -------
    Contacts
    """
    tol = check_positive("tol", tol)
    n = packing.n
    empty = np.empty(0, np.int64)
    if n == 0:
        return Contacts(np.empty((0, 2), np.int64), empty, empty, 0)
    r = packing.r
    h = packing.heights
    L = packing.width
    if packing.dim == 3:
        pos = np.column_stack([packing.x, packing.y, h])
        periodic = np.array([True, True, False])
    else:
        pos = np.column_stack([packing.x, h, np.zeros(n)])
        periodic = np.array([packing.boundary == "periodic", False, False])
    pairs = _pairs(pos, r, np.array([L, L, 0.0]), periodic, tol)
    if pairs.shape[0]:
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
    floor = np.flatnonzero(np.abs(h - r) <= tol * r).astype(np.int64)
    walls = empty
    if packing.dim == 2 and packing.boundary == "walls":
        x = packing.x
        near = (np.abs(x - r) <= tol * r) | (np.abs(L - x - r) <= tol * r)
        walls = np.flatnonzero(near).astype(np.int64)
    return Contacts(pairs, floor, walls, n)


def coordination_numbers(
    packing: Packing,
    *,
    tol: float = 1e-9,
    include_floor: bool = False,
    include_walls: bool = False,
) -> np.ndarray:
    """Number of grains each grain touches (`contact_list`), plus floor and walls if asked.

    Examples
    --------
    Simple cubic spheres touching across the seams: six neighbours each.

    >>> import numpy as np
    >>> from porepack.packing import NONE, Packing
    >>> g = np.arange(4) * 2.0 + 1.0
    >>> x, y, z = (a.ravel() for a in np.meshgrid(g, g, g, indexing="ij"))
    >>> p = Packing(x=x, y=y, z=z, r=np.ones(64), support=np.full((64, 3), NONE),
    ...             width=8.0, height=8.0)
    >>> np.bincount(coordination_numbers(p)).tolist()
    [0, 0, 0, 0, 0, 32, 32]
    """
    contacts = contact_list(packing, tol=tol)
    return contacts.coordination(include_floor=include_floor, include_walls=include_walls)
