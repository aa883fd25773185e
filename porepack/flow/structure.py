"""Pore structure of a voxel image: local-thickness pore sizes, tortuosity and formation
factor (PoreSpy)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from porepack.flow.network import quiet_libraries
from porepack.optional import require

__all__ = ["PoreSizes", "Tortuosity", "pore_sizes", "tortuosity"]


@dataclass(frozen=True)
class PoreSizes:
    """The local-thickness radius of the pore voxels, as a histogram.

    Attributes
    ----------
    edges : list of float
        Bin edges of the radius, in the image's length unit.
    counts : list of int
        Pore voxels per bin.
    mean : float
        Mean local-thickness radius over the pore voxels.
    median : float
        Its median.
    """

    edges: list[float]
    counts: list[int]
    mean: float
    median: float

    def record(self) -> dict[str, Any]:
        """The histogram and its summary, as written to ``analysis.json``."""
        return {
            "edges": self.edges,
            "counts": self.counts,
            "mean": self.mean,
            "median": self.median,
        }


def pore_sizes(pore: np.ndarray, voxel_size: float, *, bins: int = 20) -> PoreSizes:
    """Local thickness (``porespy.filters.local_thickness``) of the pore voxels.

    Each pore voxel gets the radius of the largest sphere that fits in the pore space and
    covers it. The image is not wrapped.
    """
    ps = require("porespy")
    pore = np.asarray(pore, dtype=bool)
    with quiet_libraries():
        lt = ps.filters.local_thickness(pore, method="dt")
    radii = np.asarray(lt, dtype=float)[pore] * voxel_size
    counts, edges = np.histogram(radii, bins=bins, range=(0.0, float(radii.max())))
    return PoreSizes(
        edges=[float(e) for e in edges],
        counts=[int(c) for c in counts],
        mean=float(radii.mean()),
        median=float(np.median(radii)),
    )


@dataclass(frozen=True)
class Tortuosity:
    """``porespy.simulations.tortuosity_fd`` along one axis.

    Attributes
    ----------
    tortuosity : float
        ``tau = eps_eff D / D_eff``.
    formation_factor : float
        ``D / D_eff``.
    effective_porosity : float
        Porosity of the percolating pore space.
    """

    tortuosity: float
    formation_factor: float
    effective_porosity: float

    def record(self) -> dict[str, Any]:
        """The three numbers, as written to ``analysis.json``."""
        return {
            "tortuosity": self.tortuosity,
            "formation_factor": self.formation_factor,
            "effective_porosity": self.effective_porosity,
        }


def tortuosity(pore: np.ndarray, axis: int) -> Tortuosity:
    """Tortuosity and formation factor of the pore space between the faces normal to
    ``axis`` (a finite-difference diffusion solve, PoreSpy)."""
    ps = require("porespy")
    with quiet_libraries():
        res = ps.simulations.tortuosity_fd(np.asarray(pore, dtype=bool), axis=axis)
    return Tortuosity(
        tortuosity=float(res.tortuosity),
        formation_factor=float(res.formation_factor),
        effective_porosity=float(res.effective_porosity),
    )
