"""Particle streams: the reproducible sequence of grains a deposition consumes.

On a strip (disks) a stream is the sequence ``(x_i, r_i, t_i)``, ``i = 0, 1, 2, ...``: the
drop position ``x_i ~ U[0, L)``, the radius ``r_i`` drawn from the PSD by inverse
transform, and the tie-break coin ``t_i`` in ``{-1, +1}`` (the roll direction of a disk
that lands exactly on top of another). On a box (spheres) it is ``(x_i, y_i, r_i,
theta_i)``: the drop point uniform on ``[0, L)^2``, the radius, and the tie-break direction
``theta_i ~ U[0, 2 pi)`` (the way down of a sphere that lands exactly on top of another).
Particles come in blocks of `BLOCK_SIZE`; block ``b`` has its own
generator seeded by ``SeedSequence(seed, spawn_key=(b,))``, so particle ``i`` depends only
on ``(seed, PSD, domain, i)``, never on how many particles a consumer has taken.

Streams are versioned: :data:`STREAM_VERSION` and the PSD sampler tag
(:data:`porepack.psd.SAMPLER`) are part of every stream record, because another version
draws other particles from the same seed. Version 1 samples radii with scipy's PINV at
u-resolution 1e-14; records without a version are version 0 (porepack's own inverse-CDF
tables, before 2026-12), which this porepack cannot replay: `ParticleStream.from_dict`
refuses them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from porepack.checks import check_seed
from porepack.domain import DOMAINS, Box, Domain, Strip, as_domain, domain_from_dict
from porepack.errors import InputError
from porepack.psd import PSD, SAMPLER, psd_from_dict

__all__ = [
    "BLOCK_SIZE",
    "STREAM_VERSION",
    "TIE_BREAKS",
    "ParticleStream",
    "TieBreak",
    "describe_stream_version",
    "stream_version",
]

#: Number of particles generated from one block generator.
BLOCK_SIZE = 4096
#: Version of the stream: which particles a (seed, PSD, width) gives. 0 was the
#: inverse-CDF tables; 1 is PINV sampling (tag :data:`porepack.psd.SAMPLER`).
STREAM_VERSION = 1
#: The sampler of version 0, as reported for records that carry no version.
_LEGACY_SAMPLER = "inverse-cdf-table-1e-9"


def _roll_direction(rng: np.random.Generator, n: int) -> np.ndarray:
    """Disks: the roll direction, ``-1`` or ``+1`` with equal chances."""
    return np.where(rng.random(n) < 0.5, -1, 1).astype(np.int8)


def _way_down(rng: np.random.Generator, n: int) -> np.ndarray:
    """Spheres: the way down, an angle uniform in ``[0, 2 pi)``."""
    return rng.random(n) * (2.0 * np.pi)


@dataclass(frozen=True)
class TieBreak:
    """How a stream draws the tie-break of a grain that lands exactly on top of another,
    in one kind of domain: ``draw(rng, n)`` and the dtype of the values."""

    draw: Callable[[np.random.Generator, int], np.ndarray]
    dtype: type


#: The tie-break of each kind of domain.
TIE_BREAKS: dict[str, TieBreak] = {
    Strip.kind: TieBreak(_roll_direction, np.int8),
    Box.kind: TieBreak(_way_down, np.float64),
}


def stream_version() -> dict[str, Any]:
    """The version fields of this porepack's streams: ``stream_version`` and ``sampler``.

    Examples
    --------
    >>> stream_version()
    {'stream_version': 1, 'sampler': 'pinv-1e-14'}
    """
    return {"stream_version": STREAM_VERSION, "sampler": SAMPLER}


def describe_stream_version(record: dict[str, Any]) -> str:
    """``"stream version V (sampler 'S')"`` for a record; a record without one is version 0.

    Examples
    --------
    >>> describe_stream_version({})
    "stream version 0 (sampler 'inverse-cdf-table-1e-9')"
    """
    version = record.get("stream_version", 0)
    sampler = record.get("sampler", _LEGACY_SAMPLER if version == 0 else "unknown")
    return f"stream version {version} (sampler {sampler!r})"


@dataclass(frozen=True)
class ParticleStream:
    """The particle stream of a seed, a PSD and a domain.

    Parameters
    ----------
    seed : int
        Non-negative stream seed.
    psd : PSD
        Size distribution of the radii.
    domain : Strip, Box or float
        The strip (disks) or box (spheres) the particles are dropped on; drop positions
        are uniform on ``[0, L)`` (``[0, L)^2`` on a box). A number is the width of a
        periodic strip.

    Examples
    --------
    >>> from porepack.domain import Strip
    >>> from porepack.psd import WeightedNormalPSD
    >>> stream = ParticleStream(seed=1, psd=WeightedNormalPSD(30.0, 6.0), domain=Strip(4000.0))
    >>> x, r, t = stream.take(0, 100)
    >>> x2, r2, t2 = stream.take(10, 90)
    >>> bool((x[10:] == x2).all() and (r[10:] == r2).all() and (t[10:] == t2).all())
    True
    >>> from porepack.domain import Box
    >>> psd3 = WeightedNormalPSD(1.0, 0.2, weight_exponent=3)
    >>> x, y, r, theta = ParticleStream(1, psd3, Box(8.0)).take(0, 5)
    >>> bool((0 <= theta).all() and (theta < 6.2832).all())
    True
    """

    seed: int
    psd: PSD
    domain: Domain

    def __post_init__(self) -> None:
        object.__setattr__(self, "seed", check_seed(self.seed))
        object.__setattr__(self, "domain", as_domain(self.domain))
        k = getattr(self.psd, "weight_exponent", self.domain.dim)
        grains = {case.dim: case.grains for case in DOMAINS.values()}
        self.domain.require_dim(
            k,
            f"the PSD is weighted for {grains.get(k, k)} (weight 1/r^{k}) but the "
            f"{self.domain.kind} holds {self.domain.grains}; build the PSD with "
            f"weight_exponent={self.domain.dim}",
        )

    @property
    def width(self) -> float:
        """Width ``L`` of the domain."""
        return self.domain.width

    @property
    def dim(self) -> int:
        """2 on a strip (disks), 3 on a box (spheres)."""
        return self.domain.dim

    def block(self, b: int) -> tuple[np.ndarray, ...]:
        """Particles ``b * BLOCK_SIZE`` to ``(b + 1) * BLOCK_SIZE - 1``.

        ``(x, r, tie)`` on a strip, ``(x, y, r, theta)`` on a box.
        """
        rng = np.random.Generator(
            np.random.PCG64(np.random.SeedSequence(self.seed, spawn_key=(b,)))
        )
        # drawn in this order: each horizontal coordinate, the radius, the tie-break
        below = np.nextafter(self.width, 0.0)
        drop = [
            np.minimum(rng.random(BLOCK_SIZE) * self.width, below)
            for _ in self.domain.horizontal_axes
        ]
        r = np.asarray(self.psd.ppf(rng.random(BLOCK_SIZE)), dtype=np.float64)
        return *drop, r, TIE_BREAKS[self.domain.kind].draw(rng, BLOCK_SIZE)

    def take(self, start: int, count: int) -> tuple[np.ndarray, ...]:
        """Particles ``start`` on, ``count`` of them: ``(x, r, tie)`` or ``(x, y, r, theta)``."""
        if start < 0 or count < 0:
            raise InputError(f"start and count must be >= 0 (got {start}, {count})")
        if count == 0:
            tie: np.ndarray = np.empty(0, dtype=TIE_BREAKS[self.domain.kind].dtype)
            return *(np.empty(0) for _ in range(self.dim)), tie
        first, last = start // BLOCK_SIZE, (start + count - 1) // BLOCK_SIZE
        if first == last and start % BLOCK_SIZE == 0 and count == BLOCK_SIZE:
            return self.block(first)
        parts = [self.block(b) for b in range(first, last + 1)]
        lo = start - first * BLOCK_SIZE
        return tuple(
            np.concatenate([p[k] for p in parts])[lo : lo + count] for k in range(len(parts[0]))
        )

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable record that fully describes the stream.

        Keys ``seed``, ``psd`` (the PSD's record), ``domain`` (the domain's record),
        ``stream_version`` and ``sampler`` (`stream_version`).
        """
        return {
            "seed": self.seed,
            "psd": self.psd.to_dict(),
            "domain": self.domain.to_dict(),
            **stream_version(),
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ParticleStream:
        """Inverse of `to_dict`; refuses a record of another stream version.

        Records with a bare ``"width"`` instead of a domain (written by stream version 1
        before streams carried a domain) are read as a periodic strip of that width.
        """
        if not isinstance(d, dict):
            raise InputError(f"a stream record must be an object (got {d!r})")
        for key in ("seed", "psd"):
            if key not in d:
                raise InputError(f"stream record lacks the key {key!r}")
        if "domain" in d:
            domain = domain_from_dict(d["domain"])
        elif "width" in d:  # records written before streams carried a domain
            domain = Strip(d["width"])
        else:
            raise InputError("stream record lacks the key 'domain'; give the domain record")
        current = stream_version()
        if {k: d.get(k) for k in current} != current:
            raise InputError(
                f"the stream record is {describe_stream_version(d)} but this porepack draws "
                f"{describe_stream_version(current)}, other particles from the same seed; "
                "regenerate it with this porepack"
            )
        return cls(seed=d["seed"], psd=psd_from_dict(d["psd"]), domain=domain)
