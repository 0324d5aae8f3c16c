"""Complex eigenmodes of plates coupled to a gap (skfem_narrowgap.coupled.modes).

References, all independent of coupled/modes.py:

* the rigid panel: a stiff plate on four corner springs against ``RigidPanel`` (a scalar root
  of K - omega^2 m - Z(omega), reference/rigid.py) with Z from ``RigidGapFE`` on the same gap
  (tight) and from the Fourier series ``translating_panel_force`` (FE discretization, O(h^2));
  rotations at sqrt(3) times the heave in vacuum (m lx^2/3 against K lx^2);
* two identical stacked plates, derived: the in-phase mode does not squeeze the gap (the
  vacuum mode exactly); the anti-phase mode opens the gap by 2 w, doubling the pressure, i.e.
  one plate of half mass and half bending stiffness over a wall;
* the harmonic response (the coupled panel's solve at real frequencies): peak, half-power bandwidth
  and -90 degree phase of the driving-point receptance against f and xi;
* the defining equations: the pressure of a mode is GapFE's own solution for its motion at
  the complex eigenfrequency, and the plate rows balance; unit mean-square normalization
  and the generalized mass checked by an own integral and the plate's vacuum mode.

Time dependence exp(i omega t), SI units.
"""

from functools import cache

import numpy as np
import pytest
from skfem import Basis, BilinearForm, ElementQuad1, ElementQuadBFS, Functional, asm

from skfem_narrowgap.coupled.loads import PointForce
from skfem_narrowgap.coupled.modes import coupled_modes
from skfem_narrowgap.coupled.modes_result import CoupledModes
from skfem_narrowgap.coupled.panel import CoupledPanel
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.fe.gap.rigid_wall import RigidGapFE
from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
from skfem_narrowgap.fe.plates.kirchhoff import Plate
from skfem_narrowgap.fe.plates.material import PlateMaterial
from skfem_narrowgap.fe.plates.vacuum import vacuum_modes
from skfem_narrowgap.paper.data import FLEXIBLE_PANEL
from skfem_narrowgap.reference.analytical import translating_panel_force
from skfem_narrowgap.reference.rigid import CriticalDampingError, RigidPanel

PLX, PLY = FLEXIBLE_PANEL["lx"], FLEXIBLE_PANEL["ly"]

MASS, K_TOTAL = 2.5, 9000.0  # kg, N/m
H0_RIGID = 6e-3  # heave damping ratio ~7 %


def stiff_system(n, D=1e7, lx=0.6, ly=0.4, h0=H0_RIGID, mesh_kind="quad", gap_n=None):
    """A plate of mass MASS and bending stiffness D (N m) on four corner springs of
    K_TOTAL / 4 over a wall; gap on a quad mesh like the plate's or on another mesh."""
    mesh = rectangle_mesh(lx, ly, n, n)
    mat = PlateMaterial(D * np.array([[1.0, 0.3, 0.0], [0.3, 1.0, 0.0], [0.0, 0.0, 0.35]]),
                        MASS / (4 * lx * ly))
    plate = Plate(mesh, mat)
    for xy in [(-lx, -ly), (lx, -ly), (lx, ly), (-lx, ly)]:
        plate.add_spring(xy, K_TOTAL / 4)
    gn = n if gap_n is None else gap_n
    gap_mesh = mesh if (gn == n and mesh_kind == "quad") else rectangle_mesh(
        lx, ly, gn, gn, kind=mesh_kind)
    gap = GapFE(gap_mesh, h0=h0)
    return CoupledPanel(plate, None, gap), gap


