r"""A gap's exact elimination onto the structures' vacuum modes: the modal air load
:math:`Z(\omega) = Q^T G(\omega)^{-1} Q`, :math:`Q = \hat C \Phi` (what the reduced
operator :math:`T_r` of :mod:`~skfem_narrowgap.coupled.reduction` loses), and the pressure
:math:`G^{-1} Q v` of a start vector. For a uniform gap from its acoustic modes or a Krylov
reduction (:class:`FastAirLoad`), otherwise one sparse LU of G per omega. Time dependence
``exp(i omega t)``, omega in rad/s; Z in N/m per unit modal amplitude.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh

from ..solvers.linalg import ScaledLU

__all__ = ["GapReduction", "FastAirLoad", "DENSE_GAP_LIMIT", "KRYLOV_TOL"]

#: Free pressure DOFs up to which the fast air load uses all acoustic modes of the gap.
DENSE_GAP_LIMIT = 300
#: Relative change of Z (Frobenius norm) between two block Krylov sizes at which the air load
#: of a larger gap has converged at the omegas where it is evaluated.
KRYLOV_TOL = 1e-10


def _orthonormal(W: np.ndarray, V: np.ndarray) -> np.ndarray:
    """The directions of the columns of V not in the span of the orthonormal W: V
    orthogonalized against W twice, then an orthonormal basis of what is left above
    round-off (singular values > 1e-10 of the unit columns)."""
    norms = np.linalg.norm(V, axis=0)
    V = V[:, norms > 0] / norms[norms > 0]  # a zero column (a mode the gap does not see)
    for _ in range(2):
        V = V - W @ (W.T @ V)
    U, sv, _ = np.linalg.svd(V, full_matrices=False)
    return U[:, sv > 1e-10]


class FastAirLoad:
    r"""Z(omega) of a uniform gap, :math:`Z = Q^T (g_K S + g_M M_a)^{-1} Q`, from acoustic
    modes: with ``S psi = mu M_a psi`` (``Psi^T M_a Psi = I``),
    ``G^-1 = Psi diag(1 / (g_K mu + g_M)) Psi^T``, so that
    ``Z = Qt^T diag(1 / (g_K mu + g_M)) Qt`` (``Qt = Psi^T Q``) costs O(m^2 k) per omega.

    Up to :data:`DENSE_GAP_LIMIT` free pressure DOFs (mu, Psi) are all the gap's modes: Z is
    exact. Above, they are the Ritz pairs of the gap on the block Krylov space
    :math:`\mathcal{K}_J((S + c M_a)^{-1} M_a, (S + c M_a)^{-1} Q)` (``c`` a small shift
    that keeps a gap without open edges, S singular, factorable): the Galerkin reduction of
    the symmetric pencil onto it matches the first 2J moments of Z in the ratio
    ``g_M / g_K`` about ``c`` (the Pade-type property of symmetric Lanczos reduction), the
    static response (J = 1) included. The space grows by one block (m columns, one solve
    with the LU of ``S + c M_a``) until Z changes by less than :data:`KRYLOV_TOL` at every
    omega where it is asked for (:meth:`converge`); only the starting values of the
    eigensolver depend on it. The space is kept (in the panel's ``reduction_cache``, shared
    by its copies) and grows with the omegas asked for, so a later call may start from a
    larger one: results are reproducible to the eigensolver's ``tol``, not to the last digit.
    """

    def __init__(self, block, Q: np.ndarray, cache: dict | None = None) -> None:
        cache = {} if cache is None else cache
        self.S, self.Ma, self.Q = block.S, block.Ma, Q
        n = self.S.shape[0]
        self.krylov = n > DENSE_GAP_LIMIT
        self.previous: tuple[np.ndarray, np.ndarray] | None = None
        if not self.krylov:
            if "gap_modes" not in cache:  # the gap's own modes: once per gap mesh and edges
                cache["gap_modes"] = block.gap.modes()  # dense, shared by GapFE's copies
            self.mu, self.psi = cache["gap_modes"]
            self.Qt = self.psi.T @ Q
            return
        c = 1e-8 * float(self.S.diagonal().max() / self.Ma.diagonal().max())
        self.lu = ScaledLU(sp.csc_matrix(self.S + c * self.Ma))
        self.W = np.zeros((n, 0))
        self.SW = np.zeros((n, 0))
        self.MW = np.zeros((n, 0))
        self.next = self.lu.solve(Q)  # the next block of the Krylov space
        self.extend()

    @property
    def size(self) -> int:
        """Number of gap modes (or Ritz vectors) in Z."""
        return self.mu.size

    def extend(self) -> bool:
        """Add the next Krylov block; False when it brings no new direction (the space is
        invariant: Z is then exact)."""
        N = _orthonormal(self.W, self.next)
        if N.shape[1] == 0:
            return False
        if self.W.shape[1]:
            self.previous = (self.mu, self.Qt)
        MN = np.asarray(self.Ma @ N)
        self.W = np.hstack([self.W, N])
        self.SW = np.hstack([self.SW, np.asarray(self.S @ N)])
        self.MW = np.hstack([self.MW, MN])
        self.next = self.lu.solve(MN)
        Sr, Mr = self.W.T @ self.SW, self.W.T @ self.MW
        self.mu, Y = eigh(0.5 * (Sr + Sr.T), 0.5 * (Mr + Mr.T))
        self.psi = self.W @ Y  # Psi^T M_a Psi = I
        self.Qt = self.psi.T @ self.Q
        return True

    def converge(self, gK: np.ndarray, gM: np.ndarray) -> None:
        """Grow the Krylov space until Z at the scalars ``(gK, gM)`` (1-D arrays, one pair
        per omega; of more than 16, every 4th) changes by less than :data:`KRYLOV_TOL` from
        one block to the next."""
        if not self.krylov:
            return
        gK, gM = np.atleast_1d(gK), np.atleast_1d(gM)
        if gK.size > 16:  # a contour's points: Z varies smoothly along it, every 4th will do
            gK, gM = gK[::4], gM[::4]
        while True:
            if self.previous is not None:
                Z = self._modal(gK, gM, self.mu, self.Qt)
                dZ = Z - self._modal(gK, gM, *self.previous)
                size = np.linalg.norm(Z, axis=(1, 2))
                if np.all(np.linalg.norm(dZ, axis=(1, 2)) <= KRYLOV_TOL * size):
                    return  # (Z = 0, a gap no vacuum mode moves, is converged too)
            if self.W.shape[1] >= self.S.shape[0] or not self.extend():
                return  # the whole space, or an invariant one: Z is exact

    @staticmethod
    def _modal(gK, gM, mu, Qt) -> np.ndarray:
        weights = 1.0 / (np.outer(gK, mu) + gM[:, None])  # (n, k)
        return np.matmul(Qt.T[None], weights[:, :, None] * Qt[None])

    def pressure(self, gK: complex, gM: complex, v: np.ndarray) -> np.ndarray:
        """``G^-1 Q v`` (free pressure DOFs) for the scalars (g_K, g_M)."""
        self.converge(gK, gM)
        return self.psi @ ((self.Qt @ v) / (gK * self.mu + gM))

    def batch(self, gK: np.ndarray, gM: np.ndarray) -> np.ndarray:
        """Z at many omega at once: (n, m, m) for the arrays of scalars (g_K, g_M)."""
        self.converge(gK, gM)
        return self._modal(gK, gM, self.mu, self.Qt)

    def __call__(self, gK: complex, gM: complex) -> np.ndarray:
        """Z for the scalars (g_K, g_M) of G = g_K S + g_M M_a at one omega."""
        return self.batch(np.array([gK]), np.array([gM]))[0]


class GapReduction:
    """A gap's exact elimination onto the vacuum modes of a reduction ``red``: the modal air
    load ``Z = Q^T G^-1 Q`` (what T_r loses) and the pressure ``G^-1 Q v`` of a start vector;
    ``Q`` and the :class:`FastAirLoad` are kept in ``red.shared`` (per reduction size)."""

    def __init__(self, block, red) -> None:
        self.block, self.red = block, red
        key = f"Q {block.field}"
        if key not in red.shared:
            red.shared[key] = np.asarray(block.coupling @ red.phi)
        self.Q = red.shared[key]
        self._last: tuple[complex, np.ndarray] | None = None

    def fast(self) -> FastAirLoad:
        key = f"fast {self.block.field}"
        if key not in self.red.shared:
            cache = self.red.cache.setdefault(f"gap {self.block.field}", {})
            self.red.shared[key] = FastAirLoad(self.block, self.Q, cache)
        return self.red.shared[key]

    def pressure_response(self, om: complex) -> np.ndarray:
        """``G(omega)^-1 Q`` by one sparse LU (kept for the next call at the same omega)."""
        if self._last is None or self._last[0] != om:
            self._last = (om, ScaledLU(self.block.matrix(om)).solve(self.Q.astype(complex)))
        return self._last[1]

    def load(self, om: complex) -> np.ndarray:
        if self.block.uniform:
            return self.fast()(*self.block.scalars(om))
        return self.Q.T @ self.pressure_response(om)

    def batch(self, oms: np.ndarray) -> np.ndarray:
        if self.block.uniform:  # a uniform gap takes arrays
            return self.fast().batch(self.block.g_K(oms), self.block.g_M(oms))
        return np.array([self.load(om) for om in oms])

    def start(self, om: complex, v: np.ndarray) -> np.ndarray:
        if self.block.uniform:
            return self.fast().pressure(*self.block.scalars(om), v)
        return self.pressure_response(om) @ v
