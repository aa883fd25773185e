"""The domain of a pack, the one owner of periodic images, wrapping and bounds.

One type, `Domain`, serves both dimensions (as freud's ``Box`` serves 2D and 3D); its two
cases differ only in a few constants. `Strip` is the 2D case: ``[0, L)`` in x above the
floor ``y = 0``, periodic in x or between hard side walls. `Box` is the 3D case: ``[0, L)
x [0, L)`` above the floor ``z = 0``, periodic in x and in y. Axes are ordered with the
height last (`Domain.axes`); the horizontal ones are `Domain.horizontal_axes`.

Convention: on a periodic axis a coordinate is wrapped into ``[0, L)`` and differences
are taken as the minimum image ``mod(dx + L/2, L) - L/2``, which lies in ``[-L/2, L/2)``.
With hard walls nothing wraps and differences are plain; the height never wraps.

A domain is described by a small record, ``{"kind": "strip", "width": L, "boundary":
...}`` or ``{"kind": "box", "width": L, "boundary": "periodic"}`` (`Domain.to_dict`),
read back by `domain_from_dict`; ``kind`` tells the cases apart.

The scalar helpers `minimum_image`, `minimum_image_mod` and `wrap` and the array helpers
`minimum_image_rows` and `image_distance` are compiled with numba so kernels and replays
can call them; they also run as plain Python through their ``py_func`` attribute.
"""

from __future__ import annotations

import itertools
import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import numpy as np
from numba import njit

from porepack.errors import InputError

__all__ = [
    "BOUNDARIES",
    "DOMAINS",
    "Boundary",
    "Box",
    "Domain",
    "Strip",
    "as_domain",
    "domain_from_dict",
    "image_distance",
    "minimum_image",
    "minimum_image_mod",
    "minimum_image_rows",
    "nearest_image",
    "wrap",
    "wrap_periodic",
]

Boundary = Literal["periodic", "walls"]
BOUNDARIES: tuple[str, ...] = ("periodic", "walls")


def _side(w: object) -> float:
    """A domain's width as a float, or `InputError` naming the problem."""
    if not isinstance(w, int | float | np.floating | np.integer) or not np.isfinite(w):
        raise InputError(f"width must be a finite number (got {w!r})")
    if w <= 0:
        raise InputError(f"width must be positive (got {w!r}); give a width > 0")
    return float(w)


def nearest_image(d: np.ndarray | float, width: float) -> np.ndarray:
    """The minimum image by rounding, ``d - L round(d / L)``, of differences along a
    periodic axis, in ``[-L/2, L/2]``.

    The recorded paths use it (`porepack.paths`); it differs from `Domain.minimum_image`
    only in the last bit and at ``d = +-L/2``, and stored paths keep their values bit for bit.
    """
    d = np.asarray(d, dtype=float)
    return d - width * np.round(d / width)


def wrap_periodic(x: np.ndarray | float, width: float) -> np.ndarray:
    """Coordinates along a periodic axis wrapped into ``[0, L)`` (`Domain.wrap`)."""
    w = np.mod(np.asarray(x, dtype=float), width)
    return np.where(w >= width, 0.0, w)


@njit(cache=True, inline="always")
def minimum_image(dx: float, width: float, periodic: bool) -> float:
    """Shortest signed difference ``dx`` along an axis of the given width (a periodic one;
    unchanged otherwise), in ``[-width/2, width/2)``."""
    if periodic:
        half = 0.5 * width
        # one shift covers differences of two wrapped coordinates; mod only beyond that
        if dx >= half:
            dx -= width
        elif dx < -half:
            dx += width
        if dx >= half or dx < -half:
            dx = (dx + half) % width - half
    return dx


@njit(cache=True, inline="always")
def wrap(x: float, width: float, periodic: bool) -> float:
    """Map ``x`` into ``[0, width)`` along a periodic axis; unchanged along another."""
    if periodic:
        if x >= width:
            x -= width
        elif x < 0.0:
            x += width
        if x < 0.0 or x >= width:
            x = x % width
        # tiny negative x plus width (or x % width) can round up to width itself
        return 0.0 if x >= width else x
    return x


@njit(cache=True)
def minimum_image_mod(d: float, width: float) -> float:
    """Minimum image on a periodic axis by the formula of `Domain.minimum_image`,
    ``(d + L/2) mod L - L/2``, for compiled code that must agree with it bit for bit."""
    return (d + 0.5 * width) % width - 0.5 * width


