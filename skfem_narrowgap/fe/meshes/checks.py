"""Validity checks of a gap mesh, cell by cell and node by node: plane coordinates, one usable
2-D cell type, nonzero areas and convex quadrilaterals, coincident nodes (merged, with a
warning), duplicate cells, a mesh too large to be in metres; and the comparison of the sizes
of a plate mesh and a gap mesh (:func:`~skfem_narrowgap.fe.meshes.checks.check_mesh_scales`).

:func:`~skfem_narrowgap.fe.meshes.read.load_mesh` and
:func:`~skfem_narrowgap.fe.meshes.read.from_meshio` run these checks; overlapping cells and
disconnected parts are checked in :mod:`~skfem_narrowgap.fe.meshes.overlaps`. Coordinates in m.
"""

from __future__ import annotations

import warnings

import meshio
import numpy as np
import skfem

from ..._checks import check_positive
from .errors import PUBLIC_MODULE, MeshFormatError

# check_mesh_scales and MeshWarning are documented in skfem_narrowgap.fe.meshes.read (its __all__)
__all__ = [
    "FACE_TYPES",
    "check_face_type",
    "check_planar",
    "cell_geometry",
    "check_areas",
    "points_text",
    "merge_coincident",
    "unique_rows",
    "check_duplicates",
    "check_size",
]


#: A mesh wider than this (m) is probably not in metres: :func:`load_mesh` and
#: :func:`from_meshio` warn ("is the mesh in mm?").
LARGE_MESH_SIZE = 100.0
#: :func:`check_mesh_scales` warns when two meshes differ in size by more than this factor.
MESH_SCALE_FACTOR = 10.0

#: meshio 2-D cell type -> number of corner nodes (scikit-fem builds MeshTri1, MeshTri2,
#: MeshQuad1, MeshQuad2)
FACE_TYPES = {"triangle": 3, "triangle6": 3, "quad": 4, "quad9": 4}
_VOLUME_PREFIXES = ("tetra", "hexahedron", "wedge", "pyramid")
_SURFACE_PREFIXES = ("triangle", "quad", "polygon")


class MeshWarning(UserWarning):
    """The mesh was repaired (coincident nodes merged) or looks suspicious (several parts,
    larger than 100 m, sizes of two meshes that do not match)."""

    __module__ = PUBLIC_MODULE


def check_planar(points: np.ndarray, source: str, what: str) -> np.ndarray:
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


def check_face_type(m: meshio.Mesh, source: str, what: str) -> str:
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
            f"mesh: {_where_cells_are(m, faces)}. Gmsh leaves triangles where its "
            "recombination cannot pair them, even with Mesh.RecombineAll = 1 (every surface "
            "recombined): add Mesh.SubdivisionAlgorithm = 1 for quadrilaterals only (it "
            "splits every cell into quads, about 4 times as many: double the mesh size to "
            "keep their number; gmsh -setnumber Mesh.SubdivisionAlgorithm 1), or mesh "
            "triangles only (Mesh.RecombineAll = 0 and no Recombine Surface; a plate on an "
            "unstructured outline needs triangles anyway: ElementTriMorley or "
            "ElementTriArgyris); " + what)
    if faces[0] not in FACE_TYPES:
        raise MeshFormatError(f"{source}: cell type {faces[0]!r} is not supported; supported "
                              f"2-D types: {', '.join(FACE_TYPES)}; {what}")
    return faces[0]


def _where_cells_are(m: meshio.Mesh, faces: list[str]) -> str:
    """``"3 triangle cells (Gmsh surface 1) and 3 quad cells (Gmsh surface 1)"``: the count of
    each 2-D cell type and, when the file has them (``gmsh:geometrical``), the Gmsh surfaces
    its cells are in."""
    entities = m.cell_data.get("gmsh:geometrical")
    if entities is not None and len(entities) != len(m.cells):
        entities = None
    parts = []
    for face in faces:
        blocks = [i for i, b in enumerate(m.cells) if b.type == face]
        n = sum(len(m.cells[i].data) for i in blocks)
        text = f"{n} {face} cell{'s' if n != 1 else ''}"
        if entities is not None:
            tags = sorted({int(t) for i in blocks for t in np.asarray(entities[i]).ravel()})
            shown = ", ".join(map(str, tags[:8])) + (", ..." if len(tags) > 8 else "")
            text += f" (Gmsh surface{'s' if len(tags) != 1 else ''} {shown})"
        parts.append(text)
    return " and ".join(parts)


