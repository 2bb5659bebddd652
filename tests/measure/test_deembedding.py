"""Series capacitors taken out of either port, or both, and every output saying what L is.

Synthetic two-ports are built analytically,
Z = [[R1 + j w L1 + 1/(j w C1), j w M], [j w M, R2 + j w L2 + 1/(j w C2)]], so a series
R-L-C is the exact model of each port and the fitted C, L and k come back to the
rounding of a least-squares solve (found 1e-15 for C, 1e-13 for L and k; rtol 1e-9
leaves room for other BLAS builds and band sizes). The real coil pair is the shipped
measurements/wpt-tools_sample.s2p.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from wptskin.errors import WptskinWarning
from wptskin.iotools import read_touchstone
from wptskin.measure.extract import at_frequency, one_port, two_port
from wptskin.measure.impedance_data import zero_crossings
from wptskin.measure.resonance import inductance_note, series_resonance
from wptskin.measure.results import EFFECTIVE_INDUCTANCE

# Two coils tuned far from 6.78 MHz, one below it and one above: the detection must
# search the whole measured band (1-15 MHz), not only the design frequency's.
L1, L2, K, R1, R2 = 3.0e-6, 1.6e-6, 0.05, 0.8, 0.4
M = K * math.sqrt(L1 * L2)
F1, F2 = 4.1e6, 11.3e6
C1 = 1 / ((2 * math.pi * F1)**2 * L1)
C2 = 1 / ((2 * math.pi * F2)**2 * L2)
F = np.linspace(1e6, 15e6, 561)
W = 2 * np.pi * F


def _pair(caps=(C1, C2)):
    """Z (F, 2, 2) [ohm] of the two coils, each with its series capacitor (None: none)."""
    z = np.empty((F.size, 2, 2), dtype=complex)
    z[:, 0, 0] = R1 + 1j * W * L1
    z[:, 1, 1] = R2 + 1j * W * L2
    z[:, 0, 1] = z[:, 1, 0] = 1j * W * M
    for i, c in enumerate(caps):
        if c is not None:
            z[:, i, i] += 1 / (1j * W * c)
    return z


def _one(z):
    """Frequency (F,) [Hz] and Z (F, 1, 1) [ohm] of a one-port with impedance ``z`` (F,)."""
    return F, np.asarray(z).reshape(-1, 1, 1)


@pytest.fixture(scope="module")
def real(root):
    with pytest.warns(WptskinWarning):  # the file is slightly non-passive, non-reciprocal
        return read_touchstone(root / "measurements" / "wpt-tools_sample.s2p")


# ---------------------------------------------------------------- synthetic


@pytest.mark.parametrize("setting", ["auto", "fit", ("fit", "auto")])
def test_both_capacitors_recovered_far_from_the_design_frequency(setting):
    res = two_port(F, _pair(), capacitance=setting)
    assert res.capacitance == pytest.approx((C1, C2), rel=1e-9, abs=0)
    assert [f.resonance for f in res.capacitance_fit] == pytest.approx([F1, F2], rel=1e-9)
    np.testing.assert_allclose(res.l1, L1, rtol=1e-9)
    np.testing.assert_allclose(res.l2, L2, rtol=1e-9)
    np.testing.assert_allclose(res.coupling, K, rtol=1e-9)
    np.testing.assert_allclose(res.q1, W * L1 / R1, rtol=1e-9)
    np.testing.assert_allclose(res.q2, W * L2 / R2, rtol=1e-9)
    c1, c2 = (f"{c * 1e12:.4g} pF" for c in (C1, C2))
    assert res.inductance_notes == (f"coil L, series C of {c1} fitted out",
                                    f"coil L, series C of {c2} fitted out")


def test_one_side_only():
    res = two_port(F, _pair((None, C2)), capacitance="auto")
    assert res.capacitance[0] is None and res.capacitance_fit[0] is None
    assert res.capacitance[1] == pytest.approx(C2, rel=1e-9, abs=0)
    # port 1 is left as measured: Im Z11 / omega, which here is the coil's L exactly
    np.testing.assert_allclose(res.l1, L1, rtol=1e-14)
    np.testing.assert_allclose(res.l2, L2, rtol=1e-9)
    np.testing.assert_allclose(res.coupling, K, rtol=1e-9)
    assert res.inductance_notes[0] == EFFECTIVE_INDUCTANCE
    assert res.inductance_notes[1].startswith("coil L, series C of")
    # the same with port 1 named "none", and with port 2's value given (exact: no fit)
    same = two_port(F, _pair((None, C2)), capacitance=("none", "fit"))
    assert same.capacitance == res.capacitance
    given = two_port(F, _pair((None, C2)), capacitance=(None, f"{C2 * 1e12!r} pF"))
    assert given.capacitance[1] == pytest.approx(C2, rel=1e-15, abs=0)
    np.testing.assert_allclose(given.l2, L2, rtol=1e-12)
    assert given.capacitance_fit == (None, None)
    assert given.inductance_notes[1] == inductance_note(C2, fitted=False)
    assert "(given)" in given.inductance_notes[1]
    # without taking C2 out, L2 is the effective one, negative below F2
    raw = two_port(F, _pair((None, C2)))
    assert raw.inductance_notes == (EFFECTIVE_INDUCTANCE,) * 2
    assert raw.l2[0] < 0 < raw.l2[-1]


def test_efficiency_does_not_depend_on_the_series_capacitors():
    # chi = |Z21|^2 / (R11 R22 - R21^2) has no X11, X22 in it: a series capacitor moves
    # only the optimal load's reactance, never the maximum efficiency
    bare = two_port(F, _pair((None, None)))
    chi = (W * M)**2 / (R1 * R2)
    np.testing.assert_allclose(bare.efficiency, chi / (1 + np.sqrt(1 + chi))**2, rtol=1e-12)
    tuned = _pair()
    for setting in (None, "auto", ("auto", "none"), (C1, "fit"), ("1 nF", "1 nF")):
        res = two_port(F, tuned, capacitance=setting)
        np.testing.assert_allclose(res.efficiency, bare.efficiency, rtol=1e-12)
        np.testing.assert_allclose(res.load.real, bare.load.real, rtol=1e-12)
        np.testing.assert_allclose(res.load.imag, bare.load.imag + 1 / (W * C2),
                                   rtol=1e-10)  # X_load = -X22 (no mutual R)


def test_series_resonance_needs_a_series_rlc():
    # a 3 uH coil whose self-capacitance resonates it at fp, tuned by a series C to
    # 6.78 MHz: the rising crossing is a series resonance, but with fp close above it a
    # series R-L-C no longer describes the window (rms residual / rms X, found 0.5 %,
    # 3.3 %, 7.5 %, 9.5 % for fp = 30, 12, 8, 7.2 MHz)
    ell, r = 3e-6, 0.5
    cs = 1 / ((2 * np.pi * 6.78e6)**2 * ell)
    found = {}
    for fp in (30e6, 12e6, 8e6, 7.2e6):
        cp = 1 / ((2 * np.pi * fp)**2 * ell)
        z = 1 / (1 / (r + 1j * W * ell) + 1j * W * cp) + 1 / (1j * W * cs)
        assert zero_crossings(F, z.imag, "rising").size == 1
        found[fp] = series_resonance(*_one(z))
    assert found[30e6] is not None and found[12e6] is not None
    assert found[30e6].capacitance == pytest.approx(cs, rel=0.06)  # L_eff rises with f
    assert found[8e6] is None and found[7.2e6] is None
    z = 1 / (1 / (r + 1j * W * ell) + 1j * W * cp) + 1 / (1j * W * cs)
    assert series_resonance(*_one(z), tolerance=0.2) is not None
    # a coil with only its self-resonance (X falls through zero there): no series one
    coil = 1 / (1 / (r + 1j * W * ell) + 1j * W / ((2 * np.pi * 9e6)**2 * ell))
    assert zero_crossings(F, coil.imag, "falling").size == 1
    assert series_resonance(*_one(coil)) is None
    assert series_resonance(*_one(r + 1j * W * ell)) is None  # no crossing at all
    # a band: fitted if a rising crossing lies in it
    tuned = r + 1j * (W * ell - 1 / (W * cs))
    assert series_resonance(*_one(tuned), window=(6e6, 7.5e6)).capacitance == pytest.approx(
        cs, rel=1e-9)
    assert series_resonance(*_one(tuned), window=(8e6, 9e6)) is None


def test_zero_crossings_by_direction():
    f = np.array([1.0, 3.0, 5.0])
    x = np.array([-3.0, 5.0 / 3.0, -1.0])  # f - 4/f up through 2, then down
    assert zero_crossings(f, x, "rising") == pytest.approx([2.0], rel=1e-15)
    assert zero_crossings(f, x, "falling").size == 1
    assert zero_crossings(f, x).size == 2
    # exact zeros take the direction of the sign change around them; a touch has none
    assert zero_crossings(f, [-1.0, 0.0, 1.0], "rising").tolist() == [3.0]
    assert zero_crossings(f, [1.0, 0.0, -1.0], "falling").tolist() == [3.0]
    assert zero_crossings(f, [1.0, 0.0, 1.0], "rising").size == 0
    assert zero_crossings(f, [1.0, 0.0, 1.0], "falling").size == 0
    assert zero_crossings(f, [1.0, 0.0, 1.0]).tolist() == [3.0]


def test_one_port_takes_a_series_capacitor_out():
    z = R1 + 1j * (W * L1 - 1 / (W * C1))
    res = one_port(*_one(z), capacitance="auto")
    assert res.capacitance == pytest.approx(C1, rel=1e-9, abs=0)
    np.testing.assert_allclose(res.inductance, L1, rtol=1e-9)
    np.testing.assert_allclose(res.quality_factor, W * L1 / R1, rtol=1e-9)
    np.testing.assert_allclose(res.impedance, z, rtol=0)  # Z stays as measured
    assert res.inductance_notes == (inductance_note(res.capacitance),)
    raw = one_port(*_one(z))
    assert raw.capacitance is None and raw.inductance_notes == (EFFECTIVE_INDUCTANCE,)
    assert one_port(*_one(R1 + 1j * W * L1), capacitance="auto").capacitance is None


def test_the_design_point_says_what_each_l_is():
    res = two_port(F, _pair((None, C2)), capacitance="auto")
    point = at_frequency(res, 6.78e6)
    assert point.inductance_notes == res.inductance_notes
    assert point.capacitance == res.capacitance
    assert point["l2"] == pytest.approx(L2, rel=1e-9)
    single = at_frequency(one_port(*_one(R1 + 1j * W * L1)), 6.78e6)
    assert single.inductance_notes == (EFFECTIVE_INDUCTANCE,)
    assert single.capacitance == (None,)


def test_inductance_note_units():
    assert inductance_note(91.45e-12) == "coil L, series C of 91.45 pF fitted out"
    assert inductance_note(1.5e-6, fitted=False) == ("coil L, series C of 1.5 uF (given) "
                                                     "taken out")
    assert inductance_note(948e-12, forced=True).startswith(
        "L with a series C of 948 pF forced out")


# ---------------------------------------------------------------- the real pair


def test_real_port_1_has_no_series_resonance_but_a_self_resonance(real):
    res = two_port(real.frequency, real.network.z, capacitance="auto")
    x11 = res.z11.imag
    # Im Z11 > 0 from 1 to 15 MHz: no series capacitor resonates port 1 in the band
    assert (x11 > 0).all() and zero_crossings(res.frequency, x11, "rising").size == 0
    assert res.capacitance[0] is None and res.inductance_notes[0] == EFFECTIVE_INDUCTANCE
    # port 2: the RX's series resonance (the manifest: tuned near 6.78 MHz)
    assert res.capacitance[1] == pytest.approx(91.45e-12, rel=1e-3)
    assert res.capacitance_fit[1].resonance == pytest.approx(6.778e6, rel=1e-3)
    # what port 1 is instead: a coil with a parallel self-capacitance,
    # L_eff = L0 / (1 - (f / f_sr)^2), so 1 / L_eff is a line in f^2 (found to 0.45 % rms
    # over the whole band: L0 3.13 uH, f_sr 18.1 MHz), where a series C would add
    # -1 / (omega^2 C) and make L_eff fall steeply at low frequency
    w = 2 * np.pi * res.frequency
    inverse = w / x11
    slope, intercept = np.polyfit(res.frequency**2, inverse, 1)
    rms = np.sqrt(np.mean((np.polyval([slope, intercept], res.frequency**2) / inverse - 1)**2))
    assert rms < 0.005
    assert 1 / intercept == pytest.approx(3.13e-6, rel=5e-3)
    assert np.sqrt(-intercept / slope) == pytest.approx(18.1e6, rel=1e-2)


def test_real_port_1_forced_fit_is_the_948_pf_and_is_flagged(real):
    # Fitting a series R-L-C to port 1 anyway over 6.1-7.5 MHz (as a pair-of-series-
    # resonators reading does) gives the "about 948 pF", but that model
    # resonates at 2.5 MHz, where the measured Im Z11 is +50 ohm: a warning says so and
    # the note calls L1 a fit parameter
    with pytest.warns(WptskinWarning, match=r"port 1: .* resonates at 2\.5\d+e\+06 Hz, "
                      r"where the measured Im Z is \+50"):
        both = two_port(real.frequency, real.network.z, capacitance="fit", fit_near=6.78e6)
    one = two_port(real.frequency, real.network.z, capacitance=(None, "auto"))
    assert both.capacitance[0] == pytest.approx(948e-12, rel=5e-3)
    assert both.capacitance[1] == one.capacitance[1]
    assert both.inductance_notes[0].startswith("L with a series C of 945.8 pF forced out")
    # L1 moves by exactly 1 / (omega^2 C1), k by sqrt(L1 / L1'), Q1 by L1' / L1
    w = 2 * np.pi * both.frequency
    np.testing.assert_allclose(both.l1 - one.l1, 1 / (w**2 * both.capacitance[0]),
                               rtol=1e-10)
    np.testing.assert_allclose(both.coupling, one.coupling * np.sqrt(one.l1 / both.l1),
                               rtol=1e-12)
    np.testing.assert_allclose(both.q1, one.q1 * both.l1 / one.l1, rtol=1e-12)
    # the efficiency does not move at all (the same numbers, NaN where masked)
    np.testing.assert_array_equal(both.efficiency, one.efficiency)
    np.testing.assert_array_equal(two_port(real.frequency, real.network.z).efficiency,
                                  one.efficiency)
    p_both, p_one = at_frequency(both, 6.78e6), at_frequency(one, 6.78e6)
    assert p_both["efficiency"] == p_one["efficiency"] == pytest.approx(0.4300, abs=5e-4)
    assert p_both["l1"] == pytest.approx(4.216e-6, rel=1e-3)
    assert abs(p_both["coupling"]) == pytest.approx(0.02028, rel=1e-3)
    assert p_both["q1"] == pytest.approx(79.3, rel=1e-3)
    assert p_both["l2"] == p_one["l2"] == pytest.approx(6.014e-6, rel=1e-3)


def test_real_port_1_fit_without_fit_near_is_an_error(real):
    from wptskin.errors import InputError

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputError, match=r"`capacitance\[0\]` must be 'fit' only at a "
                           r"port with a series resonance .* got port 1, which has none in "
                           r"1e\+06-1\.5e\+07 Hz"):
            two_port(real.frequency, real.network.z, capacitance=("fit", "auto"))
