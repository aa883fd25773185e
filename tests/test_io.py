"""Tests of porepack.io.packfiles (files, atomic writes, output folders) and porepack.viz.pack."""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from porepack.errors import InputError
from porepack.io import atomic
from porepack.io import packfiles as pio
from porepack.measure import porosity
from porepack.packing import NONE, Packing

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def make_packing(n: int = 5, *, boundary: str = "periodic", seed: int | None = None) -> Packing:
    """A small hand-made pack with awkward floats (no deposition needed)."""
    x = np.array([0.1, 1 / 3, 5e-324, 39.999999999999993, 7.25, 12.0, 20.5][:n])
    y = np.array([1.0, 2.0000000000000004, 1e-300 + 1.0, 1.5, 3.0, 4.0, 5.0][:n])
    r = np.array([1.0, 0.7, 0.9, 1.1, 0.95, 1.05, 0.8][:n])
    return Packing(
        x=x,
        y=y,
        r=r,
        support=np.full((n, 2), NONE),
        width=40.0,
        height=30.0,
        boundary=boundary,
        seed=seed,
        stop="stream_end",
    )


def write_pack(folder: Path, packing: Packing, **extra: object) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    pio.write_packing_csv(folder / pio.CSV_NAME, packing)
    meta = pio.packing_metadata(packing, window=(0.0, 2.0), porosity=0.5, seconds=0.1)
    meta.update(extra)
    pio.write_json(folder / pio.JSON_NAME, meta)
    return folder


def snapshot(folder: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(folder)): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


# ------------------------------------------------------------------------ atomic writes


def test_atomic_write_text_and_bytes(tmp_path: Path) -> None:
    target = tmp_path / "a.txt"
    atomic.atomic_write_text(target, "one\n")
    assert target.read_text() == "one\n"
    atomic.atomic_write_bytes(target, b"two")
    assert target.read_bytes() == b"two"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_atomic_write_keeps_old_file_on_failure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "a.txt"
    target.write_text("old")

    def fail(src: str, dst: str) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "replace", fail)
    with pytest.raises(OSError, match="No space"):
        atomic.atomic_write_text(target, "new")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]


def test_atomic_write_file_mode_follows_umask(tmp_path: Path) -> None:
    target = tmp_path / "a.txt"
    atomic.atomic_write_text(target, "x")
    mode = target.stat().st_mode & 0o777
    assert mode == 0o666 & ~atomic._umask()


# ------------------------------------------------------------------------ pack round trip


def test_csv_header_and_rows(tmp_path: Path) -> None:
    p = make_packing()
    pio.write_packing_csv(tmp_path / "packing.csv", p)
    lines = (tmp_path / "packing.csv").read_text().splitlines()
    assert lines[0] == "x,y,r"
    assert len(lines) == 1 + p.n
    assert lines[1] == "0.1,1.0,1.0"


def test_csv_of_empty_pack(tmp_path: Path) -> None:
    p = make_packing(0)
    write_pack(tmp_path, p)
    assert (tmp_path / "packing.csv").read_text() == "x,y,r\n"
    q = pio.read_packing(tmp_path)
    assert q.n == 0


@pytest.mark.parametrize("which", ["folder", "json", "csv"])
def test_read_packing_round_trip_is_exact(tmp_path: Path, which: str) -> None:
    p = make_packing(boundary="walls", seed=7)
    write_pack(tmp_path / "run", p)
    path = {
        "folder": tmp_path / "run",
        "json": tmp_path / "run" / "packing.json",
        "csv": tmp_path / "run" / "packing.csv",
    }[which]
    q = pio.read_packing(path)
    for name in ("x", "y", "r"):
        np.testing.assert_array_equal(getattr(q, name), getattr(p, name))
        assert getattr(q, name).tobytes() == getattr(p, name).tobytes()
    assert (q.width, q.height, q.boundary, q.seed, q.stop) == (
        40.0,
        30.0,
        "walls",
        7,
        "stream_end",
    )
    assert q.psd is None
    assert (q.support == NONE).all()
    assert porosity(q, (0.0, 2.0)) == porosity(p, (0.0, 2.0))


finite = st.floats(allow_nan=False, allow_infinity=False)
positive = st.floats(min_value=5e-324, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(finite, finite, positive), max_size=20))
def test_csv_round_trip_is_exact_for_any_floats(rows: list[tuple[float, float, float]]) -> None:
    n = len(rows)
    table = np.array(rows, dtype=float).reshape(n, 3)
    p = Packing(
        x=table[:, 0],
        y=table[:, 1],
        r=table[:, 2],
        support=np.full((n, 2), NONE),
        width=40.0,
        height=30.0,
    )
    with tempfile.TemporaryDirectory() as tmp:
        q = pio.read_packing(write_pack(Path(tmp), p))
    for name in ("x", "y", "r"):
        assert getattr(q, name).tobytes() == getattr(p, name).tobytes()


