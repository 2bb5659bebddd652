import numpy as np
import pytest

from wptskin.em import dc_resistance
from wptskin.geometry import Conductor, circular_loop, polyline


def test_straight_wire_closed_form():
    # R = l / (sigma pi a^2): 2 m of 1 mm diameter copper is 43.9 mohm (hand calculation).
    wire = polyline([[0, 0, 0], [2, 0, 0]], 0.5e-3, closed=False)
    assert dc_resistance(wire) == pytest.approx(2 / (5.8e7 * np.pi * 0.25e-6), rel=1e-14, abs=0)
    assert dc_resistance(wire) == pytest.approx(0.0439, abs=5e-5)


def test_scales_with_length_and_inverse_conductivity():
    loop = circular_loop(0.05, 1e-3, segments=200)
    poor = circular_loop(0.05, 1e-3, segments=200, conductor=Conductor("x", conductivity=5.8e6))
    assert dc_resistance(poor) == pytest.approx(10 * dc_resistance(loop), rel=1e-14, abs=0)
    # A loop's wire is as long as the true circle, not the polygon drawn for it.
    circle = 2 * np.pi * 0.05 / (5.8e7 * np.pi * 1e-6)
    assert dc_resistance(loop) == pytest.approx(circle, rel=1e-14, abs=0)


def test_ac_resistance_limits():
    from wptskin.em import ac_resistance
    from wptskin.em.skin import internal_impedance_per_length

    loop = circular_loop(0.05, 1e-3, segments=200)
    assert ac_resistance(loop, 0.0) == pytest.approx(dc_resistance(loop), rel=1e-12, abs=0)
    skin = internal_impedance_per_length(1e-3, 5.8e7, 1.0, 6.78e6).real * loop.length
    assert ac_resistance(loop, 6.78e6, proximity="none") == pytest.approx(skin, rel=1e-12,
                                                                         abs=0)
    # A single loop's far side adds little: its field at the wire, about
    # ln(8R/(10 a)) / (4 pi R) = 6 A/m per ampere, costs 2 G h^2 ~ 0.3 mohm/m against the
    # skin effect's 110 mohm/m, i.e. ~0.2 %. No other turn crosses the wire's normal
    # plane nearby, so the exact model is Ferreira's uniform-field term, exact here
    # (same arithmetic, rtol 1e-14).
    assert skin < ac_resistance(loop, 6.78e6) < 1.005 * skin
    assert ac_resistance(loop, 6.78e6) == pytest.approx(
        ac_resistance(loop, 6.78e6, "ferreira"), rel=1e-14, abs=0)


def test_proximity_of_a_go_and_return_pair():
    # A 2 m x 2 mm hairpin: each long side sits beside the other's return current. The
    # exact model solves that cross-section, so R = 2 L R'_line + 2 s R'_skin with R'_line
    # the exact two-wire line (wptskin.em.multipole); the ends, where the partner's field
    # is that of a half-infinite wire, enter as a uniform field and differ by far less
    # than s / L = 1e-3 (measured 1.3e-5): rtol 1e-4. Ferreira's model gives instead
    # R'_skin + 2 G / (2 pi s)^2 per metre (exact only for the uniform part of the field,
    # rtol 3e-3 as before) and underestimates the go-and-return loss, here by 0.12 %.
    from wptskin.em import ac_resistance
    from wptskin.em.multipole import parallel_wire_resistance
    from wptskin.em.proximity import proximity_loss_factor
    from wptskin.em.skin import internal_impedance_per_length

    length, s, a, f = 2.0, 2e-3, 0.25e-3, 6.78e6
    pair = polyline([[0, 0, 0], [length, 0, 0], [length, s, 0], [0, s, 0]], a)
    skin_per_m = internal_impedance_per_length(a, 5.8e7, 1.0, f).real
    line = parallel_wire_resistance([[0, 0], [s, 0]], a, 5.8e7, f, currents=[1, -1])[0]
    exact = ac_resistance(pair, f)
    assert exact == pytest.approx(2 * length * line + 2 * s * skin_per_m, rel=1e-4, abs=0)
    prox_per_m = 2 * proximity_loss_factor(a, 5.8e7, 1.0, f) / (2 * np.pi * s) ** 2
    expected = 2 * length * (skin_per_m + prox_per_m) + 2 * s * skin_per_m
    ferreira = ac_resistance(pair, f, "ferreira")
    assert ferreira == pytest.approx(expected, rel=3e-3, abs=0)
    assert ferreira < exact
    assert ferreira > 1.02 * ac_resistance(pair, f, "none")


