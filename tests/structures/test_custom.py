r"""A structure written in scikit-fem (:class:`~skfem_narrowgap.structures.custom.SkfemStructure`)
over a narrow gap: a tensioned membrane against its Bessel modes, a Morley plate written by
hand against :class:`~skfem_narrowgap.fe.plates.kirchhoff.Plate`, the solvers on the membrane
against results derived independently, the example ``docs/examples/membrane.py``, and the messages
for bad input.

The membrane over a gap with an open rim has an exact property used throughout: when the
membrane and the gap pressure share mesh and element and both vanish on the rim, the
coupling matrix is the gap's mass matrix and every discrete vacuum mode (``K phi = lam_h M
phi``) is also a mode of the coupled system, whose complex frequency is the root of the
scalar equation of the example at the discrete eigenvalue ``k^2 = lam_h mu / T``.
"""

import runpy
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.optimize import newton
from scipy.special import jn_zeros
from skfem import (
    Basis,
    BilinearForm,
    ElementTetP1,
    ElementTriMorley,
    ElementTriP1,
    ElementTriP2,
    ElementVector,
    MeshTet,
    MeshTri,
    MeshTri2,
)
from skfem.helpers import dd, ddot, dot, grad, trace

from skfem_narrowgap import (
    CoupledPanel,
    GapFE,
    Plate,
    PlateMaterial,
    PointForce,
    air,
    coupled_modes,
    rectangle_mesh,
)
from skfem_narrowgap.coupled.loads import BaseMotion
from skfem_narrowgap.fe.plates.vacuum import free_vacuum_modes
from skfem_narrowgap.launch import random_vibration
from skfem_narrowgap.launch.spectra import GEVS_COMPONENT_QUALIFICATION
from skfem_narrowgap.physics.narrow_gap import gap_coefficients
from skfem_narrowgap.structures import SkfemStructure, Structure

pytestmark = pytest.mark.filterwarnings("error::numpy.exceptions.ComplexWarning")

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples"

# the drum head of docs/examples/membrane.py: radius (m), tension (N/m), mass per area
# (kg/m^2), gap width (m), air at 1 atm and 20 C
A, TENSION, MU, H0 = 0.15, 3000.0, 0.35, 2e-3
GAS = air(101325.0, 293.15)
J01, J11, J02 = jn_zeros(0, 1)[0], jn_zeros(1, 1)[0], jn_zeros(0, 2)[1]


@BilinearForm
def stretching(u, v, _):
    """T grad u . grad v (N/m)."""
    return TENSION * dot(grad(u), grad(v))


@BilinearForm
def inertia(u, v, _):
    """mu u v (kg/m^2)."""
    return MU * u * v


def disc(nrefs: int, mesh_type=MeshTri):
    """The disc of radius A (m), refined ``nrefs`` times, its boundary named ``"rim"``."""
    mesh = mesh_type.init_circle(nrefs).scaled(A)
    return mesh.with_boundaries({"rim": mesh.boundary_facets()})


def membrane(nrefs: int, element=ElementTriP1, mesh_type=MeshTri) -> SkfemStructure:
    return SkfemStructure(Basis(disc(nrefs, mesh_type), element()), stretching, inertia,
                          name="membrane")


def vacuum_eigenvalues(structure: SkfemStructure, n: int) -> np.ndarray:
    """The n lowest omega^2 (rad/s)^2 with w = 0 on the rim."""
    free = np.setdiff1d(np.arange(structure.ndofs), structure.dofs_for({"rim": "w"}))
    K, M = structure.stiffness()[free][:, free], structure.mass()[free][:, free]
    return free_vacuum_modes(K, M, n)[0]


def dispersion_root(k2: float, omega_start: complex, model: str = "viscothermal") -> complex:
    """The root omega (rad/s) of T k^2 - mu omega^2 - omega^2 rho0 / (h0 (B k^2 - omega^2
    rho0 / (n p0))) = 0 (docs/examples/membrane.py) for the wavenumber squared k2 (1/m^2)."""
    rho, p0 = GAS.density, GAS.mean_pressure

    def residual(om):
        B, n = gap_coefficients(om, H0, GAS, model)
        return TENSION * k2 - MU * om**2 - om**2 * rho / (H0 * (B * k2 - om**2 * rho / (n * p0)))

    return complex(newton(residual, omega_start, tol=1e-14, maxiter=200))


