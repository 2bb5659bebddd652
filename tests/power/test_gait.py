"""Power and charge over a gait: bookkeeping, brown-out, moving units."""

import dataclasses

import numpy as np
import pytest

from wptskin.errors import InputError
from wptskin.power.gait import gait_power
from wptskin.studies import PAPER_OBSTACLE


@pytest.fixture(scope="module")
def design(kanada):
    """The paper's design (the root conftest's ``kanada``)."""
    return kanada


def with_power(design, **changes):
    return dataclasses.replace(design, power=dataclasses.replace(design.power, **changes))


def test_a_strong_link_charges_every_cell(design):
    g = gait_power(design, "serpentine", steps=4, cycles=1, period=8.0)
    spec = design.power
    assert g.times.tolist() == [0.0, 2.0, 4.0, 6.0]
    assert not g.browned_out.any() and not g.short.any()
    assert np.allclose(g.load, 1.2, rtol=1e-12, atol=0)
    # charging at the board's charge current for 8 s: dQ = I t / capacity
    gained = spec.manager.charge_current * 8.0 / spec.battery.capacity
    assert np.allclose(g.charge[-1] - g.charge[0], gained, rtol=1e-12, atol=0)
    assert g.time_to_empty() == {}


def test_a_weak_link_drains_the_cells_and_browns_out(design):
    # the untuned drive loop cannot carry the units: the cells supply the load until
    # they are empty (a tiny initial charge so that it happens within the gait)
    weak = with_power(design, output_capacitance=0.0, initial_charge=0.002)
    g = gait_power(weak, "serpentine", steps=4, cycles=1, period=8.0)
    spec = weak.power
    m, cell = spec.manager, spec.battery
    assert g.short.any() and g.browned_out.any()
    first = g.brownouts()[0]
    assert first[0] in g.names
    # bookkeeping: the charge falls by the energy drawn over the cell's energy
    step = 2.0
    drawn = -g.cell.clip(max=0).sum(axis=0) * step
    assert np.allclose(g.charge[0] - g.charge[-1], drawn / cell.energy, rtol=1e-9, atol=0)
    # a short unit's load gets what the link gives through the path plus the boost output
    k = int(np.flatnonzero(g.short[0])[0])
    direct = g.load[0, k] + g.cell[0, k] * m.boost_efficiency
    assert 0 <= direct <= 1.2 + 1e-12
    assert np.all(g.charge >= 0) and np.all(g.charge <= 1)


def test_obstacle_gait_moves_the_units(design):
    g = gait_power(design, "obstacle", obstacle={**PAPER_OBSTACLE, "duration": 4.0, "dt": 2.0})
    assert g.gait == "obstacle" and len(g.times) == 3
    assert g.names == ("unit 1", "unit 2", "fixed unit")
    assert np.all(g.supply_power > 0)


def test_bad_gait(design):
    with pytest.raises(InputError, match="`gait` must be one of"):
        gait_power(design, "walk")
    with pytest.raises(InputError, match="`obstacle` must be given for the obstacle-aided"):
        gait_power(design, "obstacle")
    with pytest.raises(InputError, match=r"must have a \[power\] table"):
        gait_power(dataclasses.replace(design, power=None))
