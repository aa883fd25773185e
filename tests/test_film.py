"""Films of a deposition (docs/films.md, section 8): frame counts and sizes, the frames
themselves, the MP4 and GIF files, the replay of a folder without paths, the validate
side-by-side and the spheres."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from porepack.cli import app as cli
from porepack.cli.animate import folder_paths
from porepack.domain import Strip
from porepack.engines.native.deposition import trace_sequence, trace_stream
from porepack.errors import InputError
from porepack.io.film import check_film_path, write_film
from porepack.io.packfiles import read_packing
from porepack.io.pathfiles import PATHS_NAME, read_paths, write_paths
from porepack.psd import make_psd
from porepack.stream import ParticleStream
from porepack.viz.film import FilmSettings, disk_film, film_frame_count
from porepack.viz.film_crosscheck import parted, side_by_side_film

SIM = ["simulate", "--mu", "1", "--sigma", "0.2", "--width", "14", "--height", "12", "--seed"]


def simulate_folder(tmp: Path, name: str = "pack", *extra: str) -> Path:
    folder = tmp / name
    assert cli.main([*SIM, "1", "--no-plot", "-q", "--out", str(folder), *extra]) == 0
    return folder


@pytest.mark.parametrize(
    ("n", "speed", "fps", "hold", "frames"),
    [
        (30, 10, 5, 1, 15 + 5),
        (30, 10, 5, 0, 15),
        (7, 200, 25, 1, 1 + 25),
        (400, 200, 25, 0.5, 50 + 12),
    ],
)
def test_the_frame_count_follows_speed_fps_and_hold(n, speed, fps, hold, frames):
    settings = FilmSettings(speed=speed, fps=fps, hold=hold)
    assert (
        film_frame_count(n, settings) == frames == math.ceil(n * fps / speed) + round(hold * fps)
    )


def test_ten_thousand_grains_make_a_film_under_a_minute_by_default():
    assert film_frame_count(10_000, FilmSettings()) / FilmSettings().fps < 60.0


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [("speed", -1.0, "speed must be a positive"), ("fps", 0.0, "fps must be a positive"),
     ("hold", -1.0, "hold must be 0 or more"), ("width_px", 4, "at least 16 pixels")],
)  # fmt: skip
def test_bad_film_settings_are_input_errors(field, value, message):
    with pytest.raises(InputError, match=message):
        FilmSettings(**{field: value})


def test_a_short_film_has_its_frames_grains_in_flight_then_at_rest():
    """Three disks: 0 and 1 on the floor, 2 lands on 0 and rolls to rest on 0 and 1; at 1
    grain per second and 4 fps, frame k shows grain floor((k + 1) / 4) in flight."""
    x = np.array([10.0, 12.0, 10.6])
    pack, paths = trace_sequence(x, np.ones(3), width=40.0, height=9.0)
    settings = FilmSettings(speed=1.0, fps=4.0, hold=0.5, width_px=200, pores=False)
    size, count, frames = disk_film(pack, paths, settings)
    got = list(frames)
    assert count == len(got) == 12 + 2
    assert size == (200, got[0].shape[0]) and size[1] % 2 == 0
    assert all(f.shape == (size[1], size[0], 3) and f.dtype == np.uint8 for f in got)
    h = 40.0 / 200
    top = size[1] * h

    def colour(frame, px, py):
        return frame[int((top - py) / h), int(px / h)].astype(int)

    moving = np.array([235, 90, 40])
    # frame 1 (t = 0.5 s): grain 0 halfway down its fall from y = 0 + d_max = 2
    assert np.abs(colour(got[1], 10.0, 1.5) - moving).max() < 8
    # frame 4 (t = 1.25 s): grain 0 at rest where it fell, grain 1 a quarter down its path
    assert np.abs(colour(got[4], 10.0, 1.0) - moving).max() > 50
    start, end = paths.first(1), paths.last(1)
    quarter = paths.position(1, 0.25 * paths.length(1))
    assert np.abs(colour(got[4], *quarter) - moving).max() < 8
    assert start[1] > end[1]
    # the last frames: every grain at rest, nothing in flight, identical
    assert np.array_equal(got[-1], got[-2])
    for i in range(3):
        assert (colour(got[-1], pack.x[i], pack.y[i]) < 250).any()
    assert not (np.abs(got[-1].astype(int) - moving).max(axis=2) < 8).any()


def test_pores_are_shaded_only_once_closed():
    stream = ParticleStream(seed=2, psd=make_psd("weighted-normal", 1.0, 0.2), domain=Strip(14.0))
    pack, paths = trace_stream(stream, height=12.0)
    window = (5.6, 8.0)
    settings = FilmSettings(speed=pack.n / 2.0, fps=4.0, hold=0.0, width_px=280)
    got = list(disk_film(pack, paths, settings, window=window)[2])
    pore = 0.45 * 255 + 0.55 * np.array([66, 135, 245])  # the shade over the white void

    def shaded(f: np.ndarray) -> np.ndarray:
        return np.abs(f.astype(float) - pore).max(axis=2) < 2.0

    counts = [int(shaded(f).sum()) for f in got]
    assert counts[0] == 0  # the first frame: nothing in the window yet
    assert counts[-1] > 0
    assert counts == sorted(counts)  # shading only grows
    # every shaded pixel is a closed pore of the window in the final pack
    rows = np.flatnonzero(shaded(got[-1]).any(axis=1))
    h = 14.0 / 280
    top = got[-1].shape[0] * h
    assert top - (rows.max() + 1) * h >= window[0] - h and top - rows.min() * h <= window[1] + h
    plain = FilmSettings(speed=pack.n / 2.0, fps=4.0, hold=0.0, width_px=280, pores=False)
    assert not any(shaded(f).any() for f in disk_film(pack, paths, plain, window=window)[2])


def test_the_gif_and_the_mp4_hold_the_frames(tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    image = pytest.importorskip("PIL.Image")
    rng = np.random.default_rng(0)
    frames = [rng.integers(0, 255, (48, 64, 3), dtype=np.uint8) for _ in range(7)]
    write_film(tmp_path / "a.mp4", iter(frames), fps=10.0, size=(64, 48))
    assert imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "a.mp4"))[0] == 7
    reader = imageio_ffmpeg.read_frames(str(tmp_path / "a.mp4"))
    assert next(reader)["size"] == (64, 48)
    reader.close()
    write_film(tmp_path / "a.gif", iter(frames), fps=10.0, size=(64, 48))
    with image.open(tmp_path / "a.gif") as gif:
        assert gif.size == (64, 48) and gif.n_frames == 7
        assert gif.info["duration"] == 100
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif", "a.mp4"]
    with pytest.raises(InputError, match=r"unknown film format '\.webm'"):
        check_film_path(tmp_path / "a.webm")


def test_a_failed_rendering_leaves_no_file(tmp_path):
    def broken():
        yield np.zeros((16, 16, 3), dtype=np.uint8)
        raise RuntimeError("the renderer broke")

    for name in ("b.gif", "b.mp4"):
        with pytest.raises(RuntimeError, match="broke"):
            write_film(tmp_path / name, broken(), fps=5.0, size=(16, 16))
    assert list(tmp_path.iterdir()) == []


def test_simulate_then_animate_replays_the_stream_once(tmp_path, capsys):
    """A new user: simulate, then animate; the folder has no paths, so the stream is
    replayed (and checked) and nothing is written into the folder."""
    image = pytest.importorskip("PIL.Image")
    folder = simulate_folder(tmp_path)
    before = sorted(p.name for p in folder.iterdir())
    out = tmp_path / "film.gif"
    assert cli.main(["animate", str(folder), "--out", str(out), "--speed", "80", "--fps", "10",
                     "--size", "120", "--json"]) == 0  # fmt: skip
    info = json.loads(capsys.readouterr().out)
    pack = read_packing(folder)
    assert info["paths"] == "replayed" and info["grains"] == pack.n
    assert info["frames"] == math.ceil(pack.n * 10 / 80) + 10
    with image.open(out) as gif:
        assert gif.size == (info["width"], info["height"]) == (120, info["height"])
        # Pillow merges identical frames (the hold) into one longer frame: same film time
        total = 0
        for k in range(gif.n_frames):
            gif.seek(k)
            total += gif.info["duration"]
        assert total == pytest.approx(1000.0 * info["frames"] / 10, abs=1.0)
    assert sorted(p.name for p in folder.iterdir()) == before


def test_record_paths_writes_the_paths_animate_uses(tmp_path, capsys):
    pytest.importorskip("imageio_ffmpeg")
    folder = simulate_folder(tmp_path, "rec", "--record-paths")
    plain = simulate_folder(tmp_path, "plain")
    assert (folder / PATHS_NAME).is_file() and not (plain / PATHS_NAME).exists()
    assert (folder / "packing.csv").read_bytes() == (plain / "packing.csv").read_bytes()
    pack = read_packing(folder)
    stored = read_paths(folder / PATHS_NAME)
    replayed, was_replayed = folder_paths(plain, pack)
    assert was_replayed and np.array_equal(stored.end, replayed.end)
    assert np.array_equal(stored.t1, replayed.t1)
    out = tmp_path / "film.mp4"
    assert cli.main(["animate", str(folder), "--out", str(out), "--speed", "200", "--fps", "8",
                     "--hold", "0", "--size", "96", "--json"]) == 0  # fmt: skip
    info = json.loads(capsys.readouterr().out)
    assert info["paths"] == "paths.npz"
    import imageio_ffmpeg

    assert imageio_ffmpeg.count_frames_and_secs(str(out))[0] == info["frames"]
    assert info["frames"] == math.ceil(pack.n * 8 / 200)


def test_paths_of_another_pack_are_refused(tmp_path):
    folder = simulate_folder(tmp_path)
    pack = read_packing(folder)
    _, short = trace_sequence(np.array([3.0]), np.ones(1), width=14.0, height=9.0)
    write_paths(folder / PATHS_NAME, short)
    with pytest.raises(InputError, match="does not end at the grains of the pack"):
        folder_paths(folder, pack)


def fake_validate(tmp: Path) -> Path:
    """A validate folder of one seed whose 'pymunk' pack is another seed's native pack."""
    folder = tmp / "val"
    (folder / "seed-4").mkdir(parents=True)
    simulate_folder(tmp, "a")
    shutil.copytree(tmp / "a", folder / "seed-4" / "native")
    assert cli.main([*SIM, "1", "--no-plot", "-q", "--max-disks", "40", "--window", "1,3", "--out",
                     str(folder / "seed-4" / "pymunk")]) == 0  # fmt: skip
    (folder / "comparison.json").write_text(json.dumps({"engine": "pymunk", "seeds": [4]}))
    return folder


