r"""The face of a 3-D linear elastic solid as a structure: a thick plate, a proof mass, a
housing wall -- any solid one of whose planar faces bounds the gap.

SI units, time dependence ``exp(i omega t)``. The solid's displacement :math:`u` (m) is a
vector Lagrange field on a hexahedral or tetrahedral mesh (m),

.. math:: K = \int \sigma(u) : \varepsilon(v) \, dV, \qquad M = \int \rho\, u \cdot v \, dV,

with the isotropic stress :math:`\sigma = \lambda\, \mathrm{tr}\,\varepsilon\, I + 2 \mu
\varepsilon` (the form of :func:`skfem.models.elasticity.linear_elasticity`; Lame
parameters from E and nu). The face that bounds the gap is a named boundary lying in a plane
``z = const``; the gap sees its displacement along +z, ``w(x, y) = u_z(x, y, z_face)``: for
a solid above the gap (the face its bottom), ``+u_z`` opens the gap.

The face's 2-D mesh is made of the boundary's facets (coordinates x, y); its scalar element is
the trace of the solid's element (hexahedra: Hex1 -> Quad1, Hex2 -> Quad2, HexS2 -> QuadS2;
tetrahedra: TetP1 -> TriP1, TetP2 -> TriP2). These are Lagrange elements whose DOFs are values
at points -- vertices, edge midpoints, facet centres -- and the trace of the solid's element on
a facet is the face element on the same points, so the trace matrix simply picks the ``u_z``
DOF of the solid at each face DOF's point: exact, one entry 1 per row.
"""

from __future__ import annotations

import numbers

import numpy as np
import scipy.sparse as sp
import skfem
from skfem import (
    Basis,
    BilinearForm,
    ElementHex1,
    ElementHex2,
    ElementHexS2,
    ElementQuad1,
    ElementQuad2,
    ElementQuadS2,
    ElementTetP1,
    ElementTetP2,
    ElementTriP1,
    ElementTriP2,
    ElementVector,
    MeshHex1,
    MeshTet1,
)
from skfem.helpers import ddot, dot, sym_grad, trace
from skfem.models.elasticity import lame_parameters
from skfem.quadrature import get_quadrature

from .._checks import check_positive
from ..fe.boundary_face import FACE_MESH_TYPES, planar_face_mesh, trace_by_location
from ..fe.face import Face
from .contract import AssembledStructure
from .custom import structure_matrix

__all__ = ["SolidFace", "CONDITIONS", "FACE_ELEMENTS"]

#: The boundary conditions of :meth:`SolidFace.dofs_for`.
CONDITIONS = ("clamped", "simply_supported", "w", "free")

#: The face element (the trace) of each solid element.
FACE_ELEMENTS = {ElementHex1: ElementQuad1, ElementHex2: ElementQuad2,
                 ElementHexS2: ElementQuadS2, ElementTetP1: ElementTriP1,
                 ElementTetP2: ElementTriP2}

#: The quadrature order per element: twice its degree (per direction for hexahedra), exact
#: for M and K on straight-sided tetrahedra and parallelepipeds (scikit-fem's default, twice
#: the total degree, takes 343 points per cell for ElementHex2).
ORDERS = {ElementHex1: 2, ElementHex2: 4, ElementHexS2: 4, ElementTetP1: 2, ElementTetP2: 4}


#: The default element per mesh: quadratic, which does not lock in bending of thin solids.
DEFAULT_ELEMENTS = {MeshHex1: ElementHex2, MeshTet1: ElementTetP2}


#: Numbers (basis values and gradients at the quadrature points) per assembly chunk: 40 MB.
CHUNK_VALUES = 5_000_000


def isotropic_elasticity(lam: float, mu: float) -> BilinearForm:
    """``sigma(u) : eps(v) = lam div u div v + 2 mu eps(u) : eps(v)`` (N/m per unit DOF);
    :func:`skfem.models.elasticity.linear_elasticity`, without building the identity per
    pair of functions (three times faster)."""

    @BilinearForm
    def stiffness(u, v, _):
        eu, ev = sym_grad(u), sym_grad(v)
        return lam * trace(eu) * trace(ev) + 2.0 * mu * ddot(eu, ev)

    return stiffness


def solid_mass(density: float) -> BilinearForm:
    """``rho u . v`` (kg per unit DOF)."""

    @BilinearForm
    def mass(u, v, _):
        return density * dot(u, v)

    return mass


