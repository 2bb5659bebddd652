"""Writing figures to files.

:func:`save_figure` writes any of the report's figures (a
:class:`matplotlib.figure.Figure`) through a temporary file, so that a failure leaves
no half-written image behind.
"""

from __future__ import annotations

import os
from pathlib import Path

from matplotlib.figure import Figure

from wptskin.iotools.atomic import atomic_path

__all__ = ["save_figure"]


def save_figure(fig: Figure, path: str | os.PathLike, dpi: int = 150) -> Path:
    """Write a figure, going through a temporary file so a failure leaves nothing half-made.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or path-like
        The output file; its extension selects the format (``.png``, ``.pdf``, ``.svg``).
    dpi : int, optional
        Resolution for raster formats [dots per inch].

    Returns
    -------
    pathlib.Path
        The path written.
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi)
    return path
