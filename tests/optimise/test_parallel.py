"""Parallel evaluation gives the serial result: local processes, then dask (threads).

The process test comes first: with no thread running yet, the pool forks.
"""

import pytest

from wptskin.optimise import Problem, optimise, pareto_front

KW = {"seed": 4, "maxiter": 3, "popsize": 4, "progress": False}


@pytest.fixture(scope="module")
def problem(design):
    return Problem(design, names=["tx.width"], bounds=[(0.02, 0.08)], objective="link_efficiency")


@pytest.fixture(scope="module")
def serial(problem):
    return optimise(problem, workers=1, **KW)


def same(a, b):
    assert a.x == b.x and a.objective == b.objective and a.history == b.history
    assert a.n_evaluations == b.n_evaluations and a.n_computed == b.n_computed


def test_two_processes_equal_serial(problem, serial):
    same(optimise(problem, workers=2, **KW), serial)


def test_dask_local_cluster_equals_serial(problem, serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        by_address = optimise(problem, scheduler=cluster.scheduler_address, **KW)
        with distributed.Client(cluster) as client:
            front = pareto_front(problem, "conductor_mass", n=4, scheduler=client)
            assert client.status == "running"  # a client given is not closed
    same(by_address, serial)
    assert front.table == pareto_front(problem, "conductor_mass", n=4).table
