"""Nothing lost: every file porepack writes is written atomically.

A file is written under a temporary name in its folder and renamed over the target, so a
crash in the middle of a write leaves the previous file intact. These tests crash writes
for real (SIGKILL of a process stopped inside a write) and by injected failures, for every
writer: `atomic_write_bytes`/`atomic_write_text`, `write_packing_csv`, `write_json`,
`plot_packing`, `OutputFolder` and the commands ``simulate`` and ``stress``. A static scan
keeps new code on the atomic helpers.
"""

from __future__ import annotations

import ast
import json
import os
import signal
import subprocess
import sys
import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest

import porepack
from porepack.cli import app as cli
from porepack.errors import InputError
from porepack.io import atomic
from porepack.io import packfiles as pio

ROOT = Path(__file__).resolve().parents[1]
SIM = ["simulate", "--mu", "1", "--sigma", "0.2", "--width", "40", "--height", "30"]


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def visible(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if not p.name.startswith("."))


def crash_inside(code: str, marker_call: str | None) -> None:
    """Run ``code`` in a child where ``_hang()`` announces itself and sleeps, and SIGKILL
    the child there, in the middle of the write. ``marker_call`` (``module.attr``) is
    replaced by ``_hang``; with None, ``code`` calls ``_hang()`` itself."""
    prelude = textwrap.dedent(
        """
        import sys, time, importlib
        def _hang(*args, **kwargs):
            sys.stdout.write("IN-WRITE\\n"); sys.stdout.flush()
            time.sleep(120)
        """
    )
    if marker_call is not None:
        module, attr = marker_call.rsplit(".", 1)
        prelude += f"setattr(importlib.import_module({module!r}), {attr!r}, _hang)\n"
    proc = subprocess.Popen(
        [sys.executable, "-c", prelude + textwrap.dedent(code)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
    )
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        assert line.strip() == "IN-WRITE", (line, proc.stderr.read() if proc.stderr else "")
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=60)
        assert proc.returncode == -signal.SIGKILL
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=60)
        for stream in (proc.stdout, proc.stderr):
            if stream is not None:
                stream.close()


# --------------------------------------------------------------------- real crashes


@pytest.mark.parametrize("where", ["os.fsync", "os.replace"])
def test_a_killed_atomic_write_leaves_the_old_file(tmp_path: Path, where: str) -> None:
    target = tmp_path / "packing.csv"
    target.write_text("old content\n")
    crash_inside(
        f"""
        from porepack.io import atomic as io
        io.atomic_write_text({str(target)!r}, "new " * 1_000_000)
        """,
        where,
    )
    assert target.read_text() == "old content\n"
    assert visible(tmp_path) == ["packing.csv"]  # at most a hidden temporary file is left


