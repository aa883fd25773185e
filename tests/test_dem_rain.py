"""The rain DEM protocol: grains released at a rate, many in flight at once."""

from __future__ import annotations

import numpy as np
import pytest

from porepack.domain import Strip
from porepack.engines.dem import DemEngine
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


def test_rain_replay_invariants_and_hold() -> None:
    stream = ParticleStream(3, WeightedNormalPSD(1.0, 0.2), Strip(16.0))
    run = DemEngine(settle="rain", rate=0.05, hold_time=10.0).replay(stream, height=4.0)
    p = run.packing
    assert np.array_equal(p.r, stream.take(0, p.n)[1])  # the stream's grains, in order
    assert ((p.x >= 0) & (p.x < 16.0)).all() and (p.y > 0.9 * p.r).all()
    assert p.stop == "height" and run.info["unsettled"] == 0
    assert run.rest_centres is not None and run.rest_centres.shape == p.centres.shape
    # released at 0.05 per unit length and time on a strip of 16: 0.8 grains a time unit
    assert run.info["time"] >= (p.n - 1) / 0.8
    assert run.info["hold_creep_median"] < 1e-3 and run.info["hold_creep_max"] < 0.05


@pytest.mark.parametrize("rate", [0.0, -1.0, float("inf"), "fast"])
def test_bad_rate_refused(rate: object) -> None:
    with pytest.raises(InputError, match="rate"):
        DemEngine(settle="rain", rate=rate)  # type: ignore[arg-type]
