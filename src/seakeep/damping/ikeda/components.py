"""Ikeda's roll-damping components at zero speed (and lift and Tamiya's friction factor, which
carry their speed in the formula): friction, eddy making, lift, bilge keels.

References and the OG sign convention: :mod:`seakeep.damping.ikeda`. Section shapes (the Lewis
form the eddy component is built on) come from :mod:`seakeep.hydro.section_geometry`, the
same form the radiation coefficients and Froude-Krylov contours use.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping

import attrs
import numpy as np

from ...constants import RHO, G
from ...hydro.section_geometry import LewisRangeWarning, lewis_bounds, lewis_form

__all__ = [
    "HullParams",
    "BilgeKeel",
    "NU_SEAWATER",
    "nondimensional_damping",
    "lift_kappa",
    "lift_damping",
    "friction_damping",
    "bilge_radius",
    "eddy_velocity_ratio",
    "eddy_damping_sectional",
    "eddy_section_validity",
    "IkedaRangeWarning",
    "FINE_END_FRACTION",
    "eddy_damping_sections",
    "bilge_keel_damping",
]

#: kinematic viscosity of sea water at 15 degC, m^2/s (ITTC 7.5-02-01-03)
NU_SEAWATER = 1.1883e-6


def _pos(name: str, v) -> None:
    if not np.all(np.asarray(v, float) > 0):
        raise ValueError(f"{name} must be positive, got {v!r}")


def _nonneg(name: str, v) -> None:
    if not np.all(np.asarray(v, float) >= 0):
        raise ValueError(f"{name} must be zero or positive, got {v!r}")


@attrs.frozen
class HullParams:
    """Main particulars used by the global Ikeda formulas.

    Attributes
    ----------
    L : float
        length between perpendiculars, m.
    B : float
        moulded beam at the waterline, m.
    d : float
        mean draught, m.
    Cb, Cm : float
        block and midship-section coefficients, -.
    OG : float
        height of G above the calm waterline, m, positive up (``KG - d``; see module doc).
    rho, g, nu : float
        water density (kg/m^3), gravity (m/s^2), kinematic viscosity (m^2/s).
    """

    L: float
    B: float
    d: float
    Cb: float
    Cm: float
    OG: float
    rho: float = RHO
    g: float = G
    nu: float = NU_SEAWATER

    def __attrs_post_init__(self):
        for name in ("L", "B", "d", "Cb", "Cm", "rho", "g", "nu"):
            _pos(name, getattr(self, name))
        if not math.isfinite(self.OG):
            raise ValueError(f"OG must be finite, got {self.OG!r}")

    @property
    def volume(self) -> float:
        """Displaced volume ``Cb L B d``, m^3."""
        return self.Cb * self.L * self.B * self.d

    @classmethod
    def coerce(cls, value) -> HullParams:
        """A HullParams from itself or a mapping with the same keys."""
        if isinstance(value, cls):
            return value
        if isinstance(value, Mapping):
            known = {f.name for f in attrs.fields(cls)}
            unknown = set(value) - known
            if unknown:
                raise ValueError(f"unknown hull parameter(s) {', '.join(sorted(unknown))}; "
                                 f"known: {', '.join(sorted(known))}")
            return cls(**value)
        raise TypeError(f"hull_params must be HullParams or a mapping, got {type(value)}")


@attrs.frozen
class BilgeKeel:
    """A pair of bilge keels: breadth (height normal to the hull) ``b`` and length ``length``,
    both m."""

    b: float
    length: float

    def __attrs_post_init__(self):
        _pos("bilge keel breadth", self.b)
        _pos("bilge keel length", self.length)


def nondimensional_damping(B44, rho: float, volume: float, B: float, g: float = G):
    """Ikeda's ``B_hat = B44 / (rho V B^2) * sqrt(B / (2 g))`` (Himeno 1981)."""
    return np.asarray(B44, float) / (rho * volume * B * B) * math.sqrt(B / (2.0 * g))


# ----------------------------------------------------------------------------- lift


