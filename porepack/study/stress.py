"""Randomized stress campaigns of the native deposition engine, disks and spheres.

A campaign deposits many streams drawn from deliberately hard families (extreme PSDs,
extreme scales, degenerate drop positions, strips or boxes at the minimum width, both
boundaries in 2D) and checks every pack against the invariants of the rule
(docs/method.md): no overlap beyond a relative tolerance, every grain supported, centres
inside the domain, finite numbers, the stop rule, and a bounded number of fall and roll
events per grain. It reports the worst overlap, the worst support residual, the events
per grain and every failure. ``StressConfig(dim=3)`` runs the sphere families
(`FAMILIES_3D`, `make_sphere_scenario`).

Stream ``i`` of a campaign depends only on ``(seed, i)`` (`make_scenario`), so a failure
can be replayed alone: ``porepack stress --seed S --start i --streams 1`` (with
``--dim 3`` for spheres).

This module does no I/O; ``porepack stress`` (`porepack.cli.stress`) prints and writes.

Examples
--------
>>> report = run_campaign(StressConfig(streams=4, disks=100, seed=1))
>>> report.streams, report.failures
(4, ())
>>> report.worst_overlap <= 1e-9 and report.worst_support <= 1e-9
True
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porepack.checks import check_integer, check_positive, check_seed
from porepack.domain import Box, Strip
from porepack.engines.native.deposition import (
    deposit_sequence,
    deposit_sphere_sequence,
    deposit_stream,
)
from porepack.engines.native.invariants import check_packing
from porepack.errors import InputError
from porepack.packing import Packing
from porepack.psd import PSD, make_psd
from porepack.stream import ParticleStream

__all__ = [
    "EVENT_BOUND",
    "FAMILIES",
    "FAMILIES_3D",
    "Failure",
    "Scenario",
    "StressConfig",
    "StressReport",
    "families",
    "make_scenario",
    "make_sphere_scenario",
    "pack_problems",
    "run_campaign",
    "run_scenario",
]

#: Stream families a campaign draws from (see `make_scenario`).
FAMILIES: tuple[str, ...] = (
    "weighted-normal",
    "truncated-normal",
    "two-size",
    "log-uniform",
    "lattice",
    "stack",
    "floor-row",
)
#: Sphere stream families of a ``dim=3`` campaign (see `make_sphere_scenario`).
FAMILIES_3D: tuple[str, ...] = (
    "weighted-normal",
    "truncated-normal",
    "lognormal",
    "two-size",
    "log-uniform",
    "lattice",
    "stack",
    "seams",
    "floor-square",
    "floor-hex",
    "replay",
)
#: sigma/mu of the lognormal family (no positivity limit; the tails are truncated).
LOGNORMAL_S: tuple[float, ...] = (0.05, 0.2, 0.5, 1.0)
#: Largest number of fall and roll events a disk's descent may take in a stress pack.
#: (The kernel's own hard limit, `porepack.engines.native.disk_kernel.MAX_EVENTS`, is far
#: larger; a descent
#: above this bound is reported as a failure long before that.)
EVENT_BOUND = 1000
#: Relative standard deviations s = sigma / mu of the PSD families, up to the positivity
#: limit s -> 1/2 (size ratio (1 + 2 s) / (1 - 2 s) = 99 at 0.49, 999 at 0.499).
PSD_S: tuple[float, ...] = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.45, 0.49, 0.495, 0.499)
#: Length scales: every length of a stream is multiplied by one of these.
SCALES: tuple[float, ...] = (1e-6, 3.7e-4, 1.0, 1.9, 1024.0, 7.1e3, 1e6)


@dataclass(frozen=True, kw_only=True)
class StressConfig:
    """What a stress campaign runs.

    Parameters
    ----------
    streams : int
        Number of streams.
    disks : int
        Disks per stream (the deposition's ``max_grains``, or the sequence length); a
        stream may stop earlier at its target height.
    seed : int
        Campaign seed; stream ``i`` depends only on ``(seed, i)``.
    start : int
        Index of the first stream (to replay part of a campaign).
    tol : float
        Relative tolerance of overlaps and support contacts.
    dim : {2, 3}
        Disks on strips (2) or spheres in boxes (3); ``disks`` then counts spheres.
    """

    streams: int = 10_000
    disks: int = 2000
    seed: int = 0
    start: int = 0
    tol: float = 1e-9
    dim: int = 2

    def __post_init__(self) -> None:
        for name, low in (("streams", 1), ("disks", 2), ("start", 0)):
            object.__setattr__(self, name, check_integer(name, getattr(self, name), low=low))
        object.__setattr__(self, "seed", check_seed(self.seed))
        object.__setattr__(self, "tol", check_positive("tol", self.tol))
        if self.dim not in (2, 3) or isinstance(self.dim, bool):
            raise InputError(f"dim must be 2 (disks) or 3 (spheres), not {self.dim!r}")


def families(dim: int) -> tuple[str, ...]:
    """The stream families of a campaign in ``dim`` dimensions."""
    return FAMILIES_3D if dim == 3 else FAMILIES


@dataclass(frozen=True, kw_only=True, eq=False)
class Scenario:
    """One stress stream: either a PSD stream or a given sequence, and its strip or box.

    Attributes
    ----------
    index : int
        Stream index in the campaign.
    family : str
        One of `FAMILIES`.
    boundary : {"periodic", "walls"}
        Side boundary (a box is periodic in x and y).
    width, height : float
        Strip width (box side) and target height.
    scale : float
        The factor every length of the family's unit stream was multiplied by.
    disks : int
        Maximum number of disks.
    stream : ParticleStream, optional
        The PSD stream (PSD families).
    x, r, tie : numpy.ndarray, optional
        The given sequence (other families).
    y, theta : numpy.ndarray, optional
        The drop points' y and the tie directions of a given sphere sequence.
    note : str
        The family's own parameters, for the failure message.
    dim : {2, 3}
        Disks or spheres.
    """

    index: int
    family: str
    boundary: str
    width: float
    height: float
    scale: float
    disks: int
    stream: ParticleStream | None = None
    x: np.ndarray | None = field(default=None, repr=False)
    r: np.ndarray | None = field(default=None, repr=False)
    tie: np.ndarray | None = field(default=None, repr=False)
    y: np.ndarray | None = field(default=None, repr=False)
    theta: np.ndarray | None = field(default=None, repr=False)
    note: str = ""
    dim: int = 2

    def describe(self) -> str:
        """One line naming the stream's family, strip or box and parameters."""
        if self.dim == 3:
            return (
                f"stream {self.index} ({self.family}, box {self.width:.6g}, "
                f"height {self.height:.6g}, scale {self.scale:g}{', ' if self.note else ''}"
                f"{self.note})"
            )
        return (
            f"stream {self.index} ({self.family}, {self.boundary}, width {self.width:.6g}, "
            f"height {self.height:.6g}, scale {self.scale:g}{', ' if self.note else ''}"
            f"{self.note})"
        )

    def deposit(self) -> Packing:
        """Deposit the stream."""
        if self.dim == 3:
            if self.stream is not None:
                return deposit_stream(self.stream, height=self.height, max_grains=self.disks)
            assert self.x is not None and self.y is not None and self.r is not None
            return deposit_sphere_sequence(
                self.x, self.y, self.r, self.theta, width=self.width, height=self.height
            )
        if self.stream is not None:
            return deposit_stream(self.stream, height=self.height, max_grains=self.disks)
        assert self.x is not None and self.r is not None
        return deposit_sequence(
            self.x, self.r, self.tie, width=self.width, height=self.height, boundary=self.boundary
        )


@functools.lru_cache(maxsize=256)
def _psd(law: str, mu: float, sigma: float) -> PSD:
    """A PSD, cached: building its inverse-CDF table is the costly part."""
    psd = make_psd(law, mu, sigma)
    psd.ppf(0.5)  # build the table once
    return psd


@functools.lru_cache(maxsize=256)
def _psd3(law: str, mu: float, sigma: float) -> PSD:
    """A PSD weighted for spheres (``1/r^3``), cached like `_psd`."""
    psd = make_psd(law, mu, sigma, weight_exponent=3)
    psd.ppf(0.5)
    return psd


def _inside(x: np.ndarray, width: float) -> np.ndarray:
    """Clamp drop positions into ``[0, width)`` (scaling may round one up to width)."""
    return np.minimum(np.maximum(x, 0.0), np.nextafter(width, 0.0))


def _height(rng: np.random.Generator, n: int, width: float, mean_area: float) -> float:
    """A target height: half the time out of reach, else about where ``n`` disks end."""
    if rng.random() < 0.5:
        return 1e300
    # a pack of porosity ~0.2 of n disks is n * mean_area / (0.8 width) high
    return float(rng.uniform(0.2, 1.2) * n * mean_area / (0.8 * width))


def _family_radii(rng: np.random.Generator, family: str, n: int) -> tuple[np.ndarray, str] | None:
    """The radii and note of the size families disks and spheres share (``two-size``,
    ``log-uniform``, ``lattice``, ``stack``), None for another family."""
    if family == "two-size":
        ratio = float(rng.choice([2.0, 10.0, 100.0, rng.uniform(1.0, 100.0)]))
        small = float(rng.uniform(0.05, 0.95))
        r = np.where(rng.random(n) < small, 1.0, ratio)
        return r, f"ratio {ratio:g}, small fraction {small:.3g}"
    if family == "log-uniform":
        ratio = float(rng.choice([10.0, 100.0, rng.uniform(1.0, 100.0)]))
        return np.exp(rng.uniform(0.0, math.log(ratio), n)), f"ratio {ratio:g}"
    if family == "lattice":
        sizes = [np.array([1.0]), np.array([1.0, 2.0]), np.array([1.0, 3.0, 0.5])]
        radii = sizes[int(rng.integers(len(sizes)))]
        return rng.choice(radii, n), f"radii {radii.tolist()}"
    if family == "stack":
        ratio = float(rng.choice([1.0, 1.0, 2.0, 10.0, 100.0]))
        return np.where(rng.random(n) < 0.5, 1.0, ratio), f"radii {{1, {ratio:g}}}"
    return None


def make_scenario(seed: int, index: int, disks: int, *, dim: int = 2) -> Scenario:
    """The stress stream ``index`` of the campaign ``seed``.

    Families (radii in units of the family's smallest or mean radius, then every length is
    multiplied by a scale from `SCALES`; the strip is at its minimum width, ``4 d_max``,
    for a quarter of the streams):

    ``weighted-normal``, ``truncated-normal``
        A `ParticleStream` with ``sigma / mu`` from `PSD_S` (0 up to the positivity limit).
    ``two-size``
        Two radii of ratio up to 100, either one the majority.
    ``log-uniform``
        Radii log-uniform over a ratio up to 100.
    ``lattice``
        Drop positions on a few exact lattice sites (with x = 0 and x just below L),
        radii from a small set: exact ties, stacks and double contacts everywhere.
    ``stack``
        Every disk dropped at the same x (0, just below L, the middle or anywhere), equal
        radii or two sizes.
    ``floor-row``
        A perfect floor row of equal disks filling the strip, then drops exactly on top of
        row disks, exactly on the gaps between them (tangent to two disks at once) or
        anywhere.

    Parameters
    ----------
    seed : int
        Campaign seed.
    index : int
        Stream index.
    disks : int
        Disks of the stream.
    dim : {2, 3}, keyword-only
        3: the sphere stream `make_sphere_scenario` gives.
    """
    if dim == 3:
        return make_sphere_scenario(seed, index, disks)
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(index,))))
    family = FAMILIES[int(rng.integers(len(FAMILIES)))]
    boundary = "walls" if rng.random() < 0.3 else "periodic"
    scale = float(SCALES[int(rng.integers(len(SCALES)))])
    at_minimum = rng.random() < 0.25
    common: dict[str, Any] = {"index": index, "family": family, "boundary": boundary}

    if family in ("weighted-normal", "truncated-normal"):
        s = float(PSD_S[int(rng.integers(len(PSD_S)))])
        psd = _psd(family, scale, s * scale)
        width = 8.0 * psd.rmax * (1.0 if at_minimum else float(rng.uniform(1.0, 6.0)))
        domain = Strip(width, boundary)  # type: ignore[arg-type]
        stream = ParticleStream(seed=int(rng.integers(2**31)), psd=psd, domain=domain)
        mean_area = math.pi * (psd.var() + psd.mean() ** 2)
        height = _height(rng, disks, width, mean_area)
        return Scenario(
            **common, width=width, height=height, scale=scale, disks=disks, stream=stream,
            note=f"law {family}, mu {scale:g}, s {s:g}, stream seed {stream.seed}",
        )  # fmt: skip

    n = disks
    drawn = _family_radii(rng, family, n)
    if drawn is not None:
        r, note = drawn
    else:  # floor-row
        r, note = np.ones(n), ""
    d_max = 2.0 * float(r.max())

    if family == "floor-row":
        m = 4 if at_minimum else int(rng.integers(4, 40))
        width = 2.0 * m  # m unit disks side by side fill the strip exactly
        row = 2.0 * np.arange(m) + 1.0
        pick = rng.random(n - m)
        sites = np.where(
            pick < 0.35,
            2.0 * rng.integers(0, m, n - m) + 1.0,  # exactly on top of a row disk
            np.where(pick < 0.7, 2.0 * rng.integers(0, m, n - m), rng.random(n - m) * width),
        )
        x = np.concatenate([row, sites])
        note = f"{m} floor disks"
    else:
        width = 4.0 * d_max * (1.0 if at_minimum else float(rng.uniform(1.0, 6.0)))
        if family == "lattice":
            m = int(rng.integers(4, 65))
            x = rng.integers(0, m, n) * (width / m)
            edge = rng.random(n)
            x = np.where(edge < 0.05, 0.0, x)
            x = np.where(edge > 0.95, np.nextafter(width, 0.0), x)
            note += f", {m} sites"
        elif family == "stack":
            where = [0.0, np.nextafter(width, 0.0), 0.5 * width, float(rng.random() * width)]
            x0 = float(where[int(rng.integers(len(where)))])
            x = np.full(n, x0)
            note += f", x {x0!r}"
        else:
            x = rng.random(n) * width
    tie = np.where(rng.random(n) < 0.5, -1, 1).astype(np.int8)
    x = _inside(x * scale, width * scale)
    r = r * scale
    width *= scale
    height = _height(rng, n, width, math.pi * float(np.mean(r * r)))
    return Scenario(
        **common, width=width, height=height, scale=scale, disks=n, x=x, r=r, tie=tie,
        note=note,
    )  # fmt: skip


