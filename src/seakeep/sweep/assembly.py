"""The sweep Dataset: cell records assembled over the varied dimensions, and the way back
from a cell of that Dataset to its exact case (:func:`cell_case`)."""

from __future__ import annotations

import copy
import json
import tomllib
from pathlib import Path

import numpy as np

from .plan import SweepPlan
from .spec import Vary

__all__ = ["SUMMARY_FIELDS", "INT_FIELDS", "assemble", "cell_case"]

#: numeric summary fields stored as float64 variables (NaN where a cell has no value)
SUMMARY_FIELDS = {
    "max_roll_deg": ("deg", "largest absolute roll angle"),
    "max_roll_time_s": ("s", "time of the largest roll"),
    "steady_roll_amplitude_deg": ("deg", "mean steady roll amplitude (Ovegard 2009 Table 7.3)"),
    "steady_roll_range_deg": ("deg", "range of the steady roll amplitudes (Table 7.3)"),
    "steady_state_start_s": ("s", "start of the steady state"),
    "onset_time_s": ("s", "parametric-roll onset time"),
    "onset_threshold_deg": ("deg", "roll angle that defines the onset"),
    "roll_frequency_rad_s": ("rad/s", "dominant roll frequency"),
    "roll_period_s": ("s", "dominant roll period"),
    "encounter_frequency_rad_s": ("rad/s", "encounter frequency"),
    "frequency_ratio": ("1", "encounter frequency / roll frequency"),
    "natural_roll_period_s": ("s", "natural roll period"),
    "encounter_to_natural_roll_ratio": ("1", "encounter frequency / natural roll frequency"),
    "heave_amplitude_m": ("m", "steady heave amplitude"),
    "max_heave_m": ("m", "largest absolute heave"),
    "pitch_amplitude_deg": ("deg", "steady pitch amplitude"),
    "max_pitch_deg": ("deg", "largest absolute pitch"),
    "significant_roll_amplitude_deg": ("deg", "mean of the highest third of roll amplitudes"),
    "GM_m": ("m", "calm-water metacentric height"),
    "simulated_s": ("s", "simulated time"),
}
#: integer summary fields (-1 where a cell has no value)
INT_FIELDS = {"roll_peaks": "number of roll amplitudes",
               "steady_roll_peaks": "number of steady roll amplitudes"}


def _coord_values(v: Vary) -> np.ndarray:
    vals = list(v.values)
    if all(isinstance(x, bool) for x in vals):
        return np.array(vals, dtype=bool)
    if all(isinstance(x, int) and not isinstance(x, bool) for x in vals):
        return np.array(vals, dtype=np.int64)
    if all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in vals):
        return np.array(vals, dtype=float)
    return np.array([str(x) for x in vals], dtype=object)


