"""Sedimentology conventions (porepack.psd.sedimentology) and the phi-normal law.

The expected values are derived here from the standard normal (scipy.stats) or by hand,
never from porepack's own formulas.
"""

from __future__ import annotations

import math

import pytest
from scipy import stats

from porepack.errors import InputError
from porepack.psd import (
    SievePSD,
    TruncatedNormalPSD,
    WeightedLognormalPSD,
    WeightedNormalPSD,
    describe,
    make_psd,
    psd_from_dict,
)
from porepack.psd.base import mass_ppf_by_quadrature
from porepack.psd.sedimentology import (
    SORTING_CLASSES,
    diameter_of_phi,
    folk_ward,
    krumbein_phi,
    mass_diameter,
    phi_percentile,
    verbal_class,
)

LN2 = math.log(2.0)


# ------------------------------------------------------------------------------ units


def test_krumbein_phi_of_diameters_in_mm_and_um():
    assert krumbein_phi(1.0) == 0.0
    assert krumbein_phi(2.0) == -1.0
    assert krumbein_phi(0.0625) == 4.0  # the sand-silt boundary
    assert krumbein_phi(62.5, "um") == pytest.approx(4.0, abs=1e-14)
    assert krumbein_phi(0.1, "cm") == pytest.approx(0.0, abs=1e-15)
    assert diameter_of_phi(4.0) == 0.0625
    assert diameter_of_phi(-2.0, "um") == pytest.approx(4000.0, rel=1e-15)
    for d in (1e-300, 0.37, 1e300):  # no overflow at the extremes of the floats
        assert diameter_of_phi(krumbein_phi(d)) == pytest.approx(d, rel=1e-12)


def test_bad_units_and_diameters_are_named():
    with pytest.raises(InputError, match=r"unit must be one of 'um', 'mm', 'cm', 'm'.*'inch'"):
        krumbein_phi(1.0, "inch")
    for bad in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(InputError, match="positive finite"):
            krumbein_phi(bad)


# ------------------------------------------------------------------- Folk & Ward by hand


def test_folk_ward_by_hand():
    phis = {5: -1.0, 16: 0.0, 25: 0.5, 50: 1.0, 75: 1.5, 84: 2.0, 95: 3.0}
    fw = folk_ward(phis)
    assert fw["mean"] == 1.0
    assert fw["sorting"] == pytest.approx(2.0 / 4 + 4.0 / 6.6, rel=1e-15)
    assert fw["skewness"] == 0.0
    assert fw["kurtosis"] == pytest.approx(4.0 / (2.44 * 1.0), rel=1e-15)
    # a fine tail: phi95 far out skews towards the fines (positive)
    skewed = {**phis, 84: 2.5, 95: 5.0}
    expected = (0.0 + 2.5 - 2.0) / (2 * 2.5) + (-1.0 + 5.0 - 2.0) / (2 * 6.0)
    assert folk_ward(skewed)["skewness"] == pytest.approx(expected, rel=1e-15)
    with pytest.raises(InputError, match="needs phi at 95"):
        folk_ward({p: 0.0 for p in (5, 16, 25, 50, 75, 84)})


def test_verbal_classes_take_the_lower_bound():
    assert verbal_class(0.0, SORTING_CLASSES) == "very well sorted"
    assert verbal_class(0.35, SORTING_CLASSES) == "well sorted"
    assert verbal_class(1.0, SORTING_CLASSES) == "poorly sorted"
    assert verbal_class(7.0, SORTING_CLASSES) == "extremely poorly sorted"


# --------------------------------------------------------- lognormal: normal in phi


def _truncated_quantile(p: float, t: float) -> float:
    """The standard normal truncated to [-t, t], its p-quantile (scipy)."""
    return float(stats.truncnorm(-t, t).ppf(p))


