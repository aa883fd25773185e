"""The settled grains of a DEM replay, kept in the replays' index of settled grains.

`Band` adds to `porepack.engines.grain_index.GrainIndex` (which holds the centres, radii,
column tops, the heap of buried grains and gives the exact start height of a drop) only
what the DEM needs beside it: grains numbered as they settle with their centres wrapped,
the band grains near a point above a height (the local scene LAMMPS holds) and a grain's
worst overlap. The surface is the lowest column top; grains whose top lies more than a
depth below it leave the band.
"""

from __future__ import annotations

import numpy as np

from porepack.domain import Domain
from porepack.engines.grain_index import GrainIndex
from porepack.neighbours import neighbours_of

__all__ = ["Band"]


class Band:
    """Settled grains on a periodic ``domain`` (a strip or a box in scene units).

    Grains are numbered from 0 in the order they are added; centres are ``(dim,)`` with
    the height last.
    """

    def __init__(self, *, domain: Domain, rmax: float, index: GrainIndex | None = None) -> None:
        self.domain = domain
        self.dim = domain.dim
        self.index = GrainIndex(domain=domain, rmax=float(rmax)) if index is None else index

    @property
    def n(self) -> int:
        """Number of grains added."""
        return self.index.count

    @property
    def centres(self) -> np.ndarray:
        """Centres of the grains (rows beyond `n` unused)."""
        return self.index.pos

    @property
    def radii(self) -> np.ndarray:
        """Radii of the grains (entries beyond `n` unused)."""
        return self.index.rad

    @property
    def in_scene(self) -> np.ndarray:
        """Whether each grain is still in the band (not buried)."""
        return self.index.in_band

    def start_height(self, drop: np.ndarray, r: float) -> float:
        """Centre height where a vertical fall at horizontal point ``drop`` first touches
        a settled grain or the floor (minimum image)."""
        return self.index.start_height(tuple(float(c) for c in drop), r)

    def add(self, centre: np.ndarray, r: float) -> int:
        """Record a settled grain (its centre wrapped into the domain); returns its number."""
        i = self.index.count
        centre = np.array(centre, dtype=float)
        centre[:-1] = self.domain.wrap(centre[:-1])
        self.index.store(i, tuple(float(c) for c in centre), r)
        self.index.push(float(centre[-1]) + r, i)
        return i

    def raise_columns(self, centre: np.ndarray, r: float) -> None:
        """Raise the tops of the columns a grain at ``centre`` covers to its top."""
        self.index.raise_columns(centre, r)

    def surface(self) -> float:
        """The lowest column top."""
        return self.index.below_surface(0.0)

    def top(self) -> float:
        """The highest top of any grain recorded or raised."""
        return self.index.top

    def pop_buried(self, depth: float) -> list[int]:
        """Grains whose top lies more than ``depth`` largest diameters below the surface,
        out of the band."""
        out = list(self.index.buried(depth))
        for i in out:
            self.index.discard(i)
        return out

    def near(self, point: np.ndarray, reach: float, floor: float) -> np.ndarray:
        """Grains of the band whose centre lies within ``reach`` of horizontal ``point``
        (minimum image) and whose top lies above height ``floor``, in order."""
        idx = np.flatnonzero(self.in_scene[: self.n])
        if idx.size == 0:
            return idx
        where = np.zeros((1, self.dim))
        where[0, :-1] = point
        idx = idx[neighbours_of(where, self.centres[idx], self.domain, reach, horizontal=True)[0]]
        return idx[self.centres[idx, -1] + self.radii[idx] > floor]

    def worst_overlap(self, i: int) -> float:
        """Largest overlap of grain ``i`` with an earlier grain of the band or the floor,
        relative to the smaller radius."""
        c, r = self.centres[i], float(self.radii[i])
        worst = max(0.0, (r - float(c[-1])) / r)
        near = np.flatnonzero(self.in_scene[:i])
        if near.size:
            gap = self.radii[near] + r - self.index.distance(self.centres[near], c)
            worst = max(worst, float((gap / np.minimum(self.radii[near], r)).max()))
        return worst
