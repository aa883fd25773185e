"""``porepack fit``: the quadratic of porosity on sigma/mu over a sweep, against the note.

Prints `fit_table` and writes ``DIR/fit.json``. Bad input raises `InputError` (exit code 2
from the CLI).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import porepack.cli.common as common
from porepack.cli.sweep import FIT_JSON, results_dim

__all__ = ["add_fit", "cmd_fit", "fit_table"]


def add_fit(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack fit``."""

    p = subparsers.add_parser(
        "fit",
        help="fit porosity = a s^2 + b s + c on s = sigma/mu and compare with the note",
        description=(
            "Least-squares quadratic of porosity on s = sigma/mu over a sweep's scenes, "
            "with standard errors, 95%% intervals and R^2; with repeats, also the fit on "
            "replicate means. Compares with the method note's a, b, c and writes "
            "DIR/fit.json."
        ),
    )
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep folder (or a results.csv)")
    p.add_argument(
        "--boundary",
        choices=("periodic", "walls"),
        default="periodic",
        help="which scenes to fit (default periodic)",
    )
    p.add_argument(
        "--s-min",
        type=common.nonnegative_float,
        default=0.0,
        help="fit only scenes with sigma/mu >= this (e.g. 0.01 leaves out equal disks)",
    )
    p.add_argument(
        "--out", type=Path, metavar="FILE", help="where to write the fit (default DIR/fit.json)"
    )
    common.add_common_options(p)
    p.set_defaults(func=cmd_fit)


def cmd_fit(args: argparse.Namespace) -> int:
    """Run ``porepack fit``."""
    from porepack.io.jsonfiles import write_json
    from porepack.study.fit import fit_study
    from porepack.study.store import read_results

    config, rows = read_results(args.dir)
    result = fit_study(rows, args.boundary, s_min=args.s_min, dim=results_dim(config, rows))
    target = args.out or (args.dir if args.dir.is_dir() else args.dir.parent) / FIT_JSON
    write_json(target, result)

    common.emit(args, f"{fit_table(result)}\n-> {target}", result)
    return 0


def _mu_and_replicate_lines(result: dict[str, Any]) -> list[str]:
    """The fit table's lines on the residuals against mu and the fit on replicate means."""
    lines: list[str] = []
    dep = result["mu_dependence"]
    if dep.get("slope") is not None:
        lines.append(
            f"residuals against mu: slope {dep['slope']:.2e} per unit mu "
            f"(p = {dep['p_value']:.2f}), {dep['change_over_mu_range']:+.5f} over the mu range"
        )
    rep = result.get("replicate_means")
    if rep:
        f2 = rep["fit"]
        lines.append(
            f"on replicate means ({rep['repeats_min']}-{rep['repeats_max']} repeats, spread "
            f"{rep['spread_mean_std']:.5f}): a = {f2['a']:.5f} +- {f2['se']['a']:.5f}, "
            f"b = {f2['b']:.5f} +- {f2['se']['b']:.5f}, c = {f2['c']:.5f} +- {f2['se']['c']:.5f}"
        )
    return lines


def fit_table(result: dict[str, Any]) -> str:
    """The text ``porepack fit`` prints for a fit result (`porepack.study.fit.fit_study`)."""
    return _FIT_TABLES[result.get("dim", 2)](result)


