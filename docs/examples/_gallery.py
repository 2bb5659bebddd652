"""What every gallery script shares: where the repository is, and showing a Figure.

sphinx-gallery runs the scripts with the working directory set to ``docs/examples``
(which it puts on ``sys.path``, so this module imports) and without ``__file__``; run by
hand they are usually started from the repository root. This file itself is not a
gallery example (``ignore_pattern`` in ``docs/conf.py``).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

import wptskin


def repository_root() -> Path:
    """The folder that holds ``coil_designs/``.

    Looked for upward from this file, from the working directory, then from the
    installed ``wptskin`` package.
    """
    starts = [Path(__file__).parent] if "__file__" in globals() else []
    starts += [Path.cwd(), Path(wptskin.__file__).parent]
    for start in starts:
        for folder in (start.resolve(), *start.resolve().parents):
            if (folder / "coil_designs").is_dir():
                return folder
    raise FileNotFoundError("no coil_designs/ folder above the script, the working "
                            "directory or the wptskin package")


def show(fig):
    """Hand a Figure built by wptskin (no pyplot inside) to pyplot.

    sphinx-gallery collects the figures pyplot knows about; matplotlib >= 3.11 adopts a
    standalone Figure with ``plt.figure(fig)``, older versions get the Figure put on a
    new pyplot canvas.
    """
    try:
        return plt.figure(fig)
    except (TypeError, ValueError):
        canvas = plt.figure(figsize=fig.get_size_inches(), dpi=fig.dpi).canvas
        canvas.figure = fig
        fig.set_canvas(canvas)
        return fig


#: The repository's root folder.
ROOT = repository_root()
