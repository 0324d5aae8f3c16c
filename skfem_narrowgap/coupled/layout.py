"""Layout helpers of the coupled systems: the supports' DOFs, slices and placements of
block matrices, and the hash of a mesh's layout (for a panel's fingerprint). Matrices only,
no physics."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["fixed_dofs", "diagonal_block", "embed", "leading_block"]


def fixed_dofs(plate, bcs, name: str) -> np.ndarray:
    """The DOFs of a structure (:class:`~skfem_narrowgap.structures.contract.Structure`)
    that ``bcs`` (its edge conditions, DOF indices or None) eliminates."""
    if bcs is None:
        return np.zeros(0, dtype=int)
    if isinstance(bcs, dict):
        return plate.dofs_for(bcs)
    d = np.asarray(bcs)
    if d.ndim != 1 or (d.size and not np.issubdtype(d.dtype, np.integer)):
        raise TypeError(f"{name} must be a dict of edge conditions or a 1-D array of DOF "
                        f"indices, got {bcs!r}")
    if d.size and (d.min() < 0 or d.max() >= plate.ndofs):
        bad = d[(d < 0) | (d >= plate.ndofs)][0]
        raise ValueError(f"{name}: DOF index {int(bad)} is outside the plate's DOFs (valid "
                         f"range: [0, {plate.ndofs - 1}])")
    return np.unique(d.astype(int))


def diagonal_block(A: sp.spmatrix, start: int, stop: int) -> sp.csr_matrix:
    """Rows and columns ``start:stop`` of the CSR ``A`` whose rows there have entries in
    those columns only (a block of a block-diagonal matrix): the index arrays shifted, the
    entries shared."""
    A = sp.csr_matrix(A)
    a, b = A.indptr[start], A.indptr[stop]
    cols = A.indices[a:b]
    if cols.size and (cols.min() < start or cols.max() >= stop):
        raise ValueError(f"rows {start}:{stop} have entries outside columns {start}:{stop}")
    return sp.csr_matrix((A.data[a:b], cols - start, A.indptr[start:stop + 1] - a),
                         shape=(stop - start, stop - start))


def embed(A: sp.spmatrix, start: int, n: int) -> sp.csr_matrix:
    """The square ``A`` at rows and columns ``start...`` of an (n, n) matrix."""
    c = sp.coo_matrix(A)
    return sp.csr_matrix((c.data, (c.row + start, c.col + start)), shape=(n, n))


def leading_block(A: sp.spmatrix, m: int) -> sp.csr_matrix:
    """The leading ``m x m`` block of a block-diagonal CSR ``A`` (:func:`diagonal_block`)."""
    return diagonal_block(A, 0, m)
