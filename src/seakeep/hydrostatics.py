"""Pressure integration over the instantaneous wetted hull; equilibrium, stability, GZ.

Thesis section 4.1 and docs/theory.md §3. The hull is the closed triangle mesh of
:mod:`seakeep.hull.mesh`. At every evaluation every vertex is placed in the earth frame, the
height below the (wave) surface ``h = zeta(X) - Z`` and the pressure
``p = -rho g Z + p_FK(X, Z, t)`` are evaluated at the vertices, and each triangle is clipped
where ``h`` changes sign by linear interpolation along its edges (the thesis inserts the
waterline points the same way, eq 4.1.3). Pressure is taken linear over each (sub-)triangle,
so the force is ``-p_mean n A`` and the moment uses the exact first moment of a linear load
(the trapezoidal-load centre of eq 4.1.5 is its 1-D version). Everything is vectorised over
triangles; only the few triangles cut by the surface get extra work.
"""

from __future__ import annotations

import math

import attrs
import numpy as np

from .environment import Environment
from .frames import rotation_matrix
from .hull.mesh import HullMesh
from .jit import kernel_choice

__all__ = [
    "clip_wetted",
    "pressure_loads",
    "place_vertices",
    "Equilibrium",
    "solve_equilibrium",
    "hydrostatic_particulars",
    "gz_curve",
    "wetted_volume",
]

_ROT = np.array([[0, 1, 2], [1, 2, 0], [2, 0, 1]])


def clip_wetted(tri_xyz: np.ndarray, h: np.ndarray, fields: np.ndarray):
    """Wetted part of every triangle: the part where ``h > 0``.

    Parameters
    ----------
    tri_xyz : ndarray (n, 3, 3)
        triangle vertices (any frame).
    h : ndarray (n, 3)
        height of each vertex below the free surface (positive = wet).
    fields : ndarray (n, 3, m)
        vertex values to interpolate linearly onto the cut points (e.g. the pressure).

    Returns
    -------
    xyz : ndarray (k, 3, 3), values : ndarray (k, 3, m)
        the wetted sub-triangles with the orientation of their parent triangle.
    """
    wet = h > 0
    nw = wet.sum(axis=1)
    full = nw == 3
    out_xyz = [tri_xyz[full]]
    out_val = [fields[full]]
    for n_wet in (1, 2):
        sel = np.nonzero(nw == n_wet)[0]
        if not len(sel):
            continue
        w = wet[sel]
        # rotate cyclically (keeps the orientation) so the odd vertex is first
        odd = np.argmax(w if n_wet == 1 else ~w, axis=1)
        order = _ROT[odd]
        P = np.take_along_axis(tri_xyz[sel], order[:, :, None], axis=1)
        H = np.take_along_axis(h[sel], order, axis=1)
        F = np.take_along_axis(fields[sel], order[:, :, None], axis=1)
        s1 = (H[:, 0] / (H[:, 0] - H[:, 1]))[:, None]
        s2 = (H[:, 0] / (H[:, 0] - H[:, 2]))[:, None]
        P01 = P[:, 0] + s1 * (P[:, 1] - P[:, 0])
        P02 = P[:, 0] + s2 * (P[:, 2] - P[:, 0])
        F01 = F[:, 0] + s1 * (F[:, 1] - F[:, 0])
        F02 = F[:, 0] + s2 * (F[:, 2] - F[:, 0])
        if n_wet == 1:  # the wet corner
            out_xyz.append(np.stack([P[:, 0], P01, P02], axis=1))
            out_val.append(np.stack([F[:, 0], F01, F02], axis=1))
        else:  # the wet quadrilateral P01, P1, P2, P02 as two triangles
            out_xyz.append(np.stack([P01, P[:, 1], P[:, 2]], axis=1))
            out_val.append(np.stack([F01, F[:, 1], F[:, 2]], axis=1))
            out_xyz.append(np.stack([P01, P[:, 2], P02], axis=1))
            out_val.append(np.stack([F01, F[:, 2], F02], axis=1))
    return np.concatenate(out_xyz), np.concatenate(out_val)


