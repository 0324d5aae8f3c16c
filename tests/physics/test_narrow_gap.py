"""B(s), the polytropic constant, the effective speed of sound and the model options; complex
shear wave numbers are continued analytically."""

import mpmath as mp
import numpy as np
import pytest

from skfem_narrowgap.physics.gas import PAPER_AIR
from skfem_narrowgap.physics.narrow_gap import (
    B,
    Model,
    effective_speed_of_sound,
    gap_coefficients,
    polytropic_constant,
    shear_wave_number,
)

mp.mp.dps = 80  # eq. (8) cancels ~2 log10(1/s) digits for small s


def B_reference(s):
    """Eq. (8) as printed, in 80-digit arithmetic (independent of our series/asymptotics)."""
    beta = mp.mpf(s) * mp.sqrt(mp.mpc(0, 1))
    return complex(2 * (1 - mp.cosh(beta)) / (beta * mp.sinh(beta)) + 1)


@pytest.mark.parametrize("s", np.logspace(-8, 8, 161))
def test_B_matches_eq8_to_1e12(s):
    ref = B_reference(s)
    assert abs(B(s) - ref) <= 1e-12 * abs(ref)


def test_B_is_finite_and_vectorised_over_range():
    s = np.logspace(-8, 8, 1001)
    b = B(s)
    assert b.shape == s.shape and np.all(np.isfinite(b))


def test_reynolds_limit_eq11():
    # B = i s^2/12 + s^4/120 + O(s^6): relative deviation from eq. (11) ~ s^2/10
    for s in [1e-6, 1e-4, 1e-2]:
        rel = abs(B(s) - 1j * s**2 / 12) / abs(1j * s**2 / 12)
        assert rel == pytest.approx(s**2 / 10, rel=1e-3)


def test_wave_limit_eq12():
    # B = 1 - sqrt(2)(1 - i)/s + O(exp(-s/sqrt 2)): eq. (12) with the first correction
    for s in [1e2, 1e4, 1e8]:
        assert abs(B(s) - (1 - np.sqrt(2) * (1 - 1j) / s)) < 1e-14
        assert abs(B(s) - 1) == pytest.approx(2 / s, rel=1e-12)


def test_B_viscous_loss_sign():
    # exp(i omega t): the gap is lossy, Im B > 0 for all s > 0
    assert np.all(B(np.logspace(-3, 3, 50)).imag > 0)


def test_polytropic_limits():
    g, sig = PAPER_AIR.gamma, PAPER_AIR.sigma
    assert abs(polytropic_constant(1e-6, sig, g) - 1) < 1e-12
    assert abs(polytropic_constant(1e9, sig, g) - g) < 1e-8
    # independent: eq. (9) with B from eq. (8) in high precision
    s = 3.7
    ref = 1 / (1 - (g - 1) / g * B_reference(s * sig))
    assert abs(polytropic_constant(s, sig, g) - ref) < 1e-13


def test_effective_speed_of_sound_limits():
    g, sig, c0 = PAPER_AIR.gamma, PAPER_AIR.sigma, PAPER_AIR.speed_of_sound
    assert abs(effective_speed_of_sound(1e10, sig, g, c0) - c0) < 1e-4
    # Reynolds limit: c_eff^2 = c0^2 (1/gamma) i s^2/12 (isothermal, viscous)
    s = 1e-4
    ref = c0 * np.sqrt(1j * s**2 / 12 / g)
    assert abs(effective_speed_of_sound(s, sig, g, c0) / ref - 1) < 1e-6


def test_model_options():
    gas = PAPER_AIR
    om, h0 = 2 * np.pi * 20, 3e-3
    s = float(shear_wave_number(om, h0, gas))
    b, n = gap_coefficients(om, h0, gas, "viscothermal")
    assert b == pytest.approx(B(s), rel=1e-13)
    assert n == pytest.approx(polytropic_constant(s, gas.sigma, gas.gamma), rel=1e-13)
    assert gap_coefficients(om, h0, gas, "isothermal")[1] == 1
    assert gap_coefficients(om, h0, gas, Model.ADIABATIC)[1] == gas.gamma
    assert gap_coefficients(om, h0, gas, "inviscid") == (1, gas.gamma)
    b, n = gap_coefficients(om, h0, gas, "reynolds")
    assert b == pytest.approx(1j * s**2 / 12, rel=1e-13) and n == 1
    with pytest.raises(ValueError, match="model must be one of"):
        gap_coefficients(om, h0, gas, "potential")


