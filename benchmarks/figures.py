"""Figures of the benchmark study (`benchmarks.parts`): run time against error, log-log,
Pareto fronts marked."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.harness import BenchResult
from porepack.viz.pack import new_figure, save_figure

__all__ = ["plot_result"]


def _native(res: BenchResult, fig: Any) -> None:
    left, right = fig.subplots(1, 2)
    rows = [r for r in res.rows if r["scan"] == "disks"]
    n = np.array([r["disks"] for r in rows])
    left.loglog(n, [r["disks_per_second"] for r in rows], "o-")
    left.axhline(1e6, color="gray", linestyle="--", label="target 10^6 disks/s")
    left.set_xlabel("disks deposited")
    left.set_ylabel("disks per second (one core)")
    left.set_title("Native kernel: throughput against pack size")
    left.legend(fontsize="small")
    rows = [r for r in res.rows if r["scan"] == "s"]
    right.plot([r["s"] for r in rows], [r["disks_per_second"] for r in rows], "o-")
    twin = right.twinx()
    twin.plot([r["s"] for r in rows], [r["events_mean"] for r in rows], "s--", color="tab:red")
    twin.set_ylabel("events per disk (mean)", color="tab:red")
    right.set_xlabel("s = sigma / mu")
    right.set_ylabel("disks per second")
    right.set_title(f"Against sigma/mu ({rows[0]['disks']:,} disks)")


def _error(res: BenchResult, fig: Any) -> None:
    ax = fig.add_subplot()
    for s, fit in res.summary["fits"].items():
        sel = [r for r in res.rows if str(r["s"]) == s]
        area = np.array([r["window_area_d2"] for r in sel])
        (line,) = ax.loglog(area, [r["porosity_std"] for r in sel], "o", label=f"s = {s}")
        grid = np.geomspace(area.min() / 2, area.max() * 30, 50)
        model = np.exp(fit["intercept"]) * grid ** fit["loglog_slope"]
        ax.loglog(grid, model, "-", color=line.get_color(), alpha=0.6)
    for target in (0.01, 0.005, 0.002, 0.001):
        ax.axhline(target, color="gray", linestyle=":", linewidth=0.8)
        ax.text(ax.get_xlim()[0], target, f" {target}", va="bottom", fontsize="x-small")
    ax.set_xlabel("bulk window area (mean diameters squared)")
    ax.set_ylabel("standard deviation of porosity over seeds")
    ax.set_title("Statistical error of one pack: power-law fits k area^slope (lines)")
    ax.legend(fontsize="small")


def _window(res: BenchResult, fig: Any) -> None:
    top_row = fig.subplots(2, 2, sharex="col")
    for col, edge, label, default in (
        (0, "floor", "offset above the floor (largest diameters)", 2.0),
        (1, "top", "offset below the lowest point of the top (largest diameters)", 1.0),
    ):
        sel = [r for r in res.rows if r["edge"] == edge]
        k = [r["offset_dmax"] for r in sel]
        ax = top_row[0][col]
        ax.errorbar(k, [r["slab_excess"] for r in sel], yerr=[r["slab_excess_sem"] for r in sel],
                    fmt="o-", ms=3)  # fmt: skip
        ax.set_ylabel("slab porosity - bulk")
        ax.set_title(f"slabs d_max/4 thick, {edge}")
        ax = top_row[1][col]
        ax.errorbar(k, [r["window_bias"] for r in sel], yerr=[r["window_bias_sem"] for r in sel],
                    fmt="o-", ms=3)  # fmt: skip
        ax.set_ylabel("window porosity - bulk")
        ax.set_xlabel(label)
        for ax in (top_row[0][col], top_row[1][col]):
            ax.axvline(default, color="tab:red", linestyle="--", label="default")
            ax.axhline(0.0, color="gray", linewidth=0.8)
            ax.legend(fontsize="x-small")
    fig.suptitle("Window bias: the floor layer and the rough top (other edge at its default)")


def _engine(res: BenchResult, fig: Any) -> None:
    ax = fig.add_subplot()
    cost = np.array([r["us_per_disk"] for r in res.rows])
    err = np.array([max(abs(r["difference_mean"]), 1e-6) for r in res.rows])
    front = np.array([r["pareto_within_noise"] for r in res.rows])
    unsettled = np.array([r["unsettled"] > 0 for r in res.rows])
    off = ~front & ~unsettled
    ax.loglog(cost[off], err[off], "o", color="tab:gray", label="dominated (beyond noise)")
    ax.loglog(cost[unsettled], err[unsettled], "x", color="tab:gray", label="unsettled disks")
    order = np.argsort(cost[front])
    ax.loglog(cost[front][order], err[front][order], "o-", color="tab:blue",
              label="Pareto front (within noise)")  # fmt: skip
    ax.loglog(cost[:1], err[:1], "*", ms=16, color="tab:red", label="default")
    for r, c, e in zip(res.rows, cost, err, strict=True):
        text = "default" if r["parameter"] == "default" else f"{r['parameter']}={r['value']:g}"
        ax.annotate(text, (c, e), fontsize="x-small", xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("pymunk time per disk (microseconds)")
    ax.set_ylabel("|mean porosity difference to the rule|")
    ax.set_title(f"pymunk replay: cost against agreement ({res.summary['seeds']} seeds each)")
    ax.legend(fontsize="small")


def _polygon(res: BenchResult, fig: Any) -> None:
    left, right = fig.subplots(1, 2)
    q = np.array([r["quad_segs"] for r in res.rows])
    left.loglog(q, [abs(r["error"]) for r in res.rows], "o-", label="measured |error|")
    left.loglog(q, [r["predicted_error"] for r in res.rows], "--", label="(1 - phi)(1 - factor)")
    dq = res.summary["default_quad_segs"]
    left.axvline(dq, color="tab:red", linestyle=":", label=f"default q = {dq}")
    left.set_xlabel("segments per quarter circle q")
    left.set_ylabel("|union porosity - exact|")
    left.legend(fontsize="small")
    right.loglog([r["seconds"] for r in res.rows], [abs(r["error"]) for r in res.rows], "o-")
    for r in res.rows:
        right.annotate(str(r["quad_segs"]), (r["seconds"], abs(r["error"])), fontsize="x-small")
    right.set_xlabel("seconds for the union area")
    right.set_ylabel("|union porosity - exact|")
    fig.suptitle(f"shapely polygon resolution ({res.summary['disks']} disks)")


def _sweep(res: BenchResult, fig: Any) -> None:
    left, right = fig.subplots(1, 2)
    rows = [r for r in res.rows if r["kind"] == "repeats"]
    k = np.array([r["repeats"] for r in rows])
    for name in ("a", "b", "c"):
        (line,) = left.loglog(k, [r[f"se_{name}"] for r in rows], "o-", label=f"std err of {name}")
        left.loglog(k, rows[0][f"se_{name}"] / np.sqrt(k), ":", color=line.get_color())
    left.set_xlabel("repeats per combination")
    left.set_ylabel("standard error (dotted: 1/sqrt(repeats))")
    left.legend(fontsize="small")
    left.set_title("Fitted coefficients against repeats")
    wall = [r for r in res.rows if r["kind"] == "wall"]
    right.bar([str(r["workers"]) for r in wall], [r["best_seconds"] for r in wall])
    right.axhline(1.0, color="tab:red", linestyle="--", label="target 1 s")
    right.set_xlabel("worker processes")
    right.set_ylabel("wall seconds, porepack sweep --preset paper")
    right.legend(fontsize="small")


def _first_run(res: BenchResult, fig: Any) -> None:
    left, right = fig.subplots(1, 2, width_ratios=(1, 2))
    summary = res.summary
    left.bar(["empty cache", "cache filled"],
             [summary["best_cold_seconds"], summary["best_warm_seconds"]])  # fmt: skip
    left.set_ylabel("wall seconds (best of runs)")
    left.set_title(summary.get("title", "First porepack simulate after a fresh install"))
    compiled = sorted(res.tables["compile"], key=lambda r: r["seconds_with_callees"])
    names = [r["function"].removeprefix("porepack.") for r in compiled]
    right.barh(names, [r["seconds_with_callees"] for r in compiled])
    right.set_xlabel("compile seconds, including the functions called")
    right.set_title("What numba compiles")
    right.tick_params(axis="y", labelsize="small")


def _native3d(res: BenchResult, fig: Any) -> None:
    left, right = fig.subplots(1, 2)
    targets = {0.0: 500_000, 0.4: 250_000}
    for s, colour in ((0.0, "tab:blue"), (0.4, "tab:orange")):
        rows = [r for r in res.rows if r["s"] == s]
        n = [r["spheres"] for r in rows]
        left.loglog(n, [r["spheres_per_second"] for r in rows], "o-", color=colour,
                    label=f"sigma/mu = {s:g}")  # fmt: skip
        left.axhline(targets[s], color=colour, linestyle="--", linewidth=0.8,
                     label=f"target {targets[s]:,}")  # fmt: skip
        right.semilogx(n, [r["peak_working_bytes_per_sphere"] for r in rows], "o-",
                       color=colour, label=f"sigma/mu = {s:g}")  # fmt: skip
    left.set_xlabel("spheres deposited")
    left.set_ylabel("spheres per second (one core)")
    left.set_title("Sphere kernel: throughput against pack size")
    left.legend(fontsize="small")
    right.axhline(200, color="gray", linestyle="--", label="target 200")
    right.set_xlabel("spheres deposited")
    right.set_ylabel("peak working bytes per sphere beyond the outputs")
    right.set_title("Working memory")
    right.legend(fontsize="small")


def _cells3d(res: BenchResult, fig: Any) -> None:
    ax = fig.add_subplot()
    for s in sorted({r["s"] for r in res.rows}):
        rows = [r for r in res.rows if r["s"] == s]
        ax.plot([r["cell_dmax"] for r in rows], [r["spheres_per_second"] for r in rows], "o-",
                label=f"sigma/mu = {s:g}")  # fmt: skip
    ax.axvline(1.0, color="gray", linestyle="--", label="default (one largest diameter)")
    ax.set_xlabel("cell width / largest diameter")
    ax.set_ylabel("spheres per second (one core)")
    ax.set_title(f"Sphere kernel against the cell width ({res.rows[0]['spheres']:,} spheres)")
    ax.legend(fontsize="small")


_PLOTS: dict[str, tuple[Callable[[BenchResult, Any], None], tuple[float, float]]] = {
    "native": (_native, (12.0, 4.5)),
    "error": (_error, (8.0, 6.0)),
    "window": (_window, (12.0, 4.5)),
    "engine": (_engine, (8.0, 6.0)),
    "polygon": (_polygon, (12.0, 4.5)),
    "sweep": (_sweep, (12.0, 4.5)),
    "first-run": (_first_run, (12.0, 4.5)),
    "native3d": (_native3d, (12.0, 4.5)),
    "cells3d": (_cells3d, (8.0, 5.0)),
    "first-run3d": (_first_run, (12.0, 4.5)),
}


def plot_result(res: BenchResult, path: Path) -> Path:
    """Draw the figure of one benchmark part to ``path`` (PNG or SVG)."""
    draw, size = _PLOTS[res.part]
    fig = new_figure(*size)
    draw(res, fig)
    return save_figure(fig, path)
