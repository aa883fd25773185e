"""Pictures of packs.

matplotlib is imported inside the plotting functions only, and only its object-oriented
API is used (`matplotlib.figure.Figure` with the Agg canvas), so plotting neither needs a
display nor touches pyplot's global state.
"""

from __future__ import annotations

import io as _io
import os
import textwrap
from pathlib import Path
from typing import Any

import numpy as np

from porepack import measure
from porepack.errors import InputError
from porepack.io.atomic import atomic_write_bytes
from porepack.packing import Packing

__all__ = [
    "PLOT_FORMATS",
    "draw_packing",
    "new_figure",
    "plot_packing",
    "require_grains",
    "save_figure",
]

#: File extensions `plot_packing` writes, and the matplotlib format of each.
PLOT_FORMATS: dict[str, str] = {".png": "png", ".svg": "svg", ".pdf": "pdf"}


def require_grains(packing: Packing, grains: str, message: str) -> None:
    """Refuse a pack of other grains than ``grains`` (``"disks"`` or ``"spheres"``, the
    domain's `~porepack.domain.Strip.grains`) with `InputError` ``message``: the guard of
    a picture or film drawn for one kind of grain."""
    if packing.domain.grains != grains:
        raise InputError(message)


def _figure_size(aspect: float) -> tuple[float, float]:
    """Figure size (inches) for a pack of height/width ``aspect``, room for labels added."""
    if aspect <= 1.0:
        ax_w = 8.0
        ax_h = float(np.clip(8.0 * aspect, 1.5, 8.0))
    else:
        ax_h = float(np.clip(8.0 * aspect, 8.0, 12.0))
        ax_w = float(np.clip(ax_h / aspect, 2.0, 8.0))
    return ax_w + 2.0, ax_h + 1.8


def save_figure(fig: Any, path: str | os.PathLike[str], *, dpi: int = 150) -> Path:
    """Render a matplotlib figure to ``path`` atomically; the extension picks the format.

    Raises `InputError` if the extension is not one of `PLOT_FORMATS`.
    """
    target = Path(path)
    fmt = PLOT_FORMATS.get(target.suffix.lower())
    if fmt is None:
        raise InputError(
            f"cannot plot to {target.name}: unknown extension; use one of "
            f"{', '.join(PLOT_FORMATS)}"
        )
    buffer = _io.BytesIO()
    fig.savefig(buffer, format=fmt, dpi=dpi)
    atomic_write_bytes(target, buffer.getvalue())
    return target


