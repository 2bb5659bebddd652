"""Design optimisation: the best skin for an objective, under constraints.

- :mod:`~wptskin.optimise.objectives`: what to maximise (:data:`OBJECTIVES`: gait, link,
  power chain and metal efficiencies, the weakest unit's power) and the conductor's
  length and mass (:data:`COSTS`);
- :mod:`~wptskin.optimise.constraints`: margins >= 0 where a constraint holds
  (:data:`CONSTRAINTS`: mass, unit power, ISM band, metal clearance);
- :mod:`~wptskin.optimise.problem`: :class:`Problem` (parameters, bounds, objective,
  constraints);
- :mod:`~wptskin.optimise.evaluation`: :func:`evaluate` (one point: objective, margins,
  cost) and the batches of points, parallel and cached;
- :mod:`~wptskin.optimise.run`: :func:`optimise` (differential evolution or a bounded
  local method, parallel, seeded, resumable from a cache of evaluations) and
  :func:`sensitivity`;
- :mod:`~wptskin.optimise.pareto`: :func:`pareto_front` over a Sobol sample and
  :func:`is_dominated`.
"""

from wptskin.optimise.constraints import (
    CONSTRAINTS,
    ism_band,
    max_length,
    max_mass,
    metal_clearance,
    min_unit_power,
)
from wptskin.optimise.evaluation import Evaluation, evaluate
from wptskin.optimise.objectives import (
    COSTS,
    DENSITY,
    OBJECTIVES,
    conductor_length,
    conductor_mass,
    dc_efficiency,
    link_efficiency,
    link_efficiency_with_motors,
    mean_gait_efficiency,
    weakest_unit_power,
    worst_gait_efficiency,
)
from wptskin.optimise.pareto import ParetoFront, is_dominated, pareto_front
from wptskin.optimise.problem import Problem
from wptskin.optimise.run import OptimisationResult, optimise, sensitivity

__all__ = ["CONSTRAINTS", "ism_band", "max_length", "max_mass", "metal_clearance",
           "min_unit_power",
           "DENSITY", "COSTS", "OBJECTIVES", "conductor_length", "conductor_mass",
           "dc_efficiency", "link_efficiency", "link_efficiency_with_motors",
           "mean_gait_efficiency", "weakest_unit_power", "worst_gait_efficiency",
           "ParetoFront", "is_dominated", "pareto_front", "Evaluation",
           "OptimisationResult", "Problem", "evaluate", "optimise", "sensitivity"]
