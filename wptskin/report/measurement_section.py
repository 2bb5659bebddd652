"""The report's section that sets each measurement of a design beside the model."""

from __future__ import annotations

import os

from wptskin.design import Design
from wptskin.report.document import FigureItem, PreItem, Section, TextItem

__all__ = ["measurement_section"]


def measurement_section(design: Design, link) -> Section:
    """The design's ``[measurements]`` files, each overlaid on the model of its conditions.

    Parameters
    ----------
    design : Design
        The design; its ``measurements`` are the files shown.
    link : Link
        The design's own (straight, free-space) link, used for a file whose sidecar gives
        the design's own conditions or none.

    Returns
    -------
    Section
        For each file, the overlay of the measurement on the model of the conditions its
        sidecar gives (:func:`wptskin.measure.calibrate.measurement_model`: distance, posture,
        object, joint units with their motors), and a line with the maximum efficiency
        at the design frequency measured and modelled, the conditions modelled and what
        the model leaves out of them.
    """
    from wptskin.measure.calibrate import (
        efficiency_at_design,
        measurement_model,
        measurement_setup,
    )
    from wptskin.measure.ports import port_impedance
    from wptskin.report.measurement_figures import overlay_figure

    items = []
    for path in design.measurements:
        setup = measurement_setup(design, path)
        m = setup.measurement
        model_link, what, notes = measurement_model(design, setup, link=link)
        model = port_impedance(model_link, m.frequency, setup.ports, setup.capacitors)
        name = os.path.basename(path)
        label = " (SYNTHETIC DATA)" if setup.synthetic else ""
        text = f"{name}{label}: ports {', '.join(setup.ports)}; {what}"
        if m.network.nports == 2:
            eta = efficiency_at_design(setup, {"model": model}, design.frequency)
            value, error = eta["measured"]
            text += (f"; maximum efficiency at {design.frequency / 1e6:g} MHz: measured "
                     f"{100 * value:.2f} +- {100 * error:.2f} %, model "
                     f"{100 * eta['model']:.2f} %")
        text += "".join(f"\n  note: {n}" for n in notes)
        items += [FigureItem(f"{name}{label}", figure=overlay_figure(
            m.frequency, m.network.z, {"model": model}, f"{name}{label}",
            design.frequency), caption=f"Measurement as dots, the {what} as lines."),
            PreItem(text)]
    return Section("Measurements against the model", items=items or [TextItem(
        "The design file lists no measurement files ([measurements] files = [...]).")])
