"""Coils above a layered half-space (wptskin.em.halfspace) against Dodd-Deeds and images.

References: the image method (Maxwell's coaxial loops for a loop and its image), the
classical single integral of Dodd and Deeds (1968) for a circular loop, evaluated here by
scipy quad with a reflection coefficient written out independently, Leontovich's surface
impedance, the weak-conductor loss sigma |E|^2, the thin-sheet limit, and consistency
(reciprocity, invariance, scaling, convergence).
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy import integrate, special

from tests.em import references as ref
from wptskin.constants import MU0
from wptskin.em import ac_resistance, mutual_inductance, self_inductance
from wptskin.em.halfspace import (
    halfspace_impedance,
    halfspace_kernel,
    reflection_coefficient,
)
from wptskin.errors import InputError, WptskinWarning
from wptskin.geometry import circular_loop, polyline, rectangular_helix, square_spiral
from wptskin.geometry.arcs import Arc

F = 6.78e6
OMEGA = 2 * np.pi * F
INF = math.inf
COPPER = [(INF, 5.8e7, 1.0)]
STAINLESS = [(INF, 1.39e6, 1.0)]


def approx(expected, *, rel, abs=0.0):
    """pytest.approx without its hidden abs=1e-12 (inductances here are ~1e-8 H)."""
    return pytest.approx(expected, rel=rel, abs=abs)


def mirror(f, surface=0.0):
    """The filament mirrored in z = surface, the same way round (built here, not reused)."""
    pts = f.points * [1.0, 1.0, -1.0] + [0.0, 0.0, 2.0 * surface]
    if f.arcs:  # a horizontal circle: the same circle at the mirrored height
        arc = f.arcs[0]
        return circular_loop(arc.radius, f.wire_radius,
                             center=arc.center * [1, 1, -1] + [0, 0, 2 * surface],
                             segments=f.n_segments)
    return polyline(pts, f.wire_radius, closed=f.closed)


def scaled(f, s):
    """The filament with every length times s (arcs included)."""
    arcs = tuple(Arc(first=a.first, stop=a.stop, center=a.center * s, radius=a.radius * s,
                     e1=a.e1, e2=a.e2, sweep=a.sweep) for a in f.arcs)
    return dataclasses.replace(f, points=f.points * s, wire_radius=f.wire_radius * s,
                               arcs=arcs)


def skin_depth(sigma, frequency=F):
    return 1.0 / np.sqrt(np.pi * frequency * MU0 * sigma)


# --- the reference: Dodd and Deeds' single integral for a circular loop ---------------


def r_half_space(lam, sigma, mu_r, frequency=F):
    """(mu_r lambda - lambda_1) / (mu_r lambda + lambda_1), written out (Dodd-Deeds)."""
    lam1 = np.sqrt(lam * lam + 1j * 2 * np.pi * frequency * MU0 * mu_r * sigma)
    return (mu_r * lam - lam1) / (mu_r * lam + lam1)


def r_two_layer(lam, d, sigma1, mu1, sigma2, mu2, frequency=F):
    """A layer on a half-space by the transmission-line (admittance, tanh) form."""
    w = 2 * np.pi * frequency
    lam1 = np.sqrt(lam * lam + 1j * w * MU0 * mu1 * sigma1)
    lam2 = np.sqrt(lam * lam + 1j * w * MU0 * mu2 * sigma2)
    y1, y2 = lam1 / mu1, lam2 / mu2
    t = np.tanh(lam1 * d)
    y_in = y1 * (y2 + y1 * t) / (y1 + y2 * t)
    return (lam - y_in) / (lam + y_in)


def quad_sum(fun, edges):
    """Sum of scipy quad over the intervals, to about 1e-12 of the integral of |fun|."""
    x, w = np.polynomial.legendre.leggauss(8)
    a, b = edges[:-1], edges[1:]
    nodes = 0.5 * (b - a)[:, None] * x + 0.5 * (a + b)[:, None]
    scale = np.sum(0.5 * (b - a)[:, None] * w * np.abs(fun(nodes)))
    epsabs = 1e-13 * scale / len(a)
    return sum(integrate.quad(fun, lo, hi, epsabs=epsabs, epsrel=1e-12, limit=200)[0]
               for lo, hi in zip(a, b, strict=True))


def dodd_deeds_loop(r, h, reflection):
    """dZ of a loop of radius r at height h [ohm]: Dodd and Deeds' single integral.

    dZ = j omega mu0 pi r^2 int_0^inf J1(lambda r)^2 R(lambda) e^{-2 lambda h} d lambda,
    written as the image term (R = -1, Maxwell's formula at distance 2h, whose factor
    test_dodd_deeds_factor_is_maxwells_image checks) plus quad of (R + 1).
    """
    def part(lam, kind):
        return getattr(reflection(lam) + 1.0, kind) * special.j1(lam * r) ** 2 \
            * np.exp(-2 * lam * h)

    top = 20.0 / h  # e^{-40}
    edges = np.unique(np.concatenate([[0.0], np.geomspace(1e-9 / h, 1 / h, 30),
                                      np.arange(1 / h, top, min(1 / h, np.pi / r)), [top]]))
    rest = (quad_sum(lambda x: part(x, "real"), edges)
            + 1j * quad_sum(lambda x: part(x, "imag"), edges))
    return 1j * OMEGA * (-ref.maxwell_coaxial_loops(r, r, 2 * h) + MU0 * np.pi * r * r * rest)


def test_dodd_deeds_factor_is_maxwells_image():
    # The factor mu0 pi r^2 of the single integral: with R = -1 it must be minus Maxwell's
    # mutual inductance of the loop and its image 2h away (quad to 1e-11).
    for r, h in [(0.02, 0.005), (0.1, 0.01), (0.275, 0.02)]:
        edges = np.unique(np.concatenate([[0.0], np.arange(0, 20 / h, np.pi / r),
                                          [20 / h]]))
        value = MU0 * np.pi * r * r * quad_sum(
            lambda x: special.j1(x * r) ** 2 * np.exp(-2 * x * h), edges)  # noqa: B023
        assert value == approx(ref.maxwell_coaxial_loops(r, r, 2 * h), rel=1e-10)


# --- 1. limits: the image method -----------------------------------------------------


@pytest.fixture(scope="module")
def coils():
    """A loop, the paper's RX and a skew rectangle, at different heights."""
    loop = circular_loop(0.02, 5e-4, center=(0.0, 0.0, 0.008))
    rx = square_spiral("4 cm", 4, "0.6 mm", "0.25 mm").translated([0.05, 0.01, 0.012])
    rect = polyline([[0, 0, 0], [0.06, 0.0, 0], [0.06, 0.03, 0], [0, 0.03, 0]], 1e-3
                    ).rotated(axis=[0, 0, 1], angle=0.4).translated([-0.03, 0.04, 0.02])
    return [loop, rx, rect]


