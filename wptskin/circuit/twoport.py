"""A TX-RX coil pair with tuning capacitors, as a two-port at a given load and drive.

The coils are a two-port ``z`` of shape ``(..., 2, 2)`` [ohm]: R + j omega L of the TX
(port 1) and the RX (port 2) on the diagonal, the mutual impedance (j omega M, plus any
mutual resistance) off it, without compensation, in scikit-rf's axis order. A tuning
capacitor is added on either side as a :class:`Compensation`: ``"series"`` (in series
between the coil and the source or load) or ``"parallel"`` (across the coil's terminals,
that is across the source on the TX side and across the load on the RX side).

Phasors are peak amplitudes with time dependence e^{j omega t}, so the time-averaged
power of a voltage V across a current I is P = Re(V I*) / 2.

Examples
--------
A series-series link at resonance (L_TX = 2.5 uH, L_RX = 2.1 uH, M = 0.17 uH):

>>> import numpy as np
>>> f = 6.78e6
>>> w = 2 * np.pi * f
>>> z = np.array([[1.5 + 1j * w * 2.5e-6, 1j * w * 0.17e-6],
...               [1j * w * 0.17e-6, 0.7 + 1j * w * 2.1e-6]])
>>> tx = Compensation("series", capacitance=1 / (w**2 * 2.5e-6))
>>> rx = Compensation("series", capacitance=1 / (w**2 * 2.1e-6))
>>> round(float(efficiency_at_load(z, f, 10.0, tx, rx)), 4)
0.7156
"""

from __future__ import annotations

from dataclasses import KW_ONLY, dataclass
from typing import NamedTuple

import numpy as np

from wptskin import _validate
from wptskin.circuit._checks import (
    angular_frequency,
    check_broadcast,
    lossy_input,
    open_circuit_voltage,
    passive_impedance,
    side_pair,
    two_port,
)
from wptskin.circuit._twoport_kernels import (
    compensated,
    resistive_optimum,
    resonant_frequencies,
    solve_per_ampere,
)
from wptskin.errors import InputError

__all__ = ["Compensation", "OperatingPoint", "ResistiveOptimum", "DetuningCost",
           "compensated_z", "input_impedance", "efficiency_at_load", "operating_point",
           "best_resistive_load", "detuning_cost"]

#: The ways a tuning capacitor can be connected to a coil.
TOPOLOGIES = ("series", "parallel")


@dataclass(frozen=True)
class Compensation:
    """A tuning capacitor on one side of the link.

    Parameters
    ----------
    topology : {"series", "parallel"}
        ``"series"``: between the coil and the source (TX) or load (RX);
        ``"parallel"``: across the coil's terminals, i.e. across the source or the load.
    capacitance : float or array_like
        Capacitance [F], > 0; an array broadcasts against the leading axes of ``z``.
        Strings with units (``"220 pF"``) are accepted.
    esr : float or array_like, optional
        Equivalent series resistance of the capacitor [ohm], >= 0 (default 0).

    Examples
    --------
    >>> import numpy as np
    >>> c = Compensation("series", capacitance="220 pF", esr=0.1)
    >>> c.capacitance
    2.2e-10
    >>> np.round(c.impedance(6.78e6), 2)
    np.complex128(0.1-106.7j)
    """

    topology: str
    _: KW_ONLY
    capacitance: float | np.ndarray
    esr: float | np.ndarray = 0.0

    def __post_init__(self) -> None:
        _validate.one_of(self.topology, TOPOLOGIES, "topology")
        object.__setattr__(self, "capacitance",
                           _validate.positive_values(self.capacitance, "capacitance",
                                                     "capacitance"))
        object.__setattr__(self, "esr",
                           _validate.non_negative_values(self.esr, "esr", "resistance"))

    def impedance(self, frequency) -> complex | np.ndarray:
        """Impedance of the capacitor, ESR + 1/(j omega C) [ohm], at ``frequency`` [Hz]."""
        omega = 2 * np.pi * _validate.positive_values(frequency, "frequency", "frequency")
        return self.esr + 1 / (1j * omega * self.capacitance)


