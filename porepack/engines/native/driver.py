"""The chunk loop of the native drivers: a stream fed block by block to a compiled kernel.

The disk driver (`porepack.engines.native.deposit`) and the sphere driver
(`porepack.engines.native.spheres`) hand their kernel one stream block at a time, grow the
grain arrays, the neighbour grid or the path record when the kernel asks for room, and
stop by the kernel's status. What differs, the kernel call, how the grid grows and the
message of a failed grain, each driver passes in.
"""

from __future__ import annotations

from collections.abc import Callable
from types import ModuleType
from typing import ClassVar

import numpy as np

from porepack.errors import DepositionError
from porepack.packing import StopReason
from porepack.stream import BLOCK_SIZE

__all__ = [
    "CHUNK",
    "ChunkSource",
    "GrowableState",
    "Progress",
    "frozen",
    "run_chunks",
]

#: Particles handed to the kernel per call: one stream block.
CHUNK = BLOCK_SIZE

ChunkSource = Callable[[int, int], tuple[np.ndarray, ...]]
#: Called with the number of grains deposited so far after every chunk (for progress bars).
Progress = Callable[[int], None]
#: ``deposit(chunk, n) -> (n, status, consumed, need)``: one kernel call on a chunk, with
#: ``n`` grains deposited before it (``need``: the grid rows or layers asked for).
Deposit = Callable[[tuple[np.ndarray, ...], int], tuple[int, int, int, int]]
#: ``grow_grid(chunk, consumed, need)``: make room in the grid for grain ``consumed``.
GrowGrid = Callable[[tuple[np.ndarray, ...], int, int], None]
#: ``failure(status, i, chunk, j)``: the error of stream particle ``i`` (``chunk`` row ``j``).
Failure = Callable[[int, int, tuple[np.ndarray, ...], int], DepositionError]


class GrowableState:
    """Grain arrays that grow keeping their first rows, and a path record that grows.

    A subclass (a dataclass) names its per-grain arrays in ``ARRAYS`` (the first one's
    length is the capacity) and has the fields ``rec`` and ``nrec``.
    """

    ARRAYS: ClassVar[tuple[str, ...]]
    rec: np.ndarray
    nrec: int

    @property
    def capacity(self) -> int:
        """Rows of the grain arrays."""
        return int(getattr(self, self.ARRAYS[0]).shape[0])

    def reserve(self, n: int, capacity: int) -> None:
        """Grow the grain arrays to ``capacity`` keeping the first ``n`` entries."""
        if capacity <= self.capacity:
            return
        for name in self.ARRAYS:
            old = getattr(self, name)
            new = np.empty((capacity, *old.shape[1:]), dtype=old.dtype)
            new[:n] = old[:n]
            setattr(self, name, new)

    def grow_record(self, rows: int) -> None:
        """Give the path record at least ``rows`` rows (twice as many as now, or more)."""
        grown = np.empty((max(2 * self.rec.shape[0], rows), self.rec.shape[1]))
        grown[: self.nrec] = self.rec[: self.nrec]
        self.rec = grown


def frozen(a: np.ndarray) -> np.ndarray:
    """A read-only copy of ``a``."""
    out = np.array(a, copy=True)
    out.setflags(write=False)
    return out


def run_chunks(
    source: ChunkSource,
    state: GrowableState,
    kernel: ModuleType,
    deposit: Deposit,
    grow_grid: GrowGrid,
    failure: Failure,
    *,
    length: int | None,
    limit: int,
    max_grains: int,
    progress: Progress | None,
) -> tuple[int, StopReason]:
    """Feed ``source`` to the kernel chunk by chunk; returns ``(n, stop reason)``.

    ``kernel`` is the kernel module (its ``STATUS_*`` codes); the loop grows ``state``
    (up to ``limit`` grains) and the path record when the kernel asks for room and raises
    ``failure(...)`` on a failed grain.
    """
    n = 0
    taken = 0
    while True:
        count = CHUNK if length is None else min(CHUNK, length - taken)
        count = min(count, max_grains - n)
        if count <= 0:
            return n, ("stream_end" if taken == length else "max_grains")
        chunk = source(taken, count)
        if n + count > state.capacity:
            state.reserve(n, min(limit, max(2 * state.capacity, n + count)))
        n, status, consumed, need = deposit(chunk, n)
        taken += consumed
        if status == kernel.STATUS_GRID:  # rare: a grain above its grid; it goes again
            grow_grid(chunk, consumed, need)
            continue
        if status == kernel.STATUS_PATHS:  # the path record is full; the grain goes again
            state.grow_record(2 * state.rec.shape[0])
            continue
        if progress is not None:
            progress(n)
        if status == kernel.STATUS_HEIGHT:
            return n, "height"
        if status == kernel.STATUS_MAX_GRAINS:
            return n, "max_grains"
        if status < 0:
            raise failure(status, taken - 1, chunk, consumed - 1)
