"""Hand-built sphere packs with exact answers (simple cubic and face-centred cubic)."""

from __future__ import annotations

import math

import numpy as np

from porepack.packing import NONE, Packing

__all__ = ["FCC_POROSITY", "SC_POROSITY", "fcc", "simple_cubic", "spheres"]

#: Porosity of the simple cubic lattice, 1 - pi/6.
SC_POROSITY = 1.0 - math.pi / 6.0
#: Porosity of the face-centred cubic lattice, 1 - pi/(3 sqrt 2).
FCC_POROSITY = 1.0 - math.pi / (3.0 * math.sqrt(2.0))


def spheres(x, y, z, r, width: float, height: float | None = None) -> Packing:
    """A 3D pack of the given spheres, no recorded supports."""
    x, y, z = (np.asarray(a, dtype=float) for a in (x, y, z))
    r = np.broadcast_to(np.asarray(r, dtype=float), x.shape)
    top = float(np.max(z + r)) if x.size else 1.0
    return Packing(
        x=x, y=y, z=z, r=r, support=np.full((x.size, 3), NONE), width=width,
        height=top if height is None else height,
    )  # fmt: skip


def simple_cubic(per_side: int, layers: int, radius: float = 1.0, shift=(0.0, 0.0)) -> Packing:
    """Touching spheres on a cubic lattice of spacing 2 r, the first layer on the floor.

    The box has side ``2 r per_side``; ``shift`` moves the lattice in x and y (wrapped).
    """
    g = (2.0 * np.arange(per_side) + 1.0) * radius
    h = (2.0 * np.arange(layers) + 1.0) * radius
    x, y, z = (a.ravel() for a in np.meshgrid(g, g, h, indexing="ij"))
    L = 2.0 * radius * per_side
    return spheres(np.mod(x + shift[0], L), np.mod(y + shift[1], L), z, radius, L)


def fcc(cells: int, layers: int, radius: float = 1.0) -> Packing:
    """Touching spheres on a face-centred cubic lattice, ``cells`` cubic cells per side.

    The cubic cell has side ``a = 2 sqrt(2) r`` and holds four spheres; ``layers`` cells
    are stacked from the floor (the lowest spheres touch it).
    """
    a = 2.0 * math.sqrt(2.0) * radius
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    i, j, k = (v.ravel() for v in np.meshgrid(*(np.arange(cells),) * 2, np.arange(layers),
                                              indexing="ij"))  # fmt: skip
    cell = np.column_stack([i, j, k]).astype(float)
    pos = (cell[:, None, :] + basis[None, :, :]).reshape(-1, 3) * a
    return spheres(pos[:, 0], pos[:, 1], pos[:, 2] + radius, radius, cells * a)
