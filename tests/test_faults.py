"""Fault tests (issue 16): kill -INT, -TERM and -KILL a run, a batch and a sweep at a random
point (a fixed seed per test, so a failure reproduces), then check that what was finished is
kept, that nothing half-written is left under a final name (and, after INT or TERM, no
temporary file either), and that the same command run again completes.

Each test starts two or three ``python -m seakeep.cli`` processes: marked slow."""

import json
import os
import random
import signal
import subprocess
import sys
import time

import pytest
import xarray as xr
from conftest import CASES

BOX = CASES / "box-ship.toml"
SIGNALS = {"INT": signal.SIGINT, "TERM": signal.SIGTERM, "KILL": signal.SIGKILL}
pytestmark = pytest.mark.slow


def _start(args, cwd):
    return subprocess.Popen([sys.executable, "-m", "seakeep.cli", *map(str, args)], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, env={**os.environ, "SEAKEEP_DEBUG": ""},
                            # a background job may inherit SIGINT ignored: restore Ctrl-C
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _kill_at_random(args, cwd, sig, seed, lo=1.5, hi=6.0):
    """Start ``seakeep args``, send ``sig`` after a random delay; (returncode, stderr, delay)."""
    delay = random.Random(seed).uniform(lo, hi)
    proc = _start(args, cwd)
    try:
        proc.wait(timeout=delay)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, sig)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, err, delay


def _no_temporaries(folder):
    left = [p.name for p in folder.rglob(".*") if p.name.endswith((".tmp", ".check"))]
    assert not left, left


def _complete_netcdf(path):
    with xr.open_dataset(path) as ds:
        assert ds.attrs["status"] in ("completed", "interrupted", "capsized", "diverged")
        assert ds.time.size > 0
        return ds.attrs["status"], float(ds.time[-1])


