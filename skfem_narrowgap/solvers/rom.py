r"""Frequency sweeps by a reduced model of a split-form operator, with an error estimate per
frequency (matrices only, no physics).

For :math:`T(\omega) x = b(\omega)` with :math:`T = \sum_k f_k(\omega) A_k` and
:math:`b = \sum_j g_j(\omega) b_j` (:class:`~skfem_narrowgap.solvers.operator.SplitOperator`,
:class:`~skfem_narrowgap.solvers.operator.SplitVector`) the solution is sought in a basis
:math:`V` built from a few factorizations:

1. **Scaling.** All work is in the symmetrically scaled coordinates :math:`\tilde x = x / d`,
   :math:`\tilde A_k = D A_k D`, :math:`D = \mathrm{diag}(d) = |\mathrm{diag}\,T(\omega_c)|^{-1/2}`
   at the centre of the band: the plate's deflections, slopes and the gap pressure differ by
   many orders of magnitude, and an unscaled basis loses the small ones (the error then
   stalls near 1e-7).
2. **Moments.** At an expansion frequency :math:`\sigma` one LU of :math:`T(\sigma)` gives the
   Taylor coefficients of :math:`x(\sigma + r t)` in :math:`t` by the recursion
   :math:`x_m = T_0^{-1} (b_m - \sum_{i=1}^{m} T_i x_{m-i})`, with
   :math:`T_i = \sum_k c_{k,i} A_k` and :math:`c_{k,i}` the Taylor coefficients of
   :math:`f_k(\sigma + r t)` (likewise :math:`b_m` from :math:`g_j`), computed by the
   trapezoidal rule on the circle :math:`|t| = 1` (:func:`taylor_coefficients`: exact to
   round-off for functions analytic in a disc a little larger than the circle; the radius
   :math:`r` stays below half the distance from :math:`\sigma` to :math:`\omega = 0`, where
   the gap functions are singular). The moments, orthonormalized (Gram-Schmidt twice), span
   :math:`V`.
3. **Projection.** :math:`\tilde A_r(\omega) = V^H \tilde A(\omega) V`, a small dense system
   per frequency (Galerkin).
4. **Error estimate.** The residual :math:`\tilde r = \tilde A(\omega) V z - \tilde b` is
   computed exactly (the products :math:`\tilde A_k V` are kept), and the error of an output
   :math:`y = \ell^T x` estimated as
   :math:`\eta(\omega) = \|D \ell\| \, \|\tilde A_r(\omega)^{-1}\|_2 \, \|\tilde r\| / |y|`
   (largest over the outputs; for the state, :math:`\|\tilde A_r^{-1}\| \|\tilde r\| /
   \|\tilde x\|`). :math:`\|\tilde A_r^{-1}\|` stands for :math:`\|\tilde A^{-1}\|`, which it
   matches once the basis holds the modes that resonate near :math:`\omega`: an estimate, not
   a bound (its effectivity is tested against direct solves). It is found by power iteration
   with the LU of :math:`\tilde A_r` that gives the solution
   (:func:`~skfem_narrowgap.solvers.reduced_basis.inverse_norm`), the residual norms from
   the kept products (or their QR factor, once it pays).
   The estimate is of the error the reduction adds. The factorizations that build the basis
   (and those of a direct solve alike) carry the round-off of the operator's conditioning,
   reported per frequency as ``roundoff`` = eps times a 1-norm condition estimate of the
   scaled ``T(sigma)`` at the nearest expansion point (Hager-Higham, a few solves): a
   worst-case figure, typically 10-50 times the error a direct solve actually has (64 x 64
   flexible panel: 1e-7 against 3e-9); NaN from a reduced model made with
   ``roundoff=False`` (:class:`~skfem_narrowgap.solvers.reduced_model.ReducedModel`).
5. **Greedy enrichment.** While some frequency's estimate exceeds the tolerance, new
   expansion points are placed at the worst one and the other peaks of the estimate (up to
   :data:`PER_PASS` a pass, at most ``max_points`` in all). After each pass only the
   frequencies still above the tolerance are solved and estimated again where the
   tolerance is on everything returned (the outputs without the states, or the states
   without outputs); the others keep their solutions (the basis grows by appending columns,
   so a solution on a smaller basis is one on the larger). Frequencies still above the
   tolerance at the end are solved directly, and marked so.

Cost: one factorization per expansion point plus a few solves per moment; the frequencies
themselves cost dense r x r factorizations and n x (K r) products. Memory: the K products
``A_k V`` (16 K n r bytes) and blocks of reduced matrices of at most
:data:`~skfem_narrowgap.solvers.rom_estimate.BLOCK_BYTES`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .harmonic import Sweep
from .operator import SplitOperator, SplitVector
from .progress import Progress, ProgressLike
from .reduced_basis import MAX_DUALS, MOMENTS, REFINE_BELOW, ReducedBasis
from .reduced_model import ReducedModel
from .rom_estimate import estimate, re_estimate
from .threads import solver_threads

__all__ = ["reduced_sweep", "reduced_sweeps", "DEFAULT_TOL"]

#: Default relative tolerance on the requested outputs.
DEFAULT_TOL = 1e-8
#: Most expansion points added per pass of the greedy enrichment.
PER_PASS = 4
#: Unit round-off of double precision.
EPS = float(np.finfo(float).eps)


def _radius(sigma: float, omega: np.ndarray) -> float:
    """Expansion radius: the band's half-width, at most half the distance to omega = 0."""
    span = 0.5 * float(omega.max() - omega.min()) if omega.size > 1 else 0.25 * sigma
    return max(min(0.5 * sigma, span), 1e-3 * sigma)


