"""The Bullet engine (porepack.engines.bullet_replay): hand-built scenes, invariants, modes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.domain import Box, Strip
from porepack.engines.bullet_replay import BulletConfig, BulletEngine, UnsettledSphereWarning
from porepack.engines.registry import get_engine
from porepack.errors import InputError
from porepack.measure.invariants import overlaps
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream

pytest.importorskip("pybullet")

#: Bullet's contacts are soft: a resting sphere sinks by about g h^2 (1 - erp) / erp into
#: what holds it, 1e-5 of r with the defaults; hand-built scenes are checked to 1e-3 of r
GEOMETRY_TOL = 1e-3


def _seq(x: list[float], y: list[float], r: list[float], **cfg: object) -> object:
    engine = BulletEngine(BulletConfig(**cfg))  # type: ignore[arg-type]
    return engine.replay_sequence(np.array(x), np.array(y), np.array(r), width=12.0, height=20.0)


def test_one_sphere_rests_on_the_floor_where_dropped() -> None:
    run = _seq([5.0], [6.0], [1.0])
    p = run.packing
    assert p.dim == 3 and p.stop == "stream_end"
    assert (p.x[0], p.y[0]) == pytest.approx((5.0, 6.0), abs=GEOMETRY_TOL)
    assert p.z[0] == pytest.approx(1.0, abs=GEOMETRY_TOL)
    assert run.contacts.tolist() == [1]
    assert run.unsettled.size == 0 and run.rest_centres is None


def test_sphere_on_a_triangle_rests_at_the_apex() -> None:
    """Three touching unit spheres on the floor; a fourth dropped over their centroid."""
    s = 2.0
    x = [6.0, 6.0 + s, 6.0 + s / 2, 6.0 + s / 2]
    y = [6.0, 6.0, 6.0 + s * math.sqrt(3) / 2, 6.0 + s * math.sqrt(3) / 6]
    run = _seq(x, y, [1.0] * 4)
    p = run.packing
    assert p.z[3] == pytest.approx(1.0 + 2.0 * math.sqrt(2.0 / 3.0), abs=GEOMETRY_TOL)
    assert (p.x[3], p.y[3]) == pytest.approx((x[3], y[3]), abs=GEOMETRY_TOL)
    assert run.contacts.tolist() == [1, 2, 3, 3]


def test_a_sphere_meets_the_far_side_across_the_seam() -> None:
    """Dropped 1.1 from a sphere across x = 0, it lands on that sphere's ghost and rolls off."""
    run = _seq([0.3, 11.2], [6.0, 6.0], [1.0, 1.0])
    p = run.packing
    gap = Box(12.0).minimum_image(p.x[1] - p.x[0])
    assert abs(gap) >= 2.0 * (1.0 - GEOMETRY_TOL)
    assert p.x[1] < 11.2 - 0.5  # pushed away from the seam, not left overlapping
    assert p.z[1] == pytest.approx(1.0, abs=GEOMETRY_TOL)


def test_corner_ghosts() -> None:
    """A sphere at a corner is met across both seams at once."""
    run = _seq([0.2, 11.6], [0.2, 11.6], [1.0, 1.0])
    p = run.packing
    box = Box(12.0)
    d = math.hypot(box.minimum_image(p.x[1] - p.x[0]), box.minimum_image(p.y[1] - p.y[0]))
    assert math.hypot(d, p.z[1] - p.z[0]) >= 2.0 * (1.0 - GEOMETRY_TOL)


def test_collective_settling_moves_a_loose_sphere() -> None:
    """Dropped off-centre on a sphere lying on the floor, the second pushes the first."""
    frozen = _seq([6.0, 6.6], [6.0, 6.0], [1.0, 1.0])
    assert frozen.packing.x[0] == 6.0 and frozen.rest_centres is None
    run = _seq([6.0, 6.6], [6.0, 6.0], [1.0, 1.0], settle="collective")
    rest = run.rest_centres
    assert rest is not None and rest.shape == (2, 3)
    assert rest[0].tolist() == pytest.approx([6.0, 6.0, 1.0], abs=GEOMETRY_TOL)
    final = np.c_[run.packing.x, run.packing.y, run.packing.z]
    moved = np.linalg.norm(final - rest, axis=1)
    assert moved[0] > 1e-3  # the first sphere was pushed after it came to rest
    assert moved[1] == pytest.approx(0.0, abs=1e-9)  # the last one has not been hit since


