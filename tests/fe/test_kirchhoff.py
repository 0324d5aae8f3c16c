"""The Kirchhoff plate (fe/plates/: Plate, its material, vacuum modes): convergence to exact
and literature values."""

import numpy as np
import pytest
from skfem import ElementQuadBFS, ElementTriArgyris, ElementTriMorley, MeshQuad, MeshTri

from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.fe.plates.material import PlateMaterial
from skfem_narrowgap.fe.plates.vacuum import vacuum_modes
from skfem_narrowgap.reference.levy import levy_ss_free_frequencies

E, NU, T, RHO = 70e9, 0.3, 2e-3, 2700.0
LX, LY = 0.5, 0.375  # half lengths (m): plate [-LX, LX] x [-LY, LY]
ALUMINIUM = PlateMaterial.isotropic(E, NU, T, RHO)
D_ALU = E * T**3 / (12 * (1 - NU**2))
ALL_SS = dict.fromkeys(("left", "right", "bottom", "top"), "simply_supported")
SS_FREE = {"left": "simply_supported", "right": "simply_supported"}
ELEMENTS = {  # element: (mesh kind, n per side, asymptotic eigenvalue-error rate)
    ElementQuadBFS: ("quad", (4, 8, 16), 4.0),
    ElementTriMorley: ("tri", (8, 16, 32), 2.0),
    ElementTriArgyris: ("tri", (2, 4, 8), 8.0),
}


def rectangle(kind, n, lx=LX, ly=LY):
    """n x n cells on [-lx, lx] x [-ly, ly] with boundaries left, right, bottom, top."""
    mesh_type = MeshQuad if kind == "quad" else MeshTri
    mesh = mesh_type.init_tensor(np.linspace(-lx, lx, n + 1), np.linspace(-ly, ly, n + 1))
    return mesh.with_boundaries({
        "left": lambda x: np.isclose(x[0], -lx),
        "right": lambda x: np.isclose(x[0], lx),
        "bottom": lambda x: np.isclose(x[1], -ly),
        "top": lambda x: np.isclose(x[1], ly),
    })


def navier(Lx, Ly, D11, D22, D12, D66, mu, n_modes):
    """Exact all-simply-supported frequencies (Hz) of an orthotropic plate."""
    k = np.arange(1, 12)
    m, n = np.meshgrid(k / Lx, k / Ly)
    omega2 = np.pi**4 * (D11 * m**4 + 2 * (D12 + 2 * D66) * m**2 * n**2 + D22 * n**4) / mu
    return np.sort(np.sqrt(omega2.ravel()))[:n_modes] / (2 * np.pi)


def rate(ns, errors):
    """Slope of log(error) against log(h), h = 1/n."""
    return np.polyfit(np.log(1.0 / np.asarray(ns)), np.log(errors), 1)[0]


# --- material ---------------------------------------------------------------------------


def test_isotropic_material():
    D = ALUMINIUM.D
    assert D[0, 0] == pytest.approx(D_ALU) and D[1, 1] == pytest.approx(D_ALU)
    assert D[0, 1] == pytest.approx(NU * D_ALU)
    assert D[2, 2] == pytest.approx(0.5 * (1 - NU) * D_ALU)
    cells = PlateMaterial.isotropic(E, NU, T, RHO, nonstructural_mass=0.8)
    assert cells.mass_per_area == pytest.approx(RHO * T + 0.8)


def test_orthotropic_moduli_reduce_to_isotropic():
    mat = PlateMaterial.orthotropic_from_moduli(E, E, NU, E / (2 * (1 + NU)), T, RHO)
    np.testing.assert_allclose(mat.D, ALUMINIUM.D, rtol=1e-14)
    assert mat.mass_per_area == pytest.approx(RHO * T)


# --- FE convergence -----------------------------------------------------------------------


def _convergence(element, bcs, exact, n_modes=4):
    kind, ns, _ = ELEMENTS[element]
    errors = []
    for n in ns:
        f, _ = vacuum_modes(Plate(rectangle(kind, n), ALUMINIUM, element), bcs, n_modes)
        errors.append(np.abs(f / exact - 1))
    return ns, np.array(errors)