@pytest.mark.parametrize("truncation", [2.0, 3.0, 8.0])
@pytest.mark.parametrize("s_ln", [0.3, 1.0])
@pytest.mark.parametrize("dim", [2, 3])
def test_lognormal_mass_law_is_normal_in_phi(truncation, s_ln, dim):
    mu = 0.2  # mm
    psd = WeightedLognormalPSD(
        mu, mu * math.sqrt(math.expm1(s_ln**2)), weight_exponent=dim, truncation=truncation
    )
    sd = s_ln / LN2
    median = 2.0 * mu * math.exp(-0.5 * s_ln**2)  # 2 exp(m): the mass median diameter
    phi50 = -math.log2(median)

    def z(p: float) -> float:
        return _truncated_quantile(p, truncation)

    s = describe(psd, dim)
    for p in (5, 16, 25, 50, 75, 84, 95):  # P percent of the mass coarser
        assert s[f"phi{p}"] == pytest.approx(phi50 + sd * z(p / 100), abs=1e-11)
    assert s["mean"] == pytest.approx(phi50, abs=1e-11)
    assert s["sorting"] == pytest.approx(sd * (z(0.84) / 2 + z(0.95) / 3.3), rel=1e-11)
    assert s["skewness"] == pytest.approx(0.0, abs=1e-11)
    assert s["kurtosis"] == pytest.approx(z(0.95) / (2.44 * z(0.75)), rel=1e-11)
    assert s["trask_so"] == pytest.approx(math.exp(s_ln * z(0.75)), rel=1e-11)
    assert s["d50"] == pytest.approx(median, rel=1e-12)
    assert s["d10"] == pytest.approx(median * math.exp(s_ln * z(0.1)), rel=1e-11)
    assert s["cu"] == pytest.approx(math.exp(s_ln * (z(0.6) - z(0.1))), rel=1e-11)
    assert s["d_max"] / s["d_min"] == pytest.approx(math.exp(2 * truncation * s_ln), rel=1e-12)


def test_untruncated_constants_of_the_graphic_measures():
    """At truncation 8 the law is the normal in phi to 1e-15: sorting 0.9957 sd, kurtosis
    0.99945 (the constants 4, 6.6 and 2.44 round the normal's quantiles)."""
    psd = WeightedLognormalPSD.from_phi(0.5, 1.0, truncation=8.0)
    s = describe(psd, 2)
    z = stats.norm.ppf
    assert s["sorting"] == pytest.approx(z(0.84) / 2 + z(0.95) / 3.3, rel=1e-12)
    assert s["kurtosis"] == pytest.approx(z(0.95) / (2.44 * z(0.75)), rel=1e-12)
    assert s["trask_so"] == pytest.approx(math.exp(LN2 * z(0.75)), rel=1e-12)
    assert round(s["sorting"], 4) == 0.9957 and round(s["kurtosis"], 5) == 0.99945
    # the default truncation at +-2 narrows both
    default = describe(WeightedLognormalPSD.from_phi(0.5, 1.0), 2)
    assert round(default["sorting"], 4) == 0.9125 and round(default["kurtosis"], 3) == 0.944


def test_phi_normal_is_the_lognormal_in_other_parameters():
    psd = make_psd("phi-normal", d50=0.3, sorting=0.7, weight_exponent=3)
    assert isinstance(psd, WeightedLognormalPSD) and psd.law == "lognormal"
    assert psd.s_ln == pytest.approx(0.7 * LN2, rel=1e-15)
    assert 2.0 * math.exp(psd.m) == pytest.approx(0.3, rel=1e-14)
    assert psd.phi_sorting == pytest.approx(0.7, rel=1e-14)
    assert psd_from_dict(psd.to_dict()) == psd
    # the same law as the lognormal of its mu and sigma, bit for bit
    same = WeightedLognormalPSD(psd.mu, psd.sigma, weight_exponent=3)
    assert same == psd and (same.ppf([0.1, 0.7]) == psd.ppf([0.1, 0.7])).all()
    s = describe(psd, 3, unit="mm")
    assert s["d50"] == pytest.approx(0.3, rel=1e-13)
    assert s["phi50"] == pytest.approx(-math.log2(0.3), abs=1e-12)
    assert s["grade"] == "medium sand"
    # in micrometres: the same sand, phi unchanged
    um = describe(make_psd("phi-normal", d50=300.0, sorting=0.7, weight_exponent=3), 3, "um")
    assert um["phi50"] == pytest.approx(s["phi50"], abs=1e-12)
    assert um["sorting"] == pytest.approx(s["sorting"], rel=1e-12)


