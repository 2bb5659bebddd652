"""The report's figures rendered in a worker process, and its PDF drawn there.

:class:`FigureRenderer` renders the PNGs of submitted figures in one worker process
(:func:`wptskin.runtime.pool.pool_context`), so that the caller can compute the next
section meanwhile; the worker also sends back the placement the PNG's layout gave
each figure, which the PDF reuses (:func:`~wptskin.report.render.placement`).
:meth:`~FigureRenderer.submit` a figure as soon as it is finished, take
:meth:`PendingRendering.result` when it is needed. It falls back to this process when
the pool cannot start, when a figure cannot be pickled, or when
``WPTSKIN_RENDER_WORKERS=0``; the bytes are the same either way.

A caller that also streams its sections (:meth:`~FigureRenderer.start_pdf`,
:meth:`~FigureRenderer.add_pdf_section`, :meth:`~FigureRenderer.finish_pdf`) has the
worker draw the PDF a section at a time, with the figures it rendered
(:class:`~wptskin.report.pdf.PdfAssembler`).

Examples
--------
>>> from matplotlib.figure import Figure
>>> fig = Figure(figsize=(2, 1))
>>> _ = fig.add_subplot().plot([0, 1], [1, 0])
>>> with FigureRenderer(workers=0) as renderer:
...     pending = renderer.submit(fig)
...     data = pending.result().png
>>> data.startswith(bytes([0x89]) + b"PNG")
True
"""

from __future__ import annotations

import logging
import os
import pickle
import signal
import warnings
from collections.abc import Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass

from matplotlib.figure import Figure

from wptskin.errors import InputError
from wptskin.report.figure_cache import (
    figure_pickle,
    keep_rendering,
    read_rendering,
    rendering_key,
)
from wptskin.report.render import (
    HTML_DPI,
    PdfLayout,
    Rendering,
    layout_freezable,
    needs_layout,
    placement,
    png,
)
from wptskin.runtime.cache import enabled as cache_enabled

__all__ = ["FigureRenderer", "PendingRendering", "render_workers", "WORKERS_VARIABLE"]

logger = logging.getLogger(__name__)

#: The environment variable that sets how many worker processes render PNGs (0: none,
#: render in this process).
WORKERS_VARIABLE = "WPTSKIN_RENDER_WORKERS"


def _ignore_interrupts() -> None:
    """The worker leaves Ctrl-C to the caller, which stops it (:meth:`FigureRenderer.close`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


# The worker's state: the figures it rendered (or was given) and their PDF layouts, by
# their token (the id the caller knows them by); the PDF it is drawing (a PdfAssembler,
# while a document is streamed) and the sections waiting for a figure to draw them.
_KEPT: dict[int, tuple[Figure, PdfLayout | None]] = {}
_STREAM: list = []
_WAITING: list = []


def _render_pickled(data: bytes, dpi: float, layout: bool,
                    token: int) -> tuple[Rendering, list]:
    """The worker's task: a pickled figure's PNG and PDF layout, and the warnings raised.

    The figure is kept (as ``token``) for a PDF the worker may draw (:func:`_pdf_section`).
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        figure = pickle.loads(data)
        image = png(figure, dpi)
        placed = placement(figure) if layout else None
    _KEPT[token] = (figure, placed)
    _draw_ready()
    return Rendering(png=image, layout=placed), _said(caught)


def _said(caught) -> list:
    return [(w.category, str(w.message)) for w in caught]


@dataclass(frozen=True)
class _Kept:
    """A figure's place in a section sent to the worker: the token it keeps it by."""

    token: int


def _pdf_start(title: str, subtitle: str, created) -> list:
    """The worker's task: start a PDF (:class:`~wptskin.report.pdf.PdfAssembler`)."""
    from wptskin.report.pdf import PdfAssembler

    _STREAM[:] = [PdfAssembler(title, subtitle, created=created)]
    _WAITING.clear()
    return []


def _pdf_section(section) -> list:
    """The worker's task: draw a section (once it has all its figures); the warnings."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _WAITING.append(section)
        _draw_ready()
    return _said(caught)


def _pdf_figure(token: int, data: bytes, layout: PdfLayout | None) -> list:
    """The worker's task: a figure the caller rendered itself, with its PDF layout.

    The figure is drawn (fresh from its pickle) with the caller's layout, which gives
    the page a figure rendered here gives (:func:`~wptskin.report.render.frozen_layout`).
    """
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _KEPT[token] = (pickle.loads(data), layout)
        _draw_ready()
    return _said(caught)


def _draw_ready() -> None:
    """Draw the waiting sections, in order, as far as their figures are here."""
    from wptskin.report.document import FigureItem

    while _STREAM and _WAITING and all(item.figure.token in _KEPT
                                       for item in _WAITING[0].items
                                       if isinstance(item, FigureItem)):
        _STREAM[0].add_section(_with_figures(_WAITING.pop(0)), _kept_rendering)


def _pdf_finish(sections: list, document) -> tuple[bytes | None, list]:
    """The worker's task: the last sections and the title page; the PDF's bytes."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _WAITING.extend(sections)
        _draw_ready()
        if _WAITING:
            raise RuntimeError(f"{len(_WAITING)} section(s) still wait for a figure")
        data = _STREAM.pop().finish(document)
    _KEPT.clear()
    return data, _said(caught)


