"""The matrices of a finite element gap: assembled once where the physics allows, per frequency
where it does not (a varying gap with the viscothermal model).

K = int grad P . grad v dA, M = int P v dA, R = sum over lengthened edges of int P v ds / dl,
the rigid-body load vectors int (1, x, y) v dA; for a varying gap h0(x, y) the h0-weighted
versions (inviscid: h0 B = h0; Reynolds: h0 B ~ h0^3; n constant except in the viscothermal
model). Lengths in m; forms in :mod:`skfem_narrowgap.fe.forms`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import skfem
from skfem import asm

from ...physics.gas import Gas
from ...physics.narrow_gap import Model
from .. import forms
from .edges import VEIJOLA, edge_elongation
from .width import gap_width_at

__all__ = ["GapMatrices", "edge_bases", "assemble_fixed", "assemble_varying", "acoustic_modes"]


def edge_bases(basis: skfem.CellBasis, mesh: skfem.Mesh, end_correction: dict, h0,
               gas: Gas) -> list[tuple]:
    """``(FacetBasis, h0, dl)`` of each lengthened edge; for a varying gap (``h0`` not None)
    h0 and dl at the edge's quadrature points (m), else ``(fb, None, dl)``."""
    edges = []
    for n, dl in end_correction.items():
        fb = basis.boundary(np.asarray(mesh.boundaries[n]))
        if h0 is None:
            edges.append((fb, None, dl))
            continue
        h = gap_width_at(h0, fb)
        edges.append((fb, h, edge_elongation(h, gas) if dl == VEIJOLA else np.full_like(h, dl)))
    return edges


@dataclass(frozen=True)
class GapMatrices:
    """The frequency-independent matrices of a gap (N x N); ``stiffness`` / ``mass`` are the
    fixed factors of A(omega) (None where they must be assembled per frequency)."""

    K: sp.csr_matrix
    M: sp.csr_matrix
    R: sp.csr_matrix | None
    rigid_load_vectors: np.ndarray
    stiffness: sp.csr_matrix | None
    mass: sp.csr_matrix | None


def assemble_fixed(basis: skfem.CellBasis, edges: list[tuple], model: Model,
                   h0_cells: np.ndarray | None, rarefaction=None) -> GapMatrices:
    """Assemble once: K, M, R (uniform gap, ``h0_cells`` None) or the h0-weighted matrices of
    the models where h0 factors out of B or n (``h0_cells``: h0 at the quadrature points;
    with wall slip the Reynolds B depends on Kn = l / h0 and does not factor out)."""
    K = asm(forms.gap_stiffness, basis)
    M = asm(forms.gap_mass, basis)
    x = np.asarray(basis.global_coordinates())
    rigid = np.column_stack(
        [asm(forms.wall_load, basis, W=w) for w in (np.ones_like(x[0]), x[0], x[1])])
    if h0_cells is None:
        R = sp.csr_matrix((basis.N, basis.N))
        for fb, _, dl in edges:
            R = R + asm(forms.edge_mass, fb) / dl
        R = R.tocsr()
        return GapMatrices(K, M, R, rigid, (K + R).tocsr(), M)
    power = {Model.INVISCID: 1, Model.REYNOLDS: None if rarefaction else 3}.get(model)
    stiffness = None
    if power is not None:  # h0 B = (scalar of omega) * h0^power
        S = asm(forms.weighted_stiffness, basis, c=h0_cells**power)
        for fb, hf, dl in edges:
            S = S + asm(forms.weighted_mass, fb, c=hf**power / dl)
        stiffness = S.tocsr()
    mass = None
    if model is not Model.VISCOTHERMAL:  # n independent of h0
        mass = asm(forms.weighted_mass, basis, c=h0_cells)
    return GapMatrices(K, M, None, rigid, stiffness, mass)


def assemble_varying(om: complex, basis: skfem.CellBasis, edges: list[tuple],
                     h0_cells: np.ndarray, gas: Gas, model: Model, *, stiffness: bool,
                     mass: bool, rarefaction=None
                     ) -> tuple[sp.spmatrix | None, sp.spmatrix | None]:
    """The parts of A(omega) of a varying gap that must be assembled at ``om`` (rad/s):
    the stiffness (with its edges) and/or the mass, complex; None for a part not asked."""
    flux, edge, compress = (forms.variable_gap_stiffness(om, gas, model, rarefaction),
                            forms.variable_gap_edge(om, gas, model, rarefaction),
                            forms.variable_gap_mass(om, gas, model, rarefaction))
    stiff = mass_m = None
    if stiffness:
        stiff = asm(flux, basis, h0=h0_cells)
        for fb, hf, dl in edges:
            stiff = stiff + asm(edge, fb, h0=hf, dl=dl)
    if mass:
        mass_m = asm(compress, basis, h0=h0_cells)
    return stiff, mass_m


def acoustic_modes(S: sp.spmatrix, T: sp.spmatrix) -> tuple[np.ndarray, np.ndarray]:
    """All eigenpairs of ``S phi = lambda T phi`` (dense, O(N^3)): eigenvalues (1/m^2,
    ascending) and T-orthonormal eigenvectors (columns)."""
    from scipy.linalg import eigh

    return eigh(S.toarray(), T.toarray())
