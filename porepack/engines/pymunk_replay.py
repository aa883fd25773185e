"""The pymunk engine: the same particle stream settled by rigid-body mechanics.

Only the disk in motion is dynamic. Every settled disk is a static circle on the space's
static body, and on a periodic strip settled disks near ``x = 0`` or ``x = L`` also get
static ghost copies shifted by ``+-L``, so the moving disk meets the far side across the
seam; the moving disk is wrapped back into ``[0, L)`` whenever its centre leaves it. With
``boundary="walls"`` the walls are static segments.

Each disk starts just above the local surface under its x: a swept-circle query straight
down from above the pack finds where the native rule's vertical fall would first touch
(nothing is gained by simulating a long free fall), and the disk is released
``start_gap`` radii above that point, at rest. It then settles under gravity with high
friction and strong damping until it is at rest by the criterion of `PymunkConfig`, and is
frozen where it stopped: its dynamic body is removed and a static circle added in its
place (retyping the body to STATIC would keep stale solver state and make later disks
jitter). A disk that does not come to rest within ``max_time`` is frozen where it is and
counted as unsettled; the replay never hangs.

Units: the scene works in units of the mean radius ``rbar`` with ``g = 1``, so time is in
units of ``sqrt(rbar / g)`` and every parameter of `PymunkConfig` is dimensionless. The
collision slop, the time step and the rest thresholds scale with the disks, and a stream
scaled by any factor gives the same pack scaled by that factor.

Large packs keep only the band of settled disks a moving disk can still reach: a static
disk whose top lies more than ``band_depth`` largest diameters below the lowest column top
of the surface is removed from the space (its position is kept in the result). This keeps
both the spatial index and the cost of an insertion flat as the pack grows.

Collective settling (``settle="collective"``, design in ``docs/collective-design.md``):
settled disks stay dynamic until their top lies more than ``freeze_depth`` largest
diameters below the surface, so each new disk lands on a pack that can respond. A drop
ends when the whole dynamic band is at rest; the new disk's centre then is its rest centre
(`EngineRun.rest_centres`), the pack holds where the disks are at the end. A dynamic disk
near the right seam has a kinematic ghost at ``x - L`` that follows it every pymunk step
and passes the impulses it receives back to the disk.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porepack.checks import check_positive, check_sequence
from porepack.domain import Strip
from porepack.engines.base import EngineRun
from porepack.engines.replay import (
    ReplayConfig,
    ReplayInput,
    ReplayTrace,
    config_from_params,
    engine_run,
    pop_buried,
    replay_blocks,
    warn_unsettled,
)
from porepack.errors import InputError
from porepack.optional import require
from porepack.packing import NONE, Packing
from porepack.stream import ParticleStream

__all__ = ["SETTLE_MODES", "PymunkConfig", "PymunkEngine", "UnsettledDiskWarning"]

#: The values of ``PymunkConfig.settle``: settled disks static, or dynamic near the top.
SETTLE_MODES = ("frozen", "collective")

#: ``(substeps, iterations)`` of each settle mode when not given. Frozen mode's were
#: measured against the rule (``docs/validation.md``). A collective band needs finer steps:
#: with (2, 10) a whole pack of unequal disks left dynamic never comes to rest (67 of 121
#: drops unsettled, overlaps of 0.17 r, grains creeping by a radius), with (8, 20) a pile at
#: rest stays put to 1e-4 r (``python validation/collective/stay_put.py``,
#: ``docs/collective-design.md``).
SOLVER_DEFAULTS = {"frozen": (2, 10), "collective": (8, 20)}

#: The run records its wall-clock time after every this many disks (``info["clock"]``).
_CLOCK_EVERY = 1000


class UnsettledDiskWarning(UserWarning):
    """Some disks did not come to rest within ``max_time`` and were frozen where they were."""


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


@dataclass
class _Scene:
    """The pymunk space of one replay and everything that changes while it runs."""

    cfg: PymunkConfig
    width: float  # scaled
    periodic: bool
    rmax: float  # scaled
    pm: Any
    space: Any = None
    floor: Any = None
    walls: tuple[Any, ...] = ()
    shape_friction: float = 0.0
    statics: dict[int, list[Any]] = field(default_factory=dict)
    heap: list[tuple[float, int]] = field(default_factory=list)
    coltop: np.ndarray = field(default_factory=lambda: np.zeros(1))
    colw: float = 1.0
    top: float = 0.0
    steps: int = 0
    removed: int = 0
    max_statics: int = 0

    def build(self) -> None:
        pm, cfg = self.pm, self.cfg
        space = pm.Space()
        space.gravity = (0.0, -1.0)
        space.iterations = cfg.solver[1]
        space.collision_slop = float(cfg.slop)
        space.damping = math.exp(-float(cfg.damping))
        self.space = space
        self.shape_friction = math.sqrt(float(cfg.friction))
        margin = 4.0 * self.rmax
        thick = 2.0 * self.rmax
        floor = pm.Segment(
            space.static_body, (-margin, -thick), (self.width + margin, -thick), thick
        )
        self._material(floor)
        space.add(floor)
        self.floor = floor
        if not self.periodic:
            tall = 1e12
            walls = tuple(
                pm.Segment(space.static_body, (wx, -thick), (wx, tall), 0.0)
                for wx in (0.0, self.width)
            )
            for w in walls:
                self._material(w)
            space.add(*walls)
            self.walls = walls
        ncols = max(1, int(self.width // (2.0 * self.rmax)))
        self.colw = self.width / ncols
        self.coltop = np.zeros(ncols)

    def _material(self, shape: Any) -> None:
        shape.friction = self.shape_friction
        shape.elasticity = math.sqrt(float(self.cfg.elasticity))

    def start_height(self, x: float, r: float) -> float:
        """Centre height where a vertical fall at ``x`` first touches the surface."""
        y_top = self.top + r + 1.0
        hit = self.space.segment_query_first((x, y_top), (x, -1.0), r, self.pm.ShapeFilter())
        if hit is None:  # cannot happen: the floor spans the strip
            return r
        return y_top + (-1.0 - y_top) * float(hit.alpha)

    def settle(self, x: float, r: float) -> tuple[float, float, int, bool, float]:
        """Drop one disk, run it to rest; returns ``(x, y, contacts, settled, time)``."""
        body, shape = self._release(x, r)
        settled, contacts, t = self._run_to_rest(body, shape, r)
        px, py = body.position
        if self.periodic:
            px = px % self.width
            if px >= self.width:
                px = 0.0
        self.space.remove(body, shape)
        return float(px), float(py), int(contacts), settled, t

    def _release(self, x: float, r: float) -> tuple[Any, Any]:
        """A dynamic disk at rest ``start_gap`` radii above the surface under ``x``."""
        pm = self.pm
        mass = r * r
        body = pm.Body(mass, pm.moment_for_circle(mass, 0.0, r))
        body.position = (x, self.start_height(x, r) + self.cfg.start_gap * r)
        shape = pm.Circle(body, r)
        self._material(shape)
        self.space.add(body, shape)
        return body, shape

    def _run_to_rest(self, body: Any, shape: Any, r: float) -> tuple[bool, int, float]:
        """Step the space until the disk rests (or ``max_time`` passes).

        Returns ``(settled, contacts, time)``; the disk is at rest once it has been quiet
        for ``rest_time`` and touches the floor or two bodies.
        """

        def speed() -> float:
            if self.periodic:
                self._wrap(body)
            vx, vy = body.velocity
            return math.hypot(vx, vy) + abs(body.angular_velocity) * r

        return self._step_to_rest(speed, lambda: self.contacts(body, shape, r))

    def _step_to_rest(
        self, speed: Callable[[], float], contacts_of: Callable[[], tuple[int, bool]]
    ) -> tuple[bool, int, float]:
        """Step the space, checking every ``dt``, until a drop rests (or ``max_time`` passes).

        ``speed()`` (called once a check, after the steps) is the speed that must stay below
        ``rest_speed`` for ``rest_time``; then the drop rests if ``contacts_of()`` says it
        touches the floor or two bodies. Returns ``(settled, contacts, time)``.
        """
        cfg = self.cfg
        h = cfg.dt / cfg.solver[0]
        sub = range(cfg.solver[0])
        step = self.space.step
        quiet = 0.0
        t = 0.0
        nchecks = 0
        settled = False
        contacts = 0
        while t < cfg.max_time:
            for _ in sub:
                step(h)
            t += cfg.dt
            nchecks += 1
            if speed() < cfg.rest_speed:
                quiet += cfg.dt
                if quiet >= cfg.rest_time:
                    contacts, floor = contacts_of()
                    if floor or contacts >= 2:
                        settled = True
                        break
            else:
                quiet = 0.0
        self.steps += nchecks * cfg.solver[0]
        if not settled:
            contacts, _ = contacts_of()
        return settled, contacts, t

    def _wrap(self, body: Any) -> None:
        """Move a disk whose centre left ``[0, L)`` back by one period."""
        px, py = body.position
        if px < 0.0:
            body.position = (px + self.width, py)
        elif px >= self.width:
            body.position = (px - self.width, py)

    def contacts(self, body: Any, shape: Any, r: float) -> tuple[int, bool]:
        """Number of bodies within ``contact_gap`` of the disk, and whether one is the floor."""
        probe_body = self.pm.Body(body_type=self.pm.Body.KINEMATIC)
        probe_body.position = body.position
        probe = self.pm.Circle(probe_body, r + self.cfg.contact_gap)
        found = self.space.shape_query(probe)
        others = [q.shape for q in found if q.shape is not shape]
        floor = any(other is self.floor for other in others)
        return len(others), floor

    def freeze(self, i: int, x: float, y: float, r: float) -> None:
        """Make disk ``i`` a static circle (plus ghosts across the seam) at ``(x, y)``."""
        pm, space = self.pm, self.space
        body = space.static_body
        offsets = [(x, y)]
        if self.periodic:
            reach = 2.0 * self.rmax + r
            if x < reach:
                offsets.append((x + self.width, y))
            if x > self.width - reach:
                offsets.append((x - self.width, y))
        shapes = []
        for off in offsets:
            c = pm.Circle(body, r, offset=off)
            self._material(c)
            shapes.append(c)
        space.add(*shapes)
        self.statics[i] = shapes
        top = y + r
        self.top = max(self.top, top)
        heapq.heappush(self.heap, (top, i))
        self._raise_columns(x, r, top)
        self._drop_buried()
        self.max_statics = max(self.max_statics, len(self.statics))

    def _raise_columns(self, x: float, r: float, top: float) -> None:
        ncols = self.coltop.size
        lo = math.floor((x - r) / self.colw)
        hi = math.floor((x + r) / self.colw)
        for c in range(lo, hi + 1):
            if self.periodic:
                c %= ncols
            elif c < 0 or c >= ncols:
                continue
            if self.coltop[c] < top:
                self.coltop[c] = top
        return

    def place(
        self, i: int, point: tuple[float, ...], r: float
    ) -> tuple[tuple[float, ...], int, bool, float]:
        """Drop disk ``i`` at ``point = (x,)`` (kept off the walls) and settle it.

        Returns ``((x, y), contacts, settled, time)``.
        """
        (x,) = point
        if not self.periodic:
            x = min(max(x, r), self.width - r)
        px, py, contacts, settled, t = self.drop(i, x, r)
        return (px, py), contacts, settled, t

    def drop(self, i: int, x: float, r: float) -> tuple[float, float, int, bool, float]:
        """Drop disk ``i`` and settle it; returns ``(x, y, contacts, settled, time)``."""
        px, py, contacts, settled, t = self.settle(x, r)
        self.freeze(i, px, py, r)
        return px, py, contacts, settled, t

    def after_drop(self, trace: ReplayTrace) -> None:
        """Work after a drop came to rest (none: every settled disk is frozen)."""
        return

    def finish(self, trace: _Trace) -> None:
        """Work at the end of the replay (none: every disk is frozen where it rested)."""
        return

    def bury_depth(self) -> float:
        """Statics whose top is this many largest diameters below the surface are removed."""
        return float(self.cfg.band_depth)

    def _drop_buried(self) -> None:
        for i in pop_buried(self.heap, self.coltop, self.bury_depth(), self.rmax):
            self.space.remove(*self.statics.pop(i))
            self.removed += 1


#: Collision categories of collective mode: static circles, the floor and walls collide
#: with dynamic disks; a ghost collides with dynamic disks only (a static near the seam
#: has its own static ghost, so the pair is counted once).
_STATIC, _DYNAMIC, _GHOST = 1, 2, 4

#: Mass of a dynamic disk's ghost, as a fraction of the disk's mass.
_GHOST_MASS = 0.5


def _weightless(body: Any, gravity: Any, damping: float, dt: float) -> None:
    """A ghost's velocity update: damping as for every body, no gravity."""
    type(body).update_velocity(body, (0.0, 0.0), damping, dt)


