"""Measured particle size distributions: a sieve analysis as a PSD of disk radii.

A sieve analysis gives, for a stack of sieves, the mass of grains retained on each sieve
(or the cumulative percentage of the mass passing each). A sieve opening ``d`` is a
diameter; the grains retained on the sieve of opening ``d_i`` and passed by the next
coarser one, ``d_{i+1}``, form the *class* ``[d_i, d_{i+1})``, of radii
``[a_i, b_i) = [d_i / 2, d_{i+1} / 2)``.

From masses to a number distribution
------------------------------------
In 2D a grain's mass is proportional to its area, ``pi r**2``, so a sieve table is an
*area-weighted* distribution of radii. Within a class the mass is taken as uniform in
``r`` (the table says nothing finer), so the area density is piecewise constant:
``g(r) = m_i / (b_i - a_i)`` on class ``i`` with mass fraction ``m_i``. The number density
of disks is that area density times ``1/r**2`` (the same weighting as the
weighted-corrected normal, :class:`porepack.psd.WeightedNormalPSD`), normalised:

    f(r) = m_i / ((b_i - a_i) r**2) / Z,   Z = sum_j m_j / (a_j b_j),

because the integral of ``1/r**2`` over ``[a, b]`` is ``(b - a) / (a b)``. A disk
therefore falls in class ``i`` with probability ``p_i = m_i / (a_i b_i Z)``, and within the
class its radius has the density ``~ 1/r**2``, whose CDF
``(1/a - 1/r) / (1/a - 1/b)`` inverts in closed form to ``r = a b / (b - t (b - a))``.
Sampling (``ppf``) is exact: pick the class from the cumulative ``p``, then invert within it.

For spheres (``weight_exponent=3``) mass goes with volume and the weight is ``1/r**3``;
in general ``1/r**k``, whose integral over ``[a, b]`` is ``(a**(1-k) - b**(1-k)) / (k-1)``
and whose within-class CDF inverts in closed form just the same.

Summary statistics
------------------
``mu`` and ``sigma`` of a :class:`SievePSD` are the mean and the standard deviation of the
radius in the *sieve (area) distribution* ``g``, just as ``mu`` and ``sigma`` of the normal
laws describe their underlying sieve distribution; ``sigma / mu`` is the sorting that
places a measured PSD on porepack's porosity against ``sigma/mu`` curve. ``mean()`` and
``var()`` are the moments of the disks (the number distribution ``f``), as for every PSD.
:meth:`SievePSD.summary` lists both, with the mass-median diameter ``d50``.

The file format of sieve tables is :mod:`porepack.io.sieve`
(:func:`porepack.io.sieve.read_sieve_csv`).

Examples
--------
>>> import numpy as np
>>> from porepack.psd.sieve import SievePSD
>>> psd = SievePSD(openings=(0.25, 0.5, 1.0), retained=(1.0, 1.0), unit="mm")
>>> psd.rmin, psd.rmax
(0.125, 0.5)
>>> round(psd.mu, 6), round(psd.sigma / psd.mu, 6)
(0.28125, 0.390209)
>>> r = psd.sample(np.random.default_rng(1), 3)
>>> bool(np.all((psd.rmin <= r) & (r <= psd.rmax)))
True
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from functools import cached_property
from typing import Any, ClassVar, Final

import numpy as np
import numpy.typing as npt

from porepack.errors import InputError
from porepack.psd.base import (
    DEFAULT_WEIGHT_EXPONENT,
    QUAD_OPTS,
    FloatArray,
    LawBase,
    check_weight_exponent,
    fmt,
    libm_map,
)
from porepack.psd.scale import unit_exponent

__all__ = [
    "LENGTH_UNITS",
    "TRUNCATED_NORMAL_STD",
    "SievePSD",
    "sieve_from_dict",
]

#: Length units of the opening column, ``opening_<unit>``.
LENGTH_UNITS: Final[tuple[str, ...]] = ("um", "mm", "cm", "m")
#: Standard deviation of the standard normal truncated to [-2, 2]: a weighted normal of
#: parameter sigma has an area (sieve) distribution of standard deviation ~0.880 sigma.
TRUNCATED_NORMAL_STD: Final[float] = math.sqrt(
    1.0 - 4.0 * math.exp(-2.0) / math.sqrt(2.0 * math.pi) / math.erf(math.sqrt(2.0))
)
_RECORD_KEYS: Final[tuple[str, ...]] = ("law", "unit", "openings", "retained", "mu", "sigma")
#: Keys a record may lack (records written before porepack knew spheres).
_OPTIONAL_KEYS: Final[tuple[str, ...]] = ("weight_exponent",)


def _sinh_minus_x(x: FloatArray) -> FloatArray:
    """``sinh(x) - x`` for ``x >= 0`` without cancellation (series below 1)."""
    out = np.sinh(x) - x
    small = x < 1.0
    xs = x[small]
    term = xs**3 / 6.0
    total = term.copy()
    for k in range(2, 12):  # x**23 / 23! < 4e-23 for x < 1
        term = term * xs * xs / ((2 * k) * (2 * k + 1))
        total += term
    out[small] = total
    return out


def _pooled(p: FloatArray, means: FloatArray, variances: FloatArray) -> tuple[float, float]:
    """Mean and variance of a mixture with weights ``p`` of the given class moments."""
    mean = float(np.sum(p * means))
    return mean, float(np.sum(p * (variances + (means - mean) ** 2)))


def _power_integral(a: FloatArray, b: FloatArray, p: int) -> FloatArray:
    """Integrals of ``r**p`` over ``[a, b]`` (``a > 0``), elementwise."""
    if p == -1:
        return np.asarray(np.log(b / a), dtype=np.float64)
    q = p + 1
    return np.asarray((b**q - a**q) / q, dtype=np.float64)


@dataclasses.dataclass(frozen=True)
class SievePSD(LawBase):
    """The PSD of disk radii measured by a sieve analysis (law ``"sieve"``).

    Parameters
    ----------
    openings : sequence of float
        Sieve openings (diameters) ``d_0 < d_1 < ... < d_K``, all > 0, strictly increasing.
    retained : sequence of float
        Mass of class ``i`` (retained on ``d_i``, passed by ``d_{i+1}``), ``K`` values
        >= 0; only their ratios matter (grams, percent or fractions). At least two
        classes must be non-empty.
    unit : str
        Length unit of the openings, one of :data:`LENGTH_UNITS`; radii are in this unit.
    weight_exponent : int, keyword-only
        ``k`` of the mass-to-number weight ``1/r**k``: 2 (disks, the default) or 3
        (spheres).

    Attributes
    ----------
    mu, sigma : float
        Mean and standard deviation of the radius in the sieve (area) distribution.

    Raises
    ------
    porepack.errors.InputError
        If a value is not finite, the openings are not increasing and positive, a mass is
        negative, the lengths disagree, fewer than two classes hold mass, or the unit is
        unknown.

    Examples
    --------
    >>> from porepack.psd.sieve import SievePSD
    >>> psd = SievePSD((0.125, 0.25, 0.5, 1.0), (0.0, 3.0, 1.0), unit="mm")
    >>> psd.rmin, psd.rmax  # the empty finest class is not part of the support
    (0.125, 0.5)
    >>> psd.mean() < psd.mu  # fewer large disks carry the same mass as many small ones
    True
    >>> psd = SievePSD((1.0, 2.0, 4.0), (0.5, 0.5), unit="mm")
    >>> psd.pdf([0.4, 0.5, 1.0, 2.0, 2.1]).round(6)
    array([0. , 3.2, 0.4, 0.1, 0. ])
    >>> psd.cdf([0.5, 1.0, 2.0]), psd.ppf([0.0, 0.8, 1.0])
    (array([0. , 0.8, 1. ]), array([0.5, 1. , 2. ]))

    The record (:meth:`to_dict`) is the table itself, plus ``mu`` and ``sigma``, derived and
    checked against the table when :func:`sieve_from_dict` reads it back:

    >>> record = psd.to_dict()
    >>> record["law"], record["openings"], record["retained"], record["mu"]
    ('sieve', [1.0, 2.0, 4.0], [0.5, 0.5], 1.125)
    """

    openings: tuple[float, ...]
    retained: tuple[float, ...]
    unit: str = "mm"
    weight_exponent: int = dataclasses.field(default=DEFAULT_WEIGHT_EXPONENT, kw_only=True)
    _law: ClassVar[str] = "sieve"
    _record_fields: ClassVar[tuple[str, ...]] = (
        "unit",
        "openings",
        "retained",
        "mu",
        "sigma",
        "weight_exponent",
    )

    def __post_init__(self) -> None:
        d = self._floats("openings", self.openings)
        m = self._floats("retained", self.retained)
        if self.unit not in LENGTH_UNITS:
            raise InputError(
                f"unit must be one of {', '.join(map(repr, LENGTH_UNITS))} (got {self.unit!r}); "
                "give the length unit of the openings"
            )
        if d.size < 2 or m.size != d.size - 1:
            raise InputError(
                f"a sieve PSD needs K+1 openings and K class masses (got {d.size} openings "
                f"and {m.size} masses); give the mass between each pair of openings"
            )
        if not (d[0] > 0.0 and np.all(np.diff(d) > 0.0)):
            raise InputError(
                "openings must be positive and strictly increasing (got "
                f"{', '.join(fmt(v) for v in d)}); sort them and drop repeated sieves"
            )
        if np.any(m < 0.0):
            i = int(np.argmax(m < 0.0))
            raise InputError(
                f"the mass of class [{fmt(d[i])}, {fmt(d[i + 1])}) is negative "
                f"({fmt(m[i])}); masses must be >= 0"
            )
        nonempty = int(np.count_nonzero(m > 0.0))
        if nonempty < 2:
            raise InputError(
                f"the table has {nonempty} non-empty size class{'es' if nonempty != 1 else ''}; "
                "a measured PSD needs mass on at least two sieves"
            )
        object.__setattr__(self, "weight_exponent", check_weight_exponent(self.weight_exponent))
        object.__setattr__(self, "openings", tuple(float(v) for v in d))
        object.__setattr__(self, "retained", tuple(float(v) for v in m))

    @staticmethod
    def _floats(name: str, values: object) -> FloatArray:
        try:
            arr = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError(f"{name} must be a sequence of numbers (got {values!r})") from None
        if arr.ndim != 1:
            raise InputError(f"{name} must be a flat sequence of numbers (got shape {arr.shape})")
        if not np.all(np.isfinite(arr)):
            raise InputError(f"{name} must be finite numbers (got {arr.tolist()!r})")
        return arr

    # -- scaled units -----------------------------------------------------------------------

    @cached_property
    def _exponent(self) -> int:
        """0, or the ``e`` of :func:`porepack.psd.scale.unit_exponent` for openings beyond
        ``2**+-128``: the class weights ``r**-k`` would over- or underflow there."""
        return unit_exponent(self.openings[0] / 2.0, self.openings[-1] / 2.0)

    @cached_property
    def _twin(self) -> SievePSD:
        """The same table with openings times ``2**_exponent``: it computes, this scales.

        A power of two scales the formulas exactly, so the twin's radii, scaled back, are
        the radii of the table; inside ``2**+-128`` there is no twin (no change at all).
        """
        return SievePSD(
            tuple(math.ldexp(v, self._exponent) for v in self.openings),
            self.retained,
            unit=self.unit,
            weight_exponent=self.weight_exponent,
        )

    # -- the non-empty classes --------------------------------------------------------------

    @cached_property
    def _classes(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """``(a, b, w, p_lo, p)`` of the non-empty classes, in radii.

        ``w = m / (b - a) / Z`` is the number density times ``r**k`` (so ``f = w / r**k``),
        ``p`` the class probabilities and ``p_lo`` their cumulative sums before each class.
        """
        d = np.asarray(self.openings)
        m = np.asarray(self.retained)
        keep = m > 0.0
        a, b = 0.5 * d[:-1][keep], 0.5 * d[1:][keep]
        mass = m[keep] / m[keep].sum()
        # The integral of 1/r**k over each class, per unit width.
        per_width = _power_integral(a, b, -self.weight_exponent) / (b - a)
        z = float(np.sum(mass * per_width))
        p = mass * per_width / z
        p_lo = np.concatenate(([0.0], np.cumsum(p)[:-1]))
        w = mass / (b - a) / z
        for arr in (a, b, w, p_lo, p):
            arr.setflags(write=False)
        return a, b, w, p_lo, p

    @cached_property
    def _area_moments(self) -> tuple[float, float]:
        """Mean and variance of the radius in the sieve (area) distribution."""
        d = np.asarray(self.openings)
        m = np.asarray(self.retained)
        f = m / m.sum()
        a, b = 0.5 * d[:-1], 0.5 * d[1:]
        centre = 0.5 * (a + b)
        mean = float(np.sum(f * centre))
        var = float(np.sum(f * ((b - a) ** 2 / 12.0 + (centre - mean) ** 2)))
        return mean, var

    @cached_property
    def _number_moments(self) -> tuple[float, float]:
        """Mean and variance of the radius of the grains, closed form per class for k = 2."""
        a, b, _, _, p = self._classes
        if self.weight_exponent != 2:
            return self._number_moments_by_quadrature()
        s = np.log(b / a)
        mean_i = a * s / -np.expm1(-s)
        x = 0.5 * s
        sinh = np.sinh(x)
        # var_i = a b (1 - (x / sinh x)**2) = a b (sinh x - x)(sinh x + x) / sinh(x)**2
        var_i = a * b * _sinh_minus_x(x) * (sinh + x) / (sinh * sinh)
        return _pooled(p, mean_i, var_i)

    def _number_moments_by_quadrature(self) -> tuple[float, float]:
        """Mean and variance of the grains for any ``k``, centred per class by quadrature."""
        from scipy import integrate  # deferred: keeps `import porepack` light

        a, b, _, _, p = self._classes
        k = self.weight_exponent
        mean_i = _power_integral(a, b, 1 - k) / _power_integral(a, b, -k)
        var_i = np.array(
            [
                integrate.quad(lambda r, c=c: (r - c) ** 2 * r**-k, lo, hi, **QUAD_OPTS)[0]
                for lo, hi, c in zip(a, b, mean_i, strict=True)
            ]
        ) / _power_integral(a, b, -k)
        return _pooled(p, mean_i, var_i)

    # -- description ------------------------------------------------------------------------

    @property
    def mu(self) -> float:
        """Mean radius of the sieve (area-weighted) distribution."""
        if self._exponent:
            return math.ldexp(self._twin.mu, -self._exponent)
        return self._area_moments[0]

    @property
    def sigma(self) -> float:
        """Standard deviation of the radius in the sieve (area-weighted) distribution."""
        if self._exponent:
            return math.ldexp(self._twin.sigma, -self._exponent)
        return math.sqrt(self._area_moments[1])

    @property
    def rmin(self) -> float:
        """Smallest radius: half the lower opening of the finest non-empty class."""
        m = np.asarray(self.retained)
        return 0.5 * self.openings[int(np.argmax(m > 0.0))]

    @property
    def rmax(self) -> float:
        """Largest radius: half the upper opening of the coarsest non-empty class."""
        m = np.asarray(self.retained)
        return 0.5 * self.openings[m.size - int(np.argmax(m[::-1] > 0.0))]

    def summary(self) -> dict[str, Any]:
        """Summary statistics, to place the measured PSD on the porosity-sigma/mu curve.

        Returns
        -------
        dict
            ``unit``; ``mu`` and ``sigma`` (mean and standard deviation of the radius in the
            sieve, i.e. area-weighted, distribution) and ``sorting = sigma / mu``;
            ``equivalent_normal_s``, the parameter ratio ``sigma/mu`` of the weighted
            normal whose sieve distribution has the same ``sigma / mu`` (its ``+-2 sigma``
            truncation narrows the standard deviation to 0.880 ``sigma``);
            ``mean_radius`` and ``std_radius`` of the disks (the number distribution);
            ``d10``, ``d50``, ``d60`` (diameters that 10, 50, 60 % of the mass passes) and
            the uniformity coefficient ``cu = d60 / d10``; ``classes``, the number of
            non-empty classes.

        Examples
        --------
        >>> from porepack.psd.sieve import SievePSD
        >>> s = SievePSD((1.0, 2.0, 4.0), (0.5, 0.5), unit="mm").summary()
        >>> s["d50"], round(s["sorting"], 4), round(s["equivalent_normal_s"], 4)
        (2.0, 0.3902, 0.4436)
        """
        d = np.asarray(self.openings)
        m = np.asarray(self.retained)
        passing = np.concatenate(([0.0], np.cumsum(m) / m.sum()))
        passing[-1] = 1.0

        def diameter(q: float) -> float:
            # strictly increasing part of the passing curve, so interp is single-valued
            keep = np.concatenate(([True], np.diff(passing) > 0.0))
            return float(np.interp(q, passing[keep], d[keep]))

        mean, std = self.mean(), self._std()
        d10, d60 = diameter(0.1), diameter(0.6)
        sorting = self.sigma / self.mu
        return {
            "unit": self.unit,
            "mu": self.mu,
            "sigma": self.sigma,
            "sorting": sorting,
            "equivalent_normal_s": sorting / TRUNCATED_NORMAL_STD,
            "mean_radius": mean,
            "std_radius": std,
            "d10": d10,
            "d50": diameter(0.5),
            "d60": d60,
            "cu": d60 / d10,
            "classes": int(self._classes[0].size),
        }

    # -- distribution functions -------------------------------------------------------------

    def _pdf(self, r: FloatArray) -> FloatArray:
        """Number density of the radius: ``m_i / ((b_i - a_i) r**k Z)`` in class ``i``.

        Classes are closed on the left, ``[a_i, b_i)``; ``rmax`` belongs to the last one.
        """
        if self._exponent:
            e = self._exponent
            return np.ldexp(self._twin._pdf(np.ldexp(r, e)), e)
        a, _, w, _, _ = self._classes
        k = np.clip(np.searchsorted(a, r, side="right") - 1, 0, a.size - 1)
        inside = (r >= self.rmin) & (r <= self.rmax) & (r < self._upper(k, r))
        out = np.zeros(r.shape)
        ri = r[inside]
        out[inside] = w[k[inside]] / (
            ri * ri if self.weight_exponent == 2 else ri**self.weight_exponent
        )
        return out

    def _upper(self, k: npt.NDArray[np.intp], r: FloatArray) -> FloatArray:
        """Upper edge of class ``k`` (``rmax`` counted as inside the last class)."""
        b = self._classes[1]
        upper = b[k].copy()
        upper[k == b.size - 1] = np.inf
        return upper

    def _cdf(self, r: FloatArray) -> FloatArray:
        """Fraction of disks with radius <= ``r``, closed form."""
        if self._exponent:
            return self._twin._cdf(np.ldexp(r, self._exponent))
        a, b, _, p_lo, p = self._classes
        k = np.clip(np.searchsorted(a, r, side="right") - 1, 0, a.size - 1)
        ak, bk = a[k], b[k]
        within = np.clip(r, ak, bk)
        q = 1 - self.weight_exponent
        frac = (ak**q - within**q) / (ak**q - bk**q)
        return np.asarray(p_lo[k] + p[k] * frac, dtype=np.float64)

    def _ppf(self, u: FloatArray) -> FloatArray:
        """Inverse CDF, exact: the class from the cumulative ``p``, then invert within it.

        Within a class the CDF of ``1/r**k`` inverts to ``a b / (b - t (b - a))`` for
        ``k = 2`` and to ``(a**q - t (a**q - b**q))**(1/q)``, ``q = 1 - k``, in general.
        """
        if self._exponent:
            return np.ldexp(self._twin._ppf(u), -self._exponent)
        a, b, _, p_lo, p = self._classes
        k = np.clip(np.searchsorted(p_lo, u, side="right") - 1, 0, a.size - 1)
        ak, bk = a[k], b[k]
        t = np.clip((u - p_lo[k]) / p[k], 0.0, 1.0)
        if self.weight_exponent == 2:
            inverse = ak * bk / (bk - t * (bk - ak))
        else:
            q = 1 - self.weight_exponent
            power = libm_map(lambda v: v**q, ak), libm_map(lambda v: v**q, bk)
            inverse = libm_map(lambda v: v ** (1.0 / q), power[0] - t * (power[0] - power[1]))
        return np.asarray(np.clip(inverse, ak, bk), dtype=np.float64)

    def _mass_ppf(self, q: float, power: int) -> float:
        """Closed form: the class from the cumulative class masses, then invert within it.

        The mass density of grains of mass ``r**power`` is ``w_i r**(power - k)`` in class
        ``i``; for ``power = k`` (the table's own weighting) it is uniform in ``r``, so the
        passing curve is linear in the diameter between two sieves.
        """
        if self._exponent:
            return math.ldexp(self._twin._mass_ppf(q, power), -self._exponent)
        a, b, w, _, _ = self._classes
        excess = power - self.weight_exponent
        masses = w * _power_integral(a, b, excess)
        cumulative = np.concatenate(([0.0], np.cumsum(masses))) / masses.sum()
        i = int(np.clip(np.searchsorted(cumulative, q, side="right") - 1, 0, a.size - 1))
        lo, hi = float(a[i]), float(b[i])
        t = float(np.clip((q - cumulative[i]) / (cumulative[i + 1] - cumulative[i]), 0.0, 1.0))
        if excess == 0:
            inverse = lo + t * (hi - lo)
        elif excess == -1:
            inverse = lo * (hi / lo) ** t
        else:
            e = excess + 1
            inverse = (lo**e + t * (hi**e - lo**e)) ** (1.0 / e)
        return float(min(max(inverse, lo), hi))

    # -- moments ---------------------------------------------------------------------------

    def mean(self) -> float:
        """Mean radius of the disks (the number distribution), closed form.

        Examples
        --------
        >>> from porepack.psd.sieve import SievePSD
        >>> round(SievePSD((1.0, 2.0, 4.0), (0.5, 0.5), unit="mm").mean(), 6)
        0.831777
        """
        if self._exponent:
            return math.ldexp(self._twin.mean(), -self._exponent)
        return self._number_moments[0]

    def _std(self) -> float:
        """Standard deviation of the radius of the grains (finite where ``var`` is not)."""
        if self._exponent:
            return math.ldexp(self._twin._std(), -self._exponent)
        return math.sqrt(self._number_moments[1])

    def var(self) -> float:
        """Variance of the radius of the disks, closed form, without cancellation.

        Examples
        --------
        >>> from porepack.psd.sieve import SievePSD
        >>> round(SievePSD((1.0, 2.0, 4.0), (0.5, 0.5), unit="mm").var(), 6)
        0.108148
        """
        if self._exponent:
            return self._std() ** 2  # over- or underflows where the variance is not a float
        return self._number_moments[1]


# ------------------------------------------------------------------------------- records


def sieve_from_dict(d: Mapping[str, Any]) -> SievePSD:
    """Rebuild a :class:`SievePSD` from its :meth:`~SievePSD.to_dict` record.

    Raises
    ------
    porepack.errors.InputError
        If a key is missing or unknown, the table is invalid, or the recorded ``mu`` and
        ``sigma`` do not match the table (the record was edited or damaged).

    Examples
    --------
    >>> from porepack.psd.sieve import SievePSD, sieve_from_dict
    >>> psd = SievePSD((1.0, 2.0, 4.0), (0.5, 0.5), unit="mm")
    >>> sieve_from_dict(psd.to_dict()) == psd
    True
    """
    missing = [key for key in _RECORD_KEYS if key not in d]
    if missing:
        raise InputError(
            f"sieve PSD record is missing key(s) {', '.join(map(repr, missing))}; it needs "
            f"{', '.join(map(repr, _RECORD_KEYS))}, as written by to_dict()"
        )
    unknown = sorted(str(key) for key in d if key not in _RECORD_KEYS + _OPTIONAL_KEYS)
    if unknown:
        raise InputError(
            f"sieve PSD record has unknown key(s) {', '.join(map(repr, unknown))}; "
            f"only {', '.join(map(repr, _RECORD_KEYS))} are allowed"
        )
    psd = SievePSD(
        openings=d["openings"],
        retained=d["retained"],
        unit=d["unit"],
        weight_exponent=d.get("weight_exponent", DEFAULT_WEIGHT_EXPONENT),
    )
    for key in ("mu", "sigma"):
        value, expected = d[key], getattr(psd, key)
        if not isinstance(value, int | float) or not math.isclose(
            float(value), expected, rel_tol=1e-9, abs_tol=0.0
        ):
            raise InputError(
                f"sieve PSD record has {key} = {value!r} but its table gives "
                f"{fmt(expected)}; the record was edited or damaged"
            )
    return psd
