"""Sphinx configuration of the wptskin documentation (built offline, warnings as errors).

Build: ``python -m sphinx -W --keep-going -b html docs docs/_build/html``.
"""

from __future__ import annotations

import os
import sys
import warnings

sys.path.insert(0, os.path.abspath(".."))

import wptskin  # noqa: E402

project = "wptskin"
author = "the wptskin developers"
copyright = "2026, the wptskin developers"  # noqa: A001
version = release = wptskin.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax shipped with the pages: equations render offline
    "sphinx.ext.viewcode",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
]

# Offline: no intersphinx, no remote images, MathJax copied into the build.
autosummary_generate = True
autosummary_ignore_module_all = False  # document what each module's __all__ lists
autosummary_imported_members = False
autodoc_default_options = {"members": True, "inherited-members": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# A package's page documents the names it re-exports from its modules (its __all__), so
# each such name has two pages (wptskin.link.LinkSummary, wptskin.link.summary.LinkSummary);
# an annotation autodoc cannot evaluate (a TYPE_CHECKING import) then finds both, and
# Sphinx links the first, which is right either way. Only that ambiguity is silenced.
suppress_warnings = ["ref.python"]

sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "ignore_pattern": r"_gallery\.py",  # shared set-up, not an example
    "download_all_examples": False,
    "remove_config_comments": True,
    "matplotlib_animations": False,
}

templates_path = ["_templates"]
exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py",
                    "auto_examples/*.zip", "auto_examples/*.json"]
html_theme = "alabaster"
html_static_path = ["_static"]
html_title = f"wptskin {release}"

warnings.filterwarnings("ignore", message="Matplotlib is currently using agg")


def _escape_bars(app, what, name, obj, options, lines):
    """Escape ``|`` in docstrings outside inline literals.

    The docstrings write magnitudes as plain text (``|Z21|^2``), which reStructuredText
    would read as substitution references.
    """
    for i, line in enumerate(lines):
        if "|" not in line or line.lstrip().startswith(("+-", "|=")):
            continue
        parts = line.split("``")
        lines[i] = "``".join(part.replace("|", r"\|") if k % 2 == 0 else part
                             for k, part in enumerate(parts))


def setup(app):
    """Register the docstring filter before numpydoc's."""
    app.connect("autodoc-process-docstring", _escape_bars, priority=100)