def test_single_size_has_sorting_zero():
    for psd in (
        WeightedLognormalPSD.from_phi(0.25, 0.0),
        WeightedNormalPSD(0.125, 0.0, weight_exponent=3),
    ):
        s = describe(psd, psd.weight_exponent)
        assert s["phi50"] == 2.0 and s["mean"] == 2.0 and s["d50"] == 0.25
        assert s["sorting"] == 0.0 and s["sorting_class"] == "very well sorted"
        assert s["skewness"] == 0.0 and s["kurtosis"] is None and s["kurtosis_class"] is None
        assert s["trask_so"] == 1.0 and s["cu"] == 1.0


# ------------------------------------------------------------------------ sieve by hand


def test_sieve_table_by_hand():
    # 20 % of the mass on 0.25-0.5 mm, 50 % on 0.5-1 mm, 30 % on 1-2 mm; the mass is
    # uniform in d within a class, so the passing curve is linear in d between sieves:
    # passing 0, 20, 70, 100 % at 0.25, 0.5, 1, 2 mm.
    psd = SievePSD((0.25, 0.5, 1.0, 2.0), (20.0, 50.0, 30.0), unit="mm")

    def finer(percent: float) -> float:
        if percent <= 20:
            return 0.25 + percent / 20 * 0.25
        if percent <= 70:
            return 0.5 + (percent - 20) / 50 * 0.5
        return 1.0 + (percent - 70) / 30 * 1.0

    s = describe(psd, 2)
    for p in (5, 16, 25, 50, 75, 84, 95):
        assert s[f"phi{p}"] == pytest.approx(-math.log2(finer(100 - p)), abs=1e-14)
    assert s["d10"] == pytest.approx(0.375, rel=1e-15)
    assert s["d50"] == pytest.approx(0.8, rel=1e-15)
    assert s["d60"] == pytest.approx(0.9, rel=1e-15)
    assert s["cu"] == pytest.approx(2.4, rel=1e-14)
    assert s["trask_so"] == pytest.approx(math.sqrt(finer(75) / finer(25)), rel=1e-14)
    phis = {p: -math.log2(finer(100 - p)) for p in (5, 16, 25, 50, 75, 84, 95)}
    mean = (phis[16] + phis[50] + phis[84]) / 3
    assert s["mean"] == pytest.approx(mean, abs=1e-14)
    assert s["mean_diameter"] == pytest.approx(2**-mean, rel=1e-14)
    assert (s["d_min"], s["d_max"], s["unit"]) == (0.25, 2.0, "mm")
    # the table's weighting (here disks) is the mass law, whatever the grains' dimension
    assert describe(SievePSD(psd.openings, psd.retained, weight_exponent=3), 3)["d50"] == (
        pytest.approx(0.8, rel=1e-15)
    )


def test_a_sieve_table_in_micrometres_gives_phi_in_mm():
    psd = SievePSD((250.0, 500.0, 1000.0), (1.0, 1.0), unit="um")
    assert phi_percentile(psd, 50, 2, unit="um") == pytest.approx(1.0, abs=1e-14)
    assert describe(psd, 2)["unit"] == "um"
    assert describe(psd, 2)["phi50"] == pytest.approx(1.0, abs=1e-14)


# --------------------------------------------------- closed forms against quadrature


CLOSED_FORMS = [
    WeightedLognormalPSD(0.3, 0.25, weight_exponent=2),
    WeightedLognormalPSD(0.3, 0.25, weight_exponent=3, truncation=3.0),
    WeightedNormalPSD(20.0, 6.0, weight_exponent=2),
    WeightedNormalPSD(20.0, 6.0, weight_exponent=3),
    SievePSD((0.25, 0.5, 1.0, 2.0), (0.2, 0.5, 0.3), weight_exponent=2),
    SievePSD((0.25, 0.5, 1.0, 2.0), (0.2, 0.5, 0.3), weight_exponent=3),
]


@pytest.mark.parametrize("psd", CLOSED_FORMS, ids=lambda p: f"{p.law}-{p.weight_exponent}")
@pytest.mark.parametrize("dim", [2, 3])
def test_mass_quantiles_agree_with_quadrature_of_the_density(psd, dim):
    for q in (0.05, 0.16, 0.5, 0.84, 0.95):
        assert psd.mass_ppf(q, dim) == pytest.approx(mass_ppf_by_quadrature(psd, q, dim), rel=1e-9)


