r"""The gap as a block of a coupled system: its pressure unknowns, the coupling to the
structures bounding it, and its rows :math:`G(\omega) = A(\omega) / (\omega^2 \rho_0)`.

Time dependence ``exp(i omega t)``, omega in rad/s. The gap opening is :math:`W = \sum_i
\sigma_i w_i` over the structures bounding it (``touching``: ``(structure index, sigma)``,
sigma = +1 for a structure above the gap, -1 below); the block's terms are

.. math::

    \begin{bmatrix} 0 & -\hat C^T \\ -\hat C & g_K (K_a + R) + g_M M_a \end{bmatrix},
    \qquad \hat C = [\sigma_i C_i], \quad C_i = \int_{gap} \phi^P w_i \, dA

(``"C"``, ``"S"``, ``"Ma"``, with the suffix `` j`` of gap j in a stack), or for a gap whose
width varies, :math:`G(\omega)` as the remainder. Its exact reduction onto vacuum modes is
:class:`~skfem_narrowgap.coupled.gap_reduction.GapReduction`.

The unknowns of the gap are its free pressure DOFs and one per lumped edge (``GapFE(...,
lumped=...)``): every matrix above is :math:`P^T A P` with the :attr:`GapBlock.prolongation`
``P`` (a column of ones over each lumped edge). The gap's row of a lumped edge is

.. math:: (G P - \hat C w)_{edge} - \frac{U}{i \omega} = 0,

with U the volume flow (m^3/s) leaving the gap across the edge; alone U = 0 (a blind hole),
a block on the edge's unknown (a channel through the plate, a cavity) supplies U in terms of
its pressures (docs/theory/holes_and_cavities.rst). Blocks acting on a gap's unknowns use
:meth:`GapBlock.edge_unknown`, :meth:`GapBlock.restrict` and :meth:`GapBlock.restrict_vector`.
"""

from __future__ import annotations

import copy

import numpy as np
import scipy.sparse as sp

from ..fe.gap.gap_fe import GapFE
from ..solvers.coefficients import constant
from ..solvers.operator import Field, Term
from .blocks import BlockBase
from .gap_reduction import GapReduction
from .layout import embed

__all__ = ["GapBlock", "GapScalar", "EmbeddedBlock", "rows_shared"]


class GapScalar:
    """The coefficient ``g_K`` (``index`` 0) or ``g_M`` (1) of a gap block's terms, as a
    function of omega (rad/s, ``exp(i omega t)``; a number or a 1-D array): two are equal
    when they are the same scalar of gaps of the same physics
    (:meth:`~skfem_narrowgap.fe.gap.gap_fe.GapFE.coefficient_identity`), so that a solver
    may add their terms' matrices once
    (:func:`~skfem_narrowgap.solvers.coefficients.merge_terms`). Picklable with its block."""

    def __init__(self, block: GapBlock, index: int) -> None:
        if index not in (0, 1):
            raise ValueError(f"index must be 0 (g_K) or 1 (g_M), got {index!r}")
        self.block, self.index = block, index

    def __call__(self, omega):
        return self.block.scalars(omega)[self.index]

    def _identity(self):
        key = self.block.gap.coefficient_identity()
        if key is None:  # a varying gap: equal to itself only
            return (self.index, id(self.block))
        return (self.index, self.block.rho0, key)

    def __eq__(self, other) -> bool:
        if not isinstance(other, GapScalar):
            return NotImplemented
        return other is self or self._identity() == other._identity()

    def __hash__(self) -> int:
        return hash(self._identity())

    def __repr__(self) -> str:
        return f"GapScalar({'g_K' if self.index == 0 else 'g_M'} of gap {self.block.suffix!r})"