@pytest.mark.parametrize("element", ELEMENTS)
def test_all_simply_supported_converges_to_navier(element):
    exact = navier(2 * LX, 2 * LY, D_ALU, D_ALU, NU * D_ALU, 0.5 * (1 - NU) * D_ALU,
                   RHO * T, 4)
    ns, errors = _convergence(element, ALL_SS, exact)
    expected = ELEMENTS[element][2]
    assert rate(ns, errors[:, 0]) == pytest.approx(expected, abs=0.5)
    assert errors[-1].max() < {ElementTriMorley: 0.02}.get(element, 2e-4)


@pytest.mark.parametrize("element", ELEMENTS)
def test_ss_free_converges_to_levy(element):
    exact, _ = levy_ss_free_frequencies(2 * LX, 2 * LY, E, NU, T, RHO, 4)
    ns, errors = _convergence(element, SS_FREE, exact)
    expected = ELEMENTS[element][2]
    for k in range(4):  # higher modes may still be pre-asymptotic
        assert rate(ns, errors[:, k]) > 0.8 * expected
    assert rate(ns, errors[:, 0]) == pytest.approx(expected, abs=0.5)
    assert errors[-1].max() < {ElementTriMorley: 0.01}.get(element, 2e-5)


def test_orthotropic_all_simply_supported_navier():
    mat = PlateMaterial.orthotropic(D11=40.0, D22=9.0, D12=2.5, D66=4.0, mass_per_area=3.1)
    f, _ = vacuum_modes(Plate(rectangle("quad", 16), mat), ALL_SS, 8)
    exact = navier(2 * LX, 2 * LY, 40.0, 9.0, 2.5, 4.0, 3.1, 8)
    np.testing.assert_allclose(f, exact, rtol=2e-4)


@pytest.mark.parametrize("element, kind, n, tol", [
    (ElementQuadBFS, "quad", 16, 2e-5), (ElementTriArgyris, "tri", 8, 1e-5),
    (ElementTriMorley, "tri", 32, 1.5e-2),
])
def test_clamped_square_leissa(element, kind, n, tol):
    # Leissa: lambda^2 = omega a^2 sqrt(rho t / D) = 35.99 for a clamped square (35.9852)
    plate = Plate(rectangle(kind, n, 0.5, 0.5), ALUMINIUM, element)
    f, _ = vacuum_modes(plate, dict.fromkeys(("left", "right", "bottom", "top"), "clamped"), 1)
    lam = 2 * np.pi * f[0] * np.sqrt(RHO * T / D_ALU)
    assert lam == pytest.approx(35.9852, rel=tol)
    assert element is ElementTriMorley or round(lam, 2) == 35.99


def test_clamped_circle_morley_unstructured():
    # clamped circular plate, radius 1: lambda = (3.19622)^2 = 10.2158; O(h^2) for Morley
    errors = []
    for refs in (3, 4, 5):
        mesh = MeshTri.init_circle(refs)
        mesh = mesh.with_boundaries({"rim": mesh.boundary_facets()})
        f, _ = vacuum_modes(Plate(mesh, ALUMINIUM), {"rim": "clamped"}, 1)
        errors.append(abs(2 * np.pi * f[0] * np.sqrt(RHO * T / D_ALU) / 10.21582 - 1))
    assert rate([8, 16, 32], errors) == pytest.approx(2.0, abs=0.2)
    assert errors[-1] < 5e-3


# --- modes, probes, masses, springs ---------------------------------------------------------


