"""The design report's sections: one builder per study, by name (:data:`SECTIONS`).

Each builder takes the :class:`SharedResults` of one report (the design, and the link and
summary that several sections use, computed once) and returns a
:class:`~wptskin.report.document.Section` of figures, tables and text; the report itself
is assembled by :mod:`wptskin.report.build`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from wptskin import studies
from wptskin.design import Design
from wptskin.design.specs import StudyOptions
from wptskin.report.document import (
    FigureItem,
    PreItem,
    Section,
    TableItem,
    TextItem,
    table_item,
)
from wptskin.report.marks import Mark
from wptskin.report.measurement_section import measurement_section
from wptskin.units import format_quantity

__all__ = ["SECTIONS", "SECTION_TITLES", "SharedResults"]


def _drive_words(design: Design) -> str:
    """How the design is driven, for captions."""
    if design.drive_loop is not None:
        return "from the drive loop through the TX resonator (closed by its capacitor)"
    return "with the TX driven directly"


def _design_words(design: Design) -> str:
    """One line describing the design as it is: coils, units, tuning, drive, metal."""
    n = len(design.units)
    tuning = ("untuned" if design.tuning is None else
              f"TX {design.tuning.tx}, RX {design.tuning.rx} tuning")
    metal = ", ".join(m.name for m in design.metal) or "no metal"
    return (f"frequency {format_quantity(design.frequency, 'MHz', 4)}; TX "
            f"{100 * design.tx.length:g} x {100 * design.tx.width:g} cm, "
            f"{design.tx.turns:g} turns ({design.tx.winding}); {n} joint unit"
            f"{'s' * (n != 1)}, RX {100 * design.rx.length:g} x {100 * design.rx.width:g} "
            f"cm, {design.rx.turns:g} turns; TX-RX distance "
            f"{format_quantity(design.tx_rx_distance, 'mm', 3)}; {tuning}; "
            f"{'a drive loop' if design.drive_loop else 'no drive loop'}; {metal}")


def _summary(memo: SharedResults) -> Section:
    from wptskin.report.tables import coil_table

    design, summary = memo.design, memo.summary
    rows = [["maximum efficiency, all RX, TX driven directly (joint_direct)",
             _pct(summary.joint_direct)]]
    for unit, eta in zip(design.units, summary.pair_direct, strict=True):
        rows.append([f"maximum efficiency, {unit.name} alone, TX driven directly "
                     "(pair_direct)", _pct(eta)])
    if summary.joint_loop is not None:
        rows.append(["maximum efficiency, all RX, through the drive loop (joint_loop)",
                     _pct(summary.joint_loop)])
        for unit, eta in zip(design.units, summary.pair_loop, strict=True):
            rows.append([f"maximum efficiency, {unit.name} alone, through the drive loop "
                         "(pair_loop)", _pct(eta)])
    if summary.load_efficiency is not None:
        rows.append([f"efficiency at the design's load "
                     f"({format_quantity(design.load_resistance, 'ohm', 3)} per RX)",
                     _pct(summary.load_efficiency)])
    band = summary.band
    if band is not None:
        low, high = summary.band_frequency[[0, -1]]
        rows.append([f"worst efficiency across {low / 1e6:.6g}-{high / 1e6:.6g} MHz "
                     "(capacitors and loads fixed)", _pct(band.worst)])
    items = [TextItem(design.description or design.name), TextItem(_design_words(design)),
             TableItem("Headline numbers (model)", columns=["measure", "value"], rows=rows)]
    reference = design.reference
    if reference is not None and reference.efficiency is not None:
        distance = reference.efficiency_distance or design.tx_rx_distance
        model = memo.get("reference efficiency", lambda: _vna_efficiency(design, distance))
        how = f" ({reference.measure})" if reference.measure else ""
        items.append(TableItem(
            f"Against the reference: {reference.source}",
            columns=["quantity", "reference", "model"],
            rows=[[f"maximum efficiency at {format_quantity(distance, 'cm', 3)}{how}",
                   _pct(reference.efficiency), _pct(model)],
                  ["difference (model - reference)", "", _pts(model - reference.efficiency)]],
            caption=f"The model's value is the same measure: the two-port "
            f"{_drive_words(design)} to {design.units[0].name}'s RX at the reference's "
            "distance."))
    items.append(table_item(coil_table(design)))
    return Section("Summary", items=items)


def _pct(x: float) -> str:
    return f"{100 * x:.1f} %"


def _pts(x: float) -> str:
    return f"{100 * x:+.1f} pts"


def _vna_efficiency(design: Design, distance: float) -> float:
    """Maximum efficiency of the VNA's two-port at ``distance`` (straight, free space)."""
    rows = studies.experiment_rows(dataclasses.replace(
        design, studies={**design.studies, "distance": StudyOptions(values=(distance,))},
        metal=()), "distance")
    return rows[0]["efficiency"]