def lift_kappa(Cm, model: str = "thesis"):
    """The midship-coefficient factor kappa of the lift slope k_N.

    ``model="thesis"`` (eq 4.1.14, a smooth fit also used by Journee & Adegeest 2003):
    0 for Cm < 0.91, ``106 (Cm - 0.91)^2 - 700 (Cm - 0.91)^3`` for 0.91 <= Cm <= 1,
    0.35 above. ``model="ikeda"`` (Ikeda's steps, ITTC): 0 for Cm <= 0.92, 0.1 up to 0.97,
    0.3 above.
    """
    Cm = np.asarray(Cm, float)
    if model == "thesis":
        x = Cm - 0.91
        return np.where(Cm < 0.91, 0.0, np.where(Cm <= 1.0, 106 * x * x - 700 * x ** 3, 0.35))
    if model == "ikeda":
        return np.where(Cm <= 0.92, 0.0, np.where(Cm <= 0.97, 0.1, 0.3))
    raise ValueError(f"kappa model must be 'thesis' or 'ikeda', got {model!r}")


def lift_damping(U, L: float, d: float, B: float, Cm: float, OG: float, rho: float = RHO,
                 kappa: str = "thesis"):
    """Hull lift roll damping (Ikeda; thesis eq 4.1.13-4.1.14), N m s.

    ``B_L = (rho/2) S_L U k_N l_0 l_R [1 + 1.4 OG/l_R + 0.7 OG^2/(l_0 l_R)]`` with
    ``S_L = L d``, ``l_0 = 0.3 d``, ``l_R = 0.5 d``,
    ``k_N = 2 pi d/L + kappa (4.1 B/L - 0.045)`` and OG the height of G above the waterline
    (positive up; Ikeda writes ``- 1.4 OG/l_R`` with OG downward). Exactly proportional to U.
    """
    for name, v in (("L", L), ("d", d), ("B", B), ("Cm", Cm), ("rho", rho)):
        _pos(name, v)
    U = np.asarray(U, float)
    kN = 2 * math.pi * d / L + lift_kappa(Cm, kappa) * (4.1 * B / L - 0.045)
    l0, lR = 0.3 * d, 0.5 * d
    lever = 1.0 + 1.4 * OG / lR + 0.7 * OG * OG / (l0 * lR)
    return 0.5 * rho * (L * d) * U * kN * l0 * lR * lever



# ----------------------------------------------------------------------------- friction


def friction_damping(omega, phi_a, U, L: float, B: float, d: float, Cb: float, OG: float,
                     rho: float = RHO, nu: float = NU_SEAWATER, turbulent: bool = True):
    """Skin-friction roll damping, Kato's formula with Tamiya's speed correction
    (Himeno 1981; ITTC 7.5-02-07-04.5 sec 2.2.3), N m s::

        B_F = (4/(3 pi)) rho S_f r_f^3 phi_a omega C_f (1 + 4.1 U/(omega L))
        S_f = L (1.7 d + Cb B),   r_f = [(0.887 + 0.145 Cb) S_f/L + 2 OG] / pi
        C_f = 1.328 Rn^-1/2 (+ 0.014 Rn^-0.114 if turbulent),  Rn = 3.22 r_f^2 phi_a^2 / (T nu)

    (Kato's Reynolds number with the period ``T = 2 pi / omega``, i.e. ``0.512 r_f^2 phi_a^2
    omega / nu``). OG is the height of G
    above the waterline (Ikeda's ``- 2 OG``, OG down). The laminar part alone makes B_F
    independent of amplitude; the turbulent term (ITTC, for full scale) adds a weak
    amplitude dependence.
    """
    for name, v in (("omega", omega), ("phi_a", phi_a), ("L", L), ("B", B), ("d", d),
                    ("Cb", Cb), ("rho", rho), ("nu", nu)):
        _pos(name, v)
    w = np.asarray(omega, float)
    phi = np.asarray(phi_a, float)
    Sf = L * (1.7 * d + Cb * B)
    rf = ((0.887 + 0.145 * Cb) * Sf / L + 2.0 * OG) / math.pi
    if rf <= 0:
        raise ValueError(f"friction radius r_f = {rf:.3g} m <= 0: OG = {OG} m too far below "
                         f"the waterline")
    Rn = 3.22 / (2 * math.pi) * rf * rf * phi * phi * w / nu
    Cf = 1.328 / np.sqrt(Rn)
    if turbulent:
        Cf = Cf + 0.014 * Rn ** -0.114
    B0 = 4.0 / (3.0 * math.pi) * rho * Sf * rf ** 3 * phi * w * Cf
    return B0 * (1.0 + 4.1 * np.asarray(U, float) / (w * L))



