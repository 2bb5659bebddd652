"""
Power budget: from the supply to the joint units
================================================

Where every watt goes, from the DC supply through the class-D amplifier, the drive loop,
the TX and the receivers, to each joint unit's rectifier, regulator and load.
:func:`wptskin.power.operating_point` solves the chain self-consistently (each regulator
draws the current its load needs, the link sets the rectifier voltages) with the parts of
the design's ``[power]`` table (the paper's EPC9065 amplifier, PMEG6010 diodes,
MIC29150-5.0 regulators; typical datasheet values), and
:func:`wptskin.report.power_figures.waterfall_figure` draws the result.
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
from wptskin.iotools import read_design
from wptskin.power import operating_point, supply_for_power
from wptskin.report.power_figures import budget_text, waterfall_figure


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
# :func:`wptskin.power.supply_for_power` finds the supply voltage at which the chain
# draws a given power. The same 3.6 W arrive there, and the DC-to-DC efficiency is
# close to the paper's ratio of 3.6 W out to 7.6 W in.

volts, paper = supply_for_power(design, 7.6)
print(f"{paper.supply_power:.2f} W drawn at {volts:.2f} V: {paper.delivered_power:.2f} W "
      f"delivered, {100 * paper.efficiency:.1f} % DC to DC (the paper: 3.6 W of 7.6 W, "
      f"{100 * 3.6 / 7.6:.1f} %)")
for unit in paper.units:
    print(f"  {unit.name}: rectifier at {unit.rectifier.dc_voltage:.2f} V"
          + (" (BROWNED OUT)" if unit.browned_out else ""))
