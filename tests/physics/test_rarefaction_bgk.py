"""Veijola's transition-regime flow factor against the linearized BGK equation.

The reference is the plane Poiseuille flow rate of the linearized BGK equation between
diffusely reflecting walls, solved in ``tests/physics/bgk_poiseuille.py`` (an integral equation
solved by product integration; nothing there imports the package). It is first checked against what
is known about it independently of this code: the Abramowitz functions against quadrature,
the convergence of the discretization, the free-molecular limit, the slip-flow limit with the
BGK slip coefficient 1.01619 of Albertoni, Cercignani and Gotusso (1963), and the Knudsen
minimum. Then the package's ``poiseuille_flow_factor(Kn, "transition")``,
``Q_pr = 1 + 9.638 Kn^1.159`` (Veijola et al. 1995, stated within 5 % of the Fukui-Kaneko
linearized-Boltzmann flow rates), is compared with ``Q_pr = 6 G(delta) / delta``,
``delta = sqrt(pi) / (2 Kn)``, over Kn = 0.01-10 against the fit's stated 5 %.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from bgk_poiseuille import (
    SIGMA_P_BGK,
    SQRT_PI,
    abramowitz,
    extrapolated_flow_rate,
    flow_rate,
    free_molecular_flow_rate,
)
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

from skfem_narrowgap import air
from skfem_narrowgap.physics.rarefaction import knudsen_number, poiseuille_flow_factor

#: Veijola et al., Sensors and Actuators A 48 (1995) 239: Q_pr within 5 % for 0 < Kn < 880.
VEIJOLA_STATED_ACCURACY = 0.05


def _delta(kn):
    """Rarefaction parameter ``p h / (mu sqrt(2 R T))`` of Kn = l/h, l = (mu/p) sqrt(pi R T/2)."""
    return SQRT_PI / (2.0 * np.asarray(kn, dtype=float))


# ------------------------------------------------------------------ the reference itself
@pytest.mark.parametrize("n", [0, 1, 2])
def test_abramowitz_functions_against_quadrature(n):
    # T_n(0) = Gamma((n + 1)/2) / 2: sqrt(pi)/2, 1/2, sqrt(pi)/4
    assert abramowitz(n, 0.0) == pytest.approx(math.gamma((n + 1) / 2) / 2, rel=1e-12)
    for x in (1e-3, 0.3, 3.0, 30.0):
        ref = quad(lambda c, x=x: c**n * math.exp(-c * c - x / c), 0.0, np.inf,
                   epsabs=0.0, epsrel=1e-13, limit=200)[0]
        assert abramowitz(n, x) == pytest.approx(ref, rel=1e-11)


@pytest.mark.parametrize("delta", [0.1, 1.0, 30.0])
@pytest.mark.slow
def test_discretization_converges_at_second_order(delta):
    g = np.array([flow_rate(delta, n) for n in (100, 200, 400, 800)])
    ratios = (g[1:-1] - g[:-2]) / (g[2:] - g[1:-1])
    print(f"delta = {delta}: G_N = {g}, successive difference ratios {ratios}")
    # an error h^2 (a + b ln h) gives difference ratios a little below 4
    assert np.all((ratios > 3.0) & (ratios < 4.5))
    # the three-level extrapolation (default cells) against the one from twice the cells
    n0 = 100 if delta <= 20.0 else 200
    g3, g3_fine = extrapolated_flow_rate(delta), extrapolated_flow_rate(delta, 2 * n0)
    print(f"extrapolated: {g3!r}, from twice the cells: {g3_fine!r}")
    assert abs(g3 - g3_fine) <= 1e-5 * g3_fine


def test_free_molecular_limit():
    # collisionless gas: G_fm = (2/(sqrt(pi) d)) [T_0(0) - (T_1(0) - T_1(d))/d], checked
    # against its defining integral (1/sqrt(pi)) int_0^1 int_0^1 T_{-1}(d |y - y'|) dy' dy
    d = 0.05
    inner = quad(lambda y: (2 * abramowitz(0, 0.0) - abramowitz(0, d * y)
                            - abramowitz(0, d * (1 - y))) / d, 0.0, 1.0, epsrel=1e-12)[0]
    assert free_molecular_flow_rate(d) == pytest.approx(inner / SQRT_PI, rel=1e-10)
    # the small-x form of the kernel behind the asymptote: T_{-1}(x) = -ln x - 3 gamma_E/2 + o(1)
    assert abramowitz(-1, 1e-8) + math.log(1e-8) == pytest.approx(-1.5 * np.euler_gamma,
                                                                  abs=1e-6)
    # G -> G_fm, the collision term O(delta ln^2 delta), and G -> the asymptote
    # -(1/sqrt(pi)) ln delta + 3 (1 - gamma_E) / (2 sqrt(pi)) (derived in bgk_poiseuille)
    const = 1.5 * (1.0 - np.euler_gamma) / SQRT_PI
    deltas = [1e-2, 1e-3, 1e-4, 1e-5]
    for x in deltas:
        g = extrapolated_flow_rate(x)
        gap = g - free_molecular_flow_rate(x)
        print(f"delta = {x:g}: G = {g:.6f}, G - G_fm = {gap:.3e}, "
              f"G + ln(delta)/sqrt(pi) = {g + math.log(x) / SQRT_PI:.6f} (asymptote {const:.6f})")
        assert 0.0 < gap <= 0.5 * x * math.log(x) ** 2
    assert g + math.log(x) / SQRT_PI == pytest.approx(const, abs=1e-3)


@pytest.mark.slow
def test_slip_flow_limit_gives_the_bgk_slip_coefficient():
    # G = delta/6 + sigma_p + c/delta + e/delta^2 + ...: fit sigma_p on delta = 25, 50, 100
    deltas = np.array([25.0, 50.0, 100.0])
    excess = np.array([extrapolated_flow_rate(d, 400) - d / 6.0 for d in deltas])
    sigma, c, e = np.linalg.solve(np.c_[np.ones(3), 1 / deltas, 1 / deltas**2], excess)
    print(f"G - delta/6 = {excess}; sigma_p = {sigma:.6f} (Albertoni et al. 1963: "
          f"{SIGMA_P_BGK}), c = {c:.4f}, e = {e:.4f}")
    assert abs(sigma - SIGMA_P_BGK) <= 2e-4


def test_knudsen_minimum():
    res = minimize_scalar(lambda d: extrapolated_flow_rate(d, 50), bounds=(0.5, 2.0),
                          method="bounded", options={"xatol": 1e-3})
    print(f"Knudsen minimum: G = {res.fun:.5f} at delta = {res.x:.3f}")
    assert 0.8 < res.x < 1.4
    assert 1.50 < res.fun < 1.56


# ------------------------------------------------------------------ the package against it
def test_rarefaction_parameter_of_the_package_knudsen_number():
    # delta = p h / (mu sqrt(2 R T)) from the gas itself, against sqrt(pi) / (2 Kn)
    gas = air(2000.0, 300.0)
    h0 = 3e-6
    r_gas = gas.specific_heat_p - gas.specific_heat_v
    delta = gas.mean_pressure * h0 / (gas.viscosity * math.sqrt(2.0 * r_gas * gas.temperature))
    assert _delta(knudsen_number(h0, gas)) == pytest.approx(delta, rel=1e-12)


@pytest.mark.slow
def test_veijola_fit_against_bgk_over_knudsen_001_to_10():
    kn = np.geomspace(0.01, 10.0, 25)
    q_bgk = np.array([6.0 * extrapolated_flow_rate(d) / d for d in _delta(kn)])
    q_fit = poiseuille_flow_factor(kn, "transition")
    dev = q_fit / q_bgk - 1.0
    for k, qb, qf, e in zip(kn, q_bgk, q_fit, dev, strict=True):
        print(f"Kn = {k:8.4f}  Q_BGK = {qb:10.5f}  Q_Veijola = {qf:10.5f}  {100 * e:+6.2f} %")
    worst = int(np.argmax(np.abs(dev)))
    print(f"largest deviation {100 * dev[worst]:+.2f} % at Kn = {kn[worst]:.4f}")
    assert np.max(np.abs(dev)) <= VEIJOLA_STATED_ACCURACY
