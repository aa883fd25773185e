"""``porepack analyze`` end to end on a small deposited pack, and the network route."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import porepack
from porepack.cli import app as cli
from porepack.flow.analysis import AnalysisConfig, analyze
from porepack.io import packfiles as pio

pytest.importorskip("lbmpy")
pytest.importorskip("porespy")
pytest.importorskip("openpnm")

from porepack.flow.network import network_permeability


@pytest.fixture(scope="module")
def pack() -> porepack.Packing:
    return porepack.simulate(mu=1.0, sigma=0.0, width=8.0, height=12.0, seed=3, dim=3)


def test_network_route_gives_positive_finite_permeability(pack: porepack.Packing) -> None:
    from porepack.measure.voxels import voxelize

    v = voxelize(pack, resolution=4)
    res = network_permeability(np.array(v.image), v.voxel_size, (0, 2))
    assert set(res.permeability) == {"x", "z"}
    for k in res.permeability.values():
        assert math.isfinite(k) and k > 0
    assert res.pores > 5 and 2.0 < res.coordination < 20.0
    assert sum(res.coordination_histogram) == res.pores


def test_analyze_without_solvers_of_flow_reports_the_exact_geometry(
    pack: porepack.Packing,
) -> None:
    a = analyze(pack, AnalysisConfig(resolution=4, solvers=("network",), directions="z"))
    rec = a.record()
    assert rec["porosity_exact"] == pytest.approx(a.voxels.exact_porosity)
    assert abs(rec["porosity_voxels"] - rec["porosity_exact"]) <= a.voxels.error_bound
    assert rec["sauter_diameter"] == pytest.approx(2.0)  # equal spheres of radius 1
    assert rec["specific_surface_voxels"] == pytest.approx(rec["specific_surface_exact"], rel=0.3)
    kc = 4.0 * a.porosity**3 / (180 * (1 - a.porosity) ** 2)
    assert rec["kozeny_carman"] == pytest.approx(kc)
    row = rec["permeability"][0]
    assert row["k_lbm"] is None and row["k_network"] > 0
    assert rec["tortuosity"]["z"]["tortuosity"] > 1.0
    assert sum(rec["pore_sizes"]["counts"]) == int(np.count_nonzero(a.voxels.image))


@pytest.mark.slow
def test_cli_analyze_writes_json_csv_and_figures(tmp_path: Path) -> None:
    p = porepack.simulate(mu=1.0, sigma=0.0, width=8.0, height=12.0, seed=3, dim=3)
    folder = tmp_path / "pack"
    folder.mkdir()
    sha = pio.write_packing_csv(folder / pio.CSV_NAME, p)
    meta = pio.packing_metadata(p, window=(4.0, 8.0), porosity=0.4, seconds=0.0,
                                extra={"csv_sha256": sha})  # fmt: skip
    pio.write_json(folder / pio.JSON_NAME, meta)
    out = tmp_path / "an"
    code = cli.main(["analyze", str(folder), "--resolution", "4", "--directions", "z",
                     "--out", str(out), "-q"])  # fmt: skip
    assert code == 0
    names = sorted(f.name for f in out.iterdir())
    assert names == ["analysis.csv", "analysis.json", "pore-sizes.png", "velocity-section.png"]
    rec = json.loads((out / "analysis.json").read_text())
    row = rec["permeability"][0]
    assert row["direction"] == "z" and row["k_lbm"] > 0 and row["k_network"] > 0
    assert row["lbm_converged"] is True
    assert row["lbm_over_kc"] == pytest.approx(row["k_lbm"] / rec["kozeny_carman"])
    assert (out / "analysis.csv").read_text().splitlines()[0].startswith("direction,")
    # a second run into the same folder needs --force
    assert cli.main(["analyze", str(folder), "--resolution", "4", "--out", str(out)]) == 2
