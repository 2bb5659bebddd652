"""The ``wptskin`` command: argument parsing and printing only.

:mod:`wptskin.cli.parser` holds the parser and every option; the commands are in
:mod:`~wptskin.cli.design_commands` (check, geometry, inductance, link, field),
:mod:`~wptskin.cli.study_commands` (posture, metal, budget, study, report),
:mod:`~wptskin.cli.measure_commands` (ingest, calibrate, synthesize) and
:mod:`~wptskin.cli.sweep_commands` (sweep, optimise, cache); the text and JSON of their
results come from :mod:`wptskin.report`.

Exit codes: 0 on success, 1 for a :class:`~wptskin.errors.WptskinError` (one line on
stderr; ``--debug`` shows the traceback), 2 for bad arguments.
"""

from __future__ import annotations

import json
import os
import sys
import warnings

from wptskin.errors import WptskinError

__all__ = ["main", "terminal_safe"]

#: Commands that compute no inductance (no kernels compiled ahead for them).
_NO_KERNELS = {"check", "geometry", "cache"}

#: Commands whose ``-o`` is a figure file, checked before they compute.
_FIGURE_OUTPUT = {"geometry", "field", "posture", "budget", "calibrate"}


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


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit code."""
    # imported here, not at the top: the name would hide the module wptskin.cli.parser
    from wptskin.cli.parser import parser

    args = parser().parse_args(argv)
    from wptskin.runtime.progress import quiet

    silent = args.quiet_all or getattr(args, "quiet", False)
    if args.command in _FIGURE_OUTPUT and getattr(args, "output", None):
        from wptskin.report.figure_files import figure_path

        try:  # a bad -o fails now, not after the work (a missing extension gets .png)
            args.output = figure_path(args.output)
        except WptskinError as err:
            print(f"wptskin: error: -o/--output: {terminal_safe(str(err))}", file=sys.stderr)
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
            result = args.run(args)
    except WptskinError as err:
        if args.debug:
            raise
        print(f"wptskin: error: {terminal_safe(str(err))}", file=sys.stderr)
        return 1
    calibration = getattr(args, "calibration", None)
    if calibration is not None:  # every output of a calibrated design says so, first
        from wptskin.report.text import calibration_header

        result["text"] = calibration_header(calibration) + result["text"]
        result["json"] = {"calibration": calibration, **result["json"]}
    try:
        print(json.dumps(result["json"], indent=2) if args.json
              else terminal_safe(result["text"]))
        sys.stdout.flush()
    except BrokenPipeError:  # the reader (| head) went away: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    return result.get("status", 0)
