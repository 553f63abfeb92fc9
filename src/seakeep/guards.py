"""Numerical guards of a time-domain run: the step-size check before stepping and the
divergence detector while stepping (docs/theory.md §7.4).

A too-large step makes a fixed-step integrator blow up, and a blown-up roll passes any capsize
angle. This module keeps the two apart:

- :func:`check_step` compares the step ``h`` with the thesis rule ``h <= 0.1 sqrt(Lpp/g)``, the
  shortest natural period of the free DOFs, the shortest encounter period of the waves and the
  stability limit of the chosen integrator (measured on the undamped oscillator, theory §7.4).
- :class:`DivergenceDetector` is called at every accepted step. Heave beyond any physical range
  (more than the hull depth plus the wave height from equilibrium), pitch past 45 deg or a
  non-finite state is a divergence; a roll past the capsize angle is a capsize only when heave
  and pitch stay bounded and the work-energy balance of the step holds
  (``KE(t) - KE(0) = int sum F . eta_dot dt``); otherwise it is a divergence.
- :func:`confirm_capsize` re-runs a suspect capsize (one found with a step the check flagged)
  with half the step: a real capsize reappears, a numerical one does not.
"""

from __future__ import annotations

import functools
import math

import attrs
import numpy as np

from . import plugins
from .cache import BoundedCache, content_key
from .constants import DOFS
from .schema import CaseError

__all__ = ["check_inputs", "StepReport", "check_step", "stability_limit", "DivergenceDetector",
           "confirm_capsize", "MAX_PITCH"]

MAX_PITCH = math.radians(45.0)
# steps per shortest period below which a 4th-order method loses accuracy (its phase and
# amplitude error per period grow as (omega h)^4 to (omega h)^6)
MIN_STEPS_PER_PERIOD = 10.0
# steps per shortest encounter period of the waves: the forcing is sampled at the steps, and
# below 4 samples a period its interpolation by the 4th-order method misses the component
MIN_WAVE_STEPS = 4.0
# the work-energy balance may drift by quadrature error; a blow-up breaks it by far more
ENERGY_TOLERANCE = 0.5
# growth of the undamped oscillator per period that counts as unstable: beyond it a run
# without enough damping grows by e^(0.05 n) in n periods and soon blows up
GROWTH_PER_PERIOD = 1.05


def check_inputs(ctx, names) -> None:
    """Inputs a run would otherwise quietly ignore or fail on deep inside a model: waves given
    to a run whose force models do not use them, Ikeda damping of a ship with no positive GM.
    Raises CaseError naming the key."""
    case = ctx.case
    registry = plugins.registry("force")
    waves = ctx.waves
    if waves is not None and not getattr(waves, "is_calm", True) and not case.run.captive:
        users = [n for n in names if "waves" in getattr(registry[n].cls, "needs", ())]
        if not users:
            offer = sorted(n for n, info in registry.items()
                           if "waves" in getattr(info.cls, "needs", ()))
            raise CaseError(f"waves are given (kind {case.waves_kind!r}) but none of the force "
                            f"models {', '.join(names)} uses them, so the run would be calm "
                            f"water: add one of {', '.join(offer)} (e.g. --forces "
                            f"{','.join(['fk'] + [n for n in names if n != 'hydrostatic'])})",
                            key="run.forces", file=str(case.path) if case.path else None)
    gm = ctx.particulars.get("GM")
    needs_gm = [n for n in names if n.startswith("ikeda")]
    if "linear-damping" in names and case.force_options.get("linear-damping", {}).get("roll"):
        needs_gm.append("linear-damping (a fraction of critical roll damping)")
    if needs_gm and gm is not None and gm <= 0 and "roll" in case.run.dofs:
        raise CaseError(f"GM = {gm:.3f} m is not positive: the upright ship has no natural roll "
                        f"period, which {', '.join(needs_gm)} needs; raise GM (loading.gm or "
                        "loading.vcg), or give roll damping that does not depend on it",
                        key="loading", file=str(case.path) if case.path else None)


_LIMITS = BoundedCache("stability-limit", maxsize=16)


@functools.lru_cache(maxsize=16)
def stability_limit(integrator_cls, options: tuple = ()) -> float:
    """Largest ``omega h`` for which ``integrator_cls`` keeps the undamped oscillator
    ``x'' = -omega^2 x`` from growing by more than 5 % per period (theory §7.4), by bisection
    over 20 periods of the integrator's own stepping.

    ``inf`` for an adaptive integrator (its error control limits the step itself). Kept on
    disk for seakeep's own integrators (30 ms of every run's start; the disk entry carries the
    digest of seakeep's code, not of a plugin's)."""
    if getattr(integrator_cls, "name", "") == "adaptive":
        return math.inf
    if integrator_cls.__module__.split(".")[0] == "seakeep":
        key = content_key("stability_limit", GROWTH_PER_PERIOD, integrator_cls.__module__,
                          integrator_cls.__qualname__, [list(o) for o in options])
        return _LIMITS.get(key, lambda: _measured_limit(integrator_cls, options))
    return _measured_limit(integrator_cls, options)


