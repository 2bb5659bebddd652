"""Run a netlist through ngspice in batch mode and read the vectors it computes.

:func:`run_ngspice` writes the netlist into a fresh temporary directory, inserts a
``.control`` block in front of its ``.end`` line and runs ``ngspice -b -n`` (batch mode,
without the user's ``.spiceinit``) on it as a subprocess with a timeout. The control block
is::

    .control
    set wr_singlescale      $ write the scale (time) once, not before every vector
    set wr_vecnames         $ first line: the names of the columns
    set numdgt=12           $ 12 significant digits instead of the default 8
    run
    wrdata results.txt <vector> <vector> ...
    quit
    .endc

so ``results.txt`` is an ASCII table whose first column is the scale of the analysis
(``time`` for ``.tran``) and whose next columns are the requested vectors, in order. It is
read with :func:`numpy.loadtxt`; the directory and everything in it are deleted when the
run ends, successfully or not.

ngspice returns exit status 0 even when an analysis aborts or a vector does not exist, so
the run is checked three ways: the exit status, the messages it prints (``Error ...``,
``... aborted``, ``Timestep too small``) and the table itself (it must exist and have one
column per vector plus the scale). Any failure raises :class:`~wptskin.errors.WptskinError`
with the last lines ngspice printed.

Analysis options (``.options``, ``.tran``, ...) belong to the netlist; this module adds none.
"""

from __future__ import annotations

import functools
import logging
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from wptskin.errors import InputError, WptskinError

__all__ = ["ngspice_available", "run_ngspice"]

_log = logging.getLogger(__name__)

#: Number of output lines of ngspice quoted in the message of a failed run.
TAIL_LINES = 20

_END = re.compile(r"^\s*\.end\s*$", re.IGNORECASE | re.MULTILINE)
_CONTROL = re.compile(r"^\s*\.control\b", re.IGNORECASE | re.MULTILINE)
# Messages of ngspice that mean the results are missing or incomplete although the exit
# status is 0 ("Error: no such vector", "doAnalyses: TRAN: Timestep too small",
# "run simulation(s) aborted").
_FAILURE = re.compile(r"^\s*error\b|aborted|timestep too small", re.IGNORECASE | re.MULTILINE)
_RESULTS = "results.txt"
_NETLIST = "circuit.cir"


@functools.cache
def ngspice_available() -> bool:
    """Whether an ``ngspice`` executable is on the ``PATH`` and runs.

    The answer (``shutil.which`` finds it and ``ngspice -v`` exits with status 0) is
    computed once per process and cached.

    Returns
    -------
    bool
        True if :func:`run_ngspice` can be used.
    """
    exe = shutil.which("ngspice")
    if exe is None:
        return False
    try:
        run = subprocess.run([exe, "-v"], capture_output=True, text=True, timeout=30,
                             check=False)
    except (OSError, subprocess.SubprocessError):
        return False
    return run.returncode == 0


def _tail(*texts: str, lines: int = TAIL_LINES) -> str:
    """The last ``lines`` non-empty lines of the concatenated ``texts``."""
    kept = [line for text in texts for line in text.splitlines() if line.strip()]
    return "\n".join(kept[-lines:])


def _control_block(vectors: list[str]) -> str:
    return "\n".join([
        ".control",
        "set wr_singlescale",
        "set wr_vecnames",
        "set numdgt=12",
        "run",
        f"wrdata {_RESULTS} " + " ".join(vectors),
        "quit",
        ".endc",
    ]) + "\n"


def _with_control(netlist: str, vectors: list[str]) -> str:
    """``netlist`` with the control block inserted before its last ``.end`` line."""
    control = _control_block(vectors)
    ends = list(_END.finditer(netlist))
    if not ends:
        return netlist.rstrip("\n") + "\n" + control + ".end\n"
    last = ends[-1]
    return netlist[:last.start()] + control + netlist[last.start():]


