"""Coincident coils and out-of-range sizes: a clear InputError, never a raw exception.

Issue 19 point 2: two loops on one circle made the arc kernels divide by zero, and so did
a loop whose wire radius is lost against its radius in double precision.
"""

import numpy as np
import pytest

from tests.em import references as ref
from wptskin.constants import MU0
from wptskin.em import inductance_matrix, mutual_inductance, self_inductance
from wptskin.em.inductance import MIN_WIRE_TO_ARC_RADIUS, SAME_CIRCLE
from wptskin.errors import InputError
from wptskin.geometry import Filament, circular_loop, polyline
from wptskin.geometry.arcs import Arc

R = 0.05
LOOP = circular_loop(R, 1e-3, name="tx")

SHARED = (r"`a` and `b` must not share a stretch of wire \(their mutual inductance diverges\); "
          r"got arc 0 of 'tx' and arc 0 of 'rx' on the same circle \(radius 0\.05 m")


@pytest.mark.parametrize("other", [
    pytest.param(lambda: circular_loop(R, 1e-3, name="rx"), id="identical"),
    pytest.param(lambda: LOOP.translated([0, 0, 0]), id="translated-by-zero"),
    pytest.param(lambda: LOOP.translated([0, 0, 1e-15]), id="coaxial-1e-15-m-apart"),
    pytest.param(lambda: LOOP.translated([1e-15, 0, 0]), id="shifted-in-plane-1e-15-m"),
    pytest.param(lambda: circular_loop(R + 1e-15, 1e-3), id="radius-1e-15-m-larger"),
    pytest.param(lambda: LOOP.rotated(axis=[0, 0, 1], angle=0.3), id="turned-about-its-axis"),
    pytest.param(lambda: LOOP.rotated(axis=[1, 0, 0], angle=np.pi), id="run-the-other-way"),
    pytest.param(lambda: LOOP.translated([0, 0, 0.5 * SAME_CIRCLE * R]), id="within-tolerance"),
])
def test_loops_on_one_circle_are_refused(other):
    b = other()
    b = Filament(b.points, wire_radius=b.wire_radius, arcs=b.arcs, name="rx")
    with pytest.raises(InputError, match=SHARED):
        mutual_inductance(LOOP, b)


def test_coincident_coils_in_a_matrix_are_named_by_index():
    with pytest.raises(InputError, match=r"`filaments\[1\]` and `filaments\[2\]` must not "
                                         r"share a stretch of wire.*arc 0 of 'tx'"):
        inductance_matrix([LOOP.translated([0, 0, 0.1]), LOOP, LOOP.translated([0, 0, 0])])


def test_squares_on_one_path_are_named():
    square = polyline([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], 1e-3, name="sq")
    with pytest.raises(InputError, match="must not share a stretch of wire.*overlapping "
                                         "collinear segments of 'sq' and 'sq'"):
        mutual_inductance(square, square.translated([0, 0, 0]))


def test_just_beyond_the_tolerance_the_loops_are_computed():
    # Two loops 2e-7 R apart are distinct circles: M is finite, and larger than at 1e-5 R
    # (M grows as the loops approach; the quadrature's accuracy this close is issue 19
    # point 3, not checked here).
    near = mutual_inductance(LOOP, LOOP.translated([0, 0, 2 * SAME_CIRCLE * R]))
    far = mutual_inductance(LOOP, LOOP.translated([0, 0, 1e-5 * R]))
    assert np.isfinite(near) and near > far > 0


def half_circle(start, name):
    """A half circle of radius R in the z = 0 plane from angle ``start``, with its arc."""
    n = 16
    phi = start + np.linspace(0, np.pi, n + 1)
    e1 = np.array([np.cos(start), np.sin(start), 0.0])
    e2 = np.array([-np.sin(start), np.cos(start), 0.0])
    arc = Arc(first=0, stop=n, center=np.zeros(3), radius=R, e1=e1, e2=e2, sweep=np.pi)
    return Filament(np.c_[R * np.cos(phi), R * np.sin(phi), 0 * phi], wire_radius=1e-3,
                    closed=False, name=name, arcs=(arc,))


def test_arcs_of_one_circle_that_only_meet_end_to_end_are_computed():
    upper, lower, quarter_on = half_circle(0.0, "upper"), half_circle(np.pi, "lower"), \
        half_circle(0.5 * np.pi, "rx")
    m = mutual_inductance(upper, lower)
    # The two halves meet at both ends (an integrable log singularity): finite, reciprocal.
    assert np.isfinite(m) and m == pytest.approx(mutual_inductance(lower, upper),
                                                  rel=1e-12, abs=0)
    with pytest.raises(InputError, match="arc 0 of 'upper' and arc 0 of 'rx' on the same"):
        mutual_inductance(upper, quarter_on)
    with pytest.raises(InputError, match="arc 0 of 'lower' and arc 0 of 'rx' on the same"):
        mutual_inductance(lower, quarter_on)


def test_a_wire_too_thin_for_its_loop_is_refused_with_the_valid_range():
    huge = circular_loop(1e6, 1e-3)  # 1000 km, 1 mm wire: a^2 is lost against R^2
    message = (r"`f\.wire_radius` must be at least 1e-07 times the radius of each arc of "
               r"'loop' .*; got 0\.001 m for arc 0 of radius 1e\+06 m\.")
    with pytest.raises(InputError, match=message):
        self_inductance(huge)
    with pytest.raises(InputError, match=r"`filaments\[0\]\.wire_radius` must be at least"):
        inductance_matrix([huge])


@pytest.mark.parametrize("r, a_over_r", [
    (1e6, 2 * MIN_WIRE_TO_ARC_RADIUS), (1.0, 1.01 * MIN_WIRE_TO_ARC_RADIUS),
    (1e-6, 1e-3), (1e3, 1e-3), (1e6, 1e-3),
])
def test_in_range_the_loop_is_maxwell_at_separation_a(r, a_over_r):
    # The same statement and tolerance as tests/em/test_inductance.py's closed-form test:
    # the external part is Maxwell's formula for two coaxial circles a apart.
    a = a_over_r * r
    loop = circular_loop(r, a)
    assert self_inductance(loop) - MU0 * 2 * np.pi * r / (8 * np.pi) == pytest.approx(
        ref.maxwell_coaxial_loops(r, r, a), rel=1e-12, abs=0)
