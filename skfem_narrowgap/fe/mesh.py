"""Gap meshes: import 2-D meshes with named boundaries into scikit-fem, and build rectangles.

The gap between a panel and the wall is a plane 2-D domain (the panel outline, coordinates in
m) meshed with triangles or quadrilaterals.  Its edges carry names (``mesh.boundaries[name]``,
facet indices) so that a user can declare them open (p = 0) or closed; element sets are
``mesh.subdomains[name]``.  Any file meshio reads is accepted (Gmsh ``.msh`` 2.2 / 4.1, VTK,
VTU, ...); Gmsh physical groups become the names.  The conversion itself is scikit-fem's
:func:`skfem.io.meshio.from_meshio`; this module cleans the meshio data first and checks it:

* points with z = const are projected to the x-y plane; a tilted or curved surface, a volume
  mesh, mixed or unsupported 2-D cell types and an empty mesh raise :class:`MeshFormatError`,
  whose message lists what the file holds;
* Gmsh 2.2 physical groups are matched by (dimension, tag) -- Gmsh numbers them per dimension,
  and scikit-fem's own 2.2 parser matches the tag only (``Physical Surface(1)`` then takes the
  name of ``Physical Curve(1)``); scikit-fem's ``gmsh:bounding_entities`` pseudo-subdomain
  is dropped;
* points used by no 2-D cell are removed (they would be singular degrees of freedom), cells
  listed twice (Gmsh 2.2 writes an element once per physical group) are merged;
* coincident nodes -- closer than 1e-8 of the shortest cell edge; an internal crack, where
  cells meet without sharing nodes, would disconnect the pressure field -- are merged, with a
  :class:`MeshWarning` (a ``UserWarning``) naming the file and the number merged;
* other duplicate cells (the same nodes), overlapping cells (an edge of three cells, cells
  folded over their common edge, boundary edges crossing, one part lying on another) and
  non-conforming meshes (a node on another cell's edge) raise :class:`MeshFormatError`;
  several disconnected parts, and a mesh larger than 100 m (in mm?), warn;
* boundaries of quadratic meshes (``line3`` edges, which scikit-fem 12 ignores) are kept;
* every named edge must be an edge of the mesh, every element must have a nonzero area
  relative to its own size (so meshes far from the origin and strongly graded ones pass),
  every quadrilateral must be convex.

:func:`load_mesh` turns every failure of meshio's readers -- including the ``sys.exit(1)``
with which meshio ends the process on an empty, garbage or wrong-format file -- into a
:class:`MeshFormatError` naming the file and the format tried. :func:`check_mesh_scales`
compares the sizes of a plate mesh and a gap mesh.
"""

from __future__ import annotations

import contextlib
import io
import numbers
import sys
import warnings
from collections.abc import Iterable
from os import PathLike
from pathlib import Path

import meshio
import numpy as np
import skfem
from skfem.io.meshio import from_meshio as _skfem_from_meshio

from skfem_narrowgap._checks import check_finite, check_positive

__all__ = [
    "MeshFormatError",
    "MeshWarning",
    "BoundaryNotFoundError",
    "SubdomainNotFoundError",
    "load_mesh",
    "from_meshio",
    "require_boundaries",
    "union_boundary",
    "rectangle_mesh",
    "mesh_area",
    "boundary_length",
    "check_mesh_scales",
]

#: A mesh wider than this (m) is probably not in metres: :func:`load_mesh` and
#: :func:`from_meshio` warn ("is the mesh in mm?").
LARGE_MESH_SIZE = 100.0
#: :func:`check_mesh_scales` warns when two meshes differ in size by more than this factor.
MESH_SCALE_FACTOR = 10.0

#: meshio 2-D cell type -> number of corner nodes (scikit-fem builds MeshTri1, MeshTri2,
#: MeshQuad1, MeshQuad2)
_FACE_TYPES = {"triangle": 3, "triangle6": 3, "quad": 4, "quad9": 4}
_VOLUME_PREFIXES = ("tetra", "hexahedron", "wedge", "pyramid")
_SURFACE_PREFIXES = ("triangle", "quad", "polygon")
_GMSH_DIM_NAMES = {0: "point", 1: "curve", 2: "surface", 3: "volume"}


class MeshFormatError(ValueError):
    """The mesh cannot be a 2-D gap domain (cell types, not planar, empty, bad edges...)."""


class MeshWarning(UserWarning):
    """The mesh was repaired (coincident nodes merged) or looks suspicious (several parts,
    larger than 100 m, sizes of two meshes that do not match)."""


class _MessageKeyError(KeyError):
    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0]) if self.args else ""


class BoundaryNotFoundError(_MessageKeyError):
    """A boundary name the caller needs is not in the mesh."""


class SubdomainNotFoundError(_MessageKeyError):
    """A subdomain name the caller needs is not in the mesh."""


def _describe(m: meshio.Mesh) -> str:
    """List the points, cell types with counts and named groups of a meshio mesh."""
    counts: dict[str, int] = {}
    for block in m.cells:
        counts[block.type] = counts.get(block.type, 0) + len(block.data)
    cells = ", ".join(f"{k}: {v}" for k, v in counts.items()) or "none"
    groups = [
        f"{name!r} ({_GMSH_DIM_NAMES.get(int(v[1]), v[1])}, tag {int(v[0])})"
        if len(v) >= 2 else repr(name)
        for name, v in (m.field_data or {}).items()
    ]
    sets = [repr(k) for k in (m.cell_sets or {})
            if not k.startswith("gmsh:") and k not in (m.field_data or {})]
    return (f"the mesh holds {len(m.points)} points; cells: {cells}; "
            f"physical groups: {', '.join(groups) or 'none'}"
            + (f"; cell sets: {', '.join(sets)}" if sets else ""))


def _available(mesh: skfem.Mesh) -> str:
    bnd = ", ".join(f"{k!r} ({len(v)} facets)" for k, v in (mesh.boundaries or {}).items())
    sub = ", ".join(f"{k!r} ({len(v)} elements)" for k, v in (mesh.subdomains or {}).items())
    return f"available boundaries: {bnd or 'none'}; subdomains: {sub or 'none'}"


