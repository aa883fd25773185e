"""Tests of ``porepack validate`` (in process)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

import porepack
from porepack.cli import app as cli
from porepack.cli.validate import parse_seeds
from porepack.engines.pymunk_replay import PymunkConfig

pytest.importorskip("pymunk")
pytest.importorskip("shapely")

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
SMALL = ["--mu", "1", "--sigma", "0.2", "--width", "20", "--height", "14"]


def validate(out: Path, *extra: str) -> list[str]:
    return ["validate", "--engine", "pymunk", *SMALL, "--out", str(out), "--no-progress", *extra]


def test_validate_replays_both_engines_on_the_walled_strip(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "val"
    assert cli.main(validate(out, "--boundary", "walls", "--no-plot", "-q")) == 0
    native = porepack.read_packing(out / "seed-0" / "native")
    engine = porepack.read_packing(out / "seed-0" / "pymunk")
    assert native.boundary == engine.boundary == "walls"
    ref = porepack.simulate(mu=1, sigma=0.2, width=20, height=14, seed=0, boundary="walls")
    assert np.array_equal(native.x, ref.x) and np.array_equal(native.y, ref.y)
    assert json.loads((out / "comparison.json").read_text())["boundary"] == "walls"


def one_line_error(err: str, fragment: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("porepack: error: "), err
    assert "Traceback" not in err and fragment in lines[0], err


def test_validate_writes_the_table_the_files_and_the_figure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "val"
    assert cli.main(validate(out, "--seeds", "0-1")) == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    assert lines[0].split()[:3] == ["seed", "disks", "disks(e)"]
    assert [ln.split()[0] for ln in lines[1:3]] == ["0", "1"]
    assert "2 seeds: porosity native" in text and "95% CI [" in text
    assert "disks per second: native" in text
    names = sorted(p.name for p in out.iterdir())
    assert names == ["comparison.csv", "comparison.json", "comparison.png", "seed-0", "seed-1"]
    assert (out / "comparison.png").read_bytes().startswith(PNG_MAGIC)
    record = json.loads((out / "comparison.json").read_text())
    assert record["engine"] == "pymunk" and record["seeds"] == [0, 1]
    assert record["engine_config"]["dt"] == PymunkConfig().dt and record["quad_segs"] == 65
    agg = record["aggregate"]
    assert agg["n_seeds"] == 2 and agg["ci_low"] <= agg["difference_mean"] <= agg["ci_high"]
    csv_lines = (out / "comparison.csv").read_text().splitlines()
    assert len(csv_lines) == 3 and "difference" in csv_lines[0].split(",")
    for seed, row in zip((0, 1), record["rows"], strict=True):
        native = porepack.read_packing(out / f"seed-{seed}" / "native")
        engine = porepack.read_packing(out / f"seed-{seed}" / "pymunk")
        ref = porepack.simulate(mu=1, sigma=0.2, width=20, height=14, seed=seed)
        assert np.array_equal(native.x, ref.x) and np.array_equal(native.y, ref.y)
        assert engine.n == row["n_engine"] and engine.seed == seed
        # the engine replays the same stream: its radii are the stream's, in order (a
        # taller native pack of the seed holds more of the stream than either pack)
        longer = porepack.simulate(mu=1, sigma=0.2, width=20, height=40, seed=seed)
        assert longer.n > engine.n and np.array_equal(engine.r, longer.r[: engine.n])
        meta = json.loads((out / f"seed-{seed}" / "pymunk" / "packing.json").read_text())
        assert meta["porosity"] == row["phi_engine_union"]
        assert meta["porosity_method"] == "shapely-union" and meta["unsettled"] == []


def test_engine_parameters_reach_the_engine(tmp_path: Path) -> None:
    out = tmp_path / "val"
    args = validate(out, "--seeds", "3", "--damping", "2.5", "--slop", "5e-4", "--no-plot",
                    "--window", "5,9")  # fmt: skip
    assert cli.main(args) == 0
    record = json.loads((out / "comparison.json").read_text())
    assert record["engine_config"]["damping"] == 2.5 and record["engine_config"]["slop"] == 5e-4
    assert not (out / "comparison.png").exists()
    assert record["aggregate"]["ci_low"] is None  # one seed has no interval
    assert record["window"] == [5.0, 9.0] and record["rows"][0]["window_y0"] == 5.0


@pytest.mark.parametrize(
    ("extra", "fragment"),
    [
        (["--engine", "box2d"], "unknown engine 'box2d'; known engines: native, pymunk, bullet"),
        (["--dt", "0"], "dt = 0.0 is invalid; give a time step dt > 0"),
        (["--friction", "-1"], "friction = -1.0 is invalid"),
        (["--friction", "inf"], "friction = inf is invalid"),
        (["--substeps", "0"], "substeps must be at least 1 (got 0)"),
        (["--dt", "nan"], "must be a number"),
        (["--seeds", "5-2"], "range '5-2' needs 0 <= A <= B"),
        (["--seeds", "a"], "'a' is not a seed or a range"),
        (["--confidence", "1.5"], "--confidence must lie in (0, 1)"),
        (["--width", "5"], "width 5 is less than 4 largest diameters"),
        (["--window", "5,20"], "--window Y1 = 20 is above --height 14"),
        (["--height", "5"], "too shallow for the default bulk window"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], fragment: str
) -> None:
    args = validate(tmp_path / "val")
    if extra[0] in args:  # replace an option given by default
        k = args.index(extra[0])
        args[k + 1] = extra[1]
    else:
        args += extra
    assert cli.main(args) == 2
    one_line_error(capsys.readouterr().err, fragment)
    assert not (tmp_path / "val").exists()


def test_missing_pymunk_names_the_extra(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "pymunk", None)
    assert cli.main(validate(tmp_path / "val")) == 2
    one_line_error(capsys.readouterr().err, "install the validation extra: pip install -e")
    assert not (tmp_path / "val").exists()


def test_a_non_empty_out_needs_force(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "val"
    out.mkdir()
    (out / "notes.txt").write_text("keep")
    assert cli.main(validate(out, "--no-plot")) == 2
    one_line_error(capsys.readouterr().err, "is not empty; pass --force")
    assert cli.main(validate(out, "--no-plot", "--force")) == 0
    assert (out / "notes.txt").read_text() == "keep" and (out / "seed-0" / "pymunk").is_dir()


def test_parse_seeds() -> None:
    assert parse_seeds("0-2,5") == [0, 1, 2, 5]
    assert parse_seeds("7") == [7]
    with pytest.raises(porepack.InputError, match="repeats a seed"):
        parse_seeds("0-3,2")


@pytest.mark.slow
def test_the_readme_command_prints_the_table_and_draws_the_figure(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # docs/validation.md: porepack validate --engine pymunk --mu 30 --sigma 6 --width 1200
    # --height 900 --seeds 0-9 --out runs/val (about 15 s)
    out = tmp_path / "val"
    args = ["validate", "--engine", "pymunk", "--mu", "30", "--sigma", "6", "--width", "1200",
            "--height", "900", "--seeds", "0-9", "--out", str(out), "--no-progress"]  # fmt: skip
    assert cli.main(args) == 0
    text = capsys.readouterr().out
    assert "10 seeds: porosity native" in text
    record = json.loads((out / "comparison.json").read_text())
    agg = record["aggregate"]
    assert agg["unsettled"] == 0 and agg["union_bias_max"] <= 1e-4
    # the campaign's interval at sigma/mu = 0.2 is [-0.0026, -0.0006]; ten seeds of this
    # smaller strip scatter more (sd 0.004 per seed), so only a gross bias fails
    assert abs(agg["difference_mean"]) < 0.006
    assert (out / "comparison.png").read_bytes().startswith(PNG_MAGIC)
    assert len(list(out.glob("seed-*/pymunk/packing.json"))) == 10
