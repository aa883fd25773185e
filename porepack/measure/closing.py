"""When each pore of a pack of disks closes: the grain that cuts it off from the open top.

A void pixel *closes* when its void component loses its connection to the open space
above the pack (docs/films.md, section 4). The image is a band of square pixels from
``y0`` up to ``top`` (above the highest disk, so its top row is open air), laid out as in
`porepack.measure.raster`: ``image[i, j]`` has its centre at ``x = (j + 1/2) h``, ``y = top
- (i + 1/2) h``; a pixel is covered by a disk when its centre lies strictly inside it.

After grains ``0..k`` the void is the set of pixels whose first covering grain is above
``k``. For the connectivity every disk is grown by `SEAL` pixels: two touching disks then
cover their contact, which a void pixel centre on the tangent line would otherwise leak
through (a gap narrower than that counts as closed, as a picture at this resolution shows
it). Backwards in ``k`` the void only grows, so connection to the top only grows: one
pass of a union-find over the pixels (4-neighbours, across the seam when periodic, a
virtual node above the top row) adds the pixels of grain ``k`` and merges their void
neighbours; when a component joins the top component, each of its pixels (kept as a
linked list per component) closes at grain ``k``. The pass is O(pixels).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from porepack.checks import check_positive
from porepack.errors import InputError
from porepack.packing import Packing

__all__ = ["SEAL", "ClosingMap", "closing_order"]

#: Disks are grown by this many pixels for the connectivity of the void (half a pixel
#: diagonal: a contact between touching disks is always sealed).
SEAL = 0.75


@dataclass(frozen=True, eq=False)
class ClosingMap:
    """The first covering grain and the closing grain of every pixel of a band.

    Attributes
    ----------
    first_cover : numpy.ndarray
        ``(ny, nx)`` int64: the lowest index of a disk covering the pixel's centre, ``n``
        if none (the pixel is void in the final pack).
    sealed_cover : numpy.ndarray
        The same for the disks grown by `SEAL` pixels: the raster the connectivity uses.
    closing : numpy.ndarray
        ``(ny, nx)`` int64: the grain whose placement disconnects the pixel from the open
        top (the smallest ``c`` with the pixel cut off after grains ``0..c``, in the sealed
        raster; for a covered pixel at most its covering grain), ``n`` if it is still open
        after the last grain.
    n : int
        The number of grains.
    pixel_size, y0, top : float
        The pixel side and the band ``[y0, top]``.
    periodic : bool
        Whether the band wraps across ``x = 0``.
    """

    first_cover: np.ndarray
    sealed_cover: np.ndarray
    closing: np.ndarray
    n: int
    pixel_size: float
    y0: float
    top: float
    periodic: bool

    def closed_pores(self, grains: int) -> np.ndarray:
        """Bool ``(ny, nx)``: the final pore pixels cut off once ``grains`` grains rest
        (pore pixels of the sealed raster: a rim of `SEAL` pixels around each disk is
        left out)."""
        return (self.sealed_cover == self.n) & (self.closing < grains)


@njit(cache=True)
def _first_cover(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    h: float,
    nx: int,
    ny: int,
    top: float,
    periodic: bool,
    grow: float,
) -> np.ndarray:
    """The lowest index of a disk (grown by ``grow``) covering each pixel centre (``n``
    where none)."""
    n = x.shape[0]
    out = np.full((ny, nx), n, dtype=np.int64)
    r = r + grow
    for k in range(n - 1, -1, -1):
        i_lo = max(0, math.floor((top - y[k] - r[k]) / h - 0.5))
        i_hi = min(ny - 1, math.ceil((top - y[k] + r[k]) / h - 0.5))
        for i in range(i_lo, i_hi + 1):
            dy = top - (i + 0.5) * h - y[k]
            q = r[k] * r[k] - dy * dy
            if q <= 0.0:
                continue
            half = math.sqrt(q)
            j_lo = math.floor((x[k] - half) / h - 0.5)
            j_hi = math.ceil((x[k] + half) / h - 0.5)
            for j in range(j_lo, j_hi + 1):
                dx = (j + 0.5) * h - x[k]
                if dx * dx + dy * dy >= r[k] * r[k]:
                    continue
                if periodic:
                    jj = j % nx
                elif j < 0 or j >= nx:
                    continue
                else:
                    jj = j
                out[i, jj] = k
    return out


@njit(cache=True)
def _find(parent: np.ndarray, p: int) -> int:
    while parent[p] != p:
        parent[p] = parent[parent[p]]
        p = parent[p]
    return p


@njit(cache=True)
def _closing(first: np.ndarray, n: int, periodic: bool) -> np.ndarray:
    """The closing grain of every pixel by the backward union-find of the module doc."""
    ny, nx = first.shape
    size = ny * nx
    top = size  # the virtual node of the open space above
    parent = np.arange(size + 1)
    nxt = np.full(size + 1, -1, dtype=np.int64)
    tail = np.arange(size + 1)
    void = np.zeros(size, dtype=np.bool_)
    closing = np.full(size, -1, dtype=np.int64)
    flat = first.ravel()
    # pixels by first covering grain, the never covered (n) first
    order = np.argsort(-flat, kind="mergesort")
    pos = 0
    for k in range(n, -1, -1):
        while pos < size and flat[order[pos]] == k:
            p = order[pos]
            pos += 1
            void[p] = True
            i = p // nx
            j = p - i * nx
            for d in range(5):
                if d == 0:
                    if i != 0:
                        continue
                    q = top
                elif d == 1:
                    if i == 0:
                        continue
                    q = p - nx
                elif d == 2:
                    if i == ny - 1:
                        continue
                    q = p + nx
                elif d == 3:
                    if j == 0 and not periodic:
                        continue
                    q = p - 1 if j > 0 else p + nx - 1
                else:
                    if j == nx - 1 and not periodic:
                        continue
                    q = p + 1 if j < nx - 1 else p - nx + 1
                if q != top and not void[q]:
                    continue
                a = _find(parent, p)
                b = _find(parent, q)
                if a == b:
                    continue
                ta = _find(parent, top)
                if a == ta or b == ta:
                    # the other component joins the open top now: its pixels close at k
                    other = b if a == ta else a
                    m = other
                    while m >= 0:
                        if m != top:
                            closing[m] = k
                        m = nxt[m]
                    parent[other] = ta
                else:
                    # concatenate the pixel lists, keep a as the root
                    nxt[tail[a]] = b
                    tail[a] = tail[b]
                    parent[b] = a
    return closing.reshape(ny, nx)


def closing_order(
    packing: Packing,
    *,
    pixel_size: float,
    y0: float = 0.0,
    top: float | None = None,
) -> ClosingMap:
    """Rasterise the band ``[y0, top]`` and find when each pixel closes.

    Parameters
    ----------
    packing : Packing
        A pack of disks, in deposition order.
    pixel_size : float
        Side of the square pixels; the strip holds ``nx = round(width / pixel_size)`` of
        them exactly (the side is adjusted to ``width / nx``).
    y0 : float, optional
        Bottom of the band (default: the floor).
    top : float, optional
        Top of the band, at least two pixels above the highest disk top (the default),
        so that its top row is open air.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.packing import Packing
    >>> one = np.ones(1)
    >>> p = Packing(x=4 * one, y=one, r=one, support=[[-1, -3]], width=8.0, height=2.0)
    >>> c = closing_order(p, pixel_size=1.0, top=4.0)
    >>> c.first_cover[2:].tolist()
    [[1, 1, 1, 0, 0, 1, 1, 1], [1, 1, 1, 0, 0, 1, 1, 1]]
    >>> bool((c.first_cover[:2] == 1).all() and (c.closing[0] == 1).all())
    True
    """
    packing.domain.require_dim(
        2, "closing_order takes a pack of disks (the pores of spheres connect)"
    )
    pixel_size = check_positive("pixel_size", pixel_size)
    width = float(packing.width)
    nx = max(1, round(width / pixel_size))
    h = width / nx
    band_top = packing.top + 2.0 * h if top is None else float(top)
    if not band_top >= packing.top + 2.0 * h:
        raise InputError(
            f"the band top {band_top:g} is not two pixels above the pack (top "
            f"{packing.top:g}); raise it so its top row is open air"
        )
    if not 0.0 <= y0 < band_top:
        raise InputError(f"the band bottom must satisfy 0 <= y0 < top (got y0 = {y0!r})")
    ny = max(1, math.ceil((band_top - y0) / h - 1e-9))
    periodic = packing.boundary == "periodic"
    first = _first_cover(packing.x, packing.y, packing.r, h, nx, ny, band_top, periodic, 0.0)
    sealed = _first_cover(packing.x, packing.y, packing.r, h, nx, ny, band_top, periodic, SEAL * h)
    closing = _closing(sealed, packing.n, periodic)
    for a in (first, sealed, closing):
        a.setflags(write=False)
    return ClosingMap(
        first_cover=first, sealed_cover=sealed, closing=closing, n=packing.n, pixel_size=h,
        y0=band_top - ny * h, top=band_top, periodic=periodic,
    )  # fmt: skip