@dataclass(frozen=True, kw_only=True)
class OperatingPoint:
    """Voltages, currents and powers of a driven link (peak phasors).

    Attributes
    ----------
    input_impedance : complex ndarray
        Impedance seen by the source at the input port [ohm].
    input_voltage, input_current : complex ndarray
        Voltage across and current into the input port [V], [A].
    load_voltage, load_current : complex ndarray
        Voltage across and current through the load, V_L = Z_L I_L [V], [A].
    coil_voltage, coil_current : complex ndarray, shape (..., 2)
        Terminal voltage and current of the TX (index 0) and RX (index 1) coil, with
        currents into each coil's positive terminal, so that V = z I at each point [V],
        [A]. The RX current is minus the one flowing out to the capacitor and load.
    capacitor_voltage, capacitor_current : complex ndarray, shape (..., 2)
        Voltage across (including the ESR) and current through the TX and RX capacitor,
        V_C = (ESR + 1/(j omega C)) I_C [V], [A]; 0 on a side without a capacitor. |V_C| is
        the peak voltage stress of the capacitor.
    """

    input_impedance: np.ndarray
    input_voltage: np.ndarray
    input_current: np.ndarray
    load_voltage: np.ndarray
    load_current: np.ndarray
    coil_voltage: np.ndarray
    coil_current: np.ndarray
    capacitor_voltage: np.ndarray
    capacitor_current: np.ndarray

    @property
    def input_power(self) -> np.ndarray:
        """Time-averaged power into the input port, Re(V_in I_in*) / 2 [W]."""
        return 0.5 * np.real(self.input_voltage * np.conj(self.input_current))

    @property
    def load_power(self) -> np.ndarray:
        """Time-averaged power into the load, Re(V_L I_L*) / 2 [W]."""
        return 0.5 * np.real(self.load_voltage * np.conj(self.load_current))

    @property
    def efficiency(self) -> np.ndarray:
        """Load power over input power [1]."""
        return self.load_power / self.input_power

    @property
    def power_factor(self) -> np.ndarray:
        """Power factor at the source terminals, cos(arg Z_in) = P_in / (|V_in| |I_in| / 2).

        It does not say whether the current leads or lags; ``np.angle(input_impedance)``
        does (positive: inductive, the current lags).
        """
        return np.cos(np.angle(self.input_impedance))


class ResistiveOptimum(NamedTuple):
    """The best resistive load of a two-port and the efficiency it gives."""

    #: The load resistance of maximum efficiency [ohm].
    resistance: np.ndarray
    #: The efficiency at that load [1].
    efficiency: np.ndarray


@dataclass(frozen=True, kw_only=True)
class DetuningCost:
    """What capacitors that do not fit the coils cost, against capacitors that do.

    Attributes
    ----------
    efficiency : ndarray
        Efficiency at the given load with the fixed capacitors [1].
    efficiency_tuned : ndarray
        Efficiency at the same load with the tuned capacitors [1].
    best_resistance : ndarray
        The resistive load of maximum efficiency with the fixed capacitors [ohm].
    efficiency_best_resistance : ndarray
        The efficiency at ``best_resistance`` with the fixed capacitors [1].
    load_power_ratio : ndarray
        Load power with the fixed capacitors over load power with the tuned ones, both
        from the same source (open-circuit voltage and source impedance) [1]. Below 1
        is lost power; it can exceed 1 (a detuned link may draw more from a stiff source).
    resonance_shift : ndarray, shape (..., 2)
        For the TX (index 0) and RX (index 1): the resonant frequency of the coil's
        self-inductance with the fixed capacitor minus that with the tuned capacitor,
        f_r = 1 / (2 pi sqrt(L C)), L = Im(z_ii) / omega [Hz]; NaN on a side without a
        capacitor (in either set) or with Im(z_ii) <= 0.
    """

    efficiency: np.ndarray
    efficiency_tuned: np.ndarray
    best_resistance: np.ndarray
    efficiency_best_resistance: np.ndarray
    load_power_ratio: np.ndarray
    resonance_shift: np.ndarray

    @property
    def efficiency_loss(self) -> np.ndarray:
        """Efficiency lost at the given load, ``efficiency_tuned - efficiency`` [1].

        An absolute difference: 0.02 is two percentage points.
        """
        return self.efficiency_tuned - self.efficiency