def _disk_fit_table(result: dict[str, Any]) -> str:
    """The text of ``porepack fit`` for a study of disks: the fit against the note's."""
    fit = result["fit"]
    cmp_ = result["comparison"]
    note = cmp_["note"]
    lines = [
        f"{result['scenes']} scenes ({result['combinations']} combinations, "
        f"{result['boundary']}), R^2 = {fit['r2']:.4f}, residual std {fit['residual_std']:.5f}",
        "",
        f"{'coef':<5} {'fit':>10} {'std err':>9} {'95% interval':>23} {'note':>9} "
        f"{'(note-fit)/se':>14}",
    ]
    for name in ("a", "b", "c"):
        lo, hi = fit["ci95"][name]
        lines.append(
            f"{name:<5} {fit[name]:>10.5f} {fit['se'][name]:>9.5f} "
            f"[{lo:>9.5f}, {hi:>9.5f}] {note[name]:>9.5f} "
            f"{cmp_['note_minus_fit_in_se'][name]:>14.2f}"
        )
    lines += [
        "",
        f"largest |fit - note| over s in [0, 0.35]: {cmp_['max_abs_difference']:.5f} at "
        f"s = {cmp_['at_s']:.3f}; the note's curve lies inside the 95% band over "
        f"{100 * cmp_['fraction_inside_band']:.0f}% of the range",
    ]
    lines += _mu_and_replicate_lines(result)
    single = result.get("single_pack_studies", {})
    if "std" in single:
        sd = single["std"]
        lines.append(
            f"{single['studies']} one-pack-per-combination studies (one per repeat): std of "
            f"a {sd['a']:.4f}, b {sd['b']:.4f}, c {sd['c']:.5f}"
        )
    return "\n".join(lines)


def _sphere_fit_table(result: dict[str, Any]) -> str:
    """The text of ``porepack fit`` for a study of spheres: the fits in porosity and in
    packing fraction with intervals, equal spheres against the literature, the dip."""
    fit = result["fit"]
    sph = result["spheres"]
    frac = sph["fraction_fit"]
    lines = [
        f"{result['scenes']} scenes ({result['combinations']} combinations, spheres, "
        f"{result['boundary']}), R^2 = {fit['r2']:.4f}, residual std {fit['residual_std']:.5f}",
        "",
        f"{'coef':<5} {'porosity':>10} {'95% interval':>23} {'fraction':>10} "
        f"{'95% interval':>23} {'std err':>9}",
    ]
    for name in ("a", "b", "c"):
        lo, hi = fit["ci95"][name]
        flo, fhi = frac["ci95"][name]
        lines.append(
            f"{name:<5} {fit[name]:>10.5f} [{lo:>9.5f}, {hi:>9.5f}] {frac[name]:>10.5f} "
            f"[{flo:>9.5f}, {fhi:>9.5f}] {fit['se'][name]:>9.5f}"
        )
    lines.append("")
    ref = sph["literature_equal_spheres"]
    eq = sph.get("equal_spheres")
    if eq:
        spread = (
            f" +- {eq['fraction_std']:.4f} (std of {eq['packs']} packs)"
            if eq["fraction_std"] is not None
            else f" ({eq['packs']} pack)"
        )
        lines.append(
            f"equal spheres: packing fraction {eq['fraction_mean']:.4f}{spread}; literature "
            f"{ref['fraction']:.3f} +- {ref['uncertainty']:.3f} (difference "
            f"{eq['minus_literature']:+.4f})"
        )
    cdip = sph.get("class_dip")
    if cdip:
        sig = f" ({cdip['in_se']:+.1f} standard errors)" if cdip["in_se"] is not None else ""
        lines.append(
            f"class means of the packing fraction: the lowest with s > 0 (s = {cdip['s']:.2f}) "
            f"minus equal spheres: {cdip['minus_s0']:+.5f}{sig}"
        )
    dip = sph["dip"]
    lines.append(
        f"fitted packing fraction: lowest {dip['fraction_at_minimum']:.4f} at s = "
        f"{dip['s_at_minimum']:.3f} ({dip['depth_below_s0']:.4f} below the fit at s = 0), then a "
        f"rise of "
        f"{dip['rise_to_s_max']:.4f} to s = {dip['s_max']:.3f}"
    )
    lines += _mu_and_replicate_lines(result)
    return "\n".join(lines)


#: The fit table of a study in each dimension.
_FIT_TABLES = {2: _disk_fit_table, 3: _sphere_fit_table}
