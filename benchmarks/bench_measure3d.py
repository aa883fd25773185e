"""Cost of the measurements of sphere packs against the number of spheres.

Deposits packs of equal spheres (``porepack.simulate(dim=3)``, unit radius) in a box of
side ``--width`` to heights that give about 10^4, 10^5 and 10^6 spheres, then times (best
of three, after a warm-up that compiles the kernels) the bulk window (the top surface's
branch and bound), the exact porosity of that window, the porosity profile in slabs of one
radius, and the contact list; each as microseconds per sphere, which should stay flat.
Also prints the bulk mean coordination number and the bracket of the lowest point.

Run::

    python benchmarks/bench_measure3d.py
    python benchmarks/bench_measure3d.py --width 60 --counts 10000 100000
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

import porepack
from porepack.measure.spheres import top_surface_minimum


def _best(f: Callable[[], object], repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--width", type=float, default=30.0, help="box side (unit radii)")
    ap.add_argument("--counts", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    small = porepack.simulate(mu=1.0, sigma=0.0, width=12.0, height=14.0, seed=0, dim=3)
    top_surface_minimum(small.x, small.y, small.z, small.r, small.width)
    porepack.contact_list(small)
    porepack.porosity_profile(small, 1.0)
    L = args.width
    print(f"{'spheres':>9} {'window':>8} {'porosity':>9} {'profile':>8} {'contacts':>9}"
          "   (us per sphere)   bulk coordination, porosity, lowest-point bracket")  # fmt: skip
    for count in args.counts:
        # the packing fraction is about 0.58: height = N (4/3 pi) / (0.58 L^2)
        height = count * 4.18879 / (0.58 * L * L)
        pack = porepack.simulate(mu=1.0, sigma=0.0, width=L, height=height, seed=args.seed,
                                 dim=3)  # fmt: skip
        n = pack.n
        window = porepack.default_window(pack)
        times = [
            _best(lambda: porepack.default_window(pack)),  # noqa: B023
            _best(lambda: porepack.porosity(pack, window)),  # noqa: B023
            _best(lambda: porepack.porosity_profile(pack, 1.0)),  # noqa: B023
            _best(lambda: porepack.contact_list(pack)),  # noqa: B023
        ]
        z = porepack.coordination_numbers(pack)
        bulk = (pack.z > window[0]) & (pack.z < window[1])
        m = top_surface_minimum(pack.x, pack.y, pack.z, pack.r, L)
        per = " ".join(f"{1e6 * t / n:8.3f}" for t in times)
        print(f"{n:9d} {per}   {np.mean(z[bulk]):.4f}  {porepack.porosity(pack, window):.5f}  "
              f"width {m.error:.1e}")  # fmt: skip


if __name__ == "__main__":
    main()
