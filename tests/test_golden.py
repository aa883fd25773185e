"""Golden values: stream particles, a small pack's checksum and the committed paper campaign.

Every value here was produced by this code (stream version 1, PINV sampling) on the
development machine (x86-64 Linux, numpy 2.4.6, scipy 1.17.1, numba 0.68.1); a change in
any of them means the particles or the packs changed, which needs a new stream version.
Radii go through the C library's exp and pow (`porepack.psd.base.libm_map`), not numpy's
SIMD ufuncs: the first pinned checksum of the weighted normal was made on an AVX-512
machine, whose numpy exp differs by an ulp on some radii, and failed on an AVX2 one.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from porepack import simulate
from porepack.domain import Strip
from porepack.io.packfiles import write_packing_csv
from porepack.psd import WeightedNormalPSD
from porepack.stream import ParticleStream
from porepack.study.sweep import PAPER, run_scene

PAPER_RESULTS = Path(__file__).resolve().parents[1] / "validation" / "paper" / "results.csv"

# (index, x, r, tie) of the stream seed 12345, WeightedNormalPSD(30, 6), width 4000, printed
# with repr() from ParticleStream.take(i, 1); 4095 and 4096 straddle a block boundary.
GOLDEN_PARTICLES = [
    (0, 3479.995403648079, 25.093593779851524, 1),
    (1, 2243.5273609679766, 32.725631090147424, 1),
    (2, 886.2597130693804, 25.624251088997664, 1),
    (4095, 1523.1807967396978, 22.51971656444087, -1),
    (4096, 1508.3016350583707, 32.30947150258031, -1),
]


@pytest.mark.parametrize(("i", "x", "r", "tie"), GOLDEN_PARTICLES)
def test_stream_particles_are_pinned(i, x, r, tie):
    stream = ParticleStream(seed=12345, psd=WeightedNormalPSD(30.0, 6.0), domain=Strip(4000.0))
    xs, rs, ts = stream.take(i, 1)
    assert (float(xs[0]), float(rs[0]), int(ts[0])) == (x, r, tie)
    # The same particle whatever the slice it is taken in.
    xs, rs, ts = stream.take(max(i - 3, 0), 7)
    k = i - max(i - 3, 0)
    assert (float(xs[k]), float(rs[k]), int(ts[k])) == (x, r, tie)


# sha256 of packing.csv (write_packing_csv) of simulate(mu=20, sigma=4, width=400,
# height=600, seed=7), per law, computed once with this code; also n disks.
GOLDEN_PACKS = [
    ("weighted-normal", 164, "1299e4ade4873f518c6f479816064aa2b570eb95680022486d2cdc42bcbc23c3"),
    ("truncated-normal", 141, "03e2df1f86cc7991fecb717a637732447b4e7eb77d74239978dae749ee828a6d"),
]


@pytest.mark.parametrize(("law", "n", "sha256"), GOLDEN_PACKS)
def test_small_pack_checksum_is_pinned(tmp_path, law, n, sha256):
    packing = simulate(mu=20.0, sigma=4.0, width=400.0, height=600.0, seed=7, law=law)
    assert packing.n == n
    assert write_packing_csv(tmp_path / "packing.csv", packing) == sha256


# Five scenes of the committed campaign: both ends of the grid, s = 0 and the widest PSDs.
PAPER_SCENES = [(20.0, 0.0), (20.0, 6.0), (30.0, 5.0), (35.0, 10.0), (40.0, 14.0)]


@pytest.mark.slow
@pytest.mark.parametrize(("mu", "sigma"), PAPER_SCENES)
def test_committed_paper_campaign_scenes_rerun_exactly(mu, sigma):
    with PAPER_RESULTS.open(newline="") as f:
        rows = [r for r in csv.DictReader(f) if (float(r["mu"]), float(r["sigma"])) == (mu, sigma)]
    assert len(rows) == 1, f"{PAPER_RESULTS} has {len(rows)} rows for mu={mu}, sigma={sigma}"
    row = rows[0]
    (scene,) = [s for s in PAPER.scenes() if (s.mu, s.sigma) == (mu, sigma)]
    assert scene.seed == int(row["seed"])
    result = run_scene(scene)
    # results.csv holds repr() of every float, so equality is exact.
    assert result.porosity == float(row["porosity"])
    assert (result.y0, result.y1) == (float(row["window_y0"]), float(row["window_y1"]))
    assert result.disks == int(row["disks"])
