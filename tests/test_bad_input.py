"""Bad input everywhere: every case of docs/bad-input.md, on the command line and in Python.

A command given bad input exits with code 2 and one line ``porepack: error: ...`` naming
the problem, never a traceback, and writes nothing. A public function raises
`porepack.InputError` with a one-line message. Each case has an id that the table in
docs/bad-input.md lists; `test_the_docs_table_lists_every_case` keeps the two in step.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import porepack
from porepack.cli import app as cli
from porepack.domain import Strip
from porepack.errors import InputError
from porepack.flow.analysis import AnalysisConfig, analyze
from porepack.flow.connectivity import check_open
from porepack.io import packfiles as pio
from porepack.measure import porosity, porosity_profile
from porepack.measure.invariants import check_packing
from porepack.packing import NONE, Packing
from porepack.psd import TruncatedNormalPSD, WeightedNormalPSD, make_psd
from porepack.stream import ParticleStream
from porepack.study.stress import StressConfig
from porepack.study.sweep import SweepConfig

DOCS = Path(__file__).resolve().parents[1] / "docs" / "bad-input.md"
SIM = ["simulate", "--mu", "1", "--sigma", "0.2", "--width", "40", "--height", "30"]
#: ``simulate`` with the height and no size distribution (the case adds it; width 40 unless
#: the case gives its own, argparse keeping the last).
PHI = ["simulate", "--width", "40", "--height", "30"]
SIM3 = ["simulate", "--dim", "3", "--mu", "1", "--sigma", "0.1", "--width", "16", "--height", "12"]


def replace(args: list[str], option: str, value: str | None) -> list[str]:
    """``args`` with ``option``'s value replaced (or the option dropped for None)."""
    out = list(args)
    k = out.index(option)
    if value is None:
        del out[k : k + 2]
    else:
        out[k + 1] = value
    return out


def stream_file(text: str | bytes) -> Callable[[Path], list[str]]:
    """``simulate --stream FILE`` arguments with FILE holding ``text``."""

    def make(tmp: Path) -> list[str]:
        f = tmp / "stream.csv"
        if isinstance(text, bytes):
            f.write_bytes(text)
        else:
            f.write_text(text)
        return ["simulate", "--stream", str(f), "--width", "100", "--height", "50"]

    return make


def sphere_stream_file(text: str) -> Callable[[Path], list[str]]:
    """``simulate --dim 3 --stream FILE`` arguments (a box of side 16) with FILE holding
    ``text``."""

    def make(tmp: Path) -> list[str]:
        f = tmp / "stream.csv"
        f.write_text(text)
        return ["simulate", "--dim", "3", "--stream", str(f), "--width", "16", "--height", "12"]

    return make


def fixed(args: list[str]) -> Callable[[Path], list[str]]:
    return lambda tmp: list(args)


def with_file(
    name: str, text: str, args: Callable[[Path], list[str]]
) -> Callable[[Path], list[str]]:
    """Write ``text`` to ``name`` in the scratch folder, then build the arguments."""

    def make(tmp: Path) -> list[str]:
        (tmp / name).write_text(text)
        return args(tmp)

    return make


def disk_store(tmp: Path) -> list[str]:
    """Write a small sweep of disks into ``tmp/disks`` (quietly); no arguments."""
    assert cli.main([*SWEEP, "--executor", "serial", "-q", "--out", str(tmp / "disks")]) == 0
    return []


def out_of(tmp: Path) -> str:
    """An output path beside the scratch folder (it must not be created)."""
    return str(tmp.parent / "out")


SWEEP = ["sweep", "--mu", "1", "--sigma", "0,0.2", "--width", "40", "--height", "30"]
CSV4 = "mu,sigma,porosity\n1,0,0.18\n1,0.1,0.19\n1,0.2,0.19\n"
CSV_SPHERES = "mu,sigma,porosity,dim\n1,0,0.42,3\n1,0.1,0.41,3\n1,0.2,0.41,3\n1,0.3,0.4,3\n"
VALIDATE = [
    "validate",
    "--engine",
    "pymunk",
    "--mu",
    "30",
    "--sigma",
    "6",
    "--width",
    "1200",
    "--height",
    "900",
]
VALIDATE3 = [
    "validate", "--engine", "bullet", "--dim", "3", "--mu", "1", "--sigma", "0.2",
    "--width", "12", "--height", "16",
]  # fmt: skip

VALIDATE_DEM = [
    "validate", "--engine", "lammps", "--mu", "1", "--sigma", "0.2", "--width", "12",
    "--height", "4",
]  # fmt: skip

STRESS = ["stress", "--streams", "2", "--disks", "50"]


def small_folder(tmp: Path) -> Path:
    """A small simulate output folder ``tmp/pack`` (written quietly)."""
    folder = tmp / "pack"
    args = ["simulate", "--mu", "1", "--sigma", "0.2", "--width", "14", "--height", "12"]
    args += ["--seed", "1", "--no-plot", "-q", "--out", str(folder)]
    assert cli.main(args) == 0
    return folder


def animate(*extra: str, film: str = "f.gif", edit: Callable[[Path], None] | None = None):
    """``animate DIR/pack --out DIR/../FILM extra...`` on a small simulate folder."""

    def make(tmp: Path) -> list[str]:
        folder = small_folder(tmp)
        if edit is not None:
            edit(folder)
        return ["animate", str(folder), "--out", str(tmp.parent / film), *extra]

    return make


def other_seed(folder: Path) -> None:
    """Change the seed in packing.json: the replay then gives another pack."""
    meta = json.loads((folder / "packing.json").read_text())
    meta["seed"] = 2
    (folder / "packing.json").write_text(json.dumps(meta))


