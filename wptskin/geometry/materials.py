"""Conductor materials: conductivity and relative permeability.

The built-in materials are at 20 degC:

=================  =================  =====  ==============================================
name               conductivity       mu_r   source
=================  =================  =====  ==============================================
copper             5.80e7 S/m         1      IEC 60028 annealed copper standard (100 % IACS)
aluminium          3.77e7 S/m         1      pure aluminium, CRC Handbook of Chemistry and
                                             Physics (resistivity 2.65e-8 ohm m)
stainless_304      1.39e6 S/m         1      AISI 304 annealed, resistivity 7.2e-7 ohm m
                                             (austenitic: essentially non-magnetic)
galinstan          3.46e6 S/m         1      Ga68.5 In21.5 Sn10; T. Liu, P. Sen, C.-J. Kim,
                                             J. Microelectromech. Syst. 21 (2012) 443-450
=================  =================  =====  ==============================================

The paper behind wptskin prints 3.4e7 and 3.5e7 S/m for galinstan; those are ten times the
measured value and cannot give the paper's measured TX resistance of 1.5 ohm, so the
physical value is the default (see the reading notes of the paper).

Examples
--------
>>> conductor("copper").conductivity
58000000.0
>>> conductor("Aluminum").name
'aluminium'
>>> Conductor("brass", conductivity=1.5e7).relative_permeability
1.0
"""

from __future__ import annotations

from dataclasses import KW_ONLY, dataclass

from wptskin import _validate
from wptskin.errors import InputError

__all__ = ["Conductor", "COPPER", "ALUMINIUM", "STAINLESS_304", "GALINSTAN", "MATERIALS",
           "conductor"]


@dataclass(frozen=True)
class Conductor:
    """A conducting material.

    Parameters
    ----------
    name : str
        A short name, used in tables and error messages.
    conductivity : float or str or pint.Quantity
        Electrical conductivity [S/m].
    relative_permeability : float, optional
        Relative magnetic permeability of the material [1]; 1 for non-magnetic metals.
    """

    name: str
    _: KW_ONLY
    conductivity: float
    relative_permeability: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InputError(f"`name` must be a non-empty string; got {self.name!r}.")
        object.__setattr__(self, "conductivity",
                           _validate.positive(self.conductivity, "conductivity",
                                              "conductivity"))
        object.__setattr__(self, "relative_permeability",
                           _validate.at_least(self.relative_permeability, 1.0,
                                              "relative_permeability",
                                              why="diamagnetism is negligible here"))


COPPER = Conductor("copper", conductivity=5.80e7)
ALUMINIUM = Conductor("aluminium", conductivity=3.77e7)
STAINLESS_304 = Conductor("stainless_304", conductivity=1.39e6)
GALINSTAN = Conductor("galinstan", conductivity=3.46e6)

#: The built-in materials by name.
MATERIALS: dict[str, Conductor] = {m.name: m for m in (COPPER, ALUMINIUM, STAINLESS_304,
                                                         GALINSTAN)}

_ALIASES = {"aluminum": "aluminium", "stainless": "stainless_304", "ss304": "stainless_304",
            "stainless_steel_304": "stainless_304", "cu": "copper", "al": "aluminium"}


def conductor(spec: str | Conductor, extra: dict[str, Conductor] | None = None) -> Conductor:
    """Return a :class:`Conductor` from a name or pass a :class:`Conductor` through.

    Parameters
    ----------
    spec : str or Conductor
        A built-in material name (case-insensitive; ``"aluminum"`` and ``"ss304"`` are
        accepted spellings) or a :class:`Conductor`.
    extra : dict of str to Conductor, optional
        User-defined materials to look up first, for example those of a design file.

    Returns
    -------
    Conductor

    Raises
    ------
    InputError
        If the name is not known; the message lists the known names.
    """
    if isinstance(spec, Conductor):
        return spec
    known = {**MATERIALS, **(extra or {})}
    if isinstance(spec, str):
        key = spec.strip().lower().replace(" ", "_").replace("-", "_")
        key = _ALIASES.get(key, key)
        for name, material in known.items():
            if name.lower() == key:
                return material
    raise InputError(f"`conductor` must be a Conductor or one of "
                     f"{', '.join(map(repr, known))}; got {spec!r}.")
