"""Plates coupled to a narrow gap (coupled/panel.py): the operator and the harmonic response.

References, all independent of the coupled layer:

* the paper's eq. (35) assembled here block by block from the plate matrices, an own
  assembly of C = int w v dA and ``GapFE.system_matrix`` (the gap module, tested against
  series and exact solutions in fe/test_gap_fe.py);
* the gap equation solved by ``GapFE.pressure`` for the plate motion the coupled solve returns;
* a stiff plate on four corner springs against the single-degree-of-freedom rigid panel
  (``RigidPanel`` with the loads of ``RigidGapFE`` on the same gap), derived below for point
  forces, outer pressures and base motion;
* limits: quasi-static base motion (transmissibility -> 1), a constant field h0(x, y)
  against the uniform gap, finite differences for dT/domega.

Time dependence exp(i omega t), SI units.
"""

import numpy as np
import pytest
import scipy.sparse as sp
from skfem import Basis, BilinearForm, ElementQuad1, ElementQuadBFS, asm

from skfem_narrowgap.coupled.loads import BaseMotion, OuterPressure, PointForce
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.gap.rigid_wall import RigidGapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.fe.plates.material import PlateMaterial
from skfem_narrowgap.paper.data import FLEXIBLE_PANEL
from skfem_narrowgap.reference.rigid import RigidPanel

PLX, PLY = FLEXIBLE_PANEL["lx"], FLEXIBLE_PANEL["ly"]

# stiff plate on four corner springs (a rigid panel): rectangle centred at the origin
LX, LY = 0.6, 0.4
AREA = 4 * LX * LY
MASS, K_TOTAL = 2.5, 9000.0  # kg, N/m: vacuum heave at 9.55 Hz
CORNERS = [(-LX, -LY), (LX, -LY), (LX, LY), (-LX, LY)]
H0_RIGID = 6e-3  # damping ratio of the heave about 7 %


def stiff_plate(mesh, D=1e7):
    """A plate of mass MASS and bending stiffness D (N m; first flexible mode ~450 times the
    heave frequency for 1e7) on four corner springs of K_TOTAL / 4 each."""
    mat = PlateMaterial(D * np.array([[1.0, 0.3, 0.0], [0.3, 1.0, 0.0], [0.0, 0.0, 0.35]]),
                        MASS / AREA)
    plate = Plate(mesh, mat)
    for xy in CORNERS:
        plate.add_spring(xy, K_TOTAL / 4)
    return plate


def rigid_system(n=8):
    mesh = rectangle_mesh(LX, LY, n, n)
    gap = GapFE(mesh, h0=H0_RIGID)
    return CoupledPanel(stiff_plate(mesh), None, gap), gap


def rigid_dynamic_stiffness(gap, omega):
    """D(omega) = K - omega^2 m - Z(omega) of heave and the two rotations (rigid panel:
    mass matrix diag(m, m lx^2/3, m ly^2/3), corner springs diag(K, K lx^2, K ly^2); the
    centred rectangle decouples them, Z diagonal by symmetry)."""
    Z = RigidGapFE(gap).load_matrix(omega)
    m = MASS * np.array([1.0, LX**2 / 3, LY**2 / 3])
    k = K_TOTAL * np.array([1.0, LX**2, LY**2])
    assert abs(Z[0, 1]) + abs(Z[0, 2]) + abs(Z[1, 2]) < 1e-9 * abs(Z[0, 0])
    return k - omega**2 * m - np.diag(Z)


@pytest.fixture
def flexible_system(panel_material, panel_supports):
    """``flexible_system(n=8, h0=10e-3, **gap_kw)``: the paper's flexible panel on n x n
    elements over a gap ``GapFE(mesh, h0=h0, **gap_kw)``, and that gap."""

    def make(n=8, h0=10e-3, **gap_kw):
        mesh = rectangle_mesh(PLX, PLY, n, n)
        gap = GapFE(mesh, h0=h0, **gap_kw)
        return CoupledPanel(Plate(mesh, panel_material), panel_supports, gap), gap

    return make


