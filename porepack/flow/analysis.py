"""`analyze`: the pore structure and permeability of the bulk window of a pack of spheres.

The window is voxelised periodically (`porepack.measure.voxels.voxelize`) at
``resolution`` voxels per mean radius; beside the voxel values stand the exact porosity
and specific surface of the spheres themselves. Permeability in each requested direction
comes from the direct lattice Boltzmann solve (`porepack.flow.lbm`) and from the SNOW2
network (`porepack.flow.network`), each compared with Kozeny-Carman on the Sauter mean
diameter; tortuosity and formation factor from PoreSpy's ``tortuosity_fd``; the pore-size
distribution from local thickness. Design and biases: docs/flow-design.md.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Final

import numpy as np

from porepack.errors import InputError
from porepack.flow.connectivity import check_open
from porepack.flow.geometry import (
    kozeny_carman,
    packing_specific_surface,
    sauter_diameter,
    voxel_specific_surface,
)
from porepack.flow.lbm import AXES, LBMResult, LBMSettings, slab_permeability
from porepack.flow.network import NetworkResult, network_permeability
from porepack.flow.structure import PoreSizes, Tortuosity, pore_sizes, tortuosity
from porepack.measure.raster import Window
from porepack.measure.voxels import Voxels, voxelize
from porepack.packing import Packing
from porepack.psd.sedimentology import LENGTH_IN_MM

__all__ = [
    "DARCY",
    "DEFAULT_RESOLUTION",
    "MIN_RESOLUTION",
    "SOLVERS",
    "AnalysisConfig",
    "FlowAnalysis",
    "analyze",
    "in_square_metres",
    "parse_directions",
    "resolution_series",
]

#: One darcy in m^2.
DARCY: Final[float] = 9.869233e-13


def in_square_metres(k: float | None, unit: str | None) -> float | None:
    """A permeability ``k`` in ``unit**2`` (a key of
    `porepack.psd.sedimentology.LENGTH_IN_MM`) in m^2; None without a unit or a value.

    Examples
    --------
    >>> in_square_metres(2.0, "mm"), in_square_metres(2.0, None)
    (2e-06, None)
    """
    if k is None or unit is None:
        return None
    metres = LENGTH_IN_MM[unit] / 1000.0
    return k * metres * metres


#: Voxels per mean radius below which `analyze` refuses to solve (docs/flow-design.md).
MIN_RESOLUTION: Final[float] = 4.0
#: The default resolution, chosen from the error-against-cost table (docs/benchmarks.md).
DEFAULT_RESOLUTION: Final[float] = 8.0
#: The permeability routes.
SOLVERS: Final[tuple[str, ...]] = ("lbm", "network")


def parse_directions(text: str) -> tuple[int, ...]:
    """Axes of a direction string such as ``"xz"`` (each of x, y, z at most once).

    Examples
    --------
    >>> parse_directions("zx")
    (2, 0)
    """
    if not text or any(c not in AXES for c in text) or len(set(text)) != len(text):
        raise InputError(
            f"directions must be letters among x, y, z, each once (got {text!r}); try xyz"
        )
    return tuple(AXES.index(c) for c in text)


@dataclass(frozen=True)
class AnalysisConfig:
    """What `analyze` computes.

    Attributes
    ----------
    resolution : float
        Voxels per mean radius (at least `MIN_RESOLUTION`).
    directions : str
        Flow directions, letters among ``"xyz"``.
    solvers : tuple of str
        Permeability routes among `SOLVERS`.
    window : {"bulk", "full"} or tuple of float
        The slab analysed (the bulk window by default).
    lbm : LBMSettings
        Parameters of the direct solve.
    structure : bool
        Compute the pore sizes and the tortuosity too.
    voxel_size : float, optional
        The voxel side instead of ``resolution`` (so that packs of different mean radius
        give images of one shape); the resolution it gives must still be at least
        `MIN_RESOLUTION`.
    length_unit : str, optional
        The pack's length unit (``packing.json``'s ``length_unit``: um, mm, cm or m); with
        it the permeabilities are also given in m^2 and darcy. None: dimensionless.
    """

    resolution: float = DEFAULT_RESOLUTION
    directions: str = "xyz"
    solvers: tuple[str, ...] = SOLVERS
    window: Window = "bulk"
    lbm: LBMSettings = field(default_factory=LBMSettings)
    structure: bool = True
    voxel_size: float | None = None
    length_unit: str | None = None

    def __post_init__(self) -> None:
        if self.length_unit is not None and self.length_unit not in LENGTH_IN_MM:
            raise InputError(
                f"length unit must be one of {', '.join(LENGTH_IN_MM)} or none (got "
                f"{self.length_unit!r}); fix length_unit in packing.json"
            )
        if not (np.isfinite(self.resolution) and self.resolution >= MIN_RESOLUTION):
            raise InputError(
                f"the resolution must be at least {MIN_RESOLUTION:g} voxels per mean radius "
                f"for a flow solve (got {self.resolution:g}); try {DEFAULT_RESOLUTION:g}"
            )
        parse_directions(self.directions)
        bad = [s for s in self.solvers if s not in SOLVERS]
        if bad or not self.solvers:
            raise InputError(
                f"solvers must be among {', '.join(SOLVERS)} (got {','.join(self.solvers)})"
            )


@dataclass(frozen=True, eq=False)
class FlowAnalysis:
    """The results of `analyze` (see `record` and `rows` for what is written).

    Attributes
    ----------
    config : AnalysisConfig
    voxels : Voxels
        The image analysed.
    mean_radius : float
    sauter_diameter : float
    specific_surface : float
        Exact sphere surface per slab volume.
    voxel_specific_surface : float
        The same from the image (face count times 2/3).
    lbm : dict of str to LBMResult
        Direct solves by direction.
    network : NetworkResult or None
    tortuosity : dict of str to Tortuosity
    pore_sizes : PoreSizes or None
    seconds : float
    """

    config: AnalysisConfig
    voxels: Voxels
    mean_radius: float
    sauter_diameter: float
    specific_surface: float
    voxel_specific_surface: float
    lbm: dict[str, LBMResult]
    network: NetworkResult | None
    tortuosity: dict[str, Tortuosity]
    pore_sizes: PoreSizes | None
    seconds: float

    @property
    def porosity(self) -> float:
        """Exact porosity of the slab."""
        return self.voxels.exact_porosity

    @property
    def kozeny_carman(self) -> float:
        """``d32^2 eps^3 / (180 (1 - eps)^2)`` with the exact porosity."""
        return kozeny_carman(self.sauter_diameter, self.porosity)

    def permeability(self, solver: str, direction: str) -> float | None:
        """``k`` of ``solver`` along ``direction`` in the pack's length unit squared."""
        if solver == "lbm":
            res = self.lbm.get(direction)
            return None if res is None else res.permeability * self.voxels.voxel_size**2
        if self.network is None:
            return None
        return self.network.permeability.get(direction)

    def rows(self) -> list[dict[str, Any]]:
        """One row per direction: permeabilities, ratios to Kozeny-Carman, tortuosity."""
        kc = self.kozeny_carman
        r2 = self.mean_radius**2
        out = []
        for a in self.config.directions:
            k_lbm = self.permeability("lbm", a)
            k_net = self.permeability("network", a)
            tort = self.tortuosity.get(a)
            out.append(
                {
                    "direction": a,
                    "resolution": self.voxels.resolution,
                    "porosity": self.porosity,
                    "k_lbm": k_lbm,
                    "k_network": k_net,
                    "k_kozeny_carman": kc,
                    "k_lbm_over_r2": None if k_lbm is None else k_lbm / r2,
                    "k_network_over_r2": None if k_net is None else k_net / r2,
                    "k_kozeny_carman_over_r2": kc / r2,
                    "lbm_over_kc": None if k_lbm is None else k_lbm / kc,
                    "network_over_kc": None if k_net is None else k_net / kc,
                    "network_over_lbm": None if k_lbm is None or k_net is None else k_net / k_lbm,
                    "tortuosity": None if tort is None else tort.tortuosity,
                    "formation_factor": None if tort is None else tort.formation_factor,
                    **self._physical("lbm", k_lbm),
                    **self._physical("network", k_net),
                    **self._physical("kozeny_carman", kc),
                    "lbm_steps": None if a not in self.lbm else self.lbm[a].steps,
                    "lbm_converged": None if a not in self.lbm else self.lbm[a].converged,
                }
            )
        return out

    def _physical(self, route: str, k: float | None) -> dict[str, float | None]:
        """``k`` (in the pack's length unit squared) in m^2 and darcy, None without a unit."""
        m2 = in_square_metres(k, self.config.length_unit)
        return {f"k_{route}_m2": m2, f"k_{route}_darcy": None if m2 is None else m2 / DARCY}

    def record(self) -> dict[str, Any]:
        """Everything, as written to ``analysis.json``."""
        cfg = self.config
        return {
            "config": {
                "resolution": cfg.resolution,
                "directions": cfg.directions,
                "solvers": list(cfg.solvers),
                "window": list(self.voxels.window),
                "window_option": cfg.window
                if isinstance(cfg.window, str | None)
                else list(cfg.window),
                "lbm": {
                    "viscosity": cfg.lbm.viscosity,
                    "force": cfg.lbm.force,
                    "tol": cfg.lbm.tol,
                    "check_every": cfg.lbm.check_every,
                    "max_steps": cfg.lbm.max_steps,
                    "collision": "TRT, Lambda = 3/16",
                    "stencil": "D3Q19",
                    "z_boundary": "mirror",
                },
                "structure": cfg.structure,
                "voxel_size": cfg.voxel_size,
                "length_unit": cfg.length_unit,
            },
            "image": self.voxels.record(),
            "mean_radius": self.mean_radius,
            "sauter_diameter": self.sauter_diameter,
            "porosity_exact": self.porosity,
            "porosity_voxels": self.voxels.porosity(),
            "specific_surface_exact": self.specific_surface,
            "specific_surface_voxels": self.voxel_specific_surface,
            "kozeny_carman": self.kozeny_carman,
            "permeability": self.rows(),
            "lbm": {a: r.record() for a, r in self.lbm.items()},
            "network": None if self.network is None else self.network.record(),
            "tortuosity": {a: t.record() for a, t in self.tortuosity.items()},
            "pore_sizes": None if self.pore_sizes is None else self.pore_sizes.record(),
            "seconds": self.seconds,
        }


