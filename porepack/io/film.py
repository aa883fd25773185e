"""Film files: MP4 through imageio-ffmpeg, GIF through Pillow, chosen by the extension.

Frames are ``(height, width, 3)`` uint8 RGB arrays (`porepack.viz.film` draws them). The
file is written beside its target and moved into place when the last frame is in, so a
failed or interrupted rendering leaves no partial film (`porepack.io.atomic`). An MP4 is
encoded as the frames come; Pillow holds every GIF frame (one byte a pixel) until the
file is written, so long films are better made as MP4.
"""

from __future__ import annotations

import io
import os
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from porepack.errors import InputError
from porepack.io.atomic import atomic_write_bytes, atomic_write_via
from porepack.optional import require

__all__ = ["FILM_FORMATS", "check_film_path", "write_film"]

#: The film formats by extension.
FILM_FORMATS = (".mp4", ".gif")


def check_film_path(path: str | os.PathLike[str]) -> Path:
    """The film path, refused unless it ends in ``.mp4`` or ``.gif``."""
    p = Path(path)
    if p.suffix.lower() not in FILM_FORMATS:
        raise InputError(
            f"unknown film format {p.suffix or '(none)'!r} of {p}; name the file .mp4 "
            "(imageio-ffmpeg) or .gif (Pillow)"
        )
    return p


def _write_mp4(tmp: Path, frames: Iterable[np.ndarray], fps: float, size: tuple[int, int]) -> None:
    imageio_ffmpeg = require("imageio_ffmpeg")
    writer = imageio_ffmpeg.write_frames(
        str(tmp), size, fps=fps, macro_block_size=2, quality=7, ffmpeg_log_level="error"
    )
    writer.send(None)  # start the encoder
    try:
        for frame in frames:
            writer.send(np.ascontiguousarray(frame, dtype=np.uint8))
    finally:
        writer.close()


def _gif_bytes(frames: Iterable[np.ndarray], fps: float) -> bytes:
    image = require("PIL.Image")
    it = iter(frames)
    try:
        first = image.fromarray(next(it))
    except StopIteration:
        raise InputError("a film needs at least one frame") from None
    rest = (image.fromarray(frame) for frame in it)  # Pillow keeps each as 8-bit palette
    buffer = io.BytesIO()
    first.save(
        buffer, format="GIF", save_all=True, append_images=rest, duration=1000.0 / fps,
        loop=0, optimize=False,
    )  # fmt: skip
    return buffer.getvalue()


def write_film(
    path: str | os.PathLike[str],
    frames: Iterable[np.ndarray],
    *,
    fps: float,
    size: tuple[int, int],
) -> Path:
    """Write ``frames`` (``size = (width, height)`` pixels each) as an MP4 or GIF film.

    Raises
    ------
    InputError
        For an unknown extension, or when imageio-ffmpeg (MP4) or Pillow (GIF) is not
        installed (the message names the ``film`` extra).
    """
    target = check_film_path(path)
    if target.suffix.lower() == ".mp4":
        require("imageio_ffmpeg")
        atomic_write_via(target, lambda tmp: _write_mp4(tmp, frames, fps, size))
    else:
        require("PIL.Image")
        atomic_write_bytes(target, _gif_bytes(frames, fps))
    return target
