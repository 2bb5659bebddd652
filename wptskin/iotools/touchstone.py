"""Read Touchstone files (VNA measurements) into a checked :class:`Measurement`.

scikit-rf's :class:`skrf.io.touchstone.Touchstone` parser does the parsing; this module
checks the file before and around it, because the parser reads some malformed files
silently wrong (a decreasing frequency in a v1 2-port file starts "noise data"; v1 Y
files are scaled with the wrong power of the reference resistance) and fails on others
with messages that name neither the file nor the line. Every fault found is a
:class:`~wptskin.errors.FileFormatError` carrying the path and the 1-based line.

Conventions implemented (IBIS Touchstone File Format Specification 1.1 and 2.0):

- Version 1.x: the option line ``# <unit> <parameter> <format> R <n>`` has defaults
  ``GHz S MA R 50``. Z and Y data are *normalised*: the file holds ``z = Z / R`` and
  ``y = Y * R`` (that is, Y normalised to 1/R; Touchstone 1.1, "Option Line", and 2.0,
  "Version 1.0 compatibility"). Hence ``Z = R z`` and ``Y = y / R``.
- Version 2.x: Z and Y data are in ohms and siemens, not normalised; ``[Reference]``
  gives one reference impedance per port.
- A 2-port v1 point is ``f N11 N21 N12 N22``; other port counts are row-major.
- H and G parameter files are refused.

``skrf`` is imported inside :func:`read_touchstone` only, so that ``import wptskin``
stays free of it.
"""

from __future__ import annotations

import io
import math
import re
import warnings as _warnings
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from wptskin._display import Display
from wptskin.errors import FileFormatError, InputError, WptskinWarning

__all__ = ["Measurement", "read_touchstone"]

#: Largest relative reciprocity error |Sij - Sji| / max(|Sij|, |Sji|) that passes silently.
RECIPROCITY_TOLERANCE = 1e-6
#: Largest singular value of S above 1 that passes silently.
PASSIVITY_TOLERANCE = 1e-9

_UNITS = {"hz": 1.0, "khz": 1e3, "mhz": 1e6, "ghz": 1e9}
_PARAMETERS = ("s", "y", "z", "h", "g")
_FORMATS = ("ri", "ma", "db")
_EXTENSION = re.compile(r"\.([sSyYzZhHgG])(\d+)[pP]$")


@dataclass(frozen=True, eq=False, repr=False, kw_only=True)
class Measurement(Display):
    """A Touchstone measurement, checked and loaded.

    Attributes
    ----------
    network : skrf.Network
        The loaded network; S normalised to the file's reference impedance(s)
        (``network.z0``, one per port and frequency).
    path : pathlib.Path
        The file read.
    version : str
        ``"1.x"`` for a version 1 file, else the ``[Version]`` value (``"2.0"``, ``"2.1"``).
    comments : tuple of str
        The file's comment lines, without the leading ``!``.
    frequency : numpy.ndarray, shape (F,)
        The network's frequencies [Hz].
    warnings : tuple of str
        The text of every warning raised while reading.
    """

    network: Any
    path: Path
    version: str
    comments: tuple[str, ...]
    frequency: np.ndarray
    warnings: tuple[str, ...]


@dataclass(kw_only=True)
class _Scan:
    """What the pre-scan learnt about the file."""

    version: str
    n_ports: int
    parameter: str
    resistance: float
    comments: list[str]
    notes: list[str]
    text: str


def _fail(path: Path, message: str, line: int | None = None) -> FileFormatError:
    return FileFormatError(message, path=path, line=line)


