"""The serpenoid, its arc approximation and the paper's fitting study."""

import numpy as np
import pytest
from scipy import integrate

from wptskin.errors import InputError
from wptskin.posture import (
    arcs_from_displacements,
    cycle_rmse,
    fitting_rmse,
    fitting_study,
    gait_posture,
    motor_trajectories,
    segment_angles,
    segment_angles_paper,
    serpenoid_curvature,
    serpenoid_heading,
    serpenoid_points,
    winding_angle,
)

L_ALL, L_Q, ALPHA0 = 0.6, 0.15, 0.7   # the paper's study
#: The rest of the paper's fitting study (wptskin.studies.PAPER_FITTING but for the draws).
PAPER = dict(total_length=L_ALL, quarter_length=L_Q, alpha0=ALPHA0, segment_counts=(2, 3, 4, 5),
             min_length=0.02)


def random_lengths(rng, n, total=L_ALL):
    w = rng.uniform(0.05, 1.0, n)
    lengths = total * w / w.sum()
    lengths[-1] = total - lengths[:-1].sum()
    return lengths


def quad_angles(time, lengths, alpha0, quarter, omega):
    starts = np.concatenate([[0], np.cumsum(lengths)])
    return np.array([integrate.quad(lambda s: float(serpenoid_curvature(
        time, s, alpha0, quarter, omega)), a, b, epsabs=1e-14, epsrel=1e-13)[0]
        for a, b in zip(starts[:-1], starts[1:], strict=True)])


@pytest.mark.parametrize("seed", range(5))
def test_paper_theta_formula_is_the_integral_of_the_curvature(seed):
    # l = L_all / 4, random segment lengths and time: eq. (serpentine_locomotion) equals
    # the quadrature of eq. (kappa) (rtol 1e-10: quad's tolerance)
    rng = np.random.default_rng(seed)
    lengths = random_lengths(rng, rng.integers(2, 7))
    t, omega = rng.uniform(0, 10), rng.uniform(0.5, 3)
    paper = segment_angles_paper(t, lengths, ALPHA0, omega)
    np.testing.assert_allclose(paper, quad_angles(t, lengths, ALPHA0, L_ALL / 4, omega),
                               rtol=1e-10, atol=1e-13)


def test_general_integral_agrees_with_paper_only_at_quarter_length():
    rng = np.random.default_rng(7)
    lengths = random_lengths(rng, 4)
    times = np.linspace(0, 5, 9)
    general = segment_angles(times, lengths, ALPHA0, L_ALL / 4, 1.3)
    assert general.shape == (9, 4)
    np.testing.assert_allclose(general, segment_angles_paper(times, lengths, ALPHA0, 1.3),
                               rtol=1e-12, atol=1e-15)
    other = segment_angles(2.0, lengths, ALPHA0, 0.11, 1.3)
    np.testing.assert_allclose(other, quad_angles(2.0, lengths, ALPHA0, 0.11, 1.3),
                               rtol=1e-10, atol=1e-13)
    assert not np.allclose(other, segment_angles_paper(2.0, lengths, ALPHA0, 1.3))


def test_winding_angle_and_curvature():
    s = np.linspace(0, L_ALL, 50)
    assert float(winding_angle(0.0, 0.0, ALPHA0, L_Q, 1.0)) == ALPHA0
    h = 1e-6
    dalpha = (winding_angle(0.4, s + h, ALPHA0, L_Q, 2.0)
              - winding_angle(0.4, s - h, ALPHA0, L_Q, 2.0)) / (2 * h)
    np.testing.assert_allclose(dalpha, serpenoid_curvature(0.4, s, ALPHA0, L_Q, 2.0),
                               atol=1e-7)


@pytest.mark.parametrize("frame", ["head", "axis"])
def test_serpenoid_points_match_quadrature(frame):
    # the Bessel-series closed form against adaptive quadrature of the unit tangent
    # (atol 1e-13 m: quad's tolerance)
    t, omega = 0.37, 2.5
    s = np.array([0.0, 0.013, 0.15, 0.31, 0.6, 1.7])
    pts = serpenoid_points(t, s, ALPHA0, L_Q, omega, frame=frame)

    def tangent(u, k):
        phi = serpenoid_heading(t, u, ALPHA0, L_Q, omega, frame=frame)
        return float(np.cos(phi) if k == 0 else np.sin(phi))

    expected = np.array([[integrate.quad(tangent, 0, b, args=(k,), epsabs=1e-14,
                                         epsrel=1e-13, limit=200)[0] for k in (0, 1)]
                         for b in s])
    np.testing.assert_allclose(pts[:, :2], expected, atol=1e-13)
    np.testing.assert_array_equal(pts[:, 2], 0)


