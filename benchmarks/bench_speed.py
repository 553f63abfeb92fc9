"""Stepping speed of seakeep: real-time factors with the compiled kernels and the reference path.

Prints one JSON document: for SAFEDOR T04 (regular waves, full model), T08 (100-component
JONSWAP) and the T08 sea with 200 components, each run for ``--duration`` simulated seconds
with the fast path (``numba``: compiled pressure kernel, split memory convolution) and with
the reference path (``numpy``: numpy pressure integration, interpolated memory convolution,
``[forces.memory] convolution = "interpolated"``) in the same process, one after the other
(both through the same lean run loop, docs/theory.md §7.1):

- ``rtf``: simulated seconds per wall second of the stepping alone (``integrator.run``; not
  the set-up), ``rtf_cpu`` the same per CPU second of this process (robust against other
  processes on a busy machine), ``speedup`` the numba/numpy ratio of each;
- ``setup_s``: wall time of everything else in the run (case loading, hull, equilibrium,
  coefficients, model set-up);
- ``fk_eval_us``: one evaluation of the pressure integration in that sea (CPU time);
- ``compile``: the first-call time of the compiled kernel in a fresh process with an empty
  cache (the one-off compile), and in this process (loaded from the on-disk cache);
- ``profile_run`` (numba path, a separate shorter run with timers): the share of the
  stepping CPU time in each force model and the rest (integrator, state, solve: the core),
  and the same as microseconds per step;
- ``frank_setup``: the ``frank`` provider's sectional coefficients and Haskind potentials
  of the container hull (cases/container-a1.toml, the default case), no cache, with the
  compiled wave-source kernel and with the numpy/scipy reference path, one after the other:
  CPU seconds of each, their ratio, and the largest difference of a and b between the two
  (relative to each coefficient's peak over omega).

BLAS is held to one thread during the stepping (seakeep.threads), so the figures are one-core
figures. Not a test: the numbers depend on the machine and its load (``loadavg`` is recorded).

    python benchmarks/bench_speed.py [--duration 200] [--no-numpy] [--no-compile] [--no-setup]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CASES = {
    "T04": ("cases/safedor/T04.toml", []),
    "T08": ("cases/safedor/T08.toml", []),
    "T08-200": ("cases/safedor/T08.toml", [("waves.n_components", 200)]),
}


@contextlib.contextmanager
def timed_stepping(record: dict):
    """Time every integrator's ``run`` (the stepping alone), BLAS on one thread."""
    from seakeep import integrators
    from seakeep.threads import blas_threads

    classes = [c for c in vars(integrators).values()
               if isinstance(c, type) and issubclass(c, integrators.Integrator)
               and "run" in vars(c)]
    originals = {c: c.run for c in classes}

    def wrap(run):
        def timed(self, *args, **kwargs):
            with blas_threads(1):
                w0, c0 = time.perf_counter(), time.process_time()
                try:
                    return run(self, *args, **kwargs)
                finally:
                    record["wall"] = record.get("wall", 0.0) + time.perf_counter() - w0
                    record["cpu"] = record.get("cpu", 0.0) + time.process_time() - c0
        return timed

    for c in classes:
        c.run = wrap(c.run)
    try:
        yield record
    finally:
        for c, run in originals.items():
            c.run = run


@contextlib.contextmanager
def timed_models(record: dict):
    """Accumulate the time spent in each force model's ``force`` and ``accept``."""
    from seakeep import plugins

    patched = []
    owners = set()
    for info in plugins.registry("force").values():
        for meth in ("force", "accept", "force_values", "accept_values"):
            # the class that defines the method (fk inherits hydrostatic's), patched once
            owner = next((c for c in info.cls.__mro__ if meth in vars(c)), None)
            if owner is None or (owner, meth) in owners:
                continue
            owners.add((owner, meth))
            orig = vars(owner)[meth]

            def timed(self, *a, _orig=orig, **k):
                t0 = time.process_time()  # CPU time: robust against other processes
                try:
                    return _orig(self, *a, **k)
                finally:
                    name = getattr(self, "name", type(self).__name__)
                    record[name] = record.get(name, 0.0) + time.process_time() - t0
            setattr(owner, meth, timed)
            patched.append((owner, meth, orig))
    try:
        yield record
    finally:
        for cls, meth, orig in patched:
            setattr(cls, meth, orig)


