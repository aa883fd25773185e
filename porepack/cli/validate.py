"""The ``porepack validate`` subcommand: the native rule against a physics engine.

`add_validate` declares the options and `cmd_validate` runs the comparison; the main
``porepack`` parser registers `add_validate` in its ``SUBCOMMANDS``. For each seed the
stream is replayed by the native rule and the engine, the two packs are compared
(`porepack.study.crosscheck`), a table is printed (`format_table`: one row a seed, then the
aggregate) and the folder described in `porepack.io.comparison` is written. With
``--settle collective`` (``--freeze-depth``, ``--hold-time``) each seed also gets a frozen
replay, and the summary and ``comparison.json`` a ``settling`` part. ``--engine lammps``
(the discrete-element engine, disks or spheres) also settles by ``--settle rain`` (grains
released at ``--rate``, treated as collective settling) and holds every finished pack
``--hold-time`` (default 10) to report its creep (the ``hold`` part). The engine and its
options come from `porepack.cli.engine_options`.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import porepack.cli.common as common
from porepack.cli.engine_options import (
    ENGINE_OPTIONS,
    SETTLE_CHOICES,
    add_engine_options,
    engine_from_args,
    frozen_twin_of,
    is_collective,
    require_engine_library,
)
from porepack.errors import InputError

if TYPE_CHECKING:
    import numpy as np

    from porepack.engines.base import Engine, EngineRun
    from porepack.stream import ParticleStream
    from porepack.study.crosscheck import Aggregate, SeedCrossCheck
    from porepack.study.settling import SettlingAggregate, SettlingComparison

__all__ = [
    "ENGINE_OPTIONS",
    "SETTLE_CHOICES",
    "add_validate",
    "cmd_validate",
    "format_table",
    "parse_seeds",
]


_SEED_LIMIT = 10_000


def parse_seeds(text: str) -> list[int]:
    """Seeds from ``"0-9"``, ``"3"`` or ``"0-4,7,9"`` (inclusive ranges, no repeats).

    Examples
    --------
    >>> parse_seeds("0-3,7")
    [0, 1, 2, 3, 7]
    """
    seeds: list[int] = []
    for part in text.split(","):
        part = part.strip()
        lo_text, sep, hi_text = part.partition("-")
        try:
            lo = int(lo_text)
            hi = int(hi_text) if sep else lo
        except ValueError:
            raise InputError(
                f"--seeds: {part!r} is not a seed or a range A-B; write e.g. 0-9 or 1,4,7"
            ) from None
        if lo < 0 or hi < lo:
            raise InputError(f"--seeds: range {part!r} needs 0 <= A <= B")
        seeds.extend(range(lo, hi + 1))
        if len(seeds) > _SEED_LIMIT:
            raise InputError(f"--seeds: more than {_SEED_LIMIT} seeds; give fewer")
    if len(set(seeds)) != len(seeds):
        raise InputError(f"--seeds {text!r} repeats a seed; give each seed once")
    return seeds


_COLUMNS = (
    ("seed", "seed", "{:d}"),
    ("n_native", "disks", "{:d}"),
    ("n_engine", "disks(e)", "{:d}"),
    ("phi_native", "phi exact", "{:.5f}"),
    ("phi_native_union", "phi union", "{:.5f}"),
    ("phi_engine_union", "phi engine", "{:.5f}"),
    ("difference", "diff", "{:+.5f}"),
    ("prefix", "prefix", "{:d}"),
    ("prefix_error_max", "pos.err", "{:.1e}"),
    ("overlap_max", "ovl.max", "{:.1e}"),
    ("overlap_median", "ovl.med", "{:.1e}"),
    ("unsettled", "unsettled", "{:d}"),
    ("seconds_native", "t native", "{:.2f}"),
    ("seconds_engine", "t engine", "{:.2f}"),
)


def format_table(rows: Sequence[SeedCrossCheck], agg: Aggregate, *, grains: str = "disks") -> str:
    """The text table: one row a seed, then the aggregate lines (``grains`` per second)."""
    records = [row.to_dict() for row in rows]
    cells = [[fmt.format(rec[key]) for key, _, fmt in _COLUMNS] for rec in records]
    heads = [head.replace("disks", grains) for _, head, _ in _COLUMNS]
    widths = [max(len(h), *(len(c[k]) for c in cells)) for k, h in enumerate(heads)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(heads, widths, strict=True))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(cell, widths, strict=True)) for cell in cells]
    level = f"{100 * agg.confidence:g}%"
    if agg.ci_low is None or agg.ci_high is None:
        ci = "no interval from one seed"
        verdict = ""
    else:
        ci = f"{level} CI [{agg.ci_low:+.5f}, {agg.ci_high:+.5f}]"
        verdict = (
            "  -> statistically indistinguishable"
            if agg.indistinguishable
            else "  -> the engine differs from the rule"
        )
    engine_rate = agg.disks_engine / agg.seconds_engine if agg.seconds_engine > 0 else math.inf
    native_rate = agg.disks_native / agg.seconds_native if agg.seconds_native > 0 else math.inf
    lines += [
        "",
        f"{agg.n_seeds} seeds: porosity native {agg.phi_native_mean:.5f}, engine "
        f"{agg.phi_engine_mean:.5f}; mean difference {agg.difference_mean:+.5f}, {ci}"
        f"{verdict}",
        f"union vs exact on the native packs: at most {agg.union_bias_max:.1e}; prefix "
        f"min {agg.prefix_min}, median {agg.prefix_median:g}; overlap max "
        f"{agg.overlap_max:.1e}, median {agg.overlap_median:.1e}; unsettled {agg.unsettled}",
        f"{grains} per second: native {native_rate:.0f}, engine {engine_rate:.0f}",
    ]
    return "\n".join(lines)


def _seeds_type(text: str) -> list[int]:
    try:
        return parse_seeds(text)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--seeds: ")) from None


# ------------------------------------------------------------- collective settling
# With --settle collective the engine keeps settled grains dynamic down to the freeze depth
# (docs/collective-design.md). Each seed then has three packs: the rule, a frozen replay of
# the same stream (the same engine parameters with settle="frozen") and the collective
# replay; the settling part of comparison.json and of the summary compares them.


@dataclass(frozen=True)
class _SeedSettling:
    """One seed's collective settling: the comparison, the frozen run, the displacements."""

    row: SettlingComparison
    frozen: EngineRun
    displacement: np.ndarray
    bulk: np.ndarray


