"""The one base of the physics replays (porepack.engines.replay) and its index of settled
grains (porepack.engines.grain_index), through a scene with no physics at all.

The "sticky" engine below writes only what the base asks of an engine: its grains never
move, so each rests where it was released, on its first contact under the drop point. The
same engine replays disks and spheres, which is what the DEM engine to come will do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
import pytest

from porepack.domain import Box, Domain, Strip
from porepack.engines.grain_index import GrainIndex, image_shifts
from porepack.engines.replay import ReplayEngine, ReplayScene, UnsettledGrainWarning
from porepack.engines.replay_config import ReplayConfig
from porepack.errors import InputError
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream


@dataclass(frozen=True, kw_only=True)
class StickyConfig(ReplayConfig):
    dt: float = 0.1
    max_time: float = 1.0
    rest_time: float = 0.25
    start_gap: float = 0.0
    band_depth: float = math.inf
    never_still: bool = False

    engine = "sticky"


@dataclass(kw_only=True)
class StickyScene(ReplayScene):
    cfg: StickyConfig
    centre: tuple[float, ...] = ()
    built: bool = False
    closed: bool = False

    def build(self) -> None:
        self.built = True

    def release(self, i: int, centre: tuple[float, ...], r: float) -> None:
        self.centre = centre

    def advance(self) -> None:
        self.steps += 1

    def still(self) -> bool:
        return not self.cfg.never_still

    def contacts(self) -> int:
        return 0

    def read(self) -> tuple[float, ...]:
        return self.centre

    def keep(self, i: int, centre: tuple[float, ...], r: float) -> None:
        self.index.store(i, centre, r)
        self.index.push(centre[-1] + r, i)
        self.drop_buried(self.cfg.band_depth)

    def close(self) -> None:
        self.closed = True


@dataclass(frozen=True)
class StickyEngine(ReplayEngine):
    config: StickyConfig = field(default_factory=StickyConfig)
    scenes: list[StickyScene] = field(default_factory=list)

    dims: ClassVar[tuple[int, ...]] = (2, 3)
    replays: ClassVar[str] = "disks or spheres"
    dimension_hint: ClassVar[str] = ""

    def make_scene(self, domain: Domain, rmax: float) -> ReplayScene:
        scene = StickyScene(cfg=self.config, domain=domain, rmax=rmax)
        self.scenes.append(scene)
        return scene


def _gaps(p: Any) -> np.ndarray:
    """For each grain, its smallest surface gap to an earlier grain or the floor."""
    c, r, domain = p.centres, p.r, p.domain
    out = np.empty(p.n)
    for i in range(p.n):
        floor = c[i, -1] - r[i]
        if i == 0:
            out[i] = floor
            continue
        d = domain.distance(c[:i], c[i]) - r[:i] - r[i]
        out[i] = min(floor, float(d.min()))
    return out


@pytest.mark.parametrize("domain", [Strip(14.0), Strip(14.0, "walls"), Box(14.0)])
def test_each_grain_rests_on_its_first_contact_under_its_drop(domain: Domain) -> None:
    psd = WeightedNormalPSD(1.0, 0.3, weight_exponent=domain.dim)
    stream = ParticleStream(3, psd, domain)
    engine = StickyEngine()
    run = engine.replay(stream, height=4.0, max_grains=150)
    p = run.packing
    assert p.dim == domain.dim and p.stop == "height"
    np.testing.assert_allclose(_gaps(p), 0.0, atol=1e-9)  # touches, never overlaps
    # the height rule: only the last grain rests above the height
    assert p.heights[-1] > 4.0 and np.all(p.heights[:-1] <= 4.0)
    assert np.all(p.centres[:, :-1] >= 0.0) and np.all(p.centres[:, :-1] < domain.width)
    (scene,) = engine.scenes
    assert scene.built and scene.closed
    # every grain rested after rest_time: three checks of dt
    assert run.info["steps"] == 3 * p.n
    np.testing.assert_allclose(run.info["settle_time"], 0.3)
    assert run.rest_centres is None and run.unsettled.size == 0


def test_a_grain_is_kept_off_the_walls() -> None:
    run = StickyEngine().replay_sequence(
        np.array([0.1, 11.9]), np.array([1.0, 1.0]), width=12.0, height=9.0, boundary="walls"
    )
    assert run.packing.x.tolist() == [1.0, 11.0]
    assert run.packing.y.tolist() == [1.0, 1.0]


def test_the_seam_is_met_from_both_sides() -> None:
    # a sphere dropped across the corner of the box lands on one there
    x, y = np.array([0.2, 9.9]), np.array([0.3, 9.8])
    run = StickyEngine().replay_sequence(x, y, np.ones(2), width=10.0, height=9.0)
    d = math.hypot(0.3, 0.5)
    assert run.packing.z[1] == pytest.approx(1.0 + math.sqrt(4.0 - d * d), abs=1e-12)


def test_grains_that_never_rest_are_counted_and_warned_about() -> None:
    engine = StickyEngine(StickyConfig(never_still=True))
    with pytest.warns(UnsettledGrainWarning, match=r"3 of 3 disks did not come to rest"):
        run = engine.replay_sequence(np.array([2.0, 6.0, 9.0]), np.ones(3), width=12.0,
                                     height=9.0)  # fmt: skip
    assert run.unsettled.tolist() == [0, 1, 2]
    t = run.info["settle_time"]
    assert np.all((t >= 1.0) & (t < 1.1 + 1e-9))  # given up on once max_time has passed
    assert run.info["steps"] == 3 * round(t[0] / 0.1)


def test_the_engine_refuses_a_dimension_it_does_not_replay() -> None:
    @dataclass(frozen=True)
    class Flat(StickyEngine):
        dims: ClassVar[tuple[int, ...]] = (2,)
        replays: ClassVar[str] = "disks on a strip"
        dimension_hint: ClassVar[str] = "use a 3D engine for spheres"

    stream = ParticleStream(1, WeightedNormalPSD(1.0, 0.2, weight_exponent=3), Box(10.0))
    with pytest.raises(InputError, match=r"sticky is a 2D engine .* not the spheres of a box"):
        Flat().replay(stream, height=2.0)
    with pytest.raises(InputError, match=r"give x and r \(got 3 arrays\)"):
        Flat().replay_sequence(np.ones(2), np.ones(2), np.ones(2), width=10.0, height=2.0)


def test_the_band_drops_the_grains_buried_below_it() -> None:
    # three layers of unit disks side by side; with a band of one diameter the first layer
    # (tops at 2) is buried once the lowest column top reaches 6
    x = np.array([5.0, 1.0, 3.0, 7.0, 9.0, 11.0] * 3 + [5.0])
    engine = StickyEngine(StickyConfig(band_depth=1.0))
    run = engine.replay_sequence(x, np.ones(x.size), width=12.0, height=99.0)
    assert run.packing.y.tolist() == [1.0] * 6 + [3.0] * 6 + [5.0] * 6 + [7.0]
    assert run.info["removed_statics"] == 6
    (scene,) = engine.scenes
    assert scene.index.in_band[: x.size].tolist() == [False] * 6 + [True] * 13


# -- the index of settled grains --------------------------------------------------------


def test_the_start_height_is_the_exact_first_contact_in_2d_and_3d() -> None:
    strip = GrainIndex(domain=Strip(10.0), rmax=1.0)
    strip.store(0, (9.5, 1.0), 1.0)  # across the seam from x = 0.5
    assert strip.start_height((0.5,), 1.0) == pytest.approx(1.0 + math.sqrt(3.0), abs=1e-12)
    box = GrainIndex(domain=Box(10.0), rmax=1.0)
    box.store(0, (9.5, 9.5, 1.0), 1.0)  # across the corner from (0.5, 0.5)
    assert box.start_height((0.5, 0.5), 1.0) == pytest.approx(1.0 + math.sqrt(2.0), abs=1e-12)


@pytest.mark.parametrize("domain", [Strip(20.0), Box(20.0)])
def test_a_large_grain_beside_a_small_one_starts_on_the_floor(domain: Domain) -> None:
    index = GrainIndex(domain=domain, rmax=2.0)
    h = domain.dim - 1
    index.store(0, (5.0,) * h + (0.5,), 0.5)
    # 2.4 apart: the small grain is met at height 0.5 + 0.7 = 1.2, below the large centre
    point = (7.4,) + (5.0,) * (h - 1)
    assert index.start_height(point, 2.0) == 2.0
    index.discard(0)
    assert index.start_height((5.0,) * h, 2.0) == 2.0


def test_columns_wrap_on_a_periodic_strip_and_stop_at_walls() -> None:
    periodic = GrainIndex(domain=Strip(8.0), rmax=1.0)
    periodic.store(0, (7.5, 1.0), 1.0)
    assert periodic.coltop.tolist() == [2.0, 0.0, 0.0, 2.0]
    walls = GrainIndex(domain=Strip(8.0, "walls"), rmax=1.0)
    walls.store(0, (7.5, 1.0), 1.0)
    assert walls.coltop.tolist() == [0.0, 0.0, 0.0, 2.0]
    assert walls.top == periodic.top == 2.0


def test_buried_pieces_come_out_lowest_first_below_the_band() -> None:
    index = GrainIndex(domain=Strip(8.0), rmax=1.0)
    for i, y in enumerate([1.0, 1.0, 1.0, 1.0]):
        index.store(i, (1.0 + 2.0 * i, y), 1.0)
    for key, top in [(7, 0.5), (8, -3.0), (9, 1.9)]:
        index.push(top, key)
    assert list(index.buried(math.inf)) == []
    # the lowest column top is 2: one diameter below it is 0, half a diameter below it 1
    assert list(index.buried(1.0)) == [8]
    assert list(index.buried(0.5)) == [7]
    assert index.heap == [(1.9, 9)]


def test_image_shifts_follow_the_domains_ghost_copies() -> None:
    shifts = image_shifts(Box(10.0), np.array([[0.5, 9.5], [5.0, 5.0]]), np.array([1.0, 1.0]))
    assert shifts[0] == [(0.0, 0.0), (0.0, -10.0), (10.0, 0.0), (10.0, -10.0)]
    assert shifts[1] == [(0.0, 0.0)]
    assert image_shifts(Strip(10.0, "walls"), np.array([[0.5]]), np.ones(1)) == [[(0.0,)]]