@pytest.fixture(scope="module")
def drum():
    """The drum head on a coarse disc (P1, 145 vertices) over the 2 mm gap, open rim."""
    structure = membrane(3)
    gap = GapFE(structure.basis.mesh, ElementTriP1(), h0=H0, gas=GAS, open=("rim",))
    return CoupledPanel(structure, {"rim": "w"}, gap)


@pytest.fixture(scope="module")
def drum_modes(drum):
    return coupled_modes(drum, 3)


# ------------------------------------------------------------------ the membrane in vacuum
@pytest.mark.parametrize("mesh_type, element, rate, levels", [
    (MeshTri, ElementTriP1, 2.0, (3, 4, 5)),
    (MeshTri, ElementTriP2, 2.0, (3, 4, 5)),   # straight-sided triangles: the polygon's h^2
    (MeshTri2, ElementTriP2, 4.0, (3, 4, 5)),  # curved (isoparametric) triangles: h^4
])
def test_membrane_vacuum_bessel_rate(mesh_type, element, rate, levels):
    """f_mn = j_mn c / (2 pi a): the relative eigenvalue error of the axisymmetric modes
    (0,1), (0,2) and of (1,1) falls as h^(2p) for P1 (p = 1) and for P2 on curved
    triangles (p = 2); P2 on straight triangles is held at h^2 by the inscribed polygon."""
    c = np.sqrt(TENSION / MU)
    exact = (np.array([J01, J11, J02]) * c / A) ** 2  # (rad/s)^2
    errors = np.array([vacuum_eigenvalues(membrane(n, element, mesh_type), 6)[[0, 1, 5]]
                       / exact - 1 for n in levels])
    slopes = -np.polyfit(np.array(levels) * np.log(2.0), np.log(np.abs(errors)), 1)[0]
    print(f"\n{mesh_type.__name__} {element.__name__}: errors (j01, j11, j02)\n{errors}"
          f"\nrates {slopes}")
    assert np.all(errors > 0)  # conforming, on a domain inside the disc: upper bounds
    assert np.all(np.abs(slopes - rate) < 0.15)
    assert np.all(np.abs(errors[-1]) < (5e-3 if rate == 2.0 else 1e-5))


# ------------------------------------------------------------------ a Morley plate by hand
E, NU, THICKNESS, DENSITY = 70e9, 0.3, 1e-3, 2700.0  # aluminium, SI
D = E * THICKNESS**3 / (12 * (1 - NU**2))  # N m


@BilinearForm
def kirchhoff_bending(u, v, _):
    """D [(1 - nu) dd u : dd v + nu lap u lap v]: the isotropic Kirchhoff bending form (N m)."""
    return D * ((1 - NU) * ddot(dd(u), dd(v)) + NU * trace(dd(u)) * trace(dd(v)))


@BilinearForm
def plate_inertia(u, v, _):
    """rho t u v (kg/m^2)."""
    return DENSITY * THICKNESS * u * v


