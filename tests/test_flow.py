"""The flow layer: exact geometry, Kozeny-Carman, connectivity, the lattice Boltzmann solve
(slit Poiseuille, the simple cubic array, symmetry, mass conservation), the network route.

The direct solves share one image shape (16^3, or a 16 x 16 x 8 slab mirrored to it), so
the kernels lbmpy generates are compiled once per run (they are cached on disk).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmarks.cubic import ZICK_HOMSY, cubic_cell, zick_homsy_permeability
from porepack.errors import InputError
from porepack.flow.connectivity import check_open, is_open
from porepack.flow.geometry import (
    kozeny_carman,
    packing_specific_surface,
    sauter_diameter,
    slab_specific_surface,
    voxel_specific_surface,
)
from porepack.measure.voxels import voxelize
from porepack.packing import NONE, Packing

pytest.importorskip("lbmpy")
pytest.importorskip("porespy")
pytest.importorskip("openpnm")

from porepack.flow.lbm import LBMSettings, periodic_permeability, slab_permeability


def lattice(n: int, layers: int, *, r: float = 1.0) -> Packing:
    """A simple cubic lattice of spheres of radius ``r`` touching, ``n x n`` a layer."""
    g = (np.arange(n) * 2.0 + 1.0) * r
    zg = (np.arange(layers) * 2.0 + 1.0) * r
    x, y, z = (a.ravel() for a in np.meshgrid(g, g, zg, indexing="ij"))
    m = x.size
    return Packing(x=x, y=y, z=z, r=np.full(m, r), support=np.full((m, 3), NONE),
                   width=2.0 * n * r, height=2.0 * layers * r)  # fmt: skip


# ------------------------------------------------------------------------------ geometry


def test_specific_surface_of_one_sphere_inside_and_cut() -> None:
    z, r = np.array([2.0]), np.array([1.0])
    assert slab_specific_surface(z, r, 4.0, (0.0, 4.0)) == pytest.approx(4 * math.pi / 64)
    # cut at its equator: half the sphere; cut 0.5 below its top: a cap of height 0.5
    assert slab_specific_surface(z, r, 4.0, (2.0, 4.0)) == pytest.approx(2 * math.pi / 32)
    assert slab_specific_surface(z, r, 4.0, (2.5, 4.0)) == pytest.approx(math.pi * 1.0 / 24)
    assert slab_specific_surface(z, r, 4.0, (3.0, 4.0)) == 0.0


def test_specific_surface_of_a_cubic_lattice_in_a_slab() -> None:
    # layers at z = 1, 3, 5, 7; the slab [1.5, 5.5] keeps zones of heights 0.5, 2, 1.5, 0
    p = lattice(4, 4)
    expected = 16 * 2 * math.pi * (0.5 + 2.0 + 1.5) / (8.0 * 8.0 * 4.0)
    assert packing_specific_surface(p, (1.5, 5.5)) == pytest.approx(expected, rel=1e-14)


def test_voxel_surface_and_porosity_approach_the_exact_values() -> None:
    # separated spheres (radius 0.8, spacing 2): the face count times 2/3 is within 1% at
    # 16 voxels per radius; touching spheres (radius 1) lose the area near each contact,
    # where the gap is thinner than a voxel: below the exact value, shrinking with h
    touching = lattice(2, 2)
    apart = Packing(x=touching.x, y=touching.y, z=touching.z, r=np.full(touching.n, 0.8),
                    support=touching.support, width=4.0, height=4.0)  # fmt: skip
    ratios = {}
    for name, p in (("apart", apart), ("touching", touching)):
        for res in (4, 8, 16):
            v = voxelize(p, resolution=res / float(np.mean(p.r)), window=(0.5, 3.5))
            exact = packing_specific_surface(p, v.window)
            ratios[name, res] = voxel_specific_surface(np.asarray(v.image), v.voxel_size) / exact
            assert abs(v.porosity() - v.exact_porosity) <= v.error_bound
    assert ratios["apart", 16] == pytest.approx(1.0, abs=0.01)
    assert ratios["touching", 4] < ratios["touching", 8] < ratios["touching", 16] < 1.0
    assert ratios["touching", 16] > 0.9


def test_voxel_surface_counts_periodic_faces_in_x_and_y_only() -> None:
    im = np.ones((4, 4, 4), dtype=bool)
    im[0, :, :] = False  # a solid wall across the x seam: faces at x = 0 and x = 1
    assert voxel_specific_surface(im, 1.0) == pytest.approx(2 / 3 * 2 * 16 / 64)
    im = np.ones((4, 4, 4), dtype=bool)
    im[:, :, 0] = False  # the bottom layer: one face (the slab's floor does not count)
    assert voxel_specific_surface(im, 1.0) == pytest.approx(2 / 3 * 16 / 64)


def test_sauter_diameter_and_kozeny_carman_by_hand() -> None:
    assert sauter_diameter(np.array([1.0, 2.0])) == pytest.approx(2 * 9 / 5)
    assert kozeny_carman(2.0, 0.4) == pytest.approx(4 * 0.064 / (180 * 0.36))
    with pytest.raises(InputError, match="porosity must lie in"):
        kozeny_carman(1.0, 1.0)


def test_connectivity_of_channels() -> None:
    im = np.zeros((5, 5, 6), dtype=bool)
    im[2, 2, :] = True
    assert is_open(im, 2) and not is_open(im, 0) and not is_open(im, 1)
    im[2, 2, 3] = False  # a plug
    assert not is_open(im, 2)
    with pytest.raises(InputError, match="no connected pore path across the window in z"):
        check_open(im, 2)


def test_cubic_cell_solid_fraction_converges_to_c() -> None:
    for c in (0.125, 0.343):
        im, a = cubic_cell(c, 48)
        assert 1 - im.mean() == pytest.approx(c, rel=0.01)
        assert a == pytest.approx((3 * c / (4 * math.pi)) ** (1 / 3) * 48)
    assert zick_homsy_permeability(0.343) == pytest.approx(2 / (9 * 0.343 * ZICK_HOMSY[0.343]))


# ------------------------------------------------------------------------- direct solve


def slit(axis_open: tuple[int, ...] = (0, 1)) -> np.ndarray:
    """A 16^3 image with solid layers z = 0, 1: a slit 14 voxels wide, open in x and y."""
    im = np.ones((16, 16, 16), dtype=bool)
    im[:, :, :2] = False
    return im


def test_slit_is_poiseuille() -> None:
    # the exact parabola sampled at voxel centres: mean H^2/12 + 1/24 over the slit
    H = 14
    expected = (H * H / 12 + 1 / 24) * H / 16
    for axis in (0, 1):
        res = periodic_permeability(slit(), axis)
        assert res.converged
        assert res.permeability == pytest.approx(expected, rel=1e-5)
        assert res.flux_spread < 1e-9
        u = res.velocity.mean(axis=(0, 1))  # against z
        s = np.arange(H) + 0.5
        exact = 1e-6 / (2 * (1 / 6)) * s * (H - s)  # F / (2 nu) s (H - s)
        assert np.all(res.velocity[:, :, :2] == 0.0)
        assert u[2:] == pytest.approx(exact, rel=1e-5)


def test_mirror_keeps_a_slab_that_is_already_symmetric() -> None:
    im = np.ones((16, 16, 8), dtype=bool)
    im[:, :2, :] = False  # solid in y: open along x and z
    a = slab_permeability(im, 2)
    b = periodic_permeability(np.concatenate([im, im[:, :, ::-1]], axis=2), 2)
    assert a.permeability == pytest.approx(b.permeability, rel=1e-12)
    assert a.velocity.shape == im.shape


@pytest.mark.parametrize("c", [0.125, 0.343])
def test_simple_cubic_array_against_zick_homsy_on_a_small_grid(c: float) -> None:
    # 16 voxels a period (a = 5 to 7 voxels): within 10% (the table in docs/benchmarks.md
    # shows 2-3% from 24 voxels on, 0.0% and -2.6% at 32)
    im, a = cubic_cell(c, 16)
    res = periodic_permeability(im, 2)
    assert res.converged
    assert res.permeability / a**2 == pytest.approx(zick_homsy_permeability(c), rel=0.10)
    assert res.flux_spread < 1e-8  # mass conservation through every cross-section


def test_cubic_array_is_isotropic() -> None:
    im, _ = cubic_cell(0.343, 16)
    kx = periodic_permeability(im, 0).permeability
    kz = periodic_permeability(im, 2).permeability
    assert kx == pytest.approx(kz, rel=1e-9)


def test_solver_settings_are_checked() -> None:
    with pytest.raises(InputError, match="viscosity"):
        LBMSettings(viscosity=0.0)
    with pytest.raises(InputError, match="no pore voxel"):
        periodic_permeability(np.zeros((4, 4, 4), dtype=bool), 0)
    rates = LBMSettings().rates()
    assert (1 / rates[0] - 0.5) * (1 / rates[1] - 0.5) == pytest.approx(3 / 16)