def test_a_validate_folder_gives_a_side_by_side_film(tmp_path, capsys):
    pytest.importorskip("PIL")
    folder = fake_validate(tmp_path)
    out = tmp_path / "side.gif"
    assert cli.main(["animate", str(folder), "--out", str(out), "--speed", "100", "--fps",
                     "5", "--size", "200", "--json"]) == 0  # fmt: skip
    info = json.loads(capsys.readouterr().out)
    native = read_packing(folder / "seed-4" / "native")
    assert info["seed"] == 4 and info["engine"] == "pymunk"
    assert info["parted"] == native.n - 40  # the same first 40 disks, the rest only native
    assert info["frames"] == math.ceil(native.n * 5 / 100) + 5
    assert cli.main(["animate", str(folder), "--out", str(tmp_path / "x.gif"), "--seed", "9"]) == 2
    assert "--seed 9 is not a seed" in capsys.readouterr().err


def test_side_by_side_frames_are_locked_by_grain_index(tmp_path):
    folder = fake_validate(tmp_path)
    a = read_packing(folder / "seed-4" / "native")
    b = read_packing(folder / "seed-4" / "pymunk")
    assert parted(a, b).tolist() == [False] * 40 + [True] * (a.n - 40)
    settings = FilmSettings(speed=10.0, fps=1.0, hold=0.0, width_px=208)
    (w, _), count, frames = side_by_side_film(a, b, settings)
    got = list(frames)
    assert count == len(got) == math.ceil(a.n / 10) and w == 208
    left, right = got[2][:, : (w - 8) // 2], got[2][:, (w + 8) // 2 :]
    assert np.array_equal(left, right)  # 30 grains each, the same 30
    assert not np.array_equal(got[-1][:, : (w - 8) // 2], got[-1][:, (w + 8) // 2 :])


def test_a_film_of_spheres_grows_then_turns(tmp_path, capsys):
    pytest.importorskip("pyvista")
    pytest.importorskip("imageio_ffmpeg")
    folder = tmp_path / "spheres"
    args = ["simulate", "--dim", "3", "--mu", "1", "--sigma", "0.2", "--width", "12",
            "--height", "2", "--window", "0.5,1.5", "--seed", "1", "--no-plot", "-q"]  # fmt: skip
    assert cli.main([*args, "--out", str(folder), "--record-paths"]) == 0
    out = tmp_path / "spheres.mp4"
    film = ["--speed", "100", "--fps", "5", "--hold", "0", "--size", "160", "--turntable"]
    assert cli.main(["animate", str(folder), "--out", str(out), *film, "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    n = read_packing(folder).n
    assert info["frames"] == math.ceil(n * 5 / 100) + 20 and (info["width"], info["height"]) == (
        160,
        120,
    )
    import imageio_ffmpeg

    assert imageio_ffmpeg.count_frames_and_secs(str(out))[0] == info["frames"]
    assert cli.main(["animate", str(folder), "--out", str(tmp_path / "x.gif"), "--no-pores"]) == 2
    assert "--no-pores applies to packs of disks" in capsys.readouterr().err
