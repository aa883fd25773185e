"""The study commands of the ``porepack`` command line: ``sweep``, ``fit`` and ``plot``.

Each command has an ``add_<name>(subparsers)`` that declares its options and a
``cmd_<name>(args)`` that runs it; `porepack.cli.app` registers them. Bad input raises
`InputError` (exit code 2 from the CLI).
"""

from __future__ import annotations

import argparse
import atexit
import gc
import time
import tomllib
from pathlib import Path
from typing import Any

import porepack.cli.common as common
from porepack.errors import InputError

__all__ = ["add_fit", "add_plot", "add_sweep", "cmd_fit", "cmd_plot", "cmd_sweep"]

SWEEP_JSON = "sweep.json"
RESULTS_CSV = "results.csv"
FIT_JSON = "fit.json"
FIGURES = "figures"
#: What a sweep folder may hold besides its store (anything else: not a sweep folder).
_SWEEP_FILES = {"results.sqlite", "results.sqlite-wal", "results.sqlite-shm", RESULTS_CSV,
                SWEEP_JSON, FIT_JSON, FIGURES, "README.md"}  # fmt: skip


# -------------------------------------------------------------------------------- sweep


def add_sweep(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack sweep``."""

    p = subparsers.add_parser(
        "sweep",
        help="deposit a grid of (mu, sigma) combinations into a resumable results store",
        description=(
            "Deposit one pack per scene of a grid of (mu, sigma) combinations, repeats and "
            "boundaries, in parallel, committing each result at once to DIR/results.sqlite. "
            "Rerunning the same command resumes: only missing scenes are computed. Writes "
            "DIR/results.csv and DIR/sweep.json at the end. Options override --grid, which "
            "overrides --preset."
        ),
    )
    grid = p.add_argument_group("grid")
    grid.add_argument(
        "--preset",
        choices=("paper",),
        help="the method note's 235 combinations (with --dim 3 in a periodic box of side 8 "
        "and height 24 mean diameters)",
    )
    grid.add_argument(
        "--dim",
        type=int,
        choices=(2, 3),
        help="2: disks on a strip (default); 3: spheres in a periodic square box of side "
        "--width (PSD weighted by 1/r^3)",
    )
    grid.add_argument("--grid", type=Path, metavar="FILE", help="a TOML file with the sweep")
    grid.add_argument(
        "--mu", metavar="SPEC", help="mean radii: 'a,b,c' or 'start:stop:step' (inclusive)"
    )
    grid.add_argument(
        "--sigma",
        metavar="SPEC",
        help="standard deviations, as --mu, or 'paper' for 0..floor(mu/2)-floor(mu/10)-2",
    )
    grid.add_argument("--repeats", type=common.positive_int, help="streams per combination")
    grid.add_argument("--seed", type=common.nonnegative_int, help="base seed (default 0)")
    grid.add_argument("--law", choices=common.LAWS, help="radius law (default weighted-normal)")
    dom = p.add_argument_group("domain (fixed, or scaled with mu)")
    dom.add_argument("--width", type=common.positive_float, help="strip width of every scene")
    dom.add_argument("--height", type=common.positive_float, help="target height of every scene")
    dom.add_argument("--width-per-mu", type=common.positive_float, help="width = this * mu")
    dom.add_argument("--height-per-mu", type=common.positive_float, help="height = this * mu")
    dom.add_argument(
        "--boundary",
        choices=("periodic", "walls", "both"),
        help="side boundary (default periodic)",
    )
    run = p.add_argument_group("run")
    run.add_argument(
        "--executor",
        choices=("local", "serial", "dask"),
        default="local",
        help="local worker processes (default), this process only, or a Dask cluster",
    )
    run.add_argument(
        "--workers", type=common.positive_int, help="local worker processes (default: all cores)"
    )
    run.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler address")
    run.add_argument("--out", type=Path, required=True, metavar="DIR", help="sweep folder")
    common.add_common_options(p)
    p.set_defaults(func=cmd_sweep)


def _sweep_mapping(args: argparse.Namespace) -> dict[str, Any]:
    data: dict[str, Any] = {}
    if args.preset:
        data["preset"] = args.preset
    if args.grid is not None:
        try:
            with args.grid.open("rb") as f:
                data.update(tomllib.load(f))
        except FileNotFoundError:
            raise InputError(f"no such grid file: {args.grid}") from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
            raise InputError(f"cannot read the TOML grid {args.grid}: {exc}") from None
        except OSError as exc:
            raise InputError(f"cannot read the grid file {args.grid}: {exc.strerror}") from None
        if args.preset and "preset" in data and data["preset"] != args.preset:
            raise InputError("--preset and the grid file's preset differ; give one of them")
    for key in ("mu", "sigma", "repeats", "seed", "law", "width", "height", "width_per_mu",
                "height_per_mu", "boundary", "dim"):  # fmt: skip
        value = getattr(args, key)
        if value is not None:
            data[key] = value
    if args.boundary is not None:
        data.pop("boundaries", None)
    if set(data) <= {"dim"}:
        raise InputError(
            "the grid is empty: give --preset paper, --grid FILE, or --mu and --sigma"
        )
    return data


def _check_sweep_folder(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out} is a file; give a folder")
    if out.is_dir():
        foreign = sorted(p.name for p in out.iterdir() if p.name not in _SWEEP_FILES)
        known = (out / "results.sqlite").exists() or (out / RESULTS_CSV).exists()
        if foreign and not known:
            raise InputError(
                f"--out {out} is not empty and holds no sweep ({foreign[0]!r}, ...); "
                "choose another --out"
            )


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run ``porepack sweep``."""
    from porepack.study.executors import make_executor
    from porepack.study.store import STORE_NAME, ResultStore
    from porepack.study.sweep import SweepConfig, run_scene

    _exit_without_final_collection()
    config = SweepConfig.from_mapping(_sweep_mapping(args))
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler goes with --executor dask")
    executor = make_executor(args.executor, workers=args.workers, scheduler=args.scheduler)
    _check_sweep_folder(args.out)
    args.out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    with ResultStore(args.out / STORE_NAME, config) as store:
        todo = store.missing()
        total = len(config.scenes())
        if todo and args.executor == "local":
            _warm_up(config.dim)  # forked workers inherit the loaded kernel
        disks = 0
        unit = "spheres" if config.dim == 3 else "disks"
        with _progress(args, len(todo), total) as bar:
            for result in executor.map_unordered(run_scene, todo):
                store.add(result)
                disks += result.disks
                bar.update(1)
                elapsed = max(time.perf_counter() - start, 1e-9)
                bar.set_postfix_str(f"{disks / elapsed:,.0f} {unit}/s", refresh=False)
        seconds = time.perf_counter() - start
        rows = store.export_csv(args.out / RESULTS_CSV)
        summary = {
            "config": config.to_dict(),
            "versions": store.versions(),
            "preset": config.name if config.name != "custom" else None,
            "scenes": total,
            "stored": rows,
            "computed_now": len(todo),
            "disks_now": disks,
            "seconds_now": seconds,
        }
        from porepack.io.jsonfiles import write_json

        write_json(args.out / SWEEP_JSON, summary)
    rate = f", {disks / seconds:,.0f} {unit}/s" if todo else ""
    text = (
        f"scenes {rows}/{total} stored ({len(todo)} computed now, {total - len(todo)} "
        f"already there)  time {seconds:.2f} s{rate}  -> {args.out / RESULTS_CSV}"
    )
    common.emit(args, text, {**summary, "results": str(args.out / RESULTS_CSV)})
    return 0


def _exit_without_final_collection() -> None:
    """Freeze the heap at interpreter exit, before Python's final garbage collection.

    That collection walks every object numba, LLVM and scipy created (about 0.15 s of a
    1.5 s paper sweep) only to free memory the operating system takes back anyway. The
    atexit hook runs first; files and the store are closed by then (context managers).
    """
    atexit.unregister(gc.freeze)
    atexit.register(gc.freeze)


def _warm_up(dim: int = 2) -> None:
    """Load the compiled kernel and porosity functions from numba's cache once, here
    (for spheres also the top surface of the bulk window)."""
    from porepack.engines.native.deposition import simulate
    from porepack.measure import default_window, porosity

    if dim == 3:
        p = simulate(mu=1.0, sigma=0.1, width=12.0, height=30.0, seed=0, dim=3)
        porosity(p, default_window(p))
    else:
        porosity(simulate(mu=1.0, sigma=0.1, width=40.0, height=20.0, seed=0))


def _progress(args: argparse.Namespace, todo: int, total: int) -> Any:
    desc = f"scenes ({total - todo} of {total} already done)" if todo < total else "scenes"
    return common.progress_bar(args, desc=desc, unit="scene", total=todo, dynamic_ncols=True)


# ---------------------------------------------------------------------------------- fit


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
    result = fit_study(rows, args.boundary, s_min=args.s_min, dim=_dim_of(config, rows))
    target = args.out or (args.dir if args.dir.is_dir() else args.dir.parent) / FIT_JSON
    write_json(target, result)

    common.emit(args, f"{_fit_table(result)}\n-> {target}", result)
    return 0


def _dim_of(config: Any, rows: list[dict[str, Any]]) -> int:
    """The dimension of a sweep's results: its configuration's, or the CSV's dim column."""
    if config is not None:
        return int(config.dim)
    return int(rows[0].get("dim", 2)) if rows else 2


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


def _fit_table(result: dict[str, Any]) -> str:
    if result.get("dim", 2) == 3:
        return _sphere_fit_table(result)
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


# --------------------------------------------------------------------------------- plot


def add_plot(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack plot``."""

    p = subparsers.add_parser(
        "plot",
        help="draw the study's figures (PNG and SVG) into DIR/figures",
        description=(
            "Draw porosity against sigma/mu with the fit, its 95%% band and the note's "
            "parabola; porosity against mu at fixed s; the boundary effect (one stream with "
            "walls and periodic); and porosity profiles against height for a few PSDs. For "
            "a study of spheres: the literature's equal spheres instead of the note, no "
            "boundary effect (the box is periodic), profiles in the study's box, and with "
            "--beside the study beside a study of disks."
        ),
    )
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep folder")
    p.add_argument(
        "--mu", type=common.positive_float, default=30.0, help="mu of the boundary and profile "
        "figures (default 30)",
    )  # fmt: skip
    p.add_argument(
        "--s", type=common.nonnegative_float, default=0.2, help="sigma/mu of the boundary figure "
        "(default 0.2)",
    )  # fmt: skip
    p.add_argument(
        "--profile-s", default="0,0.1,0.2,0.3", metavar="LIST",
        help="sigma/mu values of the profile figure (default 0,0.1,0.2,0.3)",
    )  # fmt: skip
    p.add_argument(
        "--width", type=common.positive_float,
        help="domain width (default 4000; spheres: the study's box side at --mu)",
    )  # fmt: skip
    p.add_argument(
        "--height", type=common.positive_float,
        help="domain height (default 3000; spheres: the study's height at --mu)",
    )  # fmt: skip
    p.add_argument("--seed", type=common.nonnegative_int, default=1, help="stream seed")
    p.add_argument(
        "--beside", type=Path, metavar="DIR2D",
        help="a study of disks to draw beside this study of spheres (figure dimensions)",
    )  # fmt: skip
    common.add_common_options(p)
    p.set_defaults(func=cmd_plot)


def cmd_plot(args: argparse.Namespace) -> int:
    """Run ``porepack plot``."""
    from porepack.study.store import read_results
    from porepack.study.sweep import parse_values
    from porepack.viz import study as figures

    config, rows = read_results(args.dir)
    dim = _dim_of(config, rows)
    if args.beside is not None and dim != 3:
        raise InputError("--beside draws a study of spheres beside one of disks; DIR is a "
                         "study of disks (give the study of spheres as DIR)")  # fmt: skip
    profile_s = parse_values(args.profile_s, name="--profile-s")
    for s in (args.s, *profile_s):
        if not s < 0.5:
            raise InputError(f"sigma/mu = {s:g} is not below 0.5; the PSD needs mu - 2 sigma > 0")
    periodic = [r for r in rows if r.get("boundary", "periodic") == "periodic"]
    if len(periodic) < 4 or len({r["sigma"] / r["mu"] for r in periodic}) < 3:
        raise InputError(
            f"the sweep has {len(periodic)} periodic scenes; the figures need at least 4 at 3 "
            "or more values of sigma/mu"
        )
    width, height = args.width, args.height
    if dim == 3 and (width is None or height is None):
        if config is None:
            raise InputError("a results.csv of spheres does not record the box; give "
                             "--width and --height (or plot the sweep folder)")  # fmt: skip
        box = config.domain(args.mu)
        width = box[0] if width is None else width
        height = box[1] if height is None else height
    width = 4000.0 if width is None else width
    height = 3000.0 if height is None else height
    beside = None
    if args.beside is not None:
        beside_config, beside = read_results(args.beside)
        if _dim_of(beside_config, beside) != 2:
            raise InputError(f"--beside {args.beside} is a study of spheres; give a study of "
                             "disks (for example validation/paper)")  # fmt: skip
    out = (args.dir if args.dir.is_dir() else args.dir.parent) / FIGURES
    out.mkdir(parents=True, exist_ok=True)

    jobs = [
        lambda: figures.porosity_against_s(rows, out / "porosity_vs_s", dim=dim),
        lambda: figures.porosity_against_mu(rows, out / "porosity_vs_mu"),
        lambda: figures.porosity_profiles(
            mu=args.mu, s_values=profile_s, width=width, height=height,
            seed=args.seed, stem=out / "profiles", dim=dim,
        ),
    ]  # fmt: skip
    if dim == 2:
        jobs.insert(2, lambda: figures.boundary_effect(
            mu=args.mu, sigma=args.s * args.mu, width=width, height=height,
            seed=args.seed, stem=out / "boundary_effect",
        ))  # fmt: skip
    if beside is not None:
        jobs.append(lambda: figures.dimensions(rows, beside, out / "dimensions"))
    written: list[Path] = []
    for job in common.progress_bar(args, jobs, desc="figures", unit="figure"):
        written += job()
    common.emit(args, "\n".join(str(p) for p in written), {"figures": [str(p) for p in written]})
    return 0
