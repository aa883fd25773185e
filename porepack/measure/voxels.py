"""Voxelisation: a slab of a sphere pack as a periodic boolean 3D image, True = pore.

`voxelize` turns a slab of a pack of spheres into a boolean image, **True = pore**
(void), False = solid, PoreSpy's convention. Voxels are cubes of side ``h = L / n`` with
``n = round(L * resolution / mean_r)`` (``resolution`` voxels per mean radius) or ``n =
round(L / voxel_size)``: ``n`` is whole, so the image tiles the periodic box exactly and
wraps seamlessly in x and in y (a sphere crossing a seam or a corner shows on every side).
A voxel is solid when its *centre* lies strictly inside a sphere. The slab is ``[z0, z0 +
nz h]`` with ``nz = round((z1 - z0) / h)`` whole layers.

Axes: ``image[i, j, k]`` is the voxel whose centre is at ``x = (i + 1/2) h``, ``y = (j +
1/2) h``, ``z = z0 + (k + 1/2) h``: axes (x, y, z), ``k = 0`` the bottom of the slab.

Error: the voxel porosity ``image.mean()`` differs from the exact porosity of the same slab
only through voxels that a sphere's surface crosses; each is off by at most ``h**3`` and
lies in the shell of half-width ``sqrt(3) h`` about the surface. `Voxels.error_bound` is
the volume of those shells over the slab's (a rigorous bound, shrinking like ``h``); the
error seen is far smaller, because the centre rule is unbiased and errors cancel.

Examples
--------
>>> import numpy as np
>>> from porepack.packing import NONE, Packing
>>> g = np.arange(4) * 2.0 + 1.0
>>> x, y, z = (a.ravel() for a in np.meshgrid(g, g, g, indexing="ij"))
>>> p = Packing(x=x, y=y, z=z, r=np.ones(64), support=np.full((64, 3), NONE),
...             width=8.0, height=8.0)
>>> v = voxelize(p, resolution=4, window=(2.0, 6.0))
>>> v.image.shape, v.voxel_size
((32, 32, 16), 0.25)
>>> bool(abs(v.porosity() - v.exact_porosity) <= v.error_bound)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final

import numpy as np
from numba import njit

from porepack.checks import check_positive
from porepack.errors import InputError
from porepack.measure.pack import porosity
from porepack.measure.raster import Window, resolve_window
from porepack.packing import Packing

__all__ = ["MAX_VOXELS", "Voxels", "voxelize"]

#: Largest image voxelize makes (voxels, one byte each); a larger one is an input error.
MAX_VOXELS: Final[int] = 2_000_000_000


@dataclass(frozen=True, eq=False)
class Voxels:
    """A boolean 3D image of a slab of a sphere pack (True = pore), see :func:`voxelize`.

    Attributes
    ----------
    image : numpy.ndarray
        Read-only bool array ``(nx, ny, nz)``, axes (x, y, z), ``k = 0`` at the bottom.
    voxel_size : float
        Side ``h`` of a voxel, in the pack's length unit.
    window : tuple of float
        The slab ``(z0, z1)`` the image covers exactly, ``z1 - z0 = nz h``.
    width : float
        Box side, ``nx h``.
    resolution : float
        Voxels per mean sphere radius, ``mean_r / h``.
    exact_porosity : float
        porepack's exact porosity of the same slab.
    error_bound : float
        Rigorous bound on ``|porosity() - exact_porosity|``.
    """

    image: np.ndarray
    voxel_size: float
    window: tuple[float, float]
    width: float
    resolution: float
    exact_porosity: float
    error_bound: float

    def porosity(self) -> float:
        """Pore fraction of the image, ``image.mean()``."""
        return float(np.count_nonzero(self.image)) / self.image.size

    def record(self) -> dict[str, Any]:
        """The image's description, as written to the ``.json`` beside it."""
        phi = self.porosity()
        return {
            "shape": [int(s) for s in self.image.shape],
            "voxel_size": self.voxel_size,
            "window": list(self.window),
            "resolution": self.resolution,
            "periodic_x": True,
            "periodic_y": True,
            "convention": "True = pore; image[i, j, k] has its centre at x = (i + 0.5) * "
            "voxel_size, y = (j + 0.5) * voxel_size, z = window[0] + (k + 0.5) * voxel_size "
            "(axes x, y, z; k = 0 at the bottom)",
            "porosity_image": phi,
            "porosity_exact": self.exact_porosity,
            "porosity_difference": phi - self.exact_porosity,
            "error_bound": self.error_bound,
        }


