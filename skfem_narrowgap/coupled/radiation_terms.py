r"""The outer air of a plate face as split-form terms of the coupled operator.

Time dependence ``exp(i omega t)``, SI units. The baffled radiation load of
:class:`~skfem_narrowgap.fe.outer_air.baffled.BaffledRadiation`,
:math:`D(\omega) = -\omega^2 \rho_0 G(k) / 2\pi` (dense, N/m), enters the plate rows as
:math:`K - \omega^2 M + D(\omega)`. Two steps keep the operator sparse and split:

1. **Projection** onto the plate's ``n_modes`` lowest vacuum modes :math:`\Psi`
   (M-orthonormal on its free DOFs): :math:`D \approx L\, (\Psi^T D \Psi)\, L^T`,
   :math:`L = M \Psi`, exact for motions in the span of :math:`\Psi` (all modes: exact), and
   :math:`\Psi^T D \Psi = -\omega^2 E(\omega)` with the power series of the kernel
   :math:`e^{-ikr}/r`
   (:meth:`~skfem_narrowgap.fe.outer_air.baffled.BaffledRadiation.series_matrices`),

   .. math:: E(\omega) = \sum_{n=0}^{N} e_n(\omega) E_n, \qquad
      e_n = \frac{(-i\omega/c_0)^n}{n!}, \qquad
      E_n = \frac{\rho_0}{2\pi} \Psi^T \tilde A_n \Psi

   (kg; :math:`\tilde A_0` the static matrix, :math:`\tilde A_n = \int\int \phi_i r^{n-1}
   \phi_j` the distance moments; N = ``n_terms``, truncation bound
   :meth:`~skfem_narrowgap.fe.outer_air.baffled.BaffledRadiation.series_error_bound`).
2. **Auxiliary unknowns** :math:`y = \omega L^T u` (m per plate, field ``"radiation i"``):

   .. math::

      \begin{bmatrix} T & -\omega L E \\ -\omega E L^T & E \end{bmatrix}
      \begin{bmatrix} u \\ y \end{bmatrix}, \qquad
      T - (\omega L E) E^{-1} (\omega E L^T) = T - \omega^2 L E L^T = T + L \Psi^T D \Psi L^T,

   complex symmetric, linear in each :math:`E_n` (terms ``"Rc i n"`` with coefficient
   :math:`\omega e_n` and ``"Ry i n"`` with :math:`e_n`), and well conditioned at every
   :math:`\omega`: the auxiliary block tends to the radiation mass :math:`E_0` (positive
   definite), the coupling to zero. Eliminating :math:`y` gives the projected load exactly.

The radiating face sees the absolute motion: under a base motion ``a`` the auxiliary rows get
the right-hand side :math:`\omega a E(\omega) L^T r` (:meth:`RadiationBlock.base_vectors`),
and the plate rows the load of the supported DOFs' motion, :math:`-a D_{fc} r_c`
(:meth:`RadiationBlock.edge_vectors`, not projected).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh

from ..fe.outer_air.baffled import BaffledRadiation, PowerCoefficient
from ..fe.outer_air.unbaffled import FreePlate
from ..fe.plates.vacuum import free_vacuum_modes
from ..physics.gas import PAPER_AIR, Gas
from ..solvers.operator import Field, Term
from .blocks import BlockBase

__all__ = ["OuterRadiation", "RadiationBlock", "RadiationReduction"]


@dataclass(frozen=True)
class OuterRadiation:
    """The baffled radiation of plate ``plate``'s outer face, as operator terms (module
    docstring).

    Parameters
    ----------
    plate : int
        The plate whose outer face radiates.
    n_modes : int
        Vacuum modes of that plate the load is projected onto (all free DOFs: exact).
    n_terms : int
        Terms of the kernel's power series beyond the static one (1: the radiation mass and
        its low-frequency damping; the damping of a baffled face at low ka is the rank-one
        term n = 1).
    gas : Gas
        The outer air (density, speed of sound).
    free_face : FreePlate, optional
        Instead of the baffle, the face of a plate in free space: the added mass of one face
        from :meth:`FreePlate.face_mass_matrix
        <skfem_narrowgap.fe.outer_air.unbaffled.FreePlate.face_mass_matrix>` (a
        :class:`~skfem_narrowgap.fe.outer_air.unbaffled.FreePlate` on the plate's outline;
        its gas is used), the single term :math:`E_0` (``n_terms`` is ignored): the
        radiation damping of an unbaffled face, a dipole's :math:`(ka)^4`, is left out.
    """

    plate: int = 0
    n_modes: int = 24
    n_terms: int = 3
    gas: Gas = PAPER_AIR
    free_face: FreePlate | None = None

    def __post_init__(self) -> None:
        for name, low in (("plate", 0), ("n_modes", 1), ("n_terms", 1)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, numbers.Integral) or v < low:
                raise ValueError(f"OuterRadiation.{name} must be an integer >= {low}, got "
                                 f"{v!r}")
        if not isinstance(self.gas, Gas):
            raise TypeError(f"OuterRadiation.gas must be a Gas, got {type(self.gas).__name__}")
        if self.free_face is not None and not isinstance(self.free_face, FreePlate):
            raise TypeError(f"OuterRadiation.free_face must be a FreePlate or None, got "
                            f"{type(self.free_face).__name__}")


class RadiationBlock(BlockBase):
    r"""One radiating face as a block of the coupled system: the matrices on its plate's free
    DOFs, ``L = M_f Psi`` (free DOFs x m, kg) and ``E_n`` (m x m, kg), with the coefficients
    ``e_n`` (module docstring); its field ``"radiation i"`` holds the auxiliary unknowns."""

    def __init__(self, spec: OuterRadiation, plate, rigid: np.ndarray, Kf: sp.spmatrix,
                 Mf: sp.spmatrix, free: np.ndarray) -> None:
        nf = len(free)
        m = min(spec.n_modes, nf)
        if m >= nf - 1:  # every mode: dense
            _, psi = eigh(Kf.toarray(), Mf.toarray())
        else:
            _, psi = free_vacuum_modes(Kf, Mf, m)
        psi = psi[:, :m]
        full = np.zeros((plate.ndofs, m))
        full[free] = psi
        # the supported DOFs' rigid translation: under a base motion they move too, and
        # their rows of the kernel load the free DOFs (not projected: a load vector)
        fixed = np.setdiff1d(np.arange(plate.ndofs), free)
        r_fixed = rigid[fixed]
        face = plate.face
        if face.trace is None:  # the face's DOFs are the structure's

            def project(A):
                return full.T @ (A @ full), A[np.ix_(free, fixed)] @ r_fixed
        else:  # through the trace T: the modes and the supports' motion on the face's DOFs
            T = face.trace
            on_face, fixed_motion = np.asarray(T @ full), T[:, fixed] @ r_fixed

            def project(A):
                return on_face.T @ (A @ on_face), T[:, free].T @ (A @ fixed_motion)

        if spec.free_face is not None:  # one face in free space: its added mass only
            E, edge = project(spec.free_face.face_mass_matrix(face.values))
            self.E, self.edge = [E], [edge]
        else:
            rad = BaffledRadiation(face.values, spec.gas)
            rho = spec.gas.density
            self.E, self.edge = [], []
            for A in rad.series_matrices(spec.n_terms):
                E, edge = project(A)
                self.E.append(rho / (2 * np.pi) * E)
                self.edge.append(rho / (2 * np.pi) * edge)
        self.E = [0.5 * (E + E.T) for E in self.E]
        self.L = np.asarray(Mf @ psi)
        c = spec.gas.speed_of_sound
        self.e = [PowerCoefficient((-1j / c) ** n / math.factorial(n), n)
                  for n in range(len(self.E))]
        self.coupling = [PowerCoefficient(e.a, e.n + 1) for e in self.e]  # omega e_n
        self.plate, self.m = spec.plate, m

    @property
    def field(self) -> str:
        """The name of the auxiliary unknowns' field."""
        return f"radiation {self.plate}"

    # ------------------------------------------------------------------ the block contract
    def fields(self, system) -> list[Field]:
        return [Field(self.field, self.m, np.arange(self.m))]

    def terms(self, system) -> list[Term]:
        """The terms ``"Rc i n"`` (coefficient ``omega e_n``) and ``"Ry i n"`` (``e_n``)."""
        start = int(system.dofs.block(f"plate {self.plate}").start)
        aux = int(system.dofs.block(self.field).start)
        return [Term(name, A, c) for name, A, c in self.matrices(start, aux, system.n)]

    def base_vectors(self, system) -> list[tuple[np.ndarray, object]]:
        """Under a unit base motion the face moves absolutely: the auxiliary rows'
        :meth:`aux_vectors` and the plate rows' :meth:`edge_vectors`."""
        i = self.plate
        out = []
        for rows, parts in ((system.dofs.block(self.field),
                             self.aux_vectors(system.rigid_modes[i][system.free[i]])),
                            (system.dofs.block(f"plate {i}"), self.edge_vectors())):
            for vec, coefficient in parts:
                v = np.zeros(system.n, dtype=complex)
                v[rows] = vec
                out.append((v, coefficient))
        return out

    def reduction(self, red) -> RadiationReduction:
        return RadiationReduction(self, red)

    def matrices(self, start: int, aux: int, n: int) -> list[tuple[str, sp.csr_matrix, object]]:
        """``(name, matrix (n, n), coefficient)`` of the terms: the plate's free DOFs at
        ``start``, the auxiliary unknowns at ``aux``."""
        out = []
        nf, m = self.L.shape
        for k, (E, e, ce) in enumerate(zip(self.E, self.e, self.coupling, strict=True)):
            LE = self.L @ E
            c = sp.coo_matrix(-LE)
            rows = np.concatenate([c.row + start, c.col + aux])
            cols = np.concatenate([c.col + aux, c.row + start])
            Rc = sp.csr_matrix((np.concatenate([c.data, c.data]), (rows, cols)), shape=(n, n))
            d = sp.coo_matrix(E)
            Ry = sp.csr_matrix((d.data, (d.row + aux, d.col + aux)), shape=(n, n))
            out += [(f"Rc {self.plate} {k}", Rc, ce), (f"Ry {self.plate} {k}", Ry, e)]
        return out

    def matrix(self, omega: complex) -> np.ndarray:
        """``E(omega)`` (m x m, kg)."""
        return sum(e(omega) * E for e, E in zip(self.e, self.E, strict=True))

    def reduced_load(self, omega: complex, LPhi: np.ndarray) -> np.ndarray:
        """The load on vacuum-mode coordinates ``Phi`` (``LPhi = L^T Phi``, m x k):
        ``Phi^T L Psi^T D Psi L^T Phi = -omega^2 LPhi^T E LPhi``."""
        return -omega * omega * (LPhi.T @ (self.matrix(omega) @ LPhi))

    def aux_vectors(self, rigid_free: np.ndarray) -> list[tuple[np.ndarray, object]]:
        """The right-hand side of the auxiliary rows for a unit base motion:
        ``omega e_n(omega) E_n L^T r`` (m, per term), ``rigid_free`` the plate's rigid
        translation on its free DOFs."""
        Lr = self.L.T @ rigid_free
        return [(E @ Lr, ce) for E, ce in zip(self.E, self.coupling, strict=True)]

    def edge_vectors(self) -> list[tuple[np.ndarray, object]]:
        """The load on the free plate DOFs of a unit base motion of the supported ones,
        ``-D_fc r_c = omega^2 e_n(omega) (rho0 / 2 pi) (A_n)_fc r_c`` (N per m, per term; the
        free-space face: ``omega^2 (M_f)_fc r_c``)."""
        return [(v, PowerCoefficient(e.a, e.n + 2)) for v, e in
                zip(self.edge, self.e, strict=True)]


class RadiationReduction:
    """The face's elimination onto the vacuum modes ``Phi`` of a reduction: its load on T_r,
    ``Phi^T D Phi = -omega^2 (L^T Phi)^T E (L^T Phi)``, and its unknowns ``y = omega L^T Phi v``
    of a start vector."""

    def __init__(self, block: RadiationBlock, red) -> None:
        rows = red.system.dofs.block(f"plate {block.plate}")
        self.block, self.LPhi = block, block.L.T @ red.phi[rows]

    def load(self, omega: complex) -> np.ndarray:
        """What T_r loses: ``-Phi^T D Phi`` (m x m, N/m per unit modal amplitude)."""
        return -self.block.reduced_load(omega, self.LPhi)

    def batch(self, oms: np.ndarray) -> np.ndarray:
        return np.array([self.load(om) for om in oms])

    def start(self, omega: complex, v: np.ndarray) -> np.ndarray:
        return omega * (self.LPhi @ v)
