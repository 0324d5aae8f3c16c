"""Plates coupled to a narrow gap: the coupled panel, its harmonic response and complex modes.

The names of the former module ``skfem_narrowgap.coupled`` are importable from here.
"""

from .loads import BaseMotion, OuterPressure, PointForce
from .panel import CoupledPanel
from .results import HarmonicResponse

__all__ = ["BaseMotion", "CoupledPanel", "HarmonicResponse", "OuterPressure", "PointForce"]
