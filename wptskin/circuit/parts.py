"""Components of the power chain: datasheet parameters in small frozen records.

Each record holds the values its stage model needs, in SI units, and names its source.
:data:`PARTS` holds the paper's components (Kanada et al. 2025, Fig. 1a: an EPC9065
class-D amplifier, PMEG6010 Schottky diodes, an MIC29150-5.0 regulator, a LiPo Rider
Plus and a 100 mAh LiPo cell); design files add their own in ``[parts.NAME]`` tables.

The values are *typical* values read from the manufacturers' datasheets (tables where
they exist, curves otherwise) and are approximate: a designer with the real part should
replace them. Where a datasheet gives no number the value is an assumption, said so in
the record's ``source``.
"""

from __future__ import annotations

from dataclasses import KW_ONLY, dataclass

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError

__all__ = ["Diode", "Switch", "ClassDAmplifier", "LinearRegulator", "BatteryManager",
           "Battery", "PARTS", "PART_KINDS", "BOLTZMANN_VOLTAGE"]

#: k T / q at 25 degC [V].
BOLTZMANN_VOLTAGE = 1.380649e-23 * 298.15 / 1.602176634e-19


@dataclass(frozen=True)
class Diode:
    """A diode: Shockley I-V with series resistance, and a junction capacitance.

    Parameters
    ----------
    name : str
        Part name.
    saturation_current : float
        I_s [A].
    emission_coefficient : float
        n [1].
    series_resistance : float
        R_s [ohm].
    junction_capacitance : float
        Zero-bias junction capacitance C_j0 [F].
    junction_potential : float
        V_j [V].
    grading : float
        Grading coefficient m [1]: C_j(V_R) = C_j0 / (1 + V_R / V_j)^m.
    breakdown_voltage : float
        Reverse breakdown [V].
    source : str
        Where the values come from.
    """

    name: str
    _: KW_ONLY
    saturation_current: float
    emission_coefficient: float
    series_resistance: float
    junction_capacitance: float
    junction_potential: float = 0.4
    grading: float = 0.5
    breakdown_voltage: float = 60.0
    source: str = ""

    def __post_init__(self) -> None:
        for key, dim in (("saturation_current", "current"),
                         ("emission_coefficient", "dimensionless"),
                         ("junction_potential", "voltage"), ("breakdown_voltage", "voltage")):
            _validate.positive(getattr(self, key), key, dim)
        for key, dim in (("series_resistance", "resistance"),
                         ("junction_capacitance", "capacitance"), ("grading", "dimensionless")):
            _validate.non_negative(getattr(self, key), key, dim)

    def voltage(self, current) -> np.ndarray:
        """Forward voltage at a forward current [V]: n V_T ln(1 + I / I_s) + I R_s."""
        i = np.asarray(current, dtype=float)
        return (self.emission_coefficient * BOLTZMANN_VOLTAGE
                * np.log1p(i / self.saturation_current) + i * self.series_resistance)

    def capacitance(self, reverse_voltage) -> np.ndarray:
        """Junction capacitance at a reverse voltage [F]."""
        v = np.maximum(np.asarray(reverse_voltage, dtype=float), 0.0)
        return self.junction_capacitance / (1 + v / self.junction_potential) ** self.grading

    def spice_parameters(self) -> dict:
        """The SPICE ``D`` model parameters (IS, N, RS, CJO, VJ, M, BV)."""
        return {"IS": self.saturation_current, "N": self.emission_coefficient,
                "RS": self.series_resistance, "CJO": self.junction_capacitance,
                "VJ": self.junction_potential, "M": self.grading,
                "BV": self.breakdown_voltage}


@dataclass(frozen=True)
class Switch:
    """A power transistor used as a switch.

    Parameters
    ----------
    name : str
        Part name.
    on_resistance : float
        R_DS(on) [ohm].
    gate_charge : float
        Total gate charge Q_G at ``gate_voltage`` [C].
    gate_voltage : float
        Gate drive voltage [V].
    source : str
        Where the values come from.
    """

    name: str
    _: KW_ONLY
    on_resistance: float
    gate_charge: float
    gate_voltage: float = 5.0
    source: str = ""

    def __post_init__(self) -> None:
        _validate.positive(self.on_resistance, "on_resistance", "resistance")
        _validate.non_negative(self.gate_charge, "gate_charge", "charge")
        _validate.positive(self.gate_voltage, "gate_voltage", "voltage")


