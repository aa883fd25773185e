"""Tests of the engine interface (porepack.engines.registry) and of the engine parameters."""

from __future__ import annotations

import inspect
import subprocess
import sys

import numpy as np
import pytest

from porepack.domain import Strip
from porepack.engines import ENGINES, Engine, EngineRun, NativeEngine, engine_names, get_engine
from porepack.engines.native.deposition import deposit_sequence, deposit_stream
from porepack.errors import InputError
from porepack.optional import require
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream

STREAM = ParticleStream(seed=4, psd=WeightedNormalPSD(1.0, 0.2), domain=20.0)


def test_registry_names_the_engines() -> None:
    assert engine_names() == ("native", "pymunk", "bullet", "mujoco", "lammps")
    assert set(ENGINES) == {"native", "pymunk", "bullet", "mujoco", "lammps"}


def test_unknown_engine_lists_the_known_ones() -> None:
    with pytest.raises(
        InputError, match=r"unknown engine 'box2d'; known engines: native, pymunk, bullet, mujoco"
    ):
        get_engine("box2d")


def test_native_engine_is_deposit_stream_bit_for_bit() -> None:
    run = get_engine("native").replay(STREAM, height=8.0)
    ref = deposit_stream(STREAM, height=8.0)
    assert isinstance(run, EngineRun) and run.engine == "native"
    assert np.array_equal(run.packing.x, ref.x) and np.array_equal(run.packing.y, ref.y)
    assert np.array_equal(run.packing.support, ref.support)
    assert run.unsettled.size == 0 and run.seconds > 0


def test_engines_replay_on_the_streams_domain() -> None:
    walls = ParticleStream(seed=4, psd=STREAM.psd, domain=Strip(20.0, "walls"))
    run = NativeEngine().replay(walls, height=8.0)
    x, r, tie = walls.take(0, run.packing.n)
    ref = deposit_sequence(x, r, tie, width=20.0, height=8.0, boundary="walls")
    assert run.packing.boundary == "walls" and run.packing.width == 20.0
    assert np.array_equal(run.packing.x, ref.x) and np.array_equal(run.packing.y, ref.y)
    # the same particles on the periodic strip give another pack
    assert not np.array_equal(NativeEngine().replay(STREAM, height=8.0).packing.y, ref.y)


def test_the_engine_interface_has_no_boundary_option() -> None:
    params = inspect.signature(Engine.replay).parameters
    assert list(params) == ["self", "stream", "height", "max_grains"]
    with pytest.raises(TypeError):
        NativeEngine().replay(STREAM, height=8.0, boundary="walls")  # type: ignore[call-arg]


def test_native_engine_takes_no_parameters() -> None:
    with pytest.raises(InputError, match="takes no parameters"):
        get_engine("native", dt=0.1)


def test_engines_satisfy_the_protocol() -> None:
    pytest.importorskip("pymunk")
    assert isinstance(NativeEngine(), Engine)
    assert isinstance(get_engine("pymunk"), Engine)
    assert get_engine("pymunk").name == "pymunk"


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"dt": 0.0}, "dt = 0.0 is invalid; give a time step dt > 0"),
        ({"dt": -1.0}, "dt = -1.0 is invalid"),
        ({"friction": -1.0}, "friction = -1.0 is invalid; give a finite friction >= 0"),
        ({"friction": float("inf")}, "friction = inf is invalid"),
        ({"elasticity": 1.5}, "elasticity = 1.5 is invalid"),
        ({"damping": float("nan")}, "damping = nan is invalid"),
        ({"substeps": 0}, "pymunk parameter substeps must be at least 1 (got 0)"),
        ({"iterations": 2.5}, "iterations must be an integer >= 1"),
        ({"slop": -1e-3}, "slop = -0.001 is invalid"),
        ({"rest_speed": 0.0}, "rest_speed = 0.0 is invalid"),
        ({"max_time": 0.01}, "max_time = 0.01 is shorter than dt"),
        ({"band_depth": 0.5}, "band_depth = 0.5 is invalid"),
        ({"dt": "fast"}, "dt must be a number"),
        ({"timestep": 0.1}, "unknown pymunk parameter(s) timestep; known: friction"),
    ],
)
def test_invalid_pymunk_parameters_are_input_errors(params: dict, message: str) -> None:
    with pytest.raises(InputError) as info:
        get_engine("pymunk", **params)
    assert message in str(info.value)


def test_importing_the_engines_and_validation_imports_no_physics() -> None:
    code = (
        "import sys, porepack, porepack.engines.registry, porepack.optional, porepack.cli, "
        "porepack.engines.pymunk_replay, porepack.measure.union, "
        "porepack.study.crosscheck, porepack.io.comparison, porepack.viz.crosscheck, "
        "porepack.cli.validate; "
        "print(sorted(m for m in ('pymunk', 'shapely', 'matplotlib') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("name", ["pymunk", "shapely"])
def test_a_missing_dependency_names_the_extra(monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    monkeypatch.setitem(sys.modules, name, None)  # makes `import name` raise ImportError
    with pytest.raises(InputError, match=r"install the validation extra: pip install -e"):
        require(name)


def test_a_missing_pymunk_fails_the_replay_with_the_hint(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pymunk", None)
    engine = get_engine("pymunk")
    with pytest.raises(InputError, match=r"pymunk is not installed; install the validation"):
        engine.replay(STREAM, height=4.0)
