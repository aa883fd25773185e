"""Spheres per second and working memory of the sphere deposition kernel.

Reports, for each sigma/mu and number of spheres, in the periodic box of
``benchmarks.harness.SPHERE_BOX`` (mu = 1, weighted-normal radii with the 3D weight):
the kernel's throughput (compilation excluded by a warm-up call), the time per sphere
relative to the smallest size, events per sphere and the peak working memory of a whole
deposition beyond its output arrays (tracemalloc). ``python benchmarks/bench_study.py
native3d`` measures the same as part of the benchmark study.

Run::

    python benchmarks/bench_spheres.py                   # 10^4, 10^5, 10^6; s = 0, 0.4
    python benchmarks/bench_spheres.py --sizes 10000 100000 --s 0.2 --repeat 1
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.harness import (
    SPHERE_BOX,
    machine,
    sphere_kernel_seconds,
    sphere_stream,
    working_bytes,
)


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--s", type=float, nargs="+", default=[0.0, 0.4], help="sigma/mu values")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    ap.add_argument("--json", help="also write the results to this JSON file")
    args = ap.parse_args()

    info = machine()
    print(f"machine: {info['cores']} cores, {info['cpu']}; numba {info['numba']}, "
          f"porepack {info['porepack']}; box {SPHERE_BOX:g}, best of {args.repeat}")  # fmt: skip
    print()
    print("| s | spheres | spheres/s | us/sphere | vs smallest | events mean | max "
          "| working B/sphere |")  # fmt: skip
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    rows = []
    for s in args.s:
        stream = sphere_stream(s)
        x, y, r, theta = stream.take(0, max(args.sizes))
        sphere_kernel_seconds(x[:500], y[:500], r[:500], theta[:500], SPHERE_BOX)
        base = None
        for n in args.sizes:
            best, events, _ = min(
                (
                    sphere_kernel_seconds(x[:n], y[:n], r[:n], theta[:n], SPHERE_BOX)
                    for _ in range(args.repeat)
                ),
                key=lambda item: item[0],
            )
            us = 1e6 * best / n
            base = us if base is None else base
            row = {"s": s, "spheres": n, "seconds": best, "spheres_per_second": n / best,
                   "us_per_sphere": us, "events_mean": float(events.mean()),
                   "events_max": int(events.max()),
                   "working_bytes_per_sphere": working_bytes(stream, n)}  # fmt: skip
            rows.append(row)
            print(f"| {s:g} | {n:,} | {n / best:,.0f} | {us:.2f} | {us / base:.2f} | "
                  f"{row['events_mean']:.2f} | {row['events_max']} | "
                  f"{row['working_bytes_per_sphere']:.0f} |")  # fmt: skip
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"args": vars(args), "machine": info, "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
