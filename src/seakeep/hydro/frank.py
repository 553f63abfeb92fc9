"""Sectional radiation coefficients by the Frank close-fit source method (Frank 1967).

Pulsating sources of constant strength on straight panels along the half-section (mirrored for
the other half with the same strength for heave, the opposite for sway/roll), with the deep-water
free-surface Green function (Wehausen & Laitone 1960, eq 13.17; Frank 1967; Journee & Massie,
*Offshore Hydromechanics*, sec. 6.3.3)::

    G(w; c) = ln|w - c| - ln|w - conj(c)| - 2 h(w - conj(c)) + 2 i pi exp(K(z + zeta)) cos(K(y - eta))

for a source at ``c = eta + i zeta`` (``w = y + i z``, z up, ``K = w^2/g``), with ``h = Re E`` the
standing-wave part of :func:`seakeep.hydro.sectional.wave_source` and "i" in the last term the
time-harmonic one (outgoing waves for ``Re(X e^{i w t})``: far field ``2 pi i exp(K(z + zeta)
- iK|y - eta|)``).

Discretisation. Frank collocated the body condition at the panel mid-points; that converges
only to first order in the panel size (the normal velocity induced on a panel by its own and its
neighbours' log singularities is far from constant along it). Here the condition is imposed on
each panel's *flux* instead (the panel mean of ``d(phi)/dn = n_k``), and the force integral uses
each panel's mean potential; both are evaluated in closed form (see :func:`_rankine_flux`,
:func:`_wave_terms`: the Rankine flux is the angle a panel subtends, the wave part has the
complex potential ``W = -e (i/K) [E + ln u]`` whose imaginary part gives the flux and whose
antiderivative ``(i/K)(E + ln u) + u ln u - u`` the mean). This piecewise-constant Galerkin form
converges to second order (about 0.1 % against Ursell-Tasai with 40 panels on a Lewis form,
see the tests). Eq (1) of :mod:`seakeep.hydro.sectional` gives a and b.

Irregular frequencies (John 1950) are removed with an extended boundary condition
(Ohmatsu 1975; Zhu 1994 for the Green-identity form): sources are also put on the interior
waterline (the "lid", y from 0 to B/2 at z = 0) and the vertical velocity of the whole
distribution just below the lid is required to vanish. Below a surface source
``phi_z - K phi = -2 pi sigma``, so the lid rows read ``K mean(phi) - 2 pi sigma_lid = 0``. The
interior potential then solves a Dirichlet (hull) / Neumann (lid) problem, which has no
eigenvalues, so the discrete system stays regular at every frequency while the exterior solution
is unchanged. (Requiring ``phi = 0`` on the lid instead is inconsistent at the hull-lid corner,
where the interior Dirichlet data would jump, and gives wrong coefficients.) Without the lid
(``irregular = 'interpolate' | 'none'``) an irregular frequency shows as a sharp drop of the
hull system's ``s_min/s_max``; such frequencies are flagged and, for 'interpolate', replaced by
linear interpolation over omega. Every frequency is in addition checked by the energy identity:
the damping from the pressure integral must equal the damping from the radiated wave,
``b_kk = rho w |C_k|^2`` (both sides together, ``C`` the far-field amplitude of the potential per
unit velocity; Newman 1977, sec. 6.18). The far field is the more sensitive of the two near an
irregular frequency, so without the lid this check fails over a band wider than the one where
the coefficients themselves are wrong. Results are in the attributes ``irregular_frequencies``
and ``energy_check``.

Infinite frequency: ``phi = 0`` on the free surface, ``G = ln|w - c| - ln|w - conj(c)|``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..jit import kernel_choice
from ..schema import CaseError
from .sectional import sectional_dataset, wave_source

__all__ = ["frank_coefficients", "frank_section", "panel_contour", "refine_contour"]

_PI = np.pi
_LID_FRACTION = 0.35
_FORCE_GAUSS = 6
_CHUNK = 64
IRREGULAR_MODES = ("lid", "interpolate", "none")


def panel_contour(y, z, *, index: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Check and clean a half-section contour for :func:`frank_section`.

    The contour runs from the keel on the centre plane (y = 0) to the waterline (z = 0), with
    ``y >= 0`` and ``z <= 0``; points closer than ``1e-9`` times the section size to the centre
    plane / waterline are snapped onto it, repeated points are dropped.

    Returns
    -------
    y, z : 1-D arrays (cleaned).

    Raises
    ------
    CaseError
        naming the section index when the contour is malformed.
    """
    where = f"section {index}: " if index is not None else ""
    y = np.asarray(y, dtype=float).ravel()
    z = np.asarray(z, dtype=float).ravel()
    if y.shape != z.shape or y.size < 2:
        raise CaseError(f"{where}contour needs matching y and z arrays of >= 2 points")
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise CaseError(f"{where}contour has non-finite points")
    scale = max(np.ptp(y), np.ptp(z), 1e-300)
    tol = 1e-9 * scale
    y = np.where(np.abs(y) <= tol, 0.0, y)
    z = np.where(np.abs(z) <= tol, 0.0, z)
    if np.any(y < 0) or np.any(z > 0):
        raise CaseError(f"{where}contour must have y >= 0 and z <= 0 (half section below the "
                        "waterline)")
    if y[0] != 0.0:
        raise CaseError(f"{where}contour must start on the centre plane (y = 0 at the keel), "
                        f"got y = {y[0]:g}")
    if z[-1] != 0.0:
        raise CaseError(f"{where}contour must end on the waterline (z = 0), got z = {z[-1]:g}")
    if y[-1] <= 0.0:
        raise CaseError(f"{where}contour must end at a positive half-beam on the waterline")
    if np.any(z[:-1] == 0.0):
        raise CaseError(f"{where}only the last contour point may lie on the waterline")
    seg = np.hypot(np.diff(y), np.diff(z))
    keep = np.concatenate([[True], seg > tol])
    y, z = y[keep], z[keep]
    if y.size < 2:
        raise CaseError(f"{where}contour has no panel of positive length")
    return y, z


