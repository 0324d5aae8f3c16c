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

from .._checks import as_number_array, check_positive, check_size
from .operator import SplitOperator, SplitVector
from .progress import Progress, ProgressLike
from .threads import solver_threads

__all__ = ["Sweep", "sweep", "check_frequencies", "check_tolerance", "FREQUENCY_RANGE_HZ"]

#: The frequencies (Hz) a sweep takes: within them omega^2 and 1 / omega^2 are normal floats
#: (the gap's coefficients divide by omega^2); outside, they underflow or overflow.
FREQUENCY_RANGE_HZ = (1e-50, 1e50)


def check_frequencies(name: str, frequency_hz) -> np.ndarray:
    """The frequencies of a sweep (Hz) as a 1-D float array, checked: numbers (``TypeError``
    for ``"5"``), a non-empty 1-D array, each real and in :data:`FREQUENCY_RANGE_HZ`, and no
    more than :func:`~skfem_narrowgap._checks.max_size` of them (``ValueError`` naming
    ``name``, the value and the valid range)."""
    f = np.atleast_1d(as_number_array(name, frequency_hz))
    if f.ndim != 1 or f.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-D array (Hz), got shape {f.shape}")
    check_size(name, f.size, "frequencies")
    f = np.asarray(check_positive(name, f, "Hz"), dtype=float)
    lo, hi = FREQUENCY_RANGE_HZ
    bad = np.flatnonzero((f < lo) | (f > hi))
    if bad.size:
        j = int(bad[0])
        at = name if f.size == 1 else f"{name}[{j}]"
        raise ValueError(f"{at} = {float(f[j])!r} Hz is not valid: valid range [{lo:g}, {hi:g}] Hz "
                         f"(outside it omega^2 underflows or overflows in the gap's "
                         f"coefficients)")
    return f


def check_tolerance(name: str, tol, high: float = 1e-2) -> float:
    """A relative tolerance in (0, ``high``], checked whatever method later uses it."""
    text = f"{name} must be a number in (0, {high:g}] (relative), got {tol!r}"
    if isinstance(tol, bool) or not isinstance(tol, int | float | np.floating | np.integer):
        raise TypeError(text)
    if not (np.isfinite(tol) and 0 < tol <= high):
        raise ValueError(text)
    return float(tol)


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
        check_size("omega", om.size, "frequencies")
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
