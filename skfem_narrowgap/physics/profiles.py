"""Velocity and temperature profiles across the gap (section 2.2, figure 3).

Plain functions of scalars and arrays. ``z`` is the dimensionless coordinate across the gap,
0 at the fixed wall and 1 at the panel (eq. 2); time convention ``exp(i omega t)``.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_in_range, check_nonnegative, check_positive

__all__ = ["velocity_profile", "temperature_profile"]


def _shape(z, beta) -> np.ndarray:
    """``1 - cosh(beta (z - 1/2)) / cosh(beta / 2)``, overflow-free (Re beta >= 0)."""
    zeta = np.abs(np.asarray(z, dtype=float) - 0.5)
    ratio = np.exp(beta * (zeta - 0.5)) * (1 + np.exp(-2 * beta * zeta)) / (1 + np.exp(-beta))
    return 1.0 - ratio


def velocity_profile(z, s):
    """In-plane velocity across the gap divided by the inviscid (slug-flow) velocity.

    Solution of (5a) with the no-slip walls (6):
    ``u(z) / u_inv = 1 - cosh(s sqrt(i) (z - 1/2)) / cosh(s sqrt(i) / 2)``, where
    ``u_inv = i (g / (k gamma)) dp/dx`` is the velocity without viscosity. Its mean over z is
    B(s) (eq. 8).

    Parameters
    ----------
    z : float or array_like
        Dimensionless position across the gap, in [0, 1].
    s : float
        Shear wave number, > 0.

    Returns
    -------
    complex ndarray
        ``u(z) / u_inv``; parabolic ``i s^2 z (1 - z) / 2`` for small s, flat (1) away from
        boundary layers of thickness ~ 1/s for large s.
    """
    check_in_range("z", z, 0.0, 1.0)
    check_positive("s (shear wave number)", s)
    return _shape(z, s * np.exp(0.25j * np.pi))


def temperature_profile(z, s, sigma: float, gamma: float):
    """Temperature perturbation across the gap divided by the pressure perturbation, T(z)/p.

    Solution of the energy equation (5f) with isothermal walls (6):
    ``T(z) / p = ((gamma - 1) / gamma) [1 - cosh(s sigma sqrt(i) (z - 1/2)) /
    cosh(s sigma sqrt(i) / 2)]``. Its mean is ``((gamma - 1)/gamma) B(s sigma)``, which gives
    the polytropic constant (eq. 9).

    Parameters
    ----------
    z : float or array_like
        Dimensionless position across the gap, in [0, 1].
    s : float
        Shear wave number, > 0.
    sigma : float
        Square root of the Prandtl number, > 0.
    gamma : float
        Ratio of specific heats, > 1.
    """
    check_in_range("z", z, 0.0, 1.0)
    check_positive("s (shear wave number)", s)
    check_positive("sigma", sigma)
    check_nonnegative("gamma - 1", gamma - 1.0)
    return (gamma - 1.0) / gamma * _shape(z, s * sigma * np.exp(0.25j * np.pi))
