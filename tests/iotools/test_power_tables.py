import pytest

from wptskin.circuit.parts import PARTS
from wptskin.errors import InputError, UnitError
from wptskin.iotools import parse_design

POWER = """[power]
supply_voltage = "9 V"
amplifier = "EPC9065"
diode = "MY_DIODE"
regulator = "MIC29150-5.0"
battery_manager = "LiPo Rider Plus"
battery = "LiPo 100mAh"
load_powers = ["1 W", "1.2 W", "800 mW"]
initial_charge = 0.25

[parts.MY_DIODE]
kind = "diode"
saturation_current = "3 uA"
emission_coefficient = 1.3
series_resistance = "40 mohm"
junction_capacitance = "80 pF"

[parts.MY_LDO]
kind = "regulator"
output_voltage = "3.3 V"
dropout = [["0 A", "30 mV"], ["1 A", "300 mV"]]
ground_current = [["0 A", "0.1 mA"], ["1 A", "5 mA"]]
max_input_voltage = "16 V"
current_limit = "1 A"
"""


@pytest.fixture(scope="module")
def base(kanada_path):
    """The paper's design file up to its [power] table."""
    return kanada_path.read_text().split("[power]")[0]


def parse(text):
    return parse_design(text, path="d.toml")


def test_power_table_with_own_parts(base):
    design = parse(base + POWER)
    spec = design.power
    assert spec.supply_voltage == 9.0 and spec.amplifier is PARTS["EPC9065"]
    assert spec.diode.name == "MY_DIODE"
    assert spec.diode.saturation_current == pytest.approx(3e-6, rel=1e-12, abs=0)
    assert spec.diode.junction_capacitance == pytest.approx(80e-12, rel=1e-12, abs=0)
    assert spec.loads == (("power", 1.0), ("power", 1.2), ("power", 0.8))
    assert spec.initial_charge == 0.25 and spec.output_capacitance is None
    ldo = parse(base + POWER.replace('regulator = "MIC29150-5.0"',
                                     'regulator = "MY_LDO"')).power.regulator
    assert ldo.output_voltage == 3.3 and ldo.dropout == ((0.0, 0.03), (1.0, 0.3))


def test_defaults_and_single_load(base):
    text = base + '[power]\nsupply_voltage = "5 V"\nload_resistance = "25 ohm"\n'
    spec = parse(text).power
    assert spec.diode is PARTS["PMEG6010"] and spec.regulator is PARTS["MIC29150-5.0"]
    assert spec.loads == (("resistance", 25.0),) * 3 and spec.manager is None


def test_no_power_table(base):
    assert parse(base).power is None


@pytest.mark.parametrize("old, new, error, match, line_of", [
    ('diode = "MY_DIODE"', 'diode = "NO_SUCH"', InputError,
     r"`power.diode` must name a part among", "diode ="),
    ('diode = "MY_DIODE"', 'diode = "MIC29150-5.0"', InputError,
     r"`power.diode` must name a diode; got 'MIC29150-5.0', a LinearRegulator", "diode ="),
    ('load_powers = ["1 W", "1.2 W", "800 mW"]', 'load_powers = ["1 W"]', InputError,
     r"one power per joint unit \(3\); got 1", "load_powers ="),
    ('load_powers = ["1 W", "1.2 W", "800 mW"]',
     'load_power = "1 W"\nload_resistance = "2 ohm"', InputError,
     "exactly one of `load_power`, `load_powers` and `load_resistance`; got 2", "[power]"),
    ('supply_voltage = "9 V"', 'supply_voltage = "9 A"', UnitError,
     "power.supply_voltage", "supply_voltage ="),
    ('battery = "LiPo 100mAh"\n', '', InputError,
     "`battery` and `battery_manager` must be given together", "[power]"),
    ('initial_charge = 0.25', 'initial_charge = 2', InputError,
     "`initial_charge` must be between 0 and 1", "[power]"),
    ('emission_coefficient = 1.3\n', '', InputError,
     r"`parts.MY_DIODE` must have the keys `emission_coefficient` for a diode",
     "[parts.MY_DIODE]"),
    ('kind = "diode"', 'kind = "diode"\nbridge = "half"', InputError,
     r"`parts.MY_DIODE.bridge` is not a field of a diode", "bridge ="),
    ('kind = "diode"', 'kind = "valve"', InputError, r"`parts.MY_DIODE.kind` must be one of",
     'kind = "valve"'),
    ('series_resistance = "40 mohm"', 'series_resistance = "-40 mohm"', InputError,
     r"in `parts.MY_DIODE`: `series_resistance` must be a non-negative", "[parts.MY_DIODE]"),
    ('dropout = [["0 A", "30 mV"], ["1 A", "300 mV"]]', 'dropout = [["0 A"]]', InputError,
     r"`parts.MY_LDO.dropout\[0\]` must be a pair", "dropout ="),
])
def test_errors_name_the_key_and_line(old, new, error, match, line_of, base):
    text = base + POWER.replace(old, new)
    with pytest.raises(error, match=match) as info:
        parse(text)
    assert info.value.path == "d.toml"
    assert text.splitlines()[info.value.line - 1].startswith(line_of)
