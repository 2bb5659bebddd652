"""Serpentine locomotion: the serpenoid curve and its approximation by variable-length arcs.

The serpenoid curve [2]_ has a curvature that varies sinusoidally along the body and in
time; Kanada et al. [1]_ approximate it by the N arcs of their variable-length arc-shaped
joint model (any segment lengths, "joint-position-free"), each arc turning by the integral
of the curvature over its segment, and run the motors by eq. (Ltheta_to_d)
(:func:`motor_trajectories`). This module gives

- the curvature :func:`serpenoid_curvature`, the winding angle :func:`winding_angle`;
- the arc angles: the paper's closed form :func:`segment_angles_paper` (l = L_all / 4) and
  the integral for any quarter length l, :func:`segment_angles`; the arc chain at a time,
  :func:`gait_posture`;
- the serpenoid curve itself, :func:`serpenoid_points` (exact Bessel series, below).

How well the arc chain fits the serpenoid (the fitting error and the paper's fitting
study) is in :mod:`wptskin.posture.fitting`.

References
----------
.. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot", IEEE
   Robotics and Automation Letters, 2025, sections "Joint-position-free Serpentine
   Locomotion" (eqs. kappa, serpentine_locomotion) and "Simulation-based Accuracy of
   Serpentine Locomotion".
.. [2] S. Hirose, "Biologically Inspired Robots: Snake-Like Locomotors and Manipulators",
   Oxford University Press, 1993.

Examples
--------
>>> import numpy as np
>>> lengths = np.full(3, 0.2)
>>> a = segment_angles(0.3, lengths, alpha0=0.7, quarter_length=0.15, omega=1.0)
>>> b = segment_angles_paper(0.3, lengths, alpha0=0.7, omega=1.0)
>>> bool(np.allclose(a, b, rtol=1e-13, atol=0))
True
"""

from __future__ import annotations

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError
from wptskin.posture._wave import (
    arc_angles,
    finite_array,
    finite_number,
    positive_lengths,
    serpenoid_xy,
    wave_parameters,
)
from wptskin.posture.arc_model import displacements_from_arcs
from wptskin.posture.backbone import ArcChain

__all__ = [
    "serpenoid_curvature",
    "winding_angle",
    "segment_angles",
    "segment_angles_paper",
    "gait_posture",
    "motor_trajectories",
    "serpenoid_heading",
    "serpenoid_points",
    "FRAMES",
]

#: The allowed values of ``frame`` (orientation of the serpenoid curve).
FRAMES = ("head", "axis")


# --- the serpenoid ------------------------------------------------------------------------

def serpenoid_curvature(time, s, alpha0, quarter_length, omega) -> np.ndarray:
    r"""Curvature of the serpenoid curve at time t and arc length s.

    Parameters
    ----------
    time : array_like
        t [s].
    s : array_like
        Arc length from the head [m]; broadcast against ``time``.
    alpha0 : float
        Winding angle alpha_0 [rad].
    quarter_length : float
        l, the length of a quarter of the curve's period [m].
    omega : float
        Angular frequency [rad/s].

    Returns
    -------
    ndarray
        kappa [1/m], > 0 turning left (counter-clockwise) from head to tail.

    Notes
    -----
    Eq. (kappa) of [1]_:

    .. math:: \kappa(t, s) = \frac{\pi \alpha_0}{2 l}
              \sin\left(\omega t - \frac{\pi s}{2 l}\right).

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    t, s = finite_array(time, "time"), finite_array(s, "s")
    alpha0, quarter, omega = wave_parameters(alpha0, quarter_length, omega)
    c = np.pi / (2 * quarter)
    return alpha0 * c * np.sin(omega * t - c * s)


def winding_angle(time, s, alpha0, quarter_length, omega) -> np.ndarray:
    """Winding angle of the serpenoid: the tangent's angle to the curve's axis [rad].

    Parameters
    ----------
    time, s, alpha0, quarter_length, omega
        As in :func:`serpenoid_curvature` ([s], [m], [rad], [m], [rad/s]).

    Returns
    -------
    ndarray
        alpha(t, s) = alpha_0 cos(omega t - pi s / (2 l)) [rad]; d alpha / ds = kappa and
        alpha(0, 0) = alpha_0, as in [1]_.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    t, s = finite_array(time, "time"), finite_array(s, "s")
    alpha0, quarter, omega = wave_parameters(alpha0, quarter_length, omega)
    return alpha0 * np.cos(omega * t - np.pi * s / (2 * quarter))


