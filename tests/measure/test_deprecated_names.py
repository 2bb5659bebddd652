"""The names before one name per quantity (issue 18) still work one release, with a warning."""

import numpy as np
import pytest

from wptskin.measure.extract import at_frequency, two_port

L1, L2, M, R1, R2 = 2.5e-6, 2.1e-6, 0.17e-6, 1.5, 0.7


@pytest.fixture(scope="module")
def result():
    freq = np.linspace(6.7e6, 6.86e6, 21)
    w = 2 * np.pi * freq
    z = np.empty((freq.size, 2, 2), dtype=complex)
    z[:, 0, 0], z[:, 1, 1] = R1 + 1j * w * L1, R2 + 1j * w * L2
    z[:, 0, 1] = z[:, 1, 0] = 1j * w * M
    return two_port(freq, z)


def test_two_port_result_mutual_is_mutual_inductance(result):
    np.testing.assert_allclose(result.mutual_inductance, M, rtol=1e-12)  # exact data
    with pytest.warns(DeprecationWarning) as caught:
        old = result.mutual
    assert [str(w.message) for w in caught] == [
        "`TwoPortResult.mutual` is deprecated; use `mutual_inductance`"]
    assert caught[0].filename == __file__
    assert old is result.mutual_inductance


def test_point_estimate_of_mutual_is_that_of_mutual_inductance(result):
    est = at_frequency(result, 6.78e6)
    assert "mutual" not in est.values
    with pytest.warns(DeprecationWarning,
                      match=r'`PointEstimate\["mutual"\]` is deprecated; use '
                            r'`\["mutual_inductance"\]`') as caught:
        old = est["mutual"]
    assert caught[0].filename == __file__
    assert old == est["mutual_inductance"] == est.values["mutual_inductance"]


def test_fit_group_and_geometry_key_layout_distance_are_renamed_with_a_warning(kanada):
    from wptskin.design import check_fit_parameters
    from wptskin.measure.geometry_fit import with_geometry

    with pytest.warns(DeprecationWarning, match=r"`fit parameter 'layout.distance'` is "
                      r"deprecated; use `'layout.tx_rx_distance'`"):
        groups = check_fit_parameters(["extra_resistance", "layout.distance"])
    assert groups == ("extra_resistance", "layout.tx_rx_distance")
    new = with_geometry(kanada, {"layout.tx_rx_distance": 0.012}, "here")
    with pytest.warns(DeprecationWarning, match="use `'layout.tx_rx_distance'`") as caught:
        old = with_geometry(kanada, {"layout.distance": 0.012}, "here")
    assert caught[0].filename == __file__
    assert old == new and old.tx_rx_distance == 0.012
    assert old.calibration["rx"].geometry == (("layout.tx_rx_distance", 0.012, 0.01),)
