"""The error estimate of a reduced basis' solutions (matrices only): step 4 of
:mod:`~skfem_narrowgap.solvers.rom`, in blocks of frequencies of bounded memory, and its
update after the basis grew. ``exp(i omega t)``, omega in rad/s.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from .reduced_basis import ReducedBasis

__all__ = ["estimate", "re_estimate", "BLOCK_BYTES"]

#: Bytes of one stack of reduced matrices (n_f x r x r complex) in an estimate.
BLOCK_BYTES = 64 * 2**20


def estimate(basis: ReducedBasis, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The reduced solutions (r x n_f) and the error estimate of
    :mod:`~skfem_narrowgap.solvers.rom` (step 4), in blocks of frequencies whose reduced
    matrices take at most :data:`BLOCK_BYTES` (the memory of a sweep does not grow with its
    frequencies).
    """
    step = max(1, BLOCK_BYTES // (16 * max(basis.size, 1) ** 2))
    Rq = basis.residual_factor(omega.size)
    if omega.size <= step:
        return _estimate(basis, omega, Rq)
    parts = [_estimate(basis, omega[i: i + step], Rq) for i in range(0, omega.size, step)]
    return np.hstack([z for z, _ in parts]), np.concatenate([e for _, e in parts])


def _estimate(basis: ReducedBasis, omega: np.ndarray, Rq: np.ndarray | None
              ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`estimate` for one block of frequencies (``Rq``: the residual factor, or None).

    With outputs (the basis' ``duals``), the dual-weighted residual: for output i, with the
    reduced dual solution ``q_i = V w_i`` (``A_r^T w_i = V^T l~_i``; T symmetric and the
    reduced model ``V^T A V``, so that ``q_i^T r~ = 0`` up to round-off),
    ``l~_i^T e~ = -q_i^T r~ - (q - q_i)^T r~``, hence
    ``|error| <= |q_i^T r~| + |A~^-1| |r~_dual,i| |r~|``, with ``|A~^-1|`` estimated by
    ``|A_r^-1|``; relative to the largest ``|y|``. Without outputs,
    ``|A_r^-1| |r~| / |x~|``.
    """
    Z, f, g, M, lu, inv_norm, rhs = basis.solve(omega)
    nj, nd = len(basis.b), basis.duals.shape[1]
    res = basis.residual_norms(Rq, Z, f, np.hstack([-g, np.zeros((omega.size, nd))]))
    if nd == 0:
        return Z, inv_norm * res / np.maximum(np.linalg.norm(Z, axis=0), 1e-300)
    ls = basis.duals.astype(complex)
    VtL = basis.V.T @ ls  # (r, k)
    y = VtL.T @ Z  # (k, n_f): l~^T V z
    scale = np.maximum(np.abs(y).max(axis=0), 1e-300)
    worst = np.zeros(omega.size)
    # V^T r~ = V^T A V z - V^T b: zero with the V^T projection, but for round-off
    reduced_residual = np.matmul(M, Z.T[:, :, None])[:, :, 0].T - rhs.T
    # the reduced dual solutions of every output at once: A_r^-T V^T l~
    W_all = scipy.linalg.lu_solve(lu, np.broadcast_to(VtL, (omega.size, *VtL.shape)), trans=1,
                                  check_finite=False)
    for i in range(nd):
        Wd = W_all[:, :, i].T
        tail = np.zeros((omega.size, nj + nd), dtype=complex)
        tail[:, nj + i] = -1.0
        res_d = basis.residual_norms(Rq, Wd, f, tail)
        dwr = np.abs(np.einsum("rf,rf->f", Wd, reduced_residual))  # q_i^T r~
        worst = np.maximum(worst, dwr + inv_norm * res_d * res)
    return Z, worst / scale


def re_estimate(basis: ReducedBasis, om: np.ndarray, Z: np.ndarray | None, est: np.ndarray,
                 tol: float) -> tuple[np.ndarray, np.ndarray]:
    """The reduced solutions and estimates after the basis grew: only the frequencies whose
    estimate was above ``tol`` are solved again. The others keep their solutions, whose
    estimate is already below the tolerance: the basis grows by appending columns, so a
    solution on the smaller basis is the same vector on the larger one, its coefficients
    padded with zeros. (Re-estimating every frequency at every pass cost most of a wide
    band's time: the stowed wing's 1 200 frequencies, ``n_f r^3`` a pass.)"""
    if Z is None:
        return estimate(basis, om)
    Z = np.vstack([Z, np.zeros((basis.size - Z.shape[0], Z.shape[1]), dtype=Z.dtype)])
    est = est.copy()
    again = np.flatnonzero(est > tol)
    if again.size:
        Z[:, again], est[again] = estimate(basis, om[again])
    return Z, est
