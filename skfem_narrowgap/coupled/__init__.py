"""Structures coupled to narrow gaps: the coupled panel and the stack, their loads, the outer
air as operator terms, harmonic response and complex modes. SI units, ``exp(i omega t)``."""

from .loads import BaseMotion, OuterPressure, PointForce
from .modes import coupled_modes
from .panel import CoupledPanel
from .radiation_terms import OuterRadiation
from .results import CoupledModes, HarmonicResponse
from .stack import HoldDowns, PanelStack

__all__ = ["BaseMotion", "CoupledModes", "CoupledPanel", "HarmonicResponse", "HoldDowns",
           "OuterPressure", "OuterRadiation", "PanelStack", "PointForce", "coupled_modes"]
