"""The finite elements: meshes, the scikit-fem forms, the gap (GapFE), plates, a
structure's face, rigid panels on a gap, the outer air of a plate face. SI units,
``exp(i omega t)``."""

from . import forms
from .face import Face
from .gap import VEIJOLA, GapFE, GapPressure, edge_elongation
from .material import PlateMaterial
from .mesh import from_meshio, load_mesh, rectangle_mesh, require_boundaries, union_boundary
from .plate import Plate
from .points import PointSnapWarning, as_points
from .radiation import BaffledRadiation
from .radiation_unbaffled import FreePlate
from .rigid_fe import RigidGapFE
from .vacuum import free_vacuum_modes, vacuum_modes

__all__ = ["BaffledRadiation", "Face", "FreePlate", "GapFE", "GapPressure", "Plate",
           "PlateMaterial", "PointSnapWarning", "RigidGapFE", "VEIJOLA", "as_points",
           "edge_elongation", "forms", "free_vacuum_modes", "from_meshio", "load_mesh",
           "rectangle_mesh", "require_boundaries", "union_boundary", "vacuum_modes"]
