"""The commands on measurements: ingest, calibrate, synthesize.

Each ``run_*`` function takes the parsed arguments and returns the command's output,
``{"text": str, "json": dict}``, which :func:`wptskin.cli.main` prints; the text and
JSON of the results come from :mod:`wptskin.report`. Heavy packages are imported inside
the functions.
"""

from __future__ import annotations

import dataclasses
import os

from wptskin.errors import InputError

__all__ = ["run_ingest", "run_calibrate", "run_synthesize"]


def run_ingest(args) -> dict:
    """``wptskin ingest``: tabulate and plot a batch of Touchstone files."""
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
    from wptskin.report.figure_files import save_figure
    from wptskin.report.measurement_figures import experiment_figure, spectra_figure
    from wptskin.report.measurement_tables import experiment_table, file_lines

    files = ingest(args.files, args.frequency, progress=not args.json,
                   capacitance=args.capacitance)
    rows = summary_rows(files)
    out = Path(args.output)
    written = [write_csv(out / "measurements.csv", rows, SUMMARY_COLUMNS),
               write_csv(out / "spectra.csv", spectrum_rows(files), SPECTRUM_COLUMNS)]
    text = [f"{len(files)} files at {args.frequency / 1e6:g} MHz", "", file_lines(rows)]
    data = {"files": rows, "experiments": {},  # the files' SI units; "" (a number) is "1"
            "units": {k: u or "1" for k, u in SUMMARY_COLUMNS.items() if u is not None}}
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


def run_calibrate(args) -> dict:
    """``wptskin calibrate``: fit the model to a measurement (or to the measured L)."""
    from wptskin.iotools import read_design
    from wptskin.link import Link
    from wptskin.measure.calibrate import efficiency_at_design, fit_calibration, measurement_setup
    from wptskin.measure.ports import port_impedance, port_indices
    from wptskin.report.figure_files import save_figure
    from wptskin.report.measurement_figures import overlay_figure
    from wptskin.report.text import calibration_fit_json, design_efficiency_line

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
        fit = fit_calibration(link, freq, measurement.network.z, ports, groups.split(","),
                              capacitors, band, source=name)
        lines += [f"  {n}" for n in fit.notes]
        shown = {fit.link.names[i] for i in (*port_indices(fit.link, ports),
                                             *fit.link.indices("tx"))}
        lines += [f"calibrated: {n}" for n in fit.link.calibration_notes
                  if n.split(":")[0] in shown]  # the TX and the coils on the ports
        models["calibrated"] = port_impedance(fit.link, freq, ports, capacitors)
        data.update(calibration_fit_json(fit))
    if measurement.network.nports == 2:
        f0 = design.frequency
        eta = efficiency_at_design(setup, models, f0)
        value, error = eta.pop("measured")
        lines.append(design_efficiency_line(f0, value, error, eta))
        data["efficiency"] = {"measured": value, **eta}
        data["units"] = {**data.get("units", {}), "efficiency": "1"}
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
    from wptskin.report.text import coil_values_json, coil_values_line, target_fit_json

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
        data.update(target_fit_json(fit))
    else:  # the file's terms on the file's geometry
        params["calibrated"] = coil_parameters(design)
    rx = [i for i, n in enumerate(model.names) if n.startswith("RX")][0]
    for label, p in params.items():
        lines.append(coil_values_line(label, p, rx))
        lines += [f"  {label}: {n}" for n in p.calibration_notes]
        data[label] = coil_values_json(p, rx)
    return {"text": "\n".join(lines), "json": data}


def run_synthesize(args) -> dict:
    """``wptskin synthesize``: synthetic Touchstone files of the paper's experiments."""
    from wptskin.iotools import read_design
    from wptskin.measure.synthetic import SYNTHETIC_NOISE, paper_experiments, write_synthetic
    from wptskin.studies import PAPER_EXPERIMENTS

    design = read_design(args.design)
    experiments = [e for e in paper_experiments(design, **PAPER_EXPERIMENTS)
                   if args.experiment is None or e.group in args.experiment]
    noise = SYNTHETIC_NOISE if args.noise is None else args.noise
    written = write_synthetic(design, args.output, experiments, noise=noise,
                              progress=not args.json)
    return {"text": "\n".join(f"wrote {p} (SYNTHETIC)" for p in written),
            "json": {"design": design.name, "written": [str(p) for p in written],
                     "synthetic": True}}
