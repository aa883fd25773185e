"""``porepack simulate``: deposit one pack and write its output folder."""

from __future__ import annotations

import argparse
import hashlib
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from porepack import measure
from porepack.cli.common import (
    BOUNDARIES,
    EXIT_OK,
    LAWS,
    Parser,
    add_common_options,
    emit,
    nonnegative_float,
    nonnegative_int,
    positive_float,
    positive_int,
    progress_bar,
    window_type,
)
from porepack.errors import InputError

if TYPE_CHECKING:
    import numpy as np

    from porepack.packing import Packing
    from porepack.paths import Paths
    from porepack.psd import PSD

__all__ = ["add_simulate", "cmd_simulate"]

#: The files ``simulate`` writes (2D: the pack picture; 3D: the four pictures of spheres).
_MANAGED = (
    "packing.csv",
    "packing.json",
    "packing.png",
    "packing-section.png",
    "packing-top.png",
    "packing-profile.png",
    "paths.npz",
)


def add_simulate(subparsers: argparse._SubParsersAction[Parser]) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="deposit one pack and write packing.csv, packing.json, packing.png",
        description=(
            "Deposit disks on a strip until one comes to rest above --height, measure the "
            "porosity of the bulk window and write packing.csv (x,y,r in deposition "
            "order), packing.json (inputs and results) and packing.png into --out. With "
            "--dim 3, deposit spheres in a square box periodic in x and y: packing.csv "
            "holds x,y,z,r and the three supports, and the pictures are a rendering "
            "(packing.png, pyvista), a vertical section, a top view and the porosity profile."
        ),
    )
    psd = p.add_argument_group("size distribution (not used with --stream)")
    psd.add_argument("--mu", type=positive_float, help="mean radius mu (> 0)")
    psd.add_argument("--sigma", type=nonnegative_float, help="standard deviation (>= 0)")
    psd.add_argument(
        "--law", choices=LAWS, default=None, help="radius law (default: weighted-normal)"
    )
    psd.add_argument(
        "--psd-file",
        type=Path,
        metavar="FILE",
        help="draw radii from a measured sieve table instead of --mu/--sigma/--law (CSV "
        "with header opening_<unit>,retained_g or percent_passing; radii, --width and "
        "--height are in the unit of the openings)",
    )
    psd.add_argument("--seed", type=nonnegative_int, default=None, help="stream seed (default: 0)")
    strip = p.add_argument_group("strip (a box with --dim 3)")
    strip.add_argument(
        "--dim",
        type=int,
        choices=(2, 3),
        default=2,
        help="2: disks on a strip (default); 3: spheres in the box [0, L)^2, periodic in x "
        "and y (radii weighted 1/r^3)",
    )
    strip.add_argument(
        "--width",
        type=positive_float,
        required=True,
        help="strip width L, the box side with --dim 3 (>= 4 d_max)",
    )
    strip.add_argument(
        "--height", type=positive_float, required=True, help="target pack height (> 0)"
    )
    strip.add_argument(
        "--boundary",
        choices=BOUNDARIES,
        default="periodic",
        help="side boundary (default: periodic; a box of spheres is always periodic)",
    )
    run = p.add_argument_group("run")
    run.add_argument(
        "--window",
        type=window_type,
        metavar="Y0,Y1",
        help="measurement window (default: the bulk, 2 d_max up to the lowest top - d_max)",
    )
    run.add_argument(
        "--max-grains",
        "--max-disks",
        "--max-spheres",
        dest="max_grains",
        type=positive_int,
        metavar="N",
        help="stop after N grains at most (--max-disks and --max-spheres are aliases, "
        "kept for one release: use --max-grains)",
    )
    run.add_argument(
        "--stream",
        type=Path,
        metavar="FILE",
        help="deposit the disks of a CSV (header x,r or x,r,tie; with --dim 3 x,y,r or "
        "x,y,r,tie, tie a direction in radians) instead of a generated stream; deposition "
        "also ends when the file runs out",
    )
    out = p.add_argument_group("output")
    out.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    out.add_argument("--force", action="store_true", help="write into a non-empty --out folder")
    out.add_argument(
        "--no-plot", action="store_true", help="do not write packing.png (no pictures in 3D)"
    )
    out.add_argument(
        "--record-paths",
        action="store_true",
        help="also write paths.npz, the exact path of every grain (for porepack animate; "
        "the pack is the same)",
    )
    add_common_options(p)
    p.set_defaults(func=cmd_simulate)


