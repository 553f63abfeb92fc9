"""The compiled pressure-integration kernel against the numpy reference implementation.

Reference: ``seakeep.hydrostatics.pressure_loads(kernel="numpy")`` (today's vectorised numpy
path, itself checked against closed forms in test_froude_krylov.py and test_hydrostatics.py).
Both integrate the same pressure over the same clipped triangles; only the order of the
floating-point sums and the cos/exp implementations differ, so they must agree to round-off:
1e-12 relative (vector norms; moments relative to the larger of |M| and |F| x 1 m) on force
and moment, for calm water, a regular wave, a wave
group of two close components and a 200-component JONSWAP sea, in heeled, trimmed and
deck-edge-immersed poses.
"""

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from seakeep.case import apply_overrides, case_from_dict, load_case
from seakeep.environment import Environment
from seakeep.frames import rotation_matrix
from seakeep.hull.mesh import build_mesh
from seakeep.hydrostatics import pressure_loads
from seakeep.jit import cache_dir, kernel_choice
from seakeep.schema import CaseError
from seakeep.simulation import simulate
from seakeep.waves import WaveField
from seakeep.waves.models import SpectrumWaves

ROOT = Path(__file__).resolve().parents[1]
RTOL = 1e-12
ENV = Environment()


@pytest.fixture(scope="module")
def container():
    """The SAFEDOR A-1 stand-in hull (cases/safedor/T04.toml): a flared container ship, 150 m,
    depth 13.5 m, CG 10.2 m above the keel (GM 1.38 m), so the CG is ~1.7 m above the water."""
    case = load_case(ROOT / "cases" / "safedor" / "T04.toml")
    mesh = build_mesh(case.hull, (case.loading.lcg, 0.0, 10.2))
    return mesh, 10.2 - 8.5


def _seas(depth=math.inf):
    g = ENV.g
    jonswap = SpectrumWaves.build({"hs": 5.0, "tp": 10.63, "gamma": 3.3, "n_components": 200,
                                   "seed": 7}, Environment(depth=depth), 1800.0)
    return {
        "calm": None,
        "regular": WaveField.from_frequencies([1.8], [2 * math.pi / 10.63], [0.4], depth, g),
        "group": WaveField.from_frequencies([1.5, 1.2], [0.59, 0.62], [0.0, 2.0], depth, g),
        "jonswap-200": jonswap,
    }


SEAS = _seas()
# (heave from the calm CG height m, heel deg, trim deg, yaw deg); the container's deck edge is
# ~5 m above the water amidships: a 25 deg heel (13.6 m x sin 25 = 5.7 m) immerses it, more so
# 35 deg with 1.5 m sinkage
POSES = {
    "upright": (0.0, 0.0, 0.0, 0.0),
    "heeled": (0.3, 15.0, 0.0, 0.0),
    "trimmed": (-0.5, 0.0, 2.0, 0.0),
    "deck-edge": (-1.5, 35.0, -1.0, 0.0),
    "oblique": (0.2, -25.0, 1.0, 30.0),
}


def _compare(mesh, z_cg, pose, waves, t, stretching=False, env=ENV):
    dz, heel, trim, yaw = pose
    R = rotation_matrix(math.radians(heel), math.radians(trim), math.radians(yaw))
    pos = np.array([12.0, -3.0, z_cg + dz])
    f0, m0 = pressure_loads(mesh, pos, R, env, waves, t, stretching, kernel="numpy")
    f1, m1 = pressure_loads(mesh, pos, R, env, waves, t, stretching, kernel="numba")
    # a moment that nearly cancels (the pitch moment near the equilibrium trim) has no
    # meaningful relative error: its scale is the larger of |M| and |F| x 1 m
    m_scale = max(np.linalg.norm(m0), np.linalg.norm(f0) * 1.0)
    return (np.linalg.norm(f1 - f0) / np.linalg.norm(f0), np.linalg.norm(m1 - m0) / m_scale, f0)


