"""Wall time of the whole ``porepack sweep --preset paper`` command, and where it goes.

Each run is a fresh process (``python -m porepack sweep --preset paper --out TMP``) into
a new folder, so it includes Python's start-up, the imports, the numba cache loading, the
235 PSD tables, the depositions, the porosity windows and the SQLite commits; numba's
compilation is excluded by one warm-up run that fills its cache. Reports the best and the
median of ``--repeat`` runs per worker count (on a shared machine the best is the figure:
other processes only ever add time).

``--phases`` also times the pieces of the command, each the best of ``--repeat`` fresh
processes: the interpreter alone, the imports of the command line, loading the compiled
kernel from numba's cache (the sweep's warm-up, ``porepack.cli.sweep.warm_up``), and the
235 scenes on one core, with the kernel alone (the same particles through
`porepack.deposit_sequence`) and the PSD set-up (what a second pass over the same scenes
saves: the inverse-CDF tables are cached).

``--first-run`` also times the first ``porepack simulate`` after a fresh install (an
empty numba cache) and the next one, as ``python benchmarks/bench_study.py first-run``
does. ``--pythonpath DIR`` runs the timed commands on another source tree (for example
``git archive`` of an older commit unpacked into DIR), for before-and-after figures in the
same minutes.

``--dim 3`` times the paper study of spheres instead (``porepack sweep --preset paper
--dim 3``, 235 boxes); its ``--phases`` split the scenes into the deposition (the stream
and the kernel, `porepack.deposit_stream`) and the bulk window (the top surface's lowest
point) with the porosity.

Run::

    python benchmarks/bench_sweep.py                 # the table in docs/benchmarks.md
    python benchmarks/bench_sweep.py --workers 2 --repeat 5 --phases
    python benchmarks/bench_sweep.py --workers 2 --first-run --pythonpath /tmp/old
    python benchmarks/bench_sweep.py --dim 3 --workers 2 --repeat 5 --phases
"""

from __future__ import annotations

import argparse
import csv
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.harness import paper_sweep_seconds, simulate_seconds

#: How the probes import the sweep's warm-up, in this tree or (``--pythonpath``) an older one.
_IMPORT_WARM_UP = """try:
    from porepack.cli.sweep import warm_up
except ImportError:  # a tree from before porepack.cli.study was split (its name then)
    from porepack.cli.study import _warm_up as warm_up"""

#: Python code run in a fresh process; prints "name seconds" lines for the scene phases.
_SCENES = """
import time
{import_warm_up}
from porepack.engines.native.deposition import deposit_sequence
from porepack.psd import make_psd
from porepack.stream import ParticleStream
from porepack.study.sweep import PAPER, run_scene

warm_up()
scenes = PAPER.scenes()
start = time.process_time()
results = [run_scene(scene) for scene in scenes]
print("scenes", time.process_time() - start)
start = time.process_time()
results = [run_scene(scene) for scene in scenes]  # the PSDs' set-up is cached now
print("scenes_again", time.process_time() - start)
streams = [
    ParticleStream(seed=s.seed, psd=make_psd(s.law, s.mu, s.sigma), domain=s.domain).take(
        0, res.disks
    )
    for s, res in zip(scenes, results, strict=True)
]
start = time.process_time()
for scene, (x, r, t) in zip(scenes, streams, strict=True):
    deposit_sequence(x, r, t, width=scene.width, height=scene.height)
print("kernel", time.process_time() - start)
"""

#: The scene phases of the paper study of spheres, as `_SCENES` for disks.
_SCENES_3D = """
import time
{import_warm_up}
from porepack.engines.native.deposition import deposit_stream
from porepack.measure import default_window, porosity
from porepack.psd import make_psd
from porepack.stream import ParticleStream
from porepack.study.sweep import PAPER_3D, run_scene

warm_up(3)
scenes = PAPER_3D.scenes()
start = time.process_time()
results = [run_scene(scene) for scene in scenes]
print("scenes", time.process_time() - start)
start = time.process_time()
results = [run_scene(scene) for scene in scenes]  # the PSDs' set-up is cached now
print("scenes_again", time.process_time() - start)
streams = [
    ParticleStream(seed=s.seed, psd=make_psd(s.law, s.mu, s.sigma, weight_exponent=3),
                   domain=s.domain)
    for s in scenes
]
start = time.process_time()
packs = [deposit_stream(st, height=s.height) for s, st in zip(scenes, streams, strict=True)]
print("kernel", time.process_time() - start)
start = time.process_time()
for p in packs:
    porosity(p, default_window(p))
print("window", time.process_time() - start)
"""

