"""The ``wptskin`` command: argument parsing and printing only.

Exit codes: 0 on success, 1 for a :class:`~wptskin.errors.WptskinError` (one line on
stderr; ``--debug`` shows the traceback), 2 for bad arguments.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys

import wptskin
from wptskin.errors import InputError, WptskinError

__all__ = ["main"]


def _read(args):
    """The design of ``args.design``, calibrated if its file asks; notes kept on ``args``."""
    from wptskin.iotools import read_design
    from wptskin.measure.calibrate import calibrated_design

    design, fit = calibrated_design(read_design(args.design))
    if fit is not None:
        args.calibration = {"source": fit.source, "ports": list(fit.ports),
                            "values": fit.values, "errors": fit.errors,
                            "residual_before": fit.residual_before,
                            "residual_after": fit.residual_after, "notes": list(fit.notes)}
    return design


def _check(args) -> dict:
    from wptskin.iotools import read_design
    from wptskin.report.tables import coil_table

    table = coil_table(read_design(args.design))
    return {"text": table.to_text(), "json": table.to_json()}


def _geometry(args) -> dict:
    from wptskin.report.geometry_figure import geometry_figure, save_figure

    design = _read(args)
    path = save_figure(geometry_figure(design), args.output, dpi=args.dpi)
    return {"text": f"wrote {path}", "json": {"design": design.name, "output": str(path)}}


def _inductance(args) -> dict:
    from wptskin.link import coil_parameters
    from wptskin.report.tables import inductance_table

    design = _read(args)
    table = inductance_table(coil_parameters(design, args.frequency), design)
    return {"text": table.to_text(), "json": table.to_json()}


def _link(args) -> dict:
    import numpy as np

    from wptskin.iotools.export import spice_subcircuit, write_spice, write_touchstone
    from wptskin.link import Link, link_summary
    from wptskin.report.tables import link_table

    design = _read(args)
    link = Link.from_design(design)
    summary = link_summary(design, link)
    table = link_table(summary, design)
    text, data = table.to_text(), table.to_json()
    provenance = (f"wptskin {wptskin.__version__}: {design.name} ({design.source}, sha256 "
                  f"{design.sha256})\nports: " + ", ".join(link.names)
                  + "".join(f"\ncalibrated: {n}" for n in link.calibration_notes))
    if args.touchstone:
        freq = np.linspace(args.start, args.stop, args.points)
        path = write_touchstone(args.touchstone, freq, link.impedance(freq),
                                comments=provenance)
        text += f"\nwrote {path} ({args.points} frequencies, {len(link.coils)} ports)"
        data["touchstone"] = str(path)
    if args.spice:
        params = summary.parameters
        caps = summary.capacitances
        netlist = spice_subcircuit(design.name, link.names, params.inductance,
                                   params.resistance, caps["series"],
                                   caps["parallel"] + caps["across_coil"],
                                   comment=provenance)
        path = write_spice(args.spice, netlist)
        text += f"\nwrote {path}"
        data["spice"] = str(path)
    return {"text": text, "json": data}


def _posture(args) -> dict:
    import numpy as np

    from wptskin.link import bending
    from wptskin.report import posture_figures
    from wptskin.report.geometry_figure import save_figure
    from wptskin.report.tables import study_table

    design = _read(args)
    placement = args.placement or design.placement
    side = args.side or design.side
    offset = design.robot_width / 2 if args.side_offset is None else args.side_offset
    place = {"placement": placement, "side_offset": offset}
    where = ("top wall" if placement == "top" else
             f"side wall, {100 * offset:g} cm from the backbone")
    if args.study == "fitting":  # the arc model against the serpenoid; no coils involved
        from wptskin import studies

        if args.alpha0 is not None:
            fitting = dataclasses.replace(design.study("fitting"), settings={
                **design.study("fitting").settings, "alpha0": args.alpha0})
            design = dataclasses.replace(design, studies={**design.studies,
                                                          "fitting": fitting})
        study = studies.fitting(design)
        text = f"{design.name}: arc-chain fit of the serpenoid (RMSE)\n\n"
        text += study.format_table()
        data = {"design": design.name, **{k: np.asarray(v).tolist()
                                          for k, v in study.table().items()},
                "units": {"rmse": "m"}}
        if args.output:
            path = save_figure(posture_figures.fitting_figure(study), args.output)
            text += f"\nwrote {path}"
            data["output"] = str(path)
        return {"text": text, "json": data}
    if args.study == "bending":
        from wptskin.studies import bending_values

        rows = bending.bending_study(design, bending_values(design), **place,
                                     sides=None if args.side is None else (args.side,))
        names, results = [r.name for r in rows], [r.result for r in rows]
        title = f"{design.name}: bending study, coils on the {where}"
        draw = (posture_figures.bending_figure, rows, design)
    elif args.gait == "serpentine":
        from wptskin.studies import DEFAULT_ALPHA0

        alpha0 = DEFAULT_ALPHA0 if args.alpha0 is None else args.alpha0
        phases, results = bending.gait_series(design, steps=args.steps, alpha0=alpha0,
                                              **place, side=side)
        names = [f"{np.degrees(p):.0f} deg" for p in phases]
        title = f"{design.name}: serpentine gait, alpha0 = {alpha0:g} rad"
        draw = (posture_figures.gait_figure, phases, results, design)
    elif args.gait == "obstacle":
        sequence, results = bending.obstacle_series(design, duration=args.duration,
                                                    dt=args.dt, **place, side=side)
        names = [f"{t:g} s" for t in sequence.times]
        title = (f"{design.name}: obstacle-aided locomotion at "
                 f"{100 * bending.PAPER_OBSTACLE_SPEED:g} cm/s")
        draw = (posture_figures.obstacle_figure, sequence)
    else:
        chain = bending.shape_chain(design, args.shape, args.radius, args.centre)
        fixed = bending.fixed_tuning(design) if design.tuning is not None else None
        results = [bending.posture_result(design, None, fixed=fixed, **place),
                   bending.posture_result(design, chain, fixed=fixed, **place, side=side)]
        label = args.shape if args.shape == "straight" else (
            f"{args.shape} r = {100 * args.radius:g} cm")
        if placement == "side":
            label += f", {side}"
        names, title = ["straight", label], f"{design.name}: posture {label}, {where}"
        draw = (posture_figures.posture_figure, design, chain,
                design.coils(chain, **place, side=side), title)
    table = study_table(names, results, design, title)
    text, data = table.to_text(), table.to_json()
    data["placement"] = {"placement": placement, "side_offset": offset,
                         "body_width": design.robot_width,
                         "side": side if placement == "side" else None}
    if args.gait:
        worst = min(results, key=lambda r: r.joint_max_efficiency)
        text += (f"\nworst: {100 * worst.joint_max_efficiency:.2f} % (all RX), "
                 f"{100 * min(r.max_efficiency.min() for r in results):.2f} % "
                 "(one RX alone)")
        data["worst_max_efficiency"] = worst.joint_max_efficiency
    if args.output:
        path = save_figure(draw[0](*draw[1:]), args.output)
        text += f"\nwrote {path}"
        data["output"] = str(path)
    return {"text": text, "json": data}


def _metal(args) -> dict:
    from wptskin.link import environment
    from wptskin.link.environment import metal_effects
    from wptskin.report.tables import POINTS, Row, Table, metal_table

    design = _read(args)
    if not design.metal:
        raise InputError("the design must have [[metal]] objects for `wptskin metal`; got "
                         "none.", path=design.source)
    if args.study == "width":
        from wptskin.report.tables import width_table
        from wptskin.studies import width

        study = width(design, args.measure)
        return {"text": width_table(study, design).to_text(), "json": study.to_json()}
    if args.study == "ferrite":
        rows = environment.ferrite_study(design, args.height)
        table = Table(f"{design.name}: a stainless plane {100 * args.height:g} cm above the "
                      "TX, and ferrite sheets on it (layered half-space model)",
                      tuple(name for name, _ in rows),
                      (Row("max efficiency all RX", "percent", tuple(e for _, e in rows)),))
    elif args.study == "pipe":
        rows = environment.pipe_study(design)
        table = Table(f"{design.name}: efficiency drop caused by the pipe",
                      tuple(f"r {100 * r:g} cm, h {100 * h:g} cm" for r, h, _ in rows),
                      (Row("drop", POINTS, tuple(d for _, _, d in rows)),))
    else:
        table = metal_table(metal_effects(design), design)
    return {"text": table.to_text(), "json": table.to_json()}


def _field(args) -> dict:
    from wptskin.report.field_figure import field_figure, field_maps
    from wptskin.report.geometry_figure import save_figure

    design = _read(args)
    path = save_figure(field_figure(design, args.current), args.output, dpi=args.dpi)
    at_rx = field_maps(design, args.current, resolution=3)["rx_centres"]
    lines = [f"wrote {path}"] + [f"|B| at the centre of RX {u.name}: {b * 1e6:.4g} uT"
                                 for u, b in zip(design.units, at_rx, strict=True)]
    return {"text": "\n".join(lines),
            "json": {"design": design.name, "output": str(path), "current": args.current,
                     "field_at_rx_centres": dict(zip([u.name for u in design.units],
                                                     at_rx.tolist(), strict=True)),
                     "units": {"current": "A", "field_at_rx_centres": "T"}}}


def _ingest(args) -> dict:
    from pathlib import Path

    from wptskin.iotools.results import write_csv
    from wptskin.measure.ingest import (
        SPECTRUM_COLUMNS,
        SUMMARY_COLUMNS,
        experiment_groups,
        ingest,
        spectrum_rows,
        summary_rows,
    )
    from wptskin.report.geometry_figure import save_figure
    from wptskin.report.measurement_figures import experiment_figure, spectra_figure
    from wptskin.report.measurement_tables import experiment_table, file_lines

    files = ingest(args.files, args.frequency, progress=not args.json,
                   capacitance=args.capacitance)
    rows = summary_rows(files)
    out = Path(args.output)
    written = [write_csv(out / "measurements.csv", rows, SUMMARY_COLUMNS),
               write_csv(out / "spectra.csv", spectrum_rows(files), SPECTRUM_COLUMNS)]
    text = [f"{len(files)} files at {args.frequency / 1e6:g} MHz", "", file_lines(rows)]
    data = {"files": rows, "experiments": {}}
    for group, members in experiment_groups(rows).items():
        table = experiment_table(group, members)
        text += ["", table.to_text()]
        data["experiments"][group] = table.to_json()
        written.append(save_figure(experiment_figure(group, members),
                                   out / f"experiment_{group}.png"))
    if any(hasattr(f.result, "efficiency") for f in files):
        written.append(save_figure(spectra_figure(files), out / "spectra.png"))
    warned = [(f.path, w) for f in files for w in f.warnings]
    text += [""] + [f"warning: {Path(p).name}: {w}" for p, w in warned]
    text += [f"wrote {p}" for p in written]
    data["written"] = [str(p) for p in written]
    return {"text": "\n".join(text), "json": data}


def _calibrate(args) -> dict:
    from wptskin.iotools import read_design
    from wptskin.link import Link
    from wptskin.measure.calibrate import efficiency_at_design, fit_calibration, measurement_setup
    from wptskin.measure.ports import port_impedance, port_indices
    from wptskin.report.geometry_figure import save_figure
    from wptskin.report.measurement_figures import overlay_figure

    design = read_design(args.design)
    if args.measurement is None:
        return _calibrate_targets(args, design)
    setup = measurement_setup(design, args.measurement, args.ports, args.bare)
    measurement, ports, capacitors = setup.measurement, setup.ports, setup.capacitors
    link = Link.from_design(design, bodies=design.bodies() if args.metal else ())
    name = os.path.basename(args.measurement)
    lines = [f"{design.name} against {name}, ports {', '.join(ports)}"
             + (" (SYNTHETIC DATA)" if setup.synthetic else "")]
    data = {"design": design.name, "measurement": name, "ports": list(ports)}
    band = None if args.band is None else tuple(args.band)
    freq = measurement.frequency
    models = {"model": port_impedance(link, freq, ports, capacitors)}
    groups = args.fit or "extra_resistance,coupling_scale,capacitance"
    if groups != "none":
        fit = fit_calibration(link, measurement, ports, groups.split(","), capacitors,
                              band, source=name)
        lines += [f"  {n}" for n in fit.notes]
        shown = {fit.link.names[i] for i in (*port_indices(fit.link, ports),
                                             *fit.link.indices("tx"))}
        lines += [f"calibrated: {n}" for n in fit.link.calibration_notes
                  if n.split(":")[0] in shown]  # the TX and the coils on the ports
        models["calibrated"] = port_impedance(fit.link, freq, ports, capacitors)
        data.update(values=fit.values, errors=fit.errors, initial=fit.initial,
                    residual_before=fit.residual_before, residual_after=fit.residual_after,
                    at_bound=list(fit.at_bound))
    if measurement.network.nports == 2:
        f0 = design.frequency
        eta = efficiency_at_design(setup, models, f0)
        value, error = eta.pop("measured")
        lines.append(f"maximum efficiency at {f0 / 1e6:g} MHz: measured "
                     f"{100 * value:.2f} +- {100 * error:.2f} %"
                     + "".join(f", {label} {100 * v:.2f} %" for label, v in eta.items()))
        data["efficiency"] = {"measured": value, **eta}
    if args.output:
        path = save_figure(overlay_figure(freq, measurement.network.z, models,
                                          title=lines[0], design_frequency=design.frequency),
                           args.output)
        lines.append(f"wrote {path}")
        data["output"] = str(path)
    return {"text": "\n".join(lines), "json": data}


def _calibrate_targets(args, design) -> dict:
    """``wptskin calibrate DESIGN`` without a file: the geometry fitted to the measured L."""
    from wptskin.link import coil_parameters
    from wptskin.measure.calibrate import fit_targets

    if args.output or args.ports or args.band or args.bare or args.metal:
        raise InputError("`--output`, `--ports`, `--band`, `--bare` and `--metal` must come "
                         "with a measurement file; got none.")
    groups = args.fit
    if groups is None and design.fit is not None and design.fit.measurement is None:
        groups = ",".join(design.fit.parameters)
    if groups is None:
        raise InputError("`--fit` must name the geometry to fit to the design's measured L "
                         "(tx.pitch, rx.pitch) when no measurement file is given, or "
                         "'none'; got none.")
    model = coil_parameters(dataclasses.replace(design, calibration={}))
    lines = [f"{design.name} against its measured L and R ([calibration.tx] / "
             "[calibration.rx]: the coils alone, straight, in free space)"]
    data = {"design": design.name, "measurement": None}
    params = {"model": model}
    if groups != "none":
        fit = fit_targets(design, groups.split(","))
        lines += [f"  {n}" for n in fit.notes]
        params["calibrated"] = coil_parameters(fit.design)
        data.update(values=fit.values, initial=fit.initial,
                    bounds={k: list(v) for k, v in fit.bounds.items()}, targets=fit.targets,
                    model_before=fit.model_before, model_after=fit.model_after)
    else:  # the file's terms on the file's geometry
        params["calibrated"] = coil_parameters(design)
    rx = [i for i, n in enumerate(model.names) if n.startswith("RX")][0]
    for label, p in params.items():
        lines.append(f"{label}: L_TX {p.inductance[0, 0] * 1e6:.4f} uH, L_RX "
                     f"{p.inductance[rx, rx] * 1e6:.4f} uH, R_TX {p.resistance[0]:.4f} ohm, "
                     f"R_RX {p.resistance[rx]:.4f} ohm, k {p.coupling[0, rx]:.5f} "
                     f"({p.names[0]}-{p.names[rx]})")
        lines += [f"  {label}: {n}" for n in p.calibration_notes]
        data[label] = {"inductance": [p.inductance[0, 0], p.inductance[rx, rx]],
                       "resistance": [p.resistance[0], p.resistance[rx]],
                       "coupling": p.coupling[0, rx], "notes": list(p.calibration_notes)}
    return {"text": "\n".join(lines), "json": data}


def _synthesize(args) -> dict:
    from wptskin.iotools import read_design
    from wptskin.measure.synthetic import SYNTHETIC_NOISE, paper_experiments, write_synthetic

    design = read_design(args.design)
    experiments = [e for e in paper_experiments(design)
                   if args.experiment is None or e.group in args.experiment]
    noise = SYNTHETIC_NOISE if args.noise is None else args.noise
    written = write_synthetic(design, args.output, experiments, noise=noise,
                              progress=not args.json)
    return {"text": "\n".join(f"wrote {p} (SYNTHETIC)" for p in written),
            "json": {"design": design.name, "written": [str(p) for p in written],
                     "synthetic": True}}


def _budget(args) -> dict:
    from wptskin import studies
    from wptskin.report.geometry_figure import save_figure
    from wptskin.report.power_figures import budget_text, gait_power_figure, waterfall_figure

    design = _read(args)
    if design.power is not None and args.supply is not None:
        design = dataclasses.replace(design, power=dataclasses.replace(
            design.power, supply_voltage=args.supply))
    if args.gait:
        from wptskin.power.gait import gait_power

        result = gait_power(design, args.gait, steps=args.steps, cycles=args.cycles,
                            period=args.period, duration=args.duration, dt=args.dt,
                            progress=not args.json)
        lines = [f"{design.name}: {args.gait} gait, {len(result.times)} postures over "
                 f"{result.times[-1] - result.times[0]:g} s", ""]
        for k, name in enumerate(result.names):
            lines.append(f"{name}: link {result.board_input[:, k].min():.3f}-"
                         f"{result.board_input[:, k].max():.3f} W into the battery board, "
                         f"load {result.load[:, k].min():.3f}-{result.load[:, k].max():.3f} W"
                         f", charge {100 * result.charge[0, k]:.1f} -> "
                         f"{100 * result.charge[-1, k]:.1f} %")
        outs = result.brownouts()
        lines.append("brown-outs: " + (", ".join(f"{n} at {t:g} s" for n, t in outs)
                                        if outs else "none"))
        for name, seconds in result.time_to_empty().items():
            lines.append(f"{name}: its cell would be empty {seconds:.0f} s after the end "
                         "at this gait's mean drain")
        data = {"design": design.name, "gait": args.gait, "times": result.times.tolist(),
                "units": list(result.names), "board_input": result.board_input.tolist(),
                "load": result.load.tolist(), "cell": result.cell.tolist(),
                "charge": result.charge.tolist(), "brownouts": outs,
                "supply_power": result.supply_power.tolist()}
        if args.output:
            path = save_figure(gait_power_figure(result, f"{design.name}: {args.gait} gait"),
                               args.output)
            lines.append(f"wrote {path}")
            data["output"] = str(path)
        return {"text": "\n".join(lines), "json": data}
    result = studies.power(design)
    if result is None:
        raise InputError("the design must have a [power] table for the power budget; got "
                         "none.", path=design.source)
    budget, paper = result
    text = budget_text(budget, f"{design.name}: power budget at "
                               f"{budget.supply_voltage:g} V (straight body)")
    data = {"design": design.name, "stages": dict(budget.stages()),
            "efficiency": budget.efficiency,
            "units": {u.name: {"dc_voltage": u.rectifier.dc_voltage,
                               "browned_out": u.browned_out} for u in budget.units}}
    reference = design.reference
    if reference is not None and reference.input_power is not None:
        watts = reference.input_power
        if paper is None:
            text += f"\n\nthe reference's {watts:g} W in: no supply in range draws it"
        else:
            volts, at = paper
            out = ("" if reference.delivered_power is None else
                   f"; the reference: {reference.delivered_power:g} W")
            text += (f"\n\nthe reference's {watts:g} W in ({reference.source}): drawn at a "
                     f"{volts:.2f} V supply, delivering {at.delivered_power:.2f} W "
                     f"({100 * at.efficiency:.1f} %{out})")
            data["reference_input"] = {"supply_voltage": volts,
                                       "delivered": at.delivered_power}
    if args.spice:
        from wptskin.power.spice import compare_with_spice

        rows = compare_with_spice(design)
        width = max(len(r.name) for r in rows)
        text += ("\n\nngspice transient against the analytic model (difference in points of "
                 "the input; voltages in percent)\n")
        text += "\n".join(f"{r.name.ljust(width)}  {r.analytic:9.4f} {r.unit}  "
                          f"{r.spice:9.4f} {r.unit}  {100 * r.difference:+6.2f}" for r in rows)
        data["spice"] = [{"stage": r.name, "unit": r.unit, "analytic": r.analytic,
                          "spice": r.spice, "difference": r.difference} for r in rows]
    if args.netlist:
        from wptskin.power.spice import write_netlist

        path = write_netlist(design, args.netlist)
        text += f"\nwrote {path} (run it with: ngspice -b {path})"
        data["netlist"] = str(path)
    if args.output:
        path = save_figure(waterfall_figure(budget, f"{design.name}: power budget"),
                           args.output)
        text += f"\nwrote {path}"
        data["output"] = str(path)
    return {"text": text, "json": data}


def _report(args) -> dict:
    from pathlib import Path

    from wptskin.report.build import section_names, write_design_report

    names = section_names(_names(args.sections), _names(args.skip) or ())
    design = _read(args)
    folder = Path(args.output) if args.output else Path("reports") / Path(args.design).stem
    notes = getattr(args, "calibration", None)
    paths, outcomes = write_design_report(design, folder, pdf=not args.no_pdf,
                                          progress=not args.json and not args.quiet,
                                          calibration=notes["notes"] if notes else (),
                                          sections=names, workers=args.workers)
    failed = [o for o in outcomes if o.status == "failed"]
    lines = [f"wrote {p}" for p in paths]
    if args.verbose:
        lines += [f"  {o.name:<13} {o.status:<8} {o.seconds:6.1f} s" for o in outcomes]
    lines += [f"section {o.name!r} could not be computed: {o.message}" for o in failed]
    return {"text": "\n".join(lines), "status": 1 if failed else 0,
            "json": {"design": design.name, "written": [str(p) for p in paths],
                     "sections": [{"name": o.name, "status": o.status,
                                   "seconds": o.seconds, "message": o.message}
                                  for o in outcomes]}}


def _names(text: str | None) -> list[str] | None:
    """A comma-separated list of names, or None."""
    if text is None:
        return None
    return [part.strip() for part in text.split(",") if part.strip()]


def _study(args) -> dict:
    from pathlib import Path

    from wptskin.report.build import section
    from wptskin.report.document import FigureItem, TableItem
    from wptskin.report.geometry_figure import save_figure

    design = _read(args)
    part = section(design, args.study)
    lines, written = [f"{design.name}: {part.title}"], []
    figures = [item for item in part.items if isinstance(item, FigureItem)]
    for item in part.items:
        if isinstance(item, TableItem):
            cells = [item.columns, *item.rows]
            widths = [max(len(str(r[i])) for r in cells) for i in range(len(item.columns))]
            lines += ["", item.title, ""] + ["  ".join(str(c).ljust(w) for c, w in zip(
                row, widths, strict=True)).rstrip() for row in cells]
        elif not isinstance(item, FigureItem):
            lines += ["", item.text]
    if args.output:
        out = Path(args.output)
        for i, item in enumerate(figures):
            target = out if len(figures) == 1 else out.with_name(
                f"{out.stem}_{i + 1}{out.suffix}")
            written.append(save_figure(item.figure, target))
    lines += [f"wrote {p}" for p in written]
    return {"text": "\n".join(lines), "json": {
        "design": design.name, "study": args.study, "written": [str(p) for p in written],
        "tables": [{"title": t.title, "columns": t.columns, "rows": t.rows}
                   for t in part.items if isinstance(t, TableItem)]}}


def _cache(args) -> dict:
    from wptskin.runtime import cache as disk

    folder = disk.cache_dir()
    if args.action == "clear":
        files, size = disk.clear()
        return {"text": f"removed {files} entries ({size / 1e6:.1f} MB) from {folder}",
                "json": {"folder": str(folder), "removed": files, "bytes": size}}
    files, size = disk.usage()
    state = "" if disk.enabled() else " (off: WPTSKIN_CACHE=0)"
    each = {kind: disk.usage(kind) for kind in disk.kinds()}
    lines = "".join(f"\n  {kind:<12} {n:6d} entries {b / 1e6:8.1f} MB"
                    for kind, (n, b) in each.items() if n)
    return {"text": f"{folder}: {files} entries, {size / 1e6:.1f} MB{state}{lines}",
            "json": {"folder": str(folder), "entries": files, "bytes": size,
                     "enabled": disk.enabled(),
                     "kinds": {k: {"entries": n, "bytes": b} for k, (n, b) in each.items()}}}


def _sweep(args) -> dict:
    from pathlib import Path

    import numpy as np

    from wptskin.iotools import read_design
    from wptskin.sweep import read_sweep, run_sweep, save_sweep

    design_path, grid, outputs = read_sweep(args.sweep)
    design = read_design(design_path)
    ds = run_sweep(design, grid, outputs, checkpoint=args.checkpoint,
                   scheduler=args.scheduler, workers=args.workers, progress=not args.json)
    out = Path(args.output) if args.output else Path("reports") / (
        Path(args.sweep).stem + ".nc")
    path = save_sweep(ds, out)
    lines = [f"{design.name}: {len(grid)} cases ({grid.kind}: "
             + " x ".join(f"{n} ({len(v)})" for n, v in zip(grid.names, grid.values,
                                                             strict=True)) + ")"]
    if "joint_efficiency" in ds:
        eta = ds["joint_efficiency"]
        best = np.unravel_index(int(np.nanargmax(eta.values)), eta.shape)
        where = ", ".join(f"{d} = {float(ds[d].values[i]):g}"
                          for d, i in zip(eta.dims, best, strict=True) if d in ds.coords)
        lines.append(f"best joint efficiency {100 * float(np.nanmax(eta.values)):.2f} % at "
                     f"{where} (SI)")
    if ds.attrs.get("failed_cases"):
        lines.append(f"{ds.attrs['failed_cases']} cases failed (NaN; see the `error` "
                     "variable)")
    lines.append(f"wrote {path}")
    return {"text": "\n".join(lines),
            "json": {"design": design.name, "cases": len(grid), "output": str(path),
                     "variables": sorted(ds.data_vars)}}


def _optimise(args) -> dict:
    from wptskin.optimise.spec import design_study
    from wptskin.report.geometry_figure import save_figure
    from wptskin.report.optimise_figures import (
        optimisation_figure,
        optimisation_text,
        pareto_figure,
    )

    design = _read(args)
    study = design_study(design, workers=args.workers, scheduler=args.scheduler,
                         cache=args.cache, progress=not args.json)
    lines = [optimisation_text(study)]
    if args.output:
        from pathlib import Path

        out = Path(args.output)
        lines.append(f"wrote {save_figure(optimisation_figure(study), out)}")
        if study.pareto is not None:
            second = out.with_name(f"{out.stem}_pareto{out.suffix}")
            lines.append(f"wrote {save_figure(pareto_figure(study.pareto), second)}")
    r = study.result
    return {"text": "\n".join(lines), "json": {
        "design": design.name, "objective": study.problem.objective, "x": r.x,
        "best": r.objective, "feasible": r.feasible, "margins": r.margins,
        "evaluations": r.n_evaluations, "computed": r.n_computed, "seed": r.seed,
        "at_design": study.at_design, "design_values": study.design_values,
        "gain": study.gain, "sensitivity": study.sensitivity,
        "pareto": None if study.pareto is None else study.pareto.table}}


def _quantity(dimension: str, option: str):
    """An argparse type: a number with a unit (or plain SI), converted to SI."""
    from wptskin.units import to_si

    def convert(text: str) -> float:
        try:
            return float(to_si(text, dimension, option))
        except WptskinError as err:
            raise argparse.ArgumentTypeError(str(err)) from err

    return convert


def _capacitor_settings(text: str) -> tuple:
    """An argparse type: ingest's --capacitance, "fit,none" or "948pF" (see ingest)."""
    from wptskin.measure.ingest import capacitor_settings

    try:
        return capacitor_settings(text, "--capacitance")
    except WptskinError as err:
        raise argparse.ArgumentTypeError(str(err)) from err