def _named_sets(m: meshio.Mesh, face_type: str) -> dict[str, dict[str, list]]:
    """Return ``{name: {"face"|"edge": [(block, local indices), ...]}}`` of the named groups."""
    kinds = [
        "face" if b.type == face_type else "edge" if b.type.startswith("line") else None
        for b in m.cells
    ]
    sets: dict[str, dict[str, list]] = {}

    def add(name, kind, block, idx):
        if kind is not None and len(idx):
            parts = sets.setdefault(name, {}).setdefault(kind, [])
            parts.append((block, np.asarray(idx, dtype=np.int64)))

    for name, members in (m.cell_sets or {}).items():
        if name.startswith("gmsh:"):
            continue
        for i, idx in enumerate(members[: len(m.cells)]):
            if idx is not None:
                add(name, kinds[i], i, idx)
    tags = m.cell_data.get("gmsh:physical")
    if tags is not None and len(tags) == len(m.cells):
        # Gmsh numbers physical groups per dimension: match on (dimension, tag), and give
        # unnamed groups (not in field_data) their number as a name.
        known = {(int(v[1]), int(v[0])): k for k, v in (m.field_data or {}).items() if len(v) >= 2}
        for i, kind in enumerate(kinds):
            dim = {"face": 2, "edge": 1}.get(kind)
            for tag in np.unique(tags[i]) if dim else ():
                name = known.get((dim, int(tag)), str(int(tag)))
                if tag > 0 and name not in (m.cell_sets or {}):  # 4.1: cell sets hold all
                    add(name, kind, i, np.flatnonzero(tags[i] == tag))
    return sets


def _check_planar(points: np.ndarray, source: str, what: str) -> np.ndarray:
    """Return the x-y coordinates; raise unless all points lie in a plane z = const."""
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise MeshFormatError(f"{source}: points must have 2 or 3 coordinates, "
                              f"got an array of shape {points.shape}")
    if not np.all(np.isfinite(points)):
        raise MeshFormatError(f"{source}: the point coordinates contain NaN or inf")
    xy = points[:, :2]
    if points.shape[1] == 2:
        return xy
    diameter = float(np.max(np.ptp(points, axis=0)))
    tol = 1e-9 * max(diameter, np.finfo(float).tiny)
    z = points[:, 2]
    if np.ptp(z) <= tol:
        return xy
    centred = points - points.mean(axis=0)
    normal = np.linalg.svd(centred, full_matrices=False)[2][-1]
    normal = normal * np.sign(normal[np.argmax(np.abs(normal))])
    deviation = float(np.max(np.abs(centred @ normal)))
    where = f"z varies over [{z.min():.6g}, {z.max():.6g}] m"
    if deviation <= tol:
        raise MeshFormatError(
            f"{source}: the cells lie in a tilted plane with unit normal "
            f"({normal[0]:.4g}, {normal[1]:.4g}, {normal[2]:.4g}), {where}; only planes "
            f"z = const are accepted: rotate the mesh into the x-y plane; {what}")
    raise MeshFormatError(
        f"{source}: the surface is not planar: {where} and the points deviate up to "
        f"{deviation:.3g} m from the best-fit plane; the gap must be a plane z = const; {what}")


def _face_type(m: meshio.Mesh, source: str, what: str) -> str:
    """Return the one usable 2-D cell type of ``m``; raise for anything else."""
    types = {b.type for b in m.cells if len(b.data)}
    volume = sorted(t for t in types if t.startswith(_VOLUME_PREFIXES))
    faces = sorted(t for t in types if t.startswith(_SURFACE_PREFIXES))
    if len(m.points) == 0 or not types:
        raise MeshFormatError(f"{source}: the mesh is empty; {what}")
    if volume:
        raise MeshFormatError(
            f"{source}: a 3-D volume mesh ({', '.join(volume)} cells) is not a gap domain; "
            f"give the 2-D mesh of the gap (Gmsh: only a Physical Surface); {what}")
    if not faces:
        raise MeshFormatError(
            f"{source}: no 2-D cells (triangle or quad); a Gmsh file with physical curves but "
            f"no Physical Surface holds only the curves -- add Physical Surface(\"gap\"); {what}")
    if len(faces) > 1:
        raise MeshFormatError(
            f"{source}: mixed 2-D cell types {' and '.join(faces)} cannot form one scikit-fem "
            "mesh; mesh with one type (Gmsh: recombine all surfaces, or none); " + what)
    if faces[0] not in _FACE_TYPES:
        raise MeshFormatError(f"{source}: cell type {faces[0]!r} is not supported; supported "
                              f"2-D types: {', '.join(_FACE_TYPES)}; {what}")
    return faces[0]