def image_matrix(fs, surface=0.0):
    return np.array([[mutual_inductance(a, mirror(b, surface)) for b in fs] for a in fs])


def test_perfect_conductor_is_the_image_method(coils):
    image = image_matrix(coils)
    deviation, loss = [], []
    for sigma in (1e14, 1e16):
        dz = halfspace_impedance(coils, F, [(INF, sigma, 1.0)])
        dl = dz.imag / OMEGA
        deviation.append(np.max(np.abs(dl + image) / np.abs(image)))
        loss.append(dz.real)
        # dR -> 0 like the skin depth: the self terms below delta / h_min of omega dL.
        assert np.all(np.diag(dz.real) / np.abs(np.diag(dz.imag))
                      < skin_depth(sigma) / 0.008)
    assert np.allclose(loss[0], 10 * loss[1], rtol=1e-3, atol=0)
    # dL = -M(a, image(b)): 1.3e-7 at sigma = 1e16 S/m (delta = 2 nm), i.e. the
    # deviation is the skin depth's first-order correction, and it falls like
    # sigma^(-1/2) (a factor 10 per factor 100), as Leontovich's impedance says.
    assert deviation[1] < 1e-6
    assert deviation[0] / deviation[1] == approx(10.0, rel=1e-3)
    # The loop alone against Maxwell's formula for the loop and its image at 2h.
    dz = halfspace_impedance(coils[:1], F, [(INF, 1e18, 1.0)])[0, 0]
    assert dz.imag / OMEGA == approx(-ref.maxwell_coaxial_loops(0.02, 0.02, 0.016),
                                     rel=2e-8)


@pytest.mark.parametrize("mu_r", [3.0, 1000.0])
def test_magnetic_half_space_is_a_scaled_image(coils, mu_r):
    # sigma = 0: R = (mu_r - 1)/(mu_r + 1) for every lambda, dL = +R M(a, image(b))
    # (the image carries the same current), dR = 0; exact up to rounding.
    factor = (mu_r - 1) / (mu_r + 1)
    layers = [(INF, 0.0, mu_r)]
    lam = np.geomspace(1e-3, 1e6, 20)
    assert np.allclose(reflection_coefficient(lam, F, layers), factor, rtol=1e-15, atol=0)
    dz = halfspace_impedance(coils, F, layers)
    assert dz.imag / OMEGA == approx(factor * image_matrix(coils), rel=1e-12)
    assert np.all(np.abs(dz.real) <= 1e-15 * np.abs(dz.imag))
    assert np.all(np.diag(dz.imag) > 0)  # a magnetic mirror raises L


