"""Contacts of a pack: which grains touch, and how many neighbours each one has.

Two grains ``i < j`` touch when the distance of their centres differs from ``r_i + r_j``
by at most ``tol`` times the smaller radius; differences are minimum images in the
periodic directions (x on a periodic strip, x and y in a box), so contacts across a seam
or a corner count. Contacts with the floor (``height = r`` within ``tol r``) and, on a
strip with walls, with a side wall are listed apart. Works for disks and spheres alike;
the pairs come from the one neighbour search, `porepack.neighbours.pairs_within`.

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

from dataclasses import dataclass

import numpy as np

from porepack.checks import check_positive
from porepack.neighbours import pairs_within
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
    r, h, domain = packing.r, packing.heights, packing.domain
    # candidates within the largest tolerance, then each pair against its own
    i, j, distance = pairs_within(packing.centres, r, domain, gap=tol * float(np.max(r)))
    touch = np.abs(distance - (r[i] + r[j])) <= tol * np.minimum(r[i], r[j])
    pairs = np.column_stack([i[touch], j[touch]])
    floor = np.flatnonzero(np.abs(h - r) <= tol * r).astype(np.int64)
    walls = empty
    if not domain.periodic:
        near = np.zeros(n, dtype=bool)
        for axis in domain.horizontal_axes:
            c = packing.centres[:, axis]
            near |= (np.abs(c - r) <= tol * r) | (np.abs(domain.width - c - r) <= tol * r)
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
