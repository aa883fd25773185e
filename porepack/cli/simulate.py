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
    GRAINS,
    LAW_OPTIONS,
    Parser,
    add_common_options,
    add_law_options,
    emit,
    law_of_options,
    nonnegative_float,
    nonnegative_int,
    positive_float,
    positive_int,
    progress_bar,
    refuse_boundary,
    warn,
    window_type,
)
from porepack.errors import InputError
from porepack.psd.sedimentology import LENGTH_IN_MM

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
    add_law_options(psd, d50_unit="in the length unit of --width")
    psd.add_argument(
        "--psd-file",
        type=Path,
        metavar="FILE",
        help="draw radii from a measured sieve table instead of --mu/--sigma/--law (CSV "
        "with header opening_<unit>,retained_g or percent_passing; radii, --width and "
        "--height are in the unit of the openings)",
    )
    psd.add_argument("--seed", type=nonnegative_int, default=None, help="stream seed (default: 0)")
    psd.add_argument(
        "--unit", choices=tuple(LENGTH_IN_MM), default=None,
        help="length unit of the radii, --width and --height, recorded in packing.json "
        "(default: none, dimensionless; a sieve table names its own)",
    )  # fmt: skip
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
        help="measurement window (default: the bulk, 2 d_max up to the lowest top - d_max; a "
        "pack too shallow for it is written with its porosity undefined and a warning)",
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
        help="deposit the grains of a CSV (header x,r or x,r,tie; with --dim 3 x,y,r or "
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
        names = (*LAW_OPTIONS, "law", "stream")
        _refuse_with(args, "--psd-file", names, "the sieve table gives the radii")
        if args.unit is not None:
            _refuse_with(args, "--psd-file", ("unit",), "the table names its unit")
    elif args.stream is not None:
        names = (*LAW_OPTIONS, "law", "seed")
        _refuse_with(args, "--stream", names, "the stream file gives the grains")
    elif args.law is None and all(getattr(args, name) is None for name in LAW_OPTIONS[2:]):
        missing = [f"--{name}" for name in ("mu", "sigma") if getattr(args, name) is None]
        if missing:
            raise InputError(
                f"{' and '.join(missing)} required (or give --stream FILE to deposit a "
                "given sequence)"
            )
    else:
        law_of_options(args)
    refuse_boundary(args, "a box of spheres is periodic in x and y, with no side walls")
    if args.window is not None and args.window[1] > args.height:
        raise InputError(
            f"--window Y1 = {args.window[1]:g} is above --height {args.height:g}; "
            "the pack ends there, choose Y1 <= height"
        )


def _require_renderer(name: str) -> None:
    """Refuse a run with pictures before depositing when their renderer ``name`` is
    missing."""
    from porepack.optional import require

    try:
        require(name)
    except InputError as exc:
        raise InputError(f"{exc}; or pass --no-plot (no pictures)") from None


def _window(
    args: argparse.Namespace, packing: Packing
) -> tuple[tuple[float, float] | None, str | None]:
    """The measurement window (--window, else the pack's default bulk window) and None; or,
    for a pack with no bulk window, None and the reason with its fix (--window)."""
    if args.window is not None:
        return args.window, None
    try:
        return measure.default_window(packing), None
    except InputError as exc:
        axis = packing.domain.axes[-1].upper()
        return None, f"{exc} (--window {axis}0,{axis}1)"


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
    if args.stream is not None:
        grains = GRAINS[args.dim]
        sequence = grains.read_stream(args.stream)
        domain = grains.domain(args.width, args.boundary)
        for name, values in zip(domain.axes[:-1], sequence, strict=False):
            _check_stream_inside(args.stream, values, args.width, name=name, domain=domain.kind)
        record = _file_record(args.stream, rows=int(sequence[0].shape[0]))
        return _Inputs(sequence=sequence, stream_file=record)
    if args.psd_file is not None:
        from porepack.io.sieve import read_sieve_csv

        measured = read_sieve_csv(args.psd_file, weight_exponent=args.dim)
        return _Inputs(
            psd=measured, psd_file=_file_record(args.psd_file, summary=measured.summary())
        )
    from porepack.psd import make_psd

    law, _ = law_of_options(args)
    params = {name: getattr(args, name) for name in LAW_OPTIONS}
    return _Inputs(psd=make_psd(law, weight_exponent=args.dim, **params))


