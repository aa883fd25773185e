"""Pictures of sphere packs: a rendering, a vertical section, a top view, the profile.

- `render_packing`: the spheres in their periodic box, rendered off screen by pyvista (the
  ``viz3d`` extra, imported through `porepack.optional.require`), coloured by radius (by
  height when every radius is equal).
- `plot_section`: the circles the plane ``y = y0`` cuts from the spheres (periodic in x
  and y, `section_circles`), with the measurement window.
- `plot_top_view`: the pack seen from above, every sphere a disk coloured by its height,
  higher spheres drawn over lower ones.
- `plot_profile`: porosity in horizontal slices against height, with the window.

Lengths are in the unit of the input (the radii's unit); titles name the PSD, the number
of spheres and the porosity of the window. matplotlib figures are drawn with the helpers
of `porepack.viz.pack` (Agg canvas, atomic writes).
"""

from __future__ import annotations

import io as _io
import os
import textwrap
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from porepack import measure
from porepack.domain import Box, Strip
from porepack.errors import InputError
from porepack.io.atomic import atomic_write_bytes
from porepack.optional import require
from porepack.packing import Packing
from porepack.viz.pack import PLOT_FORMATS, new_figure, require_grains, save_figure

__all__ = [
    "PICTURES",
    "draw_section",
    "pack_title",
    "plot_profile",
    "plot_section",
    "plot_sphere_pictures",
    "plot_top_view",
    "render_packing",
    "section_circles",
    "visible_spheres",
]

#: The pictures `plot_sphere_pictures` writes, by kind: file name in the output folder.
PICTURES: dict[str, str] = {
    "render": "packing.png",
    "section": "packing-section.png",
    "top": "packing-top.png",
    "profile": "packing-profile.png",
}


def _spheres(packing: Packing) -> np.ndarray:
    """The heights of a pack of spheres; `InputError` for a pack of disks."""
    require_grains(
        packing,
        "spheres",
        "this picture is of a pack of spheres (dim 3); draw disks with "
        "porepack.viz.pack.plot_packing",
    )
    return packing.heights


def _check_target(path: str | os.PathLike[str], formats: tuple[str, ...]) -> Path:
    target = Path(path)
    if target.suffix.lower() not in formats:
        raise InputError(
            f"cannot draw to {target.name}: unknown extension; use one of {', '.join(formats)}"
        )
    return target


def pack_title(
    packing: Packing,
    *,
    window: tuple[float, float] | None = None,
    porosity: float | None = None,
) -> str:
    """The title of a picture of a pack: the PSD, the number of grains, the porosity.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.packing import FLOOR, NONE, Packing
    >>> one = np.ones(1)
    >>> p = Packing(x=one, y=one, z=one, r=one, support=[[FLOOR, NONE, NONE]], width=8,
    ...             height=2)
    >>> pack_title(p, window=(0.5, 1.5), porosity=0.75)
    'given stream, 1 spheres, box 8 x 8, porosity 0.7500 in z [0.5, 1.5]'
    """
    psd = packing.psd
    if psd is None:
        parts = ["given stream"]
    else:
        parts = [f"{psd.law} mu = {psd.mu:.4g}, sigma = {psd.sigma:.4g}"]
    parts.append(f"{packing.n} {packing.domain.grains}")
    parts.append(f"box {packing.width:g} x {packing.width:g}")
    if porosity is not None:
        text = f"porosity {porosity:.4f}"
        if window is not None:
            axis = packing.domain.axes[-1]
            text += f" in {axis} [{window[0]:.4g}, {window[1]:.4g}]"
        parts.append(text)
    return ", ".join(parts)


def _window_and_porosity(
    packing: Packing, window: tuple[float, float] | None, porosity: float | None
) -> tuple[tuple[float, float] | None, float | None]:
    """The given window (else the default bulk window, None when the pack has none) and
    its porosity (measured when not given)."""
    if window is None:
        try:
            window = measure.default_window(packing)
        except InputError:
            return None, porosity
    if porosity is None:
        porosity = measure.porosity(packing, window)
    return window, porosity


