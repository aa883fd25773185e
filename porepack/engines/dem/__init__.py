"""The discrete-element cross-check: LAMMPS GRANULAR driven through its library interface.

Loading this package does not import LAMMPS; `loader.load_lammps` does, when a session
opens. See docs/dem-design.md.
"""

from porepack.engines.dem.engine import PROTOCOLS, DemEngine
from porepack.engines.dem.frozen import RestCriterion
from porepack.engines.dem.material import Material

__all__ = ["PROTOCOLS", "DemEngine", "Material", "RestCriterion"]