def analyze(packing: Packing, config: AnalysisConfig | None = None) -> FlowAnalysis:
    """Voxelise the window of a pack of spheres and compute its pore structure and flow.

    Parameters
    ----------
    packing : Packing
        A pack of spheres.
    config : AnalysisConfig, optional
        What to compute (the defaults when not given).

    Returns
    -------
    FlowAnalysis

    Raises
    ------
    porepack.errors.InputError
        For a pack of disks, a resolution below `MIN_RESOLUTION`, a direction without a
        connected pore path across the window, or a missing ``flow`` extra.
    """
    start = time.perf_counter()
    config = AnalysisConfig() if config is None else config
    if packing.domain.grains != "spheres":
        raise InputError(
            "analyze takes a pack of spheres (porepack simulate --dim 3); a pack of disks "
            "has no 3D pore space"
        )
    if config.voxel_size is None:
        voxels = voxelize(packing, resolution=config.resolution, window=config.window)
    else:
        voxels = voxelize(packing, voxel_size=config.voxel_size, window=config.window)
        if voxels.resolution < MIN_RESOLUTION:
            raise InputError(
                f"voxel_size {config.voxel_size:g} gives {voxels.resolution:.3g} voxels per "
                f"mean radius, fewer than {MIN_RESOLUTION:g}; use a smaller voxel size"
            )
    image = np.array(voxels.image)  # a writable copy (PoreSpy writes into it)
    axes = parse_directions(config.directions)
    for axis in axes:
        check_open(image, axis)
    h = voxels.voxel_size
    lbm: dict[str, LBMResult] = {}
    if "lbm" in config.solvers:
        for axis in axes:
            lbm[AXES[axis]] = slab_permeability(image, axis, config.lbm)
    network = network_permeability(image, h, axes) if "network" in config.solvers else None
    tort: dict[str, Tortuosity] = {}
    sizes = None
    if config.structure:
        tort = {AXES[axis]: tortuosity(image, axis) for axis in axes}
        sizes = pore_sizes(image, h)
    return FlowAnalysis(
        config=config,
        voxels=voxels,
        mean_radius=float(np.mean(packing.r)),
        sauter_diameter=sauter_diameter(packing.r),
        specific_surface=packing_specific_surface(packing, voxels.window),
        voxel_specific_surface=voxel_specific_surface(image, h),
        lbm=lbm,
        network=network,
        tortuosity=tort,
        pore_sizes=sizes,
        seconds=time.perf_counter() - start,
    )


def resolution_series(
    packing: Packing,
    resolutions: Sequence[float],
    *,
    direction: str = "z",
    window: Window = "bulk",
    settings: LBMSettings | None = None,
) -> list[dict[str, Any]]:
    """The direct-solve permeability along ``direction`` at each resolution, and its cost.

    Returns one dict per resolution: ``resolution``, ``voxels``, ``k`` (pack unit
    squared), ``k_over_r2``, ``steps``, ``seconds``.
    """
    axis = parse_directions(direction)[0]
    mean_r = float(np.mean(packing.r))
    out = []
    for res in resolutions:
        AnalysisConfig(resolution=res, directions=direction)  # checks the resolution
        v = voxelize(packing, resolution=res, window=window)
        image = np.array(v.image)
        check_open(image, axis)
        r = slab_permeability(image, axis, settings)
        k = r.permeability * v.voxel_size**2
        out.append(
            {
                "resolution": v.resolution,
                "voxels": int(image.size),
                "k": k,
                "k_over_r2": k / mean_r**2,
                "steps": r.steps,
                "converged": r.converged,
                "seconds": r.seconds,
            }
        )
    return out
