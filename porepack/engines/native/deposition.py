"""Native deposition: a particle stream or a given sequence through the kernel into a `Packing`.

One entry for both dimensions: a stream deposits by its domain (disks on a
`porepack.domain.Strip`, spheres in a `porepack.domain.Box`), `simulate` and `simulate_psd`
by ``dim``; a given sequence has a function per dimension since its columns differ
(`deposit_sequence`: ``x, r, tie``; `deposit_sphere_sequence`: ``x, y, r, theta``). The
``trace_*`` twins deposit the same pack bit for bit and also return every grain's path
(`porepack.paths.Paths`). The driver is `porepack.engines.native.driver`, the per-dimension
spec `porepack.engines.native.dimensions`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from porepack.checks import (
    check_max_grains,
    check_positive,
    check_seed,
    check_sequence,
    check_sphere_sequence,
)
from porepack.domain import Domain
from porepack.engines.native.dimensions import DISKS, SPECS, SPHERES, Spec
from porepack.engines.native.driver import Progress, Run, run
from porepack.errors import InputError
from porepack.packing import Packing
from porepack.paths import Paths
from porepack.psd import PSD, make_psd
from porepack.stream import ParticleStream

__all__ = [
    "deposit_sequence",
    "deposit_sphere_sequence",
    "deposit_stream",
    "simulate",
    "simulate_psd",
    "trace_sequence",
    "trace_sphere_sequence",
    "trace_stream",
]

#: Quantiles of the PSD that size the first allocation (E[r^2] or E[r^3]; no quadrature).
_QUANTILES = (np.arange(256) + 0.5) / 256.0


def _stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None,
    cell_width: float | None,
    progress: Progress | None,
    paths: bool,
) -> tuple[Packing, Run]:
    domain = stream.domain
    spec = SPECS[domain.dim]
    height = check_positive("height", height)
    limit = check_max_grains(max_grains)
    psd = stream.psd
    domain.check_width(2.0 * psd.rmax)
    done = run(
        spec, stream.take, domain=domain, length=None, rmin=psd.rmin, rmax=psd.rmax,
        radii=psd.ppf(_QUANTILES), height=height, max_grains=limit,
        cell_width=cell_width, progress=progress, paths=paths,
    )  # fmt: skip
    return done.packing(domain, height, psd, stream.seed), done


def _sequence(
    spec: Spec,
    domain: Domain,
    columns: Callable[[float], tuple[np.ndarray, ...]],
    *,
    height: float,
    max_grains: int | None,
    cell_width: float | None,
    progress: Progress | None,
    paths: bool,
) -> tuple[Packing, Run]:
    """Deposit the sequence ``columns(width)`` checks and returns (the radii second to
    last)."""
    height = check_positive("height", height)
    limit = check_max_grains(max_grains)
    checked = columns(domain.width)
    rs = checked[-2]
    rmax = float(rs.max())
    domain.check_width(2.0 * rmax)

    def source(start: int, count: int) -> tuple[np.ndarray, ...]:
        return tuple(c[start : start + count] for c in checked)

    done = run(
        spec, source, domain=domain, length=rs.size, rmin=float(rs.min()), rmax=rmax,
        radii=rs, height=height, max_grains=limit,
        cell_width=cell_width, progress=progress, paths=paths,
    )  # fmt: skip
    return done.packing(domain, height, None, None), done


def deposit_stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None = None,
    cell_width: float | None = None,
    progress: Progress | None = None,
) -> Packing:
    """Deposit a particle stream on its domain until a grain ends above ``height``.

    Parameters
    ----------
    stream : ParticleStream
        The particles, their PSD and the domain: a strip (disks, its width and side
        boundary) or a box (spheres, with a PSD weighted for spheres).
    height : float
        Target height: the first grain whose centre ends above it is the last one.
    max_grains : int, optional
        Stop after this many grains.
    cell_width : float, optional
        Neighbour-grid cell width (at least the largest diameter, which is the default);
        it changes only the speed, never the pack.
    progress : callable, optional
        Called with the number of grains deposited so far after every block of 4096.
    """
    return _stream(
        stream, height=height, max_grains=max_grains, cell_width=cell_width,
        progress=progress, paths=False,
    )[0]  # fmt: skip


def trace_stream(
    stream: ParticleStream,
    *,
    height: float,
    max_grains: int | None = None,
    progress: Progress | None = None,
) -> tuple[Packing, Paths]:
    """Deposit a stream as `deposit_stream` does and return the path of every grain.

    The pack is the one `deposit_stream` builds, bit for bit; the paths are the exact
    falls, arcs (and, for spheres, settles) of each grain (`porepack.paths`,
    docs/films.md).

    Examples
    --------
    >>> import porepack
    >>> from porepack.domain import Strip
    >>> psd = porepack.psd.make_psd("weighted-normal", 1.0, 0.2)
    >>> stream = porepack.ParticleStream(seed=1, psd=psd, domain=Strip(12.0))
    >>> pack, paths = trace_stream(stream, height=3.0)
    >>> paths.n == pack.n, bool((paths.last(4) == [pack.x[4], pack.y[4]]).all())
    (True, True)
    """
    packing, done = _stream(
        stream, height=height, max_grains=max_grains, cell_width=None, progress=progress,
        paths=True,
    )  # fmt: skip
    return packing, done.paths(packing)


def _check_dim(dim: object) -> int:
    if isinstance(dim, bool) or dim not in SPECS:
        raise InputError(f"dim must be 2 (disks) or 3 (spheres) (got {dim!r})")
    return int(dim)  # type: ignore[call-overload]


def simulate(
    *,
    mu: float,
    sigma: float,
    width: float,
    height: float,
    seed: int = 0,
    boundary: str = "periodic",
    max_grains: int | None = None,
    law: str = "weighted-normal",
    dim: int = 2,
) -> Packing:
    """Deposit the stream of ``seed`` with radii from the PSD ``law(mu, sigma)``.

    ``dim=2`` deposits disks on a strip of the given width; ``dim=3`` deposits spheres in
    the periodic box of side ``width``, with the PSD weighted for spheres (``1/r^3``).

    Examples
    --------
    >>> import porepack
    >>> p = porepack.simulate(mu=30, sigma=6, width=4000, height=600, seed=1)
    >>> p.stop, bool(p.y[-1] > 600), bool(p.y[:-1].max() <= 600)
    ('height', True, True)
    >>> s = porepack.simulate(mu=1, sigma=0.2, width=12, height=8, seed=1, dim=3)
    >>> s.dim, s.support.shape[1], bool(s.z[-1] > 8)
    (3, 3, True)
    """
    psd = make_psd(law, mu, sigma, weight_exponent=_check_dim(dim))
    return simulate_psd(
        psd,
        width=width,
        height=height,
        seed=seed,
        boundary=boundary,
        max_grains=max_grains,
        dim=dim,
    )


def simulate_psd(
    psd: PSD,
    *,
    width: float,
    height: float,
    seed: int = 0,
    boundary: str = "periodic",
    max_grains: int | None = None,
    progress: Progress | None = None,
    dim: int = 2,
) -> Packing:
    """Deposit the stream of ``seed`` with radii from a given PSD object.

    Like `simulate`, for any `porepack.psd.PSD`, e.g. a measured sieve table
    (`porepack.io.sieve.read_sieve_csv`). With ``dim=3`` the PSD must be weighted for
    spheres (``weight_exponent=3``) and the box is periodic.

    Examples
    --------
    >>> from porepack.psd import SievePSD
    >>> psd = SievePSD((0.5, 1.0, 2.0), (0.4, 0.6), unit="mm")
    >>> p = simulate_psd(psd, width=8.0, height=3.0, seed=1)
    >>> p.stop, p.psd is psd
    ('height', True)
    """
    width = check_positive("width", width)
    domain = SPECS[_check_dim(dim)].domain(width, boundary)
    stream = ParticleStream(seed=check_seed(seed), psd=psd, domain=domain)
    return deposit_stream(stream, height=height, max_grains=max_grains, progress=progress)


def deposit_sequence(
    x: np.ndarray,
    r: np.ndarray,
    tie: np.ndarray | None = None,
    *,
    width: float,
    height: float,
    boundary: str = "periodic",
    max_grains: int | None = None,
    cell_width: float | None = None,
    progress: Progress | None = None,
) -> Packing:
    """Deposit a given sequence of drop positions ``x`` and radii ``r`` on a strip.

    Deposition ends at the first disk above ``height``, after ``max_grains`` disks, or when
    the sequence runs out (``stop == "stream_end"``). ``tie`` (+1 or -1 per disk, +1 by
    default) is the roll direction of a disk that lands exactly on top of another.

    Examples
    --------
    >>> import numpy as np
    >>> p = deposit_sequence(np.array([10.0, 10.5]), np.array([1.0, 1.0]), width=40, height=9)
    >>> p.stop, p.y.tolist()
    ('stream_end', [1.0, 1.0])
    """
    strip = DISKS.domain(check_positive("width", width), boundary)
    return _sequence(
        DISKS, strip, lambda w: check_sequence(x, r, tie, width=w), height=height,
        max_grains=max_grains, cell_width=cell_width, progress=progress, paths=False,
    )[0]  # fmt: skip


def trace_sequence(
    x: np.ndarray,
    r: np.ndarray,
    tie: np.ndarray | None = None,
    *,
    width: float,
    height: float,
    boundary: str = "periodic",
    max_grains: int | None = None,
) -> tuple[Packing, Paths]:
    """Deposit a given sequence as `deposit_sequence` does and return every grain's path.

    Examples
    --------
    >>> import numpy as np
    >>> p, paths = trace_sequence(np.array([10.0, 11.0]), np.ones(2), width=40, height=9)
    >>> paths.kind.tolist(), paths.last(1).tolist() == [p.x[1], p.y[1]]
    ([0, 0, 1], True)
    """
    strip = DISKS.domain(check_positive("width", width), boundary)
    packing, done = _sequence(
        DISKS, strip, lambda w: check_sequence(x, r, tie, width=w), height=height,
        max_grains=max_grains, cell_width=None, progress=None, paths=True,
    )  # fmt: skip
    return packing, done.paths(packing)


def deposit_sphere_sequence(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    theta: np.ndarray | None = None,
    *,
    width: float,
    height: float,
    max_grains: int | None = None,
    cell_width: float | None = None,
    progress: Progress | None = None,
) -> Packing:
    """Deposit a given sequence of drop points ``(x, y)`` and radii ``r`` in a box.

    Deposition ends at the first sphere above ``height``, after ``max_grains`` spheres, or
    when the sequence runs out (``stop == "stream_end"``). ``theta`` (radians, 0 by
    default) is the direction in which a sphere that lands exactly on top of another, or
    on the top of a groove, leaves that balance.

    Examples
    --------
    >>> import numpy as np
    >>> p = deposit_sphere_sequence(np.array([4.0]), np.array([4.0]), np.array([1.0]),
    ...                             width=10.0, height=5.0)
    >>> p.stop, p.z.tolist(), p.support.tolist()
    ('stream_end', [1.0], [[-1, -3, -3]])
    """
    box = SPHERES.domain(check_positive("width", width), "periodic")
    return _sequence(
        SPHERES, box, lambda w: check_sphere_sequence(x, y, r, theta, width=w),
        height=height, max_grains=max_grains, cell_width=cell_width, progress=progress,
        paths=False,
    )[0]  # fmt: skip


def trace_sphere_sequence(
    x: np.ndarray,
    y: np.ndarray,
    r: np.ndarray,
    theta: np.ndarray | None = None,
    *,
    width: float,
    height: float,
    max_grains: int | None = None,
) -> tuple[Packing, Paths]:
    """Deposit a given sequence as `deposit_sphere_sequence` does and return every path."""
    box = SPHERES.domain(check_positive("width", width), "periodic")
    packing, done = _sequence(
        SPHERES, box, lambda w: check_sphere_sequence(x, y, r, theta, width=w),
        height=height, max_grains=max_grains, cell_width=None, progress=None, paths=True,
    )  # fmt: skip
    return packing, done.paths(packing)
