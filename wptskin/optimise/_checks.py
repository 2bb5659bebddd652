"""Argument checks shared by the optimiser's modules (finite numbers, seeds)."""

from __future__ import annotations

import numpy as np

from wptskin.errors import InputError

__all__ = ["finite_float", "checked_seed"]


def finite_float(value, what: str) -> float:
    """``value`` as a float; InputError naming ``what`` unless a finite real number."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(f"{what} must be a finite number; got {value!r}.")
    if not np.isfinite(value):
        raise InputError(f"{what} must be a finite number; got {value!r}.")
    return float(value)


def checked_seed(seed) -> int:
    """``seed`` as an int; InputError unless a non-negative whole number."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InputError(f"`seed` must be a non-negative whole number; got {seed!r}.")
    return int(seed)
