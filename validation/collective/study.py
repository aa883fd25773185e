"""Collective settling: do deposited grains stay put? The rule, frozen and collective replays.

For every relative width s = sigma/mu in --s and every seed, one stream is deposited by the
native rule, replayed by the physics engine with settled grains frozen (``settle="frozen"``)
and replayed again with settled grains dynamic down to each freeze depth of --depths
(``settle="collective"``, ``docs/collective-design.md``). The three packs are measured in
one window common to them (`porepack.study.settling`). Writes, into --out:

    results.csv        one row per (s, seed, freeze depth): porosities, differences,
                       displacement statistics (every field of SettlingComparison)
    displacements.npz  every grain's displacement in radii, key "s<s>_seed<k>_depth<D>",
                       and the height where it first rested, key "..._rest_height"
    summary.json       per (s, depth): mean differences with 95% Student-t intervals over
                       seeds and the pooled displacement statistics
    displacement.png   distribution of displacements (complementary CDF) per s and depth
    porosity.png       porosity differences collective - frozen and collective - rule

Regenerate (2D, pymunk; about 40 minutes on two busy cores)::

    python validation/collective/study.py --dim 2 --jobs 2

3D (the bullet engine, its config fields ``settle`` and ``freeze_depth``)::

    python validation/collective/study.py --dim 3 --jobs 2 --out validation/collective/3d
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from porepack.domain import Box, Strip
from porepack.engines.registry import get_engine
from porepack.errors import InputError
from porepack.io.jsonfiles import write_json
from porepack.psd import make_psd
from porepack.stream import ParticleStream
from porepack.study.settling import (
    aggregate_settling,
    compare_settling,
    displacements,
    frozen_twin,
)

HERE = Path(__file__).resolve().parent
#: Engine and box per dimension: (engine, width and height in mean radii).
SETUP = {2: ("pymunk", 16.0, 22.0), 3: ("bullet", 14.0, 20.0)}


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",")]


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--dim", type=int, choices=(2, 3), default=2)
    ap.add_argument("--s", type=_floats, default=[0.0, 0.2, 0.35], help="sigma/mu values")
    ap.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 per s")
    ap.add_argument(
        "--depths",
        type=_floats,
        default=None,
        help="freeze depths, inf for none (default 2D: 1,2,4,inf; 3D: 1,2)",
    )
    ap.add_argument("--width", type=float, default=None, help="width (box side), mean radii")
    ap.add_argument("--height", type=float, default=None, help="target height, mean radii")
    ap.add_argument(
        "--hold-time",
        type=float,
        default=None,
        help="hold each collective pile this long after the last drop and report its creep "
        "(default 100 in 2D; 0: no hold)",
    )
    ap.add_argument("--jobs", type=int, default=1, help="worker processes")
    ap.add_argument("--out", type=Path, default=None, help="default: this folder (2D), 3d/")
    args = ap.parse_args(argv)
    engine, width, height = SETUP[args.dim]
    args.engine = engine
    args.width = width if args.width is None else args.width
    args.height = height if args.height is None else args.height
    if args.depths is None:
        args.depths = [1.0, 2.0, 4.0, math.inf] if args.dim == 2 else [1.0, 2.0]
    if args.hold_time is None:
        args.hold_time = 100.0 if args.dim == 2 else 0.0
    if args.out is None:
        args.out = HERE if args.dim == 2 else HERE / "3d"
    return args


def one_stream(
    job: tuple[int, str, float, int, list[float], float, float, float],
) -> list[Any]:
    """Native, frozen and one collective replay per depth of one stream."""
    dim, engine_name, s, seed, depths, width, height, hold_time = job
    hold = {"hold_time": hold_time} if hold_time > 0 else {}
    from porepack.engines import NativeEngine

    psd = make_psd("weighted-normal", 1.0, s, weight_exponent=dim)
    domain = Strip(width) if dim == 2 else Box(width)
    stream = ParticleStream(seed, psd, domain)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # unsettled grains are counted in the rows
        native = NativeEngine().replay(stream, height=height)
        # the frozen replay with the collective mode's solver, so that the two differ only
        # in whether settled grains may move
        collective = get_engine(engine_name, settle="collective", freeze_depth=depths[0])
        frozen = frozen_twin(collective).replay(stream, height=height)
        out = []
        for depth in depths:
            engine = get_engine(engine_name, settle="collective", freeze_depth=depth, **hold)
            run = engine.replay(stream, height=height)
            try:
                row = compare_settling(native, frozen, run, seed=seed)
            except InputError as exc:  # no common bulk window: the seed is left out
                print(f"s {s:g} seed {seed} depth {depth:g} left out: {exc}", flush=True)
                continue
            out.append((s, depth, row, displacements(run), run.rest_centres[:, -1]))
    return out


def main(argv: list[str] | None = None) -> None:
    args = parse(argv)
    args.argv = sys.argv[1:] if argv is None else list(argv)
    jobs = [
        (args.dim, args.engine, s, seed, args.depths, args.width, args.height, args.hold_time)
        for seed in range(args.seeds)
        for s in args.s
    ]
    start = time.perf_counter()
    results: list[Any] = []
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        mapped = map(one_stream, jobs) if args.jobs == 1 else pool.map(one_stream, jobs)
        for k, out in enumerate(mapped, 1):
            results.extend(out)
            print(f"{k}/{len(jobs)} streams, {time.perf_counter() - start:.0f} s", flush=True)
            write(args, results, time.perf_counter() - start)


def _json_depth(depth: float) -> float | None:
    """A freeze depth for JSON: None for inf (nothing frozen)."""
    return None if math.isinf(depth) else depth


def write(args: argparse.Namespace, results: list[Any], seconds: float) -> None:
    """Write every output from the streams done so far (seeds first, so a stopped run
    leaves complete blocks of fewer seeds)."""
    args.out.mkdir(parents=True, exist_ok=True)
    rows = [{"s": s, **row.to_dict()} for s, _, row, _, _ in results]
    with open(args.out / "results.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    arrays = {f"s{s:g}_seed{row.seed}_depth{depth:g}": d for s, depth, row, d, _ in results}
    heights = {
        f"s{s:g}_seed{row.seed}_depth{depth:g}_rest_height": h for s, depth, row, _, h in results
    }
    np.savez_compressed(args.out / "displacements.npz", **arrays, **heights)
    blocks = []
    for s in args.s:
        for depth in args.depths:
            sel = [(row, d, h) for s2, d2, row, d, h in results if s2 == s and d2 == depth]
            if not sel:
                continue
            bulk = [d[(h >= r.window[0]) & (h <= r.window[1])] for r, d, h in sel]
            agg = aggregate_settling(
                [r for r, _, _ in sel], [d for _, d, _ in sel], bulk_arrays=bulk
            )
            blocks.append({"s": s, "freeze_depth": _json_depth(depth), **agg.to_dict()})
    command = " ".join(["python validation/collective/study.py", *args.argv])
    summary = {
        "command": command,
        "dim": args.dim,
        "engine": args.engine,
        "width": args.width,
        "height": args.height,
        "s": args.s,
        "seeds": args.seeds,
        "depths": [_json_depth(d) for d in args.depths],
        "hold_time": args.hold_time,
        "seconds": seconds,
        "blocks": blocks,
    }
    write_json(args.out / "summary.json", summary)
    figures(summary, arrays, args.out)


def figures(summary: dict[str, Any], arrays: dict[str, np.ndarray], out: Path) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    ss = summary["s"]
    depths = [math.inf if d is None else d for d in summary["depths"]]
    fig = Figure(figsize=(4.0 * len(ss), 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(ss), sharey=True, squeeze=False)[0]
    for ax, s in zip(axes, ss, strict=True):
        for depth in depths:
            tag = (f"s{s:g}_", f"_depth{depth:g}")
            keys = [k for k in arrays if k.startswith(tag[0]) and k.endswith(tag[1])]
            if not keys:
                continue
            d = np.sort(np.concatenate([arrays[k] for k in keys]))
            tail = 1.0 - np.arange(d.size) / d.size
            ax.step(np.maximum(d, 1e-6), tail, where="post", label=f"freeze depth {depth:g}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(1e-4, None)
        ax.axvline(0.01, color="grey", lw=0.6, ls=":")
        ax.axvline(0.1, color="grey", lw=0.6, ls=":")
        ax.set_title(f"sigma/mu = {s:g}")
        ax.set_xlabel("displacement after first rest / r")
    axes[0].set_ylabel("fraction of grains moved more")
    axes[0].legend(fontsize="small")
    fig.savefig(out / "displacement.png", dpi=130)

    fig = Figure(figsize=(6.5, 4.2), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.axhline(0.0, color="black", lw=0.8)
    for k, (name, marker) in enumerate(
        (("collective_minus_frozen", "o"), ("collective_minus_native", "s"))
    ):
        for j, depth in enumerate(depths):
            bl = [b for b in summary["blocks"] if b["freeze_depth"] == _json_depth(depth)]
            x = np.array([b["s"] for b in bl]) + 0.006 * (j - 1) + 0.002 * k
            m = np.array([b[f"{name}_mean"] for b in bl])
            lo, hi = (
                np.array([math.nan if b[f"{name}_{e}"] is None else b[f"{name}_{e}"] for b in bl])
                for e in ("ci_low", "ci_high")
            )
            ax.errorbar(
                x, m, yerr=[m - lo, hi - m], fmt=marker, capsize=3, color=f"C{j}",
                mfc="none" if k else f"C{j}",
                label=f"{name.replace('_minus_', ' - ')}, depth {depth:g}",
            )  # fmt: skip
    ax.set_xlabel("sigma / mu")
    ax.set_ylabel("porosity difference (95% CI over seeds)")
    ax.legend(fontsize="x-small", ncol=2)
    fig.savefig(out / "porosity.png", dpi=130)


if __name__ == "__main__":
    main()
