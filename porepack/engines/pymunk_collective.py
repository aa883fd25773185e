"""The pymunk world of collective settling: settled disks stay dynamic near the surface.

Design in ``docs/collective-design.md``. Settled disks stay dynamic until their top lies
more than ``freeze_depth`` largest diameters below the lowest column top of the surface,
so each new disk lands on a pack that can respond; they are then frozen as in
`porepack.engines.pymunk_frozen`. A drop ends when the whole dynamic band is at rest; the
new disk's centre then is its rest centre (`EngineRun.rest_centres`), the pack holds where
the disks are at the end. A dynamic disk near the right seam has a kinematic ghost at
``x - L`` that follows it every pymunk step and passes the impulses it receives back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porepack.engines.pymunk_frozen import PymunkScene

__all__ = ["CollectiveScene"]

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


@dataclass(kw_only=True)
class CollectiveScene(PymunkScene):
    """The scene of collective settling: settled disks stay dynamic above the freeze depth.

    ``dynamic`` maps a disk's index to its body; a dynamic disk within ``r + 2 r_max`` of
    the right seam has a kinematic ghost at ``x - L`` (``docs/collective-design.md``).
    """

    dynamic: dict[int, _Grain] = field(default_factory=dict)
    ghosted: dict[int, _Grain] = field(default_factory=dict)
    max_dynamic: int = 0
    frozen_by_depth: int = 0
    grain: _Grain | None = None

    @property
    def collective(self) -> bool:
        return True

    @property
    def hold_time(self) -> float:
        return float(self.cfg.hold_time)

    def info(self) -> dict[str, Any]:
        return {
            **super().info(),
            "max_dynamic": self.max_dynamic,
            "frozen_by_depth": self.frozen_by_depth,
        }

    def bury_depth(self) -> float:
        return float(self.cfg.freeze_depth) + float(self.cfg.band_depth)

    def build(self) -> None:
        super().build()
        for shape in (self.floor, *self.walls):
            shape.filter = self._static_filter()

    def release(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """Drop disk ``i``: it joins the dynamic disks (with its ghost if near the seam)."""
        body, shape = self._new_disk(centre, r)
        grain = _Grain(body, shape, r)
        self.dynamic[i] = grain
        self.max_dynamic = max(self.max_dynamic, len(self.dynamic))
        self._update_ghost(i, grain)
        self.grain = grain

    def advance(self) -> None:
        """One ``dt``; every dynamic disk wrapped into the strip, its ghost following."""
        self.step()
        for i, g in list(self.dynamic.items()):
            self._wrap_grain(i, g)

    def still(self) -> bool:
        """Every dynamic disk is quiet: ``|v| + |omega| r`` below ``rest_speed``."""
        fastest = 0.0
        for g in self.dynamic.values():
            body = g.body
            vx, vy = body.velocity
            fastest = max(fastest, math.hypot(vx, vy) + abs(body.angular_velocity) * g.r)
        return bool(fastest < self.cfg.rest_speed)

    def supported(self) -> bool:
        contacts, floor = self._grain_contacts(self._new_grain())
        return floor or contacts >= 2

    def contacts(self) -> int:
        return self._grain_contacts(self._new_grain())[0]

    def read(self) -> tuple[float, float]:
        return self.position(self._new_grain().body)

    def _new_grain(self) -> _Grain:
        assert self.grain is not None, "no disk was dropped"
        return self.grain

    def keep(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """The new disk stays dynamic; every dynamic disk buried deeper than the freeze
        depth is frozen where it is now."""
        self.index.store(i, centre, r)
        self.grain = None
        depth = float(self.cfg.freeze_depth)
        if math.isinf(depth):
            return
        limit = self.index.below_surface(depth)
        buried = [j for j, g in self.dynamic.items() if g.body.position[1] + g.r < limit]
        for j in buried:
            grain = self.dynamic.pop(j)
            where = self.position(grain.body)
            self._remove(j, grain)
            self.freeze(j, where, grain.r)
            self.frozen_by_depth += 1

    def freeze(self, i: int, centre: tuple[float, ...], r: float) -> None:
        super().freeze(i, centre, r)
        for shape in self.statics[i]:
            shape.filter = self._static_filter()

    def dynamic_keys(self) -> list[int]:
        return list(self.dynamic)

    def sync_index(self) -> None:
        """The index's centres of the dynamic disks are where the disks are now."""
        for i, grain in self.dynamic.items():
            self.index.pos[i] = self.position(grain.body)

    def creep_norm(self, d: np.ndarray) -> np.ndarray:
        """``hypot`` of the displacements, as the pymunk hold always measured them."""
        return np.asarray(np.hypot(d[:, 0], d[:, 1]))

    def _grain_contacts(self, grain: _Grain) -> tuple[int, bool]:
        """Contacts of a dynamic disk, those of its ghost across the seam included."""
        contacts, floor = self.contacts_of(grain.body, grain.shape, grain.r)
        if grain.ghost is not None:
            pm = self.pm
            probe_body = pm.Body(body_type=pm.Body.KINEMATIC)
            px, py = grain.body.position
            probe_body.position = (px - self.domain.width, py)
            probe = pm.Circle(probe_body, grain.r + self.cfg.contact_gap)
            probe.filter = pm.ShapeFilter(mask=_DYNAMIC)
            found = self.space.shape_query(probe)
            contacts += sum(1 for q in found if q.shape is not grain.ghost[2])
        return contacts, floor

    def _wrap_grain(self, i: int, grain: _Grain) -> None:
        """Wrap a dynamic disk into ``[0, L)``; its ghost goes with it or away."""
        before = grain.body.position
        self.wrap(grain.body)
        if grain.ghost is not None and grain.body.position != before:
            grain.ghost[0].position = grain.body.position
            grain.ghost[1].position = grain.body.position - (self.domain.width, 0.0)
        self._update_ghost(i, grain)

    def _remove(self, i: int, grain: _Grain) -> None:
        self.space.remove(grain.body, grain.shape)
        if grain.ghost is not None:
            self.space.remove(*grain.ghost)
            grain.ghost = None
            del self.ghosted[i]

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
        if not self.domain.periodic:
            return
        width = self.domain.width
        near = grain.body.position[0] > width - grain.r - 2.0 * self.rmax
        if near and grain.ghost is None:
            pm, body = self.pm, grain.body
            mass, moment = _GHOST_MASS * float(body.mass), _GHOST_MASS * float(body.moment)
            hinge = pm.Body(mass, math.inf)
            hinge.position = body.position
            ghost = pm.Body(mass, moment)
            ghost.position = body.position - (width, 0.0)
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
                pm.PivotJoint(hinge, ghost, (-width, 0.0), (0.0, 0.0)),
                pm.GearJoint(body, ghost, 0.0, 1.0),
            )  # fmt: skip
            grain.ghost = parts
            self.space.add(*parts)
            self.ghosted[i] = grain
        elif not near and grain.ghost is not None:
            self.space.remove(*grain.ghost)
            grain.ghost = None
            del self.ghosted[i]