# --- 2. Dodd and Deeds for a circular loop -------------------------------------------


@pytest.mark.parametrize("name, sigma", [("copper", 5.8e7), ("stainless_304", 1.39e6)])
@pytest.mark.parametrize("r, h", [(0.02, 0.005), (0.02, 0.02), (0.1, 0.01),
                                  (0.275, 0.01)])
def test_dodd_deeds_loop_over_conductor(name, sigma, r, h):
    loop = circular_loop(r, 5e-4, center=(0.0, 0.0, h), segments=12)
    dz = halfspace_impedance([loop], F, [(INF, sigma, 1.0)])[0, 0]
    expected = dodd_deeds_loop(r, h, lambda lam: r_half_space(lam, sigma, 1.0))
    # The targets are dL within 1 % of L and dR within 10 %; the filament
    # quadrature (on the true circle, whatever the polygon) reaches 1e-12 (measured:
    # dL to 1e-15, dR to 5e-14), so both are asked to 1e-9 of themselves.
    assert dz.imag == approx(expected.imag, rel=1e-9)
    assert dz.real == approx(expected.real, rel=1e-9)
    assert dz.real > 0 and dz.imag < 0  # eddy loss, a smaller L
    big_l = self_inductance(loop, F)
    assert abs(dz.imag - expected.imag) / OMEGA < 1e-12 * big_l


@pytest.mark.parametrize("sigma, r, h", [(5.8e7, 0.02, 0.005), (5.8e7, 0.1, 0.01),
                                         (1.39e6, 0.02, 0.005), (3.77e7, 0.05, 0.02)])
def test_leontovich_surface_impedance_loss(sigma, r, h):
    # Independent of R(lambda): the loss of a good conductor is Zs = (1 + j)/(sigma
    # delta) times the tangential H on its surface, twice the loop's own field there
    # (closed-form elliptic field). First order in delta/h: the measured difference is
    # -0.55 to -0.65 delta/h, so the test allows delta/h.
    delta = skin_depth(sigma)

    def h_rho(p, z=h, a=r):  # radial H of a unit-current loop, z below its plane
        s2 = (a + p) ** 2 + z * z
        k2 = 4 * a * p / s2
        return z / (2 * np.pi * p * np.sqrt(s2)) * (
            -special.ellipk(k2) + (a * a + p * p + z * z) / ((a - p) ** 2 + z * z)
            * special.ellipe(k2))

    flux = sum(integrate.quad(lambda p: (2 * h_rho(p)) ** 2 * 2 * np.pi * p, a, b,
                              epsrel=1e-11, limit=400)[0]
               for a, b in [(0, r), (r, 2 * r), (2 * r, np.inf)])
    loop = circular_loop(r, 5e-4, center=(0.0, 0.0, h))
    dr = halfspace_impedance([loop], F, [(INF, sigma, 1.0)])[0, 0].real
    leontovich = flux / (sigma * delta)
    assert dr < leontovich
    assert dr == approx(leontovich, rel=delta / h)


# --- 3. a ferrite sheet between the coil and the metal -------------------------------


def test_two_layer_recursion_against_transmission_line():
    # The module's stable recursion against the textbook tanh admittance form.
    lam = np.geomspace(1e-2, 1e5, 60)
    for d, s1, m1, s2, m2 in [(1e-3, 1e-2, 150.0, 5.8e7, 1.0), (2e-4, 5.8e7, 1.0, 0.0, 1.0),
                              (5e-3, 1.0, 50.0 - 5j, 1.39e6, 1.0)]:
        got = reflection_coefficient(lam, F, [(d, s1, m1), (INF, s2, m2)])
        assert np.allclose(got, r_two_layer(lam, d, s1, m1, s2, m2), rtol=1e-12, atol=1e-15)