@dataclass(frozen=True)
class ClassDAmplifier:
    """A voltage-mode class-D amplifier with a ZVS tank.

    Parameters
    ----------
    name : str
        Part name.
    switch : Switch
        Its transistors.
    bridge : {"half", "full"}
        Two switches (output 0..V_in) or four (differential, -V_in..V_in).
    overhead_power : float
        Logic, oscillator and gate-driver quiescent power [W].
    zvs_inductance : float or None
        The ZVS tank inductor across the switch node(s) [H]; None: no tank.
    zvs_resistance : float
        Its series resistance [ohm].
    source : str
        Where the values come from.
    """

    name: str
    _: KW_ONLY
    switch: Switch
    bridge: str = "full"
    overhead_power: float = 0.0
    zvs_inductance: float | None = None
    zvs_resistance: float = 0.0
    source: str = ""

    def __post_init__(self) -> None:
        _validate.one_of(self.bridge, ("half", "full"), "bridge")
        _validate.non_negative(self.overhead_power, "overhead_power", "power")
        if self.zvs_inductance is not None:
            _validate.positive(self.zvs_inductance, "zvs_inductance", "inductance")
        _validate.non_negative(self.zvs_resistance, "zvs_resistance", "resistance")

    @property
    def switches(self) -> int:
        """Number of transistors."""
        return 2 if self.bridge == "half" else 4

    @property
    def path_resistance(self) -> float:
        """Resistance in series with the output at any instant [ohm]: 1 or 2 switches."""
        return self.switch.on_resistance * (1 if self.bridge == "half" else 2)


def _table(values, name: str) -> np.ndarray:
    try:
        table = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as err:
        raise InputError(f"`{name}` must be rows of (current [A], value) numbers; got "
                         f"{values!r}.") from err
    if table.ndim != 2 or table.shape[1] != 2 or table.shape[0] < 1 or not np.all(
            np.isfinite(table)) or np.any(np.diff(table[:, 0]) <= 0) or np.any(table < 0):
        raise InputError(f"`{name}` must be rows of (current [A], value) with increasing, "
                         f"non-negative currents and values; got {values!r}.")
    return table


@dataclass(frozen=True)
class LinearRegulator:
    """A low-dropout linear regulator.

    Parameters
    ----------
    name : str
        Part name.
    output_voltage : float
        Regulated output [V].
    dropout : sequence of (float, float)
        Rows of (output current [A], dropout voltage [V]), interpolated linearly and
        held constant beyond the ends.
    ground_current : sequence of (float, float)
        Rows of (output current [A], ground current [A]), likewise.
    max_input_voltage : float
        Highest input voltage it regulates at [V].
    current_limit : float
        Output current limit [A].
    source : str
        Where the values come from.
    """

    name: str
    _: KW_ONLY
    output_voltage: float
    dropout: tuple
    ground_current: tuple
    max_input_voltage: float
    current_limit: float
    source: str = ""

    def __post_init__(self) -> None:
        _validate.positive(self.output_voltage, "output_voltage", "voltage")
        object.__setattr__(self, "dropout", tuple(map(tuple, _table(self.dropout,
                                                                    "dropout"))))
        object.__setattr__(self, "ground_current", tuple(map(tuple, _table(
            self.ground_current, "ground_current"))))
        _validate.positive(self.max_input_voltage, "max_input_voltage", "voltage")
        _validate.positive(self.current_limit, "current_limit", "current")


@dataclass(frozen=True)
class BatteryManager:
    """A power-path charger with a boost output (the joint unit's battery board).

    Parameters
    ----------
    name : str
        Part name.
    path_efficiency : float
        Output power over input power when the input supplies the load [1].
    charge_efficiency : float
        Power into the cell over the input power used for charging [1].
    boost_efficiency : float
        Output power over power drawn from the cell when it supplies the load [1].
    charge_current : float
        Charge current into the cell [A] while it is not full.
    quiescent_current : float
        Current the board draws from its 5 V input when idle [A].
    source : str
        Where the values come from.
    """

    name: str
    _: KW_ONLY
    path_efficiency: float
    charge_efficiency: float
    boost_efficiency: float
    charge_current: float
    quiescent_current: float = 0.0
    source: str = ""

    def __post_init__(self) -> None:
        for key in ("path_efficiency", "charge_efficiency", "boost_efficiency"):
            value = getattr(self, key)
            if not 0 < value <= 1:
                raise InputError(f"`{key}` must be in (0, 1]; got {value!r}.")
        _validate.non_negative(self.charge_current, "charge_current", "current")
        _validate.non_negative(self.quiescent_current, "quiescent_current", "current")