@pytest.mark.parametrize("element", ELEMENTS)
def test_modes_mass_normalised_and_probes_match_exact_shape(element):
    kind = ELEMENTS[element][0]
    n = {ElementTriArgyris: 4, ElementTriMorley: 32}.get(element, 16)
    plate = Plate(rectangle(kind, n), ALUMINIUM, element)
    fixed = plate.dofs_for(ALL_SS)
    _, modes = vacuum_modes(plate, fixed, 3)
    np.testing.assert_allclose(modes.T @ plate.mass() @ modes, np.eye(3), atol=1e-10)
    assert np.all(modes[fixed] == 0.0)
    rng = np.random.default_rng(1)
    x = rng.uniform([-LX, -LY], [LX, LY], size=(20, 2)).T
    exact = np.sin(np.pi * (x[0] + LX) / (2 * LX)) * np.sin(np.pi * (x[1] + LY) / (2 * LY))
    exact *= np.sqrt(4 / (RHO * T * 4 * LX * LY))  # mass normalised
    phi = modes[:, 0] * np.sign(plate.probes(x) @ modes[:, 0] @ exact)  # fix the sign
    tol = 5e-3 if element is ElementTriMorley else 1e-4
    np.testing.assert_allclose(plate.probes(x) @ phi, exact, atol=tol * exact.max())
    vx, vy = plate.mesh.p  # w_dofs: the value of w at each vertex
    at_vertices = np.cos(np.pi * vx / (2 * LX)) * np.cos(np.pi * vy / (2 * LY))
    np.testing.assert_allclose(phi[plate.w_dofs], np.sqrt(1 / (RHO * T * LX * LY)) * at_vertices,
                               atol=tol * exact.max())


def test_free_plate_has_three_rigid_modes():
    f, _ = vacuum_modes(Plate(rectangle("quad", 4), ALUMINIUM), {}, 4)
    assert np.all(f[:3] < 1e-3 * f[3])
    K = Plate(rectangle("quad", 4), ALUMINIUM).stiffness()
    assert abs(K - K.T).max() < 1e-12 * abs(K).max()


def _square_ss_modes(plate, n_modes=3):
    return vacuum_modes(plate, ALL_SS, n_modes)[0] ** 2  # proportional to omega^2


def test_point_mass_first_order_shift_and_node_lines():
    # centre mass m: d(omega^2)/omega^2 = -m phi(0)^2 / M_gen = -4 m / (mu A) for mode (1, 1);
    # modes (1, 2) and (2, 1) have a node line through the centre: unchanged
    plate = Plate(rectangle("quad", 16, 0.5, 0.5), ALUMINIUM)
    bare = _square_ss_modes(plate)
    eps = 1e-4
    plate.add_point_mass((1e-3, -2e-3), eps * RHO * T)  # snapped to the centre vertex
    loaded = _square_ss_modes(plate)
    assert loaded[0] / bare[0] - 1 == pytest.approx(-4 * eps, rel=2e-3)
    np.testing.assert_allclose(loaded[1:], bare[1:], rtol=1e-9)
    heavy = Plate(rectangle("quad", 16, 0.5, 0.5), ALUMINIUM)
    heavy.add_point_mass((0.0, 0.0), 0.5 * RHO * T)
    rayleigh = bare[0] / (1 + 4 * 0.5)  # one-mode Rayleigh quotient: an upper bound
    assert 0.9 * rayleigh < _square_ss_modes(heavy)[0] < rayleigh


def test_spring_first_order_shift_and_point_support_limit():
    plate = Plate(rectangle("quad", 16, 0.5, 0.5), ALUMINIUM)
    bare = _square_ss_modes(plate)
    omega2 = (2 * np.pi) ** 2 * bare[0]
    k = 1e-4 * omega2 * RHO * T / 4  # d(omega^2) = k phi(0)^2 / M_gen = 1e-4 omega^2
    vertex = plate.add_spring((0.0, 0.0), k)
    assert np.allclose(plate.mesh.p[:, vertex], 0.0)
    stiff = _square_ss_modes(plate)
    assert stiff[0] / bare[0] - 1 == pytest.approx(1e-4, rel=2e-3)
    np.testing.assert_allclose(stiff[1:], bare[1:], rtol=1e-9)
    rigid = Plate(rectangle("quad", 16, 0.5, 0.5), ALUMINIUM)
    rigid.add_spring((0.0, 0.0), 1e6 * omega2 * RHO * T)
    supported = Plate(rectangle("quad", 16, 0.5, 0.5), ALUMINIUM)
    fixed = supported.dofs_for(ALL_SS, point_supports=[(0.0, 0.0)])
    f_supported = vacuum_modes(supported, fixed, 1)[0] ** 2
    assert _square_ss_modes(rigid)[0] == pytest.approx(f_supported[0], rel=1e-5)
    assert f_supported[0] > 2 * bare[0]


