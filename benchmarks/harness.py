"""What the benchmark study's parts share: results, the machine, timers of single runs.

`BenchResult` is one part's rows; `machine` names the cores, CPU and versions; the timers
run the compiled kernels (`kernel_seconds`, `sphere_kernel_seconds`), measure working memory
(`working_bytes`) or time whole commands in fresh processes (`simulate_seconds`,
`python_seconds`, `paper_sweep_seconds`, `compiled_functions`). `markdown_table` prints rows.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time
import tracemalloc
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "COMPILE_PROBE",
    "COMPILE_PROBE_3D",
    "FIRST_RUN_3D_CODE",
    "FIRST_RUN_ARGS",
    "SIZES",
    "SPHERE_BOX",
    "BenchResult",
    "compiled_functions",
    "kernel_seconds",
    "machine",
    "markdown_table",
    "paper_sweep_seconds",
    "pick",
    "python_seconds",
    "simulate_seconds",
    "sphere_kernel_seconds",
    "sphere_stream",
    "working_bytes",
]

SIZES: tuple[str, ...] = ("quick", "full")


@dataclass(frozen=True)
class BenchResult:
    """Rows of one benchmark part, with what it found and how it was run."""

    part: str
    size: str
    rows: list[dict[str, Any]]
    summary: dict[str, Any] = field(default_factory=dict)
    tables: dict[str, list[dict[str, Any]]] = field(default_factory=dict)


def machine() -> dict[str, Any]:
    """Cores, CPU model and package versions of this machine."""
    import numba
    import scipy

    from porepack.io.record import porepack_version

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    info: dict[str, Any] = {
        "cores": os.cpu_count(),
        "cpu": cpu,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "porepack": porepack_version(),
    }
    from importlib.metadata import PackageNotFoundError, version

    for name in ("pymunk", "shapely"):
        try:
            info[name] = version(name)
        except PackageNotFoundError:
            info[name] = None
    return info


def pick(size: str, quick: Any, full: Any) -> Any:
    """``quick`` for the quick size of a part, ``full`` for the full one."""
    return quick if size == "quick" else full


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """Rows as a markdown table, numbers to four significant figures.

    Examples
    --------
    >>> print(markdown_table([{"a": 1, "b": 0.123456}]))
    | a | b |
    |---|---|
    | 1 | 0.1235 |
    """
    if not rows:
        return "(no rows)"
    keys = list(dict.fromkeys(key for row in rows for key in row))

    def fmt(v: Any) -> str:
        if isinstance(v, float):
            return f"{v:.4g}"
        return "" if v is None else str(v)

    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(fmt(row.get(k)) for k in keys) + " |" for row in rows]
    return "\n".join(lines)


def kernel_seconds(
    x: np.ndarray, r: np.ndarray, t: np.ndarray, width: float, rmax: float
) -> tuple[float, np.ndarray]:
    """Seconds and per-disk events of depositing the sequence ``x, r, t`` on an empty
    periodic strip, with the grid of cells ``2 rmax`` wide or more.

    Times `porepack.deposit_sequence` (the compiled kernel fed the given disks: no stream
    sampling). Its input check, state set-up and output copies add about 0.15 ms a call on
    the development machine: 0.15 us a disk at 10^3 disks, within the noise from 10^4 (the
    kernel was timed alone before the harness moved out of the package).
    """
    from porepack import deposit_sequence

    start = time.perf_counter()
    p = deposit_sequence(x, r, t, width=width, height=1e300, cell_width=2.0 * rmax)
    seconds = time.perf_counter() - start
    assert p.n == x.size and p.events is not None, f"deposited {p.n} of {x.size} disks"
    return seconds, p.events


def working_bytes(stream: Any, n: int) -> float:
    """Peak bytes per grain of depositing ``n`` grains of ``stream`` beyond the output
    arrays (tracemalloc, which sees numpy's allocations); disks on a strip, spheres in a
    box (the outputs then include z)."""
    from porepack import deposit_stream

    tracemalloc.start()
    p = deposit_stream(stream, height=1e15, max_grains=n)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    arrays = (p.x, p.y, p.z, p.r, p.support, p.events)
    out = sum(a.nbytes for a in arrays if a is not None)
    return (peak - out) / n


def paper_sweep_seconds(out: Path, workers: int) -> float:
    """Wall seconds of one ``porepack sweep --preset paper`` process writing to ``out``."""
    cmd = [sys.executable, "-m", "porepack", "sweep", "--preset", "paper", "--no-progress",
           "--workers", str(workers), "--out", str(out)]  # fmt: skip
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


#: The command whose first run after a fresh install the ``first-run`` part times.
FIRST_RUN_ARGS: tuple[str, ...] = (
    "simulate", "--mu", "30", "--sigma", "6", "--width", "4000", "--height", "600",
    "--no-plot", "--no-progress", "--quiet",
)  # fmt: skip


#: Run in a fresh process: deposit and measure once, print what numba compiled and for
#: how long (seconds including the functions each one calls), one "name seconds" a line.
COMPILE_PROBE = """
from numba.core import event
from porepack import simulate
from porepack.measure import porosity
with event.install_recorder("numba:compile") as recorder:
    porosity(simulate(mu=30.0, sigma=6.0, width=4000.0, height=600.0, seed=0))
starts = {}
for stamp, ev in recorder.buffer:
    func = ev.data["dispatcher"].py_func
    name = func.__module__ + "." + func.__qualname__
    if ev.is_start:
        starts[name] = stamp
    elif name.startswith("porepack."):
        print(name, stamp - starts[name])
"""


def compiled_functions(code: str) -> list[dict[str, Any]]:
    """What numba compiles running ``code`` on an empty cache in a fresh process.

    ``code`` prints one "name seconds" line per compiled porepack function (as
    `COMPILE_PROBE` and `COMPILE_PROBE_3D` do); returns ``{"function", "seconds_with_callees"}``
    rows.
    """
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp)
        env.pop("NUMBA_DISABLE_JIT", None)
        out = subprocess.run([sys.executable, "-c", code], env=env, check=True,
                             capture_output=True, text=True).stdout  # fmt: skip
    return [
        {"function": name, "seconds_with_callees": float(sec)}
        for name, sec in (line.split() for line in out.splitlines() if line.strip())
    ]


def simulate_seconds(out: Path, numba_cache: Path) -> float:
    """Wall seconds of one `FIRST_RUN_ARGS` process writing to ``out`` with the given
    numba cache folder (an empty one: the first run after a fresh install)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(numba_cache))
    env.pop("NUMBA_DISABLE_JIT", None)
    cmd = [sys.executable, "-m", "porepack", *FIRST_RUN_ARGS, "--out", str(out)]
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
    return time.perf_counter() - start


