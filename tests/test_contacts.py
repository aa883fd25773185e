"""Contact lists and coordination numbers on hand-built packs (docs/method.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from lattices import fcc, simple_cubic, spheres

import porepack
from porepack.errors import InputError
from porepack.measure import contact_list, coordination_numbers
from porepack.packing import NONE, Packing


def test_simple_cubic_six_per_interior_sphere():
    p = simple_cubic(per_side=4, layers=5)
    c = contact_list(p)
    # 16 pairs along x and 16 along y per layer (periodic), 4 x 16 between the layers
    assert c.pairs.shape == (5 * 32 + 4 * 16, 2)
    assert (c.pairs[:, 0] < c.pairs[:, 1]).all()
    z = coordination_numbers(p)
    interior = (p.z > 1.5) & (p.z < 8.5)
    assert (z[interior] == 6).all() and (z[~interior] == 5).all()
    assert c.floor.tolist() == np.flatnonzero(p.z == 1.0).tolist()
    with_floor = coordination_numbers(p, include_floor=True)
    assert (with_floor[p.z == 1.0] == 6).all()


def test_shifted_lattice_has_the_same_contacts_across_seams_and_corners():
    base = contact_list(simple_cubic(per_side=4, layers=3))
    moved = contact_list(simple_cubic(per_side=4, layers=3, shift=(1.0, 1.0)))
    # a shift by one radius puts every sphere of the first column across the seams
    assert moved.pairs.tolist() == base.pairs.tolist()


def test_fcc_twelve_per_interior_sphere():
    p = fcc(cells=3, layers=4)
    z = coordination_numbers(p)
    a = 2 * math.sqrt(2.0)
    interior = (p.z > 1.0 + 0.6 * a) & (p.z < p.z.max() - 0.6 * a)
    assert interior.sum() > 0 and (z[interior] == 12).all()


def test_seam_and_corner_contacts():
    L = 10.0
    s = math.sqrt(2.0)
    # 0 and 1 touch across the seam x = 0; 2 and 3 across the corner (dx = dy = -sqrt 2)
    p = spheres([0.5, L - 1.5, 0.5, L + 0.5 - s], [5.0, 5.0, 0.5, L + 0.5 - s],
                [1.0, 1.0, 4.0, 4.0], 1.0, L)  # fmt: skip
    assert contact_list(p).pairs.tolist() == [[0, 1], [2, 3]]
    assert contact_list(p).floor.tolist() == [0, 1]


def test_tolerance_is_relative_to_the_smaller_radius():
    gap = 5e-9
    p = spheres([2.0, 2.0 + 1.5 + 0.5 + gap * 0.5], [3.0, 3.0], [3.0, 3.0], [1.5, 0.5], 12.0)
    # the gap is 2.5e-9, 5e-9 of the smaller radius 0.5
    assert contact_list(p).pairs.shape == (0, 2)
    assert contact_list(p, tol=1e-8).pairs.tolist() == [[0, 1]]
    with pytest.raises(InputError, match="tol must be positive"):
        contact_list(p, tol=0.0)


def _triangular_rows(shifted_row: list[float]) -> Packing:
    """Three rows of touching unit disks on a strip of width 10, the middle row shifted."""
    x = [1.0, 3.0, 5.0, 7.0, 9.0, *shifted_row, 1.0, 3.0, 5.0, 7.0, 9.0]
    h = math.sqrt(3.0)
    y = [1.0] * 5 + [1.0 + h] * len(shifted_row) + [1.0 + 2 * h] * 5
    n = len(x)
    boundary = "periodic" if len(shifted_row) == 5 else "walls"
    return Packing(x=np.array(x), y=np.array(y), r=np.ones(n), support=np.full((n, 2), NONE),
                   width=10.0, height=6.0, boundary=boundary)  # fmt: skip


def test_disks_on_a_periodic_strip():
    p = _triangular_rows([2.0, 4.0, 6.0, 8.0, 0.0])
    c = contact_list(p)
    # every disk of the middle row has six, across the seam too
    assert coordination_numbers(p)[5:10].tolist() == [6] * 5
    assert c.floor.tolist() == [0, 1, 2, 3, 4] and c.walls.size == 0


def test_disks_between_walls():
    p = _triangular_rows([2.0, 4.0, 6.0, 8.0])
    c = contact_list(p)
    assert c.walls.tolist() == [0, 4, 9, 13]  # x = 1 and x = 9 of the outer rows
    z = coordination_numbers(p)
    assert z[5:9].tolist() == [5, 6, 6, 5]
    assert z[0] == 2 and coordination_numbers(p, include_floor=True, include_walls=True)[0] == 4


def test_against_all_pairs_on_a_random_pack():
    rng = np.random.default_rng(3)
    n, L = 600, 9.0
    x, y = rng.uniform(0, L, n), rng.uniform(0, L, n)
    z, r = rng.uniform(0.5, 12.0, n), rng.uniform(0.4, 1.0, n)
    p = spheres(x, y, z, r, L)
    tol = 0.2  # loose, so that many pairs count
    d = np.stack([x, y, z], axis=1)[:, None, :] - np.stack([x, y, z], axis=1)[None, :, :]
    d[..., :2] = np.mod(d[..., :2] + L / 2, L) - L / 2
    gap = np.linalg.norm(d, axis=-1) - (r[:, None] + r[None, :])
    i, j = np.nonzero(np.abs(gap) <= tol * np.minimum(r[:, None], r[None, :]))
    expected = sorted([a, b] for a, b in zip(i.tolist(), j.tolist(), strict=True) if a < b)
    got = contact_list(p, tol=tol).pairs.tolist()
    assert len(expected) > 50 and got == expected


def test_top_level_names():
    assert porepack.contact_list is contact_list
    assert porepack.coordination_numbers is coordination_numbers
    empty = spheres([], [], [], 1.0, 8.0)
    assert contact_list(empty).pairs.shape == (0, 2)
    assert coordination_numbers(empty).shape == (0,)


def test_every_recorded_support_of_a_deposited_pack_is_a_contact():
    p = porepack.simulate(mu=1.0, sigma=0.2, width=12.0, height=10.0, seed=11, dim=3)
    c = contact_list(p)
    touching = {tuple(pair) for pair in c.pairs.tolist()}
    for i, support in enumerate(p.support.tolist()):
        for j in support:
            if j >= 0:
                assert (min(i, j), max(i, j)) in touching, (i, j)
    on_floor = np.flatnonzero(p.support[:, 0] == -1)
    assert set(on_floor.tolist()) <= set(c.floor.tolist())
    # each sphere's contacts are at least its supports (three, two or the floor)
    z = coordination_numbers(p, include_floor=True)
    assert (z >= np.maximum((p.support >= 0).sum(axis=1), 1)).all()
