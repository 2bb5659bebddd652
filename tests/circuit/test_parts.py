"""Part records: datasheet fits, derived properties and validation."""

import dataclasses

import numpy as np
import pytest

from wptskin.circuit.parts import (
    BOLTZMANN_VOLTAGE,
    PART_KINDS,
    PARTS,
    Battery,
    BatteryManager,
    ClassDAmplifier,
    Diode,
    LinearRegulator,
    Switch,
)
from wptskin.errors import InputError

PMEG = PARTS["PMEG6010"]
SWITCH = Switch("s", on_resistance=0.02, gate_charge=1e-9)


def diode(**changes):
    base = {"name": "d", "saturation_current": 1e-6, "emission_coefficient": 1.2,
            "series_resistance": 0.05, "junction_capacitance": 50e-12}
    return Diode(**(base | changes))


def regulator(**changes):
    base = {"name": "r", "output_voltage": 5.0, "dropout": ((0.0, 0.05), (1.0, 0.3)),
            "ground_current": ((0.0, 1e-3), (1.0, 10e-3)), "max_input_voltage": 20.0,
            "current_limit": 1.0}
    return LinearRegulator(**(base | changes))


def manager(**changes):
    base = {"name": "m", "path_efficiency": 0.9, "charge_efficiency": 0.8,
            "boost_efficiency": 0.85, "charge_current": 0.1}
    return BatteryManager(**(base | changes))


# --- Diode -------------------------------------------------------------------------------------

def test_boltzmann_voltage():
    # k T / q at 298.15 K from the exact SI constants: 25.693 mV.
    assert BOLTZMANN_VOLTAGE == pytest.approx(0.0256926, rel=1e-5, abs=0)


@pytest.mark.parametrize(("current", "datasheet"), [(0.01, 0.31), (0.1, 0.40), (1.0, 0.53)])
def test_pmeg6010_reproduces_its_datasheet_points(current, datasheet):
    # The fit's target points, read off the typical V_F curve; reading a log-scale curve is
    # good to about 10 mV, which is what the three-parameter fit is asked to match.
    assert float(PMEG.voltage(current)) == pytest.approx(datasheet, rel=0, abs=0.010)


def test_diode_voltage_closed_form():
    d = diode()
    i = np.array([0.0, 1e-6, 1e-3, 0.5])
    expected = 1.2 * BOLTZMANN_VOLTAGE * np.log(1 + i / 1e-6) + 0.05 * i
    assert d.voltage(0.0) == 0.0
    np.testing.assert_allclose(d.voltage(i), expected, rtol=1e-14, atol=0)
    assert d.voltage(i).shape == (4,)


def test_diode_capacitance():
    d = diode(junction_capacitance=60e-12, junction_potential=0.5, grading=0.33)
    # C_j0 / (1 + V_R / V_j)^m; forward bias is clamped to zero reverse voltage.
    assert float(d.capacitance(0.0)) == 60e-12
    assert float(d.capacitance(-0.3)) == 60e-12
    assert float(d.capacitance(2.0)) == pytest.approx(60e-12 / 5.0 ** 0.33, rel=1e-14, abs=0)
    # The PMEG6010's assumed C_j0 against the datasheet curve it came from, "about
    # 32 pF at 1 V": 60 pF / sqrt(3.5) = 32.1 pF; "about" read as +-1 pF.
    assert float(PMEG.capacitance(1.0)) == pytest.approx(32e-12, rel=0, abs=1e-12)


def test_spice_parameters():
    params = PMEG.spice_parameters()
    assert set(params) == {"IS", "N", "RS", "CJO", "VJ", "M", "BV"}
    assert params == {"IS": 2.4e-6, "N": 1.44, "RS": 0.049, "CJO": 60e-12, "VJ": 0.4,
                      "M": 0.5, "BV": 60.0}