_WARM_UP = """
import time
{import_warm_up}
start = time.perf_counter()
warm_up({dim})
print(time.perf_counter() - start)
"""


def _wall(args: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, *args], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def _output(code: str) -> str:
    return subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True
    ).stdout


def phases(repeat: int, dim: int = 2) -> list[tuple[str, float]]:
    """Best-of-``repeat`` seconds of the pieces of the paper sweep (see the module doc)."""
    start = min(_wall(["-c", "pass"]) for _ in range(repeat))
    imports = min(_wall(["-c", "import porepack.cli.app"]) for _ in range(repeat)) - start
    warm_up = _WARM_UP.format(import_warm_up=_IMPORT_WARM_UP, dim=dim)
    warm = min(float(_output(warm_up)) for _ in range(repeat))
    best: dict[str, float] = {}
    for _ in range(repeat):
        scenes = (_SCENES_3D if dim == 3 else _SCENES).replace("{import_warm_up}", _IMPORT_WARM_UP)
        for line in _output(scenes).splitlines():
            name, value = line.split()
            best[name] = min(best.get(name, float("inf")), float(value))
    out = [
        ("interpreter start (wall)", start),
        ("imports of porepack.cli.app (wall)", imports),
        ("warm-up: numba cache loading (wall)", warm),
        ("235 scenes on one core (CPU)", best["scenes"]),
        (
            "  of which the stream and the kernel (CPU)" if dim == 3
            else "  of which the kernel (CPU)",
            best["kernel"],
        ),
        (
            "  of which the PSD set-up (CPU, what a second pass saves)",
            best["scenes"] - best["scenes_again"],
        ),
    ]  # fmt: skip
    if dim == 3:
        out.append(("  of which the bulk window and porosity (CPU)", best["window"]))
    return out


def sweep_seconds(out: Path, workers: int, dim: int) -> float:
    """Wall seconds of one paper sweep process (`paper_sweep_seconds` for disks; with
    ``--dim 3`` for spheres)."""
    if dim == 2:
        return paper_sweep_seconds(out, workers)
    cmd = [sys.executable, "-m", "porepack", "sweep", "--preset", "paper", "--dim", "3",
           "--no-progress", "--workers", str(workers), "--out", str(out)]  # fmt: skip
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--phases", action="store_true", help="also time the pieces")
    ap.add_argument("--first-run", action="store_true", help="also time the first simulate")
    ap.add_argument("--pythonpath", type=Path, help="time the commands of this source tree")
    ap.add_argument("--dim", type=int, choices=(2, 3), default=2, help="3: the study of spheres")
    args = ap.parse_args()
    if args.pythonpath is not None:
        os.environ["PYTHONPATH"] = str(args.pythonpath.resolve())
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        sweep_seconds(root / "warm-up", 2, args.dim)
        with (root / "warm-up" / "results.csv").open() as f:
            rows = list(csv.DictReader(f))
        disks = sum(int(r["disks"]) for r in rows)
        unit = "spheres" if args.dim == 3 else "disks"
        flag = " --dim 3" if args.dim == 3 else ""
        print(f"machine: {os.cpu_count()} cores; python {platform.python_version()}")
        print(f"porepack sweep --preset paper{flag}: {len(rows)} scenes, {disks:,} {unit}")
        print()
        print(f"| workers | best s | median s | {unit}/s (best) |")
        print("|---:|---:|---:|---:|")
        for workers in args.workers:
            times = [
                sweep_seconds(root / f"w{workers}-{k}", workers, args.dim)
                for k in range(args.repeat)
            ]
            best = min(times)
            print(
                f"| {workers} | {best:.2f} | {statistics.median(times):.2f} | "
                f"{disks / best:,.0f} |"
            )
    if args.first_run:
        runs = []
        for _ in range(args.repeat):
            with tempfile.TemporaryDirectory() as tmp:
                cache = Path(tmp) / "numba-cache"
                cold = simulate_seconds(Path(tmp) / "cold", cache)
                runs.append((cold, simulate_seconds(Path(tmp) / "warm", cache)))
        print()
        print("| first simulate | best s | median s |")
        print("|---|---:|---:|")
        for name, k in (("empty numba cache", 0), ("cache filled", 1)):
            values = [run[k] for run in runs]
            print(f"| {name} | {min(values):.2f} | {statistics.median(values):.2f} |")
    if args.phases:
        print()
        print("| phase | seconds (best) |")
        print("|---|---:|")
        for name, seconds in phases(args.repeat, args.dim):
            print(f"| {name} | {seconds:.3f} |")


if __name__ == "__main__":
    main()
