"""Films of a deposition of disks: grains travel their recorded paths, pores shade as they
close (docs/films.md, sections 3 and 4).

Frames are RGB arrays painted directly (anti-aliased disks on a pixel grid with the
strip's width across), so a frame costs the pixels of what changed, not a redraw of every
disk: the grains at rest and the closed pores are painted once onto a canvas as they
come, and each frame copies the canvas and adds the grain in flight with the part of its
path travelled. Grain colours are matplotlib's viridis over the radius range. Writing the
frames to MP4 or GIF is `porepack.io.film.write_film`.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from porepack.errors import InputError
from porepack.measure.closing import closing_order
from porepack.packing import Packing
from porepack.paths import Paths
from porepack.viz.pack import require_grains

__all__ = [
    "DEFAULT_SPEED",
    "DiskCanvas",
    "FilmSettings",
    "canvas_for",
    "disk_film",
    "film_frame_count",
    "film_top",
    "grain_colours",
]

#: Default speed, in grains per second of film: 10^4 grains make a 50 s film.
DEFAULT_SPEED = 200.0

_BACKGROUND = np.array([255, 255, 255], dtype=np.float64)
_PORE = np.array([66, 135, 245], dtype=np.float64)
_MOVING = np.array([235, 90, 40], dtype=np.float64)
_TRACE = np.array([120, 120, 120], dtype=np.float64)
_LINE = np.array([200, 40, 40], dtype=np.float64)
_FLOOR = np.array([0, 0, 0], dtype=np.float64)


@dataclass(frozen=True)
class FilmSettings:
    """How a film is timed and sized.

    Attributes
    ----------
    speed : float
        Grains per second of film (each grain travels its path in ``1 / speed`` s).
    fps : float
        Frames per second.
    hold : float
        Seconds of the final pack at the end.
    width_px : int
        Frame width in pixels (even); the height follows from the pack's aspect.
    max_height_px : int
        Largest frame height; a taller pack is drawn narrower to fit.
    pores : bool
        Shade the pores of the window as they close (disks only).
    """

    speed: float = DEFAULT_SPEED
    fps: float = 25.0
    hold: float = 1.0
    width_px: int = 640
    max_height_px: int = 1080
    pores: bool = True

    def __post_init__(self) -> None:
        for name in ("speed", "fps"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"the film {name} must be a positive number (got {value!r})")
        if not (math.isfinite(self.hold) and self.hold >= 0):
            raise InputError(f"the film hold must be 0 or more seconds (got {self.hold!r})")
        if self.width_px < 16 or self.max_height_px < 16:
            raise InputError(
                f"a film frame must be at least 16 pixels wide and high (got {self.width_px})"
            )


def film_frame_count(n: int, settings: FilmSettings) -> int:
    """Frames of a film of ``n`` grains: ``ceil(n fps / speed) + round(hold fps)``.

    Examples
    --------
    >>> film_frame_count(30, FilmSettings(speed=10, fps=5, hold=1))
    20
    """
    return math.ceil(n * settings.fps / settings.speed - 1e-9) + round(
        settings.hold * settings.fps
    )


def grain_colours(r: np.ndarray) -> np.ndarray:
    """RGB (0-255) of each grain: viridis over the radius range."""
    from matplotlib import colormaps

    r = np.asarray(r, dtype=float)
    if r.size == 0:
        return np.zeros((0, 3))
    lo, hi = float(r.min()), float(r.max())
    t = (r - lo) / (hi - lo) if hi > lo else np.full(r.shape, 0.5)
    return np.asarray(colormaps["viridis"](t))[:, :3] * 255.0


class DiskCanvas:
    """A pixel canvas of a strip: ``x`` in ``[0, width)`` across, heights ``[0, top]`` up.

    Pixel ``(i, j)`` has its centre at ``x = (j + 1/2) h``, ``y = top - (i + 1/2) h``,
    ``h = width / nx``; disks crossing the seam of a periodic strip are painted on both
    sides.
    """

    def __init__(self, width: float, top: float, nx: int, *, periodic: bool) -> None:
        self.width = float(width)
        self.h = self.width / nx
        self.nx = int(nx)
        self.ny = max(2, 2 * math.ceil(top / self.h / 2.0))
        self.top = self.ny * self.h
        self.periodic = periodic
        self.pixels = np.empty((self.ny, self.nx, 3))
        self.pixels[:] = _BACKGROUND

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` in pixels."""
        return self.nx, self.ny

    def row(self, y: float) -> int:
        """The row of height ``y``."""
        return int(min(self.ny - 1, max(0, math.floor((self.top - y) / self.h))))

    def disk(self, img: np.ndarray, x: float, y: float, r: float, colour: np.ndarray) -> None:
        """Paint an anti-aliased disk onto ``img`` (the canvas or a copy of it)."""
        rp = r / self.h
        cx = x / self.h - 0.5
        cy = (self.top - y) / self.h - 0.5
        shifts: tuple[float, ...] = (0.0,)
        if self.periodic:
            shifts = (0.0, -float(self.nx), float(self.nx))
        for shift in shifts:
            c = cx + shift
            j0, j1 = max(0, math.floor(c - rp - 1)), min(self.nx, math.ceil(c + rp + 2))
            i0, i1 = max(0, math.floor(cy - rp - 1)), min(self.ny, math.ceil(cy + rp + 2))
            if j0 >= j1 or i0 >= i1:
                continue
            jj, ii = np.meshgrid(np.arange(j0, j1), np.arange(i0, i1))
            d = np.hypot(jj - c, ii - cy)
            alpha = np.clip(rp - d + 0.5, 0.0, 1.0)[..., None]
            patch = img[i0:i1, j0:j1]
            patch[:] = patch * (1.0 - alpha) + colour * alpha

    def hline(self, img: np.ndarray, y: float, colour: np.ndarray, *, dashed: bool) -> None:
        """A horizontal line one pixel thick at height ``y``."""
        i = self.row(y)
        cols = np.arange(self.nx)
        if dashed:
            cols = cols[(cols // 6) % 2 == 0]
        img[i, cols] = colour

    def dots(self, img: np.ndarray, points: np.ndarray, colour: np.ndarray) -> None:
        """Single pixels at ``points`` (``(k, 2)``, x and y)."""
        j = np.floor(points[:, 0] / self.h).astype(np.int64)
        i = np.floor((self.top - points[:, 1]) / self.h).astype(np.int64)
        keep = (i >= 0) & (i < self.ny) & (j >= 0) & (j < self.nx)
        img[i[keep], j[keep]] = colour


def canvas_for(packing: Packing, settings: FilmSettings, top: float) -> DiskCanvas:
    """The canvas of a film of ``packing`` up to the height ``top``: ``settings.width_px``
    wide (even), narrower for a pack taller than ``settings.max_height_px`` allows."""
    width = float(packing.width)
    nx = settings.width_px - settings.width_px % 2
    if top / width * nx > settings.max_height_px:  # a tall pack: a narrower frame
        nx = max(16, int(settings.max_height_px * width / top) // 2 * 2)
        if top / width * nx > 2 * settings.max_height_px:
            raise InputError(
                f"the pack is {top / width:.0f} times as tall as wide, too tall for a film "
                "frame; film a wider strip"
            )
    return DiskCanvas(width, top, nx, periodic=packing.boundary == "periodic")


def film_top(packing: Packing) -> float:
    """The height a film shows: the pack's top plus the drop height above it."""
    return packing.top + 1.5 * packing.d_max


class _Pores:
    """The final pores of the window in the order they close, painted as they do."""

    def __init__(self, packing: Packing, canvas: DiskCanvas, window: tuple[float, float]):
        closing = closing_order(packing, pixel_size=canvas.h, top=canvas.top)
        assert closing.first_cover.shape == (canvas.ny, canvas.nx)
        rows = np.arange(canvas.ny)
        centre = canvas.top - (rows + 0.5) * canvas.h
        in_window = (centre >= window[0]) & (centre <= window[1])
        pore = closing.closed_pores(packing.n) & in_window[:, None]
        flat = np.flatnonzero(pore)
        when = closing.closing.ravel()[flat]
        order = np.argsort(when, kind="stable")
        self.pixels = flat[order]
        self.when = when[order]
        self.done = 0

    def paint(self, canvas: DiskCanvas, grains: int) -> None:
        """Paint the pores closed once ``grains`` grains rest."""
        upto = int(np.searchsorted(self.when, grains, side="left"))
        if upto > self.done:
            k = self.pixels[self.done : upto]
            flat = canvas.pixels.reshape(-1, 3)
            flat[k] = 0.45 * flat[k] + 0.55 * _PORE
            self.done = upto


def disk_film(
    packing: Packing,
    paths: Paths | None,
    settings: FilmSettings,
    *,
    window: tuple[float, float] | None = None,
) -> tuple[tuple[int, int], int, Iterator[np.ndarray]]:
    """The frames of a film of a pack of disks.

    Parameters
    ----------
    packing : Packing
        The pack of disks.
    paths : Paths, optional
        Its recorded paths (`porepack.paths`); without them grains appear
        at their resting places.
    settings : FilmSettings
        Speed, frame rate, hold and size.
    window : tuple of float, optional
        The measurement window: marked by dashed lines, its pores shaded as they close.

    Returns
    -------
    size : tuple of int
        ``(width, height)`` of every frame in pixels (both even).
    count : int
        The number of frames (`film_frame_count`).
    frames : iterator of numpy.ndarray
        ``(height, width, 3)`` uint8 RGB frames, rendered lazily.
    """
    require_grains(packing, "disks", "disk_film films disks; use porepack.viz.film3d for spheres")
    if paths is not None and (
        paths.n != packing.n or paths.end.shape[1] != len(packing.domain.axes)
    ):
        raise InputError(
            f"the paths ({paths.n} grains) do not belong to the pack ({packing.n} grains)"
        )
    canvas = canvas_for(packing, settings, film_top(packing))
    count = film_frame_count(packing.n, settings)
    return canvas.size, count, _frames(packing, paths, settings, canvas, window, count)


def _frames(
    packing: Packing,
    paths: Paths | None,
    settings: FilmSettings,
    canvas: DiskCanvas,
    window: tuple[float, float] | None,
    count: int,
) -> Iterator[np.ndarray]:
    colours = grain_colours(packing.r)
    pores = _Pores(packing, canvas, window) if (settings.pores and window is not None) else None
    base = canvas.pixels
    canvas.hline(base, 0.0, _FLOOR, dashed=False)
    if not canvas.periodic:  # the side walls
        base[:, :2] = _FLOOR
        base[:, -2:] = _FLOOR
    placed = 0
    n = packing.n
    for k in range(count):
        t = (k + 1) / settings.fps
        u = t * settings.speed
        rest = min(n, math.floor(u + 1e-9))
        for i in range(placed, rest):
            canvas.disk(base, packing.x[i], packing.y[i], packing.r[i], colours[i])
        placed = max(placed, rest)
        if pores is not None:
            pores.paint(canvas, rest)
        frame = base.copy()
        if window is not None:
            for bound in window:
                canvas.hline(frame, bound, _LINE, dashed=True)
        if rest < n and paths is not None:
            length = paths.length(rest)
            s = (u - rest) * length
            steps = max(2, math.ceil(s / canvas.h) + 1)
            trail = paths.position(rest, np.linspace(0.0, s, steps))
            canvas.dots(frame, trail, _TRACE)
            x, y = trail[-1]
            canvas.disk(frame, x, y, packing.r[rest], _MOVING)
        yield np.clip(frame + 0.5, 0, 255).astype(np.uint8)
