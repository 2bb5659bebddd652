"""Fixtures of the report tests: what a figure shows, to compare two drawings of it.

``assert_same_drawing(default, composed)`` compares what two figures (or two axes) show
in data coordinates (lines, collections, patches, texts, titles, labels, limits,
legends), so that a figure drawn into a user's axes or figure (``ax=``/``fig=``) can be
checked against the default. Nothing is rendered: positions that depend on the
figure's size are left out.
"""

import matplotlib
import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.patches import FancyArrowPatch

matplotlib.use("Agg")


def _collection(c) -> dict:
    out = {"type": type(c).__name__, "offsets": np.asarray(c.get_offsets()),
           "array": None if c.get_array() is None else np.ma.filled(
               np.asarray(c.get_array(), dtype=float), np.nan),
           "facecolors": np.asarray(c.get_facecolor()),
           "edgecolors": np.asarray(c.get_edgecolor())}
    if hasattr(c, "get_coordinates"):  # a QuadMesh: its grid
        out["coordinates"] = np.asarray(c.get_coordinates())
    else:
        out["paths"] = [p.vertices for p in c.get_paths()]
    return out


def _patch(p) -> dict:
    if isinstance(p, FancyArrowPatch):  # its path is in display coordinates
        return {"type": "FancyArrowPatch"}
    return {"type": type(p).__name__, "vertices": p.get_path().vertices,
            "transform": p.get_patch_transform().get_matrix(),
            "facecolor": p.get_facecolor()}


def _text(t) -> dict:
    return {"text": t.get_text(), "position": t.get_position(),
            "xy": getattr(t, "xy", None), "color": str(t.get_color()),
            "size": t.get_fontsize()}


def _axes(ax) -> dict:
    legend = ax.get_legend()
    return {
        "titles": [ax.get_title(loc=loc) for loc in ("left", "center", "right")],
        "labels": [ax.get_xlabel(), ax.get_ylabel()],
        # to 12 digits: a line in axes coordinates (axhline) reaches the data limits
        # through the axes' size, so their last bits depend on the figure's size
        "limits": [[float(f"{v:.12g}") for v in lim] for lim in (ax.get_xlim(),
                                                                 ax.get_ylim())],
        "scales": [ax.get_xscale(), ax.get_yscale()],
        "aspect": ax.get_aspect(),
        "lines": [{"xy": line.get_xydata(), "color": str(line.get_color()),
                   "style": str(line.get_linestyle()), "width": line.get_linewidth(),
                   "marker": str(line.get_marker()), "size": line.get_markersize(),
                   "label": line.get_label()} for line in ax.lines],
        "collections": [_collection(c) for c in ax.collections],
        "patches": [_patch(p) for p in ax.patches],
        "texts": [_text(t) for t in ax.texts],
        "images": [np.asarray(i.get_array()) for i in ax.images],
        "legend": None if legend is None else [t.get_text() for t in legend.get_texts()],
    }


def _drawing(item) -> dict:
    if isinstance(item, Axes):
        return _axes(item)
    suptitle = item.get_suptitle()
    return {"suptitle": suptitle, "axes": [_axes(ax) for ax in item.axes],
            "legends": [[t.get_text() for t in leg.get_texts()] for leg in item.legends]}


def _artists(d: dict) -> int:
    axes = d["axes"] if "axes" in d else [d]
    return sum(len(a["lines"]) + len(a["collections"]) + len(a["patches"]) for a in axes)


@pytest.fixture(scope="session")
def assert_same_drawing():
    """``assert_same_drawing(default, composed)``: both show the same (non-empty) things.

    Each is a Figure or SubFigure (all its axes, its suptitle and legends) or one Axes.
    Arrays are compared exactly (NaN equal to NaN): the same code draws the same data.
    """
    def check(default, composed):
        expected, got = _drawing(default), _drawing(composed)
        assert _artists(expected) > 0, "nothing was drawn"
        np.testing.assert_equal(got, expected)
    return check
