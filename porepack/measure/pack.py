"""Porosity of a pack: the bulk window, the exact band porosity and the slice profile.

These take a `porepack.packing.Packing` and apply the exact formulas of
`porepack.measure.exact` (disks) or `porepack.measure.spheres` (spheres, dispatched on
``packing.dim``) to it; they are the measurements the study, the CLI and the
figures use.

Examples
--------
>>> import porepack
>>> p = porepack.simulate(mu=1.0, sigma=0.0, width=40.0, height=30.0, seed=1)
>>> 0.05 < porosity(p) < 0.3
True
"""

from __future__ import annotations

import numpy as np

from porepack.errors import InputError
from porepack.measure.exact import band_porosity, bulk_window, slice_porosity
from porepack.measure.spheres import slab_porosity, slab_profile, sphere_bulk_window
from porepack.packing import Packing

__all__ = ["default_window", "porosity", "porosity_profile"]


def default_window(packing: Packing) -> tuple[float, float]:
    """The bulk window ``(2 d_max, lowest top of the envelope - d_max)`` of a pack.

    For spheres the envelope is the top surface over the periodic box as a grain of the
    smallest radius meets it coming down (`porepack.measure.spheres.sphere_bulk_window`):
    the bare envelope's lowest point lies at the bottom of needle-thin lines of sight
    that no grain can enter. Raises `InputError` when the pack is too low to have a bulk
    (the message says so).
    """
    if packing.dim == 3:
        probe = packing.psd.rmin if packing.psd is not None else float(np.min(packing.r))
        return sphere_bulk_window(
            packing.x, packing.y, packing.heights, packing.r, packing.width, packing.d_max,
            probe=probe,
        )  # fmt: skip
    return bulk_window(
        packing.x, packing.y, packing.r, packing.width, packing.d_max,
        periodic=packing.boundary == "periodic",
    )  # fmt: skip


def porosity(packing: Packing, window: tuple[float, float] | None = None) -> float:
    """Exact porosity of the band ``window`` of a pack (the bulk window by default).

    Disks: the band ``y0 <= y <= y1`` of the strip; spheres: the slab ``z0 <= z <= z1``
    of the box (spherical caps). Raises `InputError` for a window that is not two finite
    numbers ``0 <= y0 < y1`` or that reaches above the highest grain top (it would count
    open air as pores).
    """
    if window is None:
        window = default_window(packing)
    if packing.dim == 3:
        phi = slab_porosity(packing.heights, packing.r, packing.width, window)  # checks the window
        grain = "sphere"
    else:
        phi = band_porosity(packing.y, packing.r, packing.width, window)  # checks the window
        grain = "disk"
    y1 = float(window[1])
    if y1 > packing.top:
        raise InputError(
            f"window [{float(window[0]):g}, {y1:g}] reaches above the pack (highest {grain} "
            f"top {packing.top:g}); choose a window inside the pack, y1 <= {packing.top:g}"
        )
    return phi


def porosity_profile(packing: Packing, thickness: float) -> tuple[np.ndarray, np.ndarray]:
    """Porosity in horizontal slices of the given thickness: ``(edges, porosity)``.

    Slices of the strip for disks, slabs of the box for spheres; each grain adds only to
    the slices it spans.
    """
    if packing.dim == 3:
        return slab_profile(packing.heights, packing.r, packing.width, thickness)
    return slice_porosity(packing.y, packing.r, packing.width, thickness)
