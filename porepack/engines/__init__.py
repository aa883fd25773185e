"""Deposition engines behind one protocol, chosen by name.

- `porepack.engines.base`: the `Engine` protocol and the `EngineRun` an engine returns;
- `porepack.engines.registry`: engines by name (`get_engine`); optional engines load on
  demand;
- `porepack.engines.native`: the geometric rule (compiled kernel, deposition driver), the
  product;
- `porepack.engines.replay`: the one base of the physics replays (the drop loop, the rest
  loop, the band, the hold, the pack and its info), with `porepack.engines.replay_config`
  (parameter checks, the particles of a replay) and `porepack.engines.grain_index` (the
  settled grains by column: exact start height, column tops, the band);
- `porepack.engines.pymunk_replay`: the same streams through rigid-body mechanics (the
  ``validation`` extra; its parameters in `porepack.engines.pymunk_config`, its worlds in
  `porepack.engines.pymunk_frozen` and `porepack.engines.pymunk_collective`);
  `porepack.engines.bullet_replay` and `porepack.engines.mujoco_replay` the same for
  spheres (the ``engine3d`` extra), with `porepack.engines.sphere_replay`, what the two
  share.
"""

from __future__ import annotations

from porepack.engines.base import Engine, EngineRun
from porepack.engines.native.engine import NativeEngine
from porepack.engines.registry import ENGINES, engine_names, get_engine

__all__ = ["ENGINES", "Engine", "EngineRun", "NativeEngine", "engine_names", "get_engine"]
