"""The report's figures drawn: as PNG bytes, and into a PDF page with a frozen layout.

A report shows each figure twice: as a PNG in the HTML page and as vector graphics in
the PDF, both with one layout, the one the PNG computes at :data:`HTML_DPI`. The figure
worker (:mod:`wptskin.report.figure_worker`) renders the PNGs in another process and
sends back each figure's placement, so that the PDF's drawing runs no layout of its own.

- :func:`png` draws a figure as PNG bytes, in this process.
- :func:`placement` is the placement a figure's last layout gave it, :func:`lay_out`
  computes one, and :func:`frozen_layout` draws a figure with a placement instead of
  laying it out.
- :func:`draw_pdf` draws a figure into the current page of a matplotlib ``PdfFile``, with
  the placement a :class:`Rendering` carries when there is one.

Examples
--------
>>> from matplotlib.figure import Figure
>>> fig = Figure(figsize=(2, 1))
>>> _ = fig.add_subplot().plot([0, 1], [1, 0])
>>> png(fig).startswith(bytes([0x89]) + b"PNG")
True
"""

from __future__ import annotations

import io
import logging
import weakref
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
from matplotlib.backends.backend_mixed import MixedModeRenderer
from matplotlib.backends.backend_pdf import PdfFile, RendererPdf
from matplotlib.figure import Figure
from matplotlib.layout_engine import ConstrainedLayoutEngine

__all__ = ["HTML_DPI", "PDF_DPI", "png", "Rendering", "PdfLayout", "placement", "lay_out",
           "frozen_layout", "draw_pdf", "needs_layout", "layout_freezable"]

logger = logging.getLogger(__name__)

HTML_DPI = 110
"""Resolution of the PNG figures embedded in the HTML page [dots per inch]."""

PDF_DPI = 72
"""Resolution at which figures are drawn into a PDF: one unit a point."""

# The figure-level texts that constrained layout places (matplotlib's attribute names).
_SUPER_TEXTS = ("_suptitle", "_supxlabel", "_supylabel")

# The placement each figure's last PNG gave it, for its PDF drawing (draw_pdf). Laying a
# figure out again would not give it back: its ticks, and so its margins, follow its size.
_PLACED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def png(figure: Figure, dpi: float = HTML_DPI) -> bytes:
    """The figure as PNG bytes, drawn in this process.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure; drawn as it is (its layout engine runs). The placement the layout
        gives it is kept for its PDF drawing (:func:`draw_pdf`).
    dpi : float, optional
        Resolution [dots per inch].

    Returns
    -------
    bytes
        The PNG file's contents.
    """
    buf = io.BytesIO()
    figure.savefig(buf, format="png", dpi=dpi)
    drawn = placement(figure)
    if drawn is not None:
        _PLACED[figure] = drawn
    return buf.getvalue()


# --- layouts -----------------------------------------------------------------------------

@dataclass(frozen=True, kw_only=True)
class PdfLayout:
    """The placement constrained layout gives a figure's parts, to draw it without it.

    Attributes
    ----------
    axes : tuple
        For each of the figure's axes, in ``figure.axes`` order, its active and original
        positions as ``((x0, y0), (x1, y1))`` in figure coordinates [1].
    texts : tuple
        For the suptitle, supxlabel and supylabel, ``((x, y), verticalalignment)`` or
        None where the figure has none.
    """

    axes: tuple
    texts: tuple

    def fits(self, figure: Figure) -> bool:
        """Whether this layout has a place for each of the figure's axes and texts."""
        return (len(self.axes) == len(figure.axes)
                and all((getattr(figure, name) is None) == (text is None)
                        for name, text in zip(_SUPER_TEXTS, self.texts, strict=True)))


def layout_freezable(figure: Figure) -> bool:
    """Whether :class:`PdfLayout` holds all that the figure's layout engine sets."""
    return isinstance(figure.get_layout_engine(), ConstrainedLayoutEngine) and not figure.subfigs


def needs_layout(figure: Figure) -> bool:
    """Whether drawing the figure runs a layout engine (``Figure.draw`` runs it then)."""
    return figure.get_layout_engine() is not None and bool(figure.axes)


def placement(figure: Figure) -> PdfLayout | None:
    """The placement the figure's last layout gave its parts (no layout is run).

    After :func:`png` this is the PNG's layout, which the PDF reuses (:func:`draw_pdf`).

    Returns
    -------
    PdfLayout or None
        None when the figure has no layout to run, or one that :class:`PdfLayout`
        cannot hold (not constrained layout, or subfigures).
    """
    if not needs_layout(figure) or not layout_freezable(figure):
        return None
    axes = tuple((_points(ax._position), _points(ax._originalPosition))
                 for ax in figure.axes)
    texts = tuple(None if (text := getattr(figure, name)) is None
                  else (tuple(text.get_position()), text.get_verticalalignment())
                  for name in _SUPER_TEXTS)
    return PdfLayout(axes=axes, texts=texts)