def cell_geometry(p: np.ndarray, corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed areas (m^2) and longest squared edge lengths (m^2) of the cells.

    The coordinates are taken relative to each cell's first corner, so that a mesh far from
    the origin (e.g. at 1e8 m) loses no digits to cancellation.
    """
    c = p[corners] - p[corners[:, :1]]
    area = 0.5 * np.sum(c[:, :, 0] * np.roll(c[:, :, 1], -1, axis=1)
                        - np.roll(c[:, :, 0], -1, axis=1) * c[:, :, 1], axis=1)
    h2 = np.max(np.sum((np.roll(c, -1, axis=1) - c) ** 2, axis=2), axis=1)
    return area, h2


def check_areas(p: np.ndarray, corners: np.ndarray, source: str, face_type: str) -> None:
    """Raise if a cell (corner indices in the rows of ``corners``) has zero area, or if a
    quadrilateral is not convex.

    A cell counts as degenerate when ``|area| <= 1e-12 h^2``, h its longest edge: the test is
    relative to the cell, not to the mesh or to the distance from the origin.
    """
    area, h2 = cell_geometry(p, corners)
    small = ~(np.abs(area) > 1e-12 * h2)  # also NaN
    if np.any(small):
        first = np.flatnonzero(small)[0]
        raise MeshFormatError(
            f"{source}: {np.count_nonzero(small)} of {len(corners)} {face_type} cells have zero "
            f"area (first: cell {first}, corners at "
            f"{points_text(p[corners[first]])} m)")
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
                f"first: cell {first}, corners at {points_text(p[corners[first]])} m): the "
                "bilinear map of such a cell folds over")


def points_text(points: np.ndarray) -> str:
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


def merge_coincident(xy: np.ndarray, used: np.ndarray, raw: np.ndarray, edges: np.ndarray,
                     ncorner: int, source: str, stacklevel: int
                     ) -> tuple[np.ndarray, np.ndarray, int, float]:
    """Merge the coincident nodes of the cells ``raw`` (first ``ncorner`` columns: the corners)
    and of the edges ``edges`` (indices into ``xy``; invalid ones are kept), with a
    :class:`~skfem_narrowgap.fe.meshes.MeshWarning` pointing ``stacklevel`` frames up.

    Returns ``(raw, edges, merged, tol)``: the renumbered cells and edges, the number of points
    merged away and the tolerance (m): 1e-8 of the shortest edge between corners of a cell.
    """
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
            ok = (edges >= 0) & (edges < len(xy))
            edges = np.where(ok, rep[np.where(ok, edges, 0)], edges)
    return raw, edges, merged, tol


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


def unique_rows(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unique rows in order of first appearance, their first indices and the inverse map."""
    inverse, _, first = _group_rows(a)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return np.asarray(a)[first[order]], first[order], rank[inverse]


def check_duplicates(raw: np.ndarray, tags: np.ndarray | None, t: np.ndarray,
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


def check_size(p: np.ndarray, source: str, stacklevel: int) -> None:
    """Warn if the mesh is larger than ``LARGE_MESH_SIZE`` (100 m): a mesh in mm?"""
    extent = np.ptp(p, axis=0)
    if float(np.max(extent)) > LARGE_MESH_SIZE:
        warnings.warn(
            f"{source}: the mesh is {extent[0]:.4g} m x {extent[1]:.4g} m (bounding box), larger "
            f"than {LARGE_MESH_SIZE:g} m: is the mesh in mm? Coordinates must be in metres "
            "(from mm: mesh = mesh.scale(1e-3))", MeshWarning, stacklevel=stacklevel)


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
