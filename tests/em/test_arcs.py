"""Arc kernels: Carlson integrals, true-curve integration against polygons and circles."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import special

from wptskin.constants import MU0
from wptskin.em import mutual_inductance, self_inductance
from wptskin.em._arcs import carlson_rd, carlson_rf
from wptskin.geometry import Filament, circular_loop, polyline, rectangular_helix
from wptskin.geometry.arcs import Arc


@pytest.mark.parametrize("x, y, z", [(0.5, 1.2, 2.0), (0.0, 0.3, 1.0), (1e-12, 1.0, 1.0),
                                     (0.2, 0.2, 0.2), (3.0, 1e-9, 1.0), (0.0, 1e-14, 1.0)])
def test_carlson_against_scipy(x, y, z):
    # Duplication to tolerances 0.0025 (RF) and 0.0015 (RD): errors below 1e-15.
    assert carlson_rf(x, y, z) == pytest.approx(special.elliprf(x, y, z), rel=1e-14, abs=0)
    assert carlson_rd(x, y, z) == pytest.approx(special.elliprd(x, y, z), rel=1e-14, abs=0)


def arc_filament(radius, sweep, n, wire=1e-5, center=(0.0, 0.0, 0.0), with_arc=True):
    phi = np.linspace(0, sweep, n + 1)
    pts = np.column_stack([radius * np.cos(phi), radius * np.sin(phi), 0 * phi]) + center
    arcs = (Arc(first=0, stop=n, center=np.array(center), radius=radius, e1=[1, 0, 0],
                e2=[0, 1, 0], sweep=sweep),) if with_arc else ()
    return Filament(pts, wire_radius=wire, closed=False, arcs=arcs)


def test_partial_arc_is_the_limit_of_its_polygons():
    # A 120 degree arc against a straight wire and a parallel arc: the inscribed polygons
    # converge like n^-2 towards the value on the true curve (Richardson: M_n + (M_n -
    # M_{n/2})/3 removes the leading term).
    other = polyline([[-0.02, 0.03, 0.005], [0.03, 0.01, 0.004]], 1e-4, closed=False)
    true = mutual_inductance(arc_filament(0.02, 2.1, 8), other)
    m1 = mutual_inductance(arc_filament(0.02, 2.1, 256, with_arc=False), other)
    m2 = mutual_inductance(arc_filament(0.02, 2.1, 512, with_arc=False), other)
    assert m2 + (m2 - m1) / 3 == pytest.approx(true, rel=1e-8, abs=0)
    twin = arc_filament(0.015, 2.1, 8, center=(0.001, 0.0, 0.004))
    p1 = mutual_inductance(arc_filament(0.02, 2.1, 256, with_arc=False),
                           arc_filament(0.015, 2.1, 256, center=(0.001, 0, 0.004),
                                        with_arc=False))
    p2 = mutual_inductance(arc_filament(0.02, 2.1, 512, with_arc=False),
                           arc_filament(0.015, 2.1, 512, center=(0.001, 0, 0.004),
                                        with_arc=False))
    assert p2 + (p2 - p1) / 3 == pytest.approx(
        mutual_inductance(arc_filament(0.02, 2.1, 8), twin), rel=1e-7, abs=0)


def test_arc_self_inductance_is_the_limit_of_its_polygons():
    a = 2e-4
    true = self_inductance(arc_filament(0.03, 4.0, 16, wire=a))
    l1 = self_inductance(arc_filament(0.03, 4.0, 128, wire=a, with_arc=False))
    l2 = self_inductance(arc_filament(0.03, 4.0, 256, wire=a, with_arc=False))
    # Richardson-extrapolated polygons: the leftover is O(n^-4) and the O((a/l)^2) of the
    # shortest polygon segments, about 1e-6.
    assert l2 + (l2 - l1) / 3 == pytest.approx(true, rel=2e-6, abs=0)


def test_rounded_corners_are_recorded_and_integrated():
    tx = rectangular_helix("20 cm", "4 cm", 2, "3 mm", "1 mm", corner_radius="5 mm")
    assert len(tx.arcs) == 8
    for arc in tx.arcs:
        ends = tx.segments[arc.first:arc.stop].reshape(-1, 3)
        np.testing.assert_allclose(np.linalg.norm(ends - arc.center, axis=1), arc.radius,
                                   rtol=1e-12)
    sharp = rectangular_helix("20 cm", "4 cm", 2, "3 mm", "1 mm")
    # Rounding 5 mm corners of a 20 x 4 cm coil lowers L a little, by well under 5 %.
    ratio = self_inductance(tx) / self_inductance(sharp)
    assert 0.95 < ratio < 1.0


def test_transforms_move_the_arcs():
    loop = arc_filament(0.02, 2 * np.pi - 0.5, 16)
    moved = loop.rotated(axis=[1, 1, 0], angle=0.7).translated([0.1, -0.2, 0.3])
    other = polyline([[0.1, 0.0, 0.35], [0.12, 0.02, 0.3]], 1e-4, closed=False)
    back = other.translated([-0.1, 0.2, -0.3]).rotated(axis=[1, 1, 0], angle=-0.7)
    assert mutual_inductance(moved, other) == pytest.approx(mutual_inductance(loop, back),
                                                            rel=1e-12, abs=0)
    assert MU0 > 0  # the constant the kernels use is the SI one


def test_bad_arcs():
    with pytest.raises(Exception, match="`arcs` must be Arc objects over increasing"):
        Filament([[0, 0, 0], [1, 0, 0], [1, 1, 0]], wire_radius=1e-3, closed=False,
                 arcs=(Arc(first=0, stop=5, center=[0, 0, 0], radius=1.0, e1=[1, 0, 0],
                           e2=[0, 1, 0], sweep=1.0),))
    with pytest.raises(Exception, match="`arc` must have orthonormal e1, e2"):
        Arc(first=0, stop=1, center=[0, 0, 0], radius=1.0, e1=[1, 0, 0], e2=[1, 0, 0], sweep=1.0)


def test_rounded_corner_polygons_converge_to_the_arcs():
    from wptskin.geometry import windings

    def inductances(sagitta):
        old = windings.CORNER_SAGITTA
        windings.CORNER_SAGITTA = sagitta
        try:
            coil = rectangular_helix("20 cm", "4 cm", 1, "3 mm", "0.1 mm", corner_radius="8 mm")
        finally:
            windings.CORNER_SAGITTA = old
        plain = Filament(coil.points, wire_radius=coil.wire_radius, closed=False)
        return self_inductance(plain), self_inductance(coil)

    errors = []
    for sagitta in (1 / 8, 1 / 32, 1 / 128):
        polygon, with_arcs = inductances(sagitta)
        errors.append(polygon / with_arcs - 1)
    # Each quartering of the chord sagitta halves the chords: the polygon's error falls
    # about fourfold (second order), towards the value on the true arcs.
    assert errors[0] / errors[1] == pytest.approx(4, rel=0.15)
    assert errors[1] / errors[2] == pytest.approx(4, rel=0.15)
    assert abs(errors[2]) < 1e-5


coord = st.floats(-0.05, 0.05, allow_nan=False, allow_infinity=False)


@settings(max_examples=40, deadline=None)
@given(st.tuples(coord, coord, coord), st.tuples(coord, coord, coord),
       st.floats(0.005, 0.03), st.floats(0.005, 0.03), st.tuples(coord, coord, coord))
def test_loop_reciprocity_and_rigid_motion(centre, normal, r1, r2, shift):
    normal = np.array(normal) + [0, 0, 0.06]  # never zero
    a = circular_loop(r1, 1e-5)
    b = circular_loop(r2, 1e-5, center=np.array(centre) + [0, 0, 0.07], normal=normal)
    m = mutual_inductance(a, b)
    # Reciprocity and invariance hold to the quadrature tolerance (1e-13 of the integral
    # of |integrand|), i.e. well within 1e-10 of M or 1e-21 H when M nearly vanishes.
    assert mutual_inductance(b, a) == pytest.approx(m, rel=1e-10, abs=1e-21)
    turn = {"axis": [0.3, -0.5, 0.8], "angle": 1.1}
    moved = mutual_inductance(a.rotated(**turn).translated(shift),
                              b.rotated(**turn).translated(shift))
    assert moved == pytest.approx(m, rel=1e-10, abs=1e-21)
    scaled = mutual_inductance(circular_loop(2 * r1, 1e-5),
                               circular_loop(2 * r2, 1e-5, center=2 * (np.array(centre)
                                                                      + [0, 0, 0.07]),
                                             normal=normal))
    assert scaled == pytest.approx(2 * m, rel=1e-10, abs=1e-21)
