"""The start method for wptskin's worker processes (sweeps, optimisation, figures, kernels).

A leaf module: any layer may use it, and it imports nothing of wptskin.
"""

from __future__ import annotations

import multiprocessing
import sys
import threading

__all__ = ["pool_context"]


def pool_context(preload=("wptskin.sweep.run",)):
    """The start method of a pool's processes.

    ``fork`` where it is safe and available (Linux, this process running one thread):
    the workers inherit the imported modules and compiled kernels, so they start at once.
    Otherwise ``forkserver`` (workers forked from a server that has imported the modules
    of ``preload``) or ``spawn``; these re-import the main module in each worker, so a
    script must guard its top level with ``if __name__ == "__main__":``.

    Parameters
    ----------
    preload : sequence of str, optional
        Modules the fork server imports before it forks the workers.

    Returns
    -------
    multiprocessing.context.BaseContext
    """
    methods = multiprocessing.get_all_start_methods()
    if "fork" in methods and sys.platform.startswith("linux") and threading.active_count() == 1:
        return multiprocessing.get_context("fork")
    if "forkserver" in methods:
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(list(preload))
        return context
    return multiprocessing.get_context("spawn")
