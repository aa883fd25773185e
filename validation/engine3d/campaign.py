"""The 3D cross-check campaign: the sphere rule against mechanics over a grid of PSDs.

``--engine bullet`` (the default) writes next to this file; ``--engine mujoco`` replays
the same streams through the MuJoCo engine and writes into ../engine3d-mujoco/.

For every relative width s = sigma/mu in GRID (mu = 1), SEEDS streams of spheres are
replayed by the native rule and by the Bullet engine with its default parameters, and
compared (`porepack.study.crosscheck`: native porosity exact, Bullet porosity by caps minus
lenses, in the bulk window common to both packs). The box side is the smallest allowed,
4 d_max rounded up (at least 12), the target height 16. Sensitivity blocks repeat s = 0.2
with other damping rates, friction and rolling friction (the time step is varied by
benchmarks/bench_engine3d.py); the block "test" is the geometry of the regression test in
tests/test_validation_bullet.py (s = 0.1, box 10, height 14), whose spread sets that
test's tolerance. Writes, next to this file:

    results.csv     one row per (block, s, seed): every field of SeedCrossCheck
    excluded.csv    packs left out: no bulk window common to both packs (a tall d_max in
                    a short pack), with the message; listed again in summary.json
    summary.json    per (block, s): the aggregate (mean difference, 95% CI, ...)
    difference.png  mean porosity difference Bullet - native with its CI against s
    porosity.png    porosity native against Bullet, every seed of the default block

Regenerate (the full campaign, 30 seeds per s and 12 per sensitivity block: about 300
packs, 1.5 to 2 hours on two free cores)::

    python validation/engine3d/campaign.py --jobs 2
    python validation/engine3d/campaign.py --jobs 2 --engine mujoco

``--seeds N``, ``--sensitivity-seeds N`` and ``--test-seeds N`` run fewer seeds, and
``--first-seed K`` appends seeds from K on to an earlier run;
``--summary-only`` rebuilds summary.json and the figures from results.csv (rows are
appended as packs finish, so an interrupted run keeps what it did).
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the repository root: benchmarks

from benchmarks.campaign_figures import plot_campaign
from porepack.domain import Box
from porepack.engines.bullet_replay import BulletConfig, BulletEngine
from porepack.engines.mujoco_replay import MujocoConfig, MujocoEngine
from porepack.errors import InputError
from porepack.io.jsonfiles import write_json
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.crosscheck import SeedCrossCheck, aggregate, crosscheck_seed
from porepack.study.executors import LocalExecutor

HERE = Path(__file__).resolve().parent
#: engine name -> (engine class, config class, its label in figures, default output folder)
ENGINES: dict[str, tuple[Any, Any, str, Path]] = {
    "bullet": (BulletEngine, BulletConfig, "Bullet", HERE),
    "mujoco": (MujocoEngine, MujocoConfig, "MuJoCo", HERE.parent / "engine3d-mujoco"),
}
MU = 1.0
#: target height, in units of mu; the box side is `width(s)`
HEIGHT = 16.0
GRID = (0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35)
SEEDS = 30
SENSITIVITY_SEEDS = 12
TEST_SEEDS = 12
#: (block name, s values, seeds, config overrides, width or None for width(s), height)
Block = tuple[str, tuple[float, ...], int, dict[str, Any], float | None, float]
#: (block name, config overrides) of the sensitivity blocks, all at s = 0.2
SENSITIVITY: tuple[tuple[str, dict[str, Any]], ...] = (
    ("damping=0.2", {"damping": 0.2}),
    ("damping=1.5", {"damping": 1.5}),
    ("friction=0.5", {"friction": 0.5}),
    ("rolling=0", {"rolling_friction": 0.0}),
    ("rolling=0.03", {"rolling_friction": 0.03}),
)


#: sensitivity blocks of the MuJoCo campaign only: its contact stiffness and friction cone
MUJOCO_SENSITIVITY: tuple[tuple[str, dict[str, Any]], ...] = (
    ("step=0.025", {"substeps": 8, "contact_time": 0.05}),
    ("cone=pyramidal", {"cone": "pyramidal"}),
)


def width(s: float) -> float:
    """The box side at ``s``: the smallest allowed (4 d_max, rounded up), at least 12."""
    return max(12.0, float(math.ceil(4.0 * 2.0 * MU * (1.0 + 2.0 * s))))


def blocks(
    seeds: int, sensitivity_seeds: int, test_seeds: int, engine: str = "bullet"
) -> list[Block]:
    extra = MUJOCO_SENSITIVITY if engine == "mujoco" else ()
    return [
        ("default", GRID, seeds, {}, None, HEIGHT),
        ("test", (0.1,), test_seeds, {}, 10.0, 14.0),
        *(
            (name, (0.2,), sensitivity_seeds, over, None, HEIGHT)
            for name, over in (*SENSITIVITY, *extra)
        ),
    ]


def run_job(job: tuple[str, str, float, int, dict[str, Any], float, float]) -> dict[str, Any]:
    """One pack of one block: the comparison row."""
    kind, name, s, seed, over, side, height = job
    engine_cls, config_cls, _, _ = ENGINES[kind]
    engine = engine_cls(config_cls(**over))
    psd = WeightedNormalPSD(MU, s * MU, weight_exponent=3)
    stream = ParticleStream(seed, psd, Box(side))
    info = {"block": name, "s": s, "mu": MU, "sigma": s * MU, "width": side, "height": height}
    try:
        c, _, _ = crosscheck_seed(stream, engine, height=height)
    except InputError as exc:  # no bulk window common to both packs: left out, and counted
        return {**info, "seed": seed, "excluded": str(exc)}
    return {**info, **c.to_dict()}


COMMAND = "python validation/engine3d/campaign.py --jobs 2"


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--seeds", type=int, default=SEEDS, help="seeds per s of the default block")
    ap.add_argument("--sensitivity-seeds", type=int, default=SENSITIVITY_SEEDS)
    ap.add_argument("--test-seeds", type=int, default=TEST_SEEDS)
    ap.add_argument("--jobs", type=int, default=1, help="worker processes")
    ap.add_argument("--engine", choices=tuple(ENGINES), default="bullet")
    ap.add_argument("--out", type=Path, default=None, help="default: the engine's folder")
    ap.add_argument("--no-sensitivity", action="store_true")
    ap.add_argument("--summary-only", action="store_true", help="rebuild from results.csv")
    ap.add_argument(
        "--only", default=None, metavar="BLOCK,...",
        help="run only these blocks and append their rows to results.csv",
    )  # fmt: skip
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        dest="settings",
        help="an engine parameter for every block (repeatable), e.g. --set cone=pyramidal",
    )
    ap.add_argument(
        "--first-seed", type=int, default=0, help="start every block at this seed and "
        "append to results.csv (to add seeds to an earlier run)",
    )  # fmt: skip
    args = ap.parse_args()
    base = parse_settings(args.settings, ENGINES[args.engine][1])
    if args.out is None:
        args.out = ENGINES[args.engine][3]
    plan = blocks(args.seeds, args.sensitivity_seeds, args.test_seeds, args.engine)
    if args.no_sensitivity:
        plan = plan[:1]
    only = None if args.only is None else set(args.only.split(","))
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "results.csv"
    start = time.perf_counter()
    if not args.summary_only:
        from tqdm import tqdm

        jobs = [
            (args.engine, name, s, seed, {**base, **over}, width(s) if w is None else w, h)
            for name, ss, n, over, w, h in plan
            if only is None or name in only
            for s in ss
            for seed in range(args.first_seed, args.first_seed + n)
        ]
        # small packs first, so a partial run covers every block
        jobs.sort(key=lambda j: (j[3], j[1] != "default", j[2]))
        append = (args.first_seed > 0 or only is not None) and path.exists()
        with open(path, "a" if append else "w", newline="") as fh:
            writer: csv.DictWriter[str] | None = None
            done = LocalExecutor(args.jobs).map_unordered(run_job, jobs)
            for row in tqdm(done, total=len(jobs), desc="campaign", unit="pack"):
                if "excluded" in row:
                    record_excluded(args.out / "excluded.csv", row)
                    continue
                if writer is None:
                    writer = csv.DictWriter(fh, fieldnames=list(row))
                    if not append:
                        writer.writeheader()
                writer.writerow(row)
                fh.flush()
    rows = read_rows(path)
    command = " ".join(["python validation/engine3d/campaign.py", *sys.argv[1:]])
    summarize(
        rows, plan, args.out, seconds=time.perf_counter() - start, command=command,
        engine=args.engine, settings=base,
    )  # fmt: skip


def parse_settings(settings: list[str], config_cls: Any) -> dict[str, Any]:
    """``NAME=VALUE`` strings as config overrides, each value typed as the field's default."""
    base: dict[str, Any] = {}
    defaults = config_cls().to_dict()
    for item in settings:
        name, sep, text = item.partition("=")
        if not sep or name not in defaults:
            known = ", ".join(sorted(defaults))
            raise SystemExit(f"--set {item!r}: give NAME=VALUE with NAME one of {known}")
        kind = type(defaults[name]) if defaults[name] is not None else float
        base[name] = text if kind is str else kind(text)
    config_cls(**base)  # the engine's own checks
    return base


