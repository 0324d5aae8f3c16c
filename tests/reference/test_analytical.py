"""The Fourier series of sections 3.1-3.3 against independent solutions.

The reference is a 2-D Chebyshev collocation solve of the dimensional narrow gap equation
``P_xx + P_yy + K^2 P = -Q W`` (eq. 13) on the rectangle, with ``P = 0`` on the edges: a
tensor-product spectral discretisation, solved by fast diagonalisation, integrated with
Clenshaw-Curtis weights. It never uses the Fourier decomposition. K^2 and Q come from
``gap_coefficients`` (B and n are tested in physics/test_narrow_gap.py).
"""

import functools
import math
import warnings

import numpy as np
import pytest

from skfem_narrowgap.physics.gas import PAPER_AIR
from skfem_narrowgap.physics.narrow_gap import Model, gap_coefficients, shear_wave_number
from skfem_narrowgap.reference.analytical import (
    rigid_panel_loads,
    rigid_panel_pressure,
    rotating_panel_moment,
    rotating_panel_pressure,
    rotation_about_axis,
    translating_panel_force,
    translating_panel_pressure,
)
from skfem_narrowgap.reference.series import SeriesTruncationWarning

GAS = PAPER_AIR
MODELS = [m.value for m in Model]


# ------------------------------------------------------------------------------------------
# Independent reference: 2-D Chebyshev collocation


