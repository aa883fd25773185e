"""Rerun a part of the benchmark study: print its table, write CSV, JSON and a figure.

The parts are `benchmarks.parts.PARTS` (native kernel, domain size, window, engine,
polygons, sweep, first run; the sphere kernel: native3d, cells3d, first-run3d). ``quick``
takes about a minute a part, ``full`` gives the numbers in ``docs/benchmarks.md``. Writes
``PART.csv``, ``PART.json`` (with the command, the machine and the versions) and
``PART.png`` into ``--out``. This was ``porepack bench`` before the harness left the
installed package.

Run from the repository root::

    python benchmarks/bench_study.py native --out /tmp/bench
    python benchmarks/bench_study.py all --size full --out docs/benchmarks
"""

from __future__ import annotations

import argparse
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import porepack.cli.common as common
from benchmarks.figures import plot_result
from benchmarks.harness import SIZES, machine, markdown_table
from benchmarks.parts import PARTS, run_part
from porepack.io.jsonfiles import dumps, write_json
from porepack.io.tables import write_csv

__all__ = ["build_parser", "main"]

#: How the command is named in the records it writes.
COMMAND = "python benchmarks/bench_study.py"


def build_parser() -> argparse.ArgumentParser:
    """The command's options."""
    p = argparse.ArgumentParser(
        prog=COMMAND,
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
    common.add_common_options(p, default=False)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the parts asked for; exit code 0 (bad options: 2, from argparse)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    parts = list(PARTS) if args.part == "all" else [args.part]
    args.out.mkdir(parents=True, exist_ok=True)
    info = machine()
    command = f"{COMMAND} {shlex.join(argv)}"
    text = not (args.quiet or args.json)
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
    if args.json:
        common.emit(args, "", records)
    return 0


if __name__ == "__main__":
    sys.exit(main())
