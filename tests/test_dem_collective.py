"""The collective DEM protocol: settled grains near the surface stay dynamic."""

from __future__ import annotations

import numpy as np
import pytest

from porepack.domain import Strip
from porepack.engines.dem import DemEngine, Material, RestCriterion
from porepack.engines.dem.collective import replay_collective
from porepack.engines.dem.frozen import replay_frozen
from porepack.engines.dem.loader import load_lammps
from porepack.errors import InputError
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream


@pytest.fixture(autouse=True, scope="module")
def _lammps() -> None:
    try:
        load_lammps()
    except InputError as exc:
        pytest.skip(f"LAMMPS is not installed: {exc}")


def _two_disks(start: int, count: int) -> tuple[np.ndarray, ...]:
    """Disk 0 at x = 4, disk 1 dropped half a radius off its top (scene units)."""
    x = np.array([4.0, 4.5])[start : start + count]
    return x, np.ones(x.size), np.ones(x.size, dtype=np.int8)


def _replay(protocol, **kw):  # type: ignore[no-untyped-def]
    return protocol(
        _two_disks, domain=Strip(12.0), rmax=1.0, height=100.0, max_grains=10, length=2,
        material=Material(), rest=RestCriterion(), **kw,
    )  # fmt: skip


def test_a_dropped_disk_pushes_a_loose_one_in_collective_mode_only() -> None:
    collective = _replay(replay_collective)
    frozen = _replay(replay_frozen)
    moved = np.abs(collective.centres[0] - collective.rest_centres[0]).max()
    assert moved > 1e-4  # pushed along the floor (rolling resistance holds it soon)
    assert collective.centres[0][0] < 4.0  # away from the grain that hit it
    assert frozen.rest_centres is None
    # frozen: disk 0 stays where it came to rest; disk 1 rolls off it to the floor
    assert frozen.centres[0][0] == pytest.approx(4.0, abs=1e-9)
    assert frozen.centres[1][1] == pytest.approx(1.0, abs=1e-2)


def test_collective_replay_invariants_and_hold() -> None:
    stream = ParticleStream(3, WeightedNormalPSD(1.0, 0.2), Strip(12.0))
    run = DemEngine(settle="collective", hold_time=10.0).replay(stream, height=3.0)
    p = run.packing
    assert run.rest_centres is not None and run.rest_centres.shape == p.centres.shape
    assert np.array_equal(p.r, stream.take(0, p.n)[1])
    assert ((p.x >= 0) & (p.x < 12.0)).all()
    assert p.stop == "height" and run.info["unsettled"] == 0
    assert run.info["hold_creep_median"] < 1e-3 and run.info["hold_creep_max"] < 0.05


@pytest.mark.parametrize(
    ("kw", "words"),
    [({"settle": "pour"}, "use one of"), ({"freeze_depth": 0.0}, "freeze_depth")],
)
def test_bad_protocol_options_refused(kw: dict[str, object], words: str) -> None:
    with pytest.raises(InputError, match=words):
        DemEngine(**kw)  # type: ignore[arg-type]
