"""The MuJoCo engine: the same sphere stream settled by rigid-body mechanics (mujoco).

The design is ``docs/engine3d-mujoco.md``. The model is compiled once: a floor plane, a
pool of static sphere geoms on the world body and one free body, the moving sphere. Only
the sphere in motion is dynamic; settled spheres are kept in a column index
(`porepack.engines.grain_index`) and the pool holds, at their minimum image, the settled
spheres within reach of the point it was loaded around (the window). The pool is reloaded
whenever the moving sphere has moved ``_MARGIN`` from that point or was wrapped back
into ``[0, L)^2``, so spheres across a seam or a corner are met without ghost copies.
The midphase is disabled: the world body's bounding-volume tree is built at compile time
and would miss moved pool geoms.

Each sphere starts ``start_gap`` radii above the exact first contact under its
``(x, y)``, settles under gravity with friction, rolling friction (``condim = 6``) and
damping, and is at rest once its centre has stayed within ``rest_move`` radii of one point
for ``rest_time``; a sphere not at rest after ``max_time`` stays where it is and is
counted (`UnsettledSphereWarning`). A settled sphere whose top lies more than
``band_depth`` largest diameters below the lowest column top leaves the index.

Units: the scene works in units of the mean radius ``rbar`` with ``g = 1``; every parameter
of `MujocoConfig` is dimensionless.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porepack.checks import check_integer
from porepack.domain import Domain
from porepack.engines.grain_index import wrap_coordinate
from porepack.engines.replay import ReplayScene
from porepack.engines.replay_config import config_from_params
from porepack.engines.sphere_replay import SphereReplayConfig, SphereReplayEngine
from porepack.errors import InputError
from porepack.optional import require

__all__ = ["CONES", "SOLIMP", "MujocoConfig", "MujocoEngine"]

#: The pool is reloaded once the moving sphere is this far (rbar) from where it was loaded.
_MARGIN = 0.5
#: Extra reach of the pool beyond ``r + r_j + _MARGIN``: the motion allowed between checks.
_SKIN = 0.5
#: A window's candidates are gathered once for this much travel (rbar).
_TRAVEL = 2.0
#: Slots of the first model; it is recompiled with more when a window needs them.
_FIRST_POOL = 64
#: ``solimp`` of every contact: impedance 0.95 rising to 0.99 over a penetration of 0.001.
SOLIMP = (0.95, 0.99, 0.001)
#: MuJoCo's friction cones.
CONES: tuple[str, ...] = ("elliptic", "pyramidal")
#: Where unused pool slots sit (they collide with nothing anyway).
_PARKED = -1.0e4


@dataclass(frozen=True, kw_only=True)
class MujocoConfig(SphereReplayConfig):
    """Parameters of the MuJoCo replay, in units of the mean radius ``rbar`` and ``g = 1``.

    Lengths are in units of ``rbar``, times in units of ``sqrt(rbar / g)``. The defaults
    were measured (``docs/benchmarks.md``, ``docs/validation.md``).

    Parameters
    ----------
    friction : float
        Coulomb coefficient of every contact, in ``[0, 10]``.
    rolling_friction : float
        Rolling (and torsional) resistance of every contact, a length in units of
        ``rbar``: the contact resists a rolling torque up to ``rolling_friction`` times
        its normal force. It is what brings a rolling sphere to rest.
    damping : float
        Velocity decay rate ``gamma``: linear and angular velocities decay as
        ``exp(-gamma t)`` (``dof_damping`` scaled by the mass and the inertia).
    dt : float
        Time between two rest checks; split into ``substeps`` MuJoCo steps.
    substeps : int
        MuJoCo steps per ``dt``.
    contact_time : float
        Time constant of the soft contacts (``solref``); at least two MuJoCo steps.
    noslip_iterations : int
        Iterations of MuJoCo's no-slip post-solver (0: off).
    cone : {"elliptic", "pyramidal"}
        MuJoCo's friction cone.
    rest_move : float
        A sphere is still while its centre stays within this many radii of one point.
    rest_time : float
        It is at rest once it has been still this long.
    max_time : float
        A sphere not at rest after this long stays where it is and is counted unsettled.
    start_gap : float
        Release height above the first contact, in units of the sphere's radius.
    contact_gap : float
        A geom within this distance (units of ``rbar``) counts as a contact at rest.
    band_depth : float
        Settled spheres whose top is more than this many largest diameters below the
        lowest column top of the surface leave the scene; ``inf`` keeps all.
    """

    friction: float = 1.0
    rolling_friction: float = 0.01
    damping: float = 0.5
    dt: float = 0.2
    substeps: int = 4
    contact_time: float = 0.1
    noslip_iterations: int = 0
    cone: str = "elliptic"
    rest_move: float = 3e-3
    rest_time: float = 1.0
    max_time: float = 100.0
    start_gap: float = 1e-3
    contact_gap: float = 1e-2
    band_depth: float = 2.0

    engine = "mujoco"
    inf_as_none = ("band_depth",)

    def __post_init__(self) -> None:
        self.check_common()
        finite = math.isfinite
        self.check("contact_time", lambda v: finite(v) and v > 0, "give a contact time > 0")
        check_integer("mujoco parameter noslip_iterations", self.noslip_iterations, low=0)
        if self.cone not in CONES:
            raise InputError(
                f"mujoco parameter cone = {self.cone!r} is invalid; use one of {', '.join(CONES)}"
            )
        self.check_max_time()
        step = self.dt / self.substeps
        if self.contact_time < 2.0 * step:
            raise InputError(
                f"mujoco parameter contact_time = {self.contact_time!r} is shorter than two "
                f"steps (2 dt / substeps = {2.0 * step:g}); give a longer contact_time or "
                "more substeps"
            )


def _model_xml(cfg: MujocoConfig, slots: int) -> str:
    """The MJCF of the scene: floor, ``slots`` parked pool spheres, the moving sphere."""
    h = cfg.dt / cfg.substeps
    rf = cfg.rolling_friction
    pool = "\n".join(
        f'<geom type="sphere" size="1" pos="0 0 {_PARKED - 3.0 * k:.1f}" contype="0" '
        'conaffinity="0"/>'
        for k in range(slots)
    )
    return f"""<mujoco model="porepack-replay">