def _deposit(args: argparse.Namespace, inputs: _Inputs) -> tuple[Packing, float, Paths | None]:
    """Deposit the pack (a progress bar on a terminal); returns it, the run time and, with
    --record-paths, the paths."""
    from porepack.engines.native import deposition as native

    if getattr(args, "record_paths", False):
        start = time.perf_counter()
        packing, paths = _record(args, inputs)
        return packing, time.perf_counter() - start, paths

    if inputs.psd is not None:
        inputs.psd.ppf(0.5)  # set the sampler up (PINV imports scipy.stats) before the clock
    start = time.perf_counter()
    grains = GRAINS[args.dim]
    unit = " " + grains.domain.grains
    with progress_bar(args, desc="deposit", unit=unit, unit_scale=True) as bar:

        def progress(n: int) -> None:
            bar.update(n - bar.n)

        if inputs.sequence is not None:
            packing = grains.deposit_sequence(
                *inputs.sequence, width=args.width, height=args.height,
                max_grains=args.max_grains, progress=progress, **grains.sequence_options(args),
            )  # fmt: skip
        else:
            assert inputs.psd is not None
            packing = native.simulate_psd(
                inputs.psd, width=args.width, height=args.height,
                seed=0 if args.seed is None else args.seed, boundary=args.boundary,
                max_grains=args.max_grains, progress=progress, dim=args.dim,
            )  # fmt: skip
    return packing, time.perf_counter() - start, None


def _record(args: argparse.Namespace, inputs: _Inputs) -> tuple[Packing, Paths]:
    """Deposit the pack with every grain's path recorded."""
    from porepack.engines.native import deposition as native
    from porepack.stream import ParticleStream

    grains = GRAINS[args.dim]
    if inputs.sequence is not None:
        return grains.trace_sequence(
            *inputs.sequence, width=args.width, height=args.height,
            max_grains=args.max_grains, **grains.sequence_options(args),
        )  # fmt: skip
    assert inputs.psd is not None
    seed = 0 if args.seed is None else args.seed
    domain = grains.domain(args.width, args.boundary)
    stream = ParticleStream(seed=seed, psd=inputs.psd, domain=domain)
    with progress_bar(args, desc="deposit", unit=" grains", unit_scale=True) as bar:

        def progress(n: int) -> None:
            bar.update(n - bar.n)

        return native.trace_stream(
            stream, height=args.height, max_grains=args.max_grains, progress=progress
        )


def _write_folder(
    stage: Path,
    args: argparse.Namespace,
    inputs: _Inputs,
    packing: Packing,
    *,
    window: tuple[float, float] | None,
    porosity: float | None,
    seconds: float,
    paths: Paths | None = None,
    undefined: str | None = None,
) -> dict[str, Any]:
    """Write packing.csv, the pictures (unless --no-plot), paths.npz (with --record-paths)
    and packing.json; return the JSON. ``undefined`` is why the porosity is not defined
    (no window; ``window`` and ``porosity`` are None then)."""
    from porepack.io import packfiles as pio

    files = [pio.CSV_NAME, pio.JSON_NAME]
    csv_sha256 = pio.write_packing_csv(stage / pio.CSV_NAME, packing)
    if paths is not None:
        from porepack.io.pathfiles import PATHS_NAME, write_paths

        write_paths(stage / PATHS_NAME, paths)
        files.append(PATHS_NAME)
    skipped = None if args.no_plot else _pictures_skipped(packing)
    if not args.no_plot and skipped is None:
        files += GRAINS[packing.dim].pictures(packing, stage, window=window, porosity=porosity)
    elif skipped is not None:
        warn(f"pictures skipped: {skipped}")
    extra = {
        "window_source": "given" if args.window is not None else "default",
        "max_grains": args.max_grains,
        "stream": inputs.stream_file,
        "psd_file": inputs.psd_file,
        "files": files,
        "csv_sha256": csv_sha256,
        "argv": getattr(args, "argv", None),
    }
    if undefined is not None:
        extra["porosity_undefined"] = undefined
    if skipped is not None:
        extra["pictures_skipped"] = skipped
    extra["length_unit"] = _length_unit(args, inputs)
    if inputs.psd is not None:
        extra["sedimentology"] = _sedimentology(inputs.psd, args.dim, extra["length_unit"])
    meta = pio.packing_metadata(
        packing, window=window, porosity=porosity, seconds=seconds, extra=extra
    )
    pio.write_json(stage / pio.JSON_NAME, meta)
    return meta


