"""The benchmark study: run time against error, part by part.

Each part is a function ``part(size) -> BenchResult`` with ``size`` ``"quick"`` (seconds
to a minute) or ``"full"`` (the numbers in ``docs/benchmarks.md``, minutes):

- `native`: disks per second of the compiled kernel against the number of disks and
  against sigma/mu, events per disk, peak working memory;
- `error`: the standard deviation of bulk porosity over seeds against the domain size,
  and the domain (and cost) needed for a target error;
- `window`: how the porosity depends on the measurement window;
- `engine`: the pymunk replay's time per disk and porosity difference to the rule against
  its parameters, with the Pareto front;
- `polygon`: shapely union porosity against the exact value as a function of the polygon
  resolution;
- `sweep`: wall time of ``porepack sweep --preset paper`` on 1 and 2 cores and the error of
  the fitted coefficients against the repeats per combination;
- `first-run`: wall time of the first ``porepack simulate`` after a fresh install (an empty
  numba cache: the compilation) and of the next one, and what numba compiled;
- `native3d`, `cells3d`, `first-run3d`: the sphere kernel's spheres per second against the
  number of spheres (equal and sigma/mu = 0.4) with its working memory, against the
  neighbour grid's cell width, and its first run after a fresh install.

Figures are drawn by `porepack.viz.bench`; the command is ``porepack bench``.
"""

from __future__ import annotations

import math
import os
import platform
import subprocess
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from porepack.errors import InputError
from porepack.measure import default_window, porosity

__all__ = [
    "CELL_FACTORS",
    "FIRST_RUN_3D_CODE",
    "FIRST_RUN_ARGS",
    "PARTS",
    "SIZES",
    "SPHERE_BOX",
    "BenchResult",
    "kernel_seconds",
    "machine",
    "paper_sweep_seconds",
    "python_seconds",
    "run_part",
    "simulate_seconds",
    "sphere_kernel_seconds",
    "working_bytes",
]

SIZES: tuple[str, ...] = ("quick", "full")


@dataclass(frozen=True)
class BenchResult:
    """Rows of one benchmark part, with what it found and how it was run."""

    part: str
    size: str
    rows: list[dict[str, Any]]
    summary: dict[str, Any] = field(default_factory=dict)
    tables: dict[str, list[dict[str, Any]]] = field(default_factory=dict)


def machine() -> dict[str, Any]:
    """Cores, CPU model and package versions of this machine."""
    import numba
    import scipy

    from porepack.io.record import porepack_version

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    info: dict[str, Any] = {
        "cores": os.cpu_count(),
        "cpu": cpu,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "porepack": porepack_version(),
    }
    from importlib.metadata import PackageNotFoundError, version

    for name in ("pymunk", "shapely"):
        try:
            info[name] = version(name)
        except PackageNotFoundError:
            info[name] = None
    return info


def _pick(size: str, quick: Any, full: Any) -> Any:
    return quick if size == "quick" else full


# ---------------------------------------------------------------------------- native


