"""From packs to flow: voxel images of 3D packs, their pore structure and permeability.

`analyze` (`porepack.flow.analysis`) runs everything on a pack of spheres; the pieces are
`geometry` (exact and voxel specific surface, Sauter diameter, Kozeny-Carman), `lbm` (the
direct lattice Boltzmann solve), `network` (SNOW2 and Stokes flow), `structure` (pore sizes,
tortuosity), `connectivity` and `cubic` (the simple cubic array and Zick & Homsy's values).
PoreSpy, OpenPNM and lbmpy come with the ``flow`` extra and are imported only when used.
"""

from porepack.flow.analysis import (
    DEFAULT_RESOLUTION,
    MIN_RESOLUTION,
    AnalysisConfig,
    FlowAnalysis,
    analyze,
)
from porepack.flow.lbm import LBMSettings

__all__ = [
    "DEFAULT_RESOLUTION",
    "MIN_RESOLUTION",
    "AnalysisConfig",
    "FlowAnalysis",
    "LBMSettings",
    "analyze",
]