def test_own_morley_plate_equals_plate():
    """The Kirchhoff plate written as two forms on a Morley basis (scikit-fem's default
    quadrature, order 4, the same as Plate's) and the package's Plate on the same triangles,
    simply supported ("w" vs "simply_supported"), over the same gap: the same matrices,
    DOFs, complex modes and receptance to round-off."""
    mesh = rectangle_mesh(0.2, 0.15, 10, 8, "tri")
    own = SkfemStructure(Basis(mesh, ElementTriMorley()), kirchhoff_bending, plate_inertia,
                         name="Morley plate")
    plate = Plate(mesh, PlateMaterial.isotropic(E, NU, THICKNESS, DENSITY),
                  element=ElementTriMorley)
    assert isinstance(own, Structure)
    dK = abs(own.stiffness() - plate.stiffness()).max() / abs(plate.stiffness()).max()
    dM = abs(own.mass() - plate.mass()).max() / abs(plate.mass()).max()
    assert dK < 1e-13 and dM < 1e-13
    np.testing.assert_array_equal(own.dofs_for({"perimeter": "w"}),
                                  plate.dofs_for({"perimeter": "simply_supported"}))
    # SkfemStructure projects w = 1 on the basis: Plate's 1 at the vertices, 0 slopes
    np.testing.assert_allclose(own.rigid_translation(), plate.rigid_translation(),
                               rtol=0, atol=1e-11)

    gap = GapFE(mesh, h0=3e-3, gas=GAS, open=("perimeter",))
    panels = [CoupledPanel(own, {"perimeter": "w"}, gap),
              CoupledPanel(plate, {"perimeter": "simply_supported"}, gap)]
    om_own, om_plate = (coupled_modes(p, 3).omega for p in panels)
    point = (0.05, 0.03)
    f = np.linspace(20.0, 400.0, 20)
    H_own, H_plate = (p.harmonic_response(f, PointForce(point), plate_points=[point],
                                          method="direct", fields=False).transfer()[:, 0]
                      for p in panels)
    d_modes = np.max(np.abs(om_own / om_plate - 1))
    d_receptance = np.max(np.abs(H_own - H_plate)) / np.max(np.abs(H_plate))
    print(f"\n|K - K_plate| / |K| = {dK:.1e}, |M - M_plate| / |M| = {dM:.1e}\n"
          f"modes (Hz) {np.abs(om_plate) / (2 * np.pi)}, xi {om_plate.imag / abs(om_plate)}\n"
          f"modes differ by {d_modes:.1e}, receptance by {d_receptance:.1e} (relative)")
    assert d_modes < 1e-10
    assert d_receptance < 1e-10


# ------------------------------------------------------------------ the membrane over a gap
def test_membrane_modes_solve_the_scalar_equation(drum, drum_modes):
    """Each coupled mode continues the discrete vacuum mode with eigenvalue lam_h and is the
    root of the scalar equation at k^2 = lam_h mu / T (module docstring) to the solver's
    tolerance: the complex frequencies of the full sparse problem, found without it."""
    lam = vacuum_eigenvalues(drum.plates[0], 6)
    k2 = lam[drum_modes.vacuum_mode] * MU / TENSION
    roots = np.array([dispersion_root(k, om) for k, om in zip(k2, drum_modes.omega,
                                                              strict=True)])
    d = np.abs(drum_modes.omega / roots - 1)
    print(f"\ncoupled modes {drum_modes.frequency_hz} Hz, xi {drum_modes.damping_ratio}\n"
          f"against the scalar roots: {d}")
    assert np.all(d < 1e-9)
    assert np.all((drum_modes.damping_ratio > 0.01) & (drum_modes.damping_ratio < 0.2))


@pytest.mark.slow
def test_membrane_mode_is_a_root_of_det_T(drum, drum_modes):
    """The smallest singular value of T(omega) (dense, n = 226, scaled symmetrically to a
    unit diagonal: the plate rows are in N/m, the pressure rows in m^3/N) at each mode is
    far below its value a relative 1e-4 away: omega is a root of det T, independently of
    the solver's own residual."""

    def sigma_min(w):
        T = drum.matrix(w).toarray()
        d = 1 / np.sqrt(np.abs(np.diag(T)))
        return np.linalg.svd(d[:, None] * T * d[None, :], compute_uv=False)[-1]

    for om in drum_modes.omega:
        at, near = sigma_min(om), sigma_min(om * (1 + 1e-4))
        print(f"\n{abs(om) / (2 * np.pi):.3f} Hz: sigma_min {at:.2e}, at 1e-4 off {near:.2e}")
        assert at < 1e-5 * near


