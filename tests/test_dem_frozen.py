"""The frozen DEM protocol over porepack streams (2D and 3D), and the hold test."""

from __future__ import annotations

import numpy as np
import pytest

from porepack.domain import Box, Strip
from porepack.engines.dem import DemEngine
from porepack.engines.dem.loader import load_lammps
from porepack.engines.dem.material import Material, contact_time, normal_damping, stiffness
from porepack.engines.dem.session import LammpsSession
from porepack.errors import InputError
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream


@pytest.fixture(autouse=True, scope="module")
def _lammps() -> None:
    try:
        load_lammps()
    except InputError as exc:
        pytest.skip(f"LAMMPS is not installed: {exc}")


def _stream(dim: int, width: float, seed: int = 3) -> ParticleStream:
    domain = Strip(width) if dim == 2 else Box(width)
    return ParticleStream(seed, WeightedNormalPSD(1.0, 0.2, weight_exponent=dim), domain)


@pytest.mark.parametrize(("dim", "width", "height"), [(2, 12.0, 3.0), (3, 11.2, 1.5)])
def test_frozen_replay_invariants(dim: int, width: float, height: float) -> None:
    stream = _stream(dim, width)
    run = DemEngine().replay(stream, height=height)
    p = run.packing
    c = p.centres
    # same particles in the same order: the drop radii
    r = stream.take(0, p.n)[dim - 1]
    assert np.array_equal(p.r, r)
    assert ((c[:, :-1] >= 0) & (c[:, :-1] < width)).all()
    assert (c[:, -1] >= p.r * (1 - 2 * 0.005)).all()
    # the stop rule: only the last grain's centre is above the height
    assert p.stop == "height"
    assert (c[:-1, -1] <= height).all() and c[-1, -1] > height
    assert run.info["worst_overlap"] < 4 * 0.005
    assert run.info["unsettled"] == 0


def test_frozen_replay_is_reproducible() -> None:
    stream = _stream(2, 12.0)
    a = DemEngine().replay(stream, height=2.0).packing
    b = DemEngine().replay(stream, height=2.0).packing
    assert np.array_equal(a.centres, b.centres)


def test_first_grain_lands_on_the_floor_where_dropped() -> None:
    stream = _stream(3, 11.2)
    run = DemEngine().replay(stream, height=100.0, max_grains=1)
    x, y, r, _ = stream.take(0, 1)
    kn = run.info["kn"]  # scene units: mean radius 1, weight r^3
    unit = run.info["unit"]
    rs = r[0] / unit
    assert run.packing.stop == "max_grains"
    # at rest means slower than 1e-3: the centre is within about 1e-4 r of its equilibrium
    assert run.packing.z[0] == pytest.approx((rs - rs**3 / kn) * unit, abs=1e-4 * unit)
    assert run.packing.x[0] == pytest.approx(x[0], abs=1e-7)
    assert run.packing.y[0] == pytest.approx(y[0], abs=1e-7)


def test_walls_are_refused() -> None:
    stream = ParticleStream(1, WeightedNormalPSD(1.0, 0.2), Strip(12.0, "walls"))
    with pytest.raises(InputError, match="periodic domains only"):
        DemEngine().replay(stream, height=2.0)


def test_hold_test_on_a_small_pile() -> None:
    """A 2D pile of dynamic disks, settled, then held 50 time units: creep median < 1e-3 r,
    max < 0.05 r."""
    material = Material()
    kn = stiffness(material, dim=2, rmax=1.2, dynamic_depth=8.0)
    gamma = material.tangential_damping * normal_damping(material, kn, 1.0)
    rng = np.random.default_rng(1)
    with LammpsSession(dim=2, width=12.0, top=20.0, material=material, kn=kn,
                       gamma_roll=gamma, skin=0.2) as s:  # fmt: skip
        s.timestep(material.dt_fraction * contact_time(material, kn, 0.5 * 0.8**2))
        ids, radii = [], []
        for row in range(4):
            for k in range(5):
                r = float(rng.uniform(0.8, 1.2))
                ids.append(s.add([2.4 * k + 1.2 + 0.3 * (row % 2), 1.3 + 2.5 * row], r,
                                 group="mobile"))  # fmt: skip
                radii.append(r)
        dt = float(s.lmp.extract_global("dt"))
        s.run(round(80.0 / dt))
        before, _, _ = s.state(np.array(ids))
        s.run(round(50.0 / dt))
        after, _, _ = s.state(np.array(ids))
    d = after - before
    d[:, 0] = (d[:, 0] + 6.0) % 12.0 - 6.0
    creep = np.sqrt((d * d).sum(axis=1)) / np.array(radii)
    assert np.median(creep) < 1e-3
    assert creep.max() < 0.05


def test_hold_test_of_a_frozen_replay_is_reported() -> None:
    """The top band of a finished 3D replay made dynamic, settled and held 10 time units."""
    run = DemEngine(hold_time=10.0).replay(_stream(3, 11.2), height=2.5)
    info = run.info
    assert info["hold_grains"] > 0 and info["hold_time"] == 10.0
    assert info["hold_creep_median"] < 1e-3
    assert info["hold_creep_max"] < 0.05


@pytest.mark.parametrize("value", [-1.0, float("inf"), "long"])
def test_bad_hold_time_refused(value: object) -> None:
    with pytest.raises(InputError, match="hold_time"):
        DemEngine(hold_time=value)  # type: ignore[arg-type]
