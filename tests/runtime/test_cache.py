"""The disk cache of metal and half-space solutions: identical results, honest keys."""

import dataclasses
import json

import numpy as np
import pytest

from wptskin.cli import main
from wptskin.link import Link
from wptskin.runtime import cache as _cache


@pytest.fixture()
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("WPTSKIN_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


def entries(cache, kind="metal"):
    """The number of entries of one kind (resistances are cached beside the metal)."""
    return len(list((cache / kind).rglob("*.npy")))


def metal_link(design, **change):
    variant = dataclasses.replace(design, **change) if change else design
    motors = tuple(m for m in variant.metal if m.under_units)
    variant = dataclasses.replace(variant, metal=motors)
    return Link.from_design(variant, bodies=variant.bodies())


def test_results_are_identical_without_cold_and_warm(kanada, cache, monkeypatch):
    f = np.array([6.7e6, 6.78e6])
    monkeypatch.setenv("WPTSKIN_CACHE", "0")
    off = metal_link(kanada).coil_impedance(f)
    assert not cache.exists()
    monkeypatch.setenv("WPTSKIN_CACHE", "1")
    cold = metal_link(kanada).coil_impedance(f)  # fresh links: no in-memory reuse
    assert entries(cache) == 1
    warm = metal_link(kanada).coil_impedance(f)
    np.testing.assert_array_equal(cold, off)  # bit for bit
    np.testing.assert_array_equal(warm, off)
    assert entries(cache) == 1


def test_a_change_of_geometry_frequency_or_conductor_is_a_new_entry(kanada, cache):
    f = np.array([6.78e6])
    metal_link(kanada).coil_impedance(f)
    metal_link(kanada).coil_impedance(np.array([6.79e6]))
    metal_link(kanada, tx=dataclasses.replace(kanada.tx, width=0.05)).coil_impedance(f)
    metal_link(kanada, tx_rx_distance=0.012).coil_impedance(f)
    assert entries(cache) == 4
    keys = {_cache.digest([np.zeros(3)]), _cache.digest([np.zeros(3, dtype=np.float32)]),
            _cache.digest([np.zeros((3, 1))]), _cache.digest([(0.0, 0.0, 0.0)]),
            _cache.digest([np.zeros(3)], ["wptskin.em.metal"])}
    assert len(keys) == 5  # dtype, shape, type and the code all count
    with pytest.raises(TypeError, match="cannot hash a object"):
        _cache.digest([object()])


def test_a_broken_entry_is_computed_again(kanada, cache):
    f = np.array([6.78e6])
    good = metal_link(kanada).coil_impedance(f)
    (entry,) = cache.rglob("*.npy")
    entry.write_bytes(b"not an array")
    np.testing.assert_array_equal(metal_link(kanada).coil_impedance(f), good)
    assert np.load(entry).shape == (1, 5, 5)  # written again


def test_the_cache_command_shows_and_clears(kanada, cache, capsys):
    metal_link(kanada).coil_impedance(np.array([6.78e6]))
    assert main(["cache", "info", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    count = len(list(cache.rglob("*.npy")))
    assert count >= 1 and entries(cache) == 1
    assert info["entries"] == count and info["folder"] == str(cache) and info["enabled"]
    assert info["kinds"]["metal"]["entries"] == 1  # and its other kinds, each counted
    assert sum(k["entries"] for k in info["kinds"].values()) == count
    assert main(["cache", "clear"]) == 0
    assert capsys.readouterr().out.startswith(f"removed {count} entries")
    assert _cache.usage() == (0, 0)


def test_a_cached_result_repeats_the_warnings_of_its_computation(cache):
    from wptskin.errors import WptskinWarning

    def compute():
        import warnings
        warnings.warn("segments not parallel", WptskinWarning, stacklevel=1)
        return np.arange(3.0)

    for _ in range(2):  # cold, then warm: the same warning both times
        with pytest.warns(WptskinWarning, match="segments not parallel"):
            np.testing.assert_array_equal(_cache.cached("test", [1], compute), [0, 1, 2])
    assert _cache.usage()[0] == 1


def test_the_fitting_study_is_the_same_from_the_cache(cache, monkeypatch):
    from wptskin.posture.fitting import fitting_study

    args = dict(total_length=0.6, quarter_length=0.15, alpha0=0.7, segment_counts=(2, 3),
                n_draws=30, min_length=0.02)
    monkeypatch.setenv("WPTSKIN_CACHE", "0")
    off = fitting_study(**args)
    monkeypatch.setenv("WPTSKIN_CACHE", "1")
    cold, warm = fitting_study(**args), fitting_study(**args)
    assert _cache.usage()[0] == 2  # one entry per segment count
    for study in (cold, warm):
        np.testing.assert_array_equal(study.random_rmse, off.random_rmse)


def test_the_reports_optimisation_replays_its_evaluations(kanada, cache, monkeypatch):
    # The report's optimisation keeps its evaluations in the user cache: a second report,
    # or one of the design with an optimised parameter (the TX width) edited, computes none.
    import wptskin.optimise.evaluation as evaluation
    from wptskin.report.build import section

    spec = dataclasses.replace(kanada.optimise, objective="link_efficiency", maxiter=1,
                               popsize=2, pareto=None)
    design = dataclasses.replace(kanada, optimise=spec, metal=())
    first = section(design, "optimisation")
    kept = sorted(_cache.optimiser_folder().glob("eval-*.json"))
    assert len(kept) > 4

    computed = []
    original = evaluation.evaluate
    monkeypatch.setattr(evaluation, "evaluate", lambda problem, x, cache=None: computed.append(
        problem.point(x)) or original(problem, x, cache))
    edited = dataclasses.replace(design, tx=dataclasses.replace(design.tx, width=0.05))
    again = section(edited, "optimisation")
    assert computed == [{"tx.width": 0.05}]  # only the edited design's own point is new
    assert len(list(_cache.optimiser_folder().glob("eval-*.json"))) == len(kept) + 1
    before, after = first.items[-1].text, again.items[-1].text
    assert "(0 computed)" in after and "(0 computed)" not in before
    assert before.splitlines()[-1] == after.splitlines()[-1]  # the optimum's sensitivity
    assert before.split("\n")[3].split()[1] == after.split("\n")[3].split()[1]  # optimum
    assert main(["cache", "clear"]) == 0 and _cache.usage() == (0, 0)


def test_a_coils_resistance_is_kept_and_read_back_exactly(cache, monkeypatch):
    import wptskin.link.coils as coils
    from wptskin.geometry import circular_loop

    coil = circular_loop(0.01, 2.5e-4)
    f = np.array([1e6, 6.78e6, 2e7])
    monkeypatch.setenv("WPTSKIN_CACHE", "0")
    off = coils.filament_resistance(coil, f, "exact")
    monkeypatch.setenv("WPTSKIN_CACHE", "1")
    cold = coils.filament_resistance(coil, f, "exact")
    monkeypatch.setattr(coils, "ac_resistance", lambda *a: pytest.fail("computed again"))
    warm = coils.filament_resistance(coil, f, "exact")
    np.testing.assert_array_equal(cold, off)
    np.testing.assert_array_equal(warm, off)
    assert entries(cache, "resistance") == 1
    with pytest.raises(pytest.fail.Exception):  # other frequencies or model: a new entry
        coils.filament_resistance(coil, f[:2], "exact")
