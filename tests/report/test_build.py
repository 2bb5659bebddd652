"""The design report of the paper's design, built once (reduced): content, escaping, browser."""

import dataclasses
import importlib.util
import json
import os
import re
from pathlib import Path

import pytest

from wptskin.cli import main
from wptskin.design.specs import StudyOptions
from wptskin.iotools import read_design
from wptskin.report.build import assumptions, write_design_report

KANADA = Path(__file__).parents[2] / "coil_designs" / "kanada2025.toml"
_spec = importlib.util.spec_from_file_location(
    "document_tests", Path(__file__).with_name("test_document.py"))
_document_tests = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_document_tests)

SECTIONS = ["Summary", "Geometry and field", "Coils and link against the reference",
            "Coil width",
            "Distance", "Bending", "Nearby objects", "Serpentine fitting",
            "Coupling over a gait", "Measurements against the model", "Power budget",
            "Optimisation", "Assumptions and calibration"]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    design = read_design(KANADA)
    # every section at reduced resolution (the full-size report is benchmarks/
    # bench_report.py): three widths, two distances, one radius, 20 random segment sets, a
    # 4-step gait, an optimisation of 2 x 2 evaluations and a 4-sample front
    fewer = {"width": StudyOptions(values=(0.02, 0.04, 0.08)),
             "distance": StudyOptions(values=(0.005, 0.01)),
             "bending": StudyOptions(values=(0.06,)),
             "fitting": StudyOptions(settings={"draws": 20}),
             "gait": StudyOptions(settings={"steps": 4})}
    design = dataclasses.replace(design, studies=fewer, optimise=dataclasses.replace(
        design.optimise, maxiter=1, popsize=2, samples=4))
    evil = dataclasses.replace(design, name="kanada <script>alert(1)</script> & co")
    folder = tmp_path_factory.mktemp("report")
    paths, outcomes = write_design_report(evil, folder, progress=False)
    assert [o.status for o in outcomes] == ["ok"] * len(outcomes)
    return folder, paths, paths[0].read_text(encoding="utf-8")


def test_files_and_sections(report):
    folder, paths, html = report
    assert [p.name for p in paths] == ["index.html", "report.pdf"]
    assert sorted(p.name for p in folder.iterdir()) == ["index.html", "report.pdf"]
    assert paths[1].read_bytes().startswith(b"%PDF")
    headings = re.findall(r"<h2[^>]*>(.*?)</h2>", html)
    assert [h for h in headings if h in SECTIONS] == SECTIONS
    # figures: geometry, field, width, distance, bending, objects, fitting, gait, two
    # measurement overlays, the power waterfall, the optimiser's search and its front
    assert html.count('<img src="data:image/png;base64,') == 13


#: The numbers of the reduced report's tables and text blocks, recorded before issue 18's
#: move of the modules into one folder per layer (a move must not change them). Record
#: again, after a deliberate change of the model, with WPTSKIN_RECORD_REPORT=1.
NUMBERS = Path(__file__).parents[1] / "data" / "report_numbers_kanada.json"
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def report_numbers(html: str) -> list[list[str]]:
    """Each table's (but the provenance's) and each text block's numbers, as printed."""
    blocks = [b for b in re.findall(r"<table.*?</table>|<pre.*?</pre>", html, re.S)
              if not b.startswith('<table class="provenance"')]
    return [_NUMBER.findall(re.sub(r"<[^>]+>", " ", block)) for block in blocks]


def _close(printed: str, recorded: str) -> bool:
    """Equal, or one unit apart in the last printed digit (a rounding edge)."""
    if printed == recorded:
        return True
    digits = len(recorded.split(".")[1].split("e")[0].split("E")[0]) if "." in recorded else 0
    exponent = re.search(r"[eE]([-+]?\d+)", recorded)
    unit = 10.0 ** (-digits + (int(exponent[1]) if exponent else 0))
    return abs(float(printed) - float(recorded)) <= 1.0001 * unit


def test_the_report_numbers_are_those_recorded(report):
    _, _, html = report
    found = report_numbers(html)
    if os.environ.get("WPTSKIN_RECORD_REPORT") == "1":
        NUMBERS.write_text(json.dumps(found, indent=0) + "\n", encoding="utf-8")
        pytest.skip(f"recorded {NUMBERS}")
    recorded = json.loads(NUMBERS.read_text(encoding="utf-8"))
    assert [len(b) for b in found] == [len(b) for b in recorded]
    wrong = [(k, a, b) for k, (got, want) in enumerate(zip(found, recorded, strict=True))
             for a, b in zip(got, want, strict=True) if not _close(a, b)]
    assert wrong == [], f"(block, printed, recorded): {wrong[:10]}"


def test_user_strings_are_escaped_in_the_real_report(report):
    _, _, html = report
    assert "<script" not in html
    assert "kanada &lt;script&gt;alert(1)&lt;/script&gt; &amp; co" in html


def test_report_says_what_it_assumed_and_where_it_came_from(report):
    _, _, html = report
    text = KANADA.read_text()
    found = assumptions(text)
    assert len(found) >= 8 and all("ASSUMED" in a for a in found)
    assert found[0].split("ASSUMED")[1][:30].strip() in html.replace("\n", " ")
    assert read_design(KANADA).sha256 in html
    assert "SYNTHETIC DATA" in html  # the listed measurement files are synthetic
    assert "The reference (Kanada et al. 2025, IEEE RA-L (measured)) measured 7.6 W in" in html


def test_assumption_blocks_join_their_comment_lines():
    text = ("# Paper: a thing.\n# ASSUMED: first line\n# second line\nkey = 1  # ASSUMED x\n"
            "\n# not assumed\n")
    assert assumptions(text) == ["Paper: a thing. ASSUMED: first line second line "
                                 "ASSUMED x"]


@_document_tests.needs_chromium
def test_the_real_report_renders_in_chromium(report, tmp_path):
    _, paths, _ = report
    code, console, shot = _document_tests.chromium_screenshot(paths[0], tmp_path)
    assert code == 0 and console == []
    assert shot.read_bytes().startswith(_document_tests.PNG_SIGNATURE)


def test_cli_report_writes_to_reports_design_by_default(tmp_path, monkeypatch, capsys):
    import wptskin.report.build as build

    calls = []
    monkeypatch.setattr(build, "write_design_report", lambda design, folder, **kw: calls.append(
        (design.name, Path(folder), kw)) or ([Path(folder) / "index.html"], []))
    monkeypatch.chdir(tmp_path)
    assert main(["report", str(KANADA), "--no-pdf"]) == 0
    assert calls[0][1] == Path("reports") / "kanada2025" and calls[0][2]["pdf"] is False
    assert "wrote reports/kanada2025/index.html" in capsys.readouterr().out


def test_cli_study_runs_one_section(tmp_path, capsys):
    out = tmp_path / "power.png"
    assert main(["study", str(KANADA), "power", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.startswith("kanada2025: Power budget") and "DC supply" in text
    assert out.stat().st_size > 10_000
    assert main(["study", str(KANADA), "coils", "--json"]) == 0
    import json

    data = json.loads(capsys.readouterr().out)
    assert data["tables"][0]["columns"][1:] == ["TX model", "TX reference", "RX model",
                                                 "RX reference"]


def test_cli_study_names_are_the_report_sections():
    from wptskin.cli.parser import parser
    from wptskin.report.sections import SECTIONS

    commands = next(a for a in parser()._actions if getattr(a, "choices", None)
                    and "study" in a.choices)
    study = next(a for a in commands.choices["study"]._actions if a.dest == "study")
    assert list(study.choices) == list(SECTIONS)