def _replay_seed_collective(
    engine: Engine,
    stream: ParticleStream,
    *,
    height: float,
    area_tol: float,
    window: tuple[float, float] | None,
) -> tuple[SeedCrossCheck, EngineRun, EngineRun, _SeedSettling]:
    """The rule, the frozen and the collective replay of one stream, in one window.

    Returns the comparison rule/collective (the row of the usual table), the native and
    the collective run, and the settling record.
    """
    from porepack.engines import NativeEngine
    from porepack.study.crosscheck import crosscheck_runs
    from porepack.study.settling import (
        bulk_displacements,
        compare_settling,
        displacements,
        frozen_twin,
    )

    native = NativeEngine().replay(stream, height=height)
    frozen = frozen_twin_of(engine, frozen_twin).replay(stream, height=height)
    other = engine.replay(stream, height=height)
    settling = compare_settling(
        native, frozen, other, seed=stream.seed, area_tol=area_tol, window=window
    )
    row = crosscheck_runs(
        native, other, seed=stream.seed, area_tol=area_tol, window=settling.window
    )
    seed = _SeedSettling(
        settling, frozen, displacements(other), bulk_displacements(other, settling.window)
    )
    return row, native, other, seed


def _write_settling(folder: Path, seed: _SeedSettling, run: EngineRun) -> None:
    """Write the frozen pack (``frozen/``) and the displacements of the collective
    ``run`` (``displacements.csv``) into ``folder``."""
    from porepack.io.comparison import write_displacements, write_pack

    row = seed.row
    write_pack(
        folder / "frozen", seed.frozen, window=row.window, porosity=row.phi_frozen,
        porosity_union=row.phi_frozen,
    )  # fmt: skip
    write_displacements(folder / "displacements.csv", run, seed.displacement)


def _settling_record(
    seeds: list[_SeedSettling], *, confidence: float
) -> tuple[dict[str, Any], SettlingAggregate]:
    """The ``settling`` part of ``comparison.json`` and its aggregate."""
    from porepack.study.settling import MOVED_LEVELS, aggregate_settling

    agg = aggregate_settling(
        [s.row for s in seeds],
        [s.displacement for s in seeds],
        bulk_arrays=[s.bulk for s in seeds],
        confidence=confidence,
    )
    record = {
        "moved_levels": list(MOVED_LEVELS),
        "aggregate": agg.to_dict(),
        "rows": [s.row.to_dict() for s in seeds],
    }
    return record, agg


