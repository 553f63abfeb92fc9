"""Ikeda's forward-speed corrections of the eddy and wave roll damping and the thesis's speed
correction of zero-speed decay-test coefficients (thesis eq 4.1.6-4.1.16; docs/theory.md §6.3).
"""

from __future__ import annotations

import warnings

import numpy as np

from ...constants import G
from .components import HullParams, _nonneg, _pos, lift_damping

__all__ = ["eddy_speed_factor", "wave_speed_factor", "speed_corrected_decay_coefficients"]


def eddy_speed_factor(omega, L: float, U):
    """Ikeda's forward-speed reduction of the eddy damping (thesis eq 4.1.15)::

        B_E / B_E0 = (0.04 omega L)^2 / (U^2 + (0.04 omega L)^2)   (= K^2/(1+K^2), K = 0.04 omega L/U)
    """
    _pos("L", L)
    w = np.asarray(omega, float)
    U = np.asarray(U, float)
    k = (0.04 * w * L) ** 2
    return k / (U * U + k)


def wave_speed_factor(omega, U, d: float, g: float = G):
    """Ikeda's 3-D forward-speed correction of the wave (radiation) roll damping
    (thesis eq 4.1.9-4.1.12, Himeno 1981)::

        B_W/B_W0 = 0.5 [(A2 + 1) + (A2 - 1) tanh(20 (Om - 0.3)) + (2 A1 - A2 - 1) exp(-150 (Om - 0.25)^2)]

    with ``Om = U omega / g``, ``xi = omega^2 d / g``, ``A1 = 1 + xi^-1.2 exp(-2 xi)``,
    ``A2 = 0.5 + xi^-1 exp(-2 xi)``. At U = 0 it is ``1 + (2 A1 - A2 - 1) exp(-9.375)/2 + ...``
    (1.0016 at xi = 0.063, the A-1 at its roll frequency: not exactly 1); it tends to A2 at
    high speed.
    """
    _pos("d", d)
    _pos("omega", omega)
    w = np.asarray(omega, float)
    Om = np.asarray(U, float) * w / g
    xi = w * w * d / g
    A1 = 1.0 + xi ** -1.2 * np.exp(-2 * xi)
    A2 = 0.5 + np.exp(-2 * xi) / xi
    return 0.5 * ((A2 + 1) + (A2 - 1) * np.tanh(20 * (Om - 0.3))
                  + (2 * A1 - A2 - 1) * np.exp(-150 * (Om - 0.25) ** 2))


def speed_corrected_decay_coefficients(B1: float, B2: float, B3: float, omega0: float, U: float,
                                       hull_params, B44_wave_zero: float, *,
                                       wave_correction: bool = True,
                                       friction_correction: bool = False,
                                       kappa: str = "thesis"
                                       ) -> tuple[float, float, float, dict[str, float]]:
    """Decay-test roll damping at zero speed -> viscous damping coefficients at speed U
    (thesis eq 4.1.6-4.1.16).

    The thesis's split of the zero-speed decay coefficients (eq 4.1.5) is:

    * ``B44(omega0, U=0)`` - the potential (wave radiation) damping at the natural frequency -
      is part of B1 but is already produced by the memory force, so it is removed from B1
      (eq 4.1.6);
    * with no bilge keels, the rest of B1 is friction (Himeno 1981), whose speed dependence
      the thesis neglects: kept as is (``friction_correction=True`` applies Tamiya's
      ``1 + 4.1 U/(omega0 L)`` to it instead, an option not in the thesis);
    * B2 and B3 are the eddy component (the only nonlinear one): both are multiplied by
      :func:`eddy_speed_factor` at omega0 (eq 4.1.15-4.1.16);
    * lift ``B44,L(U)`` (:func:`lift_damping`, eq 4.1.13) is added to B1;
    * the 3-D wave correction ``B44,S`` (eq 4.1.8-4.1.9) is added to B1. Eq 4.1.9 is garbled
      in the text; it is read here as ``B44,S = B44(omega0, 0) (r(Omega) - r(0))`` with r
      :func:`wave_speed_factor` - so that the wave damping at speed totals
      ``B44(omega0, U) + B44,S ~ r(Omega) B44(omega0, 0)`` (Ikeda's correction) and eq 4.1.16
      reduces to eq 4.1.6 at U = 0 (``r(0)`` is subtracted, not 1: at roll frequencies r(0)
      exceeds 1 by ~1e-3, and the zero-speed result should be exact). ``wave_correction=False`` drops it (the memory force then
      carries the only wave damping).

    Parameters
    ----------
    B1, B2, B3 : float
        zero-speed decay coefficients of eq 4.1.5 (N m s, N m s^2, N m s^3), e.g. from
        :func:`seakeep.damping.identification.decay_coefficients_si`.
    omega0 : float
        natural roll frequency, rad/s (frequency of the eddy and wave corrections).
    U : float
        ship speed, m/s.
    hull_params : HullParams or mapping
        L, B, d, Cb, Cm, OG (up positive), rho, g.
    B44_wave_zero : float
        potential roll damping about G at omega0 and zero speed, N m s (the strip-theory
        B44 of the memory force).

    Returns
    -------
    B1', B2', B3' and a dict of components: ``B1_decay``, ``wave_zero``, ``friction``,
    ``lift``, ``wave_3d`` (N m s), ``eddy_factor``, ``wave_factor``, ``B2`` (N m s^2),
    ``B3`` (N m s^3), ``B1`` (N m s).
    """
    hp = HullParams.coerce(hull_params)
    _pos("omega0", omega0)
    _nonneg("U", U)
    _nonneg("B44_wave_zero", B44_wave_zero)
    friction = B1 - B44_wave_zero
    if friction < 0:
        warnings.warn(f"decay B1 = {B1:.4g} N m s is smaller than the potential damping "
                      f"B44(omega0, 0) = {B44_wave_zero:.4g} N m s: the linear viscous part is "
                      f"negative", stacklevel=2)
    if friction_correction:
        friction = friction * (1.0 + 4.1 * U / (omega0 * hp.L))
    lift = float(lift_damping(U, hp.L, hp.d, hp.B, hp.Cm, hp.OG, hp.rho, kappa))
    r = float(wave_speed_factor(omega0, U, hp.d, hp.g))
    r0 = float(wave_speed_factor(omega0, 0.0, hp.d, hp.g))
    wave_3d = B44_wave_zero * (r - r0) if wave_correction else 0.0
    fe = float(eddy_speed_factor(omega0, hp.L, U))
    b1 = friction + lift + wave_3d
    b2 = B2 * fe
    b3 = B3 * fe
    comps = {"B1_decay": float(B1), "wave_zero": float(B44_wave_zero),
             "friction": float(friction), "lift": lift, "wave_3d": float(wave_3d),
             "eddy_factor": fe, "wave_factor": r, "B1": float(b1), "B2": float(b2),
             "B3": float(b3)}
    return float(b1), float(b2), float(b3), comps
