"""The core's shape (issue 15): a frozen solved case, no import cycles, one plugin lifecycle,
options of every plugin validated by the core, unique plugin names, built-ins without
entry points, linearised damping in the RAO, content-keyed bounded caches."""

import ast
import functools
import math
from pathlib import Path

import attrs
import numpy as np
import pytest
from conftest import CASES

from seakeep import plugins
from seakeep.api import Coefficients, MotionHistory
from seakeep.cache import BoundedCache, content_key
from seakeep.case import load_case
from seakeep.context import prepare
from seakeep.forces.base import ForceModel
from seakeep.forces.ikeda import equivalent_linear_roll_damping
from seakeep.hookspecs import hookimpl
from seakeep.hydro.rao import solve_rao
from seakeep.linear import case_rao, damping_models
from seakeep.schema import CaseError
from seakeep.system import assemble, build_models

SRC = Path(__file__).resolve().parents[1] / "src"


# ------------------------------------------------------------------ the solved case


@pytest.fixture(scope="module")
def box_ctx():
    return prepare(load_case(CASES / "box-ship.toml"), coefficients=True)


def test_context_is_frozen_and_assembly_returns_a_new_one(box_ctx):
    with pytest.raises(attrs.exceptions.FrozenInstanceError):
        box_ctx.added_mass_inf = np.ones((3, 3))
    with pytest.raises(ValueError):  # its arrays are read-only too
        box_ctx.restoring[1, 1] = 0.0
    case = load_case(CASES / "box-ship.toml", [("run.forces", ["fk", "memory",
                                                               "linear-damping"])])
    models = build_models(case)
    assembled = assemble(box_ctx, models)
    assert assembled is not box_ctx
    assert np.all(box_ctx.added_mass_inf == 0.0)
    # the assembled context carries memory's A(inf), which linear-damping saw in its setup
    np.testing.assert_array_equal(assembled.added_mass_inf, models[1].added_mass())
    c44, i44 = assembled.restoring_of("roll", "roll"), assembled.total_inertia_of("roll")
    assert models[2].coef[1] == pytest.approx(2 * 0.10 * math.sqrt(c44 * i44), rel=1e-14)


def test_dof_labelled_accessors(box_ctx):
    assert box_ctx.restoring_of("roll", "roll") == box_ctx.restoring[1, 1]
    assert box_ctx.inertia_of("pitch") == box_ctx.inertia[1]
    lab = box_ctx.labelled("restoring")
    assert float(lab.sel(dof_i="heave", dof_j="heave")) == box_ctx.restoring[0, 0]
    with pytest.raises(KeyError, match="sway"):
        box_ctx.restoring_of("sway", "sway")


def test_both_coefficient_types_implement_the_protocol(box_ctx):
    from seakeep.hydro.global_coefficients import GlobalCoefficients

    hc = box_ctx.coefficients()
    gc = GlobalCoefficients.from_dataset(hc.global_at(0.0), z_cg=hc.z_cg, provider="g")
    for c in (hc, gc):
        assert isinstance(c, Coefficients)
    assert hc.has_sections and not gc.has_sections
    # the same A(inf) through both (sectional trapezoid vs the global Dataset's)
    np.testing.assert_allclose(gc.added_mass_inf, hc.added_mass_inf, rtol=1e-12, atol=1e-9)


# ------------------------------------------------------------------ imports


