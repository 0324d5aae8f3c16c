r"""Radiation of a plate's outer face into a baffled half-space: the Rayleigh integral.

A plate in an infinite rigid baffle, its outer face (the +z side, away from the gap: a
positive ``w`` moves the face into the outer air) vibrating with normal velocity
:math:`v = i \omega w` (m/s, time convention :math:`e^{i \omega t}`), carries on that face the
pressure of Rayleigh's integral

.. math::

    p(x) = \frac{i \omega \rho_0}{2 \pi} \int_\Omega \frac{e^{-i k r}}{r} v(y) \, dA(y),
    \qquad r = |x - y|, \quad k = \omega / c_0 .

The Green's function is :math:`e^{-ikr}/r`: with :math:`e^{i\omega t}` the outgoing wave is
:math:`e^{i(\omega t - k r)}`, so the sign in the exponent is minus (with :math:`e^{-i\omega t}`
it would be :math:`e^{+ikr}`). The factor :math:`1/(2\pi)` is twice the free-space
:math:`1/(4\pi)`: the baffle is the image source.

Galerkin on the plate's displacement DOFs (:math:`w = \sum_j \phi_j U_j`),
:math:`\int_\Omega p \, \phi_i \, dA = D(\omega) U` with

.. math::

    D(\omega) = -\frac{\omega^2 \rho_0}{2 \pi} G(k), \qquad
    G_{ij}(k) = \int_\Omega \int_\Omega \phi_i(x) \frac{e^{-ikr}}{r} \phi_j(y) \, dA \, dA
    \; (\mathrm{m}^3),

a dense, complex-symmetric matrix in N/m (per unit DOF): the loaded plate solves
:math:`(K - \omega^2 M + D(\omega)) U = F` (the face pressure :math:`p` pushes the plate in
:math:`-w`). At low frequency :math:`D \approx -\omega^2 M_r` with the radiation (added) mass
:math:`M_r = \rho_0 G(0) / (2\pi)` (kg); :math:`\mathrm{Im}\, D > 0` is the radiation damping.
The velocity impedance is :math:`Z = D / (i \omega)` (N s/m): for a rigid piston
:math:`r^T Z r = \rho_0 c_0 \pi a^2 [1 - J_1(2ka)/(ka) + i H_1(2ka)/(ka)]`.

Integration. :math:`G(k) = S + R(k)`: the static part :math:`S` (kernel :math:`1/r`,
singular) and the smooth part (kernel :math:`(e^{-ikr} - 1)/r`, bounded, :math:`\to -ik` at
:math:`r = 0`). Both use the plate's own quadrature for the outer integral
(:attr:`Plate.quadrature_values <skfem_narrowgap.fe.plates.kirchhoff.Plate.quadrature_values>`), so
any element (BFS, Morley, Argyris) on any linear mesh works. The inner integral of :math:`S`

* on the same cell: a Duffy (polar) rule per outer quadrature point :math:`\xi_p` -- the
  reference cell is split into the triangles :math:`(\xi_p, a_k, a_{k+1})` over its edges,
  each mapped from the unit square by :math:`\xi = \xi_p + u[(a_k - \xi_p) + v (a_{k+1} -
  a_k)]`, whose Jacobian :math:`\propto u` cancels the :math:`1/r \propto 1/u` (affine cells:
  rectangles, triangles); Gauss-Legendre in :math:`u, v` then converges exponentially;
* on the cells sharing a vertex with it (nearly singular): a composite rule, the reference
  cell cut into ``near_subdivision``\ :sup:`2` pieces;
* on all other cells: the plate's quadrature.

:math:`R(k)` and the distance moments :math:`\int\int \phi_i r^m \phi_j` of
:meth:`BaffledRadiation.series_matrices` use the plate's quadrature for every pair
(including :math:`x = y`, where :math:`(e^{-ikr} - 1)/r = -ik`). The rigid-piston tests
(``tests/fe/test_baffled.py``) measure the convergence.

Memory and time: :math:`G` is dense, ``ndofs x ndofs`` complex (16 bytes an entry: a BFS plate
on 32 x 32 cells, 4356 DOFs, takes 0.3 GB); the point-pair kernel is evaluated in row chunks
of :data:`CHUNK_POINTS` quadrature points. The module is for moderate meshes (a few thousand
DOFs); a plate much larger than the acoustic wavelength, or a fine mesh, wants a fast
multipole or H-matrix method instead.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np
import scipy.sparse as sp
import skfem
from skfem import Basis
from skfem.quadrature import get_quadrature

from ...physics.gas import PAPER_AIR, Gas
from ...solvers.linalg import check_omega
from ..assembly import QuadratureValues
from ..plates.kirchhoff import Plate

__all__ = ["CHUNK_POINTS", "BaffledRadiation", "duffy_rule", "composite_rule",
           "static_rayleigh_matrix", "smooth_rayleigh_matrix", "distance_moment_matrix",
           "rayleigh_matrix", "PowerCoefficient"]

#: Outer quadrature points per chunk of the dense point-pair kernel (a chunk holds
#: ``CHUNK_POINTS x`` all points, complex).
CHUNK_POINTS = 1024


# ---------------------------------------------------------------------- quadrature rules
def _reference_vertices(mesh: skfem.Mesh) -> np.ndarray:
    """The reference cell's vertices (2, nv), counter-clockwise."""
    return np.asarray(mesh.init_refdom().p, dtype=float)


