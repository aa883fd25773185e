"""The grain material of the DEM engine and the stiffness and time-step rule.

Everything is in scene units: lengths in the mean radius ``rbar``, ``g = 1``, times in
``sqrt(rbar / g)``; a grain of radius ``r`` has mass ``r**dim`` (see docs/dem-design.md).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from porepack.checks import check_number
from porepack.errors import InputError

__all__ = [
    "NORMAL_MODELS",
    "Material",
    "contact_time",
    "load_factor",
    "normal_damping",
    "stiffness",
]

#: The normal contact laws of `pair_style granular` the engine uses.
NORMAL_MODELS = ("hooke", "hertz")

#: Solid fraction assumed when bounding the load of the column above a contact.
_PHI_LOAD = 0.6


@dataclass(frozen=True, kw_only=True)
class Material:
    """The contact model of every grain-grain and grain-floor contact.

    Parameters
    ----------
    friction : float
        Coulomb friction coefficient ``mu`` of the tangential spring (>= 0).
    rolling_friction : float
        Rolling-resistance coefficient ``mu_r`` of the spring-dashpot-slider (>= 0).
    restitution : float
        Normal coefficient of restitution ``e``, in (0, 1].
    normal : {"hooke", "hertz"}
        Normal force law.
    overlap : float
        Target overlap under the largest load, as a fraction of the radius, in (0, 0.1].
    dt_fraction : float
        Time step as a fraction of the contact time ``t_c``, in (0, 0.2].
    tangential_ratio : float
        ``k_t / k_n`` (> 0); the rolling stiffness equals ``k_t``.
    tangential_damping : float
        Tangential (and rolling) damping as a fraction of the normal damping (>= 0).
    twisting : bool
        Add twisting resistance (`twisting marshall`).
    stiffness : float or None
        ``k_n`` itself; None (default) applies the stiffness rule.
    """

    friction: float = 0.5
    rolling_friction: float = 0.1
    restitution: float = 0.3
    normal: str = "hooke"
    overlap: float = 0.005
    dt_fraction: float = 0.02
    tangential_ratio: float = 2.0 / 7.0
    tangential_damping: float = 0.5
    twisting: bool = False
    stiffness: float | None = None

    def __post_init__(self) -> None:
        self._check("friction", lambda v: v >= 0, "give a friction >= 0")
        self._check("rolling_friction", lambda v: v >= 0, "give a rolling friction >= 0")
        self._check("restitution", lambda v: 0 < v <= 1, "give a restitution in (0, 1]")
        self._check("overlap", lambda v: 0 < v <= 0.1, "give an overlap in (0, 0.1]")
        self._check("dt_fraction", lambda v: 0 < v <= 0.2, "give a dt fraction in (0, 0.2]")
        self._check("tangential_ratio", lambda v: v > 0, "give a ratio k_t / k_n > 0")
        self._check("tangential_damping", lambda v: v >= 0, "give a damping fraction >= 0")
        if self.stiffness is not None:
            self._check("stiffness", lambda v: v > 0, "give a stiffness > 0 (or None)")
        if self.normal not in NORMAL_MODELS:
            raise InputError(
                f"dem parameter normal = {self.normal!r} is invalid; use one of "
                f"{', '.join(NORMAL_MODELS)}"
            )
        if not isinstance(self.twisting, bool):
            raise InputError(f"dem parameter twisting = {self.twisting!r}; give True or False")

    def _check(self, name: str, ok: Any, rule: str) -> None:
        value = getattr(self, name)
        number = check_number(f"dem parameter {name}", value)
        if not math.isfinite(number) or not ok(number):
            raise InputError(f"dem parameter {name} = {value!r} is invalid; {rule}")

    def to_dict(self) -> dict[str, Any]:
        """The parameters as a JSON-serialisable dict."""
        return asdict(self)

    def pair_model(self, kn: float, gamma_roll: float) -> str:
        """The `pair_coeff` / `fix wall/gran` model words for normal stiffness ``kn``."""
        kt = self.tangential_ratio * kn
        words = [
            f"{self.normal} {kn!r} {self.restitution!r}",
            f"tangential linear_history {kt!r} {self.tangential_damping!r} {self.friction!r}",
            f"rolling sds {kt!r} {gamma_roll!r} {self.rolling_friction!r}",
        ]
        if self.twisting:
            words.append("twisting marshall")
        words.append("damping coeff_restitution")
        return " ".join(words)


def _ball_volume(dim: int) -> float:
    """Volume of the unit ball in ``dim`` dimensions (2 in 1D, pi in 2D, 4 pi / 3 in 3D)."""
    return math.pi ** (dim / 2) / math.gamma(dim / 2 + 1)


def load_factor(dim: int, dynamic_depth: float) -> float:
    """How many grain weights a contact carries: its own plus the column of a pile
    ``dynamic_depth`` (units of ``rbar``) deep above it (a conservative bound).

    A column of solid fraction 0.6 over a unit grain's cross-section holds
    ``0.6 depth V_(dim-1) / V_dim`` unit grains (``V_k`` the unit ball's volume).
    """
    column = _PHI_LOAD * _ball_volume(dim - 1) / _ball_volume(dim)
    return 1.0 + column * max(0.0, dynamic_depth)


def stiffness(material: Material, *, dim: int, rmax: float, dynamic_depth: float = 0.0) -> float:
    """Normal stiffness ``k_n`` that keeps the overlap under the largest load at most
    ``material.overlap`` times the radius.

    A grain of radius ``r`` weighs ``r**dim``; under ``load`` such weights a Hooke contact
    overlaps by ``load r**dim / k_n``, largest relative to ``r`` for ``r = rmax``.

    Examples
    --------
    >>> stiffness(Material(), dim=3, rmax=1.0)
    200.0
    """
    if material.stiffness is not None:
        return float(material.stiffness)
    load = load_factor(dim, dynamic_depth) * rmax**dim
    delta = material.overlap * rmax
    if material.normal == "hertz":
        return load / (math.sqrt(rmax) * delta**1.5)
    return load / delta


def contact_time(material: Material, kn: float, mass: float, rmax: float = 1.0) -> float:
    """Undamped contact time ``pi sqrt(m_eff / k_n)`` of a contact of effective mass
    ``mass``; for Hertz ``k_n`` is the tangent stiffness ``1.5 k sqrt(R delta)`` at the
    target overlap (``R = rmax``), which bounds it from below."""
    if material.normal == "hertz":
        kn = 1.5 * kn * rmax * math.sqrt(material.overlap)
    return math.pi * math.sqrt(mass / kn)


def normal_damping(material: Material, kn: float, mass: float) -> float:
    """Normal damping coefficient ``eta_n`` that LAMMPS derives from the restitution for a
    Hooke contact of effective mass ``mass``: ``2 sqrt(m k_n) |ln e| / sqrt(pi^2 + ln^2 e)``."""
    log_e = math.log(material.restitution)
    return 2.0 * math.sqrt(mass * kn) * abs(log_e) / math.sqrt(math.pi**2 + log_e**2)
