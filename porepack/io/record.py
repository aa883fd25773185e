"""The pack record: the JSON description of a pack without its disks, and its reader.

Every file that stores a pack carries this record: ``packing.json`` (format
``porepack.packing``, with the measurement on top) and the sidecar and ``.npz`` records
of the exports (format ``porepack.export``). `pack_record` writes it, `check_pack_record`
validates one read back (every message names the file and the key), and
`packing_from_record` rebuilds the `Packing` from it and the disk arrays.

A pack of spheres adds two keys to the record, ``dim`` (3) and ``domain`` (the box's
record, `porepack.domain.Domain.to_dict`); a record without them is a pack of disks, so
the records of 2D packs are unchanged (`porepack.domain.Domain.named_in_records`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from porepack.domain import DOMAINS, Domain
from porepack.errors import InputError
from porepack.packing import Packing
from porepack.psd import PSD, psd_from_dict

__all__ = [
    "RECORD_KEYS",
    "check_pack_record",
    "library_versions",
    "pack_record",
    "packing_from_record",
    "porepack_version",
    "record_dim",
]

#: Keys every pack record has besides its format: what `packing_from_record` needs.
RECORD_KEYS = ("width", "height", "boundary", "seed", "stop", "n_disks", "psd")


def porepack_version() -> str:
    """The installed porepack version, ``"0+unknown"`` when it cannot be determined."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("porepack")
    except PackageNotFoundError:  # a source tree that is not installed
        return "0+unknown"


