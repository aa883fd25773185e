"""The kernel's neighbour grid: inserting disks and growing the grid upwards."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from porepack.engines.native import codes
from porepack.engines.native import disk_kernel as kernel
from porepack.engines.native.deposition import deposit_sequence
from porepack.engines.native.dimensions import DiskState


@pytest.mark.parametrize("compiled", [True, False], ids=["compiled", "python"])
def test_a_disk_above_the_grid_is_handed_back_then_deposited_after_growth(compiled):
    deposit = kernel.deposit_chunk if compiled else kernel.deposit_chunk.py_func
    state = DiskState.empty(4, 10, 1)  # 10 cells of width 2 on a strip of 20, one row: y < 2
    xs = np.array([4.0, 6.0, 5.0])  # two unit disks on the floor, a third resting on both
    rs = np.ones(3)
    ties = np.ones(3, dtype=np.int8)

    def call(start: int, n: int) -> tuple[int, int, int, int]:
        *out, nrec = deposit(
            xs[start:], rs[start:], ties[start:], state.X, state.Y, state.R, state.support,
            state.events, state.link, state.head, state.coltop, n, 20.0, True, 2.0, 1.0,
            1e9, 99, kernel.no_path_rows(), 0,
        )  # fmt: skip
        assert nrec == 0
        return tuple(out)

    n, status, consumed, rows = call(0, 0)
    # the third disk ends at y = 1 + sqrt(3), in row 1: handed back, nothing written
    assert (n, status, consumed, rows) == (2, codes.STATUS_GRID, 2, 2)
    assert state.X[:2].tolist() == [4.0, 6.0] and state.Y[:2].tolist() == [1.0, 1.0]
    assert state.head.tolist() == [[-1, -1, 0, 1, -1, -1, -1, -1, -1, -1]]
    assert state.coltop.tolist() == [-1, -1, 0, 0, -1, -1, -1, -1, -1, -1]
    state.grow_rows(rows)
    n, status, consumed, rows = call(2, n)
    assert (n, status, consumed, rows) == (3, codes.STATUS_CONTINUE, 1, 0)
    assert state.X[2] == pytest.approx(5.0, abs=1e-12)
    assert state.Y[2] == pytest.approx(1.0 + np.sqrt(3.0), abs=1e-12)
    assert sorted(state.support[2].tolist()) == [0, 1]
    assert state.head[1, 2] == 2 and state.coltop[2] == 1


def test_grow_rows_keeps_the_grid_and_adds_empty_rows_on_top():
    state = DiskState.empty(4, 3, 2)
    state.head[1, 2] = 7
    state.grow_rows(5)
    assert state.head.shape == (5, 3) and state.head.dtype == np.int32
    expected = np.full((5, 3), -1, dtype=np.int32)
    expected[1, 2] = 7
    assert np.array_equal(state.head, expected)
    state.grow_rows(6)  # doubling wins over the minimum
    assert state.head.shape == (10, 3)


def test_a_pack_far_taller_than_the_first_grid_is_the_pack_of_a_coarse_grid():
    """Disks dropped on a narrow stretch of a wide strip pile up far above the rows the
    first grid has (12 rows of 200 cells for 2000 disks), so the grid grows several
    times; the pack must not depend on it (with one cell across, it never grows)."""
    rng = np.random.default_rng(3)
    x = 196.0 + rng.random(2000) * 8.0
    r = rng.uniform(0.8, 1.0, 2000)
    fine = deposit_sequence(x, r, width=400.0, height=1e9)
    coarse = deposit_sequence(x, r, width=400.0, height=1e9, cell_width=400.0)
    assert fine.n == 2000 and fine.stop == "stream_end" and fine.y.max() > 100.0
    assert np.array_equal(fine.x, coarse.x) and np.array_equal(fine.y, coarse.y)
    assert np.array_equal(fine.support, coarse.support)


@pytest.mark.slow
def test_a_fresh_compilation_compiles_fall_and_roll_once_each(tmp_path):
    """Typed from scratch (an empty numba cache), the first calls of `fall` and `roll` must
    not see -1 as a literal, which compiled each of them a second time."""
    code = (
        "import numpy as np\n"
        "from porepack.engines.native import disk_kernel as kernel\n"
        "from porepack.engines.native.deposition import deposit_sequence\n"
        "deposit_sequence(np.array([3.0, 3.5, 9.0]), np.ones(3), width=40, height=9)\n"
        "print(len(kernel.fall.signatures), len(kernel.roll.signatures),"
        " len(kernel.deposit_chunk.signatures))\n"
    )
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    env.pop("NUMBA_DISABLE_JIT", None)
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.split() == ["1", "1", "1"]
