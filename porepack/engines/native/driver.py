"""The native driver: a stream fed block by block to the kernel of its dimension.

One loop for disks and spheres: it hands the kernel of the spec
(`porepack.engines.native.dimensions`) one stream block at a time, grows the grain arrays,
the neighbour grid or the path rows when the kernel asks for room, stops by the kernel's
status (`porepack.engines.native.codes`) and builds the pack and its paths.
"""

from __future__ import annotations

from collections.abc import Callable

from porepack.checks import check_positive
from porepack.domain import Domain
from porepack.engines.native import codes
from porepack.engines.native.dimensions import (
    Chunk,
    GrowableState,
    Spec,
    read_only_copy,
)
from porepack.packing import Packing, StopReason
from porepack.paths import Paths
from porepack.psd import PSD
from porepack.stream import BLOCK_SIZE

__all__ = ["CHUNK", "PATH_ROWS_PER_GRAIN", "ChunkSource", "Progress", "Run", "run"]

#: First size of the path rows, in rows per grain of the first allocation (they grow when
#: full).
PATH_ROWS_PER_GRAIN = 8

#: Particles handed to the kernel per call: one stream block.
CHUNK = BLOCK_SIZE

#: ``source(start, count)``: the stream's particles ``start`` to ``start + count``.
ChunkSource = Callable[[int, int], Chunk]
#: Called with the number of grains deposited so far after every chunk (for progress bars).
Progress = Callable[[int], None]


class Run:
    """A finished deposition: its spec, state, grain count and stop reason."""

    def __init__(self, spec: Spec, state: GrowableState, n: int, stop: StopReason) -> None:
        self.spec = spec
        self.state = state
        self.n = n
        self.stop = stop

    def packing(self, domain: Domain, height: float, psd: PSD | None, seed: int | None) -> Packing:
        """The pack of the deposited grains."""
        state, n = self.state, self.n
        columns = {name: read_only_copy(a) for name, a in self.spec.columns(state, n).items()}
        return Packing(
            **columns,
            support=read_only_copy(state.support[:n]),
            events=read_only_copy(state.events[:n]),
            width=domain.width,
            height=height,
            boundary=domain.boundary,
            psd=psd,
            seed=seed,
            stop=self.stop,
        )

    def paths(self, packing: Packing) -> Paths:
        """The recorded paths of ``packing`` (a run with ``paths=True``)."""
        return self.spec.paths(self.state, packing)


def run(
    spec: Spec,
    source: ChunkSource,
    *,
    domain: Domain,
    length: int | None,
    rmin: float,
    rmax: float,
    mean_size: float,
    height: float,
    max_grains: int,
    cell_width: float | None,
    progress: Progress | None = None,
    paths: bool = False,
) -> Run:
    """Deposit ``source`` (``length`` particles, None: endless) on ``domain``.

    ``rmin``, ``rmax`` and ``mean_size`` (area or volume) size the first allocation and the
    grid; ``paths`` records every grain's path. Stops at the first grain above ``height``,
    after ``max_grains`` grains or at the end of the source.
    """
    if cell_width is not None:
        cell_width = check_positive("cell_width", cell_width)
    limit = max_grains if length is None else min(max_grains, length)
    state = spec.new_state(
        domain, rmin=rmin, rmax=rmax, mean_size=mean_size, height=height,
        capacity_limit=limit, cell_width=cell_width,
    )  # fmt: skip
    if paths:
        state.grow_path_rows(max(1, PATH_ROWS_PER_GRAIN * state.capacity))
    n = 0
    taken = 0
    while True:
        count = CHUNK if length is None else min(CHUNK, length - taken)
        count = min(count, max_grains - n)
        if count <= 0:
            return Run(spec, state, n, "stream_end" if taken == length else "max_grains")
        chunk = source(taken, count)
        if n + count > state.capacity:
            state.reserve(n, min(limit, max(2 * state.capacity, n + count)))
        n, status, consumed, need = spec.deposit(state, chunk, n, domain, height, max_grains)
        taken += consumed
        if status == codes.STATUS_GRID:  # rare: a grain above its grid; it goes again
            spec.grow_grid(state, chunk, consumed, need)
            continue
        if status == codes.STATUS_PATHS:  # the path rows are full; the grain goes again
            state.grow_path_rows(2 * state.path_rows.shape[0])
            continue
        if progress is not None:
            progress(n)
        if status == codes.STATUS_HEIGHT:
            return Run(spec, state, n, "height")
        if status == codes.STATUS_MAX_GRAINS:
            return Run(spec, state, n, "max_grains")
        if status < 0:
            raise spec.failure(status, taken - 1, chunk, consumed - 1)