def duffy_rule(vertices: np.ndarray, point: np.ndarray, order: int = 8
               ) -> tuple[np.ndarray, np.ndarray]:
    r"""A quadrature on the convex polygon ``vertices`` (2, nv) for integrands
    :math:`f(\xi) / |\xi - \xi_s|` singular at ``point`` :math:`\xi_s` inside it.

    The polygon is split into the triangles :math:`(\xi_s, a_k, a_{k+1})`, each the image of
    the unit square under :math:`\xi = \xi_s + u[(a_k - \xi_s) + v(a_{k+1} - a_k)]` (Jacobian
    :math:`2 A_k u`); ``order`` Gauss-Legendre points in u and in v.

    Returns
    -------
    X : ndarray
        Shape (2, n): the points.
    W : ndarray
        Shape (n,): the weights (area units of ``vertices``); they sum to the polygon's area.
    """
    g, w = np.polynomial.legendre.leggauss(order)
    g, w = 0.5 * (g + 1.0), 0.5 * w
    u, v = (a.ravel() for a in np.meshgrid(g, g, indexing="ij"))
    wuv = np.outer(w, w).ravel()
    s = np.asarray(point, dtype=float).reshape(2)
    X, W = [], []
    nv = vertices.shape[1]
    for k in range(nv):
        a, b = vertices[:, k], vertices[:, (k + 1) % nv]
        twice_area = (a[0] - s[0]) * (b[1] - s[1]) - (a[1] - s[1]) * (b[0] - s[0])
        if twice_area <= 0.0:  # the point on this edge: the triangle is empty
            continue
        X.append(s[:, None] + u * ((a - s)[:, None] + v * (b - a)[:, None]))
        W.append(wuv * u * twice_area)
    return np.concatenate(X, axis=1), np.concatenate(W)


def composite_rule(mesh: skfem.Mesh, order: int, subdivision: int
                   ) -> tuple[np.ndarray, np.ndarray]:
    """scikit-fem's rule of ``order`` on each of ``subdivision**2`` congruent pieces of the
    reference cell of ``mesh`` (squares of a square, triangles of a triangle)."""
    X0, W0 = get_quadrature(mesh.refdom, order)
    n = int(subdivision)
    pieces = []  # (origin, e1, e2) of each affine piece
    if mesh.refdom.nnodes == 4:
        for i in range(n):
            for j in range(n):
                pieces.append(((i / n, j / n), (1 / n, 0.0), (0.0, 1 / n)))
    else:
        for i in range(n):
            for j in range(n - i):
                pieces.append(((i / n, j / n), (1 / n, 0.0), (0.0, 1 / n)))
                if i + j < n - 1:  # the flipped triangle beside it
                    pieces.append((((i + 1) / n, (j + 1) / n), (-1 / n, 0.0), (0.0, -1 / n)))
    X, W = [], []
    for o, e1, e2 in pieces:
        A = np.array([e1, e2]).T
        X.append(np.asarray(o)[:, None] + A @ X0)
        W.append(W0 * abs(np.linalg.det(A)))
    return np.concatenate(X, axis=1), np.concatenate(W)


