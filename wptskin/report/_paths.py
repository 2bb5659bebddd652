"""Checks of output paths that the report's writers share."""

from __future__ import annotations

from pathlib import Path

__all__ = ["file_among_parents"]


def file_among_parents(path: Path) -> Path | None:
    """The nearest existing parent of ``path`` if it is a file, else None.

    Nothing can be written under a file, so such a path fails whatever is computed.
    """
    for parent in path.parents:
        if parent.exists():
            return None if parent.is_dir() else parent
    return None
