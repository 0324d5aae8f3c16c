r"""A coupled system: structures and blocks assembled into one split-form operator.

Time dependence ``exp(i omega t)``, SI units. The structures
(:class:`~skfem_narrowgap.structures.contract.Structure`: their K, M, supports and faces)
give the fields ``"plate i"`` and the terms ``K`` and ``M``; the blocks
(:class:`~skfem_narrowgap.coupled.blocks.Block`: the gaps, the outer faces' radiation, the
springs between structures, a loss factor, the user's own) give their fields, terms,
remainder and right-hand sides; :class:`CoupledSystem` assembles them generically into the
:class:`~skfem_narrowgap.solvers.operator.SplitOperator` the solvers use, and keeps the DOF
bookkeeping (the unknowns' layout, splitting a solution into structure and gap fields) and
the fingerprint of what the DOFs mean. :class:`~skfem_narrowgap.coupled.panel.CoupledPanel`
(one or two structures over a gap) and :class:`~skfem_narrowgap.coupled.stack.PanelStack`
(N structures, N gaps, hold-downs) are its constructors.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from .._copying import SharedCopy
from ..fe.face import hash_layout
from ..fe.gap.gap_fe import GapFE
from ..fe.meshes.checks import check_mesh_scales
from ..solvers.coefficients import constant, minus_omega_squared
from ..solvers.linalg import ScaledLU, check_omega
from ..solvers.operator import DofMap, Field, SplitOperator, Term
from ..structures.contract import Structure
from .blocks import LossFactor, RemainderSum, SpringLinks, check_block
from .gap_block import GapBlock
from .layout import diagonal_block, embed, leading_block
from .radiation_terms import OuterRadiation, RadiationBlock

__all__ = ["CoupledSystem", "outer_air_list"]


def outer_air_list(outer_air) -> tuple:
    """``outer_air`` (None, one :class:`OuterRadiation` or a sequence) as a tuple."""
    if outer_air is None:
        return ()
    return (outer_air,) if isinstance(outer_air, OuterRadiation) else tuple(outer_air)


def _check_term(t: Term, block: str, n: int) -> None:
    """A block's term must be (n, n) and symmetric (the operator is complex symmetric: the
    eigen solvers take left eigenvectors equal to right ones)."""
    if not isinstance(t, Term):
        raise TypeError(f"{block}.terms must return Term objects, got {type(t).__name__}")
    A = sp.csr_matrix(t.matrix)
    if A.shape != (n, n):
        raise ValueError(f"term {t.name!r} of {block} has shape {A.shape}, the system's "
                         f"unknowns ({n}, {n})")
    scale = abs(A).max() if A.nnz else 0.0
    if scale and abs(A - A.T).max() > 1e-12 * scale:
        raise ValueError(f"term {t.name!r} of {block} is not symmetric (|A - A^T| = "
                         f"{abs(A - A.T).max():.3g}, max |A| = {scale:.3g}): add each coupling "
                         "and its transpose")


class CoupledSystem(SharedCopy):
    r"""Structures and blocks as one operator T(omega) on their free DOFs (module docstring;
    built by :class:`~skfem_narrowgap.coupled.panel.CoupledPanel` and
    :class:`~skfem_narrowgap.coupled.stack.PanelStack`).

    Attributes
    ----------
    plates : list of Structure
        ``[plate]`` or ``[plate, lower]``.
    sides : tuple of int
        sigma_i: +1 (above the gap) or -1 (below).
    fixed, free : list of ndarray
        Per plate, the eliminated and the kept DOFs.
    operator : SplitOperator
        :math:`T(\omega)` on the free DOFs: the contract the solvers use.
    dofs : DofMap
        The unknowns' layout (``operator.dofs``).
    gaps : list of GapFE
        The gaps (``[gap]`` here; a stack's, from the wall outwards); ``gap`` is the one gap.
    gap_plates : tuple
        Per gap, the ``(plate index, sigma)`` of the plates bounding it.
    gap_block, gap_blocks : GapBlock, list of GapBlock
        The gap rows :math:`G(\omega)` (of the one gap; of each gap).
    coupling, couplings : scipy.sparse.csr_matrix, list of them
        :math:`\hat C` (pressure unknowns of all gaps: free DOFs and lumped edges, x free
        plate DOFs of all plates), m^2; per gap, its rows.
    links : tuple
        Springs between plates (a stack's hold-downs): ``(i, dof_i, k, dof_k, N/m)``.
    loss_factor : float
        Structural loss factor eta of the plates (``(1 + i eta) K``); 0 here.
    mass_matrix : scipy.sparse.csr_matrix
        The plates' mass matrices on their free DOFs, block-diagonal, kg.
    mass_matrices, stiffness_matrices : list of scipy.sparse.csr_matrix
        Per plate, on all its DOFs (kg; N/m).
    rigid_modes : list of ndarray
        Per plate, the DOF vector of the rigid translation w = 1 (m).
    reduction_cache : dict
        Results that depend only on the plates and the coupling (the vacuum-mode reduction of
        :func:`~skfem_narrowgap.coupled.modes.coupled_modes`), shared with the copies of
        :meth:`with_gap_parameters`.

    Warns
    -----
    MeshWarning
        A plate mesh and the gap mesh differ in size by more than a factor 10
        (:func:`~skfem_narrowgap.fe.meshes.checks.check_mesh_scales`: one in mm, the other in m?).

    Notes
    -----
    Point masses and springs must be added to the plates before the system is built (their
    matrices are read once). For a uniform gap the matrices are frequency-independent and
    combined per frequency with the complex scalars of
    :func:`~skfem_narrowgap.physics.narrow_gap.gap_coefficients`; a gap ``h0(x, y)`` that
    varies is re-assembled per frequency by :meth:`GapFE.system_matrix`.

    A system pickles (for a spawned process pool or a distributed worker) when its plates and
    gap do (a gap ``h0(x, y)`` must be a module-level function); the :attr:`reduction_cache`
    is dropped and rebuilt when needed. Objects pickled together keep sharing what they
    shared (e.g. the matrices of a :meth:`with_gap_parameters` copy); pickled one by one, each
    unpickles with its own copies.
    """
    #: hold-downs through the structures (a :class:`~skfem_narrowgap.coupled.stack.PanelStack`
    #: may have them; their forces are outputs of the harmonic response)
    hold_downs = None

    def _setup(self, plates: list[Structure], fixed: list[np.ndarray], gaps: list[GapFE],
               gap_plates: Sequence[tuple[tuple[int, int], ...]], sides: Sequence[int],
               links: tuple = (), loss_factor: float = 0.0, radiation: Sequence = (),
               blocks: Sequence = ()) -> None:
        """Build the system: ``gap_plates[j]`` lists ``(plate index, sigma)`` of the plates
        bounding gap j (sigma = +1: the plate lies above the gap, its +w opens it; -1: below);
        ``sides[i]`` is +1 when plate i's outer face looks in +z; ``links`` are springs
        ``(i, dof_i, k, dof_k, stiffness)`` between w-DOFs of two plates (``k`` None: to the
        base), N/m; ``loss_factor`` eta makes the plates' stiffness (with springs and links)
        ``(1 + i eta) K``, structural damping; ``radiation`` the
        :class:`~skfem_narrowgap.coupled.radiation_terms.OuterRadiation` of outer faces;
        ``blocks`` further :class:`~skfem_narrowgap.coupled.blocks.Block` objects. Each of
        these parts is a block; the operator is assembled from the blocks generically."""
        for j, touching in enumerate(gap_plates):  # a mesh in mm under one in m: warn
            for i, _ in touching:
                check_mesh_scales(plates[i].face.mesh, gaps[j].mesh, stacklevel=3)
        self.__dict__.pop("_hold_down_outputs", None)  # a stack's, for the old layout
        self.plates, self.gaps = plates, list(gaps)
        self.gap_plates, self.sides, self.links = tuple(gap_plates), tuple(sides), links
        self.fixed = fixed
        self.free = [np.setdiff1d(np.arange(pl.ndofs), f) for pl, f in zip(plates, self.fixed,
                                                                           strict=True)]
        self.stiffness_matrices = [pl.stiffness() for pl in plates]
        self.mass_matrices = [pl.mass() for pl in plates]
        self.rigid_modes = [np.asarray(pl.rigid_translation(), dtype=float) for pl in plates]
        self.revisions = [pl.revision for pl in plates]
        sfx = ["" if len(self.gaps) == 1 else f" {j}" for j in range(len(self.gaps))]
        self.gap_blocks = [GapBlock(g, touching, s) for g, touching, s in
                           zip(self.gaps, self.gap_plates, sfx, strict=True)]
        self.loss_argument = float(loss_factor)  # the loss_factor= of the constructor
        self.radiation_specs = tuple(radiation)
        self.radiation = [self._radiation_block(spec) for spec in self.radiation_specs]
        self.user_blocks = tuple(check_block(b, f"blocks[{k}]") for k, b in enumerate(blocks))
        self.other_blocks = [*self.radiation, *([SpringLinks(links)] if links else []),
                             *([LossFactor(loss_factor)] if loss_factor else []),
                             *self.user_blocks]
        if sum(isinstance(b, LossFactor) for b in self.other_blocks) > 1:
            raise ValueError("give one structural loss factor (loss_factor= or one LossFactor "
                             "block), not two")
        self._assemble()
        self.reduction_cache: dict = {}

    @property
    def loss_factor(self) -> float:
        """The structural loss factor eta of the stiffness, ``(1 + i eta) K`` (its
        :class:`~skfem_narrowgap.coupled.blocks.LossFactor` block; 0 without one): the
        spring and hold-down forces carry it too."""
        return sum(b.eta for b in self.other_blocks if isinstance(b, LossFactor))

    @property
    def blocks(self) -> list:
        """Every block of the system: the gaps, then the outer faces, links, loss factor and
        the user's blocks (:mod:`~skfem_narrowgap.coupled.blocks`)."""
        return [*self.gap_blocks, *self.other_blocks]

    def _assemble(self) -> None:
        """The unknowns (the plates', then each block's fields) and the operator."""
        fields = [Field(f"plate {i}", pl.ndofs, f) for i, (pl, f) in
                  enumerate(zip(self.plates, self.free, strict=True))]
        for b in self.blocks:
            fields += b.fields(self)
        self.dofs = DofMap(fields)
        self.operator = self._build_operator()
        self.couplings = [b.coupling for b in self.gap_blocks]
        self.coupling = (sp.vstack(self.couplings).tocsr() if self.couplings else
                         sp.csr_matrix((0, self.n_plate)))  # in vacuum

    def _radiation_block(self, spec) -> RadiationBlock:
        """The radiating face ``spec`` (an :class:`OuterRadiation`) on its plate."""
        if not isinstance(spec, OuterRadiation):
            raise TypeError(f"outer_air must hold OuterRadiation, got {type(spec).__name__}")
        i = spec.plate
        if i >= len(self.plates):
            raise ValueError(f"OuterRadiation.plate must be an index in [0, "
                             f"{len(self.plates) - 1}], got {i}")
        if [s.plate for s in self.radiation_specs].count(i) > 1:
            raise ValueError(f"plate {i} has two OuterRadiation loads: give one per face")
        f = self.free[i]
        return RadiationBlock(spec, self.plates[i], self.rigid_modes[i],
                              self.stiffness_matrices[i][f][:, f],
                              self.mass_matrices[i][f][:, f], f)

    def pressure_field(self, j: int = 0) -> str:
        """The name of gap j's pressure field: ``"pressure"`` (one gap) or ``"pressure j"``."""
        return "pressure" if len(self.gaps) == 1 else f"pressure {j}"

    @property
    def mass_matrix(self) -> sp.csr_matrix:
        """The plates' mass matrix on their free DOFs (block diagonal, kg), the plate block
        of the operator's term ``M`` (no copy of its entries)."""
        return leading_block(self.operator.term("M").matrix, self.n_plate)

    def plate_block(self, name: str, i: int | None) -> sp.csr_matrix:
        """The block of plate ``i`` (None: of all plates together) in the operator's term
        ``name`` (``"K"``: stiffness, N/m; ``"M"``: mass, kg) on the free plate DOFs; slices
        of the block-diagonal term, no copy of its entries (a stack's hold-down springs
        join the plates' blocks of ``K``: then ask for ``i = None``)."""
        if i is None:
            return leading_block(self.operator.term(name).matrix, self.n_plate)
        block = self.dofs.block(f"plate {i}")
        return diagonal_block(self.operator.term(name).matrix, block.start, block.stop)

    def __getstate__(self) -> dict:
        """The state to pickle, without the :attr:`reduction_cache` (vacuum modes and the
        fast air load: rebuilt by the next :func:`~skfem_narrowgap.coupled.modes.coupled_modes`
        call)."""
        state = self.__dict__.copy()
        state.pop("reduction_cache", None)
        return state

    def __setstate__(self, state: dict) -> None:
        """Restore a pickled system with an empty :attr:`reduction_cache`."""
        self.__dict__.update(state)
        self.reduction_cache = {}

    # ---------------------------------------------------------------- the operator
    def _build_operator(self) -> SplitOperator:
        """T on the free DOFs (module docstring): the plates' ``K`` (with the blocks'
        structure stiffness) and ``M``, then every block's terms and remainder."""
        n, npd = self.dofs.n, self.n_plate

        def plates(mats):
            blocks = [m[f][:, f] for m, f in zip(mats, self.free, strict=True)]
            return sp.block_diag(blocks, format="csr") if blocks else sp.csr_matrix((0, 0))

        K = plates(self.stiffness_matrices)
        #: True when a block's stiffness joins the structures (springs between them): their
        #: vacuum modes are then those of all structures together
        self.joined = False
        for b in self.blocks:
            extra = b.structure_stiffness(self)
            if extra is not None:
                K = K + extra
                self.joined = True
        #: the K term's matrix (n, n): the plates' stiffness and the blocks' springs, N/m
        self.operator_stiffness = embed(K, 0, n) if npd else sp.csr_matrix((n, n))
        terms = [Term("K", self.operator_stiffness, constant(1.0)),
                 Term("M", embed(plates(self.mass_matrices), 0, n), minus_omega_squared)]
        parts = []
        for b in self.blocks:
            for t in b.terms(self):
                _check_term(t, type(b).__name__, n)
                terms.append(t)
            part = b.remainder(self)
            if part is not None:
                parts.append(part)
        remainder = RemainderSum(parts).as_remainder() if parts else None
        return SplitOperator(terms, self.dofs, remainder=remainder, symmetric=True)

    def free_index(self, i: int, dof: int) -> int:
        """The unknown of plate i's DOF ``dof`` (a free DOF)."""
        pos = np.searchsorted(self.free[i], dof)
        if pos >= len(self.free[i]) or self.free[i][pos] != dof:
            raise ValueError(f"DOF {dof} of plate {i} is fixed by its supports: a hold-down "
                             "spring cannot act on it")
        return int(self.offsets[i] + pos)

    @property
    def n(self) -> int:
        """Number of unknowns."""
        return self.dofs.n

    @property
    def n_plate(self) -> int:
        """Number of plate unknowns (all plates); the pressure unknowns follow."""
        return int(self.dofs.offsets[len(self.plates)])

    @property
    def offsets(self) -> np.ndarray:
        """Start of each field's unknowns, and n (``dofs.offsets``)."""
        return self.dofs.offsets

    @property
    def nnz(self) -> int:
        """Stored entries of the operator's common sparsity pattern."""
        return self.operator.nnz

    @cached_property
    def fingerprint(self) -> str:
        """A short hash (16 hex digits, SHA-1) of what the DOF vectors of this panel's results
        mean: each plate's and the gap's mesh (coordinates rounded to 1e-9 of the mesh size,
        connectivity), element type and DOF map, and the order of the plates.

        Computed once; results carry it (``HarmonicResponse.panel_fingerprint``,
        ``CoupledModes.panel_fingerprint``) and the export functions
        (:func:`~skfem_narrowgap.io.export.write_modes`,
        :func:`~skfem_narrowgap.io.export.write_response`) refuse a panel with another one,
        which would pair the DOFs with the wrong vertices whenever the DOF counts match.

        The gap width, gas and model option, the supports, the materials and the point masses
        do not enter: they change the values of a result, not what its DOFs mean, so a copy by
        :meth:`with_gap_parameters` (another h0) has the same fingerprint, and exporting its
        results with the original panel writes exactly the same files.
        """
        h = hashlib.sha1()
        for i, (pl, side) in enumerate(zip(self.plates, self.sides, strict=True)):
            pl.face.hash_layout(h, f"plate {i} side {side}")
        for j, g in enumerate(self.gaps):
            tag = "gap" if len(self.gaps) == 1 else f"gap {j} {self.gap_plates[j]}"
            hash_layout(h, tag, g.mesh, g.element, g.basis)
        return h.hexdigest()[:16]

    def check_plates_unchanged(self) -> None:
        """Raise if a point mass or spring was added to a plate after this system was built
        (its matrices were read once, at construction)."""
        for i, pl in enumerate(self.plates):
            if pl.revision != self.revisions[i]:
                raise ValueError(
                    f"plate {i} has point masses or springs added after the CoupledPanel was "
                    "built; the system holds the matrices it was built with. Add them first, "
                    "then build the CoupledPanel again")

    def matrix(self, omega: complex, form: str = "symmetric") -> sp.csc_matrix:
        r"""The coupled operator on the free DOFs at angular frequency ``omega`` (rad/s).

        Parameters
        ----------
        omega : float or complex
            Angular frequency, rad/s (``exp(i omega t)``; complex for eigenvalue searches).
        form : {"symmetric", "paper"}
            ``"symmetric"``: :math:`T(\omega)` of the module docstring, complex symmetric
            (``T.T == T``); ``"paper"``: the unsymmetric form (35), gap rows
            :math:`-\omega^2 \rho_0 \hat C U + A P` (N m per unit pressure row).

        Returns
        -------
        scipy.sparse.csc_matrix
            Shape (n, n), unknowns ordered as :meth:`split` expects.
        """
        om = check_omega(omega)
        self.check_plates_unchanged()
        if form not in ("symmetric", "paper"):
            raise ValueError(f"form must be 'symmetric' or 'paper', got {form!r}")
        T = self.operator.matrix(om)
        if form == "paper":
            scale = np.ones(self.n, dtype=complex)
            for j, g in enumerate(self.gap_blocks):
                block = self.dofs.block(self.pressure_field(j))
                scale[block] = om**2 * g.rho0
            T = (sp.diags(scale) @ T).tocsc()
        return T

    def coefficients(self, omega: complex) -> dict[str, complex]:
        """The complex scalars of T(omega) = K - omega^2 M + C + g_K S + g_M M_a (uniform gap),
        by term name: ``{"K": 1, "M": -omega^2, "C": 1, "S": g_K, "Ma": g_M}``; see the module
        docstring for g_K = h0 B / (omega^2 rho0) and g_M = -h0 / (n p0)."""
        om = complex(omega)
        return dict(zip(self.operator.names, self.operator.coefficients(om), strict=True))

    def derivative(self, omega: complex) -> sp.csc_matrix:
        """dT/domega (s, per unit of T) at ``omega`` (rad/s), for Newton-type eigen solvers."""
        return self.operator.derivative(omega)

    def factorize(self, omega: complex) -> ScaledLU:
        """Sparse LU of T(omega) (``omega`` in rad/s), symmetrically scaled; see
        :class:`~skfem_narrowgap.solvers.linalg.ScaledLU`."""
        return self.operator.factorize(omega)

    # ---------------------------------------------------------------- DOF bookkeeping
    def split(self, x: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
        """Free-DOF vector(s) (n,) or (n, k) -> (plate DOF vectors, full pressure DOFs).

        Eliminated DOFs are zero: supports (w = 0 relative to the base) and open gap edges
        (P = 0); every DOF of a lumped gap edge has the edge's pressure. Plate vectors have
        ``plate.ndofs`` rows, the pressure ``gap.basis.N``; for a stack, the gaps' pressure
        DOF vectors one after the other (gap 0 first; :meth:`split_pressure` separates
        them).
        """
        parts = self.dofs.split(x)
        pressures = [parts[self.pressure_field(j)] for j in range(len(self.gaps))]
        if not pressures:  # a stack in vacuum
            pressures = [np.zeros((0, *np.shape(x)[1:]), dtype=np.asarray(x).dtype)]
        return ([parts[f"plate {i}"] for i in range(len(self.plates))],
                pressures[0] if len(pressures) == 1 else np.concatenate(pressures))

    def split_pressure(self, P: np.ndarray) -> list[np.ndarray]:
        """The stacked pressure DOFs of :meth:`split` (rows: gap 0's ``basis.N``, then gap
        1's, ...) as one array per gap (Pa)."""
        sizes = np.cumsum([0] + [g.basis.N for g in self.gaps])[1:]
        if not self.gaps:
            return []
        if np.shape(P)[0] != sizes[-1]:
            raise ValueError(f"P must have {sizes[-1]} rows (the gaps' pressure DOFs), got "
                             f"{np.shape(P)}")
        return np.split(np.asarray(P), sizes[:-1])

    def join(self, plates: Sequence[np.ndarray], pressure: np.ndarray | None = None
             ) -> np.ndarray:
        """Inverse of :meth:`split`: full plate DOF vectors (and pressure) -> free vector."""
        if len(plates) != len(self.plates):
            raise ValueError(f"need {len(self.plates)} plate vectors, got {len(plates)}")
        parts = {f"plate {i}": u for i, u in enumerate(plates)}
        if pressure is not None:
            for j, Pj in enumerate(self.split_pressure(pressure)):
                parts[self.pressure_field(j)] = Pj
        return self.dofs.join(parts)

    def gap_pressure(self, omega: complex, plates: Sequence[np.ndarray]) -> np.ndarray:
        """The pressure DOFs (Pa) that the plate motion ``plates`` (full DOF vectors, m)
        drives in the gap (for a stack: in each gap, stacked as by :meth:`split`) at
        ``omega`` (rad/s): ``G(omega) P = C_hat U``, the gap alone (lumped edges blind:
        the blocks acting on its unknowns, a hole's channel or a cavity, left out)."""
        om = check_omega(omega)
        x = self.join(plates)
        out = []
        for g, block, C in zip(self.gaps, self.gap_blocks, self.couplings, strict=True):
            rhs = C @ x[:self.n_plate]
            out.append(g.expand(ScaledLU(block.matrix(om)).solve(np.asarray(rhs, dtype=complex))))
        return np.concatenate(out) if out else np.zeros(0, dtype=complex)
