"""What every ``porepack`` command shares: exit codes, option types, common options,
output (`emit`) and the progress bar (`progress_bar`).

A command module declares its parser with ``add_<name>(subparsers)`` and runs with
``cmd_<name>(args) -> int``; it raises `porepack.errors.InputError` for bad input and
never prints errors or exits itself (`porepack.cli.app.main` does).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any, NoReturn

from porepack.domain import BOUNDARIES
from porepack.psd import LAWS

if TYPE_CHECKING:
    from tqdm import tqdm

__all__ = [
    "BOUNDARIES",
    "EXIT_ERROR",
    "EXIT_INPUT",
    "EXIT_OK",
    "LAWS",
    "PROG",
    "Parser",
    "add_common_options",
    "emit",
    "nonnegative_float",
    "nonnegative_int",
    "positive_float",
    "positive_int",
    "progress_bar",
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
