"""Rarefied gas in the gap: the Knudsen number, first-order wall slip and the transition regime.

Plain functions of scalars and arrays: no meshes here. The mean free path is
:meth:`Gas.mean_free_path <skfem_narrowgap.physics.gas.Gas.mean_free_path>`,
``l = mu / p_0 sqrt(pi R T_0 / 2)``, and the Knudsen number ``Kn = l / h_0``.

Two models, selected by one argument ``rarefaction`` (:meth:`Rarefaction.parse`):

``"slip"``
    First-order slip boundary conditions at both walls of the across-the-gap problems behind
    B(s) and n(s sigma) (``docs/theory.rst``, "Rarefied gas"): Maxwell's velocity slip
    ``u_wall = c_v l du/dn``, ``c_v = (2 - sigma_v) / sigma_v``, and Smoluchowski's
    temperature jump ``T_wall = c_T l dT/dn``, ``c_T = (2 - alpha_T)/alpha_T 2 gamma /
    ((gamma + 1) Pr)`` (n the normal into the gas). Closed form:
    ``B_slip = B_0 + (1 - B_0) q``, ``q = 2 a y / (1 + 2 a y)``, ``y = x tanh x``,
    ``x = s sqrt(i) / 2``, ``a = c_v Kn``, B_0 the no-slip B; the same with ``s sigma`` and
    ``a = c_T Kn`` for the temperature. Valid for Kn up to about 0.1.
``"transition"``
    The Reynolds (squeeze-film) model with the effective viscosity
    ``mu_eff = mu / Q_pr``, ``Q_pr = 1 + 9.638 Kn^1.159``: the fit of Veijola, Kuisma,
    Lahdenpera and Ryhanen, "Equivalent-circuit model of the squeezed gas film in a silicon
    accelerometer", Sensors and Actuators A 48 (1995) 239, to the linearized-Boltzmann
    Poiseuille flow rates of Fukui and Kaneko (J. Tribology 110 (1988) 253), stated accurate
    to 5 % for 0 < Kn < 880 (diffuse walls).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._checks import (
    as_number_array,
    check_in_range,
    check_nonnegative,
    check_positive,
    warn_validity,
)
from .gas import Gas, check_gas

__all__ = [
    "Rarefaction",
    "knudsen_number",
    "velocity_slip_coefficient",
    "temperature_jump_coefficient",
    "poiseuille_flow_factor",
    "effective_viscosity",
    "knudsen_limit",
    "knudsen_message",
    "SLIP_KNUDSEN_LIMIT",
    "TRANSITION_KNUDSEN_LIMIT",
]

#: Knudsen number up to which first-order slip is accurate (slip-flow regime).
SLIP_KNUDSEN_LIMIT = 0.1
#: Knudsen number up to which the transition model is used here (the fit holds further).
TRANSITION_KNUDSEN_LIMIT = 10.0
# Veijola et al. 1995: Q_pr = 1 + 9.638 Kn^1.159 (within 5 % of Fukui-Kaneko, 0 < Kn < 880)
_VEIJOLA_FACTOR = 9.638
_VEIJOLA_POWER = 1.159
_KINDS = ("slip", "transition")


def knudsen_number(h0, gas: Gas):
    """Knudsen number ``Kn = l / h_0``, dimensionless.

    Parameters
    ----------
    h0 : float or array_like
        Gap width, m, > 0.
    gas : Gas
        The gas; ``l`` = :meth:`Gas.mean_free_path`, ``mu / p_0 sqrt(pi R T_0 / 2)``.
    """
    check_positive("h0", h0, "m")
    check_gas(gas)
    return gas.mean_free_path() / np.asarray(h0, dtype=float)


def velocity_slip_coefficient(momentum_accommodation: float = 1.0) -> float:
    """Maxwell's slip coefficient ``c_v = (2 - sigma_v) / sigma_v``, dimensionless.

    The wall slip velocity is ``c_v l du/dn`` (Maxwell 1879, first order; see Karniadakis,
    Beskok and Aluru, *Microflows and Nanoflows*, 2005, chapter 2).

    Parameters
    ----------
    momentum_accommodation : float
        Tangential momentum accommodation coefficient sigma_v, in (0, 1]; 1: diffuse walls.
    """
    check_in_range("momentum_accommodation", momentum_accommodation, 0.0, 1.0, closed="right")
    return (2.0 - momentum_accommodation) / momentum_accommodation


def temperature_jump_coefficient(thermal_accommodation: float, gamma: float,
                                 prandtl: float) -> float:
    """Smoluchowski's jump coefficient ``c_T = (2 - alpha_T)/alpha_T 2 gamma/((gamma+1) Pr)``.

    The wall temperature jump is ``c_T l dT/dn`` (von Smoluchowski 1898; Karniadakis, Beskok
    and Aluru 2005, chapter 2). Dimensionless; 1.64 for air (gamma = 1.4, Pr = 0.71,
    alpha_T = 1).

    Parameters
    ----------
    thermal_accommodation : float
        Thermal accommodation coefficient alpha_T, in (0, 1].
    gamma : float
        Ratio of specific heats, > 1.
    prandtl : float
        Prandtl number mu C_p / lambda, > 0.
    """
    check_in_range("thermal_accommodation", thermal_accommodation, 0.0, 1.0, closed="right")
    check_positive("gamma - 1", gamma - 1.0)
    check_positive("prandtl", prandtl)
    return ((2.0 - thermal_accommodation) / thermal_accommodation
            * 2.0 * gamma / ((gamma + 1.0) * prandtl))


@dataclass(frozen=True)
class Rarefaction:
    """A rarefaction model for the gap: ``kind`` and the wall accommodation coefficients.

    Parameters
    ----------
    kind : str
        ``"slip"`` (first-order velocity slip and temperature jump, any gap model, Kn up to
        about 0.1) or ``"transition"`` (Veijola's effective viscosity, the ``"reynolds"``
        model only, Kn up to about 10).
    momentum_accommodation : float
        Tangential momentum accommodation sigma_v, in (0, 1]; default 1 (diffuse walls).
        ``"transition"`` needs 1 (the fit is for diffuse walls).
    thermal_accommodation : float
        Thermal accommodation alpha_T, in (0, 1]; default 1.

    Examples
    --------
    >>> from skfem_narrowgap.physics.rarefaction import Rarefaction
    >>> Rarefaction.parse("slip")
    Rarefaction(kind='slip', momentum_accommodation=1.0, thermal_accommodation=1.0)
    """

    kind: str
    momentum_accommodation: float = 1.0
    thermal_accommodation: float = 1.0

    def __post_init__(self) -> None:
        if isinstance(self.kind, str):  # "Slip" as Rarefaction.parse("Slip") takes it
            object.__setattr__(self, "kind", self.kind.lower())
        if not isinstance(self.kind, str) or self.kind not in _KINDS:
            raise ValueError(f"rarefaction must be None, 'slip' or 'transition', got "
                             f"{self.kind!r}")
        velocity_slip_coefficient(self.momentum_accommodation)
        check_in_range("thermal_accommodation", self.thermal_accommodation, 0.0, 1.0,
                       closed="right")
        if self.kind == "transition" and self.momentum_accommodation != 1.0:
            raise ValueError("rarefaction 'transition' (Veijola's fit, diffuse walls) needs "
                             "momentum_accommodation = 1, got "
                             f"{self.momentum_accommodation!r}")

    @classmethod
    def parse(cls, value) -> Rarefaction | None:
        """``None`` (no slip: today's model), a :class:`Rarefaction`, or its ``kind`` as a
        string (accommodation coefficients 1); ``ValueError`` for anything else."""
        if value is None or isinstance(value, cls):
            return value
        if isinstance(value, str):
            return cls(value.lower())
        raise ValueError(f"rarefaction must be None, 'slip', 'transition' or a Rarefaction, "
                         f"got {value!r}")

    def knudsen_limit(self) -> float:
        """The largest Knudsen number the model is meant for (0.1 slip, 10 transition)."""
        return SLIP_KNUDSEN_LIMIT if self.kind == "slip" else TRANSITION_KNUDSEN_LIMIT

    def slip_lengths(self, knudsen, gas: Gas) -> tuple[np.ndarray, np.ndarray]:
        """Velocity-slip and temperature-jump lengths over h0: ``(c_v Kn, c_T Kn)``."""
        check_gas(gas)
        kn = np.asarray(knudsen, dtype=float)
        c_t = temperature_jump_coefficient(self.thermal_accommodation, gas.gamma,
                                           gas.prandtl_number)
        return velocity_slip_coefficient(self.momentum_accommodation) * kn, c_t * kn


def knudsen_limit(knudsen_max: float, rarefaction) -> tuple[float, Rarefaction | None]:
    """The Knudsen limit: ``knudsen_max`` without slip, else the rarefaction model's range."""
    rare = Rarefaction.parse(rarefaction)
    return (knudsen_max if rare is None else max(knudsen_max, rare.knudsen_limit())), rare


def _knudsen_advice(kn: float, rare: Rarefaction | None) -> str:
    """The end of a Knudsen warning: what the model lacks and which option to use."""
    use_transition = ("use rarefaction='transition' with model='reynolds' (Veijola's "
                      "effective viscosity, Kn up to about 10)")
    if rare is None:
        text = "rarefaction (wall slip) is not modelled" + (
            "; Kn > 1 is free-molecular flow, where the continuum model does not apply"
            if kn > 1 else "")
        if kn <= 0.1:
            return text + ("; use rarefaction='slip' (first-order slip, Kn up to about 0.1: "
                           "its flow factor is 1 % below kinetic theory at Kn 0.01, 9 % at "
                           "0.1; with model='reynolds', 'transition' is closer above Kn 0.05)")
        return text + ("; " + use_transition if kn <= 10 else "")
    if rare.kind == "slip":
        return "beyond the slip-flow range of rarefaction='slip'; " + use_transition
    return ("beyond the range of rarefaction='transition' (Kn up to 10 here; Veijola's fit "
            "is stated within 5 % up to Kn 880; near free-molecular flow the squeeze-film "
            "model with an effective viscosity is an estimate)")


def knudsen_message(kn: float, rarefaction=None, detail: str = "",
                    knudsen_max: float = 0.01) -> str:
    """The warning for a Knudsen number ``kn`` beyond the range of ``rarefaction`` (None,
    ``"slip"``, ``"transition"`` or a Rarefaction; without slip the limit ``knudsen_max``):
    which number, its limit, ``detail`` (e.g. ``" (h0 = ...)"``) and which option to use."""
    limit, rare = knudsen_limit(knudsen_max, rarefaction)
    return (f"Knudsen number = mean free path / h0 = {kn:.3g} exceeds {limit:g}{detail}: "
            + _knudsen_advice(kn, rare))


def poiseuille_flow_factor(knudsen, rarefaction: Rarefaction | str = "slip", *,
                           warn: bool = True):
    """Poiseuille flow rate of a rarefied gas between plates over the no-slip one, Q_pr.

    ``"slip"``: ``1 + 6 c_v Kn`` (first-order slip, the Reynolds equation's slip factor;
    Burgdorfer, J. Basic Eng. 81 (1959) 94). ``"transition"``: ``1 + 9.638 Kn^1.159``
    (Veijola et al., Sensors and Actuators A 48 (1995) 239, within 5 % of the
    linearized-Boltzmann flow rates of Fukui and Kaneko for 0 < Kn < 880).

    Parameters
    ----------
    knudsen : float or array_like
        Knudsen number l / h0, >= 0.
    rarefaction : Rarefaction or str
        The model (``"slip"`` or ``"transition"``).
    warn : bool
        Warn (:class:`~skfem_narrowgap._checks.ModelValidityWarning`) when the largest
        ``knudsen`` exceeds the model's range (:meth:`Rarefaction.knudsen_limit`: 0.1 for
        slip, 10 for the transition model).

    Returns
    -------
    float or ndarray
        Q_pr, dimensionless, >= 1; the effective viscosity is ``mu / Q_pr``.
    """
    model = Rarefaction.parse(rarefaction)
    if model is None:
        raise ValueError("rarefaction must be 'slip' or 'transition' for a flow factor, "
                         "got None")
    as_number_array("knudsen", knudsen)
    check_nonnegative("knudsen", knudsen)
    kn = np.asarray(knudsen, dtype=float)
    if warn and kn.size and float(np.max(kn)) > model.knudsen_limit():
        warn_validity(knudsen_message(float(np.max(kn)), model), stacklevel=3)
    return _flow_factor(kn, model)


def _flow_factor(kn: np.ndarray, model: Rarefaction):
    """Q_pr of :func:`poiseuille_flow_factor`, unchecked."""
    if model.kind == "slip":
        out = 1.0 + 6.0 * velocity_slip_coefficient(model.momentum_accommodation) * kn
    else:
        out = 1.0 + _VEIJOLA_FACTOR * kn**_VEIJOLA_POWER
    return float(out) if np.ndim(out) == 0 else out


def effective_viscosity(h0, gas: Gas, rarefaction: Rarefaction | str = "transition", *,
                        warn: bool = True):
    """Effective viscosity of the squeezed film ``mu_eff = mu / Q_pr(Kn)``, Pa s.

    Parameters
    ----------
    h0 : float or array_like
        Gap width, m, > 0.
    gas : Gas
        The gas (viscosity, mean free path).
    rarefaction : Rarefaction or str
        ``"transition"`` (default, Veijola's fit) or ``"slip"``; see
        :func:`poiseuille_flow_factor`.
    warn : bool
        Warn (:class:`~skfem_narrowgap._checks.ModelValidityWarning`, the check of
        :func:`~skfem_narrowgap.physics.parameters.gap_validity_warnings`) when the Knudsen
        number of the smallest ``h0`` exceeds the model's range.
    """
    kn = knudsen_number(h0, gas)
    model = Rarefaction.parse(rarefaction)
    if model is None:
        raise ValueError("rarefaction must be 'slip' or 'transition' for an effective "
                         "viscosity, got None")
    kn_max = float(np.max(kn))
    if warn and kn_max > model.knudsen_limit():  # the Knudsen check of gap_validity_warnings
        warn_validity(knudsen_message(
            kn_max, model, f" (h0 = {float(np.min(h0)):.4g} m, mean free path = "
            f"{gas.mean_free_path():.3g} m at p0 = {gas.mean_pressure:.4g} Pa)"), stacklevel=3)
    return gas.viscosity / _flow_factor(kn, model)


def slip_average(b0, y, a):
    """Gap-mean of the profile with first-order slip at both walls, from the no-slip mean.

    ``b0``: the no-slip mean ``1 - tanh(x)/x``; ``y = x tanh x`` (with ``x^2`` = ``beta^2/4``);
    ``a``: slip length over h0 (``c_v Kn`` or ``c_T Kn``), >= 0. Returns
    ``b0 + (1 - b0) q``, ``q = 2 a y / (1 + 2 a y)``: ``b0`` itself (bit for bit) for a = 0, 1
    for ``|a y| -> oo`` (the slug flow). Derivation: ``docs/theory.rst``, "Rarefied gas".
    """
    t = 2.0 * np.asarray(a) * np.asarray(y)
    big = np.abs(t) > 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        q = np.where(big, 1.0 / (1.0 + 1.0 / np.where(big, t, 1.0)), t / (1.0 + t))
    return b0 + (1.0 - b0) * q
