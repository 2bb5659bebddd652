"""Run a sweep: every case of a grid through an evaluate function, in parallel, resumable.

:func:`run_sweep` applies each case's parameter values to the design
(:func:`~wptskin.sweep.parameters.apply_parameters`), evaluates the changed design
(:func:`~wptskin.sweep.evaluate.evaluate_design` by default) and gathers the outputs
into an :class:`xarray.Dataset`:

- one dimension per swept parameter, named by the parameter (``"tx.width"``), its
  coordinate the SI values with ``units`` and ``long_name`` attributes; for a zipped grid
  one dimension ``"case"`` (0, 1, ...) with every parameter as a coordinate along it;
- then the outputs' own dimensions: ``"unit"`` (coordinate: the joint units' names);
- every output a variable with ``units`` and ``long_name``; dataset attributes
  ``wptskin_version``, ``design_name``, ``design_sha256``, ``grid_kind``, ``grid_digest``
  and ``failed_cases``. Nothing depends on when or where the sweep ran, so a resumed
  sweep gives an identical dataset.

Failed cases: a case whose parameter values make an invalid design, or whose evaluation
raises a :class:`~wptskin.errors.WptskinError`, does not stop the sweep. Its outputs are
NaN, the variable ``error`` (over the grid's dimensions) holds its message ("" for cases
that succeeded), and one :class:`~wptskin.errors.WptskinWarning` says how many failed,
with the first message. Any other exception is a bug and stops the sweep (finished cases
stay in the checkpoint).

Checkpoints: with ``checkpoint=DIR`` each finished case is written at once as
``DIR/case-NNNNNN.npz`` through a temporary name and :func:`os.replace`, so a killed run
never leaves half a file; ``DIR/manifest.json`` records what the files belong to (the
grid's digest, the design's SHA-256 and a digest of its contents, the outputs, the
evaluate function and the wptskin version). Running again with the same DIR computes
only the missing cases; a DIR made for another sweep is refused, and so, at once, is a
DIR that another running sweep holds (its lock file names the holder's pid). An
unreadable case file is computed again, with a warning. See
:mod:`~wptskin.sweep.checkpoint`.
"""

from __future__ import annotations

import os
import pickle
import warnings
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from contextlib import ExitStack
from pathlib import Path

import numpy as np
import xarray as xr

import wptskin
from wptskin import _validate
from wptskin.design import Design, design_digest
from wptskin.errors import InputError, WptskinError, WptskinWarning, warn_renamed
from wptskin.iotools import read_design
from wptskin.iotools.atomic import atomic_path
from wptskin.runtime.blas import limit_to_one_blas_thread
from wptskin.runtime.pool import pool_context
from wptskin.runtime.progress import progress as progress_bar
from wptskin.sweep.checkpoint import design_sha256, locked, manifest, open_checkpoint, write_case
from wptskin.sweep.evaluate import (
    LOOP_OUTPUTS,
    OUTPUT_INFO,
    OUTPUTS,
    RENAMED_OUTPUTS,
    evaluate_design,
    renamed_output,
)
from wptskin.sweep.grid import Grid
from wptskin.sweep.parameters import (
    PARAMETERS,
    apply_parameters,
    check_parameters,
    parameters_for,
)

__all__ = ["run_sweep", "save_sweep", "load_sweep", "design_digest", "pool_context"]

#: The name of the per-case error variable.
ERROR = "error"


def _run_case(design: Design, case: dict, evaluate, outputs) -> dict:
    """One case: ``{"error": message}`` or ``{"values": {name: (array, unit, dims)}}``."""
    try:
        raw = evaluate(apply_parameters(design, case))
    except WptskinError as err:
        return {"error": str(err)}
    values = {}
    for name, item in raw.items():
        if outputs is not None and name not in outputs:
            continue
        value, unit, dims = item
        arr = np.asarray(value)
        arr = arr.astype(np.result_type(arr.dtype, np.float64))
        dims = tuple(dims)
        if arr.ndim != len(dims):
            raise InputError(f"`{name}` from the evaluate function must have as many "
                             f"dimensions as its dims {dims}; got shape {arr.shape}.")
        values[name] = (arr, str(unit), dims)
    missing = [] if outputs is None else [n for n in outputs if n not in values]
    if missing:
        raise InputError(f"`outputs` must be computed by the evaluate function; got "
                         f"{missing}, which it does not return (it returns {list(raw)}).")
    return {"values": values}


