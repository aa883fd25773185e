"""Metamorphic tests of the sphere kernel: transformed streams give the transformed pack.

- multiplying every length by a power of two gives the scaled pack bit for bit;
- swapping x and y (tie direction theta -> pi/2 - theta) gives the swapped pack;
- mirroring x (x -> L - x, theta -> pi - theta) gives the mirrored pack to 1e-12;
- the compiled kernel and its plain-Python twin agree to 1e-12;
- the same seed gives the same pack bit for bit, in this process and in a new one.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from porepack import simulate
from porepack.engines.native.deposition import deposit_sphere_sequence
from porepack.measure.invariants import check_packing
from porepack.packing import Packing

KINDS = ("equal", "two-size", "uniform")


def sphere_stream(seed: int, n: int, kind: str) -> tuple[np.ndarray, ...]:
    """Drop points, radii, tie directions and the box side of a random unit-scale stream."""
    rng = np.random.default_rng(seed)
    if kind == "equal":
        r = np.ones(n)
    elif kind == "two-size":
        r = np.where(rng.random(n) < 0.7, 1.0, 3.0)
    else:
        r = rng.uniform(0.5, 1.5, n)
    width = 8.0 * float(r.max()) * float(rng.uniform(1.0, 2.0))
    x, y = rng.random(n) * width, rng.random(n) * width
    theta = rng.random(n) * (2.0 * math.pi)
    return x, y, r, theta, np.float64(width)


def deposit(x, y, r, theta, width, height=1e9) -> Packing:
    p = deposit_sphere_sequence(x, y, r, theta, width=float(width), height=height)
    assert check_packing(p).ok()
    return p


def periodic_error(a: np.ndarray, b: np.ndarray, width: float) -> float:
    """Largest periodic distance of two coordinate arrays."""
    return float(np.max(np.abs(np.mod(a - b + 0.5 * width, width) - 0.5 * width)))


@pytest.mark.parametrize("k", [-20, -3, 1, 5, 40])
@pytest.mark.parametrize("kind", KINDS)
def test_power_of_two_scaling_gives_the_scaled_pack_bit_for_bit(kind, k):
    x, y, r, theta, width = sphere_stream(7, 1500, kind)
    p = deposit(x, y, r, theta, width, height=40.0)
    f = 2.0**k
    q = deposit(x * f, y * f, r * f, theta, width * f, height=40.0 * f)
    assert q.n == p.n and q.stop == p.stop
    for a, b in ((q.x, p.x), (q.y, p.y), (q.z, p.z), (q.r, p.r)):
        assert np.array_equal(a, b * f)
    assert np.array_equal(q.support, p.support)
    assert np.array_equal(q.events, p.events)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("kind", KINDS)
def test_swapping_x_and_y_gives_the_swapped_pack(kind, seed):
    x, y, r, theta, width = sphere_stream(seed, 1500, kind)
    p = deposit(x, y, r, theta, width)
    q = deposit(y, x, r, np.mod(0.5 * math.pi - theta, 2.0 * math.pi), width)
    # the swap is exact on the inputs and the kernel's arithmetic is symmetric in x and
    # y (a periodic error of 1e-12 of the box is allowed, none was seen)
    assert q.n == p.n
    assert periodic_error(q.x, p.y, width) <= 1e-12 * width
    assert periodic_error(q.y, p.x, width) <= 1e-12 * width
    np.testing.assert_allclose(q.z, p.z, rtol=1e-12)
    assert np.array_equal(q.support, p.support)


def test_swapping_x_and_y_swaps_the_way_down_of_a_stack():
    # exact on-top landings follow the tie direction: theta -> pi/2 - theta swaps them
    theta = np.array([0.0, 0.3, 1.9, 4.4, 0.7, 2.2])
    xy = np.full(6, 6.0)
    r = np.ones(6)
    p = deposit(xy, xy, r, theta, 20.0)
    q = deposit(xy, xy, r, 0.5 * math.pi - theta, 20.0)
    assert np.abs(p.x - 6.0).max() > 1.0  # they did roll off the stack
    np.testing.assert_allclose(q.x, p.y, atol=1e-12)
    np.testing.assert_allclose(q.y, p.x, atol=1e-12)
    np.testing.assert_allclose(q.z, p.z, atol=1e-12)


@pytest.mark.parametrize("seed", range(10))
@pytest.mark.parametrize("kind", KINDS)
def test_mirroring_x_gives_the_mirrored_pack(kind, seed):
    # L - x rounds, and the rounding grows from layer to layer (a contact near a tangency
    # amplifies it): in 20 seeds per kind the worst difference was 8e-14 of the box at
    # 200 spheres (about two layers), 9e-13 at 400, 1e-10 at 800 and 5e-7 at 1500
    # (measured with this file's streams, box side 16). 1e-12 holds for the first 200.
    x, y, r, theta, width = sphere_stream(seed, 200, kind)
    p = deposit(x, y, r, theta, width)
    xm = np.mod(width - x, width)
    xm[xm >= width] = 0.0
    q = deposit(xm, y, r, np.mod(math.pi - theta, 2.0 * math.pi), width)
    assert q.n == p.n
    assert periodic_error(q.x, width - p.x, width) <= 1e-12 * width
    assert periodic_error(q.y, p.y, width) <= 1e-12 * width
    np.testing.assert_allclose(q.z, p.z, rtol=1e-12)
    assert np.array_equal(q.support, p.support)


def test_mirroring_x_mirrors_the_way_down_of_a_stack():
    theta = np.array([0.0, 0.3, 1.9, 4.4, 0.7, 2.2])
    xy = np.full(6, 8.0)  # L - 8 = 12 exactly
    p = deposit(xy, xy, np.ones(6), theta, 20.0)
    q = deposit(20.0 - xy, xy, np.ones(6), math.pi - theta, 20.0)
    assert periodic_error(q.x, 20.0 - p.x, 20.0) <= 1e-12
    np.testing.assert_allclose(q.y, p.y, atol=1e-12)
    np.testing.assert_allclose(q.z, p.z, atol=1e-12)


#: The twin's pack: a few hundred spheres of a polydisperse stream (about a second).
TWIN = {"mu": 1.0, "sigma": 0.3, "width": 13.0, "height": 8.0, "seed": 11, "dim": 3}


def test_the_plain_python_twin_of_the_sphere_kernel_gives_the_same_pack():
    """Run the kernel as plain Python (numba disabled) in a subprocess and compare."""
    code = (
        "import json, porepack;"
        f"p = porepack.simulate(**{TWIN!r});"
        "print(json.dumps([p.x.tolist(), p.y.tolist(), p.z.tolist(), p.r.tolist(),"
        " p.support.tolist()]))"
    )
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    x, y, z, r, support = (np.array(v) for v in json.loads(out.stdout))
    p = simulate(**TWIN)  # type: ignore[arg-type]
    assert p.n == x.size > 200
    assert periodic_error(p.x, x, p.width) <= 1e-12 * p.width
    assert periodic_error(p.y, y, p.width) <= 1e-12 * p.width
    np.testing.assert_allclose(p.z, z, rtol=1e-12)
    assert np.array_equal(p.r, r)
    assert np.array_equal(p.support, support)


def test_the_sphere_kernel_really_is_compiled():
    from numba.core.dispatcher import Dispatcher

    from porepack.engines.native import sphere_kernel

    for name in ("deposit_spheres_chunk", "fall", "arc_contact", "project"):
        assert isinstance(getattr(sphere_kernel, name), Dispatcher), name
    simulate(mu=1.0, sigma=0.2, width=13.0, height=3.0, seed=2, dim=3)
    assert sphere_kernel.deposit_spheres_chunk.signatures


def digest(p: Packing) -> str:
    h = hashlib.sha256()
    assert p.z is not None and p.events is not None
    for a in (p.x, p.y, p.z, p.r, p.support, p.events):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def test_the_same_seed_gives_the_same_sphere_pack_bit_for_bit_also_in_a_new_process():
    args = {"mu": 1.0, "sigma": 0.25, "width": 14.0, "height": 10.0, "seed": 5, "dim": 3}
    a, b = simulate(**args), simulate(**args)  # type: ignore[arg-type]
    assert a.n > 200 and digest(a) == digest(b)
    code = (
        "import sys; sys.path.insert(0, 'tests');"
        "from test_spheres_metamorphic import digest; import porepack;"
        f"print(digest(porepack.simulate(**{args!r})))"
    )
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=root
    )
    assert out.stdout.strip() == digest(a)
    other = simulate(**(args | {"seed": 6}))  # type: ignore[arg-type]
    assert digest(other) != digest(a)
