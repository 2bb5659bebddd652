"""What to optimise: a design's parameters, their bounds, the objective and constraints.

A :class:`Problem` names the design, the parameters to vary (the names of
:func:`~wptskin.sweep.parameters.parameters_for`: ``tx.width``, ``rx.turns``,
``unit.<name>.position``, ...), their bounds [SI], the objective to *maximise* (a name of
:data:`~wptskin.optimise.objectives.OBJECTIVES` or a function of a design) and the
constraints, ``(name, limit)`` pairs of :data:`~wptskin.optimise.constraints.CONSTRAINTS`.

Integer parameters (``Problem.integer``: turns, ...) are rounded to whole numbers and all
others to 12 significant digits before they are applied (:meth:`Problem.point`), so an
evaluation (:func:`~wptskin.optimise.evaluation.evaluate`) is a function of the rounded
point alone, which is also the key of its cache entry (:meth:`Problem.key`).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Mapping
from dataclasses import KW_ONLY, dataclass, field
from functools import cached_property

import numpy as np

import wptskin
from wptskin.design import Design, design_digest
from wptskin.errors import InputError, WptskinError
from wptskin.optimise._checks import finite_float
from wptskin.optimise.constraints import CONSTRAINTS
from wptskin.optimise.objectives import COSTS, OBJECTIVES
from wptskin.sweep.parameters import apply_parameters, check_parameters

__all__ = ["Problem", "checked_problem"]

_DIGITS = 12  # significant digits a non-integer parameter is rounded to


def _objective_name(objective) -> str:
    if isinstance(objective, str):
        return objective
    module = getattr(objective, "__module__", None) or type(objective).__module__
    name = getattr(objective, "__qualname__", None) or type(objective).__qualname__
    return f"{module}.{name}"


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
    _: KW_ONLY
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
        bounds = tuple((finite_float(lo, f"the low bound of `{n}`"),
                        finite_float(hi, f"the high bound of `{n}`"))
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
        constraints = tuple((str(name), finite_float(limit, f"the limit of `{name}`"))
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
        penalty = finite_float(self.penalty, "`penalty`")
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
            v = finite_float(v, f"the value of `{n}`")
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


def checked_problem(problem) -> Problem:
    """``problem``, checked to be a :class:`Problem` (InputError if it is not)."""
    if not isinstance(problem, Problem):
        raise InputError(f"`problem` must be a Problem; got {problem!r}.")
    return problem
