import dataclasses

import numpy as np
import pytest

from wptskin.design import Tuning
from wptskin.errors import InputError
from wptskin.link import link_summary
from wptskin.optimise import (
    CONSTRAINTS,
    conductor_mass,
    ism_band,
    max_mass,
    metal_clearance,
    min_unit_power,
)
from wptskin.sweep.parameters import apply_parameters


def test_registry():
    assert set(CONSTRAINTS) == {"max_mass", "max_length", "min_unit_power", "ism_band",
                                "metal_clearance"}


def test_max_length_margin(design):
    from wptskin.optimise import conductor_length, max_length

    assert max_length(design, 5.0) == pytest.approx(5.0 - conductor_length(design),
                                                    rel=1e-12, abs=0)
    assert max_length(design, 0.1) < 0


def test_max_mass_margin(design):
    assert max_mass(design, 0.1) == pytest.approx(0.1 - conductor_mass(design), rel=1e-12,
                                                  abs=0)
    assert max_mass(design, 0.01) < 0


def test_min_unit_power_margin(design):
    assert min_unit_power(design, 1.0) == pytest.approx(0.2, rel=1e-9, abs=0)
    assert min_unit_power(apply_parameters(design, {"power.supply_voltage": 2.0}), 1.0) == -1.0


def test_ism_band_margin_shifts_with_the_limit(design):
    band = link_summary(design).band
    assert ism_band(design) == pytest.approx(band.margin, rel=1e-12, abs=1e-15)
    assert ism_band(design, 0.02) == pytest.approx(band.margin + 0.01, rel=1e-12, abs=1e-15)
    assert ism_band(design, 0.0) < 0  # the band edges are below the centre


def test_ism_band_uses_the_design_e_series(design):
    rounded = dataclasses.replace(design, tuning=dataclasses.replace(
        design.tuning or Tuning(), e_series="E6"))
    assert ism_band(rounded) == pytest.approx(link_summary(rounded).band.margin, rel=1e-12,
                                              abs=1e-15)
    assert ism_band(rounded) != ism_band(design)


def test_metal_clearance_is_the_brute_force_minimum(design):
    nodes = np.concatenate([b.nodes for b in design.bodies()])
    points = np.concatenate([c.points for c in design.coils()])
    brute = np.sqrt(((points[:, None, :] - nodes[None, :, :]) ** 2).sum(-1)).min()
    assert metal_clearance(design, 0.002) == pytest.approx(brute - 0.002, rel=1e-12, abs=0)
    assert metal_clearance(dataclasses.replace(design, metal=()), 1.0) == np.inf


@pytest.mark.parametrize("function", [max_mass, min_unit_power, ism_band, metal_clearance])
def test_bad_limit(design, function):
    with pytest.raises(InputError, match="must be a finite number"):
        function(design, float("nan"))
