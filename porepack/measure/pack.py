"""Porosity of a pack: the bulk window, the exact band porosity and the slice profile.

These take a `porepack.packing.Packing` and apply the exact formulas of
`porepack.measure.exact` (disks) or `porepack.measure.spheres` (spheres), looked up by
the kind of the pack's domain in `MEASURES`; they are the measurements the study, the CLI
and the figures use.

Examples
--------
>>> import porepack
>>> p = porepack.simulate(mu=1.0, sigma=0.0, width=40.0, height=30.0, seed=1)
>>> 0.05 < porosity(p) < 0.3
True
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from porepack.domain import Box, Strip
from porepack.errors import InputError
from porepack.measure.exact import band_porosity, bulk_window, slice_porosity
from porepack.measure.spheres import slab_porosity, slab_profile, sphere_bulk_window
from porepack.packing import Packing

__all__ = ["MEASURES", "Measures", "default_window", "porosity", "porosity_profile"]


def _disk_window(packing: Packing) -> tuple[float, float]:
    return bulk_window(
        packing.x, packing.y, packing.r, packing.width, packing.d_max,
        periodic=packing.domain.periodic,
    )  # fmt: skip


def _sphere_window(packing: Packing) -> tuple[float, float]:
    probe = packing.psd.rmin if packing.psd is not None else float(np.min(packing.r))
    return sphere_bulk_window(
        packing.x, packing.y, packing.heights, packing.r, packing.width, packing.d_max,
        probe=probe,
    )  # fmt: skip


@dataclass(frozen=True)
class Measures:
    """The exact measurements of a pack in one kind of domain.

    Attributes
    ----------
    bulk_window : callable
        ``bulk_window(packing) -> (h0, h1)``, the default window.
    band : callable
        ``band(heights, r, width, window) -> porosity`` of the band (disks) or slab
        (spheres); checks the window.
    profile : callable
        ``profile(heights, r, width, thickness) -> (edges, porosity)`` of the slices.
    """

    bulk_window: Callable[[Packing], tuple[float, float]]
    band: Callable[[np.ndarray, np.ndarray, float, tuple[float, float]], float]
    profile: Callable[[np.ndarray, np.ndarray, float, float], tuple[np.ndarray, np.ndarray]]


#: The measurements of each kind of domain: `porepack.measure.exact` for the strip,
#: `porepack.measure.spheres` for the box.
MEASURES: dict[str, Measures] = {
    Strip.kind: Measures(_disk_window, band_porosity, slice_porosity),
    Box.kind: Measures(_sphere_window, slab_porosity, slab_profile),
}


def default_window(packing: Packing) -> tuple[float, float]:
    """The bulk window ``(2 d_max, lowest top of the envelope - d_max)`` of a pack.

    For spheres the envelope is the top surface over the periodic box as a grain of the
    smallest radius meets it coming down (`porepack.measure.spheres.sphere_bulk_window`):
    the bare envelope's lowest point lies at the bottom of needle-thin lines of sight
    that no grain can enter. Raises `InputError` when the pack is too low to have a bulk
    (the message says so).
    """
    return MEASURES[packing.domain.kind].bulk_window(packing)


def porosity(packing: Packing, window: tuple[float, float] | None = None) -> float:
    """Exact porosity of the band ``window`` of a pack (the bulk window by default).

    Disks: the band ``y0 <= y <= y1`` of the strip; spheres: the slab ``z0 <= z <= z1``
    of the box (spherical caps). Raises `InputError` for a window that is not two finite
    numbers ``0 <= y0 < y1`` or that reaches above the highest grain top (it would count
    open air as pores).
    """
    if window is None:
        window = default_window(packing)
    measures = MEASURES[packing.domain.kind]
    phi = measures.band(packing.heights, packing.r, packing.width, window)  # checks the window
    y1 = float(window[1])
    if y1 > packing.top:
        raise InputError(
            f"window [{float(window[0]):g}, {y1:g}] reaches above the pack (highest "
            f"{packing.domain.grain} top {packing.top:g}); choose a window inside the pack, "
            f"y1 <= {packing.top:g}"
        )
    return phi


def porosity_profile(packing: Packing, thickness: float) -> tuple[np.ndarray, np.ndarray]:
    """Porosity in horizontal slices of the given thickness: ``(edges, porosity)``.

    Slices of the strip for disks, slabs of the box for spheres; each grain adds only to
    the slices it spans.
    """
    return MEASURES[packing.domain.kind].profile(
        packing.heights, packing.r, packing.width, thickness
    )
