"""Does a pile at rest stay put? The creep of pymunk's solver, against its resolution.

For each relative width s = sigma/mu in --s, each seed and each solver setting of
--solvers (``SUBSTEPSxITERATIONS``), one stream is replayed with every settled disk left
dynamic (``settle="collective"``, freeze depth inf, the strip and height of ``study.py``),
then held for --hold time units with nothing dropped (``hold_time``). A sound solver keeps
a pile at rest where it is; how far the disks move during the hold is the solver's creep.
Writes ``stay_put.csv`` (one row per s, seed and solver) into --out and prints it.

Regenerate (about 20 minutes on two busy cores)::

    python validation/collective/stay_put.py
"""

from __future__ import annotations

import argparse
import csv
import math
import time
import warnings
from pathlib import Path

from porepack.domain import Strip
from porepack.engines.pymunk_replay import PymunkConfig, PymunkEngine
from porepack.psd import make_psd
from porepack.stream import ParticleStream

HERE = Path(__file__).resolve().parent


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--s", type=float, nargs="+", default=[0.2, 0.35])
    ap.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 per s")
    ap.add_argument("--solvers", nargs="+", default=["2x10", "8x10", "8x20", "16x40"])
    ap.add_argument("--hold", type=float, default=200.0, help="hold time, sqrt(rbar/g)")
    ap.add_argument("--width", type=float, default=16.0)
    ap.add_argument("--height", type=float, default=22.0)
    ap.add_argument("--out", type=Path, default=HERE)
    args = ap.parse_args()
    rows = []
    for s in args.s:
        psd = make_psd("weighted-normal", 1.0, s, weight_exponent=2)
        for seed in range(args.seeds):
            stream = ParticleStream(seed, psd, Strip(args.width))
            for solver in args.solvers:
                substeps, iterations = (int(v) for v in solver.split("x"))
                cfg = PymunkConfig(
                    settle="collective", freeze_depth=math.inf, hold_time=args.hold,
                    substeps=substeps, iterations=iterations,
                )  # fmt: skip
                start = time.process_time()
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")  # unsettled drops are counted below
                    run = PymunkEngine(cfg).replay(stream, height=args.height)
                row = {
                    "s": s,
                    "seed": seed,
                    "substeps": substeps,
                    "iterations": iterations,
                    "disks": run.packing.n,
                    "unsettled": int(run.unsettled.size),
                    "hold_creep_median": run.info["hold_creep_median"],
                    "hold_creep_max": run.info["hold_creep_max"],
                    "cpu_seconds": time.process_time() - start,
                }
                rows.append(row)
                print(", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
                                for k, v in row.items()), flush=True)  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "stay_put.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
