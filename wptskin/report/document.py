"""A report as data (sections of figures, tables and text) written as HTML and PDF.

The document layer knows nothing of designs or studies: the caller computes them, wraps
the results in :class:`FigureItem`, :class:`TableItem`, :class:`TextItem` and
:class:`PreItem`, groups those in :class:`Section` objects and a :class:`Document`, and
hands it to :func:`write_report`. That writes

- ``index.html``: one self-contained page (CSS inline, figures inline as base64 PNG, no
  JavaScript, nothing fetched from the network), rendered with jinja2 with autoescaping on,
  so every string from the caller is shown as text, never interpreted as markup;
- ``report.pdf``: A4 pages, a title page, then each section's text, tables (monospace)
  and figures (vector graphics scaled into the text's width) from the top of a new page
  down (:func:`write_pdf`), drawn by matplotlib's PDF backend.

The PNGs are rendered in a worker process while this one draws the PDF
(:class:`~wptskin.report.render.FigureRenderer`, which a caller may also start early and
feed figures as they are made). Both files are made in memory, then each goes through a
temporary file in the output folder and is moved into place only when both are complete,
so an interrupted or failed run leaves an earlier report as it was.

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
from contextlib import ExitStack
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import jinja2
import matplotlib as mpl
import numpy as np
from matplotlib.backends.backend_agg import RendererAgg
from matplotlib.backends.backend_pdf import Op, PdfFile, RendererPdf
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties

from wptskin.errors import InputError
from wptskin.iotools.atomic import atomic_paths
from wptskin.report.render import HTML_DPI, FigureRenderer, Rendering, draw_pdf, png
from wptskin.report.tables import Table, format_cell, tidy_values

__all__ = ["FigureItem", "TableItem", "TextItem", "PreItem", "Section", "Document",
           "table_item", "render_html", "write_pdf", "write_report", "safe_output_path",
           "HTML_TABLE_COLUMNS", "HTML_TABLE_CHARS"]

#: The most columns of one HTML table block (the row labels included): wider tables are
#: split into blocks that each repeat the labels, so that each fits an A4 page.
HTML_TABLE_COLUMNS = 8
#: The most characters of one HTML table block: its columns' widest cells (the labels
#: counted at most ``_HTML_LABEL_CHARS``, as they wrap) and 3 per column for the padding.
HTML_TABLE_CHARS = 96
_HTML_LABEL_CHARS = 24
_HTML_PADDING = 3

_PAGE = (8.27, 11.69)  # A4 portrait, inches
_MARGIN = 0.75  # inches, all sides
_WIDTH = _PAGE[0] - 2 * _MARGIN  # the text's width, inches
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
    rows = [[row.label, *(format_cell(v, row.unit) for v in tidy_values(row.values))]
            for row in table.rows]
    notes = [f"{n.label}: {format_cell(n.values[0], n.unit)}" for n in table.notes]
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


@lru_cache(maxsize=1)
def _environment() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.PackageLoader("wptskin.report", "templates"),
                              autoescape=True, undefined=jinja2.StrictUndefined,
                              trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)


def _column_blocks(widths: Sequence[int], limit: int, gap: int = 2,
                   max_columns: int | None = None) -> list[list[int]]:
    """The columns of a table in blocks that each start with column 0 (the row labels).

    A block holds at most ``max_columns`` columns whose widths, with ``gap`` between
    them, add up to at most ``limit`` (a block always holds one column beside the
    labels, however wide). The fewest blocks are used, with the columns shared out as
    evenly as they allow.

    >>> _column_blocks([5, 3, 3, 3, 3, 3], limit=40, max_columns=4)
    [[0, 1, 2, 3], [0, 4, 5]]
    >>> _column_blocks([5, 3, 3, 3, 3, 3, 3], limit=40, max_columns=5)
    [[0, 1, 2, 3], [0, 4, 5, 6]]
    >>> _column_blocks([5, 30, 30, 3], limit=45)
    [[0, 1], [0, 2, 3]]
    """
    n = len(widths)

    def fill(per_block: int) -> list[list[int]]:
        blocks, block, used = [], [0], widths[0]
        for i in range(1, n):
            if len(block) > 1 and (used + gap + widths[i] > limit or len(block) >= per_block):
                blocks.append(block)
                block, used = [0], widths[0]
            block.append(i)
            used += gap + widths[i]
        blocks.append(block)
        return blocks

    if n <= 2:
        return [list(range(n))]
    blocks = fill(max_columns or n)
    if len(blocks) > 1:
        even = fill(1 + -(-(n - 1) // len(blocks)))  # ceil((n - 1) / blocks) besides labels
        if len(even) == len(blocks):
            blocks = even
    return blocks


def _html_table_blocks(item: TableItem) -> list[dict]:
    """A table's columns in blocks that fit an A4 page (:data:`HTML_TABLE_COLUMNS`)."""
    if not item.columns:
        return [{"columns": [], "rows": [[] for _ in item.rows]}]
    widths = []
    for i, column in enumerate(item.columns):
        head = max((len(word) for word in column.split()), default=0)  # headers wrap
        cells = max((len(row[i]) for row in item.rows), default=0)
        width = max(head, cells)
        widths.append(min(width, _HTML_LABEL_CHARS) if i == 0 else width)
    blocks = _column_blocks([w + _HTML_PADDING for w in widths], HTML_TABLE_CHARS, 0,
                            HTML_TABLE_COLUMNS)
    return [{"columns": [item.columns[i] for i in cols],
             "rows": [[row[i] for i in cols] for row in item.rows]} for cols in blocks]


