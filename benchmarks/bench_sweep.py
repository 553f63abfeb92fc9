"""Throughput of many runs: sweeps in one process and on local workers; start-up; batches.

Default: for the same small sweep of the box ship in regular waves (``fk`` + linear
damping), the wall time per cell run one after the other in this process (``--workers 0``),
the wall time and cells per second on a pool of 1 and of 2 local worker processes (what
``--workers N`` uses; the pool's start, about a second to spawn the processes and import
seakeep in them, is measured apart), and the overhead per cell of the pool (1 worker against
this process); with ``dask.distributed`` installed also the same on a Dask ``LocalCluster``
(what ``--scheduler`` connects to). Cell files are written as in a real sweep (to a temporary
folder).

``--realistic`` adds the figures of issue 12, each a whole process timed from outside (as a
user sees it): a 1-s ``seakeep run`` of the default case with a warm set-up cache, without
and with ``-o`` (minimum and median of ``--repeats``); ``seakeep batch cases/safedor`` on
``--workers`` processes (warm cache; ``--cold`` also with an empty cache first); and an
ensemble of ``--realisations`` realisations of ``--ensemble-duration`` s of the T08 sea,
extrapolated to 64 x 30 min when smaller. The load average is recorded with each figure: on a
shared machine a figure means little without it.

Not a test: numbers depend on the machine and its load.

    python benchmarks/bench_sweep.py [--cells 24] [--duration 15] [--json out.json]
    python benchmarks/bench_sweep.py --realistic [--no-sweep] [--cold] [--realisations 8]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from seakeep.sweep import plan_sweep, run_sweep

ROOT = Path(__file__).resolve().parents[1]


def load() -> float:
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")


def make_plan(n_cells: int, duration: float, first: int = 0):
    # n_cells distinct speeds: every cell is a different case (no cell is reused)
    speeds = ",".join(f"{0.25 * i:g}" for i in range(first, first + n_cells))
    sets = [f"run.duration={duration}", 'run.forces=["fk","linear-damping"]',
            'waves.kind="regular"', "waves.height=1.0", "waves.period=5.0"]
    return plan_sweep(ROOT / "cases" / "box-ship.toml", [f"speed={speeds}"], sets=sets)


def timed_sweep(plan, tmp: Path, tag: str, **kw) -> tuple[float, float]:
    """Wall time of the sweep and the mean time of a cell measured inside the cell (case,
    simulation, summary): their difference is what the execution adds, independent of how
    fast the machine happens to compute the cells right now."""
    t0 = time.perf_counter()
    res = run_sweep(plan, tmp / f"{tag}.nc", **kw)
    dt = time.perf_counter() - t0
    assert res.n_run == len(plan.cells) and res.n_failed == 0, (res.n_run, res.n_failed)
    return dt, float(res.dataset["wall_time_s"].mean())


def sweep_figures(n_cells: int, duration: float) -> dict:
    plan = make_plan(n_cells, duration)
    n = len(plan.cells)
    out = {"cells": n, "simulated_s_per_cell": duration, "load_before": load()}
    print(f"sweep of {n} box-ship cells, {duration:g} s simulated each, {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        t_serial, c_serial = timed_sweep(plan, tmp, "serial", workers=0)
        out["serial"] = {"wall_s": t_serial, "cell_s": c_serial}
        print(f"  one process (--workers 0):      {t_serial:7.2f} s  {n / t_serial:6.2f} "
              f"cells/s  (a cell {1e3 * c_serial:6.1f} ms inside, "
              f"{1e3 * (t_serial / n - c_serial):+6.1f} ms around it)")
        for nw in (1, 2):
            # the pool's start: a sweep of one cell per worker, less the cell itself
            t_small, c_small = timed_sweep(make_plan(nw, 1.0, first=n), tmp, f"start{nw}",
                                           workers=nw)
            t, c = timed_sweep(plan, tmp, f"w{nw}", workers=nw)
            start = t_small - c_small
            out[f"pool_{nw}"] = {"wall_s": t, "cell_s": c, "start_s": start}
            # a fresh pool per sweep: its first cell in each worker also loads the compiled
            # kernel and the lazy imports, which the mean cell time includes
            print(f"  {nw} worker{'s' if nw > 1 else ' '} (local pool):      {t:7.2f} s  "
                  f"{n / t:6.2f} cells/s  (a cell {1e3 * c:6.1f} ms inside, first cells "
                  f"included; pool start {start:.2f} s)")
        t1 = out["pool_1"]["wall_s"] - out["pool_1"]["start_s"]
        out["pool_overhead_ms_per_cell"] = 1e3 * (t1 - t_serial) / n
        print(f"  overhead per cell of the pool, 1 worker vs one process: "
              f"{out['pool_overhead_ms_per_cell']:+.1f} ms of wall time (pool start apart)")
        out["pool_speedup_2_vs_1"] = out["pool_1"]["wall_s"] / out["pool_2"]["wall_s"]
        print(f"  speed-up 2 workers vs 1 (starts included): {out['pool_speedup_2_vs_1']:.2f}x")
        try:
            out["dask"] = dask_figures(plan, tmp)
        except ImportError:
            print("  (dask.distributed not installed: no --scheduler figures)")
    out["load_after"] = load()
    print(f"  (load average: {out['load_before']:.2f} before, {out['load_after']:.2f} after, "
          f"on {os.cpu_count()} cores)")
    return out


def dask_figures(plan, tmp: Path) -> dict:
    """The same sweep on a Dask LocalCluster of 2 workers (the --scheduler path)."""
    import logging

    from distributed import Client, LocalCluster

    n = len(plan.cells)
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)
    client = Client(cluster)
    start = time.perf_counter() - t0
    try:
        # a warm-up sweep of other cells: imports are loaded once per worker process
        timed_sweep(make_plan(4, 1.0, first=2 * n), tmp, "dwarm",
                    scheduler=cluster.scheduler_address)
        t, c = timed_sweep(plan, tmp, "dask2", scheduler=cluster.scheduler_address)
    finally:
        client.close()
        cluster.close()
    print(f"  2 workers (Dask, cluster up):   {t:7.2f} s  {n / t:6.2f} cells/s  (a cell "
          f"{1e3 * c:6.1f} ms inside; cluster start {start:.2f} s)")
    return {"wall_s": t, "cell_s": c, "cluster_start_s": start}


# ----------------------------------------------------------------- whole-process figures

def seakeep_cmd(*args) -> list[str]:
    return [sys.executable, "-m", "seakeep", *map(str, args)]  # as the console script starts


def whole_process(cmd, repeats: int, env=None) -> dict:
    """Wall and CPU seconds (user + system of the child) of ``cmd``, ``repeats`` times."""
    walls, cpus = [], []
    for _ in range(repeats):
        before = os.times()
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
        walls.append(time.perf_counter() - t0)
        after = os.times()
        cpus.append((after.children_user - before.children_user)
                    + (after.children_system - before.children_system))
    return {"wall_min_s": min(walls), "wall_median_s": statistics.median(walls),
            "cpu_min_s": min(cpus), "cpu_median_s": statistics.median(cpus), "runs": repeats}


def realistic_figures(args, tmp: Path) -> dict:
    out = {}
    out["start_up"] = {}
    for label, extra in (("run_1s", []), ("run_1s_netcdf", ["-o", tmp / "r.nc"])):
        cmd = seakeep_cmd("run", "--duration", "1", "-q", *extra)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)  # warm the cache
        la = load()
        fig = whole_process(cmd, args.repeats)
        fig["load"] = la
        out["start_up"][label] = fig
        print(f"  seakeep run --duration 1 {' '.join(map(str, extra[:1])):<3} whole process: "
              f"wall min {fig['wall_min_s']:.2f} s median {fig['wall_median_s']:.2f} s, CPU "
              f"median {fig['cpu_median_s']:.2f} s (load {la:.2f})")
    safedor = ROOT / "cases" / "safedor"
    runs = [("warm", None)]
    if args.cold:
        runs.insert(0, ("cold", tmp / "cold-cache"))
    out["batch"] = {}
    for label, cache in runs:
        env = dict(os.environ, SEAKEEP_CACHE=str(cache)) if cache else None
        la = load()
        t0 = time.perf_counter()
        subprocess.run(seakeep_cmd("batch", safedor, "-o", tmp / f"batch-{label}", "-q",
                                   "--workers", args.workers), check=True,
                       stdout=subprocess.DEVNULL, env=env)
        wall = time.perf_counter() - t0
        out["batch"][label] = {"wall_s": wall, "workers": args.workers, "load_before": la,
                               "load_after": load()}
        print(f"  seakeep batch cases/safedor --workers {args.workers} ({label} cache): "
              f"{wall:.1f} s wall (load {la:.2f} before, {load():.2f} after)")
    n, dur = args.realisations, args.ensemble_duration
    la = load()
    t0 = time.perf_counter()
    subprocess.run(seakeep_cmd("run", ROOT / "cases" / "safedor" / "T08.toml",
                               "--realisations", n, "--duration", dur, "--workers",
                               args.workers, "-o", tmp / "e.nc"), check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    scale = (64 * 1800.0) / (n * dur)
    out["ensemble"] = {"realisations": n, "duration_s": dur, "workers": args.workers,
                       "wall_s": wall, "load_before": la, "load_after": load(),
                       "extrapolated_64x1800s_s": wall * scale if scale != 1 else wall,
                       "extrapolated": scale != 1}
    print(f"  T08 ensemble {n} x {dur:g} s on {args.workers} workers: {wall:.1f} s wall"
          + (f"; x{scale:.1f} for 64 x 30 min: {wall * scale / 60:.1f} min (extrapolated, "
             f"the pool start counted {scale:.0f} times: an upper bound)" if scale != 1 else "")
          + f" (load {la:.2f} before, {load():.2f} after)")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=24)
    ap.add_argument("--duration", type=float, default=15.0, help="simulated s per cell")
    ap.add_argument("--realistic", action="store_true", help="start-up, batch and ensemble")
    ap.add_argument("--no-sweep", action="store_true", help="skip the box-ship sweep")
    ap.add_argument("--cold", action="store_true", help="also the batch with an empty cache")
    ap.add_argument("--repeats", type=int, default=5, help="runs of each start-up figure")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--realisations", type=int, default=8)
    ap.add_argument("--ensemble-duration", type=float, default=1800.0)
    ap.add_argument("--json", type=Path, help="write the figures here as JSON")
    args = ap.parse_args()
    out = {"cores": os.cpu_count(), "python": sys.version.split()[0],
           "date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())}
    try:
        import dask  # noqa: F401

        out["dask_installed"] = True
    except ImportError:
        out["dask_installed"] = False
    if not args.no_sweep:
        out["sweep"] = sweep_figures(args.cells, args.duration)
    if args.realistic:
        with tempfile.TemporaryDirectory() as d:
            out.update(realistic_figures(args, Path(d)))
    if args.json:
        args.json.write_text(json.dumps(out, indent=2) + "\n")
        print(f"figures written to {args.json}")


if __name__ == "__main__":
    main()
