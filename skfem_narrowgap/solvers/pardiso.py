"""An optional factorization backend: Intel MKL PARDISO through ``ctypes`` (matrices only).

``pip install "skfem-narrowgap[pardiso]"`` installs the ``mkl`` wheel (its ``libmkl_rt``);
nothing else changes. Select it for the whole process with the environment variable
``NARROWGAP_LU=pardiso`` (read when :mod:`skfem_narrowgap.solvers.linalg` is imported) or
:func:`~skfem_narrowgap.solvers.linalg.set_lu_backend`. Every
:class:`~skfem_narrowgap.solvers.linalg.ScaledLU` then factors its symmetrically scaled
matrix with PARDISO instead of SuperLU: complex symmetric matrices (the coupled operator) as
``mtype = 6`` and real symmetric ones (a plate's ``K - sigma M``, the gap) as
``mtype = -2`` (symmetric to :data:`SYMMETRY_TOL`), from the upper triangle of their
symmetric part, with METIS nested-dissection ordering, symmetric weighted
matching and scaling, and pivot perturbation 1e-13 with up to two steps of iterative
refinement per solve when a pivot was perturbed (Intel recommends 1e-8 for symmetric
indefinite matrices; that perturbs the small pivots of T(omega) at a converged eigenvalue,
and inverse iteration then stalls at a residual of 1e-10; without a perturbed pivot the
factors are exact and a solve is one);
unsymmetric matrices as ``mtype = 13`` / ``11``. pypardiso, the usual Python wrapper, is
real-only, hence this module.

On the 128 x 128 flexible panel (82 177 unknowns, one thread) PARDISO factors the coupled
operator 1.8x faster than SuperLU with 55 % of its fill (``benchmarks/fast_solvers.py``).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from .threads import refresh_libraries

__all__ = ["PardisoFactor", "pardiso_available", "PardisoError", "SYMMETRY_TOL",
           "backend_from_environment"]

_LIB = None


class PardisoError(RuntimeError):
    """PARDISO reported an error (its code and meaning in the message)."""


_ERRORS = {-1: "input inconsistent", -2: "not enough memory", -3: "reordering problem",
           -4: "zero pivot, numerical factorization or iterative refinement problem",
           -5: "unclassified (internal) error", -6: "reordering failed",
           -7: "diagonal matrix is singular", -8: "32-bit integer overflow",
           -9: "not enough memory for OOC", -10: "error opening OOC files",
           -11: "read/write error with OOC files", -12: "pardiso_64 called from 32-bit library"}


def _library():
    """``libmkl_rt`` from the environment's ``lib`` (the ``mkl`` wheel) or the system."""
    global _LIB
    if _LIB is None:
        candidates = sorted(Path(sys.prefix, "lib").glob("libmkl_rt.so*")) + sorted(
            Path(sys.prefix, "Library", "bin").glob("mkl_rt*.dll"))
        found = ctypes.util.find_library("mkl_rt")
        names = [str(p) for p in candidates] + ([found] if found else [])
        for name in names:
            try:
                lib = ctypes.CDLL(name)
            except OSError:
                continue
            lib.pardiso.restype = None
            _LIB = lib
            refresh_libraries()  # MKL's threads under the solvers' limit too
            break
        else:
            raise ImportError("MKL PARDISO needs the mkl runtime: pip install "
                              "'skfem-narrowgap[pardiso]' (the mkl wheel)")
    return _LIB


def pardiso_available() -> bool:
    """True when the MKL runtime can be loaded."""
    try:
        _library()
    except ImportError:
        return False
    return True


#: Largest ``|A - A^T|`` (relative to the largest ``|A|``) of a matrix factored as symmetric.
SYMMETRY_TOL = 1e-12


def _symmetric_part(A: sp.csr_matrix) -> sp.csr_matrix | None:
    """``(A + A^T) / 2`` when ``A`` is symmetric (not conjugated) to :data:`SYMMETRY_TOL`,
    else None. Assembled symmetric forms are symmetric to round-off only (the sums of a
    form's terms run in another order for (i, j) than for (j, i)): the difference, a backward
    error of that round-off, is what the symmetric factorization leaves out."""
    if A.nnz == 0:
        return A
    asym = abs(A - A.T)
    if asym.nnz and asym.max() > SYMMETRY_TOL * abs(A).max():
        return None
    return sp.csr_matrix((A + A.T) * 0.5)


