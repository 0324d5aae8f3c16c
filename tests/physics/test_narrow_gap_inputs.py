"""One clear error per bad input: strings and bools are no numbers; complex shear
wave numbers are continued analytically."""

import mpmath as mp
import numpy as np
import pytest

from skfem_narrowgap._checks import check_finite, check_in_range, check_nonnegative, check_positive
from skfem_narrowgap.physics.gas import PAPER_AIR
from skfem_narrowgap.physics.narrow_gap import (
    B,
    effective_speed_of_sound,
    gap_coefficients,
    polytropic_constant,
)
from skfem_narrowgap.physics.parameters import dimensionless_parameters

NOT_NUMBERS = ["5", b"5", None, True, False, np.True_, np.array([True, False]), [1.0, True],
               [[2.0], [np.False_]], ["5"]]
CHECKS = [
    lambda v: check_positive("frequency", v, "Hz"),
    lambda v: check_nonnegative("frequency", v, "Hz"),
    lambda v: check_finite("frequency", v),
    lambda v: check_in_range("frequency", v, 0.0, 10.0, "Hz"),
]


@pytest.mark.parametrize("value", NOT_NUMBERS, ids=repr)
@pytest.mark.parametrize("check", CHECKS, ids=["positive", "nonnegative", "finite", "range"])
def test_strings_and_bools_are_no_numbers(check, value):
    with pytest.raises(TypeError, match=r"^frequency must be a number"):
        check(value)


@pytest.mark.parametrize("value, kind", [("5", "not a string"), (np.True_, "not a bool")])
def test_the_message_says_what_the_value_is(value, kind):
    with pytest.raises(TypeError, match=kind):
        check_positive("omega", value)


@pytest.mark.parametrize("value", [5, 5.0, np.float32(5.0), np.int64(5), [1.0, 2.0],
                                   np.array([1, 2])])
def test_numbers_still_pass(value):
    assert check_positive("frequency", value) is value


@pytest.mark.parametrize("call, name", [
    (lambda v: gap_coefficients(v, 3e-3, PAPER_AIR), "omega"),
    (lambda v: gap_coefficients(100.0, v, PAPER_AIR), "h0"),
    (lambda v: B(v), "s"),
    (lambda v: polytropic_constant(v, PAPER_AIR.sigma, PAPER_AIR.gamma), "s"),
    (lambda v: polytropic_constant(1.0, v, PAPER_AIR.gamma), "sigma"),
    (lambda v: polytropic_constant(1.0, PAPER_AIR.sigma, v), "gamma"),
    (lambda v: dimensionless_parameters(v, 3e-3, 0.49), "omega"),
])
@pytest.mark.parametrize("value", ["5", True, np.True_], ids=repr)
def test_public_functions_reject_strings_and_bools(call, name, value):
    with pytest.raises(TypeError, match=rf"^{name}\b.* must be a number"):
        call(value)


# ------------------------------------------------------------- complex shear wave numbers

mp.mp.dps = 60


def _B_eq8(s):
    """Eq. (8) in 60-digit arithmetic at a complex s."""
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


@pytest.mark.parametrize("bad", [np.nan + 1j, complex(np.inf, 0)])
def test_complex_shear_wave_number_must_be_finite(bad):
    with pytest.raises(ValueError, match="s .* must be finite"):
        polytropic_constant(bad, PAPER_AIR.sigma, PAPER_AIR.gamma)