#: (id, arguments given the scratch folder, fragment of the one-line message)
CLI_CASES: list[tuple[str, Callable[[Path], list[str]], str]] = [
    ("simulate-mu-nan", fixed(replace(SIM, "--mu", "nan")), "--mu: must be a finite number"),
    ("simulate-mu-inf", fixed(replace(SIM, "--mu", "inf")), "--mu: must be a finite number"),
    ("simulate-mu-zero", fixed(replace(SIM, "--mu", "0")), "--mu: must be > 0"),
    ("simulate-mu-negative", fixed(replace(SIM, "--mu", "-1")), "--mu: must be > 0"),
    ("simulate-mu-text", fixed(replace(SIM, "--mu", "abc")), "'abc' is not a number"),
    ("simulate-sigma-negative", fixed(replace(SIM, "--sigma", "-0.1")), "--sigma: must be >= 0"),
    ("simulate-sigma-nan", fixed(replace(SIM, "--sigma", "nan")), "--sigma: must be a finite"),
    ("simulate-psd-impossible", fixed(replace(SIM, "--sigma", "0.5")), "mu - 2*sigma > 0"),
    ("simulate-width-zero", fixed(replace(SIM, "--width", "0")), "--width: must be > 0"),
    ("simulate-width-negative", fixed(replace(SIM, "--width", "-40")), "--width: must be > 0"),
    ("simulate-width-inf", fixed(replace(SIM, "--width", "inf")), "--width: must be a finite"),
    ("simulate-width-narrow", fixed(replace(SIM, "--width", "5")), "4 largest diameters"),
    ("simulate-height-zero", fixed(replace(SIM, "--height", "0")), "--height: must be > 0"),
    ("simulate-height-nan", fixed(replace(SIM, "--height", "nan")), "--height: must be a finite"),
    ("simulate-window-one-number", fixed([*SIM, "--window", "5"]), "expected Y0,Y1"),
    ("simulate-window-reversed", fixed([*SIM, "--window", "20,5"]), "needs Y0 < Y1"),
    ("simulate-window-below-floor", fixed([*SIM, "--window=-1,5"]), "below the floor"),
    ("simulate-window-nan", fixed([*SIM, "--window", "5,nan"]), "finite"),
    ("simulate-window-above-height", fixed([*SIM, "--window", "5,40"]), "above --height"),
    (
        "simulate-window-above-pack",
        lambda tmp: [*stream_file("x,r\n10,5\n30,5\n")(tmp), "--window", "0,45"],
        "reaches above the pack",
    ),
    (
        "simulate-max-disks-zero",
        fixed([*SIM, "--max-disks", "0"]),
        "--max-grains/--max-disks/--max-spheres: must be >= 1",
    ),
    ("simulate-seed-negative", fixed([*SIM, "--seed", "-1"]), "--seed: must be >= 0"),
    ("simulate-seed-fraction", fixed([*SIM, "--seed", "1.5"]), "'1.5' is not an integer"),
    ("simulate-law-unknown", fixed([*SIM, "--law", "gamma"]), "invalid choice"),
    ("simulate-boundary-unknown", fixed([*SIM, "--boundary", "circle"]), "invalid choice"),
    ("simulate-unknown-option", fixed([*SIM, "--colour", "red"]), "unrecognized arguments"),
    ("simulate-missing-width", fixed(replace(SIM, "--width", None)), "required: --width"),
    ("simulate-missing-mu", fixed(replace(SIM, "--mu", None)), "--mu required"),
    (
        "simulate-phi-normal-missing-sorting",
        fixed([*PHI, "--law", "phi-normal", "--d50", "2"]),
        "--law phi-normal needs --sorting",
    ),
    (
        "simulate-phi-normal-with-mu",
        fixed([*SIM, "--law", "phi-normal", "--d50", "2", "--sorting", "0.5"]),
        "is given by --d50 and --sorting, not --mu and --sigma",
    ),
    ("simulate-d50-zero", fixed([*PHI, "--d50", "0", "--sorting", "0.5"]), "--d50: must be > 0"),
    (
        "simulate-sorting-negative",
        fixed([*PHI, "--d50", "2", "--sorting", "-0.5"]),
        "--sorting: must be >= 0",
    ),
    (
        "simulate-truncation-too-wide",
        fixed([*SIM, "--law", "lognormal", "--truncation", "9"]),
        "0 < truncation <= 8",
    ),
    (
        "simulate-truncation-normal-law",
        fixed([*SIM, "--truncation", "3"]),
        "truncation is an option of the laws 'lognormal' and 'phi-normal'",
    ),
    ("simulate-unit-unknown", fixed([*SIM, "--unit", "ft"]), "--unit: invalid choice: 'ft'"),
    (
        "simulate-radius-subnormal",
        fixed([*PHI, "--mu", "1e-310", "--sigma", "0", "--width", "1e-307"]),
        "the smallest radius 1e-310 is below 2.225e-308",
    ),
    (
        "simulate-diameter-above-float-limit",
        fixed([*PHI, "--mu", "3e307", "--sigma", "0", "--width", "1.5e308"]),
        "the largest diameter 6e+307 is above 4.494e+307",
    ),
    (
        "simulate-width-beyond-scale",
        fixed(replace(replace(SIM, "--width", "1e50"), "--sigma", "0")),
        "a length of 1e+50 is more than 2**128 largest radii",
    ),
    ("unknown-command", fixed(["simulat", "--mu", "1"]), "invalid choice: 'simulat'"),
    ("no-command", fixed([]), "required: COMMAND"),
    (
        "stream-missing-file",
        lambda tmp: ["simulate", "--stream", str(tmp / "no.csv"), "--width", "9", "--height", "9"],
        "does not exist",
    ),
    (
        "stream-is-a-folder",
        lambda tmp: ["simulate", "--stream", str(tmp), "--width", "9", "--height", "9"],
        "is a folder",
    ),
    ("stream-empty", stream_file(""), "is empty"),
    ("stream-header-only", stream_file("x,r\n"), "has a header but no disks"),
    ("stream-wrong-header", stream_file("x,radius\n1,1\n"), ":1: header is 'x,radius'"),
    ("stream-truncated-row", stream_file("x,r\n10,5\n20"), ":3: 1 values, expected 2"),
    ("stream-not-a-number", stream_file("x,r\n10,5\n2o,5\n"), ":3: '2o' is not a number"),
    ("stream-nan", stream_file("x,r\n10,5\nnan,5\n"), ":3: x is 'nan'"),
    ("stream-inf", stream_file("x,r\n10,inf\n"), ":2: r is 'inf'"),
    ("stream-radius-zero", stream_file("x,r\n10,5\n20,0\n"), ":3: radius r = 0.0 must be > 0"),
    ("stream-tie-zero", stream_file("x,r,tie\n10,5,0\n"), ":2: tie = 0.0 must be +1 or -1"),
    ("stream-x-outside", stream_file("x,r\n10,5\n120,5\n"), ":3: x = 120.0 is outside"),
    ("stream-blank-line", stream_file("x,r\n10,5\n\n20,5\n"), ":3: blank line"),
    ("stream-not-utf8", stream_file(b"x,r\n\xff\xfe,1\n"), "is not UTF-8 text"),
    (
        "stream-with-mu",
        lambda tmp: [*stream_file("x,r\n10,5\n")(tmp), "--mu", "1"],
        "--mu cannot be used with --stream",
    ),
    ("stream-too-wide-disk", stream_file("x,r\n10,20\n"), "4 largest diameters"),
    # simulate --dim 3 (spheres in a box)
    ("simulate3d-walls", fixed([*SIM3, "--boundary", "walls"]), "cannot be used with --dim 3"),
    ("simulate3d-box-narrow", fixed(replace(SIM3, "--width", "8")), "box side of at least 9.6"),
    ("simulate3d-dim-unknown", fixed(replace(SIM3, "--dim", "4")), "invalid choice: 4"),
    (
        "simulate3d-max-spheres-zero",
        fixed([*SIM3, "--max-spheres", "0"]),
        "--max-spheres: must be >= 1",
    ),
    (
        "stream3d-disk-header",
        sphere_stream_file("x,r\n5,1\n"),
        ":1: header is 'x,r', expected 'x,y,r' or 'x,y,r,tie'",
    ),
    ("stream3d-header-only", sphere_stream_file("x,y,r\n"), "has a header but no spheres"),
    (
        "stream3d-tie-negative",
        sphere_stream_file("x,y,r,tie\n5,5,1,0\n5,5,1,-1\n"),
        ":3: tie = -1.0 must be a direction in radians in [0, 2 pi)",
    ),
    (
        "stream3d-y-outside",
        sphere_stream_file("x,y,r\n5,5,1\n5,20,1\n"),
        ":3: y = 20.0 is outside the box [0, 16)",
    ),
    ("stream3d-too-wide-sphere", sphere_stream_file("x,y,r\n5,5,3\n"), "at least 24"),
    ("stress-streams-zero", fixed(replace(STRESS, "--streams", "0")), "--streams: must be >= 1"),
    ("stress-streams-text", fixed(replace(STRESS, "--streams", "many")), "is not an integer"),
    ("stress-disks-zero", fixed(replace(STRESS, "--disks", "0")), "--disks: must be >= 1"),
    ("stress-disks-one", fixed(replace(STRESS, "--disks", "1")), "disks must be at least 2"),
    ("stress-seed-negative", fixed([*STRESS, "--seed", "-3"]), "--seed: must be >= 0"),
    ("stress-start-negative", fixed([*STRESS, "--start", "-1"]), "--start: must be >= 0"),
    ("stress-tol-zero", fixed([*STRESS, "--tol", "0"]), "--tol: must be > 0"),
    ("stress-tol-nan", fixed([*STRESS, "--tol", "nan"]), "--tol: must be a finite number"),
    ("stress-report-folder", lambda tmp: [*STRESS, "--report", str(tmp)], "is a folder"),
    (
        "stress-report-missing-folder",
        lambda tmp: [*STRESS, "--report", str(tmp / "no" / "r.json")],
        "does not exist",
    ),
    ("stress-unknown-option", fixed([*STRESS, "--fast"]), "unrecognized arguments: --fast"),
    # sweep
    ("sweep-empty-grid", lambda tmp: ["sweep", "--out", out_of(tmp)], "the grid is empty"),
    (
        "sweep-sigma-too-large",
        lambda tmp: [
            "sweep",
            "--mu",
            "20",
            "--sigma",
            "10",
            "--width",
            "4000",
            "--height",
            "3000",
            "--out",
            out_of(tmp),
        ],
        "sigma=10 is too large for mu=20",
    ),
    (
        "sweep-width-narrow",
        lambda tmp: [*replace(SWEEP, "--width", "5"), "--out", out_of(tmp)],
        "less than 4 largest diameters",
    ),
    (
        "sweep-mu-range-reversed",
        lambda tmp: [*replace(SWEEP, "--mu", "3:1:1"), "--out", out_of(tmp)],
        "needs step > 0 and stop >= start",
    ),
    (
        "sweep-mu-text",
        lambda tmp: [*replace(SWEEP, "--mu", "abc"), "--out", out_of(tmp)],
        "cannot read mu values",
    ),
    (
        "sweep-mu-nan",
        lambda tmp: [*replace(SWEEP, "--mu", "nan"), "--out", out_of(tmp)],
        "mu values must be finite",
    ),
    (
        "sweep-repeats-zero",
        lambda tmp: [*SWEEP, "--repeats", "0", "--out", out_of(tmp)],
        "--repeats: must be >= 1",
    ),
    (
        "sweep-height-nan",
        lambda tmp: [*replace(SWEEP, "--height", "nan"), "--out", out_of(tmp)],
        "--height: must be a finite number",
    ),
    (
        "sweep-both-domains",
        lambda tmp: [*SWEEP, "--width-per-mu", "100", "--out", out_of(tmp)],
        "not both",
    ),
    (
        "sweep-grid-missing",
        lambda tmp: ["sweep", "--grid", str(tmp / "none.toml"), "--out", out_of(tmp)],
        "no such grid file",
    ),
    (
        "sweep-grid-unreadable",
        with_file(
            "grid.toml",
            "mu = [20, 21\n",
            lambda tmp: ["sweep", "--grid", str(tmp / "grid.toml"), "--out", out_of(tmp)],
        ),
        "cannot read the TOML grid",
    ),
    (
        "sweep-grid-unknown-key",
        with_file(
            "grid.toml",
            'mu = "1"\nsigma = "0"\nwidht = 40\nheight = 30\n',
            lambda tmp: ["sweep", "--grid", str(tmp / "grid.toml"), "--out", out_of(tmp)],
        ),
        "unknown sweep key 'widht'",
    ),
    (
        "sweep-executor-unknown",
        lambda tmp: [*SWEEP, "--executor", "mpi", "--out", out_of(tmp)],
        "invalid choice: 'mpi'",
    ),
    (
        "sweep-scheduler-without-dask",
        lambda tmp: [*SWEEP, "--scheduler", "tcp://h:1", "--out", out_of(tmp)],
        "goes with --executor dask",
    ),
    (
        "sweep-dask-without-scheduler",
        lambda tmp: [*SWEEP, "--executor", "dask", "--out", out_of(tmp)],
        "needs --scheduler",
    ),
    (
        "sweep-out-is-a-file",
        with_file("taken", "x", lambda tmp: [*SWEEP, "--out", str(tmp / "taken")]),
        "is a file",
    ),
    (
        "sweep-out-foreign-folder",
        with_file("notes.txt", "mine", lambda tmp: [*SWEEP, "--out", str(tmp)]),
        "holds no sweep",
    ),
    (
        "sweep-dim-unknown",
        lambda tmp: [*SWEEP, "--dim", "4", "--out", out_of(tmp)],
        "argument --dim: invalid choice: 4",
    ),
    (
        "sweep-walls-in-3d",
        lambda tmp: [*SWEEP, "--dim", "3", "--boundary", "walls", "--out", out_of(tmp)],
        "a box of spheres is periodic in x and y",
    ),
    (
        "sweep-resume-disks-as-spheres",
        lambda tmp: [*disk_store(tmp), *SWEEP, "--dim", "3", "--out", str(tmp / "disks")],
        "holds a sweep of disks (dim 2), this one is of spheres (dim 3)",
    ),
    # fit
    ("fit-no-results", lambda tmp: ["fit", str(tmp)], "holds no sweep results"),
    (
        "fit-missing-folder",
        lambda tmp: ["fit", str(tmp / "none")],
        "no such results file or folder",
    ),
    (
        "fit-csv-no-porosity",
        with_file("results.csv", "mu,sigma\n1,0\n", lambda tmp: ["fit", str(tmp / "results.csv")]),
        "lacks the column 'porosity'",
    ),
    (
        "fit-csv-not-a-number",
        with_file(
            "results.csv",
            "mu,sigma,porosity\n1,0,abc\n",
            lambda tmp: ["fit", str(tmp / "results.csv")],
        ),
        "porosity = 'abc' is not a number",
    ),
    (
        "fit-csv-ragged",
        with_file(
            "results.csv",
            "mu,sigma,porosity\n1,0\n",
            lambda tmp: ["fit", str(tmp / "results.csv")],
        ),
        "wrong number of fields",
    ),
    (
        "fit-too-few-points",
        with_file("results.csv", CSV4, lambda tmp: ["fit", str(tmp / "results.csv")]),
        "at least 4 points",
    ),
    (
        "fit-s-min-nan",
        with_file(
            "results.csv", CSV4, lambda tmp: ["fit", str(tmp / "results.csv"), "--s-min", "nan"]
        ),
        "--s-min: must be a finite",
    ),
    (
        "fit-boundary-unknown",
        lambda tmp: ["fit", str(tmp), "--boundary", "round"],
        "invalid choice: 'round'",
    ),
    # plot
    ("plot-no-results", lambda tmp: ["plot", str(tmp)], "holds no sweep results"),
    (
        "plot-too-few-scenes",
        with_file("results.csv", CSV4, lambda tmp: ["plot", str(tmp)]),
        "the figures need at least 4",
    ),
    (
        "plot-beside-from-disks",
        with_file("results.csv", CSV4, lambda tmp: ["plot", str(tmp), "--beside", str(tmp)]),
        "--beside draws a study of spheres beside one of disks",
    ),
    (
        "plot-spheres-csv-without-box",
        with_file("results.csv", CSV_SPHERES, lambda tmp: ["plot", str(tmp / "results.csv")]),
        "a results.csv of spheres does not record the box",
    ),
    (
        "plot-s-too-large",
        with_file("results.csv", CSV4, lambda tmp: ["plot", str(tmp), "--s", "0.6"]),
        "sigma/mu = 0.6 is not below 0.5",
    ),
    (
        "plot-profile-s-text",
        with_file("results.csv", CSV4, lambda tmp: ["plot", str(tmp), "--profile-s", "a,b"]),
        "cannot read --profile-s values",
    ),
    # validate
    (
        "validate-engine-unknown",
        lambda tmp: [*replace(VALIDATE, "--engine", "box2d"), "--out", out_of(tmp)],
        "box2d",
    ),
    ("validate-dt-zero", lambda tmp: [*VALIDATE, "--dt", "0", "--out", out_of(tmp)], "dt"),
    (
        "validate-friction-negative",
        lambda tmp: [*VALIDATE, "--friction", "-1", "--out", out_of(tmp)],
        "friction",
    ),
    (
        "validate-seeds-reversed",
        lambda tmp: [*VALIDATE, "--seeds", "5-2", "--out", out_of(tmp)],
        "5-2",
    ),
    (
        "validate-width-narrow",
        lambda tmp: [*replace(VALIDATE, "--width", "100"), "--out", out_of(tmp)],
        "4 largest diameters",
    ),
    (
        "validate-settle-unknown",
        lambda tmp: [*VALIDATE, "--settle", "melted", "--out", out_of(tmp)],
        "invalid choice: 'melted'",
    ),
    (
        "validate-freeze-depth-negative",
        lambda tmp: [
            *VALIDATE,
            "--settle",
            "collective",
            "--freeze-depth",
            "-1",
            "--out",
            out_of(tmp),
        ],
        "freeze_depth",
    ),
    (
        "validate-freeze-depth-frozen",
        lambda tmp: [
            *VALIDATE,
            "--settle",
            "frozen",
            "--freeze-depth",
            "4",
            "--out",
            out_of(tmp),
        ],
        "--settle collective",
    ),
    (
        "validate-hold-time-negative",
        lambda tmp: [
            *VALIDATE,
            "--settle",
            "collective",
            "--hold-time",
            "-1",
            "--out",
            out_of(tmp),
        ],
        "give a finite hold time >= 0",
    ),
    (
        "validate-hold-time-frozen",
        lambda tmp: [*VALIDATE, "--hold-time", "50", "--out", out_of(tmp)],
        "--hold-time only applies to collective settling",
    ),
    (
        "validate-bullet-without-dim",
        lambda tmp: [*replace(VALIDATE, "--engine", "bullet"), "--out", out_of(tmp)],
        "add --dim 3",
    ),
    (
        "validate-pymunk-dim3",
        lambda tmp: [*VALIDATE, "--dim", "3", "--out", out_of(tmp)],
        "replays disks",
    ),
    (
        "validate-bullet-erp-zero",
        lambda tmp: [*VALIDATE3, "--erp", "0", "--out", out_of(tmp)],
        "erp",
    ),
    (
        "validate-mujoco-without-dim",
        lambda tmp: [*replace(VALIDATE, "--engine", "mujoco"), "--out", out_of(tmp)],
        "--engine mujoco replays spheres (dim 3); add --dim 3",
    ),
    (
        "validate-mujoco-one-substep",
        lambda tmp: [
            *replace(VALIDATE3, "--engine", "mujoco"),
            "--substeps",
            "1",
            "--out",
            out_of(tmp),
        ],
        "shorter than two steps",
    ),
    (
        "validate-mujoco-collective",
        lambda tmp: [
            *replace(VALIDATE3, "--engine", "mujoco"),
            "--settle",
            "collective",
            "--out",
            out_of(tmp),
        ],
        "no collective settling",
    ),
    (
        "validate-dim3-walls",
        lambda tmp: [*VALIDATE3, "--boundary", "walls", "--out", out_of(tmp)],
        "cannot be used with --dim 3",
    ),
    (
        "validate-lammps-friction-negative",
        lambda tmp: [*VALIDATE_DEM, "--friction", "-1", "--out", out_of(tmp)],
        "give a friction >= 0",
    ),
    (
        "validate-lammps-rolling-friction-negative",
        lambda tmp: [*VALIDATE_DEM, "--rolling-friction", "-0.1", "--out", out_of(tmp)],
        "give a rolling friction >= 0",
    ),
    (
        "validate-lammps-restitution-zero",
        lambda tmp: [*VALIDATE_DEM, "--restitution", "0", "--out", out_of(tmp)],
        "give a restitution in (0, 1]",
    ),
    (
        "validate-lammps-restitution-above-one",
        lambda tmp: [*VALIDATE_DEM, "--restitution", "1.5", "--out", out_of(tmp)],
        "give a restitution in (0, 1]",
    ),
    (
        "validate-lammps-rate-zero",
        lambda tmp: [*VALIDATE_DEM, "--settle", "rain", "--rate", "0", "--out", out_of(tmp)],
        "give a finite rate > 0",
    ),
    (
        "validate-lammps-rate-without-rain",
        lambda tmp: [*VALIDATE_DEM, "--rate", "0.1", "--out", out_of(tmp)],
        "--rate only applies to --settle rain",
    ),
    (
        "validate-lammps-set-unknown",
        lambda tmp: [*VALIDATE_DEM, "--set", "colour=red", "--out", out_of(tmp)],
        "unknown lammps parameter(s) colour",
    ),
    (
        "validate-set-malformed",
        lambda tmp: [*VALIDATE_DEM, "--set", "oops", "--out", out_of(tmp)],
        "give NAME=VALUE",
    ),
    (
        "validate-rain-pymunk",
        lambda tmp: [*VALIDATE, "--settle", "rain", "--out", out_of(tmp)],
        "--settle rain is the lammps engine's",
    ),
    # export
    (
        "export-missing-pack",
        lambda tmp: [
            "export",
            str(tmp / "none"),
            "--to",
            "vtk",
            "--out",
            str(tmp.parent / "p.vtu"),
        ],
        "none",
    ),
    (
        "export-unknown-format",
        lambda tmp: ["export", str(tmp), "--to", "gif", "--out", str(tmp.parent / "p.gif")],
        "invalid choice: 'gif'",
    ),
    (
        "export-resolution-zero",
        lambda tmp: [
            "export",
            str(tmp),
            "--to",
            "image",
            "--resolution",
            "0",
            "--out",
            str(tmp.parent / "p.png"),
        ],
        "--resolution",
    ),
    (
        "export-extension-mismatch",
        lambda tmp: ["export", str(tmp), "--to", "vtk", "--out", str(tmp.parent / "p.png")],
        ".png",
    ),
    # animate
    ("animate-speed-negative", animate("--speed", "-5"), "argument --speed: must be > 0"),
    ("animate-speed-zero", animate("--speed", "0"), "argument --speed: must be > 0"),
    ("animate-fps-nan", animate("--fps", "nan"), "argument --fps: must be a finite number"),
    ("animate-unknown-extension", animate(film="f.avi"), "unknown film format '.avi'"),
    (
        "animate-missing-folder",
        lambda tmp: ["animate", str(tmp / "none"), "--out", str(tmp.parent / "f.gif")],
        "none does not exist",
    ),
    (
        "animate-not-an-output-folder",
        lambda tmp: ["animate", str(tmp), "--out", str(tmp.parent / "f.gif")],
        "holds neither packing.json (simulate) nor comparison.json (validate)",
    ),
    (
        "animate-turntable-on-disks",
        animate("--turntable"),
        "--turntable applies to packs of spheres",
    ),
    ("animate-seed-on-simulate", animate("--seed", "3"), "--seed applies to validate folders"),
    ("animate-size-tiny", animate("--size", "8"), "--size 8 is too small"),
    ("animate-replay-differs", animate(edit=other_seed), "does not give its pack"),
    (
        "animate-out-exists",
        with_file(
            "old.gif", "GIF89a", lambda tmp: ["animate", str(tmp), "--out", str(tmp / "old.gif")]
        ),
        "old.gif exists; pass --force to replace it",
    ),
    # analyze
    ("analyze-disk-pack", lambda tmp: ["analyze", disk_pack(tmp)], "a pack of disks"),
    (
        "analyze-resolution-low",
        lambda tmp: ["analyze", str(tmp), "--resolution", "2"],
        "at least 4 voxels per mean radius",
    ),
    (
        "analyze-directions-bad",
        lambda tmp: ["analyze", str(tmp), "--directions", "xw"],
        "directions must be letters among x, y, z",
    ),
    (
        "analyze-solver-unknown",
        lambda tmp: ["analyze", str(tmp), "--solver", "lbm,fem"],
        "solvers must be among lbm, network",
    ),
]


