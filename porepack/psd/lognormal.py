"""The weighted-corrected lognormal law (``"lognormal"``), common for sediments.

Its inverse CDF is closed form (a lognormal times a power of ``r`` is a lognormal), so it
needs no numerical inversion.

The *phi-normal* law of sedimentology (the mass distribution normal in Krumbein phi,
``phi = -log2(d / 1 mm)``) is this law in other parameters: ``log d`` normal is ``phi``
normal, with phi sorting ``s_ln / ln 2`` and median diameter ``2 exp(m)``.
:meth:`WeightedLognormalPSD.from_phi` builds it from the median and the sorting.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from functools import cached_property
from typing import Any, ClassVar, Final

import numpy as np

from porepack.errors import InputError
from porepack.psd.base import (
    HALF_WIDTH,
    INV_SQRT_2PI,
    QUAD_OPTS,
    FloatArray,
    MeanSigmaLaw,
    check_weight_exponent,
    fmt,
    libm_map,
    phi,
    real_parameter,
)

__all__ = ["MAX_TRUNCATION", "WeightedLognormalPSD"]

_LOG_FLOAT_MAX = math.log(sys.float_info.max)
#: Largest truncation accepted, in units of s_ln: the normal's mass beyond 8 sd is 1.2e-15.
MAX_TRUNCATION: Final[float] = 8.0


@dataclasses.dataclass(frozen=True)
class WeightedLognormalPSD(MeanSigmaLaw):
    """The weighted-corrected lognormal PSD (law ``"lognormal"``), common for sediments.

    ``mu`` and ``sigma`` are the mean and the standard deviation of the radius in the
    *underlying sieve (area) distribution*, a lognormal, exactly as ``mu`` and ``sigma`` of
    :class:`WeightedNormalPSD` are those of its underlying normal: with
    ``s_ln**2 = log(1 + (sigma/mu)**2)`` and ``m = log(mu) - s_ln**2/2``, ``log r`` of that
    distribution is normal with mean ``m`` and standard deviation ``s_ln``. It is truncated
    like the normal, at ``+-2 s_ln`` in log space, so the support is
    ``[exp(m - 2 s_ln), exp(m + 2 s_ln)]`` and the smallest radius is always positive (any
    ``sigma >= 0`` is allowed). The number density is the mass density times ``1/r**k``
    (``k = weight_exponent``), normalised; a lognormal times a power of ``r`` is again a
    lognormal, so the number law is ``log r ~ N(m - k s_ln**2, s_ln)`` truncated to the same
    interval, and ``pdf``, ``cdf``,
    ``ppf``, ``mean`` are closed form (``var`` by quadrature, to avoid cancellation).
    The truncation ``+-T s_ln`` is an option (``truncation``, ``T = 2`` by default).

    Parameters
    ----------
    mu : float
        Mean radius of the underlying (area-weighted) lognormal, > 0.
    sigma : float
        Its standard deviation, >= 0. ``sigma = 0`` makes every radius equal to ``mu``.
    weight_exponent : int, keyword-only
        ``k`` of the weight ``1/r**k``: 2 (disks, the default) or 3 (spheres).
    truncation : float, keyword-only
        ``T`` of the support ``m +- T s_ln`` in ``log r``, with ``0 < T <= 8``; 2 by
        default (recorded by :meth:`to_dict` only when it is not 2, so older records
        read unchanged).

    Raises
    ------
    porepack.errors.InputError
        If a parameter is not a finite real number or violates a constraint.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.psd import WeightedLognormalPSD
    >>> psd = WeightedLognormalPSD(mu=20, sigma=6)
    >>> round(psd.rmin, 4), round(psd.rmax, 4)
    (10.6496, 34.4588)
    >>> psd.mean() < psd.mu
    True
    >>> r = psd.ppf(np.array([0.1, 0.5, 0.9]))
    >>> np.allclose(psd.cdf(r), [0.1, 0.5, 0.9], rtol=0, atol=1e-14)
    True
    >>> psd.to_dict()
    {'law': 'lognormal', 'mu': 20.0, 'sigma': 6.0, 'weight_exponent': 2}
    >>> psd.pdf(5.0), round(psd.pdf(15.0), 6), psd.cdf(psd.rmin), psd.cdf(psd.rmax)
    (0.0, 0.095924, 0.0, 1.0)
    >>> psd.ppf(0.0) == psd.rmin, psd.ppf(1.0) == psd.rmax
    (True, True)
    >>> round(psd.mean(), 6), round(psd.var(), 6)
    (17.362935, 20.273158)
    >>> WeightedLognormalPSD(20, 0).sample(np.random.default_rng(7), 2)
    array([20., 20.])
    """

    truncation: float = dataclasses.field(default=HALF_WIDTH, kw_only=True)
    _law: ClassVar[str] = "lognormal"

    def __post_init__(self) -> None:
        super().__post_init__()
        t = real_parameter("truncation", self.truncation)
        if not 0.0 < t <= MAX_TRUNCATION:
            raise InputError(
                f"truncation must satisfy 0 < truncation <= {fmt(MAX_TRUNCATION)} (got "
                f"{fmt(t)}); it is the half-width of the support in units of s_ln (2 by "
                "default)"
            )
        object.__setattr__(self, "truncation", t)
        if not self.m + t * self.s_ln < _LOG_FLOAT_MAX:
            raise InputError(
                f"the largest radius exp(m + {fmt(t)} s_ln) must be finite (got "
                f"mu={fmt(self.mu)}, sigma={fmt(self.sigma)}); pass a smaller sigma/mu"
            )

    @classmethod
    def from_phi(
        cls,
        d50: float | None,
        sorting: float | None,
        *,
        truncation: float = HALF_WIDTH,
        weight_exponent: int = 2,
    ) -> WeightedLognormalPSD:
        """The phi-normal law: the mass distribution normal in Krumbein phi.

        ``phi = -log2(d / 1 mm)`` normal with standard deviation ``sorting`` (phi units) is
        ``log d`` normal with ``s_ln = sorting ln 2``; the median of the mass is ``d50``
        (a diameter). This is the lognormal law with ``m = log(d50 / 2)`` and that
        ``s_ln``, i.e. ``mu = exp(m + s_ln**2 / 2)``, ``sigma = mu sqrt(exp(s_ln**2) - 1)``
        (the record is the lognormal's). Radii are in the length unit of ``d50``.

        Parameters
        ----------
        d50 : float
            Mass-median diameter ``d50`` (> 0), in the length unit of the radii.
        sorting : float
            Standard deviation of phi of the mass distribution before truncation, >= 0.
            Folk & Ward's graphic sorting of the truncated law is smaller (0.9125 of it at
            ``truncation=2``, 0.996 untruncated): :func:`porepack.psd.describe` gives it.
        truncation : float, keyword-only
            Half-width of the support in units of the sorting (``+-2`` by default).
        weight_exponent : int, keyword-only
            2 (disks, the default) or 3 (spheres).

        Examples
        --------
        >>> from porepack.psd import WeightedLognormalPSD
        >>> psd = WeightedLognormalPSD.from_phi(0.25, 1.0, weight_exponent=3)
        >>> round(2 * psd.mass_ppf(0.5), 12), round(psd.phi_sorting, 12)
        (0.25, 1.0)
        >>> round(psd.rmax / psd.rmin, 12)  # 2**(2 * 2 * sorting)
        16.0
        """
        median = real_parameter("d50", d50)
        spread = real_parameter("sorting", sorting)
        if not median > 0.0:
            raise InputError(
                f"d50 must be > 0 (got d50={fmt(median)}); pass the mass-median diameter"
            )
        if spread < 0.0:
            raise InputError(
                f"sorting must be >= 0 (got sorting={fmt(spread)}); pass the phi sorting (0 "
                "gives equal grains)"
            )
        s_ln = spread * math.log(2.0)
        check_weight_exponent(weight_exponent)
        mu = 0.5 * median * math.exp(0.5 * s_ln * s_ln)
        if not math.isfinite(mu):
            raise InputError(
                f"the mean radius of d50={fmt(median)} and sorting={fmt(spread)} overflows; "
                "pass a smaller d50 or sorting"
            )
        sigma = mu * math.sqrt(math.expm1(s_ln * s_ln))
        return cls(mu, sigma, weight_exponent=weight_exponent, truncation=truncation)

    def to_dict(self) -> dict[str, Any]:
        """The record: ``law``, ``mu``, ``sigma``, ``weight_exponent`` and, when it is not
        2, ``truncation``."""
        record = super().to_dict()
        if self.truncation != HALF_WIDTH:
            record["truncation"] = self.truncation
        return record

    # -- parameters in log space ----------------------------------------------------------

    @property
    def s_ln(self) -> float:
        """Standard deviation of ``log r``: ``sqrt(log(1 + (sigma/mu)**2))``."""
        c = self.sigma / self.mu
        return math.sqrt(math.log1p(c * c))  # c * c: inf rather than OverflowError

    @property
    def m(self) -> float:
        """Mean of ``log r`` of the underlying area distribution: ``log(mu) - s_ln**2/2``."""
        return math.log(self.mu) - 0.5 * self.s_ln**2

    @property
    def phi_sorting(self) -> float:
        """Standard deviation of Krumbein phi of the mass before truncation, ``s_ln / ln 2``."""
        return self.s_ln / math.log(2.0)

    @cached_property
    def _log_law(self) -> tuple[float, float, float, float, float, float]:
        """``(m', s_ln, za, zb, Q(za), Q(za) - Q(zb))`` of the number law in log space.

        ``log r = m' + s_ln z`` with ``z`` standard normal truncated to ``[za, zb]``;
        ``Q(z) = 1 - Phi(z)`` (the upper tail keeps full precision where ``za > 0``).
        """
        from scipy import special  # deferred: keeps `import porepack` light

        s_ln, k = self.s_ln, self.weight_exponent
        za, zb = k * s_ln - self.truncation, k * s_ln + self.truncation
        qa, qb = float(special.ndtr(-za)), float(special.ndtr(-zb))
        return self.m - k * s_ln * s_ln, s_ln, za, zb, qa, qa - qb

    # -- description ----------------------------------------------------------------------

    @property
    def rmin(self) -> float:
        """Smallest radius, ``exp(m - T s_ln)`` (``mu`` when ``sigma = 0``)."""
        if self.sigma == 0.0:
            return self.mu
        return math.exp(self.m - self.truncation * self.s_ln)

    @property
    def rmax(self) -> float:
        """Largest radius, ``exp(m + T s_ln)`` (``mu`` when ``sigma = 0``)."""
        if self.sigma == 0.0:
            return self.mu
        return math.exp(self.m + self.truncation * self.s_ln)

    # -- MeanSigmaLaw hooks ----------------------------------------------------------------

    def _density(self, r: FloatArray) -> FloatArray:
        m1, s_ln, _, _, _, mass = self._log_law
        z = (np.log(r) - m1) / s_ln
        return phi(z) / (s_ln * r * mass)

    def _cdf_inside(self, r: FloatArray) -> FloatArray:
        from scipy import special  # deferred: keeps `import porepack` light

        m1, s_ln, za, zb, qa, mass = self._log_law
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.clip((np.log(np.maximum(r, self.rmin)) - m1) / s_ln, za, zb)
        return np.asarray((qa - special.ndtr(-z)) / mass, dtype=np.float64)

    def _quantile(self, u: FloatArray) -> FloatArray:
        """Closed form: ``exp(m' - s_ln ndtri(Q(za) - u (Q(za) - Q(zb))))``."""
        from scipy import special

        m1, s_ln, za, zb, qa, mass = self._log_law
        z = -special.ndtri(qa - u * mass)
        np.clip(z, za, zb, out=z)
        return libm_map(math.exp, m1 + s_ln * z)

    def _mass_ppf(self, q: float, power: int) -> float:
        """Closed form: the mass ``r**power`` times the number law is again a lognormal.

        ``log r ~ N(m + (power - k) s_ln**2, s_ln)`` on the same interval; for ``power = k``
        it is the underlying sieve law, ``log r = m + s_ln z`` with ``z`` the standard
        normal truncated to ``[-T, T]``.
        """
        from scipy import special

        s_ln, t = self.s_ln, self.truncation
        shift = (power - self.weight_exponent) * s_ln
        za, zb = -t - shift, t - shift
        qa, qb = float(special.ndtr(-za)), float(special.ndtr(-zb))
        z = min(max(-float(special.ndtri(qa - q * (qa - qb))), za), zb)
        return math.exp(self.m + s_ln * (shift + z))

    # -- moments --------------------------------------------------------------------------

    def _raw_moment(self, k: int) -> float:
        """``E[r**k]`` of the number law, closed form."""
        from scipy import special

        m1, s_ln, za, zb, _, mass = self._log_law
        tail = float(special.ndtr(-(za - k * s_ln)) - special.ndtr(-(zb - k * s_ln)))
        return math.exp(k * m1 + 0.5 * (k * s_ln) ** 2) * tail / mass

    def _mean(self) -> float:
        return self._raw_moment(1)

    @cached_property
    def _variance(self) -> float:
        from scipy import integrate

        m1, s_ln, za, zb, _, mass = self._log_law
        centre = self.mean()

        def spread(z: float) -> float:
            d = math.exp(m1 + s_ln * z) - centre
            return d * d * math.exp(-0.5 * z * z)

        total = integrate.quad(spread, za, zb, **QUAD_OPTS)[0]
        return float(total * INV_SQRT_2PI / mass)

    def _var(self) -> float:
        return self._variance
