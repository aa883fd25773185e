"""porepack: sequential deposition of grains and the porosity of granular packs.

The data path reads from the folder tree: `porepack.psd` (size distributions) ->
`porepack.stream` (reproducible particles over a `porepack.domain`) -> `porepack.engines`
(the native rule, a physics replay) -> `porepack.packing` (the frozen pack) ->
`porepack.measure` (exact porosity) -> `porepack.study` (sweeps, fits, comparisons) ->
`porepack.io`, `porepack.viz` and `porepack.cli` on top. The layers below `porepack.io`
do no I/O and draw nothing; the layering is checked by import-linter.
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
