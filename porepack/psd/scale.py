"""Scaled units for lengths at the extremes of the floats: a power of two, so exactly.

The deposition rule is scale-free: scaling every length (radii, drop positions, width,
height) by ``2**e`` scales every centre by ``2**e`` and changes nothing else, and in
floating point a power of two scales a computation *exactly*, as long as no intermediate
value over- or underflows (the native kernels square and cube lengths). So a pack whose
lengths lie far from 1 (``--mu 1e-300`` or ``1e300``) can be deposited in units of
``2**-e``, chosen by :func:`length_exponent`, and scaled back with :func:`numpy.ldexp`,
bit for bit.

:func:`length_exponent` returns 0 whenever every length lies in
``[2**-SAFE_EXPONENT, 2**SAFE_EXPONENT]``, so every pack inside that band (3e-39 to 3e38,
any unit in use) is computed exactly as before; outside it, ``e`` brings the largest radius
into ``[0.5, 1)``. Lengths that no power of two brings into the band together (a width
2**128 largest radii wide, a subnormal radius) are refused in one line.

Examples
--------
>>> from porepack.psd.scale import length_exponent
>>> length_exponent(10.0, 30.0, 400.0, 300.0)
0
>>> e = length_exponent(1e-300, 1e-300, 1e-297, 1e-297)
>>> import math; 0.5 <= math.ldexp(1e-300, e) < 1.0
True
"""

from __future__ import annotations

import math
import sys
from typing import Final

from porepack.errors import InputError
from porepack.psd.base import fmt

__all__ = ["SAFE_EXPONENT", "length_exponent", "unit_exponent"]

#: Lengths in [2**-SAFE_EXPONENT, 2**SAFE_EXPONENT] are used as they are. The kernels were
#: measured exact under power-of-two scaling for radii up to 2**+-400 (disks) and 2**+-200
#: (spheres, which cube lengths) with packs 2**30 radii high; 128 leaves a margin.
SAFE_EXPONENT: Final[int] = 128
_LOW, _HIGH = math.ldexp(1.0, -SAFE_EXPONENT), math.ldexp(1.0, SAFE_EXPONENT)


def unit_exponent(smallest: float, largest: float) -> int:
    """0 when ``[smallest, largest]`` lies in ``[2**-128, 2**128]``, else the ``e`` that
    brings ``largest`` into ``[0.5, 1)``: the units ``2**-e`` of a computation that squares
    or cubes lengths (both > 0 and finite).

    Examples
    --------
    >>> unit_exponent(0.125, 2.0), unit_exponent(2.0**-900, 2.0**-899)
    (0, 898)
    """
    if smallest >= _LOW and largest <= _HIGH:
        return 0
    return -math.frexp(largest)[1]


def length_exponent(rmin: float, rmax: float, *lengths: float) -> int:
    """The exponent ``e`` of the scaled units ``2**-e``: deposit ``ldexp(length, e)``.

    Parameters
    ----------
    rmin, rmax : float
        The smallest and largest radius (> 0).
    *lengths : float
        The other lengths of the run, > 0: the width, and the height clamped to what the
        run can reach (``2 rmax max_grains``: a height above every reachable top stops
        nothing, so the clamp changes no pack, and heights such as ``1e300`` that mean
        "no height limit" then need no scaling).

    Returns
    -------
    int
        0 when every length lies in ``[2**-128, 2**128]`` (nothing changes), else the
        ``e`` that brings ``rmax`` into ``[0.5, 1)``.

    Raises
    ------
    porepack.errors.InputError
        If a radius is subnormal (below 2.2e-308: it has lost its precision), or a length
        is more than ``2**128`` times ``rmax``, or ``rmin`` less than ``2**-128`` times it:
        such a pack could not be deposited (more grains than can ever be counted).

    Examples
    --------
    >>> length_exponent(1e300, 1e300, 1e302, 1e302)
    -997
    >>> length_exponent(1.0, 1.0, 2.0**200)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    porepack.errors.InputError: a length of 1.6...e+60 is more than 2**128 largest radii ...
    """
    values = (rmin, rmax, *lengths)
    if not all(isinstance(v, int | float) and 0.0 < v < math.inf for v in values):
        raise InputError(f"lengths must be positive and finite (got {values!r})")
    if rmin < sys.float_info.min:
        raise InputError(
            f"the smallest radius {fmt(rmin)} is below {sys.float_info.min:.4g}, where "
            "floats lose precision; give the sizes in a smaller length unit"
        )
    e = unit_exponent(min(values), max(values))
    if e == 0:
        return 0
    e = -math.frexp(rmax)[1]
    if math.ldexp(rmin, e) < _LOW:
        raise InputError(
            f"the size ratio rmax / rmin = {rmax / rmin:.4g} exceeds 2**{SAFE_EXPONENT}; "
            "give a narrower size distribution"
        )
    for v in lengths:
        if math.ldexp(v, e) > _HIGH:
            raise InputError(
                f"a length of {fmt(v)} is more than 2**{SAFE_EXPONENT} largest radii "
                f"({fmt(rmax)}); give a smaller width or height, or larger grains"
            )
    return e