def kernel_seconds(
    x: np.ndarray, r: np.ndarray, t: np.ndarray, width: float, rmax: float
) -> tuple[float, np.ndarray]:
    """Seconds and per-disk events of one kernel call depositing ``x, r, t`` on an empty
    periodic strip (the compiled kernel alone: no stream, no Packing)."""
    from porepack.engines.native import disk_kernel as kernel
    from porepack.engines.native.codes import STATUS_GRID
    from porepack.engines.native.dimensions import DiskState

    n = x.size
    ncols = int(width // (2.0 * rmax))
    state = DiskState.empty(n, ncols, 64)
    start = time.perf_counter()
    count = taken = 0
    while taken < n:  # the grid grows (rarely) between calls
        count, status, consumed, rows, _ = kernel.deposit_chunk(
            x[taken:], r[taken:], t[taken:], state.X, state.Y, state.R, state.support,
            state.events, state.link, state.head, state.coltop, count, width, True,
            width / ncols, rmax, np.inf, n + 1, state.path_rows, 0,
        )  # fmt: skip
        taken += consumed
        if status == STATUS_GRID:
            state.grow_rows(rows)
    seconds = time.perf_counter() - start
    assert count == n, f"the kernel deposited {count} of {n} disks"
    return seconds, state.events[:count].copy()


def working_bytes(stream: Any, n: int) -> float:
    """Peak bytes per grain of depositing ``n`` grains of ``stream`` beyond the output
    arrays (tracemalloc, which sees numpy's allocations); disks on a strip, spheres in a
    box (the outputs then include z)."""
    from porepack.engines.native.deposition import deposit_stream

    tracemalloc.start()
    p = deposit_stream(stream, height=1e15, max_grains=n)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    arrays = (p.x, p.y, p.z, p.r, p.support, p.events)
    out = sum(a.nbytes for a in arrays if a is not None)
    return (peak - out) / n


def native(size: str) -> BenchResult:
    """Disks per second against the number of disks and against sigma/mu."""
    from porepack.domain import Strip
    from porepack.psd import make_psd
    from porepack.stream import ParticleStream

    mu, width = 30.0, 20_000.0
    sizes = _pick(size, [1_000, 10_000, 100_000], [1_000, 10_000, 100_000, 1_000_000])
    repeat = _pick(size, 2, 5)
    rows = []
    psd = make_psd("weighted-normal", mu, 6.0)
    stream = ParticleStream(seed=1, psd=psd, domain=Strip(width))
    x, r, t = stream.take(0, max(sizes))
    kernel_seconds(x[:500], r[:500], t[:500], width, psd.rmax)  # compile or load
    for n in sizes:
        best, events = min(
            (kernel_seconds(x[:n], r[:n], t[:n], width, psd.rmax) for _ in range(repeat)),
            key=lambda item: item[0],
        )
        rows.append({"scan": "disks", "disks": n, "s": 0.2, "seconds": best,
                     "disks_per_second": n / best, "us_per_disk": 1e6 * best / n,
                     "events_mean": float(events.mean()), "events_max": int(events.max()),
                     "peak_working_bytes_per_disk": working_bytes(stream, n)})  # fmt: skip
    n_s = _pick(size, 20_000, 100_000)
    for s in np.round(np.arange(0.0, 0.351, 0.05), 2):
        psd_s = make_psd("weighted-normal", mu, float(s) * mu)
        xs, rs, ts = ParticleStream(seed=2, psd=psd_s, domain=Strip(width)).take(0, n_s)
        best, events = min(
            (kernel_seconds(xs, rs, ts, width, psd_s.rmax) for _ in range(repeat)),
            key=lambda item: item[0],
        )
        rows.append({"scan": "s", "disks": n_s, "s": float(s), "seconds": best,
                     "disks_per_second": n_s / best, "us_per_disk": 1e6 * best / n_s,
                     "events_mean": float(events.mean()), "events_max": int(events.max()),
                     "peak_working_bytes_per_disk": None})  # fmt: skip
    by_n = [row for row in rows if row["scan"] == "disks"]
    summary = {
        "mu": mu, "sigma": 6.0, "width": width,
        "flatness_largest_vs_10k": next(
            (by_n[-1]["us_per_disk"] / row["us_per_disk"] for row in by_n
             if row["disks"] == 10_000), None),
        "min_disks_per_second": min(row["disks_per_second"] for row in rows),
    }  # fmt: skip
    return BenchResult("native", size, rows, summary)


# ----------------------------------------------------------------------------- error


def error(size: str) -> BenchResult:
    """Standard deviation of bulk porosity over seeds against the domain size."""
    from porepack.engines.native.deposition import simulate

    mu = 30.0
    d = 2.0 * mu
    seeds = _pick(size, 10, 30)
    sides = _pick(size, [25, 50, 100], [25, 50, 100, 200])
    porosity(simulate(mu=mu, sigma=0.2 * mu, width=25 * d, height=25 * d))  # load kernels
    rows = []
    for s in (0.0, 0.1, 0.2, 0.3):
        for w in sides:
            for h in sides:
                phis, secs, disks, areas = [], [], [], []
                for seed in range(seeds):
                    start = time.perf_counter()
                    p = simulate(mu=mu, sigma=s * mu, width=w * d, height=h * d, seed=seed)
                    window = default_window(p)
                    phis.append(porosity(p, window))
                    secs.append(time.perf_counter() - start)
                    disks.append(p.n)
                    areas.append(p.width * (window[1] - window[0]) / d**2)
                rows.append({"s": s, "width_d": w, "height_d": h, "seeds": seeds,
                             "porosity_mean": float(np.mean(phis)),
                             "porosity_std": float(np.std(phis, ddof=1)),
                             "window_area_d2": float(np.mean(areas)),
                             "disks": float(np.mean(disks)),
                             "seconds_per_pack": float(np.mean(secs))})  # fmt: skip
    # std = k * area**slope per PSD (slope -1/2 for independent regions), cost per disk
    fits = {}
    targets = (0.01, 0.005, 0.002, 0.001)
    need = []
    for s in (0.0, 0.1, 0.2, 0.3):
        sel = [row for row in rows if row["s"] == s]
        area = np.array([row["window_area_d2"] for row in sel])
        std = np.array([row["porosity_std"] for row in sel])
        slope, icpt = np.polyfit(np.log(area), np.log(std), 1)
        half = float(np.exp(np.mean(np.log(std) + 0.5 * np.log(area))))
        per_d2 = float(np.mean([row["disks"] / (row["width_d"] * row["height_d"]) for row in sel]))
        us = float(np.mean([1e6 * row["seconds_per_pack"] / row["disks"] for row in sel]))
        fits[str(s)] = {"loglog_slope": float(slope), "intercept": float(icpt),
                        "k_at_slope_minus_half": half, "disks_per_d2": per_d2,
                        "us_per_disk": us}  # fmt: skip
        for target in targets:
            if slope > -0.2:  # the error does not fall with size over the measured range
                need.append(
                    {
                        "s": s,
                        "target_std": target,
                        "window_area_d2": None,
                        "square_side_d": None,
                        "disks": None,
                        "seconds_per_pack": None,
                    }
                )
                continue
            area_needed = float(np.exp((math.log(target) - icpt) / slope))
            side = math.sqrt(area_needed)
            # a square bulk window plus the floor and top layers (about 3 d_max in height)
            height = side + 3.0 * (1.0 + 2.0 * s)
            n = per_d2 * side * height
            need.append({"s": s, "target_std": target, "window_area_d2": area_needed,
                         "square_side_d": side, "disks": n,
                         "seconds_per_pack": n * us * 1e-6})  # fmt: skip
    return BenchResult("error", size, rows, {"fits": fits, "mu": mu}, {"needed": need})


# ---------------------------------------------------------------------------- window


def window(size: str) -> BenchResult:
    """Mean porosity against the window's floor offset and top offset."""
    from porepack.engines.native.deposition import simulate

    mu, s = 30.0, 0.2
    d = 2.0 * mu
    seeds = _pick(size, 8, 30)
    packs = [
        simulate(mu=mu, sigma=s * mu, width=100 * d, height=150 * d, seed=seed)
        for seed in range(seeds)
    ]
    dmax = packs[0].d_max
    defaults = [default_window(p) for p in packs]
    lowest = [w[1] + dmax for w in defaults]  # lowest point of the top envelope
    reference = np.array(
        [porosity(p, (4 * dmax, low - 3 * dmax)) for p, low in zip(packs, lowest, strict=True)]
    )
    rows = []
    step = 0.25
    for k in np.arange(0.0, 4.01, step):
        whole = [porosity(p, (k * dmax, w[1])) for p, w in zip(packs, defaults, strict=True)]
        slab = [porosity(p, (k * dmax, (k + step) * dmax)) for p in packs]
        rows.append(_window_row("floor", k, np.array(whole), np.array(slab), reference))
    for k in np.arange(-1.0, 3.01, step):
        whole = [
            porosity(p, (w[0], low - k * dmax))
            for p, w, low in zip(packs, defaults, lowest, strict=True)
        ]
        slab = [
            porosity(p, (low - (k + step) * dmax, low - k * dmax))
            for p, low in zip(packs, lowest, strict=True)
        ]
        rows.append(_window_row("top", k, np.array(whole), np.array(slab), reference))
    summary = {"mu": mu, "s": s, "seeds": seeds, "width_d": 100, "height_d": 150,
               "default": {"floor_offset_dmax": 2.0, "top_offset_dmax": 1.0},
               "reference_window": "4 d_max above the floor to 3 d_max below the lowest top",
               "reference_porosity": float(reference.mean())}  # fmt: skip
    return BenchResult("window", size, rows, summary)


def _window_row(
    edge: str, k: float, whole: np.ndarray, slab: np.ndarray, reference: np.ndarray
) -> dict[str, Any]:
    """Bias of the window with this edge, and porosity of the slab a quarter d_max thick
    at this offset, both against each pack's deep-bulk porosity."""
    diff = whole - reference
    local = slab - reference
    return {"edge": edge, "offset_dmax": float(k),
            "window_bias": float(diff.mean()),
            "window_bias_sem": float(diff.std(ddof=1) / math.sqrt(diff.size)),
            "slab_porosity": float(slab.mean()),
            "slab_excess": float(local.mean()),
            "slab_excess_sem": float(local.std(ddof=1) / math.sqrt(local.size))}  # fmt: skip


# ---------------------------------------------------------------------------- engine


#: The engine part's variants, one parameter at a time: ``PymunkConfig`` field -> factors
#: applied to its default. Relative to the defaults, so a variant never repeats the
#: default row when a default moves; `engine` computes the values (integers rounded).
ENGINE_VARIANTS: dict[str, tuple[float, ...]] = {
    "dt": (0.5, 2.0),
    "iterations": (0.5, 2.0),
    "damping": (1.0 / 3.0, 2.0),
    "friction": (0.01, 0.1),
    "slop": (0.1, 10.0),
}


def engine(size: str) -> BenchResult:
    """pymunk replay: time per disk and porosity difference against its parameters."""
    from porepack.domain import Strip
    from porepack.engines.pymunk_replay import PymunkConfig, PymunkEngine
    from porepack.psd import make_psd
    from porepack.stream import ParticleStream
    from porepack.study.compare import aggregate, compare_seed

    mu, s = 30.0, 0.2
    seeds = _pick(size, 3, 10)
    width, height = _pick(size, (40 * mu, 30 * mu), (100 * mu, 60 * mu))
    psd = make_psd("weighted-normal", mu, s * mu)
    base = PymunkConfig()
    configs: list[tuple[str, Any, PymunkConfig]] = [("default", None, base)]
    for name, factors in ENGINE_VARIANTS.items():
        default = getattr(base, name)
        for factor in factors:
            # 12 significant digits: 1e-3 * 0.1 is 1e-4, not 1.0000000000000002e-4
            value: float | int = float(f"{default * factor:.12g}")
            if isinstance(default, int):
                value = max(1, round(value))
            configs.append((name, value, PymunkConfig(**{name: value})))  # type: ignore[arg-type]
    rows = []
    for name, value, config in configs:
        comps = []
        seconds = disks = 0.0
        for seed in range(seeds):
            stream = ParticleStream(seed=seed, psd=psd, domain=Strip(width))
            comp, _, run = compare_seed(stream, PymunkEngine(config), height=height)
            comps.append(comp)
            seconds += run.seconds
            disks += run.packing.n
        agg = aggregate(comps)
        diffs = np.array([c.difference for c in comps])
        rows.append({"parameter": name, "value": value, "seeds": seeds,
                     "us_per_disk": 1e6 * seconds / disks, "disks_per_second": disks / seconds,
                     "difference_mean": float(diffs.mean()),
                     "difference_se": float(diffs.std(ddof=1) / math.sqrt(diffs.size)),
                     "abs_difference_mean": float(np.abs(diffs).mean()),
                     "ci_low": agg.ci_low, "ci_high": agg.ci_high,
                     "unsettled": int(sum(c.unsettled for c in comps)),
                     "overlap_max": float(max(c.overlap_max for c in comps))})  # fmt: skip
    # a configuration that leaves disks unsettled is not an answer: off the front
    eligible = [row["unsettled"] == 0 for row in rows]
    cost = [row["us_per_disk"] for row in rows]
    err = [abs(row["difference_mean"]) for row in rows]
    plain = pareto_front(cost, err)
    noisy = pareto_front(
        cost, err, cost_noise=TIMING_NOISE, err_se=[row["difference_se"] for row in rows]
    )
    for row, ok, on, on_noise in zip(rows, eligible, plain, noisy, strict=True):
        row["pareto"] = bool(ok and on)
        row["pareto_within_noise"] = bool(ok and on_noise)
    summary = {
        "mu": mu,
        "s": s,
        "seeds": seeds,
        "domain": f"{width / mu:g} mu x {height / mu:g} mu periodic",
        "default_on_front": bool(rows[0]["pareto"]),
        "default_on_front_within_noise": bool(rows[0]["pareto_within_noise"]),
        "timing_noise": TIMING_NOISE,
        "default": PymunkConfig().to_dict(),
    }
    return BenchResult("engine", size, rows, summary)


#: A relative cost difference below this is never taken as real: repeated runs of the same
#: pymunk configuration on this machine differed by 5 % to 40 % in time per disk.
TIMING_NOISE = 0.10


def pareto_front(
    cost: list[float],
    err: list[float],
    *,
    cost_noise: float = 0.0,
    err_se: list[float] | None = None,
) -> list[bool]:
    """Which points no other point beats: no worse in cost and error, better in one.

    With ``cost_noise`` (relative) and ``err_se`` (standard errors of the errors), "better"
    must be significant: a cost lower by more than ``cost_noise``, or an error lower by
    more than twice the combined standard error. Without them this is the plain front.

    Examples
    --------
    >>> pareto_front([1, 2, 3], [3, 1, 2])
    [True, True, False]
    >>> pareto_front([1.0, 1.05], [0.5, 0.4], cost_noise=0.1, err_se=[0.1, 0.1])
    [True, True]
    """
    se = [0.0] * len(cost) if err_se is None else list(err_se)
    out = []
    for i in range(len(cost)):
        dominated = False
        for j in range(len(cost)):
            if j == i or cost[j] > cost[i] or err[j] > err[i]:
                continue
            cheaper = cost[j] < (1.0 - cost_noise) * cost[i] if cost_noise else cost[j] < cost[i]
            margin = 2.0 * math.hypot(se[i], se[j])
            closer = err[j] < err[i] - margin if err_se is not None else err[j] < err[i]
            if cheaper or closer:
                dominated = True
                break
        out.append(not dominated)
    return out


# --------------------------------------------------------------------------- polygon


def polygon(size: str) -> BenchResult:
    """shapely union porosity against the exact porosity, by polygon resolution."""
    from porepack.engines.native.deposition import simulate
    from porepack.measure.union import (
        DEFAULT_AREA_TOL,
        area_factor,
        quad_segs_for,
        union_solid_area,
    )

    width, height = _pick(size, (2000.0, 1500.0), (4000.0, 3000.0))
    p = simulate(mu=30.0, sigma=6.0, width=width, height=height, seed=1)
    w = default_window(p)
    exact = porosity(p, w)
    default_q = quad_segs_for(DEFAULT_AREA_TOL)
    rows = []
    for q in sorted({1, 2, 4, 8, 16, 32, 64, 128, default_q}):
        start = time.perf_counter()
        solid = union_solid_area(p.x, p.y, p.r, width=p.width, window=w, quad_segs=q)
        seconds = time.perf_counter() - start
        phi = 1.0 - solid / (p.width * (w[1] - w[0]))
        rows.append({"quad_segs": q, "porosity_union": phi, "porosity_exact": exact,
                     "error": phi - exact,
                     "predicted_error": (1.0 - exact) * (1.0 - area_factor(q)),
                     "seconds": seconds, "default": q == default_q})  # fmt: skip
    summary = {"disks": p.n, "window": list(w), "default_quad_segs": default_q,
               "area_tolerance": DEFAULT_AREA_TOL}  # fmt: skip
    return BenchResult("polygon", size, rows, summary)


# ----------------------------------------------------------------------------- sweep


def sweep(size: str) -> BenchResult:
    """Wall time of the paper preset, and coefficient error against repeats."""
    from porepack.study import fit as pfit
    from porepack.study.executors import LocalExecutor
    from porepack.study.sweep import PAPER, run_scene, with_overrides

    runs = _pick(size, 1, 3)
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory() as tmp:
        paper_sweep_seconds(Path(tmp) / "warm", 2)
        for workers in (1, 2):
            times = [
                paper_sweep_seconds(Path(tmp) / f"w{workers}-{k}", workers) for k in range(runs)
            ]
            rows.append({"kind": "wall", "workers": workers, "best_seconds": min(times),
                         "median_seconds": float(np.median(times))})  # fmt: skip
    repeats = _pick(size, 4, 8)
    config = with_overrides(PAPER, repeats=repeats)
    results = list(LocalExecutor().map_unordered(run_scene, config.scenes()))
    mu = np.array([r.scene.mu for r in results])
    sigma = np.array([r.scene.sigma for r in results])
    rep = np.array([r.scene.repeat for r in results])
    phi = np.array([r.porosity for r in results])
    k = 1
    while k <= repeats:
        sel = rep < k
        f = pfit.fit_quadratic(sigma[sel] / mu[sel], phi[sel])
        groups = [
            pfit.fit_quadratic(sigma[g] / mu[g], phi[g]).coef
            for g in (((rep >= j) & (rep < j + k)) for j in range(0, repeats - k + 1, k))
        ]
        spread: list[float | None] = (
            np.std(groups, axis=0, ddof=1).tolist() if len(groups) > 1 else [None, None, None]
        )
        rows.append({"kind": "repeats", "repeats": k, "scenes": int(sel.sum()),
                     "a": f.coef[0], "b": f.coef[1], "c": f.coef[2],
                     "se_a": f.se[0], "se_b": f.se[1], "se_c": f.se[2],
                     "studies": len(groups),
                     "spread_a": spread[0], "spread_b": spread[1], "spread_c": spread[2],
                     "max_abs_difference_to_note":
                         pfit.compare_with_note(f)["max_abs_difference"]})  # fmt: skip
        k *= 2
    return BenchResult("sweep", size, rows, {"repeats": repeats})


def paper_sweep_seconds(out: Path, workers: int) -> float:
    """Wall seconds of one ``porepack sweep --preset paper`` process writing to ``out``."""
    cmd = [sys.executable, "-m", "porepack", "sweep", "--preset", "paper", "--no-progress",
           "--workers", str(workers), "--out", str(out)]  # fmt: skip
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


# ------------------------------------------------------------------------- first run

#: The command whose first run after a fresh install the ``first-run`` part times.
FIRST_RUN_ARGS: tuple[str, ...] = (
    "simulate", "--mu", "30", "--sigma", "6", "--width", "4000", "--height", "600",
    "--no-plot", "--no-progress", "--quiet",
)  # fmt: skip

#: Run in a fresh process: deposit and measure once, print what numba compiled and for
#: how long (seconds including the functions each one calls), one "name seconds" a line.
_COMPILE_PROBE = """
from numba.core import event
from porepack.engines.native.deposition import simulate
from porepack.measure import porosity
with event.install_recorder("numba:compile") as recorder:
    porosity(simulate(mu=30.0, sigma=6.0, width=4000.0, height=600.0, seed=0))
starts = {}
for stamp, ev in recorder.buffer:
    func = ev.data["dispatcher"].py_func
    name = func.__module__ + "." + func.__qualname__
    if ev.is_start:
        starts[name] = stamp
    elif name.startswith("porepack."):
        print(name, stamp - starts[name])
"""


def first_run(size: str) -> BenchResult:
    """Seconds of the first ``porepack simulate`` after a fresh install, and of the next.

    Each run is a fresh process with ``NUMBA_CACHE_DIR`` pointing at a new empty folder
    (cold: numba compiles the kernel and the porosity functions and fills the cache), then
    the same command again on that cache (warm); the difference is the compilation.
    """
    runs = _pick(size, 1, 3)
    rows: list[dict[str, Any]] = []
    for k in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            cache = Path(tmp) / "numba-cache"
            cold = simulate_seconds(Path(tmp) / "cold", cache)
            warm = simulate_seconds(Path(tmp) / "warm", cache)
        rows.append({"run": k, "cold_seconds": cold, "warm_seconds": warm,
                     "compile_seconds": cold - warm})  # fmt: skip
    best_cold = min(r["cold_seconds"] for r in rows)
    best_warm = min(r["warm_seconds"] for r in rows)
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp)
        env.pop("NUMBA_DISABLE_JIT", None)
        out = subprocess.run([sys.executable, "-c", _COMPILE_PROBE], env=env, check=True,
                             capture_output=True, text=True).stdout  # fmt: skip
    compiled = [
        {"function": name, "seconds_with_callees": float(sec)}
        for name, sec in (line.split() for line in out.splitlines() if line.strip())
    ]
    summary = {"command": "porepack " + " ".join(FIRST_RUN_ARGS) + " --out DIR",
               "best_cold_seconds": best_cold, "best_warm_seconds": best_warm,
               "compile_seconds": best_cold - best_warm, "runs": runs,
               "compiled_functions": len(compiled)}  # fmt: skip
    return BenchResult("first-run", size, rows, summary, {"compile": compiled})