# ----------------------------------------------------------------------------- eddy


def bilge_radius(beam, draft, sigma):
    """Bilge radius (m) of a section with two quarter-circle bilges of equal area loss:
    ``sigma = 1 - (4 - pi) R^2 / (2 B d)``, so ``R = 2 d sqrt(H0 (1 - sigma) / (4 - pi))``,
    limited to ``min(d, B/2)`` (Ikeda's approximation; ITTC 7.5-02-07-04.5)."""
    beam = np.asarray(beam, float)
    draft = np.asarray(draft, float)
    sigma = np.minimum(np.asarray(sigma, float), 1.0)
    H0 = beam / (2 * draft)
    R = 2 * draft * np.sqrt(H0 * (1 - sigma) / (4 - math.pi))
    return np.minimum(R, np.minimum(draft, beam / 2))


def _lewis_rmax(a1, a3, M):
    """Largest distance from O of the Lewis contour and its parameter psi (psi = 0 at the
    keel). ``r^2/M^2 = 1 + a1^2 + a3^2 - 2 a1 (1 + a3) cos 2psi + 2 a3 cos 4psi``; its
    stationary points are psi = 0 and ``cos 2psi = a1 (1 + a3) / (4 a3)``."""
    def r_of(psi):
        return M * np.sqrt(np.maximum(1 + a1 ** 2 + a3 ** 2 - 2 * a1 * (1 + a3) * np.cos(2 * psi)
                                      + 2 * a3 * np.cos(4 * psi), 0.0))

    with np.errstate(divide="ignore", invalid="ignore"):
        arg = np.where(a3 != 0, a1 * (1 + a3) / (4 * a3), 2.0)
    psi2 = np.where(np.abs(arg) <= 1, 0.5 * np.arccos(np.clip(arg, -1, 1)), 0.0)
    r1 = r_of(np.zeros_like(psi2))
    r2 = r_of(psi2)
    r3 = r_of(np.full_like(psi2, 0.5 * math.pi))   # waterline end: a candidate too
    psi = np.where(r2 > r1, psi2, 0.0)
    rmax = np.maximum(r1, r2)
    psi = np.where(r3 > rmax, 0.5 * math.pi, psi)
    rmax = np.maximum(rmax, r3)
    return rmax, psi