def _cell_geometry(p: np.ndarray, corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed areas (m^2) and longest squared edge lengths (m^2) of the cells.

    The coordinates are taken relative to each cell's first corner, so that a mesh far from
    the origin (e.g. at 1e8 m) loses no digits to cancellation.
    """
    c = p[corners] - p[corners[:, :1]]
    area = 0.5 * np.sum(c[:, :, 0] * np.roll(c[:, :, 1], -1, axis=1)
                        - np.roll(c[:, :, 0], -1, axis=1) * c[:, :, 1], axis=1)
    h2 = np.max(np.sum((np.roll(c, -1, axis=1) - c) ** 2, axis=2), axis=1)
    return area, h2


def _check_areas(p: np.ndarray, corners: np.ndarray, source: str, face_type: str) -> None:
    """Raise if a cell (corner indices in the rows of ``corners``) has zero area, or if a
    quadrilateral is not convex.

    A cell counts as degenerate when ``|area| <= 1e-12 h^2``, h its longest edge: the test is
    relative to the cell, not to the mesh or to the distance from the origin.
    """
    area, h2 = _cell_geometry(p, corners)
    small = ~(np.abs(area) > 1e-12 * h2)  # also NaN
    if np.any(small):
        first = np.flatnonzero(small)[0]
        raise MeshFormatError(
            f"{source}: {np.count_nonzero(small)} of {len(corners)} {face_type} cells have zero "
            f"area (first: cell {first}, corners at "
            f"{_points_text(p[corners[first]])} m)")
    if corners.shape[1] == 4:
        c = p[corners] - p[corners[:, :1]]
        d = np.roll(c, -1, axis=1) - c  # edge vectors
        turn = d[:, :, 0] * np.roll(d[:, :, 1], -1, axis=1) - d[:, :, 1] * np.roll(
            d[:, :, 0], -1, axis=1)
        bad = np.any(np.sign(area)[:, None] * turn < -1e-12 * h2[:, None], axis=1)
        if np.any(bad):
            first = np.flatnonzero(bad)[0]
            raise MeshFormatError(
                f"{source}: {np.count_nonzero(bad)} of {len(corners)} {face_type} cells are not "
                f"convex (a corner angle above 180 degrees, or corners not in cyclic order; "
                f"first: cell {first}, corners at {_points_text(p[corners[first]])} m): the "
                "bilinear map of such a cell folds over")


def _points_text(points: np.ndarray) -> str:
    return ", ".join(f"({x:.6g}, {y:.6g})" for x, y in points)


def _merge_nodes(xy: np.ndarray, used: np.ndarray, corners: np.ndarray
                 ) -> tuple[np.ndarray, int, float]:
    """Map every point to a representative: points closer than ``tol`` are merged.

    ``tol = 1e-8 h_min``, ``h_min`` the shortest (nonzero) edge between corners of a cell.
    The nodes of one cell are farther apart than that -- along an edge by the definition of
    ``h_min``, a midside node by ``h_min / 2``, across a quadrilateral's diagonal unless its
    aspect ratio exceeds 1e8 -- so the merge does not collapse cells, while copies of a node
    written twice (an internal crack, two parts meshed separately, an exporter writing every
    cell with its own nodes) coincide to round-off, 1e-16 of the coordinates. A tolerance
    relative to the whole mesh (e.g. its diameter) would merge genuine nodes of a strongly
    graded mesh; one relative to the cells does not.

    Returns
    -------
    rep
        ``rep[i]``: the index of the point that replaces point i (the smallest index among the
        coincident points; unused points map to themselves).
    merged
        Number of points removed.
    tol
        The tolerance used, m.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    rep = np.arange(len(xy))
    c = xy[corners]
    edge = np.sqrt(np.sum((np.roll(c, -1, axis=1) - c) ** 2, axis=2)).ravel()
    edge = edge[edge > 0]
    if len(used) < 2 or not len(edge):
        return rep, 0, 0.0
    tol = 1e-8 * float(np.min(edge))
    pairs = cKDTree(xy[used]).query_pairs(tol, output_type="ndarray")
    if not len(pairs):
        return rep, 0, tol
    n = len(used)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    ncomp, label = connected_components(graph, directed=False)
    first = np.full(ncomp, n, dtype=np.int64)
    np.minimum.at(first, label, np.arange(n))
    rep[used] = used[first[label]]
    return rep, n - ncomp, tol


def _edge_table(corners: np.ndarray):
    """The edges of the cells (corners in cyclic order).

    Returns ``(key, inverse, counts, cell, direction)``: the unique edges as sorted node pairs,
    for every cell edge its row in ``key``, how many cells share each edge, the cell of every
    cell edge and +1 / -1 as the cell runs along the edge from the smaller node or back.
    """
    nc = corners.shape[1]
    a = corners.reshape(-1)
    b = np.roll(corners, -1, axis=1).reshape(-1)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    code, inverse, counts = np.unique(lo * (int(hi.max(initial=0)) + 1) + hi,
                                      return_inverse=True, return_counts=True)
    key = np.column_stack([code // (int(hi.max(initial=0)) + 1),
                           code % (int(hi.max(initial=0)) + 1)])
    cell = np.repeat(np.arange(len(corners)), nc)
    return key, inverse.ravel(), counts, cell, np.where(a < b, 1, -1)


def _check_overlaps(p: np.ndarray, corners: np.ndarray, source: str, face_type: str,
                    tol: float, stacklevel: int) -> None:
    """Raise for overlapping cells or a non-conforming mesh; warn for disconnected parts.

    Cheap tests that together find every overlap of a mesh whose cells are not degenerate:

    1. an edge shared by more than two cells (cells stacked on each other);
    2. two cells on the same side of their common edge (a folded or inverted cell): with the
       cells oriented counter-clockwise, a shared edge must be run through in opposite
       directions;
    3. boundary edges (used by one cell) which cross or touch other than at a common node --
       an overlap of cells that share no edge, or a non-conforming mesh (a node on another
       cell's edge: a hanging node, or an internal crack whose sides are meshed differently);
       candidates from a k-d tree of the edge midpoints, O(n log n);
    4. for a mesh of several parts, the centre of one cell of each part lying in a cell of
       another part (a part lying wholly on another, whose boundaries do not cross).

    Tests 1 and 2 make the cells a locally one-to-one cover of the plane; where its boundary is
    free of crossings (test 3) the cover of a connected mesh is one-to-one (the number of
    cells over a point is the winding number of the boundary, which a simple outer loop and
    clockwise holes keep at 0 or 1), and test 4 covers several parts; point location uses a
    k-d tree of the cell centres. (Comparing the total cell area with the area enclosed by
    the boundary would find the folded cells of test 2 only, not overlapping parts.)
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    area, _ = _cell_geometry(p, corners)
    oriented = np.where((area < 0)[:, None], corners[:, ::-1], corners)
    key, inv, counts, cell, direction = _edge_table(oriented)
    multi = np.flatnonzero(counts > 2)
    if len(multi):
        e = multi[0]
        cells = cell[inv == e]
        raise MeshFormatError(
            f"{source}: overlapping cells: {len(multi)} edges are shared by more than two "
            f"{face_type} cells (first: the edge {_points_text(p[key[e]])} m of cells "
            f"{', '.join(map(str, cells))}); remove the cells lying on top of others")
    order = np.argsort(inv, kind="stable")
    shared = np.flatnonzero(counts[inv[order]] == 2)[::2]  # first of each pair, in `order`
    i, j = order[shared], order[shared + 1]
    same = direction[i] == direction[j]
    if np.any(same):
        k = np.flatnonzero(same)[0]
        raise MeshFormatError(
            f"{source}: overlapping cells: {np.count_nonzero(same)} pairs of {face_type} cells "
            f"lie on the same side of their common edge, folded over each other (first: cells "
            f"{cell[i[k]]} and {cell[j[k]]} at the edge {_points_text(p[key[inv[i[k]]]])} m)")

    # boundary edges, oriented as their (counter-clockwise) cells run through them
    b_idx = np.flatnonzero(counts[inv] == 1)
    ba = oriented.reshape(-1)[b_idx]
    bb = np.roll(oriented, -1, axis=1).reshape(-1)[b_idx]
    A, Bp = p[ba], p[bb]
    length = np.sqrt(np.sum((Bp - A) ** 2, axis=1))
    pair_list = []
    if len(b_idx) > 1:
        tree = cKDTree(0.5 * (A + Bp))
        cand = tree.query_pairs(float(np.max(length)) * (1 + 1e-9) + 2 * tol,
                                output_type="ndarray")
        if len(cand):
            e, f = cand[:, 0], cand[:, 1]
            pair_list.append(_touching(A, Bp, ba, bb, length, e, f, tol))
    bad = np.concatenate(pair_list) if pair_list else np.zeros((0, 2), dtype=np.int64)
    if len(bad):
        e, f = bad[0]
        raise MeshFormatError(
            f"{source}: overlapping cells or a non-conforming mesh: {len(bad)} pairs of "
            f"boundary edges cross or touch away from a common node (first: the edge "
            f"{_points_text(p[[ba[e], bb[e]]])} m of cell {cell[b_idx[e]]} and the edge "
            f"{_points_text(p[[ba[f], bb[f]]])} m of cell {cell[b_idx[f]]}); cells overlap, or "
            "a node lies on another cell's edge without being its node (a hanging node, or "
            "an internal crack meshed differently on its two sides): the two sides would "
            "not be connected")

    # parts: cells connected through shared edges
    n = len(corners)
    graph = coo_matrix((np.ones(len(i)), (cell[i], cell[j])), shape=(n, n))
    nparts, label = connected_components(graph, directed=False)
    if nparts == 1:
        return
    sizes = np.bincount(label)
    first_cell = np.full(nparts, n, dtype=np.int64)
    np.minimum.at(first_cell, label, np.arange(n))
    centre = p[corners].mean(axis=1)
    radius = float(np.max(np.sqrt(np.sum((p[corners] - centre[:, None]) ** 2, axis=2))))
    found = cKDTree(centre).query_ball_point(centre[first_cell], radius * (1 + 1e-9))
    q = np.repeat(np.arange(nparts), [len(c) for c in found])
    cand = np.concatenate([np.asarray(c, dtype=np.int64) for c in found])
    keep = label[cand] != q
    q, cand = q[keep], cand[keep]
    if len(q):
        x = centre[first_cell[q]]
        c = p[oriented[cand]]
        d = np.roll(c, -1, axis=1) - c
        r = x[:, None, :] - c
        turn = d[..., 0] * r[..., 1] - d[..., 1] * r[..., 0]
        inside = np.flatnonzero(np.all(turn > tol * np.sqrt(np.sum(d**2, axis=2)), axis=1))
        if len(inside):
            k = inside[0]
            raise MeshFormatError(
                f"{source}: overlapping parts: the mesh has {nparts} parts which share no edge, "
                f"and part {q[k] + 1} (cell {first_cell[q[k]]}, centre "
                f"{_points_text(x[[k]])} m) lies on cell {cand[k]} of part "
                f"{label[cand[k]] + 1}")
    listing = ", ".join(f"{k}" for k in sizes[:10]) + (", ..." if nparts > 10 else "")
    warnings.warn(
        f"{source}: the mesh has {nparts} disconnected parts (no edge in common; cells per "
        f"part: {listing}): the gap pressure of each part is solved separately -- a part "
        "with no open edge, or parts meant to be joined by unmerged nodes or a "
        "non-conforming interface, give wrong loads", MeshWarning, stacklevel=stacklevel)


def _touching(A, Bp, ba, bb, length, e, f, tol) -> np.ndarray:
    """Pairs (e, f) of boundary segments A->Bp that cross, overlap or touch other than at one
    common node, within the distance ``tol``."""
    share = (ba[e] == ba[f]) | (ba[e] == bb[f]) | (bb[e] == ba[f]) | (bb[e] == bb[f])
    both = ((ba[e] == ba[f]) & (bb[e] == bb[f])) | ((ba[e] == bb[f]) & (bb[e] == ba[f]))

    def cross(o, d, q):
        return (d[:, 0] - o[:, 0]) * (q[:, 1] - o[:, 1]) - (d[:, 1] - o[:, 1]) * (
            q[:, 0] - o[:, 0])

    a, b, c, d = A[e], Bp[e], A[f], Bp[f]
    le, lf = length[e], length[f]
    # signed distances of the end points of one segment from the line of the other
    d1, d2 = cross(a, b, c) / le, cross(a, b, d) / le
    d3, d4 = cross(c, d, a) / lf, cross(c, d, b) / lf

    def side(x):
        return np.where(x > tol, 1, np.where(x < -tol, -1, 0))

    s1, s2, s3, s4 = side(d1), side(d2), side(d3), side(d4)
    straddle = (s1 * s2 <= 0) & (s3 * s4 <= 0)
    collinear = (s1 == 0) & (s2 == 0)
    # collinear segments: overlap of the projections onto the first one, beyond tol
    t = (b - a) / le[:, None]
    tc = np.sum((c - a) * t, axis=1)
    td = np.sum((d - a) * t, axis=1)
    lo, hi = np.minimum(tc, td), np.maximum(tc, td)
    overlap = np.minimum(hi, le) - np.maximum(lo, 0.0) > tol
    hit = np.where(collinear, overlap, straddle)
    # segments with one common node touch there, legitimately, unless they run along each
    # other (collinear overlap beyond the node)
    hit = np.where(share, collinear & overlap, hit) & ~both
    return np.column_stack([e[hit], f[hit]])


def _group_rows(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Equal rows of the integer array ``a``: ``(inverse, counts, first)``.

    ``inverse[i]`` is the group of row i (groups in lexicographic order), ``counts`` the size
    of each group and ``first`` the index of its first row. A lexicographic sort: far faster
    than ``np.unique(a, axis=0)`` on large meshes.
    """
    a = np.asarray(a)
    n = len(a)
    if n == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0, np.int64)
    a = a.reshape(n, -1)
    order = np.lexsort(a.T[::-1])  # stable: equal rows keep their order
    s = a[order]
    start = np.ones(n, dtype=bool)
    start[1:] = np.any(s[1:] != s[:-1], axis=1)
    group_sorted = np.cumsum(start) - 1
    inverse = np.empty(n, dtype=np.int64)
    inverse[order] = group_sorted
    return inverse, np.bincount(group_sorted), order[start]


