import hashlib
import io
import re

import numpy as np
import pytest

from wptskin.errors import FileFormatError, InputError, UnitError
from wptskin.iotools import parse_design, read_design


@pytest.fixture(scope="module")
def kanada_text(kanada_path):
    """The paper's design file's text."""
    return kanada_path.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def untuned(kanada_text):
    """The shipped design without its [tuning] table, for tests that add their own."""
    return re.sub(r"\[tuning\].*?(?=\n# Paper: three joint units)", "", kanada_text, flags=re.S)


def test_reads_the_shipped_design(kanada_path):
    d = read_design(kanada_path)  # the read itself is under test, not the shared fixture
    assert d.name == "kanada2025" and d.frequency == pytest.approx(6.78e6)
    assert d.body_length == pytest.approx(0.60)
    tx, rx = d.tx, d.rx
    assert (tx.length, tx.width, tx.turns, tx.pitch, tx.wire_radius) == pytest.approx(
        (0.55, 0.04, 2, 0.003, 0.001))
    assert tx.winding == "stacked" and tx.conductor.conductivity == 3.46e6
    assert (rx.length, rx.width, rx.turns, rx.pitch, rx.wire_radius) == pytest.approx(
        (0.04, 0.04, 4, 0.0006, 0.00025))
    assert rx.winding == "planar" and rx.conductor.name == "copper"
    assert [u.name for u in d.units] == ["unit 1", "unit 2", "fixed unit"]
    assert [u.position for u in d.units] == pytest.approx([0.20, 0.40, 0.55])
    assert d.tx_rx_distance == pytest.approx(0.01)
    assert d.sha256 == hashlib.sha256(kanada_path.read_bytes()).hexdigest()
    assert d.source == str(kanada_path)


def test_coils_are_placed_on_the_straight_body(kanada):
    tx, *rxs, loop = kanada.coils()
    assert kanada.roles == ("tx", "rx", "rx", "rx", "drive")
    # The drive loop: 3 x 3 cm, centred 5 cm from the head, 5 mm above the TX.
    np.testing.assert_allclose(np.ptp(loop.points[:, :2], axis=0), [0.03, 0.03])
    np.testing.assert_allclose(loop.points[:, 2], 0.005)
    np.testing.assert_allclose(tx.points[:, :2].max(axis=0), [0.275, 0.02], atol=1e-15)
    np.testing.assert_allclose(tx.points[:, :2].min(axis=0), [-0.275, -0.02], atol=1e-15)
    assert tx.points[:, 2].min() == 0.0
    for rx, s in zip(rxs, [0.20, 0.40, 0.55], strict=True):
        centre = (rx.points[:, :2].max(axis=0) + rx.points[:, :2].min(axis=0)) / 2
        np.testing.assert_allclose(centre, [s - 0.30, 0.0], atol=1e-12)
        np.testing.assert_allclose(rx.points[:, 2], -0.01)
    assert [c.name for c in rxs] == ["RX unit 1", "RX unit 2", "RX fixed unit"]


def test_reading_leaves_the_file_untouched(tmp_path, edited_design):
    path, text = edited_design()
    before = (path.read_bytes(), path.stat().st_mtime_ns)
    read_design(path)
    assert (path.read_bytes(), path.stat().st_mtime_ns) == before


def test_reads_from_a_binary_stream_and_from_text(kanada_text):
    assert read_design(io.BytesIO(kanada_text.encode())).name == "kanada2025"
    assert parse_design(kanada_text).sha256 == hashlib.sha256(kanada_text.encode()).hexdigest()


def test_gap_is_surface_to_surface(tmp_path, edited_design):
    path, _ = edited_design(('tx_rx_distance = "1 cm"', 'gap = "8.75 mm"'))
    assert read_design(path).tx_rx_distance == pytest.approx(0.01)  # 8.75 + 1 + 0.25 mm


def test_user_defined_conductor(tmp_path, edited_design):
    path, _ = edited_design(('conductor = "galinstan"', 'conductor = "egain"'),
                      ("[rx]", '[conductors.egain]\nconductivity = "3.4e6 S/m"\n\n[rx]'))
    assert read_design(path).tx.conductor.conductivity == pytest.approx(3.4e6)


