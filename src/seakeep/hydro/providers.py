"""Hydrodynamic-coefficient providers ``lewis`` and ``frank``, registered as plugins.

A provider turns the hull at its calm-water equilibrium into sectional added mass and damping
(roll terms referred to the CG, stations at body x relative to the CG) on a frequency grid
chosen from the run (thesis Appendix 3: ``d_omega <= pi / t_max``). Results are cached by a
content hash of the hull geometry, draught, CG, grid and water (:mod:`seakeep.cache`: the most
recent in memory, and on disk under ``<cache folder>/coefficients/``, per user unless
``SEAKEEP_CACHE=off``).
"""

from __future__ import annotations

import math
from functools import cached_property
from typing import ClassVar

import attrs
import numpy as np
import xarray as xr

from ..cache import BoundedCache, content_key
from ..environment import Environment
from ..hookspecs import hookimpl
from ..jit import kernel_choice
from ..schema import CaseError, Option, one_of, positive
from ..waves.dispersion import wave_number
from .haskind import (
    DIFFRACTION_METHODS,
    SectionPotentials,
    concatenate_potentials,
    lewis_half_contours,
    potentials_from_solutions,
    section_potentials,
)
from .radiation import SectionKernels, radiation_operators, sectional_added_mass_inf
from .rao import StripModel
from .strip import global_coefficients

__all__ = ["CACHE", "HydroCoefficients", "LewisProvider", "FrankProvider", "frequency_grid",
           "hull_geometry"]

#: sectional coefficients by content (hull, loading, grid, water); shared by lewis and frank
CACHE = BoundedCache("coefficients", maxsize=16)


