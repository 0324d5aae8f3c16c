r"""A perforated region of a gap as a block: the homogenised hole array of
:mod:`~skfem_narrowgap.physics.perforation` as split-form terms on the gap's unknowns.

Time dependence ``exp(i omega t)``, SI units. Over the region (weight :math:`\chi(x, y)` in
[0, 1]: 1 inside, 0 outside) the homogenised gap rows are those of the plain gap with its flow
coefficient times :math:`\kappa`, its compressibility and its source (the wall motion) times
:math:`1 - q` (the plate is missing over the holes), and a leak :math:`Y_A` per unit area
(``docs/theory/perforation.rst``). In the gap rows :math:`G = A / (\omega^2 \rho_0)` of
:class:`~skfem_narrowgap.coupled.gap_block.GapBlock` that is, added to the gap's own terms,

.. math::

    (\kappa - 1)\, g_K(\omega)\, K_\chi
    + \Big(-q\, g_M(\omega) + \frac{i Y_A(\omega)}{\omega}\Big) M_\chi
    \quad\text{and}\quad + q\, \hat C_\chi \text{ (both off-diagonal blocks)},

:math:`K_\chi = \int \chi \nabla\phi_i\cdot\nabla\phi_j`, :math:`M_\chi = \int \chi
\phi_i\phi_j` (m^2), :math:`\hat C_\chi = \int \chi \phi^P w` (m^2) the region's part of the
gap's coupling to the structures (the gap's :math:`-\hat C` becomes :math:`-(\hat C - q
\hat C_\chi)`: the load on the structure is the pressure on the plate's solid part).
"""

from __future__ import annotations

import warnings

import numpy as np
import scipy.sparse as sp
from skfem import Basis, BilinearForm, asm
from skfem.helpers import dot, grad

from ..physics.perforation import (
    PerforationCell,
    cell_transfer_matrix,
    perforation_admittance,
)
from ..solvers.coefficients import constant
from ..solvers.operator import Term
from .blocks import BlockBase
from .layout import embed

__all__ = ["Perforation"]


@BilinearForm
def _weighted_mass(u, v, w):
    """int chi u v dA (m^2)."""
    return w.chi * u * v


@BilinearForm
def _weighted_stiffness(u, v, w):
    """int chi grad u . grad v dA (dimensionless)."""
    return w.chi * dot(grad(u), grad(v))


class _FlowCoefficient:
    """``(kappa - 1) g_K(omega)`` (picklable)."""

    def __init__(self, block, kappa: float) -> None:
        self.block, self.kappa = block, kappa

    def __call__(self, omega):
        return (self.kappa - 1.0) * self.block.g_K(omega)


class _LeakCoefficient:
    """``-q g_M(omega) + i Y_A(omega) / omega`` (picklable), warning (ModelValidityWarning)
    at the first real frequency outside the cell's or the channel's model."""

    def __init__(self, block, cell: PerforationCell, admittance=None) -> None:
        self.block, self.cell, self.admittance = block, cell, admittance
        self.warned = False

    def __call__(self, omega):
        gap = self.block.gap
        if self.admittance is not None:
            Y = self.admittance(omega)
        else:
            real = np.all(np.imag(omega) == 0)
            warn = not self.warned and bool(real)
            self.warned = self.warned or warn
            with warnings.catch_warnings():
                # the gap checks its own validity (h0, Kn) once: the cell's and channel's here
                warnings.filterwarnings("ignore", message="(Knudsen number = mean free path / "
                                        "h0|reduced frequency k = omega h0)")
                Y = perforation_admittance(omega, self.cell, gap.h0, gap.gas, gap.model,
                                           rarefaction=gap.rarefaction, warn=warn)
        return -self.cell.open_area * self.block.g_M(omega) + 1j * Y / omega


class _TwoPort:
    """``1 / (i omega B A_c)`` ("through") or ``-A / (i omega B A_c)`` ("far") of the cell's
    two-port (picklable)."""

    def __init__(self, block, cell: PerforationCell, entry: str) -> None:
        self.block, self.cell, self.entry = block, cell, entry

    def __call__(self, omega):
        gap = self.block.gap
        T = cell_transfer_matrix(omega, self.cell, gap.h0, gap.gas, gap.model,
                                 rarefaction=gap.rarefaction, warn=False)
        c = 1.0 / (1j * omega * T[..., 0, 1] * self.cell.cell_area)
        return c if self.entry == "through" else -T[..., 0, 0] * c