def disk_pack(tmp: Path) -> str:
    """A pack of disks written into ``tmp/pack``; its path."""
    folder = write_pack(tmp / "pack", hand_pack([5.0, 15.0], [1.0, 1.0], [1.0, 1.0]))
    return str(folder)


@pytest.mark.parametrize(("case", "make", "fragment"), CLI_CASES, ids=[c[0] for c in CLI_CASES])
def test_cli_rejects_bad_input_in_one_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    case: str,
    make: Callable[[Path], list[str]],
    fragment: str,
) -> None:
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    args = make(scratch)
    before = sorted(p.name for p in scratch.iterdir())
    if args and args[0] == "simulate":
        args = [*args, "--out", str(tmp_path / "out"), "--no-plot"]
    assert cli.main(args) == 2
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert lines[0].startswith("porepack: error: "), lines[0]
    assert fragment in lines[0], lines[0]
    assert captured.out == ""
    assert not (tmp_path / "out").exists()  # nothing written
    assert sorted(p.name for p in scratch.iterdir()) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scratch"]


def test_cli_bad_input_after_depositing_keeps_the_old_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """An error found only after the deposition (a window above the pack) changes nothing."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "packing.csv").write_text("x,y,r\n1,1,1\n")
    stream = tmp_path / "s.csv"
    stream.write_text("x,r\n10,5\n30,5\n")
    args = [
        "simulate",
        "--stream",
        str(stream),
        "--width",
        "100",
        "--height",
        "50",
        "--window",
        "0,45",
        "--out",
        str(out),
        "--force",
    ]
    assert cli.main(args) == 2
    assert "reaches above the pack" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == ["packing.csv"]
    assert (out / "packing.csv").read_text() == "x,y,r\n1,1,1\n"


# ------------------------------------------------------------------------- Python API

NAN, INF = float("nan"), float("inf")
GOOD = {"mu": 1.0, "sigma": 0.2, "width": 40.0, "height": 30.0, "seed": 0}


def sim(**changes: Any) -> Callable[[], object]:
    return lambda: porepack.simulate(**(GOOD | changes))


def seq(x: Any, r: Any, tie: Any = None, **kw: Any) -> Callable[[], object]:
    args = {"width": 40.0, "height": 10.0} | kw
    return lambda: porepack.deposit_sequence(x, r, tie, **args)


def small_pack() -> Packing:
    return porepack.simulate(mu=1.0, sigma=0.2, width=40.0, height=30.0, seed=1)


STREAM = ParticleStream(seed=1, psd=WeightedNormalPSD(1.0, 0.2), domain=40.0)


def _mujoco_config(**params: object) -> object:
    from porepack.engines.mujoco_replay import MujocoConfig

    return MujocoConfig(**params)  # type: ignore[arg-type]


#: (id, the call, fragment of the InputError message)
API_CASES: list[tuple[str, Callable[[], object], str]] = [
    ("api-simulate-mu-nan", sim(mu=NAN), "mu must be finite"),
    ("api-simulate-mu-inf", sim(mu=INF), "mu must be finite"),
    ("api-simulate-mu-zero", sim(mu=0.0), "mu > 0"),
    ("api-simulate-mu-negative", sim(mu=-1.0), "mu > 0"),
    ("api-simulate-mu-text", sim(mu="1"), "mu must be a real number"),
    ("api-simulate-sigma-negative", sim(sigma=-0.1), "sigma >= 0"),
    ("api-simulate-sigma-nan", sim(sigma=NAN), "sigma must be finite"),
    ("api-simulate-psd-impossible", sim(sigma=0.5), "mu - 2*sigma > 0"),
    ("api-simulate-law-unknown", sim(law="gamma"), "law must be one of"),
    ("api-simulate-width-zero", sim(width=0.0), "width must be positive"),
    ("api-simulate-width-nan", sim(width=NAN), "width must be finite"),
    ("api-simulate-width-narrow", sim(width=11.0), "4 largest diameters"),
    ("api-simulate-height-negative", sim(height=-1.0), "height must be positive"),
    ("api-simulate-height-inf", sim(height=INF), "height must be finite"),
    ("api-simulate-seed-negative", sim(seed=-1), "seed must be a non-negative integer"),
    ("api-simulate-seed-bool", sim(seed=True), "seed must be a non-negative integer"),
    ("api-simulate-boundary-unknown", sim(boundary="sticky"), "unknown boundary"),
    ("api-simulate-max-disks-zero", sim(max_grains=0), "max_grains must be at least 1"),
    ("api-simulate-max-disks-fraction", sim(max_grains=2.5), "max_grains must be a positive"),
    ("api-sequence-x-nan", seq([1.0, NAN], [1.0, 1.0]), "non-finite x or r"),
    ("api-sequence-r-inf", seq([1.0], [INF]), "non-finite x or r"),
    ("api-sequence-r-zero", seq([1.0, 5.0], [1.0, 0.0]), "radii must be positive"),
    ("api-sequence-r-negative", seq([1.0], [-1.0]), "radii must be positive"),
    ("api-sequence-x-outside", seq([1.0, 40.0], [1.0, 1.0]), "outside [0, 40)"),
    ("api-sequence-x-negative", seq([-0.5], [1.0]), "outside [0, 40)"),
    ("api-sequence-empty", seq([], []), "the sequence is empty"),
    ("api-sequence-lengths", seq([1.0, 2.0], [1.0]), "one length"),
    ("api-sequence-not-numbers", seq(["a"], [1.0]), "arrays of real numbers"),
    ("api-sequence-tie-zero", seq([1.0], [1.0], [0]), "tie must hold +1 or -1"),
    ("api-sequence-too-wide-disk", seq([1.0], [20.0]), "4 largest diameters"),
    ("api-sequence-width-inf", seq([1.0], [1.0], width=INF), "width must be finite"),
    ("api-sequence-cell-width-nan", seq([1.0], [1.0], cell_width=NAN), "cell_width"),
    ("api-sequence-cell-width-negative", seq([1.0], [1.0], cell_width=-2.0), "cell_width"),
    ("api-stream-height-nan", lambda: porepack.deposit_stream(STREAM, height=NAN), "height"),
    (
        "api-stream-boundary",
        lambda: ParticleStream(seed=1, psd=STREAM.psd, domain=Strip(40.0, "x")),  # type: ignore[arg-type]
        "unknown boundary",
    ),
    (
        "api-stream-domain-type",
        lambda: ParticleStream(seed=1, psd=STREAM.psd, domain="periodic"),  # type: ignore[arg-type]
        "domain must be a Strip or a strip width",
    ),
    (
        "api-particle-stream-width-nan",
        lambda: ParticleStream(seed=1, psd=WeightedNormalPSD(1.0, 0.2), domain=NAN),
        "width must be a finite number",
    ),
    (
        "api-particle-stream-seed",
        lambda: ParticleStream(seed=-2, psd=STREAM.psd, domain=40.0),
        "seed must be a non-negative integer",
    ),
    ("api-particle-stream-take", lambda: STREAM.take(-1, 5), "start and count must be >= 0"),
    ("api-psd-weighted-impossible", lambda: WeightedNormalPSD(20.0, 10.0), "mu - 2*sigma > 0"),
    ("api-psd-truncated-nan", lambda: TruncatedNormalPSD(NAN, 1.0), "mu must be finite"),
    ("api-psd-make-unknown", lambda: make_psd("gamma", 1.0, 0.1), "law must be one of"),
    ("api-strip-width-zero", lambda: Strip(0.0), "width must be positive"),
    ("api-strip-boundary", lambda: Strip(10.0, "x"), "unknown boundary"),  # type: ignore[arg-type]
    ("api-porosity-window-nan", lambda: porosity(small_pack(), (NAN, 5.0)), "must be finite"),
    ("api-porosity-window-reversed", lambda: porosity(small_pack(), (9.0, 5.0)), "y0 < y1"),
    (
        "api-porosity-window-below-floor",
        lambda: porosity(small_pack(), (-1.0, 5.0)),
        "below the floor",
    ),
    (
        "api-porosity-window-above-pack",
        lambda: porosity(small_pack(), (5.0, 1e3)),
        "reaches above the pack",
    ),
    (
        "api-porosity-window-malformed",
        lambda: porosity(small_pack(), (5.0,)),  # type: ignore[arg-type]
        "window must be two numbers",
    ),
    (
        "api-porosity-too-shallow",
        lambda: porosity(porepack.simulate(mu=1.0, sigma=0.0, width=40.0, height=3.0)),
        "too shallow",
    ),
    (
        "api-profile-thickness-zero",
        lambda: porosity_profile(small_pack(), 0.0),
        "slice thickness must be a positive number",
    ),
    ("api-stress-config-streams", lambda: StressConfig(streams=0), "streams must be at least 1"),
    ("api-stress-config-tol", lambda: StressConfig(tol=NAN), "tol must be finite"),
    ("api-analyze-resolution-low", lambda: AnalysisConfig(resolution=3), "at least 4 voxels"),
    (
        "api-analyze-closed-window",
        lambda: check_open(np.zeros((4, 4, 4), dtype=bool), 2),
        "no connected pore path across the window in z",
    ),
    (
        "api-analyze-disk-pack",
        lambda: analyze(hand_pack([5.0, 15.0], [1.0, 1.0], [1.0, 1.0])),
        "analyze takes a pack of spheres",
    ),
    ("api-mujoco-cone-unknown", lambda: _mujoco_config(cone="round"), "use one of elliptic"),
    (
        "api-sweep-dim-unknown",
        lambda: SweepConfig(combinations=((1.0, 0.0),), width=40.0, height=30.0, dim=4),
        "dim must be 2 (disks) or 3 (spheres)",
    ),
]


@pytest.mark.parametrize(("case", "call", "fragment"), API_CASES, ids=[c[0] for c in API_CASES])
def test_python_api_rejects_bad_input(
    case: str, call: Callable[[], object], fragment: str
) -> None:
    with pytest.raises(InputError) as info:
        call()
    message = str(info.value)
    assert fragment in message, message
    assert "\n" not in message


# ------------------------------------------------------------------------ malformed files


def write_pack(folder: Path, packing: Packing) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    sha = pio.write_packing_csv(folder / pio.CSV_NAME, packing)
    meta = pio.packing_metadata(
        packing, window=(2.0, 10.0), porosity=0.2, seconds=0.0, extra={"csv_sha256": sha}
    )
    pio.write_json(folder / pio.JSON_NAME, meta)
    return folder


def hand_pack(x: list[float], y: list[float], r: list[float]) -> Packing:
    n = len(x)
    return Packing(
        x=np.array(x),
        y=np.array(y),
        r=np.array(r),
        support=np.full((n, 2), NONE),
        width=40.0,
        height=30.0,
    )


def mangle_csv(edit: Callable[[list[str]], list[str]]) -> Callable[[Path], None]:
    def apply(folder: Path) -> None:
        f = folder / pio.CSV_NAME
        f.write_text("\n".join(edit(f.read_text().splitlines())) + "\n")

    return apply


def mangle_json(edit: Callable[[dict[str, Any]], object]) -> Callable[[Path], None]:
    def apply(folder: Path) -> None:
        f = folder / pio.JSON_NAME
        meta = json.loads(f.read_text())
        f.write_text(json.dumps(edit(meta)))

    return apply


def edit_unchecked(edit: Callable[[list[str]], list[str]]) -> Callable[[Path], None]:
    """Edit the CSV of a folder whose JSON records no checksum (a table from elsewhere)."""

    def apply(folder: Path) -> None:
        mangle_json(drop("csv_sha256"))(folder)
        mangle_csv(edit)(folder)

    return apply


def drop(key: str) -> Callable[[dict[str, Any]], dict[str, Any]]:
    return lambda m: {k: v for k, v in m.items() if k != key}


def setting(key: str, value: object) -> Callable[[dict[str, Any]], dict[str, Any]]:
    return lambda m: m | {key: value}


def text(folder: Path, name: str, content: str) -> None:
    (folder / name).write_text(content)


#: (id, how to damage a sound pack folder, fragment of the message, check=True needed)
FILE_CASES: list[tuple[str, Callable[[Path], None], str, bool]] = [
    (
        "file-csv-truncated-row",
        mangle_csv(lambda ls: [*ls[:-1], ls[-1].rsplit(",", 1)[0]]),
        "values, expected 3",
        False,
    ),
    ("file-csv-truncated-rows", mangle_csv(lambda ls: ls[:-3]), "the files are truncated", False),
    (
        "file-csv-cut-mid-number",
        lambda f: (f / pio.CSV_NAME).write_text((f / pio.CSV_NAME).read_text()[:-7] + "\n"),
        "does not match the checksum",
        False,
    ),
    (
        "file-csv-edited-value",
        mangle_csv(lambda ls: [*ls[:2], "1.5," + ls[2].split(",", 1)[1], *ls[3:]]),
        "does not match the checksum",
        False,
    ),
    (
        "file-csv-from-another-run",
        lambda f: pio.write_packing_csv(
            f / pio.CSV_NAME,
            porepack.simulate(
                mu=1.0, sigma=0.2, width=40.0, height=30.0, seed=2, max_grains=small_pack().n
            ),
        ),
        "does not match the checksum",
        False,
    ),
    (
        "file-json-checksum-not-text",
        mangle_json(setting("csv_sha256", 12)),
        "'csv_sha256' must be a string",
        False,
    ),
    (
        "file-csv-nan",
        mangle_csv(lambda ls: [ls[0], "nan" + ls[1][ls[1].index(",") :], *ls[2:]]),
        ":2: x is 'nan'",
        False,
    ),
    (
        "file-csv-inf-radius",
        mangle_csv(lambda ls: [*ls[:2], ls[2].rsplit(",", 1)[0] + ",inf", *ls[3:]]),
        ":3: r is 'inf'",
        False,
    ),
    (
        "file-csv-negative-radius",
        mangle_csv(lambda ls: [*ls[:2], ls[2].rsplit(",", 1)[0] + ",-1", *ls[3:]]),
        "is not positive",
        False,
    ),
    ("file-csv-wrong-header", mangle_csv(lambda ls: ["x,y", *ls[1:]]), ":1: header", False),
    ("file-csv-empty", lambda f: text(f, pio.CSV_NAME, ""), "is empty", False),
    ("file-csv-missing", lambda f: (f / pio.CSV_NAME).unlink(), "does not exist", False),
    ("file-json-missing", lambda f: (f / pio.JSON_NAME).unlink(), "does not exist", False),
    (
        "file-json-invalid",
        lambda f: text(f, pio.JSON_NAME, '{"width": 40,'),
        "not valid JSON",
        False,
    ),
    (
        "file-json-not-object",
        lambda f: text(f, pio.JSON_NAME, "[]"),
        "expected a JSON object",
        False,
    ),
    *[
        (f"file-json-missing-{key}", mangle_json(drop(key)), f"missing key '{key}'", False)
        for key in ("width", "height", "boundary", "seed", "stop", "n_disks", "psd")
    ],
    (
        "file-json-width-nan",
        lambda f: text(
            f,
            pio.JSON_NAME,
            (f / pio.JSON_NAME).read_text().replace('"width": 40.0', '"width": NaN'),
        ),
        "'width' must be a finite number",
        False,
    ),
    ("file-json-width-zero", mangle_json(setting("width", 0)), "'width' must be positive", False),
    (
        "file-json-height-negative",
        mangle_json(setting("height", -3.0)),
        "'height' must be positive",
        False,
    ),
    (
        "file-json-boundary-unknown",
        mangle_json(setting("boundary", "circle")),
        "unknown boundary",
        False,
    ),
    (
        "file-json-stop-unknown",
        mangle_json(setting("stop", "tired")),
        "unknown stop reason",
        False,
    ),
    (
        "file-json-n-disks-text",
        mangle_json(setting("n_disks", "many")),
        "'n_disks' must be",
        False,
    ),
    (
        "file-json-bad-psd",
        mangle_json(setting("psd", {"law": "weighted-normal", "mu": 1.0, "sigma": 0.7})),
        "bad 'psd'",
        False,
    ),
    (
        "file-overlapping-disks",
        edit_unchecked(lambda ls: [*ls[:2], ls[1], *ls[3:]]),
        "disks 0 and 1 (lines 2 and 3) overlap",
        True,
    ),
    (
        "file-disk-outside-strip",
        edit_unchecked(lambda ls: [ls[0], "45.0" + ls[1][ls[1].index(",") :], *ls[2:]]),
        ":2: x = 45.0 is outside",
        True,
    ),
    (
        "file-disk-below-floor",
        edit_unchecked(
            lambda ls: [ls[0], ls[1].split(",")[0] + ",0.5," + ls[1].split(",")[2], *ls[2:]]
        ),
        "reaches below the floor",
        True,
    ),
]


@pytest.mark.parametrize(
    ("case", "damage", "fragment", "strict"), FILE_CASES, ids=[c[0] for c in FILE_CASES]
)
def test_malformed_pack_files_are_rejected(
    tmp_path: Path, case: str, damage: Callable[[Path], None], fragment: str, strict: bool
) -> None:
    folder = write_pack(tmp_path / "run", small_pack())
    assert pio.read_packing(folder, check=True).n > 10  # sound before the damage
    damage(folder)
    with pytest.raises(InputError) as info:
        pio.read_packing(folder, check=True)
    message = str(info.value)
    assert fragment in message, message
    assert "\n" not in message
    if strict:  # only the invariant check finds these
        assert pio.read_packing(folder).n == small_pack().n


def test_a_sound_pack_passes_the_read_check(tmp_path: Path) -> None:
    p = small_pack()
    q = pio.read_packing(write_pack(tmp_path, p), check=True)
    assert np.array_equal(q.x, p.x) and np.array_equal(q.y, p.y)


def test_overlap_tolerance_of_the_read_check(tmp_path: Path) -> None:
    # two unit disks 2 - 1e-6 apart overlap by 1e-6 of the radius
    folder = write_pack(tmp_path, hand_pack([10.0, 12.0 - 1e-6], [1.0, 1.0], [1.0, 1.0]))
    with pytest.raises(InputError, match=r"disks 0 and 1 .* overlap by 1e-06"):
        pio.read_packing(folder, check=True)
    assert pio.read_packing(folder, check=True, overlap_tol=1e-5).n == 2


def test_check_packing_reports_non_finite_disks_instead_of_crashing() -> None:
    """check_packing used to crash in the KD-tree on a NaN coordinate."""
    p = hand_pack([10.0, 12.0, 20.0], [1.0, 1.0, math.nan], [1.0, 1.0, 1.0])
    check = check_packing(p)
    assert check.outside.tolist() == [2]
    assert not check.ok()


# --------------------------------------------------------------------------- the docs


def test_the_docs_table_lists_every_case() -> None:
    table = DOCS.read_text()
    ids = set(re.findall(r"`([a-z0-9_-]+)`", table))
    cases = [c[0] for c in CLI_CASES] + [c[0] for c in API_CASES] + [c[0] for c in FILE_CASES]
    missing = [c for c in cases if c not in ids]
    assert missing == [], f"docs/bad-input.md lacks the cases {missing}"
