"""The linear algebra every solver shares: one scaled sparse LU, omega checks, derivatives.

Matrices only: nothing here knows a gas, a mesh or a plate.

Why one factorization for everything
------------------------------------
The operators of this package (the gap matrix, the coupled plate-gap operator, a plate's
``K - sigma M``) are symmetric or complex symmetric, with unknowns of very different scales
(plate deflections in m, slopes in rad, pressures in Pa). :class:`ScaledLU` equilibrates them
symmetrically, ``D A D`` with ``D = |diag A|^(-1/2)``, and factors the result with SuperLU
using the minimum-degree ordering of ``A + A^T`` (:data:`PERMC_SPEC`) and preferred diagonal
pivots (:data:`PIVOT_THRESHOLD`, ``SymmetricMode``). Scaled, that ordering keeps the diagonal
pivots and a fill close to a symmetric factorization: on the 64 x 64 flexible panel it factors
2.8-3x faster than COLAMD on the same scaled matrix; unscaled, the same ordering is over 30x
slower than COLAMD, so the scaling is what makes it work (``benchmarks/sweep_speed.py``).
Earlier versions used three set-ups with thresholds 0.01 (gap, unscaled) and 0.1 (coupled,
plate); on the scaled matrix one threshold, 0.01, serves all three.

The same scaled matrix can be factored by Intel MKL PARDISO instead
(:mod:`skfem_narrowgap.solvers.pardiso`, an optional extra): ``NARROWGAP_LU=pardiso`` in the
environment or :func:`set_lu_backend`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from .pardiso import PardisoFactor, backend_from_environment, pardiso_available

__all__ = ["PERMC_SPEC", "PIVOT_THRESHOLD", "ScaledLU", "check_omega", "derivative",
           "set_lu_backend", "lu_backend"]

_BACKEND = {"name": backend_from_environment()}


def set_lu_backend(name: str) -> None:
    """The factorization of every :class:`ScaledLU` made from now on: ``"superlu"`` (SciPy,
    the default) or ``"pardiso"`` (Intel MKL PARDISO, :mod:`~skfem_narrowgap.solvers.pardiso`;
    ``pip install "skfem-narrowgap[pardiso]"``)."""
    if name not in ("superlu", "pardiso"):
        raise ValueError(f"name must be 'superlu' or 'pardiso', got {name!r}")
    if name == "pardiso" and not pardiso_available():  # now, not at the first factorization
        raise ImportError("MKL PARDISO needs the mkl runtime: pip install "
                          "'skfem-narrowgap[pardiso]' (the mkl wheel)")
    _BACKEND["name"] = name


def lu_backend() -> str:
    """The factorization :class:`ScaledLU` uses: ``"superlu"`` or ``"pardiso"``."""
    return _BACKEND["name"]

#: SuperLU column ordering: minimum degree on ``A + A^T`` (module docstring).
PERMC_SPEC = "MMD_AT_PLUS_A"
#: SuperLU diagonal pivot threshold (with ``SymmetricMode``): a diagonal pivot is kept unless
#: it is 100x smaller than the largest entry of its column in the scaled matrix. Near a
#: resonance some scaled diagonals fall below a tenth of their column: with 0.1 the stowed
#: wing's factors at 25 frequencies of 20-2000 Hz had up to 2.7x the fill of the symmetric
#: ordering (mean 1.13x), with 0.01 never more, and the residuals of the solves stayed at
#: 4e-13 -- 6e-13 (``tests/solvers/test_linalg.py`` checks both).
PIVOT_THRESHOLD = 0.01


class ScaledLU:
    """Sparse LU of the symmetrically scaled ``D A D`` (module docstring), solving ``A x = b``.

    Parameters
    ----------
    A : scipy.sparse matrix
        Square, real or complex, with a nonzero diagonal (a zero diagonal entry is scaled as
        if it were 1e-14 of the largest).

    Attributes
    ----------
    d : ndarray
        The scaling ``|diag A|^(-1/2)``.
    lu : scipy.sparse.linalg.SuperLU or PardisoFactor
        The factorization of ``D A D`` (:func:`lu_backend`).
    """

    def __init__(self, A: sp.spmatrix) -> None:
        A = sp.csc_matrix(A)
        if A.shape[0] != A.shape[1]:
            raise ValueError(f"A must be square, got shape {A.shape}")
        diag = np.abs(A.diagonal())
        diag = np.maximum(diag, 1e-300 + 1e-14 * (diag.max() if diag.size else 0.0))
        self.d = 1.0 / np.sqrt(diag)
        cols = np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))
        scaled = sp.csc_matrix((A.data * (self.d[A.indices] * self.d[cols]), A.indices,
                                A.indptr), shape=A.shape)
        if _BACKEND["name"] == "pardiso":
            self.lu = PardisoFactor(scaled)
        else:
            self.lu = splu(scaled, permc_spec=PERMC_SPEC, diag_pivot_thresh=PIVOT_THRESHOLD,
                           options={"SymmetricMode": True})
        self.dtype = np.result_type(A.dtype, np.float64)

    @property
    def shape(self) -> tuple[int, int]:
        """Shape of A."""
        return self.lu.shape

    @property
    def fill(self) -> int:
        """Nonzeros of the factors L and U."""
        if isinstance(self.lu, PardisoFactor):
            return self.lu.fill
        return int(self.lu.L.nnz + self.lu.U.nnz)

    def solve(self, b: np.ndarray, trans: str = "N") -> np.ndarray:
        """x with ``A x = b`` (``trans="T"``: ``A^T x = b``); b of shape (n,) or (n, k)."""
        b = np.asarray(b)
        d = self.d if b.ndim == 1 else self.d[:, None]
        if np.iscomplexobj(b) and not np.issubdtype(self.dtype, np.complexfloating):
            # a real factorization solves the real and imaginary parts separately
            return d * (self.lu.solve(np.ascontiguousarray(d * b.real), trans=trans)
                        + 1j * self.lu.solve(np.ascontiguousarray(d * b.imag), trans=trans))
        return d * self.lu.solve(np.ascontiguousarray(d * b, dtype=self.dtype), trans=trans)


def check_omega(omega, name: str = "omega") -> complex:
    """One angular frequency (rad/s) as a complex number: finite, nonzero, and > 0 when real.

    Complex values (``exp(i omega t)``: Im > 0 decays) are accepted for eigenvalue searches.

    Raises
    ------
    TypeError
        Not one real or complex number (an array, a string, a bool).
    ValueError
        NaN, infinite, zero, or real and negative.
    """
    arr = np.asarray(omega) if not isinstance(omega, str | bytes) else np.asarray(None)
    if isinstance(omega, bool) or arr.ndim != 0 or not np.issubdtype(arr.dtype, np.number):
        raise TypeError(f"{name} must be one angular frequency (rad/s, a real or complex "
                        f"scalar), got {omega!r}; loop over frequencies: the matrices are "
                        "assembled once")
    om = complex(arr)
    if not (np.isfinite(om.real) and np.isfinite(om.imag)) or om == 0:
        raise ValueError(f"{name} must be finite and nonzero (rad/s), got {omega!r}")
    if om.imag == 0 and om.real < 0:
        raise ValueError(f"{name} must be > 0 rad/s when real (complex values are accepted "
                         f"for eigenvalue searches), got {omega!r}")
    return om


#: The offsets (in steps h) of the five-point central difference, without the centre.
STENCIL = (-2.0, -1.0, 1.0, 2.0)


def stencil_step(om: complex) -> float:
    """The step ``h = 1e-3 |omega|`` of :func:`derivative` (rad/s)."""
    return 1e-3 * abs(om)


def stencil_slope(values, h: float):
    """The five-point central difference from the values at ``om + k h``, k in
    :data:`STENCIL` (numbers, arrays or sparse matrices)."""
    return (values[0] - 8 * values[1] + 8 * values[2] - values[3]) / (12 * h)


def derivative(f: Callable[[complex], complex], om: complex) -> complex:
    """``f'(omega)`` of an analytic scalar function by the five-point central difference,
    step ``1e-3 |omega|`` (truncation error about ``1e-12 |f^(5)| |omega|^4 / 30``)."""
    h = stencil_step(om)
    return stencil_slope([f(om + k * h) for k in STENCIL], h)
