"""A disk cache of computed arrays, keyed by a hash of everything they depend on.

The costly steps of a link (the eddy currents of meshed metal and the metal mesh's own
inductance matrix and eigenmodes, a layered half-space, a coil's AC resistance) are pure
functions of their inputs: the coils' geometry and wire, the bodies' mesh and conductor,
the frequency grid, and the code. :func:`cached` hashes
all of these (the code by wptskin's version, this cache's :data:`SCHEMA` and the sha256
of the source files that compute the array) and keeps the result as a ``.npy`` file (no
pickles) in a user cache folder, so that a second report, or one that changed something
else, reuses it. The optimiser keeps its evaluations in the folder of
:func:`optimiser_folder` (JSON, its own format).

Several processes may fill one cache at once (two reports, a sweep's workers): each
file is written under a temporary name of its own (:mod:`wptskin.runtime.files`) and
renamed into place, so a reader sees a whole entry or none, and two writers of the same
key each put a whole (identical) file there. An entry that cannot be read (empty,
truncated, not an array, or with unreadable notes) is computed again and rewritten.
A killed writer's temporary file is removed by the next write of its key folder once
its process has ended.

Where: ``WPTSKIN_CACHE_DIR`` if set, else the platform's user cache folder
(``platformdirs.user_cache_dir("wptskin")``, e.g. ``~/.cache/wptskin``). ``WPTSKIN_CACHE
= 0`` turns the cache off; ``wptskin cache clear`` empties it (:func:`clear`).
"""

from __future__ import annotations

import hashlib
import json
import os
import warnings
from functools import cache
from pathlib import Path

import numpy as np

from wptskin.runtime.files import remove_stale_temporaries, temporary_beside

__all__ = ["SCHEMA", "cache_dir", "enabled", "digest", "code_digest", "cached", "lookup",
           "keep", "clear", "usage", "kinds", "optimiser_folder"]

#: The layout of the cache's entries; a change makes every older entry unused.
SCHEMA = 1


def cache_dir() -> Path:
    """The cache folder (``WPTSKIN_CACHE_DIR``, else the user cache folder)."""
    given = os.environ.get("WPTSKIN_CACHE_DIR")
    if given:
        return Path(given)
    import platformdirs

    return Path(platformdirs.user_cache_dir("wptskin"))


def enabled() -> bool:
    """Whether the cache is used (``WPTSKIN_CACHE`` is not ``"0"``)."""
    return os.environ.get("WPTSKIN_CACHE", "1") != "0"


@cache
def _source_hash(modules: tuple) -> str:
    import importlib

    h = hashlib.sha256()
    for name in modules:
        h.update(Path(importlib.import_module(name).__file__).read_bytes())
    return h.hexdigest()


@cache
def code_digest() -> str:
    """A sha256 (hex) of every source file of the wptskin package.

    For results that depend on the whole model (an optimiser's evaluation of a design).
    """
    root = Path(__file__).parent
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _feed(h, part) -> None:
    """Hash one part, its type and shape included, so that different parts never collide."""
    if isinstance(part, np.ndarray):
        h.update(f"array {part.dtype.str} {part.shape}".encode())
        h.update(np.ascontiguousarray(part).tobytes())
    elif isinstance(part, (tuple, list)):
        h.update(f"seq {len(part)}".encode())
        for item in part:
            _feed(h, item)
    elif isinstance(part, (bool, int, float, complex, str, type(None))):
        h.update(f"{type(part).__name__} {part!r}".encode())
    else:
        raise TypeError(f"cannot hash a {type(part).__name__} for the cache")


def digest(parts, modules=()) -> str:
    """The cache key of ``parts`` computed by the code of ``modules`` (hex sha256).

    Parameters
    ----------
    parts : sequence
        Arrays, numbers, strings and (nested) sequences of them: everything the result
        depends on.
    modules : sequence of str
        The modules whose source computes the result (their files are hashed too).
    """
    import wptskin

    h = hashlib.sha256()
    _feed(h, (wptskin.__version__, SCHEMA, _source_hash(tuple(modules)), tuple(parts)))
    return h.hexdigest()


def cached(kind: str, parts, compute, modules=()) -> np.ndarray:
    """``compute()``, or its earlier result for the same ``parts`` read from disk.

    Parameters
    ----------
    kind : str
        A name for the kind of result (a folder of the cache: "metal", "halfspace").
    parts, modules
        As for :func:`digest`.
    compute : callable
        Returns the ndarray (not an object array).

    Returns
    -------
    ndarray
        Bit for bit what ``compute()`` returns (``.npy`` keeps dtype and values exactly).

    Warns
    -----
    Warning
        Whatever ``compute()`` warned, on every call: a cached result repeats the
        warnings its computation gave (kept beside it as ``.json``).
    """
    if not enabled():
        return compute()
    found = lookup(kind, parts, modules)
    if found is not None:
        value, said = found
        for category, message in said:  # what the computation warned, on every use
            warnings.warn(message, category, stacklevel=2)
        return value
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        value = np.asarray(compute())
    for w in caught:  # passed on as the computation issued them
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    keep(kind, parts, value, modules, [(w.category, str(w.message)) for w in caught])
    return value


