"""Radiation coefficients of Lewis-form sections by the Ursell-Tasai multipole method.

The Lewis map itself (eq L1-L3), its validity range and the one policy for sections outside
it (clipped to the nearest valid Lewis form, status ``'clipped'``, one warning naming the
stations) live in :mod:`seakeep.hydro.section_geometry`, shared with the Froude-Krylov
contours and Ikeda's eddy damping.

Multipole solution (Ursell 1949; Tasai 1959, 1961; Porter 1960; de Jong 1973)
-----------------------------------------------------------------------------
Deep water, free-surface condition ``phi_z = K phi`` on ``z = 0`` with ``K = w^2/g``. In the
mapped plane the condition reads ``e^-alpha d(phi)/d(theta) = K M (1 - a1 e^-2a - 3 a3 e^-4a) phi``
on ``theta = pi/2``; the wave-free multipoles that satisfy it are (derived here, m >= 1)::

    symmetric (heave):  e^{-2m a} cos 2m t + KM [ e^{-(2m-1)a} cos(2m-1)t / (2m-1)
                        + a1 e^{-(2m+1)a} cos(2m+1)t / (2m+1) - 3 a3 e^{-(2m+3)a} cos(2m+3)t / (2m+3) ]
    antisymmetric:      e^{-(2m+1)a} sin(2m+1)t + KM [ e^{-2m a} sin 2m t / (2m)
                        + a1 e^{-(2m+2)a} sin(2m+2)t / (2m+2) - 3 a3 e^{-(2m+4)a} sin(2m+4)t / (2m+4) ]

(a = alpha, t = theta, theta from the downward vertical). They are completed by the wave
source at O for heave and the horizontal wave dipole at O (its y-derivative) for sway/roll,
``h - i pi exp(Kz) cos(Ky)`` with h the standing-wave source of
:func:`seakeep.hydro.sectional.wave_source` (outgoing: far field ``-i pi exp(Kz - iK|y|)``).
The complex coefficients follow from the body condition ``d(phi)/d(alpha) = d(x_k)/d(alpha)``
(the mode's generalised normal times ``|dw/dzeta|``) in the least-squares sense on Gauss points
in theta (a Galerkin projection); forces from eq (1) of :mod:`seakeep.hydro.sectional`.
This multipole expansion has no irregular frequencies. The series converges like ``r^(2N)``,
r the distance of O's preimage from the map origin (:func:`required_terms`): 20 terms for usual
sections, up to 160 for very slender or very flat ones (H0 from ~0.02 to ~30), chosen per
section; beyond that (e.g. H0 = 100) the Lewis form is solved with the panel method of
:mod:`seakeep.hydro.frank` on its exact contour.

Infinite frequency (``phi = 0`` on ``z = 0``; derived here from (L1) with the odd-cosine /
even-sine series and the sums ``sum 2k/(4k^2-1)^2 = 1/4``, ``sum 2k/((4k^2-1)(4k^2-9)) = -1/12``,
``sum 2k/(4k^2-9)^2 = 19/108``)::

    a33_inf = (rho pi/2) M^2 [(1 + a1)^2 + 3 a3^2]
    a22_inf = (2 rho M^2/pi) [(1 - a1)^2 + 2 a3 (1 - a1) + (19/3) a3^2]
    a44_inf = rho pi M^4 [a1^2 (1 + a3)^2 + 2 a3^2]                 (about O)
    a24_inf = -rho M^3 [a1 (1 + a3) (4 (1 - a1)/3 + 12 a3/5) + a3 (8 (1 - a1)/15 - 24 a3/7)]

(a semicircle: ``a22_inf = 2 rho R^2 / pi``, ``a44_inf = a24_inf = 0`` about its centre).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..constants import RHO, G
from ..schema import CaseError
from .frank import frank_section
from .section_geometry import lewis_parameters, lewis_points
from .sectional import sectional_dataset, wave_source

__all__ = [
    "lewis_infinite_frequency",
    "lewis_radiation",
    "multipole_field",
    "required_terms",
    "ursell_tasai",
]

_PI = np.pi
_FALLBACK_PANELS = 80


def lewis_infinite_frequency(a1, a3, M, rho: float = RHO) -> dict[str, np.ndarray]:
    """Infinite-frequency sectional added mass of Lewis forms in closed form, roll about O.

    See the module docstring for the formulas (derived from the map, checked against the
    high-frequency limit of :func:`ursell_tasai` in the tests). Returns a dict with keys
    ``'22', '24', '44', '33'`` (kg/m, kg, kg m, kg/m).
    """
    a1, a3, M = (np.asarray(v, dtype=float) for v in (a1, a3, M))
    return {
        "33": 0.5 * rho * _PI * M**2 * ((1.0 + a1) ** 2 + 3.0 * a3**2),
        "22": 2.0 * rho * M**2 / _PI * ((1.0 - a1) ** 2 + 2.0 * a3 * (1.0 - a1)
                                         + 19.0 / 3.0 * a3**2),
        "44": rho * _PI * M**4 * (a1**2 * (1.0 + a3) ** 2 + 2.0 * a3**2),
        "24": -rho * M**3 * (a1 * (1.0 + a3) * (4.0 * (1.0 - a1) / 3.0 + 12.0 * a3 / 5.0)
                             + a3 * (8.0 * (1.0 - a1) / 15.0 - 24.0 * a3 / 7.0)),
    }


def _gauss(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.25 * _PI * (x + 1.0), 0.25 * _PI * w


def _multipoles(a1, a3, th, N):
    """Multipole values P and alpha-derivatives D on alpha = 0 as ``X0 + KM X1``.

    Returns ``{'s': (P0, P1, D0, D1), 'a': (...)}`` with ``P0, D0`` of shape (nq, N) and
    ``P1, D1`` of shape (ns, nq, N); 's' symmetric (heave), 'a' antisymmetric (sway/roll).
    """
    m = np.arange(1, N + 1)
    ks = np.arange(2 * N + 6)[:, None]
    cs, sn = np.cos(ks * th), np.sin(ks * th)     # (2N+6, nq)
    A1, A3 = a1[:, None, None], a3[:, None, None]
    out = {}
    for sym, tr, lead, low in (("s", cs, 2 * m, 2 * m - 1), ("a", sn, 2 * m + 1, 2 * m)):
        P0 = tr[lead].T
        D0 = -lead * P0
        t_lo, t_mid, t_hi = tr[low].T[None], tr[low + 2].T[None], tr[low + 4].T[None]
        P1 = t_lo / low + A1 * t_mid / (low + 2) - 3 * A3 * t_hi / (low + 4)
        D1 = -t_lo - A1 * t_mid + 3 * A3 * t_hi
        out[sym] = (P0, P1, D0, D1)
    return out


def multipole_field(a1: float, a3: float, KM: float, zeta, N: int, sym: str) -> np.ndarray:
    """The wave-free multipoles of the module docstring at mapped points ``zeta`` (|zeta| >= 1).

    With ``i zeta = exp(alpha + i theta)``: ``e^{-n alpha} cos(n theta) = Re (i zeta)^-n`` and
    ``e^{-n alpha} sin(n theta) = -Im (i zeta)^-n``. Returns an array (..., N) for m = 1..N;
    ``sym`` is 's' (heave) or 'a' (sway/roll). Used by the tests to check the free-surface
    condition in physical coordinates.
    """
    iz = 1j * np.asarray(zeta, dtype=complex)[..., None]
    m = np.arange(1, N + 1)
    if sym == "s":
        def t(n):
            return (iz ** (-n)).real
        lead, low = 2 * m, 2 * m - 1
    elif sym == "a":
        def t(n):
            return -(iz ** (-n)).imag
        lead, low = 2 * m + 1, 2 * m
    else:
        raise ValueError(f"sym must be 's' or 'a', got {sym!r}")
    return t(lead) + KM * (t(low) / low + a1 * t(low + 2) / (low + 2)
                           - 3 * a3 * t(low + 4) / (low + 4))


def ursell_tasai(a1, a3, KM, n_terms: int = 20, n_points: int | None = None,
                 residual: bool = False, chunk: int = 1024) -> dict[str, np.ndarray]:
    """Nondimensional multipole solution for Lewis forms (M = 1, unit velocities).

    Parameters
    ----------
    a1, a3 : (ns,) arrays
        Lewis coefficients (valid maps).
    KM : (ns, nw) array
        ``K M = w^2 M / g`` (> 0).
    n_terms : int
        multipoles per symmetry class.
    n_points : int, optional
        Gauss points in theta on (0, pi/2) (default ``n_terms + 16``).
    residual : bool
        also return the relative rms residual of the body condition per mode.
    chunk : int
        (section, frequency) problems solved together; bounds the memory and keeps the
        batched linear algebra in cache.

    Returns
    -------
    dict of (ns, nw) arrays
        ``I33, I22, I24, I42, I44`` (complex): ``oint phi_j n_k ds`` over the full contour for
        the potential per unit velocity (``I24``: potential of roll, normal of sway); eq (1) of
        :mod:`seakeep.hydro.sectional` turns them into a, b. ``C3, C2, C4`` (complex): far-field
        amplitude of the potential, ``phi -> C exp(Kz - iK|y|)`` on the y > 0 side (for
        sway/roll the y < 0 side has -C). With ``residual``, ``res3, res2, res4`` (real).
    """
    a1 = np.atleast_1d(np.asarray(a1, dtype=float))
    a3 = np.atleast_1d(np.asarray(a3, dtype=float))
    KM = np.asarray(KM, dtype=float)
    if KM.ndim != 2 or KM.shape[0] != a1.size or a3.shape != a1.shape:
        raise ValueError("KM must be (ns, nw) with ns = len(a1) = len(a3)")
    if not np.all(np.isfinite(KM)) or np.any(KM <= 0):
        raise ValueError("KM must be finite and > 0")
    ns, nw = KM.shape
    N = int(n_terms)
    if N < 1:
        raise ValueError(f"n_terms must be >= 1, got {n_terms}")
    nq = int(n_points) if n_points is not None else N + 16
    if nq < N + 2:
        raise ValueError(f"n_points must exceed n_terms + 1, got {nq}")
    th, wq = _gauss(nq)
    s1, s3, c1, c3 = np.sin(th), np.sin(3 * th), np.cos(th), np.cos(3 * th)
    A1, A3 = a1[:, None], a3[:, None]
    # contour (M = 1) and d/d(alpha) of (y, z) on alpha = 0 (= |dw/dzeta| times the normal)
    y = (1 + A1) * s1 - A3 * s3
    z = -((1 - A1) * c1 + A3 * c3)
    ya = (1 - A1) * s1 + 3 * A3 * s3
    za = -((1 + A1) * c1 - 3 * A3 * c3)
    f = {"3": za, "2": ya, "4": y * za - z * ya}   # (ns, nq): body condition per mode
    w = y + 1j * z
    wa = ya + 1j * za
    mp = _multipoles(a1, a3, th, N)
    groups = {"s": ("3",), "a": ("2", "4")}
    pre = {}
    for sym, modes in groups.items():
        P0, P1, D0, D1 = mp[sym]
        F = np.stack([f[mo] for mo in modes], axis=-1)            # (ns, nq, nm)
        # the multipole block of the weighted normal equations is quadratic in KM
        pre[sym] = dict(
            F=F, P0=P0, P1=P1, D0=D0, D1=D1,
            G0=np.einsum("q,qi,qj->ij", wq, D0, D0),
            G1=(lambda g: g + np.swapaxes(g, 1, 2))(np.einsum("q,qi,sqj->sij", wq, D0, D1)),
            G2=np.einsum("q,sqi,sqj->sij", wq, D1, D1),
            R0=np.einsum("q,qi,sqm->sim", wq, D0, F),
            R1=np.einsum("q,sqi,sqm->sim", wq, D1, F),
            # oint phi_j n_k ds = 2 int_0^{pi/2} phi_j f_k d(theta) (same parity both halves)
            Pf0=2 * np.einsum("q,qi,sqm->sim", wq, P0, F),
            Pf1=2 * np.einsum("q,sqi,sqm->sim", wq, P1, F),
        )
    keys = ["I33", "C3", "I22", "I24", "I42", "I44", "C2", "C4"]
    out = {k: np.empty(ns * nw, dtype=complex) for k in keys}
    if residual:
        out.update({k: np.empty(ns * nw) for k in ("res3", "res2", "res4")})
    sec_all = np.repeat(np.arange(ns), nw)
    K_all = KM.ravel()
    for lo in range(0, ns * nw, chunk):
        sec = sec_all[lo:lo + chunk]
        Kp = K_all[lo:lo + chunk]
        Kq = Kp[:, None]
        wp, wap = w[sec], wa[sec]
        # wave source and horizontal wave dipole at O, y >= 0 half (exact parity elsewhere)
        E, dE = wave_source(wp, Kq)
        ddE = -1j * Kq * dE + 1.0 / wp**2
        ew = np.exp(-1j * Kq * wp)                  # exp(Kz)(cos Ky - i sin Ky), potential plane
        # below, "- 1j *" is the time-harmonic i: the regular wave pi exp(Kz) cos(Ky) enters
        # with -i so that the combination radiates (far field -i pi exp(Kz - iK|y|))
        sing = {
            "s": (E.real - 1j * (_PI * ew.real),
                  (dE * wap).real - 1j * (_PI * (-1j * Kq * ew * wap).real)),
            "a": (dE.real - 1j * (_PI * (-1j * Kq * ew).real),
                  (ddE * wap).real - 1j * (_PI * (-(Kq**2) * ew * wap).real)),
        }
        for sym, modes in groups.items():
            q = pre[sym]
            sval, sder = sing[sym]
            F = q["F"][sec]                                           # (c, nq, nm)
            Kc = Kp[:, None, None]
            Gmm = q["G0"][None] + Kc * q["G1"][sec] + Kc**2 * q["G2"][sec]
            Rm = q["R0"][sec] + Kc * q["R1"][sec]                     # (c, N, nm)
            sc = np.conj(sder) * wq
            Dm = q["D0"][None] + Kc * q["D1"][sec]                    # (c, nq, N)
            Gsm = np.einsum("cq,cqi->ci", sc, Dm)
            Gss = np.einsum("cq,cq->c", sc, sder).real
            Rs = np.einsum("cq,cqm->cm", sc, F)
            # Schur complement on the real multipole block (Jacobi-scaled): p = Y1 - Y2 A
            dg = np.sqrt(np.einsum("cii->ci", Gmm))
            rhs = np.concatenate([Rm, np.conj(Gsm).real[..., None],
                                  np.conj(Gsm).imag[..., None]], axis=-1) / dg[..., None]
            Y = np.linalg.solve(Gmm / (dg[:, :, None] * dg[:, None, :]), rhs) / dg[..., None]
            nm = len(modes)
            Y1 = Y[..., :nm]
            Y2 = Y[..., nm] + 1j * Y[..., nm + 1]
            A = (Rs - np.einsum("ci,cim->cm", Gsm, Y1)) / (Gss - np.einsum("ci,ci->c", Gsm, Y2))[:, None]
            pcoef = Y1 - Y2[..., None] * A[:, None, :]                # (c, N, nm)
            Vs_f = 2 * np.einsum("q,cq,cqm->cm", wq, sval, F)
            Pf = q["Pf0"][sec] + Kc * q["Pf1"][sec]                   # (c, N, nk)
            # I[k, j] = oint phi_j f_k
            I = A[:, None, :] * Vs_f[:, :, None] + np.einsum("cik,cij->ckj", Pf, pcoef)
            sl = slice(lo, lo + len(sec))
            for kk, mk in enumerate(modes):
                for jj, mj in enumerate(modes):
                    out[f"I{mk}{mj}"][sl] = I[:, kk, jj]
            for jj, mj in enumerate(modes):
                out[f"C{mj}"][sl] = (-1j * _PI * A[:, jj]) if sym == "s" else (-_PI * Kp * A[:, jj])
                if residual:
                    r = sder * A[:, jj, None] + np.einsum("cqi,ci->cq", Dm, pcoef[..., jj])
                    r = r - F[..., jj]
                    num = np.sqrt(np.einsum("q,cq->c", wq, np.abs(r) ** 2))
                    den = np.sqrt(np.einsum("q,cq->c", wq, F[..., jj] ** 2))
                    # a mode without normal velocity (roll of a circle about its centre) has
                    # the trivial solution: report its absolute residual
                    out[f"res{mj}"][sl] = num / np.where(den > 0, den, 1.0)
    return {k: v.reshape(ns, nw) for k, v in out.items()}


def required_terms(a1, a3, n_min: int = 20, n_max: int = 160, tol: float = 1e-5) -> np.ndarray:
    """Multipoles needed per section, from where the wave source at O sits in the map plane.

    The source at O is singular at the preimage of w = 0, ``zeta^4 + a1 zeta^2 + a3 = 0``,
    inside the unit circle; the multipole series (powers ``zeta^-2m``) then converges like
    ``r^(2N)`` with ``r = |zeta_O|``. For usual sections r < 0.75 and 20 terms are plenty; for
    slender (H0 -> 0) or flat (H0 -> inf) sections r -> 1 (O lies close to the contour) and
    many more are needed: ``N = ln(tol) / (2 ln r)``, rounded up to a multiple of 10 and
    clipped to ``[n_min, n_max]``.
    """
    a1 = np.asarray(a1, dtype=float)
    a3 = np.asarray(a3, dtype=float)
    disc = np.sqrt((a1 * a1 - 4 * a3).astype(complex))
    t = np.maximum(np.abs(0.5 * (-a1 + disc)), np.abs(0.5 * (-a1 - disc)))
    r = np.sqrt(np.clip(t, 1e-12, 1 - 1e-12))
    need = np.ceil(np.log(tol) / (2 * np.log(r)) / 10.0) * 10
    return np.clip(need, n_min, n_max).astype(int)


def lewis_radiation(x, beam, draught, area, omega, rho: float = RHO, g: float = G,
                       n_terms: int = 20, *, max_terms: int = 160, n_points: int | None = None,
                       min_fraction: float = 1e-3, warn: bool = True) -> xr.Dataset:
    """Sectional added mass and damping of Lewis forms (Ursell-Tasai multipoles).

    Parameters
    ----------
    x : array_like (nx,)
        station positions, m (only stored).
    beam, draught, area : array_like (nx,)
        waterline beam B, draught T (m) and immersed area S (m^2) of each section.
    omega : array_like (nw,)
        circular frequencies, rad/s, all > 0.
    rho, g : float
        water density, kg/m^3, and gravity, m/s^2.
    n_terms, max_terms : int
        least and largest number of multipoles per symmetry class; each section gets
        :func:`required_terms` in between (20 for usual sections, < 0.1 % change against 40;
        ~120 for H0 = 0.05 or H0 = 20, where O is close to the contour; 160 still converges
        for H0 = 0.02 or 30). A section that would need more than ``2 max_terms`` (e.g.
        H0 = 100) is computed by :func:`seakeep.hydro.frank.frank_section` on its exact Lewis
        contour (80 panels) and listed in the attribute ``panel_fallback``.
    n_points : int, optional
        Gauss points on the quarter contour (default ``N + 16``).
    min_fraction : float
        see :func:`lewis_parameters`.
    warn : bool
        warn (once, naming the stations) about sections outside the Lewis range; they get
        the nearest valid Lewis form and status ``'clipped'`` either way.

    Returns
    -------
    xarray.Dataset
        the layout of :func:`seakeep.hydro.sectional.sectional_dataset`, ``method='lewis'``,
        roll about O (``roll_reference_z = 0``); ``a24 = (a24 + a42)/2`` of the solution (the
        two agree to the truncation error). Dry/tiny sections have zero coefficients.
    """
    xs = np.atleast_1d(np.asarray(x, dtype=float))
    nx = np.atleast_1d(np.asarray(beam, dtype=float)).size
    if xs.shape != (nx,):
        raise ValueError(f"x must have one value per section ({nx}), got shape {xs.shape}")
    lm = lewis_parameters(beam, draught, area, min_fraction=min_fraction, stations=xs,
                          warn=warn)
    om = np.atleast_1d(np.asarray(omega, dtype=float))
    if om.ndim != 1 or om.size == 0 or not np.all(np.isfinite(om)) or np.any(om <= 0):
        raise CaseError("omega must be a non-empty 1-D array of finite frequencies > 0 rad/s "
                        "(the sectional coefficients are singular at 0; infinite frequency is "
                        "given separately as a*_inf)", key="omega")
    if not (rho > 0 and g > 0):
        raise ValueError(f"rho and g must be positive, got {rho!r}, {g!r}")
    wet = lm.M > 0
    a = {p: np.zeros((nx, om.size)) for p in ("22", "24", "44", "33")}
    b = {p: np.zeros((nx, om.size)) for p in ("22", "24", "44", "33")}
    a_inf = {p: np.zeros(nx) for p in ("22", "24", "44", "33")}
    nterms = np.zeros(nx, dtype=int)
    need = np.zeros(nx, dtype=int)
    need[wet] = required_terms(lm.a1[wet], lm.a3[wet], n_terms, 10**6)
    # far beyond max_terms (H0 above ~50, or extremely slender) the series is hopeless: such a
    # Lewis form is solved by the panel method on its exact contour instead
    fallback = wet & (need > 2 * max_terms)
    multipole = wet & ~fallback
    nterms[multipole] = np.minimum(need[multipole], max_terms)
    wom = om[None, :]
    for N in np.unique(nterms[multipole]):
        sel = multipole & (nterms == N)
        M = lm.M[sel][:, None]
        KM = om[None, :] ** 2 / g * M
        sol = ursell_tasai(lm.a1[sel], lm.a3[sel], KM, n_terms=int(N),
                           n_points=None if n_points is None else max(n_points, int(N) + 2))
        scale = {"33": M**2, "22": M**2, "24": M**3, "44": M**4}
        for p, I in (("33", sol["I33"]), ("22", sol["I22"]), ("44", sol["I44"]),
                     ("24", 0.5 * (sol["I24"] + sol["I42"]))):
            a[p][sel] = -rho * scale[p] * I.real
            b[p][sel] = rho * wom * scale[p] * I.imag
    if np.any(fallback):
        theta = 0.5 * _PI * np.sin(0.5 * _PI * np.linspace(0.0, 1.0, _FALLBACK_PANELS + 1))
        yf, zf = lewis_points(lm, theta)
        for i in np.nonzero(fallback)[0]:
            y, z = yf[i], zf[i]
            sol = frank_section(y, z, om, g)
            for p, I in (("33", sol["I33"]), ("22", sol["I22"]), ("44", sol["I44"]),
                         ("24", 0.5 * (sol["I24"] + sol["I42"]))):
                a[p][i] = -rho * I.real
                b[p][i] = rho * om * I.imag
    if np.any(wet):
        inf = lewis_infinite_frequency(lm.a1[wet], lm.a3[wet], lm.M[wet], rho)
        for p in a_inf:
            a_inf[p][wet] = inf[p]
    B = np.atleast_1d(np.asarray(beam, dtype=float))
    T = np.atleast_1d(np.asarray(draught, dtype=float))
    S = np.atleast_1d(np.asarray(area, dtype=float))
    return sectional_dataset(
        xs, om, B, T, S, a, b, a_inf, lm.status, method="lewis", rho=rho, g=g,
        roll_reference_z=0.0,
        attrs={"n_terms": nterms,
               "panel_fallback": ("none" if not np.any(fallback) else
                                  "stations " + ", ".join(str(i) for i in np.nonzero(fallback)[0])
                                  + f": Frank on the exact Lewis contour ({_FALLBACK_PANELS} "
                                  "panels)"),
               "lewis_a1": lm.a1, "lewis_a3": lm.a3, "lewis_M": lm.M,
               "method_reference": "Lewis forms with Ursell-Tasai multipoles (de Jong 1973)"})
