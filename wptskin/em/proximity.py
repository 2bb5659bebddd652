"""Proximity-effect loss of round wires in the field of their neighbours (Ferreira's model).

A round wire in a uniform transverse AC magnetic field of peak amplitude H0 carries eddy
currents that dissipate, time-averaged per unit length,

    P'_prox = G(a, sigma, mu_r, f) |H0|^2,

with G from the exact two-dimensional solution of a conducting cylinder in a uniform
field. Ferreira's orthogonality argument adds this to the skin-effect loss of the wire's
own current: the skin-effect current density is rotationally symmetric, the proximity
current density varies as cos(phi), so their cross term integrates to zero over the
cross-section and the losses add. A wire carrying the current I (peak) in the external
field H_t (peak) of the other conductors, H_t = h I, thus dissipates

    P' = R'_skin |I|^2 / 2 + G |h|^2 |I|^2,   R'_ac = R'_skin + 2 G |h|^2    [ohm/m],

summed (integrated) along the wire. The factor 2 comes from defining G per peak field
squared; with rms field and current G would double and the factor disappear.

Validity:

- the external field must be nearly uniform over the wire: its sources (the other turns)
  are at distances well above the wire radius. The model is exact for a uniform field
  and its error in the proximity loss falls as (a / s)^2 with the spacing s;
- the eddy currents of a wire do not act back on its neighbours: H_t is the field of the
  neighbours' total currents as if they were filaments (their own skin and proximity
  redistributions are neglected, again an (a / s)^2 effect);
- the wire is straight on the scale of its radius, and the materials are linear.

Against a 2-D sub-filament solution of two parallel wires (``tests/em/test_proximity.py``)
at a / delta = 2 ... 5, the model overestimates the proximity loss of wires carrying the
same current (turns of one coil) by about (0.6 ... 1.0) (a / s)^2, e.g. 7-12 % at s = 3a,
and underestimates that of opposite currents by (1.3 ... 2.4) (a / s)^2; for nearly
touching turns (s = 2.05a, a / delta = 2 ... 10) the excess for equal currents is
18-41 % of the proximity loss, 3-10 % of the total. The exact two-dimensional solution,
with the neighbours' eddy currents and the non-uniformity of their field, is
:mod:`wptskin.em.multipole`; :func:`wptskin.em.ac_resistance` uses it by default
(``proximity="exact"``) and this model with ``proximity="ferreira"``.

Examples
--------
>>> g = proximity_loss_factor(0.25e-3, 5.8e7, 1.0, 6.78e6)  # copper, 0.25 mm radius
>>> round(float(g) * 1e6, 3)  # [uW/m per (A/m)^2]
1.012
"""

from __future__ import annotations

import numpy as np

from wptskin.em.skin import (
    internal_impedance_per_length,
    internal_impedance_ratio,
    internal_inductance_ratio,
    radius_over_skin_depth,
)

__all__ = ["proximity_loss_factor", "resistance_with_proximity_per_length"]