def _settling_lines(agg: SettlingAggregate) -> str:
    """The summary lines of collective settling (porosity differences, displacements)."""
    level = f"{100 * agg.confidence:g}%"

    def diff(name: str, label: str) -> str:
        mean, _, lo, hi = getattr(agg, name)
        ci = "" if lo is None else f" {level} CI [{lo:+.5f}, {hi:+.5f}]"
        return f"{label} {mean:+.5f}{ci}"

    def moved(d: Any, what: str) -> str:
        return (
            f"  displacement after first rest (radii, {what}, {d.n} grains): median "
            f"{d.median:.2e}, 90% {d.p90:.2e}, 99% {d.p99:.2e}, max {d.max:.2e}; moved > "
            f"0.01 r: {100 * d.moved_001:.1f}%, > 0.1 r: {100 * d.moved_01:.1f}%"
        )

    lines = [
        f"collective settling: porosity rule {agg.phi_native_mean:.5f}, frozen "
        f"{agg.phi_frozen_mean:.5f}, collective {agg.phi_collective_mean:.5f}",
        f"  {diff('collective_minus_frozen', 'collective - frozen')}; "
        f"{diff('collective_minus_native', 'collective - rule')}",
        moved(agg.displacement, "all"),
    ]
    if agg.displacement_bulk is not None:
        lines.append(moved(agg.displacement_bulk, "first rest in the window"))
    if agg.hold_creep_max is not None:
        lines.append(f"  creep of the pile held at rest (radii): max {agg.hold_creep_max:.2e}")
    return "\n".join(lines)


#: The hold test's acceptance (docs/dem-design.md): creep median and max, in radii.
HOLD_LIMITS = {"median": 1e-3, "max": 0.05}


def _hold_record(runs: list[tuple[int, Mapping[str, Any]]]) -> dict[str, Any] | None:
    """The ``hold`` part of ``comparison.json``: each seed's hold test (``info`` of the
    engine run) and the worst creep over seeds against `HOLD_LIMITS`; None without one."""
    keys = (
        "hold_time", "hold_grains", "hold_creep_median", "hold_creep_max",
        "hold_settle_move_median", "hold_settle_move_max",
    )  # fmt: skip
    rows = [
        {"seed": seed, **{k: info[k] for k in keys if k in info}}
        for seed, info in runs
        if "hold_creep_max" in info
    ]
    if not rows:
        return None
    median = max(row["hold_creep_median"] for row in rows)
    largest = max(row["hold_creep_max"] for row in rows)
    return {
        "limits": HOLD_LIMITS,
        "creep_median_worst": median,
        "creep_max_worst": largest,
        "passed": median < HOLD_LIMITS["median"] and largest < HOLD_LIMITS["max"],
        "rows": rows,
    }


def _hold_lines(hold: dict[str, Any]) -> str:
    """The summary lines of the hold test."""
    rows = hold["rows"]
    verdict = "passed" if hold["passed"] else "FAILED"
    lines = [
        f"hold test ({rows[0]['hold_time']:g} time units, {len(rows)} seeds): creep "
        f"(radii) median {hold['creep_median_worst']:.2e}, max {hold['creep_max_worst']:.2e} "
        f"(worst seed; limits {HOLD_LIMITS['median']:g} and {HOLD_LIMITS['max']:g}): {verdict}"
    ]
    moves = [row["hold_settle_move_max"] for row in rows if "hold_settle_move_max" in row]
    if moves:
        medians = [row["hold_settle_move_median"] for row in rows]
        lines.append(
            f"  the frozen band made dynamic first settled by (radii) median "
            f"{max(medians):.2e}, max {max(moves):.2e}"
        )
    return "\n".join(lines)


