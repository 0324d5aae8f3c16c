r"""The vacuum-mode reduction of a coupled panel: :math:`T_r(\omega) = \Lambda - \omega^2 I -
Z(\omega)`, exact in the gap (a large one: converged to :data:`KRYLOV_TOL` where evaluated).

The structures' vacuum modes :math:`\Phi` (:func:`~skfem_narrowgap.fe.vacuum.free_vacuum_modes`,
mass-normalised, :math:`\Lambda = \mathrm{diag}(\omega_{vac}^2)`, from the K and M terms),
the other terms on the structures' rows projected (:math:`f_k(\omega) \Phi^T A_k \Phi`: a
loss factor), and each block's unknowns eliminated exactly by the block's own reduction
(:meth:`~skfem_narrowgap.coupled.blocks.Block.reduction`): a gap's modal air load
:math:`Z = Q^T G(\omega)^{-1} Q`, :math:`Q = \hat C \Phi` (:class:`GapReduction`: for a
uniform gap from its acoustic modes or a Krylov reduction, :class:`FastAirLoad`; otherwise
one sparse LU of G per omega), a radiating face's projected load. A block without a
reduction of its own makes the search eliminate all the blocks' unknowns together by one
sparse LU per omega (:class:`JointElimination`), exact as well.
Time dependence ``exp(i omega t)``, omega in rad/s; Z in N/m per unit modal amplitude.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh

from ..fe.vacuum import DENSE_LIMIT, free_vacuum_modes
from ..solvers.linalg import ScaledLU
from .gap_block import GapBlock
from .system import CoupledSystem

__all__ = ["VacuumReduction", "GapReduction", "JointElimination", "FastAirLoad",
           "DENSE_GAP_LIMIT", "KRYLOV_TOL"]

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

    def __init__(self, block: GapBlock, Q: np.ndarray, cache: dict | None = None) -> None:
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


#: Free DOFs up to which a structure's vacuum modes are all its modes (dense; a rigid body)
DENSE_STRUCTURE_LIMIT = DENSE_LIMIT


def _lowest_modes(K: sp.spmatrix, M: sp.spmatrix, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` lowest vacuum modes (at most one fewer than the free DOFs: shift-invert
    Lanczos), or all of a structure with few DOFs (dense)."""
    n = K.shape[0]
    if n <= DENSE_STRUCTURE_LIMIT:
        return eigh(K.toarray(), M.toarray())
    return free_vacuum_modes(K, M, min(k, n - 1))


class GapReduction:
    """A gap's exact elimination onto the vacuum modes of a reduction ``red``: the modal air
    load ``Z = Q^T G^-1 Q`` (what T_r loses) and the pressure ``G^-1 Q v`` of a start vector;
    ``Q`` and the :class:`FastAirLoad` are kept in ``red.shared`` (per reduction size)."""

    def __init__(self, block: GapBlock, red: VacuumReduction) -> None:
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


class JointElimination:
    r"""All the blocks' unknowns b eliminated together by one sparse LU per omega, for
    blocks without a reduction of their own: with the full operator split into the
    structures' rows s and the rest,
    :math:`T_r = \Phi^T T_{ss} \Phi - (T_{bs} \Phi)^T T_{bb}^{-1} (T_{bs} \Phi)` and the start
    vector's :math:`x_b = -T_{bb}^{-1} T_{bs} \Phi v` (T complex symmetric)."""

    def __init__(self, system: CoupledSystem, phi: np.ndarray) -> None:
        self.system, self.phi, self.ns = system, phi, system.n_plate
        self._last: tuple | None = None

    def _solve(self, om: complex):
        if self._last is None or self._last[0] != om:
            T = self.system.operator.matrix(om).tocsr()
            ns = self.ns
            TbsPhi = np.asarray(T[ns:, :ns] @ self.phi)
            Y = ScaledLU(T[ns:, ns:].tocsc()).solve(TbsPhi.astype(complex))
            Tr = self.phi.T @ (T[:ns, :ns] @ self.phi) - TbsPhi.T @ Y
            self._last = (om, Tr, Y)
        return self._last[1], self._last[2]

    def __call__(self, om: complex) -> np.ndarray:
        return self._solve(om)[0]

    def start(self, om: complex, v: np.ndarray) -> np.ndarray:
        return -(self._solve(om)[1] @ v)


