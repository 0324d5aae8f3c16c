"""Natural frequencies and mass-normalised modes of plates in vacuum (shift-invert Lanczos on
one scaled sparse LU). SI units: stiffness N/m, mass kg, frequencies Hz, eigenvalues
(rad/s)^2.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp
from scipy.linalg import eigh
from scipy.sparse.linalg import LinearOperator, eigsh

from ...solvers.linalg import ScaledLU
from ...solvers.threads import solver_threads

if TYPE_CHECKING:
    from .kirchhoff import Plate

__all__ = ["vacuum_modes", "free_vacuum_modes", "DENSE_LIMIT"]

#: Free DOFs up to which :func:`vacuum_modes` solves densely (a rigid body: all its modes)
DENSE_LIMIT = 8


def _shift_invert(K: sp.spmatrix, M: sp.spmatrix, sigma: float) -> LinearOperator:
    """``(K - sigma M)^-1`` for shift-invert Lanczos, by the package's one scaled sparse LU
    (:class:`~skfem_narrowgap.solvers.linalg.ScaledLU`: the BFS DOFs w, slopes and twist
    differ by orders of magnitude; scaled, the minimum-degree ordering has about a third of
    the fill of SciPy's default and is several times faster for large plates)."""
    lu = ScaledLU((K - sigma * M).tocsc())
    return LinearOperator(K.shape, matvec=lambda b: lu.solve(np.ravel(b)), dtype=float)


def free_vacuum_modes(Kf: sp.spmatrix, Mf: sp.spmatrix, n_modes: int,
                      sigma: float = -1.0) -> tuple[np.ndarray, np.ndarray]:
    """The ``n_modes`` lowest eigenpairs of ``Kf phi = lam Mf phi``, the stiffness (N/m) and
    mass (kg) matrices of a plate on its free DOFs, by shift-invert Lanczos at ``sigma``
    ((rad/s)^2, < 0) on one scaled sparse LU (:func:`vacuum_modes`).

    Returns
    -------
    lam : ndarray
        Shape (n_modes,): omega^2, (rad/s)^2, ascending.
    phi : ndarray
        Shape (free DOFs, n_modes), ``phi.T @ Mf @ phi = I``.
    """
    # a fixed, generic start vector: the same modes to the last digit in every call and
    # process (ARPACK's own random start differs per call: coupled results then differ by
    # ~1e-12); generic, not ones(), which misses the antisymmetric modes of a symmetric plate
    with solver_threads():
        n = Kf.shape[0]
        if isinstance(n_modes, bool) or not isinstance(n_modes, int | np.integer) \
                or not 1 <= n_modes < n:
            raise ValueError(f"n_modes must be an integer in [1, {n - 1}] (fewer than the free "
                             f"DOFs), got {n_modes!r}")
        if not sigma < 0.0:
            raise ValueError(f"sigma must be < 0 (rad/s)^2, got {sigma!r}")
        v0 = np.random.default_rng(20261211).standard_normal(n)
        lam, vec = eigsh(Kf, k=n_modes, M=Mf, sigma=sigma, which="LM", v0=v0,
                         OPinv=_shift_invert(Kf, Mf, sigma))
        order = np.argsort(lam)
        lam, vec = lam[order], vec[:, order]
        vec /= np.sqrt(np.einsum("ij,ij->j", vec, Mf @ vec))
        return lam, vec


def vacuum_modes(plate: Plate, bcs, n_modes: int, sigma: float = -1.0):
    """Natural frequencies and mass-normalised mode shapes of the plate in vacuum.

    Solves :math:`K \\phi = \\omega^2 M \\phi` on the free DOFs by shift-invert Lanczos.

    Parameters
    ----------
    plate : Plate or Structure
        The plate (its point masses and springs included), or any structure of the contract
        (:class:`~skfem_narrowgap.structures.contract.Structure`).
    bcs : dict or array_like of int or None
        Supports for its ``dofs_for``, or DOF indices to eliminate.
    n_modes : int
        Number of lowest modes.
    sigma : float, optional
        Shift in (rad/s)^2; negative, so that the nearest eigenvalues are the lowest ones
        and ``K - sigma M`` is non-singular for unsupported plates.

    Returns
    -------
    frequencies : numpy.ndarray
        Natural frequencies in Hz, ascending (rigid-body modes give ~0).
    modes : numpy.ndarray
        Shape (ndofs, n_modes); columns satisfy ``phi.T @ M @ phi = I`` (1/sqrt(kg)), zero
        on eliminated DOFs.
    """
    with solver_threads():
        if isinstance(n_modes, bool) or not isinstance(n_modes, int | np.integer) or n_modes < 1:
            raise ValueError(f"n_modes must be an integer >= 1, got {n_modes!r}")
        if not sigma < 0.0:
            raise ValueError(f"sigma must be < 0 (rad/s)^2, got {sigma!r}")
        fixed = plate.dofs_for(bcs) if isinstance(bcs, dict) else np.asarray(
            [] if bcs is None else bcs, dtype=int)
        free = np.setdiff1d(np.arange(plate.ndofs), fixed)
        K, M = plate.stiffness(), plate.mass()
        Kf, Mf = K[free][:, free], M[free][:, free]
        if len(free) <= DENSE_LIMIT:  # a structure of a few DOFs (a rigid body): all its modes
            if n_modes > len(free):
                raise ValueError(f"n_modes must be <= the number of free DOFs ({len(free)}), "
                                 f"got {n_modes}")
            lam, vec = eigh(Kf.toarray(), Mf.toarray(), subset_by_index=[0, n_modes - 1])
        elif n_modes >= len(free):
            raise ValueError(f"n_modes must be < the number of free DOFs ({len(free)}), "
                             f"got {n_modes}")
        else:
            lam, vec = free_vacuum_modes(Kf, Mf, n_modes, sigma)
        modes = np.zeros((plate.ndofs, n_modes))
        modes[free] = vec
        return np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi), modes
