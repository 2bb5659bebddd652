"""Text and JSON-ready data of results, as the command line prints them.

Each function takes a result of the package (a power budget, a gait's power, a fit, a
report's outcomes, a sweep) and returns its aligned text, its text lines, or the plain
dict that :func:`json.dumps` writes; nothing here computes or prints. Numbers in the
JSON-ready data are SI (efficiencies as fractions [1]); the text shows them in display
units (W, uH, %, MB).

Examples
--------
>>> from types import SimpleNamespace
>>> outcome = SimpleNamespace(name="coils", status="ok", seconds=1.25, message="")
>>> outcome_lines([outcome])
['  coils         ok          1.2 s']
>>> print(calibration_header({"source": "bench.s2p", "ports": ["tx", "unit 1"],
...                           "notes": ["tx.pitch: 3.00 -> 3.10 mm"]}), end="")
CALIBRATED: the model is fitted to bench.s2p (ports tx, unit 1) as the design file asks:
  tx.pitch: 3.00 -> 3.10 mm
<BLANKLINE>
"""

from __future__ import annotations

import numpy as np

import wptskin
from wptskin.units import format_quantity, si_unit

__all__ = ["design_calibration_json", "calibration_header", "link_provenance",
           "fitting_text", "fitting_json", "worst_posture_line", "field_lines",
           "field_json", "calibration_fit_json", "design_efficiency_line",
           "coil_values_line", "coil_values_json", "target_fit_json", "budget_text",
           "budget_json", "reference_power_text", "spice_comparison_text",
           "spice_comparison_json", "gait_power_lines", "gait_power_json",
           "outcome_lines", "failure_lines", "outcomes_json", "section_lines",
           "section_tables_json", "cache_usage_text", "cache_usage_json",
           "sweep_summary_lines", "optimisation_json"]


# --- calibration -------------------------------------------------------------------------

def design_calibration_json(fit) -> dict:
    """What a design file's ``[calibration.fit]`` did, as JSON-ready data.

    Parameters
    ----------
    fit : CalibrationFit or TargetFit
        From :func:`wptskin.measure.calibrate.calibrated_design`.

    Returns
    -------
    dict
        ``source``, ``ports`` (list), ``values`` and ``errors`` (by parameter, SI),
        ``residual_before``, ``residual_after`` [1], ``notes`` (list of str) and ``units``.
    """
    return {"source": fit.source, "ports": list(fit.ports), "values": fit.values,
            "errors": fit.errors, "residual_before": fit.residual_before,
            "residual_after": fit.residual_after, "notes": list(fit.notes),
            "units": _fit_units(fit)}


def _fit_units(fit) -> dict:
    """The SI unit of each fitted parameter, and of the relative residuals ("1")."""
    from wptskin.measure.calibrate import PARAMETER_UNITS

    return {**{k: si_unit(PARAMETER_UNITS[k]) for k in fit.values},
            "residual_before": "1", "residual_after": "1"}


def calibration_header(calibration: dict) -> str:
    """The lines that open every output of a calibrated design, ending with a blank line.

    Parameters
    ----------
    calibration : dict
        From :func:`design_calibration_json` (``source``, ``ports``, ``notes`` are used).

    Returns
    -------
    str
        "CALIBRATED: the model is fitted to SOURCE (ports ...) as the design file asks:",
        then each note indented, then an empty line (the string ends with two newlines).
    """
    ports = (f"(ports {', '.join(calibration['ports'])}) " if calibration["ports"]
             else "")
    return (f"CALIBRATED: the model is fitted to {calibration['source']} "
            f"{ports}as the design file asks:\n"
            + "".join(f"  {n}\n" for n in calibration["notes"]) + "\n")


def calibration_fit_json(fit) -> dict:
    """A fit of the model to a measurement file, as JSON-ready data.

    Parameters
    ----------
    fit : CalibrationFit
        From :func:`wptskin.measure.calibrate.fit_calibration`.

    Returns
    -------
    dict
        ``values``, ``errors`` and ``initial`` (by parameter, SI), ``residual_before``,
        ``residual_after`` [1], ``at_bound`` (the parameters that ended on a bound) and
        ``units``.
    """
    return {"values": fit.values, "errors": fit.errors, "initial": fit.initial,
            "residual_before": fit.residual_before, "residual_after": fit.residual_after,
            "at_bound": list(fit.at_bound), "units": _fit_units(fit)}


