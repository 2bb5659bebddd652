"""The design of a skin: what a design file describes, as plain SI data.

A :class:`Design` holds the TX winding, the RX winding carried by every joint unit, where
the units sit along the body, how far the RX coils are from the TX, and the operating
frequency. :meth:`Design.coils` places the coils for the straight body:

- the TX lies in the plane z = 0 (its stacked turns rise along +z), centred on the
  body's midpoint, long axis along x;
- the body runs along x from -L/2 (head) to +L/2 (tail), so a unit at arc length s from
  the head sits at x = s - L/2;
- each RX lies in the plane z = -``tx_rx_distance``, centred on its unit, parallel to
  the TX (both normals +z).

Readers of design files (:mod:`wptskin.iotools`) build this object; the physics layers
take the filaments it returns.

- :mod:`~wptskin.design.record`: :class:`Design` and :func:`design_digest`;
- :mod:`~wptskin.design.parts`: :class:`Winding`, :class:`JointUnit`, :class:`Tuning`,
  :class:`PowerSpec`, :class:`DriveLoop`, :class:`Metal`;
- :mod:`~wptskin.design.calibration`: :class:`Calibration`, :class:`FitRequest` and the
  parameter groups of a fit (:func:`check_fit_parameters`);
- :mod:`~wptskin.design.specs`: what a design asks of its studies (:class:`StudyOptions`,
  :class:`OptimiseSpec`) and the measured values it is compared with (:class:`Reference`).
"""

from wptskin.design.calibration import (
    COUPLING_PARAMETERS,
    FIT_PARAMETERS,
    GEOMETRY_PARAMETERS,
    REMOVED_FIT_PARAMETERS,
    RENAMED_FIT_PARAMETERS,
    TARGET_PARAMETERS,
    Calibration,
    FitRequest,
    check_fit_parameters,
)
from wptskin.design.parts import (
    COMPENSATIONS,
    METAL_KINDS,
    DriveLoop,
    JointUnit,
    Metal,
    PowerSpec,
    Tuning,
    Winding,
)
from wptskin.design.record import PROXIMITY_MODELS, Design, design_digest
from wptskin.design.specs import OptimiseSpec

__all__ = ["Winding", "JointUnit", "Tuning", "Calibration", "DriveLoop", "Metal", "Design",
           "COMPENSATIONS", "METAL_KINDS", "design_digest", "PowerSpec", "OptimiseSpec",
           "FitRequest", "check_fit_parameters", "FIT_PARAMETERS", "GEOMETRY_PARAMETERS",
           "COUPLING_PARAMETERS", "TARGET_PARAMETERS", "REMOVED_FIT_PARAMETERS",
           "RENAMED_FIT_PARAMETERS",
           "PROXIMITY_MODELS"]
