import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wptskin.circuit.tuning import (
    E_SERIES,
    ISM_BAND,
    TOPOLOGIES,
    band_check,
    compensate,
    e_series,
    parallel_capacitance,
    round_to_e_series,
    series_capacitance,
    topology_capacitances,
)
from wptskin.circuit.twoport import Compensation, detuning_cost, input_impedance
from wptskin.errors import InputError, WptskinWarning

F = 6.78e6
W = 2 * np.pi * F
L1, R1, L2, R2, M = 2.5e-6, 1.5, 2.1e-6, 0.7, 0.17e-6

# IEC 60063 E96, as printed in the standard (three significant digits).
IEC_E96 = [
    100, 102, 105, 107, 110, 113, 115, 118, 121, 124, 127, 130, 133, 137, 140, 143,
    147, 150, 154, 158, 162, 165, 169, 174, 178, 182, 187, 191, 196, 200, 205, 210,
    215, 221, 226, 232, 237, 243, 249, 255, 261, 267, 274, 280, 287, 294, 301, 309,
    316, 324, 332, 340, 348, 357, 365, 374, 383, 392, 402, 412, 422, 432, 442, 453,
    464, 475, 487, 499, 511, 523, 536, 549, 562, 576, 590, 604, 619, 634, 649, 665,
    681, 698, 715, 732, 750, 768, 787, 806, 825, 845, 866, 887, 909, 931, 953, 976,
]
IEC_E24 = [1.0, 1.1, 1.2, 1.3, 1.5, 1.6, 1.8, 2.0, 2.2, 2.4, 2.7, 3.0,
           3.3, 3.6, 3.9, 4.3, 4.7, 5.1, 5.6, 6.2, 6.8, 7.5, 8.2, 9.1]


def coils(l1=L1, r1=R1, l2=L2, r2=R2, m=M):
    return np.diag([r1, r2]) + 1j * W * np.array([[l1, m], [m, l2]])


# --- resonance formulas ---------------------------------------------------------------------

def test_series_capacitance_hand_calculation():
    # C = 1 / ((2 pi 6.78e6)^2 2.5e-6) = 220.4 pF.
    expected = 1 / ((2 * np.pi * 6.78e6) ** 2 * 2.5e-6)
    assert series_capacitance(2.5e-6, 6.78e6) == pytest.approx(expected, rel=1e-15, abs=0)
    assert series_capacitance(2.5e-6, 6.78e6) == pytest.approx(220.4e-12, abs=0.05e-12)
    assert series_capacitance("2.5 uH", "6.78 MHz") == pytest.approx(expected, rel=1e-15,
                                                                     abs=0)
    assert series_capacitance([2.5e-6, 2.1e-6], F) == pytest.approx(
        [expected, expected * 2.5 / 2.1], rel=1e-14, abs=0)


def test_parallel_capacitance_makes_the_tank_real():
    # Lossless: the same as the series value. Lossy: Y = j w C + 1 / (R + j w L) is real.
    assert parallel_capacitance(L1, F) == pytest.approx(series_capacitance(L1, F), rel=1e-15,
                                                        abs=0)
    c = parallel_capacitance(L1, F, resistance=R1)
    admittance = 1j * W * c + 1 / (R1 + 1j * W * L1)
    assert abs(admittance.imag) < 1e-13 * abs(admittance)
    assert c < series_capacitance(L1, F)


def test_topology_formulas_by_hand():
    # The closed forms of Wang, Covic & Stielau (2004), lossless coils, evaluated here.
    r_load = 10.0
    lp = L1 - M**2 / L2
    expected = {
        "SS": 1 / (W**2 * L1),
        "SP": 1 / (W**2 * lp),
        "PS": L1 / ((W * L1) ** 2 + (W**2 * M**2 / r_load) ** 2),
        "PP": lp / ((M**2 * r_load / L2**2) ** 2 + (W * lp) ** 2),
    }
    for topology, c_tx in expected.items():
        pair = topology_capacitances(L1, L2, M, F, topology, load_resistance=r_load)
        assert pair.tx == pytest.approx(c_tx, rel=1e-14, abs=0), topology
        assert pair.rx == pytest.approx(1 / (W**2 * L2), rel=1e-14, abs=0), topology
    # The sign of M does not matter.
    assert topology_capacitances(L1, L2, -M, F, "PP", 10.0) == topology_capacitances(
        L1, L2, M, F, "PP", 10.0)


