r"""Adaptive frequency sampling of PSD integrals: every peak of a lightly damped mode resolved,
the error estimated.

The mean square of a response is :math:`\int S(f)\,R_j(f)\,df` with the input PSD :math:`S`
and the response factor :math:`R_j = \sum_q |Y_{jq}|^2 \ge 0` (the squared transfer functions
of output column j, summed over uncorrelated input components q). It is integrated over the
variable :math:`u = \ln f` (:math:`df = f\,du`) on *cells* :math:`[f_0, f_2]` with the
geometric midpoint :math:`f_1 = \sqrt{f_0 f_2}`, :math:`h = \ln(f_2/f_0)`, :math:`G = S R f`:

.. math::

    S_c = \frac{h}{6}(G_0 + 4 G_1 + G_2) \;\text{(Simpson)}, \qquad
    T_c = \frac{h}{4}(G_0 + 2 G_1 + G_2) \;\text{(trapezoid on the halves)},

the value :math:`\sum_c S_c` and the error estimate :math:`\sum_c |S_c - T_c|`, a bound as
long as the trapezoid's error exceeds Simpson's (every cell that is resolved). Cells are
halved where their share of the estimate is too large, until the estimated relative error
of every RMS (half that of the mean square) is below ``tol``.

A peak narrower than a cell can hide between the samples. Near a mode of pole :math:`a + ib`
(half-power bandwidth :math:`2b`) on a smooth background, :math:`S R = N(f)/((f-a)^2 + b^2)`
with a quadratic :math:`N` (also for a sum over components sharing the pole), so every five
consecutive samples are fitted with this [2/2] rational function: a pole between the middle
three samples, with :math:`b` below the width of its cell and a peak area :math:`\pi N(a)/b`
that matters for the tolerance, halves that cell whatever the estimate says.
Cells end at the input spectrum's breakpoints (kinks of an ASD table, band edges), where
:math:`S` is evaluated from inside the cell.

New frequencies are evaluated in batches (one call of ``response`` per refinement pass).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .._checks import check_in_range, check_positive, check_size
from ..solvers.progress import Progress, ProgressLike

__all__ = ["AdaptiveIntegral", "SamplingWarning", "UnboundedResponseError",
           "integrate_adaptive", "MIN_CELL_WIDTH"]

#: Relative offset at which the input PSD is read inside a cell, next to its ends.
INSIDE = 1e-12
#: A cell narrower than this (``ln(f_2 / f_0)``) that still needs halving holds a peak no
#: damping bounds (a half-power bandwidth below 1e-9 of its frequency: a loss factor below
#: 1e-9): :class:`UnboundedResponseError`.
MIN_CELL_WIDTH = 1e-9


class UnboundedResponseError(ValueError):
    """The response grows without bound at a frequency of the band: an undamped resonance.

    Attributes
    ----------
    frequency_hz : float
        Where (Hz).
    """

    def __init__(self, message: str, frequency_hz: float) -> None:
        super().__init__(message)
        self.frequency_hz = frequency_hz


class SamplingWarning(UserWarning):
    """The adaptive sampling stopped at ``max_samples`` before reaching its tolerance."""


@dataclass
class AdaptiveIntegral:
    """The mean squares of the response columns and how they were sampled.

    Attributes
    ----------
    value : ndarray, shape (k,)
        Mean square per column (unit of the column squared).
    error_estimate : ndarray, shape (k,)
        Estimated absolute error of ``value`` (module docstring).
    frequency_hz : ndarray, shape (n_f,)
        The frequencies sampled, increasing (Hz).
    response : ndarray, shape (n_f, k)
        The response factors R_j at those frequencies.
    psd : ndarray, shape (n_f,)
        The input PSD at those frequencies (its right-hand value at a jump).
    batches : int
        Calls of the response function.
    converged : bool
        Every column reached the tolerance.
    seconds : float
        Wall time, s.
    """

    value: np.ndarray
    error_estimate: np.ndarray
    frequency_hz: np.ndarray
    response: np.ndarray
    psd: np.ndarray
    batches: int
    converged: bool
    seconds: float = 0.0

    @property
    def rms_relative_error(self) -> np.ndarray:
        """Estimated relative error of each RMS (half that of the mean square; 0 for a
        column that is identically zero)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = 0.5 * self.error_estimate / self.value
        return np.where(self.value > 0, rel, 0.0)


