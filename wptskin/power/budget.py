r"""The power budget: from the DC supply to the load of every joint unit.

Level 3. The chain is: DC supply -> class-D amplifier (:mod:`wptskin.circuit.amplifier`)
-> drive loop -> TX resonator -> RX coils (the link, :class:`wptskin.link.Link`) ->
full-bridge rectifiers (:mod:`wptskin.circuit.rectifier`) -> linear regulators
(:mod:`wptskin.circuit.regulator`) -> battery boards -> loads. Each stage is a function
of its own; this module only connects them.

Operating point
---------------
A linear regulator draws the current its load needs, I_in = I_out + I_gnd(I_out),
whatever its input voltage; so each joint unit demands a DC current I_dc,k from its
rectifier, and the rectifier voltage V_dc,k is what the link makes of it. For trial
voltages V_dc,k the rectifiers are admittances Y_k = 1 / R_ac,k + j omega C_j,k
(:func:`~wptskin.circuit.rectifier.bridge_rectifier` at (V_dc,k, I_dc,k)); the amplifier
is a source V_1 behind R_path at the driven coil; the TX, when a drive loop feeds it, is
closed by its capacitor; solving (Z + Z_terminations) I = V gives the current through
each R_ac,k, which must equal the diodes' peak current pi I_dc,k / 2. The N equations in
the N voltages are solved by scipy's ``least_squares`` (trust-region reflective, the
voltages bounded to [0, 10 V_in,max] of the regulator). A unit whose
V_dc,k is below the regulator's V_out + V_do is *browned out*; above V_in,max it is out of
regulation too.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from wptskin._display import Display
from wptskin.circuit.amplifier import AmplifierLoss, amplifier_loss, fundamental_amplitude
from wptskin.circuit.rectifier import RectifierPoint, bridge_rectifier
from wptskin.circuit.regulator import RegulatorPoint, regulator_point
from wptskin.design import Design, PowerSpec
from wptskin.errors import InputError
from wptskin.link import Link

__all__ = ["UnitPower", "PowerBudget", "Chain", "unit_demand", "operating_point",
           "solve_chain", "power_budget", "chain_matrix", "output_capacitance",
           "supply_for_power"]


@dataclass(frozen=True, repr=False, kw_only=True)
class UnitPower(Display):
    """One joint unit's share of the budget.

    Attributes
    ----------
    name : str
        The unit.
    load_power : float
        Power delivered to the unit's load [W].
    manager_loss : float
        Loss in the battery board [W] (0 without one).
    charge_power : float
        Power into the cell [W].
    regulator : RegulatorPoint
        The regulator's operating point.
    rectifier : RectifierPoint
        The rectifier's.
    coil_current : complex
        Amplitude of the RX coil current [A].
    browned_out : bool
        The regulator is not in regulation (input below V_out + V_do, or above its
        maximum).
    """

    name: str
    load_power: float
    manager_loss: float
    charge_power: float
    regulator: RegulatorPoint
    rectifier: RectifierPoint
    coil_current: complex
    browned_out: bool


@dataclass(frozen=True, repr=False, kw_only=True)
class PowerBudget(Display):
    """Where every watt goes, at one operating point (SI units).

    Attributes
    ----------
    supply_voltage : float
        [V].
    supply_power : float
        DC power drawn from the supply [W].
    amplifier : AmplifierLoss
        The amplifier's losses.
    amplifier_output_power : float
        Power delivered into the driven coil [W].
    coil_names : tuple of str
        The coils of the link.
    coil_current : ndarray, shape (n,), complex
        Current amplitudes [A] (0 for coils left open).
    coil_loss : ndarray, shape (n,)
        |I|^2 R / 2 of each coil [W].
    metal_loss : float
        The rest of the link's loss: eddy currents in nearby metal [W].
    units : tuple of UnitPower
        Per joint unit.
    residual : float
        Largest relative mismatch of the rectifier currents at the solution.
    """

    _display_fields = ("supply_voltage", "supply_power", "delivered_power", "efficiency",
                       "amplifier_output_power", "metal_loss", "units", "residual")

    supply_voltage: float
    supply_power: float
    amplifier: AmplifierLoss
    amplifier_output_power: float
    coil_names: tuple
    coil_current: np.ndarray
    coil_loss: np.ndarray
    metal_loss: float
    units: tuple
    residual: float

    @property
    def delivered_power(self) -> float:
        """Total power to the joint units' loads and cells [W]."""
        return sum(u.load_power + u.charge_power for u in self.units)

    @property
    def efficiency(self) -> float:
        """Delivered power over supply power [1]."""
        return self.delivered_power / self.supply_power

    def stages(self) -> list[tuple[str, float]]:
        """The waterfall: ("DC supply", P_in), then each loss, then the delivered power.

        Every entry is a power [W]; the losses are positive and the supply equals their
        sum plus the delivered power (to rounding).
        """
        rows = [("DC supply", self.supply_power),
                ("amplifier: switch conduction", self.amplifier.conduction),
                ("amplifier: ZVS tank", self.amplifier.zvs),
                ("amplifier: gate drive", self.amplifier.gate),
                ("amplifier: logic and drivers", self.amplifier.overhead)]
        rows += [(f"coil {name}", float(loss)) for name, loss in zip(
            self.coil_names, self.coil_loss, strict=True) if loss > 0]
        if abs(self.metal_loss) > 1e-12:
            rows.append(("eddy currents in metal", self.metal_loss))
        rows += [(f"rectifier {u.name}", u.rectifier.diode_loss) for u in self.units]
        rows += [(f"regulator {u.name}", u.regulator.loss) for u in self.units]
        rows += [(f"battery board {u.name}", u.manager_loss) for u in self.units
                 if u.manager_loss]
        rows += [(f"delivered to {u.name}", u.load_power + u.charge_power)
                 for u in self.units]
        return rows


