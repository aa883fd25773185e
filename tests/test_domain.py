"""The domain: the strip's record, its kind and dimension, and the wrapping it owns."""

from __future__ import annotations

import numpy as np
import pytest

from porepack.domain import DOMAINS, Box, Strip, as_domain, domain_from_dict
from porepack.errors import InputError


@pytest.mark.parametrize("boundary", ["periodic", "walls"])
def test_a_strip_round_trips_through_its_record(boundary):
    strip = Strip(12.5, boundary)
    record = strip.to_dict()
    assert record == {"kind": "strip", "width": 12.5, "boundary": boundary}
    assert Strip.from_dict(record) == strip
    assert domain_from_dict(record) == strip


def test_a_strip_is_a_two_dimensional_domain_registered_by_kind():
    assert Strip.kind == "strip" and Strip(3.0).dim == 2
    assert {"strip": Strip, "box": Box} == DOMAINS


def test_the_kind_and_dimension_are_not_fields():
    # class-level constants, so neither the constructor nor equality sees them
    assert Strip(4.0, "walls") == Strip(width=4.0, boundary="walls")
    with pytest.raises(TypeError):
        Strip(4.0, "walls", "strip")  # type: ignore[call-arg]


def test_a_strip_record_without_boundary_is_periodic():
    assert Strip.from_dict({"kind": "strip", "width": 4}) == Strip(4.0, "periodic")


@pytest.mark.parametrize(
    ("record", "message"),
    [
        ({"width": 4.0}, "needs a 'kind'"),
        ({"kind": "tube", "width": 4.0}, "unknown domain kind 'tube'; known kinds: strip, box"),
        ({"kind": "strip"}, "lacks the key 'width'"),
        ({"kind": "strip", "width": -1.0}, "width must be positive"),
        ({"kind": "strip", "width": 4.0, "boundary": "open"}, "unknown boundary 'open'"),
        ([4.0], "needs a 'kind'"),
    ],
)
def test_bad_domain_records_name_the_problem(record, message):
    with pytest.raises(InputError, match=message):
        domain_from_dict(record)


def test_a_record_of_another_kind_is_not_a_strip():
    with pytest.raises(InputError, match="kind 'box' is not a 'strip'"):
        Strip.from_dict({"kind": "box", "width": 4.0})


def test_as_domain_passes_a_strip_and_makes_a_periodic_strip_of_a_number():
    walls = Strip(5.0, "walls")
    assert as_domain(walls) is walls
    assert as_domain(np.float32(6.0)) == Strip(6.0, "periodic")
    for bad in ("6", None, True):
        with pytest.raises(InputError, match="domain must be a Strip or a strip width"):
            as_domain(bad)


def test_wrapping_and_minimum_image_follow_the_boundary():
    periodic, walls = Strip(10.0), Strip(10.0, "walls")
    assert float(periodic.wrap(-1.0)) == 9.0 and float(walls.wrap(-1.0)) == -1.0
    assert float(periodic.minimum_image(9.0)) == -1.0
    assert float(walls.minimum_image(9.0)) == 9.0


def test_a_box_is_a_three_dimensional_periodic_domain_with_a_record():
    box = Box(6.0)
    assert box.kind == "box" and box.dim == 3 and box.periodic
    assert box.to_dict() == {"kind": "box", "width": 6.0, "boundary": "periodic"}
    assert domain_from_dict(box.to_dict()) == box
    assert as_domain(box) is box


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: Box(4.0, "walls"), "periodic in x and y"),
        (lambda: Box(-1.0), "width must be positive"),
        (lambda: Box(float("nan")), "finite number"),
        (lambda: Box.from_dict({"kind": "strip", "width": 4.0}), "is not a 'box'"),
        (lambda: Box.from_dict({"kind": "box"}), "lacks the key 'width'"),
    ],
)
def test_bad_boxes_are_refused_with_the_fix(call, message):
    with pytest.raises(InputError, match=message):
        call()


