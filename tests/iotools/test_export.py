import numpy as np
import pytest
import skrf

from wptskin.errors import InputError
from wptskin.iotools import read_touchstone
from wptskin.iotools.export import (
    spice_subcircuit,
    to_network,
    with_vna_noise,
    write_spice,
    write_touchstone,
)

FREQ = np.array([6.7e6, 6.78e6, 6.8e6])


def z_link(f):
    w = 2 * np.pi * f
    lmat = np.array([[2.8e-6, 1.5e-7], [1.5e-7, 1.6e-6]])
    return np.diag([1.3, 0.44])[None] + 1j * w[:, None, None] * lmat[None]


def test_network_round_trip():
    net = to_network(FREQ, z_link(FREQ), name="link")
    assert net.nports == 2 and net.name == "link"
    np.testing.assert_allclose(net.f, FREQ)
    np.testing.assert_allclose(net.z, z_link(FREQ), rtol=1e-10)


def test_touchstone_written_and_read_back(tmp_path):
    path = write_touchstone(tmp_path / "out" / "link.txt", FREQ, z_link(FREQ),
                            comments="made by wptskin\nkanada2025")
    assert path.name == "link.s2p"
    text = path.read_text()
    assert text.startswith("! made by wptskin\n! kanada2025\n")
    back = skrf.io.touchstone.Touchstone(str(path))
    s = back.s if hasattr(back, "s") else back.get_sparameter_arrays()[1]
    np.testing.assert_allclose(skrf.network.s2z(s, 50), z_link(FREQ), rtol=1e-9)
    assert sorted(p.name for p in path.parent.iterdir()) == ["link.s2p"]


def test_dotted_names_keep_their_data(tmp_path):
    # scikit-rf would take "5cm" in "distance_0.5cm" for an extension and write elsewhere
    path = write_touchstone(tmp_path / "distance_0.5cm.s2p", FREQ, z_link(FREQ))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["distance_0.5cm.s2p"]
    np.testing.assert_allclose(read_touchstone(path).network.z, z_link(FREQ), rtol=1e-9)


def test_vna_noise_is_seeded_symmetric_and_of_the_stated_size():
    f = np.linspace(6e6, 7e6, 4000)
    z = z_link(f)
    a, b = with_vna_noise(f, z, 1e-3, 5), with_vna_noise(f, z, 1e-3, 5)
    assert np.array_equal(a, b) and not np.array_equal(a, with_vna_noise(f, z, 1e-3, 6))
    assert np.allclose(a, np.swapaxes(a, 1, 2), rtol=1e-12, atol=0)
    ds = skrf.network.z2s(a, 50) - skrf.network.z2s(z, 50)
    # 4000 draws per part: the sample standard deviation is within 5 % of the level
    for part in (ds.real, ds.imag):
        assert np.std(part[:, 0, 1]) == pytest.approx(1e-3, rel=0.05, abs=0)
        assert np.std(part[:, 1, 1]) == pytest.approx(1e-3, rel=0.05, abs=0)
    assert np.allclose(with_vna_noise(f, z, 0.0, 1), z, rtol=1e-12, atol=0)
    with pytest.raises(InputError, match="`level` must be a non-negative number"):
        with_vna_noise(f, z, -1.0, 1)


def test_spice_subcircuit_lines():
    text = spice_subcircuit("kanada 2025", ["TX", "RX unit 1"],
                            [[2.8e-6, 1.5e-7], [1.5e-7, 1.6e-6]], [1.3, 0.44],
                            series_capacitance=[2.2e-10, 0], parallel_capacitance=[0, 3e-10],
                            comment="test")
    lines = text.splitlines()
    assert lines[0] == "* test"
    assert lines[1] == ".SUBCKT kanada_2025 TX_p TX_n RX_unit_1_p RX_unit_1_n"
    assert "C_TX_s TX_p TX_c 2.200000000e-10" in lines
    assert "R_TX TX_c TX_l 1.300000000e+00" in lines
    assert "C_RX_unit_1_p RX_unit_1_p RX_unit_1_n 3.000000000e-10" in lines
    k = float(next(x for x in lines if x.startswith("K_")).split()[-1])
    assert k == pytest.approx(1.5e-7 / np.sqrt(2.8e-6 * 1.6e-6), rel=1e-8, abs=0)
    assert lines[-1] == ".ENDS kanada_2025"


def test_write_spice(tmp_path):
    path = write_spice(tmp_path / "a.cir", "* x\n")
    assert path.read_text() == "* x\n"


@pytest.mark.parametrize("call, message", [
    (lambda: to_network(FREQ, np.zeros((2, 2, 2))), r"`z` must have shape \(F, N, N\)"),
    (lambda: to_network(FREQ[::-1], z_link(FREQ)), "`frequency` must be positive and "
                                                   "increasing"),
    (lambda: spice_subcircuit("x", ["a", "b"], [[1e-6, 2e-6], [2e-6, 1e-6]], [1, 1]),
     "coupling coefficients below 1"),
    (lambda: spice_subcircuit("x", ["a"], [[1e-6, 0]], [1]), r"`inductance` must be \(1, 1\)"),
    (lambda: spice_subcircuit("x", ["a"], [[1e-6]], [1], series_capacitance=[-1.0]),
     "`series_capacitance` must be 1 non-negative"),
])
def test_bad_input(call, message):
    with pytest.raises(InputError, match=message):
        call()
