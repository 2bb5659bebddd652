"""The exact 2-D multipole solution of parallel round wires against closed forms and PEEC."""

import numpy as np
import pytest
from scipy.special import jv, spence

from tests.em.test_proximity import (
    RADIUS,
    SIGMA,
    Cells,
    folded_logs,
    frequency_for,
    log_distance,
    ring_edges,
    self_logs,
    upper_half_disk,
    wire_losses,
)
from wptskin.constants import MU0
from wptskin.em.multipole import (
    MAX_ORDER,
    _bessel_ratios,
    loss_forms,
    parallel_wire_losses,
    parallel_wire_resistance,
    reflection_coefficients,
)
from wptskin.em.proximity import proximity_loss_factor, resistance_with_proximity_per_length
from wptskin.em.skin import internal_impedance_per_length
from wptskin.errors import InputError, WptskinWarning

GALINSTAN, COPPER = 3.46e6, 5.8e7  # [S/m], as wptskin.geometry.materials


def skin(x, radius=RADIUS, conductivity=SIGMA, mu_r=1.0):
    """Re Z'_i of an isolated wire at a / delta = x [ohm/m]."""
    return internal_impedance_per_length(radius, conductivity, mu_r,
                                         frequency_for(x, mu_r, radius, conductivity)).real


def pair(spacing):
    """Centres of two wires of radius RADIUS, ``spacing`` radii apart [m]."""
    return [[0.0, 0.0], [spacing * RADIUS, 0.0]]


# --- The kernels ------------------------------------------------------------------------

def test_bessel_ratio_branches_against_scipy():
    # r_m = J_m / J_{m-1} by backward recurrence (|x| <= count/2) and from jve (above),
    # against plain scipy jv where that does not underflow. rtol 1e-13: the recurrence
    # and AMOS rounding over up to 40 orders.
    x = np.array([1e-3, 0.3, 2.0, 7.0, 12.0, 30.0]) * (1 - 1j)
    count = 20  # recurrence for |x| <= 10, jve above
    expected = jv(np.arange(1, count + 1), x[:, None]) / jv(np.arange(count), x[:, None])
    np.testing.assert_allclose(_bessel_ratios(x, count), expected, rtol=1e-13)
    assert np.all(_bessel_ratios(np.zeros(3), 5) == 0)  # exact at DC


def test_reflection_coefficient_limits():
    # DC: a magnetic cylinder in a field, (mu_r - 1)/(mu_r + 1) (rtol 1e-15: n (mu_r - 1)
    # over n (mu_r + 1) rounds differently for each n); mu_r = 1:
    # Gamma_n = J_{n+1}/J_{n-1} (rtol 1e-13, rounding); far beyond |ka| the series
    # Gamma_n -> (ka)^2 / (4 n (n + 1)), relative remainder O(|ka|^2 / n^2) (rtol 1e-3 at
    # n >= 100 for |ka| = 1.4); towards a perfect conductor Gamma_n -> -1, measured
    # |Gamma_n + 1| = 1.414 n / (a/delta) at a/delta = 1e6 (bound 1.5 n / (a/delta)).
    for mu in (1.0, 4.0, 300.0):
        np.testing.assert_allclose(reflection_coefficients(0j, mu, 5), (mu - 1) / (mu + 1),
                                   rtol=1e-15)
    ka = (1 - 1j) * np.array([0.5, 3.0, 20.0])
    n = np.arange(1, 11)
    np.testing.assert_allclose(reflection_coefficients(ka, 1.0, 10),
                               jv(n + 1, ka[:, None]) / jv(n - 1, ka[:, None]), rtol=1e-13)
    big_n = np.arange(1, 201)
    gamma = reflection_coefficients(1 - 1j, 1.0, 200)
    np.testing.assert_allclose(gamma[99:], (1 - 1j) ** 2 / (4 * big_n[99:] * (big_n[99:] + 1)),
                               rtol=1e-3)
    assert np.all(np.abs(reflection_coefficients(1e6 * (1 - 1j), 1.0, 10) + 1)
                  <= 1.5 * n / 1e6)


# --- One wire: the skin effect and the uniform field ------------------------------------

