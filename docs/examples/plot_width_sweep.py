"""
Efficiency against the TX width
===============================

The paper's Fig. 3c: the maximum efficiency of one TX-RX pair as a two-port (the TX port
driven, the other receivers removed: the ``pair_direct`` measure of
:mod:`wptskin.link.measures`, the paper's FEKO set-up, which has no drive loop), as the TX coil
is made wider or narrower, without and with the joint units' motors (stainless 2 cm cubes
5 mm below every RX, as ``coil_designs/kanada2025_metal.toml`` assumes).
:func:`wptskin.link.environment.width_study` runs the study (the report's
:func:`wptskin.studies.width` runs it over the design's ``[studies.width]`` values) and
:func:`wptskin.report.study_figures.width_figure` draws it.
"""

# %%
# Setting up
# ----------
# ``_gallery.py`` beside these scripts finds the repository (for the design files)
# and ``show`` hands wptskin's figures to pyplot, where sphinx-gallery collects them.

from _gallery import ROOT, show

from wptskin.iotools import read_design
from wptskin.link.environment import width_study
from wptskin.report.study_figures import width_figure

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
study = width_study(design, widths, metal="motors", measure="pair_direct")

print(f"{study.measure}, {study.unit}'s RX")
print(f"{'TX width':>8}  {'without motors':>14}  {'with motors':>11}  {'cost':>8}")
for p in study.points:
    print(f"{100 * p.width:6g} cm  {100 * p.efficiency:12.2f} %  "
          f"{100 * p.efficiency_with_metal:9.2f} %  "
          f"{100 * (p.efficiency - p.efficiency_with_metal):4.2f} pts")

# %%
# The figure
# ----------
# The model reproduces the paper's answer: the optimum at 4 cm (5 cm within 0.2 points),
# 2 cm the worst, and the motors costing more as the TX widens (3.5 points at 4 cm, 4.7
# at 8 cm). Through a drive loop held at 3 x 3 cm the optimum would follow the loop's
# size instead (3 cm); ``measure="pair_loop"`` resizes the loop with the TX and reports
# its coupling.

fig = show(width_figure(study, "maximum efficiency against the TX width (5 of the 7 "
                               "widths)"))
