r"""Complex eigenmodes of structures coupled to narrow gaps (any
:class:`~skfem_narrowgap.coupled.system.CoupledSystem`: plates, membranes, solids, rigid
bodies, with any blocks): the roots omega of det T(omega) = 0.

Time dependence ``exp(i omega t)``; a free vibration ``exp(i omega t)`` decays for
``Im omega > 0``. :math:`T(\omega)` is the complex-symmetric coupled operator of
:mod:`skfem_narrowgap.coupled.panel`; it depends on omega nonlinearly through :math:`\omega^2` and
the gap functions B(s) and n(s sigma). The solver:

1. **Starting values** from a reduction onto the structures' vacuum modes :math:`\Phi`
   (:func:`~skfem_narrowgap.fe.plates.vacuum.vacuum_modes`, mass-normalised), exact in the gap
   (and in every block with a reduction of its own, :mod:`~skfem_narrowgap.coupled.blocks`):
   :math:`T_r(\omega) = \Lambda - \omega^2 I - Z(\omega)` with the modal air load
   :math:`Z = (\hat C \Phi)^T G(\omega)^{-1} \hat C \Phi`, evaluated for a uniform gap from
   the gap's acoustic modes (:mod:`skfem_narrowgap.coupled.reduction`: exact for up to
   ``DENSE_GAP_LIMIT`` pressure DOFs, else from a block Krylov reduction of the gap grown
   until Z has converged where it is evaluated). **All** roots of :math:`T_r` in
   sectors :math:`r \le |\omega| < 2r`, :math:`-0.05 \le \arg \omega \le \pi/2 - 0.05`
   (damping ratios 0 to 0.9988) are found by Beyn's contour integral method (W.-J. Beyn,
   *An integral method for solving nonlinear eigenvalue problems*, Linear Algebra Appl. 436,
   2012), sector by sector upwards from 1 / (2 ``LOWERING_BOUND``) of the lowest vacuum
   frequency (the air lowers a mode by less than ``LOWERING_BOUND``), until the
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
from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh
from scipy.sparse.linalg import eigsh

from ..solvers.arnoldi import subspace_eigenpairs
from ..solvers.nep import THETA_MAX, contour_roots, mac, merge_roots, refine_eigenpair
from ..solvers.progress import Progress, ProgressLike
from ..solvers.threads import solver_threads
from .modes_result import CoupledModes
from .reduction import DENSE_STRUCTURE_LIMIT, VacuumReduction
from .system import CoupledSystem

__all__ = ["coupled_modes", "LOWERING_BOUND"]

#: The largest factor by which the air is assumed to lower a vacuum mode that lies above the
#: reduction: the search stays below 1 / LOWERING_BOUND of the highest vacuum frequency in it.
LOWERING_BOUND = 8.0


@dataclass
class _Root:
    """One converged root with its normalised shape and its vacuum-mode match."""

    omega: complex
    x: np.ndarray
    plates: list[np.ndarray]
    P: np.ndarray
    m_gen: float
    f_vac: float
    j: int
    share: float
    residual: float
    change: float
    its: int
    om_r: complex


def _check_arguments(system, n_modes, target_hz, n_vacuum, tol, maxiter) -> int:
    """Validate the arguments of :func:`coupled_modes`; the number of vacuum modes to use."""
    if not isinstance(system, CoupledSystem):
        raise TypeError(f"system must be a CoupledPanel or PanelStack (a CoupledSystem), got "
                        f"{type(system).__name__}")
    if isinstance(n_modes, bool) or not isinstance(n_modes, int | np.integer) or n_modes < 1:
        raise ValueError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    if isinstance(tol, bool) or not (isinstance(tol, float | int) and 0 < tol <= 1e-3):
        raise ValueError(f"tol must lie in (0, 1e-3], got {tol!r}")
    if isinstance(maxiter, bool) or not isinstance(maxiter, int | np.integer) or maxiter < 2:
        raise ValueError(f"maxiter must be an integer >= 2, got {maxiter!r}")
    if target_hz is not None and (isinstance(target_hz, bool | str)
                                  or not isinstance(target_hz, float | int | np.number)
                                  or not (np.isfinite(target_hz) and target_hz > 0)):
        raise ValueError(f"target_hz must be > 0 Hz (a number; valid range: (0, inf)), got "
                         f"{target_hz!r}")
    if n_vacuum is None:
        return 4 * n_modes + 16
    if isinstance(n_vacuum, bool) or not isinstance(n_vacuum, int | np.integer) \
            or n_vacuum < 1:
        raise ValueError(f"n_vacuum must be an integer >= 1, got {n_vacuum!r}")
    return int(n_vacuum)


def _largest_eigenvalue(K, M) -> float:
    """The largest eigenvalue of ``K x = lam M x`` (to 1e-3; dense for a few DOFs: a rigid
    body)."""
    if K.shape[0] <= DENSE_STRUCTURE_LIMIT:
        return float(eigh(K.toarray(), M.toarray(), eigvals_only=True)[-1])
    return float(eigsh(K.tocsc(), k=1, M=M.tocsc(), which="LA", return_eigenvectors=False,
                       tol=1e-3)[0])


def _check_target(system: CoupledSystem, target_hz: float) -> None:
    """Refuse a target above every frequency the discretization has: the highest vacuum
    frequency of the plates (the air only lowers the plate modes) and the highest acoustic
    frequency of the gap mesh at the adiabatic speed of sound ``c0`` (``c_eff <= c0``)."""
    top = 0.0
    # per plate; all plates together when hold-down springs join them
    for i in (range(len(system.plates)) if not system.joined else [None]):
        K, M = system.plate_block("K", i), system.plate_block("M", i)
        top = max(top, float(np.sqrt(max(_largest_eigenvalue(K, M), 0.0))) / (2 * np.pi))
    for gap, block in zip(system.gaps, system.gap_blocks, strict=True):
        if block.uniform and block.S.shape[0] > 1:
            mu = _largest_eigenvalue(block.S, block.Ma)
            top = max(top,
                      gap.gas.speed_of_sound * float(np.sqrt(max(mu, 0.0))) / (2 * np.pi))
    if target_hz > top:
        raise ValueError(
            f"target_hz = {target_hz:.4g} Hz is above the highest frequency the meshes can "
            f"represent ({top:.4g} Hz: the plates' highest vacuum mode, the gap's highest "
            f"acoustic mode; valid range: (0, {top:.4g}] Hz); ask for a lower target, or "
            "refine the meshes to reach higher")


def _enclosed(found: list, n_modes: int, target_hz: float | None, r: float) -> bool:
    """Sort ``found`` and tell whether the requested roots are all below |omega| = r."""
    if target_hz is None:
        found.sort(key=lambda c: abs(c[0]))
        return len(found) >= n_modes
    wt = 2 * np.pi * target_hz
    found.sort(key=lambda c: abs(abs(c[0]) - wt))
    return len(found) >= n_modes and abs(abs(found[n_modes - 1][0]) - wt) <= r - wt


def _search(system: CoupledSystem, n_vacuum: int, n_modes: int, target_hz: float | None,
            report: Progress) -> tuple[VacuumReduction, list[tuple[complex, np.ndarray]]]:
    """Starting values of the requested roots from the reduced problem (module docstring).

    Sectors ``[r, 2 r)`` of |omega| are searched upwards from 1 / (2 :data:`LOWERING_BOUND`)
    of the lowest vacuum
    frequency until the requested roots are enclosed: the ``n_modes`` lowest, or the
    ``n_modes`` nearest to ``target_hz`` (all roots closer to it than the last one found).
    The reduction is enlarged (more vacuum modes) whenever the searched |omega| exceeds
    1 / :data:`LOWERING_BOUND` of its highest vacuum frequency, and the search goes on from
    there (the roots found below are carried over into the larger reduction's coordinates):
    the air lowers a plate mode by
    the factor sqrt(1 + m_a / m_gen), largest for the fundamental (7.4 for the flexible panel
    at 2 mm; higher modes, with less air per modal mass, 1-4), so vacuum modes far above the
    search can still enter it.
    """
    n_free_total = sum(len(f) for f in system.free)
    found: list[tuple[complex, np.ndarray]] = []
    r = None
    old = None
    while True:
        report.note(f"vacuum-mode reduction, {n_vacuum} modes per plate")
        red = VacuumReduction(system, n_vacuum)
        if old is not None:  # the roots found so far, in the coordinates of the larger one
            found = [(om, _remap(system, old, red, v)) for om, v in found]
        if red.m < n_modes:
            raise ValueError(f"n_modes = {n_modes} exceeds the {red.m} vacuum modes the plates "
                             "have")
        lam_pos = red.lam[red.lam > 0]
        if lam_pos.size == 0:
            raise ValueError("the plates have no vibrating vacuum mode: add supports or "
                             "springs (a free plate only moves as a rigid body)")
        w_top = math.sqrt(red.lam.max())
        complete = red.m >= n_free_total - 2
        if r is None:
            # no mode lies below its vacuum frequency / LOWERING_BOUND (the structures', or a
            # block's own resonance): a factor 2 to spare
            lowest = [w for b in system.blocks
                      if (w := b.lowest_frequency(system)) is not None and w > 0]
            r = min([math.sqrt(lam_pos.min()), *lowest]) / (2 * LOWERING_BOUND)
        while complete or 2 * r * LOWERING_BOUND <= w_top:
            report.note(f"contour search {r / (2 * np.pi):.4g}-{r / np.pi:.4g} Hz, "
                        f"{len(found)} roots so far")
            found = merge_roots(found, contour_roots(red, red.m, r, 2 * r))
            r *= 2
            if _enclosed(found, n_modes, target_hz, r):
                return red, found[:n_modes]
            if r > 1e3 * w_top:
                raise RuntimeError(
                    f"found {len(found)} of the {n_modes} requested oscillatory roots below "
                    f"{r / (2 * np.pi):.4g} Hz; the others may be overdamped (damping "
                    f"ratio above {math.sin(THETA_MAX):.4f})")
        # the search reached too close to the top of the reduction: enlarge it and go on
        # from r (the sectors below were within its reach, LOWERING_BOUND)
        old = red
        n_vacuum *= 2


def _remap(system: CoupledSystem, old: VacuumReduction, new: VacuumReduction,
           v: np.ndarray) -> np.ndarray:
    """A reduced vector of ``old`` in the (M-orthonormal) vacuum modes of ``new``, which
    hold those of ``old``: ``Phi_new^T M Phi_old v``."""
    w = new.phi.T @ (system.mass_matrix @ (old.phi @ v))
    return w / np.linalg.norm(w)


def _converge(system: CoupledSystem, red: VacuumReduction, om_r: complex, v: np.ndarray,
              tol: float, maxiter: int, done: list[_Root]):
    """The full-problem eigenpair from the reduced root ``(om_r, v)``; a further vector of
    the eigenspace when ``done`` holds this eigenvalue already (a multiple root)."""
    x0 = red.start_vector(om_r, v)
    om, x, its, change = refine_eigenpair(system.operator, om_r, x0, tol, maxiter)
    same = [r.x for r in done if abs(r.omega - om) <= 1e-7 * abs(om)]
    if same and max(mac(y, x) for y in same) > 0.99:
        lock = np.linalg.qr(np.column_stack(same))[0]
        om, x, its, change = refine_eigenpair(system.operator, om_r, x0, tol, maxiter,
                                              lock=lock)
    return om, x, its, change


def _converge_together(system: CoupledSystem, red: VacuumReduction, candidates: list,
                       tol: float, report: Progress) -> list:
    """All requested eigenpairs from one factorization (nonlinear Arnoldi,
    :func:`~skfem_narrowgap.solvers.arnoldi.subspace_eigenpairs`), for a uniform gap; for a
    varying one (no split form) nothing: each mode is then iterated on its own."""
    if not system.operator.is_split:
        return [(om, None, 0, np.inf) for om, _ in candidates]
    report.note(f"{len(candidates)} modes on one factorization")
    starts = [(om_r, red.start_vector(om_r, v)) for om_r, v in candidates]
    return subspace_eigenpairs(system.operator, starts, tol)


def _accepted(om: complex, x, change: float, done: list[_Root]) -> bool:
    """A pair from the shared factorization is kept if it converged (to ``tol``, or to the
    rounding bound of a stiff plate) and is not an eigenvector found already (a multiple
    root is then iterated on its own, with locking)."""
    if x is None or not np.isfinite(change):  # not converged on the shared factorization
        return False
    same = [r.x for r in done if abs(r.omega - om) <= 1e-7 * abs(om)]
    return not (same and max(mac(y, x) for y in same) > 0.99)


class _Normaliser:
    """Unit mean-square w over the plate area, largest w real positive (module docstring),
    and the vacuum mode with the largest share of a coupled mode's plate motion."""

    def __init__(self, system: CoupledSystem, red: VacuumReduction) -> None:
        self.system, self.red = system, red
        self.area_forms = [pl.face.area_matrix() for pl in system.plates]
        self.area = sum(float(r @ (A @ r)) for r, A in
                        zip(system.rigid_modes, self.area_forms, strict=True))

    def mean_square(self, plates: list[np.ndarray]) -> float:
        return sum(float(np.vdot(u, A @ u).real)
                   for u, A in zip(plates, self.area_forms, strict=True))

    def shape(self, x: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
        plates, P = self.system.split(x)
        scale = math.sqrt(self.area / self.mean_square(plates))
        wdofs = np.concatenate([pl.face.vertex_values(u) for u, pl in
                                zip(plates, self.system.plates, strict=True)])
        big = wdofs[np.argmax(np.abs(wdofs))]
        scale *= abs(big) / big
        return [u * scale for u in plates], P * scale

    def vacuum_match(self, x: np.ndarray) -> tuple[int, float, float, float]:
        """(index j, share, generalized mass m_gen (kg), frequency (Hz)) of the vacuum mode
        with the largest share of the plate motion of ``x``."""
        system, red = self.system, self.red
        share = np.abs(red.phi.T @ (system.mass_matrix @ x[:system.n_plate])) ** 2
        j = int(np.argmax(share))
        phi_vac = system.split(np.concatenate([red.phi[:, j],
                                               np.zeros(system.n - system.n_plate)]))[0]
        m_gen = self.area / self.mean_square(phi_vac)
        return j, float(share[j] / share.sum()), m_gen, math.sqrt(red.lam[j]) / (2 * np.pi)


def _check_distinct(roots: list[_Root]) -> None:
    """Two requested modes converged to one eigenvalue and one shape: an error."""
    for a, ra in enumerate(roots):
        for rb in roots[a + 1:]:
            if abs(ra.omega - rb.omega) <= 1e-7 * abs(ra.omega) and \
                    mac(np.concatenate(ra.plates), np.concatenate(rb.plates)) > 0.99:
                raise RuntimeError(
                    f"two requested modes converged to one eigenvalue {ra.omega:.6g} rad/s "
                    f"(starting values {ra.om_r:.6g} and {rb.om_r:.6g} rad/s); increase "
                    "n_vacuum")


def _collect(system: CoupledSystem, roots: list[_Root], tol: float) -> CoupledModes:
    """The roots, sorted by |omega|, as :class:`CoupledModes`."""
    roots = sorted(roots, key=lambda r: abs(r.omega))
    oms = np.array([r.omega for r in roots])
    s = None
    if len(system.gaps) == 1 and system.gaps[0].uniform:
        gap = system.gaps[0]
        s = gap.h0 * np.sqrt(gap.gas.density * np.abs(oms) / gap.gas.viscosity)
    return CoupledModes(
        omega=oms,
        vacuum_frequency_hz=np.array([r.f_vac for r in roots]),
        generalized_mass=np.array([r.m_gen for r in roots]),
        plate_shapes=[np.column_stack([r.plates[i] for r in roots])
                      for i in range(len(system.plates))],
        pressure_shapes=np.column_stack([r.P for r in roots]),
        shear_wave_number=s,
        residual=np.array([r.residual for r in roots]),
        omega_change=np.array([r.change for r in roots]),
        iterations=np.array([r.its for r in roots]),
        omega_reduced=np.array([r.om_r for r in roots]),
        tol=float(tol),
        vacuum_mode=np.array([r.j for r in roots], dtype=int),
        vacuum_share=np.array([r.share for r in roots]),
        panel_fingerprint=system.fingerprint,
    )


def coupled_modes(system: CoupledSystem, n_modes: int = 1, *, target_hz: float | None = None,
                  n_vacuum: int | None = None, tol: float = 1e-10, maxiter: int = 20,
                  progress: ProgressLike = None) -> CoupledModes:
    """Complex eigenmodes of plates coupled to a narrow gap (module docstring).

    Time dependence ``exp(i omega t)``; frequencies in Hz, omega in rad/s, SI units.

    Parameters
    ----------
    system : CoupledSystem
        The coupled plate(s) and gap.
    n_modes : int
        Number of modes: the ``n_modes`` oscillatory roots of lowest ``|omega|``, or nearest
        to ``target_hz``.
    target_hz : float, optional
        Frequency ``|omega| / 2 pi`` (Hz, > 0) around which the modes are taken.
    n_vacuum : int, optional
        Vacuum modes per plate in the reduction that gives the starting values; default
        ``4 n_modes + 16``, doubled while the search reaches above
        1 / :data:`LOWERING_BOUND` of the highest of them.
    tol : float
        Relative change of omega at which the full-problem iteration stops, in (0, 1e-3];
        with the cubic convergence of the iteration the returned omega is far more accurate.
    maxiter : int
        Full-problem iterations per mode (each one sparse LU).
    progress : None, True or callable
        Report the search stages and each converged mode: True prints them on stderr
        (:mod:`skfem_narrowgap.solvers.progress`), a callable ``progress(i, n, f_hz)`` is
        called after each mode.

    Returns
    -------
    CoupledModes

    Raises
    ------
    RuntimeError
        An iteration fails, fewer oscillatory roots exist than requested, or two requested
        modes converge to one eigenvalue (increase ``n_vacuum``).
    """
    with solver_threads():
        n_vacuum = _check_arguments(system, n_modes, target_hz, n_vacuum, tol, maxiter)
        system.check_plates_unchanged()
        if target_hz is not None:
            _check_target(system, target_hz)
        report = Progress(progress, "coupled modes", total=n_modes, unit="Hz")
        red, candidates = _search(system, n_vacuum, n_modes, target_hz, report)
        norm = _Normaliser(system, red)
        roots: list[_Root] = []
        shared = _converge_together(system, red, candidates, tol, report)
        for count, (om_r, v) in enumerate(candidates, start=1):
            om, x, its, change = shared[count - 1]
            if not _accepted(om, x, change, roots):
                report.note(f"mode {count}: full problem from {abs(om_r) / (2 * np.pi):.4g} Hz")
                om, x, its, change = _converge(system, red, om_r, v, tol, maxiter, roots)
            plates, P = norm.shape(x)
            j, share, m_gen, f_vac = norm.vacuum_match(x)
            roots.append(_Root(om, x, plates, P, m_gen, f_vac, j, share,
                               system.operator.residual_norm(om, x), change, its, om_r))
            report(count, len(candidates), abs(om) / (2 * np.pi))
        report.close()
        _check_distinct(roots)
        return _collect(system, roots, tol)
