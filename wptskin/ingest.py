"""Batch ingest of measurements: read, tag, extract, and tabulate the paper's experiments.

Level 3. Each Touchstone file is read with :func:`~wptskin.iotools.read_touchstone`, its
sidecar (:mod:`wptskin.iotools.sidecar`) gives the conditions, and
:mod:`wptskin.extract` gives L, k, Q, the maximum efficiency and the optimal load, with
values at the design frequency from local fits. :func:`summary_rows` and
:func:`spectrum_rows` turn the result into tidy tables (one observation per row) and
:func:`experiment_groups` sorts the files into the paper's three experiments by what
their tags vary.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from wptskin import extract
from wptskin._display import Display
from wptskin.errors import InputError, WptskinWarning
from wptskin.iotools import read_touchstone
from wptskin.iotools.sidecar import Sidecar, read_sidecar, sidecar_path

__all__ = ["IngestedFile", "ingest", "summary_rows", "spectrum_rows", "experiment_groups",
           "SUMMARY_COLUMNS", "SPECTRUM_COLUMNS"]


@dataclass(frozen=True, repr=False)
class IngestedFile(Display):
    """One measurement file, its tags and what was extracted from it.

    Attributes
    ----------
    path : str
        The Touchstone file.
    sidecar : Sidecar
        Its tags (an empty Sidecar with ``path`` None if it has none).
    result : OnePortResult or TwoPortResult
        Extracted parameters versus frequency (:mod:`wptskin.extract`).
    point : PointEstimate or None
        The values at the design frequency, or None if it is outside the band.
    warnings : tuple of str
        Warnings raised while reading the file (collected here, not re-raised).
    """

    path: str
    sidecar: Sidecar
    result: object
    point: object
    warnings: tuple


def ingest(paths, frequency=extract.DESIGN_FREQUENCY, window: int = 11,
           progress: bool = False) -> list[IngestedFile]:
    """Read, tag and extract every file.

    Parameters
    ----------
    paths : sequence of path-like
        One- or two-port Touchstone files.
    frequency : float, optional
        The design frequency [Hz] for the point values (default 6.78 MHz).
    window : int, optional
        Points in each local fit (:func:`wptskin.extract.at_frequency`).
    progress : bool, optional
        Show a progress bar on stderr.

    Returns
    -------
    list of IngestedFile

    Notes
    -----
    Each port with a series resonance within 20 % of ``frequency`` (Im Z crossing zero
    upwards: a coil tuned by a series capacitor) has that capacitance fitted out of L
    and Q (``capacitance="fit"`` of :func:`wptskin.extract.two_port`), unless its
    sidecar says ``capacitors = false`` or the port is the drive loop.

    Raises
    ------
    FileFormatError, InputError
        For the first file or sidecar that cannot be read (naming it), or a file with
        more than two ports.
    """
    from tqdm import tqdm

    paths = list(paths)
    if not paths:
        raise InputError("`paths` must name at least one Touchstone file; got none.")
    out = []
    for path in tqdm(paths, desc="ingest", unit="file", disable=not progress):
        with warnings.catch_warnings():  # kept in measurement.warnings, reported per file
            warnings.simplefilter("ignore", WptskinWarning)
            measurement = read_touchstone(path)
        n = measurement.network.nports
        if n > 2:
            raise InputError(f"the file must be a one- or two-port measurement; got {n} "
                             "ports.", path=str(path))
        tags = sidecar_path(path)
        sidecar = read_sidecar(tags) if tags.exists() else Sidecar()
        if sidecar.ports is not None and len(sidecar.ports) != n:
            raise InputError(f"`measurement.ports` must name the file's {n} port(s); got "
                             f"{list(sidecar.ports)}.", path=str(tags))
        result = (extract.one_port(measurement) if n == 1 else
                  extract.two_port(measurement, capacitance=_capacitances(sidecar, measurement,
                                                                          frequency)))
        point = None
        if result.frequency[0] <= frequency <= result.frequency[-1]:
            point = extract.at_frequency(result, frequency, window=min(window,
                                                                       result.frequency.size))
        out.append(IngestedFile(str(path), sidecar, result, point, measurement.warnings))
    return out


#: A port is taken as tuned if Im Z crosses zero (upwards) within this fraction of the
#: design frequency: a tuning capacitor resonates its coil near f0.
TUNED_BAND = 0.2


def _capacitances(sidecar: Sidecar, measurement, frequency: float):
    """What to de-embed from each port: "fit" for a tuned coil port, else None.

    A port is tuned when Im Z crosses zero from below within ``TUNED_BAND`` of the design
    frequency (a series resonance), unless the sidecar says ``capacitors = false`` or
    names the port "drive".
    """
    if not sidecar.capacitors:
        return None
    freq, z = extract.network_arrays(measurement)
    ports = sidecar.ports or (None,) * z.shape[1]
    out = []
    for i, port in enumerate(ports):
        x = z[:, i, i].imag
        roots = extract.zero_crossings(freq, x)
        rising = [r for r in roots if np.interp(r * 1.001, freq, x) > 0]
        tuned = any(abs(r / frequency - 1) <= TUNED_BAND for r in rising)
        out.append("fit" if tuned and port != "drive" else None)
    return tuple(out)


#: Columns of :func:`summary_rows`, with their units ("" for none, None for text).
SUMMARY_COLUMNS = {
    "file": None, "synthetic": None, "ports": None, "distance": "m", "posture": None,
    "bend_radius": "m", "object": None, "joint_units": None, "frequency": "Hz",
    "l1": "H", "l2": "H", "r1": "ohm", "r2": "ohm", "k": "", "k_error": "", "q1": "",
    "q2": "", "efficiency": "", "efficiency_error": "", "load_real": "ohm",
    "load_imag": "ohm", "resonance1": "Hz", "resonance2": "Hz", "masked_points": "",
    "points": "", "max_asymmetry": ""}

#: Columns of :func:`spectrum_rows`.
SPECTRUM_COLUMNS = {"file": None, "frequency": "Hz", "r1": "ohm", "x1": "ohm", "r2": "ohm",
                    "x2": "ohm", "r21": "ohm", "x21": "ohm", "k": "", "efficiency": "",
                    "masked": None}


def _real(value) -> float:
    return float("nan") if value is None else float(np.real(value))


def summary_rows(files) -> list[dict]:
    """One row per file: its tags and the values at the design frequency (SI).

    Missing values (a one-port's k, a tag the sidecar does not give) are None for text
    and NaN for numbers; the columns are :data:`SUMMARY_COLUMNS`. Tuned ports have
    their series capacitance fitted out of L and Q (see :func:`ingest`).

    With a port on the drive loop, both ports see the TX resonator (its reflected
    impedance is in Z11 and Z22): L, Q and k of either side are not coil values and
    are left empty; the efficiency and load are the link's.
    """
    rows = []
    for item in files:
        c = item.sidecar.conditions
        res, pt = item.result, item.point
        two = isinstance(res, extract.TwoPortResult)
        values = {} if pt is None else pt.values
        errors = {} if pt is None else pt.errors
        get, err = values.get, errors.get
        row = {"file": item.path, "synthetic": item.sidecar.synthetic,
               "ports": " / ".join(item.sidecar.ports) if item.sidecar.ports else None,
               "distance": _real(c.distance), "posture": c.posture,
               "bend_radius": _real(c.bend_radius), "object": c.object,
               "joint_units": c.joint_units, "frequency": _real(pt and pt.frequency),
               "points": res.frequency.size}
        if two:
            row.update(l1=_real(get("l1")), l2=_real(get("l2")),
                       r1=_real(get("z11")), r2=_real(get("z22")),
                       k=_real(get("coupling")), k_error=_real(err("coupling")),
                       q1=_real(get("q1")), q2=_real(get("q2")),
                       efficiency=_real(get("efficiency")),
                       efficiency_error=_real(err("efficiency")),
                       load_real=_real(get("load")),
                       load_imag=float("nan") if get("load") is None else float(
                           np.imag(get("load"))),
                       resonance1=_real(res.resonance1), resonance2=_real(res.resonance2),
                       masked_points=int(np.count_nonzero(res.masked)),
                       max_asymmetry=float(np.nanmax(res.asymmetry)))
            if "drive" in (item.sidecar.ports or ()):  # the TX resonator shows through it
                row.update(dict.fromkeys(("l1", "l2", "q1", "q2", "k", "k_error"), math.nan))
        else:
            row.update(l1=_real(get("inductance")), r1=_real(get("resistance")),
                       q1=_real(get("quality_factor")),
                       masked_points=int(np.count_nonzero(res.unphysical)),
                       resonance1=_real(res.resonance))
        rows.append({key: row.get(key, None if unit is None else float("nan"))
                     for key, unit in SUMMARY_COLUMNS.items()})
    return rows


def spectrum_rows(files) -> list[dict]:
    """One row per file and frequency: R, X of each port, the mutual impedance, k, eta."""
    rows = []
    for item in files:
        res = item.result
        if isinstance(res, extract.TwoPortResult):
            for i, f in enumerate(res.frequency):
                rows.append({"file": item.path, "frequency": float(f),
                             "r1": float(res.z11[i].real), "x1": float(res.z11[i].imag),
                             "r2": float(res.z22[i].real), "x2": float(res.z22[i].imag),
                             "r21": float(res.z21[i].real), "x21": float(res.z21[i].imag),
                             "k": float(res.coupling[i]), "efficiency": float(
                                 res.efficiency[i]), "masked": bool(res.masked[i])})
        else:
            for i, f in enumerate(res.frequency):
                rows.append({"file": item.path, "frequency": float(f),
                             "r1": float(res.resistance[i]),
                             "x1": float(res.impedance[i].imag),
                             "r2": math.nan, "x2": math.nan, "r21": math.nan, "x21": math.nan,
                             "k": math.nan, "efficiency": math.nan,
                             "masked": bool(res.unphysical[i])})
    return rows


def _plain(row) -> bool:
    return row["object"] in (None, "none")


def _straight(row) -> bool:
    return row["posture"] in (None, "straight")


def experiment_groups(rows) -> dict[str, list[dict]]:
    """The summary rows of each of the paper's experiments that the tags show.

    Returns
    -------
    dict
        ``"distance"``: straight, no object, with a distance, if two or more distances
        occur; ``"bending"``: the C and S postures without an object, after the straight
        ones at the same distance and joint units (the reference); ``"objects"``: the
        straight body with an object, after those with object "none" at the same
        distance and joint units. A file may be in several groups.
    """
    two = [r for r in rows if not math.isnan(r["efficiency"])]
    groups = {}
    distance = [r for r in two if _straight(r) and _plain(r) and not math.isnan(
        r["distance"])]
    if len({r["distance"] for r in distance}) >= 2:
        groups["distance"] = distance
    bent = [r for r in two if _plain(r) and r["posture"] in ("C", "S")]
    if bent:
        groups["bending"] = _references(two, bent, lambda r: _straight(r) and _plain(r))
    objects = [r for r in two if _straight(r) and not _plain(r)]
    if objects:
        groups["objects"] = _references(two, objects, lambda r: _straight(r) and r[
            "object"] == "none")
    return groups


def _references(rows, cases, is_reference) -> list[dict]:
    """Reference rows (``is_reference``) at the cases' distance and joint units, then cases."""
    keys = {(r["distance"], r["joint_units"]) for r in cases}
    return [r for r in rows if is_reference(r) and (r["distance"], r["joint_units"]) in keys
            ] + cases
