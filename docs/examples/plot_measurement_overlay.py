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
:func:`wptskin.calibrate.fit_calibration`, and
:func:`wptskin.report.measurement_figures.overlay_figure` draws both models over the data.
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
from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np

import wptskin
from wptskin.calibrate import fit_calibration
from wptskin.extract import at_frequency, two_port
from wptskin.iotools import read_design, read_touchstone
from wptskin.iotools.sidecar import read_sidecar, sidecar_path
from wptskin.link import Link
from wptskin.ports import port_impedance
from wptskin.report.measurement_figures import overlay_figure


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
fit = fit_calibration(link, measurement, tags.ports, capacitors=tags.capacitors,
                      source=path.name)
print("\n".join(fit.notes))

# %%
# The overlay
# -----------
# Z11, Z22 and Z21 as resistance and reactance, and the maximum efficiency: the synthetic
# measurement as dots, the model before the fit and after it as lines.

freq = measurement.frequency
models = {"model": port_impedance(link, freq, tags.ports, tags.capacitors),
          "calibrated": port_impedance(fit.link, freq, tags.ports, tags.capacitors)}
measured = at_frequency(two_port(measurement), design.frequency)
print(f"\nmaximum efficiency at {design.frequency / 1e6:g} MHz: SYNTHETIC measurement "
      f"{100 * measured['efficiency']:.2f} +- {100 * measured.errors['efficiency']:.2f} %")
for label, z in models.items():
    eta = np.interp(design.frequency, freq, two_port(SimpleNamespace(f=freq, z=z)).efficiency)
    print(f"  {label}: {100 * eta:.2f} %")

fig = show(overlay_figure(freq, measurement.network.z, models,
                          f"{path.name} (SYNTHETIC DATA) against {design.name}",
                          design.frequency))
