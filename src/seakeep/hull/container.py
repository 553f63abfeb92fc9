"""Hull generators: a parametric flared container ship, the Wigley family and a box.

All generators return half-breadth offsets in the design frame: ``x`` (m, forward of the AP),
``z`` (m, above the keel) and ``y`` (m, half-breadth >= 0) as a dict ``{"x": (ns,),
"z": (ns, np), "y": (ns, np)}``; every station has the same number of points, ordered from the
keel (on the centre plane, ``y = 0``) up to the deck edge at ``z = depth``.

The container-ship generator is a stand-in for the ITTC A-1 ship of the SAFEDOR benchmark,
whose lines were never published: it has the A-1's main particulars and is solved so that its
hydrostatics (block coefficient, LCB and, on request, KM) match the A-1 loading data of Ovegard
(2009), Table 7.1. Its form, the flare above all, is a plausible container ship, not the A-1.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "container_offsets",
    "wigley_offsets",
    "box_offsets",
    "offsets_hydrostatics",
    "CONTAINER_DEFAULTS",
]

#: Fixed form parameters of the container generator (fractions of Lpp unless said otherwise).
CONTAINER_DEFAULTS: dict[str, float] = {
    "transom_width": 0.55,  # waterline half-breadth at the AP / (B/2): a wide flat stern
    "keel_rise_start": 0.16,  # xi where the run's bottom starts rising to the waterline at AP
    "forefoot_start": 0.975,  # xi where the forefoot rounds up to the stem at the FP
    "transom_height": 0.8,  # m, height of the transom's lower edge above the design waterline
}


def _require(cond: bool, msg: str) -> None:
    if not cond:
        raise ValueError(msg)


def _positive_float(name: str, v) -> float:
    v = float(v)
    _require(math.isfinite(v) and v > 0.0, f"{name} must be a positive number, got {v!r}")
    return v


# ----------------------------------------------------------------------------------------------
# hydrostatics of half-breadth offsets
# ----------------------------------------------------------------------------------------------

def offsets_hydrostatics(x, z, y, draught: float, lpp: float | None = None,
                         beam: float | None = None) -> dict[str, float]:
    """Even-keel hydrostatics of half-breadth offsets at ``draught`` (trapezoidal rule).

    Per station, the immersed half-section area and its first moment come from Green's theorem
    along the contour clipped at the waterline, ``A/2 = int y dz`` and ``int int z dA / 2 =
    int y z dz`` (exact for the polygon; the centre plane ``y = 0`` and the waterline ``dz = 0``
    add nothing, so the contour need not be closed). Along the ship the trapezoidal rule over
    the stations gives ``V = int A dx``, ``LCB = int x A dx / V``, ``KB = int M_z dx / V``,
    the waterplane ``Awp = int 2 y_wl dx``, ``I_T = int (2/3) y_wl^3 dx``, ``BM = I_T / V``,
    ``KM = KB + BM`` (e.g. Biran, *Ship Hydrostatics and Stability*, ch. 2-3), and likewise LCF,
    the longitudinal moment of inertia about the LCF and BM_L.

    Parameters
    ----------
    x : array_like (ns,)
        stations, m forward of the AP.
    z, y : array_like (ns, np)
        heights above the keel and half-breadths of each station's points (keel to deck).
    draught : float
        even-keel waterline height above the keel, m.
    lpp, beam : float, optional
        for the form coefficients (default: station span and twice the largest half-breadth).

    Returns
    -------
    dict
        ``volume`` (m^3), ``cb``, ``cm`` (at the station nearest midship, interpolated),
        ``cp``, ``cwp``, ``lcb`` (m from the AP), ``lcb_midship`` (m, + forward), ``kb``,
        ``awp`` (m^2), ``lcf`` (m from the AP), ``i_t``, ``i_l`` (m^4), ``bm``, ``bm_l``,
        ``km``, ``km_l`` (m), ``draught``, ``lpp``, ``beam``.
    """
    x = np.asarray(x, dtype=float)
    z = np.asarray(z, dtype=float)
    y = np.asarray(y, dtype=float)
    _require(z.ndim == 2 and z.shape == y.shape and z.shape[0] == x.size,
             f"offsets must be x (ns,), z and y (ns, np); got {x.shape}, {z.shape}, {y.shape}")
    T = float(draught)
    z1, z2 = z[:, :-1], z[:, 1:]
    y1, y2 = y[:, :-1], y[:, 1:]
    dz = z2 - z1
    # clip every segment to z <= T (move the end above the waterline onto it)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(dz != 0.0, (T - z1) / dz, 0.0)
    y_at_T = y1 + s * (y2 - y1)
    a_y, a_z = np.where(z1 > T, y_at_T, y1), np.minimum(z1, T)
    b_y, b_z = np.where(z2 > T, y_at_T, y2), np.minimum(z2, T)
    both_above = (z1 > T) & (z2 > T)
    a_y, a_z = np.where(both_above, 0.0, a_y), np.where(both_above, T, a_z)
    b_y, b_z = np.where(both_above, 0.0, b_y), np.where(both_above, T, b_z)
    dzc = b_z - a_z
    half_area = np.sum(0.5 * (a_y + b_y) * dzc, axis=1)
    half_mz = np.sum(dzc * (2 * a_y * a_z + a_y * b_z + b_y * a_z + 2 * b_y * b_z) / 6.0, axis=1)
    area = 2.0 * half_area
    mz = 2.0 * half_mz
    crossing = ((z1 <= T) & (z2 > T)) | ((z2 <= T) & (z1 > T))
    y_wl = np.max(np.where(crossing, y_at_T, 0.0), axis=1)

    vol = float(np.trapezoid(area, x))
    _require(vol > 0.0, f"no immersed volume at draught {T} m")
    lpp = float(x[-1] - x[0]) if lpp is None else float(lpp)
    beam = float(2.0 * np.max(y)) if beam is None else float(beam)
    lcb = float(np.trapezoid(x * area, x)) / vol
    kb = float(np.trapezoid(mz, x)) / vol
    awp = float(np.trapezoid(2.0 * y_wl, x))
    i_t = float(np.trapezoid((2.0 / 3.0) * y_wl**3, x))
    lcf = float(np.trapezoid(2.0 * y_wl * x, x)) / awp if awp > 0 else float("nan")
    i_l = float(np.trapezoid(2.0 * y_wl * x**2, x)) - awp * lcf**2 if awp > 0 else 0.0
    a_mid = float(np.interp(0.5 * lpp, x, area))
    bm, bm_l = i_t / vol, i_l / vol
    cb = vol / (lpp * beam * T)
    cm = a_mid / (beam * T)
    return {
        "draught": T, "lpp": lpp, "beam": beam, "volume": vol, "cb": cb, "cm": cm,
        "cp": cb / cm if cm > 0 else float("nan"), "cwp": awp / (lpp * beam),
        "lcb": lcb, "lcb_midship": lcb - 0.5 * lpp, "kb": kb, "awp": awp, "lcf": lcf,
        "i_t": i_t, "i_l": i_l, "bm": bm, "bm_l": bm_l, "km": kb + bm, "km_l": kb + bm_l,
    }


# ----------------------------------------------------------------------------------------------
# container ship
# ----------------------------------------------------------------------------------------------

def _resample(yr: np.ndarray, zr: np.ndarray, s_target: np.ndarray) -> tuple[np.ndarray, ...]:
    """Points at arc lengths ``s_target`` (ns, np) along raw polylines (ns, nr), vectorised."""
    seg = np.hypot(np.diff(yr, axis=1), np.diff(zr, axis=1))
    s = np.concatenate([np.zeros((yr.shape[0], 1)), np.cumsum(seg, axis=1)], axis=1)
    # row-wise searchsorted: shift each row by a large offset so one flat search serves all
    big = (s[:, -1:].max() + 1.0) * np.arange(yr.shape[0])[:, None]
    flat = (s + big).ravel()
    q = np.clip(s_target, 0.0, s[:, -1:]) + big
    j = np.searchsorted(flat, q.ravel(), side="right").reshape(q.shape) - 1
    row0 = (np.arange(yr.shape[0]) * yr.shape[1])[:, None]
    j = np.clip(j, row0, row0 + yr.shape[1] - 2)
    f0, f1 = flat[j], flat[j + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(f1 > f0, (q - f0) / (f1 - f0), 0.0)
    w = np.clip(w, 0.0, 1.0)
    yf, zf = yr.ravel(), zr.ravel()
    return yf[j] + w * (yf[j + 1] - yf[j]), zf[j] + w * (zf[j + 1] - zf[j])


def _container_form(xi: np.ndarray, p: dict[str, float], lpp: float, bh: float, T: float,
                    D: float, n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Offsets (z, y) of the container form at stations ``xi = x / Lpp`` for parameters ``p``.

    Every section is: a flat bottom at the local keel height k, a bilge corner that is a
    superellipse quadrant with semi-axes (rb, rd) and exponent n, a vertical side up to the
    flare base ``zb = max(T, k)``, and above it the flare
    ``y = b + (B/2 - b) tanh(tan(phi) (z - zb) / (B/2 - b))``, which leaves the side at the
    flare angle phi and approaches, never exceeds, the half-beam. In the parallel midbody
    rb = rd = R and n = 2 (a round bilge of radius R), phi = 0 (wall sided); towards the ends the
    corner grows to the whole section (rb = b, rd = T - k) and its exponent goes to ``n_end``
    (n = 1 is a V section), and phi to the bow or stern flare angle.
    """
    xf = p["midbody_aft"] + p["midbody_length"]
    xa = p["midbody_aft"]
    uf = np.clip((xi - xf) / max(1.0 - xf, 1e-9), 0.0, 1.0)  # 0 at the shoulder, 1 at the FP
    ua = np.clip((xa - xi) / max(xa, 1e-9), 0.0, 1.0)  # 0 at the aft shoulder, 1 at the AP
    fore = xi > xf
    # waterline half-breadth (for stations aft of the AP: half-breadth of the counter bottom)
    w = np.where(fore, 1.0 - uf ** p["entrance_exponent"],
                 p["transom_width"] + (1.0 - p["transom_width"]) * (1.0 - ua ** p["run_exponent"]))
    b = bh * np.clip(w, 0.0, 1.0)
    # section fineness: 0 in the parallel midbody, 1 at the ends
    fine = np.where(fore, uf, ua) ** p["fineness_exponent"]
    # local keel height: run rising to the waterline at the AP, counter above it aft of the AP,
    # forefoot rounding up to the stem at the FP
    xr, xff = p["keel_rise_start"], p["forefoot_start"]
    k = np.where(xi < xr, T * np.clip(1.0 - xi / xr, 0.0, None) ** 2, 0.0)
    if p["overhang"] > 0:
        k = np.where(xi < 0.0, T + p["transom_height"] * (-xi * lpp) / p["overhang"], k)
    k = np.where(xi > xff, T * ((xi - xff) / (1.0 - xff)) ** 2, k)
    k = np.minimum(k, D)
    zb = np.maximum(T, k)
    d = zb - k
    R = p["bilge_radius"]
    rb = np.minimum(R * (1.0 - fine) + b * fine, b)
    rd = np.minimum(R * (1.0 - fine) + d * fine, d)
    inv_n = 0.5 + (1.0 / p["n_end"] - 0.5) * fine
    phi = np.radians(np.where(fore, p["bow_flare_deg"], p["stern_flare_deg"])) * fine

    nr = 64  # raw points per piece, resampled by arc length below
    s = np.linspace(0.0, 1.0, nr)[None, :]
    ns = xi.size

    def col(v):
        return np.asarray(v)[:, None]

    # bottom: (0, k) -> (b - rb, k)
    y_bot, z_bot = col(b - rb) * s, np.broadcast_to(col(k), (ns, nr))
    # bilge corner: superellipse quadrant, theta from pi/2 (bottom) to 0 (side)
    th = (0.5 * np.pi) * (1.0 - s)
    e = 2.0 * col(inv_n)
    y_cor = col(b - rb) + col(rb) * np.cos(th) ** e
    z_cor = col(k + rd) - col(rd) * np.sin(th) ** e
    # side: (b, k + rd) -> (b, zb)
    y_sid, z_sid = np.broadcast_to(col(b), (ns, nr)), col(k + rd) + col(zb - k - rd) * s
    # flare: zb -> D
    z_fl = col(zb) + col(D - zb) * s
    gap = col(bh - b)
    with np.errstate(divide="ignore", invalid="ignore"):
        y_fl = np.where(gap > 1e-9,
                        col(b) + gap * np.tanh(col(np.tan(phi)) * (z_fl - col(zb)) / gap),
                        col(b))
    yr_lo = np.concatenate([y_bot, y_cor[:, 1:], y_sid[:, 1:]], axis=1)
    zr_lo = np.concatenate([z_bot, z_cor[:, 1:], z_sid[:, 1:]], axis=1)
    len_lo = np.sum(np.hypot(np.diff(yr_lo, axis=1), np.diff(zr_lo, axis=1)), axis=1)
    len_hi = np.sum(np.hypot(np.diff(y_fl, axis=1), np.diff(z_fl, axis=1)), axis=1)
    yr = np.concatenate([yr_lo, y_fl[:, 1:]], axis=1)
    zr = np.concatenate([zr_lo, z_fl[:, 1:]], axis=1)
    # points shared between the part up to the flare base and the flare in proportion to their
    # lengths, so that the flare base (the waterline, for immersed stations) is a point itself
    m = n_points - 1
    n_lo = np.where(len_lo > 0.0,
                    np.clip(np.rint(m * len_lo / (len_lo + len_hi)), 1, m - 1), 0).astype(int)
    j = np.arange(n_points)[None, :]
    nl = n_lo[:, None]
    s_lo = col(len_lo) * j / np.maximum(nl, 1)
    s_hi = col(len_lo) + col(len_hi) * (j - nl) / (m - nl)
    y_out, z_out = _resample(yr, zr, np.where(j <= nl, s_lo, s_hi))
    return z_out, np.maximum(y_out, 0.0)