@pytest.mark.parametrize("mu_r", [1.0, 50.0])
def test_isolated_wire_is_the_bessel_skin_effect(mu_r):
    # No neighbour, no field: only the n = 0 harmonic, i.e. exactly Re(Z'_i) of
    # wptskin.em.skin. rtol 1e-12 (the same function; a failure means the harmonics
    # n >= 1 leak into an isolated wire).
    x = np.array([0.0, 0.05, 1.0, 9.85, 300.0])
    f = frequency_for(x, mu_r)
    r = parallel_wire_resistance([[0.3, -1.0]], RADIUS, SIGMA, f, [2.0 - 1j], mu_r)
    np.testing.assert_allclose(r[:, 0], skin(x, mu_r=mu_r), rtol=1e-12)


@pytest.mark.parametrize("mu_r", [1.0, 3.0, 100.0])
def test_lammeraner_stafl_cylinder_in_a_uniform_field(mu_r):
    # A wire in a uniform transverse field H0 dissipates G |H0|^2 on top of its skin
    # loss, G the closed form of the cylinder in a transverse field (Lammeraner & Stafl;
    # wptskin.em.proximity, itself checked by quadrature), here from Gamma_1 =
    # J_2/J_0-type Bessel ratios instead of F = ka J0 / (2 J1). rtol 1e-12: rounding of
    # two different Bessel evaluations (backward recurrence or jve against skin.py's).
    x = np.array([0.02, 0.7, 2.0, 9.6, 50.0])
    f = frequency_for(x, mu_r)
    h0 = np.array([30.0 - 10j, 45.0 + 5j])  # [A/m]
    for current in (0.0, 1.5j):
        loss = parallel_wire_losses([[0.0, 0.0]], RADIUS, SIGMA, f, [current], mu_r, h0)
        expected = (skin(x, mu_r=mu_r) * abs(current) ** 2 / 2
                    + proximity_loss_factor(RADIUS, SIGMA, mu_r, f) * np.sum(abs(h0) ** 2))
        np.testing.assert_allclose(loss[:, 0], expected, rtol=1e-12)


# --- Two wires: the classical limits -----------------------------------------------------

@pytest.mark.parametrize("half_spacing", [1.05, 1.2, 1.5, 3.0])
def test_two_wire_line_strong_skin_effect_bipolar_limit(half_spacing):
    # Go-and-return pair, centre distance D: for a/delta -> inf the surface current of a
    # perfectly conducting pair (bipolar coordinates) gives R / R_isolated ->
    # h / sqrt(h^2 - 1), h = D / (2a). At finite a/delta the ratio differs by a first-order
    # term c(h) delta / a; measured c = -1 / (2 (h^2 - 1)) to 4 digits (-4.88, -1.136,
    # -0.400, -0.0625 for these h). So (ratio / limit - 1) a / delta must be c to 3e-3 at
    # a/delta = 1e4 (the next order, ~c^2 delta/a, is 2e-3 of it at h = 1.05), and the
    # Richardson extrapolation of 1e3 and 1e4 must give the limit to 5e-6 (delta^2 terms).
    h = half_spacing
    limit = h / np.sqrt(h**2 - 1)
    ratio = {}
    for x in (1e3, 1e4):
        r = parallel_wire_resistance(pair(2 * h), RADIUS, SIGMA, frequency_for(x), [1, -1])
        assert r[0] == pytest.approx(r[1], rel=1e-12)  # symmetric pair
        ratio[x] = r[0] / skin(x)
    c = -1 / (2 * (h**2 - 1))
    assert (ratio[1e4] / limit - 1) * 1e4 == pytest.approx(c, rel=3e-3)
    assert (10 * ratio[1e4] - ratio[1e3]) / 9 == pytest.approx(limit, rel=5e-6)