def _vector_element(element, mesh: skfem.Mesh) -> ElementVector:
    """The solid's vector element: ``element`` (a supported scalar Lagrange element, its
    class, or its ElementVector), default :data:`DEFAULT_ELEMENTS` of the mesh."""
    if element is None:
        element = DEFAULT_ELEMENTS[type(mesh)]
    if isinstance(element, type):
        element = element()
    scalar = element.elem if isinstance(element, ElementVector) else element
    if type(scalar) not in FACE_ELEMENTS:
        raise ValueError(f"element must be one of {', '.join(e.__name__ for e in FACE_ELEMENTS)} "
                         f"(or ElementVector of one), got {type(scalar).__name__}")
    if scalar.refdom is not mesh.elem.refdom:
        raise ValueError(f"element {type(scalar).__name__} is for {scalar.refdom.__name__} "
                         f"cells, the mesh {type(mesh).__name__} has "
                         f"{mesh.elem.refdom.__name__} cells")
    if isinstance(element, ElementVector) and element.dim != 3:
        raise ValueError(f"element must be a 3-component ElementVector, got dim {element.dim}")
    return ElementVector(scalar, 3)


def _check_mesh(mesh) -> None:
    if not isinstance(mesh, skfem.Mesh):
        raise TypeError(f"mesh must be a scikit-fem Mesh (MeshHex1 or MeshTet1), got "
                        f"{type(mesh).__name__}")
    if mesh.dim() != 3:
        raise ValueError(f"mesh must be 3-D (MeshHex1 or MeshTet1, m), got a {mesh.dim()}-D "
                         f"{type(mesh).__name__} (for a 2-D structure use Plate or "
                         "SkfemStructure)")
    if type(mesh) not in FACE_MESH_TYPES:
        raise TypeError(f"mesh must be a straight-sided MeshHex1 or MeshTet1, got "
                        f"{type(mesh).__name__}")


