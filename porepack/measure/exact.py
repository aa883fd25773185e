"""Exact porosity of a pack of non-overlapping disks in horizontal bands.

A disk of radius ``r`` centred at height ``y`` has the area
``A_below(u) = r^2 acos(-u/r) + u sqrt(r^2 - u^2)``, ``u = clip(t - y, -r, r)``, below the
line ``y = t``. The solid area between two lines ``y0 < y1`` is the sum of
``A_below(y1 - y) - A_below(y0 - y)`` over the disks; on a periodic strip (or between
walls) with no overlaps that is exact, and the porosity is
``1 - solid / (L (y1 - y0))``.

Radii outside ``[2**-128, 2**128]`` (where ``r^2`` over- or underflows) are measured in the
scaled units ``2**-e`` of `length_units`, exactly: a power of two scales floats exactly and
porosity is a ratio.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numba import njit

from porepack.errors import InputError
from porepack.psd.scale import unit_exponent

__all__ = [
    "area_below",
    "band_porosity",
    "band_solid_area",
    "bulk_window",
    "column_profile",
    "length_units",
    "slice_porosity",
    "top_envelope_minimum",
]


def length_units(r: np.ndarray) -> int:
    """The exponent ``e`` of the units ``2**-e`` grains of radii ``r`` are measured in.

    0 (the lengths as given) when the radii lie in ``[2**-128, 2**128]`` or there are none,
    else the ``e`` that brings the largest radius into ``[0.5, 1)``
    (`porepack.psd.scale.unit_exponent`).

    Examples
    --------
    >>> import numpy as np
    >>> length_units(np.array([1.0, 3.0])), length_units(np.array([2.0**-900]))
    (0, 899)
    """
    r = np.asarray(r, dtype=float)
    if r.size == 0:
        return 0
    lo, hi = float(np.min(r)), float(np.max(r))
    if not (lo > 0.0 and hi < math.inf):
        return 0
    return unit_exponent(lo, hi)


def _scaled(e: int, *lengths: np.ndarray) -> tuple[np.ndarray, ...]:
    return tuple(np.ldexp(np.asarray(a, dtype=float), e) for a in lengths)


def _scaled_window(window: tuple[float, float], e: int) -> tuple[float, float]:
    y0, y1 = _check_window(window)
    return math.ldexp(y0, e), math.ldexp(y1, e)


def area_below(t: np.ndarray | float, y: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Area of each disk ``(y, r)`` that lies below the horizontal line ``y = t``.

    Examples
    --------
    >>> import numpy as np
    >>> a = area_below(0.0, np.array([0.0]), np.array([1.0]))
    >>> bool(np.isclose(a[0], np.pi / 2))
    True
    """
    u = np.clip(np.asarray(t, dtype=float) - y, -r, r)
    ratio = np.clip(-u / r, -1.0, 1.0)
    return r * r * np.arccos(ratio) + u * np.sqrt(np.maximum(r * r - u * u, 0.0))


def band_solid_area(y: np.ndarray, r: np.ndarray, y0: float, y1: float) -> float:
    """Total disk area between the lines ``y = y0`` and ``y = y1`` (``y0 < y1``)."""
    y = np.asarray(y, dtype=float)
    r = np.asarray(r, dtype=float)
    near = (y + r > y0) & (y - r < y1)
    yn, rn = y[near], r[near]
    return float(np.sum(area_below(y1, yn, rn) - area_below(y0, yn, rn)))


def band_porosity(
    y: np.ndarray, r: np.ndarray, width: float, window: tuple[float, float]
) -> float:
    """Porosity of the band ``window = (y0, y1)`` of a strip of the given width.

    Examples
    --------
    Two unit disks side by side on a strip of width 4, band through their centres:

    >>> import numpy as np
    >>> phi = band_porosity(np.array([1.0, 1.0]), np.array([1.0, 1.0]), 4.0, (0.0, 2.0))
    >>> bool(np.isclose(phi, 1 - np.pi / 4))
    True
    """
    y0, y1 = _check_window(window)
    e = length_units(r)
    if e:
        ys, rs = _scaled(e, y, r)
        return band_porosity(ys, rs, math.ldexp(width, e), _scaled_window(window, e))
    return 1.0 - band_solid_area(y, r, y0, y1) / (width * (y1 - y0))


