"""Hull readers and generators, registered as hull plugins (``[hull] kind = ...``).

Offsets table format (``kind = "offsets"``), CSV: one row per offset point, columns ``x``
(m forward of the AP), ``z`` (m above the keel) and ``y`` (half-breadth, m), points of a station
ordered from the keel up to the deck edge; a ``station`` column is optional; ``x_m, z_m, y_m``
are accepted as names (the S-175 file of ``cases/hulls``). Lines starting with ``#`` are
comments. JSON: ``{"lpp": 175.0, "stations": [{"x": 0.0, "z": [...], "y": [...]}, ...]}``.
Half-breadths are mirrored to full sections and closed over the deck (see ``docs/case-files.md``).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ..cache import BoundedCache, content_key
from ..hookspecs import hookimpl
from ..schema import CaseError, Option, positive
from .model import Hull

__all__ = ["BoxHull", "WigleyHull", "OffsetsHull", "ContainerHull", "SectionsHull",
           "read_offsets", "read_section_table"]


def _count(v):
    return None if v >= 2 else "must be at least 2"


class BoxHull:
    name = "box"
    description = "rectangular box (the thesis's box ship is 40 x 8 x 4 m)"
    options = {
        "length": Option(float, doc="length", unit="m", check=positive),
        "breadth": Option(float, doc="breadth", unit="m", check=positive),
        "depth": Option(float, doc="depth, keel to deck", unit="m", check=positive),
        "n_stations": Option(int, 41, "number of stations (resolves the waves along the box)", "-",
                             _count),
    }

    @classmethod
    def read(cls, opts, base_dir):
        from .container import box_offsets

        o = box_offsets(opts["length"], opts["breadth"], opts["depth"], opts["n_stations"])
        return Hull.from_half_offsets("box", o["x"], o["z"], o["y"], lpp=opts["length"],
                                      depth=opts["depth"], source="box generator")


class WigleyHull:
    name = "wigley"
    description = "analytic Wigley hull family (c1, c2, c3 of Journee 1992), wall-sided above the waterline"
    options = {
        "length": Option(float, doc="length", unit="m", check=positive),
        "breadth": Option(float, doc="beam at the waterline", unit="m", check=positive),
        "draught": Option(float, doc="design draught", unit="m", check=positive),
        "depth": Option(float, doc="depth, keel to deck", unit="m", check=positive),
        "c1": Option(float, 0.0, "form coefficient c1"),
        "c2": Option(float, 0.0, "form coefficient c2"),
        "c3": Option(float, 0.0, "form coefficient c3"),
        "n_stations": Option(int, 41, "number of stations", "-", _count),
        "n_points": Option(int, 21, "points per half section below the waterline", "-", _count),
    }

    @classmethod
    def read(cls, opts, base_dir):
        from .container import wigley_offsets

        if opts["depth"] <= opts["draught"]:
            raise CaseError("must exceed the draught", key="hull.depth")
        o = wigley_offsets(opts["length"], opts["breadth"], opts["draught"], opts["depth"],
                           c1=opts["c1"], c2=opts["c2"], c3=opts["c3"],
                           n_stations=opts["n_stations"], n_points=opts["n_points"])
        return Hull.from_half_offsets("wigley", o["x"], o["z"], o["y"], lpp=opts["length"],
                                      depth=opts["depth"], source="Wigley generator")


#: offsets of the parametric container generator by a content hash of its particulars
_CONTAINER_FITS = BoundedCache("container-hull", maxsize=8)


def _container_fit(kwargs: dict) -> dict:
    from .container import container_offsets

    return container_offsets(**kwargs)


class ContainerHull:
    name = "container"
    description = "parametric flared container-ship generator (ITTC A-1 particulars by default)"
    options = {
        "lpp": Option(float, 150.0, "length between perpendiculars", "m", positive),
        "beam": Option(float, 27.2, "moulded beam", "m", positive),
        "draught": Option(float, 8.5, "design draught", "m", positive),
        "depth": Option(float, 13.5, "moulded depth", "m", positive),
        "cb": Option(float, 0.667, "block coefficient at the design draught", "-", positive),
        "lcb": Option(float, None, "LCB forward of the AP at the design draught", "m", positive),
        "km": Option(float, None, "target KM at the design draught", "m", positive),
        "bow_flare": Option(float, None, "bow flare angle from the vertical", "deg", positive),
        "stern_flare": Option(float, None, "stern flare angle from the vertical", "deg", positive),
        "n_stations": Option(int, 41, "number of stations", "-", _count),
    }

    @classmethod
    def read(cls, opts, base_dir):
        kwargs = {k: opts[k] for k in ("lpp", "beam", "draught", "depth", "cb", "n_stations")}
        if opts["lcb"] is not None:
            kwargs["lcb"] = opts["lcb"]
        if opts["km"] is not None:
            kwargs["km_target"] = opts["km"]
        if opts["bow_flare"] is not None:
            kwargs["bow_flare_deg"] = opts["bow_flare"]
        if opts["stern_flare"] is not None:
            kwargs["stern_flare_deg"] = opts["stern_flare"]
        try:
            # the fit (a bounded least-squares solve, 0.3 s and the scipy.optimize import) is
            # the same for every case of these particulars: cached by content, on disk
            o = _CONTAINER_FITS.get(content_key("container_offsets", kwargs),
                                    lambda: _container_fit(kwargs))
        except (ValueError, RuntimeError) as exc:
            raise CaseError(f"the container generator failed: {exc}", key="hull") from None
        return Hull.from_half_offsets("container", o["x"], o["z"], o["y"], lpp=opts["lpp"],
                                      depth=opts["depth"], source="parametric container generator")


class OffsetsHull:
    name = "offsets"
    description = "offsets table (CSV or JSON) of half-breadths per station, mirrored to full sections"
    options = {
        "file": Option(str, doc="offsets file, relative to the case file"),
        "lpp": Option(float, None, "length between perpendiculars (default: station range)", "m",
                      positive),
        "deck": Option(float, None, "extend every station vertically up to this deck height",
                       "m", positive),
        "name": Option(str, None, "hull name (default: file name)"),
    }

    @classmethod
    def read(cls, opts, base_dir):
        path = Path(base_dir) / opts["file"]
        x, z, y, lpp_file = read_offsets(path)
        if opts["deck"] is not None:
            z, y = _extend_to_deck(z, y, opts["deck"])
        lpp = opts["lpp"] or lpp_file or float(x[-1] - x[0])
        try:
            return Hull.from_half_offsets(opts["name"] or path.stem, x, z, y, lpp=lpp,
                                          depth=opts["deck"], source=str(path))
        except ValueError as exc:
            raise CaseError(str(exc), file=str(path), key="hull.file") from None


def _extend_to_deck(z, y, deck):
    zz, yy = [], []
    for zi, yi in zip(z, y, strict=True):
        if zi[-1] < deck:
            zi, yi = np.append(zi, deck), np.append(yi, yi[-1])
        zz.append(zi)
        yy.append(yi)
    return zz, yy


def _check_station(i: int, x: float, z: np.ndarray, y: np.ndarray, path: Path) -> None:
    """A station's points must run from the keel up the contour: z never decreasing, finite,
    half-breadths >= 0 and no point repeated. A station out of order would give a different
    hull without a word (docs/theory.md §3.2)."""
    where = f"station {i} (x = {x:g} m)"
    if z.size < 2:
        raise CaseError(f"{where}: needs at least two points (keel and deck edge)", file=str(path), key="hull.file")
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(y))):
        raise CaseError(f"{where}: non-finite offset", file=str(path), key="hull.file")
    if np.any(y < 0):
        raise CaseError(f"{where}: negative half-breadth {float(y[y < 0][0]):g} m", file=str(path), key="hull.file")
    dz = np.diff(z)
    if np.any(dz < 0):
        k = int(np.flatnonzero(dz < 0)[0]) + 1
        raise CaseError(f"{where}: points out of order: point {k + 1} has z = {z[k]:g} m below "
                        f"the point before it (z = {z[k - 1]:g} m); list each station from the "
                        "keel up to the deck edge", file=str(path), key="hull.file")
    if np.any((dz == 0) & (np.diff(y) == 0)):
        raise CaseError(f"{where}: a point is repeated", file=str(path), key="hull.file")


def read_offsets(path: Path):
    """Stations x (m), and per station arrays z (m), y (m, half-breadth); lpp if the file has it."""
    path = Path(path)
    if not path.is_file():
        raise CaseError("offsets file not found", file=str(path), key="hull.file")
    try:
        path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise CaseError("not a text (UTF-8) file: an offsets file is CSV or JSON text",
                        file=str(path), key="hull.file") from None
    if path.suffix.lower() == ".json":
        try:
            d = json.loads(path.read_text())
            if not isinstance(d, dict):
                raise TypeError("the top level must be an object")
            stations = d["stations"]
            rows = [(float(s["x"]), np.asarray(s["z"], float), np.asarray(s["y"], float))
                    for s in stations]
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
            raise CaseError(f"not a valid offsets JSON file ({type(exc).__name__}: {exc}); "
                            "expected {'stations': [{'x', 'z', 'y'}, ...]}", file=str(path)) from None
        lpp = d.get("lpp")
        for i, (_, zi, yi) in enumerate(rows):
            if len(zi) != len(yi):
                raise CaseError(f"station {i}: z and y have different lengths", file=str(path))
    else:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
        reader = csv.DictReader(lines)
        cols = {c.strip(): c for c in (reader.fieldnames or [])}

        def col(*names):
            for n in names:
                if n in cols:
                    return cols[n]
            raise CaseError(f"missing column {names[0]!r} (columns: {', '.join(cols)})",
                            file=str(path))

        cx, cz, cy = col("x", "x_m"), col("z", "z_m"), col("y", "y_m")
        groups: dict[float, list] = {}
        for lineno, r in enumerate(reader, start=2):
            try:
                xv, zv, yv = float(r[cx]), float(r[cz]), float(r[cy])
            except (TypeError, ValueError):
                raise CaseError(f"row {lineno}: x, z and y must be numbers", file=str(path)) from None
            if not all(map(math.isfinite, (xv, zv, yv))):
                raise CaseError(f"row {lineno}: non-finite offset", file=str(path))
            if yv < 0:
                raise CaseError(f"row {lineno}: negative half-breadth {yv}", file=str(path))
            groups.setdefault(xv, []).append((zv, yv))
        if len(groups) < 2:
            raise CaseError("an offsets file needs at least two stations", file=str(path))
        xs = list(groups)
        if any(b <= a for a, b in zip(xs[:-1], xs[1:], strict=False)):
            raise CaseError("sections are not ordered: stations must appear with increasing x",
                            file=str(path))
        rows = [(xv, np.array([p[0] for p in groups[xv]]), np.array([p[1] for p in groups[xv]]))
                for xv in xs]
        lpp = None
    x = np.array([r[0] for r in rows])
    if x.size < 2:
        raise CaseError("an offsets file needs at least two stations", file=str(path))
    if not np.all(np.isfinite(x)):
        raise CaseError("non-finite station x", file=str(path))
    if np.any(np.diff(x) <= 0):
        raise CaseError("sections are not ordered: stations must have increasing x", file=str(path))
    for i, (xi, zi, yi) in enumerate(rows):
        _check_station(i, xi, zi, yi, path)
    return x, [r[1] for r in rows], [r[2] for r in rows], lpp


class SectionsHull:
    name = "sections"
    description = ("sectional table (station x, waterline beam, draught, area) built into "
                   "Lewis-form sections")
    options = {
        "file": Option(str, doc="sectional table (CSV), relative to the case file"),
        "depth": Option(float, doc="deck height above the base (sides vertical above the "
                        "waterline)", unit="m", check=positive),
        "draught": Option(float, None, "the table's waterline above the base (default: the "
                          "largest local draught)", "m", positive),
        "lpp": Option(float, None, "length between perpendiculars (default: station range)",
                      "m", positive),
        "n_points": Option(int, 25, "points per half section below the waterline", "-", _count),
        "name": Option(str, None, "hull name (default: file name)"),
    }

    @classmethod
    def read(cls, opts, base_dir):
        from .sections import sections_hull

        path = Path(base_dir) / opts["file"]
        tab = read_section_table(path)
        try:
            return sections_hull(opts["name"] or path.stem, tab["x"], tab["beam"],
                                 tab["draught"], tab["area"], design_draught=opts["draught"],
                                 depth=opts["depth"], lpp=opts["lpp"],
                                 centroid=tab.get("zc"), n_points=opts["n_points"],
                                 source=str(path))
        except ValueError as exc:
            raise CaseError(str(exc), file=str(path), key="hull.file") from None


_SECTION_COLUMNS = {
    "x": ("x", "x_m"),
    "beam": ("beam", "bwl", "bwl_m", "beam_m", "b", "b_m"),
    "draught": ("draught", "draught_m", "draft", "draft_m", "t", "t_m", "d", "d_m"),
    "area": ("area", "area_m2", "s", "s_m2"),
    "zc": ("zc", "zc_m"),
}


def read_section_table(path: Path) -> dict[str, np.ndarray]:
    """A sectional table (CSV): one row per station, columns ``x`` (m forward of the AP),
    ``beam`` (waterline beam, m), ``draught`` (local draught, m), ``area`` (immersed area,
    m^2) and optionally ``zc`` (area centroid above the base, m); the names of
    ``cases/hulls/kvlcc2_sections.csv`` (``x_m, bwl_m, draught_m, area_m2, zc_m``) are accepted
    and other columns ignored. Lines starting with ``#`` are comments.

    Returns a dict of arrays ``x, beam, draught, area`` (and ``zc`` if present).
    """
    path = Path(path)
    src = str(path)
    if not path.is_file():
        raise CaseError("sectional table not found", file=src, key="hull.file")
    lines = [(k, ln) for k, ln in enumerate(path.read_text().splitlines(), start=1)
             if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise CaseError("sectional table is empty", file=src, key="hull.file")
    reader = csv.reader(ln for _, ln in lines)
    header = [h.strip().lower() for h in next(reader)]
    idx = {}
    for key, names in _SECTION_COLUMNS.items():
        found = [header.index(n) for n in names if n in header]
        if found:
            idx[key] = found[0]
        elif key != "zc":
            raise CaseError(f"missing column {key!r} (accepted names: {', '.join(names)}; "
                            f"header has {', '.join(header)})", file=src, key="hull.file")
    cols: dict[str, list] = {k: [] for k in idx}
    for (lineno, _), row in zip(lines[1:], reader, strict=True):
        for key, j in idx.items():
            try:
                v = float(row[j])
            except (IndexError, ValueError):
                raise CaseError(f"line {lineno}: column {header[j]!r} is not a number",
                                file=src, key="hull.file") from None
            if not math.isfinite(v) or (key != "x" and v < 0):
                raise CaseError(f"line {lineno}: {header[j]} = {v:g} must be finite"
                                f"{'' if key == 'x' else ' and >= 0'}", file=src,
                                key="hull.file")
            cols[key].append(v)
    out = {k: np.asarray(v, float) for k, v in cols.items()}
    if out["x"].size < 2:
        raise CaseError("a sectional table needs at least two stations", file=src,
                        key="hull.file")
    if np.any(np.diff(out["x"]) <= 0):
        raise CaseError("stations must appear with increasing x", file=src, key="hull.file")
    if not np.any(out["area"] > 0):
        raise CaseError("no station has an immersed area", file=src, key="hull.file")
    return out


@hookimpl
def seakeep_hull_readers():
    return [BoxHull, WigleyHull, OffsetsHull, ContainerHull, SectionsHull]
