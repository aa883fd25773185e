"""The native and an engine's pack of one seed side by side, frame-locked by grain index
(docs/films.md, section 5).

Frame ``k`` shows the same number of grains on both sides, each at its resting place
(the physics engine has no exact path to show). Grains whose centres differ between the
two packs by `porepack.study.crosscheck.PREFIX_TOL` of their radius or more (the tolerance of
the prefix that ``validate`` reports), and grains one pack has and the other has not, are
outlined in red on both sides, and the first of them in black: the film shows where the
packs part, and the grains before it show why (what each grain landed on).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from porepack.errors import InputError
from porepack.packing import Packing
from porepack.study.crosscheck import PREFIX_TOL, displacement
from porepack.viz.film import DiskCanvas, FilmSettings, canvas_for, film_frame_count, grain_colours
from porepack.viz.pack import require_grains

__all__ = ["parted", "side_by_side_film"]

_GAP = 8
_OUTLINE = np.array([220, 30, 30], dtype=np.float64)
_FIRST = np.array([0, 0, 0], dtype=np.float64)


def parted(a: Packing, b: Packing) -> np.ndarray:
    """Bool per grain index up to the longer pack: the two packs place it differently.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.packing import Packing
    >>> def pack(x):
    ...     n = len(x)
    ...     return Packing(x=np.array(x), y=np.ones(n), r=np.ones(n),
    ...                    support=np.full((n, 2), -3), width=40.0, height=2.0)
    >>> parted(pack([2.0, 6.0, 9.0]), pack([2.0, 6.5])).tolist()
    [False, True, True]
    """
    moved = ~(displacement(a, b) < PREFIX_TOL)
    return np.concatenate((moved, np.ones(max(a.n, b.n) - moved.size, dtype=bool)))


def side_by_side_film(
    left: Packing, right: Packing, settings: FilmSettings
) -> tuple[tuple[int, int], int, Iterator[np.ndarray]]:
    """The frames of two packs of disks growing side by side, grain by grain.

    Returns ``(size, count, frames)`` as `porepack.viz.film.disk_film`: the frames are
    the two canvases with a white gap between them.
    """
    for pack in (left, right):
        require_grains(pack, "disks", "the side-by-side film compares two packs of disks")
    if left.width != right.width or left.boundary != right.boundary:
        raise InputError("the two packs of a side-by-side film must share their strip")
    top = max(left.top, right.top) + 0.5 * left.d_max
    half = FilmSettings(
        speed=settings.speed, fps=settings.fps, hold=settings.hold,
        width_px=max(16, (settings.width_px - _GAP) // 2), max_height_px=settings.max_height_px,
        pores=False,
    )  # fmt: skip
    canvases = [canvas_for(p, half, top) for p in (left, right)]
    count = film_frame_count(max(left.n, right.n), settings)
    size = (2 * canvases[0].nx + _GAP, canvases[0].ny)
    return size, count, _frames((left, right), canvases, settings, count)


def _frames(
    packs: tuple[Packing, Packing],
    canvases: list[DiskCanvas],
    settings: FilmSettings,
    count: int,
) -> Iterator[np.ndarray]:
    apart = parted(*packs)
    first = int(np.argmax(apart)) if apart.any() else -1
    colours = [grain_colours(p.r) for p in packs]
    placed = [0, 0]
    for c in canvases:
        c.hline(c.pixels, 0.0, np.zeros(3), dashed=False)
    gap = np.full((canvases[0].ny, _GAP, 3), 255.0)
    for k in range(count):
        rest = math.floor((k + 1) / settings.fps * settings.speed + 1e-9)
        for side, (p, c) in enumerate(zip(packs, canvases, strict=True)):
            upto = min(p.n, rest)
            for i in range(placed[side], upto):
                if apart[i]:
                    ring = _FIRST if i == first else _OUTLINE
                    c.disk(c.pixels, p.x[i], p.y[i], p.r[i], ring)
                    c.disk(c.pixels, p.x[i], p.y[i], 0.7 * p.r[i], colours[side][i])
                else:
                    c.disk(c.pixels, p.x[i], p.y[i], p.r[i], colours[side][i])
            placed[side] = max(placed[side], upto)
        frame = np.concatenate((canvases[0].pixels, gap, canvases[1].pixels), axis=1)
        yield np.clip(frame + 0.5, 0, 255).astype(np.uint8)
