"""Rasterisation: a band of a pack as a boolean image, True = pore (PoreSpy's convention).

`rasterize` turns a pack (or a horizontal band of it) into a boolean image, **True =
pore** (void), False = solid. Pixels are square, of side
``h = L / nx`` with ``nx = round(L * resolution / mean_r)``: ``resolution`` is the number of
pixels per mean disk radius (the mean over the disks of the pack), and ``nx`` is whole so
that the image is exactly periodic in x on a periodic strip: a disk crossing ``x = 0`` or
``x = L`` shows on both sides, so the image wraps seamlessly. A pixel is solid when its
*centre* lies strictly inside a disk. The band is ``[y0, y0 + ny h]`` with
``ny = round((y1 - y0) / h)`` whole rows, so the band edges are pixel edges.

Array layout: ``image[i, j]`` is the pixel whose centre is at
``x = (j + 1/2) h``, ``y = y_top - (i + 1/2) h``; row 0 is the top of the band, as in a
photograph of the pack (``.png`` and ``.tif`` look the right way up), and axis 1 is the
periodic direction x.

Rasterisation error: the image porosity ``image.mean()`` differs from porepack's exact
porosity of the same band only through pixels that a disk's circle crosses; each such
pixel is off by at most its area ``h**2``, and they all lie in the annulus of half-width
``sqrt(2) h`` around the circle. `Raster.error_bound` is that rigorous bound (it
shrinks like ``h``); the error seen in practice is much smaller and shrinks faster,
because the centre rule is unbiased and the errors of different disks cancel.

Writing the image to a file is `porepack.io.export.export_image`.

Examples
--------
>>> import porepack
>>> from porepack.measure.raster import rasterize
>>> p = porepack.simulate(mu=1.0, sigma=0.2, width=40.0, height=40.0, seed=3)
>>> raster = rasterize(p, resolution=8)
>>> raster.image.dtype, raster.image.shape[1]
(dtype('bool'), 335)
>>> abs(raster.porosity() - raster.exact_porosity) <= raster.error_bound
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from porepack.checks import check_positive
from porepack.errors import InputError
from porepack.measure.pack import default_window, porosity
from porepack.packing import Packing

__all__ = ["MAX_PIXELS", "Raster", "Window", "rasterize", "resolve_window"]

#: Largest image rasterize makes (pixels); a larger one is an input error.
MAX_PIXELS: Final[int] = 200_000_000

#: A band of a pack: ``"bulk"`` (the default window), ``"full"`` or ``(y0, y1)``.
Window = str | tuple[float, float] | None


@dataclass(frozen=True, eq=False)
class Raster:
    """A boolean image of a band of a pack (True = pore), see :func:`rasterize`.

    Attributes
    ----------
    image : numpy.ndarray
        Read-only bool array ``(ny, nx)``; row 0 at the top of the band, axis 1 along x.
    pixel_size : float
        Side ``h`` of a pixel, in the pack's length unit.
    window : tuple of float
        The band ``(y0, y1)`` the image covers exactly, ``y1 - y0 = ny h``.
    width : float
        Strip width, ``nx h``.
    periodic : bool
        Whether the image wraps in x (a periodic strip).
    resolution : float
        Pixels per mean disk radius, ``mean_r / h`` (close to the one asked for).
    exact_porosity : float
        porepack's exact porosity of the same band.
    error_bound : float
        Rigorous bound on ``|porosity() - exact_porosity|``.
    """

    image: np.ndarray
    pixel_size: float
    window: tuple[float, float]
    width: float
    periodic: bool
    resolution: float
    exact_porosity: float
    error_bound: float

    def porosity(self) -> float:
        """Pore fraction of the image, ``image.mean()``."""
        return float(np.count_nonzero(self.image)) / self.image.size

    def record(self) -> dict[str, Any]:
        """The image's description, as written to the ``.json`` beside it."""
        ny, nx = self.image.shape
        return {
            "shape": [int(ny), int(nx)],
            "pixel_size": self.pixel_size,
            "window": list(self.window),
            "resolution": self.resolution,
            "periodic_x": self.periodic,
            "convention": "True = pore; image[i, j] has its centre at x = (j + 0.5) * "
            "pixel_size, y = window[1] - (i + 0.5) * pixel_size (row 0 at the top)",
            "porosity_image": self.porosity(),
            "porosity_exact": self.exact_porosity,
            "error_bound": self.error_bound,
        }


def resolve_window(packing: Packing, window: Window) -> tuple[float, float]:
    """The band (disks) or slab (spheres) an image covers: ``"bulk"`` (or None), ``"full"``
    or two heights, checked; messages name the pack's height axis (y or z)."""
    if window is None or window == "bulk":
        return default_window(packing)
    if window == "full":
        return 0.0, packing.top
    a = packing.domain.axes[-1]  # the height axis
    if isinstance(window, str):
        raise InputError(f"window must be 'bulk', 'full' or ({a}0, {a}1) (got {window!r})")
    try:
        h0, h1 = (float(v) for v in window)
    except (TypeError, ValueError):
        raise InputError(
            f"window must be 'bulk', 'full' or two numbers ({a}0, {a}1) (got {window!r})"
        ) from None
    if not (math.isfinite(h0) and math.isfinite(h1) and 0.0 <= h0 < h1):
        raise InputError(f"window must satisfy 0 <= {a}0 < {a}1, both finite (got {window!r})")
    return h0, h1


