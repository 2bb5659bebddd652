"""A report as data (sections of figures, tables and text) written as HTML and PDF.

The document layer knows nothing of designs or studies: the caller computes them, wraps
the results in :class:`FigureItem`, :class:`TableItem`, :class:`TextItem` and
:class:`PreItem`, groups those in :class:`Section` objects and a :class:`Document`, and
hands it to :func:`write_report`. That writes

- ``index.html``: one self-contained page (CSS inline, figures inline as base64 PNG, no
  JavaScript, nothing fetched from the network), rendered with jinja2 with autoescaping on,
  so every string from the caller is shown as text, never interpreted as markup;
- ``report.pdf``: a title page, then each section's text and tables as monospace text
  pages and its figures one per page, made with matplotlib's ``PdfPages``.

Each file goes through a temporary file in the output folder and is moved into place only
when both are complete, so an interrupted or failed run leaves an earlier report as it was.

Examples
--------
>>> doc = Document("Kanada & co", "straight body",
...                [Section("Notes", [TextItem("k < 0.1")])], {"version": "1.0"})
>>> html = render_html(doc)
>>> "Kanada &amp; co" in html and "k &lt; 0.1" in html
True
"""

from __future__ import annotations

import base64
import io
import os
import re
import textwrap
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import jinja2
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure

from wptskin.errors import InputError
from wptskin.iotools._atomic import atomic_paths
from wptskin.report.tables import Table, _show, _tidy

__all__ = ["FigureItem", "TableItem", "TextItem", "PreItem", "Section", "Document",
           "table_item", "render_html", "write_pdf", "write_report", "safe_output_path"]

HTML_DPI = 110
"""Resolution of the PNG figures embedded in the HTML page."""

_PAGE = (8.27, 11.69)  # A4 portrait, inches
_MARGIN = 0.75  # inches, all sides
_MONO_SIZE = 8.0  # points
_MONO_WIDTH = 100  # characters per line at _MONO_SIZE on an A4 page with the margins
_LINE_PITCH = 1.3  # line height / font size


@dataclass(frozen=True)
class FigureItem:
    """A matplotlib figure with a title (its ``alt`` text in HTML) and a caption."""

    title: str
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

    @property
    def paragraphs(self) -> list[str]:
        """The paragraphs, each with its lines joined by spaces."""
        parts = re.split(r"\n\s*\n", self.text.strip())
        return [" ".join(p.split()) for p in parts if p.strip()]


@dataclass(frozen=True)
class PreItem:
    """Preformatted text (a CLI-style table, a listing), shown in a monospace font as is."""

    text: str


@dataclass(frozen=True)
class Section:
    """A titled group of items, one entry in the table of contents."""

    title: str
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
    rows = [[row.label, *(_show(v, row.unit) for v in _tidy(row.values))]
            for row in table.rows]
    notes = [f"{n.label}: {_show(n.values[0], n.unit)}" for n in table.notes]
    text = "\n".join(part for part in (caption, *notes) if part)
    return TableItem(table.title, ["quantity", *table.columns], rows, text)


def _slug(text: str) -> str:
    """An HTML id from a title: lower case ASCII letters and digits joined by hyphens.

    >>> _slug("Link at 6.78 MHz: <efficiency>")
    'link-at-6-78-mhz-efficiency'
    """
    slug = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")
    return slug or "section"


def _unique_ids(titles: Sequence[str]) -> list[str]:
    """One slug per title, with ``-2``, ``-3``, ... appended to repeats.

    >>> _unique_ids(["Link", "Link", "Link 2", "?"])
    ['link', 'link-3', 'link-2', 'section']
    """
    slugs = [_slug(t) for t in titles]
    taken = set(slugs)
    seen: set[str] = set()
    ids = []
    for slug in slugs:
        if slug in seen:
            n = 2
            while f"{slug}-{n}" in taken:
                n += 1
            slug = f"{slug}-{n}"
            taken.add(slug)
        seen.add(slug)
        ids.append(slug)
    return ids


def _png(figure: Figure, dpi: int = HTML_DPI) -> bytes:
    buf = io.BytesIO()
    figure.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


@lru_cache(maxsize=1)
def _environment() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.PackageLoader("wptskin.report", "templates"),
                              autoescape=True, undefined=jinja2.StrictUndefined,
                              trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)