@attrs.frozen(eq=False)
class HydroCoefficients:
    """Sectional coefficients of one hull and loading, ready for strip theory.

    Implements :class:`seakeep.api.Coefficients` (as
    :class:`~seakeep.hydro.global_coefficients.GlobalCoefficients` does for 3-D providers).

    ``sectional``: Dataset over (x, omega), x = body x of each station relative to the CG (m),
    roll terms about the CG. ``z_cg``: CG height above the calm waterline (m). ``env``: the
    water (density, gravity, depth) of the strip-theory excitation.
    """

    sectional: xr.Dataset
    z_cg: float
    provider: str
    env: Environment = attrs.field(factory=Environment, kw_only=True)
    #: strip diffraction: "exact" (Haskind form of the 2-D section solution, docs/theory.md
    #: section 5.2) or "averaged" (the thesis's section-averaged relative motion, section 5.1)
    diffraction: str = attrs.field(default="exact", kw_only=True,
                                   validator=attrs.validators.in_(DIFFRACTION_METHODS))
    #: half-section contours (keel -> waterline, z from the waterline) the potentials are
    #: solved on; None: the Lewis forms of (beam, draught, area)
    half_contours: tuple | None = attrs.field(default=None, kw_only=True)
    #: the potentials when the provider already has them (frank)
    known_potentials: SectionPotentials | None = attrs.field(default=None, kw_only=True)

    #: strip coefficients have sections (global 3-D ones do not)
    has_sections: ClassVar[bool] = True

    @property
    def omega(self) -> np.ndarray:
        return self.sectional["omega"].values

    @property
    def omega_range(self) -> tuple[float, float]:
        """Encounter frequencies the coefficients cover, rad/s."""
        return self.strip_model.omega_range

    @property
    def added_mass_inf(self) -> np.ndarray:
        """A(inf) (3x3) by the trapezoid rule over the stations."""
        return sectional_added_mass_inf(self.sectional)

    def _panelled(self) -> tuple[list, int | None]:
        """The half contours the potentials are solved on and their panel count."""
        if self.half_contours is not None:
            return list(self.half_contours), FRANK_PANELS
        return lewis_half_contours(self.sectional), LEWIS_PANELS

    def _solve_potentials(self, omega) -> SectionPotentials:
        contours, n_panels = self._panelled()
        # the kernel in the key: SEAKEEP_KERNEL=numpy must compute the reference, not reuse
        # the compiled path's result from the disk cache (they differ by round-off)
        key = content_key("potentials", [None if c is None else np.asarray(c) for c in contours],
                          n_panels, omega, self.env.g, kernel_choice())
        return CACHE.get(key, lambda: section_potentials(contours, omega, self.env.g,
                                                         n_panels=n_panels))

    @cached_property
    def potentials(self) -> SectionPotentials:
        """Radiation potentials on the sections' panels (Frank close-fit solution on the given
        contours, or on the Lewis contours), on the coefficients' frequency grid."""
        if self.known_potentials is not None:
            return self.known_potentials
        return self._solve_potentials(self.omega)

    def potentials_to(self, omega_e) -> SectionPotentials:
        """:attr:`potentials` with the grid continued (same panels) by the encounter frequencies
        in ``omega_e`` that lie above the coefficients' grid, solved exactly there (a wave
        spectrum's tail at speed: a few components)."""
        pot = self.potentials
        hi = float(pot.omega[-1])
        aw = np.abs(np.asarray(omega_e, dtype=float)).ravel()
        ext = np.unique(aw[aw > hi * (1.0 + 1e-9)])
        if ext.size == 0:
            return pot
        return concatenate_potentials(pot, self._solve_potentials(ext))

    def _strip(self, method: str | None, omega=None, heading=0.0, U=0.0) -> StripModel:
        method = self.diffraction if method is None else method
        if method not in DIFFRACTION_METHODS:
            raise ValueError(f"diffraction method must be one of "
                             f"{', '.join(DIFFRACTION_METHODS)}, got {method!r}")
        if method == "averaged":
            return self._averaged_strip_model
        if omega is not None:
            k = wave_number(omega, self.env.depth, self.env.g)
            we = np.abs(omega - k * U * math.cos(heading))
            if np.any(we > self.omega[-1] * (1.0 + 1e-9)):
                return StripModel(self.sectional, None, z_cg=self.z_cg, env=self.env,
                                  potentials=self.potentials_to(we),
                                  contour=self.fk_contours)
        return self._exact_strip_model

    @cached_property
    def strip_model(self) -> StripModel:
        """Strip-theory coefficients and excitation for :func:`seakeep.hydro.rao.solve_rao`
        (with the case's diffraction method)."""
        return self._strip(None)

    @cached_property
    def _exact_strip_model(self) -> StripModel:
        return StripModel(self.sectional, None, z_cg=self.z_cg, env=self.env,
                          potentials=self.potentials, contour=self.fk_contours)

    @cached_property
    def _averaged_strip_model(self) -> StripModel:
        return StripModel(self.sectional, None, z_cg=self.z_cg, env=self.env,
                          contour=self.fk_contours)

    @property
    def fk_contours(self):
        """Froude-Krylov on the sections the coefficients were solved for: the real contours
        when the provider has them, else (None) the Lewis forms of (B, T, area)."""
        return None if self.half_contours is None else whole_contours(self.half_contours)

    def global_at(self, speed: float, omega_e=None) -> xr.Dataset:
        """Salvesen-Tuck-Faltinsen global coefficients (docs/theory.md §4.2) at a speed."""
        return global_coefficients(self.sectional, None, speed, omega_e)

    def coefficients(self, omega_e, U: float) -> xr.Dataset:
        """Global STF coefficients at ``|omega_e|`` and speed U (what solve_rao calls)."""
        return self.strip_model.coefficients(omega_e, U)

    def excitation(self, omega, heading: float, U: float = 0.0, part: str = "total",
                   method: str | None = None) -> np.ndarray:
        """Wave excitation per unit amplitude, (n_omega, 3) complex; ``part`` is ``"total"``,
        ``"froude_krylov"`` or ``"diffraction"`` (strip theory); ``method`` the diffraction
        method (default: :attr:`diffraction`)."""
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if part == "total":
            return self._strip(method, w, heading, U).excitation(w, heading, U)
        if part == "diffraction":
            return self._strip(method, w, heading, U).diffraction(w, heading, U)
        if part == "froude_krylov":
            return self.strip_model.froude_krylov(w, heading)
        raise ValueError(f"part must be total, froude_krylov or diffraction, got {part!r}")

    def radiation_operators(self, lags, U: float):
        """``A(inf)``, ``D``, ``K`` of the sectional memory convolution with the STF speed terms
        (:func:`seakeep.hydro.radiation.radiation_operators`) on the lag grid ``lags``."""
        return radiation_operators(SectionKernels(self.sectional, np.asarray(lags, float)), U)


#: panels per half section of the frank provider (frank_coefficients' default refinement)
FRANK_PANELS = 40
#: panels per half section for the Lewis contours' potentials (the Lewis contour has 32
#: segments of equal parameter step; the method is second order in the panel size)
LEWIS_PANELS = 32


