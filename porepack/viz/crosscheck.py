"""The figure of an engine cross-check (``porepack validate``'s ``comparison.png``).

matplotlib is imported inside `plot_crosscheck` only.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from porepack.engines.base import EngineRun
from porepack.packing import Packing
from porepack.study.crosscheck import SeedCrossCheck, displacement
from porepack.viz.pack import new_figure, save_figure
from porepack.viz.spheres import section_circles

__all__ = ["plot_crosscheck"]


def plot_crosscheck(
    path: str | os.PathLike[str],
    native: EngineRun,
    engine: EngineRun,
    rows: Sequence[SeedCrossCheck],
    *,
    dpi: int = 130,
) -> Path:
    """Draw one seed's packs overlaid and porosity native against engine for all seeds.

    Left: the engine's disks filled and coloured by how far each moved from its native
    position (in radii, capped at 2), the native disks as outlines; for spheres, the
    circles the vertical plane ``y = L/2`` cuts from both packs. Right: one point a seed,
    the diagonal, and the mean with its interval.
    """
    a, b = native.packing, engine.packing
    moved = np.full(b.n, np.nan)
    d = displacement(a, b)
    moved[: d.size] = d
    top = max(a.top, b.top)
    aspect = top / a.width
    fig = new_figure(12.0, max(4.0, min(9.0, 6.0 * aspect + 1.5)), dpi=dpi)
    ax, ax2 = fig.subplots(1, 2, width_ratios=[2.2, 1.0])
    draw, measured = _PAIRS[a.dim]
    where = draw(ax, a, b, moved)
    ax.set_xlim(0.0, a.width)
    ax.set_ylim(0.0, top * 1.02)
    ax.set_aspect("equal")
    for y in rows[0].window:
        ax.axhline(y, color="tab:red", ls="--", lw=1.0)
    ax.set_title(
        f"seed {rows[0].seed}{where}: native outlines (blue), {engine.engine} filled; "
        f"prefix {rows[0].prefix} {a.domain.grains}",
        fontsize="small",
    )

    pn = np.array([r.phi_native for r in rows])
    pe = np.array([r.phi_engine_union for r in rows])
    lo, hi = min(pn.min(), pe.min()), max(pn.max(), pe.max())
    pad = max(0.002, 0.1 * (hi - lo))
    lim = (lo - pad, hi + pad)
    ax2.plot(lim, lim, color="black", lw=0.8)
    ax2.scatter(pn, pe, s=18, color="tab:orange", label="one seed")
    ax2.errorbar(
        [pn.mean()], [pe.mean()], xerr=[pn.std(ddof=1) / math.sqrt(pn.size) if pn.size > 1 else 0],
        yerr=[pe.std(ddof=1) / math.sqrt(pe.size) if pe.size > 1 else 0],
        fmt="s", color="black", capsize=3, label="mean (1 s.e.)",
    )  # fmt: skip
    ax2.set_xlim(lim)
    ax2.set_ylim(lim)
    ax2.set_aspect("equal")
    ax2.set_xlabel("porosity, native (exact)")
    ax2.set_ylabel(f"porosity, {engine.engine} ({measured})")
    ax2.legend(fontsize="small")
    return save_figure(fig, path, dpi=dpi)


def _colour_moved(collection: Any, moved: np.ndarray, ax: Any) -> None:
    collection.set_array(np.nan_to_num(np.minimum(moved, 2.0), nan=2.0))
    collection.set_clim(0.0, 2.0)
    collection.set_cmap("magma_r")
    ax.figure.colorbar(
        collection, ax=ax, label="displacement native -> engine (radii)", shrink=0.8
    )


def _draw_pair(ax: Any, a: Packing, b: Packing, moved: np.ndarray) -> str:
    """Disks: the engine's filled and coloured by ``moved``, the native ones as outlines."""
    from matplotlib.collections import EllipseCollection

    def disks(p: Any, **kw: Any) -> EllipseCollection:
        return EllipseCollection(
            2.0 * p.r, 2.0 * p.r, np.zeros(p.n), units="xy",
            offsets=np.column_stack([p.x, p.y]), offset_transform=ax.transData, **kw,
        )  # fmt: skip

    filled = disks(b, edgecolors="none")
    ax.add_collection(filled)
    _colour_moved(filled, moved, ax)
    ax.add_collection(disks(a, facecolors="none", edgecolors="tab:blue", linewidths=0.4))
    return ""


def _draw_section_pair(ax: Any, a: Packing, b: Packing, moved: np.ndarray) -> str:
    """Spheres: the circles the plane ``y = L/2`` cuts from both packs (x against z)."""
    from matplotlib.collections import EllipseCollection

    y0 = 0.5 * a.width

    def circles(p: Packing, **kw: Any) -> tuple[EllipseCollection, np.ndarray]:
        x, z, radius, index = section_circles(p, y0)
        coll = EllipseCollection(
            2.0 * radius, 2.0 * radius, np.zeros(radius.size), units="xy",
            offsets=np.column_stack([x, z]), offset_transform=ax.transData, **kw,
        )  # fmt: skip
        return coll, index

    filled, index = circles(b, edgecolors="none")
    ax.add_collection(filled)
    _colour_moved(filled, moved[index], ax)
    outline, _ = circles(a, facecolors="none", edgecolors="tab:blue", linewidths=0.4)
    ax.add_collection(outline)
    ax.set_xlabel("x")
    ax.set_ylabel("z")
    return f", section y = {y0:g}"


#: By dimension: how one seed's two packs are drawn, and how the engine's porosity is
#: measured (the right panel's label).
_PAIRS: dict[int, tuple[Any, str]] = {
    2: (_draw_pair, "shapely union"),
    3: (_draw_section_pair, "caps minus lenses"),
}
