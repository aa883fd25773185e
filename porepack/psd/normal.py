"""The normal laws on ``[mu - 2 sigma, mu + 2 sigma]``: weighted-corrected and truncated.

``"weighted-normal"`` (:class:`WeightedNormalPSD`, the default law)
    The weighted-corrected normal density of the method note,
    ``P^(r) = (N(r; mu, sigma) / r**k) / Z``, where ``Z`` is the integral of
    ``N(t; mu, sigma) / t**k`` over the support and ``k`` the weight exponent (2 for disks).
    The factor ``1/r**k`` turns the mass-weighted (sieve) normal distribution into a
    number distribution of grains.
``"truncated-normal"`` (:class:`TruncatedNormalPSD`)
    The plain normal density truncated to the same support, for comparison.

Constraints, checked when a PSD is built: ``mu > 0``, ``sigma >= 0``, ``mu - 2*sigma > 0``
(the weighted law's weight diverges at ``r = 0``; the truncated law obeys the same rule
for consistency), both finite. A violation raises :class:`porepack.errors.InputError`.
``sigma = 0`` is exact: every radius equals ``mu``.

Sampling
--------
The truncated normal inverts in closed form with :func:`scipy.special.ndtri`. The weighted
normal's CDF has no closed form; its inverse is scipy's polynomial interpolation of the
inverse CDF (:class:`scipy.stats.sampling.NumericalInversePolynomial`, PINV) built on the
exact density at u-resolution :data:`~porepack.psd.base.PINV_U_RESOLUTION` (1e-14). PINV
works in ``y = log(r / mu)``, where the ``1/r**k`` weight is a smooth exponential, so it
stays accurate however close the smallest radius is to 0. In that variable the density
depends on ``sigma / mu`` and ``k`` only, so one generator serves every PSD with the same
ratio (an LRU cache of :data:`GENERATOR_CACHE_SIZE` generators, built at first use:
about 1.3 ms each, plus about 0.4 s to import :mod:`scipy.stats` once per process).
Measured round trip ``max |cdf(ppf(u)) - u|``: about 1e-14 for ``sigma/mu`` from 1e-3 to
0.45; towards ``sigma/mu = 1/2`` it grows (5e-13 at 0.4999, 3e-7 at 0.4999999999), and
for tiny ``sigma/mu`` it is limited by the float spacing of ``r``, about
``1e-16 mu / sigma``.

``pdf`` and ``cdf`` are accurate to rounding: the weighted CDF is a cumulative composite
10-point Gauss-Legendre integral over an adaptively refined partition of the support;
``mean`` and ``var`` are the moments of the density itself, by :func:`scipy.integrate.quad`.

Examples
--------
>>> import numpy as np
>>> from porepack.psd import make_psd
>>> psd = make_psd("weighted-normal", 20.0, 4.0)
>>> psd.rmin, psd.rmax
(12.0, 28.0)
>>> round(psd.mean(), 6)
18.688463
>>> r = psd.sample(np.random.default_rng(1), 4)
>>> bool(np.all((psd.rmin <= r) & (r <= psd.rmax)))
True
"""

from __future__ import annotations

import abc
import dataclasses
import functools
import math
from collections.abc import Callable
from functools import cached_property
from typing import TYPE_CHECKING, ClassVar, Final

import numpy as np

from porepack.errors import InputError
from porepack.psd.base import (
    HALF_WIDTH,
    INV_SQRT_2PI,
    PINV_U_RESOLUTION,
    QUAD_OPTS,
    FloatArray,
    MeanSigmaLaw,
    fmt,
    libm_map,
    phi,
)

if TYPE_CHECKING:
    from scipy.stats.sampling import NumericalInversePolynomial

__all__ = [
    "GENERATOR_CACHE_SIZE",
    "PINV_ORDER",
    "TruncatedNormalPSD",
    "WeightedNormalPSD",
    "pinv_generator",
]