def own_coupling(plate, gap):
    """C = int w_j v_i dA on a matching mesh, assembled here (both bases on the plate's
    quadrature, exact for the bicubic x bilinear products)."""
    pb = Basis(plate.mesh, ElementQuadBFS(), intorder=6)
    gb = Basis(gap.mesh, ElementQuad1(), intorder=6)
    return asm(BilinearForm(lambda u, v, _: u * v), pb, gb).tocsr()


def paper_form(system, plate_dofs, gap, omega):
    """Eq. (35) on the free DOFs, [[K - w^2 M, -C^T], [-w^2 rho0 C, A(w)]], from the pieces."""
    plate = system.plates[0]
    fr, gf = system.free[0], gap.free_dofs
    C = own_coupling(plate, gap)
    S = (plate.stiffness() - omega**2 * plate.mass())[fr][:, fr]
    A = gap.system_matrix(omega)[gf][:, gf]
    Cf = C[gf][:, fr]
    return sp.bmat([[S, -Cf.T], [-omega**2 * gap.gas.density * Cf, A]]).tocsr()


def block_error(T, R, nplate):
    """Largest relative difference of the four blocks of T and R (their scales differ)."""
    out = 0.0
    for rs in (slice(0, nplate), slice(nplate, None)):
        for cs in (slice(0, nplate), slice(nplate, None)):
            a, b = T[rs][:, cs], R[rs][:, cs]
            out = max(out, abs(a - b).max() / abs(b).max())
    return out


# ------------------------------------------------------------------ the operator
@pytest.mark.parametrize("omega", [2 * np.pi * 12.0, 2 * np.pi * (30.0 + 2.0j)])
def test_paper_form_is_eq35_assembled_from_pieces(omega, flexible_system):
    """matrix(form="paper") equals eq. (35) built here from the plate, an own coupling
    integral and GapFE.system_matrix; the symmetric form is its gap rows / (omega^2 rho0)."""
    system, gap = flexible_system()
    R = paper_form(system, None, gap, omega)
    npl = len(system.free[0])
    T = system.matrix(omega, form="paper")
    assert T.shape == R.shape == (system.n, system.n)
    assert block_error(T, R, npl) < 1e-12
    scale = np.ones(system.n, dtype=complex)
    scale[npl:] = 1 / (omega**2 * gap.gas.density)
    assert block_error(system.matrix(omega), sp.diags(scale) @ R, npl) < 1e-12


def test_symmetric_form_is_complex_symmetric(panel_material, panel_supports, flexible_system):
    """T^T = T (no conjugate), also for two plates and at complex omega."""
    mesh = rectangle_mesh(PLX, PLY, 6, 6)
    two = CoupledPanel(Plate(mesh, panel_material), panel_supports, GapFE(mesh, h0=5e-3),
                       lower=Plate(mesh, panel_material), lower_bcs=panel_supports)
    for system in (flexible_system()[0], two):
        for om in (2 * np.pi * 10.0, 2 * np.pi * (25.0 + 3.0j)):
            T = system.matrix(om)
            assert abs(T - T.T).max() <= 1e-14 * abs(T).max()
            G = T[system.offsets[-2]:][:, system.offsets[-2]:]  # the gap block is complex:
            assert abs(G - G.conj().T).max() > 1e-3 * abs(G).max()  # symmetric, not Hermitian


@pytest.mark.parametrize("omega", [2 * np.pi * 15.0, 2 * np.pi * (20.0 + 1.5j)])
def test_derivative_against_finite_differences(omega, flexible_system):
    """dT/domega against central differences of T (step 1e-4 |omega|: error ~1e-8)."""
    system, _ = flexible_system()
    h = 1e-4 * abs(omega)
    fd = (system.matrix(omega + h) - system.matrix(omega - h)) / (2 * h)
    d = system.derivative(omega)
    assert abs(d - fd).max() <= 1e-6 * abs(fd).max()


