"""``porepack bench``: rerun a part of the benchmark study, print, write CSV/JSON/plots."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Any

import porepack.cli.common as common

__all__ = ["add_bench", "cmd_bench", "markdown_table"]


def add_bench(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack bench``."""
    from porepack.study.bench import PARTS, SIZES

    p = subparsers.add_parser(
        "bench",
        help="measure run time against error (native kernel, domain size, window, engine, "
        "polygons, sweep, first run; the sphere kernel: native3d, cells3d, first-run3d)",
        description=(
            "Rerun a part of the benchmark study at a chosen size (quick: about a minute, "
            "full: the numbers in docs/benchmarks.md), print its table and write "
            "PART.csv, PART.json (with the machine and versions) and PART.png into --out. "
            "The parts native3d (spheres per second for equal spheres and sigma/mu = 0.4, "
            "working bytes per sphere), cells3d (the neighbour grid's cell width) and "
            "first-run3d (compiling the sphere kernel) measure the 3D engine."
        ),
    )
    p.add_argument("part", choices=(*PARTS, "all"), help="which part ('all' runs every part)")
    p.add_argument("--size", choices=SIZES, default="quick", help="quick (default) or full")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    common.add_common_options(p)
    p.set_defaults(func=cmd_bench)


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """Rows as a markdown table, numbers to four significant figures.

    Examples
    --------
    >>> print(markdown_table([{"a": 1, "b": 0.123456}]))
    | a | b |
    |---|---|
    | 1 | 0.1235 |
    """
    if not rows:
        return "(no rows)"
    keys = list(dict.fromkeys(key for row in rows for key in row))

    def fmt(v: Any) -> str:
        if isinstance(v, float):
            return f"{v:.4g}"
        return "" if v is None else str(v)

    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(fmt(row.get(k)) for k in keys) + " |" for row in rows]
    return "\n".join(lines)


def cmd_bench(args: argparse.Namespace) -> int:
    """Run ``porepack bench``."""
    from porepack.io.jsonfiles import dumps, write_json
    from porepack.io.tables import write_csv
    from porepack.study.bench import PARTS, machine, run_part
    from porepack.viz.bench import plot_result

    parts = list(PARTS) if args.part == "all" else [args.part]
    args.out.mkdir(parents=True, exist_ok=True)
    info = machine()
    command = "porepack " + shlex.join(getattr(args, "argv", None) or sys.argv[1:])
    text = not (getattr(args, "quiet", False) or getattr(args, "json", False))
    if text:
        print(
            f"machine: {info['cores']} cores, {info['cpu']}; python {info['python']}, "
            f"numpy {info['numpy']}, numba {info['numba']}, porepack {info['porepack']}"
        )
    records = {}
    bar = common.progress_bar(args, parts, desc="bench", unit="part")
    for part in bar:
        bar.set_postfix_str(part)
        res = run_part(part, args.size)
        write_csv(args.out / f"{part}.csv", res.rows)
        record = {"part": part, "size": args.size, "command": command, "machine": info,
                  "summary": res.summary, "rows": res.rows, "tables": res.tables}  # fmt: skip
        write_json(args.out / f"{part}.json", record)
        plot_result(res, args.out / f"{part}.png")
        records[part] = record
        if text:  # each part as soon as it is done: a full run takes minutes
            print(f"\n## {part} ({args.size})\n")
            print(markdown_table(res.rows))
            for name, table in res.tables.items():
                print(f"\n{name}:\n")
                print(markdown_table(table))
            print(f"\nsummary: {dumps(res.summary, indent=None)}")
            print(f"-> {args.out / part}.csv, .json, .png")
    if getattr(args, "json", False):
        common.emit(args, "", records)
    return 0
