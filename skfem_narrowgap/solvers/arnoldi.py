r"""Eigenpairs of a large split operator near given starting pairs, all from one
factorization: nonlinear Arnoldi with residual inverse iteration (matrices only).

H. Voss, *An Arnoldi method for nonlinear eigenvalue problems*, BIT 44 (2004): the search
space grows by ``T(sigma)^-1 r`` with the residuals ``r`` of the current approximations; the
problem projected onto it is small and dense, solved by the Rayleigh functional iteration
(:func:`_small_eigenpair`). Time convention ``exp(i omega t)``, omega in rad/s.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .linalg import STENCIL, ScaledLU, stencil_slope, stencil_step
from .nep import rounding_bound
from .operator import SplitOperator
from .threads import solver_threads

__all__ = ["subspace_eigenpairs", "ShiftedBasis", "RESIDUAL_TOL", "STAGNATION_TOL"]

#: Relative residual (as :meth:`SplitOperator.residual_norm`) at which the vector of a pair
#: from :func:`subspace_eigenpairs` has converged.
RESIDUAL_TOL = 1e-15
#: A vector that stops improving is accepted only below this residual (round-off of a stiff
#: plate); above it the pair counts as not converged and the caller iterates it on its own.
STAGNATION_TOL = 1e-13


def _stencil(terms, w: np.ndarray) -> np.ndarray:
    """``[f_k(w_j)]`` of shape (len(w), len(terms)): one call per term on the array ``w``
    where the coefficient takes arrays (the gap's do), else one per point."""
    out = np.empty((w.size, len(terms)), dtype=complex)
    for k, t in enumerate(terms):
        try:
            v = np.broadcast_to(np.asarray(t.coefficient(w), dtype=complex), w.shape)
        except (TypeError, ValueError):
            v = np.array([complex(t.coefficient(wj)) for wj in w])
        out[:, k] = v
    return out


def _small_eigenpair(Ar: list[np.ndarray], terms, om: complex, z: np.ndarray,
                     maxiter: int = 60) -> tuple[complex, np.ndarray]:
    """One eigenpair of the small dense split problem ``M(omega) = sum_k f_k(omega) Ar_k``
    near (om, z): the Rayleigh functional iteration (as :func:`refine_eigenpair`, dense)."""
    z = z / np.linalg.norm(z)
    for _ in range(maxiter):
        forms = np.array([z @ (A @ z) for A in Ar])
        for _ in range(50):  # scalar Newton on p(omega) = z^T M(omega) z = 0
            h = stencil_step(om)  # p and the five-point p' of linalg.derivative, one call each
            values = _stencil(terms, om + h * np.array([0.0, *STENCIL])) @ forms
            step = values[0] / stencil_slope(values[1:], h)
            om = om - step
            if abs(step) <= 1e-15 * abs(om):
                break
        M_om = sum(complex(t.coefficient(om)) * A for t, A in zip(terms, Ar, strict=True))
        Mp = sum(complex(t.slope(om)) * A for t, A in zip(terms, Ar, strict=True))
        try:
            z_new = np.linalg.solve(M_om, Mp @ z)
        except np.linalg.LinAlgError:  # om is an eigenvalue to working precision
            break
        z_new /= np.linalg.norm(z_new)
        if abs(abs(np.vdot(z_new, z)) - 1) <= 1e-15:
            z = z_new
            break
        z = z_new
    return om, z


class _Group:
    """Terms with one coefficient (K and C of a coupled panel: ``f = 1``) and their products
    ``D A D Y`` kept on the rows the matrices touch only (a mass matrix: the plate rows; the
    gap's: the pressure rows), for the memory of a large basis."""

    def __init__(self, terms: list, n: int) -> None:
        self.term = terms[0]  # coefficient and slope of every term of the group
        self.matrices = [t.matrix for t in terms]
        touched = np.zeros(n, dtype=bool)
        for A in self.matrices:
            touched[np.diff(sp.csr_matrix(A).indptr) > 0] = True
        self.rows = np.flatnonzero(touched)
        self.AY = np.zeros((self.rows.size, 0), dtype=complex)

    def append(self, N: np.ndarray, d: np.ndarray) -> None:
        """Add the rows of ``D (sum A) D N``."""
        P = sum(A @ (d[:, None] * N) for A in self.matrices)
        self.AY = np.hstack([self.AY, d[self.rows, None] * P[self.rows]])


def _groups(terms) -> list:
    """The terms grouped by equal coefficients (and derivatives), in order."""
    out: list[list] = []
    for t in terms:
        for g in out:
            if g[0].coefficient == t.coefficient and g[0].derivative == t.derivative:
                g.append(t)
                break
        else:
            out.append([t])
    return out


class ShiftedBasis:
    """The search space of :func:`subspace_eigenpairs`: an orthonormal basis Y in the
    symmetrically scaled coordinates (``x = d * y``), the products ``A~_k Y`` of the terms
    (grouped by coefficient, on the rows each group touches), and one LU of ``T(sigma)``.

    Parameters
    ----------
    operator : SplitOperator
    sigma : complex
        The shift (rad/s).
    """

    def __init__(self, operator: SplitOperator, sigma: complex) -> None:
        self.operator = operator
        T = operator.matrix(sigma)
        self.d = d = 1.0 / np.sqrt(np.maximum(np.abs(T.diagonal()), 1e-300))
        cols = np.repeat(np.arange(operator.n), np.diff(T.indptr))
        #: ``|D T(sigma) D|_F``: the scale of the relative residuals
        self.frob = float(np.sqrt(np.sum(np.abs(T.data * d[T.indices] * d[cols]) ** 2)))
        del cols
        self.lu = ScaledLU(T)  # scales by the same d: solves T x = b
        del T  # memory: only the factors stay
        self.groups = [_Group(g, operator.n) for g in _groups(operator.terms)]
        #: one term per group: the coefficients of the projected problem
        self.terms = [g.term for g in self.groups]
        self.Y = np.zeros((operator.n, 0), dtype=complex)

    @property
    def size(self) -> int:
        """Number of basis vectors."""
        return self.Y.shape[1]

    def solve(self, r: np.ndarray) -> np.ndarray:
        """``(D T(sigma) D)^-1 r`` (r of shape (n,) or (n, k): one block solve)."""
        d = self.d if r.ndim == 1 else self.d[:, None]
        return self.lu.solve(r / d) / d

    def extend(self, vectors) -> None:
        """Orthonormalize ``vectors`` against Y (twice) and append the new directions."""
        new = []
        for v in vectors:
            v = v / np.linalg.norm(v)
            for _ in range(2):
                for W in (self.Y, *([np.column_stack(new)] if new else [])):
                    v = v - W @ (W.conj().T @ v)
            # keep every direction above round-off: with the shift next to an eigenvalue,
            # T(sigma)^-1 r is nearly the eigenvector, the new part small but essential
            if np.linalg.norm(v) > 1e-13:
                new.append(v / np.linalg.norm(v))
        if new:
            N = np.column_stack(new)
            self.Y = np.hstack([self.Y, N])
            for g in self.groups:
                g.append(N, self.d)

    def projected(self) -> list[np.ndarray]:
        """``[Y^T A~_g Y]`` per group of terms: the small split problem (symmetric)."""
        return [self.Y[g.rows].T @ g.AY for g in self.groups]

    def residual(self, om: complex, z: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
        """For the lifted ``u = Y z`` at om: the scaled residual ``A~(om) u``, its norm
        relative to ``|D T(sigma) D|_F |u|``, and the unscaled unit vector ``x = d u``."""
        r = np.zeros(self.operator.n, dtype=complex)
        for g in self.groups:
            r[g.rows] += complex(g.term.coefficient(om)) * (g.AY @ z)
        u = self.Y @ z
        x = self.d * u
        return r, float(np.linalg.norm(r) / (self.frob * np.linalg.norm(u))), x / np.linalg.norm(x)


def subspace_eigenpairs(operator: SplitOperator, starts: list[tuple[complex, np.ndarray]],
                        tol: float, maxiter: int = 60, sigma: complex | None = None
                        ) -> list[tuple[complex, np.ndarray, int, float]]:
    """Eigenpairs of a complex-symmetric split operator near the starting pairs, all from
    ONE factorization: nonlinear Arnoldi with residual inverse iteration (H. Voss, *An
    Arnoldi method for nonlinear eigenvalue problems*, BIT 44, 2004).

    The basis V (symmetrically scaled coordinates, orthonormal) starts from the starting
    vectors; the problem projected onto it, ``V^T A~_k V`` (split: one small matrix per
    term), gives each eigenpair by :func:`_small_eigenpair`; V grows by
    ``T~(sigma)^-1 r~_j`` with the residuals ``r~_j`` of the lifted pairs, one LU of
    ``T(sigma)`` serving every mode and iteration. A pair has converged when the relative
    change of its omega is <= ``tol`` (or below the rounding bound of
    :func:`rounding_bound`, for a stiff plate).

    Parameters
    ----------
    operator : SplitOperator
        Complex symmetric and split.
    starts : list of (complex, ndarray)
        Starting eigenvalues (rad/s) and vectors (length n).
    tol : float
        Relative change of omega at which a pair has converged.
    maxiter : int
        Expansions of V.
    sigma : complex, optional
        The shift; default the starting eigenvalue nearest the centre of the others.

    Returns
    -------
    list of tuple
        ``(omega, x, iterations, change)`` per starting pair, in the order of ``starts``;
        ``x`` unscaled, unit norm. A pair that did not converge
        has ``change > tol`` (the caller decides what to do with it).
    """
    with solver_threads():
        if not operator.is_split or not operator.symmetric:
            raise ValueError("subspace_eigenpairs needs a split, complex-symmetric operator")
        oms = np.array([complex(s[0]) for s in starts])
        if sigma is None:
            centre = np.exp(np.mean(np.log(oms)))
            sigma = complex(oms[np.argmin(np.abs(oms - centre))])
        basis = ShiftedBasis(operator, sigma)
        basis.extend([np.asarray(s[1], dtype=complex) / basis.d for s in starts])
        zs = [basis.Y.conj().T @ (np.asarray(s[1], dtype=complex) / basis.d) for s in starts]
        out: list = [None] * len(starts)
        prev = oms.copy()
        last_res = np.full(len(starts), np.inf)
        before_res = np.full(len(starts), np.inf)
        for it in range(1, maxiter + 1):
            Ar = basis.projected()
            residuals = []
            for j in (j for j in range(len(starts)) if out[j] is None):
                z0 = np.concatenate([zs[j], np.zeros(basis.size - zs[j].size)])
                om, zs[j] = _small_eigenpair(Ar, basis.terms, prev[j], z0)
                r, res, x = basis.residual(om, zs[j])
                change = abs(om - prev[j]) / abs(om)
                prev[j] = om
                # omega converges twice as fast as the vector (symmetric T): the vector must
                # converge too, to RESIDUAL_TOL, or stagnate at round-off (a stiff plate): no
                # gain over two expansions (one can be a pause on the way down)
                stalled = res > 0.9 * last_res[j] and last_res[j] > 0.9 * before_res[j]
                vector_done = res <= RESIDUAL_TOL or (it >= 8 and stalled
                                                      and res <= STAGNATION_TOL)
                before_res[j], last_res[j] = last_res[j], res
                if it > 1 and vector_done and (change <= tol
                                               or change <= rounding_bound(operator, om, x)):
                    out[j] = (om, x, it, change)
                else:
                    residuals.append(r)
            if all(o is not None for o in out):
                break
            solved = basis.solve(np.column_stack(residuals))  # one block solve
            basis.extend(list(solved.T))
        for j, o in enumerate(out):
            if o is None:
                x = basis.d * (basis.Y @ zs[j])
                out[j] = (prev[j], x / np.linalg.norm(x), maxiter, np.inf)
        return out
