"""The figure renderer: PNGs from a worker process, the PDF's layout frozen, fallbacks."""

import io
import pickle

import matplotlib
import numpy as np
import pytest
from matplotlib.backends.backend_pdf import PdfFile
from matplotlib.figure import Figure
from matplotlib.layout_engine import ConstrainedLayoutEngine

from wptskin.errors import InputError
from wptskin.report import figure_worker
from wptskin.report.document import Document, FigureItem, Section, TextItem
from wptskin.report.figure_worker import FigureRenderer, render_workers
from wptskin.report.output import write_report
from wptskin.report.pdf import render_pdf
from wptskin.report.render import HTML_DPI, PDF_DPI, draw_pdf, lay_out, placement, png

matplotlib.use("Agg")


def plain():
    fig = Figure(figsize=(3, 2), layout="constrained")
    ax = fig.add_subplot()
    ax.plot([0, 1, 2], [1, 3, 2], label="k")
    ax.set(title="k against s", xlabel="s [m]", ylabel="k [1]")
    ax.legend()
    return fig


def decorated():
    """Constrained layout with everything it places: suptitle, sup-labels, a colour bar,
    a twin axes and a fixed-aspect map."""
    fig = Figure(figsize=(7, 4.5), layout="constrained")
    axes = fig.subplots(2, 2)
    y, x = np.mgrid[0:1:12j, 0:2:16j]
    mesh = axes[0, 0].pcolormesh(x, y, np.sin(6 * x) * np.cos(4 * y), shading="auto")
    axes[0, 0].set_aspect("equal")
    fig.colorbar(mesh, ax=axes[0, 0], label="B [uT]")
    axes[0, 1].plot(np.linspace(0, 1, 50), np.linspace(0, 1, 50) ** 2)
    twin = axes[0, 1].twinx()
    twin.plot([0, 1], [10, 1000], color="tab:red")
    twin.set_ylabel("a long right-hand label [ohm]")
    axes[1, 0].bar(["one", "two", "three"], [3, 1, 2])
    axes[1, 1].semilogy([1, 2, 3], [1e-3, 1, 1e3])
    axes[1, 1].set_title("efficiency $\\eta$ (mathtext)")
    fig.suptitle("A suptitle that constrained layout places")
    fig.supxlabel("a shared x label")
    fig.supylabel("a shared y label")
    return fig


def unlaid():
    fig = Figure(figsize=(3, 2))  # no layout engine: positions as given
    fig.add_axes((0.15, 0.2, 0.7, 0.7)).plot([0, 1], [0, 1])
    return fig


FIGURES = [plain, decorated, unlaid]


def pdf_page(figure, layout=None):
    """One A4 PDF page holding the figure, as bytes."""
    buf = io.BytesIO()
    file = PdfFile(buf)
    file.newPage(8.27, 11.69)
    draw_pdf(file, figure, layout)
    file.endStream()
    file.finalize()
    file.close()
    return buf.getvalue()


def positions(figure):
    return np.array([ax.get_position().get_points() for ax in figure.axes])


@pytest.fixture()
def layouts_run(monkeypatch):
    """Counts the constrained layouts run in this process."""
    count = {"n": 0}
    execute = ConstrainedLayoutEngine.execute

    def counted(self, fig):
        count["n"] += 1
        return execute(self, fig)

    monkeypatch.setattr(ConstrainedLayoutEngine, "execute", counted)
    return count


@pytest.fixture(autouse=True)
def one_worker(monkeypatch):
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", "1")  # fork or not, as pool_context says
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")  # the PDFs' dates: bytes comparable
    monkeypatch.setenv("WPTSKIN_CACHE", "0")  # each figure drawn (kept ones: tests below)


@pytest.fixture(scope="module")
def worker():
    """One renderer with its worker process for the tests that need no special set-up."""
    with FigureRenderer(workers=1) as renderer:
        yield renderer


@pytest.mark.parametrize("make", FIGURES)
def test_worker_png_is_the_same_bytes_as_in_this_process(make, worker):
    pending = worker.submit(make())
    assert pending.in_worker and worker.workers == 1
    rendering = pending.result()
    assert rendering.png.startswith(b"\x89PNG\r\n\x1a\n")
    assert rendering.png == png(make(), HTML_DPI)


@pytest.mark.parametrize("make", FIGURES)
def test_frozen_layout_draws_the_pdf_geometry_of_a_fresh_layout(make, layouts_run, worker):
    # In one process: the PNG, then the PDF laying the figure out again as the PNG did.
    here = make()
    png(here)
    expected = pdf_page(here)
    expected_positions = positions(here)
    # The worker's PNG and layout; this process draws the PDF without laying out.
    rendering = worker.submit(there := make()).result()
    assert (rendering.layout is None) == (there.get_layout_engine() is None)
    layouts_run["n"] = 0
    page = pdf_page(there, rendering.layout)
    assert layouts_run["n"] == 0  # no layout ran here, whether frozen or not needed
    # Same placement to 1e-9 of the figure (in fact to the bit) and the same page.
    np.testing.assert_allclose(positions(there), expected_positions, rtol=0, atol=1e-9)
    assert page == expected
    assert type(there.get_layout_engine()) is type(here.get_layout_engine())  # restored


