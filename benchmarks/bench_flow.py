"""The direct flow solver: the simple cubic array against Zick & Homsy, and its cost.

For each solid fraction and each cell size (voxels per lattice period) the lattice
Boltzmann solve (`porepack.flow.lbm.periodic_permeability`, TRT, half-way bounce-back)
gives ``k / a^2`` of a periodic simple cubic array of spheres, compared with
``2 / (9 c K(c))`` from Zick & Homsy (1982), ``K`` their drag. ``a`` is the nominal
radius; the voxel solid fraction is listed beside ``c``; ``c = 0.5236`` is the touching
array (spheres of radius half the period). Wall time includes generating
and compiling the kernel (cached on disk after the first run).

Run::

    nice python benchmarks/bench_flow.py --out docs/benchmarks/flow-cubic.csv
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.cubic import cubic_cell, zick_homsy_permeability
from porepack.flow.lbm import LBMSettings, periodic_permeability
from porepack.io.tables import write_csv


def main() -> None:
    """Print (and write) the convergence table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fractions", default="0.125,0.343,0.5236")
    ap.add_argument("--sizes", default="8,12,16,24,32")
    ap.add_argument("--viscosities", default="0.1666666667")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    rows = []
    print(
        f"{'c':>6} {'n':>4} {'nu':>7} {'a/h':>6} {'c_vox':>7} {'k/a2':>8} {'ZH':>8} "
        f"{'error':>7} {'steps':>6} {'s':>6}"
    )
    for c in (float(v) for v in args.fractions.split(",")):
        ref = zick_homsy_permeability(c)
        for n in (int(v) for v in args.sizes.split(",")):
            for nu in (float(v) for v in args.viscosities.split(",")):
                image, a = cubic_cell(c, n)
                res = periodic_permeability(image, 2, LBMSettings(viscosity=nu))
                k = res.permeability / a**2
                row = {
                    "c": c,
                    "n": n,
                    "viscosity": nu,
                    "radius_voxels": a,
                    "c_voxels": 1.0 - float(image.mean()),
                    "k_over_a2": k,
                    "zick_homsy": ref,
                    "error": k / ref - 1.0,
                    "steps": res.steps,
                    "converged": res.converged,
                    "seconds": res.seconds,
                }
                rows.append(row)
                print(
                    f"{c:6.3f} {n:4d} {nu:7.4f} {a:6.2f} {row['c_voxels']:7.4f} {k:8.5f} "
                    f"{ref:8.5f} {row['error']:+7.3f} {res.steps:6d} {res.seconds:6.1f}",
                    flush=True,
                )
    if args.out:
        write_csv(args.out, rows)


if __name__ == "__main__":
    main()
