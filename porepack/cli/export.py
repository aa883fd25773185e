"""``porepack export``: a simulated pack to an image (PoreSpy), VTK (ParaView), ``.npz``, or
a starting bed for a DEM code (a LAMMPS data file, a Yade text file).

``add_export(subparsers)`` declares the command and ``cmd_export(args)`` runs it;
`porepack.cli.app` registers it. Bad input raises `InputError` (exit code 2 from the CLI).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

import porepack.cli.common as common
from porepack.errors import InputError

if TYPE_CHECKING:
    from porepack.packing import Packing

__all__ = ["KINDS", "add_export", "cmd_export", "export_window"]

#: ``--to`` choices and the file extensions each writes.
KINDS: dict[str, tuple[str, ...]] = {
    "image": (".npy", ".tif", ".tiff", ".png"),
    "vtk": (".vtu", ".vtk"),
    "npz": (".npz",),
    "lammps": (".data", ".lmp"),
    "yade": (".txt",),
}
#: The kinds that write a FILE.json beside --out.
_WITH_SIDECAR = ("image", "vtk")
_DEFAULT_RESOLUTION = 10.0


def export_window(text: str) -> str | tuple[float, float]:
    """Option type of ``--window``: ``bulk``, ``full`` or ``Y0,Y1``."""
    if text in ("bulk", "full"):
        return text
    from porepack.cli.common import window_type

    try:
        return window_type(text)
    except argparse.ArgumentTypeError as exc:
        raise argparse.ArgumentTypeError(f"expected bulk, full or Y0,Y1: {exc}") from None


def add_export(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack export``."""

    p = subparsers.add_parser(
        "export",
        help="write a pack as an image for PoreSpy, VTK for ParaView, .npz, or a DEM bed "
        "(LAMMPS, Yade)",
        description=(
            "Read the pack in PACK_DIR (the folder 'porepack simulate --out' writes) and "
            "write it to --out. --to image rasterises a band of the pack into a boolean "
            "image, True = pore (PoreSpy's convention), periodic in x, as .npy, .tif or "
            ".png, with FILE.json beside it (pixel size, band, exact and image porosity); "
            "a pack of spheres gives a 3D voxel image, axes (x, y, z), periodic in x and "
            "y, as .npy or .tif. --to vtk writes one point per disk or sphere with a "
            "radius array (.vtu or .vtk) and FILE.json with the strip or box; --to npz "
            "writes everything in one .npz. --to lammps writes a LAMMPS data file "
            "(atom_style sphere: id type diameter density x y z; box periodic over [0, L) "
            "horizontally; disks in the plane z = 0, read after 'dimension 2') that "
            "read_data reads, as .data or .lmp; --to yade one 'x y z r' line per grain, "
            "the text Yade's ymport.text reads, as .txt. Lengths are the pack's units."
        ),
    )
    p.add_argument("pack", type=Path, metavar="PACK_DIR", help="a 'porepack simulate' folder")
    p.add_argument("--to", choices=tuple(KINDS), required=True, help="what to write")
    p.add_argument(
        "--out",
        type=Path,
        required=True,
        metavar="FILE",
        help="output file; its extension picks the format (image: .npy .tif .png; "
        "vtk: .vtu .vtk; npz: .npz; lammps: .data .lmp; yade: .txt)",
    )
    image = p.add_argument_group("image (--to image only)")
    image.add_argument(
        "--resolution",
        type=common.positive_float,
        metavar="PX",
        help=f"pixels (voxels) per mean grain radius (default {_DEFAULT_RESOLUTION:g})",
    )
    image.add_argument(
        "--voxel-size",
        type=common.positive_float,
        metavar="H",
        help="spheres: the voxel side instead of --resolution (rounded to tile the box)",
    )
    image.add_argument(
        "--window",
        type=export_window,
        metavar="bulk|full|Y0,Y1",
        help="band to rasterise: the bulk window (default), the full pack, or Y0,Y1 "
        "(heights: z for spheres)",
    )
    p.add_argument(
        "--force", action="store_true", help="replace --out (and its FILE.json) if they exist"
    )
    common.add_common_options(p)
    p.set_defaults(func=cmd_export)


def _check_args(args: argparse.Namespace) -> None:
    allowed = KINDS[args.to]
    if args.out.suffix.lower() not in allowed:
        raise InputError(
            f"--out {args.out} does not end in {' or '.join(allowed)}, the extensions of "
            f"--to {args.to}; rename it"
        )
    if args.resolution is not None and args.voxel_size is not None:
        raise InputError("give --resolution or --voxel-size, not both")
    if args.to != "image":
        given = [
            f"--{name.replace('_', '-')}"
            for name in ("resolution", "voxel_size", "window")
            if getattr(args, name) is not None
        ]
        if given:
            raise InputError(
                f"{' and '.join(given)} only apply to --to image; drop them for --to {args.to}"
            )
    from porepack.io.export import sidecar_path

    targets = [args.out, sidecar_path(args.out)] if args.to in _WITH_SIDECAR else [args.out]
    for target in targets:
        if target.is_dir():
            raise InputError(f"--out {target} is a folder; give a file name")
        if target.exists() and not args.force:
            raise InputError(
                f"{target} exists; pass --force to replace it, or choose another --out"
            )
    if not args.out.parent.is_dir():
        raise InputError(
            f"the folder of --out, {args.out.parent}, does not exist; create it first"
        )


