"""Grains per second of the DEM engine's frozen protocol (LAMMPS), and its flatness with
pack size.

One stream (mu = 1, s = 0.2, periodic box or strip of side ``--width``) replayed with the
default `Material` up to ``--grains`` grains (no height stop); the throughput in
successive blocks of ``--block`` grains (it must stay flat as the pack grows: LAMMPS only
holds the settled grains the falling one can reach), the unsettled count, the worst
overlap (relative to the smaller radius) and the physics steps per grain. Rates are given
per wall-clock second and per CPU second of the process (LAMMPS runs in it, on one
thread): on a shared machine only the second measures the engine.

Run::

    python benchmarks/bench_dem.py --dim 3 --grains 1000
    python benchmarks/bench_dem.py --dim 3 --grains 10000 --json dem3d.json
    python benchmarks/bench_dem.py --dim 2 --grains 2000 --width 40
"""

from __future__ import annotations

import argparse
import itertools
import json
import platform
import time
from typing import Any

import numpy as np

from porepack.domain import Box, Strip
from porepack.engines.dem import DemEngine
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream


def bench(dim: int, grains: int, width: float, block: int, seed: int) -> dict[str, Any]:
    """Replay ``grains`` grains and return the throughput by block."""
    domain = Box(width) if dim == 3 else Strip(width)
    stream = ParticleStream(seed, WeightedNormalPSD(1.0, 0.2, weight_exponent=dim), domain)
    stream.take(0, 1)  # tabulate the PSD before the clock starts
    start = time.perf_counter()
    run = DemEngine().replay(stream, height=1e9, max_grains=grains)
    seconds = time.perf_counter() - start
    every = int(run.info["clock_every"])
    step = max(1, block // every)

    def rates(key: str) -> list[float]:
        marks = np.array([0.0, *run.info[key]])[::step]
        return [round(block / float(b - a), 2) for a, b in itertools.pairwise(marks)]

    return {
        "dim": dim,
        "grains": run.packing.n,
        "width": width,
        "seconds": seconds,
        "grains_per_second": run.packing.n / seconds,
        "cpu_seconds": run.info["cpu_seconds"],
        "grains_per_cpu_second": run.packing.n / run.info["cpu_seconds"],
        "block": block,
        "grains_per_second_by_block": rates("clock"),
        "grains_per_cpu_second_by_block": rates("cpu_clock"),
        "steps_per_grain": run.info["steps"] / run.packing.n,
        "unsettled": run.info["unsettled"],
        "worst_overlap": run.info["worst_overlap"],
        "top": float(run.packing.heights.max()),
        "machine": platform.processor() or platform.machine(),
    }


def main() -> None:
    """Parse the options, run, print (and write) the result."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dim", type=int, choices=(2, 3), default=3)
    ap.add_argument("--grains", type=int, default=1000)
    ap.add_argument("--width", type=float, default=14.0)
    ap.add_argument("--block", type=int, default=500)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", help="write the result to this file")
    args = ap.parse_args()
    out = bench(args.dim, args.grains, args.width, args.block, args.seed)
    print(json.dumps(out, indent=1))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)


if __name__ == "__main__":
    main()
