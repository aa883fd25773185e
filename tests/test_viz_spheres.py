"""Pictures of sphere packs: the section's circles exact, files written, pyvista's hint."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from sphere_packs import cubic_pack

from porepack.errors import InputError
from porepack.packing import FLOOR, NONE, Packing
from porepack.viz import spheres as vs
from porepack.viz.pack import new_figure

PNG = b"\x89PNG\r\n\x1a\n"
WINDOW = (1.0, 2.0)


def png_shape(path: Path) -> tuple[int, ...]:
    from matplotlib.image import imread

    assert path.read_bytes()[:8] == PNG
    return tuple(imread(path).shape)


def one_sphere(y: float, *, x: float = 1.0, r: float = 0.5, width: float = 4.0) -> Packing:
    return Packing(
        x=[x], y=[y], z=[r], r=[r], support=[[FLOOR, NONE, NONE]], width=width, height=1.0
    )


# ------------------------------------------------------------------------------ section


def test_a_plane_through_a_row_of_the_lattice_cuts_its_great_circles() -> None:
    pack = cubic_pack(side=4, layers=3)
    x, z, radius, index = vs.section_circles(pack, 0.5)
    assert index.tolist() == [i for i in range(pack.n) if pack.y[i] == 0.5]
    assert radius.tolist() == [0.5] * 12
    assert x.tolist() == pack.x[index].tolist() and z.tolist() == pack.z[index].tolist()


def test_an_off_centre_plane_cuts_smaller_circles() -> None:
    pack = cubic_pack(side=4, layers=2)
    _, _, radius, index = vs.section_circles(pack, 2.75)  # 0.25 beside the row y = 2.5
    assert set(pack.y[index].tolist()) == {2.5}
    assert radius == pytest.approx(np.full(8, math.sqrt(0.25 - 0.0625)), rel=1e-15)


def test_the_plane_between_two_rows_touches_and_cuts_nothing() -> None:
    _, _, radius, _ = vs.section_circles(cubic_pack(), 1.0)
    assert radius.size == 0


def test_the_section_is_periodic_across_the_seam_y_0() -> None:
    # the sphere at y = 0.2 is 0.3 from the plane y = 3.9 through the seam: a 0.4 circle
    _, _, radius, index = vs.section_circles(one_sphere(0.2), 3.9)
    assert index.tolist() == [0]
    assert radius[0] == pytest.approx(0.4, rel=1e-12)
    assert vs.section_circles(one_sphere(0.2), 2.0)[2].size == 0


def test_the_drawn_section_repeats_circles_across_x_0() -> None:
    fig = new_figure(4.0, 3.0)
    ax = fig.add_subplot()
    circles = vs.draw_section(ax, one_sphere(1.0, x=0.2), 1.0)
    assert circles.get_offsets().tolist() == [[0.2, 0.5], [4.2, 0.5]]
    assert vs.draw_section(ax, one_sphere(1.0, x=0.2), 3.0) is None


@pytest.mark.parametrize("y0", [-0.1, 4.0, math.nan])
def test_a_plane_outside_the_box_is_refused(y0: float) -> None:
    with pytest.raises(InputError, match="outside the box"):
        vs.section_circles(one_sphere(1.0), y0)


def test_a_pack_of_disks_gets_a_pointer_to_the_disk_picture() -> None:
    disks = Packing(x=[1.0], y=[1.0], r=[1.0], support=[[FLOOR, NONE]], width=8, height=2)
    with pytest.raises(InputError, match="plot_packing"):
        vs.section_circles(disks, 1.0)


# -------------------------------------------------------------------------------- files


def test_the_section_and_top_view_are_written(tmp_path: Path) -> None:
    pack = cubic_pack(side=4, layers=3)
    section = vs.plot_section(pack, tmp_path / "s.png", window=WINDOW, porosity=0.5)
    top = vs.plot_top_view(pack, tmp_path / "t.png", window=WINDOW, porosity=0.5)
    assert png_shape(section)[1] == 1500  # 10 inches at 150 dpi
    assert png_shape(top)[:2] == (1200, 1350)
    assert vs.plot_section(pack, tmp_path / "s.svg", window=WINDOW, porosity=0.5).stat().st_size
    with pytest.raises(InputError, match="unknown extension"):
        vs.plot_top_view(pack, tmp_path / "t.gif", window=WINDOW, porosity=0.5)


def test_the_title_names_the_psd_and_the_porosity() -> None:
    pack = cubic_pack()
    title = vs.pack_title(pack, window=WINDOW, porosity=1 - math.pi / 6)
    assert title == "given stream, 48 spheres, box 4 x 4, porosity 0.4764 in z [1, 2]"


def test_the_rendering_is_written(tmp_path: Path) -> None:
    pytest.importorskip("pyvista")
    out = vs.render_packing(
        cubic_pack(side=4, layers=2), tmp_path / "r.png", window=WINDOW, porosity=0.5,
        size=(400, 300),
    )  # fmt: skip
    assert png_shape(out)[:2] == (300, 400)
    assert out.stat().st_size > 10_000  # a picture, not a blank frame
    with pytest.raises(InputError, match=r"use one of \.png"):
        vs.render_packing(cubic_pack(), tmp_path / "r.svg", window=WINDOW, porosity=0.5)


def test_without_pyvista_the_rendering_says_how_to_install_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "pyvista", None)  # import pyvista now fails
    with pytest.raises(InputError) as info:
        vs.render_packing(cubic_pack(), tmp_path / "r.png", window=WINDOW, porosity=0.5)
    assert str(info.value) == (
        "pyvista is not installed; install the viz3d extra: pip install -e '.[viz3d]'"
    )
    assert not (tmp_path / "r.png").exists()


def test_all_pictures_but_the_rendering(tmp_path: Path) -> None:
    names = vs.plot_sphere_pictures(
        cubic_pack(), tmp_path, window=WINDOW, porosity=0.5, render=False
    )
    assert names == ["packing-section.png", "packing-top.png", "packing-profile.png"]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)


def test_the_disk_picture_points_a_pack_of_spheres_to_this_module(tmp_path: Path) -> None:
    from porepack.viz.pack import plot_packing

    with pytest.raises(InputError, match=r"porepack\.viz\.spheres"):
        plot_packing(cubic_pack(), tmp_path / "p.png", window=WINDOW, porosity=0.5)
    assert not (tmp_path / "p.png").exists()


def test_a_large_pack_is_rendered_without_its_hidden_interior() -> None:
    # 20 x 20 x 20 unit spheres: kept are the 3 top layers (tops within 2 diameters of the
    # column top 20) and the 3 columns beside the faces x = L and y = L: 8000 - 17^3
    pack = cubic_pack(side=20, layers=20, r=0.5)
    shown = vs.visible_spheres(pack)
    assert shown.sum() == 8000 - 17**3
    hidden = ~shown
    assert pack.z is not None
    assert (pack.z[hidden] + 0.5 < 18).all() and (pack.x[hidden] + 0.5 < 18).all()
    small = cubic_pack(side=4, layers=3)
    assert vs.visible_spheres(small).all()  # up to RENDER_ALL spheres: all drawn
