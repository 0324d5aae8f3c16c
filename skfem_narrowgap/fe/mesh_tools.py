"""The mesh library of the gap: a structured rectangle with named edges, the area of a mesh and
the length of a named boundary, checks and unions of boundary names, and the errors of the
mesh modules.

Part of :mod:`skfem_narrowgap.fe.mesh`, which exports and documents the public names
(:func:`~skfem_narrowgap.fe.mesh.rectangle_mesh`, :func:`~skfem_narrowgap.fe.mesh.mesh_area`,
:func:`~skfem_narrowgap.fe.mesh.boundary_length`,
:func:`~skfem_narrowgap.fe.mesh.require_boundaries`,
:func:`~skfem_narrowgap.fe.mesh.union_boundary`,
:class:`~skfem_narrowgap.fe.mesh.MeshFormatError`,
:class:`~skfem_narrowgap.fe.mesh.BoundaryNotFoundError`,
:class:`~skfem_narrowgap.fe.mesh.SubdomainNotFoundError`); import them from there.
Coordinates in m.
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable

import numpy as np
import skfem

from .._checks import check_finite, check_positive

# The public names are documented once, in skfem_narrowgap.fe.mesh (their __all__).
__all__: list[str] = []

#: The module the errors report (tracebacks, ``repr``, pickles) and are documented in.
PUBLIC_MODULE = "skfem_narrowgap.fe.mesh"


class MeshFormatError(ValueError):
    """The mesh cannot be a 2-D gap domain (cell types, not planar, empty, bad edges...)."""

    __module__ = PUBLIC_MODULE


class _MessageKeyError(KeyError):
    __module__ = PUBLIC_MODULE

    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0]) if self.args else ""


class BoundaryNotFoundError(_MessageKeyError):
    """A boundary name the caller needs is not in the mesh."""

    __module__ = PUBLIC_MODULE


class SubdomainNotFoundError(_MessageKeyError):
    """A subdomain name the caller needs is not in the mesh."""

    __module__ = PUBLIC_MODULE


def _available(mesh: skfem.Mesh) -> str:
    bnd = ", ".join(f"{k!r} ({len(v)} facets)" for k, v in (mesh.boundaries or {}).items())
    sub = ", ".join(f"{k!r} ({len(v)} elements)" for k, v in (mesh.subdomains or {}).items())
    return f"available boundaries: {bnd or 'none'}; subdomains: {sub or 'none'}"


def require_boundaries(mesh: skfem.Mesh, names: str | Iterable[str]) -> skfem.Mesh:
    """Return ``mesh`` unchanged if it has a boundary for each of ``names``.

    Parameters
    ----------
    mesh
        The gap mesh.
    names
        One boundary name or several.

    Raises
    ------
    BoundaryNotFoundError
        A name is missing, or its boundary has no facets; the message lists the available
        boundary and subdomain names.
    """
    names = [names] if isinstance(names, str) else list(names)
    available = mesh.boundaries or {}
    missing = [n for n in names if len(available.get(n, ())) == 0]
    if missing:
        raise BoundaryNotFoundError(
            f"the mesh has no boundary named {', '.join(map(repr, missing))}; "
            + _available(mesh))
    return mesh


def union_boundary(mesh: skfem.Mesh, names: Iterable[str], new_name: str) -> skfem.Mesh:
    """Return a copy of ``mesh`` with the boundary ``new_name``, the union of ``names``.

    Parameters
    ----------
    mesh
        The gap mesh; it is not changed.
    names
        Existing boundary names, e.g. ``["left", "right"]`` for a panel open at two edges.
    new_name
        Name of the combined boundary (facet indices, sorted, without orientation); it must
        not exist yet.

    Raises
    ------
    BoundaryNotFoundError
        A name in ``names`` is missing.
    ValueError
        ``new_name`` exists already, or ``names`` is empty.
    """
    if not isinstance(new_name, str) or not new_name:
        raise ValueError(f"new_name must be a non-empty string, got {new_name!r}")
    if new_name in (mesh.boundaries or {}):
        raise ValueError(f"new_name: the mesh already has a boundary {new_name!r}; "
                         + _available(mesh))
    names = [names] if isinstance(names, str) else list(names)
    if not names:
        raise ValueError("names must list at least one boundary name, got []")
    require_boundaries(mesh, names)
    facets = np.unique(np.concatenate([np.asarray(mesh.boundaries[n]) for n in names]))
    return mesh.with_boundaries({new_name: facets.astype(np.int32)})



def _check_count(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer number of elements, got {value!r}")
    if value < 1:
        raise ValueError(f"{name} must be >= 1 (valid range: 1, 2, ...), got {value!r}")
    return int(value)


def rectangle_mesh(lx: float, ly: float, nx: int, ny: int, kind: str = "quad",
                   center: tuple[float, float] = (0.0, 0.0)) -> skfem.Mesh:
    """Structured mesh of a rectangular panel of half-lengths ``lx``, ``ly`` (m).

    Parameters
    ----------
    lx, ly
        Half-lengths (m) of the panel in x and y, > 0: the panel covers
        x in [cx - lx, cx + lx], y in [cy - ly, cy + ly].
    nx, ny
        Number of element columns and rows, integers >= 1.
    kind
        ``"quad"``: ``nx ny`` quadrilaterals (:class:`skfem.MeshQuad1`); ``"tri"``:
        ``2 nx ny`` triangles (:class:`skfem.MeshTri1`).
    center
        Centre (cx, cy) of the panel (m).

    Returns
    -------
    skfem.Mesh
        With boundaries ``"left"`` (x = cx - lx), ``"right"`` (x = cx + lx), ``"bottom"``
        (y = cy - ly), ``"top"`` (y = cy + ly), ``"perimeter"`` (all four) and the subdomain
        ``"gap"`` (all elements).
    """
    check_positive("lx", lx, "m")
    check_positive("ly", ly, "m")
    nx, ny = _check_count("nx", nx), _check_count("ny", ny)
    types = {"quad": skfem.MeshQuad1, "tri": skfem.MeshTri1}
    if kind not in types:
        raise ValueError(f"kind must be one of {', '.join(map(repr, types))}, got {kind!r}")
    if np.shape(center) != (2,):
        raise ValueError(f"center must be a pair (cx, cy) in m, got {center!r}")
    cx, cy = (float(c) for c in check_finite("center", np.asarray(center, dtype=float)))
    x = cx + np.linspace(-lx, lx, nx + 1)
    y = cy + np.linspace(-ly, ly, ny + 1)
    mesh = types[kind].init_tensor(x, y)
    tol = 1e-6 * min(lx / nx, ly / ny)
    edges = {"left": (0, x[0]), "right": (0, x[-1]), "bottom": (1, y[0]), "top": (1, y[-1])}
    mesh = mesh.with_boundaries({
        name: (lambda X, d=d, c=c: np.abs(X[d] - c) < tol) for name, (d, c) in edges.items()})
    return mesh.with_boundaries({"perimeter": mesh.boundary_facets()}).with_subdomains(
        {"gap": np.arange(mesh.nelements, dtype=np.int32)})



def _one(w):
    return np.ones_like(w.x[0])


def mesh_area(mesh: skfem.Mesh, subdomain: str | None = None) -> float:
    """Area (m^2) of the mesh, or of its subdomain ``subdomain`` (else SubdomainNotFoundError)."""
    elements = None
    if subdomain is not None:
        if subdomain not in (mesh.subdomains or {}):
            raise SubdomainNotFoundError(f"the mesh has no subdomain named {subdomain!r}; "
                           + _available(mesh))
        elements = mesh.subdomains[subdomain]
    basis = skfem.CellBasis(mesh, mesh.elem(), elements=elements)
    return float(skfem.Functional(_one).assemble(basis))


def boundary_length(mesh: skfem.Mesh, name: str) -> float:
    """Length (m) of the named boundary ``name``."""
    require_boundaries(mesh, [name])
    basis = skfem.FacetBasis(mesh, mesh.elem(), facets=np.asarray(mesh.boundaries[name]))
    return float(skfem.Functional(_one).assemble(basis))

