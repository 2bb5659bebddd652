"""The variable-length arc-shaped joint model: motor displacements <-> arcs.

The robot of Kanada et al. [1]_ is a chain of N circular arcs (segments) of centreline
lengths L_i and arc angles theta_i, i = 1..N from the head. Segment i lies between joint
units i-1 and i (the head end of the rack gears, where both racks are fixed to the first
link, plays the part of "unit 0"); units 1..N-1 are repositionable and carry motors 2i-1
(left rack) and 2i (right rack); unit N is the fixed unit at the rear, whose single motor
drives both racks together, modelled as motors 2N-1 and 2N with d_{2N-1} = d_{2N}. A motor
displacement d_k [m] is the rack length the motor has moved from the initial straight
configuration with evenly spaced units (every rack piece L_all / N long).

Conventions of this module (see Notes of each function for the equations):

- Arrays of displacements have the paper's d_1..d_{2N} along their last axis, so
  ``d[..., 2*i - 2]`` is d_{2i-1} (left motor of unit i) and ``d[..., 2*i - 1]`` is d_{2i}
  (right motor); arrays of lengths and angles have segment 1..N along their last axis.
  Every function works on any leading shape (a time series ``(T, 2N)`` for example).
- theta_i > 0 when the left sideline is the longer one. Taking "left" as the robot's left
  when it faces its direction of travel (towards the head), theta_i > 0 turns the
  centreline counter-clockwise when it is followed from the head to the tail, which is the
  sign of :class:`wptskin.posture.ArcChain`'s angles: ``ArcChain(L, theta)`` draws the
  model's shape directly.

References
----------
.. [1] A. Kanada, R. Takahashi, K. Hayashi et al., "Joint-repositionable Inner-wireless
   Planar Snake Robot", IEEE Robotics and Automation Letters, 2025, section "Modeling and
   Control", eqs. (definition), (d_to_l), (d_to_Ltheta), (Ltheta_to_d).

Examples
--------
>>> import numpy as np
>>> d = np.array([0.01, 0.01, 0.0, 0.0])   # unit 1's motors turn together: a bend
>>> lengths, angles = arcs_from_displacements(d, width=0.05, total_length=0.6)
>>> lengths.tolist()
[0.3, 0.3]
>>> np.round(angles, 12).tolist()
[-0.4, 0.4]
>>> np.allclose(displacements_from_arcs(lengths, angles, 0.05, 0.6), d, rtol=1e-12)
True
"""

from __future__ import annotations

import warnings

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError, WptskinWarning

__all__ = [
    "LENGTH_RTOL",
    "arcs_from_displacements",
    "displacements_from_arcs",
    "sidelines",
    "sidelines_from_arcs",
    "arcs_from_sidelines",
]

#: Relative tolerance (of L_all) of the constant-total-length checks: sum(L_i) = L_all
#: and d_{2N-1} = d_{2N} [dimensionless].
LENGTH_RTOL = 1e-9


# --- kernels: no validation, any leading shape --------------------------------------------

def _previous(x: np.ndarray) -> np.ndarray:
    """Shift x by one along the last axis, with 0 in front (the d_{-1} = d_0 = 0 rule)."""
    out = np.zeros_like(x)
    out[..., 1:] = x[..., :-1]
    return out


def _sidelines(d: np.ndarray, total_length: float) -> tuple[np.ndarray, np.ndarray]:
    """l_{2i-1}, l_{2i} (..., N) [m] from d (..., 2N) [m], eq. (d_to_l)."""
    n = d.shape[-1] // 2
    left, right = d[..., 0::2], d[..., 1::2]
    base = total_length / n
    return base + (_previous(left) - left), base - (_previous(right) - right)


def lengths_and_angles(d: np.ndarray, width: float,
                       total_length: float) -> tuple[np.ndarray, np.ndarray]:
    """L_i, theta_i (..., N) from d (..., 2N), eq. (d_to_Ltheta).

    The kernel of :func:`arcs_from_displacements`, unchecked; the obstacle-aided sequences
    (:mod:`wptskin.posture.obstacle`) use it too.
    """
    n = d.shape[-1] // 2
    left, right = d[..., 0::2], d[..., 1::2]
    prev_left, prev_right = _previous(left), _previous(right)
    lengths = (prev_left - prev_right - left + right) / 2 + total_length / n
    angles = (prev_left + prev_right - left - right) / width
    return lengths, angles


def _displacements(lengths: np.ndarray, angles: np.ndarray, width: float,
                   total_length: float) -> np.ndarray:
    """Displacements d (..., 2N) from L_i, theta_i (..., N), eq. (Ltheta_to_d)."""
    n = lengths.shape[-1]
    base = total_length / n
    d = np.empty(lengths.shape[:-1] + (2 * n,))
    d[..., 0::2] = np.cumsum(-lengths - angles * width / 2 + base, axis=-1)
    d[..., 1::2] = np.cumsum(lengths - angles * width / 2 - base, axis=-1)
    return d


# --- validation ---------------------------------------------------------------------------

