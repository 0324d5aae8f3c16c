"""The finite element narrow gap: assemble once, name the edges, combine per frequency, solve.

Time dependence ``exp(i omega t)``; P is the pressure perturbation (Pa) in the gap, W the wall
(panel) displacement (m), positive when it opens the gap; the air load on the wall in the +W
direction is ``int P dA``. The weak form (see :mod:`skfem_narrowgap.fe.forms`) of

    div(h0 B grad P) + omega^2 h0 rho0 / (n p0) P = -omega^2 rho0 W

gives, for a uniform gap, ``A(omega) P = omega^2 rho0 C W`` with

    A(omega) = h0 B (K + R) - omega^2 h0 rho0 / (n p0) M,

where K = int grad P . grad v, M = int P v, R = sum over lengthened edges of int P v ds / dl
and C = int W v are real, frequency-independent matrices assembled once; B(s) and n(s sigma)
(:func:`~skfem_narrowgap.physics.narrow_gap.gap_coefficients`, for any model option) are complex
scalars. Dividing by ``h0 B`` gives eq. (13)/(33) of the paper,
``lap P + omega^2 gamma / (c0^2 n B) P = -rho0 omega^2 W / (h0 B)``.

Edges, by boundary name (``mesh.boundaries``), are open (``P = 0``, the paper's case),
closed (``dP/dn = 0``; every boundary facet not named) or open with an end correction
(``P + dl dP/dn = 0``, the Robin term R): :mod:`~skfem_narrowgap.fe.gap.edges`.

The coupled plate--gap model (paper eq. 35) is :mod:`skfem_narrowgap.coupled.panel`.

A gap ``h0(x, y)`` that varies (a tilted or curved panel) makes B and n vary pointwise
(:mod:`skfem_narrowgap.fe.gap.matrices`: assembled once where h0 factors out, per frequency
otherwise); the pointwise B and n assume a slowly varying gap, ``|grad h0| << 1``.

The class's parts live beside it: the edges (:mod:`~skfem_narrowgap.fe.gap.edges`), the gap
width (:mod:`~skfem_narrowgap.fe.gap.width`), the matrices
(:mod:`~skfem_narrowgap.fe.gap.matrices`), the split-form operator the solvers use
(:mod:`~skfem_narrowgap.fe.gap.operator`), the wall motion (:mod:`~skfem_narrowgap.fe.gap.wall`)
and the pressure result (:mod:`~skfem_narrowgap.fe.gap.pressure`).
"""

from __future__ import annotations

import copy
import pickle
import warnings
from collections.abc import Iterable, Mapping

import numpy as np
import scipy.sparse as sp
import skfem
from skfem import Basis

from ..._checks import ModelValidityWarning, check_positive, warn_validity
from ..._copying import SharedCopy
from ...physics.gas import PAPER_AIR, Gas
from ...physics.narrow_gap import Model, gap_coefficients
from ...physics.parameters import NARROWNESS_LIMIT, gap_validity_warnings
from ...physics.rarefaction import Rarefaction
from ...solvers.linalg import ScaledLU, check_omega
from ...solvers.threads import solver_threads
from .edges import VEIJOLA, classify_edges, prolongation
from .matrices import assemble_fixed, assemble_varying, edge_bases
from .operator import SplitFormGap
from .wall import WallMotion
from .width import gap_width_at, half_width, parse_gap_width

__all__ = ["GapFE"]


def _check_rarefaction(rarefaction, model: Model) -> Rarefaction | None:
    """The parsed rarefaction option; ValueError for 'transition' with a model but Reynolds."""
    rare = Rarefaction.parse(rarefaction)
    if rare is not None and rare.kind == "transition" and model is not Model.REYNOLDS:
        raise ValueError(f"rarefaction 'transition' needs model 'reynolds', got model "
                         f"{model.value!r}; use rarefaction 'slip' with the other models")
    return rare