@dataclass
class _Grain:
    """A settled disk that is still dynamic (collective mode), and its ghost if it has one."""

    body: Any
    shape: Any
    r: float
    ghost: tuple[Any, ...] | None = None


@dataclass
class _CollectiveScene(_Scene):
    """The scene of collective settling: settled disks stay dynamic above the freeze depth.

    ``dynamic`` maps a disk's index to its body; a dynamic disk within ``r + 2 r_max`` of
    the right seam has a kinematic ghost at ``x - L`` (``docs/collective-design.md``).
    """

    dynamic: dict[int, _Grain] = field(default_factory=dict)
    ghosted: dict[int, _Grain] = field(default_factory=dict)
    max_dynamic: int = 0
    frozen_by_depth: int = 0
    hold_creep: np.ndarray | None = None

    def bury_depth(self) -> float:
        return float(self.cfg.freeze_depth) + float(self.cfg.band_depth)

    def drop(self, i: int, x: float, r: float) -> tuple[float, float, int, bool, float]:
        """Drop disk ``i`` and run the whole dynamic band to rest."""
        body, shape = self._release(x, r)
        grain = _Grain(body, shape, r)
        self.dynamic[i] = grain
        self.max_dynamic = max(self.max_dynamic, len(self.dynamic))
        self._update_ghost(i, grain)
        settled, contacts, t = self._run_band_to_rest(grain)
        px, py = self._position(grain)
        top = py + r
        self.top = max(self.top, top)
        self._raise_columns(px, r, top)
        return px, py, contacts, settled, t

    def after_drop(self, trace: ReplayTrace) -> None:
        """Freeze every dynamic disk buried deeper than the freeze depth."""
        assert isinstance(trace, _Trace)
        depth = float(self.cfg.freeze_depth)
        if math.isinf(depth):
            return
        limit = float(self.coltop.min()) - depth * 2.0 * self.rmax
        buried = [i for i, g in self.dynamic.items() if g.body.position[1] + g.r < limit]
        for i in buried:
            grain = self.dynamic.pop(i)
            px, py = self._position(grain)
            self._remove(i, grain)
            trace.final[i] = (px, py)
            self.freeze(i, px, py, grain.r)
            self.frozen_by_depth += 1

    def finish(self, trace: _Trace) -> None:
        """Hold the pile for ``hold_time`` (if any), then record where the disks still
        dynamic are at the end."""
        if self.cfg.hold_time > 0.0 and self.dynamic:
            self.hold_creep = self._hold(float(self.cfg.hold_time))
        for i, grain in self.dynamic.items():
            trace.final[i] = self._position(grain)

    def _hold(self, duration: float) -> np.ndarray:
        """Step the dynamic disks ``duration`` longer with nothing dropped; returns how far
        each moved meanwhile, in radii (minimum image across the seam)."""
        grains = list(self.dynamic.items())
        before = np.array([self._position(g) for _, g in grains])
        h = self.cfg.dt / self.cfg.solver[0]
        t = 0.0
        while t < duration:
            for _ in range(self.cfg.solver[0]):
                self.space.step(h)
            for i, g in grains:
                self._wrap_grain(i, g)
            t += self.cfg.dt
        self.steps += round(t / h)
        after = np.array([self._position(g) for _, g in grains])
        d = after - before
        if self.periodic:
            d[:, 0] -= self.width * np.round(d[:, 0] / self.width)
        return np.hypot(d[:, 0], d[:, 1]) / np.array([g.r for _, g in grains])

    def _position(self, grain: _Grain) -> tuple[float, float]:
        px, py = grain.body.position
        if self.periodic:
            px = px % self.width
            if px >= self.width:
                px = 0.0
        return float(px), float(py)

    def grain_contacts(self, grain: _Grain) -> tuple[int, bool]:
        """Contacts of a dynamic disk, those of its ghost across the seam included."""
        contacts, floor = self.contacts(grain.body, grain.shape, grain.r)
        if grain.ghost is not None:
            pm = self.pm
            probe_body = pm.Body(body_type=pm.Body.KINEMATIC)
            px, py = grain.body.position
            probe_body.position = (px - self.width, py)
            probe = pm.Circle(probe_body, grain.r + self.cfg.contact_gap)
            probe.filter = pm.ShapeFilter(mask=_DYNAMIC)
            found = self.space.shape_query(probe)
            contacts += sum(1 for q in found if q.shape is not grain.ghost[2])
        return contacts, floor

    def _wrap_grain(self, i: int, grain: _Grain) -> None:
        """Wrap a dynamic disk into ``[0, L)``; its ghost goes with it or away."""
        before = grain.body.position
        self._wrap(grain.body)
        if grain.ghost is not None and grain.body.position != before:
            grain.ghost[0].position = grain.body.position
            grain.ghost[1].position = grain.body.position - (self.width, 0.0)
        self._update_ghost(i, grain)

    def _remove(self, i: int, grain: _Grain) -> None:
        self.space.remove(grain.body, grain.shape)
        if grain.ghost is not None:
            self.space.remove(*grain.ghost)
            grain.ghost = None
            del self.ghosted[i]

    def build(self) -> None:
        super().build()
        for shape in (self.floor, *self.walls):
            shape.filter = self._static_filter()

    def freeze(self, i: int, x: float, y: float, r: float) -> None:
        super().freeze(i, x, y, r)
        for shape in self.statics[i]:
            shape.filter = self._static_filter()

    def _static_filter(self) -> Any:
        return self.pm.ShapeFilter(categories=_STATIC)

    def _update_ghost(self, i: int, grain: _Grain) -> None:
        """Give a disk near the right seam its ghost at ``x - L`` (or take it away).

        The ghost is a rotating copy of the disk at ``x - L`` that collides with dynamic
        disks only, moves with the disk and turns with it: a non-rotating hinge body
        pinned to the disk's centre carries the ghost's centre at ``(-L, 0)``
        (two `pymunk.PivotJoint`), and a `pymunk.GearJoint` keeps the ghost's angle equal
        to the disk's. Hinge and ghost have no weight and ``_GHOST_MASS`` of the disk's
        mass and moment each.
        """
        if not self.periodic:
            return
        near = grain.body.position[0] > self.width - grain.r - 2.0 * self.rmax
        if near and grain.ghost is None:
            pm, body = self.pm, grain.body
            mass, moment = _GHOST_MASS * float(body.mass), _GHOST_MASS * float(body.moment)
            hinge = pm.Body(mass, math.inf)
            hinge.position = body.position
            ghost = pm.Body(mass, moment)
            ghost.position = body.position - (self.width, 0.0)
            ghost.angle = body.angle
            for b in (hinge, ghost):
                b.velocity = body.velocity
                b.velocity_func = _weightless
            ghost.angular_velocity = body.angular_velocity
            shape = pm.Circle(ghost, grain.r)
            self._material(shape)
            shape.filter = pm.ShapeFilter(categories=_GHOST, mask=_DYNAMIC)
            parts = (
                hinge, ghost, shape,
                pm.PivotJoint(body, hinge, (0.0, 0.0), (0.0, 0.0)),
                pm.PivotJoint(hinge, ghost, (-self.width, 0.0), (0.0, 0.0)),
                pm.GearJoint(body, ghost, 0.0, 1.0),
            )  # fmt: skip
            grain.ghost = parts
            self.space.add(*parts)
            self.ghosted[i] = grain
        elif not near and grain.ghost is not None:
            self.space.remove(*grain.ghost)
            grain.ghost = None
            del self.ghosted[i]

    def _run_band_to_rest(self, grain: _Grain) -> tuple[bool, int, float]:
        """Step until every dynamic disk is quiet and the new one is supported.

        Returns ``(settled, contacts, time)`` of the new disk (``max_time`` bounds it).
        """

        def fastest() -> float:
            top = 0.0
            for i, g in list(self.dynamic.items()):
                body = g.body
                if self.periodic:
                    self._wrap_grain(i, g)
                vx, vy = body.velocity
                top = max(top, math.hypot(vx, vy) + abs(body.angular_velocity) * g.r)
            return top

        return self._step_to_rest(fastest, lambda: self.grain_contacts(grain))