def eddy_velocity_ratio(beam, draft, sigma, OG, *, stations=None):
    """Ikeda's (1978) ratio gamma of the maximum to the mean velocity on a Lewis section
    rolling about G (appendix of Ikeda, Himeno & Tanaka 1978; ITTC sec 2.2.4)::

        gamma = sqrt(pi) f3 (r_max + (2 M / H) sqrt(A^2 + B^2)) / (2 d (1 + OG/d) sqrt(H0' sigma'))

    with ``f3 = 1 + 4 exp(-1.65e5 (1 - sigma)^2)``, ``H0' = H0/(1 + OG/d)``,
    ``sigma' = (sigma + OG/d)/(1 + OG/d)`` (section below G; OG up positive), r_max and
    psi from :func:`_lewis_rmax`, H the squared map derivative on the contour, A and B the
    Lewis velocity terms at psi. A rolling circle about its centre gives gamma = 1. The Lewis
    form is :func:`seakeep.hydro.section_geometry.lewis_form` (a sigma outside the Lewis range
    is clipped to the nearest valid form, with one warning naming ``stations``).

    Returns
    -------
    gamma, r_max (m), a1, a3, sigma_used
    """
    beam = np.asarray(beam, float)
    draft = np.asarray(draft, float)
    _pos("section beam", beam)
    _pos("section draught", draft)
    shape = np.broadcast_shapes(beam.shape, draft.shape, np.shape(sigma))
    lm = lewis_form(np.broadcast_to(beam, shape).ravel(), np.broadcast_to(draft, shape).ravel(),
                    np.broadcast_to(np.asarray(sigma, float), shape).ravel(),
                    stations=stations)
    a1, a3, M, sig = (v.reshape(shape) for v in (lm.a1, lm.a3, lm.M, lm.sigma))
    d = draft
    H0 = beam / (2 * d)
    rmax, psi = _lewis_rmax(a1, a3, M)
    Ac = (-2 * a3 * np.cos(5 * psi) + a1 * (1 - a3) * np.cos(3 * psi)
          + ((6 - 3 * a1) * a3 ** 2 + (a1 ** 2 - 3 * a1) * a3 + a1 ** 2) * np.cos(psi))
    Bc = (-2 * a3 * np.sin(5 * psi) + a1 * (1 - a3) * np.sin(3 * psi)
          + ((6 + 3 * a1) * a3 ** 2 + (3 * a1 + a1 ** 2) * a3 + a1 ** 2) * np.sin(psi))
    H = (1 + a1 ** 2 + 9 * a3 ** 2 + 2 * a1 * (1 - 3 * a3) * np.cos(2 * psi)
         - 6 * a3 * np.cos(4 * psi))
    f3 = 1 + 4 * np.exp(-1.65e5 * (1 - sig) ** 2)
    og = OG / d                       # up positive: Ikeda's (1 - OG/d) is (1 + og)
    below = 1 + og
    if np.any(below <= 0):
        raise ValueError("the roll axis G is below the keel (OG < -d)")
    H0p = H0 / below
    sigp = (sig + og) / below
    if np.any(sigp <= 0):
        raise ValueError("no section area below the roll axis (G too low for the eddy model)")
    gamma = (math.sqrt(math.pi) * f3 * (rmax + 2 * M / H * np.sqrt(Ac ** 2 + Bc ** 2))
             / (2 * d * below * np.sqrt(H0p * sigp)))
    return gamma, rmax, a1, a3, sig


class IkedaRangeWarning(LewisRangeWarning):
    """Some sections lie outside the range of Ikeda's eddy formula and were dropped or
    clipped by the rule of :func:`eddy_section_validity` (docs/theory.md §6.7). A
    :class:`~seakeep.hydro.section_geometry.LewisRangeWarning`: sections clipped to the Lewis
    range are named in it too, so the eddy model gives one warning, not two."""


#: a section whose beam or local draught is below this fraction of the hull's largest is a
#: fine end: dropped from the eddy sum (docs/theory.md §6.7)
FINE_END_FRACTION = 0.01
#: area coefficient given to sections with sigma > 1 (bulbs): the fullest round-bilged form
BULB_SIGMA = 0.99