def _html_item(item, png_of: Callable[[Figure], bytes]) -> dict:
    if isinstance(item, FigureItem):
        # Base64 has only letters, digits, '+', '/' and '=': autoescaping leaves it as is.
        uri = "data:image/png;base64," + base64.b64encode(png_of(item.figure)).decode("ascii")
        return {"kind": "figure", "title": item.title, "caption": item.caption, "src": uri}
    if isinstance(item, TableItem):
        return {"kind": "table", "title": item.title, "caption": item.caption,
                "blocks": _html_table_blocks(item)}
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

    Notes
    -----
    The page prints on A4: preformatted text wraps (its spaces kept, so aligned columns
    stay aligned where lines fit), and a table wider than :data:`HTML_TABLE_COLUMNS`
    columns or :data:`HTML_TABLE_CHARS` characters is shown as several tables, each
    with the row labels and a share of the other columns. The figures are drawn at
    :data:`HTML_DPI`, in this process.
    """
    return _render_html(document, png)


def _render_html(document: Document, png_of: Callable[[Figure], bytes]) -> str:
    """:func:`render_html` with each figure's PNG bytes from ``png_of(figure)``."""
    ids = _unique_ids([s.title for s in document.sections])
    sections = [{"id": sid, "title": s.title,
                 "items": [_html_item(i, png_of) for i in s.items]}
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
    lines: list[str] = []
    for b, cols in enumerate(_column_blocks(widths, width)):
        if b:
            lines.append("")
        for r, row in enumerate(cells):
            lines.append("  ".join(row[i].ljust(widths[i]) for i in cols).rstrip())
            if r == 0:
                lines.append("  ".join("-" * widths[i] for i in cols))
    return [piece for line in lines for piece in _wrap(line, width)]


# A PDF text line: (text, style), style a key of _STYLES.
# Caller's strings are text, never mathtext: a "$" is a dollar sign.
_PLAIN = {"parse_math": False, "usetex": False}
_STYLES = {"title": {"fontsize": 22, "weight": "bold", "family": "sans-serif", **_PLAIN},
           "subtitle": {"fontsize": 12, "weight": "normal", "family": "sans-serif",
                        "color": "0.25", **_PLAIN},
           "heading": {"fontsize": 14, "weight": "bold", "family": "sans-serif", **_PLAIN},
           "subheading": {"fontsize": 10, "weight": "bold", "family": "sans-serif", **_PLAIN},
           "text": {"fontsize": 9, "weight": "normal", "family": "sans-serif", **_PLAIN},
           "mono": {"fontsize": _MONO_SIZE, "weight": "normal", "family": "monospace",
                    **_PLAIN}}
_GAP = 0.1  # inches between a figure and its title or caption
_MAX_CAPTION = 0.3  # of the text's height: a longer caption may continue on the next page


@lru_cache(maxsize=len(_STYLES))
def _font(style: str) -> FontProperties:
    """The font of a style (what a ``Text`` with the style's keywords would use)."""
    font = _STYLES[style]
    return FontProperties(family=font["family"], size=font["fontsize"], weight=font["weight"])


@lru_cache(maxsize=4096)
def _text_width(text: str, style: str) -> float:
    """The width of a line of text in a style [in], as matplotlib lays it out."""
    width, _, _ = _measure().get_text_width_height_descent(text, _font(style), ismath=False)
    return width / 72


@lru_cache(maxsize=1)
def _measure() -> RendererAgg:
    return RendererAgg(1, 1, 72)  # 72 dpi: lengths in points


def _styled(text: str, style: str, width: float = _WIDTH) -> list[tuple[str, str]]:
    """Text wrapped to ``width`` [in] in its style, each of its line breaks kept."""
    out = []
    for line in text.splitlines():
        chars = max(10, int(width * 72 / (0.5 * _STYLES[style]["fontsize"])))
        pieces = textwrap.wrap(line, chars, break_on_hyphens=False) or [""]
        while chars > 10 and any(_text_width(p, style) > width for p in pieces):
            chars = max(10, chars - 3)
            pieces = textwrap.wrap(line, chars, break_on_hyphens=False)
        out += [(piece, style) for piece in pieces]
    return out


def _line_height(style: str) -> float:
    """The height of a line in inches."""
    return _STYLES[style]["fontsize"] * _LINE_PITCH / 72


@dataclass
class _Page:
    """One A4 page: its figure (background, page number), text, and the caller's figures.

    ``lines`` holds ``(x, y, text, style)``: a line of text with its baseline's left end
    at ``(x, y)`` in the page's figure coordinates [1]. ``placed`` holds
    ``(figure, x, y, scale)``: a caller's figure with its lower left corner at ``(x, y)``
    [in] from the page's, drawn ``scale`` times its size.
    """

    figure: Figure
    lines: list = field(default_factory=list)
    placed: list = field(default_factory=list)


class _Flow:
    """Lays out text lines and figures from the top of A4 pages down, page after page."""

    def __init__(self, document: Document):
        self.document = document
        self.pages: list[_Page] = []

    def new_page(self) -> None:
        fig = Figure(figsize=_PAGE)
        self.pages.append(_Page(fig))
        if len(self.pages) > 1:  # the title page has no number
            fig.text(0.5, _MARGIN / 2 / _PAGE[1], f"{self.document.title} \u2014 "
                     f"{len(self.pages)}", ha="center", va="center", fontsize=7,
                     color="0.4", **_PLAIN)
        self.y = _PAGE[1] - _MARGIN  # the top of the free space [in]
        self.fresh = True

    @property
    def room(self) -> float:
        """The height left on the page [in]."""
        return self.y - _MARGIN

    def need(self, height: float) -> None:
        """Start a new page unless ``height`` [in] fits on this one (or it is empty)."""
        if height > self.room + 1e-9 and not self.fresh:
            self.new_page()

    def lines(self, lines: list[tuple[str, str]], keep: int = 1) -> None:
        """Set lines of text, the first ``keep`` of them on one page."""
        self.need(sum(_line_height(style) for _, style in lines[:keep]))
        for text, style in lines:
            height = _line_height(style)
            if height > self.room + 1e-9:
                self.new_page()
            if self.fresh and not text:
                continue  # no blank line at the top of a page
            self.y -= height
            if text:
                self.pages[-1].lines.append((_MARGIN / _PAGE[0], self.y / _PAGE[1], text,
                                             style))
            self.fresh = False

    def figure(self, item: FigureItem) -> None:
        """A figure with its title above and caption below, scaled into the text's width.

        The figure keeps its aspect ratio and is never enlarged; it goes on this page if
        it fits there at the text's width, else on a new page, shrunk if the page is too
        short for it.
        """
        head = _styled(item.title, "subheading") if item.title else []
        caption = _styled(item.caption, "text") if item.caption else []
        above = sum(_line_height(s) for _, s in head) + _GAP
        below = _GAP + min(sum(_line_height(s) for _, s in caption),
                           _MAX_CAPTION * (_PAGE[1] - 2 * _MARGIN))
        width, height = item.figure.get_size_inches()
        scale = min(1.0, _WIDTH / width)
        self.need(above + scale * height + below)
        scale = min(scale, (self.room - above - below) / height)
        self.lines(head, keep=len(head))
        self.y -= _GAP + scale * height
        self.pages[-1].placed.append((item.figure, _MARGIN + (_WIDTH - scale * width) / 2,
                                      self.y, scale))
        self.y -= _GAP
        self.fresh = False
        self.lines([*caption, ("", "text")])

    def item(self, item) -> None:
        if isinstance(item, FigureItem):
            self.figure(item)
        elif isinstance(item, TableItem):
            head = _styled(item.title, "subheading") if item.title else []
            table = [(t, "mono") for t in _table_lines(item)]
            self.lines([*head, *table, *_styled(item.caption, "text"), ("", "text")],
                       keep=len(head) + min(len(table), 5))
        elif isinstance(item, TextItem):
            for p in item.paragraphs:
                self.lines([*_styled(p, "text"), ("", "text")], keep=2)
        elif isinstance(item, PreItem):
            self.lines([*((t, "mono") for line in item.text.splitlines()
                          for t in _wrap(line)), ("", "text")], keep=3)
        else:
            raise InputError("`items` must hold FigureItem, TableItem, TextItem or PreItem "
                             f"objects; got {type(item).__name__}.")


def _layout(document: Document) -> list[_Page]:
    """The document's PDF pages: the title page, then each section from a new page."""
    flow = _Flow(document)
    flow.new_page()
    flow.y -= _MARGIN
    flow.lines(_styled(document.title, "title"))
    flow.y -= 0.1
    flow.lines(_styled(document.subtitle, "subtitle"))
    flow.y -= 0.4
    if document.provenance:
        key_width = min(24, max(len(str(k)) for k in document.provenance))
        flow.lines([(t, "mono") for key, value in document.provenance.items()
                    for t in _wrap(f"{str(key):<{key_width}}  {value}")] + [("", "text")])
    if document.sections:
        flow.lines([("Contents", "subheading"), *(
            line for n, section in enumerate(document.sections, 1)
            for line in _styled(f"{n}. {' '.join(section.title.split())}", "text"))])
    for section in document.sections:
        flow.new_page()
        flow.lines([*_styled(section.title, "heading"), ("", "text")])
        for item in section.items:
            flow.item(item)
    return flow.pages


def _draw_lines(page: _Page) -> Callable[[RendererPdf], None]:
    """Draw a page's lines straight through the PDF renderer.

    The same drawing calls as a ``Text(x, y, line, ha="left", va="baseline")`` of the
    page's figure for each line (the same graphics state, position and font), without
    matplotlib's text layout, which would only measure the line to align it.
    """
    def draw(renderer: RendererPdf) -> None:
        if not page.lines:
            return
        points = page.figure.transFigure.transform(
            np.array([(x, y) for x, y, _, _ in page.lines], dtype=float))
        for (x, y), (_, _, text, style) in zip(points, page.lines, strict=True):
            gc = renderer.new_gc()
            colour = _STYLES[style].get("color", mpl.rcParams["text.color"])
            gc.set_foreground(to_rgba(colour), isRGBA=True)
            gc.set_alpha(None)
            gc.set_url(None)
            gc.set_antialiased(mpl.rcParams["text.antialiased"])
            gc.set_snap(None)
            gc.set_clip_path(None)
            renderer.draw_text(gc, float(x), float(y), text, _font(style), 0.0)
            gc.restore()
    return draw


def _pdf_file(document: Document, target,
              rendering: Callable[[Figure], Rendering] | None = None) -> None:
    """Write the document's PDF to ``target`` (a path or a binary file object).

    ``rendering(figure)``, when given, gives each figure's :class:`Rendering`, whose
    layout (if any) the figure's drawing uses instead of running its layout engine.
    Fonts are embedded as TrueType (Type 42), as journals ask, which also writes a page
    of text about a quarter faster than matplotlib's default Type 3 glyph procedures.
    """
    import matplotlib

    with matplotlib.rc_context({"pdf.fonttype": 42}):
        _pdf_pages(document, target, rendering)


def _pdf_pages(document: Document, target, rendering) -> None:
    """The body of :func:`_pdf_file`, within its settings."""
    pages = _layout(document)
    metadata = {"Title": document.title, "Subject": document.subtitle, "Creator": "wptskin"}
    file = PdfFile(target, metadata=metadata)
    try:
        for page in pages:
            file.newPage(*_PAGE)
            draw_pdf(file, page.figure, then=_draw_lines(page))
            for fig, x, y, scale in page.placed:
                # the figure drawn scaled in its box: vector graphics, fonts and all
                layout = rendering(fig).layout if rendering is not None else None
                width, height = fig.get_size_inches()
                file.output(Op.gsave, scale, 0, 0, scale, 72 * x, 72 * y, Op.concat_matrix,
                            0, 0, 72 * width, 72 * height, Op.rectangle, Op.clip, Op.endpath)
                draw_pdf(file, fig, layout)
                file.output(Op.grestore)
            file.endStream()
        file.finalize()
    finally:
        file.close()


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
    Every page is A4 portrait with 0.75 in margins. Page 1 holds the title, subtitle,
    provenance and contents. Each section starts a new page with its title; its items
    follow from the top down: text, preformatted text and tables as monospace text
    (long lines wrapped, wide tables split into blocks of columns that repeat the
    first, long ones continued on further pages), and each figure with its title above
    and its caption below, scaled to the text's width keeping its aspect ratio (never
    enlarged; shrunk further to fit a page), on the current page if it fits there at
    that width, else on the next. The figures stay vector graphics, and the caller's
    figures come back as they were.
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
    (:func:`wptskin.iotools.atomic.atomic_paths`).
    """
    with atomic_paths(*(path for path, _ in outputs)) as temps:
        for tmp, (_, writer) in zip(temps, outputs, strict=True):
            writer(tmp)


def write_report(document: Document, directory: str | os.PathLike,
                 html_name: str = "index.html", pdf_name: str = "report.pdf",
                 pdf: bool = True, renderer: FigureRenderer | None = None) -> list[Path]:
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
    renderer : FigureRenderer or None, optional
        Renders the HTML's PNGs (its dpi is theirs); a caller that started one and
        submitted the figures as they were made passes it here, and the renderings
        already done are used. None starts one for this call (with the PDF; without
        it, the PNGs are drawn in this process) and stops it on return.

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
    Every figure is submitted to the renderer first; this process then draws the PDF
    while the worker renders the PNGs (and each figure's layout for the PDF, which
    the PDF's drawing then reuses), and writes the HTML page from them. The files are
    the same as when everything is drawn in this process.

    Both files are made in memory and then written to temporary files in ``directory``
    and only then moved over the old ones, so a failure (or an interruption before the
    move) leaves an earlier report as it was and removes the temporary files.
    """
    html_path = safe_output_path(directory, html_name, label="html_name")
    if pdf:
        pdf_path = safe_output_path(directory, pdf_name, label="pdf_name")
        if pdf_path.name == html_path.name:
            raise InputError(f"`pdf_name` must differ from `html_name`; got {pdf_name!r}.")
    figures = [item.figure for section in document.sections for item in section.items
               if isinstance(item, FigureItem)]
    with ExitStack() as stack:
        if renderer is None:
            renderer = stack.enter_context(
                FigureRenderer(HTML_DPI, pdf_layout=pdf, workers=None if pdf else 0))
        pending = {id(figure): renderer.submit(figure) for figure in figures}

        def rendering(figure: Figure) -> Rendering:
            return pending[id(figure)].result()

        if pdf:
            buffer = io.BytesIO()
            _pdf_file(document, buffer, rendering)
            pdf_bytes = buffer.getvalue()
        html = _render_html(document, lambda figure: rendering(figure).png)
    outputs: list[tuple[Path, Callable[[Path], None]]] = [
        (html_path, lambda tmp: tmp.write_text(html, encoding="utf-8"))]
    if pdf:
        outputs.append((pdf_path, lambda tmp: tmp.write_bytes(pdf_bytes)))
    Path(directory).mkdir(parents=True, exist_ok=True)
    _atomic(outputs)
    return [path for path, _ in outputs]