def test_mass_of_the_truncated_normal_is_its_density_times_r_cubed():
    psd = TruncatedNormalPSD(20.0, 5.0)
    r50 = psd.mass_ppf(0.5, 3)
    inner = stats.truncnorm(-2, 2, loc=20, scale=5).expect(lambda r: r**3, lb=10, ub=r50)
    whole = stats.truncnorm(-2, 2, loc=20, scale=5).expect(lambda r: r**3)
    assert inner / whole == pytest.approx(0.5, abs=1e-9)
    assert mass_diameter(psd, 50, 3) == 2 * r50


def test_bad_arguments_of_the_mass_quantiles():
    psd = WeightedLognormalPSD(1.0, 0.5)
    with pytest.raises(InputError, match=r"q must lie in \[0, 1\]"):
        psd.mass_ppf(1.5)
    with pytest.raises(InputError, match="weight_exponent must be 2"):
        psd.mass_ppf(0.5, 4)
    with pytest.raises(InputError, match=r"percent_finer must lie in \[0, 100\]"):
        mass_diameter(psd, 101, 2)
    with pytest.raises(InputError, match="unit must be one of"):
        describe(psd, 2, unit="ft")


# ------------------------------------------------------------ truncation and registry


def test_truncation_is_an_option_recorded_only_when_not_the_default():
    default = WeightedLognormalPSD(1.0, 0.5, weight_exponent=3)
    assert default.to_dict() == {
        "law": "lognormal", "mu": 1.0, "sigma": 0.5, "weight_exponent": 3,
    }  # fmt: skip
    wide = make_psd("lognormal", 1.0, 0.5, weight_exponent=3, truncation=3.0)
    assert wide.to_dict()["truncation"] == 3.0 and psd_from_dict(wide.to_dict()) == wide
    assert wide.rmax / wide.rmin == pytest.approx(math.exp(6 * wide.s_ln), rel=1e-14)
    assert wide != default and wide.rmin < default.rmin


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: WeightedLognormalPSD(1.0, 0.5, truncation=0.0), "0 < truncation <= 8"),
        (lambda: WeightedLognormalPSD(1.0, 0.5, truncation=9.0), "0 < truncation <= 8"),
        (lambda: WeightedLognormalPSD(1.0, 0.5, truncation=math.nan), "must be finite"),
        (lambda: make_psd("weighted-normal", 1.0, 0.2, truncation=3.0), "truncation is an"),
        (lambda: make_psd("phi-normal", 1.0, 0.2), "is given by d50 and sorting"),
        (lambda: make_psd("lognormal", 1.0, 0.2, d50=0.1), "is given by mu and sigma"),
        (lambda: make_psd("phi-normal", d50=-1.0, sorting=0.5), "d50 must be > 0"),
        (lambda: make_psd("phi-normal", d50=1.0, sorting=-0.5), "sorting must be >= 0"),
        (lambda: make_psd("phi-normal", d50=None, sorting=0.5), "d50 must be a real number"),
        (lambda: make_psd("phi-normal", d50=1e308, sorting=20.0), "overflows"),
    ],
)
def test_bad_phi_normal_and_truncation_input(build, message):
    with pytest.raises(InputError, match=message) as info:
        build()
    assert "\n" not in str(info.value)


class _Protocol:
    """A PSD that is not one of porepack's laws: only the protocol, by delegation."""

    def __init__(self, law):
        self._law = law

    def __getattr__(self, name):
        return getattr(self._law, name)


def test_any_psd_object_is_described_by_quadrature():
    law = WeightedNormalPSD(0.2, 0.05, weight_exponent=3)
    other = _Protocol(law)
    assert not hasattr(type(other), "mass_ppf")
    for percent in (10, 50, 84):
        assert mass_diameter(other, percent, 3) == pytest.approx(
            mass_diameter(law, percent, 3), rel=1e-9
        )
    assert describe(other, 3)["sorting"] == pytest.approx(describe(law, 3)["sorting"], rel=1e-8)
