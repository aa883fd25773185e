"""Spheres per second of a 3D engine (Bullet or MuJoCo, ``--engine``), its flatness with
pack size, and its Pareto front.

Part 1 (``--sizes``): one stream (mu = 1, s = 0.2, box 14, periodic) replayed with the
default `BulletConfig` (`MujocoConfig`) up to the largest size; the throughput in
successive blocks of 500 spheres (it must stay flat as the pack grows: only the band of
reachable settled spheres is kept), the unsettled fraction, the worst overlap over the
radius and the number of bodies in the world (MuJoCo: the most pool geoms in use).

Part 2 (``--pareto``): ``--seeds`` streams (s = 0.2, box 12, height 16) replayed with the
default and with variants of the time step and the rest criterion; for each, the time per
sphere (CPU time of the engine's replay), the physics steps per sphere and the mean
porosity difference engine (caps minus lenses) - native (exact) with its standard error,
and whether it is on the Pareto front of time against |difference| (configurations that
leave spheres unsettled or overlap by 1% of a radius or more are not eligible).

Run::

    python benchmarks/bench_engine3d.py                          # both parts
    python benchmarks/bench_engine3d.py --sizes 1000 5000 --no-pareto --json out.json
    python benchmarks/bench_engine3d.py --engine mujoco --sizes 1000 10000 --no-pareto
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time
from typing import Any

import numpy as np

from porepack.domain import Box
from porepack.engines.bullet_replay import BulletConfig, BulletEngine
from porepack.engines.mujoco_replay import MujocoConfig, MujocoEngine
from porepack.engines.native.engine import NativeEngine
from porepack.measure.invariants import overlaps
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.compare import compare_runs

#: engine name -> (engine class, config class)
ENGINES: dict[str, tuple[Any, Any]] = {
    "bullet": (BulletEngine, BulletConfig),
    "mujoco": (MujocoEngine, MujocoConfig),
}

#: (label, overrides) of the Pareto part, by engine
MUJOCO_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("default", {}),
    ("pyramidal cone", {"cone": "pyramidal"}),
    ("dt 0.1, 2 substeps", {"dt": 0.1, "substeps": 2}),
    ("h 0.025, contact 0.05", {"substeps": 8, "contact_time": 0.05}),
    ("h 0.1, contact 0.2", {"substeps": 2, "contact_time": 0.2}),
    ("rest_time 0.5", {"rest_time": 0.5}),
    ("rest_move 0.01", {"rest_move": 0.01}),
    ("band_depth 3", {"band_depth": 3.0}),
)
BULLET_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("default", {}),
    ("dt 0.05, 1 substep", {"dt": 0.05, "substeps": 1}),
    ("dt 0.2, 4 substeps", {"dt": 0.2, "substeps": 4}),
    ("1 substep (h 0.1)", {"substeps": 1}),
    ("rest_time 0.5", {"rest_time": 0.5}),
    ("rest_move 0.01", {"rest_move": 0.01}),
    ("rest_time 2", {"rest_time": 2.0}),
    ("band_depth 3", {"band_depth": 3.0}),
)


def flatness(sizes: list[int], seed: int, engine: str = "bullet") -> dict[str, Any]:
    psd = WeightedNormalPSD(1.0, 0.2, weight_exponent=3)
    stream = ParticleStream(seed, psd, Box(14.0))
    cpu = time.process_time()
    run = ENGINES[engine][0]().replay(stream, height=1e9, max_grains=max(sizes))
    cpu = time.process_time() - cpu
    clock = np.asarray(run.info["clock"])
    every = int(run.info["clock_every"])
    rate = every / np.diff(np.r_[0.0, clock])
    if engine == "bullet":
        print(f"pybullet API {run.info['pybullet_api_version']}, {platform.machine()}")
    else:
        print(f"mujoco {run.info['mujoco_version']}, {platform.machine()}")
    print(f"{engine} spheres per second, blocks of {every} spheres:")
    for k in range(rate.size):
        print(f"  spheres {k * every:>6d}-{(k + 1) * every:<6d} {rate[k]:8.1f}")
    _, ov = overlaps(run.packing)
    out = {
        "sizes": sizes,
        "block": every,
        "block_rates": rate.tolist(),
        "overall_rate": run.packing.n / run.seconds,
        "cpu_rate": run.packing.n / cpu,
        "unsettled": int(run.unsettled.size),
        "unsettled_fraction": run.unsettled.size / run.packing.n,
        "overlap_max": float(ov.max()) if ov.size else 0.0,
        "max_bodies": run.info.get("max_bodies", run.info.get("max_pool")),
        "removed_statics": run.info["removed_statics"],
        "steps_per_sphere": run.info["steps"] / run.packing.n,
    }
    print(
        f"  overall {out['overall_rate']:.1f}/s wall clock, {out['cpu_rate']:.1f}/s of CPU "
        f"time; last/first block {rate[-1] / rate[0]:.2f}; "
        f"unsettled {out['unsettled']} ({100 * out['unsettled_fraction']:.2f}%); worst "
        f"overlap {out['overlap_max']:.2e} r; at most {out['max_bodies']} bodies "
        f"(mujoco: pool geoms); {out['steps_per_sphere']:.0f} {engine} steps a sphere"
    )
    return out


def eligible(row: dict[str, Any]) -> bool:
    """A configuration may be on the front if it leaves no sphere unsettled and overlaps
    stay below 1% of a radius (the targets of the spheres issue)."""
    return bool(row["unsettled"] == 0 and row["overlap_max"] < 0.01)


def mark_front(rows: list[dict[str, Any]]) -> None:
    """Set ``row["front"]``: eligible and no eligible row is at least as fast and as close."""
    for r in rows:
        r["front"] = eligible(r) and not any(
            o is not r
            and eligible(o)
            and o["us_per_sphere"] <= r["us_per_sphere"]
            and abs(o["difference"]) <= abs(r["difference"])
            and (o["us_per_sphere"], abs(o["difference"]))
            != (r["us_per_sphere"], abs(r["difference"]))
            for o in rows
        )


def pareto(seeds: int, engine_name: str = "bullet") -> list[dict[str, Any]]:
    psd = WeightedNormalPSD(1.0, 0.2, weight_exponent=3)
    rows = []
    variants = BULLET_VARIANTS if engine_name == "bullet" else MUJOCO_VARIANTS
    engine_cls, config_cls = ENGINES[engine_name]
    for label, over in variants:
        engine = engine_cls(config_cls(**over))
        diffs, secs, n, unsettled, worst, steps = [], 0.0, 0, 0, 0.0, 0
        for seed in range(seeds):
            stream = ParticleStream(seed, psd, Box(12.0))
            native = NativeEngine().replay(stream, height=16.0)
            cpu = time.process_time()
            run = engine.replay(stream, height=16.0)
            secs += time.process_time() - cpu
            c = compare_runs(native, run, seed=seed)
            diffs.append(c.difference)
            steps += run.info["steps"]
            n += run.packing.n
            unsettled += c.unsettled
            worst = max(worst, c.overlap_max)
        d = np.asarray(diffs)
        se = float(d.std(ddof=1) / math.sqrt(d.size)) if d.size > 1 else math.nan
        rows.append(
            {
                "variant": label,
                "overrides": over,
                "us_per_sphere": 1e6 * secs / n,
                "steps_per_sphere": steps / n,
                "difference": float(d.mean()),
                "se": se,
                "unsettled": unsettled,
                "overlap_max": worst,
            }
        )
    mark_front(rows)
    print(f"\n{'variant':<22} {'us/sphere':>10} {'steps':>6} {'difference':>11} {'s.e.':>7} "
          f"{'unsettled':>9} {'overlap':>8} front")  # fmt: skip
    for r in rows:
        print(
            f"{r['variant']:<22} {r['us_per_sphere']:10.0f} {r['steps_per_sphere']:6.0f} "
            f"{r['difference']:+11.4f} {r['se']:7.4f} {r['unsettled']:9d} "
            f"{r['overlap_max']:8.1e} {'yes' if r['front'] else 'no'}"
        )
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--engine", choices=tuple(ENGINES), default="bullet")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1_000, 2_000, 5_000])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--seeds", type=int, default=4, help="streams per Pareto variant")
    ap.add_argument("--no-flatness", action="store_true")
    ap.add_argument("--no-pareto", action="store_true")
    ap.add_argument("--json", default=None, help="also write the results here")
    args = ap.parse_args()
    start = time.perf_counter()
    result: dict[str, Any] = {
        "command": " ".join(["python benchmarks/bench_engine3d.py", *sys.argv[1:]]),
        "engine": args.engine,
    }
    if not args.no_flatness:
        result["flatness"] = flatness(sorted(args.sizes), args.seed, args.engine)
    if not args.no_pareto:
        result["pareto"] = pareto(args.seeds, args.engine)
    result["seconds"] = time.perf_counter() - start
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(result, fh, indent=2)


if __name__ == "__main__":
    main()