def simulate_seconds(out: Path, numba_cache: Path) -> float:
    """Wall seconds of one `FIRST_RUN_ARGS` process writing to ``out`` with the given
    numba cache folder (an empty one: the first run after a fresh install)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(numba_cache))
    env.pop("NUMBA_DISABLE_JIT", None)
    cmd = [sys.executable, "-m", "porepack", *FIRST_RUN_ARGS, "--out", str(out)]
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
    return time.perf_counter() - start


# --------------------------------------------------------------------------- spheres

#: Box side of the sphere benchmarks (mu = 1): 20 diameters of equal spheres, 11 largest
#: diameters at sigma/mu = 0.4; about 400 equal spheres a layer, so that 10^4 spheres are
#: already a bulk pack of some 25 layers, not a floor layer.
SPHERE_BOX = 40.0


def sphere_kernel_seconds(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    theta: np.ndarray,
    width: float,
    *,
    cell_width: float | None = None,
) -> tuple[float, np.ndarray, np.ndarray]:
    """Seconds, per-sphere events and the positions ``(n, 3)`` of depositing the sphere
    sequence ``x, y, r, theta`` in an empty box of side ``width``.

    Times `deposit_sphere_sequence` (the compiled kernel fed the given particles: no
    stream sampling; the input check and the output copies are a few nanoseconds a
    sphere), so the timing follows whatever grid set-up the engine uses.
    """
    from porepack.engines.native.deposition import deposit_sphere_sequence

    start = time.perf_counter()
    p = deposit_sphere_sequence(x, y, r, theta, width=width, height=1e300, cell_width=cell_width)
    seconds = time.perf_counter() - start
    assert p.n == x.size and p.z is not None and p.events is not None
    return seconds, p.events, np.c_[p.x, p.y, p.z]


def _sphere_stream(s: float, seed: int = 1) -> Any:
    from porepack.domain import Box
    from porepack.psd import make_psd
    from porepack.stream import ParticleStream

    psd = make_psd("weighted-normal", 1.0, s, weight_exponent=3)
    return ParticleStream(seed=seed, psd=psd, domain=Box(SPHERE_BOX))


def native3d(size: str) -> BenchResult:
    """Spheres per second against the number of spheres, equal and at sigma/mu = 0.4.

    Rows per PSD and size: the best of some runs of the compiled kernel alone, events per
    sphere, and the peak working memory of a whole deposition beyond its outputs; the
    summary has the flatness (time per sphere at the largest size over that at 10^4).
    """
    sizes = _pick(size, [2_000, 10_000], [10_000, 100_000, 1_000_000])
    repeat = _pick(size, 1, 3)
    rows = []
    for s in (0.0, 0.4):
        stream = _sphere_stream(s)
        x, y, r, theta = stream.take(0, max(sizes))
        sphere_kernel_seconds(x[:500], y[:500], r[:500], theta[:500], SPHERE_BOX)
        for n in sizes:
            best, events, _ = min(
                (
                    sphere_kernel_seconds(x[:n], y[:n], r[:n], theta[:n], SPHERE_BOX)
                    for _ in range(repeat)
                ),
                key=lambda item: item[0],
            )
            rows.append({"s": s, "spheres": n, "seconds": best,
                         "spheres_per_second": n / best, "us_per_sphere": 1e6 * best / n,
                         "events_mean": float(events.mean()), "events_max": int(events.max()),
                         "peak_working_bytes_per_sphere": working_bytes(stream, n)})  # fmt: skip
    flat = {}
    for s in (0.0, 0.4):
        sel = [row for row in rows if row["s"] == s]
        base = next((row for row in sel if row["spheres"] == 10_000), None)
        flat[str(s)] = sel[-1]["us_per_sphere"] / base["us_per_sphere"] if base else None
    summary = {
        "mu": 1.0, "box": SPHERE_BOX, "law": "weighted-normal (1/r^3)",
        "flatness_largest_vs_10k": flat,
        "spheres_per_second_equal": min(r["spheres_per_second"] for r in rows if r["s"] == 0),
        "spheres_per_second_s04": min(r["spheres_per_second"] for r in rows if r["s"] == 0.4),
        "max_working_bytes_per_sphere": max(
            r["peak_working_bytes_per_sphere"] for r in rows if r["spheres"] >= 10_000
        ) if max(sizes) >= 10_000 else None,
        "targets": {"equal": 500_000, "s04": 250_000, "flatness": 1.25, "bytes": 200},
    }  # fmt: skip
    return BenchResult("native3d", size, rows, summary)


#: Cell widths of the ``cells3d`` part, in largest diameters (the default is 1).
CELL_FACTORS: tuple[float, ...] = (0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0)


def cells3d(size: str) -> BenchResult:
    """Spheres per second against the neighbour grid's cell width (``cell_width``).

    The pack must not depend on the cell width: each row says whether its positions are
    the default cell width's bit for bit.
    """
    n = _pick(size, 5_000, 100_000)
    repeat = _pick(size, 1, 3)
    rows = []
    for s in (0.0, 0.4):
        stream = _sphere_stream(s, seed=2)
        rmax = stream.psd.rmax
        x, y, r, theta = stream.take(0, n)
        sphere_kernel_seconds(x[:500], y[:500], r[:500], theta[:500], SPHERE_BOX)
        reference = sphere_kernel_seconds(x, y, r, theta, SPHERE_BOX)[2]
        for factor in CELL_FACTORS:
            cw = factor * 2.0 * rmax
            best, _, xyz = min(
                (
                    sphere_kernel_seconds(x, y, r, theta, SPHERE_BOX, cell_width=cw)
                    for _ in range(repeat)
                ),
                key=lambda item: item[0],
            )
            rows.append({"s": s, "spheres": n, "cell_dmax": factor,
                         "cells_per_side": max(1, int(SPHERE_BOX // cw)), "seconds": best,
                         "spheres_per_second": n / best, "us_per_sphere": 1e6 * best / n,
                         "same_pack": bool(np.array_equal(xyz, reference))})  # fmt: skip
    summary = {"box": SPHERE_BOX, "default_cell_dmax": 1.0,
               "all_packs_equal": all(row["same_pack"] for row in rows)}  # fmt: skip
    return BenchResult("cells3d", size, rows, summary)


#: Run in a fresh process: the first sphere deposition after a fresh install.
FIRST_RUN_3D_CODE = (
    "import porepack; porepack.simulate(mu=1.0, sigma=0.2, width=20.0, height=10.0, seed=0, dim=3)"
)

#: As `_COMPILE_PROBE`, for the sphere kernel.
_COMPILE_PROBE_3D = """
from numba.core import event
import porepack
with event.install_recorder("numba:compile") as recorder:
    porepack.simulate(mu=1.0, sigma=0.2, width=20.0, height=10.0, seed=0, dim=3)
