"""Packs out to other tools: images for PoreSpy, VTK for ParaView, plain ``.npz``.

Images
------
The image is `porepack.measure.raster.rasterize`'s (True = pore, periodic in x on a
periodic strip, row 0 at the top of the band); this module writes it. For a pack of
spheres it is `porepack.measure.voxels.voxelize`'s 3D image (True = pore, axes (x, y, z),
periodic in x and y, ``k = 0`` at the bottom of the slab), written as ``.npy`` or a
multi-page ``.tif`` (one page per z layer); its sidecar states the voxel size, the slab,
the exact and the voxel porosity and their difference.

Files
-----
``.npy`` (numpy, bool), ``.tif``/``.tiff`` (tifffile, bool; the ``export`` extra) and
``.png`` (Pillow, 8-bit grey, pore = 255). Next to an image, :func:`export_image` writes
``<file>.json``: pixel size, band, array layout, the exact and the image porosity, the
error bound, and the pack's record.

VTK (``.vtu`` XML or ``.vtk`` legacy, written by meshio; the ``export`` extra): one vertex
per disk at ``(x, y, 0)`` (per sphere at ``(x, y, z)``) with the point arrays ``radius``,
``order`` (deposition index) and ``support_a``, ``support_b`` (and ``support_c`` for
spheres: what holds the grain, see :class:`porepack.Packing`). In
ParaView, apply *Glyph* with a *Sphere* (or 2D *Glyph Source* circle), *Scale Array*
``radius``, scale factor 2 (the glyph source has unit diameter). The strip's width,
height, boundary, seed and PSD go into ``<file>.json`` beside it, as meshio keeps no field
data in these formats; :func:`read_vtk` reads both back into the same pack.

``.npz`` (:func:`export_npz`): ``x``, ``y``, ``r``, ``support``, ``z`` for spheres,
optionally ``events``, and
``meta`` (the pack's record as a JSON string); self-contained, no pickles.
:func:`read_npz` gives back the same pack, bit for bit.

Examples
--------
>>> import porepack
>>> import pathlib, tempfile
>>> from porepack.io.export import export_npz, read_npz
>>> p = porepack.simulate(mu=1.0, sigma=0.2, width=40.0, height=20.0, seed=3)
>>> q = read_npz(export_npz(p, pathlib.Path(tempfile.mkdtemp()) / "pack.npz"))
>>> bool((q.x == p.x).all()), q.stop
(True, 'height')
"""

from __future__ import annotations

import io as _io
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, Final

import numpy as np

from porepack.domain import Box, Domain, Strip
from porepack.errors import InputError
from porepack.io.atomic import atomic_write_bytes, atomic_write_via
from porepack.io.jsonfiles import dumps, read_json, write_json
from porepack.io.record import check_pack_record, pack_record, packing_from_record, record_dim
from porepack.measure.raster import Raster, Window, rasterize
from porepack.measure.voxels import Voxels, voxelize
from porepack.packing import Packing

__all__ = [
    "EXPORT_FORMAT",
    "IMAGE_SUFFIXES",
    "NPZ_SUFFIXES",
    "VTK_SUFFIXES",
    "export_image",
    "export_npz",
    "export_vtk",
    "read_image",
    "read_npz",
    "read_vtk",
    "sidecar_path",
]

#: Value of the ``"format"`` key of the records written by this module.
EXPORT_FORMAT: Final[str] = "porepack.export"
_FORMAT_VERSION: Final[int] = 1
IMAGE_SUFFIXES: Final[tuple[str, ...]] = (".npy", ".tif", ".tiff", ".png")
VTK_SUFFIXES: Final[tuple[str, ...]] = (".vtu", ".vtk")
NPZ_SUFFIXES: Final[tuple[str, ...]] = (".npz",)
_EXTRA = "pip install 'porepack[export]'"
#: Point arrays of the supports in a VTK export: two for disks, three for spheres.
_SUPPORT_ARRAYS: Final[tuple[str, ...]] = ("support_a", "support_b", "support_c")


# ------------------------------------------------------------------------------- records


