"""The MuJoCo engine (porepack.engines.mujoco_replay): hand-built scenes, the pool, invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.domain import Box, Strip
from porepack.engines import mujoco_replay
from porepack.engines.mujoco_replay import MujocoConfig, MujocoEngine
from porepack.engines.registry import get_engine
from porepack.engines.sphere_replay import UnsettledSphereWarning
from porepack.errors import InputError
from porepack.measure.invariants import overlaps
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream

pytest.importorskip("mujoco")

#: MuJoCo's contacts are soft: a resting sphere sinks by about (1 - d) / d g tc^2 (d the
#: impedance, tc the contact time), 1e-4 of r with the defaults; scenes are checked to 1e-3
GEOMETRY_TOL = 1e-3


def _seq(x: list[float], y: list[float], r: list[float], **cfg: object) -> object:
    engine = MujocoEngine(MujocoConfig(**cfg))  # type: ignore[arg-type]
    return engine.replay_sequence(np.array(x), np.array(y), np.array(r), width=12.0, height=20.0)


def test_one_sphere_rests_on_the_floor_where_dropped() -> None:
    run = _seq([5.0], [6.0], [1.0])
    p = run.packing  # type: ignore[attr-defined]
    assert p.dim == 3 and p.stop == "stream_end"
    assert (p.x[0], p.y[0]) == pytest.approx((5.0, 6.0), abs=GEOMETRY_TOL)
    assert p.z[0] == pytest.approx(1.0, abs=GEOMETRY_TOL)
    assert run.contacts.tolist() == [1]  # type: ignore[attr-defined]
    assert run.unsettled.size == 0 and run.rest_centres is None  # type: ignore[attr-defined]


def test_sphere_on_a_triangle_rests_at_the_apex() -> None:
    """Three touching unit spheres on the floor; a fourth dropped over their centroid."""
    s = 2.0
    x = [6.0, 6.0 + s, 6.0 + s / 2, 6.0 + s / 2]
    y = [6.0, 6.0, 6.0 + s * math.sqrt(3) / 2, 6.0 + s * math.sqrt(3) / 6]
    run = _seq(x, y, [1.0] * 4)
    p = run.packing  # type: ignore[attr-defined]
    assert p.z[3] == pytest.approx(1.0 + 2.0 * math.sqrt(2.0 / 3.0), abs=GEOMETRY_TOL)
    assert (p.x[3], p.y[3]) == pytest.approx((x[3], y[3]), abs=GEOMETRY_TOL)
    assert run.contacts.tolist() == [1, 2, 3, 3]  # type: ignore[attr-defined]


def test_a_sphere_meets_the_far_side_across_the_seam() -> None:
    """Dropped 1.1 from a sphere across x = 0, it lands on that sphere's image and rolls off."""
    run = _seq([0.3, 11.2], [6.0, 6.0], [1.0, 1.0])
    p = run.packing  # type: ignore[attr-defined]
    gap = Box(12.0).minimum_image(p.x[1] - p.x[0])
    assert abs(gap) >= 2.0 * (1.0 - GEOMETRY_TOL)
    assert p.x[1] < 11.2 - 0.5  # pushed away from the seam, not left overlapping
    assert p.z[1] == pytest.approx(1.0, abs=GEOMETRY_TOL)


def test_corner() -> None:
    """A sphere at a corner is met across both seams at once."""
    run = _seq([0.2, 11.6], [0.2, 11.6], [1.0, 1.0])
    p = run.packing  # type: ignore[attr-defined]
    box = Box(12.0)
    d = math.hypot(box.minimum_image(p.x[1] - p.x[0]), box.minimum_image(p.y[1] - p.y[0]))
    assert math.hypot(d, p.z[1] - p.z[0]) >= 2.0 * (1.0 - GEOMETRY_TOL)
    assert run.info["window_misses"] == 0  # type: ignore[attr-defined]


def test_a_sphere_rolling_round_the_box_meets_the_sphere_it_left() -> None:
    """Without damping or rolling friction a sphere rolls off another and on round the
    periodic box: the pool is reloaded on the way and across the seam, and the sphere
    comes back to the one it left from the other side, never through it."""
    with pytest.warns(UnsettledSphereWarning):
        run = _seq([6.0, 6.3], [6.0, 6.0], [1.0, 1.0], damping=0.0, rolling_friction=0.0,
                   max_time=20.0)  # fmt: skip
    p = run.packing  # type: ignore[attr-defined]
    gap = Box(12.0).minimum_image(p.x[1] - p.x[0])
    assert -2.0 * 1.5 < gap < -2.0 * (1.0 - GEOMETRY_TOL)  # on the far side, touched it
    assert p.x[1] < p.x[0]  # it came round through the seam
    assert run.info["reloads"] > 10 and run.info["window_misses"] == 0  # type: ignore[attr-defined]


