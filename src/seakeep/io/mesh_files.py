"""Surface-mesh files of a hull: STL (ASCII and binary, through meshio), WAMIT GDF, Nemoh.

Every reader returns ``(vertices (n, 3), triangles (m, 3))`` in the file's own coordinates
and units, quads split into two triangles, the file's symmetry planes applied (the mirrored
half with its face order reversed, so its normals keep pointing the same way out of the
hull), duplicate vertices merged. What the mesh means as a hull (frame, closure,
orientation) is :mod:`seakeep.hull.from_mesh`'s business.

Formats (``docs/formats/meshes.md``):

* STL: triangles; read by meshio (``pip install 'seakeep[mesh]'``).
* WAMIT GDF (WAMIT manual section 6.1): a header line, ``ULEN GRAV``, ``ISX ISY``
  (1 = the plane x = 0 resp. y = 0 is a plane of symmetry, only one half given), ``NPAN``,
  then four vertices (x y z, 12 numbers, free line breaks) per panel, counter-clockwise seen
  from the fluid (normal out of the body); a triangle repeats a vertex.
* Nemoh (``mesh.dat`` / ``.dat``): ``2 ISYM`` (ISYM = 1: symmetric about y = 0, the y >= 0
  half given), vertex lines ``id x y z`` closed by ``0 0. 0. 0.``, panel lines ``i1 i2 i3 i4``
  (1-based, normal out of the body) closed by ``0 0 0 0``.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..constants import G
from ..schema import CaseError

__all__ = ["read_mesh_file", "read_stl", "read_gdf", "read_nemoh", "write_stl", "write_gdf",
           "MESH_FORMATS", "weld", "mirror"]

MESH_FORMATS = ("stl", "gdf", "nemoh")


def _quads_to_triangles(quads: np.ndarray) -> np.ndarray:
    """(n, 4) vertex indices -> triangles; a quad with a repeated vertex is one triangle."""
    tris = []
    for q in quads:
        u = [q[0]]
        for v in q[1:]:
            if v != u[-1]:
                u.append(v)
        if len(u) > 1 and u[-1] == u[0]:
            u.pop()
        if len(u) == 3:
            tris.append(u)
        elif len(u) == 4:
            tris += [[u[0], u[1], u[2]], [u[0], u[2], u[3]]]
    return np.array(tris, dtype=np.int64).reshape(-1, 3)


def weld(vertices: np.ndarray, triangles: np.ndarray, tol: float | None = None):
    """Merge vertices closer than ``tol`` (default 1e-7 of the mesh size); drop triangles
    that collapse."""
    v = np.asarray(vertices, float)
    size = float(np.ptp(v, axis=0).max()) if len(v) else 1.0
    tol = tol if tol is not None else 1e-7 * max(size, 1e-12)
    key = np.round(v / tol).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inv = inv.reshape(-1)
    t = inv[np.asarray(triangles, np.int64)]
    ok = (t[:, 0] != t[:, 1]) & (t[:, 1] != t[:, 2]) & (t[:, 2] != t[:, 0])
    return v[first], t[ok]


def mirror(vertices, triangles, axis: int):
    """Add the mirror image about the plane ``coordinate[axis] = 0`` (face order reversed)."""
    v = np.asarray(vertices, float)
    m = v.copy()
    m[:, axis] *= -1
    t2 = np.asarray(triangles)[:, ::-1] + len(v)
    return weld(np.vstack([v, m]), np.vstack([triangles, t2]))


def read_stl(path):
    src = str(path)
    try:
        import meshio
    except ImportError:
        raise CaseError("reading STL needs meshio (pip install 'seakeep[mesh]')",
                        file=src) from None
    try:
        with warnings.catch_warnings():  # meshio probes an ASCII file as binary first
            warnings.simplefilter("ignore", RuntimeWarning)
            m = meshio.read(src, file_format="stl")
    except Exception as exc:  # meshio raises many types for a broken file
        raise CaseError(f"not a readable STL file ({type(exc).__name__}: {exc})",
                        file=src) from None
    tris = [c.data for c in m.cells if c.type == "triangle"]
    if not tris:
        raise CaseError("the STL file holds no triangles", file=src)
    return weld(m.points, np.vstack(tris))


def _numbers(path, what):
    try:
        return Path(path).read_text().splitlines()
    except OSError as exc:
        raise CaseError(f"cannot read the {what} file ({exc.strerror})", file=str(path)) from None


def read_gdf(path):
    src = str(path)
    lines = _numbers(path, "GDF")
    try:
        ulen = float(lines[1].split()[0])
        isx, isy = (int(float(v)) for v in lines[2].split()[:2])
        npan = int(float(lines[3].split()[0]))
    except (IndexError, ValueError):
        raise CaseError("lines 2-4 must hold ULEN GRAV, ISX ISY and NPAN (WAMIT GDF header)",
                        file=src) from None
    vals = []
    for no, line in enumerate(lines[4:], start=5):
        try:
            vals += [float(x) for x in line.split()]
        except ValueError:
            raise CaseError(f"line {no}: not a row of numbers", file=src) from None
    if len(vals) < 12 * npan:
        raise CaseError(f"NPAN = {npan} panels need {12 * npan} coordinates, the file has "
                        f"{len(vals)} (truncated file?)", file=src)
    corners = np.array(vals[: 12 * npan]).reshape(-1, 3)
    # merge the panel corners first, so that a repeated corner makes a triangle
    size = float(np.ptp(corners, axis=0).max()) or 1.0
    key = np.round(corners / (1e-7 * size)).astype(np.int64)
    _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
    v = corners[first]
    t = _quads_to_triangles(inv.reshape(npan, 4))
    if isx == 1:
        v, t = mirror(v, t, 0)
    if isy == 1:
        v, t = mirror(v, t, 1)
    return v, t, {"ulen": ulen}


def read_nemoh(path):
    src = str(path)
    lines = [ln for ln in _numbers(path, "Nemoh mesh") if ln.strip()]
    try:
        isym = int(float(lines[0].split()[1]))
    except (IndexError, ValueError):
        raise CaseError("line 1 must be '2 ISYM' (Nemoh mesh header)", file=src) from None
    verts, ids, quads = [], [], []
    i = 1
    try:
        while True:
            f = lines[i].split()
            i += 1
            if int(float(f[0])) == 0:
                break
            ids.append(int(float(f[0])))
            verts.append([float(x) for x in f[1:4]])
        while True:
            f = [int(float(x)) for x in lines[i].split()[:4]]
            i += 1
            if f[0] == 0:
                break
            quads.append(f)
    except IndexError:
        raise CaseError(f"line {i}: the file ends before the '0 0. 0. 0.' / '0 0 0 0' end "
                        "marks (truncated file?)", file=src) from None
    except ValueError:
        raise CaseError(f"line {i}: not a row of numbers", file=src) from None
    pos = {n: k for k, n in enumerate(ids)}
    try:
        q = np.array([[pos[n] for n in quad] for quad in quads], dtype=np.int64)
    except KeyError as exc:
        raise CaseError(f"a panel refers to vertex {exc.args[0]}, which is not listed",
                        file=src) from None
    v, t = weld(np.array(verts, float), _quads_to_triangles(q))
    if isym == 1:
        v, t = mirror(v, t, 1)
    return v, t


def read_mesh_file(path, fmt: str | None = None):
    """``(vertices, triangles)`` of an STL, GDF or Nemoh file (format from the extension:
    ``.stl``, ``.gdf``, ``.dat`` / ``.nemoh``, or ``fmt``)."""
    p = Path(path)
    if not p.is_file():
        raise CaseError("mesh file not found", file=str(p))
    ext = p.suffix.lower()
    fmt = fmt or {".stl": "stl", ".gdf": "gdf", ".dat": "nemoh", ".nemoh": "nemoh"}.get(ext)
    if fmt == "stl":
        return read_stl(p)
    if fmt == "gdf":
        return read_gdf(p)[:2]
    if fmt == "nemoh":
        return read_nemoh(p)
    raise CaseError(f"unknown mesh format {ext!r}: give hull.format = stl, gdf or nemoh",
                    file=str(p))


def write_stl(path, vertices, triangles, binary: bool = False):
    """An STL file (for tests and examples) through meshio, written atomically."""
    import meshio

    from .atomic import atomic_path

    with atomic_path(path, suffix=".stl") as tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # meshio's normals of zero-area faces
        meshio.write_points_cells(str(tmp), np.asarray(vertices, float),
                                  [("triangle", np.asarray(triangles))], file_format="stl",
                                  binary=binary)


def write_gdf(path, vertices, quads, ulen: float = 1.0, g: float = G, isx=0, isy=0):
    """A WAMIT GDF file of quad panels (index arrays of 4; a triangle repeats a vertex)."""
    v = np.asarray(vertices, float)
    out = ["seakeep GDF", f"{ulen:g} {g:g}", f"{isx} {isy}", str(len(quads))]
    for q in quads:
        out += [" ".join(f"{c:.12g}" for c in v[i]) for i in q]
    from .atomic import write_text

    write_text(path, "\n".join(out) + "\n")