@njit(cache=True)
def minimum_image_rows(d: np.ndarray, width: float, periodic: np.ndarray) -> np.ndarray:
    """`minimum_image` of every row of an ``(n, k)`` difference array, column by column.

    ``periodic`` holds one flag per column (the domain's `Domain.periodic_axes`); the
    result is a new array, the periodic columns in ``[-width/2, width/2)``.
    """
    out = np.empty_like(d)
    for row in range(d.shape[0]):
        for col in range(d.shape[1]):
            out[row, col] = minimum_image(d[row, col], width, periodic[col])
    return out


@njit(cache=True)
def image_distance(a: np.ndarray, b: np.ndarray, width: float, periodic: np.ndarray) -> float:
    """Distance of two points ``a`` and ``b`` (length ``k``), minimum image per axis."""
    total = 0.0
    for col in range(a.shape[0]):
        d = minimum_image(a[col] - b[col], width, periodic[col])
        total += d * d
    return float(np.sqrt(total))


@dataclass(frozen=True)
class Domain:
    """The one domain type: a width ``L``, a side boundary and the dimension of its grains.

    `Strip` (disks, 2D) and `Box` (spheres, 3D) are its two cases; they differ only in the
    constants below, so code that takes a domain never asks which one it has. `Domain.of`
    makes the case of a dimension, `Domain.from_dict` the case of a record.

    Parameters
    ----------
    width : float
        Width ``L`` of the strip, side of the box.
    boundary : {"periodic", "walls"}
        Periodic horizontal axes (default) or hard side walls (the strip only).
    """

    #: Registry name of the domain, the ``"kind"`` of its record.
    kind: ClassVar[str]
    #: Dimension of the space the grains live in.
    dim: ClassVar[int]
    #: Names of the coordinate axes, the height last.
    axes: ClassVar[tuple[str, ...]]
    #: The grain the domain holds, singular and plural.
    grain: ClassVar[str]
    grains: ClassVar[str]
    #: The side boundaries the domain accepts, and the message refusing the others.
    boundaries: ClassVar[tuple[str, ...]]
    refused_boundary: ClassVar[str] = "a {kind} takes no boundary {boundary!r}"
    #: The width's name in messages, and how to give it.
    side: ClassVar[str]
    width_hint: ClassVar[str]
    #: Whether a pack record names the domain (``dim`` and ``domain`` keys): the strip, the
    #: first domain, is what a record without them describes, so its records stay as they
    #: were.
    named_in_records: ClassVar[bool]

    width: float
    boundary: Boundary = "periodic"

    def __post_init__(self) -> None:
        if type(self) is Domain:
            raise TypeError("Domain has two cases: use Strip(width), Box(width) or Domain.of")
        if self.boundary not in BOUNDARIES:
            raise InputError(
                f"unknown boundary {self.boundary!r}; use one of {', '.join(BOUNDARIES)}"
            )
        if self.boundary not in self.boundaries:
            raise InputError(self.refused_boundary.format(kind=self.kind, boundary=self.boundary))
        object.__setattr__(self, "width", _side(self.width))

    @staticmethod
    def case(dim: int) -> type[Domain]:
        """The case of the domain for grains in ``dim`` dimensions: `Strip` or `Box`."""
        case = next((c for c in DOMAINS.values() if c.dim == dim), None)
        if case is None or isinstance(dim, bool):
            dims = ", ".join(str(c.dim) for c in DOMAINS.values())
            raise InputError(f"no domain of dimension {dim!r}; use one of {dims}")
        return case

    @classmethod
    def of(cls, dim: int, width: float, boundary: Boundary = "periodic") -> Domain:
        """The domain of grains in ``dim`` dimensions: a `Strip` (2) or a `Box` (3).

        Examples
        --------
        >>> Domain.of(3, 8.0)
        Box(width=8.0, boundary='periodic')
        """
        return Domain.case(dim)(width, boundary)

    @property
    def periodic(self) -> bool:
        """True when the horizontal axes are periodic."""
        return self.boundary == "periodic"

    @property
    def horizontal_axes(self) -> tuple[int, ...]:
        """Indices of the horizontal axes (all but the height, the last)."""
        return tuple(range(self.dim - 1))

    @property
    def periodic_axes(self) -> tuple[bool, ...]:
        """One flag per axis: the horizontal ones follow the boundary, the height never wraps."""
        return (self.periodic,) * (self.dim - 1) + (False,)

    def to_dict(self) -> dict[str, Any]:
        """The record ``{"kind": ..., "width": L, "boundary": ...}``."""
        return {"kind": self.kind, "width": self.width, "boundary": self.boundary}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Domain:
        """Inverse of `to_dict`; ``boundary`` defaults to ``"periodic"``.

        On `Domain` the record's ``kind`` picks the case; on `Strip` or `Box` it may be
        left out but must not name the other.

        Raises
        ------
        InputError
            If the record is of another or unknown kind, or lacks the width.
        """
        if cls is Domain:
            return domain_from_dict(d)
        if not isinstance(d, Mapping):
            raise InputError(f"a domain record must be an object (got {d!r})")
        if d.get("kind", cls.kind) != cls.kind:
            raise InputError(f"domain record of kind {d.get('kind')!r} is not a {cls.kind!r}")
        if "width" not in d:
            raise InputError(f"{cls.kind} record lacks the key 'width'; give {cls.width_hint}")
        return cls(d["width"], d.get("boundary", "periodic"))

    def minimum_image(self, d: np.ndarray | float) -> np.ndarray:
        """Minimum image, in ``[-L/2, L/2)``, of horizontal differences (plain with walls)."""
        d = np.asarray(d, dtype=float)
        if not self.periodic:
            return d
        L = self.width
        return np.mod(d + 0.5 * L, L) - 0.5 * L

    def wrap(self, x: np.ndarray | float) -> np.ndarray:
        """Horizontal coordinates wrapped into ``[0, L)`` (unchanged with walls)."""
        x = np.asarray(x, dtype=float)
        if not self.periodic:
            return x
        return wrap_periodic(x, self.width)

    def separation(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``a - b`` for ``(..., dim)`` points, the minimum image along the periodic axes.

        Examples
        --------
        >>> Box(10.0).separation(np.array([9.5, 0.5, 1.0]), np.array([0.5, 9.5, 3.0])).tolist()
        [-1.0, 1.0, -2.0]
        """
        d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        for axis in self.horizontal_axes:
            d[..., axis] = self.minimum_image(d[..., axis])
        return d

    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Distance of ``(..., dim)`` points ``a`` and ``b`` (`separation`'s length)."""
        d = self.separation(a, b)
        squares = d[..., 0] * d[..., 0]
        for axis in range(1, self.dim):  # summed in axis order, as numpy's norm sums them
            squares += d[..., axis] * d[..., axis]
        return np.asarray(np.sqrt(squares))

    def wrap_points(self, points: np.ndarray) -> np.ndarray:
        """A copy of ``(..., dim)`` points, the horizontal coordinates wrapped (`wrap`)."""
        p = np.array(points, dtype=float, copy=True)
        for axis in self.horizontal_axes:
            p[..., axis] = self.wrap(p[..., axis])
        return p

    def inside(self, points: np.ndarray) -> np.ndarray:
        """Whether each of ``(n, dim)`` points is finite with horizontal coordinates in
        ``[0, L)``."""
        p = np.asarray(points, dtype=float)
        ok = np.isfinite(p).all(axis=-1)
        for axis in self.horizontal_axes:
            ok &= (p[..., axis] >= 0.0) & (p[..., axis] < self.width)
        return np.asarray(ok)

    def ghost_copies(self, *columns: np.ndarray) -> tuple[np.ndarray, ...]:
        """The grains plus copies shifted by ``+-L`` of those crossing a periodic side.

        ``columns`` are the ``dim`` coordinate arrays, the height last, then the radii;
        as many come back. A grain crossing ``x = 0`` gets a copy at ``x + L``, one
        crossing ``x = L`` a copy at ``x - L``, and in a box one crossing two sides a copy
        across the corner too. With walls nothing crosses, so the grains come back as
        given.

        Examples
        --------
        >>> xs, ys, rs = Strip(10.0).ghost_copies(np.array([0.5, 5.0]), np.ones(2), np.ones(2))
        >>> xs.tolist()
        [0.5, 5.0, 10.5]
        >>> one = np.ones(1)
        >>> xs, ys, zs, rs = Box(10.0).ghost_copies(0.5 * one, 9.5 * one, one, one)
        >>> sorted(zip(xs.tolist(), ys.tolist()))
        [(0.5, -0.5), (0.5, 9.5), (10.5, -0.5), (10.5, 9.5)]
        """
        if len(columns) != self.dim + 1:
            raise TypeError(
                f"ghost_copies of a {self.kind} takes {self.dim} coordinate arrays and the "
                f"radii (got {len(columns)} arrays)"
            )
        cols = [np.asarray(c, dtype=float) for c in columns]
        if not self.periodic:
            return tuple(cols)
        *coords, r = cols
        L = self.width
        parts = []
        for shifts in itertools.product((0.0, L, -L), repeat=self.dim - 1):
            keep = np.ones(r.shape, dtype=bool)
            for axis, s in enumerate(shifts):
                if s > 0.0:
                    keep &= coords[axis] - r < 0.0
                elif s < 0.0:
                    keep &= coords[axis] + r > L
            moved = [c[keep] + s if s else c[keep] for c, s in zip(coords, shifts, strict=False)]
            parts.append([*moved, coords[-1][keep], r[keep]])
        return tuple(np.concatenate([p[k] for p in parts]) for k in range(len(cols)))

    @classmethod
    def require_dim(cls, dim: int, message: str) -> None:
        """Raise `InputError` with ``message`` unless the domain holds ``dim``-dimensional
        grains: the one place a measurement for one kind of grain refuses the other."""
        if cls.dim != dim:
            raise InputError(message)

    def check_points(self, points: np.ndarray, name: str) -> np.ndarray:
        """``points`` as an ``(n, dim)`` float array of centres in the domain, or
        `InputError` naming ``name`` and the shape expected."""
        pts = np.asarray(points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != self.dim:
            raise InputError(
                f"{name} must be an (n, {self.dim}) array of centres for a {self.dim}D "
                f"domain (got shape {pts.shape})"
            )
        return pts

    def check_width(self, d_max: float) -> None:
        """Raise `InputError` unless the width is at least four largest diameters.

        Four diameters must be a float: ``d_max`` above a quarter of the largest float
        (4.5e307) is refused with that limit.
        """
        if not 4.0 * d_max < math.inf:
            raise InputError(
                f"the largest diameter {d_max:g} is above {sys.float_info.max / 4.0:.4g}, "
                f"where a {self.side} of four diameters exceeds the largest float; give the "
                "sizes in a larger length unit"
            )
        if self.width < 4.0 * d_max:
            raise InputError(
                f"width {self.width:g} is less than 4 largest diameters (4 * {d_max:g} = "
                f"{4.0 * d_max:g}); use a {self.side} of at least {4.0 * d_max:g} so periodic "
                "images are unambiguous"
            )


class Strip(Domain):
    """The strip of disks: ``[0, L)`` in x above the floor ``y = 0``, periodic in x or
    between hard side walls.

    Parameters
    ----------
    width : float
        Width ``L`` of the strip.
    boundary : {"periodic", "walls"}
        Periodic in x (default) or hard walls at ``x = 0`` and ``x = L``.

    Examples
    --------
    >>> strip = Strip(10.0)
    >>> float(strip.minimum_image(9.0))
    -1.0
    >>> float(strip.wrap(-1.0))
    9.0
    >>> Strip.from_dict(strip.to_dict()) == strip
    True
    """

    kind = "strip"
    dim = 2
    axes = ("x", "y")
    grain = "disk"
    grains = "disks"
    boundaries = BOUNDARIES
    side = "width"
    width_hint = "the strip width"
    named_in_records = False


class Box(Domain):
    """The square box of spheres, ``[0, L) x [0, L)`` above the floor ``z = 0``, periodic
    in x and in y.

    Parameters
    ----------
    width : float
        Side ``L`` of the square box.
    boundary : {"periodic"}
        Only periodic sides: a pack of spheres is a sample of a bulk, and hard side walls
        would add a container effect the study does not want.

    Examples
    --------
    >>> box = Box(10.0)
    >>> box.minimum_image([9.0, -6.0]).tolist()
    [-1.0, 4.0]
    >>> Box.from_dict(box.to_dict()) == box
    True
    """

    kind = "box"
    dim = 3
    axes = ("x", "y", "z")
    grain = "sphere"
    grains = "spheres"
    boundaries = ("periodic",)
    refused_boundary = (
        "a box of spheres is periodic in x and y (got boundary {boundary!r}); "
        "drop the walls option for spheres"
    )
    side = "box side"
    width_hint = "the side of the box"
    named_in_records = True


#: The cases of the domain by the ``kind`` of their record.
DOMAINS: dict[str, type[Domain]] = {Strip.kind: Strip, Box.kind: Box}


def domain_from_dict(d: Mapping[str, Any]) -> Domain:
    """The domain a record (``to_dict`` of a domain) describes.

    Examples
    --------
    >>> domain_from_dict({"kind": "strip", "width": 20.0, "boundary": "walls"})
    Strip(width=20.0, boundary='walls')
    """
    if not isinstance(d, Mapping) or "kind" not in d:
        raise InputError(f"a domain record needs a 'kind' (got {d!r}); e.g. {{'kind': 'strip'}}")
    cls = DOMAINS.get(d["kind"])
    if cls is None:
        raise InputError(f"unknown domain kind {d['kind']!r}; known kinds: {', '.join(DOMAINS)}")
    return cls.from_dict(d)


def as_domain(value: object) -> Domain:
    """``value`` as a domain: a domain passes through, a number is a periodic strip's width.

    Examples
    --------
    >>> as_domain(30)
    Strip(width=30.0, boundary='periodic')
    """
    if isinstance(value, Domain):
        return value
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(
            f"domain must be a Strip or a strip width (got {value!r}); "
            "give e.g. Strip(4000.0, 'periodic')"
        )
    return Strip(float(value))
