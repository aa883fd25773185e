"""Guards for the refactor of issue 20: eight behaviours no other test pinned down.

An audit of realistic one-line bugs found eight that passed the whole relevant suite. Each
test below asserts a known answer (closed form, a hand-built scene, or an exact
invariant) and names, in its docstring, the one-line bug it was seen to fail on.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from porepack.domain import Box
from porepack.engines.grain_index import GrainIndex
from porepack.engines.native.deposition import deposit_sphere_sequence, trace_sphere_sequence
from porepack.packing import FLOOR, NONE, Packing
from porepack.study.fit import mu_dependence

# ------------------------------------------------------------------------ shared fixtures


def sphere_drop(
    x: list[float], y: list[float], r: list[float], theta: list[float], *, L: float
) -> Packing:
    """Deposit the given spheres, in order, in a box of side ``L``."""
    p = deposit_sphere_sequence(
        np.array(x), np.array(y), np.array(r), np.array(theta), width=L, height=1e9
    )
    assert p.stop == "stream_end" and p.n == len(x)
    return p


def simple_cubic_slab(side: float, c: float = 0.343) -> tuple[Packing, float]:
    """Two spheres stacked in a periodic cell of side ``side``: a simple cubic array of
    solid fraction ``c``. The slab ``[side / 2, side]`` is the upper half of the lower
    sphere; mirrored in z it is the array's periodic cell. Returns the pack and the
    sphere radius."""
    a = (3.0 * c / (4.0 * math.pi)) ** (1.0 / 3.0) * side
    pack = Packing(
        x=np.full(2, 0.5 * side), y=np.full(2, 0.5 * side), z=np.array([0.5, 1.5]) * side,
        r=np.full(2, a), support=np.full((2, 3), NONE), width=side, height=2.0 * side,
    )  # fmt: skip
    return pack, a


# ------------------------------------------------------ 1. permeability in the pack's unit


def test_analyze_reports_permeability_in_the_packs_length_unit() -> None:
    """The simple cubic array (c = 0.343, 16 voxels a period) at voxel size 1/8 against Zick
    & Homsy's ``k / a^2``; the same array three times larger has nine times the network
    permeability (the image is the same, only the voxel size differs).

    Guards against: ``FlowAnalysis.permeability`` returning the direct solve's voxel-unit
    ``k`` (porepack/flow/analysis.py:165, ``res.permeability * self.voxels.voxel_size**2``
    -> ``res.permeability``): "assert 2.7737354676483155 == 0.04207001291549396 +- 0.004207"
    (64 times); and ``analyze`` giving the network voxel size 1 (analysis.py:288,
    ``network_permeability(image, h, axes)`` -> ``(image, 1.0, axes)``): "assert 1.0 ==
    9.0 +- 9.0e-09".
    """
    pytest.importorskip("lbmpy")
    pytest.importorskip("porespy")
    pytest.importorskip("openpnm")
    from benchmarks.cubic import zick_homsy_permeability
    from porepack.flow.analysis import AnalysisConfig, analyze
    from porepack.flow.lbm import LBMSettings

    small, a = simple_cubic_slab(2.0)
    # a loose stop (400 steps, not 800) moves k by 1e-5 of itself
    lbm = LBMSettings(tol=1e-3, check_every=100)
    cfg = AnalysisConfig(
        voxel_size=2.0 / 16, window=(1.0, 2.0), directions="x", structure=False, lbm=lbm
    )
    an = analyze(small, cfg)
    assert an.voxels.voxel_size == 0.125 and an.voxels.image.shape == (16, 16, 8)
    row = an.rows()[0]
    assert row["lbm_converged"]
    # 16 voxels a period: within 10% (as in test_flow.py; 3% off, measured)
    assert row["k_lbm"] / a**2 == pytest.approx(zick_homsy_permeability(0.343), rel=0.10)
    assert row["k_lbm_over_r2"] == pytest.approx(row["k_lbm"] / a**2, rel=1e-12)
    large, _ = simple_cubic_slab(6.0)
    cfg = AnalysisConfig(
        voxel_size=6.0 / 16, window=(3.0, 6.0), directions="x", structure=False,
        solvers=("network",),
    )  # fmt: skip
    big = analyze(large, cfg)
    assert np.array_equal(big.voxels.image, an.voxels.image)
    k_small = an.permeability("network", "x")
    k_big = big.permeability("network", "x")
    assert k_small is not None and k_big is not None
    assert k_big / k_small == pytest.approx(9.0, rel=1e-9)


# ---------------------------------------------- 2. the network along x and y, not cubic


def porous_image(
    shape: tuple[int, int, int], seed: int, n: int = 20, r: float = 3.0
) -> np.ndarray:
    """Pore space among ``n`` overlapping balls of radius ``r`` voxels at seeded random
    centres, with solid layers at both z faces."""
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0.0, 1.0, (n, 3)) * np.array(shape)
    g = np.indices(shape).transpose(1, 2, 3, 0) + 0.5
    solid = np.zeros(shape, dtype=bool)
    for c in centres:
        solid |= ((g - c) ** 2).sum(axis=-1) < r * r
    solid[:, :, 0] = solid[:, :, -1] = True
    return ~solid


def test_network_permeability_along_x_and_y_of_an_image_that_is_not_cubic() -> None:
    """A 32 x 16 x 10 image: ``k_x`` of the image is ``k_y`` of its x/y transpose and the
    other way round, and two copies stacked in z (separated by their solid faces, so the
    network is two disjoint copies) have the same ``k_x`` and ``k_y``. (For this image,
    seed 2, the segmentation is the same under the transpose, to rounding; of seeds 0-5,
    three are exact and three differ by up to 3%, where the watershed breaks ties in
    raster order.)

    Guards against: the flow length taken along x for every axis
    (porepack/flow/network.py:168, ``pore.shape[axis] * voxel_size`` -> ``pore.shape[0] *
    voxel_size``): "assert 0.002783458665135749 == 0.005566917330271498 +- 5.6e-12" (the
    transposed ``k_y`` half); and the cross-section taken normal to z for every axis
    (network.py:169, ``if i != axis`` -> ``if i != 2``): "assert 0.003479323331419687 ==
    0.0017396616657098431 +- 1.7e-12" (the stacked image's ``k`` doubled).
    """
    pytest.importorskip("porespy")
    pytest.importorskip("openpnm")
    from porepack.flow.network import network_permeability

    im = porous_image((32, 16, 10), seed=2)
    h = 0.25
    k = network_permeability(im, h, (0, 1)).permeability
    kt = network_permeability(np.ascontiguousarray(im.transpose(1, 0, 2)), h, (0, 1)).permeability
    stacked = network_permeability(np.concatenate([im, im], axis=2), h, (0, 1)).permeability
    assert k["x"] != pytest.approx(k["y"], rel=0.1)  # the two directions differ here
    assert kt["y"] == pytest.approx(k["x"], rel=1e-9)
    assert kt["x"] == pytest.approx(k["y"], rel=1e-9)
    assert stacked["x"] == pytest.approx(k["x"], rel=1e-9)
    assert stacked["y"] == pytest.approx(k["y"], rel=1e-9)


# --------------------------------------------- 3. two spheres met at exactly one height


@pytest.mark.parametrize("c", [10.0, 0.0], ids=["middle", "seam"])
def test_a_tie_between_two_spheres_goes_to_the_lower_index(c: float) -> None:
    """Four unit spheres on the floor: ``A = (c - 1, c)`` and ``B = (c + 1, c)`` touching,
    ``C`` and ``D`` touching both at ``y = c +- sqrt(3)``. Dropped at ``(c, c)`` a unit
    sphere meets A and B at exactly the same height, ``1 + sqrt(3)``, at the top of their
    groove (a balance), with ``theta = 0`` along the groove's axis, so neither side is
    preferred. An exact tie in a fall goes to the lower index (the kernel's rule, as
    docs/method.md states it for arcs): the groove runs from the lower-indexed of A and B
    to the other, and the balance is left to the left of that
    axis (``e2 = e_z x u``). With A first that is towards C: the sphere rests in the
    tetrahedral pocket of A, B, C at ``(c, c + 1/sqrt(3), 1 + 2 sqrt(2/3))``; with B first
    it rests on A, B, D, mirrored.

    Guards against: the fall keeping the higher index on an exact tie
    (porepack/engines/native/sphere_kernel.py:391 in ``fall``, ``zc == best and j < bj``
    -> ``j > bj``; also ``(zc > best or ...)`` -> ``zc >= best``): "assert [0, 1, 3] ==
    [0, 1, 2]" (the pockets swapped).
    """
    L, s3 = 20.0, math.sqrt(3.0)
    y = [c, c, c + s3, c - s3, c]
    z = 1.0 + 2.0 * math.sqrt(2.0 / 3.0)
    for xa, xb, support, side in ((c - 1, c + 1, [0, 1, 2], 1.0), (c + 1, c - 1, [0, 1, 3], -1.0)):
        x = [xa, xb, c, c, c]
        p = sphere_drop(np.mod(x, L).tolist(), np.mod(y, L).tolist(), [1.0] * 5, [0.0] * 5, L=L)
        assert p.support[:4].tolist() == [[FLOOR, NONE, NONE]] * 4
        assert p.support[4].tolist() == support
        gap_x = (p.x[4] - c + 0.5 * L) % L - 0.5 * L
        gap_y = (p.y[4] - (c + side / s3) + 0.5 * L) % L - 0.5 * L
        assert abs(gap_x) <= 1e-12 and abs(gap_y) <= 1e-12
        assert p.z[4] == pytest.approx(z, abs=1e-12)


# -------------------------------------------- 4. the start height of a physics replay


def test_the_start_height_of_a_replay_is_the_first_contact_and_never_below_the_floor() -> None:
    """A small sphere (radius 0.5) on the floor of a box of side 10; a sphere of radius 3
    dropped 3.4 from it (horizontally) would touch it at ``0.5 + sqrt(3.5^2 - 3.4^2) =
    1.33``, below its own radius: the floor comes first, and the start is ``z = 3``
    exactly. Dropped 1 from it, the small sphere comes first, at ``0.5 + sqrt(3.5^2 -
    1)``; across the seam the same.

    Guards against: ``GrainIndex.start_height`` (then ``SphereIndex``) returning the
    highest sphere contact even below the floor (porepack/engines/sphere_index.py:105,
    ``return max(r, float(np.max(...)))`` -> ``return float(np.max(...))``):
    "assert 1.330662386291806 == 3.0" (the large sphere released 1.67 into the floor).
    """
    index = GrainIndex(domain=Box(10.0), rmax=3.0)
    index.store(0, (5.0, 5.0, 0.5), 0.5)
    assert index.start_height((8.4, 5.0), 3.0) == 3.0
    assert index.start_height((5.0, 8.4), 3.0) == 3.0
    contact = 0.5 + math.sqrt(3.5**2 - 1.0)
    assert index.start_height((6.0, 5.0), 3.0) == pytest.approx(contact, abs=1e-12)
    assert index.start_height((1.0, 1.0), 1.0) == 1.0  # nothing within reach: the floor
    seam = GrainIndex(domain=Box(10.0), rmax=3.0)
    seam.store(0, (0.2, 5.0, 0.5), 0.5)
    assert seam.start_height((9.2, 5.0), 3.0) == pytest.approx(contact, abs=1e-12)
    assert seam.start_height((6.8, 5.0), 3.0) == 3.0  # 3.4 away across the seam


# ------------------------------------------------ 5. Bullet: each mode's rest threshold


def test_bullet_uses_the_rest_threshold_of_its_settle_mode() -> None:
    """One unit sphere released 4 radii above the floor (``start_gap = 4``). Frozen
    settling judges rest by ``rest_move``, collective settling by ``pack_rest_move``. A
    threshold of 100 radii makes the sphere "still" from its release: it is declared at
    rest after ``rest_time`` (1) in mid-air, having fallen at most ``g t^2 / 2`` (0.6 with
    one more ``dt``); a threshold of 0.01 radii lets it land on the floor (``z = 1``).

    Guards against: the collective mode judging the new sphere by the frozen threshold
    (porepack/engines/bullet_replay.py:312, ``limit = (cfg.rest_move if cfg.settle ==
    "frozen" else cfg.pack_rest_move) * r`` -> ``limit = cfg.rest_move * r``): "assert
    0.9999899999999999 > 4.4" for ``rest_height('collective', 0.01, 100.0)``; and the
    frozen mode judged by the collective one (-> ``limit = cfg.pack_rest_move * r``):
    "assert 4.4 <= 0.9999899999999999" for ``rest_height('frozen', 100.0, 0.01)``.
    """
    pytest.importorskip("pybullet")
    from porepack.engines.bullet_replay import BulletConfig, BulletEngine, UnsettledSphereWarning

    def rest_height(settle: str, rest_move: float, pack_rest_move: float) -> float:
        cfg = BulletConfig(
            settle=settle,  # type: ignore[arg-type]
            rest_move=rest_move,
            pack_rest_move=pack_rest_move,
            start_gap=4.0,
        )
        with warnings.catch_warnings():
            warnings.simplefilter("error", UnsettledSphereWarning)  # settled, not timed out
            run = BulletEngine(cfg).replay_sequence(
                np.array([6.0]), np.array([6.0]), np.array([1.0]), width=12.0, height=20.0
            )
        assert run.unsettled.size == 0
        return float(run.packing.z[0])

    start = 1.0 + 4.0
    loose, tight = 100.0, 1e-2
    assert 4.4 <= rest_height("frozen", loose, tight) < start
    assert rest_height("frozen", tight, loose) == pytest.approx(1.0, abs=1e-3)
    assert rest_height("collective", tight, loose) > 4.4
    assert rest_height("collective", loose, tight) == pytest.approx(1.0, abs=1e-3)


# ------------------------------------------------ 6. the interval of mu_dependence


def test_mu_dependence_interval_against_the_student_t_formula_by_hand() -> None:
    """Residuals ``[0, 1, 1, 3]`` at ``mu = 1, 2, 3, 4``: slope ``Sxy / Sxx = 4.5 / 5 =
    0.9``, residual sum of squares 0.7, standard error ``sqrt(0.7 / 2 / 5)``. With two
    degrees of freedom Student's t has the closed-form CDF ``1/2 + t / (2 sqrt(2 + t^2))``,
    so the two-sided quantile of level ``q`` is ``q sqrt(2 / (1 - q^2))`` and the p-value
    of ``t`` is ``1 - |t| / sqrt(2 + t^2)``.

    Guards against: the t quantile taken with ``n - 1`` degrees of freedom
    (porepack/study/fit.py:220, ``mu.size - 2`` -> ``mu.size - 1``): "[0.0580038515...,
    1.7419961484597026] == approx([-0.2383749100790279, 2.038374910079028])" (half-width
    0.84, not 1.14); and the one-sided quantile (``0.5 + level / 2.0`` -> ``level``):
    "[0.12744443224894408, 1.672555567751056] == approx(...)".
    """
    mu = np.array([1.0, 2.0, 3.0, 4.0])
    res = np.array([0.0, 1.0, 1.0, 3.0])
    se = math.sqrt(0.7 / 2.0 / 5.0)
    for level, key in ((0.95, "ci95"), (0.9, "ci90")):
        half = level * math.sqrt(2.0 / (1.0 - level * level)) * se
        out = mu_dependence(mu, res, level=level)
        assert out["slope"] == pytest.approx(0.9, rel=1e-12)
        assert out[key] == pytest.approx([0.9 - half, 0.9 + half], rel=1e-9)
    t = 0.9 / se
    assert out["p_value"] == pytest.approx(1.0 - t / math.sqrt(2.0 + t * t), rel=1e-9)
    assert out["change_over_mu_range"] == pytest.approx(0.9 * 3.0, rel=1e-12)
    assert mu_dependence(np.ones(4), res)["ci"] is None


# --------------------------------------------- 7. a recorded fall longer than L / 2


def test_a_recorded_fall_longer_than_half_the_box_is_its_drop_in_z() -> None:
    """Box side 8 (four diameters), unit spheres: a triangle of three on the floor and a
    fourth in its pocket (top ``2 + 2 sqrt(2/3) = 3.63``); the fifth starts ``d_max = 2``
    above that top and falls to the empty floor far away, ``4.63`` down: more than half
    the box side, straight down, so its path is one fall of that length, whose points lie
    on the vertical below the drop point.

    Guards against: ``Paths._delta`` taking the minimum image in z as well
    (porepack/engines/native/paths.py:104, ``d[..., : self.dim - 1] = axes - self.width *
    np.round(axes / self.width)`` -> ``d = d - self.width * np.round(d / self.width)``):
    "assert 3.3670068381445475 == 4.6329931618554525 +- 4.6e-12" (the fall wrapped to
    ``8 - 4.63``, going up).
    """
    L = 8.0
    rad = 2.0 / math.sqrt(3.0)
    ang = [math.pi / 2 + k * 2 * math.pi / 3 for k in range(3)]
    x = [2.0 + rad * math.cos(a) for a in ang] + [2.0, 6.0]
    y = [2.0 + rad * math.sin(a) for a in ang] + [2.0, 6.0]
    pack, paths = trace_sphere_sequence(np.array(x), np.array(y), np.ones(5), width=L, height=1e9)
    apex = 1.0 + 2.0 * math.sqrt(2.0 / 3.0)
    assert pack.z[3] == pytest.approx(apex, abs=1e-12)
    drop = apex + 1.0 + 2.0  # the highest top so far, plus d_max
    assert paths.first(4).tolist() == [6.0, 6.0, drop]
    assert paths.last(4).tolist() == [6.0, 6.0, 1.0]
    fall = drop - 1.0
    assert fall > 0.5 * L
    assert paths.length(4) == pytest.approx(fall, rel=1e-12)
    s = np.array([0.25, 0.5, 0.75]) * fall
    assert paths.position(4, s) == pytest.approx(
        np.column_stack([np.full(3, 6.0), np.full(3, 6.0), drop - s]), abs=1e-12
    )


# ------------------------------------------------- 8. the grain in flight in a film


#: The colour of the grain in flight (the films' orange).
MOVING = (235, 90, 40)


def test_a_disk_film_draws_the_grain_in_flight_at_its_path_position() -> None:
    """Three unit disks on a strip 20 wide, 200 pixels across (h = 0.1): 0 and 1 fall to
    the floor, 2 lands on 0 and rolls to rest on 0 and 1. At 1 grain per second and 5 fps,
    frame ``k`` shows the state at ``t = (k + 1) / 5`` (docs/films.md, section 3): grain
    ``i = floor(t)`` in flight, ``(t - i)`` of its path's length along it. The centroid of
    the pixels painted fully in the flight colour is that path position, to half a pixel.

    Guards against: frame ``k`` drawn at ``t = k / fps`` (porepack/viz/film.py:281, ``t =
    (k + 1) / settings.fps`` -> ``t = k / settings.fps``): "AssertionError: (0, array([5.,
    2.]), array([5. , 1.8]))" (frame 0 shows grain 0 at its drop point, not 0.2 down).
    """
    pytest.importorskip("matplotlib")
    from porepack.engines.native.deposition import trace_sequence
    from porepack.viz.film import FilmSettings, disk_film

    pack, paths = trace_sequence(np.array([5.0, 7.0, 5.6]), np.ones(3), width=20.0, height=9.0)
    settings = FilmSettings(speed=1.0, fps=5.0, hold=0.0, width_px=200, pores=False)
    (nx, ny), count, frames = disk_film(pack, paths, settings)
    h = 20.0 / nx
    top = ny * h
    checked = 0
    for k, frame in enumerate(frames):
        t = (k + 1) / 5.0
        grain = math.floor(t + 1e-9)
        if grain >= pack.n:
            continue
        expect = paths.position(grain, (t - grain) * paths.length(grain))
        rows, cols = np.nonzero(np.all(frame == MOVING, axis=2))
        assert rows.size > 200, k  # the disk's interior (radius 10 pixels)
        drawn = np.array([(cols.mean() + 0.5) * h, top - (rows.mean() + 0.5) * h])
        assert np.abs(drawn - expect).max() <= 0.5 * h, (k, drawn, expect)
        checked += 1
    assert checked == count - 1 == 14


def test_a_sphere_film_draws_the_sphere_in_flight_at_its_path_position(monkeypatch) -> None:
    """Three unit spheres (two touching on the floor, the third lands on the first and
    rolls) at 1 grain per second and 4 fps: the sphere added in flight in frame
    ``k`` is centred at its path position at ``t = (k + 1) / 4``.

    Guards against: the in-flight sphere placed at ``t = k / fps``
    (porepack/viz/film3d.py:102, ``u = (k + 1) / settings.fps * settings.speed - rest`` ->
    ``u = k / settings.fps * settings.speed - rest``): "AssertionError: 0 / assert
    array([4., 5., 2.]) == approx([4.0, 5.0, 1.75])" (frame 0 at the drop point).
    """
    pv = pytest.importorskip("pyvista")
    from porepack.viz.film import FilmSettings
    from porepack.viz.film3d import sphere_film

    pack, paths = trace_sphere_sequence(
        np.array([4.0, 6.0, 4.6]), np.array([5.0, 5.0, 5.3]), np.ones(3), width=10.0,
        height=9.0,
    )  # fmt: skip
    drawn: list[np.ndarray] = []
    sphere = pv.Sphere

    def spy(*args: object, **kwargs: object) -> object:
        if "center" in kwargs:
            drawn.append(np.array(kwargs["center"], dtype=float))
        return sphere(*args, **kwargs)

    monkeypatch.setattr(pv, "Sphere", spy)
    settings = FilmSettings(speed=1.0, fps=4.0, hold=0.0, width_px=32)
    _, count, frames = sphere_film(pack, paths, settings)
    checked = 0
    for k, _frame in enumerate(frames):
        t = (k + 1) / 4.0
        grain = math.floor(t + 1e-9)
        if grain >= pack.n:
            continue
        assert len(drawn) == checked + 1, k
        expect = paths.position(grain, (t - grain) * paths.length(grain))
        assert drawn[-1] == pytest.approx(expect, abs=1e-12), k
        checked += 1
    assert checked == count - 1 == 11
