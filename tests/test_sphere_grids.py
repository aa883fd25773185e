"""The sphere kernel's grids, one per factor-2 size class (docs/broad-psd-design.md, section 2):
the classes, their bookkeeping, searches across classes, the near-tie lists, and packs equal
to those of the two-grid kernel before them."""

from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest

from porepack import deposit_sphere_sequence
from porepack.domain import Box
from porepack.engines.native.dimensions import MAX_CLASSES, SphereGrids, class_count
from porepack.engines.native.sphere_kernel.grid import fall
from porepack.psd import make_psd
from porepack.stream import ParticleStream


@pytest.mark.parametrize(
    ("rmin", "classes"),
    [(1.0, 1), (0.5, 1), (0.49, 2), (0.25, 2), (0.24, 3), (1 / 60, 6), (1e-3, MAX_CLASSES)],
)
def test_the_classes_are_the_halvings_of_rmax_down_to_rmin_at_most_eight(rmin, classes):
    assert class_count(rmin, 1.0) == classes
    grids = SphereGrids.empty(40.0, rmin, 1.0, 2)
    assert grids.classes == classes
    assert grids.sizes[:, 1].tolist() == [0.5 ** (classes - 1 - j) for j in range(classes)]


def test_a_radius_goes_to_the_first_class_that_holds_it_with_cells_of_its_diameter():
    grids = SphereGrids.empty(10.0, 0.1, 1.0, 3)
    assert grids.sizes.tolist() == [[0.25, 0.125], [0.5, 0.25], [1.0, 0.5], [2.0, 1.0]]
    assert grids.layout.tolist() == [
        [40, 3, 0, 0],
        [20, 3, 4800, 1600],
        [10, 3, 6000, 2000],
        [5, 3, 6300, 2100],
    ]
    assert grids.head.size == 6375 and grids.coltop.size == 2125
    assert [grids.class_of(r) for r in (0.01, 0.125, 0.1250001, 0.5, 0.75, 1.0, 3.0)] == [
        0, 0, 1, 2, 3, 3, 3,
    ]  # fmt: skip
    # a forced cell width scales every class
    assert SphereGrids.empty(10.0, 0.1, 1.0, 3, 2.0).layout[:, 0].tolist() == [20, 10, 5, 2]


def test_growing_one_class_keeps_the_cells_of_every_class():
    grids = SphereGrids.empty(10.0, 0.1, 1.0, 2)
    for j in range(grids.classes):
        grids.cells(j)[1, 0, j] = 10 + j
        grids.column_tops(j)[0, j] = 1
    before = [grids.cells(j).copy() for j in range(grids.classes)]
    grids.grow(1, 5)
    assert grids.layout[:, 1].tolist() == [2, 5, 2, 2]
    assert grids.head.size == sum(int(nc) ** 2 * int(k) for nc, k, _, _ in grids.layout)
    for j in range(grids.classes):
        cells = grids.cells(j)
        assert np.array_equal(cells[:2], before[j])
        assert (cells[2:] == -1).all()
        assert grids.column_tops(j)[0, j] == 1
    grids.grow(1, 6)  # doubling wins over the minimum
    assert grids.layout[1, 1] == 10


def test_a_small_sphere_in_a_fine_class_stops_a_large_falling_sphere():
    """A sphere of radius 0.1 on the floor (class 0 of four, cells 0.25 wide); a unit sphere
    dropped 0.5 beside it meets it at 0.1 + sqrt(1.1**2 - 0.5**2), rolls off it and comes
    to rest on the floor touching it, sqrt(1.1**2 - 0.9**2) away. Missed, it would fall
    straight to the floor, through it."""
    p = deposit_sphere_sequence(
        np.array([2.0, 2.0]), np.array([2.0, 2.5]), np.array([0.1, 1.0]), width=10.0,
        height=1e9,
    )  # fmt: skip
    assert p.n == 2
    assert p.centres[0].tolist() == [2.0, 2.0, 0.1]
    x, y, z = p.centres[1]
    assert x == pytest.approx(2.0, abs=1e-12)
    assert y == pytest.approx(2.0 + math.sqrt(0.4), abs=1e-12)
    assert z == pytest.approx(1.0, abs=1e-12)


def _one_cell_scene(distances: list[tuple[float, float]]) -> tuple[np.ndarray, ...]:
    """Unit spheres on the floor at ``(3 + dx, 3 + dy)``, all in one cell of a one-class
    grid, met in index order by a search."""
    grids = SphereGrids.empty(8.0, 1.0, 1.0, 2)
    n = len(distances)
    pos = np.array([[3.0 + dx, 3.0 + dy, 1.0, 1.0] for dx, dy in distances])
    link = np.append(np.arange(1, n), -1).astype(np.int32)
    grids.cells(0)[0, 1, 1] = 0
    grids.column_tops(0)[1, 1] = 0
    return pos, link, grids.head, grids.coltop, grids.layout, grids.sizes


