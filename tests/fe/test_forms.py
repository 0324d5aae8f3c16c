"""The gap weak forms (skfem_narrowgap.fe.forms): each against a known integral or skfem's own."""

import warnings

import numpy as np
import pytest
from numpy.exceptions import ComplexWarning
from skfem import (
    Basis,
    BilinearForm,
    ElementQuad1,
    ElementQuad2,
    ElementTriP1,
    ElementTriP2,
    asm,
)
from skfem.models.poisson import laplace, mass

from skfem_narrowgap.fe import forms
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.physics.gas import PAPER_AIR
from skfem_narrowgap.physics.narrow_gap import Model, gap_coefficients

pytestmark = pytest.mark.filterwarnings("error::numpy.exceptions.ComplexWarning")

LX, LY = 0.4, 0.3
CASES = [("tri", ElementTriP1), ("tri", ElementTriP2), ("quad", ElementQuad1),
         ("quad", ElementQuad2)]


def _basis(kind, element, n=6):
    return Basis(rectangle_mesh(LX, LY, n, n, kind=kind), element())


@pytest.mark.parametrize("kind,element", CASES)
def test_stiffness_and_mass_are_skfem_laplace_and_mass(kind, element):
    b = _basis(kind, element)
    K, M = asm(forms.gap_stiffness, b), asm(forms.gap_mass, b)
    assert abs(K - asm(laplace, b)).max() < 1e-12
    assert abs(M - asm(mass, b)).max() < 1e-14
    one = np.ones(b.N)
    assert np.isclose(one @ M @ one, 4 * LX * LY, rtol=1e-13)  # area
    assert np.max(np.abs(K @ one)) < 1e-12  # constants are in the kernel
    x = b.doflocs[0]  # K is exact for a linear field: int grad x . grad x = area
    assert np.isclose(x @ K @ x, 4 * LX * LY, rtol=1e-12)


@pytest.mark.parametrize("kind,element", CASES)
def test_edge_mass_integrates_the_edge_length(kind, element):
    b = _basis(kind, element)
    R = asm(forms.edge_mass, b.boundary(b.mesh.boundaries["right"]))
    one = np.ones(b.N)
    assert np.isclose(one @ R @ one, 2 * LY, rtol=1e-13)
    y = b.doflocs[1]  # int_right y^2 ds = 2 ly^3 / 3
    assert np.isclose(y @ R @ y, 2 * LY**3 / 3, rtol=1e-12)


@pytest.mark.parametrize("kind,p_elem,w_elem", [("tri", ElementTriP2, ElementTriP1),
                                                ("quad", ElementQuad2, ElementQuad1),
                                                ("quad", ElementQuad1, ElementQuad2)])
def test_coupling_of_two_bases_on_one_mesh(kind, p_elem, w_elem):
    """C = int W v: shape (pressure.N, displacement.N); exact for a linear W."""
    pb = _basis(kind, p_elem)
    wb = pb.with_element(w_elem())
    C = asm(forms.wall_coupling, wb, pb)
    assert C.shape == (pb.N, wb.N)

    def W(x, y):
        return 1.0 + 2.0 * x - 3.0 * y

    Wdofs = W(*wb.doflocs)
    x = np.asarray(pb.global_coordinates())
    f = asm(forms.wall_load, pb, W=W(x[0], x[1]))
    assert np.allclose(C @ Wdofs, f, rtol=0, atol=1e-14)
    # and against the callable form (complex dtype)
    assert np.allclose(asm(forms.wall_motion_load(W), pb), f, rtol=0, atol=1e-14)


def test_wall_motion_load_keeps_the_imaginary_part():
    b = _basis("tri", ElementTriP1)
    f = asm(forms.wall_motion_load(lambda x, y: (1 + 2j) * (x + LX)), b)
    one = np.ones(b.N)
    # int (x + lx) dA over the rectangle = lx * area
    assert np.isclose(one @ f, (1 + 2j) * LX * 4 * LX * LY, rtol=1e-12)


def test_weighted_forms_with_a_constant_weight():
    b = _basis("quad", ElementQuad2)
    c = np.full(b.dx.shape, 2.5)
    assert abs(asm(forms.weighted_stiffness, b, c=c) - 2.5 * asm(laplace, b)).max() < 1e-12
    assert abs(asm(forms.weighted_mass, b, c=c) - 2.5 * asm(mass, b)).max() < 1e-14


@pytest.mark.parametrize("model", list(Model))
def test_variable_gap_forms_with_a_constant_gap(model):
    """Pointwise B and n with a constant h0 reproduce h0 B K, h0 rho0/(n p0) M, h0 B/dl R."""
    b = _basis("tri", ElementTriP2)
    h0, omega, dl = 2e-3, 2 * np.pi * 40.0, 1.5e-3
    B, n = gap_coefficients(omega, h0, PAPER_AIR, model)
    K, M = asm(laplace, b), asm(mass, b)
    S = asm(forms.variable_gap_stiffness(omega, PAPER_AIR, model), b,
            h0=np.full(b.dx.shape, h0))
    Mm = asm(forms.variable_gap_mass(omega, PAPER_AIR, model), b, h0=np.full(b.dx.shape, h0))
    assert S.dtype == np.complex128 and Mm.dtype == np.complex128
    assert abs(S - h0 * B * K).max() < 1e-12 * abs(h0 * B) * abs(K).max()
    coef = h0 * PAPER_AIR.density / (n * PAPER_AIR.mean_pressure)
    assert abs(Mm - coef * M).max() < 1e-12 * abs(coef) * abs(M).max()
    fb = b.boundary(b.mesh.boundaries["left"])
    E = asm(forms.variable_gap_edge(omega, PAPER_AIR, model), fb,
            h0=np.full(fb.dx.shape, h0), dl=np.full(fb.dx.shape, dl))
    R = asm(forms.edge_mass, fb)
    assert abs(E - h0 * B / dl * R).max() < 1e-12 * abs(h0 * B / dl) * abs(R).max()
    if model is not Model.INVISCID:  # viscous B is complex: the imaginary part survives
        assert abs(S.imag).max() > 1e-3 * abs(S.real).max()


def test_complex_coefficient_in_a_real_form_is_an_error_here():
    """The pitfall the complex forms avoid: a real form drops Im (ComplexWarning -> error)."""
    b = _basis("tri", ElementTriP1, n=2)
    with pytest.raises(ComplexWarning):
        asm(BilinearForm(lambda u, v, _: (1 + 1j) * u * v), b)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        A = asm(BilinearForm(lambda u, v, _: (1 + 1j) * u * v, dtype=np.complex128), b)
    assert np.allclose(A.imag.toarray(), asm(mass, b).toarray())
