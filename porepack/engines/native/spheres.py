"""Deposition of spheres: feed a particle stream through the sphere kernel into a `Packing`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from porepack.checks import check_max_grains, check_positive, check_sphere_sequence
from porepack.domain import Box
from porepack.engines.native import sphere_kernel as kernel
from porepack.engines.native.driver import (
    ChunkSource,
    GrowableState,
    Progress,
    frozen,
    run_chunks,
)
from porepack.engines.native.paths import Paths, sphere_paths
from porepack.errors import DepositionError, InputError
from porepack.packing import Packing, StopReason
from porepack.psd import PSD
from porepack.stream import ParticleStream

__all__ = [
    "deposit_sphere_sequence",
    "deposit_sphere_stream",
    "record_sphere_sequence",
    "record_sphere_stream",
]


@dataclass
class _Grid:
    """The neighbour grid of one size class: cell lists by layer and the top of each column."""

    head: np.ndarray
    coltop: np.ndarray
    cw: float
    rmax: float

    @classmethod
    def empty(cls, width: float, cw_min: float, rmax: float, layers: int) -> _Grid:
        ncols = max(1, int(width // cw_min))
        return cls(
            head=np.full((layers, ncols, ncols), -1, dtype=np.int32),
            coltop=np.full((ncols, ncols), -1, dtype=np.int64),
            cw=width / ncols,
            rmax=rmax,
        )

    def grow(self, layers: int) -> None:
        """Give the grid at least ``layers`` layers (twice as many as now, or more)."""
        old = self.head.shape[0]
        grown = np.full((max(2 * old, layers), *self.head.shape[1:]), -1, dtype=self.head.dtype)
        grown[:old] = self.head
        self.head = grown


@dataclass
class _State(GrowableState):
    """Growable kernel state: sphere rows ``x, y, z, r``, supports, event counts, the grid
    links, and the grids of the small and the large spheres."""

    ARRAYS = ("pos", "support", "events", "link")

    pos: np.ndarray
    support: np.ndarray
    events: np.ndarray
    link: np.ndarray
    small: _Grid
    large: _Grid
    rec: np.ndarray = field(default_factory=kernel.no_record)
    nrec: int = 0

    @classmethod
    def empty(cls, capacity: int, small: _Grid, large: _Grid) -> _State:
        return cls(
            pos=np.empty((capacity, 4)),
            support=np.empty((capacity, 3), dtype=np.int32),
            events=np.empty(capacity, dtype=np.int32),
            link=np.empty(capacity, dtype=np.int32),
            small=small,
            large=large,
        )


#: Radii above ``SPLIT * rmax`` go in the grid of the large spheres when the smallest
#: radius is below it: a search then reaches only ``r + SPLIT * rmax`` into the many
#: small spheres of a wide PSD.
SPLIT = 0.5


#: First size of the path record, in rows per grain of the first allocation (it grows
#: when full).
RECORD_ROWS_PER_GRAIN = 8


def _run(
    source: ChunkSource,
    *,
    length: int | None,
    rmin: float,
    rmax: float,
    mean_volume: float,
    box: Box,
    height: float,
    max_spheres: int,
    cell_width: float | None,
    progress: Progress | None = None,
    record: bool = False,
) -> tuple[int, StopReason, _State]:
    width = box.width
    if cell_width is not None:
        cell_width = check_positive("cell_width", cell_width)
    scale = 1.0 if cell_width is None else cell_width / (2.0 * rmax)
    # a dense pack (packing fraction 0.74) of the target height bounds the sphere count
    estimate = 0.75 * width * width * (height + 2.0 * rmax) / mean_volume + 16.0
    limit = max_spheres if length is None else min(max_spheres, length)
    capacity = max(16, int(min(float(limit), estimate)))

    def grid(r_class: float, count: int) -> _Grid:
        cw_min = 2.0 * r_class * scale
        layers = (height + 2.0 * rmax) / cw_min + 1.0
        cells = max(1, int(width // cw_min)) ** 2
        return _Grid.empty(width, cw_min, r_class, max(1, int(min(layers, count // cells + 2))))

    if rmin < SPLIT * rmax:
        small, large = grid(SPLIT * rmax, capacity), grid(rmax, capacity)
    else:
        small, large = grid(rmax, capacity), _Grid.empty(width, width, rmax, 1)
    state = _State.empty(capacity, small, large)
    if record:
        state.grow_record(max(1, RECORD_ROWS_PER_GRAIN * capacity))

    def deposit(chunk: tuple[np.ndarray, ...], n: int) -> tuple[int, int, int, int]:
        xs, ys, rs, thetas = chunk
        g0, g1 = state.small, state.large
        n, status, consumed, need, state.nrec = kernel.deposit_spheres_chunk(
            xs, ys, rs, thetas, state.pos, state.support,
            state.events, state.link, g0.head, g0.coltop, g1.head, g1.coltop, n, width,
            g0.cw, g0.rmax, g1.cw, g1.rmax, height, max_spheres, state.rec, state.nrec,
        )  # fmt: skip
        return n, status, consumed, need

    def grow_grid(chunk: tuple[np.ndarray, ...], consumed: int, need: int) -> None:
        g0, g1 = state.small, state.large
        (g1 if chunk[2][consumed] > g0.rmax else g0).grow(need)

    def failure(status: int, i: int, chunk: tuple[np.ndarray, ...], j: int) -> DepositionError:
        xs, ys, rs, _ = chunk
        what = (
            f"took more than {kernel.MAX_EVENTS} events"
            if status == kernel.STATUS_EVENTS
            else "met a degenerate contact or ended at a non-finite position"
        )
        return DepositionError(
            f"sphere {i} (x={float(xs[j])!r}, y={float(ys[j])!r}, r={float(rs[j])!r}) "
            f"{what}; this is a bug: please report it with the stream that reproduces it"
        )

    n, stop = run_chunks(
        source, state, kernel, deposit, grow_grid, failure,
        length=length, limit=limit, max_grains=max_spheres, progress=progress,
    )  # fmt: skip
    return n, stop, state


def _packing(
    n: int,
    stop: StopReason,
    state: _State,
    box: Box,
    height: float,
    psd: PSD | None,
    seed: int | None,
) -> Packing:
    return Packing(
        x=frozen(state.pos[:n, 0]),
        y=frozen(state.pos[:n, 1]),
        z=frozen(state.pos[:n, 2]),
        r=frozen(state.pos[:n, 3]),
        support=frozen(state.support[:n]),
        events=frozen(state.events[:n]),
        width=box.width,
        height=height,
        psd=psd,
        seed=seed,
        stop=stop,
    )


def deposit_sphere_stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None = None,
    cell_width: float | None = None,
    progress: Progress | None = None,
) -> Packing:
    """Deposit a stream of spheres in its box until a sphere ends above ``height``.

    Parameters
    ----------
    stream : ParticleStream
        The particles over a `porepack.domain.Box`, with a PSD weighted for spheres.
    height : float
        Target height: the first sphere whose centre ends above it is the last one.
    max_grains : int, optional
        Stop after this many spheres (the name is shared with the disk engine).
    cell_width : float, optional
        Neighbour-grid cell width (at least the largest diameter, the default); it
        changes only the speed, never the pack.
    progress : callable, optional
        Called with the number of spheres deposited so far after every block of 4096.
    """
    return _sphere_stream(
        stream, height=height, max_grains=max_grains, cell_width=cell_width, progress=progress
    )[0]


def record_sphere_stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None = None,
    progress: Progress | None = None,
) -> tuple[Packing, Paths]:
    """Deposit a stream of spheres as `deposit_sphere_stream` does and record every path.

    The pack is the same bit for bit; the paths are the exact falls, arcs and settles of
    each sphere (`porepack.engines.native.paths`).
    """
    packing, state = _sphere_stream(
        stream, height=height, max_grains=max_grains, cell_width=None, progress=progress,
        record=True,
    )  # fmt: skip
    return packing, _sphere_paths(packing, state)


def _sphere_paths(packing: Packing, state: _State) -> Paths:
    assert packing.z is not None
    return sphere_paths(
        state.rec[: state.nrec], packing.z, packing.r, width=packing.width, d_max=packing.d_max
    )


def _sphere_stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None,
    cell_width: float | None,
    progress: Progress | None,
    record: bool = False,
) -> tuple[Packing, _State]:
    box = stream.domain
    if not isinstance(box, Box):
        raise InputError(f"the sphere rule deposits in a box, not on a {box.kind}")
    height = check_positive("height", height)
    limit = check_max_grains(max_grains)
    psd = stream.psd
    box.check_width(2.0 * psd.rmax)
    # E[r^3] from 256 quantiles: only sizes the first allocation
    mean_volume = 4.0 / 3.0 * math.pi * float(np.mean(psd.ppf((np.arange(256) + 0.5) / 256) ** 3))
    n, stop, state = _run(
        stream.take,
        length=None,
        rmin=psd.rmin,
        rmax=psd.rmax,
        mean_volume=mean_volume,
        box=box,
        height=height,
        max_spheres=limit,
        cell_width=cell_width,
        progress=progress,
        record=record,
    )
    return _packing(n, stop, state, box, height, psd, stream.seed), state


def deposit_sphere_sequence(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    theta: np.ndarray | None = None,
    *,
    width: float,
    height: float,
    max_grains: int | None = None,
    cell_width: float | None = None,
    progress: Progress | None = None,
) -> Packing:
    """Deposit a given sequence of drop points ``(x, y)`` and radii ``r`` in a box.

    Deposition ends at the first sphere above ``height``, after ``max_grains`` spheres, or
    when the sequence runs out (``stop == "stream_end"``). ``theta`` (radians, 0 by
    default) is the direction in which a sphere that lands exactly on top of another, or
    on the top of a groove, leaves that balance.

    Examples
    --------
    >>> import numpy as np
    >>> p = deposit_sphere_sequence(np.array([4.0]), np.array([4.0]), np.array([1.0]),
    ...                             width=10.0, height=5.0)
    >>> p.stop, p.z.tolist(), p.support.tolist()
    ('stream_end', [1.0], [[-1, -3, -3]])
    """
    return _sphere_sequence(
        x, y, r, theta, width=width, height=height, max_grains=max_grains,
        cell_width=cell_width, progress=progress,
    )[0]  # fmt: skip


def record_sphere_sequence(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    theta: np.ndarray | None = None,
    *,
    width: float,
    height: float,
    max_grains: int | None = None,
) -> tuple[Packing, Paths]:
    """Deposit a given sequence as `deposit_sphere_sequence` does and record every path."""
    packing, state = _sphere_sequence(
        x, y, r, theta, width=width, height=height, max_grains=max_grains, cell_width=None,
        progress=None, record=True,
    )  # fmt: skip
    return packing, _sphere_paths(packing, state)


def _sphere_sequence(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    theta: np.ndarray | None,
    *,
    width: float,
    height: float,
    max_grains: int | None,
    cell_width: float | None,
    progress: Progress | None,
    record: bool = False,
) -> tuple[Packing, _State]:
    box = Box(check_positive("width", width))
    height = check_positive("height", height)
    limit = check_max_grains(max_grains)
    xs, ys, rs, ths = check_sphere_sequence(x, y, r, theta, width=box.width)
    rmax = float(rs.max())
    box.check_width(2.0 * rmax)

    def source(start: int, count: int) -> tuple[np.ndarray, ...]:
        end = start + count
        return xs[start:end], ys[start:end], rs[start:end], ths[start:end]

    n, stop, state = _run(
        source,
        length=xs.size,
        rmin=float(rs.min()),
        rmax=rmax,
        mean_volume=4.0 / 3.0 * math.pi * float(np.mean(rs**3)),
        box=box,
        height=height,
        max_spheres=limit,
        cell_width=cell_width,
        progress=progress,
        record=record,
    )
    return _packing(n, stop, state, box, height, None, None), state
