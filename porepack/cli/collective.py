"""Collective settling in ``porepack validate``: ``--settle``, ``--freeze-depth``, ``--hold-time``.

With ``--settle collective`` the engine keeps settled grains dynamic down to the freeze
depth (``docs/collective-design.md``). Each seed then has three packs: the rule, a frozen
replay of the same stream (the same engine parameters with ``settle="frozen"``) and the
collective replay. `replay_seed` builds and compares them in one window, `write_seed`
writes the frozen pack and the displacements, `settling_record` and `format_lines` give
the ``settling`` part of ``comparison.json`` and of the printed summary.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from porepack.errors import InputError

if TYPE_CHECKING:
    import numpy as np

    from porepack.engines.base import Engine, EngineRun
    from porepack.stream import ParticleStream
    from porepack.study.compare import SeedComparison
    from porepack.study.settling import SettlingAggregate, SettlingComparison

__all__ = [
    "SETTLE_CHOICES",
    "SeedSettling",
    "add_settle_options",
    "engine_params",
    "format_lines",
    "is_collective",
    "replay_seed",
    "settling_record",
    "write_seed",
]

#: The values of ``--settle`` (the engines' ``settle`` field).
SETTLE_CHOICES = ("frozen", "collective")


def add_settle_options(group: Any, number: Any) -> None:
    """Declare ``--settle``, ``--freeze-depth`` and ``--hold-time`` (``number`` converts
    the depth and the time)."""
    group.add_argument(
        "--settle",
        choices=SETTLE_CHOICES,
        default=None,
        help="frozen (default): settled grains are static; collective: they stay dynamic "
        "down to --freeze-depth, and each seed also gets a frozen replay",
    )
    group.add_argument(
        "--freeze-depth",
        type=number,
        default=None,
        metavar="D",
        help="with --settle collective: freeze grains D largest diameters below the "
        "surface (> 0, or inf; default 1)",
    )
    group.add_argument(
        "--hold-time",
        type=number,
        default=None,
        metavar="T",
        help="with --settle collective: after the last drop, hold the pile T time "
        "units with nothing dropped and report how far its grains creep (default 0: no hold)",
    )


def is_collective(args: argparse.Namespace) -> bool:
    """True for ``--settle collective``."""
    return getattr(args, "settle", None) == "collective"


def engine_params(args: argparse.Namespace) -> dict[str, Any]:
    """The engine parameters ``settle``, ``freeze_depth`` and ``hold_time`` that were given."""
    depth = getattr(args, "freeze_depth", None)
    hold = getattr(args, "hold_time", None)
    for value, option in ((depth, "--freeze-depth"), (hold, "--hold-time")):
        if value is not None and not is_collective(args):
            raise InputError(
                f"{option} only applies to collective settling; add --settle collective "
                f"or drop {option}"
            )
    params: dict[str, Any] = {}
    if getattr(args, "settle", None) is not None:
        params["settle"] = args.settle
    if depth is not None:
        params["freeze_depth"] = depth
    if hold is not None:
        params["hold_time"] = hold
    return params


@dataclass(frozen=True)
class SeedSettling:
    """One seed's collective settling: the comparison, the frozen run, the displacements."""

    row: SettlingComparison
    frozen: EngineRun
    displacement: np.ndarray
    bulk: np.ndarray


def replay_seed(
    engine: Engine,
    stream: ParticleStream,
    *,
    height: float,
    area_tol: float,
    window: tuple[float, float] | None,
) -> tuple[SeedComparison, EngineRun, EngineRun, SeedSettling]:
    """The rule, the frozen and the collective replay of one stream, in one window.

    Returns the comparison rule/collective (the row of the usual table), the native and
    the collective run, and the settling record.
    """
    from porepack.engines import NativeEngine
    from porepack.study.compare import compare_runs
    from porepack.study.settling import (
        bulk_displacements,
        compare_settling,
        displacements,
        frozen_twin,
    )

    native = NativeEngine().replay(stream, height=height)
    frozen = frozen_twin(engine).replay(stream, height=height)
    other = engine.replay(stream, height=height)
    settling = compare_settling(
        native, frozen, other, seed=stream.seed, area_tol=area_tol, window=window
    )
    row = compare_runs(native, other, seed=stream.seed, area_tol=area_tol, window=settling.window)
    seed = SeedSettling(
        settling, frozen, displacements(other), bulk_displacements(other, settling.window)
    )
    return row, native, other, seed


def write_seed(folder: Path, seed: SeedSettling, run: EngineRun) -> None:
    """Write the frozen pack (``frozen/``) and the displacements of the collective
    ``run`` (``displacements.csv``) into ``folder``."""
    from porepack.io.comparison import write_displacements, write_pack

    row = seed.row
    write_pack(
        folder / "frozen", seed.frozen, window=row.window, porosity=row.phi_frozen,
        porosity_union=row.phi_frozen,
    )  # fmt: skip
    write_displacements(folder / "displacements.csv", run, seed.displacement)


def settling_record(
    seeds: list[SeedSettling], *, confidence: float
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


def format_lines(agg: SettlingAggregate) -> str:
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
