"""The free (unbaffled) plate of fe.outer_air.unbaffled against independent references.

References: the thin circular disc in unbounded fluid (the oblate spheroid's limit, Lamb,
*Hydrodynamics*, 6th ed. 1932, section 108, cited from memory): potential jump
``(4/pi) U sqrt(a^2 - r^2)``, added mass ``rho int mu dA = 8 rho a^3 / 3`` (heave); for the
rotation about a diameter the jump ``(8/(3 pi)) Omega x sqrt(a^2 - r^2)``, whence the added
inertia ``rho int mu x dA = (8 rho/3) int_0^a r^3 sqrt(a^2 - r^2) dr = 16 rho a^5 / 45``.
Rectangular plates: the added-mass coefficients ``C_A`` (added mass ``rho C_A pi a^2 b / 4``,
a <= b the sides) of DNV's "Analytical added mass coefficient for three-dimensional bodies in
infinite fluid" (DNVGL-RP-N103, Table A-2), b/a = 1: 0.579, 1.5: 0.690, 2: 0.757, as
transcribed in public source code (the DNV document itself was not seen). The oscillating
rigid sphere's exact radiation resistance ``rho c (4 pi a^2 / 3) (ka)^4 / (4 + (ka)^4)``
(derived in the test) for the dipole formula.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from skfem import MeshQuad

from skfem_narrowgap import PAPER_AIR
from skfem_narrowgap.fe.outer_air.unbaffled import (
    FreePlate,
    dipole_resistance,
    graded_coordinates,
    graded_disc_mesh,
    graded_rectangle_mesh,
    hypersingular_matrix,
    lateral_quadrupole_resistance,
    richardson,
)

RHO, C = PAPER_AIR.density, PAPER_AIR.speed_of_sound


def heave(x, y):
    return 1.0 + 0.0 * x


def rotation(x, y):
    return x


def test_disc_against_lamb():
    """Unit disc, 64 and 256 graded triangles: the errors against 8 rho a^3/3 and
    16 rho a^5/45 fall as h^2 (6.8e-2 -> 1.8e-2 heave, 0.121 -> 0.031 rotation, polygon and
    jump together); Richardson's extrapolation is within 8.7e-4 and 4.1e-4 of Lamb."""
    plates = [FreePlate(graded_disc_mesh(1.0, r)) for r in (2, 3)]
    for mode, exact in ((heave, 8 * RHO / 3), (rotation, 16 * RHO / 45)):
        m = [p.added_mass(mode) for p in plates]
        e = [abs(v / exact - 1) for v in m]
        assert 3.5 < e[0] / e[1] < 4.5  # 3.85, 3.96: second order
        assert richardson(*m, ratio=2.0) == pytest.approx(exact, rel=1.2e-3)
    # the jump's far-field moments: int mu dA = -M/rho (mu = phi+ - phi- < 0 for v > 0),
    # odd modes have none
    d, qx, qy = plates[1].moments(heave)
    assert d == pytest.approx(-plates[1].added_mass(heave) / RHO, rel=1e-12)
    assert abs(qx) < 1e-5 * abs(d) and abs(qy) < 1e-5 * abs(d)
    d, qx, qy = plates[1].moments(rotation)
    assert qx == pytest.approx(-plates[1].added_mass(rotation) / RHO, rel=1e-12)
    assert abs(d) < 1e-5 * abs(qx) and abs(qy) < 1e-5 * abs(qx)


def test_disc_jump_against_lamb():
    """The heave jump at the nodes against -(4/pi) sqrt(a^2 - r^2): on r < a/2 the largest
    error 1.1e-2 (64 triangles), 3.5e-3 (256), 9.2e-4 (1024, not run): second order. (At
    the last ring of nodes before the rim, where the polygon cuts the disc and the jump is
    steepest, it falls only from 5.9e-2 to 3.2e-2.)"""
    errors = []
    for refine in (2, 3):
        plate = FreePlate(graded_disc_mesh(1.0, refine))
        mu = plate.potential_jump(heave)
        r = np.hypot(*plate.basis.doflocs)
        exact = -4 / math.pi * np.sqrt(np.clip(1 - r**2, 0, None))
        errors.append(np.max(np.abs(mu - exact)[r < 0.5]))
    assert errors[1] < 4e-3
    assert errors[0] / errors[1] > 2.8  # 3.06


