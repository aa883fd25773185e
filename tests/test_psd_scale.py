"""Scaled units (porepack.psd.scale): the exponent, its refusals, and the exactness of
power-of-two scaling in the native kernels, on which the scaled units rely."""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.domain import Box, Strip
from porepack.engines.native.deposit import deposit_sequence
from porepack.engines.native.spheres import deposit_sphere_sequence
from porepack.errors import InputError
from porepack.psd import make_psd
from porepack.psd.scale import SAFE_EXPONENT, length_exponent
from porepack.stream import ParticleStream


def test_lengths_inside_the_band_are_not_scaled():
    assert length_exponent(20.0, 30.0, 400.0, 300.0) == 0
    low, high = math.ldexp(1.0, -SAFE_EXPONENT), math.ldexp(1.0, SAFE_EXPONENT)
    assert length_exponent(low, low, high) == 0


@pytest.mark.parametrize(
    ("rmin", "rmax", "width"),
    [(1e-300, 1e-300, 1e-297), (4e-201, 1.6e-200, 5e-199), (1e300, 1e300, 1e302)],
)
def test_the_extremes_are_brought_near_one(rmin, rmax, width):
    e = length_exponent(rmin, rmax, width)
    assert 0.5 <= math.ldexp(rmax, e) < 1.0
    assert math.ldexp(math.ldexp(width, e), -e) == width  # exact both ways


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((1e-310, 1e-310, 1e-308), "below 2.225e-308"),
        ((1e-200, 1.0, 4.0, 1e300), "size ratio rmax / rmin = 1e\\+200 exceeds 2\\*\\*128"),
        ((1e-300, 1e-300, 1e-250), "more than 2\\*\\*128 largest radii"),
        ((1.0, 1.0, math.inf), "positive and finite"),
        ((0.0, 1.0, 1.0), "positive and finite"),
    ],
)
def test_lengths_no_power_of_two_can_hold_are_refused(args, message):
    with pytest.raises(InputError, match=message) as info:
        length_exponent(*args)
    assert "\n" not in str(info.value)


def _deposit(parts: tuple[np.ndarray, ...], dim: int, width: float, e: int) -> np.ndarray:
    """Centres of the pack of ``parts`` deposited with every length times 2**e, scaled back."""
    s = np.ldexp
    if dim == 2:
        x, r, tie = parts
        p = deposit_sequence(s(x, e), s(r, e), tie, width=s(width, e), height=s(1e6, e))
        return np.ldexp(np.c_[p.x, p.y, p.support], -e * np.array([1, 1, 0, 0]))
    x, y, r, theta = parts
    p = deposit_sphere_sequence(
        s(x, e), s(y, e), s(r, e), theta, width=s(width, e), height=s(1e6, e)
    )
    return np.c_[np.ldexp(np.c_[p.x, p.y, p.z], -e), p.support]


@pytest.mark.parametrize("dim", [2, 3])
def test_power_of_two_scaling_is_exact_in_the_kernels(dim):
    psd = make_psd("lognormal", 1.0, 0.5, weight_exponent=dim)
    width = 12.0 * psd.rmax
    domain = Box(width) if dim == 3 else Strip(width)
    parts = ParticleStream(seed=5, psd=psd, domain=domain).take(0, 600)
    reference = _deposit(parts, dim, width, 0)
    for e in (-100, -1, 1, 37, 100):
        assert np.array_equal(_deposit(parts, dim, width, e), reference), e
