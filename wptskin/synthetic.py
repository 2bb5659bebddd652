r"""Synthetic measurements: the paper's experiments, generated from the model.

Level 3. Kanada et al. measured the AC-to-AC efficiency with a VNA (PicoVNA 108) for
(a) TX-RX distances of 0.5-2.0 cm with and without the joint units, (b) straight, C and
S postures of bending radius 3, 6 and 9 cm, and (c) wood, a water bottle and a metal pipe
near the skin. Their files are not public; these are what the model predicts for the
same experiments, written as Touchstone files with a sidecar (``synthetic = true``) and a
header that says so, so that ``wptskin ingest`` and the calibration can be exercised on
the paper's experiments and compared with real files when they exist.

Every case is a two-port: port 1 is the drive loop (or the TX when the design has no
loop), port 2 the RX of the first joint unit with its series capacitor; the TX resonator
is closed by its capacitor and the other RX coils are open (:func:`wptskin.ports.
port_impedance`). VNA trace noise is added to S (:func:`wptskin.iotools.export.
with_vna_noise`), seeded per case so that the files are reproducible.

ASSUMED objects (the paper gives no sizes): "wood" is a 2 cm board of
sigma_eff = 1e-4 S/m (the dielectric loss of dry wood at 6.78 MHz), "water bottle" a
6 cm layer of tap water (0.05 S/m), both laterally infinite, lying 1 cm above the TX's
first turn (:mod:`wptskin.em.halfspace`: magnetic coupling only, the water's
permittivity, which a VNA would see as stray capacitance, is outside the model); the
"metal pipe" is the design's ``[[metal]]`` object named "pipe". "With joint units" adds
the design's ``under_units`` metal (the motors).
"""

from __future__ import annotations

import dataclasses
import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import wptskin
from wptskin.bending import shape_chain
from wptskin.design import Design
from wptskin.errors import InputError
from wptskin.iotools.export import with_vna_noise, write_touchstone
from wptskin.iotools.sidecar import Conditions, Sidecar, write_sidecar
from wptskin.link import Link
from wptskin.ports import default_ports, port_impedance

__all__ = ["Experiment", "paper_experiments", "experiment_link", "experiment_ports",
           "synthetic_impedance", "write_synthetic", "SYNTHETIC_FREQUENCIES", "SYNTHETIC_NOISE",
           "NON_METALS"]

#: The frequency grid of the synthetic files [Hz]: 5.5-8 MHz in 25 kHz steps.
SYNTHETIC_FREQUENCIES = np.linspace(5.5e6, 8.0e6, 101)

#: ASSUMED trace noise of the synthetic files on S [1]: 2e-4 (-74 dB), an averaged
#: measurement at a narrow IF bandwidth. The maximum efficiency of a good link is
#: sensitive to it (R11 R22 - R21^2 is a small difference of large numbers): 1e-3 gives
#: about +-1 point of scatter at 6.78 MHz.
SYNTHETIC_NOISE = 2e-4

#: ASSUMED non-metallic objects as half-space layers (thickness [m], conductivity [S/m],
#: mu_r) and the height of their lower face above the TX [m].
NON_METALS = {"wood": ([(0.02, 1e-4, 1.0), (np.inf, 0.0, 1.0)], 0.01),
              "water bottle": ([(0.06, 0.05, 1.0), (np.inf, 0.0, 1.0)], 0.01)}


@dataclass(frozen=True)
class Experiment:
    """One synthetic measurement: a name and the conditions it is taken under.

    Attributes
    ----------
    name : str
        File stem, e.g. ``"distance_1.0cm_units"``.
    group : str
        The paper's experiment: ``"distance"``, ``"bending"`` or ``"objects"``.
    conditions : Conditions
        Distance, posture, object and joint units (see :mod:`wptskin.iotools.sidecar`).
    """

    name: str
    group: str
    conditions: Conditions = field(default_factory=Conditions)


def paper_experiments(design: Design) -> list[Experiment]:
    """The paper's three experiments (Fig. 6a-c) for a design.

    The distance series (0.5-2.0 cm) is given with and without joint units when the
    design has ``under_units`` metal; the object series has a metal pipe when the design
    has a ``[[metal]]`` named "pipe". Bending and objects are without the motors.
    """
    motors = any(m.under_units for m in design.metal)
    out = []
    for d in (0.005, 0.010, 0.015, 0.020):
        for units in ((False, True) if motors else (False,)):
            out.append(Experiment(f"distance_{100 * d:.1f}cm{'_units' if units else ''}",
                                  "distance", Conditions(d, "straight", None, "none", units)))
    d0 = design.tx_rx_distance
    out.append(Experiment("bending_straight", "bending",
                          Conditions(d0, "straight", None, "none", False)))
    for shape in ("C", "S"):
        for radius in (0.03, 0.06, 0.09):
            out.append(Experiment(f"bending_{shape}_{100 * radius:.0f}cm", "bending",
                                  Conditions(d0, shape, radius, "none", False)))
    objects = ["none", *NON_METALS] + (["metal pipe"] if any(
        m.name == "pipe" for m in design.metal) else [])
    for name in objects:
        out.append(Experiment(f"object_{name.replace(' ', '_')}", "objects",
                              Conditions(d0, "straight", None, name, False)))
    return out


