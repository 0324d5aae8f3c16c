r"""The structure contract: what any structure gives a coupled system over a narrow gap.

A coupled system (:class:`~skfem_narrowgap.coupled.panel.CoupledPanel`,
:class:`~skfem_narrowgap.coupled.stack.PanelStack`) and every solver on it (complex modes,
harmonic and reduced sweeps, random vibration, acoustic loads, studies) use a structure only
through :class:`Structure`; the package's :class:`~skfem_narrowgap.fe.plates.kirchhoff.Plate`, a
user's own scikit-fem forms (:class:`~skfem_narrowgap.structures.custom.SkfemStructure`), the face
of a 3-D elastic solid (:class:`~skfem_narrowgap.structures.solid.SolidFace`) and a rigid
body on springs (:class:`~skfem_narrowgap.structures.rigid.RigidBody`) all implement it.

SI units, time dependence ``exp(i omega t)``. The structure's equations of motion are
:math:`(K - \omega^2 M) u = f` on its DOFs :math:`u`; its face's displacement along +z of the
gap plane is :math:`w = \phi \cdot T u` (:class:`~skfem_narrowgap.fe.face.Face`).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp

from ..fe.face import Face
from ..fe.meshes.location import as_points

__all__ = ["Structure", "AssembledStructure", "check_structure", "REQUIRED"]


@runtime_checkable
class Structure(Protocol):
    """What a structure gives a coupled system (one line each; SI units).

    Attributes
    ----------
    name : str
        What it is, for messages (``"plate"``, ``"membrane"``, ...).
    ndofs : int
        Number of its DOFs.
    revision : int
        Grows whenever its matrices change (a point mass added): a coupled system built
        earlier refuses to run on stale matrices.
    face : Face
        The face that bounds the gap: ``w`` (m, +z of the gap plane) on a 2-D mesh.
    """

    name: str

    @property
    def ndofs(self) -> int: ...

    @property
    def revision(self) -> int: ...

    @property
    def face(self) -> Face: ...

    def stiffness(self) -> sp.csr_matrix:
        """K (N/m per unit DOF), (ndofs, ndofs), real symmetric."""

    def mass(self) -> sp.csr_matrix:
        """M (kg per unit DOF), (ndofs, ndofs), real symmetric positive semi-definite."""

    def dofs_for(self, conditions: dict, point_supports=()) -> np.ndarray:
        """The DOFs a support eliminates: ``{boundary name: condition}`` in the structure's
        own conditions, and ``w = 0`` at the face vertex nearest each point (m)."""

    def normal_displacement(self, points, *, name: str = "points") -> sp.csr_matrix:
        """Matrix (k, ndofs): ``w`` (m) at ``points`` (m) of the gap plane (probes, point
        forces)."""

    def rigid_translation(self) -> np.ndarray:
        """The DOF vector (ndofs,) of a rigid translation by 1 m along +z (base motion)."""

    def base_springs(self) -> tuple[np.ndarray, np.ndarray]:
        """The springs to the base at points that K holds: points (2, k), m, and
        stiffnesses (k,), N/m (a launch analysis reports their forces)."""


class AssembledStructure:
    """What the structures with matrices assembled once share (SkfemStructure, SolidFace,
    RigidBody): a subclass sets ``_K``, ``_M`` (csr: N/m, kg per unit DOF), ``face``,
    ``name`` and ``where`` (the face, for messages) and gives ``dofs_for`` and
    ``rigid_translation``; the matrices never change (``revision`` 0) and K holds no springs
    to the base at points."""

    name: str = "structure"

    @property
    def where(self) -> str:
        """The face, as error messages name it."""
        return f"the face of {self.name}"

    @property
    def ndofs(self) -> int:
        """Number of DOFs."""
        return self._K.shape[0]

    @property
    def revision(self) -> int:
        """The matrices never change after construction: 0."""
        return 0

    def stiffness(self) -> sp.csr_matrix:
        """K (N/m per unit DOF)."""
        return self._K

    def mass(self) -> sp.csr_matrix:
        """M (kg per unit DOF)."""
        return self._M

    def normal_displacement(self, points, *, name: str = "points") -> sp.csr_matrix:
        """Matrix (k, ndofs): ``w`` (m) at ``points`` (m) on the face."""
        return self.face.probes(points, name, self.where)

    def base_springs(self) -> tuple[np.ndarray, np.ndarray]:
        """No springs to the base at points: ``(zeros((2, 0)), zeros(0))``."""
        return np.zeros((2, 0)), np.zeros(0)

    def point_support_dofs(self, point_supports) -> list[np.ndarray]:
        """For ``dofs_for``: the DOF of ``w`` at the face vertex nearest each point (m) of
        ``point_supports`` (:meth:`Face.point_dof <skfem_narrowgap.fe.face.Face.point_dof>`:
        off the face an error, far from a vertex a warning at the caller of ``dofs_for``)."""
        points = as_points("point_supports", list(point_supports)) if len(point_supports) \
            else np.zeros((2, 0))
        out = []
        for j, xy in enumerate(points.T):  # a loop, not a comprehension: the stacklevel
            out.append(np.array([self.face.point_dof(xy, f"point_supports[{j}]", self.where,
                                                     stacklevel=3)]))
        return out


#: the members every structure has (:func:`check_structure`)
REQUIRED = ("name", "ndofs", "revision", "face", "stiffness", "mass", "dofs_for",
            "normal_displacement", "rigid_translation", "base_springs")


def check_structure(obj, name: str = "structure"):
    """``obj`` if it implements :class:`Structure`, else a TypeError naming what it lacks."""
    missing = [m for m in REQUIRED if not hasattr(type(obj), m) and not hasattr(obj, m)]
    if missing:
        raise TypeError(
            f"{name} must be a structure (a Plate, SkfemStructure, SolidFace, RigidBody, or "
            f"any object with the members of skfem_narrowgap.structures.Structure), got "
            f"{type(obj).__name__}, which lacks {', '.join(missing)}")
    if not isinstance(obj.face, Face):
        raise TypeError(f"{name}.face must be a skfem_narrowgap.fe.face.Face, got "
                        f"{type(obj.face).__name__}")
    return obj