def test_paper_and_symmetric_forms_give_the_same_solution(flexible_system):
    """Same right-hand side, the two forms solved independently (SciPy spsolve; the
    symmetric one equilibrated here by its diagonal, which its raw condition number of
    ~1e13 needs) and by the package's scaled LU: the same x to round-off."""
    system, _ = flexible_system()
    for om in (2 * np.pi * 5.0, 2 * np.pi * 18.0):
        rhs = system.load_vector(PointForce((0.3, 0.2)), om)
        xp = sp.linalg.spsolve(system.matrix(om, form="paper").tocsc(), rhs)
        T = system.matrix(om)
        d = sp.diags(1 / np.sqrt(abs(T.diagonal())))
        xs = d @ sp.linalg.spsolve((d @ T @ d).tocsc(), d @ rhs)
        xf = system.factorize(om).solve(rhs)
        assert np.linalg.norm(xs - xp) <= 1e-11 * np.linalg.norm(xp)
        assert np.linalg.norm(xf - xp) <= 1e-11 * np.linalg.norm(xp)


def test_response_satisfies_plate_and_gap_equations(flexible_system):
    """The pressure of the coupled solve is GapFE's own solution for the plate motion it
    returns, and the plate rows balance the point force with that pressure's load."""
    system, gap = flexible_system()
    plate = system.plates[0]
    f = np.array([8.0, 21.0, 40.0])
    r = system.harmonic_response(f, PointForce((0.3, 0.2), amplitude=2.0))
    C = own_coupling(plate, gap)
    F = 2.0 * np.asarray(plate.probes(np.array([[0.3], [0.2]])).todense()).ravel()
    fr = system.free[0]
    for k, fk in enumerate(f):
        om = 2 * np.pi * fk
        U, P = r.displacement[0][k], r.pressure[k]
        P_gap = gap.pressure(om, U, basis=plate.basis).dofs
        assert np.linalg.norm(P - P_gap) <= 1e-9 * np.linalg.norm(P_gap)
        res = (plate.stiffness() - om**2 * plate.mass()) @ U - C.T @ P - F
        assert np.linalg.norm(res[fr]) <= 1e-9 * np.linalg.norm(F)
        assert np.all(U[system.fixed[0]] == 0) and np.all(P[gap.open_dofs] == 0)
        assert np.allclose(system.gap_pressure(om, [U]), P_gap, rtol=0, atol=1e-9 * abs(
            P_gap).max())


def test_constant_h0_field_reproduces_the_uniform_gap(panel_material, panel_supports):
    """A gap h0(x, y) = const (re-assembled per frequency) against the uniform gap."""
    mesh = rectangle_mesh(PLX, PLY, 6, 6)
    make = lambda h0: CoupledPanel(Plate(mesh, panel_material), panel_supports,  # noqa: E731
                                   GapFE(mesh, h0=h0))
    uni, var = make(4e-3), make(lambda x, y: 4e-3 + 0 * x)
    assert not var.gap.uniform
    f = [5.0, 11.0, 30.0]
    pts = np.array([[0.0, 0.4], [0.0, -0.3]])
    a = uni.harmonic_response(f, PointForce((0.2, 0.1)), plate_points=pts)
    b = var.harmonic_response(f, PointForce((0.2, 0.1)), plate_points=pts)
    np.testing.assert_allclose(b.w[0], a.w[0], rtol=1e-10)
    np.testing.assert_allclose(b.pressure, a.pressure, rtol=0,
                               atol=1e-10 * np.abs(a.pressure).max())
    om = 2 * np.pi * (12.0 + 1.0j)
    d = var.derivative(om) - uni.derivative(om)
    assert abs(d).max() <= 1e-7 * abs(uni.derivative(om)).max()


