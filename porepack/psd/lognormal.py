"""The weighted-corrected lognormal law (``"lognormal"``), common for sediments.

Its inverse CDF is closed form (a lognormal times a power of ``r`` is a lognormal), so it
needs no numerical inversion.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from functools import cached_property
from typing import ClassVar

import numpy as np

from porepack.errors import InputError
from porepack.psd.base import (
    HALF_WIDTH,
    INV_SQRT_2PI,
    QUAD_OPTS,
    FloatArray,
    MeanSigmaLaw,
    fmt,
    libm_map,
    phi,
)

__all__ = ["WeightedLognormalPSD"]

_LOG_FLOAT_MAX = math.log(sys.float_info.max)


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

    Parameters
    ----------
    mu : float
        Mean radius of the underlying (area-weighted) lognormal, > 0.
    sigma : float
        Its standard deviation, >= 0. ``sigma = 0`` makes every radius equal to ``mu``.
    weight_exponent : int, keyword-only
        ``k`` of the weight ``1/r**k``: 2 (disks, the default) or 3 (spheres).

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

    _law: ClassVar[str] = "lognormal"

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.m + HALF_WIDTH * self.s_ln < _LOG_FLOAT_MAX:
            raise InputError(
                f"the largest radius exp(m + 2 s_ln) must be finite (got mu={fmt(self.mu)}, "
                f"sigma={fmt(self.sigma)}); pass a smaller sigma/mu"
            )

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

    @cached_property
    def _log_law(self) -> tuple[float, float, float, float, float, float]:
        """``(m', s_ln, za, zb, Q(za), Q(za) - Q(zb))`` of the number law in log space.

        ``log r = m' + s_ln z`` with ``z`` standard normal truncated to ``[za, zb]``;
        ``Q(z) = 1 - Phi(z)`` (the upper tail keeps full precision where ``za > 0``).
        """
        from scipy import special  # deferred: keeps `import porepack` light

        s_ln, k = self.s_ln, self.weight_exponent
        za, zb = k * s_ln - HALF_WIDTH, k * s_ln + HALF_WIDTH
        qa, qb = float(special.ndtr(-za)), float(special.ndtr(-zb))
        return self.m - k * s_ln * s_ln, s_ln, za, zb, qa, qa - qb

    # -- description ----------------------------------------------------------------------

    @property
    def rmin(self) -> float:
        """Smallest radius, ``exp(m - 2 s_ln)`` (``mu`` when ``sigma = 0``)."""
        if self.sigma == 0.0:
            return self.mu
        return math.exp(self.m - HALF_WIDTH * self.s_ln)

    @property
    def rmax(self) -> float:
        """Largest radius, ``exp(m + 2 s_ln)`` (``mu`` when ``sigma = 0``)."""
        if self.sigma == 0.0:
            return self.mu
        return math.exp(self.m + HALF_WIDTH * self.s_ln)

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
