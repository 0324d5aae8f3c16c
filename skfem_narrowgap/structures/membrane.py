r"""A tensioned membrane as a structure: a drum head, a microphone diaphragm, a film.

A flat membrane under a uniform isotropic tension :math:`T` (N/m, force per unit length of
any cut) with mass per unit area :math:`\mu` (kg/m^2) and no bending stiffness. Its
displacement :math:`w(x, y)` (m, along +z of the gap plane; +w opens a gap below it), time
dependence :math:`\exp(i\omega t)`, obeys

.. math:: -T \nabla^2 w - \omega^2 \mu w = p

under a pressure :math:`p` (Pa) pushing in +z; a fixed edge holds :math:`w = 0`, a free edge
(no force across it) :math:`\partial w / \partial n = 0`, the natural condition. The weak form,
for every test function :math:`v` vanishing on the fixed edges,

.. math:: \int T \nabla w \cdot \nabla v \, dA - \omega^2 \int \mu w v \, dA = \int p v \, dA,

gives :math:`K = T \int \nabla\phi_i \cdot \nabla\phi_j \, dA` (N/m per unit DOF) and
:math:`M = \mu \int \phi_i \phi_j \, dA` (kg per unit DOF) on a Lagrange element (P1, P2
triangles, Q1, Q2 quadrilaterals). Its vacuum modes are those of the wave equation at the
speed :math:`c = \sqrt{T/\mu}`: on a disc of radius :math:`a` with a fixed rim
:math:`f_{mn} = j_{mn} c / (2\pi a)` (:math:`j_{mn}` the n-th zero of :math:`J_m`), on an
:math:`a \times b` rectangle :math:`f_{mn} = (c/2)\sqrt{(m/a)^2 + (n/b)^2}` (Rayleigh, *The
Theory of Sound*, vol. 1, sections 194-200; Morse and Ingard, *Theoretical Acoustics*, section
5.2). The face's ``w`` is the membrane's own field, so :math:`M = \mu \int w w' dA` is
:math:`\mu` times the face's area matrix: the generalized mass of a mode is :math:`\mu` times
its face integral of :math:`w^2`.
"""

from __future__ import annotations

import numbers

import numpy as np
import skfem
from skfem import Basis, asm
from skfem.models.poisson import laplace, mass

from .custom import SkfemStructure

__all__ = ["Membrane"]


def _positive(name: str, value, unit: str) -> float:
    """``float(value)`` for a finite real number > 0, else an error naming the parameter,
    its value and the valid range."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number ({unit}, valid range: (0, inf)), got "
                        f"{value!r}")
    v = float(value)
    if not (np.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a finite number > 0 {unit} (valid range: (0, inf)), "
                         f"got {value!r}")
    return v


def _element(mesh: skfem.Mesh, element: skfem.Element | None) -> skfem.Element:
    """The membrane's element: by default the mesh's own (P1 on MeshTri, Q1 on MeshQuad, P2
    on MeshTri2: isoparametric); a given one must be a scalar H1 (Lagrange-type) element of
    the mesh's cells."""
    if element is None:
        element = mesh.elem()
    if not isinstance(element, skfem.ElementH1) or isinstance(element, skfem.ElementVector):
        raise TypeError(f"element must be a scalar H1 element (ElementTriP1, ElementTriP2, "
                        f"ElementQuad1, ElementQuad2, ...: its value is w), got "
                        f"{type(element).__name__}")
    if element.refdom is not mesh.elem.refdom:
        raise ValueError(f"element {type(element).__name__} is for {element.refdom.__name__} "
                         f"cells, the mesh {type(mesh).__name__} has "
                         f"{mesh.elem.refdom.__name__} cells")
    return element


class Membrane(SkfemStructure):
    r"""A tensioned membrane (module docstring): tension ``T`` (N/m), mass per unit area
    ``mu`` (kg/m^2), on a 2-D mesh of the gap plane.

    A :class:`~skfem_narrowgap.structures.custom.SkfemStructure` whose two forms are written
    for you: ``K = T int grad w . grad w' dA`` and ``M = mu int w w' dA``; everything else
    (supports, the face, probes, pickling) is SkfemStructure's.

    Parameters
    ----------
    mesh : skfem.Mesh
        A 2-D mesh of the membrane in the gap plane (coordinates in m), its edges named
        (``mesh.with_boundaries({"rim": mesh.boundary_facets()})``, Gmsh physical groups).
    tension : float
        T, the uniform isotropic tension, N/m (> 0).
    surface_density : float
        mu, the mass per unit area, kg/m^2 (> 0): density times thickness.
    element : skfem.Element, optional
        A scalar H1 element of the mesh's cells; default the mesh's own: ``ElementTriP1`` on
        a MeshTri, ``ElementQuad1`` on a MeshQuad, ``ElementTriP2`` on a MeshTri2.
    name : str
        What it is, for messages.

    Attributes
    ----------
    tension, surface_density : float
        T (N/m) and mu (kg/m^2).
    basis : skfem.CellBasis
        The membrane's basis.

    Raises
    ------
    ValueError
        ``tension`` or ``surface_density`` not finite and > 0; a mesh that is not 2-D; an
        element for other cells than the mesh's.
    TypeError
        A non-number tension or density; an element that is not scalar H1.

    Notes
    -----
    Supports are the coupled system's (``plate_bcs`` of
    :class:`~skfem_narrowgap.coupled.panel.CoupledPanel`, ``supports`` of
    :class:`~skfem_narrowgap.coupled.stack.PanelStack`), in SkfemStructure's conditions:
    ``{"rim": "w"}`` fixes the rim (``"clamped"`` is the same for a membrane), an edge left
    out is free. A membrane with no fixed edge has the rigid translation as a mode of zero
    frequency: fix an edge or give it springs.

    Examples
    --------
    >>> from skfem import MeshTri
    >>> from skfem_narrowgap import Membrane
    >>> mesh = MeshTri.init_circle(3).scaled(0.15)
    >>> mesh = mesh.with_boundaries({"rim": mesh.boundary_facets()})
    >>> drum = Membrane(mesh, tension=3000.0, surface_density=0.35)
    >>> round(drum.wave_speed, 2)   # sqrt(T / mu), m/s
    92.58
    """

    def __init__(self, mesh: skfem.Mesh, tension: float, surface_density: float,
                 element: skfem.Element | None = None, *, name: str = "membrane") -> None:
        if not isinstance(mesh, skfem.Mesh):
            raise TypeError(f"mesh must be a scikit-fem Mesh, got {type(mesh).__name__}")
        if mesh.dim() != 2:
            raise ValueError(f"mesh must be a 2-D mesh of the gap plane (dimension 2, "
                             f"coordinates in m), got a {mesh.dim()}-D {type(mesh).__name__} "
                             "(for a 3-D solid use SolidFace)")
        self.tension = _positive("tension", tension, "N/m")
        self.surface_density = _positive("surface_density", surface_density, "kg/m^2")
        basis = Basis(mesh, _element(mesh, element))
        super().__init__(basis, self.tension * asm(laplace, basis),
                         self.surface_density * asm(mass, basis), name=name)

    @property
    def wave_speed(self) -> float:
        """c = sqrt(T / mu), the speed of transverse waves, m/s."""
        return float(np.sqrt(self.tension / self.surface_density))

    def __repr__(self) -> str:
        return (f"Membrane({self.name!r}, T = {self.tension:g} N/m, mu = "
                f"{self.surface_density:g} kg/m^2, {type(self.basis.elem).__name__} on "
                f"{type(self.basis.mesh).__name__}, {self.ndofs} DOFs)")
