"""The memory- and time-saving parts of the reduced coupled solvers (coupled/reduction.py,
coupled/gap_reduction.py), against plain references.

References: a sparse LU solve of the gap matrix at every omega (for the Krylov air load of a
gap above ``DENSE_GAP_LIMIT`` DOFs); slicing the assembled matrices (for the panel's plate
blocks, from which the vacuum modes of the reduction are computed). SI units, exp(i omega t).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from skfem_narrowgap import CoupledPanel, GapFE, Plate, PlateMaterial, rectangle_mesh
from skfem_narrowgap.coupled.gap_reduction import DENSE_GAP_LIMIT, KRYLOV_TOL
from skfem_narrowgap.coupled.reduction import VacuumReduction
from skfem_narrowgap.fe.plates.vacuum import free_vacuum_modes

MATERIAL = PlateMaterial.isotropic(E=70e9, nu=0.3, thickness=2e-3, density=2700.0)


def test_panel_blocks_are_the_plate_matrices_on_its_free_dofs():
    mesh = rectangle_mesh(0.5, 0.4, 4, 4)
    plate = Plate(mesh, MATERIAL)
    plate.add_spring((0.5, 0.4), 1e3)
    plate.add_point_mass((0.0, 0.0), 0.2)
    panel = CoupledPanel(plate, {"left": "clamped"}, GapFE(mesh, h0=4e-3))
    f = panel.free[0]
    assert (panel.plate_block("K", 0) != plate.stiffness()[f][:, f]).nnz == 0
    assert (panel.plate_block("M", 0) != plate.mass()[f][:, f]).nnz == 0
    assert (panel.mass_matrix != plate.mass()[f][:, f]).nnz == 0


def test_krylov_air_load_converges_to_the_direct_solution():
    """A gap above DENSE_GAP_LIMIT pressure DOFs: Z from the block Krylov reduction at
    omegas of a search contour (damping ratios 0 to 0.9) against ``Q^T G^-1 Q`` from a
    sparse LU of G at each omega, and the mode's pressure against ``G^-1 Q v``."""
    mesh = rectangle_mesh(0.5, 0.4, 20, 20)
    panel = CoupledPanel(Plate(mesh, MATERIAL), {"left": "clamped", "right": "clamped"},
                         GapFE(mesh, h0=3e-3, open=("perimeter",)))
    block = panel.gap_block
    assert block.S.shape[0] > DENSE_GAP_LIMIT
    red = VacuumReduction(panel, 12)
    w = 2 * np.pi * 40.0 * np.exp(1j * np.linspace(-0.05, 1.1, 9))  # rad/s
    Z = red.batch(w)  # T_r: Lambda - omega^2 I - Z
    v = np.linspace(1.0, 2.0, red.m)
    for k, om in enumerate(w):
        G = sp.csc_matrix(block.matrix(om))
        Y = splu(G).solve(red.Q.astype(complex))
        Z_ref = np.diag(red.lam - om**2) - red.Q.T @ Y
        assert np.linalg.norm(Z[k] - Z_ref) <= 1e3 * KRYLOV_TOL * np.linalg.norm(red.Q.T @ Y)
        x = red.start_vector(om, v)
        P_ref = Y @ v
        x_ref = np.concatenate([red.phi @ v, P_ref])
        x_ref /= np.linalg.norm(x_ref)
        assert np.linalg.norm(x - x_ref) <= 1e-7


@pytest.mark.parametrize("n_modes, sigma, match", [
    (0, -1.0, r"n_modes must be an integer in \[1, "),
    (10_000, -1.0, r"n_modes must be an integer in \[1, "),
    (2.0, -1.0, r"n_modes must be an integer"),
    (2, 0.0, r"sigma must be < 0 \(rad/s\)\^2, got 0.0"),
])
def test_free_vacuum_modes_bad_input(n_modes, sigma, match):
    mesh = rectangle_mesh(0.5, 0.4, 3, 3)
    panel = CoupledPanel(Plate(mesh, MATERIAL), {"left": "clamped"}, GapFE(mesh, h0=4e-3))
    K, M = panel.plate_block("K", 0), panel.plate_block("M", 0)
    with pytest.raises(ValueError, match=match):
        free_vacuum_modes(K, M, n_modes, sigma)
