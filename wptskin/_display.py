"""How result objects show themselves: a compact ``repr`` and an HTML table for Jupyter.

Result records are frozen dataclasses holding arrays; the generated ``repr`` would print
every element. :class:`Display` replaces it with one line of the fields, arrays as
``shape [min .. max]``, and gives Jupyter a table (``_repr_html_``) with one row per
field. A record lists the fields to show first in ``_display_fields`` (default: all).

Examples
--------
>>> import numpy as np
>>> from dataclasses import dataclass
>>> @dataclass(frozen=True, repr=False, kw_only=True)
... class Result(Display):
...     efficiency: float
...     coupling: np.ndarray
>>> Result(efficiency=0.7753, coupling=np.linspace(0.07, 0.09, 11))
Result(efficiency=0.7753, coupling=(11,) [0.07 .. 0.09])
"""

from __future__ import annotations

import dataclasses
import html

import numpy as np

__all__ = ["Display", "format_value"]

#: Longest repr, in characters, before the list of fields is cut with "...".
MAX_REPR = 240


def format_value(value) -> str:
    """A short text for any field value: numbers to 4 digits, arrays by shape and range."""
    if isinstance(value, (bool, np.bool_)) or value is None:
        return str(value)
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.4g}"
    if isinstance(value, (complex, np.complexfloating)):
        return f"{complex(value):.4g}"
    if isinstance(value, str):
        return repr(value if len(value) <= 40 else value[:37] + "...")
    if isinstance(value, np.ndarray):
        if value.size == 0:
            return f"{value.shape} []"
        if value.size <= 4 and value.ndim <= 1:
            return "[" + ", ".join(format_value(v) for v in value.tolist()) + "]"
        if np.iscomplexobj(value):
            return f"{value.shape} complex"
        if value.dtype.kind in "fiu":
            finite = value[np.isfinite(value)] if value.dtype.kind == "f" else value
            if finite.size == 0:
                return f"{value.shape} all NaN"
            return (f"{value.shape} [{format_value(finite.min())} .. "
                    f"{format_value(finite.max())}]")
        return f"{value.shape} {value.dtype}"
    if isinstance(value, (tuple, list)):
        if len(value) <= 4 and all(not isinstance(v, (tuple, list, dict)) for v in value):
            items = ", ".join(format_value(v) for v in value)
            return f"({items})" if isinstance(value, tuple) else f"[{items}]"
        return f"{type(value).__name__} of {len(value)}"
    if isinstance(value, dict):
        return f"dict of {len(value)}"
    return type(value).__name__


class Display:
    """Mixin for frozen dataclasses: compact ``repr`` and ``_repr_html_``.

    The dataclass must be declared with ``repr=False`` so that this ``__repr__`` is used.
    """

    #: The fields shown, in order; empty: every field.
    _display_fields: tuple = ()

    def _display_items(self) -> list[tuple[str, object]]:
        names = self._display_fields or tuple(f.name for f in dataclasses.fields(self)
                                              if f.repr and not f.name.startswith("_"))
        return [(name, getattr(self, name)) for name in names]

    def __repr__(self) -> str:
        parts, length = [], len(type(self).__name__) + 2
        for name, value in self._display_items():
            part = f"{name}={format_value(value)}"
            if length + len(part) > MAX_REPR:
                parts.append("...")
                break
            parts.append(part)
            length += len(part) + 2
        return f"{type(self).__name__}({', '.join(parts)})"

    def _repr_html_(self) -> str:
        rows = "".join(f"<tr><th style='text-align:left'>{html.escape(name)}</th>"
                       f"<td style='text-align:left'>{html.escape(format_value(value))}"
                       "</td></tr>" for name, value in self._display_items())
        return (f"<table><caption style='text-align:left'><b>"
                f"{html.escape(type(self).__name__)}</b></caption>{rows}</table>")