def eddy_section_validity(beam, draft, sigma, OG, *, stations=None,
                          fine_fraction: float = FINE_END_FRACTION, warn: bool = True):
    """The validity rule of Ikeda's sectional eddy formula (docs/theory.md §6.7).

    Ikeda's eddy formula was fitted on two-dimensional Lewis-form cylinders rolling about an
    axis within their depth; its shape functions f1, f2, f3 are fits over
    ``0 < sigma <= 1`` (``f2`` grows like ``exp(5 (sigma - 1))`` above it). Each section is

    * **dropped** (no eddy damping) if it is a fine end: beam or local draught below
      ``fine_fraction`` of the hull's largest (near-zero beam or draught, a stem or a skeg),
    * **dropped** if the roll axis lies below the part of the section that holds its area:
      ``1 + OG/d <= 0`` (G below the local keel) or ``sigma + OG/d <= 0`` (the area below G,
      ``sigma' = (sigma + OG/d)/(1 + OG/d)`` of the formula, is not positive). Such sections
      are shallow ends of a hull with G below the waterline (a tanker's stern); their eddy
      damping, of order ``d^4``, is negligible beside the deep sections',
    * **clipped** to ``sigma = 0.99`` if ``sigma > 1`` (a bulb or tumblehome wider below the
      waterline than at it: beyond the fit of f1-f2; 0.99 is the fullest round-bilged form,
      for f3's sharp-corner factor belongs to exactly rectangular sections, sigma = 1), and to
      the Lewis bounds
      (:func:`seakeep.hydro.section_geometry.lewis_bounds`) otherwise,

    with one :class:`IkedaRangeWarning` naming the stations and what was done.

    Parameters
    ----------
    beam, draft, sigma : array_like (n,)
        waterline beams (m), local draughts (m), area coefficients of the sections.
    OG : float
        height of G above the waterline, m (positive up).
    stations : array_like (n,), optional
        x positions (m) or labels for the warning.

    Returns
    -------
    keep : ndarray of bool (n,)
        sections the formula is evaluated on.
    sigma_used : ndarray (n,)
        clipped area coefficients (the given value where nothing was done; 0 where dropped).
    """
    b = np.atleast_1d(np.asarray(beam, float))
    d = np.atleast_1d(np.asarray(draft, float))
    s = np.broadcast_to(np.asarray(sigma, float), b.shape).copy()
    wet = (b > 0) & (d > 0)
    bmax, dmax = b.max(initial=0.0), d.max(initial=0.0)
    fine = wet & ((b < fine_fraction * bmax) | (d < fine_fraction * dmax))
    ok = wet & ~fine
    H0 = np.where(ok, b / (2 * np.where(ok, d, 1.0)), 1.0)
    lo, hi = lewis_bounds(H0)
    s_used = np.where(ok, np.clip(np.where(s > 1.0, BULB_SIGMA, s), lo, hi), 0.0)
    og = OG / np.where(ok, d, 1.0)
    low_axis = ok & ((1 + og <= 0) | (s_used + og <= 0))
    keep = ok & ~low_axis
    clipped = keep & (np.abs(s_used - s) > 1e-12)
    if warn and (fine.any() or low_axis.any() or clipped.any()):
        def label(i):
            if stations is None:
                return f"#{i}"
            v = np.asarray(stations)[i]
            return (f"x = {float(v):.4g} m" if np.issubdtype(np.asarray(stations).dtype,
                                                              np.number) else str(v))
        items = []
        for i in np.nonzero(fine)[0]:
            items.append(f"{label(i)}: dropped (fine end: beam {b[i]:.3g} m, draught "
                         f"{d[i]:.3g} m, below {fine_fraction:.0%} of {bmax:.3g} m / "
                         f"{dmax:.3g} m)")
        for i in np.nonzero(low_axis)[0]:
            items.append(f"{label(i)}: dropped (roll axis below the section's area: "
                         f"OG/d = {og[i]:.3g}, sigma = {s_used[i]:.3g})")
        for i in np.nonzero(clipped)[0]:
            why = "bulb/tumblehome, sigma > 1" if s[i] > 1 else "Lewis range"
            items.append(f"{label(i)}: sigma {s[i]:.4g} -> {s_used[i]:.4g} ({why})")
        warnings.warn(f"Ikeda eddy damping: {len(items)} section(s) outside the formula's "
                      f"range (docs/theory.md §6.7): " + "; ".join(items),
                      IkedaRangeWarning, stacklevel=3)
    return keep, np.where(keep, s_used, 0.0)