@pytest.mark.parametrize("aspect, c_a", [(1.0, 0.579), (1.5, 0.690), (2.0, 0.757)])
@pytest.mark.slow
def test_rectangles_against_the_dnv_table(aspect, c_a):
    """Rectangles b/a = 1, 1.5, 2 (12 and 16 graded cells a side, extrapolated): within 1.8e-3
    of the table's three digits (1.2e-3, 1.2e-3, 1.8e-3; 24 cells: 1.0e-3, 0.8e-3, 1.2e-3)."""
    m = [FreePlate(graded_rectangle_mesh(0.5 * aspect, 0.5, n)).added_mass(heave)
         for n in (12, 16)]
    coefficient = richardson(*m, ratio=16 / 12) / (RHO * math.pi / 4 * aspect)
    assert coefficient == pytest.approx(c_a, rel=2e-3)


def test_sphere_dipole_resistance():
    """The dipole formula with D = M/rho + V = 2 pi a^3 against the exact oscillating sphere.

    phi = A d/dz (e^{-ikr}/r), d phi/dr = U cos(theta) at r = a, F = -int p cos dS with
    p = -i omega rho phi gives Z = i omega rho (4 pi a^3/3) [(2 + x^2) - i x^3]/(4 + x^4),
    x = ka: Re Z = rho c (4 pi a^2/3) x^4/(4 + x^4)."""
    a = 0.3
    for x in (0.01, 0.05, 0.1):
        omega = x * C / a
        exact = RHO * C * 4 * math.pi * a**2 / 3 * x**4 / (4 + x**4)
        assert dipole_resistance(omega, 2 * math.pi * a**3) == pytest.approx(
            exact, rel=1.1 * x**4 / 4)


def test_far_field_power_of_the_disc_layers():
    """The radiated power of Lamb's heave and rotation jumps on the unit disc, integrated
    numerically over the far-field sphere with the exact phase e^{ik x.y} (no expansion),
    against the dipole and lateral-quadrupole formulas: at ka = 0.02 to O((ka)^2)."""
    k = 0.02
    # the disc: r = sin t (sqrt(1 - r^2) = cos t, smooth), Gauss in t and uniform in phi
    g, w = np.polynomial.legendre.leggauss(24)
    t = 0.25 * np.pi * (g + 1)
    wt = 0.25 * np.pi * w
    ph = np.linspace(0, 2 * np.pi, 48, endpoint=False)
    T, P = np.meshgrid(t, ph, indexing="ij")
    r = np.sin(T)
    dA = (np.outer(wt, np.full(ph.size, 2 * np.pi / ph.size)) * r * np.cos(T))  # r dr dphi
    y = np.array([r * np.cos(P), r * np.sin(P)])
    jumps = {"heave": 4 / math.pi * np.cos(T), "rotation": 8 / (3 * math.pi) * y[0] * np.cos(T)}
    # far-field directions: Gauss in cos(theta), uniform in azimuth
    gu, wu = np.polynomial.legendre.leggauss(40)
    az = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    U, AZ = np.meshgrid(gu, az, indexing="ij")
    s = np.sqrt(1 - U**2)
    dirs = np.array([s * np.cos(AZ), s * np.sin(AZ)])  # in-plane components of x-hat
    dOmega = np.outer(wu, np.full(az.size, 2 * np.pi / az.size))
    phase = np.exp(1j * k * np.einsum("cij,cab->ijab", dirs, y))
    omega = k * C
    power = {}
    for name, mu in jumps.items():
        # phi r e^{ikr} -> i k cos(theta) int mu e^{ik x.y} dA / (4 pi); p = -i omega rho phi
        amp = 1j * k * U * np.einsum("ijab,ab->ij", phase, mu * dA) / (4 * math.pi)
        power[name] = np.sum(np.abs(omega * RHO * amp) ** 2 * dOmega) / (2 * RHO * C)
    D, Q = 8 / 3, 16 / 45  # int mu dA, int mu x dA (unit velocity, unit angular velocity)
    assert power["heave"] == pytest.approx(dipole_resistance(omega, D) / 2, rel=1e-3)
    assert power["rotation"] == pytest.approx(
        lateral_quadrupole_resistance(omega, Q) / 2, rel=1e-3)