def _html_item(item) -> dict:
    if isinstance(item, FigureItem):
        # Base64 has only letters, digits, '+', '/' and '=': autoescaping leaves it as is.
        uri = "data:image/png;base64," + base64.b64encode(_png(item.figure)).decode("ascii")
        return {"kind": "figure", "title": item.title, "caption": item.caption, "src": uri}
    if isinstance(item, TableItem):
        return {"kind": "table", "title": item.title, "caption": item.caption,
                "columns": list(item.columns), "rows": [list(r) for r in item.rows]}
    if isinstance(item, TextItem):
        return {"kind": "text", "paragraphs": item.paragraphs}
    if isinstance(item, PreItem):
        return {"kind": "pre", "text": item.text}
    raise InputError("`items` must hold FigureItem, TableItem, TextItem or PreItem objects; "
                     f"got {type(item).__name__}.")


def render_html(document: Document) -> str:
    """The document as one self-contained HTML page.

    Parameters
    ----------
    document : Document
        The report.

    Returns
    -------
    str
        HTML5 with inline CSS and figures as ``data:image/png;base64`` URIs; no
        JavaScript and no external resource (a Content-Security-Policy forbids them).
        Every string of the document is escaped.
    """
    ids = _unique_ids([s.title for s in document.sections])
    sections = [{"id": sid, "title": s.title, "items": [_html_item(i) for i in s.items]}
                for sid, s in zip(ids, document.sections, strict=True)]
    template = _environment().get_template("report.html.j2")
    return template.render(title=document.title, subtitle=document.subtitle,
                           sections=sections,
                           provenance=[(str(k), str(v)) for k, v in
                                       document.provenance.items()])


# --- PDF -------------------------------------------------------------------------------

def _wrap(line: str, width: int = _MONO_WIDTH) -> list[str]:
    """A line cut into pieces of at most ``width`` characters, continuations indented.

    >>> _wrap("a" * 5, 3)
    ['aaa', '  a', '  a']
    """
    line = line.rstrip().expandtabs()
    if len(line) <= width:
        return [line]
    return textwrap.wrap(line, width=width, subsequent_indent="  ", break_on_hyphens=False,
                         replace_whitespace=False) or [""]


def _table_lines(item: TableItem, width: int = _MONO_WIDTH) -> list[str]:
    """A table as aligned text; columns that do not fit go to further blocks.

    Every block repeats the first column (the row labels).
    """
    cells = [list(item.columns), *(list(r) for r in item.rows)]
    if not item.columns:
        return []
    widths = [max(len(r[i]) for r in cells) for i in range(len(item.columns))]
    blocks: list[list[int]] = []
    block = [0]
    used = widths[0]
    for i in range(1, len(widths)):
        if len(block) > 1 and used + 2 + widths[i] > width:
            blocks.append(block)
            block, used = [0], widths[0]
        block.append(i)
        used += 2 + widths[i]
    blocks.append(block)
    lines: list[str] = []
    for b, cols in enumerate(blocks):
        if b:
            lines.append("")
        for r, row in enumerate(cells):
            lines.append("  ".join(row[i].ljust(widths[i]) for i in cols).rstrip())
            if r == 0:
                lines.append("  ".join("-" * widths[i] for i in cols))
    return [piece for line in lines for piece in _wrap(line, width)]


# A PDF text line: (text, style), style one of "heading", "subheading", "mono", "text".
# Caller's strings are text, never mathtext: a "$" is a dollar sign.
_PLAIN = {"parse_math": False, "usetex": False}
_STYLES = {"heading": {"fontsize": 14, "weight": "bold", "family": "sans-serif", **_PLAIN},
           "subheading": {"fontsize": 10, "weight": "bold", "family": "sans-serif", **_PLAIN},
           "text": {"fontsize": 9, "weight": "normal", "family": "sans-serif", **_PLAIN},
           "mono": {"fontsize": _MONO_SIZE, "weight": "normal", "family": "monospace",
                    **_PLAIN}}


_CHARS = {"heading": 60, "subheading": 85, "text": 100}  # characters per line, sans styles


def _styled(text: str, style: str) -> list[tuple[str, str]]:
    """Text wrapped to the width of its style, each line of it kept as a line break."""
    return [(piece, style) for line in text.splitlines()
            for piece in textwrap.wrap(line, _CHARS[style], break_on_hyphens=False) or [""]]


def _item_lines(item) -> list[tuple[str, str]]:
    if isinstance(item, TableItem):
        lines = _styled(item.title, "subheading") if item.title else []
        lines += [(t, "mono") for t in _table_lines(item)]
        lines += _styled(item.caption, "text")
    elif isinstance(item, TextItem):
        lines = []
        for p in item.paragraphs:
            lines += [*_styled(p, "text"), ("", "text")]
    elif isinstance(item, PreItem):
        lines = [(t, "mono") for line in item.text.splitlines() for t in _wrap(line)]
    else:
        raise InputError("`items` must hold FigureItem, TableItem, TextItem or PreItem "
                         f"objects; got {type(item).__name__}.")
    return [*lines, ("", "text")]


