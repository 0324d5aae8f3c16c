"""The Fourier-series engine of :mod:`skfem_narrowgap.reference.analytical` (sections 3.1-3.3).

Time dependence ``exp(i omega t)``; SI units; a positive wall displacement W opens the gap.

The problem. With ``P = p_0 p`` (Pa) and ``W = h_0 h`` (m), the narrow gap equation (7) reads
in dimensional co-ordinates on the panel ``|xbar| <= l_x``, ``|ybar| <= l_y`` (half-lengths)

    P_xx + P_yy + K^2 P = -Q W,   K^2 = omega^2 gamma / (c_0^2 n B),   Q = rho_0 omega^2 / (h_0 B),

with ``P = 0`` on the four (open) edges; this is eq. (13). In ``u = xbar/l_x``, ``v = ybar/l_y``
and multiplied by ``l_y^2`` it is eq. (7)/(16) divided by ``g^2/a^2``: ``kappa = K^2 l_y^2 =
k^2 a^2 gamma / (g^2 n B)`` and ``Q l_y^2 W = (k^2 gamma a^2 / (g^2 B)) h p_0``.

Fourier solution. The loads of a rigid motion ``W = w + alpha xbar + beta ybar`` are each of the
form ``-Lambda F_m(m) F_p(p)``, with ``(m, p)`` = ``(u, v)`` or ``(v, u)`` and ``F = 1`` or the
co-ordinate itself. Expand ``F_m`` on ``[-1, 1]`` in modes ``phi_q`` with ``phi_q(+-1) = 0``:

* ``1 = sum_{q odd} c_q cos(q pi m / 2)``,  ``c_q = 4 (-1)^((q-1)/2) / (q pi)``;
* ``m = sum_{q even} c_q sin(q pi m / 2)``, ``c_q = 4 (-1)^(q/2+1) / (q pi)``
  (``int_{-1}^{1} m sin(j pi m) dm = 2 (-1)^(j+1) / (j pi)``, ``q = 2j``). This is the sign that
  eq. (26) lost in transcription: ``(-1)^(q/2+1)``, i.e. ``+, -, +, ...`` for ``q = 2, 4, 6``.

Each mode ``P = sum phi_q(m) P_q(p)`` solves ``P_q'' - D_q^2 P_q = -(Lambda c_q / alpha_p) F_p(p)``
with ``alpha = 1/l^2`` for each direction and

    D_q^2 = D0_q^2 - kappa',   D0_q^2 = (l_p / l_m)^2 (q pi / 2)^2,   kappa' = K^2 l_p^2,

(eq. 19 for ``m = u``), so ``P_q = (Lambda c_q / alpha_p) G(D_q, p)`` with
``G = (1 - cosh(D p)/cosh D) / D^2`` for ``F_p = 1`` and ``G = (p - sinh(D p)/sinh D) / D^2`` for
``F_p = p``. For the translating panel this is eq. (18) with prefactor ``4 k^2 gamma h a^2 /
(pi g^2 B)``: ``g^2``, not the transcribed ``g^3``. The work-conjugate integral is
``iint F_m F_p P = sum_q (Lambda c_q^2 / alpha_p) int F_p G dp``, with
``int G dp = 2 (1 - tanh D / D) / D^2`` (``F_p = 1``; eq. 20, with ``p_0``, not ``rho_0``, and
``g^2``) or ``(2/3 - 2 coth D / D + 2 / D^2) / D^2`` (``F_p = p``). For the rotating panel
(``W = alpha xbar``: ``Lambda = Q alpha l_x``, the ``alpha/g`` of eq. 24) this is eq. (28) with
its ``g^3``. D enters only through even functions of D, so the branch of the root is
irrelevant; we take ``Re D >= 0`` and evaluate ``tanh``, ``cosh(Dp)/cosh D`` etc. from
``exp(-2D)``: no overflow for any q or complex omega.

Convergence. The static part of each term (its value for ``kappa' = 0``, large D) is summed in
closed form (Kummer's transformation): ``sum_q c_q phi_q(m) / (q pi / 2)^2 = u_0(m)`` with
``u_0 = (1 - m^2)/2`` (``F_m = 1``) or ``(m - m^3)/6`` (``F_m = m``), the solution of
``-u_0'' = F_m``; for the loads ``sum_{q >= Q_0} q^-4`` by the Hurwitz zeta function. What is
left decays like ``q^-5``. For the pressure the whole ``1/D_q^2`` part is summed in closed form
where that is well conditioned: it is the 1-D strip solution ``(l_m/l_p)^2 G(nu, m)``,
``nu^2 = -K^2 l_m^2``, and leaves terms ``~ exp(-q lambda) q^-3`` (``lambda`` proportional to
the distance from the edge ``p = +-1``); within 1 % of a strip resonance
(``|D_q^2| < D0_q^2 / 100`` for some q) the static part is used instead. The sums stop when
a rigorous bound of the remaining tail is below ``tol`` times the partial sum (see
:func:`~skfem_narrowgap.reference.analytical.translating_panel_force` and
:func:`~skfem_narrowgap.reference.analytical.translating_panel_pressure`); a cap on the
number of terms, if hit first, gives a
:class:`~skfem_narrowgap.reference.series.SeriesTruncationWarning` with the numbers.

Layout. The functions of D (Taylor series for ``|D^2| < 1``, ``exp(-2D)`` forms otherwise),
the mode coefficients ``c_q`` and the tail bounds, and the two series cores on co-ordinates
scaled to ``[-1, 1]``: ``modal_integral`` (the loads) and ``pressure_series`` (the pressure,
with ``first_mode_amplitude`` its scale). :mod:`skfem_narrowgap.reference.panel_series` poses
the rigid motions to them.
"""

