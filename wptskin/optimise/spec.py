"""The optimisation a design file asks for: ``[optimise]`` turned into a :class:`Problem`.

:func:`problem_from_design` checks the table's names against the registries and
converts its quantities with their units; :func:`design_study` runs it the way the
command line and the report do: the optimum, the objective at the design's own values
(the paper's choice), the gain, the sensitivity around the optimum and, if asked, a
Pareto front.
"""

from __future__ import annotations

from dataclasses import dataclass

from wptskin.design import Design
from wptskin.errors import InputError
from wptskin.link.measures import Measure
from wptskin.optimise.constraints import CONSTRAINTS
from wptskin.optimise.evaluation import evaluate
from wptskin.optimise.objectives import COSTS, MEASURED_OBJECTIVES, OBJECTIVES
from wptskin.optimise.pareto import ParetoFront, pareto_front
from wptskin.optimise.problem import Problem
from wptskin.optimise.run import OptimisationResult, optimise, sensitivity
from wptskin.sweep.parameters import current_name, parameter_dimension
from wptskin.units import to_si

__all__ = ["problem_from_design", "DesignStudy", "design_study", "CONSTRAINT_DIMENSIONS",
           "INTEGER_PARAMETERS"]

#: The unit dimension of each constraint's limit in a design file.
CONSTRAINT_DIMENSIONS = {"max_mass": "mass", "max_length": "length",
                         "min_unit_power": "power",
                         "metal_clearance": "length", "ism_band": None}

#: Parameters that take whole numbers.
INTEGER_PARAMETERS = ("tx.turns", "rx.turns", "units.count")


def _where(design: Design, key: str) -> str:
    return f"`optimise.{key}` in {design.source or 'the design'}"


def _si(value, dimension: str, name: str) -> float:
    if dimension == "mass":  # not an SI_UNITS dimension of wptskin.units: kg by pint
        from wptskin.units import parse_quantity

        if not isinstance(value, str):
            raise InputError(f"`{name}` must be a mass with its unit, such as \"50 g\"; got "
                             f"{value!r}.")
        return float(parse_quantity(value, name).to("kg").magnitude)
    return float(to_si(value, dimension, name, require_unit=isinstance(value, str)))


def problem_from_design(design: Design) -> Problem:
    """The :class:`Problem` of a design's ``[optimise]`` table.

    Raises
    ------
    InputError
        If the design has no ``[optimise]`` table, or it names an unknown objective,
        parameter or constraint, or a bound or limit has the wrong unit.
    """
    spec = design.optimise
    if spec is None:
        raise InputError("the design must have an [optimise] table to optimise; got none.",
                         path=design.source)
    if spec.objective not in OBJECTIVES:
        raise InputError(f"{_where(design, 'objective')} must be one of "
                         f"{', '.join(OBJECTIVES)}; got {spec.objective!r}.")
    names, bounds = [], []
    for name, (low, high) in spec.parameters.items():
        name = current_name(name, f"{_where(design, 'parameters')}: ", stacklevel=2)
        try:
            dimension = parameter_dimension(name)
        except InputError as err:
            raise InputError(f"{_where(design, 'parameters')}: {err.message}") from err
        key = f"optimise.parameters.{name}"
        lo, hi = _si(low, dimension, key), _si(high, dimension, key)
        if not lo < hi:
            raise InputError(f"`{key}` must be [low, high] with low < high; got "
                             f"[{low!r}, {high!r}].", path=design.source)
        names.append(name)
        bounds.append((lo, hi))
    constraints = []
    for name, limit in spec.constraints.items():
        if name not in CONSTRAINTS:
            raise InputError(f"{_where(design, 'constraints')} must name constraints among "
                             f"{', '.join(CONSTRAINTS)}; got {name!r}.")
        dimension = CONSTRAINT_DIMENSIONS.get(name)
        if dimension is None:
            if limit is False:
                continue
            constraints.append((name, 0.01 if limit is True else float(limit)))
        else:
            constraints.append((name, _si(limit, dimension, f"optimise.constraints.{name}")))
    options = ()
    if spec.measure is not None:
        if spec.objective not in MEASURED_OBJECTIVES:
            raise InputError(f"{_where(design, 'measure')} applies to the objectives "
                             f"{', '.join(MEASURED_OBJECTIVES)}; the objective is "
                             f"{spec.objective!r}.")
        try:
            measure = Measure.parse(spec.measure)
        except InputError as err:
            raise InputError(f"{_where(design, 'measure')}: {err.message}") from err
        options = (("measure", f"{measure.name}/{measure.tuning}"),)
    return Problem(design, names=tuple(names), bounds=tuple(bounds), objective=spec.objective,
                   constraints=tuple(constraints),
                   integer=tuple(n for n in names if n in INTEGER_PARAMETERS),
                   objective_options=options)


