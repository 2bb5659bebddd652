"""The studies take their ranges from the design: [studies] tables, else derived defaults."""

import dataclasses
import math

import numpy as np
import pytest

from wptskin import studies
from wptskin.design.specs import StudyOptions
from wptskin.errors import InputError
from wptskin.iotools import parse_design, read_design
from wptskin.posture import s_shape


@pytest.fixture(scope="module")
def derived(kanada):
    """The paper's design without its [studies] tables: every range derived."""
    return dataclasses.replace(kanada, studies={})


def test_the_shipped_design_writes_the_papers_ranges(kanada):
    assert studies.width_values(kanada) == (0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08)
    assert studies.distance_values(kanada) == (0.005, 0.01, 0.015, 0.02)
    assert studies.bending_values(kanada) == (0.03, 0.06, 0.09)
    fit = kanada.study("fitting")
    assert fit.setting("segments", None) == (2, 3, 4, 5)
    assert fit.setting("quarter_length", None) == pytest.approx(0.15, rel=1e-12, abs=0)


def test_derived_ranges_reproduce_the_papers_for_its_design(derived):
    # 0.5-2 x the 4 cm TX; 0.5-2 x the 1 cm gap; r_max = floor(0.95 x 60 cm / 2 pi)
    # = 9.0 cm, r_min = max(r_max / 3, 0.75 x 4 cm) = 3 cm
    assert studies.width_values(derived) == (0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08)
    assert studies.distance_values(derived) == (0.005, 0.01, 0.015, 0.02)
    assert studies.bending_values(derived) == (0.03, 0.06, 0.09)


@pytest.mark.parametrize("length, rx", [(0.35, 0.03), (0.2, 0.03), (1.0, 0.04), (0.6, 0.06)])
def test_bending_radii_fit_the_body(derived, length, rx):
    rx_winding = dataclasses.replace(derived.rx, length=rx, width=rx)
    units = (dataclasses.replace(derived.units[0], position=length / 2),)
    design = dataclasses.replace(derived, body_length=length, rx=rx_winding, units=units,
                                 tx=dataclasses.replace(derived.tx, length=0.9 * length),
                                 drive_loop=None, metal=(), power=None)
    radii = studies.bending_values(design)
    assert 1 <= len(radii) <= 3 and list(radii) == sorted(radii)
    assert max(radii) <= 0.95 * length / (2 * math.pi) + 1e-12
    for r in radii:  # every S shape of these radii fits the body (this raised before)
        s_shape(length, r, centre=length / 2)


def test_the_new_users_design_gets_its_own_ranges(examples):
    # a 30 x 3 cm TX on a 35 cm body, two 3 cm RX
    design = read_design(examples / "short_three_turn.toml")
    assert studies.width_values(design) == tuple(np.round(np.linspace(0.015, 0.06, 7), 4))
    assert studies.bending_values(design)[-1] == 0.052  # floor(0.95 * 35 / 2 pi) cm
    assert studies.distance_values(design)[1] == design.tx_rx_distance


def test_widths_that_cannot_carry_the_turns_are_left_out(derived):
    planar = dataclasses.replace(derived, tx=dataclasses.replace(
        derived.tx, winding="planar", turns=4, pitch=0.004), drive_loop=None)
    widths = studies.width_values(dataclasses.replace(planar, studies={
        "width": StudyOptions(values=(0.01, 0.02, 0.04))}))
    assert widths == (0.04,)  # four 4 mm turns need more than 2 x 3 x 4 mm = 24 mm


def test_distances_where_the_wires_touch_are_left_out(derived):
    design = dataclasses.replace(derived, studies={
        "distance": StudyOptions(values=(0.001, 0.005))})
    assert studies.distance_values(design) == (0.005,)  # radii 1 + 0.25 mm


def test_fitting_follows_the_body_and_the_unit_count(derived):
    units = (dataclasses.replace(derived.units[0], position=0.12),
             dataclasses.replace(derived.units[1], position=0.24))
    design = dataclasses.replace(derived, body_length=0.35, units=units,
                                 tx=dataclasses.replace(derived.tx, length=0.3),
                                 drive_loop=None, metal=(), power=None, studies={
                                     "fitting": StudyOptions(settings={"draws": 8})})
    fit = studies.fitting(design)
    assert list(fit.segment_counts) == [2, 3, 4, 5]  # from 2 for N = 2 units
    assert fit.total_length == pytest.approx(0.35, rel=1e-12, abs=0)


def test_objects_are_the_non_metals_and_the_designs_metal(kanada, derived):
    assert studies.object_names(kanada) == ["none", "wood", "water bottle", "metal pipe"]
    assert studies.object_names(dataclasses.replace(derived, metal=())) == [
        "none", "wood", "water bottle"]
    cases = studies.experiments(kanada, "distance")
    assert [(c.conditions.tx_rx_distance, c.conditions.joint_units) for c in cases] == [
        (d, units) for d in (0.005, 0.01, 0.015, 0.02) for units in (False, True)]
    with pytest.raises(InputError, match="`group` must be 'distance' or 'objects'"):
        studies.experiments(kanada, "bending")


