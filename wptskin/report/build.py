"""The design report: every study of a design in one self-contained HTML file and a PDF.

:func:`build_document` runs the named studies (:mod:`wptskin.studies`), draws them
(the builders of :data:`~wptskin.report.sections.SECTIONS`) and collects them with the
design's tables, measurement overlays, power budget, assumptions and provenance into a
:class:`~wptskin.report.document.Document`;
:func:`write_design_report` writes it (:func:`~wptskin.report.output.write_report`).
"""

from __future__ import annotations

import contextlib
import datetime
import gc
import logging
import os
import platform
import time
from dataclasses import dataclass
from importlib import metadata

import wptskin
from wptskin.design import Design
from wptskin.errors import InputError, WptskinError
from wptskin.report.document import Document, FigureItem, Section, TextItem
from wptskin.report.output import write_report
from wptskin.report.sections import SECTION_TITLES, SECTIONS, SharedResults
from wptskin.runtime.blas import one_blas_thread

__all__ = ["build_document", "write_design_report", "assumptions", "section",
           "section_names", "SectionOutcome"]

logger = logging.getLogger(__name__)


def assumptions(text: str) -> list[str]:
    """The design file's ASSUMED comments, each with the comment lines that continue it.

    Parameters
    ----------
    text : str
        The design file's text.

    Returns
    -------
    list of str
        One entry per comment block containing "ASSUMED", the ``#`` marks removed and
        the lines joined.
    """
    blocks, current = [], []
    for line in text.splitlines():
        stripped = line.strip()
        comment = stripped.startswith("#") or ("#" in stripped and "=" in stripped.split(
            "#")[0])
        if comment:
            current.append(stripped.split("#", 1)[1].strip())
        elif current:
            blocks.append(" ".join(current))
            current = []
    if current:
        blocks.append(" ".join(current))
    return [b for b in blocks if "ASSUMED" in b]


