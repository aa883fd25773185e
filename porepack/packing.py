"""The result of a deposition: a frozen pack of disks or spheres, data only.

Measured by `porepack.measure`, drawn by `porepack.viz` (in a notebook:
`porepack.viz.notebook.show`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np

from porepack.domain import BOUNDARIES, Domain, Strip, domain_from_dict
from porepack.errors import InputError

if TYPE_CHECKING:
    from porepack.psd import PSD

__all__ = [
    "FLOOR",
    "NONE",
    "STOP_REASONS",
    "WALL",
    "Packing",
    "StopReason",
]

#: Support code: the disk rests on the floor.
FLOOR = -1
#: Support code: the disk rests against a side wall.
WALL = -2
#: Support code: no second support (a floor rest has only one).
NONE = -3

StopReason = Literal["height", "max_grains", "stream_end"]
STOP_REASONS: tuple[str, ...] = ("height", "max_grains", "stream_end")


def _frozen_array(a: np.ndarray, dtype: type, name: str, shape: tuple[int, ...]) -> np.ndarray:
    arr = np.asarray(a)
    if arr.dtype != dtype or arr.flags.writeable or not arr.flags.c_contiguous:
        arr = np.array(arr, dtype=dtype, copy=True)
    if arr.shape != shape:
        raise InputError(f"{name} has shape {arr.shape}, expected {shape}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Packing:
    """A deposited pack, in deposition order: disks on a strip or spheres in a box.

    Parameters
    ----------
    x, y, r : numpy.ndarray
        Centres and radii (read-only float arrays). For disks ``y`` is the height; for
        spheres ``(x, y)`` is the horizontal position and ``z`` the height.
    support : numpy.ndarray
        What holds each grain. Disks: ``(n, 2)``, ``(FLOOR, NONE)`` on the floor, ``(j,
        WALL)`` against a wall resting on disk ``j``, ``(i, j)`` on disks ``i`` and ``j``.
        Spheres: ``(n, 3)``, ``(FLOOR, NONE, NONE)`` on the floor, ``(i, j, NONE)`` at the
        bottom of the groove of ``i`` and ``j``, ``(i, j, k)`` on three spheres.
    width, height : float
        Strip width (box side for spheres) and target height of the deposition.
    boundary : {"periodic", "walls"}
        Side boundary of the strip (spheres: always periodic).
    psd : PSD, optional
        The size distribution the radii were drawn from (None for a given stream).
    seed : int, optional
        The stream seed (None for a given stream).
    stop : {"height", "max_grains", "stream_end"}
        Why the deposition ended.
    events : numpy.ndarray, optional
        Number of fall and roll events of each grain's descent.
    z : numpy.ndarray, optional
        Sphere heights; None for disks. A pack with ``z`` is three-dimensional.
    """

    x: np.ndarray
    y: np.ndarray
    r: np.ndarray
    support: np.ndarray
    width: float
    height: float
    boundary: str = "periodic"
    psd: PSD | None = None
    seed: int | None = None
    stop: StopReason = "height"
    events: np.ndarray | None = field(default=None, repr=False)
    z: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        n = int(np.asarray(self.x).shape[0]) if np.ndim(self.x) == 1 else -1
        if n < 0:
            raise InputError("x must be a one-dimensional array")
        object.__setattr__(self, "x", _frozen_array(self.x, np.float64, "x", (n,)))
        object.__setattr__(self, "y", _frozen_array(self.y, np.float64, "y", (n,)))
        object.__setattr__(self, "r", _frozen_array(self.r, np.float64, "r", (n,)))
        for axis in self._domain_type.axes[2:]:
            object.__setattr__(
                self, axis, _frozen_array(getattr(self, axis), np.float64, axis, (n,))
            )
            if self.boundary != "periodic":
                raise InputError(
                    f"a pack of spheres is periodic in x and y (got boundary {self.boundary!r})"
                )
        object.__setattr__(
            self, "support", _frozen_array(self.support, np.int32, "support", (n, self.dim))
        )
        if self.events is not None:
            object.__setattr__(
                self, "events", _frozen_array(self.events, np.int32, "events", (n,))
            )
        if self.boundary not in BOUNDARIES:
            raise InputError(
                f"unknown boundary {self.boundary!r}; use one of {', '.join(BOUNDARIES)}"
            )
        if self.stop not in STOP_REASONS:
            raise InputError(f"unknown stop reason {self.stop!r}; use one of {STOP_REASONS}")
        object.__setattr__(self, "width", float(self.width))
        object.__setattr__(self, "height", float(self.height))

    @property
    def n(self) -> int:
        """Number of grains."""
        return int(self.x.shape[0])

    def __len__(self) -> int:
        return self.n

    @property
    def _domain_type(self) -> type[Domain]:
        """The class of the pack's domain: its dimension is the number of coordinate arrays
        (a pack with heights ``z`` lives in a box)."""
        return Domain.case(sum(a is not None for a in (self.x, self.y, self.z)))

    @property
    def dim(self) -> int:
        """2 for disks, 3 for spheres."""
        return self._domain_type.dim

    @property
    def centres(self) -> np.ndarray:
        """Centres as an ``(n, dim)`` array, the height in the last column."""
        return np.column_stack([getattr(self, axis) for axis in self._domain_type.axes])

    @property
    def heights(self) -> np.ndarray:
        """Centre heights above the floor: ``y`` for disks, ``z`` for spheres."""
        return getattr(self, self._domain_type.axes[-1])  # type: ignore[no-any-return]

    @property
    def domain(self) -> Domain:
        """The domain the pack lives in: its strip (disks) or box (spheres)."""
        record = {"kind": self._domain_type.kind, "width": self.width, "boundary": self.boundary}
        return domain_from_dict(record)

    @property
    def strip(self) -> Strip:
        """The strip a pack of disks lives on.

        Raises `InputError` for spheres, which live in a box (`domain`).
        """
        domain = self.domain
        domain.require_dim(2, "a pack of spheres lives in a box, not on a strip; use .domain")
        return domain  # type: ignore[return-value]

    @property
    def d_max(self) -> float:
        """Largest diameter: ``2 (mu + 2 sigma)`` of the PSD, else twice the largest radius."""
        if self.psd is not None:
            return 2.0 * self.psd.rmax
        return 2.0 * float(np.max(self.r)) if self.n else 0.0

    @property
    def top(self) -> float:
        """Height of the highest grain top."""
        return float(np.max(self.heights + self.r)) if self.n else 0.0
