"""The link of a design: its coils, placed, and their impedance matrix Z(f).

:class:`Link` holds the coils of a design with their frequency-free inductances and
evaluates, at any frequencies, their inductance and resistance (calibration applied), the
impedance the metal bodies and a layered half-space add, the tuning capacitors of the
design and the port impedance matrix with them.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from wptskin import _validate
from wptskin.circuit.impedance import coil_impedance, with_capacitors
from wptskin.circuit.tuning import round_to_e_series
from wptskin.design import Calibration, Design
from wptskin.em import external_inductance, internal_inductance, mutual_inductance
from wptskin.em.halfspace import halfspace_impedance
from wptskin.em.metal import metal_impedance
from wptskin.errors import InputError, WptskinWarning
from wptskin.geometry import Filament
from wptskin.link._cache_keys import body_key_parts, coil_key_parts, plain_key_part
from wptskin.link.coils import (
    coil_inductance,
    coil_resistance,
    filament_resistance,
    winding_length,
    winding_resistance,
)
from wptskin.runtime.cache import cached
from wptskin.units import format_quantity

__all__ = ["Link", "SERIES_TOLERANCE"]


@dataclass(frozen=True, eq=False, kw_only=True)
class Link:
    """The coils of a design, placed, with what the frequency does not change.

    Build it with :meth:`from_design`.

    Attributes
    ----------
    design : Design
        The design.
    coils : tuple of Filament
        The TX, then one RX per joint unit, placed for the straight body.
    roles : tuple of str
        ``"tx"`` or ``"rx"`` for each coil.
    external : ndarray, shape (n, n)
        External self-inductances on the diagonal and mutual inductances off it [H].
    bodies : tuple of Body
        Conducting objects whose eddy currents change the coils' impedance
        (:func:`wptskin.em.metal.metal_impedance`); empty by default.
    halfspace : (layers, height) or None
        A layered half-space (:func:`wptskin.em.halfspace_impedance`) filling the space
        beyond the plane z = ``height`` [m]: above it if ``height`` > 0 (metal over the
        skin), below it otherwise.
    """

    design: Design
    coils: tuple[Filament, ...]
    roles: tuple[str, ...]
    external: np.ndarray
    bodies: tuple = ()
    halfspace: tuple | None = None
    _metal_cache: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_design(cls, design: Design, coils: list[Filament] | None = None,
                    bodies=()) -> Link:
        """Compute the frequency-free inductances of a design's coils.

        ``coils`` replaces the straight-body placement (for example coils on a bent body);
        ``bodies`` are conducting objects near them (e.g. ``design.bodies()``).
        """
        placed = tuple(design.coils() if coils is None else coils)
        n = len(placed)
        mat = np.empty((n, n))
        for i, ci in enumerate(placed):
            mat[i, i] = external_inductance(ci)
            for j in range(i + 1, n):
                mat[i, j] = mat[j, i] = mutual_inductance(ci, placed[j])
        link = cls(design=design, coils=placed, roles=design.roles, external=mat,
                   bodies=tuple(bodies))
        link._warn_unphysical_targets()
        return link

    @property
    def names(self) -> tuple[str, ...]:
        """Coil names."""
        return tuple(c.name for c in self.coils)

    def indices(self, role: str) -> list[int]:
        """Indices of the coils of a role: ``"tx"``, ``"rx"`` or ``"drive"``."""
        return [i for i, r in enumerate(self.roles) if r == role]

    def _calibration(self, i: int) -> Calibration:
        return self.design.calibration.get(self.roles[i], Calibration())

    def calibration_terms(self, i: int) -> tuple[float, float]:
        """The series inductance [H] and resistance [ohm] the calibration adds to coil i.

        The design's :class:`~wptskin.design.Calibration` terms, or, where it gives a
        measured value, the difference from the model of the winding it was measured on
        (``measured_on``) alone at the design frequency, on the straight body in free
        space: L_series = L_measured - L_model, R_extra = R_measured - R_model. They are
        constants of the design, the same in every posture and environment and when a
        sweep changes the winding, so the calibrated L and R change by the model's
        absolute change.
        """
        cal = self._calibration(i)
        series, extra = cal.series_inductance, cal.extra_resistance
        winding = cal.measured_on or (self.design.tx if self.roles[i] == "tx"
                                      else self.design.rx)
        f0 = self.design.frequency
        if cal.inductance is not None:
            series = cal.inductance - coil_inductance(winding, f0)
        if cal.resistance is not None:
            extra = cal.resistance - coil_resistance(winding, f0, self.design.proximity)
        return float(series), float(extra)

    def _warn_unphysical_targets(self) -> None:
        """Warn where a measured L is met by a negative series inductance."""
        for side in ("tx", "rx"):
            cal, index = self.design.calibration.get(side), self.indices(side)
            if cal is None or cal.inductance is None or not index:
                continue
            series, _ = self.calibration_terms(index[0])
            model = cal.inductance - series
            if series < -SERIES_TOLERANCE * model:  # beyond a geometry fit's remainder
                group = "tx.pitch" if side == "tx" else "rx.pitch"
                warnings.warn(
                    f"`calibration.{side}.inductance` "
                    f"({format_quantity(cal.inductance, 'uH', 4)}) is below the model's "
                    f"{format_quantity(model, 'uH', 4)}: it is met by "
                    f"{format_quantity(series, 'nH', 4)} in series, which no lead has; fit "
                    f"the geometry to it instead ([calibration.fit] parameters = "
                    f"[\"{group}\"]).", WptskinWarning, stacklevel=3)

    def inductance(self, frequency) -> np.ndarray:
        """Inductance matrices with the internal inductance at each frequency [H].

        Returns shape (F, n, n): the model's, plus each coil's calibrated series
        inductance on the diagonal (:meth:`calibration_terms`) and the calibration's
        factor on the TX-RX mutual inductances.
        """
        freq = _frequencies(frequency)
        mat = np.repeat(self.external[None], len(freq), axis=0)
        scale = self._coupling_scales()
        if np.any(scale != 1.0):
            mat = mat * scale
        for i, c in enumerate(self.coils):
            mat[:, i, i] = (self.external[i, i] + internal_inductance(c, freq)
                            + self.calibration_terms(i)[0])
            if np.any(mat[:, i, i] <= 0):
                raise InputError(f"the calibrated inductance of {c.name} must stay "
                                 f"positive; got {mat[:, i, i].min():.4g} H with "
                                 f"series_inductance {self.calibration_terms(i)[0]:.4g} H.")
        return mat

    def _coupling_scales(self) -> np.ndarray:
        """Factors on the TX-RX mutual inductances from the calibration, shape (n, n)."""
        n = len(self.coils)
        scale = np.ones((n, n))
        for i in self.indices("tx"):
            for j in self.indices("rx"):
                scale[i, j] = scale[j, i] = (self._calibration(i).coupling_scale
                                             * self._calibration(j).coupling_scale)
        return scale

    def resistance(self, frequency) -> np.ndarray:
        """AC resistance of each coil at each frequency, calibration applied [ohm], (F, n)."""
        freq = _frequencies(frequency)
        out = np.empty((len(freq), len(self.coils)))
        for i, c in enumerate(self.coils):
            extra = self.calibration_terms(i)[1]
            out[:, i] = self._model_resistance(i, freq) + extra
            if np.any(out[:, i] <= 0):
                raise InputError(f"the calibrated resistance of {c.name} must stay "
                                 f"positive; got {out[:, i].min():.4g} ohm with "
                                 f"extra_resistance {extra:.4g} ohm.")
        return out

    def _model_resistance(self, i: int, freq: np.ndarray) -> np.ndarray:
        """The model's AC resistance of coil ``i`` [ohm], shape (F,).

        A coil placed from the design's winding (straight, bent or on a stretched wall)
        keeps the winding's cross-section: its resistance is the winding's alone
        (:func:`winding_resistance`, solved once per winding and frequency grid) times
        its wire length over the winding's. Bending a skin conforms the winding; the
        exact solution on the bent coils of the shipped and example designs differs from
        this by at most 0.4 % at their tightest bends (tests/link/test_link.py), and a fresh
        solve per posture would cost seconds. Any other coil is solved as it is.
        """
        coil = self.coils[i]
        winding = {"tx": self.design.tx, "rx": self.design.rx}.get(self.roles[i])
        if self.roles[i] == "drive" and self.design.drive_loop is not None:
            winding = self.design.drive_loop.winding
        if winding is not None:
            ratio = coil.length / winding_length(winding)
            if 0.5 < ratio < 2:
                return ratio * winding_resistance(winding, tuple(freq.tolist()),
                                                  self.design.proximity)
        return filament_resistance(coil, freq, self.design.proximity)

    def coil_impedance(self, frequency) -> np.ndarray:
        """Impedance matrix of the coils, R + j omega L plus the metal's, (F, n, n) [ohm]."""
        freq = _frequencies(frequency)
        z = coil_impedance(freq, self.inductance(freq), self.resistance(freq))
        if self.bodies or self.halfspace:  # solved once per frequency grid: the costly step
            key = freq.tobytes()
            if key not in self._metal_cache:
                self._metal_cache[key] = self._environment(freq).reshape(z.shape)
            z = z + self._metal_cache[key]
        return z

    def _environment(self, freq) -> np.ndarray:
        """DZ of the metal bodies and the half-space at the frequencies, (F, n, n) [ohm].

        Over a grid narrower than 1 % (the ISM band) dZ is interpolated linearly between
        its values at the grid's ends: it varies like sqrt(f), so the error is below
        (span / f)^2 / 8, i.e. 2e-6 over the 6.78 MHz band.
        """
        if len(freq) > 2 and np.ptp(freq) < 0.01 * freq.mean():
            ends = self._environment(np.array([freq.min(), freq.max()]))
            t = ((freq - freq.min()) / np.ptp(freq))[:, None, None]
            return ends[0] + t * (ends[1] - ends[0])
        out = np.zeros((len(freq), len(self.coils), len(self.coils)), dtype=complex)
        coils = [coil_key_parts(c) for c in self.coils]
        if self.bodies:
            out += cached("metal", (coils, [body_key_parts(b) for b in self.bodies], freq),
                          lambda: metal_impedance(self.coils, self.bodies, freq),
                          ("wptskin.em.metal",)).reshape(out.shape)
        if self.halfspace:
            layers, height = self.halfspace

            def solve():
                placed, surface = self.coils, height
                if height > 0:  # above the coils: mirror everything so the stack is below
                    placed, surface = [c.mirrored(0.0) for c in placed], -height
                return np.asarray(halfspace_impedance(placed, freq, layers, surface))

            parts = (coils, [tuple(map(plain_key_part, layer)) for layer in layers], height, freq)
            out += cached("halfspace", parts, solve,
                          ("wptskin.em.halfspace", "wptskin.em._halfspace_kernel",
                           "wptskin.em._halfspace_layers")).reshape(out.shape)
        return out

    def capacitances(self, exact: bool = False, inductance=None) -> dict[str, np.ndarray]:
        """The tuning capacitors of the design: series, parallel, across the coil [F].

        Capacitors not fixed in the design resonate their coil's (calibrated) L at the
        tuning frequency: C = 1 / (omega^2 L), rounded to the design's E-series unless
        ``exact``. ``inductance``: the self-inductance of each coil to tune to, shape
        (n,) [H] (default the coils' own, without the environment; the effective L with
        metal near re-tunes to it: :mod:`wptskin.link.measures`).
        """
        n = len(self.coils)
        caps = {"series": np.zeros(n), "parallel": np.zeros(n), "across_coil": np.zeros(n)}
        tuning = self.design.tuning
        if tuning is None:
            return caps
        f0 = tuning.frequency or self.design.frequency
        self_l = (np.diag(self.inductance(f0)[0]) if inductance is None
                  else np.asarray(inductance, dtype=float))
        caps["across_coil"][0] = tuning.tx_self_capacitance
        for i, role in enumerate(self.roles):
            if role == "drive":  # the drive loop is wired to the amplifier, untuned
                continue
            kind = tuning.tx if role == "tx" else tuning.rx
            fixed = tuning.tx_capacitance if role == "tx" else tuning.rx_capacitance
            if kind != "none" and fixed is not None:
                caps[kind][i] = fixed
            elif kind != "none":
                value = 1 / ((2 * np.pi * f0) ** 2 * self_l[i])
                if tuning.e_series is not None and not exact:
                    value = float(round_to_e_series(value, tuning.e_series).value)
                caps[kind][i] = value
        return caps

    def impedance(self, frequency, without=(), exact: bool = False, only=None,
                  capacitances: dict | None = None) -> np.ndarray:
        """Port impedance matrix with the design's capacitors, shape (F, n, n) [ohm].

        ``without``: coil indices whose tuning capacitors are left out (a resonator whose
        capacitor is its termination); ``exact``: capacitors not rounded to an E-series;
        ``only``: the coil indices to keep, the others *removed* (not merely left open,
        which for a parallel-tuned coil would leave a resonant loop that absorbs power);
        the result is then (F, len(only), len(only)), in the order given;
        ``capacitances``: capacitors to use instead of the design's, in the form of
        :meth:`capacitances` (e.g. those of another link: :mod:`wptskin.link.measures`).
        """
        freq = _frequencies(frequency)
        caps = self.capacitances(exact) if capacitances is None else {
            kind: np.array(values, dtype=float) for kind, values in capacitances.items()}
        for i in without:
            caps["series"][i] = caps["parallel"][i] = 0.0
        z = self.coil_impedance(freq)
        if only is not None:
            keep = list(only)
            z = z[:, keep][:, :, keep]
            caps = {kind: values[keep] for kind, values in caps.items()}
        return with_capacitors(freq, z, **caps)

    @property
    def calibration_notes(self) -> tuple[str, ...]:
        """One line per calibrated coil: the fitted geometry and the terms added.

        For example ``"TX: tx.pitch fitted 7.06 mm (file 3 mm), L measured 2.5 µH met by
        the fitted geometry, R measured 1.5 Ω (model 1.14 Ω, straight, free space):
        +0.36 Ω in series"``.
        """
        notes = []
        for i, c in enumerate(self.coils):
            cal = self._calibration(i)
            if not cal.active:
                continue
            series, extra = self.calibration_terms(i)
            parts = [f"{key} fitted {format_quantity(value, 'mm', 4)} (file "
                     f"{format_quantity(before, 'mm', 4)})"
                     for key, value, before in cal.geometry]
            if cal.inductance is not None:
                model = cal.inductance - series
                text = (f"L measured {format_quantity(cal.inductance, 'uH', 4)}" + (
                    " met by the fitted geometry" if abs(series) <= SERIES_TOLERANCE * model
                    else f" (model {format_quantity(model, 'uH', 4)}, straight, free "
                         f"space): {_signed(series, 'nH')} in series"))
                parts.append(text)
            elif series:
                parts.append(f"L {_signed(series, 'nH')} in series")
            if series < -SERIES_TOLERANCE * abs(self.external[i, i]):
                parts.append("a negative series L: a correction of the model, not a lead's")
            if cal.resistance is not None:
                parts.append(f"R measured {format_quantity(cal.resistance, 'ohm', 4)} (model "
                             f"{format_quantity(cal.resistance - extra, 'ohm', 4)}, straight, "
                             f"free space): {_signed(extra, 'ohm')} in series")
            elif extra:
                parts.append(f"R {_signed(extra, 'ohm')} in series")
            if cal.coupling_scale != 1.0:
                parts.append(f"k to the {'RX' if self.roles[i] == 'tx' else 'TX'} x "
                             f"{cal.coupling_scale:.4g}")
            source = f" ({cal.source})" if cal.source else ""
            notes.append(f"{c.name}: " + ", ".join(parts) + source)
        return tuple(notes)


#: Relative size [1] below which a series inductance that meets a measured L is the
#: remainder of a geometry fit (its solver's tolerance), not a term of its own.
SERIES_TOLERANCE = 1e-6


def _signed(value: float, unit: str) -> str:
    """A value with its sign, e.g. ``"+0.25 Ω"``, ``"-374.2 nH"``."""
    return ("+" if value >= 0 else "") + format_quantity(value, unit, 4)



def _frequencies(frequency) -> np.ndarray:
    """Frequencies [Hz] as a positive 1-D array (a scalar becomes one element)."""
    return np.atleast_1d(_validate.frequencies(frequency, positive=True)).reshape(-1)