def proximity_loss_factor(radius, conductivity, relative_permeability, frequency):
    """Proximity-loss factor G of a round wire in a uniform transverse field [ohm m].

    Parameters
    ----------
    radius : float or ndarray
        Wire radius a [m].
    conductivity : float or ndarray
        Electrical conductivity sigma [S/m].
    relative_permeability : float or ndarray
        Relative permeability mu_r of the wire [1].
    frequency : float or ndarray
        Frequency f [Hz], >= 0. The inputs broadcast against each other.

    Returns
    -------
    float or ndarray
        G [W/m per (A/m)^2 = ohm m]: a uniform transverse field of peak amplitude H0
        [A/m] dissipates the time-averaged power G |H0|^2 per metre of wire; exactly 0 at
        f = 0.

    Notes
    -----
    Inside the wire the axial vector potential obeys (nabla^2 + k^2) A = 0 with
    k^2 = -j omega mu0 mu_r sigma, so A = C J1(k r) sin(phi); outside,
    A = mu0 H0 (r + D / r) sin(phi). Continuity of A and of H_phi at r = a fixes C, and
    the Poynting flux into the wire gives, with x = a / delta and
    F = (k a) J0(k a) / (2 J1(k a)) the skin-effect ratio Z_i / R'_dc,

        G = 2 pi omega mu0 mu_r a^2 Im(2 F) / |2 F + mu_r - 1|^2
          = (2 pi / sigma) x^4 (L'_int / L'_dc) / |2 F + mu_r - 1|^2,

    where L'_int / L'_dc = 4 Im(F) / x^2 (:func:`~wptskin.em.skin.internal_inductance_ratio`).
    For mu_r = 1 this is G = -pi omega mu0 a^2 Im(1 / F). Limits:

    - low frequency (a << delta), eddy currents that do not disturb the field:
      G -> (pi / 8) omega^2 sigma mu0^2 a^4 (2 mu_r / (mu_r + 1))^2
      = 2 pi^3 f^2 sigma mu0^2 a^4 (mu_r / (mu_r + 1))^2, times
      1 - x^4 [1/96 + 1/(12 (mu_r + 1)) + 1/(4 (mu_r + 1)^2)] + O(x^8)
      (1 - 11 x^4 / 96 for mu_r = 1);
    - high frequency (a >> mu_r delta), surface currents in the field 2 H0 sin(phi) of a
      perfectly conducting cylinder: with m = mu_r - 1/2,
      G = (2 pi a / (sigma delta)) [1 - m delta / a + (m^2 / 2 - 3 / 16) (delta / a)^2
      + O((delta / a)^4)] (the third-order terms cancel); for mu_r = 1 the bracket is
      1 - delta / (2 a) - delta^2 / (16 a^2).

    References
    ----------
    J. A. Ferreira, "Improved analytical modeling of conductive losses in magnetic
    components", IEEE Trans. Power Electron. 9 (1994) 127-131.
    J. Lammeraner, M. Stafl, *Eddy Currents*, Iliffe, 1964 (cylinder in a transverse
    field).

    Examples
    --------
    >>> float(proximity_loss_factor(1e-3, 3.46e6, 1.0, 0.0))
    0.0
    """
    x = radius_over_skin_depth(radius, conductivity, relative_permeability, frequency)
    impedance = internal_impedance_ratio(x)
    return (2 * np.pi / conductivity * x**4 * internal_inductance_ratio(x)
            / np.abs(2 * impedance + relative_permeability - 1) ** 2)


def resistance_with_proximity_per_length(radius, conductivity, relative_permeability,
                                         frequency, field_per_current):
    """AC resistance per unit length with skin and proximity effect [ohm/m].

    Parameters
    ----------
    radius : float or ndarray
        Wire radius a [m].
    conductivity : float or ndarray
        Electrical conductivity sigma [S/m].
    relative_permeability : float or ndarray
        Relative permeability mu_r of the wire [1].
    frequency : float or ndarray
        Frequency f [Hz], >= 0.
    field_per_current : float or complex or ndarray
        h = H_t / I [1/m]: the transverse magnetic field at the wire's axis produced by
        the other conductors, per ampere of the wire's own current (the wire's own field
        excluded). The inputs broadcast against each other.

    Returns
    -------
    float or ndarray
        R' = Re(Z'_i) + 2 G |h|^2 [ohm/m], with Z'_i from
        :func:`~wptskin.em.skin.internal_impedance_per_length` and G from
        :func:`proximity_loss_factor`.

    Notes
    -----
    Ferreira's orthogonality: skin and proximity losses add, P' = R' |I|^2 / 2 =
    Re(Z'_i) |I|^2 / 2 + G |H_t|^2. The validity conditions are those of the module.

    Examples
    --------
    Two parallel copper wires, 0.25 mm radius, 1 mm apart, carrying the same current at
    6.78 MHz: each sees h = 1 / (2 pi s) from the other.

    >>> r = resistance_with_proximity_per_length(0.25e-3, 5.8e7, 1.0, 6.78e6,
    ...                                          1 / (2 * np.pi * 1e-3))
    >>> round(float(r) * 1e3, 1)  # [mohm/m], against 455.3 without proximity
    506.5
    """
    skin = internal_impedance_per_length(radius, conductivity, relative_permeability,
                                         frequency).real
    proximity = proximity_loss_factor(radius, conductivity, relative_permeability, frequency)
    return skin + 2 * proximity * np.abs(field_per_current) ** 2
