"""The simple cubic array of spheres: images and the Zick & Homsy (1982) permeability.

For a simple cubic array of spheres of radius ``a`` at solid fraction ``c``, Zick & Homsy
(J. Fluid Mech. 115, 13-26, 1982, table 2) give the dimensionless drag ``K(c)`` with
``F = 6 pi mu a U K`` (``U`` the superficial velocity); Darcy's law then gives
``k = 2 a^2 / (9 c K)``. `ZICK_HOMSY` holds their values for the simple cubic array
(facts from the paper); the direct solver is validated against them.
"""

from __future__ import annotations

import math
from typing import Final

import numpy as np

from porepack.errors import InputError

__all__ = ["ZICK_HOMSY", "cubic_cell", "zick_homsy_permeability"]

#: Solid fraction ``c`` -> drag ``K`` of the simple cubic array (Zick & Homsy 1982).
ZICK_HOMSY: Final[dict[float, float]] = {
    0.027: 2.008,
    0.064: 2.810,
    0.125: 4.292,
    0.216: 7.442,
    0.343: 15.4,
    0.45: 28.1,
    0.5236: 42.1,
}


def zick_homsy_permeability(c: float) -> float:
    """``k / a^2 = 2 / (9 c K(c))`` of the simple cubic array at a tabulated ``c``.

    Examples
    --------
    >>> round(zick_homsy_permeability(0.125), 4)
    0.4142
    """
    if c not in ZICK_HOMSY:
        raise InputError(
            f"no Zick & Homsy value at c = {c}; use one of {', '.join(map(str, ZICK_HOMSY))}"
        )
    return 2.0 / (9.0 * c * ZICK_HOMSY[c])


def cubic_cell(c: float, n: int) -> tuple[np.ndarray, float]:
    """A periodic cell of ``n^3`` voxels with one sphere of solid fraction ``c`` at its
    centre; returns the image (True = pore) and the sphere radius in voxels.

    A voxel is solid when its centre lies strictly inside the sphere. ``c = 0.5236`` (Zick
    & Homsy's touching array) is taken as ``pi / 6``, spheres touching their neighbours.

    Examples
    --------
    >>> im, a = cubic_cell(0.125, 16)
    >>> im.shape, round(a, 3)
    ((16, 16, 16), 4.963)
    """
    if not (0.0 < c <= 0.5236 and n >= 2):
        raise InputError(f"need 0 < c <= pi/6 and n >= 2 (got c={c}, n={n})")
    a = (3.0 * min(c, math.pi / 6) / (4.0 * math.pi)) ** (1.0 / 3.0) * n
    g = np.arange(n) + 0.5 - n / 2.0
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    return x * x + y * y + z * z >= a * a, a
