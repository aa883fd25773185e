"""Scaled units (porepack.psd.scale): the exponent, its refusals, and the exactness of
power-of-two scaling in the native kernels, on which the scaled units rely."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from porepack.domain import Box, Strip
from porepack.engines.native.deposition import deposit_sequence, deposit_sphere_sequence
from porepack.errors import InputError
from porepack.psd import SievePSD, describe, make_psd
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


# ------------------------------------------------------------ the laws at the extremes


@pytest.mark.parametrize("e", [-1000, -900, -200, 200, 900, 1000])
@pytest.mark.parametrize("k", [2, 3])
def test_laws_scale_with_a_power_of_two(e, k):
    """Radii of a law whose parameters are times 2**e are its radii times 2**e: exactly for
    the normal laws and for a sieve table of disks, to rounding otherwise; no warning."""
    u = np.random.default_rng(0).random(20_000)
    openings = (0.25, 0.5, 1.0, 2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for law in ("weighted-normal", "truncated-normal", "lognormal"):
            ref = make_psd(law, 20.0, 4.0, weight_exponent=k)
            big = make_psd(law, math.ldexp(20.0, e), math.ldexp(4.0, e), weight_exponent=k)
            got = np.ldexp(big.ppf(u), -e)
            if law == "lognormal":
                np.testing.assert_allclose(got, ref.ppf(u), rtol=2e-13, atol=0)
            else:
                assert np.array_equal(got, ref.ppf(u)), law
        ref = SievePSD(openings, (0.2, 0.5, 0.3), weight_exponent=k)
        big = SievePSD(
            tuple(math.ldexp(v, e) for v in openings), (0.2, 0.5, 0.3), weight_exponent=k
        )
        got = np.ldexp(big.ppf(u), -e)
        if k == 2:
            assert np.array_equal(got, ref.ppf(u))
        else:
            np.testing.assert_allclose(got, ref.ppf(u), rtol=1e-14, atol=0)
        assert math.ldexp(big.mu, -e) == pytest.approx(ref.mu, rel=1e-15)
        assert math.ldexp(big.sigma, -e) == pytest.approx(ref.sigma, rel=1e-14)
        assert math.ldexp(big.mean(), -e) == pytest.approx(ref.mean(), rel=1e-14)
        r = ref.ppf(u[:50])
        np.testing.assert_allclose(big.cdf(np.ldexp(r, e)), ref.cdf(r), rtol=0, atol=1e-15)
        np.testing.assert_allclose(
            np.ldexp(big.pdf(np.ldexp(r, e)), e), ref.pdf(r), rtol=1e-14, atol=0
        )
        stats, scaled = describe(ref, k), describe(big, k)
    assert scaled["phi50"] == pytest.approx(stats["phi50"] - e, abs=1e-9)
    for key in ("sorting", "skewness", "kurtosis", "trask_so", "cu"):
        assert scaled[key] == pytest.approx(stats[key], rel=1e-12, abs=1e-12), key
