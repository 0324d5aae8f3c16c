"""Plates coupled to a narrow gap: the coupled panel, its harmonic response and complex modes.

The names of the former module ``skfem_narrowgap.coupled`` are importable from here.
"""

from .panel import BaseMotion, CoupledPanel, HarmonicResponse, OuterPressure, PointForce

__all__ = ["BaseMotion", "CoupledPanel", "HarmonicResponse", "OuterPressure", "PointForce"]