class SolidFace(AssembledStructure):
    r"""A 3-D linear elastic solid whose planar face ``z = const`` bounds the gap (module
    docstring); ``w = u_z`` on that face.

    Parameters
    ----------
    mesh : skfem.MeshHex1 or skfem.MeshTet1
        The solid (coordinates in m) with named boundaries (``mesh.boundaries``), one of them
        the face on the gap.
    E : float
        Young's modulus, Pa (> 0).
    nu : float
        Poisson's ratio, in (-1, 0.5).
    density : float
        Mass density, kg/m^3 (> 0).
    face : str
        The boundary that bounds the gap: it must lie in a plane ``z = const``.
    element : skfem.Element, optional
        The scalar Lagrange element of each displacement component (``ElementHex1``,
        ``ElementHex2``, ``ElementHexS2``, ``ElementTetP1``, ``ElementTetP2``; or its
        ``ElementVector``). Default quadratic (``ElementHex2``, ``ElementTetP2``): linear
        elements lock in bending, far too stiff for a thin plate.
    name : str
        What it is, for messages.
    intorder : int, optional
        Quadrature order of the assembly (default :data:`ORDERS`: twice the element's degree).

    Attributes
    ----------
    mesh : skfem.Mesh
        The solid's mesh.
    element : skfem.ElementVector
        The displacement element.
    E, nu, density : float
        The material (Pa, -, kg/m^3).
    uz_dofs : ndarray of int
        The DOFs of ``u_z``, in the order of the scalar element's DOFs on the mesh.
    z_face : float
        The z of the face on the gap, m.
    above : bool
        True when the solid lies above its face (in +z of it: the face is the solid's
        bottom and ``+w`` opens the gap below it).
    face : Face
        ``w = u_z`` on the face's 2-D mesh, which has the boundary ``"perimeter"`` and, under
        their names, the edges it shares with the solid's other boundaries (a gap on
        ``face.mesh`` can open there).

    Notes
    -----
    Supports (:meth:`dofs_for`), each on a named boundary of the solid:

    * ``"clamped"``: ``u = 0`` (all three components) on the boundary's facets;
    * ``"simply_supported"``: on a side face normal to x (or y), ``u_z = 0`` and the
      displacement along the edge, ``u_y`` (or ``u_x``), is 0; the normal displacement is
      free, so the face rotates about the edge. This is the 3-D counterpart of a Kirchhoff
      simply supported edge: ``w = 0`` along the edge makes ``w_{,y} = 0`` there, hence
      Kirchhoff's ``u_y = -z w_{,y} = 0`` through the thickness (an edge on a diaphragm),
      and for it the 3-D solution of a rectangular plate is a Navier series (Srinivas and
      Rao 1970); it converges to the Kirchhoff plate as thickness / span ->
      0, the difference that of the Mindlin plate with the same (hard) support, relatively
      ``-(k h)^2 (1 + 2 / (kappa (1 - nu))) / 24`` for the mode of wavenumber k, thickness
      h, kappa = pi^2 / 12. Held on the whole side face, not on its mid-plane line as in
      Kirchhoff's model: a line support of a 3-D continuum is singular (its displacement
      grows like log(1 / mesh size)). Side faces of the boundary must be normal to x or y.
    * ``"w"``: ``u_z = 0`` only on the boundary's facets (any boundary; the "soft" simple
      support, whose twist is free): a boundary layer of width ~h at the edge makes a thin
      plate softer than Kirchhoff's by a relative O(h / a) (about -0.5 % in frequency at
      a / h = 60), and leaves the in-plane rigid motions free when nothing else holds them.
    * ``"free"``: nothing.

    K and M are assembled once, in chunks of cells (the basis of a chunk is dropped after
    use); kept are K, M, the face, and the DOFs of each boundary.

    The face is the one that bounds the gap; the coupled system's "outer face" loads
    (:class:`~skfem_narrowgap.coupled.loads.OuterPressure`, acoustic loads, the outer air)
    act on it too: exact for a plate or membrane, the thin-solid approximation here (a thick
    solid's other face would need a second face in the contract).
    """

    def __init__(self, mesh: skfem.Mesh, E: float, nu: float, density: float,
                 face: str = "bottom", *, element=None, name: str = "solid",
                 intorder: int | None = None) -> None:
        _check_mesh(mesh)
        check_positive("E", E, "Pa")
        check_positive("density", density, "kg/m^3")
        if isinstance(nu, bool) or not isinstance(nu, numbers.Real) \
                or not -1.0 < float(nu) < 0.5:
            raise ValueError(f"nu must be a Poisson's ratio in (-1, 0.5), got {nu!r}")
        vector = _vector_element(element, mesh)
        self.E, self.nu, self.density = float(E), float(nu), float(density)
        lam, mu = lame_parameters(self.E, self.nu)
        K, M = _assemble(mesh, vector, [isotropic_elasticity(lam, mu), solid_mass(self.density)],
                         intorder)
        self._setup(mesh, vector, face, name, K, M)

    @classmethod
    def from_matrices(cls, basis: skfem.CellBasis, stiffness, mass, face: str = "bottom", *,
                      name: str = "solid") -> SolidFace:
        """A solid of a user's own forms (anisotropic, layered, pre-stressed ...) on
        ``basis``, a 3-component vector Lagrange basis on a MeshHex1 or MeshTet1;
        ``stiffness`` and ``mass`` (N/m and kg per unit DOF) scikit-fem BilinearForms
        assembled on it or matrices of shape (basis.N, basis.N), real and symmetric.
        ``E``, ``nu`` and ``density`` are None."""
        if not isinstance(basis, skfem.CellBasis):
            raise TypeError(f"basis must be a scikit-fem CellBasis, got {type(basis).__name__}")
        _check_mesh(basis.mesh)
        if not isinstance(basis.elem, ElementVector):
            raise ValueError(f"basis must have an ElementVector element (u_x, u_y, u_z), got "
                             f"{type(basis.elem).__name__}")
        vector = _vector_element(basis.elem, basis.mesh)
        self = cls.__new__(cls)
        self.E = self.nu = self.density = None
        self._setup(basis.mesh, vector, face, name, structure_matrix("stiffness", stiffness, basis),
                    structure_matrix("mass", mass, basis))
        return self

    def _setup(self, mesh, vector, face, name, K, M) -> None:
        if not isinstance(name, str) or not name:
            raise TypeError(f"name must be a non-empty str, got {name!r}")
        face_mesh, nodes, self.z_face = planar_face_mesh(mesh, face)
        self.mesh, self.element, self.name, self.face_name = mesh, vector, name, face
        self._K, self._M = K.tocsr(), M.tocsr()
        light = Basis(mesh, vector, intorder=1)  # DOF numbering only
        uz = light.split_bases()[2]
        self.uz_dofs = np.asarray(light.split_indices()[2])
        self._boundary_dofs = {b: _support_dofs(light, f, b)
                               for b, f in (mesh.boundaries or {}).items()}
        self.above = bool(mesh.p[2].mean() > self.z_face)
        face_basis = Basis(face_mesh, FACE_ELEMENTS[type(vector.elem)](),
                           intorder=ORDERS[type(vector.elem)])
        on_face = uz.get_dofs(mesh.boundaries[face]).all()
        self.face = Face(face_basis, trace_by_location(face_basis, uz.doflocs[:, on_face],
                                            self.uz_dofs[on_face], self.ndofs, face))

    # ------------------------------------------------------------------ the contract
    @property
    def where(self) -> str:
        """The face, as error messages name it."""
        return f"the face {self.face_name!r} of {self.name}"

    def rigid_translation(self) -> np.ndarray:
        """``u_z = 1`` m everywhere, ``u_x = u_y = 0``."""
        r = np.zeros(self.ndofs)
        r[self.uz_dofs] = 1.0
        return r

    def dofs_for(self, conditions: dict, point_supports=()) -> np.ndarray:
        """The DOFs to eliminate: ``{boundary name: "clamped" | "simply_supported" | "w" |
        "free"}`` (class Notes) and ``u_z = 0`` at the face vertex nearest each point (m)
        of ``point_supports`` (a point off the face raises; one farther than half the local
        cell size from the vertex warns,
        :class:`~skfem_narrowgap.fe.meshes.location.PointSnapWarning`).
        """
        if not isinstance(conditions, dict):
            raise TypeError(f"conditions must be a dict {{boundary name: condition}}, got "
                            f"{conditions!r}")
        names = sorted(self._boundary_dofs)
        out = [np.zeros(0, dtype=int)]
        for boundary, condition in conditions.items():
            if boundary not in self._boundary_dofs:
                raise ValueError(f"unknown boundary {boundary!r}; the mesh has boundaries "
                                 f"{names}")
            if condition not in CONDITIONS:
                raise ValueError(f"condition for {boundary!r} must be one of {CONDITIONS}, got "
                                 f"{condition!r}")
            every, w, simple = self._boundary_dofs[boundary]
            if condition == "clamped":
                out.append(every)
            elif condition == "w":
                out.append(w)
            elif condition == "simply_supported":
                if isinstance(simple, str):
                    raise ValueError(f"{boundary!r} cannot be simply supported: {simple} "
                                     "(hold u_z only with 'w')")
                out.append(simple)
        out += self.point_support_dofs(point_supports)
        return np.unique(np.concatenate(out)).astype(int)

    def __repr__(self) -> str:
        return (f"SolidFace({self.name!r}, {type(self.element.elem).__name__} on "
                f"{type(self.mesh).__name__} of {self.mesh.nelements} cells, {self.ndofs} "
                f"DOFs, face {self.face_name!r} at z = {self.z_face:.6g} m)")


