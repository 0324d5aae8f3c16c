r"""Exact Levy-type natural frequencies of a rectangular Kirchhoff plate, SS-F-SS-F.

The plate occupies :math:`0 \le x \le L_x`, :math:`-b \le y \le b` with :math:`b = L_y/2`;
it is simply supported on :math:`x = 0, L_x` and free on :math:`y = \pm b`. Free harmonic
vibration :math:`w \, e^{i \omega t}` obeys

.. math:: D \nabla^4 w = \rho t \, \omega^2 w, \qquad \beta^4 = \rho t \, \omega^2 / D .

The Levy form :math:`w = \sin(\alpha x) \, Y(y)`, :math:`\alpha = m \pi / L_x`, satisfies the
simply supported edges and gives :math:`(r^2 - \alpha^2)^2 = \beta^4`, so
:math:`r_1 = \sqrt{\alpha^2 + \beta^2}` and :math:`r_2^2 = \alpha^2 - \beta^2`; the second
root is real (:math:`s = r_2`) below the "beam" value :math:`\beta = \alpha` and imaginary
(:math:`r_2 = i q`, :math:`q = \sqrt{\beta^2 - \alpha^2}`) above it. The free edge conditions
are :math:`M_y = 0`, :math:`Y'' - \nu \alpha^2 Y = 0`, and Kirchhoff effective shear
:math:`V_y = 0`, :math:`Y''' - (2 - \nu) \alpha^2 Y' = 0`. With
:math:`P = (1 - \nu) \alpha^2 + \beta^2` and :math:`Q = \beta^2 - (1 - \nu) \alpha^2` the
determinants, scaled to stay finite (no bare ``cosh``/``sinh``: no overflow) and continuous
through :math:`\beta = \alpha`, are

=======================  ===========================================================
symmetric, beta < alpha  :math:`Q^2 r_1 \tanh r_1 b - P^2 s \tanh s b`
symmetric, beta > alpha  :math:`Q^2 r_1 \tanh(r_1 b) \cos q b + P^2 q \sin q b`
antisym., beta < alpha   :math:`Q^2 r_1 b \, \tanh(s b)/(s b) - P^2 \tanh r_1 b`
antisym., beta > alpha   :math:`Q^2 r_1 b \, \sin(q b)/(q b) - P^2 \tanh(r_1 b) \cos q b`
=======================  ===========================================================

(:math:`Y = A \cosh r_1 y + B \cosh r_2 y` for symmetric, ``sinh`` for antisymmetric modes;
the antisymmetric determinant is divided by :math:`r_2`, which removes a spurious zero at
:math:`\beta = \alpha`.) Roots are bracketed on a grid fine compared with the period
:math:`\pi / b` of the trigonometric terms and polished with :func:`scipy.optimize.brentq`.
No root lies below :math:`\beta = \alpha (1 - \nu^2)^{1/4}` (Rayleigh: the strain energy
density is at least :math:`D (1 - \nu^2) w_{,xx}^2`), which bounds the search.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from .._checks import check_in_range, check_nonnegative, check_positive

__all__ = ["levy_ss_free_frequencies", "levy_characteristic"]

SYMMETRIC = "symmetric"
ANTISYMMETRIC = "antisymmetric"


def _tanhc(x: float) -> float:
    """tanh(x)/x, equal to 1 at x = 0."""
    return np.tanh(x) / x if abs(x) > 1e-8 else 1.0 - x * x / 3.0


def levy_characteristic(t: float, alpha: float, half_width: float, nu: float,
                        symmetry: str) -> float:
    r"""Scaled Levy frequency determinant as a continuous function of a root parameter.

    Parameters
    ----------
    t : float
        Root parameter in 1/m: ``t = -s = -sqrt(alpha^2 - beta^2)`` below the beam value,
        ``t = q = sqrt(beta^2 - alpha^2)`` above it, so :math:`\beta^2 = \alpha^2 + t |t|`.
    alpha : float
        Axial wave number :math:`m \pi / L_x` in 1/m.
    half_width : float
        Half the free-edge distance, :math:`b = L_y / 2`, in m.
    nu : float
        Poisson's ratio.
    symmetry : {"symmetric", "antisymmetric"}
        Symmetry of :math:`Y(y)` about the plate's centre line.

    Returns
    -------
    float
        Determinant (1/m^5 for symmetric, 1/m^4 for antisymmetric modes); its zeros
        are the natural frequencies.
    """
    b = half_width
    beta2 = alpha**2 + t * abs(t)
    r1 = np.sqrt(alpha**2 + beta2)
    P = (1.0 - nu) * alpha**2 + beta2
    Q = beta2 - (1.0 - nu) * alpha**2
    th1 = np.tanh(r1 * b)
    if symmetry == SYMMETRIC:
        if t <= 0.0:
            s = -t
            return Q**2 * r1 * th1 - P**2 * s * np.tanh(s * b)
        return Q**2 * r1 * th1 * np.cos(t * b) + P**2 * t * np.sin(t * b)
    if symmetry == ANTISYMMETRIC:
        if t <= 0.0:
            return Q**2 * r1 * b * _tanhc(-t * b) - P**2 * th1
        return Q**2 * r1 * b * np.sinc(t * b / np.pi) - P**2 * th1 * np.cos(t * b)
    raise ValueError(f"symmetry must be {SYMMETRIC!r} or {ANTISYMMETRIC!r}, got {symmetry!r}")


def _roots_for_m(alpha: float, b: float, nu: float, symmetry: str, beta_max: float) -> list:
    """All roots beta (1/m) of one characteristic equation with beta <= beta_max."""
    beta_min = alpha * (1.0 - nu**2) ** 0.25 * (1.0 - 1e-9)
    if beta_min >= beta_max:
        return []
    s_max = np.sqrt(alpha**2 - beta_min**2)
    q_max = np.sqrt(max(beta_max**2 - alpha**2, 0.0))
    n_s = 400
    n_q = max(64, int(np.ceil(q_max * b / np.pi * 32)))
    t = np.concatenate([-np.linspace(s_max, 0.0, n_s)[:-1], np.linspace(0.0, q_max, n_q)])
    t = t[alpha**2 + t * np.abs(t) <= beta_max**2]

    def f(tt):
        return levy_characteristic(tt, alpha, b, nu, symmetry)

    vals = np.array([f(tt) for tt in t])
    roots = [tt for tt, v in zip(t, vals, strict=True) if v == 0.0]
    for i in np.nonzero(vals[:-1] * vals[1:] < 0.0)[0]:
        roots.append(brentq(f, t[i], t[i + 1], xtol=1e-14 * max(alpha, 1.0), rtol=1e-15))
    return sorted(np.sqrt(alpha**2 + r * abs(r)) for r in roots)


def levy_ss_free_frequencies(Lx: float, Ly: float, E: float, nu: float, t: float,
                             rho: float, n_modes: int, nonstructural_mass: float = 0.0):
    r"""Exact natural frequencies of an isotropic plate, simply supported at x = 0, Lx, free at
    y = +-Ly/2 (Levy solution, Kirchhoff theory).

    Parameters
    ----------
    Lx : float
        Distance between the simply supported edges in m.
    Ly : float
        Distance between the free edges in m.
    E : float
        Young's modulus in Pa.
    nu : float
        Poisson's ratio, in (-1, 0.5).
    t : float
        Thickness in m; :math:`D = E t^3 / (12 (1 - \nu^2))` in N m.
    rho : float
        Density in kg/m^3.
    n_modes : int
        Number of lowest modes returned.
    nonstructural_mass : float, optional
        Extra mass per area in kg/m^2 (added to :math:`\rho t`).

    Returns
    -------
    frequencies : numpy.ndarray
        The ``n_modes`` lowest natural frequencies in Hz, ascending.
    labels : list of tuple
        ``(m, symmetry, n)`` for each frequency: ``m`` half waves between the supports,
        ``symmetry`` of the mode in y (``"symmetric"`` or ``"antisymmetric"``), and ``n`` the
        1-based index of the root among those of equal ``(m, symmetry)``. For example
        ``(1, "symmetric", 1)`` is the beam-like bending mode, ``(1, "antisymmetric", 1)``
        the first twisting mode.
    """
    for name, value in (("Lx", Lx), ("Ly", Ly), ("E", E), ("t", t), ("rho", rho)):
        check_positive(name, value)
    check_in_range("nu", nu, -1.0, 0.5, closed="neither")
    check_nonnegative("nonstructural_mass", nonstructural_mass, "kg/m^2")
    if isinstance(n_modes, bool) or not isinstance(n_modes, int | np.integer) or n_modes < 1:
        raise ValueError(f"n_modes must be an integer >= 1, got {n_modes!r}")

    D = E * t**3 / (12.0 * (1.0 - nu**2))
    omega_per_beta2 = np.sqrt(D / (rho * t + nonstructural_mass))
    b = 0.5 * Ly
    # Weyl estimate of the biharmonic counting function, N(beta) ~ Lx Ly beta^2 / (4 pi)
    beta_max = np.sqrt(8.0 * np.pi * (n_modes + 2) / (Lx * Ly)) + 2.0 * np.pi / Lx
    while True:
        found = []
        m = 1
        while (alpha := m * np.pi / Lx) * (1.0 - nu**2) ** 0.25 < beta_max:
            for symmetry in (SYMMETRIC, ANTISYMMETRIC):
                betas = _roots_for_m(alpha, b, nu, symmetry, beta_max)
                found += [(beta, (m, symmetry, n + 1)) for n, beta in enumerate(betas)]
            m += 1
        if len(found) >= n_modes:
            break
        beta_max *= 1.5
    found.sort(key=lambda item: item[0])
    betas = np.array([beta for beta, _ in found[:n_modes]])
    labels = [label for _, label in found[:n_modes]]
    return omega_per_beta2 * betas**2 / (2.0 * np.pi), labels

