"""Parameter sweeps and batches: many simulations on one engine, resumable.

A sweep is the cartesian product of ``--vary key=values`` specifications applied to one base
case; a batch is the case files of a folder. Each cell (or case) is one time-domain
simulation (:func:`seakeep.simulation.simulate`) reduced to its summary
(:func:`seakeep.post.summary.run_summary`: steady roll amplitude, largest roll, onset time,
exceedances, status). Cells run on local single-threaded worker processes, on a
``dask.distributed`` scheduler (``seakeep[dask]``), or in this process, with a bounded number
of tasks in flight; each finished sweep cell is written at once to
``<output>.cells/<cell_id>.json`` (atomically), so an interrupted sweep re-run with the same
command runs only the cells that are missing. A cell that fails is recorded with its error
and does not stop the sweep.

The result is one ``xarray.Dataset`` with a dimension per varied key (coordinates in
case-file units: kn, deg, m, s, ...), the summary fields as variables, exceedance counts over
``angle``, and everything needed to rebuild the exact case of any cell: the base case TOML in
the attrs and the overrides of every cell in ``cell_overrides`` (see :func:`cell_case`).

Modules, in the order of a run:

* :mod:`~seakeep.sweep.spec`: ``--vary`` specifications and the keys they vary;
* :mod:`~seakeep.sweep.plan`: the base case and the cells with their ids;
* :mod:`~seakeep.sweep.engine`: one task -> one record (:func:`run_cell`), the runner
  (:func:`run_tasks`, shared by ``seakeep batch``) and :func:`run_sweep`;
* :mod:`~seakeep.sweep.store`: cell records and the result store on disk;
* :mod:`~seakeep.sweep.assembly`: records -> Dataset, and a cell -> its case;
* :mod:`~seakeep.sweep.command`: the ``seakeep sweep`` and ``seakeep batch`` commands (not
  imported here: it needs typer and the CLI helpers).
"""

from .assembly import INT_FIELDS, SUMMARY_FIELDS, assemble, cell_case
from .engine import SweepResult, cell_summary, run_cell, run_sweep, run_tasks
from .plan import CELL_FORMAT, Cell, SweepPlan, plan_sweep
from .spec import DEFAULT_ANGLES, EXCLUSIVE, SHORTCUTS, Vary, key_info, parse_vary
from .store import cells_dir, load_cells, open_sweep, write_cell, write_sweep

__all__ = ["Vary", "Cell", "SweepPlan", "SweepResult", "parse_vary", "plan_sweep", "run_cell",
           "run_sweep", "run_tasks", "assemble", "write_sweep", "open_sweep", "cell_case",
           "cell_summary", "cells_dir", "load_cells", "write_cell", "key_info", "SHORTCUTS",
           "EXCLUSIVE", "SUMMARY_FIELDS", "INT_FIELDS", "DEFAULT_ANGLES", "CELL_FORMAT"]

