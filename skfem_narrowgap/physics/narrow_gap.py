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

import cmath
from enum import StrEnum
from fractions import Fraction
from math import comb, factorial

import numpy as np

from .._checks import as_number_array, check_nonnegative, check_positive
from .gas import check_gas
from .parameters import gap_validity_warnings
from .rarefaction import Rarefaction, poiseuille_flow_factor, slip_average

__all__ = [
    "B",
    "polytropic_constant",
    "effective_speed_of_sound",
    "Model",
    "gap_coefficients",
    "gap_scalars",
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
_EXP_I_PI_4 = complex(np.sqrt(0.5), np.sqrt(0.5))  # sqrt(i)


def _one_minus_tanhc(x) -> np.ndarray:
    """``1 - tanh(x)/x`` of a complex array ``x``, without overflow or cancellation.

    The function is even in ``x``: ``x`` is replaced by ``-x`` where ``Re x < 0``. A power
    series in ``x^2`` for ``|x| < 1/2``; above, ``tanh x = (1 - t)/(1 + t)`` with
    ``t = exp(-2x)``, ``|t| <= 1`` (it underflows harmlessly to 0 for ``Re x > 373``, where
    ``B = 1 - 1/x`` exactly in floating point). ``x`` itself is never squared there, so every
    finite ``x`` gives a finite result (away from the poles ``x = i pi (k + 1/2)``).
    """
    x = np.asarray(x, dtype=complex)
    x = np.where(x.real < 0, -x, x)
    small = np.abs(x) < _SERIES_RADIUS
    # each branch on a flat copy of its entries; where all entries take one branch, on the
    # flat array itself (the same operations on the same contiguous 1-D operands)
    n_small = np.count_nonzero(small)
    if n_small == 0:
        return _tanhc_large(x.reshape(-1)).reshape(x.shape)
    if n_small == x.size:
        return _tanhc_small(x.reshape(-1)).reshape(x.shape)
    out = np.empty_like(x)
    out[small] = _tanhc_small(x[small])
    big = ~small
    out[big] = _tanhc_large(x[big])
    return out


def _tanhc_small(x: np.ndarray) -> np.ndarray:
    """``1 - tanh(x)/x`` for ``|x| < 1/2`` (1-D): -(c_2 x^2 + c_3 x^4 + ...) by Horner."""
    z = x**2
    acc = np.zeros_like(z)
    for c in _TANH_OVER_X[:0:-1]:
        acc = acc * z + c
    return -acc * z


def _tanhc_large(x: np.ndarray) -> np.ndarray:
    """``1 - tanh(x)/x`` for ``|x| >= 1/2``, ``Re x >= 0`` (1-D), from ``t = exp(-2x)``."""
    t = np.exp(-2.0 * x)  # |t| <= 1
    return 1.0 - (1.0 - t) / ((1.0 + t) * x)


def _B_complex(beta2) -> np.ndarray:
    """B as a function of ``beta^2 = i s^2`` (any complex value): analytic continuation.

    B depends on ``beta^2`` only (it is even in ``beta``): it is a meromorphic function of
    ``beta^2`` -- of omega -- with no branch cut, so the choice of the root
    ``x = sqrt(beta^2) / 2`` (the principal one, ``Re x >= 0``) does not matter.
    """
    return _one_minus_tanhc(np.sqrt(np.asarray(beta2, dtype=complex)) / 2.0)


def _shear_argument(name: str, s) -> np.ndarray:
    """Validate a shear wave number: real and >= 0, or complex and finite."""
    arr = as_number_array(name, s)
    if np.iscomplexobj(arr):
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite, got {s!r}")
        return arr.astype(complex)
    check_nonnegative(name, s)
    return arr.astype(float)


def _B_of_s(s: np.ndarray) -> np.ndarray:
    """B from ``x = s sqrt(i) / 2`` directly (no ``s^2``: no overflow for huge s)."""
    return _one_minus_tanhc(np.asarray(s) * (_EXP_I_PI_4 / 2.0))


def B(s):
    """Viscous function B(s) of the narrow gap equation (eq. 8).

    ``B(s) = 1 + 2 (1 - cosh(s sqrt(i))) / (s sqrt(i) sinh(s sqrt(i)))``: the mean over the gap
    of the in-plane velocity profile divided by the inviscid velocity.

    Parameters
    ----------
    s : float, complex or array_like
        Shear wave number ``s = h_0 sqrt(rho_0 omega / mu)``, dimensionless: real and >= 0,
        or complex (finite) for a complex frequency. B depends on ``s^2`` only, so any root
        ``s`` of ``h_0^2 rho_0 omega / mu`` gives the same, analytically continued, value.

    Returns
    -------
    complex or ndarray of complex
        B(s). Limits: ``B -> i s^2 / 12`` for ``s -> 0`` (eq. 11, Reynolds),
        ``B -> 1 - sqrt(2) (1 - i) / s`` for ``s -> oo`` (eq. 12). Accurate to about 1e-15
        relative for every finite s up to the largest float (a series below s = 1,
        ``tanh`` from ``exp(-s sqrt(2 i))`` above; ``s^2`` is never formed there, so
        s >= 1e155 gives ``1 - sqrt(2) (1 - i) / s``, not NaN).

    Raises
    ------
    TypeError
        ``s`` is not a number (a string, a bool, None).
    ValueError
        A real ``s`` is negative, NaN or infinite, or a complex ``s`` is not finite.

    Notes
    -----
    Time convention ``exp(i omega t)``: Im B > 0 for real s > 0, the viscous loss.
    """
    s = _shear_argument("s (shear wave number)", s)
    out = _B_of_s(s)
    return out[()] if out.ndim == 0 else out


def _n_from_B(B_s_sigma, gamma):
    return 1.0 / (1.0 - (gamma - 1.0) / gamma * B_s_sigma)


def _check_gamma(gamma) -> None:
    arr = as_number_array("gamma", gamma)
    if np.iscomplexobj(arr) or not np.all(np.isfinite(arr)) or not np.all(arr > 1.0):
        raise ValueError(f"gamma must be > 1 (valid range: (1, inf)), got {gamma!r}")


def polytropic_constant(s, sigma: float, gamma: float):
    """Complex polytropic constant n (eq. 9): ``n = [1 - (gamma - 1)/gamma B(s sigma)]^-1``.

    Parameters
    ----------
    s : float, complex or array_like
        Shear wave number, dimensionless: real and >= 0, or complex for a complex frequency
        (continued analytically as in :func:`B`; ``n`` depends on ``s^2`` only, and
        :func:`gap_coefficients` gives the same n for complex omega).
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

    Raises
    ------
    TypeError
        ``s``, ``sigma`` or ``gamma`` is not a number.
    ValueError
        ``s`` out of range (see :func:`B`), ``sigma <= 0`` or ``gamma <= 1``.
    """
    s = _shear_argument("s (shear wave number)", s)
    check_positive("sigma", sigma)
    _check_gamma(gamma)
    out = _n_from_B(_B_of_s(s * sigma), gamma)
    return out[()] if np.ndim(out) == 0 else out


def effective_speed_of_sound(s, sigma: float, gamma: float, c0: float):
    """Complex effective speed of sound (eq. 14): ``c_eff = c_0 sqrt(n B(s) / gamma)``, m/s.

    Parameters
    ----------
    s : float, complex or array_like
        Shear wave number, dimensionless, >= 0 (or complex, see :func:`B`).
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
    def _missing_(cls, value):
        """``Model("Viscothermal")`` as :meth:`parse` takes it (any case)."""
        if isinstance(value, str):
            for m in cls:
                if m.value == value.lower():
                    return m
        return None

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
    check_gas(gas)
    return np.asarray(h0) * np.sqrt(gas.density * np.asarray(omega) / gas.viscosity)


def gap_coefficients(omega, h0, gas, model: Model | str = Model.VISCOTHERMAL, *,
                     rarefaction: Rarefaction | str | None = None, warn: bool = True):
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
    rarefaction : None, str or Rarefaction
        ``None`` (default): no-slip, isothermal walls (eq. 6). ``"slip"``: first-order
        velocity slip and temperature jump (:mod:`~skfem_narrowgap.physics.slip`; Reynolds:
        ``B = i s^2 (1 + 6 c_v Kn) / 12``). ``"transition"``: the Reynolds model with
        Veijola's flow factor, ``B = i s^2 Q_pr(Kn) / 12``. ``Kn = l / h0`` at each h0; see
        :class:`~skfem_narrowgap.physics.rarefaction.Rarefaction`.
    warn : bool
        Warn (:class:`~skfem_narrowgap._checks.ModelValidityWarning`, pointing at the calling
        line) for each number outside the model's range: the reduced frequency
        ``k = |omega| h0 / c0`` above 0.1 and the Knudsen number above the range of
        ``rarefaction`` (0.01 without slip, 0.1 slip, 10 transition) -- the check of
        :func:`~skfem_narrowgap.physics.parameters.gap_validity_warnings` that ``GapFE``
        makes (the narrowness needs the panel: ``GapFE`` and the rigid-panel series check it).
        ``False`` for callers that check once themselves (``GapFE`` per gap and sweep).

    Returns
    -------
    B, n : complex or ndarray
        Viscous function and polytropic constant, broadcast over omega and h0.

    Raises
    ------
    TypeError
        ``omega`` or ``h0`` is not a number (a string such as ``"5"``, a bool, None).
    ValueError
        ``omega`` is zero, not finite, or real and negative; ``h0`` is not > 0; ``model`` is
        unknown; ``rarefaction`` is unknown, or ``"transition"`` with a model other than
        ``"reynolds"``.

    Notes
    -----
    B and n are functions of ``beta^2`` (linear in omega) and meromorphic: B has its poles on
    the positive imaginary omega axis (those of ``tanh(beta / 2)``), n where
    ``B(s sigma) = gamma / (gamma - 1)``; there is no branch cut anywhere, in particular not
    along the negative real omega axis. They obey the reflection symmetry of a real-valued
    time response, ``B(-conj(omega)) = conj(B(omega))`` (and the same for n): for
    Re omega < 0 -- the mirror image of the physical, Re omega > 0, half-plane -- Im B < 0 on
    both sides of the negative real axis (``omega = -1 +/- 1e-30j`` rad/s give the same B, the
    conjugate of B at omega = 1 rad/s). That is the analytic continuation, not a wrong branch;
    eigenvalue searches need only Re omega >= 0.
    """
    model = Model.parse(model)
    rare = Rarefaction.parse(rarefaction)
    if rare is not None and rare.kind == "transition" and model is not Model.REYNOLDS:
        raise ValueError(f"rarefaction 'transition' needs model 'reynolds' (the flow factor "
                         f"fits steady Poiseuille flow, s -> 0), got model {model.value!r}; "
                         "use rarefaction 'slip' with the other models")
    as_number_array("omega", omega)  # TypeError for "5", True, None
    check_positive("h0", h0, "m")
    check_gas(gas)
    om = np.asarray(omega, dtype=complex)
    z = complex(om) if om.ndim == 0 else None  # a scalar checked as a Python complex
    if (not cmath.isfinite(z) or z == 0) if z is not None else (
            not np.isfinite(om).all() or (om == 0).any()):
        raise ValueError(f"omega must be finite and nonzero (rad/s), got {omega!r}")
    if (z.imag == 0 and z.real < 0) if z is not None else (
            (om.imag == 0).all() and (om.real < 0).any()):
        raise ValueError(f"omega must be > 0 rad/s for a harmonic response, got {omega!r}")
    if warn:
        gap_validity_warnings(h0, None, gas, np.abs(om) / (2 * np.pi), stacklevel=2,
                              rarefaction=rare)
    beta2 = 1j * om * gas.density * np.asarray(h0, dtype=float) ** 2 / gas.viscosity
    one = np.ones_like(beta2) if model is not Model.VISCOTHERMAL else None
    Bt = None  # B(s sigma) of the temperature problem, viscothermal model only
    if model is Model.INVISCID:
        Bv, n = one, gas.gamma * one
    elif model is Model.REYNOLDS:
        Bv, n = beta2 / 12.0, one
    else:
        Bv = _B_complex(beta2)
        if model is Model.VISCOTHERMAL:
            Bt = _B_complex(beta2 * gas.sigma**2)
            n = _n_from_B(Bt, gas.gamma)
        elif model is Model.ISOTHERMAL:
            n = one
        else:
            n = gas.gamma * one
    if rare is not None:
        Bv, n = _rarefied(beta2, np.asarray(h0, dtype=float), gas, model, rare, Bv, n, Bt)
    if Bv.ndim == 0:
        return Bv[()], n[()]
    return Bv, n


def gap_scalars(omega, h0, gas, model: Model | str = Model.VISCOTHERMAL, *,
                rarefaction: Rarefaction | str | None = None, warn: bool = True):
    r"""The two complex scalars of a uniform gap in the symmetric coupled operator,
    :math:`G(\omega) = g_K (K_a + R) + g_M M_a` (the gap rows divided by
    :math:`\omega^2 \rho_0`; :mod:`skfem_narrowgap.coupled.panel`):

    .. math:: g_K = \frac{h_0 B}{\omega^2 \rho_0}, \qquad g_M = -\frac{h_0}{n p_0},

    ``g_K`` in m^4 s^2/kg, ``g_M`` in m/Pa, with B and n of :func:`gap_coefficients` (same
    parameters: ``omega`` in rad/s, real or complex, ``exp(i omega t)``; ``h0`` in m; any
    model option and rarefaction; ``warn`` as there). With them a user's own assembly of
    the gap forms (:func:`~skfem_narrowgap.fe.forms.gap_stiffness`,
    :func:`~skfem_narrowgap.fe.forms.gap_mass`,
    :func:`~skfem_narrowgap.fe.forms.wall_coupling`) gives the package's coupled operator.

    Returns
    -------
    g_K, g_M : complex or ndarray
        Broadcast over omega and h0.
    """
    Bv, n = gap_coefficients(omega, h0, gas, model, rarefaction=rarefaction, warn=False)
    if warn:
        gap_validity_warnings(h0, None, gas, np.abs(np.asarray(omega)) / (2 * np.pi),
                              stacklevel=2, rarefaction=rarefaction)
    omega = np.asarray(omega) if np.ndim(omega) else omega
    a_K, a_M = h0 * Bv, h0 * gas.density / (n * gas.mean_pressure)
    return a_K / (omega**2 * gas.density), -a_M / gas.density


def _rarefied(beta2, h0, gas, model, rare, Bv, n, Bt):
    """(B, n) with wall slip (``docs/theory.rst``, "Rarefied gas") from the no-slip pair
    (and the no-slip B(s sigma) ``Bt`` of the viscothermal model)."""
    kn = gas.mean_free_path() / h0
    if model is Model.REYNOLDS:
        return Bv * poiseuille_flow_factor(kn, rare, warn=False), n
    if model is Model.INVISCID:  # slug flow: slip changes nothing
        return Bv, n
    a_v, a_t = rare.slip_lengths(kn, gas)
    Bv = slip_average(Bv, beta2 / 4.0 * (1.0 - Bv), a_v)  # y = x tanh x = x^2 (1 - B)
    if model is Model.VISCOTHERMAL:
        bt2 = beta2 * gas.sigma**2
        n = _n_from_B(slip_average(Bt, bt2 / 4.0 * (1.0 - Bt), a_t), gas.gamma)
    return Bv, n