def test_read_packing_restores_psd(tmp_path: Path) -> None:
    from porepack.psd import make_psd

    psd = make_psd("truncated-normal", 1.0, 0.2)
    base = make_packing()
    p = Packing(
        x=base.x,
        y=base.y,
        r=base.r,
        support=base.support,
        width=base.width,
        height=base.height,
        psd=psd,
        seed=3,
    )
    write_pack(tmp_path, p)
    q = pio.read_packing(tmp_path)
    assert q.psd is not None
    assert (q.psd.law, q.psd.mu, q.psd.sigma) == (psd.law, psd.mu, psd.sigma)
    assert q.d_max == p.d_max


def test_metadata_keys_and_values() -> None:
    p = make_packing(seed=4)
    meta = pio.packing_metadata(
        p, window=(1.0, 2.0), porosity=0.25, seconds=1.5, extra={"max_grains": 10}
    )
    for key in (
        "format",
        "porepack_version",
        "law",
        "mu",
        "sigma",
        "psd",
        "width",
        "height",
        "boundary",
        "seed",
        "stop",
        "n_disks",
        "window",
        "porosity",
        "seconds",
        "max_grains",
    ):
        assert key in meta, key
    assert meta["n_disks"] == 5
    assert meta["window"] == [1.0, 2.0]
    assert meta["seed"] == 4
    assert meta["law"] is None and meta["psd"] is None
    json.dumps(meta, allow_nan=False)


def test_metadata_extra_may_not_replace_standard_keys() -> None:
    with pytest.raises(ValueError, match="porosity"):
        pio.packing_metadata(
            make_packing(), window=(0, 1), porosity=0.1, seconds=0, extra={"porosity": 2}
        )


def test_write_json_is_strict(tmp_path: Path) -> None:
    pio.write_json(tmp_path / "a.json", {"n": np.int64(3), "v": np.float64(0.5)})
    assert json.loads((tmp_path / "a.json").read_text()) == {"n": 3, "v": 0.5}
    with pytest.raises(ValueError):
        pio.write_json(tmp_path / "b.json", {"v": float("nan")})
    assert not (tmp_path / "b.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json"]


@pytest.mark.parametrize("key", ["width", "height", "boundary", "seed", "stop", "n_disks", "psd"])
def test_read_packing_missing_key(tmp_path: Path, key: str) -> None:
    write_pack(tmp_path, make_packing())
    meta = json.loads((tmp_path / "packing.json").read_text())
    del meta[key]
    (tmp_path / "packing.json").write_text(json.dumps(meta))
    with pytest.raises(InputError, match=f"missing key '{key}'"):
        pio.read_packing(tmp_path)


@pytest.mark.parametrize(
    ("mangle", "fragment"),
    [
        (lambda t: t.replace("x,y,r", "x,y,radius"), r"packing.csv:1: header"),
        (lambda t: t.rstrip("\n").rsplit(",", 1)[0] + "\n", r"packing.csv:6: 2 values"),
        (lambda t: t.replace("7.25", "nan"), r"packing.csv:6: x is 'nan'"),
        (lambda t: t.replace("7.25", "inf"), r"packing.csv:6: x is 'inf'"),
        (lambda t: t.replace("7.25", "7.2.5"), r"packing.csv:6: '7.2.5' is not a number"),
        (lambda t: t.replace("\n7.25", "\n\n7.25"), r"packing.csv:6: blank line"),
        (lambda t: t.replace("0.95", "-0.95"), r"packing.csv:6: radius"),
        (lambda t: "\n".join(t.splitlines()[:-1]) + "\n", r"has 4 disks but .* n_disks = 5"),
        (lambda t: "", r"packing.csv is empty"),
    ],
)
def test_read_packing_bad_csv(tmp_path: Path, mangle: Callable[[str], str], fragment: str) -> None:
    write_pack(tmp_path, make_packing())
    csv = tmp_path / "packing.csv"
    csv.write_text(mangle(csv.read_text()))
    with pytest.raises(InputError, match=fragment) as info:
        pio.read_packing(tmp_path)
    assert "\n" not in str(info.value)


def test_read_packing_bad_json_and_missing_files(tmp_path: Path) -> None:
    write_pack(tmp_path, make_packing())
    (tmp_path / "packing.json").write_text('{"width": 40,\n "height": }')
    with pytest.raises(InputError, match=r"packing.json:2: not valid JSON"):
        pio.read_packing(tmp_path)
    (tmp_path / "packing.json").write_text("[1, 2]")
    with pytest.raises(InputError, match="expected a JSON object"):
        pio.read_packing(tmp_path)
    (tmp_path / "packing.json").unlink()
    with pytest.raises(InputError, match="does not exist"):
        pio.read_packing(tmp_path)
    with pytest.raises(InputError, match="neither an output folder"):
        pio.read_packing(tmp_path / "packing.txt")


