"""Compiled (numba) wave-source influences of the Frank close-fit method.

The same closed-form panel influences as :func:`seakeep.hydro.frank._source_E` and
:func:`seakeep.hydro.frank._wave_terms` (docs/theory.md §4.1), in one pass per frequency over
the node pairs: small node tables (nodes x nodes) of the parts of ``F1 = E + ln u`` whose
second differences over the panel ends do not vanish (see :func:`_node_entry`), and those
differences written straight into the rows of the systems of the symmetric and the
antisymmetric problem, so none of the (frequencies, nodes, nodes) temporaries of the numpy
path is built. Written that way the tables are O(s^2) remainders rather than O(ln K) values
that cancel, which keeps the mean potentials accurate at the lowest frequencies, where the
numpy path loses up to ~1e-16/K^2 of them (1e-6 at K = 2.5e-5 1/m).

The exponential integral is :func:`scaled_e1`, ``exp(s) E1(s)`` written out here (scipy's
``exp1`` is a library call per element and was most of the set-up time):

- ``|s| + Re s < 4`` and ``|s| <= 50`` (a parabola around the negative real axis, the whole
  of ``|s| < 2``): the convergent series ``E1(s) = -gamma - ln s - sum_k (-s)^k/(k k!)``
  (DLMF 6.6.2). Its terms grow to about ``exp(|s|)`` while the sum is about
  ``exp(-Re s)/|s|``: the cancellation factor ``exp(|s| + Re s)`` stays below 55;
- ``|s| > 50``: the asymptotic series ``sum_n (-1)^n n!/s^(n+1)`` (DLMF 6.12.1), summed to
  its smallest term (below ``50!/50^50 ~ 1e-21`` relative; on the negative real axis it
  leaves out ``-+ i pi exp(s)``, below 1e-20 of the value there, as the reference does);
- the rest: the continued fraction ``exp(s) E1(s) = 1/(s+1- 1/(s+3- 4/(s+5- ...)))``
  (DLMF 6.9.1, even contraction), evaluated bottom-up with a depth from its convergence rate:
  the error falls like ``exp(-4 sqrt(n) Re sqrt(s))`` and ``Re sqrt(s) = sqrt((|s| + Re s)/2)``,
  which is why the series takes the region where ``|s| + Re s`` is small.

Against 40-digit values it is within 4e-15 over the closed left half plane (scipy's ``exp1``
within 5e-15). On the negative real axis the sign of a zero imaginary part selects the side
of the branch cut (``ln s`` from ``atan2``), as for scipy's ``exp1`` that the reference path
calls. The numpy implementation remains the reference (``SEAKEEP_KERNEL=numpy``, see
:mod:`seakeep.jit`); ``tests/test_frank_kernel.py`` compares the two.
"""

from __future__ import annotations

import math

import numpy as np

from ..jit import numba_module, timed_compile

nb = numba_module()

__all__ = ["scaled_e1", "scaled_e1_array", "wave_systems", "wave_systems_compiled"]

_FM = {"contract"}  # fused multiply-add: no reassociation, so every sum is as written
_EULER = 0.57721566490153286061
_SERIES_PARABOLA = 4.0
_ASYMPTOTIC_R = 50.0
_EPS2 = 1e-34      # (relative size of the last term added)^2
_CF_DEPTH = 100.0  # depth n = _CF_DEPTH / (Re sqrt s)^2: error ~ exp(-4 sqrt(n) Re sqrt s)


_INV = np.array([1.0 / k if k else 0.0 for k in range(402)])
_STEP2 = np.array([1.0 / ((k + 1) * (k + 2)) for k in range(402)])   # t_{k+2} = t_k s^2 _STEP2[k]


