"""Linear strip-theory wave excitation (Froude-Krylov + diffraction) for heave, roll and pitch.

Per unit wave amplitude, as complex amplitudes ``F(t) = Re(F e^{i w_e t})`` in the ship frame.
Thesis section 4.3 and Appendix 2; Salvesen, Tuck & Faltinsen 1970 (STF) section 5.

Phase of the incident wave at the ship (derived once)
-----------------------------------------------------
Earth waves (docs/theory.md §2): ``zeta = a cos(k X + w t + eps)``, travelling towards -X.
The ship's mean position is ``X_s = -U t cos(mu)``, ``Y_s = -U t sin(mu)`` with yaw
``pi - mu`` (thesis eq 1.1.2), so a body point (x, y) sits at
``X = -U t cos(mu) - x cos(mu) - y sin(mu)`` and sees ::

    zeta = a cos(w_e t - k x cos(mu) - k y sin(mu) + eps),   w_e = w - k U cos(mu)

i.e. the complex elevation ``a e^{i eps} E(x, y)`` with ``E = exp(-i k (x cos mu + y sin mu))``.
Head seas (mu = 180 deg): ``E = e^{i k x}``, a crest is at ``x = -w_e t / k``: it meets the bow
first and runs aft. Beam seas mu = 90 deg: ``X = -y``, the waves travel towards +y (port), i.e.
they come **from starboard**. All phases are relative to the elevation at the CG.

Incident-wave kinematics in the body frame (z up from the calm water line, depth h)::

    p   = rho g f(z) E,          f   = cosh k(z+h) / cosh kh
    v_y = (g k / w) sin(mu) f(z) E          (horizontal, to port)
    v_z = i (g k / w) f_s(z) E,  f_s = sinh k(z+h) / cosh kh

Froude-Krylov (exact on the mean wetted contour)
------------------------------------------------
Sectional force and roll moment are line integrals of p over the mean wetted contour,
``f = int p n dl`` (n into the hull), ``m4 = int p (y n_z - (z - z_G) n_y) dl`` about the CG at
height z_G above the water line; global: ``F3 = int f3 e^{-i k x cos mu} dx``,
``F4 = int m4 ... dx``, ``F5 = -int x f3 ... dx``. The exponential decay of the pressure with
depth and its variation across the beam (the Smith effect) are thus integrated exactly over the
contour, not lumped. For a rectangle ``f3 = rho g B e^{-kT} sinc(k B sin(mu)/2)``.

Section shapes: pass contours (``contour=(y, z)``, arrays (n_x, n_points) of the mean wetted
section, any orientation, padded by repeating the last point), or let the shape be rebuilt from
(beam, draught, area) by :func:`seakeep.hydro.section_geometry.section_contours`:
``shape="lewis"`` (default) uses the Lewis form with the same B, T and area coefficient, the
same form the sectional coefficients are computed for (a section outside the Lewis range gets
the nearest valid Lewis form there, as everywhere); ``shape="box"`` the equivalent box (same
beam and area, depth ``A/B``), which is exact to first order in k (``f3 -> rho g (B - k A)``)
and exact for rectangles.

The surge force on transoms and the pitch moment of horizontal pressure forces (z x f1) are
not part of strip theory and are neglected.

Diffraction
-----------
Two sectional forms, both with the STF speed terms below (docs/theory.md §5). Default, with
the section potentials (``potentials=``): the Haskind form of the exact 2-D section solution,
``q_j = -rho oint psi_j (v . n) dl`` with the incident velocity on the contour itself
(:mod:`seakeep.hydro.haskind`, docs/theory.md §5.2). Without them, the thesis's
relative-motion form (docs/theory.md §5.1):
the incident flow across a section is replaced by its mean over the box ``|y| <= B/2``,
``-T <= z <= 0`` (thesis eq 2.1.4-2.1.5): ``v_bar = v(0) * S_y * F_bar`` with
``S_y = sinc(k B sin(mu)/2)`` and F_bar the depth mean of f or f_s. The diffraction potential
is that of the section moving with ``-v_bar``, so with the sectional momentum
``q_j = (a_jj - i b_jj / w_e) v_bar`` (a, b at ``|w_e|``) and the STF pressure operator
``(i w_e - U d/dx)`` integrated by parts (end term at the aft end only, as in STF)::

    F3_D = i w_e int q3 E dx + U q3_A E_A
    F4_D = i w_e int q4 E dx + U q4_A E_A,         q4 = (a24 - i b24/w_e) v_y_bar
    F5_D = -i w_e int x q3 E dx - U int q3 E dx - U x_A q3_A E_A

which is STF's ``F_j^D = int h_j dx + (U / i w_e) h_j^A``, ``F_5^D = -int (x + U/(i w_e)) h_3 dx
- (U/(i w_e)) x_A h_3^A`` with ``h_j = i w_e q_j``. a24 is the sway-roll coupling about the CG,
defined by ``f_2 = -a24 eta4''`` (``= f_4 / eta2''``, symmetric).

x integrals: the sectional amplitude is taken as linear between sections and multiplied by the
exact ``e^{-i k x cos mu}`` (Filon), so short waves over a coarse section spacing stay right;
for ``k -> 0`` this is the trapezoidal rule of :mod:`seakeep.hydro.strip`.
"""

