r"""The tensioned membrane (:class:`~skfem_narrowgap.structures.membrane.Membrane`): its vacuum
modes against the exact ones of a disc (Bessel zeros, f_mn = j_mn c / (2 pi a)) and of a
rectangle (f_mn = (c/2) sqrt((m/a)^2 + (n/b)^2)) with their h^2 convergence, the same
matrices as the forms written by hand, over a gap, pickled, and the messages for bad input."""

import pickle

import numpy as np
import pytest
from scipy.special import jn_zeros
from skfem import (
    Basis,
    BilinearForm,
    ElementQuad1,
    ElementTriMorley,
    ElementTriP1,
    ElementTriP2,
    MeshQuad,
    MeshTet,
    MeshTri,
    MeshTri2,
)
from skfem.helpers import dot, grad

from skfem_narrowgap import CoupledPanel, GapFE, Membrane, air, coupled_modes
from skfem_narrowgap.fe.plates.vacuum import free_vacuum_modes

# the drum head of docs/examples/membrane.py: radius (m), tension (N/m), mass per area (kg/m^2)
A, TENSION, MU = 0.15, 3000.0, 0.35
C = np.sqrt(TENSION / MU)  # m/s


def disc(nrefs: int, mesh_type=MeshTri):
    """The disc of radius A (m), refined ``nrefs`` times, its boundary named ``"rim"``."""
    mesh = mesh_type.init_circle(nrefs).scaled(A)
    return mesh.with_boundaries({"rim": mesh.boundary_facets()})


