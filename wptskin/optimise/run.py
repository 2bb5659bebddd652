"""Optimise a design's parameters for an objective, under constraints, resumably.

A :class:`Problem` names the design, the parameters to vary (the names of
:func:`~wptskin.sweep.parameters.parameters_for`: ``tx.width``, ``rx.turns``,
``unit.<name>.position``, ...), their bounds [SI], the objective to *maximise* (a name of
:data:`~wptskin.optimise.objectives.OBJECTIVES` or a function of a design) and the
constraints, ``(name, limit)`` pairs of :data:`~wptskin.optimise.constraints.CONSTRAINTS`.

:func:`evaluate` is the pure function of one point: the design with the parameters
applied, the objective, the constraint margins, and the cost the optimiser minimises:

- feasible (every margin >= 0): ``cost = -objective``;
- infeasible: ``cost = penalty + sum of the violations`` (in the constraints' own units),
  so every infeasible design is worse than every feasible one (for objectives smaller
  than ``penalty`` in magnitude, as all of :data:`OBJECTIVES` are) and, among
  infeasible ones, the less violated is better;
- failing (the parameters make an invalid design, or a
  :class:`~wptskin.errors.WptskinError` while evaluating it, or a non-finite objective):
  ``cost = 2 penalty``; the message is kept.

Integer parameters (``Problem.integer``: turns, ...) are rounded to whole numbers and all
others to 12 significant digits before they are applied, so an evaluation is a function
of the rounded point alone, which is also the key of its cache entry.

:func:`optimise` runs :func:`scipy.optimize.differential_evolution` (global, seeded,
``updating="deferred"`` so that each generation's population is evaluated as one batch:
serially, in local processes, or on a dask cluster, with identical results) or
:func:`scipy.optimize.minimize` (``"Powell"`` or ``"Nelder-Mead"`` within the bounds).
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
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
from collections.abc import Callable, Mapping
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
from scipy.optimize import differential_evolution, minimize

import wptskin
from wptskin import _validate
from wptskin.design import Design, design_digest
from wptskin.errors import FileFormatError, InputError, WptskinError
from wptskin.iotools.atomic import atomic_path
from wptskin.optimise.constraints import CONSTRAINTS
from wptskin.optimise.objectives import COSTS, OBJECTIVES
from wptskin.runtime.pool import pool_context
from wptskin.runtime.progress import progress as progress_bar
from wptskin.sweep.parameters import apply_parameters, check_parameters

__all__ = ["Problem", "Evaluation", "OptimisationResult", "evaluate", "optimise",
           "sensitivity", "METHODS", "LOCAL_METHODS"]

#: The optimisation methods of :func:`optimise`.
METHODS = ("differential_evolution", "local")
#: The :func:`scipy.optimize.minimize` methods of ``method="local"``.
LOCAL_METHODS = ("Powell", "Nelder-Mead")

_DIGITS = 12  # significant digits a non-integer parameter is rounded to


def _objective_name(objective) -> str:
    if isinstance(objective, str):
        return objective
    module = getattr(objective, "__module__", None) or type(objective).__module__
    name = getattr(objective, "__qualname__", None) or type(objective).__qualname__
    return f"{module}.{name}"


def _float(value, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(f"{what} must be a finite number; got {value!r}.")
    if not np.isfinite(value):
        raise InputError(f"{what} must be a finite number; got {value!r}.")
    return float(value)


@dataclass(frozen=True)
class Problem:
    """What to optimise: parameters, bounds, objective, constraints.

    Parameters
    ----------
    design : Design
        The starting design; the other fields' values replace its parameters.
    names : sequence of str
        The parameters to vary (:func:`~wptskin.sweep.parameters.parameters_for`).
    bounds : sequence of (float, float)
        ``(low, high)`` per parameter, in SI units of the parameter [m, 1, V, ...].
    objective : str or callable
        The quantity to maximise: a name of :data:`OBJECTIVES` (or of :data:`COSTS`,
        for a Pareto front's second objective), or ``f(design, **objective_options) ->
        float``; a function must be defined at module level to run in other processes,
        and is identified in the cache by its module and name only.
    constraints : sequence of (str, float), optional
        ``(name, limit)`` of :data:`CONSTRAINTS` (``("max_mass", 0.05)``: 50 g); each
        name at most once.
    integer : sequence of str, optional
        Parameters rounded to whole numbers before they are applied (``tx.turns``).
    objective_options : mapping, optional
        Keyword arguments of the objective (``{"steps": 8}``); JSON-representable.
    penalty : float, optional
        The cost of an infeasible design before its violations are added (a failing
        design costs twice this); it must exceed the magnitude of any objective value.

    Raises
    ------
    InputError
        For an unknown parameter, objective or constraint (with the closest name), bounds
        that are not finite with low < high, integer names not among ``names``, or a
        non-positive penalty.
    """

    design: Design
    names: tuple
    bounds: tuple
    objective: str | Callable = "link_efficiency"
    constraints: tuple = ()
    integer: tuple = ()
    objective_options: tuple = field(default=())
    penalty: float = 1e3

    def __post_init__(self) -> None:
        if not isinstance(self.design, Design):
            raise InputError(f"`design` must be a Design; got {self.design!r}.")
        names = (self.names,) if isinstance(self.names, str) else tuple(self.names)
        if not names or len(set(names)) != len(names):
            raise InputError(f"`names` must be distinct parameter names, at least one; got "
                             f"{list(names)}.")
        check_parameters(self.design, names)
        bounds = tuple(tuple(b) for b in self.bounds)
        if len(bounds) != len(names) or any(len(b) != 2 for b in bounds):
            raise InputError(f"`bounds` must give one (low, high) per parameter "
                             f"({len(names)}); got {list(self.bounds)}.")
        bounds = tuple((_float(lo, f"the low bound of `{n}`"),
                        _float(hi, f"the high bound of `{n}`"))
                       for n, (lo, hi) in zip(names, bounds, strict=True))
        for n, (lo, hi) in zip(names, bounds, strict=True):
            if not lo < hi:
                raise InputError(f"`bounds` of `{n}` must have low < high; got ({lo:g}, "
                                 f"{hi:g}).")
        integer = (self.integer,) if isinstance(self.integer, str) else tuple(self.integer)
        unknown = [n for n in integer if n not in names]
        if unknown:
            raise InputError(f"`integer` must name parameters of the problem ({list(names)});"
                             f" got {unknown}.")
        for n, (lo, hi) in zip(names, bounds, strict=True):
            if n in integer and math.floor(hi) < math.ceil(lo):
                raise InputError(f"`bounds` of the integer parameter `{n}` must contain a "
                                 f"whole number; got ({lo:g}, {hi:g}).")
        if isinstance(self.objective, str):
            _known(self.objective, {**OBJECTIVES, **COSTS}, "objective")
        elif not callable(self.objective):
            raise InputError(f"`objective` must be an objective name or a function of a "
                             f"design; got {self.objective!r}.")
        constraints = tuple(tuple(c) for c in self.constraints)
        for c in constraints:
            if len(c) != 2:
                raise InputError(f"`constraints` must be (name, limit) pairs; got {c!r}.")
            _known(c[0], CONSTRAINTS, "constraint")
        constraints = tuple((str(name), _float(limit, f"the limit of `{name}`"))
                            for name, limit in constraints)
        seen = [c[0] for c in constraints]
        if len(set(seen)) != len(seen):
            raise InputError(f"`constraints` must name each constraint once; got {seen}.")
        options = self.objective_options
        options = tuple(sorted(dict(options).items())) if options else ()
        try:
            json.dumps(options)
        except TypeError as err:
            raise InputError(f"`objective_options` must be JSON-representable; got "
                             f"{dict(options)!r} ({err}).") from err
        penalty = _float(self.penalty, "`penalty`")
        if penalty <= 0:
            raise InputError(f"`penalty` must be positive; got {penalty:g}.")
        for name, value in (("names", names), ("bounds", bounds), ("integer", integer),
                            ("constraints", constraints), ("objective_options", options),
                            ("penalty", penalty)):
            object.__setattr__(self, name, value)

    @property
    def objective_name(self) -> str:
        """The objective's registry name, or ``module.qualname`` of a function."""
        return _objective_name(self.objective)

    def objective_function(self) -> Callable:
        """The objective as a function of a design."""
        if isinstance(self.objective, str):
            return {**OBJECTIVES, **COSTS}[self.objective]
        return self.objective

    def point(self, x) -> dict:
        """The rounded point: ``{name: value}`` [SI], integers whole, others to 12 digits.

        Parameters
        ----------
        x : mapping or sequence of float
            Values by name, or in the order of ``names``.

        Returns
        -------
        dict of str to float
        """
        if isinstance(x, Mapping):
            missing = [n for n in self.names if n not in x]
            extra = [n for n in x if n not in self.names]
            if missing or extra:
                raise InputError(f"`x` must give exactly the parameters {list(self.names)}; "
                                 f"got {list(x)}.")
            values = [x[n] for n in self.names]
        else:
            values = list(np.asarray(x, dtype=float).reshape(-1))
            if len(values) != len(self.names):
                raise InputError(f"`x` must have one value per parameter "
                                 f"({len(self.names)}); got {len(values)}.")
        out = {}
        for n, v in zip(self.names, values, strict=True):
            v = _float(v, f"the value of `{n}`")
            out[n] = float(round(v)) if n in self.integer else float(f"{v:.{_DIGITS}g}")
        return out

    def digest(self) -> str:
        """A SHA-256 (hex) of the problem: its design, parameters, bounds and evaluation."""
        text = json.dumps({"design": design_digest(self.design), "names": self.names,
                           "bounds": self.bounds, "integer": self.integer,
                           "evaluation": self._evaluation_digest}, sort_keys=True)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    @cached_property
    def _evaluation_digest(self) -> str:
        """A SHA-256 (hex) of how a design is evaluated.

        The objective, its options, the constraints, the penalty and the code (wptskin's
        version and the sha256 of its source).
        """
        from wptskin.runtime.cache import code_digest

        text = json.dumps({"objective": self.objective_name,
                           "options": self.objective_options,
                           "constraints": self.constraints, "penalty": self.penalty,
                           "wptskin": wptskin.__version__, "code": code_digest()},
                          sort_keys=True)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def key(self, point: dict) -> str:
        """The cache key of a rounded point (:meth:`point`): the design it evaluates, and how.

        The key hashes the design with the point's parameters applied, not the problem's
        own design, so two problems that evaluate the same design (their designs differing
        only in the parameters, e.g. a report after the TX width was edited) share it. A
        point whose parameters cannot be applied is keyed by the problem and the point.
        """
        try:
            design = design_digest(apply_parameters(self.design, point))
        except WptskinError:
            design = json.dumps({"problem": self.digest(),
                                 "x": [repr(point[n]) for n in self.names]})
        text = json.dumps({"evaluation": self._evaluation_digest, "design": design})
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _known(name, allowed, what: str) -> None:
    if name not in allowed:
        import difflib

        close = difflib.get_close_matches(str(name), list(allowed), n=1, cutoff=0.6)
        hint = f" Did you mean `{close[0]}`?" if close else ""
        raise InputError(f"`{name}` must be a known {what}, one of "
                         f"{', '.join(sorted(allowed))}; it is not.{hint}")


@dataclass(frozen=True)
class Evaluation:
    """One evaluated point.

    Attributes
    ----------
    x : dict of str to float
        The rounded parameter values [SI].
    objective : float
        The objective [its unit]; NaN if the evaluation failed.
    margins : dict of str to float
        Each constraint's margin [its unit] (>= 0: satisfied); empty if it failed.
    feasible : bool
        Evaluated, and every margin >= 0.
    error : str
        Why it failed ("" if it did not).
    cost : float
        What the optimiser minimises (see the module's documentation).
    """

    x: dict
    objective: float
    margins: dict
    feasible: bool
    error: str
    cost: float

    def to_json(self) -> dict:
        """The evaluation as a JSON-representable dict (floats exact)."""
        return dataclasses.asdict(self)

    @classmethod
    def from_json(cls, data: dict) -> Evaluation:
        """The evaluation from :meth:`to_json`'s dict."""
        return cls(dict(data["x"]), float(data["objective"]), dict(data["margins"]),
                   bool(data["feasible"]), str(data["error"]), float(data["cost"]))


def evaluate(problem: Problem, x, cache=None) -> Evaluation:
    """Evaluate the problem at one point (a pure function of the rounded point).

    Parameters
    ----------
    problem : Problem
        The problem.
    x : mapping or sequence of float
        The parameter values [SI], by name or in the order of ``problem.names``.
    cache : str or path-like, optional
        A folder of cached evaluations (as for :func:`optimise`): the point is read from
        it if it was evaluated before, else evaluated and kept there.

    Returns
    -------
    Evaluation
        The objective, the constraint margins, feasibility and the optimiser's cost; a
        design that the parameters make invalid, or whose evaluation raises a
        :class:`~wptskin.errors.WptskinError`, is returned failed with the message.

    Examples
    --------
    >>> from wptskin.iotools import read_design
    >>> p = Problem(read_design("coil_designs/kanada2025.toml"), ["tx.width"],
    ...             [(0.02, 0.08)], constraints=[("max_mass", 0.06)])
    >>> e = evaluate(p, [0.04])
    >>> round(e.objective, 4), e.feasible, round(e.cost, 4)
    (0.7793, True, -0.7793)
    >>> evaluate(p, [-0.01]).error[:40]
    'the parameters tx.width = -0.01 m must g'
    """
    if cache is not None:
        with _Runner(problem, cache) as runner:
            return runner.evaluate_many([x])[0]
    point = problem.point(x)
    function = problem.objective_function()
    options = dict(problem.objective_options)
    try:
        design = apply_parameters(problem.design, point)
        value = float(function(design, **options))
        if not np.isfinite(value):
            raise InputError(f"the objective must be finite; got {value!r}.")
        margins = {name: float(CONSTRAINTS[name](design, limit))
                   for name, limit in problem.constraints}
    except WptskinError as err:
        return Evaluation(point, float("nan"), {}, False, str(err), 2 * problem.penalty)
    violation = sum(max(0.0, -m) for m in margins.values())
    feasible = all(m >= 0 for m in margins.values())
    cost = -value if feasible else problem.penalty + violation
    return Evaluation(point, value, margins, feasible, "", float(cost))


def _evaluate_point(problem: Problem, point: dict) -> Evaluation:
    return evaluate(problem, point)


# ---------------------------------------------------------------------------------------
# the cache and the parallel evaluation of batches


def _cache_path(folder: Path, key: str) -> Path:
    return folder / f"eval-{key}.json"


def _read_cached(folder: Path, key: str, point: dict) -> Evaluation | None:
    path = _cache_path(folder, key)
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        found = Evaluation.from_json(data["evaluation"])
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise FileFormatError(f"the cached evaluation must be one written by optimise; got "
                              f"{err}.", path=path) from err
    if data.get("key") != key:
        raise FileFormatError("the cached evaluation must be of the design and evaluation "
                              "its name says; it is not (remove the file).", path=path)
    return dataclasses.replace(found, x=dict(point))  # the same design, this problem's x


def _write_cached(folder: Path, key: str, evaluation: Evaluation) -> None:
    text = json.dumps({"format": "wptskin-optimise-evaluation", "key": key,
                       "evaluation": evaluation.to_json()}, sort_keys=True)
    with atomic_path(_cache_path(folder, key)) as tmp:
        with open(tmp, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())


class _Runner:
    """Evaluates batches of points: memo, disk cache, then serial / processes / dask."""

    def __init__(self, problem: Problem, cache=None, workers=None, scheduler=None,
                 progress: bool = False, total=None, callback=None, desc: str = "optimise"):
        if scheduler is not None and workers is not None:
            raise InputError(f"`workers` must not be given with a `scheduler` (the cluster "
                             f"has its own); got workers={workers!r}.")
        if scheduler is not None:
            import distributed

            if not isinstance(scheduler, str | distributed.Client):
                raise InputError(f"`scheduler` must be a dask scheduler address or a "
                                 f"distributed.Client; got {scheduler!r}.")
        self.workers = 1 if workers is None and scheduler is None else (
            None if workers is None else _validate.count(workers, "workers"))
        self.problem, self.scheduler, self.callback = problem, scheduler, callback
        self.folder = None
        if cache is not None:
            self.folder = Path(os.fspath(cache))
            if self.folder.exists() and not self.folder.is_dir():
                raise InputError(f"`cache` must be a directory; got {str(self.folder)!r}, "
                                 f"a file.")
            self.folder.mkdir(parents=True, exist_ok=True)
            for stale in self.folder.glob(".eval-*"):  # temporary files of a killed run
                stale.unlink(missing_ok=True)
        self.memo: dict[str, Evaluation] = {}
        self.history: list[Evaluation] = []
        self.n_computed = 0
        self.best: Evaluation | None = None
        self._executor = None
        self._client = None
        self._own_client = False
        self.bar = progress_bar(None, desc, "eval", total=total) if progress else None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self) -> None:
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None
        if self._client is not None and self._own_client:
            self._client.close()
        self._client = None
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def _store(self, key: str, evaluation: Evaluation) -> None:
        if self.folder is not None:
            _write_cached(self.folder, key, evaluation)
        self.memo[key] = evaluation
        self.n_computed += 1

    def _compute(self, todo: list[tuple[str, dict]]) -> None:
        """Compute and store the points of ``todo`` (keys distinct, none known yet)."""
        if not todo:
            return
        if self.scheduler is not None:
            self._compute_dask(todo)
        elif self.workers == 1 or len(todo) == 1 and self._executor is None:
            for key, point in todo:
                self._store(key, evaluate(self.problem, point))
        else:
            self._compute_pool(todo)

    def _compute_pool(self, todo) -> None:
        if self._executor is None:
            context = pool_context()
            if context.get_start_method() == "fork":
                # the first point in this process loads the kernels the workers inherit
                key, point = todo[0]
                self._store(key, evaluate(self.problem, point))
                todo = todo[1:]
            workers = self.workers or os.cpu_count() or 1
            self._executor = ProcessPoolExecutor(max_workers=workers, mp_context=context)
        pending = {self._executor.submit(_evaluate_point, self.problem, p): k for k, p in todo}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for future in sorted(done, key=pending.get):
                self._store(pending.pop(future), future.result())

    def _compute_dask(self, todo) -> None:
        import distributed

        if self._client is None:
            if isinstance(self.scheduler, str):
                self._client, self._own_client = distributed.Client(self.scheduler), True
            else:
                self._client = self.scheduler
        futures = {self._client.submit(_evaluate_point, self.problem, p, pure=False): k
                   for k, p in todo}
        try:
            for future in distributed.as_completed(list(futures)):
                self._store(futures[future], future.result())
        finally:
            self._client.cancel([f for f in futures if not f.done()])

    def evaluate_many(self, xs) -> list[Evaluation]:
        """Evaluate points (each a sequence in ``names`` order), in order, recorded."""
        points = [self.problem.point(x) for x in xs]
        keys = [self.problem.key(p) for p in points]
        todo = {}
        for key, point in zip(keys, points, strict=True):
            if key in self.memo or key in todo:
                continue
            found = None if self.folder is None else _read_cached(self.folder, key, point)
            if found is not None:
                self.memo[key] = found
            else:
                todo[key] = point
        self._compute(list(todo.items()))
        out = [self.memo[k] for k in keys]
        for evaluation in out:
            self.history.append(evaluation)
            if self.best is None or _better(evaluation, self.best):
                self.best = evaluation
            if self.bar is not None:
                self.bar.update(1)
            if self.callback is not None:
                self.callback(evaluation)
        if self.bar is not None and self.best is not None and self.best.feasible:
            self.bar.set_postfix(best=f"{self.best.objective:.6g}", refresh=False)
        return out

    def cost(self, x) -> float:
        """The optimiser's cost at one point."""
        return self.evaluate_many([x])[0].cost

    def map(self, function, xs) -> list[float]:
        """A map for ``differential_evolution(workers=...)``: the costs of a population.

        ``function`` is scipy's wrapper of :meth:`cost`; the batch is evaluated here
        directly, so that it can be spread over processes or a cluster.
        """
        try:
            return [e.cost for e in self.evaluate_many(list(xs))]
        except (TypeError, ValueError) as err:  # scipy would turn these into RuntimeError
            raise _AbortError(err) from err


