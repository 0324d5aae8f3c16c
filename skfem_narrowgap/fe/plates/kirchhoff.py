r"""Kirchhoff plates with scikit-fem's C1 / Morley elements: the structural model (section 4.1).

The panel's harmonic motion :math:`w(x, y) \, e^{i \omega t}` (m, positive in +z, i.e. away
from the wall: a positive ``w`` opens the gap) obeys eq. (32),

.. math:: (-\omega^2 M_s + K_s) U = F_s ,

with :math:`K_s` from the bending energy :math:`\tfrac12 \int \kappa^T D \kappa \, dA`,
curvatures in Voigt form :math:`\kappa = (w_{,xx}, w_{,yy}, 2 w_{,xy})` (1/m) and bending
stiffness matrix :math:`D` (N m), and :math:`M_s` from :math:`\tfrac12 \omega^2 \int \mu w^2 dA`
with mass per area :math:`\mu` (kg/m^2). Point masses (kg) and springs to ground (N/m) sit on
the w-DOF of the mesh vertex nearest the point given; a point outside the plate is an error,
and a point farther than half the local cell size from every vertex warns
(:class:`PointSnapWarning`): the load moves by that distance.

Points (m) are given, everywhere (:meth:`Plate.probes`, the ``plate_points`` and
``pressure_points`` of a harmonic response), as an array of shape (2, k) -- row 0 the x, row 1
the y of k points, also as nested lists ``[[x0, x1, ...], [y0, y1, ...]]`` -- or as a list (or
tuple) of k tuples ``(x, y)``: :func:`~skfem_narrowgap.fe.meshes.location.as_points`. The type
decides, not the shape: a (2, 2) array or ``[[x0, x1], [y0, y1]]`` is two rows, ``[(x0, y0),
(x1, y1)]`` is two points. A point counts as on a mesh when it lies in a cell or is closer to
the mesh's boundary than :data:`~skfem_narrowgap.fe.meshes.location.POINT_TOLERANCE` times the
mesh's median edge length (round-off).

Elements: :class:`~skfem.ElementQuadBFS` (Bogner-Fox-Schmit, conforming on axis-parallel
rectangles; vertex DOFs ``u, u_x, u_y, u_xy``), :class:`~skfem.ElementTriMorley`
(non-conforming; ``u`` at vertices, ``u_n`` at facet midpoints) and
:class:`~skfem.ElementTriArgyris` (conforming quintic; ``u, u_x, u_y, u_xx, u_xy, u_yy`` at
vertices, ``u_n`` at facet midpoints). In every case the DOF named ``u`` at a vertex is the
value of w there: :attr:`Plate.w_dofs`.
"""

from __future__ import annotations

import warnings
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from skfem import (
    Basis,
    CellBasis,
    ElementQuadBFS,
    ElementTriArgyris,
    ElementTriMorley,
    MeshQuad1,
    MeshQuad2,
    MeshTri1,
    MeshTri2,
)
from skfem.quadrature import get_quadrature

from ..._checks import as_number_array, check_finite, check_positive
from ..._copying import SharedCopy
from ..assembly import QuadratureValues, assemble_bilinear, assemble_with_values
from ..face import Face
from ..forms import plate_bending, plate_mass
from ..meshes.location import (
    SNAP_WARNING_FRACTION,
    PointSnapWarning,
    as_points,
    locate_points,
    probe_matrix,
)
from .material import PlateMaterial

__all__ = ["Plate"]

CONDITIONS = ("clamped", "simply_supported", "free")
#: Probe matrices a plate keeps (:meth:`Plate.probes`), the oldest dropped first.
PROBE_SETS_KEPT = 16

# DOFs to fix on an edge, by element, condition, and edge direction ("x": the edge runs along
# x, i.e. y = const; "y": x = const). w = 0 along an edge fixes w and its tangential
# derivatives; clamped also fixes the normal slope and its tangential derivative.
_EDGE_DOFS = {
    ElementQuadBFS: {
        ("simply_supported", "x"): ["u", "u_x"],
        ("simply_supported", "y"): ["u", "u_y"],
        ("clamped", "x"): ["u", "u_x", "u_y", "u_xy"],
        ("clamped", "y"): ["u", "u_x", "u_y", "u_xy"],
    },
    ElementTriArgyris: {
        ("simply_supported", "x"): ["u", "u_x", "u_xx"],
        ("simply_supported", "y"): ["u", "u_y", "u_yy"],
        ("clamped", "x"): ["u", "u_x", "u_y", "u_xx", "u_xy", "u_n"],
        ("clamped", "y"): ["u", "u_x", "u_y", "u_yy", "u_xy", "u_n"],
    },
    ElementTriMorley: {
        ("simply_supported", None): ["u"],
        ("clamped", None): ["u", "u_n"],
    },
}

