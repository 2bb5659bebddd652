"""Input checks of the circuit functions: impedance matrices, two-ports, coil roles.

Each check takes the value and its name and returns it as the array the kernels use, or
raises :class:`~wptskin.errors.InputError` with the package's message template
("`name` must be <requirement>; got <value>."). Strings and quantities are converted by
the leaf validators (:mod:`wptskin._validate`), never here. Shared by
:mod:`~wptskin.circuit.efficiency`, :mod:`~wptskin.circuit.network`,
:mod:`~wptskin.circuit.twoport` and :mod:`~wptskin.circuit.tuning`.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping

import numpy as np

from wptskin import _validate
from wptskin.errors import InputError, WptskinWarning

__all__ = ["first_offending", "impedance_matrix", "two_port", "angular_frequency",
           "passive_impedance", "open_circuit_voltage", "check_broadcast", "side_pair",
           "lossy_input", "coil_mapping", "coil_index", "coil_roles", "stacked_impedances",
           "passive_mask"]


# --- any number of ports ------------------------------------------------------------------

def first_offending(arr: np.ndarray, bad: np.ndarray) -> str:
    """The first offending entry of ``arr``, with its index if ``arr`` is an array."""
    if arr.ndim == 0:
        return repr(arr.item())
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    return f"{arr[index].item()!r} at index {index}"


def impedance_matrix(z, name: str, ports: int | None = None) -> np.ndarray:
    """Return ``z`` as a complex array of shape (..., N, N), all finite.

    ``ports`` fixes N; otherwise N >= 2 is required. Raises InputError with the
    package's message template.
    """
    try:
        arr = np.asarray(z)
        ok_kind = arr.dtype != object and arr.dtype.kind in "biufc"
    except (ValueError, TypeError):  # ragged nested lists
        ok_kind = False
    shape_doc = f"(..., {ports}, {ports})" if ports else "(..., N, N) with N >= 2"
    if not ok_kind:
        raise InputError(f"`{name}` must be a numeric array of shape {shape_doc} [ohm]; "
                         f"got {z!r}.")
    arr = arr.astype(complex)
    square = arr.ndim >= 2 and arr.shape[-1] == arr.shape[-2]
    if not square or (ports and arr.shape[-1] != ports) or arr.shape[-1] < 2:
        raise InputError(f"`{name}` must have shape {shape_doc}; got shape {arr.shape}.")
    finite = np.isfinite(arr)
    if not np.all(finite):
        raise InputError(f"`{name}` must contain only finite impedances [ohm]; got "
                         f"{first_offending(arr, ~finite)}.")
    return arr


# --- two-ports (TX port 1, RX port 2) -----------------------------------------------

def side_pair(value, name) -> tuple:
    """``value`` as a (tx, rx) pair of Compensation or None."""
    if not isinstance(value, tuple | list) or len(value) != 2:
        raise InputError(f"`{name}` must be a (tx, rx) pair of Compensation or None; "
                         f"got {value!r}.")
    return tuple(value)


def two_port(z) -> np.ndarray:
    """``z`` as a finite complex array of shape (..., 2, 2); warns if a coil has R < 0."""
    try:
        arr = np.asarray(z, dtype=complex)
    except (TypeError, ValueError) as err:
        raise InputError(f"`z` must be a complex array of shape (..., 2, 2) [ohm]; "
                         f"got {z!r}.") from err
    if arr.ndim < 2 or arr.shape[-2:] != (2, 2):
        raise InputError(f"`z` must have shape (..., 2, 2); got shape {arr.shape}.")
    if not np.all(np.isfinite(arr)):
        raise InputError("`z` must contain only finite impedances [ohm]; got "
                         f"{arr[~np.isfinite(arr)][0]!r} among them.")
    if np.any(np.diagonal(arr, axis1=-2, axis2=-1).real < 0):
        warnings.warn("`z` has a coil with negative resistance: the two-port is active, "
                      "and efficiencies may exceed 1.", WptskinWarning, stacklevel=4)
    return arr


def angular_frequency(frequency) -> np.ndarray:
    """Angular frequencies 2 pi f [rad/s] of frequencies f [Hz], finite and > 0."""
    return 2 * np.pi * _validate.positive_values(frequency, "frequency", "frequency")


def passive_impedance(value, name) -> np.ndarray:
    """``value`` as a complex array of impedances [ohm], finite with Re >= 0."""
    try:
        arr = np.asarray(value, dtype=complex)
    except (TypeError, ValueError) as err:
        raise InputError(f"`{name}` must be a complex impedance [ohm]; got {value!r}.") \
            from err
    bad = ~np.isfinite(arr) | (arr.real < 0)
    if np.any(bad):
        raise InputError(f"`{name}` must be a passive impedance (finite, real part >= 0) "
                         f"[ohm]; got {arr[bad][0]!r}.")
    return arr


def open_circuit_voltage(source_voltage, available_power, z_s) -> np.ndarray:
    """The source's open-circuit voltage [V], given or from the available power.

    Exactly one of ``source_voltage`` [V] and ``available_power`` [W] is given; the
    latter needs Re(``z_s``) > 0.
    """
    if (source_voltage is None) == (available_power is None):
        raise InputError("`source_voltage` or `available_power` must be given, exactly one "
                         f"of them; got source_voltage={source_voltage!r}, "
                         f"available_power={available_power!r}.")
    if source_voltage is not None:
        v_s = np.asarray(source_voltage, dtype=complex)
        if not np.all(np.isfinite(v_s)):
            raise InputError(f"`source_voltage` must be finite [V]; got {source_voltage!r}.")
        return v_s
    power = _validate.positive_values(available_power, "available_power", "power")
    if np.any(z_s.real <= 0):
        raise InputError("`source_impedance` must have a positive real part when "
                         f"`available_power` is given [ohm]; got {z_s!r}.")
    return np.sqrt(8 * z_s.real * power) + 0j


def check_broadcast(z, omega, load, tx, rx) -> None:
    """Raise unless frequency, load and capacitors broadcast against ``z[..., :, :]``."""
    shapes = {"z[..., :, :]": z.shape[:-2], "frequency": np.shape(omega),
              "load": np.shape(load)}
    for side, comp in (("tx", tx), ("rx", rx)):
        if comp is not None:
            shapes[f"{side}.capacitance"] = np.shape(comp.capacitance)
            shapes[f"{side}.esr"] = np.shape(comp.esr)
    try:
        np.broadcast_shapes(*shapes.values())
    except ValueError as err:
        listed = ", ".join(f"{k} {v}" for k, v in shapes.items())
        raise InputError(f"`frequency`, `load` and the capacitors must broadcast against "
                         f"the leading axes of `z`; got shapes {listed}.") from err


def lossy_input(zc) -> np.ndarray:
    """``zc`` if its input port is lossy (needed for a finite best resistive load)."""
    if np.any(zc[..., 0, 0].real <= 0):
        raise InputError("`z` must have a lossy input port (Re Z_11 > 0 with the "
                         "capacitors) for a best resistive load; got Re Z_11 = "
                         f"{np.min(zc[..., 0, 0].real)!r} ohm.")
    return zc


# --- networks of N coils with roles ---------------------------------------------------

def coil_mapping(value, name: str) -> dict:
    """``value`` as a dict of coil index to impedance (checked later)."""
    if not isinstance(value, Mapping):
        raise InputError(f"`{name}` must be a mapping of coil index to impedance [ohm]; "
                         f"got {value!r}.")
    return dict(value)


def coil_index(value, name: str, n: int) -> int:
    """``value`` as the index of one of the ``n`` coils of ``z``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InputError(f"`{name}` must be the index of one coil, a whole number from 0 "
                         f"to {n - 1}; got {value!r}.")
    if not 0 <= value < n:
        raise InputError(f"`{name}` must name coils 0 to {n - 1} of `z`; got coil "
                         f"{int(value)}.")
    return int(value)