def _sphere_height(rng: np.random.Generator, n: int, width: float, mean_volume: float) -> float:
    """A target height: half the time out of reach, else about where ``n`` spheres end."""
    if rng.random() < 0.5:
        return 1e300
    # a pack of packing fraction ~0.58 of n spheres is n * mean_volume / (0.58 L^2) high
    return float(rng.uniform(0.2, 1.2) * n * mean_volume / (0.58 * width * width))


def _directions(rng: np.random.Generator, n: int) -> np.ndarray:
    """Tie directions: half along the axes (exactly 0, pi/2, pi, 3 pi/2), half anywhere."""
    axis = rng.integers(0, 4, n) * (0.5 * math.pi)
    return np.where(rng.random(n) < 0.5, axis, rng.random(n) * (2.0 * math.pi))


def _floor_sites(family: str, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """A perfect floor layer of unit spheres filling a box of side ``2 m``, and drop sites.

    ``floor-square``: an ``m x m`` square lattice of touching spheres; ``floor-hex``: rows
    of ``m`` touching spheres, every other row shifted by one radius, ``k`` rows (even, as
    many as fit) spaced ``2 m / k >= sqrt(3)`` apart (a hexagonal layer stretched in y
    just enough to close the period). Returns the floor's ``x, y``, the sites ``(s, 2)``
    (exactly on top of a floor sphere, above the middle of an edge between two touching
    ones, above the centre of a pocket) and the box side.
    """
    L = 2.0 * m
    i = np.arange(m, dtype=float)
    if family == "floor-square":
        gx, gy = np.meshgrid(2.0 * i + 1.0, 2.0 * i + 1.0)
        fx, fy = gx.ravel(), gy.ravel()
        sites = [
            np.c_[fx, fy],  # on top
            np.c_[fx - 1.0, fy],  # edge midpoints (x = 0 on the seam)
            np.c_[fx, fy - 1.0],
            np.c_[fx - 1.0, fy - 1.0],  # square pocket centres (four contacts)
        ]
    else:
        k = max(2, 2 * int(L / (2.0 * math.sqrt(3.0))))
        step = L / k
        rows = np.arange(k)
        gx = 2.0 * i[None, :] + 1.0 + (rows % 2)[:, None]
        gy = np.broadcast_to(((rows + 0.5) * step)[:, None], gx.shape)
        fx, fy = np.mod(gx.ravel(), L), gy.ravel().copy()
        sites = [
            np.c_[fx, fy],  # on top: a vertex of every pocket triangle
            np.c_[fx + 1.0, fy],  # in-row edge midpoints
            np.c_[fx + 0.5, fy + 0.5 * step],  # cross-row edge midpoints
            np.c_[fx + 1.0, fy + step / 3.0],  # centroids of the pocket triangles
        ]
    return fx, fy, np.mod(np.concatenate(sites), L), L


def _replay_sites(x: np.ndarray, y: np.ndarray, r: np.ndarray, width: float) -> np.ndarray:
    """Drop sites exactly above a settled pack's features, from depositing it first.

    The centres of the spheres, the midpoints of the edges and the centroids of the
    triangles of their supports (minimum images), all wrapped into the box.
    """
    p = deposit_sphere_sequence(x, y, r, width=width, height=1e300)
    box = p.domain
    sites = [np.c_[p.x, p.y]]
    sup = p.support
    held = np.flatnonzero((sup >= 0).all(axis=1))
    if held.size:
        a, b, c = sup[held, 0], sup[held, 1], sup[held, 2]
        for u, v in ((a, b), (b, c), (a, c)):
            sites.append(
                np.c_[
                    p.x[u] + 0.5 * box.minimum_image(p.x[v] - p.x[u]),
                    p.y[u] + 0.5 * box.minimum_image(p.y[v] - p.y[u]),
                ]
            )
        ex = box.minimum_image(p.x[b] - p.x[a]) + box.minimum_image(p.x[c] - p.x[a])
        ey = box.minimum_image(p.y[b] - p.y[a]) + box.minimum_image(p.y[c] - p.y[a])
        sites.append(np.c_[p.x[a] + ex / 3.0, p.y[a] + ey / 3.0])
    return np.mod(np.concatenate(sites), width)


def make_sphere_scenario(seed: int, index: int, spheres: int) -> Scenario:
    """The sphere stress stream ``index`` of the campaign ``seed``.

    Families (radii in units of the family's smallest or mean radius, then every length
    is multiplied by a scale from `SCALES`; a quarter of the boxes are at the minimum
    side ``4 d_max``, the rest up to 3 times wider; tie directions are half exactly along
    the axes, half anywhere):

    ``weighted-normal``, ``truncated-normal``, ``lognormal``
        A `ParticleStream` over a `Box` with the 3D weight ``1/r^3``, ``sigma / mu`` from
        `PSD_S` (normal laws, up to the positivity limit) or `LOGNORMAL_S`.
    ``two-size``, ``log-uniform``
        Radii of ratio up to 100 (two sizes, either the majority, or log-uniform).
    ``lattice``
        Drop points on an ``m x m`` lattice of exact sites (with 0 and just below L on
        both axes), radii from a small set: stacks, exact ties and multiple contacts.
    ``stack``
        Every sphere dropped at one ``(x, y)`` (the corner, a seam, the middle, anywhere),
        equal radii or two sizes up to 100:1.
    ``seams``
        Drop coordinates on the seams (0, just below L, within 1e-12 of them), the middle
        or anywhere, each axis on its own: the corner and both seams of the periodic box.
    ``floor-square``, ``floor-hex``
        A perfect floor layer of unit spheres (square or hexagonal, `_floor_sites`), then
        drops exactly on top of floor spheres, above the middle of an edge, above a
        pocket's centre, or anywhere.
    ``replay``
        Half the stream random (equal or uniform radii), deposited once to find its
        features; the other half dropped exactly above them: on top of spheres, above
        the edges and the centroids of support triangles (`_replay_sites`).

    Parameters
    ----------
    seed : int
        Campaign seed.
    index : int
        Stream index.
    spheres : int
        Spheres of the stream.
    """
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(3, index))))
    family = FAMILIES_3D[int(rng.integers(len(FAMILIES_3D)))]
    scale = float(SCALES[int(rng.integers(len(SCALES)))])
    at_minimum = rng.random() < 0.25
    widen = 1.0 if at_minimum else float(rng.uniform(1.0, 3.0))
    common: dict[str, Any] = {"index": index, "family": family, "boundary": "periodic", "dim": 3}

    if family in ("weighted-normal", "truncated-normal", "lognormal"):
        choices = LOGNORMAL_S if family == "lognormal" else PSD_S
        s = float(choices[int(rng.integers(len(choices)))])
        psd = _psd3(family, scale, s * scale)
        width = 8.0 * psd.rmax * widen
        stream = ParticleStream(seed=int(rng.integers(2**31)), psd=psd, domain=Box(width))
        # E[r^3] from 64 quantiles: only sets a target height
        mean_volume = (
            4.0 / 3.0 * math.pi * float(np.mean(psd.ppf((np.arange(64) + 0.5) / 64) ** 3))
        )
        height = _sphere_height(rng, spheres, width, mean_volume)
        return Scenario(
            **common, width=width, height=height, scale=scale, disks=spheres, stream=stream,
            note=f"law {family}, mu {scale:g}, s {s:g}, stream seed {stream.seed}",
        )  # fmt: skip

    n = spheres
    theta = _directions(rng, n)
    if family in ("floor-square", "floor-hex"):
        m = 4 if at_minimum else int(rng.integers(4, 16))
        fx, fy, sites, width = _floor_sites(family, m)
        rest = n - fx.size
        if rest < 1:
            fx, fy = fx[:n], fy[:n]
            rest = 0
        pick = rng.integers(0, sites.shape[0], rest)
        anywhere = rng.random(rest) < 0.2
        dx = np.where(anywhere, rng.random(rest) * width, sites[pick, 0])
        dy = np.where(anywhere, rng.random(rest) * width, sites[pick, 1])
        x, y = np.concatenate([fx, dx]), np.concatenate([fy, dy])
        r = np.ones(x.size)
        note = f"{fx.size} floor spheres, {m} a row"
    else:
        note = ""
        drawn = _family_radii(rng, family, n)
        if drawn is not None:
            r, note = drawn
        elif family == "seams":
            r = np.ones(n) if rng.random() < 0.5 else rng.uniform(0.5, 1.5, n)
        else:  # replay
            r = np.ones(n) if rng.random() < 0.5 else rng.uniform(0.7, 1.3, n)
        width = 8.0 * float(r.max()) * widen
        top = float(np.nextafter(width, 0.0))
        if family == "lattice":
            m = int(rng.integers(4, 33))
            x = rng.integers(0, m, n) * (width / m)
            y = rng.integers(0, m, n) * (width / m)
            edge = rng.random((2, n))
            x = np.where(edge[0] < 0.05, top, x)
            y = np.where(edge[1] < 0.05, top, y)
            note += f", {m} x {m} sites"
        elif family == "stack":
            where = [(0.0, 0.0), (top, top), (0.0, 0.5 * width), (0.5 * width, 0.5 * width),
                     (float(rng.random() * width), float(rng.random() * width))]  # fmt: skip
            x0, y0 = where[int(rng.integers(len(where)))]
            x, y = np.full(n, x0), np.full(n, y0)
            note += f", at ({x0!r}, {y0!r})"
        elif family == "seams":
            near = [0.0, top, 1e-12 * width, width * (1.0 - 1e-12), 0.5 * width]
            x, y = (
                np.where(
                    rng.random(n) < 0.6,
                    np.array(near)[rng.integers(0, len(near), n)],
                    rng.random(n) * width,
                )
                for _ in range(2)
            )
        elif family == "replay":
            half = n // 2
            hx, hy = rng.random(half) * width, rng.random(half) * width
            sites = _replay_sites(hx, hy, r[:half], width)
            pick = rng.integers(0, sites.shape[0], n - half)
            x = np.concatenate([hx, sites[pick, 0]])
            y = np.concatenate([hy, sites[pick, 1]])
            note = f"{half} random, then {n - half} above their features"
        else:
            x, y = rng.random(n) * width, rng.random(n) * width
    x = _inside(x * scale, width * scale)
    y = _inside(y * scale, width * scale)
    r = r * scale
    width *= scale
    mean_volume = 4.0 / 3.0 * math.pi * float(np.mean(r**3))
    height = _sphere_height(rng, r.size, width, mean_volume)
    return Scenario(
        **common, width=width, height=height, scale=scale, disks=r.size, x=x, y=y, r=r,
        theta=theta[: r.size], note=note,
    )  # fmt: skip


