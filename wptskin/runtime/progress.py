"""Progress bars for long loops: tqdm on stderr, off when stderr is not a terminal.

Library loops that may take more than a couple of seconds wrap their iterable in
:func:`progress`; the command line's ``--quiet`` turns every bar off for the duration of
a command (:func:`quiet`). tqdm loads on first use.
"""

from __future__ import annotations

import contextlib
import contextvars
import functools

__all__ = ["progress", "quiet"]

_QUIET = contextvars.ContextVar("wptskin_quiet", default=False)


def progress(iterable, desc: str, unit: str = "step", total: int | None = None,
             enabled: bool = True, initial: int = 0):
    """``iterable`` with a tqdm bar on stderr (none off a terminal or under :func:`quiet`).

    The bar runs no monitor thread, so that process pools started later may still fork.

    Parameters
    ----------
    iterable : iterable or None
        What the loop runs over; None for a bar moved by hand (``update``).
    desc : str
        The bar's label.
    unit : str, optional
        What one step is ("posture", "width", ...).
    total : int, optional
        The number of steps, if ``iterable`` has no length.
    enabled : bool, optional
        False: no bar (a caller's own ``progress=False``).
    initial : int, optional
        Steps already done (a resumed sweep).

    Returns
    -------
    tqdm.tqdm
        The wrapped iterable (``set_postfix_str`` names the current step).
    """
    return _bar_class()(iterable, desc=desc, unit=unit, total=total, initial=initial, leave=False,
                disable=True if _QUIET.get() or not enabled else None)


@functools.cache
def _bar_class():
    """The bar class: tqdm without its monitor thread (tqdm loads here, on first use)."""
    from tqdm import tqdm

    class Bar(tqdm):
        monitor_interval = 0

    return Bar


@contextlib.contextmanager
def quiet(enabled: bool = True):
    """Within the block, no progress bar is shown (if ``enabled``)."""
    token = _QUIET.set(bool(enabled) or _QUIET.get())
    try:
        yield
    finally:
        _QUIET.reset(token)
