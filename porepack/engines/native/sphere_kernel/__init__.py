"""The sphere deposition kernel: fall, roll on one or two supports, rest.

The rule is stated in docs/method.md ("Spheres"): a sphere moves along the steepest
admissible descent, the projection of gravity onto the directions that move into none of
the spheres it touches. `project` computes it by exhaustive active sets over at most four
contact normals; the motion it gives is a vertical fall (no active support), a roll on
the meridian of one support, or a roll down the groove circle of two. Both rolls are arcs
of a circle ``c(t) = o + offset + arc_radius (cos t e1 + sin t e2)`` about the centre ``o``
of the first support, run from ``t0`` towards ``t = pi`` (its lowest point), with ``e2``
horizontal, so that every event is closed-form: a new sphere touched (a root of
``A cos t + B sin t + C``), the floor, a support whose force falls to zero (a value of
``cos t``), or the lowest point.

Neighbour search uses one uniform grid of cubic cells per factor-2 size class (cells one
largest diameter of the class wide, at most eight classes), with per-cell linked lists
(``link``) and the highest occupied layer of each column (``coltop``); a fall scans, in
each class, the columns under the sphere from the top down and stops as soon as no lower
layer can hold a higher contact, and a roll scans the cells of its arc's bounding box grown
by the reach of a contact into each class. Cost per sphere grows neither with the pack nor
with the size ratio (docs/broad-psd-design.md, section 2).

The modules: `projection` (the descent and the supports an arc keeps), `grid` (the
contact searches and filing a sphere), `events` (the arc and its events, the rest on
three), `path_rows` (the recorded segments), `chunk` (the loop over a block of the
stream), with `tolerances` and `periodic` (the box's wrap, through `porepack.domain`).

Every function is compiled with numba (``cache=True``); each also runs as plain Python
through its ``py_func`` attribute, the twin the tests compare against.
"""

from __future__ import annotations

from porepack.engines.native.sphere_kernel.chunk import deposit_spheres_chunk
from porepack.engines.native.sphere_kernel.grid import arc_contact, fall
from porepack.engines.native.sphere_kernel.path_rows import PATH_COLUMNS, no_path_rows
from porepack.engines.native.sphere_kernel.projection import project

__all__ = [
    "PATH_COLUMNS",
    "arc_contact",
    "deposit_spheres_chunk",
    "fall",
    "no_path_rows",
    "project",
]
