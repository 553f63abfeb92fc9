"""Compiled (numba) pressure integration over the instantaneous wetted hull.

The same integration as :func:`seakeep.hydrostatics.pressure_loads` (docs/theory.md §3.2 and
§3.5; thesis eq 4.1.1-4.1.6) with the linear wave field of :mod:`seakeep.waves.field`
(docs/theory.md §2, eq 2.1.1) evaluated inside the loop, in passes over the hull:

0. with many wave components (``_SKIP_MIN`` or more), the vertices that are certainly dry
   and belong to no triangle cut by the surface are found first (:func:`_dry_skip`): over
   each group of vertices of nearby x (a station of a sectional hull,
   :func:`seakeep.hull.mesh.x_groups`) the long-crested elevation ``zeta(X)`` is bounded by
   Taylor's theorem from its value and slope at the group's centre. Nothing of those
   vertices is used (a dry vertex has zero pressure; only cut triangles read the pressure of
   dry vertices), so leaving out their waves changes no bit of the result. On a ship's
   topsides this is 40-45 % of the vertices;
1. vertices, in blocks that stay in the L1 cache: earth-frame position, wave elevation
   ``zeta = sum a cos(theta)`` and pressure ``p = -rho g Z + rho g sum a Fc(Z) cos(theta)``, and
   the load of every triangle fully under water through the precomputed per-vertex weights
   (dry vertices get zero pressure);
2. triangles: the few cut by the surface have that naive load replaced by their exact
   clipped load (corner triangle at the odd vertex, as in ``_cut_corrections``).

Numpy's float64 ``cos`` and ``exp`` are scalar library calls on this build, and they are the
whole cost in an irregular sea (one of each per component and vertex). Here they are
branch-free polynomials that the compiler turns into SIMD code (512-bit on AVX-512, see
:mod:`seakeep.jit`; the arithmetic is the same at any width):

- ``cos_poly``: one Cody-Waite reduction of the phase by pi (exact: the high part of pi has
  33 bits), ``cos x = (-1)^n cos r`` with |r| <= pi/2, ``cos r`` one even minimax polynomial
  of degree 16 (Remez, 3.9e-18), the sign an exclusive or of n's parity bit; within 2 ulp of 1
  absolute (measured 1.4) of the exactly reduced library cos for phases up to 1e5 rad. It
  replaces the reduction by 2 pi of ``WaveField._theta`` (whose rounding, ~1e-16 |theta|,
  it does not share: the difference is of that order, 1e-13 rad at 1000 rad);
- ``exp_poly``: reduction by ln 2 (fdlibm's split), a degree-11 minimax polynomial (Remez,
  3.0e-18 relative), 2^n added to the exponent bits; within 2 ulp (measured 1). Its argument
  ``k Z`` is clipped as in WaveField only where the clipping can act: the hull's extent bounds
  every ``k Z`` of an evaluation, and a ship's stay far inside the bounds.

The numpy implementation remains the reference; ``tests/test_fk_kernel.py`` compares the two
(1e-12 relative on forces and moments), checks cos and exp against numpy's and the skip bit
for bit against the kernel evaluating every vertex.
"""

from __future__ import annotations

import math

import numpy as np

from .jit import numba_module, timed_compile

nb = numba_module()

__all__ = ["cos_poly", "exp_poly", "wave_arrays", "pressure_loads_compiled"]

# ------------------------------------------------------------------ elementary functions

