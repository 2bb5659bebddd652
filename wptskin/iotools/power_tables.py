"""The ``[power]`` and ``[parts.NAME]`` tables of design files.

``[power]`` names the chain's parts (from :data:`wptskin.circuit.parts.PARTS` or the
file's own ``[parts.NAME]`` tables) and the loads::

    [power]
    supply_voltage = "9 V"
    amplifier = "EPC9065"
    diode = "PMEG6010"
    regulator = "MIC29150-5.0"
    battery_manager = "LiPo Rider Plus"    # optional, with battery
    battery = "LiPo 100mAh"
    load_power = "1.2 W"                   # every unit; or load_powers = [...] per unit,
                                           # or load_resistance = "20 ohm"
    initial_charge = 0.5                   # of the cells, for gaits

    [parts.MY_DIODE]                       # a part of one's own
    kind = "diode"
    saturation_current = "3 uA"
    emission_coefficient = 1.4
    series_resistance = "40 mohm"
    junction_capacitance = "80 pF"

A part's keys are the fields of its record (:mod:`wptskin.circuit.parts`) with units;
a regulator's ``dropout`` and ``ground_current`` are arrays of [current, value] pairs.
"""

from __future__ import annotations

import dataclasses

from wptskin.circuit.parts import PART_KINDS, PARTS
from wptskin.design import PowerSpec
from wptskin.errors import InputError
from wptskin.iotools import schema as s

__all__ = ["POWER_SCHEMA", "PARTS_SCHEMA", "build_power"]

POWER_SCHEMA = s.Table({
    "supply_voltage": s.Quantity("voltage"),
    "amplifier": s.Text(default="EPC9065"),
    "diode": s.Text(default="PMEG6010"),
    "regulator": s.Text(default="MIC29150-5.0"),
    "battery_manager": s.Text(required=False),
    "battery": s.Text(required=False),
    "load_power": s.Quantity("power", required=False),
    "load_powers": s.List(s.Quantity("power"), required=False),
    "load_resistance": s.Quantity("resistance", required=False),
    "initial_charge": s.Number(default=1.0),
    "filter_capacitance": s.Quantity("capacitance", default="10 uF"),
    "output_capacitance": s.Quantity("capacitance", required=False),
}, required=False)

_PART_FIELDS = {
    "saturation_current": s.Quantity("current", required=False),
    "emission_coefficient": s.Number(required=False),
    "series_resistance": s.Quantity("resistance", required=False),
    "junction_capacitance": s.Quantity("capacitance", required=False),
    "junction_potential": s.Quantity("voltage", required=False),
    "grading": s.Number(required=False),
    "breakdown_voltage": s.Quantity("voltage", required=False),
    "on_resistance": s.Quantity("resistance", required=False),
    "gate_charge": s.Quantity("charge", required=False),
    "gate_voltage": s.Quantity("voltage", required=False),
    "switch": s.Text(required=False),
    "bridge": s.Choice(("half", "full"), required=False),
    "overhead_power": s.Quantity("power", required=False),
    "zvs_inductance": s.Quantity("inductance", required=False),
    "zvs_resistance": s.Quantity("resistance", required=False),
    "output_voltage": s.Quantity("voltage", required=False),
    "dropout": s.List(s.Pair(s.Quantity("current"), s.Quantity("voltage")), required=False),
    "ground_current": s.List(s.Pair(s.Quantity("current"), s.Quantity("current")),
                             required=False),
    "max_input_voltage": s.Quantity("voltage", required=False),
    "current_limit": s.Quantity("current", required=False),
    "path_efficiency": s.Number(required=False),
    "charge_efficiency": s.Number(required=False),
    "boost_efficiency": s.Number(required=False),
    "charge_current": s.Quantity("current", required=False),
    "quiescent_current": s.Quantity("current", required=False),
    "capacity": s.Quantity("charge", required=False),
    "voltage": s.Quantity("voltage", required=False),
    "source": s.Text(required=False),
}