def _unique_rows(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unique rows in order of first appearance, their first indices and the inverse map."""
    inverse, _, first = _group_rows(a)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return np.asarray(a)[first[order]], first[order], rank[inverse]


def _check_duplicates(raw: np.ndarray, tags: np.ndarray | None, t: np.ndarray,
                      t_inv: np.ndarray, ncorner: int, source: str, face_type: str,
                      merged: int) -> None:
    """Raise for cells with the same nodes, except Gmsh 2.2's repeats of one element.

    Gmsh 2.2 writes an element once per physical group it belongs to: identical rows whose
    ``gmsh:physical`` tags differ are that, and are merged. Any other two cells with the same
    corner nodes (the same row twice in one group or without tags, or the nodes in another
    order) are duplicates: the mesh covers that area twice.
    """
    after = f" (after merging {merged} coincident nodes)" if merged else ""
    key = t_inv[:, None] if tags is None else np.column_stack([t_inv, tags])
    group, count, _ = _group_rows(key)
    if np.any(count > 1):
        first = np.flatnonzero(group == group[np.flatnonzero(count[group] > 1)[0]])[:2]
        raise MeshFormatError(
            f"{source}: {int(np.sum(count - 1))} duplicate {face_type} cells{after}: the same "
            f"nodes listed twice (first: cells {first[0]} and {first[1]}, nodes "
            f"{', '.join(map(str, raw[first[0]]))})"
            + (", in the same physical group" if tags is not None else "")
            + "; remove the copies (two meshes of the same surface?)")
    inv_set, count, _ = _group_rows(np.sort(t[:, :ncorner], axis=1))
    if np.any(count > 1):
        rows = np.flatnonzero(count[inv_set] > 1)
        same = rows[inv_set[rows] == inv_set[rows[0]]][:2]
        raise MeshFormatError(
            f"{source}: {int(np.sum(count[count > 1] - 1))} duplicate {face_type} cells{after}: "
            f"the same corner nodes in another order (first: cells "
            f"{', '.join(str(int(np.flatnonzero(t_inv == r)[0])) for r in same)}); the mesh "
            "covers their area twice")


def _check_size(p: np.ndarray, source: str, stacklevel: int) -> None:
    """Warn if the mesh is larger than :data:`LARGE_MESH_SIZE` (100 m): a mesh in mm?"""
    extent = np.ptp(p, axis=0)
    if float(np.max(extent)) > LARGE_MESH_SIZE:
        warnings.warn(
            f"{source}: the mesh is {extent[0]:.4g} m x {extent[1]:.4g} m (bounding box), larger "
            f"than {LARGE_MESH_SIZE:g} m: is the mesh in mm? Coordinates must be in metres "
            "(from mm: mesh = mesh.scale(1e-3))", MeshWarning, stacklevel=stacklevel)


def _convert(m: meshio.Mesh, source: str, stacklevel: int = 3) -> skfem.Mesh:
    """The checked scikit-fem mesh; warnings point ``stacklevel`` frames up (3: the caller of
    the public function that called this one)."""
    if not isinstance(m, meshio.Mesh):
        raise TypeError(f"{source} must be a meshio.Mesh, got {type(m).__name__}")
    what = _describe(m)
    face_type = _face_type(m, source, what)
    ncorner = _FACE_TYPES[face_type]

    # concatenate the blocks, keep the corners of the edges
    blocks = {"face": [i for i, b in enumerate(m.cells) if b.type == face_type],
              "edge": [i for i, b in enumerate(m.cells) if b.type.startswith("line")]}
    offsets = {}
    for kind, ids in blocks.items():
        sizes = [len(m.cells[i].data) for i in ids]
        offsets[kind] = dict(zip(ids, np.cumsum([0] + sizes)[:-1], strict=True))
    raw = np.concatenate([m.cells[i].data for i in blocks["face"]]).astype(np.int64)
    tags = m.cell_data.get("gmsh:physical")
    if tags is not None and len(tags) == len(m.cells):
        tags = np.concatenate([np.asarray(tags[i]).ravel() for i in blocks["face"]])
        tags = tags.astype(np.int64) if len(tags) == len(raw) else None
    else:
        tags = None
    edges = np.zeros((0, 2), dtype=np.int64)
    if blocks["edge"]:
        edges = np.concatenate([m.cells[i].data[:, :2] for i in blocks["edge"]])
    edges = edges.astype(np.int64)

    # planar coordinates of the points in use; merge coincident points
    if raw.min() < 0 or raw.max() >= len(m.points):
        raise MeshFormatError(f"{source}: the cells refer to points that do not exist (indices "
                              f"{raw.min()} to {raw.max()}, {len(m.points)} points); {what}")
    used = np.unique(raw)
    xy = np.zeros((len(m.points), 2))
    xy[used] = _check_planar(np.asarray(m.points, dtype=float)[used], source, what)
    rep, merged, tol = _merge_nodes(xy, used, raw[:, :ncorner])
    if merged:
        warnings.warn(
            f"{source}: merged {merged} coincident nodes (closer than {tol:.3g} m, 1e-8 of the "
            "shortest cell edge): cells met at these points without sharing a node -- an "
            "internal crack that would disconnect the pressure field. Merge them in the mesh "
            "generator (Gmsh: Coherence) to silence this; a slit meant to stay closed needs "
            "a finite width", MeshWarning, stacklevel=stacklevel)
        raw = rep[raw]
        if len(edges):
            ok = (edges >= 0) & (edges < len(m.points))
            edges = np.where(ok, rep[np.where(ok, edges, 0)], edges)

    # Gmsh 2.2 repeats of an element are merged; real duplicates are an error
    t, keep, t_inv = _unique_rows(raw)
    _check_duplicates(raw, tags, t, t_inv, ncorner, source, face_type, merged)
    edges, _, e_inv = _unique_rows(np.sort(edges, axis=1))

    # renumber: corner vertices first, then the higher-order nodes; drop unused points
    corners = np.unique(t[:, :ncorner])
    nodes = np.concatenate([corners, np.setdiff1d(np.unique(t), corners)])
    new = np.full(len(m.points), -1, dtype=np.int64)
    new[nodes] = np.arange(len(nodes))
    t = new[t]
    edges = np.where((edges >= 0) & (edges < len(m.points)),
                     new[np.clip(edges, 0, len(m.points) - 1)], -1)
    p = xy[nodes]
    _check_areas(p, t[:, :ncorner], source, face_type)  # all from coordinate differences
    _check_overlaps(p, t[:, :ncorner], source, face_type, tol, stacklevel + 1)
    _check_size(p, source, stacklevel + 1)
    on_mesh = np.all((edges >= 0) & (edges < len(corners)), axis=1)
    edge_new = np.cumsum(on_mesh) - 1  # index among the edges kept (those on the mesh)

    # a clean meshio.Mesh for scikit-fem: one 2-D block first, then one "line" block
    cells = [(face_type, t)]
    cell_data = {  # scikit-fem's own encoding of names (Mesh.save), one int per 2-D cell
        k: [np.concatenate([v[i] for i in blocks["face"]])[keep]]
        for k, v in m.cell_data.items() if k.startswith("skfem:")}
    if np.any(on_mesh):
        cells.append(("line", edges[on_mesh]))
        for v in cell_data.values():
            v.append(np.zeros(np.count_nonzero(on_mesh), dtype=v[0].dtype))
    cell_sets, expected = {}, {}
    for name, by_kind in _named_sets(m, face_type).items():
        idx = {kind: np.unique(np.concatenate([
            (t_inv if kind == "face" else e_inv)[offsets[kind][i] + j] for i, j in parts]))
            for kind, parts in by_kind.items()}
        members = [idx.get("face", np.zeros(0, dtype=np.int64))]
        if "edge" in idx:
            expected[name] = len(idx["edge"])
            members.append(edge_new[idx["edge"][on_mesh[idx["edge"]]]])
        elif len(cells) > 1:
            members.append(np.zeros(0, dtype=np.int64))
        cell_sets[name] = members[: len(cells)]
    mesh = _skfem_from_meshio(meshio.Mesh(p, cells, cell_data=cell_data, cell_sets=cell_sets))
    for name, n in expected.items():
        found = len((mesh.boundaries or {}).get(name, ()))
        if found != n:
            raise MeshFormatError(
                f"{source}: {n - found} of the {n} edges of boundary {name!r} are not edges of "
                f"the {face_type} cells (non-conforming, or from another mesh); {what}")
    return mesh


def from_meshio(m: meshio.Mesh, boundaries: Iterable[str] | None = None) -> skfem.Mesh:
    """Convert a 2-D :class:`meshio.Mesh` to a scikit-fem mesh with named boundaries.

    Parameters
    ----------
    m
        Mesh with one 2-D cell type: ``triangle`` -> :class:`skfem.MeshTri1`, ``quad`` ->
        :class:`skfem.MeshQuad1`, ``triangle6`` -> :class:`skfem.MeshTri2`, ``quad9`` ->
        :class:`skfem.MeshQuad2`; points (m) with 2 coordinates or 3 with z = const.
        Named edge sets (Gmsh physical curves, meshio cell sets of ``line``/``line3`` cells,
        scikit-fem's ``skfem:b:`` cell data) become ``mesh.boundaries``; named 2-D cell sets
        become ``mesh.subdomains``.  Unnamed Gmsh physical groups are named by their tag.
    boundaries
        Names that must be present, see :func:`require_boundaries`.

    Returns
    -------
    skfem.Mesh
        The mesh in the x-y plane, points used by no cell removed, coincident nodes merged.

    Raises
    ------
    MeshFormatError
        Empty, volume, mixed-type, tilted or curved mesh, degenerate or non-convex cells,
        duplicate or overlapping cells, a non-conforming mesh (a node on another cell's edge),
        or named edges which are not edges of the mesh; the message lists the cell types and
        groups, or the cells concerned.
    BoundaryNotFoundError
        A name in ``boundaries`` is missing.

    Warns
    -----
    MeshWarning
        (a :class:`UserWarning`) when nodes closer than 1e-8 of the shortest cell edge were
        merged (an internal crack: the cells met there without sharing nodes), when the mesh
        has several disconnected parts, and when it is larger than 100 m (in mm?).
    """
    return require_boundaries(_convert(m, "meshio.Mesh"), boundaries or ())


def _formats_for(path: Path, file_format: str | None) -> list[str]:
    """The meshio formats meshio tries for ``path`` (as its reader deduces them)."""
    if file_format is not None:
        return [file_format]
    out, ext = [], ""
    for suffix in reversed(path.suffixes):
        ext = (suffix + ext).lower()
        out += meshio.extension_to_filetypes.get(ext, [])
    return out


def _read_xdmf_series(path: str) -> meshio.Mesh:
    """The mesh of an XDMF time series (as :mod:`skfem_narrowgap.io.export` writes them:
    XML data, which meshio's series reader reads without h5py)."""
    from meshio.xdmf import TimeSeriesReader

    with TimeSeriesReader(path) as reader:
        points, cells = reader.read_points_cells()
    return meshio.Mesh(points, cells)


def _h5py_import_error(exc: BaseException | None) -> ImportError | None:
    """The failed import of h5py in ``exc`` or its chain of causes, else None."""
    seen = 0
    while exc is not None and seen < 10:
        if isinstance(exc, ImportError) and (exc.name == "h5py" or "h5py" in str(exc)):
            return exc
        exc, seen = exc.__cause__ or exc.__context__, seen + 1
    return None


def _read_error(path: str, formats: list[str], exc: BaseException,
                printed: str) -> MeshFormatError:
    tried = " or ".join(formats)
    if _h5py_import_error(exc) is not None:
        return MeshFormatError(
            f"meshio cannot read {path} as {tried}: meshio's XDMF reader needs h5py (even for "
            "XML data), and h5py is not installed -- it is no dependency of skfem-narrowgap: "
            "pip install h5py, or save the mesh as .vtu or .msh (this package's own .xdmf "
            "output, a time series with XML data, is read without h5py)")
    lines = [ln.strip() for ln in printed.splitlines()
             if ln.strip() and not ln.strip().startswith("Error: Couldn't read")]
    if isinstance(exc, SystemExit):
        reason = "; ".join(lines) or "no reader accepted the file"
    else:
        reason = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
        if lines:
            reason += " (meshio: " + "; ".join(lines) + ")"
    return MeshFormatError(
        f"meshio cannot read {path} as {tried}: {reason}; the file is truncated, damaged or "
        "in another format (give file_format=...)")


def load_mesh(path: str | PathLike, boundaries: Iterable[str] | None = None,
              file_format: str | None = None) -> skfem.Mesh:
    """Read a 2-D gap mesh from any file meshio reads (Gmsh .msh 2.2/4.1, .vtk, .vtu, ...).

    Parameters
    ----------
    path
        The mesh file; coordinates in m.
    boundaries
        Names that must be present (e.g. ``["left", "right"]``), see :func:`require_boundaries`.
    file_format
        meshio format name, if the file suffix does not tell it.

    Returns
    -------
    skfem.Mesh
        See :func:`from_meshio`. For an ``.xdmf`` time series (as
        :func:`skfem_narrowgap.io.export.write_series` writes them) the mesh of the series.

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    MeshFormatError
        meshio cannot read the file (empty, truncated, garbage, another format than its suffix
        says: the message names the file and the formats tried; meshio's own reader would end
        the Python process with ``sys.exit(1)`` there), a plain ``.xdmf`` file needs h5py and
        it is not installed, or the mesh is no 2-D gap domain (see :func:`from_meshio`).
    BoundaryNotFoundError
        A name in ``boundaries`` is missing.

    Warns
    -----
    MeshWarning
        See :func:`from_meshio`; the message names the file.

    Notes
    -----
    meshio's XDMF reader imports h5py for every XDMF file, even one with XML data, and reads
    no time series; h5py is not a dependency of this package. A time series with XML data
    (this package's own ``.xdmf`` output) is read with meshio's series reader instead, which
    needs no h5py; any other XDMF file needs ``pip install h5py``.
    """
    path = str(path)
    if not Path(path).exists():
        raise FileNotFoundError(f"mesh file not found: {path}")
    if Path(path).is_dir():
        raise MeshFormatError(f"{path} is a directory, not a mesh file")
    if file_format is None and path.lower().endswith(".msh"):
        file_format = "gmsh"  # else meshio tries ANSYS first and prints its failure
    formats = _formats_for(Path(path), file_format)
    if not formats:
        known = ", ".join(sorted(meshio.extension_to_filetypes))
        raise MeshFormatError(f"meshio cannot read {path}: the suffix does not tell the format "
                              f"(known suffixes: {known}); give file_format=...")
    if Path(path).stat().st_size == 0:
        raise MeshFormatError(f"meshio cannot read {path} as {' or '.join(formats)}: the file "
                              "is empty (0 bytes)")
    out, err = io.StringIO(), io.StringIO()
    try:  # meshio prints its reasons and calls sys.exit(1) when no reader succeeds
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            m = meshio.read(path, file_format=file_format)
    except (Exception, SystemExit) as exc:
        printed = out.getvalue() + err.getvalue()
        if "xdmf" not in formats:
            raise _read_error(path, formats, exc, printed) from exc
        try:
            m = _read_xdmf_series(path)
        except Exception as series_exc:  # a series with HDF5 data needs h5py as well
            cause = _h5py_import_error(series_exc) or exc
            raise _read_error(path, formats, cause, printed) from cause
    else:
        printed = err.getvalue()
        if printed.strip():  # meshio's warnings for a file it did read: pass them on
            print(printed, end="", file=sys.stderr)
    return require_boundaries(_convert(m, path), boundaries or ())


def require_boundaries(mesh: skfem.Mesh, names: str | Iterable[str]) -> skfem.Mesh:
    """Return ``mesh`` unchanged if it has a boundary for each of ``names``.

    Parameters
    ----------
    mesh
        The gap mesh.
    names
        One boundary name or several.

    Raises
    ------
    BoundaryNotFoundError
        A name is missing, or its boundary has no facets; the message lists the available
        boundary and subdomain names.
    """
    names = [names] if isinstance(names, str) else list(names)
    available = mesh.boundaries or {}
    missing = [n for n in names if len(available.get(n, ())) == 0]
    if missing:
        raise BoundaryNotFoundError(
            f"the mesh has no boundary named {', '.join(map(repr, missing))}; "
            + _available(mesh))
    return mesh


def union_boundary(mesh: skfem.Mesh, names: Iterable[str], new_name: str) -> skfem.Mesh:
    """Return a copy of ``mesh`` with the boundary ``new_name``, the union of ``names``.

    Parameters
    ----------
    mesh
        The gap mesh; it is not changed.
    names
        Existing boundary names, e.g. ``["left", "right"]`` for a panel open at two edges.
    new_name
        Name of the combined boundary (facet indices, sorted, without orientation); it must
        not exist yet.

    Raises
    ------
    BoundaryNotFoundError
        A name in ``names`` is missing.
    ValueError
        ``new_name`` exists already, or ``names`` is empty.
    """
    if not isinstance(new_name, str) or not new_name:
        raise ValueError(f"new_name must be a non-empty string, got {new_name!r}")
    if new_name in (mesh.boundaries or {}):
        raise ValueError(f"new_name: the mesh already has a boundary {new_name!r}; "
                         + _available(mesh))
    names = [names] if isinstance(names, str) else list(names)
    if not names:
        raise ValueError("names must list at least one boundary name, got []")
    require_boundaries(mesh, names)
    facets = np.unique(np.concatenate([np.asarray(mesh.boundaries[n]) for n in names]))
    return mesh.with_boundaries({new_name: facets.astype(np.int32)})


def _check_count(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer number of elements, got {value!r}")
    if value < 1:
        raise ValueError(f"{name} must be >= 1 (valid range: 1, 2, ...), got {value!r}")
    return int(value)


def rectangle_mesh(lx: float, ly: float, nx: int, ny: int, kind: str = "quad",
                   center: tuple[float, float] = (0.0, 0.0)) -> skfem.Mesh:
    """Structured mesh of a rectangular panel of half-lengths ``lx``, ``ly`` (m).

    Parameters
    ----------
    lx, ly
        Half-lengths (m) of the panel in x and y, > 0: the panel covers
        x in [cx - lx, cx + lx], y in [cy - ly, cy + ly].
    nx, ny
        Number of element columns and rows, integers >= 1.
    kind
        ``"quad"``: ``nx ny`` quadrilaterals (:class:`skfem.MeshQuad1`); ``"tri"``:
        ``2 nx ny`` triangles (:class:`skfem.MeshTri1`).
    center
        Centre (cx, cy) of the panel (m).

    Returns
    -------
    skfem.Mesh
        With boundaries ``"left"`` (x = cx - lx), ``"right"`` (x = cx + lx), ``"bottom"``
        (y = cy - ly), ``"top"`` (y = cy + ly), ``"perimeter"`` (all four) and the subdomain
        ``"gap"`` (all elements).
    """
    check_positive("lx", lx, "m")
    check_positive("ly", ly, "m")
    nx, ny = _check_count("nx", nx), _check_count("ny", ny)
    types = {"quad": skfem.MeshQuad1, "tri": skfem.MeshTri1}
    if kind not in types:
        raise ValueError(f"kind must be one of {', '.join(map(repr, types))}, got {kind!r}")
    if np.shape(center) != (2,):
        raise ValueError(f"center must be a pair (cx, cy) in m, got {center!r}")
    cx, cy = (float(c) for c in check_finite("center", np.asarray(center, dtype=float)))
    x = cx + np.linspace(-lx, lx, nx + 1)
    y = cy + np.linspace(-ly, ly, ny + 1)
    mesh = types[kind].init_tensor(x, y)
    tol = 1e-6 * min(lx / nx, ly / ny)
    edges = {"left": (0, x[0]), "right": (0, x[-1]), "bottom": (1, y[0]), "top": (1, y[-1])}
    mesh = mesh.with_boundaries({
        name: (lambda X, d=d, c=c: np.abs(X[d] - c) < tol) for name, (d, c) in edges.items()})
    return mesh.with_boundaries({"perimeter": mesh.boundary_facets()}).with_subdomains(
        {"gap": np.arange(mesh.nelements, dtype=np.int32)})


def _one(w):
    return np.ones_like(w.x[0])


def mesh_area(mesh: skfem.Mesh, subdomain: str | None = None) -> float:
    """Area (m^2) of the mesh, or of its subdomain ``subdomain`` (else SubdomainNotFoundError)."""
    elements = None
    if subdomain is not None:
        if subdomain not in (mesh.subdomains or {}):
            raise SubdomainNotFoundError(f"the mesh has no subdomain named {subdomain!r}; "
                           + _available(mesh))
        elements = mesh.subdomains[subdomain]
    basis = skfem.CellBasis(mesh, mesh.elem(), elements=elements)
    return float(skfem.Functional(_one).assemble(basis))


def boundary_length(mesh: skfem.Mesh, name: str) -> float:
    """Length (m) of the named boundary ``name``."""
    require_boundaries(mesh, [name])
    basis = skfem.FacetBasis(mesh, mesh.elem(), facets=np.asarray(mesh.boundaries[name]))
    return float(skfem.Functional(_one).assemble(basis))


def _bounding_box(mesh, name: str) -> np.ndarray:
    if not isinstance(mesh, skfem.Mesh):
        raise TypeError(f"{name} must be a skfem.Mesh, got {type(mesh).__name__}")
    return np.ptp(np.asarray(mesh.p, dtype=float)[:2], axis=1)


def check_mesh_scales(plate_mesh: skfem.Mesh, gap_mesh: skfem.Mesh,
                      factor: float = MESH_SCALE_FACTOR, stacklevel: int = 1) -> float:
    """Warn if the plate and gap meshes differ in size by more than ``factor`` (one in mm?).

    Parameters
    ----------
    plate_mesh, gap_mesh
        The two meshes (coordinates in m).
    factor
        Largest accepted ratio of the bounding-box diagonals, > 1 (default 10).
    stacklevel
        Where the warning points, counted from the caller: 1 (default) the line calling this
        function, 2 its caller (e.g. the user's line constructing a coupled panel).

    Returns
    -------
    float
        The ratio of the larger to the smaller bounding-box diagonal, >= 1.

    Warns
    -----
    MeshWarning
        (a :class:`UserWarning`) naming both sizes when the ratio exceeds ``factor``.
    """
    check_positive("factor", factor)
    if not factor > 1:
        raise ValueError(f"factor must be > 1 (valid range: (1, inf)), got {factor!r}")
    if isinstance(stacklevel, bool) or not isinstance(stacklevel, int) or stacklevel < 1:
        raise ValueError(f"stacklevel must be an integer >= 1, got {stacklevel!r}")
    plate, gap = _bounding_box(plate_mesh, "plate_mesh"), _bounding_box(gap_mesh, "gap_mesh")
    dp, dg = float(np.hypot(*plate)), float(np.hypot(*gap))
    if dp == 0 or dg == 0:
        raise MeshFormatError(f"the {'plate' if dp == 0 else 'gap'} mesh has no extent "
                              f"(bounding box {plate if dp == 0 else gap} m)")
    ratio = max(dp / dg, dg / dp)
    if ratio > factor:
        warnings.warn(
            f"the plate mesh ({plate[0]:.4g} m x {plate[1]:.4g} m) and the gap mesh "
            f"({gap[0]:.4g} m x {gap[1]:.4g} m) differ in size by a factor {ratio:.3g} "
            f"(more than {factor:g}): are both in metres? (one in mm?)", MeshWarning,
            stacklevel=stacklevel + 1)
    return ratio
