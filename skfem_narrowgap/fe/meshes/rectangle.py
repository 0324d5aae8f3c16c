"""A structured rectangle with named edges: the panel of the paper's benchmarks, and the quick
mesh of a script. Coordinates in m.
"""

from __future__ import annotations

import numbers

import numpy as np
import skfem

from ..._checks import check_finite, check_positive

__all__ = ["rectangle_mesh"]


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
