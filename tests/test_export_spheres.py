"""Exports of sphere packs: npz and VTK round trips, the 3D voxel image and its sidecar."""

from __future__ import annotations

import json

import numpy as np
import pytest
from lattices import simple_cubic

import porepack
import porepack.io.packfiles as packfiles
from porepack.cli.app import main
from porepack.errors import InputError
from porepack.io.export import (
    export_image,
    export_npz,
    export_vtk,
    read_image,
    read_npz,
    read_vtk,
    sidecar_path,
)
from porepack.measure import porosity
from porepack.measure.voxels import voxelize
from porepack.packing import Packing


@pytest.fixture(scope="module")
def pack() -> Packing:
    # a deposited pack of spheres (the lead's kernel), with a PSD, a seed and events
    return porepack.simulate(mu=1.0, sigma=0.2, width=12.0, height=14.0, seed=5, dim=3)


def _same_pack(a: Packing, b: Packing) -> None:
    assert a.dim == b.dim == 3
    for name in ("x", "y", "z", "r", "support"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert (a.width, a.height, a.boundary, a.seed, a.stop) == (
        b.width, b.height, b.boundary, b.seed, b.stop,
    )  # fmt: skip
    assert a.psd == b.psd


def test_npz_round_trip(pack, tmp_path):
    q = read_npz(export_npz(pack, tmp_path / "p.npz"))
    _same_pack(q, pack)
    np.testing.assert_array_equal(q.events, pack.events)
    assert porosity(q, (2.0, 8.0)) == porosity(pack, (2.0, 8.0))
    with np.load(tmp_path / "p.npz") as npz:
        meta = json.loads(str(npz["meta"]))
    assert meta["dim"] == 3 and meta["domain"] == {"kind": "box", "width": 12.0,
                                                    "boundary": "periodic"}  # fmt: skip


def test_npz_without_heights_is_refused(pack, tmp_path):
    target = export_npz(pack, tmp_path / "p.npz")
    with np.load(target) as npz:
        arrays = {k: npz[k] for k in npz.files if k != "z"}
    np.savez(tmp_path / "cut.npz", **arrays)
    with pytest.raises(
        InputError, match=r"describes spheres \(dim 3\) but the data has no heights"
    ):
        read_npz(tmp_path / "cut.npz")


@pytest.mark.parametrize("suffix", [".vtu", ".vtk"])
def test_vtk_round_trip(pack, tmp_path, suffix):
    meshio = pytest.importorskip("meshio")
    target = export_vtk(pack, tmp_path / f"p{suffix}")
    _same_pack(read_vtk(target), pack)
    mesh = meshio.read(target)
    # the points are the centres, a radius array scales the sphere glyphs in ParaView
    np.testing.assert_array_equal(mesh.points[:, 2], pack.z)
    np.testing.assert_array_equal(mesh.point_data["radius"], pack.r)
    np.testing.assert_array_equal(mesh.point_data["support_c"], pack.support[:, 2])


@pytest.mark.parametrize("suffix", [".npy", ".tif"])
def test_voxel_image_round_trip_and_sidecar(pack, tmp_path, suffix):
    if suffix == ".tif":
        pytest.importorskip("tifffile")
    target = tmp_path / f"p{suffix}"
    voxels = export_image(pack, target, resolution=3, window="full")
    image, meta = read_image(target)
    assert image.shape == voxels.image.shape and image.ndim == 3
    assert (image == voxels.image).all()
    rec = meta["image"]
    assert rec["voxel_size"] == voxels.voxel_size and rec["window"] == list(voxels.window)
    assert rec["porosity_exact"] == porosity(pack, voxels.window)
    assert rec["porosity_image"] == float(image.mean())
    assert rec["porosity_difference"] == rec["porosity_image"] - rec["porosity_exact"]
    assert abs(rec["porosity_difference"]) <= rec["error_bound"]
    assert meta["dim"] == 3 and meta["n_disks"] == pack.n


def test_voxel_image_error_is_small_and_shrinks(pack, tmp_path):
    diffs = [abs(export_image(pack, tmp_path / f"v{res}.npy", resolution=res,
                              window=(2.0, 8.0)).record()["porosity_difference"])
             for res in (1, 8)]  # fmt: skip
    # a deposited pack (no lattice resonance): 8 voxels per radius is within 1e-3
    assert diffs[1] < diffs[0] and diffs[1] < 1e-3


def test_image_options(pack, tmp_path):
    with pytest.raises(InputError, match=r"a \.png holds one slice; use \.npy or \.tif"):
        export_image(pack, tmp_path / "p.png")
    disks = porepack.simulate(mu=1.0, sigma=0.0, width=10.0, height=6.0, seed=1)
    with pytest.raises(InputError, match="voxel_size applies to packs of spheres"):
        export_image(disks, tmp_path / "d.npy", voxel_size=0.2)
    v = export_image(pack, tmp_path / "h.npy", voxel_size=0.25, window="full")
    assert v.voxel_size == 0.25 and v.image.shape[:2] == (48, 48)


# --------------------------------------------------------------------------------- CLI


@pytest.fixture(scope="module")
def sphere_dir(pack, tmp_path_factory):
    """The folder `porepack simulate --dim 3` writes for the same pack as `pack`."""
    folder = tmp_path_factory.mktemp("spheres") / "run"
    argv = ["simulate", "--dim", "3", "--mu", "1", "--sigma", "0.2", "--width", "12",
            "--height", "14", "--seed", "5", "--out", str(folder), "--no-plot", "-q"]  # fmt: skip
    assert main(argv) == 0
    _same_pack(packfiles.read_packing(folder), pack)
    return folder


def test_export_command_for_spheres(sphere_dir, pack, tmp_path, capsys):
    out = tmp_path / "v.npy"
    assert main(["export", str(sphere_dir), "--to", "image", "--voxel-size", "0.5",
                 "--window", "full", "--out", str(out)]) == 0  # fmt: skip
    line = capsys.readouterr().out
    assert "24 x 24 x" in line and "voxels" in line and "difference" in line
    image, meta = read_image(out)
    assert image.shape[:2] == (24, 24) and meta["image"]["voxel_size"] == 0.5
    assert main(["export", str(sphere_dir), "--to", "npz", "--out", str(tmp_path / "p.npz")]) == 0
    assert f"{pack.n} spheres" in capsys.readouterr().out
    _same_pack(read_npz(tmp_path / "p.npz"), pack)
    pytest.importorskip("meshio")
    assert main(["export", str(sphere_dir), "--to", "vtk", "--out", str(tmp_path / "p.vtu")]) == 0
    _same_pack(read_vtk(tmp_path / "p.vtu"), pack)
    assert sidecar_path(tmp_path / "p.vtu").is_file()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--to", "image", "--out", "{tmp}/a.png"], "a .png cannot hold"),
        (["--to", "image", "--out", "{tmp}/a.npy", "--resolution", "3", "--voxel-size", "1"],
         "give --resolution or --voxel-size, not both"),
        (["--to", "npz", "--out", "{tmp}/a.npz", "--voxel-size", "1"],
         "--voxel-size only apply to --to image"),
        (["--to", "image", "--out", "{tmp}/a.npy", "--voxel-size", "-1"], "must be > 0"),
        (["--to", "image", "--out", "{tmp}/a.npy", "--window", "5,1"], "needs Y0 < Y1"),
    ],
)  # fmt: skip
def test_export_command_errors_for_spheres(sphere_dir, tmp_path, capsys, args, message):
    argv = ["export", str(sphere_dir), *(a.replace("{tmp}", str(tmp_path)) for a in args)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_voxel_size_is_refused_for_disks(tmp_path, capsys, monkeypatch):
    disks = porepack.simulate(mu=1.0, sigma=0.0, width=10.0, height=6.0, seed=1)
    monkeypatch.setattr(packfiles, "read_packing", lambda path: disks)
    argv = ["export", str(tmp_path), "--to", "image", "--voxel-size", "0.5",
            "--out", str(tmp_path / "a.npy")]  # fmt: skip
    assert main(argv) == 2
    assert "--voxel-size applies to packs of spheres" in capsys.readouterr().err


def test_voxelize_matches_the_exported_image(tmp_path):
    p = simple_cubic(per_side=3, layers=3)
    v = export_image(p, tmp_path / "sc.npy", resolution=4, window="full")
    assert (
        read_image(tmp_path / "sc.npy")[0] == voxelize(p, resolution=4, window="full").image
    ).all()
    assert v.record()["periodic_y"] is True