# ------------------------------------------------------------------ a rigid panel
# The stiff plate differs from the rigid panel by its flexibility, an O(1/D) effect (quasi-
# static bending under the point force and the non-uniform gap pressure): the tests check
# that the difference is small at D = 1e7 N m and falls tenfold from D = 1e6 N m.
def point_force_error(D, n=8):
    """Largest relative difference of the point-force receptance at four points from the
    rigid panel's w(x, y) = 1/D_h + xp x / D_a + yp y / D_b (generalized forces of a unit
    point force at (xp, yp): 1, xp, yp)."""
    mesh = rectangle_mesh(LX, LY, n, n)
    gap = GapFE(mesh, h0=H0_RIGID)
    system = CoupledPanel(stiff_plate(mesh, D), None, gap)
    xp, yp = 0.3, -0.2
    pts = np.array([[0.0, 0.45, -0.6, xp], [0.0, 0.1, 0.4, yp]])
    f = np.array([2.0, 4.9, 9.0, 11.4, 13.0, 25.0])  # through heave (4.9) and rotations
    r = system.harmonic_response(f, PointForce((xp, yp)), plate_points=pts)
    err = 0.0
    for k, fk in enumerate(f):
        Dh, Da, Db = rigid_dynamic_stiffness(gap, 2 * np.pi * fk)
        expect = 1 / Dh + xp * pts[0] / Da + yp * pts[1] / Db
        err = max(err, np.max(np.abs(r.transfer()[k] / expect - 1)))
    return err, system, gap


def test_stiff_plate_point_force_is_the_rigid_panel_receptance():
    """Unit force on a stiff plate on corner springs against the rigid panel with the gap
    loads of RigidGapFE on the same gap; the phase at the rigid phase resonance."""
    err7, system, gap = point_force_error(1e7)
    err6, _, _ = point_force_error(1e6)
    assert err7 < 5e-4
    assert 8 < err6 / err7 < 12  # O(1/D): the plate's flexibility, nothing else
    # heave only at the centre, and its phase: -90 deg where Re D_h = 0 (phase resonance;
    # there a relative error e of D_h turns the phase by ~ e |D_h| / Im D_h: 0.05 deg)
    wp = RigidPanel(MASS, K_TOTAL, RigidGapFE(gap).heave_load).phase_resonance()
    r = system.harmonic_response([wp / (2 * np.pi)], PointForce((0.0, 0.0)),
                                 plate_points=np.zeros((2, 1)))
    assert np.degrees(np.angle(r.transfer()[0, 0])) == pytest.approx(-90.0, abs=0.05)


def test_stiff_plate_outer_pressure():
    """Outer pressure (pushes the plate towards the wall): uniform p gives heave
    w = -p A / D_h; p = p1 x gives the rotation alpha = -p1 (A lx^2 / 3) / D_a; a complex p
    scales linearly; the callable form of a uniform p equals the number."""
    system, gap = rigid_system()
    pts = np.array([[0.0, 0.5], [0.0, 0.3]])
    f = np.array([4.0, 4.9, 11.4, 15.0])
    uni = system.harmonic_response(f, OuterPressure(3.0), plate_points=pts)
    fun = system.harmonic_response(f, OuterPressure(lambda x, y: 3.0 + 0 * x),
                                   plate_points=pts)
    lin = system.harmonic_response(f, OuterPressure(lambda x, y: 2.0 * x), plate_points=pts)
    cpx = system.harmonic_response(f, OuterPressure(lambda x, y: (1 - 2j) * x),
                                   plate_points=pts)
    for k, fk in enumerate(f):
        Dh, Da, _ = rigid_dynamic_stiffness(gap, 2 * np.pi * fk)
        np.testing.assert_allclose(uni.w[0][k], -3.0 * AREA / Dh, rtol=5e-4)
        alpha = -2.0 * AREA * LX**2 / 3 / Da
        np.testing.assert_allclose(lin.w[0][k], alpha * pts[0], rtol=5e-4,
                                   atol=1e-6 * abs(alpha))
    np.testing.assert_allclose(fun.w[0], uni.w[0], rtol=1e-12)
    np.testing.assert_allclose(cpx.w[0], (1 - 2j) / 2.0 * lin.w[0], rtol=1e-12,
                               atol=1e-10 * abs(lin.w[0]).max())
    assert uni.load_unit == "Pa"


