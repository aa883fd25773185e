"""Deposition engines behind one protocol, chosen by name.

- `porepack.engines.base`: the `Engine` protocol and the `EngineRun` an engine returns;
- `porepack.engines.registry`: engines by name (`get_engine`); optional engines load on
  demand;
- `porepack.engines.native`: the geometric rule (compiled kernel, deposition driver), the
  product;
- `porepack.engines.pymunk_replay`: the same streams through rigid-body mechanics (the
  ``validation`` extra); `porepack.engines.bullet_replay` and
  `porepack.engines.mujoco_replay` the same for spheres (the ``engine3d`` extra);
  `porepack.engines.replay` what the replays share, `porepack.engines.sphere_index` and
  `porepack.engines.sphere_replay` what the two 3D replays share.
"""

from __future__ import annotations

from porepack.engines.base import Engine, EngineRun
from porepack.engines.native.engine import NativeEngine
from porepack.engines.registry import ENGINES, engine_names, get_engine

__all__ = ["ENGINES", "Engine", "EngineRun", "NativeEngine", "engine_names", "get_engine"]
