"""Results as labelled xarray Datasets, written to netCDF atomically.

Layout of a time-domain result: coordinates ``time`` (s), ``dof`` (heave, roll, pitch) and
``model`` (force-model names); variables ``motion(time, dof)`` and ``velocity(time, dof)`` in SI
(m, rad; m/s, rad/s), ``force(time, dof, model)`` (N, N m), ``wave_elevation(time)`` at the CG
and ``encounter_omega(component)`` in waves. Global attrs hold the case (TOML text), the force
models, the seakeep version, the command line, the status and the wall time.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__
from .constants import DOFS
from .io import atomic_path

__all__ = ["to_dataset", "write_netcdf", "netcdf_ready", "finite_part", "open_result", "UNITS"]

UNITS = {"heave": ("m", "m/s", "N"), "roll": ("rad", "rad/s", "N m"), "pitch": ("rad", "rad/s", "N m")}


def _attr_value(v):
    """netCDF attributes take str, numbers and 1-D arrays only."""
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    if isinstance(v, (int, float, str, np.integer, np.floating)):
        return v
    if v is None:
        return ""
    if isinstance(v, np.ndarray) and v.ndim <= 1 and v.dtype.kind in "iuf":
        return v
    return json.dumps(v, default=lambda o: np.asarray(o).tolist())


def to_dataset(out, command: str | None = None) -> xr.Dataset:
    """Build the result Dataset from a :class:`seakeep.simulation.RunOutput`."""
    ctx = out.ctx
    case = ctx.case
    names = [m.name for m in out.models]
    ds = xr.Dataset(
        data_vars={
            "motion": (("time", "dof"), out.motion, {
                "long_name": "motion from the calm-water equilibrium (heave up; roll starboard "
                             "down; pitch bow down)",
                "units": "m (heave), rad (roll, pitch)"}),
            "velocity": (("time", "dof"), out.velocity, {
                "long_name": "velocity", "units": "m/s (heave), rad/s (roll, pitch)"}),
            "force": (("time", "dof", "model"), out.forces, {
                "long_name": "generalised force of each model in the oxyz frame",
                "units": "N (heave), N m (roll, pitch)"}),
        },
        coords={
            "time": ("time", out.time, {"units": "s", "long_name": "time"}),
            "dof": ("dof", list(DOFS), {"long_name": "degree of freedom"}),
            "model": ("model", names, {"long_name": "force model"}),
        },
    )
    _cf_variables(ds, out)
    waves = ctx.waves
    if waves is not None and not waves.is_calm:
        x_cg = -ctx.speed * out.time * math.cos(ctx.heading)
        y_cg = ctx.speed * out.time * math.sin(ctx.heading)
        long = getattr(waves, "direction", None) is None
        ds["wave_elevation"] = ("time", np.array([
            waves.elevation(np.array([x]), t, None if long else np.array([y]))[0]
            for x, y, t in zip(x_cg, y_cg, out.time, strict=True)]),
                                {"units": "m", "long_name": "undisturbed wave elevation at the CG",
                                 "coordinates": "probe_x probe_y"})
        # where the elevation is taken: the CG's mean position in the earth frame
        ds["probe_x"] = ("time", x_cg, {"units": "m", "long_name": "earth X of the CG's mean "
                                                                   "position (waves travel to -X)"})
        ds["probe_y"] = ("time", y_cg, {"units": "m", "long_name": "earth Y of the CG's mean "
                                                                   "position"})
        ds = ds.assign_coords(component=np.arange(waves.n_components))
        ds["encounter_omega"] = ("component", waves.encounter_frequency(ctx.speed, ctx.heading),
                                 {"units": "rad/s", "long_name": "encounter frequency of each component"})
        ds["wave_omega"] = ("component", np.asarray(waves.omega), {"units": "rad/s",
                                                                   "long_name": "wave frequency"})
        ds["wave_amplitude"] = ("component", np.asarray(waves.amplitude),
                                {"units": "m", "long_name": "wave component amplitude"})
    reports = {m.name: m.report() for m in out.models if m.report()}
    part = ctx.particulars
    ds.attrs.update({
        "title": f"seakeep time-domain result: {case.name}",
        "case_name": case.name,
        "case_toml": case.to_toml(),
        "case_file": str(case.path) if case.path else "",
        "force_models": ",".join(names),
        "integrator": case.run.integrator,
        "time_step": case.run.dt,
        "seakeep_version": __version__,
        "command": command or " ".join(sys.argv),
        "status": out.status,
        "status_message": out.message,
        "wall_time_s": out.wall_time,
        "speed_m_s": ctx.speed,
        "heading_deg": math.degrees(ctx.heading),
        "mass_kg": ctx.mass,
        "GM_m": part["GM"],
        "natural_roll_period": ctx.natural_roll_period,
        "model_reports": json.dumps(reports, default=float),
        "step_warnings": "; ".join(getattr(out.step_report, "warnings", ()) or ()),
        "Conventions": "CF-1.8",
    })
    if "seed" in case.waves_options:  # an irregular sea: which realisation this is
        given = isinstance(case.data.get("waves"), dict) and "seed" in case.data["waves"]
        ds.attrs["wave_seed"] = int(case.waves_options["seed"])
        ds.attrs["wave_seed_source"] = "case" if given else "default (no waves.seed given)"
    return ds


def _cf_variables(ds: xr.Dataset, out) -> None:
    """One variable per degree of freedom with a single CF unit each (``motion(time, dof)``
    mixes m and rad). Roll is CF's ``platform_roll_angle`` (positive with the port side up, i.e.
    starboard down, as seakeep's); seakeep's pitch is bow down, the opposite of CF's
    ``platform_pitch_angle`` (nose up), so it carries no standard name."""
    ds["time"].attrs.update({"standard_name": "time", "axis": "T"})
    names = {"roll": "platform_roll_angle"}
    for j, d in enumerate(DOFS):
        unit, vunit, _ = UNITS[d]
        sign = {"heave": "up", "roll": "starboard down", "pitch": "bow down"}[d]
        ds[d] = ("time", out.motion[:, j], {"units": unit, "long_name": f"{d} from the "
                                             f"calm-water equilibrium, positive {sign}"})
        if d in names:
            ds[d].attrs["standard_name"] = names[d]
        ds[f"{d}_velocity"] = ("time", out.velocity[:, j], {"units": vunit,
                                                             "long_name": f"{d} velocity"})


def netcdf_ready(ds: xr.Dataset) -> xr.Dataset:
    """A shallow copy of ``ds`` whose attributes netCDF (and zarr) can store."""
    ds = ds.copy()
    ds.attrs = {k: _attr_value(v) for k, v in ds.attrs.items()}
    for v in ds.variables.values():
        v.attrs = {k: _attr_value(a) for k, a in v.attrs.items()}
    return ds


def write_netcdf(ds: xr.Dataset, path) -> Path:
    """Write atomically (:func:`seakeep.io.atomic_path`): an interrupted write never leaves a
    truncated file under the final name."""
    ds = netcdf_ready(ds)
    with atomic_path(path) as tmp:
        _to_netcdf4(ds, tmp)
    return Path(path)


def _to_netcdf4(ds: xr.Dataset, path: Path) -> None:
    """``ds.to_netcdf(path, engine="netcdf4")``, the same file, through xarray's netCDF4 store.

    ``to_netcdf`` asks dask which scheduler is active (to close the file after each chunk,
    and for a lock per file across its workers), which imports ``distributed`` (0.2 s) even
    for a Dataset in memory. A result is in memory and its temporary file is this process's
    alone, so the store is written directly under the netCDF library's own lock. Chunked
    (dask) data, or anything the direct path does not take, goes through ``to_netcdf``.
    """
    if any(v.chunks is not None for v in ds.variables.values()):
        ds.to_netcdf(path, engine="netcdf4")
        return
    unlimited = ds.encoding.get("unlimited_dims")  # what to_netcdf would take from the file
    if isinstance(unlimited, str):
        unlimited = [unlimited]
    try:
        from xarray.backends import NetCDF4DataStore
        from xarray.backends.netCDF4_ import NETCDF4_PYTHON_LOCK

        store = NetCDF4DataStore.open(str(path), mode="w", format="NETCDF4",
                                      lock=NETCDF4_PYTHON_LOCK)
        try:
            ds.dump_to_store(store, unlimited_dims=unlimited)
        finally:
            store.close()
    except (ImportError, AttributeError, TypeError, ValueError):
        # another xarray's internals, or data netCDF cannot hold: xarray's own path, with
        # its own checks and messages (mode "w" replaces whatever was started)
        ds.to_netcdf(path, engine="netcdf4")


def finite_part(ds: xr.Dataset) -> xr.Dataset:
    """The time steps of a result whose motion is finite (all of them unless it diverged)."""
    finite = np.all(np.isfinite(np.asarray(ds["motion"].values)), axis=1)
    return ds if finite.all() else ds.isel(time=np.flatnonzero(finite))


def open_result(path) -> xr.Dataset:
    """Open a result file fully into memory (the file is closed afterwards)."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()
