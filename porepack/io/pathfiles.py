"""The recorded paths of an output folder: ``paths.npz``, or a replay of the pack's stream.

``porepack simulate --record-paths`` writes ``paths.npz`` beside ``packing.csv``
(`write_paths`). Any other folder of a native pack (every ``simulate`` output, the
``seed-K/native`` packs of ``validate``) gets its paths from `folder_paths`: it replays
the stream its ``packing.json`` describes (the seed, the PSD and the domain, or the
``--stream`` file it names) once with recording on, and refuses unless the replayed pack
equals the stored one bit for bit (docs/films.md, section 3).
"""

from __future__ import annotations

import hashlib
import io
import os
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from porepack.domain import Box
from porepack.errors import InputError
from porepack.io.atomic import atomic_write_bytes
from porepack.io.jsonfiles import read_json
from porepack.packing import Packing
from porepack.paths import Paths

__all__ = ["PATHS_NAME", "folder_paths", "read_paths", "write_paths"]

#: The file of recorded paths in an output folder.
PATHS_NAME = "paths.npz"

PathLike = str | os.PathLike[str]


def write_paths(path: PathLike, paths: Paths) -> None:
    """Write ``paths`` as a compressed ``.npz`` file, atomically."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **paths.to_arrays())  # type: ignore[arg-type]
    atomic_write_bytes(path, buffer.getvalue())


def read_paths(path: PathLike) -> Paths:
    """Read paths written by `write_paths`.

    Raises
    ------
    InputError
        If the file is missing, is not an ``.npz`` file or lacks an array.
    """
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p} does not exist; record paths with simulate --record-paths")
    try:
        with np.load(p, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise InputError(f"{p} is not a paths file ({exc}); delete it to replay") from None
    try:
        return Paths.from_arrays(arrays)
    except InputError as exc:
        raise InputError(f"{p}: {exc}; delete it to replay the stream") from None


def _same(a: Packing, b: Packing) -> bool:
    same = a.n == b.n and all(
        np.array_equal(getattr(a, name), getattr(b, name)) for name in ("x", "y", "r")
    )
    return same and (a.z is None or (b.z is not None and np.array_equal(a.z, b.z)))


def _replay(folder: Path, packing: Packing, progress: Callable[[int], None] | None) -> Paths:
    """Deposit the pack's stream again with recording on."""
    from porepack.engines.native.deposition import (
        trace_sequence,
        trace_sphere_sequence,
        trace_stream,
    )
    from porepack.io.packfiles import JSON_NAME, read_sphere_stream_csv, read_stream_csv
    from porepack.stream import ParticleStream

    meta = read_json(folder / JSON_NAME, what="packing metadata")
    if packing.psd is not None and packing.seed is not None:
        domain = Box(packing.width) if packing.dim == 3 else packing.strip
        stream = ParticleStream(seed=packing.seed, psd=packing.psd, domain=domain)
        replayed, paths = trace_stream(
            stream, height=packing.height, max_grains=max(1, packing.n), progress=progress
        )
    else:
        given = meta.get("stream")
        if not isinstance(given, dict) or not isinstance(given.get("path"), str):
            raise InputError(
                f"{folder} holds a pack of a given sequence but names no stream file to "
                "replay; rerun simulate with --record-paths"
            )
        source = Path(given["path"])
        if not source.is_file():
            raise InputError(
                f"the stream file {source} of {folder} is gone; rerun simulate with --record-paths"
            )
        if given.get("sha256") not in (None, hashlib.sha256(source.read_bytes()).hexdigest()):
            raise InputError(
                f"the stream file {source} changed since {folder} was written; rerun "
                "simulate with --record-paths"
            )
        n = max(1, packing.n)
        if packing.dim == 3:
            x, y, r, theta = read_sphere_stream_csv(source)
            replayed, paths = trace_sphere_sequence(
                x, y, r, theta, width=packing.width, height=packing.height, max_grains=n
            )
        else:
            x, r, tie = read_stream_csv(source)
            replayed, paths = trace_sequence(
                x, r, tie, width=packing.width, height=packing.height,
                boundary=packing.boundary, max_grains=n,
            )  # fmt: skip
    if not _same(replayed, packing):
        raise InputError(
            f"replaying the stream of {folder} does not give its pack (another porepack "
            "version or edited files); rerun simulate with --record-paths"
        )
    return paths


def folder_paths(
    folder: PathLike,
    packing: Packing,
    *,
    progress: Callable[[int], None] | None = None,
) -> tuple[Paths, bool]:
    """The paths of the pack of an output folder, and whether they were replayed.

    ``paths.npz`` when the folder has it (checked against the pack), else a replay of the
    stream (`porepack.engines.native.deposition.trace_stream`) that must give the stored
    pack bit for bit.
    """
    where = Path(folder)
    stored = where / PATHS_NAME
    if stored.is_file():
        paths = read_paths(stored)
        centres = np.column_stack(
            [packing.x, packing.y] if packing.dim == 2 else [packing.x, packing.y, packing.heights]
        )
        ends = paths.end[np.maximum(paths.offsets[1:] - 1, 0)] if paths.n == packing.n else None
        if ends is None or paths.dim != packing.dim or not np.array_equal(ends, centres):
            raise InputError(
                f"{stored} does not end at the grains of the pack ({paths.n} paths in "
                f"{paths.dim}D, {packing.n} grains in {packing.dim}D); delete it to replay "
                "the stream"
            )
        return paths, False
    return _replay(where, packing, progress), True
