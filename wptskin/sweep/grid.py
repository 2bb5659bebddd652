"""The cases of a sweep: a grid of parameter values, and sweep files that describe one.

A :class:`Grid` is either *cartesian* (every combination of the values of each
parameter; one dimension per parameter, in the order given) or *zipped* (the i-th values
of all parameters together make case i; one dimension named ``"case"``). Values are SI
floats; :func:`cartesian` and :func:`zipped` also take strings with units (``"2 cm"``)
and ``{"start": ..., "stop": ..., "num": ...}`` for evenly spaced values.

A sweep file is TOML with a ``[sweep]`` table::

    [sweep]
    design = "kanada2025.toml"        # relative to the sweep file
    kind = "cartesian"                 # or "zipped"; default cartesian
    outputs = ["joint_loop", "coupling"]   # optional, default all

    [sweep.parameters]
    "tx.width" = ["2 cm", "3 cm", "4 cm"]
    tx_rx_distance = { start = "0.5 cm", stop = "2 cm", num = 4 }

In a file, dimensional values must carry their unit, as in design files. The output
names before one name per measure (:data:`wptskin.sweep.evaluate.RENAMED_OUTPUTS`) are
read one more release with a :class:`DeprecationWarning` naming the file and the new
name; so are the parameter names before it
(:data:`wptskin.sweep.parameters.RENAMED_PARAMETERS`).

Examples
--------
>>> g = cartesian({"tx.width": ["2 cm", "4 cm"], "tx_rx_distance": [0.01, 0.02, 0.03]})
>>> g.shape, len(g), g.dims
((2, 3), 6, ('tx.width', 'tx_rx_distance'))
>>> g.cases()[1]
{'tx.width': 0.02, 'tx_rx_distance': 0.02}
>>> zipped({"tx.width": [0.02, 0.04], "tx_rx_distance": [0.01, 0.02]}).dims
('case',)
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import warnings
from dataclasses import dataclass
from numbers import Real
from pathlib import Path

import numpy as np

from wptskin.errors import InputError
from wptskin.iotools import schema as s
from wptskin.iotools.toml_file import convert, parse_toml, read_bytes
from wptskin.sweep.evaluate import OUTPUTS, RENAMED_OUTPUTS, renamed_output
from wptskin.sweep.parameters import (
    RENAMED_PARAMETERS,
    current_name,
    parameter_dimension,
    renamed,
)
from wptskin.units import to_si

__all__ = ["Grid", "cartesian", "zipped", "read_sweep", "KINDS"]

#: The kinds of grid.
KINDS = ("cartesian", "zipped")


@dataclass(frozen=True, eq=False, kw_only=True)
class Grid:
    """The parameter values of a sweep.

    Build it with :func:`cartesian` or :func:`zipped`, which convert and check the values.

    Parameters
    ----------
    names : tuple of str
        The swept parameters, in order (:mod:`wptskin.sweep.parameters`).
    values : tuple of ndarray
        Their values, one read-only float64 array per name [SI].
    kind : {"cartesian", "zipped"}
        Every combination, or the i-th values together.
    """

    names: tuple
    values: tuple
    kind: str = "cartesian"

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InputError(f"`kind` must be one of {', '.join(map(repr, KINDS))}; got "
                             f"{self.kind!r}.")
        names = tuple(renamed(self.names, stacklevel=3))  # the caller of Grid(...)
        if not names:
            raise InputError("`parameters` must name at least one parameter; got none.")
        if len(set(names)) != len(names):
            raise InputError(f"`parameters` must name each parameter once; got {list(names)}.")
        if len(self.values) != len(names):
            raise InputError(f"`values` must give one array per name ({len(names)}); got "
                             f"{len(self.values)}.")
        arrays = tuple(_axis(n, v, self.kind == "cartesian")
                       for n, v in zip(names, self.values, strict=True))
        if self.kind == "zipped" and len({len(a) for a in arrays}) > 1:
            lengths = ", ".join(f"{n}: {len(a)}" for n, a in zip(names, arrays, strict=True))
            raise InputError(f"`parameters` of a zipped grid must all have the same number "
                             f"of values; got {lengths}.")
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "values", arrays)

    @property
    def dims(self) -> tuple:
        """The dimensions of the results: the names (cartesian) or ``("case",)``."""
        return self.names if self.kind == "cartesian" else ("case",)

    @property
    def shape(self) -> tuple:
        """The number of values along each of :attr:`dims`."""
        if self.kind == "cartesian":
            return tuple(len(v) for v in self.values)
        return (len(self.values[0]),)

    def __len__(self) -> int:
        return int(np.prod(self.shape))

    def __eq__(self, other) -> bool:
        return isinstance(other, Grid) and self.digest() == other.digest()

    def __hash__(self) -> int:
        return hash(self.digest())

    def __repr__(self) -> str:
        return (f"Grid({self.kind}, " + ", ".join(
            f"{n}: {len(v)}" for n, v in zip(self.names, self.values, strict=True)) + ")")

    def cases(self) -> list[dict]:
        """Every case as ``{name: value}`` [SI], in C order (the last name varies fastest).

        Returns
        -------
        list of dict of str to float
            Case i of the list is the flat index i of an array of shape :attr:`shape`.
        """
        if self.kind == "zipped":
            return [dict(zip(self.names, (float(v[i]) for v in self.values), strict=True))
                    for i in range(len(self))]
        return [dict(zip(self.names, map(float, combo), strict=True))
                for combo in itertools.product(*self.values)]

    def digest(self) -> str:
        """A SHA-256 of the kind, names and exact values (hex), stable across runs.

        Returns
        -------
        str
            64 hex digits; two grids have the same digest if and only if they have the
            same kind, names in the same order, and bit-identical values.
        """
        text = json.dumps({"kind": self.kind, "names": list(self.names),
                           "values": [[float(x).hex() for x in v] for v in self.values]},
                          separators=(",", ":"))
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _axis(name: str, values, unique: bool, require_unit: bool = False) -> np.ndarray:
    """The values of one parameter as a read-only float64 array [SI], checked."""
    dimension = parameter_dimension(name)
    if isinstance(values, dict):
        values = _linspace(name, values, dimension, require_unit)
        require_unit = False  # converted to SI already
    elif isinstance(values, (str, bytes, Real)) or np.ndim(values) != 1:
        raise InputError(f"`{name}` must be a list of values or {{start, stop, num}}; got "
                         f"{values!r}.")
    out = []
    for i, v in enumerate(values):
        if isinstance(v, np.ndarray) and v.ndim == 0:
            v = v.item()
        x = to_si(v, dimension, f"{name}[{i}]", require_unit=require_unit)
        if isinstance(x, bool) or not isinstance(x, Real) or not np.isfinite(x):
            raise InputError(f"`{name}[{i}]` must be a finite number; got {v!r}.")
        out.append(float(x))
    if not out:
        raise InputError(f"`{name}` must have at least one value; got none.")
    arr = np.array(out, dtype=np.float64)
    if unique and len(np.unique(arr)) != len(arr):
        seen, dup = set(), None
        for x in out:
            if x in seen:
                dup = x
                break
            seen.add(x)
        raise InputError(f"`{name}` must not repeat a value along a cartesian axis; got "
                         f"{dup!r} twice in {out}.")
    arr.setflags(write=False)
    return arr


def _linspace(name: str, spec: dict, dimension: str, require_unit: bool) -> np.ndarray:
    """Evenly spaced values from ``{"start", "stop", "num"}`` [SI]."""
    if set(spec) != {"start", "stop", "num"}:
        raise InputError(f"`{name}` must be {{start, stop, num}} when it is a table; got "
                         f"the keys {sorted(spec)}.")
    ends = [to_si(spec[k], dimension, f"{name}.{k}", require_unit=require_unit)
            for k in ("start", "stop")]
    for k, x in zip(("start", "stop"), ends, strict=True):
        if isinstance(x, bool) or not isinstance(x, Real) or not np.isfinite(x):
            raise InputError(f"`{name}.{k}` must be a finite number; got {spec[k]!r}.")
    num = spec["num"]
    if isinstance(num, bool) or not isinstance(num, (int, np.integer)) or num < 1:
        raise InputError(f"`{name}.num` must be a whole number of at least 1; got {num!r}.")
    return np.linspace(ends[0], ends[1], int(num))


def _check_mapping(parameters) -> dict:
    """The mapping, its deprecated names replaced (warning the caller of the caller)."""
    if not isinstance(parameters, dict) or not parameters:
        raise InputError(f"`parameters` must be a non-empty mapping of parameter name to "
                         f"values; got {parameters!r}.")
    return renamed(parameters, stacklevel=3)  # the caller of cartesian or zipped


def cartesian(parameters: dict) -> Grid:
    """Every combination of the values of each parameter.

    Parameters
    ----------
    parameters : dict of str to values
        Parameter name (:mod:`wptskin.sweep.parameters`) to its values: a list of SI
        numbers or strings with units, or ``{"start", "stop", "num"}`` (evenly spaced,
        ends included). The results have one dimension per name, in this order.

    Returns
    -------
    Grid

    Raises
    ------
    InputError
        For an unknown name, no values, a value that is not finite or has the wrong
        dimension, or a value repeated along one axis.
    """
    parameters = _check_mapping(parameters)
    return Grid(names=tuple(parameters), values=tuple(parameters.values()), kind="cartesian")


def zipped(parameters: dict) -> Grid:
    """Cases made of the i-th value of every parameter (all of the same length).

    Parameters
    ----------
    parameters : dict of str to values
        As for :func:`cartesian`; every parameter must have the same number of values.
        The results have one dimension, ``"case"``, with the parameters as coordinates.

    Returns
    -------
    Grid

    Raises
    ------
    InputError
        As :func:`cartesian`, or if the numbers of values differ.
    """
    parameters = _check_mapping(parameters)
    return Grid(names=tuple(parameters), values=tuple(parameters.values()), kind="zipped")


@dataclass(frozen=True, kw_only=True)
class _Values:
    """The schema of one ``[sweep.parameters]`` entry: quantities or a linspace."""

    required: bool = True
    default: object = None

    def convert(self, value, path):
        name = path[-1]
        try:
            return _axis(name, value, unique=False, require_unit=True)
        except InputError as err:
            raise s.SchemaError(f"in `{s.dotted(path)}`: {err.message}"
                                if not err.message.startswith(f"`{name}") else
                                f"`{s.dotted(path[:-1])}.{err.message[1:]}", path,
                                type(err)) from err


@dataclass(frozen=True, kw_only=True)
class _ParameterTable:
    """The ``[sweep.parameters]`` table: parameter names (checked) to values."""

    required: bool = True
    default: object = None

    def convert(self, value, path):
        if not isinstance(value, dict) or not value:
            raise s.SchemaError(f"`{s.dotted(path)}` must be a table of one or more "
                                f"parameters; got {value!r}.", path)
        out = {}
        for key, values in value.items():
            try:
                parameter_dimension(key)
            except InputError as err:
                raise s.SchemaError(f"`{s.dotted((*path, key))}`{err.message[len(key) + 2:]}",
                                    (*path, key)) from err
            out[key] = _Values().convert(values, (*path, key))
        return out


#: The schema of a sweep file.
SWEEP_SCHEMA = s.Table({
    "schema_version": s.Integer(required=False),
    "sweep": s.Table({
        "design": s.Text(),
        "kind": s.Choice(KINDS, default="cartesian"),
        "outputs": s.List(s.Choice(OUTPUTS + tuple(RENAMED_OUTPUTS)), required=False),
        "parameters": _ParameterTable(),
    }),
})


def read_sweep(source) -> tuple[Path, Grid, tuple | None]:
    """Read a sweep file.

    Parameters
    ----------
    source : str, path-like or binary file object
        The TOML sweep file (see the module's documentation).

    Returns
    -------
    design : pathlib.Path
        The design file; a relative ``design`` is taken relative to the sweep file.
    grid : Grid
        The cases.
    outputs : tuple of str or None
        The outputs asked for (:data:`wptskin.sweep.evaluate.OUTPUTS`); None: all. A
        deprecated name is given as its new one (``joint_efficiency`` as ``joint_loop``
        if the design has a drive loop, else ``joint_direct``: the design is read).

    Raises
    ------
    InputError
        For a missing or unknown key, an unknown parameter or output, a value without
        its unit or of the wrong dimension, a repeated value along a cartesian axis, or
        zipped parameters of different lengths; ``path`` and ``line`` locate the key.
    FileFormatError
        If the file is not UTF-8 TOML.

    Warns
    -----
    DeprecationWarning
        For an output of :data:`~wptskin.sweep.evaluate.RENAMED_OUTPUTS`.
    """
    data, path = read_bytes(source, "the sweep file")
    doc, lines = parse_toml(data, path)
    table = doc.get("sweep", {}).get("parameters") if isinstance(doc.get("sweep"), dict) else None
    if isinstance(table, dict) and any(name in RENAMED_PARAMETERS for name in table):
        doc["sweep"]["parameters"] = _renamed_parameters(table, path, lines)

    def build(v: dict):
        if v["schema_version"] not in (None, 1):
            raise s.SchemaError(f"`schema_version` must be 1 (the version this wptskin "
                                f"reads); got {v['schema_version']}.", ("schema_version",))
        sweep = v["sweep"]
        params = sweep["parameters"]
        if sweep["kind"] == "cartesian":
            for name, arr in params.items():
                if len(np.unique(arr)) != len(arr):
                    raise s.SchemaError(f"`sweep.parameters.{name}` must not repeat a value "
                                        f"along a cartesian axis; got {arr.tolist()}.",
                                        ("sweep", "parameters", name))
        elif len({len(a) for a in params.values()}) > 1:
            lengths = ", ".join(f"{n}: {len(a)}" for n, a in params.items())
            raise s.SchemaError(f"`sweep.parameters` of a zipped sweep (`sweep.kind`) must "
                                f"all have the same number of values; got {lengths}.",
                                ("sweep", "parameters"))
        grid = Grid(names=tuple(params), values=tuple(params.values()), kind=sweep["kind"])
        outputs = sweep["outputs"]
        if outputs is not None and len(set(outputs)) != len(outputs):
            raise s.SchemaError(f"`sweep.outputs` must name each output once; got {outputs}.",
                                ("sweep", "outputs"))
        return grid, None if outputs is None else tuple(outputs)

    grid, outputs = convert(SWEEP_SCHEMA, doc, lines, path, build)
    design = doc["sweep"]["design"]
    if not os.path.isabs(design) and path not in ("<string>", "<stream>"):
        design = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), design))
    if outputs is not None and any(name in RENAMED_OUTPUTS for name in outputs):
        outputs = _renamed_outputs(outputs, Path(design), path,
                                   lines.line(("sweep", "outputs")))
    return Path(design), grid, outputs


def _renamed_parameters(table: dict, path: str, lines) -> dict:
    """The ``[sweep.parameters]`` table, its deprecated names replaced (each warned of)."""
    out = {}
    for name, values in table.items():
        line = lines.line(("sweep", "parameters", name))
        where = f"{path}:{line}: `sweep.parameters`: " if line else f"{path}: "
        new = current_name(name, where, stacklevel=3)  # the caller of read_sweep
        if new in out or (new != name and new in table):
            raise InputError(f"`sweep.parameters` must name each parameter once; got "
                             f"`{name}` and its new name `{new}`.", path=path, line=line)
        out[new] = values
    return out


def _renamed_outputs(outputs: tuple, design: Path, path: str, line: int | None) -> tuple:
    """The outputs with the deprecated names replaced by the new ones, each warned of."""
    from wptskin.iotools import read_design

    swept = read_design(design) if "joint_efficiency" in outputs else None
    new = tuple(renamed_output(name, swept) for name in outputs)
    where = path if line is None else f"{path}:{line}"
    for old, name in zip(outputs, new, strict=True):
        if old != name:
            warnings.warn(f"{where}: `sweep.outputs` names {old!r}, which is deprecated; "
                          f"use {name!r}", DeprecationWarning, stacklevel=3)
    if len(set(new)) != len(new):
        raise InputError(f"`sweep.outputs` must name each output once; got {list(new)} "
                         f"(old names renamed).", path=path, line=line)
    return new
