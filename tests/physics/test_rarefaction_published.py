"""A published squeeze-film damping model with rarefaction, reproduced.

Reference: M. A. Gallis and J. R. Torczynski, "An improved Reynolds-equation model for gas
damping of microbeam motion", J. Microelectromech. Syst. 13 (2004) 653-659: the damping per
unit length of a long microbeam of width w over a substrate at gap g, moving normal to it at low
frequency, fitted to Navier-Stokes slip-jump and DSMC simulations (diffuse walls),

    Gamma = mu (w/g)^3 [1 + 6 c1 Kn]^-1 [1 + 3 c2 (2g/w) + 3 c3 (2g/w)^2],
    c1 = (1 + 8.834 Kn)/(1 + 5.118 Kn),  c2 = (0.634 + 1.572 Kn)/(1 + 0.537 Kn),
    c3 = (0.445 + 11.20 Kn)/(1 + 5.510 Kn)                          (their eqs. 16-18),

``Kn = l/g``. The coefficients are taken from a public MATLAB transcription of that model
(``mems_fun.m``, "Gallis-Torczynski (DSMC) model ... eqn(16)-(18)", found with the code search;
the paper itself was not readable here). Its first factor is a Poiseuille flow factor,
``Q_GT = 1 + 6 c1 Kn`` (first-order slip 1 + 6 Kn for Kn -> 0), the second the edge
correction.

The package's counterpart: a rigid panel (``translating_panel_force``, series solution) with the
Reynolds model and ``rarefaction="transition"``, i.e. ``mu_eff = mu / Q_pr``,
``Q_pr = 1 + 9.638 Kn^1.159`` (Veijola et al. 1995, stated within 5 % of linearized-Boltzmann
flow rates), open edges (P = 0, no end correction). The panel is made a wide, long beam
(w/g = 1000, length 1000 w) so that the edge bracket of Gallis-Torczynski (kept in the
reference) is within 1 % of 1 for Kn <= 1.5, and the finite length is an exact,
rarefaction-independent factor derived below. What is then
compared is the damping with two independent transition-regime models.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from bgk_poiseuille import SQRT_PI, extrapolated_flow_rate

from skfem_narrowgap import air, translating_panel_force
from skfem_narrowgap.physics.rarefaction import knudsen_number, poiseuille_flow_factor

GAP = 2e-6  # g, m
WIDTH = 1000 * GAP  # w, m (2 mm)
LENGTH = 1000 * WIDTH  # m
TEMPERATURE = 300.0  # K
OMEGA = 1e-3  # rad/s: squeeze number 12 mu w^2 omega/(p g^2) below 1e-4 at every pressure
#: Veijola et al., Sensors and Actuators A 48 (1995) 239: within 5 % of the kinetic flow rate.
VEIJOLA_STATED_ACCURACY = 0.05


def _pressure_for(kn: float) -> float:
    """Pressure (Pa) at which air at 300 K has Kn = l/GAP (l is proportional to 1/p)."""
    return 101325.0 * float(knudsen_number(GAP, air(101325.0, TEMPERATURE))) / kn


def _package_damping(kn: float):
    """(gas, damping coefficient c = Re(i Z / omega), N s/m) of the package's rigid panel."""
    gas = air(_pressure_for(kn), TEMPERATURE)
    z = translating_panel_force(OMEGA, GAP, WIDTH / 2, LENGTH / 2, gas, "reynolds",
                                rarefaction="transition")
    return gas, (1j * z / OMEGA).real  # Z = -i omega c (the Reynolds limit)


def _rectangle_factor(a: float, b: float) -> float:
    """Incompressible Reynolds damping of an a x b plate (P = 0 on all edges) over the strip
    value ``mu a^3 b / g^3``: ``1 - (192/pi^5)(a/b) sum_{m odd} tanh(m pi b/(2a))/m^5``.

    From ``lap P = 12 mu v / g^3`` by the double sine series: ``c = (768 mu a b/(pi^6 g^3))
    sum_{m,n odd} 1/(m^2 n^2 (m^2/a^2 + n^2/b^2))``; the n-sum in closed form with
    ``sum_{n odd} 1/(n^2 + x^2) = pi tanh(pi x/2)/(4 x)`` and ``sum_{n odd} 1/n^2 = pi^2/8``,
    then ``sum_{m odd} 1/m^4 = pi^4/96``.
    """
    m = np.arange(1, 2001, 2, dtype=float)
    return 1.0 - 192.0 / math.pi**5 * (a / b) * float(np.sum(np.tanh(m * math.pi * b / (2 * a))
                                                             / m**5))