PARTS_SCHEMA = s.TableMap(s.Table({"kind": s.Choice(tuple(PART_KINDS)), **_PART_FIELDS}))


def _part(name: str, table: dict, known: dict):
    """The record of a ``[parts.NAME]`` table; raises SchemaError at the faulty key."""
    kind = PART_KINDS[table["kind"]]
    fields = {f.name for f in dataclasses.fields(kind)} - {"name"}
    given = {k: v for k, v in table.items() if v is not None and k != "kind"}
    for key in given:
        if key not in fields:
            raise s.SchemaError(f"`parts.{name}.{key}` is not a field of a "
                                f"{table['kind']}; expected among "
                                f"{', '.join(f'`{f}`' for f in sorted(fields))}.",
                                ("parts", name, key))
    if "switch" in given:
        given["switch"] = _lookup(given["switch"], known, ("parts", name, "switch"))
    try:
        return kind(name=name, **given)
    except TypeError as err:
        missing = sorted(f.name for f in dataclasses.fields(kind) if f.name not in given
                         and f.name != "name" and f.default is dataclasses.MISSING)
        raise s.SchemaError(f"`parts.{name}` must have the keys "
                            f"{', '.join(f'`{m}`' for m in missing)} for a {table['kind']}; "
                            "they are missing.", ("parts", name)) from err
    except InputError as err:
        raise s.SchemaError(f"in `parts.{name}`: {err.message}", ("parts", name),
                            type(err)) from err


def _lookup(name: str, known: dict, key_path: tuple):
    if name not in known:
        raise s.SchemaError(f"`{s.dotted(key_path)}` must name a part among "
                            f"{', '.join(map(repr, sorted(known)))}; got {name!r}.", key_path)
    return known[name]


def build_power(power: dict | None, parts: dict | None, n_units: int) -> PowerSpec | None:
    """The PowerSpec of converted ``[power]`` and ``[parts]`` tables (None without power)."""
    known = dict(PARTS)
    for name, table in (parts or {}).items():  # in file order: later parts may use earlier
        known[name] = _part(name, table, known)
    if power is None:
        return None
    loads = [k for k in ("load_power", "load_powers", "load_resistance") if power[k] is not None]
    if len(loads) != 1:
        raise s.SchemaError("`power` must have exactly one of `load_power`, `load_powers` "
                            f"and `load_resistance`; got {len(loads)}.", ("power",))
    if power["load_powers"] is not None:
        if len(power["load_powers"]) != n_units:
            raise s.SchemaError(f"`power.load_powers` must give one power per joint unit "
                                f"({n_units}); got {len(power['load_powers'])}.",
                                ("power", "load_powers"))
        spec_loads = [("power", p) for p in power["load_powers"]]
    elif power["load_power"] is not None:
        spec_loads = [("power", power["load_power"])] * n_units
    else:
        spec_loads = [("resistance", power["load_resistance"])] * n_units

    def part(key, kind):
        value = power[key]
        if value is None:
            return None
        record = _lookup(value, known, ("power", key))
        if not isinstance(record, PART_KINDS[kind]):
            raise s.SchemaError(f"`power.{key}` must name a {kind}; got {value!r}, a "
                                f"{type(record).__name__}.", ("power", key))
        return record

    try:
        return PowerSpec(supply_voltage=power["supply_voltage"],
                         amplifier=part("amplifier", "amplifier"),
                         diode=part("diode", "diode"), regulator=part("regulator", "regulator"),
                         loads=spec_loads, manager=part("battery_manager", "battery_manager"),
                         battery=part("battery", "battery"),
                         initial_charge=power["initial_charge"],
                         filter_capacitance=power["filter_capacitance"],
                         output_capacitance=power["output_capacitance"])
    except InputError as err:
        if isinstance(err, s.SchemaError):
            raise
        raise s.SchemaError(f"in `power`: {err.message}", ("power",), type(err)) from err
