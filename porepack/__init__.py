"""porepack: sequential deposition of grains and the porosity of granular packs.

The layers, bottom up (each imports only from those below it; import-linter checks them,
docs/architecture.md describes them): `porepack.psd` (size distributions) and
`porepack.domain` (the one domain type of disks and spheres); `porepack.stream`
(reproducible particles) and `porepack.neighbours` (the one pair search);
`porepack.packing` and `porepack.paths` (the frozen pack and its recorded paths, data);
`porepack.engines` (the native rule, the physics replays); `porepack.measure` (exact
porosity, contacts, invariants); `porepack.io` (files); `porepack.flow` (permeability);
`porepack.study` (sweeps, fits, cross-checks); `porepack.viz` (figures) and `porepack.cli`.
Only `io` and the layers above it read or write files; only `viz` and `cli` draw.
"""

from importlib.metadata import PackageNotFoundError, version

from porepack.engines.native.deposition import (
    deposit_sequence,
    deposit_sphere_sequence,
    deposit_stream,
    simulate,
    simulate_psd,
)
from porepack.errors import DepositionError, InputError
from porepack.io.packfiles import read_packing
from porepack.io.sieve import read_sieve_csv
from porepack.measure import (
    contact_list,
    coordination_numbers,
    default_window,
    porosity,
    porosity_profile,
)
from porepack.packing import Packing
from porepack.psd import (
    SievePSD,
    TruncatedNormalPSD,
    WeightedLognormalPSD,
    WeightedNormalPSD,
    make_psd,
)
from porepack.stream import ParticleStream

try:
    __version__ = version("porepack")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

__all__ = [
    "DepositionError",
    "InputError",
    "Packing",
    "ParticleStream",
    "SievePSD",
    "TruncatedNormalPSD",
    "WeightedLognormalPSD",
    "WeightedNormalPSD",
    "__version__",
    "contact_list",
    "coordination_numbers",
    "default_window",
    "deposit_sequence",
    "deposit_sphere_sequence",
    "deposit_stream",
    "make_psd",
    "porosity",
    "porosity_profile",
    "read_packing",
    "read_sieve_csv",
    "simulate",
    "simulate_psd",
]
