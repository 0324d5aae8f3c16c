"""Rarefied gas: first-order slip in B(s) and n(s sigma), the transition model of the
Reynolds equation, the one ``rarefaction`` argument, and the Knudsen validity warning.

Each test compares with something the code under test does not compute: a numerical solution
of the across-the-gap boundary value problem (scipy.integrate.solve_bvp), the textbook slip
factor 1 + 6 Kn of the Reynolds equation, asymptotic expansions written out here, or the
no-slip functions of eqs. (8)-(9).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.integrate import solve_bvp
from skfem import ElementQuad2

from skfem_narrowgap import air, rectangle_mesh, translating_panel_force
from skfem_narrowgap._checks import ModelValidityWarning
from skfem_narrowgap.fe.gap.gap_fe import GapFE
from skfem_narrowgap.physics.narrow_gap import B, gap_coefficients, polytropic_constant
from skfem_narrowgap.physics.parameters import check_validity, gap_validity_warnings
from skfem_narrowgap.physics.rarefaction import (
    Rarefaction,
    effective_viscosity,
    knudsen_number,
    poiseuille_flow_factor,
)
from skfem_narrowgap.physics.slip import slip_B, slip_polytropic_constant

GAS = air(101325.0, 293.15)


def _bvp_mean(s: float, a: float) -> complex:
    """Mean over z of u(z) solving u'' = i s^2 (u - 1) on (0, 1) with u(0) = a u'(0),
    u(1) = -a u'(1) (Maxwell slip, slip length a h0 at both walls), by solve_bvp on the real
    and imaginary parts; the mean is carried as a seventh state I' = u, I(0) = 0."""
    s2 = s * s

    def f(z, y):
        ur, dur, ui, dui, ir, ii = y
        return np.vstack([dur, -s2 * ui, dui, s2 * (ur - 1.0), ur, ui])

    def bc(y0, y1):
        return np.array([y0[0] - a * y0[1], y0[2] - a * y0[3], y1[0] + a * y1[1],
                         y1[2] + a * y1[3], y0[4], y0[5]])

    z = np.linspace(0.0, 1.0, 401)
    sol = solve_bvp(f, bc, z, np.zeros((6, z.size)), tol=1e-8, max_nodes=20_000)
    assert sol.success
    return complex(sol.y[4, -1], sol.y[5, -1])


# ------------------------------------------------------------------ Kn = 0: eqs. (8) and (9)
def test_zero_knudsen_gives_the_no_slip_functions():
    s = np.concatenate([[0.0], np.geomspace(1e-6, 1e6, 61), [1e200]])
    assert np.max(np.abs(slip_B(s, 0.0) - B(s))) <= 1e-12
    n0 = polytropic_constant(s, GAS.sigma, GAS.gamma)
    assert np.max(np.abs(slip_polytropic_constant(s, GAS.sigma, GAS.gamma, 0.0) - n0)) <= 1e-12
    sc = np.array([0.3 + 2j, 5 - 1j, 40 + 3j])  # complex frequencies: the same continuation
    assert np.max(np.abs(slip_B(sc, 0.0) - B(sc))) <= 1e-12


def test_default_is_todays_model_bit_for_bit():
    om = 2 * np.pi * np.geomspace(1.0, 1e5, 11)
    for model in ("viscothermal", "isothermal", "adiabatic", "inviscid", "reynolds"):
        b0, n0 = gap_coefficients(om, 3e-3, GAS, model)
        b1, n1 = gap_coefficients(om, 3e-3, GAS, model, rarefaction=None)
        assert np.array_equal(b0, b1) and np.array_equal(n0, n1)


# ------------------------------------------------------------------ against solve_bvp
@pytest.mark.parametrize("s", [0.3, 1.0, 3.0, 10.0])
@pytest.mark.parametrize("kn, sigma_v", [(0.01, 1.0), (0.1, 1.0), (0.05, 0.8)])
def test_slip_B_against_the_boundary_value_problem(s, kn, sigma_v):
    a = (2.0 - sigma_v) / sigma_v * kn  # Maxwell: u_wall = (2 - sigma_v)/sigma_v l du/dn
    ref = _bvp_mean(s, a)
    assert abs(slip_B(s, kn, sigma_v) - ref) <= 1e-6 * abs(ref)


