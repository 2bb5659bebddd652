"""Eddy currents in metal bodies near coils (wptskin.em.metal), against analytic limits.

Mesh-convergence study (the fixture ``plate_study``): a circular loop of radius 1 cm,
5 mm above a 6 cm square, 1 mm copper plate (skin depth 25 um: thick) at 6.78 MHz, with
n x n cells. L = 48.0 nH; the image method gives dL = -4.941 nH (-10.29 % of L), and the
thick-wall limit of the exact half-space solution dR = 0.777 mOhm. Results:

    cells    branches   dL [nH]    (dL - dL_image) / L    dR [mOhm]
    12 x 12     312     -5.067          -0.26 %             0.848
    18 x 18     684     -5.015          -0.15 %             0.818
    24 x 24    1200     -4.991          -0.10 %             0.805
    32 x 32    2112     -4.973          -0.07 %             0.796

Both converge monotonically, about like the cell size: the wire grid's strips stand for
a continuous sheet only on the scale of a cell.
"""

import numpy as np
import pytest
import scipy.linalg
from scipy.spatial.transform import Rotation

from wptskin.constants import MU0
from wptskin.em import magnetic_field, mutual_inductance, self_inductance
from wptskin.em.metal import (
    branch_inductance,
    loop_matrix,
    metal_impedance,
    solve_metal,
    surface_impedance,
)
from wptskin.errors import InputError
from wptskin.geometry import circular_loop, polyline
from wptskin.geometry.bodies import box, cylinder, plate

F = 6.78e6
OMEGA = 2 * np.pi * F
R, H, A = 0.01, 0.005, 2.5e-4
SIGMA_CU = 5.8e7


def copper_plate(cells, side=0.06):
    # The meshed face is z = 0 (the plate's top face).
    return plate(side, side, 1e-3, center=(0, 0, -5e-4), cells=cells, conductor="copper")


@pytest.fixture(scope="module")
def loop():
    return circular_loop(R, A, center=(0, 0, H))


@pytest.fixture(scope="module")
def plate_study(loop):
    out = {}
    for n in (12, 18, 24, 32):
        dz = metal_impedance([loop], [copper_plate(n)], F)[0, 0]
        out[n] = (dz.imag / OMEGA, dz.real)
    return out


def thick_halfspace_dr(coil, sigma):
    """dR of a good-conductor half-space z < 0: Rs times the integral of |2 H_t|^2.

    The delta << h limit of the exact (Dodd-Deeds) solution: the surface current is that
    of a perfect conductor, J = 2 n x H_incident, and it dissipates Rs |J|^2 per area.
    Relative corrections are O(delta / h), 0.5 % here. Axisymmetric: radial quadrature.
    """
    x, w = np.polynomial.legendre.leggauss(100)
    edges = np.concatenate([np.linspace(0, 0.03, 31), np.linspace(0.03, 0.3, 28)[1:]])
    total = 0.0
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        r = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
        b = magnetic_field([coil], [1.0], np.stack([r, 0 * r, 0 * r], axis=1))
        ht = np.hypot(b[:, 0], b[:, 1]) / MU0
        total += np.sum(0.5 * (hi - lo) * w * 4 * ht**2 * 2 * np.pi * r)
    return surface_impedance(sigma, 1.0, 1.0, F, "thick").real * total


def test_image_method_circular_loop(loop, plate_study):
    # Perfect conductor below z = 0: the image current is -I on the mirrored path (the
    # horizontal components reverse), so dL = -M(loop, mirrored loop).
    image = circular_loop(R, A, center=(0, 0, -H))
    dl_image = -mutual_inductance(loop, image)
    inductance = self_inductance(loop, F)
    dl, _ = plate_study[32]
    # The target: within 1 percentage point of L. We get 0.07 points; the rest is
    # mesh error (see the module docstring), the plate's finite size and the wall's
    # internal inductance (+0.01 %).
    assert dl < 0
    assert abs(dl - dl_image) / inductance < 0.01
    assert abs(dl - dl_image) / inductance < 0.002  # what the model does today


def test_image_method_square_loop():
    side = 0.02
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * side / 2
    sq = polyline(np.column_stack([corners, np.full(4, H)]), A)
    mirrored = polyline(np.column_stack([corners, np.full(4, -H)]), A)
    dl_image = -mutual_inductance(sq, mirrored)
    dz = metal_impedance([sq], [copper_plate(24)], F)
    # Within 1 percentage point of L (the target).
    assert abs(dz[0, 0].imag / OMEGA - dl_image) / self_inductance(sq, F) < 0.01


