"""A small declarative schema for TOML files: tables of typed, unit-checked fields.

The walker converts a parsed TOML document into plain SI values and reports, for the
first fault it meets, the dotted key, what was expected and what was found. Locations
(file and line) are added by the caller, which knows the text
(:func:`wptskin.iotools.toml_file.convert`).

Every field type has ``convert(value, path)``, which returns the converted value or
raises :class:`SchemaError` at ``path`` (the tuple of keys down to the value), and
``required`` and ``default``; a reader may define its own field types the same way
(:mod:`wptskin.sweep.grid` does for its parameter values). Used by the design-file,
sidecar, power-table and sweep-file readers.
"""

from __future__ import annotations

import difflib
from dataclasses import KW_ONLY, dataclass, field
from numbers import Real

from wptskin.errors import InputError, UnitError
from wptskin.units import SI_UNITS, to_si

__all__ = ["Quantity", "Number", "Integer", "Boolean", "Text", "Choice", "Table",
           "ArrayOfTables", "TableMap", "List", "Pair", "Mapping", "Raw", "SchemaError",
           "dotted"]


class SchemaError(InputError):
    """A fault at a key of a document.

    ``key_path`` is the tuple of keys down to it; ``kind`` is the public error class the
    reader should raise (:class:`InputError`, or :class:`UnitError` for units).
    """

    def __init__(self, message: str, key_path: tuple, kind: type = InputError) -> None:
        super().__init__(message)
        self.key_path = key_path
        self.kind = kind