@nb.njit(cache=True, inline="always", fastmath=_FM)
def _series_sums(x, y):
    """For ``s = x + iy``: ``A = sum_{k>=2} (-s)^k/(k k!)`` (so that
    ``-(E1(s) + gamma + ln s) = A - s``, DLMF 6.6.2) and, for ``|s| < 1``,
    ``B = sum_{k>=2} s^k/k! = exp(s) - 1 - s``; each to its last significant term (B is 0
    for ``|s| >= 1``, where the caller forms it directly). The even and the odd terms are
    two independent recurrences in ``s^2`` (twice the instruction-level parallelism of one
    chain); real arithmetic, as a complex division is a library call."""
    qr, qi = x * x - y * y, 2.0 * x * y          # s^2
    er, ei = 0.5 * qr, 0.5 * qi                  # (-s)^k / k!, k even (from 2)
    orr, oi = -(qr * x - qi * y) / 6.0, -(qr * y + qi * x) / 6.0   # k odd (from 3)
    ar, ai = 0.0, 0.0
    br, bi = 0.0, 0.0
    small = x * x + y * y < 1.0
    for k in range(2, 400, 2):
        c0, c1 = _INV[k], _INV[k + 1]
        ur, ui = er * c0 + orr * c1, ei * c0 + oi * c1
        ar += ur
        ai += ui
        tr, ti = orr * c1, oi * c1
        done = tr * tr + ti * ti <= _EPS2 * (ar * ar + ai * ai)
        if small:
            br += er - orr
            bi += ei - oi
            done = done and orr * orr + oi * oi <= _EPS2 * (br * br + bi * bi)
        if done:
            break
        d0, d1 = _STEP2[k], _STEP2[k + 1]
        er, ei = (er * qr - ei * qi) * d0, (er * qi + ei * qr) * d0
        orr, oi = (orr * qr - oi * qi) * d1, (orr * qi + oi * qr) * d1
    return ar, ai, br, bi


@nb.njit(cache=True, inline="always", fastmath=_FM)
def _cf_scaled(x, y, r):
    """``exp(s) E1(s)`` by the even continued fraction, bottom-up, depth from the rate."""
    rs2 = 0.5 * (r + x)                  # (Re sqrt s)^2
    n = int(_CF_DEPTH / rs2) + 8
    tr, ti = 0.0, 0.0
    for k in range(n, 0, -1):
        dr, di = x + (2 * k + 1) - tr, y - ti
        q = (k * k) / (dr * dr + di * di)
        tr, ti = dr * q, -di * q
    dr, di = x + 1.0 - tr, y - ti
    q = 1.0 / (dr * dr + di * di)
    return dr * q, -di * q


@nb.njit(cache=True, inline="always", fastmath=_FM)
def _asymptotic(x, y):
    """``sum_n (-1)^n n!/s^(n+1)``, to its smallest term."""
    q = 1.0 / (x * x + y * y)
    vr, vi = x * q, -y * q               # 1/s
    tr, ti = vr, vi
    ar, ai = vr, vi
    prev = tr * tr + ti * ti
    for n in range(1, 200):
        tr, ti = -n * (tr * vr - ti * vi), -n * (tr * vi + ti * vr)
        a = tr * tr + ti * ti
        if a > prev:
            break
        ar += tr
        ai += ti
        if a <= _EPS2 * (ar * ar + ai * ai):
            break
        prev = a
    return ar, ai


@nb.njit(cache=True, fastmath=_FM)
def scaled_e1(s):
    """``exp(s) E1(s)`` (principal branch; the sign of a zero ``Im s`` on the negative real
    axis picks the side of the cut). See the module docstring for the three regions."""
    x, y = s.real, s.imag
    r = math.hypot(x, y)
    if r == 0.0:
        return complex(math.inf, 0.0)
    if r > _ASYMPTOTIC_R:
        ar, ai = _asymptotic(x, y)
        return complex(ar, ai)
    if r + x < _SERIES_PARABOLA:
        lr, li = math.log(r), math.atan2(y, x)
        ar, ai, _, _ = _series_sums(x, y)
        e = math.exp(x)
        er, ei = e * math.cos(y), e * math.sin(y)
        br, bi = -_EULER - lr - (ar - x), -li - (ai - y)
        return complex(er * br - ei * bi, er * bi + ei * br)
    ar, ai = _cf_scaled(x, y, r)
    return complex(ar, ai)


@nb.njit(cache=True, fastmath=_FM)
def scaled_e1_array(s, out):
    """:func:`scaled_e1` element-wise over a flat complex array (for tests)."""
    for i in range(s.size):
        out[i] = scaled_e1(s[i])


