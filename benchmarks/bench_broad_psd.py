"""Spheres per second of the sphere kernel against the breadth of a lognormal PSD.

The baseline of issue 21 (contact search whose cost does not grow with the size ratio):
for each log-sd ``s_ln`` of the sieve (mass) lognormal (``law lognormal``, 3D weight
``1/r**3``, truncated at +-2 s_ln), the same number of spheres is deposited in a periodic
box of side ``BOX_DIAMETERS`` largest diameters, and the kernel alone is timed (the
particles are drawn first; compilation excluded by a warm-up call). ``s_ln`` is turned into
the law's parameters by ``sigma/mu = sqrt(exp(s_ln**2) - 1)`` with ``mu = 1``; the phi
sorting of the law is ``s_ln / ln 2`` and its size ratio ``exp(4 s_ln)``. Also printed: the
height reached, in largest diameters, and the mean number of events per sphere.

With ``--model`` it prints instead the cost model of docs/broad-psd-design.md (no
deposition): the expected number of candidate spheres a fall examines, in a homogeneous
pack of packing fraction 0.6, with the former two grids (radii above and below rmax/2,
cells of rmax and 2 rmax) and with one grid per factor-2 size class (cells of the class's
largest diameter, the kernel's grids now), and the grid cells per sphere of the latter.

Run::

    nice python benchmarks/bench_broad_psd.py                      # 10^5 spheres, 7 sortings
    nice python benchmarks/bench_broad_psd.py --spheres 20000 --s-ln 0 1.0 --json out.json
    nice python benchmarks/bench_broad_psd.py --spheres 300000 --box 4 --s-ln 0 0.4 0.8 1.0 1.15
    python benchmarks/bench_broad_psd.py --model
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

BOX_DIAMETERS = 8.0
S_LN = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.15)


def _stream_of(s_ln: float, seed: int, box: float = BOX_DIAMETERS):  # type: ignore[no-untyped-def]
    """The lognormal stream of log-sd ``s_ln`` in its box of ``box`` largest diameters."""
    from porepack.domain import Box
    from porepack.psd import make_psd
    from porepack.stream import ParticleStream

    psd = make_psd("lognormal", 1.0, math.sqrt(math.expm1(s_ln * s_ln)), weight_exponent=3)
    return ParticleStream(seed=seed, psd=psd, domain=Box(box * 2.0 * psd.rmax)), psd


#: Packing fraction of the homogeneous pack of the cost model.
MODEL_FRACTION = 0.6


def _classes(rmin: float, rmax: float, scheme: str) -> list[tuple[float, float, float]]:
    """``(smallest, largest radius, cell side)`` of the grids of a scheme."""
    if scheme == "two":
        if rmin < 0.5 * rmax:
            return [(0.0, 0.5 * rmax, rmax), (0.5 * rmax, rmax, 2.0 * rmax)]
        return [(0.0, rmax, 2.0 * rmax)]
    k = max(1, math.ceil(math.log2(rmax / rmin)))
    tops = [rmax * 2.0 ** -(k - 1 - j) for j in range(k)]
    return [(0.0 if j == 0 else tops[j - 1], tops[j], 2.0 * tops[j]) for j in range(k)]


def cost_model(s_ln: float, scheme: str, n: int = 400_000) -> tuple[float, float, float]:
    """Mean candidates and cells per fall, and grid cells per sphere, of ``scheme``.

    A fall of radius ``r`` scans, in a grid of cell side ``c`` holding radii up to ``R``,
    ``(2 (r + R) / c + 1)**2`` columns and about ``(r + R) / c + 1`` layers of each; a cell
    holds ``c**3`` times the number density of its class. Averaged over the number law.
    """
    import numpy as np

    _, psd = _stream_of(s_ln, 1)
    r = psd.ppf((np.arange(n) + 0.5) / n)
    density = MODEL_FRACTION / (4.0 / 3.0 * math.pi * float(np.mean(r**3)))
    candidates = np.zeros(n)
    cells = np.zeros(n)
    cells_per_sphere = 0.0
    for lo, hi, side in _classes(psd.rmin, psd.rmax, scheme):
        share = float(np.mean((r > lo) & (r <= hi)))
        scanned = (2.0 * (r + hi) / side + 1.0) ** 2 * ((r + hi) / side + 1.0)
        candidates += scanned * density * share * side**3
        cells += scanned
        cells_per_sphere += 1.0 / (side**3 * density)
    return float(candidates.mean()), float(cells.mean()), cells_per_sphere


def model_table(values: list[float]) -> None:
    """Print the cost model of the two schemes against ``s_ln``."""
    print("| s_ln | size ratio | candidates/fall, two grids | candidates/fall, factor-2 "
          "grids | cells/fall, factor-2 | grid cells/sphere, factor-2 |")  # fmt: skip
    print("|---:|---:|---:|---:|---:|---:|")
    for s_ln in values:
        two, _, _ = cost_model(s_ln, "two")
        many, cells, per = cost_model(s_ln, "classes")
        _, psd = _stream_of(s_ln, 1)
        print(f"| {s_ln:g} | {psd.rmax / psd.rmin:.1f} | {two:,.0f} | {many:,.1f} | "
              f"{cells:,.0f} | {per:.2f} |")  # fmt: skip


def main() -> None:
    from benchmarks.harness import machine, sphere_kernel_seconds

    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--spheres", type=int, default=100_000, help="spheres per run")
    ap.add_argument("--s-ln", type=float, nargs="+", default=list(S_LN), help="log-sds")
    ap.add_argument("--seed", type=int, default=1, help="stream seed")
    ap.add_argument(
        "--box", type=float, default=BOX_DIAMETERS, help="box side in largest diameters (>= 4)"
    )
    ap.add_argument("--json", help="also write the results to this JSON file")
    ap.add_argument("--model", action="store_true", help="print the cost model instead")
    args = ap.parse_args()
    if args.model:
        model_table(args.s_ln)
        return

    info = machine()
    print(f"machine: {info['cores']} cores, {info['cpu']}; numba {info['numba']}, "
          f"porepack {info['porepack']}; {args.spheres:,} spheres, box "
          f"{args.box:g} largest diameters, seed {args.seed}")  # fmt: skip
    print()
    print("| s_ln | phi sorting | size ratio | box side | spheres/s | vs s_ln=0 "
          "| height / d_max | events/sphere |")  # fmt: skip
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    rows = []
    base = None
    warm = _stream_of(0.0, args.seed, args.box)[0]
    sphere_kernel_seconds(*warm.take(0, 200), warm.domain.width)
    for s_ln in args.s_ln:
        stream, psd = _stream_of(s_ln, args.seed, args.box)
        x, y, r, theta = stream.take(0, args.spheres)
        width = stream.domain.width
        start = time.perf_counter()
        seconds, events, centres = sphere_kernel_seconds(x, y, r, theta, width)
        wall = time.perf_counter() - start
        rate = args.spheres / seconds
        base = rate if base is None else base
        d_max = 2.0 * psd.rmax
        height = float((centres[:, 2] + r).max()) / d_max
        row = {
            "s_ln": s_ln,
            "phi_sorting": s_ln / math.log(2.0),
            "size_ratio": psd.rmax / psd.rmin,
            "box_side": width,
            "spheres": args.spheres,
            "seconds": seconds,
            "wall_seconds": wall,
            "spheres_per_second": rate,
            "ratio_to_first": rate / base,
            "height_in_largest_diameters": height,
            "events_mean": float(events.mean()),
        }
        rows.append(row)
        print(f"| {s_ln:g} | {row['phi_sorting']:.2f} | {row['size_ratio']:.1f} | "
              f"{width:.4g} | {rate:,.0f} | {rate / base:.3f} | {height:.2f} | "
              f"{row['events_mean']:.2f} |", flush=True)  # fmt: skip
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"args": vars(args), "machine": info, "rows": rows}, f, indent=2)


if __name__ == "__main__":
    main()
