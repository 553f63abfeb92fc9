"""Issue 16: nothing silently wrong. Divergence is not a capsize (docs/theory.md §7.4), no
finished work thrown away, no input quietly ignored, unphysical waves refused (§2.1), results
and messages that say what they mean."""

import math
import os
import stat

import numpy as np
import pytest
import xarray as xr
from conftest import CASES
from typer.testing import CliRunner

from seakeep.case import load_case, parse_override
from seakeep.cli import app
from seakeep.cli_common import EXIT_CAPSIZED, EXIT_FAILED, EXIT_INPUT
from seakeep.guards import check_step, stability_limit
from seakeep.integrators import ABM4, RK4
from seakeep.schema import CaseError

BOX = CASES / "box-ship.toml"
CONTAINER = CASES / "container-a1.toml"
# a box of GM 0.07 m thrown over by a 40 deg/s roll velocity: a physical capsize at t ~ 1 s
CAPSIZE = ["--set", "loading.vcg=3.6", "--set", "initial.roll=20",
           "--set", "initial.roll_velocity=40", "--duration", "10", "-q"]


def _cli(args):
    res = CliRunner().invoke(app, [str(a) for a in args])
    assert "Traceback" not in res.output
    return res


def _one_error_line(res):
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    errors = [ln for ln in lines if ln.startswith("error: ")]
    assert len(errors) == 1, res.stderr
    return errors[0]


# ------------------------------------------------------------------ 1. divergence vs capsize


def test_rk4_stability_limit_is_2_sqrt2():
    """RK4 on x'' = -w^2 x: |R(i wh)| = 1 at wh = 2 sqrt 2 (analytic); the measured limit
    (5 % growth per period) lies just past it."""
    assert stability_limit(RK4) == pytest.approx(2 * math.sqrt(2), rel=5e-3)
    # ABM4 PECE grows weakly for every wh > 0: 5 % per period at wh ~ 0.69
    assert 0.5 < stability_limit(ABM4) < 0.9


def test_step_check_periods_of_the_box():
    """The box ship (B 8 m, T 2 m, GM 1.667 m, rxx 3.2 m): natural roll period
    2 pi rxx / sqrt(g GM) = 4.97 s (no added inertia with these models)."""
    from seakeep.context import prepare
    from seakeep.system import assemble, build_models

    case = load_case(BOX, [("run.dt", 1.0)])
    ctx = assemble(prepare(case), build_models(case, list(case.run.forces)))
    rep = check_step(ctx, ABM4, {}, np.ones(3, bool))
    assert rep.natural_periods["roll"] == pytest.approx(2 * math.pi * 3.2 / math.sqrt(9.81 * 1.6667),
                                                        rel=1e-3)
    assert rep.rule == pytest.approx(0.1 * math.sqrt(40 / 9.81))
    assert any("stability limit" in w for w in rep.warnings) and rep.suspect
    # the default step (0.2 s, the rule 0.202 s) is within every limit
    ctx = assemble(prepare(load_case(BOX)), build_models(case, list(case.run.forces)))
    assert check_step(ctx, ABM4, {}, np.ones(3, bool)).warnings == ()


@pytest.mark.parametrize("case,dt", [(BOX, 1.0), (CONTAINER, 2.0)])
def test_too_large_step_is_diverged_not_capsized(case, dt, tmp_path):
    out = tmp_path / "r.nc"
    res = _cli(["run", case, "--dt", dt, "-q", "--duration", "40", "-o", out])
    assert res.exit_code == EXIT_FAILED, res.output
    line = _one_error_line(res)
    for part in (f"h = {dt:g} s", "0.1 sqrt(Lpp/g)", "shortest natural periods",
                 "shortest encounter period", "stable for omega h <", "not a capsize"):
        assert part in line, (part, line)
    assert "capsized" not in res.stdout
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"] == "diverged"


def test_physical_capsize_is_capsized_exit_3(tmp_path):
    out = tmp_path / "cap.nc"
    res = _cli(["run", BOX, *CAPSIZE, "-o", out])
    assert res.exit_code == EXIT_CAPSIZED, res.output
    assert "capsized" in res.stdout and "heave and pitch bounded" in res.stdout
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"] == "capsized"


