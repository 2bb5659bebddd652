"""The analytic power budget checked against an ngspice transient of the same chain.

Level 3. :func:`chain_circuit` writes the operating point of :func:`wptskin.power.budget.
operating_point` as a :class:`~wptskin.iotools.spice_chain.ChainCircuit`: the switching
bridge with its on-resistance, the coils as coupled inductors (K lines) with their
resistances and series capacitors (the amplifier's output capacitor on the drive loop),
the TX closed by its capacitor, a full-bridge of the design's diodes (SPICE ``D`` model:
I_s, n, R_s, C_j0, V_j, m) at every RX, and each regulator as the DC current sink it is
(its input current at the analytic point). ngspice runs to periodic steady state and
powers are averaged over whole periods (:func:`~wptskin.iotools.chain_simulation.
simulate_chain`); :func:`compare_with_spice` puts every stage side by side.

What the two models share and what they do not: both use the same L, M, R, C and diode
parameters. The analytic model keeps only the fundamental, takes the rectifier as
R_ac parallel to C_j and the bridge as a sinusoidal source behind R_path; the transient
has the square wave with its dead time (during which the switches' body diodes
conduct), the diodes' exact I-V and charge, and ripple. The rectifier's output
capacitor only sets the ripple: the transient uses at most 200 nF, started at the
analytic voltage, so that it settles within a few hundred periods.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin.design import Design
from wptskin.errors import InputError
from wptskin.iotools.atomic import atomic_path
from wptskin.iotools.chain_simulation import simulate_chain
from wptskin.iotools.spice_chain import ChainCircuit, chain_netlist
from wptskin.link import Link
from wptskin.power.budget import PowerBudget, chain_matrix, operating_point, output_capacitance

__all__ = ["chain_circuit", "StageComparison", "compare_with_spice", "write_netlist",
           "SPICE_FILTER"]

#: The largest rectifier output capacitor the transient uses [F].
SPICE_FILTER = 200e-9


def chain_circuit(design: Design, budget: PowerBudget, link: Link | None = None
                  ) -> ChainCircuit:
    """The chain of ``design`` at the operating point ``budget``, as a SPICE circuit.

    Raises
    ------
    InputError
        If the link has metal or a half-space (not lumped), parallel tuning or a TX
        self-capacitance (not written by the SPICE chain).
    """
    link = Link.from_design(design) if link is None else link
    if link.bodies or link.halfspace:
        raise InputError("the SPICE chain must be a lumped link; got metal bodies or a "
                         "half-space (their eddy currents have no lumped model here).")
    tuning = design.tuning
    if tuning is None or tuning.tx != "series" or tuning.rx != "series" or (
            tuning.tx_self_capacitance):
        raise InputError("the SPICE chain must have series-tuned TX and RX without TX "
                         "self-capacitance; got another tuning.")
    f = design.frequency
    spec = design.power
    chain = chain_matrix(link)
    caps = link.capacitances()["series"].copy()
    c_out = output_capacitance(design, link)
    if c_out > 0:
        caps[chain.driven] = c_out
    terminated = tuple(link.indices("tx")) if link.indices("drive") else ()
    return ChainCircuit(
        frequency=f, supply_voltage=spec.supply_voltage, bridge=spec.amplifier.bridge,
        switch_resistance=spec.amplifier.switch.on_resistance, names=chain.names,
        inductance=link.inductance(np.array([f]))[0], resistance=chain.resistance,
        series_capacitance=caps, driven=chain.driven, loaded=tuple(chain.rx),
        terminated=terminated, diode=spec.diode.spice_parameters(),
        filter_capacitance=min(spec.filter_capacitance, SPICE_FILTER),
        load_current=tuple(u.regulator.input_current for u in budget.units),
        load_resistance=(None,) * len(budget.units),
        initial_output_voltage=tuple(u.rectifier.dc_voltage for u in budget.units))


@dataclass(frozen=True, kw_only=True)
class StageComparison:
    """One quantity from both models.

    Attributes
    ----------
    name : str
        The stage.
    unit : str
        "W" or "V".
    analytic, spice : float
        The two values.
    reference : float
        What the difference is measured against: the supply power for powers (so that
        the difference is in points of the input), the value itself for voltages.
    """

    name: str
    unit: str
    analytic: float
    spice: float
    reference: float

    @property
    def difference(self) -> float:
        """(spice - analytic) / reference [1]."""
        return (self.spice - self.analytic) / self.reference


def compare_with_spice(design: Design, link: Link | None = None, settle_periods: int = 600,
                       average_periods: int = 20, steps_per_period: int = 200
                       ) -> list[StageComparison]:
    """Every stage of the analytic budget next to the ngspice transient's.

    Returns
    -------
    list of StageComparison
        Supply power; the amplifier's output power; each coil's loss; per unit the
        rectifier's input power, its loss, its DC output power and its DC voltage.
        The amplifier's gate drive, ZVS tank and overhead are not in the transient and
        are left out of its supply power (they are added back to compare like with like).
    """
    link = Link.from_design(design) if link is None else link
    budget = operating_point(design, link)
    sim = simulate_chain(chain_circuit(design, budget, link), settle_periods,
                         average_periods, steps_per_period)
    amp = budget.amplifier
    extra = amp.zvs + amp.gate + amp.overhead
    ref = budget.supply_power
    rows = [StageComparison(name="DC supply", unit="W", analytic=budget.supply_power,
                            spice=sim.supply_power + extra, reference=ref),
            StageComparison(name="amplifier output", unit="W",
                            analytic=budget.amplifier_output_power,
                            spice=sim.amplifier_output_power, reference=ref),
            StageComparison(name="switch conduction", unit="W", analytic=amp.conduction,
                            spice=sim.switch_loss, reference=ref)]
    for i, name in enumerate(budget.coil_names):
        if budget.coil_loss[i] > 0:
            rows.append(StageComparison(name=f"coil {name}", unit="W",
                                        analytic=float(budget.coil_loss[i]),
                                        spice=float(sim.coil_loss[i]), reference=ref))
    for k, unit in enumerate(budget.units):
        r = unit.rectifier
        rows += [StageComparison(name=f"rectifier input {unit.name}", unit="W",
                                 analytic=r.input_power,
                                 spice=float(sim.rectifier_input_power[k]), reference=ref),
                 StageComparison(name=f"rectifier loss {unit.name}", unit="W",
                                 analytic=r.diode_loss,
                                 spice=float(sim.rectifier_loss[k]), reference=ref),
                 StageComparison(name=f"DC output {unit.name}", unit="W",
                                 analytic=r.dc_voltage * r.dc_current,
                                 spice=float(sim.dc_output_power[k]), reference=ref),
                 StageComparison(name=f"DC voltage {unit.name}", unit="V",
                                 analytic=r.dc_voltage,
                                 spice=float(sim.dc_voltage[k]), reference=r.dc_voltage)]
    return rows


def write_netlist(design: Design, path, settle_periods: int = 600, average_periods: int = 20,
                  steps_per_period: int = 200, link: Link | None = None):
    """Write the chain's transient netlist at the design's operating point; return the path.

    The file runs as it is (``ngspice -b FILE``) for ``settle_periods + average_periods``
    periods with a largest step of T / ``steps_per_period``; the regulators are the
    current sinks of the analytic point and the output capacitors start at its voltages.
    """
    from pathlib import Path

    link = Link.from_design(design) if link is None else link
    circuit = chain_circuit(design, operating_point(design, link), link)
    period = 1.0 / design.frequency
    text = chain_netlist(circuit, (settle_periods + average_periods) * period,
                         period / steps_per_period)
    target = Path(path)
    with atomic_path(target) as tmp:
        tmp.write_text(text)
    return target
