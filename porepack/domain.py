"""Domains: the periodic strip (disks) and the periodic box (spheres), the one owner of wrapping.

Convention: the strip is ``[0, L)`` in x, unbounded above the floor ``y = 0``. With
periodic boundaries a coordinate is wrapped into ``[0, L)`` and differences are taken as
the minimum image ``mod(dx + L/2, L) - L/2``, which lies in ``[-L/2, L/2)``. With hard
walls nothing wraps and differences are plain.

The box ``[0, L) x [0, L)`` (`Box`) is periodic in x and in y, with the same wrapping and
minimum image in each of the two horizontal directions; the floor is ``z = 0``.

A domain is described by a small record, ``{"kind": "strip", "width": L, "boundary":
...}`` (`Strip.to_dict`) or ``{"kind": "box", "width": L, "boundary": "periodic"}``
(`Box.to_dict`), read back by `domain_from_dict`; ``kind`` and ``dim`` tell them apart.

The scalar helpers are compiled with numba so the deposition kernel can call them; they
also run as plain Python through their ``py_func`` attribute.
"""

from __future__ import annotations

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
    "minimum_image",
    "wrap",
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


@njit(cache=True, inline="always")
def minimum_image(dx: float, width: float, periodic: bool) -> float:
    """Shortest signed x difference ``dx`` on a strip of the given width."""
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
    """Map ``x`` into ``[0, width)`` on a periodic strip; unchanged with walls."""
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


@dataclass(frozen=True)
class Strip:
    """A strip of given width with periodic x or hard side walls.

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

    #: Registry name of the domain, the ``"kind"`` of its record.
    kind: ClassVar[str] = "strip"
    #: Dimension of the space the disks live in.
    dim: ClassVar[int] = 2

    #: Names of the coordinate axes, the height last.
    axes: ClassVar[tuple[str, ...]] = ("x", "y")
    #: The grain the domain holds, singular and plural.
    grain: ClassVar[str] = "disk"
    grains: ClassVar[str] = "disks"

    width: float
    boundary: Boundary = "periodic"

    def __post_init__(self) -> None:
        if self.boundary not in BOUNDARIES:
            raise InputError(
                f"unknown boundary {self.boundary!r}; use one of {', '.join(BOUNDARIES)}"
            )
        object.__setattr__(self, "width", _side(self.width))

    @property
    def periodic(self) -> bool:
        """True for a periodic strip."""
        return self.boundary == "periodic"

    def to_dict(self) -> dict[str, Any]:
        """The record ``{"kind": "strip", "width": L, "boundary": ...}``."""
        return {"kind": self.kind, "width": self.width, "boundary": self.boundary}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Strip:
        """Inverse of `to_dict`; ``boundary`` defaults to ``"periodic"``.

        Raises
        ------
        InputError
            If the record is of another kind or lacks the width.
        """
        if not isinstance(d, Mapping):
            raise InputError(f"a domain record must be an object (got {d!r})")
        if d.get("kind", cls.kind) != cls.kind:
            raise InputError(f"domain record of kind {d.get('kind')!r} is not a {cls.kind!r}")
        if "width" not in d:
            raise InputError("strip record lacks the key 'width'; give the strip width")
        return cls(d["width"], d.get("boundary", "periodic"))

    def minimum_image(self, dx: np.ndarray | float) -> np.ndarray:
        """Minimum-image x difference (plain difference with walls)."""
        dx = np.asarray(dx, dtype=float)
        if not self.periodic:
            return dx
        L = self.width
        return np.mod(dx + 0.5 * L, L) - 0.5 * L

    def wrap(self, x: np.ndarray | float) -> np.ndarray:
        """Wrap x into ``[0, L)`` (unchanged with walls)."""
        x = np.asarray(x, dtype=float)
        if not self.periodic:
            return x
        w = np.mod(x, self.width)
        return np.where(w >= self.width, 0.0, w)

    def ghost_copies(
        self, x: np.ndarray, y: np.ndarray, r: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The disks plus copies shifted by ``+-L`` of those crossing ``x = 0`` or ``x = L``.

        With walls nothing crosses, so the disks come back unchanged.

        Examples
        --------
        >>> import numpy as np
        >>> xs, ys, rs = Strip(10.0).ghost_copies(np.array([0.5, 5.0]), np.ones(2), np.ones(2))
        >>> xs.tolist()
        [0.5, 5.0, 10.5]
        """
        x, y, r = (np.asarray(a, dtype=float) for a in (x, y, r))
        if not self.periodic:
            return x, y, r
        left = x - r < 0.0
        right = x + r > self.width
        xs = np.concatenate([x, x[left] + self.width, x[right] - self.width])
        ys = np.concatenate([y, y[left], y[right]])
        rs = np.concatenate([r, r[left], r[right]])
        return xs, ys, rs

    def check_width(self, d_max: float) -> None:
        """Raise `InputError` unless the strip is at least four largest diameters wide."""
        if self.width < 4.0 * d_max:
            raise InputError(
                f"width {self.width:g} is less than 4 largest diameters (4 * {d_max:g} = "
                f"{4.0 * d_max:g}); use a width of at least {4.0 * d_max:g} so periodic "
                "images are unambiguous"
            )


