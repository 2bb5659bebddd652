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
- ``pair_direct`` [1], ``("unit",)``: the maximum efficiency of the TX with each RX
  alone, the TX port driven (the measure ``pair_direct`` of :mod:`wptskin.link.measures`);
- ``joint_direct`` [1], ``()``: the maximum total efficiency into all RX together, the
  TX port driven (``joint_direct``);
- ``pair_loop`` [1], ``("unit",)``: only for designs with a drive loop, the maximum
  efficiency from the loop through the resonant TX to each RX alone (``pair_loop``);
- ``joint_loop`` [1], ``()``: only for designs with a drive loop, the maximum total
  efficiency from the loop into all RX together (``joint_loop``).

Each output is named by its measure, as :class:`~wptskin.link.LinkSummary`'s attributes
are. The names before that (:data:`RENAMED_OUTPUTS`) are accepted one more release, with
a :class:`DeprecationWarning` (:func:`renamed_output`).
"""

from __future__ import annotations

import numpy as np

from wptskin.design import Design
from wptskin.link import link_summary

__all__ = ["OUTPUTS", "OUTPUT_INFO", "LOOP_OUTPUTS", "RENAMED_OUTPUTS", "renamed_output",
           "evaluate_design"]

#: Unit, dimensions and long name of each default output.
OUTPUT_INFO: dict[str, tuple[str, tuple, str]] = {
    "tx_inductance": ("H", (), "TX self-inductance"),
    "rx_inductance": ("H", (), "RX self-inductance"),
    "coupling": ("1", ("unit",), "coupling coefficient TX-RX"),
    "pair_direct": ("1", ("unit",), "pair_direct: maximum efficiency of the TX with each "
                    "RX alone, TX port driven"),
    "joint_direct": ("1", (), "joint_direct: maximum total efficiency into all RX, TX port "
                     "driven"),
    "tx_resistance": ("ohm", (), "TX AC resistance"),
    "rx_resistance": ("ohm", (), "RX AC resistance"),
    "pair_loop": ("1", ("unit",), "pair_loop: maximum efficiency from the drive loop to "
                  "each RX alone"),
    "joint_loop": ("1", (), "joint_loop: maximum total efficiency from the drive loop "
                   "into all RX"),
}

#: The names of the default outputs (:data:`LOOP_OUTPUTS` only with a drive loop).
OUTPUTS: tuple[str, ...] = tuple(OUTPUT_INFO)

#: The outputs only a design with a drive loop has.
LOOP_OUTPUTS: tuple[str, ...] = ("pair_loop", "joint_loop")

#: The output names before one name per measure, deprecated (kept one release), and
#: their new names; ``joint_efficiency`` was the joint measure as the design is driven.
RENAMED_OUTPUTS = {"pair_efficiency": "pair_direct", "loop_pair_efficiency": "pair_loop",
                   "joint_efficiency": "joint_loop with a drive loop, else joint_direct"}


def renamed_output(name: str, design: Design | None) -> str:
    """The output name for ``name``: itself, or the new name of a deprecated one.

    Parameters
    ----------
    name : str
        An output name, new or of :data:`RENAMED_OUTPUTS`.
    design : Design or None
        The design swept (``joint_efficiency`` becomes ``joint_loop`` if it has a drive
        loop, else ``joint_direct``); None will do for the other names.

    Returns
    -------
    str
        The name of :data:`OUTPUTS` (an unknown name is returned as it is). No warning:
        the callers warn, naming where the old name was written.

    Examples
    --------
    >>> from wptskin.iotools import read_design
    >>> renamed_output("joint_efficiency", read_design("coil_designs/kanada2025.toml"))
    'joint_loop'
    >>> renamed_output("pair_efficiency", read_design("coil_designs/kanada2025.toml"))
    'pair_direct'
    """
    if name == "joint_efficiency":
        return "joint_loop" if design.drive_loop is not None else "joint_direct"
    return RENAMED_OUTPUTS.get(name, name)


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
        order; :data:`LOOP_OUTPUTS` only if the design has a drive loop.

    Examples
    --------
    >>> from wptskin.iotools import read_design
    >>> out = evaluate_design(read_design("coil_designs/kanada2025.toml"))
    >>> out["coupling"][1:], out["joint_loop"][1:]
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
        "pair_direct": np.asarray(summary.pair_direct, dtype=float),
        "joint_direct": float(summary.joint_direct),
        "tx_resistance": float(p.resistance[0]),
        "rx_resistance": float(p.resistance[rx[0]]),
    }
    if summary.pair_loop is not None:
        values["pair_loop"] = np.asarray(summary.pair_loop, dtype=float)
        values["joint_loop"] = float(summary.joint_loop)
    return {name: (value, OUTPUT_INFO[name][0], OUTPUT_INFO[name][1])
            for name, value in values.items()}
