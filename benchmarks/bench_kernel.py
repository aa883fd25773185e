"""Disks per second and working memory of the native deposition kernel.

Reports, for 10^4, 10^5 and 10^6 disks at mu = 30, sigma = 6 on a wide periodic strip:
the kernel's throughput (compilation excluded: the kernel is compiled, or loaded from
numba's cache, by a warm-up call first), the time per disk relative to the smallest size,
and the peak working memory of a whole ``porepack.simulate`` call beyond its output arrays
(measured with tracemalloc, which sees numpy's allocations).

Run::

    python benchmarks/bench_kernel.py            # the table in docs/benchmarks.md
    python benchmarks/bench_kernel.py --sizes 10000 100000 --repeat 3 --json out.json
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
from pathlib import Path

import numpy as np

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import porepack
from benchmarks.harness import kernel_seconds, machine, working_bytes
from porepack.psd import make_psd
from porepack.stream import ParticleStream


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--mu", type=float, default=30.0)
    ap.add_argument("--sigma", type=float, default=6.0)
    ap.add_argument(
        "--width",
        type=float,
        default=20_000.0,
        help="strip width (periodic; 240 largest diameters)",
    )
    ap.add_argument("--repeat", type=int, default=5, help="best of this many runs")
    ap.add_argument("--json", help="also write the results to this JSON file")
    args = ap.parse_args()

    psd = make_psd("weighted-normal", args.mu, args.sigma)
    stream = ParticleStream(seed=1, psd=psd, domain=args.width)
    x, r, t = stream.take(0, max(args.sizes))
    kernel_seconds(x[:1000], r[:1000], t[:1000], args.width, psd.rmax)  # compile / load
    output_bytes = 3 * 8 + 2 * 4 + 4  # x, y, r (float64), support (2 x int32), events

    rows = []
    for n in args.sizes:
        best = min(
            kernel_seconds(x[:n], r[:n], t[:n], args.width, psd.rmax)[0]
            for _ in range(args.repeat)
        )
        extra = working_bytes(stream, n)
        out = output_bytes * n
        rows.append(
            {"disks": n, "seconds": best, "disks_per_second": n / best,
             "us_per_disk": 1e6 * best / n, "working_bytes_per_disk": extra,
             "output_bytes_per_disk": out / n}
        )  # fmt: skip
    base = rows[0]["us_per_disk"]
    cpu = machine()["cpu"]
    print(
        f"machine: {os.cpu_count()} cores, {cpu}; python {platform.python_version()}, "
        f"numpy {np.__version__}, porepack {porepack.__version__}"
    )
    print(f"mu={args.mu:g} sigma={args.sigma:g} width={args.width:g} periodic, "
          f"best of {args.repeat}")  # fmt: skip
    print()
    print(
        "| disks | seconds | disks/s | us/disk | vs smallest | working MiB "
        "| working B/disk | output B/disk |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for row in rows:
        print(
            f"| {row['disks']:,} | {row['seconds']:.4f} | {row['disks_per_second']:,.0f} | "
            f"{row['us_per_disk']:.3f} | {row['us_per_disk'] / base:.2f} | "
            f"{row['working_bytes_per_disk'] * row['disks'] / 2**20:.2f} | "
            f"{row['working_bytes_per_disk']:.0f} | {row['output_bytes_per_disk']:.0f} |"
        )
    if len(rows) >= 2:
        a, b = rows[-2], rows[-1]
        slope = (
            b["working_bytes_per_disk"] * b["disks"] - a["working_bytes_per_disk"] * a["disks"]
        ) / (b["disks"] - a["disks"])
        fixed = a["working_bytes_per_disk"] * a["disks"] - slope * a["disks"]
        print()
        print(
            f"working memory grows by {slope:.1f} bytes per disk beyond the output arrays "
            f"(intercept {fixed / 2**20:.2f} MiB); at small sizes the peak is the one-off "
            "construction of the PSD table instead"
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"args": vars(args), "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
