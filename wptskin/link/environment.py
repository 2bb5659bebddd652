"""What conducting objects near the coils do to the link.

Level 3: the design's objects (:meth:`wptskin.design.Design.bodies`) are meshed and their
eddy currents reduce into the coils' impedance matrix (:func:`wptskin.em.metal_impedance`,
through :class:`wptskin.link.Link`); the link is then evaluated as without them. The
tuning capacitors stay those chosen without the object, as in a robot tuned in free space
and then brought near metal.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from wptskin._display import Display
from wptskin.design import Design
from wptskin.errors import InputError, deprecated_alias
from wptskin.link.drive import drive_configuration
from wptskin.link.measures import Measure, efficiency
from wptskin.link.model import Link
from wptskin.link.summary import link_summary
from wptskin.runtime.progress import progress

__all__ = ["MetalEffect", "metal_effects", "WidthPoint", "WidthStudy", "loop_for_width",
           "width_study", "pipe_study", "ferrite_study"]


@dataclass(frozen=True, repr=False, kw_only=True)
class MetalEffect(Display):
    """The link with one set of conducting objects present.

    Attributes
    ----------
    name : str
        "no metal", an object's name, or "all".
    inductance : ndarray, shape (n,)
        Self-inductance of each coil [H].
    resistance : ndarray, shape (n,)
        AC resistance of each coil, eddy losses included [ohm].
    coupling : ndarray, shape (n_rx,)
        k between the TX and each RX [1].
    resonance_shift : ndarray, shape (n,)
        Shift of each coil's resonance with its (unchanged) tuning capacitor,
        f0 (sqrt(L0 / L) - 1) [Hz]; 0 for untuned coils.
    joint_as_driven : float
        ``joint_loop`` if the design has a drive loop, else ``joint_direct``
        (:mod:`wptskin.link.measures`): the maximum total efficiency into all RX, loads
        matched, the tuning capacitors those chosen without metal [1].
    fixed_efficiency : float
        The total efficiency into all RX, driven as the design is, with the capacitors
        *and* the loads of the metal-free body kept [1] (not a maximum).
    """

    name: str
    inductance: np.ndarray
    resistance: np.ndarray
    coupling: np.ndarray
    resonance_shift: np.ndarray
    joint_as_driven: float
    fixed_efficiency: float

    # The old name, deprecated (one name per measure, issue 18); kept one release.
    max_efficiency = deprecated_alias("MetalEffect", "max_efficiency", "joint_as_driven")


def metal_effects(design: Design) -> list[MetalEffect]:
    """The link without metal, with each of the design's objects alone, and with all.

    Parameters
    ----------
    design : Design
        A design with ``[[metal]]`` objects.

    Returns
    -------
    list of MetalEffect
        "no metal" first, then one per object name, then "all" (if more than one).
    """
    bare = Link.from_design(design)
    names = list(dict.fromkeys(m.name for m in design.metal))
    cases = [("no metal", [])] + [(n, design.bodies(n)) for n in names]
    if len(names) > 1:
        cases.append(("all", design.bodies()))
    f0 = np.array([design.frequency])
    via = bool(bare.indices("drive"))
    reference = drive_configuration(bare, f0, via)
    loads = reference.optimal_loads()
    l0 = np.diag(bare.inductance(f0)[0])
    caps = bare.capacitances()
    tuned = (caps["series"] + caps["parallel"]) > 0
    out = []
    for name, bodies in progress(cases, "metal", "case"):
        link = Link(design=design, coils=bare.coils, roles=bare.roles, external=bare.external,
                    bodies=tuple(bodies))
        z = link.coil_impedance(f0)[0]
        omega = 2 * np.pi * design.frequency
        inductance = np.diag(z).imag / omega
        rx = link.indices("rx")
        lmat = z.imag / omega
        coupling = lmat[0, rx] / np.sqrt(inductance[0] * inductance[rx])
        best = link_summary(design, link, band=False).joint_as_driven
        used = drive_configuration(link, f0, via)
        fixed = float(used.efficiency(0, loads).efficiency)
        shift = np.where(tuned, design.frequency * (np.sqrt(l0 / inductance) - 1), 0.0)
        out.append(MetalEffect(name=name, inductance=inductance, resistance=np.diag(z).real,
                               coupling=coupling, resonance_shift=shift,
                               joint_as_driven=float(best), fixed_efficiency=fixed))
    return out


@dataclass(frozen=True, repr=False, kw_only=True)
class WidthPoint(Display):
    """One TX width of :func:`width_study`.

    Attributes
    ----------
    width : float
        The TX width [m].
    efficiency : float
        The study's measure without metal [1].
    efficiency_with_metal : float
        The same with the study's metal objects present; NaN without any [1].
    loop_side : float or None
        The drive loop's side at this width [m] (a ``_loop`` measure), else None.
    loop_coupling : float or None
        k between the drive loop and the TX at this width [1] (a ``_loop`` measure).
    """

    width: float
    efficiency: float
    efficiency_with_metal: float
    loop_side: float | None = None
    loop_coupling: float | None = None


@dataclass(frozen=True, repr=False, kw_only=True)
class WidthStudy(Display):
    """The maximum efficiency against the TX width, in one named measure.

    Attributes
    ----------
    measure : Measure
        The measure (:mod:`wptskin.link.measures`).
    unit : str or None
        The joint unit whose RX a pair measure takes (None for a joint measure).
    metal : tuple of str
        The names of the objects present in ``efficiency_with_metal``.
    loop_rule : str or None
        How the drive loop follows the TX width (a ``_loop`` measure).
    points : tuple of WidthPoint
        One per width, in the order given.
    """

    _display_fields = ("measure", "unit", "metal", "loop_rule", "points")

    measure: Measure
    unit: str | None
    metal: tuple
    loop_rule: str | None
    points: tuple

    def best(self, with_metal: bool = False) -> WidthPoint:
        """The width of the highest efficiency, without (or with) the metal."""
        values = [p.efficiency_with_metal if with_metal else p.efficiency for p in self.points]
        return self.points[int(np.nanargmax(values))]

    def to_json(self) -> dict:
        """``{"measure", "tuning", "unit", "metal", "loop_rule", "units", "rows"}`` in SI.

        ``units`` gives each row key's SI unit (efficiencies and k are fractions, "1").
        """
        units = {"width": "m", "efficiency": "1", "efficiency_with_metal": "1"}
        rows = []
        for p in self.points:
            row = {"width": p.width, "efficiency": p.efficiency,
                   "efficiency_with_metal": p.efficiency_with_metal}
            if p.loop_side is not None:
                row |= {"loop_side": p.loop_side, "loop_coupling": p.loop_coupling}
                units |= {"loop_side": "m", "loop_coupling": "1"}
            rows.append(row)
        return {"measure": self.measure.name, "tuning": self.measure.tuning,
                "unit": self.unit, "metal": list(self.metal), "loop_rule": self.loop_rule,
                "units": units, "rows": rows}


def loop_for_width(design: Design, width: float):
    """The design's drive loop resized for a TX of ``width`` [m], and the rule in words.

    The loop keeps its clearance to the TX's long edges: side = width - (W - s) for the
    design's TX width W and loop side s (the paper's 3 cm loop in a 4 cm TX: width -
    1 cm), so that it fills the TX as it does in the design; its turns, pitch, wire,
    position and height stay.

    Raises
    ------
    InputError
        If the design has no drive loop, or the loop would have no room for its turns.
    """
    loop = design.drive_loop
    if loop is None:
        raise InputError(f"the design {design.name!r} has no drive loop to resize.")
    clearance = design.tx.width - loop.winding.width
    side = width - clearance
    inner = side - 2 * (loop.winding.turns - 1) * loop.winding.pitch
    if inner <= 2 * loop.winding.wire_radius:
        raise InputError(f"a drive loop of side {side * 100:.3g} cm (TX width "
                         f"{width * 100:.3g} cm less the design's "
                         f"{clearance * 100:.3g} cm) has no room for its "
                         f"{loop.winding.turns:g} turns.")
    winding = dataclasses.replace(loop.winding, length=side, width=side)
    rule = (f"the drive loop's side is the TX width less {clearance * 100:.3g} cm (the "
            "design's clearance), its turns and place kept")
    return dataclasses.replace(loop, winding=winding), rule


def _picked(values, index: int | None) -> float:
    """A joint measure's value, or a pair measure's for the RX at ``index``."""
    values = np.asarray(values)
    return float(values if index is None else values[index])


def width_study(design: Design, widths, metal=None, measure="pair_direct",
                unit: str | None = None) -> WidthStudy:
    """Maximum efficiency against the TX width, without and with metal (the paper's 3c).

    Parameters
    ----------
    design : Design
        The design; its TX width is varied, all else kept (a drive loop in the measure
        follows the width by :func:`loop_for_width`, never held fixed).
    widths : sequence of float
        TX widths [m] (:func:`wptskin.studies.width_values` gives the design's).
    metal : str or sequence of str, optional
        The names of the design's objects present in the "with" case; default its
        ``under_units`` objects (the motors), else all of them. A design without metal
        gives NaN for "with".
    measure : Measure or str, optional
        The measure (:mod:`wptskin.link.measures`); default ``"pair_direct"``, the paper's:
        one TX-RX pair, the TX port driven, the other receivers removed.
    unit : str, optional
        The joint unit of a pair measure (default the first).

    Returns
    -------
    WidthStudy
        The efficiency at every width, with the measure, the unit, the metal, and for a
        ``_loop`` measure the loop's side and its coupling to the TX at every width (NaN
        efficiencies where the TX is too narrow for the loop's turns).

    Raises
    ------
    InputError
        For an unknown measure, metal name or unit, or a ``_loop`` measure without a
        drive loop.
    """
    measure = Measure.parse(measure)
    names = [m.name for m in design.metal]
    if metal is None:
        chosen = [m.name for m in design.metal if m.under_units] or names
    else:
        chosen = [metal] if isinstance(metal, str) else list(metal)
        unknown = [n for n in chosen if n not in names]
        if unknown:
            raise InputError(f"`metal` must name the design's objects ({', '.join(names)}); "
                             f"got {unknown}.")
    chosen = list(dict.fromkeys(chosen))
    units = [u.name for u in design.units]
    if unit is not None and unit not in units:
        raise InputError(f"`unit` must be one of {units}; got {unit!r}.")
    pick = None if measure.joint else units.index(unit or units[0])
    if measure.via_loop and design.drive_loop is None:
        raise InputError(f"`measure` {measure.name!r} needs a drive loop; the design "
                         f"{design.name!r} has none.")
    rule, points = None, []
    for width in progress(widths, "width study", "width"):
        variant = dataclasses.replace(design, tx=dataclasses.replace(design.tx, width=width),
                                      metal=tuple(m for m in design.metal if m.name in chosen))
        side = k_loop = None
        if measure.via_loop:
            try:
                loop, rule = loop_for_width(design, width)
            except InputError:  # a TX too narrow for the loop's turns: no value
                points.append(WidthPoint(width=float(width), efficiency=float("nan"),
                                         efficiency_with_metal=float("nan")))
                continue
            variant = dataclasses.replace(variant, drive_loop=loop)
            side = loop.winding.width
        bare = Link.from_design(variant)
        if measure.via_loop:
            drive = bare.indices("drive")[0]
            k_loop = float(bare.external[0, drive] / np.sqrt(
                np.diag(bare.inductance(design.frequency)[0])[[0, drive]].prod()))

        without = _picked(efficiency(bare, measure, reference=bare), pick)
        with_ = float("nan")
        if chosen:
            near = Link(design=variant, coils=bare.coils, roles=bare.roles,
                        external=bare.external, bodies=tuple(variant.bodies()))
            with_ = _picked(efficiency(near, measure, reference=bare), pick)
        points.append(WidthPoint(width=float(width), efficiency=without,
                                 efficiency_with_metal=with_, loop_side=side,
                                 loop_coupling=k_loop))
    return WidthStudy(measure=measure, unit=None if pick is None else units[pick],
                      metal=tuple(chosen), loop_rule=rule, points=tuple(points))


def pipe_study(design: Design, radii=(0.01, 0.015, 0.02, 0.03),
               heights=(0.02, 0.03, 0.05), name: str = "pipe"):
    """Efficiency drop caused by the design's pipe against its radius and height.

    Parameters
    ----------
    design : Design
        A design with a ``[[metal]]`` pipe called ``name``.
    radii, heights : sequence of float, optional
        Pipe radii and heights of its axis above the TX [m]; a height below the radius
        plus 5 mm (the pipe would touch the skin) is skipped.
    name : str, optional
        The pipe's name in the design.

    Returns
    -------
    list of (radius [m], height [m], drop [1])
        The maximum total efficiency without the pipe minus that with it.
    """
    pipe = next(m for m in design.metal if m.name == name)
    reference = metal_effects(dataclasses.replace(design, metal=(pipe,)))[0].joint_as_driven
    out = []
    for radius in radii:
        for height in heights:
            if height < radius + 0.005:
                continue
            moved = dataclasses.replace(pipe, size=(radius, *pipe.size[1:]), height=height)
            effect = metal_effects(dataclasses.replace(design, metal=(moved,)))[1]
            out.append((float(radius), float(height), reference - effect.joint_as_driven))
    return out


def ferrite_study(design: Design, height: float, metal: str = "stainless_304",
                  ferrite=((0.001, 0.01, 100.0), (0.001, 0.01, 150.0 - 3.0j))):
    """How much a ferrite sheet recovers next to a metal plane, by the half-space model.

    Parameters
    ----------
    design : Design
        The design (its coils on the straight body).
    height : float
        Height of the metal's surface above the TX's first turn [m]: the pipe case is a
        metal plane where the pipe comes closest (its axis height less its radius); a
        negative height puts the metal below the coils.
    metal : str, optional
        The metal (a conductor name).
    ferrite : sequence of (thickness [m], conductivity [S/m], mu_r), optional
        Sheets laid on the metal, facing the coils; mu_r may be complex, mu' - j mu''
        (magnetic loss). Default: 1 mm sheets of mu_r 100 (lossless) and 150 - 3j (a
        loss tangent of 0.02, typical of NiZn ferrite at 6.78 MHz).

    Returns
    -------
    list of (str, float)
        ("no metal", efficiency), ("metal", efficiency), then one per ferrite sheet: the
        maximum total efficiency into all RX (through the drive loop if any). An infinite
        plane is the worst case of a pipe; the ratio of recovered to lost efficiency is
        the figure of merit of the sheet.
    """
    from wptskin.geometry import conductor

    sigma = conductor(metal).conductivity
    bare = Link.from_design(design)
    cases = [("no metal", None), ("metal", [(np.inf, sigma, 1.0)])]
    cases += [(f"ferrite mu_r {_mu(mu)}, {1000 * t:g} mm", [(t, s, mu), (np.inf, sigma, 1.0)])
              for t, s, mu in ferrite]
    out = []
    for name, layers in cases:
        link = Link(design=design, coils=bare.coils, roles=bare.roles, external=bare.external,
                    bodies=(), halfspace=None if layers is None else (layers, height))
        summary = link_summary(design, link, band=False)
        out.append((name, float(summary.joint_as_driven)))
    return out


def _mu(mu) -> str:
    mu = complex(mu)
    return f"{mu.real:g}" if mu.imag == 0 else f"{mu.real:g} - {-mu.imag:g}j"
