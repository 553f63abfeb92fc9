"""Ensembles of irregular-sea realisations (``seakeep run CASE --realisations N``).

N independent realisations of the case's sea (seeds: :mod:`seakeep.waves.seeding`), run in
parallel on the sweep engine (:func:`seakeep.sweep.engine.run_tasks`: local worker processes,
a Dask scheduler, or this process with ``workers = 0``), gathered into one Dataset along a
``realisation`` dimension with each realisation's wave seed, seed-sequence spawn key, status
and wall time as coordinates. Parametric-roll statistics need many hours of sea; each
realisation is an ordinary run, so the per-realisation results are exactly those of
``seakeep run --set waves.seed=<seed>``.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import xarray as xr

from .case import Case, case_from_dict
from .schema import CaseError
from .waves.seeding import case_key, condition_key, integer_seed, realisation_seed

__all__ = ["realisation_tasks", "run_ensemble"]

_IRREGULAR = ("spectrum",)


def _condition_key(case: Case) -> int:
    w = case.waves_options
    return condition_key(case.speed, case.heading, float(w.get("hs", math.nan)),
                         float(w.get("tp", math.nan)), str(w.get("spectrum", "jonswap")),
                         w.get("gamma"))


def realisation_tasks(data: dict, path: Path | None, n: int, outdir: Path,
                      command: str | None = None) -> list[dict]:
    """Sweep-engine tasks of realisations ``0 .. n-1`` of the case tables ``data``."""
    if n < 1:
        raise CaseError(f"--realisations must be at least 1, got {n}")
    case = case_from_dict(data, path=path)
    if case.waves_kind not in _IRREGULAR:
        raise CaseError(f"--realisations needs an irregular sea (waves.kind = \"spectrum\"); "
                        f"the case has waves.kind = \"{case.waves_kind}\"", key="waves.kind")
    ckey, qkey = case_key(case), _condition_key(case)
    tasks = []
    for i in range(n):
        ss = realisation_seed(ckey, qkey, i)
        seed = integer_seed(ss)
        tasks.append({"cell_id": f"realisation-{i:05d}", "base_data": data,
                      "base_path": str(path) if path else None,
                      "overrides": [("waves.seed", seed)],
                      "series_path": str(outdir / f"realisation-{i:05d}.nc"),
                      "command": command,
                      "labels": {"realisation": i, "seed": seed, "entropy": str(ss.entropy),
                                 "spawn_key": list(ss.spawn_key)}})
    return tasks


def run_ensemble(data: dict, path: Path | None, n: int, *, scheduler: str | None = None,
                 workers: int | None = None, command: str | None = None,
                 progress=None) -> xr.Dataset:
    """Run ``n`` realisations and return them along ``realisation``.

    Raises CaseError when every realisation failed; failed ones are left out of the Dataset
    (their status is in the ``realisation_status`` attribute).
    """
    from .sweep.engine import run_tasks

    with tempfile.TemporaryDirectory(prefix="seakeep-ensemble-") as tmp:
        tasks = realisation_tasks(data, path, n, Path(tmp), command)
        records = {}
        with run_tasks(tasks, scheduler=scheduler, workers=workers) as done:
            for rec in done:
                records[rec["labels"]["realisation"]] = rec
                if progress is not None:
                    progress(len(records), n)
        parts, failed = [], {}
        for i in range(n):
            rec = records.get(i)
            if rec is None or rec["status"] == "failed":
                failed[i] = rec["error"] if rec else "not run"
                continue
            with xr.open_dataset(tasks[i]["series_path"]) as ds:
                ds = ds.load()
            lab = rec["labels"]
            parts.append(ds.expand_dims(realisation=[i]).assign_coords(
                seed=("realisation", [lab["seed"]]),
                status=("realisation", [rec["status"]]),
                wall_time=("realisation", [float(rec["wall_time_s"])])))
    if not parts:
        raise CaseError(f"every realisation failed: {next(iter(failed.values()))}")
    out = xr.concat(parts, dim="realisation", join="outer", combine_attrs="drop_conflicts")
    out["realisation"].attrs.update(long_name="realisation number of the irregular sea",
                                    units="1")
    out["seed"].attrs.update(long_name="waves.seed of the realisation (from "
                             "SeedSequence(entropy, spawn_key=(condition key, realisation)))",
                             units="1")
    out["status"].attrs.update(long_name="run status")
    out["wall_time"].attrs.update(long_name="wall time of the realisation", units="s")
    first = records[int(out.realisation[0])]["labels"]
    out.attrs.update(seed_entropy=first["entropy"], seed_condition_key=int(first["spawn_key"][0]),
                     n_realisations=int(n), n_failed=len(failed))
    # the realisations differ only in waves.seed (the seed coordinate), so their attributes
    # that name it conflict and were dropped: keep those of the first, saying so
    first_attrs = parts[0].attrs
    for key in ("case_toml", "step_warnings"):
        if key in first_attrs and key not in out.attrs:
            out.attrs[key] = first_attrs[key]
    if "case_toml" in out.attrs:
        out.attrs["case_toml_note"] = ("the case of the first realisation; the others differ "
                                       "only in waves.seed (the seed coordinate)")
    if failed:
        out.attrs["failed_realisations"] = "; ".join(f"{i}: {e}" for i, e in failed.items())
    return out