def rigid_roots(gap, lx=0.6, ly=0.4):
    """Rigid-panel eigenfrequencies (rad/s) of heave and the rotations about y and x with
    the FE gap loads: inertia m lx^2/3, stiffness K lx^2 (four corner springs)."""
    rg = RigidGapFE(gap)
    heave = RigidPanel(MASS, K_TOTAL, rg.heave_load).eigenfrequency()
    rot_y = RigidPanel(MASS * lx**2 / 3, K_TOTAL * lx**2,
                       lambda w: rg.rotation_load(w, "y")).eigenfrequency()
    rot_x = RigidPanel(MASS * ly**2 / 3, K_TOTAL * ly**2,
                       lambda w: rg.rotation_load(w, "x")).eigenfrequency()
    return heave, rot_y, rot_x


@cache
def stiff_modes(n, D=1e7, n_modes=3):
    system, gap = stiff_system(n, D)
    return system, gap, coupled_modes(system, n_modes)


@pytest.fixture(scope="module")
def flexible(panel_material, panel_supports):
    """``flexible(n=8, h0=10e-3, n_modes=1)``: the paper's flexible panel on n x n elements
    over a gap h0 (m) and its lowest coupled modes, built once per arguments in a module."""

    @cache
    def make(n=8, h0=10e-3, n_modes=1):
        mesh = rectangle_mesh(PLX, PLY, n, n)
        system = CoupledPanel(Plate(mesh, panel_material), panel_supports, GapFE(mesh, h0=h0))
        return system, coupled_modes(system, n_modes)

    return make


def rel(a, b):
    return abs(a - b) / abs(b)


# ------------------------------------------------------------------ the rigid panel
def test_stiff_plate_modes_are_the_rigid_panel_roots():
    """Heave and the two rotations of a stiff plate (D = 1e7 N m, first flexible mode ~450
    times the heave) against the rigid-panel roots with RigidGapFE on the same gap: equal
    up to the plate's flexibility (1e-5); in vacuum the rotations at sqrt(3) x heave; the
    generalized masses MASS (unit mean-square w), the added mass K/|omega|^2 - m."""
    system, gap, modes = stiff_modes(16)
    heave, rot_y, rot_x = rigid_roots(gap)
    assert rel(modes.omega[0], heave) < 3e-5
    assert rel(modes.omega[1], rot_y) < 3e-5  # lx > ly: the y-axis rotation is lower
    assert rel(modes.omega[2], rot_x) < 3e-5
    f_heave = np.sqrt(K_TOTAL / MASS) / (2 * np.pi)
    np.testing.assert_allclose(modes.vacuum_frequency_hz / f_heave,
                               [1.0, np.sqrt(3), np.sqrt(3)], rtol=3e-5)
    np.testing.assert_allclose(modes.generalized_mass, MASS, rtol=1e-10)
    assert modes.added_mass[0] == pytest.approx(K_TOTAL / abs(heave) ** 2 - MASS, rel=2e-4)
    # the definitions of the reported quantities
    assert modes.frequency_hz[0] == pytest.approx(abs(heave) / (2 * np.pi), rel=3e-5)
    assert modes.damped_frequency_hz[0] == pytest.approx(heave.real / (2 * np.pi), rel=3e-5)
    assert modes.damping_ratio[0] == pytest.approx(heave.imag / abs(heave), rel=1e-4)
    assert np.all(modes.residual < 1e-12) and len(modes) == 3
    assert isinstance(modes, CoupledModes) and np.all(modes.iterations >= 2)


def test_rigid_limit_is_approached_as_one_over_D():
    """The stiff plate's heave differs from the rigid root by its flexibility, O(1/D)."""
    errs = []
    for D in (1e6, 1e7):
        system, gap, modes = stiff_modes(8, D, 1)
        errs.append(rel(modes.omega[0], rigid_roots(gap)[0]))
    assert errs[1] < 3e-5
    assert errs[0] / errs[1] == pytest.approx(10.0, rel=0.05)


def test_stiff_plate_heave_converges_to_the_series_solution():
    """Against the rigid panel with the analytical gap load (Fourier series, eq. 20): the
    difference is the FE gap discretization, falling as h^2 (Q1 pressure)."""
    errs = []
    series = RigidPanel(MASS, K_TOTAL, lambda w: translating_panel_force(
        w, H0_RIGID, 0.6, 0.4)).eigenfrequency()
    for n in (8, 16):
        errs.append(rel(stiff_modes(n)[2].omega[0], series))
    assert errs[1] < 3e-3
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.05)


