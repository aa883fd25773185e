"""The lens-corrected slab volume of overlapping spheres: closed forms and a voxel count."""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.errors import InputError
from porepack.measure.overlaps3d import (
    disk_intersection_area,
    lens_slab_volume,
    lens_volume,
    overlapping_pairs,
    union_slab_porosity,
    union_slab_volume,
)


def test_disk_intersection_limits() -> None:
    assert disk_intersection_area(1.0, 2.0, 3.0) == 0.0
    assert disk_intersection_area(1.0, 2.0, 0.5) == pytest.approx(math.pi)
    # two unit disks one radius apart: 2 pi / 3 - sqrt(3) / 2
    assert disk_intersection_area(1.0, 1.0, 1.0) == pytest.approx(
        2 * math.pi / 3 - math.sqrt(3) / 2, abs=1e-14
    )


def test_lens_volume_closed_form_and_limits() -> None:
    # equal spheres: pi (4 r + d) (2 r - d)^2 / 12
    r, d = 1.3, 0.7
    assert lens_volume(r, r, d) == pytest.approx(math.pi * (4 * r + d) * (2 * r - d) ** 2 / 12)
    assert lens_volume(1.0, 2.0, 3.0) == 0.0
    assert lens_volume(1.0, 2.0, 0.5) == pytest.approx(4 / 3 * math.pi)
    # touching internally: the whole small sphere
    assert lens_volume(1.0, 2.0, 1.0) == pytest.approx(4 / 3 * math.pi)


@pytest.mark.parametrize("tilt", [0.0, 0.3, 1.0, math.pi / 2])
def test_mid_plane_of_an_equal_lens_halves_it(tilt: float) -> None:
    # an equal-radius lens is point-symmetric about the midpoint of the centres
    d = 1.2
    p2 = (d * math.sin(tilt), 0.0, 5.0 + d * math.cos(tilt))
    mid = 0.5 * (5.0 + p2[2])
    whole = lens_volume(1.0, 1.0, d)
    below = lens_slab_volume((0.0, 0.0, 5.0), 1.0, p2, 1.0, 0.0, mid)
    above = lens_slab_volume((0.0, 0.0, 5.0), 1.0, p2, 1.0, mid, 10.0)
    assert below == pytest.approx(whole / 2, rel=1e-11)
    assert above == pytest.approx(whole / 2, rel=1e-11)


@pytest.mark.parametrize(
    ("r1", "r2", "h", "dz"),
    [(1.0, 0.7, 0.9, 0.6), (0.6, 1.0, 0.2, -0.9), (1.0, 0.5, 0.1, 0.3), (0.8, 1.1, 1.5, 0.3)],
)
def test_slab_pieces_add_up_to_the_lens(r1: float, r2: float, h: float, dz: float) -> None:
    """Cut anywhere, the pieces sum to the closed form (containment cases included)."""
    whole = lens_volume(r1, r2, math.hypot(h, dz))
    assert whole > 0
    for cut in np.linspace(-1.2, 1.2, 7):
        lo = lens_slab_volume((0, 0, 0), r1, (h, 0, dz), r2, -5.0, float(cut))
        hi = lens_slab_volume((0, 0, 0), r1, (h, 0, dz), r2, float(cut), 5.0)
        assert lo + hi == pytest.approx(whole, rel=1e-11, abs=1e-13)
        assert lo >= 0 and hi >= 0


def test_two_spheres_across_a_seam() -> None:
    # the pair overlaps through the periodic seam in x and in y (the corner)
    x = np.array([0.3, 9.6])
    y = np.array([0.2, 9.9])
    z = np.array([3.0, 3.2])
    u = union_slab_volume(x, y, z, np.ones(2), width=10.0, window=(0.0, 10.0))
    d = math.sqrt(0.7**2 + 0.3**2 + 0.2**2)
    assert u.pairs == 1
    assert u.lenses == pytest.approx(lens_volume(1.0, 1.0, d))
    assert u.volume == pytest.approx(8 / 3 * math.pi - lens_volume(1.0, 1.0, d))


