"""The ``seakeep`` command line (typer).

Degrees and knots appear only here and in case files; everything inside is SI (the parsing of
speeds, angles and ranges is :mod:`seakeep.units`). Bad input gives a one-line error naming the
file and key, and exit code 2; the exit codes are in :mod:`seakeep.cli_common`.
"""

from __future__ import annotations

import math
import sys
from enum import Enum
from pathlib import Path

import numpy as np
import typer

from . import __version__, plugins
from .cli_common import (
    EXIT_CAPSIZED,
    EXIT_CODES_HELP,
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    CaseArg,
    OneLineErrors,
    SetOpt,
    command_line,
    echo_json,
    fail,
    flag,
    guard,
    json_option,
    sigterm_as_interrupt,
    writable,
)
from .constants import DOFS
from .schema import CaseError
from .units import SPEED_HELP, parse_quantity, parse_speed, parse_values

app = typer.Typer(cls=OneLineErrors, add_completion=False, no_args_is_help=True,
                  help="seakeep: time-domain ship motions in waves and parametric rolling.",
                  epilog=EXIT_CODES_HELP)


class Integrator(str, Enum):
    """The built-in integrators (a plugin's: ``--set run.integrator=NAME``)."""

    abm4 = "abm4"
    rk4 = "rk4"
    adaptive = "adaptive"


class PlotKind(str, Enum):
    time = "time"
    rao = "rao"
    gz = "gz"
    decay = "decay"
    polar = "polar"
    map = "map"


class DecayMethod(str, Enum):
    energy = "energy"
    ode = "ode"


class RollUnit(str, Enum):
    deg = "deg"
    rad = "rad"


class Layout(str, Enum):
    """Layouts of netCDF outputs: seakeep's own, or Capytaine's dims and names."""

    seakeep = "seakeep"
    capytaine = "capytaine"


def _version(value: bool):
    if value:
        typer.echo(f"seakeep {__version__}")
        raise typer.Exit()


@app.callback()
def _main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       metavar="", help="print the seakeep version and exit")):
    """seakeep: time-domain ship motions in waves and parametric rolling.

    Degrees and knots on the command line and in case files; SI everywhere else. Speeds:
    10kn, 5.1m/s, or a bare number in knots. Ranges: start:stop:step (inclusive), a,b,c or
    one value.
    """


def _load(case: Path | None, sets: list[str] | None, extra: list | None = None):
    from .case import default_case_path, load_case, parse_override

    path = case if case is not None else default_case_path()
    overrides = [parse_override(s) for s in (sets or [])] + list(extra or [])
    return load_case(path, overrides)


def _regular_wave(case: Path | None, height, period, length) -> dict:
    """The ``[waves]`` of ``--wave-height/--wave-period/--wave-length``: what is not given
    is kept from the case's regular wave (so ``--wave-height 4`` changes only the height)."""
    from .case import default_case_path, read_case_data

    if period is not None and length is not None:
        fail("give --wave-period or --wave-length, not both")
    path = case if case is not None else default_case_path()
    try:
        old = read_case_data(path).get("waves", {})
    except Exception:  # noqa: BLE001 - an unreadable case is reported when it is loaded
        old = {}
    old = old if isinstance(old, dict) and old.get("kind", "regular") == "regular" else {}
    wave = {"kind": "regular"}
    if height is None:
        height = old.get("height")
    if period is None and length is None:
        period, length = old.get("period"), old.get("length")
    if height is None or (period is None and length is None):
        fail(f"{path}: the case has no regular wave to change: give --wave-height and one of "
             "--wave-period, --wave-length")
    wave["height"] = height
    wave.update({"period": period} if period is not None else {"length": length})
    return wave


def _run_interrupted(output=None, **_) -> str:
    """Ctrl-C outside the stepping (loading, coefficients, writing): nothing is kept."""
    return "nothing saved" + (f" ({output} is untouched)" if output is not None else "")