class GapFE(SplitFormGap, WallMotion, SharedCopy):
    """Finite element model of a thin air layer between a wall and a panel (section 4.2).

    Parameters
    ----------
    mesh : skfem.Mesh
        2-D mesh of the gap (triangles or quadrilaterals, coordinates in m) with named
        boundaries, e.g. from :func:`skfem_narrowgap.fe.meshes.read.load_mesh` or
        :func:`~skfem_narrowgap.fe.meshes.rectangle.rectangle_mesh`.
    element : skfem.Element, optional
        Scalar H1 element for the pressure (ElementTriP1/P2, ElementQuad1/2, ...); default
        the mesh's own (P1 / Q1 on linear meshes).
    h0 : float or callable or ndarray
        Mean gap width, m, > 0: a number (uniform gap), a function ``h0(x, y)`` of the
        coordinates (m; arrays in, arrays out), or a DOF vector on the pressure basis. For
        the gap to pickle, a function must be picklable: defined at module level (or an
        instance of a module-level class), not a lambda or a local function.
    gas : Gas
        Gas in the gap; default the paper's air (eq. 21).
    model : Model or str
        ``"viscothermal"`` (default), ``"isothermal"``, ``"adiabatic"``, ``"inviscid"`` or
        ``"reynolds"``, see :class:`~skfem_narrowgap.physics.narrow_gap.Model`.
    open : str or iterable of str
        Names of the open edges (P = 0). Default ``("perimeter",)``.
    closed : str or iterable of str
        Names of closed edges (no flux). Informative: every boundary facet not named in
        ``open`` or ``end_correction`` is closed anyway.
    end_correction : mapping of str to float or "veijola", optional
        Open edges lengthened by ``dl``: ``{name: dl}`` with dl in m (> 0), or
        ``{name: "veijola"}`` for :func:`edge_elongation` at the local gap width.
    lumped : str or iterable of str, optional
        Edges at one uniform pressure each (a hole's rim, an edge opening into a cavity):
        one unknown per edge, its row the gap equation tested with 1 on the edge, i.e. the
        edge's net volume outflow (:mod:`~skfem_narrowgap.fe.gap.edges`). Alone it is zero
        (a blind hole); a block on the edge's unknown adds a flow
        (:class:`~skfem_narrowgap.coupled.holes.HoleChannel`,
        :class:`~skfem_narrowgap.coupled.cavity.Cavity`).
    intorder : int, optional
        Quadrature order (default scikit-fem's, exact for the mass matrix).
    rarefaction : None, str or Rarefaction
        Wall slip: ``None`` (default, no slip), ``"slip"`` (first-order velocity slip and
        temperature jump) or ``"transition"`` (``model="reynolds"`` only), see
        :class:`~skfem_narrowgap.physics.rarefaction.Rarefaction`.

    Attributes
    ----------
    basis : skfem.CellBasis
        The pressure basis (N DOFs).
    K, M : scipy.sparse.csr_matrix
        ``int grad P . grad v dA`` (dimensionless) and ``int P v dA`` (m^2), N x N.
    R : scipy.sparse.csr_matrix or None
        ``sum_edges int P v ds / dl`` (dimensionless), uniform gap only.
    rigid_load_vectors : ndarray, shape (N, 3)
        ``int (1, x, y) v dA`` (m^2, m^3, m^3): the rigid-body loads and their work.
    open_dofs, free_dofs : ndarray
        DOFs on the open edges (P = 0, eliminated) and those with an unknown each (neither
        open nor lumped).
    lumped, lumped_dofs : tuple of str, tuple of ndarray
        The lumped edges and each one's DOFs (sharing one unknown).
    prolongation : scipy.sparse.csr_matrix
        ``P`` (N x unknowns): the unknowns (``free_dofs``, then one per lumped edge) to the
        full pressure DOF vector; the matrices on the unknowns are ``P^T A P``
        (:meth:`restrict`).
    end_correction : dict
        The elongation of each lengthened edge, m (``"veijola"`` for a gap field: local).
    uniform : bool
        True for a number h0: then ``A = a_K (K + R) - omega^2 a_M M``, see
        :meth:`coefficients`.

    Raises
    ------
    BoundaryNotFoundError
        A named boundary is not in the mesh (the message lists those it has).
    ValueError
        Not a 2-D mesh, element for another cell type, h0 not > 0 everywhere, a boundary
        named twice, facets that are not on the boundary, or a lumped edge touching an open
        one or another lumped one.

    Notes
    -----
    A gap pickles (for a spawned process pool or a distributed worker) with its matrices; the
    kept factorization, the acoustic modes and the coupling matrices of other bases are
    dropped (rebuilt when needed), and the bases are rebuilt on the same quadrature. A copy
    made by :meth:`with_parameters` shares its matrices with its parent; pickled on its own it
    unpickles with copies of them.

    Examples
    --------
    >>> import numpy as np
    >>> from skfem_narrowgap.fe.gap.gap_fe import GapFE
    >>> from skfem_narrowgap.fe.meshes.rectangle import rectangle_mesh
    >>> gap = GapFE(rectangle_mesh(0.49, 0.49, 8, 8), h0=3e-3, open=("left", "right"))
    >>> F = gap.force(2 * np.pi * 20.0, 1e-3)  # N, heave of 1 mm at 20 Hz
    >>> F.real > 0 and F.imag < 0  # added mass and damping
    True
    """

    def __init__(self, mesh: skfem.Mesh, element: skfem.Element | None = None, *,
                 h0, gas: Gas = PAPER_AIR, model: Model | str = Model.VISCOTHERMAL,
                 open: str | Iterable[str] = ("perimeter",),
                 closed: str | Iterable[str] = (),
                 end_correction: Mapping[str, float | str] | None = None,
                 lumped: str | Iterable[str] = (),
                 intorder: int | None = None,
                 rarefaction: Rarefaction | str | None = None) -> None:
        if not isinstance(mesh, skfem.Mesh):
            raise TypeError(f"mesh must be a scikit-fem Mesh, got {type(mesh).__name__}")
        if mesh.dim() != 2:
            raise ValueError(f"mesh must be 2-D (the gap mid-plane, x-y in m), got a "
                             f"{mesh.dim()}-D {type(mesh).__name__}")
        if not isinstance(gas, Gas):
            raise TypeError(f"gas must be a Gas, got {type(gas).__name__}")
        if element is None:
            element = mesh.elem()
        elif isinstance(element, type):
            element = element()
        if not isinstance(element, skfem.Element):
            raise TypeError(f"element must be a scikit-fem Element, got {element!r}")
        if element.refdom is not mesh.elem.refdom:
            raise ValueError(
                f"element {type(element).__name__} is for {element.refdom.__name__} cells, "
                f"the mesh {type(mesh).__name__} has {mesh.elem.refdom.__name__} cells")
        self.mesh = mesh
        self.element = element
        self.gas = gas
        self.model = Model.parse(model)
        self.rarefaction = _check_rarefaction(rarefaction, self.model)
        self.basis = Basis(mesh, element, intorder=intorder)
        if np.asarray(self.basis.basis[0][0]).ndim != 2:
            raise ValueError(f"element {type(element).__name__} is not scalar: the gap "
                             "pressure needs a scalar H1 element")
        self._set_h0(h0)
        self._geometry: dict = {}  # h0-independent lengths, shared with with_parameters()
        self.check_narrowness(stacklevel=2)  # narrowness and Knudsen number: the user's line
        self._open_names, self._closed_names, self._lumped_names = open, closed, lumped
        self._end_correction_spec = dict(end_correction or {})
        self._intorder = intorder
        edges = classify_edges(mesh, self.basis, open, closed, end_correction or {},
                               self.h0 if self.uniform else None, gas, lumped)
        self.open, self.closed = edges.open, edges.closed
        self.end_correction: dict[str, float | str] = edges.end_correction
        self.open_dofs, self.free_dofs = edges.open_dofs, edges.free_dofs
        self.lumped, self.lumped_dofs = edges.lumped, edges.lumped_dofs
        self.prolongation = prolongation(self.basis.N, self.free_dofs, self.lumped_dofs)
        self._assemble()
        self._lu_cache: tuple[complex, object] | None = None
        self._shared: dict = {}  # geometry-only results shared with with_parameters() copies
        self._coupling_cache: dict[int, tuple] = {}  # id(basis) -> (basis, C)

    def with_parameters(self, *, h0: float | None = None, gas: Gas | None = None,
                        model: Model | str | None = None, stacklevel: int = 1,
                        rarefaction: Rarefaction | str | None = "unchanged") -> GapFE:
        """The same gap mesh, edges and matrices with another uniform h0 (m), gas or model.

        For a uniform gap K, M and R do not depend on h0, the gas or the model (only the
        scalars of :meth:`coefficients` do), so the copy shares them -- and the acoustic
        :meth:`modes`, once computed -- instead of re-assembling: the cheap way to sweep
        gap widths or switch between model options. A Veijola end correction depends on h0
        and the gas; with one, the copy is rebuilt from scratch.

        The copy's validity warnings (:meth:`check_narrowness`) point ``stacklevel`` frames
        up: 1 (default) the line calling this method, 2 that line's caller. ``rarefaction``:
        the copy's (``None``: no slip); by default the parent's.
        """
        if not self.uniform:
            raise ValueError("with_parameters() needs a uniform gap (h0 a number)")
        new_h0 = self.h0 if h0 is None else h0
        new_gas = self.gas if gas is None else gas
        new_model = self.model if model is None else Model.parse(model)
        new_rare = _check_rarefaction(
            self.rarefaction if isinstance(rarefaction, str) and rarefaction == "unchanged"
            else rarefaction, new_model)
        if VEIJOLA in self._end_correction_spec.values():
            with warnings.catch_warnings():  # warned below, at the caller's line
                warnings.simplefilter("ignore", ModelValidityWarning)
                other = GapFE(self.mesh, self.element, h0=new_h0, gas=new_gas, model=new_model,
                              open=self._open_names, closed=self._closed_names,
                              lumped=self._lumped_names,
                              end_correction=self._end_correction_spec,
                              intorder=self._intorder, rarefaction=new_rare)
            other.check_narrowness(stacklevel=stacklevel + 1)
            return other
        check_positive("h0", new_h0, "m")
        if not isinstance(new_gas, Gas):
            raise TypeError(f"gas must be a Gas, got {type(new_gas).__name__}")
        other = copy.copy(self)
        other.h0, other.gas, other.model = float(new_h0), new_gas, new_model
        other.rarefaction = new_rare
        other.clear_cache()
        other.check_narrowness(stacklevel=stacklevel + 1)
        return other

    def __getstate__(self) -> dict:
        """The state to pickle: the matrices and settings; the bases travel as their
        quadrature (a global element, which holds lambdas, as its class) and the caches (LU
        factorization, acoustic modes, coupling matrices by basis) are dropped.

        Raises
        ------
        pickle.PicklingError
            ``h0`` is a function that does not pickle (a lambda or a local function).
        """
        if not self.uniform and callable(self.h0):
            try:
                pickle.dumps(self.h0)
            except (pickle.PicklingError, AttributeError, TypeError) as err:
                raise pickle.PicklingError(
                    f"cannot pickle this GapFE: its gap width h0 = {self.h0!r} does not pickle "
                    f"({err}); define h0(x, y) at module level (not a lambda or a local "
                    "function) or give it as a DOF vector") from err
        state = self.__dict__.copy()
        for key in ("basis", "_edges", "_lu_cache", "_shared", "_coupling_cache"):
            state.pop(key, None)
        state["element"] = (type(self.element) if isinstance(self.element, skfem.ElementGlobal)
                            else self.element)
        state["quadrature"] = self.basis.quadrature
        return state

    def __setstate__(self, state: dict) -> None:
        """Restore a pickled gap: the bases on the same quadrature, empty caches."""
        state = dict(state)
        element = state.pop("element")
        quadrature = state.pop("quadrature")
        self.__dict__.update(state)
        self.element = element() if isinstance(element, type) else element
        self.basis = Basis(self.mesh, self.element, quadrature=quadrature)
        self._edges = edge_bases(self.basis, self.mesh, self.end_correction,
                                 None if self.uniform else self.h0, self.gas)
        self._lu_cache = None
        self._shared = {}
        self._coupling_cache = {}

    @property
    def half_width(self) -> float:
        """The in-plane length scale l (m) of the narrowness g = h0 / l: the smaller of the
        half-width of the bounding box and 2 A / P (area over perimeter; the half-side of a
        square, the radius of a circle)."""
        if "half_width" not in self._geometry:
            self._geometry["half_width"] = half_width(self.mesh)
        return self._geometry["half_width"]

    @property
    def narrowness(self) -> float:
        """g = max h0 / l (dimensionless; l = :attr:`half_width`), small for the model to
        hold (paper eq. 4)."""
        h = self.h0 if self.uniform else float(np.max(self._h0_cells))
        return h / self.half_width

    def clear_cache(self) -> None:
        """Drop the kept factorization (it is rebuilt at the next solve)."""
        self._lu_cache = None

    def check_narrowness(self, stacklevel: int = 1) -> None:
        """Warn (:class:`~skfem_narrowgap._checks.ModelValidityWarning`) when the narrowness
        g = h0 / l exceeds the model's limit (paper eq. 4), and when the Knudsen number
        (mean free path / smallest h0) exceeds 0.01 (no-slip walls;
        :func:`~skfem_narrowgap.physics.parameters.gap_validity_warnings`).

        Called when the gap is built (and by :meth:`with_parameters`), the warnings pointing
        at the user's line. ``stacklevel``: where the warnings point, 1 (default) the line
        calling this method, 2 that line's caller. The reduced frequency is checked per
        harmonic sweep (:meth:`CoupledPanel.harmonic_response
        <skfem_narrowgap.coupled.panel.CoupledPanel.harmonic_response>`).
        """
        if isinstance(stacklevel, bool) or not isinstance(stacklevel, int) or stacklevel < 1:
            raise ValueError(f"stacklevel must be an integer >= 1, got {stacklevel!r}")
        g = self.narrowness
        if g > NARROWNESS_LIMIT:
            warn_validity(
                f"narrowness g = h0 / l = {g:.3g} exceeds {NARROWNESS_LIMIT:g} (h0 = "
                f"{self.h0 if self.uniform else 'max ' + format(g * self.half_width, '.4g')}"
                f" m, panel half-width l = {self.half_width:.4g} m): the gap is not narrow "
                "and the model's edge effects are not small"
                + (". Is h0 in metres?" if g > 1 else ""),
                stacklevel=stacklevel + 2)
        gap_validity_warnings(self.h0 if self.uniform else self._h0_cells, self.half_width,
                              self.gas, stacklevel=stacklevel + 1, g_max=np.inf,
                              rarefaction=self.rarefaction)

    # ---------------------------------------------------------------- set-up
    def _set_h0(self, h0) -> None:
        self.h0, self.uniform = parse_gap_width(h0, self.basis.N)
        if not self.uniform:  # validated; kept for the per-frequency forms
            self._h0_cells = gap_width_at(self.h0, self.basis)

    def _assemble(self) -> None:
        """K, M, R (or their h0-weighted versions), the rigid-body load vectors: once."""
        self._edges = edge_bases(self.basis, self.mesh, self.end_correction,
                                 None if self.uniform else self.h0, self.gas)
        m = assemble_fixed(self.basis, self._edges, self.model,
                           None if self.uniform else self._h0_cells, self.rarefaction)
        self.K, self.M, self.R, self.rigid_load_vectors = m.K, m.M, m.R, m.rigid_load_vectors
        self._fixed_stiffness, self._fixed_mass = m.stiffness, m.mass
        self._fixed_ff = {k: (self.restrict(m) if m is not None else None)
                          for k, m in (("stiffness", self._fixed_stiffness),
                                       ("mass", self._fixed_mass))}

    # ---------------------------------------------------------------- frequency dependence
    def coefficients(self, omega: complex) -> tuple[complex, complex]:
        """The complex scalars of a uniform gap: ``A = a_K (K + R) - omega^2 a_M M``.

        Parameters
        ----------
        omega : float or complex, or 1-D array of them
            Angular frequency, rad/s (``exp(i omega t)``; complex for eigenvalue searches).

        Returns
        -------
        a_K, a_M : complex or ndarray
            ``a_K = h0 B`` (m) and ``a_M = h0 rho0 / (n p0)`` (s^2/m), arrays for an array of
            frequencies; their ratio is ``a_M / a_K = gamma / (c0^2 n B) = 1 / c_eff^2``
            (eq. 13, 14).
        """
        if not self.uniform:
            raise ValueError("coefficients() needs a uniform gap (h0 a number); for a field "
                             "h0(x, y) use system_matrix(omega)")
        if np.ndim(omega) == 1:  # many frequencies at once (checked by gap_coefficients)
            B, n = gap_coefficients(np.asarray(omega), self.h0, self.gas, self.model,
                                    rarefaction=self.rarefaction, warn=False)
            return self.h0 * B, self.h0 * self.gas.density / (n * self.gas.mean_pressure)
        om = check_omega(omega)
        B, n = gap_coefficients(om, self.h0, self.gas, self.model,
                                rarefaction=self.rarefaction, warn=False)
        return complex(self.h0 * B), complex(self.h0 * self.gas.density
                                             / (n * self.gas.mean_pressure))

    def coefficient_identity(self) -> tuple | None:
        """What :meth:`coefficients` depends on, ``(h0, gas, model, rarefaction)``: uniform
        gaps with equal identities have the same scalars at every omega (a solver may merge
        their terms); None for a gap whose width varies."""
        if not self.uniform:
            return None
        return (float(self.h0), self.gas, self.model, self.rarefaction)

    def _scalars(self, om: complex) -> tuple[complex, complex]:
        """Factors of the frequency-independent stiffness and mass matrices."""
        if self.uniform:
            return self.coefficients(om)
        # h0-free factors at 1 m (checked once per gap: check_narrowness)
        B, n = gap_coefficients(om, 1.0, self.gas, self.model, warn=False)
        return complex(B), complex(self.gas.density / (n * self.gas.mean_pressure))

    def _varying(self, om: complex) -> tuple[sp.spmatrix | None, sp.spmatrix | None]:
        """Per-frequency assembly of the non-factorable parts (variable gap only)."""
        if self.uniform:
            return None, None
        return assemble_varying(om, self.basis, self._edges, self._h0_cells, self.gas,
                                self.model, stiffness=self._fixed_stiffness is None,
                                mass=self._fixed_mass is None, rarefaction=self.rarefaction)

    def system_matrix(self, omega: complex) -> sp.csr_matrix:
        """The complex gap matrix ``A(omega)`` (N x N, m) before the open DOFs are removed.

        ``A P = omega^2 rho0 C W`` (``exp(i omega t)``); see the module docstring.
        """
        om = check_omega(omega)
        aK, aM = self._scalars(om)
        stiff, mass = self._varying(om)
        A = (aK * self._fixed_stiffness if stiff is None else stiff)
        A = A - om**2 * (aM * self._fixed_mass if mass is None else mass)
        return sp.csr_matrix(A)

    def _free_matrix(self, om: complex) -> sp.csc_matrix:
        aK, aM = self._scalars(om)
        stiff, mass = self._varying(om)
        S = aK * self._fixed_ff["stiffness"] if stiff is None else self.restrict(stiff)
        Mm = aM * self._fixed_ff["mass"] if mass is None else self.restrict(mass)
        return (S - om**2 * Mm).tocsc()

    def _lu(self, om: complex) -> ScaledLU:
        if self._lu_cache is None or self._lu_cache[0] != om:
            self._lu_cache = None  # freed before the next factorization
            self._lu_cache = (om, ScaledLU(self._free_matrix(om)))
        return self._lu_cache[1]

    def solve(self, omega: complex, rhs: np.ndarray) -> np.ndarray:
        """Solve ``A(omega) P = rhs`` with P = 0 on the open edges (and, on each lumped edge,
        P uniform with zero net outflow: a blind hole).

        Parameters
        ----------
        omega : float or complex
            Angular frequency, rad/s.
        rhs : ndarray
            Right-hand side(s), shape (N,) or (N, k), N/m (e.g. :meth:`load_vector`).

        Returns
        -------
        ndarray of complex
            Pressure DOFs (Pa), shape of ``rhs``. One LU factorization per frequency,
            kept for the next call at the same omega.
        """
        with solver_threads():
            om = check_omega(omega)
            rhs = np.asarray(rhs)
            if rhs.shape[0] != self.basis.N or rhs.ndim > 2:
                raise ValueError(f"rhs must have shape (N,) or (N, k) with N = {self.basis.N}, "
                                 f"got {rhs.shape}")
            if self.n_unknowns == 0:
                return np.zeros(rhs.shape, dtype=complex)
            b = np.ascontiguousarray(self.restrict_vector(rhs), dtype=complex)
            return self.expand(self._lu(om).solve(b))

    def __repr__(self) -> str:
        """One line: mesh, element, pressure DOFs, gap width (m), model, rarefaction model
        (with the accommodation coefficients when not 1), the gas (its mean pressure, Pa, and
        temperature, K; ``PAPER_AIR`` named), open edges and end corrections (and the lumped
        edges, when there are some)."""
        h = f"{self.h0:g} m" if self.uniform else "field"
        rare = self.rarefaction
        if rare is None:
            rarefaction = "none"
        else:
            coefficients = [f"{n} = {v:g}" for n, v in
                            (("sigma_v", rare.momentum_accommodation),
                             ("alpha_T", rare.thermal_accommodation)) if v != 1.0]
            rarefaction = rare.kind + (f" ({', '.join(coefficients)})" if coefficients else "")
        g = self.gas
        gas = (f"{'PAPER_AIR ' if g == PAPER_AIR else ''}(p0 = {g.mean_pressure:.5g} Pa, "
               f"T0 = {g.temperature:.5g} K)")
        return (f"GapFE({type(self.mesh).__name__}, {type(self.element).__name__}, N = "
                f"{self.basis.N}, h0 = {h}, model = {self.model.value}, rarefaction = "
                f"{rarefaction}, gas = {gas}, open = {self.open}, "
                f"end_correction = {self.end_correction}"
                + (f", lumped = {self.lumped})" if self.lumped else ")"))

