"""Recorded paths of the native engines (docs/films.md, sections 1, 2 and 8).

Every path starts at its grain's drop position, ends exactly at its resting centre, is
continuous, and keeps out of every grain settled before it; recording changes no pack.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from porepack.domain import Box, Strip
from porepack.engines.native import driver
from porepack.engines.native.deposition import (
    deposit_sequence,
    deposit_stream,
    trace_sequence,
    trace_sphere_sequence,
    trace_stream,
)
from porepack.errors import InputError
from porepack.packing import Packing
from porepack.paths import ARC, LINE, Paths, drop_heights
from porepack.psd import make_psd
from porepack.stream import ParticleStream


def disk_stream(seed: int, boundary: str = "periodic") -> ParticleStream:
    return ParticleStream(
        seed=seed, psd=make_psd("weighted-normal", 1.0, 0.2), domain=Strip(14.0, boundary)
    )


def sphere_stream(seed: int) -> ParticleStream:
    psd = make_psd("weighted-normal", 1.0, 0.2, weight_exponent=3)
    return ParticleStream(seed=seed, psd=psd, domain=Box(12.0))


def same_pack(a: Packing, b: Packing) -> bool:
    return all(
        np.array_equal(getattr(a, name), getattr(b, name))
        for name in ("x", "y", "r", "support", "events")
    ) and (a.z is None or np.array_equal(a.z, b.z))


def check_paths(pack: Packing, paths: Paths, *, drops: np.ndarray) -> None:
    """The invariants of section 8 of docs/films.md on every grain of ``pack``."""
    assert paths.n == pack.n and paths.dim == pack.dim
    dim = pack.dim
    centres = np.column_stack([pack.x, pack.y] if dim == 2 else [pack.x, pack.y, pack.z])
    heights = pack.heights
    top = drop_heights(heights, pack.r, pack.d_max)
    periodic = pack.boundary == "periodic"
    L = pack.width
    for i in range(pack.n):
        rows = paths.segments(i)
        assert rows.stop > rows.start, f"grain {i} has no segment"
        # starts at the drop position, ends at the resting centre, exactly
        assert paths.first(i)[:-1].tolist() == drops[i].tolist(), i
        assert paths.first(i)[-1] == top[i], i
        assert paths.last(i).tolist() == centres[i].tolist(), i
        assert paths.kind[rows.start] == LINE  # a fall comes first
        # continuous: each segment starts where the one before ended
        gap = paths._delta(
            paths.end[rows.start : rows.stop - 1], paths.start[rows.start + 1 : rows.stop]
        )
        assert np.all(np.abs(gap) <= 1e-12), (i, gap)
        # the evaluated arcs pass through their stored ends
        for k in range(rows.start, rows.stop):
            if paths.kind[k] == ARC:
                ends = paths.centre[k] + paths.radius[k] * np.array(
                    [
                        math.cos(t) * paths.e1[k] + math.sin(t) * paths.e2[k]
                        for t in (paths.t0[k], paths.t1[k])
                    ]
                )
                assert (
                    np.abs(paths._delta(ends, np.array([paths.start[k], paths.end[k]]))).max()
                    <= 1e-9
                )
        # dense samples stay out of every grain settled before
        if i == 0:
            continue
        length = paths.length(i)
        s = np.linspace(0.0, length, 400)
        cum = np.concatenate(([0.0], np.cumsum(paths.lengths[rows])))
        s = np.concatenate((s, cum, np.clip(cum + 1e-7, 0, length)))
        pts = paths.position(i, s)
        d = pts[:, None, :] - centres[None, :i, :]
        if periodic:
            d[..., : dim - 1] -= L * np.round(d[..., : dim - 1] / L)
        dist = np.sqrt((d * d).sum(axis=2))
        assert np.all(dist >= pack.r[i] + pack.r[None, :i] - 1e-9), i
        # and above the floor, inside the side walls
        assert np.all(pts[:, -1] >= pack.r[i] - 1e-9)
        if not periodic:
            assert np.all(pts[:, 0] >= pack.r[i] - 1e-9)
            assert np.all(pts[:, 0] <= L - pack.r[i] + 1e-9)
        # an arc length position is continuous: small steps, small moves
        fine = paths.position(i, np.linspace(0.0, length, 2000))
        step = np.linalg.norm(paths._delta(fine[:-1], fine[1:]), axis=1)
        assert step.max() <= 1.01 * length / 1999 + 1e-9


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_disk_paths_on_a_periodic_strip(seed):
    stream = disk_stream(seed)
    pack, paths = trace_stream(stream, height=10.0)
    assert same_pack(pack, deposit_stream(stream, height=10.0))
    assert pack.n > 30 and np.any(paths.kind == ARC)
    x, _, _ = stream.take(0, pack.n)
    check_paths(pack, paths, drops=x[:, None])


@pytest.mark.parametrize("seed", [3, 4])
def test_disk_paths_between_walls(seed):
    stream = disk_stream(seed, "walls")
    pack, paths = trace_stream(stream, height=10.0)
    assert same_pack(pack, deposit_stream(stream, height=10.0))
    x, r, _ = stream.take(0, pack.n)
    check_paths(pack, paths, drops=np.clip(x, r, 14.0 - r)[:, None])


@pytest.mark.parametrize("seed", [0, 5])
def test_sphere_paths_in_a_periodic_box(seed):
    stream = sphere_stream(seed)
    pack, paths = trace_stream(stream, height=3.0)
    assert same_pack(pack, deposit_stream(stream, height=3.0))
    assert pack.dim == 3 and pack.n > 40 and np.any(paths.kind == ARC)
    x, y, _, _ = stream.take(0, pack.n)
    check_paths(pack, paths, drops=np.column_stack([x, y]))


def test_a_roll_over_one_disk_is_a_fall_an_arc_and_a_fall():
    """Disk 1 lands on disk 0 at (11, 1 + sqrt 3), rolls to the floor at x = 12: the arc
    of radius 2 about (10, 1) from 60 degrees to 0."""
    p, paths = trace_sequence(np.array([10.0, 11.0]), np.ones(2), width=40, height=9)
    assert paths.kind.tolist() == [LINE, LINE, ARC]
    assert paths.offsets.tolist() == [0, 1, 3]
    assert paths.start[0].tolist() == [10.0, 2.0] and paths.end[0].tolist() == [10.0, 1.0]
    assert paths.start[1].tolist() == [11.0, 4.0]
    assert paths.end[1].tolist() == [11.0, 1.0 + math.sqrt(3.0)]
    assert paths.centre[2].tolist() == [10.0, 1.0] and paths.radius[2] == 2.0
    assert paths.t0[2] == pytest.approx(math.pi / 3) and paths.t1[2] == pytest.approx(0.0)
    assert paths.length(1) == pytest.approx(4.0 - (1.0 + math.sqrt(3.0)) + 2.0 * math.pi / 3)
    mid = paths.position(1, 4.0 - (1.0 + math.sqrt(3.0)) + math.pi / 3)
    assert mid == pytest.approx([10.0 + 2.0 * math.cos(math.pi / 6), 1.0 + 1.0])
    assert paths.last(1).tolist() == [p.x[1], p.y[1]] == [12.0, 1.0]


def test_a_sphere_rolling_into_a_groove_and_off_it():
    """Sphere 2 lands on sphere 0, rolls into the groove with sphere 1, leaves it at the
    groove's equator and falls to the floor (the scene of the sphere event bound)."""
    x, y = np.array([10.0, 12.5, 11.55]), np.array([10.0, 10.0, 10.2])
    p, paths = trace_sphere_sequence(x, y, np.ones(3), width=20.0, height=1e9)
    rows = paths.segments(2)
    assert paths.kind[rows].tolist()[0] == LINE and ARC in paths.kind[rows].tolist()
    check_paths(p, paths, drops=np.column_stack([x, y]))


