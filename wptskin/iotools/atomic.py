"""Write files through temporary names, so a failure never leaves half a file.

Every writer of wptskin (design exports, sidecars, results, sweep checkpoints, the
optimiser's cache, SPICE decks, figures, the report) goes through :func:`atomic_path` or,
for several files that must appear together, :func:`atomic_paths`.
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

__all__ = ["atomic_path", "atomic_paths"]


def _mode() -> int:
    """The permissions a new file gets under the process's umask (mkstemp gives 0600)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextmanager
def atomic_paths(*paths: str | os.PathLike):
    """Yield temporary paths beside ``paths``; move them all into place if the block succeeds.

    Parent folders are created. Each temporary file keeps its target's suffix (so that
    writers that infer the format from it work) and gets the permissions a new file would.
    If the block raises, every temporary file is removed and no target is touched.

    Parameters
    ----------
    *paths : str or path-like
        The files to write.

    Yields
    ------
    list of pathlib.Path
        One temporary path per target, in order, each an empty file to write.
    """
    targets = [Path(p) for p in paths]
    temps: list[Path] = []
    try:
        for target in targets:
            target.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(prefix=f".{target.stem}-", suffix=target.suffix,
                                       dir=target.parent)
            os.close(fd)
            temps.append(Path(tmp))
        yield list(temps)
        mode = _mode()
        for tmp, target in zip(temps, targets, strict=True):
            os.chmod(tmp, mode)
            os.replace(tmp, target)
    finally:
        for tmp in temps:
            if tmp.exists():
                tmp.unlink()


@contextmanager
def atomic_path(path: str | os.PathLike):
    """Yield a temporary path beside ``path``; rename it to ``path`` if the block succeeds.

    Parent folders are created. If the block raises, the temporary file is removed and an
    existing ``path`` is left as it was.

    Parameters
    ----------
    path : str or path-like
        The file to write.

    Yields
    ------
    pathlib.Path
        The temporary path (an empty file) to write instead.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out.txt"
    >>> with atomic_path(target) as tmp:
    ...     _ = tmp.write_text("done", encoding="utf-8")
    >>> target.read_text(encoding="utf-8")
    'done'
    """
    with atomic_paths(path) as (tmp,):
        yield tmp
