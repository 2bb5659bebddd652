"""Optimise a design's parameters for an objective, under constraints, resumably.

:func:`optimise` runs :func:`scipy.optimize.differential_evolution` (global, seeded,
``updating="deferred"`` so that each generation's population is evaluated as one batch:
serially, in local processes, or on a dask cluster, with identical results) or
:func:`scipy.optimize.minimize` (``"Powell"`` or ``"Nelder-Mead"`` within the bounds) on
a :class:`~wptskin.optimise.problem.Problem`, each point evaluated by
:func:`~wptskin.optimise.evaluation.evaluate`.
With ``cache=DIR`` every evaluation is written at once as ``DIR/eval-<hash>.json``
(through a temporary name and :func:`os.replace`); the hash covers the problem (design
contents, parameters, bounds, objective, constraints, penalty) and the rounded point. A
run interrupted at any point and started again with the same problem, seed and DIR
replays the cached evaluations (the optimiser being deterministic, it asks for the same
points) and computes only the rest: the total computed equals one uninterrupted run's and
the result is identical. Points asked for twice in one run are computed once.

The best design is the feasible evaluation of the history with the largest objective
(the first if tied), never an infeasible one; if no evaluation is feasible, the least
infeasible is returned with ``feasible=False`` and ``success=False``.
:func:`sensitivity` evaluates the objective around a point, one parameter at a time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import differential_evolution, minimize

from wptskin import _validate
from wptskin.errors import InputError
from wptskin.optimise._checks import checked_seed, finite_float
from wptskin.optimise.evaluation import BatchEvaluator
from wptskin.optimise.problem import Problem, checked_problem

__all__ = ["OptimisationResult", "optimise", "sensitivity", "METHODS", "LOCAL_METHODS"]

#: The optimisation methods of :func:`optimise`.
METHODS = ("differential_evolution", "local")
#: The :func:`scipy.optimize.minimize` methods of ``method="local"``.
LOCAL_METHODS = ("Powell", "Nelder-Mead")


@dataclass(frozen=True, kw_only=True)
class OptimisationResult:
    """The outcome of :func:`optimise`.

    Attributes
    ----------
    x : dict of str to float
        The best parameter values [SI] (rounded as evaluated).
    objective : float
        The objective there [its unit].
    margins : dict of str to float
        The constraint margins there [their units].
    feasible : bool
        Whether the best point satisfies every constraint (False only if no evaluated
        point did).
    n_evaluations : int
        Points the optimiser asked for (cached replays and repeats included).
    n_computed : int
        Evaluations actually computed in this run (not replayed from the cache or memo).
    history : tuple of Evaluation
        Every evaluation in the order the optimiser asked for them.
    seed : int
        The seed.
    method : str
        ``"differential_evolution"`` or ``"local:Powell"`` / ``"local:Nelder-Mead"``.
    message : str
        scipy's convergence message.
    success : bool
        scipy's success flag, and a feasible best point.
    nit : int
        Iterations (generations) scipy made.
    """

    x: dict
    objective: float
    margins: dict
    feasible: bool
    n_evaluations: int
    n_computed: int
    history: tuple
    seed: int
    method: str
    message: str
    success: bool
    nit: int

    def history_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The history as arrays, for plots.

        Returns
        -------
        (ndarray, ndarray, ndarray)
            ``x`` (n, n_parameters) [SI], ``objective`` (n,) (NaN where failed) and
            ``feasible`` (n,) bool.
        """
        names = list(self.x)
        xs = np.array([[e.x[n] for n in names] for e in self.history], dtype=float)
        return (xs.reshape(len(self.history), len(names)),
                np.array([e.objective for e in self.history], dtype=float),
                np.array([e.feasible for e in self.history], dtype=bool))


class _AbortError(Exception):
    """Carries an error out of differential evolution's map unchanged."""


def _population_costs(evaluator: BatchEvaluator):
    """A map for ``differential_evolution(workers=...)``: the costs of a population.

    Its ``function`` is scipy's wrapper of :meth:`BatchEvaluator.cost`; the batch is
    evaluated by ``evaluator`` directly, so that it can be spread over processes or a
    cluster.
    """
    def costs(function, xs) -> list[float]:
        try:
            return [e.cost for e in evaluator.evaluate_many(list(xs))]
        except (TypeError, ValueError) as err:  # scipy would turn these into RuntimeError
            raise _AbortError(err) from err
    return costs


