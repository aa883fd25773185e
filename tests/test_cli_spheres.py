"""``porepack simulate --dim 3``: the real deposition of spheres from the command line."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path

import numpy as np
import pytest

import porepack
from porepack.cli import app as cli
from porepack.engines.native.deposition import deposit_sphere_sequence
from porepack.io import packfiles as pio
from porepack.measure import default_window, porosity
from porepack.packing import FLOOR, NONE

# a box of 8 mean diameters (mu = 1), 6 diameters high: fast, and deep enough for a window
BOX = ["--dim", "3", "--width", "16", "--height", "12"]
SIM3 = ["simulate", "--mu", "1", "--sigma", "0.1", *BOX, "--window", "4.8,9"]
PNG = b"\x89PNG\r\n\x1a\n"
PICTURES = ["packing-profile.png", "packing-section.png", "packing-top.png", "packing.png"]


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = cli.main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_simulate_dim_3_writes_the_pack_and_its_pictures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("pyvista")
    out = tmp_path / "run"
    code, stdout, _ = run([*SIM3, "--seed", "3", "--out", str(out)], capsys)
    assert code == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["packing.csv", "packing.json", *PICTURES]
    )
    for name in PICTURES:
        assert (out / name).read_bytes()[:8] == PNG, name
    meta = json.loads((out / "packing.json").read_text())
    expected = porepack.simulate(mu=1, sigma=0.1, width=16, height=12, seed=3, dim=3)
    back = pio.read_packing(out, check=True)
    assert back.dim == 3 and back.n == expected.n == meta["n_disks"]
    assert expected.z is not None and back.z is not None
    assert np.array_equal(back.z, expected.z) and np.array_equal(back.x, expected.x)
    assert np.array_equal(back.support, expected.support)  # the supports survive the file
    assert meta["dim"] == 3 and meta["domain"]["kind"] == "box"
    assert meta["psd"]["weight_exponent"] == 3
    assert meta["window"] == [4.8, 9.0] and meta["window_source"] == "given"
    assert meta["porosity"] == porosity(expected, (4.8, 9.0))
    assert 0.3 < meta["porosity"] < 0.55
    assert meta["files"] == ["packing.csv", "packing.json", *sorted(PICTURES, key=_order)]
    assert re.fullmatch(
        rf"spheres {expected.n}  porosity 0\.\d{{5}}  window \[4\.8, 9\]  stop height  "
        rf"time \d+\.\d\d s  -> {re.escape(str(out))}\n",
        stdout,
    ), stdout


def _order(name: str) -> int:
    return ["packing.png", "packing-section.png", "packing-top.png", "packing-profile.png"].index(
        name
    )


def test_the_same_seed_gives_the_same_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for name in ("a", "b"):
        assert cli.main([*SIM3, "--seed", "4", "--no-plot", "--out", str(tmp_path / name)]) == 0
    a, b = ((tmp_path / n / "packing.csv").read_bytes() for n in ("a", "b"))
    assert a == b
    assert cli.main([*SIM3, "--seed", "5", "--no-plot", "--out", str(tmp_path / "c")]) == 0
    assert (tmp_path / "c" / "packing.csv").read_bytes() != a


def test_the_default_window_of_a_deep_enough_pack(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # seed 1 at height 24 has a bulk window (measured: [4.8, 9.03]); at height 12 it has none
    args = ["simulate", "--mu", "1", "--sigma", "0.1", "--dim", "3", "--width", "16"]
    args += ["--height", "24", "--seed", "1", "--no-plot", "--out", str(tmp_path)]
    code, _, _ = run(args, capsys)
    assert code == 0
    meta = json.loads((tmp_path / "packing.json").read_text())
    expected = porepack.simulate(mu=1, sigma=0.1, width=16, height=24, seed=1, dim=3)
    assert meta["window"] == list(default_window(expected))
    assert meta["window_source"] == "default"


def test_a_pack_of_spheres_without_a_bulk_window_is_kept(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Five spheres have no bulk window: written with porosity null, a warning, exit 0."""
    out = tmp_path / "out"
    assert cli.main([*SIM3[:-2], "--max-spheres", "5", "--no-plot", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.err.startswith("porepack: warning: porosity undefined: the pack is too ")
    assert captured.err.rstrip().endswith("(--window Z0,Z1)")
    assert captured.out.startswith("spheres 5  porosity undefined  window none")
    meta = json.loads((out / "packing.json").read_text())
    assert (meta["porosity"], meta["window"], meta["n_disks"]) == (None, None, 5)
    assert "too shallow for the default bulk window" in meta["porosity_undefined"]
    assert porepack.read_packing(out).n == 5


def test_max_spheres_and_max_grains_are_one_option(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for option in ("--max-spheres", "--max-disks"):
        out = tmp_path / option
        args = [*SIM3[:-2], "--window", "0,1", option, "7", "--no-plot", "--out", str(out)]
        assert cli.main(args) == 0
        meta = json.loads((out / "packing.json").read_text())
        assert (meta["n_disks"], meta["stop"], meta["max_grains"]) == (7, "max_grains", 7)


def test_a_stream_file_of_spheres_is_deposited_as_given(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Two spheres dropped on one point: the second lands on top of the first and leaves
    in its tie direction (pi/2, the +y direction), down to the floor beside it."""
    stream = tmp_path / "s.csv"
    stream.write_text("x,y,r,tie\n5,5,1,0\n5,5,1,1.5707963267948966\n8,8,0.5,0\n")
    out = tmp_path / "run"
    args = ["simulate", "--stream", str(stream), *BOX, "--window", "0,1", "--no-plot"]
    assert cli.main([*args, "--out", str(out)]) == 0
    back = pio.read_packing(out, check=True)
    theta = np.array([0.0, np.pi / 2, 0.0])
    expected = deposit_sphere_sequence(
        np.array([5.0, 5.0, 8.0]), np.array([5.0, 5.0, 8.0]), np.array([1.0, 1.0, 0.5]),
        theta, width=16.0, height=12.0,
    )  # fmt: skip
    assert np.array_equal(back.x, expected.x) and np.array_equal(back.y, expected.y)
    assert back.z is not None and back.z.tolist() == [1.0, 1.0, 0.5]
    assert back.x[1] == pytest.approx(5.0, abs=1e-12) and back.y[1] == pytest.approx(7.0)
    assert back.support.tolist() == [[FLOOR, NONE, NONE]] * 3
    meta = json.loads((out / "packing.json").read_text())
    assert meta["stop"] == "stream_end" and meta["psd"] is None and meta["seed"] is None
    assert meta["stream"]["rows"] == 3


def test_a_sieve_table_is_weighted_for_spheres(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    sieve = tmp_path / "sieve.csv"
    sieve.write_text("opening_mm,retained_g\n2.4,0\n2.2,30\n2.0,50\n1.8,20\n")
    out = tmp_path / "run"
    args = ["simulate", "--psd-file", str(sieve), *BOX, "--window", "0,1", "--max-spheres", "20"]
    assert cli.main([*args, "--no-plot", "--out", str(out)]) == 0
    meta = json.loads((out / "packing.json").read_text())
    assert meta["psd"]["weight_exponent"] == 3
    assert meta["psd_file"]["summary"]["unit"] == "mm"


def test_without_pyvista_the_command_says_how_to_install_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "pyvista", None)  # import pyvista now fails
    code, stdout, stderr = run([*SIM3, "--out", str(tmp_path / "run")], capsys)
    assert code == 2 and stdout == ""
    assert stderr == (
        "porepack: error: pyvista is not installed; install the viz3d extra: "
        "pip install -e '.[viz3d]'; or pass --no-plot (no pictures)\n"
    )
    assert not (tmp_path / "run").exists()
    assert cli.main([*SIM3, "--no-plot", "--out", str(tmp_path / "run")]) == 0


def test_the_disk_command_is_unchanged(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--dim 2 is the default: the same files, bytes and summary as without the option."""
    base = ["simulate", "--mu", "1", "--sigma", "0.2", "--width", "40", "--height", "30"]
    assert cli.main([*base, "--no-plot", "--out", str(tmp_path / "a")]) == 0
    assert cli.main([*base, "--dim", "2", "--no-plot", "--out", str(tmp_path / "b")]) == 0
    a, b = ((tmp_path / n / "packing.csv").read_bytes() for n in ("a", "b"))
    assert a == b and a.startswith(b"x,y,r\n")
    assert "dim" not in json.loads((tmp_path / "a" / "packing.json").read_text())
    lines = capsys.readouterr().out.splitlines()
    assert all(line.startswith("disks ") for line in lines)


def test_force_leaves_no_stale_pictures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A run with --force into a folder of an earlier run removes the pictures it did not
    draw this time (a 2D run after a 3D one, a 3D run without pictures)."""
    out = str(tmp_path / "run")
    sim2 = ["simulate", "--mu", "1", "--sigma", "0.2", "--width", "40", "--height", "30"]
    assert cli.main([*SIM3, "--max-spheres", "40", "--window", "0,1", "--out", out]) == 0
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == sorted(
        ["packing.csv", "packing.json", *PICTURES]
    )
    assert cli.main([*sim2, "--force", "--out", out]) == 0
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == [
        "packing.csv", "packing.json", "packing.png",
    ]  # fmt: skip
    assert cli.main([*SIM3, "--no-plot", "--force", "--out", out]) == 0
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["packing.csv", "packing.json"]