_TWO_PI = 2.0 * math.pi
# 1.5 * 2^52: adding and subtracting it rounds a double of magnitude < 2^51 to the nearest
# integer, ties to even (= np.rint), in two vectorisable additions; the integer is also in the
# low bits of the sum, so its parity and its exponent use need no float-to-int conversion
_ROUND = 6755399441055744.0
_ROUND_BITS = 0x4338000000000000  # the bits of _ROUND
_INV_PI = 1.0 / math.pi
# pi = _PI_1 + _PI_1T to ~1e-26 (twice fdlibm's pio2_1, pio2_1t): _PI_1 has 33 significant
# bits, so n * _PI_1 is exact for |n| < 2^20 and x - n * _PI_1 is exact (Sterbenz)
_PI_1 = 3.14159265346825122834e00
_PI_1T = 1.21542010130123844986e-10
# minimax polynomial in z = r^2 for cos(r) on |r| <= pi/2 (Remez, absolute error 3.9e-18,
# below the rounding of the evaluation)
_CZ = (1.0, -0.4999999999999997, 0.04166666666666389, -0.0013888888888773173,
       2.480158727744384e-05, -2.755731639352471e-07, 2.087656195957146e-09,
       -1.1462904884283374e-11, 4.609007209279446e-14)
# ln 2 = _LN2_HI + _LN2_LO; _LN2_HI has trailing zero bits, so n * _LN2_HI is exact (fdlibm)
_LN2_HI, _LN2_LO = 6.93147180369123816490e-01, 1.90821492927058770002e-10
_INV_LN2 = 1.0 / math.log(2.0)
# minimax polynomial for exp(r) on |r| <= ln(2)/2 (Remez, relative error 3.0e-18)
_EC = (1.0, 1.0, 0.5000000000000018, 0.16666666666666172, 0.04166666666649057,
       0.008333333333557152, 0.0013888888951738238, 0.00019841269437640514,
       2.480148603102574e-05, 2.7557617798061317e-06, 2.7632456881783877e-07,
       2.499588384551994e-08)
# exp arguments are kept where 2^n is a normal number: below ln(1e-300) the true value is
# negligible against any pressure (and the finite-depth factor floors it there anyway)
_EXP_LO = math.log(1e-300)
_EXP_CAP = 40.0  # as seakeep.waves.field._EXP_CAP
_TINY = 1e-300  # as seakeep.waves.field._TINY


def _bitcast(source, target):
    """A compiled function reinterpreting the 64 bits of a ``source`` value as ``target``."""

    @nb.extending.intrinsic
    def cast(typingctx, x):
        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], context.get_value_type(target))

        return target(source), codegen

    return cast


#: int64 bits as float64 (2^n for exp, the sign of cos) and back (the integer in x + _ROUND)
_int_bits_as_float = _bitcast(nb.types.int64, nb.types.float64)
_float_bits_as_int = _bitcast(nb.types.float64, nb.types.int64)


@nb.njit(cache=True, fastmath={"contract"}, inline="always")
def _horner(c, x):
    """``c[0] + x (c[1] + x (c[2] + ...))`` (the loop over the constant tuple unrolls)."""
    p = c[len(c) - 1]
    for i in range(len(c) - 2, -1, -1):
        p = c[i] + x * p
    return p


@nb.njit(cache=True, fastmath={"contract"})
def cos_poly(x):
    """cos(x) for |x| < 2^20 pi (any wave phase), branch-free.

    One reduction by pi, ``x = n pi + r`` with |r| <= pi/2 (Cody-Waite, exact), then
    ``cos x = (-1)^n cos r`` with one even polynomial in r: the sign flip is an exclusive or of
    the parity bit of n (held in ``x/pi + _ROUND``) into the sign bit.
    """
    t = x * _INV_PI + _ROUND
    n = t - _ROUND
    r = (x - n * _PI_1) - n * _PI_1T
    p = _horner(_CZ, r * r)
    return _int_bits_as_float(_float_bits_as_int(p) ^ (_float_bits_as_int(t) << 63))


@nb.njit(cache=True, fastmath={"contract"})
def exp_poly(x):
    """exp(x) for ln(1e-300) <= x <= 700, branch-free (callers clip the argument)."""
    t = x * _INV_LN2 + _ROUND
    n = t - _ROUND
    r = (x - n * _LN2_HI) - n * _LN2_LO
    p = _horner(_EC, r)
    # p 2^n, exactly, by adding n to the exponent of p (0.7 < p < 1.5 and n >= -997 keep it
    # normal): n is in the low bits of t, and shifting t's bits by 52 leaves n << 52 alone
    # (_ROUND's own bits shift out)
    return _int_bits_as_float(_float_bits_as_int(p) + (_float_bits_as_int(t) << 52))