def _as_yz(c, index):
    """A station's contour as (y, z) arrays, or None for a dry station.

    Accepted: ``None``; a pair ``(y, z)`` of equal-length sequences; an array of points with
    shape (n, 2) (rows ``y, z``; a numpy array of shape (2, n), n != 2, is read as y, z rows).
    Fewer than 2 points means dry.
    """
    if c is None:
        return None
    if isinstance(c, np.ndarray):
        arr = np.asarray(c, dtype=float)
        if arr.size == 0:
            return None
        if arr.ndim == 2 and arr.shape[1] == 2:
            y, z = arr[:, 0], arr[:, 1]
        elif arr.ndim == 2 and arr.shape[0] == 2:
            y, z = arr[0], arr[1]
        else:
            raise CaseError(f"section {index}: contour array must have shape (n, 2), got "
                            f"{arr.shape}")
    else:
        if len(c) != 2:
            raise CaseError(f"section {index}: contour must be a (y, z) pair or an (n, 2) "
                            "array of points")
        y, z = (np.asarray(v, dtype=float).ravel() for v in c)
    if y.size < 2:
        return None
    return y, z


def refine_contour(y, z, n_panels: int) -> tuple[np.ndarray, np.ndarray]:
    """Subdivide a half-section so that it has at least about ``n_panels`` panels.

    Each given segment (length l of the girth G) is split into ``ceil(n_panels l / G)`` panels
    with cosine spacing, finer towards its ends: the given points are kept, and a coarse
    contour's points are usually corners (bilge, keel) or the waterline, where the source
    strength varies fastest. A contour with at least ``n_panels`` segments is returned as is.
    """
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    seg = np.hypot(np.diff(y), np.diff(z))
    if seg.size >= n_panels:
        return y, z
    k = np.maximum(1, np.ceil(n_panels * seg / seg.sum()).astype(int))
    ys, zs = [y[:1]], [z[:1]]
    for i, n in enumerate(k):
        s = 0.5 * (1.0 - np.cos(np.pi * np.arange(1, n + 1) / n))
        ys.append(y[i] + s * (y[i + 1] - y[i]))
        zs.append(z[i] + s * (z[i + 1] - z[i]))
    return np.concatenate(ys), np.concatenate(zs)


def _log_lhp(u):
    """ln u with the branch of the lower half plane (a zero imaginary part counts as -0)."""
    ui = np.where(u.imag == 0.0, -0.0, u.imag)
    return np.log(np.abs(u)) + 1j * np.arctan2(ui, u.real)


