"""The air outside the gap, on a plate's outer face: the baffled half-space (the Rayleigh
integral, :mod:`~skfem_narrowgap.fe.outer_air.baffled`), the free plate without a baffle
(:mod:`~skfem_narrowgap.fe.outer_air.unbaffled`) and both for a rigid rectangular panel as
polynomials in omega (:mod:`~skfem_narrowgap.fe.outer_air.rigid_panel`). SI units,
``exp(i omega t)``.
"""

from .baffled import BaffledRadiation
from .rigid_panel import FreeRigidFaceRadiation, RigidFaceRadiation
from .unbaffled import FreePlate

__all__ = ["BaffledRadiation", "FreePlate", "FreeRigidFaceRadiation", "RigidFaceRadiation"]
