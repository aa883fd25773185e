"""Make the film and the still of docs/guide/films.md (rerun after changing the films).

Run from the repository root::

    python docs/snippets/film_assets.py

It runs ``porepack simulate`` and ``porepack animate`` in a scratch folder, copies the GIF
to docs/assets/film-deposition.gif and saves one frame of it, a grain in flight over a
half-built pack with its closed pores shaded, as docs/assets/film-still.png.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
ASSETS = ROOT / "docs" / "assets"
SIMULATE = "porepack simulate --mu 1 --sigma 0.25 --width 24 --height 24 --seed 3 --no-plot"
ANIMATE = "porepack animate {pack} --out {film} --speed 40 --fps 15 --size 400"
STILL = 0.6  # the still is the frame at this fraction of the deposition


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        pack, film = Path(tmp) / "pack", Path(tmp) / "film.gif"
        subprocess.run([*SIMULATE.split(), "--out", str(pack)], check=True)
        subprocess.run(ANIMATE.format(pack=pack, film=film).split(), check=True)
        shutil.copyfile(film, ASSETS / "film-deposition.gif")
        with Image.open(film) as gif:
            gif.seek(int(STILL * (gif.n_frames - 1)))
            gif.convert("RGB").save(ASSETS / "film-still.png", optimize=True)


if __name__ == "__main__":
    main()