def _assemble(mesh: skfem.Mesh, element: skfem.Element, forms, intorder: int | None
              ) -> list[sp.csr_matrix]:
    """The matrices of ``forms`` on ``element``, summed over chunks of cells (one basis per
    chunk, dropped after use)."""
    order = intorder if intorder is not None else ORDERS[type(element.elem)]
    npoints = get_quadrature(mesh.elem.refdom, order)[0].shape[1]
    per_cell = 12 * npoints * 3 * len(element.elem.doflocs)  # values and gradients
    cells = np.arange(mesh.nelements)
    chunks = np.array_split(cells, max(1, -(-cells.size * per_cell // CHUNK_VALUES)))
    out = None
    for chunk in chunks:
        basis = Basis(mesh, element, elements=chunk, intorder=order)
        mats = [f.assemble(basis) for f in forms]
        out = mats if out is None else [a + b for a, b in zip(out, mats, strict=True)]
    return [A.tocsr() for A in out]


def _support_dofs(light: skfem.CellBasis, facets: np.ndarray, boundary: str
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray | str]:
    """The DOFs of boundary ``boundary`` (facet indices ``facets``) that ``"clamped"``,
    ``"w"`` and ``"simply_supported"`` fix (class Notes), the last a message when the
    boundary has facets that are not side faces normal to x or y."""
    mesh = light.mesh
    subs, index = light.split_bases(), light.split_indices()

    def component(c: int, cells: np.ndarray) -> np.ndarray:
        return np.asarray(index[c])[subs[c].get_dofs(cells).all()]

    every, w = light.get_dofs(facets).all(), component(2, facets)
    p = mesh.p[:, mesh.facets[:3, facets]]  # (coordinates, 3 vertices, facets)
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], axis=0)
    n = np.abs(n / np.linalg.norm(n, axis=0))
    normal_x, normal_y = n[0] > 1 - 1e-9, n[1] > 1 - 1e-9
    if not np.all(normal_x | normal_y):
        bad = int(np.flatnonzero(~(normal_x | normal_y))[0])
        simple = (f"its facet {int(facets[bad])} has the normal ({n[0, bad]:.3g}, "
                  f"{n[1, bad]:.3g}, {n[2, bad]:.3g}) (up to sign), and a simple support "
                  "holds side faces normal to x or y")
    else:
        simple = np.unique(np.concatenate([w, component(1, facets[normal_x]),
                                           component(0, facets[normal_y])]))
    return every, w, simple
