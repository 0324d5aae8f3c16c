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
   a bound (its effectivity is tested against direct solves).
   The estimate is of the error the reduction adds. The factorizations that build the basis
   (and those of a direct solve alike) carry the round-off of the operator's conditioning,
   reported per frequency as ``roundoff`` = eps times a 1-norm condition estimate of the
   scaled ``T(sigma)`` at the nearest expansion point (Hager-Higham, a few solves): a
   worst-case figure, typically 10-50 times the error a direct solve actually has (64 x 64
   flexible panel: 1e-7 against 3e-9).
5. **Greedy enrichment.** While some frequency's estimate exceeds the tolerance, a new
   expansion point is placed at the worst one (at most ``max_points``); frequencies still
   above the tolerance then are solved directly, and marked so.

Cost: one factorization per expansion point plus a few solves per moment; the frequencies
themselves cost dense r x r solves and n x r products.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, onenormest

from .harmonic import Sweep
from .linalg import ScaledLU
from .operator import SplitOperator, SplitVector
from .progress import Progress, ProgressLike
from .threads import solver_threads

__all__ = ["taylor_coefficients", "evaluate", "ReducedBasis", "ReducedModel", "estimate",
           "reduced_sweep", "DEFAULT_TOL"]

#: Default relative tolerance on the requested outputs.
DEFAULT_TOL = 1e-8
#: Unit round-off of double precision.
EPS = float(np.finfo(float).eps)
#: Taylor moments per expansion point.
MOMENTS = 8
#: Points on the circle for the Taylor coefficients of the scalar functions.
CIRCLE_POINTS = 64
#: Outputs up to which their dual problems enter the basis (the dual-weighted estimate);
#: with more, the tolerance applies to the state.
MAX_DUALS = 8


def taylor_coefficients(f: Callable[[complex], complex], sigma: complex, radius: float,
                        order: int, points: int = CIRCLE_POINTS) -> np.ndarray:
    """Coefficients ``c_j`` of ``f(sigma + radius t) = sum_j c_j t^j``, j = 0..order.

    The trapezoidal rule on ``|t| = 1`` (``points`` samples, an FFT): for f analytic in
    ``|omega - sigma| < rho radius`` the error is about ``max|f| rho^-points``.
    """
    theta = 2 * np.pi * np.arange(points) / points
    values = evaluate(f, sigma + radius * np.exp(1j * theta))
    return (np.fft.fft(values) / points)[: order + 1]


def evaluate(f: Callable[[complex], complex], omega: np.ndarray) -> np.ndarray:
    """``f`` at every entry of the 1-D ``omega``: in one call where f takes arrays (the gap
    coefficients do), else one call per entry."""
    try:
        v = np.asarray(f(omega), dtype=complex)
    except (TypeError, ValueError):
        v = None
    if v is None or v.shape not in ((), omega.shape):
        v = np.array([complex(f(w)) for w in omega])
    return np.broadcast_to(v, omega.shape).copy()


@dataclass
class _Point:
    sigma: complex
    radius: float
    conditioning: float = np.nan  # 1-norm condition estimate of the scaled T(sigma)


def _condition_estimate(A: sp.spmatrix, lu: ScaledLU) -> float:
    """``|A|_1 |A^-1|_1`` (Hager-Higham estimate of the inverse's norm, a few solves)."""
    n = A.shape[0]
    inv = LinearOperator((n, n), matvec=lu.solve, dtype=complex,
                         rmatvec=lambda x: np.conj(lu.solve(np.conj(x), trans="T")))
    return float(abs(A).sum(axis=0).max() * onenormest(inv))