class GapBlock(BlockBase):
    r"""A gap and its coupling to the structures bounding it (module docstring).

    Parameters
    ----------
    gap : GapFE
    touching : tuple of (int, int)
        ``(structure index, sigma)`` of the structures bounding the gap.
    suffix : str
        ``""`` for a system's one gap, ``" j"`` for gap j of several: the names of its field
        (``"pressure" + suffix``) and terms.

    Attributes
    ----------
    free : ndarray
        The free pressure DOFs (``gap.free_dofs``: neither open nor lumped).
    prolongation : scipy.sparse.csr_matrix
        ``P`` (``gap.basis.N`` x the block's unknowns): injection of the free DOFs, then a
        column of ones over each lumped edge's DOFs.
    rho0 : float
        The gas density, kg/m^3.
    S, Ma : scipy.sparse.csr_matrix or None
        ``P^T (K_a + R) P`` and ``P^T M_a P`` on the unknowns (uniform gap), else None.
    coupling : scipy.sparse.csr_matrix
        :math:`P^T \hat C` (pressure unknowns x free DOFs of all structures, m^2), once the
        system has built the block's terms.
    """

    def __init__(self, gap: GapFE, touching=((0, 1),), suffix: str = "") -> None:
        self.gap, self.touching, self.suffix = gap, tuple(touching), suffix
        self.free = gap.free_dofs
        self.prolongation = gap.prolongation
        self.rho0 = gap.gas.density
        self.S = self.Ma = None
        self.coupling = None
        if gap.uniform:
            self.S = self.restrict(gap.K + gap.R)
            self.Ma = self.restrict(gap.M)

    @property
    def uniform(self) -> bool:
        """True for a uniform gap (h0 a number)."""
        return self.gap.uniform

    @property
    def field(self) -> str:
        """The name of the pressure field."""
        return "pressure" + self.suffix

    @property
    def n_unknowns(self) -> int:
        """The block's pressure unknowns (free DOFs and lumped edges)."""
        return int(self.prolongation.shape[1])

    def restrict(self, A: sp.spmatrix) -> sp.csr_matrix:
        """``P^T A P``: a matrix on the gap's pressure DOFs (N, N) onto the unknowns."""
        return self.gap.restrict(A)

    def restrict_vector(self, b: np.ndarray) -> np.ndarray:
        """``P^T b``: a vector or the columns (N,) / (N, k) onto the unknowns (a lumped edge:
        the sum over its DOFs)."""
        return self.gap.restrict_vector(b)

    def edge_unknown(self, name: str) -> int:
        """The local index (among the block's unknowns) of lumped edge ``name``'s pressure;
        its global row is ``system.dofs.block(block.field).start + edge_unknown(name)``."""
        return self.gap.edge_unknown(name)

    def edge_index(self, system, name: str) -> int:
        """The global row (in ``system.dofs``) of lumped edge ``name``'s pressure."""
        return int(system.dofs.block(self.field).start) + self.edge_unknown(name)

    def with_gap(self, gap: GapFE) -> GapBlock:
        """The same matrices for another uniform gap width, gas or model of the same mesh."""
        other = copy.copy(self)
        other.gap, other.rho0 = gap, gap.gas.density
        return other

    # ------------------------------------------------------------------ the block contract
    def fields(self, system) -> list[Field]:
        return [self.gap.pressure_field(self.field)]

    def couple(self, system) -> sp.csr_matrix:
        r""":math:`P^T \hat C` of this gap: pressure unknowns x free structure DOFs of all
        structures (m^2); zero blocks for the structures it does not touch."""
        sigma = dict(self.touching)
        PT = self.prolongation.T.tocsr()
        blocks = [sigma[i] * (PT @ pl.face.coupling(self.gap)[:, f])
                  if i in sigma else sp.csr_matrix((self.n_unknowns, len(f)))
                  for i, (pl, f) in enumerate(zip(system.plates, system.free, strict=True))]
        return sp.hstack(blocks).tocsr()

    def terms(self, system) -> list[Term]:
        n = system.n
        start = int(system.dofs.block(self.field).start)
        self.coupling = C = self.couple(system)
        c = sp.coo_matrix(-C)
        rows = np.concatenate([c.row + start, c.col])
        cols = np.concatenate([c.col, c.row + start])
        out = [Term("C" + self.suffix, sp.csr_matrix((np.concatenate([c.data, c.data]),
                                                      (rows, cols)), shape=(n, n)),
                    constant(1.0))]
        if self.uniform:
            out += [Term("S" + self.suffix, embed(self.S, start, n), GapScalar(self, 0)),
                    Term("Ma" + self.suffix, embed(self.Ma, start, n), GapScalar(self, 1))]
        return out

    def remainder(self, system):
        if self.uniform:
            return None
        return EmbeddedBlock(self, int(system.dofs.block(self.field).start), system.n)

    def reduction(self, red) -> GapReduction | None:
        """The exact elimination onto the vacuum modes, or None when another block's terms
        or remainder act on the gap's unknowns (a hole's channel, a cavity on a lumped edge):
        then :math:`Q^T G^{-1} Q` would miss them, and the search eliminates all the blocks'
        unknowns together, exact too: by the gap's modes and a small dense solve on the
        shared unknowns (:class:`~skfem_narrowgap.coupled.shared_rows.
        SharedRowsElimination`) where they are few, else by one sparse LU per omega."""
        if self.shared_rows(red.system):
            return None
        return GapReduction(self, red)

    def shared_rows(self, system) -> bool:
        """True when a term or remainder of another block has entries on this gap's rows."""
        own = {"C" + self.suffix, "S" + self.suffix, "Ma" + self.suffix}
        return rows_shared(system, system.dofs.block(self.field), own, self)


    # ------------------------------------------------------------------ G(omega)
    def g_K(self, omega: complex) -> complex:
        """``h0 B / (omega^2 rho0)`` (m^4 s^2/kg), the coefficient of ``K_a + R``; omega
        (rad/s) a number or a 1-D array."""
        return self.scalars(omega)[0]

    def g_M(self, omega: complex) -> complex:
        """``-h0 / (n p0)`` (m/Pa), the coefficient of ``M_a``; omega a number or a 1-D
        array."""
        return self.scalars(omega)[1]

    def scalars(self, omega: complex) -> tuple[complex, complex]:
        """``(g_K, g_M)`` at ``omega`` (rad/s): :func:`~skfem_narrowgap.physics.narrow_gap.
        gap_scalars` of the gap."""
        aK, aM = self.gap.coefficients(omega)  # (= gap_scalars(omega, h0, gas, model, ...))
        return aK / (omega**2 * self.rho0), -aM / self.rho0

    def matrix(self, omega: complex) -> sp.csr_matrix:
        """``G(omega)`` on the pressure unknowns."""
        if self.uniform:
            gK, gM = self.scalars(omega)
            return (gK * self.S + gM * self.Ma).tocsr()
        return (self.restrict(self.gap.system_matrix(omega)) / (omega**2 * self.rho0)).tocsr()

    def pattern(self) -> sp.csr_matrix:
        """Every entry G can have (for a varying gap, assembled per frequency)."""
        return self.restrict(abs(self.gap.K) + abs(self.gap.M))