def test_a_grown_pool_gives_the_same_pack(monkeypatch: pytest.MonkeyPatch) -> None:
    """A model compiled with one slot grows (recompiles) and settles every sphere the same."""
    stream = ParticleStream(2, WeightedNormalPSD(1.0, 0.2, weight_exponent=3), Box(12.0))
    big = MujocoEngine().replay(stream, height=3.0)
    monkeypatch.setattr(mujoco_replay, "_FIRST_POOL", 1)
    small = MujocoEngine().replay(stream, height=3.0)
    assert small.info["recompiles"] > 0 and big.info["recompiles"] == 0
    for a in ("x", "y", "z"):
        assert np.array_equal(getattr(big.packing, a), getattr(small.packing, a))


STREAM = ParticleStream(3, WeightedNormalPSD(1.0, 0.2, weight_exponent=3), Box(12.0))


@pytest.fixture(scope="module")
def stream_run() -> object:
    return MujocoEngine().replay(STREAM, height=6.0)


def test_invariants_on_a_random_stream(stream_run: object) -> None:
    run = stream_run
    p = run.packing  # type: ignore[attr-defined]
    assert p.stop == "height" and p.n > 50
    assert np.all((p.x >= 0) & (p.x < 12.0) & (p.y >= 0) & (p.y < 12.0))
    assert np.all(p.z >= p.r * (1.0 - 0.01))
    _, ov = overlaps(p)
    assert ov.max() < 0.01
    assert np.all(p.z[:-1] <= 6.0) and p.z[-1] > 6.0  # the stop rule
    assert run.unsettled.size == 0  # type: ignore[attr-defined]
    assert run.info["window_misses"] == 0  # type: ignore[attr-defined]
    r_stream = STREAM.take(0, p.n)[2]
    assert np.array_equal(p.r, r_stream)


def test_same_stream_same_pack(stream_run: object) -> None:
    again = MujocoEngine().replay(STREAM, height=6.0)
    p, q = stream_run.packing, again.packing  # type: ignore[attr-defined]
    assert p.n == q.n
    for a in ("x", "y", "z"):
        assert np.array_equal(getattr(p, a), getattr(q, a))


def test_unsettled_spheres_are_frozen_and_counted() -> None:
    with pytest.warns(UnsettledSphereWarning, match="did not come to rest"):
        run = _seq([3.0, 3.5], [3.0, 3.0], [1.0, 1.0], dt=0.1, substeps=2, max_time=0.1)
    assert run.unsettled.tolist() == [0, 1]  # type: ignore[attr-defined]


def test_an_unstable_step_is_an_error_not_a_silent_reset(monkeypatch: pytest.MonkeyPatch) -> None:
    """implicitfast with these contacts blows up; the replay must say so."""
    xml = mujoco_replay._model_xml
    monkeypatch.setattr(
        mujoco_replay,
        "_model_xml",
        lambda cfg, slots: xml(cfg, slots).replace('"Euler"', '"implicitfast"'),
    )
    with pytest.raises(InputError, match="mujoco became unstable"):
        MujocoEngine().replay(ParticleStream(1, STREAM.psd, Box(14.0)), height=1e9, max_grains=60)


def test_registry_and_parameters() -> None:
    engine = get_engine("mujoco", damping=1.0)
    assert engine.name == "mujoco" and engine.config.damping == 1.0  # type: ignore[attr-defined]
    with pytest.raises(InputError, match="unknown mujoco parameter"):
        get_engine("mujoco", erp=0.1)
    with pytest.raises(InputError, match="contact_time"):
        MujocoConfig(contact_time=0.01)
    with pytest.raises(InputError, match="cone"):
        MujocoConfig(cone="round")
    with pytest.raises(InputError, match="noslip_iterations"):
        MujocoConfig(noslip_iterations=-1)
    with pytest.raises(InputError, match="max_time"):
        MujocoConfig(dt=1.0, substeps=20, max_time=0.5)
    disks = ParticleStream(0, WeightedNormalPSD(1.0, 0.2), Strip(20.0))
    with pytest.raises(InputError, match="3D engine"):
        MujocoEngine().replay(disks, height=3.0)
    assert MujocoConfig(band_depth=math.inf).to_dict()["band_depth"] is None
