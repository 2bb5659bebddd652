"""The power budget: conservation, consistency, brown-out, and the ngspice transient."""

import dataclasses

import numpy as np
import pytest

from wptskin.circuit.amplifier import fundamental_amplitude
from wptskin.errors import InputError
from wptskin.iotools.ngspice import ngspice_available
from wptskin.link import Link
from wptskin.power.budget import (
    chain_matrix,
    operating_point,
    output_capacitance,
    supply_for_power,
    unit_demand,
)


@pytest.fixture(scope="module")
def design(kanada):
    """The paper's design (the root conftest's ``kanada``)."""
    return kanada


@pytest.fixture(scope="module")
def budget(design):
    return operating_point(design)


def with_power(design, **changes):
    return dataclasses.replace(design, power=dataclasses.replace(design.power, **changes))


def test_every_watt_is_accounted_for(budget):
    stages = budget.stages()
    supply = stages[0][1]
    # losses and deliveries add up to the supply: the stages are exact partitions
    assert sum(p for _, p in stages[1:]) == pytest.approx(supply, rel=1e-9, abs=0)
    assert all(p >= 0 for _, p in stages)
    assert budget.delivered_power == pytest.approx(3 * 1.2, rel=1e-12, abs=0)
    assert budget.residual < 1e-9


def test_the_solution_satisfies_the_circuit(design, budget):
    # independent check of the self-consistency: rebuild the network with the solved
    # rectifier admittances and the amplifier source, solve it, and compare
    link = Link.from_design(design)
    chain = chain_matrix(link)
    f = design.frequency
    mat = chain.z.copy()
    mat[chain.driven, chain.driven] += design.power.amplifier.path_resistance
    for i, unit in zip(chain.rx, budget.units, strict=True):
        mat[i, i] += 1 / unit.rectifier.admittance(f)
    rhs = np.zeros(len(mat), complex)
    rhs[chain.driven] = fundamental_amplitude(design.power.amplifier, 9.0)
    cur = np.linalg.solve(mat, rhs)
    assert np.allclose(cur, budget.coil_current, rtol=1e-10, atol=0)
    for i, unit in zip(chain.rx, budget.units, strict=True):
        r = unit.rectifier
        # the current through R_ac is the diodes' peak current pi I_dc / 2
        through = abs(cur[i] / (r.resistance * r.admittance(f)))
        assert through == pytest.approx(np.pi * r.dc_current / 2, rel=1e-9, abs=0)
        assert r.dc_current == pytest.approx(unit.regulator.input_current, rel=1e-12,
                                             abs=0)
    # power out of the source = everything the network and its terminations absorb
    absorbed = 0.5 * np.real(np.conj(cur) @ (mat - np.diag(
        [design.power.amplifier.path_resistance if k == chain.driven else 0.0
         for k in range(len(mat))])) @ cur)
    assert budget.amplifier_output_power == pytest.approx(absorbed, rel=1e-9, abs=0)


def test_demand_of_a_unit(design):
    spec = design.power
    current, load, charge = unit_demand(spec, 0)
    m = spec.manager
    assert load == 1.2 and charge == 0.0
    assert current == pytest.approx(1.2 / m.path_efficiency / 5 + m.quiescent_current,
                                    rel=1e-12, abs=0)
    current, _, charge = unit_demand(spec, 0, charging=True)
    assert charge == pytest.approx(m.charge_current * spec.battery.voltage, rel=1e-12,
                                   abs=0)
    no_board = with_power(design, manager=None, battery=None)
    assert unit_demand(no_board.power, 1) == pytest.approx((0.24, 1.2, 0.0), rel=1e-12,
                                                           abs=0)
    ohms = with_power(design, loads=[("resistance", 25.0)] * 3)
    assert unit_demand(ohms.power, 2)[1] == pytest.approx(1.0, rel=1e-12, abs=0)


def test_the_drive_loop_is_resonated_by_default(design):
    link = Link.from_design(design)
    c = output_capacitance(design, link)
    loop = link.indices("drive")[0]
    l_loop = link.inductance(design.frequency)[0, loop, loop]
    assert 2 * np.pi * design.frequency * np.sqrt(l_loop * c) == pytest.approx(
        1.0, rel=1e-12, abs=0)
    assert output_capacitance(with_power(design, output_capacitance=0.0), link) == 0.0