def run_ngspice(netlist: str, vectors: list[str], timeout: float = 300.0
                ) -> dict[str, np.ndarray]:
    r"""Simulate ``netlist`` with ngspice and return the requested vectors.

    Parameters
    ----------
    netlist : str
        A complete SPICE netlist: title line, elements, models, one analysis (for example
        ``.tran``) and ``.end``. It must not contain a ``.control`` block of its own.
    vectors : list of str
        ngspice vector names or expressions without spaces, for example ``"v(out)"``,
        ``"i(vsense1)"`` or ``"v(a,b)"``. Do not list the scale (``time``): it is always
        returned.
    timeout : float, optional
        Wall-clock limit of the run [s].

    Returns
    -------
    dict of str to numpy.ndarray
        The scale of the analysis under its ngspice name (``"time"`` [s] for a transient)
        and each requested vector under the name it was requested with, all 1-D float
        arrays of the same length, in SI units (V, A, ...).

    Raises
    ------
    InputError
        If ``vectors`` is empty or holds something other than a non-empty string without
        whitespace, if ``netlist`` has its own ``.control`` block or ``timeout`` is not
        positive.
    WptskinError
        If ngspice is not installed, fails, times out, reports an error or does not write
        every vector.

    Examples
    --------
    >>> net = "\n".join(["rc", "V1 in 0 DC 1", "R1 in out 1k", "C1 out 0 1n",
    ...                  ".tran 10n 5u uic", ".end"])
    >>> out = run_ngspice(net, ["v(out)"])  # doctest: +SKIP
    >>> float(out["v(out)"][-1])  # doctest: +SKIP
    0.99326...
    """
    if not isinstance(netlist, str) or not netlist.strip():
        raise InputError(f"`netlist` must be a non-empty string; got {netlist!r}.")
    if _CONTROL.search(netlist):
        raise InputError("`netlist` must not contain a .control block (run_ngspice adds "
                         "its own); got a netlist with '.control'.")
    if isinstance(vectors, str) or not vectors or not all(
            isinstance(v, str) and v and not re.search(r"\s", v) for v in vectors):
        raise InputError("`vectors` must be a non-empty list of vector names without "
                         f"whitespace; got {vectors!r}.")
    if not (isinstance(timeout, (int, float)) and np.isfinite(timeout) and timeout > 0):
        raise InputError(f"`timeout` must be a positive time in s; got {timeout!r}.")
    exe = shutil.which("ngspice")
    if exe is None:
        raise WptskinError("ngspice must be installed and on the PATH to simulate a "
                           "netlist; got no `ngspice` executable.")
    vectors = list(vectors)
    with tempfile.TemporaryDirectory(prefix="wptskin-ngspice-") as tmp:
        folder = Path(tmp)
        (folder / _NETLIST).write_text(_with_control(netlist, vectors), encoding="utf-8")
        try:
            run = subprocess.run([exe, "-b", "-n", _NETLIST], cwd=folder,
                                 capture_output=True, text=True, timeout=timeout,
                                 check=False)
        except subprocess.TimeoutExpired as exc:
            out = exc.stdout or ""
            err = exc.stderr or ""
            if isinstance(out, bytes):
                out = out.decode(errors="replace")
            if isinstance(err, bytes):
                err = err.decode(errors="replace")
            raise WptskinError(f"ngspice must finish within {timeout:g} s; it timed out. "
                               f"Last output:\n{_tail(out, err)}") from exc
        tail = _tail(run.stdout, run.stderr)
        if run.returncode != 0:
            raise WptskinError(f"ngspice must exit with status 0; got {run.returncode}. "
                               f"Last output:\n{tail}")
        failure = _FAILURE.search(run.stdout + "\n" + run.stderr)
        if failure is not None:
            raise WptskinError("ngspice must run without errors; it reported "
                               f"{failure.group(0).strip()!r}. Last output:\n{tail}")
        results = folder / _RESULTS
        if not results.exists():
            raise WptskinError("ngspice must write the requested vectors; it wrote no "
                               f"results. Last output:\n{tail}")
        lines = results.read_text(encoding="utf-8").splitlines()
    header = lines[0].split() if lines else []
    rows = [line for line in lines[1:] if line.strip()]
    if not rows:
        raise WptskinError("ngspice must write at least one point; got none. "
                           f"Last output:\n{tail}")
    data = np.loadtxt(rows, dtype=float, ndmin=2)
    _log.debug("ngspice wrote %d points of %s", data.shape[0], header)
    if len(header) != len(vectors) + 1 or data.shape[1] != len(vectors) + 1:
        raise WptskinError(f"ngspice must write {len(vectors) + 1} columns (the scale and "
                           f"{vectors}); got header {header} and {data.shape[1]} columns. "
                           f"Last output:\n{tail}")
    out = {header[0]: data[:, 0].copy()}
    for column, name in enumerate(vectors, start=1):
        out[name] = data[:, column].copy()
    return out
