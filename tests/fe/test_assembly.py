"""The memory- and time-saving parts of the fast solvers, against plain references.

References: scikit-fem's own assembly on one full basis (for the chunked assembly and the
quadrature values of a plate); a sparse LU solve of the gap matrix at every omega (for the
Krylov air load of a gap above ``DENSE_GAP_LIMIT`` DOFs); slicing the assembled matrices
(for the panel's plate blocks). SI units, exp(i omega t).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import splu
from skfem import Basis, ElementQuad1, ElementQuadBFS, ElementTriMorley, MeshTri, asm

from skfem_narrowgap import CoupledPanel, GapFE, Plate, PlateMaterial, rectangle_mesh
from skfem_narrowgap.coupled.gap_reduction import DENSE_GAP_LIMIT, KRYLOV_TOL
from skfem_narrowgap.coupled.reduction import VacuumReduction
from skfem_narrowgap.fe import forms
from skfem_narrowgap.fe.assembly import assemble_bilinear, assemble_with_values
from skfem_narrowgap.fe.forms import plate_bending, plate_mass, wall_load
from skfem_narrowgap.fe.plates.vacuum import free_vacuum_modes

MATERIAL = PlateMaterial.isotropic(E=70e9, nu=0.3, thickness=2e-3, density=2700.0)


def _rel(A, B) -> float:
    return float(abs(A - B).max() / abs(B).max())


@pytest.mark.parametrize("element, mesh", [
    (ElementQuadBFS(), rectangle_mesh(0.5, 0.4, 6, 5)),
    (ElementTriMorley(), MeshTri.init_symmetric().refined(2)),
])
def test_chunked_assembly_equals_one_basis(element, mesh):
    """Matrices over chunks of 7 cells (several chunks, one partial) and the quadrature
    values equal scikit-fem's assembly on one basis of the whole mesh."""
    full = Basis(mesh, type(element)(), intorder=6)
    forms_ = [plate_bending(MATERIAL.D), plate_mass(MATERIAL.mass_per_area)]
    (K, M), qv = assemble_with_values(forms_, mesh, type(element)(), full.quadrature, size=7)
    assert _rel(K, asm(forms_[0], full)) <= 1e-13
    assert _rel(M, asm(forms_[1], full)) <= 1e-13
    assert _rel(assemble_bilinear(forms_[1], mesh, type(element)(), full.quadrature, size=7),
                asm(forms_[1], full)) <= 1e-13
    x = np.asarray(full.global_coordinates())
    q = 2.0 + x[0] * x[1] + 1j * x[0]
    ref = asm(wall_load, full, W=np.ascontiguousarray(q.real)) \
        + 1j * asm(wall_load, full, W=np.ascontiguousarray(q.imag))
    assert np.max(np.abs(qv.load(q) - ref)) <= 1e-13 * np.max(np.abs(ref))


def test_plate_coupling_from_its_values_equals_the_full_basis():
    """The coupling a panel builds from the plate's quadrature values (no full basis) is the
    one of the plate's full basis, on the shared mesh."""
    mesh = rectangle_mesh(0.5, 0.4, 6, 5)
    plate = Plate(mesh, MATERIAL)
    gap = GapFE(mesh, h0=4e-3)
    light = gap.coupling_matrix(plate.quadrature_values)
    ref = asm(forms.wall_coupling, plate.basis, plate.basis.with_element(ElementQuad1()))
    assert _rel(light, ref) <= 1e-14
    assert _rel(plate.area_matrix(), asm(plate_mass(1.0), plate.basis)) <= 1e-14
    own = plate.assemble(forms.wall_coupling, test_element=ElementQuad1())
    assert _rel(own, ref) <= 1e-14  # a user's form, chunk by chunk, on the plate's quadrature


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
