"""Files of a cross-check: the CSV of the seeds and each seed's two packs.

A ``porepack validate`` output folder holds::

    comparison.csv        one row a seed (every field of SeedComparison)
    comparison.json       the inputs, the engine parameters, every seed and the aggregate
    comparison.png        one seed's packs overlaid, disks coloured by how far they moved,
                          and porosity native against engine for all seeds
    seed-<k>/native/      packing.csv, packing.json of the native pack (as `simulate` writes)
    seed-<k>/<engine>/    the same for the engine's pack
                          (spheres, --dim 3: each pack folder also holds section.png and
                          top.png, a vertical section and a top view)

and with ``--settle collective`` (the engine pack is then the collective replay)::

    settling.csv          one row a seed: porosity of the rule, the frozen and the collective
                          replay in one window, and the displacement statistics
    seed-<k>/frozen/      the frozen replay of the same stream
    seed-<k>/displacements.csv   every grain's rest centre, final centre and displacement

The folder is a `porepack.io.atomic.OutputFolder` (written completely or not at all);
the figure is drawn by `porepack.viz.compare.plot_comparison` and the printed table by
`porepack.cli.validate.format_table`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from porepack.domain import Box, Strip
from porepack.engines.base import EngineRun
from porepack.io.atomic import atomic_write_text
from porepack.io.jsonfiles import write_json
from porepack.io.packfiles import CSV_NAME, JSON_NAME, packing_metadata, write_packing_csv
from porepack.io.tables import format_columns, write_csv

__all__ = ["write_comparison_csv", "write_displacements", "write_pack"]


def write_comparison_csv(
    path: str | os.PathLike[str], records: Sequence[Mapping[str, Any]]
) -> None:
    """One row a seed: the records (``SeedComparison.to_dict()``), written atomically."""
    write_csv(path, records)


#: How the porosity of an engine's pack (whose grains may overlap) is measured, by the
#: kind of its domain.
UNION_METHODS: dict[str, str] = {Strip.kind: "shapely-union", Box.kind: "caps-minus-lenses"}


def _method(run: EngineRun) -> str:
    """How the porosity written with a pack was measured."""
    if run.engine == "native":
        return "exact"
    return UNION_METHODS[run.packing.domain.kind]


def write_pack(
    folder: Path,
    run: EngineRun,
    *,
    window: tuple[float, float],
    porosity: float,
    porosity_union: float,
    extra: Mapping[str, Any] | None = None,
) -> None:
    """Write one pack as ``packing.csv`` and ``packing.json`` into ``folder``.

    ``porosity`` is the exact band porosity for the native pack and the union porosity
    for an engine pack (whose grains may overlap: the shapely union of disks, or caps
    minus lenses for spheres); ``porosity_method`` says which. Packs of spheres in a
    ``validate --dim 3`` folder also hold ``section.png`` and ``top.png``.
    """
    folder.mkdir(parents=True, exist_ok=True)
    write_packing_csv(folder / CSV_NAME, run.packing)
    info = {k: v for k, v in run.info.items() if not isinstance(v, np.ndarray) or v.size < 64}
    record = {
        "engine": run.engine,
        "porosity_method": _method(run),
        "porosity_union": porosity_union,
        "unsettled": run.unsettled.tolist(),
        "engine_info": info,
        **(extra or {}),
    }
    if run.contacts is not None:
        record["contacts_at_rest"] = np.bincount(run.contacts).tolist()
    meta = packing_metadata(
        run.packing, window=window, porosity=porosity, seconds=run.seconds, extra=record
    )
    write_json(folder / JSON_NAME, meta)


def write_displacements(
    path: str | os.PathLike[str], run: EngineRun, displacement: np.ndarray
) -> None:
    """Each grain's radius, rest centre, final centre and displacement (radii), as CSV.

    Columns ``i,r,rest_x,rest_y[,rest_z],x,y[,z],displacement``; the rest centres are
    ``run.rest_centres`` (the final centres when it is None).
    """
    p = run.packing
    final = list(p.centres.T)
    rest = p.centres if run.rest_centres is None else run.rest_centres
    axes = p.domain.axes
    header = ",".join(["i", "r", *(f"rest_{a}" for a in axes), *axes, "displacement"])
    columns = [np.arange(p.n), p.r, *np.asarray(rest).T, *final, displacement]
    atomic_write_text(path, format_columns(header, columns))