@pytest.mark.parametrize("x", [0.5, 2.0, 10.0, 100.0])
def test_far_apart_uniform_field_limit(x):
    # Wires far apart: each sits in the other's field I / (2 pi s), uniform over it, where
    # Ferreira's model R' = R'_skin + 2 G / (2 pi s)^2 is exact; the exact proximity part
    # differs from it by C(x) (a/s)^2 (non-uniformity, the neighbour's eddy currents),
    # C = +0.157, -0.569, -0.903, -0.990 at these x (+1/6 at DC, see the low-frequency
    # test). The ratio -> 1 as s grows; C (a/s)^2 measured at s = 100a and 300a must agree
    # to 2e-3 (the (a/s)^4 term) and stay within |C| <= 1.
    f = frequency_for(x)
    coefficient = []
    for s in (100.0, 300.0):
        r = parallel_wire_resistance(pair(s), RADIUS, SIGMA, f)[0]
        ferreira = resistance_with_proximity_per_length(RADIUS, SIGMA, 1.0, f,
                                                        1 / (2 * np.pi * s * RADIUS))
        assert r / skin(x) - 1 < 2.1 / s**2  # the ratio tends to 1 (2 G / R'_dc < 2)
        coefficient.append(((r - skin(x)) / (ferreira - skin(x)) - 1) * s**2)
    assert coefficient[0] == pytest.approx(coefficient[1], rel=2e-3, abs=1e-4)
    assert abs(coefficient[1]) <= 1.0


@pytest.mark.parametrize("spacing", [2.1, 3.0, 6.0])
def test_low_frequency_limit(spacing):
    # a << delta: the currents are uniform (R = R_dc exactly at DC), and the eddy current
    # of the neighbour's field, -j omega sigma (A - mean) with A the field of a line
    # current at distance s, dissipates P' = (pi a^2 omega^2 sigma / 4) (mu0 I / 2 pi)^2
    # S(q), S = sum q^n / (n^2 (n + 1)) (= Li2(q) + (1 - 1/q) ln(1 - q) - 1), q = (a/s)^2
    # (the n = 1 term is the uniform-field value). The neighbour's eddy field is in
    # quadrature, so the relative remainder is O(x^4): measured -0.13 x^4 to -0.16 x^4;
    # bound 0.2 x^4 plus rounding (1e-13).
    centres = np.array(pair(spacing))
    r_dc = 1 / (SIGMA * np.pi * RADIUS**2)
    np.testing.assert_array_equal(parallel_wire_resistance(centres, RADIUS, SIGMA, 0.0),
                                  [r_dc, r_dc])
    x = np.array([1e-4, 1e-3, 1e-2, 0.1])
    f = frequency_for(x)
    q = spacing**-2
    n = np.arange(1, 400)  # q <= 0.23: the terms fall below 1e-250
    series = np.sum(q**n / (n**2 * (n + 1)))
    assert series == pytest.approx(spence(1 - q) + (1 - 1 / q) * np.log1p(-q) - 1,
                                   rel=1e-10)  # the closed form, which cancels to ~1e-12
    expected = (np.pi * RADIUS**2 * (2 * np.pi * f) ** 2 * SIGMA / 4
                * (MU0 / (2 * np.pi)) ** 2 * series)
    z = centres[:, 0] + 1j * centres[:, 1]
    forms, _ = loss_forms(z, np.full(2, RADIUS), np.full(2, SIGMA), np.ones(2), f,
                          np.ones((2, 1), complex), np.zeros((1, 2), complex))
    assert np.all(np.abs(forms[:, 0, 0, 0].real / expected - 1) <= 0.2 * x**4 + 1e-13)


# --- The issue's numbers: the shipped TX and RX turns -------------------------------------

def sub_filament_ratio(x, spacing):
    """R / R_isolated of each of two wires with the same current, by sub-filaments.

    The FastHenry-style solver of test_proximity.py on 8 and 16 rings graded towards the
    surface (outer width 0.35 a / n); the ratio of pair to isolated wire on the same mesh
    cancels most of the mesh error, and Richardson's extrapolation (error ~ 1/n^2) the
    rest: within 7e-6 of the multipole solution at a/delta ~ 10 (measured).
    """
    values = []
    for n in (8, 16):
        half = upper_half_disk(RADIUS, ring_edges(RADIUS, n, 0.35 * RADIUS / n))
        wire, f = np.zeros(len(half.x), int), frequency_for(x)
        values.append(wire_losses(half, folded_logs(half, spacing * RADIUS, 1.0), wire,
                                  [1.0], f)[0]
                      / wire_losses(half, folded_logs(half), wire, [1.0], f)[0])
    return (4 * values[1] - values[0]) / 3


