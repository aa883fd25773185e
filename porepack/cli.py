"""The ``porepack`` command line.

One function per subcommand: ``_add_<name>(subparsers)`` declares its options and
``cmd_<name>(args) -> int`` runs it. `main` parses, dispatches and turns errors into a
one-line ``porepack: error: <message>`` on stderr: exit code 2 for bad input (including
bad options), 1 for anything else, no traceback unless ``--debug`` is given.

To add a subcommand, write ``_add_<name>`` (which calls ``set_defaults(func=cmd_<name>)``)
and ``cmd_<name>``, and append ``_add_<name>`` to `SUBCOMMANDS`. A command raises
`InputError` for bad input; it never prints errors or calls ``sys.exit`` itself.
matplotlib is imported only when a plot is drawn.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from porepack.bench_cli import add_bench
from porepack.errors import InputError
from porepack.export_cli import add_export
from porepack.psd import LAWS
from porepack.stress_cli import add_stress
from porepack.study_cli import add_fit, add_plot, add_sweep
from porepack.validation.cli import add_validate

if TYPE_CHECKING:
    import numpy as np

    from porepack.packing import Packing

__all__ = ["EXIT_ERROR", "EXIT_INPUT", "EXIT_OK", "build_parser", "cmd_simulate", "main"]

EXIT_OK = 0
#: Exit code of any failure that is not bad input.
EXIT_ERROR = 1
#: Exit code of bad input: options, values, files (argparse's own code for usage errors).
EXIT_INPUT = 2

PROG = "porepack"
_BOUNDARIES = ("periodic", "walls")
_LAWS = LAWS
_MANAGED = ("packing.csv", "packing.json", "packing.png")


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line: ``porepack: error: <message>``."""

    def error(self, message: str) -> NoReturn:
        hint = f"see '{self.prog} --help'"
        self.exit(EXIT_INPUT, f"{PROG}: error: {message}; {hint}\n")


# ------------------------------------------------------------------------ option types


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number (got {text!r})")
    return value


def finite_float(text: str) -> float:
    """Option type: a finite float (NaN and inf are rejected)."""
    return _number(text)