def test_square_panel_double_rotation_eigenvalue():
    """A square panel: the two rotations are one double eigenvalue; both returned, equal to
    the rigid rotation root, and their shapes span the rotations w = alpha x + beta y."""
    L = 0.49
    system, gap = stiff_system(8, lx=L, ly=L)
    modes = coupled_modes(system, 3)
    rot = rigid_roots(gap, L, L)[1]
    assert rel(modes.omega[1], rot) < 3e-5 and rel(modes.omega[2], rot) < 3e-5
    xy = np.array([[0.3, -0.2, 0.1, -0.45, 0.4], [0.1, 0.4, -0.3, -0.2, 0.45]])
    w = system.plates[0].probes(xy) @ modes.plate_shapes[0][:, 1:]  # (5, 2)
    coef, res, *_ = np.linalg.lstsq(xy.T, w, rcond=None)  # w = alpha x + beta y
    assert np.linalg.norm(xy.T @ coef - w) < 1e-4 * np.linalg.norm(w)
    s = np.linalg.svd(coef, compute_uv=False)
    assert s[1] > 0.1 * s[0]  # two independent rotations, not one found twice


def test_overdamped_heave_like_the_rigid_panel():
    """Narrowing the gap, the heave root reaches the imaginary axis: both the coupled solver
    and the rigid panel find it at 1.5 mm (and agree at 2 mm). At 1.5 mm the oscillatory
    roots are the two rotations alone -- equal to the rigid panel's -- and no root has the
    heave shape."""
    L = 0.49
    system, gap = stiff_system(8, lx=L, ly=L, h0=2e-3)
    rg = RigidGapFE(gap)
    assert rel(coupled_modes(system, 1).omega[0],
               RigidPanel(MASS, K_TOTAL, rg.heave_load).eigenfrequency()) < 1e-4
    system, gap = stiff_system(8, lx=L, ly=L, h0=1.5e-3)
    with pytest.raises(CriticalDampingError):
        RigidPanel(MASS, K_TOTAL, RigidGapFE(gap).heave_load).eigenfrequency()
    modes = coupled_modes(system, 2)  # the lowest oscillatory roots: not the heave
    heave_vacuum = np.sqrt(K_TOTAL / MASS) / (2 * np.pi)
    assert not np.any(np.isclose(modes.vacuum_frequency_hz, heave_vacuum, rtol=1e-3))
    assert modes.damping_ratio.max() < 0.999


def test_nonmatching_gap_meshes_reproduce_the_rigid_panel():
    """The coupling integral on a gap mesh other than the plate's (finer quads, triangles):
    a rigid motion is exact in both, so the roots equal the rigid panel's on that gap."""
    for kind, gn in (("quad", 12), ("tri", 8)):
        system, gap = stiff_system(6, mesh_kind=kind, gap_n=gn)
        modes = coupled_modes(system, 3)  # the rotations are degenerate in vacuum: take both
        for om, root in zip(modes.omega, rigid_roots(gap), strict=True):
            assert rel(om, root) < 3e-5


