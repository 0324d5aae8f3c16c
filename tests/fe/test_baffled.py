"""Baffled radiation of a plate's face (fe.outer_air.baffled) against independent references.

References: the rigid circular piston (Rayleigh 1896; e.g. Kinsler et al., *Fundamentals of
Acoustics*, 4th ed., eq. 7.5.11) ``Z = rho c pi a^2 [1 - J1(2ka)/(ka) + i H1(2ka)/(ka)]``,
``+i`` for ``exp(i omega t)`` (the reactance of a mass, ``i omega M``); its low-frequency
mass ``8 rho a^3 / 3``; the rigid square piston of side s, for which the Rayleigh double
integral reduces exactly (difference variables) to the 2-D integral
``Z = i omega rho s^3 / (2 pi) * 4 int_0^1 int_0^1 (1-u)(1-v) exp(-i k s q) / q du dv``,
``q = hypot(u, v)``, evaluated here with scipy's adaptive quadrature, and at k = 0 its closed
form ``int int dA dA / r = s^3 [4 ln(1 + sqrt 2) - 4 (sqrt 2 - 1) / 3]``, so the square's
radiation mass is ``0.47320 rho s^3`` (elementary low-frequency limits: Stepanishen, J. Sound
Vib. 55(2), 275-288, 1977).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import dblquad
from scipy.special import j1, struve
from skfem import ElementTriArgyris, MeshTri

from skfem_narrowgap import PAPER_AIR, Plate, PlateMaterial, rectangle_mesh
from skfem_narrowgap.fe.outer_air.baffled import (
    BaffledRadiation,
    cell_potential,
    duffy_rule,
    rayleigh_matrix,
)

RHO, C = PAPER_AIR.density, PAPER_AIR.speed_of_sound
MATERIAL = PlateMaterial.isotropic(E=7e10, nu=0.3, thickness=1e-3, density=2700.0)
KA = np.array([0.1, 0.25, 0.5, 1.0, 1.5, 2.0])
#: int int dA dA / |x - y| over the unit square (closed form)
SQUARE_STATIC = 4 * math.log(1 + math.sqrt(2)) - 4 * (math.sqrt(2) - 1) / 3


def piston(ka, a=1.0):
    """The exact impedance of a baffled rigid circular piston of radius a (N s/m)."""
    return RHO * C * np.pi * a**2 * (1 - j1(2 * ka) / ka + 1j * struve(1, 2 * ka) / ka)


def rigid(plate):
    """The DOF vector of w = 1."""
    r = np.zeros(plate.ndofs)
    r[plate.w_dofs] = 1.0
    return r


def test_cell_potential_and_duffy_rule_against_closed_forms():
    # the centre of the unit square: int dA / r = 4 ln(1 + sqrt 2)
    mesh = rectangle_mesh(0.5, 0.5, 1, 1)
    assert cell_potential(mesh, np.zeros((2, 1, 1)))[0, 0] == pytest.approx(
        4 * math.asinh(1.0), rel=1e-13)
    # the Duffy rule on int (xi - s)_1 / |xi - s| over the reference triangle, by the
    # divergence theorem the boundary integral of |xi - s| n_1 (smooth: Gauss on the edges)
    tri = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    s = np.array([0.2, 0.15])
    g, w = np.polynomial.legendre.leggauss(30)
    ref = 0.0
    for k in range(3):
        a, b = tri[:, k], tri[:, (k + 1) % 3]
        n1 = (b[1] - a[1])  # outward normal x component times the edge length
        pts = a[:, None] + 0.5 * (g + 1) * (b - a)[:, None]
        ref += 0.5 * np.sum(w * np.hypot(*(pts - s[:, None]))) * n1
    # exponential convergence: 2.4e-4 at order 8, 6.5e-7 at 16, 2.0e-9 at 24
    for order, tol in ((8, 3e-4), (16, 1e-6), (24, 5e-9)):
        X, W = duffy_rule(tri, s, order)
        num = np.sum(W * (X[0] - s[0]) / np.hypot(*(X - s[:, None])))
        assert num == pytest.approx(ref, rel=tol)
        assert W.sum() == pytest.approx(0.5, rel=1e-13)


@pytest.fixture(scope="module")
def discs():
    """Morley plates on the unit disc, three refinements, with their radiation."""
    out = []
    for refine in (1, 2, 3):
        plate = Plate(MeshTri.init_circle(refine), MATERIAL)
        out.append((plate, BaffledRadiation(plate, PAPER_AIR)))
    return out


@pytest.mark.slow
def test_circular_piston_impedance_and_convergence(discs):
    """Rigid disc piston over ka = 0.1..2. The mesh's polygon has a smaller area than the
    disc (by 0.6 % on the finest): the error against the disc, O(h^2), is the geometry's; the
    error against the exact piston of the polygon's area is the integration's (<= 5e-5)."""
    errors = []
    for plate, rad in discs:
        r = rigid(plate)
        Z = np.array([r @ rad.impedance(ka * C) @ r for ka in KA])  # a = 1 m
        errors.append(np.max(np.abs(Z - piston(KA)) / np.abs(piston(KA))))
        a_eq = math.sqrt(plate.quadrature_values.dx.sum() / math.pi)
        same_area = piston(KA * a_eq, a_eq)
        integration = np.abs(Z - same_area) / np.abs(same_area)
        assert np.all(integration < (1.5e-3, 3e-4, 6e-5)[len(errors) - 1])
    # finest: 0.96 % at ka = 0.1 down to 0.77 % at ka = 2 (the area deficit x 3/2)
    assert errors[-1] < 0.011
    h = [1.0, 0.5, 0.25]
    rate = np.polyfit(np.log(h), np.log(errors), 1)[0]
    assert 1.9 < rate < 2.1  # 1.94, 1.99: second order, the polygon's


def test_piston_sign_convention(discs):
    """exp(i omega t): resistance and reactance both positive (a mass: +i omega M)."""
    plate, rad = discs[-1]
    r = rigid(plate)
    D = r @ rad.matrix(0.5 * C) @ r  # N/m: -omega^2 M + i omega R
    assert D.real < 0 < D.imag


def test_disc_added_mass(discs):
    """Low-frequency mass 8 rho a^3 / 3 (kg), converging at the polygon's second order."""
    errors = []
    for plate, rad in discs:
        r = rigid(plate)
        M = r @ rad.added_mass() @ r
        errors.append(abs(M / (8 * RHO / 3) - 1))
        a_eq = math.sqrt(plate.quadrature_values.dx.sum() / math.pi)
        assert M == pytest.approx(8 * RHO * a_eq**3 / 3, rel=(3e-4, 6e-5, 3e-5)[len(errors) - 1])
    assert errors[-1] < 0.0097  # 0.958 %
    assert 1.9 < np.polyfit(np.log([1.0, 0.5, 0.25]), np.log(errors), 1)[0] < 2.1