def container_offsets(lpp: float = 150.0, beam: float = 27.2, draught: float = 8.5,
                      depth: float = 13.5, cb: float = 0.667, lcb: float | None = None,
                      bow_flare_deg: float = 40.0, stern_flare_deg: float = 35.0,
                      n_stations: int = 41, n_points: int = 31, km_target: float | None = None,
                      bilge_radius: float | None = None, overhang: float | None = None,
                      n_end: float = 1.6, **form: float) -> dict[str, Any]:
    """Half-breadth offsets of a parametric flared container ship, solved for Cb, LCB (and KM).

    Form (see :func:`_container_form`): a parallel midbody with a round bilge; a fine entrance
    whose waterline ``1 - u^e`` closes at the FP, with V-shaped sections and a strong bow flare
    above the waterline; a run whose bottom rises to the waterline at the AP, where the
    waterline ends bluntly (a wide flat stern, ``transom_width`` = 0.55 of the beam), and aft
    of it a counter rising to a transom 0.8 m above the design waterline, all with a strong
    stern flare; deck at ``depth``. No bulb.

    Five shape parameters are solved by bounded least squares (``scipy.optimize.least_squares``)
    on the hydrostatics of the offsets themselves (:func:`offsets_hydrostatics`) at the design
    draught, even keel: the length and centre of the parallel midbody, the waterline exponent
    e, the end-section exponent and the exponent with which the sections become fine towards
    the ends. The residuals are the targets (Cb, LCB and, if given, KM) plus a weak pull
    towards a preferred form (midbody 0.15 Lpp at midship, e = 2.2, ``n_end``, linear
    fineness), which makes the solution unique; the targets are met to about 1e-6.

    Parameters
    ----------
    lpp, beam, draught, depth : float
        main particulars, m (defaults: ITTC A-1, Ovegard 2009 Table 7.1; depth is not published,
        13.5 m is a typical value).
    cb : float
        block coefficient at the design draught (A-1: 0.667), matched within 0.5 %.
    lcb : float, optional
        LCB, m forward of the AP, matched within 0.5 m. Default ``73/150 Lpp`` (the A-1's LCG,
        73.0 m, i.e. 2 m aft of midship).
    bow_flare_deg, stern_flare_deg : float
        flare angle from the vertical at the FP and at the AP/transom, deg.
    n_stations : int
        number of stations: one aft of the AP at the transom, the rest equally spaced from the
        AP to the FP (a total of 41 gives Lpp/39 spacing with the transom one spacing aft).
    n_points : int
        points per station, keel (y = 0) to deck edge, spaced along the contour.
    km_target : float, optional
        KM (m) to match within 2 % (A-1: 11.58 m). Without it KM is what the preferred form
        gives (11.46 m for the A-1 particulars).
    bilge_radius : float, optional
        midship bilge radius, m (default ``0.3 min(B/2, T)``, 2.55 m for the A-1: Cm = 0.988).
    overhang : float, optional
        distance of the transom aft of the AP, m (default one station spacing).
    n_end : float
        preferred end-section exponent (1: V sections, 2: elliptic), in [1, 4].
    **form : float
        overrides of :data:`CONTAINER_DEFAULTS`.

    Returns
    -------
    dict
        ``x`` (ns,), ``z`` (ns, np), ``y`` (ns, np) in m; ``hydrostatics`` (the dict of
        :func:`offsets_hydrostatics` at the design draught); ``parameters`` (the shape
        parameters used); ``particulars`` (the inputs).

    Raises
    ------
    ValueError
        bad input, or targets the form cannot reach (the message gives the reached values).
    """
    lpp = _positive_float("lpp", lpp)
    beam = _positive_float("beam", beam)
    T = _positive_float("draught", draught)
    D = _positive_float("depth", depth)
    _require(D > T, f"depth ({D} m) must exceed the draught ({T} m)")
    cb = _positive_float("cb", cb)
    _require(0.45 <= cb <= 0.85, f"cb = {cb} is outside the range of this container form "
             "(0.45 to 0.85)")
    _require(isinstance(n_stations, (int, np.integer)) and n_stations >= 5,
             f"n_stations must be an integer >= 5, got {n_stations!r}")
    _require(isinstance(n_points, (int, np.integer)) and n_points >= 8,
             f"n_points must be an integer >= 8, got {n_points!r}")
    for name, v in (("bow_flare_deg", bow_flare_deg), ("stern_flare_deg", stern_flare_deg)):
        _require(0.0 <= float(v) < 75.0, f"{name} must be in [0, 75) deg, got {v!r}")
    unknown = set(form) - set(CONTAINER_DEFAULTS)
    _require(not unknown, f"unknown form parameter(s) {sorted(unknown)}; known: "
             f"{sorted(CONTAINER_DEFAULTS)}")
    lcb = 73.0 / 150.0 * lpp if lcb is None else float(lcb)
    _require(0.35 * lpp < lcb < 0.65 * lpp, f"lcb = {lcb} m is outside 35-65 % of Lpp")
    bh = 0.5 * beam
    R = 0.3 * min(bh, T) if bilge_radius is None else float(bilge_radius)
    _require(0.0 <= R <= min(bh, T), f"bilge_radius must be in [0, min(B/2, T)], got {R}")
    h = lpp / (n_stations - 2)
    oh = h if overhang is None else float(overhang)
    _require(0.0 <= oh < 0.1 * lpp, f"overhang must be in [0, 0.1 Lpp), got {oh}")
    x = (np.concatenate([[-oh], np.linspace(0.0, lpp, n_stations - 1)]) if oh > 0
         else np.linspace(0.0, lpp, n_stations))
    xi = x / lpp

    p = dict(CONTAINER_DEFAULTS)
    p.update({k: float(v) for k, v in form.items()})
    p.update({"bilge_radius": R, "overhang": oh, "bow_flare_deg": float(bow_flare_deg),
              "stern_flare_deg": float(stern_flare_deg)})
    if km_target is not None:
        _require(float(km_target) > T, f"km_target must exceed the draught, got {km_target}")

    # unknowns: parallel-midbody length and centre (xi), waterline exponent, end-section
    # exponent, exponent of the section fineness along the ends; each with a preferred value
    names = ("midbody_length", "midbody_centre", "waterline_exponent", "n_end",
             "fineness_exponent")
    v_pref = np.array([0.15, 0.5, 2.2, float(n_end), 1.0])
    lo = np.array([0.0, 0.35, 1.2, 1.0, 0.3])
    hi = np.array([0.5, 0.65, 4.0, 4.0, 3.0])
    _require(lo[3] <= n_end <= hi[3], f"n_end must be in [1, 4], got {n_end!r}")

    def build(v):
        q = dict(p, **dict(zip(names, (float(a) for a in v), strict=True)))
        q["midbody_aft"] = q["midbody_centre"] - 0.5 * q["midbody_length"]
        q["entrance_exponent"] = q["run_exponent"] = q["waterline_exponent"]
        z, y = _container_form(xi, q, lpp, bh, T, D, n_points)
        return q, z, y

    # Four or five unknowns for two or three targets: the targets are weighted 1 and a weak
    # pull towards the preferred form picks one solution of the family, so the result is
    # unique. A first solve with a pull of 1e-2 converges in a few tens of evaluations; a
    # second one from there with 1e-4 meets the targets to far better than their tolerances.
    def residual(v, reg):
        _, z, y = build(v)
        hs = offsets_hydrostatics(x, z, y, T, lpp=lpp, beam=beam)
        r = [(hs["cb"] - cb) / cb, (hs["lcb"] - lcb) / lpp]
        if km_target is not None:
            r.append((hs["km"] - km_target) / km_target)
        return np.concatenate([r, reg * (v - v_pref)])

    from scipy.optimize import least_squares  # here: 0.4 s to import; box and Wigley need none

    v = np.clip(v_pref, lo, hi)
    for weight, nfev in ((1e-2, 400), (1e-4, 100)):
        sol = least_squares(residual, v, bounds=(lo, hi), x_scale=hi - lo,
                            args=(weight / (hi - lo),),
                            xtol=1e-10, ftol=1e-12, gtol=1e-12, diff_step=1e-5, max_nfev=nfev)
        v = sol.x
    q, z, y = build(sol.x)
    hs = offsets_hydrostatics(x, z, y, T, lpp=lpp, beam=beam)
    fails = []
    if abs(hs["cb"] - cb) > 0.005 * cb:
        fails.append(f"Cb {hs['cb']:.4f} (target {cb:.4f})")
    if abs(hs["lcb"] - lcb) > 0.5:
        fails.append(f"LCB {hs['lcb']:.2f} m (target {lcb:.2f} m)")
    if km_target is not None and abs(hs["km"] - km_target) > 0.02 * km_target:
        fails.append(f"KM {hs['km']:.2f} m (target {km_target:.2f} m)")
    if fails:
        raise ValueError("the container form cannot reach the targets with these particulars: "
                         + ", ".join(fails) + "; change the flare, n_end or the form parameters")
    return {
        "x": x, "z": z, "y": y, "hydrostatics": hs,
        "parameters": {k: float(v) for k, v in q.items()},
        "particulars": {"lpp": lpp, "beam": beam, "draught": T, "depth": D, "cb": cb,
                        "lcb": lcb, "km_target": None if km_target is None else float(km_target)},
    }


