"""Figure renderings kept on disk: a figure's PNG and placement, keyed by the figure.

A report run again draws the same figures when their data have not changed (a warm run,
or the width study and the Pareto front after a TX edit). :func:`rendering_key` is a
sha256 of the figure's whole state, its pickle (:func:`figure_pickle`), with the one
thing in it that differs
between runs of the same figure made the same: the ``id()`` keys by which matplotlib's
transforms know their parents, numbered in the order the pickle meets them. With the
PNG's resolution, matplotlib's version and this package's rendering code, it keys the
PNG bytes, the placement the PDF reuses and the warnings the rendering gave
(:func:`read_rendering`, :func:`keep_rendering`; in the disk cache,
:mod:`wptskin.runtime.cache`, kind ``"figure"``). A figure whose state differs in any
way gets another key: the worst a miss costs is drawing it again.
"""

from __future__ import annotations

import hashlib
import io
import json
import logging
import pickle

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.transforms import TransformNode

from wptskin.report.render import PdfLayout, Rendering
from wptskin.runtime import cache

__all__ = ["figure_pickle", "rendering_key", "read_rendering", "keep_rendering"]

logger = logging.getLogger(__name__)

_KIND = "figure"
_MODULES = ("wptskin.report.render", "wptskin.report.figure_cache")


class _Canonical(pickle.Pickler):
    """Pickles a figure with its transforms' parent ids numbered in order of meeting."""

    def __init__(self, file):
        super().__init__(file, protocol=pickle.HIGHEST_PROTOCOL)
        self._numbers: dict[int, int] = {}

    def reducer_override(self, obj):
        if not isinstance(obj, TransformNode):
            return NotImplemented
        reduced = list(obj.__reduce_ex__(pickle.HIGHEST_PROTOCOL))
        state = dict(reduced[2])
        state["_parents"] = {self._numbers.setdefault(k, len(self._numbers)): v
                             for k, v in state["_parents"].items()}
        reduced[2] = state
        return tuple(reduced)


def figure_pickle(figure: Figure) -> bytes | None:
    """The figure pickled with its transforms' parent ids numbered, or None.

    The same bytes for the same figure in any process; it unpickles as a plain pickle
    does (the numbers only key each transform's parents, as the ids from another
    process would), so it is also what the figure worker gets. None when the figure
    cannot be pickled.
    """
    buffer = io.BytesIO()
    try:
        _Canonical(buffer).dump(figure)
    except Exception as err:  # noqa: BLE001 - any pickling failure: drawn here, not kept
        logger.debug("figure cannot be pickled (%s)", err)
        return None
    return buffer.getvalue()


def rendering_key(pickled: bytes | None, dpi: float) -> tuple | None:
    """The parts that key a figure's rendering at ``dpi``, from :func:`figure_pickle`.

    Returns
    -------
    tuple or None
        None when the cache is off or the figure could not be pickled.
    """
    if pickled is None or not cache.enabled():
        return None
    return ("rendering", hashlib.sha256(pickled).hexdigest(), float(dpi),
            matplotlib.__version__)


def read_rendering(key: tuple | None) -> tuple[Rendering, list] | None:
    """The rendering kept for ``key`` and the warnings it gave, or None."""
    found = None if key is None else cache.lookup(_KIND, key, _MODULES)
    if found is None:
        return None
    value, said = found
    head, _, image = value.tobytes().partition(b"\0")
    try:
        placed = json.loads(head)
    except ValueError:
        return None
    layout = None if placed is None else PdfLayout(
        axes=tuple(tuple(tuple(tuple(p) for p in box) for box in ax) for ax in placed["axes"]),
        texts=tuple(None if t is None else (tuple(t[0]), t[1]) for t in placed["texts"]))
    return Rendering(png=image, layout=layout), said


def keep_rendering(key: tuple | None, rendering: Rendering, said=()) -> None:
    """Keep a figure's rendering for ``key`` (nothing if None), with its warnings."""
    if key is None:
        return
    layout = rendering.layout
    placed = None if layout is None else {"axes": layout.axes, "texts": layout.texts}
    data = json.dumps(placed).encode() + b"\0" + rendering.png
    cache.keep(_KIND, key, np.frombuffer(data, dtype=np.uint8), _MODULES, said)