def test_complex_omega_is_analytic_continuation():
    # Cauchy-Riemann: dB/domega the same along the real and the imaginary direction
    gas, h0 = PAPER_AIR, 4e-3
    w, h = 2 * np.pi * 5 * (1 + 0.3j), 1e-4

    def f(o):
        return gap_coefficients(o, h0, gas)[0]

    d_re = (f(w + h) - f(w - h)) / (2 * h)
    d_im = (f(w + 1j * h) - f(w - 1j * h)) / (2j * h)
    assert abs(d_re - d_im) < 1e-7 * abs(d_re)
    # and it agrees with B(s) on the real axis
    assert f(2 * np.pi * 5) == pytest.approx(B(float(shear_wave_number(2 * np.pi * 5, h0, gas))))


@pytest.mark.parametrize("bad", [-1.0, np.nan, np.inf])
def test_bad_shear_wave_number(bad):
    with pytest.raises(ValueError, match="s"):
        B(bad)


@pytest.mark.parametrize(
    "omega, h0, name", [(np.nan, 1e-3, "omega"), (10.0, -1e-3, "h0"), (10.0, 0.0, "h0"),
                        (-5.0, 1e-3, "omega"), (0.0, 1e-3, "omega")]
)
def test_bad_gap_coefficients_input(omega, h0, name):
    with pytest.raises(ValueError, match=name):
        gap_coefficients(omega, h0, PAPER_AIR)


@pytest.mark.parametrize("s", [1e3, 1e100, 1e154, 1e155, 1e200, 1e300, np.finfo(float).max])
def test_B_at_huge_shear_wave_numbers_is_eq12(s):
    # B = 1 - sqrt(2)(1 - i)/s + O(exp(-s/sqrt 2)): the exponential is below 1e-300 here, so
    # eq. (12) with its first correction is B to the last digit (no NaN from s^2 = inf)
    b = B(s)
    assert np.isfinite(b)
    assert abs(b - (1 - np.sqrt(2) * (1 - 1j) / s)) <= 4e-16  # Re B to rounding of 1
    assert b.imag == pytest.approx(np.sqrt(2) / s, rel=1e-15)  # Im B to the last digits
    g, sig, c0 = PAPER_AIR.gamma, PAPER_AIR.sigma, PAPER_AIR.speed_of_sound
    b_sig = 1 - np.sqrt(2) * (1 - 1j) / (s * sig)  # eq. (12) at s sigma
    n = 1 / (1 - (g - 1) / g * b_sig)  # eq. (9)
    assert polytropic_constant(s, sig, g) == pytest.approx(n, rel=1e-15)
    assert effective_speed_of_sound(s, sig, g, c0) == pytest.approx(
        c0 * np.sqrt(n * (1 - np.sqrt(2) * (1 - 1j) / s) / g), rel=1e-15)


def test_B_vectorised_from_zero_to_the_largest_float():
    s = np.array([0.0, 1e-3, 1.0, 1e8, 1e155, 1e308])
    b = B(s)
    assert np.all(np.isfinite(b)) and b[0] == 0
    assert abs(b[-1] - 1) == pytest.approx(2e-308, rel=1e-12)


def _B_eq8_omega(omega, h0, gas=PAPER_AIR):
    """Eq. (8) at a complex omega in 80 digits: beta^2 = i omega rho0 h0^2 / mu, either root."""
    beta = mp.sqrt(1j * mp.mpc(omega) * gas.density * h0**2 / gas.viscosity)
    return complex(1 + 2 * (1 - mp.cosh(beta)) / (beta * mp.sinh(beta)))


@pytest.mark.parametrize("re", [-1.0, -50.0, -2 * np.pi * 300])
def test_negative_real_axis_is_no_branch_cut(re):
    """Im B < 0 just above and just below the negative real omega axis is the analytic
    continuation of eq. (8): B(-conj w) = conj B(w), no branch involved."""
    gas, h0 = PAPER_AIR, 3e-3
    above, below = (gap_coefficients(re + 1j * d, h0, gas) for d in (1e-30, -1e-30))
    for b in (above[0], below[0]):
        assert b.imag < 0
        ref = _B_eq8_omega(re, h0)
        assert abs(b - ref) <= 1e-14 * abs(ref)
    assert abs(above[0] - below[0]) <= 1e-14 * abs(above[0])  # continuous across the axis
    # the mirror image of the physical value at omega = |re| (Im B > 0 there, eq. 8)
    s = float(shear_wave_number(-re, h0, gas))
    assert above[0] == pytest.approx(np.conj(B(s)), rel=1e-14)
    assert above[1] == pytest.approx(np.conj(polytropic_constant(s, gas.sigma, gas.gamma)),
                                     rel=1e-14)


