"""The network route on the simple cubic array: SNOW2 + OpenPNM Stokes flow against Zick &
Homsy.

A periodic cell of ``--cell`` voxels with one sphere is tiled 3 x 3 x 3 and handed to
`porepack.flow.network.network_permeability` (flow along z); ``k / a^2`` is compared with
``2 / (9 c K(c))``.

Run::

    nice python benchmarks/bench_flow_network.py
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.cubic import cubic_cell, zick_homsy_permeability
from porepack.flow.network import network_permeability


def main() -> None:
    """Print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fractions", default="0.125,0.343")
    ap.add_argument("--cell", type=int, default=16)
    args = ap.parse_args()
    print(f"{'c':>6} {'k/a2':>8} {'ZH':>8} {'ratio':>6} {'pores':>5} {'coord':>5} {'s':>5}")
    for c in (float(v) for v in args.fractions.split(",")):
        im, a = cubic_cell(c, args.cell)
        res = network_permeability(np.tile(im, (3, 3, 3)), 1.0, (2,))
        k = res.permeability["z"] / a**2
        ref = zick_homsy_permeability(c)
        print(f"{c:6.3f} {k:8.5f} {ref:8.5f} {k / ref:6.3f} {res.pores:5d} "
              f"{res.coordination:5.2f} {res.seconds:5.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
