"""Mutation audit: does the test suite catch small deliberate bugs?

Each mutation is a small textual patch: an exact source snippet, its mutated form, the
files it may live in, and the test files that should catch it. For each mutation in turn
the script patches the first candidate file that holds the snippet exactly once, runs
those test files with pytest, and restores the file (bytes and modification time) whatever
happens, also on an error or Ctrl-C. The mutation is *caught* when pytest reports failing
tests (exit code 1). A snippet found in no candidate file is reported as "not applicable":
the code moved or changed, and the mutation needs updating; it does not count as caught.

The mutated runs write no bytecode and use a throw-away numba cache, so no compiled trace
of a mutant outlives it. Before mutating anything the script runs every listed test file
once on the clean tree and stops if that fails.

Usage::

    python benchmarks/mutation_audit.py            # all mutations, their own test files
    python benchmarks/mutation_audit.py --suite    # each against the whole default suite
    python benchmarks/mutation_audit.py -k window  # only mutations whose name contains it

Exit code 0 when every applicable mutation is caught, 1 otherwise.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

FIT = ("porepack/study/fit.py",)
SWEEP_FIT = ("porepack/study/fit.py",)
COMPARE = ("porepack/study/crosscheck.py",)
EXACT = ("porepack/measure/exact.py",)
RASTER = ("porepack/measure/raster.py", "porepack/io/export.py")

FIT_TESTS = ("tests/test_fit.py", "tests/test_study_cli.py")
COMPARE_TESTS = ("tests/test_compare.py", "tests/test_validation_cli.py")
PROFILE_TESTS = ("tests/test_porosity.py",)
RASTER_TESTS = ("tests/test_export.py",)


@dataclass(frozen=True)
class Mutation:
    """One deliberate bug: replace ``snippet`` by ``mutant`` in the first of ``files``."""

    name: str
    what: str
    files: tuple[str, ...]
    snippet: str
    mutant: str
    tests: tuple[str, ...]


MUTATIONS: tuple[Mutation, ...] = (
    Mutation("fit-record-a-c", "a <-> c in the fit record", FIT,
             'names = ("a", "b", "c")', 'names = ("c", "b", "a")', FIT_TESTS),
    Mutation("single-study-a-c", "a <-> c in the one-pack studies' record", SWEEP_FIT,
             'c[:, i].tolist() for i, n in enumerate("abc")',
             'c[:, i].tolist() for i, n in enumerate("cba")', FIT_TESTS),
    Mutation("note-reversed", "the note's coefficients reversed in the comparison", FIT,
             "_design(s) @ np.asarray(note, dtype=float)",
             "_design(s) @ np.asarray(note[::-1], dtype=float)", FIT_TESTS),
    Mutation("cov-over-n", "fit covariance divided by n instead of n - 3", FIT,
             "cov = ssr / dof *", "cov = ssr / s.size *", FIT_TESTS),
    Mutation("replicate-ddof0", "replicate spread with ddof 0", FIT,
             "sq / np.maximum(n - 1, 1)", "sq / n", FIT_TESTS),
    Mutation("single-study-ddof0", "one-pack studies' spread with ddof 0", SWEEP_FIT,
             "np.std(c[:, i], ddof=1)", "np.std(c[:, i], ddof=0)", FIT_TESTS),
    Mutation("interval-z1", "engine comparison interval with z = 1 instead of t", COMPARE,
             "float(stats.t.ppf(0.5 + 0.5 * confidence, n - 1))", "1.0", COMPARE_TESTS),
    Mutation("window-higher-top", "common window takes the higher of the two tops", COMPARE,
             "min(wa[1], wb[1])", "max(wa[1], wb[1])", COMPARE_TESTS),
    Mutation("profile-floor-count", "profile drops its top slice (slice count rounded down)",
             EXACT, "int(np.ceil(top / thickness))", "int(top // thickness)", PROFILE_TESTS),
    Mutation("profile-top-empty", "profile drops its top slice (no disk reaches it)", EXACT,
             "-1, nslices - 1)", "-1, nslices - 2)",
             PROFILE_TESTS),
    Mutation("column-half-line", "column profile sampled half a line off the midpoints",
             EXACT, "dx = (k + 0.5) * step - x[j]", "dx = k * step - x[j]", PROFILE_TESTS),
    Mutation("image-wraps-walls", "image export wraps wall packs across x = 0 / x = L",
             RASTER, "for shift in (0, nx, -nx) if periodic else (0,):",
             "for shift in (0, nx, -nx):", RASTER_TESTS),
)  # fmt: skip


@dataclass(frozen=True)
class Outcome:
    """What happened to one mutation."""

    mutation: Mutation
    status: str  # "caught", "NOT CAUGHT", "not applicable", "error"
    file: str
    detail: str
    seconds: float


def _pytest(
    tests: tuple[str, ...], *, suite: bool, numba_cache: str
) -> tuple[int, str, list[str]]:
    """Run pytest on ``tests`` (or the whole default suite): exit code, summary line and
    the failing tests."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), PYTHONDONTWRITEBYTECODE="1",
               NUMBA_CACHE_DIR=numba_cache)  # fmt: skip
    cmd = [sys.executable, "-m", "pytest", "-q", "-rfE", "-p", "no:cacheprovider", "--no-header"]
    if not suite:
        cmd += list(tests)
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    lines = [ln for ln in proc.stdout.splitlines() if ln.strip()]
    summary = next((ln for ln in reversed(lines) if re.search(r"\d+ (passed|failed)", ln)), "")
    failing = [ln.split(" - ")[0] for ln in lines if ln.startswith(("FAILED ", "ERROR "))]
    return proc.returncode, summary.strip("= ").strip() or (proc.stderr.strip()[-200:]), failing