def test_a_killed_simulate_leaves_the_previous_run(tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert cli.main([*SIM, "--seed", "1", "--out", str(out)]) == 0
    before = snapshot(out)
    crash_inside(
        f"""
        from porepack.cli import app as cli
        cli.main({[*SIM, "--seed", "2", "--out", str(out), "--force"]!r})
        """,
        "porepack.viz.pack.plot_packing",
    )
    assert snapshot(out) == before
    assert visible(tmp_path) == ["out"]
    assert porepack.read_packing(out, check=True).seed == 1


def test_a_crash_between_the_renames_of_a_commit_is_detected(tmp_path: Path) -> None:
    """Killed after the new packing.csv replaced the old one but before the new JSON did:
    each file is complete (old JSON, new CSV), and reading the pair is refused, not wrong."""
    out = tmp_path / "out"
    assert cli.main([*SIM, "--seed", "1", "--max-disks", "300", "--out", str(out)]) == 0
    old_json = (out / "packing.json").read_bytes()
    argv = [*SIM, "--seed", "2", "--max-disks", "300", "--out", str(out), "--force", "--no-plot"]
    code = f"""
        import os
        from porepack.cli import app as cli
        from porepack.io import atomic as io
        real = os.replace
        def replace(src, dst):  # the commit renames into {str(out)!r}: stop before the JSON
            if str(dst) == {str(out / "packing.json")!r}:
                _hang()
            return real(src, dst)
        io.os.replace = replace
        cli.main({argv!r})
    """
    crash_inside(code, None)
    assert (out / "packing.json").read_bytes() == old_json
    new = porepack.simulate(mu=1.0, sigma=0.2, width=40.0, height=30.0, seed=2, max_grains=300)
    rows = (out / "packing.csv").read_text().splitlines()
    assert len(rows) == 301 and float(rows[1].split(",")[0]) == new.x[0]  # the new table
    with pytest.raises(InputError, match="does not match the checksum"):
        porepack.read_packing(out)


# ------------------------------------------------------------------ injected failures


def fail_after_half(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make every file write stop half-way with 'disk full'."""
    real_fdopen = os.fdopen

    class HalfFile:
        def __init__(self, fh: object) -> None:
            self.fh = fh

        def __enter__(self) -> HalfFile:
            return self

        def __exit__(self, *exc: object) -> None:
            self.fh.close()  # type: ignore[attr-defined]

        def write(self, data: bytes) -> int:
            self.fh.write(data[: len(data) // 2])  # type: ignore[attr-defined]
            self.fh.flush()  # type: ignore[attr-defined]
            raise OSError(28, "No space left on device")

        def __getattr__(self, name: str) -> object:
            return getattr(self.fh, name)

    monkeypatch.setattr(atomic.os, "fdopen", lambda *a, **k: HalfFile(real_fdopen(*a, **k)))


def small_pack() -> porepack.Packing:
    return porepack.simulate(mu=1.0, sigma=0.2, width=40.0, height=30.0, seed=3)


WRITERS: dict[str, Callable[[Path], object]] = {
    "atomic_write_bytes": lambda p: atomic.atomic_write_bytes(p, b"new" * 1000),
    "atomic_write_text": lambda p: atomic.atomic_write_text(p, "new" * 1000),
    "write_packing_csv": lambda p: pio.write_packing_csv(p, small_pack()),
    "write_json": lambda p: pio.write_json(p, {"n": 1, "x": list(range(1000))}),
    "plot_packing": lambda p: __import__("porepack.viz.pack").viz.pack.plot_packing(
        small_pack(), p.with_suffix(".png")
    ),
}


@pytest.mark.parametrize("failure", ["half-written", "fsync", "rename"])
@pytest.mark.parametrize("writer", sorted(WRITERS))
def test_a_failed_write_leaves_the_old_file_and_no_leftovers(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, writer: str, failure: str
) -> None:
    target = tmp_path / ("out.png" if writer == "plot_packing" else "out.dat")
    target.write_bytes(b"previous")

    def boom(*args: object) -> None:
        raise OSError(5, "Input/output error")

    if failure == "half-written":
        fail_after_half(monkeypatch)
    else:
        monkeypatch.setattr(atomic.os, "fsync" if failure == "fsync" else "replace", boom)
    with pytest.raises(OSError, match=r"No space left|Input/output error"):
        WRITERS[writer](target)
    assert target.read_bytes() == b"previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == [target.name]


def test_a_write_that_succeeds_replaces_the_file_whole(tmp_path: Path) -> None:
    target = tmp_path / "packing.csv"
    target.write_text("previous")
    sha = pio.write_packing_csv(target, small_pack())
    assert target.read_text().startswith("x,y,r\n")
    import hashlib

    assert hashlib.sha256(target.read_bytes()).hexdigest() == sha
    assert sorted(p.name for p in tmp_path.iterdir()) == ["packing.csv"]


@pytest.mark.parametrize("failure", ["half-written", "rename"])
def test_a_failed_simulate_keeps_the_previous_folder(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    failure: str,
) -> None:
    out = tmp_path / "out"
    assert cli.main([*SIM, "--seed", "1", "--out", str(out)]) == 0
    before = snapshot(out)
    if failure == "half-written":
        fail_after_half(monkeypatch)
    else:
        real = os.replace

        def replace(src: str, dst: str) -> None:
            if str(dst).endswith("packing.csv"):
                raise OSError(5, "Input/output error")
            real(src, dst)

        monkeypatch.setattr(atomic.os, "replace", replace)
    assert cli.main([*SIM, "--seed", "2", "--out", str(out), "--force"]) == 1
    assert "Traceback" not in capsys.readouterr().err
    assert snapshot(out) == before
    assert visible(tmp_path) == ["out"]


def test_a_failed_stress_report_keeps_the_previous_json(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    report = tmp_path / "stress.json"
    assert cli.main(["stress", "--streams", "3", "--disks", "60", "--report", str(report)]) == 0
    before = report.read_bytes()
    assert json.loads(before)["streams"] == 3
    fail_after_half(monkeypatch)
    assert cli.main(["stress", "--streams", "4", "--disks", "60", "--report", str(report)]) == 1
    assert report.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["stress.json"]
    capsys.readouterr()


# -------------------------------------------------------------------------- the scan

#: Calls that write a file by name, not through porepack.io.atomic's helpers.
_RAW_WRITES = {"write_text", "write_bytes", "tofile", "savetxt", "to_csv"}
#: Calls that write to their first argument: allowed only into an in-memory buffer.
_BUFFER_WRITES = {"savefig", "save", "savez", "savez_compressed"}


def raw_writes(path: Path, label: str) -> list[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
        where = f"{label}:{node.lineno}"
        if name == "open" and len(node.args) >= 2:
            mode = node.args[1]
            if isinstance(mode, ast.Constant) and set(str(mode.value)) & set("wax+"):
                found.append(f"{where}: open(..., {mode.value!r})")
        elif name in _RAW_WRITES:
            found.append(f"{where}: .{name}()")
        elif name in _BUFFER_WRITES and node.args:
            first = node.args[0]
            if not (isinstance(first, ast.Name) and "buf" in first.id):
                found.append(f"{where}: .{name}() to a file, not a buffer")
    return found


def test_no_module_writes_a_file_except_atomically() -> None:
    """Library code writes files only through porepack.io.atomic's helpers (or a module's
    own temporary-name-then-rename code, which must write to an in-memory buffer first).
    Docstring examples are not code and are not scanned."""
    found = []
    for path in sorted((ROOT / "porepack").rglob("*.py")):
        found += raw_writes(path, str(path.relative_to(ROOT)))
    assert found == [], "non-atomic writes:\n" + "\n".join(found)


def test_the_scan_finds_raw_writes(tmp_path: Path) -> None:
    probe = tmp_path / "probe.py"
    probe.write_text(
        "from pathlib import Path\n"
        "import numpy as np\n"
        "Path('a').write_text('x')\n"
        "open('b', 'w')\n"
        "open('c')\n"
        "np.save('c.npy', np.zeros(2))\n"
        "buffer = None\n"
        "np.save(buffer, np.zeros(2))\n"
    )
    assert raw_writes(probe, "probe.py") == [
        "probe.py:3: .write_text()",
        "probe.py:4: open(..., 'w')",
        "probe.py:6: .save() to a file, not a buffer",
    ]


def test_a_writer_that_takes_a_file_name_writes_atomically(tmp_path: Path) -> None:
    target = tmp_path / "pack.vtu"
    target.write_text("old")
    seen: list[Path] = []

    def write(tmp: Path) -> None:
        seen.append(tmp)
        assert tmp.parent == tmp_path and tmp.suffix == ".vtu" and tmp.name.startswith(".")
        tmp.write_text("new")

    atomic.atomic_write_via(target, write)
    assert target.read_text() == "new" and not seen[0].exists()

    def broken(tmp: Path) -> None:
        tmp.write_text("half")
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space left"):
        atomic.atomic_write_via(target, broken)
    assert target.read_text() == "new" and visible(tmp_path) == ["pack.vtu"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pack.vtu"]
