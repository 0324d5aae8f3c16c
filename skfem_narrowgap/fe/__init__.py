"""The finite elements: meshes, the scikit-fem forms, the gap (GapFE), plates, a
structure's face, rigid panels on a gap, the outer air of a plate face. SI units,
``exp(i omega t)``."""

from . import forms
from .face import Face
from .gap.edges import VEIJOLA, edge_elongation
from .gap.gap_fe import GapFE
from .gap.pressure import GapPressure
from .gap.rigid_wall import RigidGapFE
from .meshes.location import PointSnapWarning, as_points
from .meshes.parts import require_boundaries, union_boundary
from .meshes.read import from_meshio, load_mesh
from .meshes.rectangle import rectangle_mesh
from .outer_air.baffled import BaffledRadiation
from .outer_air.unbaffled import FreePlate
from .plates.kirchhoff import Plate
from .plates.material import PlateMaterial
from .plates.vacuum import free_vacuum_modes, vacuum_modes

__all__ = ["BaffledRadiation", "Face", "FreePlate", "GapFE", "GapPressure", "Plate",
           "PlateMaterial", "PointSnapWarning", "RigidGapFE", "VEIJOLA", "as_points",
           "edge_elongation", "forms", "free_vacuum_modes", "from_meshio", "load_mesh",
           "rectangle_mesh", "require_boundaries", "union_boundary", "vacuum_modes"]
