"""The layering of DESIGN.md: what imports what."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

# Collected at import time (one test per module), so not the ``root`` fixture.
PACKAGE = ROOT / "wptskin"

# The layers of DESIGN.md, from the bottom up: a module imports only its own layer and
# the layers below it. The physics folders (geometry, posture, em, circuit) are on SI
# floats and arrays and know nothing of one another but em's use of geometry.
LAYERS = ["leaves", "geometry", "posture", "em", "circuit", "design", "iotools", "link",
          "measure", "power", "sweep", "optimise", "studies", "report", "cli"]
PHYSICS = {"geometry": set(), "posture": set(), "em": {"geometry"}, "circuit": set()}
ALLOWED = {layer: ({"leaves"} | PHYSICS[layer]) if layer in PHYSICS else set(LAYERS[:k])
           for k, layer in enumerate(LAYERS)}
# The modules at the top of wptskin/ that every layer may use (runtime: cache, pools,
# progress bars).
LEAVES = {"units", "errors", "_validate", "constants", "_display", "runtime", "__init__"}


def layer_of(module: str) -> str:
    parts = module.split(".")[1:]
    if not parts or parts[0] in LEAVES:
        return "leaves"
    return parts[0]


def test_the_top_of_the_package_holds_at_most_eight_modules():
    top = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert len(top) <= 8, top
    assert {p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()
            } <= set(LAYERS) | {"runtime"}


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: p.name)
def test_no_module_is_over_600_lines(path):
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= 600, f"{path.relative_to(PACKAGE)}: {lines} lines"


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


def imported_names(path: Path):
    """Every wptskin module, and every name imported from one, as a dotted path."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names if a.name.startswith("wptskin"))
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("wptskin"):
            yield from (f"{node.module}.{a.name}" for a in node.names)


def _package(module: str) -> str:
    return module.rsplit(".", 1)[0]


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: p.name)
def test_no_module_imports_another_packages_private_module(path):
    """Private (``_name``) modules serve their own package; the top's serve every one."""
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    module = "wptskin." + ".".join(p for p in parts if p != "__init__")
    home = module if path.name == "__init__.py" else _package(module)
    for target in imported_names(path):
        names = target.split(".")
        for k, name in enumerate(names[2:], start=2):  # below a package of wptskin's
            if name.startswith("_"):
                owner = ".".join(names[:k])
                assert home == owner or home.startswith(owner + "."), (
                    f"{module} imports {target}, private to {owner}")


def test_import_wptskin_loads_neither_matplotlib_nor_skrf():
    code = ("import sys, wptskin, wptskin.geometry, wptskin.iotools, wptskin.em; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('matplotlib', 'skrf')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


def test_the_physics_loads_no_units_files_or_plots():
    """Importing and using em and geometry (on SI floats) loads none of pint, dask, skrf,
    matplotlib: units live at the edges."""
    code = ("import sys, wptskin, wptskin.em, wptskin.geometry, wptskin.circuit, "
            "wptskin.posture\n"
            "from wptskin.geometry import circular_loop\n"
            "from wptskin.em import self_inductance\n"
            "self_inductance(circular_loop(radius=0.01, wire_radius=5e-4), frequency=6.78e6)\n"
            "print(sorted({m.split('.')[0] for m in sys.modules} & "
            "{'pint', 'dask', 'skrf', 'matplotlib'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]"


@pytest.mark.parametrize("path", sorted(p for folder in PHYSICS
                                        for p in (PACKAGE / folder).rglob("*.py")),
                         ids=lambda p: f"{p.parent.name}/{p.name}")
def test_the_physics_folders_import_no_units(path):
    """Strings and quantities reach the physics only through the leaf validators
    (``wptskin._validate``), which convert them once, on entry."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                 [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
        for name in names:
            assert name.split(".")[0] != "pint" and not name.startswith("wptskin.units"), (
                f"{path.relative_to(PACKAGE)} imports {name}")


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
