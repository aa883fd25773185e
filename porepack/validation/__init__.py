"""The physics-engine cross-check of the deposition rule (DESIGN.md section 6).

The subpackage replays the *same particle stream* through a physics engine (pymunk) and
measures both packs with independent polygon geometry (shapely):

- `porepack.validation.pymunk_engine`: `PymunkEngine` and its `PymunkConfig`;
- `porepack.validation.union`: porosity as the union area of polygonal disks;
- `porepack.validation.compare`: one seed's comparison and the aggregate over seeds;
- `porepack.validation.report`: the table, the CSV/JSON files and the figure;
- `porepack.validation.cli`: the ``porepack validate`` subcommand.

Importing this package imports neither pymunk nor shapely; they are imported when an
engine runs or a union is measured, and their absence is reported as an
`porepack.errors.InputError` that names the ``validation`` extra.
"""

from __future__ import annotations

from porepack.validation._require import INSTALL_HINT, require

__all__ = ["INSTALL_HINT", "require"]
