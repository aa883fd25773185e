"""Permeability and porosity of deposited sphere packs against sigma/mu (porepack analyze).

For each s = sigma/mu of the subset and each seed (``--seeds``, default 5), a pack of
spheres is deposited (``porepack.simulate``, mu = 1, weighted-normal law), its bulk
window analysed by `porepack.flow.analyze` (lattice Boltzmann and network permeability
along z, tortuosity, pore sizes) at ``--resolution`` voxels per mean radius, and one row
per pack written to ``results.csv``; ``fit.json`` holds the fits against s, the means per
s with their intervals over seeds and the comparison with Kozeny-Carman, ``figures/`` the
plots. Each scene is kept in ``scenes/`` as it finishes, so
an interrupted run resumes.

Run from the repository root::

    nice python validation/flow/study.py --out validation/flow
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import porepack
from porepack.flow import AnalysisConfig, analyze
from porepack.io.jsonfiles import write_json
from porepack.io.tables import write_csv
from porepack.measure import default_window

S_VALUES = (0.0, 0.08, 0.16, 0.24)
#: Seeds per s by default (seeds 0 to 4).
SEEDS = 5
#: The quantities summarised per s (mean and Student-t interval over seeds) in fit.json.
PER_S = ("porosity", "k_lbm_over_d32sq", "k_kc_over_d32sq", "lbm_over_kc", "network_over_lbm")


#: Box side and target height (mu = 1), the same for every s: 6 mean diameters, at least
#: 4 largest diameters at s = 0.24 (11.84); tall enough that every bulk window holds WINDOW.
WIDTH, HEIGHT = 12.0, 20.0
#: The slab analysed, the same for every pack (above 2 d_max = 5.92 at s = 0.24 and below
#: the lowest top surface less d_max of every pack), so that every image has one shape.
WINDOW = (6.0, 12.0)


def scene(s: float, seed: int, resolution: float) -> dict[str, object]:
    """Deposit and analyse one pack; the row of results.csv."""
    width, height = WIDTH, HEIGHT
    t0 = time.perf_counter()
    p = porepack.simulate(mu=1.0, sigma=s, width=width, height=height, seed=seed, dim=3)
    t_dep = time.perf_counter() - t0
    bulk = default_window(p)
    if not (bulk[0] <= WINDOW[0] and WINDOW[1] <= bulk[1]):
        raise RuntimeError(f"s={s} seed={seed}: the bulk window {bulk} does not hold {WINDOW}")
    config = AnalysisConfig(voxel_size=1.0 / resolution, directions="z", window=WINDOW)
    a = analyze(p, config)
    row = a.rows()[0]
    net = a.network
    return {
    "s": s, "seed": seed, "width": width, "height": height, "spheres": p.n,
        "bulk_z0": bulk[0], "bulk_z1": bulk[1],
        "window_z0": a.voxels.window[0], "window_z1": a.voxels.window[1],
        "resolution": a.voxels.resolution, "voxels": int(a.voxels.image.size),
        "porosity": a.porosity, "porosity_voxels": a.voxels.porosity(),
        "mean_radius": a.mean_radius, "sauter_diameter": a.sauter_diameter,
        "specific_surface": a.specific_surface,
        "specific_surface_voxels": a.voxel_specific_surface,
        "k_lbm_over_d32sq": row["k_lbm"] / a.sauter_diameter**2,
        "k_network_over_d32sq": row["k_network"] / a.sauter_diameter**2,
        "k_kc_over_d32sq": a.kozeny_carman / a.sauter_diameter**2,
        "k_lbm_over_r2": row["k_lbm_over_r2"], "k_network_over_r2": row["k_network_over_r2"],
        "lbm_over_kc": row["lbm_over_kc"], "network_over_kc": row["network_over_kc"],
        "network_over_lbm": row["network_over_lbm"], "tortuosity": row["tortuosity"],
        "formation_factor": row["formation_factor"],
        "coordination": None if net is None else net.coordination,
        "pores": None if net is None else net.pores,
        "lbm_steps": row["lbm_steps"], "lbm_converged": row["lbm_converged"],
        "lbm_seconds": a.lbm["z"].seconds, "deposit_seconds": t_dep,
        "analysis_seconds": a.seconds,
    }  # fmt: skip


def fit(rows: list[dict[str, object]]) -> dict[str, object]:
    """Quadratic fits against s of the porosity, k/d32^2 (both routes) and k/k_KC."""
    s = np.array([float(r["s"]) for r in rows])  # type: ignore[arg-type]
    out: dict[str, object] = {"n": len(rows), "model": "y = a s^2 + b s + c (least squares)"}
    for name in ("porosity", "k_lbm_over_d32sq", "k_network_over_d32sq", "lbm_over_kc",
                 "network_over_kc", "network_over_lbm"):  # fmt: skip
        y = np.array([float(r[name]) for r in rows])  # type: ignore[arg-type]
        a, b, c = np.polyfit(s, y, 2)
        resid = y - np.polyval([a, b, c], s)
        out[name] = {
            "a": a,
            "b": b,
            "c": c,
            "rms_residual": float(np.sqrt(np.mean(resid**2))),
            "mean": float(y.mean()),
            "min": float(y.min()),
            "max": float(y.max()),
        }
    return out


def per_s(rows: list[dict[str, object]], confidence: float = 0.95) -> list[dict[str, object]]:
    """Per s: the mean of each of `PER_S` over the seeds and its Student-t interval."""
    from scipy import stats

    out: list[dict[str, object]] = []
    for s in sorted({float(r["s"]) for r in rows}):  # type: ignore[arg-type]
        group = [r for r in rows if float(r["s"]) == s]  # type: ignore[arg-type]
        entry: dict[str, object] = {"s": s, "seeds": len(group)}
        for name in PER_S:
            y = np.array([float(r[name]) for r in group])  # type: ignore[arg-type]
            mean = float(y.mean())
            half = None
            if y.size > 1:
                sem = float(y.std(ddof=1) / np.sqrt(y.size))
                half = float(stats.t.ppf(0.5 + confidence / 2, y.size - 1) * sem)
            entry[name] = {"mean": mean, "ci_half_width": half}
        out.append(entry)
    return out


def figures(rows: list[dict[str, object]], folder: Path, fits: dict[str, object]) -> None:
    """k/d32^2 (LBM, network, Kozeny-Carman) and porosity against s."""
    from porepack.viz.pack import new_figure, save_figure

    folder.mkdir(parents=True, exist_ok=True)
    s = np.array([float(r["s"]) for r in rows])  # type: ignore[arg-type]
    grid = np.linspace(0.0, s.max(), 100)
    fig = new_figure(9.0, 3.6)
    ax1, ax2 = fig.subplots(1, 2)
    for name, label, colour in (("k_lbm_over_d32sq", "lattice Boltzmann", "tab:blue"),
                                ("k_network_over_d32sq", "network", "tab:orange"),
                                ("k_kc_over_d32sq", "Kozeny-Carman", "k")):  # fmt: skip
        y = [float(r[name]) for r in rows]  # type: ignore[arg-type]
        ax1.plot(s, y, "o", color=colour, label=label, ms=4)
        f = fits.get(name)
        if isinstance(f, dict):
            ax1.plot(grid, np.polyval([f["a"], f["b"], f["c"]], grid), "-", color=colour, lw=1)
    ax1.set_xlabel("s = sigma / mu")
    ax1.set_ylabel("k / d32^2")
    ax1.set_yscale("log")
    ax1.legend(fontsize=8)
    y = [float(r["porosity"]) for r in rows]  # type: ignore[arg-type]
    ax2.plot(s, y, "o", ms=4)
    f = fits["porosity"]
    assert isinstance(f, dict)
    ax2.plot(grid, np.polyval([f["a"], f["b"], f["c"]], grid), "-", lw=1)
    ax2.set_xlabel("s = sigma / mu")
    ax2.set_ylabel("porosity of the window")
    save_figure(fig, folder / "permeability-vs-s.png")


def main() -> None:
    """Run (or resume) the study and write results.csv, fit.json and the figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("validation/flow"))
    ap.add_argument(
        "--resolution",
        type=float,
        default=5.0,
        help="voxels per mu (the voxel side is mu / resolution; 4.25 to 5 voxels per mean "
        "radius on this grid, whose mean radius falls to 0.84 mu at s = 0.24)",
    )
    ap.add_argument("--seeds", type=int, default=SEEDS, help="seeds 0..N-1 per s (default 5)")
    args = ap.parse_args()
    scenes = args.out / "scenes"
    scenes.mkdir(parents=True, exist_ok=True)
    rows = []
    # seed-major: the first seed covers every s before the second starts
    for seed in range(args.seeds):
        for s in S_VALUES:
            path = scenes / f"s{s:.2f}-seed{seed}.json"
            if path.exists():
                row = json.loads(path.read_text())
            else:
                row = scene(s, seed, args.resolution)
                write_json(path, row)
            rows.append(row)
            print(f"s={s:.2f} seed={seed} phi={row['porosity']:.4f} "
                  f"k_lbm/d32^2={row['k_lbm_over_d32sq']:.3e} lbm/KC={row['lbm_over_kc']:.3f} "
                  f"net/lbm={row['network_over_lbm']:.3f} ({row['analysis_seconds']:.0f} s)",
                  flush=True)  # fmt: skip
    write_csv(args.out / "results.csv", rows)
    fits = fit(rows)
    fits["kc_over_d32sq_note"] = "k_KC / d32^2 = eps^3 / (180 (1 - eps)^2)"
    fits["per_s"] = per_s(rows)
    write_json(args.out / "fit.json", fits)
    figures(rows, args.out / "figures", fits)


if __name__ == "__main__":
    main()