def record_excluded(path: Path, row: dict[str, Any]) -> None:
    """Append a pack left out (no common bulk window) to ``excluded.csv``."""
    fields = ["block", "s", "seed", "width", "height", "excluded"]
    new = not path.exists()
    with open(path, "a", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        if new:
            writer.writeheader()
        writer.writerow(row)


def read_excluded(path: Path) -> list[dict[str, Any]]:
    """The packs left out so far (none if ``excluded.csv`` does not exist)."""
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        return [dict(r) for r in csv.DictReader(fh)]


def read_rows(path: Path) -> list[dict[str, Any]]:
    """The rows of results.csv with numbers parsed."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    out = []
    for r in rows:
        d: dict[str, Any] = {}
        for k, v in r.items():
            if k in ("block", "engine"):
                d[k] = v
            elif k in ("seed", "n_native", "n_engine", "prefix", "unsettled"):
                d[k] = int(v)
            else:
                d[k] = float(v)
        out.append(d)
    return out


def comparison(row: dict[str, Any]) -> SeedCrossCheck:
    """The SeedCrossCheck a CSV row was written from."""
    keep = {k: v for k, v in row.items() if k in SeedCrossCheck.__dataclass_fields__}
    keep["window"] = (row["window_y0"], row["window_y1"])
    return SeedCrossCheck(**keep)


def _block_order(item: tuple[tuple[str, float], Any]) -> tuple[bool, str, float]:
    (name, s), _ = item
    return name != "default", name, s


def summarize(
    rows: list[dict[str, Any]],
    plan: list[Block],
    out: Path,
    seconds: float,
    command: str,
    engine: str = "bullet",
    settings: dict[str, Any] | None = None,
) -> None:
    _, config_cls, label, _ = ENGINES[engine]
    groups: dict[tuple[str, float], list[SeedCrossCheck]] = {}
    for r in sorted(rows, key=lambda r: (r["block"], r["s"], r["seed"])):
        groups.setdefault((r["block"], r["s"]), []).append(comparison(r))
    overrides = {b[0]: b[3] for b in plan}
    sides = {(r["block"], r["s"]): (r["width"], r["height"]) for r in rows}
    summary = {
        "command": command,
        "full_campaign": COMMAND + ("" if engine == "bullet" else f" --engine {engine}"),
        "engine": engine,
        "mu": MU,
        "default_config": config_cls(**(settings or {})).to_dict(),
        "seconds": seconds,
        "rows": len(rows),
        "excluded": read_excluded(out / "excluded.csv"),
        "blocks": [
            {
                "block": name,
                "s": s,
                "overrides": overrides.get(name, {}),
                "width": sides[(name, s)][0],
                "height": sides[(name, s)][1],
                "engine_spheres_per_second": sum(c.n_engine for c in cs)
                / sum(c.seconds_engine for c in cs),
                **aggregate(cs).to_dict(),
            }
            for (name, s), cs in sorted(groups.items(), key=_block_order)
        ],
    }
    for block in summary["blocks"]:
        if block["block"] not in ("default", "test"):
            block["engine_minus_default"] = paired(rows, block["block"], block["s"])
    write_json(out / "summary.json", summary)
    figures(summary, rows, out, label)


def paired(rows: list[dict[str, Any]], name: str, s: float) -> dict[str, float] | None:
    """Engine porosity of block ``name`` minus that of the default block, seed by seed at
    the same s: mean and standard error over the seeds both have (None for fewer than 2)."""
    base = {r["seed"]: r["phi_engine_union"] for r in rows if r["block"] == "default"
            and r["s"] == s}  # fmt: skip
    d = [r["phi_engine_union"] - base[r["seed"]] for r in rows
         if r["block"] == name and r["s"] == s and r["seed"] in base]  # fmt: skip
    if len(d) < 2:
        return None
    mean = sum(d) / len(d)
    sd = math.sqrt(sum((v - mean) ** 2 for v in d) / (len(d) - 1))
    return {"mean": mean, "se": sd / math.sqrt(len(d)), "seeds": len(d)}


def figures(
    summary: dict[str, Any], rows: list[dict[str, Any]], out: Path, label: str = "Bullet"
) -> None:
    others = [b for b in summary["blocks"] if b["block"] not in ("default", "test")]
    plot_campaign(
        out,
        summary,
        rows,
        engine=label,
        sensitivity=[(0.004 * (k + 1), b) for k, b in enumerate(others)],
        native_label="porosity, native sphere rule (exact)",
        engine_label=f"porosity, {label} (caps minus lenses)",
        legend_columns=2,
    )


if __name__ == "__main__":
    main()