#: Pictures are drawn for lengths in ``[2**-PICTURE_EXPONENT, 2**PICTURE_EXPONENT]``
#: (5.4e-20 to 1.8e19): matplotlib fails on a pack of disks of radius 1e-38 (a singular
#: transform; 1e-30 is drawn), so the band keeps a margin.
PICTURE_EXPONENT = 64


def _length_unit(args: argparse.Namespace, inputs: _Inputs) -> str | None:
    """The length unit of the pack: --unit, the sieve table's, or None (dimensionless)."""
    if inputs.psd_file is not None:
        return str(inputs.psd_file["summary"]["unit"])
    return args.unit  # type: ignore[no-any-return]


def _sedimentology(psd: PSD, dim: int, unit: str | None) -> dict[str, Any]:
    """`porepack.psd.describe` of the pack's PSD; without a unit, phi reads one length
    unit as 1 mm (``unit_assumed``)."""
    from porepack.psd import describe

    stats = describe(psd, dim, unit or "mm")
    if unit is None:
        stats["unit_assumed"] = True
    return stats


def _pictures_skipped(packing: Packing) -> str | None:
    """Why the pictures of ``packing`` are not drawn (None: they are): lengths outside
    ``[2**-PICTURE_EXPONENT, 2**PICTURE_EXPONENT]``."""
    if packing.n == 0:
        return None
    smallest, largest = float(packing.r.min()), max(packing.width, packing.top)
    low, high = 2.0**-PICTURE_EXPONENT, 2.0**PICTURE_EXPONENT
    if low <= smallest and largest <= high:
        return None
    return (
        f"the lengths ({smallest:.4g} to {largest:.4g}) lie outside [{low:.3g}, {high:.3g}], "
        "where the plotting library fails; the pack and its porosity are written (give the "
        "sizes in a length unit that brings them near 1 for pictures)"
    )


def _summary(
    args: argparse.Namespace,
    inputs: _Inputs,
    packing: Packing,
    *,
    window: tuple[float, float] | None,
    porosity: float | None,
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
    phi, where = "undefined", "none"
    if window is not None and porosity is not None:
        phi, where = f"{porosity:.5f}", f"[{window[0]:.4g}, {window[1]:.4g}]"
    return (
        f"{packing.domain.grains} {packing.n}  porosity {phi}{measured}  window {where}  "
        f"stop {packing.stop}  time {seconds:.2f} s  -> {args.out}"
    )


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run ``porepack simulate``: deposit, measure, write the output folder, summarise.

    A pack without a default bulk window (too shallow) is written all the same, with its
    porosity undefined (null in packing.json, the reason beside it) and a warning naming
    the fix (--window).
    """
    from porepack.io.atomic import OutputFolder

    _check_simulate_args(args)
    renderer = GRAINS[args.dim].renderer
    if renderer is not None and not args.no_plot:
        _require_renderer(renderer)
    inputs = _read_inputs(args)
    with OutputFolder(args.out, force=args.force, managed=_MANAGED) as stage:
        packing, seconds, paths = _deposit(args, inputs)
        window, undefined = _window(args, packing)
        porosity = None if window is None else measure.porosity(packing, window)
        meta = _write_folder(
            stage, args, inputs, packing, window=window, porosity=porosity, seconds=seconds,
            paths=paths, undefined=undefined,
        )  # fmt: skip
    if undefined is not None:
        warn(f"porosity undefined: {undefined}")
    text = _summary(args, inputs, packing, window=window, porosity=porosity, seconds=seconds)
    emit(args, text, {**meta, "out": str(args.out)})
    return EXIT_OK
