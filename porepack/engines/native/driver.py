"""The native driver: a stream fed block by block to the kernel of its dimension.

One loop for disks and spheres: it hands the kernel of the spec
(`porepack.engines.native.dimensions`) one stream block at a time, grows the grain arrays,
the neighbour grid or the path rows when the kernel asks for room, stops by the kernel's
status (`porepack.engines.native.codes`) and builds the pack and its paths.

Lengths far from 1 (radii of ``1e-300`` or ``1e300``) are deposited in the scaled units
``2**-e`` of `porepack.psd.scale.length_exponent` and the centres scaled back, bit for bit
(the rule is scale-free and a power of two scales floats exactly); ``e`` is 0, and nothing
is scaled, whenever every length lies in ``[2**-128, 2**128]``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np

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
from porepack.paths import Paths, drop_heights
from porepack.psd import PSD
from porepack.psd.scale import length_exponent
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
    """A finished deposition: its spec, state, grain count, stop reason and the exponent
    ``e`` of the units ``2**-e`` it was deposited in (0: the lengths as given)."""

    def __init__(
        self, spec: Spec, state: GrowableState, n: int, stop: StopReason, exponent: int = 0
    ) -> None:
        self.spec = spec
        self.state = state
        self.n = n
        self.stop = stop
        self.exponent = exponent

    def _pack(
        self, domain: Domain, height: float, psd: PSD | None, seed: int | None, exponent: int
    ) -> Packing:
        state, n = self.state, self.n
        columns = {
            name: read_only_copy(np.ldexp(a, exponent) if exponent else a)
            for name, a in self.spec.columns(state, n).items()
        }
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

    def packing(self, domain: Domain, height: float, psd: PSD | None, seed: int | None) -> Packing:
        """The pack of the deposited grains, in the units of ``domain``."""
        return self._pack(domain, height, psd, seed, -self.exponent)

    def paths(self, packing: Packing) -> Paths:
        """The recorded paths of ``packing`` (a run with ``paths=True``)."""
        e = self.exponent
        if e == 0:
            return self.spec.paths(self.state, packing)
        scaled_domain = self.spec.domain(math.ldexp(packing.width, e), packing.boundary)
        scaled = self._pack(scaled_domain, math.ldexp(packing.height, e), None, packing.seed, 0)
        found = self.spec.paths(self.state, scaled)
        # the first fall of a grain starts d_max above the tops before it, and d_max is the
        # PSD's (the scaled pack has none): give those starts the drop heights of `packing`
        begun = np.flatnonzero(found.offsets[:-1] < found.offsets[1:])
        first = found.offsets[begun]
        start = np.ldexp(found.start, -e)
        dropped = (
            found.start[first, -1] == drop_heights(scaled.heights, scaled.r, scaled.d_max)[begun]
        )
        start[first[dropped], -1] = drop_heights(packing.heights, packing.r, packing.d_max)[
            begun[dropped]
        ]
        return dataclasses.replace(
            found, width=packing.width, start=start, end=np.ldexp(found.end, -e),
            centre=np.ldexp(found.centre, -e), radius=np.ldexp(found.radius, -e),
        )  # fmt: skip


def _scaled_source(source: ChunkSource, exponent: int) -> ChunkSource:
    """``source`` with its length columns (all but the last, `Chunk`) times ``2**exponent``."""
    if exponent == 0:
        return source

    def scaled(start: int, count: int) -> Chunk:
        chunk = source(start, count)
        return (*(np.ldexp(c, exponent) for c in chunk[:-1]), chunk[-1])

    return scaled


def run(
    spec: Spec,
    source: ChunkSource,
    *,
    domain: Domain,
    length: int | None,
    rmin: float,
    rmax: float,
    radii: np.ndarray,
    height: float,
    max_grains: int,
    cell_width: float | None,
    progress: Progress | None = None,
    paths: bool = False,
) -> Run:
    """Deposit ``source`` (``length`` particles, None: endless) on ``domain``.

    ``rmin``, ``rmax`` and ``radii`` (a sample whose mean area or volume is the grains')
    size the first allocation and the grid; ``paths`` records every grain's path. Stops at
    the first grain above ``height``, after ``max_grains`` grains or at the end of the
    source. Lengths far from 1 are deposited in scaled units (the module docstring);
    `porepack.errors.InputError` if no power of two brings them near 1 together.
    """
    if cell_width is not None:
        cell_width = check_positive("cell_width", cell_width)
    # a height above every top max_grains grains can reach stops nothing: clamp it, so a
    # "no limit" height such as 1e300 needs no scaling
    reach = min(height, 2.0 * rmax * max_grains)
    e = length_exponent(rmin, rmax, domain.width, reach)
    if e != 0:
        domain = spec.domain(math.ldexp(domain.width, e), domain.boundary)
        rmin, rmax, height = math.ldexp(rmin, e), math.ldexp(rmax, e), math.ldexp(reach, e)
        radii = np.ldexp(radii, e)
        source = _scaled_source(source, e)
        if cell_width is not None:
            cell_width = math.ldexp(cell_width, e)
    limit = max_grains if length is None else min(max_grains, length)
    state = spec.new_state(
        domain, rmin=rmin, rmax=rmax, mean_size=spec.mean_size(radii), height=height,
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
            return Run(spec, state, n, "stream_end" if taken == length else "max_grains", e)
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
            return Run(spec, state, n, "height", e)
        if status == codes.STATUS_MAX_GRAINS:
            return Run(spec, state, n, "max_grains", e)
        if status < 0:
            raise spec.failure(status, taken - 1, chunk, consumed - 1)
