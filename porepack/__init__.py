"""porepack: sequential deposition of disks and the porosity of granular packs.

The core (`porepack.psd`, `porepack.stream`, `porepack.strip`, `porepack.kernel`,
`porepack.deposit`, `porepack.packing`, `porepack.porosity`) does no I/O and draws
nothing; `porepack.io`, `porepack.plot` and `porepack.cli` sit on top of it.
"""

from importlib.metadata import PackageNotFoundError, version

from porepack.deposit import deposit_sequence, deposit_stream, simulate, simulate_psd
from porepack.errors import DepositionError, InputError
from porepack.io import read_packing
from porepack.packing import Packing
from porepack.psd import TruncatedNormalPSD, WeightedLognormalPSD, WeightedNormalPSD, make_psd
from porepack.sieve import SievePSD, read_sieve_csv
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
    "deposit_sequence",
    "deposit_stream",
    "make_psd",
    "read_packing",
    "read_sieve_csv",
    "simulate",
    "simulate_psd",
]