def run_case(name: str, duration: float, kernel: str, profile: bool = False) -> dict:
    from seakeep.case import load_case
    from seakeep.simulation import simulate

    path, overrides = CASES[name]
    os.environ["SEAKEEP_KERNEL"] = kernel
    if kernel == "numpy":  # the reference path of the memory convolution too
        overrides = [*overrides, ("forces.memory.convolution", "interpolated")]
    w0 = time.perf_counter()
    case = load_case(ROOT / path, [("run.duration", duration), *overrides])
    step: dict = {}
    models: dict = {}
    with timed_stepping(step), (timed_models(models) if profile else contextlib.nullcontext()):
        out = simulate(case)
    total = time.perf_counter() - w0
    simulated = float(out.time[-1]) if len(out.time) else 0.0
    res = {
        "simulated_s": simulated,
        "steps": int(round(simulated / case.run.dt)),
        "dt_s": case.run.dt,
        "n_components": int(out.ctx.waves.n_components),
        "stepping_wall_s": round(step["wall"], 3),
        "rtf": round(simulated / step["wall"], 1),
        "rtf_cpu": round(simulated / step["cpu"], 1),
        "setup_s": round(total - step["wall"], 3),
        "status": out.status,
        "max_roll_deg": round(math.degrees(float(np.abs(out.motion[:, 1]).max())), 4),
    }
    if profile:
        # shares of the stepping CPU time; the core is what is not inside a force model
        inside = sum(models.values())
        share = {k: round(v / step["cpu"], 3) for k, v in sorted(models.items(),
                                                                key=lambda kv: -kv[1])}
        share["core (integrator, state, solve)"] = round(1.0 - inside / step["cpu"], 3)
        res["profile_cpu_share"] = share
        res["per_step_cpu_us"] = {k: round(v / res["steps"] * 1e6, 1) for k, v in models.items()}
        res["per_step_cpu_us"]["core (integrator, state, solve)"] = round(
            (step["cpu"] - inside) / res["steps"] * 1e6, 1)
        res["per_step_cpu_us"]["total"] = round(step["cpu"] / res["steps"] * 1e6, 1)
    return res


def fk_evaluation_us(name: str, kernel: str, repeat: int = 200) -> float:
    """One ``fk`` pressure integration in the case's sea (pose: 10 deg heel, 1 deg trim)."""
    from seakeep.case import load_case
    from seakeep.environment import Environment
    from seakeep.frames import rotation_matrix
    from seakeep.hull.mesh import build_mesh
    from seakeep.hydrostatics import pressure_loads
    from seakeep.plugins import lookup
    from seakeep.threads import blas_threads

    path, overrides = CASES[name]
    case = load_case(ROOT / path, [("run.duration", 1800.0), *overrides])
    mesh = _mesh_cache.get(name) or build_mesh(case.hull, (case.loading.lcg, 0.0, 10.2))
    _mesh_cache[name] = mesh
    env = Environment()
    waves = lookup("waves", case.waves_kind).build(case.waves_options, env, case.run.duration)
    R = rotation_matrix(math.radians(10.0), math.radians(1.0), 0.0)
    pos = np.array([0.0, 0.0, 1.7])
    call = lambda: pressure_loads(mesh, pos, R, env, waves, 345.6, kernel=kernel)  # noqa: E731
    call()
    n = max(5, repeat if kernel == "numba" else repeat // 10)
    best = math.inf
    with blas_threads(1):  # one core, as in the runs
        for _ in range(3):
            c0 = time.process_time()
            for _ in range(n):
                call()
            best = min(best, (time.process_time() - c0) / n)
    return round(best * 1e6, 1)


_mesh_cache: dict = {}


def cold_compile() -> dict:
    """First call of the kernel in a fresh process with an empty cache directory."""
    code = ("import json, sys; sys.path.insert(0, sys.argv[1]); from bench_speed import _warm_up;"
            "from seakeep.jit import compile_report; _warm_up();"
            "print(json.dumps(compile_report()))")
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp)
        env.pop("SEAKEEP_KERNEL", None)
        for label in ("cold_compile", "second_process"):
            w0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-c", code, str(Path(__file__).parent)], env=env,
                               capture_output=True, text=True, timeout=600)
            if r.returncode:
                return {"error": r.stderr.strip().splitlines()[-1]}
            rep = json.loads(r.stdout)["pressure_loads"]
            out[label] = {"kernel_first_call_s": round(rep["seconds"], 3),
                          "kernel_first_call_cpu_s": round(rep["cpu_seconds"], 3),
                          "source": rep["source"],
                          "process_wall_s": round(time.perf_counter() - w0, 2)}
    return out


def _warm_up():
    from seakeep.environment import Environment
    from seakeep.hull.mesh import build_mesh
    from seakeep.hull.model import Hull
    from seakeep.hydrostatics import pressure_loads

    x = np.linspace(0.0, 40.0, 3)
    hull = Hull.from_half_offsets("box", x, [np.array([0.0, 4.0])] * 3,
                                  [np.array([4.0, 4.0])] * 3, lpp=40.0, depth=4.0)
    pressure_loads(build_mesh(hull, (20.0, 0.0, 2.0)), (0, 0, 0.5), np.eye(3), Environment(),
                   kernel="numba")


SETUP_CASE = "cases/container-a1.toml"


