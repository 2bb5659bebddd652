"""Objective functions of a design, to maximise, and the conductor's length and mass.

Every objective takes a :class:`~wptskin.design.Design` (and keyword options) and returns
one float that the optimiser (:func:`wptskin.optimise.optimise`) *maximises*; its unit is
given in brackets in its docstring. :data:`OBJECTIVES` maps their public names to them.

Examples
--------
>>> from wptskin.iotools import read_design
>>> d = read_design("coil_designs/kanada2025.toml")
>>> round(conductor_length(d), 4), round(conductor_mass(d) * 1e3, 2)
(4.186, 50.86)
>>> sorted(OBJECTIVES)[:3]
['dc_efficiency', 'link_efficiency', 'link_efficiency_with_motors']
"""

from __future__ import annotations

import dataclasses

import numpy as np

from wptskin.design import Design
from wptskin.errors import InputError
from wptskin.link import Link
from wptskin.link.bending import gait_series
from wptskin.link.measures import default_measure, efficiency
from wptskin.power.budget import operating_point

__all__ = ["DENSITY", "conductor_length", "conductor_mass", "worst_gait_efficiency",
           "mean_gait_efficiency", "weakest_unit_power", "dc_efficiency", "link_efficiency",
           "link_efficiency_with_motors", "unit_count", "OBJECTIVES", "COSTS",
           "MEASURED_OBJECTIVES"]

#: Mass density of the conductors [kg/m^3], by conductor name. Copper 8960 and
#: aluminium 2700: CRC Handbook of Chemistry and Physics, 97th ed. (2016), "Density of
#: the elements"; stainless steel 304: 8000, AISI 304 datasheet (ASM Handbook vol. 1);
#: galinstan: 6440, Liu, Sen & Kim, J. Microelectromech. Syst. 21 (2012) 443.
DENSITY = {"copper": 8960.0, "aluminium": 2700.0, "stainless_304": 8000.0,
           "galinstan": 6440.0}


def _skin_coils(design: Design):
    """The TX and every RX (the drive loop left out), straight body."""
    return [c for c, role in zip(design.coils(), design.roles, strict=True)
            if role in ("tx", "rx")]


def conductor_length(design: Design) -> float:
    """Total conductor length of the TX and all RX coils [m].

    Parameters
    ----------
    design : Design
        The design (its drive loop, if any, is not counted).

    Returns
    -------
    float
        The sum of the filaments' lengths [m].
    """
    return float(sum(float(c.length) for c in _skin_coils(design)))


def conductor_mass(design: Design) -> float:
    """Conductor mass of the TX and all RX coils [kg]: length x pi a^2 x density.

    Parameters
    ----------
    design : Design
        The design; its conductors must be in :data:`DENSITY`.

    Returns
    -------
    float
        The mass [kg] (the drive loop and any tube or insulation not counted).

    Raises
    ------
    InputError
        For a conductor without a density in :data:`DENSITY`.
    """
    total = 0.0
    for coil in _skin_coils(design):
        name = coil.conductor.name
        if name not in DENSITY:
            raise InputError(f"the conductor of coil {coil.name!r} must have a known density "
                             f"(one of {', '.join(DENSITY)}); got {name!r}.")
        total += float(coil.length) * np.pi * coil.wire_radius ** 2 * DENSITY[name]
    return float(total)


def _gait_efficiencies(design: Design, steps: int) -> np.ndarray:
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise InputError(f"`steps` must be a whole number of at least 1; got {steps!r}.")
    _, results = gait_series(design, int(steps))
    return np.array([r.joint_as_driven for r in results], dtype=float)


def worst_gait_efficiency(design: Design, steps: int = 8) -> float:
    """The lowest joint maximum efficiency over one serpentine cycle [1].

    Parameters
    ----------
    design : Design
        The design.
    steps : int, optional
        Postures of the cycle (:func:`wptskin.link.bending.gait_series`).

    Returns
    -------
    float
        min over the postures of the maximum total efficiency into all RX [1].
    """
    return float(np.min(_gait_efficiencies(design, steps)))