def cheb(n):
    """Chebyshev points cos(pi j/n), j = 0..n, and differentiation matrix (Trefethen 2000)."""
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.r_[2.0, np.ones(n - 1), 2.0] * (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    return d - np.diag(d.sum(axis=1)), x


def clenshaw_curtis(n):
    """Weights for int_{-1}^{1} on the points cos(pi j/n), n even."""
    theta = np.pi * np.arange(n + 1) / n
    w = np.zeros(n + 1)
    v = np.ones(n - 1)
    w[0] = w[n] = 1.0 / (n**2 - 1)
    for k in range(1, n // 2):
        v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k * k - 1)
    v -= np.cos(n * theta[1:-1]) / (n**2 - 1)
    w[1:-1] = 2.0 * v / n
    return w


def gap_K2_Q(omega, h0, model):
    b, n = gap_coefficients(omega, h0, GAS, model)
    k2 = omega**2 * GAS.gamma / (GAS.speed_of_sound**2 * n * b)
    q = GAS.density * omega**2 / (h0 * b)
    return complex(k2), complex(q)


@functools.cache
def _cheb_dirichlet(n):
    """Points, Clenshaw-Curtis weights and the eigen-decomposition of the Chebyshev second
    derivative with Dirichlet rows/columns removed: D2 = V diag(lam) V^-1 (real spectrum)."""
    d, s = cheb(n)
    d2 = (d @ d)[1:-1, 1:-1]
    lam, v = np.linalg.eig(d2)
    assert np.all(np.abs(lam.imag) < 1e-8 * np.abs(lam).max())
    lam, v = lam.real, v.real
    return s, clenshaw_curtis(n), lam, v, np.linalg.inv(v)


class Reference:
    """2-D Chebyshev solution for the wall motion W(x, y) (m) on ``|x| <= lx, |y| <= ly``.

    ``(D2/lx^2) P + P (D2/ly^2)^T + K^2 P = -Q W`` on the interior nodes, solved by
    diagonalising the 1-D operators (fast diagonalisation; not the Fourier modes of the
    series, which are the eigenfunctions of the continuous operator).
    """

    def __init__(self, omega, h0, lx, ly, model, wall, n=48):
        k2, q = gap_K2_Q(omega, h0, model)
        s, w, lam, v, vinv = _cheb_dirichlet(n)
        self.x, self.y = lx * s, ly * s
        xx, yy = np.meshgrid(self.x[1:-1], self.y[1:-1], indexing="ij")
        rhs = -q * wall(xx, yy) * np.ones_like(xx)
        hat = vinv @ rhs @ vinv.T
        hat /= lam[:, None] / lx**2 + lam[None, :] / ly**2 + k2
        self.P = np.zeros((n + 1, n + 1), dtype=complex)
        self.P[1:-1, 1:-1] = v @ hat @ v.T
        self.X, self.Y = np.meshgrid(self.x, self.y, indexing="ij")
        self.wx, self.wy = lx * w, ly * w

    def integral(self, f=1.0):
        return self.wx @ (f * self.P) @ self.wy


# (label, omega rad/s, h0 m, lx m, ly m, Chebyshev n)
CASES = [
    ("paper translating 3 mm", 2 * np.pi * 3.2, 3e-3, 0.49, 0.49, 48),
    ("paper translating 50 mm", 2 * np.pi * 7.6, 50e-3, 0.49, 0.49, 48),
    ("paper rotating 3 mm", 2 * np.pi * 1.4, 3e-3, 0.835, 0.645, 48),
    ("tiny s", 2 * np.pi * 10.0, 1e-5, 0.49, 0.3, 96),
    ("high squeeze number", 2 * np.pi * 100.0, 5e-5, 0.3, 0.5, 96),
    ("acoustic, a < 1", 2 * np.pi * 300.0, 10e-3, 0.49, 0.3, 48),
    ("complex omega", 2 * np.pi * 1.5 * (1 + 0.15j), 4e-3, 0.835, 0.645, 48),
]

MOTIONS = {  # name: (kwargs, W(x, y) per unit amplitude)
    "w": ({"w": 1.0}, lambda x, y: 1.0 + 0 * x),
    "alpha": ({"alpha": 1.0}, lambda x, y: x),
    "beta": ({"beta": 1.0}, lambda x, y: y),
}


def test_reference_solver_is_converged():
    _, om, h0, lx, ly, n = CASES[2]
    for name in ("w", "alpha"):
        wall = MOTIONS[name][1]
        ra = Reference(om, h0, lx, ly, "viscothermal", wall, n)
        rb = Reference(om, h0, lx, ly, "viscothermal", wall, n + 16)
        a = ra.integral(ra.X if name == "alpha" else 1.0)
        b = rb.integral(rb.X if name == "alpha" else 1.0)
        assert abs(a - b) <= 1e-10 * abs(b)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
@pytest.mark.slow
def test_series_matches_2d_chebyshev(case, model):
    _, om, h0, lx, ly, n = case
    loads = {
        "w": translating_panel_force(om, h0, lx, ly, GAS, model),
        "alpha": rotating_panel_moment(om, h0, lx, ly, GAS, model),
        "beta": rigid_panel_loads(om, h0, lx, ly, GAS, model, beta=1.0)[2],
    }
    for name, (kw, wall) in MOTIONS.items():
        ref = Reference(om, h0, lx, ly, model, wall, n)
        lever = {"w": 1.0, "alpha": ref.X, "beta": ref.Y}[name]
        want = ref.integral(lever)
        assert abs(loads[name] - want) <= 1e-8 * abs(want), name
        p = rigid_panel_pressure(ref.X, ref.Y, om, h0, lx, ly, GAS, model, **kw)
        assert np.max(np.abs(p - ref.P)) <= 1e-6 * np.max(np.abs(ref.P)), name


def test_cases_cover_small_and_large_shear_wave_numbers():
    s = [float(shear_wave_number(abs(c[1]), c[2], GAS)) for c in CASES]
    assert min(s) < 0.05 and max(s) > 50


@pytest.mark.parametrize("x_axis", [0.3, -0.835, 1.2])
def test_rotation_about_arbitrary_x_axis(x_axis):
    om, h0, lx, ly = 2 * np.pi * 1.7, 4e-3, 0.835, 0.645
    for model in ("viscothermal", "inviscid"):
        f, m = rotation_about_axis(om, h0, lx, ly, GAS, model, x_axis=x_axis)
        ref = Reference(om, h0, lx, ly, model, lambda x, y: x - x_axis)
        f_ref, m_ref = ref.integral(), ref.integral(ref.X - x_axis)
        assert abs(f - f_ref) <= 1e-8 * abs(f_ref)
        assert abs(m - m_ref) <= 1e-8 * abs(m_ref)
        # the pressure by superposition (eq. 31)
        p = rigid_panel_pressure(ref.X, ref.Y, om, h0, lx, ly, GAS, model, w=-x_axis,
                                 alpha=1.0)
        assert np.max(np.abs(p - ref.P)) <= 1e-6 * np.max(np.abs(ref.P))


def test_rotation_about_arbitrary_y_axis():
    om, h0, lx, ly, y_axis = 2 * np.pi * 2.3, 6e-3, 0.49, 0.7, -0.2
    f, m = rotation_about_axis(om, h0, lx, ly, GAS, "viscothermal", y_axis=y_axis)
    ref = Reference(om, h0, lx, ly, "viscothermal", lambda x, y: y - y_axis)
    assert abs(f - ref.integral()) <= 1e-8 * abs(f)
    assert abs(m - ref.integral(ref.Y - y_axis)) <= 1e-8 * abs(m)


# ------------------------------------------------------------------------------------------
# Limits


def blech_double_series(omega, h0, lx, ly, n_odd=1500):
    """Classical squeeze-film force of a rectangular plate (Blech 1983; Darling et al. 1998).

    Linearised isothermal Reynolds equation with the squeeze number
    (``K^2 = -12 i mu omega / (p_0 h0^2)``), solved by a double cosine series over odd (m, n):
    ``F/w = lx ly Q sum c_m^2 c_n^2 / ((m pi/2 lx)^2 + (n pi/2 ly)^2 - K^2)``, which for
    ``K^2 -> 0`` is Blech's ``-i omega 768 mu W^3 L / (pi^6 h0^3) sum 1 / (m^2 n^2 (m^2 +
    (W/L)^2 n^2))`` (W = 2 lx, L = 2 ly). Truncated at ``n_odd`` odd indices each way (tail
    about 1e-9 relative).
    """
    mu, p0 = GAS.viscosity, GAS.mean_pressure
    k2 = -12j * mu * omega / (p0 * h0**2)
    q = -12j * mu * omega / h0**3  # rho_0 omega^2 / (h0 B) with B = i s^2 / 12
    j = 2.0 * np.arange(n_odd) + 1.0
    c2 = (4.0 / (np.pi * j)) ** 2
    lam = (np.pi * j / 2.0) ** 2
    denom = lam[:, None] / lx**2 + lam[None, :] / ly**2 - k2
    return lx * ly * q * np.sum(c2[:, None] * c2[None, :] / denom)


@pytest.mark.parametrize("lx, ly, f_hz", [(0.49, 0.49, 0.01), (0.835, 0.645, 0.01),
                                          (0.3, 0.5, 50.0)])
def test_reynolds_limit_against_classical_squeeze_film(lx, ly, f_hz):
    om, h0 = 2 * np.pi * f_hz, 1e-4
    z = translating_panel_force(om, h0, lx, ly, GAS, "reynolds")
    ref = blech_double_series(om, h0, lx, ly)
    assert abs(z - ref) <= 1e-7 * abs(ref)
    # s -> 0: the full viscothermal model tends to it (B = i s^2/12 (1 - i s^2/10 ...))
    if f_hz < 1:
        assert float(shear_wave_number(om, h0, GAS)) < 1e-2
        zv = translating_panel_force(om, h0, lx, ly, GAS, "viscothermal")
        assert abs(zv - ref) <= 1e-5 * abs(ref)


def test_reynolds_long_strip_parabola():
    """a >> 1: the 1-D strip. Reynolds: P = (Q/K^2)(cos(K x)/cos(K lx) - 1), which for
    K -> 0 is the parabola 6 mu (-i omega) (lx^2 - x^2) / h0^3; c = mu W^3 L / h0^3."""
    om, h0, lx = 2 * np.pi * 0.01, 1e-4, 0.1
    mu, p0 = GAS.viscosity, GAS.mean_pressure
    k = np.sqrt(-12j * mu * om / (p0 * h0**2))
    q = -12j * mu * om / h0**3
    x = np.linspace(-lx, lx, 9)
    strip = q / k**2 * (np.cos(k * x) / np.cos(k * lx) - 1)
    parabola = -1j * om * 6 * mu * (lx**2 - x**2) / h0**3
    assert np.max(np.abs(strip - parabola)) <= 1e-4 * np.max(np.abs(parabola))
    for a in (1e3, 1e6):
        ly = a * lx
        p = translating_panel_pressure(x, 0.0, om, h0, lx, ly, GAS, "reynolds")
        assert np.max(np.abs(p - strip)) <= 1e-10 * np.max(np.abs(strip))
        z = translating_panel_force(om, h0, lx, ly, GAS, "reynolds")
        f_strip = 2 * ly * q / k**2 * (2 * np.tan(k * lx) / k - 2 * lx)
        # end effects reduce the strip value by O(lx/ly)
        assert 0 < (1 - z / f_strip).real <= 1 / a and abs((z / f_strip).imag) <= 1 / a
        c = mu * (2 * lx) ** 3 * (2 * ly) / h0**3
        assert abs(z / (-1j * om * c) - 1) <= 1 / a + 1e-4


def test_inviscid_incompressible_added_mass():
    """k -> 0, B = 1: Z = omega^2 m_a with m_a = rho_0 / h0 int phi dA, -lap phi = 1."""
    om, h0, lx = 1e-3, 3e-3, 0.49
    rho = GAS.density
    # long strip: phi = (lx^2 - x^2)/2, m_a = (4/3) rho lx^3 ly / h0
    ly = 1e6 * lx
    z = translating_panel_force(om, h0, lx, ly, GAS, "inviscid")
    assert abs(z / om**2 / (4 / 3 * rho * lx**3 * ly / h0) - 1) <= 1e-6
    # square: int phi dA = J/4, J = 0.1406 (2 lx)^4 the torsion constant of a square
    # (Timoshenko & Goodier, Theory of Elasticity, table of k_1 for b/a = 1: 0.141)
    z = translating_panel_force(om, h0, lx, lx, GAS, "inviscid")
    k1 = (z / om**2) * 4 * h0 / (rho * (2 * lx) ** 4)
    assert abs(z.imag) <= 1e-12 * abs(z)
    assert k1.real == pytest.approx(0.1406, abs=1e-4)


@pytest.mark.parametrize("model", ["reynolds", "viscothermal"])
def test_gas_spring_limit_of_large_squeeze_number(model):
    """|K| l >> 1: the gas cannot escape; P = -n p_0 W / h0 inside (polytropic compression)."""
    lx, ly, h0, om = 1e-3, 0.7e-3, 0.3e-6, 2 * np.pi * 1e6  # a MEMS plate, kappa' ~ 1e5
    _, n = gap_coefficients(om, h0, GAS, model)
    spring = -n * GAS.mean_pressure / h0
    p = translating_panel_pressure([0.0, 0.3 * lx], [0.0, -0.5 * ly], om, h0, lx, ly, GAS,
                                   model)
    assert np.all(np.abs(p / spring - 1) <= 1e-12)
    z = translating_panel_force(om, h0, lx, ly, GAS, model)
    # edge layers P = spring (1 - exp(-nu d)), nu = sqrt(-K^2), leak 1/nu per unit length of
    # the perimeter 4 (lx + ly): 1 - F/F_spring = (lx + ly)/(nu lx ly) (1 + O(1/(nu l)))
    nu = np.sqrt(-gap_K2_Q(om, h0, model)[0])
    leak = 1 - z / (4 * lx * ly * spring)
    assert abs(leak * nu * lx * ly / (lx + ly) - 1) <= 5e-3


def test_loss_and_added_mass_signs():
    """exp(i omega t): Z = omega^2 m_a - i omega c with m_a > 0, c > 0 (real omega)."""
    om = 2 * np.pi * np.array([1.0, 3.0, 10.0])
    for h0 in (3e-3, 50e-3):
        for z in (translating_panel_force(om, h0, 0.49, 0.49),
                  rotating_panel_moment(om, h0, 0.835, 0.645)):
            assert np.all(z.real > 0) and np.all(z.imag < 0)


# ------------------------------------------------------------------------------------------
# The paper's formulas: g^2 against g^3, and the sign of eq. (26)


def paper_force_eq20(omega, h0, lx, ly, model, g_power, n_terms=4000):
    """Eq. (20) as transcribed, F = X lx ly (...), with ``g**g_power`` and X = p_0 (README 3).

    Per unit wall displacement: h = w / h0 = 1 / h0.
    """
    b, n = gap_coefficients(omega, h0, GAS, model)
    k, g, a, gam, h = omega * h0 / GAS.speed_of_sound, h0 / lx, ly / lx, GAS.gamma, 1 / h0
    q = 2.0 * np.arange(n_terms) + 1.0
    d = np.sqrt((q * np.pi * a / 2) ** 2 - k**2 * a**2 * gam / (g**2 * n * b))
    s = np.sum((1 - np.tanh(d) / d) / (q**2 * d**2))
    return (32 * k**2 * gam * h * a**2 / (np.pi**2 * g**g_power * b) * s
            * GAS.mean_pressure * lx * ly)


def paper_pressure_eq26(x, y, omega, h0, lx, ly, sign, n_terms=20000):
    """Eq. (26) with a given sign function of q (q even), times p_0, for alpha = 1 rad.

    ``cosh(D y)/cosh(D)`` is evaluated as ``exp(D(|y|-1)) (1 + exp(-2D|y|)) / (1 + exp(-2D))``
    so that the 20000 terms do not overflow.
    """
    b, n = gap_coefficients(omega, h0, GAS, "viscothermal")
    k, g, a, gam = omega * h0 / GAS.speed_of_sound, h0 / lx, ly / lx, GAS.gamma
    q = 2.0 * np.arange(1, n_terms + 1)
    d = np.sqrt((q * np.pi * a / 2) ** 2 - k**2 * a**2 * gam / (g**2 * n * b))
    u, v = x / lx, abs(y / ly)
    ratio = np.exp(d * (v - 1)) * (1 + np.exp(-2 * d * v)) / (1 + np.exp(-2 * d))
    terms = sign(q) / (q * d**2) * (1 - ratio) * np.sin(q * np.pi * u / 2)
    return 4 * k**2 * gam * a**2 / (np.pi * g**3 * b) * np.sum(terms) * GAS.mean_pressure


def test_eq20_needs_g_squared_not_g_cubed():
    om, h0, lx, ly = 2 * np.pi * 3.2, 3e-3, 0.49, 0.49
    ref = Reference(om, h0, lx, ly, "viscothermal", MOTIONS["w"][1]).integral()
    g2 = paper_force_eq20(om, h0, lx, ly, "viscothermal", 2)
    g3 = paper_force_eq20(om, h0, lx, ly, "viscothermal", 3)
    assert abs(g2 - ref) <= 1e-6 * abs(ref)
    assert g3 / ref == pytest.approx(lx / h0, rel=1e-6)  # off by 1/g = 163
    assert abs(translating_panel_force(om, h0, lx, ly) - g2) <= 1e-6 * abs(ref)


def test_eq28_g_cubed_and_eq26_sign():
    om, h0, lx, ly = 2 * np.pi * 1.4, 3e-3, 0.835, 0.645
    ref = Reference(om, h0, lx, ly, "viscothermal", MOTIONS["alpha"][1])
    # eq. (28): same series over even q with g^3, times p0 lx^2 ly
    b, n = gap_coefficients(om, h0, GAS, "viscothermal")
    k, g, a, gam = om * h0 / GAS.speed_of_sound, h0 / lx, ly / lx, GAS.gamma
    q = 2.0 * np.arange(1, 4001)
    d = np.sqrt((q * np.pi * a / 2) ** 2 - k**2 * a**2 * gam / (g**2 * n * b))
    m28 = (32 * k**2 * gam * a**2 / (np.pi**2 * g**3 * b)
           * np.sum((1 - np.tanh(d) / d) / (q**2 * d**2)) * GAS.mean_pressure * lx**2 * ly)
    m_ref = ref.integral(ref.X)
    assert abs(m28 - m_ref) <= 1e-6 * abs(m_ref)
    # eq. (26): (-1)^(q/2+1) reproduces the independent solution; the transcribed
    # (-1)^((q-1)/2), read as a principal complex power, is i^(q-1) = i (-1)^(q/2+1): it
    # gives i times the pressure (a 90 degree phase error), (-1)^(q/2) gives its negative
    i, j = 12, 30
    x, y = ref.X[i, j], ref.Y[i, j]
    scale = np.max(np.abs(ref.P))
    right = paper_pressure_eq26(x, y, om, h0, lx, ly, lambda q: (-1.0) ** (q / 2 + 1))
    transcribed = paper_pressure_eq26(x, y, om, h0, lx, ly,
                                      lambda q: (-1.0 + 0j) ** ((q - 1) / 2))
    flipped = paper_pressure_eq26(x, y, om, h0, lx, ly, lambda q: (-1.0) ** (q / 2))
    assert abs(right - ref.P[i, j]) <= 1e-6 * scale
    assert abs(transcribed - 1j * ref.P[i, j]) <= 1e-6 * scale
    assert abs(flipped + ref.P[i, j]) <= 1e-6 * scale
    assert abs(rotating_panel_pressure(x, y, om, h0, lx, ly) - right) <= 1e-6 * abs(right)


# ------------------------------------------------------------------------------------------
# Symmetry, quadrature, superposition


def test_symmetries():
    om, h0, lx, ly = 2 * np.pi * 2.0, 5e-3, 0.835, 0.645
    x = np.array([0.1, 0.4, 0.8]) * lx
    y = np.array([0.05, 0.5, 0.95])[:, None] * ly
    ph = translating_panel_pressure(x, y, om, h0, lx, ly)
    pr = rotating_panel_pressure(x, y, om, h0, lx, ly)
    pb = rigid_panel_pressure(x, y, om, h0, lx, ly, beta=1.0)
    tol = 1e-13 * np.abs(ph).max()
    assert np.allclose(translating_panel_pressure(-x, y, om, h0, lx, ly), ph, rtol=0, atol=tol)
    assert np.allclose(translating_panel_pressure(x, -y, om, h0, lx, ly), ph, rtol=0, atol=tol)
    tol = 1e-13 * np.abs(pr).max()
    assert np.allclose(rotating_panel_pressure(-x, y, om, h0, lx, ly), -pr, rtol=0, atol=tol)
    assert np.allclose(rotating_panel_pressure(x, -y, om, h0, lx, ly), pr, rtol=0, atol=tol)
    assert np.all(rotating_panel_pressure(0.0, y, om, h0, lx, ly) == 0)
    assert np.allclose(rigid_panel_pressure(x, -y, om, h0, lx, ly, beta=1.0), -pb, rtol=0,
                       atol=1e-13 * np.abs(pb).max())
    # edges: P = 0 (eq. 17)
    edge = translating_panel_pressure([lx, -lx, 0.0, 0.3], [0.1, 0.2, ly, -ly], om, h0, lx, ly)
    assert np.all(edge == 0)
    # rotation about y = 0 is the rotation about x = 0 of the panel turned by 90 degrees
    mb = rigid_panel_loads(om, h0, lx, ly, beta=1.0)[2]
    assert mb == pytest.approx(rotating_panel_moment(om, h0, ly, lx), rel=1e-13)
    assert np.allclose(pb, rotating_panel_pressure(y, x, om, h0, ly, lx), rtol=1e-12)


def test_load_matrix_is_diagonal_and_linear():
    om, h0, lx, ly = 2 * np.pi * 2.0, 5e-3, 0.835, 0.645
    w, alpha, beta = 1e-3 * (1 + 2j), 2e-3, -3e-3j
    f, ma, mb = rigid_panel_loads(om, h0, lx, ly, w=w, alpha=alpha, beta=beta)
    assert f == pytest.approx(w * translating_panel_force(om, h0, lx, ly), rel=1e-14)
    assert ma == pytest.approx(alpha * rotating_panel_moment(om, h0, lx, ly), rel=1e-14)
    assert mb == pytest.approx(beta * rotating_panel_moment(om, h0, ly, lx), rel=1e-14)
    # off-diagonal terms vanish: the moments of the heave pressure and the force of a rotation
    g, wg = np.polynomial.legendre.leggauss(40)
    xx, yy = np.meshgrid(lx * g, ly * g, indexing="ij")
    wgt = np.outer(wg, wg) * lx * ly
    ph = translating_panel_pressure(xx, yy, om, h0, lx, ly)
    pr = rotating_panel_pressure(xx, yy, om, h0, lx, ly)
    scale = abs(np.sum(wgt * ph)) * lx
    for off in (np.sum(wgt * xx * ph), np.sum(wgt * yy * ph), np.sum(wgt * pr) * lx,
                np.sum(wgt * yy * pr)):
        assert abs(off) <= 1e-12 * scale
    assert rigid_panel_loads(om, h0, lx, ly) == (0, 0, 0)


@pytest.mark.parametrize("model", ["viscothermal", "reynolds"])
def test_gauss_quadrature_of_pressure_equals_load(model):
    om, h0, lx, ly = 2 * np.pi * 1.4, 3e-3, 0.835, 0.645
    g, wg = np.polynomial.legendre.leggauss(48)
    xx, yy = np.meshgrid(lx * g, ly * g, indexing="ij")
    wgt = np.outer(wg, wg) * lx * ly
    f = np.sum(wgt * translating_panel_pressure(xx, yy, om, h0, lx, ly, GAS, model, w=2.0))
    m = np.sum(wgt * xx * rotating_panel_pressure(xx, yy, om, h0, lx, ly, GAS, model))
    assert f == pytest.approx(2.0 * translating_panel_force(om, h0, lx, ly, GAS, model),
                              rel=1e-10)
    assert m == pytest.approx(rotating_panel_moment(om, h0, lx, ly, GAS, model), rel=1e-10)


# ------------------------------------------------------------------------------------------
# Complex frequency, arrays


@pytest.mark.parametrize("model", MODELS)
def test_complex_omega_is_analytic_continuation(model):
    """Cauchy-Riemann: dZ/domega along the real and the imaginary direction agree."""
    om0, h0, lx, ly = 2 * np.pi * 1.6 + 1.5j, 3e-3, 0.835, 0.645
    for fun in (translating_panel_force, rotating_panel_moment):
        h = 1e-3 * abs(om0)
        d_re = (fun(om0 + h, h0, lx, ly, GAS, model) - fun(om0 - h, h0, lx, ly, GAS, model)) / (
            2 * h)
        d_im = (fun(om0 + 1j * h, h0, lx, ly, GAS, model)
                - fun(om0 - 1j * h, h0, lx, ly, GAS, model)) / (2j * h)
        assert abs(d_re - d_im) <= 1e-6 * abs(d_re)
        # Taylor expansion from the real axis to omega = om0.real + 1.5i
        r = om0.real
        z0, zp, zm = (fun(r + e, h0, lx, ly, GAS, model) for e in (0.0, 1e-2, -1e-2))
        d1, d2 = (zp - zm) / 2e-2, (zp - 2 * z0 + zm) / 1e-4
        taylor = z0 + d1 * 0.1j + d2 * (0.1j) ** 2 / 2
        zc = fun(r + 0.1j, h0, lx, ly, GAS, model)
        assert abs(zc - taylor) <= 1e-5 * abs(zc)


def test_reflection_symmetry_in_complex_plane():
    """A real time signal: Z(-conj(omega)) = conj(Z(omega))."""
    om = 2 * np.pi * 1.6 + 2.5j
    z = translating_panel_force(om, 3e-3, 0.49, 0.49)
    assert translating_panel_force(-np.conj(om), 3e-3, 0.49, 0.49) == pytest.approx(
        np.conj(z), rel=1e-13)


def test_arrays_of_omega_and_broadcasting():
    om = 2 * np.pi * np.linspace(0.5, 20.0, 7)
    z = translating_panel_force(om, 4e-3, 0.49, 0.49)
    m = rotating_panel_moment(om, 4e-3, 0.835, 0.645)
    assert z.shape == om.shape and m.shape == om.shape
    for k, o in enumerate(om):
        assert z[k] == pytest.approx(translating_panel_force(o, 4e-3, 0.49, 0.49), rel=1e-14)
        assert m[k] == pytest.approx(rotating_panel_moment(o, 4e-3, 0.835, 0.645), rel=1e-14)
    p = translating_panel_pressure(0.1, np.array([0.0, 0.2]), om[:, None], 4e-3, 0.49, 0.49)
    assert p.shape == (7, 2)
    assert p[3, 1] == pytest.approx(translating_panel_pressure(0.1, 0.2, om[3], 4e-3, 0.49,
                                                               0.49), rel=1e-14)
    assert isinstance(translating_panel_force(10.0, 4e-3, 0.49, 0.49), complex)


# ------------------------------------------------------------------------------------------
# Truncation control


def test_tolerance_is_met():
    om, h0, lx, ly = 2 * np.pi * 3.0, 3e-3, 0.49, 0.3
    exact_f = translating_panel_force(om, h0, lx, ly, tol=1e-14)
    # points near an edge and a corner need many terms (slow exp(-q lambda) decay)
    x = np.array([0.0, 0.3, 0.48, lx * (1 - 1e-4)])
    y = np.array([0.0, 0.299, 0.1, ly * (1 - 1e-4)])
    exact_p = translating_panel_pressure(x, y, om, h0, lx, ly, tol=1e-14)
    for tol in (1e-2, 1e-5, 1e-9):
        f = translating_panel_force(om, h0, lx, ly, tol=tol)
        assert abs(f - exact_f) <= tol * abs(exact_f)
        p = translating_panel_pressure(x, y, om, h0, lx, ly, tol=tol)
        assert np.all(np.abs(p - exact_p) <= tol * np.abs(exact_p).max())
        assert p[-1] != exact_p[-1]  # the corner point was really cut earlier


def test_term_cap_warns_with_the_numbers():
    om, h0, lx, ly = 2 * np.pi * 3.0, 3e-3, 0.49, 0.49
    with pytest.warns(SeriesTruncationWarning, match=r"cap of 3 terms.*tol = 1\.0e-12"):
        f3 = translating_panel_force(om, h0, lx, ly, max_terms=3)
    f = translating_panel_force(om, h0, lx, ly)
    assert f3 != f and abs(f3 - f) < 1e-3 * abs(f)  # the closed-form part is already in
    # a point 1e-9 from a corner needs more terms than allowed
    with pytest.warns(SeriesTruncationWarning, match="cap of 1000 terms"):
        translating_panel_pressure(lx * (1 - 1e-9), ly * (1 - 1e-9), om, h0, lx, ly,
                                   max_terms=1000)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        translating_panel_force(om, h0, lx, ly)
        translating_panel_pressure(lx * (1 - 1e-3), ly * (1 - 1e-3), om, h0, lx, ly)


# ------------------------------------------------------------------------------------------
# Bad input


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"h0": 0.0}, "h0"),
        ({"h0": -1e-3}, "h0"),
        ({"lx": 0.0}, "lx"),
        ({"ly": math.nan}, "ly"),
        ({"omega": math.nan}, "omega"),
        ({"omega": 0.0}, "omega"),
        ({"omega": -3.0}, "omega"),
        ({"tol": 0.0}, "tol"),
        ({"tol": 1.5}, "tol"),
        ({"model": "navier-stokes"}, "model"),
        ({"max_terms": 0}, "max_terms"),
    ],
)
def test_bad_input_raises(kwargs, match):
    args = {"omega": 10.0, "h0": 3e-3, "lx": 0.49, "ly": 0.49, "tol": 1e-12,
            "model": "viscothermal"}
    max_terms = kwargs.pop("max_terms", 100)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        translating_panel_force(args["omega"], args["h0"], args["lx"], args["ly"], GAS,
                                args["model"], args["tol"], max_terms=max_terms)
    with pytest.raises(ValueError, match=match):
        translating_panel_pressure(0.0, 0.0, args["omega"], args["h0"], args["lx"], args["ly"],
                                   GAS, args["model"], tol=args["tol"], max_terms=max_terms)


def test_bad_points_amplitudes_and_axes():
    with pytest.raises(ValueError, match="x must lie on the panel"):
        translating_panel_pressure(0.5, 0.0, 10.0, 3e-3, 0.49, 0.49)
    with pytest.raises(ValueError, match="y"):
        rotating_panel_pressure(0.0, np.nan, 10.0, 3e-3, 0.49, 0.49)
    with pytest.raises(ValueError, match="alpha"):
        rigid_panel_loads(10.0, 3e-3, 0.49, 0.49, alpha=np.inf)
    with pytest.raises(ValueError, match="exactly one"):
        rotation_about_axis(10.0, 3e-3, 0.49, 0.49)
    with pytest.raises(ValueError, match="exactly one"):
        rotation_about_axis(10.0, 3e-3, 0.49, 0.49, x_axis=0.1, y_axis=0.1)
    with pytest.raises(ValueError, match="x_axis"):
        rotation_about_axis(10.0, 3e-3, 0.49, 0.49, x_axis=np.nan)
    with pytest.raises(TypeError, match="gas"):
        translating_panel_force(10.0, 3e-3, 0.49, 0.49, gas="air")
