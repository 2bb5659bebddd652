"""Every command's ``--json``, on every shipped design, says the right units (issue 19 point 9).

tests/cli/test_json_units.py walks most commands on the paper's design and on
``examples/five_units.toml``; this file walks the rest: ``check``, ``inductance`` and
``link`` on every other design in ``coil_designs/`` and ``coil_designs/examples/``,
``metal`` on those with ``[[metal]]``, and the commands left out there: ``study`` (its
tables are formatted cells such as ``"2.874 µH"``, each checked as a JSON value with its
unit), ``metal --study pipe`` and ``ferrite``, ``report``, ``optimise``, ``synthesize``,
``budget --netlist`` and ``--spice`` (skipped without ngspice) and ``cache clear``.

Slow studies run on fewer points (the pipe on one radius and height, the ferrite with one
sheet, the optimiser for one generation, the distance study on two of its distances, the
SPICE transient settled over 150 periods instead of 600) and the model on fewer
frequencies (every link's band check on 5 instead of 31; the fitted design's fit and the
measurement study's overlays on every tenth frequency of their files; one synthetic file
on every tenth of its 101): the units do not depend on how many rows, frequencies or
periods there are. The fit on all 101 frequencies was the largest part of this file's
time (1.5 s in 17 on an idle machine, 10-35 s in 30-77 while other work kept the cores
busy; on 11 frequencies 0.6-1 s).

Every unit is checked by tests/cli/conftest.py's ``units_check``: it parses with pint, is
"rad" only for an angle, "1" (or "%") for a fraction, has the dimension its key names, and
every number has a unit and a plausible magnitude for it. The designs' coils come from the
session's disk cache when another test computed them first.
"""

import functools
import json
from pathlib import Path

import pytest

from wptskin.cli import main
from wptskin.cli.parser import parser
from wptskin.errors import WptskinWarning
from wptskin.iotools.ngspice import ngspice_available

ROOT = Path(__file__).parents[2]
#: The shipped designs but the two that test_json_units.py walks with every command.
DESIGNS = [p for p in sorted((ROOT / "coil_designs").glob("*.toml")) + sorted(
    (ROOT / "coil_designs" / "examples").glob("*.toml"))
    if p.name not in ("kanada2025.toml", "five_units.toml")]

#: Every command and where its --json is walked (this file or test_json_units.py).
WALKED = {"check", "inductance", "link", "geometry", "field", "posture", "metal", "optimise",
          "study", "report", "budget", "sweep", "cache", "ingest", "calibrate", "synthesize"}

#: The study sections run here. "width", "objects", "fitting", "gait" and "optimisation"
#: are the tables of ``metal --study width``, ``metal``, ``posture --study fitting``,
#: ``posture --gait`` and ``optimise``, walked there (each takes seconds as a study);
#: "geometry" has figures only.
STUDIES = ("summary", "coils", "distance", "bending", "measurements", "power")


@pytest.fixture(autouse=True)
def fewer_band_points(monkeypatch):
    """Every link's band check scans 5 frequencies instead of 31 (its worst and where
    keep their keys and units)."""
    from wptskin.link import summary

    assert summary.BAND_POINTS > 5
    monkeypatch.setattr(summary, "BAND_POINTS", 5)


@pytest.fixture()
def fewer_measured_points(monkeypatch):
    """Every measurement a design reads (its ``[calibration.fit]``'s, the study's overlays)
    keeps every tenth frequency: the model is evaluated at 11 instead of 101."""
    import dataclasses

    from wptskin.measure import calibrate

    read = calibrate.measurement_setup

    def every_tenth(*args, **kwargs):
        setup = read(*args, **kwargs)
        m = setup.measurement
        assert len(m.frequency) > 20  # still a band of frequencies to fit
        return dataclasses.replace(setup, measurement=dataclasses.replace(
            m, network=m.network[::10], frequency=m.frequency[::10].copy()))

    monkeypatch.setattr(calibrate, "measurement_setup", every_tenth)


def _run(args, capsys) -> dict:
    assert main([*args, "--json"]) == 0, capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


def test_every_command_is_walked():
    """A new command must be added to a walk (here or in test_json_units.py)."""
    commands = next(a for a in parser()._actions if a.dest == "command").choices
    assert set(commands) == WALKED


@pytest.mark.parametrize("design", DESIGNS, ids=lambda p: p.stem)
def test_every_shipped_design(design, capsys, units_check, fewer_measured_points):
    """check, inductance and link (and metal with [[metal]]) on each shipped design."""
    from wptskin.iotools import read_design

    commands = [["check"], ["inductance"], ["link"]]
    if read_design(design).metal:
        commands.append(["metal"])
    for command in commands:
        data = _run([command[0], str(design), *command[1:]], capsys)
        assert units_check.checked_units(data, f"{design.stem} {command[0]}") > 0


def test_study_tables_say_their_units(kanada_path, capsys, units_check, monkeypatch,
                                     fewer_measured_points):
    """Each study's printed tables: every quantity cell's unit fits its row."""
    from wptskin import studies

    distances = studies.distance_values  # two rows make the table as four do
    monkeypatch.setattr(studies, "distance_values", lambda design: distances(design)[:2])
    for name in STUDIES:
        data = _run(["study", str(kanada_path), name], capsys)
        assert units_check.checked_units(data, name) == 0  # tables of text, no SI numbers
        cells = 0
        for table in data["tables"]:
            for row in table["rows"]:
                label = row[0]
                cells += sum(units_check.check_cell(f"{name}/{table['title']}", label, c)
                             for c in row[1:])
        if name not in ("measurements", "power"):  # no measurements or power table here
            assert cells > 0, f"study {name} printed no quantities"