@app.command()
@guard(on_interrupt=_run_interrupted)
def run(
    case: Path = CaseArg,
    output: Path = typer.Option(None, "-o", "--output", help="result netCDF file"),
    forces: str = typer.Option(None, "--forces", help="comma-separated force models, e.g. "
                               "fk,memory,ikeda (see seakeep plugins)"),
    duration: float = typer.Option(None, "--duration", help="simulated time, s"),
    dt: float = typer.Option(None, "--dt", help="time step, s"),
    integrator: Integrator = typer.Option(None, "--integrator", help="time integrator"),
    wave_height: float = typer.Option(None, "--wave-height", help="regular wave height, m "
                                      "(a wave option not given is kept from the case's "
                                      "regular wave)"),
    wave_period: float = typer.Option(None, "--wave-period", help="regular wave period, s"),
    wave_length: float = typer.Option(None, "--wave-length", help="regular wave length, m"),
    heading: str = typer.Option(None, "--heading", help="wave heading, deg (180 = head seas; "
                                "or with a unit: 3.14rad)"),
    speed: str = typer.Option(None, "--speed", help=f"ship speed: {SPEED_HELP}"),
    froude: float = typer.Option(None, "--froude", help="Froude number (instead of --speed)"),
    captive: bool = flag("--captive", help="hold the hull at its mean position and record the "
                         "forces"),
    coefficients: str = typer.Option(None, "--coefficients", help="coefficient provider: lewis, "
                                     "frank, or a plugin's (see seakeep plugins)"),
    quiet: bool = flag("--quiet", "-q", help="no progress bar"),
    json_out: bool = json_option("the run summary"),
    realisations: int = typer.Option(None, "--realisations", min=1, help="irregular seas: run "
                                     "N independent realisations (recorded seeds), written "
                                     "along a realisation dimension"),
    workers: int = typer.Option(None, "--workers", min=0, help="with --realisations: local "
                                "worker processes (default: the cores; 0: this process)"),
    scheduler: str = typer.Option(None, "--scheduler", help="with --realisations: address of "
                                  "a running Dask scheduler, tcp://host:port"),
    sets: list[str] = SetOpt,
):
    """Run a time-domain simulation and write its result (netCDF).

    Exit codes: 1 when the simulation diverged (numerical blow-up: the message names the step
    and its limits; the summary of the finite part is printed), 3 when the ship capsized (the
    result is saved), 130 when interrupted (Ctrl-C, SIGTERM: the partial result is saved as
    OUTPUT-STEM.interrupted.nc beside OUTPUT).
    """
    from .post.summary import add_summary, run_summary
    from .results import to_dataset, write_netcdf
    from .simulation import simulate

    writable(o=output)  # before the run, not after it
    extra = []
    if forces is not None:
        names = [f.strip() for f in forces.split(",") if f.strip()]
        if not names:
            fail(f"--forces {forces!r}: no force model named (e.g. --forces "
                 "hydrostatic,linear-damping; see seakeep plugins)")
        extra.append(("run.forces", names))
    if heading is not None:
        heading = parse_quantity(heading, "deg", "--heading")
    for key, val in (("run.duration", duration), ("run.dt", dt),
                     ("run.integrator", integrator.value if integrator else None),
                     ("condition.heading", heading)):
        if val is not None:
            extra.append((key, val))
    if speed is not None and froude is not None:
        fail("give --speed or --froude, not both")
    # the command line wins over the case: drop the other way of giving the speed
    if speed is not None:
        extra += [("condition.froude", None), ("condition.speed", parse_speed(speed, unit="kn"))]
    if froude is not None:
        extra += [("condition.speed", None), ("condition.froude", froude)]
    if captive:
        extra.append(("run.captive", True))
    if coefficients:
        extra.append(("run.coefficients", coefficients))
    if wave_height is not None or wave_period is not None or wave_length is not None:
        extra.append(("waves", _regular_wave(case, wave_height, wave_period, wave_length)))
    if realisations is not None:
        return _run_ensemble(case, sets, extra, realisations, workers, scheduler, output,
                             json_out)
    if workers is not None or scheduler is not None:
        fail("--workers and --scheduler go with --realisations")
    c = _load(case, sets, extra)
    from .progress import Progress

    with Progress(c.run.duration, "s", enabled=not quiet and sys.stderr.isatty()) as bar:
        out = simulate(c, progress=bar if bar.enabled else None)
    for w in out.step_report.warnings if out.step_report else ():
        typer.echo(f"warning: {w}", err=True)
    ds = to_dataset(out, command=command_line())
    summary = _run_summary(ds, run_summary)
    ds = add_summary(ds, summary)
    if out.status == "interrupted" and output is not None:
        output = output.with_name(f"{output.stem}.interrupted{output.suffix or '.nc'}")
    if output is not None:
        write_netcdf(ds, output)
    if json_out:
        echo_json(summary)
    else:
        typer.echo(_format_summary(c.name, summary, output))
    if out.status == "diverged":
        typer.echo(f"error: {out.message}", err=True)
        raise typer.Exit(EXIT_FAILED)
    if out.status == "capsized":
        typer.echo(f"capsized: {out.message} (exit code {EXIT_CAPSIZED})", err=True)
        raise typer.Exit(EXIT_CAPSIZED)
    if out.status == "interrupted":
        where = (f"the partial result is saved in {output}" if output is not None
                 else "nothing saved (no -o given)")
        typer.echo(f"interrupted: {out.message}; {where}", err=True)
        raise typer.Exit(EXIT_INTERRUPTED)


