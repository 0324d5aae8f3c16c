"""The wall motion of a gap: the coupling of a displacement basis to the pressure, and the
load of a given wall displacement W (m, positive opens the gap).
"""

from __future__ import annotations

import numbers

import numpy as np
import scipy.sparse as sp
import skfem
from skfem import asm

from ...solvers.linalg import check_omega
from .. import forms
from ..assembly import QuadratureValues
from ..meshes.interpolation import quadrature_coupling, same_mesh
from .pressure import GapPressure

__all__ = ["WallMotion", "wall_coupling_matrix", "wall_load", "check_dofs"]


def wall_coupling_matrix(gap_basis: skfem.CellBasis,
                         basis: skfem.CellBasis | QuadratureValues) -> sp.csr_matrix:
    """``C = int W v dA`` (m^2), shape (gap_basis.N, basis.N), for a displacement basis (or
    the :class:`~skfem_narrowgap.fe.assembly.QuadratureValues` of one, e.g. a plate's) on the
    gap mesh (the richer quadrature of the two is used) or on another mesh covering it (W
    probed at the gap's quadrature points)."""
    values = basis if isinstance(basis, QuadratureValues) else None
    if values is not None:
        element, mesh, nqp = values.element, values.mesh, values.quadrature[0].shape[-1]
    else:
        element, mesh, nqp = basis.elem, basis.mesh, basis.X.shape[-1]
    if same_mesh(mesh, gap_basis.mesh):
        # share the richer of the two quadratures; DOF numbering follows mesh + element
        if gap_basis.X.shape[-1] >= nqp:
            C = asm(forms.wall_coupling, gap_basis.with_element(element), gap_basis)
        elif values is not None:
            C = values.coupling(gap_basis.elem)
        else:
            C = asm(forms.wall_coupling, basis, basis.with_element(gap_basis.elem))
    elif values is not None:
        C = quadrature_coupling(gap_basis, values.dof_basis)
    else:
        C = quadrature_coupling(gap_basis, basis)
    return sp.csr_matrix(C)


def check_dofs(name: str, v: np.ndarray, n: int, what: str) -> np.ndarray:
    """``v`` if it is a finite DOF vector of ``n`` entries on ``what``, else a ValueError."""
    if v.ndim != 1 or v.shape[0] != n:
        raise ValueError(f"{name} as a DOF vector on {what} must have shape ({n},), got "
                         f"{v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got NaN or inf entries")
    return v


def wall_load(basis: skfem.CellBasis, M: sp.spmatrix, ones: np.ndarray, W) -> np.ndarray:
    """``f = int W v dA`` (m^3) on the pressure basis for W a number (``ones`` = int v dA), a
    DOF vector on the pressure basis (``M`` its mass matrix) or a function ``W(x, y)``."""
    if isinstance(W, numbers.Number) and not isinstance(W, bool):
        if not np.isfinite(complex(W)):
            raise ValueError(f"W must be finite (m), got {W!r}")
        return W * ones
    if isinstance(W, np.ndarray):
        return M @ check_dofs("W", W, basis.N, "the pressure basis")
    if callable(W):
        x = np.asarray(basis.global_coordinates())
        w = np.broadcast_to(np.asarray(W(x[0], x[1])), basis.dx.shape)
        if not np.all(np.isfinite(w)):
            raise ValueError("W(x, y) must be finite (m) at every quadrature point")
        f = asm(forms.wall_load, basis, W=np.array(w.real, dtype=float))
        if np.iscomplexobj(w):
            f = f + 1j * asm(forms.wall_load, basis, W=np.array(w.imag, dtype=float))
        return f
    raise TypeError(f"W must be a number, a function W(x, y) or a DOF vector (m), got "
                    f"{type(W).__name__}")


