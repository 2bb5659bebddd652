"""Evaluating a :class:`~wptskin.optimise.problem.Problem`: one point, or batches of them.

:func:`evaluate` is the pure function of one point: the design with the parameters
applied, the objective, the constraint margins, and the cost the optimiser minimises:

- feasible (every margin >= 0): ``cost = -objective``;
- infeasible: ``cost = penalty + sum of the violations`` (in the constraints' own units),
  so every infeasible design is worse than every feasible one (for objectives smaller
  than ``penalty`` in magnitude, as all of
  :data:`~wptskin.optimise.objectives.OBJECTIVES` are) and, among infeasible ones, the
  less violated is better;
- failing (the parameters make an invalid design, or a
  :class:`~wptskin.errors.WptskinError` while evaluating it, or a non-finite objective):
  ``cost = 2 penalty``; the message is kept.

A :class:`BatchEvaluator` evaluates batches of points for the optimiser and the Pareto
front: serially, in local processes, or on a dask cluster, with identical results. With
a cache folder every evaluation is written at once as ``DIR/eval-<hash>.json`` (through a
temporary name and :func:`os.replace`), the hash being the point's
:meth:`~wptskin.optimise.problem.Problem.key`, and read back instead of computed when
asked for again. Points asked for twice are computed once.
"""

from __future__ import annotations

import dataclasses
import json
import os
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wptskin import _validate
from wptskin.errors import FileFormatError, InputError, WptskinError
from wptskin.iotools.atomic import atomic_path
from wptskin.optimise.constraints import CONSTRAINTS
from wptskin.optimise.problem import Problem
from wptskin.runtime.blas import limit_to_one_blas_thread
from wptskin.runtime.pool import pool_context
from wptskin.runtime.progress import progress as progress_bar
from wptskin.sweep.parameters import apply_parameters

__all__ = ["Evaluation", "evaluate", "BatchEvaluator"]


@dataclass(frozen=True, kw_only=True)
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
        return cls(x=dict(data["x"]), objective=float(data["objective"]),
                   margins=dict(data["margins"]), feasible=bool(data["feasible"]),
                   error=str(data["error"]), cost=float(data["cost"]))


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
    >>> p = Problem(read_design("coil_designs/kanada2025.toml"), names=["tx.width"],
    ...             bounds=[(0.02, 0.08)], constraints=[("max_mass", 0.06)])
    >>> e = evaluate(p, [0.04])
    >>> round(e.objective, 4), e.feasible, round(e.cost, 4)
    (0.7793, True, -0.7793)
    >>> evaluate(p, [-0.01]).error[:40]
    'the parameters tx.width = -0.01 m must g'
    """
    if cache is not None:
        with BatchEvaluator(problem, cache) as runner:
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
        return Evaluation(x=point, objective=float("nan"), margins={}, feasible=False,
                          error=str(err), cost=2 * problem.penalty)
    violation = sum(max(0.0, -m) for m in margins.values())
    feasible = all(m >= 0 for m in margins.values())
    cost = -value if feasible else problem.penalty + violation
    return Evaluation(x=point, objective=value, margins=margins, feasible=feasible, error="",
                      cost=float(cost))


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


class BatchEvaluator:
    """Evaluates batches of points: memo, disk cache, then serial / processes / dask.

    A context manager (:meth:`close` on exit). :meth:`evaluate_many` records every point
    asked for in ``history`` (cached and repeated ones too), the ``best`` so far (lowest
    cost) and ``n_computed``, the evaluations actually computed.

    Parameters
    ----------
    problem : Problem
        The problem.
    cache : path-like, optional
        A directory of evaluations (``eval-<key>.json``); created if missing.
    workers : int, optional
        Local processes; None or 1 (without a ``scheduler``): in this process.
    scheduler : str or distributed.Client, optional
        Evaluate on a dask.distributed cluster (an address's client is closed on exit).
    progress : bool, optional
        A tqdm bar over the evaluations, with the best objective so far.
    total : int, optional
        The bar's expected number of evaluations.
    callback : callable, optional
        ``callback(evaluation)`` after each evaluation is recorded.
    desc : str, optional
        The bar's label.

    Raises
    ------
    InputError
        For ``workers`` with a ``scheduler``, a scheduler that is neither an address nor a
        client, or a cache path that is a file.
    """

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
        """Stop the worker processes, the cluster client (if it was opened here), the bar."""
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
            self._executor = ProcessPoolExecutor(max_workers=workers, mp_context=context,
                                                 initializer=limit_to_one_blas_thread)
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


def _better(a: Evaluation, b: Evaluation) -> bool:
    """``a`` strictly better than ``b``: feasible first, then by cost."""
    return a.cost < b.cost