def assemble(plan: SweepPlan, records: dict[str, dict], command: str | None = None):
    """The sweep Dataset from the cell records (cells without a record are ``pending``).

    Variables over the varied dims: every :data:`SUMMARY_FIELDS` entry (float, NaN where
    missing), ``roll_peaks``/``steady_roll_peaks`` (int, -1 where missing),
    ``parametric_roll`` (int8: 1 yes, 0 no, -1 unknown), ``exceedances(..., angle)`` (int, -1
    where missing), ``status``, ``error``, ``steady_state_status``, ``cell_overrides`` (JSON
    list of ``[key, value]``; value null removes the key), ``cell_command``, ``cell_id``,
    ``worker`` (str) and ``wall_time_s`` (float).
    """
    import xarray as xr

    from .. import __version__
    from ..case import dumps_toml

    dims, shape = plan.dims, plan.shape
    n_ang = len(plan.angles)
    num = {k: np.full(shape, np.nan) for k in SUMMARY_FIELDS}
    ints = {k: np.full(shape, -1, dtype=np.int32) for k in INT_FIELDS}
    pr = np.full(shape, -1, dtype=np.int8)
    exc = np.full(shape + (n_ang,), -1, dtype=np.int32)
    wall = np.full(shape, np.nan)
    strs = {k: np.full(shape, "", dtype=object) for k in
            ("status", "error", "steady_state_status", "cell_overrides", "cell_command",
             "cell_id", "worker")}
    for c in plan.cells:
        i = c.index
        strs["cell_id"][i] = c.cell_id
        strs["cell_overrides"][i] = json.dumps([list(o) for o in c.overrides])
        strs["cell_command"][i] = plan.command(c)
        rec = records.get(c.cell_id)
        if rec is None:
            strs["status"][i] = "pending"
            continue
        strs["status"][i] = str(rec.get("status", "failed"))
        strs["error"][i] = str(rec.get("error") or "")
        strs["worker"][i] = str(rec.get("worker") or "")
        wall[i] = float(rec.get("wall_time_s", np.nan))
        s = rec.get("summary")
        if not s:
            continue
        for k in SUMMARY_FIELDS:
            v = s.get(k)
            if v is not None:
                num[k][i] = float(v)
        for k in INT_FIELDS:
            if s.get(k) is not None:
                ints[k][i] = int(s[k])
        if s.get("parametric_roll") is not None:
            pr[i] = 1 if s["parametric_roll"] else 0
        strs["steady_state_status"][i] = str(s.get("steady_state_status") or "")
        ex = s.get("exceedances") or {}
        for j, a in enumerate(plan.angles):
            val = ex.get(f"{a:g}")
            if val is not None:
                exc[i + (j,)] = int(val)

    data_vars = {}
    for k, (unit, long) in SUMMARY_FIELDS.items():
        data_vars[k] = (dims, num[k], {"units": unit, "long_name": long})
    for k, long in INT_FIELDS.items():
        data_vars[k] = (dims, ints[k], {"long_name": long, "comment": "-1: no value"})
    data_vars["parametric_roll"] = (dims, pr, {
        "long_name": "parametric roll (steady amplitude, or the largest roll, above the "
                     "threshold)", "flag_values": "1 yes, 0 no, -1 no value"})
    data_vars["exceedances"] = (dims + ("angle",), exc, {
        "long_name": "number of roll amplitudes above each angle", "comment": "-1: no value"})
    data_vars["wall_time_s"] = (dims, wall, {"units": "s",
                                             "long_name": "wall time of the cell (case, run, "
                                                          "summary)"})
    docs = {"status": "completed, capsized, diverged, failed or pending",
            "error": "why a cell failed or diverged",
            "steady_state_status": "steady-state status of the roll",
            "cell_overrides": "JSON list of [case key, value] applied to the base case "
                              "(null removes the key)",
            "cell_command": "seakeep run command line that runs the cell by itself",
            "cell_id": "hash of the cell's case; name of its cell and series files",
            "worker": "process that ran the cell (local:host:pid, or a Dask worker address)"}
    for k, arr in strs.items():
        data_vars[k] = (dims, arr.astype(str), {"long_name": docs[k]})
    coords = {}
    for v in plan.varies:
        attrs_ = {"case_key": v.key, "spec": v.spec, "long_name": v.key}
        if v.unit:
            attrs_["units"] = v.unit
        coords[v.dim] = (v.dim, _coord_values(v), attrs_)
    coords["angle"] = ("angle", np.array(plan.angles), {"units": "deg",
                                                        "long_name": "exceedance roll angle"})
    ds = xr.Dataset(data_vars, coords=coords)
    statuses = [str(s) for s in strs["status"].ravel()]
    ds.attrs.update({
        "title": f"seakeep sweep of {plan.base_data.get('name') or (plan.base_path.stem if plan.base_path else 'case')}",
        "base_case_toml": dumps_toml(plan.base_data),
        "base_case_file": str(plan.base_path) if plan.base_path else "",
        "base_sets": json.dumps([s if isinstance(s, str) else list(s) for s in plan.sets]),
        "varies": json.dumps([v.to_json() for v in plan.varies]),
        "exceedance_angles_deg": json.dumps(list(plan.angles)),
        "cells_total": len(plan.cells),
        "cells_failed": statuses.count("failed"),
        "cells_pending": statuses.count("pending"),
        "seakeep_version": __version__,
        "command": command or "",
    })
    return ds



def cell_case(ds, **labels):
    """The exact :class:`seakeep.case.Case` of one cell of a sweep Dataset.

    ``labels`` select the cell by its coordinates, e.g. ``cell_case(ds, speed=4.0,
    heading=180.0)``; every varied dim must be given.
    """
    from ..case import apply_overrides, case_from_dict

    sweep_dims = [d for d in ds["cell_overrides"].dims]
    missing = [d for d in sweep_dims if d not in labels]
    if missing:
        raise ValueError(f"cell_case needs a value for every varied dim; missing {missing}")
    raw = ds["cell_overrides"].sel(labels).item()
    overrides = [tuple(o) for o in json.loads(raw)]
    data = apply_overrides(tomllib.loads(ds.attrs["base_case_toml"]), overrides)
    path = Path(ds.attrs["base_case_file"]) if ds.attrs.get("base_case_file") else None
    return case_from_dict(copy.deepcopy(data), path=path)

