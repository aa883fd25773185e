"""Collective settling (``docs/collective-design.md``): the pymunk option, the displacement
statistics and ``porepack validate --settle collective``."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pymunk")
pytest.importorskip("shapely")

from porepack.cli import app as cli
from porepack.domain import Box
from porepack.engines.base import EngineRun
from porepack.engines.native.deposition import deposit_sequence
from porepack.engines.pymunk_replay import PymunkConfig, PymunkEngine
from porepack.errors import InputError
from porepack.packing import NONE, Packing
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.settling import (
    aggregate_settling,
    bulk_displacements,
    compare_settling,
    displacement_stats,
    displacements,
    frozen_twin,
    settling_seed,
)

COLLECTIVE = PymunkEngine(PymunkConfig(settle="collective"))
FROZEN = PymunkEngine(PymunkConfig())


def _drop(
    engine: PymunkEngine, x: list[float], *, width: float = 20.0, boundary: str = "periodic"
):
    return engine.replay_sequence(
        np.array(x), np.ones(len(x)), width=width, height=50.0, boundary=boundary
    )


# --- the config -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("params", "fragment"),
    [
        ({"settle": "melted"}, "settle = 'melted' is invalid; give 'frozen' or 'collective'"),
        ({"settle": "collective", "freeze_depth": -1.0}, "freeze_depth = -1.0 is invalid"),
        ({"freeze_depth": 0.0}, "give a freeze depth > 0 (or inf)"),
        ({"freeze_depth": math.nan}, "freeze_depth = nan is invalid"),
        ({"freeze_depth": "4"}, "freeze_depth must be a number"),
        ({"hold_time": -1.0}, "give a finite hold time >= 0"),
        ({"hold_time": math.inf}, "hold_time = inf is invalid"),
        ({"settle": "collective", "substeps": 0}, "substeps must be at least 1 (got 0)"),
    ],
)
def test_config_rejects_bad_settle_and_freeze_depth(params, fragment):
    with pytest.raises(InputError, match="pymunk parameter") as err:
        PymunkConfig(**params)
    assert fragment in str(err.value)
    assert "\n" not in str(err.value)


def test_config_defaults_and_record():
    cfg = PymunkConfig()
    assert (cfg.settle, cfg.freeze_depth) == ("frozen", 1.0)
    d = PymunkConfig(settle="collective", freeze_depth=math.inf).to_dict()
    assert d["settle"] == "collective" and d["freeze_depth"] is None
    json.dumps(d)


def test_solver_defaults_follow_the_settle_mode():
    """Frozen replays keep the solver they were measured with; a collective band gets
    the finer one under which a pile at rest stays put (SOLVER_DEFAULTS)."""
    assert PymunkConfig().solver == (2, 10)
    assert PymunkConfig(settle="collective").solver == (8, 20)
    cfg = PymunkConfig(settle="collective", substeps=4)
    assert cfg.solver == (4, 20) and cfg.to_dict()["substeps"] == 4
    assert PymunkConfig(settle="collective").to_dict()["iterations"] == 20
    assert PymunkConfig(**PymunkConfig(settle="collective").to_dict()).solver == (8, 20)


def test_a_whole_pile_left_dynamic_stays_put():
    """Every disk of an s = 0.35 pack stays dynamic (freeze depth inf); held 50 time units
    with nothing dropped, no disk moves by 1e-3 r (validation/collective/stay_put.py
    measures 1e-4 r at most on 113-disk packs). The solver that the old collective default
    used, (2, 10), lets this pile creep by 0.13 r (and leaves 12 of 41 drops unsettled)."""
    stream = ParticleStream(0, WeightedNormalPSD(1.0, 0.35), 14.0)
    cfg = PymunkConfig(settle="collective", freeze_depth=math.inf, hold_time=50.0)
    run = PymunkEngine(cfg).replay(stream, height=10.0)
    assert run.unsettled.size == 0
    assert run.info["hold_grains"] == run.packing.n  # nothing was frozen
    assert run.info["hold_creep_max"] < 1e-3
    assert 0.0 <= run.info["hold_creep_median"] <= run.info["hold_creep_max"]


def test_no_hold_no_creep_record():
    run = _drop(COLLECTIVE, [10.0, 10.3])
    assert "hold_creep_max" not in run.info
    held = _drop(PymunkEngine(PymunkConfig(settle="collective", hold_time=5.0)), [10.0, 10.3])
    assert held.info["hold_grains"] == 2 and held.info["hold_creep_max"] < 1e-3


def test_frozen_mode_is_unchanged_bit_for_bit():
    """``settle="frozen"`` with any freeze depth is the replay of docs/validation.md."""
    stream = ParticleStream(2, WeightedNormalPSD(1.0, 0.2), 14.0)
    a = FROZEN.replay(stream, height=8.0)
    b = PymunkEngine(PymunkConfig(settle="frozen", freeze_depth=7.0)).replay(stream, height=8.0)
    assert a.rest_centres is None and b.rest_centres is None
    for name in ("x", "y", "r"):
        assert np.array_equal(getattr(a.packing, name), getattr(b.packing, name))
    assert np.all(displacements(a) == 0.0)


# --- hand-built scenes ------------------------------------------------------------------


def test_a_disk_landing_on_a_loose_disk_pushes_it_sideways():
    """Disk 1 lands 0.3 r off the top of disk 0 lying on the floor and rolls off to the
    right; in collective mode it pushes disk 0 to the left (measured 0.093 r), frozen mode
    never moves it."""
    run = _drop(COLLECTIVE, [10.0, 10.3])
    d = displacements(run)
    assert d[0] > 0.05
    assert run.packing.x[0] < 10.0 - 0.05  # pushed away from the side disk 1 rolled to
    assert run.packing.x[1] > 11.5 and run.packing.y[1] < 1.01  # disk 1 ended on the floor
    assert d[1] == 0.0  # the last disk has not been hit since it came to rest
    assert run.unsettled.size == 0
    frozen = _drop(FROZEN, [10.0, 10.3])
    assert frozen.packing.x[0] == 10.0


def test_a_pack_at_rest_that_nothing_hits_stays_put():
    """Disks side by side on the floor (touching, and apart): each later drop lands on
    the floor and touches nothing that moves. They move by the creep of pymunk's contact
    correction only, below 5e-3 r (measured 0 with the collective solver of
    SOLVER_DEFAULTS, 2.3e-3 r with the frozen mode's)."""
    for x in ([2.0, 4.0, 6.0, 8.0, 10.0], [2.0, 5.0, 8.0, 11.0, 14.0]):
        run = _drop(COLLECTIVE, x)
        assert displacements(run).max() < 5e-3
        assert run.unsettled.size == 0


def test_rest_centres_are_where_each_disk_first_rested():
    run = _drop(COLLECTIVE, [10.0, 10.3])
    assert run.rest_centres is not None and run.rest_centres.shape == (2, 2)
    assert run.rest_centres[0, 0] == pytest.approx(10.0, abs=1e-3)  # dropped at 10, rested
    assert run.rest_centres[0, 1] == pytest.approx(1.0, abs=5e-3)
    assert np.allclose(run.rest_centres[1], [run.packing.x[1], run.packing.y[1]])


def test_the_scene_across_the_seam_behaves_like_the_scene_in_the_middle():
    """The loose-disk scene with disk 0 at 19.9 of a strip of 20: disk 1 lands at 0.2 and
    meets disk 0 through its ghost. The ghost's two bodies add half the disk's mass each
    (no weight), so the push moves it less (measured 0.065 r against 0.093 r): within a
    factor 2 and the same direction."""
    middle = displacements(_drop(COLLECTIVE, [10.0, 10.3]))[0]
    run = _drop(COLLECTIVE, [19.9, 0.2])
    seam = displacements(run)[0]
    assert 0.5 * middle < seam < 1.5 * middle
    assert run.packing.x[0] < 19.9 and run.packing.x[1] > 1.5  # same directions as above


def test_walls_need_no_ghosts_and_give_the_middle_scene():
    walls = displacements(_drop(COLLECTIVE, [10.0, 10.3], boundary="walls"))[0]
    middle = displacements(_drop(COLLECTIVE, [10.0, 10.3]))[0]
    assert walls == pytest.approx(middle, rel=1e-6)


# --- displacement statistics ------------------------------------------------------------


def _run_with_rest(packing: Packing, rest: np.ndarray) -> EngineRun:
    return EngineRun("hand", packing, 0.0, rest_centres=rest)


def test_displacements_in_radii_with_the_minimum_image():
    p = deposit_sequence(np.array([1.0, 9.0, 15.0]), np.array([1.0, 2.0, 1.0]), width=20, height=9)
    rest = np.column_stack((p.x, p.y))
    rest[0, 0] = 19.5  # 1.5 across the seam: 1.5 r
    rest[1, 1] += 0.3  # 0.3 below where it rests now, radius 2: 0.15 r
    d = displacements(_run_with_rest(p, rest))
    assert d.tolist() == pytest.approx([1.5, 0.15, 0.0])
    s = displacement_stats(d)
    assert (s.n, s.max, s.median) == (3, pytest.approx(1.5), pytest.approx(0.15))
    assert s.moved_001 == pytest.approx(2 / 3) and s.moved_01 == pytest.approx(2 / 3)
    assert s.p90 == pytest.approx(0.15 + 0.8 * 1.35)  # numpy's linear interpolation


def test_displacements_of_spheres_wrap_x_and_y():
    p = Packing(
        x=np.array([0.5]), y=np.array([9.5]), z=np.array([1.0]), r=np.array([0.5]),
        support=np.full((1, 3), NONE, dtype=np.int32), width=10.0, height=5.0,
    )  # fmt: skip
    assert isinstance(p.domain, Box)
    rest = np.array([[9.9, 0.2, 1.3]])  # -0.6, +0.7, +0.3 by the minimum image
    d = displacements(_run_with_rest(p, rest))
    assert d[0] == pytest.approx(math.sqrt(0.36 + 0.49 + 0.09) / 0.5)


def test_bulk_displacements_keep_the_grains_that_rested_in_the_window():
    p = deposit_sequence(np.array([1.0, 9.0, 15.0]), np.ones(3), width=20, height=9)
    rest = np.column_stack((p.x, p.y))
    rest[:, 1] = [0.5, 3.0, 6.0]  # rest heights; the final heights are all 1
    d = displacements(_run_with_rest(p, rest))
    bulk = bulk_displacements(_run_with_rest(p, rest), (2.0, 6.0))
    assert bulk.tolist() == pytest.approx([d[1], d[2]]) and d[2] == pytest.approx(5.0)


def test_displacements_refuse_a_wrong_shape():
    p = deposit_sequence(np.array([1.0, 9.0]), np.ones(2), width=20, height=9)
    with pytest.raises(InputError, match="one rest centre per grain"):
        displacements(_run_with_rest(p, np.zeros((1, 2))))


def test_displacement_stats_of_nothing_is_an_input_error():
    with pytest.raises(InputError, match="empty"):
        displacement_stats(np.array([]))


def test_the_three_packs_of_a_stream_and_their_aggregate():
    stream = ParticleStream(0, WeightedNormalPSD(1.0, 0.2), 12.0)
    engine = PymunkEngine(PymunkConfig(settle="collective", freeze_depth=2.0))
    row, native, frozen, coll = settling_seed(stream, engine, height=18.0)
    assert frozen_twin(engine).config.settle == "frozen"
    assert row.freeze_depth == 2.0 and row.n_native == native.packing.n
    assert row.collective_minus_frozen == pytest.approx(row.phi_collective - row.phi_frozen)
    assert row.displacement.n == coll.packing.n
    assert 0 < row.displacement_bulk.n < coll.packing.n
    assert 0.0 < row.phi_native < 1.0 and 0.0 < row.phi_collective < 1.0
    again = compare_settling(native, frozen, coll, seed=0, window=row.window)
    assert again == row
    bulk = bulk_displacements(coll, row.window)
    agg = aggregate_settling([row, row], [displacements(coll)] * 2, bulk_arrays=[bulk] * 2)
    assert agg.displacement_bulk is not None and agg.displacement_bulk.n == 2 * bulk.size
    assert agg.collective_minus_frozen[0] == pytest.approx(row.collective_minus_frozen)
    assert agg.collective_minus_frozen[1] == 0.0  # two equal rows: no spread
    assert agg.displacement.n == 2 * coll.packing.n
    json.dumps(agg.to_dict())
    json.dumps(row.to_dict())


# --- the command ------------------------------------------------------------------------


def _read_csv(path: Path) -> list[dict[str, str]]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def test_validate_settle_collective_writes_three_packs_and_displacements(tmp_path: Path):
    out = tmp_path / "out"
    argv = [
        "validate", "--engine", "pymunk", "--mu", "1", "--sigma", "0.2", "--width", "12",
        "--height", "12", "--seeds", "0-1", "--settle", "collective", "--freeze-depth", "2",
        "--window", "3,7", "--out", str(out), "--no-plot", "--quiet",
    ]  # fmt: skip
    assert cli.main(argv) == 0
    record = json.loads((out / "comparison.json").read_text())
    assert record["engine_config"]["settle"] == "collective"
    assert record["engine_config"]["freeze_depth"] == 2.0
    agg = record["settling"]["aggregate"]
    for key in ("displacement_median", "displacement_p90", "displacement_p99",
                "displacement_max", "displacement_moved_001", "displacement_moved_01",
                "displacement_bulk_median", "displacement_bulk_moved_01",
                "collective_minus_frozen_ci_low", "collective_minus_native_mean"):  # fmt: skip
        assert agg[key] is not None, key
    assert agg["n_seeds"] == 2
    rows = _read_csv(out / "settling.csv")
    assert [int(r["seed"]) for r in rows] == [0, 1]
    for seed in (0, 1):
        folder = out / f"seed-{seed}"
        assert {p.name for p in folder.iterdir()} == {
            "native", "frozen", "pymunk", "displacements.csv",
        }  # fmt: skip
        table = _read_csv(folder / "displacements.csv")
        pack = _read_csv(folder / "pymunk" / "packing.csv")
        assert len(table) == len(pack)
        for row, disk in zip(table, pack, strict=True):
            assert float(row["x"]) == float(disk["x"]) and float(row["y"]) == float(disk["y"])
            dx = (float(row["x"]) - float(row["rest_x"]) + 6.0) % 12.0 - 6.0
            dy = float(row["y"]) - float(row["rest_y"])
            assert float(row["displacement"]) == pytest.approx(
                math.hypot(dx, dy) / float(row["r"]), abs=1e-12
            )


# --- the study script -------------------------------------------------------------------


def _study_module():
    import importlib.util

    path = Path(__file__).resolve().parents[1] / "validation" / "collective" / "study.py"
    spec = importlib.util.spec_from_file_location("collective_study", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_study_arguments_in_2d_and_3d():
    study = _study_module()
    two = study.parse([])
    assert (two.engine, two.width, two.height, two.seeds) == ("pymunk", 16.0, 22.0, 10)
    assert two.s == [0.0, 0.2, 0.35] and two.depths == [1.0, 2.0, 4.0, math.inf]
    assert two.hold_time == 100.0
    three = study.parse(["--dim", "3", "--seeds", "3", "--depths", "2,4"])
    assert (three.engine, three.width, three.out.name) == ("bullet", 14.0, "3d")
    assert three.depths == [2.0, 4.0] and three.seeds == 3 and three.hold_time == 0.0
    with pytest.raises(SystemExit):
        study.parse(["--dim", "4"])


def test_study_runs_one_tiny_stream(tmp_path: Path):
    study = _study_module()
    study.main(["--s", "0.2", "--seeds", "1", "--depths", "2", "--width", "12",
                "--height", "18", "--out", str(tmp_path)])  # fmt: skip
    summary = json.loads((tmp_path / "summary.json").read_text())
    (block,) = summary["blocks"]
    assert block["s"] == 0.2 and block["freeze_depth"] == 2.0 and block["n_seeds"] == 1
    assert {p.name for p in tmp_path.iterdir()} == {
        "results.csv", "summary.json", "displacements.npz", "displacement.png", "porosity.png",
    }  # fmt: skip
    arrays = np.load(tmp_path / "displacements.npz")
    assert list(arrays) == ["s0.2_seed0_depth2", "s0.2_seed0_depth2_rest_height"]
    (row,) = _read_csv(tmp_path / "results.csv")
    assert arrays["s0.2_seed0_depth2"].size == int(row["displacement_n"])
