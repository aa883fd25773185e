"""Every command takes --quiet (no output on success) and --json (a JSON summary)."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest

from porepack.cli.app import build_parser, main

SIM = ["--mu", "1", "--sigma", "0.2", "--width", "40", "--height", "30"]
GRID = ["--mu", "1,1.5", "--sigma", "0,0.1,0.2", "--width", "40", "--height", "30"]


def pack(tmp: Path) -> Path:
    out = tmp / "pack"
    assert main(["simulate", *SIM, "--out", str(out), "--no-plot", "--quiet"]) == 0
    return out


def pack3d(tmp: Path) -> Path:
    out = tmp / "pack3d"
    args = ["simulate", "--dim", "3", "--mu", "1", "--sigma", "0", "--width", "8"]
    assert main([*args, "--height", "12", "--out", str(out), "--no-plot", "--quiet"]) == 0
    return out


def sweep(tmp: Path) -> Path:
    out = tmp / "sweep"
    assert main(["sweep", *GRID, "--out", str(out), "--quiet", "--executor", "serial"]) == 0
    return out


#: command name -> (arguments given a scratch folder, a key the JSON summary has)
COMMANDS: dict[str, tuple[Callable[[Path], list[str]], str]] = {
    "simulate": (lambda t: ["simulate", *SIM, "--out", str(t / "o"), "--no-plot"], "porosity"),
    "sweep": (
        lambda t: ["sweep", *GRID, "--out", str(t / "o"), "--executor", "serial"],
        "scenes",
    ),
    "fit": (lambda t: ["fit", str(sweep(t))], "fit"),
    "plot": (
        lambda t: [
            "plot",
            str(sweep(t)),
            "--mu",
            "1",
            "--width",
            "40",
            "--height",
            "30",
            "--profile-s",
            "0.1",
        ],
        "figures",
    ),
    "stress": (lambda t: ["stress", "--streams", "2", "--disks", "40"], "disks"),
    "psd": (lambda t: ["psd", "describe", "--mu", "1", "--sigma", "0.2"], "sorting"),
    "export": (
        lambda t: ["export", str(pack(t)), "--to", "npz", "--out", str(t / "p.npz")],
        "disks",
    ),
    "analyze": (
        lambda t: [
            "analyze",
            str(pack3d(t)),
            "--resolution",
            "4",
            "--directions",
            "z",
            "--solver",
            "network",
            "--no-structure",
            "--no-plot",
            "--out",
            str(t / "a"),
        ],
        "kozeny_carman",
    ),
    "animate": (
        lambda t: [
            "animate",
            str(pack(t)),
            "--out",
            str(t / "f.gif"),
            "--speed",
            "4000",
            "--hold",
            "0",
            "--size",
            "64",
        ],
        "frames",
    ),
    "validate": (
        lambda t: [
            "validate",
            "--engine",
            "pymunk",
            "--mu",
            "30",
            "--sigma",
            "6",
            "--width",
            "400",
            "--height",
            "400",
            "--out",
            str(t / "v"),
            "--no-plot",
        ],
        "aggregate",
    ),
}


def test_every_command_is_covered():
    parser = build_parser()
    names = set(parser._subparsers._group_actions[0].choices)  # type: ignore[union-attr]
    assert names == set(COMMANDS)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_json_prints_one_json_document(name, tmp_path, capsys):
    if name == "validate":
        pytest.importorskip("shapely")
    if name == "analyze":
        pytest.importorskip("porespy")
        pytest.importorskip("openpnm")
        pytest.importorskip("lbmpy")
    if name == "validate":
        pytest.importorskip("pymunk")
    make, key = COMMANDS[name]
    args = make(tmp_path)
    capsys.readouterr()
    assert main([*args, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert key in data


@pytest.mark.parametrize("name", ["simulate", "sweep", "fit", "stress", "export", "animate"])
def test_quiet_prints_nothing(name, tmp_path, capsys):
    make, _ = COMMANDS[name]
    args = make(tmp_path)
    capsys.readouterr()
    assert main([*args, "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""


def test_common_options_work_before_the_command(tmp_path, capsys):
    assert main(["--json", "simulate", *SIM, "--out", str(tmp_path / "o"), "--no-plot"]) == 0
    assert "porosity" in json.loads(capsys.readouterr().out)


def test_every_help_reads_and_lists_the_common_options(capsys):
    for name in COMMANDS:
        with pytest.raises(SystemExit) as exit_info:
            build_parser().parse_args([name, "--help"])
        assert exit_info.value.code == 0
        text = capsys.readouterr().out
        for option in ("--quiet", "--json", "--debug", "--no-progress"):
            assert option in text, (name, option)
