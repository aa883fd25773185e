"""One LAMMPS instance driven through its Python library interface: a periodic box with a
granular floor, grains added and removed one at a time, the settled ones frozen.

The box is ``[0, width)`` periodic in every horizontal axis and ``[bottom, top]`` fixed in
the vertical one (the last axis: ``y`` of ``dimension 2``, ``z`` in 3D). Two groups hold
the grains: ``mobile`` (integrated by `fix nve/sphere`, pulled by gravity, touching the
floor) and ``settled`` (held by `fix freeze`, their pairs excluded from the neighbour
list). Grains are addressed by the LAMMPS id `add` returns.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from types import TracebackType
from typing import Any

import numpy as np

from porepack.engines.dem.loader import load_lammps
from porepack.engines.dem.material import Material

__all__ = ["LammpsSession"]

_AXES = "xyz"

#: The per-dimension words of the scene: the density keyword of `set` (area density for
#: disks), the `fix nve/sphere` option, the extent of the third axis, the extra fixes.
_DIMENSION_WORDS: dict[int, dict[str, Any]] = {
    2: {"density": "density/disc", "nve": " disc", "depth": ["-0.5 0.5"],
        "fixes": ["fix flat all enforce2d"]},
    3: {"density": "density", "nve": "", "depth": [], "fixes": []},
}  # fmt: skip


def _ids(ids: Iterable[int]) -> str:
    return " ".join(str(int(i)) for i in ids)


class LammpsSession:
    """A LAMMPS instance for one pack.

    Parameters
    ----------
    dim : {2, 3}
        Disks in the ``x, y`` plane (``dimension 2``) or spheres.
    width : float
        Side of the periodic box (scene units).
    top : float
        Upper end of the box's vertical extent; the floor is at 0.
    material : Material
        The contact model.
    kn : float
        Normal stiffness.
    gamma_roll : float
        Rolling damping coefficient.
    skin : float
        Neighbour-list skin (scene units).
    """

    def __init__(
        self,
        *,
        dim: int,
        width: float,
        top: float,
        material: Material,
        kn: float,
        gamma_roll: float,
        skin: float,
        bottom: float = -1.0,
    ) -> None:
        self.dim = dim
        self.width = float(width)
        self._up = dim - 1
        self.bottom = float(bottom)
        self.top = float(top)
        lammps = load_lammps()
        self.lmp: Any = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
        self._pending_setup = True
        self.steps = 0
        # density: a grain of radius r has mass r**dim (see docs/dem-design.md)
        ball = math.pi ** (dim / 2) / math.gamma(dim / 2 + 1)
        self._density = 1.0 / ball
        words = _DIMENSION_WORDS[dim]
        self._density_word = words["density"]
        lo_hi = [f"0 {self.width!r}"] * (dim - 1) + [f"{bottom!r} {float(top)!r}"]
        lo_hi += words["depth"]
        boundary = ["p"] * (dim - 1) + ["f"] + ["p"] * (3 - dim)
        model = material.pair_model(kn, gamma_roll)
        up = _AXES[self._up]
        gravity = " ".join("-1" if k == self._up else "0" for k in range(3))
        self.commands(
            "units lj",
            f"dimension {dim}",
            "atom_style sphere",
            f"boundary {' '.join(boundary)}",
            "comm_modify vel yes",
            "atom_modify map array sort 0 0",
            f"region scene block {' '.join(lo_hi)} units box",
            "create_box 1 scene",
            "pair_style granular",
            f"pair_coeff * * {model}",
            f"neighbor {skin!r} bin",
            "group settled empty",
            "group mobile empty",
            "neigh_modify delay 0 every 1 check yes exclude group settled settled",
            "fix hold settled freeze",
            f"fix move mobile nve/sphere{words['nve']}",
            f"fix weight mobile gravity 1.0 vector {gravity}",
            f"fix floor mobile wall/gran granular {model} {up}plane 0.0 NULL",
            *words["fixes"],
            "thermo 0",
            "thermo_modify lost error",
        )

    # -- commands -------------------------------------------------------------------
    def commands(self, *lines: str) -> None:
        """Send LAMMPS commands."""
        self.lmp.commands_list(list(lines))

    def close(self) -> None:
        """Free the instance."""
        if self.lmp is not None:
            self.lmp.close()
            self.lmp = None

    def __enter__(self) -> LammpsSession:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    # -- grains ---------------------------------------------------------------------
    def add(self, centre: Iterable[float], r: float, *, group: str) -> int:
        """Add a grain at rest at ``centre`` (scene units) to ``group``; returns its id."""
        return self.add_many(np.atleast_2d(np.asarray(list(centre), dtype=float)), [r],
                             group=group)[0]  # fmt: skip

    def add_many(self, centres: np.ndarray, radii: Iterable[float], *, group: str) -> list[int]:
        """Add grains at rest at ``centres`` ``(n, dim)`` to ``group``; returns their ids."""
        radii = [float(r) for r in radii]
        if not radii:
            return []
        pad = " 0.0" * (3 - self.dim)
        before = int(self.lmp.extract_global("nlocal"))
        self.commands(*(
            "create_atoms 1 single " + " ".join(repr(float(v)) for v in c) + pad + " units box"
            for c in centres
        ))  # fmt: skip
        nlocal = int(self.lmp.extract_global("nlocal"))
        if nlocal != before + len(radii):
            raise RuntimeError("LAMMPS did not create every grain (one outside the box?)")
        # new atoms are appended in order (atoms are never sorted)
        ids = [int(i) for i in np.asarray(self.lmp.numpy.extract_atom("id"))[before:nlocal]]
        words = f"{self._density_word} {self._density!r}"
        sizes = [
            f"set atom {i} diameter {2.0 * r!r} {words}" for i, r in zip(ids, radii, strict=True)
        ]
        self.commands(*sizes, f"group {group} id {_ids(ids)}")
        self._changed()
        return ids

    def regroup(self, ids: Iterable[int], group: str) -> None:
        """Move grains to ``group`` (``"mobile"`` or ``"settled"``) and stop them."""
        text = _ids(ids)
        if not text:
            return
        other = "settled" if group == "mobile" else "mobile"
        self.commands(
            "group moving id " + text,
            f"group {other} subtract {other} moving",
            f"group {group} union {group} moving",
            "velocity moving set 0 0 0 units box",
            "set group moving omega 0 0 0",
            "group moving delete",
        )
        self._pending_setup = True

    def delete(self, ids: Iterable[int]) -> None:
        """Remove grains from the instance (their positions stay with the caller)."""
        text = _ids(ids)
        if not text:
            return
        self.commands("group gone id " + text, "delete_atoms group gone compress no",
                      "group gone delete")  # fmt: skip
        self._changed()

    def clear(self) -> None:
        """Remove every grain."""
        self.commands("delete_atoms group all compress no")
        self._changed()

    def raise_top(self, z: float) -> None:
        """Make the box reach at least height ``z`` (grown in steps of half its height)."""
        if z < self.top:
            return
        self.top = z + 0.5 * (self.top - self.bottom)
        up = _AXES[self._up]
        self.commands(f"change_box all {up} final {self.bottom!r} {self.top!r} units box")
        self._changed()

    def _changed(self) -> None:
        """Atoms were added or removed or the box changed: set up again before a run."""
        self._pending_setup = True

    def timestep(self, dt: float) -> None:
        """Set the time step."""
        self.commands(f"timestep {dt!r}")
        self._pending_setup = True

    def run(self, steps: int) -> None:
        """Advance ``steps`` time steps (setting up again only after a change)."""
        pre = "yes" if self._pending_setup else "no"
        self.commands(f"run {int(steps)} pre {pre} post no")
        self._pending_setup = False
        self.steps += int(steps)

    # -- state ----------------------------------------------------------------------
    def state(self, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Centres ``(n, dim)``, velocities ``(n, dim)`` and angular velocities ``(n, 3)``
        of grains ``ids``, as copies.

        The arrays are taken afresh on every call: LAMMPS may move them when its ghost
        atoms grow during a run.
        """
        rows = [int(self.lmp.map_atom(int(i))) for i in ids]
        out = []
        for name, width in (("x", self.dim), ("v", self.dim), ("omega", 3)):
            p = self.lmp.extract_atom(name)  # double ** (cheaper than the numpy wrapper)
            out.append(np.array([[p[row][k] for k in range(width)] for row in rows]))
        return out[0], out[1], out[2]

    def count(self) -> int:
        """Number of grains in the instance."""
        return int(self.lmp.get_natoms())
