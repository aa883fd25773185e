"""The statistical error of bulk porosity against the size of the domain, in 2D or 3D.

The spread of the bulk porosity over independent streams (seeds) is the error of a single
pack. `spread_against_size` measures it for a grid of domains given in mean diameters
(``d = 2 mu``): strips of width x height for disks (``dim=2``), square periodic boxes of
side x height for spheres (``dim=3``), each pack measured in its default bulk window.
`fit_power_laws` fits ``std = k V^slope`` per PSD, ``V`` the window's size in mean
diameters (an area in 2D, a volume in 3D; slope -1/2 when parts of the window a few
diameters apart are independent), and `needed_domain` inverts the fit: the domain that
reaches a target error at a given height, with its cost.

`error` is the benchmark part for spheres (``porepack.study.bench.BenchResult``, sizes
``"quick"`` and ``"full"``); ``benchmarks/bench_error3d.py`` runs it and writes the table
of ``docs/benchmarks.md``, section "Spheres (3D)".
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from porepack.checks import check_integer
from porepack.errors import InputError
from porepack.measure import default_window, porosity
from porepack.study.bench import BenchResult

__all__ = [
    "S_VALUES_3D",
    "error",
    "fit_power_laws",
    "needed_domain",
    "spread_against_size",
]

#: The PSDs (sigma/mu) of the 3D error study.
S_VALUES_3D: tuple[float, ...] = (0.0, 0.2, 0.4)
#: Targets of the porosity error the study answers for.
TARGETS: tuple[float, ...] = (0.005, 0.002, 0.001)


def spread_against_size(
    *,
    s_values: Sequence[float],
    sides: Sequence[float],
    heights: Sequence[float],
    seeds: int,
    mu: float = 30.0,
    dim: int = 3,
    law: str = "weighted-normal",
) -> list[dict[str, Any]]:
    """Mean and standard deviation of the bulk porosity over ``seeds`` streams per domain.

    Parameters
    ----------
    s_values : sequence of float
        sigma/mu of the PSDs.
    sides, heights : sequence of float
        Domain width (the box side in 3D) and target height, in mean diameters ``2 mu``.
    seeds : int
        Streams per domain and PSD (seeds ``0 .. seeds-1``), at least 2.
    mu : float
        Mean radius.
    dim : {2, 3}
        Disks on a periodic strip, or spheres in a periodic box.

    Returns
    -------
    list of dict
        One row per (s, side, height): the porosity's mean and std, the window's
        thickness (in d) and size (d^2 or d^3), the particles and seconds per pack.
    """
    from porepack.engines.native.deposition import simulate

    seeds = check_integer("seeds", seeds, low=2)
    d = 2.0 * mu
    rows = []
    for s in s_values:
        for side in sides:
            for height in heights:
                phis, secs, counts, thick = [], [], [], []
                for seed in range(seeds):
                    start = time.perf_counter()
                    p = simulate(mu=mu, sigma=s * mu, width=side * d, height=height * d,
                                 seed=seed, law=law, dim=dim)  # fmt: skip
                    window = default_window(p)
                    phis.append(porosity(p, window))
                    secs.append(time.perf_counter() - start)
                    counts.append(p.n)
                    thick.append((window[1] - window[0]) / d)
                t = float(np.mean(thick))
                rows.append({"dim": dim, "s": float(s), "side_d": float(side),
                             "height_d": float(height), "seeds": seeds,
                             "porosity_mean": float(np.mean(phis)),
                             "porosity_std": float(np.std(phis, ddof=1)),
                             "window_thickness_d": t,
                             "window_size_d": t * side ** (dim - 1),
                             "particles": float(np.mean(counts)),
                             "seconds_per_pack": float(np.mean(secs))})  # fmt: skip
    return rows


def fit_power_laws(rows: Sequence[dict[str, Any]]) -> dict[str, dict[str, float]]:
    """``log std = intercept + slope log V`` per PSD (key ``str(s)``), with the cost rates.

    Besides the slope and intercept: ``k_at_slope_minus_half`` (the prefactor if the
    slope were exactly -1/2), ``particles_per_d`` (particles per unit of ``side^(dim-1)
    height``, in mean diameters) and ``us_per_particle``.
    """
    fits: dict[str, dict[str, float]] = {}
    for s in sorted({row["s"] for row in rows}):
        sel = [row for row in rows if row["s"] == s]
        if len({row["window_size_d"] for row in sel}) < 2:
            raise InputError(f"s = {s:g}: a power law needs at least 2 domain sizes")
        size = np.array([row["window_size_d"] for row in sel])
        std = np.array([row["porosity_std"] for row in sel])
        slope, icpt = np.polyfit(np.log(size), np.log(std), 1)
        dim = int(sel[0]["dim"])
        volume = np.array([row["side_d"] ** (dim - 1) * row["height_d"] for row in sel])
        fits[str(s)] = {
            "loglog_slope": float(slope),
            "intercept": float(icpt),
            "k_at_slope_minus_half": float(np.exp(np.mean(np.log(std) + 0.5 * np.log(size)))),
            "particles_per_d": float(
                np.mean(np.array([row["particles"] for row in sel]) / volume)
            ),
            "us_per_particle": float(
                np.mean([1e6 * row["seconds_per_pack"] / row["particles"] for row in sel])
            ),
        }
    return fits


def needed_domain(
    rows: Sequence[dict[str, Any]],
    fits: dict[str, dict[str, float]],
    *,
    height: float,
    targets: Sequence[float] = TARGETS,
) -> list[dict[str, Any]]:
    """The side (in d) at target height ``height`` that gives each target error, and its
    cost, from the fitted power laws and the window thickness measured at that height.

    ``height`` must be one of the measured heights; where the error does not fall with
    the size over the measured range (slope above -0.2) the answer is None.
    """
    out = []
    for key, fit in fits.items():
        s = float(key)
        sel = [row for row in rows if row["s"] == s and row["height_d"] == height]
        if not sel:
            raise InputError(f"height {height:g} d was not measured for s = {s:g}")
        dim = int(sel[0]["dim"])
        thickness = float(np.mean([row["window_thickness_d"] for row in sel]))
        for target in targets:
            row: dict[str, Any] = {"s": s, "height_d": height, "target_std": target,
                                   "window_thickness_d": thickness, "side_d": None,
                                   "particles": None, "seconds_per_pack": None}  # fmt: skip
            if fit["loglog_slope"] <= -0.2:
                size = math.exp((math.log(target) - fit["intercept"]) / fit["loglog_slope"])
                side = (size / thickness) ** (1.0 / (dim - 1))
                n = fit["particles_per_d"] * side ** (dim - 1) * height
                row.update(
                    side_d=side, particles=n, seconds_per_pack=n * fit["us_per_particle"] * 1e-6
                )
            out.append(row)
    return out


def error(size: str) -> BenchResult:
    """The 3D error study: porosity std over seeds against the box side and height.

    ``"full"``: 30 seeds, sides 8, 12, 16, 24 and heights 16, 24, 32 mean diameters,
    s = 0, 0.2, 0.4, mu = 30; ``"quick"``: 6 seeds, sides 8, 12, heights 16, 24.
    """
    if size not in ("quick", "full"):
        raise InputError(f"unknown size {size!r}; use one of quick, full")
    full = size == "full"
    seeds = 30 if full else 6
    sides = (8.0, 12.0, 16.0, 24.0) if full else (8.0, 12.0)
    heights = (16.0, 24.0, 32.0) if full else (16.0, 24.0)
    mu = 30.0
    # load the kernels before the clock of the first pack starts
    spread_against_size(s_values=(0.2,), sides=(8.0,), heights=(16.0,), seeds=2, mu=mu)
    rows = spread_against_size(
        s_values=S_VALUES_3D, sides=sides, heights=heights, seeds=seeds, mu=mu, dim=3
    )
    fits = fit_power_laws(rows)
    need = [item for height in heights for item in needed_domain(rows, fits, height=height)]
    return BenchResult("error3d", size, rows, {"fits": fits, "mu": mu, "dim": 3},
                       {"needed": need})  # fmt: skip
