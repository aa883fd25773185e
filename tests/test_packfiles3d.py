"""Pack files and stream files of spheres: exact round trips and bad files in one line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from sphere_packs import cubic_pack

from porepack.errors import InputError
from porepack.io import packfiles as pio
from porepack.packing import FLOOR, NONE, Packing
from porepack.psd import make_psd


def write_folder(folder: Path, pack: Packing, **extra: object) -> Path:
    folder.mkdir(exist_ok=True)
    digest = pio.write_packing_csv(folder / pio.CSV_NAME, pack)
    meta = pio.packing_metadata(
        pack, window=(0.0, 1.0), porosity=0.5, seconds=0.0, extra={"csv_sha256": digest}
    )
    meta.update(extra)
    pio.write_json(folder / pio.JSON_NAME, meta)
    return folder


def edit_csv(folder: Path, old: str, new: str) -> None:
    """Replace text in the folder's packing.csv and drop the checksum (a deliberate edit)."""
    csv = folder / pio.CSV_NAME
    text = csv.read_text()
    assert old in text
    csv.write_text(text.replace(old, new, 1))
    meta = json.loads((folder / pio.JSON_NAME).read_text())
    meta.pop("csv_sha256")
    (folder / pio.JSON_NAME).write_text(json.dumps(meta))


def test_a_sphere_pack_round_trips_exactly(tmp_path: Path) -> None:
    rng = np.random.default_rng(5)
    n = 50
    psd = make_psd("weighted-normal", 1.0, 0.1, weight_exponent=3)
    support = np.full((n, 3), NONE)
    support[:, 0] = FLOOR
    support[7] = (2, 5, 6)
    support[9] = (1, 3, NONE)
    pack = Packing(
        x=rng.random(n) * 12.0, y=rng.random(n) * 12.0, z=rng.random(n) * 30.0 + 1.0,
        r=rng.random(n) + 0.1, support=support, width=12.0, height=30.0, psd=psd, seed=9,
        stop="max_grains",
    )  # fmt: skip
    back = pio.read_packing(write_folder(tmp_path / "p", pack))
    assert back.dim == 3
    assert back.z is not None and pack.z is not None
    for name in ("x", "y", "z", "r", "support"):
        assert np.array_equal(getattr(back, name), getattr(pack, name)), name
    assert (back.width, back.height, back.seed, back.stop) == (12.0, 30.0, 9, "max_grains")
    assert back.psd is not None and back.psd.to_dict() == psd.to_dict()
    assert back.domain == pack.domain


def test_the_sphere_csv_has_integer_supports(tmp_path: Path) -> None:
    pack = cubic_pack(side=4, layers=2)
    pio.write_packing_csv(tmp_path / "p.csv", pack)
    lines = (tmp_path / "p.csv").read_text().splitlines()
    assert lines[0] == "x,y,z,r,support_1,support_2,support_3"
    assert lines[1] == "0.5,0.5,0.5,0.5,-1,-3,-3"
    assert lines[17] == "0.5,0.5,1.5,0.5,0,-3,-3"  # the first sphere of layer 2 sits on 0
    assert len(lines) == 1 + 32


def test_the_record_of_a_sphere_pack_names_its_box(tmp_path: Path) -> None:
    meta = json.loads((write_folder(tmp_path / "p", cubic_pack()) / pio.JSON_NAME).read_text())
    assert meta["dim"] == 3
    assert meta["domain"] == {"kind": "box", "width": 4.0, "boundary": "periodic"}
    assert meta["n_disks"] == 48


def test_a_disk_record_and_table_are_unchanged(tmp_path: Path) -> None:
    """2D packs write what they always wrote: no dim, no domain, header x,y,r."""
    pack = Packing(
        x=[0.1, 2.5], y=[1.0, 1.0], r=[1.0, 1.0], support=[[FLOOR, NONE]] * 2, width=10.0,
        height=5.0,
    )  # fmt: skip
    folder = write_folder(tmp_path / "d", pack)
    assert (folder / pio.CSV_NAME).read_text() == "x,y,r\n0.1,1.0,1.0\n2.5,1.0,1.0\n"
    meta = json.loads((folder / pio.JSON_NAME).read_text())
    assert "dim" not in meta and "domain" not in meta
    assert pio.read_packing(folder, check=True).dim == 2


def test_the_lattice_passes_the_read_check(tmp_path: Path) -> None:
    back = pio.read_packing(write_folder(tmp_path / "p", cubic_pack()), check=True)
    assert back.n == 48