def test_square_static_constant():
    """The closed form against the 2-D integral of the difference variables."""
    val, _ = dblquad(lambda v, u: (1 - u) * (1 - v) / math.hypot(u, v), 0, 1, 0, 1,
                     epsabs=1e-12, epsrel=1e-12)
    assert 4 * val == pytest.approx(SQUARE_STATIC, rel=1e-9)
    assert SQUARE_STATIC / (2 * math.pi) == pytest.approx(0.473201, abs=1e-6)


@pytest.mark.parametrize("kind", ["tri", "quad"])
@pytest.mark.slow
def test_square_piston_mass_converges(kind):
    """Radiation mass of a unit square piston (exact geometry): Morley on triangles, BFS
    on squares; errors 1.2e-3, 3.4e-4, 1.0e-4 (tri) and 4.0e-4, 8.3e-5 (quad)."""
    ns = (2, 4, 8) if kind == "tri" else (2, 4)
    errors = []
    for n in ns:
        plate = Plate(rectangle_mesh(0.5, 0.5, n, n, kind=kind), MATERIAL)
        r = rigid(plate)
        M = r @ BaffledRadiation(plate).added_mass() @ r
        errors.append(abs(M / (RHO * SQUARE_STATIC / (2 * math.pi)) - 1))
    rate = np.polyfit(np.log(1.0 / np.array(ns)), np.log(errors), 1)[0]
    if kind == "tri":
        assert errors[-1] < 1.2e-4 and rate > 1.6  # 1.79
    else:
        assert errors[-1] < 1e-4 and rate > 2.0  # 2.29