def compensated_z(z, frequency, tx: Compensation | None = None,
                  rx: Compensation | None = None) -> np.ndarray:
    """Impedance matrix of the coils with their tuning capacitors [ohm].

    Parameters
    ----------
    z : array_like, shape (..., 2, 2)
        Impedance matrix of the bare coils (TX is port 1) [ohm].
    frequency : float or array_like
        Frequency [Hz], broadcasting against the leading axes of ``z``.
    tx, rx : Compensation, optional
        The TX and RX capacitor; None for none.

    Returns
    -------
    complex ndarray, shape (..., 2, 2)
        The two-port between the source terminals (port 1) and the load terminals
        (port 2) [ohm], ready for :func:`skrf.Network.from_z`.

    Notes
    -----
    A series capacitor Z_C adds to the diagonal entry of its port. A capacitor across
    port i adds 1/Z_C to the admittance of that port; with j the other port,

        Z_ii' = Z_ii Z_C / (Z_ii + Z_C),  Z_ij' = Z_ij Z_C / (Z_ii + Z_C),
        Z_jj' = Z_jj - Z_ij Z_ji / (Z_ii + Z_C),

    which needs no inversion of Z and holds for uncoupled coils too. The capacitors on
    the two sides commute, so the order of applying them does not matter.

    Examples
    --------
    >>> import numpy as np
    >>> w = 2 * np.pi * 6.78e6
    >>> z = np.array([[1.5 + 1j * w * 2.5e-6, 1j * w * 0.17e-6],
    ...               [1j * w * 0.17e-6, 0.7 + 1j * w * 2.1e-6]])
    >>> zc = compensated_z(z, 6.78e6, rx=Compensation("series", capacitance=1 / (w**2 * 2.1e-6)))
    >>> np.round(zc[1, 1], 9)
    np.complex128(0.7+0j)
    """
    z, omega = two_port(z), angular_frequency(frequency)
    check_broadcast(z, omega, 0.0, tx, rx)
    return compensated(z, omega, tx, rx)


def input_impedance(z, frequency, load, tx: Compensation | None = None,
                    rx: Compensation | None = None) -> np.ndarray:
    """Impedance the source sees when the RX side is terminated in ``load`` [ohm].

    Parameters
    ----------
    z : array_like, shape (..., 2, 2)
        Impedance matrix of the bare coils (TX is port 1) [ohm].
    frequency : float or array_like
        Frequency [Hz], broadcasting against the leading axes of ``z``.
    load : complex or array_like
        Load impedance Z_L [ohm], finite with Re(Z_L) >= 0; broadcasts likewise.
    tx, rx : Compensation, optional
        The TX and RX capacitor; None for none.

    Returns
    -------
    complex ndarray
        Z_in [ohm], with the broadcast leading shape.

    Notes
    -----
    The RX network (capacitor and load) terminates the coil port 2 in Z_2, and the TX
    coil then presents the reflected impedance Z_11 - Z_12 Z_21 / (Z_22 + Z_2) to the TX
    capacitor. For a series-series link at resonance this is the textbook
    R_1 + omega^2 M^2 / (R_2 + R_L).

    Examples
    --------
    >>> import numpy as np
    >>> w = 2 * np.pi * 6.78e6
    >>> z = np.array([[1.5 + 1j * w * 2.5e-6, 1j * w * 0.17e-6],
    ...               [1j * w * 0.17e-6, 0.7 + 1j * w * 2.1e-6]])
    >>> tx = Compensation("series", capacitance=1 / (w**2 * 2.5e-6))
    >>> rx = Compensation("series", capacitance=1 / (w**2 * 2.1e-6))
    >>> np.round(input_impedance(z, 6.78e6, 10.0, tx, rx), 3)
    np.complex128(6.402-0j)
    """
    return solve_per_ampere(*_checked(z, frequency, load, tx, rx)).input_impedance


