"""The `PSD` protocol and what every law shares: input checks and two base classes.

:class:`LawBase` is the public face of a law (checked ``pdf``, ``cdf``, ``ppf``, ``sample``
and the record); :class:`MeanSigmaLaw` adds the ``mu``, ``sigma`` parameters of the normal
and lognormal laws and their point mass at ``sigma = 0``. A law keeps only its formulas.

A PSD is a distribution of grain radii with bounded support, sampled by inverse transform:
``r = ppf(u)`` with ``u`` uniform on ``[0, 1)``. ``ppf`` is deterministic elementwise (an
output depends only on its own ``u``), which is what makes particle ``i`` of a stream
depend only on ``(seed, PSD, domain, i)``.

Every PSD carries its *weight exponent* ``k``: a sieve analysis weighs grains by mass, so
the number distribution of grains is the mass distribution times ``1/r**k``, with ``k`` the
dimension of the grains (2 for disks, 3 for spheres; :data:`WEIGHT_EXPONENTS`).

:data:`SAMPLER` names how the laws turn uniforms into radii; streams record it, since
another sampler gives other radii from the same uniforms.
"""

from __future__ import annotations

import abc
import dataclasses
import math
import numbers
from collections.abc import Callable
from typing import Any, ClassVar, Final, Protocol, overload, runtime_checkable

import numpy as np
import numpy.typing as npt

from porepack.errors import InputError

__all__ = [
    "DEFAULT_WEIGHT_EXPONENT",
    "PINV_U_RESOLUTION",
    "PSD",
    "SAMPLER",
    "WEIGHT_EXPONENTS",
    "FloatArray",
    "LawBase",
    "MeanSigmaLaw",
    "check_weight_exponent",
    "libm_map",
    "mass_ppf_by_quadrature",
]

FloatArray = npt.NDArray[np.float64]

#: Accepted weight exponents: 2 (disks, areas) and 3 (spheres, volumes).
WEIGHT_EXPONENTS: Final[tuple[int, ...]] = (2, 3)
#: The weight exponent of disks, porepack's grains today.
DEFAULT_WEIGHT_EXPONENT: Final[int] = 2
#: Largest ``|cdf(ppf(u)) - u|`` allowed to the numerical inversion (PINV) of a law.
PINV_U_RESOLUTION: Final[float] = 1e-14
#: Tag of the sampling method: closed-form inverse CDFs where they exist (truncated
#: normal, lognormal, sieve) and scipy's PINV at :data:`PINV_U_RESOLUTION` for the
#: weighted normal. A change of sampler changes every stream, so streams record it.
SAMPLER: Final[str] = "pinv-1e-14"
#: Half-width of the normal laws' support in units of sigma: ``mu +- 2 sigma``.
HALF_WIDTH: Final[float] = 2.0
INV_SQRT_2PI: Final[float] = 1.0 / math.sqrt(2.0 * math.pi)
#: Options of scipy.integrate.quad for the moments.
QUAD_OPTS: Final[dict[str, Any]] = {"epsabs": 0.0, "epsrel": 1e-12, "limit": 200}


def libm_map(func: Callable[[float], float], values: npt.ArrayLike) -> FloatArray:
    """``func`` (a function of :mod:`math`) applied to each of ``values``.

    numpy's transcendental ufuncs pick SIMD routines by CPU (AVX-512 machines run other
    code than AVX2 ones, an ulp apart on some inputs), so a stream drawn through them would
    depend on the machine. Sampling maps :mod:`math` instead, which calls the C library's
    routines, the same on every x86-64 machine with the same C library.

    Examples
    --------
    >>> import math
    >>> libm_map(math.exp, [0.0, 1.0]).tolist() == [1.0, math.e]
    True
    """
    array = np.asarray(values, dtype=np.float64)
    flat = np.fromiter(map(func, array.ravel().tolist()), dtype=np.float64, count=array.size)
    return flat.reshape(array.shape)


