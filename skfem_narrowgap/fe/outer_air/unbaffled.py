r"""The air on a thin plate's face without a baffle: potential flow around the free plate.

At low frequency (the panels of Tables I and II: :math:`ka \approx 0.1`) the air around a thin
rigid plate in free space is incompressible potential flow, :math:`\Delta\phi = 0` outside the
plate :math:`\Gamma` (in the plane :math:`z = 0`), :math:`\partial\phi/\partial z = v` on both
faces (``v`` the plate's normal velocity, m/s, ``exp(i omega t)``), :math:`\phi \to 0` far away.
The plate is the ``+z``/``-z`` mirror of itself and ``v`` is even in ``z``, so :math:`\phi` is
odd in ``z``: the flow is the potential of a normal dipole layer of density
:math:`\mu = \phi(0^+) - \phi(0^-)` (m\ :sup:`2`/s) on :math:`\Gamma`, vanishing at its edge,

.. math::

    \phi(x) = \int_\Gamma \mu(y)\, \partial_{z_y} G(x - y)\, dA(y), \qquad
    G(r) = \frac{1}{4\pi |r|}, \qquad \phi(0^\pm) = \pm \mu / 2 .

Since :math:`\partial_{z_y} G = -\partial_{z} G`, :math:`\phi = -\partial_z S\mu` with the single
layer :math:`S\mu = \int \mu G\, dA`; off the plane :math:`\partial_z^2 = -\Delta_\parallel`, so on
:math:`\Gamma`: :math:`v = \partial_z\phi = \Delta_\parallel S\mu`. Multiplied by a test function
:math:`\nu` that vanishes on :math:`\partial\Gamma` and integrated by parts twice (in x, then in
y, :math:`\mu = 0` on :math:`\partial\Gamma`) this is the regularized hypersingular equation

.. math::

    \frac{1}{4\pi} \int_\Gamma\int_\Gamma \frac{\nabla\mu(y) \cdot \nabla\nu(x)}{|x - y|}
    \, dA(y)\, dA(x) = -\int_\Gamma v\, \nu \, dA ,

whose kernel is only weakly singular (Nedelec's regularization of the hypersingular operator
on a flat screen, :math:`\mathrm{curl}_\Gamma \mu \cdot \mathrm{curl}_\Gamma \nu =
\nabla\mu\cdot\nabla\nu`). Galerkin with continuous P1 functions on a triangle mesh of the plate:
their gradients are constant per cell, so the matrix is
:math:`W = (G_x^T S_0 G_x + G_y^T S_0 G_y) / (4\pi)` with the cell-to-cell potential
:math:`(S_0)_{ef} = \int_e\int_f dA\, dA / |x - y|` (m\ :sup:`3`, the piecewise-constant
:func:`~skfem_narrowgap.fe.outer_air.baffled.static_rayleigh_matrix`: its singular and nearly
singular cell pairs integrated as for the baffled face) and :math:`(G_c)_{ej} =
\partial_c\phi_j|_e`.

Pressure :math:`p = -i\omega\rho_0\phi`, so the force on the plate in ``+z`` is
:math:`\int (p^- - p^+) dA = i\omega\rho_0 \int \mu\, dA`: with :math:`W\mu = -b`,
:math:`b_i = \int v\,\phi_i\,dA`, the added mass of the mode (both faces) is

.. math::

    M = \rho_0\, b^T W^{-1} b  \quad (\text{kg; kg m}^2 \text{ for } v = x),

and each face carries exactly half of it (:math:`p^+ = -p^-`, the oddness in ``z``; for every
planform, not only the disc). This is the air of the panel's outer face in
:mod:`skfem_narrowgap.paper.outer_air`: the inner face's half is replaced by the gap. For a
flexible plate, :meth:`FreePlate.face_mass_matrix` gives one face's added-mass matrix on the
plate's DOFs (the jump's P1 mesh and the plate's need not be the same).

The solution behaves like :math:`\sqrt{d}` at the edge (d the distance to it). On the meshes of
:func:`graded_rectangle_mesh` and :func:`graded_disc_mesh` (nodes at :math:`a\sin(\pi s/2)`,
s uniform in [-1, 1]) :math:`\sqrt{a - x} \propto 1 - s` is smooth in ``s`` and the mass
converges as :math:`h^2` (``tests/fe/test_unbaffled.py``: the disc against Lamb's
:math:`8\rho a^3/3` and :math:`16\rho a^5/45`); :func:`richardson` removes the leading error.

Radiation damping. Far away the dipole layer radiates as
:math:`\phi \approx ik\cos\theta\, e^{-ikr}/(4\pi r) \int \mu\, e^{ik\hat x\cdot y}\, dA`. The
power :math:`\frac{1}{2\rho_0 c_0}\oint |p|^2 dA` of its leading terms gives the resistances
(N s/m, or N m s for a rotation) of :func:`dipole_resistance` (heave, moment
:math:`D = \int\mu\,dA = M/\rho_0` per unit velocity) and :func:`lateral_quadrupole_resistance`
(rotation about the y axis, :math:`\int\mu\,dA = 0`, moment :math:`Q = \int \mu x\, dA =
I/\rho_0`): :math:`R = \rho_0 c_0 k^4 D^2 / (12\pi)` and :math:`R = \rho_0 c_0 k^6 Q^2/(60\pi)`,
against :math:`R \propto k^2` for the baffled face. Each face again carries half.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import cached_property

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import skfem
from skfem import Basis, ElementTriP0, ElementTriP1, MeshTri1
from skfem.quadrature import get_quadrature

from ..._checks import check_positive
from ...physics.gas import PAPER_AIR, Gas
from ..assembly import QuadratureValues, assemble_with_values
from ..plates.kirchhoff import Plate
from .baffled import static_rayleigh_matrix

__all__ = ["graded_coordinates", "graded_rectangle_mesh", "graded_disc_mesh",
           "hypersingular_matrix", "FreePlate", "richardson", "dipole_resistance",
           "lateral_quadrupole_resistance"]


def _check_count(name: str, value, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


# ---------------------------------------------------------------------- meshes
def graded_coordinates(n: int, half_length: float) -> np.ndarray:
    r"""``n + 1`` nodes :math:`a \sin(\pi s / 2)` on [-a, a], s uniform in [-1, 1]: cells of
    size :math:`O(h^2)` at the ends, where the free plate's potential jump goes as
    :math:`\sqrt{d}` (m; ``half_length`` a > 0, m; ``n`` >= 2 cells)."""
    n = _check_count("n", n, 2)
    check_positive("half_length", half_length, "m")
    return float(half_length) * np.sin(0.5 * np.pi * np.linspace(-1.0, 1.0, n + 1))


def graded_rectangle_mesh(lx: float, ly: float, n: int) -> MeshTri1:
    """Triangles on the plate ``[-lx, lx] x [-ly, ly]`` (half sides, m), ``n`` graded cells
    (:func:`graded_coordinates`) per side, each rectangle cut into two triangles."""
    return skfem.MeshTri.init_tensor(graded_coordinates(n, lx), graded_coordinates(n, ly))


def graded_disc_mesh(radius: float, refine: int) -> MeshTri1:
    r"""scikit-fem's ``MeshTri.init_circle(refine)`` scaled to ``radius`` (m) with every node
    moved radially to :math:`a \sin(\pi r / (2a))`: the same grading at the rim (64
    triangles for ``refine = 2``, four times more per step). The boundary is the inscribed
    polygon (area :math:`\pi a^2 (1 - O(h^2))`)."""
    refine = _check_count("refine", refine, 1)
    check_positive("radius", radius, "m")
    m = skfem.MeshTri.init_circle(refine)
    r = np.hypot(*m.p)
    scale = np.sin(0.5 * np.pi * r) / np.where(r > 0, r, 1.0)
    return skfem.MeshTri(float(radius) * m.p * scale, m.t)


# ---------------------------------------------------------------------- the operator
def hypersingular_matrix(mesh: MeshTri1, intorder: int = 4) -> tuple[np.ndarray, Basis]:
    r"""The regularized hypersingular matrix
    :math:`W_{ij} = \frac{1}{4\pi}\int\int \nabla\phi_i(y)\cdot\nabla\phi_j(x) / |x - y|
    \, dA\, dA` (m) of the P1 functions on ``mesh`` (linear triangles, m), dense, symmetric
    positive semi-definite (definite on the interior DOFs), and the P1 basis.

    ``intorder``: the quadrature order of the cell pairs that share no vertex (the cell
    itself and its vertex neighbours are integrated as in
    :func:`~skfem_narrowgap.fe.outer_air.baffled.static_rayleigh_matrix`).
    """
    if not isinstance(mesh, MeshTri1):
        raise TypeError(f"mesh must be a linear triangle mesh (skfem.MeshTri1), got "
                        f"{type(mesh).__name__}")
    intorder = _check_count("intorder", intorder, 1)
    _, cells = assemble_with_values([], mesh, ElementTriP0(),
                                    get_quadrature(mesh.refdom, intorder))
    S0 = static_rayleigh_matrix(cells)  # (cells, cells): int_e int_f dA dA / r
    p1 = Basis(mesh, ElementTriP1(), intorder=intorder)
    nel = mesh.t.shape[1]
    rows = np.broadcast_to(np.arange(nel), p1.element_dofs.shape)
    W = np.zeros((p1.N, p1.N))
    for c in range(2):  # the gradient components: constant on each cell
        g = np.array([np.asarray(p1.basis[j][0].grad[c])[:, 0] for j in range(p1.Nbfun)])
        Gc = sp.coo_matrix((g.ravel(), (rows.ravel(), p1.element_dofs.ravel())),
                           shape=(nel, p1.N)).tocsr()
        W += np.asarray((Gc.T @ (Gc.T @ S0).T).T)
    W /= 4.0 * math.pi
    return 0.5 * (W + W.T), p1


class FreePlate:
    r"""Incompressible potential flow around a thin flat plate in unbounded fluid, driven by
    its normal velocity (module docstring): the potential jump, the added mass of both faces
    and the far-field moments.

    Parameters
    ----------
    mesh : skfem.MeshTri1
        The plate (m), e.g. :func:`graded_rectangle_mesh`.
    gas : Gas
        The fluid (density rho_0, kg/m^3; speed of sound c_0, m/s, for the radiation).
    intorder : int
        Quadrature order of the far cell pairs and of the load.
    """

    def __init__(self, mesh: MeshTri1, gas: Gas = PAPER_AIR, intorder: int = 4) -> None:
        if not isinstance(gas, Gas):
            raise TypeError(f"gas must be a Gas, got {type(gas).__name__}")
        self._W, self.basis = hypersingular_matrix(mesh, intorder)
        self.mesh, self.gas = mesh, gas
        #: the DOFs off the plate's edge, where the jump is free (it vanishes on the edge)
        self.interior = self.basis.complement_dofs(self.basis.get_dofs())

    @cached_property
    def _factor(self):
        return sla.cho_factor(self._W[np.ix_(self.interior, self.interior)])

    def _load(self, velocity: Callable) -> np.ndarray:
        if not callable(velocity):
            raise TypeError(f"velocity must be a callable v(x, y) (m/s), got {velocity!r}")
        x = self.basis.global_coordinates()
        vq = np.broadcast_to(np.asarray(velocity(x[0], x[1]), dtype=float), x[0].shape)
        return skfem.LinearForm(lambda u, w: w.v * u).assemble(self.basis, v=vq)

    def potential_jump(self, velocity: Callable) -> np.ndarray:
        r""":math:`\mu = \phi(0^+) - \phi(0^-)` at the P1 nodes (m\ :sup:`2`/s; zero on the
        edge) for the normal velocity ``velocity(x, y)`` (m/s, vectorized)."""
        b = self._load(velocity)
        mu = np.zeros(self.basis.N)
        mu[self.interior] = -sla.cho_solve(self._factor, b[self.interior])
        return mu

    def added_mass(self, velocity: Callable, other: Callable | None = None) -> float:
        r"""The added mass of both faces, :math:`\rho_0 b_w^T W^{-1} b_v = -\rho_0 \int
        \mu[v]\, w\, dA`, of the mode ``velocity`` v (m/s per unit amplitude) tested with
        ``other`` w (default v): kg for ``v = w = 1`` (heave), kg m\ :sup:`2` for
        ``v = w = x`` (rotation about the y axis)."""
        mu = self.potential_jump(velocity)
        w = self._load(velocity if other is None else other)
        return float(-self.gas.density * (w @ mu))

    def face_mass_matrix(self, plate: Plate | QuadratureValues) -> np.ndarray:
        r"""The added-mass matrix of one face (kg per unit DOF) on the DOFs of ``plate``, a
        plate (any element) whose mesh covers this one's:
        :math:`M_f = \tfrac{\rho_0}{2}\, C^T W^{-1} C` with
        :math:`C_{ij} = \int \psi_i\, \phi_j\, dA` (:math:`\psi_i` the P1 functions of
        the jump, :math:`\phi_j` the plate's, evaluated at this mesh's quadrature points),
        dense, symmetric positive semi-definite: the face load is
        :math:`D(\omega) = -\omega^2 M_f` at low frequency (the sign of
        :class:`~skfem_narrowgap.fe.outer_air.baffled.BaffledRadiation`), half the free plate's."""
        qv = plate.quadrature_values if isinstance(plate, Plate) else plate
        if not isinstance(qv, QuadratureValues):
            raise TypeError(f"plate must be a Plate or QuadratureValues, got "
                            f"{type(plate).__name__}")
        x = np.asarray(self.basis.global_coordinates())
        phi = sp.csr_matrix(qv.dof_basis.probes(x.reshape(2, -1)))  # (points, plate DOFs)
        nel, nq = x.shape[1:]
        psi = np.array([np.asarray(self.basis.basis[i][0]) for i in range(self.basis.Nbfun)])
        rows = np.broadcast_to(np.arange(nel * nq).reshape(1, nel, nq), psi.shape)
        cols = np.broadcast_to(self.basis.element_dofs[:, :, None], psi.shape)
        Psi = sp.coo_matrix(((psi * np.asarray(self.basis.dx)[None]).ravel(),
                             (rows.ravel(), cols.ravel())),
                            shape=(nel * nq, self.basis.N)).tocsr()
        C = np.asarray((Psi.T @ phi).todense())[self.interior]
        M = 0.5 * self.gas.density * C.T @ sla.cho_solve(self._factor, C)
        return 0.5 * (M + M.T)

    def moments(self, velocity: Callable) -> tuple[float, float, float]:
        r"""The far-field moments :math:`(\int\mu\,dA, \int\mu x\,dA, \int\mu y\,dA)` of the
        jump (m\ :sup:`4`/s, m\ :sup:`5`/s; per unit velocity: m\ :sup:`3`, m\ :sup:`4`)."""
        mu = self.potential_jump(velocity)
        return tuple(float(self._load(f) @ mu) for f in (
            lambda x, y: 1.0 + 0 * x, lambda x, y: x, lambda x, y: y))


