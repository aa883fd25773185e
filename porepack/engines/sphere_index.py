"""The settled spheres of a 3D replay (Bullet, MuJoCo), indexed by column.

Both 3D replays keep the settled spheres of their band in scene units: centres and radii
grown by doubling, a map from square columns (at least one largest diameter wide) to the
spheres whose centre lies in them, the highest top of every column, and a heap of the
static pieces by their top so the buried ones can be popped (`pop_buried`). From these
come the exact start height of a drop and the spheres near a point (minimum image in x and
y).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["SphereIndex", "moved", "wrap_point"]


def wrap_point(v: float, width: float) -> float:
    """``v`` moved into ``[0, width)`` by whole periods."""
    v = float(v) % width
    return 0.0 if v >= width else v


def moved(a: Any, b: Any, width: float) -> float:
    """Distance between two centres (minimum image in x and y)."""
    half = 0.5 * width
    dx = (a[0] - b[0] + half) % width - half
    dy = (a[1] - b[1] + half) % width - half
    return math.sqrt(dx * dx + dy * dy + (a[2] - b[2]) ** 2)


@dataclass(kw_only=True)
class SphereIndex:
    """Settled spheres in a periodic box of side ``width`` (scene units), by column.

    Call `setup_columns` once ``width`` and ``rmax`` are set.
    """

    width: float  # scaled
    rmax: float  # scaled
    # settled spheres, scaled: current centres and radii (grown by doubling)
    pos: np.ndarray = field(default_factory=lambda: np.zeros((64, 3)))
    rad: np.ndarray = field(default_factory=lambda: np.zeros(64))
    cells: dict[tuple[int, int], set[int]] = field(default_factory=dict)
    heap: list[tuple[float, int]] = field(default_factory=list)
    coltop: np.ndarray = field(default_factory=lambda: np.zeros((1, 1)))
    colw: float = 1.0

    def setup_columns(self) -> None:
        """Square columns at least one largest diameter wide, all tops at the floor."""
        ncols = max(1, int(self.width // (2.0 * self.rmax)))
        self.colw = self.width / ncols
        self.coltop = np.zeros((ncols, ncols))

    def store(self, i: int, centre: tuple[float, float, float], r: float) -> None:
        """Record settled sphere ``i``: its centre, radius, column and column tops."""
        if i >= self.rad.size:
            grow = max(2 * self.rad.size, i + 1)
            self.pos = np.resize(self.pos, (grow, 3))
            self.rad = np.resize(self.rad, grow)
        x, y, z = centre
        self.pos[i] = centre
        self.rad[i] = r
        self.cells.setdefault(self._cell(x, y), set()).add(i)
        self._raise_columns(x, y, r, z + r)

    def _cell(self, x: float, y: float) -> tuple[int, int]:
        n = self.coltop.shape[0]
        return int(x // self.colw) % n, int(y // self.colw) % n

    def _near(self, x: float, y: float, reach: float = 0.0) -> Iterator[int]:
        """Settled spheres in the scene whose column lies within ``reach`` of ``(x, y)``'s
        column (at least one column around it)."""
        n = self.coltop.shape[0]
        cx, cy = self._cell(x, y)
        k = max(1, math.ceil(reach / self.colw))
        seen: set[tuple[int, int]] = set()
        for a in range(-k, k + 1):
            for b in range(-k, k + 1):
                key = ((cx + a) % n, (cy + b) % n)
                if key in seen:
                    continue
                seen.add(key)
                yield from self.cells.get(key, ())

    def start_height(self, x: float, y: float, r: float) -> float:
        """Centre height where a vertical fall at ``(x, y)`` first touches the pack."""
        idx = np.fromiter(self._near(x, y), dtype=np.int64)
        if idx.size == 0:
            return r
        half = 0.5 * self.width
        p = self.pos[idx]
        dx = np.mod(p[:, 0] - x + half, self.width) - half
        dy = np.mod(p[:, 1] - y + half, self.width) - half
        reach = (self.rad[idx] + r) ** 2
        d2 = dx * dx + dy * dy
        hit = d2 < reach
        if not hit.any():
            return r
        return max(r, float(np.max(p[hit, 2] + np.sqrt(reach[hit] - d2[hit]))))

    def _raise_columns(self, x: float, y: float, r: float, top: float) -> None:
        n = self.coltop.shape[0]
        lo_x, hi_x = math.floor((x - r) / self.colw), math.floor((x + r) / self.colw)
        lo_y, hi_y = math.floor((y - r) / self.colw), math.floor((y + r) / self.colw)
        for a in range(lo_x, hi_x + 1):
            for b in range(lo_y, hi_y + 1):
                if self.coltop[a % n, b % n] < top:
                    self.coltop[a % n, b % n] = top