def dotted(path: tuple) -> str:
    """``("units", 0, "name")`` as ``"units[0].name"``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


@dataclass(frozen=True)
class Quantity:
    """A string with units of ``dimension``, converted to SI."""

    dimension: str
    _: KW_ONLY
    required: bool = True
    default: str | None = None

    def convert(self, value, path):
        if not isinstance(value, str):
            raise SchemaError(f"`{dotted(path)}` must be a {self.dimension} written as a "
                              f"string with its unit, such as "
                              f"\"1 {SI_UNITS[self.dimension]}\"; got {value!r}.", path,
                              UnitError)
        try:
            return to_si(value, self.dimension, dotted(path), require_unit=True)
        except InputError as err:
            raise SchemaError(err.message, path, type(err)) from err


@dataclass(frozen=True, kw_only=True)
class Number:
    """A plain TOML number (integer or float)."""

    required: bool = True
    default: float | None = None

    def convert(self, value, path):
        if isinstance(value, bool) or not isinstance(value, Real):
            raise SchemaError(f"`{dotted(path)}` must be a number; got {value!r}.", path)
        return float(value)


@dataclass(frozen=True, kw_only=True)
class Integer:
    """A TOML integer."""

    required: bool = True
    default: int | None = None

    def convert(self, value, path):
        if isinstance(value, bool) or not isinstance(value, int):
            raise SchemaError(f"`{dotted(path)}` must be a whole number; got {value!r}.", path)
        return value


@dataclass(frozen=True, kw_only=True)
class Boolean:
    """A TOML boolean."""

    required: bool = True
    default: bool | None = None

    def convert(self, value, path):
        if not isinstance(value, bool):
            raise SchemaError(f"`{dotted(path)}` must be true or false; got {value!r}.", path)
        return value


@dataclass(frozen=True, kw_only=True)
class Text:
    """A TOML string."""

    required: bool = True
    default: str | None = None

    def convert(self, value, path):
        if not isinstance(value, str):
            raise SchemaError(f"`{dotted(path)}` must be a string; got {value!r}.", path)
        return value


@dataclass(frozen=True)
class Choice:
    """One string out of ``choices``."""

    choices: tuple[str, ...]
    _: KW_ONLY
    required: bool = True
    default: str | None = None

    def convert(self, value, path):
        if value not in self.choices:
            raise SchemaError(f"`{dotted(path)}` must be one of "
                              f"{', '.join(map(repr, self.choices))}; got {value!r}.", path)
        return value


@dataclass(frozen=True)
class Table:
    """A table with a fixed set of keys; unknown keys are errors with a suggestion."""

    fields: dict = field(default_factory=dict)
    _: KW_ONLY
    required: bool = True
    default: dict | None = None

    def convert(self, value, path):
        if not isinstance(value, dict):
            raise SchemaError(f"`{dotted(path)}` must be a table; got {value!r}.", path)
        for key in value:
            if key not in self.fields:
                close = difflib.get_close_matches(key, list(self.fields), n=1, cutoff=0.6)
                close = close or [f for f in self.fields if key and key.lower() in f]
                hint = f" Did you mean `{close[0]}`?" if close else ""
                raise SchemaError(
                    f"`{dotted((*path, key))}` is not a known key; expected one of "
                    f"{', '.join(f'`{k}`' for k in self.fields)}.{hint}", (*path, key))
        missing = [k for k, f in self.fields.items()
                   if f.required and f.default is None and k not in value]
        if missing:
            where = f"`{dotted(path)}`" if path else "the file"
            plural = len(missing) > 1
            raise SchemaError(f"{where} must have the key{'s' if plural else ''} "
                              f"{', '.join(f'`{k}`' for k in missing)}; "
                              f"{'they are' if plural else 'it is'} missing.", path)
        out = {}
        for key, spec in self.fields.items():
            if key in value:
                out[key] = spec.convert(value[key], (*path, key))
            elif spec.default is not None:
                out[key] = spec.convert(spec.default, (*path, key))
            else:
                out[key] = None
        return out


@dataclass(frozen=True)
class ArrayOfTables:
    """A TOML array of tables (``[[name]]``), each checked against ``item``."""

    item: Table
    _: KW_ONLY
    required: bool = True
    default: list | None = None

    def convert(self, value, path):
        if not isinstance(value, list) or not value:
            raise SchemaError(f"`{dotted(path)}` must be one or more [[{dotted(path)}]] "
                              f"tables; got {value!r}.", path)
        return [self.item.convert(v, (*path, i)) for i, v in enumerate(value)]


@dataclass(frozen=True)
class TableMap:
    """A table of user-named sub-tables, each checked against ``item``."""

    item: Table
    _: KW_ONLY
    required: bool = False
    default: dict | None = None

    def convert(self, value, path):
        if not isinstance(value, dict):
            raise SchemaError(f"`{dotted(path)}` must be a table of named tables; got "
                              f"{value!r}.", path)
        return {k: self.item.convert(v, (*path, k)) for k, v in value.items()}


@dataclass(frozen=True)
class List:
    """A TOML array whose elements are each checked against ``item``.

    ``length``: the exact number of elements required (None: one or more).
    """

    item: object
    _: KW_ONLY
    length: int | None = None
    required: bool = True
    default: list | None = None

    def convert(self, value, path):
        wanted = "one or more" if self.length is None else f"exactly {self.length}"
        if not isinstance(value, list) or not value or (
                self.length is not None and len(value) != self.length):
            raise SchemaError(f"`{dotted(path)}` must be an array of {wanted} values; got "
                              f"{value!r}.", path)
        return [self.item.convert(v, (*path, i)) for i, v in enumerate(value)]


@dataclass(frozen=True)
class Pair:
    """A two-element TOML array whose elements are checked by ``first`` and ``second``."""

    first: object
    second: object
    _: KW_ONLY
    required: bool = True
    default: list | None = None

    def convert(self, value, path):
        if not isinstance(value, list) or len(value) != 2:
            raise SchemaError(f"`{dotted(path)}` must be a pair [a, b]; got {value!r}.", path)
        return (self.first.convert(value[0], (*path, 0)),
                self.second.convert(value[1], (*path, 1)))


@dataclass(frozen=True)
class Mapping:
    """A table of user-chosen keys, each value checked against ``item``."""

    item: object
    _: KW_ONLY
    required: bool = False
    default: dict | None = None

    def convert(self, value, path):
        if not isinstance(value, dict) or not value:
            raise SchemaError(f"`{dotted(path)}` must be a table of one or more keys; got "
                              f"{value!r}.", path)
        return {k: self.item.convert(v, (*path, k)) for k, v in value.items()}


@dataclass(frozen=True)
class Raw:
    """Any TOML value of the given Python types, kept as it is (checked later)."""

    types: tuple = (str, int, float, bool)
    _: KW_ONLY
    required: bool = True
    default: object = None

    def convert(self, value, path):
        if isinstance(value, bool) and bool not in self.types:
            raise SchemaError(f"`{dotted(path)}` must not be true or false; got {value!r}.",
                              path)
        if not isinstance(value, self.types):
            names = ", ".join(t.__name__ for t in self.types)
            raise SchemaError(f"`{dotted(path)}` must be one of the types {names}; got "
                              f"{value!r}.", path)
        return value
