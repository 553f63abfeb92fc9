"""The simulation core (issue 2, items 7-8): roll decay, divergence and capsize handling,
result layout and atomic netCDF writing."""

import math

import numpy as np
import pytest

from seakeep.case import apply_overrides, case_from_dict, load_case
from seakeep.post.peaks import find_peaks_troughs
from seakeep.results import open_result, to_dataset, write_netcdf
from seakeep.simulation import simulate


def test_box_roll_decay_period_and_decrement(box_case):
    """Small-angle decay of the box ship with 10 % critical roll damping (thesis 6.1).
    Reference: linear oscillator, T_d = 2 pi / (omega_0 sqrt(1 - zeta^2)) with
    omega_0 = sqrt(C44 / Ixx) (A44 = 0 here) and C44 = m g GM; the logarithmic decrement per
    cycle is 2 pi zeta / sqrt(1 - zeta^2). Tolerances: 1 % (period), 2 % (damping ratio)."""
    case = case_from_dict(apply_overrides(box_case.data, [("initial.roll", 2.0),
                                                           ("run.duration", 40.0),
                                                           ("run.dt", 0.05)]),
                          path=box_case.path)
    out = simulate(case)
    assert out.status == "completed"
    roll = out.motion[:, 1]
    tp, vp, _, _ = find_peaks_troughs(out.time, roll)
    m, gm, rxx, zeta = 656_000.0, 1.0 + 64 / 24 - 2.0, 3.2, 0.10
    w0 = math.sqrt(m * 9.81 * gm / (m * rxx**2))
    td = 2 * math.pi / (w0 * math.sqrt(1 - zeta**2))
    period = np.mean(np.diff(tp[:4]))
    assert period == pytest.approx(td, rel=0.01)
    delta = np.mean(np.log(vp[:3] / vp[1:4]))
    zeta_est = delta / math.sqrt(4 * math.pi**2 + delta**2)
    assert zeta_est == pytest.approx(zeta, rel=0.02)


def test_result_layout_and_atomic_write(box_case, tmp_path):
    """Layout, atomic write, and the case echo: the ``case_toml`` a result file carries loads
    again as a case and reproduces the run. References: the box ship's displacement
    rho L B T = 1025 x 40 x 8 x 2 = 656 000 kg (Archimedes, cases/box-ship.toml), and the
    original run (the re-run must match it to 1e-12)."""
    case = case_from_dict(apply_overrides(box_case.data, [("run.duration", 4.0)]),
                          path=box_case.path)
    ds = to_dataset(simulate(case), command="test")
    assert ds["motion"].dims == ("time", "dof")
    assert list(ds.dof.values) == ["heave", "roll", "pitch"]
    assert ds["force"].dims == ("time", "dof", "model")
    assert ds.time.attrs["units"] == "s"
    assert "case_toml" in ds.attrs and ds.attrs["seakeep_version"]
    path = write_netcdf(ds, tmp_path / "out.nc")
    assert not list(tmp_path.glob(".*.tmp"))
    back = open_result(path)
    np.testing.assert_allclose(back["motion"].values, ds["motion"].values)
    echo = tmp_path / "echo.toml"
    echo.write_text(back.attrs["case_toml"])
    again = load_case(echo)
    assert again.hull.lpp == 40.0
    assert again.loading.mass == pytest.approx(1025.0 * 40.0 * 8.0 * 2.0, rel=1e-12)
    assert again.run.duration == 4.0
    rerun = to_dataset(simulate(again))
    np.testing.assert_allclose(rerun["motion"].values, ds["motion"].values, rtol=0, atol=1e-12)


def test_interrupted_write_leaves_no_file(box_case, tmp_path, monkeypatch):
    """A failure during writing leaves neither a truncated file nor the temporary one."""
    case = case_from_dict(apply_overrides(box_case.data, [("run.duration", 1.0)]),
                          path=box_case.path)
    ds = to_dataset(simulate(case))
    import xarray as xr

    def boom(self, path, *a, **k):
        open(path, "wb").write(b"CDF\x01 partial")
        raise KeyboardInterrupt

    def boom_in_store(self, store, *a, **k):  # the direct path: the file is open already
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    monkeypatch.setattr(xr.Dataset, "dump_to_store", boom_in_store)
    with pytest.raises(KeyboardInterrupt):
        write_netcdf(ds, tmp_path / "out.nc")
    assert list(tmp_path.iterdir()) == []


def test_capsize_stops_and_keeps_results(box_case):
    """A box with its CG far too high (GM < 0) heels over: the run stops at the capsize
    angle, says so, and keeps the time history up to there."""
    case = case_from_dict(apply_overrides(box_case.data, [
        ("loading.vcg", 3.9), ("initial.roll", 1.0), ("run.duration", 200.0),
        ("run.capsize_angle", 40.0), ("run.forces", ["hydrostatic"])]), path=box_case.path)
    out = simulate(case)
    assert out.status == "capsized"
    assert "capsize angle" in out.message
    assert abs(math.degrees(out.motion[-1, 1])) >= 40.0
    assert out.time[-1] < 200.0 and len(out.time) > 10


def test_captive_holds_position(box_case):
    case = case_from_dict(apply_overrides(box_case.data, [("run.captive", True),
                                                           ("run.duration", 2.0)]),
                          path=box_case.path)
    out = simulate(case)
    assert np.all(out.motion == 0.0)


def test_lean_path_only_for_models_that_opt_in():
    """The run loop calls force_values only where it is at least as derived as force: a
    subclass overriding force (a third-party variant of a built-in) keeps its own force."""
    from seakeep.forces.linear_damping import LinearDamping
    from seakeep.forces.memory import Memory
    from seakeep.simulation import _lean

    class Variant(Memory):
        def force(self, t, state):
            return np.zeros(3)

    assert _lean(Memory({}), "force_values", "force") is not None
    assert _lean(Variant({}), "force_values", "force") is None
    assert _lean(Variant({}), "accept_values", "accept") is not None
    assert _lean(LinearDamping({}), "force_values", "force") is not None


def test_abm4_pec_one_evaluation_per_step_and_same_decay(box_case, monkeypatch):
    """``[integrator] mode = "pec"`` (docs/theory.md §7.2): the run loop makes one force
    evaluation per step (the accept step records the predictor's forces instead of evaluating
    again), against two for PECE, and the box decay agrees with PECE within 1e-4 deg (the
    PECE run matches the linear-oscillator period and decrement of the test above)."""
    from seakeep import simulation

    counts = {}
    real_state = simulation.State

    def counted(*a, **k):
        counts["n"] = counts.get("n", 0) + 1
        return real_state(*a, **k)

    monkeypatch.setattr(simulation, "State", counted)
    rolls = {}
    for mode in ("pece", "pec"):
        counts["n"] = 0
        case = case_from_dict(apply_overrides(box_case.data, [
            ("initial.roll", 2.0), ("run.duration", 20.0), ("run.dt", 0.05),
            ("integrator.mode", mode)]), path=box_case.path)
        out = simulate(case)
        assert out.status == "completed"
        rolls[mode] = np.degrees(out.motion[:, 1])
        n_steps = len(out.time) - 1
        per_step = 1 if mode == "pec" else 2
        # start: 1 initial + 3 RKF steps of 4 + 1; then per_step per multistep step
        assert counts["n"] == 1 + 3 * 5 + per_step * (n_steps - 3), mode
    assert np.max(np.abs(rolls["pec"] - rolls["pece"])) < 1e-4
