"""What the native driver needs to know of each dimension, in one place: the per-dimension spec.

For disks on a strip (`DISKS`) and spheres in a box (`SPHERES`): the kernel and its entry
point, the state layout (grain arrays and neighbour grid) and how the grid grows, the
columns of a stream chunk, how a failed grain is described, and how the pack and its paths
are read from the state. The status, support and event codes both kernels return are in
`porepack.engines.native.codes`; the driver (`porepack.engines.native.driver`) runs either
spec, and `SPECS` finds the spec of a domain by its dimension.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Protocol

import numpy as np

from porepack.domain import Box, Domain, Strip
from porepack.engines.native import disk_kernel, sphere_kernel
from porepack.engines.native.codes import STATUS_EVENTS
from porepack.engines.native.path_rows import disk_paths, sphere_paths
from porepack.engines.native.sphere_kernel import chunk as sphere_chunk
from porepack.errors import DepositionError, InputError
from porepack.packing import Packing
from porepack.paths import Paths

__all__ = [
    "DISKS",
    "MAX_CLASSES",
    "SPECS",
    "SPHERES",
    "Chunk",
    "DiskState",
    "GrowableState",
    "Spec",
    "SphereGrids",
    "SphereState",
    "read_only_copy",
]

#: The columns of one stream chunk: ``(x, r, tie)`` for disks, ``(x, y, r, theta)`` for
#: spheres.
Chunk = tuple[np.ndarray, ...]

#: The most size classes the sphere grids have: the smallest classes of a size ratio above
#: ``2**MAX_CLASSES`` share the finest grid (docs/broad-psd-design.md, section 2).
MAX_CLASSES = 8


def read_only_copy(a: np.ndarray) -> np.ndarray:
    """A read-only copy of ``a``."""
    out = np.array(a, copy=True)
    out.setflags(write=False)
    return out


class GrowableState:
    """Grain arrays that grow keeping their first rows, and path rows that grow.

    A subclass (a dataclass) names its per-grain arrays in ``ARRAYS`` (the first one's
    length is the capacity) and has the fields ``path_rows`` and ``n_path_rows``.
    """

    ARRAYS: ClassVar[tuple[str, ...]]
    support: np.ndarray
    events: np.ndarray
    path_rows: np.ndarray
    n_path_rows: int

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

    def grow_path_rows(self, rows: int) -> None:
        """Give the path rows at least ``rows`` rows (twice as many as now, or more)."""
        grown = np.empty((max(2 * self.path_rows.shape[0], rows), self.path_rows.shape[1]))
        grown[: self.n_path_rows] = self.path_rows[: self.n_path_rows]
        self.path_rows = grown


def _grown(head: np.ndarray, layers: int) -> np.ndarray:
    """``head`` with at least ``layers`` first-axis layers (twice as many, or more), the
    new ones empty."""
    old = head.shape[0]
    grown = np.full((max(2 * old, layers), *head.shape[1:]), -1, dtype=head.dtype)
    grown[:old] = head
    return grown


@dataclass
class DiskState(GrowableState):
    """Disk arrays ``X, Y, R``, supports, event counts, grid links and the grid of rows."""

    ARRAYS = ("X", "Y", "R", "support", "events", "link")

    X: np.ndarray
    Y: np.ndarray
    R: np.ndarray
    support: np.ndarray
    events: np.ndarray
    link: np.ndarray
    head: np.ndarray
    coltop: np.ndarray
    cell_width: float = 0.0
    rmax: float = 0.0
    path_rows: np.ndarray = field(default_factory=disk_kernel.no_path_rows)
    n_path_rows: int = 0

    @classmethod
    def empty(cls, capacity: int, ncols: int, nrows: int) -> DiskState:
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
        self.head = _grown(self.head, rows)


def class_count(rmin: float, rmax: float) -> int:
    """Size classes of radii in ``[rmin, rmax]``: the fewest halvings of ``rmax`` that reach
    ``rmin`` or below, at least 1 and at most `MAX_CLASSES`."""
    k = 1
    while k < MAX_CLASSES and rmax * 0.5**k > rmin:
        k += 1
    return k


@dataclass
class SphereGrids:
    """The neighbour grids of the sphere kernel, one per factor-2 size class, in flat arrays.

    ``head`` (int32) holds the cells of every class, class ``j``'s layers contiguous from
    offset ``layout[j, 2]``; ``coltop`` (int64) the top layer of each column, class ``j``'s
    from ``layout[j, 3]``; ``layout[j] = (ncols, layers, head offset, coltop offset)`` and
    ``sizes[j] = (cell side, largest radius)`` (docs/broad-psd-design.md, section 2).
    """

    head: np.ndarray
    coltop: np.ndarray
    layout: np.ndarray
    sizes: np.ndarray

    @classmethod
    def empty(
        cls, width: float, rmin: float, rmax: float, layers: list[int] | int, scale: float = 1.0
    ) -> SphereGrids:
        """Empty grids of the classes of radii ``[rmin, rmax]`` in a box of side ``width``,
        cells at least ``2 scale`` times the largest radius of their class wide, and
        ``layers`` layers each (one count for all, or one per class)."""
        k = class_count(rmin, rmax)
        tops = [rmax * 0.5 ** (k - 1 - j) for j in range(k)]
        ncols = [max(1, int(width // (2.0 * top * scale))) for top in tops]
        per_class = [layers] * k if isinstance(layers, int) else list(layers)
        sizes = np.array([[width / nc, t] for nc, t in zip(ncols, tops, strict=True)], dtype=float)
        layout = np.zeros((k, 4), dtype=np.int64)
        head_size = col_size = 0
        for j in range(k):
            layout[j] = (ncols[j], max(1, per_class[j]), head_size, col_size)
            head_size += int(layout[j, 1]) * ncols[j] ** 2
            col_size += ncols[j] ** 2
        return cls(
            head=np.full(head_size, -1, dtype=np.int32),
            coltop=np.full(col_size, -1, dtype=np.int64),
            layout=layout,
            sizes=sizes,
        )

    @property
    def classes(self) -> int:
        """The number of size classes."""
        return int(self.layout.shape[0])

    def class_of(self, r: float) -> int:
        """The class of radius ``r``, as the kernel files it: the first whose largest
        radius is ``>= r`` (the last if none)."""
        j = 0
        while j < self.classes - 1 and r > self.sizes[j, 1]:
            j += 1
        return j

    def cells(self, j: int) -> np.ndarray:
        """A view of class ``j``'s cells, shaped ``(layers, ncols, ncols)``."""
        nc, layers, start, _ = (int(v) for v in self.layout[j])
        return self.head[start : start + layers * nc * nc].reshape(layers, nc, nc)

    def column_tops(self, j: int) -> np.ndarray:
        """A view of class ``j``'s column tops, shaped ``(ncols, ncols)``."""
        nc, _, _, start = (int(v) for v in self.layout[j])
        return self.coltop[start : start + nc * nc].reshape(nc, nc)

    def grow(self, j: int, layers: int) -> None:
        """Give class ``j`` at least ``layers`` layers (twice as many as now, or more),
        keeping every cell of every class."""
        grown = _grown(self.cells(j), layers)
        extra = grown.size - self.cells(j).size
        start = int(self.layout[j, 2])
        end = start + self.cells(j).size
        self.head = np.concatenate([self.head[:start], grown.ravel(), self.head[end:]])
        self.layout[j, 1] = grown.shape[0]
        self.layout[j + 1 :, 2] += extra