def test_overlapping_pairs_give_the_offset_from_i_to_j_and_skip_touching_ones() -> None:
    x = np.array([9.5, 0.25, 5.0, 7.0])
    y = np.array([0.25, 9.5, 5.0, 5.0])
    z = np.array([2.0, 2.5, 1.0, 1.0])
    pairs, off = overlapping_pairs(x, y, z, np.ones(4), 10.0)
    assert pairs.tolist() == [[0, 1]]  # 2 and 3 touch exactly: no lens
    assert off.tolist() == [[0.75, -0.75, 0.5]]


def test_triple_overlap_bound_brackets_the_truth() -> None:
    # three spheres on a tight triangle all overlap each other: a triple region exists
    x = np.array([5.0, 6.0, 5.5])
    y = np.array([5.0, 5.0, 5.0 + math.sqrt(3) / 2])
    u = union_slab_volume(x, y, np.full(3, 5.0), np.ones(3), width=10.0, window=(0.0, 10.0))
    assert u.triples == 1 and u.pairs == 3
    truth = _voxel_union(x, y, np.full(3, 5.0), np.ones(3), 10.0, (3.5, 6.5), n=None)
    assert u.volume <= truth <= u.volume + u.error_bound


def _voxel_union(
    x: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    r: np.ndarray,
    width: float,
    window: tuple[float, float],
    n: int | None,
) -> float:
    """Solid volume in the slab by counting the centres of fine voxels (minimum image)."""
    h = 0.04 if n is None else width / n
    nx = round(width / h)
    h = width / nx
    nz = round((window[1] - window[0]) / h)
    hz = (window[1] - window[0]) / nz
    c = (np.arange(nx) + 0.5) * h
    zc = window[0] + (np.arange(nz) + 0.5) * hz
    X, Y = np.meshgrid(c, c, indexing="ij")
    solid = 0
    for zk in zc:
        inside = np.zeros(X.shape, bool)
        for k in range(x.size):
            s = r[k] ** 2 - (zk - z[k]) ** 2
            if s <= 0:
                continue
            dx = np.mod(X - x[k] + width / 2, width) - width / 2
            dy = np.mod(Y - y[k] + width / 2, width) - width / 2
            inside |= dx * dx + dy * dy < s
        solid += int(inside.sum())
    return solid * h * h * hz


def test_random_overlaps_against_a_voxel_count() -> None:
    """Pairs overlapping deeply, cut by the slab: caps - lenses = a fine voxel count."""
    rng = np.random.default_rng(3)
    width = 6.0
    # chains of pairs, far enough apart that no triple overlaps
    xs, ys, zs, rs = [], [], [], []
    for k in range(4):
        cx, cy, cz = 1.5 + 3.0 * (k % 2), 1.5 + 3.0 * (k // 2), 2.5 + 0.5 * rng.random()
        r1, r2 = 0.6 + 0.2 * rng.random(), 0.6 + 0.2 * rng.random()
        u = rng.normal(size=3) * [1.0, 1.0, 0.4]  # both spheres of a pair reach the slab
        u /= np.linalg.norm(u)
        d = (r1 + r2) * (0.6 + 0.3 * rng.random())
        xs += [cx, cx + d * u[0]]
        ys += [cy, cy + d * u[1]]
        zs += [cz, cz + d * u[2]]
        rs += [r1, r2]
    x, y, z, r = (np.asarray(a) for a in (xs, ys, zs, rs))
    x, y = np.mod(x, width), np.mod(y, width)
    window = (2.2, 3.3)
    u = union_slab_volume(x, y, z, r, width=width, window=window)
    assert u.pairs == 4 and u.triples == 0 and u.error_bound == 0.0
    vox = _voxel_union(x, y, z, r, width, window, n=300)
    # centre-rule voxel error at h = 0.02: far below the shell bound, 2e-3 of the solid is ample
    assert u.volume == pytest.approx(vox, rel=2e-3)
    assert u.lenses > 0.01 * u.caps  # the correction is far larger than the tolerance
    phi = union_slab_porosity(x, y, z, r, width=width, window=window)
    assert phi == pytest.approx(1 - u.volume / (width**2 * 1.1))


def test_bad_windows() -> None:
    with pytest.raises(InputError, match="z0 < z1"):
        union_slab_volume(np.ones(1), np.ones(1), np.ones(1), np.ones(1), width=4.0,
                          window=(2.0, 1.0))  # fmt: skip
    with pytest.raises(InputError, match="z0 < z1"):
        lens_slab_volume((0, 0, 0), 1.0, (0, 0, 1), 1.0, 1.0, 1.0)
