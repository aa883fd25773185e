"""The parameters of the pymunk replay (`PymunkConfig`) and its settle modes.

Every parameter is dimensionless: lengths in units of the mean radius ``rbar``, times in
units of ``sqrt(rbar / g)`` (``porepack.engines.pymunk_replay`` has the model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from porepack.engines.replay_config import ReplayConfig
from porepack.errors import InputError

__all__ = ["SETTLE_MODES", "SOLVER_DEFAULTS", "PymunkConfig"]

#: The values of ``PymunkConfig.settle``: settled disks static, or dynamic near the top.
SETTLE_MODES = ("frozen", "collective")

#: ``(substeps, iterations)`` of each settle mode when not given. Frozen mode's were
#: measured against the rule (``docs/validation.md``). A collective band needs finer steps:
#: with (2, 10) a whole pack of unequal disks left dynamic never comes to rest (67 of 121
#: drops unsettled, overlaps of 0.17 r, grains creeping by a radius), with (8, 20) a pile at
#: rest stays put to 1e-4 r (``python validation/collective/stay_put.py``,
#: ``docs/collective-design.md``).
SOLVER_DEFAULTS = {"frozen": (2, 10), "collective": (8, 20)}


@dataclass(frozen=True, kw_only=True)
class PymunkConfig(ReplayConfig):
    """Parameters of the pymunk replay, in units of the mean radius ``rbar`` and ``g = 1``.

    Lengths are in units of ``rbar``, times in units of ``sqrt(rbar / g)``, speeds in
    units of ``sqrt(g rbar)``. The defaults were measured (``docs/validation.md``).

    Parameters
    ----------
    friction : float
        Coulomb coefficient of every contact (disk-disk, disk-floor, disk-wall). pymunk
        multiplies the two shapes' values, so each shape gets ``sqrt(friction)``; it must
        be finite (an infinite value makes pymunk return NaN positions).
    elasticity : float
        Restitution of every contact, in ``[0, 1]``.
    damping : float
        Velocity decay rate ``gamma``: linear and angular velocity decay as
        ``exp(-gamma t)`` (pymunk's ``Space.damping`` is ``exp(-gamma)`` per time unit).
        It stops a disk that reaches the flat floor from rolling on forever.
    dt : float
        Time between two rest checks; it is split into ``substeps`` pymunk steps. The
        default 0.2 is on the Pareto front of time per disk against porosity difference to
        the rule (``python benchmarks/bench_study.py engine --size full``: dt 0.1 took
        911 us a disk for a mean difference of -0.00145, dt 0.2 took 417 us for -0.00115).
    substeps : int or None
        pymunk steps per ``dt``; None (default) takes the settle mode's value of
        `SOLVER_DEFAULTS` (2 frozen, 8 collective).
    iterations : int or None
        Solver iterations per pymunk step; None takes `SOLVER_DEFAULTS` (10 frozen, 20
        collective).
    slop : float
        pymunk's collision slop (allowed penetration), in units of ``rbar``. pymunk's
        default of 0.1 length units would be a tenth of a radius for unit disks.
    rest_speed : float
        A disk is quiet while ``|v| + |omega| r`` is below this speed.
    rest_time : float
        It is at rest once it has been quiet this long *and* touches the floor or at
        least two other bodies (disks or a wall): "slow for a while" alone would freeze
        disks still balanced on one support.
    max_time : float
        A disk not at rest after this long is frozen where it is and counted unsettled.
    start_gap : float
        Release height above the local surface, in units of the disk's radius.
    contact_gap : float
        A body within this distance (units of ``rbar``) counts as a contact at rest.
    band_depth : float
        Settled disks whose top is more than this many largest diameters below the lowest
        column top of the surface are removed from the space; ``inf`` keeps all. In
        collective mode the depth is counted below the freeze depth.
    settle : str
        ``"frozen"``: only the disk in motion is dynamic; ``"collective"``: settled disks
        stay dynamic down to ``freeze_depth`` (``docs/collective-design.md``).
    freeze_depth : float
        Collective mode: a dynamic disk whose top is more than this many largest diameters
        below the lowest column top of the surface is frozen; ``inf`` freezes none.
    hold_time : float
        Collective mode: after the last drop the disks still dynamic are stepped this much
        longer with nothing dropped, and how far they move meanwhile (the creep of a pile
        at rest, in radii) is reported in ``info`` (``hold_creep_median``,
        ``hold_creep_max``); 0 (default) skips it. Ignored in frozen mode.
    """

    friction: float = 100.0
    elasticity: float = 0.0
    damping: float = 3.0
    dt: float = 0.2
    substeps: int | None = None
    iterations: int | None = None
    slop: float = 1e-3
    rest_speed: float = 2e-3
    rest_time: float = 0.25
    max_time: float = 200.0
    start_gap: float = 1e-3
    contact_gap: float = 2e-3
    band_depth: float = 3.0
    settle: str = "frozen"
    freeze_depth: float = 1.0
    hold_time: float = 0.0

    engine = "pymunk"
    inf_as_none = ("band_depth", "freeze_depth")

    def __post_init__(self) -> None:
        if self.settle not in SETTLE_MODES:
            raise InputError(
                f"pymunk parameter settle = {self.settle!r} is invalid; give "
                f"{' or '.join(repr(m) for m in SETTLE_MODES)}"
            )
        check = self.check
        finite = math.isfinite
        check("friction", lambda v: finite(v) and v >= 0, "give a finite friction >= 0")
        check("elasticity", lambda v: 0 <= v <= 1, "give an elasticity in [0, 1]")
        check("damping", lambda v: finite(v) and v >= 0, "give a finite damping rate >= 0")
        check("dt", lambda v: finite(v) and v > 0, "give a time step dt > 0")
        check("slop", lambda v: finite(v) and v >= 0, "give a collision slop >= 0")
        check("rest_speed", lambda v: finite(v) and v > 0, "give a rest speed > 0")
        check("rest_time", lambda v: finite(v) and v >= 0, "give a rest time >= 0")
        check("max_time", lambda v: finite(v) and v > 0, "give a finite max_time > 0")
        check("start_gap", lambda v: finite(v) and v >= 0, "give a start gap >= 0")
        check("contact_gap", lambda v: finite(v) and v >= 0, "give a contact gap >= 0")
        check("band_depth", lambda v: v >= 1, "give a band depth >= 1 (or inf)")
        check("freeze_depth", lambda v: v > 0, "give a freeze depth > 0 (or inf)")
        check("hold_time", lambda v: finite(v) and v >= 0, "give a finite hold time >= 0")
        solver = SOLVER_DEFAULTS[self.settle]
        for name, default in zip(("substeps", "iterations"), solver, strict=True):
            if getattr(self, name) is None:
                object.__setattr__(self, name, default)
        self.check_counts("substeps", "iterations")
        self.check_max_time()

    @property
    def solver(self) -> tuple[int, int]:
        """``(substeps, iterations)``, the settle mode's defaults filled in."""
        return int(self.substeps or 0), int(self.iterations or 0)
