"""Fingerprints of the physics replays: sha256 of the packs they build on small fixed streams.

Run from the repository root::

    python benchmarks/replay_fingerprints.py            # every case
    python benchmarks/replay_fingerprints.py pymunk     # the cases whose name has "pymunk"

Each case replays a few dozen grains (pymunk frozen and collective, Bullet frozen and
collective, MuJoCo frozen; streams on a periodic strip and box, a strip with walls, and a
given sequence whose drops straddle the seams) and prints one line per case: the name, the
number of grains, the stop reason and four digests, of

- ``pack``: the centres (x, y and z) and radii of the pack, as float64 bytes;
- ``rest``: the rest centres, the contacts and the unsettled indices;
- ``info``: every deterministic entry of ``info`` (all but the wall clock) as canonical JSON,
  floats written with ``repr`` so one changed bit changes the digest;
- ``numbers``: the same entries, printed beside the digests for a reader.

``tests/test_replay_fingerprints.py`` holds the digests and fails on any change: a refactor
of the replays must keep them bit for bit.
"""

from __future__ import annotations

import hashlib
import json
import sys
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from porepack.domain import Box, Strip
from porepack.engines.base import EngineRun
from porepack.engines.registry import get_engine
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream

#: Entries of ``info`` that are not a function of the stream (wall-clock time).
NOT_DETERMINISTIC = ("clock",)


@dataclass(frozen=True)
class Case:
    """One replay: an engine with parameters and what it replays."""

    name: str
    engine: str
    params: dict[str, Any]
    run: Callable[[Any], EngineRun]


def _stream(seed: int, domain: Strip | Box, s: float = 0.2, exponent: int = 2) -> ParticleStream:
    return ParticleStream(seed, WeightedNormalPSD(1.0, s, weight_exponent=exponent), domain)


def _on_stream(
    stream: ParticleStream, height: float, max_grains: int
) -> Callable[[Any], EngineRun]:
    def run(engine: Any) -> EngineRun:
        return engine.replay(stream, height=height, max_grains=max_grains)  # type: ignore[no-any-return]

    return run


def _disk_sequence(engine: Any) -> EngineRun:
    x = np.array([0.2, 13.9, 7.0, 0.6, 13.5, 3.3, 10.1, 0.1, 6.9, 13.95])
    r = np.array([1.0, 0.8, 1.2, 0.9, 1.1, 1.0, 0.7, 1.3, 1.0, 0.9])
    return engine.replay_sequence(x, r, width=14.0, height=30.0)  # type: ignore[no-any-return]


def _sphere_sequence(engine: Any) -> EngineRun:
    x = np.array([0.2, 11.9, 6.0, 0.5, 11.5, 3.3, 9.1, 0.1, 6.0, 11.95, 5.0, 0.3])
    y = np.array([0.3, 11.8, 6.0, 11.7, 0.2, 9.0, 3.1, 0.1, 0.2, 6.0, 11.9, 5.0])
    r = np.array([1.0, 0.8, 1.2, 0.9, 1.1, 1.0, 0.7, 1.3, 1.0, 0.9, 1.1, 0.8])
    return engine.replay_sequence(x, y, r, width=12.0, height=30.0)  # type: ignore[no-any-return]


