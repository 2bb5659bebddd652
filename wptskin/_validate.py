"""Central validators: one message template for every bad value.

Each validator takes the value and its ``name`` and returns the value in the form the
package uses (float, ndarray), or raises :class:`~wptskin.errors.InputError` with the
message "`name` must be <requirement>; got <value>." Units, where they apply, are
converted first with :func:`wptskin.units.to_si`; the requirement then speaks of SI units.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from wptskin.errors import InputError
from wptskin.units import SI_UNITS, to_si

__all__ = ["positive", "non_negative", "at_least", "positive_values", "non_negative_values",
           "finite_values", "finite_array", "vector3", "unit_vector", "one_of", "count",
           "frequencies"]


def _unit(dimension: str) -> str:
    unit = SI_UNITS[dimension]
    return "" if unit == "dimensionless" else f" {unit}"


def positive(value, name: str, dimension: str = "length") -> float:
    """Return ``value`` in SI as a float, requiring a finite value > 0."""
    x = to_si(value, dimension, name)
    if not np.isscalar(x) or not np.isfinite(x) or x <= 0:
        raise InputError(f"`{name}` must be a positive {dimension}; got {x!r}{_unit(dimension)}.")
    return float(x)


def non_negative(value, name: str, dimension: str = "length") -> float:
    """Return ``value`` in SI as a float, requiring a finite value >= 0."""
    x = to_si(value, dimension, name)
    if not np.isscalar(x) or not np.isfinite(x) or x < 0:
        raise InputError(
            f"`{name}` must be a non-negative {dimension}; got {x!r}{_unit(dimension)}.")
    return float(x)


def at_least(value, minimum: float, name: str, dimension: str = "dimensionless",
             why: str = "") -> float:
    """Return ``value`` in SI as a float, requiring a finite value >= ``minimum``."""
    x = to_si(value, dimension, name)
    if not np.isscalar(x) or not np.isfinite(x) or x < minimum:
        reason = f" ({why})" if why else ""
        raise InputError(f"`{name}` must be at least {minimum:g}{_unit(dimension)}{reason}; "
                         f"got {x!r}{_unit(dimension)}.")
    return float(x)


def _bracketed(dimension: str) -> str:
    unit = SI_UNITS[dimension]
    return "[1]" if unit == "dimensionless" else f"[{unit}]"


def positive_values(value, name: str, dimension: str = "length"):
    """Return ``value`` in SI as a float or a float array of its shape, all finite and > 0.

    The array form of :func:`positive`: a number stays a float, an array keeps its shape
    (for broadcasting against other arrays).
    """
    x = to_si(value, dimension, name)
    if not np.all(np.isfinite(x)) or np.any(x <= 0):
        raise InputError(f"`{name}` must be finite and positive {_bracketed(dimension)}; "
                         f"got {x!r}.")
    return x


def non_negative_values(value, name: str, dimension: str = "length"):
    """Return ``value`` in SI as a float or a float array of its shape, all finite and >= 0."""
    x = to_si(value, dimension, name)
    if not np.all(np.isfinite(x)) or np.any(x < 0):
        raise InputError(f"`{name}` must be finite and non-negative {_bracketed(dimension)}; "
                         f"got {x!r}.")
    return x


def finite_values(value, name: str, dimension: str = "length"):
    """Return ``value`` in SI as a float or a float array of its shape, all finite."""
    x = to_si(value, dimension, name)
    if not np.all(np.isfinite(x)):
        raise InputError(f"`{name}` must be finite {_bracketed(dimension)}; got {x!r}.")
    return x


def finite_array(value, name: str, shape_doc: str, ndim: int, last: int | None = None,
                 dimension: str = "length") -> np.ndarray:
    """Return ``value`` in SI as a float array of ``ndim`` dimensions, all finite.

    ``last`` fixes the size of the last axis; ``shape_doc`` describes the expected shape
    in the error message, for example ``"(n, 3)"``.
    """
    arr = np.array(to_si(value, dimension, name), dtype=float)
    if arr.ndim != ndim or (last is not None and arr.shape[-1] != last):
        raise InputError(f"`{name}` must have shape {shape_doc}; got shape {arr.shape}.")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"`{name}` must contain only finite numbers; got {arr.tolist()}.")
    return arr


def vector3(value, name: str, dimension: str = "length") -> np.ndarray:
    """Return ``value`` as a finite float array of shape (3,) in SI."""
    return finite_array(value, name, "(3,)", 1, 3, dimension)


def unit_vector(value, name: str) -> np.ndarray:
    """Return ``value`` normalised to length 1, requiring a finite non-zero 3-vector."""
    v = vector3(value, name, "dimensionless")
    norm = np.linalg.norm(v)
    if norm == 0:
        raise InputError(f"`{name}` must be a non-zero 3-vector; got {v.tolist()}.")
    return v / norm


def one_of(value, allowed: Iterable[str], name: str) -> str:
    """Return ``value`` if it is one of the strings in ``allowed``."""
    allowed = tuple(allowed)
    if value not in allowed:
        raise InputError(f"`{name}` must be one of {', '.join(map(repr, allowed))}; "
                         f"got {value!r}.")
    return value


def count(value, name: str, minimum: int = 1) -> int:
    """Return ``value`` as an int, requiring a whole number >= ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise InputError(f"`{name}` must be a whole number of at least {minimum}; "
                         f"got {value!r}.")
    return int(value)


def frequencies(value, name: str = "frequency", positive: bool = False) -> np.ndarray:
    """Return frequencies [Hz] as a float array of the value's shape, finite and >= 0.

    With ``positive`` they must be > 0 (no DC).
    """
    freq = np.asarray(to_si(value, "frequency", name), dtype=float)
    low = np.any(freq <= 0) if positive else np.any(freq < 0)
    if not np.all(np.isfinite(freq)) or low:
        kind = "positive" if positive else "non-negative"
        raise InputError(f"`{name}` must be {kind} frequencies; got {freq.tolist()} Hz.")
    return freq
