r"""Plates coupled to a narrow gap (paper section 4.3, eqs. 35-36): harmonic response.

Time dependence ``exp(i omega t)``, SI units. Each plate has its Kirchhoff matrices
:math:`K_s, M_s` (:class:`~skfem_narrowgap.fe.plates.kirchhoff.Plate`) acting on its DOFs :math:`U`
(w in m, positive in +z); the gap (:class:`~skfem_narrowgap.fe.gap.gap_fe.GapFE`) has the pressure
DOFs :math:`P` (Pa). The gap opening is :math:`W = \sum_i \sigma_i w_i` with :math:`\sigma = +1` for
a plate above the gap (its +w opens the gap: one plate over a fixed wall) and :math:`\sigma =
-1` for a plate below it (stacked panels); the gap pressure pushes plate i with
:math:`\sigma_i C_i^T P` in its +w direction, :math:`C_i = \int_{gap} \phi^P w_i \, dA`
(``gap.coupling_matrix(plate.quadrature_values)``: the plate element on the gap
mesh, so plate and gap meshes may differ and the gap may cover part of a plate only). With
the gap matrix
:math:`A(\omega) = h_0 B (K_a + R) - \omega^2 h_0 \rho_0 / (n p_0) M_a` of
:mod:`skfem_narrowgap.fe.gap.gap_fe`:

.. math::

    (K_i - \omega^2 M_i) U_i - \sigma_i C_i^T P &= F_i, \\
    -\omega^2 \rho_0 \sum_i \sigma_i C_i U_i + A(\omega) P &= 0,

the paper's unsymmetric form (35), with :math:`\omega^2 \rho_0 C` its :math:`\omega^2 M_c`
and :math:`C^T` its :math:`K_c` (eq. 36, multiplied through by :math:`h_0 B`). Dividing the gap
rows by :math:`\omega^2 \rho_0` gives the complex-symmetric operator used here,

.. math::

    T(\omega) = \begin{bmatrix} K - \omega^2 M & -\hat C^T \\ -\hat C & G(\omega)
    \end{bmatrix}, \qquad G(\omega) = \frac{A(\omega)}{\omega^2 \rho_0}
    = g_K(\omega) (K_a + R) + g_M(\omega) M_a,

:math:`g_K = h_0 B / (\omega^2 \rho_0)`, :math:`g_M = -h_0 / (n p_0)`, :math:`\hat C = [\sigma_1
C_1, \sigma_2 C_2]`. For a uniform gap every matrix is real and frequency-independent, assembled
once on one sparsity pattern: a frequency costs a linear combination of five data arrays and one
sparse LU. Supports and open gap edges (P = 0) are eliminated.

The system is its structures (fields ``"plate i"``, terms ``K`` and ``M``) and a list of
blocks (:mod:`~skfem_narrowgap.coupled.blocks`): each gap (:mod:`~skfem_narrowgap.coupled.
gap_block`: field ``"pressure"``, terms ``C``, ``S`` (:math:`g_K`) and ``Ma`` (:math:`g_M`),
or its remainder :math:`G(\omega)` when its width varies), each radiating outer face, the
springs between structures, a structural loss factor and the user's own blocks, assembled
generically into a :class:`~skfem_narrowgap.solvers.operator.SplitOperator`
(:attr:`CoupledPanel.operator`), the contract between models and solvers. The structures
enter only through :class:`~skfem_narrowgap.structures.contract.Structure`. The harmonic
response is :mod:`~skfem_narrowgap.coupled.response`.
"""

from __future__ import annotations

import copy
import warnings
from collections.abc import Sequence

import numpy as np

from ..fe.gap.gap_fe import GapFE
from ..fe.meshes.checks import MeshWarning
from ..solvers.progress import ProgressLike
from ..solvers.reduced_model import ReducedModel
from ..structures.contract import Structure, check_structure
from . import response
from .gap_block import GapBlock
from .harmonic_result import HarmonicResponse
from .layout import fixed_dofs
from .system import CoupledSystem, outer_air_list

__all__ = ["CoupledPanel", "outer_air_list"]