def test_capsize_with_a_suspect_step_is_confirmed_by_halving():
    """dt 0.3 s breaks the rule and the ABM4 limit for the 2.5 s pitch period; halving the step
    gives the capsize again, so it stays a capsize."""
    res = _cli(["run", BOX, *CAPSIZE, "--dt", "0.3"])
    assert res.exit_code == EXIT_CAPSIZED, res.output
    assert "warning: time step 0.3 s exceeds the thesis rule" in res.stderr


# ------------------------------------------------------------------ 2. work kept


def test_unwritable_output_fails_before_the_run(monkeypatch):
    import seakeep.simulation as sim

    monkeypatch.setattr(sim, "simulate", lambda *a, **k: pytest.fail("simulated anyway"))
    for target, what in (("/proc/x.nc", "cannot write there"), ("/tmp", "is a folder")):
        res = _cli(["run", BOX, "-o", target, "-q"])
        assert res.exit_code == EXIT_INPUT and what in _one_error_line(res), res.output


def test_interrupted_run_saves_partial_result(tmp_path, monkeypatch):
    """A Ctrl-C during stepping (KeyboardInterrupt from the progress callback, where a signal
    would land) saves <stem>.interrupted.nc atomically beside -o and exits 130."""
    import seakeep.simulation as sim

    real = sim.simulate

    def interrupting(case, **k):
        def progress(t):
            if t > 5.0:
                raise KeyboardInterrupt
        return real(case, progress=progress)

    monkeypatch.setattr(sim, "simulate", interrupting)
    res = _cli(["run", BOX, "-o", tmp_path / "r.nc", "-q"])
    assert res.exit_code == 130, res.output
    part = tmp_path / "r.interrupted.nc"
    assert f"partial result is saved in {part}" in res.stderr
    assert not (tmp_path / "r.nc").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.interrupted.nc"]  # no temp file
    with xr.open_dataset(part) as ds:
        assert ds.attrs["status"] == "interrupted"
        assert 5.0 <= float(ds.time[-1]) < 6.0


# ------------------------------------------------------------------ 3. batch never overwrites


def test_batch_copies_of_one_case_do_not_overwrite(tmp_path):
    d = tmp_path / "cases"
    d.mkdir()
    text = BOX.read_text().replace("duration = 60.0", "duration = 5.0")
    (d / "a.toml").write_text(text)
    (d / "b.toml").write_text(text.replace("roll = 10.0", "roll = 5.0"))  # same name
    res = _cli(["batch", d, "-o", tmp_path / "out", "--workers", "0", "-q"])
    assert res.exit_code == 0, res.output
    a, b = (xr.open_dataset(tmp_path / "out" / f"{s}.nc") for s in "ab")
    assert a.attrs["case_name"] == b.attrs["case_name"] == "box-ship"
    assert float(abs(a.motion.sel(dof="roll")).max()) == pytest.approx(math.radians(10), rel=1e-6)
    assert float(abs(b.motion.sel(dof="roll")).max()) == pytest.approx(math.radians(5), rel=1e-6)
    a.close()
    b.close()


# ------------------------------------------------------------------ 4. inputs not ignored


def test_waves_without_wave_model_is_an_error():
    res = _cli(["run", BOX, "--wave-height", "3.6", "--wave-period", "10.63", "--heading", "180",
                "--speed", "10", "-q"])
    assert res.exit_code == EXIT_INPUT
    line = _one_error_line(res)
    assert "box-ship.toml" in line and "run.forces" in line and "fk" in line


def test_empty_forces_is_an_error():
    for arg in (" , ", ""):
        res = _cli(["run", BOX, "--forces", arg, "-q"])
        assert res.exit_code == EXIT_INPUT and "no force model" in _one_error_line(res)
    with pytest.raises(CaseError, match="run.forces: no force model"):
        load_case(BOX, [("run.forces", [])])


def test_set_waves_kind_calm_drops_the_other_wave_keys():
    case = load_case(CONTAINER, [parse_override("waves.kind=calm")])
    assert case.waves_kind == "calm" and case.waves_options == {}
    # and back: regular with its own keys
    case = load_case(BOX, [("waves.kind", "regular"), ("waves.height", 1.0),
                           ("waves.period", 8.0)])
    assert case.waves_options["height"] == 1.0