def test_reflection_coefficient_identities():
    lam = np.geomspace(1e-3, 1e7, 50)
    half = reflection_coefficient(lam, F, COPPER)
    assert np.allclose(half, r_half_space(lam, 5.8e7, 1.0), rtol=1e-13, atol=1e-16)
    # Cutting a half-space into a layer and a half-space of the same stuff changes nothing.
    cut = reflection_coefficient(lam, F, [(1e-4, 5.8e7, 1.0), (INF, 5.8e7, 1.0)])
    assert np.allclose(cut, half, rtol=1e-13, atol=1e-16)
    # A plate much thicker than the skin depth is a half-space (e^{-2 d / delta} = 0).
    plate = reflection_coefficient(lam, F, [(2e-3, 5.8e7, 1.0), (INF, 0.0, 1.0)])
    assert np.allclose(plate, half, rtol=1e-13, atol=1e-16)
    # A sheet much thinner than the skin depth: R = -j w mu0 G / (2 lambda + j w mu0 G),
    # G = sigma d (the sheet's conductance); the next terms are O(lambda d) (measured:
    # 1.0 lambda d) and O((d / delta)^2) = 1.5e-5.
    d = 1e-7
    sheet = reflection_coefficient(lam, F, [(d, 5.8e7, 1.0), (INF, 0.0, 1.0)])
    g = 1j * OMEGA * MU0 * 5.8e7 * d
    assert np.all(np.abs(sheet / (-g / (2 * lam + g)) - 1) < 2 * lam * d + 3e-5)
    # Stable at extreme lambda and thickness; R_inf of the top layer; passive.
    far = reflection_coefficient([1e15, 1e-9], F, [(10.0, 1.0, 99.0), (INF, 5.8e7, 1.0)])
    assert far[0] == approx(0.98, rel=1e-12)
    assert abs(far[1] + 1) < 1e-6
    rng = np.random.default_rng(3)
    for _ in range(20):
        layers = [(10 ** rng.uniform(-6, -1), 10 ** rng.uniform(-4, 8),
                   10 ** rng.uniform(0, 3) * (1 - 0.1j * rng.uniform())) for _ in range(3)]
        layers.append((INF, 10 ** rng.uniform(-4, 8), 1.0))
        assert np.all(np.abs(reflection_coefficient(lam, F, layers)) <= 1 + 1e-12)


@pytest.fixture(scope="module")
def tx():
    """The paper's TX-like rectangle: 55 x 4 cm, 2 turns, planar (horizontal) winding."""
    return rectangular_helix("55 cm", "4 cm", 2, "3 mm", "1 mm", winding="planar")


def test_ferrite_sheet_on_copper(tx):
    # Copper alone lowers L (R ~ -1); a 1 mm ferrite sheet (mu_r 100-200, 0.01 S/m) turns
    # it into a magnetic mirror for the coil's spatial frequencies (R ~ +0.8 above
    # lambda ~ 1/(mu_r d) = 5-10 /m), raising L, and it shields the copper: the eddy loss
    # drops 30-70 times. Measured at h = 1, 2, 3 cm (L = 2.77 uH, R = 1.31 ohm):
    #   copper          dL/L = -23.4 %, -9.7 %, -5.0 %   dR = 36.8, 10.9, 4.3 mohm
    #   ferrite 100     dL/L = +13.6 %, +4.5 %, +1.8 %   dR = 1.21, 0.59, 0.33 mohm
    #   ferrite 200     dL/L = +17.7 %, +6.5 %, +3.0 %   dR = 0.55, 0.28, 0.17 mohm
    #   150 - 3j        dL/L = +16.2 %, +5.8 %, +2.6 %   dR = 134, 68, 40 mohm
    # The last line is a ferrite with a magnetic loss tangent of 0.02: its own loss, not
    # the copper's, sets dR, 10 % of the TX resistance at 1 cm.
    big_l = self_inductance(tx, F)
    cases = {"copper": COPPER,
             "ferrite 100": [(1e-3, 1e-2, 100.0), (INF, 5.8e7, 1.0)],
             "ferrite 200": [(1e-3, 1e-2, 200.0), (INF, 5.8e7, 1.0)],
             "lossy ferrite": [(1e-3, 1e-2, 150.0 - 3j), (INF, 5.8e7, 1.0)]}
    expected = {"copper": ([-0.2345, -0.0969, -0.0502], [36.77e-3, 10.92e-3, 4.34e-3]),
                "ferrite 100": ([0.1361, 0.0450, 0.0181], [1.211e-3, 0.585e-3, 0.3345e-3]),
                "ferrite 200": ([0.1768, 0.0653, 0.0300], [0.5507e-3, 0.2842e-3, 0.1719e-3]),
                "lossy ferrite": ([0.1620, 0.0577, 0.0255], [0.1344, 0.06757, 0.03998])}
    for name, layers in cases.items():
        for k, h in enumerate((0.01, 0.02, 0.03)):
            dz = halfspace_impedance([tx.translated([0, 0, h])], F, layers)[0, 0]
            rel_l, dr = expected[name][0][k], expected[name][1][k]
            # Regression values, printed to 3-4 digits (the computation is good to 1e-10).
            assert dz.imag / OMEGA / big_l == approx(rel_l, rel=2e-3)
            assert dz.real == approx(dr, rel=2e-3)
    # The claims themselves: sign change of dL, and the eddy loss drops over 30 times.
    for k in range(3):
        assert expected["copper"][0][k] < 0 < expected["ferrite 100"][0][k]
        assert expected["ferrite 100"][0][k] < expected["ferrite 200"][0][k]
        assert expected["ferrite 100"][1][k] < expected["copper"][1][k] / 10


