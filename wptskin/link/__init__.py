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

- :mod:`~wptskin.link.model`: :class:`Link`, Z(f) of a design's coils, their environment
  and tuning capacitors;
- :mod:`~wptskin.link.coils`: a winding alone (:func:`coil_alone`, :func:`coil_inductance`,
  :func:`coil_resistance`), what a calibration's measured L and R are compared with;
- :mod:`~wptskin.link.drive`: :func:`drive_configuration`, the TX driven directly or
  through the drive loop;
- :mod:`~wptskin.link.summary`: :func:`coil_parameters` and :func:`link_summary`, what
  the link achieves at the design frequency and across its band (:func:`design_band`);
- :mod:`~wptskin.link.measures`: the named measures of the efficiency;
- :mod:`~wptskin.link.bending` and :mod:`~wptskin.link.environment`: the link in
  postures and near metal.
"""

from wptskin.link.coils import coil_alone, coil_inductance, coil_resistance
from wptskin.link.drive import DriveConfiguration, drive_configuration
from wptskin.link.model import Link
from wptskin.link.summary import (
    BAND_TOLERANCE,
    CoilParameters,
    LinkSummary,
    coil_parameters,
    design_band,
    link_summary,
)

__all__ = ["Link", "CoilParameters", "coil_parameters", "coil_alone", "coil_inductance",
           "coil_resistance", "LinkSummary",
           "link_summary",
           "design_band",
           "DriveConfiguration", "drive_configuration", "BAND_TOLERANCE"]
