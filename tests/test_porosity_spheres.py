"""Exact porosity of sphere packs on hand-built lattices (docs/method.md, "Measuring spheres")."""

from __future__ import annotations

import math

import numpy as np
import pytest
from lattices import FCC_POROSITY, SC_POROSITY, fcc, simple_cubic, spheres
from scipy import integrate

import porepack
from porepack.errors import InputError
from porepack.measure import default_window, porosity, porosity_profile
from porepack.measure.spheres import (
    slab_porosity,
    slab_solid_volume,
    sphere_bulk_window,
    top_surface_minimum,
    volume_below,
)


def test_volume_below_is_the_cap_volume():
    r, zc = 1.7, 3.0
    for t in (1.0, 1.3, 2.2, 3.0, 3.9, 4.69, 5.0):
        h = min(max(t - (zc - r), 0.0), 2 * r)  # height of the cap below the plane
        cap = math.pi * h * h * (3 * r - h) / 3
        got = volume_below(t, np.array([zc]), np.array([r]))[0]
        assert got == pytest.approx(cap, rel=1e-14, abs=1e-14)


def test_one_sphere_slab_volumes_match_integrated_cross_sections():
    r, zc = 1.3, 2.0
    disc = lambda t: math.pi * max(r * r - (t - zc) ** 2, 0.0)  # noqa: E731
    for z0, z1 in [(0.0, 5.0), (0.7, 1.9), (1.9, 2.1), (2.5, 3.3), (3.2, 4.0), (3.4, 9.0)]:
        ref, _ = integrate.quad(disc, z0, z1, points=[zc - r, zc + r], epsabs=1e-13)
        assert slab_solid_volume(np.array([zc]), np.array([r]), z0, z1) == pytest.approx(
            ref, abs=1e-11
        )


def test_simple_cubic_over_whole_periods_at_any_offset():
    p = simple_cubic(per_side=5, layers=10)
    for z0 in (0.0, 1.0, 2.37, 7.5):
        assert porosity(p, (z0, z0 + 6.0)) == pytest.approx(SC_POROSITY, abs=1e-13)
    # a slab through the centres of one layer only holds more solid than the mean
    assert porosity(p, (2.5, 3.5)) < SC_POROSITY


def test_simple_cubic_shifted_across_the_seams_keeps_its_porosity():
    # half the spheres cross the seams x = 0 and y = 0: whole cross-sections still count
    p = simple_cubic(per_side=4, layers=6, shift=(0.5, 7.3))
    assert porosity(p, (2.0, 10.0)) == pytest.approx(SC_POROSITY, abs=1e-13)


def test_fcc_over_whole_periods():
    p = fcc(cells=3, layers=6)
    a = 2 * math.sqrt(2.0)
    for z0 in (1.0, 3.3, 5.0):
        assert porosity(p, (z0, z0 + 2 * a)) == pytest.approx(FCC_POROSITY, abs=1e-13)


def test_profile_slices_sum_to_the_band_value():
    p = fcc(cells=2, layers=5)
    edges, phi = porosity_profile(p, 0.25)
    assert edges[0] == 0.0 and edges[-1] >= p.top and len(edges) == len(phi) + 1
    # slices 8 .. 40 are the band [2, 10]: the mean of equal slices is the band's porosity
    assert np.mean(phi[8:40]) == pytest.approx(porosity(p, (2.0, 10.0)), abs=1e-13)
    # a sphere adds only to the slices it spans: one sphere at height 5 leaves slice 0 empty
    one = spheres([3.0], [3.0], [5.0], 1.0, 10.0)
    _e1, phi1 = porosity_profile(one, 0.5)
    assert (phi1[:8] == 1.0).all() and phi1[8:12].min() < 1.0
    solid = np.sum((1 - phi1) * 100.0 * 0.5)
    assert solid == pytest.approx(4 * math.pi / 3, rel=1e-13)


def test_top_surface_of_overlapping_spheres_is_the_hollow():
    # a square lattice of spacing 1.2 covers the floor; the lowest point is the hollow
    # between four spheres, sqrt(2) * 0.6 from each centre
    g = (np.arange(10) + 0.5) * 1.2
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    expected = 3.0 + math.sqrt(1.0 - 0.72)
    for dx, dy in [(0.0, 0.0), (0.31415, 0.2718), (-0.6, -0.6)]:
        # the last shift puts a hollow exactly on the corner of the box
        m = top_surface_minimum(np.mod(x + dx, 12), np.mod(y + dy, 12), np.full(100, 3.0),
                                np.ones(100), 12.0)  # fmt: skip
        assert m.lower <= expected <= m.upper
        assert m.error <= 1e-9
        # the point found is a hollow: a lattice node of the shifted lattice
        for got, shift in ((m.x, dx), (m.y, dy)):
            assert abs(np.mod(got - shift + 0.6, 1.2) - 0.6) < 1e-6