@functools.lru_cache(maxsize=2)  # parsed once per session, read by several tests
def _import_graph(top_level_only: bool) -> dict:
    mods = {}
    for p in SRC.rglob("*.py"):
        parts = list(p.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        mods[".".join(parts)] = p
    graph = {}
    for name, path in mods.items():
        tree = ast.parse(path.read_text())
        pkg = name if path.name == "__init__.py" else name.rpartition(".")[0]
        targets = set()
        for n in (tree.body if top_level_only else ast.walk(tree)):
            if isinstance(n, ast.Import):
                targets |= {a.name for a in n.names}
            elif isinstance(n, ast.ImportFrom):
                if n.level:
                    base = pkg.split(".")[: len(pkg.split(".")) - (n.level - 1)]
                    m = ".".join(base + ([n.module] if n.module else []))
                else:
                    m = n.module or ""
                targets.add(m)
                targets |= {f"{m}.{a.name}" for a in n.names if f"{m}.{a.name}" in mods}
        deps = set()
        for m in targets:
            parts = m.split(".")
            for i in range(1, len(parts) + 1):
                q = ".".join(parts[:i])
                # a submodule needs its own packages initialised: not a dependency
                if q in mods and q != name and not name.startswith(q + "."):
                    deps.add(q)
        graph[name] = deps
    return graph


def _cycle(graph):
    state = {}

    def visit(v, path):
        state[v] = 1
        for w in sorted(graph[v]):
            if state.get(w) == 1:
                return path + [v, w]
            if w not in state:
                found = visit(w, path + [v])
                if found:
                    return found
        state[v] = 2
        return None

    for v in sorted(graph):
        if v not in state:
            found = visit(v, [])
            if found:
                return found
    return None


@pytest.mark.parametrize("top_level_only", [True, False])
def test_no_import_cycle(top_level_only):
    """Module-level imports, and also the imports inside functions (a lazy import must not
    hide a cycle, as simulation <-> linear did): the graph of seakeep's modules is acyclic."""
    graph = _import_graph(top_level_only)
    assert len(graph) > 40
    assert _cycle(graph) is None, _cycle(graph)


def test_layers():
    """The solved case depends on no model layer; linear and stability not on the stepper."""
    g = _import_graph(False)
    assert "seakeep.simulation" not in g["seakeep.linear"] | g["seakeep.stability"]
    assert not {m for m in g["seakeep.context"] if m.startswith(("seakeep.forces",
                                                                  "seakeep.simulation",
                                                                  "seakeep.linear"))}


# ------------------------------------------------------------------ plugin registry


def test_provider_option_typo_is_an_input_error_naming_the_key():
    with pytest.raises(CaseError, match=r"coefficients\.omgea_max: unknown key"):
        load_case(CASES / "box-ship.toml", [("coefficients.omgea_max", 3.0)])


def test_provider_option_typo_exits_2():
    from typer.testing import CliRunner

    from seakeep.cli import app

    res = CliRunner().invoke(app, ["run", str(CASES / "box-ship.toml"), "--duration", "1",
                                   "--set", "coefficients.omgea_max=3"])
    assert res.exit_code == 2
    assert "coefficients.omgea_max" in res.output


class _FakeFk(ForceModel):
    name = "fk"
    description = "a third party's model with a built-in's name"


class _Replacement(ForceModel):
    name = "linear-damping"
    description = "a deliberate replacement"
    overrides = "seakeep"


class _Acme:
    def __init__(self, classes):
        self.classes = classes

    @hookimpl
    def seakeep_force_models(self):
        return self.classes


def _register(obj, package):
    plugins.reset_plugin_manager()
    pm = plugins.get_plugin_manager(entry_points=False)
    pm.register(obj, name=package)
    pm.seakeep_packages[id(obj)] = package


def test_duplicate_name_is_an_error_naming_both_packages():
    try:
        _register(_Acme([_FakeFk]), "acme-hydro")
        with pytest.raises(plugins.PluginConflict) as exc:
            plugins.registry("force")
        msg = str(exc.value)
        assert "'fk'" in msg and "seakeep" in msg and "acme-hydro" in msg
        assert "overrides" in msg
    finally:
        plugins.reset_plugin_manager()


def test_declared_override_replaces_the_builtin():
    try:
        _register(_Acme([_Replacement]), "acme-hydro")
        info = plugins.registry("force")["linear-damping"]
        assert info.cls is _Replacement and info.package == "acme-hydro"
    finally:
        plugins.reset_plugin_manager()


def test_registry_works_with_entry_points_disabled(monkeypatch):
    """A source tree without installed metadata: built-ins are registered by import."""
    def no_metadata(**kw):
        raise AssertionError("entry points must not be read")

    monkeypatch.setattr(plugins.metadata, "entry_points", no_metadata)
    monkeypatch.setenv("SEAKEEP_DISABLE_ENTRY_POINTS", "1")
    plugins.reset_plugin_manager()
    try:
        assert {"hydrostatic", "fk", "linear-damping", "memory", "diffraction", "ikeda",
                "ikeda-predict", "diffraction-rao"} <= set(plugins.registry("force"))
        assert {"box", "wigley", "offsets", "container"} <= set(plugins.registry("hull"))
        assert {"lewis", "frank"} <= set(plugins.registry("coefficients"))
        assert {"calm", "regular", "components", "spectrum"} <= set(plugins.registry("waves"))
        assert {"abm4", "rk4", "adaptive"} <= set(plugins.registry("integrator"))
        assert all(i.package == "seakeep" for i in plugins.registry("force").values())
        load_case(CASES / "box-ship.toml")
    finally:
        plugins.reset_plugin_manager()


def test_unknown_needs_is_refused():
    class Odd(ForceModel):
        name = "odd-needs"
        needs = ("telepathy",)

    try:
        _register(_Acme([Odd]), "acme-hydro")
        case = load_case(CASES / "box-ship.toml")
        with pytest.raises(ValueError, match="telepathy"):
            build_models(case, ["odd-needs"])
    finally:
        plugins.reset_plugin_manager()


# ------------------------------------------------------------------ linearised damping


def test_equivalent_linear_damping_dissipates_the_same_energy():
    """B_eq of B1 p + B2 p|p| + B3 p^3 against the energy per cycle of harmonic roll
    phi = phi_a cos(w t), by quadrature (independent of the closed form): 1e-9."""
    b1, b2, b3, w, a = 2.0e6, 5.0e7, 3.0e8, 0.6, math.radians(12.0)
    t = np.linspace(0.0, 2 * math.pi / w, 200001)
    p = -a * w * np.sin(w * t)
    moment = b1 * p + b2 * p * np.abs(p) + b3 * p**3
    energy = np.trapezoid(moment * p, t)
    linear = np.trapezoid(p * p, t)  # B_eq * int p^2 dt = energy
    assert equivalent_linear_roll_damping(b1, b2, b3, w, a) == pytest.approx(energy / linear,
                                                                             rel=1e-9)


def test_rao_of_an_ikeda_case_uses_its_equivalent_linear_damping():
    """seakeep rao on an ikeda case: the roll RAO equals the RAO solved with the potential
    damping plus B_eq(|omega_e|) = B1 + 8/(3 pi) w phi_a B2 + 3/4 w^2 phi_a^2 B3 at the
    linearisation amplitude (1e-10), and it is well below the potential-damping-only RAO at
    the roll resonance."""
    over = [("run.forces", ["fk", "memory", "ikeda"]), ("forces.ikeda.b1", 3.0e6),
            ("forces.ikeda.b2", 4.0e7), ("forces.ikeda.b3", 0.0)]
    case = load_case(CASES / "box-ship.toml", over)
    ctx = prepare(case, coefficients=True)
    omega = np.linspace(0.3, 1.2, 31)
    beam = [math.pi / 2]
    amp = math.radians(8.0)
    ds = case_rao(case, omega, beam, [0.0], ctx=ctx, amplitude={"roll": amp})
    (ikeda,) = damping_models(ctx)
    b1, b2, b3 = ikeda.b1, ikeda.b2, ikeda.b3
    assert b1 > 0 and b2 > 0

    def extra(we):
        B = np.zeros((we.size, 3, 3))
        B[:, 1, 1] = b1 + 8 / (3 * math.pi) * we * amp * b2 + 0.75 * (we * amp) ** 2 * b3
        return B

    hc = ctx.coefficients()
    ref = solve_rao(ctx.rigid_mass_matrix(), ctx.restoring, hc, hc, omega, beam, [0.0],
                    env=ctx.env, extra_damping=extra)
    np.testing.assert_allclose(ds["rao"].values, ref["rao"].values, rtol=1e-10, atol=0)
    bare = solve_rao(ctx.rigid_mass_matrix(), ctx.restoring, hc, hc, omega, beam, [0.0],
                     env=ctx.env)
    roll, roll0 = (np.abs(d["rao"].sel(dof="roll").values).max() for d in (ds, bare))
    assert roll < 0.8 * roll0


# ------------------------------------------------------------------ helpers


def test_motion_history_interpolates_linearly_and_starts_at_rest():
    h = MotionHistory(2)
    for t in (0.0, 1.0, 2.0, 3.0):  # grows past its capacity
        h.append(t, [t, 0.0, 0.0], [10.0 + t, 0.0, 0.0])
    h.append(2.5, [9.0] * 3, [9.0] * 3)  # not after the last step: ignored
    assert len(h) == 4
    u_now = np.array([3.5, 0, 0, 13.5, 0, 0])
    lags = np.array([0.0, 0.25, 1.5, 10.0])
    u = h.at(3.5, lags, u_now)
    np.testing.assert_allclose(u[:, 0], [3.5, 3.25, 2.0, 0.0])  # at rest before the run
    np.testing.assert_allclose(u[:, 3], [13.5, 13.25, 12.0, 10.0])  # initial displacement
    np.testing.assert_allclose(h.last_acceleration(), [1.0, 0.0, 0.0])


def test_content_key_and_bounded_cache(tmp_path, monkeypatch):
    a = np.arange(4.0)
    assert content_key("x", a, 1.0) == content_key("x", a.copy(), 1.0)
    assert content_key("x", a, 1.0) != content_key("x", a + 1e-12, 1.0)
    monkeypatch.setenv("SEAKEEP_CACHE", str(tmp_path))
    cache = BoundedCache("test", maxsize=2)
    calls = []
    for k in ("a", "b", "a", "c", "b"):
        cache.get(content_key(k), lambda k=k: calls.append(k) or k.upper())
    assert len(cache) == 2  # bounded
    assert calls == ["a", "b", "c"]  # "b" came back from disk after eviction
    assert len(list((tmp_path / "test").glob("*.pkl"))) == 3


@pytest.mark.slow
def test_coefficients_are_shared_by_content_not_identity():
    from seakeep.hydro import providers

    providers.CACHE.clear()
    one = prepare(load_case(CASES / "box-ship.toml"), coefficients=True).coefficients()
    two = prepare(load_case(CASES / "box-ship.toml"), coefficients=True).coefficients()
    assert two is one  # another Hull object of the same geometry hits the cache
    other = prepare(load_case(CASES / "box-ship.toml", [("loading.lcg", 20.5)]),
                    coefficients=True).coefficients()
    assert other is not one


_LAYER0 = {"seakeep.schema", "seakeep.frames", "seakeep.environment", "seakeep.cache",
           "seakeep.history", "seakeep.hookspecs", "seakeep.constants", "seakeep.units",
           "seakeep.threads", "seakeep.io.atomic", "seakeep.io.jsonout"}
_ABOVE_PHYSICS = ("seakeep.case", "seakeep.context", "seakeep.system", "seakeep.simulation",
                  "seakeep.linear", "seakeep.stability", "seakeep.results", "seakeep.sweep",
                  "seakeep.batch", "seakeep.ensemble", "seakeep.cli", "seakeep.assess",
                  "seakeep.forces")
_PHYSICS = ("seakeep.hydrostatics", "seakeep.hydro.", "seakeep.damping.", "seakeep.waves.",
            "seakeep.hull.", "seakeep.post.", "seakeep.pressure_kernel")
# built-in plugin classes that live beside their physics (layer 2, docs/architecture.md)
_PLUGIN_MODULES = {"seakeep.hydro.providers", "seakeep.hull.readers", "seakeep.waves.models",
                   "seakeep.hull.from_mesh"}


def test_foundations_and_physics_import_downwards():
    """docs/architecture.md: layer 0 imports only layer 0; the physics modules (layer 1)
    import nothing of the case, the solved case, the lifecycle, the stepper or above."""
    g = _import_graph(False)
    for m in _LAYER0:
        up = {d for d in g[m] if d not in _LAYER0 and d != "seakeep" and d != "seakeep.io"}
        assert not up, (m, up)
    physics = [m for m in g if m.startswith(_PHYSICS) and m not in _PLUGIN_MODULES]
    assert len(physics) > 30 and _LAYER0 <= set(g)
    for m in physics:
        up = {d for d in g[m] if d.startswith(_ABOVE_PHYSICS)}
        assert not up, (m, up)