def _decode(path: Path, raw: bytes) -> str:
    """Decode ``raw`` as ASCII/UTF-8/Latin-1 text, or raise."""
    if not raw.strip():
        raise _fail(path, "the file must contain a Touchstone network; got an empty file.")
    nul = raw.find(b"\x00")
    if nul >= 0:
        line = raw.count(b"\n", 0, nul) + 1
        raise _fail(path, f"the file must be text; got binary data (a NUL byte at offset {nul}).",
                    line)
    controls = sum(1 for b in raw if b < 32 and b not in (9, 10, 12, 13))
    if controls > 0.1 * len(raw):
        raise _fail(path, f"the file must be text; got binary data ({controls} control bytes "
                    f"in {len(raw)}).")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        # Latin-1 decodes any byte; a C1 control byte (0x80-0x9F) means another encoding
        # (cp1252 quotes, UTF-16, ...), which would be silently misread.
        c1 = next((i for i, b in enumerate(raw) if 0x80 <= b <= 0x9F), None)
        if c1 is not None:
            line = raw.count(b"\n", 0, c1) + 1
            raise _fail(path, "the file must be encoded in ASCII, UTF-8 or Latin-1; got byte "
                        f"0x{raw[c1]:02X} at offset {c1}.", line) from None
        text = raw.decode("latin-1")
    for number, line_text in enumerate(text.splitlines(), start=1):
        bad = next((c for c in line_text if ord(c) < 32 and c not in "\t\f\r"), None)
        if bad is not None:
            raise _fail(path, f"the file must be text; got control character {bad!r}.", number)
    return text


def _numbers(path: Path, number: int, text: str) -> list[float]:
    values = []
    for token in text.split():
        try:
            value = float(token)
        except ValueError:
            raise _fail(path, f"data values must be numbers; got {token!r}.", number) from None
        if not math.isfinite(value):
            raise _fail(path, f"data values must be finite numbers; got {token!r}.", number)
        values.append(value)
    return values


def _option_line(path: Path, number: int, text: str) -> tuple[str, str, float, str]:
    """Parse ``# <unit> <parameter> <format> R <n>`` (defaults GHz S MA R 50)."""
    unit, parameter, fmt, resistance = "ghz", "s", "ma", 50.0
    tokens = text.lstrip()[1:].split("!")[0].lower().split()
    i = 0
    while i < len(tokens):
        token = tokens[i]
        if token in _UNITS:
            unit = token
        elif token in _PARAMETERS:
            parameter = token
        elif token in _FORMATS:
            fmt = token
        elif token == "r" and i + 1 < len(tokens):
            i += 1
            try:
                resistance = float(tokens[i])
            except ValueError:
                raise _fail(path, "the reference resistance after `R` must be a number; "
                            f"got {tokens[i]!r}.", number) from None
            if not (math.isfinite(resistance) and resistance > 0):
                raise _fail(path, "the reference resistance must be positive [ohm]; "
                            f"got {tokens[i]!r}.", number)
        else:
            raise _fail(path, "the option line must read `# <Hz|kHz|MHz|GHz> <S|Y|Z|H|G> "
                        f"<RI|MA|DB> R <ohm>`; got {token!r}.", number)
        i += 1
    return unit, parameter, resistance, fmt


def _one_option_line(path, number, text, previous):
    """Parse the option line, refusing a second one.

    The specification says to ignore later option lines, but scikit-rf lets them override
    the first, so a file with two is ambiguous.
    """
    if previous is not None:
        raise _fail(path, "the file must have exactly one option line (`#`); got a second.",
                    number)
    return _option_line(path, number, text)


def _points(path, lines, per_point, n_ports, version, ext_ports):
    """Group data lines into frequency points and check them.

    ``lines`` is a list of (line number, values). Returns (frequencies, noise note or None).
    """
    freqs: list[float] = []
    i = 0
    while i < len(lines):
        start, values = lines[i]
        f = values[0]
        if f < 0:
            raise _fail(path, f"frequencies must be non-negative; got {f!r}.", start)
        if freqs and f <= freqs[-1]:
            rest = lines[i:]
            noise = (n_ports == 2 and version == "1.x" and f < freqs[-1]
                     and all(len(v) == 5 for _, v in rest)
                     and all(b[1][0] > a[1][0] for a, b in zip(rest, rest[1:], strict=False)))
            if noise:
                return freqs, (f"noise parameters: {len(rest)} points from line {start} "
                               "were not loaded (only S data is read).")
            word = "duplicate" if f == freqs[-1] else "decreasing"
            raise _fail(path, "frequencies must be strictly increasing; got "
                        f"{word} {values[0]!r} after {freqs[-1]!r}.", start)
        count = 0
        j = i
        while j < len(lines) and count < per_point:
            count += len(lines[j][1])
            j += 1
        if count != per_point:
            width = len(values)
            others = [m for m in range(1, 100) if 1 + 2 * m * m == width and m != n_ports]
            if not freqs and others and all(len(v) == width for _, v in lines):
                raise _fail(path, f"the port count must match the {ext_ports}; got "
                            f"{n_ports} ports there but {others[0]} in the data "
                            f"({width} values per point).", start)
            raise _fail(path, f"a {n_ports}-port frequency point must have {per_point} values "
                        f"(frequency and {per_point - 1} numbers); got {count}.", start)
        freqs.append(f)
        i = j
    return freqs, None


