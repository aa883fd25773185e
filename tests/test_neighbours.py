"""The one neighbour search: a hand-built periodic scene, and brute force on random packs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.domain import Box, Strip
from porepack.errors import InputError
from porepack.neighbours import neighbours_of, pairs_within


def _brute_pairs(c, r, domain, gap):
    """Every pair tested, minimum image along the periodic axes, O(n^2)."""
    periodic = [domain.periodic] * (domain.dim - 1) + [False]
    L = domain.width
    found = []
    for a in range(len(r)):
        for b in range(a + 1, len(r)):
            d2 = 0.0
            for axis, flag in enumerate(periodic):
                d = c[a, axis] - c[b, axis]
                if flag:
                    d -= L * round(d / L)
                d2 += d * d
            if math.sqrt(d2) - r[a] - r[b] <= gap:
                found.append((a, b, math.sqrt(d2)))
    return found


def test_a_box_finds_pairs_across_the_seams_and_the_corner_at_their_exact_distance():
    box = Box(10.0)
    c = np.array(
        [
            [0.5, 5.0, 1.0],  # 0: touches 1 across x = 0
            [9.5, 5.0, 1.0],  # 1
            [0.25, 0.25, 4.0],  # 2: the corner, touches 3 across both seams
            [9.75, 9.75, 4.0],  # 3
            [5.0, 9.0, 1.0],  # 4: 2.5 below 5 through y = 0 -> 10
            [5.0, 1.0, 1.0],  # 5
            [5.0, 5.0, 7.0],  # 6: alone
        ]
    )
    r = np.array([0.5, 0.5, 0.4, 0.4, 1.0, 1.0, 0.5])
    i, j, d = pairs_within(c, r, box)
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == [(0, 1), (2, 3), (4, 5)]
    assert d[0] == 1.0 and d[2] == 2.0
    assert d[1] == pytest.approx(math.sqrt(0.5), abs=1e-15)
    i, j, _ = pairs_within(c, r, box, gap=-0.05)  # only the corner pair overlaps (by 0.093)
    assert list(zip(i.tolist(), j.tolist(), strict=True)) == [(2, 3)]


def test_walls_do_not_wrap_and_the_height_never_does():
    c = np.array([[0.5, 1.0], [9.5, 1.0], [5.0, 0.5], [5.0, 9.5]])
    r = np.full(4, 0.5)
    i, j, d = pairs_within(c, r, Strip(10.0), gap=0.1)
    assert (i.tolist(), j.tolist(), d.tolist()) == ([0], [1], [1.0])
    i, j, d = pairs_within(c, r, Strip(10.0, "walls"), gap=0.1)
    assert i.size == 0 and j.size == 0 and d.size == 0


def test_grains_with_a_non_finite_coordinate_are_never_found():
    c = np.array([[1.0, 1.0], [np.nan, 1.0], [2.0, 1.0]])
    i, j, _ = pairs_within(c, np.ones(3), Strip(10.0), gap=5.0)
    assert (i.tolist(), j.tolist()) == ([0], [2])
    assert pairs_within(c[:1], np.ones(1), Strip(10.0))[0].size == 0


@pytest.mark.parametrize(
    ("domain", "n", "seed"),
    [(Strip(12.0), 300, 1), (Strip(12.0, "walls"), 300, 2), (Box(9.0), 400, 3)],
)
@pytest.mark.parametrize("gap", [0.0, 0.3, -0.1])
def test_pairs_equal_a_brute_force_search_on_random_packs(domain, n, seed, gap):
    rng = np.random.default_rng(seed)
    c = rng.uniform(0.0, domain.width, (n, domain.dim))
    c[:, -1] *= 0.5
    c[: n // 10, 0] += domain.width * rng.integers(-2, 3, n // 10)  # outside [0, L)
    r = rng.uniform(0.1, 0.5, n)
    i, j, d = pairs_within(c, r, domain, gap=gap)
    brute = _brute_pairs(c, r, domain, gap)
    assert [(a, b) for a, b, _ in brute] == list(zip(i.tolist(), j.tolist(), strict=True))
    assert np.allclose(d, [dist for _, _, dist in brute], rtol=0, atol=1e-12)
    assert len(brute) > 10


@pytest.mark.parametrize("domain", [Strip(12.0), Strip(12.0, "walls"), Box(9.0)])
@pytest.mark.parametrize("horizontal", [False, True])
def test_neighbours_of_points_equal_a_brute_force_search(domain, horizontal):
    rng = np.random.default_rng(7)
    c = rng.uniform(0.0, domain.width, (200, domain.dim))
    q = rng.uniform(-domain.width, 2 * domain.width, (30, domain.dim))
    q[:, -1] = rng.uniform(0.0, domain.width, 30)  # heights: no images
    within = rng.uniform(0.5, 2.0, 30)
    axes = domain.dim - 1 if horizontal else domain.dim
    periodic = ([domain.periodic] * (domain.dim - 1) + [False])[:axes]
    got = neighbours_of(q, c, domain, within, horizontal=horizontal)
    for row in range(30):
        d = c[:, :axes] - q[row, :axes]
        for axis, flag in enumerate(periodic):
            if flag:
                d[:, axis] -= domain.width * np.round(d[:, axis] / domain.width)
        expect = np.flatnonzero(np.linalg.norm(d, axis=1) <= within[row])
        assert got[row].tolist() == expect.tolist()
    assert sum(g.size for g in got) > 30


def test_bad_shapes_are_refused_with_the_expected_shape():
    with pytest.raises(InputError, match=r"\(n, 3\) array of centres"):
        pairs_within(np.zeros((4, 2)), np.ones(4), Box(10.0))
    with pytest.raises(InputError, match=r"radii has shape \(3,\), expected \(4,\)"):
        pairs_within(np.zeros((4, 2)), np.ones(3), Strip(10.0))