@runtime_checkable
class PSD(Protocol):
    """A particle size distribution of disk radii with bounded support.

    Implemented by :class:`~porepack.psd.WeightedNormalPSD`,
    :class:`~porepack.psd.TruncatedNormalPSD`, :class:`~porepack.psd.WeightedLognormalPSD`
    and :class:`~porepack.psd.SievePSD`; build one of the first three by name with
    :func:`~porepack.psd.make_psd`. ``pdf``, ``cdf`` and ``ppf`` take a scalar
    (and return a Python float) or an array (and return a float64 array of the same shape).

    Examples
    --------
    >>> from porepack.psd import PSD, TruncatedNormalPSD
    >>> isinstance(TruncatedNormalPSD(30.0, 3.0), PSD)
    True
    """

    @property
    def weight_exponent(self) -> int:
        """Exponent ``k`` of the weight ``1/r**k`` from sieve (mass) to number distribution.

        ``k`` is the dimension of the grains: 2 for disks, 3 for spheres.
        """
        ...

    @property
    def law(self) -> str:
        """Name of the law, as accepted by :func:`~porepack.psd.make_psd`."""
        ...

    @property
    def mu(self) -> float:
        """Mean radius of the underlying sieve (area-weighted) distribution."""
        ...

    @property
    def sigma(self) -> float:
        """Standard deviation of the radius in the underlying sieve distribution."""
        ...

    @property
    def rmin(self) -> float:
        """Smallest radius (``mu - 2*sigma`` for the normal laws)."""
        ...

    @property
    def rmax(self) -> float:
        """Largest radius (``mu + 2*sigma`` for the normal laws)."""
        ...

    @overload
    def pdf(self, r: float) -> float: ...
    @overload
    def pdf(self, r: npt.NDArray[Any]) -> FloatArray: ...
    @overload
    def pdf(self, r: npt.ArrayLike) -> float | FloatArray: ...
    def pdf(self, r: npt.ArrayLike) -> float | FloatArray:
        """Probability density of the radius."""
        ...

    @overload
    def cdf(self, r: float) -> float: ...
    @overload
    def cdf(self, r: npt.NDArray[Any]) -> FloatArray: ...
    @overload
    def cdf(self, r: npt.ArrayLike) -> float | FloatArray: ...
    def cdf(self, r: npt.ArrayLike) -> float | FloatArray:
        """Cumulative distribution function of the radius."""
        ...

    @overload
    def ppf(self, u: float) -> float: ...
    @overload
    def ppf(self, u: npt.NDArray[Any]) -> FloatArray: ...
    @overload
    def ppf(self, u: npt.ArrayLike) -> float | FloatArray: ...
    def ppf(self, u: npt.ArrayLike) -> float | FloatArray:
        """Inverse CDF: the radius below which a fraction ``u`` of the disks lie."""
        ...

    def mean(self) -> float:
        """Mean radius of the distribution."""
        ...

    def var(self) -> float:
        """Variance of the radius."""
        ...

    def sample(self, rng: np.random.Generator, size: int) -> FloatArray:
        """Draw ``size`` radii, ``ppf(rng.random(size))``."""
        ...

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable record: ``law``, ``mu``, ``sigma``, ``weight_exponent`` and more."""
        ...


# --------------------------------------------------------------------------- helpers


def check_weight_exponent(value: object) -> int:
    """Return ``value`` as a weight exponent (an int of :data:`WEIGHT_EXPONENTS`).

    Raises
    ------
    porepack.errors.InputError
        If ``value`` is not one of the accepted exponents.

    Examples
    --------
    >>> check_weight_exponent(3)
    3
    """
    if (
        isinstance(value, bool | np.bool_)
        or not isinstance(value, numbers.Integral)
        or int(value) not in WEIGHT_EXPONENTS
    ):
        raise InputError(
            f"weight_exponent must be 2 (disks) or 3 (spheres) (got {value!r}); it is the "
            "dimension of the grains"
        )
    return int(value)


def fmt(x: float) -> str:
    """Format a number for a message: ``20`` rather than ``20.0``, full precision else."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def real_parameter(name: str, value: object) -> float:
    """Return ``value`` as a finite Python float or raise :class:`InputError`."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise InputError(
            f"{name} must be a real number (got {type(value).__name__} {value!r}); "
            f"pass a float such as {name}=20.0"
        )
    x = float(value)
    if not math.isfinite(x):
        raise InputError(f"{name} must be finite (got {name}={fmt(x)}); pass a finite number")
    return x


def as_float_array(x: npt.ArrayLike, name: str) -> FloatArray:
    """Convert ``x`` to a float64 array, rejecting non-numeric input with InputError."""
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:
        raise InputError(
            f"{name} must be a real number or an array of them; could not convert it ({exc})"
        ) from exc
    if arr.dtype.kind not in "iuf":
        raise InputError(
            f"{name} must be a real number or an array of them (got dtype {arr.dtype}); "
            "pass floats"
        )
    return arr.astype(np.float64, copy=False)


def reject_nan(arr: FloatArray, name: str) -> None:
    """Raise :class:`InputError` if ``arr`` holds a NaN."""
    if np.isnan(arr).any():
        raise InputError(f"{name} must not contain NaN; pass real radii")


def probabilities(u: npt.ArrayLike) -> FloatArray:
    """``u`` as a float array of probabilities in [0, 1], or raise :class:`InputError`."""
    arr = as_float_array(u, "u")
    if arr.size:
        lo, hi = float(arr.min()), float(arr.max())
        if not (lo >= 0.0 and hi <= 1.0):
            got = "NaN" if math.isnan(lo) else f"values in [{fmt(lo)}, {fmt(hi)}]"
            raise InputError(
                f"u must lie in [0, 1] (got {got}); pass uniforms such as rng.random(n)"
            )
    return arr


def result(out: FloatArray, arr: FloatArray) -> float | FloatArray:
    """Return a Python float for a 0-d input and the array otherwise."""
    return float(out) if arr.ndim == 0 else out


def phi(z: FloatArray) -> FloatArray:
    """Standard normal density."""
    return INV_SQRT_2PI * np.exp(-0.5 * z * z)


def mass_fraction(q: object) -> float:
    """``q`` as a fraction in [0, 1] (of the mass), or raise :class:`InputError`."""
    x = real_parameter("q", q)
    if not 0.0 <= x <= 1.0:
        raise InputError(f"q must lie in [0, 1] (got q={fmt(x)}); pass a fraction of the mass")
    return x


def mass_ppf_by_quadrature(psd: PSD, q: float, dim: int) -> float:
    """Radius below which a fraction ``q`` of the mass lies, by quadrature of the density.

    The mass of a grain of radius ``r`` is taken as ``r**dim`` (2: disks, 3: spheres), so
    the mass distribution is ``r**dim pdf(r)``, normalised. Its CDF is integrated by
    :func:`scipy.integrate.quad` (in units of ``rmax``, so that ``r**dim`` cannot overflow)
    and inverted by Brent's method to about 1e-15 of ``rmax``. For laws without a closed
    form; a point mass (``rmin == rmax``) gives ``rmin``.

    Examples
    --------
    >>> from porepack.psd import TruncatedNormalPSD
    >>> psd = TruncatedNormalPSD(20.0, 4.0)
    >>> mass_ppf_by_quadrature(psd, 0.5, 3) > psd.ppf(0.5)  # mass sits in the large grains
    True
    """
    from scipy import integrate, optimize  # deferred: keeps `import porepack` light

    lo, hi = float(psd.rmin), float(psd.rmax)
    if not lo < hi or q <= 0.0:
        return lo
    if q >= 1.0:
        return hi

    def density(r: float) -> float:
        return float((r / hi) ** dim * psd.pdf(r))

    total = float(integrate.quad(density, lo, hi, **QUAD_OPTS)[0])

    def excess(r: float) -> float:
        return float(integrate.quad(density, lo, r, **QUAD_OPTS)[0]) / total - q

    return float(optimize.brentq(excess, lo, hi, xtol=1e-15 * hi, rtol=1e-15))


# --------------------------------------------------------------------------- base classes


class LawBase(abc.ABC):
    """The public face every law shares: checked ``pdf``, ``cdf``, ``ppf``, ``sample``, records.

    A law (a frozen dataclass) gives its name ``_law``, the fields of its record
    ``_record_fields`` (after ``law``), ``rmin`` and ``rmax``, and three hooks on flat
    float64 arrays that are already checked: ``_pdf(r)`` and ``_cdf(r)`` (no NaN) and
    ``_ppf(u)`` (in [0, 1]). ``cdf`` clips the hook's values to [0, 1] and pins them to 0
    at or below ``rmin`` and to 1 at or above ``rmax``.
    """

    _law: ClassVar[str] = ""
    _record_fields: ClassVar[tuple[str, ...]] = ()
    weight_exponent: int

    def __getstate__(self) -> dict[str, Any]:
        # Pickle the dataclass fields only; cached derived values are rebuilt on demand.
        fields = dataclasses.fields(self)  # type: ignore[arg-type]  # every law is a dataclass
        return {f.name: getattr(self, f.name) for f in fields}

    @property
    def law(self) -> str:
        """Name of the law, as recorded by :meth:`to_dict`."""
        return self._law

    @property
    @abc.abstractmethod
    def rmin(self) -> float:
        """Smallest radius."""

    @property
    @abc.abstractmethod
    def rmax(self) -> float:
        """Largest radius."""

    def to_dict(self) -> dict[str, Any]:
        """The JSON-serialisable record: ``law``, then the law's fields (tuples as lists)."""
        record: dict[str, Any] = {"law": self.law}
        for name in self._record_fields:
            value = getattr(self, name)
            record[name] = list(value) if isinstance(value, tuple) else value
        return record

    # -- hooks ----------------------------------------------------------------------------

    @abc.abstractmethod
    def _pdf(self, r: FloatArray) -> FloatArray:
        """Density at the flat radii ``r``."""

    @abc.abstractmethod
    def _cdf(self, r: FloatArray) -> FloatArray:
        """CDF at the flat radii ``r`` (clipped and pinned to the support by :meth:`cdf`)."""

    @abc.abstractmethod
    def _ppf(self, u: FloatArray) -> FloatArray:
        """Inverse CDF at the flat probabilities ``u``."""

    # -- distribution functions -----------------------------------------------------------

    @overload
    def pdf(self, r: float) -> float: ...
    @overload
    def pdf(self, r: npt.NDArray[Any]) -> FloatArray: ...
    @overload
    def pdf(self, r: npt.ArrayLike) -> float | FloatArray: ...
    def pdf(self, r: npt.ArrayLike) -> float | FloatArray:
        """Probability density of the radius; 0 outside ``[rmin, rmax]``. NaN raises."""
        arr = as_float_array(r, "r")
        reject_nan(arr, "r")
        return result(self._pdf(arr.ravel()).reshape(arr.shape), arr)

    @overload
    def cdf(self, r: float) -> float: ...
    @overload
    def cdf(self, r: npt.NDArray[Any]) -> FloatArray: ...
    @overload
    def cdf(self, r: npt.ArrayLike) -> float | FloatArray: ...
    def cdf(self, r: npt.ArrayLike) -> float | FloatArray:
        """Fraction of grains with radius <= ``r``. NaN raises; +-inf are allowed."""
        arr = as_float_array(r, "r")
        reject_nan(arr, "r")
        flat = arr.ravel()
        out = np.clip(self._cdf(flat), 0.0, 1.0)
        out[flat <= self.rmin] = 0.0
        out[flat >= self.rmax] = 1.0
        return result(out.reshape(arr.shape), arr)

    @overload
    def ppf(self, u: float) -> float: ...
    @overload
    def ppf(self, u: npt.NDArray[Any]) -> FloatArray: ...
    @overload
    def ppf(self, u: npt.ArrayLike) -> float | FloatArray: ...
    def ppf(self, u: npt.ArrayLike) -> float | FloatArray:
        """Inverse CDF: the radius below which a fraction ``u`` of the grains lie.

        Deterministic elementwise, monotone non-decreasing in ``u`` and within
        ``[rmin, rmax]``. ``u`` outside [0, 1] (or NaN) raises :class:`InputError`.
        """
        arr = probabilities(u)
        return result(self._ppf(arr.ravel()).reshape(arr.shape), arr)

    def sample(self, rng: np.random.Generator, size: int) -> FloatArray:
        """Draw ``size`` independent radii: exactly ``ppf(rng.random(size))``.

        ``size`` doubles are consumed whatever the law, so the generator advances the same
        way for every PSD.
        """
        if not isinstance(rng, np.random.Generator):
            raise InputError(
                f"rng must be a numpy.random.Generator (got {type(rng).__name__}); "
                "create one with numpy.random.default_rng(seed)"
            )
        if isinstance(size, bool | np.bool_) or not isinstance(size, numbers.Integral):
            raise InputError(
                f"size must be an integer >= 0 (got {type(size).__name__} {size!r}); "
                "pass a count such as size=1000"
            )
        n = int(size)
        if n < 0:
            raise InputError(f"size must be an integer >= 0 (got size={n}); pass a count >= 0")
        out = self.ppf(rng.random(n))
        assert isinstance(out, np.ndarray)
        return out

    # -- mass -----------------------------------------------------------------------------

    def mass_ppf(self, q: float, dim: int | None = None) -> float:
        """Radius below which a fraction ``q`` of the grains' mass lies.

        The mass of a grain of radius ``r`` is ``r**dim`` (times a constant): ``dim`` is 2
        for disks, 3 for spheres, the PSD's ``weight_exponent`` by default, and then the
        mass distribution is the law's underlying sieve distribution. ``2 * mass_ppf(q)``
        is the sieve diameter that a fraction ``q`` of the mass passes.

        Raises
        ------
        porepack.errors.InputError
            If ``q`` is not in [0, 1] or ``dim`` is not 2 or 3.
        """
        fraction = mass_fraction(q)
        power = check_weight_exponent(self.weight_exponent if dim is None else dim)
        if self.rmin == self.rmax or fraction == 0.0:
            return float(self.rmin)
        if fraction == 1.0:
            return float(self.rmax)
        return self._mass_ppf(fraction, power)

    def _mass_ppf(self, q: float, power: int) -> float:
        """``mass_ppf`` for ``0 < q < 1`` and a non-degenerate law: by quadrature here; a
        law with a closed form overrides it."""
        return mass_ppf_by_quadrature(self, q, power)  # type: ignore[arg-type]  # a LawBase is a PSD


