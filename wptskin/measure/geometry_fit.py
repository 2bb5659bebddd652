r"""Calibration by fitted geometry: design keys whose values make the model match.

Level 3, beside :mod:`wptskin.measure.calibrate`. Where the model's L differs from a measured
one, the physical correction is often the geometry the model was given, not a term
added to it: the TX of Kanada et al. measures 2.5 uH against the model's 2.874 uH, which
a series inductance could meet only by being negative (no lead has that), while turns
further apart give it. This module fits such keys (``tx.pitch``, ``rx.pitch``) to the
measured ``inductance`` of a design's :class:`~wptskin.design.Calibration`
(:func:`fit_targets`) and applies fitted keys to a design (:func:`with_geometry`); the
least-squares fit of :func:`wptskin.measure.calibrate.fit_calibration` frees the same keys, and
``layout.tx_rx_distance`` and ``layout.lateral_offset``, against a measured impedance
matrix.
The fitted design is an ordinary design with that geometry, so that bending, metal and
unit movement act on it as on any other.

Notes
-----
The bounds keep the turns apart and the winding a winding (:func:`pitch_bounds`):

- any winding: pitch >= 2 a (a the wire radius), below which neighbouring conductors
  would overlap;
- a planar winding: pitch < (s - 2 a) / (2 (n - 1)), s the shorter side of the outer
  turn and n the turns (rounded up), so that the inner turn keeps an opening wider than
  the wire;
- a stacked winding: pitch <= s / 2; further apart, the turns no longer form one skin
  coil.

The TX's L falls monotonically as its stacked turns part (their mutual inductance falls),
and a planar spiral's as its inner turns shrink, so a measured L within the range the
bounds allow has one pitch, found by Brent's method (``scipy.optimize.brentq``) to
:data:`PITCH_XTOL`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from scipy.optimize import brentq

from wptskin._display import Display
from wptskin.design import (
    RENAMED_FIT_PARAMETERS,
    TARGET_PARAMETERS,
    Calibration,
    Design,
    Winding,
    check_fit_parameters,
)
from wptskin.errors import InputError, warn_renamed
from wptskin.link import coil_inductance
from wptskin.units import format_quantity

__all__ = ["pitch_bounds", "with_geometry", "TargetFit", "fit_targets", "PITCH_XTOL"]

#: Absolute tolerance of a fitted pitch [m] (Brent's method): 1 pm, which changes the
#: TX's L by about 1e-16 H.
PITCH_XTOL = 1e-12


def pitch_bounds(winding: Winding, key: str = "pitch") -> tuple[float, float]:
    """The pitches a winding can be fitted within [m] (see the module notes).

    Parameters
    ----------
    winding : Winding
        The winding.
    key : str, optional
        Its key, for the message (``"tx.pitch"``).

    Returns
    -------
    (float, float)
        Lowest and highest pitch [m].

    Raises
    ------
    InputError
        For a winding of one turn, whose pitch does nothing.
    """
    rings = math.ceil(winding.turns - 1e-12)
    if rings < 2:
        raise InputError(f"`{key}` can be fitted only for a winding of two turns or more; "
                         f"got {winding.turns:g} turn.")
    a, short = winding.wire_radius, min(winding.length, winding.width)
    upper = (short - 2 * a) / (2 * (rings - 1)) * (1 - 1e-9) if winding.winding == "planar" \
        else short / 2
    return 2 * a, upper


def with_geometry(design: Design, values: dict, source: str | None = None) -> Design:
    """The design with fitted values of its geometric keys, each recorded.

    Parameters
    ----------
    design : Design
        The design.
    values : dict of str to float
        Fitted values [m] of ``"tx.pitch"``, ``"rx.pitch"``, ``"layout.tx_rx_distance"``
        (the TX-RX distance; ``"layout.distance"``, its old name, with a
        DeprecationWarning) and ``"layout.lateral_offset"``.
    source : str, optional
        Where they come from, for the calibration notes.

    Returns
    -------
    Design
        The design with the values written in, and in the TX's (``tx.pitch``) or the
        RX's (the others) :class:`~wptskin.design.Calibration` a ``geometry`` entry with
        the file's value; a measured L or R of that coil now belongs to the fitted
        winding (``measured_on``). A drive loop above a stacked TX's top turn keeps its
        height above that turn when ``tx.pitch`` changes.
    """
    changes, calibration = {}, dict(design.calibration)
    for key, value in values.items():
        if key in RENAMED_FIT_PARAMETERS:
            warn_renamed(f"with_geometry(values={{{key!r}: ...}})",
                         repr(RENAMED_FIT_PARAMETERS[key]))
            key = RENAMED_FIT_PARAMETERS[key]
        value = float(value)
        if key == "tx.pitch":
            old = design.tx.pitch
            changes["tx"] = dataclasses.replace(design.tx, pitch=value)
            loop, rise = design.drive_loop, math.ceil(design.tx.turns - 1e-12) - 1
            if (loop is not None and design.tx.winding == "stacked"
                    and loop.distance > rise * old):
                changes["drive_loop"] = dataclasses.replace(
                    loop, distance=loop.distance + rise * (value - old))
        elif key == "rx.pitch":
            old = design.rx.pitch
            changes["rx"] = dataclasses.replace(design.rx, pitch=value)
        elif key == "layout.tx_rx_distance":
            old = design.tx_rx_distance
            changes["tx_rx_distance"] = value
        elif key == "layout.lateral_offset":
            old = design.lateral_offset
            changes["lateral_offset"] = value
        else:
            raise InputError(f"`values` must have keys among 'tx.pitch', 'rx.pitch', "
                             f"'layout.tx_rx_distance', 'layout.lateral_offset'; got "
                             f"{key!r}.")
        side = "tx" if key == "tx.pitch" else "rx"
        cal = calibration.get(side, Calibration())
        earlier = {k: before for k, _, before in cal.geometry}
        entry = (key, value, earlier.get(key, old))  # the file's value, not an earlier fit's
        geometry = tuple(g for g in cal.geometry if g[0] != key) + (entry,)
        calibration[side] = dataclasses.replace(cal, geometry=geometry,
                                                source=source or cal.source)
    for side in ("tx", "rx"):  # the fitted winding is the one that was measured
        cal = calibration.get(side)
        if side in changes and cal is not None and cal.measured_on is not None:
            calibration[side] = dataclasses.replace(cal, measured_on=changes[side])
    return dataclasses.replace(design, calibration=calibration, **changes)


@dataclass(frozen=True, repr=False, kw_only=True)
class TargetFit(Display):
    """The geometry fitted to a design's measured L, with the L before and after.

    Attributes
    ----------
    design : Design
        The design with the fitted geometry (:func:`with_geometry`).
    values, initial : dict of str to float
        Fitted and file value of each key [m] (``"tx.pitch"``, ``"rx.pitch"``).
    bounds : dict of str to (float, float)
        The bounds each was fitted within [m] (:func:`pitch_bounds`).
    targets, model_before, model_after : dict of str to float
        Per coil (``"L_TX"``, ``"L_RX"``): the measured L, the model's with the file's
        geometry and with the fitted one [H] (the coil alone at the design frequency).
    source : str
        What was fitted to, for the notes.
    """

    _display_fields = ("values", "initial", "targets", "model_after")

    design: Design
    values: dict
    initial: dict
    bounds: dict
    targets: dict
    model_before: dict
    model_after: dict
    source: str = "its measured L"

    #: No measurement file: no ports, and no standard errors (the measured L has none).
    ports: tuple = ()
    errors = property(lambda self: {})
    at_bound: tuple = ()

    @property
    def residual_before(self) -> dict:
        """|L_model - L_measured| / L_measured per coil, file geometry [1]."""
        return {k: abs(self.model_before[k] / v - 1) for k, v in self.targets.items()}

    @property
    def residual_after(self) -> dict:
        """The same with the fitted geometry [1] (the solver's tolerance)."""
        return {k: abs(self.model_after[k] / v - 1) for k, v in self.targets.items()}

    @property
    def notes(self) -> tuple[str, ...]:
        """One line per fitted key, and the drive loop if it moved."""
        lines = []
        for key, value in self.values.items():
            coil = "L_" + key.split(".")[0].upper()
            lo, hi = self.bounds[key]
            lines.append(f"{key}: {format_quantity(value, 'mm', 5)} (file "
                         f"{format_quantity(self.initial[key], 'mm', 4)}, bounds "
                         f"{format_quantity(lo, 'mm', 3)} to {format_quantity(hi, 'mm', 3)})"
                         f" gives {coil} {format_quantity(self.model_after[coil], 'uH', 5)}, "
                         f"the measured {format_quantity(self.targets[coil], 'uH', 4)} (model "
                         f"{format_quantity(self.model_before[coil], 'uH', 4)} with the "
                         "file's)")
        loop = self.design.drive_loop
        if "tx.pitch" in self.values and loop is not None:
            lines.append(f"drive loop: {format_quantity(loop.distance, 'mm', 4)} above the "
                         "TX's first turn, kept as far above its top turn as in the file")
        return tuple(lines)


def fit_targets(design: Design, parameters=TARGET_PARAMETERS) -> TargetFit:
    """Fit the pitch of the TX or the RX so that its model has the measured L.

    Parameters
    ----------
    design : Design
        A design whose :class:`~wptskin.design.Calibration` gives the measured
        ``inductance`` of each coil fitted.
    parameters : sequence of str, optional
        Out of ``"tx.pitch"``, ``"rx.pitch"``.

    Returns
    -------
    TargetFit
        The fitted design keeps the measured L, which its link meets by the remainder
        of the fit in series (:meth:`wptskin.link.Link.calibration_terms`: of the order
        of 1e-16 H), and the measured R, met by an extra resistance against the fitted
        geometry's model R.

    Raises
    ------
    InputError
        A group other than these; a coil without a measured ``inductance``; a measured
        L that no pitch within the bounds gives (the message gives the range).
    """
    params = check_fit_parameters(parameters, measurement=False)
    f0 = design.frequency
    values, initial, bounds, targets, before, after = {}, {}, {}, {}, {}, {}
    for key in params:
        side = key.split(".")[0]
        cal = design.calibration.get(side)
        coil = f"L_{side.upper()}"
        if cal is None or cal.inductance is None:
            raise InputError(f"`calibration.{side}.inductance` must be given to fit "
                             f"'{key}' to it (the measured L of the coil alone); got none.")
        winding = getattr(design, side)
        lo, hi = pitch_bounds(winding, key)
        target = cal.inductance

        def gap(pitch, winding=winding, target=target):
            return coil_inductance(dataclasses.replace(winding, pitch=pitch), f0) - target

        at_lo, at_hi = gap(lo) + target, gap(hi) + target
        if not min(at_lo, at_hi) <= target <= max(at_lo, at_hi):
            raise InputError(
                f"`calibration.{side}.inductance` must lie within the L that '{key}' can "
                f"give, {format_quantity(min(at_lo, at_hi), 'uH', 4)} to "
                f"{format_quantity(max(at_lo, at_hi), 'uH', 4)} (pitch "
                f"{format_quantity(lo, 'mm', 3)} to {format_quantity(hi, 'mm', 3)}); got "
                f"{format_quantity(target, 'uH', 4)}. Leave '{key}' out to meet it by a "
                "series inductance instead.")
        pitch = float(brentq(gap, lo, hi, xtol=PITCH_XTOL, rtol=4 * 2.220446049250313e-16))
        values[key], initial[key], bounds[key] = pitch, winding.pitch, (lo, hi)
        targets[coil], before[coil] = target, coil_inductance(winding, f0)
        after[coil] = gap(pitch) + target
    fitted = with_geometry(design, values, "fitted to its measured L")
    return TargetFit(design=fitted, values=values, initial=initial, bounds=bounds,
                     targets=targets, model_before=before, model_after=after)
