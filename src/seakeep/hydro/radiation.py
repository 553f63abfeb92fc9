"""Time-domain radiation operators of strip theory (docs/theory.md §4.4; thesis eq 4.2.2).

Sectional zero-speed kernels ``k(t) = (2/pi) int_0^inf b(omega) cos(omega t) d omega`` and
``g(t) = int_0^t k``, and the operators ``A(inf)``, ``D``, ``K`` of
``F = -A_inf eta'' - D u - K * u`` with ``u = (eta3', eta4', eta5', eta3, eta4, eta5)``, in
the relative-motion form whose frequency-domain transform reproduces every
Salvesen-Tuck-Faltinsen coefficient (the derivation is in :mod:`seakeep.forces.memory`). Used by
the sectional coefficients (:meth:`seakeep.hydro.providers.HydroCoefficients.radiation_operators`)
and the diffraction convolution.

The kernels are the slowest part of a case's set-up (a Filon transform per section, lag and
coefficient); cases that share a hull, loading and lag grid (the SAFEDOR set at one speed and
step, a sweep, the realisations of an ensemble) compute them once: they are cached by content
(:mod:`seakeep.cache`: the sectional damping, frequencies and lags), in memory and on disk
across processes (unless ``SEAKEEP_CACHE=off``).
"""

from __future__ import annotations

import numpy as np

from ..cache import BoundedCache, content_key
from .kernels import retardation_kernel
from .strip import added_mass_inf, trapezoid_weights

__all__ = ["SectionKernels", "radiation_operators", "sectional_added_mass_inf",
           "section_kernel_arrays", "trapezoid_weights"]

KERNEL_CACHE = BoundedCache("section-kernels", maxsize=32)
_PAIRS = ("33", "44", "24")


def section_kernel_arrays(sectional, lags) -> dict:
    """``{pair: (k, g)}``, each (n_sections, n_lags), read-only, for the pairs 33, 44, 24 of
    the sectional damping (eq 4.2.2), cached by content (see the module docstring)."""
    omega = sectional["omega"].values
    b = {name: sectional[f"b{name}"].transpose("x", "omega").values for name in _PAIRS}
    key = content_key("section-kernels-1", omega, b, np.asarray(lags, float))

    def compute():
        dt = lags[1] - lags[0] if len(lags) > 1 else 1.0
        out = {}
        for name in _PAIRS:
            k = retardation_kernel(omega, b[name], 0.0, lags)
            g = np.concatenate([np.zeros((k.shape[0], 1)),
                                np.cumsum((k[:, 1:] + k[:, :-1]) * dt / 2, axis=1)], axis=1)
            k.flags.writeable = g.flags.writeable = False
            out[name] = (k, g)
        return out

    return KERNEL_CACHE.get(key, compute)


class SectionKernels:
    """Zero-speed sectional kernels k(t), g(t) = int_0^t k, on a lag grid (eq 4.2.2)."""

    def __init__(self, sectional, lags):
        self.x = sectional["x"].values
        self.lags = lags
        self.wx = trapezoid_weights(self.x)
        self.aft = int(np.argmin(self.x))
        self.k, self.g, self.a_inf = {}, {}, {}
        for name, (k, g) in section_kernel_arrays(sectional, lags).items():
            self.k[name], self.g[name] = k, g
            self.a_inf[name] = sectional[f"a{name}_inf"].values

    def transforms(self, name, omega_e):
        """``K(w) = int k e^{-i w t}``, ``G(w) = int g e^{-i w t}`` per section (trapezoid)."""
        w = np.full(len(self.lags), self.lags[1] - self.lags[0] if len(self.lags) > 1 else 0.0)
        w[[0, -1]] *= 0.5
        e = np.exp(-1j * np.outer(omega_e, self.lags)) * w
        return e @ self.k[name].T, e @ self.g[name].T  # (n_omega, n_sections)


def radiation_operators(sk: SectionKernels, U: float):
    """A(inf) (3x3), D (3x6) and kernels K (lag, 3, 6) of ``F = -A_inf eta'' - D u - K * u``
    with ``u = (eta3', eta4', eta5', eta3, eta4, eta5)`` (derivation in the module docstring)."""
    x, wx, A = sk.x, sk.wx, sk.aft
    a, a44 = sk.a_inf["33"], sk.a_inf["44"]
    ns = len(x)
    c = np.zeros((ns, 6))  # v_s = c_s . u
    c[:, 0], c[:, 2], c[:, 5] = 1.0, -x, U
    A_inf = added_mass_inf(x, a, a44)
    D = np.zeros((3, 6))
    D[0, 2] = U * A_inf[0, 0]
    D[0] += U * a[A] * c[A]
    D[2, 2] -= U * (wx * x) @ a
    D[2] -= U * ((wx * a) @ c + x[A] * a[A] * c[A])
    D[1, 1] = U * a44[A]
    k, g = sk.k["33"].T, sk.g["33"].T  # (lag, ns)
    K = np.zeros((len(sk.lags), 3, 6))
    K[:, 0] = (k * wx) @ c + U * g[:, [A]] * c[A]
    K[:, 2] = -((k * wx * x) @ c + U * (g * wx) @ c + U * x[A] * g[:, [A]] * c[A])
    K[:, 1, 1] = sk.k["44"].T @ wx + U * sk.g["44"][A]
    return A_inf, D, K


def sectional_added_mass_inf(sectional) -> np.ndarray:
    """A(inf) (3x3) of the hull from the stations of ``sectional`` (heave, roll about the CG,
    pitch; see :func:`seakeep.hydro.strip.added_mass_inf`)."""
    return added_mass_inf(sectional["x"].values, sectional["a33_inf"].values,
                          sectional["a44_inf"].values)
