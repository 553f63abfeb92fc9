"""Level 2 vulnerability criteria for parametric rolling (MSC.1/Circ.1627 2.5.3).

Not vulnerable when ``C1 <= R_PR1`` (first check, 2.5.3.2) or ``C2 <= R_PR2`` (second check,
2.5.3.3), 2.5.3.1.

* C1: 16 regular waves from the scatter table; in each, GM averaged over crest positions and
  its half range, the ship balanced in sinkage and trim; ``C_i = 0`` when
  ``GM > 0 and dGM/GM < R_PR`` or when the resonance speed ``V_PR`` exceeds the service speed.
* C2: seven speed/heading cases (head seas at K V_S, K = 1, 0.866, 0.5, zero speed, following
  seas at the same speeds), each over every sea state of the scatter table: the sea is reduced
  to Grim's effective wave of length L; the 1-DOF roll equation
  (:mod:`seakeep.assess.roll_equation`) gives the steady amplitude, ``C_j = 1`` above 25 deg.

docs/theory.md, "Level 2".
"""

from __future__ import annotations

import math
import time

import attrs
import numpy as np

from ..constants import G
from ..waves.spectra import pierson_moskowitz
from .criteria import paragraph
from .level1 import r_pr
from .roll_equation import (
    amplitude_grid,
    averaging_amplitude,
    averaging_curves,
    averaging_curves_polynomial,
    averaging_residual,
    first_harmonic,
    fit_odd_polynomial,
    harmonic_gz,
    integrate_roll,
    roll_coefficients,
    roll_coefficients_at,
)
from .scatter import load_scatter, sixteen_wave_cases
from .ship import Ship, require, service_speed
from .wave_stability import gm_over_crests, gz_table

__all__ = ["grim_factor", "effective_wave_height", "c1_check", "c2_check", "level2",
           "C2_CASES", "natural_roll_period"]

#: the seven cases of 2.5.3.3: (label, heading in the case convention (deg), speed factor K)
C2_CASES = (("head K1", 180.0, 0), ("head K2", 180.0, 1), ("head K3", 180.0, 2),
            ("zero speed", 180.0, None), ("following K1", 0.0, 0), ("following K2", 0.0, 1),
            ("following K3", 0.0, 2))

# T_p / T_z of the two-parameter (Bretschneider, ITTC) spectrum: (5 pi / 4)^(1/4)
_TP_OVER_TZ = (1.25 * math.pi) ** 0.25


def grim_factor(omega, L: float, g: float = G, cos_mu: float = 1.0):
    """Grim's effective-wave transfer function ``rho = 2 x sin x / (pi^2 - x^2)``,
    ``x = k L |cos mu| / 2``: amplitude of the length-L cosine (crest amidships) that fits a
    wave of frequency ``omega`` over the ship length best in least squares (rho = 1 at
    lambda = L)."""
    x = np.asarray(omega, float) ** 2 / g * L * abs(cos_mu) / 2
    den = math.pi**2 - x**2
    near = np.abs(den) < 1e-9
    safe = np.where(near, 1.0, den)
    return np.where(near, 1.0, 2 * x * np.sin(x) / safe)


def effective_wave_height(hs, tz, L: float, factor: float, g: float = G, cos_mu: float = 1.0,
                          n: int = 4000):
    """``H_eff = factor x 4 sqrt(int rho^2 S d omega)`` for two-parameter spectra of ``hs``
    (m) and zero-crossing period ``tz`` (s), arrays (2.5.3.3, Grim's effective wave)."""
    hs = np.atleast_1d(np.asarray(hs, float))
    tz = np.atleast_1d(np.asarray(tz, float))
    w = np.linspace(0.05, 4.0, n)
    rho2 = grim_factor(w, L, g, cos_mu) ** 2
    out = np.empty(hs.shape)
    for i, (h, t) in enumerate(zip(hs, tz, strict=True)):
        S = pierson_moskowitz(w, h, _TP_OVER_TZ * t)
        out[i] = factor * 4.0 * math.sqrt(np.trapezoid(rho2 * S, w))
    return out


def natural_roll_period(ship: Ship) -> tuple[float, str]:
    """T_phi (s) and where it came from: ``assessment.roll_period`` or the case's inertia."""
    given = ship.assessment.get("roll_period")
    if given is not None:
        return float(given), "assessment.roll_period"
    rc = roll_coefficients(ship.case, 0.0)
    return rc.roll_period, "case inertia and added inertia"


