"""Bad inputs of the gap physics (physics/narrow_gap.py, physics/parameters.py,
physics/rarefaction.py): strings and bools are no numbers, a complex shear wave number must
be finite, a gas is a Gas; one clear error each. Numbers outside the model's range warn at
the user's line, as GapFE does for the same numbers."""

import warnings

import numpy as np
import pytest

from skfem_narrowgap import ModelValidityWarning
from skfem_narrowgap.physics.gas import PAPER_AIR, air
from skfem_narrowgap.physics.narrow_gap import (
    B,
    Model,
    gap_coefficients,
    gap_scalars,
    polytropic_constant,
    shear_wave_number,
)
from skfem_narrowgap.physics.parameters import dimensionless_parameters
from skfem_narrowgap.physics.rarefaction import (
    Rarefaction,
    effective_viscosity,
    knudsen_number,
    poiseuille_flow_factor,
)


@pytest.mark.parametrize("call, name", [
    (lambda v: gap_coefficients(v, 3e-3, PAPER_AIR), "omega"),
    (lambda v: gap_coefficients(100.0, v, PAPER_AIR), "h0"),
    (lambda v: B(v), "s"),
    (lambda v: polytropic_constant(v, PAPER_AIR.sigma, PAPER_AIR.gamma), "s"),
    (lambda v: polytropic_constant(1.0, v, PAPER_AIR.gamma), "sigma"),
    (lambda v: polytropic_constant(1.0, PAPER_AIR.sigma, v), "gamma"),
    (lambda v: dimensionless_parameters(v, 3e-3, 0.49), "omega"),
])
@pytest.mark.parametrize("value", ["5", True, np.True_], ids=repr)
def test_public_functions_reject_strings_and_bools(call, name, value):
    with pytest.raises(TypeError, match=rf"^{name}\b.* must be a number"):
        call(value)


@pytest.mark.parametrize("bad", [np.nan + 1j, complex(np.inf, 0)])
def test_complex_shear_wave_number_must_be_finite(bad):
    with pytest.raises(ValueError, match="s .* must be finite"):
        polytropic_constant(bad, PAPER_AIR.sigma, PAPER_AIR.gamma)


# ---------------------------------------------------------------- the model's range
OMEGA = 2 * np.pi * 10.0


@pytest.mark.parametrize("call, number", [
    # slip's range ends at Kn 0.1: 10 nm at 1 atm is Kn 6.4
    (lambda: gap_coefficients(OMEGA, 1e-8, air(), rarefaction="slip"),
     r"Knudsen number = mean free path / h0 = 6.37 exceeds 0.1 .*beyond the slip-flow range"),
    (lambda: gap_coefficients(OMEGA, 1e-11, air(), "reynolds", rarefaction="transition"),
     r"Knudsen number = mean free path / h0 = 6.37e\+03 exceeds 10 .*up to Kn 880"),
    (lambda: gap_coefficients(OMEGA, 3e-3, air(10.0)),  # 10 Pa, 3 mm, no slip
     r"Knudsen number = mean free path / h0 = 0.215 exceeds 0.01 .*not modelled"),
    (lambda: gap_coefficients(2 * np.pi * 1e4, 1.0, PAPER_AIR),
     r"reduced frequency k = omega h0 / c0 = 185 exceeds 0.1"),
    (lambda: gap_scalars(OMEGA, 3e-3, air(10.0)), r"Knudsen number .* 0.215 exceeds 0.01"),
    (lambda: effective_viscosity(1e-10, air()), r"Knudsen number .* = 637 exceeds 10"),
    (lambda: poiseuille_flow_factor(5.0, "slip"), r"Knudsen number .* = 5 exceeds 0.1"),
])
def test_the_function_level_api_warns_outside_the_models_range(call, number):
    """The check GapFE makes (gap_validity_warnings), at the user's line, naming the number."""
    with pytest.warns(ModelValidityWarning, match=number) as caught:
        call()
    assert caught[0].filename == __file__


def test_no_warning_inside_the_range_or_when_asked():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gap_coefficients(OMEGA, 3e-3, PAPER_AIR)
        gap_coefficients(OMEGA, 3e-3, air(10.0), warn=False)
        effective_viscosity(1e-7, air())  # Kn 0.64
        poiseuille_flow_factor(5.0, "slip", warn=False)


def test_gas_must_be_a_gas_and_names_are_any_case():
    for call in (lambda: knudsen_number(1e-3, "air"), lambda: effective_viscosity(1e-3, "air"),
                 lambda: gap_coefficients(OMEGA, 1e-3, "air"),
                 lambda: shear_wave_number(OMEGA, 1e-3, "air"),
                 lambda: dimensionless_parameters(OMEGA, 1e-3, 0.49, gas="air")):
        with pytest.raises(TypeError, match=r"^gas must be a Gas, got str 'air' \(for air "
                                            r"write air\(\)"):
            call()
    assert Rarefaction("Slip") == Rarefaction.parse("Slip") == Rarefaction("slip")
    assert Model("Viscothermal") is Model.parse("VISCOTHERMAL") is Model.VISCOTHERMAL
    with pytest.raises(ValueError, match="rarefaction must be None, 'slip' or 'transition'"):
        Rarefaction("slipp")
