"""Quadratic regression of porosity on s = sigma/mu, and its comparison with the note.

`fit_quadratic` is an ordinary least-squares fit of ``phi = a s^2 + b s + c`` (numpy's
``lstsq``) with the classical covariance ``sigma_hat^2 (X^T X)^-1`` and Student-t 95%
intervals (scipy.stats). `confidence_band` is the 95% band of the fitted mean curve.
`compare_with_note` measures how far the method note's parabola lies from a fit (a 2D
study); `sphere_summary` holds a 3D study against the literature instead (the packing
fraction of equal spheres, the dip at small s and the rise after it).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from porepack.errors import InputError

__all__ = [
    "EQUAL_SPHERES_FRACTION",
    "NOTE_COEFFICIENTS",
    "QuadraticFit",
    "compare_with_note",
    "confidence_band",
    "fit_quadratic",
    "fit_study",
    "mu_dependence",
    "replicate_means",
    "sphere_summary",
]

#: The method note's coefficients (a, b, c) of phi = a s^2 + b s + c.
NOTE_COEFFICIENTS: tuple[float, float, float] = (-0.1611, 0.06882, 0.1818)
#: The range of s over which parabolas are compared.
S_RANGE: tuple[float, float] = (0.0, 0.35)
#: Bulk packing fraction of equal spheres under this rule, and its uncertainty: 0.582 +-
#: 0.005 (Gotoh, Jodrey & Tory, Powder Technol. 20, 1978; Tory et al.).
EQUAL_SPHERES_FRACTION: tuple[float, float] = (0.582, 0.005)


def _design(s: np.ndarray) -> np.ndarray:
    return np.column_stack([s * s, s, np.ones_like(s)])


@dataclass(frozen=True)
class QuadraticFit:
    """A least-squares parabola ``phi = a s^2 + b s + c`` with its uncertainty.

    Attributes
    ----------
    coef : numpy.ndarray
        ``(a, b, c)``.
    cov : numpy.ndarray
        3 x 3 covariance of the coefficients.
    dof : int
        Residual degrees of freedom (points - 3).
    r2 : float
        Coefficient of determination.
    residuals : numpy.ndarray
        ``phi - fitted`` for each point, in input order.
    level : float
        Confidence level of the intervals (0.95).
    """

    coef: np.ndarray
    cov: np.ndarray
    dof: int
    r2: float
    residuals: np.ndarray
    level: float = 0.95

    @property
    def se(self) -> np.ndarray:
        """Standard errors of (a, b, c)."""
        return np.sqrt(np.diag(self.cov))

    @property
    def t(self) -> float:
        """Student-t quantile of the two-sided interval at `level`."""
        from scipy import stats

        return float(stats.t.ppf(0.5 + self.level / 2.0, self.dof))

    @property
    def ci(self) -> np.ndarray:
        """``(3, 2)`` confidence intervals of (a, b, c)."""
        half = self.t * self.se
        return np.column_stack([self.coef - half, self.coef + half])

    @property
    def residual_std(self) -> float:
        """Residual standard deviation ``sqrt(SSR / dof)``."""
        return float(np.sqrt(np.sum(self.residuals**2) / self.dof))

    def __call__(self, s: np.ndarray | float) -> np.ndarray:
        """The fitted parabola at ``s``."""
        return _design(np.atleast_1d(np.asarray(s, dtype=float))) @ self.coef

    def to_dict(self) -> dict[str, Any]:
        """Coefficients, standard errors, intervals, R^2 (JSON-serialisable)."""
        names = ("a", "b", "c")
        return {
            **{n: float(v) for n, v in zip(names, self.coef, strict=True)},
            "se": {n: float(v) for n, v in zip(names, self.se, strict=True)},
            f"ci{round(100 * self.level)}": {
                n: [float(lo), float(hi)] for n, (lo, hi) in zip(names, self.ci, strict=True)
            },
            "r2": self.r2,
            "residual_std": self.residual_std,
            "n": int(self.residuals.size),
            "dof": self.dof,
        }


def fit_quadratic(s: np.ndarray, phi: np.ndarray, *, level: float = 0.95) -> QuadraticFit:
    """Least-squares fit of ``phi = a s^2 + b s + c``.

    Examples
    --------
    >>> import numpy as np
    >>> s = np.linspace(0, 0.35, 20)
    >>> fit = fit_quadratic(s, -0.16 * s**2 + 0.07 * s + 0.18)
    >>> np.round(fit.coef, 6).tolist(), fit.r2
    ([-0.16, 0.07, 0.18], 1.0)
    """
    s = np.asarray(s, dtype=float)
    phi = np.asarray(phi, dtype=float)
    if s.shape != phi.shape or s.ndim != 1:
        raise InputError("s and porosity must be 1-D arrays of one length")
    if not (np.all(np.isfinite(s)) and np.all(np.isfinite(phi))):
        raise InputError("s and porosity must be finite numbers")
    if np.unique(s).size < 3 or s.size < 4:
        raise InputError(
            f"a quadratic fit needs at least 4 points at 3 or more distinct s values (got "
            f"{s.size} points, {np.unique(s).size} distinct s); sweep more sigma values"
        )
    X = _design(s)
    coef, *_ = np.linalg.lstsq(X, phi, rcond=None)
    residuals = phi - X @ coef
    dof = s.size - 3
    ssr = float(residuals @ residuals)
    sst = float(np.sum((phi - phi.mean()) ** 2))
    cov = ssr / dof * np.linalg.inv(X.T @ X)
    r2 = 1.0 - ssr / sst if sst > 0 else 1.0
    return QuadraticFit(coef=coef, cov=cov, dof=dof, r2=r2, residuals=residuals, level=level)


def confidence_band(fit: QuadraticFit, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper edges of the confidence band of the fitted mean curve at ``s``."""
    X = _design(np.asarray(s, dtype=float))
    mean = X @ fit.coef
    half = fit.t * np.sqrt(np.einsum("ij,jk,ik->i", X, fit.cov, X))
    return mean - half, mean + half


