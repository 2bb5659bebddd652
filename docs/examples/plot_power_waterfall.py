"""
Power budget: from the supply to the joint units
================================================

Where every watt goes, from the DC supply through the class-D amplifier, the drive loop,
the TX and the receivers, to each joint unit's rectifier, regulator and load.
:func:`wptskin.power.budget.operating_point` solves the chain self-consistently (each regulator
draws the current its load needs, the link sets the rectifier voltages) with the parts of
the design's ``[power]`` table (the paper's EPC9065 amplifier, PMEG6010 diodes,
MIC29150-5.0 regulators; typical datasheet values), and
:func:`wptskin.report.power_figures.waterfall_figure` draws the result.
"""

# %%
# Setting up
# ----------
# ``_gallery.py`` beside these scripts finds the repository (for the design files)
# and ``show`` hands wptskin's figures to pyplot, where sphinx-gallery collects them.

from _gallery import ROOT, show

from wptskin.iotools import read_design
from wptskin.power.budget import operating_point, supply_for_power
from wptskin.report.power_figures import waterfall_figure
from wptskin.report.text import budget_text

design = read_design(ROOT / "coil_designs" / "kanada2025.toml")

# %%
# At the paper's 9 V
# ------------------
# The load of every unit is 1.2 W, ASSUMED in the design file (the paper: up to 3.6 W
# over three units). ``budget_text`` lists the stages as the waterfall draws them.

budget = operating_point(design)
print(budget_text(budget, f"{design.name} at {budget.supply_voltage:g} V"))

# %%
# The waterfall
# -------------
# The supply bar (blue), every loss taken off in turn (brown), the power delivered to
# each unit (green). With linear regulators any surplus of rectified voltage becomes
# heat: at 9 V the rectifiers sit far above the regulators' 5 V, so the regulators and
# the TX take most of the input.

fig = show(waterfall_figure(budget))

# %%
# The supply that draws the paper's 7.6 W
# ---------------------------------------
# :func:`wptskin.power.budget.supply_for_power` finds the supply voltage at which the chain
# draws a given power. The same 3.6 W arrive there, and the DC-to-DC efficiency is
# close to the paper's ratio of 3.6 W out to 7.6 W in.

volts, paper = supply_for_power(design, 7.6)
print(f"{paper.supply_power:.2f} W drawn at {volts:.2f} V: {paper.delivered_power:.2f} W "
      f"delivered, {100 * paper.efficiency:.1f} % DC to DC (the paper: 3.6 W of 7.6 W, "
      f"{100 * 3.6 / 7.6:.1f} %)")
for unit in paper.units:
    print(f"  {unit.name}: rectifier at {unit.rectifier.dc_voltage:.2f} V"
          + (" (BROWNED OUT)" if unit.browned_out else ""))