def c1_check(ship: Ship, rpr: float | None = None) -> dict:
    """The first check (2.5.3.2): C1 with its 16-row table."""
    crit = ship.criteria
    g = ship.env.g
    v_s = service_speed(ship, "c1.resonance")
    if rpr is None:
        sharp = bool(ship.assessment.get("sharp_bilge"))
        a_k = 0.0 if sharp else float(require(ship, "bilge_keel_area", "r_pr"))
        rpr = r_pr(ship.C_m, a_k, ship.L, ship.B, sharp, crit)
    t_phi, t_src = natural_roll_period(ship)
    cases = sixteen_wave_cases(load_scatter(), crit, g)
    rows = []
    c1 = 0.0
    for w, lam, h in zip(cases.weight, cases.length, cases.height, strict=True):
        _, gm = gm_over_crests(ship, lam, h, crit.n_crests)
        # no balance on some crest position: GM undefined, the case cannot count as safe
        gm_avg, dgm = float(gm.mean()), float((gm.max() - gm.min()) / 2)
        ok_gm = bool(gm_avg > 0 and dgm / gm_avg < rpr)
        v_pr = (abs(2 * lam / t_phi * math.sqrt(gm_avg / ship.GM) - math.sqrt(g * lam / (2 * math.pi)))
                if gm_avg > 0 and ship.GM > 0 else math.nan)  # nan GM: not excluded
        ok_speed = bool(v_pr > v_s) if math.isfinite(v_pr) else False
        ci = 0 if (ok_gm or ok_speed) else 1
        c1 += w * ci
        rows.append({"W": float(w), "lambda_m": float(lam), "H_m": float(h), "GM_avg_m": gm_avg,
                     "dGM_m": dgm, "dGM_over_GM": dgm / gm_avg if gm_avg > 0 else math.inf,
                     "V_PR_m_s": v_pr, "C_i": ci})
    return {"paragraph": paragraph("c1"), "C1": float(c1), "R_PR1": crit.r_pr1, "R_PR": rpr,
            "T_phi_s": t_phi, "T_phi_source": t_src, "V_S_m_s": v_s,
            "passes": bool(c1 <= crit.r_pr1), "cases": rows}