@pytest.mark.parametrize(("width", "turns", "winding", "pitch", "radius", "material",
                          "rtol"), [
    (0.08, 3, "stacked", 3e-3, 1e-3, "galinstan", 1e-3),
    (0.04, 4, "planar", 0.6e-3, 0.25e-3, "copper", 1e-3),
])
def test_long_sides_match_the_two_dimensional_cross_section(width, turns, winding, pitch,
                                                            radius, material, rtol):
    # Two windings that differ only in length: R(1 m) - R(0.5 m) is the resistance of
    # 2 x turns x 0.5 m of long side, corners and leads cancelling, so per metre it must
    # be the mean R' of one side's wires in the exact 2-D solution of the whole
    # cross-section (both sides, opposite currents). The model solves the near turns
    # exactly and takes the far side as a uniform field at each point; leaving out its
    # non-uniformity over the cross-section and its eddy currents costs ~(span / width)^2:
    # measured 1.6e-3, 4.0e-4, 1.1e-4 at widths 4, 8, 16 cm (3 stacked turns), 2.7e-4 for
    # the 4-turn spiral at 4 cm; rtol 1e-3.
    from wptskin.em import ac_resistance
    from wptskin.em.multipole import parallel_wire_resistance
    from wptskin.geometry import conductor, rectangular_winding

    f = 6.78e6
    coils = [rectangular_winding(length, width, turns, pitch, radius, winding, 0.0,
                                 material, None, "x") for length in (0.5, 1.0)]
    per_m = ((ac_resistance(coils[1], f) - ac_resistance(coils[0], f))
             / (coils[1].length - coils[0].length))
    k = np.arange(turns)
    if winding == "stacked":
        centres = [[0.0, z] for z in k * pitch] + [[width, z] for z in k * pitch]
    else:
        centres = [[x, 0.0] for x in k * pitch] + [[width - x, 0.0] for x in k * pitch]
    two_d = parallel_wire_resistance(centres, radius, conductor(material).conductivity, f,
                                     [1] * turns + [-1] * turns)
    assert per_m == pytest.approx(two_d[:turns].mean(), rel=rtol, abs=0)


def test_paper_rx_proximity_and_sampling_convergence():
    from wptskin.em import ac_resistance, resistance
    from wptskin.em.multipole import parallel_wire_resistance
    from wptskin.geometry import square_spiral

    rx = square_spiral("4 cm", 4, "0.6 mm", "0.25 mm")
    skin = ac_resistance(rx, 6.78e6, "none")
    full = ac_resistance(rx, 6.78e6)
    # The tightly wound RX: the straight sides' cross-section (4 wires 0.6 mm apart, the
    # other side 4 cm away) has R / R_skin = 1.688 in the exact 2-D solution; the coil's
    # corners and crossovers (13 % of the wire) move the whole within 5 % of that
    # (measured +3.0 %). Ferreira's model is below it (its uniform field misses the
    # field gradient at the inner turns and the non-uniform field at the outer ones).
    a, p, w, f = 0.25e-3, 0.6e-3, 0.04, 6.78e6
    centres = [[k * p, 0.0] for k in range(4)] + [[w - k * p, 0.0] for k in range(4)]
    side = parallel_wire_resistance(centres, a, 5.8e7, f, [1] * 4 + [-1] * 4)[:4].mean()
    assert full / skin == pytest.approx(side * rx.length / skin, rel=0.05)
    assert ac_resistance(rx, f, "ferreira") < 0.95 * full
    old = resistance.PROXIMITY_PIECE_RADII
    try:
        resistance.PROXIMITY_PIECE_RADII = old / 4
        finer = ac_resistance(rx, 6.78e6)
    finally:
        resistance.PROXIMITY_PIECE_RADII = old
    # Sampling the field four times more densely changes R by less than 0.5 % (-0.14 %),
    # and so does a wider cross-section (all four turns are already inside ten radii) or
    # a wider notion of parallel (15 to 30 degrees: +4e-4).
    assert finer == pytest.approx(full, rel=5e-3, abs=0)
    for name, value in (("CROSS_SECTION_RADII", 20.0), ("PARALLEL_DEGREES", 30.0)):
        old = getattr(resistance, name)
        try:
            setattr(resistance, name, value)
            changed = ac_resistance(rx, 6.78e6)
        finally:
            setattr(resistance, name, old)
        assert changed == pytest.approx(full, rel=5e-3, abs=0)


