"""Write files through temporary names, so a failure never leaves half a file."""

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
    """
    with atomic_paths(path) as (tmp,):
        yield tmp