def _line_height(style: str) -> float:
    """The height of a line in inches."""
    return _STYLES[style]["fontsize"] * _LINE_PITCH / 72


def _footer(fig: Figure, document: Document, page: int) -> None:
    fig.text(0.5, _MARGIN / 2 / _PAGE[1], f"{document.title} \u2014 {page}", ha="center",
             va="center", fontsize=7, color="0.4", **_PLAIN)


def _text_pages(pdf: PdfPages, lines: list[tuple[str, str]], document: Document,
                page: int) -> int:
    """Lay out lines on as many A4 pages as they need; returns the next page number."""
    while lines and lines[-1][0] == "":
        lines = lines[:-1]
    usable = _PAGE[1] - 2 * _MARGIN
    start = 0
    while start < len(lines):
        fig = Figure(figsize=_PAGE)
        y = _PAGE[1] - _MARGIN
        i = start
        while i < len(lines) and (i == start or
                                  (_PAGE[1] - _MARGIN - y) + _line_height(lines[i][1])
                                  <= usable):
            text, style = lines[i]
            y -= _line_height(style)
            if text:
                fig.text(_MARGIN / _PAGE[0], y / _PAGE[1], text, ha="left", va="baseline",
                         **_STYLES[style])
            i += 1
        _footer(fig, document, page)
        pdf.savefig(fig)
        page += 1
        start = i
    return page


def _figure_page(pdf: PdfPages, item: FigureItem, heading: str) -> None:
    """Save a figure on its own page, title above and caption below.

    The texts are added to the caller's figure for the save and removed after it, so the
    figure comes back as it was; ``bbox_inches="tight"`` grows the page to hold them.
    """
    fig = item.figure
    width = fig.get_figwidth()
    chars = max(40, int(width * 72 / (9 * 0.55)))
    added = []
    try:
        top = "\n".join(textwrap.wrap(heading, chars))
        if top:
            added.append(fig.text(0.0, 1.02, top, ha="left", va="bottom", fontsize=11,
                                  weight="bold", **_PLAIN))
        if item.caption:
            lines = [t for line in item.caption.splitlines()
                     for t in textwrap.wrap(line, chars) or [""]]
            added.append(fig.text(0.0, -0.02, "\n".join(lines), ha="left", va="top",
                                  fontsize=9, **_PLAIN))
        pdf.savefig(fig, bbox_inches="tight", pad_inches=0.4)
    finally:
        for text in added:
            text.remove()


def _title_page(pdf: PdfPages, document: Document) -> None:
    fig = Figure(figsize=_PAGE)
    x = _MARGIN / _PAGE[0]
    y = _PAGE[1] - 2 * _MARGIN
    for line in textwrap.wrap(document.title, 45) or [""]:
        fig.text(x, y / _PAGE[1], line, fontsize=22, weight="bold", va="baseline", **_PLAIN)
        y -= 22 * _LINE_PITCH / 72
    y -= 0.1
    for line in textwrap.wrap(document.subtitle, 80):
        fig.text(x, y / _PAGE[1], line, fontsize=12, va="baseline", color="0.25", **_PLAIN)
        y -= 12 * _LINE_PITCH / 72
    y -= 0.4
    lines: list[tuple[str, str]] = []
    if document.provenance:
        key_width = min(24, max(len(str(k)) for k in document.provenance))
        for key, value in document.provenance.items():
            lines += [(t, "mono") for t in _wrap(f"{str(key):<{key_width}}  {value}")]
        lines.append(("", "text"))
    if document.sections:
        lines.append(("Contents", "subheading"))
        for n, section in enumerate(document.sections, 1):
            lines += _styled(f"{n}. {' '.join(section.title.split())}", "text")
    for text, style in lines:
        if y < _MARGIN:
            break
        fig.text(x, y / _PAGE[1], text, va="baseline", **_STYLES[style])
        y -= _line_height(style)
    pdf.savefig(fig)


def _pdf_file(document: Document, path: Path) -> None:
    metadata = {"Title": document.title, "Subject": document.subtitle, "Creator": "wptskin"}
    with PdfPages(path, metadata=metadata) as pdf:
        _title_page(pdf, document)
        page = 2
        for section in document.sections:
            header = [*_styled(section.title, "heading"), ("", "text")]
            lines = list(header)
            header_pending = True
            for item in section.items:
                if isinstance(item, FigureItem):
                    if header_pending and len(lines) == len(header):
                        heading = f"{section.title}: {item.title}" if item.title else \
                            section.title
                    else:
                        page = _text_pages(pdf, lines, document, page)
                        heading = item.title
                    lines, header_pending = [], False
                    _figure_page(pdf, item, heading)
                    page += 1
                else:
                    lines += _item_lines(item)
            if lines:
                page = _text_pages(pdf, lines, document, page)