def design_efficiency_line(frequency: float, measured: float, error: float,
                           models: dict) -> str:
    """The measured maximum efficiency at the design frequency against the models'.

    Parameters
    ----------
    frequency : float
        The design frequency [Hz].
    measured, error : float
        The measured maximum efficiency and its standard error [1].
    models : dict of str to float
        Each model's maximum efficiency [1], by label ("model", "calibrated").

    Returns
    -------
    str
        "maximum efficiency at 6.78 MHz: measured 71.20 +- 0.30 %, model 72.00 %, ...".
    """
    return (f"maximum efficiency at {frequency / 1e6:g} MHz: measured "
            f"{100 * measured:.2f} +- {100 * error:.2f} %"
            + "".join(f", {label} {100 * v:.2f} %" for label, v in models.items()))


def coil_values_line(label: str, params, rx: int) -> str:
    """L and R of the TX and one RX and their coupling, on one line.

    Parameters
    ----------
    label : str
        What the values are ("model", "calibrated"), first on the line.
    params : CoilParameters
        From :func:`wptskin.link.coil_parameters`; the TX is coil 0.
    rx : int
        The index of the RX coil shown.

    Returns
    -------
    str
        "LABEL: L_TX ... uH, L_RX ... uH, R_TX ... ohm, R_RX ... ohm, k ... (TX-RX1)".
    """
    p = params
    return (f"{label}: L_TX {p.inductance[0, 0] * 1e6:.4f} uH, L_RX "
            f"{p.inductance[rx, rx] * 1e6:.4f} uH, R_TX {p.resistance[0]:.4f} ohm, "
            f"R_RX {p.resistance[rx]:.4f} ohm, k {p.coupling[0, rx]:.5f} "
            f"({p.names[0]}-{p.names[rx]})")


def coil_values_json(params, rx: int) -> dict:
    """The values of :func:`coil_values_line` as JSON-ready data.

    Returns
    -------
    dict
        ``inductance`` [H] and ``resistance`` [ohm] of the TX and the RX (lists of two),
        ``coupling`` [1] between them, the calibration ``notes`` of the coils and ``units``.
    """
    p = params
    return {"inductance": [p.inductance[0, 0], p.inductance[rx, rx]],
            "resistance": [p.resistance[0], p.resistance[rx]],
            "coupling": p.coupling[0, rx], "notes": list(p.calibration_notes),
            "units": {"inductance": "H", "resistance": "ohm", "coupling": "1"}}


def target_fit_json(fit) -> dict:
    """A fit of the geometry to a design's measured L, as JSON-ready data.

    Parameters
    ----------
    fit : TargetFit
        From :func:`wptskin.measure.geometry_fit.fit_targets`.

    Returns
    -------
    dict
        ``values``, ``initial`` and ``bounds`` (lists of two) by parameter [m],
        ``targets``, ``model_before`` and ``model_after`` (the measured and modelled L
        by coil, ``"L_TX"``, ``"L_RX"``) and ``units``.
    """
    return {"values": fit.values, "initial": fit.initial,
            "bounds": {k: list(v) for k, v in fit.bounds.items()}, "targets": fit.targets,
            "model_before": fit.model_before, "model_after": fit.model_after,
            "units": {**_fit_units(fit), **dict.fromkeys(fit.targets, "H")}}


# --- the link, postures and the field ----------------------------------------------------

def link_provenance(design, link) -> str:
    """Where exported link data comes from: the package, the design file, the ports.

    Parameters
    ----------
    design : Design
        The design (its name, file and the file's SHA-256).
    link : Link
        Its link (the port names and calibration notes).

    Returns
    -------
    str
        Lines for a Touchstone or SPICE file's comments.
    """
    return (f"wptskin {wptskin.__version__}: {design.name} ({design.source}, sha256 "
            f"{design.sha256})\nports: " + ", ".join(link.names)
            + "".join(f"\ncalibrated: {n}" for n in link.calibration_notes))


def fitting_text(study, name: str) -> str:
    """The arc-chain fit of the serpenoid as a titled table of RMSE [cm].

    Parameters
    ----------
    study : FittingStudy
        From :func:`wptskin.studies.fitting`.
    name : str
        The design's name, in the title.

    Returns
    -------
    str
        The title, a blank line and :meth:`~wptskin.posture.FittingStudy.format_table`.
    """
    return f"{name}: arc-chain fit of the serpenoid (RMSE)\n\n" + study.format_table()


def fitting_json(study) -> dict:
    """The table of :func:`fitting_text` as JSON-ready data: lists by column, RMSE in m."""
    table = study.table()  # N (segments, "1"), then RMSE columns: each key's unit
    return {**{k: np.asarray(v).tolist() for k, v in table.items()},
            "units": {k: "1" if k == "N" else "m" for k in table}}