def test_description_marked_after_overrides():
    plain = load_case(CONTAINER)
    assert "since overridden" not in plain.description
    c = load_case(CONTAINER, [("condition.froude", 0.08)])
    assert c.description.startswith(plain.description)
    assert "since overridden: condition.froude=0.08" in c.description, c.description
    assert "since overridden" in c.to_toml()  # the echo in the result says so too


# ------------------------------------------------------------------ 5. hull input


def _offsets_case(tmp_path, csv_text, name="h.csv", mode="w"):
    path = tmp_path / name
    if mode == "wb":
        path.write_bytes(csv_text)
    else:
        path.write_text(csv_text)
    case = tmp_path / "c.toml"
    case.write_text(BOX.read_text().replace(
        'kind = "box"\nlength = 40.0     # m\nbreadth = 8.0     # m\ndepth = 4.0',
        f'kind = "offsets"\nfile = "{name}"\n#'))
    return case


def test_station_points_out_of_order_rejected(tmp_path):
    good = "x,z,y\n" + "".join(f"{x},0,0\n{x},0.5,3.5\n{x},2,4\n{x},4,4\n" for x in (0, 20, 40))
    assert load_case(_offsets_case(tmp_path, good)).hull.lpp == 40
    bad = good.replace("20,0.5,3.5\n20,2,4\n", "20,2,4\n20,0.5,3.5\n")
    with pytest.raises(CaseError, match=r"h\.csv: hull.file: station 1 \(x = 20 m\): points out of "
                                        r"order: point 3 has z = 0.5 m"):
        load_case(_offsets_case(tmp_path, bad))


def test_binary_offsets_file_named(tmp_path):
    with pytest.raises(CaseError, match=r"h\.csv.*not a text"):
        load_case(_offsets_case(tmp_path, b"\x89PNG\r\n\x1a\n\xff\xfe\x00", mode="wb"))


# ------------------------------------------------------------------ 6. unphysical waves


def test_steepness_warning_and_breaking_refusal():
    base = [("run.forces", ["fk", "linear-damping"]), ("waves.kind", "regular"),
            ("waves.period", 5.0)]
    lam = 9.81 * 25 / (2 * math.pi)  # deep water, 39.0 m
    from seakeep.context import prepare

    with pytest.warns(UserWarning, match=r"steepness H/lambda = 0\.12"):
        prepare(load_case(BOX, base + [("waves.height", 0.12 * lam)]))
    with pytest.raises(CaseError, match=r"box-ship\.toml: waves\.height: steepness H/lambda = "
                                        r"0\.400 is above the breaking limit 1/7"):
        prepare(load_case(BOX, base + [("waves.height", 0.4 * lam)]))
    with pytest.warns(UserWarning):
        prepare(load_case(BOX, base + [("waves.height", 0.4 * lam),
                                       ("waves.allow_breaking", True)]))
    res = _cli(["run", BOX, "--forces", "fk", "--wave-height", 0.4 * lam, "--wave-period", 5])
    assert res.exit_code == EXIT_INPUT and "breaking limit" in _one_error_line(res)


# ------------------------------------------------------------------ 7. results


def test_file_modes_follow_umask(tmp_path):
    old = os.umask(0o022)
    try:
        res = _cli(["run", BOX, "--duration", "5", "-q", "-o", tmp_path / "r.nc"])
        assert res.exit_code == 0
        assert _cli(["plot", tmp_path / "r.nc", "-o", tmp_path / "r.png"]).exit_code == 0
    finally:
        os.umask(old)
    for f in ("r.nc", "r.png"):
        assert stat.S_IMODE((tmp_path / f).stat().st_mode) == 0o644, f


def test_calm_decay_summary_has_no_parametric_roll_keys(tmp_path):
    out = tmp_path / "r.nc"
    res = _cli(["run", BOX, "--duration", "30", "-q", "-o", out])
    assert res.exit_code == 0
    assert "parametric-roll onset" not in res.stdout
    assert "steady roll amplitude" not in res.stdout
    text = _cli(["summary", out]).stdout
    assert "None" not in text and "{" not in text
    assert "onset_time_s" in text and " -" in text  # undetermined: '-'
    import re

    assert re.search(r"exceedances +5: \d+, 10: \d+, 15: \d+", text), text


