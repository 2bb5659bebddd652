"""The design parameters a sweep can vary, by public name.

Each :class:`Parameter` names one number of a :class:`~wptskin.design.Design` (or two that
move together, such as the RX's length and width), the dimension its values have (a key
of :data:`wptskin.units.SI_UNITS`) and how a changed design is made from it: with
:func:`dataclasses.replace`, so the new design is validated exactly as one read from a
file. :func:`apply_parameters` changes several at once, building each changed part once,
so that a combination is checked as a whole and not through invalid intermediate designs.

The names are those of :data:`PARAMETERS` plus ``unit.<name>.position`` for each joint
unit of the design (:func:`parameters_for`). The names before one name per quantity
(:data:`RENAMED_PARAMETERS`: ``distance``, now ``tx_rx_distance`` as
:attr:`~wptskin.design.Design.tx_rx_distance`) are taken one more release, with a
:class:`DeprecationWarning` (:func:`current_name`).

Examples
--------
>>> parameter_dimension("tx.width")
'length'
>>> parameter_dimension("unit.unit 1.position")
'length'
>>> parameter_dimension("tx.widht")
Traceback (most recent call last):
...
wptskin.errors.InputError: `tx.widht` must be a sweepable parameter... Did you mean `tx.width`?
"""

from __future__ import annotations

import dataclasses
import difflib
import warnings
from dataclasses import dataclass
from numbers import Real

import numpy as np

from wptskin.design import Design
from wptskin.errors import InputError
from wptskin.units import SI_UNITS, to_si

__all__ = ["Parameter", "PARAMETERS", "UNIT_POSITION", "parameters_for", "parameter_dimension",
           "apply_parameters", "check_parameters", "RENAMED_PARAMETERS", "current_name",
           "renamed"]

#: The pattern of the per-unit parameter names: ``unit.<name>.position``.
UNIT_POSITION = "unit.<name>.position"


@dataclass(frozen=True, kw_only=True)
class Parameter:
    """One sweepable number of a design.

    Parameters
    ----------
    name : str
        The public name (``"tx.width"``).
    dimension : str
        The dimension of its values, a key of :data:`wptskin.units.SI_UNITS`.
    part : str
        The :class:`~wptskin.design.Design` field it lives in (``"tx"``, ``"rx"``,
        ``"tx_rx_distance"``, ``"frequency"``, ``"power"``, ``"units"``).
    fields : tuple
        The fields of that part that take the value (``("length", "width")`` for
        ``rx.outer``; the unit's index for a unit position; empty for a plain field of
        the design).
    description : str
        What it is, with its SI unit in brackets.
    """

    name: str
    dimension: str
    part: str
    fields: tuple
    description: str

    @property
    def unit(self) -> str:
        """The SI unit of the values (``"1"`` for dimensionless ones)."""
        unit = SI_UNITS[self.dimension]
        return "1" if unit == "dimensionless" else unit

    def apply(self, design: Design, value) -> Design:
        """The design with this parameter set to ``value`` [SI, or a string with units].

        Raises
        ------
        InputError
            If the value is not a finite number of the right dimension, or the changed
            design is invalid (the message names this parameter and the value).
        """
        return apply_parameters(design, {self.name: value})


def _winding(side: str, name: str, dimension: str, fields: tuple, what: str) -> Parameter:
    return Parameter(name=f"{side}.{name}", dimension=dimension, part=side, fields=fields,
                     description=what)


#: The parameters every design has, by name.
PARAMETERS: dict[str, Parameter] = {p.name: p for p in (
    _winding("tx", "width", "length", ("width",),
             "TX winding width, outer turn, centreline to centreline [m]"),
    _winding("tx", "length", "length", ("length",),
             "TX winding length, outer turn, centreline to centreline [m]"),
    _winding("tx", "turns", "dimensionless", ("turns",), "TX number of turns [1]"),
    _winding("tx", "pitch", "length", ("pitch",), "TX turn-to-turn pitch [m]"),
    _winding("tx", "wire_radius", "length", ("wire_radius",), "TX conductor radius [m]"),
    _winding("rx", "outer", "length", ("length", "width"),
             "RX outer side (length and width of the square winding) [m]"),
    _winding("rx", "turns", "dimensionless", ("turns",), "RX number of turns [1]"),
    _winding("rx", "pitch", "length", ("pitch",), "RX turn-to-turn pitch [m]"),
    _winding("rx", "wire_radius", "length", ("wire_radius",), "RX conductor radius [m]"),
    Parameter(name="tx_rx_distance", dimension="length", part="tx_rx_distance", fields=(),
              description="TX to RX distance, centreline to centreline [m]"),
    Parameter(name="frequency", dimension="frequency", part="frequency", fields=(),
              description="operating frequency [Hz]"),
    Parameter(name="power.supply_voltage", dimension="voltage", part="power",
              fields=("supply_voltage",),
              description="DC supply voltage of the amplifier [V] (designs with a power chain)"),
    Parameter(name="tuning.tx_capacitance", dimension="capacitance", part="tuning",
              fields=("tx_capacitance",),
              description="TX tuning capacitance [F] (fixed instead of resonant)"),
    Parameter(name="tuning.rx_capacitance", dimension="capacitance", part="tuning",
              fields=("rx_capacitance",),
              description="RX tuning capacitance of every unit [F] (fixed instead of resonant)"),
    Parameter(name="units.count", dimension="dimensionless", part="count", fields=(),
              description="number of joint units N [1]: the last (fixed) unit kept, the N - 1 "
              "others evenly placed at k L / N as the paper starts them"),
)}