def test_topology_capacitances_takes_the_old_keyword_mutual_with_a_warning():
    new = topology_capacitances(L1, L2, mutual_inductance=M, frequency=F, topology="PP",
                                load_resistance=10.0)
    with pytest.warns(DeprecationWarning) as caught:
        old = topology_capacitances(L1, L2, mutual=M, frequency=F, topology="PP",
                                    load_resistance=10.0)
    assert old == new
    assert [str(w.message) for w in caught] == [
        "`topology_capacitances(mutual=...)` is deprecated; use `mutual_inductance=...`"]
    assert caught[0].filename == __file__
    with pytest.raises(TypeError, match="got both `mutual_inductance` and its deprecated"):
        topology_capacitances(L1, L2, mutual=M, mutual_inductance=M, frequency=F,
                              topology="SS")


@pytest.mark.parametrize("topology", TOPOLOGIES)
def test_input_impedance_is_real_at_resonance_for_lossless_coils(topology):
    # Wang et al.'s formulas assume lossless coils; then Z_in is real to rounding.
    z = coils(r1=0.0, r2=0.0)
    tx, rx = compensate(z, F, topology, load_resistance=10.0)
    zin = input_impedance(z, F, 10.0, tx, rx)
    assert abs(zin.imag) < 1e-10 * abs(zin)
    assert zin.real > 0


@pytest.mark.parametrize("topology", ["SS", "SP"])
def test_ss_and_sp_are_load_independent(topology):
    z = coils(r1=0.0, r2=0.0)
    tx, rx = compensate(z, F, topology)
    zin = input_impedance(z, F, np.array([0.5, 5.0, 50.0, 500.0]), tx, rx)
    assert np.all(np.abs(zin.imag) < 1e-10 * np.abs(zin))


@pytest.mark.parametrize("topology", ["PS", "PP"])
def test_ps_and_pp_depend_on_the_load(topology):
    z = coils(r1=0.0, r2=0.0)
    tx, rx = compensate(z, F, topology, load_resistance=10.0)
    assert abs(np.angle(input_impedance(z, F, 50.0, tx, rx))) > 1e-3


def test_lossy_coils():
    # SS stays exact with coil resistances; SP keeps a small phase, below R2 / (w L2)
    # = 0.008 rad here; PS, whose parallel primary also sees R1 and R2, is far off at a
    # low load (the numbers quoted in the docstring of topology_capacitances).
    z = coils()
    zin = input_impedance(z, F, 10.0, *compensate(z, F, "SS"))
    assert abs(zin.imag) < 1e-12 * abs(zin)
    for r_load in [1.0, 10.0, 100.0]:
        zin = input_impedance(z, F, r_load, *compensate(z, F, "SP"))
        assert 1e-5 < abs(np.angle(zin)) < R2 / (W * L2)
    zin = input_impedance(z, F, 1.0, *compensate(z, F, "PS", load_resistance=1.0))
    assert np.angle(zin) == pytest.approx(0.38, abs=0.005)


def test_compensate_reads_the_inductances_from_z():
    tx, rx = compensate(coils(), F, "SP")
    assert (tx.topology, rx.topology) == ("series", "parallel")
    assert tx.capacitance == pytest.approx(1 / (W**2 * (L1 - M**2 / L2)), rel=1e-14, abs=0)
    assert rx.capacitance == pytest.approx(1 / (W**2 * L2), rel=1e-14, abs=0)
    # Vectorised over a stack of coils.
    stack = np.stack([coils(l1=L1), coils(l1=1.1 * L1)])
    tx, _ = compensate(stack, F, "SS")
    assert tx.capacitance == pytest.approx([1 / (W**2 * L1), 1 / (W**2 * 1.1 * L1)],
                                           rel=1e-14, abs=0)


