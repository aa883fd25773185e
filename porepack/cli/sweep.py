"""``porepack sweep``: deposit a grid of (mu, sigma) scenes into a resumable results store.

Also the layout of a sweep folder (`RESULTS_CSV`, `FIT_JSON`, `FIGURES`, ...) that
``porepack fit`` and ``porepack plot`` read and write, and `results_dim`. Bad input raises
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

__all__ = [
    "FIGURES",
    "FIT_JSON",
    "RESULTS_CSV",
    "SWEEP_JSON",
    "add_sweep",
    "cmd_sweep",
    "results_dim",
    "warm_up",
]

SWEEP_JSON = "sweep.json"
RESULTS_CSV = "results.csv"
FIT_JSON = "fit.json"
FIGURES = "figures"
#: What a sweep folder may hold besides its store (anything else: not a sweep folder).
_SWEEP_FILES = {"results.sqlite", "results.sqlite-wal", "results.sqlite-shm", RESULTS_CSV,
                SWEEP_JSON, FIT_JSON, FIGURES, "README.md"}  # fmt: skip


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
        scenes = config.scenes()
        total = len(scenes)
        if todo and args.executor == "local":
            warm_up(config.dim)  # forked workers inherit the loaded kernel
        disks = 0
        unit = scenes[0].domain.grains  # every scene of a sweep has the same kind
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


#: The pack `warm_up` deposits and measures in each dimension: small, fast, and through the
#: same compiled functions as a scene.
_WARM_UP_PACKS: dict[int, dict[str, Any]] = {
    2: {"mu": 1.0, "sigma": 0.1, "width": 40.0, "height": 20.0},
    3: {"mu": 1.0, "sigma": 0.1, "width": 12.0, "height": 30.0, "dim": 3},
}


def warm_up(dim: int = 2) -> None:
    """Load the compiled kernel and porosity functions from numba's cache once, here
    (for spheres also the top surface of the bulk window)."""
    from porepack.engines.native.deposition import simulate
    from porepack.measure import default_window, porosity

    p = simulate(**_WARM_UP_PACKS[dim], seed=0)
    porosity(p, default_window(p))


def _progress(args: argparse.Namespace, todo: int, total: int) -> Any:
    desc = f"scenes ({total - todo} of {total} already done)" if todo < total else "scenes"
    return common.progress_bar(args, desc=desc, unit="scene", total=todo, dynamic_ncols=True)


def results_dim(config: Any, rows: list[dict[str, Any]]) -> int:
    """The dimension of a sweep's results: its configuration's, or the CSV's dim column."""
    if config is not None:
        return int(config.dim)
    return int(rows[0].get("dim", 2)) if rows else 2
