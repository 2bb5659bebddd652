"""How well an arc chain fits the serpenoid: the fitting error and the paper's study.

Kanada et al. [1]_ approximate the serpenoid curve [2]_ by the N arcs of their
variable-length arc model (:func:`wptskin.posture.segment_angles`, each arc turning by the
serpenoid's turn over its segment) and measure the approximation by the RMS distance of
the two curves. This module gives that error, :func:`fitting_rmse`, its average over a
gait cycle, :func:`cycle_rmse`, and the paper's fitting study, :func:`fitting_study`
(:class:`FittingStudy`).

Registration of the two curves (the paper's "Simulation-based Accuracy of Serpentine
Locomotion"): the serpenoid is trimmed to the robot's length L_all = sum(L_i), both curves
start at the head, and points are taken at the same arc lengths s_k = k L_all / (M - 1),
k = 0..M-1, along both. With ``align="head"`` (the default) both curves also leave the head
in the same direction (+x): this is the registration the arc construction itself implies,
since theta_i is the serpenoid's turn over segment i, so the chain's tangent equals the
serpenoid's at every joint. ``align="optimal"`` instead moves the chain rigidly (rotation
and translation) to the least-squares best fit, a lower bound on any registration.

References
----------
.. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot", IEEE
   Robotics and Automation Letters, 2025, section "Simulation-based Accuracy of
   Serpentine Locomotion".
.. [2] S. Hirose, "Biologically Inspired Robots: Snake-Like Locomotors and Manipulators",
   Oxford University Press, 1993.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError
from wptskin.posture._wave import (
    arc_angles,
    finite_array,
    finite_number,
    positive_lengths,
    serpenoid_xy,
)
from wptskin.posture.backbone import chain_points
from wptskin.runtime.cache import cached
from wptskin.runtime.progress import progress

__all__ = ["fitting_rmse", "cycle_rmse", "FittingStudy", "fitting_study", "ALIGNMENTS"]

#: The allowed values of ``align`` (registration of the chain on the serpenoid).
ALIGNMENTS = ("head", "optimal")


# --- kernels ------------------------------------------------------------------------------

def _rmse(chain: np.ndarray, target: np.ndarray, align: str) -> np.ndarray:
    """RMS distance of points (..., S, 2) to target (S, 2), optionally after best fit."""
    if align == "optimal":
        a = chain - chain.mean(axis=-2, keepdims=True)
        b = target - target.mean(axis=-2, keepdims=True)
        cross = np.sum(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0], axis=-1)
        dot = np.sum(a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1], axis=-1)
        rot = np.arctan2(cross, dot)[..., None]
        c, s = np.cos(rot), np.sin(rot)
        rx = c * a[..., 0] - s * a[..., 1]
        ry = s * a[..., 0] + c * a[..., 1]
        err2 = (rx - b[..., 0]) ** 2 + (ry - b[..., 1]) ** 2
    else:
        err2 = np.sum((chain - target) ** 2, axis=-1)
    return np.sqrt(np.mean(err2, axis=-1))


def _fit_rmse(lengths: np.ndarray, alpha0: float, quarter: float, phases: np.ndarray,
              n_points: int, align: str) -> np.ndarray:
    """RMSE (D, P) of chains of lengths (D, N) at phases (P,)."""
    total = lengths.sum(axis=-1)
    if np.ptp(total) > 1e-9 * total.max():
        raise InputError(f"`lengths` must have the same total length in every row; got "
                         f"totals from {total.min():.12g} to {total.max():.12g} m.")
    s = np.linspace(0.0, total.max(), n_points)
    s_chain = np.minimum(s, total.min())      # rounding of the sums in each row
    out = np.empty((lengths.shape[0], phases.size))
    for p, phase in enumerate(phases):
        z = serpenoid_xy(phase, s, alpha0, quarter, "head")
        target = np.column_stack([z.real, z.imag])
        angles = arc_angles(phase, lengths, alpha0, quarter)
        points, _ = chain_points(lengths, angles, s_chain)
        out[:, p] = _rmse(points, target, align)
    return out


# --- fitting error ------------------------------------------------------------------------

def _fit_inputs(lengths, alpha0, quarter_length, n_points, align):
    lengths = positive_lengths(lengths, batch=True)
    alpha0 = finite_number(alpha0, "alpha0", "rad")
    quarter = _validate.positive(quarter_length, "quarter_length")
    n_points = _validate.count(n_points, "n_points", minimum=2)
    align = _validate.one_of(align, ALIGNMENTS, "align")
    return lengths, alpha0, quarter, n_points, align


def fitting_rmse(lengths, alpha0, quarter_length, phase=0.0, n_points: int = 301,
                 align: str = "head"):
    r"""RMS distance between the arc chain and the serpenoid at the same arc lengths.

    Parameters
    ----------
    lengths : array_like, shape (N,) or (D, N)
        Segment lengths [m] of one chain, or of D chains of the same total length.
    alpha0 : float
        Winding angle [rad].
    quarter_length : float
        l [m].
    phase : array_like, shape () or (P,), optional
        omega t [rad].
    n_points : int, optional
        M, the number of points equally spaced in arc length along both curves, both ends
        included.
    align : {"head", "optimal"}, optional
        Registration (module notes): ``"head"`` shares the head's position and tangent;
        ``"optimal"`` is the best rigid fit of the chain to the serpenoid.

    Returns
    -------
    float or ndarray, shape lengths.shape[:-1] + phase.shape
        RMSE [m].

    Notes
    -----
    With the chain's points :math:`p(s_k)` and the serpenoid's :math:`q(s_k)` at
    :math:`s_k = k L_{all} / (M - 1)`:

    .. math:: \mathrm{RMSE} = \sqrt{\frac{1}{M} \sum_{k=0}^{M-1} |p(s_k) - q(s_k)|^2},

    the paper's measure [1]_ (which does not state M; the default 301 is a 2 mm spacing on
    a 60 cm body, where the RMSE has converged to 0.1 %).

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025, section "Simulation-based Accuracy of Serpentine Locomotion".
    """
    lengths, alpha0, quarter, n_points, align = _fit_inputs(lengths, alpha0, quarter_length,
                                                            n_points, align)
    phase = finite_array(phase, "phase")
    if phase.ndim > 1:
        raise InputError(f"`phase` must be a number or have shape (P,); got shape "
                         f"{phase.shape}.")
    rows = np.atleast_2d(lengths)
    out = _fit_rmse(rows, alpha0, quarter, np.atleast_1d(phase), n_points, align)
    out = out.reshape(lengths.shape[:-1] + phase.shape)
    return float(out) if out.ndim == 0 else out


def cycle_rmse(lengths, alpha0, quarter_length, n_phases: int = 24, n_points: int = 301,
               align: str = "head"):
    """The fitting RMSE averaged over a gait cycle.

    Parameters
    ----------
    lengths, alpha0, quarter_length, n_points, align
        As in :func:`fitting_rmse`.
    n_phases : int, optional
        P, phases omega t = 2 pi k / P, k = 0..P-1, averaged with equal weights (the
        trapezoidal rule of a periodic function, which converges fast).

    Returns
    -------
    float or ndarray, shape lengths.shape[:-1]
        Mean RMSE over the cycle [m].
    """
    n_phases = _validate.count(n_phases, "n_phases")
    phases = 2 * np.pi * np.arange(n_phases) / n_phases
    out = np.mean(fitting_rmse(lengths, alpha0, quarter_length, phases, n_points, align),
                  axis=-1)
    return float(out) if out.ndim == 0 else out


# --- the paper's fitting study ------------------------------------------------------------

@dataclass(frozen=True, eq=False, kw_only=True)
class FittingStudy:
    """Fitting errors of arc chains with N segments on a serpenoid (the paper's study).

    Attributes
    ----------
    segment_counts : ndarray, shape (K,)
        The numbers of segments N studied.
    total_length, quarter_length, alpha0 : float
        L_all [m], l [m], alpha_0 [rad].
    phases : ndarray, shape (P,)
        omega t [rad] at which the RMSE was evaluated, 2 pi k / P.
    equal_rmse : ndarray, shape (K, P)
        RMSE [m] with N equal segments, at each phase.
    random_lengths : tuple of ndarray, shape (D, N) each
        The drawn segment lengths [m] for each N.
    random_rmse : ndarray, shape (K, D, P)
        RMSE [m] of each draw at each phase.
    n_points : int
        Points along each curve.
    align : str
        The registration (``"head"`` or ``"optimal"``).
    min_length : float
        Shortest segment allowed in the draws [m].
    seed : int
        Seed of :func:`numpy.random.default_rng` used for the draws.
    """

    segment_counts: np.ndarray
    total_length: float
    quarter_length: float
    alpha0: float
    phases: np.ndarray
    equal_rmse: np.ndarray
    random_lengths: tuple
    random_rmse: np.ndarray
    n_points: int
    align: str
    min_length: float
    seed: int

    @property
    def equal_cycle(self) -> np.ndarray:
        """Equal segments: RMSE averaged over the cycle, shape (K,) [m]."""
        return self.equal_rmse.mean(axis=-1)

    @property
    def random_cycle(self) -> np.ndarray:
        """Random segments: each draw's RMSE averaged over the cycle, (K, D) [m]."""
        return self.random_rmse.mean(axis=-1)

    def table(self) -> dict[str, np.ndarray]:
        """The study's table: one array of K values per column.

        Returns
        -------
        dict
            ``"N"``; ``"equal_phase0"`` (equal segments at omega t = 0) and
            ``"equal_mean"`` (cycle average); ``"random_mean"``, ``"random_min"``,
            ``"random_max"`` (cycle averages over the draws). RMSE values in [m].
        """
        cyc = self.random_cycle
        return {
            "N": np.asarray(self.segment_counts),
            "equal_phase0": self.equal_rmse[:, 0],
            "equal_mean": self.equal_cycle,
            "random_mean": cyc.mean(axis=-1),
            "random_min": cyc.min(axis=-1),
            "random_max": cyc.max(axis=-1),
        }

    def format_table(self) -> str:
        """The table as text, RMSE in cm."""
        table = self.table()
        head = (f"{'N':>2}  {'equal, wt=0':>11}  {'equal, mean':>11}  {'random mean':>11}  "
                f"{'random min':>10}  {'random max':>10}   [cm]")
        lines = [head]
        for k, n in enumerate(table["N"]):
            vals = [100 * table[c][k] for c in ("equal_phase0", "equal_mean", "random_mean",
                                                "random_min", "random_max")]
            lines.append(f"{n:>2}  {vals[0]:>11.3f}  {vals[1]:>11.3f}  {vals[2]:>11.3f}  "
                         f"{vals[3]:>10.3f}  {vals[4]:>10.3f}")
        return "\n".join(lines)


def fitting_study(*, total_length, quarter_length, alpha0, segment_counts, n_draws: int,
                  min_length, seed: int = 0, n_phases: int = 24, n_points: int = 301,
                  align: str = "head") -> FittingStudy:
    r"""The paper's fitting study of the arc model on a serpenoid, for any body.

    The paper's values are :data:`wptskin.studies.PAPER_FITTING`
    (``fitting_study(**PAPER_FITTING)``); :func:`wptskin.studies.fitting` takes them from
    a design.

    Parameters
    ----------
    total_length : float
        L_all [m].
    quarter_length : float
        l [m] (the paper's L_all / 4).
    alpha0 : float
        Winding angle [rad].
    segment_counts : sequence of int
        Values of N.
    n_draws : int
        D, random length sets per N.
    min_length : float
        Shortest segment in the draws [m]; with the paper's 2 cm and N = 2 the lengths
        range over 2-58 cm.
    seed : int, optional
        Seed of :func:`numpy.random.default_rng`.
    n_phases : int, optional
        Phases over the gait cycle (see :func:`cycle_rmse`).
    n_points : int, optional
        Points along each curve (see :func:`fitting_rmse`).
    align : {"head", "optimal"}, optional
        Registration (see the module notes).

    Returns
    -------
    FittingStudy

    Raises
    ------
    InputError
        If N * ``min_length`` >= ``total_length`` for some N, or an argument is invalid.

    Notes
    -----
    Random lengths are drawn uniformly on the set {L_i >= min_length, sum L_i = L_all}:
    :math:`L = L_{min} + (L_{all} - N L_{min})\, w` with w from the flat Dirichlet
    distribution, so each L_i lies in [L_min, L_all - (N-1) L_min] (2-58 cm for N = 2).

    With the paper's values (L_all = 60 cm, l = 15 cm, alpha_0 = 0.7 rad, N = 2..5,
    D = 1000 draws of segments of 2 cm at least) and the defaults (seed 0, 24 phases, 301
    points), the RMSE [cm] is (equal segments at omega t = 0 and
    averaged over the cycle; random segments: mean, min and max over the draws of the
    cycle average):

    =========  ==  ===========  ===========  ===========  ==========  ==========
    align      N   equal, wt=0  equal, mean  random mean  random min  random max
    =========  ==  ===========  ===========  ===========  ==========  ==========
    head       2   1.57         5.72         11.53        4.66        17.65
    head       3   2.49         2.99         8.07         2.61        17.51
    head       4   1.57         1.79         5.28         1.62        16.77
    head       5   1.05         1.19         3.86         1.12        15.39
    optimal    2   0.79         3.23         3.39         3.22        3.98
    optimal    3   1.45         1.59         2.61         1.57        3.80
    optimal    4   0.79         0.93         1.92         0.94        3.48
    optimal    5   0.50         0.61         1.46         0.64        3.21
    =========  ==  ===========  ===========  ===========  ==========  ==========

    (Another seed moves the random means by about 0.3 cm and the extremes by up to 1 cm;
    the equal columns are deterministic. At omega t = 0, four equal arcs pair into two
    of equal curvature, so N = 4 and N = 2 coincide there: a single phase can mislead,
    the cycle average does not.) For comparison, a straight body (N = 1) is 17.6 cm off,
    which is where the worst random draws (one segment of nearly 58 cm) end up.

    Comparison with the paper [1]_, which gives its numbers only in a figure: its claims
    hold qualitatively. The error falls steadily with N (with equal segments about as
    1/N^2 from N = 3 on, the order of a piecewise-constant-curvature fit); N = 2 is much worse than
    N >= 3 (5.7 cm against 3.0 cm cycle-averaged, 8.8 cm against 3.4 cm at the worst
    phase, with equal segments); and long segments are what make few joints bad (the
    random draws, whose longest segment dominates, are worse on average than equal
    spacing and can be as bad as a straight body). Whether N = 3 is "approximate
    fitting" depends on the spacing and the registration: 3.0 cm (5 % of the body) with
    equal segments and head registration, 1.6 cm with the best rigid alignment.

    References
    ----------
    .. [1] A. Kanada et al., "Joint-repositionable Inner-wireless Planar Snake Robot",
       IEEE RA-L, 2025, section "Simulation-based Accuracy of Serpentine Locomotion".
    """
    total = _validate.positive(total_length, "total_length")
    quarter = _validate.positive(quarter_length, "quarter_length")
    alpha0 = finite_number(alpha0, "alpha0", "rad")
    counts = np.array([_validate.count(n, "segment_counts") for n in segment_counts],
                      dtype=int)
    if counts.size == 0:
        raise InputError("`segment_counts` must hold at least one number of segments; got "
                         "an empty sequence.")
    n_draws = _validate.count(n_draws, "n_draws")
    min_length = _validate.non_negative(min_length, "min_length")
    if counts.max() * min_length >= total:
        raise InputError(f"`min_length` must be below total_length / N = "
                         f"{total / counts.max():g} m for N = {counts.max()}; got "
                         f"{min_length:g} m.")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise InputError(f"`seed` must be a whole number; got {seed!r}.")
    n_phases = _validate.count(n_phases, "n_phases")
    n_points = _validate.count(n_points, "n_points", minimum=2)
    align = _validate.one_of(align, ALIGNMENTS, "align")
    phases = 2 * np.pi * np.arange(n_phases) / n_phases
    rng = np.random.default_rng(seed)
    equal, drawn, random = [], [], []
    for n in progress(counts, "serpenoid fit", "segment count"):
        equal.append(_fit_rmse(np.full((1, n), total / n), alpha0, quarter, phases,
                               n_points, align)[0])
        lengths = min_length + (total - n * min_length) * rng.dirichlet(np.ones(n), n_draws)
        lengths[:, -1] = total - lengths[:, :-1].sum(axis=1)   # exact sum
        lengths.setflags(write=False)
        drawn.append(lengths)
        random.append(cached(  # the costly part: kept on disk (wptskin.runtime.cache)
            "fitting", (lengths, float(alpha0), float(quarter), phases, n_points, align),
            lambda lengths=lengths: _fit_rmse(lengths, alpha0, quarter, phases, n_points,
                                              align),
            ("wptskin.posture.fitting", "wptskin.posture._wave")))
    return FittingStudy(segment_counts=counts, total_length=total, quarter_length=quarter,
                        alpha0=alpha0, phases=phases, equal_rmse=np.array(equal),
                        random_lengths=tuple(drawn), random_rmse=np.array(random),
                        n_points=n_points, align=align, min_length=min_length, seed=int(seed))
