"""Exceptions raised by porepack for bad input and failed depositions."""

from __future__ import annotations

__all__ = ["DepositionError", "InputError"]


class InputError(ValueError):
    """An input value or file violates a documented constraint.

    The message names the offending input, the constraint and the fix, in one line,
    so the command line can print it as it is.
    """


class DepositionError(RuntimeError):
    """The deposition kernel could not settle a disk (a bug, never expected)."""