def test_stiff_plate_base_motion_transmissibility():
    """Base (wall and spring anchors) moving by u_b: m (-w^2) u = -K (u - u_b) + Z (u - u_b)
    gives T = u / u_b = (K - Z) / (K - Z - w^2 m); the gap force is Z (u - u_b)."""
    system, gap = rigid_system()
    f = np.array([0.5, 4.0, 4.9, 6.0, 10.0, 20.0])
    r = system.harmonic_response(f, BaseMotion(amplitude=1e-3),
                                 plate_points=np.array([[0.0, 0.5], [0.0, -0.3]]))
    Z = RigidGapFE(gap).heave_load(2 * np.pi * f)
    T = (K_TOTAL - Z) / (K_TOTAL - Z - (2 * np.pi * f) ** 2 * MASS)
    np.testing.assert_allclose(r.transfer()[:, 0], T, rtol=5e-4)
    np.testing.assert_allclose(r.transfer()[:, 1], T, rtol=5e-4)
    force = r.pressure @ gap.rigid_load_vectors[:, 0]
    np.testing.assert_allclose(force, Z * (r.w[0][:, 0] - 1e-3), rtol=5e-4)
    assert r.load_unit == "m"


def test_flexible_base_motion_quasi_static_limit(flexible_system):
    """Simply supported panel on a moving base: T -> 1 and p -> 0 as f -> 0. The relative
    deflection is the static response to the inertia load omega^2 M r u_b, so |T - 1| ~ f^2;
    at these frequencies (s < 1) the gap is a squeeze film, p ~ i omega (12 mu / h0^3) x
    opening, so p ~ f^3."""
    system, _ = flexible_system()
    pts = np.array([[0.0, 0.4, -0.6], [0.0, 0.5, -0.2]])
    r = system.harmonic_response([0.01, 0.02], BaseMotion(), plate_points=pts,
                                 pressure_points=np.zeros((2, 1)))
    dev = np.abs(r.transfer() - 1)
    assert dev.max() < 1e-6
    np.testing.assert_allclose(dev[1] / dev[0], 4.0, rtol=1e-3)
    assert abs(r.p[1, 0] / r.p[0, 0]) == pytest.approx(8.0, rel=1e-2)
    # the supports move with the base: w = u_b there exactly
    U = r.displacement[0]
    wd = system.plates[0].w_dofs
    supported = np.intersect1d(system.fixed[0], wd)
    assert supported.size and np.allclose(U[:, supported], 1.0, rtol=0, atol=1e-15)


# ------------------------------------------------------------------ two plates
def test_stacked_identical_plates_response(panel_material, panel_supports):
    """Two identical plates, the gap between. Derived: (a) the same outer pressure on both
    (each pushed towards the gap) drives them in anti-phase, w_l = -w_u; the opening is 2 w_u,
    so w_u is the response of one plate of half mass and half stiffness over a wall to half
    the pressure, with half the gap pressure. (b) The same point force on both (+z) and
    (c) base motion move them in phase: no squeeze, each plate as in vacuum,
    (K - w^2 M) U = F (solved here)."""
    mesh = rectangle_mesh(PLX, PLY, 6, 6)
    mat = panel_material
    gap = GapFE(mesh, h0=6e-3)
    stack = CoupledPanel(Plate(mesh, mat), panel_supports, gap, lower=Plate(mesh, mat),
                         lower_bcs=panel_supports)
    half = CoupledPanel(Plate(mesh, PlateMaterial(mat.D / 2, mat.mass_per_area / 2)),
                        panel_supports, gap)
    f = np.array([4.0, 7.5, 20.0])
    pts = np.array([[0.0, 0.4], [0.0, -0.3]])
    a = stack.harmonic_response(f, [OuterPressure(2.0, plate=0), OuterPressure(2.0, plate=1)],
                                plate_points=[pts, pts])
    b = half.harmonic_response(f, OuterPressure(1.0), plate_points=pts)
    np.testing.assert_allclose(a.w[0], b.w[0], rtol=1e-9)
    np.testing.assert_allclose(a.w[1], -b.w[0], rtol=1e-9)
    np.testing.assert_allclose(a.pressure, 2 * b.pressure, rtol=0,  # opening 2 w_u
                               atol=1e-9 * abs(b.pressure).max())
    plate, fr = stack.plates[0], stack.free[0]
    F = np.asarray(plate.probes(np.array([[0.3], [0.2]])).todense()).ravel()
    c = stack.harmonic_response(f, [PointForce((0.3, 0.2), plate=0),
                                    PointForce((0.3, 0.2), plate=1)])
    r = np.zeros(plate.ndofs)
    r[plate.w_dofs] = 1.0
    d = stack.harmonic_response(f, BaseMotion())
    for k, fk in enumerate(f):
        S = (plate.stiffness() - (2 * np.pi * fk) ** 2 * plate.mass())[fr][:, fr].tocsc()
        U = np.zeros(plate.ndofs)
        U[fr] = sp.linalg.spsolve(S, F[fr])
        Ub = r.copy()
        Ub[fr] += sp.linalg.spsolve(S, (2 * np.pi * fk) ** 2 * (plate.mass() @ r)[fr])
        for i in range(2):
            np.testing.assert_allclose(c.displacement[i][k], U, rtol=0,
                                       atol=1e-9 * abs(U).max())
            np.testing.assert_allclose(d.displacement[i][k], Ub, rtol=0,
                                       atol=1e-9 * abs(Ub).max())
        assert abs(c.pressure[k]).max() < 1e-9 * abs(a.pressure[k]).max()