def test_serpenoid_large_amplitude_and_straight_limit():
    s = np.linspace(0, 0.5, 7)
    pts = serpenoid_points(0.0, s, 0.0, L_Q, 1.0)
    np.testing.assert_allclose(pts, np.column_stack([s, 0 * s, 0 * s]), atol=1e-17)
    big = serpenoid_points(1.0, [0.45], 2.5, L_Q, 1.0, frame="axis")[0]
    x = integrate.quad(lambda u: np.cos(2.5 * np.cos(1 - np.pi * u / (2 * L_Q))), 0, 0.45,
                       epsabs=1e-14, epsrel=1e-13)[0]
    assert big[0] == pytest.approx(x, rel=1e-11)


def test_chain_tangent_equals_serpenoid_tangent_at_the_joints():
    # theta_i is the serpenoid's turn over segment i: with head registration the headings
    # agree exactly at every joint
    rng = np.random.default_rng(3)
    lengths = random_lengths(rng, 5)
    chain = gait_posture(0.8, lengths, ALPHA0, L_Q, 1.5)
    np.testing.assert_allclose(chain.headings,
                               serpenoid_heading(0.8, chain.joints, ALPHA0, L_Q, 1.5),
                               atol=1e-14)


def test_motor_trajectories_drive_the_arc_model():
    lengths = np.array([0.25, 0.2, 0.15])
    times = np.linspace(0, 6, 25)
    d = motor_trajectories(times, lengths, ALPHA0, L_Q, 1.1, width=0.05)
    assert d.shape == (25, 6)
    np.testing.assert_allclose(d[:, -2], d[:, -1], atol=1e-15)
    got_l, got_a = arcs_from_displacements(d, 0.05, L_ALL)
    np.testing.assert_allclose(got_l, np.broadcast_to(lengths, (25, 3)), rtol=1e-12)
    np.testing.assert_allclose(got_a, segment_angles(times, lengths, ALPHA0, L_Q, 1.1),
                               rtol=1e-10, atol=1e-13)
    # the rear motors sum over the segments in front: periodic with the gait
    d_next = motor_trajectories(times + 2 * np.pi / 1.1, lengths, ALPHA0, L_Q, 1.1, 0.05)
    np.testing.assert_allclose(d_next, d, atol=1e-14)


def test_rmse_of_a_straight_body_on_a_small_serpenoid_by_hand():
    # N = 1 with l = L_all/4: theta_1 = 2 alpha0 sin(pi) sin(.) = 0, a straight chain along
    # +x. At omega t = pi/2 the head-registered serpenoid heading is
    # alpha0 sin(pi s / 2l); for small alpha0, y(s) = alpha0 (2l/pi) (1 - cos(pi s / 2l))
    # and x(s) = s + O(alpha0^2). At s_k = 4 l k / M, k = 0..M, the mean of
    # (1 - cos(2 pi k / M))^2 is 1.5 M / (M + 1), so
    # RMSE = alpha0 (2 l / pi) sqrt(1.5 M / (M + 1)), to a relative O(alpha0^2).
    alpha0, m = 1e-4, 300
    expected = alpha0 * (2 * L_Q / np.pi) * np.sqrt(1.5 * m / (m + 1))
    got = fitting_rmse([L_ALL], alpha0, L_Q, np.pi / 2, n_points=m + 1)
    assert got == pytest.approx(expected, rel=1e-6, abs=0)   # rel O(alpha0^2) = 1e-8


def test_rmse_of_the_tail_alone_by_hand():
    # With two points (head and tail) only the tail counts. Over one whole period the
    # serpenoid advances J0(alpha0) L_all along its axis (the Bessel series' n != 0 terms
    # vanish at s = 4 l), and at omega t = pi/2 the head tangent is along the axis; the
    # single arc (N = 1) is straight, ending at (L_all, 0). So
    # RMSE = sqrt((0 + (L_all - J0(alpha0) L_all)^2) / 2), J0(0.7) = 0.8812008886...
    expected = L_ALL * (1 - 0.88120088860740532) / np.sqrt(2)
    got = fitting_rmse([L_ALL], ALPHA0, L_Q, np.pi / 2, n_points=2)
    assert got == pytest.approx(expected, rel=1e-12, abs=0)