def test_a_near_tie_list_full_of_lower_contacts_still_takes_the_late_ties():
    """Eighteen spheres met in order of increasing contact height fill the 16 slots; the two
    highest, at the same height, come last. They must both be listed (the lower entries
    can no longer be ties and make room)."""
    diagonal = [((1.35 - 0.05 * i) / math.sqrt(2.0),) * 2 for i in range(18)]
    pos, *grid = _one_cell_scene([*diagonal, (0.4, 0.0), (-0.4, 0.0)])
    tie_k = np.empty(16, dtype=np.int64)
    tie_key = np.empty(16)
    tie_class = np.empty(16, dtype=np.int64)
    j, z, ntie = fall.py_func(
        3.0, 3.0, np.inf, 1.0, np.empty(0, dtype=np.int64), 0, pos, *grid, np.zeros(1, np.int64),
        8.0, tie_k, tie_key, tie_class,
    )  # fmt: skip
    assert (j, z) == (18, 1.0 + math.sqrt(4.0 - 0.16))
    assert {18, 19} <= set(tie_k[:ntie].tolist())
    assert all(tie_key[i] >= z - 1e-9 for i in range(ntie) if tie_k[i] in (18, 19))


def test_more_live_near_ties_than_the_list_holds_are_reported_not_dropped():
    """Seventeen spheres on a ring under the falling sphere: all met at one height (within
    the tie tolerance), one more than the 16 slots: the search says so (-1)."""
    ring = [(0.8 * math.cos(a), 0.8 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 18)[:17]]
    pos, *grid = _one_cell_scene(ring)
    tie_k = np.empty(16, dtype=np.int64)
    j, _, ntie = fall.py_func(
        3.0, 3.0, np.inf, 1.0, np.empty(0, dtype=np.int64), 0, pos, *grid, np.zeros(1, np.int64),
        8.0, tie_k, np.empty(16), np.empty(16, np.int64),
    )  # fmt: skip
    assert ntie == -1 and j >= 0


def test_a_sphere_meeting_a_ring_of_twelve_near_ties_at_once_rests_on_three_of_them():
    """Twelve spheres of radius 0.1 on a ring of radius 0.55 on the floor (class 0 of four),
    a unit sphere (class 3) dropped on its centre: it meets all twelve at the height
    0.1 + sqrt(1.1**2 - 0.55**2) (to rounding) and rests there on three of them. (Which
    three depends on the order the near ties are met in; see docs/broad-psd-design.md,
    section 2: the one pack known to differ from the two-grid kernel's.)"""
    a = 2.0 * math.pi * np.arange(12) / 12
    x = np.append(5.0 + 0.55 * np.cos(a), 5.0)
    y = np.append(5.0 + 0.55 * np.sin(a), 5.0)
    r = np.append(np.full(12, 0.1), 1.0)
    p = deposit_sphere_sequence(x, y, r, width=10.0, height=1e9)
    assert p.n == 13 and p.stop == "stream_end"
    assert np.allclose(p.centres[:12, 2], 0.1, rtol=0, atol=1e-15)  # the ring on the floor
    assert p.centres[12].tolist() == pytest.approx(
        [5.0, 5.0, 0.1 + math.sqrt(1.1**2 - 0.55**2)], abs=1e-9
    )
    assert len(set(p.support[12].tolist())) == 3 and all(0 <= k < 12 for k in p.support[12])


def _pack_hash(p) -> str:  # type: ignore[no-untyped-def]
    h = hashlib.sha256()
    for a in (p.centres, p.r, p.support, p.events):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]


#: ``(s_ln, seed, spheres, hash)``: lognormal streams (``law lognormal``, weight 1/r^3) in
#: a box of 4.5 largest diameters; the hashes are of the packs of the two-grid kernel of
#: main at 50205a4 (sha256 of centres, radii, supports and events, first 16 hex digits).
LOGNORMAL_PACKS = [
    (0.0, 1, 2000, "ea7305d37066b10d"),
    (0.4, 2, 3000, "a778362b02293273"),
    (0.8, 3, 4000, "6121ba3ed1b344e6"),
    (1.0, 4, 4000, "4dd6d7767e6b5f6d"),
    (1.15, 5, 4000, "e6fa8ae1acdf3186"),
]

#: ``(rmin, seed, spheres, hash)``: radii log-uniform in ``[rmin, 1]`` (the first sphere of
#: radius 1), uniform drops in a box of side 8.5; hashes from main at 50205a4, as above.
#: A size ratio of 1000 has ten factor-2 classes, so its finest ones are merged.
LOG_UNIFORM_PACKS = [
    (1 / 60, 6, 4000, "e3bbc025719f49ba"),
    (1e-3, 7, 4000, "788fae5c80d0d40a"),
]


@pytest.mark.parametrize(("s_ln", "seed", "n", "expected"), LOGNORMAL_PACKS)
def test_broad_lognormal_packs_are_those_of_the_two_grid_kernel(s_ln, seed, n, expected):
    psd = make_psd("lognormal", 1.0, math.sqrt(math.expm1(s_ln * s_ln)), weight_exponent=3)
    width = 4.5 * 2.0 * psd.rmax
    x, y, r, theta = ParticleStream(seed=seed, psd=psd, domain=Box(width)).take(0, n)
    p = deposit_sphere_sequence(x, y, r, theta, width=width, height=1e300)
    assert p.n == n
    assert _pack_hash(p) == expected


@pytest.mark.parametrize(("rmin", "seed", "n", "expected"), LOG_UNIFORM_PACKS)
def test_log_uniform_packs_are_those_of_the_two_grid_kernel(rmin, seed, n, expected):
    rng = np.random.default_rng(seed)
    width = 8.5
    x = rng.random(n) * width
    y = rng.random(n) * width
    r = np.exp(rng.uniform(math.log(rmin), 0.0, n))
    r[0] = 1.0
    theta = rng.random(n) * 2 * math.pi
    p = deposit_sphere_sequence(x, y, r, theta, width=width, height=1e300)
    assert p.n == n
    assert _pack_hash(p) == expected