@pytest.mark.parametrize(("radius", "conductivity", "pitch", "exact", "ferreira"), [
    (1e-3, GALINSTAN, 3e-3, 1.1759, 1.1997),      # TX: 1 mm galinstan turns 3 mm apart
    (0.25e-3, COPPER, 0.6e-3, 1.2498, 1.3129),    # RX: 0.25 mm copper turns 0.6 mm apart
])
def test_issue_16_equal_currents_at_the_shipped_designs(radius, conductivity, pitch, exact,
                                                        ferreira):
    # Issue 16 quotes R / R_skin = 1.192 (s = 3a) and 1.268 (s = 2.4a) exact against
    # Ferreira's 1.222 and 1.347. Those are the strong-skin-effect limits (a/delta ->
    # inf): Ferreira's is then 1 + 2 (a/s)^2 exactly. At the designs' 6.78 MHz
    # (a/delta = 9.62 and 9.85) both ratios are lower: 1.1759 and 1.2498 exact (the
    # sub-filament solver agrees to 3e-5, its Richardson residual being 7e-6 measured),
    # 1.1997 and 1.3129 Ferreira. The four-digit values are rounded (abs 5e-5).
    f = 6.78e6
    isolated = internal_impedance_per_length(radius, conductivity, 1.0, f).real
    centres = [[0.0, 0.0], [pitch, 0.0]]
    ratio = parallel_wire_resistance(centres, radius, conductivity, f) / isolated
    assert ratio[0] == pytest.approx(ratio[1], rel=1e-12)
    assert ratio[0] == pytest.approx(exact, abs=5e-5)
    model = resistance_with_proximity_per_length(radius, conductivity, 1.0, f,
                                                 1 / (2 * np.pi * pitch)) / isolated
    assert model == pytest.approx(ferreira, abs=5e-5)
    x = radius * np.sqrt(np.pi * f * MU0 * conductivity)
    assert sub_filament_ratio(x, pitch / radius) == pytest.approx(ratio[0], rel=3e-5)
    # the strong-skin-effect limit, where the issue's numbers hold (3 digits: abs 5e-4,
    # the delta/a term being 1e-5 at a/delta = 1e4)
    xs = 1e4
    limit = parallel_wire_resistance(pair(pitch / radius), RADIUS, SIGMA,
                                     frequency_for(xs))[0] / skin(xs)
    assert limit == pytest.approx({3e-3: 1.192, 0.6e-3: 1.268}[pitch], abs=5e-4)
    g = proximity_loss_factor(RADIUS, SIGMA, 1.0, frequency_for(xs))
    strong = 1 + 2 * g / (2 * np.pi * pitch / radius * RADIUS) ** 2 / skin(xs)
    assert strong == pytest.approx({3e-3: 1.222, 0.6e-3: 1.347}[pitch], abs=5e-4)
    assert strong == pytest.approx(1 + 2 * (radius / pitch) ** 2, rel=2e-4)  # delta/2a


# --- Against the independent sub-filament (PEEC) solver ---------------------------------

@pytest.mark.parametrize("sign", [1.0, -1.0])
@pytest.mark.parametrize("spacing", [2.4, 3.0])
def test_kamon_sub_filaments_two_wires(sign, spacing):
    # Two wires, equal or opposite currents, a/delta = 1, 2, 5: the sub-filament loss on 8
    # and 16 equal rings extrapolated (error ~ 1/n^2, Richardson) against the multipole
    # solution: measured within 3.1e-5 of the total loss (the isolated wire's own
    # Richardson residual is 6e-6); rtol 5e-5.
    for x in (1.0, 2.0, 5.0):
        f = frequency_for(x)
        values = []
        for n in (8, 16):
            half = upper_half_disk(RADIUS, ring_edges(RADIUS, n))
            values.append(wire_losses(half, folded_logs(half, spacing * RADIUS, sign),
                                      np.zeros(len(half.x), int), [1.0], f)[0])
        peec = (4 * values[1] - values[0]) / 3
        exact = parallel_wire_losses([[0.0, 0.0], [-spacing * RADIUS, 0.0]], RADIUS, SIGMA, f,
                                     [1.0, sign])
        assert peec == pytest.approx(exact[0], rel=5e-5)


