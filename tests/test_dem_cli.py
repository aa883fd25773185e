"""``porepack validate --engine lammps`` from the command line, one tiny scene per settling
protocol, and the missing-LAMMPS message."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from porepack.cli import app as cli
from porepack.engines.dem import loader
from porepack.engines.dem.loader import load_lammps
from porepack.errors import InputError
from porepack.io.packfiles import read_packing

#: A strip of 12 mean radii to height 3: about a dozen disks (and a box: a few dozen spheres).
SCENES = {
    2: ["--dim", "2", "--mu", "1", "--sigma", "0.2", "--width", "12", "--height", "3"],
    3: ["--dim", "3", "--mu", "1", "--sigma", "0.1", "--width", "10", "--height", "2"],
}


@pytest.fixture(scope="module")
def _lammps() -> None:
    try:
        load_lammps()
    except InputError as exc:
        pytest.skip(f"LAMMPS is not installed: {exc}")


def _validate(out: Path, dim: int, *extra: str) -> list[str]:
    return [
        "validate", "--engine", "lammps", *SCENES[dim], "--window", "0.5,1.8",
        "--out", str(out), "--no-progress", "--no-plot", *extra,
    ]  # fmt: skip


@pytest.mark.usefixtures("_lammps")
@pytest.mark.parametrize(
    ("dim", "settle"), [(2, "frozen"), (3, "frozen"), (2, "collective"), (2, "rain")]
)
def test_validate_lammps_writes_the_cross_check_and_the_hold_test(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], dim: int, settle: str
) -> None:
    out = tmp_path / "val"
    extra = ["--settle", settle, "--friction", "0.4", "--restitution", "0.5"]
    extra += ["--rate", "0.1"] if settle == "rain" else []
    assert cli.main(_validate(out, dim, *extra, "--set", "overlap=0.004")) == 0
    text = capsys.readouterr().out
    grains = "disks" if dim == 2 else "spheres"
    assert f"{grains} per second: native" in text and "1 seeds" in text
    assert "hold test (10 time units, 1 seeds): creep (radii) median" in text
    record = json.loads((out / "comparison.json").read_text())
    assert record["engine"] == "lammps" and record["dim"] == dim
    config = record["engine_config"]
    assert config["settle"] == settle and config["hold_time"] == 10.0
    assert config["material"]["friction"] == 0.4 and config["material"]["restitution"] == 0.5
    assert config["material"]["overlap"] == 0.004
    hold = record["hold"]
    assert hold["passed"] and hold["creep_max_worst"] < 0.05
    assert hold["rows"][0]["seed"] == 0
    engine = read_packing(out / "seed-0" / "lammps")
    native = read_packing(out / "seed-0" / "native")
    n = min(engine.n, native.n)
    assert np.array_equal(engine.r[:n], native.r[:n])  # the same stream, in the same order
    if settle == "frozen":
        assert "settling" not in record and "frozen band made dynamic" in text
    else:  # collective and rain: a frozen replay beside, and the displacements
        assert record["settling"]["rows"][0]["seed"] == 0
        assert (out / "seed-0" / "frozen" / "packing.csv").is_file()
        assert (out / "seed-0" / "displacements.csv").is_file()


def test_validate_lammps_without_lammps_says_how_to_install(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "lammps", None)  # makes `import lammps` raise ImportError
    monkeypatch.setattr(loader, "_loaded", {})
    assert cli.main(_validate(tmp_path / "val", 2)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        'porepack: error: LAMMPS is not installed; install the dem extra: pip install -e ".[dem]"'
    ]
    assert not (tmp_path / "val").exists()
