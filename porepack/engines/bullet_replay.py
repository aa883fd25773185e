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

import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from porepack.domain import Domain
from porepack.engines.grain_index import image_shifts, wrap_coordinate
from porepack.engines.replay import ReplayScene
from porepack.engines.replay_config import config_from_params
from porepack.engines.sphere_replay import (
    SphereReplayConfig,
    SphereReplayEngine,
    UnsettledSphereWarning,
)
from porepack.errors import InputError
from porepack.optional import require

__all__ = ["SETTLE_MODES", "BulletConfig", "BulletEngine", "UnsettledSphereWarning"]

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


@dataclass
class _Body:
    """A dynamic settled sphere (collective mode): its body ids, the sphere then its ghosts."""

    ids: list[int]
    offsets: list[tuple[float, ...]]


@dataclass(kw_only=True)
class _Scene(ReplayScene):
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
    frozen_late: int = 0
    max_bodies: int = 0
    shapes: dict[float, int] = field(default_factory=dict)
    # the drop: its body, where it is, its rest test
    moving: int = -1
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0)
    limit: float = 0.0
    anchor: tuple[float, float, float] = (0.0, 0.0, 0.0)
    dyn: list[int] = field(default_factory=list)
    anchors: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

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
        width = self.domain.width
        margin = 4.0 * self.rmax
        half = 0.5 * width + margin
        box = pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=[half, half, self.rmax], physicsClientId=cid
        )
        self.floor = int(
            pb.createMultiBody(
                0.0, box, basePosition=[0.5 * width, 0.5 * width, -self.rmax],
                useMaximalCoordinates=True, physicsClientId=cid,
            )
        )  # fmt: skip
        self._material(self.floor)

    def close(self) -> None:
        if self.cid >= 0:
            self.pb.disconnect(physicsClientId=self.cid)
            self.cid = -1

    def info(self) -> dict[str, Any]:
        return {
            "frozen_below_depth": self.frozen_late,
            "max_bodies": self.max_bodies,
            "pybullet_api_version": int(self.pb.getAPIVersion()),
        }

    @property
    def collective(self) -> bool:
        return self.cfg.settle == "collective"

    @property
    def hold_time(self) -> float:
        return float(self.cfg.hold_time) if self.collective else 0.0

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

    def _shifts(self, rows: list[int], reach: float) -> list[list[tuple[float, ...]]]:
        """The shifts of the copies (itself, then its ghosts) of each settled sphere of
        ``rows``: across every seam within ``r + reach`` of it."""
        index = self.index
        return image_shifts(self.domain, index.pos[rows, :2], index.rad[rows] + reach)

    # -- one sphere ------------------------------------------------------------------------

    def release(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """A dynamic sphere at ``centre``; the rest test anchors it and the dynamic pack."""
        cfg = self.cfg
        x, y, z = centre
        self.moving = self._body(r, x, y, z, r**3)
        self.dyn = list(self.dynamic)
        # on a pack that can respond the sphere rides on its creep: the pack's criterion
        self.limit = (cfg.rest_move if cfg.settle == "frozen" else cfg.pack_rest_move) * r
        self.anchor = (x, y, z)
        self.anchors = self.index.pos[self.dyn].copy()

    def _step(self) -> None:
        step, cid = self.pb.stepSimulation, self.cid
        for _ in range(self.cfg.substeps):
            step(physicsClientId=cid)
        self.steps += self.cfg.substeps

    def advance(self) -> None:
        self._step()
        self.centre = self.read()
        if self.dyn:
            self._sync(self.dyn)

    def advance_pack(self) -> None:
        self._step()
        self._sync(list(self.dynamic))

    def still(self) -> bool:
        """The sphere (and every dynamic sphere) stayed within its limit of its anchor; if
        not, the anchors move to where they are now."""
        index = self.index
        still = index.point_distance(self.centre, self.anchor) < self.limit
        if self.dyn:
            dyn = self.dyn
            moved = index.distance(index.pos[dyn], self.anchors)
            still = bool(np.all(moved < self.cfg.pack_rest_move * index.rad[dyn])) and still
        if not still:
            self.anchor = self.centre
            if self.dyn:
                self.anchors = index.pos[self.dyn].copy()
        return still

    def read(self) -> tuple[float, float, float]:
        pb = self.pb
        centre, orn = pb.getBasePositionAndOrientation(self.moving, physicsClientId=self.cid)
        return self._wrap(self.moving, centre, orn)

    def _wrap(self, body: int, centre: Any, orn: Any) -> tuple[float, float, float]:
        """Move a sphere whose centre left the box back by one period (velocity kept)."""
        px, py, pz = centre
        w = self.domain.width
        if 0.0 <= px < w and 0.0 <= py < w:
            return float(px), float(py), float(pz)
        pb, cid = self.pb, self.cid
        v, omega = pb.getBaseVelocity(body, physicsClientId=cid)
        nx, ny = wrap_coordinate(self.domain, px), wrap_coordinate(self.domain, py)
        pb.resetBasePositionAndOrientation(body, [nx, ny, pz], orn, physicsClientId=cid)
        pb.resetBaseVelocity(body, v, omega, physicsClientId=cid)
        return nx, ny, float(pz)

    def _sync(self, dyn: list[int]) -> None:
        """Collective mode: read the dynamic spheres into the index, move their ghosts."""
        pb, cid = self.pb, self.cid
        index = self.index
        get = pb.getBasePositionAndOrientation
        read = [get(self.dynamic[i].ids[0], physicsClientId=cid) for i in dyn]
        # where each sphere is, wrapped, gives the shifts of its ghosts; the wrap itself
        # and the ghosts' moves are then made sphere by sphere
        where = np.array([centre for centre, _ in read], dtype=float)
        where[:, :2] = np.asarray(self.domain.wrap(where[:, :2]))
        index.pos[dyn] = where
        shifts = self._shifts(dyn, 3.0 * self.rmax)
        for i, (centre, orn), offsets in zip(dyn, read, shifts, strict=True):
            b = self.dynamic[i]
            c = self._wrap(b.ids[0], centre, orn)
            if offsets != b.offsets:
                for ghost in b.ids[1:]:
                    pb.removeBody(ghost, physicsClientId=cid)
                b.ids[1:] = [
                    self._body(index.rad[i], c[0] + ox, c[1] + oy, c[2], 0.0)
                    for ox, oy in offsets[1:]
                ]
                b.offsets = offsets
            else:
                for ghost, (ox, oy) in zip(b.ids[1:], offsets[1:], strict=True):
                    pb.resetBasePositionAndOrientation(
                        ghost, [c[0] + ox, c[1] + oy, c[2]], orn, physicsClientId=cid
                    )

    def contacts(self) -> int:
        """Contacts of the sphere (floor included): contact points within ``contact_gap``.

        Points with the same body and nearly the same normal are one contact (a batch of
        static spheres is one body).
        """
        points = self.pb.getContactPoints(bodyA=self.moving, physicsClientId=self.cid)
        seen = {
            (p[2], *(round(float(c), 1) for c in p[7]))
            for p in points
            if p[8] < self.cfg.contact_gap
        }
        return len(seen)

    # -- settled spheres ---------------------------------------------------------------------

    def keep(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """Add settled sphere ``i`` (static, or dynamic in collective mode) with its ghosts."""
        x, y, z = centre
        index = self.index
        index.store(i, centre, r)
        body, self.moving = self.moving, -1
        if self.collective:
            (offsets,) = self._shifts([i], 3.0 * self.rmax)
            ids = [body] + [self._body(r, x + ox, y + oy, z, 0.0) for ox, oy in offsets[1:]]
            self.dynamic[i] = _Body(ids, offsets)
            self._freeze_deep()
        else:
            self._make_static(i, body)
        self.drop_buried(self.cfg.band_depth)
        bodies = len(self.open_ids) + len(self.batches) + 1
        bodies += sum(len(b.ids) for b in self.dynamic.values())
        self.max_bodies = max(self.max_bodies, bodies)

    def dynamic_keys(self) -> list[int]:
        return list(self.dynamic)

    def _make_static(self, i: int, body: int = -1) -> None:
        """Sphere ``i`` becomes static: first alone, then in a compound of `_BATCH` shapes.

        ``body``, if given, is the sphere's dynamic body, made static where it is (mass 0,
        at rest): cheaper than a new body, which costs pybullet about 0.5 ms.
        """
        x, y, z = (float(v) for v in self.index.pos[i])
        r = float(self.index.rad[i])
        (offsets,) = self._shifts([i], _GHOST_REACH * self.rmax)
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
        members = self.open_members
        shifts = self._shifts(members, _GHOST_REACH * self.rmax)
        for i, offsets in zip(members, shifts, strict=True):
            x, y, z = (float(v) for v in self.index.pos[i])
            r = float(self.index.rad[i])
            top = max(top, z + r)
            for ox, oy in offsets:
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
        self.index.push(top, body)
        self.open_ids, self.open_members = [], []

    def _freeze_deep(self) -> None:
        """Collective mode: make dynamic spheres below the freeze depth static."""
        index = self.index
        limit = index.below_surface(self.cfg.freeze_depth)
        deep = [i for i in self.dynamic if index.pos[i, 2] + index.rad[i] < limit]
        for i in deep:
            for body in self.dynamic.pop(i).ids:
                self.pb.removeBody(body, physicsClientId=self.cid)
            self._make_static(i)
            self.frozen_late += 1

    def remove_buried(self, key: int) -> int:
        """Remove a batch whose highest top lies below the band; the spheres it held."""
        self.pb.removeBody(key, physicsClientId=self.cid)
        members = self.batches.pop(key)
        for i in members:
            self.index.discard(i)
        return len(members)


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

    @classmethod
    def from_params(cls, **params: Any) -> BulletEngine:
        """An engine whose `BulletConfig` has the given parameters (the rest default)."""
        return cls(config_from_params(BulletConfig, params))

    def make_scene(self, domain: Domain, rmax: float) -> ReplayScene:
        return _Scene(cfg=self.config, domain=domain, rmax=rmax, pb=require("pybullet"))
