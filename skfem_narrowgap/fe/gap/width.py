"""The gap width h0 of a finite element gap: a number, a function h0(x, y) or a DOF vector,
and the in-plane length scale of its narrowness. Lengths in m.
"""

from __future__ import annotations

import numbers

import numpy as np
import skfem

from ..._checks import check_positive
from ..meshes.parts import mesh_area

__all__ = ["parse_gap_width", "gap_width_at", "half_width"]


def parse_gap_width(h0, n_dofs: int):
    """``(h0, uniform)``: a number (m, > 0) as a float and True, else a function ``h0(x, y)``
    or a DOF vector of ``n_dofs`` entries (validated at the quadrature points by
    :func:`gap_width_at`) and False."""
    if isinstance(h0, numbers.Number) and not isinstance(h0, bool):
        check_positive("h0", h0, "m")
        return float(h0), True
    if isinstance(h0, np.ndarray) and h0.ndim == 1:
        if h0.shape[0] != n_dofs:
            raise ValueError(f"h0 as a DOF vector must have N = {n_dofs} entries "
                             f"(the pressure basis), got {h0.shape[0]}")
    elif not callable(h0):
        raise TypeError(f"h0 must be a number (m), a function h0(x, y) or a DOF vector, "
                        f"got {type(h0).__name__}")
    return h0, False


def gap_width_at(h0, basis: skfem.CellBasis | skfem.FacetBasis) -> np.ndarray:
    """The gap width (m) at the quadrature points of ``basis``; raise unless finite and > 0."""
    if callable(h0):
        x = np.asarray(basis.global_coordinates())
        h = np.asarray(h0(x[0], x[1]))
    else:
        h = np.asarray(basis.interpolate(h0))
    if np.iscomplexobj(h):
        raise ValueError("h0 must be real (m), got complex values")
    h = np.broadcast_to(np.asarray(h, dtype=float), basis.dx.shape)
    bad = ~(np.isfinite(h) & (h > 0))
    if np.any(bad):
        i = np.unravel_index(np.argmax(bad), h.shape)
        x = np.asarray(basis.global_coordinates())[(slice(None), *i)]
        raise ValueError(f"h0 must be finite and > 0 m everywhere in the gap (valid range: "
                         f"(0, inf)), got h0 = {h[i]!r} m at (x, y) = ({x[0]:.6g}, "
                         f"{x[1]:.6g}) m")
    return np.array(h)


def half_width(mesh: skfem.Mesh) -> float:
    """The in-plane length scale l (m) of the narrowness g = h0 / l: the smaller of the
    half-width of the bounding box and 2 A / P (area over perimeter; the half-side of a
    square, the radius of a circle)."""
    ext = 0.5 * float(np.min(mesh.p.max(axis=1) - mesh.p.min(axis=1)))
    facets = mesh.boundary_facets()
    edges = mesh.p[:, mesh.facets[1, facets]] - mesh.p[:, mesh.facets[0, facets]]
    perimeter = float(np.sum(np.linalg.norm(edges, axis=0)))
    return min(ext, 2 * mesh_area(mesh) / perimeter)
