"""BLAS runs one thread where wptskin shares the cores out itself (wptskin.runtime.blas)."""

from concurrent.futures import ProcessPoolExecutor

import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from wptskin.runtime.blas import limit_to_one_blas_thread, one_blas_thread
from wptskin.runtime.pool import pool_context


def blas_threads() -> set:
    return {lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"}


@pytest.fixture()
def two_threads():
    """The caller's own setting: two BLAS threads (as numpy starts on two cores)."""
    if not blas_threads():
        pytest.skip("no BLAS library that threadpoolctl can limit")
    with threadpool_limits(limits=2, user_api="blas"):
        yield


def test_the_limit_holds_inside_and_the_callers_comes_back(two_threads):
    assert blas_threads() == {2}
    with one_blas_thread():
        assert blas_threads() == {1}
        with one_blas_thread():
            assert blas_threads() == {1}
        assert blas_threads() == {1}  # the inner one leaving does not lift the outer's
    assert blas_threads() == {2}


def test_a_pool_worker_limited_for_good(two_threads):
    with ProcessPoolExecutor(1, mp_context=pool_context(()),
                             initializer=limit_to_one_blas_thread) as pool:
        assert pool.submit(blas_threads).result() == {1}
    assert blas_threads() == {2}  # the caller's own is left alone


def test_a_blas_library_loaded_after_the_first_use_is_limited_too():
    """scipy.linalg's own OpenBLAS, loaded after a first use, was left at its threads."""
    import subprocess
    import sys

    code = ("from threadpoolctl import threadpool_info, threadpool_limits\n"
            "from wptskin.runtime.blas import one_blas_thread\n"
            "with one_blas_thread(): pass\n"
            "import scipy.linalg\n"
            "with threadpool_limits(limits=2, user_api='blas'), one_blas_thread():\n"
            "    print(sorted({lib['num_threads'] for lib in threadpool_info()\n"
            "                  if lib['user_api'] == 'blas'}))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() in ("[1]", "[]")