def _versions() -> dict[str, str]:
    out = {"wptskin": wptskin.__version__, "python": platform.python_version()}
    for name in ("numpy", "scipy", "scikit-rf", "matplotlib", "pint", "numba", "xarray"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _assumptions(memo: SharedResults, calibration=()) -> Section:
    design = memo.design
    text = ""
    if design.source and os.path.exists(design.source):
        with open(design.source, encoding="utf-8") as handle:
            text = handle.read()
    notes = list(calibration) + list(memo.link.calibration_notes)
    found = assumptions(text)
    return Section("Assumptions and calibration", items=[
        TextItem("\n\n".join(found) or "The design file marks no assumptions."),
        TextItem("\n\n".join(notes) if notes else "No calibration.")])


def section_names(sections=None, skip=()) -> list[str]:
    """The report's section names to build, in report order.

    Parameters
    ----------
    sections : sequence of str or None, optional
        Only these (None: all).
    skip : sequence of str, optional
        Leave these out.

    Raises
    ------
    InputError
        If a name is not a section (the message lists them).
    """
    for name in [*(sections or ()), *skip]:
        if name not in SECTIONS:
            raise InputError(f"`sections` must name sections among {', '.join(SECTIONS)}; "
                             f"got {name!r}.")
    wanted = set(SECTIONS if sections is None else sections) - set(skip)
    return [name for name in SECTIONS if name in wanted]


@dataclass(frozen=True, kw_only=True)
class SectionOutcome:
    """How one section of a report went.

    Attributes
    ----------
    name : str
        The section's name (a key of :data:`~wptskin.report.sections.SECTIONS`).
    status : {"ok", "failed", "disabled"}
        Built; could not be built for this design (``message`` says why); or switched off
        by the design file's ``[studies.NAME] enabled = false``.
    seconds : float
        Wall time it took [s].
    message : str
        Why it failed (one sentence), else empty.
    """

    name: str
    status: str
    seconds: float = 0.0
    message: str = ""


def _run_section(memo: SharedResults, name: str) -> tuple[Section, SectionOutcome]:
    """Build one section; a failure becomes a one-sentence section instead of an error."""
    title = SECTION_TITLES[name]
    if not memo.design.study(name).enabled:
        return (Section(title, items=[TextItem(f"Not run: the design file switches this study "
                                         f"off ([studies.{name}] enabled = false).")]),
                SectionOutcome(name=name, status="disabled"))
    start = time.perf_counter()
    try:
        part = SECTIONS[name](memo)
    except Exception as err:  # noqa: BLE001 - one section's fault must not lose the others
        logger.debug("report section %r failed", name, exc_info=True)
        reason = str(err) if isinstance(err, WptskinError) else f"{type(err).__name__}: {err}"
        message = f"This section could not be computed for this design: {reason}"
        return (Section(title, items=[TextItem(message)]),
                SectionOutcome(name=name, status="failed", seconds=time.perf_counter() - start,
                               message=reason))
    return part, SectionOutcome(name=name, status="ok", seconds=time.perf_counter() - start)


def section(design: Design, name: str) -> Section:
    """One section of the report by name (a key of :data:`~wptskin.report.sections.SECTIONS`).

    Raises
    ------
    InputError
        If the name is not a section.
    WptskinError
        If the section cannot be computed for this design (the report itself writes the
        reason in the section's place instead).
    """
    if name not in SECTIONS:
        raise InputError(f"`study` must be one of {', '.join(SECTIONS)}; got {name!r}.")
    return SECTIONS[name](SharedResults(design))


def build_document(design: Design, progress: bool = True, calibration=(), sections=None,
                   skip=(), workers: int | None = None, renderer=None):
    """Run the studies of ``design`` and collect the report.

    Warnings raised by the studies are collected and listed in the report's last section
    instead of being printed. A section that cannot be computed for the design says why
    in its place; the others are built as usual.

    Parameters
    ----------
    design : Design
        The design (calibrated already if its file asks; pass the fit's notes as
        ``calibration``).
    progress : bool, optional
        Show a progress bar over the report's sections on stderr.
    calibration : sequence of str, optional
        Lines describing a calibration fit, shown with the assumptions.
    sections, skip : optional
        Which sections to build (:func:`section_names`).
    workers : int or None, optional
        Processes for the optimisation section (None: one).
    renderer : FigureRenderer or None, optional
        Each section's figures are submitted to it as the section is done, so that they
        are drawn in its worker while the next sections compute
        (:class:`~wptskin.report.figure_worker.FigureRenderer`).

    Returns
    -------
    (Document, list of SectionOutcome)
    """
    import warnings

    names = section_names(sections, skip)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        document, outcomes = _build(design, progress, calibration, names, workers, renderer)
    messages = list(dict.fromkeys(str(w.message) for w in caught))
    if messages:
        document.sections[-1].items.append(TextItem("Warnings raised while computing:\n\n"
                                                    + "\n\n".join(messages)))
    return document, outcomes


def _build(design: Design, progress: bool, calibration, names, workers, renderer):
    """The sections of the report, in order (arguments as :func:`build_document`)."""
    from wptskin.runtime.progress import progress as progress_bar

    memo = SharedResults(design, workers)
    title, subtitle = f"wptskin design report: {design.name}", design.description or ""
    if renderer is not None:  # the PDF drawn in the worker, a section at a time
        renderer.start_pdf(title, subtitle)
    built = []
    bar = progress_bar(names, "report", "section", enabled=progress)
    for name in bar:
        bar.set_postfix_str(name)
        built.append(_run_section(memo, name))
        if renderer is not None:  # drawn in the worker while the next sections compute
            for item in built[-1][0].items:
                if isinstance(item, FigureItem):
                    renderer.submit(item.figure)
            renderer.add_pdf_section(built[-1][0])
    sections = [part for part, _ in built]
    sections.append(_assumptions(memo, calibration))
    provenance = {**_versions(), "design file": str(design.source),
                  "design sha256": str(design.sha256),
                  "written": datetime.datetime.now(datetime.UTC).strftime(
                      "%Y-%m-%d %H:%M UTC")}
    return (Document(title, subtitle=subtitle, sections=sections, provenance=provenance),
            [outcome for _, outcome in built])


def write_design_report(design: Design, directory, pdf: bool = True, progress: bool = True,
                        calibration=(), sections=None, skip=(), workers: int | None = None):
    """Build the report of ``design`` and write ``index.html`` (and ``report.pdf``).

    Arguments as :func:`build_document`; ``directory`` is the output folder and ``pdf``
    whether to write the PDF too.

    Returns
    -------
    (list of pathlib.Path, list of SectionOutcome)
        The files written and how each section went.

    Raises
    ------
    InputError
        If ``directory`` cannot be the report's folder
        (:func:`~wptskin.report.output.output_folder`), before anything is computed.
    """
    from wptskin.report.figure_worker import FigureRenderer
    from wptskin.report.output import output_folder

    output_folder(directory)  # a bad folder fails now, not after the whole build
    with _long_lived_frozen(), FigureRenderer(pdf_layout=pdf) as renderer, \
            contextlib.ExitStack() as cores:
        if renderer.workers:  # the figure worker has the other core: no BLAS threads here
            cores.enter_context(one_blas_thread())
        document, outcomes = build_document(design, progress, calibration, sections, skip,
                                            workers, renderer)
        return write_report(document, directory, pdf=pdf, renderer=renderer), outcomes


@contextlib.contextmanager
def _long_lived_frozen():
    """The objects that exist now (the imported modules, the design) out of gc's way.

    ``gc.freeze`` moves them to a generation the collector never scans, for the report's
    duration: its collections then walk only what the build makes, and the figure
    worker, forked after it, does not copy the pages the collector would have written in
    walking them. The TX-edit report: 9.9 s -> 8.3 s wall, 14.1 s -> 12.0 s CPU, gc's own
    time in this process 0.58 s -> 0.25 s. They are given back to the collector after.
    """
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()