def eddy_damping_sectional(omega, phi_a, beam, draft, sigma, OG, bilge_radius_m=None,
                           rho: float = RHO, *, stations=None, warn: bool = True):
    """Zero-speed eddy-making roll damping per unit length of naked-hull sections
    (Ikeda, Himeno & Tanaka 1978; ITTC 7.5-02-07-04.5 sec 2.2.4), N m s / m::

        B'_E0 = (4/(3 pi)) rho d^4 omega phi_a C_R
        C_R = (r_max/d)^2 C_P [(1 - f1 R/d)(1 + OG/d - f1 R/d) + f2 (H0 - f1 R/d)^2]
        C_P = 0.5 [0.87 exp(-gamma) - 4 exp(-0.187 gamma) + 3]
        f1 = 0.5 [1 + tanh(20 (sigma - 0.7))]
        f2 = 0.5 [1 - cos(pi sigma)] - 1.5 [1 - exp(-5 (1 - sigma))] sin^2(pi sigma)

    (quadratic damping ``0.5 rho d^4 C_R phi'|phi'|`` linearised). gamma from
    :func:`eddy_velocity_ratio`; R the bilge radius (:func:`bilge_radius` if not given).
    ``omega`` (rad/s) and ``phi_a`` (rad) are scalars; the section arrays broadcast. OG up
    positive. Negative C_R (odd sections) is set to zero. Sections outside the formula's
    range (fine ends, a roll axis below the section's area, sigma above 1 or outside the
    Lewis range) are dropped or clipped by :func:`eddy_section_validity` (docs/theory.md
    §6.7), with one :class:`IkedaRangeWarning` naming ``stations`` (x positions, m, or
    labels; default: indices) unless ``warn=False``.
    """
    _pos("omega", omega)
    _pos("phi_a", phi_a)
    beam = np.atleast_1d(np.asarray(beam, float))
    draft = np.atleast_1d(np.asarray(draft, float))
    sigma = np.broadcast_to(np.asarray(sigma, float), beam.shape)
    wet, sig_ok = eddy_section_validity(beam, draft, sigma, OG, stations=stations, warn=warn)
    out = np.zeros(beam.shape)
    if not wet.any():
        return out
    b, d = beam[wet], draft[wet]
    # the sigma is inside the Lewis range already: lewis_form has nothing to clip or report
    gamma, rmax, _, _, sig = eddy_velocity_ratio(b, d, sig_ok[wet], OG)
    R = (bilge_radius(b, d, sig) if bilge_radius_m is None
         else np.broadcast_to(np.asarray(bilge_radius_m, float), beam.shape)[wet])
    H0 = b / (2 * d)
    og = OG / d
    f1 = 0.5 * (1 + np.tanh(20 * (sig - 0.7)))
    f2 = (0.5 * (1 - np.cos(math.pi * sig))
          - 1.5 * (1 - np.exp(-5 * (1 - sig))) * np.sin(math.pi * sig) ** 2)
    Cp = 0.5 * (0.87 * np.exp(-gamma) - 4 * np.exp(-0.187 * gamma) + 3)
    fr = f1 * R / d
    CR = (rmax / d) ** 2 * Cp * ((1 - fr) * (1 + og - fr) + f2 * (H0 - fr) ** 2)
    CR = np.maximum(CR, 0.0)
    out[wet] = 4.0 / (3.0 * math.pi) * rho * d ** 4 * omega * phi_a * CR
    return out


def eddy_damping_sections(omega, phi_a, x, beam, draft, sigma, OG, bilge_radius_m=None,
                          rho: float = RHO, *, warn: bool = True) -> float:
    """Zero-speed eddy roll damping of the hull, N m s: :func:`eddy_damping_sectional`
    integrated over the section positions ``x`` (m) by the trapezoidal rule."""
    x = np.asarray(x, float)
    if x.ndim != 1 or x.size < 2 or np.any(np.diff(x) <= 0):
        raise ValueError("section positions x must be strictly increasing (at least 2)")
    b = eddy_damping_sectional(omega, phi_a, beam, draft, sigma, OG, bilge_radius_m, rho,
                               stations=x, warn=warn)
    return float(np.trapezoid(b, x))


# ----------------------------------------------------------------------------- bilge keels


