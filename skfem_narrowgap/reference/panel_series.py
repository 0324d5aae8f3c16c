"""The rigid panel motions of sections 3.1-3.3 posed to the series engine.

For :mod:`skfem_narrowgap.reference.analytical`: the input checks, the gap constants ``K^2``
and ``Q`` of ``P_xx + P_yy + K^2 P = -Q W`` (eq. 13), and for each motion ``W = w``,
``alpha xbar``, ``beta ybar`` the load ``Lambda``, the mode parities and the direction of the
modes, with which :mod:`skfem_narrowgap.reference.series` sums the loads and pressures.
"""

from __future__ import annotations

import numpy as np

from .._checks import as_number_array, check_finite, check_in_range, check_positive
from ..physics.gas import Gas
from ..physics.narrow_gap import Model, gap_coefficients
from ..physics.parameters import gap_validity_warnings
from .series import first_mode_amplitude, modal_integral, pressure_series

# Helpers of reference.analytical; no public API.
__all__: list[str] = []


# --------------------------------------------------------------------------------------------
# Input handling


def _check_common(h0, lx, ly, gas, tol, max_terms):
    check_positive("h0", h0, "m")
    check_positive("lx", lx, "m")
    check_positive("ly", ly, "m")
    if not isinstance(gas, Gas):
        raise TypeError(f"gas must be a Gas, got {gas!r}")
    check_in_range("tol", tol, 0.0, 1.0, closed="neither")
    if isinstance(max_terms, bool) or not isinstance(max_terms, (int, np.integer)) or (
        max_terms < 1
    ):
        raise ValueError(f"max_terms must be a positive integer, got {max_terms!r}")


def _gap_constants(omega, h0, gas, model, rarefaction=None):
    """K^2 (1/m^2) and Q (Pa/m^2 per m of W) of P_xx + P_yy + K^2 P = -Q W."""
    Model.parse(model)
    # TypeError for "5", True, None before the conversion to complex (which would parse "5")
    om = np.asarray(as_number_array("omega", omega), dtype=complex)
    Bv, n = gap_coefficients(om, h0, gas, model, rarefaction=rarefaction, warn=False)
    Bv, n = np.asarray(Bv), np.asarray(n)
    K2 = om**2 * gas.gamma / (gas.speed_of_sound**2 * n * Bv)
    Q = gas.density * om**2 / (np.asarray(h0, dtype=float) * Bv)
    return np.broadcast_arrays(K2, Q)


def _warn_validity(omega, h0, lx, ly, gas, rarefaction) -> None:
    """The model's validity (narrowness h0 / min(lx, ly), reduced frequency at |omega|,
    Knudsen number), warned at the line calling the public function of
    :mod:`~skfem_narrowgap.reference.analytical` (three frames up)."""
    gap_validity_warnings(h0, min(float(lx), float(ly)), gas,
                          np.abs(np.asarray(omega, dtype=complex)) / (2 * np.pi),
                          stacklevel=4, rarefaction=rarefaction)


def scalar_or_array(a):
    """A 0-d array as its scalar, any other array unchanged."""
    a = np.asarray(a)
    return a[()] if a.ndim == 0 else a


def as_amplitude(name, value):
    """A finite motion amplitude as a complex number or complex array."""
    check_finite(name, value)
    return complex(value) if np.ndim(value) == 0 else np.asarray(value, dtype=complex)


# (F_u odd, F_v odd) of the three rigid motions W = w, alpha xbar, beta ybar
_MOTIONS = {"w": (False, False), "alpha": (True, False), "beta": (False, True)}


def _modal_load(kind, K2, Q, lx, ly, tol, max_terms):
    """Load per unit amplitude (flat arrays): int P dA (w), int xbar P dA (alpha), ... (beta)."""
    odd_u, odd_v = _MOTIONS[kind]
    lam = Q * {"w": 1.0, "alpha": lx, "beta": ly}[kind]
    what = {"w": "translating_panel_force", "alpha": "rotating_panel_moment",
            "beta": "rigid_panel_loads (beta)"}[kind]
    # modes along the shorter side (l_p / l_m >= 1: larger D0_q) converge fastest
    if ly >= lx:
        val = modal_integral(K2, lam, lx, ly, odd_u, odd_v, tol, max_terms, what)
    else:
        val = modal_integral(K2, lam, ly, lx, odd_v, odd_u, tol, max_terms, what)
    # back to dimensional integrals: dA = lx ly du dv, xbar = lx u, ybar = ly v
    return val * lx * ly * {"w": 1.0, "alpha": lx, "beta": ly}[kind]


