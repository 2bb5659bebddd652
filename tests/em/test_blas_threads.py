"""The multipole cross-section solves run with one BLAS thread, and give the same numbers.

OpenBLAS's default of one thread a core made the many small dense solves of
:mod:`wptskin.em.multipole` many times slower on a busy machine; :func:`loss_forms` limits
BLAS to one thread around them (threadpoolctl). These tests spy on the BLAS thread count
inside every ``numpy.linalg.solve`` of the solves, check that the caller's limit comes
back afterwards (also when nested or held by two threads), and compare the losses against
a reference computed here with the threads left as they are; the same for the half-space
quadrature's products (:mod:`wptskin.em._halfspace_kernel`).
"""

import contextlib
import threading
import types

import numpy as np
import pytest
from scipy import special
from threadpoolctl import threadpool_info, threadpool_limits

from wptskin.em import ac_resistance, multipole
from wptskin.em.multipole import loss_forms, parallel_wire_resistance
from wptskin.geometry import square_spiral
from wptskin.runtime.blas import one_blas_thread

#: Five wires 2.2 radii apart at order 40: 400 complex unknowns a system, large enough
#: for OpenBLAS to split its factorisation between threads when it is allowed to.
RADIUS, SIGMA = 0.25e-3, 5.8e7  # [m], [S/m] (copper)
CENTRES = [[k * 2.2 * RADIUS, 0.0] for k in range(5)]
FREQUENCIES = np.array([1e6, 6.78e6, 13.56e6, 20e6])  # [Hz]


def blas_threads() -> set[int]:
    """The thread counts of the BLAS libraries loaded in this process."""
    return {lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"}


@pytest.fixture
def solve_spy(monkeypatch):
    """Record the BLAS thread counts at each numpy.linalg.solve call."""
    seen = []
    solve = np.linalg.solve

    def spy(a, b):
        seen.append(blas_threads())
        return solve(a, b)

    monkeypatch.setattr(np.linalg, "solve", spy)
    return seen


def forms_of_the_row(order=40):
    """loss_forms of the five-wire row, each wire in turn driven, in a uniform field."""
    z = np.array([complex(*c) for c in CENTRES])
    n = len(z)
    currents = np.eye(n, dtype=complex)
    fields = np.zeros((n, 2), dtype=complex)
    fields[0] = (1.0, 0.5j)
    return loss_forms(z, np.full(n, RADIUS), np.full(n, SIGMA), np.ones(n), FREQUENCIES,
                      currents, fields, order)[0]


def test_solves_run_with_one_blas_thread_and_the_limit_comes_back(solve_spy):
    assert blas_threads(), "no BLAS library found by threadpoolctl"
    with threadpool_limits(2, user_api="blas"):
        outer = blas_threads()   # 2 where the library allows it (one core: 1)
        forms_of_the_row()
        after = blas_threads()
    assert solve_spy, "loss_forms made no numpy.linalg.solve call"
    assert all(seen == {1} for seen in solve_spy), solve_spy
    assert after == outer


def test_ac_resistance_solves_its_new_cross_sections_with_one_blas_thread(solve_spy):
    # a pitch no other test uses, so that its cross-sections are not in the solve cache
    rx = square_spiral("2 cm", 3, "0.6137 mm", RADIUS)
    r = ac_resistance(rx, 6.78e6, "exact")
    assert solve_spy and all(seen == {1} for seen in solve_spy), solve_spy
    assert r > ac_resistance(rx, 6.78e6, "none")  # the proximity effect was added


def test_results_match_a_reference_with_the_threads_unrestricted(monkeypatch, solve_spy):
    limited = forms_of_the_row()
    resistance = parallel_wire_resistance(CENTRES, RADIUS, SIGMA, FREQUENCIES)
    monkeypatch.setattr(multipole, "one_blas_thread", contextlib.nullcontext)
    solve_spy.clear()
    with threadpool_limits(2, user_api="blas"):
        outer = blas_threads()
        reference = forms_of_the_row()
        reference_resistance = parallel_wire_resistance(CENTRES, RADIUS, SIGMA, FREQUENCIES)
    assert solve_spy and all(seen == outer for seen in solve_spy)  # really unrestricted
    # 1e-15: threads may only change the order of the sums in the factorisation (a few
    # ulps); relative to the largest entry, as the forms' off-diagonal entries can cancel
    scale = np.max(np.abs(reference))
    assert np.max(np.abs(limited - reference)) <= 1e-15 * scale
    np.testing.assert_allclose(resistance, reference_resistance, rtol=1e-15, atol=0)
    assert np.all(reference_resistance > 0) and scale > 0


def test_nested_and_concurrent_limits_restore_the_callers_limit():
    # A thread that enters and leaves while this one holds the limit must not lift it
    # (the first to enter sets it, the last to leave restores the caller's), and nested
    # uses leave it in place until the outermost ends
    seen = {}

    def enter_and_leave():
        with one_blas_thread():
            pass

    with threadpool_limits(2, user_api="blas"):
        outer = blas_threads()
        with one_blas_thread():
            with one_blas_thread():
                seen["nested"] = blas_threads()
            seen["inner left"] = blas_threads()
            other = threading.Thread(target=enter_and_leave)
            other.start()
            other.join(10)
            seen["other thread left"] = blas_threads()
        seen["all left"] = blas_threads()
    assert seen == {"nested": {1}, "inner left": {1}, "other thread left": {1},
                    "all left": outer}


def test_halfspace_quadrature_runs_with_one_blas_thread_and_gives_the_same_values(
        monkeypatch):
    # Remainder.direct's products of Bessel tables and weights (hundreds per study)
    import wptskin.em._halfspace_kernel as kernel

    seen = []

    def j0(x):
        seen.append(blas_threads())
        return special.j0(x)

    remainder = kernel.Remainder(2 * np.pi * 6.78e6, np.array([2e-3]), np.array([5.8e7]),
                                 np.array([1.0]), 0.0, rho_max=0.15)
    rho = np.linspace(0.0, 0.15, 3000)  # [m]
    monkeypatch.setattr(kernel, "special", types.SimpleNamespace(j0=j0))
    with threadpool_limits(2, user_api="blas"):
        limited = remainder.direct(rho, 0.02)
        assert seen and all(threads == {1} for threads in seen), seen
        monkeypatch.setattr(kernel, "one_blas_thread", contextlib.nullcontext)
        reference = remainder.direct(rho, 0.02)
    # 1e-15 of the largest value: threads could only reorder the sums of the products
    scale = np.max(np.abs(reference))
    assert scale > 0 and np.max(np.abs(limited - reference)) <= 1e-15 * scale
