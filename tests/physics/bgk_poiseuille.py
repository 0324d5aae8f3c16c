"""Plane Poiseuille flow of a rarefied gas: the linearized BGK equation, solved here.

An independent reference for the transition-regime flow factor of
:mod:`skfem_narrowgap.physics.rarefaction`: nothing here imports the package.

**The problem.** Gas between plates at y' = 0 and y' = h, diffusely reflecting, at rest, driven
by a small pressure gradient along x, ``xi = (h/p) dp/dx``. With the most probable speed
``v0 = sqrt(2 R T)``, the molecular velocity ``c`` in units of v0, ``y = y'/h`` and the
rarefaction parameter

    delta = p h / (mu v0)    ( = sqrt(pi) / (2 Kn)  for Kn = l/h, l = (mu/p) sqrt(pi R T/2) ),

the BGK collision frequency ``p/mu`` (so that the model has the viscosity mu) and the
distribution ``f = f_M (1 + x xi + xi c_x Y(y, c_y))`` turn the linearized BGK equation into

    c_y dY/dy + delta Y = 2 delta u(y) - 1,        u = U / (xi v0),
    u(y) = (1 / (2 sqrt(pi))) * integral exp(-c^2) Y(y, c) dc     (over c_y = c in R),

(the factor 1/2 is the c_x^2 moment over c_x, c_z), with ``Y = 0`` for molecules leaving a
wall (``c > 0`` at y = 0, ``c < 0`` at y = 1): diffuse reflection with the wall's zero mean
velocity. Integrating along the characteristics, ``Y(y, c) = int_0^y (2 delta u - 1)(y')
exp(-delta (y - y')/c) dy' / c`` for c > 0 (and the mirror for c < 0), and the c-integral
gives the classical integral equation (Cercignani's form, kernel the Abramowitz function)

    u(y) = (1 / (2 sqrt(pi))) int_0^1 T_{-1}(delta |y - y'|) (2 delta u(y') - 1) dy',
    T_n(x) = int_0^oo c^n exp(-c^2 - x/c) dc,   dT_n/dx = -T_{n-1}.

The reduced flow rate (Sharipov and Seleznev's normalization, J. Phys. Chem. Ref. Data 27
(1998) 657) is ``G = -2 int_0^1 u dy``: the mass flow per unit width is
``M = -G h^2 p' / v0`` (p' = dp/dx). The Navier-Stokes solution with no slip,
``u = (delta/2)(y^2 - y)``, gives ``G = delta/6``, so the Poiseuille flow factor of the
Reynolds equation (the ratio of the rarefied to the continuum flow rate) is

    Q_pr = 6 G(delta) / delta.

**The numerics.** Nystrom / product integration: u piecewise linear on N uniform cells,
collocated at the N + 1 nodes; the kernel integrals over each cell are exact, in terms of
T_0 and T_1 (``int s T_{-1}(delta s) ds = -(s/delta) T_0 - T_1/delta^2``), so the log
singularity of T_{-1} at 0 costs nothing. On the uniform grid they need T_0 and T_1 at the
N + 1 distances k h only. T_n itself is the trapezoidal rule in ``t = ln c``, which converges
geometrically (the integrand is analytic in the strip |Im t| < pi/4: error about
``exp(-pi^2 / (2 dt))``, below rounding for dt = 0.05). The Navier-Stokes parabola is taken
out of u in closed form (see :func:`flow_rate`), so that only the Knudsen layers need the
grid. G is then the exact integral of the piecewise linear remainder; its error is
``h^2 (a + b ln h)``, removed by extrapolation from N, 2N and 4N cells
(:func:`extrapolated_flow_rate`).
"""

from __future__ import annotations

import math

import numpy as np

SQRT_PI = math.sqrt(math.pi)
#: BGK viscous slip coefficient for diffuse walls, in units of l_e = mu v0 / p (Albertoni,
#: Cercignani and Gotusso, "Numerical evaluation of the slip coefficient", Phys. Fluids 6
#: (1963) 993): the slip velocity is ``SIGMA_P_BGK * l_e * du/dn``; 1.1467 in units of l.
SIGMA_P_BGK = 1.01619