def unit_demand(spec: PowerSpec, index: int, charging: bool = False) -> tuple[float, float,
                                                                                float]:
    """The regulator output current a unit's load asks for.

    Returns
    -------
    (float, float, float)
        Regulator output current [A], the power reaching the load [W] and the charge
        power into the cell [W] (``charging``: the cell takes its charge current).
    """
    kind, value = spec.loads[index]
    v_out = spec.regulator.output_voltage
    load = value if kind == "power" else v_out**2 / value
    if spec.manager is None:
        return load / v_out, load, 0.0
    m = spec.manager
    charge = m.charge_current * spec.battery.voltage if charging else 0.0
    board_in = load / m.path_efficiency + charge / m.charge_efficiency
    return board_in / v_out + m.quiescent_current, load, charge


def output_capacitance(design: Design, link: Link) -> float:
    """The capacitor in series with the amplifier's output [F] (0: none).

    Only a drive loop gets one (the TX has its own tuning capacitor): the design's
    ``output_capacitance``, or by default the value that resonates the loop's
    self-inductance at the design frequency.
    """
    drive = link.indices("drive")
    if not drive:
        return 0.0
    fixed = design.power.output_capacitance
    if fixed is not None:
        return float(fixed)
    l_loop = float(link.inductance(design.frequency)[0, drive[0], drive[0]])
    return 1.0 / ((2 * np.pi * design.frequency) ** 2 * l_loop)


@dataclass(frozen=True, kw_only=True)
class Chain:
    """The link as the power chain sees it at the design frequency.

    Attributes
    ----------
    design : Design
        The design (with its power chain).
    z : ndarray, shape (n, n), complex
        Impedance matrix with every capacitor, the amplifier's output capacitor included
        [ohm].
    driven : int
        The coil the amplifier drives.
    rx : list of int
        The RX coils, in the order of the joint units.
    resistance : ndarray, shape (n,)
        Each coil's series resistance [ohm].
    names : tuple of str
        Coil names.
    """

    design: Design
    z: np.ndarray
    driven: int
    rx: list
    resistance: np.ndarray
    names: tuple


def chain_matrix(link: Link) -> Chain:
    """The link at the design frequency with every capacitor, ready for the chain.

    The driven coil is the drive loop if the design has one, in series with the
    amplifier's output capacitor (:func:`output_capacitance`; the TX is then closed by
    its own capacitor, which is in Z already), else the TX.
    """
    f = link.design.frequency
    z = link.impedance(np.array([f]))[0]
    driven = (link.indices("drive") or link.indices("tx"))[0]
    c_out = output_capacitance(link.design, link)
    if c_out > 0:
        z[driven, driven] += 1 / (2j * np.pi * f * c_out)
    return Chain(design=link.design, z=z, driven=driven, rx=link.indices("rx"),
                 resistance=link.resistance(np.array([f]))[0],
                 names=tuple(c.name for c in link.coils))


def _solve(z, driven, rx, source, r_source, admittances):
    """Currents for a source at ``driven`` and rectifier admittances at the RX coils."""
    mat = z.astype(complex).copy()
    mat[driven, driven] += r_source
    for i, y in zip(rx, admittances, strict=True):
        mat[i, i] += 1.0 / y
    rhs = np.zeros(len(z), dtype=complex)
    rhs[driven] = source
    return np.linalg.solve(mat, rhs)


def operating_point(design: Design, link: Link | None = None, currents=None,
                    charging=False) -> PowerBudget:
    """Solve the chain self-consistently for the DC power of every joint unit.

    Parameters
    ----------
    design : Design
        A design with a ``[power]`` table (:class:`~wptskin.design.PowerSpec`).
    link : Link, optional
        The link (a posture, metal...); default: the straight body's.
    currents : sequence of float, optional
        Regulator output currents [A] per unit, instead of the loads' demand.
    charging : bool or sequence of bool, optional
        Whether each unit's cell is being charged (adds its charge current).

    Returns
    -------
    PowerBudget

    Raises
    ------
    InputError
        If the design has no power chain.
    """
    if design.power is None:
        raise InputError("the design must have a [power] table for the power budget; got "
                         "none.", path=design.source)
    link = Link.from_design(design) if link is None else dataclasses.replace(link,
                                                                            design=design)
    return solve_chain(chain_matrix(link), currents, charging)