def _check_outputs(outputs, design: Design, evaluate):
    if outputs is None:
        return None
    if isinstance(outputs, str):
        outputs = [outputs]
    outputs = tuple(outputs)
    if not outputs or len(set(outputs)) != len(outputs) or not all(
            isinstance(o, str) for o in outputs):
        raise InputError(f"`outputs` must be distinct output names; got {list(outputs)}.")
    if outputs and ERROR in outputs:
        raise InputError(f"`outputs` must not contain {ERROR!r}, the name of the variable "
                         f"of failed cases; got {list(outputs)}.")
    if evaluate is evaluate_design:
        import difflib

        if any(name in RENAMED_OUTPUTS for name in outputs):
            new = tuple(renamed_output(name, design) for name in outputs)
            for old, name in zip(outputs, new, strict=True):
                if old != name:
                    warn_renamed(f"run_sweep(outputs=[{old!r}])", repr(name), stacklevel=3)
            outputs = new
            if len(set(outputs)) != len(outputs):
                raise InputError(f"`outputs` must be distinct output names; got "
                                 f"{list(outputs)} (old names renamed).")
        for name in outputs:
            if name not in OUTPUTS:
                close = difflib.get_close_matches(name, OUTPUTS, n=1, cutoff=0.6)
                hint = f" Did you mean `{close[0]}`?" if close else ""
                raise InputError(f"`outputs` must be among {', '.join(OUTPUTS)}; got "
                                 f"{name!r}.{hint}")
        loop = [name for name in outputs if name in LOOP_OUTPUTS]
        if loop and design.drive_loop is None:
            raise InputError(f"`outputs` must not ask for {loop[0]!r} from a design "
                             f"without a drive loop; design {design.name!r} has none.")
    return outputs


# ---------------------------------------------------------------------------------------
# execution


def _serial(design, cases, indices, evaluate, outputs) -> Iterator[tuple[int, dict]]:
    for i in indices:
        yield i, _run_case(design, cases[i], evaluate, outputs)


def _pool(design, cases, indices, evaluate, outputs, workers) -> Iterator[tuple[int, dict]]:
    """Run the cases in a process pool; started at once, before any thread of ours."""
    context = pool_context()
    first = []
    if context.get_start_method() == "fork":
        # the first case in this process loads the kernels that the workers then inherit
        first = [(indices[0], _run_case(design, cases[indices[0]], evaluate, outputs))]
        indices = indices[1:]
    executor = ProcessPoolExecutor(max_workers=max(1, min(workers, len(indices))),
                                   mp_context=context, initializer=limit_to_one_blas_thread)
    try:
        pending = {executor.submit(_run_case, design, cases[i], evaluate, outputs): i
                   for i in indices}
    except BaseException:
        executor.shutdown(wait=True, cancel_futures=True)
        raise

    def stream():
        try:
            yield from first
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in sorted(finished, key=pending.get):
                    i = pending.pop(future)
                    yield i, future.result()
        finally:
            executor.shutdown(wait=True, cancel_futures=True)

    return stream()


def _dask(design, cases, indices, evaluate, outputs, scheduler) -> Iterator[tuple[int, dict]]:
    import distributed

    if isinstance(scheduler, str):
        client, own = distributed.Client(scheduler), True
    elif isinstance(scheduler, distributed.Client):
        client, own = scheduler, False
    else:
        raise InputError(f"`scheduler` must be a dask scheduler address or a "
                         f"distributed.Client; got {scheduler!r}.")
    futures = {}
    try:
        futures = {client.submit(_run_case, design, cases[i], evaluate, outputs, pure=False): i
                   for i in indices}
        for future in distributed.as_completed(list(futures)):
            yield futures[future], future.result()
    finally:
        if futures:
            client.cancel(list(futures))
        if own:
            client.close()


# ---------------------------------------------------------------------------------------
# the dataset


