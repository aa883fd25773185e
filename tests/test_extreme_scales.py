"""Inputs at the extremes of scale (issue 21, item 6): scaled units, bit for bit, or one line.

The rule is scale-free and a power of two scales floats exactly, so a pack of radii
``2**e`` times larger is the pack of ``e = 0`` with every centre times ``2**e``, bit for
bit; lengths no power of two brings near 1 are refused in one line naming the limit.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import porepack
from porepack import measure
from porepack.cli import app as cli
from porepack.domain import Box, Strip
from porepack.engines.native.deposition import trace_stream
from porepack.engines.native.dimensions import DISKS, FIRST_CAPACITY, SPHERES
from porepack.errors import InputError
from porepack.io.packfiles import read_packing
from porepack.measure.exact import band_porosity, length_units, slice_porosity
from porepack.measure.spheres import slab_porosity, slab_profile
from porepack.psd import make_psd
from porepack.stream import ParticleStream

#: The three scales of the issue, (mu, sigma, width) and a height of a few layers.
SCALES = {
    "1e-300": ("1e-300", "0", "1e-297", "2e-299"),
    "1e-200": ("1e-200", "3e-201", "5e-199", "2e-199"),
    "1e300": ("1e300", "0", "1e302", "3e301"),
}
#: Narrower boxes in 3D where the issue's width (1000 radii) makes a layer 2.5e5 spheres.
BOX_WIDTH = {"1e-300": "1e-298"}


def assert_one_line_error(err: str, fragment: str) -> None:
    lines = err.strip().splitlines()
    assert "Traceback" not in err and len(lines) == 1, err
    assert lines[0].startswith("porepack: error: ") and fragment in lines[0], err


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("scale", sorted(SCALES))
def test_the_issue_scales_give_a_pack_and_a_porosity(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], scale: str, dim: int
) -> None:
    mu, sigma, width, height = SCALES[scale]
    if dim == 3:
        width = BOX_WIDTH.get(scale, width)
    out = tmp_path / "out"
    argv = ["simulate", "--mu", mu, "--sigma", sigma, "--width", width, "--height", height]
    code = cli.main([*argv, "--dim", str(dim), "--no-plot", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 0, err
    meta = json.loads((out / "packing.json").read_text())
    assert 0.1 < meta["porosity"] < 0.5
    back = read_packing(out, check=True)  # its overlap and support checks square lengths
    assert measure.porosity(back, tuple(meta["window"])) == meta["porosity"]
    csv = np.loadtxt(out / "packing.csv", delimiter=",", skiprows=1, ndmin=2)
    r = csv[:, dim]
    assert np.all(r >= float(mu) - 2 * float(sigma)) and np.all(r <= float(mu) + 2 * float(sigma))
    assert float(np.max(csv[:, : dim - 1])) < float(width)


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("e", [-1000, -900, 900, 1000])
def test_a_pack_scaled_by_a_power_of_two_is_the_same_pack(dim: int, e: int) -> None:
    size = {2: (80.0, 60.0), 3: (12.0, 20.0)}[dim]
    mu, sigma = (20.0, 4.0) if dim == 2 else (1.0, 0.2)
    base = porepack.simulate(
        mu=mu, sigma=sigma, width=size[0] * mu, height=size[1] * mu, seed=3, dim=dim
    )
    big = porepack.simulate(
        mu=math.ldexp(mu, e), sigma=math.ldexp(sigma, e), width=math.ldexp(size[0] * mu, e),
        height=math.ldexp(size[1] * mu, e), seed=3, dim=dim,
    )  # fmt: skip
    assert big.n == base.n > 20 and big.stop == base.stop
    for axis in (*base.domain.axes, "r"):
        assert np.array_equal(getattr(big, axis), np.ldexp(getattr(base, axis), e)), axis
    assert np.array_equal(big.support, base.support)
    assert np.array_equal(big.events, base.events)
    assert measure.porosity(big) == measure.porosity(base)
    assert measure.default_window(big) == tuple(
        math.ldexp(v, e) for v in measure.default_window(base)
    )


def test_traced_paths_scale_back_exactly() -> None:
    psd = make_psd("weighted-normal", 1.0, 0.2)
    e = -900
    small = make_psd("weighted-normal", math.ldexp(1.0, e), math.ldexp(0.2, e))
    base, paths = trace_stream(ParticleStream(seed=2, psd=psd, domain=Strip(12.0)), height=4.0)
    stream = ParticleStream(seed=2, psd=small, domain=Strip(math.ldexp(12.0, e)))
    tiny, tiny_paths = trace_stream(stream, height=math.ldexp(4.0, e))
    assert np.array_equal(tiny.x, np.ldexp(base.x, e))
    assert tiny_paths.width == math.ldexp(12.0, e)
    for name in ("start", "end", "centre", "radius"):
        assert np.array_equal(getattr(tiny_paths, name), np.ldexp(getattr(paths, name), e))
    assert np.array_equal(tiny_paths.t0, paths.t0) and np.array_equal(tiny_paths.kind, paths.kind)


@pytest.mark.parametrize("e", [-1000, 1000])
def test_porosity_of_hand_built_scenes_at_any_scale(e: int) -> None:
    def s(v: object) -> np.ndarray:
        return np.ldexp(np.asarray(v, dtype=float), e)

    # two unit disks side by side on a strip of width 4, band through their centres
    phi = band_porosity(
        s([1.0, 1.0]), s([1.0, 1.0]), float(s(4.0)), (float(s(0.0)), float(s(2.0)))
    )
    assert phi == pytest.approx(1 - np.pi / 4, rel=1e-15)
    # a simple cubic layer of unit spheres in a box of side 2
    phi3 = slab_porosity(s([1.0]), s([1.0]), float(s(2.0)), (0.0, float(s(2.0))))
    assert phi3 == pytest.approx(1 - np.pi / 6, rel=1e-15)
    edges, profile = slice_porosity(s([1.0, 1.0]), s([1.0, 1.0]), float(s(4.0)), float(s(1.0)))
    assert np.array_equal(edges, s([0.0, 1.0, 2.0]))
    assert np.allclose(profile, 1 - np.pi / 4, rtol=1e-15)
    edges3, profile3 = slab_profile(s([1.0]), s([1.0]), float(s(2.0)), float(s(2.0)))
    assert np.array_equal(edges3, s([0.0, 2.0])) and profile3[0] == pytest.approx(1 - np.pi / 6)
    assert length_units(s([1.0])) == -e - 1 and length_units(np.array([1.0, 1e30])) == 0


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["--mu", "3e307", "--sigma", "0", "--width", "1.5e308"], "above 4.494e+307"),
        (["--mu", "1e308", "--sigma", "0", "--width", "1.7e308"], "above 4.494e+307"),
        (["--mu", "1e-310", "--sigma", "0", "--width", "1e-307"], "below 2.225e-308"),
        (["--mu", "1", "--sigma", "0", "--width", "1e50"], "more than 2**128 largest radii"),
    ],
)
@pytest.mark.parametrize("dim", ["2", "3"])
def test_lengths_no_scale_can_hold_are_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], fragment: str, dim: str
) -> None:
    args = ["simulate", *argv, "--height", "4", "--dim", dim, "--no-plot"]
    assert cli.main([*args, "--out", str(tmp_path / "o")]) == 2
    assert_one_line_error(capsys.readouterr().err, fragment)


@pytest.mark.parametrize("dim", [2, 3])
def test_pictures_at_extreme_scales_are_skipped_with_a_warning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], dim: int
) -> None:
    out = tmp_path / "out"
    argv = ["simulate", "--mu", "1e-200", "--sigma", "0", "--width", "1e-198"]
    assert cli.main([*argv, "--height", "1e-199", "--dim", str(dim), "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "porepack: warning: pictures skipped: the lengths" in err
    meta = json.loads((out / "packing.json").read_text())
    assert sorted(meta["files"]) == ["packing.csv", "packing.json"]
    assert "plotting library" in meta["pictures_skipped"]
    assert not list(out.glob("*.png"))


@pytest.mark.parametrize("mean_size", [math.inf, math.nan, 1e-300])
def test_the_first_allocation_is_bounded_whatever_the_estimate(mean_size: float) -> None:
    for spec, domain in ((DISKS, Strip(100.0)), (SPHERES, Box(100.0))):
        state = spec.new_state(
            domain, rmin=1.0, rmax=1.0, mean_size=mean_size, height=50.0,
            capacity_limit=2**31 - 2, cell_width=None,
        )  # fmt: skip
        assert 16 <= state.capacity <= FIRST_CAPACITY


def test_the_width_check_names_the_float_limit() -> None:
    with pytest.raises(InputError, match=r"above 4\.494e\+307"):
        Strip(1.7e308).check_width(5e307)
    Strip(1.7e308).check_width(4e307)
