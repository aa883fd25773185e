"""``porepack animate``: a film of the deposition of a simulated pack (docs/films.md).

On a ``simulate`` folder the grains travel their recorded paths (``paths.npz``, or a
replay of the stream, checked against the pack: `folder_paths`); on a ``validate`` folder
the native and
the engine's pack of one seed grow side by side, frame-locked by grain index. MP4 or GIF
by the extension of ``--out``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

import porepack.cli.common as common
from porepack.errors import InputError

if TYPE_CHECKING:
    from porepack.packing import Packing
    from porepack.paths import Paths

__all__ = ["add_animate", "cmd_animate", "folder_paths"]


def add_animate(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Declare ``porepack animate``."""
    from porepack.viz.film import DEFAULT_SPEED

    p = subparsers.add_parser(
        "animate",
        help="render a film of the deposition (MP4 or GIF)",
        description=(
            "Render the deposition of the pack in DIR as a film: grains travel their exact "
            "paths (a fall, then arcs about their pivots) one after the other, in "
            "deposition order, at --speed grains per second of film; in 2D the pores of "
            "the bulk window are shaded as they close. DIR is a 'porepack simulate' folder "
            "(its paths.npz, written by simulate --record-paths, or else a replay of its "
            "stream, checked to give the same pack) or a 'porepack validate' folder (the "
            "native and the engine's pack of --seed side by side, grain by grain, parted "
            "grains outlined). --out FILE.mp4 (imageio-ffmpeg) or FILE.gif (Pillow)."
        ),
    )
    p.add_argument("folder", type=Path, metavar="DIR", help="a simulate or validate folder")
    p.add_argument(
        "--out", type=Path, required=True, metavar="FILE", help="the film: .mp4 or .gif"
    )
    p.add_argument(
        "--speed",
        type=common.positive_float,
        default=DEFAULT_SPEED,
        metavar="G",
        help=f"grains per second of film (default {DEFAULT_SPEED:g}: 10^4 grains in 50 s)",
    )
    p.add_argument(
        "--fps", type=common.positive_float, default=25.0, help="frames per second (default 25)"
    )
    p.add_argument(
        "--hold",
        type=common.nonnegative_float,
        default=1.0,
        metavar="S",
        help="seconds of the final pack at the end (default 1)",
    )
    p.add_argument(
        "--size",
        type=common.positive_int,
        default=640,
        metavar="PX",
        help="frame width in pixels (default 640; the height follows the pack)",
    )
    p.add_argument(
        "--seed",
        type=common.nonnegative_int,
        default=None,
        help="validate folders: the seed to show (default: the first one)",
    )
    p.add_argument(
        "--no-pores", action="store_true", help="disks: do not shade the pores as they close"
    )
    p.add_argument(
        "--turntable",
        action="store_true",
        help="spheres: end with a full turn of the camera around the final pack",
    )
    p.add_argument("--force", action="store_true", help="replace --out if it exists")
    common.add_common_options(p)
    p.set_defaults(func=cmd_animate)


def _check_out(args: argparse.Namespace) -> None:
    from porepack.io.film import check_film_path

    check_film_path(args.out)
    if args.out.is_dir():
        raise InputError(f"--out {args.out} is a folder; give a file name ending in .mp4 or .gif")
    if args.out.exists() and not args.force:
        raise InputError(f"{args.out} exists; pass --force to replace it, or choose another --out")
    if not args.out.parent.is_dir():
        raise InputError(
            f"the folder of --out, {args.out.parent}, does not exist; create it first"
        )
    if args.size < 16:
        raise InputError(f"--size {args.size} is too small for a film; give 16 pixels or more")


def _kind(folder: Path) -> str:
    """``"simulate"`` or ``"validate"``: what wrote ``folder``."""
    if not folder.exists():
        raise InputError(f"{folder} does not exist; give a folder written by simulate or validate")
    if not folder.is_dir():
        raise InputError(
            f"{folder} is not a folder; give a folder written by simulate or validate"
        )
    if (folder / "comparison.json").is_file():
        return "validate"
    if (folder / "packing.json").is_file():
        return "simulate"
    raise InputError(
        f"{folder} holds neither packing.json (simulate) nor comparison.json (validate); "
        "give an output folder of porepack simulate or validate"
    )


def _validate_packs(args: argparse.Namespace) -> tuple[Any, Any, int, str]:
    """The native and the engine pack of the seed to show in a validate folder."""
    from porepack.io.jsonfiles import read_json
    from porepack.io.packfiles import read_packing

    record = read_json(args.folder / "comparison.json", what="comparison record")
    seeds = [int(s) for s in record.get("seeds") or []]
    engine = str(record.get("engine", "pymunk"))
    seed = seeds[0] if args.seed is None and seeds else args.seed
    if seed is None or seed not in seeds:
        raise InputError(
            f"--seed {args.seed} is not a seed of {args.folder} (seeds: "
            f"{', '.join(map(str, seeds)) or 'none'}); choose one of them"
        )
    where = args.folder / f"seed-{seed}"
    return read_packing(where / "native"), read_packing(where / engine), seed, engine