def _with_figures(section):
    """``section`` with its figures' tokens replaced by the figures kept here."""
    from dataclasses import replace

    from wptskin.report.document import FigureItem

    return replace(section, items=[
        replace(item, figure=_KEPT[item.figure.token][0]) if isinstance(item, FigureItem)
        else item for item in section.items])


def _kept_rendering(figure: Figure) -> Rendering:
    """A kept figure's PDF layout, as the caller's PDF drawing would use it."""
    layouts = {id(fig): layout for fig, layout in _KEPT.values()}
    return Rendering(png=b"", layout=layouts[id(figure)])


def render_workers(workers: int | None = None) -> int:
    """How many processes render PNGs.

    ``workers`` if given, else ``WPTSKIN_RENDER_WORKERS`` if set, else 1 where this
    process may run on two cores or more and can start the worker by ``fork`` (it runs
    one thread: :func:`wptskin.runtime.pool.pool_context`), and 0 (render here) otherwise:
    on one core a worker only adds the cost of sending it the figures, and one started
    by ``forkserver`` or ``spawn`` imports matplotlib first (a second or more).

    Raises
    ------
    InputError
        If the number is not a whole number of at least 0.
    """
    if workers is None:
        name, value = WORKERS_VARIABLE, os.environ.get(WORKERS_VARIABLE, "").strip()
        if not value:
            return int(_cores() > 1 and _forks())
        try:
            count = int(value)
        except ValueError:
            count = -1
    else:
        name, value = "workers", workers
        count = workers if isinstance(workers, int) and not isinstance(workers, bool) else -1
    if count < 0:
        raise InputError(f"`{name}` must be a whole number of at least 0; got {value!r}.")
    return count


