"""Whether the pore space of a slab image connects two opposite faces.

A direction is open when some 6-connected cluster of pore voxels touches both faces
normal to it (the slab image, not wrapped). The flow solvers need such a path; without one
the permeability along that direction is zero and `check_open` refuses it.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from porepack.errors import InputError

__all__ = ["check_open", "is_open"]

_AXES = "xyz"


def is_open(pore: np.ndarray, axis: int) -> bool:
    """True when a 6-connected pore cluster touches both faces normal to ``axis``.

    Examples
    --------
    >>> import numpy as np
    >>> im = np.zeros((3, 3, 4), dtype=bool); im[1, 1, :] = True
    >>> is_open(im, 2), is_open(im, 0)
    (True, False)
    """
    labels, _ = ndimage.label(np.asarray(pore, dtype=bool))
    low = np.take(labels, 0, axis=axis)
    high = np.take(labels, -1, axis=axis)
    common = np.intersect1d(low[low > 0], high[high > 0])
    return common.size > 0


def check_open(pore: np.ndarray, axis: int) -> None:
    """Raise `InputError` unless `is_open` (the message names the direction)."""
    if not is_open(pore, axis):
        a = _AXES[axis]
        raise InputError(
            f"no connected pore path across the window in {a}: the permeability in {a} is "
            f"zero; analyse other directions (--directions) or a taller window"
        )
