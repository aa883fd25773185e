"""Permeability of a deposited pack against resolution: error, cost, and the network's bias.

One pack of spheres (``porepack.simulate``, ``dim=3``) is voxelised at each resolution
(voxels per mean radius); the direct lattice Boltzmann solve along z
(`porepack.flow.lbm.slab_permeability`, the slab mirrored in z) gives ``k``, and its
error is taken against the finest resolution. The SNOW2 network route
(`porepack.flow.network.network_permeability`) runs on the same image; its ratio to the
direct solve is the network's bias. Kozeny-Carman on the Sauter diameter and the exact
porosity stands beside. Wall time includes kernel generation (cached after the first run).

Run::

    nice python benchmarks/bench_flow_resolution.py --out docs/benchmarks/flow-resolution.csv
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import porepack
from porepack.flow.connectivity import check_open
from porepack.flow.geometry import kozeny_carman, sauter_diameter
from porepack.flow.lbm import slab_permeability
from porepack.flow.network import network_permeability
from porepack.io.tables import write_csv
from porepack.measure.voxels import voxelize


def main() -> None:
    """Print (and write) the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sigma", type=float, default=0.0, help="sigma/mu of the pack (mu = 1)")
    ap.add_argument("--width", type=float, default=8.0)
    ap.add_argument("--height", type=float, default=16.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--resolutions", default="4,5,6,8,10")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    p = porepack.simulate(
        mu=1.0, sigma=args.sigma, width=args.width, height=args.height, seed=args.seed, dim=3
    )
    rmean = float(np.mean(p.r))
    rows = []
    print(f"pack: {p.n} spheres, box {args.width:g}, sigma/mu {args.sigma:g}, seed {args.seed}")
    print(
        f"{'res':>5} {'voxels':>10} {'phi_vox':>8} {'k_lbm/r2':>9} {'steps':>6} {'s_lbm':>7} "
        f"{'k_net/r2':>9} {'s_net':>6} {'net/lbm':>8} {'lbm/KC':>7}"
    )
    for res in (float(v) for v in args.resolutions.split(",")):
        v = voxelize(p, resolution=res)
        im = np.asarray(v.image)
        check_open(im, 2)
        lbm = slab_permeability(im, 2)
        k = lbm.permeability * v.voxel_size**2
        net = network_permeability(im, v.voxel_size, (2,))
        kn = net.permeability["z"]
        kc = kozeny_carman(sauter_diameter(p.r), v.exact_porosity)
        row = {
            "resolution": v.resolution,
            "voxels": int(im.size),
            "window": list(v.window),
            "porosity_exact": v.exact_porosity,
            "porosity_voxels": v.porosity(),
            "k_lbm_over_r2": k / rmean**2,
            "lbm_steps": lbm.steps,
            "lbm_converged": lbm.converged,
            "lbm_seconds": lbm.seconds,
            "k_network_over_r2": kn / rmean**2,
            "network_seconds": net.seconds,
            "network_over_lbm": kn / k,
            "k_kc_over_r2": kc / rmean**2,
            "lbm_over_kc": k / kc,
        }
        rows.append(row)
        print(
            f"{v.resolution:5.2f} {im.size:10d} {v.porosity():8.4f} {k / rmean**2:9.5f} "
            f"{lbm.steps:6d} {lbm.seconds:7.1f} {kn / rmean**2:9.5f} {net.seconds:6.1f} "
            f"{kn / k:8.3f} {k / kc:7.3f}",
            flush=True,
        )
    finest = rows[-1]["k_lbm_over_r2"]
    for row in rows:
        row["lbm_error_vs_finest"] = row["k_lbm_over_r2"] / finest - 1.0
        print(f"res {row['resolution']:.2f}: error vs finest {row['lbm_error_vs_finest']:+.3f}")
    if args.out:
        write_csv(
            args.out, [{**r, "window": f"{r['window'][0]:.6g} {r['window'][1]:.6g}"} for r in rows]
        )


if __name__ == "__main__":
    main()
