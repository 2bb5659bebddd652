"""The ``wptskin`` command: argument parsing and printing only.

:mod:`wptskin.cli.parser` holds the parser and every option; the commands are in
:mod:`~wptskin.cli.design_commands` (check, geometry, inductance, link, field),
:mod:`~wptskin.cli.study_commands` (posture, metal, budget, study, report),
:mod:`~wptskin.cli.measure_commands` (ingest, calibrate, synthesize) and
:mod:`~wptskin.cli.sweep_commands` (sweep, optimise, cache); the text and JSON of their
results come from :mod:`wptskin.report`.

Every output path is checked before a command computes (:mod:`wptskin.cli.outputs`).
Exit codes: 0 on success, 1 for a :class:`~wptskin.errors.WptskinError` or an operating
system's error (one line on stderr naming the path and the fault; ``--debug`` shows the
traceback), 2 for bad arguments, 130 when interrupted (Ctrl-C: "wptskin: interrupted";
every file is written through a temporary one, so none is left half-written).
"""

from __future__ import annotations

import atexit
import contextlib
import gc
import json
import os
import signal
import sys
import threading
import warnings

from wptskin.errors import WptskinError

__all__ = ["main", "entry", "terminal_safe", "os_error_line"]

#: Commands that compute no inductance (no kernels compiled ahead for them).
_NO_KERNELS = {"check", "geometry", "cache"}


def terminal_safe(text: str) -> str:
    r"""``text`` with its control characters shown as escapes, lines and tabs kept.

    A design's or a file's name may hold ANSI escapes that would otherwise recolour,
    move or clear the user's terminal; each such character is printed as its Python
    escape (``\x1b``).

    Examples
    --------
    >>> terminal_safe("unit \x1b[2J1\tok")
    'unit \\x1b[2J1\tok'
    """
    return "".join(c if c in "\n\t" or c.isprintable() else repr(c)[1:-1] for c in text)


def os_error_line(err: OSError) -> str:
    """One line for an operating system's error: the path(s), then the fault.

    Examples
    --------
    >>> os_error_line(PermissionError(13, "Permission denied", "out/a.nc"))
    "'out/a.nc': Permission denied"
    """
    names = [repr(os.fspath(n)) for n in (err.filename, err.filename2) if n is not None]
    fault = err.strerror or str(err) or type(err).__name__
    return ": ".join([" -> ".join(names), fault] if names else [fault])


