"""The one runner of many simulations: ``seakeep sweep`` cells and ``seakeep batch`` cases.

A task is a picklable dict; :func:`run_cell` turns it into a record (status, error, summary,
wall time) and never raises for a problem of the task itself. :func:`run_tasks` runs tasks
one after the other in this process (``workers=0``), on a pool of local worker processes
(``--workers K``, the default: :mod:`concurrent.futures` with spawned processes, one BLAS
thread each; no Dask needed) or on a ``dask.distributed`` scheduler (``--scheduler``: the
optional ``seakeep[dask]`` extra), with a bounded number of tasks in flight, and yields the
records as they finish.
"""

from __future__ import annotations

import contextlib
import math
import os
import socket
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

import attrs

from ..schema import CaseError
from .spec import DEFAULT_ANGLES

__all__ = ["run_cell", "cell_summary", "run_tasks", "run_sweep", "SweepResult"]


def cell_summary(ds, angles_deg=DEFAULT_ANGLES) -> dict:
    """The summary of one result, as ``seakeep run --json`` prints it:
    :func:`seakeep.post.summary.summarize` plus the run's status, wall time, GM and natural
    roll period."""
    from ..post.summary import run_summary

    return run_summary(ds, angles_deg=angles_deg)


def _worker_name() -> str:
    if "distributed" in sys.modules:  # never import it just to ask: 0.2 s a worker
        try:
            from distributed import get_worker

            return str(get_worker().address)
        except (ImportError, ValueError):
            pass
    return f"local:{socket.gethostname()}:{os.getpid()}"


def run_cell(task: dict) -> dict:
    """Run one cell (on a Dask worker or in this process) and reduce it to its record.

    Never raises for a problem of the cell itself: a case that does not validate, a model that
    raises or a run whose summary cannot be formed gives ``status = "failed"`` and the error
    text; a diverged run keeps ``status = "diverged"`` with the summary of its finite part.

    Parameters
    ----------
    task : dict
        ``cell_id``; the case, either ``case_file`` (a path: a batch) or ``base_data`` (case
        tables), ``base_path`` and ``overrides`` (a sweep cell, :meth:`SweepPlan.task`);
        ``angles`` (exceedance angles, deg), ``series_path`` (where to write the full result
        with its summary, or None), ``command`` and ``labels``.

    Returns
    -------
    dict
        ``cell_id``, ``status`` (completed, capsized, diverged, failed), ``error`` (str),
        ``summary`` (dict of :func:`cell_summary` or None), ``condition`` (heading_deg,
        froude), ``wall_time_s`` (whole cell, s), ``worker``, ``final`` (True: a re-run would
        give the same).
    """
    from ..results import finite_part, to_dataset, write_netcdf
    from ..simulation import simulate

    t0 = time.perf_counter()
    rec = {"cell_id": task["cell_id"], "status": "failed", "error": "", "summary": None,
           "worker": _worker_name(), "final": True, "labels": task.get("labels", {}),
           "overrides": task.get("overrides", [])}
    try:
        case = _task_case(task)
        rec["condition"] = {"heading_deg": round(math.degrees(case.heading), 3),
                            "froude": round(case.speed / math.sqrt(case.environment.g
                                                                   * case.hull.lpp), 4)}
        out = simulate(case)
        if out.status == "interrupted":  # a cell is kept whole or not at all
            raise KeyboardInterrupt
        ds = to_dataset(out, command=task.get("command"))
        rec["status"] = out.status
        if out.status == "diverged":
            rec["error"] = out.message
            ds = finite_part(ds)
        try:
            rec["summary"] = cell_summary(ds, task.get("angles", DEFAULT_ANGLES))
        except CaseError as exc:
            if out.status != "diverged":
                raise
            rec["error"] += f" (no summary: {exc.problem})"
        if task.get("series_path"):
            from ..post.summary import add_summary

            if rec["summary"] is not None:
                ds = add_summary(ds, rec["summary"])
            write_netcdf(ds, task["series_path"])
    except Exception as exc:  # recorded in the sweep, never raised: one cell must not stop it
        rec["status"] = "failed"
        rec["error"] = str(exc) if isinstance(exc, CaseError) else f"{type(exc).__name__}: {exc}"
        rec["summary"] = None
    rec["wall_time_s"] = time.perf_counter() - t0
    return rec