def _replay(folder: Path, packing: Packing, progress: Callable[[int], None] | None) -> Paths:
    """Deposit the stream of ``folder``'s pack again with recording on; refuse unless it
    gives the stored pack bit for bit."""
    from porepack.engines.native import deposition as native
    from porepack.io.pathfiles import stream_source
    from porepack.stream import ParticleStream

    source = stream_source(folder, packing)
    n = max(1, packing.n)
    if source is None:
        assert packing.psd is not None and packing.seed is not None
        stream = ParticleStream(seed=packing.seed, psd=packing.psd, domain=packing.domain)
        replayed, paths = native.trace_stream(
            stream, height=packing.height, max_grains=n, progress=progress
        )
    else:
        grains = common.GRAINS[packing.dim]
        sequence = grains.read_stream(source)
        replayed, paths = grains.trace_sequence(
            *sequence, width=packing.width, height=packing.height, max_grains=n,
            **grains.sequence_options(packing),
        )  # fmt: skip
    same = np.array_equal(replayed.centres, packing.centres) and np.array_equal(
        replayed.r, packing.r
    )
    if not same:
        raise InputError(
            f"replaying the stream of {folder} does not give its pack (another porepack "
            "version or edited files); rerun simulate with --record-paths"
        )
    return paths


def folder_paths(
    folder: Path,
    packing: Packing,
    *,
    progress: Callable[[int], None] | None = None,
) -> tuple[Paths, bool]:
    """The paths of the pack of an output folder, and whether they were replayed.

    ``paths.npz`` when the folder has it (checked against the pack,
    `porepack.io.pathfiles.stored_paths`), else a replay of the stream with recording on
    that must give the stored pack bit for bit.
    """
    from porepack.io.pathfiles import stored_paths

    paths = stored_paths(folder, packing)
    if paths is not None:
        return paths, False
    return _replay(Path(folder), packing, progress), True


def _settings(args: argparse.Namespace, pores: bool) -> Any:
    from porepack.viz.film import FilmSettings

    return FilmSettings(
        speed=args.speed, fps=args.fps, hold=args.hold, width_px=args.size, pores=pores
    )


def cmd_animate(args: argparse.Namespace) -> int:
    """Run ``porepack animate``."""
    from porepack.io.film import write_film

    _check_out(args)
    kind = _kind(args.folder)
    start = time.perf_counter()
    details: dict[str, Any] = {"folder": str(args.folder), "kind": kind}
    if kind == "validate":
        if args.turntable:
            raise InputError("--turntable applies to packs of spheres; drop it for validate")
        from porepack.viz.film_crosscheck import parted, side_by_side_film

        native, other, seed, engine = _validate_packs(args)
        size, count, frames = side_by_side_film(native, other, _settings(args, False))
        n_grains = max(native.n, other.n)
        details.update(seed=seed, engine=engine, parted=int(parted(native, other).sum()))
        what = f"seed {seed}: native | {engine}, {details['parted']} grains parted"
    else:
        if args.seed is not None:
            raise InputError("--seed applies to validate folders; drop it for a simulate folder")
        from porepack.io.packfiles import read_packing

        packing = read_packing(args.folder, check=True)
        grains = common.GRAINS[packing.dim]
        for name, refusal in grains.film_refuses:
            if getattr(args, name):
                raise InputError(refusal)
        with common.progress_bar(args, desc="replay", unit=" grains", total=packing.n) as bar:

            def progress(n: int) -> None:
                bar.update(n - bar.n)

            paths, replayed = folder_paths(args.folder, packing, progress=progress)
        settings = _settings(args, not args.no_pores)
        size, count, frames = grains.film(packing, paths, settings, args)
        n_grains = packing.n
        details.update(paths="replayed" if replayed else "paths.npz", dim=packing.dim)
        what = f"{packing.n} {packing.domain.grains}, paths {details['paths']}"
    bar = common.progress_bar(args, frames, desc="render", unit=" frames", total=count)
    with bar:
        write_film(args.out, bar, fps=args.fps, size=size)
    seconds = time.perf_counter() - start
    details.update(
        out=str(args.out), frames=count, width=size[0], height=size[1], fps=args.fps,
        speed=args.speed, grains=n_grains, duration=count / args.fps, seconds=seconds,
    )  # fmt: skip
    text = (
        f"film {count} frames {size[0]}x{size[1]} at {args.fps:g} fps ({count / args.fps:.1f} s), "
        f"{what}, {args.speed:g} grains/s, time {seconds:.1f} s  -> {args.out}"
    )
    common.emit(args, text, details)
    return common.EXIT_OK
