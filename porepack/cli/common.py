"""What every ``porepack`` command shares: exit codes, option types, common options,
output (`emit`, `warn`), the progress bar (`progress_bar`) and what differs between disks
and spheres on the command line (`GRAINS`, by ``--dim``).

A command module declares its parser with ``add_<name>(subparsers)`` and runs with
``cmd_<name>(args) -> int``; it raises `porepack.errors.InputError` for bad input and
never prints errors or exits itself (`porepack.cli.app.main` does).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from porepack.domain import BOUNDARIES, Box, Strip
from porepack.errors import InputError
from porepack.psd import ALL_LAWS, DEFAULT_LAW, LAWS, PHI_NORMAL

if TYPE_CHECKING:
    import numpy as np
    from tqdm import tqdm

    from porepack.packing import Packing
    from porepack.paths import Paths

__all__ = [
    "BOUNDARIES",
    "EXIT_ERROR",
    "EXIT_INPUT",
    "EXIT_OK",
    "GRAINS",
    "LAWS",
    "LAW_OPTIONS",
    "PROG",
    "Grains",
    "Parser",
    "add_common_options",
    "add_law_options",
    "emit",
    "law_of_options",
    "nonnegative_float",
    "nonnegative_int",
    "positive_float",
    "positive_int",
    "progress_bar",
    "refuse_boundary",
    "warn",
    "window_type",
]

EXIT_OK = 0
#: Exit code of any failure that is not bad input.
EXIT_ERROR = 1
#: Exit code of bad input: options, values, files (argparse's own code for usage errors).
EXIT_INPUT = 2

PROG = "porepack"


class Parser(argparse.ArgumentParser):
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


def _at_least(value: float, text: str, low: float, *, strict: bool, advice: str) -> None:
    """Refuse ``value`` (parsed from ``text``) below ``low`` (or at it, if ``strict``)."""
    if value < low or (strict and value == low):
        bound = f"> {low:g}" if strict else f">= {low:g}"
        raise argparse.ArgumentTypeError(f"must be {bound} (got {text!r}); {advice}")


def positive_float(text: str) -> float:
    """Option type: a finite float > 0."""
    value = _number(text)
    _at_least(value, text, 0, strict=True, advice="give a positive value")
    return value


def nonnegative_float(text: str) -> float:
    """Option type: a finite float >= 0."""
    value = _number(text)
    _at_least(value, text, 0, strict=False, advice="give 0 or more")
    return value


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def nonnegative_int(text: str) -> int:
    """Option type: an integer >= 0."""
    value = _integer(text)
    _at_least(value, text, 0, strict=False, advice="give 0 or more")
    return value


def positive_int(text: str) -> int:
    """Option type: an integer >= 1."""
    value = _integer(text)
    _at_least(value, text, 1, strict=False, advice="give 1 or more")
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


#: The options of a law: its parameters and the truncation (``porepack.psd.make_psd``).
LAW_OPTIONS = ("mu", "sigma", "d50", "sorting", "truncation")


def add_law_options(group: argparse._ArgumentGroup, *, d50_unit: str) -> None:
    """Add --law (every law, phi-normal too), --d50, --sorting and --truncation to
    ``group``; --mu and --sigma are the command's own (their help differs)."""
    group.add_argument(
        "--law", choices=ALL_LAWS, default=None,
        help=f"radius law (default: {DEFAULT_LAW}, or {PHI_NORMAL} with --d50/--sorting)",
    )  # fmt: skip
    group.add_argument(
        "--d50", type=positive_float, help=f"phi-normal: mass-median diameter ({d50_unit})"
    )
    group.add_argument(
        "--sorting", type=nonnegative_float, help="phi-normal: sd of phi of the mass (>= 0)"
    )
    group.add_argument(
        "--truncation", type=positive_float, metavar="T",
        help="lognormal and phi-normal: support +-T sd in log size (default 2, at most 8)",
    )  # fmt: skip