def _run_ensemble(case, sets, extra, n, workers, scheduler, output, json_out):
    """``seakeep run --realisations N``: :func:`seakeep.ensemble.run_ensemble`."""
    from .case import apply_overrides, default_case_path, parse_override, read_case_data
    from .ensemble import run_ensemble
    from .results import write_netcdf

    path = case if case is not None else default_case_path()
    data = apply_overrides(read_case_data(path),
                           [parse_override(s) for s in (sets or [])] + list(extra))
    if output is None:
        output = Path(f"{Path(path).stem}-realisations.nc")
    ds = run_ensemble(data, Path(path), n, scheduler=scheduler, workers=workers,
                      command=command_line())
    write_netcdf(ds, output)
    roll = np.degrees(np.abs(ds["motion"].sel(dof="roll")).max("time").values) \
        if "motion" in ds else np.full(ds.sizes["realisation"], np.nan)
    summary = {"realisations": int(ds.sizes["realisation"]), "failed": int(ds.attrs["n_failed"]),
               "seeds": [int(v) for v in ds["seed"].values],
               "max_roll_deg": [round(float(v), 3) for v in roll],
               "status": [str(v) for v in ds["status"].values], "output": str(output)}
    if json_out:
        echo_json(summary)
    else:
        typer.echo(f"{summary['realisations']} realisations ({summary['failed']} failed) -> "
                   f"{output}; max roll {min(summary['max_roll_deg']):.2f}-"
                   f"{max(summary['max_roll_deg']):.2f} deg")


def _run_summary(ds, run_summary) -> dict:
    """The summary of a run; of its finite part when it diverged (as a sweep cell does)."""
    from .results import finite_part

    try:
        return run_summary(finite_part(ds))
    except CaseError:
        if ds.attrs.get("status") not in ("diverged", "interrupted"):
            raise
        return {"status": ds.attrs.get("status"), "message": ds.attrs.get("status_message", "")}


def _format_summary(name, s, output) -> str:
    lines = [f"case {name}: {s['status']}" + (f" ({s['message']})" if s.get("message") else "")]
    keys = [("max_roll_deg", "largest roll", "deg"),
            ("steady_roll_amplitude_deg", "steady roll amplitude", "deg"),
            ("steady_roll_range_deg", "steady roll range", "deg"),
            ("onset_time_s", "parametric-roll onset", "s"),
            ("heave_amplitude_m", "heave amplitude", "m"),
            ("pitch_amplitude_deg", "pitch amplitude", "deg"),
            ("natural_roll_period_s", "natural roll period", "s"),
            ("GM_m", "GM", "m"),
            ("simulated_s", "simulated", "s"), ("wall_time_s", "wall time", "s")]
    for k, label, unit in keys:
        if k in s and s[k] is not None:
            v = s[k]
            lines.append(f"  {label:<24} {v:10.3f} {unit}" if isinstance(v, float)
                         else f"  {label:<24} {v!s:>10} {unit}")
    if "parametric_roll" in s:
        lines.append(f"  {'parametric roll':<24} {'yes' if s['parametric_roll'] else 'no':>10}")
    if output:
        lines.append(f"  written to {output}")
    else:
        lines.append("  (result not saved: give -o FILE.nc to keep it)")
    return "\n".join(lines)


@app.command()
@guard
def hydrostatics(case: Path = CaseArg, json_out: bool = json_option("the particulars (SI)"),
                 sets: list[str] = SetOpt):
    """Calm-water hydrostatics at the loading's equilibrium (SI)."""
    from .context import condition_of

    c = _load(case, sets)
    cond = condition_of(c)
    p = dict(cond.particulars)
    p["mass"] = cond.mass
    if json_out:
        echo_json(p)
        return
    units = {"displacement": "kg", "mass": "kg", "volume": "m^3", "waterplane_area": "m^2",
             "trim_angle_deg": "deg"}
    typer.echo(f"hydrostatics of {c.name} (rho {c.environment.rho:g} kg/m^3)")
    for k, v in p.items():
        typer.echo(f"  {k:<18} {v:14.4f} {units.get(k, 'm')}")


