import dataclasses

import pytest

from wptskin.errors import InputError
from wptskin.sweep import PARAMETERS, apply_parameters, parameters_for
from wptskin.sweep.parameters import check_parameters, parameter_dimension
from wptskin.units import SI_UNITS

# name -> (value applied, how to read it back from the design)
EXPECTED = {
    "tx.width": (0.03, lambda d: d.tx.width),
    "tx.length": (0.5, lambda d: d.tx.length),
    "tx.turns": (3.0, lambda d: d.tx.turns),
    "tx.pitch": (0.004, lambda d: d.tx.pitch),
    "tx.wire_radius": (0.0008, lambda d: d.tx.wire_radius),
    "rx.outer": (0.035, lambda d: (d.rx.length, d.rx.width)),
    "rx.turns": (3.0, lambda d: d.rx.turns),
    "rx.pitch": (0.0007, lambda d: d.rx.pitch),
    "rx.wire_radius": (0.0002, lambda d: d.rx.wire_radius),
    "tx_rx_distance": (0.015, lambda d: d.tx_rx_distance),
    "frequency": (6.0e6, lambda d: d.frequency),
    "power.supply_voltage": (12.0, lambda d: d.power.supply_voltage),
    "tuning.tx_capacitance": (2e-10, lambda d: d.tuning.tx_capacitance),
    "tuning.rx_capacitance": (3e-10, lambda d: d.tuning.rx_capacitance),
    "units.count": (4.0, lambda d: float(len(d.units))),
}
# these have no value to undo to (capacitors computed, not set; units placed anew):
# test_tuning_capacitances_and_the_number_of_units checks them
NO_UNDO = {"tuning.tx_capacitance", "tuning.rx_capacitance", "units.count"}


def test_every_registry_entry_is_tested_and_has_a_known_dimension():
    assert set(EXPECTED) == set(PARAMETERS)
    for p in PARAMETERS.values():
        assert p.dimension in SI_UNITS and f"[{p.unit}]" in p.description


@pytest.mark.parametrize("name", sorted(set(EXPECTED) - NO_UNDO))
def test_each_parameter_changes_only_its_fields(design, name):
    value, read = EXPECTED[name]
    changed = apply_parameters(design, {name: value})
    expected = (value, value) if name == "rx.outer" else value
    assert read(changed) == expected and read(design) != expected
    # everything else is untouched: undo the change and compare
    undo = PARAMETERS[name].apply(changed, read(design)[0] if name == "rx.outer"
                                  else read(design))
    assert undo == design
    assert PARAMETERS[name].apply(design, value) == changed


def test_values_with_units(design):
    changed = apply_parameters(design, {"tx.width": "3 cm", "frequency": "6.5 MHz"})
    assert changed.tx.width == pytest.approx(0.03, rel=1e-12, abs=0)
    assert changed.frequency == pytest.approx(6.5e6, rel=1e-12, abs=0)


def test_unit_positions(design):
    params = parameters_for(design)
    names = [f"unit.{u.name}.position" for u in design.units]
    assert all(n in params for n in names)
    assert parameter_dimension("unit.whatever.position") == "length"
    changed = apply_parameters(design, {"unit.unit 2.position": 0.35})
    assert [u.position for u in changed.units] == [0.2, 0.35, 0.55]
    assert [u.name for u in changed.units] == [u.name for u in design.units]


def test_changes_apply_together(design):
    # unit 2 moved alone to 0.52 m overlaps the fixed unit (0.55 m); moved together with
    # the fixed unit to 0.3 m the design is valid: the change is checked as a whole
    with pytest.raises(InputError, match="coils overlap"):
        apply_parameters(design, {"unit.unit 2.position": 0.52})
    changed = apply_parameters(design, {"unit.unit 2.position": 0.52,
                                        "unit.fixed unit.position": 0.3})
    assert [u.position for u in changed.units] == [0.2, 0.52, 0.3]


def test_unknown_name_lists_allowed_and_suggests(design):
    with pytest.raises(InputError, match=r"`tx.widht` must be a sweepable parameter, one of "
                       r"`tx.width`.*`unit.unit 1.position`.*Did you mean `tx.width`\?"):
        apply_parameters(design, {"tx.widht": 0.03})
    with pytest.raises(InputError, match="`unit.unit 9.position` must be a sweepable"):
        apply_parameters(design, {"unit.unit 9.position": 0.3})
    with pytest.raises(InputError, match="Did you mean `tx_rx_distance`"):
        parameter_dimension("tx_rx_distanse")


def test_supply_voltage_needs_a_power_chain(design):
    bare = dataclasses.replace(design, power=None)
    with pytest.raises(InputError, match="`power.supply_voltage` must be swept on a design "
                       "with a power chain"):
        apply_parameters(bare, {"power.supply_voltage": 12.0})
    with pytest.raises(InputError, match="power chain"):
        check_parameters(bare, ["power.supply_voltage"])


@pytest.mark.parametrize(("values", "match"), [
    ({"tx_rx_distance": 0.001}, r"the parameters tx_rx_distance = 0.001 m must give a valid "
     r"design; "
     r"got: `tx_rx_distance` must exceed .* or the wires touch"),
    ({"tx.turns": 0.5}, r"tx.turns = 0.5 must give a valid design"),
    ({"rx.outer": 0.3}, r"rx.outer = 0.3 m must give a valid design; got: `position` of unit"),
    ({"tx.width": 0.03, "tx.pitch": 0.001}, r"tx.width = 0.03 m, tx.pitch = 0.001 m must "
     r"give a valid design"),
    ({"frequency": -1.0}, r"frequency = -1 Hz must give a valid design; got: `frequency` must "
     r"be a positive frequency"),
    ({"tx.width": float("nan")}, r"`tx.width` must be a finite number in m; got nan"),
    ({"tx.width": "3 kg"}, r"`tx.width` must be a length"),
    ({"tx.width": [0.02, 0.03]}, r"`tx.width` must be a finite number in m"),
])
def test_invalid_values_surface_as_input_error_naming_the_parameter(design, values, match):
    with pytest.raises(InputError, match=match):
        apply_parameters(design, values)


def test_the_old_name_distance_is_tx_rx_distance_with_a_warning(design):
    def warned(call):
        with pytest.warns(DeprecationWarning) as caught:
            value = call()
        assert [str(w.message) for w in caught] == [
            "the parameter `distance` is deprecated; use `tx_rx_distance`"]
        assert caught[0].filename == __file__  # the warning points at the caller
        return value

    assert warned(lambda: parameter_dimension("distance")) == "length"
    assert warned(lambda: apply_parameters(design, {"distance": 0.015})).tx_rx_distance == 0.015
    warned(lambda: check_parameters(design, ["distance"]))