@pytest.mark.parametrize("sea", list(SEAS))
@pytest.mark.parametrize("pose", list(POSES))
def test_kernel_matches_reference(container, sea, pose):
    mesh, z_cg = container
    for t in (0.0, 1234.5):
        df, dm, f0 = _compare(mesh, z_cg, POSES[pose], SEAS[sea], t)
        assert df < RTOL and dm < RTOL, (sea, pose, t, df, dm)
        # a real load: the hull floats (the comparison is not of two zeros)
        assert abs(f0[2]) > 1e7


def test_deck_edge_pose_cuts_the_deck(container):
    """The deck-edge pose really wets deck triangles (so the cut-triangle pass is tested on
    them): some vertices at the deck height are below the surface."""
    mesh, z_cg = container
    dz, heel, trim, yaw = POSES["deck-edge"]
    R = rotation_matrix(math.radians(heel), math.radians(trim), math.radians(yaw))
    Z = (mesh.vertices @ R.T)[:, 2] + z_cg + dz
    deck = mesh.vertices[:, 2] > mesh.vertices[:, 2].max() - 1e-6
    assert np.any(Z[deck] < 0) and np.any(Z[deck] > 0)


@pytest.mark.parametrize("sea", ["regular", "jonswap-200"])
def test_kernel_finite_depth_and_stretching(container, sea):
    """Finite depth (30 m: the cosh profile, below the hull's 8.5 m draught) and Wheeler
    stretching take their own branches of the kernel; same 1e-12 agreement."""
    mesh, z_cg = container
    env = Environment(depth=30.0)
    waves = _seas(30.0)[sea]
    for stretching in (False, True):
        for pose in ("heeled", "deck-edge"):
            df, dm, _ = _compare(mesh, z_cg, POSES[pose], waves, 321.0, stretching, env)
            assert df < RTOL and dm < RTOL, (pose, stretching, df, dm)
    deep = _seas()[sea]
    df, dm, _ = _compare(mesh, z_cg, POSES["heeled"], deep, 321.0, True)
    assert df < RTOL and dm < RTOL


def test_kernel_short_waves_clip_the_exponent(container):
    """exp(k Z) is clipped at k Z = 40 (as in WaveField). The kernel leaves the clipping out
    when it can change nothing (k Z <= 40 on the whole hull, from the hull's extent); a
    4 rad/m component (1 s, 1.6 m wave length) on the 35 deg heeled hull, its deck edge
    ~11 m above the water, makes it necessary: that branch agrees with the reference too."""
    import seakeep.pressure_kernel as pk

    mesh, z_cg = container
    k_short = 4.0
    waves = WaveField.from_frequencies([1.0, 0.01], [0.6, math.sqrt(ENV.g * k_short)],
                                       [0.0, 1.0], math.inf, ENV.g)
    _, _, pts = _earth(mesh, POSES["deck-edge"], z_cg)
    assert k_short * pts[:, 2].max() > pk._EXP_CAP  # the clipping acts on some vertices
    df, dm, _ = _compare(mesh, z_cg, POSES["deck-edge"], waves, 10.0)
    assert df < RTOL and dm < RTOL, (df, dm)


def test_kernel_below_sea_bed_is_an_error(container):
    mesh, z_cg = container
    env = Environment(depth=5.0)
    waves = WaveField.from_frequencies([1.0], [0.6], [0.0], 5.0, ENV.g)
    with pytest.raises(ValueError, match="below the sea bed"):
        pressure_loads(mesh, (0.0, 0.0, z_cg), np.eye(3), env, waves, 0.0, kernel="numba")


ULP1 = 2.0**-52  # one unit in the last place of 1


def _apply(f):
    from seakeep.pressure_kernel import nb

    @nb.njit
    def apply(x):
        out = np.empty_like(x)
        for i in range(x.size):
            out[i] = f(x[i])
        return out

    return apply