def rasterize(
    packing: Packing,
    *,
    resolution: float = 10.0,
    window: Window = "bulk",
) -> Raster:
    """Rasterise a band of a pack into a boolean image, True = pore (PoreSpy's convention).

    Parameters
    ----------
    packing : Packing
        The pack (at least one disk).
    resolution : float, optional
        Pixels per mean disk radius (default 10); the pixel size is ``L / nx`` with
        ``nx = round(L * resolution / mean_r)``, so the image tiles the strip exactly.
    window : {"bulk", "full"} or tuple of float, optional
        The band to rasterise: the bulk window (default, :meth:`Packing.default_window`),
        ``"full"`` (the floor to the highest disk top) or ``(y0, y1)``. The band is rounded
        to whole rows of pixels: the image covers ``[y0, y0 + ny h]``, ``ny =
        round((y1 - y0) / h)``, one row less if that reached above the highest disk top.

    Returns
    -------
    Raster

    Raises
    ------
    porepack.errors.InputError
        For a pack of spheres (`porepack.measure.voxels.voxelize` is theirs), an empty
        pack, a resolution that is not a positive finite number or that gives more than
        :data:`MAX_PIXELS` pixels, or a bad window.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack import deposit_sequence
    >>> from porepack.measure.raster import rasterize
    >>> p = deposit_sequence(np.array([2.0]), np.array([1.0]), width=8.0, height=5.0)
    >>> raster = rasterize(p, resolution=2, window="full")
    >>> raster.image.shape, raster.pixel_size
    ((4, 16), 0.5)
    >>> (~raster.image).astype(int)
    array([[0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
           [0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
           [0, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
           [0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]])
    """
    packing.domain.require_dim(
        2,
        "rasterize takes a pack of disks; voxelise a pack of spheres with "
        "porepack.measure.voxels.voxelize",
    )
    if packing.n == 0:
        raise InputError("the pack has no disks; there is nothing to rasterise")
    try:
        resolution = check_positive("resolution", resolution)
    except InputError as exc:
        raise InputError(f"{exc} (pixels per mean radius; try 10)") from None
    y0, y1 = resolve_window(packing, window)
    width = float(packing.width)
    mean_r = float(np.mean(packing.r))
    nx = max(1, round(width * float(resolution) / mean_r))
    h = width / nx
    ny = round((y1 - y0) / h)
    if y0 + ny * h > packing.top:  # whole rows, but never above the pack (open air)
        ny = math.floor((packing.top - y0) / h)
    if ny < 1:
        raise InputError(
            f"the window [{y0:g}, {y1:g}] is thinner than one pixel ({h:g}); widen it or "
            "raise the resolution"
        )
    if nx * ny > MAX_PIXELS:
        raise InputError(
            f"the image would have {nx} x {ny} = {nx * ny:,} pixels, more than "
            f"{MAX_PIXELS:,}; lower the resolution or rasterise a smaller window"
        )
    top = y0 + ny * h
    periodic = packing.boundary == "periodic"
    solid = _solid_pixels(packing.x, packing.y, packing.r, h, nx, ny, top, periodic)
    image = ~solid
    image.setflags(write=False)
    window_exact = (y0, top)
    near = (packing.y + packing.r > y0) & (packing.y - packing.r < top)
    r_near = packing.r[near]
    band = 2.0**0.5 * h
    annulus = np.pi * ((r_near + band) ** 2 - np.maximum(r_near - band, 0.0) ** 2)
    bound = min(1.0, float(np.sum(annulus)) / (width * (top - y0)))
    return Raster(
        image=image,
        pixel_size=h,
        window=window_exact,
        width=width,
        periodic=periodic,
        resolution=mean_r / h,
        exact_porosity=porosity(packing, window_exact),
        error_bound=bound,
    )


def _solid_pixels(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    h: float,
    nx: int,
    ny: int,
    top: float,
    periodic: bool,
) -> np.ndarray:
    """Bool ``(ny, nx)``: pixel centres strictly inside a disk, by runs along the rows.

    For each disk and each row its circle spans, the run of columns whose centres are
    inside is ``[j_lo, j_hi]``; on a periodic strip the run is also taken shifted by
    ``+-nx`` (wrapped across the seam). Runs are summed as +1/-1 steps and integrated.
    """
    # rows i whose centre y_i = top - (i + 1/2) h lies strictly within (y - r, y + r)
    i_lo = np.floor((top - y - r) / h - 0.5).astype(np.int64) + 1
    i_hi = np.ceil((top - y + r) / h - 0.5).astype(np.int64) - 1
    i_lo = np.maximum(i_lo, 0)
    i_hi = np.minimum(i_hi, ny - 1)
    counts = np.maximum(i_hi - i_lo + 1, 0)
    disk = np.repeat(np.arange(x.size), counts)
    first = np.repeat(np.cumsum(counts) - counts, counts)
    row = np.repeat(i_lo, counts) + (np.arange(disk.size) - first)
    dy = (top - (row + 0.5) * h) - y[disk]
    half = np.sqrt(np.maximum(r[disk] ** 2 - dy * dy, 0.0))
    xc = x[disk]
    j_lo = np.floor((xc - half) / h - 0.5).astype(np.int64) + 1
    j_hi = np.ceil((xc + half) / h - 0.5).astype(np.int64) - 1
    steps = np.zeros(ny * (nx + 1), dtype=np.int64)
    for shift in (0, nx, -nx) if periodic else (0,):
        a = np.maximum(j_lo + shift, 0)
        b = np.minimum(j_hi + shift, nx - 1)
        ok = a <= b
        base = row[ok] * (nx + 1)
        steps += np.bincount(base + a[ok], minlength=steps.size)
        steps -= np.bincount(base + b[ok] + 1, minlength=steps.size)
    cover = np.cumsum(steps.reshape(ny, nx + 1), axis=1)[:, :nx]
    return cover > 0
