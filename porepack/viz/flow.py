"""Figures of `porepack analyze`: the pore-size histogram, a section coloured by the
velocity, and the permeability against resolution.

matplotlib only (imported inside the functions through `porepack.viz.pack.new_figure`);
each figure is written atomically.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from porepack.flow.analysis import FlowAnalysis
from porepack.viz.pack import new_figure, save_figure

__all__ = [
    "FLOW_FIGURES",
    "plot_flow_figures",
    "plot_pore_sizes",
    "plot_resolution",
    "plot_velocity_section",
]

#: File names of the figures `plot_flow_figures` writes.
FLOW_FIGURES = ("pore-sizes.png", "velocity-section.png", "permeability-resolution.png")


def plot_pore_sizes(analysis: FlowAnalysis, path: Path) -> Path:
    """Histogram of the local-thickness radius of the pore voxels (over the mean radius)."""
    sizes = analysis.pore_sizes
    assert sizes is not None
    rm = analysis.mean_radius
    edges = np.asarray(sizes.edges) / rm
    counts = np.asarray(sizes.counts, dtype=float)
    fig = new_figure(5.0, 3.6)
    ax = fig.add_subplot()
    ax.bar(
        edges[:-1],
        counts / counts.sum(),
        width=np.diff(edges),
        align="edge",
        color="tab:blue",
        edgecolor="white",
    )
    ax.axvline(sizes.mean / rm, color="k", ls="--", lw=1, label=f"mean {sizes.mean / rm:.3f}")
    ax.set_xlabel("local-thickness pore radius / mean grain radius")
    ax.set_ylabel("fraction of pore voxels")
    ax.set_title(f"pore sizes, porosity {analysis.porosity:.4f}")
    ax.legend()
    return save_figure(fig, path)


def plot_velocity_section(analysis: FlowAnalysis, path: Path) -> Path:
    """The vertical section ``y = L/2`` coloured by the speed along the flow (the first
    direction solved), solid black."""
    direction, res = next(iter(analysis.lbm.items()))
    u = res.velocity
    j = u.shape[1] // 2
    section = u[:, j, :].T  # rows z, columns x
    pore = np.asarray(analysis.voxels.image)[:, j, :].T
    z0, z1 = analysis.voxels.window
    width = analysis.voxels.width
    fig = new_figure(6.0, 6.0 * (z1 - z0) / width + 1.0)
    ax = fig.add_subplot()
    shown = np.ma.masked_where(~pore, section / max(float(np.abs(u).max()), 1e-300))
    ax.set_facecolor("black")
    im = ax.imshow(shown, origin="lower", extent=(0.0, width, z0, z1), cmap="viridis")
    fig.colorbar(im, ax=ax, label=f"u_{direction} / max")
    ax.set_xlabel("x")
    ax.set_ylabel("z")
    ax.set_title(f"flow along {direction}, section y = {width / 2:.3g}")
    return save_figure(fig, path)


def plot_resolution(series: Sequence[Mapping[str, Any]], path: Path, *, kc: float) -> Path:
    """Direct-solve ``k / r^2`` against the resolution, with Kozeny-Carman."""
    res = [float(row["resolution"]) for row in series]
    k = [float(row["k_over_r2"]) for row in series]
    fig = new_figure(5.0, 3.6)
    ax = fig.add_subplot()
    ax.plot(res, k, "o-", label="lattice Boltzmann")
    ax.axhline(kc, color="k", ls="--", lw=1, label="Kozeny-Carman")
    ax.set_xlabel("voxels per mean radius")
    ax.set_ylabel("k / r_mean^2")
    ax.set_title(f"permeability along {series[0].get('direction', 'z')} against resolution")
    ax.legend()
    return save_figure(fig, path)


def plot_flow_figures(
    analysis: FlowAnalysis, folder: Path, series: Sequence[Mapping[str, Any]] = ()
) -> list[Path]:
    """Write the figures that the analysis has data for into ``folder``."""
    out = []
    if analysis.pore_sizes is not None:
        out.append(plot_pore_sizes(analysis, folder / FLOW_FIGURES[0]))
    if analysis.lbm:
        out.append(plot_velocity_section(analysis, folder / FLOW_FIGURES[1]))
    if len(series) > 1:
        kc = analysis.kozeny_carman / analysis.mean_radius**2
        out.append(plot_resolution(series, folder / FLOW_FIGURES[2], kc=kc))
    return out