class ReducedBasis:
    """The basis V (scaled coordinates) of a split operator and the quantities of its
    reduced model: ``V^H A_k V``, ``A_k V``, ``V^H b_j``.

    Parameters
    ----------
    operator : SplitOperator
        Must be split (no remainder).
    rhs : SplitVector
    d : ndarray
        The scaling (module docstring).
    """

    def __init__(self, operator: SplitOperator, rhs: SplitVector, d: np.ndarray,
                 duals: np.ndarray | None = None) -> None:
        if not operator.is_split:
            raise ValueError("a reduced model needs a split operator (no remainder); use the "
                             "direct sweep for a gap whose matrices change with frequency")
        self.operator, self.rhs, self.d = operator, rhs, d
        D = sp.diags(d)
        self.A = [(D @ t.matrix @ D).tocsr() for t in operator.terms]
        self.b = [d * np.asarray(v, dtype=complex) for v in rhs.vectors]
        #: scaled output functionals l~ = D l (columns), whose dual solutions the basis holds
        self.duals = np.zeros((operator.n, 0)) if duals is None else np.asarray(duals)
        n = operator.n
        self.V = np.zeros((n, 0), dtype=complex)
        self.AV = [np.zeros((n, 0), dtype=complex) for _ in self.A]
        self.points: list[_Point] = []
        self._rq: tuple[int, np.ndarray] | None = None  # (basis size, residual factor)
        self._reduced: tuple | None = None  # (basis size, reduced matrices, right-hand sides)

    @property
    def size(self) -> int:
        """Number of basis vectors."""
        return self.V.shape[1]

    def add_point(self, sigma: complex, radius: float, moments: int = MOMENTS) -> int:
        """Factorize T(sigma), add its Taylor moments (orthonormalized) to V; the number of
        vectors added."""
        op = self.operator
        c = np.array([taylor_coefficients(t.coefficient, sigma, radius, moments)
                      for t in op.terms])  # (terms, moments + 1)
        g = np.array([taylor_coefficients(gj, sigma, radius, moments)
                      for gj in self.rhs.coefficients])
        T0 = sum(ck[0] * Ak for ck, Ak in zip(c, self.A, strict=True))
        lu = ScaledLU(T0)
        primal = self._moments(lu, T0, c, [g[:, m] @ np.array(self.b) for m in range(moments + 1)])
        # the dual problems T^T q = l~ (T symmetric: the same LU), fixed right-hand sides
        m_dual = max(2, moments // 2)  # the dual enters the estimate's second-order term only
        duals = [self._moments(lu, T0, c[:, : m_dual + 1], [lj] + [np.zeros_like(lj)] * m_dual)
                 for lj in self.duals.T.astype(complex)]
        conditioning = _condition_estimate(T0, lu)
        del lu
        self.points.append(_Point(complex(sigma), float(radius), conditioning))
        return self._extend(np.column_stack(primal + [x for q in duals for x in q]))

    def _moments(self, lu: ScaledLU, T0: sp.spmatrix, c: np.ndarray, b: list[np.ndarray]
                 ) -> list[np.ndarray]:
        """Taylor moments x_m = T0^-1 (b_m - sum_i T_i x_(m-i)) (module docstring, step 2),
        each solve refined once (on the 64 x 64 flexible panel the reduced outputs then agree
        with a direct solve refined three times to 3.4e-9, closer than an unrefined direct
        solve does, 7.5e-9)."""
        xs: list[np.ndarray] = []
        for m in range(len(b)):
            rhs = b[m]
            for i in range(1, m + 1):
                rhs = rhs - sum(ck[i] * (Ak @ xs[m - i])
                                for ck, Ak in zip(c, self.A, strict=True) if ck[i] != 0)
            x = lu.solve(rhs)
            xs.append(x + lu.solve(rhs - T0 @ x))  # one step of iterative refinement
        return xs

    def _extend(self, X: np.ndarray) -> int:
        """Orthonormalize the columns of X against V and each other (twice), keep those
        with a new direction; update the products."""
        added = []
        for x in X.T:
            nrm0 = np.linalg.norm(x)
            if nrm0 == 0:
                continue
            v = x / nrm0
            for _ in range(2):
                for W in (self.V, *([np.column_stack(added)] if added else [])):
                    v = v - W @ (W.conj().T @ v)
            nrm = np.linalg.norm(v)
            if nrm > 1e-10:
                added.append(v / nrm)
        if not added:
            return 0
        Vn = np.column_stack(added)
        self.V = np.hstack([self.V, Vn])
        self.AV = [np.hstack([W, Ak @ Vn]) for W, Ak in zip(self.AV, self.A, strict=True)]
        return Vn.shape[1]

    def reduced(self) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """``[W^H A_k V]`` and ``[W^H b_j]`` with the test basis W: ``conj(V)`` for a
        complex-symmetric operator (``V^T A V``: symmetric reduced matrices, and the reduced
        dual problem is the primal one), else V (Galerkin)."""
        if self._reduced is None or self._reduced[0] != self.size:  # once per basis
            Wh = self.V.T if self.operator.symmetric else self.V.conj().T
            self._reduced = (self.size, [Wh @ W for W in self.AV], [Wh @ b for b in self.b])
        return self._reduced[1], self._reduced[2]

    def coefficients(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``f_k(omega_i)`` (n_f x terms) and ``g_j(omega_i)`` (n_f x right-hand sides)."""
        f = np.column_stack([evaluate(t.coefficient, omega) for t in self.operator.terms])
        g = np.column_stack([evaluate(gj, omega) for gj in self.rhs.coefficients])
        return f, g

    def residual_factor(self) -> np.ndarray:
        """R of the thin QR of ``S = [A_1 V, ..., A_K V, b_1, ..., b_J, l~_1, ...]``: for any
        combination ``S c`` of those columns, ``|S c| = |R c|`` (the residual norms of every
        frequency without n-sized products; as accurate as forming them). ``S`` itself when
        it has at least as many columns as rows (a small model with a large basis)."""
        if self._rq is None or self._rq[0] != self.size:  # computed once per basis
            S = np.hstack([*self.AV, np.column_stack(self.b), self.duals.astype(complex)])
            # with more columns than rows the factor would be no smaller than S itself
            self._rq = (self.size, np.linalg.qr(S, mode="r") if S.shape[1] < S.shape[0] else S)
        return self._rq[1]

    def solve(self, omega: np.ndarray):
        """Reduced solutions ``z`` (r x n_f), the coefficients, the reduced matrices
        (n_f x r x r), ``|A_r^-1|_2`` and the reduced right-hand sides (n_f x r) at every
        omega."""
        Ar, br = self.reduced()
        f, g = self.coefficients(omega)
        M = np.einsum("fk,kij->fij", f, np.array(Ar))
        rhs = np.einsum("fj,ji->fi", g, np.array(br))
        Z = np.linalg.solve(M, rhs[..., None])[..., 0].T  # (r, n_f)
        inv_norm = 1.0 / np.linalg.svd(M, compute_uv=False)[:, -1]
        return Z, f, g, M, inv_norm, rhs


def _residual_norms(Rq: np.ndarray, Z: np.ndarray, f: np.ndarray, tail: np.ndarray
                    ) -> np.ndarray:
    """``|sum_k f_k A_k V z + [b, l~] tail|`` per frequency from the QR factor ``Rq``:
    coefficient vectors ``[f_1 z; ...; f_K z; tail]`` (tail: n_f x (J + k))."""
    c = np.vstack([Z * f[:, k] for k in range(f.shape[1])] + [tail.T])
    return np.linalg.norm(Rq @ c, axis=0)


def estimate(basis: ReducedBasis, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The reduced solutions and the error estimate of the module docstring (step 4).

    With outputs (the basis' ``duals``), the dual-weighted residual: for output i, with the
    reduced dual solution ``q_i = V w_i`` (``A_r^T w_i = V^T l~_i``; T symmetric and the
    reduced model ``V^T A V``, so that ``q_i^T r~ = 0`` up to round-off),
    ``l~_i^T e~ = -q_i^T r~ - (q - q_i)^T r~``, hence
    ``|error| <= |q_i^T r~| + |A~^-1| |r~_dual,i| |r~|``, with ``|A~^-1|`` estimated by
    ``|A_r^-1|``; relative to the largest ``|y|``. Without outputs,
    ``|A_r^-1| |r~| / |x~|``.
    """
    Z, f, g, M, inv_norm, rhs = basis.solve(omega)
    Rq = basis.residual_factor()
    nj, nd = len(basis.b), basis.duals.shape[1]
    res = _residual_norms(Rq, Z, f, np.hstack([-g, np.zeros((omega.size, nd))]))
    if nd == 0:
        return Z, inv_norm * res / np.maximum(np.linalg.norm(Z, axis=0), 1e-300)
    ls = basis.duals.astype(complex)
    VtL = basis.V.T @ ls  # (r, k)
    y = VtL.T @ Z  # (k, n_f): l~^T V z
    scale = np.maximum(np.abs(y).max(axis=0), 1e-300)
    worst = np.zeros(omega.size)
    Mt = np.transpose(M, (0, 2, 1))
    # V^T r~ = V^T A V z - V^T b: zero with the V^T projection, but for round-off
    reduced_residual = np.einsum("fij,jf->if", M, Z) - rhs.T
    # the reduced dual solutions of every output at once (one LU of each A_r^T)
    W_all = np.linalg.solve(Mt, np.broadcast_to(VtL, (omega.size, *VtL.shape)))
    for i in range(nd):
        Wd = W_all[:, :, i].T
        tail = np.zeros((omega.size, nj + nd), dtype=complex)
        tail[:, nj + i] = -1.0
        res_d = _residual_norms(Rq, Wd, f, tail)
        dwr = np.abs(np.einsum("rf,rf->f", Wd, reduced_residual))  # q_i^T r~
        worst = np.maximum(worst, dwr + inv_norm * res_d * res)
    return Z, worst / scale


def _radius(sigma: float, omega: np.ndarray) -> float:
    """Expansion radius: the band's half-width, at most half the distance to omega = 0."""
    span = 0.5 * float(omega.max() - omega.min()) if omega.size > 1 else 0.25 * sigma
    return max(min(0.5 * sigma, span), 1e-3 * sigma)


def _solve_directly(operator: SplitOperator, om: np.ndarray, b_of: SplitVector,
                    indices: np.ndarray, X: np.ndarray, est: np.ndarray) -> None:
    """Solve the frequencies ``indices`` directly into the columns of X; their estimate
    becomes the scaled residual of the direct solve."""
    for i in indices:
        lu = operator.factorize(om[i])
        bi = b_of(om[i])
        X[:, i] = lu.solve(bi)
        del lu  # freed before the next factorization
        est[i] = operator.residual_norm(om[i], X[:, i], bi)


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


#: Angular frequencies (rad/s) at which two right-hand sides' coefficients are compared.
_PROBE_OMEGA = (1.0, 37.0, 1234.5)


def _same_rhs(a: SplitVector, b: SplitVector) -> bool:
    return (len(a.vectors) == len(b.vectors)
            and all(np.array_equal(x, y) for x, y in zip(a.vectors, b.vectors, strict=True))
            and all(np.allclose(evaluate(f, np.array(_PROBE_OMEGA)),
                                evaluate(g, np.array(_PROBE_OMEGA)), rtol=1e-14, atol=0)
                    for f, g in zip(a.coefficients, b.coefficients, strict=True)))


def _same_outputs(a: sp.spmatrix | None, b: sp.spmatrix | None) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return a.shape == b.shape and (a != b).nnz == 0


class ReducedModel:
    """The reduced model of one operator, right-hand side and set of outputs, kept between
    sweeps: pass the same object to every :func:`reduced_sweep` of a sequence (e.g. the
    batches of an adaptive frequency sampling), and each sweep starts from the basis the
    earlier ones built, adding expansion points only where its frequencies need them.

    A sweep with another operator, right-hand side or outputs starts a new basis in it (the
    object is a cache: it never changes a result beyond the tolerance).

    Attributes
    ----------
    basis : ReducedBasis or None
        The basis so far.
    factorizations : int
        Expansion points added over all sweeps.
    """

    def __init__(self) -> None:
        self.basis: ReducedBasis | None = None
        self.outputs: sp.spmatrix | None = None
        self.factorizations = 0

    def basis_for(self, operator: SplitOperator, rhs: SplitVector, L: sp.spmatrix | None,
                  make) -> ReducedBasis:
        """The kept basis if it was built for ``operator``, ``rhs`` and outputs ``L``, else a
        new one from ``make()``."""
        b = self.basis
        if b is None or b.operator is not operator or not _same_rhs(b.rhs, rhs) \
                or not _same_outputs(self.outputs, L):
            self.basis, self.outputs = make(), L
        return self.basis


def reduced_sweep(operator: SplitOperator, omega, rhs: SplitVector | np.ndarray, *,
                  outputs: Mapping[str, sp.spmatrix] | None = None, tol: float = DEFAULT_TOL,
                  keep_states: bool = True, max_points: int = 12, moments: int = MOMENTS,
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
        Most expansion points (factorizations) before the rest is solved directly.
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
    with solver_threads():
        om = np.atleast_1d(np.asarray(omega, dtype=float))
        if om.ndim != 1 or om.size == 0 or not np.all(np.isfinite(om)) or np.any(om <= 0):
            raise ValueError(f"omega must be a non-empty 1-D array of finite angular frequencies "
                             f"> 0 (rad/s), got {omega!r}")
        if not (isinstance(tol, float | int) and not isinstance(tol, bool) and 0 < tol <= 1e-2):
            raise ValueError(f"tol must lie in (0, 1e-2] (relative), got {tol!r}")
        b_of = rhs if isinstance(rhs, SplitVector) else SplitVector.fixed(np.asarray(rhs))
        outputs = dict(outputs or {})
        report = Progress(progress, label, total=None, unit="Hz")
        t0 = time.perf_counter()
        L = sp.vstack(list(outputs.values())).tocsr() if outputs else None
        holder = ReducedModel() if reduced_model is None else reduced_model
        basis = holder.basis_for(operator, b_of, L, lambda: _new_basis(operator, om, b_of, L))
        d = basis.d
        added = 0
        if basis.points:  # a kept basis: new points only where these frequencies need them
            Z, est = estimate(basis, om)
        else:
            est = np.array([np.inf])
        sigma = float(om[np.argmin(np.abs(om - np.sqrt(om.min() * om.max())))])
        while np.max(est) > tol and added < max_points:
            if basis.points:
                worst = int(np.argmax(est))
                if any(abs(p.sigma - om[worst]) <= 1e-12 * om[worst] for p in basis.points):
                    break  # no better point to add: the rest is solved directly
                sigma = float(om[worst])
            report.note(f"expansion point {len(basis.points) + 1} at "
                        f"{sigma / (2 * math.pi):.4g} Hz")
            basis.add_point(sigma, _radius(sigma, om), moments)
            added += 1
            Z, est = estimate(basis, om)
            report(len(basis.points), None, sigma / (2 * math.pi))
        holder.factorizations += added
        X = (basis.V @ Z) * d[:, None]  # (n, n_f)
        direct = np.flatnonzero(est > tol)
        _solve_directly(operator, om, b_of, direct, X, est)
        report.close()
        ys = {k: np.asarray(L @ X).T for k, L in outputs.items()}
        sigmas = np.array([p.sigma.real for p in basis.points])
        nearest = np.argmin(np.abs(om[:, None] - sigmas[None, :]), axis=1)
        roundoff = EPS * np.array([p.conditioning for p in basis.points])[nearest]
        return Sweep(om, X.T.copy() if keep_states else None, ys, np.full(om.size, np.nan),
                     time.perf_counter() - t0, error_estimate=est,
                     factorizations=added + direct.size, direct=direct,
                     basis_size=basis.size, roundoff=roundoff)
