"""The exact path of every grain of a deposition: falls and arcs (docs/films.md).

A path is a list of segments, each a straight `LINE` (a fall, or the settle of a sphere
onto its exact rest) or an `ARC` of a circle ``c(t) = centre + radius (cos t e1 + sin t e2)``
from ``t0`` to ``t1`` (a roll on a pivot, or down the groove of two spheres). Segment end
points are stored exactly as the kernel computed them, so the end of one segment is the
start of the next and the last end is the grain's resting centre. `Paths` evaluates the
position of a grain at an arc length along its path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from porepack.domain import nearest_image, wrap_periodic
from porepack.errors import InputError

__all__ = ["ARC", "LINE", "Paths", "drop_heights"]

#: A straight segment.
LINE = 0
#: A circular arc.
ARC = 1

_FIELDS = ("offsets", "kind", "start", "end", "centre", "radius", "e1", "e2", "t0", "t1")


def drop_heights(heights: np.ndarray, r: np.ndarray, d_max: float) -> np.ndarray:
    """Where each grain's path starts: ``d_max`` above the highest top of the grains before.

    Examples
    --------
    >>> drop_heights(np.array([1.0, 1.0, 2.7]), np.ones(3), 2.0).tolist()
    [2.0, 4.0, 4.0]
    """
    tops = np.asarray(heights, dtype=float) + np.asarray(r, dtype=float)
    before = np.concatenate(([0.0], np.maximum.accumulate(tops)[:-1])) if tops.size else tops
    return before + float(d_max)


@dataclass(frozen=True, eq=False)
class Paths:
    """The recorded paths of the ``n`` grains of a pack, in deposition order.

    Attributes
    ----------
    dim : int
        2 (disks: points ``(x, y)``) or 3 (spheres: ``(x, y, z)``).
    width : float
        Strip width or box side.
    periodic : bool
        Whether ``x`` (and ``y`` for spheres) is periodic; points are wrapped into
        ``[0, width)`` then.
    offsets : numpy.ndarray
        ``(n + 1,)``: the segments of grain ``i`` are rows ``offsets[i]:offsets[i + 1]``.
    kind : numpy.ndarray
        `LINE` or `ARC` per segment.
    start, end : numpy.ndarray
        ``(m, dim)`` end points of each segment, exactly as deposited.
    centre, e1, e2 : numpy.ndarray
        ``(m, dim)`` centre and orthonormal plane of each arc (unused for lines).
    radius, t0, t1 : numpy.ndarray
        ``(m,)`` radius and angles of each arc (unused for lines).
    """

    dim: int
    width: float
    periodic: bool
    offsets: np.ndarray
    kind: np.ndarray
    start: np.ndarray
    end: np.ndarray
    centre: np.ndarray
    radius: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    t0: np.ndarray
    t1: np.ndarray

    def __post_init__(self) -> None:
        m = int(self.kind.shape[0])
        if self.offsets.ndim != 1 or self.offsets.size < 1 or int(self.offsets[-1]) != m:
            raise InputError("path offsets do not match the number of segments")
        for name in ("start", "end", "centre", "e1", "e2"):
            if getattr(self, name).shape != (m, self.dim):
                raise InputError(f"path field {name!r} has the wrong shape")
        for name in _FIELDS:
            getattr(self, name).setflags(write=False)

    @property
    def n(self) -> int:
        """Number of grains."""
        return int(self.offsets.size - 1)

    def __len__(self) -> int:
        return self.n

    def _delta(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``b - a`` with the minimum image in the periodic axes."""
        d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        if self.periodic:
            d[..., : self.dim - 1] = nearest_image(d[..., : self.dim - 1], self.width)
        return d

    def _wrapped(self, p: np.ndarray) -> np.ndarray:
        if self.periodic:
            p[..., : self.dim - 1] = wrap_periodic(p[..., : self.dim - 1], self.width)
        return p

    @property
    def lengths(self) -> np.ndarray:
        """Arc length of every segment."""
        line = np.linalg.norm(self._delta(self.start, self.end), axis=1)
        arc = self.radius * np.abs(self.t1 - self.t0)
        return np.where(self.kind == ARC, arc, line)

    def segments(self, i: int) -> slice:
        """The rows of grain ``i``'s segments."""
        if not 0 <= i < self.n:
            raise InputError(f"grain {i} is not in the paths of {self.n} grains")
        return slice(int(self.offsets[i]), int(self.offsets[i + 1]))

    def length(self, i: int) -> float:
        """Total arc length of grain ``i``'s path."""
        return float(self.lengths[self.segments(i)].sum())

    def first(self, i: int) -> np.ndarray:
        """Where grain ``i``'s path starts (its drop position)."""
        return np.array(self.start[self.segments(i).start])

    def last(self, i: int) -> np.ndarray:
        """Where grain ``i``'s path ends (its resting centre)."""
        return np.array(self.end[self.segments(i).stop - 1])

    def position(self, i: int, s: np.ndarray | float) -> np.ndarray:
        """Centre of grain ``i`` after the arc length ``s`` along its path.

        ``s`` (scalar or array) is clipped to ``[0, length(i)]``; returns points of shape
        ``(..., dim)``. The ends of each segment come back exactly as stored.
        """
        rows = self.segments(i)
        seg_len = self.lengths[rows]
        cum = np.concatenate(([0.0], np.cumsum(seg_len)))
        s_arr = np.clip(np.asarray(s, dtype=float), 0.0, cum[-1])
        flat = s_arr.reshape(-1)
        local = np.clip(np.searchsorted(cum, flat, side="right") - 1, 0, seg_len.size - 1)
        with np.errstate(invalid="ignore", divide="ignore"):
            f = np.where(seg_len[local] > 0, (flat - cum[local]) / seg_len[local], 1.0)
        f = np.clip(f, 0.0, 1.0)
        k = rows.start + local
        out = self.start[k] + f[:, None] * self._delta(self.start[k], self.end[k])
        arc = self.kind[k] == ARC
        if arc.any():
            t = self.t0[k] + f * (self.t1[k] - self.t0[k])
            on = self.centre[k] + self.radius[k, None] * (
                np.cos(t)[:, None] * self.e1[k] + np.sin(t)[:, None] * self.e2[k]
            )
            out[arc] = on[arc]
        at_start = f == 0.0
        at_end = f == 1.0
        out[at_start] = self.start[k[at_start]]
        out[at_end] = self.end[k[at_end]]
        return self._wrapped(out).reshape(*s_arr.shape, self.dim)

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The arrays of an ``.npz`` file (`from_arrays` reads them back)."""
        meta = np.array([self.dim, self.width, float(self.periodic)])
        return {"meta": meta, **{name: np.asarray(getattr(self, name)) for name in _FIELDS}}

    @classmethod
    def from_arrays(cls, arrays: dict[str, np.ndarray]) -> Paths:
        """The paths saved by `to_arrays`."""
        missing = [name for name in ("meta", *_FIELDS) if name not in arrays]
        if missing:
            raise InputError(f"the paths lack the arrays {', '.join(missing)}")
        meta = np.asarray(arrays["meta"], dtype=float)
        fields = {name: np.array(arrays[name]) for name in _FIELDS}
        fields["offsets"] = fields["offsets"].astype(np.int64)
        fields["kind"] = fields["kind"].astype(np.int8)
        return cls(dim=int(meta[0]), width=float(meta[1]), periodic=bool(meta[2]), **fields)
