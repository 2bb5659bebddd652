"""
Bending the skin: C and S shapes
================================

The paper's bending study (Fig. 6b): the body bent into a C (one half-circle) or an S (two
opposite half-circles) of radius 3, 6 and 9 cm, centred on the first joint unit. The TX
follows the skin along the backbone and each RX rides on its joint unit, so the change in
coupling is small; what the bend does change is the TX's inductance, which detunes the
capacitors chosen for the straight body. :func:`wptskin.bending.bending_study` evaluates
every posture and :func:`wptskin.report.posture_figures.bending_figure` draws it.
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
from wptskin.bending import bending_study
from wptskin.iotools import read_design
from wptskin.report.posture_figures import bending_figure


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
# Running the study
# -----------------
# Each row is a posture: the straight body first, then C and S for every radius. Two
# efficiencies are given: the *matched* maximum (loads re-optimised in each posture, as
# the paper reports it from VNA data) and the efficiency with the capacitors and loads of
# the straight body kept, which is what a built robot has.

rows = bending_study(design)
straight = rows[0].result
print(f"{'posture':>12}  {'dL_TX':>7}  {'matched':>8}  {'fixed tuning':>12}  k (per RX)")
for row in rows:
    r = row.result
    fixed = "-" if r.fixed_efficiency is None else f"{100 * r.fixed_efficiency:.1f} %"
    change = 100 * (r.tx_inductance / straight.tx_inductance - 1)
    print(f"{row.name:>12}  {change:+6.1f} %  {100 * r.joint_max_efficiency:6.1f} %  "
          f"{fixed:>12}  {', '.join(f'{k:.4f}' for k in r.coupling)}")

# %%
# The figure
# ----------
# (a) The total efficiency into all three RX against the bending radius; every posture
# stays well above the paper's measured "over 50 %". (b) The TX's inductance falls by a
# few percent in the tightest bends, which is what costs the fixed-tuning efficiency.

fig = show(bending_figure(rows, design))
