"""The narrow gap functions: B(s) (eq. 8), the polytropic constant n (eq. 9), the effective
speed of sound (eq. 14), and the model options that switch viscous and thermal effects off.

Plain functions of scalars and arrays: no meshes here. Time dependence ``exp(i omega t)``.

Derivation of B. With ``beta = s sqrt(i)`` and ``zeta = z - 1/2``, the in-plane momentum
equation (5a) with no-slip walls (6) gives the velocity profile
``u(z) = u_inv [1 - cosh(beta zeta) / cosh(beta / 2)]``, where ``u_inv`` is the inviscid
velocity; its mean over the gap is ``u_inv B`` with

    B(s) = 1 - tanh(x) / x,   x = beta / 2 = s exp(i pi / 4) / 2,

which equals eq. (8) (``2 (1 - cosh beta) / (beta sinh beta) = -tanh(beta/2) / (beta/2)``).
B depends on ``x^2 = i s^2 / 4`` only, so it continues analytically to complex frequencies.
"""

from __future__ import annotations

from enum import StrEnum
from fractions import Fraction
from math import comb, factorial

import numpy as np

from .._checks import check_nonnegative, check_positive

__all__ = [
    "B",
    "polytropic_constant",
    "effective_speed_of_sound",
    "Model",
    "gap_coefficients",
    "shear_wave_number",
]

# Series of tanh(x)/x = sum_{n>=1} c_n x^(2n-2), c_n = 2^(2n) (2^(2n)-1) B_2n / (2n)!.
# Terms decay like (2|x|/pi)^(2n); at |x| < 1/2 twenty terms leave < 1e-19 relative.
# Bernoulli numbers are computed exactly (rational arithmetic): scipy.special.bernoulli
# carries relative errors of 1e-12 already at B_4.
_N_SERIES = 20


def _bernoulli_numbers(n_max: int) -> list[Fraction]:
    """Exact B_0..B_n_max from sum_{k<m+1} C(m+1, k) B_k = 0."""
    b = [Fraction(1)]
    for m in range(1, n_max + 1):
        b.append(-sum(comb(m + 1, k) * b[k] for k in range(m)) / Fraction(m + 1))
    return b


_BERN = _bernoulli_numbers(2 * _N_SERIES)
_TANH_OVER_X = np.array(
    [
        float(2 ** (2 * n) * (2 ** (2 * n) - 1) * _BERN[2 * n] / factorial(2 * n))
        for n in range(1, _N_SERIES + 1)
    ]
)
_SERIES_RADIUS = 0.5


def _one_minus_tanhc(x2: np.ndarray) -> np.ndarray:
    """``1 - tanh(x)/x`` as a function of ``x2 = x^2`` (complex array), without overflow or
    cancellation: a power series for ``|x| < 1/2``, ``tanh`` from ``exp(-2x)`` above."""
    x2 = np.asarray(x2, dtype=complex)
    out = np.empty_like(x2)
    small = np.abs(x2) < _SERIES_RADIUS**2
    if np.any(small):
        z = x2[small]
        # -(c_2 x^2 + c_3 x^4 + ...) by Horner in x^2
        acc = np.zeros_like(z)
        for c in _TANH_OVER_X[:0:-1]:
            acc = acc * z + c
        out[small] = -acc * z
    big = ~small
    if np.any(big):
        x = np.sqrt(x2[big])  # principal root: Re x >= 0
        t = np.exp(-2.0 * x)  # |t| <= 1, underflows harmlessly to 0
        tanh = (1.0 - t) / (1.0 + t)
        out[big] = 1.0 - tanh / x
    return out


def _B_complex(beta2) -> np.ndarray:
    """B as a function of ``beta^2 = i s^2`` (any complex value): analytic continuation."""
    return _one_minus_tanhc(np.asarray(beta2, dtype=complex) / 4.0)


def B(s):
    """Viscous function B(s) of the narrow gap equation (eq. 8).

    ``B(s) = 1 + 2 (1 - cosh(s sqrt(i))) / (s sqrt(i) sinh(s sqrt(i)))``: the mean over the gap
    of the in-plane velocity profile divided by the inviscid velocity.

    Parameters
    ----------
    s : float or array_like
        Shear wave number ``s = h_0 sqrt(rho_0 omega / mu)``, dimensionless, >= 0.

    Returns
    -------
    complex or ndarray of complex
        B(s). Limits: ``B -> i s^2 / 12`` for ``s -> 0`` (eq. 11, Reynolds),
        ``B -> 1 - sqrt(2) (1 - i) / s`` for ``s -> oo`` (eq. 12). Accurate to about 1e-15
        relative for every finite s (series below s = sqrt(2), overflow-free above).

    Notes
    -----
    Time convention ``exp(i omega t)``: Im B > 0, the viscous loss.
    """
    check_nonnegative("s (shear wave number)", s)
    s = np.asarray(s, dtype=float)
    out = _B_complex(1j * s**2)
    return out[()] if out.ndim == 0 else out


def _n_from_B(B_s_sigma, gamma):
    return 1.0 / (1.0 - (gamma - 1.0) / gamma * B_s_sigma)