class WallMotion:
    """The wall motion of a finite element gap (a mixin of ``GapFE``): the coupling matrix of
    a displacement basis, the load of a wall displacement W and the pressure, force and
    moments it produces. Works on the gap's ``basis``, mass matrix ``M``, rigid-body load
    vectors and :meth:`solve`."""

    def coupling_matrix(self, basis: skfem.CellBasis | QuadratureValues | None = None
                        ) -> sp.csr_matrix:
        """C = int W v dA (m^2), shape (pressure.N, displacement.N): wall motion to gap.

        Parameters
        ----------
        basis : skfem.CellBasis, optional
            Basis of the wall (plate) displacement W: on the gap mesh (any element, e.g. a
            plate element, whose value is W) or on another mesh covering the gap (then
            integrated at the gap's quadrature points, W evaluated by point probes).
            Default the pressure basis itself (C = M).
            Or the :class:`~skfem_narrowgap.fe.assembly.QuadratureValues` of such a basis
            (:attr:`Plate.quadrature_values
            <skfem_narrowgap.fe.plates.kirchhoff.Plate.quadrature_values>`: what a coupled panel
            passes, without building the plate's full basis).

        Returns
        -------
        scipy.sparse.csr_matrix
            ``C``; the air load on the displacement DOFs is ``C.T @ P`` (N).
        """
        if basis is None:
            return self.M
        if not isinstance(basis, skfem.CellBasis | QuadratureValues):
            raise TypeError(f"basis must be a scikit-fem CellBasis or QuadratureValues, got "
                            f"{type(basis).__name__}")
        key = id(basis)
        if key in self._coupling_cache:
            return self._coupling_cache[key][1]
        C = wall_coupling_matrix(self.basis, basis)
        self._coupling_cache[key] = (basis, C)  # the basis keeps its id
        return C

    def wall_load_vector(self, W, basis: skfem.CellBasis | None = None) -> np.ndarray:
        """``f = int W v dA`` (m^3), frequency-independent; the load is ``omega^2 rho0 f``.

        Parameters
        ----------
        W : float, callable or ndarray
            Wall displacement amplitude, m (positive opens the gap; complex for a phase): a
            number (uniform), a function ``W(x, y)``, or a DOF vector on the pressure basis
            or, with ``basis``, on that displacement basis.
        basis : skfem.CellBasis, optional
            The basis of a DOF vector ``W`` (see :meth:`coupling_matrix`).
        """
        if basis is not None:
            if not isinstance(W, np.ndarray):
                raise TypeError("basis= applies to a DOF vector W (ndarray) only")
            C = self.coupling_matrix(basis)
            return C @ check_dofs("W", W, C.shape[1], "the given displacement basis")
        return wall_load(self.basis, self.M, self.rigid_load_vectors[:, 0], W)

    def load_vector(self, omega: complex, W, basis: skfem.CellBasis | None = None) -> np.ndarray:
        """Right-hand side ``omega^2 rho0 int W v dA`` (N/m) for the wall motion W, see
        :meth:`wall_load_vector`."""
        om = check_omega(omega)
        return om**2 * self.gas.density * self.wall_load_vector(W, basis)

    def pressure(self, omega: complex, W, basis: skfem.CellBasis | None = None) -> GapPressure:
        """Gap pressure for the wall motion W at angular frequency omega.

        Parameters
        ----------
        omega : float or complex
            Angular frequency, rad/s (``exp(i omega t)``).
        W : float, callable or ndarray
            Wall displacement amplitude (m, positive opens the gap), see
            :meth:`wall_load_vector`.
        basis : skfem.CellBasis, optional
            Basis of a DOF vector W.

        Returns
        -------
        GapPressure
            Pressure DOFs (Pa, complex) with ``.force`` (N), ``.loads`` and point values.
        """
        om = check_omega(omega)
        return GapPressure(self.basis, om, self.solve(om, self.load_vector(om, W, basis)),
                           self.rigid_load_vectors)

    def force(self, omega: complex, W, basis: skfem.CellBasis | None = None) -> complex:
        """Air force on the wall in the +W direction, ``int P dA`` (N, complex)."""
        return self.pressure(omega, W, basis).force

    def loads(self, omega: complex, W,
              basis: skfem.CellBasis | None = None) -> tuple[complex, complex, complex]:
        """``(F, M_alpha, M_beta) = (int P, int x P, int y P) dA`` in N, N m, N m.

        ``M_alpha`` is the generalized load of the rotation W = alpha x, ``M_beta`` of
        W = beta y (as :func:`skfem_narrowgap.reference.analytical.rigid_panel_loads`).
        """
        return self.pressure(omega, W, basis).loads