def test_pipe_ferrite_report_optimise_synthesize_budget_cache(
        root, kanada_path, edited_design, tmp_path, capsys, monkeypatch, units_check):
    from wptskin.link import environment
    from wptskin.measure import synthetic

    metal = str(root / "coil_designs" / "kanada2025_metal.toml")
    # fewer points, the same tables: one pipe radius and height, one ferrite sheet
    monkeypatch.setattr(environment, "pipe_study", functools.partial(
        environment.pipe_study, radii=(0.01,), heights=(0.03,)))
    monkeypatch.setattr(environment, "ferrite_study", functools.partial(
        environment.ferrite_study, ferrite=((0.001, 0.01, 100.0),)))
    data = _run(["metal", metal, "--study", "pipe"], capsys)
    assert units_check.checked_units(data, "pipe") > 0 and data["pipes"]
    with pytest.warns(WptskinWarning, match="not parallel to the surface"):  # the helix
        data = _run(["metal", metal, "--study", "ferrite"], capsys)
    assert units_check.checked_units(data, "ferrite") > 0 and data["cases"]
    data = _run(["report", str(kanada_path), "-o", str(tmp_path / "report"), "--no-pdf",
                 "--sections", "summary", "--quiet"], capsys)
    assert units_check.checked_units(data, "report") > 0  # the sections' seconds
    # one generation of two candidates (the design's search is 6 of 5, and a front)
    small, _ = edited_design(("maxiter = 6", "maxiter = 1"), ("popsize = 5", "popsize = 2"),
                             ('pareto = ["link_efficiency", "conductor_mass"]\n', ""),
                             ("samples = 16", "samples = 2"))
    data = _run(["optimise", str(small)], capsys)
    assert units_check.checked_units(data, "optimise") > 0
    # the keys whose dimension another key gives: an efficiency objective, a width
    assert {k: data["units"][k] for k in ("best", "at_design", "gain", "tx.width",
                                          "metal_clearance")} == {
        "best": "1", "at_design": "1", "gain": "1", "tx.width": "m", "metal_clearance": "m"}
    assert data["sensitivity"][0]["units"] == {
        "value": "m", "minus": "m", "plus": "m", "objective": "1", "objective_minus": "1",
        "objective_plus": "1", "slope": "1/m"}
    every = synthetic.paper_experiments  # one file, at every tenth of its 101 frequencies
    monkeypatch.setattr(synthetic, "paper_experiments", lambda *a, **k: every(*a, **k)[:1])
    monkeypatch.setattr(synthetic, "write_synthetic", functools.partial(
        synthetic.write_synthetic, frequency=synthetic.SYNTHETIC_FREQUENCIES[::10].copy()))
    data = _run(["synthesize", metal, "-o", str(tmp_path / "synthetic")], capsys)
    assert len(data["written"]) == 1
    assert units_check.checked_units(data, "synthesize") == 0  # paths only, no numbers
    data = _run(["budget", str(kanada_path), "--netlist", str(tmp_path / "chain.cir")], capsys)
    assert units_check.checked_units(data, "budget --netlist") > 0
    monkeypatch.setenv("WPTSKIN_CACHE_DIR", str(tmp_path / "cache"))  # not the tests' cache
    data = _run(["cache", "clear"], capsys)
    assert units_check.checked_units(data, "cache clear") == 0  # counts and a path only


@pytest.mark.skipif(not ngspice_available(), reason="ngspice is not installed")
def test_budget_spice_says_its_units(kanada_path, capsys, units_check, monkeypatch):
    from wptskin.power import spice

    # 150 periods settle the shipped design's chain (no drift warning) as 600 do
    monkeypatch.setattr(spice, "compare_with_spice", functools.partial(
        spice.compare_with_spice, settle_periods=150, average_periods=4))
    data = _run(["budget", str(kanada_path), "--spice"], capsys)
    assert units_check.checked_units(data, "budget --spice") > 0
    assert {row["unit"] for row in data["spice"]} == {"W", "V"}


def test_optimisation_units_of_a_front_and_a_count():
    """A mass objective in kg, a whole-number parameter "1", the front's two objectives."""
    from types import SimpleNamespace

    from wptskin.report.optimise_figures import optimisation_units

    study = SimpleNamespace(
        problem=SimpleNamespace(objective="conductor_mass", names=["tx.width", "rx.turns"],
                                integer=("rx.turns",)),
        result=SimpleNamespace(margins={"max_mass": 0.01, "ism_band": 0.002}),
        pareto=SimpleNamespace(objectives=("link_efficiency", "conductor_mass")),
        sensitivity=[{"parameter": "tx.width", "value": 0.04, "slope": 0.5},
                     {"parameter": "rx.turns", "value": 4.0, "slope": 0.001}])
    units, rows = optimisation_units(study)
    assert units == {"best": "kg", "at_design": "kg", "gain": "kg", "tx.width": "m",
                     "rx.turns": "1", "max_mass": "kg", "ism_band": "1",
                     "link_efficiency": "1", "conductor_mass": "kg"}
    assert rows[0]["units"]["slope"] == "kg/m" and rows[1]["units"]["slope"] == "kg"
    assert rows[0]["value"] == 0.04 and "units" not in study.sensitivity[0]  # a copy