def _refuse_with(
    args: argparse.Namespace, option: str, names: tuple[str, ...], reason: str
) -> None:
    """Refuse the options ``names`` given together with ``option`` (which ``reason``)."""
    given = [f"--{name}" for name in names if getattr(args, name) is not None]
    if given:
        raise InputError(
            f"{', '.join(given)} cannot be used with {option} ({reason}); drop them or "
            f"drop {option}"
        )


def _check_simulate_args(args: argparse.Namespace) -> None:
    """Cross-option checks of ``simulate`` (each option's own value is checked already)."""
    if args.psd_file is not None:
        names = ("mu", "sigma", "law", "stream")
        _refuse_with(args, "--psd-file", names, "the sieve table gives the radii")
    elif args.stream is not None:
        names = ("mu", "sigma", "law", "seed")
        _refuse_with(args, "--stream", names, "the stream file gives the disks")
    else:
        missing = [f"--{name}" for name in ("mu", "sigma") if getattr(args, name) is None]
        if missing:
            raise InputError(
                f"{' and '.join(missing)} required (or give --stream FILE to deposit a "
                "given sequence)"
            )
    if args.dim == 3 and args.boundary != "periodic":
        raise InputError(
            f"--boundary {args.boundary} cannot be used with --dim 3 (a box of spheres is "
            "periodic in x and y, with no side walls); drop --boundary"
        )
    if args.window is not None and args.window[1] > args.height:
        raise InputError(
            f"--window Y1 = {args.window[1]:g} is above --height {args.height:g}; "
            "the pack ends there, choose Y1 <= height"
        )


def _require_renderer() -> None:
    """Refuse a 3D run with pictures before depositing when pyvista is missing."""
    from porepack.optional import require

    try:
        require("pyvista")
    except InputError as exc:
        raise InputError(f"{exc}; or pass --no-plot (no pictures)") from None


def _default_window(packing: Packing) -> tuple[float, float]:
    try:
        return measure.default_window(packing)
    except InputError as exc:
        axis = "Z" if packing.dim == 3 else "Y"
        raise InputError(f"{exc} (--window {axis}0,{axis}1)") from None


def _check_stream_inside(
    path: Path, x: np.ndarray, width: float, *, name: str = "x", domain: str = "strip"
) -> None:
    """Name the file line of the first drop position outside ``[0, width)``."""
    outside = (x < 0) | (x >= width)
    if outside.any():
        row = int(outside.argmax())
        raise InputError(
            f"{path}:{row + 2}: {name} = {float(x[row])!r} is outside the {domain} "
            f"[0, {width:g}); give drop positions inside it, or a larger --width"
        )


def _file_record(path: Path, **details: Any) -> dict[str, Any]:
    """What ``packing.json`` says about an input file: its path, SHA-256 and ``details``."""
    return {"path": str(path), "sha256": hashlib.sha256(path.read_bytes()).hexdigest(), **details}


@dataclass(frozen=True)
class _Inputs:
    """What a ``simulate`` run deposits: a PSD, or a given sequence, and their records."""

    psd: PSD | None = None
    sequence: tuple[np.ndarray, ...] | None = None
    psd_file: dict[str, Any] | None = None
    stream_file: dict[str, Any] | None = None


