"""Films of a deposition of spheres, rendered off screen by pyvista (docs/films.md, 6).

The pack grows grain by grain as in the 2D film (`porepack.viz.film`): the spheres at
rest are glyphs coloured by radius, the sphere in flight travels its recorded path, the
box is outlined, and one camera frames the final pack. A turntable (a full turn of the
camera about the box's vertical axis) of the final pack may follow.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator

import numpy as np

from porepack.errors import InputError
from porepack.optional import require
from porepack.packing import Packing
from porepack.paths import Paths
from porepack.viz.film import FilmSettings, film_frame_count
from porepack.viz.pack import require_grains

__all__ = ["TURNTABLE_SECONDS", "sphere_film"]

#: Length of a turntable, in seconds of film.
TURNTABLE_SECONDS = 4.0


def sphere_film(
    packing: Packing,
    paths: Paths | None,
    settings: FilmSettings,
    *,
    turntable: bool = False,
) -> tuple[tuple[int, int], int, Iterator[np.ndarray]]:
    """The frames of a film of a pack of spheres (and a turntable of the final pack).

    Returns ``(size, count, frames)`` as `porepack.viz.film.disk_film`; the frame height
    is three quarters of the width. The count is `film_frame_count` plus
    ``round(TURNTABLE_SECONDS * fps)`` with ``turntable``.
    """
    require_grains(
        packing, "spheres", "sphere_film films spheres; use porepack.viz.film for disks"
    )
    if paths is not None and (
        paths.n != packing.n or paths.end.shape[1] != len(packing.domain.axes)
    ):
        raise InputError(
            f"the paths ({paths.n} grains) do not belong to the pack ({packing.n} grains)"
        )
    require("pyvista")
    width = settings.width_px - settings.width_px % 2
    size = (width, (3 * width // 4) // 2 * 2)
    count = film_frame_count(packing.n, settings)
    turns = round(TURNTABLE_SECONDS * settings.fps) if turntable else 0
    return size, count + turns, _frames(packing, paths, settings, size, count, turns)


def _frames(
    packing: Packing,
    paths: Paths | None,
    settings: FilmSettings,
    size: tuple[int, int],
    count: int,
    turns: int,
) -> Iterator[np.ndarray]:
    pv = require("pyvista")
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    L = float(packing.width)
    top = packing.top + packing.d_max + 0.5 * packing.d_max
    centres = packing.centres
    lo, hi = float(packing.r.min(initial=1.0)), float(packing.r.max(initial=1.0))
    clim = (lo, hi) if hi > lo else (0.9 * lo, 1.1 * lo)
    ball = pv.Sphere(radius=0.5, theta_resolution=14, phi_resolution=14)
    plotter = pv.Plotter(off_screen=True, window_size=list(size))
    try:
        plotter.set_background("white")
        plotter.add_mesh(pv.Box(bounds=(0.0, L, 0.0, L, 0.0, top)).outline(), color="black")
        plotter.view_isometric()
        plotter.reset_camera(bounds=(0.0, L, 0.0, L, 0.0, top))
        plotter.camera.zoom(0.95)
        focal = np.array([0.5 * L, 0.5 * L, 0.5 * top])
        start = np.array(plotter.camera.position)
        shown = -1
        n = packing.n
        for k in range(count + turns):
            rest = (
                n
                if k >= count
                else min(n, math.floor((k + 1) / settings.fps * settings.speed + 1e-9))
            )
            if rest != shown and rest > 0:
                cloud = pv.PolyData(centres[:rest])
                cloud["diameter"] = 2.0 * packing.r[:rest]
                cloud["radius"] = packing.r[:rest]
                glyphs = cloud.glyph(geom=ball, scale="diameter", orient=False)
                plotter.add_mesh(
                    glyphs, scalars="radius", cmap="viridis", clim=clim, name="settled",
                    show_scalar_bar=False, smooth_shading=True,
                )  # fmt: skip
                shown = rest
            if k < count and rest < n and paths is not None:
                u = (k + 1) / settings.fps * settings.speed - rest
                at = paths.position(rest, u * paths.length(rest))
                plotter.add_mesh(
                    pv.Sphere(radius=float(packing.r[rest]), center=at), color="orangered",
                    name="moving", smooth_shading=True,
                )  # fmt: skip
            else:
                plotter.remove_actor("moving")
            if k >= count:
                angle = 2.0 * math.pi * (k - count + 1) / turns
                c, s = math.cos(angle), math.sin(angle)
                d = start - focal
                plotter.camera.position = tuple(
                    focal + np.array([c * d[0] - s * d[1], s * d[0] + c * d[1], d[2]])
                )
                plotter.camera.focal_point = tuple(focal)
            image = plotter.screenshot(None, return_img=True)
            yield np.ascontiguousarray(np.asarray(image)[:, :, :3], dtype=np.uint8)
    finally:
        plotter.close()