class CoupledPanel(CoupledSystem):
    r"""One or two structures coupled to a narrow gap -- Kirchhoff plates, or any structure
    of the contract (:class:`~skfem_narrowgap.structures.contract.Structure`: a membrane, a
    user's own scikit-fem forms, the face of a 3-D solid, a rigid body): the operator
    T(omega) and the harmonic response (module docstring for the equations; ``exp(i omega
    t)``, SI units). A stack of N structures and N gaps is the subclass
    :class:`~skfem_narrowgap.coupled.stack.PanelStack`: the same system with one pressure
    field per gap. The names say "plate" for any structure (``plate_bcs``,
    ``plate_points``, the fields ``"plate i"``).

    Parameters
    ----------
    plate : Structure
        The structure above the gap (its +w, in m, opens the gap), e.g. a panel over a fixed
        wall: a :class:`~skfem_narrowgap.fe.plates.kirchhoff.Plate` or any structure of the
        contract.
    plate_bcs : dict or array_like of int or None
        Its supports: ``{boundary name: condition}`` in the structure's own conditions (a
        Plate: ``"clamped" | "simply_supported" | "free"``, see :meth:`Plate.dofs_for
        <skfem_narrowgap.fe.plates.kirchhoff.Plate.dofs_for>`) or DOF indices to fix, or None (free:
        give it springs).
    gap : GapFE
        The gap model (mesh, pressure element, h0 in m, gas, model option, open edges). Its
        mesh must lie within the structures' faces; it may differ from their meshes.
    lower : Structure, optional
        A second structure below the gap (a stack of panels): the gap opening is ``w_upper -
        w_lower`` (both w in +z, m), and the pressure pushes the lower plate in -z.
    lower_bcs : dict or array_like of int or None
        Supports of ``lower``.
    outer_air : OuterRadiation or sequence of them, optional
        The baffled radiation of outer faces (:mod:`~skfem_narrowgap.coupled.radiation_terms`):
        further split-form terms and auxiliary unknowns ``"radiation i"``.
    blocks : sequence of Block, optional
        Further physics parts (:class:`~skfem_narrowgap.coupled.blocks.Block`: a lumped
        element, a perforation, ...), each its fields, terms and right-hand sides.

    Notes
    -----
    The attributes, the operator, the unknowns and the fingerprint are those of
    :class:`~skfem_narrowgap.coupled.system.CoupledSystem`.
    """

    def __init__(self, plate: Structure, plate_bcs, gap: GapFE, *,
                 lower: Structure | None = None, lower_bcs=None, outer_air=None,
                 blocks: Sequence = ()) -> None:
        if not isinstance(gap, GapFE):
            raise TypeError(f"gap must be a GapFE, got {type(gap).__name__}")
        plates = [plate] if lower is None else [plate, lower]
        for name, pl in zip(("plate", "lower"), plates, strict=False):
            check_structure(pl, name)
        if lower is not None and lower is plate:
            raise ValueError("plate and lower must be two structure objects (two panels)")
        bcs = [plate_bcs, lower_bcs][: len(plates)]
        fixed = [fixed_dofs(pl, b, name)
                 for pl, b, name in zip(plates, bcs, ("plate_bcs", "lower_bcs"), strict=False)]
        sides = (1, -1)[: len(plates)]
        self._setup(plates, fixed, [gap], [tuple(enumerate(sides))], sides,
                    radiation=outer_air_list(outer_air), blocks=blocks)

    @property
    def gap(self) -> GapFE:
        """The gap of a panel with one gap (``gaps[0]``); a stack has :attr:`gaps`."""
        if len(self.gaps) != 1:
            raise AttributeError(f"this system has {len(self.gaps)} gaps: use gaps[j]")
        return self.gaps[0]

    @property
    def gap_block(self) -> GapBlock:
        """The gap rows of a panel with one gap (``gap_blocks[0]``)."""
        if len(self.gap_blocks) != 1:
            raise AttributeError(f"this system has {len(self.gaps)} gaps: use gap_blocks[j]")
        return self.gap_blocks[0]

    def with_gap_parameters(self, *, h0: float | None = None, gas=None, model=None,
                            rarefaction="unchanged", gap: int | None = None) -> CoupledPanel:
        """The same plates and gap mesh with another uniform gap width ``h0`` (m), gas, model
        option or rarefaction model (``None``, ``"slip"``, ``"transition"`` or a
        :class:`~skfem_narrowgap.physics.rarefaction.Rarefaction`; default the gap's own),
        as :meth:`GapFE.with_parameters`; for a stack, of gap ``gap`` (an index into
        :attr:`gaps`), or of every gap when ``gap`` is None.

        When the gap matrices are shared (no Veijola end correction) so is everything else:
        only the complex scalars change, the cheap way to sweep gap widths or models. The
        copy keeps the :attr:`fingerprint` (the DOFs mean the same); validity warnings for
        the new gap (:class:`~skfem_narrowgap._checks.ModelValidityWarning`) point at the line
        calling this method.
        """
        n_gaps = len(self.gaps)
        if gap is not None and (isinstance(gap, bool) or not isinstance(gap, int | np.integer)
                                or not 0 <= gap < n_gaps):
            raise ValueError(f"gap must be None or an index in [0, {n_gaps - 1}], got {gap!r}")
        which = range(n_gaps) if gap is None else [int(gap)]
        gaps = list(self.gaps)
        for j in which:
            gaps[j] = self.gaps[j].with_parameters(h0=h0, gas=gas, model=model, stacklevel=2,
                                                   rarefaction=rarefaction)
        # the same gap matrices: only the complex scalars change (a user's block may depend
        # on the gap: then everything is rebuilt)
        shared = not self.user_blocks and all(
            g.uniform and g.K is o.K and g.M is o.M and g.R is o.R
            for g, o in zip(gaps, self.gaps, strict=True))
        if shared:
            other = copy.copy(self)
            other.gaps = gaps
            other.gap_blocks = [b.with_gap(g) for b, g in zip(self.gap_blocks, gaps,
                                                              strict=True)]  # same matrices
            coefficients = {}
            for j, b in enumerate(other.gap_blocks):
                sfx = "" if n_gaps == 1 else f" {j}"
                coefficients.update({"S" + sfx: b.g_K, "Ma" + sfx: b.g_M})
            other.operator = self.operator.with_coefficients(coefficients)
            return other
        other = copy.copy(self)  # rebuilt on the new gaps (an end correction changes R)
        other.__dict__.pop("fingerprint", None)
        with warnings.catch_warnings():  # the same meshes: warned when this panel was built
            warnings.simplefilter("ignore", MeshWarning)
            setup = other._setup  # noqa: SLF001 (a copy of this very class)
            setup(self.plates, self.fixed, gaps, self.gap_plates, self.sides, self.links,
                  self.loss_argument, self.radiation_specs, self.user_blocks)
        return other

    # ---------------------------------------------------------------- harmonic response
    def load_vector(self, load, omega: complex = 1.0) -> np.ndarray:
        """The right-hand side of T(omega) x = b for one load or a sequence of loads (the
        free-DOF vector, N per unit w-DOF); ``omega`` (rad/s) matters for a base motion."""
        return response.load_vector(self, response.load_list(load, len(self.plates)), omega)

    def harmonic_response(self, frequency_hz, load, *, plate_points=None,
                          pressure_points=None, fields: bool = True,
                          progress: ProgressLike = None, method: str = "auto",
                          tol: float = 1e-8, hold_down_forces: bool = False,
                          reduced_model: ReducedModel | None = None) -> HarmonicResponse:
        """Steady-state response to a harmonic load over a frequency sweep.

        Parameters
        ----------
        frequency_hz : array_like
            Frequencies f > 0 in Hz (omega = 2 pi f, ``exp(i omega t)``).
        load : PointForce, OuterPressure, BaseMotion or sequence of them
            The excitation (loads of one kind add; a base motion may not be combined with
            forces, since its displacements are absolute).
        plate_points : array_like or sequence, optional
            Points (m) where w is returned: an array of shape (2, k) (row 0 the x, row 1 the
            y; nested lists too) or a list of tuples ``(x, y)``
            (:func:`~skfem_narrowgap.fe.meshes.location.as_points`: a (2, 2) array is two rows,
            ``[(x0, y0), (x1, y1)]`` two points); for a stack a sequence with one such set
            (or None) per plate. Each point must lie on its plate.
        pressure_points : array_like or sequence of tuple, optional
            Points in the gap (m) where the pressure (Pa) is returned, in either form.
        fields : bool
            Keep the full displacement and pressure fields (memory: n_f x DOFs complex).
        progress : None, True or callable
            True prints progress on stderr (:mod:`skfem_narrowgap.solvers.progress`); a
            callable ``progress(i, n, f_hz)`` is called after every frequency (direct) or
            expansion point (reduced).
        method : {"auto", "rom", "direct"}
            ``"rom"``: a reduced model built from a few factorizations
            (:mod:`skfem_narrowgap.solvers.rom`), its error estimated at every frequency
            and frequencies above ``tol`` solved directly; ``"direct"``: one sparse LU per
            frequency; ``"auto"``: the reduced model for a uniform gap and 8 or more
            frequencies, else direct.
        tol : float
            Relative tolerance on the outputs (``plate_points``, ``pressure_points``; on
            the state without them) for ``method="rom"``, in (0, 1e-2].
        hold_down_forces : bool
            For a :class:`~skfem_narrowgap.coupled.stack.PanelStack` with hold-downs: return
            their forces (``HarmonicResponse.hold_down_forces``, N).
        reduced_model : ReducedModel, optional
            With ``method="rom"``: start from and extend the reduced model of earlier calls
            with the same load and outputs
            (:class:`~skfem_narrowgap.solvers.reduced_model.ReducedModel`; pass one object to
            a sequence of calls, e.g. batches of frequencies).

        Returns
        -------
        HarmonicResponse
            With ``panel_fingerprint`` = :attr:`fingerprint`, ``error_estimate`` per
            frequency (reduced model), ``method`` and ``factorizations``.

        Warns
        -----
        ModelValidityWarning
            Once per call, if the reduced frequency ``k = 2 pi f h0 / c0`` at the highest
            frequency exceeds 0.1 (the gap is not narrow compared with the wavelength).
        """
        return response.harmonic_response(self, frequency_hz, load,
                                          plate_points=plate_points,
                                          pressure_points=pressure_points, fields=fields,
                                          progress=progress, method=method, tol=tol,
                                          hold_down_forces=hold_down_forces, stacklevel=2,
                                          reduced_model=reduced_model)

    def __repr__(self) -> str:
        """The system on one line (plates, gaps, unknowns n, non-zeros, outer air); for one
        gap, below it one line for each structure and for the gap."""
        outer = ", ".join(
            f"{'free face' if r.free_face is not None else 'baffled'} on "
            f"{self.plates[r.plate].name} {r.plate} ({r.n_modes} modes, "
            f"p0 = {r.gas.mean_pressure:.5g} Pa)" for r in self.radiation_specs) or "none"
        if len(self.gaps) != 1 or type(self) is not CoupledPanel:
            air = f"{len(self.gaps)} gaps" if self.gaps else "in vacuum"
            return (f"{type(self).__name__}({len(self.plates)} plates, {air}, "
                    f"n = {self.n}, nnz = {self.nnz}, outer air: {outer})")
        names = [pl.name for pl in self.plates]
        kind = (f"{names[0]} over a wall" if len(names) == 1 else
                "two plates" if names == ["plate", "plate"] else f"{names[0]} over {names[1]}")
        parts = [f"  {'upper' if i == 0 and len(names) > 1 else 'lower' if i else names[0]}: "
                 f"{pl!r}" for i, pl in enumerate(self.plates)]
        return "\n".join([f"CoupledPanel({kind}, n = {self.n}, nnz = {self.nnz}, outer air: "
                          f"{outer})", *parts, f"  gap: {self.gap!r}"])

