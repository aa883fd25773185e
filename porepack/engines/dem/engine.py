"""The DEM engine (LAMMPS GRANULAR): replays a stream and returns an `EngineRun`.

Three protocols: frozen, collective and rain (docs/dem-design.md). The stream is replayed in
units of its PSD's mean radius and the pack scaled back.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np

from porepack.checks import check_max_grains, check_positive
from porepack.domain import domain_from_dict
from porepack.engines.base import EngineRun
from porepack.engines.dem.collective import replay_collective
from porepack.engines.dem.frozen import RestCriterion, replay_frozen
from porepack.engines.dem.material import Material
from porepack.engines.dem.rain import replay_rain
from porepack.errors import InputError
from porepack.packing import NONE, Packing
from porepack.stream import ParticleStream

__all__ = ["PROTOCOLS", "DemEngine"]

#: The settling protocols.
PROTOCOLS = ("frozen", "collective", "rain")

_AXES = ("x", "y", "z")


@dataclass(frozen=True, kw_only=True)
class DemEngine:
    """Replay a particle stream in LAMMPS (2D disks or 3D spheres).

    Parameters
    ----------
    material : Material
        The contact model.
    rest : RestCriterion
        When a grain is at rest, the start gap, the band.
    settle : {"frozen", "collective"}
        The protocol.
    freeze_depth : float
        Collective protocol: a dynamic grain whose top lies more than this many largest
        diameters below the surface is frozen (> 0).
    rate : float
        Rain protocol: grains released per unit area per unit time (scene units: the mean
        radius and ``sqrt(rbar / g)``), > 0.
    hold_time : float
        After the last grain, the hold test over this many time units (0: none).
    """

    material: Material = field(default_factory=Material)
    rest: RestCriterion = field(default_factory=RestCriterion)
    settle: str = "frozen"
    freeze_depth: float = 1.0
    rate: float = 0.01
    hold_time: float = 0.0

    def __post_init__(self) -> None:
        if not (isinstance(self.hold_time, int | float) and 0 <= self.hold_time < math.inf):
            raise InputError(f"dem hold_time = {self.hold_time!r}; give a finite time >= 0")
        depth = self.freeze_depth
        if not (isinstance(depth, int | float) and 0 < depth < math.inf):
            raise InputError(f"dem freeze_depth = {depth!r}; give a finite depth > 0")
        rate = self.rate
        if not (isinstance(rate, int | float) and 0 < rate < math.inf):
            raise InputError(f"dem rate = {rate!r}; give a finite rate > 0 (grains/area/time)")
        if self.settle not in PROTOCOLS:
            raise InputError(
                f"unknown dem settle = {self.settle!r}; use one of {', '.join(PROTOCOLS)}"
            )

    @classmethod
    def from_params(cls, **params: Any) -> DemEngine:
        """The engine with flat parameters (as the registry and ``--set`` give them): the
        fields of `Material` and `RestCriterion` and ``settle``, ``freeze_depth``,
        ``rate``, ``hold_time``; the rest default.

        Examples
        --------
        >>> DemEngine.from_params(friction=0.3, settle="collective").material.friction
        0.3
        """
        groups = {
            "material": {f.name for f in fields(Material)},
            "rest": {f.name for f in fields(RestCriterion)},
            "engine": {"settle", "freeze_depth", "rate", "hold_time"},
        }
        known = set().union(*groups.values())
        unknown = sorted(set(params) - known)
        if unknown:
            raise InputError(
                f"unknown lammps parameter(s) {', '.join(unknown)}; known: "
                f"{', '.join(sorted(known))}"
            )
        pick = {g: {k: v for k, v in params.items() if k in names} for g, names in groups.items()}
        return cls(
            material=Material(**pick["material"]),
            rest=RestCriterion(**pick["rest"]),
            **pick["engine"],
        )

    def to_dict(self) -> dict[str, Any]:
        """The parameters as a JSON-serialisable dict (the material and the rest criterion
        nested)."""
        return {
            "settle": self.settle,
            "freeze_depth": self.freeze_depth,
            "rate": self.rate,
            "hold_time": self.hold_time,
            "material": self.material.to_dict(),
            "rest": asdict(self.rest),
        }

    @property
    def name(self) -> str:
        """The engine's registry name."""
        return "lammps"

    def replay(
        self,
        stream: ParticleStream,
        *,
        height: float,
        max_grains: int | None = None,
    ) -> EngineRun:
        """Deposit the particles of ``stream`` until one comes to rest above ``height``."""
        domain = stream.domain
        if not domain.periodic:
            raise InputError(
                "the lammps engine replays periodic domains only; drop boundary='walls'"
            )
        psd = stream.psd
        domain.check_width(2.0 * float(psd.rmax))
        unit = float(psd.mean())
        scene = domain_from_dict({**domain.to_dict(), "width": domain.width / unit})
        dim = domain.dim
        take = stream.take

        def source(start: int, count: int) -> tuple[np.ndarray, ...]:
            cols = take(start, count)
            return tuple(c / unit for c in cols[:dim]) + tuple(cols[dim:])

        clock = time.perf_counter()
        common: dict[str, Any] = {
            "domain": scene,
            "rmax": float(psd.rmax) / unit,
            "height": check_positive("height", height) / unit,
            "max_grains": check_max_grains(max_grains),
            "length": None,
            "material": self.material,
            "rest": self.rest,
            "hold_time": float(self.hold_time),
        }
        if self.settle == "collective":
            result = replay_collective(source, freeze_depth=self.freeze_depth, **common)
        elif self.settle == "rain":
            result = replay_rain(source, rate=self.rate, freeze_depth=self.freeze_depth, **common)
        else:
            result = replay_frozen(source, **common)
        centres = result.centres * unit
        centres[:, :-1] = domain.wrap(centres[:, :-1])
        n = centres.shape[0]
        packing = Packing(
            **dict(zip(_AXES, centres.T, strict=False)),
            r=take(0, n)[dim - 1],  # the stream's radii, bit for bit
            support=np.full((n, dim), NONE, dtype=np.int32),
            width=domain.width,
            height=float(height),
            psd=psd,
            seed=stream.seed,
            stop=result.stop,  # type: ignore[arg-type]
        )
        return EngineRun(
            engine=self.name,
            packing=packing,
            seconds=time.perf_counter() - clock,
            unsettled=np.asarray(result.unsettled, dtype=np.int64),
            info={**result.info, "unit": unit, "settle": self.settle},
            rest_centres=None if result.rest_centres is None else result.rest_centres * unit,
        )
