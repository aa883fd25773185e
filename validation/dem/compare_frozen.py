"""The sphere rule against the DEM (LAMMPS): porosity differences by seed.

The same streams as the Bullet campaign (`validation/engine3d/`: mu = 1, box side 4 d_max
rounded up and at least 12, target height 16) go through the native rule and through
`porepack.engines.dem.DemEngine` (``--settle``: frozen by default, collective, or rain at
``--rate``; default material unless a block says otherwise); both packs are measured in
the bulk window they share by
`porepack.study.compare.crosscheck_seed` (the DEM pack by caps minus the exact lenses of its
overlapping pairs). Writes ``results.csv`` (one row per pack) and ``summary.json`` (the
mean difference DEM minus rule per block and s, with the half width of its 95%
Student-t interval over seeds).

Run::

    python validation/dem/compare_frozen.py --seeds 4
    python validation/dem/compare_frozen.py --seeds 2 --s 0.2 --blocks default rolling=0.01
    python validation/dem/compare_frozen.py --seeds 2 --s 0.2 --settle rain --rate 0.05
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from porepack.domain import Box
from porepack.engines.dem import DemEngine, Material
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.crosscheck import crosscheck_seed

HERE = Path(__file__).resolve().parent
MU = 1.0
HEIGHT = 16.0

#: block name -> material overrides
BLOCKS: dict[str, dict[str, Any]] = {
    "default": {},
    "friction=1": {"friction": 1.0},
    "rolling=0.01": {"rolling_friction": 0.01},
    "rolling=0.3": {"rolling_friction": 0.3},
}


def width(s: float) -> float:
    """The box side at ``s``: 4 d_max rounded up, at least 12 (the Bullet campaign's)."""
    return max(12.0, float(math.ceil(8.0 * MU * (1.0 + 2.0 * s) - 1e-9)))


def run_one(block: str, s: float, seed: int, settle: str, rate: float) -> dict[str, Any]:
    """One pack of a block: the comparison's fields plus the DEM's own diagnostics."""
    psd = WeightedNormalPSD(MU, s * MU, weight_exponent=3)
    stream = ParticleStream(seed, psd, Box(width(s)))
    material = replace(Material(), **BLOCKS[block])
    engine = DemEngine(material=material, settle=settle, rate=rate)
    c, _, dem = crosscheck_seed(stream, engine, height=HEIGHT)
    row = {"block": block, "settle": settle, "rate": rate if settle == "rain" else "", "s": s,
           "width": width(s), "height": HEIGHT, **asdict(c)}  # fmt: skip
    row["window"] = list(c.window)
    row["dem_cpu_seconds"] = dem.info["cpu_seconds"]
    row["dem_worst_overlap"] = dem.info.get("worst_overlap", c.overlap_max)
    return row


def main() -> None:
    """Run the blocks, append to results.csv, rebuild summary.json."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--s", type=float, nargs="+", default=[0.0, 0.2, 0.35])
    ap.add_argument("--blocks", nargs="+", default=["default"], choices=sorted(BLOCKS))
    ap.add_argument("--settle", choices=("frozen", "collective", "rain"), default="frozen")
    ap.add_argument("--rate", type=float, default=0.01, help="rain: grains per area and time")
    ap.add_argument("--out", type=Path, default=HERE)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    results = args.out / "results.csv"
    rows: list[dict[str, Any]] = []
    if results.exists():
        with results.open() as fh:
            rows = list(csv.DictReader(fh))
    for block in args.blocks:
        for s in args.s:
            for seed in range(args.first_seed, args.first_seed + args.seeds):
                t = time.perf_counter()
                row = run_one(block, s, seed, args.settle, args.rate)
                rows.append({k: str(v) for k, v in row.items()})
                d = float(row["phi_engine_union"]) - float(row["phi_native"])
                took = time.perf_counter() - t
                print(f"{block} {args.settle} s={s} seed={seed}: n={row['n_engine']}"
                      f" DEM - rule = {d:+.4f} ({took:.0f} s)", flush=True)  # fmt: skip
                with results.open("w", newline="") as fh:
                    names = list(dict.fromkeys(k for r in rows for k in r))
                    w = csv.DictWriter(fh, fieldnames=names, restval="")
                    w.writeheader()
                    w.writerows(rows)
    summary = []
    keys = sorted({(r.get("settle", "frozen"), r.get("rate", ""), r["block"]) for r in rows})
    for settle, rate, block in keys:
        same = [
            r for r in rows
            if (r.get("settle", "frozen"), r.get("rate", ""), r["block"]) == (settle, rate, block)
        ]  # fmt: skip
        for s in sorted({float(r["s"]) for r in same}):
            mine = [r for r in same if float(r["s"]) == s]
            d = np.array([float(r["phi_engine_union"]) - float(r["phi_native"]) for r in mine])
            half = (
                float(stats.t.ppf(0.975, d.size - 1) * d.std(ddof=1) / np.sqrt(d.size))
                if d.size > 1
                else math.nan
            )
            summary.append({
                "settle": settle, "rate": rate, "block": block, "s": s, "seeds": int(d.size),
                "phi_rule_mean": float(np.mean([float(r["phi_native"]) for r in mine])),
                "phi_dem_mean": float(np.mean([float(r["phi_engine_union"]) for r in mine])),
                "difference_mean": float(d.mean()), "ci95_half_width": half,
                "grains_mean": float(np.mean([float(r["n_engine"]) for r in mine])),
                "dem_cpu_seconds": float(np.mean([float(r["dem_cpu_seconds"]) for r in mine])),
                "worst_overlap": max(float(r["dem_worst_overlap"]) for r in mine),
                "unsettled": sum(int(r["unsettled"]) for r in mine),
            })  # fmt: skip
    meta = {"command": "python " + " ".join(sys.argv), "material": asdict(Material())}
    (args.out / "summary.json").write_text(json.dumps({**meta, "blocks": summary}, indent=1))


if __name__ == "__main__":
    main()