def efficiency_at_load(z, frequency, load, tx: Compensation | None = None,
                       rx: Compensation | None = None) -> np.ndarray:
    """Power into the load over power into the input port [1].

    Parameters
    ----------
    z : array_like, shape (..., 2, 2)
        Impedance matrix of the bare coils (TX is port 1) [ohm].
    frequency : float or array_like
        Frequency [Hz], broadcasting against the leading axes of ``z``.
    load : complex or array_like
        Load impedance Z_L [ohm], finite with Re(Z_L) >= 0.
    tx, rx : Compensation, optional
        The TX and RX capacitor; None for none.

    Returns
    -------
    ndarray
        eta = Re(Z_L) |I_L|^2 / (Re(Z_in) |I_in|^2), independent of the source [1].

    Notes
    -----
    For a series-series link at resonance (Zargham and Gulak 2012):

        eta = omega^2 M^2 R_L / ((R_2 + R_L) (R_1 (R_2 + R_L) + omega^2 M^2)).

    The ESR of the capacitors is counted as loss. The maximum over all complex loads is
    :func:`wptskin.circuit.max_efficiency_z`; over resistive loads,
    :func:`best_resistive_load`.

    References
    ----------
    M. Zargham, P. G. Gulak, "Maximum achievable efficiency in near-field coupled
    power-transfer systems", IEEE Trans. Biomed. Circuits Syst. 6 (2012) 228-245.

    Examples
    --------
    >>> import numpy as np
    >>> w = 2 * np.pi * 6.78e6
    >>> z = np.array([[1.5 + 1j * w * 2.5e-6, 1j * w * 0.17e-6],
    ...               [1j * w * 0.17e-6, 0.7 + 1j * w * 2.1e-6]])
    >>> rx = Compensation("series", capacitance=1 / (w**2 * 2.1e-6))
    >>> np.round(efficiency_at_load(z, 6.78e6, [5.0, 10.0, 20.0], rx=rx), 3)
    array([0.754, 0.716, 0.607])
    """
    return solve_per_ampere(*_checked(z, frequency, load, tx, rx)).efficiency


def operating_point(z, frequency, load, tx: Compensation | None = None,
                    rx: Compensation | None = None, *, source_voltage=None,
                    available_power=None, source_impedance=0.0) -> OperatingPoint:
    """Voltages, currents and powers of the link driven by a source.

    Parameters
    ----------
    z : array_like, shape (..., 2, 2)
        Impedance matrix of the bare coils (TX is port 1) [ohm].
    frequency : float or array_like
        Frequency [Hz], broadcasting against the leading axes of ``z``.
    load : complex or array_like
        Load impedance Z_L [ohm], finite with Re(Z_L) >= 0.
    tx, rx : Compensation, optional
        The TX and RX capacitor; None for none.
    source_voltage : complex or array_like, optional
        Open-circuit voltage of the source, a peak phasor [V].
    available_power : float or array_like, optional
        Power the source gives a conjugate-matched load, P_avail = |V_s|^2 / (8 Re Z_S)
        [W], > 0; needs Re(Z_S) > 0. Give exactly one of ``source_voltage`` and
        ``available_power``.
    source_impedance : complex or array_like, optional
        Source impedance Z_S [ohm], Re(Z_S) >= 0 (default 0, an ideal voltage source).

    Returns
    -------
    OperatingPoint
        Input, load, coil and capacitor voltages and currents, powers and power factor.

    Notes
    -----
    I_in = V_s / (Z_S + Z_in), V_in = Z_in I_in, and every other phasor follows from the
    coil and capacitor impedances. With ``available_power``, V_s = sqrt(8 Re(Z_S) P_avail)
    (real, zero phase).

    Examples
    --------
    >>> import numpy as np
    >>> w = 2 * np.pi * 6.78e6
    >>> z = np.array([[1.5 + 1j * w * 2.5e-6, 1j * w * 0.17e-6],
    ...               [1j * w * 0.17e-6, 0.7 + 1j * w * 2.1e-6]])
    >>> tx = Compensation("series", capacitance=1 / (w**2 * 2.5e-6))
    >>> rx = Compensation("series", capacitance=1 / (w**2 * 2.1e-6))
    >>> z_s = input_impedance(z, 6.78e6, 10.0, tx, rx)  # a matched source
    >>> op = operating_point(z, 6.78e6, 10.0, tx, rx, available_power=1.0,
    ...                      source_impedance=z_s)
    >>> round(float(op.input_power), 4), round(float(op.load_power), 4)
    (1.0, 0.7156)
    >>> np.round(np.abs(op.capacitor_voltage), 1)  # peak voltage on the TX and RX capacitor
    array([59.5, 33.8])
    """
    checked = _checked(z, frequency, load, tx, rx)
    z_s = passive_impedance(source_impedance, "source_impedance")
    v_s = open_circuit_voltage(source_voltage, available_power, z_s)
    unit = solve_per_ampere(*checked)
    i_in = v_s / (z_s + unit.input_impedance)
    return OperatingPoint(
        input_impedance=np.broadcast_to(unit.input_impedance, np.shape(i_in)),
        input_voltage=unit.input_impedance * i_in, input_current=i_in,
        load_voltage=unit.load_voltage * i_in, load_current=unit.load_current * i_in,
        coil_voltage=unit.coil_voltage * i_in[..., None],
        coil_current=unit.coil_current * i_in[..., None],
        capacitor_voltage=unit.capacitor_voltage * i_in[..., None],
        capacitor_current=unit.capacitor_current * i_in[..., None])


