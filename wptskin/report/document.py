"""A report as data: sections of figures, tables and text, and the document they make.

The document layer knows nothing of designs or studies: the caller computes them, wraps
the results in :class:`FigureItem`, :class:`TableItem`, :class:`TextItem` and
:class:`PreItem`, groups those in :class:`Section` objects and a :class:`Document`, and
hands it to :func:`~wptskin.report.output.write_report`, which writes it as one HTML page
(:func:`~wptskin.report.html.render_html`) and a PDF
(:func:`~wptskin.report.pdf.write_pdf`).

Examples
--------
>>> doc = Document("Kanada & co", subtitle="straight body",
...                sections=[Section("Notes", items=[TextItem("k < 0.1")])],
...                provenance={"version": "1.0"})
>>> [s.title for s in doc.sections], doc.sections[0].items[0].paragraphs
(['Notes'], ['k < 0.1'])
"""

from __future__ import annotations

import re
from dataclasses import KW_ONLY, dataclass, field

from matplotlib.figure import Figure

from wptskin.errors import InputError
from wptskin.report.tables import Table, format_cell, tidy_values

__all__ = ["FigureItem", "TableItem", "TextItem", "PreItem", "Section", "Document",
           "table_item"]


@dataclass(frozen=True)
class FigureItem:
    """A matplotlib figure with a title (its ``alt`` text in HTML) and a caption."""

    title: str
    _: KW_ONLY
    figure: Figure
    caption: str = ""


@dataclass(frozen=True)
class TableItem:
    """A table whose cells are already formatted as strings.

    Parameters
    ----------
    title : str
        Shown above the table.
    columns : list of str
        The header row.
    rows : list of list of str
        One list per row, as long as ``columns``.
    caption : str, optional
        Shown below the table; line breaks are kept.
    """

    title: str
    _: KW_ONLY
    columns: list[str]
    rows: list[list[str]]
    caption: str = ""

    def __post_init__(self) -> None:
        for i, row in enumerate(self.rows):
            if len(row) != len(self.columns):
                raise InputError(f"`rows[{i}]` must have one cell per column "
                                 f"({len(self.columns)}); got {len(row)} cells.")


@dataclass(frozen=True)
class TextItem:
    """A paragraph of plain text; blank lines separate paragraphs."""

    text: str
    _: KW_ONLY

    @property
    def paragraphs(self) -> list[str]:
        """The paragraphs, each with its lines joined by spaces."""
        parts = re.split(r"\n\s*\n", self.text.strip())
        return [" ".join(p.split()) for p in parts if p.strip()]


@dataclass(frozen=True)
class PreItem:
    """Preformatted text (a CLI-style table, a listing), shown in a monospace font as is."""

    text: str
    _: KW_ONLY


@dataclass(frozen=True)
class Section:
    """A titled group of items, one entry in the table of contents."""

    title: str
    _: KW_ONLY
    items: list = field(default_factory=list)


@dataclass(frozen=True)
class Document:
    """A whole report.

    Parameters
    ----------
    title : str
        The report's title (e.g. the design name).
    subtitle : str
        A line under the title.
    sections : list of Section
        The body, in order.
    provenance : dict of str to str
        Shown as a table in the footer and on the PDF's title page (wptskin version,
        design file, its sha256, date, ...).
    """

    title: str
    _: KW_ONLY
    subtitle: str
    sections: list[Section]
    provenance: dict[str, str] = field(default_factory=dict)


def table_item(table: Table, caption: str = "") -> TableItem:
    """Convert a :class:`wptskin.report.tables.Table` to a :class:`TableItem`.

    Cells are formatted exactly as :meth:`Table.to_text` formats them (through the same
    helpers), with a first column "quantity" holding the row labels. The table's notes
    (single values such as the frequency) are appended to the caption, one per line.

    Parameters
    ----------
    table : Table
        The table.
    caption : str, optional
        Text shown under the table, before the notes.

    Returns
    -------
    TableItem
    """
    rows = [[row.label, *(format_cell(v, row.unit) for v in tidy_values(row.values))]
            for row in table.rows]
    notes = [f"{n.label}: {format_cell(n.values[0], n.unit)}" for n in table.notes]
    text = "\n".join(part for part in (caption, *notes) if part)
    return TableItem(table.title, columns=["quantity", *table.columns], rows=rows, caption=text)