def _measured_limit(integrator_cls, options: tuple) -> float:
    periods = 20

    def grows(wh: float) -> bool:
        amp = []

        def rhs(t, y):
            return np.array([y[1], -wh * wh * y[0]])

        def accept(t, y, dy=None):
            amp.append(math.sqrt(y[0] ** 2 + (y[1] / wh) ** 2))
            return bool(math.isfinite(amp[-1]) and amp[-1] < 10.0)

        n = max(int(math.ceil(periods * 2 * math.pi / wh)), 40)
        with np.errstate(all="ignore"):
            integrator_cls(dict(options)).run(rhs, 0.0, np.array([1.0, 0.0]), float(n), 1.0,
                                              accept)
        if len(amp) < n or not math.isfinite(amp[-1]):
            return True
        return (amp[-1] / amp[4]) ** (1.0 / periods) > GROWTH_PER_PERIOD

    lo, hi = 0.05, 4.0
    if not grows(hi):
        return hi
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if not grows(mid) else (lo, mid)
    return lo


@attrs.frozen
class StepReport:
    """What the step-size check found (SI: s, rad/s)."""

    dt: float
    rule: float
    natural_periods: dict
    shortest_encounter_period: float | None
    integrator: str
    stability_limit: float
    warnings: tuple[str, ...] = ()

    @property
    def shortest_period(self) -> float:
        """The shortest natural period, s: what the integrator's stability depends on."""
        periods = list(self.natural_periods.values())
        return min(periods) if periods else math.inf

    @property
    def suspect(self) -> bool:
        """True when the step breaks any limit: a capsize found with it needs confirming."""
        return bool(self.warnings)

    def describe(self) -> str:
        """One line: the step against every limit."""
        nat = ", ".join(f"{d} {T:.2f} s" for d, T in self.natural_periods.items()) or "none"
        enc = (f"{self.shortest_encounter_period:.2f} s" if self.shortest_encounter_period
               else "none (calm water)")
        if math.isfinite(self.stability_limit):
            w = 2 * math.pi / self.shortest_period if math.isfinite(self.shortest_period) else 0
            stab = (f"{self.integrator} is stable for omega h < {self.stability_limit:.2f}"
                    + (f" (h < {self.stability_limit / w:.3g} s here)" if w else ""))
        else:
            stab = f"{self.integrator} controls its own step"
        return (f"step h = {self.dt:g} s; thesis rule h <= 0.1 sqrt(Lpp/g) = {self.rule:.3g} s; "
                f"shortest natural periods {nat}; shortest encounter period {enc}; {stab}")


def _natural_periods(ctx, free: np.ndarray) -> dict:
    """Undamped natural periods of the free DOFs from ``C v = omega^2 (M + A_inf) v``."""
    idx = np.flatnonzero(free)
    if not idx.size:
        return {}
    M = np.asarray(ctx.total_mass_matrix())[np.ix_(idx, idx)]
    C = np.asarray(ctx.restoring)[np.ix_(idx, idx)]
    try:
        w2, vec = np.linalg.eig(np.linalg.solve(M, C))
    except np.linalg.LinAlgError:
        return {}
    out = {}
    for k in np.argsort(-np.real(w2)):
        w2k = float(np.real(w2[k]))
        if w2k <= 0 or not math.isfinite(w2k):
            continue  # no restoring (negative GM): no oscillation to resolve
        dof = DOFS[idx[int(np.argmax(np.abs(vec[:, k])))]]
        out.setdefault(dof, 2 * math.pi / math.sqrt(w2k))
    return out


def _shortest_encounter_period(ctx) -> float | None:
    waves = ctx.waves
    if waves is None or getattr(waves, "is_calm", True):
        return None
    amp = np.asarray(waves.amplitude)
    we = np.abs(np.asarray(waves.encounter_frequency(ctx.speed, ctx.heading)))
    keep = (amp >= 0.01 * amp.max()) & (we > 0)  # the spectrum's tail carries no energy
    return float(2 * math.pi / we[keep].max()) if keep.any() else None