def gallis_torczynski_damping(kn, mu: float, width: float, gap: float):
    """Damping per unit length of a long microbeam, N s/m^2 (Gallis and Torczynski 2004)."""
    kn = np.asarray(kn, dtype=float)
    c1 = (1.0 + 8.834 * kn) / (1.0 + 5.118 * kn)
    c2 = (0.634 + 1.572 * kn) / (1.0 + 0.537 * kn)
    c3 = (0.445 + 11.20 * kn) / (1.0 + 5.510 * kn)
    e = 2.0 * gap / width
    return mu * (width / gap) ** 3 / (1.0 + 6.0 * c1 * kn) * (1.0 + 3.0 * c2 * e + 3.0 * c3 * e**2)


@pytest.mark.parametrize("kn", [0.0, 0.01, 0.1, 1.0, 10.0])
def test_panel_damping_is_reynolds_with_the_effective_viscosity(kn):
    # the package's rigid-panel damping against mu_eff a^3 b / g^3 times the rectangle factor
    # derived above, mu_eff = mu / Q_pr: checks that "transition" enters the damping only as
    # the effective viscosity, whatever Kn
    if kn == 0.0:
        gas = air(101325.0, TEMPERATURE)
        z = translating_panel_force(OMEGA, GAP, WIDTH / 2, LENGTH / 2, gas, "reynolds")
        c, q = (1j * z / OMEGA).real, 1.0
    else:
        gas, c = _package_damping(kn)
        assert float(knudsen_number(GAP, gas)) == pytest.approx(kn, rel=1e-12)
        q = poiseuille_flow_factor(kn, "transition")
    ref = gas.viscosity / q * WIDTH**3 * LENGTH / GAP**3 * _rectangle_factor(WIDTH, LENGTH)
    assert c == pytest.approx(ref, rel=1e-8)


#: Kn where the package reproduces Gallis-Torczynski within Veijola's stated 5 % (a scan in
#: steps of 1.17x over 0.005-2 gives at most +4.8 % here); over 0.145 < Kn < 0.38 they differ by
#: more (+5.51 % at Kn = 0.25) and beyond Kn = 1.5 too (-6.1 % at 1.69, -8.0 % at 2), see below.
AGREE = [0.005, 0.01, 0.02, 0.05, 0.1, 0.14, 0.4, 0.5, 0.7, 1.0, 1.5]
APART = [0.15, 0.2, 0.25, 0.3, 0.35, 2.0, 3.0]


@pytest.mark.parametrize("kn", AGREE)
def test_microbeam_damping_against_gallis_torczynski(kn):
    gas, c = _package_damping(kn)
    per_length = c / (LENGTH * _rectangle_factor(WIDTH, LENGTH))
    ref = gallis_torczynski_damping(kn, gas.viscosity, WIDTH, GAP)
    print(f"Kn = {kn}: package {per_length:.6e} N s/m^2, Gallis-Torczynski {ref:.6e}, "
          f"{100 * (per_length / ref - 1):+.2f} %")
    assert abs(per_length / ref - 1.0) <= VEIJOLA_STATED_ACCURACY


@pytest.mark.parametrize("kn", APART)
def test_where_the_two_models_differ_by_more_the_bgk_rate_lies_between_them(kn):
    # Where the damping with Veijola's fit and with the DSMC-based fit differ by more than 5 %,
    # the independent linearized-BGK flow rate (tests/physics/bgk_poiseuille.py) lies between
    # the two flow factors: the difference is the spread of the kinetic data behind the two
    # fits.
    gas, c = _package_damping(kn)
    per_length = c / (LENGTH * _rectangle_factor(WIDTH, LENGTH))
    ref = gallis_torczynski_damping(kn, gas.viscosity, WIDTH, GAP)
    delta = SQRT_PI / (2.0 * kn)
    q_bgk = 6.0 * extrapolated_flow_rate(delta) / delta
    q_gt = 1.0 + 6.0 * kn * (1.0 + 8.834 * kn) / (1.0 + 5.118 * kn)
    q_v = poiseuille_flow_factor(kn, "transition")
    print(f"Kn = {kn}: package/GT - 1 = {100 * (per_length / ref - 1):+.2f} %; Q: Veijola "
          f"{q_v:.4f}, BGK {q_bgk:.4f}, Gallis-Torczynski {q_gt:.4f}")
    assert min(q_v, q_gt) < q_bgk < max(q_v, q_gt)
