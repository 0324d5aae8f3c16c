"""Gas properties: the paper's air and air from physical laws."""

import math

import pytest

from skfem_narrowgap.physics.gas import PAPER_AIR, Gas, air


def test_paper_air_derived_quantities():
    assert PAPER_AIR.gamma == pytest.approx(1004 / 716)
    assert PAPER_AIR.sigma == pytest.approx(math.sqrt(18.2e-6 * 1004 / 25.6e-3))
    # p0 = rho0 c0^2 / gamma
    assert PAPER_AIR.mean_pressure == pytest.approx(1.2 * 340**2 * 716 / 1004)


def test_air_sea_level_against_tabulated_values():
    a = air(101325.0, 288.15)
    # ISA / US Standard Atmosphere 1976 sea-level values
    assert a.density == pytest.approx(1.2250, rel=1e-3)
    assert a.speed_of_sound == pytest.approx(340.29, rel=1e-3)
    assert a.viscosity == pytest.approx(1.7894e-5, rel=1e-3)
    assert a.mean_pressure == pytest.approx(101325.0, rel=1e-12)
    # conductivity of air at 15 degC, ~0.0253 W/(m K) (Sutherland fit; tables 0.0250-0.0254)
    assert a.thermal_conductivity == pytest.approx(0.0252, rel=2e-2)


def test_air_scales_with_pressure_like_an_ideal_gas():
    lo, hi = air(300.0, 288.15), air(101325.0, 288.15)
    assert lo.density / hi.density == pytest.approx(300 / 101325)
    assert lo.viscosity == hi.viscosity and lo.speed_of_sound == hi.speed_of_sound
    # mean free path ~ 1/p; about 68 nm at sea level
    assert hi.mean_free_path() == pytest.approx(6.8e-8, rel=0.1)
    assert lo.mean_free_path() / hi.mean_free_path() == pytest.approx(101325 / 300)


@pytest.mark.parametrize("field", ["viscosity", "density", "speed_of_sound", "temperature"])
@pytest.mark.parametrize("value", [0.0, -1.0, float("nan")])
def test_bad_gas(field, value):
    kw = dict(viscosity=1.8e-5, thermal_conductivity=0.025, density=1.2, speed_of_sound=340.0,
              specific_heat_p=1004.0, specific_heat_v=716.0, temperature=290.0)
    kw[field] = value
    with pytest.raises(ValueError, match=field):
        Gas(**kw)


def test_bad_specific_heats_and_air():
    with pytest.raises(ValueError, match="specific_heat_p"):
        Gas(1.8e-5, 0.025, 1.2, 340.0, 700.0, 716.0)
    with pytest.raises(ValueError, match="pressure"):
        air(-5.0)


def test_the_repr_says_the_pressure_and_temperature_in_si_units():
    text = repr(air(100.0))
    assert text.startswith("Gas(p0 = 100 Pa, T0 = 288.15 K, rho0 = 0.001209 kg/m^3, ")
    assert "c0 = 340.3 m/s" in text and "mu = 1.7893e-05 Pa s" in text
    assert repr(PAPER_AIR).startswith("Gas(p0 = 98928 Pa, T0 = 290 K, rho0 = 1.2 kg/m^3")