def richardson(coarse: float, fine: float, ratio: float, order: float = 2.0) -> float:
    r"""Richardson's extrapolation :math:`f + (f - c)/(q^p - 1)` of two values on meshes of
    size ratio ``ratio`` q = h_coarse/h_fine (> 1) converging as :math:`h^p` (``order``)."""
    check_positive("ratio - 1", float(ratio) - 1.0)
    check_positive("order", order)
    return float(fine + (fine - coarse) / (ratio**order - 1.0))


# ---------------------------------------------------------------------- radiation damping
def dipole_resistance(omega, moment, gas: Gas = PAPER_AIR):
    r"""Radiation resistance (N s/m) of a compact source whose far field is that of a point
    dipole of moment ``moment`` :math:`D` per unit velocity (m\ :sup:`3`):
    :math:`R = \rho_0 c_0 k^4 D^2 / (12\pi)`, :math:`k = \omega/c_0` (``omega``, rad/s).

    Derivation: :math:`\phi \approx ik\cos\theta\, D U e^{-ikr}/(4\pi r)`, :math:`p =
    -i\omega\rho_0\phi`; the power :math:`\frac{1}{2\rho_0 c_0}\oint|p|^2 r^2 d\Omega` with
    :math:`\oint\cos^2\theta\,d\Omega = 4\pi/3` is :math:`\rho_0 c_0 k^4 D^2 U^2/(24\pi)`
    :math:`= R U^2 / 2`. A thin plate in heave: :math:`D = M/\rho_0` (both faces' added
    mass); a body of volume V: :math:`D = M/\rho_0 + V` (a sphere: :math:`2\pi a^3`,
    :math:`R = \rho_0 c_0 \pi a^2 (ka)^4 / 3`)."""
    check_positive("omega", omega, "rad/s")
    k = np.asarray(omega, dtype=float) / gas.speed_of_sound
    return gas.density * gas.speed_of_sound * k**4 * np.asarray(moment) ** 2 / (12 * math.pi)


