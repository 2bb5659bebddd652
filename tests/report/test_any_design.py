"""Reports of designs that are not the paper's: sized from the design, nothing of the paper.

Five example designs (coil_designs/examples) differ from the paper's in body length, unit
count (1 and 5), frequency (13.56 MHz), tuning (parallel RX), drive (no loop) and metal
(none, or motors only). Each report is built at a reduced resolution: the derived ranges
thinned out (so the derivation still decides the values), a 4-step gait and 20 random
draws of the fitting study.
"""

import dataclasses
import re

import pytest
from matplotlib.text import Text

from wptskin import studies
from wptskin.cli import main
from wptskin.design.specs import StudyOptions
from wptskin.iotools import read_design
from wptskin.report.build import build_document, write_design_report
from wptskin.report.document import FigureItem
from wptskin.report.html import render_html

DESIGNS = ["short_three_turn", "single_unit", "five_units", "hf_13mhz", "parallel_tuned"]

#: Strings only the paper (or a [reference]) can bring into a report.
PAPER = ["paper", "Kanada", "reference", "Fig. 3", "Fig. 6", "7.6 W", "3.6 W", "13.4",
         "2.5 uH", "1.5 ohm", "2.1 uH", "0.7 ohm", "2.5 µH", "2.1 µH"]


def reduced(design):
    """The design with its derived study ranges thinned out, for a fast report."""
    widths = studies.width_values(design)
    return dataclasses.replace(design, studies={
        "width": StudyOptions(values=widths[::3]),
        "distance": StudyOptions(values=studies.distance_values(design)[:2]),
        "bending": StudyOptions(values=studies.bending_values(design)[-1:]),
        "fitting": StudyOptions(settings={"draws": 20}),
        "gait": StudyOptions(settings={"steps": 4})})


@pytest.fixture(scope="module", params=DESIGNS)
def report(request, examples):
    design = read_design(examples / f"{request.param}.toml")
    document, outcomes = build_document(reduced(design), progress=False)
    return design, document, outcomes, render_html(document)


def test_every_section_completes(report):
    design, _, outcomes, _ = report
    assert {o.name: o.status for o in outcomes} == {o.name: "ok" for o in outcomes}
    assert len(outcomes) == 12


def test_no_paper_value_without_a_reference(report):
    design, document, _, html = report
    assert design.reference is None
    text = re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", html)
    text = re.sub(r"<[^>]+>", " ", text)
    drawn = [t.get_text() for s in document.sections for item in s.items
             if isinstance(item, FigureItem) for t in item.figure.findobj(Text)]
    assert len(drawn) > 100  # titles, labels and legends of every figure
    found = [s for s in PAPER if s in text or any(s in t for t in drawn)]
    assert found == []


def test_captions_describe_the_design(report):
    design, document, _, _ = report
    captions = " ".join(item.caption for s in document.sections if s.title in (
        "Distance", "Nearby objects") for item in s.items if hasattr(item, "caption"))
    assert captions
    assert ("drive loop" in captions) == (design.drive_loop is not None)
    assert f"{design.units[0].name}'s RX" in captions


def test_the_band_check_is_the_band_of_the_design_frequency(report):
    design, _, _, html = report
    expected = {6.78e6: "band 6.765-6.795 MHz", 13.56e6: "band 13.553-13.567 MHz"}
    assert expected[design.frequency] in html
    other = set(expected.values()) - {expected[design.frequency]}
    assert not any(band in html for band in other)


def test_the_studies_ran_over_the_designs_own_ranges(report):
    design, document, _, _ = report
    width = next(s for s in document.sections if s.title == "Coil width")
    table = next(i for i in width.items if hasattr(i, "rows"))
    expected = studies.width_values(design)[::3]
    assert list(table.columns[1:]) == [f"{100 * w:.3g} cm" for w in expected]
    assert "(pair_direct)" in table.title  # the paper's measure, named


def test_a_13_56_mhz_design_is_checked_across_13_553_13_567_mhz(examples):
    design = read_design(examples / "hf_13mhz.toml")
    assert design.frequency == 13.56e6
    document, _ = build_document(reduced(design), progress=False, sections=["summary"])
    table = next(i for i in document.sections[0].items if hasattr(i, "rows")
                 and i.title.startswith("Headline"))
    assert any("13.553-13.567 MHz" in row[0] for row in table.rows)


def test_a_section_that_cannot_run_says_why_and_the_rest_is_written(tmp_path, capsys, examples):
    source = (examples / "short_three_turn.toml").read_text()
    # an S of radius 20 cm needs 2 pi 20 = 126 cm of body: this one has 35 cm
    bad = tmp_path / "bad.toml"
    bad.write_text(source + '\n[studies.bending]\nvalues = ["20 cm"]\n'
                   '[studies.width]\nvalues = ["3 cm"]\n[studies.fitting]\nenabled = false\n'
                   '[studies.gait]\nenabled = false\n')
    out = tmp_path / "report"
    code = main(["report", str(bad), "-o", str(out), "--no-pdf", "--quiet",
                 "--sections", "summary,width,bending,fitting"])
    printed = capsys.readouterr().out
    assert code == 1
    assert "section 'bending' could not be computed: `radius` must be at most" in printed
    html = (out / "index.html").read_text()
    headings = re.findall(r"<h2[^>]*>(.*?)</h2>", html)
    assert headings[1:] == ["Summary", "Coil width", "Bending", "Serpentine fitting",
                            "Assumptions and calibration"]
    assert "This section could not be computed for this design: `radius` must be at" in html
    assert "Not run: the design file switches this study off ([studies.fitting]" in html
    assert "Traceback" not in html


def test_sections_and_skip_select(tmp_path, capsys, examples):
    out = tmp_path / "report"
    design = examples / "short_three_turn.toml"
    assert main(["report", str(design), "-o", str(out), "--no-pdf", "--quiet",
                 "--sections", "summary,coils,geometry", "--skip", "geometry",
                 "--verbose"]) == 0
    printed = capsys.readouterr().out
    assert re.search(r"summary\s+ok\s+\d+\.\d s", printed)
    assert "geometry" not in printed
    headings = re.findall(r"<h2[^>]*>(.*?)</h2>", (out / "index.html").read_text())
    assert headings[1:] == ["Summary", "Coils and link", "Assumptions and calibration"]


def test_unknown_section_names_are_one_clear_error(capsys, examples):
    code = main(["report", str(examples / "single_unit.toml"), "--sections", "summry"])
    assert code == 1
    assert ("`sections` must name sections among summary, geometry, coils"
            in capsys.readouterr().err)


def test_a_pdf_for_a_design_with_one_unit(tmp_path, examples):
    design = reduced(read_design(examples / "single_unit.toml"))
    paths, outcomes = write_design_report(design, tmp_path, progress=False,
                                          sections=["summary", "coils", "power"])
    assert [p.name for p in paths] == ["index.html", "report.pdf"]
    assert paths[1].read_bytes().startswith(b"%PDF")
    assert all(o.status == "ok" for o in outcomes)
