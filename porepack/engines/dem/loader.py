"""Load the LAMMPS Python module of the ``dem`` extra (the ``lammps`` and ``mpich`` wheels).

The ``lammps`` wheel's shared library is linked against the MPI library of the ``mpich``
wheel (``libmpi.so.12``) but does not find it by itself: that library is loaded first,
with global symbols, from the files the installed ``mpich`` distribution lists. The user
sets no ``LD_LIBRARY_PATH``.
"""

from __future__ import annotations

import ctypes
import importlib
import importlib.metadata
from pathlib import Path
from types import ModuleType

from porepack.errors import InputError

__all__ = ["DEM_INSTALL_HINT", "load_lammps", "mpi_library"]

#: How to get LAMMPS for the DEM engine.
DEM_INSTALL_HINT = 'install the dem extra: pip install -e ".[dem]"'

_MPI_NAME = "libmpi.so.12"
_loaded: dict[str, ModuleType] = {}


def mpi_library() -> Path | None:
    """Path of the ``mpich`` wheel's ``libmpi.so.12``, or None if that wheel is absent."""
    try:
        dist = importlib.metadata.distribution("mpich")
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in dist.files or ():
        if f.name == _MPI_NAME:
            path = Path(str(dist.locate_file(f))).resolve()
            if path.exists():
                return path
    return None


def load_lammps() -> ModuleType:
    """The ``lammps`` Python module, with the MPI library it needs loaded first.

    Raises
    ------
    InputError
        If LAMMPS (or the MPI library it was built against) is not installed.
    """
    if "lammps" in _loaded:
        return _loaded["lammps"]
    mpi = mpi_library()
    if mpi is not None:
        ctypes.CDLL(str(mpi), mode=ctypes.RTLD_GLOBAL)
    try:
        module = importlib.import_module("lammps")
        # the wheel's library is opened lazily: open one instance to be sure it loads
        probe = module.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    except ImportError:
        raise InputError(f"LAMMPS is not installed; {DEM_INSTALL_HINT}") from None
    except OSError as exc:
        raise InputError(f"LAMMPS does not load ({exc}); {DEM_INSTALL_HINT}") from None
    try:
        if not probe.has_package("GRANULAR"):
            raise InputError(
                f"this LAMMPS was built without the GRANULAR package; {DEM_INSTALL_HINT}"
            )
    finally:
        probe.close()
    _loaded["lammps"] = module
    return module