def worst_posture_line(results, design) -> str:
    """The lowest efficiency over a series of postures (a gait), of all RX and of one.

    Parameters
    ----------
    results : sequence of PostureResult
        One per posture.
    design : Design
        The design (driven through its drive loop, if it has one).

    Returns
    -------
    str
        "worst: X % (all RX, joint_loop), Y % (one RX alone, pair_loop)": the lowest
        ``joint_as_driven`` and the lowest ``pair_as_driven`` of any RX
        (:class:`~wptskin.link.bending.PostureResult`), named by their measures
        (``_direct`` for a design without a drive loop).
    """
    worst = min(results, key=lambda r: r.joint_as_driven)
    drive = "loop" if design.drive_loop is not None else "direct"
    return (f"worst: {100 * worst.joint_as_driven:.2f} % (all RX, joint_{drive}), "
            f"{100 * min(r.pair_as_driven.min() for r in results):.2f} % (one RX alone, "
            f"pair_{drive})")


def field_lines(design, at_rx) -> list[str]:
    """|B| of the TX at the centre of each RX, one line each, in uT.

    Parameters
    ----------
    design : Design
        The design (its units' names).
    at_rx : array_like, shape (U,)
        |B| at each RX centre [T] (``field_maps(...)["rx_centres"]``).
    """
    return [f"|B| at the centre of RX {u.name}: {b * 1e6:.4g} uT"
            for u, b in zip(design.units, at_rx, strict=True)]


def field_json(design, at_rx) -> dict:
    """The values of :func:`field_lines` as JSON-ready data (by unit name, T; units)."""
    return {"field_at_rx_centres": dict(zip([u.name for u in design.units],
                                            np.asarray(at_rx).tolist(), strict=True)),
            "units": {"current": "A", "field_at_rx_centres": "T"}}


# --- the power chain ---------------------------------------------------------------------

def budget_text(budget, title: str) -> str:
    """The waterfall of a :class:`~wptskin.power.budget.PowerBudget` as aligned text.

    Parameters
    ----------
    budget : PowerBudget
        From :func:`wptskin.power.budget.operating_point`.
    title : str
        The first line.

    Returns
    -------
    str
        Every stage's power [W] and its share of the input [%], the power delivered and
        the DC-to-DC efficiency, and each unit's rectifier voltage [V], regulator input
        current [mA] and whether it is in regulation.
    """
    rows = budget.stages()
    supply = rows[0][1]
    width = max(len(name) for name, _ in rows)
    lines = [title, "", f"{'stage'.ljust(width)}  {'power':>9}  {'of input':>8}",
             f"{'-' * width}  {'-' * 9}  {'-' * 8}"]
    for name, value in rows:
        lines.append(f"{name.ljust(width)}  {value:7.3f} W  {100 * value / supply:6.2f} %")
    lines += ["", f"delivered {budget.delivered_power:.3f} W of {supply:.3f} W: "
              f"{100 * budget.efficiency:.1f} % DC to DC"]
    for u in budget.units:
        state = "BROWNED OUT" if u.browned_out else "in regulation"
        lines.append(f"{u.name}: rectifier {u.rectifier.dc_voltage:.2f} V, "
                     f"{1e3 * u.regulator.input_current:.1f} mA, regulator {state}")
    return "\n".join(lines)


def budget_json(budget) -> dict:
    """A power budget as JSON-ready data.

    Returns
    -------
    dict
        ``stages`` (power by stage [W]), ``efficiency`` (DC to DC [1]), ``joint_units``
        (by name: ``dc_voltage`` of the rectifier [V] and ``browned_out``) and ``units``
        (the unit of each quantity, as in every other command's JSON).
    """
    return {"stages": dict(budget.stages()), "efficiency": budget.efficiency,
            "joint_units": {u.name: {"dc_voltage": u.rectifier.dc_voltage,
                                     "browned_out": u.browned_out} for u in budget.units},
            "units": {"stages": "W", "efficiency": "1", "dc_voltage": "V"}}


def reference_power_text(reference, paper) -> str:
    """The supply that draws a reference's input power and what it delivers there.

    Parameters
    ----------
    reference : Reference
        The design's ``[reference]``, with ``input_power`` [W].
    paper : (float, PowerBudget) or None
        The supply voltage [V] that draws it and the budget there
        (:func:`wptskin.studies.power`); None if no supply in range does.

    Returns
    -------
    str
        One line.
    """
    watts = reference.input_power
    if paper is None:
        return f"the reference's {watts:g} W in: no supply in range draws it"
    volts, at = paper
    out = ("" if reference.delivered_power is None else
           f"; the reference: {reference.delivered_power:g} W")
    return (f"the reference's {watts:g} W in ({reference.source}): drawn at a "
            f"{volts:.2f} V supply, delivering {at.delivered_power:.2f} W "
            f"({100 * at.efficiency:.1f} %{out})")