def _experiment_caption(design: Design, what: str, tuning: str) -> str:
    measure = "pair_loop" if design.drive_loop is not None else "pair_direct"
    return (f"The model's maximum efficiency {what} of the two-port a VNA would measure, "
            f"{_drive_words(design)} to {design.units[0].name}'s RX, at "
            f"{format_quantity(design.frequency, 'MHz', 4)}: the measure {measure} "
            f"({tuning}).")


def _experiment_section(memo: SharedResults, title: str, group: str, marks, caption: str
                        ) -> Section:
    from wptskin.measure.ingest import experiment_groups
    from wptskin.report.measurement_figures import experiment_figure
    from wptskin.report.measurement_tables import experiment_table

    rows = memo.get(group, lambda: studies.experiment_rows(memo.design, group))
    members = experiment_groups(rows).get(group)
    if not members:
        return Section(title, items=[TextItem(f"Nothing to show: the {group} study needs "
                                              "two or more cases (distances, or objects "
                                              "besides none).")])
    return Section(title, items=[
        FigureItem(title, figure=experiment_figure(group, members, marks=marks),
                   caption=caption),
        table_item(experiment_table(group, members))])


def _distance(memo: SharedResults) -> Section:
    design, reference = memo.design, memo.design.reference
    marks = []
    if reference is not None and reference.efficiency is not None:
        distance = reference.efficiency_distance or design.tx_rx_distance
        marks.append(Mark(reference.efficiency, _reference_label(
            reference, f"{_pct(reference.efficiency)} at "
            f"{format_quantity(distance, 'cm', 3)}"), x=distance))
    units = any(m.under_units for m in design.metal)
    what = ("against the TX-RX distance, without and with the metal under the joint "
            "units" if units else "against the TX-RX distance")
    return _experiment_section(memo, "Distance", "distance", marks,
                               _experiment_caption(design, what, "the capacitors tuned to "
                                                   "the coils at each distance, without "
                                                   "metal"))


def _objects(memo: SharedResults) -> Section:
    design, reference = memo.design, memo.design.reference
    marks = []
    if reference is not None and reference.object_drops:
        rows = memo.get("objects", lambda: studies.experiment_rows(design, "objects"))
        none = next((r["efficiency"] for r in rows if r["object"] == "none"), None)
        if none is not None:
            marks = [Mark(none - drop, _reference_label(reference, f"{name}: "
                                                        f"{_pts(-drop)}"), x=name)
                     for name, drop in reference.object_drops.items()
                     if any(r["object"] == name for r in rows)]
    return _experiment_section(memo, "Nearby objects", "objects", marks,
                               _experiment_caption(design, "with objects near the skin",
                                                   "fixed: the capacitors of the design "
                                                   "without the object"))


def _reference_label(reference, what: str) -> str:
    """A legend entry for a reference value: its source's first words and the value."""
    source = reference.source.split(",")[0].split(":")[0].strip()
    return f"{source}: {what}"


def _geometry(memo: SharedResults) -> Section:
    from wptskin.report.field_figure import field_figure
    from wptskin.report.geometry_figure import geometry_figure

    design = memo.design
    return Section("Geometry and field", items=[
        FigureItem("Coils", figure=geometry_figure(design),
                   caption="Top view, side view, RX detail and a true-scale section."),
        FigureItem("Magnetic field of the TX", figure=field_figure(design),
                   caption="|B| for 1 A in the TX: the section through the first RX and "
                   "the RX plane.")])