def _cores() -> int:
    """The CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _forks() -> bool:
    """Whether a worker would be started by ``fork`` (at once, with this process's modules)."""
    from wptskin.runtime.pool import pool_context

    return pool_context().get_start_method() == "fork"


class PendingRendering:
    """A figure's rendering, under way in the worker or done: take it with :meth:`result`.

    If the worker fails (or stopped), :meth:`result` renders the figure in this process
    instead, so that a result is the same whichever process made it; an error of that
    rendering is raised.
    """

    def __init__(self, figure: Figure, dpi: float, future: Future | None = None,
                 key: tuple | None = None, kept: tuple | None = None):
        self._figure, self._dpi, self._future = figure, dpi, future
        self._key = key  # the disk cache's key of this rendering (None: not kept)
        self._sent = future is not None
        self._result: Rendering | None = None
        self._error: BaseException | None = None
        self._said: list = []  # warnings of a kept rendering, said again at result()
        if kept is not None:
            self._result, self._said = kept
        elif future is None:
            self._render_here()

    def _render_here(self, layout: bool = True) -> None:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                image = png(self._figure, self._dpi)
                self._result = Rendering(png=image, layout=placement(self._figure)
                                         if layout else None)
            except Exception as err:  # noqa: BLE001 - raised by result(), where wanted
                self._error = err
        for w in caught:  # passed on as the drawing issued them
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        if self._error is None:
            keep_rendering(self._key, self._result, _said(caught))

    @property
    def in_worker(self) -> bool:
        """Whether the figure was sent to the worker process."""
        return self._sent

    @property
    def layout_here(self) -> PdfLayout | None:
        """The PDF layout of a figure rendered here (:meth:`take_back`), else None."""
        return None if self._result is None else self._result.layout

    def take_back(self, layout: bool) -> bool:
        """Render the figure here if the worker has not started it; whether it was.

        With ``layout``, the PDF layout too, as the worker would have
        (:func:`~wptskin.report.render.placement` after the PNG).
        """
        if self._future is None or not self._future.cancel():
            return False
        self._future = None
        self._render_here(layout)
        return True

    def done(self) -> bool:
        """Whether :meth:`result` would return (or raise) at once."""
        return self._future is None or self._future.done()

    def result(self) -> Rendering:
        """The rendering, waiting for the worker if it is not done yet."""
        if self._future is not None:
            future, self._future = self._future, None
            try:
                self._result, caught = future.result()
            except Exception:  # noqa: BLE001 - the worker's fault: render it here instead
                logger.debug("rendering a figure in the worker failed; rendering it here",
                             exc_info=True)
                self._render_here()
            else:
                for category, message in caught:
                    warnings.warn(message, category, stacklevel=2)
                keep_rendering(self._key, self._result, caught)
        said, self._said = self._said, []
        for category, message in said:
            warnings.warn(message, category, stacklevel=2)
        if self._error is not None:
            raise self._error
        return self._result


class FigureRenderer:
    """Renders figures as PNG (and their PDF layout) in a worker process.

    Submit each figure once it is finished (it must not change afterwards: the worker
    renders it as it was when submitted); each :class:`PendingRendering` gives the PNG
    bytes and the layout its PDF drawing needs. Use it as a context manager, which
    stops the worker on leaving.

    Parameters
    ----------
    dpi : float, optional
        The PNGs' resolution [dots per inch].
    pdf_layout : bool, optional
        Whether each rendering carries the figure's placement for the PDF
        (:func:`~wptskin.report.render.placement`).
    workers : int or None, optional
        Worker processes (:func:`render_workers`): None reads ``WPTSKIN_RENDER_WORKERS``
        (default 1 where it starts at once, else 0); 0 renders in this process, at
        :meth:`submit`.

    Notes
    -----
    The worker starts from :func:`wptskin.runtime.pool.pool_context` (``fork`` when this
    process runs one thread, else ``forkserver`` or ``spawn``). A figure goes to it
    pickled (about 10 ms for one of the report's); the PNG bytes are identical to
    :func:`png` in this process. Figures are rendered here instead, at :meth:`submit`,
    when the pool cannot start or has failed, when a figure cannot be pickled, and when
    a figure's layout engine is not one whose placement :class:`PdfLayout` can carry
    (so that the PDF is the same as when both are drawn here).
    """

    def __init__(self, dpi: float = HTML_DPI, *, pdf_layout: bool = True,
                 workers: int | None = None):
        self.dpi = dpi
        self.pdf_layout = pdf_layout
        self._pending: dict[int, tuple[Figure, PendingRendering]] = {}
        self._executor: ProcessPoolExecutor | None = None
        self._stream: tuple[list, list] | None = None  # sections streamed, their futures
        self._pickled: dict[int, bytes] = {}  # the figures sent, as sent
        count = render_workers(workers)
        self._count = count
        if count:
            from wptskin.runtime.pool import pool_context

            try:
                context = pool_context(("wptskin.report.figure_worker",))
                self._executor = ProcessPoolExecutor(max_workers=count, mp_context=context,
                                                     initializer=_ignore_interrupts)
            except (OSError, ImportError, NotImplementedError, ValueError) as err:
                logger.debug("no worker process for figures (%s); rendering them here", err)

    @property
    def workers(self) -> int:
        """Whether figures still go to a worker process (1) or are rendered here (0)."""
        return int(self._executor is not None)

    def submit(self, figure: Figure) -> PendingRendering:
        """Start rendering a figure (once: a figure submitted before gives the same).

        Parameters
        ----------
        figure : matplotlib.figure.Figure
            A finished figure.

        Returns
        -------
        PendingRendering
        """
        token = id(figure)
        if token in self._pending and self._pending[token][0] is figure:
            return self._pending[token][1]
        # pickled once: the key of its kept rendering, and what the worker gets
        data = (figure_pickle(figure) if self._executor is not None or cache_enabled()
                else None)
        key = rendering_key(data, self.dpi)
        kept = read_rendering(key)
        if kept is None:
            pending = PendingRendering(figure, self.dpi, self._send(figure, data), key)
        else:  # drawn before, exactly so: only its PDF page is left to draw
            pending = PendingRendering(figure, self.dpi, key=key, kept=kept)
            pending._sent = self._send_for_pdf(figure, data, kept[0].layout)
        self._pending[token] = (figure, pending)  # the figure kept: its id stays its own
        return pending

    def _send_for_pdf(self, figure: Figure, data: bytes, layout: PdfLayout | None) -> bool:
        """A figure rendered before sent to the PDF the worker draws; whether it was."""
        if self._stream is None:
            return False
        try:
            self._stream[1].append(self._executor.submit(_pdf_figure, id(figure), data,
                                                         layout))
        except (OSError, RuntimeError, AttributeError) as err:  # the pool: the PDF here
            logger.debug("a kept figure cannot go to the worker's PDF (%s)", err)
            return False
        return True

    def _send(self, figure: Figure, data: bytes | None) -> Future | None:
        """The figure (``data``, its pickle) sent to the worker, or None to render it here."""
        if self._executor is None or (needs_layout(figure) and not layout_freezable(figure)):
            return None
        if data is None:  # it could not be pickled: render it here
            return None
        try:
            future = self._executor.submit(_render_pickled, data, self.dpi, self.pdf_layout,
                                           id(figure))
            self._pickled[id(figure)] = data  # for the PDF if it is taken back
            return future
        except (OSError, RuntimeError) as err:  # cannot fork, broken or shut down
            logger.debug("worker process unavailable (%s); rendering figures here", err)
            self.close(wait=False)
            return None

    def start_pdf(self, title: str, subtitle: str = "") -> None:
        """Have the worker draw the PDF of a document as its sections come.

        A document whose sections are given to :meth:`add_pdf_section` as they are
        computed has its PDF drawn in the worker meanwhile; :meth:`finish_pdf` takes it.
        Nothing happens without exactly one worker process, or without ``pdf_layout``.
        """
        self._stream = None
        if self._executor is None or self._count != 1 or not self.pdf_layout:
            return
        from wptskin.report.pdf import creation_date

        try:
            self._stream = ([], [self._executor.submit(_pdf_start, title, subtitle,
                                                       creation_date())])
        except (OSError, RuntimeError):  # cannot fork, broken or shut down
            self._stream = None

    def add_pdf_section(self, section) -> None:
        """Send a finished section (its figures submitted first) to the worker's PDF.

        A section with a figure the worker did not render stops the streaming: the
        caller's :meth:`finish_pdf` then returns None.
        """
        if self._stream is None:
            return
        skeleton = self._skeleton(section)
        try:
            if skeleton is None:
                raise RuntimeError("a figure was rendered here")
            future = self._executor.submit(_pdf_section, skeleton)
        except (OSError, RuntimeError, AttributeError):
            self._stream = None
            return
        self._stream[0].append(section)
        self._stream[1].append(future)

    def finish_pdf(self, document) -> bytes | None:
        """The PDF of ``document`` drawn by the worker, or None to draw it here.

        None when nothing was streamed (:meth:`start_pdf`), when the sections streamed
        are not the document's first ones, or when any step in the worker failed; a
        PDF returned is the bytes :func:`~wptskin.report.pdf.render_pdf` would write.
        """
        stream, self._stream = self._stream, None
        if stream is None:
            return None
        sent, futures = stream
        if len(sent) > len(document.sections) or any(
                a is not b for a, b in zip(sent, document.sections, strict=False)):
            return None
        rest = [self._skeleton(s) for s in document.sections[len(sent):]]
        if any(s is None for s in rest):
            return None
        from dataclasses import replace

        titles = replace(document, sections=[replace(s, items=[]) for s in document.sections])
        try:
            self._stream = stream  # for the figures taken back to go to the PDF
            for _ in self.take_back_unstarted():
                pass
            futures.append(self._executor.submit(_pdf_finish, rest, titles))
            said = [f.result() for f in futures]
        except Exception:  # noqa: BLE001 - the worker's fault: the PDF is drawn here
            logger.debug("drawing the PDF in the worker failed; drawing it here",
                         exc_info=True)
            return None
        finally:
            self._stream = None
        data, last = said[-1]
        for category, message in [*(w for ws in said[1:-1] for w in ws), *last]:
            warnings.warn(message, category, stacklevel=2)
        return data

    def take_back_unstarted(self) -> Iterator[tuple[int, PdfLayout | None]]:
        """Render here, one by one, the figures the worker has not started yet.

        For a caller with nothing left to do but wait for the worker: it shares the
        worker's backlog, taking the next figure in line each time while the worker
        renders the one before. While a PDF is streamed, each figure taken back is sent
        to it with its layout. Yields the (token, PDF layout) of each figure taken back,
        once it is rendered.
        """
        for figure, pending in list(self._pending.values()):
            if pending.take_back(self.pdf_layout):
                token = id(figure)
                if self._stream is not None:
                    self._stream[1].append(self._executor.submit(
                        _pdf_figure, token, self._pickled[token], pending.layout_here))
                yield token, pending.layout_here

    def _skeleton(self, section):
        """``section`` with its figures as worker tokens; None if one was drawn here."""
        from dataclasses import replace

        from wptskin.report.document import FigureItem

        items = []
        for item in section.items:
            if isinstance(item, FigureItem):
                kept = self._pending.get(id(item.figure))
                if kept is None or kept[0] is not item.figure or not kept[1].in_worker:
                    return None
                item = replace(item, figure=_Kept(id(item.figure)))
            items.append(item)
        return replace(section, items=items)

    def close(self, wait: bool = True) -> None:
        """Stop the worker (waiting for its current figure unless ``wait`` is false).

        Renderings not started yet are cancelled; their :meth:`PendingRendering.result`
        renders them in this process. Figures submitted afterwards are rendered here.
        """
        executor, self._executor = self._executor, None
        if executor is not None:
            executor.shutdown(wait=wait, cancel_futures=True)

    def __enter__(self) -> FigureRenderer:
        return self

    def __exit__(self, kind, value, traceback) -> None:
        self.close(wait=kind is None)
