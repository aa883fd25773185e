"""The network route: a SNOW2 pore network (PoreSpy) and its Stokes flow (OpenPNM).

`network_permeability` extracts the pore network of a slab image with
``porespy.networks.snow2`` (boundary pores on every face), takes pore diameters as their
volume-equivalent diameters (a boundary pore that of the internal pore it touches; none
wider than 0.99 of the distance to a neighbour's centre) and
throat diameters as their inscribed diameters (never wider than 0.99 of the smaller pore,
as the ``spheres_and_cylinders`` conduit model needs), Hagen-Poiseuille conductances,
viscosity 1,
and solves ``StokesFlow`` with pressure 1 on the inlet face's boundary pores and 0 on the
outlet's: ``k = Q mu L / (A dP)``. The image is not wrapped (snow2 has no periodic mode).
"""

from __future__ import annotations

import contextlib
import logging
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porepack.errors import InputError
from porepack.optional import require

__all__ = ["NetworkResult", "network_permeability", "quiet_libraries"]

_AXES = "xyz"


@contextlib.contextmanager
def quiet_libraries() -> Iterator[None]:
    """Silence the INFO and WARNING log lines of PoreSpy and OpenPNM while inside."""
    loggers = [logging.getLogger(name) for name in ("porespy", "openpnm")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.ERROR)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


@dataclass(frozen=True)
class NetworkResult:
    """A pore network and its permeabilities.

    Attributes
    ----------
    permeability : dict of str to float
        ``k`` per direction (``"x"``, ``"y"``, ``"z"``), in the image's length unit squared.
    pores : int
        Internal pores (boundary pores excluded).
    throats : int
        Throats.
    coordination : float
        Mean number of throats of an internal pore.
    coordination_histogram : list of int
        ``coordination_histogram[n]``: internal pores with ``n`` throats.
    seconds : float
        Wall time (extraction and solves).
    """

    permeability: dict[str, float]
    pores: int
    throats: int
    coordination: float
    coordination_histogram: list[int] = field(default_factory=list)
    seconds: float = 0.0

    def record(self) -> dict[str, Any]:
        """The results, as written to ``analysis.json``."""
        return {
            "permeability": dict(self.permeability),
            "pores": self.pores,
            "throats": self.throats,
            "coordination": self.coordination,
            "coordination_histogram": list(self.coordination_histogram),
            "seconds": self.seconds,
        }


def _conduit_diameters(pn: Any) -> None:
    """Pore and throat diameters of the conduits (see the module docstring)."""
    conns = pn["throat.conns"]
    boundary = pn["pore.boundary"]
    d = np.array(pn["pore.equivalent_diameter"], dtype=float)
    # a boundary pore takes the diameter of the internal pore it serves, so the face it
    # stands for is no bottleneck
    for a, b in ((0, 1), (1, 0)):
        edge = boundary[conns[:, a]] & ~boundary[conns[:, b]]
        d[conns[edge, a]] = d[conns[edge, b]]
    # and no pore reaches past the centre of a neighbour (the conduit model needs room
    # for a throat between two pores)
    ctc = np.linalg.norm(np.diff(pn["pore.coords"][conns], axis=1)[:, 0, :], axis=1)
    cap = np.full(d.shape, np.inf)
    np.minimum.at(cap, conns[:, 0], 0.99 * ctc)
    np.minimum.at(cap, conns[:, 1], 0.99 * ctc)
    d = np.minimum(d, cap)
    pn["pore.diameter"] = d
    smaller = d[conns].min(axis=1)
    pn["throat.diameter"] = np.minimum(pn["throat.inscribed_diameter"], 0.99 * smaller)


def network_permeability(
    pore: np.ndarray, voxel_size: float, axes: Sequence[int] = (0, 1, 2)
) -> NetworkResult:
    """Extract the SNOW2 network of ``pore`` and solve Stokes flow along each of ``axes``.

    Parameters
    ----------
    pore : numpy.ndarray
        Boolean 3D image, True = pore.
    voxel_size : float
        Voxel side (the network's length unit).
    axes : sequence of int
        Flow axes (0, 1, 2 for x, y, z).

    Returns
    -------
    NetworkResult
    """
    start = time.perf_counter()
    ps = require("porespy")
    op = require("openpnm")
    pore = np.asarray(pore, dtype=bool)
    with quiet_libraries():
        snow = ps.networks.snow2(pore, voxel_size=voxel_size, boundary_width=3)
        pn = op.io.network_from_porespy(snow.network)
        _conduit_diameters(pn)
        geometry = op.models.collections.geometry.spheres_and_cylinders
        for name in (
            "pore.seed",
            "pore.max_size",
            "pore.diameter",
            "throat.max_size",
            "throat.diameter",
            "pore.volume",
            "throat.cross_sectional_area",
        ):
            geometry.pop(name, None)
        pn.add_model_collection(geometry)
        pn.regenerate_models()
        water = op.phase.Phase(network=pn)
        water["pore.viscosity"] = 1.0
        water.add_model(
            propname="throat.hydraulic_conductance",
            model=op.models.physics.hydraulic_conductance.generic_hydraulic,
        )
        water.regenerate_models()
        k: dict[str, float] = {}
        for axis in axes:
            a = _AXES[axis]
            inlet, outlet = pn.pores(f"{a}min"), pn.pores(f"{a}max")
            if inlet.size == 0 or outlet.size == 0:
                raise InputError(
                    f"the pore network has no pore on a face normal to {a}; the window has "
                    f"no connected pore path in {a}"
                )
            flow = op.algorithms.StokesFlow(network=pn, phase=water)
            flow.set_value_BC(pores=inlet, values=1.0)
            flow.set_value_BC(pores=outlet, values=0.0)
            flow.run()
            rate = abs(float(flow.rate(pores=inlet)[0]))
            length = pore.shape[axis] * voxel_size
            area = float(np.prod([pore.shape[i] for i in range(3) if i != axis])) * voxel_size**2
            k[a] = rate * length / area
    internal = ~pn["pore.boundary"]
    conns = pn["throat.conns"]
    degree = np.bincount(conns.ravel(), minlength=pn.Np)[internal]
    return NetworkResult(
        permeability=k,
        pores=int(internal.sum()),
        throats=int(pn.Nt),
        coordination=float(degree.mean()) if degree.size else 0.0,
        coordination_histogram=[int(c) for c in np.bincount(degree)] if degree.size else [],
        seconds=time.perf_counter() - start,
    )
