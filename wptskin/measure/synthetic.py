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
is closed by its capacitor and the other RX coils are open (:func:`wptskin.measure.ports.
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
from dataclasses import KW_ONLY, dataclass, field
from pathlib import Path

import numpy as np

import wptskin
from wptskin.design import Design
from wptskin.errors import InputError
from wptskin.iotools.export import with_vna_noise, write_touchstone
from wptskin.iotools.sidecar import POSTURES, Conditions, Sidecar, write_sidecar
from wptskin.link import Link
from wptskin.link.bending import shape_chain
from wptskin.measure.ports import default_ports, port_impedance

__all__ = ["Experiment", "paper_experiments", "experiment_link", "experiment_ports",
           "conditions_link", "describe_conditions", "known_objects",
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
    _: KW_ONLY
    group: str
    conditions: Conditions = field(default_factory=Conditions)


def paper_experiments(design: Design, *, distances, bend_radii) -> list[Experiment]:
    """The paper's three experiments (Fig. 6a-c) for a design.

    The paper's values are :data:`wptskin.studies.PAPER_EXPERIMENTS`
    (``paper_experiments(design, **PAPER_EXPERIMENTS)``).

    Parameters
    ----------
    design : Design
        The design.
    distances : sequence of float
        The TX-RX distances of the distance series [m], each with and without joint
        units when the design has ``under_units`` metal.
    bend_radii : sequence of float
        The radii of the C and S postures of the bending series [m] (with the straight
        body, at the design's distance).

    Returns
    -------
    list of Experiment
        The distance series, the bending series, and the object series (none, the
        non-metals, and a metal pipe when the design has a ``[[metal]]`` named "pipe"),
        bending and objects without the motors.
    """
    motors = any(m.under_units for m in design.metal)
    out = []
    for d in distances:
        for units in ((False, True) if motors else (False,)):
            out.append(Experiment(f"distance_{100 * d:.1f}cm{'_units' if units else ''}",
                                  group="distance",
                                  conditions=Conditions(tx_rx_distance=d, posture="straight",
                                                        object="none", joint_units=units)))
    d0 = design.tx_rx_distance
    out.append(Experiment("bending_straight", group="bending",
                          conditions=Conditions(tx_rx_distance=d0, posture="straight",
                                                object="none", joint_units=False)))
    for shape in ("C", "S"):
        for radius in bend_radii:
            out.append(Experiment(f"bending_{shape}_{100 * radius:.0f}cm", group="bending",
                                  conditions=Conditions(tx_rx_distance=d0, posture=shape,
                                                        bend_radius=radius, object="none",
                                                        joint_units=False)))
    objects = ["none", *NON_METALS] + (["metal pipe"] if any(
        m.name == "pipe" for m in design.metal) else [])
    for name in objects:
        out.append(Experiment(f"object_{name.replace(' ', '_')}", group="objects",
                              conditions=Conditions(tx_rx_distance=d0, posture="straight",
                                                    object=name, joint_units=False)))
    return out


def experiment_ports(design: Design) -> tuple[str, str]:
    """The two ports of the synthetic files (:func:`wptskin.measure.ports.default_ports`)."""
    return default_ports(design)


# ---- the model of a measurement's conditions ----

#: What the half-space models of :data:`NON_METALS` leave out, by object.
_LEFT_OUT = {"water bottle": "; the water's permittivity (a stray capacitance on a VNA) "
                             "is outside the model"}

#: The conditions that say what the model is; ``bend_radius`` belongs to the posture.
_CONDITION_KEYS = ("tx_rx_distance", "posture", "object", "joint_units")

#: Those conditions in words.
_CONDITION_WORDS = {"tx_rx_distance": "TX-RX distance", "posture": "posture",
                    "object": "object", "joint_units": "joint units"}


def _words(name: str) -> str:
    """A name as compared: lower case, single spaces, without a leading "metal"."""
    text = " ".join(str(name).lower().replace("_", " ").split())
    return text.removeprefix("metal ")


def _cm(value: float) -> str:
    text = f"{100 * value:.2f}".rstrip("0")
    return f"{text}0 cm" if text.endswith(".") else f"{text} cm"


def known_objects(design: Design) -> list[str]:
    """The objects the model of ``design`` can place near the skin.

    "none", the half-space layers of :data:`NON_METALS`, and "metal NAME" for each of the
    design's ``[[metal]]`` objects that is not under the units (its bare name is accepted
    too, as are other spellings that differ only in case, spaces or underscores).
    """
    return ["none", *NON_METALS, *dict.fromkeys(
        m.name if m.name.lower().startswith("metal") else f"metal {m.name}"
        for m in design.metal if not m.under_units)]


def _metal_for(design: Design, name: str):
    """The design's metal object (not under the units) that stands for object ``name``.

    Returns (name of the Metal or None, whether the names agree exactly): a name agrees
    when it is the object's name up to case, spacing and a leading "metal"; otherwise a
    single object whose name is a whole-word part of the other (e.g. "pipe" for "steel
    pipe") stands for it, approximately.
    """
    key = _words(name)
    names = list(dict.fromkeys(m.name for m in design.metal if not m.under_units))
    exact = [n for n in names if _words(n) == key]
    if exact:
        return exact[0], True
    near = [n for n in names if f" {_words(n)} " in f" {key} " or f" {key} " in
            f" {_words(n)} "]
    return (near[0], False) if len(near) == 1 else (None, False)


@dataclass(frozen=True, kw_only=True)
class _Plan:
    """What the model of some conditions is, before any field is computed."""

    design: Design           # the design at the distance modelled
    posture: str
    bend_radius: float | None
    metal: tuple             # names of the design's Metal objects present
    halfspace: str | None    # a key of NON_METALS
    own: bool                # the design as written (its own straight link)
    notes: tuple


def _plan(design: Design, conditions, metal: bool, strict: bool) -> _Plan:
    c = Conditions() if conditions is None else conditions
    notes = []

    def cannot(error: str, note: str) -> None:
        if strict:
            raise InputError(error)
        notes.append(note)

    given = [k for k in _CONDITION_KEYS if getattr(c, k) is not None]
    if not given:
        notes.append("no measurement conditions are given: the model is the design as "
                     "written")
    elif len(given) < len(_CONDITION_KEYS):
        missing = [_CONDITION_WORDS[k] for k in _CONDITION_KEYS if k not in given]
        notes.append(f"the conditions do not give the {' or the '.join(missing)}: the "
                     "model takes the design's")
    distance = design.tx_rx_distance if c.tx_rx_distance is None else float(c.tx_rx_distance)
    posture = "straight" if c.posture is None else c.posture
    if posture not in POSTURES:
        raise InputError(f"`posture` must be one of {list(POSTURES)}; got {posture!r}.")
    radius = None
    if posture != "straight":
        if c.bend_radius is None:
            raise InputError(f"`bend_radius` must be given for a {posture} posture [m]; "
                             "got none.")
        radius = float(c.bend_radius)
    motors = list(dict.fromkeys(m.name for m in design.metal if m.under_units))
    present = []
    units = (metal and bool(motors)) if c.joint_units is None else bool(c.joint_units)
    if units and not motors:
        cannot("`joint_units` must come with `under_units` metal in the design; got none.",
               "the design has no metal under its units: the joint units' motors are "
               "left out")
    elif units and posture != "straight":
        cannot("joint units (metal) can be placed only on the straight body; got posture "
               f"{posture!r}.", "the model places the joint units' metal on the straight "
               f"body only: the {posture} bend is modelled without it")
    elif units:
        present += motors
    halfspace, objects = None, []
    obj = c.object
    layers = {_words(k): k for k in NON_METALS}
    if obj is None:
        objects = (list(dict.fromkeys(m.name for m in design.metal if not m.under_units))
                   if metal else [])
    elif _words(obj) in layers:
        halfspace = layers[_words(obj)]
        (layer, _), height = NON_METALS[halfspace]
        notes.append(f"{halfspace} is modelled as an ASSUMED laterally infinite "
                     f"{_cm(layer[0])} layer of {layer[1]:g} S/m, its lower face "
                     f"{_cm(height)} above the TX (magnetic coupling only)"
                     f"{_LEFT_OUT.get(halfspace, '')}")
    elif _words(obj) != "none":
        name, exact = _metal_for(design, obj)
        error = f"`object` must be one of {known_objects(design)}; got {obj!r}."
        if name is None and str(obj).lower().startswith("metal"):
            cannot(error, f"the design has no metal object named {_words(obj)!r}: the "
                          f"{obj} is left out of the model")
        elif name is None:
            cannot(error, f"the model does not know the object {obj!r} (it knows "
                          f"{', '.join(known_objects(design))}): it is left out")
        else:
            if not exact:
                cannot(error, f"the object {obj!r} is modelled as the design's metal "
                              f"{name!r}")
            objects = [name]
    if objects and posture != "straight":
        cannot("metal objects can be placed only on the straight body; got posture "
               f"{posture!r}.", "the model places metal objects on the straight body "
               f"only: the {posture} bend is modelled without {', '.join(objects)}")
        objects = []
    present += objects
    everything = set(m.name for m in design.metal) if metal else set()
    own = (distance == design.tx_rx_distance and posture == "straight"
           and halfspace is None and set(present) == everything)
    if distance != design.tx_rx_distance:
        design = dataclasses.replace(design, tx_rx_distance=distance)
    return _Plan(design=design, posture=posture, bend_radius=radius, metal=tuple(present),
                 halfspace=halfspace, own=own, notes=tuple(notes))


def conditions_link(design: Design, conditions: Conditions | None = None,
                    metal: bool = False, *, link: Link | None = None,
                    strict: bool = False) -> tuple[Link, tuple[str, ...]]:
    """The model of a design under a measurement's conditions, and what it cannot show.

    Parameters
    ----------
    design : Design
        The design measured.
    conditions : Conditions or None, optional
        What the measurement was taken under (a sidecar's ``[conditions]``,
        :mod:`wptskin.iotools.sidecar`); a condition that is None, or ``conditions``
        None, is the design's own: its distance, the straight body, and either free space
        or (``metal``) all of its ``[[metal]]`` objects.
    metal : bool, optional
        Whether the design's own environment has its metal objects present (the
        calibration request's ``metal``, ``wptskin calibrate --metal``); default free
        space.
    link : Link, optional
        The design's own link, ``Link.from_design(design, bodies=design.bodies() if
        metal else ())``, returned as it is when the conditions are the design's own
        (it saves computing it again).
    strict : bool, optional
        Raise where the model cannot represent a condition, instead of leaving it out
        with a note (the synthetic files must be the model of what they say).

    Returns
    -------
    link : Link
        The model: the RX at the condition's ``distance`` [m] (centreline to
        centreline; metal under the units moves with it), the coils on the C or S
        backbone of ``bend_radius`` [m] (:func:`wptskin.link.bending.shape_chain`), the
        design's ``under_units`` metal if ``joint_units``, the object: "wood" or "water
        bottle" as the ASSUMED half-space layers of :data:`NON_METALS`, any other name
        as the design's ``[[metal]]`` object of that name ("metal pipe" is the object
        named "pipe"; see :func:`known_objects`).
    notes : tuple of str
        One plain sentence for each condition the model leaves out or approximates (an
        unknown object, metal on a bent body, a half-space standing for an object, no
        conditions at all); empty when the model is the conditions as given.

    Raises
    ------
    InputError
        A posture not among :data:`~wptskin.iotools.sidecar.POSTURES` or a bend without
        its radius; with ``strict``, any condition the model cannot represent.

    Notes
    -----
    Metal objects are placed for the straight body (:meth:`wptskin.design.Design.
    bodies`): on a C or S posture they are left out, with a note. The half-space's
    plane is parallel to the skin, which a bend in the skin's plane keeps.
    """
    plan = _plan(design, conditions, metal, strict)
    if (plan.own and link is not None and link.design is design and link.halfspace is None
            and len(link.bodies) == len(design.bodies() if metal else ())):
        return link, plan.notes
    d = plan.design
    coils = None if plan.posture == "straight" else d.coils(
        shape_chain(d, plan.posture, plan.bend_radius))
    bodies = [b for name in plan.metal for b in d.bodies(name)]
    model = Link.from_design(d, coils, bodies)
    if plan.halfspace is not None:
        model = dataclasses.replace(model, halfspace=NON_METALS[plan.halfspace])
    return model, plan.notes


def describe_conditions(design: Design, conditions: Conditions | None = None,
                        metal: bool = False) -> str:
    """What :func:`conditions_link` models, in words.

    For example ``"model at 1.0 cm, straight, with the joint units' metal (motors)"``:
    the distance, the posture and what is near the coils ("free space" for nothing);
    the arguments are those of :func:`conditions_link`.
    """
    plan = _plan(design, conditions, metal, strict=False)
    shape = ("straight" if plan.posture == "straight" else
             f"{plan.posture} bend of radius {_cm(plan.bend_radius)}")
    under = {m.name for m in design.metal if m.under_units}
    motors = [n for n in plan.metal if n in under]
    parts = [f"with the joint units' metal ({', '.join(motors)})"] if motors else []
    parts += [f"with the design's metal {n!r}" for n in plan.metal if n not in under]
    if plan.halfspace is not None:
        parts.append(f"with {plan.halfspace} (a layer above the skin)")
    return (f"model at {_cm(plan.design.tx_rx_distance)}, {shape}, "
            + (", ".join(parts) or "free space"))


def experiment_link(design: Design, experiment: Experiment) -> Link:
    """The model of the set-up of one experiment.

    :func:`conditions_link` of its conditions, strictly: a condition the model cannot
    represent is an :class:`~wptskin.errors.InputError`, since a synthetic file must be
    the model of what its sidecar says.
    """
    return conditions_link(design, experiment.conditions, strict=True)[0]


def synthetic_impedance(design: Design, experiment: Experiment,
                        frequency=SYNTHETIC_FREQUENCIES) -> np.ndarray:
    """The noise-free port impedance of an experiment, shape (F, 2, 2) [ohm]."""
    return port_impedance(experiment_link(design, experiment), frequency,
                          experiment_ports(design))


def _seed(name: str) -> int:
    return int.from_bytes(hashlib.sha256(name.encode()).digest()[:4], "little")


def write_synthetic(design: Design, directory, experiments,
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
    experiments : sequence of Experiment
        The cases (the paper's: :func:`paper_experiments` with
        :data:`wptskin.studies.PAPER_EXPERIMENTS`).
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
    from wptskin.runtime.progress import progress as progress_bar

    experiments = list(experiments)
    directory = Path(directory)
    for e in experiments:
        for suffix in (".s2p", ".toml"):
            if (directory / f"{e.name}{suffix}").exists():
                raise InputError("synthetic files are never overwritten; got an existing "
                                 "file.", path=str(directory / f"{e.name}{suffix}"))
    ports = experiment_ports(design)
    freq = np.asarray(frequency, dtype=float)
    written = []
    for e in progress_bar(experiments, "synthetic files", "file", enabled=progress):
        z = with_vna_noise(freq, synthetic_impedance(design, e, freq), noise, _seed(e.name))
        c = e.conditions
        what = (f"distance {100 * c.tx_rx_distance:g} cm, posture {c.posture}"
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