def _scan(path: Path, text: str) -> _Scan:
    """Check the structure of a Touchstone file without scikit-rf."""
    comments: list[str] = []
    notes: list[str] = []
    content: list[tuple[int, str]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped.startswith("!"):
            comments.append(stripped[1:].strip())
            continue
        stripped = stripped.split("!")[0].strip()
        if stripped:
            content.append((number, stripped))
    if not content:
        raise _fail(path, "the file must contain a Touchstone network; got only comments.")

    match = _EXTENSION.search(path.name)
    ext_ports = int(match.group(2)) if match else None
    first_number, first = content[0]
    is_v2 = first.lower().startswith("[version]")

    if not is_v2:
        if ext_ports is None:
            raise _fail(path, "a Touchstone 1.x file name must end in `.sNp` (N ports); "
                        f"got {path.name!r}.")
        if ext_ports < 1:
            raise _fail(path, f"the extension must name at least one port; got {path.name!r}.")
        version, n_ports = "1.x", ext_ports
        option = None
        data: list[tuple[int, list[float]]] = []
        for number, stripped in content:
            if stripped.startswith("#"):
                option = _one_option_line(path, number, stripped, option)
                continue
            if stripped.startswith("["):
                raise _fail(path, "a Touchstone 1.x file must not contain keywords; got "
                            f"{stripped.split(']')[0]}].", number)
            if option is None:
                raise _fail(path, "the option line (`# <unit> <parameter> <format> R <ohm>`) "
                            f"must come before the data; got data {stripped[:30]!r} first.",
                            number)
            data.append((number, _numbers(path, number, stripped)))
        if option is None:
            raise _fail(path, "a Touchstone 1.x file must have an option line "
                        "(`# <unit> <parameter> <format> R <ohm>`); got none.")
        _, parameter, resistance, _ = option
        per_point = 1 + 2 * n_ports * n_ports
        if not data:
            raise _fail(path, "the file must contain at least one frequency point; got none.")
        _, note = _points(path, data, per_point, n_ports, version,
                          f"extension {match.group(0)!r}")
        if note:
            notes.append(note)
    else:
        version = first.split("]", 1)[1].split()[0] if first.split("]", 1)[1].split() else ""
        if version not in ("2.0", "2.1"):
            raise _fail(path, f"`[Version]` must be 2.0 or 2.1; got {version!r}.", first_number)
        keys: dict[str, tuple[int, str]] = {}
        option = None
        reference: list[float] | None = None
        ref_line = None
        data = []
        section = "header"
        for number, stripped in content[1:]:
            low = stripped.lower()
            if section == "information":
                if low.startswith("[end information]"):
                    section = "header"
                continue
            if low.startswith("["):
                key, _, rest = low.partition("]")
                key = key + "]"
                keys[key] = (number, rest.strip())
                if key == "[begin information]":
                    section = "information"
                elif key == "[reference]":
                    reference, ref_line, section = [], number, "reference"
                    reference.extend(_numbers(path, number, rest))
                elif key == "[network data]":
                    section = "network"
                elif key == "[noise data]":
                    section = "noise"
                elif key == "[end]":
                    section = "end"
                else:
                    section = "header"
                continue
            if stripped.startswith("#"):
                option = _one_option_line(path, number, stripped, option)
                continue
            if section == "reference":
                reference.extend(_numbers(path, number, stripped))
            elif section == "network":
                data.append((number, _numbers(path, number, stripped)))
            elif section == "noise":
                continue
            else:
                raise _fail(path, "data must follow `[Network Data]`; got "
                            f"{stripped[:30]!r}.", number)
        if option is None:
            raise _fail(path, "a Touchstone 2.x file must have an option line "
                        "(`# <unit> <parameter> <format> R <ohm>`); got none.")
        _, parameter, resistance, _ = option
        if "[number of ports]" not in keys:
            raise _fail(path, "a Touchstone 2.x file must have `[Number of Ports]`; got none.")
        ports_line, ports_text = keys["[number of ports]"]
        try:
            n_ports = int(ports_text)
        except ValueError:
            n_ports = 0
        if n_ports < 1:
            raise _fail(path, "`[Number of Ports]` must be a positive integer; "
                        f"got {ports_text!r}.", ports_line)
        if ext_ports is not None and ext_ports != n_ports:
            raise _fail(path, f"`[Number of Ports]` must match the extension "
                        f"{match.group(0)!r} ({ext_ports} ports); got {n_ports}.", ports_line)
        if reference is not None and len(reference) != n_ports:
            raise _fail(path, f"`[Reference]` must give one impedance per port ({n_ports}); "
                        f"got {len(reference)}.", ref_line)
        if reference is not None and any(r <= 0 for r in reference):
            raise _fail(path, f"`[Reference]` impedances must be positive [ohm]; got "
                        f"{reference}.", ref_line)
        fmt_matrix = keys.get("[matrix format]", (0, "full"))[1] or "full"
        if fmt_matrix not in ("full", "lower", "upper"):
            raise _fail(path, "`[Matrix Format]` must be Full, Lower or Upper; got "
                        f"{fmt_matrix!r}.", keys["[matrix format]"][0])
        if n_ports == 2 and "[two-port data order]" not in keys:
            raise _fail(path, "a 2-port Touchstone 2.x file must have `[Two-Port Data Order]` "
                        "(12_21 or 21_12); got none.")
        if "[network data]" not in keys or not data:
            raise _fail(path, "a Touchstone 2.x file must have `[Network Data]` with at least "
                        "one frequency point; got none.")
        n_values = n_ports * n_ports if fmt_matrix == "full" else n_ports * (n_ports + 1) // 2
        freqs, _ = _points(path, data, 1 + 2 * n_values, n_ports, version,
                           "`[Number of Ports]`")
        if "[number of frequencies]" not in keys:
            raise _fail(path, "a Touchstone 2.x file must have `[Number of Frequencies]`; "
                        "got none.")
        nf_line, nf_text = keys["[number of frequencies]"]
        if nf_text != str(len(freqs)):
            raise _fail(path, "`[Number of Frequencies]` must match the data "
                        f"({len(freqs)} points); got {nf_text!r}.", nf_line)
        if "[noise data]" in keys:
            notes.append(f"noise parameters from line {keys['[noise data]'][0]} were not "
                         "loaded (only network data is read).")
    if parameter in ("h", "g"):
        raise _fail(path, f"the parameter must be S, Y or Z; got {parameter.upper()} "
                    "(hybrid parameters are not supported).")
    return _Scan(version=version, n_ports=n_ports, parameter=parameter, resistance=resistance,
                 comments=comments, notes=notes, text=text)


def _check_physics(network) -> list[str]:
    """Return warnings about non-passive or non-reciprocal S."""
    out = []
    s = network.s
    sigma = np.linalg.svd(s, compute_uv=False)[:, 0]
    k = int(np.argmax(sigma))
    if sigma[k] > 1 + PASSIVITY_TOLERANCE:
        n_bad = int(np.sum(sigma > 1 + PASSIVITY_TOLERANCE))
        out.append(f"S must be passive (largest singular value <= 1); got {sigma[k]:.6g} at "
                   f"{network.f[k]:.6g} Hz ({n_bad} of {len(sigma)} points above 1).")
    if s.shape[1] > 1:
        big = np.maximum(np.abs(s), np.abs(np.swapaxes(s, 1, 2)))
        diff = np.abs(s - np.swapaxes(s, 1, 2))
        with np.errstate(invalid="ignore", divide="ignore"):
            rel = np.where(big > 1e-12, diff / np.where(big > 0, big, 1), 0.0)
        idx = np.unravel_index(int(np.argmax(rel)), rel.shape)
        if rel[idx] > RECIPROCITY_TOLERANCE:
            i, j = sorted(idx[1:])
            out.append(f"S must be reciprocal (S{i + 1}{j + 1} = S{j + 1}{i + 1}); got a "
                       f"relative difference of {rel[idx]:.3g} at {network.f[idx[0]]:.6g} Hz.")
    return out


def read_touchstone(path: str | PathLike, *, max_bytes: int = 50_000_000) -> Measurement:
    r"""Read a Touchstone 1.x or 2.x file, checking it thoroughly.

    Parameters
    ----------
    path : str or path-like
        The ``.sNp`` (version 1 or 2) or ``.ts`` (version 2) file.
    max_bytes : int, optional
        Largest file size accepted [bytes].

    Returns
    -------
    Measurement
        The network (S normalised to the file's reference impedances), with the version,
        comments, frequencies [Hz] and warnings.

    Raises
    ------
    InputError
        If ``path`` is not an existing file or ``max_bytes`` is not a positive integer.
    FileFormatError
        If the file is empty, binary, in another encoding, too large, or not a valid
        Touchstone file (the message names the line and the fault).

    Warns
    -----
    WptskinWarning
        If S is slightly non-passive or non-reciprocal (the magnitude is given), or
        noise data were present and skipped.

    Notes
    -----
    Version 1 Z and Y data are normalised (``Z = R z``, ``Y = y / R``, Touchstone 1.1 and
    2.0 specifications); H and G files are refused.

    Examples
    --------
    A 100 ohm resistor written as normalised Z data (z = 100 / 50 = 2):

    >>> import pathlib, tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     p = pathlib.Path(folder) / "load.s1p"
    ...     _ = p.write_text("! a 100 ohm resistor\n# MHz Z RI R 50\n1 2 0\n2 2 0\n")
    ...     m = read_touchstone(p)
    >>> m.version, m.comments, m.frequency.tolist()
    ('1.x', ('a 100 ohm resistor',), [1000000.0, 2000000.0])
    >>> round(float(m.network.s[0, 0, 0].real), 6)  # (100 - 50) / (100 + 50)
    0.333333
    """
    path = Path(path)
    if not isinstance(max_bytes, int) or isinstance(max_bytes, bool) or max_bytes <= 0:
        raise InputError(f"`max_bytes` must be a positive integer; got {max_bytes!r}.")
    if not path.is_file():
        what = "a directory" if path.is_dir() else "no such file"
        raise InputError(f"`path` must be an existing Touchstone file; got {what}: "
                         f"'{path}'.")
    size = path.stat().st_size
    if size > max_bytes:
        raise _fail(path, f"the file size must be at most max_bytes = {max_bytes} bytes; "
                    f"got {size} bytes.")
    text = _decode(path, path.read_bytes())
    scan = _scan(path, text)

    import skrf
    from skrf.io.touchstone import Touchstone
    from skrf.network import s2y, y2s

    fid = io.StringIO(text)
    fid.name = path.name if _EXTENSION.search(path.name) else "file.ts"
    with _warnings.catch_warnings(record=True) as caught:
        _warnings.simplefilter("always")
        try:
            touchstone = Touchstone(fid)
        except Exception as err:  # the parser's own faults, with file context
            raise _fail(path, f"the file must be readable by scikit-rf's Touchstone parser; "
                        f"got {type(err).__name__}: {err}") from err
    notes = [str(w.message) for w in caught] + scan.notes
    s = np.array(touchstone.s, dtype=complex)
    z0 = np.array(touchstone.z0, dtype=complex)
    if scan.version == "1.x" and scan.parameter == "y":
        # skrf built s = y2s(y * R, R); the file holds y = Y * R, so Y = y / R.
        y_file = s2y(s, z0) / z0[:, :, None]
        s = y2s(y_file / z0[:, :, None], z0)
    network = skrf.Network(f=np.array(touchstone.f, dtype=float), s=s, z0=z0, f_unit="Hz",
                           name=path.stem)
    notes += _check_physics(network)
    for note in notes:
        _warnings.warn(f"{path}: {note}", WptskinWarning, stacklevel=2)
    return Measurement(network=network, path=path, version=scan.version,
                       comments=tuple(scan.comments), frequency=network.f.copy(),
                       warnings=tuple(notes))
