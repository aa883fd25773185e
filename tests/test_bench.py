"""The benchmark study (``benchmarks/bench_study.py``): parts, outputs, the Pareto front."""

from __future__ import annotations

import json

import numpy as np
import pytest

from benchmarks.bench_study import main
from benchmarks.harness import kernel_seconds, markdown_table
from benchmarks.parts import pareto_front, run_part
from porepack import deposit_stream
from porepack.domain import Strip
from porepack.errors import InputError
from porepack.psd import make_psd
from porepack.stream import ParticleStream


def test_pareto_front_keeps_the_non_dominated_points():
    cost = [1.0, 2.0, 3.0, 1.5, 2.0]
    err = [5.0, 1.0, 0.5, 5.0, 1.0]
    # (1.5, 5) is beaten by (1, 5); the two (2, 1) points tie and both stay
    assert pareto_front(cost, err) == [True, True, True, False, True]


def test_the_timed_disk_deposition_is_the_streams_deposition():
    # the native part times the stream's particles deposited as a sequence (no sampling);
    # the events it reports must be the stream's own deposition's
    psd = make_psd("weighted-normal", 30.0, 6.0)
    stream = ParticleStream(seed=3, psd=psd, domain=Strip(3000.0))
    x, r, t = stream.take(0, 2000)
    _, events = kernel_seconds(x, r, t, 3000.0, psd.rmax)
    p = deposit_stream(stream, height=1e15, max_grains=2000)
    assert np.array_equal(events, p.events)


def test_markdown_table_takes_the_union_of_keys():
    text = markdown_table([{"a": 1}, {"a": 2.0, "b": None}, {"b": "x"}])
    assert text.splitlines()[0] == "| a | b |"
    assert text.splitlines()[-1] == "|  | x |"


def test_unknown_parts_and_sizes_are_rejected():
    with pytest.raises(InputError, match="unknown benchmark part 'gpu'"):
        run_part("gpu")
    with pytest.raises(InputError, match="unknown size 'huge'"):
        run_part("native", "huge")


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["gpu"], "invalid choice: 'gpu'"),
        (["native", "--size", "huge"], "invalid choice: 'huge'"),
    ],
)
def test_the_command_refuses_an_unknown_part_or_size_in_one_line(tmp_path, capsys, args, fragment):
    with pytest.raises(SystemExit) as exc:
        main([*args, "--out", str(tmp_path / "out")])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert fragment in err[-1] and "Traceback" not in "\n".join(err)
    assert not (tmp_path / "out").exists()


def test_bench_polygon_writes_table_csv_json_and_plot(tmp_path, capsys):
    pytest.importorskip("shapely")
    assert main(["polygon", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "## polygon (quick)" in out and "| quad_segs |" in out
    data = json.loads((tmp_path / "polygon.json").read_text())
    assert data["machine"]["cores"] >= 1
    assert data["command"].startswith("python benchmarks/bench_study.py polygon")
    rows = data["rows"]
    errors = [abs(r["error"]) for r in rows]
    # the union area converges to the exact one as the polygons get finer, and the
    # measured error matches the polygon area factor (1 - phi)(1 - (2q/pi) sin(pi/2q))
    assert errors == sorted(errors, reverse=True)
    for r in rows:
        assert r["error"] == pytest.approx(r["predicted_error"], rel=0.05, abs=2e-6)
    default = next(r for r in rows if r["default"])
    assert abs(default["error"]) < 1e-4
    assert (tmp_path / "polygon.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "polygon.csv").read_text().startswith("quad_segs,")