def test_the_box_wraps_and_takes_minimum_images_in_both_directions():
    box = Box(10.0)
    assert box.wrap([-0.5, 10.0, 3.0]).tolist() == [9.5, 0.0, 3.0]
    d = box.minimum_image(np.array([5.0, -5.0, 9.9, -9.9]))
    assert np.allclose(d, [-5.0, -5.0, -0.1, 0.1])
    assert ((d >= -5.0) & (d < 5.0)).all()


def test_a_sphere_at_a_corner_has_three_ghosts_and_one_inside_none():
    box = Box(10.0)
    x, y, z, r = (np.array(v) for v in ([0.3, 5.0], [9.8, 5.0], [1.0, 2.0], [0.5, 1.0]))
    xs, ys, zs, rs = box.ghost_copies(x, y, z, r)
    assert len(xs) == 5  # the corner sphere and its 3 copies, the inner sphere alone
    corner = sorted(zip(xs[rs == 0.5].tolist(), ys[rs == 0.5].tolist(), strict=True))
    assert np.allclose(corner, [(0.3, -0.2), (0.3, 9.8), (10.3, -0.2), (10.3, 9.8)])
    assert (zs[rs == 0.5] == 1.0).all()


def test_the_box_checks_its_side_against_four_largest_diameters():
    Box(8.0).check_width(2.0)
    with pytest.raises(InputError, match=r"at least 8\.4"):
        Box(8.0).check_width(2.1)


# --- the one domain type: its cases, images and ghosts on hand-built values ---


def test_the_strip_and_the_box_are_the_two_cases_of_one_domain_type():
    from porepack.domain import Domain

    assert isinstance(Strip(4.0), Domain) and isinstance(Box(4.0), Domain)
    assert Domain.of(2, 4.0, "walls") == Strip(4.0, "walls")
    assert Domain.of(3, 4.0) == Box(4.0)
    assert Strip(4.0) != Box(4.0)
    assert (Strip(4.0).axes, Box(4.0).axes) == (("x", "y"), ("x", "y", "z"))
    assert (Strip(4.0).grains, Box(4.0).grain) == ("disks", "sphere")
    assert Strip(4.0).horizontal_axes == (0,) and Box(4.0).horizontal_axes == (0, 1)
    assert Strip(4.0, "walls").periodic_axes == (False, False)
    assert Box(4.0).periodic_axes == (True, True, False)
    with pytest.raises(InputError, match="no domain of dimension 4; use one of 2, 3"):
        Domain.of(4, 4.0)
    with pytest.raises(TypeError, match="two cases"):
        Domain(4.0)


@pytest.mark.parametrize("domain", [Strip(7.5, "walls"), Strip(7.5), Box(7.5)])
def test_both_kinds_of_record_round_trip_bit_for_bit(domain):
    from porepack.domain import Domain

    record = domain.to_dict()
    assert record == {"kind": domain.kind, "width": 7.5, "boundary": domain.boundary}
    assert list(record) == ["kind", "width", "boundary"]
    back = Domain.from_dict(record)
    assert back == domain and type(back) is type(domain)
    assert repr(back) == f"{type(domain).__name__}(width=7.5, boundary={domain.boundary!r})"


def test_separation_takes_minimum_images_on_the_horizontal_axes_only():
    box = Box(10.0)
    a = np.array([[9.5, 0.5, 9.0], [1.0, 2.0, 0.0]])
    b = np.array([[0.5, 9.5, 1.0], [6.0, 8.0, 20.0]])
    assert box.separation(a, b).tolist() == [[-1.0, 1.0, 8.0], [-5.0, 4.0, -20.0]]
    assert box.distance(a[:1], b[:1]).tolist() == [np.sqrt(66.0)]
    strip, walls = Strip(10.0), Strip(10.0, "walls")
    assert strip.separation(np.array([9.0, 9.0]), np.array([1.0, 1.0])).tolist() == [-2.0, 8.0]
    assert walls.separation(np.array([9.0, 9.0]), np.array([1.0, 1.0])).tolist() == [8.0, 8.0]