@nb.njit(cache=True, inline="always", fastmath=_FM)
def _log_lhp(ur, ui):
    """ln u with the branch of the lower half plane (a zero imaginary part counts as -0), as
    :func:`seakeep.hydro.frank._log_lhp`."""
    return math.log(math.hypot(ur, ui)), math.atan2(ui if ui != 0.0 else -0.0, ur)


@nb.njit(cache=True, inline="always", fastmath=_FM)
def _node_entry(ur, ui, au, lr, li, K, lnK):
    """``(R, B)`` at one node pair ``u != 0`` (complex, as pairs of floats), given ``|u|``
    and ``ln u`` (which do not depend on K).

    With ``s = -iKu``, ``X = exp(s)`` and ``c0 = -gamma - ln K - i pi/2`` (the value of
    ``F1 = E + ln u`` at u = 0), ``B = X - 1 - s`` and
    ``R = F1 - c0 - s (c0 + 1) + s ln u``: F1 less the part whose second difference over the
    panel ends vanishes or is ``iK D(u ln u)`` (u is a sum of a field-node and a source-node
    term, so D(u) = 0). R and B are O(s^2) and are formed here without the cancellation of
    F1 (O(ln K)) against c0 that costs the numpy path up to ~1/K^2 of its relative accuracy
    in the mean potentials at the lowest frequencies. ``E = X E1(s) - i pi sgn(Re u) X`` as
    :func:`seakeep.hydro.sectional.wave_source`; in the series region
    ``-ln s - i pi sgn(Re u) = -ln K - ln u - i pi/2`` on both sides of ``Re u = 0`` (the sgn
    term cancels the cut of ln s), so ``F1 = X (c0 - S) + (1 - X) ln u`` and
    ``R = (c0 - ln u) B - X A + s (s + B)`` (A, B of :func:`_series_sums`).
    """
    sx, sy = K * ui, -(K * ur)
    e = math.exp(sx)
    xr, xi = e * math.cos(sy), e * math.sin(sy)
    r = K * au
    c0r, c0i = -_EULER - lnK, -0.5 * math.pi
    if r + sx < _SERIES_PARABOLA and r <= _ASYMPTOTIC_R:
        ar, ai, br, bi = _series_sums(sx, sy)
        if not sx * sx + sy * sy < 1.0:                  # the test _series_sums makes
            br, bi = xr - 1.0 - sx, xi - sy
        dr, di = c0r - lr, c0i - li                      # (c0 - ln u) B
        rr = dr * br - di * bi
        ri = dr * bi + di * br
        rr -= xr * ar - xi * ai                          # - X A
        ri -= xr * ai + xi * ar
        tr, ti = sx + br, sy + bi                        # + s (s + B)
        rr += sx * tr - sy * ti
        ri += sx * ti + sy * tr
        return rr, ri, br, bi
    if r > _ASYMPTOTIC_R:
        fr, fi = _asymptotic(sx, sy)
    else:
        fr, fi = _cf_scaled(sx, sy, r)
    pg = math.copysign(math.pi, ur)
    f1r, f1i = fr + pg * xi + lr, fi - pg * xr + li      # F1 = f - i pi sgn X + ln u
    er, ei = c0r + 1.0 - lr, c0i - li                    # R = F1 - c0 - s (c0 + 1 - ln u)
    rr = f1r - c0r - (sx * er - sy * ei)
    ri = f1i - c0i - (sx * ei + sy * er)
    return rr, ri, xr - 1.0 - sx, xi - sy


@nb.njit(cache=True, fastmath=_FM)
def _pair_tables(fnodes, mirror, U, L, H):
    """The frequency-independent node tables: ``u = n_i - conj(c_j)`` for own sources
    (``c_j = n_j``) or mirrored ones (``c_j = -conj(n_j)``, ``u = n_i + n_j``), ``ln u``
    (branch of the lower half plane) and ``H = u ln u - u`` (0 at u = 0)."""
    n = fnodes.size
    for i in range(n):
        for j in range(n):
            u = fnodes[i] + fnodes[j] if mirror else fnodes[i] - fnodes[j].conjugate()
            U[i, j] = u
            if u == 0:
                L[i, j] = 0.0
                H[i, j] = 0.0
                continue
            lr, li = _log_lhp(u.real, u.imag)
            L[i, j] = complex(lr, li)
            H[i, j] = u * L[i, j] - u


