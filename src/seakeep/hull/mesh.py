"""A closed triangle mesh of the hull surface built between adjacent section contours.

docs/theory.md §3.2: a closed surface stitched between adjacent section contours and clipped
by the wave surface gives the thesis's sectional integration plus its waterline x-forces
(eq 4.1.6) in one integration, ends and transoms included. This is that surface: the
pressure integration in :mod:`seakeep.hydrostatics` works on it.

The mesh is built once per run. Adjacent contours are stitched by their normalised arc length,
keeping every original offset point (so hard chines and box corners stay exact); the two end
sections are closed by signed fans, which is exact for any planar polygon.
"""

from __future__ import annotations

import attrs
import numpy as np

from .model import Hull

__all__ = ["HullMesh", "build_mesh", "x_groups"]


@attrs.frozen(eq=False)
class HullMesh:
    """Triangulated closed hull surface in the body frame (origin at the CG).

    Attributes
    ----------
    vertices : ndarray (n_vertices, 3)
        body-frame coordinates (x forward, y port, z up) relative to the CG, m.
    triangles : ndarray (n_triangles, 3) of int
        vertex indices, ordered so that the right-hand normal points out of the hull.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    #: body-frame constants of the pressure integration (see hydrostatics.pressure_loads)
    area_vectors: np.ndarray = attrs.field(init=False)
    moment_sum: np.ndarray = attrs.field(init=False)
    moment_vertex_flat: np.ndarray = attrs.field(init=False)
    vertex_force: np.ndarray = attrs.field(init=False)
    vertex_moment: np.ndarray = attrs.field(init=False)
    #: the same data packed for the compiled kernel (seakeep.pressure_kernel): vertices as
    #: (3, n_vertices) rows x, y, z; (6, n_vertices) vertex force | moment weights as rows;
    #: int64 triangles; (n_triangles, 15) area vector | moment sum | the corner moment vectors;
    #: the vertex indices sorted by x and the starts of their groups of nearby x (one more
    #: entry than groups, see :func:`x_groups`); the largest |x|, |y|, |z| of the vertices
    packed_vertices: np.ndarray = attrs.field(init=False, repr=False)
    packed_vertex_weights: np.ndarray = attrs.field(init=False, repr=False)
    packed_triangles: np.ndarray = attrs.field(init=False, repr=False)
    packed_triangle_weights: np.ndarray = attrs.field(init=False, repr=False)
    packed_vertex_order: np.ndarray = attrs.field(init=False, repr=False)
    packed_group_start: np.ndarray = attrs.field(init=False, repr=False)
    packed_extent: np.ndarray = attrs.field(init=False, repr=False)

    def __attrs_post_init__(self):
        v = self.vertices[self.triangles]  # (n, 3 corners, 3 xyz)
        nA = 0.5 * np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        object.__setattr__(self, "area_vectors", nA)
        object.__setattr__(self, "moment_sum", np.cross(v.sum(axis=1), nA))
        mv = np.cross(v, nA[:, None, :])  # (n, 3 corners, 3)
        object.__setattr__(self, "moment_vertex_flat", mv.reshape(-1, 3))
        # per-vertex weights: a load linear in the vertex pressures, summed over all
        # triangles, is (p @ vertex_force, p @ vertex_moment) - see pressure_loads
        nv = len(self.vertices)
        vf = np.zeros((nv, 3))
        vm = np.zeros((nv, 3))
        for c in range(3):
            np.add.at(vf, self.triangles[:, c], nA / 3.0)
            np.add.at(vm, self.triangles[:, c], (np.cross(v.sum(axis=1), nA) + mv[:, c]) / 12.0)
        object.__setattr__(self, "vertex_force", vf)
        object.__setattr__(self, "vertex_moment", vm)
        object.__setattr__(self, "packed_vertices", np.ascontiguousarray(self.vertices.T,
                                                                         dtype=float))
        object.__setattr__(self, "packed_vertex_weights", np.ascontiguousarray(np.hstack([vf, vm]).T))
        object.__setattr__(self, "packed_triangles", np.ascontiguousarray(self.triangles,
                                                                          dtype=np.int64))
        object.__setattr__(self, "packed_triangle_weights", np.ascontiguousarray(
            np.hstack([nA, self.moment_sum, mv.reshape(-1, 9)])))
        order, start = x_groups(self.vertices[:, 0])
        object.__setattr__(self, "packed_vertex_order", order)
        object.__setattr__(self, "packed_group_start", start)
        object.__setattr__(self, "packed_extent", np.abs(self.vertices).max(axis=0).astype(float))

    @property
    def n_triangles(self) -> int:
        return len(self.triangles)

    def enclosed_volume(self) -> float:
        v = self.vertices[self.triangles]
        return float(np.einsum("ij,ij->", v[:, 0], np.cross(v[:, 1], v[:, 2])) / 6.0)


def x_groups(x: np.ndarray, length: float = 0.5):
    """Vertex indices sorted by ``x`` and the starts of their groups, each group within one
    bin of ``length`` m of x (a station of a sectional hull is one group), as int64 arrays
    ``(order, start)`` with ``start[-1] == x.size``. The compiled pressure kernel bounds the
    wave elevation over each group (:func:`seakeep.pressure_kernel._dry_skip`)."""
    order = np.argsort(x, kind="stable")
    xs = x[order]
    key = np.floor((xs - xs[0]) / length) if xs.size else xs
    first = np.flatnonzero(np.r_[True, key[1:] != key[:-1]]) if xs.size else np.zeros(0, int)
    return order.astype(np.int64), np.r_[first, xs.size].astype(np.int64)


def _refine(contour: np.ndarray, max_len: float) -> np.ndarray:
    """Insert points so that no segment of the closed contour is longer than ``max_len``."""
    nxt = np.roll(contour, -1, axis=0)
    seg = np.linalg.norm(nxt - contour, axis=1)
    n_sub = np.maximum(1, np.ceil(seg / max_len).astype(int))
    # a segment that crosses the centre plane (the deck) gets a point on it, so that a
    # symmetric section stays symmetric point by point
    crosses = contour[:, 0] * nxt[:, 0] < 0
    n_sub = np.where(crosses & (n_sub % 2 == 1), n_sub + 1, n_sub)
    parts = [contour[i] + (nxt[i] - contour[i]) * (np.arange(n)[:, None] / n)
             for i, n in enumerate(n_sub)]
    return np.vstack(parts)


def _arc_parameter(c: np.ndarray) -> np.ndarray:
    """Normalised arc length of a closed contour, 0 at its first point, 1 back at it."""
    closed = np.vstack([c, c[:1]])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    return s / s[-1] if s[-1] > 0 else np.linspace(0.0, 1.0, len(s))


def _stitch(ia: np.ndarray, sa: np.ndarray, ib: np.ndarray, sb: np.ndarray) -> list:
    """Triangles between two closed polylines given as index and parameter arrays (closed)."""
    tris = []
    i = j = 0
    na, nb = len(ia) - 1, len(ib) - 1
    while i < na or j < nb:
        if j >= nb or (i < na and sa[i + 1] <= sb[j + 1]):
            tris.append((ia[i], ia[i + 1], ib[j]))
            i += 1
        else:
            tris.append((ia[i], ib[j + 1], ib[j]))
            j += 1
    return tris


def _mirror_index(c: np.ndarray) -> np.ndarray | None:
    """Index map i -> (n - i) mod n when the contour is port/starboard symmetric, else None."""
    n = len(c)
    if n < 4 or n % 2 or abs(c[0, 0]) > 1e-9 or abs(c[n // 2, 0]) > 1e-9:
        return None
    m = (-np.arange(n)) % n
    if np.allclose(c[m] * [-1.0, 1.0], c, atol=1e-9 * max(1.0, np.abs(c).max())):
        return m
    return None


def build_mesh(hull: Hull, origin, max_panel: float | None = None) -> HullMesh:
    """Triangulate ``hull`` in the body frame with origin ``origin`` = (LCG, 0, VCG).

    Parameters
    ----------
    hull : Hull
    origin : sequence of 3 floats
        position of the CG in the design frame (x from AP, y, z above keel), m.
    max_panel : float, optional
        longest contour segment, m; longer ones are subdivided so that the wave pressure, which
        is taken linear over each triangle, is resolved (default: depth / 12).

    A hull with its own ``surface`` (read from a mesh file, already refined by
    :mod:`seakeep.hull.from_mesh`) uses that surface as it is.
    """
    origin = np.asarray(origin, float)
    if getattr(hull, "surface", None) is not None:  # a hull read from a mesh file
        v, t = hull.surface
        return HullMesh(vertices=np.asarray(v, float) - origin, triangles=np.asarray(t))
    if max_panel is None:
        # depth / 12 resolves the wave pressure on ship-like sections; the floor keeps a
        # degenerate (pancake) hull from asking for billions of points
        extent = max((float(np.ptp(c, axis=0).max()) for c in hull.contours if len(c)),
                     default=hull.depth)
        max_panel = max(hull.depth / 12.0, extent / 100.0)
    verts, tris = [], []
    offset = 0
    rings, mirrors = [], []
    for x, c in zip(hull.x, hull.contours, strict=True):
        c = _refine(c, max_panel) if len(c) >= 2 else c
        n = len(c)
        pts = np.column_stack([np.full(n, x), c[:, 0], c[:, 1]])
        verts.append(pts)
        idx = np.arange(offset, offset + n)
        rings.append((np.append(idx, idx[0]), _arc_parameter(c) if n > 1 else np.array([0.0, 1.0])))
        m = _mirror_index(c)
        mirrors.append(None if m is None else m + offset)
        offset += n
    vertices_all = np.vstack(verts)
    for k in range(len(rings) - 1):
        (ia, sa), (ib, sb) = rings[k], rings[k + 1]
        ma, mb = mirrors[k], mirrors[k + 1]
        if ma is None or mb is None:
            tris += _stitch(ia, sa, ib, sb)
            continue
        # symmetric sections: stitch the port half and mirror it, so that the mesh (and every
        # force in a head or following sea) is exactly port/starboard symmetric
        ha, hb = (len(ia) - 1) // 2, (len(ib) - 1) // 2
        half = _stitch(ia[: ha + 1], sa[: ha + 1] / sa[ha], ib[: hb + 1], sb[: hb + 1] / sb[hb])
        mirror = np.zeros(len(vertices_all), dtype=np.int64)
        mirror[ia[:-1]] = ma
        mirror[ib[:-1]] = mb
        tris += half + [(mirror[a], mirror[c], mirror[b]) for a, b, c in half]
    # End caps: signed fans from the first point of the end contours.
    for k, (ring, _) in enumerate((rings[0], rings[-1])):
        idx = ring[:-1]
        if len(idx) < 3:
            continue
        fan = [(idx[0], idx[m + 1], idx[m]) for m in range(1, len(idx) - 1)]
        if k == 1:
            fan = [(a, c, b) for a, b, c in fan]
        tris += fan
    tris = np.array(tris, dtype=np.int64)
    vertices = vertices_all
    # drop degenerate triangles (zero area: e.g. stitched to a point-like end section)
    v = vertices[tris]
    area2 = np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)
    tris = tris[area2 > 1e-14 * max(hull.lpp, 1.0) ** 2]
    mesh = HullMesh(vertices=vertices - origin, triangles=tris)
    if mesh.enclosed_volume() < 0:  # contours given clockwise: flip every normal
        mesh = HullMesh(vertices=mesh.vertices, triangles=tris[:, [0, 2, 1]])
    return mesh
