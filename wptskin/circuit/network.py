r"""Links of any number of coupled coils, each coil with its own termination.

N coils are described by their full impedance matrix ``z`` (..., N, N) [ohm]: every
self and mutual impedance, receiver to receiver included, and mutual resistance where
metal or a measurement puts it. Each coil has one role:

- the *driven* coil (exactly one): an ideal voltage source E, optionally with a series
  source impedance Z_s;
- a *loaded* coil: its load impedance Z_L is given (:func:`network_efficiency`) or free to
  be optimised (:func:`network_max_efficiency`);
- a *resonator*: closed by a fixed termination Z_t, for example a tuning capacitor
  1 / (j omega C) plus its ESR, as the paper's TX coil between the 2-turn drive loop and
  the receivers. A short circuit is Z_t = 0; an open coil carries no current and is left
  out of ``z``.

Derivation
----------
With I the coil currents (into each coil's terminals) the coil voltages are V = Z I and
the power entering coil k from its terminals is p_k = Re(I_k^* V_k) (RMS phasors; halve
every power for peak phasors). The terminations close the system:
V_d = E - Z_s I_d at the driven coil, V_i = -Z_L,i I_i at a loaded coil and
V_r = -Z_t,r I_r at a resonator. Summed over the coils, p_k is the Hermitian form
I^H H I with H = (Z + Z^H) / 2, the loss in the coils (H is positive semidefinite for a
passive network). The power into load i is P_i = -p_i = I^H A_i I with
A_i = -(e_i e_i^T Z + Z^H e_i e_i^T) / 2, and the resonators' terminations dissipate
Re(Z_t,r) |I_r|^2. So with B = H + diag(Re Z_t on the resonators) the dissipated power
is P_diss = I^H B I and the power the source puts into the driven coil is
P_in = P_L + P_diss, P_L = sum_i P_i. The efficiency of the network is
eta = P_L / P_in; the loss in Z_s is the source's own and is not counted.

For the maximum, treat the currents x of the driven and the loaded coils as the free
variables: every x is realised by the loads Z_L,i = -(Z I)_i / I_i and a suitable E.
The resonators' currents follow linearly from their equations,
I_r = -(Z_rr + diag Z_t)^{-1} Z_rf x, so I = T x and, with A = T^H (sum_i A_i) T and
B' = T^H B T (positive definite for a network with loss in every mode),

.. math:: \frac{P_L}{P_{diss}} = \frac{x^H A x}{x^H B' x} \le \lambda_{max},
          \qquad \eta_{max} = \frac{\lambda_{max}}{1 + \lambda_{max}},

where lambda_max is the largest generalised eigenvalue of the Hermitian pencil (A, B')
(a Rayleigh quotient), computed as the top eigenvalue of L^{-1} A L^{-H} with
B' = L L^H. Its eigenvector gives the optimal currents and, through
Z_L,i = -(Z I)_i / I_i, the optimal loads; a load whose optimal current is zero is an
open circuit (``inf``). For two coils this is the closed form of
:func:`wptskin.circuit.efficiency.max_efficiency_z`. The pencil holds neither the
self-reactances of the loaded coils nor the mutual reactances between them (in A they
appear only as Re(I_i^* j X_ik I_k) + Re(I_k^* j X_ki I_i) = 0): cross coupling between
receivers is compensated by the load reactances and costs no efficiency at the optimum
(cf. [1]_).

Passive loads. The eigenvector may ask one receiver for negative load power (an active
load, Re Z_L < 0) when the loss matrix couples the receivers: mutual resistance, or the
effective mutual resistance X_ir X_jr / R_r that a resonant relay between them
creates. Without either (Re Z diagonal and no resonators) each P_i >= 0 at the optimum:
the optimal receiver currents are then all in phase quadrature with I_d, so the mutual
reactances between receivers move no power, and a receiver with P_i < 0 would do better
open. When some P_i < 0 the maximum over passive loads (Re Z_L >= 0) is found from the
Lagrange dual,

.. math:: \eta_{max} = \frac{g^*}{1 + g^*},\qquad g^* = \min_{\mu \ge 0}
          \lambda_{max}\Big(\sum_i (1 + \mu_i) A_i,\; B'\Big),

a convex problem in the few multipliers mu (one per load), solved with L-BFGS-B and
analytic gradients d lambda / d mu_i = x^H A_i x (x the B'-normalised top eigenvector),
then polished by Newton's method with the analytic Hessian of the eigenvalue. Where
the top eigenvalue is simple the Karush-Kuhn-Tucker conditions of the dual make its
eigenvector x primal-feasible and optimal (no duality gap): the loads with mu_i > 0 come
out purely reactive (they only tune their coil, which then serves as a relay) and the
rest passive. The result is certified by comparing the primal efficiency of x with the
dual bound; where that fails (a degenerate top eigenvalue) the result is NaN with a
warning.

The generalised-eigenvalue formulation of the optimal terminations of a multi-port link
is that of [2]_ and, for several transmitters, [3]_ (which also uses Lagrangian
duality). The derivation above is self-contained and checked numerically in
tests/circuit/test_network.py; [2]_ and [3]_ were checked against their abstracts
only, and [1]_ (its text and its bibliographic details) not at all.

References
----------
.. [1] M. Fu, T. Zhang, X. Zhu, P. C.-K. Luk, C. Ma, "Compensation of cross coupling in
   multiple-receiver wireless power transfer systems", IEEE Trans. Ind. Informat. 12
   (2016) 474-482.
.. [2] "Multiple input multiple output resonant inductive WPT link: optimal terminations
   for efficiency maximization", Energies 14 (2021) 2194, doi:10.3390/en14082194.
.. [3] H.-D. Lang, A. Ludwig, C. D. Sarris, "Convex optimization of wireless power
   transfer systems with multiple transmitters", IEEE Trans. Antennas Propag. 62 (2014)
   4623-4636.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from wptskin.circuit._checks import (
    coil_mapping,
    coil_roles,
    impedance_matrix,
    passive_mask,
    stacked_impedances,
)
from wptskin.errors import InputError, WptskinWarning

__all__ = ["NetworkEfficiency", "NetworkMaxEfficiency", "network_efficiency",
           "network_max_efficiency"]

#: Relative size below which an eigenvalue of the loss matrix counts as zero (passivity
#: and positive definiteness tests) [1, relative to the largest |Z| of the point].
LOSS_RTOL = 1e-12
#: Load power below -FEASIBILITY_RTOL * P_L marks an active load in the eigenvector.
FEASIBILITY_RTOL = 1e-10
#: Relative gap between the dual bound and the primal value accepted as optimal.
CERTIFY_RTOL = 1e-12


@dataclass(frozen=True, kw_only=True)
class NetworkEfficiency:
    """Efficiency of a multi-coil link at given loads.

    Attributes
    ----------
    efficiency : float or ndarray, shape (...)
        Total power into the loads over the power into the driven coil, in [0, 1] for a
        passive network.
    input_impedance : complex or ndarray, shape (...)
        V_d / I_d at the driven coil with every other coil terminated [ohm] (without
        the source impedance).
    load_fractions : ndarray, shape (..., L)
        Power into each load over the power into the driven coil, in the order of
        ``loaded``; they sum to ``efficiency``.
    currents : ndarray, shape (..., N), complex
        Coil currents per volt of source EMF [A/V].
    input_power : float or ndarray, shape (...)
        Power into the driven coil per squared volt of source EMF [W/V^2] (RMS phasors;
        half of it for peak phasors).
    loaded : tuple of int
        The loaded coils, in the order of the last axis of ``load_fractions``.
    """

    efficiency: float | np.ndarray
    input_impedance: complex | np.ndarray
    load_fractions: np.ndarray
    currents: np.ndarray
    input_power: float | np.ndarray
    loaded: tuple[int, ...]

    @property
    def power_split(self) -> np.ndarray:
        """Share of the total load power that each load receives, shape (..., L) [1]."""
        return _power_split(self.load_fractions)


@dataclass(frozen=True, kw_only=True)
class NetworkMaxEfficiency:
    """Maximum efficiency of a multi-coil link over the loads, and the optimum.

    Attributes
    ----------
    efficiency : float or ndarray, shape (...)
        Maximum of total load power over the power into the driven coil, in [0, 1);
        NaN where the network is not passive.
    loads : ndarray, shape (..., L), complex
        Optimal load impedances [ohm], in the order of ``loaded``; ``inf`` for a load
        whose optimal current is zero (open circuit).
    load_fractions : ndarray, shape (..., L)
        Power into each load over the power into the driven coil at the optimum; they
        sum to ``efficiency``.
    currents : ndarray, shape (..., N), complex
        Coil currents at the optimum per ampere in the driven coil [A/A].
    input_impedance : complex or ndarray, shape (...)
        V_d / I_d at the driven coil at the optimum [ohm].
    loaded : tuple of int
        The loaded coils, in the order of the last axis of ``loads``.
    """

    efficiency: float | np.ndarray
    loads: np.ndarray
    load_fractions: np.ndarray
    currents: np.ndarray
    input_impedance: complex | np.ndarray
    loaded: tuple[int, ...]

    @property
    def power_split(self) -> np.ndarray:
        """Share of the total load power that each load receives, shape (..., L) [1]."""
        return _power_split(self.load_fractions)


def _power_split(load_fractions: np.ndarray) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return load_fractions / np.sum(load_fractions, axis=-1, keepdims=True)


def network_efficiency(z, driven: int, loads: Mapping, terminations: Mapping | None = None,
                       source_impedance=0.0) -> NetworkEfficiency:
    """Efficiency, input impedance and currents of N coupled coils at given loads.

    Parameters
    ----------
    z : array_like, shape (..., N, N), complex
        Impedance matrix of the coils [ohm], e.g. ``(F, N, N)`` over F frequencies.
    driven : int
        Index of the coil driven by the source.
    loads : mapping of int to complex or array_like of shape (...)
        Load impedance of each loaded coil [ohm], Re >= 0, finite.
    terminations : mapping of int to complex or array_like of shape (...), optional
        Fixed termination of each resonator coil [ohm], Re >= 0, finite (for example
        ``1 / (2j * pi * f * C)``). Every coil must be driven, loaded or terminated.
    source_impedance : complex or array_like of shape (...), optional
        Series impedance of the source [ohm], Re >= 0 (default 0: an ideal source). It
        changes the currents, not the efficiency.

    Returns
    -------
    NetworkEfficiency
        ``efficiency`` = sum of load powers / power into the driven coil, with the input
        impedance, the power fraction of each load, the coil currents and the input power
        per volt of EMF. Scalars (float, complex) for a single (N, N) matrix.

    Raises
    ------
    InputError
        If ``z`` is not a finite square stack, an index is not a coil of ``z`` or has two
        roles, a coil has no role, a load sits on the driven coil, or an impedance is not
        finite with Re >= 0 or does not broadcast to ``z.shape[:-2]``.

    Warns
    -----
    WptskinWarning
        If the Hermitian part of ``z`` is not positive semidefinite (not passive: the
        efficiency may leave [0, 1]), or if the circuit is singular at some points (NaN).

    Notes
    -----
    The currents solve (Z + D) I = E e_d, where D is diagonal with Z_s, Z_L,i and Z_t,r at
    the driven, loaded and resonator coils. Then Z_in = (Z I)_d / I_d,
    P_in = Re(I_d^* (Z I)_d) and P_i = Re(Z_L,i) |I_i|^2; the module docstring derives
    the power balance P_in = sum P_i + I^H H I + sum_r Re(Z_t,r) |I_r|^2.

    Examples
    --------
    A drive loop (coil 0) feeds the resonant TX (coil 1, tuned by 220 pF), which powers
    two receivers, each resonated and loaded:

    >>> import numpy as np
    >>> w = 2 * np.pi * 6.78e6
    >>> l = np.array([[0.3, 0.43, 0, 0], [0.43, 2.5, 0.167, 0.167],
    ...               [0, 0.167, 2.1, 0.01], [0, 0.167, 0.01, 2.1]]) * 1e-6
    >>> z = np.diag([0.1, 1.5, 0.7, 0.7]) + 1j * w * l
    >>> tx = 1 / (1j * w * 220.4e-12)
    >>> rx = 8 - 1j * w * 2.1e-6
    >>> res = network_efficiency(z, driven=0, loads={2: rx, 3: rx}, terminations={1: tx})
    >>> round(res.efficiency, 3), res.load_fractions.round(3)
    (0.811, array([0.406, 0.406]))
    """
    zz = impedance_matrix(z, "z")
    n, batch = zz.shape[-1], zz.shape[:-2]
    loads = coil_mapping(loads, "loads")
    terminations = coil_mapping({} if terminations is None else terminations,
                                "terminations")
    d, loaded, resonators = coil_roles(n, driven, list(loads), list(terminations))
    zl = stacked_impedances(list(loads.values()), "loads", batch, list(loads))
    zt = stacked_impedances(list(terminations.values()), "terminations", batch,
                            list(terminations))
    zs = stacked_impedances([source_impedance], "source_impedance", batch)[..., 0]
    passive_mask(zz, LOSS_RTOL)

    total = zz.copy()
    diag = np.zeros((*batch, n), dtype=complex)
    diag[..., d] = zs
    diag[..., loaded] = zl
    diag[..., resonators] = zt
    idx = np.arange(n)
    total[..., idx, idx] += diag
    rhs = np.zeros((*batch, n, 1), dtype=complex)
    rhs[..., d, 0] = 1.0
    currents = _solve(total, rhs)[..., 0]

    volts = (zz @ currents[..., None])[..., 0]
    i_d, v_d = currents[..., d], volts[..., d]
    with np.errstate(invalid="ignore", divide="ignore"):
        z_in = v_d / i_d
        p_in = np.real(np.conj(i_d) * v_d)
        p_load = zl.real * np.abs(currents[..., loaded]) ** 2
        fractions = p_load / p_in[..., None]
    return NetworkEfficiency(efficiency=_scalar(np.sum(fractions, axis=-1)),
                             input_impedance=_scalar(z_in), load_fractions=fractions,
                             currents=currents, input_power=_scalar(p_in),
                             loaded=tuple(loaded))


def network_max_efficiency(z, driven: int, loaded: Sequence[int],
                           terminations: Mapping | None = None, *,
                           allow_active_loads: bool = False) -> NetworkMaxEfficiency:
    """Maximum efficiency of N coupled coils over the loads of the ``loaded`` coils jointly.

    Parameters
    ----------
    z : array_like, shape (..., N, N), complex
        Impedance matrix of the coils [ohm], e.g. ``(F, N, N)`` over F frequencies; it need
        not be reciprocal.
    driven : int
        Index of the coil driven by the source (its source impedance does not matter).
    loaded : sequence of int (or 1-d integer array)
        Indices of the coils whose loads are optimised (at least one).
    terminations : mapping of int to complex or array_like of shape (...), optional
        Fixed termination of each resonator coil [ohm], Re >= 0, finite. Every coil must
        be driven, loaded or terminated.
    allow_active_loads : bool, optional
        If True, return the unconstrained optimum of the Rayleigh quotient, which may ask
        for a negative load resistance (an upper bound on the passive optimum). Default
        False: the maximum over passive loads, Re Z_L >= 0.

    Returns
    -------
    NetworkMaxEfficiency
        The maximum efficiency, the optimal loads [ohm] and load power fractions (in the
        order of ``loaded``), the currents per ampere of driven current and the input
        impedance at the optimum. Scalars for a single (N, N) matrix.

    Raises
    ------
    InputError
        As :func:`network_efficiency`, and if ``loaded`` is empty.

    Warns
    -----
    WptskinWarning
        If the network is not passive (Hermitian part of ``z`` not positive semidefinite),
        has a lossless mode (the maximum tends to 1 and is not attained), has a singular
        resonator circuit, or if the passive optimum cannot be certified: efficiency,
        loads and the rest are NaN at those points.

    Notes
    -----
    The maximum is the largest generalised eigenvalue lambda of the power forms,
    eta_max = lambda / (1 + lambda), corrected through the Lagrange dual when a load
    would have to be active; the module docstring gives the derivation. For two coils it
    is :func:`wptskin.circuit.efficiency.max_efficiency_z`.

    Examples
    --------
    The link of :func:`network_efficiency`: the optimum loads each receiver with 7.1 ohm,
    resonates it (-89.9 ohm: its own 89.5 ohm plus 0.4 ohm of the other receiver's
    coupling) and splits the power equally.

    >>> import numpy as np
    >>> w = 2 * np.pi * 6.78e6
    >>> l = np.array([[0.3, 0.43, 0, 0], [0.43, 2.5, 0.167, 0.167],
    ...               [0, 0.167, 2.1, 0.01], [0, 0.167, 0.01, 2.1]]) * 1e-6
    >>> z = np.diag([0.1, 1.5, 0.7, 0.7]) + 1j * w * l
    >>> res = network_max_efficiency(z, 0, [2, 3], {1: 1 / (1j * w * 220.4e-12)})
    >>> round(res.efficiency, 4), res.loads.round(1), res.power_split.round(3)
    (0.8124, array([7.1-89.9j, 7.1-89.9j]), array([0.5, 0.5]))
    """
    zz = impedance_matrix(z, "z")
    n, batch = zz.shape[-1], zz.shape[:-2]
    if isinstance(loaded, np.ndarray) and loaded.ndim == 1:
        loaded = loaded.tolist()
    if isinstance(loaded, (str, bytes, Mapping)) or not isinstance(loaded, Sequence):
        raise InputError(f"`loaded` must be a sequence of coil indices; got {loaded!r}.")
    terminations = coil_mapping({} if terminations is None else terminations,
                                "terminations")
    d, load_idx, resonators = coil_roles(n, driven, list(loaded), list(terminations),
                                     loads_name="loaded")
    zt = stacked_impedances(list(terminations.values()), "terminations", batch,
                            list(terminations))
    ok = passive_mask(zz, LOSS_RTOL, nan=True)

    points = int(np.prod(batch, dtype=int))
    zf = zz.reshape(points, n, n)
    ztf = np.broadcast_to(zt, (*batch, len(resonators))).reshape(points, len(resonators))
    free = [d, *load_idx]
    nf, nl = len(free), len(load_idx)

    # I = T x: the resonators' currents follow from the free currents x.
    transfer = np.zeros((points, n, nf), dtype=complex)
    transfer[:, free, np.arange(nf)] = 1.0
    if resonators:
        z_rr = zf[:, resonators][:, :, resonators].copy()
        z_rr[:, np.arange(len(resonators)), np.arange(len(resonators))] += ztf
        singular = np.linalg.cond(z_rr) > 1 / np.finfo(float).eps
        if np.any(singular & ok):
            warnings.warn(f"the resonator circuit of `z` is singular at "
                          f"{np.count_nonzero(singular & ok)} points (lossless resonators "
                          "at resonance); their results are NaN.", WptskinWarning,
                          stacklevel=2)
        ok &= ~singular
        z_rr[~ok] = np.eye(len(resonators))
        transfer[:, resonators, :] = -np.linalg.solve(z_rr, zf[:, resonators][:, :, free])
    loss = (zf + np.conj(np.swapaxes(zf, -1, -2))) / 2
    if resonators:
        loss[:, resonators, resonators] += ztf.real
    th = np.conj(np.swapaxes(transfer, -1, -2))
    b_red = th @ loss @ transfer
    zt_rows = zf @ transfer  # (Z I)_k = (Z T x)_k
    u = transfer[:, load_idx, :]  # I_i = u_i . x
    w = zt_rows[:, load_idx, :]  # (Z I)_i = w_i . x
    # P_i = -Re(conj(I_i) (Z I)_i) = x^H A_i x
    a_i = -(np.conj(u)[..., :, None] * w[..., None, :]
            + np.conj(w)[..., :, None] * u[..., None, :]) / 2  # (P, L, F, F)

    eig_b = np.linalg.eigvalsh(np.where(ok[:, None, None], b_red, np.eye(nf)))
    lossless = eig_b[:, 0] <= LOSS_RTOL * np.abs(eig_b[:, -1])
    if np.any(lossless & ok):
        warnings.warn(f"`z` has a lossless mode at {np.count_nonzero(lossless & ok)} "
                      "points (a current pattern without loss): the efficiency tends to 1 "
                      "and no load attains it; their results are NaN.", WptskinWarning,
                      stacklevel=2)
    ok &= ~lossless
    b_red[~ok] = np.eye(nf)
    a_i[~ok] = 0.0
    chol_inv = np.linalg.inv(np.linalg.cholesky(b_red))
    ch = np.conj(np.swapaxes(chol_inv, -1, -2))
    c_i = chol_inv[:, None] @ a_i @ ch[:, None]
    c_i = (c_i + np.conj(np.swapaxes(c_i, -1, -2))) / 2
    _, vecs = np.linalg.eigh(np.sum(c_i, axis=1))
    y = vecs[..., -1]  # (P, F), unit norm: x^H B' x = 1
    p = np.real(np.einsum("pa,plab,pb->pl", np.conj(y), c_i, y))

    if not allow_active_loads:
        scale = np.maximum(np.sum(np.abs(p), axis=-1), np.finfo(float).tiny)
        active = ok & np.any(p < -FEASIBILITY_RTOL * scale[:, None], axis=-1)
        uncertified = 0
        for k in np.flatnonzero(active):
            y_k = _passive_optimum(c_i[k])
            if y_k is None:
                ok[k] = False
                uncertified += 1
            else:
                y[k] = y_k
        if uncertified:
            warnings.warn(f"the optimum over passive loads could not be certified at "
                          f"{uncertified} points (degenerate eigenvalue); their results "
                          "are NaN.", WptskinWarning, stacklevel=2)
        p = np.real(np.einsum("pa,plab,pb->pl", np.conj(y), c_i, y))
        p = np.maximum(p, 0.0)

    lam = np.sum(p, axis=-1)
    x = (ch @ y[..., None])[..., 0]
    currents = (transfer @ x[..., None])[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        currents = currents / currents[:, d, None]
        volts = (zf @ currents[..., None])[..., 0]
        i_l = currents[:, load_idx]
        loads = -volts[:, load_idx] / i_l
        big = np.max(np.abs(currents[:, free]), axis=-1, keepdims=True)
        loads = np.where(np.abs(i_l) <= 1e-12 * big, complex(np.inf, 0.0), loads)
        if not allow_active_loads:
            loads = np.where(loads.real < 0, 0.0 + 1j * loads.imag, loads)
        z_in = volts[:, d]
    eff = lam / (1.0 + lam)
    fractions = p / (1.0 + lam[:, None])
    nan = ~ok
    eff[nan] = np.nan
    fractions[nan] = np.nan
    loads[nan] = complex(np.nan, np.nan)
    currents[nan] = complex(np.nan, np.nan)
    z_in[nan] = complex(np.nan, np.nan)
    return NetworkMaxEfficiency(
        efficiency=_scalar(eff.reshape(batch)),
        loads=loads.reshape(*batch, nl),
        load_fractions=fractions.reshape(*batch, nl),
        currents=currents.reshape(*batch, n),
        input_impedance=_scalar(z_in.reshape(batch)),
        loaded=tuple(load_idx))


def _passive_optimum(c_i: np.ndarray) -> np.ndarray | None:
    """Top eigenvector of sum (1 + mu_i) C_i at the dual optimum over mu >= 0.

    ``c_i`` (L, F, F) are the load-power forms whitened by the loss form. L-BFGS-B finds
    the active multipliers, Newton's method with the analytic Hessian of the top
    eigenvalue polishes them to rounding. Returns the unit eigenvector (the primal
    optimum), or None if its primal value does not meet the dual bound to
    ``CERTIFY_RTOL`` or it asks for an active load.
    """
    nl = c_i.shape[0]

    def parts(mu):
        vals, vecs = np.linalg.eigh(np.tensordot(1.0 + mu, c_i, axes=1))
        top = vecs[:, -1]
        c_top = c_i @ top  # (L, F)
        grad = np.real(c_top @ np.conj(top))
        proj = np.conj(vecs[:, :-1]).T @ c_top.T  # (F - 1, L): v_k^H C_i y
        gaps = vals[-1] - vals[:-1]
        with np.errstate(divide="ignore", invalid="ignore"):
            hess = 2 * np.real(np.conj(proj).T @ (proj / gaps[:, None]))
        return vals, top, grad, hess

    g0 = parts(np.zeros(nl))[0][-1]
    res = optimize.minimize(lambda mu: parts(mu)[0][-1], np.zeros(nl),
                            jac=lambda mu: parts(mu)[2], method="L-BFGS-B",
                            bounds=[(0.0, None)] * nl,
                            options={"ftol": 1e-14, "gtol": 1e-10 * max(abs(g0), 1.0),
                                     "maxiter": 500})
    mu = res.x
    free = mu > 0
    for _ in range(20):  # Newton on the gradient of the active multipliers
        vals, top, grad, hess = parts(mu)
        if not np.any(free) or np.max(np.abs(grad[free])) <= 1e-15 * abs(vals[-1]):
            break
        sub = hess[np.ix_(free, free)]
        if not np.all(np.isfinite(sub)):
            break
        step = np.linalg.lstsq(sub, grad[free], rcond=None)[0]
        trial = mu.copy()
        trial[free] -= step
        if np.any(trial < 0):
            break
        mu = trial
    vals, top, powers, _ = parts(mu)
    bound = max(vals[-1], np.finfo(float).tiny)
    primal = np.sum(np.maximum(powers, 0.0))
    feasible = np.all(powers >= -CERTIFY_RTOL * bound)
    if not feasible or bound - primal > CERTIFY_RTOL * bound:
        return None
    return top


def _solve(total: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve the stacked systems; NaN (with a warning) where a system is singular."""
    try:
        return np.linalg.solve(total, rhs)
    except np.linalg.LinAlgError:
        pass
    flat_m = total.reshape(-1, *total.shape[-2:])
    flat_b = rhs.reshape(-1, *rhs.shape[-2:])
    out = np.full(flat_b.shape, complex(np.nan, np.nan))
    for k in range(len(flat_m)):
        try:
            out[k] = np.linalg.solve(flat_m[k], flat_b[k])
        except np.linalg.LinAlgError:
            continue
    bad = np.count_nonzero(np.isnan(out[:, 0, 0]))
    warnings.warn(f"the circuit is singular at {bad} of {len(out)} points (lossless and "
                  "resonant); their results are NaN.", WptskinWarning, stacklevel=3)
    return out.reshape(rhs.shape)


def _scalar(arr: np.ndarray):
    """A 0-d array as a Python float or complex; other arrays unchanged."""
    if np.ndim(arr) == 0:
        value = np.asarray(arr).item()
        return complex(value) if np.iscomplexobj(arr) else float(value)
    return arr
