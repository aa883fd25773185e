"""The settled grains of a physics replay, indexed by column, in 2D and 3D alike.

A replay keeps its settled grains in scene units: centres and radii (grown by doubling),
which of them are still in the band, the highest top of every column (columns at least one
largest diameter wide: intervals of the strip in 2D, squares of the box in 3D) and of the
whole pack, and a heap of ``(top, key)`` entries from which the pieces buried below the
band are popped (`GrainIndex.buried`). The exact start height of a drop
(`GrainIndex.start_height`) comes from the band's grains near the drop point, found by
the one neighbour search (`porepack.neighbours.neighbours_of`).

Every periodic image goes through the domain (`porepack.domain`): differences through its
``minimum_image``, ghosts through its ``ghost_copies``, coordinates through ``wrap``. The
domain given is in scene units (the stream's domain with its width divided by the unit).
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porepack.domain import Domain, minimum_image, minimum_image_mod, wrap
from porepack.neighbours import neighbours_of

__all__ = [
    "GrainIndex",
    "Point",
    "fall_height",
    "image_shifts",
    "minimum_image_exact",
    "wrap_coordinate",
]

#: A centre or a horizontal point: a tuple of coordinates or a row of an array.
Point = Sequence[float] | np.ndarray


def wrap_coordinate(domain: Domain, v: float) -> float:
    """Horizontal coordinate ``v`` moved into ``[0, L)`` of a periodic domain (unchanged
    with walls), by the domain's scalar `porepack.domain.wrap`."""
    return float(wrap(float(v), domain.width, domain.periodic))


def minimum_image_exact(domain: Domain, d: np.ndarray) -> np.ndarray:
    """Horizontal differences ``d`` (any shape) as minimum images, element by element with
    the domain's scalar `porepack.domain.minimum_image` (a difference within half a period
    comes back unchanged, to the bit)."""
    w, periodic = domain.width, domain.periodic
    flat = [minimum_image(float(v), w, periodic) for v in np.asarray(d, dtype=float).ravel()]
    return np.asarray(flat, dtype=float).reshape(np.shape(d))


def image_shifts(
    domain: Domain, points: np.ndarray, reach: np.ndarray
) -> list[list[tuple[float, ...]]]:
    """For each horizontal point (rows of ``points``, shape ``(n, dim - 1)``) the shifts of
    its periodic images within ``reach`` of a seam, from the domain's ``ghost_copies``.

    Each grain's list starts with the grain itself (all zeros), then its ghosts in the order
    ``ghost_copies`` gives them; a shift is ``0`` or ``+-L`` along each horizontal axis.
    """
    points = np.asarray(points, dtype=float)
    n = points.shape[0]
    # the height slot of ghost_copies carries each grain's row, so copies find their owner
    copies: Any = domain.ghost_copies  # (*horizontal, height, r) in either dimension
    *coords, owner, _ = copies(*points.T, np.arange(n, dtype=float), reach)
    rows = owner.astype(np.int64)
    shifts = np.sign(np.column_stack(coords) - points[rows]) * domain.width
    out: list[list[tuple[float, ...]]] = [[] for _ in range(n)]
    for row, shift in zip(rows.tolist(), shifts.tolist(), strict=True):
        out[row].append(tuple(shift))
    return out


def fall_height(
    domain: Domain, centres: np.ndarray, radii: np.ndarray, point: Point, r: float
) -> float:
    """Centre height where a grain of radius ``r`` falling vertically at ``point`` (its
    horizontal coordinates) first touches one of the grains ``centres`` ``(n, dim)`` of
    radii ``radii`` (minimum image), or the floor: ``max z_j + sqrt((r + r_j)^2 -
    rho_j^2)`` over ``rho_j < r + r_j``, never below ``r``. `GrainIndex.start_height`
    applies it to the band near the point; a DEM applies it to its moving grains too."""
    if radii.size == 0:
        return r
    h = domain.dim - 1
    d = np.asarray(domain.minimum_image(centres[:, :h] - np.asarray(point[:h], dtype=float)))
    reach = (radii + r) ** 2
    d2 = d[:, 0] * d[:, 0]
    for k in range(1, h):
        d2 = d2 + d[:, k] * d[:, k]
    hit = d2 < reach
    if not hit.any():
        return r
    return max(r, float(np.max(centres[hit, -1] + np.sqrt(reach[hit] - d2[hit]))))