def rectangle(lx: float, ly: float, n: int, mesh_type=MeshQuad):
    """The rectangle [0, lx] x [0, ly] (m), n x n/2 cells (split into triangles for a
    MeshTri), its boundary named ``"rim"``."""
    mesh = mesh_type.init_tensor(np.linspace(0, lx, n + 1), np.linspace(0, ly, n // 2 + 1))
    return mesh.with_boundaries({"rim": mesh.boundary_facets()})


def vacuum_hz(membrane: Membrane, n: int) -> np.ndarray:
    """The n lowest natural frequencies (Hz) with the rim fixed."""
    free = np.setdiff1d(np.arange(membrane.ndofs), membrane.dofs_for({"rim": "w"}))
    lam = free_vacuum_modes(membrane.stiffness()[free][:, free],
                            membrane.mass()[free][:, free], n)[0]
    return np.sqrt(lam) / (2 * np.pi)


def rate(levels, errors) -> np.ndarray:
    """The slopes of log |error| against log (1/h), h halving from one level to the next."""
    return -np.polyfit(np.array(levels) * np.log(2.0), np.log(np.abs(errors)), 1)[0]


# ------------------------------------------------------------------ vacuum modes
def test_disc_against_bessel_zeros_and_h2_rate():
    """f_mn = j_mn sqrt(T/mu) / (2 pi a) for (0,1), (1,1) and (0,2) (the 1st, 2nd and 6th
    modes): P1 on the inscribed polygon converges from above as h^2 (rate 2 +- 0.15) and is
    within 0.2 % on the finest mesh."""
    j = np.array([jn_zeros(0, 1)[0], jn_zeros(1, 1)[0], jn_zeros(0, 2)[1]])
    exact = j * C / (2 * np.pi * A)
    levels = (3, 4, 5)
    errors = np.array([vacuum_hz(Membrane(disc(n), TENSION, MU), 6)[[0, 1, 5]] / exact - 1
                       for n in levels])
    slopes = rate(levels, errors)
    print(f"\nBessel f {exact} Hz\nrelative errors (levels {levels}):\n{errors}\n"
          f"rates {slopes}")
    assert np.all(errors > 0)  # conforming, on a domain inside the disc: upper bounds
    assert np.all(np.abs(slopes - 2.0) < 0.15)
    assert np.all(errors[-1] < 2e-3)


def test_curved_disc_p2_converges_as_h4():
    """The mesh's own element by default: P2 on the isoparametric MeshTri2 disc, rate 4."""
    j01 = jn_zeros(0, 1)[0]
    levels = (2, 3, 4)
    errors = np.array([vacuum_hz(Membrane(disc(n, MeshTri2), TENSION, MU), 1)[0]
                       / (j01 * C / (2 * np.pi * A)) - 1 for n in levels])
    print(f"\nMeshTri2 P2, (0,1): errors {errors}, rate {rate(levels, errors):.3f}")
    assert isinstance(Membrane(disc(1, MeshTri2), TENSION, MU).basis.elem, ElementTriP2)
    assert abs(rate(levels, errors) - 4.0) < 0.3


@pytest.mark.parametrize("mesh_type", [MeshQuad, MeshTri])
def test_rectangle_against_the_double_sine_series(mesh_type):
    """f_mn = (c/2) sqrt((m/a)^2 + (n/b)^2) on an a x b = 0.2 x 0.1 m rectangle, fixed rim:
    the six lowest (m, n) against Q1 quads / P1 triangles, h^2 (rate 2 +- 0.15), within
    0.5 % on the finest mesh (the 2:1 rectangle's (4,1) and (2,2) are one double mode)."""
    a, b = 0.2, 0.1
    mn = [(m, n) for m in range(1, 8) for n in range(1, 4)]
    exact = np.sort([C / 2 * np.hypot(m / a, n / b) for m, n in mn])[:6]
    levels = (4, 5, 6)
    errors = np.array([vacuum_hz(Membrane(rectangle(a, b, 2**n, mesh_type), TENSION, MU), 6)
                       / exact - 1 for n in levels])
    slopes = rate(levels, errors)
    print(f"\n{mesh_type.__name__}: exact {exact} Hz\nerrors\n{errors}\nrates {slopes}")
    assert np.all(np.abs(slopes - 2.0) < 0.15)
    assert np.all(np.abs(errors[-1]) < 5e-3)


def test_square_against_the_double_sine_series():
    """A square (a = b = 0.1 m): the (1,1), the double (1,2)/(2,1) and (2,2) modes of
    (c/2) sqrt((m/a)^2 + (n/b)^2) within 0.3 % (Q1, 64 x 64)."""
    a = 0.1
    mesh = MeshQuad.init_tensor(np.linspace(0, a, 65), np.linspace(0, a, 65))
    mesh = mesh.with_boundaries({"rim": mesh.boundary_facets()})
    exact = C / 2 * np.array([np.hypot(1, 1), np.hypot(1, 2), np.hypot(2, 1),
                              np.hypot(2, 2)]) / a
    f = vacuum_hz(Membrane(mesh, TENSION, MU), 4)
    print(f"\nsquare: FE {f} Hz, exact {exact} Hz, errors {f / exact - 1}")
    assert np.all(np.abs(f / exact - 1) < 3e-3)


# ------------------------------------------------------------------ what it is
def test_same_matrices_as_the_weak_form_written_by_hand():
    """K - omega^2 M is the weak form T int grad w . grad w' dA - omega^2 mu int w w' dA
    (the forms of the user's membrane of docs/examples/membrane.py before the library had
    one), and M = mu times the face's area matrix (the face is the membrane's own field)."""

    @BilinearForm
    def dynamic_stiffness(u, v, w):
        return w.T * dot(grad(u), grad(v)) - w.omega2 * w.mu * u * v

    mesh = disc(3)
    mine = Membrane(mesh, TENSION, MU)
    basis = Basis(mesh, ElementTriP1())
    for omega2 in (0.0, 1.0e6):
        by_hand = dynamic_stiffness.assemble(basis, T=TENSION, mu=MU, omega2=omega2)
        assert abs(mine.stiffness() - omega2 * mine.mass() - by_hand).max() < 1e-12 * TENSION
    assert abs(mine.mass() - MU * mine.face.area_matrix()).max() < 1e-15
    assert np.allclose(mine.rigid_translation(), 1.0)
    assert "T = 3000 N/m" in repr(mine) and mine.wave_speed == pytest.approx(C)


def test_over_a_gap_and_pickled():
    """Coupled to a 2 mm gap with an open rim (coarse disc): the first mode is lowered and
    damped as the example's; a pickled membrane has the same matrices."""
    mesh = disc(2)
    drum = Membrane(mesh, TENSION, MU, ElementTriP1())
    panel = CoupledPanel(drum, {"rim": "w"},
                         GapFE(mesh, ElementTriP1(), h0=2e-3, gas=air(101325.0, 293.15),
                               open=("rim",)))
    modes = coupled_modes(panel, 1)
    print(f"\n{modes.frequency_hz} Hz (vacuum {modes.vacuum_frequency_hz}), "
          f"xi {modes.damping_ratio}")
    assert modes.frequency_hz[0] < 0.5 * modes.vacuum_frequency_hz[0]
    assert 0.01 < modes.damping_ratio[0] < 0.2
    again = pickle.loads(pickle.dumps(drum))
    assert abs(again.stiffness() - drum.stiffness()).max() == 0
    assert again.tension == TENSION and again.basis.N == drum.basis.N


# ------------------------------------------------------------------ messages
@pytest.mark.parametrize("kwargs, error, match", [
    ({"tension": -1.0}, ValueError, r"tension must be a finite number > 0 N/m \(valid range: "
                                    r"\(0, inf\)\), got -1.0"),
    ({"tension": 0.0}, ValueError, r"tension must .* > 0 N/m .*got 0.0"),
    ({"surface_density": np.nan}, ValueError,
     r"surface_density must be a finite number > 0 kg/m\^2 \(valid range: \(0, inf\)\), "
     r"got nan"),
    ({"surface_density": np.inf}, ValueError, r"surface_density .* got inf"),
    ({"tension": True}, TypeError, r"tension must be a real number \(N/m"),
    ({"tension": "3 kN/m"}, TypeError, r"tension must be a real number"),
    ({"element": ElementTriMorley()}, TypeError, r"element must be a scalar H1 element.*"
                                                 r"ElementTriMorley"),
    ({"element": ElementQuad1()}, ValueError, r"ElementQuad1 is for RefQuad cells, the mesh "
                                              r"MeshTri1 has RefTri"),
])
def test_bad_input(kwargs, error, match):
    args = {"mesh": disc(1), "tension": TENSION, "surface_density": MU, **kwargs}
    with pytest.raises(error, match=match):
        Membrane(**args)


def test_a_3d_mesh_is_refused():
    with pytest.raises(ValueError, match=r"mesh must be a 2-D mesh of the gap plane "
                                         r"\(dimension 2, coordinates in m\), got a 3-D "
                                         r"MeshTet1 \(for a 3-D solid use SolidFace\)"):
        Membrane(MeshTet(), TENSION, MU)
    with pytest.raises(TypeError, match="mesh must be a scikit-fem Mesh, got ndarray"):
        Membrane(np.zeros((2, 3)), TENSION, MU)
