"""PINV sampling of the weighted laws and the weight exponent (1/r**2 disks, 1/r**3 spheres)."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from scipy import integrate, stats

import porepack.io.sieve
import porepack.psd.sieve
from porepack.errors import InputError
from porepack.psd import (
    PINV_U_RESOLUTION,
    SAMPLER,
    SievePSD,
    TruncatedNormalPSD,
    WeightedLognormalPSD,
    WeightedNormalPSD,
    make_psd,
    psd_from_dict,
)
from porepack.psd.normal import pinv_generator

SIEVE = ((0.25, 0.5, 1.0, 2.0), (1.0, 3.0, 2.0))


def _laws(k: int) -> list:
    return [
        WeightedNormalPSD(20.0, 6.0, weight_exponent=k),
        TruncatedNormalPSD(20.0, 6.0, weight_exponent=k),
        WeightedLognormalPSD(20.0, 6.0, weight_exponent=k),
        SievePSD(*SIEVE, unit="mm", weight_exponent=k),
    ]


def test_sampler_tag_names_the_resolution():
    assert PINV_U_RESOLUTION <= 1e-14
    assert SAMPLER == "pinv-1e-14"


# Up to sigma/mu = 0.45 (the paper stops at 0.35); towards 1/2 the error grows slowly
# (about 1e-13 measured at 0.499).
@pytest.mark.parametrize("ratio", [1e-3, 0.05, 0.2, 0.3, 0.45])
@pytest.mark.parametrize("k", [2, 3])
def test_pinv_achieves_its_u_resolution(ratio, k):
    psd = WeightedNormalPSD(30.0, 30.0 * ratio, weight_exponent=k)
    u = np.random.default_rng(11).random(100_000)
    # The exact CDF of the returned radius: the inversion error plus the rounding of r
    # to a float, at most pdf(r) * ulp(r) (5e-14 at sigma/mu = 1e-3, 1e-16 at 0.3).
    r = psd.ppf(u)
    rounding = 2.0 * float(np.max(psd.pdf(r) * np.spacing(r)))
    error = np.abs(psd.cdf(r) - u)
    assert error.max() <= PINV_U_RESOLUTION + rounding + 1e-15


def test_generators_are_shared_by_ratio():
    pinv_generator.cache_clear()
    a, b = WeightedNormalPSD(20.0, 4.0), WeightedNormalPSD(30.0, 6.0)
    u = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(b.ppf(u) / 30.0, a.ppf(u) / 20.0, rtol=1e-15, atol=0)
    info = pinv_generator.cache_info()
    assert (info.misses, info.hits) == (1, 1)
    WeightedNormalPSD(30.0, 6.0, weight_exponent=3).ppf(u)
    assert pinv_generator.cache_info().misses == 2


def test_ppf_is_elementwise_and_survives_pickling():
    psd = WeightedNormalPSD(25.0, 7.0)
    u = np.random.default_rng(2).random(5000)
    whole = psd.ppf(u)
    parts = np.concatenate([psd.ppf(u[:17]), psd.ppf(u[17:])])
    np.testing.assert_array_equal(whole, parts)
    np.testing.assert_array_equal([psd.ppf(float(v)) for v in u[:50]], whole[:50])
    again = pickle.loads(pickle.dumps(psd))
    np.testing.assert_array_equal(again.ppf(u), whole)


def test_truncated_normal_inverse_is_closed_form():
    from scipy import special

    psd = TruncatedNormalPSD(20.0, 4.0)
    u = np.array([0.0, 1e-12, 0.1, 0.5, 0.9, 1.0 - 1e-12, 1.0])
    lo = special.ndtr(-2.0)
    expected = 20.0 + 4.0 * special.ndtri(lo + u * (1.0 - 2.0 * lo))
    np.testing.assert_allclose(psd.ppf(u), expected, rtol=1e-13, atol=0)
    assert psd.ppf(0.5) == 20.0


@pytest.mark.parametrize("k", [2, 3])
def test_sigma_zero_is_exact_for_every_exponent(k):
    for law in ("weighted-normal", "truncated-normal", "lognormal"):
        psd = make_psd(law, 20.0, 0.0, weight_exponent=k)
        np.testing.assert_array_equal(psd.ppf(np.array([0.0, 0.3, 1.0])), [20.0] * 3)


# ------------------------------------------------------------------------- the exponent


@pytest.mark.parametrize("psd", _laws(3), ids=lambda p: p.law)
def test_exponent_three_density_is_mass_law_over_r_cubed(psd):
    # density(k=3) / density(k=2) must be proportional to 1/r (one more power of r),
    # except for the truncated normal, which has no weight at all.
    twin = {
        "weighted-normal": WeightedNormalPSD(20.0, 6.0),
        "truncated-normal": TruncatedNormalPSD(20.0, 6.0),
        "lognormal": WeightedLognormalPSD(20.0, 6.0),
        "sieve": SievePSD(*SIEVE, unit="mm"),
    }[psd.law]
    r = np.linspace(psd.rmin, psd.rmax, 101)[1:-1]
    ratio = psd.pdf(r) / twin.pdf(r)
    if psd.law == "truncated-normal":
        np.testing.assert_allclose(ratio, 1.0, rtol=1e-14)
    else:
        np.testing.assert_allclose(ratio * r, (ratio * r)[0], rtol=1e-11)
    assert psd.mean() < twin.mean() or psd.law == "truncated-normal"


@pytest.mark.parametrize("psd", _laws(3), ids=lambda p: p.law)
def test_exponent_three_density_cdf_moments_and_samples_agree(psd):
    lo, hi = psd.rmin, psd.rmax
    mass = integrate.quad(psd.pdf, lo, hi, epsabs=0, epsrel=1e-12, limit=200)[0]
    assert mass == pytest.approx(1.0, abs=1e-9)
    mean = integrate.quad(lambda r: r * psd.pdf(r), lo, hi, epsabs=0, limit=200)[0]
    var = integrate.quad(lambda r: (r - mean) ** 2 * psd.pdf(r), lo, hi, epsabs=0, limit=200)[0]
    assert psd.mean() == pytest.approx(mean, rel=1e-9)
    assert psd.var() == pytest.approx(var, rel=1e-8)
    mid = 0.5 * (lo + hi)
    assert psd.cdf(mid) == pytest.approx(
        integrate.quad(psd.pdf, lo, mid, epsabs=0, limit=200)[0], abs=1e-12
    )
    r = psd.sample(np.random.default_rng(20261215), 50_000)
    assert stats.kstest(r, psd.cdf).pvalue > 0.01
    u = np.linspace(0.0, 1.0, 10_001)
    r_u = psd.ppf(u)
    # ndtri (truncated normal, lognormal): monotone to within a few ulps of z and r
    assert np.all(np.diff(r_u) >= -8.0 * (np.spacing(r_u[1:]) + psd.sigma * 4.5e-16))
    assert np.max(np.abs(psd.cdf(psd.ppf(u)) - u)) < 2e-14


def test_exponent_three_sieve_weights_classes_by_r_cubed():
    psd = SievePSD((1.0, 2.0, 4.0), (0.5, 0.5), unit="mm", weight_exponent=3)
    # Integral of 1/r**3 over [a, b] is (b**2 - a**2) / (2 a**2 b**2): radii 0.5..1, 1..2.
    w = [0.5 / 0.5 * (1 - 0.25) / (2 * 0.25), 0.5 / 1.0 * (4 - 1) / (2 * 4)]
    assert psd.cdf(1.0) == pytest.approx(w[0] / sum(w), rel=1e-14)
    assert psd.mu == SievePSD((1.0, 2.0, 4.0), (0.5, 0.5), unit="mm").mu  # the sieve stats


@pytest.mark.parametrize("psd", _laws(3), ids=lambda p: p.law)
def test_exponent_is_recorded_and_read_back(psd):
    record = psd.to_dict()
    assert record["weight_exponent"] == 3
    assert psd_from_dict(record) == psd
    assert pickle.loads(pickle.dumps(psd)) == psd


def test_records_without_exponent_are_disks():
    assert psd_from_dict({"law": "weighted-normal", "mu": 20.0, "sigma": 2.0}) == (
        WeightedNormalPSD(20.0, 2.0)
    )
    record = SievePSD(*SIEVE, unit="mm").to_dict()
    del record["weight_exponent"]
    assert psd_from_dict(record).weight_exponent == 2


@pytest.mark.parametrize("bad", [1, 4, 2.0, True, "2", None])
def test_bad_exponent_is_refused(bad):
    message = r"weight_exponent must be 2 \(disks\) or 3 \(spheres\)"
    for build in (
        lambda: WeightedNormalPSD(20.0, 2.0, weight_exponent=bad),
        lambda: make_psd("lognormal", 20.0, 2.0, weight_exponent=bad),
        lambda: SievePSD(*SIEVE, unit="mm", weight_exponent=bad),
        lambda: psd_from_dict(
            {"law": "truncated-normal", "mu": 20.0, "sigma": 2.0, "weight_exponent": bad}
        ),
    ):
        with pytest.raises(InputError, match=message):
            build()


def test_exponent_is_keyword_only():
    with pytest.raises(TypeError):
        WeightedNormalPSD(20.0, 2.0, 3)  # type: ignore[misc]


def test_sieve_file_reads_with_an_exponent(tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("opening_mm,percent_passing\n2,100\n1,60\n0.5,0\n")
    psd = porepack.io.sieve.read_sieve_csv(path, weight_exponent=3)
    assert psd.weight_exponent == 3
    assert psd == SievePSD((0.5, 1.0, 2.0), (0.6, 0.4), unit="mm", weight_exponent=3)


def test_sieve_module_docstrings_run():
    import doctest

    for module in (porepack.psd.sieve, porepack.io.sieve):
        result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.attempted > 0 and result.failed == 0, module.__name__


def test_no_hand_built_inverse_tables_remain():
    import porepack.psd.normal as normal

    assert not [name for name in vars(normal) if "table" in name.lower()]
    assert math.isfinite(WeightedNormalPSD(20.0, 9.99).ppf(0.5))


@pytest.mark.parametrize("k", [2, 3])
def test_radii_are_drawn_without_numpy_transcendental_ufuncs(monkeypatch, k):
    # numpy's exp and power pick SIMD code by CPU (AVX-512 and AVX2 machines differ by an
    # ulp on some inputs), so the radii of a stream go through the C library instead.
    u = np.linspace(0.001, 0.999, 257)
    laws = _laws(k)
    expected = [law.ppf(u) for law in laws]  # builds the PINV tables before the patch

    def refuse(*args, **kwargs):
        raise AssertionError("a radius went through a numpy transcendental ufunc")

    monkeypatch.setattr(np, "exp", refuse)
    monkeypatch.setattr(np, "power", refuse)
    for law, radii in zip(laws, expected, strict=True):
        assert np.array_equal(law.ppf(u), radii)
    normal = laws[0]
    y = pinv_generator(normal.sigma / normal.mu, k).ppf(u)
    assert normal.ppf(u).tolist() == [normal.mu * math.exp(v) for v in y]