_DT = 0.05  # step in t = ln c for T_n

_T = np.arange(-40.0, 4.0 + 1e-12, _DT)  # t = ln c; e^(2*4) = 2981: exp(-2981) is nothing


def abramowitz(n: int, x) -> np.ndarray:
    """Abramowitz function ``T_n(x) = int_0^oo c^n exp(-c^2 - x/c) dc``, n >= 0 and x >= 0, or
    n = -1 and x > 1e-15 (the integrand then needs -40 < ln c).

    Trapezoidal rule in ``t = ln c`` (step 0.05 over -40 < t < 4): geometric convergence,
    relative error about 1e-13 (checked against ``scipy.integrate.quad`` in the tests).
    """
    x = np.asarray(x, dtype=float)
    c = np.exp(_T)
    out = np.empty(x.shape)
    flat, res = x.ravel(), out.ravel()
    for start in range(0, flat.size, 4096):  # chunks: at most 4096 x 881 doubles at a time
        xs = flat[start:start + 4096, None]
        res[start:start + 4096] = _DT * np.exp((n + 1) * _T - c * c - xs / c).sum(axis=1)
    return out


def _moments(d: float, s: np.ndarray):
    """``F_k(s) = int_0^s sigma^k T_{-1}(d sigma) d sigma`` for k = 0, 1, 2 (exact in T_0..T_2).

    From ``dT_n/dx = -T_{n-1}`` by parts: the antiderivatives of ``T_{-1}(d s)``,
    ``s T_{-1}(d s)``, ``s^2 T_{-1}(d s)`` are ``-T_0/d``, ``-(s/d) T_0 - T_1/d^2`` and
    ``-(s^2/d) T_0 - (2 s/d^2) T_1 - 2 T_2/d^3`` (argument ``d s``), taken here from 0.
    """
    x = d * s
    t0, t1, t2 = abramowitz(0, x), abramowitz(1, x), abramowitz(2, x)
    f0 = (abramowitz(0, 0.0) - t0) / d
    f1 = (abramowitz(1, 0.0) - t1) / d**2 - s * t0 / d
    f2 = 2.0 * (abramowitz(2, 0.0) - t2) / d**3 - 2.0 * s * t1 / d**2 - s * s * t0 / d
    return f0, f1, f2


def flow_rate(delta: float, cells: int) -> float:
    """Reduced Poiseuille flow rate ``G(delta)`` on ``cells`` uniform cells (no extrapolation).

    The Navier-Stokes part ``q = (delta/2)(y^2 - y)`` is taken out exactly: with
    ``u = q + w`` the equation becomes ``w - (delta/sqrt(pi)) K w = r``, ``r =
    (delta/sqrt(pi)) K q - q - K 1 / (2 sqrt(pi))`` evaluated in closed form (``K`` the
    integral operator with kernel ``T_{-1}(delta |y - y'|)``); in the bulk r vanishes up to
    terms ``exp(-3 (delta d / 2)^(2/3))`` (d the distance to a wall), so only the Knudsen
    layers of w, and not the parabola, must be resolved. ``G = delta/6 - 2 int w``.

    Parameters
    ----------
    delta : float
        Rarefaction parameter ``p h / (mu sqrt(2 R T))``, > 0.
    cells : int
        Number of cells across the gap.
    """
    n, h, d = cells, 1.0 / cells, delta
    s = h * np.arange(n + 1)  # the distances k h, k = 0 .. n; also the nodes y_i
    f0, f1, _ = _moments(d, s)
    int0 = f0[1:] - f0[:-1]  # cell k spans k h .. (k + 1) h away from the collocation point
    far = ((f1[1:] - f1[:-1]) - s[:-1] * int0) / h  # weight of the cell's far node
    near = int0 - far  # weight of its near node
    # K[i, m] = int T_{-1}(d |y_i - y'|) phi_m(y') dy', phi_m the hat function of node m: the
    # cell k steps to the right of node i (side 1) or to its left (side -1) adds ``near[k]``
    # at its node nearer to y_i and ``far[k]`` at the other one.
    kernel = np.zeros((n + 1, n + 1))
    rows = np.arange(n + 1)
    for side in (1, -1):
        for kk in range(n):
            near_node = rows + side * kk
            far_node = near_node + side
            ok = (far_node >= 0) & (far_node <= n)
            kernel[rows[ok], near_node[ok]] += near[kk]
            kernel[rows[ok], far_node[ok]] += far[kk]
    # exact K 1 and K q at the nodes: y' = y + t to the right (0 < t < 1 - y), y - t to the
    # left (0 < t < y); q(y +- t) = (d/2) (q0 +- (2 y - 1) t + t^2), q0 = y^2 - y
    y = s
    r0, r1, r2 = _moments(d, 1.0 - y)
    l0, l1, l2 = _moments(d, y)
    k_one = r0 + l0
    q0 = y * y - y
    k_q = 0.5 * d * (q0 * k_one + (2.0 * y - 1.0) * (r1 - l1) + (r2 + l2))
    rhs = (d / SQRT_PI) * k_q - 0.5 * d * q0 - k_one / (2.0 * SQRT_PI)
    w = np.linalg.solve(np.eye(n + 1) - (d / SQRT_PI) * kernel, rhs)
    weights = np.full(n + 1, h)
    weights[[0, -1]] = h / 2.0
    return float(d / 6.0 - 2.0 * weights @ w)


