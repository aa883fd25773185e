"""Checks of scalar arguments shared by the package: one message for one mistake."""

from __future__ import annotations

import math

import numpy as np

from porepack.errors import InputError

__all__ = [
    "NO_LIMIT",
    "check_integer",
    "check_max_grains",
    "check_number",
    "check_positive",
    "check_seed",
    "check_sequence",
    "check_sphere_sequence",
]

#: The grain limit that stands for "no limit" (grain indices are 32-bit in the kernels).
NO_LIMIT = int(np.iinfo(np.int32).max) - 1


def check_number(name: str, value: object) -> float:
    """``value`` as a float, or `InputError` unless it is a real number (not a bool).

    NaN and inf pass; `check_positive` is the check for a finite positive number.

    Examples
    --------
    >>> check_number("dt", 2)
    2.0
    """
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(f"{name} must be a number (got {value!r})")
    return float(value)


def check_integer(name: str, value: object, *, low: int) -> int:
    """``value`` as an int, or `InputError` unless it is an integer >= ``low``.

    Examples
    --------
    >>> check_integer("repeats", 3, low=1)
    3
    """
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise InputError(f"{name} must be an integer >= {low} (got {value!r})")
    if value < low:
        raise InputError(f"{name} must be at least {low} (got {value})")
    return int(value)


def check_positive(name: str, value: object) -> float:
    """``value`` as a float, or `InputError` unless it is a finite number > 0.

    Examples
    --------
    >>> check_positive("height", 3)
    3.0
    """
    v = check_number(name, value)
    if not math.isfinite(v):
        raise InputError(f"{name} must be finite (got {v!r}); give a positive number")
    if v <= 0:
        raise InputError(f"{name} must be positive (got {v:g}); give a number > 0")
    return v


def check_max_grains(max_grains: object) -> int:
    """The grain limit: ``max_grains`` as an int >= 1, or `NO_LIMIT` for None."""
    if max_grains is None:
        return NO_LIMIT
    if isinstance(max_grains, bool) or not isinstance(max_grains, int | np.integer):
        raise InputError(f"max_grains must be a positive integer or None (got {max_grains!r})")
    max_grains = check_integer("max_grains", max_grains, low=1)
    if max_grains > NO_LIMIT:
        raise InputError(f"max_grains must be at most {NO_LIMIT} (got {max_grains})")
    return int(max_grains)


def check_seed(seed: object) -> int:
    """``seed`` as a non-negative int, or `InputError`.

    Examples
    --------
    >>> check_seed(7)
    7
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer):
        raise InputError(f"seed must be a non-negative integer (got {seed!r})")
    if seed < 0:
        raise InputError(f"seed must be a non-negative integer (got {seed}); use seed >= 0")
    return int(seed)


def check_sequence(
    x: object, r: object, tie: object = None, *, width: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A given particle sequence as contiguous arrays ``(x, r, tie)``, or `InputError`.

    ``x`` and ``r`` must be non-empty 1-D arrays of one length of finite numbers, every
    radius positive and every drop position in ``[0, width)``; ``tie`` holds +1 or -1 per
    disk (+1 for each when None). The message names the first offending disk.

    Examples
    --------
    >>> x, r, tie = check_sequence([1.0, 2.5], [0.5, 0.5], width=10.0)
    >>> x.tolist(), tie.tolist()
    ([1.0, 2.5], [1, 1])
    """
    try:
        xs = np.ascontiguousarray(x, dtype=np.float64)
        rs = np.ascontiguousarray(r, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"x and r must be arrays of real numbers ({exc})") from None
    if xs.ndim != 1 or rs.shape != xs.shape:
        raise InputError(f"x and r must be 1-D arrays of one length (got {xs.shape}, {rs.shape})")
    if xs.size == 0:
        raise InputError("the sequence is empty; give at least one disk")
    if tie is None:
        ties = np.ones(xs.size, dtype=np.int8)
    else:
        ties = np.ascontiguousarray(tie)
        if ties.shape != xs.shape or not np.isin(ties, (-1, 1)).all():
            raise InputError("tie must hold +1 or -1 for every disk")
        ties = ties.astype(np.int8)
    bad = np.flatnonzero(~np.isfinite(xs) | ~np.isfinite(rs))
    if bad.size:
        raise InputError(f"disk {bad[0]} has a non-finite x or r ({xs[bad[0]]}, {rs[bad[0]]})")
    bad = np.flatnonzero(rs <= 0)
    if bad.size:
        raise InputError(f"disk {bad[0]} has radius {rs[bad[0]]:g}; radii must be positive")
    bad = np.flatnonzero((xs < 0) | (xs >= width))
    if bad.size:
        raise InputError(
            f"disk {bad[0]} is dropped at x={xs[bad[0]]:g}, outside [0, {width:g}); "
            "give drop positions inside the strip"
        )
    return xs, rs, ties


def check_sphere_sequence(
    x: object, y: object, r: object, theta: object = None, *, width: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A given sphere sequence as contiguous arrays ``(x, y, r, theta)``, or `InputError`.

    ``x``, ``y`` and ``r`` must be non-empty 1-D arrays of one length of finite numbers,
    every radius positive and every drop point in ``[0, width)^2``; ``theta`` holds the
    tie-break direction of each sphere in radians (0, the +x direction, when None). The
    message names the first offending sphere.

    Examples
    --------
    >>> x, y, r, theta = check_sphere_sequence([1.0], [2.0], [0.5], width=10.0)
    >>> y.tolist(), theta.tolist()
    ([2.0], [0.0])
    """
    try:
        xs, ys, rs = (np.ascontiguousarray(a, dtype=np.float64) for a in (x, y, r))
        ths = None if theta is None else np.ascontiguousarray(theta, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"x, y, r and theta must be arrays of real numbers ({exc})") from None
    if xs.ndim != 1 or ys.shape != xs.shape or rs.shape != xs.shape:
        raise InputError(
            f"x, y and r must be 1-D arrays of one length (got {xs.shape}, {ys.shape}, {rs.shape})"
        )
    if xs.size == 0:
        raise InputError("the sequence is empty; give at least one sphere")
    if ths is None:
        ths = np.zeros(xs.size)
    elif ths.shape != xs.shape:
        raise InputError(f"theta must have one direction per sphere (got shape {ths.shape})")
    bad = np.flatnonzero(~(np.isfinite(xs) & np.isfinite(ys) & np.isfinite(rs)))
    if bad.size:
        i = bad[0]
        raise InputError(f"sphere {i} has a non-finite x, y or r ({xs[i]}, {ys[i]}, {rs[i]})")
    bad = np.flatnonzero(~np.isfinite(ths))
    if bad.size:
        raise InputError(f"sphere {bad[0]} has a non-finite tie direction {ths[bad[0]]}")
    bad = np.flatnonzero(rs <= 0)
    if bad.size:
        raise InputError(f"sphere {bad[0]} has radius {rs[bad[0]]:g}; radii must be positive")
    bad = np.flatnonzero((xs < 0) | (xs >= width) | (ys < 0) | (ys >= width))
    if bad.size:
        i = bad[0]
        raise InputError(
            f"sphere {i} is dropped at (x, y) = ({xs[i]:g}, {ys[i]:g}), outside "
            f"[0, {width:g})^2; give drop points inside the box"
        )
    return xs, ys, rs, ths