def bilge_keel_damping(omega, phi_a, B: float, d: float, sigma: float, OG: float,
                       keel: BilgeKeel, bilge_radius_m: float | None = None,
                       rho: float = RHO) -> dict[str, float]:
    """Roll damping of a pair of bilge keels at zero speed (Ikeda, Komatsu, Himeno & Tanaka
    1979; ITTC 7.5-02-07-04.5 sec 2.2.5.1), from the midship section (B, d, sigma), N m s.

    Normal force on the keels (both keels; quadratic in the local velocity ``f r_b phi'``)::

        B_N = (8/(3 pi)) rho r_b^3 b omega phi_a f^2 C_D l,   C_D = 22.5 b/(pi r_b phi_a f) + 2.4

    Pressure the keels create on the hull::

        B_H = (4/(3 pi)) rho r_b^2 d^2 omega phi_a f^2 I l,   I = -A0 C_p- + B0 C_p+
        C_p+ = 1.2,  C_p- = -22.5 b/(pi r_b phi_a f) - 1.2,  S0 = 0.3 pi f r_b phi_a + 1.95 b
        m1 = R/d, m2 = OG_I/d, m3 = 1 - m1 - m2, m4 = H0 - m1,
        m5 = (0.414 H0 + 0.0651 m1^2 - (0.382 H0 + 0.0106) m1) / ((H0 - 0.215 m1)(1 - 0.215 m1))
        m6 = (0.414 H0 + 0.0651 m1^2 - (0.382 + 0.0106 H0) m1) / ((H0 - 0.215 m1)(1 - 0.215 m1))
        m7 = S0/d - 0.25 pi m1 if S0 > 0.25 pi R else 0
        m8 = m7 + 0.414 m1 if S0 > 0.25 pi R else m7 + 1.414 m1 (1 - cos(S0/R))
        A0 = (m3 + m4) m8 - m7^2
        B0 = m4^3 / (3 (H0 - 0.215 m1)) + (1 - m1)^2 (2 m3 - m2) / (6 (1 - 0.215 m1)) + m1 (m3 m5 + m4 m6)

    with ``f = 1 + 0.3 exp(-160 (1 - sigma))`` the velocity increase at the bilge,
    ``r_b = d sqrt((H0 - 0.293 R/d)^2 + (1 + OG/d - 0.293 R/d)^2)`` the distance from G to the
    keel at the middle of the bilge circle, ``OG_I = -OG`` (Ikeda's downward OG) and ``l`` the
    keel length. For R = 0, ``A0 = (m3 + m4) m7 - m7^2`` and ``B0 = H0^2/3 + (2 m3 - m2)/6``:
    the moments of a uniform C_p- over S0 on the side and on the bottom and of a C_p+ falling
    linearly from the keel to the waterline and to the centreline. The keels' wave damping is
    neglected (small, ITTC). Bilge-keel damping is taken speed independent (Ikeda).

    Returns
    -------
    dict with ``normal``, ``hull_pressure``, ``total`` (N m s) and ``r_b`` (m), ``f``, ``C_D``.
    """
    for name, v in (("omega", omega), ("phi_a", phi_a), ("B", B), ("d", d),
                    ("sigma", sigma), ("rho", rho)):
        _pos(name, v)
    R = float(bilge_radius(B, d, sigma)) if bilge_radius_m is None else float(bilge_radius_m)
    _nonneg("bilge radius", R)
    b = keel.b
    H0 = B / (2 * d)
    ogI = -OG / d
    rb = d * math.hypot(H0 - 0.293 * R / d, 1 - ogI - 0.293 * R / d)
    f = 1 + 0.3 * math.exp(-160 * (1 - sigma))
    w = np.asarray(omega, float)
    phi = np.asarray(phi_a, float)
    kc = 22.5 * b / (math.pi * rb * phi * f)
    CD = kc + 2.4
    BN = 8.0 / (3.0 * math.pi) * rho * rb ** 3 * b * w * phi * f * f * CD * keel.length
    Cpm = -kc - 1.2
    Cpp = 1.2
    S0 = 0.3 * math.pi * f * rb * phi + 1.95 * b
    m1 = R / d
    m2 = ogI
    m3 = 1 - m1 - m2
    m4 = H0 - m1
    den = (H0 - 0.215 * m1) * (1 - 0.215 * m1)
    m5 = (0.414 * H0 + 0.0651 * m1 ** 2 - (0.382 * H0 + 0.0106) * m1) / den
    m6 = (0.414 * H0 + 0.0651 * m1 ** 2 - (0.382 + 0.0106 * H0) * m1) / den
    past_arc = S0 > 0.25 * math.pi * R
    m7 = np.where(past_arc, S0 / d - 0.25 * math.pi * m1, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        m8 = np.where(past_arc, m7 + 0.414 * m1,
                      m7 + 1.414 * m1 * (1 - np.cos(np.where(R > 0, S0 / max(R, 1e-300), 0.0))))
    A0 = (m3 + m4) * m8 - m7 ** 2
    B0 = (m4 ** 3 / (3 * (H0 - 0.215 * m1)) + (1 - m1) ** 2 * (2 * m3 - m2) / (6 * (1 - 0.215 * m1))
          + m1 * (m3 * m5 + m4 * m6))
    I = -A0 * Cpm + B0 * Cpp
    BH = 4.0 / (3.0 * math.pi) * rho * rb ** 2 * d ** 2 * w * phi * f * f * I * keel.length
    return {"normal": BN, "hull_pressure": BH, "total": BN + BH, "r_b": rb, "f": f, "C_D": CD}
