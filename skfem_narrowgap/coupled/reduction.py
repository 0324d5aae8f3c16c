r"""The vacuum-mode reduction of a coupled panel: :math:`T_r(\omega) = \Lambda - \omega^2 I -
Z(\omega)`, exact in the gap.

The plates' vacuum modes :math:`\Phi` (:func:`~skfem_narrowgap.fe.plate.vacuum_modes`,
mass-normalised, :math:`\Lambda = \mathrm{diag}(\omega_{vac}^2)`) and the modal air load
:math:`Z = Q^T G(\omega)^{-1} Q`, :math:`Q = \hat C \Phi`. For a uniform gap Z comes from the
gap's acoustic modes (:class:`FastAirLoad`); otherwise from one sparse LU of G per omega.
Time dependence ``exp(i omega t)``, omega in rad/s; Z in N/m per unit modal amplitude.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

from ..fe.plate import vacuum_modes
from ..solvers.linalg import ScaledLU
from .panel import CoupledPanel, GapBlock

__all__ = ["VacuumReduction", "FastAirLoad", "DENSE_GAP_LIMIT", "GAP_MODES"]

#: Free pressure DOFs up to which the fast air load uses all acoustic modes of the gap.
DENSE_GAP_LIMIT = 300
#: Acoustic modes of a larger gap in the fast air load (plus a static correction).
GAP_MODES = 120


def _gap_modes(block: GapBlock) -> tuple:
    """``(mu, Psi, c, LU of S + c M_a or None)``: all modes of a small gap (exact), the
    :data:`GAP_MODES` lowest of a large one (shift-invert Lanczos at ``-c``)."""
    S, Ma = block.S, block.Ma
    n = S.shape[0]
    if n <= DENSE_GAP_LIMIT:
        mu, psi = block.gap.modes()  # GapFE's dense decomposition, shared by its copies
        return mu, psi, 0.0, None
    c = 1e-8 * float(S.diagonal().max() / Ma.diagonal().max())
    mu, psi = eigsh(S.tocsc(), min(n - 2, GAP_MODES), M=Ma.tocsc(), sigma=-c, which="LM")
    return mu, psi, c, ScaledLU(sp.csc_matrix(S + c * Ma))


class FastAirLoad:
    """Z(omega) of a uniform gap from its acoustic modes: with ``S psi = mu M_a psi``
    (``Psi^T M_a Psi = I``), ``G^-1 = Psi diag(1 / (g_K mu + g_M)) Psi^T`` exactly, so that
    ``Z = Qt^T diag(1 / (g_K mu + g_M)) Qt`` (``Qt = Psi^T Q``) costs O(m^2 k) per omega.

    Up to :data:`DENSE_GAP_LIMIT` free pressure DOFs all modes are used (exact); above, the
    :data:`GAP_MODES` lowest (shift-invert Lanczos) plus the static correction of the others,
    ``R0 / g_K`` with ``R0 = Q^T (S + c M_a)^-1 Q - Qt^T diag(1 / (mu + c)) Qt`` (``c`` a
    small shift that keeps a gap without open edges, S singular, factorable): their relative
    error is of order ``|g_M / (g_K mu_(k+1))|``, small where the searched roots lie.
    """

    def __init__(self, block: GapBlock, Q: np.ndarray, cache: dict | None = None) -> None:
        cache = {} if cache is None else cache
        if "gap_modes" not in cache:  # the gap's own modes: once per gap mesh and edges
            cache["gap_modes"] = _gap_modes(block)
        self.mu, psi, self.c, static_lu = cache["gap_modes"]
        self.Qt = psi.T @ Q
        self.static = None  # (S + c M_a)^-1 Q - Psi diag(1 / (mu + c)) Qt: the other modes
        self.R0 = None
        if static_lu is not None:
            self.static = static_lu.solve(Q) - psi @ (self.Qt / (self.mu + self.c)[:, None])
            self.R0 = Q.T @ self.static
        self.psi = psi

    def pressure(self, gK: complex, gM: complex, v: np.ndarray) -> np.ndarray:
        """``G^-1 Q v`` (free pressure DOFs) for the scalars (g_K, g_M): exact with all the
        gap's modes, else the lowest modes plus the static correction of the others."""
        P = self.psi @ ((self.Qt @ v) / (gK * self.mu + gM))
        if self.static is not None:
            P = P + (self.static @ v) / gK
        return P

    def batch(self, gK: np.ndarray, gM: np.ndarray) -> np.ndarray:
        """Z at many omega at once: (n, m, m) for the arrays of scalars (g_K, g_M)."""
        weights = 1.0 / (np.outer(gK, self.mu) + gM[:, None])  # (n, k)
        Z = np.matmul(self.Qt.T[None], weights[:, :, None] * self.Qt[None])
        if self.R0 is not None:
            Z = Z + self.R0[None] / gK[:, None, None]
        return Z

    def __call__(self, gK: complex, gM: complex) -> np.ndarray:
        """Z for the scalars (g_K, g_M) of G = g_K S + g_M M_a at one omega."""
        Z = (self.Qt.T / (gK * self.mu + gM)) @ self.Qt
        if self.R0 is not None:
            Z = Z + self.R0 / gK
        return Z