def lay_out(figure: Figure, dpi: float = HTML_DPI) -> PdfLayout | None:
    """Lay the figure out as a PNG drawing at ``dpi`` would, and return the placement.

    Constrained layout measures text at the figure's dpi, so the placement depends on it
    slightly (by up to about 1 % of the figure's size between 72 and 110 dpi). Both of a
    report's drawings of a figure use the placement at :data:`HTML_DPI`, which its PNG
    computes anyway: the PDF is then drawn without a layout of its own.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure (its positions are changed, as a draw would change them).
    dpi : float, optional
        The resolution text is measured at [dots per inch].

    Returns
    -------
    PdfLayout or None
        As :func:`placement`.
    """
    if not needs_layout(figure) or not layout_freezable(figure):
        return None
    old = figure.dpi
    figure.dpi = dpi
    try:
        figure.get_layout_engine().execute(figure)
    except ValueError:
        pass  # as Figure.draw: the draw goes on with the positions as they are
    finally:
        figure.dpi = old
    return placement(figure)


def _points(bbox) -> tuple:
    return tuple(tuple(float(v) for v in row) for row in bbox.get_points())


@contextmanager
def frozen_layout(figure: Figure, layout: PdfLayout | None) -> Iterator[None]:
    """Place the figure's parts as ``layout`` says and draw it without its layout engine.

    Inside the block the figure has no layout engine (a draw keeps the placement); on
    leaving it the figure has its engine back. With ``layout`` None, or one that does not
    fit the figure, nothing is changed.
    """
    if layout is None or not layout_freezable(figure) or not layout.fits(figure):
        yield
        return
    for ax, (active, original) in zip(figure.axes, layout.axes, strict=True):
        ax._position.set_points(np.array(active))
        ax._originalPosition.set_points(np.array(original))
        if hasattr(ax, "_colorbar_info"):
            ax.set_transform(figure.transSubfigure)  # as constrained layout does
    for name, text in zip(_SUPER_TEXTS, layout.texts, strict=True):
        if text is not None:
            getattr(figure, name).set_position(text[0])
            getattr(figure, name).set_verticalalignment(text[1])
    engine = figure.get_layout_engine()
    figure.set_layout_engine("none")
    try:
        yield
    finally:
        figure.set_layout_engine(engine)


def draw_pdf(file: PdfFile, figure: Figure, layout: PdfLayout | None = None,
             then: Callable[[RendererPdf], None] | None = None) -> None:
    """Draw a figure into the current page of a PDF, at :data:`PDF_DPI`.

    The PDF backend clips every unfilled path to the file's page size [in], so that is
    set to the figure's own size while it is drawn: a figure wider than the page, drawn
    scaled down, would otherwise lose the lines right of the page's width.

    Parameters
    ----------
    file : matplotlib.backends.backend_pdf.PdfFile
        The file, with a page open.
    figure : matplotlib.figure.Figure
        The figure; its dpi is restored afterwards.
    layout : PdfLayout or None, optional
        The figure's placement from its PNG (:func:`placement`), so that the draw need
        not run the layout engine; None takes the placement of the figure's last
        :func:`png` in this process, or lays it out as a PNG would (:func:`lay_out` at
        :data:`HTML_DPI`) if it has none: the page is the same either way.
    then : callable, optional
        Called with the PDF renderer after the figure is drawn, to draw more on top.
    """
    dpi, page = figure.dpi, (file.width, file.height)
    figure.dpi = PDF_DPI
    try:
        width, height = figure.get_size_inches()
        file.width, file.height = width, height
        vector = RendererPdf(file, dpi, height, width)
        renderer = MixedModeRenderer(figure, width, height, dpi, vector)
        if layout is None:
            layout = _PLACED.get(figure) or lay_out(figure)
        with frozen_layout(figure, layout):
            figure.draw(renderer)
        if then is not None:
            then(vector)
        renderer.finalize()
    finally:
        figure.dpi = dpi
        file.width, file.height = page


# --- the worker --------------------------------------------------------------------------

@dataclass(frozen=True, kw_only=True)
class Rendering:
    """What rendering a figure gives.

    Attributes
    ----------
    png : bytes
        The PNG file's contents.
    layout : PdfLayout or None
        The placement the PNG's layout gave the figure (:func:`placement`), for its PDF
        drawing; None when it has none that :class:`PdfLayout` holds, or when it was not
        asked for.
    """

    png: bytes
    layout: PdfLayout | None = None