def write_pdf(document: Document, path: str | os.PathLike) -> Path:
    """Write the document as a PDF, through a temporary file in the same folder.

    Parameters
    ----------
    document : Document
        The report.
    path : str or path-like
        The PDF file; its folder must exist.

    Returns
    -------
    pathlib.Path
        ``path``.

    Notes
    -----
    Page 1 holds the title, subtitle, provenance and contents. Each section starts a new
    page with its title; its text, preformatted text and tables are set in pages of
    monospace text (long lines wrapped, wide tables split into blocks of columns that
    repeat the first, long ones continued on further pages), each figure gets a page of
    its own, sized to the figure, with its title above and its caption below.
    """
    path = Path(path)
    _atomic([(path, lambda tmp: _pdf_file(document, tmp))])
    return path


# --- files -----------------------------------------------------------------------------

def safe_output_path(directory: str | os.PathLike, name: str, *,
                     label: str = "name") -> Path:
    """The path of an output file named ``name`` in ``directory``, refusing any other.

    Parameters
    ----------
    directory : str or path-like
        The output folder (need not exist yet).
    name : str
        A plain file name: no path separator, not ``.`` or ``..``, not absolute, and not
        a link that resolves outside ``directory``.
    label : str, optional
        The argument's name, for the error message.

    Returns
    -------
    pathlib.Path
        ``directory / name``.

    Raises
    ------
    InputError
        If ``name`` is not such a plain name.

    Examples
    --------
    >>> safe_output_path("out", "index.html").as_posix()
    'out/index.html'
    >>> safe_output_path("out", "../index.html")
    Traceback (most recent call last):
    ...
    wptskin.errors.InputError: `name` must be a plain file name inside the output folder; got '../index.html'.
    """  # noqa: E501
    problem = InputError(f"`{label}` must be a plain file name inside the output folder; "
                         f"got {name!r}.")
    if not isinstance(name, str) or name in ("", ".", ".."):
        raise problem
    separators = {"/", "\\", os.sep, os.altsep or "/"}
    if any(s in name for s in separators) or "\0" in name or os.path.isabs(name):
        raise problem
    if Path(name).drive or Path(name).name != name:
        raise problem
    folder = Path(directory)
    path = folder / name
    if path.resolve().parent != folder.resolve():
        raise problem
    return path


def _atomic(outputs: list[tuple[Path, Callable[[Path], None]]]) -> None:
    """Write every output to a temporary file beside it, then move them all into place.

    On any exception every temporary file is removed and no final file is touched
    (:func:`wptskin.iotools._atomic.atomic_paths`).
    """
    with atomic_paths(*(path for path, _ in outputs)) as temps:
        for tmp, (_, writer) in zip(temps, outputs, strict=True):
            writer(tmp)


def write_report(document: Document, directory: str | os.PathLike,
                 html_name: str = "index.html", pdf_name: str = "report.pdf",
                 pdf: bool = True) -> list[Path]:
    """Write the report's HTML page and PDF into a folder.

    Parameters
    ----------
    document : Document
        The report.
    directory : str or path-like
        The output folder; created if missing.
    html_name, pdf_name : str, optional
        The file names, each a plain name inside ``directory``.
    pdf : bool, optional
        Whether to write the PDF too.

    Returns
    -------
    list of pathlib.Path
        The files written: the HTML page, then the PDF.

    Raises
    ------
    InputError
        If a name is not a plain file name inside ``directory``, or both are the same.

    Notes
    -----
    Both files are first written in full to temporary files in ``directory`` and only
    then moved over the old ones, so a failure (or an interruption before the move) leaves
    an earlier report as it was and removes the temporary files.
    """
    html_path = safe_output_path(directory, html_name, label="html_name")
    if pdf:
        pdf_path = safe_output_path(directory, pdf_name, label="pdf_name")
        if pdf_path.name == html_path.name:
            raise InputError(f"`pdf_name` must differ from `html_name`; got {pdf_name!r}.")
    html = render_html(document)
    outputs: list[tuple[Path, Callable[[Path], None]]] = [
        (html_path, lambda tmp: tmp.write_text(html, encoding="utf-8"))]
    if pdf:
        outputs.append((pdf_path, lambda tmp: _pdf_file(document, tmp)))
    Path(directory).mkdir(parents=True, exist_ok=True)
    _atomic(outputs)
    return [path for path, _ in outputs]