<option timestep="{h!r}" gravity="0 0 -1" integrator="Euler" cone="{cfg.cone}"
 noslip_iterations="{int(cfg.noslip_iterations)}"><flag midphase="disable"/></option>
<default><geom condim="6" friction="{cfg.friction!r} {rf!r} {rf!r}"
 solref="{cfg.contact_time!r} 1" solimp="{" ".join(map(repr, SOLIMP))}"/></default>
<worldbody>
<geom name="floor" type="plane" size="0 0 1"/>
{pool}
<body name="moving"><freejoint/><geom name="moving" type="sphere" size="1" mass="1"/></body>
</worldbody>
</mujoco>"""


@dataclass(kw_only=True)
class _Scene(ReplayScene):
    """The MuJoCo model of one replay and everything that changes while it runs."""

    cfg: MujocoConfig
    mj: Any
    model: Any = None
    data: Any = None
    slots: int = 0
    first_slot: int = 1
    moving_geom: int = -1
    floor_geom: int = 0
    loaded: int = 0
    window: tuple[float, float, float] = (0.0, 0.0, 0.0)
    # every settled sphere by 3D cell (columns cut into cubes): the windows' source
    layers: dict[tuple[int, int, int], list[int]] = field(default_factory=dict)
    cand_at: tuple[float, float, float] = (0.0, 0.0, 0.0)
    cand_pos: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    cand_rad: np.ndarray = field(default_factory=lambda: np.zeros(0))
    radius: float = 1.0
    reloads: int = 0
    window_misses: int = 0
    max_loaded: int = 0
    recompiles: int = 0
    # the drop: where it is and the anchor of its rest test
    centre: tuple[float, float, float] = (0.0, 0.0, 0.0)
    anchor: tuple[float, float, float] = (0.0, 0.0, 0.0)
    limit2: float = 0.0

    def build(self, slots: int | None = None) -> None:
        """Compile the model with ``slots`` pool slots (all parked; `_FIRST_POOL` if None)."""
        mj = self.mj
        slots = _FIRST_POOL if slots is None else slots
        self.model = mj.MjModel.from_xml_string(_model_xml(self.cfg, slots))
        self.data = mj.MjData(self.model)
        self.slots = slots
        self.floor_geom = mj.mj_name2id(self.model, mj.mjtObj.mjOBJ_GEOM, "floor")
        self.first_slot = self.floor_geom + 1
        self.moving_geom = mj.mj_name2id(self.model, mj.mjtObj.mjOBJ_GEOM, "moving")
        self.loaded = 0

    def info(self) -> dict[str, Any]:
        return {
            "max_pool": self.max_loaded,
            "pool_slots": self.slots,
            "recompiles": self.recompiles,
            "reloads": self.reloads,
            "window_misses": self.window_misses,
            "mujoco_version": str(self.mj.__version__),
        }

    def _grow(self, need: int) -> None:
        """Recompile with ``2 need`` slots, keeping the moving sphere's state and warm start."""
        old = self.data
        self.build(2 * need)
        self._set_sphere(self.radius)
        for name in ("qpos", "qvel", "qacc_warmstart"):
            getattr(self.data, name)[:] = getattr(old, name)
        self.data.time = old.time
        self.recompiles += 1

    def _set_sphere(self, r: float) -> None:
        """Give the moving sphere radius ``r``, mass ``r^3`` and its damping."""
        m, g = self.model, self.moving_geom
        mass, inertia = r**3, 0.4 * r**5
        m.geom_size[g, 0] = r
        m.geom_rbound[g] = r
        m.geom_aabb[g, 3:] = r
        m.body_mass[1] = mass
        m.body_inertia[1] = inertia
        gamma = float(self.cfg.damping)
        m.dof_damping[:3] = gamma * mass
        m.dof_damping[3:] = gamma * inertia
        # the constants MuJoCo derives from the masses at compile time: dof_M0, from which
        # it builds the mass matrix of a free body, and the invweight0 that scale the
        # softness of the contacts (mj_setConst would do it, but refuses the pool's
        # collision flags changed at run time)
        m.dof_M0[:3] = mass
        m.dof_M0[3:] = inertia
        m.body_invweight0[1] = (1.0 / mass, 1.0 / inertia)
        m.dof_invweight0[:3] = 1.0 / mass
        m.dof_invweight0[3:] = 1.0 / inertia
        self.radius = r

    def _gather(self, centre: np.ndarray) -> None:
        """The candidates of the next windows: settled spheres whose centre lies within
        ``r + r_max + _MARGIN + _SKIN + _TRAVEL`` of ``centre`` (minimum image in x and
        y), as positions relative to the box of ``centre``, from the 3D cells."""
        index = self.index
        reach = self.radius + self.rmax + _MARGIN + _SKIN + _TRAVEL
        h = index.colw
        n = index.ncols
        k = math.ceil(reach / h)
        cx, cy = index.cell(centre)
        lo, hi = math.floor((centre[2] - reach) / h), math.floor((centre[2] + reach) / h)
        keys = {((cx + a) % n, (cy + b) % n) for a in range(-k, k + 1) for b in range(-k, k + 1)}
        found: list[int] = []
        layers = self.layers
        for ax, ay in keys:
            for c in range(lo, hi + 1):
                found += layers.get((ax, ay, c), ())
        idx = np.asarray(found, dtype=np.int64)
        d = index.pos[idx] - centre
        d[:, :2] = np.asarray(self.domain.minimum_image(d[:, :2]))
        keep = np.einsum("ij,ij->i", d, d) < (reach + self.rmax) ** 2
        self.cand_at = (float(centre[0]), float(centre[1]), float(centre[2]))
        self.cand_pos = d[keep] + centre
        self.cand_rad = index.rad[idx[keep]]

    def load(self, centre: np.ndarray) -> None:
        """Fill the pool with the settled spheres within reach of ``centre`` (minimum image)."""
        ox, oy, oz = self.cand_at
        if (centre[0] - ox) ** 2 + (centre[1] - oy) ** 2 + (centre[2] - oz) ** 2 > _TRAVEL**2:
            self._gather(centre)
        r = self.radius
        d = self.cand_pos - centre
        rj = self.cand_rad
        keep = np.einsum("ij,ij->i", d, d) < (r + rj + _MARGIN + _SKIN) ** 2
        n = int(keep.sum())
        if n > self.slots:
            self._grow(n)
        m = self.model
        if n:
            sl = slice(self.first_slot, self.first_slot + n)
            rk = rj[keep]
            m.geom_pos[sl] = centre + d[keep]
            m.geom_size[sl, 0] = rk
            m.geom_rbound[sl] = rk
            m.geom_aabb[sl, 3:] = rk[:, None]
            m.geom_contype[sl] = 1
            m.geom_conaffinity[sl] = 1
        if n < self.loaded:
            off = slice(self.first_slot + n, self.first_slot + self.loaded)
            m.geom_contype[off] = 0
            m.geom_conaffinity[off] = 0
        self.loaded = n
        self.max_loaded = max(self.max_loaded, n)
        self.window = (float(centre[0]), float(centre[1]), float(centre[2]))
        self.reloads += 1

    # -- one sphere ------------------------------------------------------------------------

    def release(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """The moving sphere at rest at ``centre``, the pool loaded around it."""
        x, y, z = centre
        self._set_sphere(r)
        self.mj.mj_resetData(self.model, self.data)
        qpos = self.data.qpos
        qpos[:3] = (x, y, z)
        qpos[3:7] = (1.0, 0.0, 0.0, 0.0)
        start = np.array((x, y, z))
        self._gather(start)
        self.load(start)
        self.limit2 = (self.cfg.rest_move * r) ** 2
        self.anchor = self.centre = (x, y, z)

    def advance(self) -> None:
        """One ``dt``; a sphere that left the box is wrapped (its anchor with it) and the
        pool reloaded, as it is once the sphere is ``_MARGIN`` from the pool's centre."""
        nstep = int(self.cfg.substeps)
        self.mj.mj_step(self.model, self.data, nstep=nstep)
        self.steps += nstep
        cx, cy, cz = self.data.qpos[:3].tolist()
        w = self.domain.width
        if not (0.0 <= cx < w and 0.0 <= cy < w):
            nx, ny = wrap_coordinate(self.domain, cx), wrap_coordinate(self.domain, cy)
            ax, ay, az = self.anchor
            self.anchor = (ax + nx - cx, ay + ny - cy, az)  # the anchor moves by the same period
            cx, cy = nx, ny
            self.data.qpos[0], self.data.qpos[1] = cx, cy
            self.load(np.array((cx, cy, cz)))
        else:
            wx, wy, wz = self.window
            off2 = (cx - wx) ** 2 + (cy - wy) ** 2 + (cz - wz) ** 2
            if off2 > _MARGIN**2:
                if off2 > (_MARGIN + _SKIN) ** 2:
                    self.window_misses += 1
                self.load(np.array((cx, cy, cz)))
        self.centre = (cx, cy, cz)

    def still(self) -> bool:
        """The centre stayed within ``rest_move`` radii of the anchor (else the anchor moves)."""
        cx, cy, cz = self.centre
        ax, ay, az = self.anchor
        if (cx - ax) ** 2 + (cy - ay) ** 2 + (cz - az) ** 2 < self.limit2:
            return True
        self.anchor = self.centre
        return False

    def read(self) -> tuple[float, float, float]:
        self._check_stable()
        return self.centre

    def _check_stable(self) -> None:
        """Raise `InputError` if MuJoCo reset the data after a bad acceleration."""
        mj = self.mj
        warning = self.data.warning[int(mj.mjtWarning.mjWARN_BADQACC)]
        if warning.number > 0:
            step = self.cfg.dt / self.cfg.substeps
            raise InputError(
                f"mujoco became unstable (bad accelerations) with a step of {step:g}; give "
                "more substeps or a longer contact_time"
            )

    def contacts(self) -> int:
        """Settled spheres (and the floor) within ``contact_gap`` of the sphere.

        Counted from the geometry (MuJoCo reports only penetrating contacts).
        """
        centre = self.centre
        r, gap = self.radius, self.cfg.contact_gap
        d = self.cand_pos - np.asarray(centre)
        near = np.sqrt(np.einsum("ij,ij->i", d, d)) - r - self.cand_rad < gap
        return int(near.sum()) + int(centre[2] - r < gap)

    def keep(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """Add settled sphere ``i`` to the 3D cells and to the column index, and drop the
        spheres buried below the band from the column index (which gives the start
        heights); the 3D cells keep every sphere, for a sphere that falls deep."""
        index = self.index
        index.store(i, centre, r)
        cx, cy = index.cell(centre)
        self.layers.setdefault((cx, cy, math.floor(centre[2] / index.colw)), []).append(i)
        index.push(centre[2] + r, i)
        self.drop_buried(self.cfg.band_depth)


@dataclass(frozen=True)
class MujocoEngine(SphereReplayEngine):
    """Replay sphere streams, or given drops, through MuJoCo (see the module docstring).

    ``config`` holds the parameters (`MujocoConfig`).

    Examples
    --------
    Two unit spheres dropped side by side in a box of side 12 rest on the floor:

    >>> import numpy as np
    >>> run = MujocoEngine().replay_sequence(
    ...     np.array([3.0, 8.0]), np.array([6.0, 6.0]), np.ones(2), width=12.0, height=5.0
    ... )
    >>> run.packing.stop, np.round(run.packing.z, 3).tolist(), run.contacts.tolist()
    ('stream_end', [1.0, 1.0], [1, 1])
    """

    config: MujocoConfig = field(default_factory=MujocoConfig)

    @classmethod
    def from_params(cls, **params: Any) -> MujocoEngine:
        """An engine whose `MujocoConfig` has the given parameters (the rest default).

        ``settle="frozen"`` is accepted (the only mode); collective settling is Bullet's.
        """
        settle = params.pop("settle", "frozen")
        if settle != "frozen" or "freeze_depth" in params:
            raise InputError(
                "the mujoco engine has no collective settling (settled spheres are always "
                "static); use --engine bullet for --settle collective"
            )
        return cls(config_from_params(MujocoConfig, params))

    def make_scene(self, domain: Domain, rmax: float) -> ReplayScene:
        return _Scene(cfg=self.config, domain=domain, rmax=rmax, mj=require("mujoco"))
