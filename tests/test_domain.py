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