def test_read_packing_bad_json_values(tmp_path: Path) -> None:
    write_pack(tmp_path, make_packing(), width="wide")
    with pytest.raises(InputError, match="'width' must be a finite number"):
        pio.read_packing(tmp_path)
    write_pack(tmp_path, make_packing(), boundary="circle")
    with pytest.raises(InputError, match="unknown boundary 'circle'"):
        pio.read_packing(tmp_path)


# ------------------------------------------------------------------------ stream files


def test_read_stream_with_and_without_tie(tmp_path: Path) -> None:
    f = tmp_path / "s.csv"
    f.write_text("x,r\n1.5,1\n2.5,0.5\n")
    x, r, tie = pio.read_stream_csv(f)
    assert x.tolist() == [1.5, 2.5] and r.tolist() == [1.0, 0.5]
    assert tie.tolist() == [1, 1] and tie.dtype == np.int64
    f.write_bytes(b"x, r, tie\r\n1.5,1,-1\r\n2.5,0.5,+1\r\n")
    x, r, tie = pio.read_stream_csv(f)
    assert tie.tolist() == [-1, 1]


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("", r"s.csv is empty"),
        ("x,r\n", r"header but no disks"),
        ("x,y\n1,2\n", r"s.csv:1: header is 'x,y', expected 'x,r' or 'x,r,tie'"),
        ("x,r\n1,1\n2\n", r"s.csv:3: 1 values, expected 2"),
        ("x,r\n1,1\n2,1,1\n", r"s.csv:3: 3 values, expected 2"),
        ("x,r\n1,1\nnan,1\n", r"s.csv:3: x is 'nan'"),
        ("x,r\n1,inf\n", r"s.csv:2: r is 'inf'"),
        ("x,r\n1,0\n", r"s.csv:2: radius r = 0.0 must be > 0"),
        ("x,r\n1,-2\n", r"s.csv:2: radius"),
        ("x,r\n1,a\n", r"s.csv:2: 'a' is not a number"),
        ("x,r,tie\n1,1,1\n2,1,0\n", r"s.csv:3: tie = 0.0 must be \+1 or -1"),
        ("x,r,tie\n1,1,0.5\n", r"s.csv:2: tie"),
        ("x,r\n\n\n", r"s.csv:2: blank line"),
    ],
)
def test_read_stream_rejects(tmp_path: Path, text: str, fragment: str) -> None:
    f = tmp_path / "s.csv"
    f.write_text(text)
    with pytest.raises(InputError, match=fragment) as info:
        pio.read_stream_csv(f)
    assert "\n" not in str(info.value)


def test_read_stream_missing_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="does not exist"):
        pio.read_stream_csv(tmp_path / "nope.csv")
    with pytest.raises(InputError, match="is a folder"):
        pio.read_stream_csv(tmp_path)


# ------------------------------------------------------------------------ output folder


def test_output_folder_new_target_with_parents(tmp_path: Path) -> None:
    out = tmp_path / "runs" / "deep" / "demo"
    with pio.OutputFolder(out) as stage:
        assert stage.parent == out.parent and stage != out
        (stage / "a.txt").write_text("a")
        (stage / "b.json").write_text("{}")
        assert not out.exists()
    assert snapshot(out) == {"a.txt": b"a", "b.json": b"{}"}
    assert sorted(p.name for p in out.parent.iterdir()) == ["demo"]