def test_top_surface_bracket_holds_against_a_brute_force_grid():
    rng = np.random.default_rng(7)
    n, L = 400, 12.0
    x, y = rng.uniform(0, L, n), rng.uniform(0, L, n)
    z, r = rng.uniform(1.0, 6.0, n), rng.uniform(0.6, 1.4, n)
    m = top_surface_minimum(x, y, z, r, L)
    g = np.linspace(0, L, 601)[:-1]
    X, Y = np.meshgrid(g, g)
    surf = np.zeros_like(X)
    for k in range(n):
        dx = np.mod(X - x[k] + L / 2, L) - L / 2
        dy = np.mod(Y - y[k] + L / 2, L) - L / 2
        q = r[k] ** 2 - dx * dx - dy * dy
        surf = np.maximum(surf, np.where(q >= 0, z[k] + np.sqrt(np.maximum(q, 0.0)), 0.0))
    assert m.lower <= surf.min()
    assert m.upper <= surf.min() + 1e-12
    assert m.error <= 1e-9 * np.mean(r)
    # the reported point is on the surface at the reported height
    dx = np.mod(m.x - x + L / 2, L) - L / 2
    dy = np.mod(m.y - y + L / 2, L) - L / 2
    q = r**2 - dx * dx - dy * dy
    assert np.max(np.where(q >= 0, z + np.sqrt(np.maximum(q, 0)), 0.0)) == pytest.approx(m.upper)


def dense_cubic(layers: int) -> porepack.Packing:
    """Overlapping unit spheres on a cubic lattice of spacing 1.2: no open columns."""
    g = (np.arange(10) + 0.5) * 1.2
    h = 1.0 + 1.2 * np.arange(layers)
    x, y, z = (a.ravel() for a in np.meshgrid(g, g, h, indexing="ij"))
    return spheres(x, y, z, 1.0, 12.0)


def test_default_window_hangs_from_the_top_surface():
    p = dense_cubic(layers=12)
    z0, z1 = default_window(p)
    # a grain of the smallest radius (1) coming down rests in a hollow of the top layer,
    # on four spheres 0.6 sqrt(2) away horizontally: its bottom is there
    lowest = 1.0 + 1.2 * 11 + math.sqrt(4.0 - 0.72) - 1.0
    assert z0 == 2 * p.d_max == 4.0
    assert z1 == pytest.approx(lowest - p.d_max, abs=1e-9)
    assert z1 <= lowest - p.d_max
    assert porosity(p) == porosity(p, (z0, z1))


def test_open_columns_no_grain_can_enter_do_not_lower_the_window():
    # the columns between four spheres of a simple cubic lattice are empty down to the
    # floor: the bare envelope's lowest point is 0 and has no bulk under it, but a grain
    # of the pack's radius rests on the top layer, in the hollow between four spheres
    p = simple_cubic(per_side=4, layers=20)
    assert top_surface_minimum(p.x, p.y, p.z, p.r, p.width).upper == 0.0
    with pytest.raises(InputError, match="too shallow for the default bulk window"):
        sphere_bulk_window(p.x, p.y, p.z, p.r, p.width, p.d_max)
    top = float(p.z.max())
    _, z1 = default_window(p)
    assert z1 == pytest.approx(top + math.sqrt(2.0) - 1.0 - p.d_max, abs=1e-9)


def test_shallow_pack_has_no_bulk():
    with pytest.raises(InputError, match=r"too shallow .*z0 = 2 d_max = 4"):
        porosity(fcc(cells=2, layers=2))


@pytest.mark.parametrize(
    "window, message",
    [
        ((3.0, 1.0), "window needs y0 < y1"),
        ((-1.0, 2.0), "window starts below the floor"),
        ((float("nan"), 2.0), "window bounds must be finite"),
        (("a", 2.0), "window must be two numbers"),
        ((1.0, 99.0), r"reaches above the pack \(highest sphere top 20"),
    ],
)
def test_bad_windows(window, message):
    p = simple_cubic(per_side=4, layers=10)
    with pytest.raises(InputError, match=message):
        porosity(p, window)


def test_slab_porosity_of_the_api_equals_the_formula():
    p = fcc(cells=2, layers=4)
    assert porepack.porosity(p, (1.0, 7.0)) == slab_porosity(p.z, p.r, p.width, (1.0, 7.0))


def test_bad_slice_thickness():
    with pytest.raises(InputError, match="slice thickness must be a positive number"):
        porosity_profile(fcc(cells=2, layers=2), 0.0)
