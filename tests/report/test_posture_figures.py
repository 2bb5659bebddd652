import matplotlib
import numpy as np
import pytest

from wptskin.posture import fitting_rmse, fitting_study, obstacle_sequence
from wptskin.report.figure_files import save_figure
from wptskin.report.posture_figures import fitting_figure, obstacle_figure
from wptskin.studies import PAPER_FITTING

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def study():
    return fitting_study(**{**PAPER_FITTING, "n_draws": 10}, n_phases=6, n_points=121, seed=1)


def test_fitting_figure_draws_rmse_and_chains(study, tmp_path):
    fig = fitting_figure(study, phase=0.5)
    axes = fig.axes
    assert len(axes) == 5          # (a) RMSE, then one panel per N = 2..5
    rmse_ax = axes[0]
    assert rmse_ax.get_title(loc="left").startswith("(a)")
    assert rmse_ax.get_ylabel() == "RMSE [cm]"
    table = study.table()
    mean_line = rmse_ax.lines[0]
    np.testing.assert_array_equal(mean_line.get_xdata(), [2, 3, 4, 5])
    np.testing.assert_allclose(mean_line.get_ydata(), 100 * table["equal_mean"])
    at_phase = [fitting_rmse(np.full(n, 0.6 / n), 0.7, 0.15, 0.5, 121) for n in (2, 3, 4, 5)]
    np.testing.assert_allclose(rmse_ax.lines[1].get_ydata(), 100 * np.array(at_phase))
    labels = [t.get_text() for t in rmse_ax.get_legend().get_texts()]
    assert any("random segments (10 draws)" in t for t in labels)
    for n, ax in zip((2, 3, 4, 5), axes[1:], strict=True):
        assert f"N = {n}:" in ax.get_title(loc="left")
        serp, chain, joints = ax.lines[:3]
        assert chain.get_label() == f"{n} arcs"
        assert len(joints.get_xdata()) == n + 1          # head, units, tail
        # both start at the head, in cm
        assert serp.get_xdata()[0] == chain.get_xdata()[0] == 0
        assert np.ptp(serp.get_xdata()) > 30
    out = save_figure(fig, tmp_path / "fit.png")
    assert out.stat().st_size > 10_000


def test_obstacle_figure_marks_held_section_and_resets(tmp_path):
    seq = obstacle_sequence([0.08, 0.12, 0.1, 0.3], [0.3, 1.4, -1.1, 0.2], (1, 3),
                            speed=0.01, duration=60.0, dt=1.0, width=0.05,
                            total_length=0.6)
    fig = obstacle_figure(seq, snapshots=4)
    shapes, times = fig.axes
    assert shapes.get_title(loc="left").startswith("(a) 4 postures")
    held = [line for line in shapes.lines if line.get_color() == "#2e8b57"]
    assert len(held) == 4
    unit_lines = [line for line in times.lines if line.get_label().startswith("unit")]
    assert len(unit_lines) == 4
    np.testing.assert_allclose(unit_lines[0].get_ydata(), 100 * seq.joints[:, 1])
    resets = [line for line in times.lines if line.get_linestyle() == ":"]
    np.testing.assert_allclose([line.get_xdata()[0] for line in resets], [28.0, 56.0])
    assert save_figure(fig, tmp_path / "obstacle.png").exists()


def test_posture_bending_and_gait_figures(kanada):
    from wptskin.link.bending import bending_study, gait_series, shape_chain
    from wptskin.report.posture_figures import bending_figure, gait_figure, posture_figure

    chain = shape_chain(kanada, "C", 0.06)
    fig = posture_figure(kanada, chain, kanada.coils(chain))
    ax = fig.axes[0]
    labels = [line.get_label() for line in ax.lines]
    assert {"body centreline", "TX", "RX", "drive loop"} <= set(labels)
    assert {t.get_text() for t in ax.texts} == {"unit 1", "unit 2", "fixed unit"}
    assert ax.get_aspect() == 1.0
    rows = bending_study(kanada, radii=(0.06,))
    eff, ind = bending_figure(rows, kanada).axes
    assert [line.get_label() for line in eff.lines][:2] == [
        "C: matched maximum (joint_loop)", "C: capacitors and loads of the straight body"]
    assert len(ind.lines[1].get_xdata()) == 1
    phases, results = gait_series(kanada, steps=3)
    k_ax, e_ax = gait_figure(phases, results, kanada).axes
    assert len(k_ax.lines) == 3 and len(k_ax.lines[0].get_xdata()) == 3
    assert "all RX, matched (joint_loop)" in [line.get_label() for line in e_ax.lines]
    assert "unit 1 alone (pair_loop)" in [line.get_label() for line in e_ax.lines]


def test_posture_figures_draw_into_the_axes_or_figure_given(study, kanada,
                                                            assert_same_drawing):
    from matplotlib.figure import Figure

    from wptskin.link.bending import bending_study, gait_series, shape_chain
    from wptskin.report.posture_figures import bending_figure, gait_figure, posture_figure

    chain = shape_chain(kanada, "C", 0.06)
    coils = kanada.coils(chain)
    mine = Figure()
    left, right = mine.subplots(1, 2)
    assert posture_figure(kanada, chain, coils, "t", ax=right) is mine
    assert not left.has_data()
    assert_same_drawing(posture_figure(kanada, chain, coils, "t").axes[0], right)
    seq = obstacle_sequence([0.08, 0.12, 0.1, 0.3], [0.3, 1.4, -1.1, 0.2], (1, 3),
                            speed=0.01, duration=20.0, dt=2.0, width=0.05,
                            total_length=0.6)
    rows = bending_study(kanada, radii=(0.06,))
    phases, results = gait_series(kanada, steps=3)
    for draw, args in ((fitting_figure, (study, 0.5)), (obstacle_figure, (seq, 3)),
                       (bending_figure, (rows, kanada)),
                       (gait_figure, (phases, results, kanada))):
        outer = Figure(layout="constrained")
        first, second = outer.subfigures(1, 2)
        assert draw(*args, fig=second) is second
        assert not first.axes
        assert_same_drawing(draw(*args), second)
