"""Weak forms of the narrow gap equation, as scikit-fem forms.

The gap-averaged continuity equation with the mean in-plane flux ``-h0 B grad P / (i omega
rho0)`` gives the narrow gap equation in conservative (flux) form, time dependence
``exp(i omega t)``, wall displacement ``W`` positive when it opens the gap:

    div(h0 B grad P) + omega^2 h0 rho0 / (n p0) P = -omega^2 rho0 W.

For a uniform gap it is eq. (13)/(33) times ``h0 B``
(``lap P + omega^2 gamma / (c0^2 n B) P = -rho0 omega^2 W / (h0 B)``, ``p0 = rho0 c0^2 /
gamma``). Multiplying by a test function ``v`` and integrating by parts:

    int h0 B grad P . grad v dA - omega^2 int h0 rho0 / (n p0) P v dA
        + int_Robin (h0 B / dl) P v ds = omega^2 int rho0 W v dA,

the Robin edge term from ``P + dl dP/dn = 0`` (an open edge lengthened by ``dl``); closed
edges (``dP/dn = 0``) add nothing. Uniform gap: the frequency enters through the complex
scalars ``h0 B`` and ``h0 rho0 / (n p0)`` only, so the real forms :data:`gap_stiffness`,
:data:`gap_mass` and :data:`edge_mass` are assembled once. A gap ``h0(x, y)`` that varies
makes B and n vary pointwise: :func:`variable_gap_stiffness`, :func:`variable_gap_mass` and
:func:`variable_gap_edge` evaluate them at the quadrature points and must be assembled per
frequency (complex forms). The :data:`weighted_stiffness` / :data:`weighted_mass` forms serve
the models where the h0 dependence factors out (inviscid: ``h0 B = h0``; Reynolds:
``h0 B = i omega rho0 h0^3 / (12 mu)``; every model but the viscothermal one has a constant
n), assembled once with a real weight.

Trial function ``u``, test function ``v``; the pressure basis is the test basis.
"""

from __future__ import annotations

import numpy as np
from skfem import BilinearForm, LinearForm
from skfem.helpers import dd, dot, grad

from ..physics.gas import Gas
from ..physics.narrow_gap import Model, gap_coefficients

__all__ = [
    "gap_stiffness",
    "gap_mass",
    "edge_mass",
    "wall_coupling",
    "wall_load",
    "wall_motion_load",
    "weighted_stiffness",
    "weighted_mass",
    "variable_gap_stiffness",
    "variable_gap_mass",
    "variable_gap_edge",
]


@BilinearForm
def gap_stiffness(u, v, _):
    """K = int grad P . grad v dA (dimensionless)."""
    return dot(grad(u), grad(v))


@BilinearForm
def gap_mass(u, v, _):
    """M = int P v dA (m^2)."""
    return u * v


@BilinearForm
def edge_mass(u, v, _):
    """R = int_edge P v ds (m), on a FacetBasis of the Robin edges."""
    return u * v


@BilinearForm
def wall_coupling(u, v, _):
    """C = int W v dA (m^2): displacement trial ``u``, pressure test ``v``; (pressure.N, W.N)."""
    return u * v


@LinearForm
def wall_load(v, w):
    """f = int W v dA (m^3) for the real field ``w.W`` (DOF vector or quadrature values, m)."""
    return w.W * v


def wall_motion_load(W) -> LinearForm:
    """f = int W(x, y) v dA (m^3) for a callable wall displacement ``W(x, y)`` (m).

    Complex form: ``W`` may return complex amplitudes (phase), ``exp(i omega t)``.
    """

    @LinearForm(dtype=np.complex128)
    def load(v, w):
        return W(w.x[0], w.x[1]) * v

    return load


@BilinearForm
def weighted_stiffness(u, v, w):
    """int c grad P . grad v dA with a real weight field ``w.c`` (e.g. h0 or h0^3)."""
    return w.c * dot(grad(u), grad(v))


@BilinearForm
def weighted_mass(u, v, w):
    """int c P v (dA or ds) with a real weight field ``w.c`` (e.g. h0, or h0/dl on an edge)."""
    return w.c * u * v


def variable_gap_stiffness(omega: complex, gas: Gas, model: Model | str,
                           rarefaction=None) -> BilinearForm:
    """int h0 B(s(h0)) grad P . grad v dA (m), B evaluated at each quadrature point.

    ``w.h0``: the gap width field (m). Complex form; assemble per frequency ``omega``
    (rad/s, complex allowed as in :func:`~skfem_narrowgap.physics.narrow_gap.gap_coefficients`,
    whose ``rarefaction`` option applies pointwise, with the local Knudsen number).
    """

    @BilinearForm(dtype=np.complex128)
    def flux(u, v, w):
        B, _ = gap_coefficients(omega, np.asarray(w.h0), gas, model,
                                rarefaction=rarefaction, warn=False)
        return w.h0 * B * dot(grad(u), grad(v))

    return flux


def variable_gap_mass(omega: complex, gas: Gas, model: Model | str,
                      rarefaction=None) -> BilinearForm:
    """int h0 rho0 / (n p0) P v dA (s^2 m) with n = n(s(h0) sigma) at each quadrature point.

    ``w.h0``: the gap width field (m). Complex form; assemble per frequency.
    """

    @BilinearForm(dtype=np.complex128)
    def compressibility(u, v, w):
        _, n = gap_coefficients(omega, np.asarray(w.h0), gas, model,
                                rarefaction=rarefaction, warn=False)
        return w.h0 * gas.density / (n * gas.mean_pressure) * u * v

    return compressibility


def variable_gap_edge(omega: complex, gas: Gas, model: Model | str,
                      rarefaction=None) -> BilinearForm:
    """int_edge (h0 B / dl) P v ds (dimensionless), on a FacetBasis of the Robin edges.

    ``w.h0``: the gap width (m) and ``w.dl``: the edge elongation (m) at the facet quadrature
    points. Complex form; assemble per frequency.
    """

    @BilinearForm(dtype=np.complex128)
    def end_correction(u, v, w):
        B, _ = gap_coefficients(omega, np.asarray(w.h0), gas, model,
                                rarefaction=rarefaction, warn=False)
        return w.h0 * B / w.dl * u * v

    return end_correction


# ------------------------------------------------------------------ Kirchhoff plates
def curvature(w):
    """Curvatures (w_xx, w_yy, 2 w_xy) in 1/m, Voigt form, of a plate field."""
    H = dd(w)
    return np.array([H[0, 0], H[1, 1], 2.0 * H[0, 1]])


def plate_bending(D: np.ndarray) -> BilinearForm:
    """Kirchhoff bending form (paper eq. 32, the plate equation in weak form),
    kappa(v) . D kappa(u), for the bending stiffness matrix D (N m)."""

    @BilinearForm
    def bending(u, v, _):
        moment = np.einsum("ij,j...->i...", D, curvature(u))
        return np.sum(curvature(v) * moment, axis=0)

    return bending


def plate_mass(mass_per_area: float) -> BilinearForm:
    """Plate inertia form (paper eq. 32), mu u v, for mass per area mu (kg/m^2)."""

    @BilinearForm
    def inertia(u, v, _):
        return mass_per_area * u * v

    return inertia
