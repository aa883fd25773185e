"""Deposition engines behind one interface, chosen by name.

An engine replays a `porepack.stream.ParticleStream` on its domain (same x, same radii, same
order, same stop rule) and returns an `EngineRun`: the `porepack.packing.Packing` it built
plus what the engine measured on the way. The native rule engine (`NativeEngine`) is the
product; physics engines (``"pymunk"`` for disks, in `porepack.engines.pymunk_replay`, and
``"bullet"`` and ``"mujoco"`` for spheres, in `porepack.engines.bullet_replay` and
`porepack.engines.mujoco_replay`) replay the same streams with
rigid-body mechanics so the two can be compared; ``"lammps"`` (`porepack.engines.dem`)
replays them with a discrete-element method, disks or spheres.

Engines are looked up by name in `ENGINES`; a physics engine's module is imported only
when it is asked for, so this module never imports pymunk, pybullet, mujoco or lammps.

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
from collections.abc import Callable
from typing import Any

from porepack.engines.base import Engine
from porepack.engines.native.engine import NativeEngine
from porepack.errors import InputError

__all__ = ["ENGINES", "engine_names", "get_engine"]


def _native(**params: Any) -> Engine:
    if params:
        raise InputError(
            f"the native engine takes no parameters (got {', '.join(sorted(params))})"
        )
    return NativeEngine()


def _pymunk(**params: Any) -> Engine:
    module = importlib.import_module("porepack.engines.pymunk_replay")
    return module.PymunkEngine.from_params(**params)  # type: ignore[no-any-return]


def _bullet(**params: Any) -> Engine:
    module = importlib.import_module("porepack.engines.bullet_replay")
    return module.BulletEngine.from_params(**params)  # type: ignore[no-any-return]


def _mujoco(**params: Any) -> Engine:
    module = importlib.import_module("porepack.engines.mujoco_replay")
    return module.MujocoEngine.from_params(**params)  # type: ignore[no-any-return]


def _lammps(**params: Any) -> Engine:
    module = importlib.import_module("porepack.engines.dem.engine")
    return module.DemEngine.from_params(**params)  # type: ignore[no-any-return]


#: Engine factories by name; each takes the engine's parameters as keywords.
ENGINES: dict[str, Callable[..., Engine]] = {
    "native": _native,
    "pymunk": _pymunk,
    "bullet": _bullet,
    "mujoco": _mujoco,
    "lammps": _lammps,
}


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
    >>> get_engine("box2d")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    porepack.errors.InputError: unknown engine 'box2d'; known engines: native, pymunk, ...
    """
    factory = ENGINES.get(name)
    if factory is None:
        raise InputError(f"unknown engine {name!r}; known engines: {', '.join(ENGINES)}")
    return factory(**params)
