"""The ``lewis-multidraft`` coefficient provider: Lewis coefficients of every section at
several draughts (thesis section 8; Mikami & Shimada 2006).

The thesis computes every hydrodynamic coefficient once, at the calm-water draught, and names
the resulting error for large relative motions: "By calculating the coefficients for
different drafts, as suggested by [10] (Mikami and Shimada 2006), this error may be
decreased". This provider does that table: for each draught ``T_j = r_j T`` (``r_j`` the
``draughts`` option, ratios of the design draught T) every station is cut by the even-keel
waterline ``z = T_j`` (beam, local draught, area of the part below), its Lewis form gets the
Ursell-Tasai coefficients on the frequency grid of the ``lewis`` provider, and the roll terms
are referred to the CG, which lies ``z_cg - (T_j - T)`` above that waterline.

The result is a :class:`MultiDraftCoefficients`: a
:class:`seakeep.hydro.providers.HydroCoefficients` whose ``sectional`` is the design-draught
slice, computed by exactly the ``lewis`` provider's path (so every strip model works with it
unchanged and gives the ``lewis`` results), plus the ``table`` over (draught, x, omega) that
the ``memory-multidraft`` and ``diffraction-multidraft`` models interpolate in each section's
instantaneous draught.
"""

from __future__ import annotations

import warnings

import attrs
import numpy as np
import xarray as xr

from seakeep.cache import BoundedCache, content_key
from seakeep.hydro.lewis import lewis_radiation
from seakeep.hydro.providers import HydroCoefficients, frequency_grid, hull_geometry
from seakeep.hydro.section_geometry import LewisRangeWarning
from seakeep.hydro.sectional import move_roll_reference
from seakeep.schema import CaseError, Option, positive, validate_options

__all__ = ["MultiDraftCoefficients", "MultiDraftProvider", "section_table"]

#: results by a content hash of their inputs, bounded, on disk under
#: ``<cache folder>/lewis-multidraft/`` (seakeep.cache: per user, or ``$SEAKEEP_CACHE``)
CACHE = BoundedCache("lewis-multidraft", maxsize=8)


def _ratios(v):
    if not v:
        return "must be a non-empty list of draught ratios"
    for r in v:
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not r > 0:
            return f"every draught ratio must be a positive number, got {r!r}"
    return None


@attrs.frozen(eq=False)
class MultiDraftCoefficients(HydroCoefficients):
    """Lewis coefficients at the design draught (``sectional``) and at several draughts.

    ``table``: Dataset over (draught, x, omega) with the sectional variables of ``sectional``
    (``a33, b33, a44, b44, a24, b24, a22, b22``; ``*_inf`` over (draught, x); ``beam``,
    ``local_draught``, ``area`` over (draught, x)) and the coordinate ``delta`` (draught) =
    ``T_j - T``, the change of immersion, m. Roll terms about the CG at every draught.
    """

    table: xr.Dataset = None

    @property
    def delta(self) -> np.ndarray:
        return self.table["delta"].values


def _sections(x_body, hull, level, omega, env, warn=True):
    beam, local_t, area = hull.section_at_draught(level)
    return lewis_radiation(x_body, beam, local_t, area, omega, env.rho, env.g, warn=warn)


def section_table(ctx, ratios, omega) -> tuple[xr.Dataset, xr.Dataset]:
    """(design sectional Dataset, table over draught) for a run context; see the module
    docstring. Raises CaseError when a draught reaches the deck (the cut would be empty)."""
    hull, eq = ctx.hull, ctx.equilibrium
    T = ctx.particulars["draught"]
    x_body = hull.x - ctx.lcg
    # the design slice by the lewis provider's own path (seakeep.hydro.providers)
    design = move_roll_reference(_sections(x_body, hull, T, omega, ctx.env), eq.z_cg)
    r = np.unique(np.asarray(ratios, dtype=float))
    r = r[np.concatenate([[True], np.diff(r) > 1e-9])]
    levels = r * T  # a ratio of 1 is exactly the design draught (and its lewis slice)
    if levels.max() >= hull.depth:
        raise CaseError(f"draught {levels.max():g} m reaches the deck ({hull.depth:g} m): "
                        "lower the largest draught ratio", key="coefficients.draughts")
    slices = []
    clipped = []
    for level in levels:
        if abs(level - T) <= 1e-12 * max(1.0, T):
            sec = design
        else:
            # the same Lewis policy as the design slice; one warning for the whole table below
            sec = move_roll_reference(_sections(x_body, hull, level, omega, ctx.env, False),
                                      eq.z_cg - (level - T))
            out = sec["x"].values[sec["status"].values == "clipped"]
            if out.size:
                clipped.append(f"T = {level:.4g} m at x = "
                               + ", ".join(f"{v:.4g}" for v in out) + " m")
        sec = sec.drop_vars([v for v in ("status",) if v in sec])
        sec = sec.assign(local_draught=sec["draught"], beam_wl=sec["beam"],
                         area_wl=sec["area"]).reset_coords(["beam", "draught", "area"],
                                                           drop=True)
        slices.append(sec)
    if clipped:
        warnings.warn("lewis-multidraft: sections outside the Lewis range at off-design "
                      "draughts use the nearest valid Lewis form: " + "; ".join(clipped),
                      LewisRangeWarning, stacklevel=2)
    table = xr.concat(slices, dim="draught", combine_attrs="drop_conflicts")
    table = table.assign_coords(draught=("draught", levels, {"units": "m"}),
                                delta=("draught", levels - T,
                                       {"units": "m", "long_name": "immersion change T_j - T"}))
    table.attrs.update({"design_draught": float(T), "method": "lewis at several draughts",
                        "reference": "Ovegard 2009 section 8; Mikami & Shimada 2006"})
    return design, table


class MultiDraftProvider:
    name = "lewis-multidraft"
    description = ("Lewis strip coefficients tabulated at several draughts (thesis 8, Mikami & "
                   "Shimada 2006)")
    options = {
        "draughts": Option(list, [0.6, 0.8, 1.0, 1.2, 1.4], "draughts of the table as ratios of "
                                                             "the design draught", "-", _ratios),
        "omega_max": Option(float, None, "highest frequency of the coefficients", "rad/s",
                            positive),
        "memory_time": Option(float, None, "longest kernel time; sets the frequency step", "s",
                              positive),
    }

    def __init__(self, options: dict | None = None):
        self.opts = validate_options(options or {}, self.options, prefix="coefficients")

    def compute(self, ctx) -> MultiDraftCoefficients:
        hull, eq = ctx.hull, ctx.equilibrium
        t_max = self.opts["memory_time"] or 200.0
        omega = frequency_grid(t_max, hull.beam, ctx.env.g, self.opts["omega_max"])
        ratios = [float(r) for r in self.opts["draughts"]]
        key = content_key(self.name, hull_geometry(hull), float(ctx.particulars["draught"]),
                          float(eq.z_cg), float(ctx.lcg), omega, ratios, ctx.env)

        def compute():
            design, table = section_table(ctx, ratios, omega)
            return MultiDraftCoefficients(sectional=design, z_cg=eq.z_cg, provider=self.name,
                                          table=table, env=ctx.env)

        return CACHE.get(key, compute)
