"""Reading TOML files with a schema: bytes, text, document, converted values, located errors.

Shared by the design-file, sidecar and sweep-file (:mod:`wptskin.sweep.grid`) readers so
that all report faults the same way: the file, the line of the key, and what was expected.
A reader calls :func:`read_bytes`, :func:`parse_toml`, then :func:`convert` with its
:mod:`~wptskin.iotools.schema`.
"""

from __future__ import annotations

import os
import re
import tomllib

from wptskin.errors import FileFormatError, InputError
from wptskin.iotools import schema as s
from wptskin.iotools._toml_lines import KeyLines

__all__ = ["read_bytes", "parse_toml", "convert"]


def read_bytes(source, what: str) -> tuple[bytes, str]:
    """The bytes of ``source`` (a path or a binary/text file object) and its name.

    Parameters
    ----------
    source : str, path-like or file object
        The file; a text stream's characters are encoded as UTF-8.
    what : str
        The file in messages ("the design file").

    Returns
    -------
    (bytes, str)
        The contents and the path (a stream's ``name``, or ``"<stream>"``).

    Raises
    ------
    InputError
        If the path does not exist or cannot be read.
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
    """Decode UTF-8 and parse TOML; return the document and its key lines.

    Parameters
    ----------
    raw : bytes
        The file's contents (:func:`read_bytes`).
    path : str
        The file, for messages.

    Returns
    -------
    (dict, KeyLines)
        The parsed document, and the line of each of its keys (for :func:`convert`).

    Raises
    ------
    FileFormatError
        If the bytes are not UTF-8 or not TOML (with the line of the fault).
    """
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

    A :class:`~wptskin.iotools.schema.SchemaError` raised by either step becomes its
    public error class with ``path`` and the line of its key.

    Parameters
    ----------
    schema : wptskin.iotools.schema.Table
        The document's schema.
    doc : dict
        The parsed document (:func:`parse_toml`).
    lines : KeyLines
        Its key lines (:func:`parse_toml`).
    path : str
        The file, for messages.
    build : callable, optional
        ``build(values)`` makes the result from the converted values (and may raise
        :class:`~wptskin.iotools.schema.SchemaError` at a key).

    Returns
    -------
    object
        The converted values, or what ``build`` returns.
    """
    try:
        values = schema.convert(doc, ())
        return values if build is None else build(values)
    except s.SchemaError as err:
        raise err.kind(err.message, path=path, line=lines.line(err.key_path)) from err