def test_bad_tuning_inputs():
    with pytest.raises(InputError, match=r"`inductance` must be finite and positive \[H\]"):
        series_capacitance(-1e-6, F)
    with pytest.raises(InputError, match=r"`frequency` must be finite and positive \[Hz\]"):
        series_capacitance(1e-6, 0.0)
    with pytest.raises(InputError, match=r"`resistance` must be finite and non-negative"):
        parallel_capacitance(1e-6, F, resistance=-1.0)
    with pytest.raises(InputError, match=r"`topology` must be one of 'SS', 'SP', 'PS', 'PP'"):
        topology_capacitances(L1, L2, M, F, "LCC")
    with pytest.raises(InputError, match=r"`load_resistance` must be given for the PS"):
        topology_capacitances(L1, L2, M, F, "PS")
    with pytest.raises(InputError,
                       match=r"`mutual_inductance` must be finite with M\^2 < l_tx l_rx"):
        topology_capacitances(L1, L2, 1.001 * np.sqrt(L1 * L2), F, "SS")
    with pytest.raises(InputError, match=r"`mutual_inductance` must be finite \[H\]; got nan"):
        topology_capacitances(L1, L2, np.nan, F, "SS")
    with pytest.raises(InputError, match="`mutual_inductance` must be an inductance"):
        topology_capacitances(L1, L2, "0.17 pF", F, "SS")
    with pytest.raises(InputError, match=r"`load_resistance` must be finite and positive"):
        topology_capacitances(L1, L2, M, F, "PP", load_resistance=0.0)
    with pytest.raises(InputError, match=r"`z` must have shape"):
        compensate(np.eye(3), F, "SS")


# --- E series -------------------------------------------------------------------------------

def test_e_series_tables():
    counts = {name: len(e_series(name)) for name in E_SERIES}
    assert counts == {"E6": 6, "E12": 12, "E24": 24, "E48": 48, "E96": 96}
    assert e_series("E24").tolist() == IEC_E24
    assert e_series("E12").tolist() == [1.0, 1.2, 1.5, 1.8, 2.2, 2.7, 3.3, 3.9, 4.7, 5.6,
                                        6.8, 8.2]
    assert e_series("E6").tolist() == [1.0, 1.5, 2.2, 3.3, 4.7, 6.8]
    assert e_series("E96").tolist() == [v / 100 for v in IEC_E96]
    assert e_series("E48").tolist() == [v / 100 for v in IEC_E96[::2]]
    # E24 is not the rounded geometric series at these eight entries.
    geometric = np.round(10 ** (np.arange(24) / 24), 1)
    differs = e_series("E24")[e_series("E24") != geometric].tolist()
    assert differs == [2.7, 3.0, 3.3, 3.6, 3.9, 4.3, 4.7, 8.2]


def test_rounding_examples():
    # 220.4 pF (2.5 uH at 6.78 MHz): 220 pF in E6/E12/E24, 221 pF in E96, 215 pF in E48.
    c = series_capacitance(L1, F)
    for name, expected in [("E6", 220e-12), ("E12", 220e-12), ("E24", 220e-12),
                           ("E48", 215e-12), ("E96", 221e-12)]:
        assert round_to_e_series(c, name).value == expected, name
    r = round_to_e_series(c, "E24")
    assert r.relative_error == pytest.approx(220e-12 / c - 1, rel=1e-12, abs=0)
    assert r.relative_frequency_shift == pytest.approx(np.sqrt(c / 220e-12) - 1, rel=1e-12,
                                                       abs=0)
    # Across decade edges and at standard values.
    assert round_to_e_series(96e-12, "E24").value == 100e-12
    assert round_to_e_series(0.99999e-10, "E24").value == 1e-10
    assert round_to_e_series(1.04e-9, "E24").value == 1e-9
    assert round_to_e_series(9.4e-9, "E24").value == 9.1e-9
    assert round_to_e_series(4.7e-12, "E6").value == 4.7e-12
    # Nearest in value: 2.55 pF sits between 2.4 and 2.7, nearer 2.4 (0.15 vs 0.15+).
    assert round_to_e_series(2.54e-12, "E24").value == 2.4e-12
    # Arrays keep their shape; units are accepted.
    values = round_to_e_series([[100e-12, 235e-12], [1.5e-9, 33e-9]], "E12").value
    assert values.tolist() == [[100e-12, 220e-12], [1.5e-9, 33e-9]]
    assert round_to_e_series("220.4 pF").value == 220e-12