STUDIES = '''
[studies.width]
values = ["3 cm", "5 cm"]

[studies.bending]
enabled = false

[studies.fitting]
segments = [2, 3]
draws = 10
'''


def test_studies_in_a_design_file(kanada_path):
    design = parse_design(kanada_path.read_text().split("\n[studies.width]")[0] + STUDIES)
    assert studies.width_values(design) == (0.03, 0.05)
    assert not design.study("bending").enabled and design.study("gait").enabled
    assert design.study("fitting").setting("draws", 1000) == 10


@pytest.mark.parametrize("text, message", [
    ('[studies.widht]\nvalues = ["3 cm"]', r"`studies.widht` is not a known key.*Did you "
                                            r"mean `width`"),
    ('[studies.width]\nvalues = ["3 kg"]', r"`studies.width.values\[0\]` must be a length"),
    ('[studies.width]\nvalues = ["-3 cm"]', r"`studies.width.values` must be a positive "
                                            "length"),
    ('[studies.width]\nvalues = []', r"`studies.width.values` must be an array of one or "
                                     "more"),
    ('[studies.gait]\nsteps = 0', r"`studies.gait.steps` must be positive; got 0"),
    ('[studies.gait]\nvalues = ["1 cm"]', r"`studies.gait.values` is not a known key"),
    ('[studies.bending]\nenabled = "no"', r"`studies.bending.enabled` must be true or "
                                          "false"),
])
def test_bad_studies_are_located(text, message, kanada_path):
    base = kanada_path.read_text().split("\n[studies.width]")[0]
    with pytest.raises(InputError, match=message) as info:
        parse_design(base + "\n" + text + "\n", path="d.toml")
    assert info.value.line is not None and info.value.line > base.count("\n")


REFERENCE = '''
[reference]
source = "bench, 2026-05-01"
efficiency = 0.42

[reference.rx]
inductance = "1.9 uH"
'''


def test_a_reference_in_a_design_file_and_its_checks(kanada_path):
    base = kanada_path.read_text().split("\n[reference]")[0]
    rest = kanada_path.read_text().split("\n[studies.width]")[1]
    design = parse_design(base + REFERENCE + "\n[studies.width]" + rest)
    ref = design.reference
    assert ref.source == "bench, 2026-05-01" and ref.efficiency == 0.42
    assert ref.rx.inductance == pytest.approx(1.9e-6, rel=1e-12, abs=0)
    assert not ref.tx.given and ref.rx.given and ref.object_drops == {}
    with pytest.raises(InputError, match=r"`reference.efficiency` must be a fraction "
                       r"between 0 and 1 \(60 % is 0.6\); got 60.0"):
        parse_design(base + REFERENCE.replace("0.42", "60"), path="d.toml")
    with pytest.raises(InputError, match="`reference` must have the key `source`"):
        parse_design(base + REFERENCE.replace('source = "bench, 2026-05-01"', ""))
    with pytest.raises(InputError, match=r"`reference.input_power` must be a power"):
        parse_design(base + REFERENCE.replace("efficiency = 0.42",
                                              'efficiency = 0.42\ninput_power = "7 V"'))


def test_the_obstacle_study_runs_the_papers_sequence_with_changes(kanada):
    assert studies.PAPER_OBSTACLE["speed"] == studies.PAPER_OBSTACLE_SPEED == 0.0076
    with pytest.raises(TypeError):  # read-only: a change is a new mapping
        studies.PAPER_OBSTACLE["dt"] = 1.0
    sequence, results = studies.obstacle(kanada, duration=4.0)
    assert sequence.times.tolist() == [0.0, 2.0, 4.0]  # the paper's dt, 2 s
    # the held units move rearward at the paper's 0.76 cm/s
    np.testing.assert_allclose(sequence.joints[1, 1:3] - sequence.joints[0, 1:3],
                               [2.0 * 0.0076] * 2, rtol=1e-12)
    assert len(results) == 3 and all(0.5 < r.joint_as_driven < 1 for r in results)


def test_the_papers_fitting_study_is_what_the_shipped_design_asks(kanada):
    """PAPER_FITTING and kanada2025.toml's [studies.fitting] and body give one study."""
    from wptskin.posture import fitting_study

    few = {"draws": 3}
    design = dataclasses.replace(kanada, studies={**kanada.studies, "fitting": StudyOptions(
        settings={**kanada.study("fitting").settings, **few})})
    from_design = studies.fitting(design)
    paper = fitting_study(**{**studies.PAPER_FITTING, "n_draws": 3})
    np.testing.assert_array_equal(from_design.random_rmse, paper.random_rmse)
    np.testing.assert_array_equal(from_design.equal_rmse, paper.equal_rmse)
