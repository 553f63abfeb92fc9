"""Frequency-domain strip-theory RAOs of heave, roll and pitch (thesis eq 3.1.8).

For every wave frequency w, heading mu and speed U::

    [-w_e^2 (M + A(|w_e|)) + i w_e (B(|w_e|) + B_extra) + C] X = F(w, mu, U),
    w_e = w - k U cos(mu)

with ``eta(t) = Re(X a e^{i w_e t})`` per unit wave amplitude a, the phase of X relative to the
wave elevation at the CG (see :mod:`seakeep.hydro.excitation` for the phase derivation). The
coefficients are even in w_e, so a negative encounter frequency (following seas faster than
the waves' phase component) uses ``A(|w_e|)`` and the signed w_e in the impedance. Points where
``|w_e|`` lies outside the frequency range of the coefficients (e.g. w_e = 0) cannot be solved:
they are flagged ``valid = False``, set to NaN, and a warning says how many.

Output layout follows Capytaine where it can: complex variables for computing, and for files
a split along a ``complex`` dimension with coordinates ``re``/``im`` (:func:`to_netcdf_ready`,
:func:`from_netcdf`). SI inside: heading in rad and speed in m/s as dimension coordinates,
``heading_deg`` and ``speed_kn`` as extra coordinates.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable

import attrs
import numpy as np
import xarray as xr

from seakeep.environment import Environment
from seakeep.hydro.excitation import (
    check_wave_grid,
    diffraction_on,
    froude_krylov,
    strip_geometry,
)
from seakeep.hydro.strip import DOFS, global_coefficients
from seakeep.units import to_knots
from seakeep.waves.dispersion import wave_number

__all__ = [
    "StripModel",
    "solve_rao",
    "to_netcdf_ready",
    "from_netcdf",
    "LinearStart",
    "linear_initial_conditions",
]

_COMPLEX_DIM = "complex"


# ------------------------------------------------------------------ a strip-theory provider


class StripModel:
    """Strip-theory coefficients and excitation of one hull, ready for :func:`solve_rao`.

    Parameters
    ----------
    sectional : xarray.Dataset
        sectional coefficients over (x, omega) (roll terms about the CG) with coords
        ``beam, draught, area``.
    x : section positions from the CG, m (None: ``sectional.x``).
    z_cg : CG height above the calm water line, m.
    env : Environment.
    contour, shape : section shape for Froude-Krylov (see
        :func:`seakeep.hydro.excitation.wave_excitation`).
    transom : include the aft-end terms in radiation and diffraction.
    potentials : :class:`seakeep.hydro.haskind.SectionPotentials` of the sections: exact 2-D
        diffraction (docs/theory.md §5.2); None: section-averaged (section 5.1).
    """

    def __init__(self, sectional: xr.Dataset, x=None, *, z_cg: float,
                 env: Environment = Environment(), contour=None, shape: str = "lewis",
                 transom: bool = True, potentials=None):
        self.sectional = sectional
        self.potentials = potentials
        self.env = env
        self.z_cg = float(z_cg)
        self.transom = bool(transom)
        self.geometry = strip_geometry(sectional, x, contour, shape)
        self._x_in = x
        grid = np.asarray(sectional["omega"].values, dtype=float)
        self.omega_range = (float(grid[0]), float(grid[-1]))

    def coefficients(self, omega_e, U: float) -> xr.Dataset:
        """Global STF coefficients at encounter frequencies ``|omega_e|`` and speed U."""
        return global_coefficients(self.sectional, self._x_in, U, np.abs(omega_e),
                                   transom=self.transom)

    def froude_krylov(self, omega, heading: float) -> np.ndarray:
        """Linear Froude-Krylov excitation (n_omega, 3) complex per unit wave amplitude on the
        section shapes of this model."""
        return froude_krylov(omega, [heading], self.geometry.x, self.geometry.contour,
                             z_cg=self.z_cg, env=self.env)[:, 0, :]

    def excitation(self, omega, heading: float, U: float) -> np.ndarray:
        """Excitation (n_omega, 3) complex per unit wave amplitude at one heading and speed."""
        fk = self.froude_krylov(omega, heading)
        return fk + self.diffraction(omega, heading, U)

    def diffraction(self, omega, heading: float, U: float) -> np.ndarray:
        """Diffraction excitation (n_omega, 3) complex per unit wave amplitude."""
        return diffraction_on(self.sectional, self.geometry, omega, [heading], [U], self.env,
                              self.transom, self.potentials, self.z_cg)[:, 0, 0, :]


# ------------------------------------------------------------------ input adapters


def _matrix(name: str, m) -> np.ndarray:
    a = np.asarray(m, dtype=float)
    if a.shape != (3, 3):
        raise ValueError(f"{name} must be a 3x3 matrix (heave, roll, pitch), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains non-finite values")
    return a


def _coeff_range(coefficients) -> tuple[float, float]:
    if isinstance(coefficients, xr.Dataset):
        om = coefficients["omega"].values
        return float(om.min()), float(om.max())
    rng = getattr(coefficients, "omega_range", None)
    if rng is None:
        owner = getattr(coefficients, "__self__", None)
        rng = getattr(owner, "omega_range", None)
    if rng is None:
        return 0.0, math.inf
    return float(rng[0]), float(rng[1])


def _interp_omega(values: np.ndarray, grid: np.ndarray, w: np.ndarray) -> np.ndarray:
    """values (n_grid, ...) linearly at w (inside the grid)."""
    j = np.clip(np.searchsorted(grid, w, side="right") - 1, 0, grid.size - 2)
    t = ((w - grid[j]) / (grid[j + 1] - grid[j])).reshape((-1,) + (1,) * (values.ndim - 1))
    return values[j] * (1.0 - t) + values[j + 1] * t


def _get_AB(coefficients, awe: np.ndarray, U: float) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(coefficients, xr.Dataset):
        spd = coefficients.attrs.get("speed", None)
        if spd is not None and not math.isclose(float(spd), U, rel_tol=1e-9, abs_tol=1e-9):
            raise ValueError(f"the coefficient Dataset is for speed {spd} m/s, not {U} m/s: "
                             "pass a callable (e.g. StripModel.coefficients) for several speeds")
        c = coefficients.transpose("omega", "dof_i", "dof_j")
        grid = c["omega"].values
        return (_interp_omega(c["added_mass"].values, grid, awe),
                _interp_omega(c["damping"].values, grid, awe))
    fn = getattr(coefficients, "coefficients", coefficients)
    if not callable(fn):
        raise ValueError("coefficients must be a global-coefficient Dataset, a callable "
                         "(omega_e, U) -> Dataset or (A, B), or an object with .coefficients")
    res = fn(awe, U)
    if isinstance(res, xr.Dataset):
        res = res.transpose("omega", "dof_i", "dof_j")
        A, B = res["added_mass"].values, res["damping"].values
    else:
        A, B = res
    A = np.broadcast_to(np.asarray(A, dtype=float), (awe.size, 3, 3))
    B = np.broadcast_to(np.asarray(B, dtype=float), (awe.size, 3, 3))
    return A, B


def _get_F(excitation, w: np.ndarray, mu: float, U: float, valid: np.ndarray) -> np.ndarray:
    if isinstance(excitation, xr.Dataset):
        excitation = excitation["excitation"]
    if isinstance(excitation, xr.DataArray):
        da = excitation
        hs = np.asarray(da["heading"].values, dtype=float)
        us = np.asarray(da["speed"].values, dtype=float)
        ih = np.flatnonzero(np.isclose(hs, mu, rtol=0, atol=1e-9))
        iu = np.flatnonzero(np.isclose(us, U, rtol=0, atol=1e-9))
        if ih.size == 0 or iu.size == 0:
            raise ValueError(f"excitation has no data for heading {mu} rad / speed {U} m/s")
        sub = da.isel(heading=int(ih[0]), speed=int(iu[0])).transpose("omega", "dof")
        om = np.asarray(sub["omega"].values, dtype=float)
        if om.shape != w.shape or not np.allclose(om, w, rtol=1e-12, atol=0):
            raise ValueError("excitation omega grid differs from the RAO omega grid")
        return np.asarray(sub.values, dtype=complex)
    fn = getattr(excitation, "excitation", excitation)
    if not callable(fn):
        raise ValueError("excitation must be a DataArray/Dataset over (omega, heading, speed, "
                         "dof), a callable (omega, heading, U) -> (n_omega, 3), or an object "
                         "with .excitation")
    F = np.zeros((w.size, 3), dtype=complex)
    if np.any(valid):
        val = fn(w[valid], mu, U)
        if isinstance(val, xr.DataArray):
            val = val.values
        F[valid] = np.broadcast_to(np.asarray(val, dtype=complex), (int(valid.sum()), 3))
    return F


# ------------------------------------------------------------------ the solver


def solve_rao(
    mass_matrix,
    restoring,
    coefficients: xr.Dataset | Callable | StripModel,
    excitation: xr.DataArray | xr.Dataset | Callable | StripModel,
    omega,
    heading,
    speed=0.0,
    *,
    env: Environment = Environment(),
    extra_damping=None,
) -> xr.Dataset:
    """Linear RAOs ``[-w_e^2 (M + A) + i w_e B + C] X = F`` (thesis eq 3.1.8).

    Parameters
    ----------
    mass_matrix : (3, 3) rigid-body mass matrix, heave/roll/pitch (kg, kg m^2).
    restoring : (3, 3) hydrostatic restoring matrix C (N/m, N m/rad, ...).
    coefficients :
        global added mass / damping: a Dataset from
        :func:`~seakeep.hydro.strip.global_coefficients` (interpolated at ``|w_e|``; only valid
        for its own speed), a callable ``(omega_e_abs, U) -> Dataset | (A, B)`` with A, B of
        shape (n, 3, 3), or an object with a ``coefficients`` method (:class:`StripModel`). A
        provider's ``omega_range`` marks which ``|w_e|`` can be solved.
    excitation :
        excitation per unit wave amplitude: a DataArray/Dataset over (omega, heading, speed,
        dof) (e.g. from :func:`~seakeep.hydro.excitation.wave_excitation`), a callable
        ``(omega, heading, U) -> (n_omega, 3)`` complex, or an object with ``excitation``.
    omega : (n_omega,) wave frequencies, rad/s (> 0).
    heading : float or (n_mu,), rad (pi = head seas).
    speed : float or (n_U,), m/s (>= 0).
    env : Environment (dispersion relation, depth).
    extra_damping : (3, 3), or a callable ``|omega_e| (n,) -> (n, 3, 3)``, optional
        added to B (e.g. linearised viscous roll damping, N m s/rad), constant or at the
        encounter frequencies being solved.

    Returns
    -------
    xarray.Dataset over (omega, heading, speed, dof):
    ``rao`` complex (m/m heave, rad/m roll and pitch), ``amplitude`` = |rao|, ``phase`` (rad,
    relative to the wave elevation at the CG), ``rao_nondim`` (heave / a, roll and pitch /
    (k a), thesis eq 6.1.1), ``excitation`` (complex), ``omega_e`` and ``valid`` over
    (omega, heading, speed), ``wavenumber`` over omega.
    """
    M = _matrix("mass_matrix", mass_matrix)
    C = _matrix("restoring", restoring)
    if callable(extra_damping):
        damping_at = extra_damping
    else:
        Bx = np.zeros((3, 3)) if extra_damping is None else _matrix("extra_damping",
                                                                     extra_damping)

        def damping_at(awe):
            return Bx
    w, mus, Us = check_wave_grid(omega, heading, speed)
    k = wave_number(w, env.depth, env.g)
    lo, hi = _coeff_range(coefficients)
    tol = 1e-9 * max(1.0, hi if math.isfinite(hi) else 1.0)

    shape = (w.size, mus.size, Us.size)
    X = np.full(shape + (3,), np.nan + 0j)
    Fall = np.full(shape + (3,), np.nan + 0j)
    WE = np.empty(shape)
    VALID = np.zeros(shape, dtype=bool)
    for iu, U in enumerate(Us):
        for ih, mu in enumerate(mus):
            # a loop over (speed, heading) pairs only; frequencies are solved as one batch
            we = w - k * U * math.cos(mu)
            awe = np.abs(we)
            valid = (awe >= max(lo, 0.0) - tol) & (awe <= hi + tol) & (awe > 0)
            WE[:, ih, iu] = we
            VALID[:, ih, iu] = valid
            F = _get_F(excitation, w, mu, U, valid)
            if not np.any(valid):
                continue
            A, B = _get_AB(coefficients, np.clip(awe[valid], lo, hi), float(U))
            wv = we[valid][:, None, None]
            Z = -(wv**2) * (M + A) + 1j * wv * (B + damping_at(awe[valid])) + C
            if np.any(~np.isfinite(Z)) or np.any(~np.isfinite(F[valid])):
                raise ValueError(f"non-finite coefficients or excitation at heading {mu} rad, "
                                 f"speed {U} m/s")
            try:
                X[valid, ih, iu] = np.linalg.solve(Z, F[valid][..., None])[..., 0]
            except np.linalg.LinAlgError:
                cond = np.linalg.cond(Z)
                raise ValueError(
                    f"singular equation of motion at heading {mu} rad, speed {U} m/s, "
                    f"omega {w[valid][int(np.argmax(cond))]} rad/s (undamped resonance? check "
                    "the mass, restoring and damping matrices)") from None
            Fall[valid, ih, iu] = F[valid]
    nbad = int((~VALID).sum())
    if nbad:
        warnings.warn(f"{nbad} of {VALID.size} (omega, heading, speed) points have |omega_e| "
                      f"outside the coefficient range [{lo:g}, {hi:g}] rad/s (or zero): set to "
                      "NaN and flagged valid = False", stacklevel=2)

    amp = np.abs(X)
    nd_scale = np.ones((w.size, 1, 1, 3))
    nd_scale[..., 1:] = k[:, None, None, None]
    dims = ("omega", "heading", "speed", "dof")
    rao_units = "m/m (heave), rad/m (roll, pitch)"
    ds = xr.Dataset(
        {
            "rao": (dims, X, {"long_name": "response amplitude operator (complex)",
                              "units": rao_units,
                              "convention": "eta(t) = Re(rao a exp(i omega_e t))"}),
            "amplitude": (dims, amp, {"long_name": "RAO amplitude", "units": rao_units}),
            "phase": (dims, np.angle(X), {"long_name": "RAO phase relative to the wave "
                                                       "elevation at the CG", "units": "rad"}),
            "rao_nondim": (dims, amp / nd_scale,
                           {"long_name": "nondimensional RAO: heave/a, roll and pitch/(k a)",
                            "units": "1", "equation": "thesis eq 6.1.1"}),
            "excitation": (dims, Fall, {"long_name": "wave excitation per unit amplitude",
                                        "units": "N/m (heave), N m/m (roll, pitch)"}),
            "omega_e": (dims[:3], WE, {"long_name": "encounter frequency", "units": "rad/s"}),
            "valid": (dims[:3], VALID, {"long_name": "solved (|omega_e| inside the coefficient "
                                                     "range)"}),
            "wavenumber": (("omega",), k, {"units": "rad/m"}),
        },
        coords={
            "omega": ("omega", w, {"units": "rad/s", "long_name": "wave frequency"}),
            "heading": ("heading", mus, {"units": "rad", "long_name": "heading (pi = head seas)"}),
            "speed": ("speed", Us, {"units": "m/s", "long_name": "ship speed"}),
            "dof": ("dof", list(DOFS)),
            "heading_deg": ("heading", np.degrees(mus), {"units": "deg"}),
            "speed_kn": ("speed", to_knots(Us), {"units": "kn"}),
        },
        attrs={"method": "linear strip theory (STF 1970), thesis eq 3.1.8",
               "convention": "x(t) = Re(X a exp(i omega_e t)); phases relative to the wave "
                             "elevation at the CG; waves travel towards -X",
               "rho": env.rho, "g": env.g, "depth": env.depth},
    )
    return ds


# ------------------------------------------------------------------ netCDF helpers


def to_netcdf_ready(ds: xr.Dataset) -> xr.Dataset:
    """Split every complex variable into a real one with a ``complex`` dim (``re``, ``im``).

    netCDF has no complex type; this is the layout Capytaine writes. Booleans are stored as
    int8 by xarray itself. Reverse with :func:`from_netcdf`.
    """
    out = ds.copy()
    for name, da in ds.data_vars.items():
        if np.iscomplexobj(da.values):
            split = xr.concat([da.real, da.imag], dim=_COMPLEX_DIM)
            split = split.assign_coords({_COMPLEX_DIM: [ "re", "im"]})
            split = split.transpose(*da.dims, _COMPLEX_DIM)
            split.attrs = dict(da.attrs)
            out[name] = split
    return out


def from_netcdf(ds: xr.Dataset) -> xr.Dataset:
    """Recombine variables with a ``complex`` (re/im) dimension into complex variables."""
    if _COMPLEX_DIM not in ds.dims:
        return ds.copy()
    out = ds.copy()
    for name, da in ds.data_vars.items():
        if _COMPLEX_DIM in da.dims:
            c = da.sel({_COMPLEX_DIM: "re"}) + 1j * da.sel({_COMPLEX_DIM: "im"})
            c = c.drop_vars(_COMPLEX_DIM, errors="ignore")
            c.attrs = dict(da.attrs)
            out[name] = c
    out = out.drop_vars(_COMPLEX_DIM, errors="ignore")
    if "valid" in out and out["valid"].dtype != bool:
        out["valid"] = out["valid"].astype(bool)
    return out


# ------------------------------------------------------------------ time-domain start


@attrs.frozen
class LinearStart:
    """Linear steady-state motions for starting a time-domain run (docs/theory.md §7.3).

    Attributes
    ----------
    amplitude : (n_components, 3) motion amplitude per wave component, m (heave) / rad.
    phase : (n_components, 3) phase, rad: ``eta_j = sum amplitude cos(omega_e t + phase)``.
    omega_e : (n_components,) encounter frequencies, rad/s.
    eta : (3,) heave, roll, pitch at t0 (sum over components), m / rad.
    eta_dot : (3,) their rates at t0, m/s / rad/s.
    """

    amplitude: np.ndarray
    phase: np.ndarray
    omega_e: np.ndarray
    eta: np.ndarray
    eta_dot: np.ndarray

    def dof(self, name: str) -> dict:
        """``{'amplitude', 'phase', 'eta', 'eta_dot'}`` of one dof ('heave', 'roll', 'pitch')."""
        i = DOFS.index(name)
        return {"amplitude": self.amplitude[:, i], "phase": self.phase[:, i],
                "eta": float(self.eta[i]), "eta_dot": float(self.eta_dot[i])}


def linear_initial_conditions(rao: xr.Dataset, omega, amplitude, phase=0.0, *,
                              heading: float | None = None, speed: float | None = None,
                              t0: float = 0.0) -> LinearStart:
    """Heave and pitch (and roll) amplitude, phase and state at t0 from the linear RAO.

    For wave components ``zeta = a cos(k X + w t + eps)`` the CG sees
    ``a cos(w_e t + eps)`` (the ship is at X = 0 at t = 0, thesis eq 1.1.2), so each motion is
    ``eta_j(t) = a |X_j| cos(w_e t + eps + arg X_j)``, summed over components. The RAO is
    interpolated linearly (real and imaginary parts) in omega. SAFEDOR starts roll from a small
    velocity instead (docs/theory.md §7.3): use the heave and pitch entries and set roll
    yourself.

    Parameters
    ----------
    rao : Dataset from :func:`solve_rao` (complex or split by :func:`to_netcdf_ready`).
    omega, amplitude, phase : wave components (rad/s, m, rad), scalars or 1-D arrays.
    heading, speed : which RAO to use (rad, m/s); may be omitted when that dim has one value.
    t0 : start time, s.
    """
    ds = from_netcdf(rao) if _COMPLEX_DIM in rao.dims else rao
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    a = np.broadcast_to(np.asarray(amplitude, dtype=float), w.shape)
    eps = np.broadcast_to(np.asarray(phase, dtype=float), w.shape)
    if np.any(~np.isfinite(w)) or np.any(~np.isfinite(a)) or np.any(~np.isfinite(eps)):
        raise ValueError("wave components must be finite")

    def pick(dim, value):
        vals = np.asarray(ds[dim].values, dtype=float)
        if value is None:
            if vals.size != 1:
                raise ValueError(f"the RAO has several {dim}s: say which one")
            return 0
        i = np.flatnonzero(np.isclose(vals, value, rtol=0, atol=1e-9))
        if i.size == 0:
            raise ValueError(f"the RAO has no {dim} {value!r} (has {vals.tolist()})")
        return int(i[0])

    sub = ds.isel(heading=pick("heading", heading), speed=pick("speed", speed))
    grid = np.asarray(sub["omega"].values, dtype=float)
    if np.any(w < grid[0] - 1e-12) or np.any(w > grid[-1] + 1e-12):
        raise ValueError(f"wave frequencies outside the RAO range [{grid[0]}, {grid[-1]}] rad/s")
    Xg = np.asarray(sub["rao"].transpose("omega", "dof").values)
    Xw = (np.stack([np.interp(w, grid, Xg[:, j].real) for j in range(3)], axis=-1)
          + 1j * np.stack([np.interp(w, grid, Xg[:, j].imag) for j in range(3)], axis=-1))
    if np.any(~np.isfinite(Xw)):
        raise ValueError("the RAO is not valid (NaN) at a requested frequency")
    we = np.interp(w, grid, np.asarray(sub["omega_e"].values, dtype=float))
    amp = a[:, None] * np.abs(Xw)
    ph = eps[:, None] + np.angle(Xw)
    arg = we[:, None] * t0 + ph
    eta = np.sum(amp * np.cos(arg), axis=0)
    eta_dot = np.sum(-amp * we[:, None] * np.sin(arg), axis=0)
    return LinearStart(amplitude=amp, phase=ph, omega_e=we, eta=eta, eta_dot=eta_dot)