def voxelize(
    packing: Packing,
    *,
    resolution: float | None = None,
    voxel_size: float | None = None,
    window: Window = "bulk",
) -> Voxels:
    """Voxelise a slab of a sphere pack into a periodic boolean image, True = pore.

    Parameters
    ----------
    packing : Packing
        A pack of spheres (``packing.dim == 3``, at least one sphere).
    resolution : float, optional
        Voxels per mean sphere radius (default 10 when ``voxel_size`` is not given).
    voxel_size : float, optional
        The voxel side, rounded so that a whole number of voxels tiles the box side.
    window : {"bulk", "full"} or tuple of float, optional
        The slab: the bulk window (default), ``"full"`` (the floor to the highest sphere
        top) or ``(z0, z1)``, rounded to whole layers of voxels (never above the pack).

    Returns
    -------
    Voxels

    Raises
    ------
    porepack.errors.InputError
        For a pack of disks or an empty pack, both or a bad ``resolution`` and
        ``voxel_size``, more than :data:`MAX_VOXELS` voxels, or a bad window.
    """
    packing.domain.require_dim(
        3,
        "voxelize takes a pack of spheres; rasterise a pack of disks with "
        "porepack.measure.raster.rasterize",
    )
    if packing.n == 0:
        raise InputError("the pack has no spheres; there is nothing to voxelise")
    if resolution is not None and voxel_size is not None:
        raise InputError("give resolution or voxel_size, not both")
    width = float(packing.width)
    mean_r = float(np.mean(packing.r))
    if voxel_size is not None:
        voxel_size = check_positive("voxel_size", voxel_size)
        n = max(1, round(width / voxel_size))
    else:
        try:
            res = check_positive("resolution", 10.0 if resolution is None else resolution)
        except InputError as exc:
            raise InputError(f"{exc} (voxels per mean radius; try 10)") from None
        n = max(1, round(width * res / mean_r))
    h = width / n
    z0, z1 = resolve_window(packing, window)
    nz = round((z1 - z0) / h)
    if z0 + nz * h > packing.top:  # whole layers, but never above the pack (open air)
        nz = math.floor((packing.top - z0) / h)
    if nz < 1:
        raise InputError(
            f"the window [{z0:g}, {z1:g}] is thinner than one voxel ({h:g}); widen it or "
            "raise the resolution"
        )
    if n * n * nz > MAX_VOXELS:
        raise InputError(
            f"the image would have {n} x {n} x {nz} = {n * n * nz:,} voxels, more than "
            f"{MAX_VOXELS:,}; lower the resolution or voxelise a smaller window"
        )
    top = z0 + nz * h
    z = packing.heights
    near = (z + packing.r > z0) & (z - packing.r < top)
    solid = _solid_voxels(
        np.ascontiguousarray(packing.x[near]),
        np.ascontiguousarray(packing.y[near]),
        np.ascontiguousarray(z[near]),
        np.ascontiguousarray(packing.r[near]),
        h,
        n,
        nz,
        z0,
    )
    image = ~solid
    image.setflags(write=False)
    r_near = packing.r[near]
    band = math.sqrt(3.0) * h
    shells = 4.0 / 3.0 * np.pi * ((r_near + band) ** 3 - np.maximum(r_near - band, 0.0) ** 3)
    bound = min(1.0, float(np.sum(shells)) / (width * width * (top - z0)))
    return Voxels(
        image=image,
        voxel_size=h,
        window=(z0, top),
        width=width,
        resolution=mean_r / h,
        exact_porosity=porosity(packing, (z0, top)),
        error_bound=bound,
    )


@njit(cache=True)
def _fill(row: np.ndarray, lo: int, hi: int, n: int) -> None:
    """Mark columns ``lo .. hi`` (any integers, ``hi - lo < n``) of a periodic row."""
    if hi < lo:
        return
    if hi - lo + 1 >= n:
        row[:] = True
        return
    a = lo % n
    b = hi % n
    if a <= b:
        row[a : b + 1] = True
    else:
        row[a:] = True
        row[: b + 1] = True


@njit(cache=True)
def _solid_voxels(
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    h: float,
    n: int,
    nz: int,
    z0: float,
) -> np.ndarray:
    """Bool ``(n, n, nz)``: voxel centres strictly inside a sphere, periodic in x and y.

    For each sphere, each layer ``k`` and each x column ``i`` its surface spans, the run of
    y voxels whose centres are inside is marked (wrapped across the seam).
    """
    solid = np.zeros((n, n, nz), dtype=np.bool_)
    for s in range(x.shape[0]):
        rr = r[s] * r[s]
        # layers k with centre z0 + (k + 1/2) h strictly within (z - r, z + r)
        k_lo = max(math.floor((z[s] - r[s] - z0) / h - 0.5) + 1, 0)
        k_hi = min(math.ceil((z[s] + r[s] - z0) / h - 0.5) - 1, nz - 1)
        for k in range(k_lo, k_hi + 1):
            dz = z0 + (k + 0.5) * h - z[s]
            q = rr - dz * dz
            if q <= 0.0:
                continue
            rho = math.sqrt(q)
            i_lo = math.floor((x[s] - rho) / h - 0.5) + 1
            i_hi = math.ceil((x[s] + rho) / h - 0.5) - 1
            for i in range(i_lo, i_hi + 1):
                dx = (i + 0.5) * h - x[s]
                w = q - dx * dx
                if w <= 0.0:
                    continue
                half = math.sqrt(w)
                j_lo = math.floor((y[s] - half) / h - 0.5) + 1
                j_hi = math.ceil((y[s] + half) / h - 0.5) - 1
                _fill(solid[i % n, :, k], j_lo, j_hi, n)
    return solid
