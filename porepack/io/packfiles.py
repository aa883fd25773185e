"""Pack files: a pack in an output folder, and given particle streams.

A pack is stored as two files side by side in an output folder:

``packing.csv``
    Header ``x,y,r``, one disk a row, in deposition order, every value written with the
    shortest representation that reads back to the same float (``repr``), so reading a
    pack back gives the same numbers bit for bit. A pack of spheres has the header
    ``x,y,z,r,support_1,support_2,support_3``: the centre, the radius and the three
    support codes of `porepack.packing.Packing.support` (a sphere index, ``-1`` the floor,
    ``-3`` none), written as integers.
``packing.json``
    Every input (PSD law, mu, sigma, width, height, boundary, seed), the stop reason, the
    number of disks, the measurement window, the porosity, the porepack version and the run
    time.

Every file is written atomically (`porepack.io.atomic`); an output folder is written
completely or not at all (`OutputFolder`).

This module never imports matplotlib.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import hashlib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from porepack.domain import Box, Domain, Strip
from porepack.errors import InputError
from porepack.io.atomic import OutputFolder, PathLike, atomic_write_bytes, atomic_write_text
from porepack.io.jsonfiles import read_json, write_json
from porepack.io.record import (
    check_pack_record,
    library_versions,
    pack_record,
    packing_from_record,
    porepack_version,
    record_dim,
)
from porepack.io.tables import format_columns, read_numeric_table
from porepack.measure.exact import length_units
from porepack.measure.invariants import overlaps
from porepack.packing import FLOOR, NONE, Packing
from porepack.psd import SAMPLER
from porepack.stream import STREAM_VERSION

# OutputFolder, the atomic writers, write_json and porepack_version live in
# porepack.io.atomic, .jsonfiles and .record; they are named here too, where callers of
# the pack files have always found them.
__all__ = [
    "CSV_NAME",
    "FORMAT",
    "FORMAT_VERSION",
    "JSON_NAME",
    "SPHERE_HEADER",
    "SPHERE_STREAM_HEADERS",
    "OutputFolder",
    "atomic_write_bytes",
    "atomic_write_text",
    "library_versions",
    "packing_metadata",
    "porepack_version",
    "read_length_unit",
    "read_packing",
    "read_sphere_stream_csv",
    "read_stream_csv",
    "write_json",
    "write_packing_csv",
]

#: Header of ``packing.csv`` for a pack of spheres.
SPHERE_HEADER = "x,y,z,r,support_1,support_2,support_3"
#: Headers of a stream file of spheres (``tie`` is the tie-break direction in radians).
SPHERE_STREAM_HEADERS = ("x,y,r", "x,y,r,tie")

#: File name of the disk table in an output folder.
CSV_NAME = "packing.csv"
#: File name of the metadata record in an output folder.
JSON_NAME = "packing.json"
#: Value of the ``"format"`` key of ``packing.json``.
FORMAT = "porepack.packing"
#: Value of the ``"format_version"`` key of ``packing.json``.
FORMAT_VERSION = 1

_PACKING_HEADER = "x,y,r"
_STREAM_HEADERS = ("x,r", "x,r,tie")


@dataclass(frozen=True)
class _Table:
    """The columns of ``packing.csv`` for one kind of domain: the header, and whether the
    support codes follow the centre and radius (the disk table, older, has none)."""

    header: str
    supports: bool


#: The pack table of each kind of domain.
_TABLES = {Strip.kind: _Table(_PACKING_HEADER, False), Box.kind: _Table(SPHERE_HEADER, True)}


# ------------------------------------------------------------------------------- writing


def write_packing_csv(path: PathLike, packing: Packing) -> str:
    """Write the disks of ``packing`` to a CSV file with header ``x,y,r``.

    One disk a row, in deposition order. Each value is written as the shortest decimal
    string that reads back to the same double (Python's float ``repr``), so
    `read_packing` restores the coordinates exactly. The file is written atomically. A
    pack of spheres is written under `SPHERE_HEADER`, its supports as integers.

    Parameters
    ----------
    path : str or os.PathLike
        Target file (conventionally ``packing.csv`` in an output folder).
    packing : Packing
        The pack to write.

    Returns
    -------
    str
        The SHA-256 of the bytes written; ``porepack simulate`` records it in
        ``packing.json`` as ``csv_sha256``, and `read_packing` checks it.
    """
    table = _TABLES[packing.domain.kind]
    columns = [*packing.centres.T, packing.r]
    if table.supports:
        columns += list(packing.support.astype(np.int64).T)
    data = format_columns(table.header, columns).encode()
    atomic_write_bytes(path, data)
    return hashlib.sha256(data).hexdigest()


def packing_metadata(
    packing: Packing,
    *,
    window: tuple[float, float] | None,
    porosity: float | None,
    seconds: float,
    extra: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The record written as ``packing.json`` for a pack.

    Parameters
    ----------
    packing : Packing
        The pack.
    window : tuple of float or None
        The measurement window ``(y0, y1)`` the porosity was measured in (heights ``(z0,
        z1)`` for spheres); None for a pack without one (written as null).
    porosity : float or None
        The porosity of that window; None when it is undefined (no window).
    seconds : float
        Run time of the deposition, in seconds.
    extra : mapping, optional
        Further JSON-serialisable entries (e.g. ``max_grains``, the stream file); they may
        not replace the standard keys.

    Returns
    -------
    dict
        The pack record (`porepack.io.record.pack_record`: ``format``,
        ``format_version``, ``porepack_version``, ``width``, ``height``, ``boundary``,
        ``seed``, ``stop``, ``n_disks``, ``psd``), then ``created`` (UTC, ISO 8601),
        ``law``, ``mu``, ``sigma`` (None for a given stream), ``window`` (``[y0, y1]``),
        ``porosity``, ``seconds``, ``stream_version`` and ``sampler`` (None for a given
        stream; see `porepack.stream.stream_version`), ``libraries``
        (`porepack.io.record.library_versions`), then ``extra``. Files written before the
        version fields existed read as they are.

    Raises
    ------
    ValueError
        If ``extra`` repeats a standard key.
    """
    psd = packing.psd
    meta: dict[str, Any] = {
        **pack_record(packing, format=FORMAT, format_version=FORMAT_VERSION),
        "created": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
        "law": None if psd is None else str(psd.law),
        "mu": None if psd is None else float(psd.mu),
        "sigma": None if psd is None else float(psd.sigma),
        "window": None if window is None else [float(v) for v in window],
        "porosity": None if porosity is None else float(porosity),
        "seconds": float(seconds),
        "stream_version": None if psd is None else STREAM_VERSION,
        "sampler": None if psd is None else SAMPLER,
        "libraries": library_versions(),
    }
    if extra:
        clash = sorted(set(extra) & set(meta))
        if clash:
            raise ValueError(f"extra metadata may not replace standard keys: {clash}")
        meta.update(extra)
    return meta


# ------------------------------------------------------------------------------- reading


def _packing_paths(path: PathLike) -> tuple[Path, Path]:
    p = Path(path)
    if p.is_dir():
        return p / JSON_NAME, p / CSV_NAME
    if p.suffix == ".json":
        return p, p.with_suffix(".csv")
    if p.suffix == ".csv":
        return p.with_suffix(".json"), p
    raise InputError(
        f"{p} is neither an output folder nor a packing .json/.csv file; "
        "give the folder written by 'porepack simulate --out'"
    )


def read_length_unit(path: PathLike) -> str | None:
    """The ``length_unit`` packing.json records for the pack at ``path`` (a folder or its
    files, as `read_packing`); None for a dimensionless pack or a file written before the
    key existed."""
    json_path, _ = _packing_paths(path)
    meta = read_json(json_path, what="pack record")
    unit = meta.get("length_unit") if isinstance(meta, dict) else None
    return None if unit is None else str(unit)


def _check_grains(packing: Packing, csv_path: Path, overlap_tol: float) -> None:
    """Refuse a pack whose grains leave the domain, cross the floor or overlap, or whose
    recorded supports (spheres) do not touch."""
    domain, r, h = packing.domain, packing.r, packing.heights
    centres = packing.centres
    for axis in domain.horizontal_axes:
        c = centres[:, axis]
        outside = (c < 0) | (c >= domain.width)
        if outside.any():
            row = int(outside.argmax())
            raise InputError(
                f"{csv_path}:{row + 2}: {domain.axes[axis]} = {float(c[row])!r} is outside "
                f"the {domain.kind} [0, {domain.width:g}); the file is damaged or belongs to "
                "another width"
            )
    below = h - r < -overlap_tol * r
    if below.any():
        row = int(below.argmax())
        up = domain.axes[-1]
        raise InputError(
            f"{csv_path}:{row + 2}: {domain.grain} {row} ({up} = {float(h[row])!r}, r = "
            f"{float(r[row])!r}) reaches below the floor {up} = 0; the file is damaged"
        )
    scaled = _in_measured_units(packing)
    pairs, rel = overlaps(scaled)
    bad = rel > overlap_tol
    if bad.any():
        k = int(np.argmax(np.where(bad, rel, -np.inf)))
        i, j = sorted(int(v) for v in pairs[k])
        raise InputError(
            f"{csv_path}: {domain.grains} {i} and {j} (lines {i + 2} and {j + 2}) overlap by "
            f"{float(rel[k]):.3g} of the smaller radius (more than {overlap_tol:g}); "
            "a pack of porepack never overlaps, the file is damaged or edited"
        )
    _check_supports(packing, csv_path, overlap_tol, scaled)


def _in_measured_units(packing: Packing) -> Packing:
    """``packing`` in the units its distances are checked in: itself, or for radii beyond
    ``2**+-128`` (where squared distances over- or underflow) every length times the
    power of two of `porepack.measure.exact.length_units`."""
    e = length_units(packing.r)
    if e == 0:
        return packing
    lengths = {name: np.ldexp(getattr(packing, name), e) for name in (*packing.domain.axes, "r")}
    return dataclasses.replace(
        packing, **lengths, width=math.ldexp(packing.width, e),
        height=math.ldexp(packing.height, e), psd=None,
    )  # fmt: skip


def _check_supports(packing: Packing, csv_path: Path, tol: float, scaled: Packing) -> None:
    """Every recorded support touches its grain (the floor: height ``r``) to ``tol``;
    distances are measured on ``scaled`` (`_in_measured_units`).

    Disk tables store no supports, so this checks spheres only."""
    r, h, grain = packing.r, packing.heights, packing.domain.grain
    rows, cols = np.nonzero(packing.support >= 0)
    k = packing.support[rows, cols].astype(np.int64)
    if rows.size:
        rs = scaled.r
        dist = scaled.domain.distance(scaled.centres[rows], scaled.centres[k])
        gap = np.abs(dist - (rs[rows] + rs[k])) / np.minimum(rs[rows], rs[k])
        bad = gap > tol
        if bad.any():
            m = int(np.argmax(np.where(bad, gap, -np.inf)))
            row = int(rows[m])
            raise InputError(
                f"{csv_path}:{row + 2}: {grain} {row} does not touch its support {int(k[m])} "
                f"(gap {float(gap[m]):.3g} of the smaller radius, more than {tol:g}); "
                "the file is damaged or edited"
            )
    floor = np.flatnonzero((packing.support == FLOOR).any(axis=1))
    off = np.abs(h[floor] - r[floor]) > tol * r[floor]
    if off.any():
        row = int(floor[int(off.argmax())])
        up = packing.domain.axes[-1]
        raise InputError(
            f"{csv_path}:{row + 2}: {grain} {row} rests on the floor but {up} = "
            f"{float(h[row])!r} is not its radius {float(r[row])!r}; the file is damaged or "
            "edited"
        )


def _supports(codes: np.ndarray, csv_path: Path, grain: str) -> np.ndarray:
    """The support columns of a pack table as integers, each a code or an earlier grain."""
    n = codes.shape[0]
    earlier = np.arange(n)[:, None]
    valid = (codes == FLOOR) | (codes == NONE) | ((codes >= 0) & (codes < earlier))
    valid &= codes == np.round(codes)
    if not valid.all():
        row, col = (int(v) for v in np.argwhere(~valid)[0])
        raise InputError(
            f"{csv_path}:{row + 2}: support_{col + 1} = {float(codes[row, col])!r} is neither "
            f"an earlier {grain} (0 to {row - 1}), -1 (the floor) nor -3 (none)"
        )
    return codes.astype(np.int64)


def read_packing(path: PathLike, *, check: bool = False, overlap_tol: float = 1e-9) -> Packing:
    """Read a pack written by ``porepack simulate`` back into a `Packing`.

    Parameters
    ----------
    path : str or os.PathLike
        The output folder, or the ``packing.json`` or ``packing.csv`` inside it (the other
        file is taken from the same folder, with the same stem).
    check : bool, optional
        Also refuse a pack that breaks the invariants of a deposited pack: a disk outside
        ``[0, width)``, a disk reaching below the floor, or two disks overlapping by more
        than ``overlap_tol``. A command that consumes a pack passes ``check=True``. (Off
        by default so that any table of disks can be read back exactly.)
    overlap_tol : float, optional
        With ``check``, the largest overlap of two disks (and of a disk with the floor),
        relative to the smaller radius, that is accepted; porepack's own packs stay below
        1e-9.

    Returns
    -------
    Packing
        ``x``, ``y``, ``r`` exactly as deposited; ``width``, ``height``, ``boundary``,
        ``seed``, ``stop`` and the PSD (via `porepack.psd.psd_from_dict`, None for a given
        stream) from the JSON. The supports of disks are not stored in the CSV, so every
        row of ``support`` is ``(NONE, NONE)``; a pack of spheres comes back with ``z``
        and its three support columns. ``events`` is None.

    Raises
    ------
    InputError
        If a file is missing, the JSON is malformed or lacks a key (the message names the
        key), the CSV has the wrong header, a malformed or truncated row, NaN or inf (the
        message names the file and line), or its row count differs from the JSON's
        ``n_disks``, or it does not match the JSON's ``csv_sha256`` (when recorded); if
        ``width`` or ``height`` is not positive; with ``check``, if a disk
        lies outside ``[0, width)``, reaches below the floor or two disks overlap by more
        than ``overlap_tol`` (the message names them and their lines). For spheres also
        if a support code is not an earlier sphere, ``-1`` or ``-3``; with ``check``, if a
        sphere lies outside the box, two spheres overlap (minimum images in x and y) or a
        recorded support does not touch.

    Examples
    --------
    >>> import tempfile
    >>> import numpy as np
    >>> from porepack.packing import FLOOR, NONE, Packing
    >>> one = np.ones(1)
    >>> pack = Packing(x=one, y=one, z=one, r=one, support=[[FLOOR, NONE, NONE]],
    ...                width=8.0, height=4.0)
    >>> folder = tempfile.mkdtemp()
    >>> _ = write_packing_csv(f"{folder}/packing.csv", pack)
    >>> write_json(f"{folder}/packing.json", packing_metadata(
    ...     pack, window=(0.0, 2.0), porosity=0.9, seconds=0.0))
    >>> back = read_packing(folder, check=True)
    >>> back.dim, back.z.tolist(), back.support.tolist()
    (3, [1.0], [[-1, -3, -3]])
    """
    json_path, csv_path = _packing_paths(path)
    meta = read_json(json_path, what="packing metadata")
    check_pack_record(meta, where=str(json_path))
    n_disks = meta["n_disks"]
    domain = Domain.case(record_dim(meta, where=str(json_path)))
    dim, layout = domain.dim, _TABLES[domain.kind]
    _, table = read_numeric_table(csv_path, what="packing table", headers=(layout.header,))
    n = table.shape[0]
    if n != n_disks:
        raise InputError(
            f"{csv_path} has {n} {domain.grains} but {json_path.name} says n_disks = "
            f"{n_disks}; the files are truncated or do not belong together"
        )
    radius = table[:, dim]
    if n and not np.all(radius > 0):
        row = int(np.argmax(~(radius > 0)))
        raise InputError(f"{csv_path}:{row + 2}: radius {float(radius[row])!r} is not positive")
    if layout.supports:
        support = _supports(table[:, dim + 1 :], csv_path, domain.grain)
    else:
        support = np.full((n, dim), NONE, dtype=np.int64)
    coordinates = dict(zip(domain.axes, table[:, :dim].T, strict=True))
    packing = packing_from_record(
        meta, r=radius, support=support, where=str(json_path), **coordinates
    )
    digest = meta.get("csv_sha256")
    if digest is not None:
        if not isinstance(digest, str):
            raise InputError(f"{json_path}: 'csv_sha256' must be a string (got {digest!r})")
        if hashlib.sha256(csv_path.read_bytes()).hexdigest() != digest:
            raise InputError(
                f"{csv_path} does not match the checksum 'csv_sha256' in {json_path.name}; "
                "it is truncated, edited or from another run"
            )
    if check:
        _check_grains(packing, csv_path, overlap_tol)
    return packing


def read_stream_csv(path: PathLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read a particle sequence to deposit (``porepack simulate --stream FILE``).

    The file has the header ``x,r`` or ``x,r,tie`` and one disk a row, in the order of
    deposition. ``tie`` is the roll direction, ``+1`` or ``-1``, used when a disk lands
    exactly on top of another; without the column every tie is ``+1``.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.

    Returns
    -------
    x, r : numpy.ndarray
        Float arrays of drop positions and radii.
    tie : numpy.ndarray
        Integer array of ``+1``/``-1``.

    Raises
    ------
    InputError
        For a missing or empty file, a wrong header, a ragged or non-numeric row, NaN or
        inf, ``r <= 0`` or a tie other than ``+1``/``-1``; the message names file and line.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "s.csv"
    >>> _ = p.write_text("x,r,tie\\n1.5,1,-1\\n4,0.5,1\\n")
    >>> x, r, tie = read_stream_csv(p)
    >>> x.tolist(), r.tolist(), tie.tolist()
    ([1.5, 4.0], [1.0, 0.5], [-1, 1])
    """
    p = Path(path)
    header, table = read_numeric_table(p, what="stream file", headers=_STREAM_HEADERS)
    ncol = table.shape[1]
    if table.shape[0] == 0:
        raise InputError(f"{p} has a header but no disks; add rows '{header}' below it")
    x = np.ascontiguousarray(table[:, 0])
    r = np.ascontiguousarray(table[:, 1])
    bad_r = ~(r > 0)
    if bad_r.any():
        row = int(np.argmax(bad_r))
        raise InputError(f"{p}:{row + 2}: radius r = {float(r[row])!r} must be > 0")
    if ncol == 3:
        t = table[:, 2]
        bad_t = (t != 1.0) & (t != -1.0)
        if bad_t.any():
            row = int(np.argmax(bad_t))
            raise InputError(f"{p}:{row + 2}: tie = {float(t[row])!r} must be +1 or -1")
        tie = t.astype(np.int64)
    else:
        tie = np.ones(x.shape[0], dtype=np.int64)
    return x, r, tie


def read_sphere_stream_csv(
    path: PathLike,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Read a sequence of spheres to deposit (``porepack simulate --dim 3 --stream FILE``).

    The file has the header ``x,y,r`` or ``x,y,r,tie`` (`SPHERE_STREAM_HEADERS`) and one
    sphere a row, in the order of deposition. ``tie`` is the tie-break direction in
    radians, in ``[0, 2 pi)``: the way down of a sphere that lands exactly on top of
    another (the ``theta`` of a sphere stream). Without the column every direction is 0
    (the +x direction).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.

    Returns
    -------
    x, y, r, theta : numpy.ndarray
        Float arrays of drop points, radii and tie-break directions.

    Raises
    ------
    InputError
        For a missing or empty file, a wrong header, a ragged or non-numeric row, NaN or
        inf, ``r <= 0`` or a tie outside ``[0, 2 pi)``; the message names file and line.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "s.csv"
    >>> _ = p.write_text("x,y,r,tie\\n1.5,2,1,3.0\\n4,0.5,0.5,0\\n")
    >>> x, y, r, theta = read_sphere_stream_csv(p)
    >>> x.tolist(), y.tolist(), r.tolist(), theta.tolist()
    ([1.5, 4.0], [2.0, 0.5], [1.0, 0.5], [3.0, 0.0])
    """
    p = Path(path)
    header, table = read_numeric_table(p, what="stream file", headers=SPHERE_STREAM_HEADERS)
    if table.shape[0] == 0:
        raise InputError(f"{p} has a header but no spheres; add rows '{header}' below it")
    x, y, r = (np.ascontiguousarray(table[:, k]) for k in range(3))
    bad_r = ~(r > 0)
    if bad_r.any():
        row = int(np.argmax(bad_r))
        raise InputError(f"{p}:{row + 2}: radius r = {float(r[row])!r} must be > 0")
    if table.shape[1] == 4:
        theta = np.ascontiguousarray(table[:, 3])
        bad_t = (theta < 0.0) | (theta >= 2.0 * np.pi)
        if bad_t.any():
            row = int(np.argmax(bad_t))
            raise InputError(
                f"{p}:{row + 2}: tie = {float(theta[row])!r} must be a direction in radians "
                "in [0, 2 pi); add 2 pi to a negative angle"
            )
    else:
        theta = np.zeros(x.shape[0])
    return x, y, r, theta