@dataclass
class SphereState(GrowableState):
    """Sphere rows ``x, y, z, r``, supports, event counts, the grid links, and the grids of
    the size classes."""

    ARRAYS = ("pos", "support", "events", "link")

    pos: np.ndarray
    support: np.ndarray
    events: np.ndarray
    link: np.ndarray
    grids: SphereGrids
    path_rows: np.ndarray = field(default_factory=sphere_kernel.no_path_rows)
    n_path_rows: int = 0

    @classmethod
    def empty(cls, capacity: int, grids: SphereGrids) -> SphereState:
        return cls(
            pos=np.empty((capacity, 4)),
            support=np.empty((capacity, 3), dtype=np.int32),
            events=np.empty(capacity, dtype=np.int32),
            link=np.empty(capacity, dtype=np.int32),
            grids=grids,
        )


class Spec(Protocol):
    """The per-dimension part of the native driver (`DISKS`, `SPHERES`)."""

    dim: int
    grain: str

    def domain(self, width: float, boundary: str) -> Domain:
        """The domain of side ``width`` with the side ``boundary`` (checked)."""
        ...

    def mean_size(self, r: np.ndarray) -> float:
        """Mean area (disks) or volume (spheres) of grains of radii ``r``."""
        ...

    def new_state(
        self,
        domain: Domain,
        *,
        rmin: float,
        rmax: float,
        mean_size: float,
        height: float,
        capacity_limit: int,
        cell_width: float | None,
    ) -> GrowableState:
        """The empty state of a deposition, sized for the likely grain count."""
        ...

    def deposit(
        self,
        state: GrowableState,
        chunk: Chunk,
        n: int,
        domain: Domain,
        height: float,
        max_grains: int,
    ) -> tuple[int, int, int, int]:
        """One kernel call: ``(n, status, consumed, need)`` (``need``: grid rows/layers)."""
        ...

    def grow_grid(self, state: GrowableState, chunk: Chunk, consumed: int, need: int) -> None:
        """Make room in the grid for the grain ``chunk[consumed]``."""
        ...

    def failure(self, status: int, i: int, chunk: Chunk, j: int) -> DepositionError:
        """The error of stream particle ``i`` (``chunk`` row ``j``)."""
        ...

    def columns(self, state: GrowableState, n: int) -> dict[str, np.ndarray]:
        """The centre and radius columns (`Packing` fields) of the first ``n`` grains."""
        ...

    def paths(self, state: GrowableState, packing: Packing) -> Paths:
        """The paths of ``packing`` from the path rows of ``state``."""
        ...