def law_of_options(args: argparse.Namespace) -> tuple[str, tuple[str, str]]:
    """The law of --law (phi-normal when only --d50/--sorting name one) and its two
    parameters, refusing the other law's parameters and naming missing ones."""
    by_phi = args.d50 is not None or args.sorting is not None
    law = args.law or (PHI_NORMAL if by_phi else DEFAULT_LAW)
    needed, other = (("d50", "sorting"), ("mu", "sigma"))[:: 1 if law == PHI_NORMAL else -1]
    wrong = [f"--{name}" for name in other if getattr(args, name) is not None]
    if wrong:
        raise InputError(
            f"--law {law} is given by --{needed[0]} and --{needed[1]}, not "
            f"{' and '.join(wrong)}; drop {' and '.join(wrong)}"
        )
    missing = [f"--{name}" for name in needed if getattr(args, name) is None]
    if missing:
        raise InputError(f"--law {law} needs {' and '.join(missing)}")
    return law, needed  # type: ignore[return-value]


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
        from porepack.io.jsonfiles import dumps

        print(dumps(data))
    elif not getattr(args, "quiet", False):
        print(text)


def warn(text: str) -> None:
    """Print ``porepack: warning: text`` on stderr (a result that needs the user's eye)."""
    print(f"{PROG}: warning: {text}", file=sys.stderr)


def _progress_disabled(args: argparse.Namespace) -> bool | None:
    """tqdm's ``disable``: True when --quiet, --json or --no-progress, else None (a bar
    on a terminal only)."""
    if any(getattr(args, name, False) for name in ("quiet", "json", "no_progress")):
        return True
    return None


def progress_bar(
    args: argparse.Namespace,
    iterable: Iterable[Any] | None = None,
    *,
    desc: str,
    unit: str,
    **options: Any,
) -> tqdm[Any]:
    """The progress bar of a command: on stderr, shown after a second and on a terminal
    only, never with --quiet, --json or --no-progress.

    ``options`` go to `tqdm.tqdm` (``total``, ``unit_scale``, ...).
    """
    from tqdm import tqdm

    return tqdm(
        iterable, desc=desc, unit=unit, delay=1.0, file=sys.stderr,
        disable=_progress_disabled(args), **options,
    )  # fmt: skip


def _read_disk_stream(path: Path) -> tuple[np.ndarray, ...]:
    """The ``x, r, tie`` columns of a stream file of disks."""
    from porepack.io.packfiles import read_stream_csv

    return read_stream_csv(path)


def _read_sphere_stream(path: Path) -> tuple[np.ndarray, ...]:
    """The ``x, y, r, tie`` columns of a stream file of spheres."""
    from porepack.io.packfiles import read_sphere_stream_csv

    return read_sphere_stream_csv(path)


def _deposit_disk_sequence(*columns: np.ndarray, **options: Any) -> Packing:
    from porepack.engines.native.deposition import deposit_sequence

    return deposit_sequence(*columns, **options)


def _deposit_sphere_sequence(*columns: np.ndarray, **options: Any) -> Packing:
    from porepack.engines.native.deposition import deposit_sphere_sequence

    return deposit_sphere_sequence(*columns, **options)


def _trace_disk_sequence(*columns: np.ndarray, **options: Any) -> tuple[Packing, Paths]:
    from porepack.engines.native.deposition import trace_sequence

    return trace_sequence(*columns, **options)


def _trace_sphere_sequence(*columns: np.ndarray, **options: Any) -> tuple[Packing, Paths]:
    from porepack.engines.native.deposition import trace_sphere_sequence

    return trace_sphere_sequence(*columns, **options)


def _plot_disk_pictures(
    packing: Packing,
    folder: Path,
    *,
    window: tuple[float, float] | None,
    porosity: float | None,
) -> list[str]:
    """Write packing.png, the picture of a pack of disks; return its name."""
    from porepack.viz.pack import plot_packing

    plot_packing(packing, folder / "packing.png", window=window, porosity=porosity)
    return ["packing.png"]


def _plot_sphere_pictures(
    packing: Packing,
    folder: Path,
    *,
    window: tuple[float, float] | None,
    porosity: float | None,
) -> list[str]:
    """Write the four pictures of a pack of spheres; return their names."""
    from porepack.viz.spheres import plot_sphere_pictures

    return plot_sphere_pictures(packing, folder, window=window, porosity=porosity)


