"""Exact and voxel geometry of a slab of a sphere pack: specific surface, Sauter diameter,
and the Kozeny-Carman permeability they predict.

The spheres do not overlap, so the solid-pore area inside the slab ``[z0, z1]`` is the sum
over spheres of the zone of each sphere between the heights ``max(z - r, z0)`` and
``min(z + r, z1)``; a zone of height ``t`` on a sphere of radius ``r`` has area
``2 pi r t`` (Archimedes). The box is periodic in x and y, so this is exact. The voxel
estimate counts pore-solid faces and multiplies by ``2/3``, the inverse of the mean of
``|n_x| + |n_y| + |n_z|`` over isotropic orientations (Cauchy), see docs/flow-design.md.
"""

from __future__ import annotations

import numpy as np

from porepack.errors import InputError
from porepack.packing import Packing

__all__ = [
    "kozeny_carman",
    "packing_specific_surface",
    "sauter_diameter",
    "slab_specific_surface",
    "voxel_specific_surface",
]


def slab_specific_surface(
    z: np.ndarray, r: np.ndarray, width: float, window: tuple[float, float]
) -> float:
    """Exact sphere surface inside the slab ``window`` per slab volume (periodic box).

    Examples
    --------
    One sphere of radius 1 wholly inside a slab of a box of side 2, and the same sphere
    cut in half by the slab's floor:

    >>> import numpy as np
    >>> s = slab_specific_surface(np.array([1.0]), np.array([1.0]), 2.0, (0.0, 2.0))
    >>> bool(np.isclose(s, 4 * np.pi / 8))
    True
    >>> s = slab_specific_surface(np.array([1.0]), np.array([1.0]), 2.0, (1.0, 3.0))
    >>> bool(np.isclose(s, 2 * np.pi / 8))
    True
    """
    z0, z1 = (float(v) for v in window)
    if not z1 > z0:
        raise InputError(f"the slab must have z0 < z1 (got {window!r})")
    z = np.asarray(z, dtype=float)
    r = np.asarray(r, dtype=float)
    t = np.clip(np.minimum(z + r, z1) - np.maximum(z - r, z0), 0.0, None)
    return float(np.sum(2.0 * np.pi * r * t)) / (width * width * (z1 - z0))


def packing_specific_surface(packing: Packing, window: tuple[float, float]) -> float:
    """`slab_specific_surface` of a pack of spheres."""
    return slab_specific_surface(packing.heights, packing.r, packing.width, window)


def voxel_specific_surface(image: np.ndarray, voxel_size: float) -> float:
    """Pore-solid area per volume of a voxel image, ``(2/3) faces h^2 / V``.

    The image is periodic in its first two axes (x, y) and not in the third (z): faces
    across the x and y seams count, faces on the slab's top and bottom do not.

    Examples
    --------
    A solid layer in a periodic column: two faces of area 1 per cross-section of 1.

    >>> import numpy as np
    >>> im = np.ones((4, 4, 8), dtype=bool); im[:, :, 3] = False
    >>> voxel_specific_surface(im, 1.0) * 3 / 2 * 8
    2.0
    """
    im = np.asarray(image, dtype=bool)
    faces = int(np.count_nonzero(im != np.roll(im, 1, axis=0)))
    faces += int(np.count_nonzero(im != np.roll(im, 1, axis=1)))
    faces += int(np.count_nonzero(im[:, :, 1:] != im[:, :, :-1]))
    return (2.0 / 3.0) * faces * voxel_size**2 / (im.size * voxel_size**3)


def sauter_diameter(r: np.ndarray) -> float:
    """Sauter mean diameter ``d32 = 2 sum r^3 / sum r^2``.

    Examples
    --------
    >>> import numpy as np
    >>> sauter_diameter(np.array([1.0, 1.0]))
    2.0
    """
    r = np.asarray(r, dtype=float)
    return float(2.0 * np.sum(r**3) / np.sum(r**2))


def kozeny_carman(d: float, porosity: float) -> float:
    """Kozeny-Carman permeability ``d^2 eps^3 / (180 (1 - eps)^2)``.

    Examples
    --------
    >>> round(kozeny_carman(1.0, 0.5), 6)
    0.002778
    """
    if not 0.0 < porosity < 1.0:
        raise InputError(f"the porosity must lie in (0, 1) for Kozeny-Carman (got {porosity})")
    return d * d * porosity**3 / (180.0 * (1.0 - porosity) ** 2)