@pytest.mark.parametrize("edits, error, message, fragment", [
    ((('length = "55 cm"\nwidth = "4 cm"', 'length = "55 cm"\nwidht = "4 cm"'),), InputError,
     r"`tx.widht` is not a known key; expected one of .*Did you mean `width`\?", "widht"),
    ((("[layout]", '[motor]\nbox = "1 cm"\n\n[layout]'),), InputError,
     r"`motor` is not a known key; expected one of `schema_version`, `design`", "[motor]"),
    ((("turns = 2\n", ""),), InputError, r"`tx` must have the key `turns`; it is missing\.",
     "[tx]"),
    ((('length = "55 cm"\nwidth = "4 cm"', 'length = "55 cm"\nwidth = "4 kg"'),), UnitError,
     r"`tx.width` must be a length \(convertible to m\); got '4 kg', which has dimension "
     r"\[mass\]", "4 kg"),
    ((('length = "55 cm"\nwidth = "4 cm"', 'length = "55 cm"\nwidth = 4'),), UnitError,
     r"`tx.width` must be a length written as a string with its unit", "width = 4"),
    ((('length = "55 cm"\nwidth = "4 cm"', 'length = "55 cm"\nwidth = "4 cmm"'),), UnitError,
     r"`tx.width` must be a number with a unit", "4 cmm"),
    ((('frequency = "6.78 MHz"', 'frequency = "6.78 m"'),), UnitError,
     r"`design.frequency` must be a frequency", "6.78 m"),
    ((("turns = 2\n", 'turns = "2"\n'),), InputError, r"`tx.turns` must be a number; got '2'",
     'turns = "2"'),
    ((('winding = "stacked"', 'winding = "wound"'),), InputError,
     r"`tx.winding` must be one of 'stacked', 'planar'; got 'wound'", "wound"),
    ((("turns = 4", "turns = 40"),), InputError,
     r"`rx.turns` must be at most 33 for a planar winding", "turns = 40"),
    ((('pitch = "3 mm"', 'pitch = "1 mm"'),), InputError,
     r"`tx.pitch` must be at least two wire radii", 'pitch = "1 mm"'),
    ((('conductor = "copper"', 'conductor = "gold"'),), InputError,
     r"`rx.conductor` must be a Conductor or one of 'copper'.*got 'gold'", '"gold"'),
    ((('position = "55 cm"', 'position = "59 cm"'),), InputError,
     r"`units\[2\].position` must keep its RX on the body, between 0.02 m and 0.58 m; got "
     "0.59 m", '"59 cm"'),
    ((('position = "40 cm"', 'position = "22 cm"'),), InputError,
     r"`units\[1\].position` must be at least one RX length \(0.04 m\) beyond unit 'unit 1'",
     '"22 cm"'),
    ((('name = "unit 2"', 'name = "unit 1"'),), InputError,
     r"`units` must have distinct names", "[[units]]"),
    ((('tx_rx_distance = "1 cm"', 'tx_rx_distance = "1 mm"'),), InputError,
     r"`layout.tx_rx_distance` must exceed the sum of the TX and RX wire radii",
     'tx_rx_distance = "1 mm"'),
    ((('tx_rx_distance = "1 cm"', 'tx_rx_distance = "1 cm"\ngap = "8 mm"'),), InputError,
     r"`layout` must have exactly one of `tx_rx_distance`.*got tx_rx_distance and gap",
     "[layout]"),
    ((('tx_rx_distance = "1 cm"', ''),), InputError,
     r"`layout` must have exactly one of `tx_rx_distance`.*got neither", "[layout]"),
    ((('schema_version = 1', 'schema_version = 2'),), InputError,
     r"`schema_version` must be between 1 and 1 \(the versions this wptskin reads\); got 2",
     "schema_version"),
    ((('schema_version = 1', 'schema_version = "1"'),), InputError,
     r"`schema_version` must be a whole number; got '1'", "schema_version"),
    ((('frequency = "6.78 MHz"', 'frequency = "-6.78 MHz"'),), InputError,
     r"`design.frequency` must be a positive frequency", "frequency ="),
    ((('length = "60 cm"', 'length = "0 cm"'),), InputError,
     r"`body.length` must be a positive length", 'length = "0 cm"'),
])
def test_bad_design_files_name_key_and_line(tmp_path, edits, error, message, fragment,
                                            edited_design, line_of):
    path, text = edited_design(*edits)
    with pytest.raises(error, match=message) as info:
        read_design(path)
    assert info.value.path == str(path)
    assert info.value.line == line_of(text, fragment)
    assert str(info.value).startswith(f"{path}:{info.value.line}: ")


def test_toml_syntax_error_is_a_file_format_error(tmp_path, edited_design, line_of):
    path, text = edited_design(('turns = 2\n', 'turns = = 2\n'))
    with pytest.raises(FileFormatError, match="the file must be valid TOML; got a syntax "
                                              "error") as info:
        read_design(path)
    assert info.value.line == line_of(text, "turns = = 2")


def test_not_utf8(tmp_path, line_of, kanada_text):
    path = tmp_path / "latin1.toml"
    path.write_bytes(kanada_text.replace("Kanada", "K\u00e4nada").encode("latin-1"))
    with pytest.raises(FileFormatError, match="must be UTF-8 text.*byte 0xe4") as info:
        read_design(path)
    assert info.value.line == line_of(kanada_text, "Kanada")


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="the design file must exist") as info:
        read_design(tmp_path / "nope.toml")
    assert info.value.path == str(tmp_path / "nope.toml")


def test_a_directory_is_not_a_design_file(tmp_path):
    with pytest.raises(InputError, match="the design file must be readable"):
        read_design(tmp_path)