def test_a_full_record_buffer_grows_and_the_paths_are_the_same(monkeypatch):
    stream = disk_stream(7)
    want_pack, want = trace_stream(stream, height=5.0)
    monkeypatch.setattr(driver, "PATH_ROWS_PER_GRAIN", 0)  # one row at first
    pack, got = trace_stream(stream, height=5.0)
    assert same_pack(pack, want_pack)
    for name in ("offsets", "kind", "start", "end", "centre", "radius", "t0", "t1"):
        assert np.array_equal(getattr(got, name), getattr(want, name)), name
    sphere = sphere_stream(1)
    want_pack, want = trace_stream(sphere, height=2.0)
    monkeypatch.setattr(driver, "PATH_ROWS_PER_GRAIN", 0)
    pack, got = trace_stream(sphere, height=2.0)
    assert same_pack(pack, want_pack) and np.array_equal(got.end, want.end)


def test_paths_round_trip_through_arrays_and_refuse_a_bad_field():
    _, paths = trace_sequence(np.array([10.0, 11.0, 10.4]), np.ones(3), width=40, height=9)
    back = Paths.from_arrays(paths.to_arrays())
    assert back.dim == 2 and back.periodic and back.width == 40.0
    assert np.array_equal(back.end, paths.end) and np.array_equal(back.t1, paths.t1)
    arrays = paths.to_arrays()
    del arrays["t0"]
    with pytest.raises(InputError, match="lack the arrays t0"):
        Paths.from_arrays(arrays)
    with pytest.raises(InputError, match="grain 5 is not in the paths of 3 grains"):
        paths.length(5)


def test_recording_off_leaves_the_plain_deposition_alone():
    x = np.array([10.0, 11.0, 10.4, 30.0])
    plain = deposit_sequence(x, np.ones(4), width=40, height=9)
    recorded, _ = trace_sequence(x, np.ones(4), width=40, height=9)
    assert same_pack(plain, recorded)