def _task_case(task: dict):
    from ..case import apply_overrides, case_from_dict, load_case

    if task.get("case_file"):
        return load_case(task["case_file"])
    data = apply_overrides(task["base_data"], [tuple(o) for o in task["overrides"]])
    return case_from_dict(data, path=Path(task["base_path"]) if task["base_path"] else None)


def _lost(task: dict, exc: BaseException) -> dict:
    # the cell did not fail by itself (a worker died, the task was cancelled): not final, so
    # the next run of the same command tries it again
    return {"cell_id": task["cell_id"], "status": "failed", "summary": None,
            "error": f"{type(exc).__name__}: {exc}", "worker": "", "final": False,
            "wall_time_s": float("nan"), "labels": task.get("labels", {}),
            "overrides": task.get("overrides", [])}


def _distributed(client, tasks: Iterable[dict], in_flight: int | None) -> Iterator[dict]:
    """Submit with at most ``in_flight`` tasks on the cluster; yield records as they finish."""
    import uuid

    from distributed import as_completed

    if in_flight is None:
        try:
            slots = sum(client.nthreads().values())
        except Exception:  # noqa: BLE001 - an old or odd scheduler: fall back to a default
            slots = 0
        # two per thread: a worker never idles while the client handles a result
        in_flight = max(2, 2 * slots) if slots else 8
    token = uuid.uuid4().hex[:8]
    pending = iter(tasks)
    by_key: dict[str, dict] = {}
    ac = as_completed()

    def submit_next() -> bool:
        task = next(pending, None)
        if task is None:
            return False
        key = f"seakeep-cell-{task['cell_id']}-{token}"
        by_key[key] = task
        ac.add(client.submit(run_cell, task, key=key, pure=False, retries=0))
        return True

    for _ in range(in_flight):
        if not submit_next():
            break
    for fut in ac:
        task = by_key.pop(fut.key)
        try:
            rec = fut.result()
        except Exception as exc:  # noqa: BLE001 - a lost worker must not stop the sweep
            rec = _lost(task, exc)
        fut.release()
        yield rec
        submit_next()


def _ignore_sigint(dask_worker=None) -> None:
    """Run in each local worker process: Ctrl-C in the terminal reaches the whole process
    group; the client closes the workers, which would otherwise each print a traceback."""
    import signal
    import threading

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)


DASK_EXTRA = "pip install 'seakeep[dask]'"


def _open_client(scheduler: str | None, workers: int | None, n_tasks: int | None = None):
    """A Dask client on ``scheduler``, or (the assessment's ``--executor dask``) on a
    ``LocalCluster`` of ``workers`` single-threaded processes."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        what = f"--scheduler {scheduler}" if scheduler else "the Dask executor"
        raise CaseError(f"{what} needs Dask, an optional extra: {DASK_EXTRA} (local runs "
                        "need nothing: --workers K)") from None
    import logging

    if scheduler:
        try:
            client = Client(scheduler, timeout=30)
        except (OSError, ValueError, TypeError) as exc:
            raise CaseError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        return client, None
    n = workers or os.cpu_count() or 1
    if n_tasks:
        n = min(n, n_tasks)  # no idle worker processes to start
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)
    client = Client(cluster)
    client.run(_ignore_sigint)
    return client, cluster


# ----------------------------------------------------------------- local worker processes

_IN_TASK = []  # in a pool worker: non-empty while a task runs (what SIGTERM should do)


def _pool_worker_init(parent: int) -> None:
    """Run once in each local worker process before its first task.

    One BLAS/OpenMP thread (the parallelism is across processes: two workers on two cores
    must not each spread a product over both); SIGINT ignored (Ctrl-C reaches the whole
    process group; the parent decides, then stops the workers); SIGTERM stops the running
    cell as an interrupt, so its atomic writes remove their temporary files, and ends an idle
    worker at once; a watchdog ends the worker when the parent process is gone (killed
    without a chance to stop its pool).
    """
    import signal
    import threading

    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"  # for anything this worker starts or loads later
    try:
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=1)  # numpy is loaded already (the pickled task needs it)
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        pass
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def on_term(signum, frame):
        if _IN_TASK:
            raise KeyboardInterrupt
        os._exit(0)  # idle: its results are all sent (synchronously), nothing to flush

    signal.signal(signal.SIGTERM, on_term)
    first = os.getppid()

    def watchdog():
        while True:
            time.sleep(1.0)
            if os.getppid() != first or not _alive(parent):
                os._exit(1)

    threading.Thread(target=watchdog, name="seakeep-parent-watchdog", daemon=True).start()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # exists, not ours to signal
        return True
    return True


def _pool_cell(task: dict) -> dict:
    """:func:`run_cell` in a pool worker, flagged as running for the SIGTERM handler."""
    _IN_TASK.append(True)
    try:
        return run_cell(task)
    finally:
        _IN_TASK.clear()


def _start_pool(n: int):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn: a fresh interpreter per worker, no inherited threads or locks (fork is unsafe
    # with BLAS and numba threads, and no longer the default from Python 3.14)
    return ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_pool_worker_init, initargs=(os.getpid(),))


def _stop_pool(pool, grace: float = 10.0) -> None:
    """Stop ``pool`` now: cancel what has not started, interrupt the running cells (SIGTERM,
    so their temporary files are removed), and kill a worker still there after ``grace``."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    deadline = time.monotonic() + grace
    for p in procs:
        p.join(max(0.0, deadline - time.monotonic()))
        if p.is_alive():
            p.kill()
            p.join(1.0)


