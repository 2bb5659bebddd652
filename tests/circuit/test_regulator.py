"""The linear regulator: table look-ups, regulation boundaries and loss."""

import numpy as np
import pytest

from wptskin.circuit.parts import PARTS, LinearRegulator
from wptskin.circuit.regulator import (
    RegulatorPoint,
    dropout_voltage,
    ground_current,
    minimum_input_voltage,
    regulator_point,
)
from wptskin.errors import InputError

MIC = PARTS["MIC29150-5.0"]

# A regulator with round numbers, so interpolated values are known by hand.
LDO = LinearRegulator("test LDO", output_voltage=3.3,
                      dropout=((0.1, 0.1), (0.5, 0.3), (1.0, 0.5)),
                      ground_current=((0.0, 1e-3), (1.0, 11e-3)),
                      max_input_voltage=16.0, current_limit=1.0)


# --- table look-ups ----------------------------------------------------------------------------

@pytest.mark.parametrize(("current", "expected"),
                         [(0.1, 0.1), (0.3, 0.2), (0.5, 0.3), (0.75, 0.4), (1.0, 0.5)])
def test_dropout_interpolation(current, expected):
    # Linear between the rows (0.1, 0.1), (0.5, 0.3), (1.0, 0.5): rounding only.
    assert dropout_voltage(LDO, current) == pytest.approx(expected, rel=1e-14, abs=0)


@pytest.mark.parametrize(("current", "expected"), [(0.0, 0.1), (-1.0, 0.1), (0.05, 0.1),
                                                   (1.2, 0.5), (10.0, 0.5)])
def test_dropout_held_beyond_the_table(current, expected):
    assert dropout_voltage(LDO, current) == expected


@pytest.mark.parametrize(("current", "expected"),
                         [(0.0, 1e-3), (0.25, 3.5e-3), (0.5, 6e-3), (1.0, 11e-3),
                          (-0.2, 1e-3), (3.0, 11e-3)])
def test_ground_current_interpolation_and_clamping(current, expected):
    # 1 mA + 10 mA / A inside the table, the end values outside: rounding only.
    assert ground_current(LDO, current) == pytest.approx(expected, rel=1e-14, abs=0)


def test_mic29150_table_values():
    # The datasheet points the record was read from, and one interpolated value:
    # 0.08 + (0.22 - 0.08) (0.4 - 0.1) / 0.65 at 0.4 A.
    assert dropout_voltage(MIC, 0.1) == 0.08
    assert dropout_voltage(MIC, 0.75) == 0.22
    assert dropout_voltage(MIC, 1.5) == 0.35
    assert dropout_voltage(MIC, 0.4) == pytest.approx(0.08 + 0.14 * 0.3 / 0.65, rel=1e-14,
                                                      abs=0)
    assert ground_current(MIC, 0.75) == 8e-3
    assert ground_current(MIC, 1.5) == 22e-3
    assert isinstance(dropout_voltage(MIC, np.float64(0.2)), float)


@pytest.mark.parametrize("current", [0.0, 0.1, 0.3, 1.0, 2.0])
def test_minimum_input_voltage(current):
    assert minimum_input_voltage(LDO, current) == 3.3 + dropout_voltage(LDO, current)


# --- operating points --------------------------------------------------------------------------

def check_balance(point):
    # Whatever the state: I_in = I_out + I_gnd, and the loss is the input power less the
    # output power, (V_in - V_out) I_out + V_in I_gnd = V_in I_in - V_out I_out (rounding).
    assert point.input_current == pytest.approx(point.output_current + point.ground_current,
                                                rel=1e-15, abs=0)
    expected = (point.input_voltage - point.output_voltage) * point.output_current \
        + point.input_voltage * point.ground_current
    assert point.loss == pytest.approx(expected, rel=1e-14, abs=0)
    balance = point.input_voltage * point.input_current \
        - point.output_voltage * point.output_current
    assert point.loss == pytest.approx(balance, rel=1e-12, abs=0)


@pytest.mark.parametrize("current", [0.0, 0.1, 0.3, 0.75, 1.0])
def test_in_regulation_exactly_at_the_boundary(current):
    v_min = minimum_input_voltage(LDO, current)
    point = regulator_point(LDO, v_min, current)
    assert isinstance(point, RegulatorPoint)
    assert point.in_regulation is True
    assert point.output_voltage == 3.3
    check_balance(point)


@pytest.mark.parametrize("current", [0.0, 0.1, 0.3, 0.75, 1.0])
def test_out_of_regulation_just_below(current):
    v_min = minimum_input_voltage(LDO, current)
    v_in = np.nextafter(v_min, 0.0)
    point = regulator_point(LDO, v_in, current)
    assert point.in_regulation is False
    # In dropout the pass transistor saturates: V_out = V_in - V_do.
    assert point.output_voltage == pytest.approx(v_in - dropout_voltage(LDO, current),
                                                 rel=1e-15, abs=0)
    assert point.output_voltage < 3.3
    check_balance(point)


@pytest.mark.parametrize(("v_in", "current"), [(2.0, 0.3), (1.0, 1.0), (3.35, 0.1)])
def test_dropout_output(v_in, current):
    point = regulator_point(LDO, v_in, current)
    assert point.in_regulation is False
    assert point.output_voltage == pytest.approx(v_in - dropout_voltage(LDO, current),
                                                 rel=1e-14, abs=0)
    check_balance(point)


def test_input_below_the_dropout_gives_zero_output():
    point = regulator_point(LDO, 0.05, 0.1)
    assert point.in_regulation is False
    assert point.output_voltage == 0.0
    check_balance(point)


def test_input_voltage_limit():
    assert regulator_point(LDO, 16.0, 0.5).in_regulation is True
    point = regulator_point(LDO, np.nextafter(16.0, np.inf), 0.5)
    assert point.in_regulation is False
    check_balance(point)
    assert regulator_point(MIC, 26.0, 0.5).in_regulation is True
    assert regulator_point(MIC, 26.5, 0.5).in_regulation is False


def test_current_limit():
    assert regulator_point(LDO, 5.0, 1.0).in_regulation is True
    point = regulator_point(LDO, 5.0, np.nextafter(1.0, np.inf))
    assert point.in_regulation is False
    check_balance(point)
    assert regulator_point(MIC, 6.0, 1.6).in_regulation is False


def test_loss_in_regulation_by_hand():
    # MIC29150 from 7 V at 0.75 A: (7 - 5) 0.75 + 7 * 8 mA = 1.556 W, I_in = 0.758 A.
    point = regulator_point(MIC, 7.0, 0.75)
    assert point.in_regulation is True
    assert point.output_voltage == 5.0
    assert point.ground_current == 8e-3
    assert point.input_current == pytest.approx(0.758, rel=1e-14, abs=0)
    assert point.loss == pytest.approx(1.556, rel=1e-14, abs=0)
    check_balance(point)


def test_returns_plain_floats():
    point = regulator_point(LDO, np.float64(5.0), np.float64(0.5))
    for value in (point.input_voltage, point.output_voltage, point.output_current,
                  point.ground_current, point.input_current, point.loss):
        assert type(value) is float
    assert type(point.in_regulation) is bool


@pytest.mark.parametrize("volts, amps, match", [
    (float("nan"), 0.1, "`input_voltage` must be a non-negative voltage"),
    (7.0, -0.5, "`output_current` must be a non-negative current"),
])
def test_bad_operating_point(volts, amps, match):
    with pytest.raises(InputError, match=match):
        regulator_point(PARTS["MIC29150-5.0"], volts, amps)
