"""Import the optional dependencies (the cross-check, the 3D rendering), or say how to
install them."""

from __future__ import annotations

import importlib
from types import ModuleType

from porepack.errors import InputError

__all__ = ["EXTRAS", "INSTALL_HINT", "install_hint", "require"]

#: How to get the optional dependencies of the engine cross-check.
INSTALL_HINT = "install the validation extra: pip install -e '.[validation]'"

#: The extra of pyproject.toml that installs each optional module.
EXTRAS: dict[str, str] = {
    "pymunk": "validation",
    "shapely": "validation",
    "pyvista": "viz3d",
    "pybullet": "engine3d",
    "mujoco": "engine3d",
    "porespy": "flow",
    "openpnm": "flow",
    "lbmpy": "flow",
    "imageio_ffmpeg": "film",
    "PIL": "film",
}


def install_hint(name: str) -> str:
    """How to install the optional module ``name``: the extra that brings it.

    Examples
    --------
    >>> install_hint("pyvista")
    "install the viz3d extra: pip install -e '.[viz3d]'"
    """
    extra = EXTRAS.get(name.split(".")[0], "validation")
    return f"install the {extra} extra: pip install -e '.[{extra}]'"


def require(name: str) -> ModuleType:
    """Import and return the module ``name`` (``"pymunk"``, ``"shapely"``, ``"pyvista"``,
    ``"PIL.Image"``: a submodule's extra is its package's).

    Raises
    ------
    InputError
        If it is not installed; the message names the extra to install.
    """
    try:
        return importlib.import_module(name)
    except ImportError:
        raise InputError(f"{name} is not installed; {install_hint(name)}") from None