def test_ferrite_stack_against_dodd_deeds():
    # The same two-layer stacks for a loop, against the single integral with the tanh form.
    for mu in (100.0, 200.0, 150.0 - 3j):
        loop = circular_loop(0.02, 5e-4, center=(0.0, 0.0, 0.01))
        layers = [(1e-3, 1e-2, mu), (INF, 5.8e7, 1.0)]
        dz = halfspace_impedance([loop], F, layers)[0, 0]
        expected = dodd_deeds_loop(0.02, 0.01, lambda lam, mu=mu: r_two_layer(
            lam, 1e-3, 1e-2, mu, 5.8e7, 1.0))
        assert dz.imag == approx(expected.imag, rel=1e-9)
        assert dz.real == approx(expected.real, rel=1e-8)  # measured 3e-12
        assert dz.imag > 0


# --- 4. consistency ------------------------------------------------------------------


def test_reciprocity_and_order_of_coils(coils):
    layers = [(2e-3, 1e-2, 120.0), (INF, 1.39e6, 1.0)]
    dz = halfspace_impedance(coils, F, layers)
    assert np.array_equal(dz, dz.T)
    swapped = halfspace_impedance(coils[::-1], F, layers)[::-1, ::-1]
    assert np.allclose(swapped, dz, rtol=1e-12, atol=0)
    assert np.all(np.diag(dz.real) > 0)  # passive


def test_translation_rotation_and_scaling(coils):
    layers = [(2e-3, 1e-2, 120.0), (INF, 1.39e6, 1.0)]
    dz = halfspace_impedance(coils, F, layers)
    # Moving and turning everything parallel to the surface changes nothing (1e-11:
    # the Gauss points move with the coils, so only rounding and the table remain).
    moved = [c.rotated(axis=[0, 0, 1], angle=1.1).translated([0.3, -0.2, 0.0])
             for c in coils]
    assert np.allclose(halfspace_impedance(moved, F, layers), dz, rtol=1e-11, atol=0)
    # So does moving the coils and the surface together.
    up = [c.translated([0, 0, 0.1]) for c in coils]
    assert np.allclose(halfspace_impedance(up, F, layers, surface=0.1), dz, rtol=1e-11,
                       atol=0)
    # Lengths times s, conductivities over s^2 (the same lambda delta): dZ times s.
    s = 3.0
    big = [scaled(c, s) for c in coils]
    result = halfspace_impedance(big, F, [(2e-3 * s, 1e-2 / s**2, 120.0),
                                          (INF, 1.39e6 / s**2, 1.0)])
    assert np.allclose(result, s * dz, rtol=1e-10, atol=0)


def test_convergence_in_gauss_points(tx):
    coil = tx.translated([0, 0, 0.01])
    values = [halfspace_impedance([coil], F, STAINLESS, order=n)[0, 0] for n in (4, 6, 10)]
    # The error falls like 4.2^(-2 n): order 6 is within 1e-9 of order 10, order 4 within
    # 1e-6; the default (10) within 1e-12 of 14 and of a halved panel.
    assert abs(values[1] - values[2]) < 1e-9 * abs(values[2])
    assert abs(values[0] - values[2]) < 1e-6 * abs(values[2])
    finer = halfspace_impedance([coil], F, STAINLESS, order=14)[0, 0]
    assert abs(finer - values[2]) < 1e-12 * abs(values[2])
    halved = halfspace_impedance([coil], F, STAINLESS, panel_length=0.01)[0, 0]
    assert abs(halved - values[2]) < 1e-12 * abs(values[2])
    assert abs(halved.real - values[2].real) < 1e-10 * values[2].real


def test_coils_at_different_heights_converged():
    """A coil far above the lowest gets longer panels; the pair sums stay converged.

    A 20 x 4 cm two-turn loop at 5 mm and a square spiral at 3 cm (panels 3.5 cm there
    instead of 1 cm): each element of dZ, and of dR alone, within 1e-11 of itself summed
    with 2.5 mm panels on both (4x finer) and with order 14 (the bound is 4.2^-20, about
    1e-12; measured 4e-13 on the paper's 55 cm TX).
    """
    low = rectangular_helix("20 cm", "4 cm", 2, "3 mm", "1 mm", winding="planar")
    rx = square_spiral(0.04, 4, 2e-3, 0.5e-3).translated([0.05, 0.01, 0.03])
    coils = [low.translated([0, 0, 0.005]), rx]
    default = halfspace_impedance(coils, F, STAINLESS)
    for fine in (halfspace_impedance(coils, F, STAINLESS, panel_length=0.0025),
                 halfspace_impedance(coils, F, STAINLESS, order=14)):
        assert np.all(np.abs(default - fine) < 1e-11 * np.abs(fine))
        assert np.all(np.abs((default - fine).real) < 1e-11 * np.abs(fine.real))