@dataclass(frozen=True)
class Box:
    """The square box ``[0, L) x [0, L)`` of sphere packs, periodic in x and in y.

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

    #: Registry name of the domain, the ``"kind"`` of its record.
    kind: ClassVar[str] = "box"
    #: Dimension of the space the spheres live in.
    dim: ClassVar[int] = 3

    #: Names of the coordinate axes, the height last.
    axes: ClassVar[tuple[str, ...]] = ("x", "y", "z")
    #: The grain the domain holds, singular and plural.
    grain: ClassVar[str] = "sphere"
    grains: ClassVar[str] = "spheres"

    width: float
    boundary: Boundary = "periodic"

    def __post_init__(self) -> None:
        if self.boundary != "periodic":
            raise InputError(
                f"a box of spheres is periodic in x and y (got boundary {self.boundary!r}); "
                "drop the walls option for spheres"
            )
        object.__setattr__(self, "width", _side(self.width))

    @property
    def periodic(self) -> bool:
        """Always True: the box is periodic in x and y."""
        return True

    def to_dict(self) -> dict[str, Any]:
        """The record ``{"kind": "box", "width": L, "boundary": "periodic"}``."""
        return {"kind": self.kind, "width": self.width, "boundary": self.boundary}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Box:
        """Inverse of `to_dict`.

        Raises
        ------
        InputError
            If the record is of another kind or lacks the width.
        """
        if not isinstance(d, Mapping):
            raise InputError(f"a domain record must be an object (got {d!r})")
        if d.get("kind") != cls.kind:
            raise InputError(f"domain record of kind {d.get('kind')!r} is not a {cls.kind!r}")
        if "width" not in d:
            raise InputError("box record lacks the key 'width'; give the side of the box")
        return cls(d["width"], d.get("boundary", "periodic"))

    def minimum_image(self, d: np.ndarray | float) -> np.ndarray:
        """Minimum-image difference, in ``[-L/2, L/2)``, of x or y differences."""
        d = np.asarray(d, dtype=float)
        L = self.width
        return np.mod(d + 0.5 * L, L) - 0.5 * L

    def wrap(self, x: np.ndarray | float) -> np.ndarray:
        """Wrap x or y coordinates into ``[0, L)``."""
        w = np.mod(np.asarray(x, dtype=float), self.width)
        return np.where(w >= self.width, 0.0, w)

    def ghost_copies(
        self, x: np.ndarray, y: np.ndarray, z: np.ndarray, r: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The spheres plus their copies shifted by ``+-L`` across the seams and corners.

        A sphere crossing ``x = 0`` gets a copy at ``x + L``, one crossing ``y = L`` a copy at
        ``y - L``, and one crossing both a copy across the corner too.

        Examples
        --------
        >>> import numpy as np
        >>> one = np.ones(1)
        >>> xs, ys, zs, rs = Box(10.0).ghost_copies(0.5 * one, 9.5 * one, one, one)
        >>> sorted(zip(xs.tolist(), ys.tolist()))
        [(0.5, -0.5), (0.5, 9.5), (10.5, -0.5), (10.5, 9.5)]
        """
        x, y, z, r = (np.asarray(a, dtype=float) for a in (x, y, z, r))
        L = self.width
        parts = []
        for sx in (0.0, L, -L):
            mx = np.ones(x.shape, bool) if sx == 0 else (x - r < 0) if sx > 0 else (x + r > L)
            for sy in (0.0, L, -L):
                my = np.ones(y.shape, bool) if sy == 0 else (y - r < 0) if sy > 0 else (y + r > L)
                m = mx & my
                parts.append((x[m] + sx, y[m] + sy, z[m], r[m]))
        xs, ys, zs, rs = (np.concatenate([p[k] for p in parts]) for k in range(4))
        return xs, ys, zs, rs

    def check_width(self, d_max: float) -> None:
        """Raise `InputError` unless the box side is at least four largest diameters."""
        if self.width < 4.0 * d_max:
            raise InputError(
                f"width {self.width:g} is less than 4 largest diameters (4 * {d_max:g} = "
                f"{4.0 * d_max:g}); use a box side of at least {4.0 * d_max:g} so periodic "
                "images are unambiguous"
            )


#: A deposition domain: the strip of disks or the box of spheres.
Domain = Strip | Box

#: Domain classes by the ``kind`` of their record.
DOMAINS: dict[str, type[Strip] | type[Box]] = {Strip.kind: Strip, Box.kind: Box}


def domain_from_dict(d: Mapping[str, Any]) -> Strip | Box:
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


def as_domain(value: object) -> Strip | Box:
    """``value`` as a domain: a domain passes through, a number is a periodic strip's width.

    Examples
    --------
    >>> as_domain(30)
    Strip(width=30.0, boundary='periodic')
    """
    if isinstance(value, Strip | Box):
        return value
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(
            f"domain must be a Strip or a strip width (got {value!r}); "
            "give e.g. Strip(4000.0, 'periodic')"
        )
    return Strip(float(value))