def _initial_cells(band: tuple[float, float], breakpoints, points_per_decade: int
                   ) -> np.ndarray:
    lo, hi = band
    n = max(1, int(np.ceil(np.log10(hi / lo) * points_per_decade / 2)))
    check_size("points_per_decade", 2 * n + 1, "initial frequencies")
    edges = np.geomspace(lo, hi, n + 1)
    bp = np.asarray(breakpoints, dtype=float)
    edges = np.unique(np.concatenate([edges, bp[(bp > lo) & (bp < hi)]]))
    # drop grid edges closer than 1e-9 (relative) to a breakpoint
    keep = np.concatenate([[True], np.diff(np.log(edges)) > 1e-9])
    return edges[keep]


def _resonance_marks(F: np.ndarray, R: np.ndarray, psd: Callable, cells: np.ndarray,
                     budget: np.ndarray) -> np.ndarray:
    """Cells holding a resonance narrower than the cell whose peak area matters.

    Near a pole :math:`a + ib` shared by all components, :math:`\\sum_q |c_q + r_q/(f -
    p)|^2 = N(f) / ((f-a)^2 + b^2)` with a quadratic N: a [2/2] rational function, fitted
    exactly by five consecutive samples. ``F`` (n,), ``R`` (n, k) all samples, ``cells``
    (n_c, 3) sample indices, ``budget`` (k,) the allowed mean-square error.
    """
    order = np.argsort(F)
    f, r = F[order], R[order] * psd(F[order])[:, None]
    if f.size < 5:
        return np.zeros(len(cells), dtype=bool)
    win = np.arange(f.size - 4)[:, None] + np.arange(5)  # (n_w, 5)
    fc, hs = f[win[:, 2]], f[win[:, 4]] - f[win[:, 0]]
    x = (f[win] - fc[:, None]) / hs[:, None]  # (n_w, 5), in [-1, 1]
    g = np.moveaxis(r[win], 2, 1)  # (n_w, k, 5)
    X = np.broadcast_to(x[:, None, :], g.shape)
    A = np.stack([X**2, X, np.ones_like(X), -g * X, -g], axis=-1)  # (n_w, k, 5, 5)
    with np.errstate(all="ignore"):
        scale = np.max(np.abs(g), axis=2, keepdims=True)
        ok = scale[..., 0] > 0
        A = A / np.where(scale > 0, scale, 1.0)[..., None]
        rhs = g * X**2 / np.where(scale > 0, scale, 1.0)
        finite = np.all(np.isfinite(A), axis=(-2, -1)) & np.all(np.isfinite(rhs), axis=-1)
        cond = np.full(finite.shape, np.inf)
        cond[finite] = np.linalg.cond(A[finite])  # an SVD of inf or nan does not converge
        good = ok & finite & np.isfinite(cond) & (cond < 1e12)
        sol = np.zeros(g.shape)
        sol[good] = np.linalg.solve(A[good], rhs[good][..., None])[..., 0]
        a2, a1, a0, beta, gamma = np.moveaxis(sol, -1, 0)
        disc = gamma - beta**2 / 4  # b^2 in x units
        a = -beta / 2
        b = np.sqrt(np.where(disc > 0, disc, np.nan))
        area = np.pi * (a2 * a**2 + a1 * a + a0) * scale[..., 0] / b * hs[:, None]
        a_hz, b_hz = fc[:, None] + a * hs[:, None], b * hs[:, None]
        inner = (a_hz >= f[win[:, 1]][:, None]) & (a_hz <= f[win[:, 3]][:, None])
        hit = good & inner & (area > 0.25 * budget) & np.isfinite(b_hz)
        peaks = _local_peaks(f, r, budget)
    return _cells_at(F, cells, np.concatenate([a_hz[hit], peaks[0]]),
                     np.concatenate([b_hz[hit], peaks[1]]))