def compare_with_note(
    fit: QuadraticFit,
    note: tuple[float, float, float] = NOTE_COEFFICIENTS,
    *,
    s_range: tuple[float, float] = S_RANGE,
    samples: int = 701,
) -> dict[str, Any]:
    """How far the note's parabola lies from ``fit`` over ``s_range``.

    Returns the largest absolute difference of the two curves and where it occurs, the
    fraction of the range over which the note's curve lies inside the fit's confidence
    band (and whether it does everywhere), and each note coefficient's distance from the
    fitted one in standard errors.
    """
    s = np.linspace(s_range[0], s_range[1], samples)
    ours = fit(s)
    theirs = _design(s) @ np.asarray(note, dtype=float)
    diff = np.abs(ours - theirs)
    lo, hi = confidence_band(fit, s)
    inside = (theirs >= lo) & (theirs <= hi)
    k = int(np.argmax(diff))
    z = (np.asarray(note) - fit.coef) / fit.se
    return {
        "note": dict(zip(("a", "b", "c"), note, strict=True)),
        "s_range": list(s_range),
        "max_abs_difference": float(diff[k]),
        "at_s": float(s[k]),
        "mean_abs_difference": float(diff.mean()),
        "note_inside_band": bool(inside.all()),
        "fraction_inside_band": float(inside.mean()),
        "note_minus_fit_in_se": dict(zip(("a", "b", "c"), map(float, z), strict=True)),
    }