starts = {}
for stamp, ev in recorder.buffer:
    func = ev.data["dispatcher"].py_func
    name = func.__module__ + "." + func.__qualname__
    if ev.is_start:
        starts[name] = stamp
    elif name.startswith("porepack."):
        print(name, stamp - starts[name])
"""


def python_seconds(code: str, numba_cache: Path) -> float:
    """Wall seconds of ``python -c code`` in a fresh process with the given numba cache
    folder (an empty one: the first run after a fresh install)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(numba_cache))
    env.pop("NUMBA_DISABLE_JIT", None)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, stdout=subprocess.DEVNULL, env=env)
    return time.perf_counter() - start


def first_run3d(size: str) -> BenchResult:
    """Seconds of the first sphere deposition after a fresh install, and of the next.

    As `first_run`, with `FIRST_RUN_3D_CODE` (``porepack.simulate(..., dim=3)`` of about
    a thousand spheres) in place of the command: cold on an empty numba cache, then warm.
    """
    runs = _pick(size, 1, 3)
    rows: list[dict[str, Any]] = []
    for k in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            cache = Path(tmp) / "numba-cache"
            cold = python_seconds(FIRST_RUN_3D_CODE, cache)
            warm = python_seconds(FIRST_RUN_3D_CODE, cache)
        rows.append({"run": k, "cold_seconds": cold, "warm_seconds": warm,
                     "compile_seconds": cold - warm})  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp)
        env.pop("NUMBA_DISABLE_JIT", None)
        out = subprocess.run([sys.executable, "-c", _COMPILE_PROBE_3D], env=env, check=True,
                             capture_output=True, text=True).stdout  # fmt: skip
    compiled = [
        {"function": name, "seconds_with_callees": float(sec)}
        for name, sec in (line.split() for line in out.splitlines() if line.strip())
    ]
    best_cold = min(r["cold_seconds"] for r in rows)
    best_warm = min(r["warm_seconds"] for r in rows)
    summary = {"command": f"python -c {FIRST_RUN_3D_CODE!r}",
               "title": "First sphere deposition after a fresh install",
               "best_cold_seconds": best_cold, "best_warm_seconds": best_warm,
               "compile_seconds": best_cold - best_warm, "runs": runs,
               "compiled_functions": len(compiled), "target_seconds": 5.0}  # fmt: skip
    return BenchResult("first-run3d", size, rows, summary, {"compile": compiled})


PARTS: dict[str, Callable[[str], BenchResult]] = {
    "native": native,
    "error": error,
    "window": window,
    "engine": engine,
    "polygon": polygon,
    "sweep": sweep,
    "first-run": first_run,
    "native3d": native3d,
    "cells3d": cells3d,
    "first-run3d": first_run3d,
}


def run_part(part: str, size: str = "quick") -> BenchResult:
    """Run one part of the study at the given size."""
    if part not in PARTS:
        raise InputError(f"unknown benchmark part {part!r}; use one of {', '.join(PARTS)}")
    if size not in SIZES:
        raise InputError(f"unknown size {size!r}; use one of {', '.join(SIZES)}")
    return PARTS[part](size)
