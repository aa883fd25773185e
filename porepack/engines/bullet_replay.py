"""The Bullet engine: the same sphere stream settled by rigid-body mechanics (pybullet).

Only the sphere in motion is dynamic (with ``settle="frozen"``, the default). Every settled
sphere is static, and a settled sphere within ``r + 1.25 r_max`` of a seam also gets
static ghost copies shifted by ``+-L`` in x, in y and at the corners, so the moving sphere
meets the far side across every seam; the moving sphere is wrapped back into ``[0, L)^2``
whenever its centre leaves it (checked every ``dt``). The floor is a static box whose top
face is ``z = 0``. pybullet runs in ``DIRECT`` mode, one physics client per replay, every
body in maximal coordinates.

Each sphere starts just above the first contact under its ``(x, y)``: the centre height
where the native rule's vertical fall first touches a settled sphere (or the floor) is
computed exactly from the settled spheres near the drop point, and the sphere is released
``start_gap`` radii above it, at rest. It settles under gravity with friction, rolling
friction and moderate damping, and it is at rest once its centre has stayed within
``rest_move`` radii of one point for ``rest_time`` (a displacement criterion: Bullet's
stiff contacts leave a resting sphere jittering at speeds of ``1e-3``, so a speed
threshold never fires). It is then frozen where it stopped: its body is made static in
place (mass 0) and its ghosts are added. A sphere not at rest after ``max_time`` is frozen
where it is and counted as unsettled (`UnsettledSphereWarning`); the replay never hangs.

Static spheres and their ghosts are merged into compound bodies of at most 16 shapes
(pybullet's step costs about 0.2 us per body in the world, static or not). The band: a
compound whose highest top lies more than ``band_depth`` largest diameters below the
lowest column top of the surface is removed from the scene (the positions are kept in the
result), so the number of bodies, and the cost of a step, stay flat as the pack grows.

Units: the scene works in units of the mean radius ``rbar`` with ``g = 1``; every
parameter of `BulletConfig` is dimensionless (``docs/engine3d-design.md``).

Collective settling (``settle="collective"``): settled spheres stay dynamic, so each new
sphere lands on a pack that can respond; a dynamic sphere whose top lies more than
``freeze_depth`` largest diameters below the lowest column top is frozen. A new sphere is
at rest when it and every dynamic sphere have stayed within ``pack_rest_move`` radii of one
point for ``rest_time``. Ghosts of dynamic spheres are static copies moved to follow their
sphere every ``dt``: across a seam each of two dynamic spheres meets the other's ghost,
held still for one ``dt``. `EngineRun.rest_centres` holds each sphere's centre when it
first came to rest.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from porepack.domain import Box
from porepack.engines.base import EngineRun
from porepack.engines.replay import (
    ReplayInput,
    ReplayTrace,
    config_from_params,
    pop_buried,
    replay_blocks,
    warn_unsettled,
)
from porepack.engines.sphere_index import SphereIndex, moved, wrap_point
from porepack.engines.sphere_replay import (
    SphereReplayConfig,
    SphereReplayEngine,
    UnsettledSphereWarning,
    finish_run,
)
from porepack.errors import InputError
from porepack.optional import require

__all__ = ["SETTLE_MODES", "BulletConfig", "BulletEngine", "UnsettledSphereWarning"]

#: The run records its wall-clock time after every this many spheres (``info["clock"]``).
_CLOCK_EVERY = 500
#: Settled static spheres (with their ghosts) are merged into compound bodies of at most
#: this many spheres: pybullet's step costs about 0.2 us per body in the world, static or
#: not, and ``createCollisionShapeArray`` keeps only the first 16 shapes of a compound.
_BATCH = 16
#: A static sphere gets ghosts across a seam within ``r + _GHOST_REACH r_max`` of it (the
#: moving sphere's centre is inside the box, give or take one ``dt`` of motion).
_GHOST_REACH = 1.25
#: Bullet's contact breaking threshold, in units of ``rbar``: contacts are generated this
#: far before the surfaces touch, which keeps impacts from sinking in.
_CONTACT_THRESHOLD = 0.05

Settle = Literal["frozen", "collective"]
#: The settling modes: settled spheres frozen, or dynamic above the freeze depth.
SETTLE_MODES: tuple[str, ...] = ("frozen", "collective")


@dataclass(frozen=True, kw_only=True)
class BulletConfig(SphereReplayConfig):
    """Parameters of the Bullet replay, in units of the mean radius ``rbar`` and ``g = 1``.

    Lengths are in units of ``rbar``, times in units of ``sqrt(rbar / g)``. The defaults
    were measured (``docs/validation.md``, ``docs/benchmarks.md``).

    Parameters
    ----------
    friction : float
        Coulomb coefficient of every contact, in ``[0, 10]`` (Bullet multiplies the two
        bodies' values and clamps the product at 10, so each body gets ``sqrt(friction)``).
    rolling_friction : float
        Rolling resistance of every contact, a length in units of ``rbar``: the contact
        resists a rolling torque up to ``rolling_friction`` times the normal force. It is
        what brings a rolling sphere to rest. Spinning friction is the same.
    damping : float
        Velocity decay rate ``gamma``: linear and angular velocity decay as
        ``exp(-gamma t)``. Strong damping caps the speed at ``g / gamma`` and makes
        spheres creep; it is kept moderate.
    dt : float
        Time between two rest checks; split into ``substeps`` Bullet steps.
    substeps : int
        Bullet steps per ``dt``.
    iterations : int
        Solver iterations per Bullet step.
    erp : float
        Fraction of a penetration the solver corrects per step, in ``(0, 1]``; Bullet's
        default 0.2 leaves a resting sphere sunk by about ``g h^2 / erp`` (``h`` the step).
    rest_move : float
        A sphere is still while its centre stays within this many radii of one point.
    rest_time : float
        It is at rest once it has been still this long.
    max_time : float
        A sphere not at rest after this long is frozen where it is and counted unsettled.
    start_gap : float
        Release height above the first contact, in units of the sphere's radius.
    contact_gap : float
        A body within this distance (units of ``rbar``) counts as a contact at rest.
    band_depth : float
        Static spheres whose top is more than this many largest diameters below the lowest
        column top of the surface are removed from the scene; ``inf`` keeps all.
    settle : {"frozen", "collective"}
        Settled spheres frozen (default), or dynamic above ``freeze_depth``.
    freeze_depth : float
        Collective settling: dynamic spheres whose top is more than this many largest
        diameters below the lowest column top are frozen. Must be below ``band_depth``.
    pack_rest_move : float
        Collective settling: a drop ends once every dynamic sphere has stayed within this
        many radii of one point for ``rest_time``.
    hold_time : float
        Collective settling: after the last drop the spheres still dynamic are stepped this
        much longer with nothing dropped, and how far they move meanwhile (the creep of a
        pile at rest, in radii) is reported in ``info`` (``hold_creep_median``,
        ``hold_creep_max``); 0 (default) skips it. Ignored in frozen mode.
    """

    friction: float = 1.0
    rolling_friction: float = 0.01
    damping: float = 0.5
    dt: float = 0.1
    substeps: int = 2
    iterations: int = 10
    erp: float = 0.5
    rest_move: float = 3e-3
    rest_time: float = 1.0
    max_time: float = 100.0
    start_gap: float = 1e-3
    contact_gap: float = 1e-2
    band_depth: float = 2.0
    settle: Settle = "frozen"
    freeze_depth: float = 1.0
    pack_rest_move: float = 0.01
    hold_time: float = 0.0

    engine = "bullet"
    inf_as_none = ("band_depth",)

    def __post_init__(self) -> None:
        self.check_common()
        check = self.check
        finite = math.isfinite
        check("erp", lambda v: 0 < v <= 1, "give an erp in (0, 1]")
        check("freeze_depth", lambda v: finite(v) and v > 0, "give a finite freeze depth > 0")
        check("pack_rest_move", lambda v: finite(v) and v > 0, "give a pack rest move > 0")
        check("hold_time", lambda v: finite(v) and v >= 0, "give a finite hold time >= 0")
        self.check_counts("iterations")
        if self.settle not in SETTLE_MODES:
            raise InputError(
                f"bullet parameter settle = {self.settle!r} is invalid; use one of "
                f"{', '.join(SETTLE_MODES)}"
            )
        self.check_max_time()
        if self.settle == "collective" and not self.freeze_depth < self.band_depth:
            raise InputError(
                f"bullet parameter freeze_depth = {self.freeze_depth!r} is not below "
                f"band_depth = {self.band_depth!r}; give freeze_depth < band_depth"
            )


def _offsets(x: float, y: float, reach: float, width: float) -> list[tuple[float, float]]:
    """Shifts of a sphere's copies: itself, then its ghosts across the seams within reach."""
    ox = [0.0] + ([width] if x < reach else []) + ([-width] if x > width - reach else [])
    oy = [0.0] + ([width] if y < reach else []) + ([-width] if y > width - reach else [])
    return [(a, b) for a in ox for b in oy]


@dataclass
class _Body:
    """A dynamic settled sphere (collective mode): its body ids, the sphere then its ghosts."""

    ids: list[int]
    offsets: list[tuple[float, float]]


@dataclass(kw_only=True)
class _Scene(SphereIndex):
    """The pybullet world of one replay and everything that changes while it runs."""

    cfg: BulletConfig
    pb: Any
    cid: int = -1
    floor: int = -1
    body_friction: float = 0.0
    body_rolling: float = 0.0
    lin_damping: float = 0.0
    dynamic: dict[int, _Body] = field(default_factory=dict)
    open_ids: list[int] = field(default_factory=list)
    open_members: list[int] = field(default_factory=list)
    batches: dict[int, list[int]] = field(default_factory=dict)
    steps: int = 0
    removed: int = 0
    frozen_late: int = 0
    max_bodies: int = 0
    shapes: dict[float, int] = field(default_factory=dict)
    moving: int = -1

    def build(self) -> None:
        pb, cfg = self.pb, self.cfg
        self.cid = int(pb.connect(pb.DIRECT))
        cid = self.cid
        pb.setGravity(0.0, 0.0, -1.0, physicsClientId=cid)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=cfg.dt / cfg.substeps,
            numSubSteps=1,
            numSolverIterations=int(cfg.iterations),
            erp=float(cfg.erp),
            contactERP=float(cfg.erp),
            contactBreakingThreshold=_CONTACT_THRESHOLD,
            deterministicOverlappingPairs=1,
            physicsClientId=cid,
        )
        self.body_friction = math.sqrt(float(cfg.friction))
        mu = max(self.body_friction, 1e-12)
        # Bullet combines rolling friction as rf_a mu_b + rf_b mu_a
        self.body_rolling = float(cfg.rolling_friction) / (2.0 * mu)
        self.lin_damping = 1.0 - math.exp(-float(cfg.damping))
        margin = 4.0 * self.rmax
        half = 0.5 * self.width + margin
        box = pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=[half, half, self.rmax], physicsClientId=cid
        )
        self.floor = int(
            pb.createMultiBody(
                0.0, box, basePosition=[0.5 * self.width, 0.5 * self.width, -self.rmax],
                useMaximalCoordinates=True, physicsClientId=cid,
            )
        )  # fmt: skip
        self._material(self.floor)
        self.setup_columns()

    def close(self) -> None:
        if self.cid >= 0:
            self.pb.disconnect(physicsClientId=self.cid)
            self.cid = -1

    def _material(self, body: int) -> None:
        self.pb.changeDynamics(
            body, -1, lateralFriction=self.body_friction, rollingFriction=self.body_rolling,
            spinningFriction=self.body_rolling, restitution=0.0,
            linearDamping=self.lin_damping, angularDamping=self.lin_damping,
            physicsClientId=self.cid,
        )  # fmt: skip

    def _shape(self, r: float) -> int:
        shape = self.shapes.get(r)
        if shape is None:
            shape = int(
                self.pb.createCollisionShape(
                    self.pb.GEOM_SPHERE, radius=r, physicsClientId=self.cid
                )
            )
            self.shapes[r] = shape
        return shape

    def _body(self, r: float, x: float, y: float, z: float, mass: float) -> int:
        body = int(
            self.pb.createMultiBody(
                mass, self._shape(r), basePosition=[x, y, z], useMaximalCoordinates=True,
                physicsClientId=self.cid,
            )
        )  # fmt: skip
        self._material(body)
        return body

    # -- one sphere ------------------------------------------------------------------------

    def settle(
        self, x: float, y: float, r: float
    ) -> tuple[tuple[float, float, float], int, bool, float]:
        """Drop one sphere and run it to rest; returns ``(centre, contacts, settled, time)``.

        The sphere's body stays in the world (``moving``) until `add` settles it.
        """
        pb, cfg, cid = self.pb, self.cfg, self.cid
        z = self.start_height(x, y, r) + cfg.start_gap * r
        body = self._body(r, x, y, z, r**3)
        dyn = list(self.dynamic)
        step = pb.stepSimulation
        get_pos = pb.getBasePositionAndOrientation
        # on a pack that can respond the sphere rides on its creep: the pack's criterion
        limit = (cfg.rest_move if cfg.settle == "frozen" else cfg.pack_rest_move) * r
        anchor = (x, y, z)
        anchors = {i: tuple(self.pos[i]) for i in dyn}
        quiet = 0.0
        t = 0.0
        settled = False
        sub = range(cfg.substeps)
        while t < cfg.max_time:
            for _ in sub:
                step(physicsClientId=cid)
            t += cfg.dt
            self.steps += cfg.substeps
            centre, orn = get_pos(body, physicsClientId=cid)
            centre = self._wrap(body, centre, orn)
            still = moved(centre, anchor, self.width) < limit
            if dyn:
                still = self._sync(dyn, anchors) and still
            if still:
                quiet += cfg.dt
                if quiet >= cfg.rest_time:
                    settled = True
                    break
            else:
                quiet = 0.0
                anchor = centre
                if dyn:
                    anchors = {i: tuple(self.pos[i]) for i in dyn}
        contacts = self._contacts(body)
        centre, orn = get_pos(body, physicsClientId=cid)
        centre = self._wrap(body, centre, orn)
        self.moving = body
        return centre, contacts, settled, t

    def place(
        self, i: int, point: tuple[float, ...], r: float
    ) -> tuple[tuple[float, ...], int, bool, float]:
        """Drop sphere ``i`` at ``point = (x, y)``, run it to rest and add it to the pack.

        Returns ``(centre, contacts, settled, time)``.
        """
        x, y = point
        centre, contacts, settled, t = self.settle(x, y, r)
        self.add(i, centre, r)
        return centre, contacts, settled, t

    def after_drop(self, trace: ReplayTrace) -> None:
        """Work once the drop is recorded (none: `add` did it all)."""
        return

    def _wrap(self, body: int, centre: Any, orn: Any) -> tuple[float, float, float]:
        """Move a sphere whose centre left the box back by one period (velocity kept)."""
        px, py, pz = centre
        w = self.width
        if 0.0 <= px < w and 0.0 <= py < w:
            return float(px), float(py), float(pz)
        pb, cid = self.pb, self.cid
        v, omega = pb.getBaseVelocity(body, physicsClientId=cid)
        nx, ny = wrap_point(px, w), wrap_point(py, w)
        pb.resetBasePositionAndOrientation(body, [nx, ny, pz], orn, physicsClientId=cid)
        pb.resetBaseVelocity(body, v, omega, physicsClientId=cid)
        return nx, ny, float(pz)

    def _sync(self, dyn: list[int], anchors: dict[int, tuple[float, ...]]) -> bool:
        """Collective mode: read the dynamic spheres, move their ghosts; True if all still."""
        pb, cid, w = self.pb, self.cid, self.width
        still = True
        for i in dyn:
            b = self.dynamic[i]
            centre, orn = pb.getBasePositionAndOrientation(b.ids[0], physicsClientId=cid)
            c = self._wrap(b.ids[0], centre, orn)
            self.pos[i] = c
            if moved(c, anchors[i], w) >= self.cfg.pack_rest_move * self.rad[i]:
                still = False
            offsets = _offsets(c[0], c[1], self.rad[i] + 3.0 * self.rmax, w)
            if offsets != b.offsets:
                for ghost in b.ids[1:]:
                    pb.removeBody(ghost, physicsClientId=cid)
                b.ids[1:] = [
                    self._body(self.rad[i], c[0] + ox, c[1] + oy, c[2], 0.0)
                    for ox, oy in offsets[1:]
                ]
                b.offsets = offsets
            else:
                for ghost, (ox, oy) in zip(b.ids[1:], offsets[1:], strict=True):
                    pb.resetBasePositionAndOrientation(
                        ghost, [c[0] + ox, c[1] + oy, c[2]], orn, physicsClientId=cid
                    )
        return still

    def hold(self, duration: float) -> np.ndarray:
        """Step the dynamic spheres ``duration`` longer with nothing dropped (their ghosts
        following them); returns how far each moved meanwhile, in radii (minimum image)."""
        dyn = list(self.dynamic)
        before = self.pos[dyn].copy()
        t = 0.0
        while t < duration:
            for _ in range(self.cfg.substeps):
                self.pb.stepSimulation(physicsClientId=self.cid)
            self.steps += self.cfg.substeps
            self._sync(dyn, {i: tuple(self.pos[i]) for i in dyn})
            t += self.cfg.dt
        d = self.pos[dyn] - before
        d[:, :2] -= self.width * np.round(d[:, :2] / self.width)
        return np.sqrt((d * d).sum(axis=1)) / self.rad[dyn]

    def _contacts(self, body: int) -> int:
        """Contacts of the sphere (floor included): contact points within ``contact_gap``.

        Points with the same body and nearly the same normal are one contact (a batch of
        static spheres is one body).
        """
        points = self.pb.getContactPoints(bodyA=body, physicsClientId=self.cid)
        seen = {
            (p[2], *(round(float(c), 1) for c in p[7]))
            for p in points
            if p[8] < self.cfg.contact_gap
        }
        return len(seen)

    # -- settled spheres ---------------------------------------------------------------------

    def add(self, i: int, centre: tuple[float, float, float], r: float) -> None:
        """Add settled sphere ``i`` (static, or dynamic in collective mode) with its ghosts."""
        x, y, z = centre
        self.store(i, centre, r)
        body, self.moving = self.moving, -1
        if self.cfg.settle == "collective":
            offsets = _offsets(x, y, r + 3.0 * self.rmax, self.width)
            ids = [body] + [self._body(r, x + ox, y + oy, z, 0.0) for ox, oy in offsets[1:]]
            self.dynamic[i] = _Body(ids, offsets)
            self._rebin()
            self._freeze_deep()
        else:
            self._make_static(i, body)
        self._drop_buried()
        bodies = len(self.open_ids) + len(self.batches) + 1
        bodies += sum(len(b.ids) for b in self.dynamic.values())
        self.max_bodies = max(self.max_bodies, bodies)

    def _make_static(self, i: int, body: int = -1) -> None:
        """Sphere ``i`` becomes static: first alone, then in a compound of `_BATCH` shapes.

        ``body``, if given, is the sphere's dynamic body, made static where it is (mass 0,
        at rest): cheaper than a new body, which costs pybullet about 0.5 ms.
        """
        x, y, z = (float(v) for v in self.pos[i])
        r = float(self.rad[i])
        offsets = _offsets(x, y, r + _GHOST_REACH * self.rmax, self.width)
        if len(self.open_ids) + len(offsets) > _BATCH:
            self._close_batch()
        if body >= 0:
            pb, cid = self.pb, self.cid
            pb.changeDynamics(body, -1, mass=0.0, physicsClientId=cid)
            pb.resetBasePositionAndOrientation(body, [x, y, z], [0, 0, 0, 1], physicsClientId=cid)
            pb.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=cid)
            self.open_ids.append(body)
        else:
            self.open_ids.append(self._body(r, x, y, z, 0.0))
        self.open_ids += [self._body(r, x + ox, y + oy, z, 0.0) for ox, oy in offsets[1:]]
        self.open_members.append(i)

    def _close_batch(self) -> None:
        """Replace the open spheres (and their ghosts) by one compound static body."""
        pb, cid = self.pb, self.cid
        radii: list[float] = []
        where: list[list[float]] = []
        top = -math.inf
        for i in self.open_members:
            x, y, z = (float(v) for v in self.pos[i])
            r = float(self.rad[i])
            top = max(top, z + r)
            for ox, oy in _offsets(x, y, r + _GHOST_REACH * self.rmax, self.width):
                radii.append(r)
                where.append([x + ox, y + oy, z])
        shape = pb.createCollisionShapeArray(
            [pb.GEOM_SPHERE] * len(radii), radii=radii, collisionFramePositions=where,
            physicsClientId=cid,
        )  # fmt: skip
        body = int(
            pb.createMultiBody(
                0.0, shape, basePosition=[0.0, 0.0, 0.0], useMaximalCoordinates=True,
                physicsClientId=cid,
            )
        )  # fmt: skip
        self._material(body)
        for old in self.open_ids:
            pb.removeBody(old, physicsClientId=cid)
        self.batches[body] = list(self.open_members)
        heapq.heappush(self.heap, (top, body))
        self.open_ids, self.open_members = [], []

    def _rebin(self) -> None:
        """Collective mode: move dynamic spheres to the cells they now lie in."""
        for i in self.dynamic:
            new = self._cell(self.pos[i, 0], self.pos[i, 1])
            if i not in self.cells.get(new, ()):
                for members in self.cells.values():
                    members.discard(i)
                self.cells.setdefault(new, set()).add(i)

    def _freeze_deep(self) -> None:
        """Collective mode: make dynamic spheres below the freeze depth static."""
        limit = float(self.coltop.min()) - self.cfg.freeze_depth * 2.0 * self.rmax
        deep = [i for i in self.dynamic if self.pos[i, 2] + self.rad[i] < limit]
        for i in deep:
            for body in self.dynamic.pop(i).ids:
                self.pb.removeBody(body, physicsClientId=self.cid)
            self._make_static(i)
            self.frozen_late += 1

    def _drop_buried(self) -> None:
        """Remove the batches whose highest top lies below the band."""
        for body in pop_buried(self.heap, self.coltop, self.cfg.band_depth, self.rmax):
            self.pb.removeBody(body, physicsClientId=self.cid)
            for i in self.batches.pop(body):
                self.cells[self._cell(self.pos[i, 0], self.pos[i, 1])].discard(i)
                self.removed += 1