def test_output_folder_refuses_non_empty_without_force(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("precious")
    with pytest.raises(InputError, match=r"is not empty; pass --force .* another --out"):
        pio.OutputFolder(out)
    assert snapshot(out) == {"keep.txt": b"precious"}


def test_output_folder_accepts_empty_existing(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    with pio.OutputFolder(out) as stage:
        (stage / "a.txt").write_text("a")
    assert snapshot(out) == {"a.txt": b"a"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_output_folder_force_replaces_and_removes_stale_managed(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "packing.csv").write_text("old")
    (out / "packing.png").write_text("old picture")
    (out / "notes.txt").write_text("mine")
    managed = ("packing.csv", "packing.json", "packing.png")
    with pio.OutputFolder(out, force=True, managed=managed) as stage:
        (stage / "packing.csv").write_text("new")
        (stage / "packing.json").write_text("{}")
    assert snapshot(out) == {"notes.txt": b"mine", "packing.csv": b"new", "packing.json": b"{}"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.parametrize("exists", [True, False])
def test_output_folder_failure_leaves_target_as_it_was(tmp_path: Path, exists: bool) -> None:
    out = tmp_path / "parent" / "out"
    if exists:
        out.mkdir(parents=True)
        (out / "packing.csv").write_text("old")
        (out / "packing.json").write_text('{"old": 1}')
    before = snapshot(out) if exists else None
    with pytest.raises(RuntimeError, match="boom"), pio.OutputFolder(out, force=True) as stage:
        (stage / "packing.csv").write_text("new")
        raise RuntimeError("boom")
    if exists:
        assert snapshot(out) == before
        assert sorted(p.name for p in out.parent.iterdir()) == ["out"]
    else:
        assert not (tmp_path / "parent").exists()  # the created parent is removed again


def test_output_folder_commit_failure_cleans_up(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "packing.csv").write_text("old")

    def fail(src: str, dst: str) -> None:
        raise OSError(5, "Input/output error")

    with pytest.raises(OSError, match="Input/output"), pio.OutputFolder(out, force=True) as stage:
        (stage / "packing.csv").write_text("new")
        monkeypatch.setattr(atomic.os, "replace", fail)
    assert snapshot(out) == {"packing.csv": b"old"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_output_folder_target_is_a_file(tmp_path: Path) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(InputError, match="is not a folder; choose another --out"):
        pio.OutputFolder(f)


def test_output_folder_unwritable(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    folder = pio.OutputFolder(blocker / "sub" / "out")
    with pytest.raises(InputError, match=r"cannot write output folder .* another --out"):
        folder.__enter__()
    assert blocker.read_text() == "x"


@pytest.mark.skipif(
    not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root ignores permissions"
)
def test_output_folder_read_only_parent(tmp_path: Path) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        with pytest.raises(InputError, match="cannot write output folder"):
            pio.OutputFolder(ro / "out").__enter__()
    finally:
        ro.chmod(0o700)


# ------------------------------------------------------------------------------- plots


@pytest.mark.parametrize("boundary", ["periodic", "walls"])
def test_plot_png_and_svg(tmp_path: Path, boundary: str) -> None:
    from porepack.viz.pack import plot_packing

    p = make_packing(boundary=boundary)
    png = plot_packing(p, tmp_path / "p.png", window=(0.5, 3.0), dpi=50)
    assert png.read_bytes()[:8] == PNG_MAGIC
    svg = plot_packing(p, tmp_path / "p.svg", window=(0.5, 3.0))
    text = svg.read_text()
    assert "<svg" in text and "porosity" in text
    assert sorted(q.name for q in tmp_path.iterdir()) == ["p.png", "p.svg"]


def test_plot_without_window_on_shallow_pack(tmp_path: Path) -> None:
    from porepack.viz.pack import plot_packing

    out = plot_packing(make_packing(), tmp_path / "p.png", dpi=40)
    assert out.read_bytes()[:8] == PNG_MAGIC


def test_plot_unknown_extension(tmp_path: Path) -> None:
    from porepack.viz.pack import plot_packing

    with pytest.raises(InputError, match=r"unknown extension; use one of \.png"):
        plot_packing(make_packing(), tmp_path / "p.bmp")
    assert not any(tmp_path.iterdir())


def test_periodic_ghost_copies() -> None:
    from porepack.domain import Strip

    x = np.array([0.5, 20.0, 39.8])
    y = np.array([1.0, 2.0, 3.0])
    r = np.array([1.0, 1.0, 1.0])
    xs, ys, rs = Strip(40.0).ghost_copies(x, y, r)
    assert xs.tolist() == [0.5, 20.0, 39.8, 40.5, 39.8 - 40.0]
    assert ys.tolist() == [1.0, 2.0, 3.0, 1.0, 3.0]
    assert rs.size == 5


def test_output_folder_replaces_a_subfolder_whole_or_not_at_all(tmp_path: Path) -> None:
    target = tmp_path / "run"
    (target / "seed-0").mkdir(parents=True)
    (target / "seed-0" / "old.txt").write_text("old")
    with pytest.raises(RuntimeError), pio.OutputFolder(target, force=True) as stage:
        (stage / "seed-0").mkdir()
        (stage / "seed-0" / "new.txt").write_text("new")
        raise RuntimeError("crash before the commit")
    assert sorted(p.name for p in (target / "seed-0").iterdir()) == ["old.txt"]
    with pio.OutputFolder(target, force=True) as stage:
        (stage / "seed-0").mkdir()
        (stage / "seed-0" / "new.txt").write_text("new")
    assert sorted(p.name for p in (target / "seed-0").iterdir()) == ["new.txt"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
