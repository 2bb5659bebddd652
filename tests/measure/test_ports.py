"""The port matrix a VNA sees, against an independent inversion of the full network."""

import numpy as np
import pytest

from wptskin.errors import InputError
from wptskin.measure.ports import port_impedance, port_indices, port_names

F = np.linspace(6.0e6, 7.5e6, 7)


@pytest.fixture(scope="module")
def link(kanada_link):
    """The paper's design's link (the root conftest's ``kanada_link``)."""
    return kanada_link


def test_names_and_indices(link):
    assert port_names(link) == ("tx", "unit 1", "unit 2", "fixed unit", "drive")
    assert port_indices(link, ["drive", "unit 2"]) == [4, 2]
    for bad in (["tx", "tx"], ["unit 9"], []):
        with pytest.raises(InputError, match="`ports` must be distinct names among"):
            port_indices(link, bad)


def test_coil_ports_are_the_submatrix_with_the_others_open(link):
    # An open series-tuned coil carries no current, so it drops out exactly.
    z = port_impedance(link, F, ["tx", "unit 1"])
    full = link.impedance(F)
    assert np.array_equal(z, full[:, [0, 1]][:, :, [0, 1]])
    bare = port_impedance(link, F, ["tx", "unit 1"], capacitors=False)
    coils = link.coil_impedance(F)[:, [0, 1]][:, :, [0, 1]]
    # the TX's own capacitance across its terminals stays: compare the RX side exactly
    assert np.allclose(bare[:, 1, 1], coils[:, 1, 1], rtol=1e-14, atol=0)
    assert np.allclose(bare[:, 0, 1], coils[:, 0, 1], rtol=1e-12, atol=0)


def test_drive_port_eliminates_the_tx_resonator_like_a_matrix_inverse(link):
    # Independent method: invert the loop-impedance matrix of {drive, RX, TX} with the TX
    # closed by its capacitor; the inverse's port block is the port admittance matrix.
    ports = ["drive", "unit 1"]
    z = port_impedance(link, F, ports)
    idx = [4, 1, 0]
    full = link.impedance(F, without=[0])[:, idx][:, :, idx]
    caps = link.capacitances()
    c_tx = caps["series"][0] + caps["parallel"][0]
    full[:, 2, 2] += 1 / (1j * 2 * np.pi * F * c_tx)
    y = np.linalg.inv(full)[:, :2, :2]
    expected = np.linalg.inv(y)
    # rtol: two 3x3 inversions in double precision, condition number ~1e3
    assert np.allclose(z, expected, rtol=1e-10, atol=0)


def test_port_matrix_is_reciprocal_and_passive(link):
    z = port_impedance(link, F, ["drive", "unit 2"])
    assert np.allclose(z, np.swapaxes(z, 1, 2), rtol=1e-14, atol=0)
    hermitian = (z + np.conj(np.swapaxes(z, 1, 2))) / 2
    assert np.all(np.linalg.eigvalsh(hermitian) > 0)