def cases() -> list[Case]:
    """The fixed cases, fast (a few seconds each)."""
    strip, walls, box = Strip(14.0), Strip(12.0, "walls"), Box(12.0)
    collective2 = {"settle": "collective", "hold_time": 5.0}
    collective3 = {"settle": "collective", "hold_time": 2.0}
    out = [
        Case("pymunk-frozen-seed1", "pymunk", {}, _on_stream(_stream(1, strip), 8.0, 40)),
        Case(
            "pymunk-frozen-band", "pymunk", {"band_depth": 1.0},
            _on_stream(_stream(2, strip, 0.35), 30.0, 150),
        ),
        Case("pymunk-frozen-walls", "pymunk", {}, _on_stream(_stream(3, walls), 30.0, 30)),
        Case("pymunk-frozen-sequence", "pymunk", {}, _disk_sequence),
        Case(
            "pymunk-frozen-unsettled", "pymunk", {"max_time": 1.0},
            _on_stream(_stream(4, strip), 30.0, 15),
        ),
        Case(
            "pymunk-collective-seed1", "pymunk", collective2,
            _on_stream(_stream(1, strip), 8.0, 30),
        ),
        Case(
            "pymunk-collective-deep", "pymunk", {"settle": "collective", "freeze_depth": 0.5,
            "band_depth": 1.0}, _on_stream(_stream(2, strip, 0.35), 30.0, 80),
        ),
        Case(
            "pymunk-collective-walls", "pymunk", {"settle": "collective"},
            _on_stream(_stream(3, walls), 30.0, 20),
        ),
        Case("pymunk-collective-sequence", "pymunk", {"settle": "collective"}, _disk_sequence),
        Case("bullet-frozen-seed1", "bullet", {}, _on_stream(_stream(1, box, 0.2, 3), 30.0, 30)),
        Case(
            "bullet-frozen-band", "bullet", {"band_depth": 1.0},
            _on_stream(_stream(2, box, 0.2, 3), 30.0, 130),
        ),
        Case("bullet-frozen-sequence", "bullet", {}, _sphere_sequence),
        Case(
            "bullet-frozen-unsettled", "bullet", {"max_time": 1.0},
            _on_stream(_stream(4, box, 0.2, 3), 30.0, 10),
        ),
        Case(
            "bullet-collective-seed1", "bullet", collective3,
            _on_stream(_stream(1, box, 0.2, 3), 30.0, 20),
        ),
        Case(
            "bullet-collective-deep", "bullet", {"settle": "collective", "freeze_depth": 0.5,
            "band_depth": 1.0}, _on_stream(_stream(2, box, 0.2, 3), 30.0, 80),
        ),
        Case("bullet-collective-sequence", "bullet", {"settle": "collective"}, _sphere_sequence),
        Case("mujoco-frozen-seed1", "mujoco", {}, _on_stream(_stream(1, box, 0.2, 3), 30.0, 30)),
        Case(
            "mujoco-frozen-band", "mujoco", {"band_depth": 1.0},
            _on_stream(_stream(2, box, 0.2, 3), 30.0, 130),
        ),
        Case("mujoco-frozen-sequence", "mujoco", {}, _sphere_sequence),
        Case(
            "mujoco-frozen-unsettled", "mujoco", {"max_time": 1.0},
            _on_stream(_stream(4, box, 0.2, 3), 30.0, 10),
        ),
    ]  # fmt: skip
    return out


def _canonical(value: Any) -> Any:
    """``value`` with arrays as lists and floats as their ``repr`` (exact)."""
    if isinstance(value, dict):
        return {str(k): _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, np.ndarray):
        return [_canonical(v) for v in value.tolist()]
    if isinstance(value, list | tuple):
        return [_canonical(v) for v in value]
    if isinstance(value, float | np.floating):
        return repr(float(value))
    if isinstance(value, np.integer):
        return int(value)
    return value


def _digest(*arrays: np.ndarray) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
        h.update(b"|")
    return h.hexdigest()[:16]


def numbers(run: EngineRun) -> dict[str, Any]:
    """The deterministic entries of ``run.info``, canonical (the settle times as a digest)."""
    info = {k: v for k, v in run.info.items() if k not in NOT_DETERMINISTIC}
    info["settle_time"] = _digest(np.asarray(info["settle_time"], dtype=float))
    return _canonical(info)  # type: ignore[no-any-return]


def fingerprint(run: EngineRun, warned: list[str]) -> dict[str, Any]:
    """The digests of one run and the warnings it gave (see the module docstring)."""
    p = run.packing
    rest = np.zeros(0) if run.rest_centres is None else np.asarray(run.rest_centres, float)
    contacts = np.zeros(0, np.int64) if run.contacts is None else run.contacts
    return {
        "n": p.n,
        "stop": p.stop,
        "pack": _digest(*(np.asarray(a, float) for a in (p.x, p.y, p.z, p.r) if a is not None)),
        "rest": _digest(rest, np.asarray(contacts, np.int64), np.asarray(run.unsettled)),
        "info": hashlib.sha256(json.dumps([numbers(run), warned]).encode()).hexdigest()[:16],
    }


def replay_case(case: Case) -> tuple[EngineRun, list[str]]:
    """The run of one case and the messages of the warnings it gave."""
    engine = get_engine(case.engine, **case.params)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = case.run(engine)
    return run, [f"{type(w.message).__name__}: {w.message}" for w in caught]


def run_case(case: Case) -> dict[str, Any]:
    """The fingerprint of one case."""
    return fingerprint(*replay_case(case))


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    for case in cases():
        if args and not any(a in case.name for a in args):
            continue
        run, warned = replay_case(case)
        fp = fingerprint(run, warned)
        print(f"    {json.dumps(case.name)}: {json.dumps(fp)},")
        shown = {k: v for k, v in numbers(run).items() if k != "config"}
        print(f"    # {json.dumps(shown)} {warned}")


if __name__ == "__main__":
    main()