#: Number of PINV generators kept (one per sigma/mu ratio and weight exponent).
GENERATOR_CACHE_SIZE: Final[int] = 1024
#: Order of PINV's interpolating polynomials: 8 needs about half the density evaluations
#: of scipy's default 5 at u-resolution 1e-14 (measured on the paper's 176 ratios).
PINV_ORDER: Final[int] = 8
#: Mass of the standard normal on [-2, 2], erf(sqrt(2)), and its CDF at -2.
_TRUNC_MASS: Final[float] = math.erf(HALF_WIDTH / math.sqrt(2.0))
_TRUNC_CDF_LO: Final[float] = 0.5 * math.erfc(HALF_WIDTH / math.sqrt(2.0))
#: 10-point Gauss-Legendre rule on [-1, 1].
_GL_X, _GL_W = np.polynomial.legendre.leggauss(10)
#: A CDF cell is bisected while its two halves disagree with it by more than this share
#: of the total mass, and while it is wider than _CELL_MIN_WIDTH (in units of sigma).
_CELL_TOL: Final[float] = 1e-14
_CELL_MIN_WIDTH: Final[float] = 1e-12
#: Points per chunk when evaluating the weighted CDF (bounds temporary memory).
_CHUNK: Final[int] = 1 << 16


def _gauss_legendre(
    f: Callable[[FloatArray], FloatArray], a: FloatArray, b: FloatArray
) -> FloatArray:
    """Integrals of ``f`` over the intervals ``[a[i], b[i]]`` by 10-point Gauss-Legendre."""
    half = 0.5 * (b - a)
    mid = 0.5 * (a + b)
    values = f(mid[:, None] + half[:, None] * _GL_X)
    return np.asarray(half * (values @ _GL_W), dtype=np.float64)


@dataclasses.dataclass(frozen=True)
class _CdfCells:
    """A partition ``z`` of [-2, 2] with the normalised CDF ``c`` at its nodes."""

    z: FloatArray
    c: FloatArray
    mass: float


@dataclasses.dataclass(frozen=True)
class _NormalFamilyPSD(MeanSigmaLaw):
    """Shared machinery of the normal laws on [mu - 2 sigma, mu + 2 sigma].

    Subclasses provide, in the standard variable ``z = (r - mu) / sigma`` and for
    ``sigma > 0``: ``_pdf_z`` (normalised density), ``_cdf_z``, ``_quantile`` (the
    inverse CDF, in radii) and ``_z_moments``.
    """

    def _check(self, mu: float, sigma: float) -> None:
        smallest = mu - HALF_WIDTH * sigma
        if smallest <= 0.0:
            raise InputError(
                f"sigma must satisfy mu - 2*sigma > 0 (got mu={fmt(mu)}, sigma={fmt(sigma)}, "
                f"so the smallest radius is {fmt(smallest)}); choose sigma < mu/2"
            )
        if not math.isfinite(mu + HALF_WIDTH * sigma):
            raise InputError(
                f"mu + 2*sigma must be finite (got mu={fmt(mu)}, sigma={fmt(sigma)}); "
                "pass smaller values"
            )

    # -- hooks --------------------------------------------------------------------------

    @abc.abstractmethod
    def _pdf_z(self, z: FloatArray) -> FloatArray:
        """Normalised density in ``z``."""

    @abc.abstractmethod
    def _cdf_z(self, z: FloatArray) -> FloatArray:
        """CDF in ``z``, for ``z`` in [-2, 2]."""

    @abc.abstractmethod
    def _z_moments(self) -> tuple[float, float]:
        """Mean and variance of ``z``."""

    # -- description --------------------------------------------------------------------

    @property
    def rmin(self) -> float:
        """Smallest radius, ``mu - 2*sigma`` (``mu`` when ``sigma = 0``)."""
        return self.mu - HALF_WIDTH * self.sigma

    @property
    def rmax(self) -> float:
        """Largest radius, ``mu + 2*sigma`` (``mu`` when ``sigma = 0``)."""
        return self.mu + HALF_WIDTH * self.sigma

    # -- MeanSigmaLaw hooks -------------------------------------------------------------

    def _density(self, r: FloatArray) -> FloatArray:
        return self._pdf_z((r - self.mu) / self.sigma) / self.sigma

    def _cdf_inside(self, r: FloatArray) -> FloatArray:
        return self._cdf_z(np.clip((r - self.mu) / self.sigma, -HALF_WIDTH, HALF_WIDTH))

    def _mean(self) -> float:
        return self.mu + self.sigma * self._z_moments()[0]

    def _var(self) -> float:
        return self.sigma * self.sigma * self._z_moments()[1]


