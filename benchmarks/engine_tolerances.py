"""Measure the tolerances of the pymunk regression tests (tests/test_validation_pymunk.py).

Replays the test streams (mu = 1, sigma = 0.2, width 40, height 30; seeds 0..N-1) with the
default `PymunkConfig` and prints, over the seeds: the per-seed porosity difference
pymunk (union) - native (exact), its mean and standard deviation, the smallest position
prefix, the worst overlap, the deepest a disk sinks into the floor and the unsettled
disks. The regression tests use these numbers (their docstrings quote the output of the
default run).

Run::

    python benchmarks/engine_tolerances.py            # 24 seeds, about 30 s
"""

from __future__ import annotations

import argparse

import numpy as np

from porepack.engines.pymunk_replay import PymunkEngine
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.crosscheck import aggregate, crosscheck_seed


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--seeds", type=int, default=24)
    ap.add_argument("--sigma", type=float, default=0.2)
    ap.add_argument("--width", type=float, default=40.0)
    ap.add_argument("--height", type=float, default=30.0)
    args = ap.parse_args()
    engine = PymunkEngine()
    rows = []
    depths = []
    for seed in range(args.seeds):
        stream = ParticleStream(seed, WeightedNormalPSD(1.0, args.sigma), args.width)
        row, _, run = crosscheck_seed(stream, engine, height=args.height)
        rows.append(row)
        p = run.packing
        depths.append(float(np.max(p.r - p.y)))
        print(
            f"seed {seed:3d}  diff {row.difference:+.5f}  prefix {row.prefix:3d}  "
            f"overlap max {row.overlap_max:.2e}  floor depth {depths[-1]:.1e}  "
            f"unsettled {row.unsettled}  union bias {row.union_bias:+.1e}",
            flush=True,
        )
    agg = aggregate(rows)
    d = np.array([r.difference for r in rows])
    first4 = d[:4].mean()
    print(
        f"\nmean diff {agg.difference_mean:+.5f}  sd {agg.difference_sd:.5f}  "
        f"95% CI [{agg.ci_low:+.5f}, {agg.ci_high:+.5f}]  |diff| max {np.abs(d).max():.5f}\n"
        f"mean of seeds 0-3 {first4:+.5f}  prefix min {agg.prefix_min} "
        f"(seeds 0-3: {min(r.prefix for r in rows[:4])})  overlap max {agg.overlap_max:.2e}  "
        f"unsettled {agg.unsettled}  union bias max {agg.union_bias_max:.1e}\n"
        f"floor depth max {max(depths):.1e} (seeds 0-3: {max(depths[:4]):.1e})"
    )


if __name__ == "__main__":
    main()