def library_versions() -> dict[str, str]:
    """Versions of the libraries a pack's numbers depend on: numpy, scipy and numba.

    Read from the installed distributions, without importing them.
    """
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for name in ("numpy", "scipy", "numba"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "not installed"
    return out


def pack_record(packing: Packing, *, format: str, format_version: int) -> dict[str, Any]:
    """The JSON-serialisable record of a pack, without its disks.

    Keys ``format``, ``format_version``, ``porepack_version``, ``width``, ``height``,
    ``boundary``, ``seed``, ``stop``, ``n_disks`` and ``psd`` (the PSD's ``to_dict()`` or
    None); a pack of spheres adds ``dim`` (3) and ``domain`` (the box's record), and
    ``n_disks`` counts its spheres.
    """
    record: dict[str, Any] = {
        "format": format,
        "format_version": format_version,
        "porepack_version": porepack_version(),
        "width": float(packing.width),
        "height": float(packing.height),
        "boundary": str(packing.boundary),
        "seed": None if packing.seed is None else int(packing.seed),
        "stop": str(packing.stop),
        "n_disks": int(packing.n),
        "psd": None if packing.psd is None else packing.psd.to_dict(),
    }
    domain = packing.domain
    if domain.named_in_records:
        record["dim"] = domain.dim
        record["domain"] = domain.to_dict()
    return record


def record_dim(record: Mapping[str, Any], *, where: str) -> int:
    """The dimension of the pack a record describes: its ``dim``, 2 without one.

    A domain whose records name it (the box) must be named by ``domain``, of its kind and
    with the record's width; a named domain must be of the record's dimension.

    Raises
    ------
    InputError
        If ``dim`` is neither 2 nor 3, or ``dim`` and ``domain`` disagree (a box is 3D).
    """
    dim = record.get("dim", 2)
    if isinstance(dim, bool) or dim not in tuple(c.dim for c in DOMAINS.values()):
        dims = " or ".join(f"{c.dim} ({c.grains})" for c in DOMAINS.values())
        raise InputError(f"{where}: 'dim' must be {dims}, got {dim!r}")
    case = Domain.case(dim)
    named = record.get("domain")
    kind = named.get("kind") if isinstance(named, Mapping) else None
    if not (isinstance(kind, str) and kind in DOMAINS):
        kind = None
    if kind is None and (named is not None or case.named_in_records):
        raise InputError(
            f"{where}: a pack of {case.grains} needs 'domain' {{'kind': {case.kind!r}, ...}} "
            f"beside 'dim': {dim} (got dim {dim!r}, domain {named!r}); the file is incomplete"
        )
    if kind is None or not isinstance(named, Mapping):
        return int(dim)
    other = DOMAINS[kind]
    if other is not case:
        raise InputError(
            f"{where}: 'domain' is a {kind} but 'dim' is {dim!r}; a {kind} is {other.dim}D"
        )
    try:
        domain = other.from_dict(named)
    except InputError as exc:
        raise InputError(f"{where}: bad 'domain': {exc}") from None
    if domain.width != record.get("width"):
        raise InputError(
            f"{where}: 'domain' has width {domain.width!r} but 'width' is "
            f"{record.get('width')!r}; the record was edited"
        )
    return int(dim)


def _number(record: Mapping[str, Any], key: str, where: str) -> float:
    value = record[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(f"{where}: {key!r} must be a finite number (got {value!r})")
    if value <= 0:
        raise InputError(f"{where}: {key!r} must be positive (got {float(value)!r})")
    return float(value)


def check_pack_record(
    record: Any, *, where: str, format: str | None = None
) -> tuple[float, float, int | None, PSD | None]:
    """Validate a pack record read from a file; return ``(width, height, seed, psd)``.

    Raises
    ------
    InputError
        If the record is not an object, is not of ``format`` (when given), lacks a key, or
        a value has the wrong type: width or height not a positive finite number, seed not
        an integer or null, n_disks not a count, boundary or stop not a string, or a bad
        PSD record. The message starts with ``where``.
    """
    if not isinstance(record, dict):
        raise InputError(f"{where}: expected a JSON object, got {type(record).__name__}")
    if format is not None and record.get("format") != format:
        raise InputError(f"{where}: not a porepack export record (no format {format!r})")
    for key in RECORD_KEYS:
        if key not in record:
            raise InputError(f"{where}: missing key {key!r}; the file is incomplete")
    width = _number(record, "width", where)
    height = _number(record, "height", where)
    seed = record["seed"]
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
        raise InputError(f"{where}: 'seed' must be an integer or null (got {seed!r})")
    n_disks = record["n_disks"]
    if isinstance(n_disks, bool) or not isinstance(n_disks, int) or n_disks < 0:
        raise InputError(f"{where}: 'n_disks' must be a count >= 0 (got {n_disks!r})")
    for key in ("boundary", "stop"):
        if not isinstance(record[key], str):
            raise InputError(f"{where}: {key!r} must be a string (got {record[key]!r})")
    psd = None
    if record["psd"] is not None:
        if not isinstance(record["psd"], dict):
            raise InputError(f"{where}: 'psd' must be an object or null")
        try:
            psd = psd_from_dict(record["psd"])
        except InputError as exc:
            raise InputError(f"{where}: bad 'psd': {exc}") from None
        except (KeyError, TypeError, ValueError) as exc:
            raise InputError(f"{where}: bad 'psd' record ({exc!r})") from None
    return width, height, seed, psd


def packing_from_record(
    record: Any,
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    support: np.ndarray,
    events: np.ndarray | None = None,
    *,
    where: str = "record",
    format: str | None = None,
    z: np.ndarray | None = None,
) -> Packing:
    """Rebuild a `Packing` from its record (`pack_record`) and the disk arrays.

    ``z`` holds the heights of a pack of spheres (the record says ``dim`` 3); ``support``
    then has three columns.

    Raises
    ------
    InputError
        If `check_pack_record` refuses the record, or the record's ``n_disks``, its
        dimension or its values do not match the arrays; the message starts with ``where``.
    """
    width, height, seed, psd = check_pack_record(record, where=where, format=format)
    dim = record_dim(record, where=where)
    case = Domain.case(dim)
    given = tuple(name for name, c in zip("xyz", (x, y, z), strict=True) if c is not None)
    if given != case.axes:
        # the third coordinate is the height z of a sphere; disks have none
        heights = "heights z" if "z" in given else "no heights z"
        raise InputError(
            f"{where}: the record describes {case.grains} (dim {dim}) but the "
            f"data has {heights}; the files do not belong together"
        )
    if record["n_disks"] != x.shape[0]:
        raise InputError(
            f"{where}: says n_disks = {record['n_disks']!r} but the data holds {x.shape[0]} "
            f"{case.grains}; the files do not belong together"
        )
    try:
        return Packing(
            x=x,
            y=y,
            r=r,
            support=support,
            width=width,
            height=height,
            boundary=record["boundary"],
            psd=psd,
            seed=seed,
            # packs written before the rename of the limit say "max_disks"
            stop="max_grains" if record["stop"] == "max_disks" else record["stop"],
            events=events,
            z=z,
        )
    except (InputError, TypeError, ValueError) as exc:
        raise InputError(f"{where}: {exc}") from None