def _new_points(om: np.ndarray, est: np.ndarray, tol: float, basis: ReducedBasis,
                room: int) -> list[float]:
    """The next expansion points of the greedy enrichment: the frequency of the largest
    estimate and those of the other peaks of the estimate above ``tol`` (local maxima over
    the sorted frequencies, each a resonance the basis misses), none at an existing point.
    :data:`PER_PASS` points (at most ``room``) while more than that many peaks are above the
    tolerance, else the worst alone. Several points a pass where many resonances are
    missing: every pass re-estimates the frequencies above the tolerance (``n_f r^3``),
    which over a wide band cost more than the factorizations (the stowed wing); one a pass
    where few are, as a point may serve its neighbours' peaks too (a 4-mode band of the
    64 x 64 panel: 3 factorizations, against 5 with 4 a pass)."""
    order = np.argsort(om)
    e = est[order]
    peak = np.ones(e.size, dtype=bool)
    peak[1:] &= e[1:] >= e[:-1]
    peak[:-1] &= e[:-1] >= e[1:]
    candidates = order[peak & (e > tol)]
    candidates = candidates[np.argsort(-est[candidates])]
    if int(np.argmax(est)) not in candidates:
        candidates = np.concatenate([[int(np.argmax(est))], candidates])
    have = [p.sigma.real for p in basis.points]
    chosen: list[float] = []
    for i in candidates[: min(PER_PASS if candidates.size > PER_PASS else 1, room)]:
        if all(abs(s - om[i]) > 1e-12 * om[i] for s in have):
            chosen.append(float(om[i]))
    return chosen


def _solve_directly(operator: SplitOperator, om: np.ndarray, b_of: SplitVector,
                    indices: np.ndarray, est: np.ndarray) -> dict[int, np.ndarray]:
    """Solve the frequencies ``indices`` directly: ``{index: solution}``; their estimate
    becomes the scaled residual of the direct solve."""
    out = {}
    for i in indices:
        lu = operator.factorize(om[i])
        bi = b_of(om[i])
        x = lu.solve(bi)
        del lu  # freed before the next factorization
        est[i] = operator.residual_norm(om[i], x, bi)
        out[int(i)] = x
    return out


def _new_basis(operator: SplitOperator, om: np.ndarray, b_of: SplitVector,
               L: sp.spmatrix | None) -> ReducedBasis:
    """An empty basis scaled at the centre of the band, with the outputs as duals."""
    centre = float(np.sqrt(om.min() * om.max()))
    diag = np.abs(operator.matrix(centre).diagonal())
    d = 1.0 / np.sqrt(np.maximum(diag, 1e-300 + 1e-14 * diag.max()))
    duals = None
    if L is not None and operator.symmetric and L.shape[0] <= MAX_DUALS:
        duals = (L @ sp.diags(d)).toarray().T  # columns l~_i = D l_i
    return ReducedBasis(operator, b_of, d, duals)


