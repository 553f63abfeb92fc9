"""Global (whole-hull) coefficients from a 3D method, in the form the strip provider gives.

A coefficient provider that does not work section by section (a 3D panel method such as the
``capytaine`` plugin) returns a :class:`GlobalCoefficients`: zero-speed added mass
``A_ij(w)``, damping ``B_ij(w)`` (i, j = heave, roll, pitch, rotations about the CG),
``A_ij(inf)`` and a source of wave-excitation transfer functions. It offers the same methods as
the strip provider's :class:`seakeep.hydro.providers.HydroCoefficients` where that makes sense:

* :meth:`GlobalCoefficients.global_at` -> the Dataset layout of
  :func:`seakeep.hydro.strip.global_coefficients` (``added_mass``, ``damping`` over
  (omega, dof_i, dof_j), ``added_mass_inf``, ``damping_inf``);
* :meth:`GlobalCoefficients.coefficients` and :meth:`GlobalCoefficients.excitation`, so that
  the object can be passed as both ``coefficients`` and ``excitation`` of
  :func:`seakeep.hydro.rao.solve_rao`;
* :meth:`GlobalCoefficients.radiation_operators`, the time-domain operators the ``memory``
  model convolves.

Both implement :class:`seakeep.api.Coefficients`. It has no ``sectional`` Dataset
(``has_sections`` is False): reading it raises :class:`NoSectionalCoefficients` (a
:class:`~seakeep.schema.CaseError` that says which models need sections).

Forward speed (an approximation)
--------------------------------
The 3D coefficients are zero-speed ones. With speed U they are taken at the encounter
frequency and the Salvesen-Tuck-Faltinsen (1970) speed terms *without* end terms are added,
the same algebra as :mod:`seakeep.hydro.strip` with the section integrals replaced by the 3D
zero-speed values (superscript 0, w = |w_e|)::

    A35 = A35^0 - U/w^2 B33^0       B35 = B35^0 + U A33^0
    A53 = A53^0 + U/w^2 B33^0       B53 = B53^0 - U A33^0
    A55 = A55^0 + U^2/w^2 A33^0     B55 = B55^0 + U^2/w^2 B33^0

heave, roll and their couplings unchanged; at infinite frequency ``B35 = U A33(inf)``,
``B53 = -U A33(inf)``. Diffraction: the provider's zero-speed problem at the encounter
frequency ("encounter-frequency mapping") plus STF's pitch term ``F5 += -U/(i w_e) F3``.
This is what codes built on zero-speed panel results usually do; it ignores the steady-flow
interaction (m-terms) that a true forward-speed 3D method would resolve.

Time domain (derived once, used by ``memory``)
----------------------------------------------
The STF terms above are exactly those of a *relative-motion* form: with the zero-speed
complex added mass ``Q(w) = A^0(w) - i B^0(w)/w``, ``N`` the 3x3 matrix with ``N[heave, pitch]
= 1`` (zero elsewhere) and the relative velocity ``u = eta' + U N eta`` (a pitching section
at speed U sees the vertical velocity ``eta3' - x eta5' + U eta5``), the radiation force is
``F = -(d/dt - U N^T) [Q * u]``. With the zero-speed kernel
``K(t) = (2/pi) int_0^inf B^0(w) cos(w t) dw`` (thesis eq 4.2.2) and ``g(t) = int_0^t K`` the
momentum is ``m = A(inf) u + int g(tau) u(t - tau) d tau``, so::

    F = -A(inf) eta'' - D (eta', eta) - int K6(tau) (eta', eta)(t - tau) d tau
    D = [U (A_inf N - N^T A_inf) | -U^2 N^T A_inf N]                           (3 x 6)
    K6(tau) = (K(tau) - U N^T g(tau)) [I | U N]                                 (3 x 6)

Transformed back to the frequency domain this gives the table above term by term, the
``U^2/w^2`` terms included, without kernels of ``B(w)/w^2``, which would be singular.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import xarray as xr

from ..constants import G
from ..schema import CaseError
from ..units import to_knots
from .kernels import retardation_kernel
from .strip import DOFS

__all__ = ["GlobalCoefficients", "NoSectionalCoefficients", "speed_terms"]

_H, _R, _P = 0, 1, 2


class NoSectionalCoefficients(CaseError, AttributeError):
    """Raised when a model asks a global-coefficient provider for sectional coefficients."""


def _as33(name, a, n=None):
    v = np.asarray(a, dtype=float)
    want = (3, 3) if n is None else (n, 3, 3)
    if v.shape != want:
        raise ValueError(f"{name} must have shape {want}, got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} contains non-finite values")
    return v


def speed_terms(A0: np.ndarray, B0: np.ndarray, we: np.ndarray, U: float):
    """STF forward-speed terms (no end terms) on zero-speed global coefficients.

    Parameters
    ----------
    A0, B0 : (n, 3, 3) zero-speed added mass and damping at ``|w_e|``.
    we : (n,) ``|w_e|``, rad/s (> 0).
    U : speed, m/s.

    Returns
    -------
    (A, B) : (n, 3, 3), the table of the module docstring.
    """
    A, B = A0.copy(), B0.copy()
    if U == 0.0:
        return A, B
    r1, r2 = U / we**2, U**2 / we**2
    A33, B33 = A0[:, _H, _H], B0[:, _H, _H]
    A[:, _H, _P] -= r1 * B33
    B[:, _H, _P] += U * A33
    A[:, _P, _H] += r1 * B33
    B[:, _P, _H] -= U * A33
    A[:, _P, _P] += r2 * A33
    B[:, _P, _P] += r2 * B33
    return A, B


class GlobalCoefficients:
    """Zero-speed global coefficients of one hull and loading (see the module docstring).

    Parameters
    ----------
    omega : (n,) frequencies of the radiation data, rad/s, strictly increasing, > 0. The
        memory kernels integrate B over this grid (thesis Appendix 3: ``d_omega <= pi / t_max``
        for a plain trapezoid; the Filon rule of :mod:`seakeep.hydro.kernels` is exact for
        piecewise-linear B) with a power-law tail beyond its end.
    added_mass, damping : (n, 3, 3), heave/roll/pitch about the CG, SI (kg, kg m, kg m^2, /s).
    added_mass_inf : (3, 3), the infinite-frequency added mass.
    z_cg : CG height above the calm water, m.
    provider : name of the provider that made it.
    excitation_source : callable ``(omega, heading, U, part) -> (n, 3) complex``, optional
        the excitation per unit wave amplitude (seakeep convention ``F(t) = Re(F a e^{i w_e
        t})``, phase relative to the elevation at the CG), ``part`` one of
        ``"froude_krylov"`` and ``"diffraction"``; for U > 0 the diffraction part is the
        encounter-frequency mapping *without* the STF pitch term (added here).
    attrs : dict, optional
        anything worth keeping (mesh size, method, ...).
    g, depth : gravity (m/s^2) and water depth (m) of the dispersion relation that gives the
        encounter frequency of the excitation with speed.
    """

    def __init__(self, omega, added_mass, damping, added_mass_inf, *, z_cg: float,
                 provider: str, excitation_source: Callable | None = None,
                 attrs: dict | None = None, g: float = G, depth: float = math.inf):
        w = np.asarray(omega, dtype=float)
        if w.ndim != 1 or w.size < 2 or np.any(~np.isfinite(w)) or np.any(w <= 0) or np.any(
                np.diff(w) <= 0):
            raise ValueError("omega must be a strictly increasing 1-D array of positive "
                             "frequencies (at least 2)")
        self.omega = w
        self.added_mass = _as33("added_mass", added_mass, w.size)
        self.damping = _as33("damping", damping, w.size)
        self.added_mass_inf = _as33("added_mass_inf", added_mass_inf)
        if not math.isfinite(z_cg):
            raise ValueError("z_cg must be finite")
        self.z_cg = float(z_cg)
        self.provider = str(provider)
        self.excitation_source = excitation_source
        self.attrs = dict(attrs or {})
        self._g, self._depth = float(g), float(depth)

    # ------------------------------------------------------------------ what it is not

    #: global coefficients have no sections (:class:`seakeep.api.Coefficients`)
    has_sections = False

    @property
    def sectional(self):
        raise NoSectionalCoefficients(
            f"the coefficient provider {self.provider!r} gives global (3D) coefficients, not "
            "sectional ones: use 'memory' and 'diffraction-rao' with it (the 'diffraction' "
            "convolution and other section-by-section models need a strip provider such as "
            "'lewis')", key="run.coefficients")

    @classmethod
    def from_dataset(cls, ds: xr.Dataset, **kw) -> GlobalCoefficients:
        """From a zero-speed Dataset of the :func:`seakeep.hydro.strip.global_coefficients`
        layout (e.g. a strip provider's ``global_at(0)``: a 2D-based reference)."""
        c = ds.transpose("omega", "dof_i", "dof_j")
        if float(ds.attrs.get("speed", 0.0)) != 0.0:
            raise ValueError("from_dataset needs zero-speed coefficients")
        return cls(c["omega"].values, c["added_mass"].values, c["damping"].values,
                   c["added_mass_inf"].values, **kw)

    @property
    def omega_range(self) -> tuple[float, float]:
        """Encounter frequencies that can be solved (:func:`seakeep.hydro.rao.solve_rao`)."""
        return float(self.omega[0]), float(self.omega[-1])

    # ------------------------------------------------------------------ frequency domain

    def _interp(self, values: np.ndarray, w: np.ndarray) -> np.ndarray:
        lo, hi = self.omega_range
        tol = 1e-9 * max(1.0, hi)
        if np.any(w < lo - tol) or np.any(w > hi + tol):
            bad = w[(w < lo - tol) | (w > hi + tol)]
            raise ValueError(f"frequency {bad.flat[0]!r} rad/s outside the range of the "
                             f"{self.provider} coefficients [{lo:g}, {hi:g}] rad/s")
        wc = np.clip(w, lo, hi)
        j = np.clip(np.searchsorted(self.omega, wc, side="right") - 1, 0, self.omega.size - 2)
        t = ((wc - self.omega[j]) / (self.omega[j + 1] - self.omega[j]))[:, None, None]
        return values[j] * (1 - t) + values[j + 1] * t

    def global_at(self, speed: float = 0.0, omega_e=None) -> xr.Dataset:
        """Added mass and damping at encounter frequencies with the STF speed terms.

        Parameters
        ----------
        speed : m/s (>= 0).
        omega_e : encounter frequencies, rad/s (> 0; pass ``|w_e|``); default the data grid.
            Linear interpolation of the zero-speed data; outside the range raises ValueError.

        Returns
        -------
        xarray.Dataset, the layout of :func:`seakeep.hydro.strip.global_coefficients`.
        """
        U = float(speed)
        if not (math.isfinite(U) and U >= 0):
            raise ValueError(f"speed must be finite and >= 0, got {speed!r}")
        if omega_e is None:
            we = self.omega.copy()
            A0, B0 = self.added_mass, self.damping
        else:
            we = np.atleast_1d(np.asarray(omega_e, dtype=float))
            if we.ndim != 1 or np.any(~np.isfinite(we)) or np.any(we <= 0):
                raise ValueError("omega_e must be a 1-D array of positive finite frequencies "
                                 "(coefficients are even in omega_e: pass |omega_e|)")
            A0, B0 = self._interp(self.added_mass, we), self._interp(self.damping, we)
        A, B = speed_terms(A0, B0, we, U)
        Ai = self.added_mass_inf.copy()
        Bi = np.zeros((3, 3))
        Bi[_H, _P] = U * Ai[_H, _H]
        Bi[_P, _H] = -U * Ai[_H, _H]
        dims = ("omega", "dof_i", "dof_j")
        return xr.Dataset(
            {
                "added_mass": (dims, A, {"long_name": "added mass A_ij(omega_e)",
                                         "units": "kg, kg m, kg m^2 (SI by dof pair)"}),
                "damping": (dims, B, {"long_name": "potential damping B_ij(omega_e)",
                                      "units": "kg/s, kg m/s, kg m^2/s (SI by dof pair)"}),
                "added_mass_inf": (dims[1:], Ai, {"long_name": "infinite-frequency added mass"}),
                "damping_inf": (dims[1:], Bi, {"long_name": "infinite-frequency damping "
                                                            "(non-zero with forward speed)"}),
            },
            coords={"omega": ("omega", we, {"units": "rad/s", "long_name": "encounter frequency"}),
                    "dof_i": ("dof_i", list(DOFS)), "dof_j": ("dof_j", list(DOFS))},
            attrs={"speed": U, "speed_units": "m/s", "transom_terms": 0,
                   "method": f"{self.provider}: zero-speed 3D coefficients at the encounter "
                             "frequency + STF speed terms (no end terms)"},
        )

    def coefficients(self, omega_e, U: float) -> xr.Dataset:
        """``global_at(U, |omega_e|)``: the callable :func:`~seakeep.hydro.rao.solve_rao` uses."""
        return self.global_at(U, np.abs(np.asarray(omega_e, dtype=float)))

    def excitation(self, omega, heading: float, U: float = 0.0, part: str = "total"
                   ) -> np.ndarray:
        """Wave excitation per unit amplitude, (n_omega, 3) complex (seakeep convention).

        ``part``: ``"total"`` (Froude-Krylov + diffraction), ``"froude_krylov"`` or
        ``"diffraction"``. With speed the diffraction part gets the STF pitch term
        ``-U/(i w_e) F3`` (module docstring).
        """
        if self.excitation_source is None:
            raise CaseError(f"the {self.provider} coefficients carry no wave excitation")
        if part not in ("total", "froude_krylov", "diffraction"):
            raise ValueError(f"part must be total, froude_krylov or diffraction, got {part!r}")
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if w.ndim != 1 or np.any(~np.isfinite(w)) or np.any(w <= 0):
            raise ValueError("omega must be a 1-D array of positive finite wave frequencies")
        out = np.zeros((w.size, 3), dtype=complex)
        if part in ("total", "froude_krylov"):
            out += np.asarray(self.excitation_source(w, float(heading), float(U),
                                                     "froude_krylov"), dtype=complex)
        if part in ("total", "diffraction"):
            d = np.array(self.excitation_source(w, float(heading), float(U), "diffraction"),
                         dtype=complex)
            if U != 0.0:
                from ..waves.dispersion import wave_number

                we = w - wave_number(w, self._depth, self._g) * U * math.cos(heading)
                d[:, _P] += -U / (1j * we) * d[:, _H]
            out += d
        return out

    def excitation_dataset(self, omega, heading, speed=0.0) -> xr.Dataset:
        """Excitation over (omega, heading, speed, dof) in the layout of
        :func:`seakeep.hydro.excitation.wave_excitation`: complex ``excitation``,
        ``froude_krylov``, ``diffraction``, with ``omega_e`` and ``wavenumber``."""
        from ..waves.dispersion import wave_number

        w = np.atleast_1d(np.asarray(omega, dtype=float))
        mus = np.atleast_1d(np.asarray(heading, dtype=float))
        Us = np.atleast_1d(np.asarray(speed, dtype=float))
        fk = np.empty((w.size, mus.size, Us.size, 3), dtype=complex)
        dif = np.empty_like(fk)
        for i, mu in enumerate(mus):  # a loop over headings and speeds; frequencies batched
            f = self.excitation(w, mu, 0.0, part="froude_krylov")
            for j, U in enumerate(Us):
                fk[:, i, j] = f
                dif[:, i, j] = self.excitation(w, mu, U, part="diffraction")
        k = wave_number(w, self._depth, self._g)
        we = w[:, None, None] - k[:, None, None] * Us[None, None, :] * np.cos(mus)[None, :, None]
        dims = ("omega", "heading", "speed", "dof")
        units = "N/m (heave), N m/m (roll, pitch) per m of wave amplitude"
        return xr.Dataset(
            {"excitation": (dims, fk + dif, {"units": units}),
             "froude_krylov": (dims, fk, {"units": units}),
             "diffraction": (dims, dif, {"units": units}),
             "omega_e": (dims[:3], we, {"units": "rad/s"}),
             "wavenumber": (("omega",), k, {"units": "rad/m"})},
            coords={"omega": ("omega", w, {"units": "rad/s"}),
                    "heading": ("heading", mus, {"units": "rad"}),
                    "speed": ("speed", Us, {"units": "m/s"}), "dof": ("dof", list(DOFS)),
                    "heading_deg": ("heading", np.degrees(mus)),
                    "speed_kn": ("speed", to_knots(Us))},
            attrs={"convention": "F(t) = Re(F a exp(i omega_e t)), phase relative to the wave "
                                 "elevation at the CG", "provider": self.provider,
                   "z_cg": self.z_cg})

    # ------------------------------------------------------------------ time domain

    def kernels(self, lags) -> np.ndarray:
        """Zero-speed retardation kernels ``K_ij(t)`` (3, 3, n_lags), thesis eq 4.2.2.

        ``B(w)`` is linear between the data, taken linearly to ``B(0) = 0`` below the first
        frequency (potential damping vanishes at zero frequency in deep water), continued by
        a fitted power law beyond the last (:func:`seakeep.hydro.kernels.retardation_kernel`).
        """
        B = np.moveaxis(self.damping, 0, -1)  # (3, 3, n)
        return retardation_kernel(self.omega, B, 0.0, np.asarray(lags, dtype=float),
                                  b_at_zero=0.0)

    def radiation_operators(self, lags, U: float):
        """``A(inf)`` (3, 3), ``D`` (3, 6) and ``K6`` (n_lags, 3, 6) of
        ``F = -A_inf eta'' - D (eta', eta) - int K6 (eta', eta)(t - tau) d tau``
        (module docstring), for the lag grid ``lags`` (uniform, from 0) and speed U."""
        lags = np.asarray(lags, dtype=float)
        if lags.ndim != 1 or lags.size < 2 or lags[0] != 0 or np.any(np.diff(lags) <= 0):
            raise ValueError("lags must be an increasing 1-D grid starting at 0")
        K = np.moveaxis(self.kernels(lags), -1, 0)  # (n_lags, 3, 3)
        dt = np.diff(lags)
        g = np.concatenate([np.zeros((1, 3, 3)),
                            np.cumsum(0.5 * (K[1:] + K[:-1]) * dt[:, None, None], axis=0)])
        Ai = self.added_mass_inf
        N = np.zeros((3, 3))
        N[_H, _P] = 1.0
        D = np.zeros((3, 6))
        D[:, :3] = U * (Ai @ N - N.T @ Ai)
        D[:, 3:] = -U * U * (N.T @ Ai @ N)
        P = np.hstack([np.eye(3), U * N])  # u = P (eta', eta)
        K6 = (K - U * np.einsum("ji,ljk->lik", N, g)) @ P
        return Ai.copy(), D, K6

    def zero_speed(self) -> xr.Dataset:
        """The data themselves as a Dataset (omega, dof_i, dof_j)."""
        return self.global_at(0.0)
