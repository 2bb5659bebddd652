"""Sidecar files: the conditions a measurement was taken under, in TOML beside it.

A measurement ``run7.s2p`` may have ``run7.toml`` beside it::

    [measurement]
    description = "TX skin over unit 1, bench"
    ports = ["drive", "unit 1"]    # the coils on VNA ports 1, 2 (see wptskin.ports)
    capacitors = true              # the tuning capacitors are inside the terminals
    synthetic = false              # true: generated from the model, not measured

    [conditions]
    distance = "1 cm"              # TX to RX, centreline to centreline
    posture = "C"                  # "straight", "C" or "S"
    bend_radius = "3 cm"           # for C and S
    object = "metal pipe"          # what lies near the skin; "none" for nothing
    joint_units = true             # the joint units (motors) under the RX coils

Every key is optional; unknown keys, wrong types and units are errors that name the
file, the line and the key, as in design files.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import tomli_w

from wptskin.errors import InputError
from wptskin.iotools import _schema as s
from wptskin.iotools._atomic import atomic_path
from wptskin.iotools._toml_file import convert, parse_toml, read_bytes

__all__ = ["Conditions", "Sidecar", "POSTURES", "sidecar_path", "read_sidecar",
           "write_sidecar", "SIDECAR_SCHEMA"]

#: The postures a sidecar may name.
POSTURES = ("straight", "C", "S")

SIDECAR_SCHEMA = s.Table({
    "measurement": s.Table({"description": s.Text(default=""),
                            "ports": s.List(s.Text(), required=False),
                            "capacitors": s.Boolean(default=True),
                            "synthetic": s.Boolean(default=False),
                            "source": s.Text(default=""),
                            "licence": s.Text(default="")}, required=False),
    "conditions": s.Table({"distance": s.Quantity("length", required=False),
                           "posture": s.Choice(POSTURES, required=False),
                           "bend_radius": s.Quantity("length", required=False),
                           "object": s.Text(required=False),
                           "joint_units": s.Boolean(required=False)}, required=False),
})


@dataclass(frozen=True)
class Conditions:
    """What a measurement was taken under; None where the sidecar does not say.

    Attributes
    ----------
    distance : float or None
        TX to RX, centreline to centreline [m].
    posture : {"straight", "C", "S"} or None
        The body's shape.
    bend_radius : float or None
        The bending radius of a C or S posture [m].
    object : str or None
        The object near the skin ("none" for nothing).
    joint_units : bool or None
        Whether the joint units (their motors) were under the RX coils.
    """

    distance: float | None = None
    posture: str | None = None
    bend_radius: float | None = None
    object: str | None = None
    joint_units: bool | None = None


@dataclass(frozen=True)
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
        Whether the measured terminals include the tuning capacitors.
    synthetic : bool
        Generated from a model rather than measured.
    conditions : Conditions
    """

    path: str | None = None
    description: str = ""
    ports: tuple | None = None
    capacitors: bool = True
    synthetic: bool = False
    source: str = ""
    licence: str = ""
    conditions: Conditions = field(default_factory=Conditions)


def sidecar_path(measurement) -> Path:
    """The sidecar of a measurement file: the same name with the extension ``.toml``."""
    return Path(os.fspath(measurement)).with_suffix(".toml")


def _build(values: dict, path: str) -> Sidecar:
    m = values["measurement"] or {}
    c = values["conditions"] or {}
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
    if c.get("distance") is not None and c["distance"] <= 0:
        raise s.SchemaError(f"`conditions.distance` must be a positive length; got "
                            f"{c['distance']:g} m.", ("conditions", "distance"))
    ports = m.get("ports")
    return Sidecar(path=path, description=m.get("description", ""),
                   ports=None if ports is None else tuple(ports),
                   capacitors=m.get("capacitors", True), synthetic=m.get("synthetic", False),
                   source=m.get("source", ""), licence=m.get("licence", ""),
                   conditions=Conditions(c.get("distance"), c.get("posture"),
                                         c.get("bend_radius"), c.get("object"),
                                         c.get("joint_units")))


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
    return convert(SIDECAR_SCHEMA, doc, lines, path, lambda v: _build(v, path))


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
    if sidecar.ports is not None:
        measurement["ports"] = list(sidecar.ports)
    for key in ("source", "licence"):
        if getattr(sidecar, key):
            measurement[key] = getattr(sidecar, key)
    c = sidecar.conditions
    conditions = {}
    if c.distance is not None:
        conditions["distance"] = _length(c.distance)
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
