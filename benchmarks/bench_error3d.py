"""The statistical error of bulk porosity against the box size, for spheres.

Runs `benchmarks.error3d.error` (30 seeds per box, s = 0, 0.2, 0.4, sides 8 to 24 and
heights 16 to 32 mean diameters) and writes ``error3d.csv``, ``error3d.json`` (with the
command, the machine and the versions) and ``error3d.png`` (the standard deviation against
the window volume with the fitted power laws) into ``--out``, then prints the tables of
``docs/benchmarks.md``, section "Spheres (3D)". About two minutes on one core for
``--size full``. ``--replot`` redraws the figure from an existing ``error3d.json``.

Run::

    python benchmarks/bench_error3d.py --size full --out docs/benchmarks
"""

from __future__ import annotations

import argparse
import json
import shlex
import sys
from pathlib import Path
from typing import Any

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.error3d import error
from benchmarks.harness import machine, markdown_table
from porepack.io.jsonfiles import write_json
from porepack.io.tables import write_csv


def draw(rows: list[dict[str, Any]], fits: dict[str, Any], path: Path) -> Path:
    """Porosity std against the window volume, one colour per s, one marker per height,
    with each fitted power law."""
    import numpy as np

    from porepack.viz.pack import new_figure, save_figure

    fig = new_figure(7.5, 5.0)
    ax = fig.add_subplot()
    colors = {0.0: "tab:blue", 0.2: "tab:orange", 0.4: "tab:green"}
    markers = {16.0: "o", 24.0: "s", 32.0: "^"}
    for row in rows:
        ax.loglog(row["window_size_d"], row["porosity_std"], markers.get(row["height_d"], "x"),
                  color=colors.get(row["s"], "gray"), ms=5)  # fmt: skip
    for key, fit in fits.items():
        size = np.array([r["window_size_d"] for r in rows if r["s"] == float(key)])
        grid = np.geomspace(size.min(), size.max(), 50)
        ax.loglog(grid, np.exp(fit["intercept"]) * grid ** fit["loglog_slope"], "-",
                  color=colors.get(float(key), "gray"),
                  label=f"s = {float(key):g}: slope {fit['loglog_slope']:.2f}")  # fmt: skip
    for height, marker in markers.items():
        ax.plot([], [], marker, color="black", label=f"height {height:g} d")
    ax.axhline(0.002, color="gray", linestyle=":", label="0.002")
    ax.set_xlabel("bulk window volume (mean diameters cubed)")
    ax.set_ylabel("std of bulk porosity over 30 seeds")
    ax.set_title("Spheres: single-pack porosity error against the box")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3, which="both")
    return save_figure(fig, path)


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--size", choices=("quick", "full"), default="quick")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--replot", action="store_true", help="redraw the figure of --out only")
    args = ap.parse_args()
    if args.replot:
        record = json.loads((args.out / "error3d.json").read_text())
        print(draw(record["rows"], record["summary"]["fits"], args.out / "error3d.png"))
        return
    res = error(args.size)
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(args.out / "error3d.csv", res.rows)
    command = "python benchmarks/bench_error3d.py " + shlex.join(sys.argv[1:])
    write_json(args.out / "error3d.json", {"part": res.part, "size": res.size,
                                           "command": command, "machine": machine(),
                                           "summary": res.summary, "rows": res.rows,
                                           "tables": res.tables})  # fmt: skip
    draw(res.rows, res.summary["fits"], args.out / "error3d.png")
    print(markdown_table(res.rows))
    print()
    print(markdown_table(res.tables["needed"]))
    print()
    for s, fit in res.summary["fits"].items():
        print(f"s = {s}: {fit}")


if __name__ == "__main__":
    main()
