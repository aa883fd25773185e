"""Hand-built sphere scenes with exact answers (docs/spheres-design.md, the last section).

Each scene drops a few spheres with `deposit_sphere_sequence`: the first ones land on the
empty floor where they are dropped (they touch at most tangentially), the last one is the
sphere under test, whose rest position and supports are known in closed form.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.engines.native import sphere_kernel as kernel
from porepack.engines.native.deposition import deposit_sphere_sequence
from porepack.errors import DepositionError
from porepack.measure.invariants import check_packing
from porepack.packing import FLOOR, NONE, Packing

ON_FLOOR = [FLOOR, NONE, NONE]


def drop(
    x: list[float], y: list[float], r: list[float], theta: list[float] | None = None, *, L: float
) -> Packing:
    """Deposit the given spheres in a box of side ``L`` (wrapping the drop points)."""
    p = deposit_sphere_sequence(
        np.mod(np.array(x), L),
        np.mod(np.array(y), L),
        np.array(r),
        None if theta is None else np.array(theta),
        width=L,
        height=1e9,
    )
    assert p.stop == "stream_end" and p.n == len(x)
    assert check_packing(p).ok()
    return p


def periodic_gap(a: float, b: float, L: float) -> float:
    """|a - b| as a minimum image in a period ``L``."""
    return abs((a - b + 0.5 * L) % L - 0.5 * L)


def test_one_sphere_rests_on_the_floor_where_it_was_dropped():
    p = drop([3.25], [7.5], [0.75], L=10.0)
    assert (p.x[0], p.y[0], p.z[0]) == (3.25, 7.5, 0.75)
    assert p.support.tolist() == [ON_FLOOR]


# ------------------------------------------------------------------ tetrahedral pocket

#: Offsets of the drop point from the centroid, inside the triangle's projection (whose
#: circumradius is 2 / sqrt(3) = 1.155 for unit spheres): centre, near each vertex, on
#: the way to each edge.
POCKET_DROPS = [(0.0, 0.0), (0.1, 0.05), (-0.3, 0.2), (0.4, -0.3), (0.0, 0.9), (-0.7, -0.35)]


def triangle(cx: float, cy: float, r: float) -> tuple[list[float], list[float]]:
    """Three spheres of radius ``r`` touching pairwise on the floor around ``(cx, cy)``."""
    rad = 2.0 * r / math.sqrt(3.0)
    angles = [math.pi / 2, math.pi / 2 + 2 * math.pi / 3, math.pi / 2 + 4 * math.pi / 3]
    return [cx + rad * math.cos(a) for a in angles], [cy + rad * math.sin(a) for a in angles]


@pytest.mark.parametrize(("dx", "dy"), POCKET_DROPS)
@pytest.mark.parametrize(
    ("cx", "cy"),
    [(5.0, 5.0), (0.0, 5.0), (5.0, 0.0), (0.0, 0.0), (0.4, 9.8)],
    ids=["middle", "seam-x", "seam-y", "corner", "near-corner"],
)
def test_a_sphere_dropped_over_three_touching_ones_rests_in_the_tetrahedral_pocket(cx, cy, dx, dy):
    r, L = 1.0, 10.0
    fx, fy = triangle(cx, cy, r)
    p = drop([*fx, cx + dx], [*fy, cy + dy], [r] * 4, L=L)
    assert p.support[:3].tolist() == [ON_FLOOR] * 3
    # the regular tetrahedron of edge 2r: apex 2r sqrt(2/3) above the base centres
    assert periodic_gap(p.x[3], cx, L) <= 1e-12
    assert periodic_gap(p.y[3], cy, L) <= 1e-12
    assert p.z[3] == pytest.approx(r + 2.0 * r * math.sqrt(2.0 / 3.0), abs=1e-12)
    assert p.support[3].tolist() == [0, 1, 2]


# ------------------------------------------------------------ exact on-top landings


@pytest.mark.parametrize("theta", [0.0, 1.0, 2.5, 4.0, 5.9])
def test_on_top_of_a_smaller_floor_sphere_it_rolls_in_direction_theta_to_the_floor(theta):
    # the floor (z = r) comes before the support's equator (z = r_a) when r > r_a, so the
    # sphere stops touching it: horizontal distance sqrt(R^2 - (r - r_a)^2)
    ra, r, L, c = 1.0, 2.0, 20.0, 10.0
    p = drop([c, c], [c, c], [ra, r], [0.0, theta], L=L)
    reach = math.sqrt((r + ra) ** 2 - (r - ra) ** 2)
    assert p.x[1] == pytest.approx(c + reach * math.cos(theta), abs=1e-12)
    assert p.y[1] == pytest.approx(c + reach * math.sin(theta), abs=1e-12)
    assert p.z[1] == r
    assert p.support[1].tolist() == ON_FLOOR


@pytest.mark.parametrize("theta", [0.0, 1.0, 4.0])
def test_on_top_of_a_larger_floor_sphere_it_leaves_at_the_equator_and_falls(theta):
    # for r < r_a the support's equator (z = r_a) comes before the floor: the sphere
    # leaves it there, at horizontal distance r + r_a, and falls straight to the floor
    ra, r, L, c = 3.0, 1.0, 30.0, 10.0
    p = drop([c, c], [c, c], [ra, r], [0.0, theta], L=L)
    assert p.x[1] == pytest.approx(c + (r + ra) * math.cos(theta), abs=1e-12)
    assert p.y[1] == pytest.approx(c + (r + ra) * math.sin(theta), abs=1e-12)
    assert p.z[1] == r
    assert p.support[1].tolist() == ON_FLOOR


@pytest.mark.parametrize("theta", [0.3, 2.0, 3.9])
def test_a_stack_on_one_point_leaves_in_the_tie_direction(theta):
    # equal spheres dropped at one (x, y): the second lands on top of the first, rolls to
    # its equator in direction theta and falls to the floor beside it, touching it
    L, c = 10.0, 0.0  # on the corner of the box, so the roll crosses both seams
    p = drop([c, c], [c, c], [1.0, 1.0], [0.0, theta], L=L)
    assert periodic_gap(p.x[1], 2.0 * math.cos(theta), L) <= 1e-12
    assert periodic_gap(p.y[1], 2.0 * math.sin(theta), L) <= 1e-12
    assert p.z[1] == 1.0
    assert 0.0 <= p.x[1] < L and 0.0 <= p.y[1] < L


# ------------------------------------------------------------------------- grooves


@pytest.mark.parametrize("gap", [0.1, 0.5, 1.5])
@pytest.mark.parametrize("side", [1.0, -1.0])
def test_between_two_floor_spheres_with_a_gap_it_runs_down_the_groove_and_falls(gap, side):
    # two unit spheres D = 2 + gap apart; the falling unit sphere lands on one, rolls into
    # their groove, runs down the groove circle (radius q = sqrt(4 - D^2 / 4)) to its
    # equator, where both forces vanish, and falls to the floor beside the pair
    L, c = 20.0, 10.0
    D = 2.0 + gap
    p = drop([c, c + D, c + 0.5 * D + 0.3], [c, c, c + side * 0.2], [1.0] * 3, L=L)
    q = math.sqrt(4.0 - 0.25 * D * D)
    assert p.x[2] == pytest.approx(c + 0.5 * D, abs=1e-12)
    assert p.y[2] == pytest.approx(c + side * q, abs=1e-12)
    assert p.z[2] == pytest.approx(1.0, abs=1e-15)
    assert p.support[2].tolist() == ON_FLOOR


def test_a_drop_on_the_midline_of_two_floor_spheres_leaves_the_groove_top_by_theta():
    # dropped exactly above the midpoint of two touching unit spheres, the sphere lands on
    # both at the top of their groove circle (an unstable balance); the tie direction
    # picks the side: theta = pi/2 (+y) and 3 pi/2 (-y)
    L, c = 20.0, 10.0
    for theta, side in ((0.5 * math.pi, 1.0), (1.5 * math.pi, -1.0)):
        p = drop([c - 1.0, c + 1.0, c], [c, c, c], [1.0] * 3, [0.0, 0.0, theta], L=L)
        assert p.x[2] == pytest.approx(c, abs=1e-12)
        assert p.y[2] == pytest.approx(c + side * math.sqrt(3.0), abs=1e-12)
        assert p.z[2] == 1.0 and p.support[2].tolist() == ON_FLOOR


def tilted_groove_release(ca: np.ndarray, cb: np.ndarray, Ra: float, Rb: float, c0: np.ndarray):
    """Where a sphere running down the groove circle of ``a`` and ``b`` from ``c0`` lets go.

    Independent of the kernel: the circle by its centre and radius, the descent by
    bisection on the angle for the first point where one contact force (gravity
    decomposed onto the two normals) reaches zero. Returns the point and which support
    (0 for a, 1 for b) still pushes there.
    """
    axis = cb - ca
    D = float(np.linalg.norm(axis))
    u = axis / D
    sa = (Ra * Ra - Rb * Rb + D * D) / (2.0 * D)
    centre = ca + sa * u
    q = math.sqrt(Ra * Ra - sa * sa)
    w = np.array([0.0, 0.0, 1.0]) - u[2] * u
    w /= np.linalg.norm(w)
    v = np.cross(u, w)
    start = c0 - centre
    t_start = math.atan2(float(start @ v), float(start @ w))  # angle from the top

    def point(t: float) -> np.ndarray:
        return centre + q * (math.cos(t) * w + math.sin(t) * v)

    def forces(t: float) -> np.ndarray:
        c = point(t)
        N = np.c_[(c - ca) / Ra, (c - cb) / Rb]
        return np.linalg.lstsq(N, np.array([0.0, 0.0, 1.0]), rcond=None)[0]

    direction = 1.0 if t_start >= 0 else -1.0
    lo, hi = t_start, direction * math.pi
    assert forces(lo).min() > 0 > forces(hi).min()
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if forces(mid).min() > 0 else (lo, mid)
    f = forces(hi)
    return point(hi), int(np.argmax(f))


def meridian_hit(c_a: np.ndarray, R_a: float, c0: np.ndarray, c_b: np.ndarray, R_b: float):
    """The first point of the meridian roll on ``a`` from ``c0`` at distance ``R_b`` of
    ``c_b`` (by bisection; the roll must meet ``b`` before ``a``'s equator)."""
    h = np.array([c0[0] - c_a[0], c0[1] - c_a[1], 0.0])
    h /= np.linalg.norm(h)
    lo, hi = math.asin(float(np.hypot(*(c0 - c_a)[:2])) / R_a), 0.5 * math.pi

    def at(t: float) -> np.ndarray:
        return c_a + R_a * (math.sin(t) * h + math.cos(t) * np.array([0.0, 0.0, 1.0]))

    assert np.linalg.norm(at(lo) - c_b) > R_b > np.linalg.norm(at(hi) - c_b)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if np.linalg.norm(at(mid) - c_b) > R_b else (lo, mid)
    return at(hi)


@pytest.mark.parametrize(("dx", "dy"), [(0.5, 0.1), (0.9, -0.3), (1.3, 0.5), (1.3, -0.7)])
def test_a_tilted_groove_of_unequal_spheres_releases_the_pulling_support(dx, dy):
    # floor spheres b (radius 1, dropped first) and a (radius 2) with a gap of 0.6; a unit
    # sphere lands on a, rolls into their groove (its axis tilts down towards b) with both
    # forces positive, runs down the groove circle until a's force falls to zero, then
    # rolls on b alone
    # along its meridian to that one's equator (at or above the floor) and falls to the
    # floor at horizontal distance R from its centre, in the direction of the release
    L = 24.0
    ra, rb, r = 2.0, 1.0, 1.0
    Ra, Rb = r + ra, r + rb
    D = math.sqrt((ra + rb) ** 2 - (ra - rb) ** 2) + 0.6
    ca = np.array([10.0, 10.0, ra])
    cb = np.array([10.0 + D, 10.0, rb])
    p = drop([cb[0], ca[0], ca[0] + dx], [cb[1], ca[1], ca[1] + dy], [rb, ra, r], L=L)
    assert p.support[:2].tolist() == [ON_FLOOR] * 2
    # the fall lands on a (the drop point is out of b's reach)
    assert math.hypot(ca[0] + dx - cb[0], dy) > Rb
    landing = np.array([ca[0] + dx, ca[1] + dy, ca[2] + math.sqrt(Ra**2 - dx**2 - dy**2)])
    touch_b = meridian_hit(ca, Ra, landing, cb, Rb)
    N = np.c_[(touch_b - ca) / Ra, (touch_b - cb) / Rb]
    assert np.linalg.lstsq(N, np.array([0.0, 0.0, 1.0]), rcond=None)[0].min() > 0
    release, keeps = tilted_groove_release(ca, cb, Ra, Rb, touch_b)
    assert keeps == 1
    c_k, R_k = (ca, Ra) if keeps == 0 else (cb, Rb)
    assert release[2] >= c_k[2] >= r  # released above the kept one's equator
    away = release[:2] - c_k[:2]
    expect = c_k[:2] + R_k * away / np.linalg.norm(away)
    assert p.x[2] == pytest.approx(expect[0], abs=1e-12)
    assert p.y[2] == pytest.approx(expect[1], abs=1e-12)
    assert p.z[2] == r and p.support[2].tolist() == ON_FLOOR


# ------------------------------------------------------------- four contacts at once


@pytest.mark.parametrize(("dx", "dy"), [(0.0, 0.0), (0.1, 0.05), (-0.3, 0.2), (0.4, -0.3)])
def test_the_square_pocket_of_four_equal_spheres_holds_a_sphere_above_its_centre(dx, dy):
    # four unit spheres at the corners of a square of side 2 (each touching two): the
    # sphere ends touching all four, sqrt(2) above their centres; its projection lies on
    # the diagonal of any three, so the record names three of the four, none pulling
    L, c = 20.0, 5.0
    fx, fy = [c - 1, c + 1, c - 1, c + 1], [c - 1, c - 1, c + 1, c + 1]
    p = drop([*fx, c + dx], [*fy, c + dy], [1.0] * 5, L=L)
    assert p.x[4] == pytest.approx(c, abs=1e-12) and p.y[4] == pytest.approx(c, abs=1e-12)
    assert p.z[4] == pytest.approx(1.0 + math.sqrt(2.0), abs=1e-12)
    sup = p.support[4].tolist()
    assert len(set(sup)) == 3 and set(sup) <= {0, 1, 2, 3}
    for k in range(4):
        gap = math.dist((p.x[4], p.y[4], p.z[4]), (fx[k], fy[k], 1.0))
        assert gap == pytest.approx(2.0, abs=1e-12)


# ------------------------------------------------------------------ the event bound


def test_a_sphere_past_the_event_bound_is_an_error_naming_it(monkeypatch):
    # the kernel reads MAX_EVENTS as a compile-time constant; its plain-Python twin reads
    # the module global at run time, so the bound is forced small on the twin
    monkeypatch.setattr(kernel.chunk, "MAX_EVENTS", 1)
    monkeypatch.setattr(kernel, "deposit_spheres_chunk", kernel.deposit_spheres_chunk.py_func)
    # sphere 2 lands on sphere 0, rolls into the groove with sphere 1, leaves it at the
    # groove's equator and falls to the floor: two events (a fall and the roll that
    # follows it count as one), where the floor spheres take one
    x, y = [10.0, 12.5, 11.55], [10.0, 10.0, 10.2]
    with pytest.raises(
        DepositionError, match=r"sphere 2 \(x=11\.55, y=10\.2, r=1\.0\) took more than 1 events"
    ):
        deposit_sphere_sequence(np.array(x), np.array(y), np.ones(3), width=20.0, height=1e9)
    # the first two (one event each) deposit under the same bound
    p = deposit_sphere_sequence(np.array(x[:2]), np.array(y[:2]), np.ones(2), width=20.0,
                                height=1e9)  # fmt: skip
    assert p.n == 2
