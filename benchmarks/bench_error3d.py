"""The statistical error of bulk porosity against the box size, for spheres.

Runs `porepack.study.error3d.error` (30 seeds per box, s = 0, 0.2, 0.4, sides 8 to 24 and
heights 16 to 32 mean diameters) and writes ``error3d.csv`` and ``error3d.json`` (with the
command, the machine and the versions) into ``--out``, then prints the tables of
``docs/benchmarks.md``, section "Spheres (3D)". About two minutes on one core for
``--size full``.

Run::

    python benchmarks/bench_error3d.py --size full --out docs/benchmarks
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from porepack.cli.bench import markdown_table
from porepack.io.jsonfiles import write_json
from porepack.io.tables import write_csv
from porepack.study.bench import machine
from porepack.study.error3d import error


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--size", choices=("quick", "full"), default="quick")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    res = error(args.size)
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(args.out / "error3d.csv", res.rows)
    command = "python benchmarks/bench_error3d.py " + shlex.join(sys.argv[1:])
    write_json(args.out / "error3d.json", {"part": res.part, "size": res.size,
                                           "command": command, "machine": machine(),
                                           "summary": res.summary, "rows": res.rows,
                                           "tables": res.tables})  # fmt: skip
    print(markdown_table(res.rows))
    print()
    print(markdown_table(res.tables["needed"]))
    print()
    for s, fit in res.summary["fits"].items():
        print(f"s = {s}: {fit}")


if __name__ == "__main__":
    main()