def row_sub_filament_losses(count, spacing, currents, rings, x):
    """Sub-filament losses of ``count`` wires in a row on the x axis [W/m].

    The upper halves of all wires are solved, each cell standing also for its mirror
    image in the axis (the current density is even in y for any currents of the wires).
    """
    half = upper_half_disk(RADIUS, ring_edges(RADIUS, rings))
    cells = Cells(*(np.concatenate(parts) for parts in zip(
        *[half._replace(x=half.x + k * spacing * RADIUS) for k in range(count)],
        strict=True)))
    mirror = cells.weight == 2
    logs = self_logs(cells) + np.where(mirror, log_distance(cells, cells.x, -cells.y), 0.0)
    wire = np.repeat(np.arange(count), len(half.x))
    return wire_losses(cells, logs, wire, currents, frequency_for(x))


@pytest.mark.parametrize(("currents", "x"), [
    ([1, 1, 1, 1], 5.0),            # a flat spiral's turns side by side
    ([1, -1, 1, -1], 2.0),
    ([1, 1j, -1, 0], 5.0),          # any phases, and a passive wire
])
def test_kamon_sub_filaments_four_wires_in_a_row(currents, x):
    # Four wires 2.4 radii apart (the RX's turns): the sub-filament solution, 8 and 16
    # equal rings extrapolated, against the multipole solution; measured within 1.4e-4 in
    # the proximity part and the total of each wire; rtol 3e-4.
    centres = [[k * 2.4 * RADIUS, 0.0] for k in range(4)]
    f = frequency_for(x)
    coarse, fine = (row_sub_filament_losses(4, 2.4, currents, n, x) for n in (8, 16))
    peec = (4 * fine - coarse) / 3
    exact = parallel_wire_losses(centres, RADIUS, SIGMA, f, currents)
    own = skin(x) * np.abs(currents) ** 2 / 2
    np.testing.assert_allclose(peec, exact, rtol=3e-4)
    np.testing.assert_allclose(peec - own, exact - own, rtol=3e-4)


def test_flat_row_exceeds_ferreira():
    # What the RX spiral's cross-section does: in a row of four equal currents the outer
    # wires see a strongly non-uniform field and the inner ones the field gradient that
    # cancels at their centre, so the exact loss is above Ferreira's for every wire (at
    # a/delta = 5, 2.035 and 1.176 against 1.946 and 1.070; the sub-filament check above
    # confirms the exact values to 3e-4).
    centres = [[k * 2.4 * RADIUS, 0.0] for k in range(4)]
    f = frequency_for(5.0)
    exact = parallel_wire_resistance(centres, RADIUS, SIGMA, f) / skin(5.0)
    h = np.array([11 / 6, 1 / 2, 1 / 2, 11 / 6]) / (2 * np.pi * 2.4 * RADIUS)
    ferreira = resistance_with_proximity_per_length(RADIUS, SIGMA, 1.0, f, h) / skin(5.0)
    assert np.all(exact > ferreira + 0.08)
    np.testing.assert_allclose(exact, exact[::-1], rtol=1e-12)  # mirror symmetry


# --- Convergence and consistency ---------------------------------------------------------

