"""What a deposition engine is: the `Engine` protocol and the `EngineRun` it returns.

An engine replays a `porepack.stream.ParticleStream` on the stream's domain (same
positions, same radii, same order, same stop rule) and returns an `EngineRun`: the
`porepack.packing.Packing` it built plus what the engine measured on the way.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from porepack.packing import Packing
from porepack.stream import ParticleStream

__all__ = ["Engine", "EngineRun"]


@dataclass(frozen=True, eq=False)
class EngineRun:
    """One replay of a stream by an engine.

    Attributes
    ----------
    engine : str
        Name of the engine that built the pack.
    packing : Packing
        The pack, in stream order, of the same kind
        `porepack.engines.native.deposition.deposit_stream`
        returns. Physics engines store ``NONE`` supports (what holds a disk is measured
        as ``contacts`` instead).
    seconds : float
        Wall-clock time of the replay.
    unsettled : numpy.ndarray
        Indices of disks that did not come to rest within the engine's time bound and
        were frozen where they were (always empty for the native engine).
    contacts : numpy.ndarray, optional
        Number of contacts (disks, floor, walls) of each disk when it came to rest.
    info : dict
        Engine-specific diagnostics (steps taken, parameters, ...), JSON-serialisable.
    rest_centres : numpy.ndarray, optional
        Centre of each grain, shape (n, dim), at the moment it first came to rest (before
        any later grain landed). ``None`` means the same as the final centres, which is
        the case of every engine that freezes settled grains; an engine that lets
        settled grains move (collective settling) fills it, so that
        ``packing centres - rest_centres`` is how far each grain moved afterwards.
    """

    engine: str
    packing: Packing
    seconds: float
    unsettled: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    contacts: np.ndarray | None = None
    info: Mapping[str, Any] = field(default_factory=dict)
    rest_centres: np.ndarray | None = None


@runtime_checkable
class Engine(Protocol):
    """What a deposition engine provides.

    An engine has a ``name`` and replays a stream on the stream's domain
    (``stream.domain``: its width and side boundary) until the first disk that comes to
    rest above ``height`` (or ``max_grains`` disks), exactly the stop rule of the native
    engine.
    """

    @property
    def name(self) -> str:
        """The engine's registry name."""
        ...

    def replay(
        self,
        stream: ParticleStream,
        *,
        height: float,
        max_grains: int | None = None,
    ) -> EngineRun:
        """Deposit the particles of ``stream`` and return the run."""
        ...