@dataclass(frozen=True)
class BulletEngine(SphereReplayEngine):
    """Replay sphere streams through Bullet (see the module docstring).

    Parameters
    ----------
    config : BulletConfig
        The parameters of the replay.

    Examples
    --------
    >>> from porepack.domain import Box
    >>> from porepack.psd import WeightedNormalPSD
    >>> from porepack.stream import ParticleStream
    >>> stream = ParticleStream(1, WeightedNormalPSD(1.0, 0.2, weight_exponent=3), Box(12.0))
    >>> run = BulletEngine().replay(stream, height=2.0)
    >>> run.packing.stop, run.packing.dim, int(run.unsettled.size)
    ('height', 3, 0)
    """

    config: BulletConfig = field(default_factory=BulletConfig)

    @property
    def name(self) -> str:
        return "bullet"

    @classmethod
    def from_params(cls, **params: Any) -> BulletEngine:
        """An engine whose `BulletConfig` has the given parameters (the rest default)."""
        return cls(config_from_params(BulletConfig, params))

    def _run(self, job: ReplayInput, box: Box) -> EngineRun:
        pb = require("pybullet")
        start_clock = time.perf_counter()
        cfg = self.config
        unit = job.unit
        scene = _Scene(cfg=cfg, width=box.width / unit, rmax=job.rmax / unit, pb=pb)
        scene.build()
        trace = ReplayTrace(start=start_clock, clock_every=_CLOCK_EVERY, dim=3)
        hold: dict[str, Any] = {}
        try:
            stop = replay_blocks(scene, trace, job)
            if cfg.settle == "collective" and cfg.hold_time > 0.0 and scene.dynamic:
                creep = scene.hold(float(cfg.hold_time))
                hold = {
                    "hold_grains": int(creep.size),
                    "hold_creep_median": float(np.median(creep)),
                    "hold_creep_max": float(creep.max()),
                }
        finally:
            scene.close()
        warn_unsettled(
            trace.unsettled, trace.n, cfg.max_time, noun="sphere",
            category=UnsettledSphereWarning,
        )  # fmt: skip
        return finish_run(
            self.name, cfg, job, box, trace, scene, stop, start_clock,
            engine_info={
                "frozen_below_depth": scene.frozen_late,
                "max_bodies": scene.max_bodies,
                "pybullet_api_version": int(pb.getAPIVersion()),
                **hold,
            },
            rest_centres=trace.rest() * unit if cfg.settle == "collective" else None,
        )  # fmt: skip