@pytest.mark.parametrize(("key", "value", "message"), [
    ("saturation_current", 0.0, "`saturation_current` must be a positive current"),
    ("saturation_current", -1e-9, "`saturation_current` must be a positive current"),
    ("emission_coefficient", 0.0, "`emission_coefficient` must be a positive dimensionless"),
    ("junction_potential", -0.4, "`junction_potential` must be a positive voltage"),
    ("breakdown_voltage", np.nan, "`breakdown_voltage` must be a positive voltage"),
    ("series_resistance", -0.01, "`series_resistance` must be a non-negative resistance"),
    ("junction_capacitance", -1e-12,
     "`junction_capacitance` must be a non-negative capacitance"),
    ("grading", -0.5, "`grading` must be a non-negative dimensionless"),
    ("series_resistance", np.inf, "`series_resistance` must be a non-negative resistance"),
])
def test_diode_validation(key, value, message):
    with pytest.raises(InputError, match=message):
        diode(**{key: value})


def test_records_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        PMEG.series_resistance = 0.0


# --- Switch and ClassDAmplifier ------------------------------------------------------------

@pytest.mark.parametrize(("key", "value", "message"), [
    ("on_resistance", 0.0, "`on_resistance` must be a positive resistance"),
    ("on_resistance", -0.1, "`on_resistance` must be a positive resistance"),
    ("gate_charge", -1e-9, "`gate_charge` must be a non-negative charge"),
    ("gate_voltage", 0.0, "`gate_voltage` must be a positive voltage"),
])
def test_switch_validation(key, value, message):
    base = {"name": "s", "on_resistance": 0.02, "gate_charge": 1e-9}
    with pytest.raises(InputError, match=message):
        Switch(**(base | {key: value}))


def test_switch_zero_gate_charge_allowed():
    assert Switch("s", on_resistance=0.02, gate_charge=0.0).gate_charge == 0.0


@pytest.mark.parametrize(("bridge", "switches", "path"), [("half", 2, 0.02), ("full", 4, 0.04)])
def test_amplifier_switches_and_path_resistance(bridge, switches, path):
    a = ClassDAmplifier("a", switch=SWITCH, bridge=bridge)
    assert a.switches == switches
    # R_on or 2 R_on: one float product.
    assert a.path_resistance == pytest.approx(path, rel=1e-15, abs=0)


def test_amplifier_defaults():
    a = ClassDAmplifier("a", switch=SWITCH)
    assert a.bridge == "full"
    assert a.zvs_inductance is None
    assert a.overhead_power == 0.0


@pytest.mark.parametrize(("key", "value", "message"), [
    ("bridge", "quarter", "`bridge` must be one of 'half', 'full'"),
    ("bridge", "Full", "`bridge` must be one of 'half', 'full'"),
    ("overhead_power", -0.1, "`overhead_power` must be a non-negative power"),
    ("zvs_inductance", 0.0, "`zvs_inductance` must be a positive inductance"),
    ("zvs_inductance", -1e-6, "`zvs_inductance` must be a positive inductance"),
    ("zvs_resistance", -0.1, "`zvs_resistance` must be a non-negative resistance"),
])
def test_amplifier_validation(key, value, message):
    with pytest.raises(InputError, match=message):
        ClassDAmplifier("a", switch=SWITCH, **{key: value})


# --- LinearRegulator -----------------------------------------------------------------------

def test_regulator_tables_become_tuples():
    r = regulator(dropout=np.array([[0.0, 0.05], [1.0, 0.3]]), ground_current=[[0.5, 2e-3]])
    assert r.dropout == ((0.0, 0.05), (1.0, 0.3))
    assert r.ground_current == ((0.5, 2e-3),)
    assert all(isinstance(x, float) for row in r.dropout for x in row)
    hash(r)  # frozen and hashable once the tables are tuples


@pytest.mark.parametrize("key", ["dropout", "ground_current"])
@pytest.mark.parametrize("table", [
    ((1.0, 0.3), (0.0, 0.05)),                # decreasing currents
    ((0.5, 0.3), (0.5, 0.4)),                 # repeated current
    ((0.0, -0.05), (1.0, 0.3)),               # negative value
    ((-0.1, 0.05), (1.0, 0.3)),               # negative current
    ((0.0, 0.05, 1.0), (1.0, 0.3, 2.0)),      # three columns
    (0.0, 0.05),                              # one-dimensional
    (),                                       # empty
    ((0.0, np.nan), (1.0, 0.3)),              # not finite
    ((0.0, 0.05), (np.inf, 0.3)),             # not finite
], ids=["decreasing", "repeated", "negative-value", "negative-current", "three-columns",
        "1-D", "empty", "nan", "inf"])