@app.command()
@guard
def gz(case: Path = CaseArg,
       heel: str = typer.Option("0:60:5", "--heel", help="heel angles, deg: start:stop:step or a,b,c"),
       wave_length: float = typer.Option(None, "--wave-length", help="wave length, m (GZ in waves)"),
       wave_height: float = typer.Option(None, "--wave-height", help="wave height, m"),
       crest: list[str] = typer.Option(None, "--crest", help="crest position(s) along the ship: m forward of the AP, 'midship' or 'ends' (repeatable)"),
       json_out: bool = json_option("heel (deg) and GZ (m)"),
       plot: Path = typer.Option(None, "--plot", help="write a PNG plot"),
       output: Path = typer.Option(None, "-o", "--output", help="write the GZ Dataset (netCDF)"),
       sets: list[str] = SetOpt):
    """Righting-arm (GZ) curve in calm water, or in a frozen wave with --wave-length/--wave-height."""
    from .stability import gz_dataset

    c = _load(case, sets)
    writable(o=output, plot=plot)
    heels = np.array(parse_values(heel, "deg", "--heel"))
    if (wave_length is None) != (wave_height is None):
        fail("GZ in waves needs both --wave-length and --wave-height")
    crests = None
    if wave_length is not None:
        crests = []
        for cr in (crest or ["midship", "ends"]):
            if cr == "midship":
                crests.append(c.hull.lpp / 2)
            elif cr == "ends":
                crests.append(c.hull.lpp / 2 + wave_length / 2)
            else:
                try:
                    crests.append(parse_quantity(cr, "m", "--crest"))
                except CaseError:
                    fail(f"--crest {cr!r}: a position in m from the AP, 'midship' or 'ends'")
    ds = gz_dataset(c, heels, wave_length=wave_length, wave_height=wave_height, crests=crests)
    if output is not None:
        from .results import write_netcdf

        write_netcdf(ds, output)
    if plot is not None:
        from .plotting import plot_gz

        plot_gz(ds, plot)
    if json_out:
        out = {"heel": [float(h) for h in ds.heel.values]}
        if "crest" in ds.dims:
            out["crest"] = [float(x) for x in ds.crest.values]
            out["GZ"] = ds["GZ"].values.T.tolist()
            out["GZ_calm"] = ds["GZ_calm"].values.tolist()
        else:
            out["GZ"] = ds["GZ"].values.tolist()
        echo_json(out)
        return
    typer.echo(f"GZ of {c.name} (heel deg, GZ m)")
    if "crest" in ds.dims:
        head = "  heel    calm " + " ".join(f"crest@{x:7.1f}" for x in ds.crest.values)
        typer.echo(head)
        for i, h in enumerate(ds.heel.values):
            row = " ".join(f"{v:13.4f}" for v in ds["GZ"].values[i])
            typer.echo(f"{h:6.1f} {ds['GZ_calm'].values[i]:7.4f} {row}")
    else:
        for h, g in zip(ds.heel.values, ds["GZ"].values, strict=True):
            typer.echo(f"{h:6.1f} {g:9.4f}")


@app.command()
@guard
def rao(case: Path = CaseArg,
        omega: str = typer.Option("0.2:2.0:0.02", "--omega", help="wave frequencies, rad/s: start:stop:step or a,b,c"),
        heading: str = typer.Option(None, "--heading", help="headings, deg: start:stop:step or a,b,c (default: the case's)"),
        speed: list[str] = typer.Option(None, "--speed", help=f"speed(s): {SPEED_HELP} (repeatable; default: the case's)"),
        output: Path = typer.Option(None, "-o", "--output", help="netCDF file (complex split along 'complex' = re/im)"),
        roll_amplitude: float = typer.Option(10.0, "--roll-amplitude", help="roll amplitude, deg, at which nonlinear damping models (ikeda, ...) are linearised"),
        layout: Layout = typer.Option(Layout.seakeep, "--layout", help="-o layout: seakeep, or capytaine (RAO(omega, wave_direction, radiating_dof), exp(-i omega t))"),
        json_out: bool = json_option("omega, headings, speeds and the |RAO| per DOF"),
        sets: list[str] = SetOpt):
    """Linear frequency-domain RAOs (strip theory) over omega, heading and speed, with the
    equivalent linear damping of the case's damping models."""
    from .linear import case_rao
    from .results import write_netcdf

    c = _load(case, sets)
    writable(o=output)
    om = np.array(parse_values(omega, "rad/s", "--omega", positive=True))
    heads = (np.radians(parse_values(heading, "deg", "--heading")) if heading
             else np.array([c.heading]))
    speeds = [parse_speed(s) for s in speed] if speed else [c.speed]
    import warnings

    with warnings.catch_warnings():  # said below, per frequency, instead
        warnings.simplefilter("ignore", UserWarning)
        ds = case_rao(c, om, heads, speeds, amplitude={"roll": math.radians(roll_amplitude)})
    if "valid" in ds and not bool(ds["valid"].all()):
        bad = om[~ds["valid"].values.all(axis=(1, 2))]
        typer.echo(f"warning: omega {', '.join(f'{w:g}' for w in bad)} rad/s: the encounter "
                   "frequency is outside the range of the coefficients (or zero); those RAOs "
                   "are not computed (NaN in the file, null in --json)", err=True)
    if output is not None:
        from .io.capytaine_nc import rao_for_layout

        write_netcdf(rao_for_layout(ds, layout.value, c.environment), output)
    if json_out:
        amp = ds["rao_nondim"]
        echo_json({"omega": om, "heading_deg": np.degrees(heads), "speed_m_s": speeds,
                   "rao_nondim": {d: np.abs(amp.sel(dof=d).values) for d in DOFS}})
        return
    typer.echo(f"RAO of {c.name}: heave/a, roll/(ka), pitch/(ka) at the first heading and speed")
    nd = np.abs(ds["rao_nondim"].values[:, 0, 0, :])
    for w, row in zip(om, nd, strict=True):
        typer.echo(f"  omega {w:6.3f} rad/s   {row[0]:8.4f} {row[1]:8.4f} {row[2]:8.4f}")
    if output:
        typer.echo(f"  written to {output}")


