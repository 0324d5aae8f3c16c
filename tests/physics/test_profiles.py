"""Velocity and temperature profiles across the gap (physics/profiles.py, figure 3)."""

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from skfem_narrowgap.physics.gas import PAPER_AIR
from skfem_narrowgap.physics.narrow_gap import B
from skfem_narrowgap.physics.profiles import temperature_profile, velocity_profile


@pytest.mark.parametrize("s", [0.5, 10.0])
def test_velocity_profile_solves_momentum_equation(s):
    # (5a) scaled: i u = i + u''/s^2 (u / u_inv), u(0) = u(1) = 0, solved by solve_bvp
    def rhs(z, y):
        u = y[0] + 1j * y[1]
        du = y[2] + 1j * y[3]
        d2u = 1j * s**2 * (u - 1)
        return np.vstack([du.real, du.imag, d2u.real, d2u.imag])

    z = np.linspace(0, 1, 201)
    sol = solve_bvp(rhs, lambda a, b: np.array([a[0], a[1], b[0], b[1]]), z,
                    np.zeros((4, z.size)), tol=1e-10, max_nodes=100000)
    assert sol.success
    ref = sol.sol(z)[0] + 1j * sol.sol(z)[1]
    assert np.max(np.abs(velocity_profile(z, s) - ref)) < 1e-7


def test_profile_means_give_B_and_n():
    x, w = np.polynomial.legendre.leggauss(400)
    z, w = (x + 1) / 2, w / 2
    for s in [0.5, 10.0, 100.0]:
        assert abs(w @ velocity_profile(z, s) - B(s)) < 1e-12
        g, sig = PAPER_AIR.gamma, PAPER_AIR.sigma
        assert abs(w @ temperature_profile(z, s, sig, g) - (g - 1) / g * B(s * sig)) < 1e-12


def test_profile_shapes_figure3():
    z = np.linspace(0, 1, 101)
    # s small: parabola i s^2 z(1-z)/2 (u'' = i s^2 (u - 1)); s large: flat core
    s = 1e-3
    assert np.allclose(velocity_profile(z, s), 1j * s**2 * z * (1 - z) / 2, rtol=1e-5, atol=0)
    core = (z > 0.2) & (z < 0.8)
    assert np.allclose(velocity_profile(z[core], 100.0), 1.0, atol=1e-6)
    assert np.all(np.isfinite(velocity_profile(z, 1e8)))


@pytest.mark.parametrize("z", [-0.1, 1.5, np.nan])
def test_bad_profile_input(z):
    with pytest.raises(ValueError, match="z"):
        velocity_profile(z, 1.0)