def hull_geometry(hull) -> tuple:
    """What the sections of a hull depend on (for cache keys): stations, contours, Lpp, depth."""
    return (hull.x, tuple(hull.contours), float(hull.lpp), hull.depth)


def frequency_grid(t_max: float, beam: float, g: float, omega_max: float | None = None,
                   n_min: int = 60) -> np.ndarray:
    """Frequencies for the kernels: ``d_omega <= pi / t_max`` (Appendix 3) up to ``omega_max``
    (default: ``omega^2 B / 2g = 5``, where the multipole series is still converged; the
    kernels continue B beyond it with a fitted tail)."""
    if omega_max is None:
        omega_max = math.sqrt(10.0 * g / beam)
    d_omega = min(math.pi / t_max, omega_max / n_min)
    n = int(math.ceil(omega_max / d_omega))
    return d_omega * np.arange(1, n + 1)


class _SectionProvider:
    options = {
        "omega_max": Option(float, None, "highest frequency of the coefficients", "rad/s", positive),
        "memory_time": Option(float, None, "longest kernel time; sets the frequency step", "s",
                              positive),
        "diffraction": Option(str, "exact", "strip diffraction: exact (Haskind form of the 2-D "
                              "section solution) or averaged (the thesis's section-averaged "
                              "relative motion)", "", one_of(*DIFFRACTION_METHODS)),
    }
    method = ""

    def __init__(self, options: dict | None = None):
        from ..schema import validate_options

        self.opts = validate_options(options or {}, self.options, prefix="coefficients")

    def key_parts(self) -> tuple:
        """What else the sections depend on, for the cache key."""
        return ()

    def compute(self, ctx) -> HydroCoefficients:
        hull, eq = ctx.hull, ctx.equilibrium
        draught = ctx.particulars["draught"]
        t_max = self.opts["memory_time"] or 200.0
        omega = frequency_grid(t_max, hull.beam, ctx.env.g, self.opts["omega_max"])
        # the sections about O do not depend on the CG height: loadings that differ only in
        # the CG (the SAFEDOR conditions) share one solution
        raw_key = content_key(self.name, hull_geometry(hull), float(draught), float(ctx.lcg),
                              omega, ctx.env, *self.key_parts())
        key = content_key(raw_key, float(eq.z_cg))

        def sections():
            beam, local_t, area = hull.section_at_draught(draught)
            x_body = hull.x - ctx.lcg
            return self.sections(x_body, hull, draught, beam, local_t, area, omega, ctx.env)

        def compute():
            # imported here: sectional needs scipy.special (0.2 s), a cached run does not
            from .sectional import move_roll_reference

            sec, extra = CACHE.get(raw_key, sections)
            # roll about the CG: the CG lies z_cg above the waterline point O
            return HydroCoefficients(move_roll_reference(sec, eq.z_cg), eq.z_cg, self.name,
                                     env=ctx.env, **extra)

        coeff = CACHE.get(key, compute)
        # the diffraction method is not part of the key: the cache holds the default "exact"
        if coeff.diffraction != self.opts["diffraction"]:
            coeff = attrs.evolve(coeff, diffraction=self.opts["diffraction"])
        return coeff


class LewisProvider(_SectionProvider):
    name = "lewis"
    description = "strip coefficients of Lewis forms (Ursell-Tasai multipoles, de Jong 1973)"

    def sections(self, x, hull, draught, beam, local_t, area, omega, env):
        from .lewis import lewis_radiation

        return lewis_radiation(x, beam, local_t, area, omega, env.rho, env.g), {}


class FrankProvider(_SectionProvider):
    name = "frank"
    description = "strip coefficients by the Frank (1967) close-fit source method on the real sections"

    def key_parts(self) -> tuple:
        # compiled or reference path (seakeep.jit.kernel_choice): equal to round-off only
        return (kernel_choice(),)

    def sections(self, x, hull, draught, beam, local_t, area, omega, env):
        from .frank import frank_coefficients

        contours = _frank_ready(hull, draught, x, beam, local_t, area)
        sec, sols = frank_coefficients(x, contours, omega, env.rho, env.g, potentials=True,
                                       n_panels=FRANK_PANELS)
        return sec, {"half_contours": tuple(contours),
                     "known_potentials": potentials_from_solutions(sols, omega)}


