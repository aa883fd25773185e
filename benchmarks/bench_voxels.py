"""Voxel images of sphere packs: the exact-vs-voxel porosity error against resolution, and speed.

For each resolution (voxels per mean radius) the bulk window of a pack is voxelised
(`porepack.measure.voxels.voxelize`) at a few random horizontal shifts of the pack (the
shift moves the spheres against the voxel grid; the exact porosity does not change), and
the voxel porosity is compared with porepack's exact porosity of the same slab: the mean
and largest ``|difference|`` over the shifts, and the rigorous bound. Then the wall time
of voxelising the whole pack at ``--time-resolution`` voxels per radius (best of three,
after a warm-up that compiles the kernel).

The pack is a deposited one (``--pack simulate``: equal spheres, ``porepack.simulate``
with ``dim=3``) or a face-centred cubic lattice shifted off the voxel grid (``--pack fcc``).

Run::

    python benchmarks/bench_voxels.py --pack simulate --out docs/benchmarks/voxels.csv
    python benchmarks/bench_voxels.py --pack fcc
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from porepack.io.tables import write_csv
from porepack.measure import default_window
from porepack.measure.voxels import voxelize
from porepack.packing import NONE, Packing


def _fcc(cells: int, layers: int) -> Packing:
    a = 2.0 * math.sqrt(2.0)
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.stack(np.meshgrid(np.arange(cells), np.arange(cells), np.arange(layers),
                                indexing="ij"), axis=-1).reshape(-1, 3)  # fmt: skip
    pos = (grid[:, None, :] + basis[None]).reshape(-1, 3) * a
    n = pos.shape[0]
    # the lattice's top is flat with open columns; the window is given explicitly below
    return Packing(x=pos[:, 0], y=pos[:, 1], z=pos[:, 2] + 1.0, r=np.ones(n),
                   support=np.full((n, 3), NONE), width=cells * a, height=layers * a)  # fmt: skip


def _simulate(width: float, height: float, seed: int) -> Packing:
    import porepack

    return porepack.simulate(mu=1.0, sigma=0.0, width=width, height=height, seed=seed, dim=3)


def _shifted(p: Packing, dx: float, dy: float) -> Packing:
    L = p.width
    return Packing(x=np.mod(p.x + dx, L), y=np.mod(p.y + dy, L), z=p.z, r=p.r,
                   support=p.support, width=L, height=p.height)  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--pack", choices=("simulate", "fcc"), default="simulate")
    ap.add_argument("--width", type=float, default=20.0, help="box side (simulate), radii")
    ap.add_argument("--height", type=float, default=40.0, help="target height (simulate)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--shifts", type=int, default=5, help="random shifts per resolution")
    ap.add_argument(
        "--resolutions", type=float, nargs="+", default=[1, 1.5, 2, 3, 4, 6, 8, 12, 16]
    )
    ap.add_argument("--time-resolution", type=float, default=4.0)
    ap.add_argument("--out", type=Path, help="write the table as CSV here")
    args = ap.parse_args()

    if args.pack == "fcc":
        pack = _fcc(cells=6, layers=12)
        a = 2.0 * math.sqrt(2.0)
        window: tuple[float, float] = (2 * a, 10 * a)
    else:
        pack = _simulate(args.width, args.height, args.seed)
        window = default_window(pack)
    print(f"pack: {args.pack}, {pack.n} spheres, box {pack.width:g}, window "
          f"[{window[0]:.4g}, {window[1]:.4g}]")  # fmt: skip
    rng = np.random.default_rng(0)
    shifts = rng.uniform(0.0, pack.width, size=(args.shifts, 2))
    rows = []
    print(f"{'vox/r':>6} {'voxels':>12} {'exact':>9} {'mean|d|':>9} {'max|d|':>9} {'bound':>7}")
    for res in args.resolutions:
        diffs, exact, size, bound = [], 0.0, 0, 0.0
        for dx, dy in shifts:
            v = voxelize(_shifted(pack, dx, dy), resolution=res, window=window)
            diffs.append(v.porosity() - v.exact_porosity)
            exact, size, bound = v.exact_porosity, v.image.size, v.error_bound
        d = np.abs(diffs)
        rows.append({"resolution": res, "voxels": size, "porosity_exact": exact,
                     "mean_abs_difference": float(d.mean()), "max_abs_difference": float(d.max()),
                     "mean_difference": float(np.mean(diffs)), "error_bound": bound})  # fmt: skip
        print(f"{res:6g} {size:12,d} {exact:9.5f} {d.mean():9.2e} {d.max():9.2e} {bound:7.3f}")
    voxelize(pack, resolution=1.0, window="full")  # compile
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        v = voxelize(pack, resolution=args.time_resolution, window="full")
        best = min(best, time.perf_counter() - start)
    print(f"voxelize, whole pack ({pack.n} spheres) at {args.time_resolution:g} voxels per "
          f"radius: {v.image.size:,} voxels in {best:.3f} s")  # fmt: skip
    if args.out is not None:
        write_csv(args.out, rows)
        print(f"-> {args.out}")


if __name__ == "__main__":
    main()
