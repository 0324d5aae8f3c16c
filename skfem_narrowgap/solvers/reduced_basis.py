"""The basis of a reduced model of a split-form operator (matrices only): Taylor moments at
expansion points, orthonormalized, with the products and the residual factor the error
estimate needs (the bases kept between sweeps: :mod:`~skfem_narrowgap.solvers.reduced_model`).

The method (scaling, moments, projection, the error estimate) is described in
:mod:`~skfem_narrowgap.solvers.rom`, whose :func:`~skfem_narrowgap.solvers.rom.reduced_sweep`
uses these. ``exp(i omega t)``, omega in rad/s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, onenormest

from .coefficients import merge_terms
from .linalg import ScaledLU
from .operator import SplitOperator, SplitVector

__all__ = ["taylor_coefficients", "evaluate", "inverse_norm", "Expansion", "ReducedBasis",
           "MOMENTS", "CIRCLE_POINTS", "MAX_DUALS", "REFINE_BELOW"]

#: Taylor moments per expansion point.
MOMENTS = 8
#: Points on the circle for the Taylor coefficients of the scalar functions.
CIRCLE_POINTS = 64
#: Tolerances below which each moment's solve is refined once (ReducedBasis.add_point). The
#: refinement only sharpens the basis (the estimate takes exact residuals): on the 64 x 64
#: flexible panel at tol 1e-8 the sweep took 3 factorizations either way and its largest
#: error against refined direct solves was 7.8e-9 unrefined, 8.1e-9 refined, at a fifth
#: less time unrefined.
REFINE_BELOW = 1e-9
#: Outputs up to which their dual problems enter the basis (the dual-weighted estimate);
#: with more, the tolerance applies to the state.
MAX_DUALS = 8


def taylor_coefficients(f: Callable[[complex], complex], sigma: complex, radius: float,
                        order: int, points: int = CIRCLE_POINTS) -> np.ndarray:
    """Coefficients ``c_j`` of ``f(sigma + radius t) = sum_j c_j t^j``, j = 0..order.

    The trapezoidal rule on ``|t| = 1`` (``points`` samples, an FFT): for f analytic in
    ``|omega - sigma| < rho radius`` the error is about ``max|f| rho^-points``.
    """
    theta = 2 * np.pi * np.arange(points) / points
    values = evaluate(f, sigma + radius * np.exp(1j * theta))
    return (np.fft.fft(values) / points)[: order + 1]


def evaluate(f: Callable[[complex], complex], omega: np.ndarray) -> np.ndarray:
    """``f`` at every entry of the 1-D ``omega``: in one call where f takes arrays (the gap
    coefficients do), else one call per entry."""
    try:
        v = np.asarray(f(omega), dtype=complex)
    except (TypeError, ValueError):
        v = None
    if v is None or v.shape not in ((), omega.shape):
        v = np.array([complex(f(w)) for w in omega])
    return np.broadcast_to(v, omega.shape).copy()


@dataclass
class _Point:
    sigma: complex
    radius: float
    conditioning: float = np.nan  # 1-norm condition estimate of the scaled T(sigma)


@dataclass
class Expansion:
    """One expansion point of a reduced basis: ``sigma`` and ``radius`` (rad/s), the Taylor
    coefficients ``c`` of the terms (terms x (moments + 1)), ``T0 = T(sigma)`` scaled, its
    LU and the 1-norm condition estimate of ``T0``."""

    sigma: complex
    radius: float
    c: np.ndarray
    T0: sp.spmatrix
    lu: ScaledLU
    conditioning: float


def _condition_estimate(A: sp.spmatrix, lu: ScaledLU) -> float:
    """``|A|_1 |A^-1|_1`` (Hager-Higham estimate of the inverse's norm, a few solves)."""
    n = A.shape[0]

    def adjoint(x):
        return np.conj(lu.solve(np.conj(x), trans="T"))

    # the estimator's blocks of columns in one solve each (half the time of one per column)
    inv = LinearOperator((n, n), matvec=lu.solve, matmat=lu.solve, dtype=complex,
                         rmatvec=adjoint, rmatmat=adjoint)
    return float(abs(A).sum(axis=0).max() * onenormest(inv))


class ReducedBasis:
    """The basis V (scaled coordinates) of a split operator and the quantities of its
    reduced model: ``V^H A_k V``, ``A_k V``, ``V^H b_j``.

    Parameters
    ----------
    operator : SplitOperator
        Must be split (no remainder).
    rhs : SplitVector
    d : ndarray
        The scaling (module docstring).
    """

    def __init__(self, operator: SplitOperator, rhs: SplitVector, d: np.ndarray,
                 duals: np.ndarray | None = None) -> None:
        if not operator.is_split:
            raise ValueError("a reduced model needs a split operator (no remainder); use the "
                             "direct sweep for a gap whose matrices change with frequency")
        self.operator, self.rhs, self.d = operator, rhs, d
        D = sp.diags(d)
        # terms of one coefficient are one term here (merge_terms): every product, residual
        # and moment below costs a merged term once
        self.f, matrices = merge_terms([t.coefficient for t in operator.terms],
                                       [t.matrix for t in operator.terms])
        self.A = [(D @ A @ D).tocsr() for A in matrices]
        self.b = [d * np.asarray(v, dtype=complex) for v in rhs.vectors]
        #: scaled output functionals l~ = D l (columns), whose dual solutions the basis holds
        self.duals = np.zeros((operator.n, 0)) if duals is None else np.asarray(duals)
        n = operator.n
        self.V = np.zeros((n, 0), dtype=complex)
        self.AV = [np.zeros((n, 0), dtype=complex) for _ in self.A]
        self.points: list[_Point] = []
        # (basis size, frequencies estimated at that size, residual factor or None)
        self._rq: tuple[int, int, np.ndarray | None] | None = None
        self._reduced: tuple | None = None  # (basis size, reduced matrices, right-hand sides)

    @property
    def size(self) -> int:
        """Number of basis vectors."""
        return self.V.shape[1]

    def add_point(self, sigma: complex, radius: float, moments: int = MOMENTS,
                  refine: bool = True) -> int:
        """Factorize T(sigma), add its Taylor moments (orthonormalized) to V; the number of
        vectors added. ``refine``: one step of iterative refinement per moment (for
        tolerances near the round-off of a direct solve, :data:`REFINE_BELOW`)."""
        return self.add_moments(self.expansion(sigma, radius, moments), refine)

    def expansion(self, sigma: complex, radius: float, moments: int = MOMENTS,
                  conditioning: bool = True) -> Expansion:
        """The factorization of T(sigma) in this basis' scaled coordinates and the Taylor
        coefficients of its terms on the circle of ``radius`` about sigma (rad/s): what
        :meth:`add_moments` needs, and what the bases of other right-hand sides of the same
        operator and scaling can share (:meth:`shares_expansions`). ``conditioning``: with
        the condition estimate of T(sigma) (else NaN)."""
        c = np.array([taylor_coefficients(f, sigma, radius, moments)
                      for f in self.f])  # (merged terms, moments + 1)
        T0 = sum(ck[0] * Ak for ck, Ak in zip(c, self.A, strict=True))
        lu = ScaledLU(T0)
        return Expansion(complex(sigma), float(radius), c, T0, lu,
                         _condition_estimate(T0, lu) if conditioning else np.nan)

    def shares_expansions(self, other: ReducedBasis) -> bool:
        """True if an :meth:`expansion` of ``other`` serves this basis: the same operator
        and the same scaling."""
        return other.operator is self.operator and np.array_equal(other.d, self.d)

    def add_moments(self, e: Expansion, refine: bool = True) -> int:
        """Add the Taylor moments at the expansion ``e`` (of this basis or one that
        :meth:`shares_expansions`) to V, orthonormalized; the number of vectors added."""
        return self.add_moments_of([self], e, refine)[0]

    @staticmethod
    def add_moments_of(bases: list[ReducedBasis], e: Expansion, refine: bool = True
                       ) -> list[int]:
        """:meth:`add_moments` for several bases that share the expansion ``e``: their
        primal moments in one recursion, a column per basis (a block of right-hand sides
        per solve and per product: half the time of a column at a time); the vectors each
        added."""
        first = bases[0]
        moments = e.c.shape[1] - 1
        rhs = []
        for b in bases:
            g = np.array([taylor_coefficients(gj, e.sigma, e.radius, moments)
                          for gj in b.rhs.coefficients])
            B = np.array(b.b)  # (J, n): the right-hand sides' fixed vectors
            rhs.append([g[:, m] @ B for m in range(moments + 1)])
        blocks = [np.column_stack([r[m] for r in rhs]) for m in range(moments + 1)]
        primal = first.taylor_moments(e.lu, e.T0, e.c, blocks, refine)  # (n, bases) a moment
        added = []
        m_dual = max(2, moments // 2)  # the dual enters the estimate's second-order term only
        for j, b in enumerate(bases):
            # the dual problems T^T q = l~ (T symmetric: the same LU), fixed right-hand sides
            duals = [first.taylor_moments(e.lu, e.T0, e.c[:, : m_dual + 1],
                                          [lj] + [np.zeros_like(lj)] * m_dual, refine)
                     for lj in b.duals.T.astype(complex)]
            b.points.append(_Point(e.sigma, e.radius, e.conditioning))
            added.append(b.extend(np.column_stack([x[:, j] for x in primal]
                                                   + [x for q in duals for x in q])))
        return added

    def taylor_moments(self, lu: ScaledLU, T0: sp.spmatrix, c: np.ndarray,
                       b: list[np.ndarray], refine: bool = True) -> list[np.ndarray]:
        """Taylor moments x_m = T0^-1 (b_m - sum_i T_i x_(m-i)) (module docstring, step 2)
        in this basis' scaled coordinates, for the right-hand sides' Taylor coefficients
        ``b`` (vectors (n,) or blocks (n, k), a column per right-hand side),
        with ``refine`` each solve refined once (:data:`REFINE_BELOW`). The refinement
        only sharpens the basis: the error estimate takes the exact residual of whatever
        the basis holds.

        Each moment's products ``A_k x_m`` are formed once and kept for the later
        right-hand sides (``K m`` products instead of ``K m^2 / 2``), for the terms whose
        coefficients vary (constants have no higher Taylor coefficients)."""
        varying = [k for k in range(c.shape[0]) if np.any(c[k, 1:] != 0)]
        xs: list[np.ndarray] = []
        products: list[dict[int, np.ndarray]] = []  # A_k x_j of the varying terms
        for m in range(len(b)):
            rhs = b[m]
            for i in range(1, m + 1):
                for k in varying:
                    if c[k, i] != 0:
                        rhs = rhs - c[k, i] * products[m - i][k]
            x = lu.solve(rhs)
            xs.append(x + lu.solve(rhs - T0 @ x) if refine else x)  # one refinement step
            if m + 1 < len(b):
                products.append({k: self.A[k] @ xs[-1] for k in varying})
        return xs

    def extend(self, X: np.ndarray) -> int:
        """Orthonormalize the columns of X against V and each other (twice: each pass
        against V and the columns kept before), keep those with a new direction; update the
        products. The first pass against V is one product for every column (it does not
        depend on the others)."""
        nrm0 = np.linalg.norm(X, axis=0)
        X = X[:, nrm0 > 0] / nrm0[nrm0 > 0]
        if self.size:
            X = X - self.V @ (self.V.conj().T @ X)
        added: list[np.ndarray] = []
        for v in X.T:
            for sweep in range(2):
                if sweep and self.size:
                    v = v - self.V @ (self.V.conj().T @ v)
                if added:
                    W = np.column_stack(added)
                    v = v - W @ (W.conj().T @ v)
            nrm = np.linalg.norm(v)
            if nrm > 1e-10:
                added.append(v / nrm)
        if not added:
            return 0
        Vn = np.column_stack(added)
        self.V = np.hstack([self.V, Vn])
        self.AV = [np.hstack([W, Ak @ Vn]) for W, Ak in zip(self.AV, self.A, strict=True)]
        return Vn.shape[1]

    def reduced(self) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """``[W^H A_k V]`` and ``[W^H b_j]`` with the test basis W: ``conj(V)`` for a
        complex-symmetric operator (``V^T A V``: symmetric reduced matrices, and the reduced
        dual problem is the primal one), else V (Galerkin)."""
        r = self.size
        if self._reduced is not None and self._reduced[0] == r:
            return self._reduced[1], self._reduced[2]
        Wh = self.V.T if self.operator.symmetric else self.V.conj().T
        r0 = self._reduced[0] if self._reduced is not None else 0
        if r0 == 0 or r0 > r:
            Ar = [Wh @ W for W in self.AV]
        else:  # the basis grew by columns: only the new rows and columns (n r (r - r0))
            Ar = []
            for old, W in zip(self._reduced[1], self.AV, strict=True):
                new = np.empty((r, r), dtype=complex)
                new[:r0, :r0] = old
                new[:, r0:] = Wh @ W[:, r0:]
                new[r0:, :r0] = Wh[r0:] @ W[:, :r0]
                Ar.append(new)
        self._reduced = (r, Ar, [Wh @ b for b in self.b])
        return Ar, self._reduced[2]

    def coefficients(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``f_k(omega_i)`` (n_f x terms) and ``g_j(omega_i)`` (n_f x right-hand sides)."""
        f = np.column_stack([evaluate(fk, omega) for fk in self.f])
        g = np.column_stack([evaluate(gj, omega) for gj in self.rhs.coefficients])
        return f, g

    def residual_factor(self, frequencies: int) -> np.ndarray | None:
        """The triangular ``R`` of the thin QR of ``S = [A_1 V, ..., A_K V, b_1, ..., b_J,
        l~_1, ...]`` (n x m), with ``|S c| = |R c|`` for every combination of its columns, or
        None: :meth:`residual_norms` then forms ``S c`` from the kept products.

        ``R`` (m x m: as accurate as forming the residuals) once the QR's cost (``n m^2``)
        is repaid by the products it saves (``(n - m) m`` per frequency) over the
        ``frequencies`` about to be estimated and the earlier estimates at this basis size.
        While a basis grows by a point every few estimates, a QR per size cost more than
        every product it saved (the 12 x 12 stowed wing: 3-5 s a point against 29 ms for a
        factorization). S itself is never kept: stacking it anew at every size cost more
        than the products (the stowed wing: 0.8 s of 8).
        """
        if self._rq is not None and self._rq[0] == self.size and self._rq[2] is not None:
            return self._rq[2]
        seen = frequencies + (self._rq[1] if self._rq is not None and self._rq[0] == self.size
                              else 0)
        n = self.operator.n
        m = len(self.AV) * self.size + len(self.b) + self.duals.shape[1]
        if m >= n or seen * (n - m) < n * m:
            self._rq = (self.size, seen, None)
            return None
        S = np.hstack([*self.AV, np.column_stack(self.b), self.duals.astype(complex)])
        self._rq = (self.size, seen, np.linalg.qr(S, mode="r"))
        return self._rq[2]

    def residual_norms(self, factor: np.ndarray | None, Z: np.ndarray, f: np.ndarray,
                       tail: np.ndarray) -> np.ndarray:
        """``|sum_k f_k A_k V z + [b, l~] tail|`` per frequency (the columns of ``Z``, r x
        n_f; ``f`` n_f x terms; ``tail`` n_f x (J + duals)), from the ``factor`` of
        :meth:`residual_factor`."""
        if factor is not None:
            c = np.vstack([Z * f[:, k] for k in range(f.shape[1])] + [tail.T])
            return np.linalg.norm(factor @ c, axis=0)
        fixed = np.column_stack(self.b + [self.duals.astype(complex)])
        R = fixed @ tail.T
        for k, W in enumerate(self.AV):
            R += W @ (Z * f[:, k])
        return np.linalg.norm(R, axis=0)

    def solve(self, omega: np.ndarray):
        """Reduced solutions ``z`` (r x n_f), the coefficients, the reduced matrices ``M``
        (n_f x r x r) and their LU factors, ``|A_r^-1|_2`` (:func:`inverse_norm`) and the
        reduced right-hand sides (n_f x r) at every omega."""
        Ar, br = self.reduced()
        f, g = self.coefficients(omega)
        r = self.size
        M = (f @ np.array(Ar).reshape(len(Ar), r * r)).reshape(-1, r, r)  # sum_k f_k A_r,k
        rhs = g @ np.array(br)  # (n_f, r)
        # one LU per frequency serves the primal, the dual solutions and the norm (an SVD
        # per frequency for the norm alone cost 6 times as much)
        lu = scipy.linalg.lu_factor(M, check_finite=False)
        Z = scipy.linalg.lu_solve(lu, rhs[:, :, None], check_finite=False)[:, :, 0].T
        return Z, f, g, M, lu, inverse_norm(lu, rhs), rhs


def inverse_norm(lu: tuple[np.ndarray, np.ndarray], start: np.ndarray, *, rtol: float = 1e-2,
                 max_iter: int = 12) -> np.ndarray:
    """``|M^-1|_2`` of a stack of matrices (n_f x r x r) from their LU factors
    (:func:`scipy.linalg.lu_factor` of the stack) by power iteration on ``M^-H M^-1``.

    A lower bound that increases to the norm with each step, at the rate
    ``(s_2 / s_1)^2`` of the two largest singular values of ``M^-1``: quick where one mode
    resonates (``s_1 >> s_2``: within 1 %); where they cluster it may stop up to 10-15 %
    below the norm, as every singular value of the cluster is near it. Starts from
    ``start`` (n_f x r; the reduced load, which excites the resonant mode) plus a fixed
    pseudo-random vector, so that no start is orthogonal to the largest singular vector.
    Each estimate stops when a step changes it by less than ``rtol``. It stands for
    ``|A^-1|`` in an estimate of the error, not a bound.
    """
    LU, piv = lu
    nf, r = LU.shape[:2]
    x = np.random.default_rng(0).standard_normal((nf, r)) * (1 + 1j) / np.sqrt(2 * r)
    scale = np.linalg.norm(start, axis=1, keepdims=True)
    x = x + np.divide(start, scale, out=np.zeros_like(x), where=scale > 0)
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    est = np.zeros(nf)
    active = np.arange(nf)  # the estimates still changing
    for _ in range(max_iter):
        part = (LU[active], piv[active])
        y = scipy.linalg.lu_solve(part, x[:, :, None], check_finite=False)
        new = np.linalg.norm(y[:, :, 0], axis=1)
        x = scipy.linalg.lu_solve(part, y, trans=2, check_finite=False)[:, :, 0]
        x /= np.maximum(np.linalg.norm(x, axis=1, keepdims=True), 1e-300)
        changing = np.abs(new - est[active]) > rtol * new
        est[active] = new
        active, x = active[changing], x[changing]
        if active.size == 0:
            break
    return est