# ------------------------------------------------------------------ bookkeeping
def test_split_join_round_trip(panel_material, panel_supports):
    mesh = rectangle_mesh(PLX, PLY, 4, 4)
    two = CoupledPanel(Plate(mesh, panel_material), panel_supports, GapFE(mesh, h0=5e-3),
                       lower=Plate(mesh, panel_material), lower_bcs=None)
    rng = np.random.default_rng(1)
    x = rng.standard_normal((two.n, 3)) + 1j * rng.standard_normal((two.n, 3))
    plates, P = two.split(x)
    assert [u.shape for u in plates] == [(p.ndofs, 3) for p in two.plates]
    assert P.shape == (two.gap.basis.N, 3)
    assert np.all(plates[0][two.fixed[0]] == 0) and np.all(P[two.gap.open_dofs] == 0)
    assert len(two.fixed[1]) == 0
    np.testing.assert_array_equal(two.join(plates, P), x)
    assert two.sides == (1, -1) and "two plates" in repr(two)


def test_with_gap_parameters_equals_a_fresh_build(flexible_system):
    """Sharing the matrices for another h0 / model gives the operator a fresh build has."""
    base, _ = flexible_system(h0=10e-3)
    om = 2 * np.pi * 14.0
    for kw in ({"h0": 3e-3}, {"model": "inviscid"}, {"h0": 20e-3, "model": "isothermal"}):
        fresh, _ = flexible_system(**{"h0": 10e-3, **kw})
        shared = base.with_gap_parameters(**kw)
        d = shared.matrix(om) - fresh.matrix(om)
        assert abs(d).max() <= 1e-13 * abs(fresh.matrix(om)).max()
    # an edge correction depending on h0 forces a rebuild, with the same result
    vj, _ = flexible_system(h0=10e-3, open=(), end_correction={"perimeter": "veijola"})
    fresh, _ = flexible_system(h0=4e-3, open=(), end_correction={"perimeter": "veijola"})
    d = vj.with_gap_parameters(h0=4e-3).matrix(om) - fresh.matrix(om)
    assert abs(d).max() <= 1e-13 * abs(fresh.matrix(om)).max()


def test_progress_and_response_container(flexible_system):
    system, _ = flexible_system(n=4)
    calls = []
    r = system.harmonic_response([5.0, 6.0], PointForce((0.1, 0.1), amplitude=0.5),
                                 plate_points=np.zeros((2, 1)), fields=False,
                                 progress=lambda i, n, f: calls.append((i, n, f)))
    assert calls == [(1, 2, 5.0), (2, 2, 6.0)]
    assert r.displacement is None and r.pressure is None and r.p.shape == (2, 0)
    np.testing.assert_allclose(r.transfer(), r.w[0] / 0.5)
    assert r.load_unit == "N"