@dataclass
class _Band:
    """One right-hand side's part of a band's sweep: states (n x n_f, or None when they are
    not kept), outputs (rows of L x n_f, or None without outputs), estimates, round-off, the
    frequencies solved directly (indices into the band), expansion points added to its
    basis, the basis size."""

    X: np.ndarray | None
    Y: np.ndarray | None
    estimate: np.ndarray
    roundoff: np.ndarray
    direct: np.ndarray
    added: int
    basis_size: int


@dataclass(eq=False)
class _Problem:
    """One right-hand side in a band's greedy enrichment: its model and basis, the reduced
    solutions (None until estimated) and estimates, and whether no better point is left."""

    rhs: SplitVector
    holder: ReducedModel
    basis: ReducedBasis
    Z: np.ndarray | None
    est: np.ndarray
    added: int = 0
    stuck: bool = False


def _start(operator: SplitOperator, om: np.ndarray, b_of: SplitVector, L: sp.spmatrix | None,
           holder: ReducedModel, tol: float, max_points: int) -> _Problem:
    """A right-hand side's problem on its kept basis (estimated at ``om``) or a new one."""
    def make() -> ReducedBasis:
        return _new_basis(operator, om, b_of, L)

    basis = holder.basis_for(operator, b_of, L, make)
    if basis.points:  # a kept basis: new points only where these frequencies need them
        Z, est = estimate(basis, om)
        if np.max(est) <= tol or len(basis.points) < max_points:
            return _Problem(b_of, holder, basis, Z, est)
        # full, and not enough here: a new basis for these frequencies (a kept basis
        # growing past max_points would make every later estimate dearer, O(r^3))
        basis = holder.restart(make)
    return _Problem(b_of, holder, basis, None, np.array([np.inf]))


def _sweep_band(operator: SplitOperator, om: np.ndarray, rhs: list[SplitVector],
                L: sp.spmatrix | None, holders: list[ReducedModel], tol: float,
                max_points: int, moments: int, keep_states: bool, report: Progress
                ) -> tuple[list[_Band], int]:
    """:func:`reduced_sweeps` on one band of frequencies: a basis per right-hand side
    (``holders``), their expansion points shared. Each pass takes the new points of the
    right-hand side whose estimate is worst (:func:`_new_points`); one factorization per
    point adds its moments to every basis still above the tolerance. Returns the bands and
    the factorizations."""
    problems = [_start(operator, om, b, L, h, tol, max_points)
                for b, h in zip(rhs, holders, strict=True)]
    # the tolerance is on what the sweep returns: the outputs alone (states not kept), or
    # the states (no outputs); states kept beside outputs are all solved on the final basis
    freeze = not keep_states or L is None  # converged frequencies keep their solutions
    refine = tol < REFINE_BELOW
    conditioning = any(h.roundoff for h in holders)
    centre = float(om[np.argmin(np.abs(om - np.sqrt(om.min() * om.max())))])
    factorizations = 0
    while True:
        pending = [p for p in problems if not p.stuck and np.max(p.est) > tol
                   and len(p.basis.points) < max_points]
        if not pending:
            break
        targets = [p for p in pending if not p.basis.points]
        if targets:
            sigmas = [centre]
        else:
            worst = max(pending, key=lambda p: float(np.max(p.est)))
            sigmas = _new_points(om, worst.est, tol, worst.basis,
                                 max_points - len(worst.basis.points))
            if not sigmas:
                worst.stuck = True  # no better point to add: its rest is solved directly
                continue
            targets = pending
        for sigma in sigmas:
            report.note(f"expansion point {factorizations + 1} at "
                        f"{sigma / (2 * math.pi):.4g} Hz")
            wanting = [p for p in targets if len(p.basis.points) < max_points and not any(
                abs(q.sigma.real - sigma) <= 1e-12 * sigma for q in p.basis.points)]
            while wanting:  # the bases of one scaling share a factorization (all, as a rule)
                group = [p for p in wanting if p.basis.shares_expansions(wanting[0].basis)]
                shared = group[0].basis.expansion(sigma, _radius(sigma, om), moments,
                                                  conditioning=conditioning)
                factorizations += 1
                ReducedBasis.add_moments_of([p.basis for p in group], shared, refine)
                for p in group:
                    p.added += 1
                wanting = [p for p in wanting if p not in group]
                del shared  # the factorization freed before the next
            report(factorizations, None, sigma / (2 * math.pi))
        for p in targets:
            p.Z, p.est = re_estimate(p.basis, om, p.Z if freeze else None, p.est, tol)
    bands = []
    for p in problems:
        p.holder.factorizations += p.added
        # the states only if kept: the outputs alone are (L D V) z, without the n x n_f
        # product (a fifth of the 64 x 64 sweep's time)
        X = (p.basis.V @ p.Z) * p.basis.d[:, None] if keep_states else None
        Y = None if L is None else np.asarray(L @ (p.basis.d[:, None] * p.basis.V)) @ p.Z
        est = p.est.copy()
        direct = np.flatnonzero(est > tol)
        for i, x in _solve_directly(operator, om, p.rhs, direct, est).items():
            if X is not None:
                X[:, i] = x
            if Y is not None:
                Y[:, i] = L @ x
        sigmas = np.array([q.sigma.real for q in p.basis.points])
        nearest = np.argmin(np.abs(om[:, None] - sigmas[None, :]), axis=1)
        roundoff = EPS * np.array([q.conditioning for q in p.basis.points])[nearest]
        bands.append(_Band(X, Y, est, roundoff, direct, p.added, p.basis.size))
    return bands, factorizations