def test_frequency_array_and_kernel_paths(coils):
    freq = np.array([1e6, F, 13.56e6])
    many = halfspace_impedance(coils[:2], freq, COPPER)
    assert many.shape == (3, 2, 2)
    for k, f in enumerate(freq):
        assert np.allclose(many[k], halfspace_impedance(coils[:2], f, COPPER), rtol=1e-13,
                           atol=0)
    # halfspace_kernel: its table (many rho) and direct quadrature (few) agree to 1e-12,
    # and both against scipy quad of the defining integral.
    rho = np.linspace(0.0, 0.5, 2001)
    table = halfspace_kernel(rho, 0.02, F, STAINLESS)
    direct = np.concatenate([halfspace_kernel(rho[i:i + 100], 0.02, F, STAINLESS)
                             for i in range(0, rho.size, 100)])
    assert np.allclose(table, direct, rtol=0, atol=1e-12 * np.abs(direct).max())
    for p in (0.0, 0.013, 0.3):
        def part(lam, kind, p=p):
            return getattr(r_half_space(lam, 1.39e6, 1.0) + 1, kind) * special.j0(lam * p) \
                * np.exp(-lam * 0.02)
        edges = np.unique(np.concatenate([[0.0], np.geomspace(1e-9, 50, 30),
                                          np.arange(50, 2000, 5), [2000]]))
        expected = -1 / np.hypot(p, 0.02) + quad_sum(lambda x: part(x, "real"), edges) \
            + 1j * quad_sum(lambda x: part(x, "imag"), edges)  # noqa: B023
        got = halfspace_kernel(p, 0.02, F, STAINLESS)
        assert got == approx(expected, rel=1e-11)


# --- 5. non-metal objects ------------------------------------------------------------


def test_weak_conductor_loss_is_sigma_e_squared():
    # For delta >> size the loss is the volume integral of sigma |E|^2 with E = -j w A of
    # the coil in free space: dR = w^2 mu0^2 sigma pi r^2 / 4 int J1^2 / lambda^2
    # e^{-2 lambda h}; the model agrees to O(size / delta) (measured 1.5e-3 for wood,
    # 1.0e-2 for tap water), so dR grows as sigma w^2.
    r, h = 0.02, 0.01
    loop = circular_loop(r, 5e-4, center=(0.0, 0.0, h))
    integral = integrate.quad(lambda x: special.j1(x * r) ** 2 / x**2 * np.exp(-2 * x * h),
                              0, np.inf, epsrel=1e-12, epsabs=0, limit=400)[0]
    for sigma, f in [(1e-4, F), (1e-4, 2 * F), (5e-3, F)]:
        dz = halfspace_impedance([loop], f, [(INF, sigma, 1.0)])[0, 0]
        low = (2 * np.pi * f * MU0) ** 2 * sigma * np.pi * r * r / 4 * integral
        assert dz.real == approx(low, rel=3 * r / skin_depth(sigma, f))


def test_water_and_wood_are_negligible_but_sea_water_is_not(tx):
    # The paper's TX and RX 1 cm above a half-space (mu_r = 1). Measured:
    #                 TX dR      TX dL/L    RX dR      RX dL/L    (TX: 1.31 ohm, 2.77 uH;
    #   wood 1e-4     0.10 mohm  -6e-8      7.7 uohm   -1e-8       RX: 0.44 ohm, 1.60 uH)
    #   tap  5e-3     4.6 mohm   -1.8e-6    0.35 mohm  -1.2e-7
    #   sea  5        1.75 ohm   -0.80 %    0.25 ohm   -0.095 %
    # Wood and tap water change R by under 0.4 % and L by under 2e-6: negligible. Sea water
    # (delta = 8.6 cm, comparable to the coils) more than doubles the TX resistance.
    rx = square_spiral("4 cm", 4, "0.6 mm", "0.25 mm").translated([0.2, 0.0, 0.01])
    coil = tx.translated([0, 0, 0.01])
    big_l = [self_inductance(coil, F), self_inductance(rx, F)]
    big_r = [ac_resistance(coil, F), ac_resistance(rx, F)]
    result = {}
    for name, sigma in [("wood", 1e-4), ("tap water", 5e-3), ("sea water", 5.0)]:
        dz = halfspace_impedance([coil, rx], F, [(INF, sigma, 1.0)])
        result[name] = (np.diag(dz.real) / big_r, np.diag(dz.imag) / OMEGA / big_l)
    for name in ("wood", "tap water"):
        rel_r, rel_l = result[name]
        assert np.all((rel_r > 0) & (rel_r < 4e-3))
        assert np.all(np.abs(rel_l) < 2e-6)
    rel_r, rel_l = result["sea water"]
    assert rel_r[0] > 1.0 and rel_r[1] > 0.5
    assert -1e-2 < rel_l[0] < -5e-3
    assert result["tap water"][0][0] == approx(4.6e-3 / big_r[0], rel=0.02)