@pytest.mark.parametrize("s", [0.5, 3.0, 20.0])
def test_temperature_jump_against_the_boundary_value_problem(s):
    # Smoluchowski: T_wall = (2 - alpha)/alpha 2 gamma / ((gamma + 1) Pr) l dT/dn; the mean
    # temperature over its adiabatic value solves the same problem with s sigma (eq. 5f)
    kn, alpha = 0.05, 0.9
    g, pr = GAS.gamma, GAS.prandtl_number
    a_t = (2.0 - alpha) / alpha * 2.0 * g / ((g + 1.0) * pr) * kn
    bt = _bvp_mean(s * GAS.sigma, a_t)
    ref = 1.0 / (1.0 - (g - 1.0) / g * bt)
    n = slip_polytropic_constant(s, GAS.sigma, g, kn, alpha)
    assert abs(n - ref) <= 1e-6 * abs(ref)


# ------------------------------------------------------------------ limits
@pytest.mark.parametrize("kn", [0.001, 0.01, 0.1, 1.0])
def test_small_s_gives_the_reynolds_slip_factor(kn):
    s = 1e-4
    assert slip_B(s, kn) / (1j * s**2 / 12) == pytest.approx(1 + 6 * kn, rel=1e-7)
    # the full model at a small shear wave number, and the Reynolds option, agree with it
    h0 = GAS.mean_free_path() / kn
    om = (s / h0) ** 2 * GAS.viscosity / GAS.density
    b_vt, n_vt = gap_coefficients(om, h0, GAS, rarefaction="slip")
    b_re, n_re = gap_coefficients(om, h0, GAS, "reynolds", rarefaction="slip")
    assert b_vt / (1j * s**2 / 12) == pytest.approx(1 + 6 * kn, rel=1e-7)
    assert b_re / (1j * s**2 / 12) == pytest.approx(1 + 6 * kn, rel=1e-12)
    assert n_vt == pytest.approx(1.0, abs=1e-7) and n_re == 1.0


def test_large_s_limit():
    kn = 0.02
    for s in (1e4, 1e6):
        first = 1 - (np.sqrt(2) * (1 - 1j) / s) / (1 + kn * s * np.exp(0.25j * np.pi))
        assert abs(slip_B(s, kn) - first) <= 10 / s**2
    s = 1e8  # a s >> 1: the slip leaves 1 + 2 i / (a s^2)
    assert (slip_B(s, kn) - 1) / (2j / (kn * s**2)) == pytest.approx(1.0, rel=1e-5)
    assert slip_polytropic_constant(1e8, GAS.sigma, GAS.gamma, kn) == pytest.approx(
        GAS.gamma, rel=1e-9)


# ------------------------------------------------------------------ transition (Reynolds)
def test_transition_effective_viscosity_is_veijolas_fit():
    # Veijola et al., Sensors and Actuators A 48 (1995) 239: mu_eff = mu / (1 + 9.638 Kn^1.159)
    for kn in (0.01, 0.1, 1.0, 10.0):
        assert poiseuille_flow_factor(kn, "transition") == 1 + 9.638 * kn**1.159
    h0 = 1e-6
    kn = knudsen_number(h0, GAS)
    assert effective_viscosity(h0, GAS) == pytest.approx(
        GAS.viscosity / (1 + 9.638 * kn**1.159), rel=1e-15)
    om = 2 * np.pi * 1e3
    b, n = gap_coefficients(om, h0, GAS, "reynolds", rarefaction="transition")
    s2 = GAS.density * om * h0**2 / GAS.viscosity
    assert b == pytest.approx(1j * s2 / 12 * (1 + 9.638 * kn**1.159), rel=1e-14) and n == 1


