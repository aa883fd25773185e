"""The DEM material: stated defaults, the stiffness rule, bad values refused in one line."""

from __future__ import annotations

import math

import pytest

from porepack.engines.dem import DemEngine
from porepack.engines.dem.material import Material, contact_time, load_factor, stiffness
from porepack.errors import InputError


@pytest.mark.parametrize(
    ("name", "value", "words"),
    [
        ("friction", -0.1, "friction >= 0"),
        ("friction", math.nan, "friction >= 0"),
        ("rolling_friction", math.inf, "rolling friction >= 0"),
        ("restitution", 0.0, "restitution in (0, 1]"),
        ("restitution", 1.5, "restitution in (0, 1]"),
        ("overlap", 0.5, "overlap in (0, 0.1]"),
        ("dt_fraction", 0.0, "dt fraction"),
        ("stiffness", -1.0, "stiffness > 0"),
        ("friction", "high", "must be a number"),
        ("normal", "jkr", "hooke, hertz"),
    ],
)
def test_bad_values_refused_in_one_line(name: str, value: object, words: str) -> None:
    with pytest.raises(InputError) as err:
        Material(**{name: value})  # type: ignore[arg-type]
    message = str(err.value)
    assert "\n" not in message and words in message and name in message


def test_stiffness_rule_gives_the_target_overlap() -> None:
    """The largest grain on one contact overlaps by `overlap` radii (Hooke: r^dim / k_n)."""
    for dim in (2, 3):
        for rmax in (1.0, 1.7):
            kn = stiffness(Material(), dim=dim, rmax=rmax)
            assert rmax**dim / kn / rmax == pytest.approx(0.005)


def test_stiffness_grows_with_the_dynamic_depth_and_a_given_one_is_kept() -> None:
    assert load_factor(3, 0.0) == 1.0
    assert load_factor(3, 10.0) == pytest.approx(1.0 + 0.6 * 0.75 * 10.0)
    assert load_factor(2, 10.0) == pytest.approx(1.0 + 0.6 * 2.0 / math.pi * 10.0)
    assert stiffness(Material(stiffness=123.0), dim=3, rmax=1.7) == 123.0


def test_contact_time() -> None:
    assert contact_time(Material(), 200.0, 1.0) == pytest.approx(math.pi / math.sqrt(200.0))


def test_engine_from_flat_parameters() -> None:
    engine = DemEngine.from_params(friction=0.3, rest_speed=2e-3, settle="rain", rate=0.1)
    assert engine.material.friction == 0.3 and engine.rest.rest_speed == 2e-3
    assert engine.settle == "rain" and engine.rate == 0.1
    with pytest.raises(InputError, match="unknown lammps parameter"):
        DemEngine.from_params(frictoin=0.3)