def lateral_quadrupole_resistance(omega, moment, gas: Gas = PAPER_AIR):
    r"""Radiation resistance (N m s/rad) of a normal dipole layer in the plane z = 0 with
    :math:`\int\mu\,dA = 0` and first moment ``moment`` :math:`Q = \int\mu x\,dA` per unit
    angular velocity (m\ :sup:`4`; :math:`\int \mu y\, dA = 0`): a plate rotating about the y
    axis. :math:`R = \rho_0 c_0 k^6 Q^2/(60\pi)`.

    Derivation: the next term of :math:`e^{ik\hat x\cdot y}` gives
    :math:`\phi \approx -k^2 \cos\theta \sin\theta\cos\varphi\, Q\Omega\, e^{-ikr}/(4\pi r)`;
    :math:`\oint \cos^2\theta\sin^2\theta\cos^2\varphi\, d\Omega = 4\pi/15`, so the power is
    :math:`\rho_0 c_0 k^6 Q^2\Omega^2/(120\pi) = R\Omega^2/2`. A thin plate: :math:`Q =
    I/\rho_0`."""
    check_positive("omega", omega, "rad/s")
    k = np.asarray(omega, dtype=float) / gas.speed_of_sound
    return gas.density * gas.speed_of_sound * k**6 * np.asarray(moment) ** 2 / (60 * math.pi)