def _tlnt(t, log=np.log):
    """t ln t with the value 0 at t = 0."""
    a = np.abs(t)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = t * log(t)
    return np.where(a > 0, r, 0.0)


def _segments(nodes):
    d = np.diff(nodes)
    L = np.abs(d)
    return nodes[:-1], nodes[1:], L, d / L


def _rankine_flux(A, B, P, Q):
    """Flux through field panels A->B (normal to the right) of ``int_P^Q ln|x - c| ds_c``.

    ``int_panel dn ln|x - c| ds_x`` is the angle the field panel subtends at c, so the flux is
    ``int_0^l Im ln((B - c(s)) / (A - c(s))) ds`` in closed form; the 2 pi ambiguity of the
    principal logs (constant along the source panel) is fixed at its mid-point. (nf, ns).
    """
    L = np.abs(Q - P)
    e = (Q - P) / L
    vB = (B[:, None] - P[None, :]) * np.conj(e)[None, :]
    vA = (A[:, None] - P[None, :]) * np.conj(e)[None, :]

    def J(v):
        return (_tlnt(v) - _tlnt(v - L)).imag

    h = 0.5 * L
    approx = np.angle(vB - h) - np.angle(vA - h)
    cm = 0.5 * (P + Q)[None, :]
    exact = np.angle((B[:, None] - cm) / (A[:, None] - cm))
    m = np.round((exact - approx) / (2.0 * _PI))
    return J(vB) - J(vA) + 2.0 * _PI * m * L


def _rankine_mean(P_f, Q_f, P, Q, xg, wg):
    """Mean over field panels of ``int_P^Q ln|x - c| ds_c`` by Gauss points, (nf, ns)."""
    pts = (P_f[:, None] + 0.5 * (xg[None, :] + 1.0) * (Q_f - P_f)[:, None]).ravel()
    L = np.abs(Q - P)
    e = (Q - P) / L
    va = (pts[:, None] - P[None, :]) * np.conj(e)[None, :]
    pot = (_tlnt(va) - _tlnt(va - L)).real - L[None, :]
    return 0.5 * np.einsum("g,igj->ij", wg, pot.reshape(P_f.size, xg.size, -1))


def _source_E(nodes, K, mirror):
    """E(u) for all node pairs, ``u = n_i - conj(c_j)`` with ``c_j = n_j`` (own) or
    ``c_j = -conj(n_j)`` (mirror), shape (nK, n, n).

    Only the upper triangle is evaluated: for the own nodes ``u_ji = -conj(u_ij)`` and
    ``E(-conj u) = conj E(u)``; for the mirror ``u_ij = n_i + n_j`` is symmetric. This halves
    the exponential integrals, which dominate the cost. Entries with u = 0 are placeholders
    (E is singular there; :func:`_wave_terms` uses the regular limit of E + ln u instead).
    """
    n = nodes.size
    iu, ju = np.triu_indices(n)
    U = nodes[iu] + (nodes[ju] if mirror else -np.conj(nodes[ju]))
    U = np.where(U == 0, -1j, U)
    E_up, _ = wave_source(U[None], K[:, None])
    E = np.empty((K.size, n, n), dtype=complex)
    E[:, ju, iu] = E_up if mirror else np.conj(E_up)
    E[:, iu, ju] = E_up
    return E


