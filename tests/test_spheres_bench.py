"""The sphere parts of the benchmark study: native3d, cells3d, first-run3d (quick size)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from benchmarks.bench_study import main
from benchmarks.figures import plot_result
from benchmarks.harness import SPHERE_BOX, sphere_kernel_seconds, sphere_stream, working_bytes
from benchmarks.parts import CELL_FACTORS, PARTS, run_part
from porepack.engines.native.deposition import deposit_stream


def test_the_sphere_parts_are_parts():
    assert {"native3d", "cells3d", "first-run3d"} <= set(PARTS)


def test_the_timed_deposition_is_the_streams_deposition():
    # the benchmark times the deposition of the stream's particles as a sequence (no
    # sampling); it must be the stream's deposition
    stream = sphere_stream(0.4)
    x, y, r, theta = stream.take(0, 3000)
    _, events, xyz = sphere_kernel_seconds(x, y, r, theta, SPHERE_BOX)
    p = deposit_stream(stream, height=1e15, max_grains=3000)
    assert np.array_equal(xyz, np.c_[p.x, p.y, p.z])
    assert np.array_equal(events, p.events)


def test_working_bytes_counts_the_sphere_outputs():
    # x, y, z, r (float64), support (3 x int32), events (int32): 48 bytes a sphere are
    # outputs; the kernel's state (the same arrays plus link, and the grid) is working
    # memory, so it is at least the 52 bytes of its per-sphere arrays
    extra = working_bytes(sphere_stream(0.0), 20_000)
    assert 52 <= extra < 200


def test_bench_native3d_writes_its_table(tmp_path, capsys):
    assert main(["native3d", "--size", "quick", "--out", str(tmp_path),
                 "--no-progress"]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "## native3d (quick)" in out and "| s | spheres |" in out
    data = json.loads((tmp_path / "native3d.json").read_text())
    rows = data["rows"]
    assert {(r["s"], r["spheres"]) for r in rows} == {(0.0, 2000), (0.0, 10_000),
                                                     (0.4, 2000), (0.4, 10_000)}  # fmt: skip
    for r in rows:
        assert r["spheres_per_second"] == pytest.approx(r["spheres"] / r["seconds"])
        assert 1.0 <= r["events_mean"] <= r["events_max"]
        assert r["peak_working_bytes_per_sphere"] > 0
    summary = data["summary"]
    assert set(summary["flatness_largest_vs_10k"]) == {"0.0", "0.4"}
    assert summary["targets"] == {"equal": 500_000, "s04": 250_000, "flatness": 1.25,
                                  "bytes": 200}  # fmt: skip
    assert (tmp_path / "native3d.png").read_bytes()[:4] == b"\x89PNG"


def test_bench_cells3d_finds_the_same_pack_for_every_cell_width(tmp_path):
    res = run_part("cells3d", "quick")
    assert [r["cell_dmax"] for r in res.rows] == list(CELL_FACTORS) * 2
    assert all(r["same_pack"] for r in res.rows) and res.summary["all_packs_equal"]
    # the number of cells a side follows the cell width
    for s in (0.0, 0.4):
        sides = [r["cells_per_side"] for r in res.rows if r["s"] == s]
        assert sides == sorted(sides, reverse=True) and sides[0] > sides[-1]
    assert plot_result(res, tmp_path / "cells3d.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_first_run3d_compiles_each_needed_function_once(tmp_path):
    # before 825e8df six helpers were compiled twice, first for Literal[int] arguments
    # (an integer variable's initial value) and then for int64
    res = run_part("first-run3d", "quick")
    assert res.part == "first-run3d" and len(res.rows) == 1
    row = res.rows[0]
    assert row["compile_seconds"] == pytest.approx(row["cold_seconds"] - row["warm_seconds"])
    assert plot_result(res, tmp_path / "first-run3d.png").read_bytes()[:4] == b"\x89PNG"
    names = [r["function"] for r in res.tables["compile"]]
    assert "porepack.engines.native.sphere_kernel.chunk.deposit_spheres_chunk" in names
    assert sorted(names) == sorted(set(names)), "a function was compiled more than once"