def add_validate(subparsers: argparse._SubParsersAction[Any]) -> None:
    """Declare ``porepack validate`` on the main parser's subparsers."""
    p = subparsers.add_parser(
        "validate",
        help="replay streams through a physics engine and compare with the native rule",
        description=(
            "Replay the same particle streams through the native rule and a physics engine, "
            "measure both packs (exact porosity and shapely union area), print a table "
            "(one row a seed, plus the aggregate with a confidence interval) and write "
            "comparison.csv, comparison.json, comparison.png and each seed's two packs "
            "into --out. Needs the validation extra: pip install -e '.[validation]'."
        ),
    )
    p.add_argument(
        "--engine",
        required=True,
        metavar="NAME",
        help="physics engine: pymunk (disks), bullet or mujoco (spheres, with --dim 3), "
        "lammps (the DEM, disks or spheres; needs the dem extra: pip install -e '.[dem]')",
    )
    psd = p.add_argument_group("size distribution and strip (a box with --dim 3)")
    psd.add_argument(
        "--dim",
        type=int,
        choices=(2, 3),
        default=2,
        help="2: disks on a strip (default); 3: spheres in a periodic box of side --width",
    )
    psd.add_argument(
        "--mu", type=common.positive_float, required=True, help="mean radius mu (> 0)"
    )
    psd.add_argument(
        "--sigma", type=common.nonnegative_float, required=True, help="standard deviation (>= 0)"
    )
    psd.add_argument("--law", choices=common.LAWS, default="weighted-normal", help="radius law")
    psd.add_argument(
        "--width", type=common.positive_float, required=True, help="strip width L (box side)"
    )
    psd.add_argument("--height", type=common.positive_float, required=True, help="target height")
    psd.add_argument(
        "--boundary", choices=common.BOUNDARIES, default="periodic", help="side boundary"
    )
    psd.add_argument(
        "--seeds", type=_seeds_type, default=[0], metavar="A-B,...", help="seeds (default 0)"
    )
    add_engine_options(p)
    run = p.add_argument_group("measurement and output")
    run.add_argument(
        "--window",
        type=common.window_type,
        metavar="Y0,Y1",
        help="measurement window (default: the bulk window common to both packs)",
    )
    run.add_argument(
        "--area-tol",
        type=common.positive_float,
        default=None,
        help="polygon area tolerance (1e-4)",
    )
    run.add_argument(
        "--confidence", type=common.positive_float, default=0.95, help="CI level (default 0.95)"
    )
    run.add_argument("--out", type=Path, required=True, metavar="DIR", help="output folder")
    run.add_argument("--force", action="store_true", help="write into a non-empty --out")
    run.add_argument("--no-plot", action="store_true", help="do not draw comparison.png")
    common.add_common_options(p)
    p.set_defaults(func=cmd_validate)


def _check_validate_args(args: argparse.Namespace) -> float:
    """Cross-option checks of ``validate``; returns the polygon area tolerance."""
    from porepack.measure.union import DEFAULT_AREA_TOL, quad_segs_for

    area_tol = DEFAULT_AREA_TOL if args.area_tol is None else args.area_tol
    quad_segs_for(area_tol)
    common.refuse_boundary(args, "a box of spheres is periodic in x and y")
    if not 0.0 < args.confidence < 1.0:
        raise InputError(f"--confidence must lie in (0, 1) (got {args.confidence:g})")
    if args.window is not None and args.window[1] > args.height:
        raise InputError(
            f"--window Y1 = {args.window[1]:g} is above --height {args.height:g}; "
            "the packs end there, choose Y1 <= height"
        )
    require_engine_library(args.engine, args.dim)
    return area_tol


def _replay_seed(
    engine: Engine, stream: ParticleStream, args: argparse.Namespace, area_tol: float
) -> tuple[SeedCrossCheck, EngineRun, EngineRun]:
    """Replay one stream natively and with ``engine`` and compare the two packs."""
    from porepack.engines import NativeEngine
    from porepack.study.crosscheck import crosscheck_runs

    native = NativeEngine().replay(stream, height=args.height)
    other = engine.replay(stream, height=args.height)
    row = crosscheck_runs(native, other, seed=stream.seed, area_tol=area_tol, window=args.window)
    return row, native, other


def _write_seed(
    folder: Path, row: SeedCrossCheck, native: EngineRun, other: EngineRun, *, plot: bool
) -> None:
    """Write the two packs of one seed into ``folder``/native and ``folder``/<engine>.

    Packs of spheres also get a vertical section and a top view each (unless not ``plot``).
    """
    from porepack.io.comparison import write_pack

    write_pack(
        folder / "native", native, window=row.window, porosity=row.phi_native,
        porosity_union=row.phi_native_union,
    )  # fmt: skip
    write_pack(
        folder / other.engine, other, window=row.window, porosity=row.phi_engine_union,
        porosity_union=row.phi_engine_union,
    )  # fmt: skip
    views = common.GRAINS[native.packing.dim].views
    if plot and views is not None:
        for name, run in (("native", native), (other.engine, other)):
            views(run.packing, folder / name, window=row.window)