# ------------------------------------------------------------------ the kernel


@nb.njit(cache=True, inline="always")
def _components(n, X, Zp, zeta, pf, k, a, ga, c, o, deep, clip):
    """Add one wave component to the elevation (``a`` = 0 skips it: already summed) and the
    pressure of ``n`` points; ``deep`` and ``clip`` are constants at each call site.

    ``clip`` False: the caller has checked that every ``k Z`` of the hull lies within the
    clipping bounds, which then change nothing (5 % of the loop saved). Finite depth:
    ``E = exp(kZ)`` is floored at 1e-300 as in WaveField._depth_factors; there it only acts
    when some ``k h > 300`` (above the sea bed ``kZ >= -kh``), so it is applied always.
    """
    for i in range(n):
        C = cos_poly(k * X[i] + o)
        zeta[i] += a * C
        kz = k * Zp[i]
        if clip:
            kz = max(min(kz, _EXP_CAP), _EXP_LO)
        E = exp_poly(kz)
        if not deep:
            E = max(E, _TINY)
            E = E + c / E
        pf[i] += ga * (E * C)


_BLOCK = 256  # vertices per block: the block's working arrays stay in the L1 cache
#: from this many components on, the vertices certainly dry are found first (see _dry_skip)
_SKIP_MIN = 16  # measured break-even on the container: 12-16 components


@nb.njit(cache=True, fastmath={"contract", "reassoc"})
def _weighted_sums(pw, VWT, sums):
    """``sums[c] = sum_i pw[i] VWT[c, i]``, c < 6 (reassociated, so that it vectorises)."""
    for c in range(6):
        acc = 0.0
        for i in range(pw.size):
            acc += pw[i] * VWT[c, i]
        sums[c] = acc


@nb.njit(cache=True, fastmath={"contract"})
def _dry_skip(Xe, Ze, T, W, off, order, gstart, need):
    """Mark in ``need`` the vertices whose wave elevation and pressure the kernel must compute;
    return how many. The others are certainly dry and touch no triangle that is cut by the
    surface, so nothing of them is used (their pressure counts as zero either way).

    The vertices are in groups of nearby body x (``order``, ``gstart``); in the earth frame a
    group spans ``Xc +- d``. A long-crested elevation depends on X alone, and Taylor's theorem
    bounds it over the group: ``zeta(X) <= zeta(Xc) + d |zeta'(Xc)| + d^2/2 sum a k^2``
    (``|zeta''| <= sum a k^2``). A vertex higher than that bound plus a margin far above the
    rounding of any computed elevation is dry in exact arithmetic, in the kernel and in the
    reference; a vertex is needed unless all its triangles have only such vertices.
    """
    nv = Xe.size
    ng = gstart.size - 1
    nc = W.shape[0]
    Xc = np.empty(ng)
    dX = np.empty(ng)
    xabs = 0.0
    for g in range(ng):
        lo = math.inf
        hi = -math.inf
        for q in range(gstart[g], gstart[g + 1]):
            x = Xe[order[q]]
            lo = min(lo, x)
            hi = max(hi, x)
        Xc[g] = 0.5 * (lo + hi)
        dX[g] = 0.5 * (hi - lo) * (1.0 + 1e-12) + 1e-9  # covers the rounding of Xc
        xabs = max(xabs, abs(lo), abs(hi))
    zc = np.zeros(ng)
    zs = np.zeros(ng)
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    for j in range(nc):
        k, a, o = W[j, 0], W[j, 1], off[j]
        ak = a * k
        s0 += a
        s1 += ak
        s2 += ak * k
        for g in range(ng):
            th = k * Xc[g] + o
            zc[g] += a * cos_poly(th)
            zs[g] += ak * cos_poly(th - 0.5 * math.pi)  # sin(th)
    # computed elevations carry rounding of the phases (~1e-16 |k X| rad) and of the sums
    margin = 1e-6 * (1.0 + s0) + 1e-12 * s1 * xabs
    cd = np.empty(nv, np.uint8)
    for g in range(ng):
        d = dX[g]
        top = zc[g] + d * abs(zs[g]) + 0.5 * d * d * s2 + margin
        for q in range(gstart[g], gstart[g + 1]):
            i = order[q]
            cd[i] = Ze[i] > top
    for i in range(nv):
        need[i] = 0
    for tr in range(T.shape[0]):  # triangles run along the sections: well predicted
        i0, i1, i2 = T[tr, 0], T[tr, 1], T[tr, 2]
        if not (cd[i0] & cd[i1] & cd[i2]):
            need[i0] = 1
            need[i1] = 1
            need[i2] = 1
    count = 0
    for i in range(nv):
        count += need[i]
    return count


