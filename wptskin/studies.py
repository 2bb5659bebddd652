"""The paper's studies, by name: what the report and the command line run.

Level 3: each study calls the pipelines of :mod:`wptskin.environment`,
:mod:`wptskin.bending`, :mod:`wptskin.posture`, :mod:`wptskin.synthetic` and
:mod:`wptskin.power` and returns their data; the report draws them.

- ``width``: maximum efficiency against the TX width 2-8 cm, without and with the
  motors (the paper's Fig. 3c);
- ``distance`` and ``objects``: the paper's Fig. 6a and 6c as the VNA measured them (the
  maximum efficiency of the two-port from the drive loop to unit 1's RX, the TX resonator
  closed by its capacitor), predicted by the model at the design frequency, in the rows
  :func:`wptskin.ingest.summary_rows` gives for measurements, so that the same tables
  and figures show both;
- ``bending``: S and C shapes of radius 3, 6 and 9 cm and straight (Fig. 6b), matched and
  with the straight body's tuning;
- ``fitting``: the arc-chain fit of the serpenoid against N (Fig. 5);
- ``gait``: coupling and efficiency over a serpentine cycle;
- ``power``: the power budget (:mod:`wptskin.power`).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from wptskin import bending, environment
from wptskin.design import Design
from wptskin.extract import two_port
from wptskin.ports import port_impedance
from wptskin.synthetic import experiment_link, experiment_ports, paper_experiments

__all__ = ["STUDIES", "PAPER_MEASURED", "PAPER_WIDTHS", "PAPER_INPUT_POWER", "width",
           "paper_experiment_rows", "bending_rows", "fitting", "gait", "power"]

#: The paper's measured DC input power [W] (Kanada et al. 2025: 7.6 W in, 3.6 W out).
PAPER_INPUT_POWER = 7.6

#: The paper's TX widths [m] (2-8 cm in 1 cm steps).
PAPER_WIDTHS = (0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08)

#: The paper's measured coil values at 6.78 MHz (Kanada et al. 2025, Sec. III).
PAPER_MEASURED = {"tx": {"inductance": 2.5e-6, "resistance": 1.5, "quality_factor": 70.0},
                  "rx": {"inductance": 2.1e-6, "resistance": 0.7}}


def width(design: Design, widths=PAPER_WIDTHS):
    """Maximum total efficiency against the TX width, without and with the motors.

    Returns
    -------
    list of (width [m], without [1], with [1])
        :func:`wptskin.environment.width_study` with the design's ``under_units`` metal;
        without such metal the third value is NaN.
    """
    motors = [m.name for m in design.metal if m.under_units]
    return environment.width_study(design, widths, metal=motors[0] if motors else "")


def paper_experiment_rows(design: Design, groups=("distance", "objects", "bending")):
    """The model's prediction of the paper's VNA experiments, as ingest summary rows.

    Each row has the keys :func:`wptskin.ingest.experiment_groups` and the experiment
    figures use (``file`` is the experiment's name, ``synthetic`` False, errors NaN).
    """
    f0 = np.array([design.frequency])
    ports = experiment_ports(design)
    rows = []
    for e in paper_experiments(design):
        if e.group not in groups:
            continue
        z = port_impedance(experiment_link(design, e), f0, ports)
        eta = float(two_port(SimpleNamespace(f=f0, z=z)).efficiency[0])
        c = e.conditions
        rows.append({"file": e.name, "synthetic": False, "distance": c.distance,
                     "posture": c.posture, "bend_radius": c.bend_radius or math.nan,
                     "object": c.object, "joint_units": c.joint_units, "efficiency": eta,
                     "efficiency_error": math.nan})
    return rows


def bending_rows(design: Design):
    """:func:`wptskin.bending.bending_study` (list of StudyRow)."""
    return bending.bending_study(design)


def fitting(design: Design):
    """:func:`wptskin.posture.fitting_study` for the body (the paper's l = L / 4)."""
    from wptskin.posture import fitting_study

    return fitting_study(total_length=design.body_length,
                         quarter_length=design.body_length / 4, alpha0=0.7)


def gait(design: Design, steps: int = 16):
    """:func:`wptskin.bending.gait_series`: (phases, results)."""
    return bending.gait_series(design, steps=steps)


def power(design: Design):
    """The power budget and the supply that draws the paper's input power, or None.

    Returns
    -------
    (PowerBudget, (float, PowerBudget) or None) or None
        None without a ``[power]`` table; the second item is None if no supply in range
        draws 7.6 W.
    """
    from wptskin.errors import InputError
    from wptskin.power import operating_point, supply_for_power

    if design.power is None:
        return None
    budget = operating_point(design)
    try:
        paper = supply_for_power(design, PAPER_INPUT_POWER)
    except InputError:
        paper = None
    return budget, paper


#: Every named study and the function that runs it.
STUDIES = {"width": width, "experiments": paper_experiment_rows, "bending": bending_rows,
           "fitting": fitting, "gait": gait, "power": power}