def test_resistance_against_thick_halfspace(plate_study):
    reference = circular_loop(R, 1e-5, center=(0, 0, H), segments=720)
    dr_ref = thick_halfspace_dr(reference, SIGMA_CU)
    assert dr_ref == pytest.approx(7.77e-4, rel=2e-3)
    # The target: the change of R within 10 %; the 32 x 32 mesh is 2.5 % high.
    assert plate_study[32][1] == pytest.approx(dr_ref, rel=0.10)


def test_mesh_convergence(plate_study):
    cells = sorted(plate_study)
    dl = np.array([plate_study[n][0] for n in cells])
    dr = np.array([plate_study[n][1] for n in cells])
    for values in (dl, dr):
        steps = np.abs(np.diff(values))
        assert np.all(steps[1:] < steps[:-1])  # the differences shrink
        assert np.all(np.diff(values) * np.sign(values[-1] - values[0]) > 0)  # monotone
    assert np.all(dr > 0) and np.all(dl < 0)


def test_loop_basis_obeys_kirchhoff_on_a_box():
    b = box((0.02, 0.01, 0.015), cells=(4, 3, 3))
    c = loop_matrix(b).toarray()
    assert c.shape == (b.n_edges, b.n_edges - b.n_nodes + 1)
    incidence = np.zeros((b.n_nodes, b.n_edges))
    incidence[b.edges[:, 0], np.arange(b.n_edges)] = -1
    incidence[b.edges[:, 1], np.arange(b.n_edges)] = 1
    np.testing.assert_array_equal(incidence @ c, 0)  # every loop current is divergence-free
    assert np.linalg.matrix_rank(c) == c.shape[1]  # independent loops


def test_currents_circulate_round_a_box():
    b = box(0.02, cells=8)
    h = 0.013
    ring = polyline([[-h, -h, 0], [h, -h, 0], [h, h, 0], [-h, h, 0]], 1e-4)
    sol = solve_metal([ring], [b], F)
    current = sol.branch_currents([1.0])[0]
    seg = b.segments
    along_y = seg[:, 1, 1] - seg[:, 0, 1]
    on_face = np.isclose(seg[:, 0, 0], 0.01) & (along_y != 0) & np.isclose(seg[:, 0, 1], 0)
    # The ring runs along +y on the x = +1 cm face; the box carries most of an opposite
    # ampere round its sides (0.89 A: it excludes the flux of the box's cross-section).
    circulating = np.sum(current[on_face] * np.sign(along_y[on_face]))
    assert -1.0 < circulating.real < -0.8
    dz = sol.dz[0, 0, 0]
    assert dz.imag < 0 < dz.real


def test_current_round_a_pipe_needs_the_global_loop():
    pipe = cylinder(0.01, 0.08, 1e-3, cells=(24, 24), conductor="copper")
    assert pipe.n_loops == 24 * 24 + 1
    sol = solve_metal([circular_loop(0.012, 1e-4)], [pipe], F)
    current = sol.branch_currents([1.0])[0]
    column = [k * 24 for k in range(25)]  # the circumferential edges at one angle
    # A coil wound round a long copper pipe: the pipe excludes the flux inside it by an
    # opposite ring current of almost the full ampere, which no cell loop can carry.
    assert current[column].sum().real == pytest.approx(-1.0, abs=0.01)


@pytest.fixture(scope="module")
def two_coils_and_metal():
    tx = circular_loop(0.015, A, center=(0.002, 0, 0.006))
    rx = polyline([[0.01, 0.0, 0.004], [0.02, 0.0, 0.004], [0.02, 0.01, 0.004],
                   [0.01, 0.01, 0.004]], A)
    bodies = [plate(0.05, 0.04, 5e-4, center=(0, 0, 0), cells=(10, 8)),
              box(0.01, center=(0.0, 0.0, -0.012), cells=3, conductor="aluminium")]
    return [tx, rx], bodies


def test_reciprocity_and_passivity(two_coils_and_metal):
    coils, bodies = two_coils_and_metal
    dz = metal_impedance(coils, bodies, F)
    assert dz.shape == (2, 2)
    np.testing.assert_allclose(dz, dz.T, rtol=1e-10)
    assert np.all(np.linalg.eigvalsh(dz.real) >= 0)  # the metal only dissipates
    assert np.all(np.linalg.eigvalsh(-dz.imag) >= 0)  # and only expels flux