# ------------------------------------------------------------------ stacked plates
def test_stacked_identical_plates(panel_material, panel_supports, panel_mass):
    """Two identical plates with the gap between: the in-phase modes (no squeeze) are the
    vacuum modes exactly and undamped; the anti-phase modes are those of one plate of half
    mass and half stiffness over a wall (gap opening 2 w). The air lowers the anti-phase family
    below the in-phase one, so the lowest eight roots hold the two lowest of each."""
    mesh = rectangle_mesh(PLX, PLY, 8, 8)
    mat = panel_material
    gap = GapFE(mesh, h0=10e-3)
    stack = CoupledPanel(Plate(mesh, mat), panel_supports, gap, lower=Plate(mesh, mat),
                         lower_bcs=panel_supports)
    modes = coupled_modes(stack, 8)
    half = CoupledPanel(Plate(mesh, PlateMaterial(mat.D / 2, mat.mass_per_area / 2)),
                        panel_supports, gap)
    single = coupled_modes(half, 2)
    f_vac = vacuum_modes(Plate(mesh, mat), panel_supports, 2)[0]
    up, low = modes.plate_shapes
    anti = [j for j in range(8) if np.linalg.norm(up[:, j] + low[:, j])
            < 1e-8 * np.linalg.norm(up[:, j])]
    inph = [j for j in range(8) if np.linalg.norm(up[:, j] - low[:, j])
            < 1e-8 * np.linalg.norm(up[:, j])]
    assert len(anti) + len(inph) == 8 and len(anti) >= 2 and len(inph) >= 2
    anti, inph = anti[:2], inph[:2]
    np.testing.assert_allclose(modes.omega[anti], single.omega, rtol=1e-9)
    np.testing.assert_allclose(modes.omega[inph].real, 2 * np.pi * f_vac, rtol=1e-9)
    assert np.all(np.abs(modes.omega[inph].imag) < 1e-12 * np.abs(modes.omega[inph]))
    p_anti = np.abs(modes.pressure_shapes[:, anti]).max()
    assert np.abs(modes.pressure_shapes[:, inph]).max() < 1e-12 * p_anti
    # mean square over both plates: m_gen is the mass of the stack
    np.testing.assert_allclose(modes.generalized_mass, 2 * panel_mass, rtol=1e-10)


# ------------------------------------------------------------------ the harmonic response
def test_eigenvalue_against_the_harmonic_response(flexible):
    """Flexible panel, 20 mm gap (xi ~ 1.2 %): the driving-point receptance peaks at
    f sqrt(1 - 2 xi^2), its half-power bandwidth is 2 xi f and its phase passes -90 deg at f
    (single-degree-of-freedom behaviour of a lightly damped isolated mode)."""
    system, modes = flexible(8, 20e-3)
    f1, xi = modes.frequency_hz[0], modes.damping_ratio[0]
    assert 0.005 < xi < 0.02
    pt = (0.3, 0.2)
    f = f1 * (1 + xi * np.linspace(-4, 4, 321))
    H = system.harmonic_response(f, PointForce(pt), plate_points=np.array(pt)[:, None],
                                 fields=False).transfer()[:, 0]
    a = np.abs(H)
    i = int(np.argmax(a))
    c = np.polyfit(f[i - 1:i + 2] - f[i], a[i - 1:i + 2], 2)  # parabola through the peak
    f_peak = f[i] - c[1] / (2 * c[0])
    a_peak = np.polyval(c, f_peak - f[i])
    assert f_peak == pytest.approx(f1 * np.sqrt(1 - 2 * xi**2), rel=3e-4)
    assert f_peak == pytest.approx(modes.damped_frequency_hz[0], rel=5e-4)
    half = a - a_peak / np.sqrt(2)
    lo = np.interp(0.0, half[:i], f[:i])  # rising flank
    hi = np.interp(0.0, -half[i:], f[i:])  # falling flank
    assert (hi - lo) / (2 * xi * f1) == pytest.approx(1.0, rel=5e-3)
    phase = np.unwrap(np.angle(H))
    f90 = np.interp(np.pi / 2, -phase, f)  # phase falls through -90 deg
    assert f90 == pytest.approx(f1, rel=3e-4)
    assert phase[0] > -np.pi / 2 > phase[-1]


