"""Sectional diffraction from the section's own radiation solution (Haskind form of STF).

docs/theory.md §5.2. For a section held fixed in the incident wave ``phi_0`` the diffraction
potential ``phi_7`` has ``d phi_7/dn = -d phi_0/dn`` on the contour. Green's second identity
with the radiation potential ``psi_j`` per unit velocity (``d psi_j/dn = n_j``, both outgoing,
the same free-surface condition) turns the unknown ``phi_7`` into the known ``psi_j``::

    oint phi_7 n_j dl = oint psi_j d phi_7/dn dl = -oint psi_j d phi_0/dn dl

so, with ``p = -rho (i w_e - U d/dx) phi_7`` and n out of the hull into the water, the
sectional diffraction force per unit length (time ``Re(X e^{i w_e t})``, per unit wave
amplitude) is ``h_j = i w_e q_j`` with the sectional "momentum" ::

    q_j = -rho oint psi_j(w_e) (v . n) dl,       v . n = d phi_0/dn                    (H1)

(Salvesen, Tuck & Faltinsen 1970, section 5: the 2-D radiation potentials at the encounter
frequency, the 3-D incident wave). The incident velocity on the contour keeps its full
variation: ``v_y = (g k / w) sin(mu) f(z) E``, ``v_z = i (g k / w) f_s(z) E`` with
``E = e^{-i k y sin mu}`` across the section (the ``e^{-i k x cos mu}`` phase along the ship is
applied by the strip integral of :mod:`seakeep.hydro.excitation`), ``f = cosh k(z+h)/cosh kh``
and ``f_s = sinh k(z+h)/cosh kh`` (``e^{kz}`` in deep water). For a uniform incident velocity
``v``, (H1) is ``(a_jk - i b_jk / w_e) v_k``: the relative-motion form of the thesis
(docs/theory.md §5.1), which is therefore the long-wave limit of (H1).

The potentials are those of the Frank close-fit solution (:mod:`seakeep.hydro.frank`) on the
section's contour: the real contour for the ``frank`` provider, the Lewis contour for ``lewis``
(the Lewis multipole and the Frank solution on the Lewis contour are the same potential flow).
They are stored on the provider's frequency grid and interpolated linearly at ``|w_e|`` like
the added mass and damping; where a wave component's encounter frequency lies above the grid
the provider solves the same panels at the missing frequencies
(:meth:`seakeep.hydro.providers.HydroCoefficients.potentials_to`), as the time-domain
memory model is not limited to the grid either; ``psi(-w) = conj psi(w)`` for a negative
encounter frequency.
The potential is a panel mean (second order in the panel size), ``v . n`` is integrated over
every panel by 2-point Gauss.
"""

from __future__ import annotations

import math

import attrs
import numpy as np

from ..constants import G
from .section_geometry import lewis_section_contour
from .strip import interp_sectional

__all__ = ["DIFFRACTION_METHODS", "SectionPotentials", "section_potentials",
           "potentials_from_solutions", "lewis_half_contours", "haskind_momentum",
           "interp_potentials", "concatenate_potentials"]

#: strip diffraction methods: the exact 2-D section solution (this module) and the thesis's
#: section-averaged relative motion (docs/theory.md §5.1)
DIFFRACTION_METHODS = ("exact", "averaged")

_GX, _GW = np.polynomial.legendre.leggauss(2)
_GX = 0.5 * (_GX + 1.0)
_GW = 0.5 * _GW


@attrs.frozen(eq=False)
class SectionPotentials:
    """Radiation potentials on the panels of every section (port half), for (H1).

    ``omega`` (n_w,) rad/s, the grid of ``psi``; ``start``, ``end``, ``normal`` (n_x, n_p)
    complex ``y + i z`` (m, z from the waterline; normal out of the hull; padding panels have
    zero length); ``psi`` (n_x, n_w, n_p, 3) complex panel-mean potentials per unit velocity
    of sway, heave and roll about O (the waterline on the centre plane), m^2/s per m/s
    (per rad/s for roll). Dry stations have no panels.
    """

    omega: np.ndarray
    start: np.ndarray
    end: np.ndarray
    normal: np.ndarray
    psi: np.ndarray

    @property
    def n_sections(self) -> int:
        return self.start.shape[0]


def potentials_from_solutions(solutions, omega) -> SectionPotentials:
    """Pack per-station :func:`seakeep.hydro.frank.frank_section` results (``potentials=True``;
    None for a dry station) into padded arrays."""
    om = np.asarray(omega, dtype=float)
    n_p = max([s["panels"][0].size for s in solutions if s is not None], default=1)
    nx = len(solutions)
    start = np.zeros((nx, n_p), complex)
    end = np.zeros((nx, n_p), complex)
    normal = np.zeros((nx, n_p), complex)
    psi = np.zeros((nx, om.size, n_p, 3), complex)
    for i, s in enumerate(solutions):
        if s is None:
            continue
        P, Q, nrm = s["panels"]
        n = P.size
        start[i, :n], end[i, :n], normal[i, :n] = P, Q, nrm
        # padding panels start and end on the last node: zero length, no contribution
        start[i, n:] = end[i, n:] = Q[-1]
        for m, mode in enumerate(("2", "3", "4")):
            psi[i, :, :n, m] = s[f"phi{mode}"]
    return SectionPotentials(om, start, end, normal, psi)


