r"""Complex eigenmodes of plates coupled to a narrow gap: the roots omega of det T(omega) = 0.

Time dependence ``exp(i omega t)``; a free vibration ``exp(i omega t)`` decays for
``Im omega > 0``. :math:`T(\omega)` is the complex-symmetric coupled operator of
:mod:`skfem_narrowgap.coupled.panel`; it depends on omega nonlinearly through :math:`\omega^2` and
the gap functions B(s) and n(s sigma). The solver:

1. **Starting values** from a reduction onto the plates' vacuum modes :math:`\Phi`
   (:func:`~skfem_narrowgap.fe.plate.vacuum_modes`, mass-normalised), exact in the gap:
   :math:`T_r(\omega) = \Lambda - \omega^2 I - Z(\omega)` with the modal air load
   :math:`Z = (\hat C \Phi)^T G(\omega)^{-1} \hat C \Phi`, evaluated for a uniform gap from
   the gap's acoustic modes (exact for up to :data:`DENSE_GAP_LIMIT` pressure DOFs, else the
   lowest :data:`GAP_MODES` plus a static correction). **All** roots of :math:`T_r` in
   sectors :math:`r \le |\omega| < 2r`, :math:`-0.05 \le \arg \omega \le \pi/2 - 0.05`
   (damping ratios 0 to 0.9988) are found by Beyn's contour integral method (W.-J. Beyn,
   *An integral method for solving nonlinear eigenvalue problems*, Linear Algebra Appl. 436,
   2012), sector by sector upwards from 1/100 of the lowest vacuum frequency, until the
   requested roots are enclosed: the ``n_modes`` lowest, or those nearest ``target_hz``.
   The roots include those that no single vacuum mode continues into (modes of the gap's
   own acoustics, and plate modes whose air load reorders them); :math:`T` is analytic in
   :math:`\omega \ne 0` (B and n depend on :math:`i\omega` through even functions), so the
   contour may pass near the imaginary axis. Overdamped roots (on the imaginary axis) are not
   returned.
2. **The full sparse problem** is then solved from these values by the Rayleigh functional
   iteration for complex-symmetric T (left eigenvector = right eigenvector, cubic
   convergence): :math:`\omega_k` solves :math:`x_k^T T(\omega) x_k = 0`,
   :math:`x_{k+1} \propto T(\omega_k)^{-1} T'(\omega_k) x_k`, until the relative change of
   omega is below ``tol`` (or stagnates at the round-off level of the functional, which a
   very stiff plate can push above ``tol``). The answer satisfies the full discrete problem;
   the reduction only supplies the start.

Reported quantities (the definitions of :mod:`skfem_narrowgap.reference.rigid`):
``f = |omega| / 2 pi`` (the undamped natural frequency of the equivalent
single-degree-of-freedom system), ``f_damped = Re omega / 2 pi``, damping ratio
``xi = Im omega / |omega|``.

Mode normalisation and generalized added mass
----------------------------------------------
Mode shapes are scaled to **unit mean-square displacement over the plate area**,
:math:`\frac{1}{A} \int |w|^2 \, dA = 1` (summed over the plates of a stack), with the largest
w made real and positive. A uniform panel's vacuum mode then has the generalized mass
:math:`m_{gen} = \int \mu w^2 dA = \mu A`, the panel mass, and the **generalized added mass**
is the one the frequency shift implies (the paper's "extracted from the shift in
eigenfrequency"):

.. math:: m_a = m_{gen} \left( \omega_{vac}^2 / |\omega|^2 - 1 \right),

the mass that added to :math:`m_{gen}` puts the natural frequency of the vacuum mode's
single-degree-of-freedom system at the coupled :math:`|\omega|`. With this normalisation the
flexible panel of section 4.4 gives the paper's 22 kg at 10 mm and 82 kg at 3 mm; a unit
maximum w would halve them (:math:`\overline{w^2} = 1/2` for the cosine-shaped first mode).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh, splu

from ..fe.plate import plate_mass, vacuum_modes
from .panel import CoupledPanel, _derivative, _Progress
from .results import CoupledModes, OverdampedModeError

__all__ = ["CoupledModes", "coupled_modes", "OverdampedModeError"]


# ------------------------------------------------------------------------------- reduction
class _Reduced:
    """The vacuum-mode reduction: T_r(omega) = Lambda - omega^2 I - Z(omega).

    Lambda, Phi and Q depend on the plates and the coupling only, not on h0, the gas or the
    model: they are kept in the system's ``_eigen_cache``, which the copies made by
    :meth:`CoupledPanel.with_gap_parameters` share, so that a sweep over gap widths or models
    computes them once per reduction size.
    """

    def __init__(self, system: CoupledPanel, n_vacuum: int):
        cache = system._eigen_cache
        if n_vacuum not in cache:
            phis, lams = [], []
            npd = int(system.offsets[-2])
            for i, pl in enumerate(system.plates):
                k = min(n_vacuum, len(system.free[i]) - 1)
                f, modes = vacuum_modes(pl, system.fixed[i], k)
                block = np.zeros((npd, k))
                block[system.offsets[i]:system.offsets[i + 1]] = modes[system.free[i]]
                phis.append(block)
                lams.append((2 * np.pi * f) ** 2)
            lam = np.concatenate(lams)
            order = np.argsort(lam, kind="stable")
            phi = np.hstack(phis)[:, order]  # free plate DOFs x m, Phi^T M Phi = I
            cache[n_vacuum] = {"lam": lam[order], "phi": phi,
                               "Q": np.asarray(system._Chat @ phi)}  # free gap DOFs x m
        self._geometry = cache[n_vacuum]
        self.lam, self.phi, self.Q = (self._geometry[k] for k in ("lam", "phi", "Q"))
        self.g = system._gapblock
        self._cache: tuple[complex, np.ndarray] | None = None
        self._operator: Callable[[complex], np.ndarray] | None = None

    @property
    def m(self) -> int:
        return len(self.lam)

    def load(self, om: complex) -> tuple[np.ndarray, np.ndarray]:
        """Z(omega) and Y = G(omega)^-1 Q (one sparse LU)."""
        if self._cache is None or self._cache[0] != om:
            self._cache = (om, splu(self.g.matrix(om).tocsc()).solve(self.Q.astype(complex)))
        Y = self._cache[1]
        return self.Q.T @ Y, Y

    def operator(self) -> Callable[[complex], np.ndarray]:
        """omega -> T_r(omega) = Lambda - omega^2 I - Z(omega): from the gap's acoustic modes
        for a uniform gap (:class:`_FastLoad`), else with a sparse LU per omega."""
        if self._operator is None:
            if self.g.uniform:
                if "fast" not in self._geometry:
                    self._geometry["fast"] = _FastLoad(self.g.gap, self.g.S, self.g.Ma, self.Q)
                fast, g = self._geometry["fast"], self.g

                def Z(om: complex) -> np.ndarray:
                    return fast(*g.scalars(om))
            else:
                def Z(om: complex) -> np.ndarray:
                    return self.load(om)[0]
            lam = self.lam

            def T(om: complex) -> np.ndarray:
                return np.diag(lam - om**2) - Z(om)

            self._operator = T
        return self._operator


def _mac(a: np.ndarray, b: np.ndarray) -> float:
    """Modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2) of two complex vectors."""
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


class _FastLoad:
    """Z(omega) of a uniform gap from its acoustic modes: with ``S psi = mu M_a psi``
    (``Psi^T M_a Psi = I``), ``G^-1 = Psi diag(1 / (g_K mu + g_M)) Psi^T`` exactly, so that
    ``Z = Qt^T diag(1 / (g_K mu + g_M)) Qt`` (``Qt = Psi^T Q``) costs O(m^2 k) per omega.

    Up to :data:`DENSE_GAP_LIMIT` free pressure DOFs all modes are used (exact); above, the
    :data:`GAP_MODES` lowest (shift-invert Lanczos) plus the static correction of the others,
    ``R0 / g_K`` with ``R0 = Q^T (S + c M_a)^-1 Q - Qt^T diag(1 / (mu + c)) Qt`` (``c`` a
    small shift that keeps a gap without open edges, S singular, factorable): their relative
    error is of order ``|g_M / (g_K mu_(k+1))|``, small where the searched roots lie.
    """

    def __init__(self, gap, S: sp.spmatrix, Ma: sp.spmatrix, Q: np.ndarray):
        n = S.shape[0]
        if n <= DENSE_GAP_LIMIT:
            self.mu, psi = gap.modes()  # GapFE's dense decomposition, shared by its copies
            self.Qt, self.R0 = psi.T @ Q, None
        else:
            c = 1e-8 * float(S.diagonal().max() / Ma.diagonal().max())
            self.mu, psi = eigsh(S.tocsc(), min(n - 2, GAP_MODES), M=Ma.tocsc(), sigma=-c,
                                 which="LM")
            self.Qt = psi.T @ Q
            static = Q.T @ splu((S + c * Ma).tocsc()).solve(Q)
            self.R0 = static - (self.Qt.T / (self.mu + c)) @ self.Qt

    def __call__(self, gK: complex, gM: complex) -> np.ndarray:
        """Z for the scalars (g_K, g_M) of G = g_K S + g_M M_a at one omega."""
        Z = (self.Qt.T / (gK * self.mu + gM)) @ self.Qt
        if self.R0 is not None:
            Z = Z + self.R0 / gK
        return Z


#: Free pressure DOFs up to which the fast air load uses all acoustic modes of the gap.
DENSE_GAP_LIMIT = 1500
#: Acoustic modes of a larger gap in the fast air load (plus a static correction).
GAP_MODES = 120
#: The searched sector of the complex omega plane: arg(omega) in [THETA_MIN, THETA_MAX],
#: i.e. damping ratios Im omega / |omega| from 0 (real roots lie strictly inside) to
#: sin(THETA_MAX) = 0.9988; overdamped roots (on the imaginary axis) lie outside.
THETA_MIN, THETA_MAX = -0.05, 0.5 * np.pi - 0.05
#: The largest factor by which the air is assumed to lower a vacuum mode that lies above the
#: reduction: the search stays below 1 / LOWERING_BOUND of the highest vacuum frequency in it.
LOWERING_BOUND = 8.0
#: Gauss-Legendre points on each side of a contour.
CONTOUR_POINTS = 64
#: Singular values of the zeroth moment above this fraction of max |omega T_r^-1| on the
#: contour count as eigenvalues (quadrature noise lies 5 or more decades lower).
RANK_TOL = 1e-4


def _sector_roots(T: Callable[[complex], np.ndarray], m: int, r_lo: float, r_hi: float,
                  depth: int = 0) -> list[tuple[complex, np.ndarray]]:
    """All roots of det T(omega) = 0 with r_lo <= |omega| < r_hi in the sector of
    :data:`THETA_MIN`, :data:`THETA_MAX`, by Beyn's contour integral method (2012).

    With ``A_k = (1 / 2 pi i) oint omega^k T(omega)^-1 d omega`` over the boundary (a
    rectangle in log omega, Gauss-Legendre on each side), ``A_0 = V0 S W0^H`` (rank = number
    of roots inside, fewer than m), the roots are the eigenvalues of
    ``V0^H A_1 W0 S^-1`` and ``V0 s`` their right eigenvectors. A sector holding m - 1 or more
    roots is halved. Roots found slightly outside the sector are kept (they start a full
    iteration that may land inside; the caller removes duplicates).
    """
    a, b = math.log(r_lo), math.log(r_hi)
    corners = [complex(a, THETA_MIN), complex(b, THETA_MIN), complex(b, THETA_MAX),
               complex(a, THETA_MAX)]
    x, w = np.polynomial.legendre.leggauss(CONTOUR_POINTS)
    x, w = 0.5 * (x + 1), 0.5 * w
    A0 = np.zeros((m, m), dtype=complex)
    A1 = np.zeros((m, m), dtype=complex)
    scale = 0.0
    for P, Q in zip(corners, corners[1:] + corners[:1], strict=True):
        for xk, wk in zip(x, w, strict=True):
            z = np.exp(P + xk * (Q - P))
            Ti = np.linalg.inv(T(z))
            dz = z * (Q - P) * wk
            A0 += Ti * dz
            A1 += (z * dz) * Ti
            scale = max(scale, abs(z) * float(np.abs(Ti).max()))
    A0 /= 2j * np.pi
    A1 /= 2j * np.pi
    V, sv, Wh = sla.svd(A0)
    k = int(np.sum(sv > RANK_TOL * scale))
    if k >= m - 1 and depth < 8:
        mid = math.sqrt(r_lo * r_hi)
        return (_sector_roots(T, m, r_lo, mid, depth + 1)
                + _sector_roots(T, m, mid, r_hi, depth + 1))
    if k == 0:
        return []
    Bk = V[:, :k].conj().T @ A1 @ Wh[:k].conj().T / sv[:k]
    lam, s = sla.eig(Bk)
    out = []
    for om, sj in zip(lam, s.T, strict=True):
        logz = np.log(om) if om != 0 else -np.inf
        if (a - 0.1 <= logz.real <= b + 0.1 and THETA_MIN - 0.1 <= logz.imag <= THETA_MAX):
            v = V[:, :k] @ sj
            out.append((complex(om), v / np.linalg.norm(v)))
    return out


# ------------------------------------------------------------------------------- full problem
def _scaled_residual(system: CoupledPanel, om: complex, x: np.ndarray) -> float:
    T = system.matrix(om)
    d = 1.0 / np.sqrt(np.maximum(np.abs(T.diagonal()), 1e-300))
    y = x / d
    r = d * (T @ x)
    Tn = np.sqrt(np.sum(np.abs(T.data * d[T.indices] * d[np.repeat(np.arange(system.n),
                                                                    np.diff(T.indptr))]) ** 2))
    return float(np.linalg.norm(r) / (Tn * np.linalg.norm(y)))


def _rayleigh_root(system: CoupledPanel, x: np.ndarray, om: complex) -> complex:
    """The root of x^T T(omega) x = 0 next to ``om`` (scalar Newton)."""
    forms = system._forms(x)

    def f(z: complex) -> complex:
        return system._functional(z, forms, x)

    for _ in range(50):
        fz = f(om)
        step = fz / _derivative(f, om)
        om = om - step
        if abs(step) <= 1e-15 * abs(om):
            break
    return om


def _rounding_bound(system: CoupledPanel, om: complex, x: np.ndarray) -> float:
    """Relative error of omega that rounding alone can cause in the Rayleigh functional:
    ``eps |x|^T |T| |x| / (|x^T T' x| |omega|)``. A stiff plate makes ``|T|`` large against the
    functional's slope (its bending terms cancel for a near-rigid mode), so that this bound
    can exceed ``tol``: then the iteration stagnates at round-off and cannot meet ``tol``."""
    T = system.matrix(om)
    num = float(np.abs(x) @ (abs(T) @ np.abs(x)))
    slope = abs(complex(x @ (system.derivative(om) @ x)))
    return float(np.finfo(float).eps * num / (slope * abs(om))) if slope > 0 else np.inf


def _refine(system: CoupledPanel, om: complex, x: np.ndarray, tol: float, maxiter: int,
            lock: np.ndarray | None = None) -> tuple[complex, np.ndarray, int, float]:
    """Rayleigh functional iteration from (om, x). Stops when the relative change of omega
    is <= ``tol``, or when it stagnates (no longer falls tenfold) at the round-off level of
    :func:`_rounding_bound` -- the converged answer of a stiff plate, whose omega carries
    that rounding noise and cannot get closer to ``tol``.

    ``lock``: orthonormal columns (eigenvectors already found at this eigenvalue) projected
    out of every iterate, so that a multiple eigenvalue (a square panel's two rotations)
    yields a further eigenvector of its eigenspace instead of the one found first."""
    change = prev = np.inf

    def project(v: np.ndarray) -> np.ndarray:
        if lock is not None:
            v = v - lock @ (lock.conj().T @ v)
        return v / np.linalg.norm(v)

    x = project(x)

    def converged(it: int) -> bool:
        if change <= tol:
            return it > 1
        return it > 1 and change > 0.1 * prev and change <= _rounding_bound(system, om, x)

    for it in range(1, maxiter + 1):
        om_new = _rayleigh_root(system, x, om)
        prev, change = change, abs(om_new - om) / abs(om_new)
        om = om_new
        lu = system.factorize(om)
        x = project(lu.solve(system.derivative(om) @ x))
        if converged(it):
            return om, x, it, change
    om_new = _rayleigh_root(system, x, om)
    prev, change = change, abs(om_new - om) / abs(om_new)
    if not (change <= tol or change <= _rounding_bound(system, om_new, x)):
        raise RuntimeError(f"eigenvalue near {om:.6g} rad/s did not converge to tol = {tol:g} "
                           f"in {maxiter} iterations (last relative change {change:.2e})")
    return om_new, x, maxiter, change


def _merge(found: list[tuple[complex, np.ndarray]], new: list[tuple[complex, np.ndarray]]
           ) -> list[tuple[complex, np.ndarray]]:
    """``found + new`` without the roots of ``new`` that ``found`` holds already (a root near
    the common edge of two sectors is found in both): same omega to 1e-4 and a vector in the
    span of the vectors already found there (residual below 0.3 of a unit vector). The
    independent vectors of a multiple root are kept."""
    out = list(found)
    for om, v in new:
        near = [u for o, u in out if abs(om - o) <= 1e-4 * abs(o)]
        if near:
            basis = np.linalg.qr(np.column_stack(near))[0]
            if np.linalg.norm(v - basis @ (basis.conj().T @ v)) < 0.3:
                continue
        out.append((om, v))
    return out


def _search(system: CoupledPanel, n_vacuum: int, n_modes: int, target_hz: float | None,
            n_free_total: int) -> tuple[_Reduced, list[tuple[complex, np.ndarray]]]:
    """Starting values of the requested roots from the reduced problem (module docstring).

    Sectors ``[r, 2 r)`` of |omega| are searched upwards from 1/100 of the lowest vacuum
    frequency until the requested roots are enclosed: the ``n_modes`` lowest, or the
    ``n_modes`` nearest to ``target_hz`` (all roots closer to it than the last one found).
    The reduction is enlarged (more vacuum modes) whenever the searched |omega| exceeds
    1 / :data:`LOWERING_BOUND` of its highest vacuum frequency: the air lowers a plate mode by
    the factor sqrt(1 + m_a / m_gen), largest for the fundamental (7.4 for the flexible panel
    at 2 mm; higher modes, with less air per modal mass, 1-4), so vacuum modes far above the
    search can still enter it.
    """
    while True:
        red = _Reduced(system, n_vacuum)
        if red.m < n_modes:
            raise ValueError(f"n_modes = {n_modes} exceeds the {red.m} vacuum modes the plates "
                             "have")
        lam_pos = red.lam[red.lam > 0]
        if lam_pos.size == 0:
            raise ValueError("the plates have no vibrating vacuum mode: add supports or "
                             "springs (a free plate only moves as a rigid body)")
        T = red.operator()
        w_top = math.sqrt(red.lam.max())
        complete = red.m >= n_free_total - 2
        r = 0.01 * math.sqrt(lam_pos.min())
        found: list[tuple[complex, np.ndarray]] = []
        while True:
            if 2 * r * LOWERING_BOUND > w_top and not complete:
                break  # enlarge the reduction
            found = _merge(found, _sector_roots(T, red.m, r, 2 * r))
            r *= 2
            if target_hz is None:
                if len(found) >= n_modes:
                    found.sort(key=lambda c: abs(c[0]))
                    return red, found[:n_modes]
            else:
                wt = 2 * np.pi * target_hz
                found.sort(key=lambda c: abs(abs(c[0]) - wt))
                if len(found) >= n_modes and abs(abs(found[n_modes - 1][0]) - wt) <= r - wt:
                    return red, found[:n_modes]
            if r > 1e3 * w_top:
                raise RuntimeError(
                    f"found {len(found)} of the {n_modes} requested oscillatory roots below "
                    f"{r / (2 * np.pi):.4g} Hz; the others may be overdamped (damping "
                    f"ratio above {math.sin(THETA_MAX):.4f})")
        n_vacuum *= 2


def coupled_modes(system: CoupledPanel, n_modes: int = 1, *, target_hz: float | None = None,
                  n_vacuum: int | None = None, tol: float = 1e-10, maxiter: int = 20,
                  progress: bool | Callable | None = None) -> CoupledModes:
    """Complex eigenmodes of plates coupled to a narrow gap (module docstring).

    Parameters
    ----------
    system : CoupledPanel
        The coupled plate(s) and gap.
    n_modes : int
        Number of modes: the ``n_modes`` oscillatory roots of lowest ``|omega|``, or nearest
        to ``target_hz``.
    target_hz : float, optional
        Frequency ``|omega| / 2 pi`` (Hz, > 0) around which the modes are taken.
    n_vacuum : int, optional
        Vacuum modes per plate in the reduction that gives the starting values; default
        ``max(12, 2 n_modes + 8)``, doubled while the search reaches above
        1 / :data:`LOWERING_BOUND` of the highest of them.
    tol : float
        Relative change of omega at which the full-problem iteration stops, in (0, 1e-3];
        with the cubic convergence of the iteration the returned omega is far more accurate.
    maxiter : int
        Full-problem iterations per mode (each one sparse LU).
    progress : None, True or callable(i, n, f_hz)
        Report each converged mode (True: a line on stderr).

    Returns
    -------
    CoupledModes

    Raises
    ------
    RuntimeError
        An iteration fails, fewer oscillatory roots exist than requested, or two
        requested modes converge to one
        eigenvalue (increase ``n_vacuum``).
    """
    if not isinstance(system, CoupledPanel):
        raise TypeError(f"system must be a CoupledPanel, got {type(system).__name__}")
    if isinstance(n_modes, bool) or not isinstance(n_modes, int | np.integer) or n_modes < 1:
        raise ValueError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    if not (isinstance(tol, float | int) and 0 < tol <= 1e-3):
        raise ValueError(f"tol must lie in (0, 1e-3], got {tol!r}")
    if isinstance(maxiter, bool) or not isinstance(maxiter, int | np.integer) or maxiter < 2:
        raise ValueError(f"maxiter must be an integer >= 2, got {maxiter!r}")
    if target_hz is not None and not (np.isfinite(target_hz) and target_hz > 0):
        raise ValueError(f"target_hz must be > 0 Hz (valid range: (0, inf)), got "
                         f"{target_hz!r}")
    if n_vacuum is None:
        n_vacuum = max(12, 2 * n_modes + 8)
    elif isinstance(n_vacuum, bool) or not isinstance(n_vacuum, int | np.integer) \
            or n_vacuum < 1:
        raise ValueError(f"n_vacuum must be an integer >= 1, got {n_vacuum!r}")
    system._check_plates_unchanged()
    n_free_total = sum(len(f) for f in system.free)
    red, candidates = _search(system, int(n_vacuum), n_modes, target_hz, n_free_total)
    report = _Progress(progress, "coupled modes")
    area_forms = [plate_mass(1.0).assemble(pl.basis) for pl in system.plates]
    rigid = system._rigid
    area = sum(float(r @ (A @ r)) for r, A in zip(rigid, area_forms, strict=True))
    f_vac = np.sqrt(red.lam) / (2 * np.pi)
    results = []
    for count, (om_r, v) in enumerate(candidates, start=1):
        Y = red.load(om_r)[1]
        x0 = np.concatenate([red.phi @ v, Y @ v])
        x0 = x0 / np.linalg.norm(x0)
        om, x, its, change = _refine(system, om_r, x0, tol, maxiter)
        same = [r["x"] for r in results if abs(r["omega"] - om) <= 1e-7 * abs(om)]
        if same and max(_mac(y, x) for y in same) > 0.99:
            # a multiple eigenvalue: iterate again in the complement of the found vectors
            lock = np.linalg.qr(np.column_stack(same))[0]
            om, x, its, change = _refine(system, om_r, x0, tol, maxiter, lock=lock)
        plates, P = system.split(x)
        ms = sum(float(np.vdot(u, A @ u).real) for u, A in zip(plates, area_forms, strict=True))
        scale = math.sqrt(area / ms)
        wdofs = np.concatenate([u[pl.w_dofs] for u, pl in zip(plates, system.plates,
                                                              strict=True)])
        big = wdofs[np.argmax(np.abs(wdofs))]
        scale *= abs(big) / big
        plates = [u * scale for u in plates]
        P = P * scale
        # the vacuum mode with the largest share of the coupled plate motion: its frequency
        # and generalized mass (unit mean-square w) define the generalized added mass
        npd = int(system.offsets[-2])
        share = np.abs(red.phi.T @ (system._Mfree @ x[:npd])) ** 2
        j = int(np.argmax(share))
        phi_vac = system.split(np.concatenate([red.phi[:, j], np.zeros(len(Y))]))[0]
        ms_vac = sum(float(u @ (A @ u)) for u, A in zip(phi_vac, area_forms, strict=True))
        results.append(dict(omega=om, x=x, plates=plates, P=P, m_gen=area / ms_vac,
                            f_vac=f_vac[j], j=j, share=float(share[j] / share.sum()),
                            residual=_scaled_residual(system, om, x),
                            change=change, its=its, om_r=om_r))
        report(count, len(candidates), abs(om) / (2 * np.pi))
    results.sort(key=lambda r: abs(r["omega"]))
    oms = np.array([r["omega"] for r in results])
    for a in range(len(results)):
        for b in range(a + 1, len(results)):
            if abs(oms[a] - oms[b]) <= 1e-7 * abs(oms[a]):
                ua = np.concatenate(results[a]["plates"])
                ub = np.concatenate(results[b]["plates"])
                if _mac(ua, ub) > 0.99:
                    raise RuntimeError(
                        f"two requested modes converged to one eigenvalue {oms[a]:.6g} rad/s "
                        f"(starting values {results[a]['om_r']:.6g} and "
                        f"{results[b]['om_r']:.6g} rad/s); increase n_vacuum")
    gap = system.gap
    s = None
    if gap.uniform:
        s = gap.h0 * np.sqrt(gap.gas.density * np.abs(oms) / gap.gas.viscosity)
    return CoupledModes(
        omega=oms,
        vacuum_frequency_hz=np.array([r["f_vac"] for r in results]),
        generalized_mass=np.array([r["m_gen"] for r in results]),
        plate_shapes=[np.column_stack([r["plates"][i] for r in results])
                      for i in range(len(system.plates))],
        pressure_shapes=np.column_stack([r["P"] for r in results]),
        shear_wave_number=s,
        residual=np.array([r["residual"] for r in results]),
        omega_change=np.array([r["change"] for r in results]),
        iterations=np.array([r["its"] for r in results]),
        omega_reduced=np.array([r["om_r"] for r in results]),
        tol=float(tol),
        vacuum_mode=np.array([r["j"] for r in results], dtype=int),
        vacuum_share=np.array([r["share"] for r in results]),
    )
