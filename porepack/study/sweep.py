"""Sweeps: grids of (mu, sigma) combinations, their scenes, seeds and results.

A sweep is a `SweepConfig`: the (mu, sigma) combinations, the number of independent
repeats of each, the domain (fixed, or scaled with mu), the boundaries, the PSD law and
the dimension (disks on a strip, ``dim=2``, or spheres in a periodic box, ``dim=3``).
It expands into `Scene` objects, one pack each. A scene's stream seed is derived from the
base seed, mu, sigma and the repeat index only, so any scene can be rerun alone and the
periodic and walled versions of a scene deposit the same stream. `run_scene` deposits one
scene and returns a `SceneResult`; where results are kept and how scenes are distributed
over processes is the business of `porepack.study.store` and `porepack.study.executors`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from porepack import measure
from porepack.checks import check_integer, check_positive, check_seed
from porepack.domain import BOUNDARIES, DOMAINS, Domain, Strip
from porepack.errors import InputError
from porepack.psd import make_psd
from porepack.stream import ParticleStream

if TYPE_CHECKING:
    from porepack.packing import Packing

__all__ = [
    "DIMS",
    "PAPER",
    "PAPER_3D",
    "Scene",
    "SceneResult",
    "SweepConfig",
    "boundary_packs",
    "paper_combinations",
    "paper_sigma_max",
    "parse_values",
    "preset",
    "profile_packs",
    "run_scene",
    "scene_seed",
]


def paper_sigma_max(mu: int) -> int:
    """Largest sigma of the method note's grid: ``floor(mu/2) - floor(mu/10) - 2``.

    The note prints ``int(mu/2) - int(mu/10 - 2)``, which gives 319 combinations and
    allows ``sigma = mu/2`` (a zero smallest radius) at ``mu = 20``; this reading gives the
    235 combinations the note reports and keeps ``mu - 2 sigma >= 8``.

    Examples
    --------
    >>> paper_sigma_max(20), paper_sigma_max(40)
    (6, 14)
    """
    return mu // 2 - mu // 10 - 2


def paper_combinations() -> tuple[tuple[float, float], ...]:
    """The 235 (mu, sigma) pairs of the method note: mu = 20..40, sigma = 0..sigma_max.

    Examples
    --------
    >>> len(paper_combinations())
    235
    """
    return tuple(
        (float(mu), float(sigma))
        for mu in range(20, 41)
        for sigma in range(0, paper_sigma_max(mu) + 1)
    )


def parse_values(spec: str | float | int | Sequence[float], *, name: str) -> tuple[float, ...]:
    """Values from ``"a,b,c"``, ``"start:stop:step"`` (inclusive), a number or a list.

    Examples
    --------
    >>> parse_values("20:24:2", name="mu")
    (20.0, 22.0, 24.0)
    >>> parse_values("1, 2.5", name="mu")
    (1.0, 2.5)
    """
    if isinstance(spec, int | float) and not isinstance(spec, bool):
        values: list[float] = [float(spec)]
    elif isinstance(spec, str):
        text = spec.strip()
        if ":" in text:
            parts = _floats(text.split(":"), spec, name)
            if len(parts) != 3:
                raise _unreadable(spec, name)
            start, stop, step = parts
            if not (step > 0 and stop >= start):
                raise InputError(
                    f"{name} range {spec!r} needs step > 0 and stop >= start "
                    "(start:stop:step, stop included)"
                )
            count = math.floor((stop - start) / step + 1e-9) + 1
            values = [start + k * step for k in range(count)]
        else:
            values = _floats([p for p in text.split(",") if p.strip()], spec, name)
    else:
        try:
            values = [float(v) for v in spec]  # type: ignore[union-attr]
        except (TypeError, ValueError):
            raise InputError(f"{name} values must be numbers (got {spec!r})") from None
    if not values:
        raise InputError(f"no {name} values given; the grid would be empty")
    bad = [v for v in values if not math.isfinite(v)]
    if bad:
        raise InputError(f"{name} values must be finite (got {bad[0]!r})")
    return tuple(round(v, 12) for v in values)


def _unreadable(spec: object, name: str) -> InputError:
    return InputError(
        f"cannot read {name} values {spec!r}; give a list 'a,b,c' or a range 'start:stop:step'"
    )


def _floats(parts: list[str], spec: object, name: str) -> list[float]:
    try:
        return [float(p) for p in parts]
    except ValueError:
        raise _unreadable(spec, name) from None


def scene_seed(base_seed: int, mu: float, sigma: float, repeat: int) -> int:
    """Stream seed of one scene, derived from the base seed, mu, sigma and the repeat.

    mu and sigma enter in units of 1e-9, so a seed never depends on how a grid was
    written down (``"20:22:1"`` or ``"20,21,22"``).
    """
    key = [check_seed(base_seed), round(mu * 1e9), round(sigma * 1e9), int(repeat)]
    state = np.random.SeedSequence(key).generate_state(2, dtype=np.uint32)
    return (int(state[0]) << 31) ^ int(state[1])


#: The domain class of each dimension a sweep deposits in (a strip of disks, a box of
#: spheres).
_DOMAIN_OF_DIM: dict[int, type[Domain]] = {cls.dim: cls for cls in DOMAINS.values()}
#: The dimensions a sweep deposits in: 2 (disks on a strip), 3 (spheres in a box).
DIMS: tuple[int, ...] = tuple(sorted(_DOMAIN_OF_DIM))


def _check_dim(dim: object) -> int:
    if isinstance(dim, bool) or dim not in DIMS:
        raise InputError(f"dim must be 2 (disks) or 3 (spheres) (got {dim!r})")
    return int(dim)  # type: ignore[call-overload]


@dataclass(frozen=True)
class Scene:
    """One pack of a sweep: a PSD, a stream seed, a domain and a boundary.

    ``dim`` 2 deposits disks on a strip of the given width; 3 deposits spheres in the
    periodic square box of side ``width`` (radii weighted by ``1/r^3``).
    """

    mu: float
    sigma: float
    repeat: int
    seed: int
    width: float
    height: float
    boundary: str
    law: str
    dim: int = 2

    @property
    def s(self) -> float:
        """Relative standard deviation sigma/mu."""
        return self.sigma / self.mu

    @property
    def domain(self) -> Domain:
        """The strip (its width and boundary) or the box the scene is deposited in."""
        return _DOMAIN_OF_DIM[self.dim](self.width, self.boundary)  # type: ignore[arg-type]

    @property
    def key(self) -> tuple[float, float, int, str]:
        """What identifies the scene within its sweep."""
        return (self.mu, self.sigma, self.repeat, self.boundary)


@dataclass(frozen=True)
class SceneResult:
    """What a deposited scene measured.

    A pack too shallow for a bulk window has ``porosity``, ``y0`` and ``y1`` None and
    ``undefined`` saying why (and the fix); it is a result all the same.
    """

    scene: Scene
    porosity: float | None
    y0: float | None
    y1: float | None
    disks: int
    seconds: float
    stop: str
    undefined: str | None = None

    def row(self) -> dict[str, Any]:
        """One flat record: the scene's fields, s, and the measurements."""
        out = asdict(self.scene)
        out["s"] = self.scene.s
        out.update(
            porosity=self.porosity, y0=self.y0, y1=self.y1, disks=self.disks,
            seconds=self.seconds, stop=self.stop,
        )  # fmt: skip
        if self.undefined is not None:
            out["porosity_undefined"] = self.undefined
        return out


