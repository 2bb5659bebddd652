"""The serpenoid wave's checked inputs and kernels, shared by the serpenoid and the fit.

Private to :mod:`wptskin.posture`: the validation of the wave's parameters, times and
segment lengths, and the two kernels both :mod:`wptskin.posture.serpenoid` and
:mod:`wptskin.posture.fitting` evaluate: the arcs' turning angles (:func:`arc_angles`)
and the serpenoid's points as complex numbers (:func:`serpenoid_xy`, the Jacobi-Anger
series of :func:`wptskin.posture.serpenoid_points`).
"""

from __future__ import annotations

import numpy as np
from scipy import special

from wptskin import _validate
from wptskin.errors import InputError

__all__ = ["finite_array", "finite_number", "wave_parameters", "positive_lengths",
           "arc_angles", "serpenoid_xy"]


# --- validation helpers -------------------------------------------------------------------

def finite_array(value, name: str) -> np.ndarray:
    """``value`` as a float array, checked finite (``name`` for the message)."""
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise InputError(f"`{name}` must contain only finite numbers; got {arr.tolist()}.")
    return arr


def finite_number(value, name: str, unit: str) -> float:
    """``value`` as a finite float, a scalar in ``unit`` (``name`` for the message)."""
    arr = np.asarray(value, dtype=float) if not isinstance(value, str) else None
    if arr is None or arr.ndim or not np.isfinite(arr):
        raise InputError(f"`{name}` must be a finite number [{unit}]; got {value!r}.")
    return float(arr)


def wave_parameters(alpha0, quarter_length, omega) -> tuple[float, float, float]:
    """The serpenoid's parameters checked: alpha0 [rad], l [m] > 0, omega [rad/s]."""
    return (finite_number(alpha0, "alpha0", "rad"),
            _validate.positive(quarter_length, "quarter_length"),
            finite_number(omega, "omega", "rad/s"))


def positive_lengths(value, name: str = "lengths", batch: bool = False) -> np.ndarray:
    """Segment lengths [m], positive and finite, shape (N,) or with ``batch`` (D, N)."""
    arr = np.array(value, dtype=float)
    ok_ndim = arr.ndim in ((1, 2) if batch else (1,))
    if not ok_ndim or arr.shape[-1] < 1:
        shape = "(N,) or (D, N)" if batch else "(N,)"
        raise InputError(f"`{name}` must have shape {shape} (segment lengths [m]); got shape "
                         f"{arr.shape}.")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise InputError(f"`{name}` must be positive segment lengths [m]; got "
                         f"{arr.tolist()} m.")
    return arr


# --- kernels ------------------------------------------------------------------------------

def arc_angles(phase, lengths, alpha0: float, quarter: float) -> np.ndarray:
    """theta_i for phase (..., 1) broadcast against lengths (..., N)."""
    mid = np.cumsum(lengths, axis=-1) - lengths / 2
    c = np.pi / (2 * quarter)
    return 2 * alpha0 * np.sin(c * lengths / 2) * np.sin(phase - c * mid)


def _bessel_order(alpha0: float) -> int:
    """Truncation of the Jacobi-Anger series: |J_n(alpha0)| < 1e-20 beyond it."""
    return int(np.ceil(np.e * abs(alpha0) / 2)) + 25


def serpenoid_xy(phase, s, alpha0: float, quarter: float, frame: str) -> np.ndarray:
    """Complex x + i y of the serpenoid at s (...), phase broadcastable to s; complex (...)."""
    c = np.pi / (2 * quarter)
    m = _bessel_order(alpha0)
    n = np.concatenate([np.arange(-m, 0), np.arange(1, m + 1)])
    coef = (1j ** n) * special.jv(n, alpha0) / (1j * n * c)
    phase = np.asarray(phase, dtype=float)
    s = np.asarray(s, dtype=float)
    psi0 = phase[..., None]
    psi = (phase - c * s)[..., None]
    z = special.jv(0, alpha0) * s + np.sum(coef * (np.exp(1j * n * psi0)
                                                   - np.exp(1j * n * psi)), axis=-1)
    if frame == "head":
        z = z * np.exp(-1j * alpha0 * np.cos(phase))
    return z
