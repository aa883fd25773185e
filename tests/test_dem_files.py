"""Rule packs as DEM starting beds: the LAMMPS data file read back by LAMMPS itself, and the
Yade text file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from porepack.cli import app as cli
from porepack.domain import Box, Strip
from porepack.engines.dem.loader import load_lammps
from porepack.engines.native.engine import NativeEngine
from porepack.errors import InputError
from porepack.io.dem_files import write_lammps_data, write_yade_text
from porepack.io.packfiles import read_packing
from porepack.packing import Packing
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream


def _pack(dim: int) -> Packing:
    domain = Box(12.0) if dim == 3 else Strip(12.0)
    stream = ParticleStream(2, WeightedNormalPSD(1.0, 0.2, weight_exponent=dim), domain)
    return NativeEngine().replay(stream, height=3.0).packing


def _read_back(path: Path, dim: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[float]]:
    lammps = load_lammps()
    lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        lmp.commands_list(
            [
                "units lj",
                f"dimension {dim}",
                "atom_style sphere",
                f"boundary p {'f p' if dim == 2 else 'p f'}",
                "atom_modify map array",
                f"read_data {path}",
            ]
        )
        n = int(lmp.get_natoms())
        rows = [int(lmp.map_atom(i + 1)) for i in range(n)]
        x = np.asarray(lmp.numpy.extract_atom("x"))[rows, :dim].copy()
        r = np.asarray(lmp.numpy.extract_atom("radius"))[rows].copy()
        m = np.asarray(lmp.numpy.extract_atom("rmass"))[rows].copy()
        lo, hi, *_ = lmp.extract_box()
        return x, r, m, [hi[k] - lo[k] for k in range(3)]
    finally:
        lmp.close()


@pytest.mark.parametrize("dim", [2, 3])
def test_lammps_reads_the_data_file_back(tmp_path: Path, dim: int) -> None:
    try:
        load_lammps()
    except InputError as exc:
        pytest.skip(f"LAMMPS is not installed: {exc}")
    pack = _pack(dim)
    path = write_lammps_data(pack, tmp_path / "bed.data", density=2.5)
    x, r, m, sides = _read_back(path, dim)
    assert x.shape == (pack.n, dim)
    assert np.array_equal(x, pack.centres)  # repr round trip: bit for bit
    assert np.array_equal(r, pack.r)
    assert sides[0] == pack.width
    if dim == 3:
        assert sides[1] == pack.width
        assert m == pytest.approx(2.5 * 4.0 / 3.0 * np.pi * pack.r**3, rel=1e-12)
    assert sides[dim - 1] >= float((pack.heights + pack.r).max())


def test_yade_text_is_x_y_z_r_per_line(tmp_path: Path) -> None:
    pack = _pack(3)
    path = write_yade_text(pack, tmp_path / "bed.txt")
    data = np.loadtxt(path, comments="#")
    assert data.shape == (pack.n, 4)
    assert np.array_equal(data[:, :3], pack.centres)
    assert np.array_equal(data[:, 3], pack.r)


def test_disks_go_to_yade_in_the_plane_z_0(tmp_path: Path) -> None:
    pack = _pack(2)
    data = np.loadtxt(write_yade_text(pack, tmp_path / "bed.txt"), comments="#")
    assert np.array_equal(data[:, :2], pack.centres) and (data[:, 2] == 0).all()


def test_bad_density_is_refused(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="density"):
        write_lammps_data(_pack(2), tmp_path / "bed.data", density=-1.0)


@pytest.mark.parametrize("dim", [2, 3])
def test_export_command_writes_beds_lammps_reads_back(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], dim: int
) -> None:
    try:
        load_lammps()
    except InputError as exc:
        pytest.skip(f"LAMMPS is not installed: {exc}")
    folder = tmp_path / "pack"
    argv = ["simulate", "--dim", str(dim), "--mu", "1", "--sigma", "0.2", "--width", "12"]
    argv += ["--height", "3", "--seed", "2", "--no-plot", "-q", "--out", str(folder)]
    assert cli.main(argv) == 0
    pack = read_packing(folder)
    data, text = tmp_path / "bed.data", tmp_path / "bed.txt"
    assert cli.main(["export", str(folder), "--to", "lammps", "--out", str(data)]) == 0
    assert cli.main(["export", str(folder), "--to", "yade", "--out", str(text)]) == 0
    grains = "disks" if dim == 2 else "spheres"
    out = capsys.readouterr().out.splitlines()
    assert out[-2:] == [
        f"{pack.n} {grains} ({dim}D, periodic side 12) -> {target}" for target in (data, text)
    ]
    x, r, _, sides = _read_back(data, dim)
    assert np.array_equal(x, pack.centres) and np.array_equal(r, pack.r)
    assert sides[0] == pack.width
    beds = np.loadtxt(text, comments="#")
    assert np.array_equal(beds[:, :dim], pack.centres) and np.array_equal(beds[:, 3], pack.r)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bed.data", "bed.txt", "pack"]