def test_the_pdf_reuses_the_png_layout(layouts_run):
    # Constrained layout measures text at the figure's dpi: laid out at the PDF's 72 dpi
    # the figure would be placed differently from its PNG at 110, by less than 1 % of
    # its size (the render module's note). The PDF uses the PNG's placement instead, so
    # that each figure is laid out once.
    at_110, at_72 = lay_out(decorated(), HTML_DPI), lay_out(decorated(), PDF_DPI)
    shift = np.abs(np.array(at_72.axes) - np.array(at_110.axes))
    assert 1e-4 < shift.max() < 0.01
    drawn = decorated()
    png(drawn)
    handed_over = placement(drawn)
    layouts_run["n"] = 0
    # The same page from the placement handed over (the worker's way), from the figure's
    # own last PNG, and from a figure never drawn (laid out as its PNG would be).
    page = pdf_page(decorated(), handed_over)
    assert layouts_run["n"] == 0
    assert pdf_page(drawn) == page
    assert layouts_run["n"] == 0
    assert pdf_page(decorated()) == page
    assert layouts_run["n"] == 1


def test_warnings_in_the_worker_reach_the_caller(worker):
    def squeezed():
        fig = Figure(figsize=(0.6, 0.5), layout="constrained")
        ax = fig.add_subplot()
        ax.set_title("a title far too long for so small a figure")
        ax.set_ylabel("and a long label too")
        return fig

    with pytest.warns(UserWarning, match="constrained_layout not applied"):
        png(squeezed())
    pending = worker.submit(squeezed())
    assert pending.in_worker
    with pytest.warns(UserWarning, match="constrained_layout not applied"):
        pending.result()


def test_a_figure_is_rendered_once_and_kept_for_later(worker):
    figure = plain()
    first = worker.submit(figure)
    assert worker.submit(figure) is first
    data = first.result().png
    assert first.done() and first.result().png is data


# --- fallbacks to this process -------------------------------------------------------------

def test_no_worker_when_the_environment_says_zero(monkeypatch):
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", "0")
    with FigureRenderer() as renderer:
        pending = renderer.submit(plain())
        assert not pending.in_worker and pending.done() and renderer.workers == 0
        assert pending.result().png == png(plain())
        assert pending.result().layout == lay_out(plain())


def test_a_figure_that_cannot_be_pickled_is_rendered_here():
    figure = plain()
    figure.unpicklable = lambda: None  # a local function: pickle refuses it
    with pytest.raises((pickle.PicklingError, AttributeError, TypeError)):
        pickle.dumps(figure)
    with FigureRenderer() as renderer:
        pending = renderer.submit(figure)
        assert not pending.in_worker
        assert pending.result().png == png(plain())


def test_a_pool_that_cannot_start_renders_here(monkeypatch):
    def no_pool(*args, **kwargs):
        raise OSError("no semaphores here")

    monkeypatch.setattr(figure_worker, "ProcessPoolExecutor", no_pool)
    with FigureRenderer() as renderer:
        assert renderer.workers == 0
        pending = renderer.submit(plain())
        assert not pending.in_worker and pending.result().png == png(plain())


class RebuiltAsError:
    """Pickles, but unpickling it raises (``int("...")``): a task the worker fails."""

    def __reduce__(self):
        return (int, ("not rebuilt in the worker",))


def test_a_worker_failure_renders_here(worker):
    figure = plain()
    figure.poison = RebuiltAsError()
    pending = worker.submit(figure)
    assert pending.in_worker
    rendering = pending.result()  # the worker raised ValueError; rendered here instead
    assert rendering.png == png(plain()) and rendering.layout == lay_out(plain())
    assert worker.workers == 1  # and the worker is still there for the next figures
    assert worker.submit(plain()).result().layout is not None


def test_a_closed_renderer_renders_here():
    renderer = FigureRenderer()
    renderer.close()
    pending = renderer.submit(plain())
    assert not pending.in_worker and pending.result().png == png(plain())


def test_a_figure_that_cannot_be_drawn_raises_at_its_result(monkeypatch):
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", "0")
    figure = plain()

    def failing(*args, **kwargs):
        raise OSError("no renderer")

    monkeypatch.setattr(figure, "savefig", failing)
    with FigureRenderer() as renderer:
        pending = renderer.submit(figure)
        with pytest.raises(OSError, match="no renderer"):
            pending.result()