def experiment_ports(design: Design) -> tuple[str, str]:
    """The two ports of the synthetic files (:func:`wptskin.ports.default_ports`)."""
    return default_ports(design)


def experiment_link(design: Design, experiment: Experiment) -> Link:
    """The model of the set-up of one experiment."""
    c = experiment.conditions
    if c.distance is not None:
        design = dataclasses.replace(design, tx_rx_distance=c.distance)
    coils = None
    if c.posture in ("C", "S"):
        coils = design.coils(shape_chain(design, c.posture, c.bend_radius))
    bodies = []
    if c.joint_units:
        if coils is not None:
            raise InputError("joint units (metal) can be placed only on the straight body; "
                             f"got posture {c.posture!r}.")
        bodies += [b for m in design.metal if m.under_units for b in design.bodies(m.name)]
    halfspace = None
    if c.object == "metal pipe":
        bodies += design.bodies("pipe")
    elif c.object in NON_METALS:
        halfspace = NON_METALS[c.object]
    elif c.object not in (None, "none"):
        raise InputError(f"`object` must be one of {['none', *NON_METALS, 'metal pipe']}; "
                         f"got {c.object!r}.")
    link = Link.from_design(design, coils, bodies)
    return dataclasses.replace(link, halfspace=halfspace) if halfspace else link


def synthetic_impedance(design: Design, experiment: Experiment,
                        frequency=SYNTHETIC_FREQUENCIES) -> np.ndarray:
    """The noise-free port impedance of an experiment, shape (F, 2, 2) [ohm]."""
    return port_impedance(experiment_link(design, experiment), frequency,
                          experiment_ports(design))


def _seed(name: str) -> int:
    return int.from_bytes(hashlib.sha256(name.encode()).digest()[:4], "little")


def write_synthetic(design: Design, directory, experiments=None,
                    frequency=SYNTHETIC_FREQUENCIES, noise: float = SYNTHETIC_NOISE,
                    progress: bool = True) -> list[Path]:
    """Write each experiment as ``NAME.s2p`` with a sidecar ``NAME.toml``.

    Parameters
    ----------
    design : Design
        The design (with ``[[metal]]`` for the joint-unit and pipe cases).
    directory : path-like
        Where to write; existing files of the same names are an error (nothing is
        overwritten).
    experiments : sequence of Experiment, optional
        Default: :func:`paper_experiments`.
    frequency : array_like, optional
        Frequencies [Hz] (default :data:`SYNTHETIC_FREQUENCIES`).
    noise : float, optional
        VNA trace noise on S (default :data:`SYNTHETIC_NOISE`), seeded by the file name.
    progress : bool, optional
        Show a progress bar on stderr.

    Returns
    -------
    list of pathlib.Path
        The Touchstone files written.
    """
    from tqdm import tqdm

    experiments = paper_experiments(design) if experiments is None else list(experiments)
    directory = Path(directory)
    for e in experiments:
        for suffix in (".s2p", ".toml"):
            if (directory / f"{e.name}{suffix}").exists():
                raise InputError("synthetic files are never overwritten; got an existing "
                                 "file.", path=str(directory / f"{e.name}{suffix}"))
    ports = experiment_ports(design)
    freq = np.asarray(frequency, dtype=float)
    written = []
    for e in tqdm(experiments, desc="synthetic files", unit="file", disable=not progress):
        z = with_vna_noise(freq, synthetic_impedance(design, e, freq), noise, _seed(e.name))
        c = e.conditions
        what = (f"distance {100 * c.distance:g} cm, posture {c.posture}"
                + (f" r = {100 * c.bend_radius:g} cm" if c.bend_radius else "")
                + f", object {c.object}, joint units "
                + ("present" if c.joint_units else "absent"))
        header = (f"SYNTHETIC DATA - generated by wptskin {wptskin.__version__} from the "
                  f"model of {design.name}\n(design file sha256 {design.sha256}); not a "
                  f"measurement.\n{e.group} experiment: {what}\nport 1: {ports[0]}, port 2: "
                  f"RX of {ports[1]} with its tuning capacitor;\nthe TX closed by its "
                  f"capacitor, the other RX open.\nnoise: complex Gaussian {noise:g} on S at "
                  f"50 ohm, seed {_seed(e.name)}.")
        path = write_touchstone(directory / f"{e.name}.s2p", freq, z, comments=header)
        write_sidecar(directory / f"{e.name}.toml", Sidecar(
            description=f"synthetic, {e.group} experiment: {what}", ports=ports,
            capacitors=True, synthetic=True,
            source=f"wptskin {wptskin.__version__} model of {design.name}", conditions=c))
        written.append(path)
    return written
