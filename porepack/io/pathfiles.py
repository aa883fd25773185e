"""The recorded paths of an output folder: ``paths.npz`` and what a replay would need.

``porepack simulate --record-paths`` writes ``paths.npz`` beside ``packing.csv``
(`write_paths`); `stored_paths` reads it back, checked against the folder's pack. A folder
without it (every other ``simulate`` output, the ``seed-K/native`` packs of ``validate``)
can have its stream replayed with recording on by the caller (``porepack animate``): the
pack's seed and PSD, or the ``--stream`` file `stream_source` finds and checks
(docs/films.md, section 3). Nothing here deposits.
"""

from __future__ import annotations

import hashlib
import io
import os
import zipfile
from pathlib import Path

import numpy as np

from porepack.errors import InputError
from porepack.io.atomic import atomic_write_bytes
from porepack.io.jsonfiles import read_json
from porepack.packing import Packing
from porepack.paths import Paths

__all__ = ["PATHS_NAME", "read_paths", "stored_paths", "stream_source", "write_paths"]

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


def stream_source(folder: PathLike, packing: Packing) -> Path | None:
    """The stream file to replay for the pack of ``folder``: None for a generated stream
    (the pack's seed and PSD say it all), else the ``--stream`` file its ``packing.json``
    names, checked to exist and to be unchanged (its SHA-256).

    Raises
    ------
    InputError
        If the pack is of a given sequence whose file is not named, is gone or changed.
    """
    from porepack.io.packfiles import JSON_NAME

    where = Path(folder)
    if packing.psd is not None and packing.seed is not None:
        return None
    given = read_json(where / JSON_NAME, what="packing metadata").get("stream")
    if not isinstance(given, dict) or not isinstance(given.get("path"), str):
        raise InputError(
            f"{where} holds a pack of a given sequence but names no stream file to "
            "replay; rerun simulate with --record-paths"
        )
    source = Path(given["path"])
    if not source.is_file():
        raise InputError(
            f"the stream file {source} of {where} is gone; rerun simulate with --record-paths"
        )
    if given.get("sha256") not in (None, hashlib.sha256(source.read_bytes()).hexdigest()):
        raise InputError(
            f"the stream file {source} changed since {where} was written; rerun "
            "simulate with --record-paths"
        )
    return source


def stored_paths(folder: PathLike, packing: Packing) -> Paths | None:
    """The paths in ``folder``'s ``paths.npz``, checked to end at the grains of
    ``packing``; None when the folder has no such file.

    Raises
    ------
    InputError
        If the file is unreadable or its paths do not end at the pack's grains.
    """
    stored = Path(folder) / PATHS_NAME
    if not stored.is_file():
        return None
    paths = read_paths(stored)
    ends = paths.end[np.maximum(paths.offsets[1:] - 1, 0)] if paths.n == packing.n else None
    if ends is None or not np.array_equal(ends, packing.centres):  # shapes hold the dims
        raise InputError(
            f"{stored} does not end at the grains of the pack ({paths.n} paths in "
            f"{paths.dim}D, {packing.n} grains in {packing.dim}D); delete it to replay "
            "the stream"
        )
    return paths