def test_polynomial_cos():
    """The kernel's cos (one Cody-Waite reduction by pi and one even minimax polynomial, not
    the library's) against the C library's via numpy, which reduces exactly: within 2 units in
    the last place of 1, absolute (measured 1.4), over the phases ``k X + omega t + eps`` the
    kernel is called with, unreduced: |theta| up to 1e5 rad (X ~ 50 km after 3 h at 9 knots,
    k up to 2 rad/m), and at the worst points, next to odd multiples of pi/2 (|r| = pi/2, where
    the polynomial's terms cancel most)."""
    from seakeep.pressure_kernel import cos_poly

    cos = _apply(cos_poly)
    rng = np.random.default_rng(3)
    edges = np.arange(-60000, 60001) * (math.pi / 2)
    x = np.concatenate([rng.uniform(-math.pi, math.pi, 300_000),
                        rng.uniform(-1e5, 1e5, 300_000),
                        edges + rng.uniform(-1e-9, 1e-9, edges.size),
                        np.array([-math.pi, -math.pi / 2, 0.0, math.pi / 4, math.pi / 2, math.pi,
                                  1e5, -1e5, 2.0**20 * math.pi])])
    err = np.abs(cos(x) - np.cos(x))
    assert err.max() <= 2 * ULP1, err.max() / ULP1
    # the reduction keeps the rounding small on average too (no drift with the phase)
    assert np.sqrt(np.mean(err**2)) < 0.5 * ULP1


def test_polynomial_exp():
    """The kernel's exp (reduction by ln 2, degree-11 minimax polynomial, 2^n added to the
    exponent bits) against the C library's via numpy: within 2 ulp relative (measured 1) over
    the clipped arguments [ln 1e-300, 40] and the range k Z of a hull (|k Z| < 10)."""
    from seakeep.pressure_kernel import exp_poly

    exp = _apply(exp_poly)
    rng = np.random.default_rng(4)
    x = np.concatenate([rng.uniform(math.log(1e-300), 40.0, 300_000),
                        rng.uniform(-10.0, 3.0, 300_000),
                        (np.arange(-997, 58) + 0.5) * math.log(2.0),  # reduction edges
                        np.array([0.0, 1.0, -1.0, 40.0, math.log(1e-300)])])
    rel = np.abs(exp(x) / np.exp(x) - 1.0)
    assert rel.max() <= 2 * ULP1, rel.max() / ULP1


def _earth(mesh, pose, z_cg):
    dz, heel, trim, yaw = pose
    R = rotation_matrix(math.radians(heel), math.radians(trim), math.radians(yaw))
    pos = np.array([12.0, -3.0, z_cg + dz])
    return R, pos, mesh.vertices @ R.T + pos


@pytest.mark.parametrize("pose", list(POSES))
def test_dry_skip_is_exact(container, pose):
    """Many components: the kernel first proves vertices dry (a Taylor bound on the elevation
    over each group of nearby x) and leaves out those in no cut triangle. Proven, not guessed:
    the loads are bit for bit those of the kernel evaluating every vertex, for deep and finite
    depth, with and without stretching; every vertex left out is dry in the numpy reference
    too, with all its triangles; and the skip is not idle (the container's topsides above the
    crests, a quarter of the hull or more, are left out)."""
    import seakeep.pressure_kernel as pk

    mesh, z_cg = container
    R, pos, pts = _earth(mesh, POSES[pose], z_cg)
    deep30 = _seas(30.0)["jonswap-200"]
    for waves, env, stretching in ((SEAS["jonswap-200"], ENV, False),
                                   (SEAS["jonswap-200"], ENV, True),
                                   (deep30, Environment(depth=30.0), False)):
        for t in (0.0, 1234.5):
            a = pk.pressure_loads_compiled(mesh, pos, R, env, waves, t, stretching)
            b = pk.pressure_loads_compiled(mesh, pos, R, env, waves, t, stretching,
                                           dry_skip=False)
            np.testing.assert_array_equal(a, b)
    waves = SEAS["jonswap-200"]
    W = waves.packed
    nv = len(mesh.vertices)
    for t in (0.0, 345.6, 1234.5):
        off = np.remainder(W[:, 4] * t + W[:, 5], 2 * math.pi)
        need = np.empty(nv, np.uint8)
        n = pk._dry_skip(np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 2]),
                         mesh.packed_triangles, W, off, mesh.packed_vertex_order,
                         mesh.packed_group_start, need)
        assert n == need.sum() and n < 0.75 * nv, (n, nv)
        zeta = waves.elevation(pts[:, 0], t)
        dry = zeta < pts[:, 2]
        left_out = need == 0
        assert np.all(dry[left_out])
        assert np.all(dry[mesh.triangles[left_out[mesh.triangles].any(axis=1)]])