def test_wrap_points_and_inside_use_the_horizontal_axes():
    box = Box(10.0)
    p = np.array([[-0.5, 10.0, -3.0], [3.0, 25.0, 30.0]])
    assert box.wrap_points(p).tolist() == [[9.5, 0.0, -3.0], [3.0, 5.0, 30.0]]
    assert p[0, 0] == -0.5  # a copy
    assert box.inside(
        np.array([[0.0, 9.9, -1.0], [10.0, 1.0, 1.0], [1.0, np.nan, 1.0]])
    ).tolist() == [True, False, False]
    assert Strip(10.0, "walls").wrap_points(np.array([[-1.0, 2.0]])).tolist() == [[-1.0, 2.0]]


def test_a_disk_crossing_both_sides_of_a_narrow_strip_has_two_ghosts():
    xs, ys, rs = Strip(2.0).ghost_copies(np.array([1.0]), np.array([3.0]), np.array([1.5]))
    assert xs.tolist() == [1.0, 3.0, -1.0] and ys.tolist() == [3.0] * 3
    assert rs.tolist() == [1.5] * 3
    walls = Strip(2.0, "walls").ghost_copies(np.array([1.0]), np.array([3.0]), np.array([1.5]))
    assert [a.tolist() for a in walls] == [[1.0], [3.0], [1.5]]
    with pytest.raises(TypeError, match="takes 3 coordinate arrays and the radii"):
        Box(2.0).ghost_copies(np.ones(1), np.ones(1), np.ones(1))


def test_a_box_sphere_on_one_seam_has_one_ghost_and_keeps_its_height():
    xs, ys, zs, rs = Box(10.0).ghost_copies(
        np.array([5.0]), np.array([9.7]), np.array([2.5]), np.array([0.5])
    )
    assert list(zip(xs.tolist(), ys.tolist(), zs.tolist(), strict=True)) == [
        (5.0, 9.7, 2.5),
        (5.0, 9.7 - 10.0, 2.5),
    ]
    assert rs.tolist() == [0.5, 0.5]


def test_the_compiled_helpers_agree_with_the_domain_on_hand_values():
    from porepack.domain import image_distance, minimum_image, minimum_image_rows, wrap

    d = np.array([[9.0, -6.0, 9.0], [-10.5, 25.0, -30.0]])
    flags = np.array([True, True, False])
    assert minimum_image_rows(d, 10.0, flags).tolist() == [[-1.0, 4.0, 9.0], [-0.5, -5.0, -30.0]]
    assert (
        minimum_image_rows.py_func(d, 10.0, flags).tolist()
        == minimum_image_rows(d, 10.0, flags).tolist()
    )
    a, b = np.array([9.5, 0.5, 4.0]), np.array([0.5, 9.5, 1.0])
    assert image_distance(a, b, 10.0, flags) == np.sqrt(11.0)
    assert image_distance(a, b, 10.0, np.zeros(3, bool)) == np.sqrt(81.0 + 81.0 + 9.0)
    assert minimum_image(5.0, 10.0, True) == -5.0 and minimum_image(5.0, 10.0, False) == 5.0
    assert wrap(-1e-17, 10.0, True) == 0.0 and wrap(-2.0, 10.0, False) == -2.0


def test_the_compiled_mod_formula_is_the_domain_minimum_image_bit_for_bit():
    from porepack.domain import minimum_image_mod

    d = np.random.default_rng(3).uniform(-35.0, 35.0, 1000)
    box = Box(7.3)
    compiled = np.array([minimum_image_mod(v, 7.3) for v in d])
    assert compiled.tobytes() == box.minimum_image(d).tobytes()
    assert minimum_image_mod(3.65, 7.3) == -3.65