def positive_float(text: str) -> float:
    """Option type: a finite float > 0."""
    value = _number(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0 (got {text!r}); give a positive value")
    return value


def nonnegative_float(text: str) -> float:
    """Option type: a finite float >= 0."""
    value = _number(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0 (got {text!r}); give 0 or more")
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def nonnegative_int(text: str) -> int:
    """Option type: an integer >= 0."""
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0 (got {text!r}); give 0 or more")
    return value


def positive_int(text: str) -> int:
    """Option type: an integer >= 1."""
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1 (got {text!r}); give 1 or more")
    return value


def window_type(text: str) -> tuple[float, float]:
    """Option type: ``Y0,Y1``, two finite numbers with ``0 <= Y0 < Y1``."""
    parts = text.split(",")
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f"expected Y0,Y1 (two numbers), got {text!r}")
    y0, y1 = (_number(p.strip()) for p in parts)
    if y0 < 0:
        raise argparse.ArgumentTypeError(f"Y0 = {y0:g} is below the floor; use Y0 >= 0")
    if not y1 > y0:
        raise argparse.ArgumentTypeError(f"needs Y0 < Y1 (got {text!r}); swap or widen it")
    return y0, y1


# ------------------------------------------------------------------------- subcommands


def _add_simulate(subparsers: argparse._SubParsersAction[_Parser]) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="deposit one pack and write packing.csv, packing.json, packing.png",
        description=(
            "Deposit disks on a strip until one comes to rest above --height, measure the "
            "porosity of the bulk window and write packing.csv (x,y,r in deposition "
            "order), packing.json (inputs and results) and packing.png into --out."
        ),
    )
    psd = p.add_argument_group("size distribution (not used with --stream)")
    psd.add_argument("--mu", type=positive_float, help="mean radius mu (> 0)")
    psd.add_argument("--sigma", type=nonnegative_float, help="standard deviation (>= 0)")
    psd.add_argument(
        "--law", choices=_LAWS, default=None, help="radius law (default: weighted-normal)"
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
    strip = p.add_argument_group("strip")
    strip.add_argument(
        "--width", type=positive_float, required=True, help="strip width L (>= 4 d_max)"
    )
    strip.add_argument(
        "--height", type=positive_float, required=True, help="target pack height (> 0)"
    )
    strip.add_argument(
        "--boundary",
        choices=_BOUNDARIES,
        default="periodic",
        help="side boundary (default: periodic)",
    )
    run = p.add_argument_group("run")
    run.add_argument(
        "--window",
        type=window_type,
        metavar="Y0,Y1",
        help="measurement window (default: the bulk, 2 d_max up to the lowest top - d_max)",
    )
    run.add_argument(
        "--max-disks", type=positive_int, metavar="N", help="stop after N disks at most"
    )
    run.add_argument(
        "--stream",
        type=Path,
        metavar="FILE",
        help="deposit the disks of a CSV (header x,r or x,r,tie) instead of a generated "
        "stream; deposition also ends when the file runs out",
    )
    out = p.add_argument_group("output")
    out.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    out.add_argument("--force", action="store_true", help="write into a non-empty --out folder")
    out.add_argument("--no-plot", action="store_true", help="do not write packing.png")
    add_common_options(p)
    p.set_defaults(func=cmd_simulate)


def _check_simulate_args(args: argparse.Namespace) -> None:
    """Cross-option checks of ``simulate`` (each option's own value is checked already)."""
    if args.psd_file is not None:
        given = [
            f"--{name.replace('_', '-')}"
            for name in ("mu", "sigma", "law", "stream")
            if getattr(args, name) is not None
        ]
        if given:
            raise InputError(
                f"{', '.join(given)} cannot be used with --psd-file (the sieve table gives "
                "the radii); drop them or drop --psd-file"
            )
    elif args.stream is not None:
        given = [
            f"--{name}"
            for name in ("mu", "sigma", "law", "seed")
            if getattr(args, name) is not None
        ]
        if given:
            raise InputError(
                f"{', '.join(given)} cannot be used with --stream (the stream file gives "
                "the disks); drop them or drop --stream"
            )
    else:
        missing = [f"--{name}" for name in ("mu", "sigma") if getattr(args, name) is None]
        if missing:
            raise InputError(
                f"{' and '.join(missing)} required (or give --stream FILE to deposit a "
                "given sequence)"
            )
    if args.window is not None and args.window[1] > args.height:
        raise InputError(
            f"--window Y1 = {args.window[1]:g} is above --height {args.height:g}; "
            "the pack ends there, choose Y1 <= height"
        )


def _default_window(packing: Packing) -> tuple[float, float]:
    try:
        return packing.default_window()
    except InputError as exc:
        raise InputError(f"{exc} (--window Y0,Y1)") from None


def _check_stream_inside(path: Path, x: np.ndarray, width: float) -> None:
    """Name the file line of the first drop position outside ``[0, width)``."""
    outside = (x < 0) | (x >= width)
    if outside.any():
        row = int(outside.argmax())
        raise InputError(
            f"{path}:{row + 2}: x = {float(x[row])!r} is outside the strip [0, {width:g}); "
            "give drop positions inside it, or a larger --width"
        )


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run ``porepack simulate``: deposit, measure, write the output folder, summarise."""
    _check_simulate_args(args)
    from porepack import io as pio

    stream_record = None
    psd_file_record: dict[str, Any] | None = None
    if args.psd_file is not None:
        from porepack.sieve import read_sieve_csv

        measured = read_sieve_csv(args.psd_file)
        psd_file_record = {
            "path": str(args.psd_file),
            "sha256": hashlib.sha256(args.psd_file.read_bytes()).hexdigest(),
            "summary": measured.summary(),
        }
    if args.stream is not None:
        x, r, tie = pio.read_stream_csv(args.stream)
        _check_stream_inside(args.stream, x, args.width)
        stream_record = {
            "path": str(args.stream),
            "sha256": hashlib.sha256(args.stream.read_bytes()).hexdigest(),
            "rows": int(x.shape[0]),
        }

    with pio.OutputFolder(args.out, force=args.force, managed=_MANAGED) as stage:
        from tqdm import tqdm

        from porepack.deposit import deposit_sequence, simulate_psd
        from porepack.psd import make_psd

        start = time.perf_counter()
        bar = tqdm(desc="deposit", unit=" disks", unit_scale=True, delay=1.0, file=sys.stderr,
                   disable=progress_disabled(args))  # fmt: skip

        def progress(n: int) -> None:
            bar.update(n - bar.n)

        with bar:
            if args.stream is not None:
                packing = deposit_sequence(
                    x, r, tie, width=args.width, height=args.height,
                    boundary=args.boundary, max_disks=args.max_disks, progress=progress,
                )  # fmt: skip
            else:
                psd = (
                    measured
                    if args.psd_file is not None
                    else make_psd(args.law or "weighted-normal", args.mu, args.sigma)
                )
                packing = simulate_psd(
                    psd, width=args.width, height=args.height,
                    seed=0 if args.seed is None else args.seed, boundary=args.boundary,
                    max_disks=args.max_disks, progress=progress,
                )  # fmt: skip
        seconds = time.perf_counter() - start

        window = args.window if args.window is not None else _default_window(packing)
        porosity = packing.porosity(window)

        files = [pio.CSV_NAME, pio.JSON_NAME]
        csv_sha256 = pio.write_packing_csv(stage / pio.CSV_NAME, packing)
        if not args.no_plot:
            from porepack import plot

            plot.plot_packing(packing, stage / "packing.png", window=window, porosity=porosity)
            files.append("packing.png")
        extra = {
            "window_source": "given" if args.window is not None else "default",
            "max_disks": args.max_disks,
            "stream": stream_record,
            "psd_file": psd_file_record,
            "files": files,
            "csv_sha256": csv_sha256,
            "argv": getattr(args, "argv", None),
        }
        meta = pio.packing_metadata(
            packing, window=window, porosity=porosity, seconds=seconds, extra=extra
        )
        pio.write_json(stage / pio.JSON_NAME, meta)

    measured_stats = ""
    if psd_file_record is not None:
        stats = psd_file_record["summary"]
        measured_stats = (
            f"  mean radius {stats['mean_radius']:.4g} {stats['unit']}  "
            f"sigma/mu {stats['sorting']:.4f}"
        )
    text = (
        f"disks {packing.n}  porosity {porosity:.5f}{measured_stats}  window [{window[0]:.4g}, "
        f"{window[1]:.4g}]  stop {packing.stop}  time {seconds:.2f} s  -> {args.out}"
    )
    emit(args, text, {**meta, "out": str(args.out)})
    return EXIT_OK


# ------------------------------------------------------------------------------ parser

#: The subcommands: each adds its parser (with ``func`` set) to the subparsers action.
SUBCOMMANDS: tuple[Callable[[argparse._SubParsersAction[_Parser]], None], ...] = (
    _add_simulate,
    add_sweep,
    add_fit,
    add_plot,
    add_bench,
    add_stress,
    add_validate,
    add_export,
)


def add_common_options(
    parser: argparse.ArgumentParser, *, default: object = argparse.SUPPRESS
) -> None:
    """The options every command takes: --debug, --quiet, --json, --no-progress.

    They are accepted before or after the command name (the subcommand's copies default to
    SUPPRESS so they do not overwrite a value given before it).
    """
    common = parser.add_argument_group("common options")
    common.add_argument(
        "--debug", action="store_true", default=default, help="show the traceback of an error"
    )
    common.add_argument(
        "-q", "--quiet", action="store_true", default=default,
        help="print nothing on success (errors still go to stderr)",
    )  # fmt: skip
    common.add_argument(
        "--json", action="store_true", default=default,
        help="print a machine-readable summary (JSON) on stdout instead of the text",
    )  # fmt: skip
    common.add_argument(
        "--no-progress", action="store_true", default=default,
        help="no progress bar (bars show on a terminal only, after a second)",
    )  # fmt: skip


def emit(args: argparse.Namespace, text: str, data: Any) -> None:
    """Print a command's result: ``data`` as JSON with --json, nothing with --quiet."""
    if getattr(args, "json", False):
        import json

        print(json.dumps(data, indent=2, default=_jsonable, allow_nan=False))
    elif not getattr(args, "quiet", False):
        print(text)


def _jsonable(obj: object) -> object:
    import numpy as np

    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"{type(obj).__name__} is not JSON serialisable")