from __future__ import annotations

import math
import threading
import warnings

import numpy as np
from scipy.special import zeta

# The engine of reference.analytical: its names without underscore are for the reference
# package, not public API (SeriesTruncationWarning is documented in reference.analytical).
__all__: list[str] = []

_EPS = np.finfo(float).eps
_HALF_PI = 0.5 * math.pi
_N_SERIES = 18  # Taylor terms for |D^2| < 1: remainder < 1/(2*18)! ~ 3e-42
_FACT = np.array([float(math.factorial(k)) for k in range(2 * _N_SERIES + 4)])


class SeriesTruncationWarning(RuntimeWarning):
    """A series was cut at the term cap before its tail bound met the requested tolerance."""


# --------------------------------------------------------------------------------------------
# Functions of D (vectorised, complex, Re D >= 0); "small" means |D^2| < 1 (Taylor series).


def _taylor(d2, coeffs):
    """sum_n coeffs[n] d2^n by Horner."""
    acc = np.zeros_like(d2)
    for c in coeffs[::-1]:
        acc = acc * d2 + c
    return acc


_COSH = 1.0 / _FACT[0 : 2 * _N_SERIES : 2]  # cosh D = sum D^2n / (2n)!
_SINHC = 1.0 / _FACT[1 : 2 * _N_SERIES + 1 : 2]  # sinh D / D = sum D^2n / (2n+1)!
_NS = np.arange(1, _N_SERIES + 1)
# int_{-1}^{1} G dp: even 4n/(2n+1)!, odd (2/3 - 2/(2n+3))/(2n+1)!, times D^(2n-2)
_INT_EVEN = 4.0 * _NS / _FACT[2 * _NS + 1]
_INT_ODD = (2.0 / 3.0 - 2.0 / (2 * _NS + 3)) / _FACT[2 * _NS + 1]


