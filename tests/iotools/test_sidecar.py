import pytest

from wptskin.errors import FileFormatError, InputError, UnitError
from wptskin.iotools.sidecar import (
    Conditions,
    Sidecar,
    read_sidecar,
    sidecar_path,
    write_sidecar,
)

FULL = """[measurement]
description = "bench"
ports = ["drive", "unit 1"]
capacitors = true
synthetic = false

[conditions]
tx_rx_distance = "1.5 cm"
posture = "C"
bend_radius = "30 mm"
object = "metal pipe"
joint_units = true
"""


def test_reads_every_key(tmp_path):
    path = tmp_path / "run.toml"
    path.write_text(FULL)
    car = read_sidecar(path)
    assert car.ports == ("drive", "unit 1") and car.capacitors and not car.synthetic
    c = car.conditions
    assert c.tx_rx_distance == pytest.approx(0.015, rel=1e-15, abs=0)
    assert c.bend_radius == pytest.approx(0.03, rel=1e-15, abs=0)
    assert (c.posture, c.object, c.joint_units) == ("C", "metal pipe", True)
    assert car.path == str(path)


def test_everything_is_optional(tmp_path):
    path = tmp_path / "empty.toml"
    path.write_text("")
    assert read_sidecar(path) == Sidecar(path=str(path))


def test_round_trip_and_never_overwrites(tmp_path):
    car = Sidecar(description="x", ports=("tx", "unit 2"), capacitors=False, synthetic=True,
                  source="model", conditions=Conditions(tx_rx_distance=0.005, posture="S",
                                                        bend_radius=0.09, object="wood",
                                                        joint_units=False))
    path = write_sidecar(tmp_path / "a.toml", car)
    back = read_sidecar(path)
    assert back == Sidecar(path=str(path), **{k: getattr(car, k) for k in (
        "description", "ports", "capacitors", "synthetic", "source", "licence")},
        conditions=Conditions(tx_rx_distance=pytest.approx(0.005, rel=1e-12, abs=0),
                              posture="S", bend_radius=pytest.approx(0.09, rel=1e-12, abs=0),
                              object="wood", joint_units=False))
    before = path.read_bytes()
    with pytest.raises(InputError, match="never overwritten"):
        write_sidecar(path, Sidecar())
    assert path.read_bytes() == before


def test_sidecar_path():
    assert str(sidecar_path("data/run 1.s2p")) == "data/run 1.toml"
    assert str(sidecar_path("x.0.5cm.s2p")) == "x.0.5cm.toml"


@pytest.mark.parametrize("old, new, error, match, line", [
    ('tx_rx_distance = "1.5 cm"', 'tx_rx_distanse = "1.5 cm"', InputError,
     r"`conditions.tx_rx_distanse` is not a known key.*Did you mean `tx_rx_distance`", 8),
    ('tx_rx_distance = "1.5 cm"', 'tx_rx_distance = "1.5 kg"', UnitError,
     r"conditions.tx_rx_distance", 8),
    ('tx_rx_distance = "1.5 cm"', 'tx_rx_distance = 1.5', UnitError, "written as a string", 8),
    ('tx_rx_distance = "1.5 cm"', 'tx_rx_distance = "-1 cm"', InputError,
     r"`conditions.tx_rx_distance` must be a positive length", 8),
    ('posture = "C"', 'posture = "U"', InputError, r"`conditions.posture` must be one of", 9),
    ('bend_radius = "30 mm"\n', '', InputError, "bend_radius` must be given for a C", 9),
    ('posture = "C"\n', '', InputError, 'must come with posture = "C" or "S"', 9),
    ('joint_units = true', 'joint_units = "yes"', InputError, "must be true or false", 12),
    ('ports = ["drive", "unit 1"]', 'ports = "drive"', InputError, "must be an array", 3),
])
def test_errors_name_file_line_and_key(tmp_path, old, new, error, match, line):
    path = tmp_path / "bad.toml"
    path.write_text(FULL.replace(old, new))
    with pytest.raises(error, match=match) as info:
        read_sidecar(path)
    assert info.value.path == str(path) and info.value.line == line