def _wave_terms(fnodes, snodes, K, E=None):
    """Wave parts of the panel influences, all frequencies, in closed form.

    For source panels along ``snodes`` (images at conj) and field panels along ``fnodes``:
    flux through each field panel and its mean potential, for the standing part h and the
    regular part ``exp(K(z + zeta)) cos(K(y - eta))``. The source-panel potential is
    ``Re W(w)`` with ``W = -e (i/K) [F1(w - conj c)]`` over the source panel ends,
    ``F1 = E + ln u``, so that the flux through a field panel is ``Im [W]`` over its ends and
    its integral ``conj(e_f) int W dw`` with ``int F1 du = (i/K) F1 + u ln u - u``.
    ``E``, if given, is ``E(fnodes - conj(snodes))`` (nK, nfn, nsn), see :func:`_source_E`.
    Returns ``(flux_h, mean_h, flux_c, mean_c)``, each (nK, nfp, nsp).
    """
    U = fnodes[:, None] - np.conj(snodes)[None, :]        # (nfn, nsn), Im U <= 0
    Kb = K[:, None, None]
    at0 = U == 0
    Us = np.where(at0, -1j, U)
    if E is None:
        E, _ = wave_source(Us[None], Kb)
    lnU = _log_lhp(Us)[None]
    # F1 = E + ln u is regular at u = 0 (a source panel touching the field panel at the
    # waterline): its limit from the lower half plane is -gamma - ln K - i pi/2
    F1 = np.where(at0[None], -np.euler_gamma - np.log(Kb) - 0.5j * _PI, E + lnU)
    G1 = (1j / Kb) * F1 + np.where(at0[None], 0.0, Us[None] * lnU - Us[None])
    X = np.exp(-1j * Kb * U[None])
    GX = (1j / Kb) * X
    _, _, _, es = _segments(snodes)
    _, _, Lf, ef = _segments(fnodes)
    cs = (-es * (1j / K)[:, None])[:, None, :]             # (nK, 1, nsp)
    cf = np.conj(ef)[None, :, None] / Lf[None, :, None]    # mean over the field panel

    def dj(a):
        return np.diff(a, axis=-1)

    def da(a):
        return np.diff(a, axis=-2)

    flux_h = (cs * da(dj(F1))).imag
    mean_h = (cf * cs * da(dj(G1))).real
    flux_c = (cs * da(dj(X))).imag
    mean_c = (cf * cs * da(dj(GX))).real
    return flux_h, mean_h, flux_c, mean_c


def _wave_influences(fnodes, srcs, K, cols, parts):
    """The reference (numpy) wave parts of the influence matrices of :func:`frank_section`:
    ``(flux, mean)``, each a pair (symmetric: own + mirror, antisymmetric: own - mirror) of
    (nK, nfp, nsrc) arrays ``-2 h + 2 pi i c`` (h the standing part, c the regular part of
    the wave term) over the source columns: hull panels, then lid panels.
    :func:`seakeep.hydro.frank_kernel.wave_systems` is the compiled equivalent."""
    Eo = _source_E(fnodes, K, mirror=False)
    Em = _source_E(fnodes, K, mirror=True)
    wave = [_wave_terms(fnodes, s, K, (Eo if k % 2 == 0 else Em)[:, :, cols[k]])
            for k, s in enumerate(srcs)]
    flux, mean = [], []
    for sgn in (1.0, -1.0):
        def comb(k, a, b, sgn=sgn):
            return wave[a][k] + sgn * wave[b][k]
        flux.append(np.concatenate([-2.0 * comb(0, a, b) + 2j * _PI * comb(2, a, b)
                                    for a, b in parts], axis=-1))
        mean.append(np.concatenate([-2.0 * comb(1, a, b) + 2j * _PI * comb(3, a, b)
                                    for a, b in parts], axis=-1))
    return flux, mean


def _far_nodes(nodes, K):
    """``int exp(K zeta) exp(i K eta) ds`` over each segment (time-harmonic i), (nK, nseg)."""
    t = nodes.imag + 1j * nodes.real                      # zeta + i eta, linear along a panel
    L = np.abs(np.diff(nodes))
    dt = np.diff(t)
    x = K[:, None] * dt[None, :]
    small = np.abs(x) < 1e-4
    xs = np.where(small, 1.0, x)
    phi1 = np.where(small, 1.0 + x / 2 + x * x / 6, np.expm1(xs) / xs)
    return np.exp(K[:, None] * t[None, :-1]) * L[None, :] * phi1