@app.command()
@guard
def coefficients(case: Path = CaseArg,
                 output: Path = typer.Option(..., "-o", "--output", help="netCDF file"),
                 memory_time: float = typer.Option(60.0, "--memory-time", help="kernel length, s"),
                 json_out: bool = json_option("the kernel quality per DOF"),
                 layout: Layout = typer.Option(Layout.seakeep, "--layout", help="seakeep, or capytaine (added_mass, radiation_damping, excitation forces as a Capytaine dataset)"),
                 sets: list[str] = SetOpt):
    """Sectional and global (STF) coefficients, retardation kernels and their quality."""
    import xarray as xr

    from .context import prepare
    from .hydro.kernels import kernels_from_coefficients
    from .results import write_netcdf

    c = _load(case, sets)
    writable(o=output)
    ctx = prepare(c, coefficients=True)
    hc = ctx.coefficients()
    if layout is not Layout.seakeep:
        from .io.capytaine_nc import coefficients_for_layout

        write_netcdf(coefficients_for_layout(hc, ctx, layout.value), output)
        typer.echo(f"coefficients of {c.name} ({hc.provider}) written to {output} "
                   f"({layout.value})")
        return
    glob = hc.global_at(ctx.speed)
    t = np.arange(0.0, memory_time + ctx.dt / 2, ctx.dt)
    ker = kernels_from_coefficients(glob, t).rename({"time": "lag"})
    sec = hc.sectional.rename({v: f"section_{v}" for v in hc.sectional.data_vars})
    sec = sec.rename({"omega": "section_omega"})
    out = xr.merge([sec, glob.drop_vars([v for v in ("added_mass_inf", "damping_inf") if v in ker]),
                    ker], compat="override", combine_attrs="drop_conflicts")
    out.attrs.update({"case_name": c.name, "provider": hc.provider, "speed_m_s": ctx.speed,
                      "z_cg_above_waterline_m": hc.z_cg})
    # the truncated kernel resolves frequencies above about 5 cycles per memory time
    band = glob.omega.values >= 10 * math.pi / memory_time
    A, Ar = glob["added_mass"], ker["added_mass_rebuilt"].transpose(*glob["added_mass"].dims)
    scale = np.abs(A.values[band]).max(axis=0)
    err = np.abs(Ar.values[band] - A.values[band]).max(axis=0) / np.where(scale > 0, scale, 1.0)
    out["added_mass_rel_error_resolved"] = (("dof_i", "dof_j"), err, {
        "long_name": "max |A_rebuilt - A| / max |A| for omega >= 10 pi / memory time",
        "units": "1"})
    write_netcdf(out, output)
    if json_out:
        echo_json({"output": output, "provider": hc.provider, "memory_time_s": memory_time,
                   "resolved_omega_min": 10 * math.pi / memory_time,
                   "added_mass_rel_error_resolved": {d: err[i, i] for i, d in enumerate(DOFS)}})
        return
    typer.echo(f"coefficients of {c.name} ({hc.provider}) written to {output}")
    typer.echo(f"kernel quality, omega >= {10 * math.pi / memory_time:.2f} rad/s "
               f"(max |A_rebuilt - A| / max |A|): heave {err[0, 0]:.4f}, roll {err[1, 1]:.4f}, "
               f"pitch {err[2, 2]:.4f}")


@app.command()
@guard
def summary(result: Path = typer.Argument(..., help="result netCDF file"),
            json_out: bool = json_option("the summary")):
    """Parametric-roll summary of a result file (steady amplitude, range, onset, ...)."""
    from .post.summary import summarize
    from .results import open_result

    if not result.is_file():
        fail(f"{result}: no such result file")
    try:
        ds = open_result(result)
    except Exception as exc:  # noqa: BLE001 - netCDF/HDF errors come in many types
        fail(f"{result}: not a readable netCDF result ({exc})")
    if "realisation" in ds.dims:
        # an ensemble (`run --realisations`): one summary per realisation, with its seed
        rows = []
        for i in range(ds.sizes["realisation"]):
            one = ds.isel(realisation=i)
            row = {"realisation": int(ds["realisation"].values[i])}
            if "seed" in ds:
                row["seed"] = int(one["seed"].values)
            rows.append({**row, **summarize(one)})
        if json_out:
            echo_json(rows)
        else:
            for row in rows:
                typer.echo(f"realisation {row.pop('realisation')}:")
                _echo_summary(row)
        return
    s = summarize(ds)
    if json_out:
        echo_json(s)
    else:
        _echo_summary(s)


def _echo_summary(s: dict) -> None:
    typer.echo("\n".join(f"  {k:<34} {_plain(v)}" for k, v in s.items()))