def _read_inputs(args: argparse.Namespace) -> _Inputs:
    """The PSD of --psd-file or --mu/--sigma/--law, or the sequence of --stream."""
    if args.stream is not None and args.dim == 3:
        from porepack.io.packfiles import read_sphere_stream_csv

        spheres = read_sphere_stream_csv(args.stream)
        for name, values in zip(("x", "y"), spheres[:2], strict=True):
            _check_stream_inside(args.stream, values, args.width, name=name, domain="box")
        record = _file_record(args.stream, rows=int(spheres[0].shape[0]))
        return _Inputs(sequence=spheres, stream_file=record)
    if args.stream is not None:
        from porepack.io.packfiles import read_stream_csv

        x, r, tie = read_stream_csv(args.stream)
        _check_stream_inside(args.stream, x, args.width)
        record = _file_record(args.stream, rows=int(x.shape[0]))
        return _Inputs(sequence=(x, r, tie), stream_file=record)
    if args.psd_file is not None:
        from porepack.io.sieve import read_sieve_csv

        measured = read_sieve_csv(args.psd_file, weight_exponent=args.dim)
        return _Inputs(
            psd=measured, psd_file=_file_record(args.psd_file, summary=measured.summary())
        )
    from porepack.psd import make_psd

    law = args.law or "weighted-normal"
    if args.dim == 3:
        return _Inputs(psd=make_psd(law, args.mu, args.sigma, weight_exponent=3))
    return _Inputs(psd=make_psd(law, args.mu, args.sigma))


def _deposit(args: argparse.Namespace, inputs: _Inputs) -> tuple[Packing, float, Paths | None]:
    """Deposit the pack (a progress bar on a terminal); returns it, the run time and, with
    --record-paths, the paths."""
    from porepack.engines.native.deposition import (
        deposit_sequence,
        deposit_sphere_sequence,
        simulate_psd,
    )

    if getattr(args, "record_paths", False):
        start = time.perf_counter()
        packing, paths = _record(args, inputs)
        return packing, time.perf_counter() - start, paths

    if inputs.psd is not None:
        inputs.psd.ppf(0.5)  # set the sampler up (PINV imports scipy.stats) before the clock
    start = time.perf_counter()
    unit = " spheres" if args.dim == 3 else " disks"
    with progress_bar(args, desc="deposit", unit=unit, unit_scale=True) as bar:

        def progress(n: int) -> None:
            bar.update(n - bar.n)

        if inputs.sequence is not None and args.dim == 3:
            packing = deposit_sphere_sequence(
                *inputs.sequence, width=args.width, height=args.height,
                max_grains=args.max_grains, progress=progress,
            )  # fmt: skip
        elif inputs.sequence is not None:
            packing = deposit_sequence(
                *inputs.sequence, width=args.width, height=args.height,
                boundary=args.boundary, max_grains=args.max_grains, progress=progress,
            )  # fmt: skip
        else:
            assert inputs.psd is not None
            packing = simulate_psd(
                inputs.psd, width=args.width, height=args.height,
                seed=0 if args.seed is None else args.seed, boundary=args.boundary,
                max_grains=args.max_grains, progress=progress, dim=args.dim,
            )  # fmt: skip
    return packing, time.perf_counter() - start, None


def _record(args: argparse.Namespace, inputs: _Inputs) -> tuple[Packing, Paths]:
    """Deposit the pack with every grain's path recorded."""
    from porepack.domain import Box, Strip
    from porepack.engines.native.deposition import (
        trace_sequence,
        trace_sphere_sequence,
        trace_stream,
    )
    from porepack.stream import ParticleStream

    if inputs.sequence is not None and args.dim == 3:
        return trace_sphere_sequence(
            *inputs.sequence, width=args.width, height=args.height, max_grains=args.max_grains
        )
    if inputs.sequence is not None:
        return trace_sequence(
            *inputs.sequence, width=args.width, height=args.height, boundary=args.boundary,
            max_grains=args.max_grains,
        )  # fmt: skip
    assert inputs.psd is not None
    domain = Box(args.width) if args.dim == 3 else Strip(args.width, args.boundary)
    seed = 0 if args.seed is None else args.seed
    stream = ParticleStream(seed=seed, psd=inputs.psd, domain=domain)
    with progress_bar(args, desc="deposit", unit=" grains", unit_scale=True) as bar:

        def progress(n: int) -> None:
            bar.update(n - bar.n)

        return trace_stream(
            stream, height=args.height, max_grains=args.max_grains, progress=progress
        )