# --- bad input -----------------------------------------------------------------------


@pytest.mark.parametrize("layers, match", [
    ([], "`layers` must be a non-empty sequence"),
    ("copper", "`layers` must be a non-empty sequence"),
    ([(INF, 5.8e7)], r"`layers\[0\]` must be a \(thickness"),
    ([(1e-3, 5.8e7, 1.0)], r"`layers\[0\]` thickness must be inf"),
    ([(INF, 1.0, 1.0), (INF, 5.8e7, 1.0)], r"`layers\[0\]` thickness must be a positive, fi"),
    ([5.8e7], r"`layers\[0\]` must be a \(thickness"),
    ([(-1e-3, 1.0, 1.0), (INF, 5.8e7, 1.0)], r"`layers\[0\] thickness` must be a positive"),
    ([(INF, -1.0, 1.0)], r"`layers\[0\] conductivity` must be a non-negative"),
    ([(INF, 1.0, "iron")], r"`layers\[0\]` relative_permeability must be a number"),
    ([(INF, 1.0, 0.0)], "positive real part"),
    ([(INF, 1.0, 100 + 1j)], r"imaginary part <= 0"),
])
def test_bad_layers(layers, match):
    with pytest.raises(InputError, match=match):
        reflection_coefficient(1.0, F, layers)


def test_layers_with_units():
    a = reflection_coefficient(30.0, "6.78 MHz", [("1 mm", "0.01 S/m", 150), (INF, "58 MS/m",
                                                                              1)])
    b = reflection_coefficient(30.0, F, [(1e-3, 1e-2, 150.0), (INF, 5.8e7, 1.0)])
    assert a == approx(b, rel=1e-15)
    rows = np.array([[1e-3, 1e-2, 150.0], [INF, 5.8e7, 1.0]])  # an array works too
    assert reflection_coefficient(30.0, F, rows) == approx(b, rel=1e-15)


def test_bad_arguments(coils):
    with pytest.raises(InputError, match="`frequency` must be positive frequencies"):
        halfspace_impedance(coils, 0.0, COPPER)
    with pytest.raises(InputError, match="`frequency` must be a positive frequency or a 1-D"):
        halfspace_impedance(coils, [[F]], COPPER)
    with pytest.raises(InputError, match="`frequency` must be a single positive frequency"):
        reflection_coefficient(1.0, [F, F], COPPER)
    with pytest.raises(InputError, match="`lam` must contain positive, finite"):
        reflection_coefficient([0.0, 1.0], F, COPPER)
    with pytest.raises(InputError, match="`rho` must contain non-negative"):
        halfspace_kernel(-1.0, 0.01, F, COPPER)
    with pytest.raises(InputError, match="`height` must be a positive length"):
        halfspace_kernel(0.0, 0.0, F, COPPER)
    with pytest.raises(InputError, match=r"`filaments` must lie above the surface \(z > 0 m\)"
                                         r"; got filament 0 \('loop'\) reaching down to"):
        halfspace_impedance([circular_loop(0.02, 5e-4, center=(0, 0, -0.001))], F, COPPER)
    with pytest.raises(InputError, match=r"must lie above the surface \(z > 0.01 m\)"):
        halfspace_impedance(coils, F, COPPER, surface=0.01)
    with pytest.raises(InputError, match="`filaments` must be a non-empty sequence"):
        halfspace_impedance([], F, COPPER)
    with pytest.raises(InputError, match=r"`filaments\[1\]` must be a Filament; got str"):
        halfspace_impedance([coils[0], "rx"], F, COPPER)
    with pytest.raises(InputError, match="`order` must be a whole number of at least 1"):
        halfspace_impedance(coils, F, COPPER, order=0)
    with pytest.raises(InputError, match="`panel_length` must be a positive length"):
        halfspace_impedance(coils, F, COPPER, panel_length=-1.0)


def test_warnings_for_vertical_extent_and_wire_touching():
    stacked = rectangular_helix("10 cm", "4 cm", 2, "3 mm", "1 mm").translated([0, 0, 0.01])
    with pytest.warns(WptskinWarning, match=r"1 of its segments and arcs are not parallel"):
        dz = halfspace_impedance([stacked], F, COPPER)
    assert dz[0, 0].imag < 0
    low = circular_loop(0.02, 5e-4, center=(0, 0, 4e-4))
    with pytest.warns(WptskinWarning, match="within its wire radius"):
        halfspace_impedance([low], F, COPPER, panel_length=0.005)