@dataclass(frozen=True)
class Battery:
    """A rechargeable cell.

    Parameters
    ----------
    name : str
        Part name.
    capacity : float
        Charge capacity [C] (100 mAh = 360 C).
    voltage : float
        Nominal voltage [V].
    source : str
        Where the values come from.
    """

    name: str
    _: KW_ONLY
    capacity: float
    voltage: float
    source: str = ""

    def __post_init__(self) -> None:
        _validate.positive(self.capacity, "capacity", "charge")
        _validate.positive(self.voltage, "voltage", "voltage")

    @property
    def energy(self) -> float:
        """Stored energy when full [J]."""
        return self.capacity * self.voltage


EPC2007C = Switch(
    "EPC2007C", on_resistance=0.024, gate_charge=1.6e-9, gate_voltage=5.0,
    source="EPC2007C datasheet: R_DS(on) 24 mOhm typ at V_GS = 5 V, Q_G 1.6 nC typ")

#: The paper's components and a few alternatives, by name.
PARTS = {
    "PMEG6010": Diode(
        "PMEG6010", saturation_current=2.4e-6, emission_coefficient=1.44,
        series_resistance=0.049, junction_capacitance=60e-12, junction_potential=0.4,
        grading=0.5, breakdown_voltage=60.0,
        source="Nexperia PMEG6010CEH datasheet, typical V_F curve read at 10 mA, 0.1 A "
               "and 1 A (0.31, 0.40, 0.53 V) and fitted; C_j0 ASSUMED from the typical "
               "diode-capacitance curve (about 32 pF at 1 V)"),
    "EPC2007C": EPC2007C,
    "EPC9065": ClassDAmplifier(
        "EPC9065", switch=EPC2007C, bridge="full", overhead_power=0.3,
        zvs_inductance=2.2e-6, zvs_resistance=0.1,
        source="EPC9065 development board (6.78 MHz ZVS class-D, differential mode); "
               "overhead and ZVS tank ASSUMED (the board's logic, oscillator and gate "
               "drivers, and its ZVS inductor, are not given in the paper)"),
    "MIC29150-5.0": LinearRegulator(
        "MIC29150-5.0", output_voltage=5.0,
        dropout=((0.0, 0.05), (0.1, 0.08), (0.75, 0.22), (1.5, 0.35)),
        ground_current=((0.0, 0.4e-3), (0.75, 8e-3), (1.5, 22e-3)),
        max_input_voltage=26.0, current_limit=1.5,
        source="Microchip MIC2915x datasheet DS20005685, typical dropout (80 mV at "
               "0.1 A, 220 mV at 0.75 A, 350 mV at 1.5 A) and ground current (8 mA at "
               "0.75 A, 22 mA at 1.5 A); 26 V operating input maximum"),
    "LiPo Rider Plus": BatteryManager(
        "LiPo Rider Plus", path_efficiency=0.92, charge_efficiency=0.85,
        boost_efficiency=0.88, charge_current=0.1, quiescent_current=5e-3,
        source="Seeed LiPo Rider Plus: efficiencies and quiescent current ASSUMED "
               "(typical of a switching charger with a boost output); charge current "
               "ASSUMED 1 C for the 100 mAh cell"),
    "LiPo 100mAh": Battery("LiPo 100mAh", capacity=0.1 * 3600, voltage=3.7,
                           source="the paper's 100 mAh LiPo backup cell, 3.7 V nominal"),
}

#: The record type of each ``kind`` a design file's ``[parts.NAME]`` table may have.
PART_KINDS = {"diode": Diode, "switch": Switch, "amplifier": ClassDAmplifier,
              "regulator": LinearRegulator, "battery_manager": BatteryManager,
              "battery": Battery}
