"""Hand-built packs of spheres with exact geometry, for the tests of files and pictures."""

from __future__ import annotations

import numpy as np

from porepack.packing import FLOOR, NONE, Packing

__all__ = ["cubic_pack"]


def cubic_pack(side: int = 4, layers: int = 3, r: float = 0.5) -> Packing:
    """A simple cubic lattice of equal spheres in a box of ``side`` diameters: each sphere
    of a layer above the first sits on the one straight below it (one support)."""
    d = 2.0 * r
    g = (np.arange(side) + 0.5) * d
    x, y, z = (a.ravel() for a in np.meshgrid(g, g, r + d * np.arange(layers), indexing="ij"))
    order = np.lexsort((x, y, z))  # layer by layer, the floor first
    x, y, z = x[order], y[order], z[order]
    n = x.size
    support = np.full((n, 3), NONE)
    per_layer = side * side
    support[:per_layer, 0] = FLOOR
    support[per_layer:, 0] = np.arange(n - per_layer)
    return Packing(
        x=x, y=y, z=z, r=np.full(n, r), support=support, width=side * d, height=layers * d
    )