from __future__ import annotations

import math

import attrs
import numpy as np
import xarray as xr

from seakeep.environment import Environment
from seakeep.hydro.haskind import haskind_momentum
from seakeep.hydro.kernels import filon_exp_integral
from seakeep.hydro.section_geometry import section_contours
from seakeep.hydro.strip import DOFS, interp_sectional, section_positions
from seakeep.schema import CaseError
from seakeep.units import to_knots
from seakeep.waves.dispersion import wave_number

__all__ = [
    "check_wave_grid",
    "encounter_frequency",
    "froude_krylov_sectional",
    "froude_krylov",
    "diffraction",
    "diffraction_on",
    "StripGeometry",
    "strip_geometry",
    "wave_excitation",
]

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)
_GAUSS_X = 0.5 * (_GAUSS_X + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


# ------------------------------------------------------------------ waves


def check_wave_grid(omega, heading, speed) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(omega, heading, speed) as 1-D float arrays, rad/s, rad, m/s; ValueError naming what is
    wrong (frequencies must be positive and finite, headings finite, speeds finite >= 0)."""
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if w.ndim != 1 or np.any(~np.isfinite(w)) or np.any(w <= 0):
        raise ValueError("omega must be a 1-D array of positive finite wave frequencies")
    mu = np.atleast_1d(np.asarray(heading, dtype=float))
    U = np.atleast_1d(np.asarray(speed, dtype=float))
    if np.any(~np.isfinite(mu)):
        raise ValueError("headings must be finite")
    if np.any(~np.isfinite(U)) or np.any(U < 0):
        raise ValueError("speeds must be finite and >= 0")
    return w, mu, U


def encounter_frequency(omega, k, heading, U) -> np.ndarray:
    """``w_e = w - k U cos(mu)`` (docs/theory.md §1.4; mu = pi head seas, 0 following)."""
    return np.asarray(omega) - np.asarray(k) * U * np.cos(heading)


def _depth_factors(k, z, depth):
    """f = cosh k(z+h)/cosh kh and f_s = sinh k(z+h)/cosh kh, overflow-safe."""
    if math.isinf(depth):
        e = np.exp(k * z)
        return e, e
    e = np.exp(k * z)
    r = np.exp(-2.0 * k * (z + depth))
    den = 1.0 + np.exp(-2.0 * k * depth)
    return e * (1.0 + r) / den, e * (1.0 - r) / den


def _depth_means(k, T, depth):
    """Means of f and f_s over z in [-T, 0] (thesis eq 2.1.4), limits kept for k T -> 0."""
    kT = k * T
    small = kT < 1e-9
    kTs = np.where(small, 1.0, kT)
    if math.isinf(depth):
        m = np.where(small, 1.0 - 0.5 * kT, -np.expm1(-kTs) / kTs)
        return m, m
    den = 1.0 + np.exp(-2.0 * k * depth)
    th = np.tanh(k * depth)
    e1 = np.exp(-kT)
    e2 = np.exp(-k * (2.0 * depth - T))
    mf = (th - (e1 - e2) / den) / kTs
    mfs = (1.0 - (e1 + e2) / den) / kTs
    mf = np.where(small, 1.0, mf)
    mfs = np.where(small, th, mfs)
    return mf, mfs


# ------------------------------------------------------------------ Froude-Krylov


def _contour_nodes(y, z):
    """Gauss nodes on every contour segment with the inward normal times the length weight."""
    Y = np.asarray(y, dtype=float)
    Z = np.asarray(z, dtype=float)
    if Y.shape != Z.shape or Y.ndim != 2 or Y.shape[1] < 2:
        raise ValueError("contour y and z must be arrays of one shape (n_x, n_points >= 2)")
    if np.any(~np.isfinite(Y)) or np.any(~np.isfinite(Z)):
        raise CaseError("section contour contains non-finite coordinates")
    scale = max(1.0, float(np.max(np.abs(Z))), float(np.max(np.abs(Y))))
    if np.any(Z > 1e-9 * scale):
        raise CaseError("section contour must be the mean wetted part (all z <= 0 relative to "
                        "the calm water line)")
    # orientation from the polygon closed along the water line (shoelace)
    Yc = np.concatenate([Y, Y[:, :1]], axis=1)
    Zc = np.concatenate([Z, Z[:, :1]], axis=1)
    signed = 0.5 * np.sum(Yc[:, :-1] * Zc[:, 1:] - Yc[:, 1:] * Zc[:, :-1], axis=1)
    orient = np.where(signed >= 0, 1.0, -1.0)  # +1: counter-clockwise, interior on the left
    dY = np.diff(Y, axis=1)
    dZ = np.diff(Z, axis=1)
    yn = Y[:, :-1, None] + dY[:, :, None] * _GAUSS_X
    zn = Z[:, :-1, None] + dZ[:, :, None] * _GAUSS_X
    # inward normal * dl for a counter-clockwise contour is (-dz, dy)
    ny = (-dZ * orient[:, None])[:, :, None] * _GAUSS_W
    nz = (dY * orient[:, None])[:, :, None] * _GAUSS_W
    n_x = Y.shape[0]
    return (yn.reshape(n_x, -1), zn.reshape(n_x, -1), ny.reshape(n_x, -1), nz.reshape(n_x, -1))


def froude_krylov_sectional(omega, heading, contour, *, z_cg: float,
                            env: Environment = Environment()) -> np.ndarray:
    """Sectional Froude-Krylov heave force and roll moment per unit length and wave amplitude.

    Line integral of the incident pressure ``rho g f(z) e^{-i k y sin mu}`` over the mean wetted
    contour (thesis eq 4.1.3-4.1.5 linearised; module docstring). The x-phase
    ``e^{-i k x cos mu}`` is *not* included.

    Parameters
    ----------
    omega : (n_omega,) wave frequencies, rad/s.
    heading : (n_mu,) headings, rad.
    contour : (y, z) arrays (n_x, n_points), m, z from the water line.
    z_cg : height of the CG above the calm water line, m (roll moments are about the CG).

    Returns
    -------
    (n_omega, n_mu, n_x, 2) complex: ``[..., 0]`` heave force N/m per m of wave amplitude,
    ``[..., 1]`` roll moment N m/m per m (positive = starboard down).
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    mu = np.atleast_1d(np.asarray(heading, dtype=float))
    yn, zn, ny, nz = _contour_nodes(*contour)
    if not math.isinf(env.depth) and np.any(zn < -env.depth):
        raise CaseError(f"section draught exceeds the water depth {env.depth} m")
    k = wave_number(w, env.depth, env.g)
    f, _ = _depth_factors(k[:, None, None], zn[None], env.depth)  # (n_w, n_x, n_nodes)
    lever = yn * nz - (zn - z_cg) * ny
    out = np.empty((w.size, mu.size, yn.shape[0], 2), dtype=complex)
    for j, m in enumerate(mu):
        # a loop over headings only (few), the sums over nodes and frequencies are vectorised
        p = env.rho * env.g * f * np.exp(-1j * (k * math.sin(m))[:, None, None] * yn[None])
        out[:, j, :, 0] = np.sum(p * nz[None], axis=-1)
        out[:, j, :, 1] = np.sum(p * lever[None], axis=-1)
    return out


@attrs.frozen
class StripGeometry:
    """The sections of a strip model as the excitation needs them.

    ``x`` (n_x,) station positions from the CG (m, increasing); ``order`` the permutation
    from the Dataset's station order to ``x``'s; ``geo`` the ``beam``, ``draught`` and
    ``area`` of each section in that order; ``contour`` the ``(y, z)`` section shapes
    (n_x, n_points) or None.
    """

    x: np.ndarray
    order: np.ndarray
    geo: dict
    contour: tuple | None


def strip_geometry(sectional, x=None, contour=None, shape: str = "lewis",
                   need_contour: bool = True) -> StripGeometry:
    """The :class:`StripGeometry` of a sectional Dataset (``x``: positions or None for
    ``sectional.x``; ``contour``: given shapes, else made from beam, draught and area as
    ``shape`` says, docs/theory.md §4.7)."""
    xs, order = section_positions(sectional, x)
    geo = {}
    for name in ("beam", "draught", "area"):
        if name not in sectional.coords and name not in sectional:
            raise ValueError(f"sectional Dataset lacks the section {name!r} (coordinate over x)")
        v = np.asarray(sectional[name].values, dtype=float)[order]
        if np.any(~np.isfinite(v)) or np.any(v < 0):
            raise CaseError(f"section {name} must be finite and >= 0")
        geo[name] = v
    if not need_contour:
        return StripGeometry(xs, order, geo, None)
    if contour is None:
        # Lewis radiation coefficients already carry (and reported) the clipped sections
        reported = sectional.attrs.get("method") == "lewis"
        cy, cz = section_contours(geo["beam"], geo["draught"], geo["area"], shape, stations=xs,
                                  warn=not reported)
    else:
        cy, cz = (np.asarray(c, dtype=float) for c in contour)
        if cy.ndim != 2 or cy.shape[0] != xs.size or cz.shape != cy.shape:
            raise ValueError(f"contour y and z must both have shape (n_x={xs.size}, n_points)")
        cy, cz = cy[order], cz[order]
    return StripGeometry(xs, order, geo, (cy, cz))


def froude_krylov(omega, heading, x, contour, *, z_cg: float,
                  env: Environment = Environment()) -> np.ndarray:
    """Global Froude-Krylov heave force, roll and pitch moments per unit wave amplitude.

    ``F3 = int f3 E dx``, ``F4 = int m4 E dx``, ``F5 = -int x f3 E dx`` with
    ``E = e^{-i k x cos mu}`` (module docstring); speed does not enter (the FK pressure is the
    earth-frame incident pressure, seen at the encounter frequency).

    Parameters
    ----------
    omega : (n_omega,) rad/s; heading : (n_mu,) rad; x : (n_x,) m from the CG, increasing;
    contour : (y, z) each (n_x, n_points); z_cg : CG height above the water line, m.

    Returns
    -------
    (n_omega, n_mu, 3) complex, dofs (heave N, roll N m, pitch N m) per m of wave amplitude.
    """
    xs = np.asarray(x, dtype=float)
    if xs.ndim != 1 or np.any(np.diff(xs) <= 0):
        raise ValueError("x must be 1-D and strictly increasing (aft to fore)")
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    mu = np.atleast_1d(np.asarray(heading, dtype=float))
    sec = froude_krylov_sectional(w, mu, contour, z_cg=z_cg, env=env)  # (w, mu, x, 2)
    k = wave_number(w, env.depth, env.g)
    kap = k[:, None] * np.cos(mu)[None, :]
    f3 = np.moveaxis(sec[..., 0], 2, 0)
    m4 = np.moveaxis(sec[..., 1], 2, 0)
    out = np.empty((w.size, mu.size, 3), dtype=complex)
    out[..., 0] = filon_exp_integral(f3, xs, kap)
    out[..., 1] = filon_exp_integral(m4, xs, kap)
    out[..., 2] = -filon_exp_integral(xs[:, None, None] * f3, xs, kap)
    return out


# ------------------------------------------------------------------ diffraction


def diffraction(sectional: xr.Dataset, x, omega, heading, speed=0.0, *,
                env: Environment = Environment(), transom: bool = True, potentials=None,
                z_cg: float = 0.0) -> np.ndarray:
    """Diffraction heave force, roll and pitch moments per unit wave amplitude (STF form).

    With ``potentials`` (:class:`seakeep.hydro.haskind.SectionPotentials` of the same
    sections), the sectional force is the Haskind form of the exact 2-D section solution
    (docs/theory.md §5.2); without, the thesis's relative-motion form with the
    section-averaged incident velocity (eq 4.3.1-4.3.6, docs/theory.md §5.1; a33, b33,
    a24, b24 interpolated at ``|w_e|``). Both with STF's forward-speed terms (module docstring).

    Parameters
    ----------
    sectional : Dataset over (x, omega) with ``a33, b33, a24, b24`` and coords ``beam, draught``.
    x : section positions from the CG (m, forward), or None for ``sectional.x``.
    omega : (n_omega,) wave frequencies, rad/s; heading : (n_mu,) rad; speed : (n_U,) m/s.
    potentials : section potentials in the station order of ``sectional``, or None.
    z_cg : CG height above the calm waterline, m (the roll reference of the potentials'
        roll moment; the sectional coefficients are already about the CG).

    Returns
    -------
    (n_omega, n_mu, n_U, 3) complex.
    """
    geometry = strip_geometry(sectional, x, None, "box", need_contour=False)
    return diffraction_on(sectional, geometry, omega, heading, speed, env, transom,
                          potentials, z_cg)


def _averaged_momentum(coef, B, T, w, k, mu, we, env):
    """Sectional momentum of the relative-motion form: the incident velocity averaged over the
    section box (thesis eq 2.1.4-2.1.5, docs/theory.md §5.1)."""
    a33, b33, a24, b24 = coef("a33"), coef("b33"), coef("a24"), coef("b24")
    kk = k[None, :, None]
    sinmu = np.sin(mu)[None, None, :]
    Sy = np.sinc(kk * B[:, None, None] * sinmu / 2.0 / np.pi)  # sin(s)/s     # (n_x, n_w, n_mu)
    mf, mfs = _depth_means(kk, T[:, None, None], env.depth)
    gk_w = env.g * k / w
    vz = (1j * gk_w[None, :, None] * mfs * Sy)[..., None]          # (n_x, n_w, n_mu, 1)
    vy = (gk_w[None, :, None] * sinmu * mf * Sy)[..., None]
    return (a33 - 1j * b33 / we[None]) * vz, (a24 - 1j * b24 / we[None]) * vy


def diffraction_on(sectional, geometry: StripGeometry, omega, heading, speed, env, transom,
                   potentials=None, z_cg=0.0):
    """:func:`diffraction` on a :class:`StripGeometry` made once (:func:`strip_geometry`)."""
    xs, order, geo = geometry.x, geometry.order, geometry.geo
    for v in ("a33", "b33", "a24", "b24"):
        if v not in sectional:
            raise ValueError(f"sectional Dataset lacks {v!r}")
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    mu = np.atleast_1d(np.asarray(heading, dtype=float))
    U = np.atleast_1d(np.asarray(speed, dtype=float))
    if np.any(~np.isfinite(U)) or np.any(U < 0):
        raise ValueError("speeds must be finite and >= 0")
    if np.any(w <= 0):
        raise ValueError("wave frequencies must be > 0")
    grid = np.asarray(sectional["omega"].values, dtype=float)
    k = wave_number(w, env.depth, env.g)
    we = (w[:, None, None] - k[:, None, None] * U[None, None, :] * np.cos(mu)[None, :, None])
    if np.any(np.abs(we) < 1e-12 * max(1.0, float(w.max()))):
        raise ValueError("encounter frequency is zero for some (omega, heading, speed): the "
                         "linear diffraction force is undefined there")
    awe = np.abs(we)

    def coef(name):
        v = np.asarray(sectional[name].transpose("x", "omega").values, dtype=float)[order]
        if np.any(~np.isfinite(v)):
            raise ValueError(f"sectional {name} contains non-finite values")
        return interp_sectional(v, grid, awe, name)  # (n_x, n_w, n_mu, n_U)

    B, T = geo["beam"], geo["draught"]
    if not math.isinf(env.depth) and np.any(T > env.depth):
        raise CaseError(f"section draught exceeds the water depth {env.depth} m")
    if potentials is not None:
        # exact 2-D section solution: Haskind form of STF (docs/theory.md §5.2)
        if potentials.n_sections != xs.size:
            raise ValueError(f"section potentials have {potentials.n_sections} sections, the "
                             f"coefficients {xs.size}")
        pot = attrs.evolve(potentials, start=potentials.start[order],
                           end=potentials.end[order], normal=potentials.normal[order],
                           psi=potentials.psi[order])
        q3, q4 = haskind_momentum(pot, w, k, mu, we, z_cg=z_cg, rho=env.rho, g=env.g,
                                  depth=env.depth)
    else:
        q3, q4 = _averaged_momentum(coef, B, T, w, k, mu, we, env)
    kap = (k[:, None] * np.cos(mu)[None, :])[:, :, None] * np.ones_like(U)[None, None, :]
    EA = np.exp(-1j * kap * xs[0])
    e = 1.0 if transom else 0.0
    Uq = U[None, None, :]
    out = np.empty(we.shape + (3,), dtype=complex)
    I3 = filon_exp_integral(q3, xs, kap)
    out[..., 0] = 1j * we * I3 + e * Uq * q3[0] * EA
    out[..., 1] = 1j * we * filon_exp_integral(q4, xs, kap) + e * Uq * q4[0] * EA
    out[..., 2] = (-1j * we * filon_exp_integral(xs[:, None, None, None] * q3, xs, kap) - Uq * I3
                   - e * Uq * xs[0] * q3[0] * EA)
    return out


# ------------------------------------------------------------------ everything together


def wave_excitation(sectional: xr.Dataset, x, omega, heading, speed=0.0, *, z_cg: float,
                    env: Environment = Environment(), contour=None, shape: str = "lewis",
                    transom: bool = True, potentials=None) -> xr.Dataset:
    """Linear wave excitation per unit wave amplitude: Froude-Krylov + diffraction.

    Parameters
    ----------
    sectional : xarray.Dataset
        sectional coefficients over (x, omega) (``a33, b33, a24, b24`` at least, roll-related
        ones about the CG) with coords ``beam, draught, area`` over x.
    x : (n_x,) array or None
        section positions relative to the CG, m, positive forward (None: ``sectional.x``).
    omega : (n_omega,) wave frequencies, rad/s (> 0).
    heading : float or (n_mu,) rad, 180 deg = pi = head seas, 90 deg = waves from starboard.
    speed : float or (n_U,) m/s.
    z_cg : float
        height of the CG above the calm water line, m (negative when below), for the roll
        moment of the Froude-Krylov pressure.
    env : Environment (rho, g, depth).
    contour : (y, z) arrays (n_x, n_points), optional
        mean wetted section contours in the section order of ``sectional`` (else rebuilt from
        B, T, area with ``shape``).
    shape : "lewis" (default) or "box"; see :func:`section_contours`.
    transom : include the aft-end diffraction terms.
    potentials : :class:`seakeep.hydro.haskind.SectionPotentials` of the sections (exact 2-D
        diffraction, docs/theory.md §5.2) or None (section-averaged, section 5.1).

    Returns
    -------
    xarray.Dataset over (omega, heading, speed, dof) with complex ``excitation``,
    ``froude_krylov`` and ``diffraction`` (N/m for heave, N m/m for roll and pitch, per metre
    of wave amplitude; ``F(t) = Re(F a e^{i w_e t})``, phase relative to the elevation at the
    CG), ``omega_e`` (omega, heading, speed) and ``wavenumber`` (omega).
    """
    if not math.isfinite(z_cg):
        raise ValueError("z_cg must be finite")
    w, mu, U = check_wave_grid(omega, heading, speed)
    geometry = strip_geometry(sectional, x, contour, shape)
    xs, cont = geometry.x, geometry.contour
    fk = froude_krylov(w, mu, xs, cont, z_cg=z_cg, env=env)           # (w, mu, 3)
    dif = diffraction_on(sectional, geometry, w, mu, U, env, transom, potentials, z_cg)
    fk4 = np.broadcast_to(fk[:, :, None, :], dif.shape)
    k = wave_number(w, env.depth, env.g)
    we = w[:, None, None] - k[:, None, None] * U[None, None, :] * np.cos(mu)[None, :, None]
    dims = ("omega", "heading", "speed", "dof")
    units = "N/m (heave), N m/m (roll, pitch) per m of wave amplitude"
    ds = xr.Dataset(
        {
            "excitation": (dims, fk4 + dif, {"long_name": "wave excitation (FK + diffraction)",
                                             "units": units}),
            "froude_krylov": (dims, np.array(fk4), {"long_name": "Froude-Krylov excitation",
                                                    "units": units}),
            "diffraction": (dims, dif, {"long_name": "diffraction excitation (STF)",
                                        "units": units}),
            "omega_e": (dims[:3], we, {"units": "rad/s", "long_name": "encounter frequency"}),
            "wavenumber": (("omega",), k, {"units": "rad/m"}),
        },
        coords={
            "omega": ("omega", w, {"units": "rad/s", "long_name": "wave frequency"}),
            "heading": ("heading", mu, {"units": "rad",
                                        "long_name": "heading (pi = head seas, pi/2 = waves "
                                                     "from starboard)"}),
            "speed": ("speed", U, {"units": "m/s"}),
            "dof": ("dof", list(DOFS)),
            "heading_deg": ("heading", np.degrees(mu), {"units": "deg"}),
            "speed_kn": ("speed", to_knots(U), {"units": "kn"}),
        },
        attrs={"convention": "F(t) = Re(F a exp(i omega_e t)), phase relative to the wave "
                             "elevation at the CG",
               "z_cg": float(z_cg), "transom_terms": int(transom),
               "section_shape": "given contours" if contour is not None else shape,
               "diffraction": "exact 2-D (Haskind)" if potentials is not None else "averaged",
               "rho": env.rho, "g": env.g, "depth": env.depth},
    )
    return ds