@dataclass(kw_only=True)
class GrainIndex:
    """Settled grains in a domain (scene units), by column.

    Parameters
    ----------
    domain : Strip or Box
        The domain in scene units: periodic sides wrap the columns, walls bound them.
    rmax : float
        The largest radius (scene units); a column is at least ``2 rmax`` wide.
    """

    domain: Domain
    rmax: float
    pos: np.ndarray = field(init=False)
    rad: np.ndarray = field(default_factory=lambda: np.zeros(64))
    in_band: np.ndarray = field(default_factory=lambda: np.zeros(64, dtype=bool))
    heap: list[tuple[float, int]] = field(default_factory=list)
    coltop: np.ndarray = field(init=False)
    colw: float = field(init=False)
    ncols: int = field(init=False)
    top: float = 0.0
    count: int = 0

    def __post_init__(self) -> None:
        dim = self.domain.dim
        self.pos = np.zeros((self.rad.size, dim))
        self.ncols = max(1, int(self.domain.width // (2.0 * self.rmax)))
        self.colw = self.domain.width / self.ncols
        self.coltop = np.zeros((self.ncols,) * (dim - 1))

    @property
    def horizontal(self) -> int:
        """Number of horizontal axes (1 on a strip, 2 in a box)."""
        return self.domain.dim - 1

    def store(self, i: int, centre: Point, r: float) -> None:
        """Record settled grain ``i`` (grains come in order) at ``centre``, or move it there
        if it is stored already: its centre, radius, column tops and the pack top."""
        if i >= self.count:
            if i >= self.rad.size:
                grow = max(2 * self.rad.size, i + 1)
                self.pos = np.resize(self.pos, (grow, self.domain.dim))
                self.rad = np.resize(self.rad, grow)
                self.in_band = np.resize(self.in_band, grow)
            self.rad[i] = r
            self.in_band[i] = True
            self.count = i + 1
        self.pos[i] = centre
        self.raise_columns(centre, r)

    def cell(self, centre: Point) -> tuple[int, ...]:
        """The column of a centre (its horizontal coordinates; the height is ignored)."""
        n, h = self.ncols, self.colw
        return tuple(int(centre[k] // h) % n for k in range(self.horizontal))

    def discard(self, i: int) -> None:
        """Grain ``i`` left the band: no start height meets it any more (its centre is kept)."""
        self.in_band[i] = False

    def _axis(self, lo: int, hi: int) -> list[int]:
        """Columns ``lo..hi`` of one axis: wrapped on periodic sides, clipped at walls."""
        n = self.ncols
        if self.domain.periodic:
            return [c % n for c in range(lo, hi + 1)]
        return [c for c in range(lo, hi + 1) if 0 <= c < n]

    def raise_columns(self, centre: Point, r: float) -> None:
        """Raise every column the grain at ``centre`` overlaps to its top, and the pack top."""
        top = float(centre[-1]) + r
        self.top = max(self.top, top)
        w = self.colw
        axes = [
            self._axis(math.floor((centre[k] - r) / w), math.floor((centre[k] + r) / w))
            for k in range(self.horizontal)
        ]
        for col in itertools.product(*axes):
            if self.coltop[col] < top:
                self.coltop[col] = top

    def near(self, point: Point, r: float) -> np.ndarray:
        """The grains of the band a grain of radius ``r`` falling at ``point`` (its
        horizontal coordinates) can meet: horizontal distance at most ``r + rmax``."""
        band = np.flatnonzero(self.in_band[: self.count])
        if band.size == 0:
            return band
        where = np.zeros((1, self.domain.dim))
        where[0, : self.horizontal] = point[: self.horizontal]
        found = neighbours_of(where, self.pos[band], self.domain, r + self.rmax, horizontal=True)
        return band[found[0]]

    def start_height(self, point: Point, r: float) -> float:
        """Centre height where a vertical fall at ``point`` first touches the pack or the
        floor (a grain beside a smaller one never starts below the floor)."""
        idx = self.near(point, r)
        return fall_height(self.domain, self.pos[idx], self.rad[idx], point, r)

    def push(self, top: float, key: int) -> None:
        """Enter a piece (a grain, or a body of several) whose highest top is ``top``."""
        heapq.heappush(self.heap, (top, key))

    def buried(self, depth: float) -> Iterator[int]:
        """Pop, lowest first, the keys of the pieces whose top lies more than ``depth``
        largest diameters (``2 rmax``) below the lowest column top; ``inf`` buries none."""
        if math.isinf(depth):
            return
        limit = self.below_surface(depth)
        heap = self.heap
        while heap and heap[0][0] < limit:
            yield heapq.heappop(heap)[1]

    def below_surface(self, depth: float) -> float:
        """The height ``depth`` largest diameters below the lowest column top."""
        return float(self.coltop.min()) - depth * 2.0 * self.rmax

    def point_distance(self, a: Point, b: Point) -> float:
        """Distance between two centres, minimum image across periodic sides: `distance`
        of one pair, to the bit, without arrays."""
        h = self.horizontal
        w, periodic = self.domain.width, self.domain.periodic
        total = 0.0
        for k in range(h):
            d = float(a[k]) - float(b[k])
            if periodic:
                d = minimum_image_mod(d, w)
            total += d * d
        return math.sqrt(total + (float(a[h]) - float(b[h])) ** 2)

    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Distances between centres ``a`` and ``b`` (rows, shape ``(n, dim)``), minimum
        image across periodic sides."""
        d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        h = self.horizontal
        d[:, :h] = np.asarray(self.domain.minimum_image(d[:, :h]))
        d2 = d[:, 0] * d[:, 0]
        for k in range(1, h):
            d2 = d2 + d[:, k] * d[:, k]
        # the height difference is squared by pow, as the replays' rest test always did
        # (``v ** 2`` and ``v * v`` differ in the last bit now and then)
        dz2 = np.array([v**2 for v in d[:, h].tolist()], dtype=float)
        return np.asarray(np.sqrt(d2 + dz2))