# --- bad input --------------------------------------------------------------------------------


@pytest.mark.parametrize("kwargs, name", [
    ({"E": -1.0}, "E"), ({"nu": 0.5}, "nu"), ({"thickness": 0.0}, "thickness"),
    ({"density": np.nan}, "density"), ({"nonstructural_mass": -0.1}, "nonstructural_mass"),
])
def test_isotropic_bad_input(kwargs, name):
    args = {"E": E, "nu": NU, "thickness": T, "density": RHO} | kwargs
    with pytest.raises(ValueError, match=name):
        PlateMaterial.isotropic(**args)


def test_orthotropic_bad_input():
    with pytest.raises(ValueError, match="D12"):
        PlateMaterial.orthotropic(1.0, 1.0, 1.5, 0.3, 1.0)
    with pytest.raises(ValueError, match="D66"):
        PlateMaterial.orthotropic(1.0, 1.0, 0.3, 0.0, 1.0)
    with pytest.raises(ValueError, match="mass_per_area"):
        PlateMaterial.orthotropic(1.0, 1.0, 0.3, 0.3, -1.0)
    with pytest.raises(ValueError, match="nu12"):
        PlateMaterial.orthotropic_from_moduli(1e9, 4e9, 0.6, 1e8, T, RHO)


def test_plate_bad_input():
    plate = Plate(rectangle("quad", 2), ALUMINIUM)
    with pytest.raises(ValueError, match=r"unknown boundary 'west'.*\['bottom', 'left'"):
        plate.dofs_for({"west": "clamped"})
    with pytest.raises(ValueError, match="simply_supported"):
        plate.dofs_for({"left": "pinned"})
    with pytest.raises(ValueError, match="mass"):
        plate.add_point_mass((0.0, 0.0), -1.0)
    with pytest.raises(ValueError, match="stiffness"):
        plate.add_spring((0.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="xy"):
        plate.add_spring((0.0, 0.0, 0.0), 1.0)
    with pytest.raises(ValueError, match="n_modes"):
        vacuum_modes(plate, ALL_SS, 1000)
    with pytest.raises(ValueError, match="ElementTriMorley"):
        Plate(rectangle("quad", 2), ALUMINIUM, ElementTriMorley)
    with pytest.raises(ValueError, match="axis-parallel"):
        Plate(MeshQuad(np.array([[0.0, 1.0, 1.2, 0.2], [0.0, 0.1, 1.1, 1.0]]),
                       np.array([[0], [1], [2], [3]])), ALUMINIUM)
    oblique = MeshTri.init_circle(1)
    oblique = oblique.with_boundaries({"rim": oblique.boundary_facets()})
    with pytest.raises(ValueError, match="oblique"):
        Plate(oblique, ALUMINIUM, ElementTriArgyris).dofs_for({"rim": "simply_supported"})


def test_the_repr_says_mesh_element_size_mass_and_material():
    mesh = MeshQuad.init_tensor(np.linspace(-LX, LX, 5), np.linspace(-LY, LY, 3))
    plate = Plate(mesh, ALUMINIUM)
    mass = 2 * LX * 2 * LY * RHO * T
    assert repr(plate) == (
        f"Plate(MeshQuad1, 8 cells, ElementQuadBFS, {plate.ndofs} DOFs, 1 x 0.75 m, area = "
        f"0.75 m^2, mass = {mass:.4g} kg, PlateMaterial(D11 = {D_ALU:.5g}, D22 = {D_ALU:.5g}, "
        f"D12 = {NU * D_ALU:.5g}, D66 = {(1 - NU) / 2 * D_ALU:.5g} N m, mass_per_area = "
        f"{RHO * T:.5g} kg/m^2, thickness = 0.002 m))")
    plate.add_point_mass((0.0, 0.0), 0.25)
    assert f"mass = {mass + 0.25:.4g} kg" in repr(plate) and repr(plate).endswith(
        ", 1 point mass)")
