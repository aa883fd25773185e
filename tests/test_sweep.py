"""Sweeps: the paper grid, seeds, configurations, the results store, executors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack import simulate
from porepack.domain import Strip
from porepack.errors import InputError
from porepack.measure import default_window, porosity
from porepack.study.executors import LocalExecutor, SerialExecutor, make_executor
from porepack.study.store import CSV_COLUMNS, ResultStore, read_results
from porepack.study.sweep import (
    PAPER,
    SweepConfig,
    paper_combinations,
    paper_sigma_max,
    parse_values,
    run_scene,
    scene_seed,
)

SMALL = {"mu": "1,1.5", "sigma": "0,0.2", "width": 40.0, "height": 30.0}


def test_paper_grid_has_235_combinations_with_smallest_radius_at_least_8():
    combos = paper_combinations()
    assert len(combos) == 235
    assert {m for m, _ in combos} == {float(m) for m in range(20, 41)}
    assert min(m - 2 * sig for m, sig in combos) == 8.0
    # the printed formula int(mu/2) - int(mu/10 - 2) gives 319 and reaches mu - 2 sigma = 0
    printed = sum(int(mu / 2) - int(mu / 10 - 2) + 1 for mu in range(20, 41))
    assert printed == 319
    assert paper_sigma_max(20) == 6 and paper_sigma_max(39) == 14


def test_paper_preset():
    assert (PAPER.width, PAPER.height, PAPER.repeats, PAPER.boundaries) == (
        4000.0, 3000.0, 1, ("periodic",),
    )  # fmt: skip
    assert len(PAPER.scenes()) == 235


def test_parse_values():
    assert parse_values("0:1:0.25", name="x") == (0.0, 0.25, 0.5, 0.75, 1.0)
    assert parse_values("20:40:1", name="mu")[-1] == 40.0
    for bad, fragment in [("", "no"), ("a,b", "cannot read"), ("3:1:1", "stop >= start"),
                          ("1:2", "cannot read"), ("nan", "finite")]:  # fmt: skip
        with pytest.raises(InputError, match=fragment):
            parse_values(bad, name="mu")


def test_scene_seeds_are_deterministic_and_distinct():
    assert scene_seed(0, 20.0, 3.0, 0) == scene_seed(0, 20, 3, 0)
    seeds = {scene_seed(0, m, sig, k) for m, sig in paper_combinations() for k in range(4)}
    assert len(seeds) == 4 * 235
    assert scene_seed(1, 20.0, 3.0, 0) != scene_seed(0, 20.0, 3.0, 0)


def test_a_scene_names_its_domain():
    cfg = SweepConfig.from_mapping(SMALL | {"boundary": "both"})
    domains = {(sc.width, sc.boundary): sc.domain for sc in cfg.scenes()}
    assert all(d == Strip(w, b) for (w, b), d in domains.items())
    assert {d.boundary for d in domains.values()} == {"periodic", "walls"}


def test_periodic_and_walled_scenes_share_the_stream():
    cfg = SweepConfig.from_mapping(SMALL | {"boundary": "both"})
    scenes = cfg.scenes()
    assert len(scenes) == 8
    by_key = {(sc.mu, sc.sigma, sc.repeat): set() for sc in scenes}
    for sc in scenes:
        by_key[(sc.mu, sc.sigma, sc.repeat)].add(sc.seed)
    assert all(len(v) == 1 for v in by_key.values())


def test_any_scene_can_be_rerun_alone():
    cfg = SweepConfig.from_mapping(SMALL | {"repeats": 2})
    scene = cfg.scenes()[5]
    result = run_scene(scene)
    alone = simulate(
        mu=scene.mu, sigma=scene.sigma, width=scene.width, height=scene.height, seed=scene.seed
    )
    assert result.disks == alone.n
    assert result.porosity == porosity(alone)
    assert (result.y0, result.y1) == default_window(alone)


def test_presets_are_overridden_by_options():
    cfg = SweepConfig.from_mapping({"preset": "paper", "repeats": 8})
    assert len(cfg.scenes()) == 8 * 235 and cfg.width == 4000.0
    cfg = SweepConfig.from_mapping({"preset": "paper", "mu": "30", "height": 1000.0})
    assert {m for m, _ in cfg.combinations} == {30.0} and len(cfg.combinations) == 11
    assert cfg.height == 1000.0 and cfg.width == 4000.0
    cfg = SweepConfig.from_mapping({"preset": "paper", "width_per_mu": 100, "height_per_mu": 80})
    assert cfg.width is None and cfg.domain(25.0) == (2500.0, 2000.0)


@pytest.mark.parametrize(
    ("data", "fragment"),
    [
        ({"mu": "20", "sigma": "10", "width": 4000, "height": 3000}, "sigma=10 is too large"),
        ({"mu": "1", "sigma": "0", "width": 5, "height": 30}, "less than 4 largest diameters"),
        ({"mu": "1", "sigma": "0"}, "domain"),
        ({"mu": "1", "sigma": "0", "width": 40, "height": 30, "width_per_mu": 9}, "not both"),
        ({"combinations": [], "width": 40, "height": 30}, "empty"),
        ({"width": 40, "height": 30}, "empty"),
        ({"mu": "1", "sigma": "0", "width": 40, "height": 30, "repeats": 0}, "repeats"),
        ({"mu": "1", "sigma": "0", "width": 40, "height": -3}, "height must be positive"),
        ({"mu": "1", "sigma": "0", "width": 40, "height": 30, "boundary": "x"}, "boundaries"),
        ({"preset": "nature"}, "unknown preset"),
        ({"mu": "1", "sigma": "0", "widht": 40}, "unknown sweep key 'widht'"),
        ({"mu": "1,1", "sigma": "0", "width": 40, "height": 30}, "twice"),
    ],
)
def test_bad_sweeps_are_rejected(data, fragment):
    with pytest.raises(InputError, match=fragment):
        SweepConfig.from_mapping(data)


def test_store_commits_resumes_and_refuses_another_grid(tmp_path):
    cfg = SweepConfig.from_mapping(SMALL)
    path = tmp_path / "results.sqlite"
    with ResultStore(path, cfg) as store:
        assert len(store.missing()) == 4
        first = run_scene(store.missing()[2])
        store.add(first)
    with ResultStore(path, cfg) as store:
        assert [sc.key for sc in store.missing()] == [
            sc.key for sc in cfg.scenes() if sc != first.scene
        ]
        for scene in store.missing():
            store.add(run_scene(scene))
        assert store.missing() == []
        rows = store.rows()
    assert [(r["mu"], r["sigma"]) for r in rows] == [
        (1.0, 0.0),
        (1.0, 0.2),
        (1.5, 0.0),
        (1.5, 0.2),
    ]
    other = SweepConfig.from_mapping(SMALL | {"repeats": 2})
    with pytest.raises(InputError, match=r"written by another sweep.*repeats 1 there, 2 here"):
        ResultStore(path, other)
    with pytest.raises(InputError, match="no results store"):
        ResultStore(tmp_path / "missing.sqlite")


def test_a_corrupt_store_is_rejected(tmp_path):
    bad = tmp_path / "results.sqlite"
    bad.write_bytes(b"this is not sqlite" * 100)
    with pytest.raises(InputError, match="not a porepack results store"):
        ResultStore(bad, SweepConfig.from_mapping(SMALL))


def test_export_csv_round_trip(tmp_path):
    cfg = SweepConfig.from_mapping(SMALL)
    with ResultStore(tmp_path / "results.sqlite", cfg) as store:
        for scene in cfg.scenes():
            store.add(run_scene(scene))
        assert store.export_csv(tmp_path / "results.csv") == 4
        rows = store.rows()
    header = (tmp_path / "results.csv").read_text().splitlines()[0]
    assert header == ",".join(CSV_COLUMNS)
    _, from_csv = read_results(tmp_path / "results.csv")
    assert [r["porosity"] for r in from_csv] == [r["porosity"] for r in rows]
    assert [r["seed"] for r in from_csv] == [r["seed"] for r in rows]
    config, from_dir = read_results(tmp_path)
    assert config == cfg and from_dir == rows


def test_a_scene_without_a_bulk_window_is_stored_with_porosity_undefined(tmp_path):
    """Packs 3 high have no bulk window: each scene is kept (its grains, stop, seed) with
    porosity and window None and the reason; the CSV reads back the same; resuming finds
    nothing to do."""
    cfg = SweepConfig.from_mapping(SMALL | {"height": 3.0})
    results = [run_scene(scene) for scene in cfg.scenes()]
    for result in results:
        assert (result.porosity, result.y0, result.y1) == (None, None, None)
        assert "too shallow for the default bulk window" in result.undefined
        assert "height" in result.undefined
        expected = simulate(
            mu=result.scene.mu, sigma=result.scene.sigma, width=40.0, height=3.0,
            seed=result.scene.seed,
        )  # fmt: skip
        assert (result.disks, result.stop) == (expected.n, expected.stop)
    with ResultStore(tmp_path / "results.sqlite", cfg) as store:
        for result in results:
            store.add(result)
        assert store.missing() == []
        assert store.export_csv(tmp_path / "results.csv") == 4
        rows = store.rows()
    assert [r["porosity"] for r in rows] == [None] * 4
    assert [r["window_y0"] for r in rows] == [None] * 4
    assert [r["porosity_undefined"] for r in rows] == [r.undefined for r in results]
    header = (tmp_path / "results.csv").read_text().splitlines()[0]
    assert header == ",".join([*CSV_COLUMNS, "porosity_undefined"])
    _, from_csv = read_results(tmp_path / "results.csv")
    assert from_csv == rows
    with ResultStore(tmp_path / "results.sqlite", cfg) as store:
        assert store.missing() == []


def test_executors_give_the_same_results():
    cfg = SweepConfig.from_mapping(SMALL)
    scenes = cfg.scenes()
    serial = sorted(SerialExecutor().map_unordered(run_scene, scenes), key=lambda r: r.scene.key)
    local = sorted(LocalExecutor(2).map_unordered(run_scene, scenes), key=lambda r: r.scene.key)
    assert [r.porosity for r in serial] == [r.porosity for r in local]
    assert [r.disks for r in serial] == [r.disks for r in local]


def test_make_executor_rejects_unknown_names():
    with pytest.raises(InputError, match="unknown executor 'mpi'"):
        make_executor("mpi")
    with pytest.raises(InputError, match="--scheduler"):
        make_executor("dask", scheduler="")
    assert math.isfinite(LocalExecutor().workers)
    with pytest.raises(InputError, match="workers"):
        LocalExecutor(0)


def test_results_shape_sanity():
    r = run_scene(SweepConfig.from_mapping(SMALL).scenes()[1])
    assert 0.05 < r.porosity < 0.35
    assert r.y0 == pytest.approx(2 * 2 * (1.0 + 0.4))
    assert r.stop == "height" and r.disks > 100
    assert np.isfinite(r.seconds)


def test_the_example_grid_file_is_a_valid_sweep():
    import tomllib
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / "grid.toml"
    with path.open("rb") as f:
        cfg = SweepConfig.from_mapping(tomllib.load(f))
    mus = sorted({m for m, _ in cfg.combinations})
    assert mus == [20.0, 25.0, 30.0, 35.0, 40.0]
    assert len(cfg.combinations) == sum(paper_sigma_max(int(m)) + 1 for m in mus)
    assert len(cfg.scenes()) == len(cfg.combinations) * 4 * 2
    assert cfg.domain(30.0) == (3900.0, 3000.0)