def _one_line(message, category) -> str:
    """A warning as one line: ``wptskin: warning: ...`` (a deprecation says so)."""
    what = "deprecated" if issubclass(category, DeprecationWarning) else "warning"
    return f"wptskin: {what}: {terminal_safe(str(message))}"


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning of the output checks, printed as one line (:func:`_one_line`)."""
    print(_one_line(message, category), file=sys.stderr)


def _format_warning(message, category, filename, lineno, line=None) -> str:
    """A command's warning formatted as one line (:func:`_one_line`).

    Installed as ``warnings.formatwarning`` while a command runs, so that Python still
    shows each warning as its filters say and a caller recording them
    (``warnings.catch_warnings(record=True)``) still gets them.
    """
    return _one_line(message, category) + "\n"


@contextlib.contextmanager
def _one_line_warnings():
    """Warnings formatted by :func:`_format_warning` within, as before after."""
    previous, warnings.formatwarning = warnings.formatwarning, _format_warning
    try:
        yield
    finally:
        warnings.formatwarning = previous


def entry() -> None:
    """The ``wptskin`` command (and ``python -m wptskin.cli``): run it and leave with its code.

    The run's objects are left to the operating system: ``gc.freeze`` before leaving
    spares the interpreter's last collections over them, 0.3-0.5 s once numba and
    matplotlib are loaded (``wptskin link``: 1.7-2.1 s -> 1.2-1.4 s on this machine).
    Files are written and closed by then; atexit handlers still run. After a Ctrl-C
    (130) the process leaves at once: had the interruption passed through an ``exec`` of
    a string (scipy's imports run some), CPython would end a ``-m`` run by killing itself
    with SIGINT after ``sys.exit`` (status -2 instead of 130).
    """
    code = main()
    gc.freeze()
    if code == 130:
        atexit._run_exitfuncs()
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    signals: list[int] = []
    previous = _note_interrupts(signals)
    debug = "--debug" in (sys.argv[1:] if argv is None else argv)
    try:
        # imported here, not at the top: the name would hide the module wptskin.cli.parser
        from wptskin.cli.parser import parser

        args = parser().parse_args(argv)
        silent = args.quiet_all or getattr(args, "quiet", False)
        return _run(args, silent, signals)
    except Exception as err:
        if not signals or debug:  # not an interruption (which some code turns into another
            raise                 # error: a C extension's import gives ImportError)
        return _interrupted(err)
    except KeyboardInterrupt as err:  # Ctrl-C: the writers have removed their temporaries
        if debug:
            raise
        return _interrupted(err)
    finally:
        if previous is not None:
            signal.signal(signal.SIGINT, previous)


def _note_interrupts(signals: list[int]):
    """Note each SIGINT in ``signals``, then raise KeyboardInterrupt as Python does.

    Returns the previous handler (None where no handler can be set: not the main thread,
    or SIGINT ignored, as for a background job).
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    previous = signal.getsignal(signal.SIGINT)
    if previous is not signal.default_int_handler:
        return None

    def note(signum, frame):
        signals.append(signum)
        signal.default_int_handler(signum, frame)

    signal.signal(signal.SIGINT, note)
    return previous


def _interrupted(err: BaseException) -> int:
    """Stop the worker processes, say so in one line; exit status 130 (128 + SIGINT).

    Workers (sweeps, figures) leave Ctrl-C to this process; one still waiting for work
    from a pool that the interruption left behind would wait for ever, and this process
    with it at exit. Their results are not needed: they write no output file.
    """
    import multiprocessing

    children = multiprocessing.active_children()
    for child in children:
        child.terminate()
    for child in children:
        child.join(timeout=5)
    print("wptskin: interrupted", file=sys.stderr)
    return 130


def _json_ready(value):
    """``value`` with every NaN or infinite float as None (JSON has no NaN: ``null``)."""
    if isinstance(value, float):
        return value if value == value and abs(value) != float("inf") else None
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    return value


def _run(args, silent: bool, signals: list[int]) -> int:
    """Check the outputs, compile the kernels if needed, run the command and print it."""
    from wptskin.cli.outputs import check_outputs
    from wptskin.runtime.progress import quiet

    try:  # a bad output path fails now, not after the work (a missing extension is added)
        with warnings.catch_warnings():
            if not sys.warnoptions:  # -W given: the user's choice stands
                warnings.simplefilter("always")  # "no extension: writing PNG to ..."
                warnings.showwarning = _show_warning
            check_outputs(args)
    except WptskinError as err:
        print(f"wptskin: error: {terminal_safe(str(err))}", file=sys.stderr)
        return 1
    if args.command not in _NO_KERNELS:
        from wptskin.em.kernel_cache import compile_kernels, kernels_cached

        if not kernels_cached():  # a first run: compile ahead, both groups at once
            if not silent and sys.stderr.isatty():
                print("wptskin: compiling the inductance kernels for this machine (once, a "
                      "few seconds; numba keeps them for every later run)", file=sys.stderr)
            compile_kernels(progress=not silent)
    try:
        with quiet(silent), warnings.catch_warnings():
            if not sys.warnoptions:  # -W given: the user's choice stands
                # wptskin's deprecations (a renamed design-file key) are for the person at
                # the terminal; Python shows DeprecationWarning only from __main__.
                warnings.filterwarnings("default", category=DeprecationWarning,
                                        module=r"wptskin(\.|$)")
            with _one_line_warnings():  # one line, not Python's two
                result = args.run(args)
    except (WptskinError, OSError) as err:
        if args.debug or signals:  # an interruption seen as an error: main says so
            raise
        line = os_error_line(err) if isinstance(err, OSError) else str(err)
        print(f"wptskin: error: {terminal_safe(line)}", file=sys.stderr)
        return 1
    calibration = getattr(args, "calibration", None)
    if calibration is not None:  # every output of a calibrated design says so, first
        from wptskin.report.text import calibration_header

        result["text"] = calibration_header(calibration) + result["text"]
        result["json"] = {"calibration": calibration, **result["json"]}
    try:
        print(json.dumps(_json_ready(result["json"]), indent=2, allow_nan=False)
              if args.json else terminal_safe(result["text"]))
        sys.stdout.flush()
    except BrokenPipeError:  # the reader (| head) went away: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    return result.get("status", 0)
