"""Sidecar files: the conditions a measurement was taken under, in TOML beside it.

A measurement ``run7.s2p`` may have ``run7.toml`` beside it::

    [measurement]
    description = "TX skin over unit 1, bench"
    ports = ["drive", "unit 1"]    # the coils on VNA ports 1, 2 (see wptskin.measure.ports)
    capacitors = true              # the tuning capacitors are inside the terminals
    series_capacitance = ["none", "auto"]   # per port: what to take out of L and Q
    synthetic = false              # true: generated from the model, not measured

    [conditions]
    tx_rx_distance = "1 cm"        # TX to RX, centreline to centreline
    posture = "C"                  # "straight", "C" or "S"
    bend_radius = "3 cm"           # for C and S
    object = "metal pipe"          # what lies near the skin; "none" for nothing
    joint_units = true             # the joint units (motors) under the RX coils

Every key is optional; unknown keys, wrong types and units are errors that name the
file, the line and the key, as in design files. ``conditions.distance``, the name of
``tx_rx_distance`` before one name per quantity, is read one more release with a
:class:`DeprecationWarning` naming the file and line.

Two keys speak of capacitors, with two meanings:

- ``capacitors`` is a fact about the set-up: whether the coils' tuning capacitors are
  inside the measured terminals. ``wptskin calibrate`` then adds the design's
  capacitors to the model of the ports (false: the bare coils), and extraction takes no
  capacitor out of a port unless ``series_capacitance`` says so.
- ``series_capacitance`` is what extraction does per port (:mod:`wptskin.measure.extract`):
  ``"auto"`` (the default where ``capacitors`` is true: fit the series C out of L and Q
  where the port shows a series resonance), ``"fit"`` (fit it, an error where there is
  none), ``"none"`` (keep the effective L = Im Z / omega), or a capacitance with its
  unit (``"948 pF"``: take that value out). One string applies to every port; an array
  gives one per port.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import tomli_w

from wptskin.errors import InputError, UnitError, deprecated_alias, renamed_parameter
from wptskin.iotools import schema as s
from wptskin.iotools.atomic import atomic_path
from wptskin.iotools.toml_file import convert, parse_toml, read_bytes
from wptskin.units import to_si

__all__ = ["Conditions", "Sidecar", "POSTURES", "CAPACITANCE_WORDS", "sidecar_path",
           "read_sidecar", "write_sidecar", "SIDECAR_SCHEMA"]

#: The postures a sidecar may name.
POSTURES = ("straight", "C", "S")

#: The words a ``series_capacitance`` entry may be, besides a capacitance.
CAPACITANCE_WORDS = ("auto", "fit", "none")


class _SeriesCapacitance:
    """``series_capacitance``: one setting or an array of them, as a tuple."""

    required = False
    default = None

    @staticmethod
    def _one(value, path):
        if isinstance(value, str) and value.strip() in CAPACITANCE_WORDS:
            return value.strip()
        if not isinstance(value, str):
            raise s.SchemaError(
                f"`{s.dotted(path)}` must be \"auto\", \"fit\", \"none\" or a "
                f"capacitance written as a string with its unit, such as \"948 pF\"; got "
                f"{value!r}.", path, UnitError if isinstance(value, (int, float)) and
                not isinstance(value, bool) else InputError)
        try:
            c = to_si(value, "capacitance", s.dotted(path), require_unit=True)
        except InputError as err:
            raise s.SchemaError(
                f"`{s.dotted(path)}` must be \"auto\", \"fit\", \"none\" or a "
                f"capacitance with its unit, such as \"948 pF\"; got {value!r}.", path,
                type(err)) from err
        if not np.isfinite(c) or c <= 0:
            raise s.SchemaError(f"`{s.dotted(path)}` must be a positive capacitance; got "
                                f"{value!r}.", path)
        return c

    def convert(self, value, path):
        if isinstance(value, list):
            if not value:
                raise s.SchemaError(f"`{s.dotted(path)}` must be a setting or an array of "
                                    "one per port; got an empty array.", path)
            return tuple(self._one(v, (*path, i)) for i, v in enumerate(value))
        return (self._one(value, path),)

SIDECAR_SCHEMA = s.Table({
    "measurement": s.Table({"description": s.Text(default=""),
                            "ports": s.List(s.Text(), required=False),
                            "capacitors": s.Boolean(default=True),
                            "series_capacitance": _SeriesCapacitance(),
                            "synthetic": s.Boolean(default=False),
                            "source": s.Text(default=""),
                            "licence": s.Text(default="")}, required=False),
    "conditions": s.Table({"tx_rx_distance": s.Quantity("length", required=False),
                           "distance": s.Quantity("length", required=False),  # deprecated
                           "posture": s.Choice(POSTURES, required=False),
                           "bend_radius": s.Quantity("length", required=False),
                           "object": s.Text(required=False),
                           "joint_units": s.Boolean(required=False)}, required=False),
})


@dataclass(frozen=True, kw_only=True)
class Conditions:
    """What a measurement was taken under; None where the sidecar does not say.

    Attributes
    ----------
    tx_rx_distance : float or None
        TX to RX, centreline to centreline [m] (as
        :attr:`wptskin.design.Design.tx_rx_distance`); the old keyword ``distance`` is
        taken one more release, with a DeprecationWarning.
    posture : {"straight", "C", "S"} or None
        The body's shape.
    bend_radius : float or None
        The bending radius of a C or S posture [m].
    object : str or None
        The object near the skin ("none" for nothing).
    joint_units : bool or None
        Whether the joint units (their motors) were under the RX coils.
    """

    tx_rx_distance: float | None = None
    posture: str | None = None
    bend_radius: float | None = None
    object: str | None = None
    joint_units: bool | None = None

    # The old name, deprecated (one name per quantity, issue 18); kept one release.
    distance = deprecated_alias("Conditions", "distance", "tx_rx_distance")


Conditions.__init__ = renamed_parameter("distance", "tx_rx_distance",
                                        "Conditions")(Conditions.__init__)


@dataclass(frozen=True, kw_only=True)
class Sidecar:
    """A sidecar's contents.

    Attributes
    ----------
    path : str or None
        The sidecar file (None: there was none).
    description, source, licence : str
        Free text.
    ports : tuple of str or None
        The coils on the ports, in order.
    capacitors : bool
        Whether the measured terminals include the tuning capacitors (the calibration's
        model adds them; false: extraction takes no capacitor out by default).
    series_capacitance : tuple or None
        What extraction takes out of each port's L and Q: ``"auto"``, ``"fit"``,
        ``"none"`` or a capacitance [F], one per port or one for all; None: not given
        (``"auto"`` if ``capacitors``, else ``"none"``).
    synthetic : bool
        Generated from a model rather than measured.
    conditions : Conditions
    """

    path: str | None = None
    description: str = ""
    ports: tuple | None = None
    capacitors: bool = True
    series_capacitance: tuple | None = None
    synthetic: bool = False
    source: str = ""
    licence: str = ""
    conditions: Conditions = field(default_factory=Conditions)


def sidecar_path(measurement) -> Path:
    """The sidecar of a measurement file: the same name with the extension ``.toml``."""
    return Path(os.fspath(measurement)).with_suffix(".toml")


def _build(values: dict, path: str, lines) -> Sidecar:
    m = values["measurement"] or {}
    c = dict(values["conditions"] or {})
    if c.get("distance") is not None:
        line = lines.line(("conditions", "distance"))
        warnings.warn(f"{path if line is None else f'{path}:{line}'}: `conditions.distance` "
                      "is deprecated; use `conditions.tx_rx_distance`", DeprecationWarning,
                      stacklevel=5)  # the caller of read_sidecar
        if c.get("tx_rx_distance") is not None:
            raise s.SchemaError("`conditions` must have one of `tx_rx_distance` and its old "
                                "name `distance`; got both.", ("conditions", "distance"))
        c["tx_rx_distance"] = c["distance"]
    if c.get("posture") in ("C", "S") and c.get("bend_radius") is None:
        raise s.SchemaError(f"`conditions.bend_radius` must be given for a "
                            f"{c['posture']} posture; got none.", ("conditions", "posture"))
    if c.get("bend_radius") is not None and c.get("posture") != "C" and c.get(
            "posture") != "S":
        raise s.SchemaError("`conditions.bend_radius` must come with posture = \"C\" or "
                            f"\"S\"; got posture {c.get('posture')!r}.",
                            ("conditions", "bend_radius"))
    if c.get("bend_radius") is not None and c["bend_radius"] <= 0:
        raise s.SchemaError("`conditions.bend_radius` must be a positive length; got "
                            f"{c['bend_radius']:g} m.", ("conditions", "bend_radius"))
    if c.get("tx_rx_distance") is not None and c["tx_rx_distance"] <= 0:
        key = "tx_rx_distance" if c.get("distance") is None else "distance"
        raise s.SchemaError(f"`conditions.{key}` must be a positive length; got "
                            f"{c['tx_rx_distance']:g} m.", ("conditions", key))
    ports = m.get("ports")
    settings = m.get("series_capacitance")
    key = ("measurement", "series_capacitance")
    if settings is not None and ports is not None and len(settings) not in (1, len(ports)):
        raise s.SchemaError(f"`measurement.series_capacitance` must give one setting, or "
                            f"one per port in `measurement.ports` ({len(ports)}); got "
                            f"{len(settings)}.", key)
    if settings is not None and not m.get("capacitors", True):
        fitted = [i for i, v in enumerate(settings) if v not in ("auto", "none")]
        if fitted:
            raise s.SchemaError(
                "`measurement.series_capacitance` must be \"auto\" or \"none\" where "
                "`measurement.capacitors` is false (the terminals exclude the tuning "
                f"capacitors); got {settings[fitted[0]]!r}.", (*key, fitted[0]))
    return Sidecar(path=path, description=m.get("description", ""),
                   ports=None if ports is None else tuple(ports),
                   capacitors=m.get("capacitors", True), series_capacitance=settings,
                   synthetic=m.get("synthetic", False),
                   source=m.get("source", ""), licence=m.get("licence", ""),
                   conditions=Conditions(tx_rx_distance=c.get("tx_rx_distance"),
                                         posture=c.get("posture"),
                                         bend_radius=c.get("bend_radius"), object=c.get("object"),
                                         joint_units=c.get("joint_units")))


def read_sidecar(source) -> Sidecar:
    """Read a sidecar TOML file.

    Parameters
    ----------
    source : str, path-like or file object
        The sidecar.

    Returns
    -------
    Sidecar

    Raises
    ------
    InputError
        A missing file, or a key that is unknown, of the wrong type or out of range (the
        message names the key; ``path`` and ``line`` locate it).
    UnitError
        A quantity without a unit or of the wrong dimension.
    FileFormatError
        Text that is not UTF-8 TOML.
    """
    raw, path = read_bytes(source, "the sidecar file")
    doc, lines = parse_toml(raw, path)
    return convert(SIDECAR_SCHEMA, doc, lines, path, lambda v: _build(v, path, lines))


def _length(value: float) -> str:
    return f"{value * 100:.6g} cm"


def write_sidecar(path, sidecar: Sidecar) -> Path:
    """Write ``sidecar`` as TOML to ``path`` (atomically); return the path.

    Raises
    ------
    InputError
        If ``path`` exists: a sidecar is never overwritten.
    """
    target = Path(os.fspath(path))
    if target.exists():
        raise InputError("the sidecar file must not exist yet (it is never overwritten); "
                         "got an existing file.", path=str(target))
    measurement = {"description": sidecar.description, "capacitors": sidecar.capacitors,
                   "synthetic": sidecar.synthetic}
    if sidecar.series_capacitance is not None:
        measurement["series_capacitance"] = [
            v if isinstance(v, str) else f"{v * 1e12:.12g} pF"
            for v in sidecar.series_capacitance]
    if sidecar.ports is not None:
        measurement["ports"] = list(sidecar.ports)
    for key in ("source", "licence"):
        if getattr(sidecar, key):
            measurement[key] = getattr(sidecar, key)
    c = sidecar.conditions
    conditions = {}
    if c.tx_rx_distance is not None:
        conditions["tx_rx_distance"] = _length(c.tx_rx_distance)
    if c.posture is not None:
        conditions["posture"] = c.posture
    if c.bend_radius is not None:
        conditions["bend_radius"] = _length(c.bend_radius)
    if c.object is not None:
        conditions["object"] = c.object
    if c.joint_units is not None:
        conditions["joint_units"] = c.joint_units
    with atomic_path(target) as tmp:
        tmp.write_text(tomli_w.dumps({"measurement": measurement, "conditions": conditions}))
    return target