def _local_pool(tasks: list[dict], workers: int, in_flight: int | None) -> Iterator[dict]:
    """Run ``tasks`` on ``workers`` local processes with at most ``in_flight`` submitted;
    yield the records as they finish. A worker that dies (killed, out of memory) loses the
    cells then running (recorded as not final, so a re-run tries them again); the others go
    on in a new pool."""
    from concurrent.futures import FIRST_COMPLETED, wait
    from concurrent.futures.process import BrokenProcessPool

    in_flight = max(1, in_flight or 2 * workers)  # a worker never idles between cells
    pending = iter(tasks)
    pool = None
    running: dict = {}
    try:
        while True:
            if pool is None:
                pool = _start_pool(workers)
            while len(running) < in_flight:
                task = next(pending, None)
                if task is None:
                    break
                running[pool.submit(_pool_cell, task)] = task
            if not running:
                return
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            broken = False
            for fut in done:
                task = running.pop(fut)
                # exception(), not result() in a try: an interrupt of this process must
                # propagate, not be taken for the cell's
                exc = fut.exception()
                broken |= isinstance(exc, BrokenProcessPool)
                yield fut.result() if exc is None else _lost(task, exc)
            if broken:
                for fut, task in list(running.items()):  # lost with the pool
                    running.pop(fut)
                    yield _lost(task, BrokenProcessPool("a worker process died"))
                _stop_pool(pool)
                pool = None
    finally:
        if pool is not None:  # all done, an interrupt, or the caller stopped reading
            _stop_pool(pool)


def check_workers(scheduler: str | None, workers: int | None) -> None:
    """CaseError for a ``--workers``/``--scheduler`` combination that cannot run."""
    if scheduler and workers is not None:
        raise CaseError("--workers is for the local cluster; a --scheduler brings its own workers")
    if workers is not None and workers < 0:
        raise CaseError(f"--workers must be >= 0, got {workers}")


@contextlib.contextmanager
def run_tasks(tasks: list[dict], *, scheduler: str | None = None, workers: int | None = None,
              in_flight: int | None = None) -> Iterator[Iterator[dict]]:
    """The records of :func:`run_cell` for ``tasks``, in the order they finish.

    A context manager: the cluster (when one is needed) is started on entry and closed on
    exit, also when the caller stops early (an interrupt)::

        with run_tasks(tasks, workers=2) as records:
            for rec in records:
                ...

    Parameters
    ----------
    tasks : list of dict
        work items for :func:`run_cell`.
    scheduler : str, optional
        address of a running Dask scheduler (``tcp://host:port``; needs ``seakeep[dask]``);
        default local worker processes.
    workers : int, optional
        local worker processes (1 thread each); default the number of cores (at most one per
        task); ``0`` runs the tasks one after the other in this process.
    in_flight : int, optional
        tasks submitted at once (default two per worker process or thread).
    """
    check_workers(scheduler, workers)
    client = cluster = None
    try:
        if tasks and scheduler:
            client, cluster = _open_client(scheduler, None, len(tasks))
            yield _distributed(client, tasks, in_flight)
        elif tasks and workers != 0:
            n = min(workers or os.cpu_count() or 1, len(tasks))  # no idle processes to start
            records = _local_pool(tasks, n, in_flight)
            try:
                yield records
            finally:
                records.close()  # stops the pool now, also when the caller stopped early
        else:
            yield (run_cell(t) for t in tasks)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