@nb.njit(cache=True, fastmath=_FM)
def _fill_tables(U, L, K, mirror, R, B):
    """Node tables R, B of :func:`_node_entry` at wave number K. Each unordered pair is
    evaluated once: the mirrored u is symmetric; for the own sources ``u_ji = -conj(u_ij)``,
    and from ``E(-conj u) = conj E(u)`` and ``ln(-conj u) = conj(ln u) - i pi`` (lower half
    plane) follow ``R_ji = conj R_ij``, ``B_ji = conj B_ij``. Both vanish at u = 0."""
    n = U.shape[0]
    lnK = math.log(K)
    for i in range(n):
        for j in range(i, n):
            u = U[i, j]
            if u == 0:
                R[i, j] = R[j, i] = 0.0
                B[i, j] = B[j, i] = 0.0
                continue
            lu = L[i, j]
            au = math.sqrt(u.real * u.real + u.imag * u.imag)   # only picks the region
            rr, ri, br, bi = _node_entry(u.real, u.imag, au, lu.real, lu.imag,
                                         K, lnK)
            R[i, j] = complex(rr, ri)
            B[i, j] = complex(br, bi)
            if mirror:
                R[j, i] = R[i, j]
                B[j, i] = B[i, j]
            else:
                R[j, i] = complex(rr, -ri)
                B[j, i] = complex(br, -bi)


@nb.njit(cache=True, inline="always", fastmath=_FM)
def _d2(T, p, c):
    """Second difference over the field panel (rows p, p+1) and source panel (c, c+1)."""
    return (T[p + 1, c + 1] - T[p + 1, c]) - (T[p, c + 1] - T[p, c])