def test_quality_factor_and_bad_input():
    from wptskin.em import ac_resistance, quality_factor, self_inductance
    from wptskin.errors import InputError

    loop = circular_loop(0.05, 1e-3)
    q = quality_factor(loop, "6.78 MHz")
    assert q == pytest.approx(2 * np.pi * 6.78e6 * self_inductance(loop, 6.78e6)
                              / ac_resistance(loop, 6.78e6), rel=1e-14, abs=0)
    with pytest.raises(InputError, match="`f` must be a Filament"):
        ac_resistance("loop", 1e6)
    with pytest.raises(InputError, match="`frequency` must be non-negative frequencies"):
        ac_resistance(loop, -1.0)
    with pytest.raises(InputError, match="`proximity` must be one of 'exact', 'ferreira', "
                                         "'none'; got False"):
        ac_resistance(loop, 1e6, proximity=False)
    with pytest.raises(InputError, match="`frequency` must be a positive frequency"):
        quality_factor(loop, 0.0)


def test_ac_resistance_is_invariant_under_translation():
    # The field is sampled on pieces of at most ten wire radii; a side that is a whole
    # multiple of that must not gain a piece from the rounding of a translated length.
    from wptskin.em import ac_resistance
    from wptskin.geometry import square_spiral

    rx = square_spiral("3 cm", 2, "1 mm", "0.25 mm")
    here = ac_resistance(rx, 6.78e6)
    for shift in ([0.3, 0, 0], [-0.25, 0.1, 0.005]):
        assert ac_resistance(rx.translated(shift), 6.78e6) == pytest.approx(
            here, rel=1e-12, abs=0)


def test_band_grid_matches_single_frequencies():
    # A grid narrower than 1 % is solved at 7 Chebyshev points and interpolated; the
    # forms are analytic with the nearest singularity (f = 0) 450 half-widths away, so the
    # interpolant is exact to rounding: rtol 1e-13 against one frequency at a time (and
    # a wide grid, solved point by point, too).
    from wptskin.em import ac_resistance
    from wptskin.geometry import square_spiral

    rx = square_spiral("4 cm", 4, "0.6 mm", "0.25 mm")
    band = np.linspace(6.765e6, 6.795e6, 11)
    wide = np.array([1e6, 6.78e6, 20e6])
    for grid in (band, wide):
        direct = [ac_resistance(rx, f) for f in grid]
        np.testing.assert_allclose(ac_resistance(rx, grid), direct, rtol=1e-13)


def test_touching_turns_are_solved_and_continuous():
    # Turns wound at exactly two wire radii touch: the cross-section keeps them (no
    # warning: with the same current the series converges fast), and R is continuous in
    # the pitch: 2a against 2a (1 + 1e-6) within 1e-5 (dR/dpitch ~ 10 per radius,
    # measured). Ferreira's model overestimates touching turns' proximity loss by far
    # (two stacked TX turns: +0.49 ohm against the exact +0.34 ohm).
    from wptskin.em import ac_resistance
    from wptskin.geometry import rectangular_helix, square_spiral

    for make, a in ((lambda p: square_spiral("4 cm", 4, p, 0.25e-3), 0.25e-3),
                    (lambda p: rectangular_helix("55 cm", "4 cm", 2, p, 1e-3), 1e-3)):
        touching, apart = (ac_resistance(make(2 * a * s), 6.78e6) for s in (1, 1 + 1e-6))
        assert touching == pytest.approx(apart, rel=1e-5, abs=0)
    tx = rectangular_helix("55 cm", "4 cm", 2, "2 mm", "1 mm")
    skin = ac_resistance(tx, 6.78e6, "none")
    exact, ferreira = (ac_resistance(tx, 6.78e6, m) - skin for m in ("exact", "ferreira"))
    assert 1.3 < ferreira / exact < 1.6
