"""What the disk cache's keys hold of a coil or a meshed body (private to wptskin.link).

An environment solve (:func:`wptskin.em.metal.metal_impedance`,
:func:`wptskin.em.halfspace_impedance`) and a coil's AC resistance are kept in the disk
cache (:func:`wptskin.runtime.cache.cached`) under a key made of everything they depend
on; these functions list those parts.
"""

from __future__ import annotations

import numpy as np

from wptskin.geometry import Filament

__all__ = ["plain_key_part", "coil_key_parts", "body_key_parts"]


def plain_key_part(value):
    """A number or array as the disk cache hashes it."""
    return value if isinstance(value, (int, float, complex, str)) else np.asarray(value)


def coil_key_parts(coil: Filament) -> tuple:
    """Everything of a coil an environment solve depends on, for the disk cache's key."""
    return (coil.points, coil.wire_radius, coil.closed, coil.conductor.conductivity,
            coil.conductor.relative_permeability,
            [(a.first, a.stop, a.center, a.radius, a.e1, a.e2, a.sweep) for a in coil.arcs])


def body_key_parts(body) -> tuple:
    """Everything of a meshed body its eddy currents depend on, for the disk cache's key."""
    return (body.nodes, body.edges, body.widths, body.thickness, body.conductor.conductivity,
            body.conductor.relative_permeability)
