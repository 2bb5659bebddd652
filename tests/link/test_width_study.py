"""The width study is the paper's study: pair_direct by default, a drive loop never fixed.

The paper's FEKO sweep (Kanada et al. 2025, Fig. 3c) is a TX-RX two-port with no drive
loop: the optimum is at 4-5 cm, 2 cm is worst, and the motors cost more as the TX widens.
Through a fixed 3 x 3 cm loop the optimum followed the loop's size instead (the loop's k
to the TX falls as the TX widens), an artifact of the model, not of the coils.
"""

import dataclasses
import json

import numpy as np
import pytest

from wptskin.cli import main
from wptskin.em import inductance_matrix
from wptskin.errors import InputError
from wptskin.link import Link
from wptskin.link.environment import loop_for_width, width_study
from wptskin.link.measures import efficiency

WIDTHS = (0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08)  # the paper's Fig. 3c


@pytest.fixture(scope="module")
def design(kanada):
    """The paper's design (the root conftest's ``kanada``)."""
    return kanada


@pytest.fixture(scope="module")
def paper(design):
    return width_study(design, WIDTHS)


def test_pair_direct_puts_the_optimum_where_the_paper_does(paper):
    eta = np.array([p.efficiency for p in paper.points])
    with_motors = np.array([p.efficiency_with_metal for p in paper.points])
    assert str(paper.measure) == "pair_direct (matched)" and paper.unit == "unit 1"
    assert paper.best().width == 0.04 and paper.best(with_metal=True).width == 0.04
    assert eta[3] > eta[4] > eta[2 - 1]  # 5 cm close behind 4 cm, both above 3 cm
    assert eta[0] == eta.min()  # 2 cm is the worst
    cost = eta - with_motors
    assert np.all(cost > 0)
    assert cost[-1] > cost[2] + 0.01  # the motors cost over a point more at 8 cm than 4 cm


def test_each_width_is_the_measure_of_that_design(design, paper):
    own = paper.points[WIDTHS.index(design.tx.width)]
    assert own.efficiency == pytest.approx(
        float(efficiency(Link.from_design(design), "pair_direct")[0]), rel=1e-12)
    motors = Link.from_design(design, bodies=design.bodies("motors"))
    assert own.efficiency_with_metal == pytest.approx(
        float(efficiency(motors, "pair_direct")[0]), rel=1e-12)


def test_a_loop_measure_resizes_the_loop_and_reports_its_coupling(design):
    study = width_study(design, (0.03, 0.06), metal=(), measure="pair_loop")
    assert study.loop_rule.startswith("the drive loop's side is the TX width less 1 cm")
    for point in study.points:
        assert point.loop_side == pytest.approx(point.width - 0.01, abs=1e-15)
        loop, _ = loop_for_width(design, point.width)
        variant = dataclasses.replace(design, drive_loop=loop, tx=dataclasses.replace(
            design.tx, width=point.width))
        coils = variant.coils()
        tx, drive = coils[0], coils[variant.roles.index("drive")]
        # k of the loop to the TX by the inductance engine directly (internal inductance
        # at the design frequency, as the link uses): the same number
        mat = inductance_matrix([tx, drive], frequency=design.frequency)
        assert point.loop_coupling == pytest.approx(
            mat[0, 1] / np.sqrt(mat[0, 0] * mat[1, 1]), rel=1e-9)
        assert np.isnan(point.efficiency_with_metal)  # no metal asked for
    assert study.points[1].loop_coupling > study.points[0].loop_coupling


def test_bad_requests_are_clear_errors(design):
    with pytest.raises(InputError, match=r"`metal` must name the design's objects \(motors, "
                                         r"pipe\); got \['chair'\]"):
        width_study(design, (0.04,), metal="chair")
    with pytest.raises(InputError, match=r"`unit` must be one of \['unit 1'"):
        width_study(design, (0.04,), unit="unit 9")
    with pytest.raises(InputError, match="needs a drive loop"):
        width_study(dataclasses.replace(design, drive_loop=None), (0.04,),
                    measure="joint_loop")
    with pytest.raises(InputError, match="has no room for its 2 turns"):
        loop_for_width(design, 0.0105)


def test_the_command_prints_the_measure_and_rows(capsys, root):
    path = root / "coil_designs" / "kanada2025_metal.toml"
    assert main(["metal", str(path), "--study", "width", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["measure"] == "pair_direct" and data["unit"] == "unit 1"
    assert [row["width"] for row in data["rows"]] == list(WIDTHS)
    assert set(data["rows"][0]) == {"width", "efficiency", "efficiency_with_metal"}
    best = max(data["rows"], key=lambda row: row["efficiency"])
    assert best["width"] == 0.04
    assert main(["metal", str(path), "--study", "width", "--measure", "pair_doubled"]) == 1
    assert "`measure` must be one of" in capsys.readouterr().err
