"""The gap pressure at one frequency, with its loads on the wall and its values at points.

SI units, time dependence ``exp(i omega t)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import skfem

from ..meshes.interpolation import probes

__all__ = ["GapPressure"]


@dataclass(frozen=True, eq=False)
class GapPressure:
    """The gap pressure at one frequency, and its loads.

    Attributes
    ----------
    basis : skfem.CellBasis
        The pressure basis of the gap.
    omega : complex
        Angular frequency, rad/s.
    dofs : ndarray of complex
        Pressure DOFs on ``basis``, Pa.
    rigid_load_vectors : ndarray, shape (basis.N, 3)
        ``int (1, x, y) v dA`` (m^2, m^3): the weights of the force and the two moments.
    """

    basis: skfem.CellBasis
    omega: complex
    dofs: np.ndarray
    rigid_load_vectors: np.ndarray

    @property
    def force(self) -> complex:
        """Air force on the wall in the +W direction, ``F = int P dA``, N."""
        return complex(self.rigid_load_vectors[:, 0] @ self.dofs)

    @property
    def loads(self) -> tuple[complex, complex, complex]:
        """``(F, M_alpha, M_beta) = (int P, int x P, int y P) dA``: N, N m, N m."""
        f, ma, mb = self.rigid_load_vectors.T @ self.dofs
        return complex(f), complex(ma), complex(mb)

    def __call__(self, x, y) -> np.ndarray:
        """Pressure (Pa, complex) at the points ``(x, y)`` (m, arrays of one shape)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        pts = np.vstack([x.ravel(), y.ravel()])
        return (probes(self.basis, pts) @ self.dofs).reshape(x.shape)