def test_one_worker_by_default_if_it_forks_on_two_cores(monkeypatch):
    monkeypatch.delenv("WPTSKIN_RENDER_WORKERS")
    monkeypatch.setattr(figure_worker, "_forks", lambda: True)
    monkeypatch.setattr(figure_worker, "_cores", lambda: 2)
    assert render_workers() == 1
    monkeypatch.setattr(figure_worker, "_cores", lambda: 1)
    assert render_workers() == 0
    monkeypatch.setattr(figure_worker, "_cores", lambda: 2)
    monkeypatch.setattr(figure_worker, "_forks", lambda: False)  # a thread runs: no fork
    assert render_workers() == 0
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", " 1 ")
    assert render_workers() == 1


@pytest.mark.parametrize("value", ["-1", "two", "1.5"])
def test_bad_worker_counts_are_refused(monkeypatch, value):
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", value)
    with pytest.raises(InputError, match=r"^`WPTSKIN_RENDER_WORKERS` must be a whole number "
                                         r"of at least 0; got '.*'\.$"):
        FigureRenderer()
    with pytest.raises(InputError, match="`workers` must be a whole number"):
        render_workers(-2)
    assert render_workers(0) == 0


# --- the report's files ----------------------------------------------------------------------

def report(figures):
    return Document("Render test", subtitle="worker", sections=[
        Section("Figures", items=[FigureItem(f"figure {i}", figure=fig, caption="a caption")
                                  for i, fig in enumerate(figures)]),
        Section("Text", items=[TextItem("Some text between the figures.")]),
    ], provenance={"wptskin": "test"})


