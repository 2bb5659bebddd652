"""Result files: tidy CSV tables, one observation per row, units in the column names.

Written through a temporary file and renamed, so a failure never leaves half a table.
"""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path

from wptskin.errors import InputError
from wptskin.iotools.atomic import atomic_path

__all__ = ["write_csv", "column_name"]


def column_name(name: str, unit: str | None) -> str:
    """The CSV header of a column: ``name`` with ``_unit`` for a dimensional quantity."""
    return f"{name}_{unit}" if unit else name


#: The first characters with which a spreadsheet reads a text cell as a formula.
_FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def _cell(value) -> str:
    """A CSV cell: numbers as written, formula-like text quoted.

    Text a spreadsheet would run as a formula (``=HYPERLINK(...)`` in a sidecar's
    description) gets a leading ``'``.
    """
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    text = str(value)
    if isinstance(value, str) and text.startswith(_FORMULA_STARTS):
        return "'" + text
    return text


def write_csv(path, rows, columns: dict) -> Path:
    """Write ``rows`` (dicts) as CSV with the given columns; return the path.

    Parameters
    ----------
    path : path-like
        The output file.
    rows : sequence of dict
        One dict per row, keyed by column name; values in SI.
    columns : dict of str to (str or None)
        Column names and their SI units ("" or None for none); the header is
        :func:`column_name` of each. Empty cells are missing values (None or NaN); a
        text cell starting with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return gets
        a leading ``'``, so that a spreadsheet shows it as text instead of running it.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InputError
        If a row lacks a column.
    """
    target = Path(os.fspath(path))
    with atomic_path(target) as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow([column_name(n, u) for n, u in columns.items()])
            for i, row in enumerate(rows):
                missing = [c for c in columns if c not in row]
                if missing:
                    raise InputError(f"row {i} must have the columns {missing}; got "
                                     f"{sorted(row)}.")
                writer.writerow([_cell(row[c]) for c in columns])
    return target
