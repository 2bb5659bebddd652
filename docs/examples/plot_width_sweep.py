"""
Efficiency against the TX width
===============================

The paper's Fig. 3c: the maximum total efficiency into all three receivers, through the
drive loop, as the TX coil is made wider or narrower, without and with the joint units'
motors (stainless 2 cm cubes 5 mm below every RX, as ``coil_designs/kanada2025_metal.toml``
assumes). :func:`wptskin.studies.width` runs the study and
:func:`wptskin.report.study_figures.width_figure` draws it.
"""

# %%
# Finding the design file
# -----------------------
# sphinx-gallery runs the script with the working directory set to ``docs/examples``
# and without ``__file__``; run by hand it is usually started from the repository root.
# So the repository is found by looking upward for ``coil_designs/`` from the script (if
# ``__file__`` is known), then from the working directory, then from the installed
# ``wptskin`` package.

from pathlib import Path

import matplotlib.pyplot as plt

import wptskin
from wptskin import studies
from wptskin.iotools import read_design
from wptskin.report.study_figures import width_figure


def repository_root() -> Path:
    """The folder that holds ``coil_designs/``."""
    starts = [Path(__file__).parent] if "__file__" in globals() else []
    starts += [Path.cwd(), Path(wptskin.__file__).parent]
    for start in starts:
        for folder in (start.resolve(), *start.resolve().parents):
            if (folder / "coil_designs").is_dir():
                return folder
    raise FileNotFoundError("no coil_designs/ folder above the script, the working "
                            "directory or the wptskin package")


def show(fig):
    """Hand a Figure built by wptskin (no pyplot inside) to pyplot.

    sphinx-gallery collects the figures pyplot knows about; matplotlib >= 3.11 adopts a
    standalone Figure with ``plt.figure(fig)``, older versions get the Figure put on a
    new pyplot canvas.
    """
    try:
        return plt.figure(fig)
    except (TypeError, ValueError):
        canvas = plt.figure(figsize=fig.get_size_inches(), dpi=fig.dpi).canvas
        canvas.figure = fig
        fig.set_canvas(canvas)
        return fig


ROOT = repository_root()
design = read_design(ROOT / "coil_designs" / "kanada2025_metal.toml")
print(f"{design.name}: TX {100 * design.tx.length:g} x {100 * design.tx.width:g} cm, "
      f"{len(design.units)} joint units")

# %%
# Running the study
# -----------------
# Every width with the motors solves the eddy currents of three meshed stainless cubes,
# a dense linear system of a few thousand branches, so this example runs five of the
# paper's seven widths (2, 3, 4, 6 and 8 cm; the report and ``wptskin metal DESIGN
# --study width`` run all of 2-8 cm in 1 cm steps). Everything else about the design is
# kept: only ``tx.width`` changes.

widths = (0.02, 0.03, 0.04, 0.06, 0.08)
rows = studies.width(design, widths)

print(f"{'TX width':>8}  {'without motors':>14}  {'with motors':>11}  {'cost':>6}")
for w, without, with_motors in rows:
    print(f"{100 * w:6g} cm  {100 * without:12.2f} %  {100 * with_motors:9.2f} %  "
          f"{100 * (without - with_motors):4.2f} pt")

# %%
# The figure
# ----------
# The model reproduces the fall-off on both sides of the optimum (a narrow TX misses the
# 4 cm RX, a wide one dilutes the field) but puts the optimum at 3 cm rather than the
# paper's 4 cm, and with the cubes centred under the RX the motors cost most for the
# *narrowest* TX.

fig = show(width_figure(rows, "maximum efficiency against the TX width (5 of the 7 widths)"))
