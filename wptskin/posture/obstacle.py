r"""Obstacle-aided locomotion: a held shape that travels from the front to the rear.

Kanada et al. [1]_ hold the shape of a section of the body and move it rearward along the
trunk; an obstacle pressing on the held shape then pushes the robot forward. The shape of
the section between joint units j and k (j < k) is kept when the left motors of units
j..k all turn at one velocity and the right motors all at another, eq.
(obstacle-aided_locomotion):

.. math:: \dot d_{2j-1} = \dot d_{2j+1} = \dots = \dot d_{2k-1}, \qquad
          \dot d_{2j} = \dot d_{2j+2} = \dots = \dot d_{2k}.

Index subtlety: by eq. (d_to_Ltheta), segment i depends on the motors of units i-1 and
i, so these velocities fix segments j+1..k (the k - j segments *between* units j and k).
Segment j, in front of unit j, also depends on unit j-1 and changes. The paper's text
says "the shape from the j-th to the k-th segment"; the equations hold segments j+1..k,
and this module follows the equations. In 0-based Python indices the held segments are
``lengths[j:k]``, with j and k the paper's unit numbers.

This module takes :math:`\dot d_{2i-1} = -v`, :math:`\dot d_{2i} = +v` for the held
units and every other motor still (:func:`obstacle_velocities`). Then the held units
slide rearward at v along the body: the segment in front, j, lengthens at v and the one
behind, k+1, shortens at v, both keeping their angles (their curvature changes); the total
length is unchanged. The fixed rear unit N cannot slide, so k <= N - 1.

When the held units reach the rear (segment k+1 down to ``min_length``), they are reset
to the front. The paper gives no equation for the reset ("the units can advance along the
robot's shape"); here the motors run at constant velocity from the rear configuration back
to the initial one over ``reset_duration`` (linear in d, which is linear in (L, theta), so
the total length stays constant and every L_i stays positive), or jump back when
``reset_duration`` is 0.

References
----------
.. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot", IEEE
   Robotics and Automation Letters, 2025, section "Joint-position-based Obstacle-aided
   Locomotion", eq. (obstacle-aided_locomotion).

Examples
--------
>>> import numpy as np
>>> seq = obstacle_sequence([0.1, 0.2, 0.3], [0.0, 1.0, 0.0], held=(1, 2), speed=0.01,
...                         duration=10.0, dt=1.0, width=0.05, total_length=0.6)
>>> np.round(seq.lengths[[0, 5]], 12).tolist()
[[0.1, 0.2, 0.3], [0.15, 0.2, 0.25]]
>>> bool(np.allclose(seq.angles, [0.0, 1.0, 0.0]))
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError
from wptskin.posture.arc_model import displacements_from_arcs, lengths_and_angles
from wptskin.posture.backbone import ArcChain

__all__ = ["obstacle_velocities", "obstacle_sequence", "ObstacleSequence"]


def _held(held, n: int) -> tuple[int, int]:
    try:
        j, k = (int(v) if isinstance(v, (int, np.integer)) and not isinstance(v, bool)
                else None for v in held)
    except (TypeError, ValueError):
        j = k = None
    if j is None or k is None or not 1 <= j < k <= n - 1:
        raise InputError(f"`held` must be the paper's joint units (j, k) with 1 <= j < k <= "
                         f"N - 1 = {n - 1} (the rear unit N is fixed; segments "
                         f"j+1..k are held); got {held!r}.")
    return j, k


def _speed(value) -> float:
    v = np.asarray(value, dtype=float) if not isinstance(value, str) else np.array(np.nan)
    if v.ndim or not np.isfinite(v) or v <= 0:
        raise InputError(f"`speed` must be a positive speed [m/s]; got {value!r}.")
    return float(v)


def obstacle_velocities(n_segments: int, held, speed) -> np.ndarray:
    r"""Motor velocities that slide a held section rearward, eq. (obstacle-aided_locomotion).

    Parameters
    ----------
    n_segments : int
        N, the number of segments (joint units), >= 3.
    held : tuple of int
        (j, k), the paper's joint units bounding the held section, 1 <= j < k <= N - 1;
        the held segments are ``lengths[j:k]`` (0-based), the paper's j+1..k.
    speed : float
        v, the speed of the held units rearward along the body [m/s], > 0.

    Returns
    -------
    ndarray, shape (2N,)
        :math:`\dot d_1 .. \dot d_{2N}` [m/s]: -v on the left motors 2i-1 and +v on the
        right motors 2i of units i = j..k, 0 elsewhere.

    Examples
    --------
    >>> obstacle_velocities(3, (1, 2), 0.01).tolist()
    [-0.01, 0.01, -0.01, 0.01, 0.0, 0.0]
    """
    n = _validate.count(n_segments, "n_segments", minimum=3)
    j, k = _held(held, n)
    v = _speed(speed)
    rate = np.zeros(2 * n)
    rate[2 * j - 2:2 * k:2] = -v        # d_{2i-1}, i = j..k
    rate[2 * j - 1:2 * k:2] = v         # d_{2i}
    return rate


@dataclass(frozen=True, eq=False, kw_only=True)
class ObstacleSequence:
    """Time history of obstacle-aided locomotion.

    Attributes
    ----------
    times : ndarray, shape (T,)
        Sample times [s].
    lengths : ndarray, shape (T, N)
        Segment lengths L_i [m].
    angles : ndarray, shape (T, N)
        Arc angles theta_i [rad].
    d : ndarray, shape (T, 2N)
        Motor displacements d_1..d_{2N} [m].
    cycle : ndarray of int, shape (T,)
        Number of resets before each sample.
    resetting : ndarray of bool, shape (T,)
        Whether the units are being reset (always False for an instantaneous reset).
    held : tuple of int
        The paper's (j, k); the held segments are ``lengths[:, j:k]``.
    travel_time : float
        Time the held section takes to travel to the rear [s].
    reset_duration : float
        Time a reset takes [s].
    """

    times: np.ndarray
    lengths: np.ndarray
    angles: np.ndarray
    d: np.ndarray
    cycle: np.ndarray
    resetting: np.ndarray
    held: tuple
    travel_time: float
    reset_duration: float

    @property
    def joints(self) -> np.ndarray:
        """Arc length of the head, the joint units and the tail, (T, N+1) [m]."""
        out = np.zeros((self.lengths.shape[0], self.lengths.shape[1] + 1))
        out[:, 1:] = np.cumsum(self.lengths, axis=1)
        return out

    @property
    def reset_times(self) -> np.ndarray:
        """Times at which a reset starts [s]."""
        period = self.travel_time + self.reset_duration
        count = int(self.cycle[-1]) + (1 if self.resetting[-1] else 0)
        return self.travel_time + period * np.arange(count)

    def posture(self, index: int) -> ArcChain:
        """The robot's shape at sample ``index``."""
        return ArcChain(self.lengths[index], self.angles[index])


