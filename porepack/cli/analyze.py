"""``porepack analyze``: pore structure and permeability of a 3D pack's bulk window.

``add_analyze(subparsers)`` declares the command and ``cmd_analyze(args)`` runs it;
`porepack.cli.app` registers it. Writes ``analysis.json``, ``analysis.csv`` and the
figures of `porepack.viz.flow` into ``--out`` (default ``PACK_DIR/analysis``).
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import porepack.cli.common as common
from porepack.errors import InputError

__all__ = ["add_analyze", "cmd_analyze"]


def _resolutions(text: str) -> list[float]:
    values = []
    for part in text.split(","):
        try:
            v = float(part)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{part!r} is not a number") from None
        if not v > 0 or v != v or v == float("inf"):
            raise argparse.ArgumentTypeError(f"must be finite and > 0 (got {part!r})")
        values.append(v)
    return values


def add_analyze(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack analyze``."""
    from porepack.flow.analysis import DEFAULT_RESOLUTION, MIN_RESOLUTION, SOLVERS

    p = subparsers.add_parser(
        "analyze",
        help="permeability and pore structure of a 3D pack (the flow extra)",
        description=(
            "Read the pack of spheres in PACK_DIR (the folder 'porepack simulate --dim 3' "
            "writes), voxelise its bulk window periodically in x and y, and compute the "
            "exact and voxel porosity and specific surface, the pore sizes (local "
            "thickness), the SNOW2 pore network and its coordination, the permeability in "
            "each direction by a lattice Boltzmann solve and by the network (Stokes flow), "
            "tortuosity and formation factor, and the Kozeny-Carman prediction on the "
            "Sauter diameter. Writes analysis.json, analysis.csv (one row per direction) "
            "and figures. Needs the flow extra: pip install -e '.[flow]'."
        ),
    )
    p.add_argument("pack", type=Path, metavar="PACK_DIR", help="a 'porepack simulate' folder")
    p.add_argument(
        "--resolution", type=common.positive_float, default=DEFAULT_RESOLUTION, metavar="N",
        help=f"voxels per mean radius (default {DEFAULT_RESOLUTION:g}, at least "
        f"{MIN_RESOLUTION:g})",
    )  # fmt: skip
    p.add_argument("--directions", default="xyz", help="flow directions (default xyz)")
    p.add_argument(
        "--solver", default=",".join(SOLVERS), metavar="LIST",
        help="permeability routes, comma-separated among lbm, network (default both)",
    )  # fmt: skip
    p.add_argument(
        "--convergence", type=_resolutions, metavar="N1,N2,...",
        help="also solve (lattice Boltzmann, first direction) at these resolutions and "
        "plot k against resolution",
    )  # fmt: skip
    p.add_argument(
        "--no-structure", action="store_true", help="skip the pore sizes and the tortuosity"
    )
    p.add_argument("--no-plot", action="store_true", help="write no figures")
    p.add_argument(
        "--out", type=Path, metavar="DIR", help="output folder (default PACK_DIR/analysis)"
    )
    p.add_argument("--force", action="store_true", help="write into a non-empty --out folder")
    common.add_common_options(p)
    p.set_defaults(func=cmd_analyze)


def cmd_analyze(args: argparse.Namespace) -> int:
    """Run ``porepack analyze``."""
    from porepack.flow.analysis import AnalysisConfig, analyze, resolution_series
    from porepack.io.atomic import OutputFolder
    from porepack.io.jsonfiles import write_json
    from porepack.io.packfiles import read_length_unit, read_packing
    from porepack.io.tables import write_csv
    from porepack.optional import require

    solvers = tuple(s.strip() for s in args.solver.split(",") if s.strip())
    config = AnalysisConfig(
        resolution=args.resolution,
        directions=args.directions,
        solvers=solvers,
        structure=not args.no_structure,
    )
    for name in ("porespy", "openpnm", "lbmpy"):
        require(name)
    packing = read_packing(args.pack, check=True)
    config = dataclasses.replace(config, length_unit=read_length_unit(args.pack))
    if packing.domain.grains != "spheres":
        raise InputError(
            f"{args.pack} holds a pack of disks; analyze takes a pack of spheres "
            "(porepack simulate --dim 3)"
        )
    out = args.out if args.out is not None else Path(args.pack) / "analysis"
    folder = OutputFolder(
        out, force=args.force, managed=("analysis.json", "analysis.csv", "resolution.csv")
    )
    result = analyze(packing, config)
    series = []
    if args.convergence:
        extra = sorted(set(args.convergence) - {args.resolution})
        series = resolution_series(
            packing, extra, direction=args.directions[0], settings=config.lbm
        )
        if "lbm" in solvers:
            res = result.lbm[args.directions[0]]
            k = res.permeability * result.voxels.voxel_size**2
            series.append(
                {
                    "resolution": result.voxels.resolution,
                    "voxels": int(result.voxels.image.size),
                    "k": k,
                    "k_over_r2": k / result.mean_radius**2,
                    "steps": res.steps,
                    "converged": res.converged,
                    "seconds": res.seconds,
                }
            )
        series.sort(key=lambda row: float(row["resolution"]))
        for row in series:
            row["direction"] = args.directions[0]
    record = result.record()
    if series:
        record["resolution_series"] = series
    with folder as stage:
        write_csv(stage / "analysis.csv", result.rows())
        if series:
            write_csv(stage / "resolution.csv", series)
        if not args.no_plot:
            from porepack.viz.flow import plot_flow_figures

            plot_flow_figures(result, stage, series)
        write_json(stage / "analysis.json", record)
    lines = [
        f"porosity {result.porosity:.5f} (voxels {result.voxels.porosity():.5f}), specific "
        f"surface {result.specific_surface:.5g} (voxels {result.voxel_specific_surface:.5g}), "
        f"d32 {result.sauter_diameter:.5g}, Kozeny-Carman k {result.kozeny_carman:.4g}"
    ]
    for row in result.rows():
        parts = [f"k_{row['direction']}:"]
        if row["k_lbm"] is not None:
            parts.append(f"lbm {row['k_lbm']:.4g} ({row['lbm_over_kc']:.3f} KC)")
            if row["k_lbm_darcy"] is not None:
                parts.append(f"= {row['k_lbm_m2']:.4g} m^2 = {row['k_lbm_darcy']:.4g} darcy")
        if row["k_network"] is not None:
            parts.append(f"network {row['k_network']:.4g} ({row['network_over_kc']:.3f} KC)")
        if row["tortuosity"] is not None:
            parts.append(f"tortuosity {row['tortuosity']:.3f} F {row['formation_factor']:.3g}")
        lines.append("  ".join(parts))
    if result.network is not None:
        lines.append(
            f"network: {result.network.pores} pores, coordination "
            f"{result.network.coordination:.3f}"
        )
    lines.append(f"-> {out}  ({result.seconds:.1f} s)")
    common.emit(args, "\n".join(lines), {"out": str(out), **record})
    return common.EXIT_OK