@pytest.mark.parametrize("sign", [1, -1])
@pytest.mark.parametrize("spacing", [2.05, 2.4, 3.0])
@pytest.mark.parametrize("x", [0.5, 10.0, 1e4])
def test_convergence_under_the_multipole_order(sign, spacing, x):
    # The default order (10 |Gamma_M| q^{2M} < 1e-12) against order 150, which the
    # truncation error of the loss (measured ~5 q^{2M}) puts below 1e-15 for these
    # spacings: agreement to 2e-12; and the loss converges monotonically in that
    # |error(M)| falls as M grows (M = 5, 10, 20).
    f = frequency_for(x)
    default = parallel_wire_resistance(pair(spacing), RADIUS, SIGMA, f, [1, sign])
    reference = parallel_wire_resistance(pair(spacing), RADIUS, SIGMA, f, [1, sign],
                                         order=150)
    np.testing.assert_allclose(default, reference, rtol=2e-12)
    errors = [abs(parallel_wire_resistance(pair(spacing), RADIUS, SIGMA, f, [1, sign],
                                           order=m)[0] / reference[0] - 1)
              for m in (5, 10, 20)]
    assert errors[0] >= errors[1] >= errors[2]


def test_convergence_for_many_wires_of_different_radii():
    # Five wires of three radii and two conductivities, some nearly touching (gap 0.05a):
    # the default order against order 120 (2e-12), for the rows of a cross-section the
    # closest-pair estimate does not see whole.
    centres = [[0, 0], [2.05e-3, 0], [4.1e-3, 0.5e-3], [1e-3, 2.3e-3], [3.4e-3, -2.0e-3]]
    radii = [1e-3, 1e-3, 1e-3, 0.25e-3, 0.5e-3]
    sigma = [SIGMA] * 3 + [GALINSTAN] * 2
    f = frequency_for(np.array([1.0, 10.0, 100.0]))
    currents = [1, 0.5j, -1, 2, 0.3]
    default = parallel_wire_losses(centres, radii, sigma, f, currents)
    reference = parallel_wire_losses(centres, radii, sigma, f, currents, order=120)
    np.testing.assert_allclose(default, reference, rtol=2e-12)


def test_physics_consistency():
    # Rigid motions and relabelling leave every loss unchanged (rtol 1e-12, rounding);
    # passivity: each harmonic's loss is >= 0, so P' >= the skin loss of the wire's own
    # current for any currents; the scaling a, s -> L a, L s with sigma -> sigma / L^2
    # keeps a/delta and multiplies R' by 1 (R' sigma a^2 invariant, rtol 1e-12);
    # superposition: the Hermitian form of two patterns gives the loss of any mix.
    rng = np.random.default_rng(16)
    centres = np.array([[0.0, 0.0], [2.6e-3, 0.4e-3], [1.1e-3, 2.9e-3]])
    f = frequency_for(np.array([0.5, 4.0, 30.0]))
    for _ in range(3):
        currents = rng.normal(size=3) + 1j * rng.normal(size=3)
        loss = parallel_wire_losses(centres, RADIUS, SIGMA, f, currents)
        own = internal_impedance_per_length(RADIUS, SIGMA, 1.0, f).real[:, None] / 2
        assert np.all(loss >= own * np.abs(currents) ** 2)
        angle = rng.uniform(0, 2 * np.pi)
        rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        moved = centres @ rot.T + rng.normal(size=2)
        np.testing.assert_allclose(parallel_wire_losses(moved, RADIUS, SIGMA, f, currents),
                                   loss, rtol=1e-12)
        perm = [2, 0, 1]
        np.testing.assert_allclose(
            parallel_wire_losses(centres[perm], RADIUS, SIGMA, f, currents[perm]),
            loss[:, perm], rtol=1e-12)
    scale = 7.0
    base = parallel_wire_resistance(centres, RADIUS, SIGMA, f[1])
    scaled = parallel_wire_resistance(centres * scale, RADIUS * scale, SIGMA / scale**2, f[1])
    np.testing.assert_allclose(scaled * SIGMA / scale**2 * (RADIUS * scale) ** 2,
                               base * SIGMA * RADIUS**2, rtol=1e-12)
    z = centres[:, 0] + 1j * centres[:, 1]
    patterns = np.array([[1, 0], [0, 1], [1j, -1]], dtype=complex)
    fields = np.array([[0, 0], [20, -5j]], dtype=complex)
    forms, _ = loss_forms(z, np.full(3, RADIUS), np.full(3, SIGMA), np.ones(3), f, patterns,
                          fields)
    np.testing.assert_allclose(forms, np.conj(np.swapaxes(forms, 2, 3)), rtol=1e-12,
                               atol=1e-12 * np.abs(forms).max())
    v = np.array([0.7 - 0.2j, 1.3j])
    mix = parallel_wire_losses(centres, RADIUS, SIGMA, f, patterns @ v, field=fields.T @ v)
    eddy = np.einsum("s,fist,t->fi", np.conj(v), forms, v).real
    own = internal_impedance_per_length(RADIUS, SIGMA, 1.0, f).real[:, None] / 2
    np.testing.assert_allclose(mix, eddy + own * np.abs(patterns @ v) ** 2, rtol=1e-12)


