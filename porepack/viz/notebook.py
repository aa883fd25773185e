"""A pack in a notebook: a small SVG picture beside a table of what it is (docs/films.md).

``porepack.viz.notebook.show(pack)`` as the last line of a cell displays it; `pack_html`
gives the HTML itself. The porosity of the bulk window comes from `porepack.measure`
(omitted when the pack is too shallow for a window). No plotting library is needed.
"""

from __future__ import annotations

import html
from dataclasses import dataclass

import numpy as np

from porepack.errors import InputError
from porepack.measure import default_window, porosity
from porepack.packing import Packing

__all__ = ["HTML_GRAINS", "NotebookView", "pack_html", "pack_svg", "show"]

#: Most grains a notebook picture draws (the first ones, from the floor up).
HTML_GRAINS = 4000

_LOW = np.array([59, 82, 139])
_HIGH = np.array([94, 201, 98])


def pack_svg(p: Packing) -> str:
    """The pack as a small SVG: disks, or spheres seen from the side (``x`` across,
    height up, the far ones, of large ``y``, first), coloured by radius from blue to green."""
    width = float(p.width)
    top = max(p.top, 1e-12)
    k = min(p.n, HTML_GRAINS)
    centres = p.centres[:k]
    # far (large depth) first; for disks the depth axis is absent and the order is kept
    depth = centres[:, 1:-1].sum(axis=1)
    order = np.argsort(-depth, kind="stable")
    r = p.r[:k]
    lo, hi = (float(r.min()), float(r.max())) if k else (0.0, 0.0)
    t = (r - lo) / (hi - lo) if hi > lo else np.full(k, 0.5)
    rgb = _LOW + t[:, None] * (_HIGH - _LOW)
    h = p.heights
    circles = "".join(
        f'<circle cx="{p.x[i]:.6g}" cy="{top - h[i]:.6g}" r="{p.r[i]:.6g}" '
        f'fill="rgb({int(rgb[i, 0])},{int(rgb[i, 1])},{int(rgb[i, 2])})"/>'
        for i in order
    )
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width:.6g} {top:.6g}" '
        f'width="320" preserveAspectRatio="xMidYMax meet" style="background:#fff;'
        f'border:1px solid #999">{circles}</svg>'
    )


def _bulk_porosity(p: Packing) -> tuple[float, tuple[float, float]] | None:
    """The bulk porosity and window of a pack (None if it is too shallow for a window)."""
    if not p.n:
        return None
    try:
        window = default_window(p)
    except InputError:
        return None
    return porosity(p, window), window


#: How the summary names a domain, by the ``kind`` of its record.
_DOMAIN_TEXT = {
    "strip": "strip {width:g} wide, {boundary}",
    "box": "box {width:g} x {width:g}, periodic in x and y",
}


def _domain_text(p: Packing) -> str:
    record = p.domain.to_dict()
    return _DOMAIN_TEXT[str(record["kind"])].format(**record)


def pack_html(p: Packing, *, measure: bool = True) -> str:
    """The HTML a notebook shows for a pack: `pack_svg` beside a table of what it is.

    With ``measure`` the table gives the porosity of the default bulk window too.
    """
    grains = p.domain.grains
    rows = [
        (grains, f"{p.n:,}"),
        ("domain", _domain_text(p)),
        ("height", f"{p.height:g} (top {p.top:.4g})"),
        ("stop", p.stop),
        ("PSD", "a given sequence" if p.psd is None else repr(p.psd)),
        ("seed", "-" if p.seed is None else str(p.seed)),
    ]
    measured = _bulk_porosity(p) if measure else None
    if measured is not None:
        phi, (h0, h1) = measured
        rows.insert(1, ("porosity", f"{phi:.5f} (bulk window [{h0:.4g}, {h1:.4g}])"))
    if p.n > HTML_GRAINS:
        rows.append(("picture", f"the first {HTML_GRAINS:,} {grains}"))
    table = "".join(
        f"<tr><th style='text-align:left'>{html.escape(a)}</th><td style='text-align:left'>"
        f"{html.escape(b)}</td></tr>"
        for a, b in rows
    )
    return (
        "<div style='display:flex;gap:1em;align-items:flex-start'>"
        f"{pack_svg(p)}<table>{table}</table></div>"
    )


@dataclass(frozen=True)
class NotebookView:
    """What a notebook displays for a pack (`show`)."""

    packing: Packing
    measure: bool = True

    def _repr_html_(self) -> str:
        return pack_html(self.packing, measure=self.measure)


def show(p: Packing, *, measure: bool = True) -> NotebookView:
    """The notebook view of a pack: the last line of a cell, ``show(pack)``, displays it.

    Examples
    --------
    >>> import porepack
    >>> p = porepack.simulate(mu=1.0, sigma=0.2, width=14.0, height=12.0, seed=1)
    >>> "porosity" in show(p)._repr_html_()
    True
    """
    return NotebookView(p, measure)