class _AbortError(Exception):
    """Carries an error out of differential evolution's map unchanged."""


def _better(a: Evaluation, b: Evaluation) -> bool:
    """``a`` strictly better than ``b``: feasible first, then by cost."""
    return a.cost < b.cost


# ---------------------------------------------------------------------------------------
# the optimiser


@dataclass(frozen=True)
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


def _check_problem(problem) -> Problem:
    if not isinstance(problem, Problem):
        raise InputError(f"`problem` must be a Problem; got {problem!r}.")
    return problem


def _seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InputError(f"`seed` must be a non-negative whole number; got {seed!r}.")
    return int(seed)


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
    problem = _check_problem(problem)
    _validate.one_of(method, METHODS, "method")
    _validate.one_of(local_method, LOCAL_METHODS, "local_method")
    seed = _seed(seed)
    maxiter = _validate.count(maxiter, "maxiter")
    popsize = _validate.count(popsize, "popsize")
    tol = _float(tol, "`tol`")
    bounds = list(problem.bounds)
    start = None if x0 is None else np.array(list(problem.point(x0).values()))
    n = len(problem.names)
    total = (maxiter + 1) * popsize * n if method == "differential_evolution" else None
    with _Runner(problem, cache, workers, scheduler, progress, total, callback,
                 desc=f"optimise {problem.design.name}") as runner:
        if method == "differential_evolution":
            integrality = [name in problem.integer for name in problem.names]
            try:
                res = differential_evolution(
                    runner.cost, bounds, rng=seed, maxiter=maxiter, popsize=popsize, tol=tol,
                    polish=polish, updating="deferred", workers=runner.map, x0=start,
                    integrality=integrality if any(integrality) else None)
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
    return OptimisationResult(dict(best.x), best.objective, dict(best.margins),
                              best.feasible, len(runner.history), runner.n_computed,
                              tuple(runner.history), seed, label, str(res.message),
                              bool(res.success) and best.feasible, int(res.nit))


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
    problem = _check_problem(problem)
    if isinstance(x, OptimisationResult):
        x = x.x
    centre = problem.point(x)
    step = _float(rel_step, "`rel_step`")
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
    with _Runner(problem, cache, workers, scheduler) as runner:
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