def progress_disabled(args: argparse.Namespace) -> bool | None:
    """tqdm's ``disable``: True when --quiet, --json or --no-progress, else None (a bar
    on a terminal only)."""
    if any(getattr(args, name, False) for name in ("quiet", "json", "no_progress")):
        return True
    return None


def build_parser() -> argparse.ArgumentParser:
    """The ``porepack`` argument parser with all subcommands."""
    from porepack.io import porepack_version

    parser = _Parser(
        prog=PROG,
        description="Sequential deposition of disks and the porosity of granular packs.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {porepack_version()}")
    add_common_options(parser, default=False)
    subparsers = parser.add_subparsers(
        title="commands", dest="command", metavar="COMMAND", required=True
    )
    for add in SUBCOMMANDS:
        add(subparsers)
    return parser


def _one_line(exc: BaseException) -> str:
    text = str(exc).strip()
    first = text.splitlines()[0] if text else ""
    return first or type(exc).__name__


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``porepack`` command line and return its exit code.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name; ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        0 on success, 2 for bad input (options, values, files), 1 for other failures
        and 130 when interrupted. With ``--debug`` errors are re-raised instead, so the
        traceback shows.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # usage errors, --help, --version
        if exc.code is None:
            return EXIT_OK
        return exc.code if isinstance(exc.code, int) else EXIT_INPUT
    args.argv = argv
    debug = bool(getattr(args, "debug", False))
    try:
        return int(args.func(args))
    except InputError as exc:
        if debug:
            raise
        print(f"{PROG}: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        if debug:
            raise
        print(f"{PROG}: interrupted; nothing was written", file=sys.stderr)
        return 130
    except OSError as exc:
        if debug:
            raise
        where = f": {exc.filename}" if exc.filename else ""
        reason = exc.strerror or _one_line(exc)
        print(
            f"{PROG}: error: {reason}{where}; check the disk and the permissions of the "
            "output folder (rerun with --debug for details)",
            file=sys.stderr,
        )
        return EXIT_ERROR
    except Exception as exc:
        if debug:
            raise
        print(
            f"{PROG}: error: internal error {type(exc).__name__}: {_one_line(exc)}; "
            "rerun with --debug for the traceback and report it",
            file=sys.stderr,
        )
        return EXIT_ERROR
