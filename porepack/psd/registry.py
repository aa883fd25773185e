"""The laws by name: :data:`LAWS`, :func:`make_psd` and :func:`psd_from_dict`.

Examples
--------
>>> from porepack.psd import make_psd, psd_from_dict
>>> psd = make_psd("weighted-normal", 20, 4)
>>> psd.to_dict()
{'law': 'weighted-normal', 'mu': 20.0, 'sigma': 4.0, 'weight_exponent': 2}
>>> psd_from_dict(psd.to_dict()) == psd
True

The phi-normal law is the lognormal given by its mass-median diameter and phi sorting:

>>> phi = make_psd("phi-normal", d50=0.5, sorting=0.5, weight_exponent=3)
>>> phi.law, psd_from_dict(phi.to_dict()) == phi
('lognormal', True)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Final

from porepack.errors import InputError
from porepack.psd.base import DEFAULT_WEIGHT_EXPONENT, PSD
from porepack.psd.lognormal import WeightedLognormalPSD
from porepack.psd.normal import TruncatedNormalPSD, WeightedNormalPSD
from porepack.psd.sieve import SievePSD, sieve_from_dict

__all__ = ["ALL_LAWS", "DEFAULT_LAW", "LAWS", "PHI_NORMAL", "make_psd", "psd_from_dict"]

DEFAULT_LAW: Final[str] = "weighted-normal"
"""The law used by the method note: the weighted-corrected normal."""

_LAW_CLASSES: Final[dict[str, Callable[..., PSD]]] = {
    WeightedNormalPSD._law: WeightedNormalPSD,
    TruncatedNormalPSD._law: TruncatedNormalPSD,
    WeightedLognormalPSD._law: WeightedLognormalPSD,
}

LAWS: Final[tuple[str, ...]] = tuple(_LAW_CLASSES)
"""Names of the laws given by ``mu`` and ``sigma`` (the default law first)."""

PHI_NORMAL: Final[str] = "phi-normal"
"""The law given by its median diameter ``d50`` and phi ``sorting``: a lognormal."""

ALL_LAWS: Final[tuple[str, ...]] = (*LAWS, PHI_NORMAL)
"""Names accepted by :func:`make_psd`."""

_RECORD_KEYS: Final[tuple[str, ...]] = ("law", "mu", "sigma")
#: Keys a record may lack: records written before the weight exponent read as disks (2);
#: the lognormal's truncation is recorded only when it is not the default 2.
_OPTIONAL_KEYS: Final[tuple[str, ...]] = ("weight_exponent", "truncation")


def _given(**values: object) -> list[str]:
    return [name for name, value in values.items() if value is not None]


def make_psd(
    law: str,
    mu: float | None = None,
    sigma: float | None = None,
    *,
    d50: float | None = None,
    sorting: float | None = None,
    weight_exponent: int = DEFAULT_WEIGHT_EXPONENT,
    truncation: float | None = None,
) -> PSD:
    """Build a PSD by law name.

    Parameters
    ----------
    law : str
        ``"weighted-normal"`` (:data:`DEFAULT_LAW`, the method note's law),
        ``"truncated-normal"``, ``"lognormal"`` (given by ``mu`` and ``sigma``) or
        ``"phi-normal"`` (given by ``d50`` and ``sorting``).
    mu, sigma : float
        Mean and standard deviation of the underlying (sieve) distribution.
    d50, sorting : float, keyword-only
        Of ``"phi-normal"``: the mass-median diameter (in the length unit of the radii)
        and the standard deviation of phi of the mass (``s_ln / ln 2``), see
        :meth:`porepack.psd.WeightedLognormalPSD.from_phi`.
    weight_exponent : int, keyword-only
        ``k`` of the mass-to-number weight ``1/r**k``: 2 (disks, the default) or 3.
    truncation : float, keyword-only
        Of ``"lognormal"`` and ``"phi-normal"``: the half-width of the support in units of
        ``s_ln`` (2 when not given).

    Returns
    -------
    PSD

    Raises
    ------
    porepack.errors.InputError
        For an unknown law (the message lists the known ones) or invalid parameters.

    Examples
    --------
    >>> from porepack.psd import DEFAULT_LAW, make_psd
    >>> make_psd(DEFAULT_LAW, 20, 2)
    WeightedNormalPSD(mu=20.0, sigma=2.0, weight_exponent=2)
    >>> make_psd("truncated-normal", 20, 2).law
    'truncated-normal'
    """
    if not (isinstance(law, str) and law in ALL_LAWS):
        known = ", ".join(repr(name) for name in ALL_LAWS)
        raise InputError(f"law must be one of {known} (got {law!r}); pick one of these names")
    options = {} if truncation is None else {"truncation": truncation}
    if options and law not in (WeightedLognormalPSD._law, PHI_NORMAL):
        raise InputError(
            f"truncation is an option of the laws 'lognormal' and 'phi-normal' (got law "
            f"{law!r}, whose support is mu +- 2 sigma); drop truncation"
        )
    if law == PHI_NORMAL:
        wrong, needed = _given(mu=mu, sigma=sigma), ("d50", "sorting")
    else:
        wrong, needed = _given(d50=d50, sorting=sorting), ("mu", "sigma")
    if wrong:
        raise InputError(
            f"the law {law!r} is given by {' and '.join(needed)} (got {', '.join(wrong)}); "
            f"pass {needed[0]}=... and {needed[1]}=..."
        )
    if law == PHI_NORMAL:
        return WeightedLognormalPSD.from_phi(
            d50, sorting, weight_exponent=weight_exponent, **options
        )
    return _LAW_CLASSES[law](mu, sigma, weight_exponent=weight_exponent, **options)


def psd_from_dict(d: Mapping[str, Any]) -> PSD:
    """Rebuild a PSD from the record written by its ``to_dict`` method.

    Parameters
    ----------
    d : mapping
        The keys ``"law"``, ``"mu"``, ``"sigma"`` and, optionally, ``"weight_exponent"``
        (2 when absent); for the law ``"sieve"`` the keys of
        :meth:`porepack.psd.SievePSD.to_dict` (the table itself).

    Returns
    -------
    PSD

    Raises
    ------
    porepack.errors.InputError
        If ``d`` is not a mapping, a key is missing or unknown, or a value is invalid.

    Examples
    --------
    >>> from porepack.psd import WeightedNormalPSD, psd_from_dict
    >>> psd = WeightedNormalPSD(30, 5, weight_exponent=3)
    >>> psd_from_dict(psd.to_dict()) == psd
    True
    """
    if not isinstance(d, Mapping):
        raise InputError(
            f"a PSD record must be a mapping with keys 'law', 'mu', 'sigma' "
            f"(got {type(d).__name__}); pass the dict written by to_dict()"
        )
    if d.get("law") == SievePSD._law:
        return sieve_from_dict(d)
    for key in _RECORD_KEYS:
        if key not in d:
            raise InputError(
                f"PSD record is missing key {key!r}; it needs 'law', 'mu' and 'sigma', "
                "as written by to_dict()"
            )
    unknown = sorted(str(key) for key in d if key not in _RECORD_KEYS + _OPTIONAL_KEYS)
    if unknown:
        raise InputError(
            f"PSD record has unknown key(s) {', '.join(map(repr, unknown))}; "
            "only 'law', 'mu', 'sigma', 'weight_exponent' and 'truncation' are allowed"
        )
    return make_psd(
        d["law"],
        d["mu"],
        d["sigma"],
        weight_exponent=d.get("weight_exponent", DEFAULT_WEIGHT_EXPONENT),
        truncation=d.get("truncation"),
    )