def _pressure(kind, u, v, K2, Q, lx, ly, tol, max_terms):
    """Pressure per unit amplitude at scaled points (u, v) (flat arrays, |u|, |v| <= 1)."""
    odd_u, odd_v = _MOTIONS[kind]
    lam = Q * {"w": 1.0, "alpha": lx, "beta": ly}[kind]
    what = {"w": "translating_panel_pressure", "alpha": "rotating_panel_pressure",
            "beta": "rigid_panel_pressure (beta)"}[kind]
    # pressure scale: first mode at the centre line, modes along the forcing direction
    if odd_v:  # W = beta ybar: modes along v
        l_m, l_p, odd_m = ly, lx, True
    else:
        l_m, l_p, odd_m = lx, ly, odd_u
    scale = first_mode_amplitude(K2, lam, l_m, l_p, odd_m)
    out = np.zeros(u.shape, dtype=complex)
    inside = (np.abs(u) < 1.0) & (np.abs(v) < 1.0)  # P = 0 on the edges (eq. 17)
    # per point: modes along x converge like exp(-q pi dist_y / (2 lx)), along y like
    # exp(-q pi dist_x / (2 ly)); take the faster
    along_x = inside & ((1.0 - np.abs(v)) * ly / lx >= (1.0 - np.abs(u)) * lx / ly)
    along_y = inside & ~along_x
    if np.any(along_x):
        s = along_x
        out[s] = pressure_series(u[s], v[s], K2[s], lam[s], scale[s], lx, ly, odd_u, odd_v,
                                 tol, max_terms, what)
    if np.any(along_y):
        s = along_y
        out[s] = pressure_series(v[s], u[s], K2[s], lam[s], scale[s], ly, lx, odd_v, odd_u,
                                 tol, max_terms, what)
    return out


def _points(x, y, lx, ly):
    for name, val in (("x", x), ("y", y)):
        check_finite(name, val)
        if np.iscomplexobj(np.asarray(val)):
            raise ValueError(f"{name} must be real (m), got {val!r}")
    u = np.asarray(x, dtype=float) / lx
    v = np.asarray(y, dtype=float) / ly
    slack = 1.0 + 1e-12
    if np.any(np.abs(u) > slack):
        raise ValueError(f"x must lie on the panel, |x| <= lx = {lx} m, got max |x| = "
                         f"{np.max(np.abs(x))!r}")
    if np.any(np.abs(v) > slack):
        raise ValueError(f"y must lie on the panel, |y| <= ly = {ly} m, got max |y| = "
                         f"{np.max(np.abs(y))!r}")
    return np.clip(u, -1.0, 1.0), np.clip(v, -1.0, 1.0)


def rigid_pressure(x, y, omega, h0, lx, ly, gas, model, amps, tol, max_terms,
                   rarefaction=None):
    """P (Pa) at the points (x, y) for the amplitudes ``amps`` of the motions w, alpha, beta."""
    _check_common(h0, lx, ly, gas, tol, max_terms)
    u, v = _points(x, y, lx, ly)
    K2, Q = _gap_constants(omega, h0, gas, model, rarefaction)
    _warn_validity(omega, h0, lx, ly, gas, rarefaction)
    u, v, K2, Q = np.broadcast_arrays(u, v, K2, Q)
    shape = u.shape
    uf, vf, kf, qf = (np.ravel(a) for a in (u, v, K2, Q))
    total = np.zeros(uf.shape, dtype=complex)
    for kind, amp in amps.items():
        amp_b = np.broadcast_to(np.asarray(amp, dtype=complex), shape).ravel()
        if np.all(amp_b == 0):
            continue
        total += amp_b * _pressure(kind, uf, vf, kf, qf, lx, ly, tol, max_terms)
    return scalar_or_array(total.reshape(shape))


def rigid_loads(omega, h0, lx, ly, gas, model, kinds, tol, max_terms, rarefaction=None):
    """The loads per unit amplitude of the motions ``kinds`` (w, alpha, beta), shaped like omega."""
    _check_common(h0, lx, ly, gas, tol, max_terms)
    K2, Q = _gap_constants(omega, h0, gas, model, rarefaction)
    _warn_validity(omega, h0, lx, ly, gas, rarefaction)
    shape = K2.shape
    return [_modal_load(k, K2.ravel(), Q.ravel(), lx, ly, tol, max_terms).reshape(shape)
            for k in kinds]