def test_membrane_inviscid_gap_quadratic():
    """Inviscid compressible air (B = 1, n = gamma): the scalar equation is a quadratic in
    omega^2, h0 mu q x^2 - (h0 T lam q + h0 mu lam + rho0) x + h0 T lam^2 = 0 (q = rho0 /
    (gamma p0), lam = k^2), whose smaller root is the membrane mode: undamped, below the
    incompressible added-mass frequency T k^2 / (mu + rho0 / (h0 k^2))."""
    structure = membrane(3)
    gap = GapFE(structure.basis.mesh, ElementTriP1(), h0=H0, gas=GAS, open=("rim",),
                model="inviscid")
    m = coupled_modes(CoupledPanel(structure, {"rim": "w"}, gap), 1)
    lam = vacuum_eigenvalues(structure, 1)[0] * MU / TENSION  # k^2, 1/m^2
    rho, q = GAS.density, GAS.density / (GAS.gamma * GAS.mean_pressure)
    x = np.roots([H0 * MU * q, -(H0 * TENSION * lam * q + H0 * MU * lam + rho),
                  H0 * TENSION * lam**2]).real.min()
    incompressible = TENSION * lam / (MU + rho / (H0 * lam))
    print(f"\ninviscid: {m.frequency_hz[0]:.6f} Hz, quadratic {np.sqrt(x) / (2 * np.pi):.6f} "
          f"Hz, incompressible {np.sqrt(incompressible) / (2 * np.pi):.6f} Hz")
    assert abs(m.omega[0] / np.sqrt(x) - 1) < 1e-9
    assert np.sqrt(x) < np.sqrt(incompressible) < 1.02 * np.sqrt(x)


def test_membrane_first_mode_converges_to_bessel_root():
    """The first coupled mode of the refined membrane-gap system approaches the root of the
    scalar equation at the exact k = j01 / a (the continuum problem), as h^2 (P1)."""
    exact = dispersion_root((J01 / A) ** 2, 2 * np.pi * 80.0 * (1 + 0.06j))
    levels = (2, 3, 4)
    errors = []
    for n in levels:
        structure = membrane(n)
        gap = GapFE(structure.basis.mesh, ElementTriP1(), h0=H0, gas=GAS, open=("rim",))
        om = coupled_modes(CoupledPanel(structure, {"rim": "w"}, gap), 1).omega[0]
        errors.append(abs(om / exact - 1))
    rate = -np.polyfit(np.array(levels) * np.log(2.0), np.log(errors), 1)[0]
    print(f"\ncontinuum root {abs(exact) / (2 * np.pi):.4f} Hz, xi {exact.imag / abs(exact):.5f};"
          f" errors {np.array(errors)}, rate {rate:.2f}")
    assert abs(rate - 2.0) < 0.2
    assert errors[-1] < 5e-3


def test_membrane_reduced_sweep_equals_direct(drum):
    """The reduced sweep through the three lowest modes agrees with one LU per frequency to
    its tolerance, and its error estimate bounds the difference."""
    point, tol = (0.05, 0.03), 1e-6
    f = np.linspace(20.0, 400.0, 60)
    rom, direct = (drum.harmonic_response(f, PointForce(point), plate_points=[point],
                                          method=method, tol=tol, fields=False)
                   for method in ("rom", "direct"))
    err = np.abs(rom.transfer()[:, 0] / direct.transfer()[:, 0] - 1)
    print(f"\nreduced sweep: {rom.factorizations} factorizations; max relative difference "
          f"{err.max():.1e}, max estimate {rom.error_estimate.max():.1e}")
    assert rom.method == "rom" and rom.factorizations < 10
    assert err.max() < 10 * tol


def test_membrane_random_vibration_integral(drum):
    """random_vibration's RMS gap closure at the centre equals sqrt(int S(f) |H(f)|^2 df)
    integrated here on 4000 frequencies (trapezoid, log grid), H the closure per unit base
    acceleration from the harmonic response to a base motion."""
    res = random_vibration(drum, GEVS_COMPONENT_QUALIFICATION, points=[(0.0, 0.0)])
    f = np.geomspace(20.0, 2000.0, 4000)
    r = drum.harmonic_response(f, BaseMotion(1.0), plate_points=[(0.0, 0.0)], method="rom",
                               fields=False)
    per_accel = -1.0 / (2 * np.pi * f) ** 2  # base displacement per unit base acceleration
    closure = (r.transfer()[:, 0] - 1.0) * per_accel  # m per m/s^2
    absolute = r.transfer()[:, 0] * per_accel
    psd = GEVS_COMPONENT_QUALIFICATION.psd(f)  # (m/s^2)^2/Hz
    rms = {name: np.sqrt(np.trapezoid(psd * np.abs(h) ** 2, f))
           for name, h in (("gap 0", closure), ("w 0", absolute))}
    print(f"\n{res}\nby trapezoid: {rms}")
    for name, value in rms.items():
        assert res.rms[name][0] == pytest.approx(value, rel=3e-3)


