"""
Magnetic field of the TX
========================

:math:`|B|` of the 55 x 4 cm two-turn TX carrying 1 A at the design frequency, in two
planes: the cross-section through the first receiver (with the field lines) and the plane
of the receiver coils, 1 cm below the TX. :func:`wptskin.report.field_figure.field_figure`
draws both from the Biot-Savart field of the coil's filaments
(:func:`wptskin.em.magnetic_field`).
"""

# %%
# Setting up
# ----------
# ``_gallery.py`` beside these scripts finds the repository (for the design files)
# and ``show`` hands wptskin's figures to pyplot, where sphinx-gallery collects them.

from _gallery import ROOT, show

from wptskin.iotools import read_design
from wptskin.report.field_figure import field_figure, field_maps

design = read_design(ROOT / "coil_designs" / "kanada2025.toml")

# %%
# The field at the receivers
# --------------------------
# :func:`~wptskin.report.field_figure.field_maps` returns the maps as arrays, and
# :math:`|B|` at every RX centre. A coarse grid is enough for the numbers at the centres,
# which do not depend on it.

maps = field_maps(design, current=1.0, resolution=21)
print(f"|B| for 1 A in the TX, {1000 * design.tx_rx_distance:g} mm below it:")
print(f"{'unit':>10}  {'position':>8}  {'|B|':>8}")
for unit, b in zip(design.units, maps["rx_centres"], strict=True):
    print(f"{unit.name:>10}  {100 * unit.position:5g} cm  {1e6 * b:5.2f} uT")

# %%
# The maps
# --------
# The figure uses the report's resolution (121 points along the longer side). The field
# is strongest around the TX's two long sides and passes vertically through the RX
# between them; in the RX plane it is nearly uniform along the body and falls off past
# the ends of the TX, so the units at 20 and 40 cm see the same field and the fixed unit,
# near the TX's end, a little more.

fig = show(field_figure(design, current=1.0))
