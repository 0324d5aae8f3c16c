"""Structures over a narrow gap: the contract (:class:`Structure`, the face :class:`Face`)
and its implementations besides the package's :class:`~skfem_narrowgap.fe.plates.kirchhoff.Plate`: a
user's own scikit-fem forms, a tensioned membrane, the face of a 3-D elastic solid, a rigid
body on springs."""

from ..fe.face import Face
from .contract import Structure, check_structure
from .custom import SkfemStructure
from .membrane import Membrane
from .rigid import RigidBody
from .solid import SolidFace

__all__ = ["Face", "Membrane", "RigidBody", "SkfemStructure", "SolidFace", "Structure",
           "check_structure"]