def check_step(ctx, integrator_cls, integrator_options: dict, free: np.ndarray) -> StepReport:
    """Check the case's step against the rule, the periods and the integrator (theory §7.4)."""
    case = ctx.case
    dt = case.run.dt
    rule = 0.1 * math.sqrt(ctx.hull.lpp / ctx.env.g)
    nat = _natural_periods(ctx, free)
    enc = _shortest_encounter_period(ctx)
    limit = stability_limit(integrator_cls, tuple(sorted(integrator_options.items())))
    name = getattr(integrator_cls, "name", "integrator")
    report = StepReport(dt=dt, rule=rule, natural_periods=nat, shortest_encounter_period=enc,
                        integrator=name, stability_limit=limit)
    warnings = []
    if dt > rule * 1.0001:
        warnings.append(f"time step {dt:g} s exceeds the thesis rule h <= 0.1 sqrt(Lpp/g) = "
                        f"{rule:.3g} s")
    # stability is a property of the free oscillation: the natural periods decide it; the
    # waves are a forcing, sampled at the steps, which limits accuracy but cannot blow up
    t_nat = report.shortest_period
    wh = 2 * math.pi / t_nat * dt
    if wh >= limit:
        warnings.append(f"time step {dt:g} s is beyond the stability limit of {name} "
                        f"(omega h = {wh:.2f} >= {limit:.2f} for the shortest natural period "
                        f"{t_nat:.2f} s): the run will blow up")
    elif dt > t_nat / MIN_STEPS_PER_PERIOD:
        warnings.append(f"time step {dt:g} s resolves the shortest natural period {t_nat:.2f} s "
                        f"with only {t_nat / dt:.0f} steps (at least "
                        f"{MIN_STEPS_PER_PERIOD:.0f} are needed for accuracy)")
    if enc and dt > enc / MIN_WAVE_STEPS:
        warnings.append(f"time step {dt:g} s samples the shortest encounter period of the "
                        f"waves, {enc:.2f} s, with only {enc / dt:.1f} steps (at least "
                        f"{MIN_WAVE_STEPS:.0f} to resolve that forcing)")
    return attrs.evolve(report, warnings=tuple(warnings))


class DivergenceDetector:
    """Tells numerical blow-up from capsize at every accepted step (theory §7.4).

    Parameters
    ----------
    ctx : RunContext
        the assembled context (its total mass matrix is the one the stepper solves with).
    report : StepReport
        the step check, named in every divergence message.
    free : array of bool
        the free DOFs.
    """

    def __init__(self, ctx, report: StepReport, free: np.ndarray):
        case = ctx.case
        self.report = report
        self.free = np.asarray(free, float)  # 1.0 on a free DOF: held DOFs do no work
        self.M = np.asarray(ctx.total_mass_matrix()) * np.outer(self.free, self.free)
        self.heel = ctx.equilibrium.heel
        self.cap = case.run.capsize_angle
        wave_h = 0.0
        waves = ctx.waves
        if waves is not None and not getattr(waves, "is_calm", True):
            wave_h = 2.0 * float(np.sum(np.asarray(waves.amplitude)))
        self.max_heave = float(ctx.hull.depth) + wave_h
        self.prev = None
        self.ke0 = None
        self.work = 0.0
        self.scale = 0.0


    def diverged(self, t, what):
        return ("diverged", f"the solution diverged at t = {t:.2f} s ({what}): numerical "
                            f"blow-up, not a capsize; {self.report.describe()}; reduce --dt")

    def check(self, t: float, y: np.ndarray, dy: np.ndarray, f: np.ndarray):
        """``(status, message)`` after the step to ``(t, y)``; status None to go on.

        ``f`` is the (model, dof) force array at this step."""
        if not (math.isfinite(float(y.sum())) and math.isfinite(float(dy.sum()))):
            return self.diverged(t, "non-finite state")
        v = y[3:6]
        power = float((f.sum(axis=0) * self.free) @ v) if len(f) else 0.0
        ke = 0.5 * float(v @ self.M @ v)
        if self.prev is None:
            self.ke0 = ke
        else:
            t0, p0 = self.prev
            self.work += 0.5 * (power + p0) * (t - t0)
        self.prev = (t, power)
        self.scale = max(self.scale, ke, abs(self.work))
        if abs(y[0]) > self.max_heave:
            return self.diverged(t, f"heave {y[0]:+.1f} m, beyond any physical range "
                                     f"(hull depth plus wave height {self.max_heave:.1f} m)")
        if abs(y[2]) > MAX_PITCH:
            return self.diverged(t, f"pitch {math.degrees(y[2]):+.0f} deg, beyond "
                                     f"{math.degrees(MAX_PITCH):.0f} deg")
        if abs(y[1] + self.heel) > self.cap:
            imbalance = abs(ke - self.ke0 - self.work)
            if imbalance > ENERGY_TOLERANCE * max(self.scale, 1e-12):
                return self.diverged(t, f"roll {math.degrees(y[1]):.0f} deg with a work-energy "
                                         f"imbalance of {imbalance / self.scale:.0%}")
            return ("capsized", f"roll reached {math.degrees(y[1]):.1f} deg at t = {t:.2f} s "
                                f"(capsize angle {math.degrees(self.cap):.0f} deg) with heave "
                                f"and pitch bounded: stopped")
        return None, ""


def confirm_capsize(case, t_capsize: float, rerun) -> tuple[bool, str]:
    """Re-run ``case`` with half the step up to a little after ``t_capsize``; a real capsize
    reappears within 10 % of the time (or 2 s). ``rerun(case) -> RunOutput`` (theory §7.4)."""
    h = case.run.dt / 2
    horizon = min(case.run.duration, 1.1 * t_capsize + 2.0 + 10 * h)
    halved = attrs.evolve(case, run=attrs.evolve(case.run, dt=h, duration=horizon))
    out = rerun(halved)
    if out.status == "capsized":
        return True, ""
    return False, (f"halving the step to {h:g} s gives {out.status} up to t = {horizon:.1f} s "
                   f"instead of a capsize at {t_capsize:.2f} s")
