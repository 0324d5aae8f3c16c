"""A planar boundary of a 3-D mesh as a 2-D mesh of the gap plane, and the trace of a field
on it by DOF location: what turns the face of a solid into a
:class:`~skfem_narrowgap.fe.face.Face`. Coordinates in m; the face must lie in a plane
z = const (the gap plane)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import skfem
from scipy.spatial import cKDTree
from skfem import MeshHex1, MeshQuad1, MeshTet1, MeshTri1

__all__ = ["FACE_MESH_TYPES", "PLANAR_TOLERANCE", "planar_face_mesh", "with_side_edges",
           "trace_by_location"]

#: the 2-D mesh type of a 3-D mesh type's boundary facets
FACE_MESH_TYPES = {MeshHex1: MeshQuad1, MeshTet1: MeshTri1}
#: how far (relative to its size) a face's vertices may lie off the plane z = const
PLANAR_TOLERANCE = 1e-9


def planar_face_mesh(mesh: skfem.Mesh, face: str) -> tuple[skfem.Mesh, np.ndarray, float]:
    """The 2-D mesh (x, y) of boundary ``face``, the solid's vertex of each of its vertices
    and the face's z (m); a ValueError unless the face lies in a plane z = const."""
    names = sorted(mesh.boundaries or {})
    if not isinstance(face, str) or face not in names:
        raise ValueError(f"face must name a boundary of the mesh (the face on the gap); got "
                         f"{face!r}, the mesh has boundaries {names}")
    facets = mesh.facets[:, mesh.boundaries[face]]
    if facets.shape[1] == 0:
        raise ValueError(f"boundary {face!r} has no facets")
    nodes = np.unique(facets)
    p = mesh.p[:, nodes]
    size = float(np.linalg.norm(p.max(axis=1) - p.min(axis=1)))
    spread = float(np.ptp(p[2]))
    if spread > PLANAR_TOLERANCE * size:
        q = p - p.mean(axis=1, keepdims=True)
        _, s, vt = np.linalg.svd(q.T, full_matrices=False)
        normal, off = vt[2], float(np.max(np.abs(q.T @ vt[2])))
        if off <= PLANAR_TOLERANCE * size:
            raise ValueError(
                f"boundary {face!r} is planar but not normal to z: its normal is "
                f"({normal[0]:.3g}, {normal[1]:.3g}, {normal[2]:.3g}); the gap plane is "
                "z = const (rotate the mesh so that the face on the gap is horizontal)")
        raise ValueError(
            f"boundary {face!r} must be a plane z = const (the gap plane): its vertices lie "
            f"up to {off:.3g} m off their best-fitting plane and their z spans "
            f"[{p[2].min():.6g}, {p[2].max():.6g}] m over a face {size:.3g} m across "
            f"(tolerance {PLANAR_TOLERANCE:g} of the size)")
    index = np.full(mesh.nvertices, -1)
    index[nodes] = np.arange(nodes.size)
    t = index[facets]
    xy = p[:2]
    centre = xy[:, t].mean(axis=1)  # (2, cells)
    angle = np.arctan2(xy[1, t] - centre[1], xy[0, t] - centre[0])
    t = np.take_along_axis(t, np.argsort(angle, axis=0), axis=0)  # counter-clockwise
    face_mesh = FACE_MESH_TYPES[type(mesh)](np.ascontiguousarray(xy), t)
    return with_side_edges(face_mesh, mesh, nodes, face), nodes, float(p[2].mean())


def with_side_edges(face_mesh: skfem.Mesh, mesh: skfem.Mesh, nodes: np.ndarray,
                face: str) -> skfem.Mesh:
    """``face_mesh`` with its boundary ``"perimeter"`` and, for every other boundary of the
    solid, the face's edges that lie on it under that name (a gap's open edges)."""
    edges = face_mesh.boundary_facets()
    pairs = np.sort(nodes[face_mesh.facets[:, edges]], axis=0)
    bounds = {"perimeter": edges}
    for name, facets in (mesh.boundaries or {}).items():
        if name == face:
            continue
        verts = mesh.facets[:, facets]
        k = verts.shape[0]
        held = {tuple(sorted((int(a), int(b))))
                for i in range(k) for a, b in zip(verts[i], verts[(i + 1) % k], strict=True)}
        on = np.array([(int(a), int(b)) in held for a, b in pairs.T], dtype=bool)
        if on.any():
            bounds[name] = edges[on]
    return face_mesh.with_boundaries(bounds)


def trace_by_location(face_basis: skfem.CellBasis, locations: np.ndarray, dofs: np.ndarray,
                      ndofs: int, face: str) -> sp.csr_matrix:
    """The trace (face DOFs x solid DOFs): the solid's ``u_z`` DOF (``dofs``, at points
    ``locations``, (3, n), m) at each face DOF's point."""
    where = face_basis.doflocs
    size = float(np.linalg.norm(np.ptp(where, axis=1)))
    dist, k = cKDTree(locations[:2].T).query(where.T)
    if where.shape[1] != dofs.size or dist.max() > 1e-9 * size \
            or np.unique(k).size != k.size:
        raise RuntimeError(f"the DOFs of the face {face!r} do not match the solid's u_z DOFs "
                           f"on it ({where.shape[1]} against {dofs.size}, largest distance "
                           f"{dist.max():.3g} m)")
    n = where.shape[1]
    return sp.csr_matrix((np.ones(n), (np.arange(n), dofs[k])), shape=(n, ndofs))
