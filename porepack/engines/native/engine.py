"""The native engine: the geometric fall-and-roll rule behind the `Engine` protocol."""

from __future__ import annotations

import time
from dataclasses import dataclass

from porepack.engines.base import EngineRun
from porepack.engines.native.deposition import deposit_stream
from porepack.stream import ParticleStream

__all__ = ["NativeEngine"]


@dataclass(frozen=True)
class NativeEngine:
    """The geometric fall-and-roll rule (`porepack.engines.native.deposition.deposit_stream`)."""

    @property
    def name(self) -> str:
        return "native"

    def replay(
        self,
        stream: ParticleStream,
        *,
        height: float,
        max_grains: int | None = None,
    ) -> EngineRun:
        """Deposit ``stream`` on its domain (see `Engine.replay`)."""
        start = time.perf_counter()
        packing = deposit_stream(stream, height=height, max_grains=max_grains)
        seconds = time.perf_counter() - start
        return EngineRun(engine=self.name, packing=packing, seconds=seconds)
