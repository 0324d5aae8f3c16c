"""Gas and gap physics: plain functions of scalars and arrays, no meshes (SI units,
``exp(i omega t)``)."""

from .gas import PAPER_AIR, Gas, air
from .narrow_gap import (
    B,
    Model,
    effective_speed_of_sound,
    gap_coefficients,
    gap_scalars,
    polytropic_constant,
    shear_wave_number,
)
from .parameters import DimensionlessParameters, check_validity, dimensionless_parameters
from .rarefaction import Rarefaction, effective_viscosity, knudsen_number

__all__ = ["B", "DimensionlessParameters", "Gas", "Model", "PAPER_AIR", "Rarefaction", "air",
           "check_validity", "dimensionless_parameters", "effective_speed_of_sound",
           "effective_viscosity", "gap_coefficients", "gap_scalars", "knudsen_number",
           "polytropic_constant", "shear_wave_number"]