def _record(packing: Packing) -> dict[str, Any]:
    """The pack record of an export (a pack of spheres names its dimension and box)."""
    return pack_record(packing, format=EXPORT_FORMAT, format_version=_FORMAT_VERSION)


def sidecar_path(path: str | os.PathLike[str]) -> Path:
    """The ``<file>.json`` record written beside an exported image or VTK file.

    Examples
    --------
    >>> from porepack.io.export import sidecar_path
    >>> sidecar_path("runs/pack.tif").as_posix()
    'runs/pack.tif.json'
    """
    target = Path(path)
    return target.with_name(target.name + ".json")


def _read_sidecar(path: Path) -> Any:
    return read_json(
        path, what="record", missing="it is written beside the exported file, keep them together"
    )


def _suffix(path: Path, allowed: tuple[str, ...], what: str) -> str:
    suffix = path.suffix.lower()
    if suffix not in allowed:
        raise InputError(
            f"cannot write {what} to {path.name}: unknown extension; use one of "
            f"{', '.join(allowed)}"
        )
    return suffix


# ------------------------------------------------------------------------------- rasters


# ------------------------------------------------------------------------------ writing


def _image_bytes(image: np.ndarray, suffix: str) -> bytes:
    buffer = _io.BytesIO()
    if suffix == ".npy":
        np.save(buffer, np.ascontiguousarray(image, dtype=bool), allow_pickle=False)
    elif suffix in (".tif", ".tiff"):
        try:
            import tifffile
        except ImportError:
            raise InputError(f"writing .tif needs tifffile: {_EXTRA}, or export .npy") from None
        tifffile.imwrite(buffer, np.ascontiguousarray(image, dtype=bool))
    else:
        from PIL import Image  # Pillow comes with matplotlib

        Image.fromarray(np.where(image, 255, 0).astype(np.uint8), mode="L").save(
            buffer, format="PNG"
        )
    return buffer.getvalue()


def _pixels(
    packing: Packing,
    target: Path,
    resolution: float | None,
    window: Window,
    voxel_size: float | None,
) -> Raster:
    """The image of a pack of disks (`rasterize`, 10 pixels per mean radius by default)."""
    if voxel_size is not None:
        raise InputError(
            "voxel_size applies to packs of spheres; give a pack of disks a resolution"
        )
    return rasterize(packing, resolution=10.0 if resolution is None else resolution, window=window)


def _voxels(
    packing: Packing,
    target: Path,
    resolution: float | None,
    window: Window,
    voxel_size: float | None,
) -> Voxels:
    """The image of a pack of spheres (`voxelize`); a ``.png`` holds no 3D image."""
    if target.suffix.lower() == ".png":
        raise InputError(
            f"cannot write a 3D image to {target.name}: a .png holds one slice; use .npy or .tif"
        )
    return voxelize(packing, resolution=resolution, voxel_size=voxel_size, window=window)


#: How a pack in each kind of domain becomes an image.
_IMAGES: Final[dict[str, Callable[..., Raster | Voxels]]] = {
    Strip.kind: _pixels,
    Box.kind: _voxels,
}


def export_image(
    packing: Packing,
    path: str | os.PathLike[str],
    *,
    resolution: float | None = None,
    window: Window = "bulk",
    voxel_size: float | None = None,
) -> Raster | Voxels:
    """Rasterise a pack (`porepack.measure.raster.rasterize`, or for spheres
    `porepack.measure.voxels.voxelize`) and write the image and its ``<file>.json``.

    Parameters
    ----------
    packing : Packing
        The pack.
    path : str or os.PathLike
        ``.npy``, ``.tif``/``.tiff`` or ``.png`` (disks only); the folder must exist.
    resolution, window
        As for `porepack.measure.raster.rasterize` (default 10 per mean radius).
    voxel_size : float, optional
        Spheres only: the voxel side instead of ``resolution``
        (`porepack.measure.voxels.voxelize`).

    Returns
    -------
    Raster or Voxels
        The image written.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import porepack
    >>> from porepack.io.export import export_image, read_image
    >>> p = porepack.simulate(mu=1.0, sigma=0.2, width=40.0, height=40.0, seed=3)
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "pack.npy"
    >>> raster = export_image(p, target, resolution=4)
    >>> image, meta = read_image(target)
    >>> bool((image == raster.image).all()), meta["image"]["pixel_size"] == raster.pixel_size
    (True, True)
    """
    target = Path(path)
    suffix = _suffix(target, IMAGE_SUFFIXES, "an image")
    image = _IMAGES[packing.domain.kind](packing, target, resolution, window, voxel_size)
    data = _image_bytes(image.image, suffix)
    atomic_write_bytes(target, data)
    record = _record(packing)
    record.update(kind="image", file=target.name, image=image.record())
    write_json(sidecar_path(target), record)
    return image