def _locate(m: Mutation) -> tuple[Path | None, str]:
    """The candidate file that holds the snippet exactly once, or why there is none."""
    reasons = []
    for rel in m.files:
        path = ROOT / rel
        if not path.is_file():
            reasons.append(f"{rel}: no such file")
            continue
        count = path.read_text().count(m.snippet)
        if count == 1:
            return path, ""
        reasons.append(f"{rel}: snippet found {count} times")
    return None, "; ".join(reasons)


@contextmanager
def _patched(path: Path, snippet: str, mutant: str) -> Iterator[None]:
    """Apply the mutation for the duration of the block; always restore bytes and mtime."""
    original = path.read_bytes()
    stat = path.stat()
    try:
        path.write_bytes(original.replace(snippet.encode(), mutant.encode(), 1))
        yield
    finally:
        path.write_bytes(original)
        os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))


def audit(mutations: tuple[Mutation, ...], *, suite: bool, numba_cache: str) -> list[Outcome]:
    """Apply each mutation in turn and run its tests; see the module docstring.

    ``numba_cache`` is a throw-away folder: a mutant's compiled functions carry the mutated
    file's time stamp, so the restored file never loads them.
    """
    outcomes = []
    for m in mutations:
        start = time.perf_counter()
        path, why = _locate(m)
        if path is None:
            outcomes.append(Outcome(m, "not applicable", "-", why, 0.0))
            continue
        rel = path.relative_to(ROOT).as_posix()
        with _patched(path, m.snippet, m.mutant):
            code, summary, _ = _pytest(m.tests, suite=suite, numba_cache=numba_cache)
        status = {0: "NOT CAUGHT", 1: "caught"}.get(code, "error")
        if status == "error":
            summary = f"pytest exit code {code}: {summary}"
        outcomes.append(Outcome(m, status, rel, summary, time.perf_counter() - start))
        print(f"  {m.name:<20} {status:<14} {summary}", file=sys.stderr, flush=True)
    return outcomes


def table(outcomes: list[Outcome], *, suite: bool) -> str:
    """A plain-text table of the outcomes."""
    head = ("mutation", "file", "tests run", "caught", "pytest")
    rows = []
    for o in outcomes:
        tests = "whole suite" if suite else " ".join(Path(t).stem for t in o.mutation.tests)
        caught = {"caught": "yes", "NOT CAUGHT": "NO"}.get(o.status, o.status)
        rows.append((o.mutation.name, o.file, tests, caught, o.detail))
    widths = [max(len(str(r[i])) for r in (head, *rows)) for i in range(len(head) - 1)]
    lines = []
    for r in (head, *rows):
        cells = [str(c).ljust(w) for c, w in zip(r[:-1], widths, strict=True)]
        lines.append("  ".join([*cells, str(r[-1])]).rstrip())
    lines.insert(1, "-" * len(lines[0]))
    return "\n".join(lines)


def _terminate(signum: int, frame: object) -> None:
    raise KeyboardInterrupt  # unwinds through _patched, which restores the file


def main(argv: list[str] | None = None) -> int:
    """Run the audit and print the table; see the module docstring."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--suite", action="store_true", help="run the whole default suite")
    parser.add_argument("-k", metavar="TEXT", help="only mutations whose name contains TEXT")
    args = parser.parse_args(argv)
    chosen = tuple(m for m in MUTATIONS if not args.k or args.k in m.name)
    if not chosen:
        parser.error(f"no mutation name contains {args.k!r}")
    # Ctrl-C, kill and a closed terminal all unwind through _patched (SIGINT explicitly:
    # a shell starts background jobs with it ignored)
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _terminate)

    files = tuple(dict.fromkeys(t for m in chosen for t in m.tests))
    with tempfile.TemporaryDirectory(prefix="porepack-mutants-") as cache:
        code, summary, failing = _pytest(files, suite=args.suite, numba_cache=cache)
        if code != 0:
            print(f"the clean tree fails its tests ({summary}); fix that first", file=sys.stderr)
            print("\n".join(failing), file=sys.stderr)
            return 2
        print(f"clean tree: {summary}", file=sys.stderr)
        outcomes = audit(chosen, suite=args.suite, numba_cache=cache)
    print(table(outcomes, suite=args.suite))
    applicable = [o for o in outcomes if o.status != "not applicable"]
    caught = sum(o.status == "caught" for o in applicable)
    print(f"\n{caught} of {len(applicable)} applicable mutations caught; "
          f"{len(outcomes) - len(applicable)} not applicable")  # fmt: skip
    return 0 if caught == len(applicable) else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("interrupted; every mutated file was restored", file=sys.stderr)
        sys.exit(130)
