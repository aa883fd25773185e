"""Deposition engines behind one interface, chosen by name.

An engine replays a `porepack.stream.ParticleStream` on a strip (same x, same radii, same
order, same stop rule) and returns an `EngineRun`: the `porepack.packing.Packing` it built
plus what the engine measured on the way. The native rule engine (`NativeEngine`) is the
product; physics engines (``"pymunk"``, in `porepack.validation.pymunk_engine`) replay the
same streams with rigid-body mechanics so the two can be compared.

Engines are looked up by name in `ENGINES`; a physics engine's module is imported only
when it is asked for, so this module never imports pymunk.

Examples
--------
>>> from porepack.psd import WeightedNormalPSD
>>> from porepack.stream import ParticleStream
>>> engine = get_engine("native")
>>> run = engine.replay(ParticleStream(1, WeightedNormalPSD(1.0, 0.2), 20.0), height=6.0)
>>> run.engine, run.packing.stop, int(run.unsettled.size)
('native', 'height', 0)
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from porepack.errors import InputError
from porepack.packing import Packing
from porepack.stream import ParticleStream

__all__ = [
    "ENGINES",
    "Engine",
    "EngineRun",
    "NativeEngine",
    "engine_names",
    "get_engine",
]


@dataclass(frozen=True, eq=False)
class EngineRun:
    """One replay of a stream by an engine.

    Attributes
    ----------
    engine : str
        Name of the engine that built the pack.
    packing : Packing
        The pack, in stream order, of the same kind `porepack.deposit.deposit_stream`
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
    """

    engine: str
    packing: Packing
    seconds: float
    unsettled: np.ndarray = field(default_factory=lambda: np.empty(0, dtype=np.int64))
    contacts: np.ndarray | None = None
    info: Mapping[str, Any] = field(default_factory=dict)


@runtime_checkable
class Engine(Protocol):
    """What a deposition engine provides.

    An engine has a ``name`` and replays a stream until the first disk that comes to rest
    above ``height`` (or ``max_disks`` disks), exactly the stop rule of the native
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
        boundary: str = "periodic",
        max_disks: int | None = None,
    ) -> EngineRun:
        """Deposit the particles of ``stream`` and return the run."""
        ...


@dataclass(frozen=True)
class NativeEngine:
    """The geometric fall-and-roll rule (`porepack.deposit.deposit_stream`)."""

    @property
    def name(self) -> str:
        return "native"

    def replay(
        self,
        stream: ParticleStream,
        *,
        height: float,
        boundary: str = "periodic",
        max_disks: int | None = None,
    ) -> EngineRun:
        from porepack.deposit import deposit_stream

        start = time.perf_counter()
        packing = deposit_stream(stream, height=height, boundary=boundary, max_disks=max_disks)
        seconds = time.perf_counter() - start
        return EngineRun(engine=self.name, packing=packing, seconds=seconds)


def _native(**params: Any) -> Engine:
    if params:
        raise InputError(
            f"the native engine takes no parameters (got {', '.join(sorted(params))})"
        )
    return NativeEngine()


def _pymunk(**params: Any) -> Engine:
    module = importlib.import_module("porepack.validation.pymunk_engine")
    return module.PymunkEngine.from_params(**params)  # type: ignore[no-any-return]


#: Engine factories by name; each takes the engine's parameters as keywords.
ENGINES: dict[str, Callable[..., Engine]] = {"native": _native, "pymunk": _pymunk}


def engine_names() -> tuple[str, ...]:
    """Names of the known engines, in registry order."""
    return tuple(ENGINES)


def get_engine(name: str, **params: Any) -> Engine:
    """The engine called ``name``, built with the given parameters.

    Raises
    ------
    InputError
        For an unknown name (the message lists the known ones), invalid parameters, or a
        physics engine whose optional dependencies are not installed.

    Examples
    --------
    >>> get_engine("box2d")
    Traceback (most recent call last):
    ...
    porepack.errors.InputError: unknown engine 'box2d'; known engines: native, pymunk
    """
    factory = ENGINES.get(name)
    if factory is None:
        raise InputError(f"unknown engine {name!r}; known engines: {', '.join(ENGINES)}")
    return factory(**params)
