"""The named measures of efficiency against a brute-force search over the loads.

Each measure is re-derived here without wptskin's network solver: the port matrix is
built from the coils' impedance matrix and the series capacitors by hand, the circuit is
solved for given loads with numpy (V = Z I, a 1 V source at the driven port), and the
loads are searched by scipy's Nelder-Mead from several starts. The package's maximum
must equal the best load found (to the search's tolerance, 1e-6 in efficiency) and no
start may beat it.
"""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import minimize

from wptskin.errors import InputError
from wptskin.link import Link, link_summary
from wptskin.link.measures import MEASURES, Measure, default_measure, efficiency


@pytest.fixture(scope="module")
def design(kanada):
    return kanada


@pytest.fixture(scope="module")
def link(kanada_link):
    return kanada_link


def port_matrix(link, keep, closed=()):
    """Z of the coils ``keep`` with their series capacitors, by hand [ohm].

    A coil in ``closed`` keeps its capacitor as part of its loop (a resonator closed by
    it); the others are ports whose capacitor sits in series inside the port.
    """
    f = link.design.frequency
    z = link.coil_impedance(np.array([f]))[0]
    caps = link.capacitances()["series"]
    z = z + np.diag([1 / (2j * np.pi * f * c) if c > 0 else 0 for c in caps])
    assert not link.capacitances()["parallel"].any()  # the design is series-tuned
    return z[np.ix_(keep, keep)]


def solved(z, driven, loads):
    """Efficiency P_loads / P_in with a 1 V source at ``driven`` and loads {index: Z_L}."""
    zz = z.astype(complex).copy()
    for i, zl in loads.items():
        zz[i, i] += zl
    v = np.zeros(len(z), complex)
    v[driven] = 1.0
    current = np.linalg.solve(zz, v)
    p_in = (v[driven] * np.conj(current[driven])).real
    p_out = sum(abs(current[i]) ** 2 * zl.real for i, zl in loads.items())
    return p_out / p_in


def best_by_search(z, driven, loaded, starts=6, seed=0):
    """The highest efficiency over passive loads found from random starts."""
    rng = np.random.default_rng(seed)

    def loss(x):
        r, xl = np.abs(x[0::2]), x[1::2]  # |R| keeps the loads passive
        return -solved(z, driven, {i: complex(a, b) for i, a, b in zip(loaded, r, xl,
                                                                        strict=True)})

    best = 0.0
    for _ in range(starts):
        x0 = np.ravel([(rng.uniform(0.5, 20), rng.uniform(-20, 20)) for _ in loaded])
        result = minimize(loss, x0, method="Nelder-Mead",
                          options={"xatol": 1e-10, "fatol": 1e-13, "maxiter": 40000,
                                   "maxfev": 40000})
        best = max(best, -result.fun)
    return best


def test_pair_direct_is_the_best_load_on_each_two_port(link):
    got = efficiency(link, "pair_direct")
    rx = link.indices("rx")
    assert got.shape == (len(rx),)
    for value, i in zip(got, rx, strict=True):
        assert value == pytest.approx(best_by_search(port_matrix(link, [0, i]), 0, [1]),
                                      abs=1e-6)


def test_pair_loop_drives_the_tx_resonator_through_the_loop(link):
    got = efficiency(link, "pair_loop")
    drive, rx = link.indices("drive")[0], link.indices("rx")
    for value, i in zip(got, rx, strict=True):
        z = port_matrix(link, [0, i, drive])  # the TX closed by its own capacitor
        assert value == pytest.approx(best_by_search(z, 2, [1]), abs=1e-6)
    assert np.all(got < efficiency(link, "pair_direct"))  # the loop's own losses


def test_joint_measures_optimise_every_load_together(link):
    rx, drive = link.indices("rx"), link.indices("drive")[0]
    z = port_matrix(link, [0, *rx])
    assert float(efficiency(link, "joint_direct")) == pytest.approx(
        best_by_search(z, 0, [1, 2, 3], starts=3), abs=1e-6)
    z = port_matrix(link, [0, *rx, drive])
    assert float(efficiency(link, "joint_loop")) == pytest.approx(
        best_by_search(z, 4, [1, 2, 3], starts=3), abs=1e-6)


def test_the_summary_is_the_named_measures(design, link):
    summary = link_summary(design, link)
    np.testing.assert_allclose(summary.pair_direct, efficiency(link, "pair_direct"),
                               rtol=1e-12)
    np.testing.assert_allclose(summary.pair_loop, efficiency(link, "pair_loop"),
                               rtol=1e-12)
    assert summary.joint_direct == pytest.approx(float(efficiency(link, "joint_direct")),
                                                     rel=1e-12)
    assert summary.joint_loop == pytest.approx(
        float(efficiency(link, "joint_loop")), rel=1e-12)
    assert default_measure(design) == Measure(name="joint_loop")
    assert default_measure(dataclasses.replace(design, drive_loop=None)) == Measure(
        name="joint_direct")


def test_the_tuning_matters_only_through_the_loop(design):
    motors = Link.from_design(design, bodies=design.bodies("motors"))
    for name in ("pair_direct", "joint_direct"):  # complex loads absorb any capacitor
        np.testing.assert_allclose(efficiency(motors, f"{name}/fixed"),
                                   efficiency(motors, f"{name}/matched"), rtol=1e-10)
    fixed, matched = (efficiency(motors, f"pair_loop/{t}") for t in ("fixed", "matched"))
    # the motors lower L_TX: the straight body's capacitor leaves the resonator detuned
    assert np.all(matched > fixed)


def test_names_and_errors(link):
    assert set(MEASURES) == {"pair_direct", "pair_loop", "joint_direct", "joint_loop"}
    assert Measure.parse("pair_loop / fixed") == Measure(name="pair_loop", tuning="fixed")
    assert Measure(name="joint_loop").via_loop and Measure(name="joint_loop").joint
    assert "what a VNA on the two coils measures" in Measure(name="pair_direct").description
    with pytest.raises(InputError, match="`measure` must be one of pair_direct, pair_loop"):
        Measure.parse("pair")
    with pytest.raises(InputError, match="tuning of a measure must be one of matched, fixed"):
        Measure.parse("pair_direct/tuned")
    with pytest.raises(InputError, match="`measure` must be a string"):
        Measure.parse(3)
    bare = Link.from_design(dataclasses.replace(link.design, drive_loop=None))
    with pytest.raises(InputError, match="needs a drive loop.*use 'joint_direct'"):
        efficiency(bare, "joint_loop")
