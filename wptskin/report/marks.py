"""Reference marks drawn on a study's figure: measured points and limits to compare with.

A :class:`Mark` is a value the design's ``[reference]`` table gives (a measured
efficiency at one distance, the lowest measured under bending, ...); figure functions
take a sequence of them (``marks=``) and draw each in one style, labelled in the legend,
so that a design without a reference draws none.
"""

from __future__ import annotations

from dataclasses import KW_ONLY, dataclass

__all__ = ["Mark"]


@dataclass(frozen=True)
class Mark:
    """A reference value on a figure.

    Parameters
    ----------
    y : float
        The value on the figure's y axis, in the axis' own unit (efficiency as a
        fraction [1], where the axis shows per cent the figure converts it).
    label : str
        The legend entry (e.g. "paper: ~60 % at 1 cm").
    x : float or str or None, optional
        The x position in the axis' SI unit (a distance [m], a radius [m]) or the
        category name on a categorical axis; None: a horizontal line across the axis
        (a limit such as "over 50 % in every bend").
    """

    y: float
    label: str
    _: KW_ONLY
    x: float | str | None = None