# ------------------------------------------------------------------ one argument, everywhere
def test_series_and_finite_element_gap_agree_with_slip():
    gas = air(300.0, 288.15)  # 0.3 mm at 300 Pa: Kn = 0.072, B and so Z change by 17 %
    h0, lx = 0.3e-3, 0.05
    om = 2 * np.pi * 50.0
    z_noslip = translating_panel_force(om, h0, lx, lx, gas)
    z_ser = translating_panel_force(om, h0, lx, lx, gas, rarefaction="slip")
    assert abs(z_ser / z_noslip - 1) > 0.05  # the slip matters here
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        mesh = rectangle_mesh(lx, lx, 12, 12, "quad")
        gap = GapFE(mesh, ElementQuad2(), h0=h0, gas=gas, rarefaction="slip")
        field = GapFE(mesh, ElementQuad2(), h0=lambda x, y: h0 + 0 * x, gas=gas,
                      rarefaction="slip")
    amp = 1e-6
    for g in (gap, field):
        z_fe = g.force(om, amp) / amp
        assert abs(z_fe / z_ser - 1) < 1e-4  # Q2 discretization error (3e-5), 12 x 12
    assert gap.force(om, amp) == pytest.approx(field.force(om, amp), rel=1e-9)
    with pytest.warns(ModelValidityWarning, match="use rarefaction='slip'"):
        plain, noslip = gap.with_parameters(rarefaction=None), GapFE(mesh, ElementQuad2(),
                                                                      h0=h0, gas=gas)
    assert plain.force(om, amp) == pytest.approx(noslip.force(om, amp), rel=1e-12)


def test_varying_reynolds_gap_with_transition_matches_uniform():
    gas = air(101325.0, 293.15)
    h0, lx, om = 2e-6, 250e-6, 2 * np.pi * 2e3
    mesh = rectangle_mesh(lx, lx, 8, 8, "quad")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        uni = GapFE(mesh, h0=h0, gas=gas, model="reynolds", rarefaction="transition")
        var = GapFE(mesh, h0=lambda x, y: h0 + 0 * x, gas=gas, model="reynolds",
                    rarefaction="transition")
        noslip = GapFE(mesh, h0=h0, gas=gas, model="reynolds")
    f_uni, f_var, f0 = (g.force(om, 1e-9) for g in (uni, var, noslip))
    assert f_var == pytest.approx(f_uni, rel=1e-9)
    q = poiseuille_flow_factor(gas.mean_free_path() / h0, "transition")
    # incompressible limit (squeeze number << 1): damping force scales as 1 / Q_pr
    assert f_uni.imag / f0.imag == pytest.approx(1 / q, rel=1e-2)


# ------------------------------------------------------------------ validity and input
def test_knudsen_warning_names_the_option():
    (msg,) = check_validity(2 * np.pi * 5.0, 3e-3, 0.49, air(100.0), warn=False)
    assert msg.startswith("Knudsen number") and "rarefaction='slip'" in msg
    assert check_validity(2 * np.pi * 5.0, 3e-3, 0.49, air(100.0), warn=False,
                          rarefaction="slip") == []
    with pytest.warns(ModelValidityWarning, match="rarefaction='transition'"):
        gap_validity_warnings(3e-3, 0.49, air(5.0))  # Kn = 0.43
    with pytest.warns(ModelValidityWarning, match="slip-flow range"):
        gap_validity_warnings(3e-3, 0.49, air(5.0), rarefaction="slip")
    with warnings.catch_warnings():
        warnings.simplefilter("error", ModelValidityWarning)
        gap_validity_warnings(3e-3, 0.49, air(5.0), rarefaction="transition")


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="needs model 'reynolds'"):
        gap_coefficients(10.0, 1e-3, GAS, rarefaction="transition")
    with pytest.raises(ValueError, match="needs model 'reynolds'"):
        GapFE(rectangle_mesh(0.1, 0.1, 2, 2), h0=1e-3, rarefaction="transition")
    with pytest.raises(ValueError, match="rarefaction must be None, 'slip' or 'transition'"):
        gap_coefficients(10.0, 1e-3, GAS, rarefaction="slipp")
    with pytest.raises(ValueError, match=r"momentum_accommodation must lie in \(0.0, 1.0\]"):
        Rarefaction("slip", momentum_accommodation=1.5)
    with pytest.raises(ValueError, match="thermal_accommodation"):
        Rarefaction("slip", thermal_accommodation=0.0)
    with pytest.raises(ValueError, match="knudsen"):
        slip_B(1.0, -0.1)