class PardisoFactor:
    """PARDISO's factorization of the sparse square ``A`` (real or complex), with a
    SuperLU-like ``solve(b, trans)``; freed when the object is.

    Parameters
    ----------
    A : scipy.sparse matrix
        Square, nonzero diagonal (symmetric matrices must store every diagonal entry).
    """

    def __init__(self, A: sp.spmatrix) -> None:
        self._lib = _library()
        A = sp.csr_matrix(A)
        self.shape = A.shape
        self.n = n = A.shape[0]
        complex_ = np.iscomplexobj(A.data)
        self.dtype = np.complex128 if complex_ else np.float64
        S = _symmetric_part(A)
        self.symmetric = S is not None
        if self.symmetric:
            A = sp.triu(S, format="csr")
            self.mtype = 6 if complex_ else -2
        else:
            self.mtype = 13 if complex_ else 11
        A.sort_indices()
        self._a = np.ascontiguousarray(A.data, dtype=self.dtype)
        self._ia = np.ascontiguousarray(A.indptr, dtype=np.int32)
        self._ja = np.ascontiguousarray(A.indices, dtype=np.int32)
        self._pt = np.zeros(64, dtype=np.int64)
        self._iparm = iparm = np.zeros(64, dtype=np.int32)
        iparm[0] = 1  # not the defaults
        iparm[1] = 2  # METIS nested dissection
        iparm[7] = 2  # at most two iterative refinement steps per solve
        iparm[9] = 13  # pivot perturbation 10^-13 (inverse iteration: a near-singular T)
        iparm[10] = 1  # scaling
        iparm[12] = 1  # weighted matching
        iparm[17] = -1  # report the nonzeros of the factors
        iparm[34] = 1  # zero-based indices
        self._perm = np.zeros(n, dtype=np.int32)
        self._alive = False
        dummy = np.zeros(1, dtype=self.dtype)
        self._call(12, dummy, dummy, 1)  # analysis and numerical factorization
        self._alive = True
        #: nonzeros of the factors (PARDISO's count)
        self.fill = int(iparm[17])
        #: pivots PARDISO perturbed (their effect is what the refinement steps remove)
        self.perturbed_pivots = int(iparm[13])
        if self.perturbed_pivots == 0:
            iparm[7] = 0  # the factors are exact: a solve needs no refinement

    def _call(self, phase: int, b: np.ndarray, x: np.ndarray, nrhs: int) -> None:
        def i32(v: int):
            return ctypes.byref(ctypes.c_int32(v))

        err = ctypes.c_int32(0)
        ptr = ctypes.c_void_p
        self._lib.pardiso(self._pt.ctypes.data_as(ptr), i32(1), i32(1), i32(self.mtype),
                          i32(phase), i32(self.n), self._a.ctypes.data_as(ptr),
                          self._ia.ctypes.data_as(ptr), self._ja.ctypes.data_as(ptr),
                          self._perm.ctypes.data_as(ptr), i32(nrhs),
                          self._iparm.ctypes.data_as(ptr), i32(0), b.ctypes.data_as(ptr),
                          x.ctypes.data_as(ptr), ctypes.byref(err))
        if err.value:
            raise PardisoError(f"PARDISO phase {phase}: error {err.value} "
                               f"({_ERRORS.get(err.value, 'unknown')})")

    def solve(self, b: np.ndarray, trans: str = "N") -> np.ndarray:
        """x with ``A x = b`` (``trans="T"``: ``A^T x = b``); b of shape (n,) or (n, k)."""
        if trans not in ("N", "T"):
            raise ValueError(f"trans must be 'N' or 'T', got {trans!r}")
        rhs = np.asfortranarray(b, dtype=self.dtype)
        x = np.zeros_like(rhs, order="F")
        self._iparm[11] = 2 if (trans == "T" and not self.symmetric) else 0
        self._call(33, rhs, x, 1 if rhs.ndim == 1 else rhs.shape[1])
        return x

    def __reduce__(self):
        raise TypeError("cannot pickle or copy a PARDISO factorization (a handle of this "
                        "process's memory): factor again where it is needed")

    def __copy__(self):
        self.__reduce__()

    def __deepcopy__(self, memo):
        self.__reduce__()

    def __del__(self) -> None:
        if getattr(self, "_alive", False):
            dummy = np.zeros(1, dtype=self.dtype)
            try:
                self._call(-1, dummy, dummy, 1)  # release the factors
            except Exception:  # noqa: BLE001 (at interpreter exit the process frees them)
                pass
            self._alive = False


def backend_from_environment() -> str:
    """``"pardiso"`` when ``NARROWGAP_LU=pardiso``, else ``"superlu"``."""
    value = os.environ.get("NARROWGAP_LU", "superlu").strip().lower()
    if value not in ("superlu", "pardiso"):
        raise ValueError(f"NARROWGAP_LU must be 'superlu' or 'pardiso', got {value!r}")
    return value
