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
"""

from __future__ import annotations

import copy

import numpy as np
import scipy.sparse as sp

from ..fe.gap.gap_fe import GapFE
from ..solvers.operator import Field, Term, constant
from .blocks import BlockBase
from .gap_reduction import GapReduction
from .layout import embed

__all__ = ["GapBlock", "EmbeddedBlock"]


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
        The free pressure DOFs (``gap.free_dofs``).
    rho0 : float
        The gas density, kg/m^3.
    S, Ma : scipy.sparse.csr_matrix or None
        ``K_a + R`` and ``M_a`` on the free DOFs (uniform gap), else None.
    coupling : scipy.sparse.csr_matrix
        :math:`\hat C` (free pressure DOFs x free DOFs of all structures, m^2), once the
        system has built the block's terms.
    """

    def __init__(self, gap: GapFE, touching=((0, 1),), suffix: str = "") -> None:
        self.gap, self.touching, self.suffix = gap, tuple(touching), suffix
        self.free = gap.free_dofs
        self.rho0 = gap.gas.density
        self.S = self.Ma = None
        self.coupling = None
        if gap.uniform:
            f = self.free
            self.S = (gap.K + gap.R)[f][:, f].tocsr()
            self.Ma = gap.M[f][:, f].tocsr()

    @property
    def uniform(self) -> bool:
        """True for a uniform gap (h0 a number)."""
        return self.gap.uniform

    @property
    def field(self) -> str:
        """The name of the pressure field."""
        return "pressure" + self.suffix

    def with_gap(self, gap: GapFE) -> GapBlock:
        """The same matrices for another uniform gap width, gas or model of the same mesh."""
        other = copy.copy(self)
        other.gap, other.rho0 = gap, gap.gas.density
        return other

    # ------------------------------------------------------------------ the block contract
    def fields(self, system) -> list[Field]:
        return [Field(self.field, self.gap.basis.N, self.free)]

    def couple(self, system) -> sp.csr_matrix:
        r""":math:`\hat C` of this gap: free pressure x free structure DOFs of all structures
        (m^2); zero blocks for the structures it does not touch."""
        sigma = dict(self.touching)
        gf = self.free
        blocks = [sigma[i] * pl.face.coupling(self.gap)[gf][:, f]
                  if i in sigma else sp.csr_matrix((len(gf), len(f)))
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
            out += [Term("S" + self.suffix, embed(self.S, start, n), self.g_K),
                    Term("Ma" + self.suffix, embed(self.Ma, start, n), self.g_M)]
        return out

    def remainder(self, system):
        if self.uniform:
            return None
        return EmbeddedBlock(self, int(system.dofs.block(self.field).start), system.n)

    def reduction(self, red) -> GapReduction:
        return GapReduction(self, red)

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
        """``G(omega)`` on the free pressure DOFs."""
        if self.uniform:
            gK, gM = self.scalars(omega)
            return (gK * self.S + gM * self.Ma).tocsr()
        f = self.free
        return (self.gap.system_matrix(omega)[f][:, f] / (omega**2 * self.rho0)).tocsr()

    def pattern(self) -> sp.csr_matrix:
        """Every entry G can have (for a varying gap, assembled per frequency)."""
        f = self.free
        return (abs(self.gap.K[f][:, f]) + abs(self.gap.M[f][:, f])).tocsr()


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