class VacuumReduction:
    """The reduction of ``system`` onto ``n_vacuum`` vacuum modes per plate (module docstring).

    Lambda, Phi and Q depend on the plates and the coupling only, not on h0, the gas or the
    model: they are kept in ``system.reduction_cache``, which the copies made by
    :meth:`CoupledPanel.with_gap_parameters` share, so that a sweep over gap widths or models
    computes them once per reduction size.

    Attributes
    ----------
    lam : ndarray
        Vacuum eigenvalues omega_vac^2, (rad/s)^2, ascending.
    phi : ndarray
        Shape (free plate DOFs, m): the vacuum modes, ``Phi^T M Phi = I``.
    Q : ndarray
        ``C_hat Phi``, shape (free pressure DOFs, m).
    """

    def __init__(self, system: CoupledPanel, n_vacuum: int) -> None:
        cache = system.reduction_cache
        if n_vacuum not in cache:
            cache[n_vacuum] = self._vacuum(system, n_vacuum)
        self.shared = cache[n_vacuum]
        self.cache = cache
        self.lam, self.phi, self.Q = (self.shared[k] for k in ("lam", "phi", "Q"))
        self.block = system.gap_block
        self._last: tuple[complex, np.ndarray] | None = None

    @staticmethod
    def _vacuum(system: CoupledPanel, n_vacuum: int) -> dict:
        phis, lams = [], []
        for i, pl in enumerate(system.plates):
            k = min(n_vacuum, len(system.free[i]) - 1)
            f, modes = vacuum_modes(pl, system.fixed[i], k)
            block = np.zeros((system.n_plate, k))
            block[system.offsets[i]:system.offsets[i + 1]] = modes[system.free[i]]
            phis.append(block)
            lams.append((2 * np.pi * f) ** 2)
        lam = np.concatenate(lams)
        order = np.argsort(lam, kind="stable")
        phi = np.hstack(phis)[:, order]  # free plate DOFs x m, Phi^T M Phi = I
        return {"lam": lam[order], "phi": phi, "Q": np.asarray(system.coupling @ phi)}

    @property
    def m(self) -> int:
        """Size of the reduction."""
        return len(self.lam)

    def pressure_response(self, om: complex) -> np.ndarray:
        """``Y = G(omega)^-1 Q``: the free pressure DOFs of each vacuum mode (one sparse LU,
        kept for the next call at the same omega)."""
        if self._last is None or self._last[0] != om:
            self._last = (om, ScaledLU(self.block.matrix(om)).solve(self.Q.astype(complex)))
        return self._last[1]

    def start_vector(self, om: complex, v: np.ndarray) -> np.ndarray:
        """The full-problem vector of the reduced eigenvector v at om: plate part ``Phi v``,
        pressure ``G(om)^-1 Q v`` (from the gap's modes for a uniform gap, no LU)."""
        if self.block.uniform:
            P = self._fast().pressure(*self.block.scalars(om), v)
        else:
            P = self.pressure_response(om) @ v
        x = np.concatenate([self.phi @ v, P])
        return x / np.linalg.norm(x)

    def air_load(self, om: complex) -> np.ndarray:
        """``Z(omega) = Q^T G(omega)^-1 Q`` (m x m)."""
        if self.block.uniform:
            return self._fast()(*self.block.scalars(om))
        return self.Q.T @ self.pressure_response(om)

    def _fast(self) -> FastAirLoad:
        if "fast" not in self.shared:
            self.shared["fast"] = FastAirLoad(self.block, self.Q, self.cache)
        return self.shared["fast"]

    def batch(self, oms: np.ndarray) -> np.ndarray:
        """``T_r`` at every omega of the 1-D array ``oms``: (n, m, m)."""
        if not self.block.uniform:
            return np.array([self(om) for om in oms])
        gK, gM = self.block.g_K(oms), self.block.g_M(oms)  # a uniform gap takes arrays
        T = -self._fast().batch(gK, gM)
        T[:, np.arange(self.m), np.arange(self.m)] += self.lam[None, :] - oms[:, None] ** 2
        return T

    def __call__(self, om: complex) -> np.ndarray:
        """``T_r(omega) = Lambda - omega^2 I - Z(omega)``."""
        return np.diag(self.lam - om**2) - self.air_load(om)
