"""Linear algebra on matrices only (no physics, no meshes): the split-form operator (the
contract between models and solvers), the scaled sparse LU, frequency sweeps (direct and
reduced) and nonlinear eigenvalue solvers. ``exp(i omega t)``, omega in rad/s."""

from .coefficients import constant, minus_omega_squared
from .harmonic import Sweep, sweep
from .linalg import ScaledLU
from .operator import DofMap, Field, Remainder, SplitOperator, SplitVector, Term
from .rom import reduced_sweep
from .threads import set_blas_threads

__all__ = ["DofMap", "Field", "Remainder", "ScaledLU", "SplitOperator", "SplitVector", "Sweep",
           "Term", "constant", "minus_omega_squared", "reduced_sweep", "set_blas_threads", "sweep"]
