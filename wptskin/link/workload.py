"""How big a design's link computation is, estimated before it starts.

A design far beyond the usual (a TX of 10,000 turns) makes the link's two costly steps
grow with the square of its wire: the inductance matrix (the Neumann integral over every
pair of straight segments, :mod:`wptskin.em.inductance`) and each coil's proximity
effect (the field of every segment at every sample point along the wire, and the search
for its local cross-section, :func:`wptskin.em.ac_resistance`). The exact proximity
solution then solves each distinct cross-section of each winding
(:mod:`wptskin.em.multipole`), which costs nothing like as much for a long winding
(its turns repeat a few neighbourhoods) but most of a small design's time.
:func:`workload` counts all three from the design's geometry alone and turns them into
seconds and bytes with the rates below, so that a command can say how big the work is
before it starts (:meth:`Workload.summary`).

The rates were measured on a shared two-core machine (2026, numpy 2, numba 0.68); on
another the seconds scale, the counts do not. The cross-section solves are timed with
one BLAS thread, as they now run (:func:`wptskin.runtime.blas.one_blas_thread`): with
numpy's default of one thread a core, their small dense solves took 10 to 20 times as
long on this machine while other work kept both cores busy (the shipped design's link
5.3 s instead of 0.3 s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Workload", "workload", "NEUMANN_PAIRS_PER_SECOND", "FIELD_PAIRS_PER_SECOND",
           "BYTES_PER_SAMPLE", "LARGE_SECONDS", "LINK_SECONDS", "SECTION_SECONDS",
           "SECTION_UNITS_PER_SECOND", "LINK_GRIDS"]

#: Segment pairs of the Neumann integral per second (``neumann_self_sum``, 6,000 segments
#: of a stacked 1 mm wire: 4.2e6 /s).
NEUMANN_PAIRS_PER_SECOND = 4e6
#: Sample-segment pairs per second of each of the proximity effect's two scans (the
#: Biot-Savart field 7.9e6 /s, the cross-section search 8.6e6 /s; a 100-turn TX).
FIELD_PAIRS_PER_SECOND = 8e6
#: Peak memory of the proximity effect per sample point of the wire [bytes] (tracemalloc
#: over the field and the cross-section search of a 100-turn TX: 552 B).
BYTES_PER_SAMPLE = 550.0
#: Work estimated above this many seconds is announced before it starts [s].
LARGE_SECONDS = 30.0
#: The fixed part of a link evaluation: the circuit, the efficiencies, the band and the
#: inductances of small coils (``Link.from_design`` and ``link_summary`` of
#: coil_designs/examples/parallel_tuned.toml, whose proximity work is nil: 0.17 s CPU).
LINK_SECONDS = 0.15
#: Each class of cross-section of a winding (:func:`_cross_section_classes`) at each
#: frequency grid costs SECTION_SECONDS plus F (2 N M)^3 / SECTION_UNITS_PER_SECOND, for
#: N wires at multipole order M and F frequencies (the size of the dense system solved,
#: cubed). Fitted by least squares to the time spent in the solves of the links of the
#: shipped design, the five example designs and the shipped design with a 10- and a
#: 30-turn TX (one BLAS thread; 0.03 to 0.5 s each, the fit within a factor 2.2 of each:
#: the extra cross-sections at a winding's ends and leads, and a multipole order the
#: solution doubles, are not counted one by one).
SECTION_SECONDS = 7e-3
SECTION_UNITS_PER_SECOND = 1.4e9
#: The frequency grids a link evaluation solves the cross-sections at: the design
#: frequency, and the band's Chebyshev nodes (:func:`wptskin.link.link_summary`).
LINK_GRIDS = (1, 7)


@dataclass(frozen=True, kw_only=True)
class Workload:
    """The size of a design's link computation.

    Attributes
    ----------
    coils : tuple of str
        The coils' names.
    segments : tuple of int
        Straight segments of each coil.
    samples : tuple of int
        Sample points of each coil's proximity effect (0 where it is not computed).
    inductance_pairs : float
        Segment pairs of the inductance matrix (each unordered pair once).
    field_pairs : float
        Sample-segment pairs of the proximity effects, summed over the coils.
    cross_sections : tuple of tuple of int
        (wires, multipole order) of each class of cross-section the exact proximity
        solution solves, over the design's windings (empty for another model).
    cross_section_seconds : float
        Estimated time of their solves at the link's frequency grids [s].
    seconds : float
        Estimated time of the whole link evaluation [s].
    memory : float
        Estimated peak memory of the largest coil's proximity effect [bytes].
    """

    coils: tuple
    segments: tuple
    samples: tuple
    inductance_pairs: float
    field_pairs: float
    cross_sections: tuple
    cross_section_seconds: float
    seconds: float
    memory: float

    @property
    def large(self) -> bool:
        """Whether the work is estimated above :data:`LARGE_SECONDS`."""
        return self.seconds > LARGE_SECONDS

    def summary(self) -> str:
        """One line: the largest coil, the pairs, the estimated time and memory."""
        i = int(np.argmax(self.segments))
        return (f"{self.coils[i]} has {self.segments[i]:,} segments and "
                f"{self.samples[i]:,} wire samples: {self.inductance_pairs:.2g} segment "
                f"pairs for the inductances and {self.field_pairs:.2g} sample-segment pairs "
                f"for the proximity effect, about {_duration(self.seconds)} and "
                f"{self.memory / 2**30:.2g} GiB")


def _duration(seconds: float) -> str:
    """``seconds`` in the largest unit that keeps it above 1 (s, min, h, days)."""
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= size:
            return f"{seconds / size:.2g} {unit}"
    return f"{seconds:.2g} s"


def _samples(f, piece_radii: float, nodes: int) -> int:
    """Sample points of a filament's proximity effect (as :func:`wptskin.em.ac_resistance`)."""
    pieces = np.maximum(1, np.ceil(f.segment_lengths / (piece_radii * f.wire_radius) - 1e-9))
    return int(nodes * pieces.sum())