def test_parallel_pairs():
    # 235 pF: 220 + 15 pF exactly (E24), against 240 pF (+2.1 %) for one part.
    r = round_to_e_series(235e-12, "E24", pair=True)
    assert r.parts.tolist() == [220e-12, 15e-12]
    assert r.value == pytest.approx(235e-12, rel=1e-14, abs=0)
    assert r.parts.shape == (2,)
    assert round_to_e_series([235e-12, 1e-9], pair=True).parts.shape == (2, 2)


@settings(max_examples=60, deadline=None)
@given(c=st.floats(1e-12, 1e-6), name=st.sampled_from(E_SERIES))
def test_rounding_properties(c, name):
    single = round_to_e_series(c, name)
    table = e_series(name)
    # The value is a member of the series, and no member of the decades around is nearer.
    decade = 10.0 ** np.floor(np.log10(single.value))
    assert np.min(np.abs(table * decade - single.value)) <= 1e-12 * single.value
    candidates = np.concatenate([table * decade / 10, table * decade, table * decade * 10])
    assert abs(single.value - c) <= np.min(np.abs(candidates - c)) + 1e-14 * c  # ulps
    # The steps of the series bound the error: half the largest step, relatively.
    steps = np.diff(np.append(table, 10.0)) / table
    assert abs(single.relative_error) <= steps.max() / 2 * (1 + 1e-9)
    # The pair: both parts members, at least 1 % of c, larger first; no pair of members
    # (enumerated here over five decades) is nearer; the error is at most a quarter step
    # (take the first member above c / 2, round the remainder).
    pair = round_to_e_series(c, name, pair=True)
    assert np.all(pair.parts >= 0.01 * c) and pair.parts[0] >= pair.parts[1]
    top = np.floor(np.log10(c))
    members = np.concatenate([table * 10.0**d for d in np.arange(top - 3, top + 2)])
    members = members[members >= 0.01 * c * (1 - 1e-12)]
    best = np.min(np.abs(members[:, None] + members[None, :] - c))
    assert abs(pair.value - c) <= best + 1e-13 * c
    assert abs(pair.relative_error) <= steps.max() / 4 * (1 + 1e-9)


def test_e24_rounding_cost_with_detuning():
    # The paper's coils with SS capacitors rounded to E24 (220 and 270 pF against 220.4 and
    # 262.4 pF): each side's resonance moves by f (sqrt(C / C_E24) - 1), and the cost in
    # efficiency at 10 ohm is that of the RX reactance left by its 2.9 % larger capacitor.
    z = coils()
    tuned = compensate(z, F, "SS")
    rounded = [round_to_e_series(c.capacitance, "E24") for c in tuned]
    fixed = tuple(Compensation("series", capacitance=r.value) for r in rounded)
    cost = detuning_cost(z, F, 10.0, fixed, tuned)
    shift = [F * r.relative_frequency_shift for r in rounded]
    assert cost.resonance_shift == pytest.approx(shift, rel=1e-9, abs=0)
    # The RX loop keeps X2 = w L2 - 1 / (w C2), and
    # eta = w^2 M^2 R_L / (R1 |Z2|^2 + w^2 M^2 (R2 + R_L)).
    x2 = W * L2 - 1 / (W * fixed[1].capacitance)
    z2_sq = (R2 + 10.0) ** 2 + x2**2
    wm2 = (W * M) ** 2
    assert cost.efficiency == pytest.approx(wm2 * 10.0 / (R1 * z2_sq + wm2 * (R2 + 10.0)),
                                            rel=1e-12, abs=0)
    assert 0 < cost.efficiency_loss < 0.01


# --- the band -------------------------------------------------------------------------------

def test_ism_band():
    assert ISM_BAND == (6.765e6, 6.795e6)