def test_free_face_below_the_baffled_one():
    """Thomson's principle: with the face's normal velocity prescribed, the baffled flow
    (no flux through the plane off the face) has at least the kinetic energy of the free
    plate's half space (flux unconstrained): a square's face 0.2277 rho s^3 < 0.473201."""
    m = [FreePlate(graded_rectangle_mesh(0.5, 0.5, n)).added_mass(heave) for n in (8, 12)]
    face = richardson(*m, ratio=1.5) / 2
    assert 0.5 * 0.579 * math.pi / 4 * RHO == pytest.approx(face, rel=3e-3)
    assert face < 0.473201 * RHO


def test_hypersingular_matrix_properties():
    """Symmetric; the constants are its null space (gradients); positive definite on the
    interior DOFs."""
    W, basis = hypersingular_matrix(graded_rectangle_mesh(0.5, 0.3, 6))
    assert np.abs(W - W.T).max() == 0.0
    assert np.abs(W @ np.ones(basis.N)).max() < 1e-12 * np.abs(W).max()
    inner = basis.complement_dofs(basis.get_dofs())
    assert np.linalg.eigvalsh(W[np.ix_(inner, inner)]).min() > 0


def test_graded_coordinates():
    x = graded_coordinates(4, 2.0)
    assert x == pytest.approx([-2.0, -2 * math.sin(math.pi / 4), 0.0,
                               2 * math.sin(math.pi / 4), 2.0])


def test_bad_input():
    with pytest.raises(ValueError, match=r"n must be an integer >= 2, got 1"):
        graded_coordinates(1, 1.0)
    with pytest.raises(ValueError, match=r"half_length must be > 0 m"):
        graded_rectangle_mesh(-0.5, 0.5, 4)
    with pytest.raises(ValueError, match=r"radius must be > 0 m"):
        graded_disc_mesh(0.0, 2)
    with pytest.raises(ValueError, match=r"refine must be an integer >= 1, got 0"):
        graded_disc_mesh(1.0, 0)
    with pytest.raises(TypeError, match=r"mesh must be a linear triangle mesh"):
        FreePlate(MeshQuad())
    plate = FreePlate(graded_rectangle_mesh(0.5, 0.5, 2))
    with pytest.raises(TypeError, match=r"velocity must be a callable"):
        plate.added_mass(1.0)
    with pytest.raises(ValueError, match=r"omega must be > 0 rad/s"):
        dipole_resistance(-1.0, 1.0)
    with pytest.raises(ValueError, match=r"ratio - 1 must be > 0"):
        richardson(1.0, 2.0, ratio=1.0)


def test_face_mass_matrix_on_a_plate():
    """The face's added-mass matrix on a BFS plate (4 x 4 cells) over the same square, the
    jump on 8 x 8 graded triangles: the rigid modes w = 1 and w = x (which BFS represents
    exactly) give half the free plate's mass and inertia; symmetric, positive semi-definite."""
    from skfem_narrowgap import Plate, PlateMaterial, rectangle_mesh

    plate = Plate(rectangle_mesh(0.5, 0.4, 4, 4), PlateMaterial.isotropic(
        E=7e10, nu=0.3, thickness=1e-3, density=2700.0))
    free = FreePlate(graded_rectangle_mesh(0.5, 0.4, 8))
    M = free.face_mass_matrix(plate)
    dofs = plate.dof_basis.get_dofs(nodes=np.arange(plate.mesh.nvertices)).nodal
    r = np.zeros(plate.ndofs)
    r[dofs["u"]] = 1.0
    assert r @ M @ r == pytest.approx(free.added_mass(heave) / 2, rel=1e-10)
    r = np.zeros(plate.ndofs)
    r[dofs["u"]], r[dofs["u_x"]] = plate.mesh.p[0], 1.0
    assert r @ M @ r == pytest.approx(free.added_mass(rotation) / 2, rel=1e-10)
    assert np.abs(M - M.T).max() == 0.0
    assert np.linalg.eigvalsh(M).min() > -1e-12 * np.abs(M).max()
    with pytest.raises(TypeError, match="plate must be a Plate or QuadratureValues"):
        free.face_mass_matrix(plate.mesh)