# --- Bad input ---------------------------------------------------------------------------

def test_bad_input():
    ok = dict(centres=pair(3.0), radii=RADIUS, conductivity=SIGMA, frequency=1e6,
              currents=[1, 1])
    cases = [
        (dict(centres=pair(1.5)), r"`centres` must keep the wires apart .* wires 0 and 1"),
        (dict(centres=pair(2.0)), r"`centres` must keep the wires apart"),  # touching
        (dict(centres=[[0, 0, 0]]), r"`centres` must have shape \(N, 2\)"),
        (dict(centres=np.zeros((0, 2)), currents=[]), r"`centres` must hold at least one"),
        (dict(radii=-1e-3), r"`radii` must be finite and positive \[m\]"),
        (dict(radii=[1e-3, 1e-3, 1e-3]), r"`radii` must be one value or one per wire \(2\)"),
        (dict(conductivity=0.0), r"`conductivity` must be finite and positive \[S/m\]"),
        (dict(relative_permeability=0.0), r"`relative_permeability` must be finite and positive"),
        (dict(frequency=-1.0), r"`frequency` must be non-negative frequencies"),
        (dict(currents=[1]), r"`currents` must be 2 finite \(complex\) currents"),
        (dict(currents=[1, np.nan]), r"`currents` must be 2 finite"),
        (dict(field=[1.0]), r"`field` must be a finite \(H_x, H_y\) pair"),
        (dict(order=0), r"`order` must be a whole number of at least 1"),
    ]
    for change, message in cases:
        with pytest.raises(InputError, match=message):
            parallel_wire_losses(**{**ok, **change})
    with pytest.raises(InputError, match=r"`currents` must all be non-zero"):
        parallel_wire_resistance(pair(3.0), RADIUS, SIGMA, 1e6, [1, 0])
    with pytest.raises(InputError, match=r"`radii` must be finite and positive \[m\]"):
        parallel_wire_resistance(pair(3.0), "-1 mm", SIGMA, 1e6)
    # "1 mm" with units is accepted like 1e-3
    assert parallel_wire_resistance(pair(3.0), "1 mm", SIGMA, "1 MHz")[0] == pytest.approx(
        parallel_wire_resistance(pair(3.0), 1e-3, SIGMA, 1e6)[0], rel=1e-14)


def test_wires_all_but_touching_warn():
    # Opposite currents with a gap of 1e-6 radii in a strong skin effect: the field is
    # concentrated in the gap and the series would need thousands of orders; the solution
    # is computed at MAX_ORDER and says how good it is.
    with pytest.warns(WptskinWarning, match=f"needs more than {MAX_ORDER} orders"):
        parallel_wire_resistance(pair(2.000002), RADIUS, SIGMA, frequency_for(1e3), [1, -1])


@pytest.mark.parametrize("x", [10.0, 1e3])
def test_touching_turns_with_the_same_current_converge(x):
    # The same current in touching wires (a winding at a pitch of two radii): the field
    # vanishes in the gap, so the a-posteriori check stops at a low order although the
    # a-priori estimate (q -> 1) asks for MAX_ORDER; against order 200, rtol 1e-11 (the
    # check's 1e-12 on the proximity part; measured 7e-15 at x = 100).
    f = frequency_for(x)
    default = parallel_wire_resistance(pair(2.0 + 1e-9), RADIUS, SIGMA, f)
    reference = parallel_wire_resistance(pair(2.0 + 1e-9), RADIUS, SIGMA, f, order=200)
    np.testing.assert_allclose(default, reference, rtol=1e-11)
