"""Measurements of a pack.

- `porepack.measure.exact`: the exact band areas, windows and profiles of disks;
- `porepack.measure.spheres`: the exact slab volumes, top surface and bulk window of
  spheres;
- `porepack.measure.pack`: porosity, bulk window and profile of a `Packing` (disks or
  spheres, dispatched on ``packing.dim``);
- `porepack.measure.contacts`: the contact list and coordination numbers;
- `porepack.measure.invariants`: the geometric invariants every deposited pack satisfies
  (`check_packing`, `overlaps`);
- `porepack.measure.union`: union areas of polygonal disks through shapely (the
  ``validation`` extra);
- `porepack.measure.raster`: a band of a pack as a boolean image (True = pore); the files
  are written by `porepack.io.export`.
"""

from __future__ import annotations

from porepack.measure.contacts import Contacts, contact_list, coordination_numbers
from porepack.measure.pack import default_window, porosity, porosity_profile

__all__ = [
    "Contacts",
    "contact_list",
    "coordination_numbers",
    "default_window",
    "porosity",
    "porosity_profile",
]