def test_reflection_symmetry_and_continuity_in_the_complex_omega_plane():
    gas, h0 = PAPER_AIR, 4e-3
    w = np.array([3 + 0.5j, 30 - 2j, 0.2 + 5j, 400 + 40j, 1e-3 + 1e-2j])
    b, n = gap_coefficients(w, h0, gas)
    bm, nm = gap_coefficients(-np.conj(w), h0, gas)
    np.testing.assert_allclose(bm, np.conj(b), rtol=1e-14)
    np.testing.assert_allclose(nm, np.conj(n), rtol=1e-14)
    for wk, bk in zip(w, b, strict=True):
        ref = _B_eq8_omega(wk, h0)
        assert abs(bk - ref) <= 1e-13 * abs(ref)
    # across the positive imaginary axis, where sqrt(beta^2) changes sign (B is even in beta)
    left, right = (gap_coefficients(d + 5j, h0, gas)[0] for d in (-1e-9, 1e-9))
    assert abs(left - right) < 1e-8 * abs(left)
    ref = _B_eq8_omega(5j, h0)
    assert abs(left - ref) < 1e-8 * abs(ref) and abs(ref.imag) < 1e-12 * abs(ref)


# ------------------------------------------------------------- complex shear wave numbers


def _B_eq8(s):
    """Eq. (8) in the arithmetic of ``mp.mp.dps`` above at a complex s."""
    beta = mp.mpc(s) * mp.sqrt(mp.mpc(0, 1))
    return 1 + 2 * (1 - mp.cosh(beta)) / (beta * mp.sinh(beta))


def _n_eq9(s, sigma, gamma):
    return complex(1 / (1 - (gamma - 1) / gamma * _B_eq8(mp.mpc(s) * sigma)))


@pytest.mark.parametrize("s", [0.3 + 0.1j, 3.7 - 1.2j, 2.0 + 2.0j, 40.0 + 5.0j, -3.0 + 1.0j])
def test_polytropic_constant_of_a_complex_shear_wave_number(s):
    g, sig = PAPER_AIR.gamma, PAPER_AIR.sigma
    ref = _n_eq9(s, sig, g)
    assert abs(polytropic_constant(s, sig, g) - ref) <= 1e-13 * abs(ref)
    assert abs(B(s) - complex(_B_eq8(s))) <= 1e-13 * abs(complex(_B_eq8(s)))
    # n, like B, depends on s^2 only: -s is the same
    assert polytropic_constant(-s, sig, g) == pytest.approx(polytropic_constant(s, sig, g),
                                                            rel=1e-14)


def test_polytropic_constant_agrees_with_gap_coefficients_at_a_complex_frequency():
    gas, h0 = PAPER_AIR, 3e-3
    omega = 2 * np.pi * 7.0 * (1 + 0.2j)  # a decaying mode
    s = h0 * np.sqrt(gas.density * omega / gas.viscosity)
    b, n = gap_coefficients(omega, h0, gas)
    assert polytropic_constant(s, gas.sigma, gas.gamma) == pytest.approx(n, rel=1e-14)
    assert B(s) == pytest.approx(b, rel=1e-14)
    c = effective_speed_of_sound(s, gas.sigma, gas.gamma, gas.speed_of_sound)
    assert c == pytest.approx(gas.speed_of_sound * np.sqrt(n * b / gas.gamma), rel=1e-14)


def test_polytropic_constant_vectorised_over_complex_and_real():
    g, sig = PAPER_AIR.gamma, PAPER_AIR.sigma
    s = np.array([1e-6 + 0j, 1e9 + 0j, 1e300 * (1 + 0.1j)])
    n = polytropic_constant(s, sig, g)
    assert n.shape == (3,)
    np.testing.assert_allclose(n, [1.0, g, g], rtol=1e-8)


def test_B_of_an_array_across_the_series_radius_equals_its_parts():
    """``1 - tanh(x)/x`` takes a series below |x| = 1/2 and exp(-2x) above; an array with
    entries on both sides gives, entry by entry, the values of the arrays of one side only
    (the branches of a mixed array and of a one-branch array are the same operations)."""
    s = np.array([0.3, 2.5, 0.9, 40.0, 1.9, 2.1, 1e3, 0.0])  # |x| = s/2: both sides of 1/2
    x = np.abs(s / 2) < 0.5
    mixed = B(s)
    assert x.any() and not x.all()
    assert np.array_equal(mixed[x], B(s[x])) and np.array_equal(mixed[~x], B(s[~x]))
    assert np.array_equal(mixed.reshape(2, 4), B(s.reshape(2, 4)))
    assert all(mixed[i] == B(float(v)) for i, v in enumerate(s))