def coil_roles(n: int, driven, loads: list, terminations: list, loads_name: str = "loads"):
    """Check the roles of the coils; return (driven, loaded, resonators)."""
    d = coil_index(driven, "driven", n)
    loaded = [coil_index(i, loads_name, n) for i in loads]
    resonators = [coil_index(i, "terminations", n) for i in terminations]
    if not loaded:
        raise InputError(f"`{loads_name}` must name at least one coil; got none.")
    if d in loaded:
        raise InputError(f"`{loads_name}` must not include the driven coil {d}; got coil "
                         f"{d}.")
    if len(set(loaded)) != len(loaded):
        raise InputError(f"`{loads_name}` must name each coil once; got {loaded}.")
    if d in resonators:
        raise InputError(f"`terminations` must not include the driven coil {d}; got coil "
                         f"{d}.")
    both = sorted(set(loaded) & set(resonators))
    if both:
        raise InputError(f"`terminations` must not include a loaded coil; got coil "
                         f"{both[0]}, also in `{loads_name}`.")
    missing = sorted(set(range(n)) - {d} - set(loaded) - set(resonators))
    if missing:
        raise InputError(f"`terminations` must give every coil that is neither driven nor "
                         f"loaded a termination; got none for coils {missing} (an open "
                         "coil carries no current: leave it out of `z`).")
    return d, loaded, resonators