def test_moving_coils_and_bodies_together(two_coils_and_metal):
    coils, bodies = two_coils_and_metal
    dz = metal_impedance(coils, bodies, F)
    shift = np.array([0.3, -0.1, 2.0])
    rot = Rotation.from_rotvec([0.3, -0.5, 1.1])
    moved = metal_impedance([c.rotated(rot).translated(shift) for c in coils],
                            [b.rotated(rot).translated(shift) for b in bodies], F)
    np.testing.assert_allclose(moved, dz, rtol=1e-9)


def test_the_bodies_system_is_built_once_and_reused_exactly(monkeypatch, loop):
    import wptskin.em.metal as metal

    monkeypatch.setenv("WPTSKIN_CACHE", "0")  # this process's reuse only (disk: below)
    body = copper_plate(8)
    fresh = [solve_metal([loop.translated((0, dx, 0))], [body], [F, 2 * F])
             for dx in (0.0, 0.004)]
    built = []
    original = metal.branch_inductance
    monkeypatch.setattr(metal, "branch_inductance",
                        lambda *a: built.append(1) or original(*a))
    metal._SYSTEMS.clear()
    for dx, reference in zip((0.0, 0.004), fresh, strict=True):  # coils moved, metal fixed
        again = solve_metal([loop.translated((0, dx, 0))], [body], [F, 2 * F])
        assert np.array_equal(again.dz, reference.dz)
        assert np.array_equal(again.transfer, reference.transfer)
    assert len(built) == 1  # the branch inductances once for both coil positions
    # the factorised solve is the direct one of Z_mm (to rounding)
    system = metal._mesh_system([body], "slab")
    r_b = (surface_impedance(SIGMA_CU, 1.0, 1e-3, F) * system.lengths / system.widths)
    z_mm = 1j * OMEGA * system.l_mm + (system.ct @ np.diag(r_b) @ system.c)
    rhs = np.arange(1.0, 1 + len(z_mm))
    np.testing.assert_allclose(scipy.linalg.lu_solve(system.factor(F), rhs),
                               np.linalg.solve(z_mm, rhs), rtol=1e-10)


@pytest.mark.parametrize("conductors", [("copper", "copper"), ("copper", "stainless")])
def test_a_later_process_reads_the_bodies_matrices_from_disk(monkeypatch, tmp_path, loop,
                                                             conductors):
    """One wall (modes) and two walls (L_mm, factorised per frequency) alike."""
    import wptskin.em.metal as metal

    monkeypatch.setenv("WPTSKIN_CACHE_DIR", str(tmp_path))
    bodies = [plate(0.04, 0.04, 1e-3, center=(0, 0, z), cells=6, conductor=c)
              for z, c in zip((-0.003, -0.006), conductors, strict=True)]
    metal._SYSTEMS.clear()
    first = solve_metal([loop], bodies, [F, 2 * F])  # assembled and written
    assert list(tmp_path.glob("mesh/*/*.npy"))
    built = []
    original = metal.branch_inductance
    monkeypatch.setattr(metal, "branch_inductance",
                        lambda *a: built.append(1) or original(*a))
    metal._SYSTEMS.clear()  # as a new process finds it
    again = solve_metal([loop.translated((0.002, 0, 0))], bodies, [F, 2 * F])
    assert built == []  # nothing assembled: read from the disk
    monkeypatch.setenv("WPTSKIN_CACHE", "0")
    metal._SYSTEMS.clear()
    for disk, solution in ((first, solve_metal([loop], bodies, [F, 2 * F])),
                           (again, solve_metal([loop.translated((0.002, 0, 0))], bodies,
                                               [F, 2 * F]))):
        assert np.array_equal(disk.dz, solution.dz)  # the same bits as without the cache
        assert np.array_equal(disk.transfer, solution.transfer)
    assert len(built) == 1
    metal._SYSTEMS.clear()