def frank_section(y, z, omega, g: float = 9.81, *, lid: bool = True, n_lid: int | None = None,
                  roll_reference_z: float = 0.0, potentials: bool = False,
                  kernel: str | None = None) -> dict:
    """Frank close-fit solution for one section (per unit velocity, per unit density).

    Parameters
    ----------
    y, z : 1-D arrays
        half-section from the keel (y = 0) to the waterline (z = 0); see :func:`panel_contour`.
        Each segment between consecutive points is one panel.
    omega : 1-D array
        frequencies, rad/s (> 0).
    g : float
        gravity, m/s^2.
    lid : bool
        add the interior-waterline sources of the extended boundary condition.
    n_lid : int, optional
        lid panels on the half waterline (default: about 0.35 of the body panels, >= 4).
    roll_reference_z : float
        height above the waterline of the roll reference point, m.
    potentials : bool
        also return the panels and the panel-mean radiation potentials (for the Haskind
        diffraction of :mod:`seakeep.hydro.haskind`).
    kernel : {'numba', 'numpy'}, optional
        the wave influences compiled (:mod:`seakeep.hydro.frank_kernel`) or by the numpy
        reference path; default :func:`seakeep.jit.kernel_choice` (``$SEAKEEP_KERNEL``, else
        numba).

    Returns
    -------
    dict
        ``I33, I22, I24, I42, I44`` (nw,) complex ``oint phi_j n_k ds`` (m^2 per unit velocity
        for translations; ``I24``: roll potential, sway normal), ``C3, C2, C4`` far-field
        amplitudes (``phi -> C exp(Kz - iK|y|)``, y > 0 side), ``Iinf33, Iinf22, Iinf24,
        Iinf42, Iinf44`` (real, infinite frequency), ``beam, draught, area`` of the contour.
        With ``potentials``: ``panels`` = (start, end, outward normal) complex ``y + i z``
        arrays (nb,) of the half-section panels, and ``phi2, phi3, phi4`` (nw, nb) complex,
        the panel means of the potentials per unit velocity (m^2/s per m/s; port half, the
        starboard half has the same heave and the opposite sway/roll potential).
    """
    y, z = panel_contour(y, z)
    compiled = kernel_choice(kernel) == "numba"
    om = np.atleast_1d(np.asarray(omega, dtype=float))
    if om.ndim != 1 or not np.all(np.isfinite(om)) or np.any(om <= 0):
        raise ValueError("omega must be a 1-D array of finite frequencies > 0")
    K = om**2 / g
    nodes = y + 1j * z
    Pn, Qn, L, e = _segments(nodes)
    nrm = -1j * e                        # out of the hull: the water is right of keel->waterline
    mid = 0.5 * (Pn + Qn)
    nb = mid.size
    ny, nz = nrm.real, nrm.imag
    # generalised normals at the mid-points (n4 is linear along a panel: its mean)
    modes = {"3": nz, "2": ny, "4": mid.real * nz - (mid.imag - roll_reference_z) * ny}
    half_beam = y[-1]
    if lid:
        nl = int(n_lid) if n_lid is not None else max(4, int(round(_LID_FRACTION * nb)))
        if nl < 1:
            raise ValueError(f"n_lid must be >= 1, got {n_lid}")
        # finer towards the hull, where the lid meets the body
        lid_nodes = half_beam * np.sin(0.5 * _PI * np.linspace(0.0, 1.0, nl + 1)) + 0j
    else:
        nl = 0
        lid_nodes = np.zeros(0, complex)
    mirror = -np.conj(nodes)                               # y -> -y
    lid_mirror = -np.conj(lid_nodes)
    idx = np.arange(nb)

    # frequency-independent Rankine parts (source minus image; they cancel on the lid)
    xg, wg = np.polynomial.legendre.leggauss(_FORCE_GAUSS)

    def rk(src, own=False):
        P, Q, _, _ = _segments(src)
        flux = _rankine_flux(Pn, Qn, P, Q)
        mean = _rankine_mean(Pn, Qn, P, Q, xg, wg)
        if own:
            # own panel: half of the source's 2 pi flux leaves through the water side, and
            # the exact mean of its log potential over itself is l (ln l - 3/2)
            flux[idx, idx] = _PI * L
            mean[idx, idx] = L * (np.log(L) - 1.5)
        P, Q = np.conj(P), np.conj(Q)
        return (flux - _rankine_flux(Pn, Qn, P, Q),
                mean - _rankine_mean(Pn, Qn, P, Q, xg, wg))

    Fown, Mown = rk(nodes, own=True)
    Fmir, Mmir = rk(mirror)
    rhs_all = {m: L * v for m, v in modes.items()}          # flux of the body velocity

    out = {}
    # infinite frequency: phi = 0 on z = 0, source-image pairs only
    for sgn, mlist in ((1.0, ("3",)), (-1.0, ("2", "4"))):
        Q = np.linalg.solve(Fown + sgn * Fmir, np.stack([rhs_all[m] for m in mlist], -1))
        phi = (Mown + sgn * Mmir) @ Q
        for mk in mlist:
            for jj, mj in enumerate(mlist):
                out[f"Iinf{mk}{mj}"] = 2.0 * np.sum(phi[:, jj] * modes[mk] * L)

    fnodes = np.concatenate([nodes, lid_nodes]) if lid else nodes
    srcs = [nodes, mirror] + ([lid_nodes, lid_mirror] if lid else [])
    body_f = slice(0, nb)              # field panels on the hull
    lid_f = slice(nb + 1, nb + 1 + nl)  # field panels on the lid (skip the hull-lid joint)
    cols = [slice(0, nb + 1), slice(0, nb + 1)] + (
        [slice(nb + 1, nb + nl + 2), slice(nb + 1, nb + nl + 2)] if lid else [])
    nsrc = nb + nl
    parts = [(0, 1)] + ([(2, 3)] if lid else [])
    res = {}
    # frequencies in chunks: bounds the memory of the (nw, nodes, nodes) tables
    for w0 in range(0, om.size, _CHUNK):
        Kc = K[w0:w0 + _CHUNK]
        nw = Kc.size
        if compiled:
            from .frank_kernel import wave_systems_compiled

            wA, wpot = wave_systems_compiled(fnodes, nb, Kc, nsrc)
        else:
            wflux, wmean = _wave_influences(fnodes, srcs, Kc, cols, parts)
        far = [_far_nodes(s, Kc) for s in srcs]
        for sg, (sgn, mlist) in enumerate(((1.0, ("3",)), (-1.0, ("2", "4")))):
            if compiled:
                A, pot = wA[sg], wpot[sg]
            else:
                flux_w, mean_w = wflux[sg], wmean[sg]                  # (nw, nfp, nsrc)
                A = np.empty((nw, nsrc, nsrc), dtype=complex)
                A[:, :nb, :] = flux_w[:, body_f]
                if lid:
                    # interior side of the lid: phi_z = K phi - 2 pi sigma must vanish (mean
                    # over the lid panel); the hull's Rankine parts cancel on z = 0
                    A[:, nb:, :] = Kc[:, None, None] * mean_w[:, lid_f]
                pot = mean_w[:, body_f].copy()
            A[:, :nb, :nb] += (Fown + sgn * Fmir)[None]
            if lid:
                A[:, nb + np.arange(nl), nb + np.arange(nl)] -= 2.0 * _PI
            rhs = np.zeros((nsrc, len(mlist)))
            for jj, mj in enumerate(mlist):
                rhs[:nb, jj] = rhs_all[mj]
            Q = np.linalg.solve(A, np.broadcast_to(rhs, (nw,) + rhs.shape))  # (nw, nsrc, nm)
            if not lid:
                # conditioning of the hull system: it dips sharply at an irregular frequency
                sv = np.linalg.svd(A, compute_uv=False)
                res.setdefault("rcond_" + ("s" if sgn > 0 else "a"), []).append(
                    sv[:, -1] / sv[:, 0])
            pot[:, :, :nb] += (Mown + sgn * Mmir)[None]
            phi = np.einsum("wfs,wsm->wfm", pot, Q)                # panel-mean potentials
            if potentials:
                for jj, mj in enumerate(mlist):
                    res.setdefault(f"phi{mj}", []).append(phi[..., jj])
            for mk in mlist:
                for jj, mj in enumerate(mlist):
                    res.setdefault(f"I{mk}{mj}", []).append(
                        2.0 * np.einsum("wf,f->w", phi[..., jj], modes[mk] * L))
            ff = np.concatenate([far[a] + sgn * far[b] for a, b in parts], axis=-1)
            for jj, mj in enumerate(mlist):
                res.setdefault(f"C{mj}", []).append(
                    2j * _PI * np.einsum("ws,ws->w", ff, Q[..., jj]))
    out.update({k: np.concatenate(v) for k, v in res.items()})
    area = np.sum(y[:-1] * z[1:] - y[1:] * z[:-1])   # twice the half area (shoelace)
    out.update(beam=2.0 * half_beam, draught=-z.min(), area=abs(area))
    if potentials:
        out["panels"] = (Pn, Qn, nrm)
    return out