def _clims(values: np.ndarray) -> tuple[float, float]:
    lo, hi = float(np.min(values)), float(np.max(values))
    if hi > lo:
        return lo, hi
    pad = 0.1 * abs(lo) if lo else 1.0
    return lo - pad, hi + pad


# --------------------------------------------------------------------------- section


def section_circles(
    packing: Packing, y0: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The circles the vertical plane ``y = y0`` cuts from the spheres.

    A sphere of radius ``r`` whose centre is ``dy`` from the plane (the minimum image in
    y, so the plane meets spheres across the seam ``y = 0``) cuts a circle of radius
    ``sqrt(r^2 - dy^2)`` centred at its ``(x, z)``; spheres with ``|dy| >= r`` cut none.

    Parameters
    ----------
    packing : Packing
        A pack of spheres.
    y0 : float
        Position of the plane, in ``[0, L)``.

    Returns
    -------
    x, z, radius, index : numpy.ndarray
        Centres and radii of the circles, and the sphere each comes from, in deposition
        order.

    Raises
    ------
    InputError
        For a pack of disks, or ``y0`` outside ``[0, L)``.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.packing import FLOOR, NONE, Packing
    >>> p = Packing(x=[1.0], y=[0.2], z=[0.5], r=[0.5], support=[[FLOOR, NONE, NONE]],
    ...             width=4.0, height=1.0)
    >>> x, z, radius, index = section_circles(p, 3.9)  # 0.3 from the plane, across y = 0
    >>> np.round(radius, 12).tolist(), index.tolist()
    ([0.4], [0])
    """
    z = _spheres(packing)
    y0 = float(y0)
    if not (0.0 <= y0 < packing.width):
        raise InputError(
            f"section plane y0 = {y0:g} is outside the box [0, {packing.width:g}); "
            "give a y0 inside it"
        )
    dy = packing.domain.minimum_image(packing.y - y0)
    r = packing.r
    cut = np.abs(dy) < r
    index = np.flatnonzero(cut)
    radius = np.sqrt(r[cut] ** 2 - dy[cut] ** 2)
    return packing.x[cut].copy(), z[cut].copy(), radius, index


def _draw_circles(
    ax: Any, x: np.ndarray, y: np.ndarray, radius: np.ndarray, colour: np.ndarray, **kw: Any
) -> Any:
    from matplotlib.collections import EllipseCollection

    circles = EllipseCollection(
        2.0 * radius,
        2.0 * radius,
        np.zeros_like(radius),
        units="xy",
        offsets=np.column_stack([x, y]),
        offset_transform=ax.transData,
        cmap="viridis",
        linewidths=0.2,
        **kw,
    )
    circles.set_array(colour)
    circles.set_rasterized(radius.size > 2000)
    ax.add_collection(circles)
    return circles


def draw_section(ax: Any, packing: Packing, y0: float) -> Any:
    """Draw the circles of `section_circles` onto matplotlib axes, coloured by radius.

    Circles crossing ``x = 0`` or ``x = L`` are drawn on both sides (the section is
    periodic in x). Returns the collection (None when the plane cuts no sphere).
    """
    L = float(packing.width)
    x, z, radius, index = section_circles(packing, y0)
    if radius.size == 0:
        return None
    # ghost_copies appends the copies of the circles crossing x = 0, then x = L
    colour = packing.r[np.concatenate([index, index[x - radius < 0], index[x + radius > L]])]
    x, z, radius = Strip(L).ghost_copies(x, z, radius)
    edges = "black" if radius.size <= 5000 else "none"
    circles = _draw_circles(ax, x, z, radius, colour, edgecolors=edges)
    circles.set_clim(*_clims(packing.r))
    return circles


def plot_section(
    packing: Packing,
    path: str | os.PathLike[str],
    *,
    y0: float | None = None,
    window: tuple[float, float] | None = None,
    porosity: float | None = None,
    dpi: int = 150,
) -> Path:
    """Draw the vertical section ``y = y0`` of a sphere pack to a PNG, SVG or PDF file.

    The circles of `section_circles`, coloured by the radius of their sphere, periodic in
    x (circles crossing ``x = 0`` or ``x = L`` drawn on both sides), the floor and the
    measurement window as a shaded band.

    Parameters
    ----------
    packing : Packing
        A pack of spheres.
    path : str or os.PathLike
        Target file; the extension picks the format (`porepack.viz.pack.PLOT_FORMATS`).
    y0 : float, optional
        The plane; the middle of the box by default.
    window, porosity : optional
        The measurement window ``(z0, z1)`` and its porosity (the default bulk window and
        its measured porosity when omitted).
    dpi : int, optional
        Resolution of raster formats.

    Returns
    -------
    pathlib.Path
        The written file.
    """
    target = _check_target(path, tuple(PLOT_FORMATS))
    L = float(packing.width)
    y0 = 0.5 * L if y0 is None else float(y0)
    window, porosity = _window_and_porosity(packing, window, porosity)
    top = max(packing.top, float(packing.height), 1e-12)
    fig = new_figure(10.0, float(np.clip(8.0 * top / L, 2.5, 10.0)) + 1.8, dpi=dpi)
    ax = fig.add_subplot()
    circles = draw_section(ax, packing, y0)
    if circles is not None:
        fig.colorbar(circles, ax=ax, label="sphere radius", shrink=0.8)
    ax.set_xlim(0.0, L)
    ax.set_ylim(0.0, top * 1.02)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="black", linewidth=1.5)
    if window is not None:
        label = f"window z [{window[0]:.4g}, {window[1]:.4g}]"
        if porosity is not None:
            label += f", porosity {porosity:.4f}"
        ax.axhspan(*window, color="tab:red", alpha=0.10, linewidth=0, zorder=3, label=label)
        for bound in window:
            ax.axhline(bound, color="tab:red", linewidth=1.5, linestyle="--", zorder=4)
        ax.legend(loc="upper right", fontsize="small", framealpha=0.9)
    ax.set_xlabel("x")
    ax.set_ylabel("z (height)")
    title = f"Section y = {y0:.4g}: " + pack_title(packing, window=window, porosity=porosity)
    ax.set_title(textwrap.fill(title, width=80), fontsize="medium")
    return save_figure(fig, target, dpi=dpi)


# -------------------------------------------------------------------------- top view


def plot_top_view(
    packing: Packing,
    path: str | os.PathLike[str],
    *,
    window: tuple[float, float] | None = None,
    porosity: float | None = None,
    dpi: int = 150,
) -> Path:
    """Draw a sphere pack seen from above, coloured by height, to a PNG, SVG or PDF file.

    Every sphere is a disk of its radius at its ``(x, y)``, coloured by its centre height
    ``z``; spheres are drawn from the lowest to the highest, so what shows is what a
    camera far above sees. Spheres crossing a side of the periodic box are drawn on both
    sides (and across the corners).

    Returns
    -------
    pathlib.Path
        The written file.
    """
    target = _check_target(path, tuple(PLOT_FORMATS))
    z = _spheres(packing)
    window, porosity = _window_and_porosity(packing, window, porosity)
    L = float(packing.width)
    xs, ys, zs, rs = Box(L).ghost_copies(packing.x, packing.y, z, packing.r)
    order = np.argsort(zs, kind="stable")
    fig = new_figure(9.0, 8.0, dpi=dpi)
    ax = fig.add_subplot()
    if rs.size:
        disks = _draw_circles(
            ax, xs[order], ys[order], rs[order], zs[order],
            edgecolors="black" if rs.size <= 5000 else "none",
        )  # fmt: skip
        # most of a pack is hidden: the colours span the upper half of the heights
        disks.set_clim(*_clims(z[z >= np.median(z)]))
        fig.colorbar(disks, ax=ax, label="height z of the sphere centre", shrink=0.8)
    ax.set_xlim(0.0, L)
    ax.set_ylim(0.0, L)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    title = "Top view: " + pack_title(packing, window=window, porosity=porosity)
    ax.set_title(textwrap.fill(title, width=70), fontsize="medium")
    return save_figure(fig, target, dpi=dpi)


# --------------------------------------------------------------------------- profile


def plot_profile(
    packing: Packing,
    path: str | os.PathLike[str],
    *,
    thickness: float | None = None,
    window: tuple[float, float] | None = None,
    porosity: float | None = None,
    dpi: int = 150,
) -> Path:
    """Draw the porosity in horizontal slices against height to a PNG, SVG or PDF file.

    The profile of `porepack.measure.porosity_profile` (exact, the floor layer, the bulk
    and the rough top), heights in mean diameters of the pack, with the window shaded.

    Parameters
    ----------
    thickness : float, optional
        Slice thickness; an eighth of the pack's mean diameter by default.

    Returns
    -------
    pathlib.Path
        The written file.
    """
    target = _check_target(path, tuple(PLOT_FORMATS))
    _spheres(packing)
    if packing.n == 0:
        raise InputError("the pack is empty; a porosity profile needs spheres")
    window, porosity = _window_and_porosity(packing, window, porosity)
    d_mean = 2.0 * float(np.mean(packing.r))
    if thickness is None:
        thickness = d_mean / 8.0
    edges, phi = measure.porosity_profile(packing, thickness)
    centres = 0.5 * (edges[:-1] + edges[1:]) / d_mean
    fig = new_figure(7.0, 6.0, dpi=dpi)
    ax = fig.add_subplot()
    ax.plot(phi, centres, color="tab:blue", linewidth=1.2, label=f"slices of {thickness:.3g}")
    if window is not None:
        label = "window"
        if porosity is not None:
            label += f", porosity {porosity:.4f}"
            ax.axvline(porosity, color="tab:red", linewidth=0.8, linestyle=":")
        ax.axhspan(window[0] / d_mean, window[1] / d_mean, color="tab:red", alpha=0.10,
                   linewidth=0, label=label)  # fmt: skip
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, float(edges[-1]) / d_mean)
    ax.set_xlabel("porosity of the slice")
    ax.set_ylabel(f"height / mean diameter ({d_mean:.4g})")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")
    title = "Porosity profile: " + pack_title(packing, window=window, porosity=porosity)
    ax.set_title(textwrap.fill(title, width=60), fontsize="medium")
    return save_figure(fig, target, dpi=dpi)


# ------------------------------------------------------------------------- rendering


def _sphere_resolution(n: int) -> int:
    """Facets of one glyph sphere: fine for small packs, coarse for 10^5 spheres."""
    if n <= 500:
        return 20
    if n <= 5000:
        return 12
    if n <= 20000:
        return 8
    return 6


#: Spheres deeper than this many largest diameters below the top of their column, and
#: as far from the box's two camera-side faces, are left out of a rendering.
HIDDEN_DEPTH = 2.0
#: Packs of at most this many spheres are rendered whole.
RENDER_ALL = 5000


def visible_spheres(packing: Packing) -> np.ndarray:
    """Which spheres `render_packing` draws: a boolean mask.

    A pack of up to `RENDER_ALL` spheres is drawn whole. In a larger one the camera (from
    +x, +y, above) sees the top surface and the faces ``x = L`` and ``y = L``; a sphere
    more than `HIDDEN_DEPTH` largest diameters below the highest sphere top of its column
    (columns one largest diameter wide) and as far inside both faces is hidden behind the
    others and left out, which keeps the rendering of 10^5 spheres to a few seconds. A
    picture, not a measurement: a rare deep line of sight may lose a speck.
    """
    z = _spheres(packing)
    n = packing.n
    if n <= RENDER_ALL:
        return np.ones(n, dtype=bool)
    L = float(packing.width)
    d = 2.0 * float(np.max(packing.r))
    depth = HIDDEN_DEPTH * d
    ncol = max(1, int(L // d))
    col = (np.minimum((packing.x / L * ncol).astype(np.int64), ncol - 1) * ncol
           + np.minimum((packing.y / L * ncol).astype(np.int64), ncol - 1))  # fmt: skip
    tops = np.full(ncol * ncol, -np.inf)
    np.maximum.at(tops, col, z + packing.r)
    near_top = z + packing.r >= tops[col] - depth
    near_side = (packing.x + packing.r >= L - depth) | (packing.y + packing.r >= L - depth)
    return np.asarray(near_top | near_side)


def render_packing(
    packing: Packing,
    path: str | os.PathLike[str],
    *,
    window: tuple[float, float] | None = None,
    porosity: float | None = None,
    size: tuple[int, int] = (1200, 1000),
) -> Path:
    """Render a sphere pack in its box with pyvista, off screen, to a PNG file.

    The spheres are glyphs at their centres, coloured by radius (by height when every
    radius is equal), with the box's outline, a colour bar and the title of `pack_title`;
    spheres hidden deep inside a large pack are left out (`visible_spheres`).
    Without a display, VTK's EGL window is chosen (``VTK_DEFAULT_OPENGL_WINDOW``, unless
    set already), so no X server is needed.

    Parameters
    ----------
    packing : Packing
        A pack of spheres.
    path : str or os.PathLike
        Target ``.png`` file, written atomically.
    window, porosity : optional
        For the title (default: the bulk window and its porosity).
    size : tuple of int, optional
        Image width and height in pixels.

    Returns
    -------
    pathlib.Path
        The written file.

    Raises
    ------
    InputError
        If pyvista is not installed (the message says how to install it), for a pack of
        disks, or for an extension other than ``.png``.
    """
    target = _check_target(path, (".png",))
    z = _spheres(packing)
    pv = require("pyvista")
    from matplotlib.image import imsave

    window, porosity = _window_and_porosity(packing, window, porosity)
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    L = float(packing.width)
    top = max(packing.top, 1e-12)
    plotter = pv.Plotter(off_screen=True, window_size=list(size))
    try:
        plotter.set_background("white")
        if packing.n:
            shown = np.flatnonzero(visible_spheres(packing))
            cloud = pv.PolyData(np.column_stack([packing.x, packing.y, z])[shown])
            cloud["diameter"] = 2.0 * packing.r[shown]
            equal = float(np.min(packing.r)) == float(np.max(packing.r))
            name = "height z" if equal else "radius"
            cloud[name] = (z if equal else packing.r)[shown]
            res = _sphere_resolution(shown.size)
            ball = pv.Sphere(radius=0.5, theta_resolution=res, phi_resolution=res)
            glyphs = cloud.glyph(geom=ball, scale="diameter", orient=False)
            plotter.add_mesh(
                glyphs, scalars=name, cmap="viridis", smooth_shading=shown.size <= 20000,
                clim=_clims(z if equal else packing.r),
                scalar_bar_args={"title": name, "color": "black", "vertical": True},
            )  # fmt: skip
        plotter.add_mesh(pv.Box(bounds=(0.0, L, 0.0, L, 0.0, top)).outline(), color="black")
        plotter.add_text(
            textwrap.fill(pack_title(packing, window=window, porosity=porosity), width=70),
            position="upper_left", font_size=10, color="black",
        )  # fmt: skip
        plotter.view_isometric()
        plotter.camera.zoom(0.92)
        image = plotter.screenshot(None, return_img=True)
    finally:
        plotter.close()
    buffer = _io.BytesIO()
    imsave(buffer, np.asarray(image), format="png")
    atomic_write_bytes(target, buffer.getvalue())
    return target


# ----------------------------------------------------------------------------- all


def plot_sphere_pictures(
    packing: Packing,
    folder: str | os.PathLike[str],
    *,
    window: tuple[float, float] | None = None,
    porosity: float | None = None,
    render: bool = True,
) -> list[str]:
    """Write the pictures of a sphere pack into ``folder`` (names in `PICTURES`).

    The rendering is skipped with ``render=False``. Returns the names written, in the
    order of `PICTURES`.
    """
    out = Path(folder)
    written = []
    kinds: dict[str, Callable[..., Path]] = {
        "render": render_packing,
        "section": plot_section,
        "top": plot_top_view,
        "profile": plot_profile,
    }
    for kind, name in PICTURES.items():
        if kind == "render" and not render:
            continue
        kinds[kind](packing, out / name, window=window, porosity=porosity)
        written.append(name)
    return written
