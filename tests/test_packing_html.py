"""A pack in a notebook (docs/films.md, section 7): a small SVG and its summary
(`porepack.viz.notebook`)."""

from __future__ import annotations

import re

import numpy as np

import porepack
from porepack.packing import NONE, Packing
from porepack.viz.notebook import HTML_GRAINS, pack_html, show


def test_a_pack_of_disks_shows_its_picture_and_summary():
    p = porepack.simulate(mu=1.0, sigma=0.2, width=14.0, height=12.0, seed=1)
    text = show(p)._repr_html_()
    assert text.count("<circle ") == p.n
    window = porepack.default_window(p)
    phi = porepack.porosity(p, window)
    assert f"{phi:.5f} (bulk window [{window[0]:.4g}, {window[1]:.4g}])" in text
    assert f"<td style='text-align:left'>{p.n:,}</td>" in text
    assert "strip 14 wide, periodic" in text and "WeightedNormalPSD(mu=1.0" in text
    # the circles sit where the disks are, the picture's y pointing down from the top
    cx, cy, r = (
        float(v) for v in re.search(r'cx="([^"]+)" cy="([^"]+)" r="([^"]+)"', text).groups()
    )
    top = p.top
    assert (cx, cy, r) == (
        float(f"{p.x[0]:.6g}"),
        float(f"{top - p.y[0]:.6g}"),
        float(f"{p.r[0]:.6g}"),
    )


def test_spheres_are_drawn_from_the_side_far_ones_first():
    p = porepack.simulate(mu=1.0, sigma=0.2, width=12.0, height=3.0, seed=1, dim=3)
    text = pack_html(p)
    assert text.count("<circle ") == p.n and "box 12 x 12" in text
    first = float(re.search(r'cx="([^"]+)"', text).group(1))
    far = int(np.argmax(p.y))
    assert first == float(f"{p.x[far]:.6g}")


def test_without_the_measurement_the_summary_has_no_porosity():
    p = porepack.simulate(mu=1.0, sigma=0.2, width=14.0, height=12.0, seed=1)
    text = pack_html(p, measure=False)
    assert "porosity" not in text and text.count("<circle ") == p.n
    assert "porosity" in pack_html(p)
    assert show(p, measure=False)._repr_html_() == text


def test_a_pack_is_data_and_shows_no_notebook_picture_itself():
    p = porepack.simulate(mu=1.0, sigma=0.2, width=14.0, height=3.0, seed=1)
    assert not hasattr(p, "_repr_html_")


def test_a_large_pack_draws_its_first_grains_and_says_so():
    n = HTML_GRAINS + 5
    p = Packing(
        x=np.linspace(0.5, 99.5, n), y=np.ones(n), r=np.full(n, 0.01),
        support=np.full((n, 2), NONE), width=100.0, height=1.0,
    )  # fmt: skip
    text = pack_html(p)
    assert text.count("<circle ") == HTML_GRAINS
    assert f"the first {HTML_GRAINS:,} disks" in text
    assert "porosity" not in text  # too shallow for a bulk window
