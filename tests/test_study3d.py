"""The study of spheres: ``porepack sweep --dim 3``, its store, resume, fit and plot.

The grids are tiny (mu = 1, four sigma values, a box of side 14 and height 30) so each
sweep takes a fraction of a second; bad options are in ``tests/test_bad_input.py``.
"""

from __future__ import annotations

import csv
import json
import sqlite3
from pathlib import Path

import numpy as np
import pytest

import porepack
from benchmarks.error3d import fit_power_laws, needed_domain
from porepack.cli import app as cli
from porepack.measure import default_window, porosity
from porepack.study.fit import EQUAL_SPHERES_FRACTION, fit_study, sphere_summary
from porepack.study.store import STORE_NAME, ResultStore
from porepack.study.sweep import PAPER, PAPER_3D, SweepConfig, preset, run_scene

SWEEP3 = ["sweep", "--dim", "3", "--mu", "1", "--sigma", "0,0.1,0.2,0.3", "--width", "14",
          "--height", "30", "--executor", "serial", "-q"]  # fmt: skip


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("study3d") / "sweep"
    assert cli.main([*SWEEP3, "--out", str(out)]) == 0
    return out


def test_a_sweep_of_spheres_stores_each_scene_with_its_box(study: Path) -> None:
    rows = _rows(study / "results.csv")
    assert [float(r["sigma"]) for r in rows] == [0.0, 0.1, 0.2, 0.3]
    assert {r["dim"] for r in rows} == {"3"}
    with sqlite3.connect(study / STORE_NAME) as db:
        domains = {json.loads(d)["kind"] for (d,) in db.execute("SELECT domain FROM scenes")}
        config = json.loads(db.execute("SELECT config FROM sweep").fetchone()[0])
    assert domains == {"box"}
    assert config["dim"] == 3
    summary = json.loads((study / "sweep.json").read_text())
    assert summary["config"]["dim"] == 3


def test_each_stored_scene_is_the_pack_simulate_makes(study: Path) -> None:
    """Scene by scene, the stored porosity is that of `porepack.simulate(dim=3)` with the
    scene's seed (the sweep deposits the same stream, bit for bit)."""
    for row in _rows(study / "results.csv"):
        p = porepack.simulate(mu=1.0, sigma=float(row["sigma"]), width=14.0, height=30.0,
                              seed=int(row["seed"]), dim=3)  # fmt: skip
        assert p.dim == 3 and p.n == int(row["disks"])
        window = default_window(p)
        assert window == (float(row["window_y0"]), float(row["window_y1"]))
        assert porosity(p, window) == float(row["porosity"])


def test_the_psd_of_a_sphere_scene_is_weighted_for_spheres() -> None:
    scene = SweepConfig(combinations=((1.0, 0.2),), width=14.0, height=30.0, dim=3).scenes()[0]
    assert scene.domain.kind == "box"
    result = run_scene(scene)
    same = porepack.simulate(mu=1.0, sigma=0.2, width=14.0, height=30.0, seed=scene.seed, dim=3)
    assert result.disks == same.n
    assert same.psd.weight_exponent == 3