def _G_small(d2, t, odd):
    """G(D, t) for |D^2| < 1: (1 - cosh(Dt)/cosh D)/D^2 or (t - sinh(Dt)/sinh D)/D^2."""
    t2 = t * t
    acc = np.zeros(np.broadcast(d2, t).shape, dtype=complex)
    z = np.ones_like(d2)
    tp = t2 * t if odd else t2
    for n in range(1, _N_SERIES + 1):
        if odd:  # (t - t^(2n+1)) / (2n+1)!
            acc = acc + z * ((t - tp) / _FACT[2 * n + 1])
        else:  # (1 - t^(2n)) / (2n)!
            acc = acc + z * ((1.0 - tp) / _FACT[2 * n])
        z = z * d2
        tp = tp * t2
    return acc / _taylor(d2, _SINHC if odd else _COSH)


def _E(d, t, odd):
    """cosh(D t)/cosh D (even) or sinh(D t)/sinh D (odd), overflow-free, |t| <= 1."""
    at = np.abs(t)
    e2 = np.exp(-2.0 * d)
    e2t = np.exp(-2.0 * d * at)
    head = np.exp(d * (at - 1.0))
    if odd:
        return np.sign(t) * head * (1.0 - e2t) / (1.0 - e2)
    return head * (1.0 + e2t) / (1.0 + e2)


def _G(d2, t, odd):
    """G(D, t) = (F_p(t) - E(D, t)) / D^2 for any D^2 (Taylor series for |D^2| < 1)."""
    d2, t = np.broadcast_arrays(np.asarray(d2, dtype=complex), np.asarray(t, dtype=float))
    out = np.empty(d2.shape, dtype=complex)
    small = np.abs(d2) < 1.0
    if np.any(small):
        out[small] = _G_small(d2[small], t[small], odd)
    big = ~small
    if np.any(big):
        fp = t[big] if odd else 1.0
        out[big] = (fp - _E(np.sqrt(d2[big]), t[big], odd)) / d2[big]
    return out


def _H(d2, d0sq, kap, t, odd, strip):
    """The pressure term of mode q after the closed-form part is taken out.

    ``strip`` rows (1-D strip solution summed in closed form): ``-E(D, t) / D^2``; other rows
    (static part summed, Kummer): ``G(D, t) - F_p(t) / D0^2``.
    """
    d2, d0sq, kap, t, strip = np.broadcast_arrays(d2, d0sq, kap, t, strip)
    out = np.empty(d2.shape, dtype=complex)
    if np.any(strip):
        s = strip
        out[s] = -_E(np.sqrt(d2[s]), t[s], odd) / d2[s]
    fp = t if odd else np.ones_like(t)
    small = ~strip & (np.abs(d2) < 1.0)
    if np.any(small):
        s = small
        out[s] = _G_small(d2[s], t[s], odd) - fp[s] / d0sq[s]
    big = ~strip & ~small
    if np.any(big):
        b = big
        out[b] = fp[b] * kap[b] / (d2[b] * d0sq[b]) - _E(np.sqrt(d2[b]), t[b], odd) / d2[b]
    return out


def _int_direct(d2, odd):
    """int_{-1}^{1} F_p G dp (no subtraction)."""
    out = np.empty_like(d2)
    small = np.abs(d2) < 1.0
    if np.any(small):
        z = d2[small]
        num = _taylor(z, _INT_ODD if odd else _INT_EVEN)
        out[small] = num / _taylor(z, _SINHC if odd else _COSH)
    big = ~small
    if np.any(big):
        z = d2[big]
        d = np.sqrt(z)
        e2 = np.exp(-2.0 * d)
        if odd:
            coth = (1.0 + e2) / (1.0 - e2)
            out[big] = (2.0 / 3.0 - 2.0 * coth / d + 2.0 / z) / z
        else:
            tanh = (1.0 - e2) / (1.0 + e2)
            out[big] = 2.0 * (1.0 - tanh / d) / z
    return out


def _int_corrected(d2, d0sq, kap, odd):
    """int F_p G dp - m_p / D0^2 (m_p = int F_p^2), for |D^2| >= 1/2, cancellation-free."""
    d = np.sqrt(d2)
    e2 = np.exp(-2.0 * d)
    if odd:
        coth = (1.0 + e2) / (1.0 - e2)
        return (2.0 / 3.0) * kap / (d2 * d0sq) - 2.0 * coth / (d2 * d) + 2.0 / (d2 * d2)
    tanh = (1.0 - e2) / (1.0 + e2)
    return 2.0 * (kap / (d2 * d0sq) - tanh / (d2 * d))


