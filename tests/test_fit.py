"""The study statistics pinned down: the fit record, its covariance, the comparison with the
note, replicate spreads and the one-pack-per-combination studies (porepack.study.fit,
``fit_study`` included).

Expected values are exact parabolas, hand-computed spreads, or numpy's ``polyfit`` (an
independent least-squares code whose covariance is scaled by SSR / (n - deg - 1)).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.cli.fit import fit_table
from porepack.errors import InputError
from porepack.study.fit import (
    NOTE_COEFFICIENTS,
    compare_with_note,
    confidence_band,
    fit_quadratic,
    fit_study,
    replicate_means,
)

# three clearly different coefficients, so a swap of any two shows
A, B, C = -0.16, 0.07, 0.18


def parabola(s, a=A, b=B, c=C):
    return a * s * s + b * s + c


def noisy_points(n: int = 12, seed: int = 5) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 0.35, n)
    return s, parabola(s) + rng.normal(0.0, 0.004, n)


# ----------------------------------------------------------------------- the fit record


def test_record_names_each_coefficient_by_its_power_of_s():
    s = np.linspace(0.0, 0.35, 15)
    record = fit_quadratic(s, parabola(s)).to_dict()
    assert record["a"] == pytest.approx(A, abs=1e-12)  # the s^2 coefficient
    assert record["b"] == pytest.approx(B, abs=1e-12)
    assert record["c"] == pytest.approx(C, abs=1e-12)  # the value at s = 0
    assert record["n"] == 15 and record["dof"] == 12 and record["r2"] == pytest.approx(1.0)


def test_record_standard_errors_and_intervals_match_polyfit():
    s, phi = noisy_points()
    record = fit_quadratic(s, phi).to_dict()
    coef, cov = np.polyfit(s, phi, 2, cov=True)  # highest power first: (a, b, c)
    t = 2.262157162798205  # Student t, 0.975 quantile, 9 degrees of freedom (tables: 2.262)
    for i, name in enumerate("abc"):
        se = math.sqrt(cov[i, i])
        assert record[name] == pytest.approx(coef[i], rel=1e-9, abs=1e-12), name
        assert record["se"][name] == pytest.approx(se, rel=1e-9), name
        lo, hi = record["ci95"][name]
        assert lo == pytest.approx(coef[i] - t * se, rel=1e-9, abs=1e-12), name
        assert hi == pytest.approx(coef[i] + t * se, rel=1e-9, abs=1e-12), name
    # a is the least determined coefficient over s in [0, 0.35], c the best
    assert record["se"]["a"] > record["se"]["b"] > record["se"]["c"]


def test_covariance_uses_the_residual_degrees_of_freedom():
    s, phi = noisy_points(n=7)
    fit = fit_quadratic(s, phi)
    residuals = phi - np.polyval(np.polyfit(s, phi, 2), s)
    assert fit.dof == 4
    assert fit.residual_std == pytest.approx(math.sqrt(residuals @ residuals / 4), rel=1e-9)
    _, cov = np.polyfit(s, phi, 2, cov=True)
    np.testing.assert_allclose(fit.cov, cov, rtol=1e-8)


def test_intervals_cover_the_true_coefficients_95_percent_of_the_time():
    # 2000 noisy fits with 6 points (3 degrees of freedom): with the right covariance and
    # the t quantile, each interval holds the truth in 95% of the fits; dividing by n
    # instead of n - 3, or taking z instead of t, drops that well below 90%
    rng = np.random.default_rng(2024)
    s = np.linspace(0.0, 0.35, 6)
    hits = np.zeros(3)
    band_hits = 0
    trials = 2000
    for _ in range(trials):
        fit = fit_quadratic(s, parabola(s) + rng.normal(0.0, 0.005, s.size))
        truth = np.array([A, B, C])
        hits += (fit.ci[:, 0] <= truth) & (truth <= fit.ci[:, 1])
        lo, hi = confidence_band(fit, np.array([0.2]))
        band_hits += int(lo[0] <= parabola(0.2) <= hi[0])
    # binomial sd of a 95% rate over 2000 trials is 0.5%; allow four of them
    np.testing.assert_allclose(hits / trials, 0.95, atol=0.02)
    assert band_hits / trials == pytest.approx(0.95, abs=0.02)


# --------------------------------------------------------------- comparison with the note


def test_the_note_compared_with_itself_differs_nowhere():
    s = np.linspace(0.0, 0.35, 20)
    fit = fit_quadratic(s, parabola(s, *NOTE_COEFFICIENTS))
    cmp_ = compare_with_note(fit)
    assert cmp_["note"] == {"a": -0.1611, "b": 0.06882, "c": 0.1818}
    assert cmp_["max_abs_difference"] == pytest.approx(0.0, abs=1e-12)
    assert cmp_["mean_abs_difference"] == pytest.approx(0.0, abs=1e-12)


def test_comparison_with_a_parabola_that_differs_in_a_only():
    # fit = note + 0.02 s^2: the curves meet at s = 0 and part most at s = 0.35
    a, b, c = NOTE_COEFFICIENTS
    s = np.linspace(0.0, 0.35, 20)
    cmp_ = compare_with_note(fit_quadratic(s, parabola(s, a + 0.02, b, c)))
    assert cmp_["max_abs_difference"] == pytest.approx(0.02 * 0.35**2, abs=1e-12)
    assert cmp_["at_s"] == pytest.approx(0.35)
    # mean of 0.02 s^2 over 701 equally spaced s in [0, 0.35]
    grid = np.linspace(0.0, 0.35, 701)
    assert cmp_["mean_abs_difference"] == pytest.approx(0.02 * np.mean(grid**2), abs=1e-12)


def test_comparison_with_a_parabola_that_differs_in_c_only():
    a, b, c = NOTE_COEFFICIENTS
    s, noise = noisy_points()
    phi = parabola(s, a, b, c - 0.01) + (noise - parabola(s))  # the note's curve lowered
    fit = fit_quadratic(s, phi)
    cmp_ = compare_with_note(fit)
    # the note lies above the fit near s = 0: note - fit in standard errors is positive for c
    assert cmp_["note_minus_fit_in_se"]["c"] == pytest.approx(
        (c - fit.coef[2]) / fit.se[2], rel=1e-9
    )
    assert cmp_["note_minus_fit_in_se"]["c"] > 3.0
    assert cmp_["max_abs_difference"] == pytest.approx(
        max(abs(parabola(g, a, b, c) - fit(g)[0]) for g in np.linspace(0, 0.35, 701)),
        abs=1e-12,
    )
    assert not cmp_["note_inside_band"]


# ---------------------------------------------------------------------- replicate spreads


def test_replicate_means_and_their_sample_spread():
    mu = np.array([20.0, 20.0, 20.0, 30.0, 30.0, 25.0])
    sigma = np.array([2.0, 2.0, 2.0, 3.0, 3.0, 0.0])
    phi = np.array([0.10, 0.20, 0.30, 0.18, 0.20, 0.19])
    m = replicate_means(mu, sigma, phi)
    # keys sorted by (mu, sigma): (20, 2), (25, 0), (30, 3)
    np.testing.assert_array_equal(m["mu"], [20.0, 25.0, 30.0])
    np.testing.assert_array_equal(m["n"], [3, 1, 2])
    np.testing.assert_allclose(m["s"], [0.1, 0.0, 0.1])
    np.testing.assert_allclose(m["mean"], [0.2, 0.19, 0.19])
    # sample standard deviations (ddof 1): 0.1 for (0.1, 0.2, 0.3); 0.01 sqrt(2) for a pair
    assert m["std"][0] == pytest.approx(0.1, rel=1e-12)
    assert math.isnan(m["std"][1])  # one pack has no spread
    assert m["std"][2] == pytest.approx(0.01 * math.sqrt(2.0), rel=1e-12)


def _rows(repeats: int, shift: float) -> list[dict[str, float]]:
    """Sweep rows at mu 20..24, sigma 0..4; repeat k has porosity parabola(s) + k shift,
    plus a tiny fixed wobble (the same in every repeat) so that no standard error is 0."""
    wobble = 1e-7 * np.sin(np.arange(25.0))
    rows = []
    for k in range(repeats):
        for i, (mu, sigma) in enumerate((m, g) for m in range(20, 25) for g in range(5)):
            phi = parabola(sigma / mu) + k * shift + wobble[i]
            rows.append({"mu": float(mu), "sigma": float(sigma), "repeat": k,
                         "boundary": "periodic", "porosity": phi})  # fmt: skip
    return rows


def test_fit_study_record_and_table():
    result = fit_study(_rows(1, 0.0), "periodic")
    fit = result["fit"]
    assert (fit["a"], fit["b"], fit["c"]) == pytest.approx((A, B, C), abs=1e-4)
    assert result["scenes"] == 25 and result["combinations"] == 25
    # the table's coefficient rows print the fit's a, b, c and the note's, in that order
    table = fit_table(result).translate(str.maketrans("[],", "   ")).splitlines()
    lines = {line.split()[0]: line.split() for line in table if line}
    for name, ours, note in zip("abc", (A, B, C), NOTE_COEFFICIENTS, strict=True):
        assert float(lines[name][1]) == pytest.approx(ours, abs=1e-5), name
        assert float(lines[name][5]) == pytest.approx(note, abs=1e-5), name


def test_fit_study_skips_scenes_without_a_bulk_window_and_counts_them():
    rows = _rows(1, 0.0)
    shallow = [dict(r, porosity=None, sigma=r["sigma"] + 1e-3) for r in rows[:3]]
    result = fit_study([*rows, *shallow], "periodic")
    assert result["scenes"] == 25 and result["scenes_without_window"] == 3
    assert result["fit"] == fit_study(rows, "periodic")["fit"]
    assert "scenes_without_window" not in fit_study(rows, "periodic")
    with pytest.raises(InputError, match="none of the 3 scenes has a bulk window"):
        fit_study(shallow, "periodic")


def test_fit_study_spreads_over_repeats():
    # three repeats offset by 0.01 each: every combination's sample spread is exactly 0.01,
    # and the three one-pack studies have c = 0.18, 0.19, 0.20 (std 0.01) and equal a, b
    result = fit_study(_rows(3, 0.01), "periodic")
    rep = result["replicate_means"]
    assert rep["repeats_min"] == rep["repeats_max"] == 3
    assert rep["spread_mean_std"] == pytest.approx(0.01, rel=1e-9)
    assert rep["spread_median_std"] == pytest.approx(0.01, rel=1e-9)
    assert (rep["fit"]["a"], rep["fit"]["b"], rep["fit"]["c"]) == pytest.approx(
        (A, B, C + 0.01), abs=1e-4
    )
    single = result["single_pack_studies"]
    assert single["studies"] == 3
    np.testing.assert_allclose(single["coefficients"]["c"], [C, C + 0.01, C + 0.02], atol=1e-5)
    assert single["std"]["c"] == pytest.approx(0.01, rel=1e-9)
    assert single["std"]["a"] == pytest.approx(0.0, abs=1e-9)
    assert single["std"]["b"] == pytest.approx(0.0, abs=1e-9)


def test_fit_study_two_repeats_spread_is_the_half_difference_times_sqrt2():
    # for a pair the sample std is |p - q| / sqrt(2)
    result = fit_study(_rows(2, 0.004), "periodic")
    assert result["replicate_means"]["spread_mean_std"] == pytest.approx(
        0.004 / math.sqrt(2.0), rel=1e-9
    )
    assert result["single_pack_studies"]["std"]["c"] == pytest.approx(
        0.004 / math.sqrt(2.0), rel=1e-9
    )
