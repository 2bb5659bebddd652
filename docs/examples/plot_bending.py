"""
Bending the skin: C and S shapes
================================

The paper's bending study (Fig. 6b): the body bent into a C (one half-circle) or an S (two
opposite half-circles) of radius 3, 6 and 9 cm, centred on the first joint unit. The TX
follows the skin along the backbone and each RX rides on its joint unit, so the change in
coupling is small; what the bend does change is the TX's inductance, which detunes the
capacitors chosen for the straight body. :func:`wptskin.link.bending.bending_study` evaluates
every posture and :func:`wptskin.report.posture_figures.bending_figure` draws it.
"""

# %%
# Setting up
# ----------
# ``_gallery.py`` beside these scripts finds the repository (for the design files)
# and ``show`` hands wptskin's figures to pyplot, where sphinx-gallery collects them.

from _gallery import ROOT, show

from wptskin.iotools import read_design
from wptskin.link.bending import bending_study
from wptskin.report.posture_figures import bending_figure
from wptskin.studies import bending_values

design = read_design(ROOT / "coil_designs" / "kanada2025.toml")

# %%
# Running the study
# -----------------
# The radii are the design file's ``[studies.bending] values`` (the paper's, in
# ``kanada2025.toml``; a design without them gets radii derived from its body length).
# Each row is a posture: the straight body first, then C and S for every radius. Two
# efficiencies are given: the *matched* maximum (loads re-optimised in each posture, as
# the paper reports it from VNA data) and the efficiency with the capacitors and loads of
# the straight body kept, which is what a built robot has.

rows = bending_study(design, bending_values(design))
straight = rows[0].result
print(f"{'posture':>12}  {'dL_TX':>7}  {'matched':>8}  {'fixed tuning':>12}  k (per RX)")
for row in rows:
    r = row.result
    fixed = "-" if r.fixed_efficiency is None else f"{100 * r.fixed_efficiency:.1f} %"
    change = 100 * (r.tx_inductance / straight.tx_inductance - 1)
    print(f"{row.name:>12}  {change:+6.1f} %  {100 * r.joint_as_driven:6.1f} %  "
          f"{fixed:>12}  {', '.join(f'{k:.4f}' for k in r.coupling)}")

# %%
# The figure
# ----------
# (a) The total efficiency into all three RX against the bending radius; every posture
# stays well above the paper's measured "over 50 %". (b) The TX's inductance falls by a
# few percent in the tightest bends, which is what costs the fixed-tuning efficiency.

fig = show(bending_figure(rows, design))