#: Keys `SweepConfig.to_dict` leaves out at their default, so a record reads as the ones
#: written before the key existed (stores of disk sweeps predate ``dim``).
_OMITTED_AT_DEFAULT: dict[str, Any] = {"dim": 2}


@dataclass(frozen=True)
class SweepConfig:
    """A sweep: combinations, repeats, domain, boundaries and law.

    Parameters
    ----------
    combinations : tuple of (mu, sigma)
        The PSDs of the grid.
    repeats : int
        Independent streams per combination.
    seed : int
        Base seed from which every scene's stream seed is derived.
    width, height : float, optional
        A fixed domain for every scene.
    width_per_mu, height_per_mu : float, optional
        A domain scaled with mu instead (``width = width_per_mu * mu``).
    boundaries : tuple of str
        ``("periodic",)``, ``("walls",)`` or both.
    law : str
        PSD law.
    dim : {2, 3}
        Disks on a strip (2) or spheres in a periodic square box of side ``width`` (3),
        with the PSD weighted by ``1/r^dim``. Only periodic sides in 3D.

    Examples
    --------
    >>> cfg = PAPER
    >>> len(cfg.scenes()), cfg.width, cfg.height
    (235, 4000.0, 3000.0)
    >>> len(replace(cfg, repeats=8).scenes())
    1880
    >>> PAPER_3D.dim, PAPER_3D.domain(20.0)
    (3, (320.0, 960.0))
    """

    combinations: tuple[tuple[float, float], ...]
    repeats: int = 1
    seed: int = 0
    width: float | None = None
    height: float | None = None
    width_per_mu: float | None = None
    height_per_mu: float | None = None
    boundaries: tuple[str, ...] = ("periodic",)
    law: str = "weighted-normal"
    dim: int = 2
    name: str = field(default="custom", compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "dim", _check_dim(self.dim))
        combos = tuple((float(m), float(s)) for m, s in self.combinations)
        if not combos:
            raise InputError("the grid is empty: give at least one (mu, sigma) combination")
        if len(set(combos)) != len(combos):
            raise InputError("the grid lists a (mu, sigma) combination twice")
        object.__setattr__(self, "combinations", combos)
        object.__setattr__(self, "repeats", check_integer("repeats", self.repeats, low=1))
        object.__setattr__(self, "seed", check_seed(self.seed))
        fixed = self.width is not None or self.height is not None
        scaled = self.width_per_mu is not None or self.height_per_mu is not None
        if fixed == scaled:
            raise InputError(
                "give the domain either as width and height, or as width_per_mu and "
                "height_per_mu (scaled with mu), not both and not neither"
            )
        pair = ("width", "height") if fixed else ("width_per_mu", "height_per_mu")
        for name in pair:
            value = getattr(self, name)
            if value is None:
                raise InputError(f"{name} is missing: give both {pair[0]} and {pair[1]}")
            object.__setattr__(self, name, check_positive(name, value))
        bounds = tuple(self.boundaries)
        if (
            not bounds
            or any(b not in BOUNDARIES for b in bounds)
            or len(set(bounds)) < len(bounds)
        ):
            raise InputError(
                f"boundaries must be distinct values from {', '.join(BOUNDARIES)} "
                f"(got {self.boundaries!r})"
            )
        try:
            for boundary in bounds:
                _DOMAIN_OF_DIM[self.dim](1.0, boundary)  # type: ignore[arg-type]
        except InputError:
            raise InputError(
                f"a box of spheres is periodic in x and y (got boundaries {', '.join(bounds)}); "
                "drop the walls for a sweep of spheres (dim 3)"
            ) from None
        object.__setattr__(self, "boundaries", bounds)
        for mu, sigma in combos:
            try:
                psd = make_psd(self.law, mu, sigma, weight_exponent=self.dim)
            except InputError as exc:
                raise InputError(f"combination mu={mu:g}, sigma={sigma:g}: {exc}") from None
            width, _ = self.domain(mu)
            if width < 4.0 * 2.0 * psd.rmax:
                raise InputError(
                    f"combination mu={mu:g}, sigma={sigma:g}: the domain width {width:g} is "
                    f"less than 4 largest diameters ({8.0 * psd.rmax:g}); widen the domain"
                )

    def domain(self, mu: float) -> tuple[float, float]:
        """Width and height of the scenes of mean radius ``mu``."""
        if self.width is not None and self.height is not None:
            return self.width, self.height
        assert self.width_per_mu is not None and self.height_per_mu is not None
        return self.width_per_mu * mu, self.height_per_mu * mu

    def scenes(self) -> list[Scene]:
        """Every scene of the sweep, in grid order (combination, repeat, boundary)."""
        out = []
        for mu, sigma in self.combinations:
            width, height = self.domain(mu)
            for repeat in range(self.repeats):
                seed = scene_seed(self.seed, mu, sigma, repeat)
                for boundary in self.boundaries:
                    out.append(
                        Scene(
                            mu, sigma, repeat, seed, width, height, boundary, self.law,
                            self.dim,
                        )
                    )  # fmt: skip
        return out

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable record of the sweep (what a results store is tied to).

        ``dim`` appears only for spheres, so a disk sweep's record is the one stores
        written before spheres existed hold (and they resume unchanged).
        """
        out = asdict(self)
        out["combinations"] = [list(c) for c in self.combinations]
        out["boundaries"] = list(self.boundaries)
        del out["name"]
        for key, default in _OMITTED_AT_DEFAULT.items():
            if out[key] == default:
                del out[key]
        return out

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], *, name: str = "custom") -> SweepConfig:
        """Build a sweep from a mapping such as a parsed TOML file.

        Keys: ``mu`` and ``sigma`` (lists, ``"start:stop:step"`` ranges or numbers; sigma
        may also be ``"paper"`` for 0..sigma_max(mu) of the note), or ``combinations``
        (a list of [mu, sigma] pairs); ``repeats``, ``seed``, ``width``, ``height``,
        ``width_per_mu``, ``height_per_mu``, ``boundaries`` (or ``boundary``), ``law``,
        ``dim`` (2 or 3; a preset then means its version in that dimension).
        """
        known = {
            "mu", "sigma", "combinations", "repeats", "seed", "width", "height",
            "width_per_mu", "height_per_mu", "boundaries", "boundary", "law", "preset",
            "dim",
        }  # fmt: skip
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError(
                f"unknown sweep key {unknown[0]!r}; known keys: {', '.join(sorted(known))}"
            )
        dim = _check_dim(data.get("dim", 2))
        base: dict[str, Any] = {}
        if "preset" in data:
            base = preset(str(data["preset"]), dim=dim).to_dict()
            name = str(data["preset"])
        merged = dict(base)
        merged["dim"] = dim
        if "combinations" in data:
            if "mu" in data or "sigma" in data:
                raise InputError("give either combinations or mu and sigma, not both")
            try:
                merged["combinations"] = [(float(m), float(s)) for m, s in data["combinations"]]
            except (TypeError, ValueError):
                raise InputError("combinations must be a list of [mu, sigma] pairs") from None
        elif "mu" in data or "sigma" in data:
            mus = parse_values(data["mu"], name="mu") if "mu" in data else _mus_of(base)
            sigma = data.get("sigma", None if base else "paper")
            merged["combinations"] = _grid(mus, sigma, base)
        if "combinations" not in merged:
            raise InputError("the grid is empty: give mu and sigma values, or a preset")
        # an explicit domain of one kind replaces the other kind
        if {"width", "height"} & data.keys():
            merged.update(width_per_mu=None, height_per_mu=None)
        if {"width_per_mu", "height_per_mu"} & data.keys():
            merged.update(width=None, height=None)
        for key in ("repeats", "seed", "law", "width", "height", "width_per_mu", "height_per_mu"):
            if key in data:
                merged[key] = data[key]
        if "boundary" in data and "boundaries" in data:
            raise InputError("give boundary or boundaries, not both")
        if "boundary" in data:
            b = data["boundary"]
            merged["boundaries"] = BOUNDARIES if b == "both" else (b,)
        elif "boundaries" in data:
            merged["boundaries"] = data["boundaries"]
        merged["boundaries"] = tuple(merged.get("boundaries", ("periodic",)))
        merged["combinations"] = tuple(tuple(c) for c in merged["combinations"])
        return cls(**merged, name=name)


def _mus_of(base: Mapping[str, Any]) -> tuple[float, ...]:
    combos = base.get("combinations")
    if not combos:
        raise InputError("give mu values (for example mu = '20:40:1')")
    return tuple(sorted({float(m) for m, _ in combos}))


def _grid(
    mus: Iterable[float], sigma: object, base: Mapping[str, Any]
) -> tuple[tuple[float, float], ...]:
    """The (mu, sigma) pairs for mu values and a sigma spec ("paper" or values)."""
    out: list[tuple[float, float]] = []
    for mu in mus:
        if sigma is None:  # keep the preset's sigmas for this mu
            sigmas = sorted({sg for m, sg in base["combinations"] if m == mu})
            if not sigmas:
                raise InputError(
                    f"mu={mu:g} is not in the preset; give sigma values for it as well"
                )
        elif sigma == "paper":
            if mu != int(mu):
                raise InputError(f"sigma = 'paper' needs whole mu values (got mu={mu:g})")
            sigmas = [float(k) for k in range(paper_sigma_max(int(mu)) + 1)]
        else:
            sigmas = list(parse_values(sigma, name="sigma"))  # type: ignore[arg-type]
        for sig in sigmas:
            if not sig < mu / 2:
                raise InputError(
                    f"sigma={sig:g} is too large for mu={mu:g}: the PSD needs mu - 2 sigma > 0 "
                    f"(sigma < {mu / 2:g}); lower the sigma range"
                )
            out.append((float(mu), float(sig)))
    return tuple(out)


#: The method note's study: 235 combinations, one pack each on a 4000 x 3000 strip.
PAPER = SweepConfig(
    combinations=paper_combinations(),
    repeats=1,
    seed=0,
    width=4000.0,
    height=3000.0,
    boundaries=("periodic",),
    name="paper",
)

#: The note's 235 combinations in 3D: one pack each in a periodic box of side 8 mean
#: diameters (16 mu) and target height 24 mean diameters (48 mu). Why this box:
#: docs/benchmarks.md, "Spheres (3D)": a single pack's porosity error of 0.0012 to 0.0020
#: for s up to 0.4, and a side above the 4 largest diameters (6.8 d) of the grid's widest
#: PSD.
PAPER_3D = SweepConfig(
    combinations=paper_combinations(),
    repeats=1,
    seed=0,
    width_per_mu=16.0,
    height_per_mu=48.0,
    boundaries=("periodic",),
    dim=3,
    name="paper",
)

PRESETS: dict[str, SweepConfig] = {"paper": PAPER}
PRESETS_3D: dict[str, SweepConfig] = {"paper": PAPER_3D}
_PRESETS_OF_DIM: dict[int, dict[str, SweepConfig]] = {2: PRESETS, 3: PRESETS_3D}


def preset(name: str, *, dim: int = 2) -> SweepConfig:
    """The preset sweep ``name`` in dimension ``dim`` (``"paper"``: `PAPER`, `PAPER_3D`).

    Examples
    --------
    >>> preset("paper", dim=3) is PAPER_3D
    True
    """
    table = _PRESETS_OF_DIM[_check_dim(dim)]
    if name not in table:
        raise InputError(f"unknown preset {name!r}; known: {', '.join(table)}")
    return table[name]


def run_scene(scene: Scene) -> SceneResult:
    """Deposit one scene and measure its bulk porosity (for spheres: ``y0, y1`` are the
    window's heights z0, z1 and ``disks`` counts spheres).

    A pack without a bulk window (too shallow) gives a result with the porosity undefined
    and the reason, not an error.
    """
    from porepack.engines.native.deposition import deposit_stream

    start = time.perf_counter()
    psd = make_psd(scene.law, scene.mu, scene.sigma, weight_exponent=scene.dim)
    stream = ParticleStream(seed=scene.seed, psd=psd, domain=scene.domain)
    packing = deposit_stream(stream, height=scene.height)
    try:
        window = measure.default_window(packing)
    except InputError as exc:
        return SceneResult(
            scene=scene, porosity=None, y0=None, y1=None, disks=packing.n,
            seconds=time.perf_counter() - start, stop=packing.stop,
            undefined=f"{exc} (a sweep measures the default window only: raise height or "
            "height_per_mu)",
        )  # fmt: skip
    porosity = measure.porosity(packing, window)
    seconds = time.perf_counter() - start
    return SceneResult(
        scene=scene,
        porosity=porosity,
        y0=window[0],
        y1=window[1],
        disks=packing.n,
        seconds=seconds,
        stop=packing.stop,
    )


def boundary_packs(
    *, mu: float, sigma: float, width: float, height: float, seed: int
) -> dict[str, Packing]:
    """One stream of the method note's law deposited with periodic sides and with walls
    (the packs of `porepack.viz.study.boundary_effect`), by boundary."""
    from porepack.engines.native.deposition import deposit_stream

    psd = make_psd("weighted-normal", mu, sigma)
    return {
        b: deposit_stream(ParticleStream(seed, psd, Strip(width, b)), height=height)
        for b in ("periodic", "walls")
    }


def profile_packs(
    *, mu: float, s_values: Sequence[float], width: float, height: float, seed: int, dim: int = 2
) -> dict[float, Packing]:
    """Packs of mean radius ``mu`` for each relative spread ``s`` (disks on a strip, or
    spheres with ``dim=3`` in the box of side ``width``): the packs of
    `porepack.viz.study.porosity_profiles`, by s."""
    from porepack.engines.native.deposition import simulate

    return {
        s: simulate(mu=mu, sigma=s * mu, width=width, height=height, seed=seed, dim=dim)
        for s in s_values
    }


def with_overrides(config: SweepConfig, **changes: Any) -> SweepConfig:
    """A copy of ``config`` with the given fields replaced (None values are ignored)."""
    return replace(config, **{k: v for k, v in changes.items() if v is not None})