#: Box side of the sphere benchmarks (mu = 1): 20 diameters of equal spheres, 11 largest
#: diameters at sigma/mu = 0.4; about 400 equal spheres a layer, so that 10^4 spheres are
#: already a bulk pack of some 25 layers, not a floor layer.
SPHERE_BOX = 40.0


def sphere_kernel_seconds(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    theta: np.ndarray,
    width: float,
    *,
    cell_width: float | None = None,
) -> tuple[float, np.ndarray, np.ndarray]:
    """Seconds, per-sphere events and the positions ``(n, 3)`` of depositing the sphere
    sequence ``x, y, r, theta`` in an empty box of side ``width``.

    Times `deposit_sphere_sequence` (the compiled kernel fed the given particles: no
    stream sampling; the input check and the output copies are a few nanoseconds a
    sphere), so the timing follows whatever grid set-up the engine uses.
    """
    from porepack import deposit_sphere_sequence

    start = time.perf_counter()
    p = deposit_sphere_sequence(x, y, r, theta, width=width, height=1e300, cell_width=cell_width)
    seconds = time.perf_counter() - start
    assert p.n == x.size and p.events is not None
    return seconds, p.events, p.centres


def sphere_stream(s: float, seed: int = 1) -> Any:
    """The benchmark's sphere stream: mu = 1, sigma = ``s``, weighted-normal (1/r^3), box
    of side `SPHERE_BOX`."""
    from porepack.domain import Box
    from porepack.psd import make_psd
    from porepack.stream import ParticleStream

    psd = make_psd("weighted-normal", 1.0, s, weight_exponent=3)
    return ParticleStream(seed=seed, psd=psd, domain=Box(SPHERE_BOX))


#: Run in a fresh process: the first sphere deposition after a fresh install.
FIRST_RUN_3D_CODE = (
    "import porepack; porepack.simulate(mu=1.0, sigma=0.2, width=20.0, height=10.0, seed=0, dim=3)"
)


#: As `COMPILE_PROBE`, for the sphere kernel.
COMPILE_PROBE_3D = """
from numba.core import event
import porepack
with event.install_recorder("numba:compile") as recorder:
    porepack.simulate(mu=1.0, sigma=0.2, width=20.0, height=10.0, seed=0, dim=3)
starts = {}
for stamp, ev in recorder.buffer:
    func = ev.data["dispatcher"].py_func
    name = func.__module__ + "." + func.__qualname__
    if ev.is_start:
        starts[name] = stamp
    elif name.startswith("porepack."):
        print(name, stamp - starts[name])
"""


def python_seconds(code: str, numba_cache: Path) -> float:
    """Wall seconds of ``python -c code`` in a fresh process with the given numba cache
    folder (an empty one: the first run after a fresh install)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(numba_cache))
    env.pop("NUMBA_DISABLE_JIT", None)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, stdout=subprocess.DEVNULL, env=env)
    return time.perf_counter() - start