def _coils(memo: SharedResults) -> Section:
    from wptskin.link import coil_parameters
    from wptskin.report.tables import link_table, reference_table

    design, reference = memo.design, memo.design.reference
    items = []
    params = memo.get("coil parameters", lambda: coil_parameters(design, link=memo.link))
    if reference is not None and (reference.tx.given or reference.rx.given):
        items.append(table_item(
            reference_table(params, design, reference),
            "Measured values include leads, contacts and capacitor ESR that a wire model "
            "lacks."))
    items.append(table_item(link_table(memo.summary, design)))
    title = "Coils and link" + (" against the reference" if len(items) > 1 else "")
    return Section(title, items=items)


def _width(memo: SharedResults) -> Section:
    from wptskin.link.measures import default_measure
    from wptskin.report.study_figures import width_figure
    from wptskin.report.tables import width_table

    design = memo.design
    if not studies.width_values(design):
        return Section("Coil width", items=[TextItem("No TX width of the study can carry "
                                                     "the TX's turns.")])
    study = studies.width(design)  # pair_direct: the paper's measure (FEKO, Fig. 3c)
    source = ("[studies.width]" if design.study("width").values else
              f"0.5-2 x its {format_quantity(design.tx.width, 'cm', 3)}")
    caption = (f"Widths from the design ({source}); the rest of the design as it is. "
               f"Measure {study.measure}: {study.measure.description}.")
    items = [FigureItem("Efficiency against the TX width", figure=width_figure(
                 study, f"{design.name}: maximum efficiency against the TX width\n"
                        f"({study.measure}, {study.unit}'s RX)")),
             table_item(width_table(study, design), caption)]
    driven = default_measure(design)  # how the design itself is driven
    other = studies.width(design, driven)
    gap = max(abs(a.efficiency - b.efficiency) for a, b in zip(study.points, other.points,
                                                               strict=True))
    if gap > 0.01:  # the measures disagree by more than a point: show both
        best, own = study.best(), other.best()
        items.append(table_item(width_table(other, design), (
            f"The same widths as the design is driven ({driven}), which differs from "
            f"{study.measure.name} by up to {100 * gap:.1f} pts: its best width is "
            f"{format_quantity(own.width, 'cm', 3)} against "
            f"{format_quantity(best.width, 'cm', 3)} for {study.measure.name}.")))
    return Section("Coil width", items=items)


def _bending(memo: SharedResults) -> Section:
    from wptskin.report import posture_figures
    from wptskin.report.tables import study_table

    design, reference = memo.design, memo.design.reference
    bend = studies.bending_rows(design)
    marks = []
    if reference is not None and reference.bending_minimum is not None:
        marks.append(Mark(reference.bending_minimum, _reference_label(
            reference, f"above {_pct(reference.bending_minimum)} in every bend measured")))
    radii = ", ".join(format_quantity(r, "cm", 3) for r in studies.bending_values(design))
    caption = (f"C and S shapes of radius {radii} centred on {design.units[0].name}, and "
               "straight; matched maxima and the straight body's tuning kept.")
    title = "bending: S and C shapes and straight"
    if design.placement == "side":
        caption += (
            f" The TX is on a side wall, {format_quantity(design.robot_width / 2, 'cm', 3)}"
            f" (half the body's width) from the backbone, each RX "
            f"{format_quantity(design.tx_rx_distance, 'cm', 3)} inside it: 'convex' puts "
            "the wall on the outside of the bend (for an S, of its head-side half, so on "
            "the inside of the other half), 'concave' on the inside; the straight body is "
            "the same for both. Dotted: the lowest RX alone, TX driven (pair_direct).")
        title += ", TX on the convex and on the concave side wall"
    return Section("Bending", items=[
        FigureItem("Efficiency against bending radius",
                   figure=posture_figures.bending_figure(bend, design, marks=marks),
                   caption=caption),
        table_item(study_table([r.name for r in bend], [r.result for r in bend], design,
                               title))])


def _fitting(memo: SharedResults) -> Section:
    from wptskin.report import posture_figures

    fit = studies.fitting(memo.design)
    return Section("Serpentine fitting", items=[
        FigureItem("Arc-chain fit of the serpenoid", figure=posture_figures.fitting_figure(fit)),
        PreItem(fit.format_table())])


def _gait(memo: SharedResults) -> Section:
    from wptskin.report import posture_figures
    from wptskin.report.tables import study_table

    design = memo.design
    phases, results = studies.gait(design)
    return Section("Coupling over a gait", items=[
        FigureItem("Serpentine cycle",
                   figure=posture_figures.gait_figure(phases, results, design)),
        table_item(study_table([f"{np.degrees(p):.0f} deg" for p in phases], results,
                               design, "serpentine gait"))])