def test_dry_skip_random_poses(container):
    """The bound holds in steep short seas and large motions too: 40 random poses and times
    (heel to 40 deg, trim to 6 deg, yaw to 90 deg, heave +-3 m) in a 60-component sea of
    periods 3-8 s; loads with and without the skip are bit for bit equal."""
    import seakeep.pressure_kernel as pk

    mesh, z_cg = container
    rng = np.random.default_rng(11)
    n = 60
    waves = WaveField.from_frequencies(rng.uniform(0.05, 0.6, n),
                                       2 * math.pi / rng.uniform(3.0, 8.0, n),
                                       rng.uniform(0, 2 * math.pi, n))
    for _ in range(40):
        pose = (rng.uniform(-3, 3), rng.uniform(-40, 40), rng.uniform(-6, 6),
                rng.uniform(-90, 90))
        R, pos, _ = _earth(mesh, pose, z_cg)
        t = rng.uniform(0, 1e4)
        a = pk.pressure_loads_compiled(mesh, pos, R, ENV, waves, t)
        b = pk.pressure_loads_compiled(mesh, pos, R, ENV, waves, t, dry_skip=False)
        np.testing.assert_array_equal(a, b)


def test_x_groups(container):
    """The groups of nearby x the skip bounds the elevation over: sorted, each within 0.5 m of
    x, all vertices once; the sectional container (41 stations) gives one group a station."""
    from seakeep.hull.mesh import x_groups

    mesh, _ = container
    order, start = mesh.packed_vertex_order, mesh.packed_group_start
    x = mesh.vertices[:, 0]
    assert sorted(order) == list(range(len(x))) and start[0] == 0 and start[-1] == len(x)
    for g in range(len(start) - 1):
        xg = x[order[start[g]:start[g + 1]]]
        assert xg.size and xg.max() - xg.min() <= 0.5
    assert len(start) - 1 == np.unique(x).size == 41
    o, s = x_groups(np.array([0.0, 2.0, 0.1, 0.7, 0.2]))
    assert o.tolist() == [0, 2, 4, 3, 1] and s.tolist() == [0, 3, 4, 5]


def _box_run(box_case, kernel, waves):
    data = apply_overrides(box_case.data, [
        ("waves", waves), ("run.forces", ["fk"]), ("run.duration", 20.0),
        ("condition.heading", 150.0), ("forces.fk.kernel", kernel)])
    return simulate(case_from_dict(data, path=box_case.path))


def test_fk_model_kernel_option(box_case):
    """Free motions of the box under ``fk`` alone with ``kernel = "numba"`` and ``"numpy"``:
    the same forces and motions at round-off after 20 s (80 steps; 1e-10 relative leaves room
    for the growth of round-off through the integration)."""
    waves = {"kind": "components", "components": [{"height": 0.6, "period": 5.0},
                                                  {"height": 0.4, "period": 5.3, "phase": 40.0}]}
    a = _box_run(box_case, "numba", waves)
    b = _box_run(box_case, "numpy", waves)
    assert a.status == b.status == "completed"
    # the two runs really took the two paths
    assert a.models[0]._compiled and not b.models[0]._compiled
    scale = np.abs(b.forces).max(axis=(0, 2))
    assert np.all(np.abs(a.forces - b.forces).max(axis=(0, 2)) <= 1e-10 * scale)
    assert np.abs(a.motion - b.motion).max() <= 1e-10 * np.abs(b.motion).max()
    assert np.abs(b.motion[:, 1]).max() > 1e-3  # it rolls: the comparison is not trivial


def test_kernel_option_validated(box_case):
    data = apply_overrides(box_case.data, [("forces.fk.kernel", "fortran")])
    with pytest.raises(CaseError, match=r"forces\.fk\.kernel.*numba, numpy"):
        case_from_dict(data, path=box_case.path)


