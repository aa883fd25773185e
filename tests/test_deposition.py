"""Invariants of random packs, reproducibility, and the pure-Python twin of the kernel."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import porepack
from porepack import deposit_sequence, simulate
from porepack.errors import InputError
from porepack.measure.invariants import check_packing

PSDS = [(1.0, 0.0), (1.0, 0.1), (1.0, 0.3), (1.0, 0.45), (30.0, 6.0)]


@pytest.mark.parametrize(("mu", "sigma"), PSDS)
@pytest.mark.parametrize("boundary", ["periodic", "walls"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_packs_satisfy_the_invariants(mu, sigma, boundary, seed):
    p = simulate(mu=mu, sigma=sigma, width=60 * mu, height=40 * mu, seed=seed, boundary=boundary)
    check = check_packing(p)
    assert check.worst_overlap <= 1e-9, check
    assert check.worst_support <= 1e-9, check
    assert check.unsupported.size == 0, check
    assert check.outside.size == 0, check
    assert np.all((p.x >= 0) & (p.x < p.width))
    assert p.stop == "height"
    assert p.y[-1] > p.height and np.all(p.y[:-1] <= p.height)
    assert np.all(p.r >= p.psd.rmin) and np.all(p.r <= p.psd.rmax)


def test_the_same_seed_gives_the_same_pack_bit_for_bit():
    a = simulate(mu=1.0, sigma=0.2, width=50.0, height=40.0, seed=7)
    b = simulate(mu=1.0, sigma=0.2, width=50.0, height=40.0, seed=7)
    c = simulate(mu=1.0, sigma=0.2, width=50.0, height=40.0, seed=8)
    for name in ("x", "y", "r", "support", "events"):
        assert np.array_equal(getattr(a, name), getattr(b, name))
    assert not np.array_equal(a.x[:10], c.x[:10])


def test_max_grains_is_a_prefix_of_the_full_pack():
    full = simulate(mu=1.0, sigma=0.25, width=40.0, height=30.0, seed=3)
    part = simulate(mu=1.0, sigma=0.25, width=40.0, height=30.0, seed=3, max_grains=100)
    assert part.n == 100 and part.stop == "max_grains"
    assert np.array_equal(full.x[:100], part.x) and np.array_equal(full.y[:100], part.y)


def test_a_tall_target_with_few_disks_allocates_little():
    p = simulate(mu=1.0, sigma=0.2, width=40.0, height=1e12, seed=1, max_grains=50)
    assert p.n == 50
    assert p.x.base is None or p.x.base.size <= 50


def test_the_grid_cell_width_does_not_change_the_pack():
    rng = np.random.default_rng(5)
    x = rng.random(3000) * 80.0
    r = rng.uniform(0.5, 1.5, 3000)
    fine = deposit_sequence(x, r, width=80.0, height=1e9)
    coarse = deposit_sequence(x, r, width=80.0, height=1e9, cell_width=20.0)
    assert np.array_equal(fine.x, coarse.x) and np.array_equal(fine.y, coarse.y)
    assert np.array_equal(fine.support, coarse.support)


def test_the_pure_python_twin_gives_the_same_pack():
    """Run the kernel as plain Python (numba disabled) in a subprocess and compare."""
    code = (
        "import json, porepack;"
        "p = porepack.simulate(mu=1.0, sigma=0.3, width=24.0, height=14.0, seed=11);"
        "print(json.dumps([p.x.tolist(), p.y.tolist(), p.r.tolist(), p.support.tolist()]))"
    )
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    x, y, r, support = (np.array(v) for v in json.loads(out.stdout))
    p = simulate(mu=1.0, sigma=0.3, width=24.0, height=14.0, seed=11)
    assert p.n == x.size > 100
    np.testing.assert_allclose(p.x, x, rtol=1e-12, atol=1e-12 * p.width)
    np.testing.assert_allclose(p.y, y, rtol=1e-12)
    assert np.array_equal(p.r, r)
    assert np.array_equal(p.support, support)


def test_the_kernel_really_is_compiled():
    from numba.core.dispatcher import Dispatcher

    from porepack.engines.native import disk_kernel as kernel

    assert isinstance(kernel.deposit_chunk, Dispatcher)  # not the plain-Python twin
    # a deposition compiles the kernel (or loads it from numba's cache), whatever ran before
    simulate(mu=1.0, sigma=0.25, width=40.0, height=6.0, seed=2)
    assert kernel.deposit_chunk.signatures


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"mu": 0.0, "sigma": 0.0}, "mu"),
        ({"mu": -1.0, "sigma": 0.0}, "mu"),
        ({"mu": 1.0, "sigma": -0.1}, "sigma"),
        ({"mu": 1.0, "sigma": 0.5}, "mu - 2"),
        ({"mu": float("nan"), "sigma": 0.1}, "mu"),
        ({"mu": 1.0, "sigma": float("inf")}, "sigma"),
        ({"width": 11.9}, "4 largest diameters"),
        ({"width": float("nan")}, "width"),
        ({"height": 0.0}, "height must be positive"),
        ({"height": float("inf")}, "height must be finite"),
        ({"boundary": "sticky"}, "unknown boundary"),
        ({"max_grains": 0}, "max_grains"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
    ],
)
def test_simulate_rejects_bad_input(kwargs, fragment):
    args = {"mu": 1.0, "sigma": 0.25, "width": 40.0, "height": 10.0, "seed": 0} | kwargs
    with pytest.raises(InputError, match=fragment):
        simulate(**args)


@pytest.mark.parametrize(
    ("x", "r", "fragment"),
    [
        ([1.0, np.nan], [1.0, 1.0], "non-finite"),
        ([1.0, 2.0], [1.0, 0.0], "radii must be positive"),
        ([1.0, 40.0], [1.0, 1.0], "outside"),
        ([-0.5], [1.0], "outside"),
        ([], [], "empty"),
        ([1.0, 2.0], [1.0], "one length"),
        ([1.0], [20.0], "4 largest diameters"),
    ],
)
def test_deposit_sequence_rejects_bad_input(x, r, fragment):
    with pytest.raises(InputError, match=fragment):
        deposit_sequence(np.array(x), np.array(r), width=40.0, height=10.0)


def test_bad_tie_values_are_rejected():
    with pytest.raises(InputError, match="tie"):
        deposit_sequence(np.array([1.0]), np.array([1.0]), np.array([0]), width=40.0, height=5)


def test_public_api():
    assert callable(porepack.simulate)
    assert isinstance(porepack.__version__, str)
