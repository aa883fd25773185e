"""What a physics replay takes: its parameters' checks and the particles it drops.

`ReplayConfig` is the mixin of every replay's frozen parameter dataclass (checks that name
the engine, serialisation); `config_from_params` builds one from keywords; `ReplayInput`
holds the particles of a stream or of a given sequence, where the replay stops and the
length unit of the scene.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, fields
from typing import Any, ClassVar, TypeVar

import numpy as np

from porepack.checks import check_integer, check_max_grains, check_number, check_positive
from porepack.errors import InputError
from porepack.stream import ParticleStream

__all__ = ["ReplayConfig", "ReplayInput", "Source", "config_from_params"]

#: ``source(start, count)``: the next ``count`` particles from ``start`` as arrays, the
#: drop coordinates first, then the radii, then the tie-break (disks: ``x, r, tie``;
#: spheres: ``x, y, r, theta``).
Source = Callable[[int, int], tuple[np.ndarray, ...]]

Config = TypeVar("Config", bound="ReplayConfig")


class ReplayConfig:
    """Checks and serialisation shared by the frozen parameter dataclasses of the replays.

    A subclass names its engine in ``engine`` (the messages say ``"<engine> parameter
    ..."``) and the parameters that may be infinite and serialise as None in
    ``inf_as_none``. Every replay has the rest test's parameters below: a grain is checked
    every ``dt``, is at rest once it has been still for ``rest_time`` and is given up on
    after ``max_time``; it starts ``start_gap`` radii above its first contact.
    """

    engine: ClassVar[str]
    inf_as_none: ClassVar[tuple[str, ...]] = ()
    __dataclass_fields__: ClassVar[dict[str, Any]]  # a subclass is a dataclass
    dt: float
    max_time: float
    rest_time: float
    start_gap: float

    def check(self, name: str, ok: Callable[[float], bool], rule: str) -> None:
        """Raise `InputError` unless parameter ``name`` is a number, not NaN, with ``ok``."""
        value = getattr(self, name)
        number = check_number(f"{self.engine} parameter {name}", value)
        if math.isnan(number) or not ok(number):
            raise InputError(f"{self.engine} parameter {name} = {value!r} is invalid; {rule}")

    def check_counts(self, *names: str) -> None:
        """Raise `InputError` unless every named parameter is an integer >= 1."""
        for name in names:
            check_integer(f"{self.engine} parameter {name}", getattr(self, name), low=1)

    def check_max_time(self) -> None:
        """Raise `InputError` if ``max_time`` is shorter than one rest check ``dt``."""
        if self.max_time < self.dt:
            raise InputError(
                f"{self.engine} parameter max_time = {self.max_time!r} is shorter than dt = "
                f"{self.dt!r}; give max_time >= dt"
            )

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The parameter names."""
        return tuple(f.name for f in fields(cls))

    def to_dict(self) -> dict[str, Any]:
        """The parameters as a JSON-serialisable dict (infinite depths as None)."""
        d = asdict(self)
        for name in self.inf_as_none:
            if math.isinf(d[name]):
                d[name] = None
        return d


def config_from_params(config: type[Config], params: dict[str, Any]) -> Config:
    """A ``config`` with the given parameters (the rest default); unknown names are an error."""
    unknown = sorted(set(params) - set(config.names()))
    if unknown:
        raise InputError(
            f"unknown {config.engine} parameter(s) {', '.join(unknown)}; known: "
            f"{', '.join(config.names())}"
        )
    return config(**params)


@dataclass(frozen=True)
class ReplayInput:
    """The particles of one replay, where it stops, and what its pack records of them.

    ``unit`` (the mean radius) is the length unit of the scene; ``rmax`` the largest
    radius; ``length`` the number of particles of a given sequence (None for a stream).
    """

    source: Source
    length: int | None
    height: float
    max_grains: int
    unit: float
    rmax: float
    psd: Any = None
    seed: int | None = None

    @classmethod
    def of_stream(
        cls, stream: ParticleStream, *, height: float, max_grains: int | None
    ) -> ReplayInput:
        """The particles of ``stream``, in units of its PSD's mean radius."""
        psd = stream.psd
        return cls(
            source=stream.take,
            length=None,
            height=check_positive("height", height),
            max_grains=check_max_grains(max_grains),
            unit=float(psd.mean()),
            rmax=float(psd.rmax),
            psd=psd,
            seed=stream.seed,
        )

    @classmethod
    def of_sequence(
        cls, *columns: np.ndarray, height: float, max_grains: int | None
    ) -> ReplayInput:
        """A checked sequence: the coordinate columns, the radii, the tie-breaks.

        The unit is the sequence's mean radius.
        """
        rs = columns[-2]

        def source(start: int, count: int) -> tuple[np.ndarray, ...]:
            sl = slice(start, start + count)
            return tuple(c[sl] for c in columns)

        return cls(
            source=source,
            length=columns[0].size,
            height=check_positive("height", height),
            max_grains=check_max_grains(max_grains),
            unit=float(rs.mean()),
            rmax=float(rs.max()),
        )