def read_image(path: str | os.PathLike[str]) -> tuple[np.ndarray, dict[str, Any]]:
    """Read an image written by :func:`export_image`: the bool array (True = pore) and its
    ``.json`` record (``record["image"]`` has the pixel or voxel size, band and
    porosities); a 3D image comes back with axes (x, y, z)."""
    target = Path(path)
    suffix = _suffix(target, IMAGE_SUFFIXES, "an image")
    if not target.is_file():
        raise InputError(f"{target} does not exist; check the path")
    if suffix == ".npy":
        image = np.load(target, allow_pickle=False)
    elif suffix in (".tif", ".tiff"):
        try:
            import tifffile
        except ImportError:
            raise InputError(f"reading .tif needs tifffile: {_EXTRA}") from None
        image = tifffile.imread(target)
    else:
        from PIL import Image

        with Image.open(target) as im:
            image = np.asarray(im.convert("L")) > 127
    return np.asarray(image, dtype=bool), _read_sidecar(sidecar_path(target))


def export_vtk(packing: Packing, path: str | os.PathLike[str]) -> Path:
    """Write a pack for ParaView: ``.vtu`` or ``.vtk`` (meshio) and ``<file>.json``.

    One vertex per disk at ``(x, y, 0)`` (per sphere at ``(x, y, z)``), point arrays
    ``radius``, ``order``, ``support_a``, ``support_b`` (and ``support_c`` for spheres).
    Needs meshio (the ``export`` extra).

    Returns
    -------
    pathlib.Path
        The VTK file.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import porepack
    >>> from porepack.io.export import export_vtk, read_vtk
    >>> p = porepack.simulate(mu=1.0, sigma=0.2, width=40.0, height=20.0, seed=3)
    >>> target = export_vtk(p, pathlib.Path(tempfile.mkdtemp()) / "pack.vtu")
    >>> q = read_vtk(target)
    >>> bool((q.x == p.x).all() and (q.r == p.r).all()), q.psd == p.psd
    (True, True)
    """
    meshio = _meshio()
    target = Path(path)
    suffix = _suffix(target, VTK_SUFFIXES, "VTK")
    n = packing.n
    points = np.zeros((n, 3))  # VTK points are 3D: disks lie in the plane z = 0
    points[:, : packing.dim] = packing.centres
    point_data = {
        "radius": np.asarray(packing.r, dtype=np.float64),
        "order": np.arange(n, dtype=np.int32),
    }
    for k, name in enumerate(_SUPPORT_ARRAYS[: packing.dim]):
        point_data[name] = np.asarray(packing.support[:, k], dtype=np.int32)
    mesh = meshio.Mesh(
        points,
        [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
        point_data=point_data,
    )
    file_format = "vtu" if suffix == ".vtu" else "vtk"
    atomic_write_via(target, lambda tmp: meshio.write(tmp, mesh, file_format=file_format))
    record = _record(packing)
    record.update(kind="vtk", file=target.name)
    write_json(sidecar_path(target), record)
    return target


def _meshio() -> Any:
    try:
        import meshio
    except ImportError:
        raise InputError(f"VTK export needs meshio: {_EXTRA}, or export .npz") from None
    return meshio


def read_vtk(path: str | os.PathLike[str]) -> Packing:
    """Read a pack written by :func:`export_vtk` (the VTK file and its ``.json``)."""
    meshio = _meshio()
    target = Path(path)
    _suffix(target, VTK_SUFFIXES, "VTK")
    if not target.is_file():
        raise InputError(f"{target} does not exist; check the path")
    try:
        mesh = meshio.read(target)
    except Exception as exc:  # meshio raises its own ReadError and assorted others
        raise InputError(f"{target}: not a readable VTK file ({exc})") from None
    data = mesh.point_data
    where = str(sidecar_path(target))
    record = _read_sidecar(sidecar_path(target))
    check_pack_record(record, where=where, format=EXPORT_FORMAT)
    domain = Domain.case(record_dim(record, where=where))
    supports = _SUPPORT_ARRAYS[: domain.dim]
    missing = [k for k in ("radius", *supports) if k not in data]
    if missing:
        raise InputError(f"{target}: no point array {missing[0]!r}; not a porepack export")
    points = np.asarray(mesh.points, dtype=np.float64)
    order = np.argsort(np.asarray(data["order"]), kind="stable") if "order" in data else None
    if order is None:
        order = np.arange(points.shape[0])

    def column(a: Any) -> np.ndarray:
        return np.asarray(a)[order].astype(np.asarray(a).dtype.newbyteorder("="))

    support = np.column_stack([column(data[name]) for name in supports])
    coordinates = {a: np.ascontiguousarray(points[order, k]) for k, a in enumerate(domain.axes)}
    return packing_from_record(
        record,
        r=np.ascontiguousarray(column(data["radius"]), dtype=np.float64),
        support=support.astype(np.int32),
        where=where,
        format=EXPORT_FORMAT,
        **coordinates,
    )


def export_npz(packing: Packing, path: str | os.PathLike[str]) -> Path:
    """Write a pack to a self-contained ``.npz`` (no pickles): grains, supports, record.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> import porepack
    >>> from porepack.io.export import export_npz, read_npz
    >>> p = porepack.simulate(mu=1.0, sigma=0.2, width=40.0, height=20.0, seed=3)
    >>> q = read_npz(export_npz(p, pathlib.Path(tempfile.mkdtemp()) / "pack.npz"))
    >>> bool((q.y == p.y).all() and (q.support == p.support).all()), q.seed
    (True, 3)
    """
    target = Path(path)
    _suffix(target, NPZ_SUFFIXES, "npz")
    axes = packing.domain.axes
    # the plane's axes first and the height of spheres after the record, as ever written
    arrays: dict[str, np.ndarray] = {
        **{a: np.asarray(getattr(packing, a)) for a in axes[:2]},
        "r": np.asarray(packing.r),
        "support": np.asarray(packing.support),
        "meta": np.array(dumps(_record(packing), indent=None)),
        **{a: np.asarray(getattr(packing, a)) for a in axes[2:]},
    }
    if packing.events is not None:
        arrays["events"] = np.asarray(packing.events)
    buffer = _io.BytesIO()
    np.savez_compressed(buffer, **arrays)  # type: ignore[arg-type]
    atomic_write_bytes(target, buffer.getvalue())
    return target


def read_npz(path: str | os.PathLike[str]) -> Packing:
    """Read a pack written by :func:`export_npz`."""
    target = Path(path)
    _suffix(target, NPZ_SUFFIXES, "npz")
    if not target.is_file():
        raise InputError(f"{target} does not exist; check the path")
    try:
        with np.load(target, allow_pickle=False) as npz:
            arrays = {key: npz[key] for key in npz.files}
    except (OSError, ValueError) as exc:
        raise InputError(f"{target}: not a readable .npz file ({exc})") from None
    for key in ("x", "y", "r", "support", "meta"):
        if key not in arrays:
            raise InputError(f"{target}: no array {key!r}; not a porepack export")
    try:
        record = json.loads(str(arrays["meta"]))
    except json.JSONDecodeError as exc:
        raise InputError(f"{target}: the record is not valid JSON ({exc})") from None
    return packing_from_record(
        record,
        arrays["x"],
        arrays["y"],
        arrays["r"],
        arrays["support"],
        arrays.get("events"),
        where=str(target),
        format=EXPORT_FORMAT,
        z=arrays.get("z"),
    )
