"""Named measures of a link's efficiency: which ports, which receivers, which capacitors.

"The efficiency" of a skin depends on how it is measured, and the answers differ by many
points: one TX-RX pair on a VNA or every receiver at once, the TX port driven or the TX
a resonator driven through the drive loop, the capacitors re-tuned to the coils as they
are or kept from the straight, metal-free body. Every result of wptskin names its
measure with this vocabulary (``docs/nomenclature.rst``):

========================  =================================================================
``pair_direct``           one TX-RX pair as a two-port, the TX port driven, the other
                          receivers removed, maximum over complex loads: the paper's FEKO
                          and VNA measure
``pair_loop``             one TX-RX pair, the TX a resonator driven through the drive loop
                          (the other receivers removed), maximum over complex loads
``joint_direct``          all receivers together, the TX port driven, maximum over their
                          complex loads jointly
``joint_loop``            all receivers together, driven through the drive loop
========================  =================================================================

and the tuning: ``matched`` (capacitors re-tuned to the coils as they are, metal near
included) or ``fixed`` (capacitors kept from the straight, metal-free body, as in a robot
tuned once and then bent or brought near metal). With the TX port driven and complex
loads, no lossless capacitor changes the maximum (a series element at the source, a
shunt or series one at a load is absorbed by the optimal load), so the tuning matters
for the ``_loop`` measures only: there the TX's capacitor closes the resonator.

Examples
--------
>>> from wptskin.iotools import read_design
>>> from wptskin.link import Link
>>> link = Link.from_design(read_design("coil_designs/kanada2025.toml"))
>>> [round(float(e), 4) for e in efficiency(link, "pair_direct")]
[0.7889, 0.789, 0.8097]
>>> round(float(efficiency(link, "joint_loop/fixed")), 4)
0.7793
>>> str(Measure.parse("joint_loop/fixed"))
'joint_loop (fixed)'
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin.circuit.efficiency import max_efficiency_z
from wptskin.circuit.network import network_max_efficiency
from wptskin.design import Design
from wptskin.errors import InputError
from wptskin.link.model import Link

__all__ = ["MEASURES", "TUNINGS", "Measure", "default_measure", "efficiency",
           "measure_capacitances"]

#: The measures of a link's efficiency, by name: what is driven and what is loaded.
MEASURES = {
    "pair_direct": "one TX-RX pair as a two-port, the TX port driven, the other receivers "
                   "removed, maximum over complex loads (what a VNA on the two coils "
                   "measures)",
    "pair_loop": "one TX-RX pair, the TX a resonator driven through the drive loop, the "
                 "other receivers removed, maximum over complex loads",
    "joint_direct": "all receivers together, the TX port driven, maximum over their "
                    "complex loads jointly",
    "joint_loop": "all receivers together, the TX a resonator driven through the drive "
                  "loop, maximum over their complex loads jointly",
}

#: What the capacitors are, by name.
TUNINGS = {
    "matched": "capacitors re-tuned to the coils as they are",
    "fixed": "capacitors kept from the straight, metal-free body",
}


@dataclass(frozen=True, kw_only=True)
class Measure:
    """A measure of a link's efficiency: a name of :data:`MEASURES` and a tuning.

    Parameters
    ----------
    name : str
        ``"pair_direct"``, ``"pair_loop"``, ``"joint_direct"`` or ``"joint_loop"``.
    tuning : str, optional
        ``"matched"`` (default) or ``"fixed"`` (:data:`TUNINGS`).

    Raises
    ------
    InputError
        For a name or tuning not among those.
    """

    name: str
    tuning: str = "matched"

    def __post_init__(self):
        if self.name not in MEASURES:
            raise InputError(f"`measure` must be one of {', '.join(MEASURES)}; got "
                             f"{self.name!r}.")
        if self.tuning not in TUNINGS:
            raise InputError(f"the tuning of a measure must be one of "
                             f"{', '.join(TUNINGS)}; got {self.tuning!r}.")

    @classmethod
    def parse(cls, text) -> Measure:
        """A measure from ``"NAME"`` or ``"NAME/TUNING"`` (e.g. ``"joint_loop/fixed"``).

        A :class:`Measure` is returned as it is.
        """
        if isinstance(text, Measure):
            return text
        if not isinstance(text, str):
            raise InputError(f"`measure` must be a string such as 'pair_direct' or "
                             f"'joint_loop/fixed'; got {text!r}.")
        name, _, tuning = text.strip().partition("/")
        return cls(name=name.strip(), tuning=tuning.strip() or "matched")

    @property
    def joint(self) -> bool:
        """All receivers together (else one TX-RX pair at a time)."""
        return self.name.startswith("joint")

    @property
    def via_loop(self) -> bool:
        """The TX driven through the drive loop (else its own port is driven)."""
        return self.name.endswith("_loop")

    @property
    def description(self) -> str:
        """The measure in words: what is driven and loaded, and the capacitors."""
        return f"{MEASURES[self.name]}; {TUNINGS[self.tuning]}"

    def __str__(self) -> str:
        return f"{self.name} ({self.tuning})"


def default_measure(design: Design) -> Measure:
    """How the design is driven: ``joint_loop`` with a drive loop, else ``joint_direct``."""
    return Measure(name="joint_loop" if design.drive_loop is not None else "joint_direct")


def measure_capacitances(link: Link, tuning: str, reference: Link | None = None) -> dict:
    """The capacitors of a measure's tuning for a link [F] (:meth:`Link.capacitances`).

    Parameters
    ----------
    link : Link
        The link as it is (bent, with metal near, ...).
    tuning : {"matched", "fixed"}
        ``"matched"``: every capacitor the design does not fix resonates its coil's
        effective self-inductance Im Z_ii / omega at the tuning frequency, the
        environment (metal, a half-space) included; ``"fixed"``: the capacitors of
        ``reference``.
    reference : Link, optional
        The straight, metal-free body (default ``Link.from_design(link.design)``).

    Returns
    -------
    dict
        ``{"series", "parallel", "across_coil"}``, each shape (n,) [F].
    """
    if tuning not in TUNINGS:
        raise InputError(f"the tuning of a measure must be one of {', '.join(TUNINGS)}; got "
                         f"{tuning!r}.")
    if tuning == "fixed":
        reference = Link.from_design(link.design) if reference is None else reference
        return reference.capacitances()
    if not (link.bodies or link.halfspace) or link.design.tuning is None:
        return link.capacitances()
    f0 = link.design.tuning.frequency or link.design.frequency
    z = link.coil_impedance(np.array([f0]))[0]
    return link.capacitances(inductance=np.diag(z).imag / (2 * np.pi * f0))


def efficiency(link: Link, measure, frequency: float | None = None,
               reference: Link | None = None) -> np.ndarray:
    """The maximum efficiency of a link in a named measure.

    Parameters
    ----------
    link : Link
        The link (straight or bent, with or without metal).
    measure : Measure or str
        The measure (:class:`Measure`, or ``"NAME"`` / ``"NAME/TUNING"``).
    frequency : float, optional
        The frequency [Hz] (default the design's).
    reference : Link, optional
        The straight, metal-free body whose capacitors a ``fixed`` measure keeps
        (default ``Link.from_design(link.design)``).

    Returns
    -------
    ndarray
        A pair measure: shape (n_rx,), the efficiency of the TX with each RX alone, in
        the order of ``link.indices("rx")``; a joint measure: shape (), the total
        efficiency into all RX [1].

    Raises
    ------
    InputError
        For an unknown measure, or a ``_loop`` measure of a design without a drive loop.
    """
    measure = Measure.parse(measure)
    f = np.array([link.design.frequency if frequency is None else float(frequency)])
    caps = measure_capacitances(link, measure.tuning, reference)
    tx, rx = 0, link.indices("rx")
    if not measure.via_loop:
        if measure.joint:
            z = link.impedance(f, only=[tx, *rx], capacitances=caps)[0]
            return np.asarray(network_max_efficiency(z, 0, list(range(1, len(rx) + 1)))
                              .efficiency, dtype=float)
        return np.array([float(max_efficiency_z(link.impedance(
            f, only=[tx, i], capacitances=caps)[0]).efficiency) for i in rx])
    drive = link.indices("drive")
    if not drive:
        raise InputError(f"`measure` {measure.name!r} needs a drive loop; the design "
                         f"{link.design.name!r} has none (use "
                         f"{measure.name.replace('_loop', '_direct')!r}).")
    c_tx = caps["series"][tx] + caps["parallel"][tx]  # a design with a loop tunes its TX
    termination = {0: 1 / (2j * np.pi * f[0] * c_tx)}
    if measure.joint:
        keep = [tx, *rx, drive[0]]
        z = link.impedance(f, without=[tx], only=keep, capacitances=caps)[0]
        return np.asarray(network_max_efficiency(z, len(keep) - 1, list(range(1, len(rx) + 1)),
                                                 termination).efficiency, dtype=float)
    return np.array([float(network_max_efficiency(link.impedance(
        f, without=[tx], only=[tx, i, drive[0]], capacitances=caps)[0], 2, [1],
        termination).efficiency) for i in rx])