def _power(memo: SharedResults) -> Section:
    from wptskin.report.power_figures import waterfall_figure
    from wptskin.report.text import budget_text

    design = memo.design
    result = studies.power(design)
    if result is None:
        return Section("Power budget", items=[TextItem("The design has no [power] table.")])
    budget, at_reference = result
    items = [FigureItem("Power budget", figure=waterfall_figure(budget),
                        caption="From the DC supply to every joint unit's load."),
             PreItem(budget_text(budget, f"at {budget.supply_voltage:g} V"))]
    reference = design.reference
    if at_reference is not None:
        volts, at = at_reference
        out = ("" if reference.delivered_power is None else
               f" and {reference.delivered_power:g} W out")
        items.append(TextItem(
            f"The reference ({reference.source}) measured {reference.input_power:g} W in"
            f"{out}. The model draws {reference.input_power:g} W at a {volts:.2f} V "
            f"supply, where it delivers {at.delivered_power:.2f} W "
            f"({100 * at.efficiency:.1f} %); at the design's {budget.supply_voltage:g} V "
            f"it draws {budget.supply_power:.1f} W: with linear regulators the supply "
            "sets the input power and the surplus becomes heat."))
    return Section("Power budget", items=items)


def _optimisation(memo: SharedResults) -> Section:
    from wptskin.optimise.spec import design_study
    from wptskin.report.optimise_figures import (
        optimisation_figure,
        optimisation_text,
        pareto_figure,
    )

    design = memo.design
    if design.optimise is None:
        return Section("Optimisation", items=[TextItem("The design file has no [optimise] "
                                                       "table.")])
    from wptskin.runtime import cache as _cache

    # evaluations kept in the user cache: a later report of this design, or of one that
    # differs only in the optimised parameters, replays them
    folder = _cache.optimiser_folder() if _cache.enabled() else None
    study = design_study(design, workers=memo.workers, cache=folder, progress=False)
    items = [FigureItem("The search", figure=optimisation_figure(study),
                        caption="Every evaluation, the optimum and the design's own point."),
             PreItem(optimisation_text(study))]
    if study.pareto is not None:
        items.insert(1, FigureItem("Pareto front", figure=pareto_figure(study.pareto)))
    return Section("Optimisation", items=items)


class SharedResults:
    """Results shared by several sections of one report (computed once).

    Parameters
    ----------
    design : Design
        The report's design.
    workers : int or None, optional
        Processes for the optimisation section (None: one).
    """

    def __init__(self, design: Design, workers: int | None = None):
        self.design = design
        self.workers = workers
        self._cache = {}

    def get(self, name, compute):
        """The result named ``name``: ``compute()`` the first time, the same object after."""
        if name not in self._cache:
            self._cache[name] = compute()
        return self._cache[name]

    @property
    def link(self):
        """The design's :class:`~wptskin.link.Link` (shared by the sections)."""
        from wptskin.link import Link

        return self.get("link", lambda: Link.from_design(self.design))

    @property
    def summary(self):
        """The design's :func:`~wptskin.link.link_summary` over :attr:`link`."""
        from wptskin.link import link_summary

        return self.get("summary", lambda: link_summary(self.design, self.link))


#: The report's sections in order, by name (the names of :data:`wptskin.design.specs.STUDY_NAMES`);
#: ``wptskin study NAME`` runs one, ``[studies.NAME] enabled = false`` leaves one out.
SECTIONS = {
    "summary": _summary,
    "geometry": _geometry,
    "coils": _coils,
    "width": _width,
    "distance": _distance,
    "bending": _bending,
    "objects": _objects,
    "fitting": _fitting,
    "gait": _gait,
    "measurements": lambda m: measurement_section(m.design, m.link),
    "power": _power,
    "optimisation": _optimisation,
}

#: Each section's title when it cannot be built (its builder did not get as far, or the
#: design file switches it off).
SECTION_TITLES = {
    "summary": "Summary", "geometry": "Geometry and field", "coils": "Coils and link",
    "width": "Coil width", "distance": "Distance", "bending": "Bending",
    "objects": "Nearby objects", "fitting": "Serpentine fitting",
    "gait": "Coupling over a gait", "measurements": "Measurements against the model",
    "power": "Power budget", "optimisation": "Optimisation"}