def extrapolated_flow_rate(delta: float, cells: int | None = None) -> float:
    """``G(delta)`` extrapolated from ``cells``, ``2 cells`` and ``4 cells``.

    The error of :func:`flow_rate` is ``h^2 (a + b ln h) + o(h^2)`` (the profile behaves like
    ``t ln t`` at a distance t from a wall, which P1 interpolates with an ``h^2 ln h`` error);
    the three values fix G, a and b. ``cells`` defaults to 100 up to delta = 20, 200 up to
    40 and 400 beyond (the Knudsen layers, about 1/delta wide, need ``h delta`` well below 1).
    """
    n0 = cells if cells is not None else (100 if delta <= 20.0 else 200 if delta <= 40.0
                                          else 400)
    ns = np.array([n0, 2 * n0, 4 * n0])
    h = 1.0 / ns
    g = [flow_rate(delta, int(n)) for n in ns]
    return float(np.linalg.solve(np.c_[np.ones(3), h**2, h**2 * np.log(h)], g)[0])


def free_molecular_flow_rate(delta: float) -> float:
    """G without collisions (the ``2 delta u`` term dropped), closed form in T_0, T_1.

    ``u = -S(y)/(2 sqrt(pi))`` with ``S = int_0^1 T_{-1}(delta |y - y'|) dy'``; integrating
    twice, ``G = (2/(sqrt(pi) delta)) [T_0(0) - (T_1(0) - T_1(delta))/delta]``. The full G
    approaches it as delta -> 0 (the collision term is O(delta ln^2 delta)). With
    ``T_{-1}(x) = -ln x - 3 gamma_E / 2 + o(1)`` (write ``T_{-1}(x) = int_0^oo exp(-x v)
    exp(-1/v^2) dv/v``, v = 1/c, as ``E_1(x)`` plus ``int_0^oo (exp(-1/v^2) - [v > 1]) dv/v =
    -gamma_E/2``) and ``int_0^d (d - t) T_{-1}(t) dt = d^2 (-ln d/2 + 3/4 - 3 gamma_E/4)`` this is
    ``G_fm = (-ln delta + 3 (1 - gamma_E) / 2) / sqrt(pi) + O(delta ln delta)``. Accurate to
    about ``1e-16 / delta^2`` (cancellation): use delta >= 1e-5.
    """
    d = delta
    t00, t10, t1d = (float(abramowitz(n, x)) for n, x in ((0, 0.0), (1, 0.0), (1, d)))
    return 2.0 / (SQRT_PI * d) * (t00 - (t10 - t1d) / d)
