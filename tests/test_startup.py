"""Start-up and local parallel runs without Dask (issue 12).

A plain ``seakeep run`` imports neither ``distributed`` nor the solvers a cached set-up does
not need (scipy.optimize, scipy.integrate), and works, writing the same netCDF, when dask is
not installed at all; local batches, sweeps and ensembles run on worker processes without
Dask; ``--scheduler`` without Dask is one line naming the extra to install.

"Not installed" is emulated in the subprocesses by a ``sitecustomize`` that sets
``sys.modules["dask"] = sys.modules["distributed"] = None``: ``import dask`` then raises
ImportError and ``importlib.util.find_spec("dask")`` (xarray's check) returns None, as for
a missing package, in the process and in every worker process it spawns.
"""

import csv
import os
import subprocess
import sys

import pytest
import xarray as xr
from conftest import CASES
from typer.testing import CliRunner

from seakeep.cli import app

BOX = CASES / "box-ship.toml"
PLAIN = ["run", str(BOX), "--forces", "hydrostatic", "--duration", "1", "-q"]
BLOCK_DASK = ("import sys\n"
              "sys.modules['dask'] = None\n"
              "sys.modules['distributed'] = None\n")


def _python(code, env=None, timeout=300):
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=timeout, env=env)
    assert res.returncode == 0, res.stderr
    return res.stdout.strip().splitlines()


def _without_dask(tmp_path):
    """The environment of a process (and its spawned workers) in which dask is missing."""
    site = tmp_path / "no-dask"
    site.mkdir(exist_ok=True)
    (site / "sitecustomize.py").write_text(BLOCK_DASK)
    path = os.pathsep.join([str(site), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return {**os.environ, "PYTHONPATH": path}


def _cli(args, env=None, timeout=300):
    res = subprocess.run([sys.executable, "-m", "seakeep.cli", *map(str, args)],
                         capture_output=True, text=True, timeout=timeout, env=env)
    return res


def test_plain_run_imports_neither_distributed_nor_unneeded_solvers(tmp_path):
    """Loading the CLI imports no dask; a plain run, also writing netCDF, never imports
    ``distributed``; with the set-up cached (the second run) neither scipy.optimize nor
    scipy.integrate. (xarray itself imports dask when it is installed, to recognise dask
    arrays: that is xarray's, and the test below shows seakeep runs without it.)"""
    out = tmp_path / "r.nc"
    code = ("import sys\n"
            "from seakeep.cli import app\n"
            "print(sorted(m for m in ('dask', 'distributed') if m in sys.modules))\n"
            f"app({[*PLAIN, '-o', str(out)]!r}, standalone_mode=False)\n"
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'distributed'}))\n"
            "print(sorted(m for m in ('scipy.optimize', 'scipy.integrate') if m in sys.modules))\n")
    _python(code)  # the first run of the session may fill the set-up cache
    lines = _python(code)
    assert lines[0] == "[]" and lines[-2] == "[]" and lines[-1] == "[]", lines
    assert out.is_file()


@pytest.mark.slow  # subprocesses / a process pool: a few seconds
def test_plain_run_without_dask_writes_the_same_result(tmp_path):
    """With dask missing, the run succeeds and its file holds the same motions as one written
    with dask installed (xarray then takes its other paths)."""
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    res = _cli([*PLAIN, "-o", a], env=_without_dask(tmp_path))
    assert res.returncode == 0, res.stderr
    res = _cli([*PLAIN, "-o", b])
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(a) as da, xr.open_dataset(b) as db:
        assert set(da.variables) == set(db.variables)
        xr.testing.assert_identical(da["motion"], db["motion"])
        assert da.attrs["status"] == db.attrs["status"] == "completed"


def _two_cases(tmp_path):
    d = tmp_path / "cases"
    d.mkdir()
    text = BOX.read_text().replace("duration = 60.0", "duration = 20.0")
    for stem in ("a", "b"):
        (d / f"{stem}.toml").write_text(text.replace("roll = 10.0", f"roll = {5 + len(stem)}.0")
                                        if stem == "b" else text)
    return d


def _rows(folder):
    with open(folder / "summary.csv", newline="") as f:
        return {r["case"]: {k: v for k, v in r.items() if k != "wall_time_s"}
                for r in csv.DictReader(f)}