class VacuumReduction:
    """The reduction of ``system`` onto ``n_vacuum`` vacuum modes per structure (module
    docstring).

    Lambda, Phi and each gap's Q depend on the structures and the coupling only, not on h0,
    the gas or the model: they are kept in ``system.reduction_cache``, which the copies made
    by :meth:`CoupledPanel.with_gap_parameters` share, so that a sweep over gap widths or
    models computes them once per reduction size.

    Attributes
    ----------
    lam : ndarray
        Vacuum eigenvalues omega_vac^2, (rad/s)^2, ascending.
    phi : ndarray
        Shape (free structure DOFs, m): the vacuum modes, ``Phi^T M Phi = I``.
    parts : list
        Per block with unknowns, its reduction (``load``, ``batch``, ``start``); empty when
        they are eliminated together (``joint``, a :class:`JointElimination`).
    """

    def __init__(self, system: CoupledSystem, n_vacuum: int) -> None:
        cache = system.reduction_cache
        if n_vacuum not in cache:
            cache[n_vacuum] = self._vacuum(system, n_vacuum)
        self.shared = cache[n_vacuum]
        self.cache, self.system = cache, system
        self.lam, self.phi = self.shared["lam"], self.shared["phi"]
        self.projected = self._projected(system)
        # every block with unknowns or a remainder of its own is eliminated by its reduction
        parts = [b.reduction(self) for b in system.blocks
                 if b.fields(system) or b.remainder(system) is not None]
        self.joint = JointElimination(system, self.phi) if None in parts else None
        self.parts = [] if self.joint is not None else parts

    @property
    def Q(self) -> np.ndarray:
        """``C_hat Phi``: the free pressure DOFs of all gaps x m."""
        Qs = [p.Q for p in self.parts if isinstance(p, GapReduction)]
        return np.vstack(Qs) if Qs else np.zeros((0, self.m))

    def _projected(self, system: CoupledSystem) -> list:
        """``(term, Phi^T A Phi)`` of the terms other than K and M with entries on the
        structures' rows and columns (kept per reduction size)."""
        if "projected" not in self.shared:
            ns, out = system.n_plate, []
            for t in system.operator.terms:
                if t.name in ("K", "M"):
                    continue
                A = sp.csr_matrix(t.matrix)[:ns, :ns]
                if A.nnz:
                    out.append((t.name, self.phi.T @ (A @ self.phi)))
            self.shared["projected"] = out
        return [(system.operator.term(name), P) for name, P in self.shared["projected"]]

    @staticmethod
    def _vacuum(system: CoupledSystem, n_vacuum: int) -> dict:
        if system.joined:  # springs join the structures: their vacuum modes together
            lam, phi = _lowest_modes(system.plate_block("K", None),
                                     system.plate_block("M", None), n_vacuum * len(system.plates))
            lam = np.clip(lam, 0.0, None)
        else:
            phis, lams = [], []
            for i in range(len(system.plates)):
                # the structure's own blocks of K and M (springs and point masses included)
                lam, modes = _lowest_modes(system.plate_block("K", i),
                                           system.plate_block("M", i), n_vacuum)
                block = np.zeros((system.n_plate, lam.size))
                block[system.offsets[i]:system.offsets[i + 1]] = modes
                phis.append(block)
                lams.append(np.clip(lam, 0.0, None))
            lam = np.concatenate(lams)
            order = np.argsort(lam, kind="stable")
            lam, phi = lam[order], np.hstack(phis)[:, order]  # Phi^T M Phi = I
        return {"lam": lam, "phi": phi}

    @property
    def m(self) -> int:
        """Size of the reduction."""
        return len(self.lam)

    def start_vector(self, om: complex, v: np.ndarray) -> np.ndarray:
        """The full-problem vector of the reduced eigenvector v at om: structure part
        ``Phi v``, each block's unknowns from its reduction (a gap's pressure ``G(om)^-1 Q v``
        from its modes for a uniform gap, no LU)."""
        if self.joint is not None:
            rest = [self.joint.start(om, v)]
        else:
            rest = [p.start(om, v) for p in self.parts]
        x = np.concatenate([self.phi @ v, *rest])
        return x / np.linalg.norm(x)

    def batch(self, oms: np.ndarray) -> np.ndarray:
        """``T_r`` at every omega of the 1-D array ``oms``: (n, m, m)."""
        if self.joint is not None:
            return np.array([self(om) for om in oms])
        T = np.zeros((len(oms), self.m, self.m), dtype=complex)
        for p in self.parts:
            T -= p.batch(oms)
        for t, P in self.projected:
            T += np.array([t.coefficient(om) for om in oms])[:, None, None] * P[None]
        T[:, np.arange(self.m), np.arange(self.m)] += self.lam[None, :] - oms[:, None] ** 2
        return T

    def __call__(self, om: complex) -> np.ndarray:
        """``T_r(omega) = Lambda - omega^2 I + sum_k f_k Phi^T A_k Phi - sum_b Z_b(omega)``."""
        if self.joint is not None:
            return self.joint(om)
        T = np.diag(self.lam - om**2).astype(complex)
        for t, P in self.projected:
            T += t.coefficient(om) * P
        for p in self.parts:
            T -= p.load(om)
        return T