def _to_dataset(design: Design, grid: Grid, records: dict, outputs, evaluate) -> xr.Dataset:
    shape, dims, n = grid.shape, grid.dims, len(grid)
    good = [i for i in range(n) if "values" in records[i]]
    specs: dict[str, tuple] = {}
    if good:
        names = outputs if outputs is not None else tuple(records[good[0]]["values"])
        for name in names:
            arrays = [records[i]["values"][name] for i in good if name in
                      records[i]["values"]]
            _, unit, odims = arrays[0]
            oshape = arrays[0][0].shape
            for arr, u, d in arrays:
                if arr.shape != oshape or d != odims or u != unit:
                    raise InputError(f"`{name}` must have the same shape, dims and unit in "
                                     f"every case; got {oshape} {odims} [{unit}] and "
                                     f"{arr.shape} {d} [{u}].")
            dtype = np.result_type(*(a.dtype for a, _, _ in arrays))
            specs[name] = (unit, odims, oshape, dtype)
    elif outputs is not None and evaluate is evaluate_design:
        n_units = len(design.units)
        for name in outputs:
            unit, odims, _ = OUTPUT_INFO[name]
            specs[name] = (unit, odims, (n_units,) * len(odims), np.dtype(np.float64))
    variables = {}
    for name, (unit, odims, oshape, dtype) in specs.items():
        data = np.full(shape + oshape, np.nan, dtype=dtype)
        for i in good:
            if name in records[i]["values"]:
                data[np.unravel_index(i, shape)] = records[i]["values"][name][0]
        info = OUTPUT_INFO.get(name) if evaluate is evaluate_design else None
        long_name = info[2] if info is not None else name
        variables[name] = (dims + odims, data, {"units": unit, "long_name": long_name})
    errors = np.array([records[i].get("error", "") for i in range(n)], dtype=str)
    variables[ERROR] = (dims, errors.reshape(shape),
                        {"long_name": "why the case failed ('' if it did not)"})
    params = parameters_for(design)
    coords: dict = {}
    if grid.kind == "zipped":
        coords["case"] = ("case", np.arange(n), {"long_name": "case of the zipped grid"})
    for name, values in zip(grid.names, grid.values, strict=True):
        p = params.get(name, PARAMETERS.get(name))
        coords[name] = (dims[0] if grid.kind == "zipped" else name, np.array(values),
                        {"units": p.unit, "long_name": p.description})
    if any("unit" in odims for _, odims, _, _ in specs.values()):
        coords["unit"] = ("unit", np.array([u.name for u in design.units], dtype=str),
                          {"long_name": "joint unit, head to tail"})
    failed = sum("error" in records[i] for i in range(n))
    attrs = {"wptskin_version": wptskin.__version__, "design_name": design.name,
             "design_sha256": design_sha256(design), "grid_kind": grid.kind,
             "grid_digest": grid.digest(), "failed_cases": failed}
    return xr.Dataset(variables, coords=coords, attrs=attrs)


def _run_todo(design, cases, records: dict, outputs, evaluate, scheduler, workers,
              checkpoint, progress) -> None:
    """Compute the cases missing from ``records`` into it (and the checkpoint)."""
    todo = [i for i in range(len(cases)) if i not in records]
    if scheduler is not None:
        stream = _dask(design, cases, todo, evaluate, outputs, scheduler)
    elif workers == 1 or len(todo) <= 1:
        stream = _serial(design, cases, todo, evaluate, outputs)
    else:
        try:
            pickle.dumps((design, evaluate))
        except (pickle.PicklingError, AttributeError, TypeError) as err:
            raise InputError(f"`evaluate` must be picklable (a module-level function) to "
                             f"run in worker processes; got {evaluate!r} ({err}). Use "
                             f"workers=1 to run it in this process.") from err
        stream = _pool(design, cases, todo, evaluate, outputs, min(workers, len(todo)))
    bar = progress_bar(None, f"sweep {design.name}", "case", total=len(cases),
                       initial=len(records), enabled=progress)
    try:
        for index, record in stream:
            if checkpoint is not None:
                write_case(checkpoint, index, record)
            records[index] = record
            bar.update(1)
    finally:
        bar.close()