def test_one_wall_solved_in_eigenmodes_as_by_direct_factorisation(monkeypatch, loop):
    import wptskin.em.metal as metal

    freqs = np.array([1e5, 1e6, F, 3e7])
    steel = plate(0.04, 0.04, 2e-4, center=(0, 0, 0), cells=7, conductor="stainless")
    bodies = [copper_plate(8), copper_plate(6, side=0.03).translated((0, 0, -0.004))]
    original = metal._MeshSystem.__init__

    def direct(self, *args):  # the LU factorisation per frequency, never the modes
        original(self, *args)
        self.modes = None

    for same in (bodies, [bodies[0], steel.translated((0, 0, -0.01))]):
        metal._SYSTEMS.clear()
        fast = solve_metal([loop], same, freqs)
        assert (metal._mesh_system(same, "slab").modes is not None) == (same is bodies)
        metal._SYSTEMS.clear()
        monkeypatch.setattr(metal._MeshSystem, "__init__", direct)
        slow = solve_metal([loop], same, freqs)
        monkeypatch.undo()
        np.testing.assert_allclose(fast.dz, slow.dz, rtol=1e-10, atol=0)
        np.testing.assert_allclose(fast.transfer, slow.transfer, rtol=0,
                                   atol=1e-10 * np.abs(slow.transfer).max())
    metal._SYSTEMS.clear()


def test_frequencies_and_surface_impedance_models(loop):
    body = plate(0.04, 0.04, 2e-5, center=(0, 0, 0), cells=6, conductor="stainless")
    freqs = np.array([1e6, 6.78e6])
    dz = metal_impedance([loop], [body], freqs)
    assert dz.shape == (2, 1, 1)
    np.testing.assert_allclose(dz[1], metal_impedance([loop], body, 6.78e6), rtol=1e-12)
    # A 20 um stainless foil is 0.12 skin depths thick: the thin-sheet model agrees to
    # 0.2 %, the part the slab adds being the foil's internal reactance omega mu t / 3.
    thin = metal_impedance([loop], [body], freqs, sheet="thin")
    np.testing.assert_allclose(thin, dz, rtol=5e-3)


def test_surface_impedance_limits():
    delta = 1 / np.sqrt(np.pi * F * MU0 * SIGMA_CU)
    thick = surface_impedance(SIGMA_CU, 1.0, 1.0, F, "thick")
    assert thick == pytest.approx((1 + 1j) / (SIGMA_CU * delta), rel=1e-12)
    # coth(x) - 1 = 2 exp(-2 x) for x = 5 (1 + j): 1e-4.
    assert surface_impedance(SIGMA_CU, 1.0, 5 * delta, F) == pytest.approx(thick, rel=1e-4)
    t = delta / 100
    slab = surface_impedance(SIGMA_CU, 1.0, t, F)
    assert slab.real == pytest.approx(1 / (SIGMA_CU * t), rel=1e-8)
    assert slab.imag == pytest.approx(OMEGA * MU0 * t / 3, rel=1e-3)


def test_strip_self_term_is_the_geometric_mean_distance():
    # Two coincident strips of width w are one strip: the self term uses a = 0.2235 w.
    seg = np.array([[[0.0, 0, 0], [0.1, 0, 0]]])
    w = 0.01
    value = branch_inductance(seg, np.array([np.exp(-1.5) * w]))[0, 0]
    # Grover (1946) for a thin strip, l >> w: 2 l [ln(2 l / w) + 1/2 + 0.2235 w / l], with
    # terms in (w / l)^2 neglected (1e-2 here), hence the tolerance.
    exact = 2 * 0.1 * (np.log(2 * 0.1 / w) + 0.5 + 0.2235 * w / 0.1)
    assert value == pytest.approx(exact, rel=1e-3)


@pytest.mark.parametrize(("call", "match"), [
    (lambda c, b: metal_impedance([], b, F), "`coils` must be a non-empty sequence"),
    (lambda c, b: metal_impedance(["x"], b, F), "`coils` must be a non-empty sequence"),
    (lambda c, b: metal_impedance(c, [], F), "`bodies` must be a non-empty sequence"),
    (lambda c, b: metal_impedance(c, [c[0]], F), "`bodies` must be a non-empty sequence"),
    (lambda c, b: metal_impedance(c, b, 0.0), "`frequency` must be positive"),
    (lambda c, b: metal_impedance(c, b, F, sheet="foil"), "`sheet` must be one of"),
    (lambda c, b: solve_metal(c, b, F).branch_currents([1, 2]), "`coil_currents` must be 1"),
])
def test_bad_input(call, match):
    coils = [circular_loop(0.01, 1e-4, center=(0, 0, 0.01))]
    bodies = [plate(0.02, 0.02, 1e-3, cells=2)]
    with pytest.raises(InputError, match=match):
        call(coils, bodies)
