"""The pymunk cross-check campaign: native rule against mechanics over a grid of PSDs.

For every relative width s = sigma/mu in GRID (mu = 30), SEEDS streams are replayed by the
native rule and by the pymunk engine with its default parameters, and compared
(`porepack.study.crosscheck`). A sensitivity block repeats s = 0.2 with other damping
rates and a low friction. Writes, next to this file:

    results.csv     one row per (block, s, seed): every field of SeedCrossCheck
    summary.json    per (block, s): the aggregate (mean difference, 95% CI, ...)
    difference.png  mean porosity difference engine - native with its CI against s
    porosity.png    porosity native against engine, every seed

Regenerate (about 4 minutes on one core of the development machine)::

    python validation/engine/campaign.py
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository root: benchmarks

from tqdm import tqdm

from benchmarks.campaign_figures import plot_campaign
from porepack.engines.pymunk_replay import PymunkConfig, PymunkEngine
from porepack.io.packfiles import write_json
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.crosscheck import aggregate, crosscheck_seed

HERE = Path(__file__).resolve().parent
MU = 30.0
WIDTH = 80 * MU
HEIGHT = 60 * MU
GRID = (0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35)
SEEDS = 30
#: (block name, s values, seeds, config overrides)
SENSITIVITY = (
    ("damping=0.3", (0.2,), 12, {"damping": 0.3}),
    ("damping=1", (0.2,), 12, {"damping": 1.0}),
    ("damping=6", (0.2,), 12, {"damping": 6.0}),
    ("friction=1", (0.2,), 12, {"friction": 1.0}),
)


def blocks(seeds: int) -> list[tuple[str, tuple[float, ...], int, dict[str, float]]]:
    return [("default", GRID, seeds, {}), *SENSITIVITY]


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--seeds", type=int, default=SEEDS, help="seeds per s of the default block")
    ap.add_argument("--out", type=Path, default=HERE)
    ap.add_argument("--no-sensitivity", action="store_true")
    args = ap.parse_args()
    plan = blocks(args.seeds)
    if args.no_sensitivity:
        plan = plan[:1]
    jobs = [(name, s, seed, over) for name, ss, n, over in plan for s in ss for seed in range(n)]
    rows: list[dict[str, object]] = []
    comps: dict[tuple[str, float], list] = {}
    start = time.perf_counter()
    for name, s, seed, over in tqdm(jobs, desc="campaign", unit="pack"):
        engine = PymunkEngine(PymunkConfig(**over))
        stream = ParticleStream(seed, WeightedNormalPSD(MU, s * MU), WIDTH)
        c, _, _ = crosscheck_seed(stream, engine, height=HEIGHT)
        comps.setdefault((name, s), []).append(c)
        rows.append({"block": name, "s": s, "mu": MU, "sigma": s * MU, **c.to_dict()})
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "results.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    summary = {
        "command": "python validation/engine/campaign.py",
        "mu": MU,
        "width": WIDTH,
        "height": HEIGHT,
        "default_config": PymunkConfig().to_dict(),
        "seconds": time.perf_counter() - start,
        "blocks": [
            {"block": name, "s": s, "overrides": dict(plan_over), **aggregate(cs).to_dict()}
            for (name, s), cs in comps.items()
            for plan_over in [next(o for b, _, _, o in plan if b == name)]
        ],
    }
    write_json(args.out / "summary.json", summary)
    figures(summary, rows, args.out)


def figures(summary: dict, rows: list[dict[str, object]], out: Path) -> None:
    others = [b for b in summary["blocks"] if b["block"] != "default"]
    plot_campaign(
        out,
        summary,
        rows,
        engine="pymunk",
        sensitivity=[(0.004 * (1 + len(b["block"]) % 4), b) for b in others],
        native_label="porosity, native rule (exact)",
        engine_label="porosity, pymunk (shapely union)",
    )


if __name__ == "__main__":
    main()