def test_a_sweep_of_spheres_resumes_only_the_missing_scenes(
    study: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "copy"
    out.mkdir()
    for name in ("results.sqlite", "results.csv", "sweep.json"):
        (out / name).write_bytes((study / name).read_bytes())
    before = _rows(out / "results.csv")
    with sqlite3.connect(out / STORE_NAME) as db:
        db.execute("DELETE FROM scenes WHERE sigma = 0.2")
    assert cli.main([*SWEEP3, "--json", "--out", str(out)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["computed_now"] == 1 and summary["stored"] == 4
    after = _rows(out / "results.csv")
    key = ("mu", "sigma", "seed", "porosity", "window_y0", "window_y1", "disks", "dim")
    assert [[r[k] for k in key] for r in after] == [[r[k] for k in key] for r in before]


def test_a_sweep_of_disks_still_records_no_dim() -> None:
    """A disk sweep's record is unchanged by spheres, so stores written before resume."""
    assert "dim" not in PAPER.to_dict()
    assert PAPER_3D.to_dict()["dim"] == 3


def test_the_paper_preset_in_3d_is_the_note_grid_in_a_box_scaled_with_mu() -> None:
    cfg = SweepConfig.from_mapping({"preset": "paper", "dim": 3})
    assert cfg == PAPER_3D and preset("paper", dim=3) is PAPER_3D
    scenes = cfg.scenes()
    assert len(scenes) == 235
    assert {sc.dim for sc in scenes} == {3}
    # side 8 and height 24 mean diameters (2 mu), periodic box
    assert {(sc.width / (2 * sc.mu), sc.height / (2 * sc.mu)) for sc in scenes} == {(8.0, 24.0)}
    # the seeds are those of the 2D paper preset: the same (mu, sigma) draw the same seed
    assert [sc.seed for sc in scenes] == [sc.seed for sc in PAPER.scenes()]


def test_a_sphere_store_refuses_to_resume_as_disks(study: Path, tmp_path: Path) -> None:
    two = SweepConfig(combinations=((1.0, 0.0), (1.0, 0.1), (1.0, 0.2), (1.0, 0.3)),
                      width=14.0, height=30.0)  # fmt: skip
    with pytest.raises(porepack.InputError, match=r"holds a sweep of spheres \(dim 3\), this one"):
        ResultStore(study / STORE_NAME, two)


def test_fit_of_a_sphere_study_reports_the_packing_fraction(
    study: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert cli.main(["fit", str(study), "--out", str(study / "fit-test.json")]) == 0
    text = capsys.readouterr().out
    result = json.loads((study / "fit-test.json").read_text())
    assert result["dim"] == 3 and "comparison" not in result
    fit, frac = result["fit"], result["spheres"]["fraction_fit"]
    assert (frac["a"], frac["b"], frac["c"]) == (-fit["a"], -fit["b"], 1.0 - fit["c"])
    lo, hi = fit["ci95"]["c"]
    assert frac["ci95"]["c"] == [1.0 - hi, 1.0 - lo]
    equal = result["spheres"]["equal_spheres"]
    phi0 = [float(r["porosity"]) for r in _rows(study / "results.csv") if r["sigma"] == "0.0"]
    assert equal["packs"] == 1 and equal["fraction_mean"] == 1.0 - phi0[0]
    assert "equal spheres: packing fraction" in text and "literature 0.582 +- 0.005" in text


def test_sphere_summary_on_a_known_parabola() -> None:
    """Porosity 0.42 + 0.02 s - 0.2 s^2 exactly: the packing fraction is lowest at
    s = 0.05, 0.0005 below its value 0.58 at s = 0."""
    s = np.repeat(np.linspace(0.0, 0.3, 7), 2)
    phi = 0.42 + 0.02 * s - 0.2 * s**2
    phi[s == 0.0] += np.array([-0.001, 0.001])
    from porepack.study.fit import fit_quadratic

    out = sphere_summary(s, phi, fit_quadratic(s, phi))
    assert out["equal_spheres"]["packs"] == 2
    assert out["equal_spheres"]["fraction_mean"] == pytest.approx(0.58, abs=1e-15)
    assert out["equal_spheres"]["fraction_std"] == pytest.approx(np.sqrt(2) * 1e-3)
    assert out["equal_spheres"]["minus_literature"] == pytest.approx(
        0.58 - EQUAL_SPHERES_FRACTION[0]
    )
    assert out["dip"]["s_at_minimum"] == pytest.approx(0.05, abs=1e-3)
    assert out["dip"]["depth_below_s0"] == pytest.approx(0.0005, rel=1e-3)
    assert [c["s"] for c in out["classes"]] == [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3]
    # the packing fraction 0.58 - 0.02 s + 0.2 s^2 dips: the lowest class with s > 0 is
    # s = 0.05, 0.0005 below equal spheres (whose two packs have a standard error 0.001)
    assert out["class_dip"]["s"] == 0.05
    assert out["class_dip"]["minus_s0"] == pytest.approx(-(0.02 * 0.05 - 0.2 * 0.05**2))
    assert out["class_dip"]["in_se"] == pytest.approx(-0.5)


def test_fit_study_of_disks_is_unchanged_by_the_dim_keyword(study: Path) -> None:
    rows = [{**r, "mu": float(r["mu"]), "sigma": float(r["sigma"]),
             "porosity": float(r["porosity"])} for r in _rows(study / "results.csv")]  # fmt: skip
    assert fit_study(rows, "periodic") == fit_study(rows, "periodic", dim=2)
    assert "comparison" in fit_study(rows, "periodic")


def test_plot_of_a_sphere_study_beside_a_disk_study(
    study: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    disks = tmp_path / "disks"
    two_d = ["sweep", "--mu", "1", "--sigma", "0,0.1,0.2,0.3", "--width", "40", "--height", "30"]
    assert cli.main([*two_d, "--executor", "serial", "-q", "--out", str(disks)]) == 0
    assert cli.main(["plot", str(study), "--mu", "1", "--profile-s", "0,0.2",
                     "--beside", str(disks), "-q"]) == 0  # fmt: skip
    names = sorted(p.name for p in (study / "figures").iterdir())
    assert names == sorted(f"{stem}.{ext}" for stem in
                           ("porosity_vs_s", "porosity_vs_mu", "profiles", "dimensions")
                           for ext in ("png", "svg"))  # fmt: skip
    assert cli.main(["plot", str(study), "--beside", str(study)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is a study of spheres; give a study of disks" in err[0]


def test_the_power_law_of_the_error_study_is_inverted_exactly() -> None:
    """Rows made from std = 0.05 V^-1/2 exactly: the fit finds slope -1/2, and the box
    that reaches 0.002 at a window 10 d thick has V = (0.05/0.002)^2 = 625 d^3, side
    sqrt(62.5)."""
    rows = []
    for side in (8.0, 16.0):
        for height in (20.0, 30.0):
            thick = height - 10.0
            size = side**2 * thick
            rows.append({"dim": 3, "s": 0.2, "side_d": side, "height_d": height,
                         "window_thickness_d": thick, "window_size_d": size,
                         "porosity_std": 0.05 * size**-0.5, "particles": 1.5 * side**2 * height,
                         "seconds_per_pack": 1e-5 * side**2 * height})  # fmt: skip
    fits = fit_power_laws(rows)
    assert fits["0.2"]["loglog_slope"] == pytest.approx(-0.5)
    assert fits["0.2"]["particles_per_d"] == pytest.approx(1.5)
    assert fits["0.2"]["us_per_particle"] == pytest.approx(1e-5 / 1.5 * 1e6)
    (need,) = needed_domain(rows, fits, height=20.0, targets=(0.002,))
    assert need["side_d"] == pytest.approx(np.sqrt(62.5))
    assert need["particles"] == pytest.approx(1.5 * 62.5 * 20.0)
    with pytest.raises(porepack.InputError, match="height 25 d was not measured"):
        needed_domain(rows, fits, height=25.0)


PAPER3D_RESULTS = Path(__file__).resolve().parents[1] / "validation" / "paper3d" / "results.csv"


@pytest.mark.slow
@pytest.mark.parametrize("index", [0, 60, 117, 180, 234])
def test_the_committed_3d_paper_study_is_reproduced(index: int) -> None:
    """Five scenes of validation/paper3d/results.csv (regenerated by the command of its
    README with this code): the same number of spheres exactly, and the same window and
    porosity to 1e-9 relative (the window's top is the lowest point of the top surface,
    bracketed to 1e-9 mu by `porepack.measure.spheres.top_surface_minimum`)."""
    row = _rows(PAPER3D_RESULTS)[index]
    scene = PAPER_3D.scenes()[index]
    assert (scene.mu, scene.sigma, scene.seed) == (
        float(row["mu"]), float(row["sigma"]), int(row["seed"]),
    )  # fmt: skip
    result = run_scene(scene)
    assert result.disks == int(row["disks"])
    assert result.y0 == float(row["window_y0"])
    assert result.y1 == pytest.approx(float(row["window_y1"]), rel=1e-9)
    assert result.porosity == pytest.approx(float(row["porosity"]), rel=1e-9)


def test_a_grid_file_mapping_with_dim_3() -> None:
    cfg = SweepConfig.from_mapping(
        {"mu": "20:21:1", "sigma": "paper", "dim": 3, "width_per_mu": 16, "height_per_mu": 48}
    )
    assert cfg.dim == 3 and len(cfg.scenes()) == 2 * 7
    assert cfg.to_dict()["dim"] == 3
    # a preset in 3D keeps its box when only the grid is narrowed
    narrowed = SweepConfig.from_mapping({"preset": "paper", "dim": 3, "mu": "30"})
    assert narrowed.domain(30.0) == PAPER_3D.domain(30.0) and narrowed.dim == 3
    with pytest.raises(porepack.InputError, match=r"dim must be 2 \(disks\) or 3"):
        SweepConfig.from_mapping({"mu": "1", "sigma": "0", "width": 40, "height": 30, "dim": True})


def test_fit_reads_the_dim_of_a_results_csv(study: Path, tmp_path: Path) -> None:
    """A results.csv alone (no store) still says it holds spheres: its dim column."""
    csv_only = tmp_path / "results.csv"
    csv_only.write_bytes((study / "results.csv").read_bytes())
    assert cli.main(["fit", str(csv_only), "-q"]) == 0
    assert json.loads((tmp_path / "fit.json").read_text())["dim"] == 3


def test_the_error_study_is_dimension_aware() -> None:
    """The same function measures disks on strips and spheres in boxes: each row's window
    size is thickness x side^(dim-1), and the particles are those of `simulate`."""
    from benchmarks.error3d import spread_against_size

    for dim, side in ((2, 25.0), (3, 8.0)):
        (row,) = spread_against_size(
            s_values=(0.2,), sides=(side,), heights=(16.0,), seeds=2, mu=1.0, dim=dim
        )
        assert row["dim"] == dim and row["seeds"] == 2
        assert row["window_size_d"] == pytest.approx(row["window_thickness_d"] * side ** (dim - 1))
        packs = [porepack.simulate(mu=1.0, sigma=0.2, width=2 * side, height=32.0, seed=k,
                                   dim=dim) for k in range(2)]  # fmt: skip
        assert row["particles"] == np.mean([p.n for p in packs])
        phis = [porosity(p, default_window(p)) for p in packs]
        assert row["porosity_std"] == pytest.approx(np.std(phis, ddof=1), rel=1e-12)
