"""What the two 3D replays (Bullet, MuJoCo) share: their common parameters and their engine.

An engine subclasses `SphereReplayEngine` (a `porepack.engines.replay.ReplayEngine` for
spheres in a box) and writes ``make_scene``; its parameter dataclass subclasses
`SphereReplayConfig` and calls `SphereReplayConfig.check_common`.
"""

from __future__ import annotations

import math
from typing import ClassVar

from porepack.engines.replay import ReplayEngine, UnsettledGrainWarning
from porepack.engines.replay_config import ReplayConfig

__all__ = ["SphereReplayConfig", "SphereReplayEngine", "UnsettledSphereWarning"]


class UnsettledSphereWarning(UnsettledGrainWarning):
    """Some spheres did not come to rest within ``max_time`` and were frozen where they were."""


class SphereReplayConfig(ReplayConfig):
    """The checks of the parameters both 3D replays have (see their config dataclasses)."""

    def check_common(self) -> None:
        """Raise `InputError` for an invalid contact law, rest criterion, start or band."""
        check = self.check
        finite = math.isfinite
        check("friction", lambda v: 0 <= v <= 10, "give a friction in [0, 10]")
        check("rolling_friction", lambda v: 0 <= v <= 10, "give a rolling friction in [0, 10]")
        check("damping", lambda v: finite(v) and v >= 0, "give a finite damping rate >= 0")
        check("dt", lambda v: finite(v) and v > 0, "give a time step dt > 0")
        check("rest_move", lambda v: finite(v) and v > 0, "give a rest move > 0")
        check("rest_time", lambda v: finite(v) and v >= 0, "give a rest time >= 0")
        check("max_time", lambda v: finite(v) and v > 0, "give a finite max_time > 0")
        check("start_gap", lambda v: finite(v) and v >= 0, "give a start gap >= 0")
        check("contact_gap", lambda v: finite(v) and v >= 0, "give a contact gap >= 0")
        check("band_depth", lambda v: v >= 1, "give a band depth >= 1 (or inf)")
        self.check_counts("substeps")


class SphereReplayEngine(ReplayEngine):
    """A replay of spheres in a periodic box (Bullet, MuJoCo)."""

    dims: ClassVar[tuple[int, ...]] = (3,)
    replays: ClassVar[str] = "spheres in a box"
    dimension_hint: ClassVar[str] = "use --engine pymunk for disks"
    unsettled_warning: ClassVar[type[UserWarning]] = UnsettledSphereWarning
    clock_every: ClassVar[int] = 500