@attrs.define
class SweepResult:
    """What :func:`run_sweep` did: the Dataset; cells in all, reused from earlier runs, run
    now, failed (in the Dataset) and still pending; the wall time (s)."""

    dataset: Any
    n_cells: int
    n_reused: int
    n_run: int
    n_failed: int
    n_pending: int
    elapsed_s: float
    output: Path | None = None


def run_sweep(plan, output=None, *, scheduler: str | None = None,
              workers: int | None = None, keep_series=None, progress: bool | Callable = False,
              max_cells: int | None = None, in_flight: int | None = None,
              retry_failed: bool = False, command: str | None = None) -> SweepResult:
    """Run the cells of ``plan`` that are not finished yet and assemble the Dataset.

    Parameters
    ----------
    plan : SweepPlan
        from :func:`seakeep.sweep.plan_sweep`.
    output : path, optional
        ``.nc`` (netCDF, written atomically) or ``.zarr`` (needs zarr); finished cells are kept
        in ``<output>.cells/``. None: nothing is written and nothing resumed.
    scheduler : str, optional
        address of a running Dask scheduler (``tcp://host:port``; needs ``seakeep[dask]``);
        default local worker processes.
    workers : int, optional
        local worker processes (1 thread each); default the number of cores; ``0`` runs the
        cells one after the other in this process.
    keep_series : path, optional
        folder for the full result (netCDF) of every cell, ``<cell_id>.nc``; written by the
        workers, so with a remote cluster it must be on a shared file system.
    progress : bool or callable
        the progress bar on stderr (True, :class:`seakeep.progress.Progress`) or
        ``callable(done, failed)`` after each cell.
    max_cells : int, optional
        stop after this many newly run cells (debugging; the rest stays pending).
    in_flight : int, optional
        tasks submitted at once (default two per worker process or thread).
    retry_failed : bool
        run failed cells of an earlier invocation again.
    """
    from ..progress import Progress
    from .assembly import assemble
    from .store import cells_dir, check_output, load_cells, write_cell, write_sweep

    t0 = time.perf_counter()
    if output is not None:
        check_output(output)
    check_workers(scheduler, workers)
    if max_cells is not None and max_cells < 0:
        raise CaseError(f"--max-cells must be >= 0, got {max_cells}")
    cdir = cells_dir(output) if output is not None else None
    records = load_cells(cdir, plan) if cdir is not None else {}
    records = {k: r for k, r in records.items()
               if r.get("final", True) and not (retry_failed and r.get("status") == "failed")}
    if keep_series is not None:
        keep_series = Path(keep_series)
        keep_series.mkdir(parents=True, exist_ok=True)
    todo = [c for c in plan.cells if c.cell_id not in records]
    if max_cells is not None:
        todo = todo[:max_cells]
    n_reused = len(records)
    n_run = 0
    n_failed = sum(1 for r in records.values() if r.get("status") == "failed")
    if cdir is not None:
        cdir.mkdir(parents=True, exist_ok=True)
    bar = None
    try:
        with run_tasks([plan.task(c, keep_series) for c in todo], scheduler=scheduler,
                       workers=workers, in_flight=in_flight) as stream:
            # started once the cluster is up: the rate is that of the cells, not of the start
            bar = (Progress(len(plan.cells), "cells", done=n_reused, enabled=True)
                   if progress is True else None)
            for rec in stream:
                rec["finished_at"] = time.time()
                records[rec["cell_id"]] = rec
                if cdir is not None:
                    write_cell(cdir, rec)
                n_run += 1
                n_failed += rec["status"] == "failed"
                if bar is not None:
                    bar(n_reused + n_run, f"{n_failed} failed" if n_failed else "")
                elif callable(progress):
                    progress(n_reused + n_run, n_failed)
    finally:
        if bar is not None:
            bar.close()
    ds = assemble(plan, records, command=command)
    if output is not None:
        write_sweep(ds, output)
    n_pending = sum(1 for c in plan.cells if c.cell_id not in records)
    return SweepResult(dataset=ds, n_cells=len(plan.cells), n_reused=n_reused, n_run=n_run,
                       n_failed=n_failed, n_pending=n_pending,
                       elapsed_s=time.perf_counter() - t0, output=Path(output) if output else None)