class _LogRadiusDensity:
    """The weighted normal's unnormalised density in ``y = log(r / mu)``, for PINV.

    ``r = mu (1 + c z)`` with ``c = sigma / mu``, so ``z = expm1(y) / c`` and the density
    ``exp(-z**2 / 2) / r**k`` times ``dr/dy = r`` is ``exp(-z**2 / 2 - (k - 1) y)`` up to
    a constant.
    """

    def __init__(self, ratio: float, exponent: int) -> None:
        self.ratio = ratio
        self.power = exponent - 1

    def pdf(self, y: float) -> float:
        z = math.expm1(y) / self.ratio
        return math.exp(-0.5 * z * z - self.power * y)


@functools.lru_cache(maxsize=GENERATOR_CACHE_SIZE)
def pinv_generator(ratio: float, exponent: int) -> NumericalInversePolynomial:
    """The PINV generator of ``y = log(r / mu)`` for ``sigma / mu = ratio`` and ``k``.

    Cached: the density in ``y`` depends on the ratio and the exponent only.

    Raises
    ------
    porepack.errors.InputError
        If scipy cannot reach the u-resolution for this ratio.
    """
    from scipy.stats.sampling import (
        NumericalInversePolynomial,
        UNURANError,  # type: ignore[attr-defined]
    )

    domain = (math.log1p(-HALF_WIDTH * ratio), math.log1p(HALF_WIDTH * ratio))
    try:
        return NumericalInversePolynomial(
            _LogRadiusDensity(ratio, exponent),
            domain=domain,
            center=0.0,
            order=PINV_ORDER,
            u_resolution=PINV_U_RESOLUTION,
        )
    except UNURANError as exc:  # pragma: no cover - not seen for 0 < ratio < 1/2
        raise InputError(
            f"cannot invert the weighted normal with sigma/mu = {fmt(ratio)} to "
            f"u-resolution {PINV_U_RESOLUTION:g} ({exc}); choose another sigma/mu"
        ) from None