def _paths(kind: str, parts, modules) -> tuple[Path, Path]:
    key = digest(parts, modules)
    path = cache_dir() / kind / key[:2] / f"{key}.npy"
    return path, path.with_suffix(".json")


def lookup(kind: str, parts, modules=()) -> tuple[np.ndarray, list] | None:
    """The entry :func:`keep` (or :func:`cached`) wrote for ``parts``, or None.

    Returns
    -------
    (ndarray, list of (type, str)) or None
        The value and the warnings its computation gave (category, message); None when
        there is no whole, readable entry or the cache is off (:func:`enabled`).
    """
    if not enabled():
        return None
    found = _read(*_paths(kind, parts, modules))
    if found is None:
        return None
    value, said = found
    return value, [(_category(note), note["message"]) for note in said]


def keep(kind: str, parts, value, modules=(), said=()) -> None:
    """Keep ``value`` (an ndarray, not of objects) for ``parts``, and the warnings ``said``.

    For a result computed elsewhere (another process); :func:`cached` computes and keeps
    in one call. ``said`` holds (category, message) pairs; nothing is kept when the
    cache is off, and a disk that cannot be written keeps nothing, silently.
    """
    if not enabled():
        return
    notes = [{"module": category.__module__, "category": category.__qualname__,
              "message": str(message)} for category, message in said]
    _write(*_paths(kind, parts, modules), np.asarray(value), notes)


def _read(path: Path, notes: Path):
    """``(value, notes)`` of a whole, readable entry; None if absent or damaged."""
    try:  # opened here: np.load leaves a file it could not read open
        with open(path, "rb") as handle:
            value = np.load(handle, allow_pickle=False)
        said = json.loads(notes.read_text(encoding="utf-8"))
    except (OSError, ValueError, EOFError):
        return None  # absent, being replaced, truncated, or not an array: compute it
    if not isinstance(value, np.ndarray) or not isinstance(said, list) or not all(
            isinstance(n, dict) and all(isinstance(n.get(k), str) for k in
                                        ("module", "category", "message")) for n in said):
        return None
    return value, said


def _write(path: Path, notes: Path, value: np.ndarray, said: list) -> None:
    """Keep an entry: each file through a temporary of its own, renamed into place."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        remove_stale_temporaries(path, suffix=".tmp", legacy_prefix="tmp")
        for target, write in ((notes, lambda f: f.write(json.dumps(said).encode())),
                              (path, lambda f: np.save(f, value, allow_pickle=False))):
            fd, tmp = temporary_beside(target, suffix=".tmp")
            try:
                with os.fdopen(fd, "wb") as f:
                    write(f)
                os.replace(tmp, target)  # the notes first: an entry is never without them
            finally:
                tmp.unlink(missing_ok=True)  # gone if renamed; else a failed write's
    except OSError:
        pass  # a read-only or full disk: the result is still right, just not kept


def _category(note: dict) -> type[Warning]:
    """The warning class a cached note names (UserWarning if it cannot be found)."""
    import importlib

    try:
        found = getattr(importlib.import_module(note["module"]), note["category"])
    except (ImportError, AttributeError):
        return UserWarning
    return found if isinstance(found, type) and issubclass(found, Warning) else UserWarning


def optimiser_folder() -> Path:
    """The folder of the optimiser's cached evaluations (the report's optimisation)."""
    return cache_dir() / "optimise"


def usage(kind: str | None = None) -> tuple[int, int]:
    """The number of entries (arrays and optimiser evaluations) and their size [bytes].

    Parameters
    ----------
    kind : str, optional
        Only the entries of one kind (a folder of the cache: "metal", "resistance",
        "optimise", ...); all by default.
    """
    root = cache_dir() if kind is None else cache_dir() / kind
    files = [*root.rglob("*.npy"), *root.rglob("eval-*.json")] if root.is_dir() else []
    sizes = [_size(p) for p in files]  # another process may remove some meanwhile
    return sum(s is not None for s in sizes), sum(s for s in sizes if s is not None)


def _size(path: Path) -> int | None:
    try:
        return path.stat().st_size
    except OSError:
        return None


def kinds() -> list[str]:
    """The kinds of entry the cache holds now (its folders), sorted."""
    root = cache_dir()
    return sorted(p.name for p in root.iterdir() if p.is_dir()) if root.is_dir() else []


def clear() -> tuple[int, int]:
    """Delete every entry (and stray temporary file); returns (entries, bytes) removed."""
    root = cache_dir()
    if not root.is_dir():
        return 0, 0
    count = size = 0
    for p in [*root.rglob("*.npy"), *root.rglob("*.json"), *root.rglob("*.tmp")]:
        bytes_ = _size(p)
        try:
            p.unlink()
        except OSError:
            continue  # removed by another process meanwhile (or not ours to remove)
        size += bytes_ or 0
        count += p.suffix == ".npy" or p.name.startswith("eval-")  # not the notes
    for folder in sorted((p for p in root.rglob("*") if p.is_dir()), reverse=True):
        try:
            folder.rmdir()
        except OSError:
            pass  # not empty: another process is filling it
    return count, size