def best_resistive_load(z, frequency, tx: Compensation | None = None,
                        rx: Compensation | None = None) -> ResistiveOptimum:
    """The load resistance of maximum efficiency and that efficiency.

    Parameters
    ----------
    z : array_like, shape (..., 2, 2)
        Impedance matrix of the bare coils (TX is port 1) [ohm]; Re(z_11) > 0.
    frequency : float or array_like
        Frequency [Hz], broadcasting against the leading axes of ``z``.
    tx, rx : Compensation, optional
        The TX and RX capacitor; None for none.

    Returns
    -------
    ResistiveOptimum
        ``resistance`` [ohm] and ``efficiency`` [1], over real loads R >= 0 only (a
        rectifier's input is close to resistive).

    Notes
    -----
    With Z the compensated two-port (:func:`compensated_z`) and I_1 = 1, the efficiency
    at a resistive load R is

        eta(R) = |Z_21|^2 R / (a R^2 + b R + c),   a = Re Z_11,
        b = 2 Re Z_11 Re Z_22 - Re(Z_12 Z_21),   c = Re Z_11 |Z_22|^2 - Re(Z_12 Z_21 Z_22*),

    largest at R_opt = sqrt(c / a), where eta = |Z_21|^2 / (b + 2 sqrt(a c)). For a
    series-compensated RX at resonance this is R_opt = R_2 sqrt(1 + k^2 Q_1 Q_2) and the
    maximum efficiency of Zargham and Gulak (2012); a detuned RX wants a complex load,
    which this optimum does not give it.

    Examples
    --------
    >>> import numpy as np
    >>> w = 2 * np.pi * 6.78e6
    >>> z = np.array([[1.5 + 1j * w * 2.5e-6, 1j * w * 0.17e-6],
    ...               [1j * w * 0.17e-6, 0.7 + 1j * w * 2.1e-6]])
    >>> rx = Compensation("series", capacitance=1 / (w**2 * 2.1e-6))
    >>> opt = best_resistive_load(z, 6.78e6, rx=rx)
    >>> round(float(opt.resistance), 3), round(float(opt.efficiency), 4)
    (4.997, 0.7542)
    """
    zc = compensated_z(z, frequency, tx, rx)
    return ResistiveOptimum(*resistive_optimum(lossy_input(zc)))