class Perforation(BlockBase):
    r"""A perforated region of a gap (module docstring).

    Parameters
    ----------
    cell : PerforationCell
        The hole array (:class:`~skfem_narrowgap.physics.perforation.PerforationCell`: hole,
        pitch, plate thickness, array, and the limit of its holes).
    region : None, str or callable
        Where the plate is perforated: None (default) the whole gap; the name of a subdomain
        of the gap mesh (``mesh.subdomains``); or a weight ``chi(x, y)`` in [0, 1] (x, y in
        m, arrays in and out; a module-level function pickles).
    gap : int
        The gap of the system (0: a panel's one gap; j for gap j of a stack). It must be
        uniform (h0 a number): the cell's B and n are the gap's.
    to : None or Cavity
        Where the holes' outer ends open: None (default) the ambient (p = 0); a
        :class:`~skfem_narrowgap.coupled.cavity.Cavity` of the same system (a back volume),
        through its :meth:`~skfem_narrowgap.coupled.cavity.Cavity.pressure_index`: the
        cell's two-port (:func:`~skfem_narrowgap.physics.perforation.cell_transfer_matrix`)
        between the gap's mean pressure and the cavity's.
    admittance : callable, optional
        The leak per unit area ``Y_A(omega)`` (m/(Pa s); omega in rad/s, a number or a 1-D
        array) in place of the cell model's
        (:func:`~skfem_narrowgap.physics.perforation.perforation_admittance`): a measured
        one, or that of a finite element model of the real cell's shape. The flow factor and
        the open area stay the cell's.

    Notes
    -----
    The block has no unknowns of its own. Its terms act on the gap's rows, so the eigen
    search eliminates the gap and them together by one sparse LU per omega (the gap's
    exact reduction by its acoustic modes does not know them: ``GapBlock.reduction`` is
    then None), exact but slower.

    Examples
    --------
    >>> from skfem_narrowgap.physics.perforation import PerforationCell
    >>> from skfem_narrowgap.coupled.perforation import Perforation
    >>> cell = PerforationCell.from_pitch(5e-6, 40e-6, 3e-6)
    >>> Perforation(cell)
    Perforation(q = 0.0491, kappa = 1.103, holes 'channel', region the whole gap, gap 0)
    """

    def __init__(self, cell: PerforationCell, region=None, gap: int = 0, to=None, *,
                 admittance=None) -> None:
        if not isinstance(cell, PerforationCell):
            raise TypeError(f"cell must be a PerforationCell, got {type(cell).__name__}")
        if region is not None and not isinstance(region, str) and not callable(region):
            raise TypeError(f"region must be None, a subdomain name or a function chi(x, y), "
                            f"got {type(region).__name__}")
        if isinstance(gap, bool) or not isinstance(gap, int | np.integer) or gap < 0:
            raise ValueError(f"gap must be an index >= 0 (the system's gap), got {gap!r}")
        if to is not None and not callable(getattr(to, "pressure_index", None)):
            raise TypeError(f"to must be None (ambient) or a Cavity (a block with "
                            f"pressure_index(system)), got {type(to).__name__}")
        if to is not None and admittance is not None:
            raise ValueError("admittance= is the leak to ambient: give to=None with it")
        if admittance is not None and not callable(admittance):
            raise TypeError(f"admittance must be None or a function Y_A(omega) (m/(Pa s)), "
                            f"got {type(admittance).__name__}")
        self.cell, self.region, self.gap, self.to = cell, region, int(gap), to
        self.admittance = admittance

    # ------------------------------------------------------------------ the region
    def _gap_block(self, system):
        if self.gap >= len(system.gap_blocks):
            raise ValueError(f"Perforation.gap must be an index in [0, "
                             f"{len(system.gap_blocks) - 1}] (the system's gaps), got "
                             f"{self.gap}")
        block = system.gap_blocks[self.gap]
        if not block.uniform:
            raise ValueError("a Perforation needs a uniform gap (h0 a number): the cell's B "
                             "and n are the gap's")
        return block

    def _weight(self, basis) -> tuple:
        """(a basis over the region, chi at its quadrature points)."""
        mesh = basis.mesh
        if self.region is None:
            return basis, np.ones(basis.dx.shape)
        if isinstance(self.region, str):
            subs = mesh.subdomains or {}
            if self.region not in subs:
                raise ValueError(f"region {self.region!r} is not a subdomain of the gap mesh; "
                                 f"it has {sorted(subs) or 'none'}")
            sub = Basis(mesh, basis.elem, elements=subs[self.region],
                        quadrature=(basis.X, basis.W))
            return sub, np.ones(sub.dx.shape)
        x = np.asarray(basis.global_coordinates())
        chi = np.broadcast_to(np.asarray(self.region(x[0], x[1]), dtype=float), basis.dx.shape)
        if not np.all(np.isfinite(chi)) or chi.min() < 0 or chi.max() > 1:
            raise ValueError(f"region must return a weight in [0, 1] at every point of the "
                             f"gap, got values in [{chi.min():.3g}, {chi.max():.3g}]")
        return basis, chi

    def region_matrices(self, gap) -> tuple[sp.csr_matrix, sp.csr_matrix]:
        """``(K_chi, M_chi)`` on the gap's pressure DOFs (all of them; dimensionless, m^2)."""
        basis, chi = self._weight(gap.basis)
        return (asm(_weighted_stiffness, basis, chi=chi).tocsr(),
                asm(_weighted_mass, basis, chi=chi).tocsr())

    def region_coupling(self, system, block) -> sp.csr_matrix:
        r""":math:`\hat C_\chi` on the gap's unknowns x the free DOFs of all structures, m^2."""
        if self.region is None:
            return block.coupling
        basis, chi = self._weight(block.gap.basis)
        pts = np.asarray(basis.global_coordinates()).reshape(2, -1)
        wq = (chi * basis.dx).ravel()
        phi = block.gap.basis.probes(pts)  # (points, gap DOFs)
        sigma = dict(block.touching)
        cols = []
        for i, (pl, f) in enumerate(zip(system.plates, system.free, strict=True)):
            if i not in sigma:
                cols.append(sp.csr_matrix((block.gap.basis.N, len(f))))
                continue
            probe = pl.face.probes(pts, "the region's quadrature points", "the structure")
            cols.append(sigma[i] * (phi.T @ sp.diags(wq) @ probe)[:, f])
        return self._on_gap(block, sp.hstack(cols).tocsr(), rows_only=True)

    @staticmethod
    def _on_gap(block, A, rows_only: bool = False) -> sp.csr_matrix:
        """A matrix on all the gap's pressure DOFs onto its unknowns: ``P^T A P``, or
        ``P^T A`` for ``rows_only`` (:attr:`GapBlock.prolongation
        <skfem_narrowgap.coupled.gap_block.GapBlock.prolongation>`)."""
        if rows_only:
            return sp.csr_matrix(block.prolongation.T @ sp.csr_matrix(A))
        return block.restrict(sp.csr_matrix(A))

    # ------------------------------------------------------------------ the block contract
    def terms(self, system) -> list[Term]:
        block = self._gap_block(system)
        n = system.n
        start = int(system.dofs.block(block.field).start)
        K, M = self.region_matrices(block.gap)
        K, M = self._on_gap(block, K), self._on_gap(block, M)
        sfx = block.suffix
        out = [Term("perforation flow" + sfx, embed(K, start, n),
                    _FlowCoefficient(block, self.cell.flow_factor)),
               Term("perforation leak" + sfx, embed(M, start, n),
                    _LeakCoefficient(block, self.cell, self.admittance))]
        if self.to is not None and self.cell.holes != "closed":
            out += self._cavity_terms(system, block, M, start)
        C = sp.coo_matrix(self.cell.open_area * self.region_coupling(system, block))
        rows = np.concatenate([C.row + start, C.col])
        cols = np.concatenate([C.col, C.row + start])
        out.append(Term("perforation source" + sfx,
                        sp.csr_matrix((np.concatenate([C.data, C.data]), (rows, cols)),
                                      shape=(n, n)), constant(1.0)))
        return out

    def _cavity_terms(self, system, block, M, start: int) -> list[Term]:
        """The flow into the cavity: rows (gap unknowns, cavity) of ``-[[D M_chi, -m],
        [-m^T, A |chi|]] / (i omega B A_c)`` less the gap's diagonal (the leak term), with
        ``m = M_chi 1`` (``int chi phi dA``) and ``|chi| = int chi dA``."""
        n, row = system.n, int(self.to.pressure_index(system))
        ones = np.ones(block.gap.basis.N)
        _, Mfull = self.region_matrices(block.gap)
        m = np.asarray(block.prolongation.T @ (Mfull @ ones)).ravel()
        area = float(ones @ (Mfull @ ones))
        nz = np.flatnonzero(m)
        through = sp.csr_matrix((np.concatenate([m[nz], m[nz]]),
                                 (np.concatenate([start + nz, np.full(nz.size, row)]),
                                  np.concatenate([np.full(nz.size, row), start + nz]))),
                                shape=(n, n))
        far = sp.csr_matrix(([area], ([row], [row])), shape=(n, n))
        sfx = block.suffix
        return [Term("perforation through" + sfx, through, _TwoPort(block, self.cell, "through")),
                Term("perforation far" + sfx, far, _TwoPort(block, self.cell, "far"))]

    def __repr__(self) -> str:
        where = ("the whole gap" if self.region is None else f"subdomain {self.region!r}"
                 if isinstance(self.region, str) else "a weight function")
        return (f"Perforation(q = {self.cell.open_area:.3g}, kappa = "
                f"{self.cell.flow_factor:.4g}, holes {self.cell.holes!r}, region {where}, "
                f"gap {self.gap})")