def test_units_must_be_tables(tmp_path, edited_design, kanada_text):
    text = kanada_text[: kanada_text.index("[[units]]")].replace(
        "schema_version = 1", 'schema_version = 1\nunits = "three"')
    path, _ = edited_design(text=text)
    with pytest.raises(InputError, match=r"`units` must be one or more \[\[units\]\] tables"):
        read_design(path)


def test_missing_tables_are_all_named():
    with pytest.raises(InputError, match="the file must have the keys `schema_version`, "
                                         "`design`, `body`, `tx`, `rx`, `layout`, `units`"):
        parse_design("")


OPTIONAL = '''
[tuning]
tx = "series"
rx = "parallel"
rx_capacitance = "330 pF"
tx_self_capacitance = "1.5 pF"

[load]
resistance = "12 ohm"

[calibration.tx]
inductance = "2.5 uH"
resistance = "1.5 ohm"

[calibration.rx]
extra_resistance = "0.2 ohm"
'''


def test_optional_tuning_load_and_calibration(tmp_path, edited_design, kanada, untuned):
    path, _ = edited_design(text=untuned + OPTIONAL)
    d = read_design(path)
    assert (d.tuning.tx, d.tuning.rx) == ("series", "parallel")
    assert d.tuning.tx_capacitance is None and d.tuning.frequency is None
    assert d.tuning.rx_capacitance == pytest.approx(330e-12, rel=1e-12, abs=0)
    assert d.tuning.tx_self_capacitance == pytest.approx(1.5e-12, rel=1e-12, abs=0)
    assert d.load_resistance == pytest.approx(12.0)
    assert d.calibration["tx"].inductance == pytest.approx(2.5e-6, rel=1e-12, abs=0)
    assert d.calibration["tx"].resistance == pytest.approx(1.5)
    assert d.calibration["rx"].inductance is None and d.calibration["rx"].active
    assert kanada.tuning.rx == "series" and kanada.calibration == {}
    assert kanada.load_resistance is None


@pytest.mark.parametrize("old, new, error, message, fragment", [
    ('rx = "parallel"', 'rx = "shunt"', InputError,
     r"`tuning.rx` must be one of 'series', 'parallel', 'none'; got 'shunt'", "shunt"),
    ('rx_capacitance = "330 pF"', 'rx_capacitance = "330 pH"', UnitError,
     r"`tuning.rx_capacitance` must be a capacitance", "330 pH"),
    ('resistance = "12 ohm"', 'resistance = "-12 ohm"', InputError,
     r"`load.resistance` must be a positive resistance", "-12 ohm"),
    ('[calibration.tx]\ninductance = "2.5 uH"', '[calibration.tx]\ninductance = "-2.5 uH"',
     InputError, r"`calibration.tx.inductance` must be a positive inductance", "-2.5 uH"),
    ('extra_resistance = "0.2 ohm"', 'extra = "0.2 ohm"', InputError,
     r"`calibration.rx.extra` is not a known key.*Did you mean `extra_resistance`", "extra ="),
])
def test_bad_optional_tables(tmp_path, old, new, error, message, fragment, edited_design, line_of,
                             untuned):
    path, text = edited_design((old, new), text=untuned + OPTIONAL)
    with pytest.raises(error, match=message) as info:
        read_design(path)
    assert info.value.line == line_of(text, fragment)


def test_the_old_key_layout_distance_is_read_with_a_warning(kanada, kanada_path):
    text = kanada_path.read_text().replace('\ntx_rx_distance = "1 cm"', '\ndistance = "1 cm"')
    line = text.splitlines().index('distance = "1 cm"') + 1
    with pytest.warns(DeprecationWarning) as caught:
        design = parse_design(text, path="d.toml")
    assert [str(w.message) for w in caught] == [
        f"d.toml:{line}: `layout.distance` is deprecated; use `layout.tx_rx_distance`"]
    assert caught[0].filename == __file__
    assert design.tx_rx_distance == kanada.tx_rx_distance
    both = text.replace('\ndistance = "1 cm"', '\ndistance = "1 cm"\ntx_rx_distance = "1 cm"')
    with pytest.warns(DeprecationWarning), pytest.raises(
            InputError, match=r"exactly one of `tx_rx_distance`.*got tx_rx_distance and "
            r"distance"):
        parse_design(both, path="d.toml")


def test_the_old_fit_group_layout_distance_is_read_with_a_warning(kanada_path, line_of):
    text = kanada_path.read_text() + (
        '\n[calibration.fit]\nmeasurement = "m.s2p"\nports = ["drive", "unit 1"]\n'
        'parameters = ["extra_resistance", "layout.distance"]\n')
    with pytest.warns(DeprecationWarning) as caught:
        design = parse_design(text, path="d.toml")
    line = line_of(text, 'parameters = ["extra_resistance", "layout.distance"]')
    assert [str(w.message) for w in caught] == [
        f"d.toml:{line}: `calibration.fit.parameters[1]` 'layout.distance' is deprecated; "
        "use `layout.tx_rx_distance`"]
    assert design.fit.parameters == ("extra_resistance", "layout.tx_rx_distance")
