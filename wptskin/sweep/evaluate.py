"""What a sweep computes for each case: the default outputs of a design's link.

:func:`evaluate_design` is a pure function of the design (no state, no files), so that
it can run in another process or on a dask worker. An evaluate function for
:func:`wptskin.sweep.run_sweep` takes a :class:`~wptskin.design.Design` and returns
``{name: (value, unit, dims)}``: the value a float or an array, its SI unit as a string
(``"1"`` for dimensionless), and the names of the value's dimensions (``()`` for a
scalar; ``("unit",)`` for one value per joint unit, head to tail).

The default outputs (:data:`OUTPUTS`), from :func:`wptskin.link.link_summary`:

- ``tx_inductance`` [H], dims ``()``: the TX self-inductance at the design frequency,
  calibration applied;
- ``rx_inductance`` [H], ``()``: that of the RX coil (every unit carries the same one);
- ``tx_resistance``, ``rx_resistance`` [ohm], ``()``: AC resistances with skin and
  proximity effect, calibration applied;
- ``coupling`` [1], ``("unit",)``: k between the TX and each RX;
- ``pair_efficiency`` [1], ``("unit",)``: maximum efficiency of the TX with each RX
  alone, the measure ``pair_direct`` (:mod:`wptskin.link.measures`);
- ``joint_efficiency`` [1], ``()``: the maximum total efficiency into all RX together,
  ``joint_loop`` if the design has a drive loop, else ``joint_direct``
  (:attr:`~wptskin.link.LinkSummary.best_joint_efficiency`);
- ``loop_pair_efficiency`` [1], ``("unit",)``: only for designs with a drive loop, the
  maximum efficiency from the loop through the resonant TX to each RX alone
  (``pair_loop``).

Each variable's ``long_name`` names its measure.
"""

from __future__ import annotations

import numpy as np

from wptskin.design import Design
from wptskin.link import link_summary

__all__ = ["OUTPUTS", "OUTPUT_INFO", "evaluate_design"]

#: Unit, dimensions and long name of each default output.
OUTPUT_INFO: dict[str, tuple[str, tuple, str]] = {
    "tx_inductance": ("H", (), "TX self-inductance"),
    "rx_inductance": ("H", (), "RX self-inductance"),
    "coupling": ("1", ("unit",), "coupling coefficient TX-RX"),
    "pair_efficiency": ("1", ("unit",), "maximum efficiency of the TX with each RX alone "
                        "(pair_direct)"),
    "joint_efficiency": ("1", (), "maximum total efficiency into all RX (joint_loop with a "
                         "drive loop, else joint_direct)"),
    "tx_resistance": ("ohm", (), "TX AC resistance"),
    "rx_resistance": ("ohm", (), "RX AC resistance"),
    "loop_pair_efficiency": ("1", ("unit",), "maximum efficiency from the drive loop to "
                             "each RX alone (pair_loop)"),
}

#: The names of the default outputs (``loop_pair_efficiency`` only with a drive loop).
OUTPUTS: tuple[str, ...] = tuple(OUTPUT_INFO)


def evaluate_design(design: Design) -> dict[str, tuple]:
    """The default outputs of one design (see the module's documentation for each).

    Parameters
    ----------
    design : Design
        The design.

    Returns
    -------
    dict of str to (float or ndarray, str, tuple of str)
        ``{name: (value [SI], unit, dims)}`` for the names of :data:`OUTPUTS`, in that
        order; ``loop_pair_efficiency`` only if the design has a drive loop.

    Examples
    --------
    >>> from wptskin.iotools import read_design
    >>> out = evaluate_design(read_design("coil_designs/kanada2025.toml"))
    >>> out["coupling"][1:], out["joint_efficiency"][1:]
    (('1', ('unit',)), ('1', ()))
    """
    summary = link_summary(design, band=False)  # no output needs the band
    p = summary.parameters
    rx = [i for i, role in enumerate(design.roles) if role == "rx"]
    coupling = np.asarray(p.coupling, dtype=float)
    values = {
        "tx_inductance": float(p.inductance[0, 0]),
        "rx_inductance": float(p.inductance[rx[0], rx[0]]),
        "coupling": coupling[0, rx],
        "pair_efficiency": np.asarray(summary.pair_efficiency, dtype=float),
        "joint_efficiency": float(summary.best_joint_efficiency),
        "tx_resistance": float(p.resistance[0]),
        "rx_resistance": float(p.resistance[rx[0]]),
    }
    if summary.loop_pair_efficiency is not None:
        values["loop_pair_efficiency"] = np.asarray(summary.loop_pair_efficiency, dtype=float)
    return {name: (value, OUTPUT_INFO[name][0], OUTPUT_INFO[name][1])
            for name, value in values.items()}