def _vector_area(xyz: np.ndarray) -> np.ndarray:
    return 0.5 * np.cross(xyz[:, 1] - xyz[:, 0], xyz[:, 2] - xyz[:, 0])


def _linear_first_moment(xyz: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``(1/|A|) int p r dA`` over each triangle for p and r linear (exact)."""
    return (p.sum(1)[:, None] * xyz.sum(1) + np.einsum("ij,ijk->ik", p, xyz)) / 12.0


def place_vertices(mesh: HullMesh, position, angles) -> np.ndarray:
    """Vertices in the earth frame for a CG at ``position`` and Euler ``angles`` (roll, pitch, yaw)."""
    R = rotation_matrix(*angles)
    return mesh.vertices @ R.T + np.asarray(position, float)


def pressure_loads(mesh: HullMesh, position, rotation, env: Environment, waves=None, t=0.0,
                   stretching: bool = False, points: np.ndarray | None = None,
                   kernel: str | None = None):
    """Force and moment (about the CG) of the total pressure on the wetted hull, earth frame.

    Thesis eq 4.1.1-4.1.6. The CG is at ``position`` (earth frame) and the body-to-earth
    rotation is ``rotation``; ``points`` (the mesh vertices in the earth frame) may be passed
    when already computed. Gravity is not included. With ``waves=None`` (or calm waves) the
    pressure is hydrostatic and the surface is Z = 0.

    ``kernel`` chooses the implementation (:func:`seakeep.jit.kernel_choice`): ``"numba"``
    (default) runs the compiled kernel of :mod:`seakeep.pressure_kernel` for a
    :class:`~seakeep.waves.field.WaveField` (any other wave object takes the numpy path);
    ``"numpy"`` is the reference implementation below, which the tests compare it to. The
    compiled path places the vertices itself and ignores ``points``.

    The integration runs in the body frame: for a triangle fully under water the load is linear
    in its vertex pressures with constant body-frame weights (precomputed on the mesh), so the
    bulk of the hull costs a few matrix-vector products; only the triangles cut by the surface
    are clipped.

    Returns
    -------
    force : ndarray (3,), N ; moment : ndarray (3,), N m
    """
    R = np.asarray(rotation, float)
    from .pressure_kernel import compiles

    if kernel_choice(kernel) == "numba" and compiles(waves):
        from .pressure_kernel import pressure_loads_compiled

        fm = pressure_loads_compiled(mesh, position, R, env, waves, t, stretching)
        return fm[:3], fm[3:]
    if points is None:
        points = mesh.vertices @ R.T + np.asarray(position, float)
    Z = points[:, 2]
    if waves is None or waves.is_calm:
        h = -Z
        p = -env.rho * env.g * Z
    else:
        if getattr(waves, "direction", None) is None:
            zeta, p_fk = waves.elevation_and_pressure(points[:, 0], Z, t, env.rho, stretching)
        else:  # short-crested: each component has its own direction in the XY plane
            zeta, p_fk = waves.elevation_and_pressure(points[:, 0], Z, t, env.rho, stretching,
                                                      Y=points[:, 1])
        h = zeta - Z
        p = -env.rho * env.g * Z + p_fk
    # Every triangle's load is linear in its vertex pressures, so with the pressure set to zero
    # at dry vertices the whole hull costs two products with precomputed per-vertex weights.
    # That is exact for triangles fully under water and zero for dry ones; the few triangles
    # cut by the surface have that naive part replaced by their exact clipped load.
    wet = h > 0
    p_wet = np.where(wet, p, 0.0)
    force = -(p_wet @ mesh.vertex_force)
    moment = -(p_wet @ mesh.vertex_moment)
    tri = mesh.triangles
    nwet = wet[tri] @ _ONES3
    cut = np.nonzero((nwet > 0) & (nwet < 3))[0]
    if len(cut):
        f_cut, m_cut = _cut_corrections(mesh, cut, h, p, p_wet, nwet[cut])
        force = force + f_cut
        moment = moment + m_cut
    return R @ force, R @ moment


_ONES3 = np.ones(3)
_IDX3 = np.arange(3.0)


def _cross(a, b):
    """Row-wise cross product of (n, 3) arrays (np.cross is slow for small n)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _cut_corrections(mesh: HullMesh, cut, h, p, p_wet, nwet):
    """Exact-minus-naive loads of the triangles cut by the surface (few per evaluation).

    The vertices are rotated cyclically (orientation kept) so that the odd one (the only wet
    vertex, or the only dry one) comes first; the surface cuts its two edges. The corner
    triangle at the odd vertex is the wet part (one wet vertex) or, subtracted from the whole
    triangle, leaves the wet quadrilateral (two wet vertices). Whole-triangle loads use the
    mesh's precomputed constants; only the corner triangles are built here.
    """
    tc = mesh.triangles[cut]
    one = nwet == 1
    sign = np.where(one, 1.0, -1.0)
    pw = p_wet[tc]
    # whole-triangle part: minus the naive load (one wet vertex), or the dry vertex's share of
    # the full-pressure load (two wet vertices)
    r = np.where(one[:, None], -pw, p[tc] - pw)
    rs = r @ _ONES3
    mv = mesh.moment_vertex_flat.reshape(-1, 3, 3)[cut]
    force = -(rs @ mesh.area_vectors[cut]) / 3.0
    moment = -(rs @ mesh.moment_sum[cut] + np.einsum("ti,tik->k", r, mv)) / 12.0
    # corner triangles
    H = h[tc]
    w = (H > 0).astype(float)
    odd = np.where(one, w @ _IDX3, (1.0 - w) @ _IDX3).astype(np.intp)
    order = tc[np.arange(len(tc))[:, None], _ROT[odd]]
    V, Hr, P = mesh.vertices[order], h[order], p[order]
    s1 = Hr[:, 0] / (Hr[:, 0] - Hr[:, 1])
    s2 = Hr[:, 0] / (Hr[:, 0] - Hr[:, 2])
    V0 = V[:, 0]
    V01 = V0 + s1[:, None] * (V[:, 1] - V0)
    V02 = V0 + s2[:, None] * (V[:, 2] - V0)
    P0 = P[:, 0] * sign
    P01 = (P[:, 0] + s1 * (P[:, 1] - P[:, 0])) * sign
    P02 = (P[:, 0] + s2 * (P[:, 2] - P[:, 0])) * sign
    nA = 0.5 * _cross(V01 - V0, V02 - V0)
    ps = P0 + P01 + P02
    force = force - (ps @ nA) / 3.0
    first = (ps[:, None] * (V0 + V01 + V02) + P0[:, None] * V0 + P01[:, None] * V01
             + P02[:, None] * V02)
    moment = moment - (np.ones(len(nA)) @ _cross(first, nA)) / 12.0
    return force, moment


# ---------------------------------------------------------------------- calm-water stability


def _wetted_integrals(mesh: HullMesh, position, angles):
    """Volume, centre of buoyancy and waterplane properties in calm water (earth frame).

    Divergence theorem on the wetted surface closed by the waterplane Z = 0, whose own
    contributions vanish for integrands carrying a factor Z.
    """
    pts = place_vertices(mesh, position, angles)
    hv = -pts[:, 2][mesh.triangles]
    xyz, _ = clip_wetted(pts[mesh.triangles], hv, np.zeros(hv.shape + (1,)))
    nz = _vector_area(xyz)[:, 2]
    X, Y, Z = xyz[..., 0], xyz[..., 1], xyz[..., 2]

    def quad(f, g):  # sum over triangles of int f g n_z dA, f and g linear
        return float(np.sum(nz * (f.sum(1) * g.sum(1) + (f * g).sum(1)) / 12.0))

    def lin(f):
        return float(np.sum(nz * f.mean(axis=1)))

    vol = lin(Z)
    awp = -float(nz.sum())
    return {
        "volume": vol,
        "centre": np.array([quad(X, Z), quad(Y, Z), 0.5 * quad(Z, Z)]) / vol if vol > 0 else np.zeros(3),
        "awp": awp,
        "xf": -lin(X) / awp if awp > 0 else 0.0,
        "yf": -lin(Y) / awp if awp > 0 else 0.0,
        "iyy_origin": -quad(Y, Y),
        "ixx_origin": -quad(X, X),
    }


def wetted_volume(mesh: HullMesh, position, angles) -> float:
    """Displaced volume (m^3) in calm water for a CG at ``position`` and Euler ``angles``."""
    return _wetted_integrals(mesh, position, angles)["volume"]


@attrs.frozen
class Equilibrium:
    """Calm-water floating position of the CG.

    ``z_cg`` is the height of the CG above the calm water plane (m), ``heel`` and ``trim``
    the roll and pitch angles (rad, pitch positive bow down).
    """

    z_cg: float
    heel: float
    trim: float


def solve_equilibrium(mesh: HullMesh, mass: float, env: Environment, heel: float = 0.0,
                      z_guess: float | None = None, trim_guess: float = 0.0,
                      free_trim: bool = True) -> Equilibrium:
    """Heave and trim that balance weight and buoyancy at a fixed heel (thesis section 4.1).

    Raises ValueError when the hull cannot float the mass (it would sink) or the solver fails.
    """
    from scipy import optimize  # here: 0.4 s to import, and a cached set-up never solves

    weight = mass * env.g
    zmin, zmax = mesh.vertices[:, 2].min(), mesh.vertices[:, 2].max()
    span = zmax - zmin

    def heave_residual(z, trim):
        f, _ = pressure_loads(mesh, (0, 0, z), rotation_matrix(heel, trim), env)
        return f[2] - weight

    if z_guess is None:
        lo, hi = -zmax - 2 * span, -zmin + 1e-9
        if heave_residual(lo, trim_guess) < 0:
            raise ValueError(f"the hull cannot carry a mass of {mass:.6g} kg: fully submerged it "
                             f"displaces less")
        z_guess = optimize.brentq(lambda z: heave_residual(z, trim_guess), lo, hi, xtol=1e-10 * span)
    if not free_trim:
        z = optimize.brentq(lambda z: heave_residual(z, trim_guess), z_guess - span, z_guess + span,
                            xtol=1e-12 * span)
        return Equilibrium(float(z), float(heel), float(trim_guess))

    L = np.ptp(mesh.vertices[:, 0])

    def residual(v):
        z, trim = z_guess + (v[0] - 1.0) * L, v[1] - 1.0
        f, m = pressure_loads(mesh, (0, 0, z), rotation_matrix(heel, trim), env)
        return [(f[2] - weight) / weight, m[1] / (weight * L)]

    # unknowns scaled to order one, so that the solver's finite-difference steps are sensible
    sol = optimize.root(residual, [1.0, 1.0 + trim_guess], method="hybr", tol=1e-13)
    if np.max(np.abs(residual(sol.x))) > 1e-9:
        raise ValueError(f"no floating equilibrium found at heel {math.degrees(heel):.1f} deg "
                         f"({sol.message})")
    return Equilibrium(float(z_guess + (sol.x[0] - 1.0) * L), float(heel), float(sol.x[1] - 1.0))


def hydrostatic_particulars(mesh: HullMesh, eq: Equilibrium, env: Environment, vcg: float,
                            lcg: float, lpp: float) -> dict:
    """Displacement, centres, waterplane, KB, BM, GM, GM_L at an equilibrium (SI).

    ``vcg`` (above keel) and ``lcg`` (from AP) place the CG, which is the mesh origin, in the
    design frame. Trim is reported in metres over ``lpp``, positive by the stern.
    """
    r = _wetted_integrals(mesh, (0, 0, eq.z_cg), (eq.heel, eq.trim, 0))
    vol = r["volume"]
    awp = r["awp"]
    it = r["iyy_origin"] - awp * r["yf"] ** 2
    il = r["ixx_origin"] - awp * r["xf"] ** 2
    z_keel_at_cg = eq.z_cg - vcg * math.cos(eq.trim)  # keel below the CG, roughly upright
    kb = r["centre"][2] - z_keel_at_cg
    bm = it / vol
    bml = il / vol
    ct, st = math.cos(eq.trim), math.sin(eq.trim)

    def draught_at(x_design):
        xb, zb = x_design - lcg, -vcg
        return -(eq.z_cg + (-st * xb + ct * zb))

    t_aft, t_fwd, t_mid = draught_at(0.0), draught_at(lpp), draught_at(lpp / 2)
    out = {
        "displacement": env.rho * vol,
        "volume": vol,
        "draught": t_mid,
        "draught_aft": t_aft,
        "draught_fwd": t_fwd,
        "trim": t_aft - t_fwd,
        "trim_angle_deg": math.degrees(eq.trim),
        "KB": kb,
        "BM": bm,
        "BM_L": bml,
        "KG": vcg,
        "GM": kb + bm - vcg,
        "GM_L": kb + bml - vcg,
        "KM": kb + bm,
        "LCB": r["centre"][0] + lcg,
        "LCF": r["xf"] + lcg,
        "waterplane_area": awp,
    }
    return {k: float(v) for k, v in out.items()}


def gz_curve(mesh: HullMesh, mass: float, env: Environment, heels, waves=None, t: float = 0.0,
             free_trim: bool = True, eq0: Equilibrium | None = None):
    """Righting arm GZ (m) at each heel (rad), heave and trim balanced at each heel.

    Positive heel is starboard down; GZ is positive when the moment rights the ship.
    With ``waves`` the pressure is that of the (frozen) wave at time ``t``.
    Returns arrays (gz, z_cg, trim).
    """
    heels = np.atleast_1d(np.asarray(heels, float))
    weight = mass * env.g
    from scipy import optimize

    L = np.ptp(mesh.vertices[:, 0])
    z = eq0.z_cg if eq0 is not None else None
    trim = eq0.trim if eq0 is not None else 0.0
    if z is None:
        e = solve_equilibrium(mesh, mass, env)
        z, trim = e.z_cg, e.trim
    out = np.empty((3, len(heels)))
    for i, phi in enumerate(heels):  # a handful of heels, each a small root solve

        def residual(v, phi=phi, z=z, trim=trim):
            zi, ti = z + (v[0] - 1.0) * L, (trim + v[1] - 1.0) if free_trim else trim
            f, m = pressure_loads(mesh, (0, 0, zi), rotation_matrix(phi, ti), env, waves, t)
            return [(f[2] - weight) / weight, (m[1] / (weight * L)) if free_trim else 0.0]

        sol = optimize.root(residual, [1.0, 1.0], method="hybr", tol=1e-13)
        zi, ti = z + (sol.x[0] - 1.0) * L, (trim + sol.x[1] - 1.0) if free_trim else trim
        if np.max(np.abs(residual(sol.x))) > 1e-8:
            raise ValueError(f"no equilibrium of heave and trim at heel {math.degrees(phi):.1f} deg")
        _, m = pressure_loads(mesh, (0, 0, zi), rotation_matrix(phi, ti), env, waves, t)
        out[:, i] = (-m[0] / weight, zi, ti)
        z, trim = zi, ti
    return out[0], out[1], out[2]
