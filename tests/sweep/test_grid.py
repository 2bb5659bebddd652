import numpy as np
import pytest

from wptskin.errors import FileFormatError, InputError, UnitError
from wptskin.sweep import Grid, cartesian, read_sweep, zipped

# The digest of the grid of test_digest..., fixed: it must not change between runs (it
# changed once, deliberately, when `distance` became `tx_rx_distance`).
DIGEST = "e468015a09d3e1bce63e1fc648ef9fa9d73fc4f479f716451901351a8f11ff28"


def test_cartesian_orders_dims_as_given_and_cases_in_c_order():
    g = cartesian({"tx_rx_distance": [0.01, 0.02], "tx.width": ["2 cm", "3 cm", "4 cm"]})
    assert g.dims == ("tx_rx_distance", "tx.width") and g.shape == (2, 3) and len(g) == 6
    cases = g.cases()
    assert [c["tx_rx_distance"] for c in cases] == [0.01] * 3 + [0.02] * 3
    assert [c["tx.width"] for c in cases] == pytest.approx([0.02, 0.03, 0.04] * 2,
                                                           rel=1e-12, abs=0)
    assert list(cases[0]) == ["tx_rx_distance", "tx.width"]
    # flat index i of the cases is np.unravel_index(i, shape)
    i, j = np.unravel_index(4, g.shape)
    assert cases[4] == {"tx_rx_distance": g.values[0][i], "tx.width": g.values[1][j]}


def test_zipped_has_one_case_dimension():
    g = zipped({"tx.width": [0.02, 0.03, 0.04], "tx_rx_distance": ["1 cm", "1 cm", "2 cm"]})
    assert g.dims == ("case",) and g.shape == (3,) and len(g) == 3
    assert g.cases()[2] == {"tx.width": 0.04, "tx_rx_distance": pytest.approx(0.02, rel=1e-12,
                                                                          abs=0)}


def test_values_with_units_and_linspace():
    g = cartesian({"tx_rx_distance": {"start": "0.5 cm", "stop": "2 cm", "num": 4},
                   "frequency": ["6.78 MHz"], "tx.turns": [1, 2, 3]})
    assert g.values[0] == pytest.approx([0.005, 0.01, 0.015, 0.02], rel=1e-12, abs=0)
    assert g.values[1] == pytest.approx([6.78e6], rel=1e-12, abs=0)
    assert g.values[2].dtype == np.float64 and not g.values[2].flags.writeable


def test_digest_is_stable_and_sees_kind_names_and_values():
    a = cartesian({"tx.width": [0.02, 0.04], "tx_rx_distance": [0.01]})
    # the same grid written differently has the same digest, in any process
    assert a.digest() == cartesian({"tx.width": np.array([0.02, 0.04]),
                                    "tx_rx_distance": (0.01,)}).digest()
    assert a.digest() == DIGEST
    assert a == cartesian({"tx.width": [0.02, 0.04], "tx_rx_distance": [0.01]})
    others = [cartesian({"tx_rx_distance": [0.01], "tx.width": [0.02, 0.04]}),
              cartesian({"tx.width": [0.02, np.nextafter(0.04, 1)], "tx_rx_distance": [0.01]}),
              cartesian({"tx.width": [0.02, 0.04], "tx_rx_distance": [0.01, 0.02]}),
              zipped({"tx.width": [0.02, 0.04], "tx_rx_distance": [0.01, 0.01]})]
    digests = [a.digest()] + [o.digest() for o in others]
    assert len(set(digests)) == len(digests)


