"""The named parts of a mesh (boundaries, subdomains): lookups that name what exists, unions
of boundaries, the length of a boundary and the area of a mesh or subdomain. Lengths in m,
areas in m^2.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import skfem

from .errors import BoundaryNotFoundError, SubdomainNotFoundError, available_parts

__all__ = ["require_boundaries", "union_boundary", "boundary_length", "mesh_area"]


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
            + available_parts(mesh))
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
                         + available_parts(mesh))
    names = [names] if isinstance(names, str) else list(names)
    if not names:
        raise ValueError("names must list at least one boundary name, got []")
    require_boundaries(mesh, names)
    facets = np.unique(np.concatenate([np.asarray(mesh.boundaries[n]) for n in names]))
    return mesh.with_boundaries({new_name: facets.astype(np.int32)})


def _one(w):
    return np.ones_like(w.x[0])


def mesh_area(mesh: skfem.Mesh, subdomain: str | None = None) -> float:
    """Area (m^2) of the mesh, or of its subdomain ``subdomain`` (else SubdomainNotFoundError)."""
    elements = None
    if subdomain is not None:
        if subdomain not in (mesh.subdomains or {}):
            raise SubdomainNotFoundError(f"the mesh has no subdomain named {subdomain!r}; "
                           + available_parts(mesh))
        elements = mesh.subdomains[subdomain]
    basis = skfem.CellBasis(mesh, mesh.elem(), elements=elements)
    return float(skfem.Functional(_one).assemble(basis))


def boundary_length(mesh: skfem.Mesh, name: str) -> float:
    """Length (m) of the named boundary ``name``."""
    require_boundaries(mesh, [name])
    basis = skfem.FacetBasis(mesh, mesh.elem(), facets=np.asarray(mesh.boundaries[name]))
    return float(skfem.Functional(_one).assemble(basis))
