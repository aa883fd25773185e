"""The direct pore-scale flow solve: lattice Boltzmann (lbmpy) on a periodic voxel image.

D3Q19, TRT collision with the magic parameter ``Lambda = 3/16`` (the bounce-back wall sits
half-way between fluid and solid voxels whatever the viscosity), half-way bounce-back on
every solid voxel, Guo forcing by a uniform body force along one axis, incompressible
equilibrium. The permeability in voxel units is ``k = nu <u> / F`` with ``<u>`` the
superficial velocity (mean over all voxels). The velocity lbmpy reports for this kernel
carries a uniform extra ``F`` in every fluid voxel (at ``Lambda = 3/16``); ``u - F`` is the
field whose flux is the same through every cross-section (to 1e-12 on the cubic array)
and whose slit profile is the exact parabola, so ``u - F`` is used. A slab that is not
periodic in z is mirrored in z first (`slab_permeability`). See docs/flow-design.md for
the choices and their bias.
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, Final

import numpy as np

from porepack.errors import InputError
from porepack.optional import require

__all__ = [
    "AXES",
    "MAGIC",
    "LBMResult",
    "LBMSettings",
    "periodic_permeability",
    "slab_permeability",
]

#: Axis names of an image ``(x, y, z)``.
AXES: Final[str] = "xyz"
#: The TRT magic parameter ``(1/omega_e - 1/2)(1/omega_o - 1/2)``.
MAGIC: Final[float] = 3.0 / 16.0


@dataclass(frozen=True)
class LBMSettings:
    """Parameters of the lattice Boltzmann solve (lattice units).

    Attributes
    ----------
    viscosity : float
        Kinematic viscosity ``nu`` (``1/6`` is ``tau = 1``).
    force : float
        Body force per unit mass along the flow axis (small: Stokes flow).
    tol : float
        Stop when the mean velocity changed by less than this, relative, over
        ``check_every`` steps.
    check_every : int
        Steps between convergence checks.
    max_steps : int
        Steps at most; the result says whether it converged.
    """

    viscosity: float = 1.0 / 6.0
    force: float = 1e-6
    tol: float = 1e-6
    check_every: int = 200
    max_steps: int = 200_000

    def __post_init__(self) -> None:
        if not 0.0 < self.viscosity < 1.0:
            raise InputError(f"the lattice viscosity must lie in (0, 1) (got {self.viscosity})")
        if not (self.force > 0.0 and self.tol > 0.0):
            raise InputError("the lattice force and the tolerance must be > 0")
        if self.check_every < 1 or self.max_steps < self.check_every:
            raise InputError("check_every must be >= 1 and max_steps >= check_every")

    def rates(self) -> list[float]:
        """The TRT relaxation rates ``[omega_e, omega_o]`` (shear, odd) at ``MAGIC``."""
        tau_e = 3.0 * self.viscosity + 0.5
        tau_o = 0.5 + MAGIC / (tau_e - 0.5)
        return [1.0 / tau_e, 1.0 / tau_o]


@dataclass(frozen=True, eq=False)
class LBMResult:
    """A converged (or stopped) solve along one axis.

    Attributes
    ----------
    axis : int
        Flow axis, 0, 1 or 2 (x, y, z).
    permeability : float
        ``k`` in voxel units (multiply by the voxel side squared).
    steps : int
        Time steps run.
    converged : bool
        Whether the convergence criterion was met before ``max_steps``.
    flux_spread : float
        ``(max - min) / mean`` of the flux through the cross-sections normal to the flow
        (mass conservation: ~0 at steady state).
    velocity : numpy.ndarray
        The velocity component along the axis, shape of the image, 0 in solid voxels.
    seconds : float
        Wall time of the solve (kernel generation included).
    """

    axis: int
    permeability: float
    steps: int
    converged: bool
    flux_spread: float
    velocity: np.ndarray
    seconds: float

    def record(self) -> dict[str, Any]:
        """The scalar results, as written to ``analysis.json``."""
        return {
            "axis": AXES[self.axis],
            "permeability_voxels": self.permeability,
            "steps": self.steps,
            "converged": self.converged,
            "flux_spread": self.flux_spread,
            "seconds": self.seconds,
        }


def periodic_permeability(
    pore: np.ndarray, axis: int, settings: LBMSettings | None = None
) -> LBMResult:
    """Permeability along ``axis`` of an image periodic in every axis, in voxel units.

    Parameters
    ----------
    pore : numpy.ndarray
        Boolean 3D image, True = pore, periodic in all three axes.
    axis : int
        Flow axis (0, 1 or 2).
    settings : LBMSettings, optional
        Solver parameters (the defaults when not given).

    Returns
    -------
    LBMResult

    Examples
    --------
    A slit 14 voxels wide between solid layers: the exact Poiseuille parabola sampled at
    the voxel centres (mean ``H^2 / 12 + 1/24`` over the slit, ``H = 14``) times the open
    fraction 14/16.

    >>> import numpy as np
    >>> im = np.ones((16, 16, 16), dtype=bool); im[:, :, :2] = False
    >>> res = periodic_permeability(im, 0)
    >>> round(res.permeability, 4), round((196 / 12 + 1 / 24) * 14 / 16, 4)
    (14.3281, 14.3281)
    """
    start = time.perf_counter()
    settings = LBMSettings() if settings is None else settings
    pore = np.ascontiguousarray(pore, dtype=bool)
    if pore.ndim != 3 or axis not in (0, 1, 2):
        raise InputError("the direct solve takes a 3D image and an axis 0, 1 or 2")
    if not pore.any():
        raise InputError("the image has no pore voxel; there is nothing to flow through")
    # the flow axis is moved to z, so one generated kernel (force along z) serves all axes
    flow = np.ascontiguousarray(np.moveaxis(pore, axis, 2))
    # the solve runs in a fresh process: the kernels pystencils compiles are built with
    # -ffast-math, and loading one switches subnormal floats off for the whole process
    # (which changes later results bit for bit, e.g. deposition)
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        u, steps, converged = pool.submit(_solve, flow, settings).result()
    layers = u.sum(axis=(0, 1))
    spread = float((layers.max() - layers.min()) / layers.mean()) if layers.mean() else 0.0
    return LBMResult(
        axis=axis,
        permeability=settings.viscosity * float(u.mean()) / settings.force,
        steps=steps,
        converged=converged,
        flux_spread=spread,
        velocity=np.moveaxis(u, 2, axis),
        seconds=time.perf_counter() - start,
    )


def slab_permeability(
    pore: np.ndarray, axis: int, settings: LBMSettings | None = None
) -> LBMResult:
    """Permeability along ``axis`` of a slab periodic in x and y only, in voxel units.

    The slab is mirrored in z (the image followed by its reflection), which makes it
    periodic in z; the velocity returned is that of the original half.

    Examples
    --------
    A slit open along z, solid rows at ``y = 0, 1``: the mirror does not change it.

    >>> import numpy as np
    >>> im = np.ones((16, 16, 8), dtype=bool); im[:, :2, :] = False
    >>> a = slab_permeability(im, 2).permeability
    >>> b = periodic_permeability(im, 2).permeability
    >>> bool(abs(a - b) < 1e-9 * b)
    True
    """
    pore = np.asarray(pore, dtype=bool)
    if pore.ndim != 3:
        raise InputError("the direct solve takes a 3D image")
    mirrored = np.concatenate([pore, pore[:, :, ::-1]], axis=2)
    res = periodic_permeability(mirrored, axis, settings)
    return LBMResult(
        axis=res.axis,
        permeability=res.permeability,
        steps=res.steps,
        converged=res.converged,
        flux_spread=res.flux_spread,
        velocity=res.velocity[:, :, : pore.shape[2]],
        seconds=res.seconds,
    )


def _solve(flow: np.ndarray, settings: LBMSettings) -> tuple[np.ndarray, int, bool]:
    """Run the lattice Boltzmann solve with the force along z (in a worker process);
    return the velocity ``u_z - F`` (0 in solid voxels), the steps and convergence."""
    lbmpy = require("lbmpy")
    config = lbmpy.LBMConfig(
        stencil=lbmpy.LBStencil(lbmpy.Stencil.D3Q19),
        method=lbmpy.Method.TRT,
        relaxation_rates=settings.rates(),
        force=(0.0, 0.0, settings.force),
        force_model=lbmpy.ForceModel.GUO,
        compressible=False,
    )
    step = lbmpy.LatticeBoltzmannStep(
        domain_size=flow.shape, periodicity=True, lbm_config=config, fixed_loop_sizes=False
    )
    solid = ~flow
    if solid.any():
        # the ghost layers are the periodic copy: they must be walls where the copy is
        wrapped = np.pad(solid, 1, mode="wrap")
        step.boundary_handling.set_boundary(
            lbmpy.boundaries.NoSlip(), mask_callback=lambda *_: wrapped
        )
    old = None
    steps = 0
    converged = False
    while steps < settings.max_steps:
        step.run(settings.check_every)
        steps += settings.check_every
        u = np.where(flow, np.asarray(step.velocity[:, :, :, 2]) - settings.force, 0.0)
        mean = float(u.mean())
        if not np.isfinite(mean):
            raise InputError("the lattice Boltzmann solve diverged; lower the force")
        if old is not None and abs(mean - old) <= settings.tol * abs(mean):
            converged = True
            break
        old = mean
    u = np.where(flow, np.asarray(step.velocity[:, :, :, 2], dtype=float) - settings.force, 0.0)
    return u, steps, converged