# ------------------------------------------------------------------ bad input
def test_bad_input_raises_clear_errors(panel_supports, flexible_system):
    system, gap = flexible_system(n=4)
    plate = system.plates[0]
    with pytest.raises(TypeError, match="gap must be a GapFE"):
        CoupledPanel(plate, panel_supports, "gap")
    with pytest.raises(TypeError, match="plate must be a structure"):
        CoupledPanel(None, panel_supports, gap)
    with pytest.raises(TypeError, match="lower must be a structure"):
        CoupledPanel(plate, panel_supports, gap, lower=3)
    with pytest.raises(ValueError, match="two structure objects"):
        CoupledPanel(plate, panel_supports, gap, lower=plate)
    with pytest.raises(TypeError, match="plate_bcs"):
        CoupledPanel(plate, "clamped", gap)
    with pytest.raises(ValueError, match="plate_bcs: DOF index 100 is outside the plate's DOFs"):
        CoupledPanel(plate, [0, plate.ndofs], gap)
    with pytest.raises(ValueError, match="omega must be finite and nonzero"):
        system.matrix(0.0)
    with pytest.raises(ValueError, match="omega must be > 0"):
        system.factorize(-3.0)
    with pytest.raises(TypeError, match="omega must be one angular frequency"):
        system.matrix(np.array([1.0, 2.0]))
    with pytest.raises(ValueError, match="form must be 'symmetric' or 'paper'"):
        system.matrix(10.0, form="hermitian")
    load = PointForce((0.1, 0.1))
    with pytest.raises(ValueError, match="frequency_hz must be > 0"):
        system.harmonic_response([5.0, -1.0], load)
    with pytest.raises(ValueError, match="frequency_hz must be a non-empty 1-D"):
        system.harmonic_response([], load)
    with pytest.raises(TypeError, match="load must be a PointForce"):
        system.harmonic_response([5.0], "force")
    with pytest.raises(ValueError, match="BaseMotion cannot be combined"):
        system.harmonic_response([5.0], [BaseMotion(), load])
    with pytest.raises(ValueError, match=r"PointForce.plate must be an index in \[0, 0\]"):
        system.harmonic_response([5.0], PointForce((0.1, 0.1), plate=1))
    with pytest.raises(ValueError, match="PointForce.xy must be a point"):
        system.harmonic_response([5.0], PointForce((0.1, 0.1, 0.0)))
    with pytest.raises(TypeError, match="OuterPressure.p must be a number"):
        system.harmonic_response([5.0], OuterPressure("1 bar"))
    with pytest.raises(ValueError, match="OuterPressure.p must be finite"):
        system.harmonic_response([5.0], OuterPressure(lambda x, y: np.nan * x))
    with pytest.raises(ValueError, match="pressure_points must have shape"):
        system.harmonic_response([5.0], load, pressure_points=[0.0, 0.0])
    with pytest.raises(ValueError, match="points must have shape"):
        system.harmonic_response([5.0], load, plate_points=[np.zeros((2, 1))] * 2)
    with pytest.raises(TypeError, match="progress must be None, True or a callable"):
        system.harmonic_response([5.0], load, progress="yes")
    with pytest.raises(ValueError, match="x must have"):
        system.split(np.zeros(system.n + 1))
    with pytest.raises(ValueError, match="need 1 plate vectors"):
        system.join([np.zeros(plate.ndofs)] * 2)


def test_the_repr_names_the_outer_air_the_plate_and_the_gap(panel_material, panel_supports):
    from skfem_narrowgap.coupled.radiation_terms import OuterRadiation

    mesh = rectangle_mesh(PLX, PLY, 4, 4)
    plate, gap = Plate(mesh, panel_material), GapFE(mesh, h0=5e-3)
    lines = repr(CoupledPanel(plate, panel_supports, gap)).splitlines()
    assert lines[0].startswith("CoupledPanel(plate over a wall, n = ")
    assert lines[0].endswith(", outer air: none)")
    assert lines[1:] == [f"  plate: {plate!r}", f"  gap: {gap!r}"]
    radiating = CoupledPanel(plate, panel_supports, gap, outer_air=OuterRadiation(0, n_modes=4))
    assert repr(radiating).splitlines()[0].endswith(
        ", outer air: baffled on plate 0 (4 modes, p0 = 98928 Pa))")