@dataclasses.dataclass(frozen=True)
class WeightedNormalPSD(_NormalFamilyPSD):
    """The weighted-corrected normal PSD of the method note (law ``"weighted-normal"``).

    Density ``N(r; mu, sigma) / r**k`` normalised over ``[mu - 2 sigma, mu + 2 sigma]``:
    the number distribution of grains whose mass-weighted (sieve) distribution is normal,
    ``k = weight_exponent`` (2 for disks, 3 for spheres). Its mean lies below ``mu``.

    Parameters
    ----------
    mu : float
        Mean of the underlying normal, > 0.
    sigma : float
        Standard deviation of the underlying normal, with ``0 <= sigma < mu/2``.
        ``sigma = 0`` makes every radius equal to ``mu``.
    weight_exponent : int, keyword-only
        ``k`` of the weight ``1/r**k``: 2 (disks, the default) or 3 (spheres).

    Raises
    ------
    porepack.errors.InputError
        If a parameter is not a finite real number or violates a constraint.

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.psd import WeightedNormalPSD
    >>> psd = WeightedNormalPSD(mu=20, sigma=4)
    >>> psd
    WeightedNormalPSD(mu=20.0, sigma=4.0, weight_exponent=2)
    >>> psd.mean() < psd.mu
    True
    >>> WeightedNormalPSD(20, 4, weight_exponent=3).mean() < psd.mean()
    True
    >>> psd.ppf(0.0), psd.pdf(10.0)
    (12.0, 0.0)
    >>> WeightedNormalPSD(20, 2).pdf([16.0, 20.0]).round(6)
    array([0.043158, 0.204093])
    >>> r = psd.ppf(np.array([0.1, 0.5, 0.9]))
    >>> np.allclose(psd.cdf(r), [0.1, 0.5, 0.9], rtol=0, atol=1e-14)
    True
    >>> WeightedNormalPSD(20, 0).sample(np.random.default_rng(7), 3)
    array([20., 20., 20.])
    """

    _law: ClassVar[str] = "weighted-normal"

    @property
    def _ratio(self) -> float:
        return self.sigma / self.mu

    def _weight(self, z: FloatArray) -> FloatArray:
        """Unnormalised density in z: ``exp(-z**2/2) / (1 + c z)**k`` with ``c = sigma/mu``."""
        return np.exp(-0.5 * z * z) / (1.0 + self._ratio * z) ** self.weight_exponent

    @cached_property
    def _quad_moments(self) -> tuple[float, float, float]:
        """``(mass, mean_z, var_z)`` of the weight on [-2, 2] by adaptive quadrature.

        The integrals are taken in ``y = log(1 + c z) = log(r / mu)``, where the weight's
        ``1/r**k`` becomes a smooth exponential, so that they stay accurate however close
        the smallest radius is to 0.
        """
        from scipy import integrate  # deferred: keeps `import porepack` light

        c, k = self._ratio, self.weight_exponent
        lo, hi = math.log1p(-HALF_WIDTH * c), math.log1p(HALF_WIDTH * c)

        def weight(y: float) -> float:  # weight(z) dz/dy
            z = math.expm1(y) / c
            return math.exp(-0.5 * z * z - (k - 1) * y) / c

        def shift(y: float) -> float:
            # z (weight(z) - exp(-z**2/2)) dz/dy with the sign flipped: the symmetric part
            # integrates to 0, and this is one-signed, so there is no cancellation.
            z = math.expm1(y) / c
            return z * -math.expm1(-k * y) * math.exp(-0.5 * z * z + y) / c

        def over_support(f: Callable[[float], float]) -> float:
            return float(integrate.quad(f, lo, hi, **QUAD_OPTS)[0])

        mass = over_support(weight)
        mean_z = -over_support(shift) / mass

        def spread(y: float) -> float:
            z = math.expm1(y) / c
            return (z - mean_z) ** 2 * weight(y)

        var_z = over_support(spread) / mass
        return mass, mean_z, var_z

    def _z_moments(self) -> tuple[float, float]:
        _, mean_z, var_z = self._quad_moments
        return mean_z, var_z

    def _pdf_z(self, z: FloatArray) -> FloatArray:
        return self._weight(z) / self._cdf_cells.mass

    @cached_property
    def _cdf_cells(self) -> _CdfCells:
        """Adaptive partition of [-2, 2] on which 10-point Gauss-Legendre is exact."""
        z = np.linspace(-HALF_WIDTH, HALF_WIDTH, 17)
        while True:
            a, b = z[:-1], z[1:]
            m = 0.5 * (a + b)
            whole = _gauss_legendre(self._weight, a, b)
            halves = _gauss_legendre(self._weight, a, m) + _gauss_legendre(self._weight, m, b)
            mass = float(halves.sum())
            bad = (np.abs(halves - whole) > _CELL_TOL * mass) & (b - a > _CELL_MIN_WIDTH)
            if not bad.any():
                break
            z = np.sort(np.concatenate((z, m[bad])))
        c = np.concatenate(([0.0], np.cumsum(halves))) / mass
        c[-1] = 1.0
        return _CdfCells(z=z, c=c, mass=mass)

    def _cdf_z(self, z: FloatArray) -> FloatArray:
        cells = self._cdf_cells
        out = np.empty(z.shape)
        for start in range(0, z.size, _CHUNK):
            part = z[start : start + _CHUNK]
            k = np.searchsorted(cells.z, part, side="right") - 1
            np.clip(k, 0, cells.z.size - 2, out=k)
            left = cells.z[k]
            partial = _gauss_legendre(self._weight, left, part)
            out[start : start + _CHUNK] = cells.c[k] + partial / cells.mass
        return out

    def _quantile(self, u: FloatArray) -> FloatArray:
        y = pinv_generator(self._ratio, self.weight_exponent).ppf(u)
        return self.mu * libm_map(math.exp, y)

    def _mass_ppf(self, q: float, power: int) -> float:
        """The underlying sieve law, the truncated normal, in closed form when ``dim = k``."""
        if power != self.weight_exponent:
            return super()._mass_ppf(q, power)
        return float(TruncatedNormalPSD(self.mu, self.sigma).ppf(q))


