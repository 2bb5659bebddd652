"""The layered medium below the coils: its checked description and its TE reflection.

The private half of :mod:`wptskin.em.halfspace` that describes the stack: the validation
of ``layers`` (:func:`layer_arrays`), of one frequency (:func:`angular_frequency`), and
the kernel :func:`stack_reflection`, the generalised TE reflection coefficient by Chew's
stable recursion. The checked public function is
:func:`wptskin.em.halfspace.reflection_coefficient`; the module notes there give the
model and the sign convention.
"""

from __future__ import annotations

import math
from numbers import Number

import numpy as np

from wptskin import _validate
from wptskin.constants import MU0
from wptskin.errors import InputError

__all__ = ["as_list", "layer_arrays", "angular_frequency", "stack_reflection"]


def as_list(value):
    """``value`` as a list if it is a non-string iterable, else None."""
    if isinstance(value, (str, bytes)):
        return None
    try:
        return list(value)
    except TypeError:
        return None


def layer_arrays(layers):
    """Validate ``layers`` and return thickness (L,), conductivity (L,), mu_r (L,) complex."""
    items = as_list(layers)
    if not items:
        raise InputError("`layers` must be a non-empty sequence of (thickness [m], "
                         "conductivity [S/m], relative_permeability) tuples; got "
                         f"{layers!r}.")
    thickness, sigma, mu = [], [], []
    for i, layer in enumerate(items):
        name = f"layers[{i}]"
        entry = as_list(layer)
        if entry is None or len(entry) != 3:
            raise InputError(f"`{name}` must be a (thickness [m], conductivity [S/m], "
                             f"relative_permeability) tuple; got {layer!r}.")
        t, s, m = entry
        infinite = isinstance(t, Number) and not isinstance(t, bool) and t == math.inf
        if i == len(items) - 1:
            if not infinite:
                raise InputError(f"`{name}` thickness must be inf (the last layer is a "
                                 f"half-space; add (inf, 0, 1) for air below a plate); "
                                 f"got {t!r}.")
            thickness.append(math.inf)
        elif infinite:
            raise InputError(f"`{name}` thickness must be a positive, finite length (only "
                             f"the last layer is infinitely thick); got {t!r}.")
        else:
            thickness.append(_validate.positive(t, f"{name} thickness"))
        sigma.append(_validate.non_negative(s, f"{name} conductivity", "conductivity"))
        if isinstance(m, bool) or not isinstance(m, Number):
            raise InputError(f"`{name}` relative_permeability must be a number; got {m!r}.")
        mc = complex(m)
        if not (np.isfinite(mc) and mc.real > 0 and mc.imag <= 0):
            raise InputError(f"`{name}` relative_permeability must be finite with a positive "
                             f"real part and an imaginary part <= 0 (magnetic loss, "
                             f"e^(j omega t)); got {m!r}.")
        mu.append(mc)
    return np.array(thickness), np.array(sigma), np.array(mu, dtype=complex)


def angular_frequency(frequency) -> float:
    """The angular frequency 2 pi f [rad/s] of one positive frequency [Hz] (checked)."""
    freq = _validate.frequencies(frequency, positive=True)
    if freq.ndim != 0:
        raise InputError(f"`frequency` must be a single positive frequency; got shape "
                         f"{freq.shape}.")
    return 2.0 * np.pi * float(freq)


def stack_reflection(lam, omega, thickness, sigma, mu):
    """TE reflection coefficient of the stack at spatial frequencies ``lam`` [1/m] (kernel).

    The generalised reflection coefficient from the bottom up (Chew [2]):
    ``G_{i-1} = (r_{i-1,i} + G_i e_i) / (1 + r_{i-1,i} G_i e_i)``, ``e_i =
    exp(-2 lambda_i d_i)`` (|e_i| <= 1, so nothing overflows), with the interface
    coefficients ``r_ij = (mu_j lambda_i - mu_i lambda_j) / (mu_j lambda_i + mu_i
    lambda_j)`` written with the numerator ``mu_j^2 lambda_i^2 - mu_i^2 lambda_j^2``
    expanded, which is free of cancellation at large ``lambda``. Layer 0 is the air.
    """
    lam = np.asarray(lam, dtype=float)
    lam2 = lam * lam
    mus = np.concatenate([[1.0 + 0.0j], mu])
    sig = np.concatenate([[0.0], sigma])
    source = 1j * omega * MU0 * mus * sig  # lambda_i^2 - lambda^2
    lams = [lam + 0j if source[i] == 0 else np.sqrt(lam2 + source[i])
            for i in range(len(mus))]

    def interface(i, j):
        num = ((mus[j] ** 2 - mus[i] ** 2) * lam2
               + 1j * omega * MU0 * mus[i] * mus[j] * (mus[j] * sig[i] - mus[i] * sig[j]))
        return num / (mus[j] * lams[i] + mus[i] * lams[j]) ** 2

    n = len(mu)
    gamma = interface(n - 1, n)
    for i in range(n - 1, 0, -1):
        e = np.exp(-2.0 * lams[i] * thickness[i - 1]) * gamma
        r = interface(i - 1, i)
        gamma = (r + e) / (1.0 + r * e)
    return gamma