@pytest.mark.slow
def test_membrane_example(tmp_path):
    """docs/examples/membrane.py: vacuum modes within 1 % of the Bessel zeros, coupled modes
    within 1 % of the scalar equation's roots at the exact Bessel zeros (the membrane's
    discretization error), oscillatory, and a 3-sigma closure inside the gap."""
    ns = runpy.run_path(str(EXAMPLES / "membrane.py"))
    assert np.all(np.abs(ns["vacuum_hz"] / ns["bessel_hz"] - 1) < 1e-2)
    modes, roots = ns["modes"], ns["dispersion_roots"]
    assert np.all(np.abs(modes.omega / roots - 1) < 1e-2)
    assert np.all(np.abs(modes.damping_ratio - roots.imag / np.abs(roots)) < 1e-3)
    assert np.all(modes.damping_ratio < 0.2)
    assert modes.added_mass[0] > 5 * MU * np.pi * A**2  # the air is the drum's mass
    peak = ns["frequencies"][np.argmax(np.abs(ns["receptance"]))]
    assert np.min(np.abs(peak - modes.frequency_hz)) < 2.0
    vib = ns["vibration"]
    assert vib.converged and 0 < vib.closure("gap 0")[0] < 1
    png = ns["visualize"](tmp_path / "membrane.png")
    assert png.exists() and png.stat().st_size > 10_000


# ------------------------------------------------------------------ messages
def _basis():
    return Basis(disc(1), ElementTriP1())


@pytest.mark.parametrize("make, error, match", [
    (lambda b: SkfemStructure(b, sp.eye(b.N) + sp.random(b.N, b.N, 0.1, random_state=1),
                              inertia), ValueError, "stiffness must be symmetric"),
    (lambda b: SkfemStructure(b, stretching, sp.eye(b.N + 1)), ValueError,
     r"mass must have shape \(\d+, \d+\)"),
    (lambda b: SkfemStructure(b, stretching, 1j * sp.eye(b.N)), ValueError,
     "mass must be real and finite"),
    (lambda b: SkfemStructure(b, "T grad u grad v", inertia), TypeError,
     "stiffness must be a scikit-fem BilinearForm or a matrix"),
    (lambda b: SkfemStructure(b.mesh, stretching, inertia), TypeError,
     "basis must be a scikit-fem CellBasis"),
    (lambda b: SkfemStructure(Basis(MeshTet(), ElementTetP1()), sp.eye(4), sp.eye(4)),
     ValueError, "2-D mesh of the gap plane, got a 3-D MeshTet1"),
    (lambda b: SkfemStructure(Basis(b.mesh, ElementVector(ElementTriP1())),
                              sp.eye(2 * b.N), sp.eye(2 * b.N), component=2),
     ValueError, r"component must be an index in \[0, 1\]"),
    (lambda b: SkfemStructure(Basis(b.mesh, ElementVector(ElementTriP1())),
                              sp.eye(2 * b.N), sp.eye(2 * b.N), component=True),
     ValueError, "component must be an index"),
    (lambda b: SkfemStructure(b, stretching, inertia).dofs_for({"edge": "w"}), ValueError,
     r"unknown boundary 'edge'; the mesh has boundaries \['rim'\]"),
    (lambda b: SkfemStructure(b, stretching, inertia).dofs_for({"rim": "pinned"}),
     ValueError, "condition for 'rim' must be one of"),
    (lambda b: SkfemStructure(b, stretching, inertia, rigid=np.ones(3)), ValueError,
     r"rigid must be a finite DOF vector of shape \(\d+,\)"),
])
def test_skfem_structure_messages(make, error, match):
    with pytest.raises(error, match=match):
        make(_basis())


def test_membrane_unknown_rim_in_coupled_panel():
    """A support on a boundary the mesh does not have fails when the system is built."""
    structure = membrane(1)
    gap = GapFE(structure.basis.mesh, ElementTriP1(), h0=H0, gas=GAS, open=("rim",))
    with pytest.raises(ValueError, match="unknown boundary 'perimeter'"):
        CoupledPanel(structure, {"perimeter": "w"}, gap)
