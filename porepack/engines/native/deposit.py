"""Deposition: feed a particle stream through the compiled kernel into a `Packing`.

Disks on a strip go through the disk kernel here; spheres in a box through the sphere
kernel (`porepack.engines.native.spheres`). `deposit_stream`, `simulate` and
`simulate_psd` serve both, by the stream's domain or by ``dim``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from porepack.checks import check_max_grains, check_positive, check_seed, check_sequence
from porepack.domain import Box, Strip
from porepack.engines.native import kernel as kernel
from porepack.engines.native.driver import (
    ChunkSource,
    GrowableState,
    Progress,
    frozen,
    run_chunks,
)
from porepack.engines.native.paths import Paths, disk_paths
from porepack.engines.native.spheres import (
    deposit_sphere_sequence,
    deposit_sphere_stream,
    record_sphere_sequence,
    record_sphere_stream,
)
from porepack.errors import DepositionError, InputError
from porepack.packing import Packing, StopReason
from porepack.psd import PSD, make_psd
from porepack.stream import ParticleStream

__all__ = [
    "deposit_sequence",
    "deposit_sphere_sequence",
    "deposit_stream",
    "record_sequence",
    "record_sphere_sequence",
    "record_sphere_stream",
    "record_stream",
    "simulate",
    "simulate_psd",
]


@dataclass
class _State(GrowableState):
    """Growable kernel state: disk arrays and the neighbour grid."""

    ARRAYS = ("X", "Y", "R", "support", "events", "link")

    X: np.ndarray
    Y: np.ndarray
    R: np.ndarray
    support: np.ndarray
    events: np.ndarray
    link: np.ndarray
    head: np.ndarray
    coltop: np.ndarray
    rec: np.ndarray = field(default_factory=kernel.no_record)
    nrec: int = 0

    @classmethod
    def empty(cls, capacity: int, ncols: int, nrows: int) -> _State:
        return cls(
            X=np.empty(capacity),
            Y=np.empty(capacity),
            R=np.empty(capacity),
            support=np.empty((capacity, 2), dtype=np.int32),
            events=np.empty(capacity, dtype=np.int32),
            link=np.empty(capacity, dtype=np.int32),
            head=np.full((nrows, ncols), -1, dtype=np.int32),
            coltop=np.full(ncols, -1, dtype=np.int64),
        )

    def grow_rows(self, rows: int) -> None:
        """Give the grid at least ``rows`` rows (twice as many as now, or more)."""
        old = self.head.shape[0]
        grown = np.full((max(2 * old, rows), self.head.shape[1]), -1, dtype=self.head.dtype)
        grown[:old] = self.head
        self.head = grown


#: First size of the path record, in rows per grain of the first allocation (it grows
#: when full).
RECORD_ROWS_PER_GRAIN = 8


def _run(
    source: ChunkSource,
    *,
    length: int | None,
    rmax: float,
    mean_area: float,
    strip: Strip,
    height: float,
    max_grains: int,
    cell_width: float | None,
    progress: Progress | None = None,
    record: bool = False,
) -> tuple[int, StopReason, _State]:
    width = strip.width
    periodic = strip.periodic
    if cell_width is not None:
        cell_width = check_positive("cell_width", cell_width)
    cw_min = 2.0 * rmax if cell_width is None else max(cell_width, 2.0 * rmax)
    ncols = max(1, int(width // cw_min))
    cw = width / ncols
    # a dense pack (porosity ~0.1) of the target height bounds the likely disk count; in
    # floats, since a huge (finite) height makes the estimate overflow to inf
    estimate = 1.15 * width * (height + 2.0 * rmax) / mean_area + 16.0
    limit = max_grains if length is None else min(max_grains, length)
    capacity = max(16, int(min(float(limit), estimate)))
    rows = (height + 2.0 * rmax) / cw + 1.0
    nrows = max(1, int(min(rows, float(capacity // ncols + 2))))
    state = _State.empty(capacity, ncols, nrows)
    if record:
        state.grow_record(max(1, RECORD_ROWS_PER_GRAIN * capacity))

    def deposit(chunk: tuple[np.ndarray, ...], n: int) -> tuple[int, int, int, int]:
        xs, rs, ties = chunk
        n, status, consumed, rows, state.nrec = kernel.deposit_chunk(
            xs, rs, ties, state.X, state.Y, state.R, state.support, state.events,
            state.link, state.head, state.coltop, n, width, periodic, cw, rmax, height,
            max_grains, state.rec, state.nrec,
        )  # fmt: skip
        return n, status, consumed, rows

    def grow_grid(chunk: tuple[np.ndarray, ...], consumed: int, rows: int) -> None:
        state.grow_rows(rows)

    def failure(status: int, i: int, chunk: tuple[np.ndarray, ...], j: int) -> DepositionError:
        xs, rs, _ = chunk
        what = (
            f"took more than {kernel.MAX_EVENTS} events"
            if status == kernel.STATUS_EVENTS
            else "ended at a non-finite position"
        )
        return DepositionError(
            f"particle {i} (x={float(xs[j])!r}, r={float(rs[j])!r}) "
            f"{what}; "
            "this is a bug: please report it with the stream that reproduces it"
        )

    n, stop = run_chunks(
        source, state, kernel, deposit, grow_grid, failure,
        length=length, limit=limit, max_grains=max_grains, progress=progress,
    )  # fmt: skip
    return n, stop, state


def _packing(
    n: int,
    stop: StopReason,
    state: _State,
    strip: Strip,
    height: float,
    psd: PSD | None,
    seed: int | None,
) -> Packing:
    return Packing(
        x=frozen(state.X[:n]),
        y=frozen(state.Y[:n]),
        r=frozen(state.R[:n]),
        support=frozen(state.support[:n]),
        events=frozen(state.events[:n]),
        width=strip.width,
        height=height,
        boundary=strip.boundary,
        psd=psd,
        seed=seed,
        stop=stop,
    )


def deposit_stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None = None,
    cell_width: float | None = None,
    progress: Progress | None = None,
) -> Packing:
    """Deposit a particle stream on its domain until a grain ends above ``height``.

    Parameters
    ----------
    stream : ParticleStream
        The particles, their PSD and the domain: a strip (disks, its width and side
        boundary) or a box (spheres, `porepack.engines.native.spheres`).
    height : float
        Target height: the first disk whose centre ends above it is the last one.
    max_grains : int, optional
        Stop after this many disks.
    cell_width : float, optional
        Neighbour-grid cell width (at least the largest diameter, which is the default);
        it changes only the speed, never the pack.
    progress : callable, optional
        Called with the number of disks deposited so far after every block of 4096.
    """
    strip = stream.domain
    if not isinstance(strip, Strip):
        return deposit_sphere_stream(
            stream, height=height, max_grains=max_grains, cell_width=cell_width, progress=progress
        )
    return _disk_stream(
        stream, height=height, max_grains=max_grains, cell_width=cell_width, progress=progress
    )[0]


def record_stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None = None,
    progress: Progress | None = None,
) -> tuple[Packing, Paths]:
    """Deposit a stream as `deposit_stream` does and record the path of every grain.

    The pack is the one `deposit_stream` builds, bit for bit; the paths are the exact
    falls and arcs of each grain (`porepack.engines.native.paths`, docs/films.md).

    Examples
    --------
    >>> import porepack
    >>> from porepack.domain import Strip
    >>> psd = porepack.psd.make_psd("weighted-normal", 1.0, 0.2)
    >>> stream = porepack.ParticleStream(seed=1, psd=psd, domain=Strip(12.0))
    >>> pack, paths = record_stream(stream, height=3.0)
    >>> paths.n == pack.n, bool((paths.last(4) == [pack.x[4], pack.y[4]]).all())
    (True, True)
    """
    if not isinstance(stream.domain, Strip):
        return record_sphere_stream(
            stream, height=height, max_grains=max_grains, progress=progress
        )
    packing, state = _disk_stream(
        stream, height=height, max_grains=max_grains, cell_width=None, progress=progress,
        record=True,
    )  # fmt: skip
    return packing, _disk_paths(packing, state)


def _disk_paths(packing: Packing, state: _State) -> Paths:
    return disk_paths(
        state.rec[: state.nrec], packing.y, packing.r, width=packing.width,
        periodic=packing.boundary == "periodic", d_max=packing.d_max,
    )  # fmt: skip


def _disk_stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None,
    cell_width: float | None,
    progress: Progress | None,
    record: bool = False,
) -> tuple[Packing, _State]:
    strip = stream.domain
    assert isinstance(strip, Strip)
    height = check_positive("height", height)
    limit = check_max_grains(max_grains)
    psd = stream.psd
    strip.check_width(2.0 * psd.rmax)
    # E[r^2] from 256 quantiles: only sizes the first allocation, needs no quadrature
    mean_area = math.pi * float(np.mean(psd.ppf((np.arange(256) + 0.5) / 256.0) ** 2))
    n, stop, state = _run(
        stream.take,
        length=None,
        rmax=psd.rmax,
        mean_area=mean_area,
        strip=strip,
        height=height,
        max_grains=limit,
        cell_width=cell_width,
        progress=progress,
        record=record,
    )
    return _packing(n, stop, state, strip, height, psd, stream.seed), state


def simulate(
    *,
    mu: float,
    sigma: float,
    width: float,
    height: float,
    seed: int = 0,
    boundary: str = "periodic",
    max_grains: int | None = None,
    law: str = "weighted-normal",
    dim: int = 2,
) -> Packing:
    """Deposit the stream of ``seed`` with radii from the PSD ``law(mu, sigma)``.

    ``dim=2`` deposits disks on a strip of the given width; ``dim=3`` deposits spheres in
    the periodic box of side ``width``, with the PSD weighted for spheres (``1/r^3``).

    Examples
    --------
    >>> import porepack
    >>> p = porepack.simulate(mu=30, sigma=6, width=4000, height=600, seed=1)
    >>> p.stop, bool(p.y[-1] > 600), bool(p.y[:-1].max() <= 600)
    ('height', True, True)
    >>> s = porepack.simulate(mu=1, sigma=0.2, width=12, height=8, seed=1, dim=3)
    >>> s.dim, s.support.shape[1], bool(s.z[-1] > 8)
    (3, 3, True)
    """
    psd = make_psd(law, mu, sigma, weight_exponent=_check_dim(dim))
    return simulate_psd(
        psd,
        width=width,
        height=height,
        seed=seed,
        boundary=boundary,
        max_grains=max_grains,
        dim=dim,
    )


def _check_dim(dim: object) -> int:
    if isinstance(dim, bool) or dim not in (2, 3):
        raise InputError(f"dim must be 2 (disks) or 3 (spheres) (got {dim!r})")
    return int(dim)  # type: ignore[call-overload]


def simulate_psd(
    psd: PSD,
    *,
    width: float,
    height: float,
    seed: int = 0,
    boundary: str = "periodic",
    max_grains: int | None = None,
    progress: Progress | None = None,
    dim: int = 2,
) -> Packing:
    """Deposit the stream of ``seed`` with radii from a given PSD object.

    Like `simulate`, for any `porepack.psd.PSD`, e.g. a measured sieve table
    (`porepack.io.sieve.read_sieve_csv`). With ``dim=3`` the PSD must be weighted for
    spheres (``weight_exponent=3``) and the box is periodic.

    Examples
    --------
    >>> from porepack.psd import SievePSD
    >>> psd = SievePSD((0.5, 1.0, 2.0), (0.4, 0.6), unit="mm")
    >>> p = simulate_psd(psd, width=8.0, height=3.0, seed=1)
    >>> p.stop, p.psd is psd
    ('height', True)
    """
    width = check_positive("width", width)
    domain: Strip | Box
    if _check_dim(dim) == 3:
        if boundary != "periodic":
            raise InputError(
                f"a box of spheres is periodic in x and y (got boundary {boundary!r}); "
                "drop the walls for spheres"
            )
        domain = Box(width)
    else:
        domain = Strip(width, boundary)  # type: ignore[arg-type]
    stream = ParticleStream(seed=check_seed(seed), psd=psd, domain=domain)
    return deposit_stream(stream, height=height, max_grains=max_grains, progress=progress)


def deposit_sequence(
    x: np.ndarray,
    r: np.ndarray,
    tie: np.ndarray | None = None,
    *,
    width: float,
    height: float,
    boundary: str = "periodic",
    max_grains: int | None = None,
    cell_width: float | None = None,
    progress: Progress | None = None,
) -> Packing:
    """Deposit a given sequence of drop positions ``x`` and radii ``r``.

    Deposition ends at the first disk above ``height``, after ``max_grains`` disks, or when
    the sequence runs out (``stop == "stream_end"``). ``tie`` (+1 or -1 per disk, +1 by
    default) is the roll direction of a disk that lands exactly on top of another.

    Examples
    --------
    >>> import numpy as np
    >>> p = deposit_sequence(np.array([10.0, 10.5]), np.array([1.0, 1.0]), width=40, height=9)
    >>> p.stop, p.y.tolist()
    ('stream_end', [1.0, 1.0])
    """
    return _disk_sequence(
        x, r, tie, width=width, height=height, boundary=boundary, max_grains=max_grains,
        cell_width=cell_width, progress=progress,
    )[0]  # fmt: skip


def record_sequence(
    x: np.ndarray,
    r: np.ndarray,
    tie: np.ndarray | None = None,
    *,
    width: float,
    height: float,
    boundary: str = "periodic",
    max_grains: int | None = None,
) -> tuple[Packing, Paths]:
    """Deposit a given sequence as `deposit_sequence` does and record every grain's path.

    Examples
    --------
    >>> import numpy as np
    >>> p, paths = record_sequence(np.array([10.0, 11.0]), np.ones(2), width=40, height=9)
    >>> paths.kind.tolist(), paths.last(1).tolist() == [p.x[1], p.y[1]]
    ([0, 0, 1], True)
    """
    packing, state = _disk_sequence(
        x, r, tie, width=width, height=height, boundary=boundary, max_grains=max_grains,
        cell_width=None, progress=None, record=True,
    )  # fmt: skip
    return packing, _disk_paths(packing, state)


def _disk_sequence(
    x: np.ndarray,
    r: np.ndarray,
    tie: np.ndarray | None,
    *,
    width: float,
    height: float,
    boundary: str,
    max_grains: int | None,
    cell_width: float | None,
    progress: Progress | None,
    record: bool = False,
) -> tuple[Packing, _State]:
    strip = Strip(check_positive("width", width), boundary)  # type: ignore[arg-type]
    height = check_positive("height", height)
    limit = check_max_grains(max_grains)
    xs, rs, ties = check_sequence(x, r, tie, width=strip.width)
    rmax = float(rs.max())
    strip.check_width(2.0 * rmax)

    def source(start: int, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return xs[start : start + count], rs[start : start + count], ties[start : start + count]

    n, stop, state = _run(
        source,
        length=xs.size,
        rmax=rmax,
        mean_area=math.pi * float(np.mean(rs * rs)),
        strip=strip,
        height=height,
        max_grains=limit,
        cell_width=cell_width,
        progress=progress,
        record=record,
    )
    return _packing(n, stop, state, strip, height, None, None), state
