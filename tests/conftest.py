"""Fixtures shared by every test folder: the repository, the shipped designs, examples.

``kanada_path`` and ``kanada`` are the paper's design (``coil_designs/kanada2025.toml``)
and ``examples`` the folder of designs that are not the paper's; session-scoped, as a
Design is immutable. Folder conftests add their own (``tests/sweep``: grids and a serial
reference run).
"""

import io
import os
import sys
import tempfile
from pathlib import Path

import pytest

from wptskin.iotools import read_design

ROOT = Path(__file__).parents[1]

# The tests (and the commands they start) use a disk cache of their own, never the user's.
os.environ["WPTSKIN_CACHE_DIR"] = tempfile.mkdtemp(prefix="wptskin-test-cache-")


@pytest.fixture(scope="session")
def root() -> Path:
    """The repository's root folder."""
    return ROOT


@pytest.fixture(scope="session")
def kanada_path() -> Path:
    """The paper's design file."""
    return ROOT / "coil_designs" / "kanada2025.toml"


@pytest.fixture(scope="session")
def kanada(kanada_path):
    """The paper's design, read once."""
    return read_design(kanada_path)


@pytest.fixture(scope="session")
def kanada_link(kanada):
    """The paper's design's straight, free-space link, computed once."""
    from wptskin.link import Link

    return Link.from_design(kanada)


@pytest.fixture(scope="session")
def corpus(root):
    """``corpus(name)``: a file of ../shared/touchstone/corpus; skips the test if absent.

    The corpus (real VNA measurements) lies outside the project: a user's clone has none.
    """
    def find(name: str) -> Path:
        path = root.parent / "shared" / "touchstone" / "corpus" / name
        if not path.is_file():
            pytest.skip(f"corpus file {path} is absent")
        return path

    return find


@pytest.fixture(scope="session")
def examples() -> Path:
    """The folder of example designs that are not the paper's."""
    return ROOT / "coil_designs" / "examples"


@pytest.fixture()
def edited_design(tmp_path, kanada_path):
    """Write a design file with (old, new) text replacements; returns (path, text).

    ``edited_design(*edits, text=None)``: each ``old`` must occur (its first occurrence
    is replaced); ``text`` is the file to edit (default the paper's design).
    """
    def write(*edits, text=None):
        text = kanada_path.read_text(encoding="utf-8") if text is None else text
        for old, new in edits:
            assert old in text, old
            text = text.replace(old, new, 1)
        path = tmp_path / "design.toml"
        path.write_text(text, encoding="utf-8")
        return path, text

    return write


@pytest.fixture(scope="session")
def line_of():
    """``line_of(text, fragment)``: the 1-based number of the first line holding it."""
    def find(text, fragment):
        return next(i for i, line in enumerate(text.splitlines(), 1) if fragment in line)

    return find



class _Terminal(io.StringIO):
    """A text stream that says it is a terminal (progress bars show only on one)."""

    def isatty(self):
        return True


@pytest.fixture()
def terminal(monkeypatch):
    """``terminal()`` replaces ``sys.stderr`` by a new terminal-like stream and returns it.

    Call it in the test's body: pytest's output capture sets ``sys.stderr`` again between
    a fixture's set-up and the test.
    """
    def install():
        stream = _Terminal()
        monkeypatch.setattr(sys, "stderr", stream)
        return stream

    return install
