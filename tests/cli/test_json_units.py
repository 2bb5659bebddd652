"""Every command's ``--json`` says the right unit (issue 19 point 9).

Each command with ``--json`` runs in-process on the shipped design and on an example design
that is not the paper's, with small options where a command is slow (``report`` and
``optimise`` are left out: they take minutes, and the report is the other commands'
studies together; ``study`` prints tables whose cells are already formatted with their
units; ``synthesize`` only paths; ``budget --spice`` needs ngspice). The JSON is walked and every
``units`` mapping checked: each unit parses with the package's pint registry, none is
``"rad"`` unless its key is an angle, and where the key says what it holds (an
efficiency, k, Q, a change or a share; an inductance, resistance, length, frequency...)
the unit has that dimension. Every number of a table's rows, and every number beside a
``units`` mapping, has a unit.
"""

import json
import re

import pytest

from wptskin.cli import main
from wptskin.units import registry

#: What a key implies, the first rule that matches wins: (pattern, dimension of the SI unit).
#: Fractions first, so that ``l_tx_change`` is a fraction and not an inductance.
KEY_DIMENSIONS = [
    (r"angle|alpha|(^|_)phase$", "[angle]"),
    (r"efficiency|(pair|joint)_(direct|loop)$|as_driven|residual|(^|_)k(_|$)|k2q1q2|"
     r"(^|_)q\d?$|ratio|share|change|drop|cost|lost_to|scale|charge|turns|coupling|"
     r"asymmetry|c_shape|s_shape|straight|(^|_)points$|^n$", "1"),
    (r"resonance|frequency|(^|_)at$", "[frequency]"),
    (r"(^|_)m_to|(^|_)l\d?(_|$)", "[inductance]"),
    (r"(^|_)c(\d|_series|_tx|_rx)", "[capacitance]"),
    (r"resistance|(^|_)r\d?(_|$)|load_(r|x|real|imag)", "[resistance]"),
    (r"conductivity", "[conductivity]"),
    (r"length|width|distance|pitch|radius|position|height|side|offset|rmse|"
     r"^(equal|random)_", "[length]"),  # the arc fit's columns are RMSE
    (r"current", "[current]"),
    (r"field", "[magnetic_field]"),
    (r"voltage", "[electric_potential]"),
    (r"power|stages|delivered|board_input|load|cell", "[power]"),
    (r"times?$|duration|brownouts", "[time]"),
]

# pint's names of the dimensions above; "1" (dimensionless) and angles are told apart by name
_PINT = {"[inductance]": "henry", "[capacitance]": "farad", "[resistance]": "ohm",
         "[conductivity]": "siemens/meter", "[magnetic_field]": "tesla",
         "[electric_potential]": "volt", "[power]": "watt", "[frequency]": "hertz",
         "[length]": "meter", "[current]": "ampere", "[time]": "second"}
_ANGLES = {"rad", "radian", "deg", "degree"}


def expected_dimension(key: str) -> str | None:
    """The dimension ``key`` implies ("1", "[angle]", "[length]", ...), None if unknown."""
    for pattern, dimension in KEY_DIMENSIONS:
        if re.search(pattern, key.lower()):
            return dimension
    return None


def check_unit(where: str, key: str, unit) -> None:
    """Assert that ``unit`` parses, is no stray "rad" and has the dimension ``key`` says."""
    ureg = registry()
    assert isinstance(unit, str), f"{where}: unit of {key!r} is {unit!r}, not a string"
    parsed = ureg.Unit(unit)  # raises if pint cannot read it
    dimension = expected_dimension(key)
    assert dimension is not None, f"{where}: no rule says what {key!r} [{unit}] holds"
    if dimension == "[angle]":
        assert unit in _ANGLES, f"{where}: {key!r} is an angle, got [{unit}]"
        return
    assert unit not in _ANGLES, f"{where}: {key!r} is not an angle, got [{unit}]"
    if dimension == "1":
        # the JSON holds fractions: "1" (or "%" if a value were in per cent), never "pts",
        # which pint reads as a volume (pint, a US measure)
        assert unit in ("1", "%"), f"{where}: {key!r} is dimensionless, got [{unit}]"
        return
    assert parsed.dimensionality == ureg.Unit(_PINT[dimension]).dimensionality, (
        f"{where}: {key!r} should be {dimension}, got [{unit}] ({parsed.dimensionality})")


#: Numbers that are counts and say so in their key (no unit to give).
COUNTS = {"cases", "points", "masked_points", "entries", "bytes", "evaluations", "seed"}


