"""The gap pressure at one frequency, with its loads on the wall and its values at points.

SI units, time dependence ``exp(i omega t)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import skfem

from .probes import probes

if TYPE_CHECKING:
    from .gap import GapFE

__all__ = ["GapPressure"]


@dataclass(frozen=True, eq=False)
class GapPressure:
    """The gap pressure at one frequency: DOFs (Pa) on ``gap.basis``, and its loads."""

    gap: GapFE
    omega: complex
    dofs: np.ndarray

    @property
    def basis(self) -> skfem.CellBasis:
        """The pressure basis."""
        return self.gap.basis

    @property
    def force(self) -> complex:
        """Air force on the wall in the +W direction, ``F = int P dA``, N."""
        return complex(self.gap.rigid_load_vectors[:, 0] @ self.dofs)

    @property
    def loads(self) -> tuple[complex, complex, complex]:
        """``(F, M_alpha, M_beta) = (int P, int x P, int y P) dA``: N, N m, N m."""
        f, ma, mb = self.gap.rigid_load_vectors.T @ self.dofs
        return complex(f), complex(ma), complex(mb)

    def __call__(self, x, y) -> np.ndarray:
        """Pressure (Pa, complex) at the points ``(x, y)`` (m, arrays of one shape)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        pts = np.vstack([x.ravel(), y.ravel()])
        return (probes(self.basis, pts) @ self.dofs).reshape(x.shape)
