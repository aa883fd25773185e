"""The one set of argument checks (porepack.checks): one message for one mistake."""

from __future__ import annotations

import re

import numpy as np
import pytest

from porepack.checks import (
    NO_LIMIT,
    check_integer,
    check_max_grains,
    check_number,
    check_positive,
    check_seed,
)
from porepack.errors import InputError


def test_the_checks_return_plain_python_numbers() -> None:
    assert check_number("a", np.float32(0.5)) == 0.5 and type(check_number("a", 1)) is float
    assert check_positive("a", np.int64(3)) == 3.0
    assert (
        check_integer("n", np.int16(4), low=1) == 4 and type(check_integer("n", 4, low=1)) is int
    )
    assert check_seed(np.uint8(7)) == 7
    assert check_max_grains(None) == NO_LIMIT and check_max_grains(5) == 5


@pytest.mark.parametrize(
    ("check", "message"),
    [
        (lambda: check_number("dt", "fast"), "dt must be a number (got 'fast')"),
        (lambda: check_number("dt", True), "dt must be a number (got True)"),
        (lambda: check_positive("h", float("nan")), "h must be finite (got nan)"),
        (lambda: check_positive("h", 0), "h must be positive (got 0); give a number > 0"),
        (lambda: check_integer("n", 2.0, low=1), "n must be an integer >= 1 (got 2.0)"),
        (lambda: check_integer("n", 1, low=2), "n must be at least 2 (got 1)"),
        (lambda: check_seed(-1), "seed must be a non-negative integer (got -1)"),
        (lambda: check_seed(False), "seed must be a non-negative integer (got False)"),
        (lambda: check_max_grains(0), "max_grains must be at least 1 (got 0)"),
        (lambda: check_max_grains(NO_LIMIT + 1), f"max_grains must be at most {NO_LIMIT}"),
    ],
)
def test_each_mistake_has_its_message(check, message: str) -> None:
    with pytest.raises(InputError) as info:
        check()
    assert str(info.value).startswith(message)


def test_the_study_configs_use_the_shared_checks() -> None:
    from porepack.study.stress import StressConfig
    from porepack.study.sweep import SweepConfig

    with pytest.raises(InputError, match="disks must be at least 2"):
        StressConfig(disks=1)
    with pytest.raises(InputError, match="tol must be positive"):
        StressConfig(tol=-1.0)
    with pytest.raises(InputError, match="repeats must be an integer >= 1"):
        SweepConfig(combinations=((1.0, 0.1),), repeats=1.5, width=40.0, height=20.0)
    with pytest.raises(InputError, match="width must be finite"):
        SweepConfig(combinations=((1.0, 0.1),), width=float("inf"), height=20.0)


@pytest.mark.parametrize(
    ("x", "r", "message"),
    [
        ([1.0, 2.0], [1.0], "x and r must be 1-D arrays of one length"),
        ([], [], "the sequence is empty"),
        ([1.0, float("nan")], [1.0, 1.0], "disk 1 has a non-finite x or r"),
        ([1.0, 2.0], [1.0, 0.0], "disk 1 has radius 0; radii must be positive"),
        ([1.0, 20.0], [1.0, 1.0], "disk 1 is dropped at x=20, outside [0, 20)"),
    ],
)
def test_both_engines_refuse_a_bad_sequence_with_one_message(x, r, message: str) -> None:
    from porepack.engines.native.deposition import deposit_sequence

    with pytest.raises(InputError, match=re.escape(message)):
        deposit_sequence(np.array(x), np.array(r), width=20.0, height=5.0)
    pytest.importorskip("pymunk")
    from porepack.engines.pymunk_replay import PymunkEngine

    with pytest.raises(InputError, match=re.escape(message)):
        PymunkEngine().replay_sequence(np.array(x), np.array(r), width=20.0, height=5.0)
