"""The IACS Rec. 34 North Atlantic wave scatter table and the sea states the criteria use.

The table (``seakeep/data/iacs-rec34-north-atlantic.csv``, occurrences per 100 000 sea states
over H_s x T_z class centres) gives both the 16 regular-wave cases of Level 2 C1
(MSC.1/Circ.1627 2.5.3.2: weight = marginal probability of the T_z column, wave length from
``T = 1.0864 T_z``, height = 1.4 x the probability-weighted mean H_s of the column) and the
short-term sea states of Level 2 C2 (2.5.3.3: every non-empty cell, weight = its probability).
"""

from __future__ import annotations

import math
from importlib import resources

import attrs
import numpy as np

from ..constants import G
from .criteria import Criteria

__all__ = ["ScatterTable", "load_scatter", "sixteen_wave_cases", "WaveCases"]


@attrs.frozen(eq=False)
class ScatterTable:
    """Occurrences ``counts[i_hs, i_tz]`` at class centres ``hs`` (m) and ``tz`` (s)."""

    hs: np.ndarray
    tz: np.ndarray
    counts: np.ndarray
    source: str = ""

    @property
    def probability(self) -> np.ndarray:
        return self.counts / self.counts.sum()

    def sea_states(self):
        """Non-empty cells as flat arrays ``(hs, tz, weight)`` (weights sum to 1)."""
        p = self.probability
        i, j = np.nonzero(p > 0)
        return self.hs[i], self.tz[j], p[i, j]


def load_scatter(path=None) -> ScatterTable:
    """Read a scatter table CSV (header ``Hs,<tz>,...``; ``#`` comment lines); default: the
    packaged IACS Rec. 34 North Atlantic table."""
    if path is None:
        path = resources.files("seakeep") / "data" / "iacs-rec34-north-atlantic.csv"
        source = "IACS Rec. 34 (Rev. 1) North Atlantic"
    else:
        source = str(path)
    text = path.read_text() if hasattr(path, "read_text") else open(path).read()
    rows = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    try:
        head = rows[0].split(",")
        tz = np.array([float(v) for v in head[1:]])
        body = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    except (ValueError, IndexError):
        raise ValueError(f"{source}: not a scatter table (header Hs,<Tz>..., then rows "
                         "Hs,<counts>...)") from None
    if body.ndim != 2 or body.shape[1] != len(tz) + 1 or np.any(body[:, 1:] < 0):
        raise ValueError(f"{source}: every row needs H_s and {len(tz)} non-negative counts")
    return ScatterTable(hs=body[:, 0], tz=tz, counts=body[:, 1:], source=source)


@attrs.frozen(eq=False)
class WaveCases:
    """The regular-wave cases of Level 2 C1: weight, length (m), height (m), T_z (s)."""

    weight: np.ndarray
    length: np.ndarray
    height: np.ndarray
    tz: np.ndarray


def sixteen_wave_cases(table: ScatterTable | None = None, criteria: Criteria | None = None,
                       g: float = G) -> WaveCases:
    """The 16 wave cases of MSC.1/Circ.1627 2.5.3.2 derived from the scatter table.

    ``W_i`` = column total / table total, ``lambda_i = g (1.0864 T_z)^2 / (2 pi)``,
    ``H_i = 1.4 sum(H_s n) / sum(n)`` over the column (docs/theory.md, C1).
    """
    table = table or load_scatter()
    crit = criteria or Criteria()
    cols = [int(np.argmin(np.abs(table.tz - t))) for t in crit.c1_tz]
    n = table.counts[:, cols]
    tot = n.sum(axis=0)
    weight = tot / table.counts.sum()
    mean_hs = np.divide(table.hs @ n, tot, out=np.zeros_like(tot), where=tot > 0)
    tz = table.tz[cols]
    length = g * (crit.c1_period_factor * tz) ** 2 / (2 * math.pi)
    return WaveCases(weight=weight, length=length, height=crit.c1_height_factor * mean_hs, tz=tz)