def stacked_impedances(values: list, name: str, batch: tuple, keys: list | None = None):
    """Stack impedances [ohm] into shape (*batch, len(values)): finite, Re >= 0."""
    out = np.zeros((*batch, len(values)), dtype=complex)
    for j, value in enumerate(values):
        label = name if keys is None else f"{name}[{keys[j]}]"
        try:
            arr = np.asarray(value)
            numeric = arr.dtype != object and arr.dtype.kind in "biufc"
        except (ValueError, TypeError):
            numeric = False
        if not numeric:
            raise InputError(f"`{label}` must be an impedance [ohm], a complex number or "
                             f"array; got {value!r}.")
        arr = arr.astype(complex)
        bad = ~np.isfinite(arr) | (arr.real < 0)
        if np.any(bad):
            raise InputError(f"`{label}` must be finite with a non-negative real part "
                             f"[ohm]; got {first_offending(arr, bad)}.")
        try:
            out[..., j] = np.broadcast_to(arr, batch)
        except ValueError as err:
            raise InputError(f"`{label}` must be a scalar or broadcast to the shape "
                             f"{batch} of `z`'s leading axes; got shape {arr.shape}.") from err
    return out


def passive_mask(zz: np.ndarray, rtol: float, nan: bool = False) -> np.ndarray:
    """Mask (flattened over the leading axes) of points whose Hermitian part is PSD.

    An eigenvalue down to ``-rtol`` times the largest |Z| of the point counts as zero;
    other points draw a warning (saying their results are NaN if ``nan``).
    """
    herm = (zz + np.conj(np.swapaxes(zz, -1, -2))) / 2
    lowest = np.linalg.eigvalsh(herm)[..., 0].reshape(-1)
    scale = np.max(np.abs(zz), axis=(-2, -1)).reshape(-1)
    ok = lowest >= -rtol * scale
    if not np.all(ok):
        bad = np.count_nonzero(~ok)
        then = ("their results are NaN" if nan else
                "the efficiency there may lie outside [0, 1]")
        warnings.warn(f"`z` is not passive at {bad} of {ok.size} points (its Hermitian "
                      f"part (Z + Z^H) / 2 has an eigenvalue down to {lowest.min():.3g} "
                      f"ohm); {then}.", WptskinWarning, stacklevel=3)
    return ok
