"""The solved case: what every model sees, built once before any model (docs/theory.md §7).

:func:`prepare` turns a validated :class:`~seakeep.case.Case` into a frozen
:class:`RunContext`: the loading solved for its mass and CG, the calm-water equilibrium and its
particulars, the linear hydrostatic stiffness, the wave field and, when a selected model needs
them, the hydrodynamic coefficients of the case's provider (resolved once, here). Nothing
mutates it: the time-domain core adds the models' infinite-frequency added mass with
:func:`attrs.evolve` (:mod:`seakeep.system`).

Matrices are over the degrees of freedom :data:`DOFS` (heave, roll, pitch); model code reads
them by name (``ctx.restoring_of("roll", "roll")``, ``ctx.inertia_of("roll")``) or as labelled
``xarray`` views (:meth:`RunContext.labelled`), never by bare positional index.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Iterable

import attrs
import numpy as np
import xarray as xr

from . import plugins
from .cache import BoundedCache, content_key
from .case import Case
from .environment import Environment
from .frames import rotation_matrix, yaw_of_heading
from .hull.mesh import HullMesh, build_mesh
from .hull.model import Hull
from .hydro.strip import DOFS
from .hydrostatics import (
    Equilibrium,
    hydrostatic_particulars,
    pressure_loads,
    solve_equilibrium,
    wetted_volume,
)
from .schema import CaseError

__all__ = ["DOFS", "Condition", "RunContext", "build_waves", "condition_of", "dof_index",
           "hydrostatic_stiffness", "needs_of", "prepare", "resolve_coefficients"]


def dof_index(dof: str) -> int:
    """Position of a degree of freedom (``"heave"``, ``"roll"``, ``"pitch"``) in the 3-vectors
    and 3x3 matrices of the equation of motion."""
    try:
        return DOFS.index(dof)
    except ValueError:
        raise KeyError(f"no degree of freedom {dof!r} (one of {', '.join(DOFS)})") from None


@attrs.frozen
class Condition:
    """Mass, CG and the calm-water equilibrium that a loading gives on a hull."""

    mass: float
    vcg: float
    lcg: float
    mesh: HullMesh
    equilibrium: Equilibrium
    particulars: dict


_CONDITIONS = BoundedCache("condition", maxsize=8)
#: the attribute names of what is cached (a pickled Condition with its mesh): in the key, so
#: that a disk cache written by a version with other attributes is not read
_CONDITION_LAYOUT = [[f.name for f in attrs.fields(c)]
                     for c in (Condition, HullMesh, Equilibrium)]


def condition_of(case: Case) -> Condition:
    """Solve the loading: mass (from draught if asked), VCG (from GM if asked), equilibrium.

    Cached by content (hull geometry, loading, water; :mod:`seakeep.cache`), so cases and
    realisations that share a ship and loading mesh and balance it once per process (and once
    per user on disk unless ``SEAKEEP_CACHE=off``). A loading the hull cannot float (heavier than its
    closed volume of water, so light that it barely touches the water, the LCG far off its
    buoyancy) is a CaseError naming the file."""
    try:
        try:
            key = content_key("condition-1", _CONDITION_LAYOUT, case.hull, case.loading,
                              case.environment)
        except TypeError:  # a third-party hull or loading type that cannot be hashed by content
            return _solve_condition(case)
        return _CONDITIONS.get(key, lambda: _solve_condition(case))
    except ValueError as exc:
        ld = case.loading
        what = f"mass {ld.mass:.6g} kg" if ld.mass is not None else f"draught {ld.draught:g} m"
        raise CaseError(f"the hull does not float in equilibrium with this loading ({what}, "
                        f"LCG {ld.lcg:g} m): {' '.join(str(exc).split())}", key="loading",
                        file=str(case.path) if case.path else None) from None


def _solve_condition(case: Case) -> Condition:
    hull, ld, env = case.hull, case.loading, case.environment
    # with gm given, any CG height will do for the first equilibrium: KM does not depend on it
    vcg = ld.vcg if ld.vcg is not None else hull.depth / 2
    mesh = build_mesh(hull, (ld.lcg, 0.0, vcg))
    if ld.mass is not None:
        mass = ld.mass
    else:
        mass = env.rho * wetted_volume(mesh, (0.0, 0.0, vcg - ld.draught), (0.0, 0.0, 0.0))
    eq = solve_equilibrium(mesh, mass, env)
    part = hydrostatic_particulars(mesh, eq, env, vcg, ld.lcg, hull.lpp)
    if ld.gm is not None:
        # KM does not depend on the CG height: move the CG so that GM is as asked.
        vcg = part["KM"] - ld.gm
        mesh = build_mesh(hull, (ld.lcg, 0.0, vcg))
        eq = solve_equilibrium(mesh, mass, env)
        part = hydrostatic_particulars(mesh, eq, env, vcg, ld.lcg, hull.lpp)
    return Condition(mass=mass, vcg=vcg, lcg=ld.lcg, mesh=mesh, equilibrium=eq, particulars=part)


def hydrostatic_stiffness(mesh: HullMesh, mass: float, env: Environment, eq: Equilibrium,
                          step: float = 1e-4) -> np.ndarray:
    """Linearised restoring matrix C (3x3, heave/roll/pitch) by central differences of the
    nonlinear pressure integration about the equilibrium (gravity included)."""

    def gen_force(eta):
        pos = (0.0, 0.0, eq.z_cg + eta[0])
        f, m = pressure_loads(mesh, pos, rotation_matrix(eq.heel + eta[1], eq.trim + eta[2]), env)
        return np.array([f[2] - mass * env.g, m[0], m[1]])

    L = max(np.ptp(mesh.vertices[:, 0]), 1.0)
    steps = np.array([step * L, step, step])
    C = np.empty((3, 3))
    for j in range(3):
        d = np.zeros(3)
        d[j] = steps[j]
        C[:, j] = -(gen_force(d) - gen_force(-d)) / (2 * steps[j])
    return C


def _readonly(a) -> np.ndarray:
    v = np.array(a, dtype=float)
    v.setflags(write=False)
    return v


@attrs.frozen(eq=False)
class RunContext:
    """The solved case (frozen): geometry, loading, equilibrium, stiffness, waves, coefficients.

    ``inertia`` are Ixx, Iyy, Izz about the CG (kg m^2); ``restoring`` the 3x3 linear
    hydrostatic stiffness at equilibrium; ``added_mass_inf`` the infinite-frequency added mass
    the force models put on the left-hand side (zero until :func:`seakeep.system.assemble`
    returns the assembled context); ``coefficients`` the resolved
    :class:`seakeep.api.Coefficients` of ``case.run.coefficients`` or None when no selected
    model needs them. Arrays are read-only.
    """

    case: Case
    hull: Hull
    mesh: HullMesh
    env: Environment
    waves: object
    mass: float
    vcg: float
    lcg: float
    inertia: np.ndarray = attrs.field(converter=_readonly)
    equilibrium: Equilibrium
    particulars: dict
    restoring: np.ndarray = attrs.field(converter=_readonly)
    speed: float
    heading: float
    dt: float
    duration: float
    added_mass_inf: np.ndarray = attrs.field(factory=lambda: np.zeros((3, 3)),
                                             converter=_readonly)
    hydro: object = None

    # -------------------------------------------------------------- coefficients

    def coefficients(self):
        """The case's hydrodynamic coefficients (resolved once by :func:`prepare`)."""
        if self.hydro is None:
            raise CaseError(f"the coefficients of provider {self.case.run.coefficients!r} were "
                            "not resolved for this run (no selected model declares "
                            "needs = ('coefficients',); prepare(case, coefficients=True))",
                            key="run.coefficients")
        return self.hydro

    # -------------------------------------------------------------- frames

    @property
    def yaw(self) -> float:
        return yaw_of_heading(self.heading)

    @property
    def yaw_matrix(self) -> np.ndarray:
        return rotation_matrix(0.0, 0.0, self.yaw)

    # -------------------------------------------------------------- DOF-labelled views

    def restoring_of(self, i: str, j: str) -> float:
        """Hydrostatic stiffness C_ij by DOF names (N/m, N, N m per m or rad)."""
        return float(self.restoring[dof_index(i), dof_index(j)])

    def added_mass_inf_of(self, i: str, j: str) -> float:
        """Infinite-frequency added mass A_ij(inf) of the assembled run, by DOF names."""
        return float(self.added_mass_inf[dof_index(i), dof_index(j)])

    def inertia_of(self, dof: str) -> float:
        """Rigid-body mass (heave, kg) or moment of inertia about the CG (roll, pitch, kg m^2)."""
        return float(self.rigid_mass_matrix()[dof_index(dof), dof_index(dof)])

    def total_inertia_of(self, dof: str) -> float:
        """Rigid plus infinite-frequency added inertia of one DOF, M_ii + A_ii(inf)."""
        return self.inertia_of(dof) + self.added_mass_inf_of(dof, dof)

    def labelled(self, name: str) -> xr.DataArray:
        """``restoring``, ``added_mass_inf``, ``rigid_mass`` or ``total_mass`` as a DataArray
        over (dof_i, dof_j)."""
        values = {"restoring": self.restoring, "added_mass_inf": self.added_mass_inf,
                  "rigid_mass": self.rigid_mass_matrix(),
                  "total_mass": self.total_mass_matrix()}[name]
        return xr.DataArray(values, dims=("dof_i", "dof_j"),
                            coords={"dof_i": list(DOFS), "dof_j": list(DOFS)}, name=name)

    def rigid_mass_matrix(self) -> np.ndarray:
        return np.diag([self.mass, self.inertia[0], self.inertia[1]])

    def total_mass_matrix(self) -> np.ndarray:
        return self.rigid_mass_matrix() + self.added_mass_inf

    @property
    def natural_roll_period(self) -> float:
        c44 = self.restoring_of("roll", "roll")
        i44 = self.total_inertia_of("roll")
        return 2 * math.pi * math.sqrt(i44 / c44) if c44 > 0 else math.inf