def frank_coefficients(x, contours: Sequence, omega, rho: float = 1025.0, g: float = 9.81, *,
                       n_panels: int | None = 40, irregular: str = "lid",
                       n_lid: int | None = None, energy_tol: float = 0.02,
                       cond_drop: float = 0.8, potentials: bool = False,
                       kernel: str | None = None):
    """Sectional added mass and damping by Frank's close-fit method.

    Parameters
    ----------
    x : array_like (nx,)
        station positions, m (only stored).
    contours : sequence
        one half-section per station, from the keel on the centre plane (y = 0) to the
        waterline (z = 0), y >= 0, z <= 0 (m), as a ``(y, z)`` pair of arrays or an (n, 2)
        array of points; each segment is one panel (the method is second order in the panel
        size; 40 panels clustered towards the waterline give ~0.1-0.5 %). ``None`` or fewer
        than 2 points marks a dry station (zero coefficients).
    n_panels : int or None
        coarse contours are subdivided to about this many panels (:func:`refine_contour`;
        the given points are kept); None uses the segments as given.
    omega : array_like (nw,)
        circular frequencies, rad/s, > 0.
    rho, g : float
        density, kg/m^3, and gravity, m/s^2.
    irregular : {'lid', 'interpolate', 'none'}
        'lid' (default): extended boundary condition, no irregular frequencies. 'interpolate':
        plain Frank; frequencies where the hull system's conditioning ``s_min/s_max`` dips
        (a local minimum below ``cond_drop`` times its median over the 9 nearest frequencies,
        and its neighbours below that level: an irregular frequency) are replaced by linear interpolation over
        omega from the unflagged ones; expect residual errors of ~0.5 % next to an irregular
        frequency on a coarse grid. 'none': plain Frank, flagged frequencies only reported.
    n_lid : int, optional
        lid panels per half waterline (default ~0.35 of the hull panels).
    energy_tol : float
        relative tolerance of the energy check ``b_kk = rho w |C_k|^2`` (sway, heave; relative
        to the larger of the local value and 1 % of the peak over omega); failures are
        reported in the attribute ``energy_check``.
    cond_drop : float
        see ``irregular``.
    potentials : bool
        also return, per station, the :func:`frank_section` solution with its panels and
        panel potentials (None for a dry station), for the Haskind diffraction
        (:func:`seakeep.hydro.haskind.section_potentials`).
    kernel : {'numba', 'numpy'}, optional
        compiled wave influences or the numpy reference path (see :func:`frank_section`);
        default ``$SEAKEEP_KERNEL``, else numba.

    Returns
    -------
    xarray.Dataset (and the list of station solutions with ``potentials``)
        the layout of :func:`seakeep.hydro.sectional.sectional_dataset`, ``method='frank'``,
        roll about O. Attributes: ``irregular`` (the mode), ``irregular_frequencies`` (per
        station index, the flagged frequencies, or 'none'), ``energy_check`` ('passed' with the
        largest mismatch, or the failures).
    """
    if irregular not in IRREGULAR_MODES:
        raise CaseError(f"irregular must be one of {', '.join(IRREGULAR_MODES)}, got "
                        f"{irregular!r}", key="irregular")
    xs = np.atleast_1d(np.asarray(x, dtype=float))
    contours = list(contours)
    nx = len(contours)
    if xs.shape != (nx,):
        raise ValueError(f"x must have one value per contour ({nx}), got shape {xs.shape}")
    om = np.atleast_1d(np.asarray(omega, dtype=float))
    if om.ndim != 1 or om.size == 0 or not np.all(np.isfinite(om)) or np.any(om <= 0):
        raise CaseError("omega must be a non-empty 1-D array of finite frequencies > 0 rad/s",
                        key="omega")
    if not (rho > 0 and g > 0):
        raise ValueError(f"rho and g must be positive, got {rho!r}, {g!r}")
    nw = om.size
    pairs = ("22", "24", "44", "33")
    a = {p: np.zeros((nx, nw)) for p in pairs}
    b = {p: np.zeros((nx, nw)) for p in pairs}
    a_inf = {p: np.zeros(nx) for p in pairs}
    beam, draught, area = np.zeros(nx), np.zeros(nx), np.zeros(nx)
    status, flagged, energy_fail = [], [], []
    solved: dict = {}
    per_station: list = []
    worst = 0.0
    for i, c in enumerate(contours):
        yz = _as_yz(c, i)
        if yz is None:
            status.append("dry")
            per_station.append(None)
            continue
        y, z = panel_contour(*yz, index=i)
        if n_panels is not None:
            y, z = refine_contour(y, z, int(n_panels))
        # identical stations (a parallel middle body) are solved once
        key = (y.tobytes(), z.tobytes())
        if key not in solved:
            solved[key] = frank_section(y, z, om, g, lid=(irregular == "lid"), n_lid=n_lid,
                                        potentials=potentials, kernel=kernel)
        sol = solved[key]
        per_station.append(sol)
        status.append("ok")
        beam[i], draught[i], area[i] = sol["beam"], sol["draught"], sol["area"]
        I = {"33": sol["I33"], "22": sol["I22"], "44": sol["I44"],
             "24": 0.5 * (sol["I24"] + sol["I42"])}
        for p in pairs:
            a[p][i] = -rho * I[p].real
            b[p][i] = rho * om * I[p].imag
        a_inf["33"][i] = -rho * sol["Iinf33"]
        a_inf["22"][i] = -rho * sol["Iinf22"]
        a_inf["44"][i] = -rho * sol["Iinf44"]
        a_inf["24"][i] = -rho * 0.5 * (sol["Iinf24"] + sol["Iinf42"])
        mismatch = np.zeros(nw)
        for mode in ("2", "3"):
            bp = b[mode * 2][i]
            bf = rho * om * np.abs(sol[f"C{mode}"]) ** 2
            # relative to the local damping, but not below 1 % of its peak over omega: the
            # damping of a deep section in heave at high frequency is exponentially small
            scale = np.maximum(np.maximum(np.abs(bf), np.abs(bp)), 0.01 * bf.max(initial=0.0))
            mismatch = np.maximum(mismatch, np.abs(bp - bf) / np.maximum(scale, 1e-300))
        bad_e = mismatch > energy_tol
        worst = max(worst, float(mismatch[~bad_e].max(initial=0.0)))
        if np.any(bad_e):
            energy_fail.append(f"station {i}: omega = "
                               + ", ".join(f"{w:.4g}" for w in om[bad_e]) + " rad/s")
        if irregular != "lid":
            bad = np.zeros(nw, bool)
            for key in ("rcond_s", "rcond_a"):
                # against the local background (median of +-4 frequencies): the conditioning
                # drifts slowly with omega, an irregular frequency is a sharp dip
                r = sol[key]
                win = np.lib.stride_tricks.sliding_window_view(np.pad(r, 4, mode="edge"), 9)
                rc = r / np.median(win, axis=-1)
                # a dip of the conditioning: a local minimum below cond_drop, and the
                # neighbours that are still below it
                lo = np.r_[np.inf, rc[:-1]]
                hi = np.r_[rc[1:], np.inf]
                bad |= (rc < cond_drop) & (rc <= lo) & (rc <= hi)
                bad |= (rc < cond_drop) & ((np.r_[False, bad[:-1]]) | (np.r_[bad[1:], False]))
            if np.any(bad):
                flagged.append(f"station {i}: omega = "
                               + ", ".join(f"{w:.4g}" for w in om[bad]) + " rad/s")
                if irregular == "interpolate":
                    good = ~bad
                    if good.sum() < 2:
                        raise CaseError(f"station {i}: almost every frequency is irregular; "
                                        "use irregular = 'lid'")
                    for p in pairs:
                        for arr in (a[p], b[p]):
                            arr[i, bad] = np.interp(om[bad], om[good], arr[i, good])
    energy = ("passed (largest mismatch " + f"{100 * worst:.3g} %)" if not energy_fail
              else "failed at " + "; ".join(energy_fail))
    ds = sectional_dataset(
        xs, om, beam, draught, area, a, b, a_inf, status, method="frank", rho=rho, g=g,
        roll_reference_z=0.0,
        attrs={"irregular": irregular,
               "irregular_frequencies": ("none (extended boundary condition)"
                                         if irregular == "lid" else
                                         ("; ".join(flagged) if flagged else "none")
                                         + (" (interpolated)" if flagged and
                                            irregular == "interpolate" else "")),
               "energy_check": energy, "energy_tol": float(energy_tol),
               "method_reference": "Frank (1967) close-fit pulsating sources, panel-averaged "
                                   "(flux) boundary conditions"
                                   + (", extended boundary condition (lid)"
                                      if irregular == "lid" else "")})
    return (ds, per_station) if potentials else ds