def _write_folder(
    stage: Path,
    args: argparse.Namespace,
    inputs: _Inputs,
    packing: Packing,
    *,
    window: tuple[float, float],
    porosity: float,
    seconds: float,
    paths: Paths | None = None,
) -> dict[str, Any]:
    """Write packing.csv, packing.png (unless --no-plot), paths.npz (with --record-paths)
    and packing.json; return the JSON."""
    from porepack.io import packfiles as pio

    files = [pio.CSV_NAME, pio.JSON_NAME]
    csv_sha256 = pio.write_packing_csv(stage / pio.CSV_NAME, packing)
    if paths is not None:
        from porepack.io.pathfiles import PATHS_NAME, write_paths

        write_paths(stage / PATHS_NAME, paths)
        files.append(PATHS_NAME)
    if not args.no_plot and packing.dim == 3:
        from porepack.viz.spheres import plot_sphere_pictures

        files += plot_sphere_pictures(packing, stage, window=window, porosity=porosity)
    elif not args.no_plot:
        from porepack.viz.pack import plot_packing

        plot_packing(packing, stage / "packing.png", window=window, porosity=porosity)
        files.append("packing.png")
    extra = {
        "window_source": "given" if args.window is not None else "default",
        "max_grains": args.max_grains,
        "stream": inputs.stream_file,
        "psd_file": inputs.psd_file,
        "files": files,
        "csv_sha256": csv_sha256,
        "argv": getattr(args, "argv", None),
    }
    meta = pio.packing_metadata(
        packing, window=window, porosity=porosity, seconds=seconds, extra=extra
    )
    pio.write_json(stage / pio.JSON_NAME, meta)
    return meta


def _summary(
    args: argparse.Namespace,
    inputs: _Inputs,
    packing: Packing,
    *,
    window: tuple[float, float],
    porosity: float,
    seconds: float,
) -> str:
    """The one line ``simulate`` prints."""
    measured = ""
    if inputs.psd_file is not None:
        stats = inputs.psd_file["summary"]
        measured = (
            f"  mean radius {stats['mean_radius']:.4g} {stats['unit']}  "
            f"sigma/mu {stats['sorting']:.4f}"
        )
    grains = "spheres" if packing.dim == 3 else "disks"
    return (
        f"{grains} {packing.n}  porosity {porosity:.5f}{measured}  window [{window[0]:.4g}, "
        f"{window[1]:.4g}]  stop {packing.stop}  time {seconds:.2f} s  -> {args.out}"
    )


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run ``porepack simulate``: deposit, measure, write the output folder, summarise."""
    from porepack.io.atomic import OutputFolder

    _check_simulate_args(args)
    if args.dim == 3 and not args.no_plot:
        _require_renderer()
    inputs = _read_inputs(args)
    with OutputFolder(args.out, force=args.force, managed=_MANAGED) as stage:
        packing, seconds, paths = _deposit(args, inputs)
        window = args.window if args.window is not None else _default_window(packing)
        porosity = measure.porosity(packing, window)
        meta = _write_folder(
            stage, args, inputs, packing, window=window, porosity=porosity, seconds=seconds,
            paths=paths,
        )  # fmt: skip
    text = _summary(args, inputs, packing, window=window, porosity=porosity, seconds=seconds)
    emit(args, text, {**meta, "out": str(args.out)})
    return EXIT_OK