def _sphere_views(packing: Packing, folder: Path, *, window: tuple[float, float] | None) -> None:
    """Write a vertical section (section.png) and a top view (top.png) of a pack of spheres."""
    from porepack.viz.spheres import plot_section, plot_top_view

    plot_section(packing, folder / "section.png", window=window)
    plot_top_view(packing, folder / "top.png")


def _disk_film(packing: Packing, paths: Any, settings: Any, args: argparse.Namespace) -> Any:
    """The frames of ``porepack animate`` for disks, the pores of the bulk window shaded."""
    from porepack.measure import default_window
    from porepack.viz.film import disk_film

    try:
        window: tuple[float, float] | None = default_window(packing)
    except InputError:
        window = None  # a pack too thin for a bulk window: no pores to shade
    return disk_film(packing, paths, settings, window=window)


def _sphere_film(packing: Packing, paths: Any, settings: Any, args: argparse.Namespace) -> Any:
    """The frames of ``porepack animate`` for spheres (with --turntable, a last turn)."""
    from porepack.viz.film3d import sphere_film

    return sphere_film(packing, paths, settings, turntable=args.turntable)


@dataclass(frozen=True)
class Grains:
    """What the commands do differently for disks and spheres (`GRAINS`, by dimension)."""

    #: The domain class (built from a width and a boundary).
    domain: type[Strip] | type[Box]
    #: The values of --boundary the domain takes.
    boundaries: tuple[str, ...]
    #: Options of a given sequence's deposition beyond width, height and max_grains, read
    #: off the parsed arguments or a pack (both have them as attributes).
    options: tuple[str, ...]
    #: Reads the columns of a stream file (``--stream``).
    read_stream: Callable[[Path], tuple[np.ndarray, ...]]
    #: Deposits a given sequence (its columns; width, height, max_grains, `options`, ...).
    deposit_sequence: Callable[..., Packing]
    #: Deposits a given sequence as `deposit_sequence` and records the paths.
    trace_sequence: Callable[..., tuple[Packing, Paths]]
    #: Writes a pack's pictures into a folder and returns their names.
    pictures: Callable[..., list[str]]
    #: The optional library the pictures need (checked before depositing), if any.
    renderer: str | None
    #: ``(packing, paths, settings, args) -> (size, count, frames)`` of ``porepack animate``.
    film: Callable[..., Any]
    #: The film options of the other grains: (argument name, the message refusing it).
    film_refuses: tuple[tuple[str, str], ...]
    #: ``(packing, folder, *, window)``: the views ``porepack validate`` adds to each pack
    #: of a seed beside the pack files, if any.
    views: Callable[..., None] | None

    def sequence_options(self, source: object) -> dict[str, Any]:
        """The `options` of ``source`` (parsed arguments or a pack) as keywords."""
        return {name: getattr(source, name) for name in self.options}


#: The one table of what differs between ``--dim 2`` (disks) and ``--dim 3`` (spheres).
GRAINS: dict[int, Grains] = {
    2: Grains(
        domain=Strip,
        boundaries=BOUNDARIES,
        options=("boundary",),
        read_stream=_read_disk_stream,
        deposit_sequence=_deposit_disk_sequence,
        trace_sequence=_trace_disk_sequence,
        pictures=_plot_disk_pictures,
        renderer=None,
        film=_disk_film,
        film_refuses=(
            ("turntable", "--turntable applies to packs of spheres; drop it for disks"),
        ),
        views=None,
    ),
    3: Grains(
        domain=Box,
        boundaries=("periodic",),
        options=(),
        read_stream=_read_sphere_stream,
        deposit_sequence=_deposit_sphere_sequence,
        trace_sequence=_trace_sphere_sequence,
        pictures=_plot_sphere_pictures,
        renderer="pyvista",
        film=_sphere_film,
        film_refuses=(("no_pores", "--no-pores applies to packs of disks; drop it for spheres"),),
        views=_sphere_views,
    ),
}


def refuse_boundary(args: argparse.Namespace, reason: str) -> None:
    """Refuse a ``--boundary`` the domain of ``--dim`` does not take (``reason`` says why)."""
    if args.boundary not in GRAINS[args.dim].boundaries:
        raise InputError(
            f"--boundary {args.boundary} cannot be used with --dim {args.dim} ({reason}); "
            "drop --boundary"
        )