@nb.njit(cache=True, fastmath={"contract"})
def _kernel(VT, VWT, T, TW, W, R, pos, Q, t, rg, rho, depth, flags, order, gstart, ext,
            out):
    """Force and moment of the total pressure on the wetted hull into ``out[:6]``.

    VT (3, nv) body-frame vertices (rows x, y, z); VWT (6, nv) per-vertex force and moment
    weights; T (nt, 3) triangles; TW (nt, 15) per-triangle area vector, moment sum and
    per-corner moment vectors; W (nc, 6) wave components ``k, a, g a/(1+c), c, omega, phase``;
    R body-to-earth rotation; pos CG; the result is in the frame ``Q R`` (``Q`` = identity:
    earth frame); rg = -rho g; flags: 1 deep water, 4 Wheeler stretching, 8 no dry skip;
    order, gstart the vertex groups of nearby x (:func:`seakeep.hull.mesh.x_groups`); ext the
    largest |x|, |y|, |z| of the vertices.
    Returns 0, or 1 when a vertex is below the sea bed, 2 when a trough reaches the sea bed
    (stretching); the caller raises.
    """
    nv = VT.shape[1]
    nc = W.shape[0]
    deep = (flags & 1) != 0
    stretch = (flags & 4) != 0
    off = np.empty(nc)
    kmax = 0.0
    for j in range(nc):
        off[j] = np.remainder(W[j, 4] * t + W[j, 5], _TWO_PI)  # as WaveField._theta
        kmax = max(kmax, W[j, 0])
    h = np.empty(nv)
    p = np.empty(nv)
    pw = np.empty(nv)
    wet = np.empty(nv, np.uint8)
    X = np.empty(_BLOCK)
    Z = np.empty(_BLOCK)
    zeta = np.empty(_BLOCK)
    pf = np.empty(_BLOCK)
    Zp = np.empty(_BLOCK)
    bed = -depth * (1.0 + 1e-9)
    status = 0
    # scalars, so that the compiler need not reload them after every store to an array
    r00, r01, r02, px = R[0, 0], R[0, 1], R[0, 2], pos[0]
    r20, r21, r22, pz = R[2, 0], R[2, 1], R[2, 2], pos[2]
    # exp's clipping of k Z acts only where k Z is beyond its bounds: without stretching
    # |Z - pz| <= zb for every vertex (ext: the largest |x|, |y|, |z| of the body-frame
    # vertices), and the rounded products are monotonic, so kmax (pz +- zb) bound all k Z
    zb = (abs(r20) * ext[0] + abs(r21) * ext[1] + abs(r22) * ext[2]) * (1.0 + 1e-12) + 1e-9
    clip = stretch or not (kmax * (pz + zb) <= _EXP_CAP and kmax * (pz - zb) >= _EXP_LO)
    # many components: first find the vertices certainly dry and in no cut triangle (not with
    # finite-depth stretching, whose trough check needs every elevation); their pressure is
    # not used, so the wave sums run over the others only (idx) and the result is the same
    skip = (nc >= _SKIP_MIN and (flags & 8) == 0 and gstart.size > 1
            and (deep or not stretch))
    if skip:
        Xe = np.empty(nv)
        Ze = np.empty(nv)
        for i in range(nv):
            v0, v1, v2 = VT[0, i], VT[1, i], VT[2, i]
            Xe[i] = v0 * r00 + v1 * r01 + v2 * r02 + px
            Ze[i] = v0 * r20 + v1 * r21 + v2 * r22 + pz
        if not deep:
            for i in range(nv):
                if Ze[i] < bed:
                    status = 1
        need = np.empty(nv, np.uint8)
        nn = _dry_skip(Xe, Ze, T, W, off, order, gstart, need)
        idx = np.empty(nv, np.int64)
        q = 0
        for i in range(nv):  # branch-free compaction; of the others only wet and pw are read
            idx[q] = i
            q += need[i]
            pw[i] = 0.0
            wet[i] = 0
    else:
        nn = nv
        Xe = Ze = X  # not used
        idx = np.empty(0, np.int64)
    for blk in range(0, nn, _BLOCK):
        nb_ = min(_BLOCK, nn - blk)
        if skip:
            for i in range(nb_):
                X[i] = Xe[idx[blk + i]]
                Z[i] = Ze[idx[blk + i]]
        else:
            for i in range(nb_):
                v0, v1, v2 = VT[0, blk + i], VT[1, blk + i], VT[2, blk + i]
                X[i] = v0 * r00 + v1 * r01 + v2 * r02 + px
                Z[i] = v0 * r20 + v1 * r21 + v2 * r22 + pz
            if nc and not deep:
                for i in range(nb_):
                    if Z[i] < bed:
                        status = 1
        for i in range(nb_):
            zeta[i] = 0.0
            pf[i] = 0.0
        if nc:
            if stretch:
                # the profile is taken at the stretched Z', which needs the elevation first
                for j in range(nc):
                    k, a, o = W[j, 0], W[j, 1], off[j]
                    for i in range(nb_):
                        zeta[i] += a * cos_poly(k * X[i] + o)
                for i in range(nb_):
                    if deep:
                        Zp[i] = Z[i] - zeta[i]
                    else:
                        if depth + zeta[i] <= 0.0:
                            status = 2
                        Zp[i] = (Z[i] - zeta[i]) * (depth / (depth + zeta[i]))
            else:
                for i in range(nb_):
                    Zp[i] = Z[i]
            for j in range(nc):
                # with stretching the elevation is already summed (a = 0 here)
                k, a, ga, c, o = W[j, 0], 0.0 if stretch else W[j, 1], rho * W[j, 2], W[j, 3], off[j]
                # one specialised (branch-free, vectorised) loop per case
                if deep:
                    if clip:
                        _components(nb_, X, Zp, zeta, pf, k, a, ga, c, o, True, True)
                    else:
                        _components(nb_, X, Zp, zeta, pf, k, a, ga, c, o, True, False)
                elif clip:
                    _components(nb_, X, Zp, zeta, pf, k, a, ga, c, o, False, True)
                else:
                    _components(nb_, X, Zp, zeta, pf, k, a, ga, c, o, False, False)
        for i in range(nb_):
            g = idx[blk + i] if skip else blk + i
            hi = zeta[i] - Z[i]
            pi = rg * Z[i] + pf[i]
            h[g] = hi
            p[g] = pi
            w = hi > 0.0
            wet[g] = w
            pw[g] = pi if w else 0.0
    sums = np.empty(6)
    _weighted_sums(pw, VWT, sums)
    f0, f1, f2, m0, m1, m2 = -sums[0], -sums[1], -sums[2], -sums[3], -sums[4], -sums[5]
    # pass 2: triangles cut by the surface (exact minus naive load). They are found by a
    # branch-free scan (the wet pattern along the hull defeats branch prediction), then done.
    nt = T.shape[0]
    cut = np.empty(nt, np.int64)
    ncut = 0
    for tr in range(nt):
        s = wet[T[tr, 0]] + wet[T[tr, 1]] + wet[T[tr, 2]]
        cut[ncut] = tr
        ncut += (s == 1) | (s == 2)
    a0 = a1 = a2 = b0 = b1 = b2 = 0.0
    for kc in range(ncut):
        tr = cut[kc]
        i0, i1, i2 = T[tr, 0], T[tr, 1], T[tr, 2]
        w0, w1, w2 = wet[i0] != 0, wet[i1] != 0, wet[i2] != 0
        one = (np.int64(w0) + np.int64(w1) + np.int64(w2)) == 1
        sign = 1.0 if one else -1.0
        pw0, pw1, pw2 = pw[i0], pw[i1], pw[i2]
        if one:
            r0, r1, r2 = -pw0, -pw1, -pw2
        else:
            r0, r1, r2 = p[i0] - pw0, p[i1] - pw1, p[i2] - pw2
        rs = r0 + r1 + r2
        a0 += rs * TW[tr, 0]
        a1 += rs * TW[tr, 1]
        a2 += rs * TW[tr, 2]
        b0 += rs * TW[tr, 3] + r0 * TW[tr, 6] + r1 * TW[tr, 9] + r2 * TW[tr, 12]
        b1 += rs * TW[tr, 4] + r0 * TW[tr, 7] + r1 * TW[tr, 10] + r2 * TW[tr, 13]
        b2 += rs * TW[tr, 5] + r0 * TW[tr, 8] + r1 * TW[tr, 11] + r2 * TW[tr, 14]
        # the odd vertex (the only wet one, or the only dry one) first, orientation kept
        if one:
            odd = 0 if w0 else (1 if w1 else 2)
        else:
            odd = 0 if not w0 else (1 if not w1 else 2)
        if odd == 0:
            c0, c1, c2 = i0, i1, i2
        elif odd == 1:
            c0, c1, c2 = i1, i2, i0
        else:
            c0, c1, c2 = i2, i0, i1
        H0, H1, H2 = h[c0], h[c1], h[c2]
        P0, P1, P2 = p[c0], p[c1], p[c2]
        s1 = H0 / (H0 - H1)
        s2 = H0 / (H0 - H2)
        x0, y0, z0 = VT[0, c0], VT[1, c0], VT[2, c0]
        x01 = x0 + s1 * (VT[0, c1] - x0)
        y01 = y0 + s1 * (VT[1, c1] - y0)
        z01 = z0 + s1 * (VT[2, c1] - z0)
        x02 = x0 + s2 * (VT[0, c2] - x0)
        y02 = y0 + s2 * (VT[1, c2] - y0)
        z02 = z0 + s2 * (VT[2, c2] - z0)
        q0 = P0 * sign
        q01 = (P0 + s1 * (P1 - P0)) * sign
        q02 = (P0 + s2 * (P2 - P0)) * sign
        ax, ay, az = x01 - x0, y01 - y0, z01 - z0
        bx, by, bz = x02 - x0, y02 - y0, z02 - z0
        nx = 0.5 * (ay * bz - az * by)
        ny = 0.5 * (az * bx - ax * bz)
        nz = 0.5 * (ax * by - ay * bx)
        ps = q0 + q01 + q02
        a0 += ps * nx
        a1 += ps * ny
        a2 += ps * nz
        fx = ps * (x0 + x01 + x02) + q0 * x0 + q01 * x01 + q02 * x02
        fy = ps * (y0 + y01 + y02) + q0 * y0 + q01 * y01 + q02 * y02
        fz = ps * (z0 + z01 + z02) + q0 * z0 + q01 * z01 + q02 * z02
        b0 += fy * nz - fz * ny
        b1 += fz * nx - fx * nz
        b2 += fx * ny - fy * nx
    # the 1/3 and 1/12 of the linear-load integrals, once for all cut triangles
    body = (f0 - a0 / 3.0, f1 - a1 / 3.0, f2 - a2 / 3.0, m0 - b0 / 12.0, m1 - b1 / 12.0,
            m2 - b2 / 12.0)
    for v in range(2):  # to the earth frame (R), then to the frame asked for (Q)
        bx, by, bz = body[3 * v], body[3 * v + 1], body[3 * v + 2]
        ex = R[0, 0] * bx + R[0, 1] * by + R[0, 2] * bz
        ey = R[1, 0] * bx + R[1, 1] * by + R[1, 2] * bz
        ez = R[2, 0] * bx + R[2, 1] * by + R[2, 2] * bz
        for d in range(3):
            out[3 * v + d] = Q[d, 0] * ex + Q[d, 1] * ey + Q[d, 2] * ez
    return status


