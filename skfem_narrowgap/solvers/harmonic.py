"""Frequency sweeps of a split-form operator: ``T(omega) x = b(omega)`` at many omega.

Matrices only. One factorization per frequency (the previous one is freed before the next is
made); outputs are linear functionals of the solution (probe matrices), so that a sweep can
keep only what is asked for. Time convention ``exp(i omega t)``, omega in rad/s.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .operator import SplitOperator, SplitVector
from .progress import Progress, ProgressLike
from .threads import solver_threads

__all__ = ["Sweep", "sweep"]


@dataclass
class Sweep:
    """The result of :func:`sweep`.

    Attributes
    ----------
    omega : ndarray
        Angular frequencies, rad/s.
    states : ndarray or None
        Shape (n_f, n): the solutions, or None when not kept.
    outputs : dict of str to ndarray
        Each output's values, shape (n_f, k).
    residual : ndarray
        Relative residual of the scaled system at each frequency
        (:meth:`SplitOperator.residual_norm`), or NaN when not checked.
    seconds : float
        Wall time, s.
    error_estimate : ndarray or None
        Estimated relative error of the outputs (of the state when there are none) at each
        frequency: a reduced model's estimate (:mod:`skfem_narrowgap.solvers.rom`), or the
        scaled residual of a direct solve; None when not computed.
    factorizations : int
        Sparse LU factorizations made.
    direct : ndarray
        Indices of the frequencies solved directly (all of them for :func:`sweep`).
    basis_size : int
        Size of the reduced basis (0 for a direct sweep).
    roundoff : ndarray or None
        Per frequency, eps times a condition estimate of the factorized operator: the
        round-off level below which no solve of this operator in double precision can be
        trusted (reduced sweep; None for a direct one).
    """

    omega: np.ndarray
    states: np.ndarray | None
    outputs: dict[str, np.ndarray]
    residual: np.ndarray
    seconds: float
    error_estimate: np.ndarray | None = None
    factorizations: int = 0
    direct: np.ndarray | None = None
    basis_size: int = 0
    roundoff: np.ndarray | None = None


def sweep(operator: SplitOperator, omega, rhs: SplitVector | np.ndarray, *,
          outputs: Mapping[str, sp.spmatrix] | None = None, keep_states: bool = True,
          check_residual: bool = False, progress: ProgressLike = None,
          label: str = "frequency sweep") -> Sweep:
    """Solve ``T(omega_i) x_i = b(omega_i)`` for every ``omega_i``, directly.

    Parameters
    ----------
    operator : SplitOperator
        ``T(omega)``.
    omega : array_like
        Angular frequencies, rad/s (1-D).
    rhs : SplitVector or ndarray
        ``b(omega)``, or one fixed vector (n,) or (n, k).
    outputs : mapping of str to sparse matrix, optional
        Linear outputs ``y = L x`` (L of shape (k, n)), e.g. probes composed with
        :meth:`DofMap.restriction`.
    keep_states : bool
        Keep every solution (memory n_f x n complex).
    check_residual : bool
        Compute the relative residual at every frequency (one extra matrix-vector product).
    progress : None, bool or callable
        ``progress(i, n, f_hz)`` after each frequency, or True:
        :class:`~skfem_narrowgap.solvers.progress.Progress`; the value shown is the
        frequency in Hz.
    label : str
        The label of the progress lines.

    Returns
    -------
    Sweep
    """
    with solver_threads():
        om = np.atleast_1d(np.asarray(omega))
        if om.ndim != 1 or om.size == 0:
            raise ValueError(f"omega must be a non-empty 1-D array (rad/s), got shape {om.shape}")
        b_of = rhs if isinstance(rhs, SplitVector) else SplitVector.fixed(np.asarray(rhs))
        outputs = dict(outputs or {})
        report = Progress(progress, label, total=om.size, unit="Hz")
        t0 = time.perf_counter()
        states = None
        ys: dict[str, list[np.ndarray]] = {k: [] for k in outputs}
        res = np.full(om.size, np.nan)
        for i, w in enumerate(om):
            b = b_of(w)
            lu = operator.factorize(w)  # the previous one was freed after its solve
            x = lu.solve(b)
            del lu
            if keep_states:
                if states is None:
                    states = np.zeros((om.size, *x.shape), dtype=complex)
                states[i] = x
            for k, L in outputs.items():
                ys[k].append(np.asarray(L @ x))
            if check_residual:
                res[i] = operator.residual_norm(w, x, b)
            report(i + 1, om.size, float(abs(w)) / (2 * np.pi))
        report.close()
        out = {k: np.array(v) for k, v in ys.items()}
        return Sweep(om, states, out, res, time.perf_counter() - t0,
                     error_estimate=res if check_residual else None, factorizations=om.size,
                     direct=np.arange(om.size))