def test_kernel_choice_environment(monkeypatch):
    monkeypatch.delenv("SEAKEEP_KERNEL", raising=False)
    assert kernel_choice() == "numba"
    monkeypatch.setenv("SEAKEEP_KERNEL", "numpy")
    assert kernel_choice() == "numpy"
    assert kernel_choice("numba") == "numba"  # a case-file choice wins
    monkeypatch.setenv("SEAKEEP_KERNEL", "cuda")
    with pytest.raises(ValueError, match="SEAKEEP_KERNEL='cuda'"):
        kernel_choice()


def test_cache_dir_fallback(tmp_path, monkeypatch):
    """Read-only install: the package's __pycache__ cannot be written, so compiled kernels are
    cached under the user cache directory; an explicit NUMBA_CACHE_DIR is left to numba."""
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    pkg = tmp_path / "site-packages" / "seakeep"

    def writable(p):
        return not str(p).startswith(str(pkg))

    assert cache_dir(pkg, writable) == tmp_path / "cache" / "seakeep" / "numba"
    assert cache_dir(pkg, lambda p: True) is None  # writable package: numba's own default
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "mine"))
    assert cache_dir(pkg, writable) is None


@pytest.mark.slow
def test_compiled_kernel_is_cached_on_disk(tmp_path):
    """A fresh process compiles the kernel and writes it to the cache; the next process loads
    it from there instead of compiling (jit.compile_report says which)."""
    code = ("import numpy as np; from seakeep.environment import Environment;"
            "from seakeep.hull.mesh import build_mesh; from seakeep.hydrostatics import "
            "pressure_loads; from seakeep.jit import compile_report;"
            "import sys; sys.path.insert(0, sys.argv[1]); from conftest import make_box_hull;"
            "m = build_mesh(make_box_hull(), (20.0, 0.0, 2.0));"
            "pressure_loads(m, (0, 0, 0.5), np.eye(3), Environment(), kernel='numba');"
            "print(compile_report()['pressure_loads']['source'])")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    env.pop("SEAKEEP_KERNEL", None)
    runs = [subprocess.run([sys.executable, "-c", code, str(ROOT / "tests")], env=env,
                           capture_output=True, text=True, timeout=300) for _ in range(2)]
    for r in runs:
        assert r.returncode == 0, r.stderr
    assert [r.stdout.strip() for r in runs] == ["compiled", "cache"]
    assert list(tmp_path.rglob("*.nbi"))  # numba's cache index files


class _ForeignWaves:
    """A third-party wave model: the WaveField interface, but not a WaveField."""

    def __init__(self, field):
        self._f = field
        self.is_calm = field.is_calm

    def elevation_and_pressure(self, *args, **kwargs):
        return self._f.elevation_and_pressure(*args, **kwargs)


def test_foreign_wave_model_takes_the_reference_path(container, monkeypatch):
    """A wave object that is not a WaveField cannot go through the compiled kernel (it packs
    WaveField's components): pressure_loads then runs the numpy path and gives its result
    exactly; a WaveField goes through the kernel (which is made to fail here to prove it)."""
    import seakeep.pressure_kernel as pk

    mesh, z_cg = container
    waves = SEAS["group"]
    R = rotation_matrix(0.2, 0.01, 0.0)
    pos = (0.0, 0.0, z_cg)
    ref = pressure_loads(mesh, pos, R, ENV, waves, 5.0, kernel="numpy")

    def fail(*a, **k):
        raise AssertionError("compiled kernel called")

    monkeypatch.setattr(pk, "pressure_loads_compiled", fail)
    got = pressure_loads(mesh, pos, R, ENV, _ForeignWaves(waves), 5.0, kernel="numba")
    np.testing.assert_array_equal(got[0], ref[0])
    np.testing.assert_array_equal(got[1], ref[1])
    with pytest.raises(AssertionError, match="compiled kernel called"):
        pressure_loads(mesh, pos, R, ENV, waves, 5.0, kernel="numba")