def spice_comparison_text(rows) -> str:
    """The ngspice transient against the analytic chain, one aligned line per stage.

    Parameters
    ----------
    rows : sequence of SpiceComparison
        From :func:`wptskin.power.spice.compare_with_spice`.

    Returns
    -------
    str
        A title line, then per stage: the analytic and the simulated value in its unit
        and their difference (in points of the input; voltages in percent).
    """
    width = max(len(r.name) for r in rows)
    return ("ngspice transient against the analytic model (difference in points of the "
            "input; voltages in percent)\n"
            + "\n".join(f"{r.name.ljust(width)}  {r.analytic:9.4f} {r.unit}  "
                        f"{r.spice:9.4f} {r.unit}  {100 * r.difference:+6.2f}"
                        for r in rows))


def spice_comparison_json(rows) -> list[dict]:
    """The rows of :func:`spice_comparison_text` as JSON-ready data (SI, differences [1])."""
    return [{"stage": r.name, "unit": r.unit, "analytic": r.analytic, "spice": r.spice,
             "difference": r.difference} for r in rows]


def gait_power_lines(result, title: str) -> list[str]:
    """Power and charge of every joint unit over a gait, and its brown-outs, as lines.

    Parameters
    ----------
    result : GaitPower
        From :func:`wptskin.power.gait.gait_power`.
    title : str
        Opens the first line, followed by the number of postures and the time span.

    Returns
    -------
    list of str
        The title line and a blank line; per unit the range of the power into its
        battery board and to its load [W] and its charge at the start and the end [%];
        the brown-outs (unit and time [s]) or "none"; for every cell that lost charge,
        the time until it would be empty at that mean drain [s].
    """
    lines = [f"{title}, {len(result.times)} postures over "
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
    return lines


def gait_power_json(result) -> dict:
    """A gait's power as JSON-ready data.

    Returns
    -------
    dict
        ``times`` [s], ``joint_units`` (names), ``board_input``, ``load`` and ``cell``
        [W] and ``charge`` [1] (lists per time of lists per unit), ``brownouts`` ((unit,
        time [s]) pairs), ``supply_power`` [W] and ``units`` (the unit of each quantity).
    """
    return {"times": result.times.tolist(), "joint_units": list(result.names),
            "board_input": result.board_input.tolist(), "load": result.load.tolist(),
            "cell": result.cell.tolist(), "charge": result.charge.tolist(),
            "brownouts": result.brownouts(), "supply_power": result.supply_power.tolist(),
            "units": {"times": "s", "board_input": "W", "load": "W", "cell": "W",
                      "charge": "1", "brownouts": "s", "supply_power": "W"}}


# --- reports, studies, the cache, sweeps and optimisations ----------------------------------

def outcome_lines(outcomes) -> list[str]:
    """Each report section's status and wall time [s], one aligned line each.

    Parameters
    ----------
    outcomes : sequence of SectionOutcome
        From :func:`wptskin.report.build.write_design_report`.
    """
    return [f"  {o.name:<13} {o.status:<8} {o.seconds:6.1f} s" for o in outcomes]


def failure_lines(outcomes) -> list[str]:
    """Why each failed section of a report could not be computed, one line each."""
    return [f"section {o.name!r} could not be computed: {o.message}" for o in outcomes
            if o.status == "failed"]


def outcomes_json(outcomes) -> list[dict]:
    """The report's sections as JSON-ready data: name, status, seconds [s], message."""
    return [{"name": o.name, "status": o.status, "seconds": o.seconds,
             "message": o.message} for o in outcomes]


def section_lines(part) -> list[str]:
    """The tables and paragraphs of a report section as text (its figures left out).

    Parameters
    ----------
    part : Section
        From :func:`wptskin.report.sections.section`.

    Returns
    -------
    list of str
        Each table (after a blank line: its title, a blank line, its header and rows as
        columns two spaces apart) and each text, in the section's order.
    """
    from wptskin.report.document import FigureItem, TableItem

    lines = []
    for item in part.items:
        if isinstance(item, TableItem):
            cells = [item.columns, *item.rows]
            widths = [max(len(str(r[i])) for r in cells) for i in range(len(item.columns))]
            lines += ["", item.title, ""] + ["  ".join(str(c).ljust(w) for c, w in zip(
                row, widths, strict=True)).rstrip() for row in cells]
        elif not isinstance(item, FigureItem):
            lines += ["", item.text]
    return lines


def section_tables_json(part) -> list[dict]:
    """The tables of a report section as JSON-ready data: title, columns, rows (text)."""
    from wptskin.report.document import TableItem

    return [{"title": t.title, "columns": t.columns, "rows": t.rows}
            for t in part.items if isinstance(t, TableItem)]


def cache_usage_text(folder, entries: int, size: int, enabled: bool, kinds: dict) -> str:
    """The disk cache's folder, entries and size, and each kind's, as text.

    Parameters
    ----------
    folder : path-like
        The cache folder.
    entries, size : int
        Its entries and their size [bytes].
    enabled : bool
        Whether the cache is on (``WPTSKIN_CACHE`` is not 0).
    kinds : dict of str to (int, int)
        Entries and size [bytes] of each kind; kinds without entries are left out.

    Returns
    -------
    str
        "FOLDER: N entries, X MB", then one aligned line per kind.
    """
    state = "" if enabled else " (off: WPTSKIN_CACHE=0)"
    lines = "".join(f"\n  {kind:<12} {n:6d} entries {b / 1e6:8.1f} MB"
                    for kind, (n, b) in kinds.items() if n)
    return f"{folder}: {entries} entries, {size / 1e6:.1f} MB{state}{lines}"


def cache_usage_json(folder, entries: int, size: int, enabled: bool, kinds: dict) -> dict:
    """The values of :func:`cache_usage_text` as JSON-ready data (sizes in bytes)."""
    return {"folder": str(folder), "entries": entries, "bytes": size, "enabled": enabled,
            "kinds": {k: {"entries": n, "bytes": b} for k, (n, b) in kinds.items()}}


def sweep_summary_lines(name: str, grid, ds) -> list[str]:
    """A sweep's cases, its best joint efficiency and where, and its failed cases.

    Parameters
    ----------
    name : str
        The design's name.
    grid : Grid
        The swept parameters (:func:`wptskin.sweep.read_sweep`).
    ds : xarray.Dataset
        The result (:func:`wptskin.sweep.run_sweep`).

    Returns
    -------
    list of str
        The number of cases and the grid's shape; the highest joint efficiency [%] (the
        output ``joint_loop`` if the dataset has it, else ``joint_direct``) and the
        parameters there with their units, if swept; the number of failed cases, if any.
    """
    lines = [f"{name}: {len(grid)} cases ({grid.kind}: "
             + " x ".join(f"{n} ({len(v)})" for n, v in zip(grid.names, grid.values,
                                                             strict=True)) + ")"]
    joint = next((name for name in ("joint_loop", "joint_direct") if name in ds), None)
    if joint is not None:
        eta = ds[joint]
        best = np.unravel_index(int(np.nanargmax(eta.values)), eta.shape)
        where = ", ".join(  # "tx.width = 0.03 m"; a count (unit "1") as a plain number
            f"{d} = {format_quantity(float(ds[d].values[i]), ds[d].attrs.get('units', '1'), 6)}"
            .rstrip() for d, i in zip(eta.dims, best, strict=True) if d in ds.coords)
        lines.append(f"best joint efficiency ({joint}) "
                     f"{100 * float(np.nanmax(eta.values)):.2f} % at {where}")
    if ds.attrs.get("failed_cases"):
        lines.append(f"{ds.attrs['failed_cases']} cases failed (NaN; see the `error` "
                     "variable)")
    return lines


def optimisation_json(study) -> dict:
    """An optimisation's result as JSON-ready data (its text: ``optimisation_text``).

    Parameters
    ----------
    study : DesignStudy
        From :func:`wptskin.optimise.spec.design_study`.

    Returns
    -------
    dict
        ``objective`` (its name), ``x`` (the optimum's parameters, SI), ``best``,
        ``feasible``, ``margins``, ``evaluations``, ``computed``, ``seed``,
        ``at_design``, ``design_values``, ``gain``, ``sensitivity`` and ``pareto`` (the
        front's table, or None).
    """
    r = study.result
    return {"objective": study.problem.objective, "x": r.x, "best": r.objective,
            "feasible": r.feasible, "margins": r.margins, "evaluations": r.n_evaluations,
            "computed": r.n_computed, "seed": r.seed, "at_design": study.at_design,
            "design_values": study.design_values, "gain": study.gain,
            "sensitivity": study.sensitivity,
            "pareto": None if study.pareto is None else study.pareto.table}