def _local_peaks(f: np.ndarray, g: np.ndarray, budget: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Lorentzians ``1/g = alpha ((f-a)^2 + b^2)`` through each local maximum of a column
    among the sorted samples ``f`` and its two neighbours: their (a, b), Hz, where the peak
    area ``pi / (alpha b)`` matters for ``budget``. Catches a peak whose flanks the
    five-sample fit cannot see past a varying background."""
    j, col = np.nonzero((g[1:-1] > g[:-2]) & (g[1:-1] >= g[2:]))
    j = j + 1
    f0, f1, f2 = f[j - 1], f[j], f[j + 1]
    with np.errstate(all="ignore"):
        q0, q1, q2 = 1 / g[j - 1, col], 1 / g[j, col], 1 / g[j + 1, col]
        d01, d12 = (q1 - q0) / (f1 - f0), (q2 - q1) / (f2 - f1)
        alpha = (d12 - d01) / (f2 - f0)
        a = 0.5 * (f0 + f1) - d01 / (2 * alpha)
        qmin = q0 + d01 * (a - f0) + alpha * (a - f0) * (a - f1)
        b = np.sqrt(qmin / alpha)
        hit = ((alpha > 0) & (qmin > 0) & (a >= f0) & (a <= f2)
               & (np.pi / (alpha * b) > 0.25 * budget[col]))
    return a[hit], b[hit]


def _cells_at(F: np.ndarray, cells: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cells containing a frequency ``a`` and wider than its peak's half-width ``b``."""
    marks = np.zeros(len(cells), dtype=bool)
    if a.size:
        lo, hi = F[cells[:, 0]], F[cells[:, 2]]
        sort = np.argsort(lo)
        where = sort[np.clip(np.searchsorted(lo[sort], a, side="right") - 1, 0,
                             len(cells) - 1)]
        marks[where[(hi[where] - lo[where]) > b]] = True
    return marks


def integrate_adaptive(response: Callable[[np.ndarray], np.ndarray],
                       psd: Callable[[np.ndarray], np.ndarray], band: tuple[float, float], *,
                       breakpoints: Sequence[float] = (), tol: float = 1e-3,
                       points_per_decade: int = 24, max_samples: int = 20000,
                       progress: ProgressLike = None,
                       label: str = "adaptive sampling") -> AdaptiveIntegral:
    """Mean squares :math:`\\int S R_j df` over ``band``, sampled adaptively (module docstring).

    Parameters
    ----------
    response : callable
        ``response(frequency_hz)``: an array (n_f,) of new frequencies (Hz, increasing) in,
        the response factors ``R`` (n_f, k), real and >= 0, out. Called once per pass.
    psd : callable
        ``psd(frequency_hz)``: the input PSD (n_f,), >= 0, in the input unit squared per Hz.
    band : (float, float)
        Frequency range (Hz), ``0 < low < high``.
    breakpoints : sequence of float
        Frequencies (Hz) where ``psd`` has a kink or a jump: cell ends.
    tol : float
        Target relative error of every RMS, in [1e-8, 0.1]. It bounds the *estimated*
        error (a bound while every cell is resolved); the error reached is usually far
        smaller. The default 1e-3 (also that of ``random_vibration``, ``acoustic_response``
        and ``random_response``) is chosen so that a result can be signed off as it is --
        every RMS, 3-sigma gap closure and hold-down load within 0.1 % by the estimate the
        result reports -- without a convergence study. What it costs, measured on the
        stowed wing of ``docs/examples/stowed_wing.py`` (6 x 6 mesh, viscothermal air):
        under GEVS, 1647 frequencies (3.5 s) where 3e-3 takes 969 (2.4 s) and 1e-2 579
        (1.9 s), the closures agreeing with those of tol = 1e-4 to 6e-7, 4e-6 and 2e-5
        relative; under the 140 dB noise 637 frequencies (16 s) against 341 (6 s) and 211
        (3 s), the closures to 7e-5, 1.5e-4 and 4e-4. For design iterations 3e-3 or 1e-2
        give the same closures to 3-4 digits in a third to two thirds of the time.
    points_per_decade : int
        Samples per decade of the initial logarithmic grid, >= 2.
    max_samples : int
        Stop (with a :class:`SamplingWarning`) rather than exceed this many samples.
    progress : None, True or callable
        After each pass, ``progress(pass, None, samples so far)``
        (:mod:`~skfem_narrowgap.solvers.progress`); ``True`` prints a line per pass with
        the samples so far and the largest estimated relative RMS error against ``tol``
        (``random response: pass 3, 159 samples, estimated RMS error 0.0021, tol 0.001
        (1.0 s)``): the total number of samples is not known in advance, the error falls
        to ``tol`` at the last pass.
    label : str
        The progress label.

    Returns
    -------
    AdaptiveIntegral

    Raises
    ------
    UnboundedResponseError
        A peak still needs halving in a cell narrower than :data:`MIN_CELL_WIDTH`: the
        response grows without bound there (an undamped resonance).
    """
    t0 = time.perf_counter()
    lo, hi = _checked_band_and_options(band, tol, points_per_decade)
    bar = Progress(progress, label, unit="samples")
    F, R, cells = _initial_samples(response, (lo, hi), breakpoints, int(points_per_decade))
    batches, converged = 1, False
    while True:
        simpson, err = _cell_simpson_and_error(F, R, psd, cells)
        value, estimate = simpson.sum(axis=0), err.sum(axis=0)
        _report(bar, batches, F.size, value, estimate, tol)
        marks = _cells_to_halve(F, R, psd, cells, err, value, estimate, tol)
        if not marks.any():
            converged = True
            break
        _check_bounded(label, F, cells, marks)
        new = _half_cell_midpoints(F, cells[marks])
        if F.size + new.size > max_samples:
            warnings.warn(_sample_cap_message(label, F.size, max_samples, value, estimate, tol),
                          SamplingWarning, stacklevel=3)
            break
        F, R, cells = _halved_cells(response, F, R, cells, marks, new)
        batches += 1
    bar.close()
    order = np.argsort(F)
    return AdaptiveIntegral(value, estimate, F[order], R[order], psd(F[order]), batches,
                            converged, time.perf_counter() - t0)


def _largest_rms_error(value: np.ndarray, estimate: np.ndarray) -> float:
    """The largest estimated relative RMS error of the columns (half that of the mean
    square; 0 for a column that is zero)."""
    return float(np.max(0.5 * estimate / np.where(value > 0, value, 1), initial=0.0))


def _report(bar: Progress, batches: int, n_samples: int, value: np.ndarray,
            estimate: np.ndarray, tol: float) -> None:
    """The progress after pass ``batches``: a line (``progress=True``) with the samples so
    far and the largest estimated relative RMS error against ``tol``, or the callback
    ``progress(pass, None, samples)``."""
    if bar.progress is True:
        bar.note(f"pass {batches}, {n_samples} samples, estimated RMS error "
                 f"{_largest_rms_error(value, estimate):.2g}, tol {tol:g}")
    else:
        bar(batches, None, float(n_samples))


def _checked_band_and_options(band, tol: float, points_per_decade: int) -> tuple[float, float]:
    """The band ``(low, high)`` (Hz) as floats, after checking it, ``tol`` and
    ``points_per_decade`` with the messages of :func:`integrate_adaptive`."""
    lo, hi = (float(x) for x in check_positive("band", np.asarray(band, dtype=float), "Hz"))
    if np.shape(band) != (2,) or not lo < hi:
        raise ValueError(f"band must be (low, high) in Hz with 0 < low < high, got {band!r}")
    check_in_range("tol", tol, 1e-8, 0.1)
    if isinstance(points_per_decade, bool) or not isinstance(points_per_decade, int | np.integer) \
            or points_per_decade < 2:
        raise ValueError(f"points_per_decade must be an integer >= 2, got {points_per_decade!r}")
    return lo, hi


def _initial_samples(response: Callable, band: tuple[float, float], breakpoints,
                     points_per_decade: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The first pass: the frequencies ``F`` (n,), Hz, of the initial cells' ends and
    geometric midpoints (ends first), their response factors ``R`` (n, k), and the cells
    (n_c, 3) as indices into ``F`` of (low end, midpoint, high end)."""
    edges = _initial_cells(band, breakpoints, points_per_decade)
    mids = np.sqrt(edges[:-1] * edges[1:])
    F = np.concatenate([edges, mids])
    order = np.argsort(F)
    R = _checked(response, F[order])[np.argsort(order)]
    n_e = edges.size
    cells = np.stack([np.arange(n_e - 1), n_e + np.arange(n_e - 1), np.arange(1, n_e)], axis=1)
    return F, R, cells


def _cell_simpson_and_error(F: np.ndarray, R: np.ndarray, psd: Callable, cells: np.ndarray
                            ) -> tuple[np.ndarray, np.ndarray]:
    """Per cell and column (n_c, k): Simpson's rule :math:`S_c` in ``u = ln f`` of
    :math:`G = S R f` and its error estimate :math:`|S_c - T_c|` (module docstring), in the
    unit of the column squared; the PSD read just inside the cell's ends."""
    f = F[cells]  # (n_c, 3)
    s = np.stack([psd(f[:, 0] * (1 + INSIDE)), psd(f[:, 1]), psd(f[:, 2] * (1 - INSIDE))],
                 axis=1)
    g = s[:, :, None] * R[cells]  # (n_c, 3, k)
    h = np.log(f[:, 2] / f[:, 0])[:, None]
    G = g * f[:, :, None]
    simpson = h / 6 * (G[:, 0] + 4 * G[:, 1] + G[:, 2])
    err = h / 12 * np.abs(G[:, 0] - 2 * G[:, 1] + G[:, 2])
    return simpson, err


def _cells_to_halve(F: np.ndarray, R: np.ndarray, psd: Callable, cells: np.ndarray,
                    err: np.ndarray, value: np.ndarray, estimate: np.ndarray, tol: float
                    ) -> np.ndarray:
    """Cells (n_c,) to halve: those with too large a share of the error estimate of a column
    not yet within its budget (``2 tol`` times its mean square), and those holding a
    resonance narrower than the cell (:func:`_resonance_marks`)."""
    budget = 2.0 * tol * value
    open_cols = estimate > budget
    marks = np.any((err > budget / len(cells)) & open_cols, axis=1)
    marks |= _resonance_marks(F, R, psd, cells, budget)
    return marks


def _check_bounded(label: str, F: np.ndarray, cells: np.ndarray, marks: np.ndarray) -> None:
    """Raise :class:`UnboundedResponseError` if a cell to halve is narrower than
    :data:`MIN_CELL_WIDTH`: no damping bounds the peak inside it."""
    narrow = marks & (np.log(F[cells[:, 2]] / F[cells[:, 0]]) < MIN_CELL_WIDTH)
    if narrow.any():
        f = float(F[cells[np.flatnonzero(narrow)[0], 1]])
        raise UnboundedResponseError(
            f"{label}: the response grows without bound near f = {f:.6g} Hz (a resonance "
            f"narrower than {MIN_CELL_WIDTH:g} of its frequency: an undamped mode, whose "
            f"response and RMS are infinite); give the system damping there, or leave that "
            f"frequency out of the band", f)


def _half_cell_midpoints(F: np.ndarray, split: np.ndarray) -> np.ndarray:
    """The new frequencies (m, 2), Hz: the geometric midpoints of the lower and upper halves
    of the cells ``split`` (m, 3)."""
    return np.sqrt(F[split[:, [0, 1]]] * F[split[:, [1, 2]]])  # (m, 2)


def _sample_cap_message(label: str, n_samples: int, max_samples: int, value: np.ndarray,
                        estimate: np.ndarray, tol: float) -> str:
    """The :class:`SamplingWarning` text: stopped at ``max_samples``, with the largest
    estimated relative RMS error of the columns."""
    return (f"{label}: stopped at {n_samples} samples (max_samples = {max_samples})"
            f" with the estimated RMS error up to "
            f"{_largest_rms_error(value, estimate):.2g} "
            f"(tol = {tol:g}); raise max_samples or tol")


def _halved_cells(response: Callable, F: np.ndarray, R: np.ndarray, cells: np.ndarray,
                  marks: np.ndarray, new: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One refinement pass: the response at the ``new`` frequencies (m, 2), Hz, in one call,
    appended to ``F`` and ``R``, and the marked cells replaced by their two halves."""
    split = cells[marks]
    idx = F.size + np.arange(new.size).reshape(new.shape)
    fn = new.ravel()
    order = np.argsort(fn)
    Rn = _checked(response, fn[order])[np.argsort(order)]
    F, R = np.concatenate([F, fn]), np.concatenate([R, Rn])
    halves = np.concatenate([np.stack([split[:, 0], idx[:, 0], split[:, 1]], axis=1),
                             np.stack([split[:, 1], idx[:, 1], split[:, 2]], axis=1)])
    return F, R, np.concatenate([cells[~marks], halves])


def _checked(response: Callable, f: np.ndarray) -> np.ndarray:
    """``response(f)`` as a real (n, k) array >= 0, or an error saying what came back."""
    r = np.asarray(response(f))
    if r.ndim == 1:
        r = r[:, None]
    if r.ndim != 2 or r.shape[0] != f.size:
        raise ValueError(f"response must return an array of shape (n_frequencies, k) = "
                         f"({f.size}, k), got shape {r.shape}")
    if np.iscomplexobj(r):
        raise ValueError("response must return real values >= 0 (squared magnitudes), got "
                         "complex values")
    bad = np.argwhere(~np.isfinite(r) | (r < 0))
    if bad.size:
        i, j = bad[0]
        raise ValueError(f"response must return finite, real values >= 0 (squared "
                         f"magnitudes), got {float(r[i, j])!r} in column {j} at "
                         f"f = {float(f[i]):.6g} Hz")
    return r.astype(float)
