"""Regression tests of the MuJoCo engine against the sphere rule, and ``validate --engine mujoco``.

The tolerance comes from the block "test" of ``python validation/engine3d/campaign.py
--jobs 2 --engine mujoco``: the same geometry as below (mu = 1, s = 0.1, box 10, height
14, default MujocoConfig), 12 seeds, which gave a porosity difference MuJoCo - native of
mean -0.0075 and standard deviation 0.0118 over seeds
(validation/engine3d-mujoco/summary.json). The test guards against a change of the
engine that moves the porosity by more than three standard errors of two seeds.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from porepack.cli import app as cli
from porepack.domain import Box
from porepack.engines.mujoco_replay import MujocoEngine
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.crosscheck import aggregate, crosscheck_seed

pytest.importorskip("mujoco")

PSD = WeightedNormalPSD(1.0, 0.1, weight_exponent=3)
WIDTH, HEIGHT = 10.0, 14.0
SEEDS = (0, 1)
#: measured by the campaign's block "test" (see the module docstring)
DIFF_MEAN = -0.0075
DIFF_SD = 0.0118
#: the mean of two seeds lies within 3 standard errors of the measured mean
POROSITY_TOL = 3.0 * DIFF_SD / math.sqrt(len(SEEDS))


@pytest.fixture(scope="module")
def rows() -> list[object]:
    engine = MujocoEngine()
    return [
        crosscheck_seed(ParticleStream(seed, PSD, Box(WIDTH)), engine, height=HEIGHT)[0]
        for seed in SEEDS
    ]


def test_mujoco_agrees_with_the_rule_within_the_measured_spread(rows: list[object]) -> None:
    agg = aggregate(rows)  # type: ignore[arg-type]
    assert abs(agg.difference_mean - DIFF_MEAN) <= POROSITY_TOL
    assert agg.unsettled == 0
    assert agg.overlap_max < 0.01
    assert agg.union_bias_max == 0.0


def test_validate_engine_mujoco_writes_the_table_the_files_and_the_pictures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "val"
    argv = [
        "validate", "--engine", "mujoco", "--dim", "3", "--mu", "1", "--sigma", "0.1",
        "--width", "10", "--height", "7", "--window", "2,4", "--out", str(out),
        "--no-progress",
    ]  # fmt: skip
    assert cli.main(argv) == 0
    text = capsys.readouterr().out
    assert "spheres per second" in text and "1 seeds" in text
    for name in ("comparison.csv", "comparison.json", "comparison.png"):
        assert (out / name).is_file()
    for pack in ("native", "mujoco"):
        for name in ("packing.csv", "packing.json", "section.png", "top.png"):
            assert (out / "seed-0" / pack / name).is_file(), (pack, name)
    record = json.loads((out / "comparison.json").read_text())
    assert record["dim"] == 3 and record["engine"] == "mujoco"
    assert record["engine_config"]["cone"] == "elliptic"
    meta = json.loads((out / "seed-0" / "mujoco" / "packing.json").read_text())
    assert meta["porosity_method"] == "caps-minus-lenses"