def pack_problems(
    packing: Packing,
    *,
    height: float,
    max_grains: int | None = None,
    length: int | None = None,
    tol: float = 1e-9,
) -> list[str]:
    """Every invariant a deposited pack breaks, as messages (empty when it is sound).

    Checks: no overlap beyond ``tol`` of the smaller radius, every support contact closes
    to ``tol`` and two disk supports straddle the disk (spheres: the rule of
    `check_packing`), finite numbers, x in ``[0, L)`` (spheres: x and y, and ``z >= r``),
    the stop rule (``"height"``: only the last grain is above ``height``; ``"max_grains"``:
    exactly ``max_grains`` grains, none above; ``"stream_end"``: the whole sequence of
    ``length`` grains, none above) and at most `EVENT_BOUND` events per grain. The
    messages say "disks" or "spheres".

    Parameters
    ----------
    packing : Packing
        The pack.
    height : float
        Target height of the deposition.
    max_grains : int, optional
        The deposition's disk limit.
    length : int, optional
        Length of the given sequence (None for an endless stream).
    tol : float
        Relative tolerance.
    """
    out: list[str] = []
    p = packing
    spheres = p.dim == 3
    grains = "spheres" if spheres else "disks"
    top = p.z if p.z is not None else p.y
    coords = (p.x, p.y, p.r) if p.z is None else (p.x, p.y, p.z, p.r)
    if not all(np.isfinite(a).all() for a in coords):
        out.append("non-finite coordinate")
    check = check_packing(p)
    if not check.worst_overlap <= tol:
        out.append(f"overlap {check.worst_overlap:.3g} of the smaller radius")
    if not check.worst_support <= tol:
        out.append(f"support residual {check.worst_support:.3g}")
    if check.unsupported.size:
        out.append(f"{check.unsupported.size} unsupported {grains}, first {check.unsupported[0]}")
    if check.outside.size:
        where = "outside the box" if spheres else "outside [0, L)"
        out.append(f"{check.outside.size} {grains} {where}, first {check.outside[0]}")
    n = p.n
    below = bool(np.all(top[:-1] <= height)) if n else True
    last = "sphere" if spheres else "disk"
    if p.stop == "height":
        if not (n and top[-1] > height and below):
            out.append(f"stop rule: 'height' but the last {last} is not the only one above")
    elif p.stop == "max_grains":
        if n != max_grains or not (below and top[-1] <= height):
            out.append(f"stop rule: 'max_grains' with {n} {grains} (limit {max_grains})")
    elif n != length or not (below and top[-1] <= height):
        out.append(f"stop rule: 'stream_end' with {n} of {length} {grains}")
    if p.events is not None and n and not 1 <= p.events.min() <= p.events.max() <= EVENT_BOUND:
        out.append(
            f"events per {last} in [{p.events.min()}, {p.events.max()}], "
            f"outside [1, {EVENT_BOUND}]"
        )
    return out