def _validation_record(
    args: argparse.Namespace,
    engine: Engine,
    rows: list[SeedCrossCheck],
    agg: Aggregate,
    area_tol: float,
) -> dict[str, Any]:
    """The ``comparison.json`` record: inputs, engine parameters, every seed, aggregate."""
    from porepack.io.record import library_versions, porepack_version
    from porepack.measure.union import quad_segs_for
    from porepack.stream import stream_version

    config = getattr(engine, "config", engine)
    return {
        "format": "porepack.validation",
        "porepack_version": porepack_version(),
        **stream_version(),
        "libraries": library_versions(),
        "argv": getattr(args, "argv", None),
        "engine": engine.name,
        "engine_config": config.to_dict() if hasattr(config, "to_dict") else None,
        "law": args.law,
        "mu": args.mu,
        "sigma": args.sigma,
        "dim": args.dim,
        "width": args.width,
        "height": args.height,
        "boundary": args.boundary,
        "seeds": args.seeds,
        "window": args.window,
        "area_tol": area_tol,
        "quad_segs": quad_segs_for(area_tol),
        "aggregate": agg.to_dict(),
        "rows": [row.to_dict() for row in rows],
    }


def cmd_validate(args: argparse.Namespace) -> int:
    """Run ``porepack validate`` (see the module docstring)."""
    from porepack.io.atomic import OutputFolder
    from porepack.io.comparison import write_comparison_csv
    from porepack.io.jsonfiles import write_json
    from porepack.psd import make_psd
    from porepack.stream import ParticleStream
    from porepack.study.crosscheck import aggregate

    engine = engine_from_args(args)
    area_tol = _check_validate_args(args)
    psd = make_psd(args.law, args.mu, args.sigma, weight_exponent=args.dim)
    domain = common.GRAINS[args.dim].domain(args.width, args.boundary)
    domain.check_width(2.0 * psd.rmax)

    rows: list[SeedCrossCheck] = []
    settled: list[_SeedSettling] = []
    holds: list[tuple[int, Mapping[str, Any]]] = []
    first: tuple[EngineRun, EngineRun] | None = None
    with OutputFolder(args.out, force=args.force) as stage:
        with common.progress_bar(
            args, args.seeds, desc=f"validate {engine.name}", unit="seed"
        ) as bar:
            for seed in bar:
                stream = ParticleStream(seed, psd, domain)
                if is_collective(args):
                    row, native, other, extra = _replay_seed_collective(
                        engine, stream, height=args.height, area_tol=area_tol,
                        window=args.window,
                    )  # fmt: skip
                    _write_settling(stage / f"seed-{seed}", extra, other)
                    settled.append(extra)
                else:
                    row, native, other = _replay_seed(engine, stream, args, area_tol)
                _write_seed(stage / f"seed-{seed}", row, native, other, plot=not args.no_plot)
                rows.append(row)
                holds.append((seed, other.info))
                first = first or (native, other)
                bar.set_postfix(diff=f"{row.difference:+.4f}", prefix=row.prefix)
        agg = aggregate(rows, confidence=args.confidence)
        write_comparison_csv(stage / "comparison.csv", [row.to_dict() for row in rows])
        record = _validation_record(args, engine, rows, agg, area_tol)
        text = format_table(rows, agg, grains=domain.grains)
        if settled:
            record["settling"], settling_agg = _settling_record(
                settled, confidence=args.confidence
            )
            write_comparison_csv(stage / "settling.csv", record["settling"]["rows"])
            text += "\n" + _settling_lines(settling_agg)
        hold = _hold_record(holds)
        if hold is not None:
            record["hold"] = hold
            text += "\n" + _hold_lines(hold)
        if not args.no_plot and first is not None:
            from porepack.viz.crosscheck import plot_crosscheck

            plot_crosscheck(stage / "comparison.png", first[0], first[1], rows)
        write_json(stage / "comparison.json", record)
    text = f"{text}\n-> {args.out}"
    common.emit(args, text, {**record, "out": str(args.out)})
    return common.EXIT_OK