def replicate_means(mu: np.ndarray, sigma: np.ndarray, phi: np.ndarray) -> dict[str, np.ndarray]:
    """Per-combination mean porosity, its standard deviation and the replicate count."""
    mu = np.asarray(mu, dtype=float)
    sigma = np.asarray(sigma, dtype=float)
    phi = np.asarray(phi, dtype=float)
    keys, inverse = np.unique(np.column_stack([mu, sigma]), axis=0, return_inverse=True)
    inverse = inverse.ravel()
    n = np.bincount(inverse)
    mean = np.bincount(inverse, phi) / n
    sq = np.bincount(inverse, (phi - mean[inverse]) ** 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        std = np.where(n > 1, np.sqrt(sq / np.maximum(n - 1, 1)), np.nan)
    return {"mu": keys[:, 0], "sigma": keys[:, 1], "s": keys[:, 1] / keys[:, 0],
            "mean": mean, "std": std, "n": n}  # fmt: skip


def mu_dependence(mu: np.ndarray, residuals: np.ndarray, *, level: float = 0.95) -> dict[str, Any]:
    """Does porosity depend on mu beyond s? A straight-line fit of the residuals on mu.

    Returns the slope (porosity per unit of mu) with its confidence interval and the
    two-sided p-value of a zero slope (scipy.stats.linregress).
    """
    from scipy import stats

    mu = np.asarray(mu, dtype=float)
    if np.unique(mu).size < 2:
        return {"slope": None, "ci": None, "p_value": None, "note": "one mu value only"}
    res = stats.linregress(mu, residuals)
    t = float(stats.t.ppf(0.5 + level / 2.0, mu.size - 2))
    half = t * float(res.stderr)
    return {
        "slope": float(res.slope),
        f"ci{round(100 * level)}": [float(res.slope) - half, float(res.slope) + half],
        "p_value": float(res.pvalue),
        "change_over_mu_range": float(res.slope * (mu.max() - mu.min())),
    }


# ----------------------------------------------------------------- the fit of a sweep


def sphere_summary(s: np.ndarray, phi: np.ndarray, fit: QuadraticFit) -> dict[str, Any]:
    """A 3D study against the literature: packing fraction ``1 - phi`` of equal spheres,
    the fit in packing fraction, and where the fitted packing fraction is lowest.

    Returns the equal-sphere packs' mean packing fraction with its standard deviation and
    standard error, the literature's `EQUAL_SPHERES_FRACTION` and the distance to it in
    combined standard errors; the parabola of the packing fraction (``-a, -b, 1 - c``);
    the mean packing fraction in classes of s (`S_CLASSES`) and the lowest class with s > 0
    against equal spheres (``class_dip``, in combined standard errors); and the dip of the
    parabola: the s of the fitted curve's minimum in ``[0, max s]`` and how far it lies
    below the fit at 0 (a parabola can dip where the class means only flatten).
    """
    s = np.asarray(s, dtype=float)
    phi = np.asarray(phi, dtype=float)
    fraction = 1.0 - phi
    ref, ref_err = EQUAL_SPHERES_FRACTION
    equal = fraction[s == 0.0]
    out: dict[str, Any] = {"literature_equal_spheres": {"fraction": ref, "uncertainty": ref_err}}
    if equal.size:
        err = float(np.std(equal, ddof=1) / np.sqrt(equal.size)) if equal.size > 1 else None
        out["equal_spheres"] = {
            "packs": int(equal.size),
            "fraction_mean": float(equal.mean()),
            "fraction_std": float(np.std(equal, ddof=1)) if equal.size > 1 else None,
            "fraction_se": err,
            "minus_literature": float(equal.mean() - ref),
            "within_literature_uncertainty": bool(abs(equal.mean() - ref) <= ref_err),
        }
    a, b, c = (float(v) for v in fit.coef)
    se = fit.se
    out["fraction_fit"] = {
        "a": -a, "b": -b, "c": 1.0 - c,
        "se": {"a": float(se[0]), "b": float(se[1]), "c": float(se[2])},
        "ci95": {n: [1.0 - hi if n == "c" else -hi, 1.0 - lo if n == "c" else -lo]
                 for n, (lo, hi) in zip("abc", fit.ci, strict=True)},
    }  # fmt: skip
    classes: list[dict[str, Any]] = []
    half = 0.5 * (S_CLASSES[1] - S_CLASSES[0])
    for centre in S_CLASSES:
        sel = s == 0.0 if centre == 0.0 else (s > 0.0) & (np.abs(s - centre) <= half)
        if sel.any():
            n = int(sel.sum())
            err = float(np.std(fraction[sel], ddof=1) / np.sqrt(n)) if n > 1 else None
            classes.append({"s": centre, "packs": n,
                            "fraction_mean": float(fraction[sel].mean()),
                            "fraction_se": err,
                            "porosity_mean": float(phi[sel].mean())})  # fmt: skip
    out["classes"] = classes
    # the dip in the data: the lowest class mean with s > 0 against equal spheres
    later = [c for c in classes if c["s"] > 0.0]
    if classes and classes[0]["s"] == 0.0 and later:
        low = min(later, key=lambda c: c["fraction_mean"])
        errs = [classes[0]["fraction_se"], low["fraction_se"]]
        diff = low["fraction_mean"] - classes[0]["fraction_mean"]
        both = math.hypot(*errs) if None not in errs else None
        out["class_dip"] = {
            "s": low["s"],
            "minus_s0": diff,
            "in_se": diff / both if both else None,
        }
    grid = np.linspace(0.0, float(s.max()), 701)
    curve = 1.0 - fit(grid)
    k = int(np.argmin(curve))
    out["dip"] = {
        "s_at_minimum": float(grid[k]),
        "fraction_at_minimum": float(curve[k]),
        "depth_below_s0": float(curve[0] - curve[k]),
        "rise_to_s_max": float(curve[-1] - curve[k]),
        "s_max": float(grid[-1]),
    }
    return out


#: Centres of the s classes of `sphere_summary` (each +- half the spacing; 0 exactly).
S_CLASSES: tuple[float, ...] = (0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35)


@dataclass(frozen=True)
class _Reference:
    """What a study is compared with in `fit_study`: the method note's parabola (disks) or
    the literature on spheres."""

    #: The entries after ``fit``: the comparison with the note, or the dimension.
    header: Callable[[QuadraticFit], dict[str, Any]]
    #: The entries after the residuals (the spheres' summary).
    summary: Callable[[np.ndarray, np.ndarray, QuadraticFit], dict[str, Any]]
    #: Whether the fits are compared with the note's parabola.
    note: bool


_REFERENCES: dict[int, _Reference] = {
    2: _Reference(
        header=lambda fit: {"comparison": compare_with_note(fit)},
        summary=lambda s, phi, fit: {},
        note=True,
    ),
    3: _Reference(
        header=lambda fit: {"dim": 3},
        summary=lambda s, phi, fit: {"spheres": sphere_summary(s, phi, fit)},
        note=False,
    ),
}


def fit_study(
    rows: list[dict[str, Any]], boundary: str, *, s_min: float = 0.0, dim: int = 2
) -> dict[str, Any]:
    """The content of ``fit.json`` for the sweep rows of one boundary with s >= s_min.

    A 2D study (``dim=2``) is compared with the method note's parabola; a 3D study
    (spheres) with the literature instead (`sphere_summary`, key ``"spheres"``). Scenes
    without a bulk window (porosity None) are skipped and counted under
    ``"scenes_without_window"`` (present only when there are some).
    """
    rows = [r for r in rows if r.get("boundary", "periodic") == boundary]
    if not rows:
        raise InputError(f"the sweep has no {boundary} scenes; choose --boundary")
    rows = [r for r in rows if r["sigma"] / r["mu"] >= s_min]
    if not rows:
        raise InputError(f"no scene has sigma/mu >= {s_min:g}; lower --s-min")
    without_window = sum(r.get("porosity") is None for r in rows)
    rows = [r for r in rows if r.get("porosity") is not None]
    if not rows:
        raise InputError(
            f"none of the {without_window} scenes has a bulk window (porosity undefined: "
            "the packs are too shallow); rerun the sweep with a larger height"
        )
    mu = np.array([r["mu"] for r in rows], dtype=float)
    sigma = np.array([r["sigma"] for r in rows], dtype=float)
    phi = np.array([r["porosity"] for r in rows], dtype=float)
    s = sigma / mu
    scenes = fit_quadratic(s, phi)
    reference = _REFERENCES[dim]
    out: dict[str, Any] = {
        "boundary": boundary,
        "s_min": s_min,
        "scenes": len(rows),
        **({"scenes_without_window": without_window} if without_window else {}),
        "combinations": int(np.unique(np.column_stack([mu, sigma]), axis=0).shape[0]),
        "fit": scenes.to_dict(),
        **reference.header(scenes),
        "mu_dependence": mu_dependence(mu, scenes.residuals),
        "residuals": [
            {
                "mu": float(m),
                "sigma": float(g),
                "repeat": int(r.get("repeat", 0)),
                "residual": float(e),
            }
            for m, g, r, e in zip(mu, sigma, rows, scenes.residuals, strict=True)
        ],
    }
    out.update(reference.summary(s, phi, scenes))
    means = replicate_means(mu, sigma, phi)
    if means["n"].max() > 1:
        on_means = fit_quadratic(means["s"], means["mean"])
        out["replicate_means"] = {
            "repeats_min": int(means["n"].min()),
            "repeats_max": int(means["n"].max()),
            "spread_mean_std": float(np.nanmean(means["std"])),
            "spread_median_std": float(np.nanmedian(means["std"])),
            "fit": on_means.to_dict(),
        }
        if reference.note:
            out["replicate_means"]["comparison"] = compare_with_note(on_means)
        out["single_pack_studies"] = _single_pack_studies(
            rows, mu, sigma, phi, note=reference.note
        )
    return out


def _single_pack_studies(
    rows: list[dict[str, Any]], mu: Any, sigma: Any, phi: Any, *, note: bool = True
) -> dict[str, Any]:
    """Fit every repeat index on its own: each is a one-pack-per-combination study like
    the note's, and their spread is the statistical error of such a study."""
    repeat = np.array([r.get("repeat", 0) for r in rows])
    coefs, diffs = [], []
    for k in np.unique(repeat):
        sel = repeat == k
        if np.unique(sigma[sel] / mu[sel]).size < 3 or sel.sum() < 4:
            continue
        one = fit_quadratic(sigma[sel] / mu[sel], phi[sel])
        coefs.append(one.coef)
        diffs.append(compare_with_note(one)["max_abs_difference"])
    if len(coefs) < 2:
        return {"studies": len(coefs)}
    c = np.array(coefs)
    out: dict[str, Any] = {
        "studies": len(coefs),
        "coefficients": {n: c[:, i].tolist() for i, n in enumerate("abc")},
        "std": {n: float(np.std(c[:, i], ddof=1)) for i, n in enumerate("abc")},
    }
    if note:
        out["max_abs_difference_to_note"] = diffs
    return out