def test_the_pair_sums_on_two_threads_are_those_of_one(monkeypatch, coils):
    import wptskin.em._halfspace_kernel as kernel

    layers = [(1e-3, 5.8e7, 1.0), (math.inf, 0.0, 1.0)]
    batches, run = [], kernel.pair_sums
    monkeypatch.setattr(kernel, "pair_sums", lambda calls: batches.append(len(calls))
                        or run(calls))
    threaded = halfspace_impedance(coils, [1e6, 6.78e6], layers, surface=-2e-3)
    assert max(batches) >= 2  # the threads had work to share
    monkeypatch.setattr(kernel.os, "cpu_count", lambda: 1)
    alone = halfspace_impedance(coils, [1e6, 6.78e6], layers, surface=-2e-3)
    np.testing.assert_array_equal(threaded, alone)  # bit for bit


def test_remainder_tables_come_from_the_disk_cache_unchanged(monkeypatch, tmp_path, coils):
    """A table is kept on disk by its whole number of panels: a coil a little wider reads
    the earlier one; read or computed, the half-space's dZ is the same bit for bit."""
    import wptskin.em._halfspace_kernel as kernel

    monkeypatch.setenv("WPTSKIN_CACHE_DIR", str(tmp_path))
    layers = [(1e-3, 5.8e7, 1.0), (math.inf, 0.0, 1.0)]
    built = []
    compute = kernel.Remainder._coefficients
    monkeypatch.setattr(kernel.Remainder, "_coefficients",
                        lambda self, *a: built.append(a) or compute(self, *a))
    first = halfspace_impedance(coils, 6.78e6, layers, surface=-2e-3)
    assert built and len(list(tmp_path.rglob("halfspace-table/*/*.npy"))) == len(built)
    built.clear()
    again = halfspace_impedance(coils, 6.78e6, layers, surface=-2e-3)
    assert built == []  # every table read back
    np.testing.assert_array_equal(again, first)
    built.clear()  # a coil moved by 1 mm: the same heights, the same whole panels
    moved = [coils[0].translated([1e-3, 0.0, 0.0]), *coils[1:]]
    halfspace_impedance(moved, 6.78e6, layers, surface=-2e-3)
    assert built == []
    monkeypatch.setenv("WPTSKIN_CACHE", "0")
    np.testing.assert_array_equal(halfspace_impedance(coils, 6.78e6, layers, surface=-2e-3),
                                  first)


def test_points_of_vertical_wire_add_nothing_to_the_remainder(monkeypatch):
    """Their horizontal tangent is zero: the sum with them is the sum without, bit for bit."""
    import wptskin.em._halfspace_kernel as kernel

    monkeypatch.setenv("WPTSKIN_CACHE", "0")  # both sums build their tables

    rng = np.random.default_rng(5)
    pos = np.column_stack([rng.uniform(-0.05, 0.05, (700, 2)), np.full(700, 0.01)])
    dl = np.column_stack([rng.normal(size=(700, 2)) * 1e-3, np.zeros(700)])
    owner = rng.integers(0, 2, 700)
    upright = (np.array([[0.01, 0.0, 0.012], [0.01, 0.0, 0.013]]),
               np.array([[0.0, 0.0, 1e-3], [0.0, 0.0, 1e-3]]), np.array([0, 1]))
    omega, layer = 2 * np.pi * 6.78e6, (np.array([2e-3]), np.array([5.8e7]), np.array([1.0]))

    def total(p, d, o):
        kernel_ = kernel.Remainder(omega, *layer, 0.0, rho_max=0.15)
        calls = []
        direct = kernel_.direct
        kernel_.direct = lambda rho, h: calls.append(h) or direct(rho, h)
        return kernel.remainder_sum((p, d, o, p[:, 2]), [kernel_], 2)[0], calls

    alone, work = total(pos, dl, owner)
    both, more = total(*(np.concatenate([a, b]) for a, b in zip((pos, dl, owner), upright,
                                                                 strict=True)))
    np.testing.assert_array_equal(both, alone)
    assert more == work  # and they cost nothing: no kernel evaluated for their heights
    assert np.all(np.isfinite(alone)) and np.abs(alone).max() > 0


def test_frequencies_summed_in_one_pass_are_each_frequency_alone(coils):
    # The pairs are visited once for all the frequencies' tables; bit for bit the same.
    layers = [(1e-3, 5.8e7, 1.0), (math.inf, 1e4, 200.0)]
    together = halfspace_impedance(coils, [1e6, 6.78e6, 13.56e6], layers, surface=-2e-3)
    alone = [halfspace_impedance(coils, f, layers, surface=-2e-3) for f in (1e6, 6.78e6,
                                                                           13.56e6)]
    np.testing.assert_array_equal(together, np.stack(alone))
