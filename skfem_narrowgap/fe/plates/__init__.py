"""Kirchhoff plates with scikit-fem's C1 and Morley elements (section 4.1): the plate
(:mod:`~skfem_narrowgap.fe.plates.kirchhoff`), its material
(:mod:`~skfem_narrowgap.fe.plates.material`) and its modes in vacuum
(:mod:`~skfem_narrowgap.fe.plates.vacuum`). SI units.
"""

from .kirchhoff import Plate
from .material import PlateMaterial
from .vacuum import free_vacuum_modes, vacuum_modes

__all__ = ["Plate", "PlateMaterial", "free_vacuum_modes", "vacuum_modes"]
