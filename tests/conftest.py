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
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from wptskin.iotools import read_design

ROOT = Path(__file__).parents[1]

# The tests (and the commands they start) use a disk cache of their own, never the user's.
os.environ["WPTSKIN_CACHE_DIR"] = tempfile.mkdtemp(prefix="wptskin-test-cache-")


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "optional: reads files outside the repository (../shared) and skips when "
        "they are absent; every such test repeats a required one (deselect: -m 'not optional')")


def pytest_collection_modifyitems(items):
    """Every test that uses the ``corpus`` fixture is marked ``optional``."""
    for item in items:
        if "corpus" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.optional)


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
def shipped_measurement(root) -> Path:
    """The real VNA measurement shipped in ``measurements/`` (Apache-2.0, its README).

    wpt-tools' two-port of a WPT coil pair, 1-15 MHz, 1001 points; the same file as the
    corpus's ``wpt-tools_sample.s2p`` (tests/measure/test_extract.py checks its sha256).
    """
    return root / "measurements" / "wpt-tools_sample.s2p"


@pytest.fixture(scope="session")
def corpus(root):
    """``corpus(name)``: a file of ../shared/touchstone/corpus; skips the test if absent.

    OPTIONAL tests only. The corpus (real VNA measurements, some GPL, which must not be
    copied into the project) lies outside the repository, so a user's clone has none:
    each test that reads it repeats, in addition, a required test on files inside the
    repository (``shipped_measurement``) or written by the test (``inductor_sweep``).
    """
    def find(name: str) -> Path:
        path = root.parent / "shared" / "touchstone" / "corpus" / name
        if not path.is_file():
            pytest.skip(f"optional: corpus file {path} is absent")
        return path

    return find


@dataclass(frozen=True)
class OnePortFile:
    """A one-port Touchstone file written by a test, and what it holds.

    ``frequency`` (F,) [Hz]; ``s`` (F,) complex, the S11 the file's text holds (at 50
    ohm); ``z`` (F,) [ohm] the model's impedance before any artefact; ``model(f)`` the
    model's Z at any frequency [ohm]; ``artefact`` (F,) bool, the points whose S was
    scaled above |S| = 1 (a calibration artefact); ``parameters`` the model's
    (``inductance`` [H], ``resistance`` [ohm], ``capacitance`` [F]).
    """

    path: Path
    frequency: np.ndarray
    s: np.ndarray
    z: np.ndarray
    model: object
    artefact: np.ndarray
    parameters: dict


#: The wound inductor of the NanoVNA file of the corpus (about 2.8 uH, Q about 136 at
#: 1 MHz, self-resonance about 54 MHz), as a model: R + j omega L in parallel with C.
INDUCTOR = {"inductance": 2.8e-6, "resistance": 2 * np.pi * 1e6 * 2.8e-6 / 136,
            "capacitance": 1 / ((2 * np.pi * 54e6) ** 2 * 2.8e-6)}


def inductor_impedance(frequency, inductance, resistance, capacitance):
    """Z [ohm] of (R + j omega L) in parallel with C, at ``frequency`` [Hz]."""
    w = 2 * np.pi * np.asarray(frequency, dtype=float)
    series = resistance + 1j * w * inductance
    return series / (1 + 1j * w * capacitance * series)


def write_one_port(path, frequency, s, style: str) -> Path:
    """Write S11 as a NanoVNA does: style ``"hz_ri"`` (``# HZ S RI R 50``, NanoVNA's own
    export) or ``"mhz_ma_indented"`` (``# MHz S MA R 50``, leading spaces, NanoVNA-Qt's);
    values with 17 significant digits (repr), so the file holds ``s`` to rounding."""
    if style == "hz_ri":
        lines = ["# HZ S RI R 50"]
        lines += [f"{float(f)!r} {float(v.real)!r} {float(v.imag)!r}"
                  for f, v in zip(frequency, s, strict=True)]
    elif style == "mhz_ma_indented":
        lines = ["# MHz S MA R 50", "!   freq        S11       "]
        lines += [f"  {float(f) / 1e6!r}  {float(abs(v))!r}  {float(np.degrees(np.angle(v)))!r}"
                  for f, v in zip(frequency, s, strict=True)]
    else:
        raise ValueError(style)
    path = Path(path)
    path.write_text("\n".join(lines) + "\n", encoding="ascii")
    return path


@pytest.fixture(scope="session")
def nanovna():
    """For tests that write NanoVNA-style files: ``write(path, frequency, s, style)``
    (:func:`write_one_port`), the inductor model's ``impedance(frequency)`` [ohm] and its
    ``parameters`` (:data:`INDUCTOR`)."""
    return SimpleNamespace(write=write_one_port, parameters=dict(INDUCTOR),
                           impedance=lambda f: inductor_impedance(f, **INDUCTOR))


@pytest.fixture()
def inductor_sweep(tmp_path) -> OnePortFile:
    """A NanoVNA-style S11 of a wound inductor written from :data:`INDUCTOR`.

    50 kHz-100 MHz, 1010 points, ``# HZ S RI R 50``, as the corpus's GPL file
    ``ferrite-cores_inductor-sweep.s1p`` (which cannot be copied into the project); below
    300 kHz (3 points) S is scaled by 1.006, a calibration artefact that puts |S11| above 1
    and Re Z below 0, as in that file.
    """
    freq = np.linspace(50e3, 100e6, 1010)
    z = inductor_impedance(freq, **INDUCTOR)
    artefact = freq < 300e3
    s = (z - 50) / (z + 50) * np.where(artefact, 1.006, 1.0)
    path = write_one_port(tmp_path / "inductor-sweep.s1p", freq, s, "hz_ri")
    return OnePortFile(path=path, frequency=freq, s=s, z=z, artefact=artefact,
                       model=lambda f: inductor_impedance(f, **INDUCTOR),
                       parameters=dict(INDUCTOR))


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


@pytest.fixture()
def make_read_only():
    """``make_read_only(folder)`` makes a folder and all in it unwritable, even for root.

    Not root: ``chmod a-w``. Root writes through permissions, so its folder gets the
    immutable attribute (``chattr +i``), which binds root too; returns False where that
    is not possible (no chattr, or no CAP_LINUX_IMMUTABLE): the test then skips. Every
    folder is made writable again at teardown, so that tmp_path can be removed.
    """
    import shutil
    import subprocess

    done = []

    def apply(folder: Path) -> bool:
        paths = [folder, *folder.rglob("*")]
        if os.geteuid() != 0:
            for path in paths:
                path.chmod(path.stat().st_mode & ~0o222)
            done.append(("chmod", paths))
            return True
        chattr = shutil.which("chattr")
        if chattr is None or subprocess.run([chattr, "-R", "+i", str(folder)],
                                            capture_output=True).returncode != 0:
            return False
        done.append(("chattr", folder))
        return os.access(folder, os.W_OK) is False

    yield apply
    for kind, what in reversed(done):
        if kind == "chattr":
            subprocess.run(["chattr", "-R", "-i", str(what)], check=True)
        else:
            for path in what:
                path.chmod(path.stat().st_mode | 0o200)
