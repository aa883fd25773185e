"""Does a pile at rest stay put? The creep of pymunk's solver, against its resolution.

For each relative width s = sigma/mu in --s, each seed and each solver setting of
--solvers (``SUBSTEPSxITERATIONS``), one stream is replayed with every settled disk left
dynamic (``settle="collective"``, freeze depth inf, the strip and height of ``study.py``),
then held for --hold time units with nothing dropped (``hold_time``). A sound solver keeps
a pile at rest where it is; how far the disks move during the hold is the solver's creep.
Writes ``stay_put.csv`` (one row per s, seed and solver) into --out and prints it.

``--engine bullet`` does the same with spheres in a periodic box (--width is its side,
default 12): Bullet's collective mode needs a finite freeze depth below its band depth,
so spheres more than one largest diameter below the surface are frozen (--freeze-depth),
and it writes ``stay_put3d.csv``.

Regenerate (about 20 and 10 minutes on two busy cores)::

    python validation/collective/stay_put.py --seeds 2
    python validation/collective/stay_put.py --engine bullet --s 0.2 --seeds 1 --solvers 2x10 8x50
"""

from __future__ import annotations

import argparse
import csv
import math
import time
import warnings
from pathlib import Path

from porepack.domain import Box, Strip
from porepack.engines.bullet_replay import BulletConfig, BulletEngine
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
    ap.add_argument("--engine", choices=("pymunk", "bullet"), default="pymunk")
    ap.add_argument("--width", type=float, default=None, help="default 16 (2D), 12 (3D)")
    ap.add_argument("--height", type=float, default=None, help="default 22 (2D), 8 (3D)")
    ap.add_argument("--freeze-depth", type=float, default=None, help="default inf (2D), 1 (3D)")
    ap.add_argument("--out", type=Path, default=HERE)
    args = ap.parse_args()
    dim = 3 if args.engine == "bullet" else 2
    width = args.width if args.width is not None else (12.0 if dim == 3 else 16.0)
    height = args.height if args.height is not None else (8.0 if dim == 3 else 22.0)
    depth = args.freeze_depth if args.freeze_depth is not None else (1.0 if dim == 3 else math.inf)
    rows = []
    for s in args.s:
        psd = make_psd("weighted-normal", 1.0, s, weight_exponent=dim)
        for seed in range(args.seeds):
            stream = ParticleStream(seed, psd, Box(width) if dim == 3 else Strip(width))
            for solver in args.solvers:
                substeps, iterations = (int(v) for v in solver.split("x"))
                config, engine = (BulletConfig, BulletEngine) if dim == 3 else (
                    PymunkConfig, PymunkEngine
                )  # fmt: skip
                cfg = config(
                    settle="collective", freeze_depth=depth, hold_time=args.hold,
                    substeps=substeps, iterations=iterations,
                )  # fmt: skip
                start = time.process_time()
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")  # unsettled drops are counted below
                    run = engine(cfg).replay(stream, height=height)  # type: ignore[arg-type]
                row = {
                    "s": s,
                    "seed": seed,
                    "substeps": substeps,
                    "iterations": iterations,
                    "grains": run.packing.n,
                    "held": run.info["hold_grains"],
                    "unsettled": int(run.unsettled.size),
                    "hold_creep_median": run.info["hold_creep_median"],
                    "hold_creep_max": run.info["hold_creep_max"],
                    "cpu_seconds": time.process_time() - start,
                }
                rows.append(row)
                print(", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
                                for k, v in row.items()), flush=True)  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    name = "stay_put3d.csv" if dim == 3 else "stay_put.csv"
    with open(args.out / name, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
