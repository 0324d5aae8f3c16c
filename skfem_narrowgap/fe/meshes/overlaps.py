"""Overlap checks of a gap mesh: cells stacked or folded over each other, boundary edges that
cross (overlapping cells, or a non-conforming mesh: a hanging node, an internal crack meshed
differently on its two sides) and parts lying on one another raise
:class:`~skfem_narrowgap.fe.meshes.MeshFormatError`; several disconnected parts warn
(:class:`~skfem_narrowgap.fe.meshes.MeshWarning`).

:func:`~skfem_narrowgap.fe.meshes.read.load_mesh` and
:func:`~skfem_narrowgap.fe.meshes.read.from_meshio` run :func:`check_overlaps` after the checks
of :mod:`~skfem_narrowgap.fe.meshes.checks`. Coordinates in m.
"""

from __future__ import annotations

import warnings

import numpy as np

from .checks import MeshWarning, cell_geometry, points_text
from .errors import MeshFormatError

__all__ = ["check_overlaps"]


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


def check_overlaps(p: np.ndarray, corners: np.ndarray, source: str, face_type: str,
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
    area, _ = cell_geometry(p, corners)
    oriented = np.where((area < 0)[:, None], corners[:, ::-1], corners)
    key, inv, counts, cell, direction = _edge_table(oriented)
    _check_stacked(p, key, inv, counts, cell, source, face_type)  # test 1
    i, j = _shared_pairs(inv, counts)
    _check_folded(p, key, inv, cell, direction, i, j, source, face_type)  # test 2
    _check_boundary_crossings(p, oriented, inv, counts, cell, source, tol)  # test 3
    _check_parts(p, corners, oriented, cell[i], cell[j], source, tol, stacklevel + 1)  # test 4


def _check_stacked(p: np.ndarray, key: np.ndarray, inv: np.ndarray, counts: np.ndarray,
                   cell: np.ndarray, source: str, face_type: str) -> None:
    """Test 1 of :func:`check_overlaps`: raise for an edge shared by more than two cells."""
    multi = np.flatnonzero(counts > 2)
    if len(multi):
        e = multi[0]
        cells = cell[inv == e]
        raise MeshFormatError(
            f"{source}: overlapping cells: {len(multi)} edges are shared by more than two "
            f"{face_type} cells (first: the edge {points_text(p[key[e]])} m of cells "
            f"{', '.join(map(str, cells))}); remove the cells lying on top of others")


def _shared_pairs(inv: np.ndarray, counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cell edges ``(i, j)`` (indices into the edge table) of each edge of two cells."""
    order = np.argsort(inv, kind="stable")
    shared = np.flatnonzero(counts[inv[order]] == 2)[::2]  # first of each pair, in `order`
    return order[shared], order[shared + 1]


def _check_folded(p: np.ndarray, key: np.ndarray, inv: np.ndarray, cell: np.ndarray,
                  direction: np.ndarray, i: np.ndarray, j: np.ndarray, source: str,
                  face_type: str) -> None:
    """Test 2 of :func:`check_overlaps`: raise for two cells on the same side of their common
    edge (the cells oriented counter-clockwise run through it in the same direction)."""
    same = direction[i] == direction[j]
    if np.any(same):
        k = np.flatnonzero(same)[0]
        raise MeshFormatError(
            f"{source}: overlapping cells: {np.count_nonzero(same)} pairs of {face_type} cells "
            f"lie on the same side of their common edge, folded over each other (first: cells "
            f"{cell[i[k]]} and {cell[j[k]]} at the edge {points_text(p[key[inv[i[k]]]])} m)")


def _check_boundary_crossings(p: np.ndarray, oriented: np.ndarray, inv: np.ndarray,
                              counts: np.ndarray, cell: np.ndarray, source: str,
                              tol: float) -> None:
    """Test 3 of :func:`check_overlaps`: raise for boundary edges (used by one cell) which
    cross or touch other than at a common node; candidates from a k-d tree of the midpoints."""
    from scipy.spatial import cKDTree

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
            f"{points_text(p[[ba[e], bb[e]]])} m of cell {cell[b_idx[e]]} and the edge "
            f"{points_text(p[[ba[f], bb[f]]])} m of cell {cell[b_idx[f]]}); cells overlap, or "
            "a node lies on another cell's edge without being its node (a hanging node, or "
            "an internal crack meshed differently on its two sides): the two sides would "
            "not be connected")


def _check_parts(p: np.ndarray, corners: np.ndarray, oriented: np.ndarray, ci: np.ndarray,
                 cj: np.ndarray, source: str, tol: float, stacklevel: int) -> None:
    """Test 4 of :func:`check_overlaps`: the parts of the mesh (cells connected through the
    shared edges ``ci``-``cj``); raise if one lies on another, else warn if there are several,
    pointing ``stacklevel`` frames up."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(corners)
    graph = coo_matrix((np.ones(len(ci)), (ci, cj)), shape=(n, n))
    nparts, label = connected_components(graph, directed=False)
    if nparts == 1:
        return
    sizes = np.bincount(label)
    first_cell = np.full(nparts, n, dtype=np.int64)
    np.minimum.at(first_cell, label, np.arange(n))
    _check_part_on_part(p, corners, oriented, label, first_cell, source, tol)
    listing = ", ".join(f"{k}" for k in sizes[:10]) + (", ..." if nparts > 10 else "")
    warnings.warn(
        f"{source}: the mesh has {nparts} disconnected parts (no edge in common; cells per "
        f"part: {listing}): the gap pressure of each part is solved separately -- a part "
        "with no open edge, or parts meant to be joined by unmerged nodes or a "
        "non-conforming interface, give wrong loads", MeshWarning, stacklevel=stacklevel)


def _check_part_on_part(p: np.ndarray, corners: np.ndarray, oriented: np.ndarray,
                        label: np.ndarray, first_cell: np.ndarray, source: str,
                        tol: float) -> None:
    """Raise if the centre of the first cell ``first_cell[q]`` of a part q (cells labelled
    ``label``) lies in a cell of another part; point location by a k-d tree of the centres."""
    from scipy.spatial import cKDTree

    nparts = len(first_cell)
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
                f"{points_text(x[[k]])} m) lies on cell {cand[k]} of part "
                f"{label[cand[k]] + 1}")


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