def c2_check(ship: Ship, table=None) -> dict:
    """The second check (2.5.3.3): C2 over the seven speed/heading cases and the sea states of
    the scatter table, by the averaging method and by time integration of the same equation."""
    crit = ship.criteria
    g = ship.env.g
    L = ship.L
    v_s = service_speed(ship, "c2.speeds")
    sc = load_scatter()
    hs, tz, wj = sc.sea_states()
    heff = effective_wave_height(hs, tz, L, crit.heff_factor, g)
    t0 = time.perf_counter()
    if table is None:
        heights = np.linspace(0.0, float(heff.max()) * 1.0001, crit.gz_heights)
        heels = np.arange(0.0, crit.gz_max_heel + 1e-9, crit.gz_heel_step)
        table = gz_table(ship, L, heights, crit.gz_crests, heels)
    t_table = time.perf_counter() - t0
    beyond = heff > table.heights[-1] * 1.0001  # seas above the table: counted as failures
    notes = []
    if beyond.any():
        notes.append(f"{int(beyond.sum())} sea states (weight {float(wj[beyond].sum()):.6f}) have "
                     f"H_eff above {table.heights[-1]:.2f} m, where the ship finds no balance on "
                     "the wave: counted as failures")
    gz_j = table.at_height(heff)                              # (j, crest, heel)
    hgz = harmonic_gz(gz_j, table.heels)
    # averaging method on the table itself (gz_fit_degree = 0) or on odd polynomial fits
    f0, f1 = first_harmonic(hgz)
    A = amplitude_grid(crit.initial_heel, crit.gz_max_heel)
    if crit.gz_fit_degree > 0:
        a_k = fit_odd_polynomial(hgz.heels, f0, crit.gz_fit_degree)
        b_k = fit_odd_polynomial(hgz.heels, f1, crit.gz_fit_degree)
        curves = [averaging_curves_polynomial(a, b, A) for a, b in zip(a_k, b_k, strict=True)]
        F0, S1, C1 = (np.array([cv[i] for cv in curves]) for i in range(3))
    else:
        F0, S1, C1 = averaging_curves(hgz.heels, f0, f1, A)
    given_t = ship.assessment.get("roll_period")
    k_wave = 2 * math.pi / L
    omega_wave = math.sqrt(g * k_wave)
    speeds = sorted({0.0 if ki is None else crit.speed_factors[ki] * v_s for _, _, ki in C2_CASES})
    coeffs = dict(zip(speeds, roll_coefficients_at(ship.case, speeds, given_t), strict=True))
    cases = []
    t1 = time.perf_counter()
    sys_om, sys_rc, sys_gz = [], [], []
    for label, heading, ki in C2_CASES:
        v = 0.0 if ki is None else crit.speed_factors[ki] * v_s
        rc = coeffs[v]
        om_e = abs(omega_wave - k_wave * v * math.cos(math.radians(heading)))
        G = averaging_residual(A[None, :], om_e, rc, F0, S1, C1)
        amp_avg = np.array([averaging_amplitude(A, G[j], crit.initial_heel)
                            for j in range(len(wj))])
        amp_avg[beyond] = math.inf
        cases.append({"label": label, "heading_deg": heading, "speed_m_s": v,
                      "Fn": v / math.sqrt(g * L), "omega_e": om_e, "coefficients": rc.to_dict(),
                      "amplitude_averaging": amp_avg})
        sys_om.append(np.full(len(wj), om_e))
        sys_rc.append(rc)
        sys_gz.append(hgz.coef)
    t_avg = time.perf_counter() - t1
    # time integration: all cases and sea states in one vectorised run
    t2 = time.perf_counter()
    n_j = len(wj)
    big = attrs.evolve(hgz, coef=np.concatenate(sys_gz, axis=0))
    om_all = np.concatenate(sys_om)
    per = lambda f: np.concatenate([np.full(n_j, f(rc)) for rc in sys_rc])  # noqa: E731
    t_phi = max(rc.roll_period for rc in sys_rc)
    periods = [2 * math.pi / o for o in om_all if o > 0] + [rc.roll_period for rc in sys_rc]
    dt = min(periods) / crit.steps_per_period
    amp_ti, capsized = integrate_roll(big, om_all, per(lambda r: r.inertia), per(lambda r: r.b1),
                                      per(lambda r: r.b2), per(lambda r: r.b3),
                                      per(lambda r: r.weight), crit.initial_heel,
                                      crit.roll_periods_integrated * t_phi, dt, crit.gz_max_heel)
    t_ti = time.perf_counter() - t2
    c2_avg = c2_ti = 0.0
    for i, case in enumerate(cases):
        ti = np.where(beyond, math.inf, amp_ti[i * n_j:(i + 1) * n_j])
        case["amplitude_time"] = ti
        case["C2_averaging"] = float(wj @ (case["amplitude_averaging"] >= crit.c2_angle))
        case["C2_time"] = float(wj @ (ti >= crit.c2_angle))
        c2_avg += case["C2_averaging"] / len(cases)
        c2_ti += case["C2_time"] / len(cases)
    c2 = c2_avg if crit.c2_method == "averaging" else c2_ti
    return {"paragraph": paragraph("c2"), "C2": c2, "method": crit.c2_method,
            "C2_averaging": c2_avg, "C2_time": c2_ti, "R_PR2": crit.r_pr2,
            "passes": bool(c2 <= crit.r_pr2), "V_S_m_s": v_s, "notes": notes, "sea_states": {
                "Hs_m": hs, "Tz_s": tz, "W": wj, "H_eff_m": heff},
            "cases": cases, "gz_table": table,
            "timing_s": {"gz_table": t_table, "averaging": t_avg, "time_integration": t_ti},
            "dt_s": dt, "duration_s": crit.roll_periods_integrated * t_phi}


def level2(ship: Ship, checks=("C1", "C2")) -> dict:
    """Both checks and the verdict of 2.5.3.1 (not vulnerable if either passes)."""
    out = {"paragraph": paragraph("level2")}
    if "C1" in checks:
        out["C1"] = c1_check(ship)
    if "C2" in checks:
        out["C2"] = c2_check(ship)
    passes = [out[k]["passes"] for k in ("C1", "C2") if k in out]
    out["vulnerable"] = not any(passes)
    return out
