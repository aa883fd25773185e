"""``porepack stress``: run a randomized stress campaign of the native engine and print it.

``--dim 3`` runs the sphere families (`porepack.study.stress_scenarios.FAMILIES_3D`); the
summary then counts spheres.

The campaign itself is `porepack.study.stress`; this module parses the options, prints the
summary (and optionally writes it as JSON, atomically) and sets the exit code: 0 when no
stream failed, 1 otherwise. Bad options are `InputError` (exit code 2 from the CLI).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import porepack.cli.common as common
from porepack.errors import InputError

__all__ = ["add_stress", "cmd_stress", "format_report"]

#: Failures printed in full (all of them go to the JSON record).
_SHOWN_FAILURES = 20


def add_stress(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack stress``."""

    p = subparsers.add_parser(
        "stress",
        help="deposit many randomized hard streams and check every invariant",
        description=(
            "Deposit --streams streams of up to --disks disks each, drawn from hard families "
            "(PSDs up to the positivity limit, size ratios up to 100, lengths scaled by "
            "1e-6 to 1e6, degenerate drop positions, strips at the minimum width, periodic "
            "and walls), check every pack (overlaps, supports, x in [0, L), finite numbers, "
            "the stop rule, events per disk) and print the worst values and every failure. "
            "Stream i depends only on --seed and i: rerun one with --start i --streams 1. "
            "--dim 3 runs spheres in periodic boxes instead (PSDs weighted 1/r^3, lognormal, "
            "size ratios up to 100, stacks on one (x, y), the seams and the corner, perfect "
            "square and hexagonal floor layers with drops exactly on top, on an edge or over "
            "a pocket, drops exactly above a settled pack's features, scales 1e-6 to 1e6); "
            "--disks then counts spheres. "
            "Exit code 0 when no stream failed, 1 otherwise."
        ),
    )
    p.add_argument(
        "--streams", type=common.positive_int, default=10_000, help="streams (default 10000)"
    )
    p.add_argument(
        "--disks", type=common.positive_int, default=2000, help="disks per stream (default 2000)"
    )
    p.add_argument(
        "--seed", type=common.nonnegative_int, default=0, help="campaign seed (default 0)"
    )
    p.add_argument(
        "--start", type=common.nonnegative_int, default=0, help="index of the first stream"
    )
    p.add_argument(
        "--dim",
        type=int,
        choices=(2, 3),
        default=2,
        help="2: disks on strips (default); 3: spheres in boxes",
    )
    p.add_argument(
        "--tol",
        type=common.positive_float,
        default=1e-9,
        help="relative overlap and support tolerance (default 1e-9)",
    )
    p.add_argument(
        "--report", type=Path, metavar="FILE", help="also write the report as JSON to FILE"
    )
    common.add_common_options(p)
    p.set_defaults(func=cmd_stress)


def _check_report_target(path: Path) -> None:
    """Refuse a --report target that cannot be written, before the campaign runs."""
    if path.is_dir():
        raise InputError(f"--report {path} is a folder; give a file name")
    parent = path.absolute().parent
    if not parent.is_dir():
        raise InputError(f"--report {path}: the folder {parent} does not exist; create it first")


def format_report(report: object) -> str:
    """The printed summary of a `porepack.study.stress.StressReport`."""
    from porepack.study.stress import StressReport

    assert isinstance(report, StressReport)
    c = report.config
    wo = report.worst_overlap_stream
    ws = report.worst_support_stream
    grains, grain = c.grains, c.grain
    lines = [
        f"streams         {report.streams}  (seed {c.seed}, streams {c.start} to "
        f"{c.start + c.streams - 1}, up to {c.disks} {grains} each)",
        f"{grains:<16}{report.disks}",
        f"worst overlap   {report.worst_overlap:.3e} of the smaller radius"
        + (f"  (stream {wo})" if wo >= 0 else ""),
        f"worst support   {report.worst_support:.3e} of the smaller radius"
        + (f"  (stream {ws})" if ws >= 0 else ""),
        f"events per {grain} mean {report.events_mean:.3f}  max {report.events_max}",
        f"failures        {len(report.failures)}",
        f"time            {report.seconds:.1f} s",
        "per family      "
        + ", ".join(f"{k} {n}/{d}" for k, (n, d) in report.per_family.items())
        + f"  (streams/{grains})",
    ]
    dim = " --dim 3" if c.dim == 3 else ""
    if report.failures:
        failed: dict[str, int] = {}
        for f in report.failures:
            failed[f.family] = failed.get(f.family, 0) + 1
        lines.append(
            "failed by family "
            + ", ".join(f"{k} {v}" for k, v in sorted(failed.items(), key=lambda kv: -kv[1]))
        )
        lines.append(
            f"sound streams   {report.streams - len(report.failures)} with "
            f"{report.sound_disks} {grains}: worst overlap {report.sound_worst_overlap:.3e}, "
            f"worst support {report.sound_worst_support:.3e}"
        )
    for f in report.failures[:_SHOWN_FAILURES]:
        lines.append(
            f"FAILED {f.description}: {f.message} "
            f"[rerun: porepack stress{dim} --seed {c.seed} --start {f.index} --streams 1 "
            f"--disks {c.disks}]"
        )
    if len(report.failures) > _SHOWN_FAILURES:
        lines.append(f"... and {len(report.failures) - _SHOWN_FAILURES} more failures")
    return "\n".join(lines)


def cmd_stress(args: argparse.Namespace) -> int:
    """Run ``porepack stress``."""
    from porepack.study.stress import StressConfig, run_campaign

    config = StressConfig(
        streams=args.streams,
        disks=args.disks,
        seed=args.seed,
        start=args.start,
        tol=args.tol,
        dim=args.dim,
    )
    if args.report is not None:
        _check_report_target(args.report)
    from porepack.io.jsonfiles import write_json
    from porepack.io.record import porepack_version

    with common.progress_bar(args, desc="stress", unit="stream", total=config.streams) as bar:

        def progress(done: int, total: int) -> None:
            bar.update(done - bar.n)

        report = run_campaign(config, progress=progress)
    record = report.to_dict()
    record["porepack_version"] = porepack_version()
    record["argv"] = getattr(args, "argv", None)
    if args.report is not None:
        write_json(args.report, record)
    common.emit(args, format_report(report), record)
    return 0 if not report.failures else 1