#: The parameter names before one name per quantity, deprecated (kept one release), and
#: their new names.
RENAMED_PARAMETERS = {"distance": "tx_rx_distance"}


def current_name(name, where: str = "", stacklevel: int = 2):
    """The name of a parameter: ``name``, or the new name of a deprecated one (warning).

    Parameters
    ----------
    name : str
        A parameter name.
    where : str, optional
        Where it was written, for the warning (a file and line, ``"a.toml:12: "``).
    stacklevel : int, optional
        As for :func:`warnings.warn`, counted from the caller of this function.

    Returns
    -------
    str
        ``name``, or its replacement in :data:`RENAMED_PARAMETERS`.

    Warns
    -----
    DeprecationWarning
        For a name of :data:`RENAMED_PARAMETERS`.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     current_name("distance")
    'tx_rx_distance'
    """
    new = RENAMED_PARAMETERS.get(name) if isinstance(name, str) else None
    if new is None:
        return name
    warnings.warn(f"{where}the parameter `{name}` is deprecated; use `{new}`",
                  DeprecationWarning, stacklevel=stacklevel + 1)
    return new


def renamed(names, stacklevel: int = 2):
    """``names`` (a list, or a dict's keys, in order) with deprecated names replaced.

    Each replaced name warns (:func:`current_name`), ``stacklevel`` counted from the
    caller of this function.
    """
    if isinstance(names, dict):
        out = {}
        for name, value in names.items():
            out[current_name(name, stacklevel=stacklevel + 1)] = value
        return out
    out = []
    for name in names:
        out.append(current_name(name, stacklevel=stacklevel + 1))
    return out


def _unit_name(name: str) -> str | None:
    """The joint-unit name inside ``unit.<name>.position``, or None."""
    if name.startswith("unit.") and name.endswith(".position") and len(name) > 14:
        return name[len("unit."):-len(".position")]
    return None


def parameters_for(design: Design) -> dict[str, Parameter]:
    """Every parameter of ``design``: :data:`PARAMETERS` and one position per joint unit.

    Parameters
    ----------
    design : Design
        The design.

    Returns
    -------
    dict of str to Parameter
        ``power.supply_voltage`` is listed for every design; applying it to one without
        a power chain raises :class:`~wptskin.errors.InputError`.
    """
    out = dict(PARAMETERS)
    for i, unit in enumerate(design.units):
        name = f"unit.{unit.name}.position"
        out[name] = Parameter(name=name, dimension="length", part="units", fields=(i,),
                              description="arc length from the head to the RX of "
                              f"{unit.name!r} [m]")
    return out


def _unknown(name, allowed) -> InputError:
    close = difflib.get_close_matches(str(name), list(allowed), n=1, cutoff=0.6)
    hint = f" Did you mean `{close[0]}`?" if close else ""
    return InputError(f"`{name}` must be a sweepable parameter, one of "
                      f"{', '.join(f'`{a}`' for a in allowed)}; it is not.{hint}")


def parameter_dimension(name: str) -> str:
    """The dimension of a parameter's values, from its name alone.

    Parameters
    ----------
    name : str
        A name of :data:`PARAMETERS` or ``unit.<name>.position``.

    Returns
    -------
    str
        A key of :data:`wptskin.units.SI_UNITS`.

    Raises
    ------
    InputError
        For any other name, with the closest known one.
    """
    name = current_name(name, stacklevel=2)
    if name in PARAMETERS:
        return PARAMETERS[name].dimension
    if isinstance(name, str) and _unit_name(name) is not None:
        return "length"
    raise _unknown(name, [*PARAMETERS, UNIT_POSITION])


