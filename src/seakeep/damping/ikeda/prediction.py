"""Ikeda's component method for a hull without a decay test (Ikeda, Himeno & Tanaka 1978;
Himeno 1981; ITTC 7.5-02-07-04.5): the components of :mod:`.components` with the speed
factors of :mod:`.speed`, and the split into linear and quadratic coefficients.
"""

from __future__ import annotations

import math
import warnings

import attrs
import numpy as np

from ...constants import RHO, G
from .components import (
    NU_SEAWATER,
    BilgeKeel,
    HullParams,
    _nonneg,
    _pos,
    bilge_keel_damping,
    eddy_damping_sections,
    friction_damping,
    lift_damping,
)
from .speed import eddy_speed_factor, wave_speed_factor

__all__ = ["IkedaPrediction", "ikeda_prediction"]


@attrs.frozen(eq=False)
class IkedaPrediction:
    """Result of :func:`ikeda_prediction`.

    Attributes
    ----------
    B44 : float
        equivalent linear roll damping at (omega, phi_a, U), N m s (wave part included only if
        ``B44_wave_zero`` was given).
    components : dict
        ``friction``, ``eddy``, ``lift``, ``wave``, ``bilge_keel_normal``,
        ``bilge_keel_pressure`` (N m s).
    B1, B2 : float
        linear (N m s) and quadratic (N m s^2) coefficients with
        ``B44(phi) = B1 + (8/(3 pi)) omega phi B2`` tangent at phi_a (amplitude dependence).
    B44_hat, components_hat : non-dimensional ``B44 / (rho V B^2) sqrt(B/(2 g))``.
    """

    B44: float
    components: dict
    B1: float
    B2: float
    B44_hat: float
    components_hat: dict
    omega: float
    phi_a: float
    U: float


def _prediction_components(omega, phi_a, U, x, beam, draft, sigma, hp: HullParams,
                           keel, R_mid, B44_wave_zero, kappa, turbulent):
    comps = {}
    comps["friction"] = float(friction_damping(omega, phi_a, U, hp.L, hp.B, hp.d, hp.Cb,
                                               hp.OG, hp.rho, hp.nu, turbulent))
    be0 = eddy_damping_sections(omega, phi_a, x, beam, draft, sigma, hp.OG, None, hp.rho)
    comps["eddy"] = be0 * float(eddy_speed_factor(omega, hp.L, U))
    comps["lift"] = float(lift_damping(U, hp.L, hp.d, hp.B, hp.Cm, hp.OG, hp.rho, kappa))
    comps["wave"] = (0.0 if B44_wave_zero is None
                     else float(B44_wave_zero) * float(wave_speed_factor(omega, U, hp.d, hp.g)))
    if keel is None:
        comps["bilge_keel_normal"] = comps["bilge_keel_pressure"] = 0.0
    else:
        bk = bilge_keel_damping(omega, phi_a, hp.B, hp.d, hp.Cm, hp.OG, keel, R_mid, hp.rho)
        comps["bilge_keel_normal"] = float(bk["normal"])
        comps["bilge_keel_pressure"] = float(bk["hull_pressure"])
    return comps