def solve_chain(chain: Chain, currents=None, charging=False) -> PowerBudget:
    """:func:`operating_point` on a prepared :class:`Chain` (for repeated solves)."""
    design, spec = chain.design, chain.design.power
    f, z, driven, rx = design.frequency, chain.z, chain.driven, chain.rx
    flags = np.broadcast_to(np.asarray(charging, dtype=bool), (len(rx),))
    demands = [unit_demand(spec, k, bool(flags[k])) for k in range(len(rx))]
    i_out = np.array([d[0] for d in demands] if currents is None else currents, dtype=float)
    reg = spec.regulator
    i_dc = np.array([max(regulator_point(reg, reg.output_voltage + 1, i).input_current,
                         1e-9) for i in i_out])
    v1 = fundamental_amplitude(spec.amplifier, spec.supply_voltage)
    r_src = spec.amplifier.path_resistance

    def points(v_dc):
        return [bridge_rectifier(spec.diode, max(v, 0.0), i) for v, i in
                zip(v_dc, i_dc, strict=True)]

    def residual(v_dc):
        rect = points(v_dc)
        cur = _solve(z, driven, rx, v1, r_src, [p.admittance(f) for p in rect])
        return np.array([(abs(cur[i] / (p.resistance * p.admittance(f))) - p.peak_current)
                         / p.peak_current for i, p in zip(rx, rect, strict=True)])

    start = np.full(len(rx), 2.0 * reg.output_voltage)
    sol = least_squares(residual, start, bounds=(0.0, 10 * reg.max_input_voltage),
                        xtol=1e-12, ftol=1e-12, gtol=1e-12)
    rect = points(sol.x)
    cur = _solve(z, driven, rx, v1, r_src, [p.admittance(f) for p in rect])
    p_source = 0.5 * float(np.real(v1 * np.conj(cur[driven])))
    amp = amplifier_loss(spec.amplifier, spec.supply_voltage, abs(cur[driven]), f)
    coil_loss = 0.5 * np.abs(cur) ** 2 * chain.resistance
    network = 0.5 * float(np.real(np.conj(cur) @ z @ cur))
    units = []
    for k, (i, p) in enumerate(zip(rx, rect, strict=True)):
        rp = regulator_point(reg, p.dc_voltage, i_out[k])
        _, load, charge = demands[k]
        board_in = rp.output_voltage * rp.output_current
        if spec.manager is None:
            load, manager_loss, charge = board_in, 0.0, 0.0
        elif currents is not None:  # a given current: the board passes what it gets
            m = spec.manager
            usable = max(board_in - m.quiescent_current * rp.output_voltage, 0.0)
            load, charge = min(load, usable * m.path_efficiency), 0.0
            manager_loss = board_in - load
        else:
            manager_loss = board_in - load - charge
        units.append(UnitPower(name=design.units[k].name, load_power=float(load),
                               manager_loss=float(manager_loss), charge_power=float(charge),
                               regulator=rp, rectifier=p, coil_current=complex(cur[i]),
                               browned_out=not rp.in_regulation))
    return PowerBudget(
        supply_voltage=spec.supply_voltage,
        supply_power=p_source - amp.conduction + amp.total,
        amplifier=amp, amplifier_output_power=p_source - amp.conduction,
        coil_names=chain.names, coil_current=cur,
        coil_loss=coil_loss, metal_loss=network - float(np.sum(coil_loss)),
        units=tuple(units), residual=float(np.max(np.abs(sol.fun), initial=0.0)))


def power_budget(design: Design) -> PowerBudget:
    """The budget of the straight body with the design's loads (cells not charging)."""
    return operating_point(design)



def supply_for_power(design: Design, supply_power: float, link: Link | None = None
                     ) -> tuple[float, PowerBudget]:
    """The supply voltage at which the chain draws ``supply_power`` [W], and its budget.

    Solved by Brent's method between 0.5 V and 10 times the design's supply voltage.

    Raises
    ------
    InputError
        If no voltage in that range draws the power.
    """
    from scipy.optimize import brentq

    link = Link.from_design(design) if link is None else link

    def at(volts):
        spec = dataclasses.replace(design.power, supply_voltage=volts)
        return operating_point(dataclasses.replace(design, power=spec), link)

    low, high = 0.5, 10 * design.power.supply_voltage
    gap = (at(low).supply_power - supply_power, at(high).supply_power - supply_power)
    if gap[0] * gap[1] > 0:
        raise InputError(f"`supply_power` must be drawn at some supply between {low:g} and "
                         f"{high:g} V; got {supply_power:g} W, outside "
                         f"{gap[0] + supply_power:.3g}-{gap[1] + supply_power:.3g} W.")
    volts = brentq(lambda v: at(v).supply_power - supply_power, low, high, xtol=1e-6)
    return float(volts), at(volts)