def check_parameters(design: Design, names) -> None:
    """Check that ``names`` can be applied to ``design``, without applying any value.

    Parameters
    ----------
    design : Design
        The design.
    names : iterable of str
        Parameter names.

    Raises
    ------
    InputError
        For an unknown name (a unit the design does not have, ...), or
        ``power.supply_voltage`` on a design without a power chain.
    """
    allowed = parameters_for(design)
    names = renamed(names, stacklevel=2)
    for name in names:
        if name not in allowed:
            raise _unknown(name, allowed)
        if allowed[name].part == "power" and design.power is None:
            raise InputError(f"`{name}` must be swept on a design with a power chain "
                             f"([power] table); design {design.name!r} has none.")
        if allowed[name].part == "tuning" and design.tuning is None:
            raise InputError(f"`{name}` must be swept on a design with tuning capacitors "
                             f"([tuning] table); design {design.name!r} has none.")
    if "units.count" in names and any(allowed[n].part == "units" for n in names):
        raise InputError("`units.count` must not be swept with unit positions: it places "
                         "the units itself.")


def _value(parameter: Parameter, value) -> float:
    x = to_si(value, parameter.dimension, parameter.name)
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = float(x)
    if isinstance(x, bool) or not isinstance(x, Real) or not np.isfinite(x):
        raise InputError(f"`{parameter.name}` must be a finite number in {parameter.unit}; "
                         f"got {value!r}.")
    return float(x)


def _units_count(design: Design, count: float) -> dict:
    """Changes for N joint units: the last kept, N - 1 at k L / N (the paper's start)."""
    n = int(round(count))
    if n < 1 or abs(count - n) > 1e-9:
        raise InputError(f"`units.count` must be a whole number >= 1; got {count:g}.")
    fixed = design.units[-1]
    units = tuple(dataclasses.replace(fixed, name=f"unit {k}",
                                      position=design.body_length * k / n)
                  for k in range(1, n)) + (fixed,)
    changes = {"units": units}
    if design.power is not None:
        loads = design.power.loads
        changes["power"] = dataclasses.replace(design.power,
                                               loads=(loads[0],) * (n - 1) + (loads[-1],))
    return changes


def _show(values: dict, params: dict) -> str:
    return ", ".join(f"{name} = {value:g}" + ("" if params[name].unit == "1"
                                             else f" {params[name].unit}")
                     for name, value in values.items())


def apply_parameters(design: Design, values: dict) -> Design:
    """The design with several parameters changed at once.

    Parameters
    ----------
    design : Design
        The design to change (not modified: a new one is returned).
    values : dict of str to (float or str)
        Parameter name to value: SI numbers, or strings with units (``"2 cm"``).

    Returns
    -------
    Design
        Built with :func:`dataclasses.replace`, each changed winding and the design once,
        so the new design passes the same checks as one read from a file.

    Raises
    ------
    InputError
        For an unknown name (listing the allowed ones, with the closest), a value that is
        not a finite number of the parameter's dimension, or a combination that makes an
        invalid design; the message names the parameters, their values and the design's
        own complaint.

    Examples
    --------
    >>> from wptskin.iotools import read_design
    >>> d = read_design("coil_designs/kanada2025.toml")
    >>> apply_parameters(d, {"tx.width": "3 cm", "tx_rx_distance": 0.015}).tx.width
    0.03
    """
    values = renamed(values, stacklevel=2)
    params = parameters_for(design)
    check_parameters(design, values)
    si = {name: _value(params[name], value) for name, value in values.items()}
    parts: dict[str, dict] = {}
    for name, value in si.items():
        p = params[name]
        parts.setdefault(p.part, {})
        if not p.fields:
            parts[p.part] = value
        else:
            for f in p.fields:
                parts[p.part][f] = value
    try:
        changes = {}
        for part, change in parts.items():
            if part == "count":
                changes.update(_units_count(design, change))
            elif part in ("tx_rx_distance", "frequency"):
                changes[part] = change
            elif part == "units":
                changes[part] = tuple(
                    dataclasses.replace(u, position=change[i]) if i in change else u
                    for i, u in enumerate(design.units))
            else:
                changes[part] = dataclasses.replace(getattr(design, part), **change)
        return dataclasses.replace(design, **changes)
    except InputError as err:
        raise InputError(f"the parameters {_show(si, params)} must give a valid design; "
                         f"got: {err.message}") from err