def _is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def checked_units(data, where: str = "", scope: dict | None = None,
                  keys: tuple = ()) -> int:
    """Walk ``data``; check every ``units`` mapping, and that every number has a unit.

    A number is covered by the ``units`` of the dict that holds it or of one around it,
    under its own key or the key of a mapping or list around it (``stages`` covers
    every stage's power). Returns the number of unit strings checked.
    """
    scope = scope or {}
    count = 0
    if isinstance(data, dict):
        units = data.get("units")
        if isinstance(units, dict):
            for key, unit in units.items():
                check_unit(where, key, unit)
                count += 1
            scope = {**scope, **units}
        for key, value in data.items():
            if key != "units":
                count += checked_units(value, f"{where}/{key}", scope, (*keys, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            count += checked_units(value, f"{where}[{i}]", scope, keys)
    elif _is_number(data):
        assert any(k in scope or k in COUNTS for k in keys), (
            f"{where}: the number {data!r} has no unit")
    return count


@pytest.mark.parametrize(("key", "unit"), [("max_efficiency_joint", "rad"),
                                           ("l_tx_change", "rad"), ("drop", "rad"),
                                           ("efficiency_drop", "pts"), ("l", "ohm"),
                                           ("width", "H"), ("mystery", "1"),
                                           ("equal_phase0", "rad")])
def test_the_check_refuses_wrong_units(key, unit):
    """The checker itself fails on the issue's "rad", on "pts", a wrong dimension, a guess."""
    with pytest.raises(AssertionError):
        check_unit("test", key, unit)


def test_the_check_accepts_right_units():
    for key, unit in [("max_efficiency_joint", "1"), ("power_share_joint", "%"),
                      ("l_tx", "H"), ("m_to_rx_unit_1", "H"), ("r_dc", "ohm"),
                      ("c_series_tx", "F"), ("tx_rx_distance", "m"), ("alpha0", "rad"),
                      ("field_at_rx_centres", "T"), ("resonance_shift_tx", "Hz"),
                      ("conductivity", "S/m"), ("stages", "W"), ("dc_voltage", "V"),
                      ("C_TX", "F"), ("L_RX series", "H"), ("R_TX extra", "ohm"),
                      ("equal_phase0", "m"), ("N", "1")]:
        check_unit("test", key, unit)


def test_a_table_number_without_a_unit_is_caught():
    with pytest.raises(AssertionError, match=r"coils\[0\]/k: the number 0.1 has no unit"):
        checked_units({"units": {"l": "H"}, "coils": [{"name": "TX", "l": 1e-6, "k": 0.1}]})


@pytest.fixture(scope="module")
def measurements(root):
    return root / "measurements" / "synthetic"


def _commands(design, tmp):
    """Every command on a design with --json, fast options; figures at a low resolution."""
    return [
        ["check", design], ["inductance", design], ["link", design],
        ["geometry", design, "-o", f"{tmp}/g.png", "--dpi", "30"],
        ["field", design, "-o", f"{tmp}/f.png", "--dpi", "30"],
        ["posture", design, "--shape", "C", "--radius", "6 cm"],
        ["posture", design, "--gait", "serpentine", "--steps", "3"],
        ["metal", design], ["metal", design, "--study", "width"],
    ]


def _run(args, capsys) -> dict:
    assert main([*args, "--json"]) == 0, capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("which", ["kanada2025.toml", "examples/five_units.toml"])
def test_every_json_unit_has_its_quantitys_dimension(which, root, tmp_path, capsys):
    """The shipped design, and an example with five units, motors and a drive loop."""
    checked = {}
    for args in _commands(str(root / "coil_designs" / which), tmp_path):
        checked[args[0]] = checked.get(args[0], 0) + checked_units(_run(args, capsys), args[0])
    # the commands that print quantities say their units (geometry gives only paths)
    for name in ("check", "inductance", "link", "posture", "metal", "field"):
        assert checked[name] > 0, f"{name} --json gives no units"


def test_fits_the_power_budget_and_a_sweep_say_their_units(root, kanada_path, tmp_path,
                                                           capsys, measurements):
    fitted = str(measurements / "distance_1.5cm.s2p")
    calibrated = str(root / "coil_designs" / "kanada2025_calibrated.toml")
    pairs = map(str, sorted(measurements.glob("bending_*.s2p"))[:2])
    assert checked_units(_run(["cache", "info"], capsys)) == 0  # counts and a path only
    assert checked_units(_run(["ingest", *pairs, "-o", str(tmp_path)], capsys)) > 0
    for args in (["budget", str(kanada_path)],
                 ["budget", str(kanada_path), "--gait", "obstacle", "--duration", "4",
                  "--dt", "2"],
                 ["calibrate", str(kanada_path), fitted, "--fit", "coupling_scale"],
                 ["inductance", calibrated],  # says its design file's fit first
                 ["posture", str(kanada_path), "--study", "fitting"]):
        data = _run(args, capsys)
        assert checked_units(data, args[0]) > 0
        if args[0] == "inductance":
            assert data["calibration"]["units"]["tx.pitch"] == "m"  # fitted to its L
    assert data["units"]["equal_phase0"] == "m" and data["units"]["N"] == "1"
    sweep = tmp_path / "s.toml"
    sweep.write_text(f'[sweep]\ndesign = "{kanada_path}"\noutputs = ["joint_loop", '
                     '"coupling"]\n[sweep.parameters]\n"tx.width" = ["3 cm", "4 cm"]\n')
    args = ["sweep", str(sweep), "-o", str(tmp_path / "s.nc"), "--workers", "1"]
    data = _run(args, capsys)
    assert data["units"] == {"coupling": "1", "joint_loop": "1", "tx.width": "m"}
    checked_units(data, "sweep")
    assert main(args) == 0  # the printed summary: the best point's parameters in units
    text = capsys.readouterr().out
    assert re.search(r"best joint efficiency \(joint_loop\) \d+\.\d\d % at tx\.width = "
                     r"0\.0[34] m$", text, re.M) and "(SI)" not in text
    sweep.write_text(sweep.read_text().replace("[sweep]", '[sweep]\nkind = "zipped"'))
    assert main(args) == 0  # a zipped grid's best is a case number (no unit)
    assert re.search(r"% at case = [01]$", capsys.readouterr().out, re.M)