@dataclass(frozen=True)
class PymunkEngine:
    """Replay particle streams through pymunk (see the module docstring).

    Parameters
    ----------
    config : PymunkConfig
        The parameters of the replay.

    Examples
    --------
    >>> from porepack.psd import WeightedNormalPSD
    >>> from porepack.stream import ParticleStream
    >>> engine = PymunkEngine()
    >>> run = engine.replay(ParticleStream(1, WeightedNormalPSD(1.0, 0.2), 12.0), height=3.0)
    >>> run.packing.stop, int(run.unsettled.size)
    ('height', 0)
    """

    config: PymunkConfig = field(default_factory=PymunkConfig)

    @property
    def name(self) -> str:
        return "pymunk"

    @classmethod
    def from_params(cls, **params: Any) -> PymunkEngine:
        """An engine whose `PymunkConfig` has the given parameters (the rest default)."""
        return cls(config_from_params(PymunkConfig, params))

    def replay(
        self,
        stream: ParticleStream,
        *,
        height: float,
        max_grains: int | None = None,
    ) -> EngineRun:
        """Replay ``stream`` on its domain until a disk rests above ``height``."""
        strip = stream.domain
        if not isinstance(strip, Strip):
            raise InputError(
                "pymunk is a 2D engine and replays disks on a strip, not spheres in a "
                f"{strip.kind}; use a 3D engine for spheres"
            )
        strip.check_width(2.0 * stream.psd.rmax)
        replay = ReplayInput.of_stream(stream, height=height, max_grains=max_grains)
        return self._run(replay, strip)

    def replay_sequence(
        self,
        x: np.ndarray,
        r: np.ndarray,
        *,
        width: float,
        height: float,
        boundary: str = "periodic",
        max_grains: int | None = None,
    ) -> EngineRun:
        """Replay a given sequence of drop positions and radii (unit: the mean radius)."""
        strip = Strip(check_positive("width", width), boundary)  # type: ignore[arg-type]
        xs, rs, ties = check_sequence(x, r, width=strip.width)
        strip.check_width(2.0 * float(rs.max()))
        job = ReplayInput.of_sequence(xs, rs, ties, height=height, max_grains=max_grains)
        return self._run(job, strip)

    def _run(self, job: ReplayInput, strip: Strip) -> EngineRun:
        pm = require("pymunk")
        start_clock = time.perf_counter()
        cfg = self.config
        unit = job.unit
        collective = cfg.settle == "collective"
        scene = (_CollectiveScene if collective else _Scene)(
            cfg=cfg,
            width=strip.width / unit,
            periodic=strip.periodic,
            rmax=job.rmax / unit,
            pm=pm,
        )
        scene.build()
        trace = _Trace(start=start_clock, clock_every=_CLOCK_EVERY, dim=2)
        stop = replay_blocks(scene, trace, job)
        scene.finish(trace)
        packing = trace.packing(
            unit=unit, strip=strip, height=job.height, psd=job.psd, seed=job.seed, stop=stop
        )
        seconds = time.perf_counter() - start_clock
        warn_unsettled(
            trace.unsettled, packing.n, cfg.max_time, noun="disk", category=UnsettledDiskWarning
        )
        extra: dict[str, Any] = {}
        if isinstance(scene, _CollectiveScene):
            extra = {
                "max_dynamic": scene.max_dynamic,
                "frozen_by_depth": scene.frozen_by_depth,
            }
            if scene.hold_creep is not None:
                extra.update(
                    hold_grains=int(scene.hold_creep.size),
                    hold_creep_median=float(np.median(scene.hold_creep)),
                    hold_creep_max=float(scene.hold_creep.max()),
                )
        return engine_run(
            self.name, trace, packing, seconds, config=cfg, unit=unit, steps=scene.steps,
            removed=scene.removed,
            engine_info={"max_statics": scene.max_statics, "pymunk_version": str(pm.version)},
            rest_centres=trace.rest_centres(unit=unit, strip=strip) if collective else None,
            last_info=extra,
        )  # fmt: skip


