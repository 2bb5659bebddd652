import math

import matplotlib
import numpy as np
import pytest

from wptskin.errors import InputError
from wptskin.report.measurement_figures import (
    experiment_figure,
    overlay_figure,
    spectra_figure,
)

matplotlib.use("Agg")

F = np.linspace(6e6, 7.5e6, 41)


def pair(scale=1.0):
    w = 2 * np.pi * F
    z = np.zeros((F.size, 2, 2), complex)
    z[:, 0, 0] = 1.3 + 1j * (w * 2.8e-6 - 1 / (w * 197e-12))
    z[:, 1, 1] = 0.45 + 1j * (w * 1.6e-6 - 1 / (w * 344e-12))
    z[:, 0, 1] = z[:, 1, 0] = 1j * w * 0.15e-6 * scale
    return z


def test_overlay_two_port_draws_every_element_and_the_efficiency():
    measured = pair()
    measured[3, 0, 0] = -1 + 0j  # a non-passive point: masked, drawn as a cross
    fig = overlay_figure(F, measured, {"model": pair(1.1), "calibrated": pair()}, "t")
    axes = fig.axes
    assert [a.get_title(loc="left") for a in axes] == [
        "(a) Z11", "(b) Z22", "(c) Z21", "(d) maximum efficiency"]
    for ax in axes[:3]:  # R and X measured, R and X for each model
        labels = [line.get_label() for line in ax.get_lines() if not line.get_label(
        ).startswith("_")]
        assert labels == ["R measured", "X measured", "R model", "X model",
                          "R calibrated", "X calibrated"]
    eta = {line.get_label(): line for line in axes[3].get_lines()}
    assert set(eta) >= {"measured", "masked (unphysical)", "model", "calibrated"}
    measured_eta = eta["measured"].get_ydata()
    assert math.isnan(measured_eta[3]) and np.all(measured_eta[4:] > 0)
    assert np.all(eta["calibrated"].get_ydata() <= 100)
    assert fig.get_suptitle() == "t"


def test_overlay_one_port():
    z = pair()[:, :1, :1]
    fig = overlay_figure(F, z, {"model": z * 1.01})
    assert [a.get_title(loc="left") for a in fig.axes] == ["(a) Z11", "(b) Q = X / R"]


def row(**kw):
    base = {"file": "x.s2p", "synthetic": False, "tx_rx_distance": 0.01, "posture": "straight",
            "bend_radius": math.nan, "object": "none", "joint_units": False,
            "efficiency": 0.7, "efficiency_error": 0.002}
    return {**base, **kw}


def test_experiment_figures():
    rows = [row(tx_rx_distance=d, efficiency=0.8 - 5 * d, joint_units=u)
            for d in (0.005, 0.01, 0.02) for u in (False, True)]
    fig = experiment_figure("distance", rows)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "TX-RX distance [cm]"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "without joint units", "with joint units"]
    means = [line for line in ax.get_lines() if line.get_linestyle() == "-"]
    assert np.allclose(means[0].get_xdata(), [0.5, 1, 2])
    assert np.allclose(means[0].get_ydata(), [77.5, 75, 70])

    rows = [row(), *(row(posture=s, bend_radius=r, efficiency=0.6 + r, synthetic=True)
                     for s in "CS" for r in (0.03, 0.06))]
    ax = experiment_figure("bending", rows).axes[0]
    assert ax.get_lines()[0].get_ydata()[0] == pytest.approx(70)  # straight reference
    assert "SYNTHETIC" in ax.get_title(loc="right")

    rows = [row(), row(object="wood", efficiency=0.69), row(object="metal pipe",
                                                              efficiency=0.566)]
    ax = experiment_figure("objects", rows).axes[0]
    points = [line for line in ax.get_lines() if line.get_marker() == "o"]
    assert list(points[0].get_xdata()) == ["none", "wood", "metal pipe"]
    assert list(points[0].get_ydata()) == pytest.approx([70, 69, 56.6])
    assert [t.get_text() for t in ax.texts] == ["70.0 %", "69.0 %\n-1.0 pts",
                                                 "56.6 %\n-13.4 pts"]
    low, high = ax.get_ylim()  # zoomed to the data, not 0-100 %
    assert 50 < low < 56.6 and 70 < high < 75
    with pytest.raises(InputError, match="`group` must be one of"):
        experiment_figure("speed", rows)


def test_spectra_figure_skips_one_ports():
    from types import SimpleNamespace

    from wptskin.measure.extract import one_port, two_port

    files = [SimpleNamespace(path="a.s2p", result=two_port(F, pair())),
             SimpleNamespace(path="b.s1p", result=one_port(F, pair()[:, :1, :1]))]
    fig = spectra_figure(files)
    eta, k = fig.axes
    assert len(eta.get_lines()) == 1 and eta.get_lines()[0].get_label() == "a"
    assert np.all(k.get_lines()[0].get_ydata() > 0)


def test_measurement_figures_draw_into_the_axes_or_figure_given(assert_same_drawing):
    from types import SimpleNamespace

    from matplotlib.figure import Figure

    from wptskin.measure.extract import two_port

    measured = pair()
    measured[3, 0, 0] = -1 + 0j
    for z in (measured, measured[:, :1, :1]):  # two ports, one port
        models = {"model": 1.1 * z, "calibrated": z}
        outer = Figure(layout="constrained")
        first, second = outer.subfigures(1, 2)
        assert overlay_figure(F, z, models, "t", 6.78e6, fig=first) is first
        assert not second.axes
        assert_same_drawing(overlay_figure(F, z, models, "t", 6.78e6), first)
    rows = [row(tx_rx_distance=d, efficiency=0.8 - 5 * d, joint_units=u)
            for d in (0.005, 0.01, 0.02) for u in (False, True)]
    rows += [row(object=name, efficiency=e) for name, e in (("pipe", 0.6), ("motor", 0.5))]
    for group in ("distance", "objects"):
        mine = Figure()
        left, right = mine.subplots(1, 2)
        assert experiment_figure(group, rows, ax=left) is mine
        assert not right.has_data()
        assert_same_drawing(experiment_figure(group, rows).axes[0], left)
    files = [SimpleNamespace(path=f"{n}.s2p", result=two_port(F, pair(s)))
             for n, s in (("a", 1.0), ("b", 1.2))]
    outer = Figure(layout="constrained")
    mine = outer.subfigures(1, 2)[1]
    assert spectra_figure(files, fig=mine) is mine
    assert_same_drawing(spectra_figure(files), mine)