def test_band_check_on_a_synthetic_peak():
    # eta(f) = 0.8 - a (f - f0)^2 with f0 off-centre: the worst point is the far band edge,
    # whose value the check interpolates from a grid that does not contain it (linear
    # interpolation of a parabola errs by a h^2 / 4 at most, h the grid step).
    a, f0 = 2e-13, 6.775e6
    f = np.arange(6.7013e6, 6.86e6, 1.7e3)
    eta = 0.8 - a * (f - f0) ** 2
    edge = 0.8 - a * (ISM_BAND[1] - f0) ** 2
    check = band_check(f, eta, lower=0.999 * 0.8)
    assert check.worst_frequency == ISM_BAND[1]
    assert check.worst == pytest.approx(edge, abs=a * 1.7e3**2 / 4)
    assert check.margin == pytest.approx(check.worst - 0.999 * 0.8, rel=1e-12, abs=0)
    assert check.passed
    failing = band_check(f, eta, lower=0.9999 * 0.8)
    assert not failing.passed and failing.margin < 0


def test_band_check_upper_and_two_sided_limits():
    f = np.linspace(6.7e6, 6.9e6, 201)
    phase = np.abs(np.deg2rad(20) * (f - 6.78e6) / 0.1e6)  # |phase| of Z_in [rad]
    check = band_check(f, phase, upper=np.deg2rad(5))
    assert check.passed
    assert check.worst == pytest.approx(np.deg2rad(20) * 0.15, rel=1e-9, abs=0)
    assert check.worst_frequency == 6.765e6  # ties: the first edge
    two_sided = band_check(f, phase, lower=np.deg2rad(0.5), upper=np.deg2rad(5))
    assert not two_sided.passed
    assert two_sided.worst_frequency == pytest.approx(6.78e6, rel=1e-12, abs=0)
    assert two_sided.margin == pytest.approx(-np.deg2rad(0.5), rel=1e-9, abs=0)


def test_band_check_on_a_link_efficiency():
    # The paper's SS link at 10 ohm: efficiency within 1 % of its peak over the ISM band.
    from wptskin.circuit.twoport import efficiency_at_load

    f = np.linspace(6.70e6, 6.86e6, 321)
    omega = 2 * np.pi * f[:, None, None]
    z = np.diag([R1, R2]) + 1j * omega * np.array([[L1, M], [M, L2]])
    eta = efficiency_at_load(z, f, 10.0, *compensate(coils(), F, "SS"))
    check = band_check(f, eta, lower=0.99 * eta.max())
    assert check.passed
    assert ISM_BAND[0] <= check.worst_frequency <= ISM_BAND[1]


def test_bad_band_inputs():
    f = np.linspace(6.7e6, 6.9e6, 21)
    r = np.ones(21)
    with pytest.raises(InputError, match="`frequency` must cover the band"):
        band_check(np.linspace(6.77e6, 6.9e6, 21), r, lower=0.5)
    with pytest.raises(InputError, match="`frequency` must be strictly increasing"):
        band_check(f[::-1], r, lower=0.5)
    with pytest.raises(InputError, match="`response` must be real"):
        band_check(f, r + 1j, lower=0.5)
    with pytest.raises(InputError, match="`response` must have the shape of `frequency`"):
        band_check(f, r[:-1], lower=0.5)
    with pytest.raises(InputError, match="`lower` or `upper` must be given"):
        band_check(f, r)
    with pytest.raises(InputError, match=r"`band` must satisfy 0 < low < high"):
        band_check(f, r, lower=0.5, band=(6.8e6, 6.7e6))
    with pytest.raises(InputError, match=r"`band` must be a pair"):
        band_check(f, r, lower=0.5, band=6.78e6)
    with pytest.warns(WptskinWarning, match="only 1 grid points fall in the band"):
        band_check(np.linspace(6.7e6, 6.86e6, 9), np.ones(9), lower=0.5)


def test_bad_rounding_inputs():
    with pytest.raises(InputError, match="`series` must be one of 'E6', 'E12'"):
        round_to_e_series(1e-10, "E192")
    with pytest.raises(InputError, match=r"`capacitance` must be finite and positive \[F\]"):
        round_to_e_series(0.0)
    with pytest.raises(InputError, match="`series` must be one of"):
        e_series("E3")
