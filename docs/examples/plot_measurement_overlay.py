"""
Model against a measurement, before and after calibration
=========================================================

**The measurement in this example is SYNTHETIC.** The paper's VNA files are not public, so
``measurements/synthetic/distance_1.0cm_units.s2p`` is what the model of
``coil_designs/kanada2025_metal.toml`` predicts the VNA would measure in the paper's
distance experiment at 1 cm, with the joint units' motors present, plus seeded VNA noise.
Its header and its sidecar file say so. The two-port runs from the drive loop to unit 1's
RX, the TX resonator closed by its capacitor.

The file is read with :func:`wptskin.iotools.read_touchstone`, the motor-free model of
``coil_designs/kanada2025.toml`` is fitted to it with
:func:`wptskin.measure.calibrate.fit_calibration`, and
:func:`wptskin.report.measurement_figures.overlay_figure` draws both models over the data.
"""

# %%
# Setting up
# ----------
# ``_gallery.py`` beside these scripts finds the repository (for the design files)
# and ``show`` hands wptskin's figures to pyplot, where sphinx-gallery collects them.

import numpy as np
from _gallery import ROOT, show

from wptskin.iotools import read_design, read_touchstone
from wptskin.iotools.sidecar import read_sidecar, sidecar_path
from wptskin.link import Link
from wptskin.measure.calibrate import fit_calibration
from wptskin.measure.extract import at_frequency, two_port
from wptskin.measure.ports import port_impedance
from wptskin.report.measurement_figures import overlay_figure

design = read_design(ROOT / "coil_designs" / "kanada2025.toml")

# %%
# Reading the (synthetic) file
# ----------------------------
# ``read_touchstone`` checks the file's structure before parsing it; its comments and the
# sidecar ``distance_1.0cm_units.toml`` next to it name the ports, whether the tuning
# capacitors are inside the measured terminals, and that the data are synthetic.

path = ROOT / "measurements" / "synthetic" / "distance_1.0cm_units.s2p"
measurement = read_touchstone(path)
tags = read_sidecar(sidecar_path(path))
print(f"{path.name}: {'SYNTHETIC DATA' if tags.synthetic else 'measured'}, "
      f"{len(measurement.frequency)} points, "
      f"{measurement.frequency[0] / 1e6:g}-{measurement.frequency[-1] / 1e6:g} MHz, "
      f"ports {', '.join(tags.ports)}")
print("file header:", measurement.comments[0])

# %%
# Fitting the model
# -----------------
# The model has no motors, the file has them, so the fit has something to find: the
# extra resistance of the TX and RX, a scale of the coupling and the two tuning
# capacitances are fitted over 0.8-1.2 times the design frequency. Each value comes with
# its standard error, and the rms residual of every element before and after.

link = Link.from_design(design)
fit = fit_calibration(link, measurement.frequency, measurement.network.z, tags.ports,
                      capacitors=tags.capacitors, source=path.name)
print("\n".join(fit.notes))

# %%
# The overlay
# -----------
# Z11, Z22 and Z21 as resistance and reactance, and the maximum efficiency: the synthetic
# measurement as dots, the model before the fit and after it as lines.

freq = measurement.frequency
models = {"model": port_impedance(link, freq, tags.ports, tags.capacitors),
          "calibrated": port_impedance(fit.link, freq, tags.ports, tags.capacitors)}
measured = at_frequency(two_port(freq, measurement.network.z), design.frequency)
print(f"\nmaximum efficiency at {design.frequency / 1e6:g} MHz: SYNTHETIC measurement "
      f"{100 * measured['efficiency']:.2f} +- {100 * measured.errors['efficiency']:.2f} %")
for label, z in models.items():
    eta = np.interp(design.frequency, freq, two_port(freq, z).efficiency)
    print(f"  {label}: {100 * eta:.2f} %")

fig = show(overlay_figure(freq, measurement.network.z, models,
                          f"{path.name} (SYNTHETIC DATA) against {design.name}",
                          design.frequency))
