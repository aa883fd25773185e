"""Voxel images of sphere packs: exact geometry, periodic wrapping, the porosity error."""

from __future__ import annotations

import math

import numpy as np
import pytest
from lattices import FCC_POROSITY, fcc, simple_cubic, spheres

import porepack.measure.voxels as voxels_module
from porepack.errors import InputError
from porepack.measure import default_window, porosity
from porepack.measure.raster import rasterize
from porepack.measure.voxels import voxelize
from porepack.packing import NONE, Packing


def _centres_inside(p: Packing, h: float, n: int, nz: int, z0: float) -> np.ndarray:
    """Brute force: voxel centres strictly inside a sphere (minimum images)."""
    c = (np.arange(n) + 0.5) * h
    X, Y, Z = np.meshgrid(c, c, z0 + (np.arange(nz) + 0.5) * h, indexing="ij")
    L = p.width
    inside = np.zeros(X.shape, bool)
    for k in range(p.n):
        dx = np.mod(X - p.x[k] + L / 2, L) - L / 2
        dy = np.mod(Y - p.y[k] + L / 2, L) - L / 2
        inside |= dx * dx + dy * dy + (Z - p.z[k]) ** 2 < p.r[k] ** 2
    return inside


def test_voxel_centres_inside_a_sphere_are_solid():
    # spheres of several sizes, one across the corner of the box, one cut by the window
    p = spheres([0.2, 5.0, 3.3, 7.9], [0.3, 5.1, 7.7, 2.0], [1.0, 2.0, 1.4, 3.1],
                [0.9, 1.7, 1.3, 0.55], 10.0)  # fmt: skip
    v = voxelize(p, resolution=6, window=(0.4, 3.2))
    n, _, nz = v.image.shape
    assert v.image.dtype == bool and v.width == 10.0 and n == round(10 * 6 / p.r.mean())
    expected = _centres_inside(p, v.voxel_size, n, nz, v.window[0])
    assert (v.image == ~expected).all()
    assert not v.image.flags.writeable


def test_image_wraps_across_the_seams_and_the_corner():
    base = simple_cubic(per_side=3, layers=3)
    v = voxelize(base, resolution=4, window="full")
    h = v.voxel_size
    # shifting the lattice by whole voxels rolls the image, across both seams
    moved = voxelize(simple_cubic(per_side=3, layers=3, shift=(5 * h, 3 * h)), resolution=4,
                     window="full")  # fmt: skip
    assert (moved.image == np.roll(v.image, (5, 3), axis=(0, 1))).all()


def test_the_error_falls_as_the_resolution_rises():
    rng = np.random.default_rng(5)
    p0 = fcc(cells=3, layers=5)
    errors = {}
    for res in (2, 4, 8, 16):
        err = []
        for dx, dy in rng.uniform(0, 2.0, size=(3, 2)):
            p = spheres(np.mod(p0.x + dx, p0.width), np.mod(p0.y + dy, p0.width), p0.z, 1.0,
                        p0.width)  # fmt: skip
            v = voxelize(p, resolution=res, window=(2.0, 12.0))
            assert v.exact_porosity == pytest.approx(porosity(p, v.window), abs=0)
            assert abs(v.porosity() - v.exact_porosity) <= v.error_bound
            err.append(abs(v.porosity() - v.exact_porosity))
        errors[res] = float(np.mean(err))
    assert errors[16] < errors[8] < errors[4] < errors[2]
    assert errors[16] < 1e-3


def test_whole_periods_of_fcc_give_its_porosity():
    p = fcc(cells=2, layers=4)
    a = 2 * math.sqrt(2.0)
    v = voxelize(p, voxel_size=a / 32, window=(a, 3 * a))
    assert v.window == pytest.approx((a, 3 * a)) and v.image.shape == (64, 64, 64)
    assert v.exact_porosity == pytest.approx(FCC_POROSITY, abs=1e-12)
    # the lattice sits on voxel corners, so the centre rule's errors do not cancel here
    # (0.0037 measured); a shifted lattice does better (test above)
    assert v.porosity() == pytest.approx(FCC_POROSITY, abs=5e-3)


def test_windows_and_voxel_sizes():
    g = (np.arange(10) + 0.5) * 1.2
    x, y, z = (a.ravel() for a in np.meshgrid(g, g, 1.0 + 1.2 * np.arange(12), indexing="ij"))
    p = spheres(x, y, z, 1.0, 12.0)  # overlapping, so the bulk window exists
    bulk = voxelize(p, resolution=2)
    z0, z1 = default_window(p)
    assert bulk.window[0] == z0 and abs(bulk.window[1] - z1) <= bulk.voxel_size / 2
    full = voxelize(p, resolution=2, window="full")
    assert full.window[0] == 0.0 and full.window[1] <= p.top
    v = voxelize(p, voxel_size=0.49)  # rounded to 12 / 24 = 0.5
    assert v.voxel_size == 0.5 and v.resolution == 2.0
    rec = v.record()
    assert rec["shape"] == list(v.image.shape)
    assert rec["porosity_difference"] == rec["porosity_image"] - rec["porosity_exact"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"resolution": 0}, r"resolution must be positive .*voxels per mean radius"),
        ({"resolution": float("inf")}, "resolution must be finite"),
        ({"voxel_size": -1.0}, "voxel_size must be positive"),
        ({"resolution": 4, "voxel_size": 0.1}, "give resolution or voxel_size, not both"),
        ({"window": "top"}, "window must be 'bulk', 'full' or"),
        ({"window": (3.0, 1.0)}, "window must satisfy 0 <= z0 < z1"),
        ({"window": (1.0, 1.01)}, "thinner than one voxel"),
        ({"window": "bulk"}, "too shallow for the default bulk window"),
    ],
)
def test_bad_options(kwargs, message):
    # two layers: too shallow for a bulk even for a grain resting on the top layer
    with pytest.raises(InputError, match=message):
        voxelize(simple_cubic(per_side=4, layers=2), **kwargs)


def test_too_many_voxels(monkeypatch):
    monkeypatch.setattr(voxels_module, "MAX_VOXELS", 1000)
    with pytest.raises(InputError, match="more than 1,000; lower the resolution"):
        voxelize(simple_cubic(per_side=4, layers=4), resolution=4, window="full")


def test_dimensions_are_not_mixed():
    disks = Packing(x=np.array([2.0]), y=np.array([1.0]), r=np.ones(1),
                    support=np.full((1, 2), NONE), width=8.0, height=2.0)  # fmt: skip
    with pytest.raises(InputError, match="voxelize takes a pack of spheres"):
        voxelize(disks)
    with pytest.raises(InputError, match="rasterize takes a pack of disks"):
        rasterize(simple_cubic(per_side=4, layers=4))
    with pytest.raises(InputError, match="no spheres"):
        voxelize(spheres([], [], [], 1.0, 8.0))
