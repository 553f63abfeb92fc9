"""Run every case file of a folder and tabulate the results: a sweep over case files.

``seakeep batch cases/safedor -o results/`` runs each ``*.toml`` on the sweep engine
(:func:`seakeep.sweep.engine.run_tasks`: local worker processes, a Dask scheduler, or this
process with ``--workers 0``) and writes ``results/<stem>.nc`` per case file (named by the
file, so two files with the same case ``name`` do not overwrite each other),
``results/summary.csv`` and ``results/summary.md``: the thesis's Table 7.3 columns (range
and mean steady roll amplitude) plus maximum roll, onset time, status and run time. A case
that fails is listed with its error; the others still finish.
"""

from __future__ import annotations

import csv
import io
import time
from pathlib import Path

from .io import write_text
from .schema import CaseError

__all__ = ["run_case_file", "run_batch", "case_task", "batch_row", "estimated_cost", "COLUMNS"]

COLUMNS = ["case", "status", "heading_deg", "froude", "steady_roll_range_deg",
           "steady_roll_amplitude_deg", "max_roll_deg", "onset_time_s", "steady_state_status",
           "parametric_roll", "frequency_ratio", "wall_time_s", "error"]


def case_task(path, outdir) -> dict:
    """The engine task (:func:`seakeep.sweep.engine.run_cell`) of one case file: its result
    goes to ``<outdir>/<file stem>.nc``."""
    path = Path(path)
    return {"cell_id": path.stem, "case_file": str(path),
            "series_path": str(Path(outdir).resolve() / f"{path.stem}.nc"),
            "command": f"seakeep batch ({path})", "labels": {"case": path.stem}}


def batch_row(rec: dict) -> dict:
    """The summary-table row of one engine record."""
    s = rec.get("summary") or {}
    row = {"case": rec["cell_id"], "status": rec["status"],
           "error": rec.get("error") or s.get("message") or ""}
    row.update(rec.get("condition") or {})
    row.update({k: s[k] for k in COLUMNS if k in s and k not in ("status", "wall_time_s")})
    row["wall_time_s"] = round(float(rec.get("wall_time_s") or 0.0), 2)
    return row


def estimated_cost(path) -> float:
    """A rough cost of running a case file, for the order in which a batch hands them out:
    simulated time (over ``run.dt`` when given) times the wave components the pressure
    integration sums at every step (measured: a 100-component sea costs about 8x a regular
    wave per step). 0 for a file that cannot be read (it fails at once)."""
    from .case import read_case_data

    try:
        data = read_case_data(path)
        run, waves = data.get("run", {}), data.get("waves", {})
        steps = float(run.get("duration", 60.0)) / float(run.get("dt", 1.0))
        components = (float(waves.get("n_components", 200))
                      if str(waves.get("kind", "")).startswith(("spectrum", "directional"))
                      else 1.0)
    except (CaseError, TypeError, ValueError, AttributeError):
        return 0.0
    return steps * (1.0 + components / 12.0)


def run_case_file(path: str, outdir: str) -> dict:
    """Run one case file in this process; never raises (errors come back in the row)."""
    from .sweep.engine import run_cell

    return batch_row(run_cell(case_task(path, outdir)))


def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.3f}"
    return str(v)


def run_batch(folder, outdir, workers: int | None = None, progress=None,
              scheduler: str | None = None) -> list[dict]:
    """Run every ``*.toml`` of ``folder`` (sorted) on the sweep engine.

    Parameters
    ----------
    folder, outdir : path
        the case files; where the results and tables go.
    workers : int, optional
        local worker processes (default the number of cores; 0: in this process).
    progress : callable, optional
        ``progress(row, done, total)`` after each case.
    scheduler : str, optional
        address of a running Dask scheduler instead of local workers.
    """
    from .sweep.engine import run_tasks

    folder, outdir = Path(folder), Path(outdir)
    files = sorted(folder.glob("*.toml"))
    if not files:
        raise CaseError(f"{folder}: no case files (*.toml)")
    outdir.mkdir(parents=True, exist_ok=True)
    rows = []
    t0 = time.perf_counter()
    # the costliest first (longest-processing-time order): a long irregular-sea case handed
    # out last would leave the other workers idle while it runs (SAFEDOR: 31.6 s -> 28.8 s of
    # the 57.6 s of cases on two workers)
    order = sorted(files, key=estimated_cost, reverse=True) if workers != 0 else files
    with run_tasks([case_task(f, outdir) for f in order], scheduler=scheduler,
                   workers=workers) as records:
        for rec in records:
            rows.append(batch_row(rec))
            if progress:
                progress(rows[-1], len(rows), len(files))
    rows.sort(key=lambda r: r["case"])
    where = (f"Dask scheduler {scheduler}" if scheduler else "this process" if workers == 0
             else "local worker processes")
    _write_tables(rows, outdir, time.perf_counter() - t0, where)
    return rows


def _write_tables(rows, outdir: Path, total: float, where: str) -> None:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow({k: _fmt(r.get(k)) for k in COLUMNS})
    write_text(outdir / "summary.csv", buf.getvalue())
    head = "| " + " | ".join(COLUMNS) + " |"
    sep = "|" + "---|" * len(COLUMNS)
    lines = [head, sep] + ["| " + " | ".join(_fmt(r.get(k)).replace("|", "/") for k in COLUMNS)
                           + " |" for r in rows]
    lines.append("")
    lines.append(f"{len(rows)} cases, {sum(r['status'] != 'failed' for r in rows)} ran, "
                 f"total wall time {total:.1f} s on {where}.")
    write_text(outdir / "summary.md", "\n".join(lines) + "\n")