def test_square_piston_impedance():
    """Rigid unit square, BFS 4 x 4, against the 2-D reference at k s = 0.2, 1, 2, 4: errors
    in |Z| 8.3e-5, 1.0e-4, 1.6e-4, 5.1e-4; the resistance to 1e-10, the reactance 1.4e-3 at
    k s = 4 (6 cells a wavelength: the smooth kernel's kink at r = 0 on the plate's own
    quadrature)."""
    plate = Plate(rectangle_mesh(0.5, 0.5, 4, 4), MATERIAL)
    rad = BaffledRadiation(plate)
    r = rigid(plate)
    for ks, tol in ((0.2, 2e-4), (1.0, 2e-4), (2.0, 3e-4), (4.0, 1e-3)):
        omega = ks * C
        # the static part in closed form, the bounded rest (cos - 1, -sin) / q adaptively
        parts = [dblquad(lambda v, u, f=f, ks=ks: (1 - u) * (1 - v) * f(ks * math.hypot(u, v))
                         / math.hypot(u, v), 0, 1, 0, 1, epsabs=1e-12, epsrel=1e-10)[0]
                 for f in (lambda x: math.cos(x) - 1, lambda x: -math.sin(x))]
        ref = 1j * omega * RHO / (2 * math.pi) * (SQUARE_STATIC + 4 * (parts[0] + 1j * parts[1]))
        assert r @ rad.impedance(omega) @ r == pytest.approx(ref, rel=tol)


@pytest.mark.slow
def test_argyris_and_symmetry():
    """Argyris on the coarse disc (16 cells) at k a = 1: the rigid piston of the polygon's
    area to the integration error, and G symmetric."""
    plate = Plate(MeshTri.init_circle(1), MATERIAL, element=ElementTriArgyris)
    G = rayleigh_matrix(plate.quadrature_values, 1.0)
    assert np.abs(G - G.T).max() <= 1e-12 * np.abs(G).max()
    a_eq = math.sqrt(plate.quadrature_values.dx.sum() / math.pi)
    r = rigid(plate)
    Z = 1j * C * RHO / (2 * math.pi) * (r @ G @ r)
    assert Z == pytest.approx(piston(a_eq, a_eq), rel=2e-3)  # 1.5e-3 (Morley: 2.7e-4)


def test_series_terms_reproduce_the_matrix(discs):
    """The split-form expansion in powers of omega against the direct matrix: at k D = 2
    (D the diameter) eight terms bound the kernel's error by 2^9/9! = 1.4e-3."""
    plate, rad = discs[1]
    omega = 1.0 * C  # k a = 1, k D = 2
    mats, coefs = rad.series_matrices(8), rad.series_coefficients(8)
    D = sum(f(omega) * A for f, A in zip(coefs, mats, strict=True))
    exact = rad.matrix(omega)
    assert np.abs(D - exact).max() < 1.4e-3 * np.abs(exact).max()
    assert rad.series_error_bound(omega, C, 2.0, 8) == pytest.approx(2**9 / 362880)
    f = coefs[3]
    assert f.derivative(2.0) == pytest.approx((f(2.0 + 1e-6) - f(2.0 - 1e-6)) / 2e-6)
