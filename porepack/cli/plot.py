"""``porepack plot``: draw a sweep's figures (PNG and SVG) into ``DIR/figures``.

Bad input raises `InputError` (exit code 2 from the CLI).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import porepack.cli.common as common
from porepack.cli.sweep import FIGURES, results_dim
from porepack.errors import InputError

__all__ = ["add_plot", "cmd_plot"]


def add_plot(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack plot``."""

    p = subparsers.add_parser(
        "plot",
        help="draw the study's figures (PNG and SVG) into DIR/figures",
        description=(
            "Draw porosity against sigma/mu with the fit, its 95%% band and the note's "
            "parabola; porosity against mu at fixed s; the boundary effect (one stream with "
            "walls and periodic); and porosity profiles against height for a few PSDs. For "
            "a study of spheres: the literature's equal spheres instead of the note, no "
            "boundary effect (the box is periodic), profiles in the study's box, and with "
            "--beside the study beside a study of disks."
        ),
    )
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep folder")
    p.add_argument(
        "--mu", type=common.positive_float, default=30.0, help="mu of the boundary and profile "
        "figures (default 30)",
    )  # fmt: skip
    p.add_argument(
        "--s", type=common.nonnegative_float, default=0.2, help="sigma/mu of the boundary figure "
        "(default 0.2)",
    )  # fmt: skip
    p.add_argument(
        "--profile-s", default="0,0.1,0.2,0.3", metavar="LIST",
        help="sigma/mu values of the profile figure (default 0,0.1,0.2,0.3)",
    )  # fmt: skip
    p.add_argument(
        "--width", type=common.positive_float,
        help="domain width (default 4000; spheres: the study's box side at --mu)",
    )  # fmt: skip
    p.add_argument(
        "--height", type=common.positive_float,
        help="domain height (default 3000; spheres: the study's height at --mu)",
    )  # fmt: skip
    p.add_argument("--seed", type=common.nonnegative_int, default=1, help="stream seed")
    p.add_argument(
        "--beside", type=Path, metavar="DIR2D",
        help="a study of disks to draw beside this study of spheres (figure dimensions)",
    )  # fmt: skip
    common.add_common_options(p)
    p.set_defaults(func=cmd_plot)


def cmd_plot(args: argparse.Namespace) -> int:
    """Run ``porepack plot``."""
    from porepack.study.store import read_results
    from porepack.study.sweep import boundary_packs, parse_values, profile_packs
    from porepack.viz import study as figures

    config, rows = read_results(args.dir)
    dim = results_dim(config, rows)
    if args.beside is not None and dim != 3:
        raise InputError("--beside draws a study of spheres beside one of disks; DIR is a "
                         "study of disks (give the study of spheres as DIR)")  # fmt: skip
    profile_s = parse_values(args.profile_s, name="--profile-s")
    for s in (args.s, *profile_s):
        if not s < 0.5:
            raise InputError(f"sigma/mu = {s:g} is not below 0.5; the PSD needs mu - 2 sigma > 0")
    periodic = [r for r in rows if r.get("boundary", "periodic") == "periodic"]
    if len(periodic) < 4 or len({r["sigma"] / r["mu"] for r in periodic}) < 3:
        raise InputError(
            f"the sweep has {len(periodic)} periodic scenes; the figures need at least 4 at 3 "
            "or more values of sigma/mu"
        )
    width, height = args.width, args.height
    if dim == 3 and (width is None or height is None):
        if config is None:
            raise InputError("a results.csv of spheres does not record the box; give "
                             "--width and --height (or plot the sweep folder)")  # fmt: skip
        box = config.domain(args.mu)
        width = box[0] if width is None else width
        height = box[1] if height is None else height
    width = 4000.0 if width is None else width
    height = 3000.0 if height is None else height
    beside = None
    if args.beside is not None:
        beside_config, beside = read_results(args.beside)
        if results_dim(beside_config, beside) != 2:
            raise InputError(f"--beside {args.beside} is a study of spheres; give a study of "
                             "disks (for example validation/paper)")  # fmt: skip
    out = (args.dir if args.dir.is_dir() else args.dir.parent) / FIGURES
    out.mkdir(parents=True, exist_ok=True)

    jobs = [
        lambda: figures.porosity_against_s(rows, out / "porosity_vs_s", dim=dim),
        lambda: figures.porosity_against_mu(rows, out / "porosity_vs_mu"),
        lambda: figures.porosity_profiles(profile_packs(
            mu=args.mu, s_values=profile_s, width=width, height=height,
            seed=args.seed, dim=dim,
        ), stem=out / "profiles"),
    ]  # fmt: skip
    if dim == 2:
        jobs.insert(2, lambda: figures.boundary_effect(boundary_packs(
            mu=args.mu, sigma=args.s * args.mu, width=width, height=height, seed=args.seed,
        ), seed=args.seed, stem=out / "boundary_effect"))  # fmt: skip
    if beside is not None:
        jobs.append(lambda: figures.dimensions(rows, beside, out / "dimensions"))
    written: list[Path] = []
    for job in common.progress_bar(args, jobs, desc="figures", unit="figure"):
        written += job()
    common.emit(args, "\n".join(str(p) for p in written), {"figures": [str(p) for p in written]})
    return 0