#: Grains the first allocation holds at most; the arrays grow (doubling) beyond it.
FIRST_CAPACITY = 1 << 20


def _capacity(limit: int, estimate: float) -> int:
    """The first allocation: the likely grain count (``estimate``, NaN or inf when lengths
    over- or underflow), never above ``limit`` or `FIRST_CAPACITY`."""
    if not math.isfinite(estimate):
        estimate = float(FIRST_CAPACITY)
    return max(16, int(min(float(limit), float(FIRST_CAPACITY), estimate)))


def _what_failed(status: int, bound: int, otherwise: str) -> str:
    return f"took more than {bound} events" if status == STATUS_EVENTS else otherwise


class _Disks:
    """Disks on a strip: the disk kernel (`porepack.engines.native.disk_kernel`)."""

    dim = 2
    grain = "disk"

    def domain(self, width: float, boundary: str) -> Strip:
        return Strip(width, boundary)  # type: ignore[arg-type]

    def mean_size(self, r: np.ndarray) -> float:
        return math.pi * float(np.mean(r * r))

    def new_state(
        self,
        domain: Domain,
        *,
        rmin: float,
        rmax: float,
        mean_size: float,
        height: float,
        capacity_limit: int,
        cell_width: float | None,
    ) -> DiskState:
        width = domain.width
        cw_min = 2.0 * rmax if cell_width is None else max(cell_width, 2.0 * rmax)
        ncols = max(1, int(width // cw_min))
        cw = width / ncols
        # a dense pack (porosity ~0.1) of the target height bounds the likely disk count; in
        # floats, since a huge (finite) height makes the estimate overflow to inf
        capacity = _capacity(
            capacity_limit, 1.15 * width * (height + 2.0 * rmax) / mean_size + 16.0
        )
        rows = (height + 2.0 * rmax) / cw + 1.0
        nrows = max(1, int(min(rows, float(capacity // ncols + 2))))
        state = DiskState.empty(capacity, ncols, nrows)
        state.cell_width = cw
        state.rmax = rmax
        return state

    def deposit(
        self,
        state: GrowableState,
        chunk: Chunk,
        n: int,
        domain: Domain,
        height: float,
        max_grains: int,
    ) -> tuple[int, int, int, int]:
        assert isinstance(state, DiskState)
        xs, rs, ties = chunk
        n, status, consumed, rows, state.n_path_rows = disk_kernel.deposit_chunk(
            xs, rs, ties, state.X, state.Y, state.R, state.support, state.events,
            state.link, state.head, state.coltop, n, domain.width, domain.periodic,
            state.cell_width, state.rmax, height, max_grains, state.path_rows, state.n_path_rows,
        )  # fmt: skip
        return n, status, consumed, rows

    def grow_grid(self, state: GrowableState, chunk: Chunk, consumed: int, need: int) -> None:
        assert isinstance(state, DiskState)
        state.grow_rows(need)

    def failure(self, status: int, i: int, chunk: Chunk, j: int) -> DepositionError:
        xs, rs, _ = chunk
        what = _what_failed(status, disk_kernel.MAX_EVENTS, "ended at a non-finite position")
        return DepositionError(
            f"particle {i} (x={float(xs[j])!r}, r={float(rs[j])!r}) {what}; "
            "this is a bug: please report it with the stream that reproduces it"
        )

    def columns(self, state: GrowableState, n: int) -> dict[str, np.ndarray]:
        assert isinstance(state, DiskState)
        return {"x": state.X[:n], "y": state.Y[:n], "r": state.R[:n]}

    def paths(self, state: GrowableState, packing: Packing) -> Paths:
        return disk_paths(
            state.path_rows[: state.n_path_rows], packing.heights, packing.r,
            width=packing.width, periodic=packing.boundary == "periodic", d_max=packing.d_max,
        )  # fmt: skip


class _Spheres:
    """Spheres in a periodic box: the sphere kernel (`porepack.engines.native.sphere_kernel`)."""

    dim = 3
    grain = "sphere"

    def domain(self, width: float, boundary: str) -> Box:
        if boundary != "periodic":
            raise InputError(
                f"a box of spheres is periodic in x and y (got boundary {boundary!r}); "
                "drop the walls for spheres"
            )
        return Box(width)

    def mean_size(self, r: np.ndarray) -> float:
        return 4.0 / 3.0 * math.pi * float(np.mean(r**3))

    def new_state(
        self,
        domain: Domain,
        *,
        rmin: float,
        rmax: float,
        mean_size: float,
        height: float,
        capacity_limit: int,
        cell_width: float | None,
    ) -> SphereState:
        width = domain.width
        scale = 1.0 if cell_width is None else cell_width / (2.0 * rmax)
        # a dense pack (packing fraction 0.74) of the target height bounds the sphere count
        estimate = 0.75 * width * width * (height + 2.0 * rmax) / mean_size + 16.0
        capacity = _capacity(capacity_limit, estimate)

        k = class_count(rmin, rmax)

        def layers(top: float) -> int:
            # the target height, or as many layers as the capacity fills in one class
            cw_min = 2.0 * top * scale
            rows = (height + 2.0 * rmax) / cw_min + 1.0
            cells = max(1, int(width // cw_min)) ** 2
            return max(1, int(min(rows, capacity // cells + 2)))

        tops = [rmax * 0.5 ** (k - 1 - j) for j in range(k)]
        grids = SphereGrids.empty(width, rmin, rmax, [layers(t) for t in tops], scale)
        return SphereState.empty(capacity, grids)

    def deposit(
        self,
        state: GrowableState,
        chunk: Chunk,
        n: int,
        domain: Domain,
        height: float,
        max_grains: int,
    ) -> tuple[int, int, int, int]:
        assert isinstance(state, SphereState)
        xs, ys, rs, thetas = chunk
        grids = state.grids
        n, status, consumed, need, state.n_path_rows = sphere_kernel.deposit_spheres_chunk(
            xs, ys, rs, thetas, state.pos, state.support, state.events, state.link,
            grids.head, grids.coltop, grids.layout, grids.sizes, n, domain.width, height,
            max_grains, state.path_rows, state.n_path_rows,
        )  # fmt: skip
        return n, status, consumed, need

    def grow_grid(self, state: GrowableState, chunk: Chunk, consumed: int, need: int) -> None:
        assert isinstance(state, SphereState)
        grids = state.grids
        grids.grow(grids.class_of(float(chunk[2][consumed])), need)

    def failure(self, status: int, i: int, chunk: Chunk, j: int) -> DepositionError:
        xs, ys, rs, _ = chunk
        # the bound the chunk loop reads (a test forces it small on the plain-Python twin)
        bound = sphere_chunk.MAX_EVENTS
        what = _what_failed(
            status, bound, "met a degenerate contact or ended at a non-finite position"
        )
        return DepositionError(
            f"sphere {i} (x={float(xs[j])!r}, y={float(ys[j])!r}, r={float(rs[j])!r}) "
            f"{what}; this is a bug: please report it with the stream that reproduces it"
        )

    def columns(self, state: GrowableState, n: int) -> dict[str, np.ndarray]:
        assert isinstance(state, SphereState)
        pos = state.pos[:n]
        return {"x": pos[:, 0], "y": pos[:, 1], "z": pos[:, 2], "r": pos[:, 3]}

    def paths(self, state: GrowableState, packing: Packing) -> Paths:
        return sphere_paths(
            state.path_rows[: state.n_path_rows], packing.heights, packing.r,
            width=packing.width, d_max=packing.d_max,
        )  # fmt: skip


#: Disks on a strip.
DISKS: Spec = _Disks()
#: Spheres in a box.
SPHERES: Spec = _Spheres()
#: The spec of each dimension (`porepack.domain.Strip.dim`, `porepack.domain.Box.dim`).
SPECS: dict[int, Spec] = {DISKS.dim: DISKS, SPHERES.dim: SPHERES}
