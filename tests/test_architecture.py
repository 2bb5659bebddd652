"""The layering of DESIGN.md: what imports what."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

# Collected at import time (one test per module), so not the ``root`` fixture.
PACKAGE = ROOT / "wptskin"

# Each layer may import only the layers listed for it (and itself).
ALLOWED = {
    "leaves": set(),
    "geometry": {"leaves"},
    "em": {"leaves", "geometry"},
    "circuit": {"leaves"},
    "design": {"leaves", "geometry", "circuit"},
    "iotools": {"leaves", "geometry", "design", "circuit"},
    "posture": {"leaves"},
    "link": {"leaves", "geometry", "em", "circuit", "design"},
    "bending": {"leaves", "geometry", "em", "circuit", "design", "link", "posture"},
    "environment": {"leaves", "geometry", "em", "circuit", "design", "link"},
    "extract": {"leaves", "iotools", "circuit"},
    "ports": {"leaves", "link"},
    "power": {"leaves", "circuit", "design", "link"},
    "power_spice": {"leaves", "design", "iotools", "link", "power"},
    "power_gait": {"leaves", "bending", "design", "link", "power"},
    "calibrate": {"leaves", "design", "extract", "iotools", "link", "ports", "synthetic",
                  "bending"},
    "synthetic": {"leaves", "bending", "design", "iotools", "link", "ports"},
    "ingest": {"leaves", "extract", "iotools"},
    "report": {"leaves", "geometry", "em", "circuit", "design", "link", "posture",
               "bending", "extract", "studies", "ingest", "iotools", "ports", "synthetic",
               "power", "optimise", "units", "calibrate", "sweep"},
    "optimise": {"leaves", "bending", "design", "environment", "iotools", "link", "power",
                 "sweep"},
    "sweep": {"leaves", "design", "link", "iotools", "circuit", "geometry"},
    "studies": {"leaves", "bending", "design", "environment", "extract", "iotools", "ports",
                "synthetic", "power", "posture"},
    "cli": {"leaves", "em", "iotools", "report", "design", "link", "circuit", "posture",
            "bending", "environment", "calibrate", "extract", "ingest", "ports",
            "synthetic", "power", "power_gait", "power_spice", "sweep", "studies",
            "optimise"},
}
LEAVES = {"units", "errors", "_validate", "constants", "_display", "_progress", "_cache", "_pool",
          "__init__"}
# Modules that belong to another module's layer.
MEMBERS = {"specs": "design", "measures": "link", "geometry_fit": "calibrate"}


def layer_of(module: str) -> str:
    parts = module.split(".")[1:]
    if not parts or parts[0] in LEAVES:
        return "leaves"
    return MEMBERS.get(parts[0], parts[0])


def wptskin_imports(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith("wptskin"))
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("wptskin"):
            yield node.module


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: p.name)
def test_lower_layers_never_import_higher_ones(path):
    module = "wptskin." + ".".join(path.relative_to(PACKAGE).with_suffix("").parts)
    layer = layer_of(module)
    for target in wptskin_imports(path):
        other = layer_of(target)
        if other == layer or target == "wptskin":
            continue
        assert other in ALLOWED[layer], f"{module} ({layer}) imports {target} ({other})"


def test_import_wptskin_loads_neither_matplotlib_nor_skrf():
    code = ("import sys, wptskin, wptskin.geometry, wptskin.iotools, wptskin.em; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('matplotlib', 'skrf')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


HEAVY = ("pint", "dask", "scipy", "numba", "matplotlib", "skrf", "xarray", "jinja2", "tqdm")


def loaded_by(argv) -> list[str]:
    """The heavy packages a command loads, run in a fresh interpreter (stdout dropped)."""
    code = ("import io, sys, contextlib; from wptskin.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    try:\n"
            f"        main({argv!r})\n"
            "    except SystemExit:\n"
            "        pass\n"
            f"print(sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r})))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=PACKAGE.parent).stdout.strip().splitlines()[-1]
    return ast.literal_eval(out)  # a printed list of names


def test_commands_load_only_what_they_need(kanada_path):
    # --help parses nothing: no units, no numerics beyond numpy
    assert loaded_by(["--help"]) == []
    # check parses units (pint, which itself imports dask, jinja2 and scipy when they are
    # installed) but computes no field: no numba, plots, networks or datasets
    assert set(loaded_by(["check", str(kanada_path)])) <= {
        "pint", "dask", "jinja2", "scipy"}


def test_only_report_imports_matplotlib():
    for path in PACKAGE.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        if "import matplotlib" in text or "from matplotlib" in text:
            assert path.parent.name == "report", path