def frank_setup(kernels=("numba", "numpy")) -> dict:
    """CPU time of the ``frank`` provider's set-up of the default case's hull (the sections it
    solves, as :meth:`seakeep.hydro.providers.FrankProvider.sections` does, without the cache),
    once per kernel in this process; the compiled kernel is loaded or compiled first."""
    import warnings

    from seakeep.case import load_case
    from seakeep.context import condition_of
    from seakeep.hydro.frank import frank_coefficients
    from seakeep.hydro.providers import FrankProvider, frequency_grid
    from seakeep.jit import compile_report
    from seakeep.threads import blas_threads

    case = load_case(ROOT / SETUP_CASE)
    cond = condition_of(case)
    hull, env = case.hull, case.environment
    draught = cond.particulars["draught"]
    beam, local_t, area = hull.section_at_draught(draught)
    omega = frequency_grid(200.0, hull.beam, env.g)
    x = hull.x - cond.lcg
    box = [(np.array([0.0, 1.0, 1.0]), np.array([-1.0, -1.0, 0.0]))]
    frank_coefficients([0.0], box, omega[:2], kernel="numba")   # compile or load the kernel
    out = {"case": SETUP_CASE, "stations": int(hull.x.size), "frequencies": int(omega.size)}
    results = {}
    for kernel in kernels:
        os.environ["SEAKEEP_KERNEL"] = kernel
        with warnings.catch_warnings(), blas_threads(1):
            warnings.simplefilter("ignore")  # the provider's note on its Lewis stations
            w0, c0 = time.perf_counter(), time.process_time()
            sec, _ = FrankProvider().sections(x, hull, draught, beam, local_t, area, omega, env)
            cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        results[kernel] = sec
        out[kernel] = {"cpu_s": round(cpu, 3), "wall_s": round(wall, 3)}
    os.environ.pop("SEAKEEP_KERNEL", None)
    if len(results) == 2:
        out["speedup_cpu"] = round(out["numpy"]["cpu_s"] / out["numba"]["cpu_s"], 2)
        a, b = results["numba"], results["numpy"]
        worst = 0.0
        for v in b.data_vars:
            if v[0] in "ab" and b[v].ndim == 2:
                ref = b[v].values
                scale = np.maximum(np.abs(ref).max(axis=-1, keepdims=True), 1e-300)
                worst = max(worst, float(np.max(np.abs(a[v].values - ref) / scale)))
        out["max_rel_diff_a_b"] = float(f"{worst:.3g}")
    first = compile_report().get("frank_wave_systems")
    if first:
        out["kernel_first_call"] = {"cpu_s": round(first["cpu_seconds"], 3),
                                    "source": first["source"]}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=200.0, help="simulated s per run")
    ap.add_argument("--no-numpy", action="store_true", help="skip the reference path")
    ap.add_argument("--no-compile", action="store_true", help="skip the cold-compile probe")
    ap.add_argument("--cases", default=",".join(CASES), help="comma-separated subset")
    ap.add_argument("--no-setup", action="store_true", help="skip the frank set-up timing")
    args = ap.parse_args(argv)
    w_start = time.perf_counter()
    kernels = ["numba"] if args.no_numpy else ["numba", "numpy"]
    report = {
        "machine": {"cpu": platform.processor() or platform.machine(),
                    "cores": os.cpu_count(), "python": platform.python_version(),
                    "numpy": np.__version__, "loadavg_start": [round(v, 2)
                                                               for v in os.getloadavg()]},
        "duration_s": args.duration,
        "cases": {},
    }
    try:
        import numba

        report["machine"]["numba"] = numba.__version__
    except ImportError:
        pass
    if not args.no_compile:
        report["compile"] = cold_compile()
    from seakeep.jit import compile_report

    _warm_up()  # compile or load the kernel here, so that no case's set-up time includes it
    for name in args.cases.split(","):
        entry = {}
        for kernel in kernels:
            entry[kernel] = run_case(name, args.duration, kernel, profile=False)
            entry[kernel]["fk_eval_us"] = fk_evaluation_us(name, kernel)
        entry["numba"]["profile_run"] = run_case(name, min(args.duration, 100.0), "numba",
                                                 profile=True)
        if "numpy" in entry:
            a, b = entry["numba"], entry["numpy"]
            entry["speedup"] = {"rtf": round(a["rtf"] / b["rtf"], 2),
                                "rtf_cpu": round(a["rtf_cpu"] / b["rtf_cpu"], 2),
                                "fk_eval": round(b["fk_eval_us"] / a["fk_eval_us"], 2),
                                "same_max_roll": math.isclose(a["max_roll_deg"],
                                                              b["max_roll_deg"], rel_tol=1e-6,
                                                              abs_tol=1e-9)}
        report["cases"][name] = entry
    if not args.no_setup:
        report["frank_setup"] = frank_setup(kernels)
    report.setdefault("compile", {})["this_process"] = compile_report().get("pressure_loads")
    os.environ.pop("SEAKEEP_KERNEL", None)
    report["machine"]["loadavg_end"] = [round(v, 2) for v in os.getloadavg()]
    report["bench_wall_s"] = round(time.perf_counter() - w_start, 1)
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