def _plain(v) -> str:
    """A summary value as plain text: '-' for a value that could not be determined, tables
    as ``key value, ...``, numbers to 4 significant digits (never Python's None or a dict)."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.4g}" if math.isfinite(v) else "-"
    if isinstance(v, dict):
        return ", ".join(f"{k}: {_plain(x)}" for k, x in v.items()) or "-"
    if isinstance(v, (list, tuple)):
        return ", ".join(_plain(x) for x in v) or "-"
    return str(v)


@app.command()
@guard
def plot(result: Path = typer.Argument(..., help="result, RAO, GZ or decay file"),
         output: Path = typer.Option(..., "-o", "--output", help="PNG file"),
         kind: PlotKind = typer.Option(PlotKind.time, "--kind", help="what the file holds"),
         x: str = typer.Option(None, "--x", help="map: dimension on the x axis"),
         y: str = typer.Option(None, "--y", help="map: dimension on the y axis"),
         var: str = typer.Option(None, "--var", help="map/polar: variable to show")):
    """Plot a result file (time series, RAO, GZ, decay analysis, sweep polar or map)."""
    from . import plotting
    from .results import open_result

    if not result.is_file():
        fail(f"{result}: no such file")
    writable(o=output)
    kind = kind.value
    if kind == "decay":
        from .damping.plots import plot_decay_file

        plot_decay_file(result, output)
        typer.echo(f"written {output}")
        return
    ds = open_result(result)
    if kind == "time":
        if "motion" not in ds:
            fail(f"{result}: not a time-domain result (no 'motion'); use --kind rao/gz/polar/map")
        from .post.summary import summarize

        if "realisation" in ds.dims:
            # an ensemble: the time series of its first realisation (each is a plain run)
            typer.echo(f"{result}: {ds.sizes['realisation']} realisations; drawing realisation "
                       f"{int(ds['realisation'].values[0])}", err=True)
            ds = ds.isel(realisation=0)
        start = summarize(ds).get("steady_state_start_s")
        plotting.plot_timeseries(ds, output, steady_start=start)
    elif kind == "rao":
        plotting.plot_rao(ds, output)
    elif kind == "gz":
        plotting.plot_gz(ds, output)
    else:  # polar, map
        from . import sweep_plots

        if "motion" in ds or "status" not in ds:
            fail(f"{result}: --kind {kind} draws a sweep result (seakeep sweep -o ...), and this "
                 f"file is {'a time-domain run result: use --kind time' if 'motion' in ds else 'not one'}")
        if kind == "polar":
            sweep_plots.plot_polar(ds, output, var=var or "max_roll_deg")
        else:
            if not (x and y):
                fail("--kind map needs --x and --y (two dimensions of the sweep)")
            sweep_plots.plot_map(ds, output, x=x, y=y, var=var or "max_roll_deg")
    typer.echo(f"written {output}")


@app.command()
@guard
def decay(record: Path = typer.Argument(..., help="roll-decay record: CSV (time, roll_deg / roll_rad / roll) or a result netCDF"),
          case: Path = typer.Option(None, "--case", help="case file: gives B1, B2, B3 in SI"),
          start: float = typer.Option(None, "--start", help="analyse from this time, s (default: the detected release)"),
          end: float = typer.Option(None, "--end", help="analyse up to this time, s"),
          units: RollUnit = typer.Option(None, "--units", help="unit of a bare roll column (default: detected)"),
          scale: float = typer.Option(None, "--scale", help="model scale ratio of a model-test record: its times are Froude-scaled by sqrt(scale) to full scale"),
          max_angle: float = typer.Option(None, "--max-angle", help="largest amplitude used, deg"),
          n_terms: int = typer.Option(3, "--terms", min=1, max=3, help="damping terms fitted"),
          method: DecayMethod = typer.Option(DecayMethod.energy, "--method", help="energy (thesis) or ode (direct fit)"),
          write_table: Path = typer.Option(None, "--write-table", help="write the [forces.ikeda] table (b1, b2, b3) to this TOML file (needs --case)"),
          plot: Path = typer.Option(None, "--plot", help="PNG: record with peaks, decrement with fit"),
          json_out: bool = json_option("the identified damping"),
          sets: list[str] = SetOpt):
    """Identify roll damping from a decay record (thesis Appendix 5; raw tank records: the
    release is found automatically, docs/theory.md §6.8)."""
    from .damping.identification import analyse_decay_file, decay_coefficients_si

    if write_table is not None and case is None:
        fail("--write-table needs --case (the case's roll inertia turns the decay into B1, B2, B3)")
    if scale is not None and not scale > 0:
        fail("--scale must be positive")

    def analyse(terms):
        return analyse_decay_file(record, n_terms=terms, method=method.value, start=start,
                                  end=end, units=None if units is None else units.value,
                                  time_scale=math.sqrt(scale) if scale else 1.0,
                                  max_angle=math.radians(max_angle) if max_angle else None)

    an = analyse(n_terms)
    out = {"omega0": an.omega0, "delta": an.delta, "alpha": an.alpha, "beta": an.beta}
    amps = np.radians([2.0, 5.0, 10.0, 15.0])
    out["equivalent_damping_ratio"] = {f"{a:.0f}deg": float(z)
                                       for a, z in zip(np.degrees(amps), an.zeta_eq(amps), strict=True)}
    out["fit"] = an.summary()
    out["record"] = {"roll_unit": an.record.unit, "roll_unit_how": an.record.unit_how,
                     "window": an.window.how, "start_s": an.window.start,
                     "end_s": an.window.end, "release_time_s": an.window.release_time}
    doubts = list(an.warnings)
    far = an.extrapolation_warning(amps)
    if far:
        doubts.append(far)
    out["warnings"] = doubts
    if case is not None:
        from .context import prepare

        c = _load(case, sets)
        ctx = prepare(c)
        inertia = None
        if "memory" in c.run.forces:  # the decay then includes the added inertia A44(inf)
            from .hydro.strip import added_mass_inf

            sec = ctx.coefficients().sectional
            inertia = ctx.inertia[0] + float(added_mass_inf(
                sec["x"].values, sec["a33_inf"].values, sec["a44_inf"].values)[1, 1])
        si = decay_coefficients_si(an, inertia=inertia, c44=ctx.restoring[1, 1])
        out.update({k: si[k] for k in ("B1", "B2", "B3", "B1_stderr", "B2_stderr", "B3_stderr",
                                       "inertia")})
        if write_table is not None:
            from .damping.decay_table import ikeda_table_text, write_ikeda_table

            # the ikeda model takes B1, B2, B3 >= 0: a fit with a negative term gives way to
            # the fit with one term fewer (said so), never to a silently clipped value
            tab_an, tab_si, terms = an, si, n_terms
            while terms > 1 and min(tab_si["B1"], tab_si["B2"], tab_si["B3"]) < 0:
                terms -= 1
                tab_an = analyse(terms)
                tab_si = decay_coefficients_si(tab_an, inertia=inertia, c44=ctx.restoring[1, 1])
            if terms != n_terms:
                doubts.append(f"the {n_terms}-term fit has a negative coefficient; the table "
                              f"holds the {terms}-term fit")
            write_ikeda_table(write_table, ikeda_table_text(tab_an, tab_si, record=str(record),
                                                            case=str(case)))
            out["table"] = str(write_table)
    if plot is not None:
        from .damping.plots import plot_decay

        plot_decay(an, plot)
    if json_out:
        echo_json(out)
        return
    typer.echo(f"roll decay {record}: omega0 {an.omega0:.4f} rad/s (T0 {2 * math.pi / an.omega0:.2f} s)")
    typer.echo(f"  {an.record.describe()}; {an.window.describe()}")
    lo, hi = an.amplitude_range
    typer.echo(f"  {an.eta_m.size} half cycles, amplitudes {math.degrees(lo):.3g}-{math.degrees(hi):.3g} deg")
    typer.echo(f"  delta {an.delta:.5g} 1/s, alpha {an.alpha:.5g}, beta {an.beta:.5g} s")
    for (k, v), a in zip(out["equivalent_damping_ratio"].items(), amps, strict=True):
        mark = "  (extrapolated)" if a > 1.5 * hi else ""
        typer.echo(f"  equivalent damping ratio at {k:>5}: {v:.4f}{mark}")
    if "B1" in out:
        typer.echo(f"  B1 {out['B1']:.4g} N m s, B2 {out['B2']:.4g} N m s^2, B3 {out['B3']:.4g} N m s^3")
    if "table" in out:
        typer.echo(f"  [forces.ikeda] table written to {write_table} (paste it, or include = \"{write_table}\")")
    for w in doubts:
        typer.echo(f"warning: {w}", err=True)


@app.command(name="plugins")
@guard
def plugins_cmd(json_out: bool = json_option("the plugins and the failures to load")):
    """List every registered plugin: kind, name, providing package, description."""
    rows = []
    for kind in plugins.KINDS:
        for info in plugins.registry(kind).values():
            rows.append((kind, info.name, info.package, info.description))
    if json_out:
        echo_json({"plugins": [dict(zip(("kind", "name", "package", "description"), r,
                                        strict=True)) for r in rows],
                   "failures": [{"what": w, "package": p, "error": str(e)}
                                for w, p, e in plugins.failures()]})
        return
    w = [max([len(r[i]) for r in rows] + [4]) for i in range(3)]
    typer.echo(f"{'kind':<{w[0]}}  {'name':<{w[1]}}  {'package':<{w[2]}}  description")
    for r in rows:
        typer.echo(f"{r[0]:<{w[0]}}  {r[1]:<{w[1]}}  {r[2]:<{w[2]}}  {r[3]}")
    for what, package, err in plugins.failures():
        typer.echo(f"failed to load: {what} from {package}: {err}", err=True)


class CacheAction(str, Enum):
    info = "info"
    clear = "clear"


@app.command(name="cache")
@guard
def cache_cmd(action: CacheAction = typer.Argument(CacheAction.info, help="info: where the "
                                                   "cache is and what it holds; clear: remove "
                                                   "its entries"),
              json_out: bool = json_option("the cache folder and its entries")):
    """The set-up disk cache (hull fits, sectional coefficients, calm-water conditions, kernel
    tables): per user in $XDG_CACHE_HOME/seakeep or ~/.cache/seakeep; SEAKEEP_CACHE=<folder>
    moves it, SEAKEEP_CACHE=off turns it off, SEAKEEP_CACHE_SIZE bounds it (default 1GiB)."""
    from .cache import cache_entries, cache_limit, cache_root, clear_cache

    root = cache_root()
    if action is CacheAction.clear:
        n, freed = clear_cache(root) if root is not None else (0, 0)
        info = {"folder": str(root) if root else None, "removed": n, "freed_bytes": freed}
        text = (f"{root}: removed {n} entries ({freed / 2**20:.1f} MiB)" if root
                else "the disk cache is off (SEAKEEP_CACHE=off): nothing to clear")
    else:
        entries = cache_entries(root) if root is not None else []
        kinds: dict[str, list] = {}
        for path, size, _ in entries:
            kinds.setdefault(path.parent.name, []).append(size)
        info = {"folder": str(root) if root else None, "enabled": root is not None,
                "limit_bytes": cache_limit(), "entries": len(entries),
                "bytes": sum(e[1] for e in entries),
                "kinds": {k: {"entries": len(v), "bytes": sum(v)} for k, v in kinds.items()}}
        if root is None:
            text = "the disk cache is off (SEAKEEP_CACHE=off); set-up results stay in memory"
        else:
            # binary units, as SEAKEEP_CACHE_SIZE's default (1 GiB) is given
            lines = [f"{root}: {len(entries)} entries, {info['bytes'] / 2**20:.1f} MiB of "
                     f"{info['limit_bytes'] / 2**20:.0f} MiB"]
            lines += [f"  {k:<20} {len(v):>5} entries {sum(v) / 2**20:>9.1f} MiB"
                      for k, v in sorted(kinds.items())]
            text = "\n".join(lines)
    if json_out:
        echo_json(info)
    else:
        typer.echo(text)


@app.command()
def version():
    """Print the seakeep version."""
    typer.echo(__version__)


class Level(str, Enum):
    one = "1"
    two = "2"
    all = "all"


class Executor(str, Enum):
    serial = "serial"
    processes = "processes"
    dask = "dask"


@app.command()
@guard
def sgisc(case: Path = CaseArg,
          level: Level = typer.Option(Level.all, "--level", help="the levels to evaluate"),
          json_out: bool = json_option("the report"),
          output: Path = typer.Option(None, "-o", "--output", help="netCDF report"),
          plot: Path = typer.Option(None, "--plot", help="folder for the PNG figures"),
          kg_limit: bool = flag("--kg-limit", help="limit KG curves per draught"),
          draughts: str = typer.Option(None, "--draughts", help="draughts, m: start:stop:step or a,b,c"),
          direct: str = typer.Option(None, "--direct", help="direct assessment: speed=10kn,heading=180,hs=5,tz=10"),
          realisations: int = typer.Option(4, "--realisations", help="realisations per condition"),
          duration: float = typer.Option(600.0, "--duration", help="length of each realisation, s"),
          components: int = typer.Option(100, "--components", help="wave components"),
          polar: str = typer.Option(None, "--polar", help="operational polar: hs=5,tz=10[,screen=15]"),
          speeds: str = typer.Option(None, "--speeds", help="polar speeds (kn): start:stop:step or a,b,c"),
          headings: str = typer.Option(None, "--headings", help="polar headings, deg"),
          executor: Executor = typer.Option(Executor.serial, "--executor", help="where runs go"),
          workers: int = typer.Option(None, "--workers", help="worker processes"),
          scheduler: str = typer.Option(None, "--scheduler", help="Dask scheduler address"),
          sets: list[str] = SetOpt):
    """IMO second-generation criteria for parametric rolling (MSC.1/Circ.1627): Level 1,
    Level 2 (C1, C2), limit KG, direct assessment, operational polar."""
    from .assess.report import sgisc as run_sgisc

    typer.echo(run_sgisc(
        _load(case, sets), level.value, json_out=json_out, output=output, plot=plot,
        kg_limit=kg_limit, draughts=parse_values(draughts, "m", "--draughts") if draughts else None,
        direct=direct, realisations=realisations, duration=duration, components=components,
        polar=polar, speeds=parse_values(speeds, "kn", "--speeds") if speeds else None,
        headings=parse_values(headings, "deg", "--headings") if headings else None,
        executor=executor.value, workers=workers, scheduler=scheduler))


# many runs on one engine: sweeps (issue 8) and batches of case files
from .sweep.command import batch_command, sweep_command  # noqa: E402

app.command(name="sweep")(sweep_command)
app.command(name="batch")(batch_command)


def main():  # console-script entry point
    sigterm_as_interrupt()
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