def optimise(problem: Problem, method: str = "differential_evolution", seed: int = 0,
             maxiter: int = 30, popsize: int = 8, workers: int | None = None,
             scheduler=None, cache=None, progress: bool = True, x0=None, *,
             tol: float = 1e-3, polish: bool = False, local_method: str = "Powell",
             callback=None) -> OptimisationResult:
    """Maximise the problem's objective under its constraints.

    Parameters
    ----------
    problem : Problem
        The problem.
    method : {"differential_evolution", "local"}, optional
        Global: :func:`scipy.optimize.differential_evolution` (``updating="deferred"``;
        integer parameters through its ``integrality``). Local:
        :func:`scipy.optimize.minimize` with ``local_method`` within the bounds, from
        ``x0`` (default: the centre of the box).
    seed : int, optional
        The seed of differential evolution's random numbers (recorded, and unused, for a
        local run).
    maxiter : int, optional
        Generations (global) or iterations (local).
    popsize : int, optional
        Population size per parameter (global; the population is ``popsize`` times the
        number of parameters).
    workers : int, optional
        Local processes evaluating each generation; None or 1: in this process.
    scheduler : str or distributed.Client, optional
        Evaluate on a dask.distributed cluster: a scheduler address (its client closed at
        the end) or a client (left open).
    cache : path-like, optional
        A directory of evaluations; a re-run with it replays them (module documentation).
    progress : bool, optional
        A tqdm bar over the evaluations, with the best objective so far.
    x0 : mapping or sequence, optional
        A starting point [SI] (local) or a member of the initial population (global).
    tol : float, optional
        Differential evolution's relative convergence tolerance (scipy's default, 0.01, stops
        an efficiency near 0.8 once the population spreads less than 0.8 points).
    polish : bool, optional
        Polish the global result with L-BFGS-B (off by default: its finite differences
        straddle the penalty's step and the integer rounding). Its points are evaluated,
        cached and recorded like the others.
    local_method : {"Powell", "Nelder-Mead"}, optional
        The local method.
    callback : callable, optional
        ``callback(evaluation)`` after each evaluation is recorded; an exception it
        raises stops the run (the evaluations so far stay in the cache).

    Returns
    -------
    OptimisationResult
        The best feasible point and its objective, the evaluation count and history.

    Raises
    ------
    InputError
        For a bad method, seed, counts, ``workers`` with a ``scheduler``, a cache path
        that is a file, or ``x0`` of the wrong length.
    """
    problem = checked_problem(problem)
    _validate.one_of(method, METHODS, "method")
    _validate.one_of(local_method, LOCAL_METHODS, "local_method")
    seed = checked_seed(seed)
    maxiter = _validate.count(maxiter, "maxiter")
    popsize = _validate.count(popsize, "popsize")
    tol = finite_float(tol, "`tol`")
    bounds = list(problem.bounds)
    start = None if x0 is None else np.array(list(problem.point(x0).values()))
    n = len(problem.names)
    total = (maxiter + 1) * popsize * n if method == "differential_evolution" else None
    with BatchEvaluator(problem, cache, workers, scheduler, progress, total, callback,
                 desc=f"optimise {problem.design.name}") as runner:
        if method == "differential_evolution":
            integrality = [name in problem.integer for name in problem.names]
            try:
                res = differential_evolution(
                    runner.cost, bounds, rng=seed, maxiter=maxiter, popsize=popsize, tol=tol,
                    polish=polish, updating="deferred", workers=_population_costs(runner),
                    x0=start, integrality=integrality if any(integrality) else None)
            except _AbortError as abort:
                raise abort.args[0] from None
            label = method
        else:
            if start is None:
                start = np.array(list(problem.point([(lo + hi) / 2 for lo, hi in
                                                     bounds]).values()))
            res = minimize(runner.cost, start, method=local_method, bounds=bounds,
                           options={"maxiter": maxiter})
            label = f"local:{local_method}"
        best = min((e for e in runner.history), key=lambda e: e.cost)
    return OptimisationResult(x=dict(best.x), objective=best.objective,
                              margins=dict(best.margins), feasible=best.feasible,
                              n_evaluations=len(runner.history), n_computed=runner.n_computed,
                              history=tuple(runner.history), seed=seed, method=label,
                              message=str(res.message),
                              success=bool(res.success) and best.feasible, nit=int(res.nit))


def sensitivity(problem: Problem, x, rel_step: float = 0.05, workers: int | None = None,
                scheduler=None, cache=None) -> list[dict]:
    """The objective at ``x`` and with each parameter moved by +- ``rel_step`` of itself.

    Parameters
    ----------
    problem : Problem
        The problem.
    x : mapping or sequence of float, or OptimisationResult
        The point [SI] (the optimum, typically).
    rel_step : float, optional
        The relative step [1]; integer parameters move by at least 1. Points beyond the
        bounds are clipped to them.
    workers, scheduler, cache
        As for :func:`optimise`.

    Returns
    -------
    list of dict
        One row per parameter: ``parameter``, ``value`` [SI], ``objective`` (at x),
        ``minus``, ``objective_minus``, ``plus``, ``objective_plus`` (NaN where the
        design failed), ``feasible_minus``, ``feasible_plus``, and ``slope``: the change
        of the objective per relative change of the parameter, (objective_plus -
        objective_minus) / ((plus - minus) / value) [objective's unit].
    """
    problem = checked_problem(problem)
    if isinstance(x, OptimisationResult):
        x = x.x
    centre = problem.point(x)
    step = finite_float(rel_step, "`rel_step`")
    if not 0 < step < 1:
        raise InputError(f"`rel_step` must be between 0 and 1; got {step:g}.")
    points, moves = [dict(centre)], []
    for name, (lo, hi) in zip(problem.names, problem.bounds, strict=True):
        value = centre[name]
        delta = abs(value) * step
        if name in problem.integer:
            delta = max(1.0, float(round(delta)))
        minus, plus = max(lo, value - delta), min(hi, value + delta)
        moves.append((name, minus, plus))
        points += [{**centre, name: minus}, {**centre, name: plus}]
    with BatchEvaluator(problem, cache, workers, scheduler) as runner:
        evals = runner.evaluate_many([[p[n] for n in problem.names] for p in points])
    rows = []
    for i, (name, _, _) in enumerate(moves):
        low, high = evals[1 + 2 * i], evals[2 + 2 * i]
        value = centre[name]
        width = (high.x[name] - low.x[name]) / value if value else float("nan")
        slope = (high.objective - low.objective) / width if width else float("nan")
        rows.append({"parameter": name, "value": value, "objective": evals[0].objective,
                     "minus": low.x[name], "objective_minus": low.objective,
                     "plus": high.x[name], "objective_plus": high.objective,
                     "feasible_minus": low.feasible, "feasible_plus": high.feasible,
                     "slope": float(slope)})
    return rows


