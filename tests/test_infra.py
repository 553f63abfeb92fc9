"""Infrastructure shared by every command (issue 15): strict --json, exit codes, atomic
writes, units, batch file naming, --version, the installed console script."""

import json
import math
import os
import shutil
import stat
from pathlib import Path

import numpy as np
import pytest
from conftest import CASES
from typer.testing import CliRunner

from seakeep import __version__
from seakeep.cli import app
from seakeep.constants import KNOT
from seakeep.io import atomic_path, dumps, save_figure, write_text
from seakeep.schema import CaseError
from seakeep.units import parse_numbers, parse_speed, parse_values

BOX = CASES / "box-ship.toml"
# 20 s of the box ship with hydrostatics and linear damping: it decays from its initial heel
QUICK = ["--forces", "hydrostatic,linear-damping", "--duration", "20", "-q"]


def _strict(text: str):
    """json.loads that refuses NaN, Infinity and -Infinity (RFC 8259 has none of them)."""
    def no_constant(name):
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=no_constant)


def _ok(args):
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, (args, res.output)
    return res


@pytest.fixture(scope="module")
def result_file(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "box.nc"
    _ok(["run", str(BOX), "-o", str(out), *QUICK])
    return out


def test_every_command_json_is_strict(result_file, tmp_path):
    """Every command that reports numbers takes --json, and its stdout parses with a strict
    parser; the list of commands is checked against the app, so a new command needs a case
    here."""
    d = tmp_path / "cases"
    d.mkdir()
    shutil.copy(BOX, d / "a.toml")
    calls = {
        "run": ["run", str(BOX), *QUICK],
        "hydrostatics": ["hydrostatics", str(BOX)],
        "gz": ["gz", str(BOX), "--heel", "0:30:10"],
        "rao": ["rao", str(BOX), "--omega", "0.4:1.2:0.4", "--speed", "5.1m/s"],
        "coefficients": ["coefficients", str(BOX), "-o", str(tmp_path / "c.nc")],
        "summary": ["summary", str(result_file)],
        "decay": ["decay", str(result_file), "--case", str(BOX)],
        "batch": ["batch", str(d), "-o", str(tmp_path / "b"), "--workers", "0", "-q"],
        "sweep": ["sweep", str(BOX), "--vary", "speed=0,2kn", "-o", str(tmp_path / "s.nc"),
                  "--workers", "0", "-q", "--set", "run.duration=10",
                  "--set", 'run.forces=["hydrostatic","linear-damping"]'],
        "plugins": ["plugins"],
        "cache": ["cache", "info"],
        "sgisc": ["sgisc", str(BOX), "--level", "1", "--set", "assessment.bilge_keel_area=0",
                  "--set", "assessment.full_load_draught=2"],
    }
    without_numbers = {"plot", "version"}  # write a file / print a version string
    names = {c.name or c.callback.__name__ for c in app.registered_commands}
    assert names == set(calls) | without_numbers, names
    for name, args in calls.items():
        out = _strict(_ok(args + ["--json"]).stdout)
        assert isinstance(out, (dict, list)) and out, name
    # the run summary has values that cannot be determined (None -> null, never NaN)
    s = _strict(_ok(calls["run"] + ["--json"]).stdout)
    assert s["status"] == "completed" and s["encounter_frequency_rad_s"] is None  # calm water


@pytest.mark.parametrize("args,code,status", [
    (["--dt", "1", "--duration", "30"], 1, "diverged"),
    (["--set", "loading.vcg=3.6", "--set", "initial.roll=20", "--set",
      "initial.roll_velocity=40", "--duration", "10"], 3, "capsized"),
])
def test_run_json_strict_when_the_run_fails(args, code, status):
    """Issue 16: a diverged and a capsized run still print strict JSON (their exit codes are
    1 and 3)."""
    res = CliRunner().invoke(app, ["run", str(BOX), "-q", "--json", *args])
    assert res.exit_code == code, res.output
    assert _strict(res.stdout)["status"] == status


def test_rao_json_strict_outside_the_coefficient_range():
    """RAOs not computed (encounter frequency outside the coefficients) are null, not NaN."""
    res = CliRunner().invoke(app, ["rao", str(BOX), "--omega", "0.5,30", "--json"])
    assert res.exit_code == 0, res.output
    rao = _strict(res.stdout)["rao_nondim"]["heave"]
    assert rao[1] == [[None]] and rao[0][0][0] == pytest.approx(0.96, abs=0.05)


def test_strict_json_writer_nan_to_null():
    text = dumps({"a": float("nan"), "b": [np.float32(1.5), np.inf], "c": np.arange(2),
                  "d": np.bool_(True), "e": Path("x")})
    assert _strict(text) == {"a": None, "b": [1.5, None], "c": [0, 1], "d": True, "e": "x"}


def test_json_help_text_on_every_json_option():
    for cmd in app.registered_commands:
        res = CliRunner().invoke(app, [cmd.name or cmd.callback.__name__, "--help"])
        if "--json" in res.output:
            assert "strict JSON" in " ".join(res.output.replace("│", " ").split()), cmd.name


def test_exit_code_input_errors_are_2(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(BOX.read_text().replace("vcg = 2.0", "vcg = -2.0"))
    res = CliRunner().invoke(app, ["run", str(bad)])
    assert res.exit_code == 2 and res.stderr.strip().startswith("error: ")
    assert "loading.vcg" in res.stderr and "Traceback" not in res.output
    # bad options: a choice, a range, a speed, a unit
    for args in (["plot", str(bad), "-o", "x.png", "--kind", "bogus"],
                 ["decay", str(bad), "--terms", "4"],
                 ["run", str(BOX), "--integrator", "euler"],
                 ["run", str(BOX), "--speed", "fast"],
                 ["rao", str(BOX), "--omega", "0.2:2.0:0.1furlong"],
                 ["gz", str(BOX), "--heel", "40:0:5"]):
        res = CliRunner().invoke(app, args)
        assert res.exit_code == 2, (args, res.output)


def test_exit_code_divergence_is_1(monkeypatch):
    """A run that diverges exits 1 (a run failure), after printing the summary of its finite
    part."""
    import seakeep.simulation as sim

    real = sim.simulate

    def diverging(*a, **k):
        out = real(*a, **k)
        out.motion[-5:] = np.nan
        out.status, out.message = "diverged", "the solution diverged (test)"
        return out

    monkeypatch.setattr(sim, "simulate", diverging)
    res = CliRunner().invoke(app, ["run", str(BOX), *QUICK, "--json"])
    assert res.exit_code == 1, res.output
    assert _strict(res.stdout)["status"] == "diverged"
    assert "error: the solution diverged (test)" in res.stderr


@pytest.mark.parametrize("exc, code, text", [
    (KeyError("max_roll"), 70, "internal error: KeyError"),
    (ValueError("bad shape"), 70, "internal error: ValueError"),
    (CaseError("bad heel", key="heel"), 2, "error: heel: bad heel"),
    (KeyboardInterrupt(), 130, "interrupted"),
])
def test_exit_codes_by_exception_type(monkeypatch, exc, code, text):
    """Only CaseError is an input error; a KeyError or ValueError from inside seakeep is a
    bug and is reported as internal (70); Ctrl-C exits 130."""
    import seakeep.stability as stab

    def boom(*a, **k):
        raise exc

    monkeypatch.delenv("SEAKEEP_DEBUG", raising=False)
    monkeypatch.setattr(stab, "gz_dataset", boom)
    res = CliRunner().invoke(app, ["gz", str(BOX)])
    assert res.exit_code == code, res.output
    assert text in res.stderr


def test_exit_codes_in_help_and_readme():
    from conftest import ROOT

    res = CliRunner().invoke(app, ["--help"])
    for code in ("0 success", "1 run failed", "2 input error", "3 the ship capsized",
                 "70 internal error", "130 interrupted"):
        assert code in " ".join(res.output.replace("│", " ").split()), code
    use = (ROOT / "README.md").read_text().split("## Use", 1)[1].split("\n## ", 1)[0]
    for code in ("| 0 |", "| 1 |", "| 2 |", "| 3 |", "| 70 |", "| 130 |"):
        assert code in use, code


def test_version():
    res = _ok(["--version"])
    assert res.stdout.strip() == f"seakeep {__version__}"


@pytest.mark.parametrize("umask", [0o022, 0o077])
def test_atomic_write_mode_follows_umask(tmp_path, umask):
    """Outputs get the mode open() would give (0666 & ~umask), not mkstemp's 0600."""
    old = os.umask(umask)
    try:
        write_text(tmp_path / "t.csv", "a,b\n")
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig = plt.figure()
        save_figure(fig, tmp_path / "f.png")
        plt.close(fig)
    finally:
        os.umask(old)
    for name in ("t.csv", "f.png"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o666 & ~umask, name


def test_atomic_write_failure_leaves_target_and_no_temp(tmp_path, result_file):
    target = tmp_path / "r.nc"
    target.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half a file")
            raise RuntimeError("disk full")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.nc"]
    # the netCDF writer: a failure inside to_netcdf (an attribute netCDF cannot store)
    from seakeep.results import open_result, write_netcdf

    ds = open_result(result_file)
    ds["motion"].attrs["bad"] = {1, 2}
    with pytest.raises(Exception):  # noqa: B017 - whatever netCDF4 raises
        write_netcdf(ds, target)
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.nc"]


def test_batch_same_case_name_outputs_by_file_stem(tmp_path):
    """Two copies of one case (the same ``name``) give two result files named by their file
    and two rows; nothing is overwritten."""
    d = tmp_path / "cases"
    d.mkdir()
    text = BOX.read_text().replace("duration = 60.0", "duration = 10.0")
    (d / "first.toml").write_text(text)
    (d / "second.toml").write_text(text)
    out = tmp_path / "res"
    res = CliRunner().invoke(app, ["batch", str(d), "-o", str(out), "--workers", "0", "-q",
                                   "--json"])
    assert res.exit_code == 0, res.output
    rows = _strict(res.stdout)
    assert [r["case"] for r in rows] == ["first", "second"]
    assert sorted(p.name for p in out.glob("*.nc")) == ["first.nc", "second.nc"]
    table = (out / "summary.csv").read_text().splitlines()
    assert table[0].split(",")[:4] == ["case", "status", "heading_deg", "froude"]
    assert [line.split(",")[0] for line in table[1:]] == ["first", "second"]


def test_units_speed_and_ranges():
    assert parse_speed("10") == parse_speed("10kn") == parse_speed("10 kn") == 10 * KNOT
    assert parse_speed("5.1m/s") == 5.1
    assert parse_speed("10", unit="kn") == 10.0  # no m/s round trip for case-file knots
    assert parse_speed("5.1m/s", unit="kn") == pytest.approx(5.1 / KNOT, rel=1e-15)
    with pytest.raises(CaseError, match="--speed 'fast'"):
        parse_speed("fast")
    assert parse_numbers("0:1:0.1")[3] == 0.3 and len(parse_numbers("0:1:0.1")) == 11
    assert parse_numbers("1:4") == [1, 2, 3, 4]
    assert parse_values("0:3.14159265358979:1.5707963267948966rad", "deg", "--heading") == \
        pytest.approx([0.0, 90.0, 180.0], rel=1e-12)
    with pytest.raises(CaseError, match="positive"):
        parse_values("0:1:0.5", "rad/s", "--omega", positive=True)


def test_run_speed_units_give_the_same_run(tmp_path):
    """run --speed 10, 10kn and 5.144...m/s are one speed (the result stores it in m/s)."""
    from seakeep.results import open_result

    def speed(arg):
        out = tmp_path / f"{len(list(tmp_path.iterdir()))}.nc"
        _ok(["run", str(BOX), *QUICK, "--duration", "1", "--speed", arg, "-o", str(out)])
        return open_result(out).attrs["speed_m_s"]

    assert speed("10") == speed("10kn") == 10 * KNOT
    assert speed(f"{10 * KNOT!r}m/s") == pytest.approx(10 * KNOT, rel=1e-12)


def test_constants_single_source():
    from seakeep import frames
    from seakeep.constants import DOFS
    from seakeep.hydro import strip
    from seakeep.results import DOFS as RESULT_DOFS

    assert frames.KNOT is KNOT and strip.DOFS is DOFS and RESULT_DOFS is DOFS
    assert math.isclose(KNOT, 1852 / 3600, rel_tol=0, abs_tol=0)
