"""The cost of recording paths, and the speed of rendering films (docs/benchmarks.md).

Kernels: the disk kernel (10^5 disks, mu = 30, sigma = 6, a periodic strip 20000 wide)
and the sphere kernel (2 x 10^4 spheres, mu = 1, sigma = 0.2, a box of side 40), each
timed three ways on the same particles, interleaved, best of ``--repeat``:

- ``baseline``: the kernel module of ``--baseline`` (a git revision, default the commit
  before path recording), loaded from ``git show``;
- ``off``: today's kernel with recording off (a record buffer of zero rows);
- ``on``: today's kernel recording every segment (into a buffer large enough).

Kernel times are CPU times of this process (``time.process_time``; the kernels run on
one thread), which other jobs on the machine disturb far less than wall-clock times;
compilation is excluded (a warm-up call compiles each kernel first). Then the whole
deposition with and without recording (`deposit_stream` against `trace_stream`, which
also builds the `Paths`), and the rendering: the frames of the default film of a
10^4-disk pack (200 grains/s, 25 fps, 640 px wide) without and with MP4 encoding.

Run::

    python benchmarks/bench_paths.py                  # the tables in docs/benchmarks.md
    python benchmarks/bench_paths.py --repeat 3 --json out.json
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType

import numpy as np

if __package__ in (None, ""):  # run by path: the repository root holds `benchmarks`
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import porepack
from benchmarks.harness import machine
from porepack.domain import Box, Strip
from porepack.engines.native import disk_kernel as kernel
from porepack.engines.native import sphere_kernel
from porepack.engines.native.codes import STATUS_GRID
from porepack.engines.native.deposition import deposit_stream, trace_stream
from porepack.engines.native.dimensions import DiskState, SphereGrids, SphereState
from porepack.psd import make_psd
from porepack.stream import ParticleStream

ROOT = Path(__file__).resolve().parents[1]
#: The last commit before the kernels recorded paths.
BASELINE = "a069849"


def load_revision(rev: str, path: str, name: str, folder: Path) -> ModuleType:
    """The module at ``path`` as of git revision ``rev``, imported under ``name``."""
    source = subprocess.run(
        ["git", "-C", str(ROOT), "show", f"{rev}:{path}"], capture_output=True, text=True,
        check=True,
    ).stdout  # fmt: skip
    target = folder / f"{name}.py"
    target.write_text(source)
    spec = importlib.util.spec_from_file_location(name, target)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def disk_seconds(
    module: ModuleType, x: np.ndarray, r: np.ndarray, t: np.ndarray, width: float,
    rmax: float, mode: str,
) -> float:  # fmt: skip
    """Seconds of one kernel pass over ``x, r, t`` on an empty periodic strip."""
    n = x.size
    ncols = int(width // (2.0 * rmax))
    state = DiskState.empty(n, ncols, 64)
    rec = kernel.no_path_rows() if mode != "on" else np.empty((8 * n, kernel.PATH_COLUMNS))
    start = time.process_time()
    count = taken = 0
    while taken < n:
        common = (
            x[taken:], r[taken:], t[taken:], state.X, state.Y, state.R, state.support,
            state.events, state.link, state.head, state.coltop, count, width, True,
            width / ncols, rmax, np.inf, n + 1,
        )  # fmt: skip
        if mode == "baseline":
            count, status, consumed, rows = module.deposit_chunk(*common)
        else:
            count, status, consumed, rows, _ = module.deposit_chunk(*common, rec, 0)
        taken += consumed
        if status == STATUS_GRID:
            state.grow_rows(rows)
    seconds = time.process_time() - start
    assert count == n
    return seconds


def sphere_seconds(
    module: ModuleType, xs: np.ndarray, ys: np.ndarray, rs: np.ndarray, ths: np.ndarray,
    width: float, rmax: float, mode: str,
) -> float:  # fmt: skip
    """Seconds of one sphere kernel pass on an empty box (the size classes of
    `porepack.engines.native.dimensions`; the baseline's two grids for the baseline)."""
    n = xs.size
    grids = SphereGrids.empty(width, float(rs.min()), rmax, 64)
    state = SphereState.empty(n, grids)
    # the baseline kernel's two grids: radii up to rmax / 2 in cells >= rmax, the others
    old = [
        (np.full((64, nc, nc), -1, dtype=np.int32), np.full((nc, nc), -1, dtype=np.int64))
        for nc in (max(1, int(width // rmax)), max(1, int(width // (2.0 * rmax))))
    ]
    tops = (0.5 * rmax, rmax)
    old_sizes = [(width / o[1].shape[0], top) for o, top in zip(old, tops, strict=True)]
    rec = sphere_kernel.no_path_rows() if mode != "on" else np.empty((12 * n, 22))
    start = time.process_time()
    count = taken = 0
    while taken < n:
        if mode == "baseline":
            (h0, c0), (h1, c1) = old
            count, status, consumed, need = module.deposit_spheres_chunk(
                xs[taken:], ys[taken:], rs[taken:], ths[taken:], state.pos, state.support,
                state.events, state.link, h0, c0, h1, c1, count, width, *old_sizes[0],
                *old_sizes[1], np.inf, n + 1,
            )  # fmt: skip
        else:
            g = state.grids
            count, status, consumed, need, _ = module.deposit_spheres_chunk(
                xs[taken:], ys[taken:], rs[taken:], ths[taken:], state.pos, state.support,
                state.events, state.link, g.head, g.coltop, g.layout, g.sizes, count, width,
                np.inf, n + 1, rec, 0,
            )  # fmt: skip
        taken += consumed
        if status == STATUS_GRID:
            if mode == "baseline":
                j = 1 if rs[taken] > 0.5 * rmax else 0
                h, c = old[j]
                grown = np.full((max(2 * h.shape[0], need), *h.shape[1:]), -1, dtype=np.int32)
                grown[: h.shape[0]] = h
                old[j] = (grown, c)
            else:
                state.grids.grow(state.grids.class_of(float(rs[taken])), need)
    seconds = time.process_time() - start
    assert count == n
    return seconds


def best_of(repeat: int, runs: dict[str, callable]) -> dict[str, float]:  # type: ignore[valid-type]
    """Best time of each run, the runs interleaved so that load changes hit all alike."""
    best = {name: float("inf") for name in runs}
    for _ in range(repeat):
        for name, run in runs.items():
            best[name] = min(best[name], run())
    return best


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter
    )
    ap.add_argument("--disks", type=int, default=100_000)
    ap.add_argument("--spheres", type=int, default=20_000)
    ap.add_argument("--film-disks", type=int, default=10_000)
    ap.add_argument("--repeat", type=int, default=7, help="best of this many runs")
    ap.add_argument("--baseline", default=BASELINE, help="git revision of the baseline kernels")
    ap.add_argument("--json", help="also write the results to this JSON file")
    args = ap.parse_args()

    results: dict[str, object] = {"machine": machine(), "baseline": args.baseline}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        base_disk = load_revision(
            args.baseline, "porepack/engines/native/kernel.py", "baseline_kernel", folder
        )
        base_sphere = load_revision(
            args.baseline, "porepack/engines/native/sphere_kernel.py", "baseline_sphere_kernel",
            folder,
        )  # fmt: skip

        psd = make_psd("weighted-normal", 30.0, 6.0)
        width = 20_000.0
        x, r, t = ParticleStream(seed=1, psd=psd, domain=width).take(0, args.disks)
        modules = {"baseline": base_disk, "off": kernel, "on": kernel}
        for mode, module in modules.items():  # compile or load every kernel first
            disk_seconds(module, x[:500], r[:500], t[:500], width, psd.rmax, mode)
        disks = best_of(
            args.repeat,
            {mode: (lambda m=mode, mod=module: disk_seconds(mod, x, r, t, width, psd.rmax, m))
             for mode, module in modules.items()},
        )  # fmt: skip

        psd3 = make_psd("weighted-normal", 1.0, 0.2, weight_exponent=3)
        side = 40.0
        xs, ys, rs, ths = ParticleStream(seed=1, psd=psd3, domain=Box(side)).take(0, args.spheres)
        smods = {"baseline": base_sphere, "off": sphere_kernel, "on": sphere_kernel}
        for mode, module in smods.items():
            sphere_seconds(module, xs[:300], ys[:300], rs[:300], ths[:300], side, psd3.rmax, mode)
        sph = best_of(
            args.repeat,
            {mode: (lambda m=mode, mod=module: sphere_seconds(mod, xs, ys, rs, ths, side,
                                                             psd3.rmax, m))
             for mode, module in smods.items()},
        )  # fmt: skip

    stream = ParticleStream(seed=1, psd=psd, domain=Strip(4000.0))
    deposit_stream(stream, height=20000.0)
    trace_stream(stream, height=20000.0)
    whole = best_of(
        max(1, args.repeat // 2),
        {"deposit_stream": lambda: _timed(lambda: deposit_stream(stream, height=20000.0)),
         "trace_stream": lambda: _timed(lambda: trace_stream(stream, height=20000.0))},
    )  # fmt: skip
    pack, paths = trace_stream(stream, height=20000.0)
    film = film_seconds(args.film_disks)

    results.update(disks=disks, spheres=sph, whole=whole, whole_grains=pack.n, film=film)
    print(
        f"machine: {os.cpu_count()} cores, {machine()['cpu']}; python "
        f"{platform.python_version()}, numpy {np.__version__}, porepack {porepack.__version__}"
    )
    print(
        f"kernels: CPU seconds, best of {args.repeat}, interleaved; baseline = the kernels "
        f"of {args.baseline}\n"
    )
    print("| kernel | grains | baseline s | off s | on s | off vs baseline | on vs off |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, n, row in (("disks", args.disks, disks), ("spheres", args.spheres, sph)):
        print(
            f"| {name} | {n:,} | {row['baseline']:.3f} | {row['off']:.3f} | {row['on']:.3f} | "
            f"{100 * (row['off'] / row['baseline'] - 1):+.1f}% | "
            f"{100 * (row['on'] / row['off'] - 1):+.1f}% |"
        )
    print()
    print(
        f"whole deposition, {pack.n:,} disks (mu 30, sigma 6, 4000 x 20000): deposit_stream "
        f"{whole['deposit_stream']:.3f} s, trace_stream {whole['trace_stream']:.3f} s "
        f"({100 * (whole['trace_stream'] / whole['deposit_stream'] - 1):+.0f}%), "
        f"{paths.kind.size:,} segments"
    )
    print(
        f"film of {film['grains']:,} disks, {film['frames']} frames {film['size'][0]}x"
        f"{film['size'][1]}: render {film['render']:.1f} s ({film['frames'] / film['render']:.0f} "
        f"frames/s), render + MP4 {film['mp4']:.1f} s ({film['mp4_bytes'] / 2**20:.1f} MiB)"
    )
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2, default=str))


def _timed(run: callable) -> float:  # type: ignore[valid-type]
    start = time.perf_counter()
    run()
    return time.perf_counter() - start


def film_seconds(n: int) -> dict[str, object]:
    """Render the default film of a pack of ``n`` disks, then also encode it as MP4."""
    from porepack.io.film import write_film
    from porepack.measure import default_window
    from porepack.viz.film import FilmSettings, disk_film

    psd = make_psd("weighted-normal", 30.0, 6.0)
    width = 6000.0  # a pack about as tall as wide
    stream = ParticleStream(seed=1, psd=psd, domain=Strip(width))
    pack, paths = trace_stream(stream, height=1e9, max_grains=n)
    window = default_window(pack)
    settings = FilmSettings()
    start = time.perf_counter()
    size, count, frames = disk_film(pack, paths, settings, window=window)
    for _ in frames:
        pass
    render = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "film.mp4"
        start = time.perf_counter()
        size, count, frames = disk_film(pack, paths, settings, window=window)
        write_film(out, frames, fps=settings.fps, size=size)
        mp4 = time.perf_counter() - start
        nbytes = out.stat().st_size
    return {"grains": pack.n, "frames": count, "size": size, "render": render, "mp4": mp4,
            "mp4_bytes": nbytes}  # fmt: skip


if __name__ == "__main__":
    main()