# --------------------------------------------------------------------------------------------
# Modes


def _mode_coefficients(q, odd_m):
    """c_q of F_m = sum c_q phi_q: F_m = 1 (q odd, cos) or F_m = m (q even, sin)."""
    qi = q.astype(np.int64)
    if odd_m:
        sign = np.where((qi // 2) % 2 == 1, 1.0, -1.0)  # (-1)^(q/2+1)
    else:
        sign = np.where(((qi - 1) // 2) % 2 == 0, 1.0, -1.0)  # (-1)^((q-1)/2)
    return 4.0 * sign / (q * math.pi)


def _phi(q, m, odd_m):
    arg = _HALF_PI * q * m
    return np.sin(arg) if odd_m else np.cos(arg)


def _first_q(odd_m):
    return 2 if odd_m else 1


def _kummer_start(kap_abs, beta, odd_m):
    """Smallest q of the mode parity with D0_q^2 >= max(2 |kappa'|, 1)."""
    q1 = _first_q(odd_m)
    qmin = np.sqrt(np.maximum(2.0 * kap_abs, 1.0) / beta) / _HALF_PI
    k = np.ceil(np.maximum(qmin - q1, 0.0) / 2.0)
    return q1 + 2.0 * k


def _tail_sums(qn, p):
    """Bound of sum_{q = Q, Q+2, ...} q^-p: Q^-p + 1/(2 (p-1) Q^(p-1))."""
    return qn**-p + 1.0 / (2.0 * (p - 1) * qn ** (p - 1))


def _tail_factors(qn, kap, beta, kap_abs=None):
    """theta, rho, r_Q of the tail bounds at the next term Q (requires D0_Q^2 > |kappa'|).

    For q >= Q: |D_q^2| >= theta D0_q^2 and Re D_q >= rho D0_q (Re sqrt z >= sqrt Re z).
    ``kap_abs``: ``|kappa'|`` if the caller has it.
    """
    d0sq = beta * (_HALF_PI * qn) ** 2
    # for Q >= Q0 (D0_Q^2 >= 2 |kappa'|) theta, rho^2 >= 1/2; the clip only touches the
    # entries with Q < Q0, which are not tested against the bound
    theta = np.maximum(1.0 - (np.abs(kap) if kap_abs is None else kap_abs) / d0sq, 0.5)
    rho = np.sqrt(np.maximum(1.0 - np.maximum(kap.real, 0.0) / d0sq, 0.5))
    r_q = np.sqrt(d0sq) * rho
    return theta, rho, r_q


def _blocks(q1, max_terms):
    """Blocks of q values (same parity as q1), growing from 64 to 4096 terms."""
    start, size, used = q1, 64, 0
    while used < max_terms:
        n = min(size, max_terms - used)
        yield start + 2.0 * np.arange(n)
        start += 2 * n
        used += n
        size = min(2 * size, 4096)


def _warn_truncation(what, n_terms, bound, tol, stacklevel):
    """Warn of a cut series; ``stacklevel`` counts the frames of the public function's call."""
    warnings.warn(
        f"{what}: series cut at the cap of {n_terms} terms with tail bound "
        f"{bound:.3e} (relative) > tol = {tol:.1e}; raise max_terms or loosen tol",
        SeriesTruncationWarning,
        stacklevel=stacklevel,  # the caller of the public function
    )


# --------------------------------------------------------------------------------------------
# Series cores (flat arrays; Lambda, kappa per entry)


def _block_constants(q1, beta, odd_m, max_terms):
    """The blocks of :func:`_blocks` with what depends on the block alone: ``(q, D0_q^2,
    c_q^2, Q)``, ``Q`` the next term. Values as computed in :func:`modal_integral` before
    (the same operations on the same numbers), kept for the last few panels (``beta``):
    a sweep over frequencies calls the series thousands of times with the same blocks.
    Thread-safe: a block joins the cache only as its next entry, under a lock."""
    key = (q1, beta, odd_m, max_terms)
    with _BLOCK_LOCK:
        cached = _BLOCK_CACHE.get(key)
        if cached is None:
            if len(_BLOCK_CACHE) >= _BLOCK_CACHE_PANELS:
                _BLOCK_CACHE.clear()
            cached = _BLOCK_CACHE[key] = []
    n_terms = 0
    for i, q in enumerate(_blocks(q1, max_terms)):
        if i < len(cached):  # the list only grows (or is dropped whole from the dict)
            block = cached[i]
        else:
            block = (q, beta * (_HALF_PI * q) ** 2, _mode_coefficients(q, odd_m) ** 2,
                     q[-1] + 2.0)
            for a in block[:3]:
                a.flags.writeable = False
            if n_terms < _BLOCK_CACHE_TERMS:
                with _BLOCK_LOCK:
                    if len(cached) == i:
                        cached.append(block)
        n_terms += q.size
        yield block


#: Panels (``(q1, beta, odd_m, max_terms)``) and terms per panel of :func:`_block_constants`.
_BLOCK_CACHE_PANELS, _BLOCK_CACHE_TERMS = 16, 8192
_BLOCK_CACHE: dict[tuple, list] = {}
_BLOCK_LOCK = threading.Lock()


def _block_values(d2, d0sq, k, kt, q, q0t, odd_p):
    """``int F_p G dp`` (minus ``m_p / D0_q^2`` from ``Q0`` on) of one block: rows ``kt``
    (kappa'), columns ``q``; ``d2 = D0_q^2 - kappa'``, ``k = kt[:, None]``.

    Where the whole block is at or beyond every row's ``Q0`` (the usual case: ``Q0`` is the
    first q unless ``|kappa'|`` is large), the corrected form on the flat block directly;
    else the two forms by mask (:func:`_block_values_masked`). Both evaluate each entry by
    the same operations on the same contiguous 1-D operands: the same numbers."""
    if q0t.size and q[0] < q0t.max():
        return _block_values_masked(d2, d0sq, k, q, q0t, odd_p)
    rows = kt.size
    dd = d0sq if rows == 1 else np.tile(d0sq, rows)
    kk = kt.repeat(q.size)
    return _int_corrected(d2.ravel(), dd, kk, odd_p).reshape(d2.shape)


def _block_values_masked(d2, d0sq, k, q, q0t, odd_p):
    """:func:`_block_values` entry by entry: the direct form below each row's ``Q0``."""
    direct = q[None, :] < q0t[:, None]
    val = np.empty(d2.shape, dtype=complex)
    if np.any(direct):
        val[direct] = _int_direct(d2[direct], odd_p)
    corr = ~direct
    if np.any(corr):
        dd = np.broadcast_to(d0sq, d2.shape)
        kk = np.broadcast_to(k, d2.shape)
        val[corr] = _int_corrected(d2[corr], dd[corr], kk[corr], odd_p)
    return val


def modal_integral(K2, lam, l_m, l_p, odd_m, odd_p, tol, max_terms, what):
    """iint F_m(m) F_p(p) P dm dp for a_m P_mm + a_p P_pp + K^2 P = -Lambda F_m F_p.

    ``a = 1/l^2``; all co-ordinates scaled to [-1, 1]. Flat arrays K2, lam.
    """
    beta = (l_p / l_m) ** 2
    kap = K2 * l_p**2
    pref = lam * l_p**2
    m_p = 2.0 / 3.0 if odd_p else 2.0
    q0 = _kummer_start(np.abs(kap), beta, odd_m)
    # m_p sum_{q >= Q0} c_q^2 / D0_q^2 = m_p 64/(pi^4 beta) sum q^-4, sum = zeta(4, Q0/2)/16
    tail0 = m_p * 64.0 / (math.pi**4 * beta) * zeta(4.0, q0 / 2.0) / 16.0
    acc = np.zeros(kap.shape, dtype=complex)
    todo = np.arange(kap.size)
    n_used, last = 0, None
    b2, b32 = beta * _HALF_PI**2, (beta * _HALF_PI**2) ** 1.5
    kabs = np.abs(kap)
    # the rows still summed; while that is all of them (a scalar omega: always), the arrays
    # themselves instead of copies by index (the same numbers)
    kt, kabs_t, q0t, tail0_t = kap, kabs, q0, tail0
    for q, d0sq, c2, qn in _block_constants(_first_q(odd_m), beta, odd_m, max_terms):
        full = todo.size == kap.size
        if not full:
            kt, kabs_t, q0t, tail0_t = kap[todo], kabs[todo], q0[todo], tail0[todo]
        k = kt[:, None]
        d2 = d0sq[None, :] - k
        block = _block_values(d2, d0sq, k, kt, q, q0t, odd_p) @ c2
        if full:
            acc += block
            acc_t = acc
        else:
            acc[todo] += block
            acc_t = acc[todo]
        n_used += q.size
        # tail bound for q >= Q (valid once Q >= Q0, where D0_Q^2 >= 2|kappa'|)
        theta, _, r_q = _tail_factors(qn, kt, beta, kabs_t)
        coth_r = 1.0 / np.tanh(r_q)
        if odd_p:
            a6 = ((2.0 / 3.0) * kabs_t / theta + 2.0 / theta**2) / b2**2
            a5 = 2.0 * coth_r / (theta**1.5 * b32)
        else:
            a6 = 2.0 * kabs_t / (theta * b2**2)
            a5 = 2.0 * coth_r / (theta**1.5 * b32)
        bound = 16.0 / math.pi**2 * (a6 * _tail_sums(qn, 6) + a5 * _tail_sums(qn, 5))
        total = np.abs(acc_t + tail0_t)
        valid = qn >= q0t
        ok = valid & (bound <= tol * total)
        last = (valid, bound, total, ok)
        if ok.all():
            todo = todo[:0]
            break
        if ok.any():
            todo = todo[~ok]
    if todo.size:
        valid, bound, total, ok = last
        rel = np.where(valid, bound / np.maximum(total, 1e-300), np.inf)
        _warn_truncation(what, n_used, float(np.max(rel[~ok])), tol, 7)
    return pref * (acc + tail0)


def _strip_conditioning(kap, beta, odd_m):
    """min_q |D_q^2| / D0_q^2 = min_q |1 - kappa' / D0_q^2| (D0_q^2 increases with q).

    Its inverse is the cancellation factor of the strip form near a resonance ``D_q^2 = 0``.
    """
    q1 = _first_q(odd_m)
    qs = np.sqrt(np.maximum(kap.real, 0.0) / beta) / _HALF_PI
    k = np.floor(np.maximum(qs - q1, 0.0) / 2.0)
    best = np.full(kap.shape, np.inf)
    for j in (0.0, 1.0):
        d0sq = beta * (_HALF_PI * (q1 + 2.0 * (k + j))) ** 2
        best = np.minimum(best, np.abs(1.0 - kap / d0sq))
    return best


def first_mode_amplitude(K2, lam, l_m, l_p, odd_m):
    """|P_1| on the centre line ``t = 0`` of the first mode: the pressure scale of the tail test."""
    q1 = float(_first_q(odd_m))
    d0sq = (l_p / l_m) ** 2 * (_HALF_PI * q1) ** 2
    d2 = d0sq - K2 * l_p**2
    g0 = _G(d2, np.zeros(d2.shape), False)
    c1 = 4.0 / (q1 * math.pi)
    return np.abs(lam * l_p**2 * c1 * g0)


def pressure_series(m, t, K2, lam, scale, l_m, l_p, odd_m, odd_p, tol, max_terms, what):
    """P(m, t) for a_m P_mm + a_p P_tt + K^2 P = -Lambda F_m(m) F_p(t), flat arrays.

    Closed-form part: where every |D_q^2| >= D0_q^2 / 100 the 1-D strip solution
    ``sum_q c_q phi_q(m) / D_q^2 = (l_m/l_p)^2 G(nu, m)``, ``nu^2 = -K^2 l_m^2``, leaving
    terms that decay like ``exp(-q lambda)``; elsewhere (within 1 % of a strip resonance
    ``D_q^2 = 0``, where that would cancel) its static part ``u_0(m)``, leaving
    ``q^-5 + exp(-q lambda) q^-3``.
    """
    beta = (l_p / l_m) ** 2
    kap = K2 * l_p**2
    pref = lam * l_p**2
    fp = t if odd_p else np.ones_like(t)
    strip = _strip_conditioning(kap, beta, odd_m) >= 1e-2
    u0 = m * (1.0 - m * m) / 6.0 if odd_m else (1.0 - m * m) / 2.0
    base = lam * l_m**2 * fp * u0  # (Lambda / a_m) F_p u_0(m)
    if np.any(strip):
        s = strip
        base[s] = lam[s] * l_m**2 * fp[s] * _G(-K2[s] * l_m**2, m[s], odd_m)
    acc = np.zeros(m.shape, dtype=complex)
    mag = np.abs(base)  # for the rounding estimate
    q0 = _kummer_start(np.abs(kap), beta, odd_m)
    delta = 1.0 - np.abs(t)
    sb = math.sqrt(beta)
    todo = np.arange(m.size)
    n_used, worst = 0, 0.0
    for q in _blocks(_first_q(odd_m), max_terms):
        k = kap[todo][:, None]
        d0sq = beta * (_HALF_PI * q) ** 2
        h = _H(d0sq[None, :] - k, d0sq[None, :], k, t[todo][:, None], odd_p,
               strip[todo][:, None])
        terms = (_mode_coefficients(q, odd_m)[None, :] * _phi(q, m[todo][:, None], odd_m)) * h
        acc[todo] += pref[todo] * terms.sum(axis=1)
        mag[todo] += np.abs(pref[todo]) * np.abs(terms).sum(axis=1)
        n_used += q.size
        # tail bound for q >= Q (valid once Q >= Q0, where D0_Q^2 >= 2|kappa'|)
        qn = q[-1] + 2.0
        kt = kap[todo]
        theta, rho, r_q = _tail_factors(qn, kt, beta)
        lam_q = sb * _HALF_PI * rho * delta[todo]  # Re D_q (1 - |t|) >= q lam_q
        a5 = np.where(strip[todo], 0.0, np.abs(kt) / (theta * (beta * _HALF_PI**2) ** 2))
        a3 = 2.0 / (-np.expm1(-2.0 * r_q) * theta * beta * _HALF_PI**2)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            geo = qn**-3.0 * np.exp(-qn * lam_q) / -np.expm1(-2.0 * lam_q)
        geo = np.where(lam_q > 0, geo, np.inf)
        t3 = np.minimum(geo, _tail_sums(qn, 3))
        bound = np.abs(pref[todo]) * (4.0 / math.pi) * (a5 * _tail_sums(qn, 5) + a3 * t3)
        ref = np.maximum(np.abs(base[todo] + acc[todo]), scale[todo])
        valid = qn >= q0[todo]
        ok = valid & (bound <= tol * ref)
        rel = np.where(valid, bound / np.maximum(ref, 1e-300), np.inf)
        worst = float(np.max(rel[~ok])) if np.any(~ok) else 0.0
        todo = todo[~ok]
        if todo.size == 0:
            break
    if todo.size:
        _warn_truncation(what, n_used, worst, tol, 6)
    out = base + acc
    rounding = 8.0 * _EPS * mag / np.maximum(np.maximum(np.abs(out), scale), 1e-300)
    if np.any(rounding > tol):
        warnings.warn(
            f"{what}: the requested tol = {tol:.1e} is below the estimated rounding error "
            f"{np.max(rounding):.1e} (relative) of the series",
            SeriesTruncationWarning,
            stacklevel=5,
        )
    return out