_INTORDER = {ElementQuadBFS: 6, ElementTriMorley: 4, ElementTriArgyris: 10}


#: Which plate element fits which cells, for the error messages.
_ELEMENTS_FOR_CELLS = ("the plate elements are ElementQuadBFS on quadrilaterals (axis-parallel "
                       "rectangles only) and ElementTriMorley (the default) or "
                       "ElementTriArgyris on triangles")


def _element_error(element_type: type, mesh) -> str:
    """The message for a plate element that does not fit the mesh's cells."""
    quads = isinstance(mesh, MeshQuad1)
    cells = "quadrilaterals" if quads else "triangles"
    if element_type in (ElementQuadBFS, ElementTriMorley, ElementTriArgyris):
        kind = "a quadrilateral" if element_type is ElementQuadBFS else "a triangle"
        what = f"{element_type.__name__} is {kind} element"
    else:
        what = f"{element_type.__name__} is not a plate element"
    fix = ("element=None (ElementQuadBFS) for these quads, or for ElementTriMorley or "
           "ElementTriArgyris a triangle mesh: mesh.to_meshtri() (two triangles a quad, "
           "boundaries kept) or Gmsh without recombination (Mesh.RecombineAll = 0)"
           if quads else "element=None (ElementTriMorley), or ElementTriArgyris")
    return (f"element must fit the mesh's cells: {what} and the mesh is a "
            f"{type(mesh).__name__} of {cells}; {_ELEMENTS_FOR_CELLS}; pass {fix}")


def _oblique_quads_error(mesh, oblique: np.ndarray) -> str:
    """The message for ElementQuadBFS on quadrilaterals that are not axis-parallel
    rectangles (``oblique``: a mask of the mesh's facets)."""
    first = mesh.p[:, mesh.facets[:, np.flatnonzero(oblique)[0]]].mean(axis=1)
    return (f"ElementQuadBFS needs a mesh of axis-parallel rectangles, but {int(oblique.sum())} "
            f"of the mesh's {mesh.nfacets} edges are oblique (the first at ({first[0]:.4g}, "
            f"{first[1]:.4g}) m); {_ELEMENTS_FOR_CELLS}. For an unstructured or curved outline "
            "give the plate triangles: Plate(mesh.to_meshtri(), material) for these cells "
            "(Morley, the default on triangles; ElementTriArgyris for higher accuracy), or a "
            "triangle mesh from Gmsh (Mesh.RecombineAll = 0); the gap may keep these "
            "quadrilaterals: GapFE takes its own mesh, which may differ from the plate's")


