"""The two figures of an engine cross-check campaign (``validation/engine*/campaign.py``).

``difference.png``: the mean porosity difference engine - native with its 95% CI against
``s``, for the default block and the sensitivity blocks; ``porosity.png``: the porosity
of every seed of the default block, native against engine. matplotlib is imported inside
`plot_campaign` only.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from porepack.viz.pack import save_figure

__all__ = ["plot_campaign"]


def plot_campaign(
    out: Path,
    summary: Mapping[str, Any],
    rows: Sequence[Mapping[str, Any]],
    *,
    engine: str,
    sensitivity: Sequence[tuple[float, Mapping[str, Any]]],
    native_label: str,
    engine_label: str,
    legend_columns: int = 1,
) -> tuple[Any, Any]:
    """Write ``difference.png`` and ``porosity.png`` of a campaign into ``out``.

    Parameters
    ----------
    out : Path
        The campaign's folder.
    summary : mapping
        The campaign's summary: ``blocks`` of ``{"block", "s", "difference_mean",
        "ci_low", "ci_high", ...}``.
    rows : sequence of mappings
        One row per pack: ``block``, ``s``, ``phi_native``, ``phi_engine_union``.
    engine : str
        The engine's name in the y label of the difference.
    sensitivity : sequence of (float, mapping)
        The sensitivity blocks to draw, each with its shift in ``s`` (so that the points
        at one ``s`` do not hide each other); a block without a CI is left out.
    native_label, engine_label : str
        The axis labels of the porosity figure.
    legend_columns : int
        Columns of the legend of the difference figure.

    Returns
    -------
    tuple of matplotlib.figure.Figure
        The difference figure and the porosity figure.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    base = [b for b in summary["blocks"] if b["block"] == "default"]
    s = np.array([b["s"] for b in base])
    m = np.array([b["difference_mean"] for b in base])
    lo = np.array([b["ci_low"] if b["ci_low"] is not None else b["difference_mean"] for b in base])
    hi = np.array(
        [b["ci_high"] if b["ci_high"] is not None else b["difference_mean"] for b in base]
    )
    fig = Figure(figsize=(6.5, 4.2), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.axhline(0.0, color="black", lw=0.8)
    ax.errorbar(s, m, yerr=[m - lo, hi - m], fmt="o-", capsize=3, label="default parameters")
    for shift, b in sensitivity:
        if b["ci_low"] is not None:
            ax.errorbar(
                b["s"] + shift,
                b["difference_mean"],
                yerr=[[b["difference_mean"] - b["ci_low"]], [b["ci_high"] - b["difference_mean"]]],
                fmt="s",
                capsize=3,
                label=b["block"],
            )
    ax.set_xlabel("sigma / mu")
    ax.set_ylabel(f"porosity {engine} - native (95% CI)")
    ax.legend(fontsize="small", ncol=legend_columns)
    save_figure(fig, out / "difference.png", dpi=130)
    difference = fig

    fig = Figure(figsize=(5.5, 5.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    d = [r for r in rows if r["block"] == "default"]
    pn = np.array([r["phi_native"] for r in d])
    pe = np.array([r["phi_engine_union"] for r in d])
    sc = ax.scatter(pn, pe, c=[r["s"] for r in d], s=12, cmap="viridis")
    lim = (float(min(pn.min(), pe.min())) - 0.005, float(max(pn.max(), pe.max())) + 0.005)
    ax.plot(lim, lim, color="black", lw=0.8)
    ax.set_xlim(lim)
    ax.set_ylim(lim)
    ax.set_aspect("equal")
    ax.set_xlabel(native_label)
    ax.set_ylabel(engine_label)
    fig.colorbar(sc, ax=ax, label="sigma / mu")
    save_figure(fig, out / "porosity.png", dpi=130)
    return difference, fig
