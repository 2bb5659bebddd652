import dataclasses

import numpy as np
import pytest

from wptskin.errors import InputError
from wptskin.geometry.materials import Conductor
from wptskin.link import link_summary
from wptskin.optimise import (
    COSTS,
    DENSITY,
    OBJECTIVES,
    conductor_length,
    conductor_mass,
    dc_efficiency,
    link_efficiency,
    link_efficiency_with_motors,
    mean_gait_efficiency,
    weakest_unit_power,
    worst_gait_efficiency,
)
from wptskin.power.budget import operating_point
from wptskin.sweep.parameters import apply_parameters


def test_registry_names_every_objective():
    assert set(OBJECTIVES) == {"worst_gait_efficiency", "mean_gait_efficiency",
                               "weakest_unit_power", "dc_efficiency", "link_efficiency",
                               "link_efficiency_with_motors"}
    assert set(COSTS) == {"conductor_mass", "conductor_length", "unit_count"}


def test_unit_count_and_a_front_against_it():
    from pathlib import Path

    from wptskin.iotools import read_design
    from wptskin.optimise import Problem, pareto_front

    design = read_design(Path(__file__).parents[2] / "coil_designs" / "kanada2025.toml")
    assert COSTS["unit_count"](design) == 3.0
    problem = Problem(design, names=("units.count",), bounds=((1, 4),),
                      objective="dc_efficiency", constraints=(), integer=("units.count",))
    front = pareto_front(problem, "unit_count", n=4, seed=0)
    counts = [row["unit_count"] for row in front.table]
    eff = [row["dc_efficiency"] for row in front.table]
    # at 9 V the surplus goes into the regulators: more units take more of it, so each
    # extra unit raises the DC-to-DC efficiency and every count is on the front
    assert counts == sorted(counts) and np.all(np.diff(eff) > 0)


def test_conductor_mass_is_length_times_area_times_density(design):
    coils = design.coils()
    tx, rx = coils[0], coils[1]
    expected = (float(tx.length) * np.pi * 1e-3 ** 2 * DENSITY["galinstan"]
                + 3 * float(rx.length) * np.pi * 0.25e-3 ** 2 * DENSITY["copper"])
    assert conductor_mass(design) == pytest.approx(expected, rel=1e-12, abs=0)
    # the drive loop is not counted
    assert conductor_length(design) == pytest.approx(float(tx.length) + 3 * float(rx.length),
                                                     rel=1e-12, abs=0)
    thicker = apply_parameters(design, {"rx.wire_radius": 0.28e-3})
    gain = conductor_mass(thicker) - conductor_mass(design)
    assert gain == pytest.approx(3 * float(rx.length) * np.pi * (0.28e-3 ** 2 - 0.25e-3 ** 2)
                                 * 8960, rel=1e-9, abs=0)


def test_unknown_conductor_density_is_refused(design):
    brass = dataclasses.replace(design.rx, conductor=Conductor("brass", conductivity=1.5e7))
    with pytest.raises(InputError, match="must have a known density"):
        conductor_mass(dataclasses.replace(design, rx=brass))


def test_link_efficiency_is_the_joint_loop_measure(design):
    s = link_summary(design)
    assert link_efficiency(design) == pytest.approx(s.joint_loop, rel=1e-12)
    direct = dataclasses.replace(design, drive_loop=None)
    assert link_efficiency(direct) == pytest.approx(link_summary(direct).joint_direct,
                                                    rel=1e-12)


def test_power_objectives(design):
    budget = operating_point(design)
    assert weakest_unit_power(design) == pytest.approx(1.2, rel=1e-9, abs=0)
    assert dc_efficiency(design) == budget.efficiency
    assert 0 < dc_efficiency(design) < 1
    low = apply_parameters(design, {"power.supply_voltage": 2.0})
    assert weakest_unit_power(low) == 0.0  # browned out


def test_gait_objectives(design):
    worst = worst_gait_efficiency(design, steps=2)
    mean = mean_gait_efficiency(design, steps=2)
    assert 0.5 < worst <= mean < 1
    with pytest.raises(InputError, match="`steps` must be a whole number"):
        worst_gait_efficiency(design, steps=0)


def test_motors_objective_needs_under_units_metal(design):
    with pytest.raises(InputError, match="must have `under_units` metal"):
        link_efficiency_with_motors(dataclasses.replace(design, metal=()))


def test_efficiency_objectives_take_a_named_measure(design):
    from wptskin.link import Link
    from wptskin.link.measures import efficiency

    link = Link.from_design(design)
    # default: as the design is driven (through its drive loop, all receivers)
    assert link_efficiency(design) == pytest.approx(float(efficiency(link, "joint_loop")),
                                                    rel=1e-12)
    # a pair measure takes the first unit's RX
    assert link_efficiency(design, "pair_direct") == pytest.approx(
        float(efficiency(link, "pair_direct")[0]), rel=1e-12)
