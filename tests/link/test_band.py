"""The band check of a link: the ISM band around the design frequency, or the design's own."""

import dataclasses
import warnings

import numpy as np
import pytest

from wptskin.circuit import ISM_BANDS, ism_band, nearest_ism_band
from wptskin.errors import InputError, WptskinWarning
from wptskin.iotools import parse_design
from wptskin.link import BAND_TOLERANCE, Link, drive_configuration, link_summary


def test_itu_ism_bands_are_ordered_and_hold_their_centres():
    # ITU Radio Regulations, Article 5, footnotes 5.138 and 5.150
    assert [(b.low, b.high) for b in ISM_BANDS[:4]] == [
        (6.765e6, 6.795e6), (13.553e6, 13.567e6), (26.957e6, 27.283e6), (40.66e6, 40.70e6)]
    assert all(b.low < b.centre < b.high for b in ISM_BANDS)
    assert all(a.high < b.low for a, b in zip(ISM_BANDS, ISM_BANDS[1:], strict=False))
    for band in ISM_BANDS:
        assert ism_band(band.centre) == band
        assert ism_band(band.low) == band and ism_band(band.high) == band
        assert ism_band(band.low * (1 - 1e-9)) is None


def test_frequencies_between_bands():
    assert ism_band(10e6) is None and ism_band("1 MHz") is None
    assert nearest_ism_band(10e6).centre == 13.56e6
    assert nearest_ism_band(1e6).centre == 6.78e6
    with pytest.raises(InputError, match="`frequency` must be a positive frequency"):
        ism_band(-1.0)


@pytest.fixture(scope="module")
def bare(kanada):
    return dataclasses.replace(kanada, metal=())


def _independent_band(design, low, high):
    """Efficiencies across [low, high] and at f0, with the loads optimal at f0."""
    link = Link.from_design(design)
    via = bool(link.indices("drive"))
    at_f0 = drive_configuration(link, np.array([design.frequency]), via)
    loads = at_f0.optimal_loads()
    grid = np.linspace(low, high, 7)
    eta = drive_configuration(link, grid, via).efficiency(slice(None), loads).efficiency
    return grid, np.asarray(eta), float(at_f0.efficiency(0, loads).efficiency)


@pytest.mark.parametrize("frequency", [6.78e6, 13.56e6, 27.12e6, 40.68e6])
def test_the_check_runs_across_the_band_of_the_design_frequency(bare, frequency):
    design = dataclasses.replace(bare, frequency=frequency)
    summary = link_summary(design)
    band = ism_band(frequency)
    assert summary.band_frequency[0] == band.low and summary.band_frequency[-1] == band.high
    assert np.all((summary.band_frequency >= band.low) & (summary.band_frequency <= band.high))
    grid, eta, eta0 = _independent_band(design, band.low, band.high)
    # the worst point of a resonance peak is a band edge: both grids hold the edges
    assert summary.band.worst == pytest.approx(eta.min(), rel=1e-9, abs=0)
    assert summary.band.margin == pytest.approx(eta.min() - (eta0 - BAND_TOLERANCE),
                                                rel=1e-9, abs=0)


def test_13_56_mhz_is_not_compared_with_the_6_78_mhz_band(bare):
    # the old check evaluated 6.765-6.795 MHz and interpolated eta(f0) clamped at its edge
    summary = link_summary(dataclasses.replace(bare, frequency=13.56e6))
    assert 13.553e6 <= summary.band.worst_frequency <= 13.567e6


def test_a_design_names_its_own_band(bare):
    design = dataclasses.replace(bare, frequency=10e6, band=(9.9e6, 10.1e6))
    summary = link_summary(design)
    grid, eta, eta0 = _independent_band(design, 9.9e6, 10.1e6)
    assert summary.band_frequency[[0, -1]].tolist() == [9.9e6, 10.1e6]
    assert summary.band.worst == pytest.approx(eta.min(), rel=1e-9, abs=0)
    assert summary.band.margin == pytest.approx(eta.min() - eta0 + BAND_TOLERANCE,
                                                rel=1e-9, abs=0)


def test_a_frequency_in_no_band_warns_and_skips_the_check(bare):
    with pytest.warns(WptskinWarning, match=r"10 MHz lies in no ISM band \(the nearest is "
                      r"13.553-13.567 MHz"):
        summary = link_summary(dataclasses.replace(bare, frequency=10e6))
    assert summary.band is None and summary.band_frequency.size == 0


def test_band_in_the_design_file(tmp_path, kanada_path):
    text = kanada_path.read_text().replace('frequency = "6.78 MHz"',
                                           'frequency = "10 MHz"\nband = ["9.9 MHz", "10.1 MHz"]',
                                           1)
    assert read_design_text(text).band == (9.9e6, 10.1e6)
    bad = text.replace('band = ["9.9 MHz", "10.1 MHz"]', 'band = ["10.1 MHz", "9.9 MHz"]')
    with pytest.raises(InputError, match=r"design.toml:13: `design.band` must be \[low, high\]"):
        read_design_text(bad)
    with pytest.raises(InputError, match="`design.band` must be an array of exactly 2"):
        read_design_text(text.replace('band = ["9.9 MHz", "10.1 MHz"]', 'band = ["9 MHz"]'))


def read_design_text(text):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return parse_design(text, path="design.toml")