def _image_of_spheres(args: argparse.Namespace, packing: Packing) -> tuple[str, dict[str, Any]]:
    """Write the voxel image of a pack of spheres; return the summary line and record."""
    from porepack.io import export
    from porepack.measure.voxels import Voxels

    if args.out.suffix.lower() == ".png":
        raise InputError(
            f"--out {args.out}: a pack of spheres gives a 3D image, which a .png cannot "
            "hold; use .npy or .tif"
        )
    resolution = (
        _DEFAULT_RESOLUTION
        if args.resolution is None and args.voxel_size is None
        else args.resolution
    )
    voxels = export.export_image(
        packing,
        args.out,
        resolution=resolution,
        voxel_size=args.voxel_size,
        window="bulk" if args.window is None else args.window,
    )
    assert isinstance(voxels, Voxels)
    nx, ny, nz = voxels.image.shape
    z0, z1 = voxels.window
    phi = voxels.porosity()
    text = (
        f"image {nx} x {ny} x {nz} voxels (voxel {voxels.voxel_size:.4g}, "
        f"{voxels.resolution:.3g} per mean radius), window [{z0:.4g}, {z1:.4g}], "
        f"porosity {phi:.5f} (exact {voxels.exact_porosity:.5f}, "
        f"difference {phi - voxels.exact_porosity:+.1e})  -> {args.out}"
    )
    data = {
        "to": "image", "out": str(args.out), "shape": [nx, ny, nz],
        "voxel_size": voxels.voxel_size, "resolution": voxels.resolution,
        "window": [z0, z1], "porosity_image": phi,
        "porosity_exact": voxels.exact_porosity,
        "porosity_difference": phi - voxels.exact_porosity,
    }  # fmt: skip
    return text, data


def _image_of_disks(args: argparse.Namespace, packing: Packing) -> tuple[str, dict[str, Any]]:
    """Write the raster image of a pack of disks; return the summary line and record."""
    from porepack.io import export
    from porepack.measure.raster import Raster

    if args.voxel_size is not None:
        raise InputError("--voxel-size applies to packs of spheres; use --resolution for disks")
    resolution = _DEFAULT_RESOLUTION if args.resolution is None else args.resolution
    raster = export.export_image(
        packing,
        args.out,
        resolution=resolution,
        window="bulk" if args.window is None else args.window,
    )
    assert isinstance(raster, Raster)
    ny, nx = raster.image.shape
    y0, y1 = raster.window
    text = (
        f"image {ny} x {nx} pixels (pixel {raster.pixel_size:.4g}, "
        f"{raster.resolution:.3g} per mean radius), window [{y0:.4g}, {y1:.4g}], "
        f"porosity {raster.porosity():.5f} (exact {raster.exact_porosity:.5f}, "
        f"difference {raster.porosity() - raster.exact_porosity:+.1e})  -> {args.out}"
    )
    data = {
        "to": "image", "out": str(args.out), "shape": [ny, nx],
        "pixel_size": raster.pixel_size, "resolution": raster.resolution,
        "window": [y0, y1], "porosity_image": raster.porosity(),
        "porosity_exact": raster.exact_porosity,
    }  # fmt: skip
    return text, data


def _dem_bed(args: argparse.Namespace, packing: Packing) -> tuple[str, dict[str, Any]]:
    """Write the pack as a DEM starting bed (``--to lammps`` or ``yade``); return the
    summary line and record."""
    from porepack.io.dem_files import write_lammps_data, write_yade_text

    writer = write_lammps_data if args.to == "lammps" else write_yade_text
    writer(packing, args.out)
    grains = packing.domain.grains
    text = f"{packing.n} {grains} ({packing.dim}D, periodic side {packing.width:g}) -> {args.out}"
    return text, {"to": args.to, "out": str(args.out), grains: packing.n, "dim": packing.dim}


#: The image export by the dimension of the pack: a raster of disks, voxels of spheres.
_IMAGES = {2: _image_of_disks, 3: _image_of_spheres}


def cmd_export(args: argparse.Namespace) -> int:
    """Run ``porepack export``."""
    from porepack.io import export as export
    from porepack.io.export import sidecar_path
    from porepack.io.packfiles import read_packing

    _check_args(args)
    packing = read_packing(args.pack)
    grains = packing.domain.grains
    if args.to == "image":
        text, data = _IMAGES[packing.dim](args, packing)
    elif args.to == "vtk":
        export.export_vtk(packing, args.out)
        text = f"{packing.n} {grains} -> {args.out} (+ {sidecar_path(args.out).name})"
        data = {"to": "vtk", "out": str(args.out), grains: packing.n,
                "sidecar": str(sidecar_path(args.out))}  # fmt: skip
    elif args.to == "npz":
        export.export_npz(packing, args.out)
        text = f"{packing.n} {grains} -> {args.out}"
        data = {"to": "npz", "out": str(args.out), grains: packing.n}
    else:
        text, data = _dem_bed(args, packing)
    common.emit(args, text, data)
    return common.EXIT_OK