def _cross_section_classes(winding, frequency: float) -> list[tuple[int, int]]:
    """(wires, multipole order) of each neighbourhood across the turns of a winding.

    Turn i of T has min(i, k) neighbours on one side and min(T - 1 - i, k) on the other,
    k the turns closer than CROSS_SECTION_RADII wire radii at the winding's pitch
    (:mod:`wptskin.em.resistance`); a class is one such pair, either way round, with at
    least one neighbour. Its order is the a-priori order of that line of wires at
    ``frequency``, as the solution starts from it (:func:`wptskin.em.multipole.first_order`).
    """
    from wptskin.em.multipole import first_order
    from wptskin.em.resistance import CROSS_SECTION_RADII

    a, pitch, c = winding.wire_radius, winding.pitch, winding.conductor
    turns = int(np.ceil(winding.turns - 1e-9))
    k = min(turns - 1, int(np.floor(CROSS_SECTION_RADII * a / pitch * (1 - 1e-9))))
    ends = set(range(min(turns, k + 1))) | set(range(max(0, turns - 1 - k), turns))
    pairs = sorted({tuple(sorted((min(i, k), min(turns - 1 - i, k)))) for i in ends})
    out = []
    for left, right in pairs:
        wires = 1 + left + right
        if wires < 2:
            continue
        z = (np.arange(wires) - left) * pitch + 0j
        out.append((wires, first_order(z, a, c.conductivity, c.relative_permeability,
                                       frequency)))
    return out


def _section_seconds(classes) -> float:
    """Estimated time of the solves of ``classes`` at the frequency grids LINK_GRIDS [s]."""
    return float(sum(SECTION_SECONDS + grid * (2 * wires * order) ** 3
                     / SECTION_UNITS_PER_SECOND
                     for wires, order in classes for grid in LINK_GRIDS))


def workload(design) -> Workload:
    """The size of the link computation of ``design``, from its coils' geometry.

    Parameters
    ----------
    design : Design
        The design.

    Returns
    -------
    Workload
        The counts, and the time and memory they take at the rates of this module:
        LINK_SECONDS, the inductance pairs at NEUMANN_PAIRS_PER_SECOND, the proximity
        effect's two scans at FIELD_PAIRS_PER_SECOND and, for the exact proximity
        solution, the cross-section solves of each distinct winding.
    """
    from wptskin.em.resistance import PROXIMITY_NODES, PROXIMITY_PIECE_RADII

    coils = design.coils()
    segments = tuple(len(f.segments) for f in coils)
    proximity = design.proximity != "none"
    samples = tuple(_samples(f, PROXIMITY_PIECE_RADII, PROXIMITY_NODES) if proximity else 0
                    for f in coils)
    inductance_pairs = sum(segments) ** 2 / 2  # every pair of the coils' segments, once
    field_pairs = float(sum(s * n for s, n in zip(samples, segments, strict=True)))
    classes = ()
    if design.proximity == "exact":
        windings = [design.tx, design.rx]
        if design.drive_loop is not None:
            windings.append(design.drive_loop.winding)
        distinct = list(dict.fromkeys(windings))  # the RX of every unit is solved once
        classes = tuple(c for w in distinct
                        for c in _cross_section_classes(w, design.frequency))
    sections = _section_seconds(classes)
    seconds = (LINK_SECONDS + inductance_pairs / NEUMANN_PAIRS_PER_SECOND
               + 2 * field_pairs / FIELD_PAIRS_PER_SECOND + sections)
    return Workload(coils=tuple(f.name for f in coils), segments=segments, samples=samples,
                    inductance_pairs=float(inductance_pairs), field_pairs=field_pairs,
                    cross_sections=classes, cross_section_seconds=sections,
                    seconds=float(seconds),
                    memory=float(BYTES_PER_SAMPLE * max(samples, default=0)))