def mean_gait_efficiency(design: Design, steps: int = 8) -> float:
    """The mean joint maximum efficiency over one serpentine cycle [1].

    Parameters
    ----------
    design : Design
        The design.
    steps : int, optional
        Postures of the cycle (equally spaced in phase).

    Returns
    -------
    float
        The mean over the postures [1].
    """
    return float(np.mean(_gait_efficiencies(design, steps)))


def weakest_unit_power(design: Design) -> float:
    """The load power of the weakest joint unit at the DC operating point [W].

    Parameters
    ----------
    design : Design
        A design with a ``[power]`` table.

    Returns
    -------
    float
        min over units of ``operating_point(design).units[k].load_power``, a browned-out
        unit counting 0 [W].
    """
    budget = operating_point(design)
    return float(min(0.0 if u.browned_out else u.load_power for u in budget.units))


def dc_efficiency(design: Design) -> float:
    """DC-to-DC efficiency of the power chain, delivered over supply power [1].

    Parameters
    ----------
    design : Design
        A design with a ``[power]`` table.

    Returns
    -------
    float
        ``operating_point(design).efficiency`` [1].
    """
    return float(operating_point(design).efficiency)


def _measured(link, measure) -> float:
    """A measure's value: a joint one as it is, a pair one for the first unit's RX."""
    values = np.asarray(efficiency(link, measure))
    return float(values if values.ndim == 0 else values[0])


def link_efficiency(design: Design, measure=None) -> float:
    """The straight body's maximum efficiency in a named measure [1].

    Parameters
    ----------
    design : Design
        The design (free space: its metal is ignored).
    measure : Measure or str, optional
        The measure (:mod:`wptskin.link.measures`); a pair measure takes the first unit's RX.
        Default: how the design is driven (:func:`~wptskin.link.measures.default_measure`:
        ``joint_loop`` with a drive loop, else ``joint_direct``).

    Returns
    -------
    float
        The maximum efficiency [1].
    """
    measure = default_measure(design) if measure is None else measure
    return _measured(Link.from_design(design), measure)


def link_efficiency_with_motors(design: Design, measure=None) -> float:
    """:func:`link_efficiency` with the design's ``under_units`` metal (the motors) [1].

    Parameters
    ----------
    design : Design
        A design with at least one ``[[metal]]`` object with ``under_units``; its other
        objects (a pipe, ...) are left out.
    measure : Measure or str, optional
        As for :func:`link_efficiency`; a ``/fixed`` measure keeps the capacitors of the
        metal-free body (default: matched).

    Returns
    -------
    float
        The maximum efficiency with all those objects present [1] (the eddy currents of
        :mod:`wptskin.em.metal`; about 0.5-10 s).

    Raises
    ------
    InputError
        If the design has no ``under_units`` metal.
    """
    motors = tuple(m for m in design.metal if m.under_units)
    if not motors:
        raise InputError(f"the design must have `under_units` metal (motors) for "
                         f"link_efficiency_with_motors; design {design.name!r} has none.")
    measure = default_measure(design) if measure is None else measure
    variant = dataclasses.replace(design, metal=motors)
    return _measured(Link.from_design(variant, bodies=variant.bodies()), measure)


#: The objectives by name: ``name -> function(design, **options) -> float`` to maximise.
OBJECTIVES = {f.__name__: f for f in (worst_gait_efficiency, mean_gait_efficiency,
                                      weakest_unit_power, dc_efficiency, link_efficiency,
                                      link_efficiency_with_motors)}

#: The objectives that take a ``measure`` option (``[optimise] measure``).
MEASURED_OBJECTIVES = ("link_efficiency", "link_efficiency_with_motors")

#: Quantities to *minimise* in a Pareto front (:func:`wptskin.optimise.pareto_front`):
#: ``name -> function(design) -> float`` [kg, m].
def unit_count(design: Design) -> float:
    """The number of joint units N [1] (motors, mass and cost grow with it)."""
    return float(len(design.units))


COSTS = {"conductor_mass": conductor_mass, "conductor_length": conductor_length,
            "unit_count": unit_count}