@pytest.mark.parametrize(("build", "match"), [
    (lambda: cartesian({}), "non-empty mapping"),
    (lambda: cartesian({"tx.width": []}), "at least one value"),
    (lambda: cartesian({"tx.width": [0.02, float("nan")]}),
     r"tx.width\[1\]` must be a finite number"),
    (lambda: cartesian({"tx.width": [0.02, np.inf]}), "must be a finite number"),
    (lambda: cartesian({"tx.width": [0.02, "2 cm"]}), "must not repeat a value"),
    (lambda: cartesian({"tx.width": 0.02}), "must be a list of values"),
    (lambda: cartesian({"tx.widht": [0.02]}), "Did you mean `tx.width`"),
    (lambda: cartesian({"tx.width": ["2 kg"]}), "must be a length"),
    (lambda: cartesian({"tx_rx_distance": {"start": 0.01, "stop": 0.02}}), "start, stop, num"),
    (lambda: cartesian({"tx_rx_distance": {"start": 0.01, "stop": 0.02, "num": 0}}),
     "at least 1"),
    (lambda: zipped({"tx.width": [0.02, 0.03], "tx_rx_distance": [0.01]}),
     "same number of values; got tx.width: 2, tx_rx_distance: 1"),
    (lambda: Grid(names=("tx.width",), values=([0.02],), kind="diagonal"),
     "`kind` must be one of"),
])
def test_bad_grids_raise_input_error(build, match):
    with pytest.raises(InputError, match=match):
        build()


def test_zipped_allows_repeated_values():
    assert len(zipped({"tx.width": [0.02, 0.02]})) == 2


SWEEP = """\
[sweep]
design = "../kanada2025.toml"   # relative to this file
kind = "zipped"
outputs = ["joint_loop", "coupling"]

[sweep.parameters]
"tx.width" = ["2 cm", "3 cm", "4 cm", "5 cm"]
tx_rx_distance = { start = "0.5 cm", stop = "2 cm", num = 4 }
"""


def test_read_sweep(tmp_path):
    (tmp_path / "sweeps").mkdir()
    path = tmp_path / "sweeps" / "s.toml"
    path.write_text(SWEEP, encoding="utf-8")
    design, grid, outputs = read_sweep(path)
    assert design == tmp_path / "kanada2025.toml"
    assert grid == zipped({"tx.width": ["2 cm", "3 cm", "4 cm", "5 cm"],
                           "tx_rx_distance": {"start": "0.5 cm", "stop": "2 cm", "num": 4}})
    assert outputs == ("joint_loop", "coupling")
    path.write_text('[sweep]\ndesign = "/abs/d.toml"\n[sweep.parameters]\n"rx.turns" = [3, 4]\n',
                    encoding="utf-8")
    design, grid, outputs = read_sweep(path)
    assert str(design) == "/abs/d.toml" and grid.kind == "cartesian" and outputs is None


@pytest.mark.parametrize(("edit", "line", "match", "error"), [
    (("kind = \"zipped\"", "kind = \"diagonal\""), 3, "`sweep.kind` must be one of",
     InputError),
    (("[\"joint_loop\"", "[\"joint_lop\""), 4,
     "`sweep.outputs\\[0\\]` must be one of", InputError),
    (("\"tx.width\" =", "\"tx.widht\" ="), 7, "`sweep.parameters.tx.widht` must be a "
     "sweepable parameter.*Did you mean `tx.width`", InputError),
    (("\"2 cm\", \"3 cm\"", "0.02, \"3 cm\""), 7, "`sweep.parameters.tx.width\\[0\\]` must "
     "be a length with its unit", UnitError),
    (("\"2 cm\", \"3 cm\"", "\"2 kg\", \"3 cm\""), 7, "must be a length", UnitError),
    (("num = 4", "num = 3"), 6, "same number of values; got tx.width: 4, tx_rx_distance: 3",
     InputError),
    (("stop = \"2 cm\", ", ""), 8, "`sweep.parameters.tx_rx_distance` must be "
     "\\{start, stop, num\\}", InputError),
    (("design = \"../kanada2025.toml\"   # relative to this file\n", ""), 1,
     "`sweep` must have the key `design`", InputError),
    (("kind = \"zipped\"", "kind = \"zipped\"\ncolour = 3"), 4, "`sweep.colour` is not a "
     "known key", InputError),
])
def test_read_sweep_errors_name_file_line_and_key(tmp_path, edit, line, match, error):
    path = tmp_path / "s.toml"
    text = SWEEP.replace(*edit)
    assert text != SWEEP
    path.write_text(text, encoding="utf-8")
    with pytest.raises(error, match=match) as info:
        read_sweep(path)
    assert info.value.path == str(path) and info.value.line == line
    assert str(info.value).startswith(f"{path}:{line}: " if line else f"{path}: ")