def test_not_toml_and_missing(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_bytes(b"[conditions\n")
    with pytest.raises(FileFormatError, match="valid TOML") as info:
        read_sidecar(path)
    assert info.value.line == 1
    with pytest.raises(InputError, match="the sidecar file must exist"):
        read_sidecar(tmp_path / "none.toml")


# ---------------------------------------------------------------- series_capacitance
# What extraction takes out of each port's L and Q; `capacitors` stays the set-up's fact
# (the tuning capacitors inside the terminals) that wptskin calibrate reads.


def test_series_capacitance_per_port_or_for_all(tmp_path):
    path = tmp_path / "run.toml"
    path.write_text(FULL.replace("capacitors = true",
                                 'capacitors = true\nseries_capacitance = ["fit", "948 pF"]'))
    car = read_sidecar(path)
    assert car.series_capacitance == ("fit", pytest.approx(948e-12, rel=1e-15, abs=0))
    assert car.capacitors  # the other key keeps its meaning
    path.write_text('[measurement]\nseries_capacitance = "none"\n')
    assert read_sidecar(path).series_capacitance == ("none",)
    path.write_text("[measurement]\ncapacitors = false\n")  # an old file: as before
    old = read_sidecar(path)
    assert old.series_capacitance is None and not old.capacitors
    path.write_text('[measurement]\ncapacitors = false\nseries_capacitance = ["auto", '
                    '"none"]\n')
    assert read_sidecar(path).series_capacitance == ("auto", "none")


def test_series_capacitance_round_trip(tmp_path):
    car = Sidecar(ports=("tx", "unit 1"), series_capacitance=("auto", 91.45e-12))
    back = read_sidecar(write_sidecar(tmp_path / "a.toml", car))
    assert back.series_capacitance == ("auto", pytest.approx(91.45e-12, rel=1e-12, abs=0))


@pytest.mark.parametrize("setting, error, match, line", [
    ('["fit", 9.48e-10]', UnitError,
     r"`measurement.series_capacitance\[1\]` must be .* written as a string with its unit", 5),
    ('["fit", "948 kg"]', UnitError,
     r"`measurement.series_capacitance\[1\]` must be .* a capacitance with its unit", 5),
    ('["fit", "-1 pF"]', InputError,
     r"`measurement.series_capacitance\[1\]` must be a positive capacitance; got '-1 pF'", 5),
    ('["fitt", "none"]', UnitError,
     r"`measurement.series_capacitance\[0\]` must be \"auto\", \"fit\", \"none\" or", 5),
    ('[]', InputError, r"`measurement.series_capacitance` must be a setting or an array", 5),
    ('true', InputError, r"`measurement.series_capacitance` must be \"auto\"", 5),
    ('["fit", "none", "auto"]', InputError,
     r"`measurement.series_capacitance` must give one setting, or one per port in "
     r"`measurement.ports` \(2\); got 3", 5),
])
def test_series_capacitance_errors_are_located(tmp_path, setting, error, match, line):
    path = tmp_path / "bad.toml"
    path.write_text(FULL.replace("capacitors = true",
                                 f"capacitors = true\nseries_capacitance = {setting}"))
    with pytest.raises(error, match=match) as info:
        read_sidecar(path)
    assert info.value.path == str(path) and info.value.line == line


def test_series_capacitance_must_agree_with_capacitors(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[measurement]\ncapacitors = false\nseries_capacitance = ["none", '
                    '"fit"]\n')
    with pytest.raises(InputError, match=r"must be \"auto\" or \"none\" where "
                       r"`measurement.capacitors` is false .* got 'fit'") as info:
        read_sidecar(path)
    assert info.value.line == 3


def test_the_old_name_distance_is_read_and_taken_with_a_warning(tmp_path):
    path = tmp_path / "old.toml"
    path.write_text(FULL.replace("tx_rx_distance =", "distance ="))
    with pytest.warns(DeprecationWarning) as caught:
        c = read_sidecar(path).conditions
    assert [str(w.message) for w in caught] == [
        f"{path}:8: `conditions.distance` is deprecated; use `conditions.tx_rx_distance`"]
    assert caught[0].filename == __file__
    assert c.tx_rx_distance == pytest.approx(0.015, rel=1e-15, abs=0)
    with pytest.warns(DeprecationWarning, match=r"`Conditions\.distance` is deprecated; use "
                      r"`tx_rx_distance`") as caught:
        assert c.distance == c.tx_rx_distance
    assert caught[0].filename == __file__
    with pytest.warns(DeprecationWarning, match=r"`Conditions\(distance=\.\.\.\)` is "
                      r"deprecated; use `tx_rx_distance=\.\.\.`") as caught:
        old = Conditions(distance=0.015, posture="C")
    assert caught[0].filename == __file__
    assert old == Conditions(tx_rx_distance=0.015, posture="C")
    path.write_text(FULL.replace("tx_rx_distance =", 'distance = "1 cm"\ntx_rx_distance ='))
    with pytest.warns(DeprecationWarning), pytest.raises(InputError, match="got both"):
        read_sidecar(path)
