"""The 3D stress campaign (``porepack stress --dim 3``) and what it found.

The campaign's machinery is tested here: its families, reproducible streams, the exact
floor lattices and drop sites, the checks on broken sphere packs, the command line. The
failures the campaign found in the sphere kernel are kept below as reduced scenes: each
failed with the kernel of 511fe24 and deposits soundly since 825e8df (the projection
sees every touched sphere, not only the first four).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from porepack.cli.app import main
from porepack.engines.native.deposition import deposit_sphere_sequence
from porepack.errors import DepositionError, InputError
from porepack.measure.invariants import check_packing
from porepack.packing import FLOOR, NONE, Packing
from porepack.study.stress import EVENT_BOUND, StressConfig, pack_problems, run_campaign
from porepack.study.stress_scenarios import (
    FAMILIES,
    FAMILIES_3D,
    families,
    floor_sites,
    make_scenario,
)


def test_a_sphere_campaign_draws_every_family_and_counts_spheres():
    report = run_campaign(StressConfig(streams=60, disks=120, seed=3, dim=3))
    assert set(report.per_family) == set(FAMILIES_3D)
    assert sum(streams for streams, _ in report.per_family.values()) == 60
    assert all(streams > 0 for streams, _ in report.per_family.values())
    assert report.disks == sum(spheres for _, spheres in report.per_family.values()) > 60 * 50
    assert 1.0 <= report.events_mean <= report.events_max <= EVENT_BOUND
    assert report.to_dict()["config"]["dim"] == 3


def test_families_and_the_dimension_check():
    assert families(2) == FAMILIES and families(3) == FAMILIES_3D
    with pytest.raises(InputError, match=r"dim must be 2 \(disks\) or 3 \(spheres\), not 4"):
        StressConfig(dim=4)


def test_sphere_streams_are_reproducible_and_differ_from_the_disk_streams():
    a, b = make_scenario(5, 17, 200, dim=3), make_scenario(5, 17, 200, dim=3)
    assert a.dim == 3 and a.describe() == b.describe()
    pa, pb = a.deposit(), b.deposit()
    assert pa.dim == 3
    for u, v in ((pa.x, pb.x), (pa.y, pb.y), (pa.z, pb.z), (pa.support, pb.support)):
        assert np.array_equal(u, v)
    assert make_scenario(5, 18, 200, dim=3).describe() != a.describe()
    # the disk campaign's stream 17 is what it was
    disk = make_scenario(5, 17, 200)
    assert disk.dim == 2 and disk.describe() != a.describe()


@pytest.mark.parametrize("family", ["floor-square", "floor-hex"])
@pytest.mark.parametrize("m", [4, 7])
def test_the_floor_layers_touch_exactly_and_their_sites_sit_on_features(family, m):
    fx, fy, sites, L = floor_sites(family, m)
    assert 2.0 * m == L and fx.size >= m * 2
    p = deposit_sphere_sequence(fx, fy, np.ones(fx.size), width=L, height=1e9)
    assert p.support.tolist() == [[FLOOR, NONE, NONE]] * fx.size  # nothing rolled
    assert check_packing(p).ok()
    # every floor sphere touches its two row neighbours exactly (distance 2)
    dx = np.abs((fx[:, None] - fx[None, :] + 0.5 * L) % L - 0.5 * L)
    dy = np.abs((fy[:, None] - fy[None, :] + 0.5 * L) % L - 0.5 * L)
    dist = np.hypot(dx, dy)
    np.fill_diagonal(dist, np.inf)
    assert dist.min() == 2.0
    assert (np.sum(dist == 2.0, axis=1) >= 2).all()
    assert ((sites >= 0) & (sites < L)).all()
    # each site is a floor centre, or equidistant from two or more floor spheres at the
    # smallest distance (an edge midpoint or a pocket centre)
    for sx, sy in sites:
        ex = np.abs((fx - sx + 0.5 * L) % L - 0.5 * L)
        ey = np.abs((fy - sy + 0.5 * L) % L - 0.5 * L)
        d = np.sort(np.hypot(ex, ey))
        assert d[0] == 0.0 or d[1] - d[0] <= 1e-12


def test_pack_problems_names_spheres():
    good = deposit_sphere_sequence(
        np.array([4.0, 4.0]), np.array([4.0, 4.0]), np.ones(2), width=10.0, height=9.0
    )
    assert pack_problems(good, height=9.0, length=2) == []

    def broken(**changes: object) -> Packing:
        fields = {
            "x": good.x, "y": good.y, "z": good.z, "r": good.r, "support": good.support,
            "width": good.width, "height": good.height, "stop": good.stop,
            "events": good.events,
        } | changes  # fmt: skip
        return Packing(**fields)  # type: ignore[arg-type]

    cases = {
        "overlap": broken(x=np.array([4.0, 5.0])),
        "unsupported spheres": broken(support=np.array([[FLOOR, NONE, NONE], [0, NONE, NONE]])),
        "spheres outside the box": broken(y=np.array([4.0, 10.5])),
        "non-finite": broken(z=np.array([1.0, np.nan])),
        "events per sphere": broken(events=np.array([1, EVENT_BOUND + 1])),
    }
    for what, p in cases.items():
        problems = " ".join(pack_problems(p, height=9.0, length=2))
        assert what in problems, (what, problems)
    assert "with 2 of 3 spheres" in " ".join(pack_problems(good, height=9.0, length=3))
    tall = broken(stop="height")
    assert "the last sphere is not the only one above" in " ".join(
        pack_problems(tall, height=9.0, length=2)
    )


def test_porepack_stress_dim_3_prints_spheres_and_writes_the_report(tmp_path, capsys):
    report = tmp_path / "stress3d.json"
    code = main(["stress", "--dim", "3", "--streams", "4", "--disks", "80", "--seed", "2",
                 "--no-progress", "--report", str(report)])  # fmt: skip
    out = capsys.readouterr().out
    assert code == (0 if "failures        0" in out else 1)
    assert "up to 80 spheres each" in out and "events per sphere mean" in out
    assert "(streams/spheres)" in out and "floor-hex" in out
    data = json.loads(report.read_text())
    assert data["config"]["dim"] == 3 and data["streams"] == 4
    assert all("--dim 3" in line for line in out.splitlines() if line.startswith("FAILED"))


def test_porepack_stress_rejects_a_third_dimension(capsys):
    assert main(["stress", "--dim", "4", "--streams", "1"]) == 2
    err = capsys.readouterr().err
    assert "--dim: invalid choice: 4" in err and len(err.strip().splitlines()) == 1


# ------------------------------------------------------------------------ findings
#
# Reduced from `porepack stress --dim 3 --streams 400 --disks 500 --seed 1` (streams 27,
# 177, 103) and `--seed 0 --disks 2000` (stream 266) by keeping the shortest failing
# prefix, then dropping spheres while the failure stays; fixed in the kernel by 825e8df.

#: Stream 27 (floor-square, box 8 = 4 d_max): ten floor spheres of a square lattice,
#: four in pockets, and a last sphere that ends overlapping floor sphere 4 by 0.55 r
#: with supports (3, 4, 6) (kernel of 11f2ae0). With the kernel of 511fe24 (two size
#: classes) it fails harder: two spheres at one place (overlap 2 r), also when the scene
#: is shifted by exactly 2, a lattice period (every coordinate exact); before, that
#: shift deposited soundly while a shift by 4 did not, so the failure depends on where
#: the seams and the neighbour-grid cells fall. Traced (plain-Python twin): the last
#: sphere lands exactly on top of the pocket sphere at (6, 0), rolls off it towards +y
#: and gathers contacts until it touches five spheres at once (the pocket sphere and
#: the four floor spheres around (6, 2)); `project` sees only the first four normals
#: (``m = min(nt, 4)``), the fifth floor sphere is in the "late" list (touched at the
#: arc's start, counted only when entered later), and the groove arc runs down into it
#: to the floor.
FLOOR_SQUARE = [
    (5.0, 1.0, 5.819718916966545), (7.0, 1.0, 3.141592653589793),
    (1.0, 3.0, 0.08762245885562968), (5.0, 3.0, 4.270904461758605),
    (7.0, 3.0, 6.224365098645221), (1.0, 5.0, 5.19979420060412),
    (7.0, 5.0, 1.5707963267948966), (1.0, 7.0, 0.0), (5.0, 7.0, 4.71238898038469),
    (7.0, 7.0, 4.572694549074507),
    (7.930282306305564, 5.096856157353763, 3.141592653589793),
    (7.0, 7.0, 1.1967990132481734), (6.0, 0.0, 1.5707963267948966),
    (1.0, 4.0, 4.71238898038469), (6.76757251046292, 2.89296954313018, 4.569247945070192),
]  # fmt: skip


def floor_square(shift: float) -> Packing:
    s = np.array(FLOOR_SQUARE)
    return deposit_sphere_sequence(
        np.mod(s[:, 0] + shift, 8.0), np.mod(s[:, 1] + shift, 8.0), np.ones(len(s)), s[:, 2],
        width=8.0, height=1e9,
    )  # fmt: skip


@pytest.mark.parametrize("shift", [0.0, 2.0])
def test_reduced_floor_square_scene_deposits_soundly(shift):
    check = check_packing(floor_square(shift))
    assert check.ok(), check


#: Stream 177 (seams, unit radius 1e-6, box 1.879e-5): ten equal spheres dropped on the
#: seam x = 0 (at 0, 1e-12 L and just below L); the last ones end overlapping by 0.77 r.
#: Multiplied by 2^20 (exact) the scene fails the same way at unit scale. Traced: the
#: failing sphere touches five spheres at once, as in the floor scene.
SEAMS = [
    (1.8790045851942375e-05, 9.395022925980583e-06, 1e-06, 0.0),
    (1.8790045851942375e-05, 9.395022925980583e-06, 1e-06, 3.141592653589793),
    (1.8790045851961165e-17, 9.395022925980583e-06, 1e-06, 0.0),
    (7.302584957749761e-07, 9.395022925980583e-06, 1e-06, 4.342990007085725),
    (1.7795928605310046e-05, 8.515391619446785e-06, 1e-06, 0.11641869411550249),
    (1.8790045851961165e-17, 9.395022925980583e-06, 1e-06, 2.189436897187016),
    (1.8790045851961162e-05, 9.879863809932032e-06, 1e-06, 0.0),
    (0.0, 9.395022925980583e-06, 1e-06, 0.0),
    (0.0, 9.818496495271852e-06, 1e-06, 3.141592653589793),
    (1.8790045851961162e-05, 9.395022925980583e-06, 1e-06, 3.141592653589793),
]
SEAMS_WIDTH = 1.8790045851961166e-05


@pytest.mark.parametrize("k", [0, 20])
def test_reduced_seam_scene_deposits_soundly(k):
    s = np.array(SEAMS) * [2.0**k, 2.0**k, 2.0**k, 1.0]
    p = deposit_sphere_sequence(
        s[:, 0], s[:, 1], s[:, 2], s[:, 3], width=SEAMS_WIDTH * 2.0**k, height=1e9
    )
    check = check_packing(p)
    assert check.ok(), check


#: Stream 103 (stack, radii {1, 10} x 1e-6, box 8e-5): 24 spheres all dropped on the
#: corner (0, 0); sphere 23 (radius 1e-6) takes more than MAX_EVENTS = 10000 events and
#: the deposition stops with a DepositionError (the bound works; the descent should not
#: need it: the stress bound is 1000 events, the disks never took more than 114).
STACK_R = [10, 10, 10, 10, 10, 1, 1, 10, 10, 10, 10, 10, 1, 10, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
STACK_THETA = [
    0.3726395386939677, 1.5707963267948966, 0.9672429605031068, 1.5707963267948966,
    1.4779395511402749, 0.6235520219223837, 0.0, 1.5707963267948966, 3.8395541024042954,
    4.71238898038469, 1.5707963267948966, 3.141592653589793, 0.0, 0.0, 4.71238898038469,
    3.141592653589793, 5.30394318148174, 4.057348703697206, 1.474938982272579,
    0.5747023517322326, 4.594275416837941, 0.0, 4.71238898038469, 0.0,
]  # fmt: skip


def test_reduced_corner_stack_deposits_within_the_event_bound():
    n = len(STACK_R)
    r = np.array(STACK_R, dtype=float) * 1e-6
    try:
        p = deposit_sphere_sequence(
            np.zeros(n), np.zeros(n), r, np.array(STACK_THETA), width=80.0 * 1e-6, height=1.0
        )
    except DepositionError as exc:
        pytest.fail(str(exc))
    assert p.events is not None and p.events.max() <= EVENT_BOUND
    assert check_packing(p).ok()


def test_the_summary_counts_failures_by_family_and_the_worst_of_the_sound_streams():
    from porepack.cli.stress import format_report
    from porepack.study.stress import Failure, StressReport

    report = StressReport(
        config=StressConfig(streams=5, disks=100, dim=3), streams=5, disks=400,
        worst_overlap=2.0, worst_support=0.7, worst_overlap_stream=1, worst_support_stream=1,
        events_mean=3.0, events_max=9, per_family={"stack": (2, 150), "seams": (3, 250)},
        failures=(Failure(1, "stack", "stream 1", "overlap 2"),
                  Failure(3, "seams", "stream 3", "overlap 1"),
                  Failure(4, "stack", "stream 4", "overlap 1")),
        seconds=1.0, sound_disks=120, sound_worst_overlap=1e-13, sound_worst_support=2e-13,
    )  # fmt: skip
    text = format_report(report)
    assert "failed by family stack 2, seams 1" in text
    assert "sound streams   2 with 120 spheres: worst overlap 1.000e-13" in text
    assert "porepack stress --dim 3 --seed 0 --start 4 --streams 1 --disks 100" in text
    assert report.to_dict()["sound_disks"] == 120


#: Stream 266 of seed 0 (two-size, radii 1 and 100 x 1024, box 800 x 1024, 88 % small by
#: number), reduced to 47 spheres and divided by 1024 (exact): the last small sphere ends
#: at the place of another (overlap 2 r). A random stream, no lattice: radii 100:1 only.
TWO_SIZE = [
    (50.04935333635237, 731.4317895718308, 100, 4.71238898038469),
    (369.5801752669807, 302.92247794890955, 100, 0.7462143001771504),
    (460.76416024309947, 491.49916553177286, 100, 1.5707963267948966),
    (378.6033705215461, 198.38239929942762, 100, 0.7946483827348948),
    (759.8932547617482, 387.3131435334044, 100, 5.331727876098219),
    (771.2398775317863, 74.59661851991122, 100, 0.0),
    (298.92359715212046, 256.75073000440534, 100, 1.0906888945797608),
    (65.49250849587818, 648.0554073833655, 100, 3.141592653589793),
    (350.47148570475304, 59.99294284836214, 100, 4.71238898038469),
    (419.50239318012086, 301.7880691711524, 1, 1.5707963267948966),
    (417.2977987245515, 79.40417265515363, 100, 4.71238898038469),
    (116.58385948277692, 496.184759032121, 100, 4.71238898038469),
    (491.5975697565573, 281.53158398862575, 100, 0.0),
    (698.0207800438152, 148.538500939567, 100, 1.5707963267948966),
    (350.6770673078707, 12.471858751516063, 100, 3.058842923179642),
    (649.4665330747996, 315.7149764669372, 100, 5.9454251757156635),
    (293.9927945013829, 79.10940787078803, 100, 4.76305070898792),
    (285.0578304836756, 89.97853926712853, 100, 3.141592653589793),
    (362.06864221469885, 583.5063149464703, 100, 1.5707963267948966),
    (232.29399131790228, 117.1058393664393, 100, 0.20039200897456763),
    (459.4311098770444, 137.04893328048007, 100, 4.71238898038469),
    (44.83729104084135, 741.7815639642987, 100, 4.71238898038469),
    (417.32580629658764, 774.8072748699907, 100, 4.194922816655873),
    (780.8339445240483, 18.023444167957514, 100, 4.630633284206527),
    (100.21110721019949, 559.3460315060807, 100, 0.0),
    (184.65738595246773, 527.8714960890941, 100, 2.5855883586652655),
    (245.78520300275048, 29.801099152659294, 100, 0.0),
    (571.9961511407585, 292.12215172429046, 100, 1.8477604441270354),
    (209.42313364391802, 147.68910055138758, 100, 4.71238898038469),
    (565.746994986356, 261.6242747144788, 100, 0.0),
    (249.986857581543, 218.49691054716098, 100, 2.6110862461810123),
    (537.4955636257489, 694.3133425404434, 100, 6.157564174686511),
    (626.1031913238954, 587.9495595683998, 100, 3.141592653589793),
    (363.09690816712686, 259.4534363350219, 100, 1.68238011688454),
    (149.24061220920706, 516.6222124615567, 100, 3.744464641319107),
    (494.8549977116266, 333.3365467415926, 1, 5.717449690572259),
    (551.0400674720665, 554.4927037469174, 100, 3.141592653589793),
    (583.4180828135153, 327.77062017097495, 100, 5.400122255425099),
    (519.7133495991282, 404.9047929033386, 100, 1.5707963267948966),
    (526.4820048568171, 322.4982008342933, 1, 0.476839832105911),
    (522.4745931626857, 270.0847183171092, 1, 0.0),
    (465.25857877602033, 282.0599563530512, 1, 1.5707963267948966),
    (429.54211727977486, 373.2597480380434, 1, 0.0),
    (441.2109810063018, 377.951475013705, 1, 2.1717794998305475),
    (450.2626696891296, 333.0050104294603, 1, 1.5707963267948966),
    (535.0435742647857, 358.34252200835897, 1, 2.815845260565767),
    (294.43783438571546, 191.06184222345553, 1, 0.0),
]  # fmt: skip


def test_reduced_two_size_scene_deposits_soundly():
    s = np.array(TWO_SIZE, dtype=float)
    p = deposit_sphere_sequence(s[:, 0], s[:, 1], s[:, 2], s[:, 3], width=800.0, height=1e9)
    check = check_packing(p)
    assert check.ok(), check


#: Stream 186 of seed 0 (floor-hex, unit radius x 7100, box 170400), reduced to 22
#: spheres (13 of the hexagonal floor, then drops on its sites): an overlap of 1.39 r
#: with the kernel of 511fe24.
FLOOR_HEX = [
    (120700.0, 92300.0, 7100.0, 3.7809881867119546),
    (134900.0, 92300.0, 7100.0, 1.5707963267948966),
    (149100.0, 92300.0, 7100.0, 0.0),
    (163300.0, 92300.0, 7100.0, 5.642204161632664),
    (113600.0, 106500.0, 7100.0, 3.141592653589793),
    (127800.0, 106500.0, 7100.0, 1.5707963267948966),
    (142000.0, 106500.0, 7100.0, 5.697763046770821),
    (156200.0, 106500.0, 7100.0, 3.0618661651409402),
    (106500.0, 120700.0, 7100.0, 0.6102495993595262),
    (120700.0, 120700.0, 7100.0, 4.900140554559298),
    (134900.0, 120700.0, 7100.0, 3.6221219479771354),
    (149100.0, 120700.0, 7100.0, 3.141592653589793),
    (163300.0, 120700.0, 7100.0, 4.71238898038469),
    (157375.73806266682, 117351.9290571338, 7100.0, 3.2824921330220524),
    (142000.0, 97033.33333333333, 7100.0, 1.5707963267948966),
    (137709.59258990546, 119012.34649024789, 7100.0, 3.141592653589793),
    (113600.0, 120700.0, 7100.0, 3.9694109648605664),
    (156200.0, 97033.33333333333, 7100.0, 1.5707963267948966),
    (151698.8597253013, 107389.0338835687, 7100.0, 2.796560094962668),
    (147765.6726835406, 105302.06241873451, 7100.0, 4.71238898038469),
    (120700.0, 111233.33333333333, 7100.0, 2.547129675033731),
    (142000.0, 106500.0, 7100.0, 2.1481442715367103),
]  # fmt: skip


def test_reduced_floor_hex_scene_deposits_soundly():
    s = np.array(FLOOR_HEX)
    p = deposit_sphere_sequence(s[:, 0], s[:, 1], s[:, 2], s[:, 3], width=170400.0, height=1e9)
    check = check_packing(p)
    assert check.ok(), check


# ------------------------ findings of the first campaigns (kernel of 825e8df), now fixed


@pytest.mark.parametrize("stream", [2161, 2019])
def test_check_packing_takes_a_rest_on_coplanar_support_normals(stream):
    # seed 0, lattice stream 2161 (sphere 143) and stack stream 2019 (sphere 5): a sphere
    # on top of one support with two side contacts in one vertical plane (normals (0, 0,
    # 1) and (+-0.921, +-0.2, 1/3), or (+-0.943, 0, 1/3)), a balance the kernel records
    # with three supports. check_packing's Gram matrix of the normals is exactly
    # singular there and np.linalg.solve raises LinAlgError (727 of the 800 failed
    # streams of the campaign); least squares accepts the rest.
    p = make_scenario(0, stream, 2000, dim=3).deposit()
    i = {2161: 143, 2019: 5}[stream]
    assert forces_balance(p, i)
    check = check_packing(p)
    assert check.ok(), check


def forces_balance(p: Packing, i: int) -> bool:
    """Whether gravity on sphere ``i`` decomposes onto its recorded supports' normals with
    no pulling force (least squares, robust to coplanar normals)."""
    assert p.z is not None
    sup = [int(k) for k in p.support[i] if k >= 0]
    L = p.width
    normals = []
    for k in sup:
        d = np.array([(p.x[i] - p.x[k] + 0.5 * L) % L - 0.5 * L,
                      (p.y[i] - p.y[k] + 0.5 * L) % L - 0.5 * L, p.z[i] - p.z[k]])  # fmt: skip
        normals.append(d / np.linalg.norm(d))
    N = np.array(normals).T
    mu = np.linalg.lstsq(N, np.array([0.0, 0.0, 1.0]), rcond=None)[0]
    return bool(mu.min() >= -1e-9 and np.linalg.norm(N @ mu - [0.0, 0.0, 1.0]) <= 1e-9)


def test_floor_square_stream_17_rests_only_where_the_supports_balance_gravity():
    # seed 0, stream 17 (floor-square, scale 7100, 121 floor spheres): sphere 1553 rests
    # on 1401 (normal (0.5, 0.5, 0.707)) and 1524, 1538 (normals (0, 1, 0) and
    # (0, -1, 0)): wedged at the equators of two spheres opposite each other, nothing
    # holds it in x, and the groove of 1401 with either side sphere is a way down; the
    # record looked like the "held from both sides" rest; 12 such spheres in this pack.
    # The cause: no subset of the normals passed the projection's tolerance (two of them
    # exactly opposite), and the fallback declared a balance; it now takes the subset
    # that moves least into the others, and the sphere rolls on.
    p = make_scenario(0, 17, 2000, dim=3).deposit()
    bad = [i for i in range(p.n) if (p.support[i] >= 0).all() and not forces_balance(p, i)]
    assert bad == [], bad[:5]


#: Stream 1082 of seed 0 (floor-hex, unit radius x 1e6, box 1.4e7), reduced to 20
#: spheres (radius 1e6): the last ends overlapping another by 0.23 r. Divided by 1e6
#: (which rounds) the scene deposits soundly: a case that rounding decides.
FLOOR_HEX_OPEN = [
    (5000000.0, 875000.0, 3.141592653589793),
    (7000000.0, 875000.0, 4.71238898038469),
    (9000000.0, 875000.0, 4.71238898038469),
    (5000000.0, 11375000.0, 4.71238898038469),
    (7000000.0, 11375000.0, 3.253738749236571),
    (9000000.0, 11375000.0, 1.5707963267948966),
    (4000000.0, 13125000.0, 0.046280300593870574),
    (6000000.0, 13125000.0, 1.5707963267948966),
    (8000000.0, 13125000.0, 0.0),
    (10000000.0, 13125000.0, 4.641556066732996),
    (5500000.0, 12250000.0, 3.141592653589793),
    (8000000.0, 13125000.0, 1.5707963267948966),
    (8242652.019053232, 13963831.688012024, 1.5707963267948966),
    (3000000.0, 3208333.3333333335, 2.438586377164998),
    (6000000.0, 1458333.3333333335, 3.902874197813763),
    (4292400.670237784, 2850627.3690923597, 4.498617901484685),
    (8000000.0, 11958333.333333334, 0.0),
    (8470761.888999786, 13155249.07859151, 0.0),
    (5500000.0, 1750000.0, 0.0),
    (7000000.0, 13125000.0, 3.4620902598529595),
]  # fmt: skip


def test_reduced_floor_hex_scene_at_scale_1e6_deposits_soundly():
    s = np.array(FLOOR_HEX_OPEN)
    p = deposit_sphere_sequence(
        s[:, 0], s[:, 1], np.full(len(s), 1e6), s[:, 2], width=1.4e7, height=1e12
    )
    check = check_packing(p)
    assert check.ok(), check


@pytest.mark.slow
def test_a_long_sphere_campaign_has_no_failures():
    report = run_campaign(StressConfig(streams=1000, disks=1000, seed=2026, dim=3))
    assert report.disks > 700_000
    assert report.failures == (), report.failures[:3]
    assert report.worst_overlap <= 1e-9 and report.worst_support <= 1e-9
