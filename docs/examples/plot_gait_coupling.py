"""
Coupling over a serpentine gait
===============================

The snake moves by serpentine locomotion: the body follows a serpenoid curve (winding
angle 0.7 rad, as in the paper) that travels along it over one gait cycle.
:func:`wptskin.bending.gait_series` fits the paper's variable-length arc model to each
posture, places the TX on the bent skin and every RX on its joint unit, and evaluates the
link; :func:`wptskin.report.posture_figures.gait_figure` draws the coupling and the
efficiencies over the cycle.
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
import numpy as np

import wptskin
from wptskin.bending import gait_series
from wptskin.iotools import read_design
from wptskin.report.posture_figures import gait_figure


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
design = read_design(ROOT / "coil_designs" / "kanada2025.toml")

# %%
# One gait cycle
# --------------
# Twelve postures over the cycle (the report uses 16; the curves are smooth either way).
# The result of each posture holds k and the maximum efficiency of every RX alone, the
# matched total into all RX, and the total with the straight body's capacitors and loads.

phases, results = gait_series(design, steps=12, alpha0=0.7)
names = [u.name for u in design.units]
print(f"{'omega t':>7}  " + "  ".join(f"{'k ' + n:>12}" for n in names)
      + f"  {'all RX':>7}  {'fixed':>7}")
for phase, r in zip(phases, results, strict=True):
    print(f"{np.degrees(phase):5.0f} deg  " + "  ".join(f"{k:12.4f}" for k in r.coupling)
          + f"  {100 * r.joint_max_efficiency:5.2f} %  {100 * r.fixed_efficiency:5.2f} %")

k = np.array([r.coupling for r in results])
total = np.array([r.joint_max_efficiency for r in results])
print("\nspread of k over the cycle: "
      + ", ".join(f"{n} {100 * (k[:, i].max() / k[:, i].min() - 1):.2f} %"
                  for i, n in enumerate(names)))
print(f"spread of the total efficiency: {100 * (total.max() - total.min()):.3f} points")

# %%
# The figure
# ----------
# The TX bends with the body, so every RX keeps its local geometry to the coil: over the
# cycle k changes by well under 1 % and the total efficiency by hundredths of a point.

fig = show(gait_figure(phases, results, design))
