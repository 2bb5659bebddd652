"""A measurement is compared with the model of its own conditions (issue 15, point 5).

The synthetic files in measurements/synthetic were written by the strict form of the same
model (experiment_link), with noise; each sidecar gives the conditions. The model of the
sidecar's conditions must agree with its file to the noise (a few standard errors of the
fitted efficiency), while the design's own motor-free model is off by the motors' 2.7
points; where the model cannot represent a condition, a note says so.
"""

import dataclasses
import re
import shutil

import numpy as np
import pytest

from wptskin.errors import InputError
from wptskin.iotools.sidecar import Conditions
from wptskin.link import coil_parameters
from wptskin.measure.calibrate import efficiency_at_design, measurement_model, measurement_setup
from wptskin.measure.ports import port_impedance
from wptskin.measure.synthetic import conditions_link, describe_conditions
from wptskin.report.document import PreItem
from wptskin.report.measurement_section import measurement_section


@pytest.fixture(scope="module")
def design(kanada):
    return kanada


@pytest.fixture(scope="module")
def own(kanada_link):
    return kanada_link


@pytest.fixture(scope="module")
def synthetic(root):
    """The shipped synthetic measurements."""
    return root / "measurements" / "synthetic"


def efficiencies(design, path, link=None):
    setup = measurement_setup(design, path)
    model, what, notes = measurement_model(design, setup, link=link)
    f = setup.measurement.frequency
    z = {"conditions": port_impedance(model, f, setup.ports, setup.capacitors)}
    if link is not None:
        z["own"] = port_impedance(link, f, setup.ports, setup.capacitors)
    return efficiency_at_design(setup, z, design.frequency), what, notes


def test_the_motors_file_against_the_model_with_the_motors(design, own, synthetic):
    eta, what, notes = efficiencies(design, synthetic / "distance_1.0cm_units.s2p", own)
    measured, error = eta["measured"]
    assert what == "model at 1.0 cm, straight, with the joint units' metal (motors)"
    assert notes == ()
    assert abs(eta["conditions"] - measured) < 3 * error
    assert eta["own"] - measured > 0.02  # the motor-free model: 2.7 pts too high


@pytest.mark.parametrize("name, expected", [
    ("distance_2.0cm.s2p", "model at 2.0 cm, straight, free space"),
    ("bending_C_3cm.s2p", "model at 1.0 cm, C bend of radius 3.0 cm, free space"),
    ("object_metal_pipe.s2p", "model at 1.0 cm, straight, with the design's metal 'pipe'"),
])
def test_each_condition_is_modelled(design, name, expected, synthetic):
    eta, what, notes = efficiencies(design, synthetic / name)
    measured, error = eta["measured"]
    assert what == expected
    assert notes == ()
    assert abs(eta["conditions"] - measured) < 3 * error


def test_the_design_s_own_conditions_reuse_its_link(design, own):
    same = Conditions(tx_rx_distance=design.tx_rx_distance, posture="straight", object="none",
                      joint_units=False)
    model, notes = conditions_link(design, same, link=own)
    assert model is own and notes == ()


def test_a_larger_distance_couples_less(design, own):
    far, notes = conditions_link(design, Conditions(tx_rx_distance=0.02, posture="straight",
                                                    object="none", joint_units=False))
    assert notes == ()
    assert far.design.tx_rx_distance == 0.02 and design.tx_rx_distance == 0.01
    k_far = coil_parameters(far.design, link=far).coupling[0, 1]
    k_own = coil_parameters(design, link=own).coupling[0, 1]
    assert 0 < k_far < k_own


def test_conditions_not_given_are_the_design_s_and_say_so(design, own):
    model, notes = conditions_link(design, None, link=own)
    assert model is own
    assert notes == ("no measurement conditions are given: the model is the design as "
                     "written",)
    _, notes = conditions_link(design, Conditions(tx_rx_distance=0.01), link=own)
    assert notes == ("the conditions do not give the posture or the object or the joint "
                     "units: the model takes the design's",)


def test_what_the_model_cannot_show_is_a_note_or_with_strict_an_error(design, own):
    full = dict(tx_rx_distance=0.01, posture="straight", joint_units=False)
    model, notes = conditions_link(design, Conditions(object="chair", **full), link=own)
    assert model is own  # left out: the free-space model
    assert len(notes) == 1 and "does not know the object 'chair'" in notes[0]
    assert "metal pipe" in notes[0]  # it lists what it knows
    with pytest.raises(InputError, match="`object` must be one of .*'metal pipe'"):
        conditions_link(design, Conditions(object="chair", **full), strict=True)
    _, notes = conditions_link(design, Conditions(object="steel pipe", **full))
    assert notes == ("the object 'steel pipe' is modelled as the design's metal 'pipe'",)
    bent = dict(tx_rx_distance=0.01, posture="C", bend_radius=0.06, object="none")
    model, notes = conditions_link(design, Conditions(joint_units=True, **bent))
    assert model.bodies == ()
    assert notes == ("the model places the joint units' metal on the straight body only: "
                     "the C bend is modelled without it",)
    with pytest.raises(InputError, match="`bend_radius` must be given for a C posture"):
        conditions_link(design, Conditions(posture="C"))


def test_spellings_of_a_metal_object_name_the_same_object(design):
    for spelling in ("metal pipe", "Pipe", "metal_pipe", "  metal  PIPE "):
        text = describe_conditions(design, Conditions(tx_rx_distance=0.01, posture="straight",
                                                      object=spelling, joint_units=False))
        assert text.endswith("with the design's metal 'pipe'")


def test_a_design_without_motors_cannot_hold_joint_units(design):
    bare = dataclasses.replace(design, metal=tuple(m for m in design.metal
                                                   if not m.under_units))
    _, notes = conditions_link(bare, Conditions(tx_rx_distance=0.01, posture="straight",
                                                object="none", joint_units=True))
    assert notes == ("the design has no metal under its units: the joint units' motors "
                     "are left out",)


def test_a_file_without_a_sidecar_is_compared_with_the_design_as_written(design, own,
                                                                         tmp_path, synthetic):
    path = tmp_path / "bare.s2p"
    shutil.copy(synthetic / "distance_1.0cm.s2p", path)
    setup = measurement_setup(design, path)
    model, what, notes = measurement_model(design, setup, link=own)
    assert model is own
    assert what == "model at 1.0 cm, straight, free space"
    assert notes == ("bare.s2p has no sidecar giving its conditions: the model is the "
                     "design as written",)


def test_the_report_section_states_the_conditions_beside_each_number(design, own):
    section = measurement_section(design, own)
    texts = [item.text for item in section.items if isinstance(item, PreItem)]
    assert len(texts) == len(design.measurements) == 2
    units = next(t for t in texts if t.startswith("distance_1.0cm_units.s2p"))
    assert "with the joint units' metal (motors)" in units
    found = re.search(r"measured ([\d.]+) \+- [\d.]+ %, model ([\d.]+) %", units)
    measured, model = map(float, found.groups())
    assert np.isclose(measured, 70.03, atol=0.01)  # the file's value, as printed
    assert abs(model - measured) < 0.4
