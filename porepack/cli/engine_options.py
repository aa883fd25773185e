"""The engine of ``porepack validate`` from its options: the engine parameters, the settling
protocol (``--settle``, ``--freeze-depth``, ``--hold-time``, ``--rate``), ``--set
NAME=VALUE`` for any other parameter, the dimensions each engine replays and the
libraries it needs.

`add_engine_options` declares the options on the ``validate`` parser; `engine_from_args`
builds the engine from them (or raises `InputError` in one line); `require_engine_library`
imports what the engine needs before anything is written.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from typing import TYPE_CHECKING, Any

import porepack.cli.common as common
from porepack.errors import InputError

if TYPE_CHECKING:
    from porepack.engines.base import Engine

__all__ = [
    "ENGINE_DIMS",
    "ENGINE_OPTIONS",
    "SETTLE_CHOICES",
    "add_engine_options",
    "engine_from_args",
    "frozen_twin_of",
    "is_collective",
    "parse_setting",
    "require_engine_library",
]

#: Engine parameter options: option name -> (config field, type name, help). Most are
#: fields of PymunkConfig; --rolling-friction, --erp and --rest-move are BulletConfig's,
#: --restitution and --rate the lammps engine's (an engine given a parameter it lacks says
#: so). Any other parameter of an engine is given by --set NAME=VALUE.
_ROLLING_HELP = "bullet: rolling resistance, in rbar; lammps: coefficient mu_r (>= 0; 0.1)"
_RATE_HELP = (
    "lammps --settle rain: grains released per unit area per unit time, in mean radii and "
    "sqrt(rbar/g) (> 0; 0.01)"
)
ENGINE_OPTIONS: dict[str, tuple[str, str, str]] = {
    "--friction": ("friction", "float", "Coulomb friction of contacts (>= 0; lammps 0.5)"),
    "--elasticity": ("elasticity", "float", "restitution in [0, 1]"),
    "--damping": ("damping", "float", "velocity decay rate, per sqrt(rbar/g)"),
    "--dt": ("dt", "float", "time between rest checks, units of sqrt(rbar/g) (> 0)"),
    "--substeps": ("substeps", "int", "pymunk steps per dt (>= 1)"),
    "--iterations": ("iterations", "int", "solver iterations per step (>= 1)"),
    "--slop": ("slop", "float", "collision slop, units of the mean radius (>= 0)"),
    "--rest-speed": ("rest_speed", "float", "rest speed, units of sqrt(g rbar) (> 0)"),
    "--rest-time": ("rest_time", "float", "time a grain must stay quiet to be at rest"),
    "--max-time": ("max_time", "float", "a grain still moving after this is frozen"),
    "--band-depth": ("band_depth", "float", "keep settled grains this many d_max deep"),
    "--rolling-friction": ("rolling_friction", "float", _ROLLING_HELP),
    "--erp": ("erp", "float", "bullet: fraction of a penetration corrected per step"),
    "--rest-move": ("rest_move", "float", "bullet: a sphere still within this many radii"),
    "--restitution": ("restitution", "float", "lammps: restitution, in (0, 1] (0.3)"),
    "--rate": ("rate", "float", _RATE_HELP),
}

#: The grains each physics engine replays: 2 (disks on a strip) or 3 (spheres in a box).
ENGINE_DIMS: dict[str, tuple[int, ...]] = {
    "pymunk": (2,), "bullet": (3,), "mujoco": (3,), "lammps": (2, 3),
}  # fmt: skip
#: The optional library each engine's comparison needs (the union areas of disks: shapely).
_ENGINE_LIBRARIES: dict[str, str] = {"pymunk": "shapely", "bullet": "pybullet", "mujoco": "mujoco"}
#: What the comparison of an engine without its own library needs, by dimension: the
#: union areas of disks (shapely); spheres are measured exactly without it.
_UNION_LIBRARY: dict[int, str | None] = {2: "shapely", 3: None}
#: The engine that holds every finished pack (any --settle) and its default --hold-time.
_HOLDING_ENGINE, _DEFAULT_HOLD = "lammps", 10.0
#: How to fix a --dim that does not match the engine, by the engine's dimension.
_DIM_FIX: dict[int, str] = {2: "drop --dim 3 (or use --engine bullet)", 3: "add --dim 3"}


def _finite(kind: str) -> Any:
    def convert(text: str) -> float | int:
        try:
            value: float | int = int(text) if kind == "int" else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {kind_name}") from None
        if kind == "float" and not math.isfinite(value) and text.strip().lower() != "inf":
            raise argparse.ArgumentTypeError(f"must be a number (got {text!r})")
        return value

    kind_name = "an integer" if kind == "int" else "a number"
    return convert


#: The values of ``--settle`` (the engines' ``settle`` field); rain is the lammps engine's.
SETTLE_CHOICES = ("frozen", "collective", "rain")


def _add_settle_options(group: Any, number: Any) -> None:
    """Declare ``--settle``, ``--freeze-depth`` and ``--hold-time`` (``number`` converts
    the depth and the time)."""
    group.add_argument(
        "--settle",
        choices=SETTLE_CHOICES,
        default=None,
        help="frozen (default): settled grains are static; collective: they stay dynamic "
        "down to --freeze-depth, and each seed also gets a frozen replay; rain (lammps "
        "only): grains released at --rate, many in flight, judged as collective",
    )
    group.add_argument(
        "--freeze-depth",
        type=number,
        default=None,
        metavar="D",
        help="with --settle collective: freeze grains D largest diameters below the "
        "surface (> 0, or inf; default 1)",
    )
    group.add_argument(
        "--hold-time",
        type=number,
        default=None,
        metavar="T",
        help="with --settle collective (lammps: any --settle): after the last drop, hold "
        "the pile T time units with nothing dropped and report how far its grains creep "
        f"(default 0: no hold; lammps {_DEFAULT_HOLD:g})",
    )
    group.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        dest="settings",
        help="any other engine parameter (repeatable), e.g. --set normal=hertz for lammps "
        "or --set cone=pyramidal for mujoco; VALUE is read as a number, true/false or none "
        "where it is one, else as text",
    )


def is_collective(args: argparse.Namespace) -> bool:
    """True for ``--settle collective`` and ``--settle rain`` (settled grains stay dynamic)."""
    return getattr(args, "settle", None) in ("collective", "rain")


def _settle_params(args: argparse.Namespace) -> dict[str, Any]:
    """The engine parameters ``settle``, ``freeze_depth`` and ``hold_time`` that were given
    (the lammps engine's ``hold_time`` defaults to ``_DEFAULT_HOLD``)."""
    depth = getattr(args, "freeze_depth", None)
    hold = getattr(args, "hold_time", None)
    holding = getattr(args, "engine", None) == _HOLDING_ENGINE
    if getattr(args, "settle", None) == "rain" and not holding:
        raise InputError(
            f"--settle rain is the lammps engine's (grains released at a rate); use "
            f"--engine lammps, or --settle collective with --engine {args.engine}"
        )
    if getattr(args, "rate", None) is not None and getattr(args, "settle", None) != "rain":
        raise InputError("--rate only applies to --settle rain; add --settle rain or drop --rate")
    checks = [(depth, "--freeze-depth")] + ([] if holding else [(hold, "--hold-time")])
    for value, option in checks:
        if value is not None and not is_collective(args):
            raise InputError(
                f"{option} only applies to collective settling; add --settle collective "
                f"or drop {option}"
            )
    if holding and hold is None:
        hold = _DEFAULT_HOLD
    params: dict[str, Any] = {}
    if getattr(args, "settle", None) is not None:
        params["settle"] = args.settle
    if depth is not None:
        params["freeze_depth"] = depth
    if hold is not None:
        params["hold_time"] = hold
    return params


def frozen_twin_of(engine: Engine, twin: Any) -> Engine:
    """The frozen replay beside a collective one: ``twin(engine)`` for engines with a
    config, the same lammps engine with ``settle="frozen"`` and no hold test."""
    if dataclasses.is_dataclass(engine) and hasattr(engine, "settle"):
        return dataclasses.replace(engine, settle="frozen", hold_time=0.0)  # type: ignore[no-any-return]
    return twin(engine)  # type: ignore[no-any-return]


def parse_setting(text: str) -> tuple[str, Any]:
    """``NAME=VALUE`` of ``--set`` as a name and a value: an int, a float, True/False
    (``true``/``false``), None (``none``) or the text itself.

    Examples
    --------
    >>> parse_setting("normal=hertz"), parse_setting("overlap=0.002")
    (('normal', 'hertz'), ('overlap', 0.002))
    """
    name, sep, value = text.partition("=")
    name = name.strip().replace("-", "_")
    if not sep or not name.isidentifier():
        raise InputError(f"--set {text!r}: give NAME=VALUE, e.g. --set normal=hertz")
    words = {"true": True, "false": False, "none": None}
    if value.strip().lower() in words:
        return name, words[value.strip().lower()]
    for kind in (int, float):
        try:
            return name, kind(value)
        except ValueError:
            pass
    return name, value


def engine_from_args(args: argparse.Namespace) -> Engine:
    """The physics engine of ``--engine`` with the engine options given."""
    from porepack.engines.registry import get_engine

    params = {
        field: getattr(args, option[2:].replace("-", "_"))
        for option, (field, _, _) in ENGINE_OPTIONS.items()
        if getattr(args, option[2:].replace("-", "_")) is not None
    }
    params.update(_settle_params(args))
    for text in getattr(args, "settings", None) or []:
        name, value = parse_setting(text)
        if name in params:
            raise InputError(f"--set {text!r}: {name} is given twice; give it once")
        params[name] = value
    engine = get_engine(args.engine, **params)
    if engine.name == "native":
        raise InputError("--engine native compares the rule with itself; use --engine pymunk")
    dims = ENGINE_DIMS.get(engine.name, (2,))
    if args.dim not in dims:
        dim = dims[0]
        grains = common.GRAINS[dim].domain.grains
        fix = _DIM_FIX[dim]
        raise InputError(f"--engine {engine.name} replays {grains} (dim {dim}); {fix}")
    return engine


def require_engine_library(name: str, dim: int) -> None:
    """Import the libraries the engine ``name`` needs in ``dim`` dimensions (the lammps
    engine: LAMMPS through its loader), or raise `InputError` naming the extra to install."""
    from porepack.optional import require

    if name == _HOLDING_ENGINE:
        from porepack.engines.dem.loader import load_lammps

        load_lammps()
    library = _ENGINE_LIBRARIES.get(name) or _UNION_LIBRARY[dim]
    if library is not None:
        require(library)


def add_engine_options(p: argparse.ArgumentParser) -> None:
    """Declare the engine parameters, the settling options and ``--set`` on ``p``."""
    eng = p.add_argument_group("engine parameters (defaults: docs/validation.md)")
    for option, (_, kind, text) in ENGINE_OPTIONS.items():
        eng.add_argument(option, type=_finite(kind), default=None, help=text)
    _add_settle_options(eng, _finite("float"))
