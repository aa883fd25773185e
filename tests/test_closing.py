"""When pores close (docs/films.md, section 4): a hand-built scene with a known closing
order, and the union-find pass against a brute-force relabelling after every grain."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from porepack.engines.native.deposition import simulate
from porepack.errors import InputError
from porepack.measure.closing import closing_order
from porepack.packing import NONE, Packing


def hand_pack(
    x: list[float], y: list[float], r: list[float], boundary: str = "periodic"
) -> Packing:
    n = len(x)
    return Packing(
        x=np.array(x), y=np.array(y), r=np.array(r), support=np.full((n, 2), NONE),
        width=12.0, height=10.0, boundary=boundary,
    )  # fmt: skip


#: Two humps overlapping at x = 6 and across the seam (both meet at height 1.11), a lid
#: over the valley at x = 6 (grain 2, overlapping both humps), a grain in the open air
#: (3), a lid over the valley at the seam (4).
SCENE = hand_pack(
    x=[3.0, 9.0, 6.0, 3.0, 0.0], y=[0.0, 0.0, 4.0, 6.5, 4.0], r=[3.2, 3.2, 2.0, 0.5, 2.0]
)


def pixel(c, x: float, y: float) -> tuple[int, int]:
    return int((c.top - y) // c.pixel_size), int(x // c.pixel_size)


def brute_force(first: np.ndarray, n: int, periodic: bool) -> np.ndarray:
    """Closing grain of every pixel: relabel the void after each grain."""
    closing = np.full(first.shape, n, dtype=np.int64)
    done = np.zeros(first.shape, dtype=bool)
    for k in range(n):
        void = first > k
        labels, count = ndimage.label(void)  # 4-connectivity
        a, b = labels[:, 0], labels[:, -1]
        keep = (a > 0) & (b > 0) if periodic else np.zeros(a.shape, dtype=bool)
        graph = coo_matrix((np.ones(keep.sum()), (a[keep], b[keep])), shape=(count + 1,) * 2)
        _, group = connected_components(graph, directed=False)
        open_groups = np.unique(group[labels[0][labels[0] > 0]])
        connected = void & np.isin(group[labels], open_groups)
        newly = ~connected & ~done
        closing[newly] = k
        done |= newly
    return closing


def test_the_hand_built_scene_closes_its_pores_at_the_lids():
    c = closing_order(SCENE, pixel_size=0.1, top=8.0)
    assert c.first_cover.shape == (80, 120) and c.n == 5
    assert c.closing[pixel(c, 6.05, 1.55)] == 2  # under the first lid
    assert c.closing[pixel(c, 0.05, 1.55)] == 4  # under the lid across the seam
    assert c.closing[pixel(c, 11.95, 1.55)] == 4
    assert c.closing[pixel(c, 3.05, 4.05)] == 5  # open air between the lids: never
    assert c.first_cover[pixel(c, 3.05, 1.05)] == 0 and c.closing[pixel(c, 3.05, 1.05)] == 0
    covered = c.first_cover < 5
    sealed = c.sealed_cover < 5
    # every covered pixel was open until its grain came; the final pores close at 2 or 4
    assert np.array_equal(c.closing[sealed], c.sealed_cover[sealed])
    assert np.all(c.sealed_cover <= c.first_cover)
    assert set(np.unique(c.closing[~sealed]).tolist()) == {2, 4, 5}
    # grain 3 closes nothing but itself
    assert np.array_equal(c.closing == 3, c.sealed_cover == 3)
    assert np.array_equal(c.closing, brute_force(c.sealed_cover, 5, True))
    assert np.array_equal(c.closed_pores(3), ~sealed & (c.closing == 2))
    assert np.array_equal(c.closed_pores(5), ~sealed & (c.closing < 5))
    assert not (c.closed_pores(5) & covered).any()


def test_with_walls_the_seam_pore_is_two_halves():
    """Between walls nothing wraps across x = 0: lid 4 covers only the left half of the
    seam valley, which it closes against the wall; the right half stays open."""
    walls = hand_pack(list(SCENE.x), list(SCENE.y), list(SCENE.r), boundary="walls")
    c = closing_order(walls, pixel_size=0.1, top=8.0)
    assert c.closing[pixel(c, 0.05, 1.55)] == 4 and c.closing[pixel(c, 11.95, 1.55)] == 5
    assert c.closing[pixel(c, 6.05, 1.55)] == 2
    assert np.array_equal(c.closing, brute_force(c.sealed_cover, 5, False))


@pytest.mark.parametrize(("seed", "boundary"), [(1, "periodic"), (2, "walls")])
def test_a_deposited_pack_matches_the_brute_force(seed, boundary):
    p = simulate(mu=1.0, sigma=0.2, width=14.0, height=6.0, seed=seed, boundary=boundary)
    c = closing_order(p, pixel_size=0.08)
    assert np.array_equal(c.closing, brute_force(c.sealed_cover, p.n, boundary == "periodic"))
    pores = c.first_cover == p.n
    # some pores are closed cells, the open air above the pack never closes
    assert (c.closing[pores] < p.n).any() and (c.closing[0] == p.n).all()


@pytest.mark.parametrize("h", [0.03, 0.05, 0.07])
def test_touching_disks_seal_their_pores_at_every_resolution(h):
    """Disks 0 and 1 on the floor touch at (2, 1): the cusp below the contact closes with
    disk 1. Disk 2 rests on both, touching each at one point: the pocket between the three
    closes with disk 2. Only tangent contacts enclose them, which a pixel centre on a
    tangent line would leak through without the sealing."""
    s3 = 3.0**0.5
    p = hand_pack(x=[1.0, 3.0, 2.0], y=[1.0, 1.0, 1.0 + s3], r=[1.0, 1.0, 1.0])
    c = closing_order(p, pixel_size=h, top=5.0)
    cusp, pocket = pixel(c, 2.0, 0.2), pixel(c, 2.0, 1.0 + s3 / 3.0)
    assert c.first_cover[cusp] == c.first_cover[pocket] == 3  # void in the final pack
    assert c.closing[cusp] == 1 and c.closing[pocket] == 2
    assert c.closing[pixel(c, 0.2, 3.5)] == 3  # open air


def test_bad_bands_are_refused():
    with pytest.raises(InputError, match="not two pixels above the pack"):
        closing_order(SCENE, pixel_size=0.1, top=4.0)
    with pytest.raises(InputError, match="0 <= y0 < top"):
        closing_order(SCENE, pixel_size=0.1, y0=-1.0)