def detuning_cost(z, frequency, load, fixed: tuple[Compensation | None, Compensation | None],
                  tuned: tuple[Compensation | None, Compensation | None], *,
                  source_impedance=0.0) -> DetuningCost:
    """What fixed capacitors cost when they no longer fit the coils.

    Parameters
    ----------
    z : array_like, shape (..., 2, 2)
        Impedance matrix of the coils as they are now (bent skin, metal nearby) [ohm].
    frequency : float or array_like
        Frequency [Hz], broadcasting against the leading axes of ``z``.
    load : complex or array_like
        Load impedance Z_L [ohm], finite with Re(Z_L) >= 0.
    fixed : (Compensation or None, Compensation or None)
        The TX and RX capacitors actually fitted (chosen for other coils, or rounded to
        standard values).
    tuned : (Compensation or None, Compensation or None)
        The TX and RX capacitors the coils ``z`` should have, e.g. from
        :func:`wptskin.circuit.tuning.compensate` applied to ``z``.
    source_impedance : complex or array_like, optional
        Source impedance [ohm] for the comparison of load power (default 0, a voltage
        source).

    Returns
    -------
    DetuningCost
        Efficiencies with the fixed and the tuned capacitors at ``load``, the best
        resistive load with the fixed ones, the ratio of load powers from the same
        source, and the shift of each side's resonant frequency.

    Notes
    -----
    The cost is measured at the same load, frequency and source: the efficiency lost is
    ``efficiency_tuned - efficiency`` (absolute, see :attr:`DetuningCost.efficiency_loss`)
    and the power lost is ``1 - load_power_ratio``. ``efficiency_best_resistance`` says
    how much of the loss a new load resistance (e.g. a regulator's operating point) wins
    back without new capacitors. With a series TX capacitor the TX detuning changes only
    the input reactance: it costs load power and power factor, never efficiency.

    Examples
    --------
    The TX inductance of a series-series link grows by 3 % when the skin bends:

    >>> import numpy as np
    >>> f = 6.78e6
    >>> w = 2 * np.pi * f
    >>> def coils(l_tx):
    ...     return np.array([[1.5 + 1j * w * l_tx, 1j * w * 0.17e-6],
    ...                      [1j * w * 0.17e-6, 0.7 + 1j * w * 2.1e-6]])
    >>> def caps(l_tx):
    ...     return (Compensation("series", capacitance=1 / (w**2 * l_tx)),
    ...             Compensation("series", capacitance=1 / (w**2 * 2.1e-6)))
    >>> cost = detuning_cost(coils(2.575e-6), f, 10.0, caps(2.5e-6), caps(2.575e-6))
    >>> round(float(cost.efficiency_loss), 12), round(float(cost.load_power_ratio), 3)
    (0.0, 0.801)
    >>> np.round(cost.resonance_shift / 1e3, 1)  # [kHz]
    array([-99.5,   0. ])
    """
    z_s = passive_impedance(source_impedance, "source_impedance")
    fixed, tuned = side_pair(fixed, "fixed"), side_pair(tuned, "tuned")
    z, omega, load, *_ = _checked(z, frequency, load, *tuned)
    now = solve_per_ampere(*_checked(z, frequency, load, *fixed))
    ref = solve_per_ampere(z, omega, load, *tuned)
    power_now = np.abs(now.load_current / (z_s + now.input_impedance)) ** 2
    power_ref = np.abs(ref.load_current / (z_s + ref.input_impedance)) ** 2
    best = ResistiveOptimum(*resistive_optimum(lossy_input(compensated(z, omega, *fixed))))
    shift = resonant_frequencies(z, omega, fixed) - resonant_frequencies(z, omega, tuned)
    return DetuningCost(efficiency=now.efficiency, efficiency_tuned=ref.efficiency,
                        best_resistance=best.resistance,
                        efficiency_best_resistance=best.efficiency,
                        load_power_ratio=power_now / power_ref, resonance_shift=shift)


# --- validation (the checks themselves are in circuit/_checks.py) ---------------------------

def _checked(z, frequency, load, tx, rx):
    """Validate the inputs of a link at a load; return them as arrays."""
    for name, comp in (("tx", tx), ("rx", rx)):
        if comp is not None and not isinstance(comp, Compensation):
            raise InputError(f"`{name}` must be a Compensation or None; got {comp!r}.")
    z, omega = two_port(z), angular_frequency(frequency)
    load = passive_impedance(load, "load")
    check_broadcast(z, omega, load, tx, rx)
    return z, omega, load, tx, rx
