"""Time integrators (thesis Appendix 6), registered as integrator plugins.

An integrator advances ``dy/dt = rhs(t, y)`` from ``t0`` to ``t_end`` and calls
``accept(t, y)`` after every accepted step (and once at ``t0``); ``accept`` returns False to stop
the run (capsize, divergence). An integrator that does not evaluate ``rhs`` at the accepted
state (``abm4`` with ``mode = "pec"``) calls ``accept(t, y, dy)`` with the derivative it takes
for it, so that the caller need not evaluate there either (docs/theory.md §7.2).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import ClassVar

import numpy as np

from .hookspecs import hookimpl
from .schema import Option, one_of, positive

__all__ = ["Integrator", "ABM4", "RK4", "Adaptive", "rkf4_step", "rk4_step"]

Rhs = Callable[[float, np.ndarray], np.ndarray]
Accept = Callable[[float, np.ndarray], bool]


class Integrator:
    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    options: ClassVar[dict[str, Option]] = {}

    def __init__(self, options: dict | None = None):
        self.opts = dict(options or {})

    def run(self, rhs: Rhs, t0: float, y0: np.ndarray, t_end: float, h: float,
            accept: Accept) -> None:
        raise NotImplementedError


def _n_steps(t0, t_end, h):
    return max(1, int(round((t_end - t0) / h)))


def rk4_step(rhs: Rhs, t: float, y: np.ndarray, h: float, f0: np.ndarray | None = None):
    k1 = rhs(t, y) if f0 is None else f0
    k2 = rhs(t + h / 2, y + h / 2 * k1)
    k3 = rhs(t + h / 2, y + h / 2 * k2)
    k4 = rhs(t + h, y + h * k3)
    return y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def rkf4_step(rhs: Rhs, t: float, y: np.ndarray, h: float, f0: np.ndarray | None = None):
    """The 4th-order solution of the Runge-Kutta-Fehlberg pair (weights 25/216, 1408/2565,
    2197/4104, -1/5), which the thesis uses to start the multistep method."""
    k1 = rhs(t, y) if f0 is None else f0
    k2 = rhs(t + h / 4, y + h * (k1 / 4))
    k3 = rhs(t + 3 * h / 8, y + h * (3 / 32 * k1 + 9 / 32 * k2))
    k4 = rhs(t + 12 * h / 13, y + h * (1932 / 2197 * k1 - 7200 / 2197 * k2 + 7296 / 2197 * k3))
    k5 = rhs(t + h, y + h * (439 / 216 * k1 - 8 * k2 + 3680 / 513 * k3 - 845 / 4104 * k4))
    return y + h * (25 / 216 * k1 + 1408 / 2565 * k3 + 2197 / 4104 * k4 - k5 / 5)


class ABM4(Integrator):
    """4th-order Adams-Bashforth-Moulton predictor-corrector, Runge-Kutta-Fehlberg start
    (docs/theory.md §7.2).

    Predictor ``y_{n+1} = y_n + h/24 (55 f_n - 59 f_{n-1} + 37 f_{n-2} - 9 f_{n-3})``,
    corrector ``y_{n+1} = y_n + h/24 (9 f_{n+1} + 19 f_n - 5 f_{n-1} + f_{n-2})`` (Appendix 6).
    ``mode = "pece"`` (default) evaluates at the predicted and at the corrected state, two
    evaluations per step; ``mode = "pec"`` evaluates only at the predicted state and keeps that
    derivative as ``f_{n+1}`` of the corrected one: one evaluation per step, a smaller
    stability region (docs/theory.md §7.4).
    """

    name = "abm4"
    description = "4th-order Adams-Bashforth-Moulton with a Runge-Kutta start (thesis default)"
    options = {
        "mode": Option(str, "pece", "pece: 2 evaluations per step (default); pec: 1, the "
                       "corrected state keeps the predictor's derivative (docs/theory.md §7.2)",
                       "", one_of("pece", "pec")),
    }

    def run(self, rhs, t0, y0, t_end, h, accept):
        n = _n_steps(t0, t_end, h)
        pec = self.opts.get("mode", "pece") == "pec"
        y = np.array(y0, float)
        t = t0
        f_hist = [rhs(t, y)]
        if not accept(t, y):
            return
        for i in range(n):
            t_new = t0 + (i + 1) * h
            if i < 3:
                y = rkf4_step(rhs, t, y, h, f_hist[-1])
            else:
                f3, f2, f1, f0 = f_hist[-4:]
                yp = y + h / 24 * (55 * f0 - 59 * f1 + 37 * f2 - 9 * f3)
                fp = rhs(t_new, yp)
                y = y + h / 24 * (9 * fp + 19 * f0 - 5 * f1 + f2)
                if pec:
                    t = t_new
                    if not accept(t, y, fp):
                        return
                    f_hist.append(fp)
                    f_hist.pop(0)
                    continue
            t = t_new
            if not accept(t, y):
                return
            f_hist.append(rhs(t, y))
            if len(f_hist) > 4:
                f_hist.pop(0)


class RK4(Integrator):
    name = "rk4"
    description = "classic fixed-step 4th-order Runge-Kutta"

    def run(self, rhs, t0, y0, t_end, h, accept):
        n = _n_steps(t0, t_end, h)
        y = np.array(y0, float)
        if not accept(t0, y):
            return
        for i in range(n):
            t = t0 + i * h
            y = rk4_step(rhs, t, y, h)
            if not accept(t + h, y):
                return


class Adaptive(Integrator):
    """Adaptive step size: a scipy.integrate OdeSolver stepped one accepted step at a time."""

    name = "adaptive"
    description = "adaptive step (scipy.integrate solve_ivp methods, default DOP853)"
    options = {
        "method": Option(str, "DOP853", "scipy method: RK45, DOP853, Radau, BDF, LSODA"),
        "rtol": Option(float, 1e-7, "relative tolerance", "-", positive),
        "atol": Option(float, 1e-9, "absolute tolerance", "-", positive),
    }

    def run(self, rhs, t0, y0, t_end, h, accept):
        from scipy import integrate  # here: 0.4 s to import, only this integrator needs it

        methods = integrate._ivp.ivp.METHODS
        method = self.opts.get("method", "DOP853")
        if method not in methods:
            raise ValueError(f"unknown adaptive method {method!r} (one of {', '.join(methods)})")
        solver = methods[method](rhs, t0, np.array(y0, float), t_end, max_step=h,
                                 rtol=self.opts.get("rtol", 1e-7), atol=self.opts.get("atol", 1e-9))
        if not accept(t0, solver.y.copy()):
            return
        while solver.status == "running":
            msg = solver.step()
            if solver.status == "failed":
                raise RuntimeError(f"adaptive integrator failed at t = {solver.t:.4g} s: {msg}")
            if not accept(solver.t, solver.y.copy()):
                return


@hookimpl
def seakeep_integrators():
    return [ABM4, RK4, Adaptive]