def test_zero_channel_not_autoscaled():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from seakeep.plotting import _no_noise_scale

    fig, ax = plt.subplots()
    y = 1e-14 * np.sin(np.arange(50.0))
    ax.plot(y)
    _no_noise_scale(ax, y)
    assert ax.get_ylim() == (-1.0, 1.0)
    plt.close(fig)


def test_rao_out_of_range_frequencies_named():
    res = _cli(["rao", BOX, "--omega", "0.5,30", "--json"])
    assert res.exit_code == 0
    assert "warning: omega 30 rad/s: the encounter frequency is outside" in res.stderr
    assert "UserWarning" not in res.stderr and "NaN" not in res.stdout


# ------------------------------------------------------------------ 8. messages


@pytest.mark.slow
def test_clear_messages(tmp_path):
    cases = []
    res = _cli(["run", BOX, "--dt", "40"])
    cases.append((res, "run.dt: time step 40 s leaves fewer than 2 steps"))
    binary = tmp_path / "b.toml"
    binary.write_bytes(b"\x00\xff\xfe binary")
    cases.append((_cli(["run", binary]), "b.toml: not a text (UTF-8) file"))
    cases.append((_cli(["run", tmp_path]), "is a folder"))
    cases.append((_cli(["run", CONTAINER, "--set", "loading.gm=-0.5", "-q"]),
                  "GM = -0.500 m is not positive"))
    cases.append((_cli(["run", BOX, "-o", tmp_path, "-q"]), "is a folder; give a file name"))
    for res, text in cases:
        assert res.exit_code == EXIT_INPUT, res.output
        assert text in _one_error_line(res), (text, res.stderr)


def test_plot_polar_of_a_run_result(tmp_path):
    out = tmp_path / "r.nc"
    assert _cli(["run", BOX, "--duration", "5", "-q", "-o", out]).exit_code == 0
    res = _cli(["plot", out, "-o", tmp_path / "p.png", "--kind", "polar"])
    assert res.exit_code == EXIT_INPUT
    assert "a time-domain run result: use --kind time" in _one_error_line(res)


# ------------------------------------------------------------------ 9. seed recorded


def test_irregular_seed_recorded(tmp_path):
    sea = ["--set", "waves.kind=spectrum", "--set", "waves.hs=2", "--set", "waves.tp=9",
           "--set", "waves.n_components=20", "--forces", "fk,linear-damping",
           "--duration", "5", "-q", "--json"]
    import json

    for extra, seed, source in (([], 1, "default"), (["--set", "waves.seed=7"], 7, "case")):
        out = tmp_path / f"s{seed}.nc"
        res = _cli(["run", BOX, *sea, *extra, "-o", out])
        assert res.exit_code == 0, res.output
        assert json.loads(res.stdout)["wave_seed"] == seed
        with xr.open_dataset(out) as ds:
            assert ds.attrs["wave_seed"] == seed
            assert ds.attrs["wave_seed_source"].startswith(source)


def test_wave_forcing_is_not_a_stability_limit():
    """docs/theory.md §7.4: stability is decided by the natural periods only. The stock T08
    (head seas, 12 kn: shortest encounter period 1.43 s, omega h = 1.09 with dt 0.25 s, above
    abm4's 0.69) runs stably, so its step check must not predict a blow-up; with dt 0.5 s the
    waves are sampled below 4 steps a period, which is an accuracy warning."""
    from seakeep.context import prepare
    from seakeep.system import assemble, build_models

    t08 = CASES / "safedor" / "T08.toml"
    case = load_case(t08)
    ctx = assemble(prepare(case), build_models(case, list(case.run.forces)))
    rep = check_step(ctx, ABM4, {}, np.ones(3, bool))
    assert rep.shortest_encounter_period == pytest.approx(1.43, abs=0.01)
    assert not any("stability limit" in w for w in rep.warnings), rep.warnings
    case = load_case(t08, [("run.dt", 0.5)])
    ctx = assemble(prepare(case), build_models(case, list(case.run.forces)))
    warned = check_step(ctx, ABM4, {}, np.ones(3, bool)).warnings
    assert any("encounter period of the waves" in w for w in warned), warned
    assert not any("stability limit" in w for w in warned), warned