@dataclasses.dataclass(frozen=True)
class MeanSigmaLaw(LawBase):
    """A law given by ``mu``, ``sigma`` and the weight exponent; ``sigma = 0`` is a point mass.

    Checks ``mu > 0`` and ``sigma >= 0`` (and whatever :meth:`_check` adds) and handles
    ``sigma = 0`` (every radius is ``mu``) in every function. A subclass gives, for
    ``sigma > 0``: ``_density`` (the density at radii inside the support), ``_cdf_inside``,
    ``_quantile`` (the inverse CDF before it is clipped to the support), ``_mean`` and
    ``_var``.
    """

    mu: float
    sigma: float
    weight_exponent: int = dataclasses.field(default=DEFAULT_WEIGHT_EXPONENT, kw_only=True)
    _record_fields: ClassVar[tuple[str, ...]] = ("mu", "sigma", "weight_exponent")

    def __post_init__(self) -> None:
        m = real_parameter("mu", self.mu)
        s = real_parameter("sigma", self.sigma)
        if m <= 0.0:
            raise InputError(
                f"mu must satisfy mu > 0 (got mu={fmt(m)}); pass a positive mean radius"
            )
        if s < 0.0:
            raise InputError(
                f"sigma must satisfy sigma >= 0 (got sigma={fmt(s)}); pass a non-negative "
                "standard deviation (sigma=0 gives equal radii)"
            )
        self._check(m, s)
        object.__setattr__(self, "mu", m)
        object.__setattr__(self, "sigma", s)
        object.__setattr__(self, "weight_exponent", check_weight_exponent(self.weight_exponent))

    def _check(self, mu: float, sigma: float) -> None:
        """Further constraints of the law on ``mu > 0`` and ``sigma >= 0``, before any other."""

    # -- hooks (sigma > 0) ----------------------------------------------------------------

    @abc.abstractmethod
    def _density(self, r: FloatArray) -> FloatArray:
        """Density at radii ``r`` inside ``[rmin, rmax]``."""

    @abc.abstractmethod
    def _cdf_inside(self, r: FloatArray) -> FloatArray:
        """CDF at radii ``r``; only values strictly inside the support are kept."""

    @abc.abstractmethod
    def _quantile(self, u: FloatArray) -> FloatArray:
        """Inverse CDF in radii, clipped to the support afterwards."""

    @abc.abstractmethod
    def _mean(self) -> float:
        """Mean radius."""

    @abc.abstractmethod
    def _var(self) -> float:
        """Variance of the radius."""

    # -- LawBase hooks --------------------------------------------------------------------

    def _pdf(self, r: FloatArray) -> FloatArray:
        if self.sigma == 0.0:
            return np.where(r == self.mu, np.inf, 0.0)
        out = np.zeros(r.shape)
        inside = (r >= self.rmin) & (r <= self.rmax)
        out[inside] = self._density(r[inside])
        return out

    def _cdf(self, r: FloatArray) -> FloatArray:
        if self.sigma == 0.0:
            return np.where(r >= self.mu, 1.0, 0.0)
        return self._cdf_inside(r)

    def _ppf(self, u: FloatArray) -> FloatArray:
        if self.sigma == 0.0:
            return np.full(u.shape, self.mu)
        out = self._quantile(u)
        np.clip(out, self.rmin, self.rmax, out=out)
        out[u == 0.0] = self.rmin
        out[u == 1.0] = self.rmax
        return out

    # -- moments --------------------------------------------------------------------------

    def mean(self) -> float:
        """Mean radius of the grains (``mu`` when ``sigma = 0``)."""
        return self.mu if self.sigma == 0.0 else self._mean()

    def var(self) -> float:
        """Variance of the radius of the grains (``0.0`` when ``sigma = 0``)."""
        return 0.0 if self.sigma == 0.0 else self._var()
