"""The settled grains of a DEM replay: where a drop starts, the surface, the buried band.

Grains are held in the replays' index of settled grains (`GrainIndex`, 2D and 3D), which
gives the exact start height of a drop.
The surface is the lowest column top over square (2D: interval) columns at least one
largest diameter wide; grains whose top lies more than a depth below it are buried.
"""

from __future__ import annotations

import heapq
import math

import numpy as np

from porepack.domain import Domain
from porepack.engines.grain_index import GrainIndex

__all__ = ["Band", "fall_height"]


def fall_height(
    domain: Domain, centres: np.ndarray, radii: np.ndarray, drop: np.ndarray, r: float
) -> float:
    """Centre height where a vertical fall at horizontal point ``drop`` first touches one
    of the grains ``centres`` ``(n, dim)`` (minimum image), or the floor: the formula of
    `GrainIndex.start_height` over given grains (the dynamic ones of a collective run)."""
    if radii.size == 0:
        return r
    d = domain.minimum_image(centres[:, :-1] - drop)
    rho2 = (d * d).sum(axis=1)
    reach = (radii + r) ** 2
    hit = rho2 < reach
    if not hit.any():
        return r
    return max(r, float(np.max(centres[hit, -1] + np.sqrt(reach[hit] - rho2[hit]))))


class Band:
    """Settled grains on a periodic ``domain`` (a strip or a box in scene units).

    Grains are numbered from 0 in the order they are added; centres are ``(dim,)`` with
    the height last.
    """

    def __init__(self, *, domain: Domain, rmax: float) -> None:
        self.domain = domain
        self.dim = dim = domain.dim
        self.width = float(domain.width)
        self.index = GrainIndex(domain=domain, rmax=float(rmax))
        ncols = max(1, int(self.width // (2.0 * rmax)))
        self._colw = self.width / ncols
        self.tops = np.zeros((ncols,) * (dim - 1))
        self._heap: list[tuple[float, int]] = []
        self.centres = np.zeros((64, dim))
        self.radii = np.zeros(64)
        self.in_scene = np.zeros(64, dtype=bool)
        self.n = 0

    def start_height(self, drop: np.ndarray, r: float) -> float:
        """Centre height where a vertical fall at horizontal point ``drop`` first touches
        a settled grain or the floor (minimum image)."""
        return self.index.start_height(tuple(float(c) for c in drop), r)

    def add(self, centre: np.ndarray, r: float) -> int:
        """Record a settled grain (its centre wrapped into the domain); returns its number."""
        i = self.n
        if i >= self.radii.size:
            grow = 2 * self.radii.size
            self.centres = np.resize(self.centres, (grow, self.dim))
            self.radii = np.resize(self.radii, grow)
            self.in_scene = np.resize(self.in_scene, grow)
        centre = np.array(centre, dtype=float)
        centre[:-1] = self.domain.wrap(centre[:-1])
        self.centres[i] = centre
        self.radii[i] = r
        self.in_scene[i] = True
        self.n += 1
        self.index.store(i, tuple(float(c) for c in centre), r)
        top = self.raise_columns(centre, r)
        heapq.heappush(self._heap, (top, i))
        return i

    def raise_columns(self, centre: np.ndarray, r: float) -> float:
        """Raise the tops of the columns a grain at ``centre`` covers to its top; the top."""
        top = float(centre[-1]) + r
        cells = [
            range(math.floor((c - r) / self._colw), math.floor((c + r) / self._colw) + 1)
            for c in centre[:-1]
        ]
        n = self.tops.shape[0]
        for key in np.stack(np.meshgrid(*cells, indexing="ij"), -1).reshape(-1, self.dim - 1):
            cell = tuple(int(k) % n for k in key)
            self.tops[cell] = max(self.tops[cell], top)
        return top

    def surface(self) -> float:
        """The lowest column top."""
        return float(self.tops.min())

    def pop_buried(self, depth: float) -> list[int]:
        """Grains whose top lies more than ``depth`` below the surface, out of the scene."""
        limit = self.surface() - depth
        out: list[int] = []
        while self._heap and self._heap[0][0] < limit:
            _, i = heapq.heappop(self._heap)
            self.in_scene[i] = False
            out.append(i)
        return out

    def near(self, point: np.ndarray, reach: float, floor: float) -> np.ndarray:
        """Grains of the band whose centre lies within ``reach`` of horizontal ``point``
        (minimum image) and whose top lies above height ``floor``."""
        idx = np.flatnonzero(self.in_scene[: self.n])
        c = self.centres[idx]
        d = self.domain.minimum_image(c[:, :-1] - point)
        keep = ((d * d).sum(axis=1) < reach * reach) & (c[:, -1] + self.radii[idx] > floor)
        return idx[keep]

    def worst_overlap(self, i: int) -> float:
        """Largest overlap of grain ``i`` with an earlier grain of the scene or the floor,
        relative to the smaller radius."""
        c, r = self.centres[i], self.radii[i]
        worst = max(0.0, (r - float(c[-1])) / r)
        near = np.flatnonzero(self.in_scene[:i])
        if near.size:
            d = self.centres[near] - c
            d[:, :-1] = self.domain.minimum_image(d[:, :-1])
            gap = self.radii[near] + r - np.sqrt((d * d).sum(axis=1))
            rel = gap / np.minimum(self.radii[near], r)
            worst = max(worst, float(rel.max()))
        return worst
