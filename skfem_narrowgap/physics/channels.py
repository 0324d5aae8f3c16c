"""One channel through a plate -- a round hole or a slot -- in the low reduced frequency model:
its viscous function, polytropic constant, line constants, lumped impedance, end corrections
and transfer matrix.

Plain functions of scalars and arrays: no meshes here. SI units; time dependence
``exp(i omega t)`` (the project's convention: Im B > 0 is the viscous loss, an inertance is
``+ i omega M``). Derivation: ``docs/theory.rst``, "Channels through a plate".

The round tube of radius ``a`` (Zwikker and Kosten 1949; Tijdeman, J. Sound Vib. 39 (1975)
1; Stinson, J. Acoust. Soc. Am. 89 (1991) 550) has the viscous function

    B_tube(s) = 1 - 2 J1(k a) / (k a J0(k a)) = 1 - 2 I1(beta) / (beta I0(beta)),

``k a = sqrt(-i) s``, ``beta = s sqrt(i)``, ``s = a sqrt(rho_0 omega / mu)`` (the shear wave
number on the *radius*); the slot of half-width ``h`` has the slit's B of eq. (8),
``B(s)`` with ``s = 2 h sqrt(rho_0 omega / mu)`` (on the full width, as the gap's ``h_0``).
The mean density is ``p / (n p_0)`` with ``n = [1 - (gamma - 1)/gamma B(s sigma)]^-1`` of
the same shape. Per unit length, with ``U`` the volume velocity (m^3/s):

    -dp/dx = z U,  z = i omega rho_0 / (A B),      -dU/dx = y p,  y = i omega A / (n p_0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import ive

from .._checks import as_number_array, check_positive, warn_validity
from .gas import Gas, check_gas
from .narrow_gap import (
    _EXP_I_PI_4,
    Model,
    _B_complex,
    _check_gamma,
    _n_from_B,
    _shear_argument,
)
from .parameters import REDUCED_FREQUENCY_LIMIT
from .rarefaction import Rarefaction, knudsen_message, slip_average

__all__ = [
    "Channel",
    "tube_B",
    "tube_polytropic_constant",
    "end_correction",
    "channel_line_constants",
    "channel_impedance",
    "channel_admittance",
    "channel_transfer_matrix",
    "ASPECT_RATIO_LIMIT",
    "LUMPED_LIMIT",
]

#: The channel is shorter than its radius (half-width) beyond this ratio ``a / L``: the fully
#: developed profile of the model does not exist and the ends carry most of the impedance.
ASPECT_RATIO_LIMIT = 1.0
#: ``|Gamma L|`` above which the lumped impedance misses the channel's own wave effects
#: (relative error about ``|Gamma L|^2 / 6``): use :func:`channel_transfer_matrix`.
LUMPED_LIMIT = 0.1
#: Knudsen number up to which the no-slip walls hold (as the gap's check).
_NO_SLIP_KNUDSEN = 0.01

# series of B_tube in q = beta^2 / 4: B = sum_{k>=1} k q^k / (k!^2 (k+1)) / I0, no cancellation
_N_SERIES = 30
_K = np.arange(1, _N_SERIES + 1)
_INV_FACT2 = np.array([1.0 / math.factorial(int(k)) ** 2 for k in range(_N_SERIES + 1)])
_NUM = _INV_FACT2[1:] * _K / (_K + 1.0)
_SERIES_RADIUS = 2.0  # |beta| below: the series (|q| <= 1, terms fall like 1/k!^2)
_ASYMPTOTIC_RADIUS = 1e4  # |beta| above: the asymptotic series (ive fails near 1e12)
_ENDS = ("flanged", "unflanged", "viscous")


def _tube_B_beta(beta) -> np.ndarray:
    """``1 - 2 I1(beta) / (beta I0(beta))`` of a complex array ``beta``: a series in
    ``beta^2 / 4`` for ``|beta| < 2``, the exponentially scaled Bessel functions above."""
    beta = np.asarray(beta, dtype=complex)
    beta = np.where(beta.real < 0, -beta, beta)  # even in beta
    out = np.empty_like(beta)
    small = np.abs(beta) < _SERIES_RADIUS
    if np.any(small):
        q = beta[small] ** 2 / 4.0
        num = np.zeros_like(q)
        den = np.zeros_like(q)
        for c_num, c_den in zip(_NUM[::-1], _INV_FACT2[:0:-1], strict=True):
            num = (num + c_num) * q
            den = (den + c_den) * q
        out[small] = num / (den + 1.0)
    huge = np.abs(beta) > _ASYMPTOTIC_RADIUS
    big = ~small & ~huge
    if np.any(big):
        b = beta[big]
        out[big] = 1.0 - 2.0 * ive(1, b) / (b * ive(0, b))
    if np.any(huge):  # I1/I0 = 1 - 1/(2 beta) - 1/(8 beta^2) + O(beta^-3)
        r = 1.0 / beta[huge]
        out[huge] = 1.0 - 2.0 * r * (1.0 - r * (0.5 + 0.125 * r))
    return out


def _tube_B_complex(beta2) -> np.ndarray:
    """B_tube as a function of ``beta^2 = i s^2`` (meromorphic: any root of beta^2)."""
    return _tube_B_beta(np.sqrt(np.asarray(beta2, dtype=complex)))


def tube_B(s):
    """Viscous function of a round tube, ``B = 1 - 2 J1(k a) / (k a J0(k a))``.

    The mean over the cross-section of the axial velocity divided by the inviscid velocity
    (Zwikker and Kosten, *Sound Absorbing Materials*, 1949; Tijdeman 1975; Stinson 1991; the
    Womersley profile of oscillating pipe flow), the tube's counterpart of the slit's B(s)
    of eq. (8). ``k a = sqrt(-i) s = s exp(-i pi / 4)`` for ``exp(i omega t)``; equivalently
    ``1 - 2 I1(beta) / (beta I0(beta))``, ``beta = s sqrt(i)``.

    Parameters
    ----------
    s : float, complex or array_like
        Shear wave number on the radius, ``s = a sqrt(rho_0 omega / mu)``, dimensionless: real
        and >= 0, or complex (finite; B depends on ``s^2`` only, continued analytically).

    Returns
    -------
    complex or ndarray of complex
        B. Limits: ``i s^2 / 8 + s^4 / 48`` for ``s -> 0`` (Poiseuille: the resistance
        ``8 mu / (pi a^4)`` per unit length, the inertance ``(4/3) rho_0 / (pi a^2)``);
        ``1 - 2 / beta`` for ``s -> oo`` (the boundary layer). About 1e-15 relative for every
        finite s (a series for ``s < 2``, ``scipy.special.ive`` up to ``s = 1e4``, the
        asymptotic series above).

    Raises
    ------
    TypeError
        ``s`` is not a number.
    ValueError
        A real ``s`` is negative or not finite, a complex one not finite.
    """
    s = _shear_argument("s (shear wave number)", s)
    out = _tube_B_beta(np.asarray(s) * _EXP_I_PI_4)
    return out[()] if out.ndim == 0 else out


def tube_polytropic_constant(s, sigma: float, gamma: float):
    """Polytropic constant of the air in a round tube with isothermal walls,
    ``n = [1 - (gamma - 1)/gamma B_tube(s sigma)]^-1``.

    Parameters
    ----------
    s : float, complex or array_like
        Shear wave number on the radius, >= 0 (or complex), dimensionless.
    sigma, gamma : float
        The square root of the Prandtl number (> 0) and the ratio of specific heats (> 1),
        as for the slit's :func:`~skfem_narrowgap.physics.narrow_gap.polytropic_constant`.

    Returns
    -------
    complex or ndarray
        n: 1 (isothermal) for ``s sigma -> 0``, gamma (adiabatic) for ``s sigma -> oo``.
    """
    s = _shear_argument("s (shear wave number)", s)
    check_positive("sigma", sigma)
    _check_gamma(gamma)
    out = _n_from_B(_tube_B_beta(np.asarray(s) * sigma * _EXP_I_PI_4), gamma)
    return out[()] if np.ndim(out) == 0 else out


@dataclass(frozen=True)
class Channel:
    """One channel through a plate: a round hole or a slot, and its two end corrections.

    Build it with :meth:`round` or :meth:`slot`.

    Parameters
    ----------
    shape : str
        ``"round"`` or ``"slot"``.
    length : float
        Length of the channel L (the plate's thickness), m, > 0.
    radius : float or None
        Radius a of a round channel, m, > 0.
    half_width : float or None
        Half-width h of a slot, m, > 0 (the slot is ``2 h`` wide).
    span : float or None
        The slot's long side b, m, > 0; the tanh profile across ``2 h`` needs ``b >> 2 h``
        (the short walls are neglected).
    inner, outer : None, str or float
        End correction of the inner end (the gap's side) and the outer end: ``None`` (none),
        ``"flanged"``, ``"unflanged"``, ``"viscous"`` (see :func:`end_correction`) or a
        length in m (>= 0).
    """

    shape: str
    length: float
    radius: float | None = None
    half_width: float | None = None
    span: float | None = None
    inner: str | float | None = None
    outer: str | float | None = None

    def __post_init__(self) -> None:
        if self.shape not in ("round", "slot"):
            raise ValueError(f"shape must be 'round' or 'slot', got {self.shape!r}")
        check_positive("length", self.length, "m")
        if self.shape == "round":
            check_positive("radius", self.radius, "m")
        else:
            check_positive("half_width", self.half_width, "m")
            check_positive("span", self.span, "m")
        for name in ("inner", "outer"):
            _end_length(self, getattr(self, name), name)  # ValueError for a bad option

    @classmethod
    def round(cls, radius: float, length: float, *, inner=None, outer=None) -> Channel:
        """A round hole of radius ``radius`` (m) through a plate ``length`` (m) thick."""
        return cls("round", length, radius=radius, inner=inner, outer=outer)

    @classmethod
    def slot(cls, half_width: float, span: float, length: float, *, inner=None,
             outer=None) -> Channel:
        """A slot ``2 half_width`` wide and ``span`` long (m) through a plate ``length`` (m)
        thick."""
        return cls("slot", length, half_width=half_width, span=span, inner=inner,
                   outer=outer)

    @property
    def area(self) -> float:
        """Cross-section A, m^2: ``pi a^2`` or ``2 h b``."""
        if self.shape == "round":
            return math.pi * self.radius**2
        return 2.0 * self.half_width * self.span

    @property
    def transverse(self) -> float:
        """The length the shear wave number is taken on, m: the radius a of a round channel,
        the full width 2 h of a slot (as the gap's h_0)."""
        return self.radius if self.shape == "round" else 2.0 * self.half_width

    @property
    def end_lengths(self) -> tuple[float, float]:
        """The end corrections ``(inner, outer)`` as lengths, m."""
        return _end_length(self, self.inner, "inner"), _end_length(self, self.outer, "outer")


def _rectangle_self_potential(w: float, b: float) -> float:
    """``int_R int_R dS dS' / |r - r'|`` over a w x b rectangle, m^3 (closed form)."""
    d = math.hypot(w, b)
    return (2.0 * (w * w * b * math.asinh(b / w) + w * b * b * math.asinh(w / b))
            + 2.0 / 3.0 * (w**3 + b**3 - d**3))


def end_correction(channel: Channel, kind: str) -> float:
    """Length correction of one end of a channel, m.

    Parameters
    ----------
    channel : Channel
        The channel (its radius, or half-width and span).
    kind : str
        ``"flanged"``: the end opens into a half-space through a wall (the plate's face).
        Rayleigh's low-frequency radiation mass of a piston in an infinite baffle, ``M =
        rho_0 Delta l / A``: for a round hole ``Delta l = 8 a / (3 pi) = 0.8488 a`` (Rayleigh,
        *Theory of Sound*, vol. 2, section 307; Ingard, J. Acoust. Soc. Am. 25 (1953) 1037
        uses 0.85 a); for a slot the uniformly moving ``2h x b`` piston,
        ``Delta l = (1/(2 pi A)) int int dS dS' / |r - r'|`` in closed form, which tends to
        ``(2h/pi) [ln(b/h) + 1/2]`` for ``b >> h`` (two-dimensional flow has none: the log).
        The piston's uniform velocity overestimates the exact flanged tube's 0.8216 a
        (Norris and Sheng, J. Sound Vib. 135 (1989) 85) by 3 %.
        ``"unflanged"`` (round only): the end of a thin-walled tube in free space,
        ``0.6133 a`` (Levine and Schwinger, Phys. Rev. 73 (1948) 383).
        ``"viscous"``: the creeping-flow end, for ``s << 1``: half of Sampson's resistance of
        a circular hole in a wall of zero thickness, ``Delta p / Q = 3 mu / a^3`` (Sampson,
        Phil. Trans. R. Soc. A 182 (1891) 449), as a length of Poiseuille channel:
        ``3 pi a / 16 = 0.589 a`` per end (Dagan, Weinbaum and Pfeffer, J. Fluid Mech. 115
        (1982) 505, find ``8 mu L / (pi a^4) + 3 mu / a^3`` within 1 % for every ``L / a``);
        for a slot half of Hasimoto's slit (J. Phys. Soc. Japan 13 (1958) 633,
        ``docs/theory.rst``, "Open-edge end correction"): ``4 (2h) / (3 pi)`` per end.

    Returns
    -------
    float
        Delta l, m. The end enters as the channel continued by ``Delta l`` with its own B
        (the gap's open-edge rule): ``Z_end = z Delta l``.
    """
    if not isinstance(channel, Channel):
        raise TypeError(f"channel must be a Channel, got {type(channel).__name__}")
    if kind == "flanged":
        if channel.shape == "round":
            return 8.0 * channel.radius / (3.0 * math.pi)
        w, b = 2.0 * channel.half_width, channel.span
        return _rectangle_self_potential(w, b) / (2.0 * math.pi * w * b)
    if kind == "unflanged":
        if channel.shape != "round":
            raise ValueError("end correction 'unflanged' is for a round channel (Levine and "
                             "Schwinger's tube); a slot takes 'flanged', 'viscous' or a "
                             "length in m")
        return 0.6133 * channel.radius
    if kind == "viscous":
        if channel.shape == "round":
            return 3.0 * math.pi * channel.radius / 16.0
        return 8.0 * channel.half_width / (3.0 * math.pi)
    raise ValueError(f"end correction must be None, 'flanged', 'unflanged', 'viscous' or a "
                     f"length in m (>= 0), got {kind!r}")


def _end_length(channel: Channel, value, name: str) -> float:
    if value is None:
        return 0.0
    if isinstance(value, str):
        return end_correction(channel, value)
    arr = as_number_array(name, value)
    if arr.ndim or np.iscomplexobj(arr) or not np.isfinite(arr) or arr < 0:
        raise ValueError(f"{name} end correction must be None, one of {', '.join(_ENDS)} or "
                         f"a length >= 0 m (valid range: [0, inf)), got {value!r}")
    return float(arr)


def _check_omega(omega) -> np.ndarray:
    as_number_array("omega", omega)
    om = np.asarray(omega, dtype=complex)
    if not np.all(np.isfinite(om)) or np.any(om == 0):
        raise ValueError(f"omega must be finite and nonzero (rad/s; valid range: (0, inf), "
                         f"or complex), got {omega!r}")
    if np.all(om.imag == 0) and np.any(om.real < 0):
        raise ValueError(f"omega must be > 0 rad/s for a harmonic response (valid range: "
                         f"(0, inf)), got {omega!r}")
    return om


def _slip(rarefaction) -> Rarefaction | None:
    rare = Rarefaction.parse(rarefaction)
    if rare is not None and rare.kind != "slip":
        raise ValueError(f"rarefaction must be None or 'slip' for a channel (first-order "
                         f"slip; Veijola's transition fit is for the plane gap), got "
                         f"{rarefaction!r}")
    return rare


def _validity(om, channel: Channel, gas: Gas, rare, stacklevel: int) -> None:
    d = channel.transverse
    k = float(np.max(np.abs(om))) * d / gas.speed_of_sound
    what = "k a = omega a / c0" if channel.shape == "round" else "k = omega 2h / c0"
    if k > REDUCED_FREQUENCY_LIMIT:
        warn_validity(f"reduced frequency {what} = {k:.3g} exceeds {REDUCED_FREQUENCY_LIMIT:g} "
                      f"(|omega| = {float(np.max(np.abs(om))):.4g} rad/s, "
                      f"{'a' if channel.shape == 'round' else '2h'} = {d:.4g} m): the channel "
                      "is not narrow compared with the acoustic wavelength", stacklevel)
    half = channel.radius if channel.shape == "round" else channel.half_width
    if half / channel.length > ASPECT_RATIO_LIMIT and channel.end_lengths == (0.0, 0.0):
        warn_validity(f"aspect ratio {'a' if channel.shape == 'round' else 'h'} / L = "
                      f"{half / channel.length:.3g} exceeds {ASPECT_RATIO_LIMIT:g} (L = "
                      f"{channel.length:.4g} m): the channel is shorter than its "
                      f"{'radius' if channel.shape == 'round' else 'half-width'}, the ends "
                      "carry most of its impedance; give end corrections (inner=, outer=)",
                      stacklevel)
    if channel.shape == "slot" and channel.span < 10.0 * 2.0 * channel.half_width:
        warn_validity(f"slot span / width = {channel.span / (2 * channel.half_width):.3g} is "
                      "below 10: the tanh profile neglects the short walls (an error of "
                      "order width / span)", stacklevel)
    kn = gas.mean_free_path() / d
    limit = _NO_SLIP_KNUDSEN if rare is None else rare.knudsen_limit()
    if kn > limit:
        sym = "a" if channel.shape == "round" else "2h"
        text = knudsen_message(kn, rare, f" ({sym} = {d:.4g} m)", _NO_SLIP_KNUDSEN)
        warn_validity(text.replace("mean free path / h0", f"mean free path / {sym}"),
                      stacklevel)


def channel_line_constants(omega, channel: Channel, gas: Gas,
                           model: Model | str = Model.VISCOTHERMAL, *,
                           rarefaction: Rarefaction | str | None = None, warn: bool = True):
    """Series impedance and shunt admittance per unit length of a channel.

    ``z = i omega rho_0 / (A B)`` (Pa s/m^4: ``-dp/dx = z U``) and
    ``y = i omega A / (n p_0)`` (m^2/(Pa s): ``-dU/dx = y p``), ``U`` the volume velocity
    (m^3/s), with B and n of the round tube (:func:`tube_B`) or of the slit (eq. 8-9 on the
    slot's width 2h), ``exp(i omega t)``.

    Parameters
    ----------
    omega : float, complex or array_like
        Angular frequency, rad/s: real and > 0, or complex (finite, nonzero) for eigenvalue
        searches (B and n are continued analytically in ``beta^2 = i omega rho_0 d^2 / mu``).
    channel : Channel
        The channel.
    gas : Gas
        The gas in it.
    model : Model or str
        As the gap's (:class:`~skfem_narrowgap.physics.narrow_gap.Model`): ``"viscothermal"``
        (B and n(s sigma)), ``"isothermal"`` (n = 1), ``"adiabatic"`` (n = gamma),
        ``"inviscid"`` (B = 1, n = gamma), ``"reynolds"`` (the low-s B: ``i s^2 / 8`` round,
        ``i s^2 / 12`` slot; n = 1).
    rarefaction : None, str or Rarefaction
        ``None``: no-slip, isothermal walls. ``"slip"``: Maxwell's velocity slip and
        Smoluchowski's temperature jump at the wall (``Kn = l / a`` round, ``l / (2h)``
        slot), the closed form of :mod:`~skfem_narrowgap.physics.slip` (for the tube
        ``B = B_0 + (1 - B_0) 2 alpha y / (1 + 2 alpha y)``, ``y = beta^2 (1 - B_0) / 4``,
        ``alpha = c_v Kn``; Reynolds: ``(1 + 4 c_v Kn)``).
    warn : bool
        Warn (:class:`~skfem_narrowgap._checks.ModelValidityWarning`) when the reduced
        frequency (``omega a / c0``, ``omega 2h / c0``) exceeds 0.1, the channel is shorter
        than its radius (half-width) without end corrections, a slot's span is under ten
        widths, or the Knudsen number exceeds the range of ``rarefaction``.

    Returns
    -------
    z, y : complex or ndarray
        Broadcast over omega.

    Raises
    ------
    TypeError
        ``omega`` is not a number, ``channel`` not a Channel, ``gas`` not a Gas.
    ValueError
        ``omega`` NaN, infinite, zero, or real and negative; an unknown model or
        rarefaction.
    """
    return _line(omega, channel, gas, model, rarefaction, warn)


def _line(omega, channel, gas, model, rarefaction, warn: bool):
    """(z, y) of :func:`channel_line_constants`; warnings point at the caller of the
    public function calling this."""
    if not isinstance(channel, Channel):
        raise TypeError(f"channel must be a Channel, got {type(channel).__name__}")
    check_gas(gas)
    model = Model.parse(model)
    rare = _slip(rarefaction)
    om = _check_omega(omega)
    if warn:
        _validity(om, channel, gas, rare, stacklevel=5)
    round_ = channel.shape == "round"
    d = channel.transverse
    beta2 = 1j * om * gas.density * d**2 / gas.viscosity
    bt2 = beta2 * gas.sigma**2
    viscous = _tube_B_complex if round_ else _B_complex
    one = np.ones_like(beta2)
    if model is Model.INVISCID:
        Bv, n = one, gas.gamma * one
    elif model is Model.REYNOLDS:
        Bv, n = beta2 / (8.0 if round_ else 12.0), one
        if rare is not None:
            a_v, _ = rare.slip_lengths(gas.mean_free_path() / d, gas)
            Bv = Bv * (1.0 + (4.0 if round_ else 6.0) * a_v)
    else:
        Bv = viscous(beta2)
        Bt = viscous(bt2) if model is Model.VISCOTHERMAL else None
        if rare is not None:
            # the slip kernel's y = beta^2 (1 - B) / 4: x tanh x of the slit (x = beta/2),
            # beta I1 / (2 I0) of the tube (docs/theory.rst, "Channels through a plate")
            a_v, a_t = rare.slip_lengths(gas.mean_free_path() / d, gas)
            Bv = slip_average(Bv, beta2 / 4.0 * (1.0 - Bv), a_v)
            if Bt is not None:
                Bt = slip_average(Bt, bt2 / 4.0 * (1.0 - Bt), a_t)
        if model is Model.VISCOTHERMAL:
            n = _n_from_B(Bt, gas.gamma)
        elif model is Model.ISOTHERMAL:
            n = one
        else:
            n = gas.gamma * one
    area = channel.area
    z = 1j * om * gas.density / (area * Bv)
    y = 1j * om * area / (n * gas.mean_pressure)
    if z.ndim == 0:
        return z[()], y[()]
    return z, y


def channel_impedance(omega, channel: Channel, gas: Gas,
                      model: Model | str = Model.VISCOTHERMAL, *,
                      rarefaction: Rarefaction | str | None = None, warn: bool = True):
    """Lumped series impedance of a short channel, ``Z = Delta p / U = z (L + dl_in +
    dl_out)``, Pa s/m^3.

    ``Delta p`` the pressure drop (Pa) driving the volume velocity ``U`` (m^3/s) through the
    channel, ``exp(i omega t)``; ``z`` of :func:`channel_line_constants`, the end corrections
    of ``channel`` as lengths of the same channel (:func:`end_correction`). Limits (round):
    ``8 mu L / (pi a^4) + i omega (4/3) rho_0 L / (pi a^2)`` for ``s -> 0`` (Poiseuille);
    ``i omega rho_0 L / (pi a^2) + (1 + i) L sqrt(2 omega rho_0 mu) / (pi a^3)`` for
    ``s -> oo`` (inertance, and the boundary layer's equal resistance and reactance). Parameters as
    :func:`channel_line_constants`; ``warn`` also when ``|Gamma L| > 0.1`` (the channel is
    not short: :func:`channel_transfer_matrix`).

    Returns
    -------
    complex or ndarray
        Z, Pa s/m^3 (Re Z >= 0 for real omega: the loss).
    """
    z, y = _line(omega, channel, gas, model, rarefaction, warn)
    dl_in, dl_out = channel.end_lengths
    if warn:
        _lumped_warning(z, y, channel.length)
    return z * (channel.length + dl_in + dl_out)


def channel_admittance(omega, channel: Channel, gas: Gas,
                       model: Model | str = Model.VISCOTHERMAL, *,
                       rarefaction: Rarefaction | str | None = None, warn: bool = True):
    """Lumped shunt admittance of the channel's own air, ``Y = y L = i omega V / (n p_0)``,
    m^3/(Pa s), ``V = A L``: the compliance ``Y / (i omega) = V / (n p_0)``, between the
    isothermal ``V / p_0`` and the adiabatic ``V / (rho_0 c_0^2)``. In a T network it sits
    between two halves of :func:`channel_impedance`. Parameters as
    :func:`channel_line_constants`."""
    z, y = _line(omega, channel, gas, model, rarefaction, warn)
    return y * channel.length


def _lumped_warning(z, y, length) -> None:
    gl = float(np.max(np.abs(np.sqrt(z * y)))) * length
    if gl > LUMPED_LIMIT:
        warn_validity(f"|Gamma L| = {gl:.3g} exceeds {LUMPED_LIMIT:g}: the channel is not "
                      "short against the wavelength in it, the lumped impedance misses its "
                      "wave effects; use channel_transfer_matrix", 4)


def channel_transfer_matrix(omega, channel: Channel, gas: Gas,
                            model: Model | str = Model.VISCOTHERMAL, *,
                            rarefaction: Rarefaction | str | None = None, warn: bool = True):
    """Transfer (two-port) matrix of a channel of any length, end corrections included.

    ``[p_in, U_in] = T [p_out, U_out]``, ``U`` the volume velocity from the inner to the
    outer end (m^3/s), p in Pa, ``exp(i omega t)``:

        T = E_in [[cosh GL, Z_c sinh GL], [sinh GL / Z_c, cosh GL]] E_out,

    ``Gamma = sqrt(z y)`` (1/m), ``Z_c = sqrt(z / y)`` (Pa s/m^3; evaluated as
    ``Z_c sinh GL = z L sinh(GL)/(GL)``, even in Gamma: no branch of the roots to choose, also
    for complex omega), ``E =
    [[1, z dl], [0, 1]]`` the end corrections (series impedances). Exact within the model
    for any L; ``det T = 1`` (reciprocity). For ``|Gamma L| << 1`` it is
    ``[[1 + Z Y / 2, Z], [Y, 1 + Z Y / 2]]`` to a relative ``O(|Gamma L|^2)``, Z and Y of
    :func:`channel_impedance` and :func:`channel_admittance`. Parameters as
    :func:`channel_line_constants`.

    Returns
    -------
    ndarray of complex, shape ``omega.shape + (2, 2)``
    """
    z, y = _line(omega, channel, gas, model, rarefaction, warn)
    z, y = np.asarray(z), np.asarray(y)
    # cosh(GL) and sinh(GL)/(GL) are even in Gamma: functions of Gamma^2 = z y, no root to pick
    # (Z_c sinh GL = z L sinh(GL)/(GL), sinh(GL)/Z_c = y L sinh(GL)/(GL))
    gl = np.sqrt(z * y) * channel.length
    c = np.cosh(gl)
    small = np.abs(gl) < 1e-4
    with np.errstate(invalid="ignore", divide="ignore"):
        shc = np.where(small, 1.0 + gl**2 / 6.0, np.sinh(gl) / np.where(small, 1.0, gl))
    t = np.empty(gl.shape + (2, 2), dtype=complex)
    t[..., 0, 0], t[..., 1, 1] = c, c
    t[..., 0, 1], t[..., 1, 0] = z * channel.length * shc, y * channel.length * shc
    dl_in, dl_out = channel.end_lengths
    if dl_in or dl_out:
        e_in = np.zeros_like(t)
        e_out = np.zeros_like(t)
        e_in[..., 0, 0] = e_in[..., 1, 1] = e_out[..., 0, 0] = e_out[..., 1, 1] = 1.0
        e_in[..., 0, 1], e_out[..., 0, 1] = z * dl_in, z * dl_out
        t = e_in @ t @ e_out
    return t