def test_a_held_collective_pile_reports_its_creep() -> None:
    """Two spheres side by side on the floor, both dynamic, held with nothing dropped: the
    hold steps them, reports how far they moved (radii), and they barely do (on a flat
    floor nothing makes them roll; measured 0)."""
    run = _seq([3.0, 8.0], [6.0, 6.0], [1.0, 1.0], settle="collective", hold_time=20.0)
    assert run.info["hold_grains"] == 2
    assert 0.0 <= run.info["hold_creep_median"] <= run.info["hold_creep_max"] < 1e-3
    plain = _seq([3.0, 8.0], [6.0, 6.0], [1.0, 1.0], settle="collective")
    assert "hold_creep_max" not in plain.info
    assert plain.info["steps"] < run.info["steps"]  # the hold stepped the pile
    with pytest.raises(InputError, match="give a finite hold time >= 0"):
        BulletConfig(hold_time=-1.0)


STREAM = ParticleStream(3, WeightedNormalPSD(1.0, 0.2, weight_exponent=3), Box(12.0))


@pytest.fixture(scope="module")
def stream_run() -> object:
    return BulletEngine().replay(STREAM, height=6.0)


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
    r_stream = STREAM.take(0, p.n)[2]
    assert np.array_equal(p.r, r_stream)


def test_same_stream_same_pack(stream_run: object) -> None:
    again = BulletEngine().replay(STREAM, height=6.0)
    p, q = stream_run.packing, again.packing  # type: ignore[attr-defined]
    assert p.n == q.n
    for a in ("x", "y", "z"):
        assert np.array_equal(getattr(p, a), getattr(q, a))


def test_unsettled_spheres_are_frozen_and_counted() -> None:
    with pytest.warns(UnsettledSphereWarning, match="did not come to rest"):
        run = _seq([3.0, 3.5], [3.0, 3.0], [1.0, 1.0], dt=0.1, max_time=0.1)
    assert run.unsettled.tolist() == [0, 1]


def test_registry_and_parameters() -> None:
    engine = get_engine("bullet", damping=1.0)
    assert engine.name == "bullet" and engine.config.damping == 1.0  # type: ignore[attr-defined]
    with pytest.raises(InputError, match="unknown bullet parameter"):
        get_engine("bullet", slop=0.1)
    with pytest.raises(InputError, match="settle"):
        BulletConfig(settle="loose")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="freeze_depth"):
        BulletConfig(settle="collective", freeze_depth=3.0, band_depth=2.0)
    with pytest.raises(InputError, match="erp"):
        BulletConfig(erp=0.0)
    with pytest.raises(InputError, match="max_time"):
        BulletConfig(dt=1.0, max_time=0.5)
    disks = ParticleStream(0, WeightedNormalPSD(1.0, 0.2), Strip(20.0))
    with pytest.raises(InputError, match="3D engine"):
        BulletEngine().replay(disks, height=3.0)
    assert BulletConfig(band_depth=math.inf).to_dict()["band_depth"] is None


@pytest.mark.parametrize(
    ("settle", "own", "other"), [("frozen", "rest_move", "pack_rest_move"),
                                 ("collective", "pack_rest_move", "rest_move")],
)  # fmt: skip
def test_each_settle_mode_rests_by_its_own_threshold(settle: str, own: str, other: str) -> None:
    """A sphere dropped off-centre onto another rolls off; with its own mode's threshold
    wide open it is declared at rest after rest_time, still on top, and the other mode's
    threshold (so tight nothing ever rests by it) is not consulted."""
    cfg = {"settle": settle, own: 50.0, other: 1e-9, "rest_time": 0.5, "max_time": 20.0}
    run = _seq([6.0, 6.4], [6.0, 6.0], [1.0, 1.0], **cfg)
    p = run.packing
    assert run.unsettled.size == 0
    assert run.info["settle_time"].tolist() == pytest.approx([0.5, 0.5], abs=0.11)
    assert p.z[1] > 2.5  # caught on top of the first sphere, not rolled off to the floor