def serpenoid_heading(time, s, alpha0, quarter_length, omega, frame: str = "head"):
    """Tangent angle of the serpenoid from +x [rad].

    Parameters
    ----------
    time, s, alpha0, quarter_length, omega
        As in :func:`serpenoid_curvature`.
    frame : {"head", "axis"}, optional
        ``"head"``: the curve leaves the head along +x (heading alpha(t, s) - alpha(t, 0));
        ``"axis"``: the curve's axis is +x (heading alpha(t, s)).

    Returns
    -------
    ndarray
        Heading [rad], the broadcast shape of ``time`` and ``s``.
    """
    frame = _validate.one_of(frame, FRAMES, "frame")
    alpha = winding_angle(time, s, alpha0, quarter_length, omega)
    if frame == "axis":
        return alpha
    return alpha - winding_angle(time, 0.0, alpha0, quarter_length, omega)


def serpenoid_points(time, s, alpha0, quarter_length, omega, frame: str = "head"):
    r"""Points of the serpenoid curve at arc lengths ``s`` from its head.

    Parameters
    ----------
    time : float
        t [s].
    s : array_like, shape (...)
        Arc lengths from the head [m], >= 0.
    alpha0 : float
        Winding angle alpha_0 [rad].
    quarter_length : float
        l [m].
    omega : float
        Angular frequency [rad/s].
    frame : {"head", "axis"}, optional
        ``"head"`` (default): head at the origin leaving along +x, the registration of
        :class:`~wptskin.posture.ArcChain`; ``"axis"``: head at the origin, the curve's
        mean direction (axis) along +x.

    Returns
    -------
    ndarray, shape (..., 3)
        Positions [m], z = 0.

    Notes
    -----
    The position is the integral of the unit tangent,
    :math:`x + i y = \int_0^s e^{i \alpha(u)} du` with
    :math:`\alpha(u) = \alpha_0 \cos\psi(u)`, :math:`\psi(u) = \omega t - c u`,
    :math:`c = \pi / (2 l)`. It is evaluated in closed form with the Jacobi-Anger
    expansion :math:`e^{i a \cos\psi} = \sum_n i^n J_n(a) e^{i n \psi}`:

    .. math:: x + i y = J_0(\alpha_0) s + \sum_{n \neq 0} \frac{i^n J_n(\alpha_0)}
              {i n c} \left(e^{i n \psi(0)} - e^{i n \psi(s)}\right),

    truncated at :math:`|n| \le \lceil e |\alpha_0| / 2 \rceil + 25`, where the Bessel
    functions are below 1e-20; the result is exact to rounding (the tests compare it with
    adaptive quadrature). In the head frame it is multiplied by :math:`e^{-i\alpha(0)}`.
    """
    t = finite_number(time, "time", "s")
    s = finite_array(s, "s")
    if np.any(s < 0):
        raise InputError(f"`s` must be non-negative arc lengths [m]; got {s[s < 0].tolist()} "
                         f"m.")
    alpha0, quarter, omega = wave_parameters(alpha0, quarter_length, omega)
    frame = _validate.one_of(frame, FRAMES, "frame")
    z = serpenoid_xy(omega * t, s, alpha0, quarter, frame)
    return np.stack([z.real, z.imag, np.zeros(z.shape)], axis=-1)


# --- the arc chain ------------------------------------------------------------------------