def interp_potentials(pot: SectionPotentials, omega_e) -> np.ndarray:
    """``psi`` at the encounter frequencies ``omega_e (...)``: (n_x,) + shape + (n_p, 3).

    Linear in omega on the grid (above it: ValueError, extend the grid with
    :func:`concatenate_potentials`); below the lowest grid frequency the lowest grid value
    (the force ``i w_e q`` vanishes with ``w_e`` there). ``psi(-w) = conj psi(w)``.
    """
    we = np.asarray(omega_e, dtype=float)
    aw = np.maximum(np.abs(we), pot.omega[0])
    psi = interp_sectional(pot.psi, pot.omega, aw, "section potentials")
    return np.where((we < 0)[None, ..., None, None], np.conj(psi), psi)


def concatenate_potentials(a: SectionPotentials, b: SectionPotentials) -> SectionPotentials:
    """The potentials of the same panels on the grid of ``a`` followed by that of ``b``."""
    if a.start.shape != b.start.shape or not np.array_equal(a.start, b.start):
        raise ValueError("potentials of different panels cannot be joined")
    if b.omega[0] <= a.omega[-1]:
        raise ValueError("the second grid must start above the first")
    return attrs.evolve(a, omega=np.concatenate([a.omega, b.omega]),
                        psi=np.concatenate([a.psi, b.psi], axis=1))


def section_potentials(contours, omega, g: float = G, *,
                       n_panels: int | None = 40) -> SectionPotentials:
    """Frank solutions with their potentials for half-section contours (keel -> waterline,
    the form :func:`seakeep.hydro.frank.frank_coefficients` takes; None = dry)."""
    contours = list(contours)
    from .frank import frank_coefficients  # here: a run with cached coefficients needs no solver

    _, sols = frank_coefficients(np.arange(len(contours), dtype=float), contours, omega,
                                 1.0, g, n_panels=n_panels, potentials=True)
    return potentials_from_solutions(sols, omega)


def lewis_half_contours(sectional, n_points: int = 65) -> list:
    """Port halves (keel -> waterline) of the Lewis forms of a sectional Dataset's (beam,
    draught, area), the contours its Lewis coefficients belong to; None for dry sections.
    Out-of-range sections get the nearest valid form (docs/theory.md §4.6), already
    reported with the coefficients."""
    B, T, A = (np.asarray(sectional[v].values, dtype=float) for v in ("beam", "draught", "area"))
    y, z, ok = lewis_section_contour(B, T, A, n_points, warn=False)
    keel = n_points // 2
    return [(y[i, keel:], np.minimum(z[i, keel:], 0.0)) if ok[i] else None
            for i in range(B.size)]


def _incident_flux(pot: SectionPotentials, k, heading, g, depth, omega):
    """``int (v . n) dl`` over every port panel and its starboard mirror image.

    Returns (port, starboard), each (n_x, n_w, n_mu, n_p) complex, per unit wave amplitude.
    """
    P, Q = pot.start, pot.end
    L = np.abs(Q - P)
    ny, nz = pot.normal.real, pot.normal.imag
    pts = P[..., None] + (Q - P)[..., None] * _GX                  # (n_x, n_p, 2)
    y = pts.real[:, None, None]
    z = pts.imag[:, None, None]                                    # (n_x, 1, 1, n_p, 2)
    kk = k[None, :, None, None, None]
    if math.isinf(depth):
        f = fs = np.exp(kk * z)
    else:
        e = np.exp(kk * z)
        r = np.exp(-2.0 * kk * (z + depth))
        den = 1.0 + np.exp(-2.0 * kk * depth)
        f, fs = e * (1.0 + r) / den, e * (1.0 - r) / den
    s = np.sin(heading)[None, None, :, None, None]
    amp = (g * k / omega)[None, :, None, None, None]
    wl = (L[..., None] * _GW)[:, None, None]                       # (n_x, 1, 1, n_p, 2)
    Ny = ny[:, None, None, :, None]
    Nz = nz[:, None, None, :, None]
    phase = np.exp(-1j * kk * y * s)
    port = np.sum(amp * (s * f * Ny + 1j * fs * Nz) * phase * wl, axis=-1)
    stbd = np.sum(amp * (-s * f * Ny + 1j * fs * Nz) * np.conj(phase) * wl, axis=-1)
    return port, stbd


def haskind_momentum(pot: SectionPotentials, omega, k, heading, omega_e, *, z_cg: float,
                     rho: float, g: float, depth: float = math.inf):
    """Sectional diffraction momentum (H1) of heave and of roll about the CG.

    Parameters
    ----------
    pot : SectionPotentials (sections in the order the caller integrates them).
    omega : (n_w,) wave frequencies, rad/s; k : (n_w,) wave numbers, rad/m.
    heading : (n_mu,) rad; omega_e : (n_w, n_mu, n_U) encounter frequencies, rad/s.
    z_cg : CG height above the waterline, m (roll reference of the result).

    Returns
    -------
    q3, q4 : (n_x, n_w, n_mu, n_U) complex; ``h_j = i w_e q_j`` is the sectional diffraction
    heave force (N/m) and roll moment (N m/m) per metre of wave amplitude.
    """
    w = np.asarray(omega, dtype=float)
    mu = np.asarray(heading, dtype=float)
    we = np.asarray(omega_e, dtype=float)
    port, stbd = _incident_flux(pot, np.asarray(k, float), mu, g, depth, w)
    sym = port + stbd                                   # heave potential: even in y
    anti = port - stbd                                  # sway and roll: odd in y
    psi = interp_potentials(pot, we)                    # (n_x, w, mu, U, p, 3)
    psi4 = psi[..., 2] + z_cg * psi[..., 0]             # roll about the CG: n4 + z_G n_y
    q3 = -rho * np.einsum("xwmup,xwmp->xwmu", psi[..., 1], sym)
    q4 = -rho * np.einsum("xwmup,xwmp->xwmu", psi4, anti)
    return q3, q4
