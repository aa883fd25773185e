"""``porepack psd describe``: a size distribution in a sedimentologist's terms."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from porepack.cli.common import (
    EXIT_OK,
    LAW_OPTIONS,
    Parser,
    add_common_options,
    add_law_options,
    emit,
    law_of_options,
    nonnegative_float,
    positive_float,
)
from porepack.errors import InputError
from porepack.psd.sedimentology import LENGTH_IN_MM, PHI_PERCENTILES, diameter_of_phi

if TYPE_CHECKING:
    from porepack.psd import PSD

__all__ = ["add_psd", "cmd_psd_describe"]


def add_psd(subparsers: argparse._SubParsersAction[Parser]) -> None:
    p = subparsers.add_parser(
        "psd",
        help="describe a size distribution (phi, Folk & Ward, Trask, d10, Cu)",
        description="Size distributions in sedimentology's terms.",
    )
    add_common_options(p)
    actions = p.add_subparsers(title="actions", dest="psd_action", metavar="ACTION")
    actions.required = True
    d = actions.add_parser(
        "describe",
        help="print the phi percentiles, Folk & Ward's statistics, Trask's So, d10 and Cu",
        description=(
            "Describe a sieve table FILE or a law (--law with --mu/--sigma, or --law "
            "phi-normal with --d50/--sorting): the phi percentiles (P %% of the mass "
            "coarser; phi = -log2 d/mm), Folk & Ward's (1957) graphic mean, sorting, "
            "skewness and kurtosis with their classes, Trask's sorting So = sqrt(d75/d25), "
            "d10, d50, d60 and Cu = d60/d10. The mass of a grain is r^2 (--dim 2, disks) or "
            "r^3 (--dim 3, spheres) times the number law a pack samples."
        ),
    )
    d.add_argument(
        "file", nargs="?", type=Path, metavar="FILE",
        help="a sieve table (CSV, header opening_<unit>,retained_g or percent_passing)",
    )  # fmt: skip
    law = d.add_argument_group("law (instead of FILE)")
    add_law_options(law, d50_unit="in --unit")
    law.add_argument("--mu", type=positive_float, help="mean radius of the sieve law (> 0)")
    law.add_argument("--sigma", type=nonnegative_float, help="its standard deviation (>= 0)")
    law.add_argument(
        "--unit", choices=tuple(LENGTH_IN_MM), default=None,
        help="length unit of the law's sizes (default: mm; a sieve table names its own)",
    )  # fmt: skip
    d.add_argument(
        "--dim", type=int, choices=(2, 3), default=2,
        help="2: disks, mass ~ r^2 (default); 3: spheres, mass ~ r^3",
    )  # fmt: skip
    add_common_options(d)
    d.set_defaults(func=cmd_psd_describe)


def _law_of(args: argparse.Namespace) -> tuple[PSD, str, str]:
    """The PSD of the options, its unit and a one-line description of it."""
    from porepack.psd import make_psd

    given = [f"--{name}" for name in LAW_OPTIONS if getattr(args, name) is not None]
    if args.file is not None:
        if args.law is not None or given or args.unit is not None:
            extra = ", ".join(([f"--law {args.law}"] if args.law else []) + given) or "--unit"
            raise InputError(
                f"{extra} cannot be used with a sieve table FILE (the table gives the sizes "
                "and names its unit in its header); drop them or drop FILE"
            )
        from porepack.io.sieve import read_sieve_csv

        table = read_sieve_csv(args.file, weight_exponent=args.dim)
        classes = sum(1 for m in table.retained if m > 0.0)
        return table, table.unit, f"sieve table {args.file}, {classes} non-empty classes"
    if args.law is None and not given:
        raise InputError(
            "give a sieve table FILE, or a law: --mu and --sigma (with --law), or "
            "--law phi-normal --d50 D --sorting S"
        )
    law, needed = law_of_options(args)
    values = {name: getattr(args, name) for name in LAW_OPTIONS}
    psd = make_psd(law, weight_exponent=args.dim, **values)
    unit = args.unit or "mm"
    shown = ", ".join(f"{name} {values[name]:g}" for name in needed)
    if args.truncation is not None:
        shown += f", truncation {args.truncation:g}"
    return psd, unit, f"{law}, {shown} ({unit})"


def _fixed(value: float) -> str:
    """``value`` with three decimals, never ``-0.000``."""
    return f"{round(value, 3) + 0.0:.3f}"


def _table(stats: dict[str, Any], what: str) -> str:
    """The statistics as the text table ``psd describe`` prints."""
    unit = stats["unit"]
    grains = "spheres, mass ~ r^3" if stats["dim"] == 3 else "disks, mass ~ r^2"
    lines = [
        f"{what}; {grains}",
        f"sizes {stats['d_min']:.4g} to {stats['d_max']:.4g} {unit} (diameters)",
        "",
        f"  P (% of mass coarser)   phi_P   d ({unit})",
    ]
    for p in PHI_PERCENTILES:
        phi = stats[f"phi{p}"]
        lines.append(f"  {p:>21}  {_fixed(phi):>7}   {diameter_of_phi(phi, unit):.4g}")

    def cls(name: str) -> str:
        return "" if stats[name] is None else stats[name]

    kurtosis = "n/a" if stats["kurtosis"] is None else _fixed(stats["kurtosis"])
    rows = [
        ("  graphic mean M_z", _fixed(stats["mean"]), "phi",
         f"{stats['mean_diameter']:.4g} {unit}, {stats['grade']}"),
        ("  sorting sigma_I", _fixed(stats["sorting"]), "phi", stats["sorting_class"]),
        ("  skewness Sk_I", _fixed(stats["skewness"]), "", stats["skewness_class"]),
        ("  kurtosis K_G", kurtosis, "", cls("kurtosis_class")),
        ("Trask sorting So", f"{stats['trask_so']:.3f}", "", "sqrt(d75 / d25)"),
        ("uniformity Cu", f"{stats['cu']:.3f}", "", "d60 / d10"),
    ]  # fmt: skip
    lines += ["", "Folk & Ward (1957)"]
    lines += [f"{label:<22}{value:>7} {sym:<3}  {note}" for label, value, sym, note in rows]
    lines.append(
        f"{'d10, d50, d60':<22}{stats['d10']:.4g}, {stats['d50']:.4g}, {stats['d60']:.4g} "
        f"{unit} (that % of the mass finer)"
    )
    return "\n".join(line.rstrip() for line in lines)


def cmd_psd_describe(args: argparse.Namespace) -> int:
    """Run ``porepack psd describe``: print the statistics (or their JSON)."""
    from porepack.psd.sedimentology import describe

    psd, unit, what = _law_of(args)
    stats = describe(psd, args.dim, unit=unit)
    emit(args, _table(stats, what), {"psd": psd.to_dict(), **stats})
    return EXIT_OK