def run_sweep(design, grid: Grid, outputs=None, checkpoint=None, scheduler=None,
              workers: int | None = None, progress: bool = True,
              evaluate=evaluate_design) -> xr.Dataset:
    """Evaluate a design at every case of a grid.

    Parameters
    ----------
    design : Design or path-like
        The design (or its design file), whose parameters the grid changes.
    grid : Grid
        The cases (:func:`~wptskin.sweep.grid.cartesian`, :func:`~wptskin.sweep.grid.zipped`).
    outputs : sequence of str, optional
        The outputs to keep, in this order; None: all the evaluate function returns.
    checkpoint : path-like, optional
        A directory holding each finished case; re-running with it computes only the
        missing cases (see the module's documentation). One sweep at a time: it is
        locked while this sweep runs.
    scheduler : str or distributed.Client, optional
        Run the cases on a dask.distributed cluster: its scheduler's address
        (``"tcp://127.0.0.1:8786"``; the client is closed at the end) or a client.
    workers : int, optional
        Local processes (without ``scheduler``); None: :func:`os.cpu_count`; 1: in this
        process, no pool.
    progress : bool, optional
        Show a tqdm progress bar.
    evaluate : callable, optional
        ``evaluate(design) -> {name: (value [SI], unit, dims)}``; it and the design must
        be picklable (module-level functions) to run in other processes.

    Returns
    -------
    xarray.Dataset
        The outputs over the grid's dimensions and their own, with ``units``; failed cases
        NaN, with their message in the variable ``error``.

    Raises
    ------
    InputError
        For a parameter the design does not have, unknown outputs, bad ``workers`` or
        ``scheduler``, an evaluate function that cannot be sent to other processes, a
        checkpoint directory made for another sweep (the message says how it differs),
        or one that another running sweep holds (at once; the message names its pid).

    Warns
    -----
    WptskinWarning
        If some cases failed: how many, and the first message; if a checkpoint's case
        file was unreadable (it is computed again).
    """
    if isinstance(design, (str, os.PathLike)):
        design = read_design(design)
    if not isinstance(design, Design):
        raise InputError(f"`design` must be a Design or a design file; got {design!r}.")
    if not isinstance(grid, Grid):
        raise InputError(f"`grid` must be a Grid (from cartesian() or zipped()); got "
                         f"{grid!r}.")
    check_parameters(design, grid.names)
    outputs = _check_outputs(outputs, design, evaluate)
    if scheduler is not None and workers is not None:
        raise InputError(f"`workers` must not be given with a `scheduler` (the cluster "
                         f"has its own); got workers={workers!r}.")
    workers = (os.cpu_count() or 1) if workers is None else _validate.count(workers, "workers")
    cases = grid.cases()
    with ExitStack() as held:
        records = {}
        if checkpoint is not None:  # held until the last case is written
            folder = held.enter_context(locked(checkpoint))
            records = open_checkpoint(folder, manifest(design, grid, outputs, evaluate))
        _run_todo(design, cases, records, outputs, evaluate, scheduler, workers,
                  checkpoint, progress)
    dataset = _to_dataset(design, grid, records, outputs, evaluate)
    failed = [i for i in range(len(cases)) if "error" in records[i]]
    if failed:
        first = failed[0]
        warnings.warn(f"{len(failed)} of {len(cases)} sweep cases failed; their outputs are "
                      f"NaN and the variable `error` says why. The first, case {first} "
                      f"({cases[first]}): {records[first]['error']}", WptskinWarning,
                      stacklevel=2)
    return dataset


def save_sweep(dataset: xr.Dataset, path) -> Path:
    """Write a sweep's dataset as netCDF (h5netcdf), through a temporary file.

    Parameters
    ----------
    dataset : xarray.Dataset
        The result of :func:`run_sweep`.
    path : path-like
        The file to write; an existing one is replaced only once the new one is complete.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    target = Path(os.fspath(path))
    with atomic_path(target) as tmp:
        dataset.to_netcdf(tmp, engine="h5netcdf")
    return target


def load_sweep(path) -> xr.Dataset:
    """Read a sweep's dataset written by :func:`save_sweep`, fully into memory.

    Parameters
    ----------
    path : path-like
        The netCDF file.

    Returns
    -------
    xarray.Dataset
        Identical to the saved one (:func:`xarray.testing.assert_identical`).

    Raises
    ------
    InputError
        If the file does not exist.
    """
    if not os.path.exists(path):
        raise InputError("the sweep file must exist; got a path to nothing.", path=path)
    return xr.load_dataset(path, engine="h5netcdf")
