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

The engine is a `porepack.engines.replay.ReplayEngine`; its parameters are in
`porepack.engines.pymunk_config`, the world of frozen settling in
`porepack.engines.pymunk_frozen` and that of collective settling in
`porepack.engines.pymunk_collective`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

from porepack.domain import Domain
from porepack.engines.pymunk_collective import CollectiveScene
from porepack.engines.pymunk_config import SETTLE_MODES, SOLVER_DEFAULTS, PymunkConfig
from porepack.engines.pymunk_frozen import PymunkScene
from porepack.engines.replay import ReplayEngine, ReplayScene, UnsettledGrainWarning
from porepack.engines.replay_config import config_from_params
from porepack.optional import require

__all__ = [
    "SETTLE_MODES",
    "SOLVER_DEFAULTS",
    "PymunkConfig",
    "PymunkEngine",
    "UnsettledDiskWarning",
]


class UnsettledDiskWarning(UnsettledGrainWarning):
    """Some disks did not come to rest within ``max_time`` and were frozen where they were."""


@dataclass(frozen=True)
class PymunkEngine(ReplayEngine):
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

    dims: ClassVar[tuple[int, ...]] = (2,)
    replays: ClassVar[str] = "disks on a strip"
    dimension_hint: ClassVar[str] = "use a 3D engine for spheres"
    unsettled_warning: ClassVar[type[UserWarning]] = UnsettledDiskWarning

    @classmethod
    def from_params(cls, **params: Any) -> PymunkEngine:
        """An engine whose `PymunkConfig` has the given parameters (the rest default)."""
        return cls(config_from_params(PymunkConfig, params))

    def make_scene(self, domain: Domain, rmax: float) -> ReplayScene:
        pm = require("pymunk")
        scene = CollectiveScene if self.config.settle == "collective" else PymunkScene
        return scene(cfg=self.config, domain=domain, rmax=rmax, pm=pm)