# ------------------------------------------------------------------ normalization, equations
def test_mode_normalization_and_defining_equations(panel_mass, flexible):
    """Unit mean-square w over the plate (own integral), largest w real positive; the mode's
    pressure is GapFE's solution for its motion at the complex omega; the plate rows
    balance (K - omega^2 M) U = C^T P; s = h0 sqrt(rho0 |omega| / mu)."""
    system, modes = flexible(8, 10e-3, 2)
    plate, gap = system.plates[0], system.gap
    area = 4 * PLX * PLY
    one = Functional(lambda w: w.u**2)
    C = asm(BilinearForm(lambda u, v, _: u * v), Basis(plate.mesh, ElementQuadBFS(),
                                                       intorder=6),
            Basis(gap.mesh, ElementQuad1(), intorder=6))
    fr = system.free[0]
    for j in range(2):
        U, P, om = modes.plate_shapes[0][:, j], modes.pressure_shapes[:, j], modes.omega[j]
        ms = (one.assemble(plate.basis, u=plate.basis.interpolate(U.real))
              + one.assemble(plate.basis, u=plate.basis.interpolate(U.imag))) / area
        assert ms == pytest.approx(1.0, rel=1e-12)
        w = U[plate.w_dofs]
        big = w[np.argmax(np.abs(w))]
        assert big.real > 0 and abs(big.imag) < 1e-14 * abs(big)
        P_gap = gap.pressure(om, U, basis=plate.basis).dofs
        assert np.linalg.norm(P - P_gap) < 1e-9 * np.linalg.norm(P_gap)
        KU = plate.stiffness() @ U
        res = KU - om**2 * (plate.mass() @ U) - C.T @ P
        assert np.linalg.norm(res[fr]) < 1e-9 * np.linalg.norm(KU[fr])
    s = gap.h0 * np.sqrt(gap.gas.density * np.abs(modes.omega) / gap.gas.viscosity)
    np.testing.assert_allclose(modes.shear_wave_number, s, rtol=1e-14)
    np.testing.assert_allclose(modes.generalized_mass, panel_mass, rtol=1e-10)


def test_generalized_mass_with_a_point_mass(panel_material, panel_supports, panel_mass):
    """m_gen = mu A + m_p phi(x_p)^2 A / int phi^2 at unit mean square, phi the vacuum mode
    of the loaded plate (plate.vacuum_modes); the added mass m_gen (f_vac^2/f^2 - 1)."""
    mesh = rectangle_mesh(PLX, PLY, 8, 8)
    plate = Plate(mesh, panel_material)
    plate.add_point_mass((0.0, 0.0), 0.8)
    system = CoupledPanel(plate, panel_supports, GapFE(mesh, h0=10e-3))
    modes = coupled_modes(system, 1)
    f_vac, phi = vacuum_modes(plate, panel_supports, 1)
    phi = phi[:, 0]
    msq = Functional(lambda w: w.u**2).assemble(plate.basis, u=plate.basis.interpolate(phi))
    phi0 = (plate.probes(np.zeros((2, 1))) @ phi)[0]
    area = 4 * PLX * PLY
    expect = panel_mass + 0.8 * phi0**2 * area / msq
    assert modes.generalized_mass[0] == pytest.approx(expect, rel=1e-9)
    assert modes.vacuum_frequency_hz[0] == pytest.approx(f_vac[0], rel=1e-9)
    ma = expect * ((f_vac[0] / modes.frequency_hz[0]) ** 2 - 1)
    assert modes.added_mass[0] == pytest.approx(ma, rel=1e-9)


def test_target_frequency_selects_the_nearest_roots(flexible):
    """target_hz picks the roots whose |omega| / 2 pi is nearest to it: the same roots as
    in the list of the lowest ones (two searches to the same eigenvalues)."""
    system, lowest = flexible(8, 10e-3, 6)
    for target in (40.0, 70.0):
        near = np.argsort(np.abs(lowest.frequency_hz - target))[:2]
        picked = coupled_modes(system, 2, target_hz=target)
        assert lowest.frequency_hz[near].max() < 2 * target  # inside the lowest six
        for om in picked.omega:
            assert min(rel(om, lowest.omega[j]) for j in near) < 1e-9
    calls = []
    coupled_modes(system, 2, progress=lambda i, n, f: calls.append((i, n)))
    assert calls == [(1, 2), (2, 2)]