def new_figure(width: float, height: float, *, dpi: int = 150) -> Any:
    """A matplotlib figure on the Agg canvas (no pyplot, no display)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def draw_packing(
    ax: Any,
    packing: Packing,
    *,
    window: tuple[float, float] | None = None,
    porosity: float | None = None,
    colorbar: bool = True,
) -> None:
    """Draw a pack of disks onto matplotlib axes: coloured by radius, walls, the window.

    On a periodic strip the disks crossing ``x = 0`` or ``x = L`` are drawn on both sides
    and the picture is clipped to ``[0, L]``; with walls the walls are thick lines. The
    window is a shaded band between two dashed lines, labelled with its porosity.
    """
    from matplotlib.collections import EllipseCollection

    require_grains(
        packing,
        "disks",
        "draw_packing draws disks; draw a pack of spheres with porepack.viz.spheres "
        "(render_packing, plot_section, plot_top_view, plot_profile)",
    )
    width = float(packing.width)
    periodic = packing.boundary == "periodic"
    x, y, r = packing.x, packing.y, packing.r
    if periodic:
        x, y, r = packing.strip.ghost_copies(x, y, r)
    if r.size:
        disks = EllipseCollection(
            2.0 * r,
            2.0 * r,
            np.zeros_like(r),
            units="xy",
            offsets=np.column_stack([x, y]),
            offset_transform=ax.transData,
            cmap="viridis",
            edgecolors="black" if packing.n <= 5000 else "none",
            linewidths=0.2,
        )
        disks.set_array(r)
        # thousands of vector circles make huge SVG/PDF files: embed them as an image
        disks.set_rasterized(packing.n > 2000)
        rmin, rmax = float(np.min(r)), float(np.max(r))
        if rmax > rmin:
            disks.set_clim(rmin, rmax)
        else:
            disks.set_clim(rmin * 0.9, rmin * 1.1)
        ax.add_collection(disks)
        if colorbar:
            ax.figure.colorbar(disks, ax=ax, label="radius", shrink=0.8)
    top = max(packing.top, float(packing.height), 1e-12)
    pad = 0.0 if periodic else 0.02 * width
    ax.set_xlim(-pad, width + pad)
    ax.set_ylim(0.0, top * 1.02)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="black", linewidth=1.5)
    if not periodic:
        for wall in (0.0, width):
            ax.axvline(wall, color="black", linewidth=3.0)
    if window is not None:
        y0, y1 = (float(v) for v in window)
        label = f"window [{y0:.4g}, {y1:.4g}]"
        if porosity is not None:
            label += f", porosity {porosity:.4f}"
        ax.axhspan(y0, y1, color="tab:red", alpha=0.10, linewidth=0, zorder=3, label=label)
        for bound in (y0, y1):
            ax.axhline(bound, color="tab:red", linewidth=1.5, linestyle="--", zorder=4)
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def plot_packing(
    packing: Packing,
    path: str | os.PathLike[str],
    *,
    window: tuple[float, float] | None = None,
    porosity: float | None = None,
    dpi: int = 150,
    title: str | None = None,
) -> Path:
    """Draw a pack, with its measurement window, to a PNG, SVG or PDF file.

    Disks are drawn in data units as one collection (fast for 10^5 disks), coloured by
    radius (see `draw_packing`). The file is written atomically (rendered in memory, then
    renamed into place).

    Parameters
    ----------
    packing : Packing
        The pack.
    path : str or os.PathLike
        Target file; the extension (``.png``, ``.svg``, ``.pdf``) picks the format.
    window : tuple of float, optional
        Measurement window ``(y0, y1)``; the pack's default bulk window when omitted (no
        band when the pack is too shallow to have one).
    porosity : float, optional
        Porosity shown for the window; computed from the pack when omitted.
    dpi : int, optional
        Resolution of raster formats.
    title : str, optional
        Figure title; by default mu, sigma, the number of disks and the porosity.

    Returns
    -------
    pathlib.Path
        The written file.

    Raises
    ------
    InputError
        If the extension is not one of `PLOT_FORMATS`.
    """
    target = Path(path)
    if target.suffix.lower() not in PLOT_FORMATS:
        raise InputError(
            f"cannot plot to {target.name}: unknown extension; use one of "
            f"{', '.join(PLOT_FORMATS)}"
        )
    if window is None:
        try:
            window = measure.default_window(packing)
        except InputError:
            window = None
    if window is not None and porosity is None:
        porosity = measure.porosity(packing, window)

    top = max(packing.top, float(packing.height), 1e-12)
    fig_w, fig_h = _figure_size(top / float(packing.width))
    fig = new_figure(fig_w, fig_h, dpi=dpi)
    ax = fig.add_subplot()
    draw_packing(ax, packing, window=window, porosity=porosity)
    if window is not None:
        fig.legend(loc="outside lower center", fontsize="small", frameon=False)
    if title is None:
        psd = packing.psd
        parts = (
            [f"mu = {psd.mu:g}", f"sigma = {psd.sigma:g}"] if psd is not None else ["given stream"]
        )
        parts.append(f"{packing.n} disks")
        if porosity is not None:
            parts.append(f"porosity {porosity:.4f}")
        parts.append(packing.boundary)
        title = ", ".join(parts)
    ax.set_title(textwrap.fill(title, width=max(24, int(7 * fig_w))))
    return save_figure(fig, target, dpi=dpi)