@dataclass(frozen=True)
class Failure:
    """A stream that failed: its description and what went wrong."""

    index: int
    family: str
    description: str
    message: str


@dataclass(frozen=True, kw_only=True)
class _Result:
    index: int
    family: str
    disks: int
    worst_overlap: float
    worst_support: float
    events_sum: int
    events_max: int
    failure: Failure | None


def run_scenario(scenario: Scenario, *, tol: float = 1e-9) -> _Result:
    """Deposit one stress stream and check it; any exception is a failure, not raised."""
    worst_overlap = worst_support = 0.0
    events_sum = events_max = n = 0
    message = ""
    try:
        p = scenario.deposit()
        n = p.n
        length = None if scenario.stream is not None else scenario.disks
        problems = pack_problems(
            p, height=scenario.height, max_grains=scenario.disks, length=length, tol=tol
        )
        check = check_packing(p)
        worst_overlap, worst_support = check.worst_overlap, check.worst_support
        if p.events is not None and n:
            events_sum, events_max = int(p.events.sum()), int(p.events.max())
        if scenario.r is not None and not np.array_equal(p.r, scenario.r[:n]):
            problems.append("the pack's radii are not the stream's")
        message = "; ".join(problems)
    except Exception as exc:  # a failure of any kind is the campaign's finding
        message = f"{type(exc).__name__}: {exc}"
    failure = (
        Failure(scenario.index, scenario.family, scenario.describe(), message) if message else None
    )
    return _Result(
        index=scenario.index,
        family=scenario.family,
        disks=n,
        worst_overlap=worst_overlap,
        worst_support=worst_support,
        events_sum=events_sum,
        events_max=events_max,
        failure=failure,
    )


