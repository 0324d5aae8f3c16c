"""The scaled LU's pivoting on a coupled operator near its resonances: the solves are
accurate (against a dense solve) and the fill stays that of the symmetric ordering with
diagonal pivots (the reason for :data:`~skfem_narrowgap.solvers.linalg.PIVOT_THRESHOLD`)."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from skfem_narrowgap import GapFE, HoldDowns, PanelStack, Plate, rectangle_mesh
from skfem_narrowgap.paper.flexible_panel import panel_material
from skfem_narrowgap.solvers.linalg import PERMC_SPEC, ScaledLU


def _wing(n: int = 6) -> PanelStack:
    """Three stacked panels 5 mm apart on corner hold-downs (the stowed wing, coarse)."""
    lx, ly = 0.8375, 0.625
    mesh = rectangle_mesh(lx, ly, n, n)
    corners = [(-lx, -ly), (lx, -ly), (lx, ly), (-lx, ly)]
    return PanelStack([Plate(mesh, panel_material()) for _ in range(3)], None,
                      [GapFE(mesh, h0=5e-3) for _ in range(3)],
                      hold_downs=HoldDowns(corners), loss_factor=0.02)


def test_diagonal_pivots_keep_the_fill_and_the_accuracy():
    """At 25 frequencies over 20-2000 Hz (through the wing's resonances): the scaled residual
    of a solve within 1e-11 of the scaled right-hand side, the solution within 1e-8 of
    numpy's dense solve, and the fill within 2 % of the factorization that never leaves the
    diagonal (with the earlier threshold 0.1 it was up to 2.7x on the 12 x 12 wing)."""
    op = _wing().operator
    rng = np.random.default_rng(5)
    for f in np.geomspace(20.0, 2000.0, 25):
        A = op.matrix(2 * np.pi * f).tocsc()
        b = rng.standard_normal(op.n) + 1j * rng.standard_normal(op.n)
        lu = ScaledLU(A)
        x = lu.solve(b)
        d = lu.d  # the equilibration: the units of A's rows differ by many orders
        assert np.linalg.norm(d * (A @ x - b)) <= 1e-11 * np.linalg.norm(d * b)
        dense = np.linalg.solve(A.toarray(), b)
        assert np.linalg.norm(x - dense) <= 1e-8 * np.linalg.norm(dense)
        scaled = sp.csc_matrix(sp.diags(d) @ A @ sp.diags(d))
        diagonal = splu(scaled, permc_spec=PERMC_SPEC, diag_pivot_thresh=0.0,
                        options={"SymmetricMode": True})
        assert lu.fill <= 1.02 * (diagonal.L.nnz + diagonal.U.nnz)