def ikeda_prediction(x, beam, draft, area, *, omega: float, phi_a: float, U: float = 0.0,
                     L: float, OG: float, Cb: float | None = None, Cm: float | None = None,
                     B: float | None = None, d: float | None = None,
                     bilge_keel: BilgeKeel | None = None, bilge_radius_mid: float | None = None,
                     B44_wave_zero: float | None = None, rho: float = RHO,
                     g: float = G, nu: float = NU_SEAWATER, kappa: str = "thesis",
                     turbulent_friction: bool = True) -> IkedaPrediction:
    """Roll damping of a hull without a decay test by Ikeda's component method
    (Ikeda, Himeno & Tanaka 1978; Himeno 1981; ITTC 7.5-02-07-04.5).

    ``B44 = B_F + B_E + B_L + B_W + B_BK``: friction (:func:`friction_damping`, Tamiya speed
    factor), eddy from the sections (:func:`eddy_damping_sections`, times
    :func:`eddy_speed_factor`), lift (:func:`lift_damping`), wave (``B44_wave_zero`` times
    :func:`wave_speed_factor`; **left out when B44_wave_zero is None**, because in seakeep the
    potential damping is in the memory force), bilge keels (:func:`bilge_keel_damping`, from
    the midship section, speed independent).

    The linear/quadratic split follows from the amplitude dependence: B1 and B2 are the
    tangent of ``B44(phi) = B1 + (8/(3 pi)) omega phi B2`` at phi_a (central difference,
    +-1 %); friction (laminar), lift and wave are linear, eddy quadratic, bilge keels both.

    Parameters
    ----------
    x, beam, draft, area : array_like
        section positions (m, increasing), waterline beams (m), draughts (m) and immersed
        areas (m^2) of the sections; zero beam/draught sections contribute nothing.
    omega, phi_a, U : float
        roll frequency (rad/s), amplitude (rad), speed (m/s).
    L : float
        length between perpendiculars, m.
    OG : float
        height of G above the waterline, m (positive up).
    Cb, Cm, B, d : float, optional
        block and midship coefficients, beam and draught; default from the sections
        (``Cb = volume/(L B d)``, Cm = area coefficient of the largest section).
    bilge_keel : BilgeKeel, optional
    bilge_radius_mid : float, optional
        midship bilge radius (m); default from Cm (:func:`bilge_radius`).
    B44_wave_zero : float, optional
        zero-speed potential roll damping at omega about G, N m s.

    Returns
    -------
    IkedaPrediction
    """
    x = np.asarray(x, float)
    beam = np.asarray(beam, float)
    draft = np.asarray(draft, float)
    area = np.asarray(area, float)
    if not (x.shape == beam.shape == draft.shape == area.shape) or x.ndim != 1:
        raise ValueError("x, beam, draft and area must be 1-D arrays of the same length")
    _pos("omega", omega)
    _pos("phi_a", phi_a)
    _nonneg("U", U)
    _nonneg("section beams", beam)
    _nonneg("section draughts", draft)
    _nonneg("section areas", area)
    wet = (beam > 0) & (draft > 0)
    if not wet.any():
        raise ValueError("no wetted section (all beams or draughts are zero)")
    sigma = np.where(wet, area / np.where(wet, beam * draft, 1.0), 0.0)
    imax = int(np.argmax(area))
    B_ = float(beam.max()) if B is None else float(B)
    d_ = float(draft.max()) if d is None else float(d)
    vol = float(np.trapezoid(area, x))
    Cb_ = vol / (L * B_ * d_) if Cb is None else float(Cb)
    Cm_ = float(area[imax] / (beam[imax] * draft[imax])) if Cm is None else float(Cm)
    hp = HullParams(L=L, B=B_, d=d_, Cb=Cb_, Cm=Cm_, OG=OG, rho=rho, g=g, nu=nu)

    def total(phi):
        c = _prediction_components(omega, phi, U, x, beam, draft, sigma, hp, bilge_keel,
                                   bilge_radius_mid, B44_wave_zero, kappa, turbulent_friction)
        return sum(c.values()), c

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")      # the clipping warning once is enough
        b_lo, _ = total(phi_a * 0.99)
        b_hi, _ = total(phi_a * 1.01)
    b44, comps = total(phi_a)
    slope = (b_hi - b_lo) / (0.02 * phi_a)
    B2 = slope * 3.0 * math.pi / (8.0 * omega)
    B1 = b44 - slope * phi_a
    to_hat = 1.0 / (rho * hp.volume * hp.B ** 2) * math.sqrt(hp.B / (2 * g))
    return IkedaPrediction(B44=float(b44), components=comps, B1=float(B1), B2=float(B2),
                           B44_hat=float(b44 * to_hat),
                           components_hat={k: v * to_hat for k, v in comps.items()},
                           omega=float(omega), phi_a=float(phi_a), U=float(U))