@dataclass(frozen=True, kw_only=True)
class StressReport:
    """What a campaign found.

    Attributes
    ----------
    config : StressConfig
        The campaign.
    streams, disks : int
        Streams run and disks deposited in total.
    worst_overlap, worst_support : float
        Largest relative overlap and support residual over all packs.
    worst_overlap_stream, worst_support_stream : int
        The streams they occurred in (-1 when zero).
    events_mean : float
        Mean fall and roll events per disk.
    events_max : int
        Largest events of one disk.
    per_family : dict
        ``{family: (streams, disks)}``.
    failures : tuple of Failure
        Every failed stream.
    seconds : float
        Wall time of the campaign.
    sound_disks : int
        Disks (spheres) of the streams that did not fail.
    sound_worst_overlap, sound_worst_support : float
        The worst values over the streams that did not fail.
    """

    config: StressConfig
    streams: int
    disks: int
    worst_overlap: float
    worst_support: float
    worst_overlap_stream: int
    worst_support_stream: int
    events_mean: float
    events_max: int
    per_family: dict[str, tuple[int, int]]
    failures: tuple[Failure, ...]
    seconds: float
    sound_disks: int = 0
    sound_worst_overlap: float = 0.0
    sound_worst_support: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable record of the report."""
        return {
            "config": {
                "streams": self.config.streams,
                "disks": self.config.disks,
                "seed": self.config.seed,
                "start": self.config.start,
                "tol": self.config.tol,
                "dim": self.config.dim,
            },
            "streams": self.streams,
            "disks": self.disks,
            "worst_overlap": self.worst_overlap,
            "worst_overlap_stream": self.worst_overlap_stream,
            "worst_support": self.worst_support,
            "worst_support_stream": self.worst_support_stream,
            "events_mean": self.events_mean,
            "events_max": self.events_max,
            "per_family": {k: list(v) for k, v in self.per_family.items()},
            "failures": [
                {
                    "index": f.index,
                    "family": f.family,
                    "stream": f.description,
                    "message": f.message,
                }
                for f in self.failures
            ],
            "seconds": self.seconds,
            "sound_disks": self.sound_disks,
            "sound_worst_overlap": self.sound_worst_overlap,
            "sound_worst_support": self.sound_worst_support,
        }


def run_campaign(
    config: StressConfig, *, progress: Callable[[int, int], None] | None = None
) -> StressReport:
    """Run the streams ``config.start`` to ``config.start + config.streams - 1``.

    Parameters
    ----------
    config : StressConfig
        The campaign.
    progress : callable, optional
        Called as ``progress(done, total)`` after each stream.
    """
    start = time.perf_counter()
    disks = events_sum = events_max = 0
    worst_overlap = worst_support = 0.0
    sound_disks = 0
    sound_overlap = sound_support = 0.0
    wo_stream = ws_stream = -1
    per_family = {name: (0, 0) for name in families(config.dim)}
    failures: list[Failure] = []
    for k in range(config.streams):
        index = config.start + k
        try:
            scenario = make_scenario(config.seed, index, config.disks, dim=config.dim)
        except Exception as exc:  # a stream the generator cannot build is a failure too
            failures.append(Failure(index, "?", f"stream {index}", f"{type(exc).__name__}: {exc}"))
            continue
        res = run_scenario(scenario, tol=config.tol)
        disks += res.disks
        events_sum += res.events_sum
        events_max = max(events_max, res.events_max)
        if res.worst_overlap > worst_overlap:
            worst_overlap, wo_stream = res.worst_overlap, index
        if res.worst_support > worst_support:
            worst_support, ws_stream = res.worst_support, index
        streams, disks_done = per_family[res.family]
        per_family[res.family] = (streams + 1, disks_done + res.disks)
        if res.failure is not None:
            failures.append(res.failure)
        else:
            sound_disks += res.disks
            sound_overlap = max(sound_overlap, res.worst_overlap)
            sound_support = max(sound_support, res.worst_support)
        if progress is not None:
            progress(k + 1, config.streams)
    return StressReport(
        config=config,
        streams=config.streams,
        disks=disks,
        worst_overlap=worst_overlap,
        worst_support=worst_support,
        worst_overlap_stream=wo_stream,
        worst_support_stream=ws_stream,
        events_mean=events_sum / disks if disks else 0.0,
        events_max=events_max,
        per_family=per_family,
        failures=tuple(failures),
        seconds=time.perf_counter() - start,
        sound_disks=sound_disks,
        sound_worst_overlap=sound_overlap,
        sound_worst_support=sound_support,
    )