def slice_porosity(
    y: np.ndarray,
    r: np.ndarray,
    width: float,
    thickness: float,
    *,
    top: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Porosity in horizontal slices of the given thickness from the floor up.

    Exact (the band formula per slice); each disk is evaluated only in the slices it
    spans, so the cost is about N (1 + d / thickness) + slices for disks of diameter d,
    not N x slices.

    Parameters
    ----------
    y, r : numpy.ndarray
        Centre heights and radii.
    width : float
        Strip width.
    thickness : float
        Slice thickness (> 0).
    top : float, optional
        Height of the profile's top; the highest disk top by default.

    Returns
    -------
    edges : numpy.ndarray
        Slice edges, ``len(phi) + 1`` values starting at 0.
    phi : numpy.ndarray
        Porosity of each slice.
    """
    if not np.isfinite(thickness) or thickness <= 0:
        raise InputError(f"slice thickness must be a positive number (got {thickness!r})")
    y = np.asarray(y, dtype=float)
    r = np.asarray(r, dtype=float)
    e = length_units(r)
    if e:
        ys, rs = _scaled(e, y, r)
        edges, phi = slice_porosity(
            ys, rs, math.ldexp(width, e), math.ldexp(thickness, e),
            top=None if top is None else math.ldexp(top, e),
        )  # fmt: skip
        return np.ldexp(edges, -e), phi
    if top is None:
        top = float(np.max(y + r)) if y.size else thickness
    nslices = max(1, int(np.ceil(top / thickness)))
    edges = thickness * np.arange(nslices + 1, dtype=float)
    return edges, 1.0 - _slice_solid(y, r, edges) / (width * thickness)


#: Largest number of (disk, slice) pairs `_slice_solid` evaluates at once.
_PAIRS_PER_BLOCK = 1 << 20


def _slice_solid(
    y: np.ndarray,
    r: np.ndarray,
    edges: np.ndarray,
    below: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray] = area_below,
) -> np.ndarray:
    """Disk area in each slice ``[edges[k], edges[k + 1]]`` (equally spaced edges from 0).

    Each disk adds ``A_below(top) - A_below(bottom)`` to the slices it spans only, so the
    cost is O(N + slices + spanned slices), about O(N (1 + d / thickness) + slices) for
    disks of diameter d, instead of O(N x slices); disks are taken in blocks of at most
    `_PAIRS_PER_BLOCK` (disk, slice) pairs to bound the memory. ``below(t, y, r)`` is the
    part of a grain below the plane at ``t``: `area_below` for disks, the cap volume for
    spheres (`porepack.measure.spheres.volume_below`).
    """
    nslices = edges.size - 1
    thickness = float(edges[1] - edges[0])
    first = np.clip(np.floor((y - r) / thickness), 0, nslices).astype(np.int64)
    last = np.clip(np.floor((y + r) / thickness), -1, nslices - 1).astype(np.int64)
    counts = np.maximum(last - first + 1, 0)
    ends = np.cumsum(counts)
    solid = np.zeros(nslices)
    lo = 0
    while lo < y.size:
        # the disks lo .. hi - 1 hold at most _PAIRS_PER_BLOCK pairs (at least one disk)
        done = ends[lo - 1] if lo else 0
        hi = max(lo + 1, int(np.searchsorted(ends, done + _PAIRS_PER_BLOCK, side="right")))
        c = counts[lo:hi]
        disk = np.repeat(np.arange(lo, hi), c)
        start = np.repeat(np.cumsum(c) - c, c)
        k = np.repeat(first[lo:hi], c) + (np.arange(disk.size) - start)
        yd, rd = y[disk], r[disk]
        part = below(edges[k + 1], yd, rd) - below(edges[k], yd, rd)
        solid += np.bincount(k, weights=part, minlength=nslices)
        lo = hi
    return solid


@njit(cache=True)
def _upper_envelope(
    x: np.ndarray, y: np.ndarray, r: np.ndarray, width: float, nsamples: int, periodic: bool
) -> np.ndarray:
    """Height of the union's upper boundary at ``nsamples`` equally spaced x in [0, width)."""
    step = width / nsamples
    env = np.zeros(nsamples)
    for j in range(x.shape[0]):
        lo = math.ceil((x[j] - r[j]) / step)
        hi = math.floor((x[j] + r[j]) / step)
        for k in range(lo, hi + 1):
            if periodic:
                kk = k % nsamples
            elif k < 0 or k >= nsamples:
                continue
            else:
                kk = k
            dx = k * step - x[j]
            h = y[j] + math.sqrt(max(r[j] * r[j] - dx * dx, 0.0))
            if h > env[kk]:
                env[kk] = h
    return env


@njit(cache=True)
def _vertical_solid(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    width: float,
    nlines: int,
    y0: float,
    y1: float,
    periodic: bool,
) -> np.ndarray:
    """Solid length inside ``[y0, y1]`` along ``nlines`` vertical lines at cell midpoints."""
    step = width / nlines
    solid = np.zeros(nlines)
    for j in range(x.shape[0]):
        if y[j] + r[j] <= y0 or y[j] - r[j] >= y1:
            continue
        lo = math.ceil((x[j] - r[j]) / step - 0.5)
        hi = math.floor((x[j] + r[j]) / step - 0.5)
        for k in range(lo, hi + 1):
            if periodic:
                kk = k % nlines
            elif k < 0 or k >= nlines:
                continue
            else:
                kk = k
            dx = (k + 0.5) * step - x[j]
            h = math.sqrt(max(r[j] * r[j] - dx * dx, 0.0))
            top = min(y[j] + h, y1)
            bottom = max(y[j] - h, y0)
            if top > bottom:
                solid[kk] += top - bottom
    return solid


def column_profile(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    width: float,
    window: tuple[float, float],
    thickness: float,
    *,
    periodic: bool = True,
    lines_per_radius: int = 16,
) -> tuple[np.ndarray, np.ndarray]:
    """Porosity in vertical slices of the band ``window``, from ``x = 0`` across the strip.

    Each slice's solid fraction is the mean solid length along vertical lines (midpoint
    rule, ``lines_per_radius`` lines per smallest radius), so the profile is sampled, not
    exact; its mean over the strip converges to `band_porosity`. With walls it shows the
    ordered layers next to each wall.

    Returns
    -------
    edges : numpy.ndarray
        Slice edges in x.
    phi : numpy.ndarray
        Porosity of each slice.
    """
    y0, y1 = _check_window(window)
    if not np.isfinite(thickness) or thickness <= 0:
        raise InputError(f"slice thickness must be a positive number (got {thickness!r})")
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    r = np.asarray(r, dtype=float)
    nslices = max(1, round(width / thickness))
    per_slice = max(1, int(np.ceil(thickness * lines_per_radius / float(np.min(r)))))
    solid = _vertical_solid(x, y, r, float(width), nslices * per_slice, y0, y1, periodic)
    fraction = solid.reshape(nslices, per_slice).mean(axis=1) / (y1 - y0)
    return np.linspace(0.0, width, nslices + 1), 1.0 - fraction


def top_envelope_minimum(
    x: np.ndarray, y: np.ndarray, r: np.ndarray, width: float, *, periodic: bool = True
) -> float:
    """Lowest point of the upper envelope of the disks over ``[0, width)``.

    The envelope is sampled at a spacing of a sixteenth of the smallest radius (with a
    periodic strip, disks crossing the seam count on both sides); gaps that no disk covers
    count as the floor, height 0.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    r = np.asarray(r, dtype=float)
    if x.size == 0:
        return 0.0
    e = length_units(r)
    if e:
        xs, ys, rs = _scaled(e, x, y, r)
        low = top_envelope_minimum(xs, ys, rs, math.ldexp(width, e), periodic=periodic)
        return math.ldexp(low, -e)
    step = float(np.min(r)) / 16.0
    nsamples = int(np.ceil(width / step))
    envelope = _upper_envelope(x, y, r, float(width), nsamples, periodic)
    return float(np.min(envelope))


def bulk_window(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    width: float,
    d_max: float,
    *,
    periodic: bool = True,
) -> tuple[float, float]:
    """Default measurement window: the bulk between the floor layer and the rough top.

    ``y0 = 2 d_max`` and ``y1 = (lowest point of the top envelope) - d_max``. Raises
    `InputError` when the pack is too shallow to have a bulk.
    """
    y0 = 2.0 * d_max
    y1 = top_envelope_minimum(x, y, r, width, periodic=periodic) - d_max
    if y1 <= y0:
        raise InputError(
            f"the pack is too shallow for the default bulk window (y0 = 2 d_max = {y0:g}, "
            f"lowest top - d_max = {y1:g}); deposit a taller pack or give an explicit window"
        )
    return y0, y1


def _check_window(window: tuple[float, float]) -> tuple[float, float]:
    try:
        y0, y1 = (float(v) for v in window)
    except (TypeError, ValueError) as exc:
        raise InputError(f"window must be two numbers y0,y1 (got {window!r})") from exc
    if not (np.isfinite(y0) and np.isfinite(y1)):
        raise InputError(f"window bounds must be finite (got {y0!r}, {y1!r})")
    if not y1 > y0:
        raise InputError(f"window needs y0 < y1 (got y0={y0:g}, y1={y1:g}); swap or widen it")
    if y0 < 0:
        raise InputError(f"window starts below the floor (y0={y0:g} < 0); use y0 >= 0")
    return y0, y1
