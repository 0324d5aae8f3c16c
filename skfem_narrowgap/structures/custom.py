r"""A structure from a user's own scikit-fem basis and forms: membranes, own plate forms,
Reissner-Mindlin or sandwich plates, shells -- anything whose normal displacement is a
field (or a component of a field) on a 2-D mesh of the gap plane.

SI units, time dependence ``exp(i omega t)``: ``(K - omega^2 M) u = f``, K in N/m and M in
kg per unit DOF, ``w`` (m) along +z of the gap plane.
"""

from __future__ import annotations

import numbers

import numpy as np
import scipy.sparse as sp
import skfem
from skfem import Basis

from ..fe.face import Face, portable_element, rebuilt_element
from .contract import AssembledStructure

__all__ = ["SkfemStructure", "CONDITIONS", "structure_matrix"]

#: The edge conditions of :meth:`SkfemStructure.dofs_for` (``"simply_supported"`` is ``"w"``).
CONDITIONS = ("clamped", "w", "simply_supported", "free")


def structure_matrix(name: str, A, basis: skfem.CellBasis) -> sp.csr_matrix:
    """``A`` (a sparse or dense matrix, or a scikit-fem BilinearForm assembled on ``basis``)
    as a checked, real, symmetric CSR matrix on the basis's DOFs."""
    if isinstance(A, skfem.BilinearForm):
        A = A.assemble(basis)
    if not (sp.issparse(A) or isinstance(A, np.ndarray)):
        raise TypeError(f"{name} must be a scikit-fem BilinearForm or a matrix, got "
                        f"{type(A).__name__}")
    A = sp.csr_matrix(A)
    if A.shape != (basis.N, basis.N):
        raise ValueError(f"{name} must have shape ({basis.N}, {basis.N}) (the basis's DOFs), "
                         f"got {A.shape}")
    if np.iscomplexobj(A.data) or not np.all(np.isfinite(A.data)):
        raise ValueError(f"{name} must be real and finite (structural damping is the coupled "
                         "system's loss_factor)")
    scale = abs(A).max() if A.nnz else 0.0
    if scale and abs(A - A.T).max() > 1e-10 * scale:
        raise ValueError(f"{name} must be symmetric (|A - A^T| = {abs(A - A.T).max():.3g} "
                         f"against max |A| = {scale:.3g})")
    return A