def test_read_sweep_repeated_cartesian_value_is_located(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[sweep]\ndesign = "d.toml"\n\n[sweep.parameters]\n'
                    'tx_rx_distance = ["1 cm", "10 mm"]\n',
                    encoding="utf-8")
    with pytest.raises(InputError, match="must not repeat a value") as info:
        read_sweep(path)
    assert info.value.line == 5


def test_read_sweep_not_toml_and_missing(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('[sweep]\ndesign = "d.toml"\n[sweep.parameters\n', encoding="utf-8")
    with pytest.raises(FileFormatError, match="valid TOML") as info:
        read_sweep(path)
    assert info.value.line == 3
    with pytest.raises(InputError, match="must exist"):
        read_sweep(tmp_path / "nothing.toml")


@pytest.mark.parametrize(("design", "old", "new"), [
    ("kanada2025.toml", "pair_efficiency", "pair_direct"),
    ("kanada2025.toml", "loop_pair_efficiency", "pair_loop"),
    ("kanada2025.toml", "joint_efficiency", "joint_loop"),  # driven through its loop
    ("examples/short_three_turn.toml", "joint_efficiency", "joint_direct"),  # no loop
])
def test_read_sweep_takes_the_old_output_names_with_a_warning(tmp_path, root, design, old,
                                                               new):
    path = tmp_path / "s.toml"
    path.write_text(f'[sweep]\ndesign = "{root / "coil_designs" / design}"\n'
                    f'outputs = ["coupling", "{old}"]\n'
                    '[sweep.parameters]\n"rx.turns" = [3, 4]\n', encoding="utf-8")
    with pytest.warns(DeprecationWarning) as caught:
        _, _, outputs = read_sweep(path)
    assert outputs == ("coupling", new)
    assert [str(w.message) for w in caught] == [
        f"{path}:3: `sweep.outputs` names {old!r}, which is deprecated; use {new!r}"]
    assert caught[0].filename == __file__


def test_read_sweep_old_and_new_name_of_one_output_is_an_error(tmp_path, kanada_path):
    path = tmp_path / "s.toml"
    path.write_text(f'[sweep]\ndesign = "{kanada_path}"\n'
                    'outputs = ["pair_direct", "pair_efficiency"]\n'
                    '[sweep.parameters]\n"rx.turns" = [3, 4]\n', encoding="utf-8")
    with pytest.warns(DeprecationWarning), pytest.raises(
            InputError, match=r"must name each output once; got \['pair_direct', "
            r"'pair_direct'\] \(old names renamed\)") as info:
        read_sweep(path)
    assert info.value.line == 3


def test_grids_and_sweep_files_take_the_old_name_distance_with_a_warning(tmp_path):
    new = cartesian({"tx.width": [0.02, 0.04], "tx_rx_distance": [0.01]})
    for make in (cartesian, lambda p: Grid(names=tuple(p), values=tuple(p.values()))):
        with pytest.warns(DeprecationWarning, match="the parameter `distance` is deprecated; "
                          "use `tx_rx_distance`") as caught:
            old = make({"tx.width": [0.02, 0.04], "distance": [0.01]})
        assert old == new and old.dims == ("tx.width", "tx_rx_distance")
        assert caught[0].filename == __file__
    path = tmp_path / "s.toml"
    path.write_text(SWEEP.replace("tx_rx_distance = {", "distance = {"), encoding="utf-8")
    with pytest.warns(DeprecationWarning) as caught:
        _, grid, _ = read_sweep(path)
    assert [str(w.message) for w in caught] == [
        f"{path}:8: `sweep.parameters`: the parameter `distance` is deprecated; use "
        "`tx_rx_distance`"]
    assert grid.names == ("tx.width", "tx_rx_distance")  # in the file's order
    path.write_text(SWEEP.replace("tx_rx_distance = {", "distance = [0.01]\ntx_rx_distance = {"),
                    encoding="utf-8")
    with pytest.warns(DeprecationWarning), pytest.raises(
            InputError, match="must name each parameter once; got `distance` and its new name"):
        read_sweep(path)