def reduced_sweep(operator: SplitOperator, omega, rhs: SplitVector | np.ndarray, *,
                  outputs: Mapping[str, sp.spmatrix] | None = None, tol: float = DEFAULT_TOL,
                  keep_states: bool = True, max_points: int = 40, moments: int = MOMENTS,
                  progress: ProgressLike = None, label: str = "frequency sweep (reduced)",
                  reduced_model: ReducedModel | None = None) -> Sweep:
    """Solve ``T(omega_i) x_i = b(omega_i)`` at every omega_i by a reduced model (module
    docstring); frequencies whose error estimate stays above ``tol`` are solved directly.

    Parameters
    ----------
    operator : SplitOperator
        ``T(omega)``, split (no remainder).
    omega : array_like
        Angular frequencies, rad/s, real > 0 (1-D).
    rhs : SplitVector or ndarray
        ``b(omega)``, or one fixed vector (n,).
    outputs : mapping of str to sparse matrix, optional
        Linear outputs ``y = L x`` (L of shape (k, n)); the tolerance applies to them (to
        the state when there are none).
    tol : float
        Relative tolerance of the estimate, in (0, 1e-2].
    keep_states : bool
        Keep every solution (n_f x n complex).
    max_points : int
        Most expansion points (factorizations) of a basis before the rest is solved directly
        (a wide band with many resonances needs many: the stowed wing's 20-2000 Hz, 30;
        each point saves the direct solves of the frequencies it serves);
        a kept basis (``reduced_model``) that is full and does not serve these frequencies
        is replaced by a new one for them.
    moments : int
        Taylor moments per expansion point.
    progress : None, bool or callable
        :class:`~skfem_narrowgap.solvers.progress.Progress` (one step per expansion point).
    label : str
        The label of the progress lines.
    reduced_model : ReducedModel, optional
        Start from (and extend) the basis of earlier sweeps of the same operator, right-hand
        side and outputs: a sequence of sweeps then costs the factorizations of one.

    Returns
    -------
    Sweep
        With ``error_estimate`` per frequency, ``factorizations`` (of this call) and
        ``direct`` (the frequencies solved directly).
    """
    return reduced_sweeps(operator, omega, [rhs], outputs=outputs, tol=tol,
                          keep_states=keep_states, max_points=max_points, moments=moments,
                          progress=progress, label=label,
                          reduced_models=None if reduced_model is None else [reduced_model])[0]