# ------------------------------------------------------------------ packing and the wrapper


_NO_WAVES = np.zeros((0, 6))
_NO_WAVES.setflags(write=False)  # same array type as WaveField.packed: one compiled signature


def compiles(waves) -> bool:
    """True when the compiled kernel evaluates ``waves``: calm water or a long-crested
    :class:`~seakeep.waves.field.WaveField`. A short-crested field (component directions, the
    Y phase of docs/theory.md §10.3) and third-party wave models take the reference path."""
    from .waves.field import WaveField

    return waves is None or (isinstance(waves, WaveField) and waves.direction is None)


def wave_arrays(waves, stretching: bool):
    """(W, flags, depth) for a :class:`~seakeep.waves.field.WaveField`, or None (calm)."""
    if waves is None:
        return _NO_WAVES, 1, math.inf
    flags = (1 if math.isinf(waves.depth) else 0) | (4 if stretching else 0)
    return waves.packed, flags, float(waves.depth)


_EYE = np.eye(3)
_READY = False


def pressure_loads_compiled(mesh, position, rotation, env, waves=None, t=0.0, stretching=False,
                            frame=None, dry_skip=True):
    """Force and moment (about the CG) of the total pressure on the wetted hull.

    The compiled equivalent of :func:`seakeep.hydrostatics.pressure_loads`; returns one array
    of 6 (force N, moment N m) in the earth frame, or in the frame ``frame @ rotation`` when
    ``frame`` (a 3x3 rotation from earth axes) is given. ``dry_skip=False`` evaluates the waves
    at every vertex, also those proven dry and unused (the same result, slower: for tests).
    """
    global _READY
    W, flags, depth = wave_arrays(waves, stretching)
    if not dry_skip:
        flags |= 8
    R = np.ascontiguousarray(rotation, dtype=float)
    pos = np.ascontiguousarray(position, dtype=float)
    Q = _EYE if frame is None else np.ascontiguousarray(frame, dtype=float)
    out = np.empty(6)
    args = (mesh.packed_vertices, mesh.packed_vertex_weights, mesh.packed_triangles,
            mesh.packed_triangle_weights, W, R, pos, Q, float(t), -env.rho * env.g,
            float(env.rho), depth, flags, mesh.packed_vertex_order, mesh.packed_group_start,
            mesh.packed_extent, out)
    if _READY:
        status = _kernel(*args)
    else:
        status = timed_compile("pressure_loads", _kernel, *args)
        _READY = True
    if status:
        _raise(status, waves)
    return out


def _raise(status, waves):
    if status == 1:
        raise ValueError(f"WaveField: points below the sea bed (Z < -{waves.depth} m)")
    raise ValueError("WaveField: Wheeler stretching needs h + zeta > 0 "
                     "(a trough reaches the sea bed)")