def test_bad_input_raises_clear_errors(flexible):
    system, _ = flexible(4, 10e-3)
    with pytest.raises(TypeError, match="system must be a CoupledPanel"):
        coupled_modes("panel")
    for bad in (0, True, 1.5):
        with pytest.raises(ValueError, match="n_modes must be an integer >= 1"):
            coupled_modes(system, bad)
    for bad in (0.0, 1e-2, "1e-8"):
        with pytest.raises(ValueError, match=r"tol must lie in \(0, 1e-3\]"):
            coupled_modes(system, tol=bad)
    with pytest.raises(ValueError, match="maxiter must be an integer >= 2"):
        coupled_modes(system, maxiter=1)
    with pytest.raises(ValueError, match="target_hz must be > 0 Hz"):
        coupled_modes(system, target_hz=-5.0)
    with pytest.raises(ValueError, match="n_vacuum must be an integer >= 1"):
        coupled_modes(system, n_vacuum=0)
    with pytest.raises(ValueError, match="n_modes = 500 exceeds"):
        coupled_modes(system, 500, n_vacuum=20)


def test_every_resonance_of_the_response_is_a_returned_root(flexible):
    """3 mm gap, 8 x 8: the air reorders the modes (a vacuum mode at 191 Hz comes down to
    83 Hz, below the one at 303 Hz). Every peak of the driving-point receptance below 110 Hz
    (direct solves at real frequencies, coupled.py) lies in the half-power band of one of the
    six lowest roots, and those roots are all the lightly damped ones in that band."""
    system, modes = flexible(8, 3e-3, 6)
    f = np.linspace(1.0, 110.0, 1100)
    h = system.harmonic_response(f, PointForce((0.5, 0.4)), plate_points=[[0.5], [0.4]],
                                 fields=False)
    mag = np.abs(h.transfer()[:, 0])
    peaks = f[1:-1][(mag[1:-1] > mag[:-2]) & (mag[1:-1] > mag[2:])]
    light = modes.damping_ratio < 0.1  # peaks of heavily damped modes are shifted
    assert len(peaks) == int(np.sum(light)) + 1  # + the fundamental (xi ~ 25 %)
    for fd, xi in zip(modes.damped_frequency_hz[light], modes.damping_ratio[light],
                      strict=True):  # each root has a peak inside its half-power band
        assert np.min(np.abs(peaks - fd)) < xi * fd
    assert modes.frequency_hz[-1] < 110.0


def test_point_mass_added_after_building_is_an_error(flexible):
    system, _ = flexible(4, 10e-3)
    system.plates[0].add_point_mass((0.0, 0.0), 1.0)
    with pytest.raises(ValueError, match="build the CoupledPanel again"):
        coupled_modes(system, 1)
    with pytest.raises(ValueError, match="added after the CoupledPanel was built"):
        system.harmonic_response([5.0], PointForce((0.0, 0.0)))


def test_reduction_shared_by_gap_parameter_copies(panel_material, panel_supports, flexible):
    """with_gap_parameters() copies reuse the vacuum-mode reduction of the original: their
    roots equal those of panels built from scratch for that gap width and model."""
    system, _ = flexible(8, 10e-3, 2)
    for h0, model in ((3e-3, "viscothermal"), (3e-3, "inviscid"), (20e-3, "isothermal")):
        shared = coupled_modes(system.with_gap_parameters(h0=h0, model=model), 2)
        mesh = rectangle_mesh(PLX, PLY, 8, 8)
        fresh = coupled_modes(CoupledPanel(Plate(mesh, panel_material), panel_supports,
                                           GapFE(mesh, h0=h0, model=model)), 2)
        np.testing.assert_allclose(shared.omega, fresh.omega, rtol=1e-10)
    assert system.with_gap_parameters(h0=3e-3).reduction_cache is system.reduction_cache