def obstacle_sequence(initial_lengths, initial_angles, held, speed, duration, dt, width,
                      total_length, min_length=0.02, reset_duration=0.0) -> ObstacleSequence:
    r"""Segment lengths, angles and motor displacements while a held shape moves rearward.

    Parameters
    ----------
    initial_lengths : array_like, shape (N,)
        L_i at the start [m], > 0, summing to ``total_length``: the held shape at the
        front.
    initial_angles : array_like, shape (N,)
        theta_i at the start [rad].
    held : tuple of int
        (j, k), the paper's joint units, 1 <= j < k <= N - 1; segments ``[j:k]``
        (0-based) keep their shape (module notes).
    speed : float
        Speed of the held units rearward along the body [m/s], > 0.
    duration : float
        Length of the sequence [s], >= 0.
    dt : float
        Time step [s], > 0; samples at 0, dt, 2 dt, ... <= ``duration``.
    width : float
        Robot width h [m].
    total_length : float
        L_all [m].
    min_length : float, optional
        Length of segment k+1 (0-based ``k``) at which the units are at the rear and
        reset [m]; default 2 cm, the shortest joint spacing of the robot [1]_.
    reset_duration : float, optional
        Time of a reset [s]; 0 (default) jumps back to the initial configuration, and a
        sample at the reset instant shows the state after the reset.

    Returns
    -------
    ObstacleSequence

    Raises
    ------
    InputError
        For invalid arrays or numbers (see :func:`displacements_from_arcs`), a bad
        ``held``, or a segment behind the held section no longer than ``min_length``.

    Notes
    -----
    With :math:`\dot d` from :func:`obstacle_velocities` and the travel time
    :math:`T_c = (L_{k+1}(0) - L_{min}) / v`, in each period :math:`T_c + T_r`
    (:math:`T_r` = ``reset_duration``), at time :math:`\tau` into it,

    .. math:: d = d_0 + \tau \dot d \quad (\tau \le T_c), \qquad
              d = d_T + \frac{\tau - T_c}{T_r} (d_0 - d_T) \quad (\tau > T_c),

    with :math:`d_0` the initial displacements (eq. Ltheta_to_d) and
    :math:`d_T = d_0 + T_c \dot d`; (L, theta) follow from eq. (d_to_Ltheta), exactly.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    total_length = _validate.positive(total_length, "total_length")
    width = _validate.positive(width, "width")
    d0 = displacements_from_arcs(initial_lengths, initial_angles, width, total_length)
    if d0.ndim != 1:
        raise InputError(f"`initial_lengths` must have shape (N,); got shape "
                         f"{np.shape(initial_lengths)}.")
    n = d0.size // 2
    lengths0 = np.asarray(initial_lengths, dtype=float)
    rate = obstacle_velocities(n, held, speed)
    j, k = _held(held, n)
    speed = float(rate[2 * j - 1])
    duration = _validate.non_negative(duration, "duration", "time")
    dt = _validate.positive(dt, "dt", "time")
    min_length = _validate.positive(min_length, "min_length")
    reset_duration = _validate.non_negative(reset_duration, "reset_duration", "time")
    rear = lengths0[k]
    if rear <= min_length:
        raise InputError(f"`initial_lengths` must leave the segment behind the held section "
                         f"(index {k}) longer than `min_length` = {min_length:g} m, so the "
                         f"held shape can travel; got {rear:g} m.")
    travel_time = (rear - min_length) / speed
    period = travel_time + reset_duration
    times = dt * np.arange(int(np.floor(duration / dt * (1 + 1e-12))) + 1)
    q = times / period
    cycle = np.floor(q + 1e-9).astype(int)
    tau = np.maximum(q - cycle, 0.0) * period
    travelling = tau <= travel_time * (1 + 1e-12)
    d = d0 + np.minimum(tau, travel_time)[:, None] * rate
    if reset_duration > 0:
        back = np.where(travelling, 0.0, (tau - travel_time) / reset_duration)
        d = d + back[:, None] * (d0 - (d0 + travel_time * rate))
    lengths, angles = lengths_and_angles(d, width, total_length)
    for arr in (times, lengths, angles, d, cycle, travelling):
        arr.setflags(write=False)
    resetting = ~travelling
    resetting.setflags(write=False)
    return ObstacleSequence(times=times, lengths=lengths, angles=angles, d=d, cycle=cycle,
                            resetting=resetting, held=(j, k), travel_time=travel_time,
                            reset_duration=reset_duration)