def build_waves(case: Case):
    cls = plugins.lookup("waves", case.waves_kind)
    # wave models that read files take them relative to the case file
    kw = {"base_dir": case.base_dir} if "base_dir" in inspect.signature(cls.build).parameters \
        else {}
    try:
        return cls.build(case.waves_options, case.environment, case.run.duration, **kw)
    except CaseError as exc:  # the wave model names the key; the case names the file
        raise exc.located(file=str(case.path) if case.path else None) from None


def needs_of(names: Iterable[str]) -> set[str]:
    """Union of the ``needs`` of the named force models (what the context must resolve)."""
    reg = plugins.registry("force")
    out: set[str] = set()
    for name in names:
        if name in reg:
            out |= set(getattr(reg[name].cls, "needs", ()) or ())
    return out


def resolve_coefficients(ctx: RunContext) -> RunContext:
    """The context with the case's coefficients resolved (a new object; ``ctx`` is unchanged)."""
    if ctx.hydro is not None:
        return ctx
    case = ctx.case
    cls = plugins.lookup("coefficients", case.run.coefficients)
    return attrs.evolve(ctx, hydro=cls(case.coefficient_options).compute(ctx))


def prepare(case: Case, waves=None, *, forces: Iterable[str] | None = None,
            coefficients: bool | None = None) -> RunContext:
    """The solved case of ``case`` (before any force model).

    ``forces``: the models the run will use (default: the case's), whose ``needs`` decide
    whether the coefficients are resolved; ``coefficients`` forces that decision (True for
    the frequency-domain commands).
    """
    cond = condition_of(case)
    ld = case.loading
    inertia = cond.mass * np.array([ld.rxx, ld.ryy, ld.rzz]) ** 2
    restoring = hydrostatic_stiffness(cond.mesh, cond.mass, case.environment, cond.equilibrium)
    ctx = RunContext(
        case=case, hull=case.hull, mesh=cond.mesh, env=case.environment,
        waves=waves if waves is not None else build_waves(case),
        mass=cond.mass, vcg=cond.vcg, lcg=cond.lcg, inertia=inertia,
        equilibrium=cond.equilibrium, particulars=cond.particulars, restoring=restoring,
        speed=case.speed, heading=case.heading, dt=case.run.dt, duration=case.run.duration,
    )
    if coefficients is None:
        names = case.run.forces if forces is None else forces
        linear_start = case.initial.linear and ctx.waves is not None and not ctx.waves.is_calm
        coefficients = "coefficients" in needs_of(names) or linear_start
    return resolve_coefficients(ctx) if coefficients else ctx