@dataclass(frozen=True, kw_only=True)
class DesignStudy:
    """The optimisation a design asks for, run.

    Attributes
    ----------
    problem : Problem
        What was optimised.
    result : OptimisationResult
        The optimum.
    at_design : float
        The objective at the design's own parameter values (e.g. the paper's 4 cm).
    design_values : dict of str to float
        Those values [SI].
    sensitivity : list of dict
        :func:`~wptskin.optimise.run.sensitivity` around the optimum.
    pareto : ParetoFront or None
        The front of the two objectives the design names, if any.
    """

    problem: Problem
    result: OptimisationResult
    at_design: float
    design_values: dict
    sensitivity: list
    pareto: ParetoFront | None = None

    @property
    def gain(self) -> float:
        """Objective at the optimum minus at the design's values."""
        return self.result.objective - self.at_design


def _design_values(design: Design, names) -> dict:
    """The design's own value of each parameter [SI]."""
    from wptskin.sweep.parameters import parameters_for

    table = parameters_for(design)
    out = {}
    for name in names:
        parameter = table[name]
        part = getattr(design, parameter.part)
        if parameter.part == "units":
            out[name] = float(part[parameter.fields[0]].position)
        elif not parameter.fields:
            out[name] = float(part)
        else:
            out[name] = float(getattr(part, parameter.fields[0]))
    return out


def design_study(design: Design, workers=None, scheduler=None, cache=None,
                 progress: bool = True) -> DesignStudy:
    """Run the design's ``[optimise]`` table.

    The optimum, the objective at the design's own point, the gain, the sensitivity
    around the optimum and the Pareto front the table asks for.

    Parameters
    ----------
    design : Design
        A design with an ``[optimise]`` table.
    workers, scheduler, cache, progress
        As for :func:`~wptskin.optimise.run.optimise`.

    Returns
    -------
    DesignStudy
    """
    problem = problem_from_design(design)
    spec = design.optimise
    result = optimise(problem, spec.method, seed=spec.seed, maxiter=spec.maxiter,
                      popsize=spec.popsize, workers=workers, scheduler=scheduler,
                      cache=cache, progress=progress)
    values = _design_values(design, problem.names)
    x0 = [min(max(values[n], lo), hi) for n, (lo, hi) in zip(problem.names, problem.bounds,
                                                            strict=True)]
    own = evaluate(problem, x0, cache=cache)
    sens = sensitivity(problem, result, workers=workers, scheduler=scheduler, cache=cache)
    front = None
    if spec.pareto is not None:
        first, second = spec.pareto
        if first not in OBJECTIVES or second not in {**OBJECTIVES, **COSTS}:
            raise InputError(f"{_where(design, 'pareto')} must name an objective and an "
                             f"objective or cost ({', '.join(COSTS)}); got "
                             f"{list(spec.pareto)}.")
        # the front's efficiency in the same measure as the objective's
        options = problem.objective_options if first in MEASURED_OBJECTIVES else ()
        pair = Problem(design, names=problem.names, bounds=problem.bounds, objective=first,
                       constraints=problem.constraints, integer=problem.integer,
                       objective_options=options)
        front = pareto_front(pair, second, n=spec.samples, seed=spec.seed, workers=workers,
                             scheduler=scheduler, cache=cache, progress=progress)
    return DesignStudy(problem=problem, result=result, at_design=float(own.objective),
                       design_values=values, sensitivity=sens, pareto=front)
