"""Rule packs as starting beds for DEM codes: a LAMMPS data file and a Yade text file.

`write_lammps_data` writes the pack as a LAMMPS data file of ``atom_style sphere``
(columns ``id type diameter density x y z``) in a box periodic over ``[0, L)`` in the
horizontal axes, from the floor ``0`` to the highest grain top plus one largest radius in
the vertical one, and ``[-0.5, 0.5]`` in ``z`` for disks (read it after ``dimension 2``).
`write_yade_text` writes one ``x y z r`` line per grain, the format Yade's
``ymport.text`` reads (disks as spheres in the plane ``z = 0``). Lengths are the pack's
own units.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from porepack.checks import check_positive
from porepack.io.atomic import PathLike, atomic_write_text
from porepack.packing import Packing

__all__ = ["lammps_data_text", "write_lammps_data", "write_yade_text", "yade_text"]

#: What the header says about reading the file, by dimension.
_READ_NOTE = {2: "atom_style sphere, read after dimension 2", 3: "atom_style sphere"}


def _centres3(packing: Packing) -> np.ndarray:
    """Centres padded to three columns (disks: ``z = 0``)."""
    c = packing.centres
    return np.pad(c, ((0, 0), (0, 3 - c.shape[1])))


def _box(packing: Packing) -> list[tuple[float, float]]:
    """The box extents ``(lo, hi)`` of the three axes."""
    dim = packing.dim
    top = float((packing.heights + packing.r).max(initial=0.0)) + float(packing.r.max(initial=0.0))
    extents = [(0.0, packing.width)] * (dim - 1) + [(0.0, max(top, packing.height))]
    return extents + [(-0.5, 0.5)] * (3 - dim)


def lammps_data_text(packing: Packing, *, density: float = 1.0) -> str:
    """The LAMMPS data file (``atom_style sphere``) of ``packing`` as text.

    Every grain is of atom type 1 with the given ``density`` (LAMMPS derives the mass
    from it and the diameter).

    Examples
    --------
    >>> import numpy as np
    >>> from porepack.packing import Packing
    >>> p = Packing(x=np.array([1.0]), y=np.array([0.5]), r=np.array([0.5]),
    ...             support=np.array([[-1, -2]]), width=4.0, height=1.0)
    >>> print(lammps_data_text(p).splitlines()[-1])
    1 1 1.0 1.0 1.0 0.5 0.0
    """
    rho = check_positive("density", density)
    names = ("x", "y", "z")
    lines = [
        f"porepack pack: {packing.n} grains, {packing.dim}D, periodic side {packing.width!r}"
        f" ({_READ_NOTE[packing.dim]})",
        "",
        f"{packing.n} atoms",
        "1 atom types",
        "",
    ]
    lines += [
        f"{lo!r} {hi!r} {a}lo {a}hi" for (lo, hi), a in zip(_box(packing), names, strict=True)
    ]
    lines += ["", "Atoms # sphere", ""]
    c = _centres3(packing)
    for i in range(packing.n):
        d = 2.0 * float(packing.r[i])
        x, y, z = (float(v) for v in c[i])
        lines.append(f"{i + 1} 1 {d!r} {rho!r} {x!r} {y!r} {z!r}")
    return "\n".join(lines) + "\n"


def write_lammps_data(packing: Packing, path: PathLike, *, density: float = 1.0) -> Path:
    """Write `lammps_data_text` of ``packing`` to ``path`` (atomically); returns the path."""
    target = Path(path)
    atomic_write_text(target, lammps_data_text(packing, density=density))
    return target


def yade_text(packing: Packing) -> str:
    """One ``x y z r`` line per grain (a ``#`` header line first), for ``ymport.text``."""
    c = _centres3(packing)
    lines = [f"# porepack pack: {packing.n} grains, periodic side {packing.width!r}; x y z r"]
    for i in range(packing.n):
        x, y, z = (float(v) for v in c[i])
        lines.append(f"{x!r} {y!r} {z!r} {float(packing.r[i])!r}")
    return "\n".join(lines) + "\n"


def write_yade_text(packing: Packing, path: PathLike) -> Path:
    """Write `yade_text` of ``packing`` to ``path`` (atomically); returns the path."""
    target = Path(path)
    atomic_write_text(target, yade_text(packing))
    return target