def test_an_untuned_drive_loop_browns_the_units_out(design, budget):
    weak = operating_point(with_power(design, output_capacitance=0.0))
    # the loop's 13 ohm reactance limits its current: far less power reaches the units
    assert weak.supply_power < 0.1 * budget.supply_power
    assert all(u.browned_out for u in weak.units)
    assert all(not u.browned_out for u in budget.units)


def test_supply_for_the_papers_input(design):
    volts, b = supply_for_power(design, 7.6)
    assert b.supply_power == pytest.approx(7.6, rel=1e-6, abs=0)
    assert 3 < volts < 9 and b.delivered_power == pytest.approx(3.6, rel=1e-9, abs=0)
    assert all(not u.browned_out for u in b.units)
    with pytest.raises(InputError, match="`supply_power` must be drawn at some supply"):
        supply_for_power(design, 1e6)


def test_regulators_pass_what_they_get_with_given_currents(design, budget):
    lower = operating_point(design, currents=[0.1, 0.2, 0.26])
    assert [u.regulator.output_current for u in lower.units] == [0.1, 0.2, 0.26]
    assert all(u.load_power < 1.2 for u in lower.units)
    assert sum(p for _, p in lower.stages()[1:]) == pytest.approx(
        lower.supply_power, rel=1e-9, abs=0)


def test_no_power_table(design):
    with pytest.raises(InputError, match=r"must have a \[power\] table"):
        operating_point(dataclasses.replace(design, power=None))


@pytest.mark.skipif(not ngspice_available(), reason="ngspice is not installed")
@pytest.mark.parametrize("supply", [9.0, 4.5])
def test_ngspice_transient_agrees_stage_by_stage(design, supply):
    # The transient has the square wave, dead time, exact diode I-V and charge, ripple;
    # the analytic model the fundamental, R_ac || C_j and a sine source. The issue asks
    # for agreement within a few points per stage: we hold each power to 1 point of
    # the input and the rectifier voltages to 2 % (measured: <= 0.4 points, 0.3 %).
    from wptskin.power.spice import compare_with_spice

    rows = compare_with_spice(with_power(design, supply_voltage=supply))
    names = [r.name for r in rows]
    assert names[:3] == ["DC supply", "amplifier output", "switch conduction"]
    assert sum(n.startswith("DC voltage") for n in names) == 3
    for r in rows:
        limit = 0.02 if r.unit == "V" else 0.01
        assert abs(r.difference) < limit, (r.name, r.analytic, r.spice)


def test_spice_refuses_what_it_cannot_draw(design):
    from wptskin.power.spice import chain_circuit

    budget = operating_point(design)
    metal = dataclasses.replace(Link.from_design(design), halfspace=([(np.inf, 1e6, 1)],
                                                                     -0.02))
    with pytest.raises(InputError, match="must be a lumped link"):
        chain_circuit(design, budget, metal)
    parallel = dataclasses.replace(design, tuning=dataclasses.replace(design.tuning,
                                                                      rx="parallel"))
    with pytest.raises(InputError, match="series-tuned TX and RX"):
        chain_circuit(parallel, budget)
    circuit = chain_circuit(design, budget)
    assert circuit.terminated == (0,) and circuit.driven == 4
    assert circuit.load_current == tuple(u.regulator.input_current for u in budget.units)


def test_netlist_written_for_the_user(design, tmp_path):
    from wptskin.power.spice import write_netlist

    path = write_netlist(design, tmp_path / "chain.cir")
    text = path.read_text()
    assert text.startswith("* wptskin power chain: full bridge at 6780000 Hz, 5 coils")
    assert text.count("\nK") == 10 and ".model drect D(IS=2.4e-06 N=1.44" in text
    assert ".tran" in text and text.rstrip().endswith(".end")


def test_budget_spice_without_ngspice_is_one_clear_line(tmp_path, kanada_path):
    import os
    import subprocess
    import sys

    env = {**os.environ, "PATH": str(tmp_path)}  # nothing on the PATH: no ngspice
    run = subprocess.run([sys.executable, "-m", "wptskin.cli", "budget", str(kanada_path),
                          "--spice"], capture_output=True, text=True, env=env, check=False)
    assert run.returncode == 1
    assert run.stderr.strip().splitlines() == [run.stderr.strip()]
    assert "ngspice must be installed and on the PATH" in run.stderr