def polytropic_constant(s, sigma: float, gamma: float):
    """Complex polytropic constant n (eq. 9): ``n = [1 - (gamma - 1)/gamma B(s sigma)]^-1``.

    Parameters
    ----------
    s : float or array_like
        Shear wave number, dimensionless, >= 0.
    sigma : float
        Square root of the Prandtl number, > 0.
    gamma : float
        Ratio of specific heats, > 1.

    Returns
    -------
    complex or ndarray
        n; ``n -> 1`` (isothermal) for ``s -> 0`` and ``n -> gamma`` (adiabatic) for
        ``s -> oo``. From the energy equation (5f) with isothermal walls (6): the mean density
        perturbation is ``p / n``.
    """
    check_positive("sigma", sigma)
    if not gamma > 1.0:
        raise ValueError(f"gamma must be > 1 (valid range: (1, inf)), got {gamma!r}")
    return _n_from_B(B(np.asarray(s, dtype=float) * sigma), gamma)


def effective_speed_of_sound(s, sigma: float, gamma: float, c0: float):
    """Complex effective speed of sound (eq. 14): ``c_eff = c_0 sqrt(n B(s) / gamma)``, m/s.

    Parameters
    ----------
    s : float or array_like
        Shear wave number, dimensionless, >= 0.
    sigma : float
        Square root of the Prandtl number, > 0.
    gamma : float
        Ratio of specific heats, > 1.
    c0 : float
        Undisturbed speed of sound, m/s.

    Returns
    -------
    complex or ndarray
        c_eff (principal square root), m/s. Tends to c_0 for s -> oo.
    """
    check_positive("c0", c0, "m/s")
    n = polytropic_constant(s, sigma, gamma)
    return c0 * np.sqrt(n * B(s) / gamma)


class Model(StrEnum):
    """Model options ("key options" of section 4.2): which effects the gap includes.

    ============== ===================== ==================
    option         B                     n
    ============== ===================== ==================
    viscothermal   B(s), eq. (8)         n(s sigma), eq. (9)
    isothermal     B(s)                  1
    adiabatic      B(s)                  gamma
    inviscid       1 (section 2.4)       gamma
    reynolds       i s^2 / 12 (2.3)      1
    ============== ===================== ==================
    """

    VISCOTHERMAL = "viscothermal"
    ISOTHERMAL = "isothermal"
    ADIABATIC = "adiabatic"
    INVISCID = "inviscid"
    REYNOLDS = "reynolds"

    @classmethod
    def parse(cls, value: Model | str) -> Model:
        """Return the option for ``value``; raise ``ValueError`` listing the valid names."""
        if isinstance(value, cls):
            return value
        try:
            return cls(str(value).lower())
        except ValueError:
            names = ", ".join(m.value for m in cls)
            raise ValueError(f"model must be one of {names}; got {value!r}") from None


def shear_wave_number(omega, h0, gas):
    """Shear wave number ``s = h_0 sqrt(rho_0 omega / mu)`` (eq. 4), dimensionless.

    Parameters
    ----------
    omega : float or array_like
        Angular frequency, rad/s, > 0.
    h0 : float or array_like
        Mean gap width, m, > 0.
    gas : Gas
        The gas in the gap.
    """
    check_positive("omega", omega, "rad/s")
    check_positive("h0", h0, "m")
    return np.asarray(h0) * np.sqrt(gas.density * np.asarray(omega) / gas.viscosity)


def gap_coefficients(omega, h0, gas, model: Model | str = Model.VISCOTHERMAL):
    """The pair (B, n) for a gap of width h0 at angular frequency omega.

    Parameters
    ----------
    omega : complex or array_like
        Angular frequency, rad/s. Real and > 0 for a harmonic response; complex values
        (``exp(i omega t)``, decaying for Im omega > 0) are accepted for eigenvalue searches:
        B and n are continued analytically through ``beta^2 = i omega rho_0 h_0^2 / mu``.
    h0 : float or array_like
        Mean gap width, m, > 0.
    gas : Gas
        Gas in the gap.
    model : Model or str
        Model option, see :class:`Model`.

    Returns
    -------
    B, n : complex or ndarray
        Viscous function and polytropic constant, broadcast over omega and h0.
    """
    model = Model.parse(model)
    check_positive("h0", h0, "m")
    om = np.asarray(omega, dtype=complex)
    if not np.all(np.isfinite(om)) or np.any(om == 0):
        raise ValueError(f"omega must be finite and nonzero (rad/s), got {omega!r}")
    if np.all(om.imag == 0) and np.any(om.real < 0):
        raise ValueError(f"omega must be > 0 rad/s for a harmonic response, got {omega!r}")
    beta2 = 1j * om * gas.density * np.asarray(h0, dtype=float) ** 2 / gas.viscosity
    one = np.ones_like(beta2)
    if model is Model.INVISCID:
        Bv, n = one, gas.gamma * one
    elif model is Model.REYNOLDS:
        Bv, n = beta2 / 12.0, one
    else:
        Bv = _B_complex(beta2)
        if model is Model.VISCOTHERMAL:
            n = _n_from_B(_B_complex(beta2 * gas.sigma**2), gas.gamma)
        elif model is Model.ISOTHERMAL:
            n = one
        else:
            n = gas.gamma * one
    if Bv.ndim == 0:
        return Bv[()], n[()]
    return Bv, n