def test_regulator_table_validation(key, table):
    with pytest.raises(InputError, match=f"`{key}` must be rows of \\(current \\[A\\], value\\)"):
        regulator(**{key: table})


@pytest.mark.parametrize(("key", "value", "message"), [
    ("output_voltage", 0.0, "`output_voltage` must be a positive voltage"),
    ("max_input_voltage", -1.0, "`max_input_voltage` must be a positive voltage"),
    ("current_limit", 0.0, "`current_limit` must be a positive current"),
    ("current_limit", np.nan, "`current_limit` must be a positive current"),
])
def test_regulator_scalar_validation(key, value, message):
    with pytest.raises(InputError, match=message):
        regulator(**{key: value})


# --- BatteryManager and Battery ------------------------------------------------------------

@pytest.mark.parametrize("key", ["path_efficiency", "charge_efficiency", "boost_efficiency"])
@pytest.mark.parametrize("value", [0.0, -0.2, 1.0000001, 1.5, np.nan])
def test_manager_efficiency_outside_unit_interval(key, value):
    with pytest.raises(InputError, match=f"`{key}` must be in \\(0, 1\\]"):
        manager(**{key: value})


@pytest.mark.parametrize("key", ["path_efficiency", "charge_efficiency", "boost_efficiency"])
def test_manager_efficiency_of_one_allowed(key):
    assert getattr(manager(**{key: 1.0}), key) == 1.0


@pytest.mark.parametrize(("key", "value", "message"), [
    ("charge_current", -0.1, "`charge_current` must be a non-negative current"),
    ("quiescent_current", -1e-3, "`quiescent_current` must be a non-negative current"),
])
def test_manager_current_validation(key, value, message):
    with pytest.raises(InputError, match=message):
        manager(**{key: value})


def test_battery_energy():
    # The paper's 100 mAh cell: 360 C at 3.7 V = 1332 J (product of two floats).
    cell = PARTS["LiPo 100mAh"]
    assert cell.capacity == pytest.approx(360.0, rel=1e-15, abs=0)
    assert cell.energy == pytest.approx(360.0 * 3.7, rel=1e-15, abs=0)
    assert Battery("b", capacity=7200.0, voltage=3.6).energy == pytest.approx(
        25920.0, rel=1e-15, abs=0)


@pytest.mark.parametrize(("key", "value", "message"), [
    ("capacity", 0.0, "`capacity` must be a positive charge"),
    ("capacity", -360.0, "`capacity` must be a positive charge"),
    ("voltage", 0.0, "`voltage` must be a positive voltage"),
    ("voltage", np.inf, "`voltage` must be a positive voltage"),
])
def test_battery_validation(key, value, message):
    with pytest.raises(InputError, match=message):
        Battery(**({"name": "b", "capacity": 360.0, "voltage": 3.7} | {key: value}))


# --- PARTS -------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(PARTS))
def test_every_part_is_a_known_kind(name):
    part = PARTS[name]
    assert isinstance(part, tuple(PART_KINDS.values()))
    assert part.name == name
    assert part.source


def test_part_kinds():
    assert PART_KINDS == {"diode": Diode, "switch": Switch, "amplifier": ClassDAmplifier,
                          "regulator": LinearRegulator, "battery_manager": BatteryManager,
                          "battery": Battery}
    # The paper's chain has one record of every kind.
    kinds = {type(part) for part in PARTS.values()}
    assert kinds == set(PART_KINDS.values())
    assert PARTS["EPC9065"].switch is PARTS["EPC2007C"]


@pytest.mark.parametrize("table", [[(0, 1), (1,)], [("a", 1)]])
def test_ragged_or_text_tables_are_input_errors(table):
    with pytest.raises(InputError, match="`dropout` must be rows of"):
        LinearRegulator("x", output_voltage=5.0, dropout=table, ground_current=((0, 0),),
                        max_input_voltage=26, current_limit=1.5)