class Plate(SharedCopy):
    r"""A Kirchhoff plate on a scikit-fem mesh: bases, matrices, supports, added masses/springs.

    Parameters
    ----------
    mesh : skfem.MeshQuad or skfem.MeshTri
        Linear mesh in m. Quadrilaterals must be axis-parallel rectangles (BFS element).
        Named boundaries (``mesh.boundaries``) are used by :meth:`dofs_for`.
    material : PlateMaterial
        Bending stiffness and mass per area.
    element : skfem element class or instance, optional
        ``ElementQuadBFS`` (default on quads), ``ElementTriMorley`` (default on triangles) or
        ``ElementTriArgyris``. A fresh instance is always created (scikit-fem's global
        elements cache mesh data on the instance).
    intorder : int, optional
        Quadrature order; the default integrates the mass matrix exactly.

    Notes
    -----
    ``w`` at arbitrary points (m): ``plate.probes(points) @ U``. For fields on the plate's
    quadrature points use ``plate.basis.interpolate(U)``; a second basis with the same
    quadrature, e.g. for a pressure on the same mesh, is ``plate.basis.with_element(...)``.

    The matrices are assembled cell chunk by chunk (:mod:`skfem_narrowgap.fe.assembly`), in
    one pass that also keeps :attr:`quadrature_values` (the functions' values at the
    quadrature points, for the coupling to a gap and pressure loads) and :attr:`dof_basis` (a
    basis with one quadrature point per cell: DOF numbering, probes, vertex values); the full
    basis :attr:`basis` is built only when asked for. On 128 x 128 BFS cells the full basis is
    235 MB, the values 34 MB.

    A plate pickles (for a spawned process pool or a distributed worker): its mesh, material,
    assembled matrices, point masses and springs travel; the element (scikit-fem's global
    elements hold lambdas) travels as its class and the basis as its quadrature, both rebuilt
    on unpickling, so the copy assembles and evaluates exactly as the original.
    """

    #: what it is, for messages (the structure contract, :mod:`skfem_narrowgap.structures`)
    name = "plate"

    def __init__(self, mesh, material: PlateMaterial, element=None, intorder: int | None = None):
        if not isinstance(material, PlateMaterial):
            raise TypeError(f"material must be a PlateMaterial, got {material!r}")
        if isinstance(mesh, MeshTri2 | MeshQuad2) or not isinstance(mesh, MeshTri1 | MeshQuad1):
            raise ValueError("mesh must be a linear MeshQuad or MeshTri, "
                             f"got {type(mesh).__name__}")
        is_quad = isinstance(mesh, MeshQuad1)
        if element is None:
            element = ElementQuadBFS if is_quad else ElementTriMorley
        element_type = element if isinstance(element, type) else type(element)
        allowed = (ElementQuadBFS,) if is_quad else (ElementTriMorley, ElementTriArgyris)
        if element_type not in allowed:
            raise ValueError(_element_error(element_type, mesh))
        self.mesh = mesh
        self.material = material
        self._facet_direction = self._directions(mesh)
        if is_quad and np.any(self._facet_direction == ""):
            raise ValueError(_oblique_quads_error(mesh, self._facet_direction == ""))
        self.element = element_type()
        #: the quadrature ``(X, W)`` of the plate's forms, on the reference cell
        self.quadrature = get_quadrature(mesh.refdom, intorder or _INTORDER[element_type])
        self._full: dict = {}  # the full basis, once built (shared by shallow copies)
        self._probes: dict = {}  # probe matrices by their points (probes)
        (self._K, self._M), self.quadrature_values = assemble_with_values(
            [plate_bending(material.D), plate_mass(material.mass_per_area)], mesh,
            self.element, self.quadrature)
        self.point_masses: list[tuple[int, float]] = []
        self.springs: list[tuple[int, float]] = []

    def __getstate__(self) -> dict:
        """The state to pickle: the element as its class, without the bases (scikit-fem's
        global elements hold lambdas, which do not pickle; the quadrature travels) and the
        cached :attr:`w_dofs`."""
        state = self.__dict__.copy()
        for key in ("w_dofs", "_full", "face", "_probes"):
            state.pop(key, None)
        qv = state.pop("quadrature_values")
        state["values"] = (qv.values, qv.dx, qv.x)
        state["element"] = type(self.element)
        return state

    def __setstate__(self, state: dict) -> None:
        """Restore a pickled plate: a fresh element and its bases on the same quadrature."""
        state = dict(state)
        element = state.pop("element")()
        values = state.pop("values")
        self.__dict__.update(state)
        self.element = element
        self.quadrature_values = QuadratureValues(
            self.mesh, element, self.quadrature, Basis(self.mesh, element, intorder=1), *values)
        self._full = {}
        self._probes = {}

    @cached_property
    def face(self) -> Face:
        """The plate's face over a gap (the structure contract): ``w`` on the plate mesh, the
        plate's own DOFs (no trace), its :attr:`quadrature_values`."""
        return Face(self.quadrature_values)

    @property
    def revision(self) -> int:
        """The number of point masses and springs added: a coupled system built before one
        was added refuses to run on its old matrices."""
        return len(self.point_masses) + len(self.springs)

    def normal_displacement(self, points, *, name: str = "points") -> sp.csr_matrix:
        """Matrix (k, ndofs): ``w`` (m) at ``points`` (m), :meth:`probes` (the structure
        contract)."""
        return self.probes(points, name=name)

    def base_springs(self) -> tuple[np.ndarray, np.ndarray]:
        """The springs to ground (:meth:`add_spring`): their vertices' points (2, k), m, and
        stiffnesses (k,), N/m (the structure contract: a launch analysis reports their
        forces)."""
        vertices = [v for v, _ in self.springs]
        return (self.mesh.p[:, vertices] if vertices else np.zeros((2, 0)),
                np.array([s for _, s in self.springs], dtype=float))

    def rigid_translation(self) -> np.ndarray:
        """The DOF vector of the rigid translation ``w = 1`` m (slopes zero)."""
        r = np.zeros(self.ndofs)
        r[self.w_dofs] = 1.0
        return r

    @property
    def dof_basis(self) -> CellBasis:
        """The element on one quadrature point per cell: the DOF numbering of :attr:`basis`,
        probes and vertex values, for a fraction of its memory."""
        return self.quadrature_values.dof_basis

    @property
    def basis(self) -> CellBasis:
        """The plate's basis on its quadrature :attr:`quadrature`, for assembling forms and
        interpolating at quadrature points; built on first access and kept (shared by
        shallow copies). The package itself assembles chunk by chunk (:meth:`assemble`)."""
        if "basis" not in self._full:
            self._full["basis"] = Basis(self.mesh, self.element, quadrature=self.quadrature)
        return self._full["basis"]

    def assemble(self, form, test_element=None) -> sp.csr_matrix:
        """A bilinear ``form`` on the plate's element and quadrature, assembled cell chunk by
        chunk (no full basis kept); ``test_element`` (another element on the same mesh) for
        the test functions, default the plate's. Shape (test DOFs, plate DOFs)."""
        return assemble_bilinear(form, self.mesh, self.element, self.quadrature, test_element)

    def area_matrix(self) -> sp.csr_matrix:
        """``int w w' dA`` (m^2): the mass matrix of a unit mass per area, without the
        point masses (the distributed mass matrix divided by the mass per area)."""
        return (self._M / self.material.mass_per_area).tocsr()

    def pressure_load(self, p, name: str = "p") -> np.ndarray:
        """``int p w' dA`` (N per unit DOF) for a pressure ``p`` (Pa) on the plate: a number
        (complex for a phase) or a function ``p(x, y)`` (x, y in m); see
        :meth:`Face.pressure_load <skfem_narrowgap.fe.face.Face.pressure_load>`."""
        return self.face.pressure_load(p, name)

    @staticmethod
    def _directions(mesh) -> np.ndarray:
        """Direction of every facet: "x" (along x), "y" (along y) or "" (oblique)."""
        d = np.abs(np.diff(mesh.p[:, mesh.facets], axis=1)[:, 0])
        tol = 1e-10 * np.hypot(*d)
        return np.where(d[1] <= tol, "x", np.where(d[0] <= tol, "y", ""))

    @property
    def ndofs(self) -> int:
        """Number of DOFs."""
        return self.dof_basis.N

    def __repr__(self) -> str:
        """One line: mesh, cells, element, DOFs, the outline's extent (m), area (m^2) and mass
        (kg, distributed plus point masses), the material, the point masses and springs."""
        p = self.mesh.p
        lx, ly = np.ptp(p[0]), np.ptp(p[1])
        area = float(np.sum(self.quadrature_values.dx))
        mass = self.material.mass_per_area * area + sum(m for _, m in self.point_masses)
        added = "".join(f", {len(items)} {one if len(items) == 1 else many}"
                        for items, one, many in ((self.point_masses, "point mass",
                                                  "point masses"),
                                                 (self.springs, "spring", "springs")) if items)
        return (f"Plate({type(self.mesh).__name__}, {self.mesh.nelements} cells, "
                f"{type(self.element).__name__}, {self.ndofs} DOFs, {lx:.4g} x {ly:.4g} m, "
                f"area = {area:.4g} m^2, mass = {mass:.4g} kg, {self.material!r}{added})")

    @cached_property
    def w_dofs(self) -> np.ndarray:
        """DOF index of the displacement w at each mesh vertex (``w_dofs[i]``: vertex i)."""
        return self.dof_basis.get_dofs(nodes=np.arange(self.mesh.nvertices)).nodal["u"]

    def nearest_vertex(self, xy) -> int:
        """Index of the mesh vertex closest to the point ``xy`` (m).

        A plain geometric query: the point may lie anywhere, even off the plate.
        :meth:`add_point_mass`, :meth:`add_spring` and the point supports of :meth:`dofs_for`
        check that their points are on the plate.
        """
        xy = np.asarray(check_finite("xy", xy), dtype=float)
        if xy.shape != (2,):
            raise ValueError(f"xy must be a point (x, y) in m, got {xy!r}")
        return int(np.argmin(np.sum((self.mesh.p - xy[:, None]) ** 2, axis=0)))

    def _snap(self, xy, name: str, what: str) -> int:
        """The vertex for a point item (a point mass, spring or support) at ``xy`` (m): raise
        if ``xy`` is off the plate, warn if it is far from every vertex (stacklevel: the
        caller of the public method)."""
        raw = as_number_array(name, xy)
        if np.iscomplexobj(raw) or raw.shape != (2,):
            raise ValueError(f"{name} must be a point (x, y) of two real numbers in m, "
                             f"got {xy!r}")
        pt = np.asarray(check_finite(name, raw), dtype=float)
        locate_points(self.mesh, pt[:, None], name, "the plate mesh")
        vertex = self.nearest_vertex(pt)
        p = self.mesh.p
        dist = float(np.hypot(*(p[:, vertex] - pt)))
        f = self.mesh.facets
        at = np.any(f == vertex, axis=0)
        h = float(np.mean(np.linalg.norm(p[:, f[1, at]] - p[:, f[0, at]], axis=0)))
        if dist > SNAP_WARNING_FRACTION * h:
            warnings.warn(
                f"{name} = ({pt[0]:.6g}, {pt[1]:.6g}) m is {dist:.3g} m from the nearest mesh "
                f"vertex {vertex} at ({p[0, vertex]:.6g}, {p[1, vertex]:.6g}) m, more than "
                f"{SNAP_WARNING_FRACTION:g} x the local cell size ({h:.3g} m): the {what} is "
                "applied at that vertex; refine the mesh or put a vertex at the point",
                PointSnapWarning, stacklevel=3)
        return vertex

    def add_point_mass(self, xy, mass: float) -> int:
        """Add a point mass (kg) at the vertex nearest ``xy`` (m); return the vertex index.

        The mass sits on the w-DOF of that vertex, not at ``xy`` itself: put a vertex where
        the mass is. A point off the plate raises ``ValueError`` (naming ``xy``, the point
        and its distance to the mesh); a point farther than half the local cell size (the
        mean length of the edges at the vertex) from the vertex warns
        (:class:`PointSnapWarning`): the mass moves by more than a rounding of the mesh.
        """
        check_positive("mass", mass, "kg")
        vertex = self._snap(xy, "add_point_mass: xy", "point mass")
        self.point_masses.append((vertex, float(mass)))
        return vertex

    def add_spring(self, xy, stiffness: float) -> int:
        """Add a translational spring to ground (N/m) at the vertex nearest ``xy`` (m); return
        the vertex index.

        As for :meth:`add_point_mass`: the spring acts on the w-DOF of that vertex; a point off
        the plate raises ``ValueError``, one farther than half the local cell size from the
        vertex warns (:class:`PointSnapWarning`).
        """
        check_positive("stiffness", stiffness, "N/m")
        vertex = self._snap(xy, "add_spring: xy", "spring")
        self.springs.append((vertex, float(stiffness)))
        return vertex

    def _lumped(self, items) -> sp.csr_matrix:
        dofs = self.w_dofs[[v for v, _ in items]] if items else np.zeros(0, dtype=int)
        values = [c for _, c in items]
        return sp.csr_matrix((values, (dofs, dofs)), shape=(self.ndofs, self.ndofs))

    def stiffness(self) -> sp.csr_matrix:
        """Stiffness matrix K_s (N/m on w-DOFs): bending plus springs to ground."""
        return (self._K + self._lumped(self.springs)).tocsr()

    def mass(self) -> sp.csr_matrix:
        """Mass matrix M_s (kg on w-DOFs): distributed mass plus point masses."""
        return (self._M + self._lumped(self.point_masses)).tocsr()

    def probes(self, points, *, name: str = "points") -> sp.csr_matrix:
        """Matrix (n_points, ndofs) evaluating w at ``points`` (m).

        Parameters
        ----------
        points : array_like or sequence of tuple
            An array of shape (2, n_points) (row 0 the x, row 1 the y; nested lists too) or a
            list of tuples ``(x, y)`` (:func:`~skfem_narrowgap.fe.meshes.location.as_points`: a (2,
            2) array is two rows, ``[(x0, y0), (x1, y1)]`` two points).
        name : str
            The argument's name in the error messages.

        Returns
        -------
        scipy.sparse.csr_matrix
            Shape (n_points, ndofs): ``probes(points) @ U`` is w (m) at the points.

        Raises
        ------
        ValueError
            A point lies off the plate (the message gives the point and its distance to the
            mesh; a point within :data:`~skfem_narrowgap.fe.meshes.location.POINT_TOLERANCE` times
            the median edge length of the boundary counts as on it), or ``points`` has another
            shape.
        """
        pts = as_points(name, points)
        key = pts.tobytes()
        probes = self._probes.get(key)
        if probes is None:  # a launch analysis asks for the same points at every batch
            probes = probe_matrix(self.dof_basis, pts, name, "the plate mesh")
            if len(self._probes) >= PROBE_SETS_KEPT:
                self._probes.pop(next(iter(self._probes)))
            self._probes[key] = probes
        return probes.copy()

    def dofs_for(self, bc_by_edge: dict[str, str], point_supports=()) -> np.ndarray:
        """DOF indices to eliminate (e.g. ``skfem.condense(K, M, D=...)``) for the supports.

        Parameters
        ----------
        bc_by_edge : dict of str to str
            Boundary name (a key of ``mesh.boundaries``) to ``"clamped"``,
            ``"simply_supported"`` (w = 0) or ``"free"``. Unlisted boundaries are free.
        point_supports : sequence of (x, y), optional
            Points (m) where w = 0, each item one point: w = 0 at the vertex nearest it. A
            point off the plate raises ``ValueError``; one farther than half the local cell
            size from that vertex warns (:class:`PointSnapWarning`), as for
            :meth:`add_point_mass`.

        Returns
        -------
        numpy.ndarray
            Sorted unique DOF indices.

        Notes
        -----
        Simply supported fixes w and its derivatives along the edge at the edge's vertices
        (BFS on x = const: ``u, u_y``; Argyris: ``u, u_y, u_yy``; Morley: ``u``); the twist
        ``u_xy`` stays free (a simply supported corner twists). Clamped also fixes the normal
        slope and its derivative along the edge (BFS: all four vertex DOFs; Argyris: ``u_x,
        u_xy`` and the facet ``u_n``; Morley: the facet ``u_n``). BFS and Argyris need edges
        parallel to x or y; Morley takes any boundary.
        """
        names = sorted(self.mesh.boundaries or {})
        table = _EDGE_DOFS[type(self.element)]
        vertices = []
        for j, xy in enumerate(point_supports):  # a loop, not a comprehension: stacklevel
            vertices.append(self._snap(xy, f"dofs_for: point_supports[{j}]", "point support"))
        dofs = [self.w_dofs[np.asarray(vertices, dtype=int)]]
        for name, condition in bc_by_edge.items():
            if name not in names:
                raise ValueError(f"unknown boundary {name!r}; the mesh has boundaries {names}")
            if condition not in CONDITIONS:
                raise ValueError(f"condition for {name!r} must be one of {CONDITIONS}, "
                                 f"got {condition!r}")
            if condition == "free":
                continue
            facets = self.mesh.boundaries[name]
            for direction in ("x", "y", ""):
                subset = facets[self._facet_direction[facets] == direction]
                if len(subset) == 0:
                    continue
                key = (condition, None if type(self.element) is ElementTriMorley else direction)
                if key not in table:
                    raise ValueError(f"{condition} edges of {type(self.element).__name__} must "
                                     f"be parallel to x or y; boundary {name!r} is oblique")
                dofs.append(self.dof_basis.get_dofs(subset).all(table[key]))
        return np.unique(np.concatenate(dofs)).astype(int)
