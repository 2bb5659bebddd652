"""What a design asks of its studies, and the measured values it is compared with.

:class:`StudyOptions` is one ``[studies.NAME]`` table of a design file: whether the study
(a report section) runs and, for the studies that sweep something, the values it sweeps
(``None``: derived from the design by :mod:`wptskin.studies`). :class:`Reference` is the
``[reference]`` table: values measured on a built skin (a paper's, a bench's) that the
report sets beside the model's. A design without one is compared with nothing.
:class:`OptimiseSpec` is the ``[optimise]`` table: an optimisation the design asks for, as
written (checked and converted by :mod:`wptskin.optimise`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError

__all__ = ["StudyOptions", "CoilReference", "Reference", "OptimiseSpec", "STUDY_NAMES",
           "STUDY_SETTINGS"]

#: The report's sections, each a study a design file may configure or switch off.
STUDY_NAMES = ("summary", "geometry", "coils", "width", "distance", "bending", "objects",
               "fitting", "gait", "measurements", "power", "optimisation")

#: The settings each study takes besides ``enabled`` and ``values``, with their meaning.
STUDY_SETTINGS = {
    "fitting": ("segments", "draws", "alpha0", "quarter_length"),
    "gait": ("steps", "alpha0"),
}


@dataclass(frozen=True, kw_only=True)
class StudyOptions:
    """One study's table of a design file.

    Parameters
    ----------
    enabled : bool, optional
        Whether the study runs (its report section is written).
    values : tuple of float or None, optional
        The values it sweeps, in SI: TX widths (``width``), TX-RX distances
        (``distance``), bending radii (``bending``) [m]; None: derived from the design.
    settings : dict, optional
        Further settings by name (:data:`STUDY_SETTINGS`), SI; a missing key is derived.
    """

    enabled: bool = True
    values: tuple | None = None
    settings: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.values is not None:
            values = tuple(float(_validate.positive(v, "values")) for v in self.values)
            if not values:
                raise InputError("`values` must hold one or more lengths [m]; got none.")
            object.__setattr__(self, "values", values)

    def setting(self, name: str, default):
        """The setting ``name``, or ``default`` when the design file does not give it."""
        value = self.settings.get(name)
        return default if value is None else value


@dataclass(frozen=True, kw_only=True)
class CoilReference:
    """Measured values of one coil at the design frequency (each optional).

    Parameters
    ----------
    inductance : float or None
        [H].
    resistance : float or None
        AC resistance [ohm].
    quality_factor : float or None
        Q [1]; None with L and R given: omega L / R is shown instead.
    """

    inductance: float | None = None
    resistance: float | None = None
    quality_factor: float | None = None

    def __post_init__(self) -> None:
        for name, kind in (("inductance", "inductance"), ("resistance", "resistance"),
                           ("quality_factor", "dimensionless")):
            if getattr(self, name) is not None:
                _validate.positive(getattr(self, name), name, kind)

    @property
    def given(self) -> bool:
        """Whether any value is given."""
        return any(v is not None for v in (self.inductance, self.resistance,
                                           self.quality_factor))


def _fraction(value, name: str) -> float | None:
    """``value`` as a fraction in [0, 1], or None."""
    if value is None:
        return None
    value = float(value)
    if not (np.isfinite(value) and 0 <= value <= 1):
        raise InputError(f"`{name}` must be a fraction between 0 and 1 (60 % is 0.6); got "
                         f"{value!r}.")
    return value


@dataclass(frozen=True, kw_only=True)
class Reference:
    """Values measured on the built design, shown beside the model's in its report.

    Parameters
    ----------
    source : str
        Where the values come from (a paper, a bench log); shown with them.
    tx, rx : CoilReference, optional
        The coils' measured L, R, Q.
    efficiency : float or None, optional
        The measured maximum efficiency of the link at ``efficiency_distance`` [1].
    efficiency_distance : float or None, optional
        The TX-RX distance of that measurement [m]; None: the design's.
    measure : str, optional
        How that efficiency was measured (one sentence, shown with it).
    bending_minimum : float or None, optional
        The efficiency every bend of the bending experiment was measured above [1] (the
        lowest measured, or a bound the source gives).
    object_drops : dict of str to float, optional
        Measured efficiency drop per nearby object, by the objects study's names
        (``"metal pipe"``, ``"wood"``, ...) [1, a difference of efficiencies].
    input_power, delivered_power : float or None, optional
        Measured DC input of the amplifier and DC power delivered to all joint units [W].
    """

    source: str
    tx: CoilReference = field(default_factory=CoilReference)
    rx: CoilReference = field(default_factory=CoilReference)
    efficiency: float | None = None
    efficiency_distance: float | None = None
    measure: str = ""
    bending_minimum: float | None = None
    object_drops: dict = field(default_factory=dict)
    input_power: float | None = None
    delivered_power: float | None = None

    def __post_init__(self) -> None:
        if not self.source.strip():
            raise InputError("`source` must say where the reference values come from; got "
                             "an empty string.")
        object.__setattr__(self, "efficiency", _fraction(self.efficiency, "efficiency"))
        object.__setattr__(self, "bending_minimum",
                           _fraction(self.bending_minimum, "bending_minimum"))
        object.__setattr__(self, "object_drops", {
            str(k): _fraction(v, f"object_drops.{k}") for k, v in self.object_drops.items()})
        if self.efficiency_distance is not None:
            _validate.positive(self.efficiency_distance, "efficiency_distance")
        for name in ("input_power", "delivered_power"):
            if getattr(self, name) is not None:
                _validate.positive(getattr(self, name), name, "power")


@dataclass(frozen=True, kw_only=True)
class OptimiseSpec:
    """What a design file asks to optimise (checked and converted by wptskin.optimise).

    Parameters
    ----------
    objective : str
        The objective's name.
    parameters : dict of str to (str, str)
        Each parameter's bounds as written (quantities with units).
    constraints : dict of str to value
        Constraint names and their limits as written.
    method : str
        "differential_evolution" or "local".
    seed : int
        Random seed.
    maxiter : int
        Iterations (generations).
    popsize : int
        Population size multiplier of differential evolution.
    pareto : tuple of str or None
        Two objectives for a Pareto front.
    samples : int
        Designs sampled for the Pareto front.
    measure : str or None
        The measure of an efficiency objective (:mod:`wptskin.link.measures`, e.g.
        ``"pair_direct"``); None: how the design is driven.
    """

    objective: str
    parameters: dict
    constraints: dict = field(default_factory=dict)
    method: str = "differential_evolution"
    seed: int = 0
    maxiter: int = 20
    popsize: int = 8
    pareto: tuple | None = None
    samples: int = 32
    measure: str | None = None
