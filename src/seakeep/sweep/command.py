"""The ``seakeep sweep`` and ``seakeep batch`` commands: many runs on one engine."""

from __future__ import annotations

from pathlib import Path

import typer

from .. import cli_common as cc
from ..io import check_writable
from ..schema import CaseError
from ..units import SPEED_HELP, parse_values
from .engine import run_sweep
from .plan import plan_sweep
from .spec import DEFAULT_ANGLES
from .store import cells_dir

__all__ = ["sweep_command", "batch_command"]

SchedulerOpt = typer.Option(None, "--scheduler", help="address of a running Dask scheduler, "
                            "tcp://host:port (needs pip install 'seakeep\\[dask]'; default: "
                            "local worker processes)")
QuietOpt = cc.flag("--quiet", "-q", help="no progress bar")


def _sweep_interrupted(output=None, **_) -> str:
    if output is None:
        return ""
    cdir = cells_dir(output)
    n = len(list(cdir.glob("*.json"))) if cdir.is_dir() else 0
    return (f"{n} finished cells are in {cdir}; run the same command again to finish the "
            "sweep")


@cc.guard(on_interrupt=_sweep_interrupted)
def sweep_command(
    case: Path = cc.CaseArg,
    vary: list[str] = typer.Option(
        None, "--vary", metavar="KEY=VALUES", help="start:stop:step, start:stop or a,b,c with an "
        f"optional unit (speed=0:20:2kn, heading=0:180:15, waves.height=2,4,6, "
        f"waves.seed=1:20; speeds: {SPEED_HELP}); repeatable, the cells are their product"),
    output: Path = typer.Option(
        None, "-o", "--output", help="result: sweep.nc (or .zarr); finished cells are kept in "
        "<output>.cells/ and reused by the same command"),
    scheduler: str = SchedulerOpt,
    workers: int = typer.Option(
        None, "--workers", min=0, help="local worker processes, 1 thread each (default: the "
        "number of cores; 0: run in this process)"),
    keep_series: Path = typer.Option(
        None, "--keep-series", help="folder for the full time series of every cell "
        "(netCDF, <cell_id>.nc)"),
    quiet: bool = QuietOpt,
    max_cells: int = typer.Option(
        None, "--max-cells", min=0, help="run at most this many new cells, then stop "
        "(debugging)"),
    retry_failed: bool = cc.flag("--retry-failed", help="run the failed cells of an earlier run "
                                 "again"),
    angles: str = typer.Option(
        None, "--angles", help="exceedance roll angles, deg: a,b,c or start:stop:step "
        "(default 5,10,15,20,25,30)"),
    json_out: bool = cc.json_option("the cell counts and the output file"),
    sets: list[str] = typer.Option(
        None, "--set", metavar="KEY=VALUE", help="override a key of the base case: "
        "key.path=value (repeatable)"),
):
    """Sweep a case over the cartesian product of --vary keys in parallel; resumable.

    Each cell is one simulation reduced to its summary. Finished cells are written at once to
    OUTPUT.cells/, so the same command run again after an interruption runs only the rest.
    A failed cell is recorded in the result (status, error) and does not change the exit code.
    """
    if not vary:
        raise CaseError("a sweep needs at least one --vary key=values "
                        "(e.g. --vary speed=0:20:2kn --vary heading=0:180:15)")
    if output is None:
        raise CaseError("give the result file: -o sweep.nc (or .zarr)")
    ang = tuple(parse_values(angles, "deg", "--angles")) if angles else DEFAULT_ANGLES
    check_writable(output, store=output.suffix.lower() == ".zarr")
    plan = plan_sweep(case, list(vary), sets=list(sets or []), angles=ang)
    res = run_sweep(plan, output, scheduler=scheduler, workers=workers,
                    keep_series=keep_series, progress=not quiet and _tty(),
                    max_cells=max_cells, retry_failed=retry_failed, command=cc.command_line())
    if json_out:
        cc.echo_json({"output": str(output),
                      "dims": {v.dim: len(v.values) for v in plan.varies},
                      "cells": res.n_cells, "reused": res.n_reused, "run": res.n_run,
                      "failed": res.n_failed, "pending": res.n_pending,
                      "elapsed_s": res.elapsed_s})
        return
    shape = " x ".join(f"{v.dim} {len(v.values)}" for v in plan.varies)
    line = (f"sweep {shape}: {res.n_cells} cells, {res.n_reused} from earlier runs, "
            f"{res.n_run} run now, {res.n_failed} failed")
    if res.n_pending:
        line += f", {res.n_pending} pending (run the same command again to finish)"
    typer.echo(f"{line}; {res.elapsed_s:.1f} s -> {output}")


def _tty() -> bool:
    import sys

    return sys.stderr.isatty()


def _batch_interrupted(output=None, **_) -> str:
    done = sorted(Path(output).glob("*.nc")) if output is not None and Path(output).is_dir() else []
    return (f"{len(done)} finished results are in {output}; run the same command again to "
            "run the whole batch")


@cc.guard(on_interrupt=_batch_interrupted)
def batch_command(
    folder: Path = typer.Argument(..., help="folder of case files (*.toml)"),
    output: Path = typer.Option(..., "-o", "--output", help="results folder: <file stem>.nc "
                                "per case file, summary.csv, summary.md"),
    workers: int = typer.Option(None, "--workers", min=0, help="local worker processes "
                                "(default: the number of cores; 0: run in this process)"),
    scheduler: str = SchedulerOpt,
    quiet: bool = QuietOpt,
    json_out: bool = cc.json_option("the summary rows"),
):
    """Run every case file of a folder in parallel; one netCDF per file and a summary table.

    Exit code 1 when a case failed (the others still run; the table lists its error).
    """
    from ..batch import run_batch
    from ..progress import Progress

    if not folder.is_dir():
        cc.fail(f"{folder}: not a folder")
    if output.exists() and not output.is_dir():
        cc.fail(f"-o {output}: is a file; batch writes a folder of results")
    cc.writable(o=output / "summary.csv")
    n = len(list(folder.glob("*.toml")))
    bar = Progress(n, "cases", enabled=not quiet and _tty())

    def progress(row, done, total):
        bar(done, f"{row['case']}: {row['status']}")
        if row["status"] == "failed" and not quiet:
            bar.note(f"{row['case']}: failed - {row['error']}")

    try:
        rows = run_batch(folder, output, workers, progress, scheduler=scheduler)
    finally:
        bar.close()
    if json_out:
        cc.echo_json(rows)
    else:
        typer.echo((output / "summary.md").read_text())
    if any(r["status"] == "failed" for r in rows):
        raise typer.Exit(cc.EXIT_FAILED)
