"""The study's figures: porosity against sigma/mu and mu, the boundary effect, profiles,
and a study of spheres beside a study of disks (`dimensions`).

Every function writes one figure as PNG and SVG (``stem.png``, ``stem.svg``) and returns
the paths. matplotlib is imported inside the functions only (through `porepack.viz.pack`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from porepack.errors import InputError
from porepack.measure import default_window, porosity, porosity_profile
from porepack.study import fit as pfit
from porepack.viz.pack import draw_packing, new_figure, save_figure

__all__ = [
    "S_BINS",
    "boundary_effect",
    "dimensions",
    "porosity_against_mu",
    "porosity_against_s",
    "porosity_profiles",
]

#: Centres of the s classes of `porosity_against_mu` (each +- half the spacing, 0.025).
S_BINS: tuple[float, ...] = (0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30)


def _save(fig: Any, stem: Path) -> list[Path]:
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    return [save_figure(fig, stem.with_suffix(ext)) for ext in (".png", ".svg")]


def _columns(rows: Sequence[dict[str, Any]], boundary: str) -> dict[str, np.ndarray]:
    rows = [r for r in rows if r.get("boundary", "periodic") == boundary]
    if len(rows) < 4:
        raise InputError(
            f"the sweep has {len(rows)} {boundary} scenes; a figure with a fit needs at least 4"
        )
    mu = np.array([r["mu"] for r in rows], dtype=float)
    sigma = np.array([r["sigma"] for r in rows], dtype=float)
    phi = np.array([r["porosity"] for r in rows], dtype=float)
    return {"mu": mu, "sigma": sigma, "s": sigma / mu, "phi": phi}


def porosity_against_s(
    rows: Sequence[dict[str, Any]], stem: Path, *, boundary: str = "periodic", dim: int = 2
) -> list[Path]:
    """Porosity against s = sigma/mu: scenes coloured by mu, the fit and its 95% band,
    the note's parabola; replicate means with their standard deviation when repeated.

    For spheres (``dim=3``) the note's (2D) parabola gives way to the literature's
    packing fraction of equal spheres, and a right axis reads the packing fraction."""
    c = _columns(rows, boundary)
    fit = pfit.fit_quadratic(c["s"], c["phi"])
    s_max = max(pfit.S_RANGE[1], float(c["s"].max()))
    grid = np.linspace(0.0, s_max, 300)
    lo, hi = pfit.confidence_band(fit, grid)
    note = np.asarray(pfit.NOTE_COEFFICIENTS)

    fig = new_figure(8.0, 5.5)
    ax = fig.add_subplot()
    means = pfit.replicate_means(c["mu"], c["sigma"], c["phi"])
    repeated = means["n"].max() > 1
    points = ax.scatter(
        c["s"], c["phi"], c=c["mu"], cmap="viridis", s=10 if repeated else 18,
        alpha=0.45 if repeated else 0.9, linewidths=0, label="one pack",
    )  # fmt: skip
    fig.colorbar(points, ax=ax, label="mu (mean radius)")
    if repeated:
        ax.errorbar(
            means["s"], means["mean"], yerr=means["std"], fmt="o", ms=3, color="black",
            elinewidth=0.6, capsize=1.5, label=f"mean of {means['n'].max()} repeats +- std",
        )  # fmt: skip
    a, b, cc = fit.coef
    ax.fill_between(grid, lo, hi, color="tab:blue", alpha=0.25, label="95% band of the fit")
    ax.plot(
        grid, fit(grid), color="tab:blue",
        label=f"fit: {a:.4f} s² + {b:.4f} s + {cc:.4f} (R² = {fit.r2:.3f})",
    )  # fmt: skip
    if dim == 2:
        ax.plot(
            grid, np.column_stack([grid**2, grid, np.ones_like(grid)]) @ note, "--",
            color="tab:red", label=f"note: {note[0]:.4f} s² + {note[1]:.5f} s + {note[2]:.4f}",
        )  # fmt: skip
    else:
        ref, err = pfit.EQUAL_SPHERES_FRACTION
        ax.errorbar(
            [0.0], [1.0 - ref], yerr=[err], fmt="s", ms=6, color="tab:red", capsize=4,
            label=f"equal spheres, literature: packing fraction {ref} ± {err}",
        )  # fmt: skip
        ax.secondary_yaxis("right", functions=(lambda v: 1.0 - v, lambda v: 1.0 - v)).set_ylabel(
            "packing fraction (1 - porosity)"
        )
    kind = "sphere" if dim == 3 else boundary
    ax.set_xlabel("s = sigma / mu")
    ax.set_ylabel("bulk porosity")
    ax.set_title(f"Porosity against relative spread ({c['s'].size} {kind} packs)")
    ax.legend(fontsize="small", loc="lower center")
    ax.grid(alpha=0.3)
    return _save(fig, stem)


def porosity_against_mu(
    rows: Sequence[dict[str, Any]], stem: Path, *, boundary: str = "periodic"
) -> list[Path]:
    """Porosity against mu at fixed s (classes of s), and the fit residuals against mu.

    If porosity depends on s alone, each class is flat in mu and the residuals show no
    trend; the right panel states the residuals' slope with its 95% interval.
    """
    c = _columns(rows, boundary)
    fit = pfit.fit_quadratic(c["s"], c["phi"])
    dep = pfit.mu_dependence(c["mu"], fit.residuals)

    fig = new_figure(12.0, 5.0)
    left, right = fig.subplots(1, 2)
    half = 0.5 * (S_BINS[1] - S_BINS[0])
    from matplotlib import colormaps

    colors = iter(colormaps["plasma"](np.linspace(0.0, 0.85, len(S_BINS))))
    for centre in S_BINS:
        color = next(colors)
        sel = np.abs(c["s"] - centre) <= half * (1.0 if centre > 0 else 1e-9)
        if sel.sum() < 2:
            continue
        mu, phi = c["mu"][sel], c["phi"][sel]
        order = np.argsort(mu)
        label = f"s = {centre:.2f}" + (" (exact)" if centre == 0 else f" +- {half:.3f}")
        left.plot(mu[order], phi[order], "o", ms=3, color=color, alpha=0.7, label=label)
        if np.unique(mu).size >= 3:
            k, d = np.polyfit(mu, phi, 1)
            left.plot(mu[order], k * mu[order] + d, "-", color=color)
    left.set_xlabel("mu (mean radius)")
    left.set_ylabel("bulk porosity")
    left.set_title("Porosity against mu in classes of s")
    if left.get_legend_handles_labels()[0]:  # no class with two packs: nothing to label
        left.legend(fontsize="x-small", ncols=2)
    left.grid(alpha=0.3)

    right.scatter(c["mu"], fit.residuals, c=c["s"], cmap="plasma", s=10, linewidths=0)
    if dep.get("slope") is not None:
        grid = np.linspace(c["mu"].min(), c["mu"].max(), 2)
        mid = 0.5 * (grid[0] + grid[1])
        right.plot(grid, dep["slope"] * (grid - mid) + np.mean(fit.residuals), "k-")
        lo, hi = dep["ci95"]
        right.set_title(
            f"Fit residuals against mu: slope {dep['slope']:.1e} per unit mu\n"
            f"(95% CI [{lo:.1e}, {hi:.1e}], p = {dep['p_value']:.2f})",
            fontsize="medium",
        )
    right.axhline(0.0, color="gray", linewidth=0.8)
    right.set_xlabel("mu (mean radius)")
    right.set_ylabel("porosity - fit(s)")
    right.grid(alpha=0.3)
    return _save(fig, stem)


def boundary_effect(
    *, mu: float, sigma: float, width: float, height: float, seed: int, stem: Path
) -> list[Path]:
    """The same stream with walls and with periodic boundaries, and the porosity near
    the walls: porosity in vertical slices of the bulk window against x."""
    from porepack.domain import Strip
    from porepack.engines.native.deposition import deposit_stream
    from porepack.measure.exact import column_profile
    from porepack.psd import make_psd
    from porepack.stream import ParticleStream
    from porepack.study.compare import common_window

    psd = make_psd("weighted-normal", mu, sigma)
    packs = {
        b: deposit_stream(ParticleStream(seed, psd, Strip(width, b)), height=height)
        for b in ("periodic", "walls")
    }
    window = common_window(packs["periodic"], packs["walls"])

    fig = new_figure(13.0, 9.0)
    grid = fig.add_gridspec(2, 2, height_ratios=[3, 2])
    for k, (b, p) in enumerate(packs.items()):
        ax = fig.add_subplot(grid[0, k])
        phi = porosity(p, window)
        draw_packing(ax, p, window=window, porosity=phi, colorbar=False)
        ax.set_title(f"{b}: {p.n} disks, porosity {phi:.4f}")
    ax = fig.add_subplot(grid[1, :])
    slice_width = 2.0 * mu
    for b, p in packs.items():
        edges, slices = column_profile(
            p.x, p.y, p.r, p.width, window, slice_width, periodic=b == "periodic"
        )
        centres = 0.5 * (edges[:-1] + edges[1:])
        ax.plot(centres, slices, marker=".", ms=3, label=f"{b} (bulk {porosity(p, window):.4f})")
    ax.set_xlabel("x")
    ax.set_ylabel(f"porosity in slices {slice_width:g} wide")
    ax.set_title(
        f"Porosity across the strip in the window [{window[0]:.0f}, {window[1]:.0f}] "
        f"(mu = {mu:g}, sigma = {sigma:g}, seed {seed})"
    )
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    return _save(fig, stem)


def porosity_profiles(
    *,
    mu: float,
    s_values: Sequence[float],
    width: float,
    height: float,
    seed: int,
    stem: Path,
    dim: int = 2,
) -> list[Path]:
    """Porosity in horizontal slices against height for a few PSDs: floor layer, bulk,
    rough top, with each pack's default window marked (disks, or spheres with
    ``dim=3`` in the box of side ``width``)."""
    from porepack.engines.native.deposition import simulate

    fig = new_figure(8.0, 6.0)
    ax = fig.add_subplot()
    for s in s_values:
        p = simulate(mu=mu, sigma=s * mu, width=width, height=height, seed=seed, dim=dim)
        edges, phi = porosity_profile(p, mu / 2.0)
        centres = 0.5 * (edges[:-1] + edges[1:])
        (line,) = ax.plot(phi, centres / (2 * mu), label=f"s = {s:g} (bulk {porosity(p):.4f})")
        for bound in default_window(p):
            ax.axhline(bound / (2 * mu), color=line.get_color(), linestyle=":", linewidth=0.8)
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel(f"porosity in slices of thickness {mu / 2:g} (mu / 2)")
    ax.set_ylabel("height / mean diameter (2 mu)")
    kind = "Porosity profiles of spheres" if dim == 3 else "Porosity profiles"
    ax.set_title(f"{kind}, mu = {mu:g} (dotted: default windows)")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    return _save(fig, stem)


def dimensions(
    spheres: Sequence[dict[str, Any]], disks: Sequence[dict[str, Any]], stem: Path
) -> list[Path]:
    """A study of spheres beside a study of disks: porosity against s with each fit and
    its 95% band (volume porosity left, areal porosity middle), and the packing fraction
    relative to equal particles, ``f(s) / f(0) - 1`` of both fits, on one axis (right)."""
    studies = {"spheres (3D)": _columns(spheres, "periodic"),
               "disks (2D)": _columns(disks, "periodic")}  # fmt: skip
    fig = new_figure(15.0, 4.8)
    axes = fig.subplots(1, 3)
    colors = {"spheres (3D)": "tab:blue", "disks (2D)": "tab:orange"}
    for ax, (name, c) in zip(axes[:2], studies.items(), strict=True):
        fit = pfit.fit_quadratic(c["s"], c["phi"])
        grid = np.linspace(0.0, float(c["s"].max()), 300)
        lo, hi = pfit.confidence_band(fit, grid)
        ax.scatter(c["s"], c["phi"], s=8, color=colors[name], alpha=0.5, linewidths=0)
        ax.fill_between(grid, lo, hi, color=colors[name], alpha=0.25, label="95% band")
        a, b, cc = fit.coef
        ax.plot(grid, fit(grid), color=colors[name],
                label=f"{a:.3f} s² + {b:.4f} s + {cc:.4f}")  # fmt: skip
        ax.set_title(f"{name}: {c['s'].size} packs")
        ax.set_xlabel("s = sigma / mu")
        ax.set_ylabel("bulk porosity")
        ax.legend(fontsize="small")
        ax.grid(alpha=0.3)
    ax = axes[2]
    for name, c in studies.items():
        fit = pfit.fit_quadratic(c["s"], c["phi"])
        grid = np.linspace(0.0, float(c["s"].max()), 300)
        lo, hi = pfit.confidence_band(fit, grid)
        f0 = 1.0 - fit(0.0)[0]
        ax.plot(grid, (1.0 - fit(grid)) / f0 - 1.0, color=colors[name], label=name)
        ax.fill_between(grid, (1.0 - hi) / f0 - 1.0, (1.0 - lo) / f0 - 1.0,
                        color=colors[name], alpha=0.2)  # fmt: skip
    ax.axhline(0.0, color="gray", linewidth=0.8)
    ax.set_xlabel("s = sigma / mu")
    ax.set_ylabel("packing fraction / its value at s = 0  - 1")
    ax.set_title("Packing fraction relative to equal particles (fits)")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    return _save(fig, stem)