def _array(value, name: str, what: str) -> np.ndarray:
    arr = np.array(value, dtype=float)
    if arr.ndim < 1 or arr.shape[-1] < 1:
        raise InputError(f"`{name}` must be an array of {what} with at least one entry along "
                         f"its last axis; got shape {arr.shape}.")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"`{name}` must contain only finite numbers; got {arr.tolist()}.")
    return arr


def _displacement_array(d) -> np.ndarray:
    d = _array(d, "d", "motor displacements [m]")
    if d.shape[-1] % 2:
        raise InputError(f"`d` must have an even number 2N of motor displacements along its "
                         f"last axis (d_1..d_2N); got shape {d.shape}.")
    return d


def _check_lengths(lengths: np.ndarray, name: str, source: str = "") -> None:
    if np.any(lengths <= 0):
        bad = lengths[lengths <= 0]
        raise InputError(f"`{name}` must give positive segment lengths L_i{source}; got "
                         f"L_i = {bad.tolist()} m.")


def _check_sidelines(lengths: np.ndarray, angles: np.ndarray, width: float) -> None:
    inner = lengths - np.abs(angles) * width / 2
    if np.any(inner <= 0):
        warnings.warn(f"an inner sideline is not positive (shortest {inner.min():.4g} m): a "
                      f"bend radius L_i/|theta_i| is below half the robot width "
                      f"({width / 2:g} m).", WptskinWarning, stacklevel=3)


# --- checked functions --------------------------------------------------------------------

def sidelines(d, total_length) -> tuple[np.ndarray, np.ndarray]:
    r"""Left and right sideline lengths of every segment from the motor displacements.

    Parameters
    ----------
    d : array_like, shape (..., 2N)
        Motor displacements d_1..d_{2N} [m].
    total_length : float
        L_all, the total centreline length [m].

    Returns
    -------
    left, right : ndarray, shape (..., N)
        l_{2i-1} and l_{2i} [m] of segments i = 1..N.

    Raises
    ------
    InputError
        If ``d`` has an odd length or non-finite entries, or ``total_length`` is not
        positive.

    Notes
    -----
    Eq. (d_to_l) of [1]_:

    .. math:: l_{2i-1} = L_{all}/N + (d_{2i-3} - d_{2i-1}), \quad
              l_{2i} = L_{all}/N - (d_{2i-2} - d_{2i}),

    with :math:`d_{-1} = d_0 = 0` (the racks are fixed to the head). No constraint is
    checked here: the sidelines exist for any d.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    d = _displacement_array(d)
    total_length = _validate.positive(total_length, "total_length")
    return _sidelines(d, total_length)


def arcs_from_sidelines(left, right, width) -> tuple[np.ndarray, np.ndarray]:
    r"""Centreline lengths and arc angles of the segments from their sidelines.

    Parameters
    ----------
    left, right : array_like, shape (..., N)
        Sidelines l_{2i-1} (left) and l_{2i} (right) [m].
    width : float
        Robot width h, the distance between the two sidelines [m].

    Returns
    -------
    lengths, angles : ndarray, shape (..., N)
        L_i [m] and theta_i [rad].

    Notes
    -----
    Eq. (definition) of [1]_: :math:`L_i = (l_{2i-1} + l_{2i})/2`,
    :math:`\theta_i = (l_{2i-1} - l_{2i})/h`.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    left = _array(left, "left", "sideline lengths [m]")
    right = _array(right, "right", "sideline lengths [m]")
    if left.shape != right.shape:
        raise InputError(f"`right` must have the shape of `left` {left.shape}; got shape "
                         f"{right.shape}.")
    width = _validate.positive(width, "width")
    return (left + right) / 2, (left - right) / width