def segment_angles(time, lengths, alpha0, quarter_length, omega) -> np.ndarray:
    r"""Arc angles of segments of any lengths on a serpenoid of any quarter length.

    Parameters
    ----------
    time : array_like, shape (...)
        t [s].
    lengths : array_like, shape (N,)
        Segment lengths L_i from the head [m], > 0.
    alpha0 : float
        Winding angle [rad].
    quarter_length : float
        l [m].
    omega : float
        Angular frequency [rad/s].

    Returns
    -------
    ndarray, shape (..., N)
        theta_i [rad], the serpenoid's turn over segment i at each time.

    Notes
    -----
    The integral of eq. (kappa) over segment i, which starts at
    :math:`S_{i-1} = \sum_{j<i} L_j`:

    .. math:: \theta_i = \int_{S_{i-1}}^{S_{i-1} + L_i} \kappa(t, s)\, ds
              = 2 \alpha_0 \sin\left(\frac{\pi L_i}{4 l}\right)
              \sin\left[\omega t - \frac{\pi}{2 l}\left(S_{i-1} + \frac{L_i}{2}
              \right)\right].

    With l = L_all / 4 this is eq. (serpentine_locomotion) of [1]_
    (:func:`segment_angles_paper`).

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    t = finite_array(time, "time")
    lengths = positive_lengths(lengths)
    alpha0, quarter, omega = wave_parameters(alpha0, quarter_length, omega)
    return arc_angles((omega * t)[..., None], lengths, alpha0, quarter)


def segment_angles_paper(time, lengths, alpha0, omega) -> np.ndarray:
    r"""Arc angles by the paper's closed form, which takes l = L_all / 4.

    Parameters
    ----------
    time : array_like, shape (...)
        t [s].
    lengths : array_like, shape (N,)
        Segment lengths [m]; L_all = sum(lengths).
    alpha0 : float
        Winding angle [rad].
    omega : float
        Angular frequency [rad/s].

    Returns
    -------
    ndarray, shape (..., N)
        theta_i [rad].

    Notes
    -----
    Eq. (serpentine_locomotion) of [1]_, as printed:

    .. math:: \theta_i = 2 \alpha_0 \sin\left(\frac{\pi}{L_{all}} L_i\right)
              \sin\left[\omega t - \frac{2 \pi}{L_{all}}\left(\sum_{j=1}^{i-1} L_j
              + \frac{L_i}{2}\right)\right].

    It is the integral of the curvature over the segment when the body is one period
    long, L_all = 4 l (:func:`segment_angles`).

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    t = finite_array(time, "time")
    lengths = positive_lengths(lengths)
    alpha0 = finite_number(alpha0, "alpha0", "rad")
    omega = finite_number(omega, "omega", "rad/s")
    total = lengths.sum()
    before = np.cumsum(lengths) - lengths
    phase = (omega * t)[..., None]
    return (2 * alpha0 * np.sin(np.pi / total * lengths)
            * np.sin(phase - 2 * np.pi / total * (before + lengths / 2)))


def gait_posture(time, lengths, alpha0, quarter_length, omega) -> ArcChain:
    """The arc chain that approximates the serpenoid at one time.

    Parameters
    ----------
    time : float
        t [s].
    lengths : array_like, shape (N,)
        Segment lengths from the head [m] (the robot's joint positions).
    alpha0 : float
        Winding angle [rad].
    quarter_length : float
        l [m]; the paper uses l = sum(lengths) / 4.
    omega : float
        Angular frequency [rad/s].

    Returns
    -------
    ArcChain
        Arcs of ``lengths`` turning by :func:`segment_angles`; head at the origin, +x.

    Examples
    --------
    >>> chain = gait_posture(0.0, [0.15, 0.15, 0.15, 0.15], 0.7, 0.15, 1.0)
    >>> [round(float(a), 6) for a in chain.angles]
    [-0.7, -0.7, 0.7, 0.7]
    """
    t = finite_number(time, "time", "s")
    return ArcChain(lengths, segment_angles(t, lengths, alpha0, quarter_length, omega))


def motor_trajectories(times, lengths, alpha0, quarter_length, omega, width) -> np.ndarray:
    """Motor displacements d(t) that make the robot follow the serpenoid.

    Parameters
    ----------
    times : array_like, shape (T,)
        Times [s].
    lengths : array_like, shape (N,)
        Segment lengths L_i [m], held fixed during the gait; L_all = sum(lengths).
    alpha0 : float
        Winding angle [rad].
    quarter_length : float
        l [m].
    omega : float
        Angular frequency [rad/s].
    width : float
        Robot width h [m].

    Returns
    -------
    ndarray, shape (T, 2N)
        d_1..d_{2N} [m] at each time, from eq. (Ltheta_to_d) of [1]_ with theta_i from
        :func:`segment_angles`. The rear entries are sums over all segments in front,
        hence the "complex composite sine wave" the paper mentions.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025.
    """
    t = finite_array(times, "times")
    if t.ndim != 1:
        raise InputError(f"`times` must have shape (T,); got shape {t.shape}.")
    lengths = positive_lengths(lengths)
    angles = segment_angles(t, lengths, alpha0, quarter_length, omega)
    return displacements_from_arcs(np.broadcast_to(lengths, angles.shape), angles, width,
                                   lengths.sum())