class SkfemStructure(AssembledStructure):
    r"""A structure written in scikit-fem: its basis, stiffness and mass, and which field is
    the normal displacement ``w`` (m, +z of the gap plane).

    Parameters
    ----------
    basis : skfem.CellBasis
        The structure's basis on a 2-D mesh of the gap plane (coordinates in m; any element:
        scalar like ``ElementTriP1`` for a membrane or ``ElementTriMorley`` for a plate, or
        ``ElementVector`` / ``ElementComposite`` for a Reissner-Mindlin plate, a shell, ...).
    stiffness, mass : scikit-fem BilinearForm or matrix
        K (N/m per unit DOF) and M (kg per unit DOF): forms are assembled on ``basis``;
        matrices must have shape (basis.N, basis.N). Both real and symmetric.
    component : int, optional
        For a vector or composite element, the index of ``w`` among
        ``basis.split_bases()``; None (default) for a scalar element whose value is ``w``.
    name : str
        What it is, for messages.
    rigid : array_like, optional
        The DOF vector of a rigid translation by 1 m (base motion); default the projection
        of ``w = 1`` on w's basis (exact when constants are in it) and zero in every other
        field.

    Notes
    -----
    Supports (:meth:`dofs_for`): ``{boundary: "clamped"}`` fixes every DOF on the boundary's
    facets, ``"w"`` only those of ``w`` (a simply supported plate of a scalar element; a
    membrane's fixed rim); or pass DOF indices (``basis.get_dofs(...)``) to the coupled
    system directly. The matrices are read when a coupled system is built.
    """

    def __init__(self, basis: skfem.CellBasis, stiffness, mass, *, component: int | None = None,
                 name: str = "structure", rigid=None) -> None:
        if not isinstance(basis, skfem.CellBasis):
            raise TypeError(f"basis must be a scikit-fem CellBasis, got {type(basis).__name__}")
        if basis.mesh.dim() != 2:
            raise ValueError(f"basis must live on a 2-D mesh of the gap plane, got a "
                             f"{basis.mesh.dim()}-D {type(basis.mesh).__name__} (for a 3-D "
                             "solid use SolidFace)")
        if not isinstance(name, str) or not name:
            raise TypeError(f"name must be a non-empty str, got {name!r}")
        self.basis, self.name = basis, name
        self._K = structure_matrix("stiffness", stiffness, basis)
        self._M = structure_matrix("mass", mass, basis)
        if component is None:
            self.w_basis, trace = basis, None
            self.w_indices = np.arange(basis.N)
        else:
            subs = basis.split_bases()
            if isinstance(component, bool) or not isinstance(component, numbers.Integral) \
                    or not 0 <= component < len(subs):
                raise ValueError(f"component must be an index in [0, {len(subs) - 1}] (the "
                                 f"fields of {type(basis.elem).__name__}), got {component!r}")
            self.w_basis = subs[component]
            self.w_indices = np.asarray(basis.split_indices()[component])
            n = self.w_indices.size
            trace = sp.csr_matrix((np.ones(n), (np.arange(n), self.w_indices)),
                                  shape=(n, basis.N))
        self.component = component
        self.face = Face(self.w_basis, trace)
        self._rigid = None if rigid is None else self._check_rigid(rigid)

    @property
    def where(self) -> str:
        """The structure's mesh, as error messages name it."""
        return f"the mesh of {self.name}"

    def __getstate__(self) -> dict:
        """The state to pickle: the bases as their mesh, element
        (:func:`~skfem_narrowgap.fe.face.portable_element`: a global element as its class)
        and quadrature, made anew on unpickling."""
        state = self.__dict__.copy()
        basis = state.pop("basis")
        del state["w_basis"]
        state["basis_parts"] = (basis.mesh, portable_element(basis.elem), (basis.X, basis.W))
        return state

    def __setstate__(self, state: dict) -> None:
        state = dict(state)
        mesh, element, quadrature = state.pop("basis_parts")
        self.__dict__.update(state)
        self.basis = Basis(mesh, rebuilt_element(element), quadrature=quadrature)
        self.w_basis = self.basis if self.component is None else \
            self.basis.split_bases()[self.component]

    def _check_rigid(self, rigid) -> np.ndarray:
        r = np.asarray(rigid, dtype=float)
        if r.shape != (self.ndofs,) or not np.all(np.isfinite(r)):
            raise ValueError(f"rigid must be a finite DOF vector of shape ({self.ndofs},), got "
                             f"shape {r.shape}")
        return r

    def rigid_translation(self) -> np.ndarray:
        """The DOF vector of ``w = 1`` m (module docstring: ``rigid``)."""
        if self._rigid is None:
            w = self.w_basis.project(lambda x: 1.0 + 0.0 * x[0])
            r = np.zeros(self.ndofs)
            r[self.w_indices] = w
            self._rigid = r
        return self._rigid

    def dofs_for(self, conditions: dict, point_supports=()) -> np.ndarray:
        """The DOFs to eliminate: ``{boundary name: "clamped" | "w" | "simply_supported" |
        "free"}`` (``"simply_supported"``: ``"w"``, as for a Kirchhoff plate of a scalar
        element) (class
        Notes) and ``w = 0`` at the face vertex nearest each point (m) of
        ``point_supports`` (a point off the mesh raises; one farther than half the local
        cell size from the vertex warns,
        :class:`~skfem_narrowgap.fe.meshes.location.PointSnapWarning`).
        """
        if not isinstance(conditions, dict):
            raise TypeError(f"conditions must be a dict {{boundary name: condition}}, got "
                            f"{conditions!r}")
        mesh = self.basis.mesh
        names = sorted(mesh.boundaries or {})
        out = [np.zeros(0, dtype=int)]
        for boundary, condition in conditions.items():
            if boundary not in names:
                raise ValueError(f"unknown boundary {boundary!r}; the mesh has boundaries "
                                 f"{names}")
            if condition not in CONDITIONS:
                raise ValueError(f"condition for {boundary!r} must be one of {CONDITIONS}, got "
                                 f"{condition!r}")
            facets = mesh.boundaries[boundary]
            if condition == "clamped":
                out.append(self.basis.get_dofs(facets).all())
            elif condition in ("w", "simply_supported"):
                local = self.w_basis.get_dofs(facets)
                tangential = sorted(set(local.nodal) - {"u"})
                if tangential:  # C1 elements (BFS, Argyris): w on the edge needs them too
                    raise ValueError(
                        f"condition {condition!r} on {boundary!r}: w along an edge of "
                        f"{type(self.w_basis.elem).__name__} also depends on its nodal "
                        f"derivative DOFs {tangential}; fix the tangential ones by DOF index "
                        "(basis.get_dofs(...).all([...])), or use Plate, which does")
                w = local.all("u") if "u" in local.nodal or "u" in local.facet else \
                    local.all()
                out.append(self.w_indices[w])
        out += self.point_support_dofs(point_supports)
        return np.unique(np.concatenate(out)).astype(int)

    def __repr__(self) -> str:
        comp = "" if self.component is None else f", w = component {self.component}"
        return (f"SkfemStructure({self.name!r}, {type(self.basis.elem).__name__} on "
                f"{type(self.basis.mesh).__name__}, {self.ndofs} DOFs{comp})")