@nb.njit(cache=True, fastmath=_FM)
def wave_systems(fnodes, nb, K, A, P):
    """Wave parts of the panel influences of :func:`seakeep.hydro.frank.frank_section`,
    in the layout of its systems.

    ``fnodes`` (nfn,) the field nodes: the hull's ``nb + 1`` (keel to waterline), then, with
    the lid, its ``nl + 1`` (centre plane to the hull); the source panels are the hull panels
    and the lid panels (the joint panel between the two is skipped), each with its mirror
    image (y -> -y). For the symmetric (index 0: own + mirror) and the antisymmetric
    (1: own - mirror) problem, into ``A`` (2, nK, nb + nl, nb + nl) the rows of the system
    matrix (hull panels: the flux through them; lid panels: K times their mean potential)
    and into ``P`` (2, nK, nb, nb + nl) the mean potential on the hull panels, each
    ``-2 h + 2 pi i c`` of the flux through a field panel or of its mean potential, h the
    standing part and c the regular part ``exp(K(z + zeta)) cos(K(y - eta))``, as the numpy
    path's ``-2 comb(h) + 2 i pi comb(c)``; see :func:`seakeep.hydro.frank._wave_terms` for
    the closed forms. With F1 split as in :func:`_node_entry` (``D`` the second difference,
    ``e`` the source panel's direction, ``cf`` the field panel's ``conj(e_f)/l_f``):
    flux of h ``Im[e (D(H) - (i/K) D(R))]``, its mean ``Re[cf e D(R)]/K^2``; flux of c
    ``Im[-e (i/K) D(B)]``, its mean ``Re[cf e D(B)]/K^2`` (``D(X) = D(B)``).
    """
    nfn = fnodes.size
    nfp = nfn - 1
    nsrc = A.shape[3]
    col = np.empty(nsrc, np.int64)
    es = np.empty(nsrc, np.complex128)
    for q in range(nsrc):
        c = q if q < nb else q + 1
        col[q] = c
        d = fnodes[c + 1] - fnodes[c]
        es[q] = d / abs(d)
    cf = np.empty(nfp, np.complex128)
    for p in range(nfp):
        d = fnodes[p + 1] - fnodes[p]
        cf[p] = (d / abs(d)).conjugate() / abs(d)
    Uo = np.empty((nfn, nfn), np.complex128)
    Lo = np.empty_like(Uo)
    Ho = np.empty_like(Uo)
    Um = np.empty_like(Uo)
    Lm = np.empty_like(Uo)
    Hm = np.empty_like(Uo)
    _pair_tables(fnodes, False, Uo, Lo, Ho)
    _pair_tables(fnodes, True, Um, Lm, Hm)
    # K-independent factors: Im[e D(H)] (the part of the flux of h that does not depend on
    # K) and cf e, for the own (0) and the mirrored (1) source panels
    hf = np.empty((2, nfp, nsrc))
    g = np.empty((2, nfp, nsrc), np.complex128)
    for p in range(nfp):
        for q in range(nsrc):
            c = col[q]
            em = -es[q].conjugate()                # the mirror panel's direction
            hf[0, p, q] = (es[q] * _d2(Ho, p, c)).imag
            hf[1, p, q] = (em * _d2(Hm, p, c)).imag
            g[0, p, q] = cf[p] * es[q]
            g[1, p, q] = cf[p] * em
    Ro = np.empty_like(Uo)
    Bo = np.empty_like(Uo)
    Rm = np.empty_like(Uo)
    Bm = np.empty_like(Uo)
    two_pi = 2.0 * math.pi
    for w in range(K.size):
        k = K[w]
        _fill_tables(Uo, Lo, k, False, Ro, Bo)
        _fill_tables(Um, Lm, k, True, Rm, Bm)
        k1 = 1.0 / k
        k2 = k1 * k1
        for p in range(nfp):
            if p == nb:
                continue                                # the hull-lid joint: no panel
            hull = p < nb
            for q in range(nsrc):
                c = col[q]
                a, b = es[q].real, es[q].imag          # e; the mirror's is (-a, b)
                dR = _d2(Ro, p, c)
                dB = _d2(Bo, p, c)
                go = g[0, p, q]
                mh_o = (go.real * dR.real - go.imag * dR.imag) * k2
                mc_o = (go.real * dB.real - go.imag * dB.imag) * k2
                dRm = _d2(Rm, p, c)
                dBm = _d2(Bm, p, c)
                gm = g[1, p, q]
                mh_m = (gm.real * dRm.real - gm.imag * dRm.imag) * k2
                mc_m = (gm.real * dBm.real - gm.imag * dBm.imag) * k2
                m0 = complex(-2.0 * (mh_o + mh_m), two_pi * (mc_o + mc_m))
                m1 = complex(-2.0 * (mh_o - mh_m), two_pi * (mc_o - mc_m))
                if not hull:
                    A[0, w, p - 1, q] = k * m0
                    A[1, w, p - 1, q] = k * m1
                    continue
                P[0, w, p, q] = m0
                P[1, w, p, q] = m1
                # Im[-e (i/K) z] = -Re[e z]/K
                fh_o = hf[0, p, q] - (a * dR.real - b * dR.imag) * k1
                fc_o = -(a * dB.real - b * dB.imag) * k1
                fh_m = hf[1, p, q] + (a * dRm.real + b * dRm.imag) * k1
                fc_m = (a * dBm.real + b * dBm.imag) * k1
                A[0, w, p, q] = complex(-2.0 * (fh_o + fh_m), two_pi * (fc_o + fc_m))
                A[1, w, p, q] = complex(-2.0 * (fh_o - fh_m), two_pi * (fc_o - fc_m))

_READY: list = []


def wave_systems_compiled(fnodes, nb: int, K, nsrc: int):
    """``(A, P)`` of :func:`wave_systems`: the wave parts of the system matrices
    (2, nK, nsrc, nsrc) and of the hull panels' mean potentials (2, nK, nb, nsrc), index 0
    the symmetric, 1 the antisymmetric problem; the compiled equivalent of
    :func:`seakeep.hydro.frank._wave_influences` with the rows :func:`frank_section` uses.
    The first call is timed (:func:`seakeep.jit.compile_report`, name
    ``frank_wave_systems``)."""
    fnodes = np.ascontiguousarray(fnodes, dtype=np.complex128)
    K = np.ascontiguousarray(K, dtype=np.float64)
    nsrc, nb = int(nsrc), int(nb)
    A = np.empty((2, K.size, nsrc, nsrc), np.complex128)
    P = np.empty((2, K.size, nb, nsrc), np.complex128)
    if _READY:
        wave_systems(fnodes, nb, K, A, P)
    else:
        timed_compile("frank_wave_systems", wave_systems, fnodes, nb, K, A, P)
        _READY.append(True)
    return A, P