def test_rmse_zero_for_a_straight_serpenoid_and_optimal_not_worse():
    assert fitting_rmse([0.2, 0.4], 0.0, L_Q, 0.3) == pytest.approx(0.0, abs=1e-16)
    lengths = np.array([[0.1, 0.2, 0.3], [0.2, 0.2, 0.2]])
    phases = np.linspace(0, 2 * np.pi, 5)
    head = fitting_rmse(lengths, ALPHA0, L_Q, phases)
    best = fitting_rmse(lengths, ALPHA0, L_Q, phases, align="optimal")
    assert head.shape == best.shape == (2, 5)
    assert np.all(best <= head + 1e-15)
    # the cycle average is the mean over phases 2 pi k / P
    np.testing.assert_allclose(cycle_rmse(lengths, ALPHA0, L_Q, n_phases=4),
                               head[:, :4].mean(axis=1), rtol=1e-14)


def test_equal_segment_rmse_reproduces_the_documented_table():
    # regression against the table in fitting_study's docstring (values printed to
    # 0.01 cm, hence rtol 5e-3: half a unit of the last digit of 1.19 cm)
    got = [cycle_rmse(np.full(n, L_ALL / n), ALPHA0, L_Q) for n in (2, 3, 4, 5)]
    np.testing.assert_allclose(100 * np.array(got), [5.72, 2.99, 1.79, 1.19], rtol=5e-3)


@pytest.fixture(scope="module")
def study():
    return fitting_study(**PAPER, n_draws=40, n_phases=8, n_points=151, seed=3)


def test_fitting_study_qualitative_results(study):
    table = study.table()
    np.testing.assert_array_equal(table["N"], [2, 3, 4, 5])
    # RMSE falls with N, with equal and with random segments
    assert np.all(np.diff(table["equal_mean"]) < 0)
    assert np.all(np.diff(table["random_mean"]) < 0)
    # N = 2 is much worse than N >= 3
    assert table["equal_mean"][0] > 1.8 * table["equal_mean"][1]
    assert table["random_mean"][0] > 1.3 * table["random_mean"][1]
    # equal spacing beats the average random spacing; min <= mean <= max
    assert np.all(table["equal_mean"] < table["random_mean"])
    assert np.all(table["random_min"] <= table["random_mean"])
    assert np.all(table["random_mean"] <= table["random_max"])
    assert "equal, mean" in study.format_table()


def test_fitting_study_draws(study):
    for n, lengths in zip(study.segment_counts, study.random_lengths, strict=True):
        assert lengths.shape == (40, n)
        np.testing.assert_allclose(lengths.sum(axis=1), L_ALL, rtol=1e-14)
        assert lengths.min() >= 0.02 - 1e-15
        assert lengths.max() <= 0.58 + 1e-15
    again = fitting_study(**PAPER, n_draws=40, n_phases=8, n_points=151, seed=3)
    np.testing.assert_array_equal(again.random_rmse, study.random_rmse)
    assert study.random_rmse.shape == (4, 40, 8)


@pytest.mark.parametrize(("call", "match"), [
    (lambda: fitting_rmse([0.3, 0.3], ALPHA0, L_Q, align="best"), r"`align` must be one of"),
    (lambda: serpenoid_points(0, [0.1], ALPHA0, L_Q, 1, frame="x"), r"`frame` must be one"),
    (lambda: fitting_rmse([0.3, -0.3], ALPHA0, L_Q), r"`lengths` must be positive segment"),
    (lambda: fitting_rmse([[0.3, 0.3], [0.2, 0.3]], ALPHA0, L_Q), r"same total length"),
    (lambda: segment_angles(0, [0.3], ALPHA0, 0.0, 1), r"`quarter_length` must be a pos"),
    (lambda: segment_angles(0, [0.3], np.nan, L_Q, 1), r"`alpha0` must be a finite number"),
    (lambda: serpenoid_points(0, [-0.1], ALPHA0, L_Q, 1), r"`s` must be non-negative"),
    (lambda: fitting_study(**{**PAPER, "min_length": 0.2}, n_draws=4),
     r"`min_length` must be below total_length / N"),
    (lambda: fitting_study(**{**PAPER, "segment_counts": ()}, n_draws=4),
     r"`segment_counts` must hold at least one"),
    (lambda: motor_trajectories([[0.0]], [0.3], ALPHA0, L_Q, 1, 0.05), r"`times` must have"),
])
def test_bad_input(call, match):
    with pytest.raises(InputError, match=match):
        call()
