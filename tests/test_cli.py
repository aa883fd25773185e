"""Tests of the ``porepack`` command line (in process, plus one real subprocess)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import porepack
from porepack.cli import app as cli
from porepack.errors import InputError
from porepack.measure import default_window, porosity

ROOT = Path(__file__).resolve().parents[1]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
SMALL = {"--mu": "1", "--sigma": "0.2", "--width": "40", "--height": "30"}


def sim_args(out: Path, *extra: str, **options: str | None) -> list[str]:
    """``simulate`` arguments of a small pack; ``options`` override (None drops one)."""
    opts: dict[str, str | None] = dict(SMALL)
    opts.update({"--" + k.replace("_", "-"): v for k, v in options.items()})
    args = ["simulate"]
    for key, value in opts.items():
        if value is not None:
            args += [key, value]
    return [*args, "--out", str(out), *extra]


def snapshot(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def make_existing(folder: Path) -> dict[str, bytes]:
    """An earlier run's folder, with a file of the user's own."""
    folder.mkdir(parents=True)
    (folder / "packing.csv").write_text("x,y,r\n1,1,1\n")
    (folder / "packing.json").write_text('{"n_disks": 1}\n')
    (folder / "packing.png").write_bytes(PNG_MAGIC + b"old")
    (folder / "notes.txt").write_text("do not lose me")
    return snapshot(folder)


def assert_one_line_error(err: str, fragment: str) -> None:
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("porepack: error: "), err
    assert fragment in lines[0], err


# ------------------------------------------------------------------------- good runs


def test_simulate_writes_three_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "runs" / "demo"
    assert cli.main(sim_args(out, seed="1")) == 0
    assert sorted(p.name for p in out.iterdir()) == ["packing.csv", "packing.json", "packing.png"]
    assert sorted(p.name for p in out.parent.iterdir()) == ["demo"]  # no temporary leftovers

    lines = (out / "packing.csv").read_text().splitlines()
    meta = json.loads((out / "packing.json").read_text())
    assert lines[0] == "x,y,r"
    assert len(lines) - 1 == meta["n_disks"] > 50
    assert (out / "packing.png").read_bytes()[:8] == PNG_MAGIC

    assert meta["law"] == "weighted-normal"
    assert (meta["mu"], meta["sigma"], meta["width"], meta["height"]) == (1.0, 0.2, 40.0, 30.0)
    assert (meta["boundary"], meta["seed"], meta["stop"]) == ("periodic", 1, "height")
    assert meta["porepack_version"] == porepack.__version__
    assert meta["seconds"] >= 0
    assert meta["window_source"] == "default"
    assert meta["files"] == ["packing.csv", "packing.json", "packing.png"]
    assert meta["max_grains"] is None and meta["stream"] is None
    assert isinstance(meta["psd"], dict)

    expected = porepack.simulate(mu=1, sigma=0.2, width=40, height=30, seed=1)
    assert meta["window"] == list(default_window(expected))
    assert meta["porosity"] == porosity(expected)
    assert 0 < meta["porosity"] < 1

    stdout = capsys.readouterr().out
    assert re.fullmatch(
        rf"disks {expected.n}  porosity 0\.\d{{5}}  window \[\S+, \S+\]  stop height  "
        rf"time \d+\.\d\d s  -> {re.escape(str(out))}\n",
        stdout,
    ), stdout


def test_read_back_is_exact(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    assert cli.main(sim_args(out, "--no-plot", seed="2")) == 0
    expected = porepack.simulate(mu=1, sigma=0.2, width=40, height=30, seed=2)
    got = porepack.read_packing(out)
    for name in ("x", "y", "r"):
        assert getattr(got, name).tobytes() == getattr(expected, name).tobytes()
    assert (got.n, got.seed, got.stop, got.boundary) == (expected.n, 2, "height", "periodic")
    assert default_window(got) == default_window(expected)
    assert porosity(got) == porosity(expected)
    assert porosity(got) == json.loads((out / "packing.json").read_text())["porosity"]


def test_stream_replay(tmp_path: Path) -> None:
    stream = tmp_path / "stream.csv"
    stream.write_text("x,r,tie\n10,5,1\n30,5,1\n10,5,-1\n70,5,1\n")
    out = tmp_path / "replay"
    args = [
        "simulate",
        "--stream",
        str(stream),
        "--width",
        "100",
        "--height",
        "50",
        "--window",
        "0,10",
        "--out",
        str(out),
    ]
    assert cli.main(args) == 0
    meta = json.loads((out / "packing.json").read_text())
    assert (meta["n_disks"], meta["stop"]) == (4, "stream_end")
    assert meta["psd"] is None and meta["seed"] is None and meta["mu"] is None
    assert meta["stream"]["rows"] == 4 and len(meta["stream"]["sha256"]) == 64
    assert meta["window"] == [0.0, 10.0]
    p = porepack.read_packing(out)
    assert p.x[[0, 1, 3]].tolist() == [10.0, 30.0, 70.0]
    np.testing.assert_allclose(p.y, 5.0, rtol=0, atol=1e-9)
    # the third disk lands on top of the first and rolls left (tie -1) down to the floor
    assert abs((p.x[2] + 50.0) % 100.0 - 50.0) < 1e-9
    assert meta["porosity"] == pytest.approx(1 - 4 * np.pi * 25 / 1000)


def test_stream_stops_at_height_before_running_out(tmp_path: Path) -> None:
    stream = tmp_path / "stream.csv"
    # two disks side by side on the floor, the third rests in their valley above height 10
    stream.write_text("x,r\n10,5\n20,5\n15,5\n50,5\n")
    out = tmp_path / "o"
    args = ["simulate", "--stream", str(stream), "--width", "100", "--height", "10"]
    assert cli.main([*args, "--window", "0,10", "--out", str(out), "--no-plot"]) == 0
    meta = json.loads((out / "packing.json").read_text())
    assert (meta["stop"], meta["n_disks"]) == ("height", 3)
    p = porepack.read_packing(out)
    assert p.y[2] == pytest.approx(5 + np.sqrt(75))


def test_walls(tmp_path: Path) -> None:
    out = tmp_path / "w"
    assert cli.main(sim_args(out, boundary="walls")) == 0
    meta = json.loads((out / "packing.json").read_text())
    assert meta["boundary"] == "walls"
    p = porepack.read_packing(out)
    assert p.boundary == "walls"
    assert np.all(p.x - p.r >= -1e-9) and np.all(p.x + p.r <= 40 + 1e-9)
    assert (out / "packing.png").read_bytes()[:8] == PNG_MAGIC


def test_window(tmp_path: Path) -> None:
    out = tmp_path / "w"
    assert cli.main(sim_args(out, "--no-plot", window="5,20")) == 0
    meta = json.loads((out / "packing.json").read_text())
    assert meta["window"] == [5.0, 20.0] and meta["window_source"] == "given"
    assert meta["porosity"] == porosity(porepack.read_packing(out), (5.0, 20.0))


def test_max_grains(tmp_path: Path) -> None:
    out = tmp_path / "m"
    assert cli.main(sim_args(out, "--no-plot", max_grains="10", window="0,2")) == 0
    meta = json.loads((out / "packing.json").read_text())
    assert (meta["n_disks"], meta["stop"], meta["max_grains"]) == (10, "max_grains", 10)
    assert len((out / "packing.csv").read_text().splitlines()) == 11


def test_no_plot(tmp_path: Path) -> None:
    out = tmp_path / "n"
    assert cli.main(sim_args(out, "--no-plot")) == 0
    assert sorted(p.name for p in out.iterdir()) == ["packing.csv", "packing.json"]
    assert json.loads((out / "packing.json").read_text())["files"] == [
        "packing.csv",
        "packing.json",
    ]


def test_force_overwrites_and_keeps_other_files(tmp_path: Path) -> None:
    out = tmp_path / "o"
    before = make_existing(out)
    assert cli.main(sim_args(out, "--force", "--no-plot")) == 0
    after = snapshot(out)
    assert after["notes.txt"] == before["notes.txt"]
    assert "packing.png" not in after  # the old picture does not survive next to new data
    assert after["packing.csv"] != before["packing.csv"]
    assert porepack.read_packing(out).n == json.loads(after["packing.json"])["n_disks"]


def test_help_and_usage(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["--help"]) == 0
    assert "simulate" in capsys.readouterr().out
    assert cli.main(["simulate", "--help"]) == 0
    assert "--stream" in capsys.readouterr().out
    assert cli.main([]) == 2
    assert_one_line_error(capsys.readouterr().err, "required: COMMAND")


# ------------------------------------------------------------------------- bad input

BAD = [
    ({"mu": "0"}, "argument --mu: must be > 0"),
    ({"mu": "-1"}, "argument --mu: must be > 0"),
    ({"sigma": "-0.1"}, "argument --sigma: must be >= 0"),
    ({"mu": "1", "sigma": "0.5"}, "sigma"),
    ({"mu": "nan"}, "argument --mu: must be a finite number"),
    ({"mu": "inf"}, "argument --mu: must be a finite number"),
    ({"sigma": "nan"}, "argument --sigma: must be a finite number"),
    ({"width": "inf"}, "argument --width: must be a finite number"),
    ({"height": "nan"}, "argument --height: must be a finite number"),
    ({"mu": "abc"}, "argument --mu: 'abc' is not a number"),
    ({"width": "5"}, "width"),
    ({"height": "0"}, "argument --height: must be > 0"),
    ({"height": "-3"}, "argument --height: must be > 0"),
    ({"boundary": "circle"}, "invalid choice: 'circle' (choose from 'periodic', 'walls')"),
    ({"law": "gamma"}, "invalid choice: 'gamma'"),
    ({"window": "5"}, "expected Y0,Y1"),
    ({"window": "20,5"}, "needs Y0 < Y1"),
    ({"window": "5,nan"}, "finite"),
    ({"window": "5,40"}, "above --height"),
    ({"max_grains": "0"}, "argument --max-grains/--max-disks/--max-spheres: must be >= 1"),
    ({"seed": "-1"}, "argument --seed: must be >= 0"),
    ({"seed": "1.5"}, "argument --seed: '1.5' is not an integer"),
    ({"mu": None}, "--mu required (or give --stream FILE"),
    ({"width": None}, "required: --width"),
    ({"max_grains": "5", "window": "0,20"}, "reaches above the pack"),
]


@pytest.mark.parametrize(("options", "fragment"), BAD)
def test_bad_input(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    options: dict[str, str | None],
    fragment: str,
) -> None:
    out = tmp_path / "out"
    assert cli.main(sim_args(out, **options)) == 2
    captured = capsys.readouterr()
    assert_one_line_error(captured.err, fragment)
    assert captured.out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # nothing written, no leftovers


@pytest.mark.parametrize("force", [False, True])
def test_bad_input_leaves_existing_folder_untouched(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], force: bool
) -> None:
    out = tmp_path / "out"
    before = make_existing(out)
    extra = ["--force"] if force else []
    # one error argparse catches, one the deposition catches, one found after depositing
    for bad in ({"sigma": "-1"}, {"width": "5"}, {"max_grains": "5", "window": "0,20"}):
        assert cli.main(sim_args(out, *extra, **bad)) == 2
        assert "Traceback" not in capsys.readouterr().err
        assert snapshot(out) == before
        assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_non_empty_out_without_force(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    before = make_existing(out)
    assert cli.main(sim_args(out)) == 2
    assert_one_line_error(capsys.readouterr().err, "is not empty; pass --force")
    assert snapshot(out) == before


def test_out_is_a_file_or_unwritable(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    assert cli.main(sim_args(f)) == 2
    assert_one_line_error(capsys.readouterr().err, "is not a folder; choose another --out")
    assert cli.main(sim_args(f / "sub")) == 2
    assert_one_line_error(capsys.readouterr().err, "cannot write output folder")
    assert f.read_text() == "x"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


@pytest.mark.parametrize(
    ("error", "code", "fragment"),
    [
        (RuntimeError("boom"), 1, "internal error RuntimeError: boom; rerun with --debug"),
        (OSError(28, "No space left on device"), 1, "No space left on device"),
    ],
)
def test_failure_while_writing_keeps_existing_folder(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    error: Exception,
    code: int,
    fragment: str,
) -> None:
    from porepack.viz import pack as plot

    def broken_plot(*args: object, **kwargs: object) -> None:
        raise error

    monkeypatch.setattr(plot, "plot_packing", broken_plot)
    out = tmp_path / "out"
    before = make_existing(out)
    assert cli.main(sim_args(out, "--force")) == code
    assert_one_line_error(capsys.readouterr().err, fragment)
    assert snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_stream_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    stream = tmp_path / "s.csv"
    base = ["simulate", "--stream", str(stream), "--width", "100", "--height", "50"]
    out = ["--out", str(tmp_path / "o")]

    stream.write_text("x,r\n10,5\nnan,5\n")
    assert cli.main([*base, *out]) == 2
    assert_one_line_error(capsys.readouterr().err, "s.csv:3: x is 'nan'")

    stream.write_text("x,r\n10,5\n120,5\n")
    assert cli.main([*base, *out]) == 2
    assert_one_line_error(capsys.readouterr().err, "s.csv:3: x = 120.0 is outside the strip")

    stream.write_text("x,r\n10,5\n")
    assert cli.main([*base, "--mu", "1", *out]) == 2
    assert_one_line_error(capsys.readouterr().err, "--mu cannot be used with --stream")

    assert cli.main([*base, "--window", "0,45", *out]) == 2  # above the two-disk pack
    assert_one_line_error(capsys.readouterr().err, "reaches above the pack")

    assert cli.main(["simulate", "--stream", str(tmp_path / "no.csv"), *base[3:], *out]) == 2
    assert_one_line_error(capsys.readouterr().err, "does not exist")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv"]


@pytest.mark.parametrize("extra", [[], ["--record-paths"]])
def test_a_pack_without_a_bulk_window_is_written_with_porosity_undefined(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str]
) -> None:
    """Five disks have no default bulk window: the pack and its picture are written all the
    same, the porosity is null with the reason beside it, a warning names the fix."""
    out = tmp_path / "out"
    assert cli.main(sim_args(out, *extra, max_grains="5")) == 0
    captured = capsys.readouterr()
    warning = "porepack: warning: porosity undefined: the pack is too shallow for the default"
    assert captured.err.startswith(warning)
    assert captured.err.rstrip().endswith("(--window Y0,Y1)")
    assert "porosity undefined  window none  stop max_grains" in captured.out
    meta = json.loads((out / "packing.json").read_text())
    assert meta["porosity"] is None and meta["window"] is None
    assert meta["porosity_undefined"] in captured.err
    assert meta["n_disks"] == 5 and meta["stop"] == "max_grains"
    expected = porepack.simulate(mu=1, sigma=0.2, width=40, height=30, seed=0, max_grains=5)
    got = porepack.read_packing(out)
    assert np.array_equal(got.x, expected.x) and np.array_equal(got.y, expected.y)
    assert (out / "packing.png").read_bytes().startswith(PNG_MAGIC)
    assert ("paths.npz" in meta["files"]) == bool(extra)
    with pytest.raises(InputError, match="too shallow"):
        default_window(got)


def test_a_given_window_on_a_shallow_pack_defines_the_porosity(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "out"
    assert cli.main(sim_args(out, max_grains="5", window="0,1")) == 0
    assert capsys.readouterr().err == ""
    meta = json.loads((out / "packing.json").read_text())
    assert meta["window"] == [0.0, 1.0] and "porosity_undefined" not in meta
    assert meta["porosity"] == porosity(porepack.read_packing(out), (0.0, 1.0))


@pytest.mark.parametrize("where", ["before", "after"])
def test_debug_shows_the_exception(tmp_path: Path, where: str) -> None:
    args = sim_args(tmp_path / "out", width="5")
    args = ["--debug", *args] if where == "before" else [*args, "--debug"]
    with pytest.raises(InputError, match="width"):
        cli.main(args)
    assert not any(tmp_path.iterdir())


def test_python_m_porepack_bad_input(tmp_path: Path) -> None:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    proc = subprocess.run(
        [sys.executable, "-m", "porepack", *sim_args(tmp_path / "out", width="5")],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert_one_line_error(proc.stderr, "width")
    assert proc.stdout == ""
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize("dim", ["2", "3"])
def test_simulate_phi_normal_is_the_api_pack_and_records_its_sedimentology(
    tmp_path: Path, dim: str
) -> None:
    from porepack.psd import describe, make_psd

    out = tmp_path / "phi"
    args = ["simulate", "--law", "phi-normal", "--d50", "2", "--sorting", "0.4"]
    args += ["--truncation", "2.5", "--width", "24", "--height", "16", "--dim", dim]
    assert cli.main([*args, "--unit", "mm", "--seed", "4", "--no-plot", "--out", str(out)]) == 0
    psd = make_psd("phi-normal", d50=2.0, sorting=0.4, truncation=2.5, weight_exponent=int(dim))
    p = porepack.simulate_psd(psd, width=24.0, height=16.0, seed=4, dim=int(dim))
    meta = json.loads((out / "packing.json").read_text())
    csv = np.loadtxt(out / "packing.csv", delimiter=",", skiprows=1, ndmin=2)
    assert csv.shape[0] == p.n and np.array_equal(csv[:, int(dim)], p.r)
    assert meta["psd"] == psd.to_dict() and meta["psd"]["truncation"] == 2.5
    assert meta["length_unit"] == "mm"
    assert meta["sedimentology"] == json.loads(json.dumps(describe(psd, int(dim), "mm")))
    assert meta["sedimentology"]["d50"] == pytest.approx(2.0, rel=1e-9)


def test_simulate_records_no_unit_by_default_and_no_sedimentology_for_a_stream(
    tmp_path: Path,
) -> None:
    out = tmp_path / "plain"
    assert cli.main(sim_args(out, "--no-plot")) == 0
    meta = json.loads((out / "packing.json").read_text())
    assert meta["length_unit"] is None and meta["sedimentology"]["unit_assumed"] is True
    stream = tmp_path / "s.csv"
    stream.write_text("x,r\n10,1\n20,1\n")
    given = tmp_path / "given"
    args = ["simulate", "--stream", str(stream), "--width", "40", "--height", "9"]
    assert cli.main([*args, "--unit", "um", "--no-plot", "--out", str(given)]) == 0
    meta = json.loads((given / "packing.json").read_text())
    assert meta["length_unit"] == "um" and "sedimentology" not in meta


def test_analyze_gives_permeability_in_square_metres_and_darcy_for_a_pack_in_mm(
    tmp_path: Path,
) -> None:
    pytest.importorskip("porespy")
    pytest.importorskip("openpnm")
    pytest.importorskip("lbmpy")
    from porepack.flow.analysis import DARCY

    runs = {}
    for unit in ("mm", None):
        pack = tmp_path / f"pack-{unit}"
        args = ["simulate", "--dim", "3", "--mu", "1", "--sigma", "0", "--width", "8"]
        args += ["--height", "12", "--seed", "3", "--no-plot", "--out", str(pack)]
        assert cli.main([*args, *(["--unit", unit] if unit else [])]) == 0
        out = tmp_path / f"an-{unit}"
        code = cli.main(["analyze", str(pack), "--resolution", "4", "--directions", "z",
                         "--solver", "network", "--no-structure", "--no-plot",
                         "--out", str(out), "-q"])  # fmt: skip
        assert code == 0
        runs[unit] = json.loads((out / "analysis.json").read_text())
    row, plain = runs["mm"]["permeability"][0], runs[None]["permeability"][0]
    assert runs["mm"]["config"]["length_unit"] == "mm"
    assert row["k_network"] == plain["k_network"] > 0
    assert row["k_network_m2"] == pytest.approx(row["k_network"] * 1e-6, rel=1e-15)
    assert row["k_network_darcy"] == pytest.approx(row["k_network_m2"] / 9.869233e-13)
    assert row["k_kozeny_carman_darcy"] == pytest.approx(row["k_kozeny_carman"] * 1e-6 / DARCY)
    assert row["k_lbm_m2"] is None and plain["k_network_m2"] is None