def sidelines_from_arcs(lengths, angles, width) -> tuple[np.ndarray, np.ndarray]:
    """Left and right sidelines of arcs of given centreline lengths and angles.

    Parameters
    ----------
    lengths : array_like, shape (..., N)
        Centreline lengths L_i [m].
    angles : array_like, shape (..., N)
        Arc angles theta_i [rad].
    width : float
        Robot width h [m].

    Returns
    -------
    left, right : ndarray, shape (..., N)
        l_{2i-1} = L_i + theta_i h / 2 and l_{2i} = L_i - theta_i h / 2 [m], the inverse
        of eq. (definition) of [1]_.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    lengths, angles = _arc_arrays(lengths, angles)
    width = _validate.positive(width, "width")
    return lengths + angles * width / 2, lengths - angles * width / 2


def _arc_arrays(lengths, angles) -> tuple[np.ndarray, np.ndarray]:
    lengths = _array(lengths, "lengths", "segment lengths [m]")
    angles = _array(angles, "angles", "arc angles [rad]")
    if angles.shape != lengths.shape:
        raise InputError(f"`angles` must have the shape of `lengths` {lengths.shape}; got "
                         f"shape {angles.shape}.")
    return lengths, angles


def arcs_from_displacements(d, width, total_length) -> tuple[np.ndarray, np.ndarray]:
    r"""Segment lengths L_i and arc angles theta_i from the 2N motor displacements.

    Parameters
    ----------
    d : array_like, shape (..., 2N)
        Motor displacements d_1..d_{2N} [m]; d_{2N-1} = d_{2N} (the fixed rear unit).
    width : float
        Robot width h [m].
    total_length : float
        L_all, the total centreline length [m]; the initial rack pieces are L_all / N.

    Returns
    -------
    lengths : ndarray, shape (..., N)
        Centreline lengths L_i [m], all > 0, summing to ``total_length``.
    angles : ndarray, shape (..., N)
        Arc angles theta_i [rad] (> 0: left sideline longer, see the module notes).

    Raises
    ------
    InputError
        If ``d`` has an odd length or non-finite entries; if d_{2N-1} != d_{2N} (to
        :data:`LENGTH_RTOL` of L_all), which is the condition for a constant total
        length; if some L_i <= 0; if ``width`` or ``total_length`` is not positive.

    Warns
    -----
    WptskinWarning
        If an inner sideline L_i - |theta_i| h / 2 is not positive.

    Notes
    -----
    Eq. (d_to_Ltheta) of [1]_, i = 1..N, with :math:`d_{-1} = d_0 = 0`:

    .. math:: L_i = \frac{d_{2i-3} - d_{2i-2} - d_{2i-1} + d_{2i}}{2} + \frac{L_{all}}{N},
              \quad
              \theta_i = \frac{d_{2i-3} + d_{2i-2} - d_{2i-1} - d_{2i}}{h}.

    The sums telescope: :math:`\sum_i L_i = L_{all} + (d_{2N} - d_{2N-1})/2`, so the
    paper's condition :math:`d_{2N-1} = d_{2N}` is exactly the constant total length;
    and :math:`\sum_i \theta_i = -(d_{2N-1} + d_{2N})/h`: the turn from head to tail
    is set by the fixed rear unit alone.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    d = _displacement_array(d)
    width = _validate.positive(width, "width")
    total_length = _validate.positive(total_length, "total_length")
    gap = d[..., -2] - d[..., -1]
    if np.any(np.abs(gap) > LENGTH_RTOL * total_length):
        worst = float(np.ravel(gap)[np.argmax(np.abs(np.ravel(gap)))])
        raise InputError(f"`d` must have d_2N-1 = d_2N (the fixed rear unit; it keeps the "
                         f"total length at {total_length:g} m); got d_2N-1 - d_2N = "
                         f"{worst:.6g} m.")
    lengths, angles = lengths_and_angles(d, width, total_length)
    _check_lengths(lengths, "d", " (L_i = L_all/N + (d_2i-3 - d_2i-2 - d_2i-1 + d_2i)/2)")
    _check_sidelines(lengths, angles, width)
    return lengths, angles


def displacements_from_arcs(lengths, angles, width, total_length) -> np.ndarray:
    r"""The 2N motor displacements that give segments of lengths L_i and angles theta_i.

    Parameters
    ----------
    lengths : array_like, shape (..., N)
        Centreline lengths L_i [m], all > 0, summing to ``total_length``.
    angles : array_like, shape (..., N)
        Arc angles theta_i [rad].
    width : float
        Robot width h [m].
    total_length : float
        L_all [m].

    Returns
    -------
    d : ndarray, shape (..., 2N)
        Motor displacements d_1..d_{2N} [m]; d_{2N-1} = d_{2N} up to rounding.

    Raises
    ------
    InputError
        If the shapes differ, a length is not positive, the lengths do not sum to
        ``total_length`` (to :data:`LENGTH_RTOL`), or ``width`` is not positive.

    Warns
    -----
    WptskinWarning
        If an inner sideline L_i - |theta_i| h / 2 is not positive.

    Notes
    -----
    Eq. (Ltheta_to_d) of [1]_, i = 1..N:

    .. math:: d_{2i-1} = \sum_{j=1}^{i} \left(-L_j - \frac{\theta_j h}{2}
              + \frac{L_{all}}{N}\right), \quad
              d_{2i} = \sum_{j=1}^{i} \left(L_j - \frac{\theta_j h}{2}
              - \frac{L_{all}}{N}\right).

    It inverts eq. (d_to_Ltheta) exactly (solve eq. (d_to_l) for d_{2i-1}, d_{2i} and
    sum), and :math:`d_{2N-1} - d_{2N} = 2(L_{all} - \sum_j L_j) = 0`.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    lengths, angles = _arc_arrays(lengths, angles)
    width = _validate.positive(width, "width")
    total_length = _validate.positive(total_length, "total_length")
    _check_lengths(lengths, "lengths")
    total = lengths.sum(axis=-1)
    if np.any(np.abs(total - total_length) > LENGTH_RTOL * total_length):
        worst = float(np.ravel(total)[np.argmax(np.abs(np.ravel(total) - total_length))])
        raise InputError(f"`lengths` must sum to the total length {total_length:g} m (the "
                         f"centreline length is constant); got a sum of {worst:.12g} m.")
    _check_sidelines(lengths, angles, width)
    return _displacements(lengths, angles, width, total_length)