# ----------------------------------------------------------------------------------------------
# Wigley and box
# ----------------------------------------------------------------------------------------------

def wigley_offsets(length: float, beam: float, draught: float, depth: float, c1: float = 0.0,
                   c2: float = 0.0, c3: float = 0.0, n_stations: int = 41, n_points: int = 21,
                   n_above: int | None = None) -> dict[str, np.ndarray]:
    """Half-breadth offsets of the Wigley hull family, wall sided above the waterline.

    Below the waterline (Journee 1992; ``cases/hulls/README.md``), with
    ``xi = 2 x'/L`` in [-1, 1] (x' from midship), ``zeta = z'/T`` in [-1, 0] (z' from the
    waterline, up):

        2y/B = (1 - zeta^2)(1 - xi^2)(1 + c1 xi^2 + c2 xi^4)
               + c3 zeta^2 (1 - zeta^8)(1 - xi^2)^4

    The formula says nothing above the waterline; there the sides are extended vertically with
    the waterline half-breadth up to the deck (so the waterplane does not change with draught
    above T, and the hull is wall sided for heel and heave there).

    Parameters
    ----------
    length, beam, draught, depth : float
        L, B (at the waterline), T, and the deck height above the keel D > T, m.
    c1, c2, c3 : float
        form coefficients (0, 0, 0: the parabolic Wigley hull, Cb = 4/9).
    n_stations : int
        equally spaced stations from the aft end (x = 0) to the fore end (x = L).
    n_points : int
        points from the keel to the waterline (both included), equally spaced in z.
    n_above : int, optional
        points above the waterline up to the deck edge (default: the same spacing as below, at
        least one).

    Returns
    -------
    dict
        ``x`` (ns,), ``z`` (ns, np), ``y`` (ns, np), m; x from the aft end, z above the keel.
    """
    L = _positive_float("length", length)
    B = _positive_float("beam", beam)
    T = _positive_float("draught", draught)
    D = _positive_float("depth", depth)
    _require(D > T, f"depth ({D} m) must exceed the draught ({T} m)")
    _require(isinstance(n_stations, (int, np.integer)) and n_stations >= 2,
             f"n_stations must be an integer >= 2, got {n_stations!r}")
    _require(isinstance(n_points, (int, np.integer)) and n_points >= 2,
             f"n_points must be an integer >= 2, got {n_points!r}")
    if n_above is None:
        n_above = max(1, int(math.ceil((D - T) / (T / (n_points - 1)) - 1e-9)))
    _require(isinstance(n_above, (int, np.integer)) and n_above >= 1,
             f"n_above must be an integer >= 1, got {n_above!r}")
    x = np.linspace(0.0, L, n_stations)
    xi = (2.0 * x / L - 1.0)[:, None]
    zeta = np.linspace(-1.0, 0.0, n_points)[None, :]
    eta = ((1.0 - zeta**2) * (1.0 - xi**2) * (1.0 + c1 * xi**2 + c2 * xi**4)
           + c3 * zeta**2 * (1.0 - zeta**8) * (1.0 - xi**2) ** 4)
    _require(bool(np.all(eta >= -1e-12)), "these c1, c2, c3 give negative half-breadths")
    y_lo = 0.5 * B * np.maximum(eta, 0.0)
    z_lo = np.broadcast_to(T * (1.0 + zeta), y_lo.shape)
    z_hi = T + (D - T) * np.arange(1, n_above + 1)[None, :] / n_above
    z = np.concatenate([z_lo, np.broadcast_to(z_hi, (n_stations, n_above))], axis=1)
    y = np.concatenate([y_lo, np.repeat(y_lo[:, -1:], n_above, axis=1)], axis=1)
    return {"x": x, "z": np.ascontiguousarray(z), "y": y}


def box_offsets(length: float, breadth: float, depth: float, n_stations: int = 2
                ) -> dict[str, np.ndarray]:
    """Half-breadth offsets of a rectangular box: keel centre, bilge corner, deck edge.

    ``n_stations`` equally spaced stations from x = 0 to x = length, each with the three points
    (y, z) = (0, 0), (B/2, 0), (B/2, depth). Exact: the trapezoidal rule integrates the constant
    sections without error, so the displacement at draught T is L B T.
    """
    L = _positive_float("length", length)
    B = _positive_float("breadth", breadth)
    D = _positive_float("depth", depth)
    _require(isinstance(n_stations, (int, np.integer)) and n_stations >= 2,
             f"n_stations must be an integer >= 2, got {n_stations!r}")
    x = np.linspace(0.0, L, n_stations)
    z = np.tile([0.0, 0.0, D], (n_stations, 1))
    y = np.tile([0.0, 0.5 * B, 0.5 * B], (n_stations, 1))
    return {"x": x, "z": z, "y": y}

