"""
A metal pipe above the skin
===========================

The paper measured a 13.4 % drop in efficiency with "the metal pipe above the TX coil",
without giving the pipe's size or place. ``coil_designs/kanada2025_metal.toml`` assumes a
stainless pipe of 3 cm diameter and 1 mm wall, 30 cm long, lying along the body over
unit 1 with its axis 2 cm above the TX. The pipe's surface is meshed, its eddy currents
are solved with the same Neumann machinery as the coils, and they are reduced into the
coils' impedance matrix; the tuning capacitors stay those chosen without metal.
:func:`wptskin.link.environment.metal_effects` gives L, R, k, the resonance shift and the
efficiency with and without the pipe; :func:`wptskin.link.environment.pipe_study` moves it.
"""

# %%
# Setting up
# ----------
# ``_gallery.py`` beside these scripts finds the repository (for the design files)
# and ``show`` hands wptskin's figures to pyplot, where sphinx-gallery collects them.

import dataclasses

import matplotlib.pyplot as plt
import numpy as np
from _gallery import ROOT

from wptskin.iotools import read_design
from wptskin.link.environment import metal_effects, pipe_study

design = read_design(ROOT / "coil_designs" / "kanada2025_metal.toml")

# %%
# The pipe alone
# --------------
# The design file also has the joint units' motors; they are left out here so that the
# table shows the pipe's effect only (``metal_effects`` of the full design adds a row for
# the motors and one for both).

pipe = next(m for m in design.metal if m.name == "pipe")
with_pipe = dataclasses.replace(design, metal=(pipe,))
effects = metal_effects(with_pipe)

names = [coil.name for coil in with_pipe.coils()]  # the order of the link's coils
bare, piped = effects
print(f"{'coil':>13}  {'L no metal':>10}  {'L pipe':>8}  {'change':>7}  "
      f"{'R no metal':>10}  {'R pipe':>8}  {'resonance shift':>15}")
for i, name in enumerate(names):
    print(f"{name:>13}  {1e6 * bare.inductance[i]:7.3f} uH  {1e6 * piped.inductance[i]:5.3f} uH"
          f"  {100 * (piped.inductance[i] / bare.inductance[i] - 1):+6.2f} %"
          f"  {bare.resistance[i]:6.3f} ohm  {piped.resistance[i]:4.3f} ohm"
          f"  {piped.resonance_shift[i] / 1e3:+11.1f} kHz")
print("\nk TX-RX: no metal " + ", ".join(f"{k:.4f}" for k in bare.coupling)
      + "; pipe " + ", ".join(f"{k:.4f}" for k in piped.coupling))
print(f"maximum total efficiency: {100 * bare.joint_as_driven:.1f} % without, "
      f"{100 * piped.joint_as_driven:.1f} % with the pipe "
      f"({100 * (bare.joint_as_driven - piped.joint_as_driven):.1f} points)")
print(f"with the loads optimal without metal: {100 * bare.fixed_efficiency:.1f} % -> "
      f"{100 * piped.fixed_efficiency:.1f} %")

# %%
# Moving the pipe
# ---------------
# ``pipe_study`` changes the pipe's radius and the height of its axis above the TX and
# gives the drop of the maximum total efficiency. The full study (``wptskin metal DESIGN
# --study pipe``) runs four radii at three heights; to keep this example quick it runs
# two radii at three heights (a pipe that would touch the skin is skipped).

drops = pipe_study(design, radii=(0.01, 0.015), heights=(0.02, 0.03, 0.05))
print(f"{'radius':>7}  {'axis height':>11}  {'drop':>11}")
for radius, height, drop in drops:
    print(f"{100 * radius:4.1f} cm  {100 * height:8g} cm  {100 * drop:6.2f} points")

# %%
# The figure
# ----------
# Left: the efficiency without and with the assumed pipe, matched and at the loads chosen
# without metal. Right: the drop against the height of the pipe's axis. The drop grows
# fast as the pipe comes close: the assumed pipe, its wall 5 mm above the TX, costs about
# 9 points, of the order of the paper's 13.4 %; with its axis at 5 cm it costs a fraction
# of a point. The figure is drawn here with pyplot directly.

fig, (bars, lines) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
x = np.arange(2)
for offset, (label, values) in zip((-0.18, 0.18), (
        ("matched loads", [bare.joint_as_driven, piped.joint_as_driven]),
        ("loads optimal without metal", [bare.fixed_efficiency, piped.fixed_efficiency])),
        strict=True):
    drawn = bars.bar(x + offset, 100 * np.array(values), width=0.36, label=label)
    bars.bar_label(drawn, fmt="%.1f %%", fontsize=8)
bars.set_xticks(x, ["no metal", f"pipe (radius {100 * pipe.size[0]:g} cm, "
                                 f"axis {100 * pipe.height:g} cm)"])
bars.set_ylabel("total efficiency into all RX [%]")
bars.set_ylim(0, 105)
bars.legend(fontsize=8, loc="upper center", ncols=2)
bars.set_title("(a) the assumed pipe", loc="left", fontsize=10)
for radius in sorted({r for r, _, _ in drops}):
    picked = [(h, d) for r, h, d in drops if r == radius]
    lines.plot([100 * h for h, _ in picked], [100 * d for _, d in picked], "o-",
               label=f"pipe radius {100 * radius:g} cm")
lines.axhline(13.4, color="#c0392b", lw=0.8, label="paper: 13.4 % drop")
lines.set_xlabel("height of the pipe's axis above the TX [cm]")
lines.set_ylabel("drop of the maximum efficiency [points]")
lines.grid(alpha=0.3)
lines.legend(fontsize=8)
lines.set_title("(b) the drop against the pipe's place", loc="left", fontsize=10)
