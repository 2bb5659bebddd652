"""Synthetic measurements of the paper's experiments: labelled, reproducible, physical."""

import dataclasses
import hashlib

import numpy as np
import pytest

from wptskin.errors import InputError
from wptskin.iotools import read_design, read_touchstone
from wptskin.iotools.sidecar import Conditions, read_sidecar
from wptskin.measure.extract import two_port
from wptskin.measure.synthetic import (
    Experiment,
    experiment_link,
    experiment_ports,
    paper_experiments,
    synthetic_impedance,
    write_synthetic,
)
from wptskin.studies import PAPER_EXPERIMENTS

F0 = np.array([6.78e6])


@pytest.fixture(scope="module")
def metal_path(root):
    """The paper's design with its metal (the shipped synthetic files' source)."""
    return root / "coil_designs" / "kanada2025_metal.toml"


@pytest.fixture(scope="module")
def synthetic(root):
    """The shipped synthetic measurements."""
    return root / "measurements" / "synthetic"


@pytest.fixture(scope="module")
def design(metal_path):
    return read_design(metal_path)


def test_the_papers_experiments(design, kanada):
    ex = paper_experiments(design, **PAPER_EXPERIMENTS)
    groups = [e.group for e in ex]
    assert (groups.count("distance"), groups.count("bending"), groups.count("objects")) == (
        8, 7, 4)
    assert [e.conditions.tx_rx_distance for e in ex if e.group == "distance"] == [
        0.005, 0.005, 0.01, 0.01, 0.015, 0.015, 0.02, 0.02]
    assert [e.conditions.object for e in ex if e.group == "objects"] == [
        "none", "wood", "water bottle", "metal pipe"]
    plain = paper_experiments(dataclasses.replace(kanada, metal=()), **PAPER_EXPERIMENTS)
    # no metal: no units, no pipe
    assert len(plain) == 4 + 7 + 3
    assert experiment_ports(design) == ("drive", "unit 1")
    # the series are arguments: another design's distances and radii
    other = paper_experiments(design, distances=(0.012,), bend_radii=(0.05,))
    assert [e.name for e in other if e.group != "objects"] == [
        "distance_1.2cm", "distance_1.2cm_units", "bending_straight", "bending_C_5cm",
        "bending_S_5cm"]


def test_experiment_links(design):
    units = experiment_link(design, Experiment("x", group="distance", conditions=Conditions(
        tx_rx_distance=0.015, posture="straight", object="none", joint_units=True)))
    assert len(units.bodies) == 3 and units.design.tx_rx_distance == 0.015
    pipe = experiment_link(design, Experiment("p", group="objects", conditions=Conditions(
        tx_rx_distance=0.01, posture="straight", object="metal pipe", joint_units=False)))
    assert [b.name for b in pipe.bodies] == ["pipe"]
    wood = experiment_link(design, Experiment("w", group="objects", conditions=Conditions(
        tx_rx_distance=0.01, posture="straight", object="wood", joint_units=False)))
    assert wood.halfspace is not None and wood.bodies == ()
    with pytest.raises(InputError, match="`object` must be one of"):
        experiment_link(design, Experiment("q", group="objects",
                                           conditions=Conditions(object="glass")))
    with pytest.raises(InputError, match="only on the straight body"):
        experiment_link(design, Experiment("q", group="bending", conditions=Conditions(
            tx_rx_distance=0.01, posture="C", bend_radius=0.03, object="none",
            joint_units=True)))


def efficiency(design, conditions):
    z = synthetic_impedance(design, Experiment("e", group="x", conditions=conditions), F0)
    return float(two_port(F0, z).efficiency[0])


def test_noise_free_trends_are_physical(design):
    # farther is worse; motors under the RX cost a little; the pipe costs much; a
    # non-conducting board nothing (the paper: "almost the same" and a 13.4 % drop)
    bare = [efficiency(design, Conditions(tx_rx_distance=d, posture="straight", object="none",
                                          joint_units=False))
            for d in (0.005, 0.01, 0.015, 0.02)]
    units = [efficiency(design, Conditions(tx_rx_distance=d, posture="straight", object="none",
                                           joint_units=True))
             for d in (0.005, 0.01, 0.015, 0.02)]
    assert np.all(np.diff(bare) < 0) and np.all(np.diff(units) < 0)
    assert np.all(np.array(units) < np.array(bare))
    assert np.all(np.array(bare) - np.array(units) < 0.06)
    ref = bare[1]
    with pytest.warns(Warning, match="not parallel to the surface"):
        wood = efficiency(design, Conditions(tx_rx_distance=0.01, posture="straight",
                                             object="wood", joint_units=False))
    assert abs(wood - ref) < 1e-3
    pipe = efficiency(design, Conditions(tx_rx_distance=0.01, posture="straight",
                                         object="metal pipe", joint_units=False))
    assert ref - pipe > 0.05


def test_shipped_files_are_labelled_and_current(metal_path, synthetic):
    files = sorted(synthetic.glob("*.s2p"))
    assert len(files) == 19
    sha = hashlib.sha256(metal_path.read_bytes()).hexdigest()
    for path in files:
        header = path.read_text().splitlines()[:2]
        assert header[0].startswith("! SYNTHETIC DATA - generated by wptskin")
        # the files were generated from the design file as it is; if this fails, run
        # `wptskin synthesize coil_designs/kanada2025_metal.toml -o measurements/synthetic`
        assert sha in header[1], f"{path.name} is stale"
        car = read_sidecar(path.with_suffix(".toml"))
        assert car.synthetic and car.ports == ("drive", "unit 1")
        assert car.description.startswith("synthetic")


@pytest.mark.parametrize("name", ["bending_C_3cm", "object_none"])
def test_shipped_files_are_reproduced(design, tmp_path, name, synthetic):
    exp = next(e for e in paper_experiments(design, **PAPER_EXPERIMENTS) if e.name == name)
    (path,) = write_synthetic(design, tmp_path, [exp], progress=False)
    fresh, shipped = read_touchstone(path), read_touchstone(synthetic / f"{name}.s2p")
    # the same seed and model: equal to the digits written (MA, 16 significant)
    np.testing.assert_allclose(fresh.network.s, shipped.network.s, rtol=1e-12, atol=1e-15)
    assert read_sidecar(tmp_path / f"{name}.toml") == read_sidecar(
        synthetic / f"{name}.toml").__class__(**{
            **read_sidecar(synthetic / f"{name}.toml").__dict__,
            "path": str(tmp_path / f"{name}.toml")})


def test_never_overwrites(design, tmp_path):
    exp = [e for e in paper_experiments(design, **PAPER_EXPERIMENTS)
           if e.name == "bending_S_9cm"]
    write_synthetic(design, tmp_path, exp, progress=False)
    before = (tmp_path / "bending_S_9cm.s2p").read_bytes()
    with pytest.raises(InputError, match="never overwritten"):
        write_synthetic(design, tmp_path, exp, progress=False)
    assert (tmp_path / "bending_S_9cm.s2p").read_bytes() == before
