"""Metacentric height and righting arm on a frozen longitudinal wave, balanced in sinkage
and trim (MSC.1/Circ.1627 2.5.2.2.2 and 2.5.3.2), from seakeep's pressure integration.

The Circular's wave method is hydrostatic: the pressure is ``rho g (zeta(x) - z)`` below the
wave profile (no Smith effect); :class:`ProfileWave` gives exactly that to
:func:`seakeep.hydrostatics.gz_curve`. ``smith=True`` uses the Froude-Krylov pressure of the
simulator instead (:func:`seakeep.stability.crest_wave`). docs/theory.md, "GM in waves".
"""

from __future__ import annotations

import math

import attrs
import numpy as np

from ..constants import G
from ..hydrostatics import gz_curve
from ..stability import crest_wave

__all__ = ["ProfileWave", "frozen_wave", "gm_in_wave", "gm_over_crests", "gz_table",
           "GZTable"]


@attrs.frozen
class ProfileWave:
    """A frozen regular wave ``zeta = a cos(k (X - x_c))`` with hydrostatic pressure under it.

    Duck-types the part of :class:`seakeep.waves.field.WaveField` that the pressure integration
    uses (``is_calm``, ``elevation_and_pressure``).
    """

    length: float
    height: float
    crest: float      # earth X of a crest (the CG is at X = 0), m
    g: float = G

    @property
    def is_calm(self) -> bool:
        return self.height == 0.0

    def elevation_and_pressure(self, X, Z, t, rho, stretching=False):
        X = np.asarray(X, float)
        zeta = 0.5 * self.height * np.cos(2 * math.pi / self.length * (X - self.crest))
        return zeta, rho * self.g * zeta * np.ones_like(np.asarray(Z, float))


def frozen_wave(length: float, height: float, crest_from_cg: float, env, smith: bool = False):
    """The wave of a crest at ``crest_from_cg`` (m forward of the CG), hydrostatic or FK."""
    if smith:
        return crest_wave(length, height, crest_from_cg, env.depth, env.g)
    return ProfileWave(length=float(length), height=float(height), crest=float(crest_from_cg),
                       g=env.g)


def crest_positions(length: float, n: int) -> np.ndarray:
    """Crest positions from the CG, m: the LCG and every ``length / n`` over one wavelength
    (every 0.1 L for lambda = L and n = 10, as 2.5.2.2.2 asks)."""
    return length * np.arange(n) / n


def gm_in_wave(ship, wave, step: float = math.radians(1.0)) -> float:
    """GM (m) in ``wave``: the slope of GZ at zero heel, heave and trim balanced.

    Richardson extrapolation of ``GZ(h)/h`` and ``GZ(2h)/(2h)`` removes the cubic term of
    the GZ curve, so the step error is O(h^4).
    """
    cond = ship.condition
    try:
        gz, _, _ = gz_curve(cond.mesh, cond.mass, ship.env, np.array([step, 2 * step]),
                            waves=wave, eq0=cond.equilibrium)
    except ValueError:  # no balance on this wave (it swamps the deck or lifts the keel clear)
        return math.nan
    s1, s2 = gz[0] / math.sin(step), gz[1] / math.sin(2 * step)
    return float((4 * s1 - s2) / 3)


def gm_over_crests(ship, length: float, height: float, n: int, smith: bool = False):
    """GM at ``n`` crest positions over one wavelength (crest at the LCG first).

    Returns ``(crests_from_cg, gm)`` arrays (nan where the ship finds no balance on the wave).
    For a ship at another KG than the case's,
    ``GM(KG) = GM - (KG - KG_case)`` exactly (the upright balance does not depend on KG).
    """
    crests = crest_positions(length, n)
    gm = np.array([gm_in_wave(ship, frozen_wave(length, height, xc, ship.env, smith))
                   for xc in crests])
    return crests, gm


@attrs.frozen(eq=False)
class GZTable:
    """``gz[h, c, p]``: GZ (m) at wave height ``heights[h]`` (m), crest ``crests[c]`` (m from the
    CG; the wave length is ``length``) and heel ``heels[p]`` (rad, >= 0; GZ is odd in heel)."""

    length: float
    heights: np.ndarray
    crests: np.ndarray
    heels: np.ndarray
    gz: np.ndarray
    kg: float

    def at_kg(self, kg: float) -> GZTable:
        """The table for another KG by ``GZ - (KG - KG_0) sin(phi)`` (cross curves; exact for
        fixed trim, and to second order for free trim)."""
        gz = self.gz - (kg - self.kg) * np.sin(self.heels)[None, None, :]
        return attrs.evolve(self, gz=gz, kg=kg)

    def at_height(self, h):
        """GZ over (crest, heel) at heights ``h`` (array): linear in height between levels."""
        h = np.atleast_1d(np.asarray(h, float))
        hh = np.clip(h, self.heights[0], self.heights[-1])
        i = np.clip(np.searchsorted(self.heights, hh) - 1, 0, len(self.heights) - 2)
        w = (hh - self.heights[i]) / (self.heights[i + 1] - self.heights[i])
        return (1 - w)[:, None, None] * self.gz[i] + w[:, None, None] * self.gz[i + 1]


def gz_table(ship, length: float, heights, n_crests: int, heels, smith: bool = False) -> GZTable:
    """GZ over (height, crest, heel) on frozen waves of ``length`` (heave and trim balanced at
    every point; the calm-water curve is the height-0 level)."""
    cond = ship.condition
    heights = np.asarray(heights, float)
    heels = np.asarray(heels, float)
    crests = crest_positions(length, n_crests)
    gz = np.empty((len(heights), n_crests, len(heels)))
    for ih, h in enumerate(heights):
        try:
            for ic, xc in enumerate(crests):
                if h == 0 and ic > 0:  # calm water: every crest position is the same
                    gz[ih, ic] = gz[ih, 0]
                    continue
                wave = frozen_wave(length, h, xc, ship.env, smith) if h > 0 else None
                gz[ih, ic], _, _ = gz_curve(cond.mesh, cond.mass, ship.env, heels, waves=wave,
                                            eq0=cond.equilibrium)
        except ValueError:
            # no balance on this wave height (deck or keel out of the profile): the table ends
            # at the last height that works; higher seas count as failures (see c2_check)
            if ih < 2:
                raise ValueError(f"no GZ on a {h:.2f} m wave of length {length:.1f} m: the "
                                 "ship finds no balance in sinkage and trim") from None
            heights, gz = heights[:ih], gz[:ih]
            break
    return GZTable(length=float(length), heights=heights, crests=crests, heels=heels, gz=gz,
                   kg=ship.KG)
