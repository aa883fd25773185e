"""Periodic differences and wraps in the box's horizontal axes, through `porepack.domain`."""

from __future__ import annotations

from numba import njit

from porepack.domain import minimum_image, wrap

__all__ = ["periodic_difference", "periodic_wrap"]


@njit(cache=True, error_model="numpy")
def periodic_difference(d: float, width: float) -> float:
    """Minimum-image difference in a periodic direction (`porepack.domain.minimum_image`)."""
    return minimum_image(d, width, True)


@njit(cache=True, error_model="numpy")
def periodic_wrap(x: float, width: float) -> float:
    """A periodic coordinate wrapped into ``[0, width)`` (`porepack.domain.wrap`)."""
    return wrap(x, width, True)