def _command(commands, name: str, run, summary: str, description: str,
             figure: bool = False) -> argparse.ArgumentParser:
    """Add a subcommand taking a design file and --json (and -o, --dpi for figures)."""
    sub = commands.add_parser(name, help=summary, description=description)
    sub.add_argument("design", help="design file (TOML)")
    if figure:
        sub.add_argument("-o", "--output", required=True,
                         help="output image (.png, .pdf or .svg)")
        sub.add_argument("--dpi", type=int, default=150, help="resolution of raster images")
    sub.add_argument("--json", action="store_true", help="print the results as JSON (SI)")
    sub.set_defaults(run=run)
    return sub


def _parser() -> argparse.ArgumentParser:
    from wptskin.design.specs import STUDY_NAMES

    parser = argparse.ArgumentParser(
        prog="wptskin",
        description="Design and analyse wireless power transfer skins.",
        epilog="Run 'wptskin COMMAND --help' for a command's options.")
    parser.add_argument("--version", action="version", version=f"wptskin {wptskin.__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of errors")
    parser.add_argument("--quiet", dest="quiet_all", action="store_true",
                        help="no progress bars (they show only on a terminal anyway)")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    _command(commands, "check", _check, "validate a design and print its coils",
             "Validate a design file and print a summary table: dimensions, wire lengths, "
             "DC resistances, turns.")
    _command(commands, "geometry", _geometry, "draw the coils of a design",
             "Draw the coils in top and side views with dimensions.", figure=True)
    inductance = _command(commands, "inductance", _inductance, "print L, M, k, R and Q",
                          "Compute the inductance matrix, coupling coefficients, AC "
                          "resistances and Q factors of the design's coils (straight body).")
    inductance.add_argument("--frequency", type=_quantity("frequency", "--frequency"),
                            default=None,
                            help="frequency, e.g. '6.78 MHz' (default: the design's)")
    link = _command(commands, "link", _link, "print efficiencies and optimal loads",
                    "Compute the maximum efficiency of each TX-RX pair and of all receivers "
                    "together, the optimal loads, and the efficiency at the design's load; "
                    "optionally export the impedance matrix.")
    link.add_argument("--touchstone", metavar="FILE",
                      help="write Z(f) of all ports as Touchstone (.sNp, S at 50 ohm)")
    link.add_argument("--start", type=_quantity("frequency", "--start"), default=1e6,
                      help="first frequency of the Touchstone grid (default 1 MHz)")
    link.add_argument("--stop", type=_quantity("frequency", "--stop"), default=20e6,
                      help="last frequency of the Touchstone grid (default 20 MHz)")
    link.add_argument("--points", type=int, default=381,
                      help="frequencies in the Touchstone grid (default 381)")
    link.add_argument("--spice", metavar="FILE",
                      help="write a SPICE subcircuit of the coils at the design frequency")
    posture = _command(commands, "posture", _posture, "coupling as the body bends",
                       "Place the coils on a bent body and print L_TX, k and the "
                       "efficiencies: a C or S shape, a serpentine gait cycle, or the "
                       "paper's bending study.")
    posture.add_argument("--shape", choices=("straight", "C", "S"), default="straight",
                         help="a half-circle bend (C) or two opposite ones (S)")
    posture.add_argument("--radius", type=_quantity("length", "--radius"),
                         help="bending radius of the backbone, e.g. '3 cm'")
    posture.add_argument("--centre", type=_quantity("length", "--centre"),
                         help="arc length the bend is centred on (default: the first unit)")
    posture.add_argument("--gait", choices=("serpentine", "obstacle"),
                         help="one cycle of serpentine locomotion, or obstacle-aided "
                         "locomotion (a held shape moving rearward), instead of a shape")
    posture.add_argument("--duration", type=float, default=30.0,
                         help="obstacle-aided sequence length [s] (default 30)")
    posture.add_argument("--dt", type=float, default=2.0,
                         help="obstacle-aided time step [s] (default 2)")
    posture.add_argument("--steps", type=int, default=16, help="postures per gait cycle")
    posture.add_argument("--alpha0", type=float,
                         help="serpenoid winding angle [rad] (default: the design's "
                         "[studies], else 0.7)")
    posture.add_argument("--study", choices=("bending", "fitting"),
                         help="the studies: bending (straight, C and S at the design's "
                         "radii, see [studies.bending]) or fitting (arc chains of N - 1 and up "
                         "segments against the serpenoid, see [studies.fitting])")
    posture.add_argument("--placement", choices=("top", "side"),
                         help="coil plane parallel to the bending plane (top), or on a side "
                         "wall half the body's width from the backbone (default: the "
                         "design's [layout] placement, else top)")
    posture.add_argument("--side", choices=("convex", "concave"),
                         help="for --placement side: the wall on the outside or the inside "
                         "of the first bend from the head (default: the design's [layout] "
                         "side, else convex; --study bending gives both unless this is "
                         "given)")
    posture.add_argument("--side-offset", type=_quantity("length", "--side-offset"),
                         help="side wall's distance from the backbone (default: half the "
                         "body's width, [body] width)")
    posture.add_argument("-o", "--output", help="draw the posture or study (.png, .pdf)")
    metal = _command(commands, "metal", _metal, "what nearby metal does to the link",
                     "Solve the eddy currents of the design's [[metal]] objects and print "
                     "the change of L, R, k, resonance and efficiency with each object and "
                     "with all.")
    metal.add_argument("--study", choices=("width", "pipe", "ferrite"),
                       help="efficiency against the TX width (the design's [studies.width] "
                       "values, else 0.5-2 times its width) without and with the motors "
                       "(the paper's Fig. 3c), the pipe's drop against its radius and "
                       "height, or the recovery by a ferrite sheet on a metal plane")
    metal.add_argument("--measure", default="pair_direct",
                       help="for --study width: the measure, NAME or NAME/TUNING "
                       "(pair_direct, the paper's and the default; pair_loop, "
                       "joint_direct, joint_loop; /matched or /fixed)")
    metal.add_argument("--height", type=_quantity("length", "--height"), default=0.01,
                       help="for --study ferrite: the metal plane's height above the TX "
                       "(default 1 cm)")
    field = _command(commands, "field", _field, "draw the TX's magnetic field",
                     "Draw |B| of the TX in the section through the first RX and in the RX "
                     "plane.", figure=True)
    field.add_argument("--current", type=_quantity("current", "--current"), default=1.0,
                       help="TX current amplitude, e.g. '1 A' (default 1 A)")
    optimise = _command(commands, "optimise", _optimise, "find the best design",
                        "Run the design file's [optimise] table: the objective over the "
                        "parameters' bounds with its constraints (differential evolution "
                        "or a local method, seeded), the design's own point against the "
                        "optimum, the sensitivity around it, and a Pareto front if asked.")
    optimise.add_argument("--cache", metavar="DIR",
                          help="evaluation cache: an interrupted run resumes from it")
    optimise.add_argument("--workers", type=int,
                          help="local processes for the evaluations (default: one)")
    optimise.add_argument("--scheduler", metavar="ADDRESS",
                          help="a dask.distributed scheduler, e.g. tcp://10.0.0.5:8786")
    optimise.add_argument("-o", "--output",
                          help="draw the search (and FILE_pareto for the front)")
    study = _command(commands, "study", _study, "run one of the report's studies",
                     "Run one named study of the design and print its table(s): summary, "
                     "geometry, coils, width, distance, bending, objects, fitting, gait, "
                     "measurements, power, optimisation.")
    study.add_argument("study", choices=STUDY_NAMES, help="the study")
    study.add_argument("-o", "--output", help="write its figure (several: NAME_1, NAME_2)")
    report = _command(commands, "report", _report, "write the design report (HTML, PDF)",
                      "Run every study of the design (geometry, field, coils and link, "
                      "width, distance, bending, objects, fitting, gait, measurements, "
                      "power, optimisation; their ranges from the design or its "
                      "[studies] tables) and write a self-contained HTML report and a PDF. "
                      "A section that cannot be computed says why in its place; the exit "
                      "status is 1 if any did.")
    report.add_argument("-o", "--output", help="output folder (default reports/DESIGN)")
    report.add_argument("--no-pdf", action="store_true", help="write the HTML only")
    report.add_argument("--sections", metavar="A,B",
                        help="only these sections (comma-separated: "
                        f"{', '.join(STUDY_NAMES)})")
    report.add_argument("--skip", metavar="A,B", help="leave these sections out")
    report.add_argument("--workers", type=int,
                        help="local processes for the optimisation section (default one)")
    report.add_argument("--verbose", action="store_true", help="print each section's time")
    report.add_argument("--quiet", action="store_true", help="no progress bar")
    budget = _command(commands, "budget", _budget, "where every watt goes",
                      "Solve the power chain (amplifier, drive loop, TX, RX coils, "
                      "rectifiers, regulators, battery boards) for the DC power of every "
                      "joint unit and every stage's loss; optionally check it with an "
                      "ngspice transient, or follow it over a gait with the cells' charge.")
    budget.add_argument("--supply", type=_quantity("voltage", "--supply"),
                        help="supply voltage instead of the design's, e.g. '5 V'")
    budget.add_argument("--spice", action="store_true",
                        help="compare every stage with an ngspice transient (needs ngspice)")
    budget.add_argument("--netlist", metavar="FILE",
                        help="write the chain as an ngspice transient netlist")
    budget.add_argument("--gait", choices=("serpentine", "obstacle"),
                        help="power and state of charge over a gait instead")
    budget.add_argument("--steps", type=int, default=16, help="serpentine postures per cycle")
    budget.add_argument("--cycles", type=int, default=3, help="serpentine cycles")
    budget.add_argument("--period", type=float, default=8.0,
                        help="serpentine period [s] (default 8, ASSUMED)")
    budget.add_argument("--duration", type=float, default=30.0,
                        help="obstacle-aided sequence length [s]")
    budget.add_argument("--dt", type=float, default=2.0, help="obstacle-aided time step [s]")
    budget.add_argument("-o", "--output", help="draw the waterfall or the gait (.png)")
    sweep = commands.add_parser(
        "sweep", help="sweep design parameters (parallel, resumable)",
        description="Run a sweep file ([sweep] table: the design, cartesian or zipped "
        "parameters, outputs) on all local cores or a dask cluster, with checkpoints, and "
        "save the result as netCDF (an xarray Dataset).")
    sweep.add_argument("sweep", help="sweep file (TOML)")
    sweep.add_argument("-o", "--output", help="netCDF file (default reports/SWEEP.nc)")
    sweep.add_argument("--checkpoint", metavar="DIR",
                       help="checkpoint folder: a killed sweep resumes from it")
    sweep.add_argument("--scheduler", metavar="ADDRESS",
                       help="a dask.distributed scheduler, e.g. tcp://10.0.0.5:8786")
    sweep.add_argument("--workers", type=int, help="local processes (default: all cores)")
    sweep.add_argument("--json", action="store_true", help="print the results as JSON (SI)")
    sweep.set_defaults(run=_sweep)
    cache = commands.add_parser(
        "cache", help="the disk cache of what runs computed",
        description="Show or empty the disk cache where the eddy-current and half-space "
        "solutions, the coils' AC resistances, the serpentine fitting's random sets and "
        "the report's optimiser evaluations are kept between runs (WPTSKIN_CACHE_DIR, "
        "else the user cache folder; WPTSKIN_CACHE=0 turns it off).")
    cache.add_argument("action", choices=("info", "clear"), help="show it, or empty it")
    cache.add_argument("--json", action="store_true", help="print the results as JSON")
    cache.set_defaults(run=_cache)
    ingest = commands.add_parser(
        "ingest", help="tabulate and plot a batch of measurements",
        description="Read Touchstone files (with their sidecar TOML tags), extract L, k, Q "
        "and the maximum efficiency, and write a tidy CSV (one row per file), the spectra "
        "(one row per file and frequency) and figures of the paper's experiments that the "
        "tags show (efficiency against distance, bending radius, objects).")
    ingest.add_argument("files", nargs="+", help="Touchstone files (.s1p, .s2p)")
    ingest.add_argument("-o", "--output", required=True, help="output folder")
    ingest.add_argument("--frequency", type=_quantity("frequency", "--frequency"),
                        default=6.78e6, help="design frequency (default 6.78 MHz)")
    ingest.add_argument("--capacitance", type=_capacitor_settings, metavar="C1[,C2]",
                        help="what to take out of each port's L and Q, overriding the "
                        "sidecars: auto (a series capacitor where the port resonates), "
                        "fit, none or a capacitance such as 948pF; one for all ports or "
                        "one per port (default: the sidecar's series_capacitance, else "
                        "auto)")
    ingest.add_argument("--json", action="store_true", help="print the results as JSON (SI)")
    ingest.set_defaults(run=_ingest)
    calibrate = _command(commands, "calibrate", _calibrate,
                         "compare the model with a measurement and fit it",
                         "Fit the model's free parameters (terms added to it: extra series "
                         "resistance and inductance per coil, a k scale, tuning "
                         "capacitances; or its geometry: the TX's and RX's pitch, the "
                         "distance, a lateral offset) to a measured Touchstone file, print "
                         "the fitted values with their errors and the residuals, and draw "
                         "model against measurement. Without a file, fit the geometry to "
                         "the design's measured L ([calibration.tx] / [calibration.rx]).")
    calibrate.add_argument("measurement", nargs="?",
                           help="Touchstone file (.s1p or .s2p); without it, the geometry "
                           "given by --fit is fitted to the design's measured L")
    calibrate.add_argument("--ports", nargs="+", metavar="PORT",
                           help="the coils on the ports: tx, drive or unit names (default: "
                           "the sidecar's, else drive and the first unit)")
    calibrate.add_argument("--fit", default=None,
                           help="comma-separated parameter groups: terms added to the "
                           "model (extra_resistance, series_inductance, coupling_scale, "
                           "capacitance) or the geometry itself (tx.pitch, rx.pitch, "
                           "layout.distance, layout.lateral_offset); 'none' to compare "
                           "only (default with a file: extra_resistance,coupling_scale,"
                           "capacitance; without one: the design's [calibration.fit])")
    calibrate.add_argument("--band", nargs=2, type=_quantity("frequency", "--band"),
                           metavar=("LOW", "HIGH"),
                           help="frequencies fitted (default 0.8-1.2 x design frequency)")
    calibrate.add_argument("--bare", action="store_true",
                           help="the measured terminals exclude the tuning capacitors")
    calibrate.add_argument("--metal", action="store_true",
                           help="the design's metal objects were present")
    calibrate.add_argument("-o", "--output", help="draw model against measurement (.png)")
    synthesize = _command(commands, "synthesize", _synthesize,
                          "write synthetic measurements of the paper's experiments",
                          "Generate two-port Touchstone files (with sidecars marked "
                          "synthetic) from the model for the paper's experiments: distance "
                          "0.5-2 cm with and without joint units, C and S bends, objects.")
    synthesize.add_argument("-o", "--output", required=True, help="output folder")
    synthesize.add_argument("--experiment", nargs="+",
                            choices=("distance", "bending", "objects"),
                            help="only these experiments (default: all)")
    synthesize.add_argument("--noise", type=float, default=None,
                            help="VNA trace noise on S (default 2e-4, -74 dB)")
    return parser