@pytest.mark.slow  # subprocesses / a process pool: a few seconds
def test_local_parallel_batch_runs_without_dask(tmp_path):
    """``seakeep batch --workers 2`` on worker processes with dask missing: the same table as
    the cases run one after the other in this process (--workers 0)."""
    d = _two_cases(tmp_path)
    res = _cli(["batch", d, "-o", tmp_path / "par", "--workers", "2", "-q"],
               env=_without_dask(tmp_path))
    assert res.returncode == 0, res.stderr
    assert "local worker processes" in (tmp_path / "par" / "summary.md").read_text()
    res = _cli(["batch", d, "-o", tmp_path / "ser", "--workers", "0", "-q"])
    assert res.returncode == 0, res.stderr
    assert _rows(tmp_path / "par") == _rows(tmp_path / "ser")
    assert sorted(p.name for p in (tmp_path / "par").glob("*.nc")) == ["a.nc", "b.nc"]


@pytest.mark.parametrize("args", [
    ["sweep", str(BOX), "--vary", "speed=0,1", "-o", "{tmp}/s.nc", "-q"],
    ["batch", str(CASES / "safedor"), "-o", "{tmp}/b", "-q"],
    ["run", str(CASES / "safedor" / "T08.toml"), "--realisations", "2", "-o", "{tmp}/e.nc"],
])
def test_scheduler_without_dask_names_the_extra(tmp_path, monkeypatch, args):
    monkeypatch.setitem(sys.modules, "distributed", None)
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    res = CliRunner().invoke(app, [*args, "--scheduler", "tcp://127.0.0.1:9"])
    assert res.exit_code == 2, res.output
    err = res.stderr.strip()
    assert "\n" not in err and err.startswith("error: --scheduler tcp://127.0.0.1:9 needs Dask")
    assert "pip install 'seakeep[dask]'" in err


def test_netcdf_written_without_to_netcdf_is_the_same_file(tmp_path, monkeypatch):
    """write_netcdf goes through xarray's netCDF4 store (no dask scheduler check): the file is
    byte for byte the one ``Dataset.to_netcdf(engine="netcdf4")`` writes, and the direct path
    is the one taken (to_netcdf is not called)."""
    from seakeep.results import netcdf_ready, open_result, write_netcdf

    res = _cli([*PLAIN, "-o", tmp_path / "r.nc"])
    assert res.returncode == 0, res.stderr
    ds = open_result(tmp_path / "r.nc")
    ds.encoding["unlimited_dims"] = {"time"}  # kept as to_netcdf keeps it
    netcdf_ready(ds).to_netcdf(tmp_path / "ref.nc", engine="netcdf4")

    def refuse(*a, **k):
        raise AssertionError("to_netcdf called")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", refuse)
    write_netcdf(ds, tmp_path / "new.nc")
    assert (tmp_path / "new.nc").read_bytes() == (tmp_path / "ref.nc").read_bytes()
    with xr.open_dataset(tmp_path / "new.nc") as back:
        assert back.encoding["unlimited_dims"] == {"time"}
        xr.testing.assert_identical(back.load(), open_result(tmp_path / "ref.nc"))


def test_batch_hands_out_the_costliest_cases_first(tmp_path):
    """Longest-processing-time order: the 100-component seas (T08, T19: 1800 s, ~8x a regular
    wave per step) before the regular-wave cases (T04: 1500 s), the decay test T01 (400 s)
    last; an unreadable file costs nothing."""
    from seakeep.batch import estimated_cost

    cost = {n: estimated_cost(CASES / "safedor" / f"{n}.toml") for n in ("T01", "T04", "T08")}
    assert cost["T08"] > 5 * cost["T04"] > 5 * cost["T01"] > 0
    (tmp_path / "bad.toml").write_text("not toml [")
    assert estimated_cost(tmp_path / "bad.toml") == 0.0


def test_console_script_starts_blas_single_threaded():
    """The command starts the BLAS libraries with SEAKEEP_BLAS_THREADS threads (default 1)
    unless the user set the libraries' own variables."""
    from seakeep.console import blas_environment

    env = {}
    blas_environment(env)
    assert env == {"OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    env = {"SEAKEEP_BLAS_THREADS": "2", "MKL_NUM_THREADS": "4"}
    blas_environment(env)
    assert env["OPENBLAS_NUM_THREADS"] == "2" and env["MKL_NUM_THREADS"] == "4"
    res = subprocess.run([sys.executable, "-m", "seakeep", "--version"], capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0 and res.stdout.startswith("seakeep ")
