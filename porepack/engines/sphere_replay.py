"""What the two 3D replays (Bullet, MuJoCo) share: the parameters common to both, the
checks of what they replay, and the pack they return.

An engine subclasses `SphereReplayEngine` and writes ``_run(job, box)``; its parameter
dataclass subclasses `SphereReplayConfig` and calls `SphereReplayConfig.check_common`.
"""

from __future__ import annotations

import math
import time
from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from porepack.checks import check_positive, check_sphere_sequence
from porepack.domain import Box
from porepack.engines.base import EngineRun
from porepack.engines.replay import ReplayConfig, ReplayInput, ReplayTrace, engine_run
from porepack.errors import InputError
from porepack.packing import NONE, Packing
from porepack.stream import ParticleStream

__all__ = [
    "SphereReplayConfig",
    "SphereReplayEngine",
    "UnsettledSphereWarning",
    "finish_run",
    "sphere_packing",
]


class UnsettledSphereWarning(UserWarning):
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


def sphere_packing(
    box: Box, job: ReplayInput, trace: ReplayTrace, final: np.ndarray, stop: str
) -> Packing:
    """The pack of a 3D replay: the ``final`` centres (stream units) of the spheres of
    ``trace``, wrapped into the box."""
    n = trace.n
    return Packing(
        x=np.asarray(box.wrap(final[:, 0])),
        y=np.asarray(box.wrap(final[:, 1])),
        z=final[:, 2].copy(),
        r=np.asarray(trace.r),
        support=np.full((n, 3), NONE, dtype=np.int32),
        width=box.width,
        height=job.height,
        psd=job.psd,
        seed=job.seed,
        stop=stop,  # type: ignore[arg-type]
    )


def finish_run(
    name: str,
    config: ReplayConfig,
    job: ReplayInput,
    box: Box,
    trace: ReplayTrace,
    scene: Any,
    stop: str,
    start_clock: float,
    *,
    engine_info: dict[str, Any],
    rest_centres: np.ndarray | None = None,
) -> EngineRun:
    """The `EngineRun` of a finished 3D replay: the pack of ``scene.pos`` (scene units),
    the wall-clock time since ``start_clock`` and what `engine_run` records."""
    unit = job.unit
    final = scene.pos[: trace.n] * unit
    packing = sphere_packing(box, job, trace, final, stop)
    seconds = time.perf_counter() - start_clock
    return engine_run(
        name, trace, packing, seconds, config=config, unit=unit, steps=scene.steps,
        removed=scene.removed, engine_info=engine_info, rest_centres=rest_centres,
    )  # fmt: skip


class SphereReplayEngine(ABC):
    """`replay` and `replay_sequence` of a 3D replay; a subclass writes ``_run``."""

    @property
    @abstractmethod
    def name(self) -> str:
        """The engine's name in the registry."""

    @abstractmethod
    def _run(self, job: ReplayInput, box: Box) -> EngineRun:
        """Replay ``job`` in ``box``."""

    def replay(
        self,
        stream: ParticleStream,
        *,
        height: float,
        max_grains: int | None = None,
    ) -> EngineRun:
        """Replay ``stream`` in its box until a sphere comes to rest above ``height``."""
        box = stream.domain
        if not isinstance(box, Box):
            raise InputError(
                f"{self.name} is a 3D engine and replays spheres in a box, not disks on a "
                f"{box.kind}; use --engine pymunk for disks"
            )
        box.check_width(2.0 * stream.psd.rmax)
        return self._run(ReplayInput.of_stream(stream, height=height, max_grains=max_grains), box)

    def replay_sequence(
        self,
        x: np.ndarray,
        y: np.ndarray,
        r: np.ndarray,
        *,
        width: float,
        height: float,
        max_grains: int | None = None,
    ) -> EngineRun:
        """Replay given drop points ``(x, y)`` and radii (unit: the mean radius)."""
        box = Box(check_positive("width", width))
        xs, ys, rs, ths = check_sphere_sequence(x, y, r, width=box.width)
        box.check_width(2.0 * float(rs.max()))
        job = ReplayInput.of_sequence(xs, ys, rs, ths, height=height, max_grains=max_grains)
        return self._run(job, box)