def reduced_sweeps(operator: SplitOperator, omega, rhs: Sequence[SplitVector | np.ndarray], *,
                   outputs: Mapping[str, sp.spmatrix] | None = None,
                   tol: float = DEFAULT_TOL, keep_states: bool = True, max_points: int = 40,
                   moments: int = MOMENTS, progress: ProgressLike = None,
                   label: str = "frequency sweeps (reduced)",
                   reduced_models: Sequence[ReducedModel] | None = None) -> list[Sweep]:
    """:func:`reduced_sweep` of several right-hand sides of one operator, each on its own
    reduced basis, the factorizations shared: an expansion point chosen for one right-hand
    side adds its moments to every basis that still needs some, from one LU. The adjoint
    fields of a launch acoustic analysis (a right-hand side per probe) need points at the
    same resonances, and pay for them once instead of once per probe.

    Parameters
    ----------
    rhs : sequence of SplitVector or ndarray
        The right-hand sides ``b_j(omega)`` (or fixed vectors (n,)).
    reduced_models : sequence of ReducedModel, optional
        One per right-hand side (all with the same ``octaves``), kept between calls.
    operator, omega, outputs, tol, keep_states, max_points, moments, progress, label
        As for :func:`reduced_sweep`; ``outputs`` apply to every right-hand side.

    Returns
    -------
    list of Sweep
        One per right-hand side, in order; ``factorizations`` of each is those of the call
        (shared) plus its own direct solves. ``exp(i omega t)``, omega in rad/s.
    """
    with solver_threads():
        om = np.atleast_1d(np.asarray(omega, dtype=float))
        if om.ndim != 1 or om.size == 0 or not np.all(np.isfinite(om)) or np.any(om <= 0):
            raise ValueError(f"omega must be a non-empty 1-D array of finite angular frequencies "
                             f"> 0 (rad/s), got {omega!r}")
        if not (isinstance(tol, float | int) and not isinstance(tol, bool) and 0 < tol <= 1e-2):
            raise ValueError(f"tol must lie in (0, 1e-2] (relative), got {tol!r}")
        rhs = list(rhs)
        if not rhs:
            raise ValueError("rhs must hold at least one right-hand side, got none")
        b_of = [b if isinstance(b, SplitVector) else SplitVector.fixed(np.asarray(b))
                for b in rhs]
        holders = ([ReducedModel() for _ in b_of] if reduced_models is None
                   else list(reduced_models))
        if len(holders) != len(b_of):
            raise ValueError(f"reduced_models must give one ReducedModel per right-hand side "
                             f"({len(b_of)}), got {len(holders)}")
        if len({h.octaves for h in holders}) > 1:
            raise ValueError(f"reduced_models must share one octaves, got "
                             f"{[h.octaves for h in holders]}")
        outputs = dict(outputs or {})
        report = Progress(progress, label, total=None, unit="Hz")
        t0 = time.perf_counter()
        L = sp.vstack(list(outputs.values())).tocsr() if outputs else None
        n, nb = operator.n, len(b_of)
        X = [np.empty((n, om.size), dtype=complex) if keep_states else None for _ in b_of]
        Y = [None if L is None else np.empty((L.shape[0], om.size), dtype=complex)
             for _ in b_of]
        est = [np.empty(om.size) for _ in b_of]
        roundoff = [np.empty(om.size) for _ in b_of]
        direct = [[] for _ in b_of]
        size = [0] * nb
        shared = 0
        for parts in zip(*(h.bands(om) for h in holders), strict=True):
            idx = parts[0][0]
            bands, made = _sweep_band(operator, om[idx], b_of, L, [m for _, m in parts], tol,
                                      max_points, moments, keep_states, report)
            shared += made
            for j, band in enumerate(bands):
                if keep_states:
                    X[j][:, idx] = band.X
                if L is not None:
                    Y[j][:, idx] = band.Y
                est[j][idx], roundoff[j][idx] = band.estimate, band.roundoff
                direct[j].append(idx[band.direct])
                size[j] = max(size[j], band.basis_size)
                if holders[j].octaves is not None:  # (each band's model counts its own)
                    holders[j].factorizations += band.added
        report.close()
        seconds = time.perf_counter() - t0
        rows = np.cumsum([0] + [Lk.shape[0] for Lk in outputs.values()])
        out = []
        for j in range(nb):
            dj = np.sort(np.concatenate(direct[j]))
            ys = {k: Y[j][rows[i]:rows[i + 1]].T.copy() for i, k in enumerate(outputs)}
            out.append(Sweep(om, X[j].T.copy() if keep_states else None, ys,
                             np.full(om.size, np.nan), seconds, error_estimate=est[j],
                             factorizations=shared + dj.size, direct=dj, basis_size=size[j],
                             roundoff=roundoff[j]))
        return out
