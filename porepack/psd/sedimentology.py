"""Sedimentology conventions for any PSD: Krumbein phi, graphic statistics, d10 and Cu.

Sizes are grain diameters ``d = 2 r``, in a length unit of :data:`LENGTH_IN_MM`. Krumbein
phi is ``phi = -log2(d / 1 mm)`` (Krumbein 1934), so fine grains have large phi.
``phi_P`` is the phi at which ``P`` percent of the *mass* is coarser; ``dX`` is the
diameter that ``X`` percent of the mass passes (is finer than). The mass of a grain of
radius ``r`` is ``r**dim`` (2: disks, 3: spheres) times the number law the PSD samples,
:meth:`porepack.psd.base.LawBase.mass_ppf`; for ``dim`` equal to the PSD's weight exponent
that is the law's own sieve (mass) distribution, e.g. a sieve table's passing curve.

From the percentiles (Folk & Ward 1957, *J. Sediment. Petrol.* 27, 3-26):

- graphic mean ``M_z = (phi16 + phi50 + phi84) / 3``;
- inclusive graphic sorting ``sigma_I = (phi84 - phi16) / 4 + (phi95 - phi5) / 6.6``;
- inclusive graphic skewness ``Sk_I = (phi16 + phi84 - 2 phi50) / (2 (phi84 - phi16)) +
  (phi5 + phi95 - 2 phi50) / (2 (phi95 - phi5))``;
- graphic kurtosis ``K_G = (phi95 - phi5) / (2.44 (phi75 - phi25))``;

and Trask's sorting coefficient ``So = sqrt(d75 / d25)``, the uniformity coefficient
``Cu = d60 / d10``. For a mass law normal in phi with standard deviation ``s`` the graphic
sorting is ``s (z84 / 2 + z95 / 3.3) = 0.9957 s`` and the kurtosis ``z95 / (2.44 z75) =
0.99945`` (``z`` the standard normal quantiles): the constants 4, 6.6 and 2.44 round them to
1. With the lognormal law's default truncation at ``+-2 s`` they are ``0.9125 s`` and 0.944.

Examples
--------
>>> from porepack.psd import WeightedLognormalPSD
>>> from porepack.psd.sedimentology import describe, krumbein_phi
>>> krumbein_phi(0.25), krumbein_phi(250.0, "um")
(2.0, 2.0)
>>> stats = describe(WeightedLognormalPSD.from_phi(0.25, 0.0), dim=3)
>>> stats["phi50"], stats["sorting"], stats["sorting_class"], stats["cu"]
(2.0, 0.0, 'very well sorted', 1.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Final

from porepack.errors import InputError
from porepack.psd.base import PSD, LawBase, check_weight_exponent, fmt, mass_ppf_by_quadrature

__all__ = [
    "KURTOSIS_CLASSES",
    "LENGTH_IN_MM",
    "PHI_PERCENTILES",
    "SKEWNESS_CLASSES",
    "SORTING_CLASSES",
    "WENTWORTH_CLASSES",
    "describe",
    "diameter_of_phi",
    "folk_ward",
    "krumbein_phi",
    "mass_diameter",
    "phi_percentile",
    "verbal_class",
]

#: One length unit in millimetres (the unit of Krumbein's phi).
LENGTH_IN_MM: Final[dict[str, float]] = {"um": 1e-3, "mm": 1.0, "cm": 10.0, "m": 1000.0}
#: The percentiles ``P`` (percent of the mass coarser) the graphic statistics use.
PHI_PERCENTILES: Final[tuple[int, ...]] = (5, 16, 25, 50, 75, 84, 95)
#: Folk & Ward's verbal classes: ``(upper bound, name)``, the bound excluded.
SORTING_CLASSES: Final[tuple[tuple[float, str], ...]] = (
    (0.35, "very well sorted"),
    (0.50, "well sorted"),
    (0.71, "moderately well sorted"),
    (1.00, "moderately sorted"),
    (2.00, "poorly sorted"),
    (4.00, "very poorly sorted"),
    (math.inf, "extremely poorly sorted"),
)
SKEWNESS_CLASSES: Final[tuple[tuple[float, str], ...]] = (
    (-0.3, "very coarse skewed"),
    (-0.1, "coarse skewed"),
    (0.1, "near symmetrical"),
    (0.3, "fine skewed"),
    (math.inf, "very fine skewed"),
)
KURTOSIS_CLASSES: Final[tuple[tuple[float, str], ...]] = (
    (0.67, "very platykurtic"),
    (0.90, "platykurtic"),
    (1.11, "mesokurtic"),
    (1.50, "leptokurtic"),
    (3.00, "very leptokurtic"),
    (math.inf, "extremely leptokurtic"),
)
#: Wentworth (1922) grades by phi: ``(upper bound, name)``; a phi on a bound belongs to the
#: coarser grade (0.5 mm, phi 1, is coarse sand).
WENTWORTH_CLASSES: Final[tuple[tuple[float, str], ...]] = (
    (-8.0, "boulder"),
    (-6.0, "cobble"),
    (-2.0, "pebble"),
    (-1.0, "granule"),
    (0.0, "very coarse sand"),
    (1.0, "coarse sand"),
    (2.0, "medium sand"),
    (3.0, "fine sand"),
    (4.0, "very fine sand"),
    (8.0, "silt"),
    (math.inf, "clay"),
)
#: Folk & Ward's kurtosis constant.
KURTOSIS_CONSTANT: Final[float] = 2.44


def _unit_log2(unit: str) -> float:
    """``log2`` of one ``unit`` in mm, or raise :class:`InputError` for an unknown unit."""
    if unit not in LENGTH_IN_MM:
        known = ", ".join(map(repr, LENGTH_IN_MM))
        raise InputError(f"unit must be one of {known} (got {unit!r}); give a length unit")
    return math.log2(LENGTH_IN_MM[unit])


def krumbein_phi(diameter: float, unit: str = "mm") -> float:
    """Krumbein phi of a diameter: ``-log2(d / 1 mm)``.

    Parameters
    ----------
    diameter : float
        A grain diameter (> 0) in ``unit``.
    unit : str
        ``"um"``, ``"mm"`` (the default), ``"cm"`` or ``"m"``.

    Examples
    --------
    >>> krumbein_phi(1.0), krumbein_phi(0.0625), krumbein_phi(4000.0, "um")
    (-0.0, 4.0, -2.0)
    """
    if not (isinstance(diameter, int | float) and diameter > 0.0 and math.isfinite(diameter)):
        raise InputError(f"a diameter must be a positive finite number (got {diameter!r})")
    return -(math.log2(diameter) + _unit_log2(unit))


def diameter_of_phi(phi: float, unit: str = "mm") -> float:
    """The diameter of Krumbein phi ``phi``, in ``unit``: ``2**-phi`` mm.

    Examples
    --------
    >>> diameter_of_phi(2.0), diameter_of_phi(-1.0, "um")
    (0.25, 2000.0)
    """
    return float(2.0 ** (-phi - _unit_log2(unit)))


def verbal_class(value: float, classes: tuple[tuple[float, str], ...]) -> str:
    """The name of the first class whose upper bound exceeds ``value``.

    Examples
    --------
    >>> verbal_class(0.35, SORTING_CLASSES), verbal_class(0.349, SORTING_CLASSES)
    ('well sorted', 'very well sorted')
    """
    for bound, name in classes:
        if value < bound:
            return name
    return classes[-1][1]


def _wentworth(phi: float) -> str:
    for bound, name in WENTWORTH_CLASSES:
        if phi <= bound:
            return name
    return WENTWORTH_CLASSES[-1][1]


def mass_diameter(psd: PSD, percent_finer: float, dim: int) -> float:
    """The diameter that ``percent_finer`` percent of the mass passes (``d10``, ``d50``...).

    Parameters
    ----------
    psd : PSD
        Any PSD; porepack's laws use their closed forms, other objects the quadrature of
        their density.
    percent_finer : float
        In [0, 100].
    dim : int
        2 (disks, mass ~ r**2) or 3 (spheres, mass ~ r**3).

    Examples
    --------
    >>> from porepack.psd import SievePSD
    >>> table = SievePSD((0.25, 0.5, 1.0, 2.0), (0.2, 0.5, 0.3))
    >>> mass_diameter(table, 10, 2), mass_diameter(table, 50, 2)
    (0.375, 0.8)
    """
    if not 0.0 <= percent_finer <= 100.0:
        raise InputError(f"percent_finer must lie in [0, 100] (got {fmt(percent_finer)})")
    power = check_weight_exponent(dim)
    q = percent_finer / 100.0
    if isinstance(psd, LawBase):
        return 2.0 * psd.mass_ppf(q, power)
    return 2.0 * mass_ppf_by_quadrature(psd, q, power)


def phi_percentile(psd: PSD, percent_coarser: float, dim: int, unit: str = "mm") -> float:
    """``phi_P``: the phi at which ``P = percent_coarser`` percent of the mass is coarser.

    Examples
    --------
    >>> from porepack.psd import SievePSD
    >>> phi_percentile(SievePSD((0.25, 0.5, 1.0), (0.5, 0.5)), 50, 2)
    1.0
    """
    return krumbein_phi(mass_diameter(psd, 100.0 - percent_coarser, dim), unit)


def folk_ward(phis: Mapping[int, float]) -> dict[str, float]:
    """Folk & Ward's graphic mean, sorting, skewness and kurtosis from the percentiles.

    Parameters
    ----------
    phis : mapping
        ``phi_P`` for ``P`` in 5, 16, 25, 50, 75, 84, 95 (percent of the mass coarser).

    Returns
    -------
    dict
        ``mean``, ``sorting``, ``skewness``, ``kurtosis``. A single size (all percentiles
        equal) has sorting 0, skewness 0 and kurtosis NaN (0/0).

    Examples
    --------
    >>> fw = folk_ward({5: -1.0, 16: 0.0, 25: 0.5, 50: 1.0, 75: 1.5, 84: 2.0, 95: 3.0})
    >>> fw["mean"], fw["sorting"], fw["skewness"], round(fw["kurtosis"], 6)
    (1.0, 1.106060606060606, 0.0, 1.639344)
    """
    missing = [p for p in PHI_PERCENTILES if p not in phis]
    if missing:
        raise InputError(f"folk_ward needs phi at {', '.join(map(str, missing))} percent")
    p5, p16, p25, p50, p75, p84, p95 = (float(phis[p]) for p in PHI_PERCENTILES)
    inner, outer, quartiles = p84 - p16, p95 - p5, p75 - p25

    def ratio(top: float, bottom: float) -> float:
        return top / bottom if bottom != 0.0 else 0.0

    skewness = ratio(p16 + p84 - 2.0 * p50, 2.0 * inner) + ratio(p5 + p95 - 2.0 * p50, 2.0 * outer)
    kurtosis = outer / (KURTOSIS_CONSTANT * quartiles) if quartiles != 0.0 else math.nan
    return {
        "mean": (p16 + p50 + p84) / 3.0,
        "sorting": inner / 4.0 + outer / 6.6,
        "skewness": skewness,
        "kurtosis": kurtosis,
    }


def _unit_of(psd: PSD, unit: str | None) -> str:
    own = getattr(psd, "unit", None)
    if unit is None:
        return own if isinstance(own, str) else "mm"
    _unit_log2(unit)
    return unit


def describe(psd: PSD, dim: int, unit: str | None = None) -> dict[str, Any]:
    """The sedimentologist's statistics of a PSD, as a JSON-serialisable dict.

    Parameters
    ----------
    psd : PSD
        A law or a sieve table (:class:`porepack.psd.SievePSD`).
    dim : int
        2 (disks) or 3 (spheres): the mass of a grain is ``r**dim``. With the PSD's own
        ``weight_exponent`` (as in a pack) this describes the law's sieve distribution;
        another ``dim`` describes the mass of the same number law's grains in ``dim``.
    unit : str, optional
        Length unit of the radii: the sieve table's own unit by default, else ``"mm"``.

    Returns
    -------
    dict
        ``unit``, ``dim``; ``phi5`` ... ``phi95`` (:data:`PHI_PERCENTILES`, phi with that
        percent of the mass coarser); Folk & Ward's ``mean`` (phi), ``mean_diameter``
        (``2**-mean`` mm in ``unit``) and its Wentworth grade ``grade``, ``sorting`` (phi)
        and ``sorting_class``, ``skewness`` and ``skewness_class``, ``kurtosis`` and
        ``kurtosis_class`` (``None`` for a single size); ``trask_so``; ``d10``, ``d25``,
        ``d50``, ``d60``, ``d75`` (diameters in ``unit`` that percent of the mass passes);
        ``cu = d60 / d10``; ``d_min`` and ``d_max``, the size range.

    Examples
    --------
    >>> from porepack.psd import SievePSD
    >>> s = describe(SievePSD((0.25, 0.5, 1.0, 2.0), (0.2, 0.5, 0.3)), dim=2)
    >>> s["d50"], round(s["phi50"], 6), s["grade"], s["sorting_class"]
    (0.8, 0.321928, 'coarse sand', 'moderately sorted')
    """
    power = check_weight_exponent(dim)
    unit = _unit_of(psd, unit)
    d = {pct: mass_diameter(psd, pct, power) for pct in (5, 10, 16, 25, 50, 60, 75, 84, 95)}
    phis = {p: krumbein_phi(d[100 - p], unit) for p in PHI_PERCENTILES}
    fw = folk_ward(phis)
    kurtosis = None if math.isnan(fw["kurtosis"]) else fw["kurtosis"]
    return {
        "unit": unit,
        "dim": power,
        **{f"phi{p}": phis[p] for p in PHI_PERCENTILES},
        "mean": fw["mean"],
        "mean_diameter": diameter_of_phi(fw["mean"], unit),
        "grade": _wentworth(fw["mean"]),
        "sorting": fw["sorting"],
        "sorting_class": verbal_class(fw["sorting"], SORTING_CLASSES),
        "skewness": fw["skewness"],
        "skewness_class": verbal_class(fw["skewness"], SKEWNESS_CLASSES),
        "kurtosis": kurtosis,
        "kurtosis_class": None if kurtosis is None else verbal_class(kurtosis, KURTOSIS_CLASSES),
        "trask_so": math.sqrt(d[75] / d[25]),
        **{f"d{p}": d[p] for p in (10, 25, 50, 60, 75)},
        "cu": d[60] / d[10],
        "d_min": 2.0 * float(psd.rmin),
        "d_max": 2.0 * float(psd.rmax),
    }