#: Commands that compute no inductance (no kernels compiled ahead for them).
_NO_KERNELS = {"check", "geometry", "cache"}


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    parser = _parser()
    args = parser.parse_args(argv)
    from wptskin.runtime.progress import quiet

    silent = args.quiet_all or getattr(args, "quiet", False)
    if args.command not in _NO_KERNELS:
        from wptskin.em.kernel_cache import compile_kernels, kernels_cached

        if not kernels_cached():  # a first run: compile ahead, both groups at once
            if not silent and sys.stderr.isatty():
                print("wptskin: compiling the inductance kernels for this machine (once, a "
                      "few seconds; numba keeps them for every later run)", file=sys.stderr)
            compile_kernels(progress=not silent)
    try:
        with quiet(silent):
            result = args.run(args)
    except WptskinError as err:
        if args.debug:
            raise
        print(f"wptskin: error: {err}", file=sys.stderr)
        return 1
    calibration = getattr(args, "calibration", None)
    if calibration is not None:  # every output of a calibrated design says so, first
        ports = (f"(ports {', '.join(calibration['ports'])}) " if calibration["ports"]
                 else "")
        result["text"] = (f"CALIBRATED: the model is fitted to {calibration['source']} "
                          f"{ports}as the design file asks:\n"
                          + "".join(f"  {n}\n" for n in calibration["notes"])
                          + "\n" + result["text"])
        result["json"] = {"calibration": calibration, **result["json"]}
    try:
        print(json.dumps(result["json"], indent=2) if args.json else result["text"])
        sys.stdout.flush()
    except BrokenPipeError:  # the reader (| head) went away: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    return result.get("status", 0)
