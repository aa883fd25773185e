"""The streams of a stress campaign: hard families of disks and spheres, each reproducible.

Stream ``i`` of a campaign depends only on ``(seed, i)``: `make_scenario` draws its family
(`FAMILIES` for disks on strips, `FAMILIES_3D` for spheres in boxes), its scale and its
strip or box, and returns the `Scenario`, which deposits itself. What each dimension needs
(its families, the deposition of a given sequence, the names of its grains) is in one
`StressDimension` per dimension (`stress_dimension`). The campaign that deposits and checks
the streams is `porepack.study.stress`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porepack.domain import Box, Strip
from porepack.engines.native.deposition import (
    deposit_sequence,
    deposit_sphere_sequence,
    deposit_stream,
)
from porepack.errors import InputError
from porepack.packing import Packing
from porepack.psd import PSD, make_psd
from porepack.stream import ParticleStream

__all__ = [
    "FAMILIES",
    "FAMILIES_3D",
    "LOGNORMAL_S",
    "PSD_S",
    "SCALES",
    "Scenario",
    "StressDimension",
    "families",
    "floor_sites",
    "make_disk_scenario",
    "make_scenario",
    "make_sphere_scenario",
    "stress_dimension",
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

#: Relative standard deviations s = sigma / mu of the PSD families, up to the positivity
#: limit s -> 1/2 (size ratio (1 + 2 s) / (1 - 2 s) = 99 at 0.49, 999 at 0.499).
PSD_S: tuple[float, ...] = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.45, 0.49, 0.495, 0.499)
#: Length scales: every length of a stream is multiplied by one of these.
SCALES: tuple[float, ...] = (1e-6, 3.7e-4, 1.0, 1.9, 1024.0, 7.1e3, 1e6)


@dataclass(frozen=True)
class StressDimension:
    """What a stress campaign in one dimension draws, deposits and calls its grains.

    Attributes
    ----------
    families : tuple of str
        The stream families.
    make_scenario : callable
        ``make_scenario(seed, index, grains) -> Scenario``.
    deposit_sequence : callable
        Deposits a scenario's given sequence (a PSD stream deposits itself).
    grain, grains : str
        The grain, singular and plural ("disk", "disks").
    place : str
        How `Scenario.describe` names the domain (a format of ``boundary`` and ``width``).
    outside : str
        What a centre outside the domain is ("outside [0, L)").
    """

    families: tuple[str, ...]
    make_scenario: Callable[[int, int, int], Scenario]
    deposit_sequence: Callable[[Scenario], Packing]
    grain: str
    grains: str
    place: str
    outside: str


def stress_dimension(dim: int) -> StressDimension:
    """The `StressDimension` of ``dim`` (2 or 3); `InputError` for another value."""
    try:
        return _DIMENSIONS[dim]
    except (KeyError, TypeError):
        raise InputError(f"dim must be 2 (disks) or 3 (spheres), not {dim!r}") from None


def families(dim: int) -> tuple[str, ...]:
    """The stream families of a campaign in ``dim`` dimensions."""
    return stress_dimension(dim).families


def make_scenario(seed: int, index: int, disks: int, *, dim: int = 2) -> Scenario:
    """The stress stream ``index`` of the campaign ``seed`` in ``dim`` dimensions, with
    ``disks`` grains (`make_disk_scenario`, `make_sphere_scenario`)."""
    return stress_dimension(dim).make_scenario(seed, index, disks)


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
        place = stress_dimension(self.dim).place.format(boundary=self.boundary, width=self.width)
        return (
            f"stream {self.index} ({self.family}, {place}, "
            f"height {self.height:.6g}, scale {self.scale:g}{', ' if self.note else ''}"
            f"{self.note})"
        )

    def deposit(self) -> Packing:
        """Deposit the stream."""
        if self.stream is not None:
            return deposit_stream(self.stream, height=self.height, max_grains=self.disks)
        return stress_dimension(self.dim).deposit_sequence(self)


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


def make_disk_scenario(seed: int, index: int, disks: int) -> Scenario:
    """The disk stress stream ``index`` of the campaign ``seed``.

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
    """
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


def floor_sites(family: str, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """A perfect floor layer of unit spheres filling a box of side ``2 m``, and drop sites.

    ``floor-square``: an ``m x m`` square lattice of touching spheres; ``floor-hex``: rows
    of ``m`` touching spheres, every other row shifted by one radius, ``k`` rows (even, as
    many as fit) spaced ``2 m / k >= sqrt(3)`` apart (a hexagonal layer stretched in y
    just enough to close the period). Returns the floor's ``x, y``, the sites ``(s, 2)``
    (exactly on top of a floor sphere, above the middle of an edge between two touching
    ones, above the centre of a pocket) and the box side.
    """
    L = 2.0 * m
    box = Box(L)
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
        fx, fy = box.wrap(gx.ravel()), gy.ravel().copy()
        sites = [
            np.c_[fx, fy],  # on top: a vertex of every pocket triangle
            np.c_[fx + 1.0, fy],  # in-row edge midpoints
            np.c_[fx + 0.5, fy + 0.5 * step],  # cross-row edge midpoints
            np.c_[fx + 1.0, fy + step / 3.0],  # centroids of the pocket triangles
        ]
    return fx, fy, box.wrap(np.concatenate(sites)), L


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
    return box.wrap(np.concatenate(sites))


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
        A perfect floor layer of unit spheres (square or hexagonal, `floor_sites`), then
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
        return _sphere_psd_scenario(rng, family, scale, widen, spheres, common)
    theta = _directions(rng, spheres)
    if family in ("floor-square", "floor-hex"):
        m = 4 if at_minimum else int(rng.integers(4, 16))
        x, y, r, width, note = _floor_drops(rng, family, m, spheres)
    else:
        x, y, r, width, note = _sphere_drops(rng, family, widen, spheres)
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


def _sphere_psd_scenario(
    rng: np.random.Generator,
    family: str,
    scale: float,
    widen: float,
    spheres: int,
    common: dict[str, Any],
) -> Scenario:
    """The stream of a PSD family: a `ParticleStream` over a box ``8 rmax widen`` wide."""
    choices = LOGNORMAL_S if family == "lognormal" else PSD_S
    s = float(choices[int(rng.integers(len(choices)))])
    psd = _psd3(family, scale, s * scale)
    width = 8.0 * psd.rmax * widen
    stream = ParticleStream(seed=int(rng.integers(2**31)), psd=psd, domain=Box(width))
    # E[r^3] from 64 quantiles: only sets a target height
    mean_volume = 4.0 / 3.0 * math.pi * float(np.mean(psd.ppf((np.arange(64) + 0.5) / 64) ** 3))
    height = _sphere_height(rng, spheres, width, mean_volume)
    return Scenario(
        **common, width=width, height=height, scale=scale, disks=spheres, stream=stream,
        note=f"law {family}, mu {scale:g}, s {s:g}, stream seed {stream.seed}",
    )  # fmt: skip


def _floor_drops(
    rng: np.random.Generator, family: str, m: int, n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, str]:
    """``x, y, r``, the box side and the note of a floor family (unit lengths): the floor
    layer of `floor_sites` with ``m`` spheres a row, then drops on its sites (a fifth of them
    anywhere), ``n`` spheres in all (fewer when the floor alone has more)."""
    fx, fy, sites, width = floor_sites(family, m)
    rest = n - fx.size
    if rest < 1:
        fx, fy = fx[:n], fy[:n]
        rest = 0
    pick = rng.integers(0, sites.shape[0], rest)
    anywhere = rng.random(rest) < 0.2
    dx = np.where(anywhere, rng.random(rest) * width, sites[pick, 0])
    dy = np.where(anywhere, rng.random(rest) * width, sites[pick, 1])
    x, y = np.concatenate([fx, dx]), np.concatenate([fy, dy])
    return x, y, np.ones(x.size), width, f"{fx.size} floor spheres, {m} a row"


def _sphere_drops(
    rng: np.random.Generator, family: str, widen: float, n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, str]:
    """``x, y, r``, the box side and the note of the size and drop-point families (unit
    lengths, the box ``8 r_max widen`` wide)."""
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
    return x, y, r, width, note


def _deposit_disks(s: Scenario) -> Packing:
    assert s.x is not None and s.r is not None
    return deposit_sequence(s.x, s.r, s.tie, width=s.width, height=s.height, boundary=s.boundary)


def _deposit_spheres(s: Scenario) -> Packing:
    assert s.x is not None and s.y is not None and s.r is not None
    return deposit_sphere_sequence(s.x, s.y, s.r, s.theta, width=s.width, height=s.height)


_DIMENSIONS: dict[int, StressDimension] = {
    2: StressDimension(
        families=FAMILIES,
        make_scenario=make_disk_scenario,
        deposit_sequence=_deposit_disks,
        grain=Strip.grain,
        grains=Strip.grains,
        place="{boundary}, width {width:.6g}",
        outside="outside [0, L)",
    ),
    3: StressDimension(
        families=FAMILIES_3D,
        make_scenario=make_sphere_scenario,
        deposit_sequence=_deposit_spheres,
        grain=Box.grain,
        grains=Box.grains,
        place="box {width:.6g}",
        outside="outside the box",
    ),
}