def files(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_write_report_files_are_the_same_with_and_without_the_worker(tmp_path, monkeypatch,
                                                                     layouts_run, worker):
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", "0")
    write_report(report([make() for make in FIGURES]), tmp_path / "here")
    assert layouts_run["n"] > 0
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", "1")
    write_report(report([make() for make in FIGURES]), tmp_path / "shared")  # some taken back
    with monkeypatch.context() as m:  # the worker alone
        m.setattr(FigureRenderer, "take_back_unstarted", lambda self: iter(()))
        layouts_run["n"] = 0
        write_report(report([make() for make in FIGURES]), tmp_path / "worker")
        assert layouts_run["n"] == 0  # the PNGs and layouts came from the worker
    # figures submitted early, to a renderer the caller keeps
    figures = [make() for make in FIGURES]
    pending = [worker.submit(fig) for fig in figures]
    write_report(report(figures), tmp_path / "early", renderer=worker)
    assert all(p.in_worker and p.done() for p in pending)
    assert files(tmp_path / "here") == files(tmp_path / "worker") == files(tmp_path / "early")
    assert files(tmp_path / "shared") == files(tmp_path / "here")
    assert len(files(tmp_path / "here")) == 2
    # with renderings kept on disk: drawn here and kept, then read back, the same files;
    # and read back with the worker drawing the PDF from them
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", "0")
    monkeypatch.setenv("WPTSKIN_CACHE", "1")
    monkeypatch.setenv("WPTSKIN_CACHE_DIR", str(tmp_path / "cache"))
    for run in ("kept", "read"):
        layouts_run["n"] = 0
        write_report(report([make() for make in FIGURES]), tmp_path / run)
        assert (layouts_run["n"] == 0) == (run == "read")  # read back: nothing laid out
        assert files(tmp_path / run) == files(tmp_path / "here")
    monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", "1")
    write_report(report([make() for make in FIGURES]), tmp_path / "read by the worker")
    assert files(tmp_path / "read by the worker") == files(tmp_path / "here")


def streamed_document():
    """Two sections of figures and text, and a last one added after them (the report's
    assumptions), as the report's build makes them."""
    sections = [Section("Figures", items=[FigureItem("one", figure=plain(), caption="A."),
                                          TextItem("Text between."),
                                          FigureItem("two", figure=decorated())]),
                Section("More", items=[FigureItem("three", figure=unlaid())])]
    return Document("streamed", subtitle="a test", sections=sections,
                    provenance={"written": "now"})


LAST = Section("Assumptions", items=[TextItem("Last.")])


def pdf_drawn_here() -> bytes:
    """The streamed document's PDF drawn in this process: each PNG, then the PDF."""
    here = streamed_document()
    here.sections.append(LAST)
    for section in here.sections:
        for item in section.items:
            if isinstance(item, FigureItem):
                png(item.figure)
    expected = io.BytesIO()
    render_pdf(here, expected)
    return expected.getvalue()


def pdf_streamed(take_back: bool) -> tuple[bytes | None, list]:
    """The streamed document's PDF from the worker, fed a section at a time as the report
    does, the last section added after; ``take_back``: the figures not started yet are
    rendered here first. Returns the PDF and the figures taken back."""
    there = streamed_document()
    with FigureRenderer(workers=1) as renderer:
        renderer.start_pdf(there.title, there.subtitle)
        for section in there.sections:
            for item in section.items:
                if isinstance(item, FigureItem):
                    renderer.submit(item.figure)
            renderer.add_pdf_section(section)
        taken = list(renderer.take_back_unstarted()) if take_back else []
        there.sections.append(LAST)
        return renderer.finish_pdf(there), taken


def test_a_pdf_streamed_to_the_worker_is_the_pdf_drawn_here(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")  # the PDFs' dates: bytes comparable
    data, _ = pdf_streamed(take_back=False)
    assert data is not None and data.startswith(b"%PDF")
    assert data == pdf_drawn_here()
    assert b"/Count 4" in data  # the title page and a page per section


def test_a_pdf_streamed_with_kept_renderings_is_the_same(monkeypatch, tmp_path):
    """Figures drawn in an earlier run are read from the disk cache, not drawn again; the
    worker gets them for its PDF, which is the same bytes; their warnings come again."""
    monkeypatch.setenv("WPTSKIN_CACHE", "1")
    monkeypatch.setenv("WPTSKIN_CACHE_DIR", str(tmp_path / "cache"))
    expected = pdf_drawn_here()
    with FigureRenderer(workers=0) as here:  # drawn here, and kept
        for make in (plain, decorated, unlaid):
            here.submit(make()).result()
    with monkeypatch.context() as m:  # nothing is drawn again in either process
        m.setattr(figure_worker, "png", lambda *a: pytest.fail("drawn again"))
        data, taken = pdf_streamed(take_back=True)
    assert data == expected and taken == []
    squeezed = Figure(figsize=(0.6, 0.5), layout="constrained")
    squeezed.add_subplot().set_title("a title far too long for so small a figure")
    for _ in range(2):  # drawn (and warned), then read back (and warned again)
        with pytest.warns(UserWarning, match="constrained_layout not applied"):
            FigureRenderer(workers=0).submit(squeezed).result()


def test_a_pdf_stream_that_is_not_the_document_is_drawn_here(monkeypatch):
    document = streamed_document()
    with FigureRenderer(workers=1) as renderer:
        renderer.start_pdf(document.title, document.subtitle)
        renderer.add_pdf_section(document.sections[1])  # out of order
        assert renderer.finish_pdf(document) is None
        renderer.start_pdf(document.title, document.subtitle)
        renderer.add_pdf_section(document.sections[0])  # its figures never submitted
        assert renderer.finish_pdf(document) is None
    with FigureRenderer(workers=0) as renderer:  # no worker: nothing streamed
        renderer.start_pdf(document.title, document.subtitle)
        assert renderer.finish_pdf(document) is None


def test_figures_taken_back_from_the_worker_give_the_same_pdf(monkeypatch):
    # The caller renders the figures the worker has not started (as the report does
    # once its sections are done); the streamed PDF is the one drawn here all the same.
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    data, taken = pdf_streamed(take_back=True)  # at once: the worker is only starting
    assert taken  # at least the last figures were still waiting
    assert data == pdf_drawn_here()


def test_the_report_builds_with_one_blas_thread_beside_its_figure_worker(monkeypatch,
                                                                           tmp_path, kanada):
    """The figure worker draws on the other core: BLAS threads would only fight it."""
    from threadpoolctl import threadpool_info, threadpool_limits

    from wptskin.report import build

    seen = []

    def spy(*args, **kwargs):
        seen.append({lib["num_threads"] for lib in threadpool_info()
                     if lib["user_api"] == "blas"})
        raise SystemExit  # nothing more is needed of the build

    monkeypatch.setattr(build, "build_document", spy)
    with threadpool_limits(limits=2, user_api="blas"):
        for workers in ("1", "0"):
            monkeypatch.setenv("WPTSKIN_RENDER_WORKERS", workers)
            with pytest.raises(SystemExit):
                build.write_design_report(kanada, tmp_path / workers)
    assert seen[0] <= {1}
    assert seen[1] == {2} or not seen[1]  # no worker: the caller's threads


def test_the_report_builds_with_the_long_lived_objects_frozen(monkeypatch, tmp_path, kanada):
    """Frozen for gc during the build (its collections skip the imported modules), given
    back after, also when the build fails."""
    import gc

    from wptskin.report import build

    seen = []

    def spy(*args, **kwargs):
        seen.append(gc.get_freeze_count())
        raise SystemExit

    monkeypatch.setattr(build, "build_document", spy)
    before = gc.get_freeze_count()
    with pytest.raises(SystemExit):
        build.write_design_report(kanada, tmp_path / "frozen")
    assert seen[0] > before + 1000  # the modules' objects, at the least
    assert gc.get_freeze_count() == before == 0