@pytest.mark.parametrize(
    ("old", "new", "fragment"),
    [
        ("x,y,z,r,", "x,y,r,z,", ":1: header is 'x,y,r,z,support_1"),
        ("1.5,0.5,0,-3,-3", "1.5,0.5,0,-2,-3", ":18: support_2 = -2.0 is neither"),
        ("1.5,0.5,0,-3,-3", "1.5,0.5,40,-3,-3", ":18: support_1 = 40.0 is neither"),
        ("1.5,0.5,0,-3,-3", "1.5,0.5,0.5,-3,-3", ":18: support_1 = 0.5 is neither"),
        ("1.5,0.5,0,-3,-3", "1.5,0.5,16,-3,-3", ":18: support_1 = 16.0 is neither"),
        ("0.5,0.5,0.5,0.5,-1", "0.5,0.5,0.5,-0.5,-1", ":2: radius -0.5 is not positive"),
        ("0.5,0.5,0.5,0.5,-1,-3,-3\n", "0.5,0.5,0.5,0.5,-1,-3\n", ":2: 6 values, expected 7"),
    ],
)
def test_malformed_sphere_tables_are_refused(
    tmp_path: Path, old: str, new: str, fragment: str
) -> None:
    folder = write_folder(tmp_path / "p", cubic_pack())
    edit_csv(folder, old, new)
    with pytest.raises(InputError, match=r"packing\.csv") as info:
        pio.read_packing(folder)
    assert fragment in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("old", "new", "fragment"),
    [
        # the first sphere moved next to the seam: it overlaps sphere 3 through x = 0
        ("0.5,0.5,0.5,0.5,-1", "0.1,0.5,0.5,0.5,-1", "spheres 0 and 3 (lines 2 and 5) overlap"),
        ("0.5,0.5,0.5,0.5,-1", "0.5,4.0,0.5,0.5,-1", ":2: y = 4.0 is outside the box [0, 4)"),
        ("0.5,0.5,0.5,0.5,-1", "0.5,0.5,0.4,0.5,-1", ":2: sphere 0 (z = 0.4, r = 0.5) reaches"),
        ("0.5,0.5,2.5,0.5,16,", "0.5,0.5,2.6,0.5,16,", ":34: sphere 32 does not touch its"),
        ("0.5,0.5,1.5,0.5,0,-3,-3", "0.5,0.5,1.5,0.5,-1,-3,-3", ":18: sphere 16 rests on the fl"),
    ],
)
def test_the_read_check_refuses_broken_sphere_packs(
    tmp_path: Path, old: str, new: str, fragment: str
) -> None:
    folder = write_folder(tmp_path / "p", cubic_pack())
    edit_csv(folder, old, new)
    pio.read_packing(folder)  # readable as a table ...
    with pytest.raises(InputError) as info:
        pio.read_packing(folder, check=True)  # ... but not a deposited pack
    assert fragment in str(info.value)


def test_a_sphere_record_with_a_disk_table_is_refused(tmp_path: Path) -> None:
    folder = write_folder(tmp_path / "p", cubic_pack(side=4, layers=1))
    (folder / pio.CSV_NAME).write_text("x,y,r\n" + "1.0,1.0,0.5\n" * 16)
    with pytest.raises(InputError, match=":1: header is 'x,y,r', expected 'x,y,z,r"):
        pio.read_packing(folder)


@pytest.mark.parametrize(
    ("change", "fragment"),
    [
        ({"dim": 4}, "'dim' must be 2 (disks) or 3 (spheres), got 4"),
        ({"domain": None}, "a pack of spheres needs 'domain'"),
        ({"dim": 2}, "'domain' is a box but 'dim' is 2"),
        ({"domain": {"kind": "box", "width": 5.0}}, "'domain' has width 5.0 but 'width' is 4.0"),
        ({"domain": {"kind": "box", "width": -1}}, "bad 'domain': width must be positive"),
    ],
)
def test_bad_sphere_records_are_refused(
    tmp_path: Path, change: dict[str, object], fragment: str
) -> None:
    folder = write_folder(tmp_path / "p", cubic_pack(), **change)
    with pytest.raises(InputError, match=r"packing\.json") as info:
        pio.read_packing(folder)
    assert fragment in str(info.value)


# -------------------------------------------------------------------------- stream files


def test_a_sphere_stream_file_reads_exactly(tmp_path: Path) -> None:
    f = tmp_path / "s.csv"
    f.write_text(f"x,y,r,tie\n0.1,7.25,1e-3,{math.pi!r}\n3,0,2.5,0\n")
    x, y, r, theta = pio.read_sphere_stream_csv(f)
    assert x.tolist() == [0.1, 3.0] and y.tolist() == [7.25, 0.0]
    assert r.tolist() == [1e-3, 2.5] and theta.tolist() == [math.pi, 0.0]
    f.write_text("x,y,r\n1,2,3\n")
    assert pio.read_sphere_stream_csv(f)[3].tolist() == [0.0]


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("x,r\n1,1\n", ":1: header is 'x,r', expected 'x,y,r' or 'x,y,r,tie'"),
        ("x,y,r\n", "has a header but no spheres"),
        ("x,y,r\n1,1,0\n", ":2: radius r = 0.0 must be > 0"),
        ("x,y,r,tie\n1,1,1,0\n1,1,1,-0.5\n", ":3: tie = -0.5 must be a direction in radians"),
        ("x,y,r,tie\n1,1,1,6.3\n", ":2: tie = 6.3 must be a direction"),
        ("x,y,r\n1,nan,1\n", ":2: y is 'nan'"),
        ("x,y,r\n1,1\n", ":2: 2 values, expected 3"),
    ],
)
def test_bad_sphere_stream_files_name_the_line(tmp_path: Path, text: str, fragment: str) -> None:
    f = tmp_path / "s.csv"
    f.write_text(text)
    with pytest.raises(InputError) as info:
        pio.read_sphere_stream_csv(f)
    assert fragment in str(info.value)
    assert str(f) in str(info.value) and "\n" not in str(info.value)
