r"""The eigen search's exact elimination of a gap whose rows other blocks share on a few
unknowns (a hole's channel on its lumped rim, a cavity on an edge, the cavity's own
pressure): the gap by its acoustic modes, the few shared unknowns by a small dense solve.

Time dependence ``exp(i omega t)``, omega in rad/s. With the structures' rows s (the vacuum
modes :math:`\Phi`), the gap's unknowns g and the other blocks' unknowns x, the operator's
part on (g, x) is

.. math::

    T_{bb} = \begin{bmatrix} G + P_J^T e P_J & P_J^T f \\ f^T P_J & E_{xx} \end{bmatrix},
    \qquad G = g_K S + g_M M_a ,

where the other blocks act on the gap only at the unknowns J (``P_J`` picks them). Writing
:math:`u = P_J y_g`, the solution of :math:`T_{bb} y = B = T_{bs}\Phi` is

.. math::

    y_g = G^{-1} \bigl(B_g - P_J^T (e u + f y_x)\bigr), \qquad
    \begin{bmatrix} I + H e & H f \\ f^T & E_{xx} \end{bmatrix}
    \begin{bmatrix} u \\ y_x \end{bmatrix} =
    \begin{bmatrix} P_J G^{-1} B_g \\ B_x \end{bmatrix},

with :math:`H = P_J G^{-1} P_J^T`, and the reduced operator is
:math:`T_r = \Phi^T T_{ss} \Phi - B^T y` with :math:`B^T y = B_g^T G^{-1} B_g - B_g^T G^{-1}
P_J^T (e u + f y_x) + B_x^T y_x`. Every product with :math:`G^{-1}` is a block of
:math:`[B_g, P_J^T]^T G^{-1} [B_g, P_J^T]`, which
:class:`~skfem_narrowgap.coupled.gap_reduction.FastAirLoad` gives from the gap's acoustic
modes (or its Krylov reduction) without a sparse LU. Exact as
:class:`~skfem_narrowgap.coupled.reduction.JointElimination` (one sparse LU per omega), to
which the search falls back when the conditions of :meth:`SharedRowsElimination.build` do
not hold.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..solvers.coefficients import is_constant
from ..solvers.reduced_basis import evaluate
from .gap_reduction import FastAirLoad

__all__ = ["SharedRowsElimination", "MAX_SHARED"]

#: Most shared gap unknowns plus other blocks' unknowns for the small dense solve.
MAX_SHARED = 400


class SharedRowsElimination:
    """The exact elimination of the module docstring (``__call__(om)`` -> T_r,
    ``start(om, v)`` -> the blocks' unknowns of a start vector); build it with
    :meth:`build`."""

    def __init__(self, system, phi: np.ndarray, block, gi: np.ndarray, xi: np.ndarray,
                 J: np.ndarray, cache: dict) -> None:
        self.system, self.phi, self.block = system, phi, block
        ns = self.ns = system.n_plate
        self.gi, self.xi, self.J = gi, xi, J
        own = {"C" + block.suffix, "S" + block.suffix, "Ma" + block.suffix}
        gJ = gi[J]
        # each term's small blocks, once, stacked over the terms
        self.coefficients = []
        parts: dict[str, list] = {"ss": [], "e": [], "f": [], "xx": [], "xs": []}
        Bg = np.zeros((gi.size, phi.shape[1]))
        for t in system.operator.terms:
            A = sp.csr_matrix(t.matrix)
            Ag, Ax = A[gi], A[xi]
            self.coefficients.append(t.coefficient)
            parts["ss"].append(phi.T @ (A[:ns][:, :ns] @ phi))
            parts["e"].append(np.zeros((J.size, J.size)) if t.name in own
                              else Ag[J][:, gJ].toarray())
            parts["f"].append(Ag[J][:, xi].toarray())
            parts["xx"].append(Ax[:, xi].toarray())
            parts["xs"].append(np.asarray(Ax[:, :ns] @ phi))
            if Ag[:, :ns].nnz:  # a constant coefficient (build)
                Bg = Bg + t.coefficient(1.0) * np.asarray(Ag[:, :ns] @ phi)
        self.parts = {key: np.array(v) for key, v in parts.items()}
        self.Bg = Bg
        EJ = np.zeros((gi.size, J.size))
        EJ[J, np.arange(J.size)] = 1.0
        self.fast = FastAirLoad(block, np.hstack([Bg, EJ]), cache)
        self._last: tuple | None = None

    @classmethod
    def build(cls, system, red) -> SharedRowsElimination | None:
        """The elimination for ``system`` (reduction ``red``), or None unless: no remainder,
        one uniform gap, the other blocks' terms on the gap's rows at no more than
        :data:`MAX_SHARED` unknowns together with theirs, and the terms between the gap's
        and the structures' unknowns independent of omega."""
        op = system.operator
        if op.remainder is not None or not op.symmetric or len(system.gap_blocks) != 1:
            return None
        block = system.gap_blocks[0]
        if not block.uniform:
            return None
        ns, n = system.n_plate, system.n
        g = system.dofs.block(block.field)
        gi = np.arange(g.start, g.stop)
        xi = np.setdiff1d(np.arange(ns, n), gi)
        own = {"C" + block.suffix, "S" + block.suffix, "Ma" + block.suffix, "K", "M"}
        shared: set[int] = set()
        for t in op.terms:
            A = sp.csr_matrix(t.matrix)
            rows = A[gi]
            if t.name not in own:
                shared |= set(rows[:, ns:].tocoo().row.tolist())
                shared |= set(sp.csc_matrix(A[ns:][:, gi]).tocoo().col.tolist())
            if rows[:, :ns].nnz and not is_constant(t.coefficient):
                return None
        J = np.array(sorted(shared), dtype=int)
        if J.size + xi.size > MAX_SHARED:
            return None
        cache = red.cache.setdefault(f"shared {block.field}", {})
        return cls(system, red.phi, block, gi, xi, J, cache)

    def _solve(self, oms: np.ndarray):
        """``(T_r, w, y_x, g_K, g_M)`` at every omega of ``oms``, stacked along axis 0."""
        m, k = self.phi.shape[1], self.J.size
        C = np.array([evaluate(c, oms) for c in self.coefficients])  # (terms, n_om)
        P = self.parts
        Tss, e, f, Exx, Bx = (np.tensordot(C.T, P[key], axes=1)
                              for key in ("ss", "e", "f", "xx", "xs"))
        gK, gM = (np.asarray(v, dtype=complex) for v in self.block.scalars(oms))
        Z = self.fast.batch(gK, gM)  # [B_g, P_J^T]^T G^-1 [B_g, P_J^T], (n_om, m+k, m+k)
        Zqq, ZqJ, ZJq, H = Z[:, :m, :m], Z[:, :m, m:], Z[:, m:, :m], Z[:, m:, m:]
        lhs = np.concatenate([np.concatenate([np.eye(k) + H @ e, H @ f], axis=2),
                              np.concatenate([np.swapaxes(f, 1, 2), Exx], axis=2)], axis=1)
        sol = np.linalg.solve(lhs, np.concatenate([ZJq, Bx], axis=1))
        u, yx = sol[:, :k], sol[:, k:]
        w = e @ u + f @ yx  # P_J's share of the right-hand side taken off B_g
        Tr = Tss - (Zqq - ZqJ @ w + np.swapaxes(Bx, 1, 2) @ yx)
        return Tr, w, yx, gK, gM

    def batch(self, oms: np.ndarray) -> np.ndarray:
        """``T_r`` at every omega of the 1-D array ``oms``: (n, m, m), the coefficients and
        the gap's modal load evaluated for all of them at once."""
        return self._solve(np.asarray(oms, dtype=complex))[0]

    def __call__(self, om: complex) -> np.ndarray:
        return self.batch(np.array([om]))[0]

    def start(self, om: complex, v: np.ndarray) -> np.ndarray:
        """The blocks' unknowns ``-T_bb^-1 T_bs Phi v`` (the order of the operator's rows
        after the structures')."""
        _, w, yx, gK, gM = (x[0] for x in self._solve(np.array([om], dtype=complex)))
        yg = self.fast.pressure(gK, gM, np.concatenate([v, -(w @ v)]))
        out = np.zeros(self.system.n - self.ns, dtype=complex)
        out[self.gi - self.ns] = yg
        out[self.xi - self.ns] = yx @ v
        return -out
