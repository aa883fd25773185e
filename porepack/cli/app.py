"""The ``porepack`` command line: the parser and the dispatcher.

Each subcommand lives in its own module of `porepack.cli`: ``add_<name>(subparsers)``
declares its options and ``cmd_<name>(args) -> int`` runs it. `main` parses, dispatches
and turns errors into a one-line ``porepack: error: <message>`` on stderr: exit code 2 for
bad input (including bad options), 1 for anything else, no traceback unless ``--debug``
is given.

To add a subcommand, write its module (``add_<name>`` calls
``set_defaults(func=cmd_<name>)``) and append ``add_<name>`` to `SUBCOMMANDS`. A command
raises `InputError` for bad input; it never prints errors or calls ``sys.exit`` itself.
matplotlib is imported only when a plot is drawn.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from porepack.cli.analyze import add_analyze
from porepack.cli.animate import add_animate
from porepack.cli.common import (
    EXIT_ERROR,
    EXIT_INPUT,
    EXIT_OK,
    PROG,
    Parser,
    add_common_options,
)
from porepack.cli.export import add_export
from porepack.cli.fit import add_fit
from porepack.cli.plot import add_plot
from porepack.cli.psd import add_psd
from porepack.cli.simulate import add_simulate
from porepack.cli.stress import add_stress
from porepack.cli.sweep import add_sweep
from porepack.cli.validate import add_validate
from porepack.errors import InputError

__all__ = ["SUBCOMMANDS", "build_parser", "main"]


# ------------------------------------------------------------------------------ parser

#: The subcommands: each adds its parser (with ``func`` set) to the subparsers action.
SUBCOMMANDS: tuple[Callable[[argparse._SubParsersAction[Parser]], None], ...] = (
    add_simulate,
    add_sweep,
    add_fit,
    add_plot,
    add_stress,
    add_validate,
    add_export,
    add_animate,
    add_analyze,
    add_psd,
)


def build_parser() -> argparse.ArgumentParser:
    """The ``porepack`` argument parser with all subcommands."""
    from porepack.io.record import porepack_version

    parser = Parser(
        prog=PROG,
        description="Sequential deposition of grains (disks or spheres) and the porosity of "
        "granular packs.",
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
