"""The pymunk world of a frozen replay: only the disk in motion is dynamic.

Every settled disk is a static circle on the space's static body; on a periodic strip a
settled disk near ``x = 0`` or ``x = L`` also gets static ghost copies shifted by ``+-L``
(the domain's ``ghost_copies``), so the moving disk meets the far side across the seam.
The moving disk is wrapped back into ``[0, L)`` whenever its centre leaves it; with walls
the walls are static segments. A disk starts where a swept-circle query straight down
from above the pack first touches, is at rest once ``|v| + |omega| r`` has stayed below
``rest_speed`` for ``rest_time`` and it touches the floor or two bodies, and is then
frozen: its dynamic body is removed and a static circle added in its place (retyping the
body to STATIC would keep stale solver state and make later disks jitter).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porepack.engines.grain_index import image_shifts, wrap_coordinate
from porepack.engines.pymunk_config import PymunkConfig
from porepack.engines.replay import ReplayScene

__all__ = ["PymunkScene"]


@dataclass(kw_only=True)
class PymunkScene(ReplayScene):
    """The pymunk space of one frozen replay and everything that changes while it runs."""

    cfg: PymunkConfig
    pm: Any
    space: Any = None
    floor: Any = None
    walls: tuple[Any, ...] = ()
    shape_friction: float = 0.0
    statics: dict[int, list[Any]] = field(default_factory=dict)
    max_statics: int = 0
    # the disk in motion
    body: Any = None
    shape: Any = None
    radius: float = 0.0

    def build(self) -> None:
        pm, cfg = self.pm, self.cfg
        space = pm.Space()
        space.gravity = (0.0, -1.0)
        space.iterations = cfg.solver[1]
        space.collision_slop = float(cfg.slop)
        space.damping = math.exp(-float(cfg.damping))
        self.space = space
        self.shape_friction = math.sqrt(float(cfg.friction))
        width = self.domain.width
        margin = 4.0 * self.rmax
        thick = 2.0 * self.rmax
        floor = pm.Segment(space.static_body, (-margin, -thick), (width + margin, -thick), thick)
        self._material(floor)
        space.add(floor)
        self.floor = floor
        if not self.domain.periodic:
            tall = 1e12
            walls = tuple(
                pm.Segment(space.static_body, (wx, -thick), (wx, tall), 0.0) for wx in (0.0, width)
            )
            for w in walls:
                self._material(w)
            space.add(*walls)
            self.walls = walls

    def info(self) -> dict[str, Any]:
        return {"max_statics": self.max_statics, "pymunk_version": str(self.pm.version)}

    def _material(self, shape: Any) -> None:
        shape.friction = self.shape_friction
        shape.elasticity = math.sqrt(float(self.cfg.elasticity))

    def start_height(self, point: Sequence[float], r: float) -> float:
        """Centre height where a vertical fall at ``point = (x,)`` first touches the
        surface: a swept circle straight down from above the pack."""
        (x,) = point
        y_top = self.index.top + r + 1.0
        hit = self.space.segment_query_first((x, y_top), (x, -1.0), r, self.pm.ShapeFilter())
        if hit is None:  # cannot happen: the floor spans the strip
            return r
        return y_top + (-1.0 - y_top) * float(hit.alpha)

    def _new_disk(self, centre: tuple[float, ...], r: float) -> tuple[Any, Any]:
        """A dynamic disk at rest at ``centre``, added to the space."""
        pm = self.pm
        mass = r * r
        body = pm.Body(mass, pm.moment_for_circle(mass, 0.0, r))
        body.position = centre
        shape = pm.Circle(body, r)
        self._material(shape)
        self.space.add(body, shape)
        return body, shape

    def release(self, i: int, centre: tuple[float, ...], r: float) -> None:
        self.body, self.shape = self._new_disk(centre, r)
        self.radius = r

    def step(self) -> None:
        """``substeps`` pymunk steps, one ``dt`` in all."""
        substeps = self.cfg.solver[0]
        h = self.cfg.dt / substeps
        step = self.space.step
        for _ in range(substeps):
            step(h)
        self.steps += substeps

    def advance(self) -> None:
        self.step()
        self.wrap(self.body)

    def still(self) -> bool:
        vx, vy = self.body.velocity
        speed = math.hypot(vx, vy) + abs(self.body.angular_velocity) * self.radius
        return bool(speed < self.cfg.rest_speed)

    def supported(self) -> bool:
        contacts, floor = self.contacts_of(self.body, self.shape, self.radius)
        return floor or contacts >= 2

    def contacts(self) -> int:
        return self.contacts_of(self.body, self.shape, self.radius)[0]

    def read(self) -> tuple[float, float]:
        return self.position(self.body)

    def keep(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """The disk leaves the space and comes back as a static circle where it rests."""
        self.space.remove(self.body, self.shape)
        self.body = self.shape = None
        self.freeze(i, centre, r)

    def wrap(self, body: Any) -> None:
        """Move a disk whose centre left ``[0, L)`` back by one period (not with walls)."""
        px, py = body.position
        if 0.0 <= px < self.domain.width:
            return
        x = wrap_coordinate(self.domain, px)
        if x != px:
            body.position = (x, py)

    def position(self, body: Any) -> tuple[float, float]:
        """A body's centre, wrapped into the strip."""
        px, py = body.position
        return wrap_coordinate(self.domain, px), float(py)

    def contacts_of(self, body: Any, shape: Any, r: float) -> tuple[int, bool]:
        """Number of bodies within ``contact_gap`` of the disk, and whether one is the floor."""
        probe_body = self.pm.Body(body_type=self.pm.Body.KINEMATIC)
        probe_body.position = body.position
        probe = self.pm.Circle(probe_body, r + self.cfg.contact_gap)
        found = self.space.shape_query(probe)
        others = [q.shape for q in found if q.shape is not shape]
        floor = any(other is self.floor for other in others)
        return len(others), floor

    def freeze(self, i: int, centre: tuple[float, ...], r: float) -> None:
        """Make disk ``i`` a static circle (plus ghosts across the seam) at ``centre``, and
        remove the statics buried below the band."""
        pm, space = self.pm, self.space
        x, y = centre
        (shifts,) = image_shifts(self.domain, np.array([[x]]), np.array([r + 2.0 * self.rmax]))
        shapes = []
        for (shift,) in shifts:
            c = pm.Circle(space.static_body, r, offset=(x + shift, y))
            self._material(c)
            shapes.append(c)
        space.add(*shapes)
        self.statics[i] = shapes
        self.index.store(i, centre, r)
        self.index.push(y + r, i)
        self.drop_buried(self.bury_depth())
        self.max_statics = max(self.max_statics, len(self.statics))

    def bury_depth(self) -> float:
        """Statics whose top is this many largest diameters below the surface are removed."""
        return float(self.cfg.band_depth)

    def remove_buried(self, key: int) -> int:
        self.space.remove(*self.statics.pop(key))
        self.index.discard(key)
        return 1
