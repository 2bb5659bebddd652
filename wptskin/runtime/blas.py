"""BLAS thread limits: one thread where wptskin shares the cores out itself.

numpy's BLAS (OpenBLAS in the wheels) starts one thread a core for each call large enough.
For many small dense solves the threads cost more than they save, and where wptskin runs
its own processes side by side (a report's figure worker, a sweep's pool) they fight
those processes for the cores and spin-wait. :func:`one_blas_thread` limits them, with
threadpoolctl. A leaf module: it imports nothing of wptskin.
"""

from __future__ import annotations

import sys
import threading

from threadpoolctl import ThreadpoolController

__all__ = ["one_blas_thread", "limit_to_one_blas_thread"]


class _OneBlasThread:
    """The process's one-BLAS-thread limit, shared by nested and concurrent users.

    BLAS thread counts are per process, so a limit entered by two threads at once must
    not be restored by the first to leave: the first to enter sets it, the last to leave
    restores what was there before (a count under a lock). The BLAS libraries are found
    on first use (about 1 ms), and again whenever modules were imported since: a library
    loaded later (scipy.linalg brings an OpenBLAS of its own) would otherwise be left out.
    """

    def __init__(self):
        self._lock = threading.Lock()
        self._depth = 0
        self._limiter = None
        self._controller = None
        self._modules = 0  # len(sys.modules) when the libraries were found

    def __enter__(self):
        with self._lock:
            if self._depth == 0:
                if self._controller is None or self._modules != len(sys.modules):
                    self._controller = ThreadpoolController()
                    self._modules = len(sys.modules)
                self._limiter = self._controller.limit(limits=1, user_api="blas")
            self._depth += 1
        return self

    def __exit__(self, *exc):
        with self._lock:
            self._depth -= 1
            if self._depth == 0:
                self._limiter.restore_original_limits()
                self._limiter = None
        return False


_ONE_BLAS_THREAD = _OneBlasThread()


def one_blas_thread() -> _OneBlasThread:
    """A context in which the BLAS libraries run one thread each.

    The cross-section solves are many small dense systems (2 N M unknowns, a few hundred,
    for a handful of frequencies at a time): OpenBLAS's threads (one a core by default)
    start, synchronise and spin-wait for each, which costs more than they save. Measured
    on a shared two-core machine: a batch of 7 systems of 420 unknowns took 1.09 s instead
    of 0.034 s while other work kept both cores busy, the shipped design's cross-section
    solves 5.3 s instead of 0.3 s; idle, one thread was as fast within 20 % and used less
    CPU. Entering the context costs about 10 us (the libraries are found once per
    process), not the 1 ms of a fresh ``threadpoolctl.threadpool_limits``; nested and
    concurrent uses share one limit, and the limits from before the first come back when
    the last leaves. The limit is per process: other threads' BLAS calls meanwhile run
    single-threaded too.

    Returns
    -------
    context manager
        ``with one_blas_thread(): ...``.

    Notes
    -----
    Used where wptskin itself decides how the cores are shared: the cross-section solves
    (:mod:`wptskin.em.multipole`), the half-space quadrature, a report whose figures are
    drawn by a worker process on the other core, and each worker of a sweep's pool.

    Examples
    --------
    >>> from threadpoolctl import threadpool_info
    >>> with one_blas_thread():
    ...     print({lib["num_threads"] for lib in threadpool_info()
    ...            if lib["user_api"] == "blas"} <= {1})
    True
    """
    return _ONE_BLAS_THREAD


def limit_to_one_blas_thread() -> None:
    """Limit this process's BLAS to one thread for good (a pool worker's initializer).

    A pool of one process a core leaves no core for BLAS threads of its own.
    """
    ThreadpoolController().limit(limits=1, user_api="blas")