@dataclasses.dataclass(frozen=True)
class TruncatedNormalPSD(_NormalFamilyPSD):
    """The normal distribution truncated to ``[mu - 2 sigma, mu + 2 sigma]``.

    Law ``"truncated-normal"``: the plain (unweighted) normal, for comparison with
    :class:`WeightedNormalPSD`. Its mean is exactly ``mu``. It is a number distribution
    as it stands: ``weight_exponent`` is recorded (the dimension of the grains) but does
    not change the density.

    Parameters
    ----------
    mu : float
        Mean, > 0.
    sigma : float
        Standard deviation of the untruncated normal, with ``0 <= sigma < mu/2`` (the
        same constraint as the weighted law, for consistency).
    weight_exponent : int, keyword-only
        2 (disks, the default) or 3 (spheres).

    Raises
    ------
    porepack.errors.InputError
        If a parameter is not a finite real number or violates a constraint.

    Examples
    --------
    >>> from porepack.psd import TruncatedNormalPSD
    >>> psd = TruncatedNormalPSD(mu=20, sigma=4)
    >>> psd.mean(), round(psd.var(), 4)
    (20.0, 12.3799)
    >>> psd.cdf(psd.rmin), psd.cdf(20.0), psd.cdf(psd.rmax)
    (0.0, 0.5, 1.0)
    >>> TruncatedNormalPSD(25, 2).to_dict()
    {'law': 'truncated-normal', 'mu': 25.0, 'sigma': 2.0, 'weight_exponent': 2}
    """

    _law: ClassVar[str] = "truncated-normal"

    def _pdf_z(self, z: FloatArray) -> FloatArray:
        return phi(z) / _TRUNC_MASS

    def _cdf_z(self, z: FloatArray) -> FloatArray:
        from scipy import special  # deferred: keeps `import porepack` light

        return np.asarray((special.ndtr(z) - _TRUNC_CDF_LO) / _TRUNC_MASS, dtype=np.float64)

    def _quantile(self, u: FloatArray) -> FloatArray:
        """Closed form ``z = ndtri(Phi(-2) + u m)``, from the nearer tail for precision."""
        from scipy import special

        upper = u > 0.5
        q = np.where(upper, 1.0 - u, u)  # exact for u >= 0.5
        # Each half maps to its own sign, so rounding near u = 1/2 cannot break monotonicity.
        z = np.minimum(special.ndtri(_TRUNC_CDF_LO + q * _TRUNC_MASS), 0.0)
        z = np.where(upper, -z, z)
        np.clip(z, -HALF_WIDTH, HALF_WIDTH, out=z)
        return np.asarray(self.mu + self.sigma * z, dtype=np.float64)

    def _z_moments(self) -> tuple[float, float]:
        edge = HALF_WIDTH * INV_SQRT_2PI * math.exp(-0.5 * HALF_WIDTH**2)
        return 0.0, 1.0 - 2.0 * edge / _TRUNC_MASS
