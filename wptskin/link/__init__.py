"""The pipeline from a design to the numbers a WPT designer decides with.

Level 3 of the API: named steps that call the checked functions of :mod:`wptskin.em` and
:mod:`wptskin.circuit` and hold no physics of their own (the pattern of pvlib's
``ModelChain``). :class:`Link` holds the coils of a design with their frequency-free
inductances and evaluates the impedance matrix at any frequencies; calibration from the
design file is applied here, explicitly, as terms added to the model (a series inductance
and resistance per coil, a factor on the TX-RX mutual inductance; the measured L and R
are met by such terms, computed once on the straight body in free space:
:meth:`Link.calibration_terms`), so that posture and metal act on the calibrated model as
on the model; it is reported in :attr:`Link.calibration_notes`.
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass, field

import numpy as np

from wptskin import _validate
from wptskin._display import Display
from wptskin.circuit.efficiency import max_efficiency_z
from wptskin.circuit.impedance import coil_impedance, with_capacitors
from wptskin.circuit.network import network_efficiency, network_max_efficiency
from wptskin.circuit.tuning import (
    BandCheck,
    band_check,
    ism_band,
    nearest_ism_band,
    round_to_e_series,
)
from wptskin.design import Calibration, Design
from wptskin.em import (
    ac_resistance,
    coupling_coefficients,
    dc_resistance,
    external_inductance,
    internal_inductance,
    mutual_inductance,
)
from wptskin.em.halfspace import halfspace_impedance
from wptskin.em.metal import metal_impedance
from wptskin.errors import InputError, WptskinWarning
from wptskin.geometry import Filament
from wptskin.runtime.cache import cached
from wptskin.units import format_quantity

__all__ = ["Link", "CoilParameters", "coil_parameters", "coil_alone", "coil_inductance",
           "coil_resistance", "LinkSummary",
           "link_summary",
           "design_band",
           "DriveConfiguration", "drive_configuration"]


@dataclass(frozen=True, eq=False)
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
        link = cls(design, placed, design.roles, mat, tuple(bodies))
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
        this by at most 0.4 % at their tightest bends (tests/test_link.py), and a fresh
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
        return _resistance(coil, freq, self.design.proximity)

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
        coils = [_coil_parts(c) for c in self.coils]
        if self.bodies:
            out += cached("metal", (coils, [_body_parts(b) for b in self.bodies], freq),
                          lambda: metal_impedance(self.coils, self.bodies, freq),
                          ("wptskin.em.metal",)).reshape(out.shape)
        if self.halfspace:
            layers, height = self.halfspace

            def solve():
                placed, surface = self.coils, height
                if height > 0:  # above the coils: mirror everything so the stack is below
                    placed, surface = [c.mirrored(0.0) for c in placed], -height
                return np.asarray(halfspace_impedance(placed, freq, layers, surface))

            parts = (coils, [tuple(map(_plain, layer)) for layer in layers], height, freq)
            out += cached("halfspace", parts, solve,
                          ("wptskin.em.halfspace",)).reshape(out.shape)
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


def coil_alone(winding, frequency: float, proximity: str = "exact") -> tuple[float, float]:
    """Self-inductance and AC resistance of a winding alone (no other coil, no metal).

    Parameters
    ----------
    winding : Winding
        The winding (:class:`wptskin.design.Winding`, placement-free).
    frequency : float
        Frequency [Hz].
    proximity : {"exact", "ferreira", "none"}, optional
        The proximity-effect model (:func:`wptskin.em.ac_resistance`; the design's
        ``proximity``).

    Returns
    -------
    (float, float)
        L [H] with the internal inductance at ``frequency``, and R [ohm] with skin and
        proximity effect: what a calibration's measured L and R are compared with.
        Each is kept (:func:`coil_inductance`, :func:`coil_resistance`).
    """
    return coil_inductance(winding, frequency), coil_resistance(winding, frequency,
                                                                proximity)


@functools.lru_cache(maxsize=64)
def coil_inductance(winding, frequency: float) -> float:
    """Self-inductance of a winding alone at ``frequency`` [H] (a memo of the last 64)."""
    coil = winding.filament("coil")
    return float(external_inductance(coil) + internal_inductance(coil, frequency))


@functools.lru_cache(maxsize=256)
def winding_resistance(winding, frequency: tuple, proximity: str = "exact") -> np.ndarray:
    """AC resistance of a winding alone at each frequency [ohm], shape (F,) (a memo).

    Parameters
    ----------
    winding : Winding
        The winding (placement-free).
    frequency : tuple of float
        Frequencies [Hz].
    proximity : {"exact", "ferreira", "none"}, optional
        The proximity-effect model (:func:`wptskin.em.ac_resistance`).
    """
    out = np.array(_resistance(winding.filament("coil"), np.array(frequency), proximity),
                   dtype=float).reshape(-1)
    out.setflags(write=False)
    return out


#: The modules that compute a coil's AC resistance (their source is in its cache key).
_RESISTANCE_MODULES = ("wptskin.em.resistance", "wptskin.em.multipole", "wptskin.em.proximity",
                       "wptskin.em.skin", "wptskin.em.wire", "wptskin.em.field",
                       "wptskin.em.inductance", "wptskin.em._segments", "wptskin.em._arcs")


def _resistance(coil: Filament, freq: np.ndarray, proximity: str) -> np.ndarray:
    """:func:`wptskin.em.ac_resistance` at each frequency [ohm], kept in the disk cache.

    The exact proximity solution takes seconds over a measurement's grid; a later run
    with the same coil, frequencies and code reads it back, bit for bit.
    """
    freq = np.atleast_1d(np.asarray(freq, dtype=float))
    return cached("resistance", (_coil_parts(coil), freq, proximity),
                  lambda: np.asarray(ac_resistance(coil, freq, proximity), dtype=float),
                  _RESISTANCE_MODULES)


@functools.lru_cache(maxsize=256)
def winding_length(winding) -> float:
    """Wire length of a winding [m] (a memo)."""
    return float(winding.filament("coil").length)


@functools.lru_cache(maxsize=64)
def coil_resistance(winding, frequency: float, proximity: str = "exact") -> float:
    """AC resistance of a winding alone at ``frequency`` [ohm] (a memo of the last 64)."""
    return float(_resistance(winding.filament("coil"), frequency, proximity)[0])


@dataclass(frozen=True, repr=False)
class CoilParameters(Display):
    """Lumped parameters of the coils of a design at one frequency.

    Attributes
    ----------
    names : tuple of str
        The coils: the TX first, then one RX per joint unit.
    frequency : float
        The frequency [Hz].
    inductance : ndarray, shape (n, n)
        Self (diagonal) and mutual inductances [H], internal inductance at ``frequency``,
        calibration applied.
    dc_resistance : ndarray, shape (n,)
        DC resistances of the model [ohm].
    skin_resistance : ndarray, shape (n,)
        AC resistances of the model with the skin effect only [ohm].
    resistance : ndarray, shape (n,)
        AC resistances with skin and proximity effect, calibration applied [ohm].
    calibration_notes : tuple of str
        What the design's calibration adds to the model (empty if nothing).
    """

    names: tuple[str, ...]
    frequency: float
    inductance: np.ndarray
    dc_resistance: np.ndarray
    skin_resistance: np.ndarray
    resistance: np.ndarray
    calibration_notes: tuple[str, ...] = ()

    @property
    def coupling(self) -> np.ndarray:
        """Coupling coefficients k_ij = M_ij / sqrt(L_i L_j), shape (n, n) [1]."""
        return coupling_coefficients(self.inductance)

    @property
    def quality_factor(self) -> np.ndarray:
        """Q_i = omega L_i / R_i with the full AC resistance, shape (n,) [1]."""
        return 2 * np.pi * self.frequency * np.diag(self.inductance) / self.resistance


def coil_parameters(design: Design, frequency=None, link: Link | None = None
                    ) -> CoilParameters:
    """L, M, R and Q of every coil of a design, placed for the straight body.

    Parameters
    ----------
    design : Design
        The design.
    frequency : float or str or pint.Quantity, optional
        Frequency [Hz]; the design's operating frequency by default.
    link : Link, optional
        A link already built from ``design`` (saves recomputing the inductances).

    Returns
    -------
    CoilParameters
    """
    freq = design.frequency if frequency is None else _validate.positive(
        frequency, "frequency", "frequency")
    link = Link.from_design(design) if link is None else link
    return CoilParameters(
        names=link.names,
        frequency=freq,
        inductance=link.inductance(freq)[0],
        dc_resistance=np.array([dc_resistance(c) for c in link.coils]),
        skin_resistance=np.array([ac_resistance(c, freq, "none")
                                  for c in link.coils]),
        resistance=link.resistance(freq)[0],
        calibration_notes=link.calibration_notes,
    )


def _frequencies(frequency) -> np.ndarray:
    """Frequencies [Hz] as a positive 1-D array (a scalar becomes one element)."""
    return np.atleast_1d(_validate.frequencies(frequency, positive=True)).reshape(-1)


@dataclass(frozen=True, repr=False)
class LinkSummary(Display):
    """What the link of a design achieves at its frequency.

    Attributes
    ----------
    parameters : CoilParameters
        L, M, R, Q of the coils (calibration applied).
    capacitances : dict of str to ndarray
        The design's tuning capacitors per coil: ``series``, ``parallel``,
        ``across_coil`` [F] (zeros without tuning).
    pair_efficiency : ndarray, shape (n_rx,)
        Maximum efficiency of the TX with each RX alone, the other RX removed [1].
    pair_load : ndarray, shape (n_rx,), complex
        The optimal load at each RX's port (after its tuning capacitor) for that [ohm].
    joint_efficiency : float
        Maximum total efficiency into all RX together, loads jointly optimal [1].
    joint_loads : ndarray, shape (n_rx,), complex
        Those optimal loads [ohm].
    joint_split : ndarray, shape (n_rx,)
        How the delivered power divides between the RX at that optimum [1].
    loop_pair_efficiency : ndarray or None
        With a drive loop: the maximum efficiency from the loop through the resonant TX
        to each RX alone [1].
    loop_joint_efficiency : float or None
        With a drive loop: the maximum total efficiency from the loop to all RX [1].
    load_efficiency : float or None
        Efficiency with every RX loaded by the design's load resistance [1] (from the
        drive loop when there is one).
    load_split : ndarray or None
        Power split at that load [1].
    input_impedance : complex or None
        Impedance the source sees at the TX port with those loads [ohm].
    band : BandCheck or None
        The efficiency across the design's band (:func:`design_band`: its own, else the
        ISM band holding its frequency) with the capacitors and loads held at their
        values at the design frequency (the design's load, else the joint optimum),
        against the requirement of staying within ``BAND_TOLERANCE`` of its value there;
        None when the design has no band.
    band_frequency, band_efficiency : ndarray, shape (F,)
        That efficiency on a grid over the band [Hz, 1] (empty without a band).
    rounding_cost : float or None
        With E-series capacitors: the maximum efficiency with exact capacitors minus the
        efficiency with the rounded ones at the same (exact-optimal) loads [1].
    """

    _display_fields = ("joint_efficiency", "loop_joint_efficiency", "pair_efficiency",
                       "loop_pair_efficiency", "pair_load", "band", "rounding_cost")

    parameters: CoilParameters
    capacitances: dict
    pair_efficiency: np.ndarray
    pair_load: np.ndarray
    joint_efficiency: float
    joint_loads: np.ndarray
    joint_split: np.ndarray
    loop_pair_efficiency: np.ndarray | None
    loop_joint_efficiency: float | None
    load_efficiency: float | None
    load_split: np.ndarray | None
    input_impedance: complex | None
    band: BandCheck | None
    band_frequency: np.ndarray
    band_efficiency: np.ndarray
    rounding_cost: float | None

    @property
    def best_joint_efficiency(self) -> float:
        """The joint maximum of the way the design is driven: through its loop, if any [1]."""
        return (self.loop_joint_efficiency if self.loop_joint_efficiency is not None
                else self.joint_efficiency)


def link_summary(design: Design, link: Link | None = None, *,
                 band: bool = True) -> LinkSummary:
    """Efficiencies and optimal loads of a design's link at its frequency.

    The steps: coil parameters (:func:`coil_parameters`); port impedance matrix with the
    tuning capacitors (:meth:`Link.impedance`); maximum efficiency of each TX-RX pair
    (:func:`wptskin.circuit.max_efficiency_z`) and of all RX jointly
    (:func:`wptskin.circuit.network_max_efficiency`), with the TX driven directly and,
    if the design has one, through the drive loop; the efficiency at the design's load
    (:func:`wptskin.circuit.network_efficiency`); the response over the ISM band; and
    the cost of rounding the capacitors to an E-series.

    Parameters
    ----------
    design : Design
        The design.
    link : Link, optional
        Its link (default: :meth:`Link.from_design`).
    band : bool, optional
        False leaves out the response over the band and the E-series rounding cost
        (``band``, ``band_frequency``, ``band_efficiency`` and ``rounding_cost`` empty),
        for callers that need only the efficiencies at the design frequency (a posture,
        an object, a sweep case).

    Returns
    -------
    LinkSummary
    """
    from wptskin.link.measures import efficiency

    link = Link.from_design(design) if link is None else link
    params = coil_parameters(design, link=link)
    f0 = np.array([design.frequency])
    direct = drive_configuration(link, f0, via_loop=False)
    z = direct.z[0]
    rx = link.indices("rx")
    pairs = [max_efficiency_z(link.impedance(f0, only=[0, i])[0]) for i in rx]
    joint = network_max_efficiency(z, 0, direct.loaded)
    used = drive_configuration(link, f0, via_loop=bool(link.indices("drive")))
    best = used.optimum()
    loop_pairs = loop_joint = None
    if used.via_loop:  # the capacitors of these coils without metal, as link.impedance
        bare = Link(design, link.coils, link.roles, link.external)
        loop_pairs = efficiency(link, "pair_loop/fixed", reference=bare)
        loop_joint = float(best.efficiency)
    load_eff = load_split = z_in = None
    if design.load_resistance is not None:
        at_load = used.efficiency(0, [design.load_resistance] * len(used.loaded))
        load_eff, load_split, z_in = (float(at_load.efficiency), at_load.power_split,
                                      complex(at_load.input_impedance))
    fixed = ([design.load_resistance] * len(used.loaded) if design.load_resistance is not None
             else list(np.asarray(best.loads).reshape(-1)))  # the design's, else optimal
    full, edges = band, (design_band(design) if band else None)
    band = None
    band_f = band_eta = np.empty(0)
    if edges is not None:
        band_f = np.linspace(edges[0], edges[1], BAND_POINTS)
        band_eta = np.asarray(drive_configuration(link, band_f, used.via_loop).efficiency(
            slice(None), fixed).efficiency, dtype=float)
        # against the efficiency at the design frequency itself (which a band the design
        # names need not hold), never one interpolated from the band's grid
        at_f0 = float(used.efficiency(0, fixed).efficiency)
        band = band_check(band_f, band_eta, lower=at_f0 - BAND_TOLERANCE, band=edges)
    rounding = None
    if full and design.tuning is not None and design.tuning.e_series is not None:
        exact = drive_configuration(link, f0, used.via_loop, exact=True)
        ideal = exact.optimum()
        rounded = used.efficiency(0, exact.optimal_loads())
        rounding = float(ideal.efficiency) - float(rounded.efficiency)
    return LinkSummary(params, link.capacitances(),
                       np.array([float(p.efficiency) for p in pairs]),
                       np.array([complex(p.load) for p in pairs]),
                       float(joint.efficiency), np.asarray(joint.loads, dtype=complex),
                       np.asarray(joint.power_split, dtype=float), loop_pairs, loop_joint,
                       load_eff, load_split, z_in, band, band_f, band_eta, rounding)


#: How far (absolute, in efficiency) the band check lets the efficiency fall below its
#: value at the design frequency.
BAND_TOLERANCE = 0.01

#: Frequencies of the band check's grid, edges included.
BAND_POINTS = 31


def design_band(design: Design) -> tuple[float, float] | None:
    """The band a design's link must work across [Hz], or None (with a warning).

    The design's own ``band`` if it names one, else the ISM band of the ITU Radio
    Regulations that holds the design frequency (:func:`wptskin.circuit.ism_band`).

    Warns
    -----
    WptskinWarning
        If the design names no band and its frequency lies in no ISM band (the nearest
        is named); the band check is then left out.
    """
    if design.band is not None:
        return design.band
    band = ism_band(design.frequency)
    if band is None:
        near = nearest_ism_band(design.frequency)
        warnings.warn(f"the design frequency {design.frequency / 1e6:g} MHz lies in no ISM "
                      f"band (the nearest is {near.low / 1e6:g}-{near.high / 1e6:g} MHz, "
                      f"{near.where}); no band check. Name the band the link must work "
                      "across with `design.band = [low, high]`.", WptskinWarning,
                      stacklevel=2)
        return None
    return (band.low, band.high)


@dataclass(frozen=True, repr=False)
class DriveConfiguration(Display):
    """Who is driven, who is loaded, and what terminates the rest, over frequencies.

    Attributes
    ----------
    via_loop : bool
        The drive loop drives the TX as a resonator (else the TX is driven directly).
    frequency : ndarray, shape (F,)
        Frequencies [Hz].
    z : ndarray, shape (F, n, n)
        Port impedance matrix of the coils taking part [ohm].
    driven : int
        Index (in ``z``) of the driven coil.
    loaded : list of int
        Indices of the loaded coils (the RX).
    termination_capacitance : dict
        Resonators and the capacitor that closes each [F].
    """

    via_loop: bool
    frequency: np.ndarray
    z: np.ndarray
    driven: int
    loaded: list
    termination_capacitance: dict

    def terminations_at(self, index):
        """Termination impedances at the frequencies selected by ``index`` [ohm]."""
        omega = 2 * np.pi * self.frequency[index]
        return {i: 1 / (1j * omega * c) for i, c in self.termination_capacitance.items()} or None

    def optimum(self, index=0):
        """network_max_efficiency at the selected frequency: the jointly optimal loads."""
        return network_max_efficiency(self.z[index], self.driven, self.loaded,
                                      self.terminations_at(index))

    def optimal_loads(self, index=0) -> list:
        """The jointly optimal load of every RX at the selected frequency [ohm]."""
        return list(np.asarray(self.optimum(index).loads).reshape(-1))

    def efficiency(self, index, loads):
        """network_efficiency at the selected frequencies with the given loads."""
        return network_efficiency(self.z[index], self.driven,
                                  dict(zip(self.loaded, loads, strict=True)),
                                  self.terminations_at(index))


def drive_configuration(link: Link, frequency, via_loop: bool, exact: bool = False
                        ) -> DriveConfiguration:
    """The TX driven directly (drive loop left out), or the loop driving the TX resonator.

    ``exact``: the capacitors not rounded to the design's E-series.
    """
    tx, rx = 0, link.indices("rx")
    if not via_loop:
        keep = [tx, *rx]
        z = link.impedance(frequency, exact=exact)[:, keep][:, :, keep]
        return DriveConfiguration(False, frequency, z, 0, list(range(1, len(keep))), {})
    caps = link.capacitances(exact)
    c_tx = caps["series"][tx] + caps["parallel"][tx]
    return DriveConfiguration(True, frequency, link.impedance(frequency, without=[tx],
                                                          exact=exact),
                          link.indices("drive")[0], rx, {tx: c_tx})


def _plain(value):
    """A number or array as the disk cache hashes it."""
    return value if isinstance(value, (int, float, complex, str)) else np.asarray(value)


def _coil_parts(coil: Filament) -> tuple:
    """Everything of a coil an environment solve depends on, for the disk cache's key."""
    return (coil.points, coil.wire_radius, coil.closed, coil.conductor.conductivity,
            coil.conductor.relative_permeability,
            [(a.first, a.stop, a.center, a.radius, a.e1, a.e2, a.sweep) for a in coil.arcs])


def _body_parts(body) -> tuple:
    """Everything of a meshed body its eddy currents depend on, for the disk cache's key."""
    return (body.nodes, body.edges, body.widths, body.thickness, body.conductor.conductivity,
            body.conductor.relative_permeability)
