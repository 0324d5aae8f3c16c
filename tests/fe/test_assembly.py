"""The memory- and time-saving assembly (fe/assembly.py: chunks of cells, the plate's
quadrature values) against plain references.

References: scikit-fem's own assembly on one full basis (for the chunked assembly and the
quadrature values of a plate). SI units.
"""

from __future__ import annotations

import numpy as np
import pytest
from skfem import Basis, ElementQuad1, ElementQuadBFS, ElementTriMorley, MeshTri, asm

from skfem_narrowgap import GapFE, Plate, PlateMaterial, rectangle_mesh
from skfem_narrowgap.fe import forms
from skfem_narrowgap.fe.assembly import assemble_bilinear, assemble_with_values
from skfem_narrowgap.fe.forms import plate_bending, plate_mass, wall_load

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
