"""
Coupling over a serpentine gait
===============================

The snake moves by serpentine locomotion: the body follows a serpenoid curve (winding
angle 0.7 rad, as in the paper) that travels along it over one gait cycle.
:func:`wptskin.link.bending.gait_series` fits the paper's variable-length arc model to each
posture, places the TX on the bent skin and every RX on its joint unit, and evaluates the
link; :func:`wptskin.report.posture_figures.gait_figure` draws the coupling and the
efficiencies over the cycle.
"""

# %%
# Setting up
# ----------
# ``_gallery.py`` beside these scripts finds the repository (for the design files)
# and ``show`` hands wptskin's figures to pyplot, where sphinx-gallery collects them.

import numpy as np
from _gallery import ROOT, show

from wptskin.iotools import read_design
from wptskin.link.bending import gait_series
from wptskin.report.posture_figures import gait_figure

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
          + f"  {100 * r.joint_as_driven:5.2f} %  {100 * r.fixed_efficiency:5.2f} %")

k = np.array([r.coupling for r in results])
total = np.array([r.joint_as_driven for r in results])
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
