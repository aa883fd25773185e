"""Known answers of the LAMMPS contact model on hand-built scenes (docs/dem-design.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.engines.dem.loader import load_lammps
from porepack.engines.dem.material import Material, contact_time, normal_damping, stiffness
from porepack.engines.dem.session import LammpsSession
from porepack.errors import InputError


@pytest.fixture(autouse=True, scope="module")
def _lammps() -> None:
    try:
        load_lammps()
    except InputError as exc:
        pytest.skip(f"LAMMPS is not installed: {exc}")


def _session(dim: int, material: Material, width: float = 8.0) -> tuple[LammpsSession, float]:
    kn = stiffness(material, dim=dim, rmax=1.0)
    gamma = material.tangential_damping * normal_damping(material, kn, 1.0)
    s = LammpsSession(dim=dim, width=width, top=10.0, material=material, kn=kn,
                      gamma_roll=gamma, skin=0.2)  # fmt: skip
    s.timestep(material.dt_fraction * contact_time(material, kn, 0.5))
    return s, kn


def _settle(s: LammpsSession, ids: list[int], time_units: float = 60.0) -> np.ndarray:
    s.run(round(time_units / float(s.lmp.extract_global("dt"))))
    x, v, _ = s.state(np.array(ids))
    assert np.abs(v).max() < 1e-8, f"not at rest: largest speed {np.abs(v).max()}"
    return x


@pytest.mark.parametrize("dim", [2, 3])
def test_grain_on_floor_rests_at_the_hooke_overlap(dim: int) -> None:
    """A unit grain (mass 1, weight 1) on the floor: centre at r - m g / k_n."""
    s, kn = _session(dim, Material())
    with s:
        start = [4.0] * (dim - 1) + [1.02]
        g = s.add(start, 1.0, group="mobile")
        x = _settle(s, [g], 30.0)
    assert x[0, -1] == pytest.approx(1.0 - 1.0 / kn, abs=1e-9)
    assert np.allclose(x[0, :-1], 4.0, atol=1e-12)


def test_sphere_in_the_pocket_of_three_fixed_spheres() -> None:
    """Frictionless: on the axis, at the apex lowered by the overlap of three contacts each
    carrying m g / (3 cos a), solved with the contact angle of the overlapped distance."""
    s, kn = _session(3, Material(friction=0.0, rolling_friction=0.0))
    base = np.array([4.0, 4.0, 1.0])
    rho = 2.0 / math.sqrt(3.0)
    with s:
        for k in range(3):
            a = 2.0 * math.pi * k / 3.0
            s.add(
                base + np.array([rho * math.cos(a), rho * math.sin(a), 0.0]), 1.0, group="settled"
            )
        g = s.add(
            base + np.array([0.0, 0.0, 2.0 * math.sqrt(2.0 / 3.0) + 0.03]), 1.0, group="mobile"
        )
        x = _settle(s, [g])
    d = 2.0
    for _ in range(50):  # 3 k delta cos a = 1, cos a = sqrt(d^2 - rho^2) / d, d = 2 - delta
        d = 2.0 - 1.0 / (3.0 * kn * math.sqrt(d * d - rho * rho) / d)
    assert x[0, :2] == pytest.approx([4.0, 4.0], abs=1e-9)
    assert x[0, 2] == pytest.approx(1.0 + math.sqrt(d * d - rho * rho), abs=1e-8)


def test_two_disks_one_on_the_other() -> None:
    """Disk on a disk on the floor (2D): the lower carries two weights on the floor."""
    s, kn = _session(2, Material())
    with s:
        a = s.add([4.0, 1.0], 1.0, group="mobile")
        b = s.add([4.0, 3.02], 1.0, group="mobile")
        x = _settle(s, [a, b])
    low = 1.0 - 2.0 / kn
    assert x[0, 1] == pytest.approx(low, abs=1e-9)
    assert x[1, 1] == pytest.approx(low + 2.0 - 1.0 / kn, abs=1e-9)
    assert x[:, 0] == pytest.approx([4.0, 4.0], abs=1e-12)


def test_two_disks_side_by_side_on_the_floor() -> None:
    """Two disks just touching on the floor stay where they were put, at r - m g / k_n."""
    s, kn = _session(2, Material())
    with s:
        a = s.add([3.0, 1.0], 1.0, group="mobile")
        b = s.add([5.0, 1.0], 1.0, group="mobile")
        x = _settle(s, [a, b])
    assert x[:, 1] == pytest.approx([1.0 - 1.0 / kn] * 2, abs=1e-9)
    assert x[:, 0] == pytest.approx([3.0, 5.0], abs=1e-9)


def test_disks_push_each_other_across_the_seam() -> None:
    """Two disks overlapping across x = 0 push each other apart through the periodic image."""
    s, _ = _session(2, Material())
    with s:
        a = s.add([0.5, 1.0], 1.0, group="mobile")
        b = s.add([7.5 - 1e-2, 1.0], 1.0, group="mobile")
        x = _settle(s, [a, b])
    gap = (x[0, 0] - x[1, 0]) % 8.0
    assert gap >= 2.0
    assert x[0, 0] > 0.5 and (x[1, 0] % 8.0) < 7.5 - 1e-2