class EmbeddedBlock:
    """``omega -> G(omega)`` placed at rows and columns ``offset...`` of an (n, n) matrix
    (picklable: no closure)."""

    def __init__(self, block: GapBlock, offset: int, n: int) -> None:
        self.block, self.offset, self.n = block, offset, n

    def embed(self, G: sp.spmatrix) -> sp.coo_matrix:
        c = sp.coo_matrix(G)
        o = self.offset
        return sp.coo_matrix((c.data, (c.row + o, c.col + o)), shape=(self.n, self.n))

    def pattern(self) -> sp.coo_matrix:
        return self.embed(self.block.pattern())

    def __call__(self, omega: complex) -> sp.coo_matrix:
        return self.embed(self.block.matrix(omega))


def rows_shared(system, rows: slice, own: set, block) -> bool:
    """True when a term of the system's operator not named in ``own`` (nor the structures'
    ``K``, ``M``) or the remainder of a block other than ``block`` has entries on ``rows``:
    then a block's exact elimination of its unknowns on those rows alone would miss them."""
    mats = [sp.csr_matrix(t.matrix) for t in system.operator.terms
            if t.name not in own and t.name not in ("K", "M")]
    mats += [sp.csr_matrix(p.pattern()) for b in system.blocks if b is not block
             for p in [b.remainder(system)] if p is not None]
    return any(A[rows].nnz for A in mats)
