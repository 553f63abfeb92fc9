"""Command line: run shortcuts, default case, README set-up commands."""

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import CASES, ROOT
from typer.testing import CliRunner

from seakeep import __version__
from seakeep.cli import app
from seakeep.results import open_result


def test_run_wave_shortcuts_and_outputs(tmp_path):
    """--wave-height/--wave-period/--heading/--speed override the case; the result holds the
    wave elevation at the CG and the encounter frequency omega + k U (head seas)."""
    out = tmp_path / "r.nc"
    res = CliRunner().invoke(app, ["run", str(CASES / "box-ship.toml"), "-o", str(out),
                                   "--forces", "fk,linear-damping", "--duration", "12",
                                   "--wave-height", "0.2", "--wave-period", "6.0",
                                   "--heading", "180", "--speed", "5", "--quiet"])
    assert res.exit_code == 0, res.output
    ds = open_result(out)
    w = 2 * np.pi / 6.0
    k = w * w / 9.81
    assert float(ds["encounter_omega"][0]) == pytest.approx(w + k * 5 * 1852 / 3600, rel=1e-9)
    assert ds["wave_elevation"].attrs["units"] == "m"
    assert np.abs(ds["wave_elevation"]).max() == pytest.approx(0.1, rel=0.02)
    assert ds.attrs["force_models"] == "fk,linear-damping"


def test_run_rejects_incomplete_wave(tmp_path):
    res = CliRunner().invoke(app, ["run", str(CASES / "box-ship.toml"), "--wave-height", "1"])
    assert res.exit_code == 2


@pytest.mark.slow
def test_default_case_runs():
    res = CliRunner().invoke(app, ["run", "--duration", "5", "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.output)["status"] == "completed"


def test_readme_commands_match_ci():
    """The README keeps exactly two set-up commands, and .ci/run runs the test one."""
    readme = (ROOT / "README.md").read_text()
    setup = readme.split("## Set up", 1)[1].split("\n## ", 1)[0]
    cmds = re.findall(r"```sh\n(.*?)\n```", setup, re.S)
    assert len(cmds) == 2
    assert cmds[0].strip().endswith("seakeep run")
    assert cmds[1].strip() in (ROOT / ".ci" / "run").read_text()


def _console_script() -> str:
    exe = Path(sys.executable).with_name("seakeep")
    found = str(exe) if exe.exists() else shutil.which("seakeep")
    if found is None:
        pytest.fail("the seakeep console script is not installed next to this Python")
    return found


@pytest.mark.slow
def test_installed_console_script_runs():
    """The installed ``seakeep`` script (what the README's first command runs) works: its
    version, its plugin list and a short run with strict JSON."""
    exe = _console_script()
    res = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and res.stdout.strip() == f"seakeep {__version__}"
    res = subprocess.run([exe, "plugins"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and "hydrostatic" in res.stdout
    res = subprocess.run([exe, "run", str(CASES / "box-ship.toml"), "--forces", "hydrostatic",
                          "--duration", "2", "-q", "--json"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["status"] == "completed"
    res = subprocess.run([exe, "run", str(CASES / "box-ship.toml"), "--set", "loading.vcg=-1"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 2 and res.stderr.startswith("error: ")


@pytest.mark.slow
def test_design_card_command_on_the_default_case(tmp_path):
    """`seakeep run --forces fk,memory,ikeda` (the usage the project was asked for) runs on
    the default case: its [forces.ikeda] includes the loading-A table of SAFEDOR T01."""
    res = CliRunner().invoke(app, ["run", "--forces", "fk,memory,ikeda", "--duration", "5",
                                   "-o", str(tmp_path / "d.nc"), "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.output)["status"] == "completed"


def test_help_shows_no_python_type_names():
    """Flags are plain flags and choices are listed: no command's help shows ``<bool>`` or
    ``<str>`` (typer's default rendering of a flag without a metavar, --help included)."""
    import typer

    group = typer.main.get_command(app)
    names = [""] + sorted(group.commands)
    for name in names:
        res = CliRunner().invoke(app, ([name] if name else []) + ["--help"],
                                 env={"COLUMNS": "200"})
        assert res.exit_code == 0, (name, res.output)
        assert "<bool>" not in res.output and "<str>" not in res.output, (name, res.output)
        if name == "batch":  # rich markup must not eat the extra's brackets
            assert "seakeep[dask]" in res.output, res.output


def test_a_closed_pipe_is_not_an_internal_error():
    """`seakeep plugins | head -1`: the reader may close the pipe before seakeep has written;
    that ends the command quietly with exit 0, not as exit 70 'internal error'."""
    p = subprocess.Popen([sys.executable, "-m", "seakeep", "plugins"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    p.stdout.close()  # before the child writes a byte: its first write gets EPIPE
    err = p.stderr.read().decode()
    assert p.wait(timeout=60) == 0, err
    assert "internal error" not in err and "Traceback" not in err, err


def test_one_wave_option_changes_only_that_of_the_case_wave():
    """`--wave-height 4` on the default case (regular, 3.6 m, 10.63 s) keeps its period; a
    case without a regular wave needs both options, said in one line naming the case."""
    from seakeep.cli import _regular_wave

    assert _regular_wave(None, 4.0, None, None) == {"kind": "regular", "height": 4.0,
                                                    "period": 10.63}
    assert _regular_wave(None, None, None, 150.0) == {"kind": "regular", "height": 3.6,
                                                      "length": 150.0}
    res = CliRunner().invoke(app, ["run", str(CASES / "safedor" / "T08.toml"),
                                   "--wave-height", "3", "--duration", "5"])
    assert res.exit_code == 2
    assert "T08.toml: the case has no regular wave to change" in res.output


def test_run_without_output_says_the_result_is_not_kept():
    res = CliRunner().invoke(app, ["run", str(CASES / "box-ship.toml"), "--duration", "2",
                                   "-q"])
    assert res.exit_code == 0, res.output
    assert "result not saved: give -o FILE.nc" in res.output