def cell_potential(mesh: skfem.Mesh, x: np.ndarray) -> np.ndarray:
    r"""The exact :math:`\int_{e} dA(y) / |x - y|` (m) over each cell e of ``mesh`` (a convex
    polygon) at the points ``x`` (2, cells, points) of that cell (inside or on it).

    In polar coordinates about x the integral over the triangle of x and an edge at
    distance d is :math:`\int d / \cos\varphi \, d\varphi = d [\operatorname{asinh}(t/d)]`,
    t the edge's endpoints along it from the foot of the perpendicular; summed over the edges
    (each d >= 0 inside the cell; an edge through x adds nothing).
    """
    t = mesh.t
    P = mesh.p[:, t]  # (2, nv, cells)
    area2 = sum(P[0, k] * P[1, (k + 1) % t.shape[0]] - P[0, (k + 1) % t.shape[0]] * P[1, k]
                for k in range(t.shape[0]))
    orient = np.sign(area2)[:, None]  # +1 counter-clockwise
    out = np.zeros(x.shape[1:])
    for k in range(t.shape[0]):
        a, b = P[:, k], P[:, (k + 1) % t.shape[0]]  # (2, cells)
        L = np.hypot(*(b - a))
        tx, ty = (b - a) / L
        dxa, dya = a[0][:, None] - x[0], a[1][:, None] - x[1]
        dxb, dyb = b[0][:, None] - x[0], b[1][:, None] - x[1]
        d = orient * (dxa * ty[:, None] - dya * tx[:, None])  # distance, >= 0 inside
        ta = dxa * tx[:, None] + dya * ty[:, None]
        tb = dxb * tx[:, None] + dyb * ty[:, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            term = d * (np.arcsinh(tb / d) - np.arcsinh(ta / d))
        out += np.where(d > 1e-14 * L[:, None], term, 0.0)
    return out


def _values(qv: QuadratureValues, rule: tuple[np.ndarray, np.ndarray]):
    """The plate functions on ``rule`` (reference points, weights) in every cell: values
    (functions, cells, points), dx (cells, points), x (2, cells, points)."""
    b = Basis(qv.mesh, qv.element, quadrature=rule)
    values = np.array([np.asarray(b.basis[j][0]) for j in range(b.Nbfun)])
    return values, np.asarray(b.dx), np.asarray(b.global_coordinates())


def _neighbours(mesh: skfem.Mesh) -> sp.csr_matrix:
    """Cells x cells, 1 where two cells share a vertex (a cell with itself included)."""
    t = mesh.t
    nel = t.shape[1]
    incidence = sp.coo_matrix((np.ones(t.size), (np.repeat(np.arange(nel), t.shape[0]),
                                                 t.T.ravel())),
                              shape=(nel, mesh.nvertices)).tocsr()
    return ((incidence @ incidence.T) > 0).astype(np.int8).tocsr()


def _scatter(qv: QuadratureValues, cells_i: np.ndarray, cells_j: np.ndarray,
             local: np.ndarray) -> np.ndarray:
    """Dense (N, N) sum of cell-pair blocks ``local`` (pairs, functions, functions)."""
    dofs = qv.dof_basis.element_dofs
    rows = np.broadcast_to(dofs[:, cells_i].T[:, :, None], local.shape)
    cols = np.broadcast_to(dofs[:, cells_j].T[:, None, :], local.shape)
    return sp.coo_matrix((local.ravel(), (rows.ravel(), cols.ravel())),
                         shape=(qv.N, qv.N)).toarray()


def _point_matrix(qv: QuadratureValues) -> sp.csr_matrix:
    """Quadrature points x DOFs: ``phi_j(x_p)``, points in the order of ``qv.dx.ravel()``."""
    nbf, nel, nq = qv.values.shape
    dofs = qv.dof_basis.element_dofs  # (nbf, nel)
    rows = np.broadcast_to(np.arange(nel * nq).reshape(1, nel, nq), qv.values.shape)
    cols = np.broadcast_to(dofs[:, :, None], qv.values.shape)
    return sp.coo_matrix((qv.values.ravel(), (rows.ravel(), cols.ravel())),
                         shape=(nel * nq, qv.N)).tocsr()


def _pair_sum(qv: QuadratureValues, kernel, exclude_neighbours: bool) -> np.ndarray:
    """``sum_pq phi_i(x_p) w_p K(r_pq) w_q phi_j(x_q)`` over the plate's quadrature points,
    without the pairs in neighbouring cells if ``exclude_neighbours``; ``kernel(r)`` gets
    the distances (chunk, points), m."""
    nel, nq = qv.dx.shape
    x = qv.x.reshape(2, -1)
    w = qv.dx.ravel()
    cell = np.repeat(np.arange(nel), nq)
    Phi = _point_matrix(qv)
    PhiT = Phi.T.tocsr()
    near = _neighbours(qv.mesh) if exclude_neighbours else None
    out = None
    for start in range(0, w.size, CHUNK_POINTS):
        c = slice(start, min(start + CHUNK_POINTS, w.size))
        r = np.hypot(x[0, c, None] - x[0, None, :], x[1, c, None] - x[1, None, :])
        if near is not None:
            mask = near[cell[c]].toarray()[:, cell].astype(bool)
            r[mask] = np.inf  # kernel(inf) must be 0 there: 1/r
        K = kernel(r) * (w[c, None] * w[None, :])
        part = Phi[c].T @ np.asarray((PhiT @ K.T).T)  # (N, N)
        out = part if out is None else out + part
    return np.asarray(out)


# ---------------------------------------------------------------------- the matrices
def static_rayleigh_matrix(qv: QuadratureValues, *, duffy_order: int = 8,
                           near_subdivision: int = 4, near_order: int = 4) -> np.ndarray:
    r"""The static part :math:`S_{ij} = \int\int \phi_i(x) \phi_j(y) / |x - y| \, dA dA`
    (m\ :sup:`3`), dense, real symmetric, on the DOFs of ``qv`` (a plate's
    :attr:`~skfem_narrowgap.fe.plates.kirchhoff.Plate.quadrature_values`).

    Same cell: the Duffy rule (:func:`duffy_rule`, ``duffy_order`` points per direction and
    triangle) at each outer quadrature point; cells sharing a vertex: the composite rule
    (:func:`composite_rule`, scikit-fem's order ``near_order`` on ``near_subdivision``\
    :sup:`2` pieces); other cells: the plate's quadrature. Needs affine cells (triangles,
    rectangles): on them :math:`|x - y|` is the mapped reference distance.
    """
    nbf, nel, nq = qv.values.shape
    X = np.asarray(qv.quadrature[0])
    out = _pair_sum(qv, lambda r: 1.0 / r, exclude_neighbours=True)
    ref = _reference_vertices(qv.mesh)
    vo = qv.values * qv.dx[None]  # outer functions times weights (nbf, nel, nq)
    # the cell with itself: phi_j(y) = phi_j(x_p) + (phi_j(y) - phi_j(x_p)); the constant
    # part by the exact integral of 1/r over the cell, the bounded rest by a Duffy rule at x_p
    local = np.einsum("ie,je,e->eij", vo.reshape(nbf, nel * nq),
                      qv.values.reshape(nbf, nel * nq),
                      cell_potential(qv.mesh, qv.x).ravel()).reshape(nel, nq, nbf, nbf).sum(1)
    for p in range(nq):
        vd, dxd, xd = _values(qv, duffy_rule(ref, X[:, p], duffy_order))
        kd = dxd / np.hypot(xd[0] - qv.x[0, :, p, None], xd[1] - qv.x[1, :, p, None])
        local += np.einsum("ie,jed,ed->eij", vo[:, :, p],
                           vd - qv.values[:, :, p, None], kd)
    cells = np.arange(nel)
    out += _scatter(qv, cells, cells, local)
    # the neighbours (sharing a vertex, not the cell itself): the composite rule
    pairs = sp.triu(_neighbours(qv.mesh), k=1).tocoo()  # each unordered pair once
    if pairs.nnz:
        vf, dxf, xf = _values(qv, composite_rule(qv.mesh, near_order, near_subdivision))
        step = max(1, int(2e7 // (nq * dxf.shape[1])))
        for start in range(0, pairs.nnz, step):
            e, f = pairs.row[start:start + step], pairs.col[start:start + step]
            r = np.hypot(qv.x[0, e, :, None] - xf[0, f, None, :],
                         qv.x[1, e, :, None] - xf[1, f, None, :])
            blk = np.einsum("iap,apq,jaq->aij", vo[:, e], dxf[f, None, :] / r, vf[:, f])
            out += _scatter(qv, e, f, blk)
            out += _scatter(qv, e, f, blk).T  # the pair (f, e): the same integral
    return 0.5 * (out + out.T)


def smooth_rayleigh_matrix(qv: QuadratureValues, k: complex) -> np.ndarray:
    r"""The smooth part :math:`\int\int \phi_i (e^{-ikr} - 1)/r \, \phi_j \, dA dA`
    (m\ :sup:`3`, complex, symmetric) for the wavenumber ``k`` (1/m, complex allowed), with the
    plate's quadrature on every pair of points (at :math:`r = 0` the kernel is :math:`-ik`)."""
    k = complex(k)

    def kernel(r):
        small = k * r
        with np.errstate(invalid="ignore", divide="ignore"):
            out = np.where(np.abs(small) > 1e-4, np.expm1(-1j * small) / np.where(r > 0, r, 1),
                           -1j * k - 0.5 * k * k * r + 1j * k ** 3 * r * r / 6.0)
        return out

    return _pair_sum(qv, kernel, exclude_neighbours=False)


def distance_moment_matrix(qv: QuadratureValues, m: int) -> np.ndarray:
    r""":math:`\int\int \phi_i(x) |x - y|^m \phi_j(y) \, dA dA` (m\ :sup:`4+m`) for an integer
    ``m >= 0``, with the plate's quadrature on every pair (the kernel is continuous)."""
    if isinstance(m, bool) or not isinstance(m, int | np.integer) or m < 0:
        raise ValueError(f"m must be an integer >= 0, got {m!r}")
    return _pair_sum(qv, lambda r: r ** int(m), exclude_neighbours=False)


def rayleigh_matrix(qv: QuadratureValues, k: complex, static: np.ndarray | None = None
                    ) -> np.ndarray:
    r""":math:`G(k) = \int\int \phi_i e^{-ikr}/r \, \phi_j \, dA dA` (m\ :sup:`3`): the static
    part (:func:`static_rayleigh_matrix`, or ``static`` if given) plus the smooth part
    (:func:`smooth_rayleigh_matrix`)."""
    S = static_rayleigh_matrix(qv) if static is None else static
    return S + smooth_rayleigh_matrix(qv, k)


# ---------------------------------------------------------------------- the load
class PowerCoefficient:
    r"""The split-form coefficient :math:`f(\omega) = a \, \omega^n` (picklable), with its
    derivative."""

    def __init__(self, a: complex, n: int) -> None:
        self.a, self.n = complex(a), int(n)

    def __call__(self, omega: complex) -> complex:
        return self.a * omega ** self.n

    def derivative(self, omega: complex) -> complex:
        return self.n * self.a * omega ** (self.n - 1) if self.n else 0.0

    def __repr__(self) -> str:
        return f"PowerCoefficient({self.a!r}, {self.n})"


class BaffledRadiation:
    r"""The radiation load of a plate's outer face in an infinite rigid baffle (module
    docstring): :math:`D(\omega) = -\omega^2 \rho_0 G(\omega / c_0) / (2\pi)`, N/m.

    Parameters
    ----------
    plate : Plate or QuadratureValues
        The plate (its :attr:`~skfem_narrowgap.fe.plates.kirchhoff.Plate.quadrature_values` are
        used).
    gas : Gas
        The outer air (density rho_0, kg/m^3, and speed of sound c_0, m/s).

    Notes
    -----
    The static matrix :attr:`static` is computed once (the Duffy and near-cell rules); each
    frequency adds the smooth part, one pass over all point pairs. Dense ``ndofs x ndofs``.
    """

    def __init__(self, plate: Plate | QuadratureValues, gas: Gas = PAPER_AIR) -> None:
        qv = plate.quadrature_values if isinstance(plate, Plate) else plate
        if not isinstance(qv, QuadratureValues):
            raise TypeError(f"plate must be a Plate or QuadratureValues, got "
                            f"{type(plate).__name__}")
        if not isinstance(gas, Gas):
            raise TypeError(f"gas must be a Gas, got {type(gas).__name__}")
        self.values = qv
        self.gas = gas

    @property
    def density(self) -> float:
        """rho_0, kg/m^3."""
        return self.gas.density

    @property
    def speed_of_sound(self) -> float:
        """c_0, m/s."""
        return self.gas.speed_of_sound

    @cached_property
    def static(self) -> np.ndarray:
        r""":math:`S = G(0)` (m\ :sup:`3`), dense ``ndofs x ndofs``."""
        return static_rayleigh_matrix(self.values)

    def added_mass(self) -> np.ndarray:
        r"""The low-frequency radiation mass matrix :math:`\rho_0 S / (2\pi)` (kg per unit
        DOF): :math:`D(\omega) \to -\omega^2` times it as :math:`\omega \to 0`."""
        return self.density * self.static / (2.0 * math.pi)

    def matrix(self, omega: complex) -> np.ndarray:
        r""":math:`D(\omega)` (N/m), dense complex: :math:`\int p \phi_i dA = D U`, the face
        pressure on the plate DOFs ``U`` (m), ``omega`` in rad/s (complex allowed)."""
        omega = check_omega(omega)
        k = omega / self.speed_of_sound
        G = self.static + smooth_rayleigh_matrix(self.values, k)
        return -omega * omega * self.density / (2.0 * math.pi) * G

    def impedance(self, omega: complex) -> np.ndarray:
        r"""The velocity impedance :math:`Z = D / (i\omega)` (N s/m): face force per unit
        normal velocity, :math:`Z = i\omega\rho_0 G / (2\pi)`."""
        return self.matrix(omega) / (1j * omega)

    def series_matrices(self, n_terms: int) -> list[np.ndarray]:
        r"""``[S, R_0, R_1, ..., R_{n_terms-1}]``: the static matrix and the distance moments
        :math:`R_m = \int\int \phi_i r^m \phi_j` (:func:`distance_moment_matrix`), so that
        :math:`G(k) \approx S + \sum_{n=1}^{N} (-ik)^n R_{n-1} / n!`, N = ``n_terms``."""
        return [self.static] + [distance_moment_matrix(self.values, m) for m in range(n_terms)]

    def series_coefficients(self, n_terms: int) -> list[PowerCoefficient]:
        r"""The coefficients of :meth:`series_matrices` in :math:`D(\omega)`:
        :math:`-\rho_0 \omega^2 / (2\pi)` for S and
        :math:`-\rho_0 (-i/c_0)^n \omega^{n+2} / (2\pi n!)` for :math:`R_{n-1}`."""
        a = -self.density / (2.0 * math.pi)
        c = self.speed_of_sound
        return [PowerCoefficient(a, 2)] + [
            PowerCoefficient(a * (-1j / c) ** n / math.factorial(n), n + 2)
            for n in range(1, n_terms + 1)]

    @staticmethod
    def series_error_bound(omega: float, c0: float, r_max: float, n_terms: int) -> float:
        r"""A bound on the relative error of the truncated series in the kernel,
        :math:`|e^{-ikr} - \sum_{n \le N} (-ikr)^n/n!| \le (k r_{max})^{N+1}/(N+1)!` for real
        k (Taylor's remainder), ``r_max`` the plate's diameter (m)."""
        x = abs(omega) / c0 * r_max
        return x ** (n_terms + 1) / math.factorial(n_terms + 1)
