"""Gas properties: the paper's air (eq. 21) and air at other pressures and temperatures.

Units are SI throughout (Pa, K, kg/m^3, m/s, Pa s, W/(m K), J/(kg K)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._checks import check_positive

__all__ = ["Gas", "PAPER_AIR", "air", "check_gas"]

# Sutherland's law for air (White, *Viscous Fluid Flow*, 3rd ed., 2006, Table 1-2 and 1-3):
# mu = mu_ref (T/T_ref)^(3/2) (T_ref + S)/(T + S), likewise for the thermal conductivity.
_T_REF = 273.15  # K
_MU_REF = 1.716e-5  # Pa s at 273.15 K
_S_MU = 110.4  # K
_LAMBDA_REF = 0.0241  # W/(m K) at 273.15 K
_S_LAMBDA = 194.0  # K
# Ideal-gas constants of dry air (calorically perfect; gamma = 1.4 to within 0.2 % for
# 200-400 K): R = 287.05 J/(kg K), C_p = 1004.5 J/(kg K).
_R_AIR = 287.05
_CP_AIR = 1004.5


@dataclass(frozen=True)
class Gas:
    """A gas at rest: the mean state around which the narrow-gap model is linearised.

    Parameters
    ----------
    viscosity : float
        Dynamic viscosity mu, Pa s.
    thermal_conductivity : float
        Thermal conductivity lambda, W/(m K).
    density : float
        Mean density rho_0, kg/m^3.
    speed_of_sound : float
        Undisturbed (adiabatic) speed of sound c_0, m/s.
    specific_heat_p : float
        Specific heat at constant pressure C_p, J/(kg K).
    specific_heat_v : float
        Specific heat at constant volume C_v, J/(kg K).
    temperature : float
        Mean temperature T_0, K (informative: the model uses it only through the other values).

    Notes
    -----
    The mean pressure is derived, p_0 = rho_0 c_0^2 / gamma (the paper's eq. 21 values give
    98 928 Pa), so that the dimensionless equations (5)-(7) and the dimensional form (13) agree.
    """

    viscosity: float
    thermal_conductivity: float
    density: float
    speed_of_sound: float
    specific_heat_p: float
    specific_heat_v: float
    temperature: float = 290.0

    def __post_init__(self) -> None:
        check_positive("viscosity", self.viscosity, "Pa s")
        check_positive("thermal_conductivity", self.thermal_conductivity, "W/(m K)")
        check_positive("density", self.density, "kg/m^3")
        check_positive("speed_of_sound", self.speed_of_sound, "m/s")
        check_positive("specific_heat_p", self.specific_heat_p, "J/(kg K)")
        check_positive("specific_heat_v", self.specific_heat_v, "J/(kg K)")
        check_positive("temperature", self.temperature, "K")
        if not self.specific_heat_p > self.specific_heat_v:
            raise ValueError(
                "specific_heat_p must exceed specific_heat_v (gamma = C_p/C_v > 1), got "
                f"C_p = {self.specific_heat_p}, C_v = {self.specific_heat_v}"
            )

    def __repr__(self) -> str:
        """One line: mean pressure (Pa), temperature (K), density (kg/m^3), speed of sound
        (m/s), viscosity (Pa s), gamma and the Prandtl number, to 5 significant digits."""
        return (f"Gas(p0 = {self.mean_pressure:.5g} Pa, T0 = {self.temperature:.5g} K, "
                f"rho0 = {self.density:.5g} kg/m^3, c0 = {self.speed_of_sound:.5g} m/s, "
                f"mu = {self.viscosity:.5g} Pa s, gamma = {self.gamma:.5g}, "
                f"Pr = {self.prandtl_number:.5g})")

    @property
    def gamma(self) -> float:
        """Ratio of specific heats gamma = C_p / C_v (eq. 4), dimensionless."""
        return self.specific_heat_p / self.specific_heat_v

    @property
    def sigma(self) -> float:
        """Square root of the Prandtl number, sigma = sqrt(mu C_p / lambda) (eq. 4)."""
        return math.sqrt(self.viscosity * self.specific_heat_p / self.thermal_conductivity)

    @property
    def prandtl_number(self) -> float:
        """Prandtl number mu C_p / lambda = sigma^2, dimensionless."""
        return self.sigma**2

    @property
    def mean_pressure(self) -> float:
        """Mean pressure p_0 = rho_0 c_0^2 / gamma, Pa."""
        return self.density * self.speed_of_sound**2 / self.gamma

    @property
    def kinematic_viscosity(self) -> float:
        """Kinematic viscosity mu / rho_0, m^2/s."""
        return self.viscosity / self.density

    def mean_free_path(self) -> float:
        """Mean free path of the molecules, m (hard-sphere kinetic theory).

        ``l = mu / p_0 * sqrt(pi R T_0 / 2)`` with R = C_p - C_v. The Knudsen number
        ``l / h_0`` must stay small (below about 0.01) for the no-slip walls of eq. (6).
        """
        r_gas = self.specific_heat_p - self.specific_heat_v
        return self.viscosity / self.mean_pressure * math.sqrt(
            math.pi * r_gas * self.temperature / 2.0
        )


#: The air of the paper, eq. (21). mu = 18.2e-6 Pa s, lambda = 25.6e-3 W/(m K),
#: rho_0 = 1.2 kg/m^3, c_0 = 340 m/s, C_p = 1004 J/(kg K), C_v = 716 J/(kg K), T_0 = 290 K.
PAPER_AIR = Gas(
    viscosity=18.2e-6,
    thermal_conductivity=25.6e-3,
    density=1.2,
    speed_of_sound=340.0,
    specific_heat_p=1004.0,
    specific_heat_v=716.0,
    temperature=290.0,
)


def air(pressure: float = 101325.0, temperature: float = 288.15) -> Gas:
    """Dry air at a given pressure and temperature, from physical laws.

    Parameters
    ----------
    pressure : float
        Ambient (mean) pressure p_0, Pa. Default 1 atm.
    temperature : float
        Temperature T_0, K. Default 15 degC (ISA sea level).

    Returns
    -------
    Gas
        Density from the ideal-gas law rho_0 = p_0 / (R T_0), speed of sound
        c_0 = sqrt(gamma R T_0), viscosity and thermal conductivity from Sutherland's law
        (White, *Viscous Fluid Flow*, 2006: mu_ref = 1.716e-5 Pa s, S = 110.4 K;
        lambda_ref = 0.0241 W/(m K), S = 194 K; both at T_ref = 273.15 K), independent of
        pressure as kinetic theory predicts for a dilute gas.

    Notes
    -----
    Viscosity and conductivity do not fall with pressure, but the density does, so the
    shear wave number s = h_0 sqrt(rho_0 omega / mu) falls as sqrt(p_0): during a launch
    ascent the gap turns viscous. Below a few hundred pascal the mean free path
    (:meth:`Gas.mean_free_path`) reaches a percent of a millimetre gap and rarefaction
    (slip) effects, which this model does not include, begin.
    """
    check_positive("pressure", pressure, "Pa")
    check_positive("temperature", temperature, "K")
    t = float(temperature)
    mu = _MU_REF * (t / _T_REF) ** 1.5 * (_T_REF + _S_MU) / (t + _S_MU)
    lam = _LAMBDA_REF * (t / _T_REF) ** 1.5 * (_T_REF + _S_LAMBDA) / (t + _S_LAMBDA)
    cv = _CP_AIR - _R_AIR
    gamma = _CP_AIR / cv
    return Gas(
        viscosity=mu,
        thermal_conductivity=lam,
        density=float(pressure) / (_R_AIR * t),
        speed_of_sound=math.sqrt(gamma * _R_AIR * t),
        specific_heat_p=_CP_AIR,
        specific_heat_v=cv,
        temperature=t,
    )


def check_gas(gas, name: str = "gas") -> Gas:
    """Return ``gas``; ``TypeError`` naming ``name`` unless it is a :class:`Gas` (a string
    such as ``"air"`` is not: call :func:`air` or use :data:`PAPER_AIR`)."""
    if not isinstance(gas, Gas):
        hint = (" (for air write air() or air(pressure=..., temperature=...), for the "
                "paper's air PAPER_AIR)" if isinstance(gas, str) else "")
        raise TypeError(f"{name} must be a Gas, got {type(gas).__name__} {gas!r}{hint}")
    return gas
