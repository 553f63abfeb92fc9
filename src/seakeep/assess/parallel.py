"""Run independent assessment tasks serially, in a process pool or on Dask distributed.

The process pool is the sweep engine's (:mod:`seakeep.sweep.engine`: spawned worker
processes with one BLAS thread each); Dask needs the optional ``seakeep[dask]``.

Every task is a plain picklable dict and every function a module-level function, so that the
same task gives the same result on any executor (the seeds travel in the task, nothing is
drawn from global state).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

from ..schema import CaseError

__all__ = ["EXECUTORS", "map_tasks"]

EXECUTORS = ("serial", "processes", "dask")


def map_tasks(fn: Callable[[dict], dict], tasks: Sequence[dict], executor: str = "serial",
              workers: int | None = None, scheduler: str | None = None) -> list[dict]:
    """``[fn(t) for t in tasks]`` on the chosen executor, in task order."""
    tasks = list(tasks)
    if executor == "serial" or len(tasks) <= 1 and executor != "dask":
        return [fn(t) for t in tasks]
    n = workers or min(len(tasks), os.cpu_count() or 1)
    if executor == "processes":
        # the sweep engine's local pool: spawned processes, one BLAS thread each
        from ..sweep.engine import _start_pool, _stop_pool

        pool = _start_pool(n)
        try:
            return list(pool.map(fn, tasks))
        finally:
            _stop_pool(pool)
    if executor == "dask":
        # the sweep engine's cluster: LocalCluster of single-threaded processes, or a scheduler
        from ..sweep.engine import _open_client, check_workers

        check_workers(scheduler, None if scheduler else workers)
        client, cluster = _open_client(scheduler, None if scheduler else n, len(tasks))
        try:
            futures = client.map(fn, tasks, pure=False)
            return client.gather(futures)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    raise CaseError(f"executor {executor!r}: one of {', '.join(EXECUTORS)}")
