r"""A rigid body on springs as a structure: a proof mass, a rigid panel, a piston.

The body's face moves as ``w(x, y) = w_0 + alpha (x - x_c) + beta (y - y_c)`` (m; heave
``w_0`` in m, rotations ``alpha``, ``beta`` in rad, positive when they open the gap at
``x > x_c``, ``y > y_c``: the convention of :class:`~skfem_narrowgap.fe.gap.rigid_wall.RigidGapFE`
about the point ``(x_c, y_c)``), time dependence ``exp(i omega t)``, SI units. Its DOFs are
``(w_0,)`` or ``(w_0, alpha, beta)``; K and M are diagonal (N/m and N m/rad; kg and kg m^2).

The face is a P1 (triangles) or Q1 (quadrilaterals) field on a 2-D mesh of the face (the gap
mesh itself will do): these elements reproduce the linear ``w`` exactly, so the trace from
the body's DOFs to the face's nodal values, ``w_i = w_0 + alpha (x_i - x_c) + beta (y_i -
y_c)``, is exact, and the body couples to a gap exactly as the rigid shapes of
:class:`~skfem_narrowgap.fe.gap.rigid_wall.RigidGapFE` do.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import skfem
from skfem import Basis, ElementQuad1, ElementTriP1, MeshQuad1, MeshTri1

from .._checks import check_finite, check_positive
from ..fe.face import Face
from .contract import AssembledStructure

__all__ = ["RigidBody"]


class RigidBody(AssembledStructure):
    r"""A rigid body on springs whose face bounds a gap (module docstring).

    Parameters
    ----------
    face_mesh : skfem.MeshTri1 or skfem.MeshQuad1
        A 2-D mesh of the body's face in the gap plane (m), e.g. the gap's own mesh.
    mass : float
        The body's mass, kg (> 0).
    stiffness : float
        The suspension's heave stiffness, N/m (>= 0).
    inertia : (float, float), optional
        Moments of inertia for ``alpha`` and ``beta`` about the point ``centre``, kg m^2
        (> 0); given, the body has the two rotations as DOFs too.
    rotational_stiffness : (float, float)
        The suspension's stiffness for ``alpha`` and ``beta``, N m/rad (>= 0).
    centre : (float, float)
        The point ``(x_c, y_c)`` (m) the rotations are about.
    name : str
        What it is, for messages.
    """

    def __init__(self, face_mesh: skfem.Mesh, mass: float, stiffness: float, *,
                 inertia=None, rotational_stiffness=(0.0, 0.0), centre=(0.0, 0.0),
                 name: str = "rigid body") -> None:
        if not isinstance(face_mesh, MeshTri1 | MeshQuad1):
            raise TypeError(f"face_mesh must be a linear MeshTri or MeshQuad (a 2-D mesh of "
                            f"the face, m), got {type(face_mesh).__name__}")
        check_positive("mass", mass, "kg")
        if not (np.isfinite(stiffness) and stiffness >= 0):
            raise ValueError(f"stiffness must be a finite number >= 0 (N/m), got {stiffness!r}")
        self.name = name
        self.centre = np.asarray(check_finite("centre", centre), dtype=float)
        k, m = [float(stiffness)], [float(mass)]
        if inertia is not None:
            inertia = np.asarray(check_positive("inertia", inertia, "kg m^2"), dtype=float)
            rot = np.asarray(rotational_stiffness, dtype=float)
            if inertia.shape != (2,) or rot.shape != (2,) or not np.all(np.isfinite(rot)) \
                    or np.any(rot < 0):
                raise ValueError(f"inertia (kg m^2, > 0) and rotational_stiffness (N m/rad, "
                                 f">= 0) must be pairs (alpha, beta), got {inertia!r} and "
                                 f"{rotational_stiffness!r}")
            k += list(rot)
            m += list(inertia)
        self._K, self._M = sp.diags(k).tocsr(), sp.diags(m).tocsr()
        element = ElementQuad1() if isinstance(face_mesh, MeshQuad1) else ElementTriP1()
        basis = Basis(face_mesh, element)
        x = face_mesh.p - self.centre[:, None]
        shapes = [np.ones(face_mesh.nvertices), x[0], x[1]][:len(k)]
        dofs = basis.get_dofs(nodes=np.arange(face_mesh.nvertices)).nodal["u"]
        trace = np.zeros((basis.N, len(k)))
        trace[dofs] = np.column_stack(shapes)
        self.face = Face(basis, sp.csr_matrix(trace))

    @property
    def ndofs(self) -> int:
        """1 (heave) or 3 (heave and two rotations)."""
        return self._K.shape[0]

    def rigid_translation(self) -> np.ndarray:
        """Heave 1 m, no rotation."""
        r = np.zeros(self.ndofs)
        r[0] = 1.0
        return r

    def dofs_for(self, conditions: dict, point_supports=()) -> np.ndarray:
        """A rigid body has no edges to support: ``{}`` and no points only (fix its DOFs by
        index: 0 heave, 1 alpha, 2 beta)."""
        if conditions or len(point_supports):
            raise ValueError(f"a RigidBody has no boundaries or points to support (got "
                             f"{conditions!r}, {point_supports!r}): fix DOFs by index (0 "
                             "heave, 1 alpha, 2 beta) or give it springs")
        return np.zeros(0, dtype=int)

    def __repr__(self) -> str:
        return (f"RigidBody({self.name!r}, {self.ndofs} DOFs, m = {self._M[0, 0]:.6g} kg, "
                f"k = {self._K[0, 0]:.6g} N/m)")