def whole_contours(halves) -> tuple[np.ndarray, np.ndarray]:
    """Whole wetted sections (starboard waterline -> keel -> port waterline) from port halves
    (keel -> waterline), as (y, z) arrays (n_x, n_points) padded by repeating the last point;
    a dry station (None or < 2 points) is a degenerate contour at the origin."""
    rows = []
    for h in halves:
        h = None if h is None else np.asarray(h, dtype=float)
        if h is None or h.size < 4:
            rows.append(np.zeros((2, 2)))
            continue
        y, z = (h[:, 0], h[:, 1]) if h.ndim == 2 and h.shape[1] == 2 else (h[0], h[1])
        rows.append(np.stack([np.concatenate([-y[::-1], y[1:]]),
                              np.concatenate([z[::-1], z[1:]])], axis=1))
    n = max(r.shape[0] for r in rows)
    pad = [np.vstack([r, np.repeat(r[-1:], n - r.shape[0], axis=0)]) for r in rows]
    return np.stack([p[:, 0] for p in pad]), np.stack([p[:, 1] for p in pad])


def _frank_ready(hull, draught, x, beam, local_t, area) -> list:
    """Half contours for the Frank solver, one per station. A station whose wetted contour is
    not a single keel-to-waterline chain (z not increasing along the port side, a point on
    the waterline before its end, ...) gets its Lewis form of the same beam, draught and
    area, the thesis's section, with one warning naming the stations."""
    import warnings

    from .frank import panel_contour
    from .haskind import lewis_half_contours

    out, replaced = [], []
    for i, c in enumerate(hull.contours):
        h = _frank_half(c, draught)
        if len(h) >= 2:
            try:
                panel_contour(h[:, 0], h[:, 1], index=i)
                if np.all(np.diff(h[:, 1]) >= 0):
                    out.append(h)
                    continue
            except CaseError:
                pass
        if beam[i] > 0 and local_t[i] > 0 and area[i] > 0:
            replaced.append(i)
        out.append(None)
    if replaced:
        table = xr.Dataset(coords={"x": ("x", np.asarray(x)[replaced]),
                                   "beam": ("x", np.asarray(beam)[replaced]),
                                   "draught": ("x", np.asarray(local_t)[replaced]),
                                   "area": ("x", np.asarray(area)[replaced])})
        for i, lw in zip(replaced, lewis_half_contours(table), strict=True):
            out[i] = None if lw is None else np.stack(lw, axis=1)
        warnings.warn("frank: stations " + ", ".join(str(i) for i in replaced)
                      + " are not single keel-to-waterline contours; their Lewis forms are "
                      "used", stacklevel=2)
    return out


def _frank_half(c: np.ndarray, level: float) -> np.ndarray:
    """:func:`_half_below` in the form the Frank solver takes: a contour whose lowest point
    lies off the centre plane (a flat bottom given from its bilge) is closed along the keel
    to y = 0; a station without waterline beam (a pointed end, a bulb below the waterline)
    is dry, as the ``lewis`` provider treats it."""
    half = _half_below(c, level)
    if len(half) < 2:
        return np.zeros((0, 2))
    scale = max(float(np.ptp(half[:, 0])), float(np.ptp(half[:, 1])), 1e-300)
    half[:, 0] = np.maximum(half[:, 0], 0.0)
    if half[-1, 0] <= 1e-6 * scale:
        return np.zeros((0, 2))
    if half[0, 0] > 1e-9 * scale:
        half = np.vstack([[0.0, half[0, 1]], half])
    return half


def _half_below(c: np.ndarray, level: float) -> np.ndarray:
    """Port half of a closed section below the waterline z = level, keel -> waterline, z <= 0
    measured from the waterline (the form :func:`frank_coefficients` takes)."""
    port = c[c[:, 0] >= -1e-12]
    port = port[np.argsort(port[:, 1], kind="stable")]
    below = port[port[:, 1] < level]
    if len(below) == 0:
        return np.zeros((0, 2))
    above = port[port[:, 1] >= level]
    pts = [below]
    if len(above):
        a, b = below[-1], above[0]
        s = (level - a[1]) / (b[1] - a[1])
        pts.append([[a[0] + s * (b[0] - a[0]), level]])
    half = np.vstack(pts)
    half[:, 1] -= level
    return half


@hookimpl
def seakeep_coefficient_providers():
    return [LewisProvider, FrankProvider]
