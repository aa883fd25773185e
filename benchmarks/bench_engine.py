"""Disks per second of the pymunk engine and of the native rule on the same streams.

Replays one stream (mu = 30, sigma = 6, width 100 mu, periodic) with the default
`PymunkConfig` up to the largest size, and reports:

- the engine's throughput in successive blocks of 1000 disks (it must stay flat as the pack
  grows: only the moving disk is dynamic, statics are indexed by pymunk's bounding-box tree
  and only the band of reachable statics is kept);
- the overall disks per second of both engines at each size and their ratio (the native
  rule deposits the same stream prefix, compilation excluded by a warm-up);
- the porosity difference pymunk (shapely union) - native (exact) of the packs of each
  size, in the bulk window common to both.

Run::

    python benchmarks/bench_engine.py                   # 10^3, 10^4, 10^5 disks
    python benchmarks/bench_engine.py --sizes 1000 10000 --json out.json
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from porepack.engines.native.deposition import deposit_stream
from porepack.engines.pymunk_replay import PymunkEngine
from porepack.measure import porosity
from porepack.measure.union import union_porosity
from porepack.packing import Packing
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.crosscheck import common_window


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--sizes", type=int, nargs="+", default=[1_000, 10_000, 100_000])
    ap.add_argument("--mu", type=float, default=30.0)
    ap.add_argument("--sigma", type=float, default=6.0)
    ap.add_argument("--width-mu", type=float, default=100.0, help="strip width in units of mu")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", default=None, help="also write the results here")
    args = ap.parse_args()
    psd = WeightedNormalPSD(args.mu, args.sigma)
    stream = ParticleStream(args.seed, psd, args.width_mu * args.mu)
    sizes = sorted(args.sizes)
    deposit_stream(stream, height=1e15, max_grains=100)  # compile or load the kernel

    start = time.perf_counter()
    run = PymunkEngine().replay(stream, height=1e15, max_grains=sizes[-1])
    total = time.perf_counter() - start
    clock = np.asarray(run.info["clock"])
    every = int(run.info["clock_every"])
    block_rate = every / np.diff(np.r_[0.0, clock])
    print(f"pymunk {run.info['pymunk_version']}, {platform.processor() or platform.machine()}")
    print(f"engine disks per second, blocks of {every} disks (first to last):")
    for k in range(0, block_rate.size, max(1, block_rate.size // 10)):
        print(f"  disks {k * every:>7d}-{(k + 1) * every:<7d} {block_rate[k]:8.0f}")
    print(
        f"  all blocks: min {block_rate.min():.0f}, median {np.median(block_rate):.0f}, "
        f"max {block_rate.max():.0f}; last/first block {block_rate[-1] / block_rate[0]:.2f}"
    )
    rows = []
    print(f"\n{'disks':>8} {'native/s':>10} {'pymunk/s':>10} {'ratio':>7} {'diff phi':>9}")
    for n in sizes:
        t0 = time.perf_counter()
        native = deposit_stream(stream, height=1e15, max_grains=n)
        t_native = time.perf_counter() - t0
        t_engine = clock[n // every - 1] if n >= every else total
        p = run.packing
        sub = Packing(
            x=p.x[:n], y=p.y[:n], r=p.r[:n], support=p.support[:n], width=p.width,
            height=p.height, boundary=p.boundary, psd=p.psd, seed=p.seed, stop="max_grains",
        )  # fmt: skip
        w = common_window(native, sub)
        diff = union_porosity(sub, w) - porosity(native, w)
        row = {
            "disks": n,
            "native_per_s": n / t_native,
            "pymunk_per_s": n / t_engine,
            "ratio": (n / t_native) / (n / t_engine),
            "porosity_difference": diff,
            "window": w,
        }
        rows.append(row)
        print(
            f"{n:>8d} {row['native_per_s']:>10.0f} {row['pymunk_per_s']:>10.0f} "
            f"{row['ratio']:>7.0f} {diff:>+9.4f}"
        )
    print(
        f"\nstatics in the space at most {run.info['max_statics']} "
        f"(removed {run.info['removed_statics']}); unsettled {run.unsettled.size}"
    )
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"rows": rows, "block_rate": block_rate.tolist(), "clock_every": every}, fh)


if __name__ == "__main__":
    main()
