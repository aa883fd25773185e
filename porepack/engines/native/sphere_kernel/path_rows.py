"""The path rows the sphere kernel writes: one row of `PATH_COLUMNS` per fall, arc and settle.

Read back into `porepack.paths.Paths` by `porepack.engines.native.path_rows.sphere_paths`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from porepack.paths import ARC, LINE

__all__ = ["PATH_COLUMNS", "no_path_rows", "write_arc", "write_line"]


#: Columns of a path row: grain, kind, start (x, y, z), end (x, y, z), arc centre
#: (x, y, z), arc radius, e1 (3), e2 (3), cos and sin of the start and end angles (see
#: docs/films.md); kinds as in `porepack.paths`.
PATH_COLUMNS = 22
_LINE = float(LINE)
_ARC = float(ARC)


def no_path_rows() -> np.ndarray:
    """The path rows of a deposition that traces no paths: zero rows."""
    return np.empty((0, PATH_COLUMNS))


@njit(cache=True, error_model="numpy")
def write_line(
    path_rows: np.ndarray,
    row: int,
    grain: int,
    x0: float,
    y0: float,
    z0: float,
    x1: float,
    y1: float,
    z1: float,
) -> None:
    """Write a straight segment into row ``row`` of the path rows."""
    path_rows[row, :] = 0.0
    path_rows[row, 0] = grain
    path_rows[row, 1] = _LINE
    path_rows[row, 2] = x0
    path_rows[row, 3] = y0
    path_rows[row, 4] = z0
    path_rows[row, 5] = x1
    path_rows[row, 6] = y1
    path_rows[row, 7] = z1


@njit(cache=True, error_model="numpy")
def write_arc(
    path_rows: np.ndarray,
    row: int,
    grain: int,
    x0: float,
    y0: float,
    z0: float,
    x1: float,
    y1: float,
    z1: float,
    arc_centre: np.ndarray,
    arc_radius: float,
    e1: np.ndarray,
    e2: np.ndarray,
    c0: float,
    s0: float,
    c1: float,
    s1: float,
) -> None:
    """Write the arc ``arc_centre + arc_radius (cos t e1 + sin t e2)`` into row ``row``."""
    write_line(path_rows, row, grain, x0, y0, z0, x1, y1, z1)
    path_rows[row, 1] = _ARC
    for k in range(3):
        path_rows[row, 8 + k] = arc_centre[k]
        path_rows[row, 12 + k] = e1[k]
        path_rows[row, 15 + k] = e2[k]
    path_rows[row, 11] = arc_radius
    path_rows[row, 18] = c0
    path_rows[row, 19] = s0
    path_rows[row, 20] = c1
    path_rows[row, 21] = s1
