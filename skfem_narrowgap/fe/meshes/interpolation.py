"""Values of a finite element field at points, on straight and curved meshes, and the coupling
of a field on one mesh to the quadrature points of another.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import skfem
from skfem.mesh.mesh_2d_2 import Mesh2D2

__all__ = ["same_mesh", "probes", "values_in_cells", "quadrature_coupling"]


def same_mesh(a: skfem.Mesh, b: skfem.Mesh) -> bool:
    return a is b or (type(a) is type(b) and a.p.shape == b.p.shape and a.t.shape == b.t.shape
                      and np.array_equal(a.p, b.p) and np.array_equal(a.t, b.t))


def probes(basis: skfem.CellBasis, pts: np.ndarray) -> sp.csr_matrix:
    """``basis.probes(pts)`` (values at points, shape (n_points, N)), also on quadratic meshes.

    scikit-fem has no element finder on MeshTri2/MeshQuad2: the cell is found on the
    straight-sided mesh of the same vertices, the point mapped back through the curved cell.
    Points between a curved edge and its chord are outside the straight-sided mesh.
    """
    mesh = basis.mesh
    if not isinstance(mesh, Mesh2D2):
        return basis.probes(pts).tocsr()
    if np.asarray(basis.basis[0][0]).ndim != 2:
        raise ValueError(f"basis: {type(basis.elem).__name__} is not a scalar element; the "
                         "wall displacement w and the gap pressure are scalar fields")
    linear = (skfem.MeshTri1 if isinstance(mesh, skfem.MeshTri1) else skfem.MeshQuad1)
    cells = linear(mesh.p, mesh.t).element_finder()(*pts)
    return values_in_cells(basis, cells, pts)


def values_in_cells(basis: skfem.CellBasis, cells: np.ndarray, pts: np.ndarray
                    ) -> sp.csr_matrix:
    """The basis functions' values at the points ``pts`` (2, k) known to lie in ``cells``:
    shape (k, basis.N), the point mapped back through its (possibly curved) cell."""
    X = basis.mapping.invF(pts[:, :, np.newaxis], tind=cells)
    phis = np.array([np.asarray(basis.elem.gbasis(basis.mapping, X, k, tind=cells)[0])
                     for k in range(basis.Nbfun)]).ravel()
    rows = np.tile(np.arange(pts.shape[1]), basis.Nbfun)
    cols = basis.element_dofs[:, cells].ravel()
    return sp.coo_matrix((phis, (rows, cols)), shape=(pts.shape[1], basis.N)).tocsr()


def quadrature_coupling(b: skfem.CellBasis, basis: skfem.CellBasis) -> sp.csr_matrix:
    """``int v_i w_j dA`` over the cells of ``b`` (test functions v of ``b``), with ``w_j``
    the functions of ``basis`` (another mesh covering ``b``'s) evaluated by point probes at
    ``b``'s quadrature points; shape (b.N, basis.N)."""
    nel, nqp = b.dx.shape
    pts = np.asarray(b.global_coordinates()).reshape(2, -1)
    try:
        Phi = probes(basis, pts)
    except ValueError as exc:
        raise ValueError("the displacement mesh must cover the gap mesh: a quadrature "
                         f"point of the gap lies outside it ({exc})") from exc
    rows = np.arange(nel * nqp).reshape(nel, nqp)
    V = sp.coo_matrix(
        (np.concatenate([np.asarray(b.basis[i][0]).ravel() for i in range(b.Nbfun)]),
         (np.concatenate([rows.ravel()] * b.Nbfun),
          np.concatenate([np.repeat(b.element_dofs[i], nqp) for i in range(b.Nbfun)]))),
        shape=(nel * nqp, b.N)).tocsr()
    return (V.T @ sp.diags(b.dx.ravel()) @ Phi).tocsr()