def _rerun(args, cwd):
    res = subprocess.run([sys.executable, "-m", "seakeep.cli", *map(str, args)], cwd=cwd,
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    return res


@pytest.mark.parametrize("sig", list(SIGNALS))
def test_kill_a_run(tmp_path, sig):
    out = tmp_path / "r.nc"
    args = ["run", BOX, "-q", "--duration", "800", "-o", out]
    rc, err, delay = _kill_at_random(args, tmp_path, SIGNALS[sig], f"run-{sig}")
    note = f"{sig} after {delay:.2f} s: rc {rc}, {err[-300:]}"
    print(note)  # pytest -s shows where each signal landed
    partial = tmp_path / "r.interrupted.nc"
    if rc == 0:  # finished before the signal
        assert _complete_netcdf(out)[0] == "completed", note
    else:
        assert not out.exists(), note  # the full result is never half-written
    if sig != "KILL":
        assert rc in (0, 130, -SIGNALS[sig]), note
        _no_temporaries(tmp_path)
        if rc == 130 and "partial result is saved" in err:
            status, t_end = _complete_netcdf(partial)
            assert status == "interrupted" and 0 <= t_end < 800, note
            assert f"saved in {partial}" in err, note
    else:
        assert rc in (0, -signal.SIGKILL), note
        if partial.exists():
            _complete_netcdf(partial)
    _rerun(["run", BOX, "-q", "--duration", "10", "-o", out], tmp_path)
    assert _complete_netcdf(out) == ("completed", 10.0)


@pytest.mark.parametrize("sig", list(SIGNALS))
def test_kill_a_batch(tmp_path, sig):
    cases = tmp_path / "cases"
    cases.mkdir()
    text = BOX.read_text().replace("duration = 60.0", "duration = 200.0")
    for stem in "abc":
        (cases / f"{stem}.toml").write_text(text)
    out = tmp_path / "out"
    args = ["batch", cases, "-o", out, "--workers", "0", "-q"]
    rc, err, delay = _kill_at_random(args, tmp_path, SIGNALS[sig], f"batch-{sig}", hi=8.0)
    note = f"{sig} after {delay:.2f} s: rc {rc}, {err[-300:]}"
    print(note)  # pytest -s shows where each signal landed
    finished = sorted(p.name for p in out.glob("*.nc")) if out.is_dir() else []
    for name in finished:  # what was finished is whole
        assert _complete_netcdf(out / name)[0] == "completed", (name, note)
    if (out / "summary.csv").exists():
        assert (out / "summary.csv").read_text().count("\n") == 4, note
    if sig != "KILL":
        assert rc in (0, 130, -SIGNALS[sig]), note
        if out.is_dir():
            _no_temporaries(out)
    _rerun(args, tmp_path)
    assert sorted(p.name for p in out.glob("*.nc")) == ["a.nc", "b.nc", "c.nc"]
    assert (out / "summary.csv").read_text().count("\n") == 4


@pytest.mark.parametrize("sig", list(SIGNALS))
def test_kill_a_sweep(tmp_path, sig):
    out = tmp_path / "s.nc"
    args = ["sweep", BOX, "--vary", "initial.roll=2:12:2", "-o", out, "--workers", "0", "-q",
            "--set", "run.duration=150", "--json"]
    rc, err, delay = _kill_at_random(args, tmp_path, SIGNALS[sig], f"sweep-{sig}", hi=8.0)
    note = f"{sig} after {delay:.2f} s: rc {rc}, {err[-300:]}"
    print(note)  # pytest -s shows where each signal landed
    cells = tmp_path / "s.nc.cells"
    done = sorted(cells.glob("*.json")) if cells.is_dir() else []
    for p in done:  # every cell record on disk is whole JSON
        assert json.loads(p.read_text())["status"] == "completed", (p, note)
    if out.exists():
        with xr.open_dataset(out) as ds:
            assert ds.sizes["initial_roll"] == 6 if "initial_roll" in ds.dims else True
    if sig != "KILL":
        assert rc in (0, 130, -SIGNALS[sig]), note
        _no_temporaries(tmp_path)
        if rc == 130:
            assert "finished cells are in" in err, note
    t0 = time.perf_counter()
    res = _rerun(args, tmp_path)
    summary = json.loads(res.stdout)
    assert summary["cells"] == 6 and summary["pending"] == 0 and summary["failed"] == 0
    # the finished cells are reused, not run again
    assert summary["reused"] >= len(done), (summary, len(done), note)
    assert time.perf_counter() - t0 < 120


def _group_gone(pgid, timeout=15.0):
    """True once no process of the group ``pgid`` is left (the workers included)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.2)
    return False


@pytest.mark.parametrize("sig", ["INT", "TERM", "KILL-MAIN"])
def test_kill_a_parallel_batch(tmp_path, sig):
    """The same on local worker processes (--workers 2). INT or TERM to the process group
    (Ctrl-C, a job manager): the cells running are interrupted, nothing half-written or
    temporary is left, no worker outlives the command. SIGKILL to the main process alone: the
    workers notice their parent is gone and end within seconds."""
    cases = tmp_path / "cases"
    cases.mkdir()
    text = BOX.read_text().replace("duration = 60.0", "duration = 4000.0")  # ~4 s a case
    for stem in "abcd":
        (cases / f"{stem}.toml").write_text(text)
    out = tmp_path / "out"
    args = ["batch", cases, "-o", out, "--workers", "2", "-q"]
    delay = random.Random(f"parallel-batch-{sig}").uniform(3.0, 6.0)
    proc = _start(args, tmp_path)
    try:
        proc.wait(timeout=delay)
    except subprocess.TimeoutExpired:
        if sig == "KILL-MAIN":
            os.kill(proc.pid, signal.SIGKILL)
        else:
            os.killpg(proc.pid, SIGNALS[sig])
    _, err = proc.communicate(timeout=120)
    rc = proc.returncode
    note = f"{sig} after {delay:.2f} s: rc {rc}, {err[-300:]}"
    print(note)  # pytest -s shows where each signal landed
    assert _group_gone(proc.pid), "worker processes outlived the command: " + note
    for p in sorted(out.glob("*.nc")) if out.is_dir() else []:  # what was finished is whole
        assert _complete_netcdf(p)[0] == "completed", (p.name, note)
    if sig == "KILL-MAIN":
        assert rc in (0, -signal.SIGKILL), note
    else:
        assert rc in (0, 130, -SIGNALS[sig]), note
        assert "Traceback" not in err, note
        if out.is_dir():
            _no_temporaries(out)
    _rerun(args, tmp_path)
    assert sorted(p.name for p in out.glob("*.nc")) == ["a.nc", "b.nc", "c.nc", "d.nc"]
