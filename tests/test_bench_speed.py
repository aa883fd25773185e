"""The speed parts of the benchmark study: the first run after a fresh install."""

from __future__ import annotations

import pytest

from benchmarks.figures import plot_result
from benchmarks.harness import FIRST_RUN_ARGS
from benchmarks.parts import PARTS, run_part

#: What the first simulate must compile, each exactly once: the kernel and its helpers
#: (the scalar ones inline; the grid grows outside the kernel) and the envelope of the
#: default window.
_COMPILED = {
    "porepack.engines.native.disk_kernel._column",
    "porepack.engines.native.disk_kernel.fall",
    "porepack.engines.native.disk_kernel.roll",
    "porepack.engines.native.disk_kernel.deposit_chunk",
    "porepack.measure.exact._upper_envelope",
}


def test_first_run_is_a_part_and_times_the_simulate_command():
    assert "first-run" in PARTS
    assert FIRST_RUN_ARGS[0] == "simulate" and "--no-plot" in FIRST_RUN_ARGS


@pytest.mark.slow
def test_first_run_compiles_each_needed_function_once(tmp_path):
    res = run_part("first-run", "quick")
    assert res.part == "first-run" and len(res.rows) == 1
    row = res.rows[0]
    assert row["compile_seconds"] == pytest.approx(row["cold_seconds"] - row["warm_seconds"])
    names = [r["function"] for r in res.tables["compile"]]
    assert sorted(names) == sorted(_COMPILED)
    assert res.summary["compiled_functions"] == len(_COMPILED)
    assert res.summary["command"].startswith("porepack simulate --mu 30")
    assert plot_result(res, tmp_path / "first-run.png").read_bytes()[:4] == b"\x89PNG"