@dataclass
class _Trace(ReplayTrace):
    """The trace of a disk replay, with where disks that moved after coming to rest ended.

    ``final`` maps a disk's index to its position at the end (scene units), for disks that
    moved on after their rest (collective settling).
    """

    final: dict[int, tuple[float, float]] = field(default_factory=dict)

    def packing(
        self, *, unit: float, strip: Strip, height: float, psd: Any, seed: int | None, stop: str
    ) -> Packing:
        """The pack in the stream's units (where each disk is at the end)."""
        end = self.rest()
        for i, xy in self.final.items():
            end[i] = xy
        xs, ys = end[:, 0], end[:, 1]
        x = xs * unit
        if strip.periodic:
            x = np.asarray(strip.wrap(x))
        return Packing(
            x=x,
            y=ys * unit,
            r=np.asarray(self.r),
            support=np.full((self.n, 2), NONE, dtype=np.int32),
            width=strip.width,
            height=height,
            boundary=strip.boundary,
            psd=psd,
            seed=seed,
            stop=stop,  # type: ignore[arg-type]
        )

    def rest_centres(self, *, unit: float, strip: Strip) -> np.ndarray:
        """Where each disk first came to rest, shape ``(n, 2)``, in the stream's units."""
        rest = self.rest()
        x = rest[:, 0] * unit
        if strip.periodic:
            x = np.asarray(strip.wrap(x))
        return np.column_stack((x, rest[:, 1] * unit)).reshape(self.n, 2)
