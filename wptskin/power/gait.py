r"""Power to every joint unit over a gait, with the backup cells' state of charge.

Level 3. At each sample of a gait (:func:`wptskin.link.bending.gait_postures` for serpentine
locomotion, :func:`wptskin.link.bending.obstacle_postures` for the obstacle-aided one, whose
units move) the coils are placed on the posture and the chain is solved
(:func:`wptskin.power.budget.solve_chain`). Each unit's battery board then works as a
power-path charger:

- if the link carries the load and the cell's charge current with the regulator in
  regulation, the cell charges (unless full);
- else, if it carries the load alone, the cell rests;
- else the regulator delivers the most it can in regulation (found by bisection on its
  output current, the other units as they are), the load takes that through the path
  and the cell supplies the rest through the boost converter, P_cell = (P_load -
  eta_path P_board) / eta_boost.

The charge follows dQ/dt = I_charge while charging and -P_cell / V_cell while
discharging; a unit *browns out* when its cell is empty and the link falls short.
Between samples the state is held (a zero-order hold over ``dt``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wptskin._display import Display
from wptskin.design import Design
from wptskin.errors import InputError
from wptskin.link import Link
from wptskin.link.bending import gait_postures, obstacle_postures, sequence_wall
from wptskin.power.budget import chain_matrix, solve_chain, unit_demand

__all__ = ["GaitPower", "gait_power", "GAIT_PERIOD"]

#: ASSUMED period of the serpentine gait [s] (the paper gives no number).
GAIT_PERIOD = 8.0


@dataclass(frozen=True, repr=False, kw_only=True)
class GaitPower(Display):
    """Power and charge of every joint unit over a gait (SI units).

    Attributes
    ----------
    gait : str
        "serpentine" or "obstacle".
    times : ndarray, shape (T,)
        Sample times [s].
    names : tuple of str
        The joint units.
    board_input : ndarray, shape (T, N)
        Power from each regulator into its battery board [W]: the demand (load and
        charging) when the link carries it, else the most it delivers in regulation.
    load : ndarray, shape (T, N)
        Power reaching each load [W].
    cell : ndarray, shape (T, N)
        Power into each cell [W]: positive charging, negative discharging.
    charge : ndarray, shape (T + 1, N)
        State of charge [1] at the start of each sample and at the end.
    supply_power : ndarray, shape (T,)
        DC power from the supply [W].
    browned_out : ndarray, shape (T, N), bool
        The load was not fully supplied (cell empty and link short).
    """

    _display_fields = ("gait", "times", "names", "board_input", "load", "charge",
                       "browned_out")

    gait: str
    times: np.ndarray
    names: tuple
    board_input: np.ndarray
    load: np.ndarray
    cell: np.ndarray
    charge: np.ndarray
    supply_power: np.ndarray
    browned_out: np.ndarray

    def brownouts(self) -> list[tuple[str, float]]:
        """(unit, time [s]) of every sample at which a unit browned out."""
        return [(self.names[k], float(self.times[i]))
                for i, k in zip(*np.nonzero(self.browned_out), strict=True)]

    def time_to_empty(self) -> dict:
        """For each unit whose cell lost charge: seconds more until it is empty [s].

        At the mean rate of loss over the gait (end charge / rate); units whose cells
        did not lose charge are left out.
        """
        span = self.times[-1] - self.times[0] + (self.times[1] - self.times[0]
                                                 if len(self.times) > 1 else 1.0)
        rate = (self.charge[0] - self.charge[-1]) / span
        return {name: float(self.charge[-1, k] / rate[k]) for k, name in
                enumerate(self.names) if rate[k] > 0}

    @property
    def short(self) -> np.ndarray:
        """Where the link alone could not carry the load: shape (T, N), bool."""
        return self.cell < -1e-12


def _max_current(chain, currents, k, high, tol=1e-4):
    """The largest regulator output current of unit k that stays in regulation [A]."""
    def regulating(i):
        trial = np.array(currents, dtype=float)
        trial[k] = i
        return not solve_chain(chain, trial).units[k].browned_out

    low = 0.0
    if not regulating(1e-6):
        return 0.0
    while high - low > tol * max(high, 1e-3):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if regulating(mid) else (low, mid)
    return low


def _samples(design: Design, gait: str, steps: int, cycles: int, period: float,
             obstacle):
    """(times, [(design at the sample, backbone)]) of a gait."""
    if gait == "serpentine":
        phases, backbones = gait_postures(design, steps)
        times = np.concatenate([phases / (2 * np.pi) * period + c * period
                                for c in range(cycles)])
        return times, [(design, b) for _ in range(cycles) for b in backbones]
    if gait == "obstacle":
        if obstacle is None:
            raise InputError("`obstacle` must be given for the obstacle-aided gait (the "
                             "sequence's angles, held, speed, duration and dt, e.g. "
                             "wptskin.studies.PAPER_OBSTACLE); got None.")
        sequence, placed = obstacle_postures(design, **obstacle)
        return np.asarray(sequence.times, dtype=float), placed
    raise InputError(f"`gait` must be one of 'serpentine', 'obstacle'; got {gait!r}.")


def gait_power(design: Design, gait: str = "serpentine", steps: int = 16, cycles: int = 3,
               period: float = GAIT_PERIOD, progress: bool = False, *,
               obstacle=None) -> GaitPower:
    """Simulate the power of every joint unit and its cell's charge over a gait.

    Parameters
    ----------
    design : Design
        A design with a ``[power]`` table and, for the cells, a battery board and cell.
    gait : {"serpentine", "obstacle"}, optional
        The gait.
    steps, cycles, period : optional
        Serpentine: postures per cycle, cycles, and the cycle's period [s].
    progress : bool, optional
        Show a progress bar on stderr.
    obstacle : mapping, optional
        Obstacle-aided (required for it): the sequence, as the keyword arguments of
        :func:`wptskin.link.bending.obstacle_postures` (``angles``, ``held``, ``speed``,
        ``duration``, ``dt``); the paper's is :data:`wptskin.studies.PAPER_OBSTACLE`.

    Returns
    -------
    GaitPower
    """
    from wptskin.runtime.progress import progress as progress_bar

    spec = design.power
    if spec is None:
        raise InputError("the design must have a [power] table for the power over a gait; "
                         "got none.", path=design.source)
    times, samples = _samples(design, gait, steps, cycles, period, obstacle)
    step = np.diff(times, append=times[-1] + (times[1] - times[0] if len(times) > 1
                                              else 1.0))
    n = len(design.units)
    soc = np.full(n, spec.initial_charge if spec.battery is not None else 1.0)
    rows = {key: np.zeros((len(times), n)) for key in ("board_input", "load", "cell")}
    charge, supply, brown = [soc.copy()], np.zeros(len(times)), np.zeros((len(times), n),
                                                                            bool)
    v_out = spec.regulator.output_voltage
    wall = sequence_wall(design, [backbone for _, backbone in samples])  # one wall kept
    for t, (placed, backbone) in enumerate(progress_bar(samples, f"{gait} gait", "posture",
                                                        enabled=progress)):
        link = Link.from_design(placed, placed.coils(backbone, wall=wall))
        chain = chain_matrix(link)
        wants = soc < 1.0 if spec.battery is not None else np.zeros(n, bool)
        budget = solve_chain(chain, charging=wants)
        for k in np.flatnonzero([u.browned_out for u in budget.units] & wants):
            wants[k] = False  # cannot charge: try carrying the load alone
        if np.any(wants != (soc < 1.0)) and spec.battery is not None:
            budget = solve_chain(chain, charging=wants)
        currents = np.array([unit_demand(spec, k, bool(wants[k]))[0] for k in range(n)])
        short = [k for k, u in enumerate(budget.units) if u.browned_out]
        wanted = currents.copy()
        for _ in range(4 if short else 0):  # Gauss-Seidel sweeps over the short units
            before = currents.copy()
            for k in short:
                currents[k] = _max_current(chain, currents, k, wanted[k])
            if np.allclose(currents, before, rtol=1e-3, atol=1e-6):
                break
        if short:
            budget = solve_chain(chain, currents)
        supply[t] = budget.supply_power
        for k, unit in enumerate(budget.units):
            rows["board_input"][t, k] = v_out * currents[k]
            need = unit_demand(spec, k)[1]
            if spec.battery is None:
                rows["load"][t, k] = unit.load_power
                brown[t, k] = unit.browned_out
                continue
            if k not in short:
                rows["load"][t, k] = need
                rows["cell"][t, k] = unit.charge_power
                soc[k] = min(1.0, soc[k] + spec.manager.charge_current * step[t]
                             / spec.battery.capacity) if wants[k] else soc[k]
                continue
            m = spec.manager
            direct = unit.load_power
            draw = (need - direct) / m.boost_efficiency
            energy = soc[k] * spec.battery.capacity * spec.battery.voltage
            if draw * step[t] > energy:  # the cell runs out within the sample
                draw = energy / step[t]
                brown[t, k] = True
            rows["load"][t, k] = direct + draw * m.boost_efficiency
            rows["cell"][t, k] = -draw
            soc[k] = max(0.0, soc[k] - draw * step[t]
                         / (spec.battery.capacity * spec.battery.voltage))
        charge.append(soc.copy())
    return GaitPower(gait=gait, times=times, names=tuple(u.name for u in design.units),
                     board_input=rows["board_input"], load=rows["load"], cell=rows["cell"],
                     charge=np.array(charge), supply_power=supply, browned_out=brown)

