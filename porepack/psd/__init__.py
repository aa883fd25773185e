"""Particle size distributions: the model of grain radii, from sieve data to sampling.

The `PSD` protocol (:mod:`porepack.psd.base`) and its laws: the weighted-corrected and
truncated normal (:mod:`~porepack.psd.normal`), the weighted lognormal
(:mod:`~porepack.psd.lognormal`, which is also the phi-normal law of sedimentology) and a
measured sieve analysis (:mod:`~porepack.psd.sieve`); :mod:`~porepack.psd.registry` builds
them by name and from records; :mod:`~porepack.psd.sedimentology` describes any of them in
phi units (Folk & Ward, Trask, d10, Cu). The sieve-table file format lives in
:mod:`porepack.io.sieve`.
"""

from porepack.psd.base import (
    DEFAULT_WEIGHT_EXPONENT,
    PINV_U_RESOLUTION,
    PSD,
    SAMPLER,
    WEIGHT_EXPONENTS,
)
from porepack.psd.lognormal import WeightedLognormalPSD
from porepack.psd.normal import TruncatedNormalPSD, WeightedNormalPSD
from porepack.psd.registry import ALL_LAWS, DEFAULT_LAW, LAWS, PHI_NORMAL, make_psd, psd_from_dict
from porepack.psd.sedimentology import describe
from porepack.psd.sieve import SievePSD, sieve_from_dict

__all__ = [
    "ALL_LAWS",
    "DEFAULT_LAW",
    "DEFAULT_WEIGHT_EXPONENT",
    "LAWS",
    "PHI_NORMAL",
    "PINV_U_RESOLUTION",
    "PSD",
    "SAMPLER",
    "WEIGHT_EXPONENTS",
    "SievePSD",
    "TruncatedNormalPSD",
    "WeightedLognormalPSD",
    "WeightedNormalPSD",
    "describe",
    "make_psd",
    "psd_from_dict",
    "sieve_from_dict",
]
