"""Reading TOML files with a schema: bytes, text, document, converted values, located errors.

Shared by the design-file and sidecar readers so that both report faults the same way:
the file, the line of the key, and what was expected.
"""

from __future__ import annotations

import os
import re
import tomllib

from wptskin.errors import FileFormatError, InputError
from wptskin.iotools import _schema as s
from wptskin.iotools._toml_lines import KeyLines

__all__ = ["read_bytes", "parse_toml", "convert"]


def read_bytes(source, what: str) -> tuple[bytes, str]:
    """The bytes of ``source`` (a path or a binary/text file object) and its name.

    ``what`` names the file in messages ("the design file").
    """
    if hasattr(source, "read"):
        data, path = source.read(), getattr(source, "name", "<stream>")
    else:
        path = os.fspath(source)
        try:
            with open(path, "rb") as handle:
                data = handle.read()
        except FileNotFoundError as err:
            raise InputError(f"{what} must exist; got a path to nothing.", path=path) from err
        except OSError as err:
            raise InputError(f"{what} must be readable; got {err.strerror}.",
                             path=path) from err
    if isinstance(data, str):
        data = data.encode("utf-8")
    return data, str(path)


def parse_toml(raw: bytes, path: str) -> tuple[dict, KeyLines]:
    """Decode UTF-8 and parse TOML; return the document and its key lines."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        line = raw[: err.start].count(b"\n") + 1
        raise FileFormatError("the file must be UTF-8 text (TOML requires it); got byte "
                              f"0x{raw[err.start]:02x} that is not.", path=path,
                              line=line) from err
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        match = re.search(r"\(at line (\d+), column (\d+)\)", str(err))
        line = int(match.group(1)) if match else None
        raise FileFormatError(f"the file must be valid TOML; got a syntax error: {err}.",
                              path=path, line=line) from err
    return doc, KeyLines(text)


def convert(schema: s.Table, doc: dict, lines: KeyLines, path: str, build=None):
    """Convert ``doc`` with ``schema`` (then ``build(values)``), locating any fault.

    A :class:`~wptskin.iotools._schema.SchemaError` raised by either step becomes its
    public error class with ``path`` and the line of its key.
    """
    try:
        values = schema.convert(doc, ())
        return values if build is None else build(values)
    except s.SchemaError as err:
        raise err.kind(err.message, path=path, line=lines.line(err.key_path)) from err
