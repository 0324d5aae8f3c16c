"""Gap meshes: import 2-D meshes with named boundaries into scikit-fem, and build rectangles.

The gap between a panel and the wall is a plane 2-D domain (the panel outline, coordinates in
m) meshed with triangles or quadrilaterals.  Its edges carry names (``mesh.boundaries[name]``,
facet indices) so that a user can declare them open (p = 0) or closed; element sets are
``mesh.subdomains[name]``.  Any file meshio reads is accepted (Gmsh ``.msh`` 2.2 / 4.1, VTK,
VTU, ...); Gmsh physical groups become the names.  The conversion itself is scikit-fem's
:func:`skfem.io.meshio.from_meshio`; this module cleans the meshio data first and checks it:

* points with z = const are projected to the x-y plane; a tilted or curved surface, a volume
  mesh, mixed or unsupported 2-D cell types and an empty mesh raise :class:`MeshFormatError`,
  whose message lists what the file holds;
* Gmsh 2.2 physical groups are matched by (dimension, tag) -- Gmsh numbers them per dimension,
  and scikit-fem's own 2.2 parser matches the tag only (``Physical Surface(1)`` then takes the
  name of ``Physical Curve(1)``); scikit-fem's ``gmsh:bounding_entities`` pseudo-subdomain
  is dropped;
* points used by no 2-D cell are removed (they would be singular degrees of freedom), cells
  listed twice (Gmsh 2.2 writes an element once per physical group) are merged;
* boundaries of quadratic meshes (``line3`` edges, which scikit-fem 12 ignores) are kept;
* every named edge must be an edge of the mesh, every element must have a nonzero area.
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable
from os import PathLike
from pathlib import Path

import meshio
import numpy as np
import skfem
from skfem.io.meshio import from_meshio as _skfem_from_meshio

from skfem_narrowgap._checks import check_finite, check_positive

__all__ = [
    "MeshFormatError",
    "BoundaryNotFoundError",
    "SubdomainNotFoundError",
    "load_mesh",
    "from_meshio",
    "require_boundaries",
    "union_boundary",
    "rectangle_mesh",
    "mesh_area",
    "boundary_length",
]

#: meshio 2-D cell type -> number of corner nodes (scikit-fem builds MeshTri1, MeshTri2,
#: MeshQuad1, MeshQuad2)
_FACE_TYPES = {"triangle": 3, "triangle6": 3, "quad": 4, "quad9": 4}
_VOLUME_PREFIXES = ("tetra", "hexahedron", "wedge", "pyramid")
_SURFACE_PREFIXES = ("triangle", "quad", "polygon")
_GMSH_DIM_NAMES = {0: "point", 1: "curve", 2: "surface", 3: "volume"}


class MeshFormatError(ValueError):
    """The mesh cannot be a 2-D gap domain (cell types, not planar, empty, bad edges...)."""


class _MessageKeyError(KeyError):
    def __str__(self) -> str:  # KeyError would quote the whole message
        return str(self.args[0]) if self.args else ""


class BoundaryNotFoundError(_MessageKeyError):
    """A boundary name the caller needs is not in the mesh."""


class SubdomainNotFoundError(_MessageKeyError):
    """A subdomain name the caller needs is not in the mesh."""


def _describe(m: meshio.Mesh) -> str:
    """List the points, cell types with counts and named groups of a meshio mesh."""
    counts: dict[str, int] = {}
    for block in m.cells:
        counts[block.type] = counts.get(block.type, 0) + len(block.data)
    cells = ", ".join(f"{k}: {v}" for k, v in counts.items()) or "none"
    groups = [
        f"{name!r} ({_GMSH_DIM_NAMES.get(int(v[1]), v[1])}, tag {int(v[0])})"
        if len(v) >= 2 else repr(name)
        for name, v in (m.field_data or {}).items()
    ]
    sets = [repr(k) for k in (m.cell_sets or {})
            if not k.startswith("gmsh:") and k not in (m.field_data or {})]
    return (f"the mesh holds {len(m.points)} points; cells: {cells}; "
            f"physical groups: {', '.join(groups) or 'none'}"
            + (f"; cell sets: {', '.join(sets)}" if sets else ""))


def _available(mesh: skfem.Mesh) -> str:
    bnd = ", ".join(f"{k!r} ({len(v)} facets)" for k, v in (mesh.boundaries or {}).items())
    sub = ", ".join(f"{k!r} ({len(v)} elements)" for k, v in (mesh.subdomains or {}).items())
    return f"available boundaries: {bnd or 'none'}; subdomains: {sub or 'none'}"


def _named_sets(m: meshio.Mesh, face_type: str) -> dict[str, dict[str, list]]:
    """Return ``{name: {"face"|"edge": [(block, local indices), ...]}}`` of the named groups."""
    kinds = [
        "face" if b.type == face_type else "edge" if b.type.startswith("line") else None
        for b in m.cells
    ]
    sets: dict[str, dict[str, list]] = {}

    def add(name, kind, block, idx):
        if kind is not None and len(idx):
            parts = sets.setdefault(name, {}).setdefault(kind, [])
            parts.append((block, np.asarray(idx, dtype=np.int64)))

    for name, members in (m.cell_sets or {}).items():
        if name.startswith("gmsh:"):
            continue
        for i, idx in enumerate(members[: len(m.cells)]):
            if idx is not None:
                add(name, kinds[i], i, idx)
    tags = m.cell_data.get("gmsh:physical")
    if tags is not None and len(tags) == len(m.cells):
        # Gmsh numbers physical groups per dimension: match on (dimension, tag), and give
        # unnamed groups (not in field_data) their number as a name.
        known = {(int(v[1]), int(v[0])): k for k, v in (m.field_data or {}).items() if len(v) >= 2}
        for i, kind in enumerate(kinds):
            dim = {"face": 2, "edge": 1}.get(kind)
            for tag in np.unique(tags[i]) if dim else ():
                name = known.get((dim, int(tag)), str(int(tag)))
                if tag > 0 and name not in (m.cell_sets or {}):  # 4.1: cell sets hold all
                    add(name, kind, i, np.flatnonzero(tags[i] == tag))
    return sets


def _check_planar(points: np.ndarray, source: str, what: str) -> np.ndarray:
    """Return the x-y coordinates; raise unless all points lie in a plane z = const."""
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise MeshFormatError(f"{source}: points must have 2 or 3 coordinates, "
                              f"got an array of shape {points.shape}")
    if not np.all(np.isfinite(points)):
        raise MeshFormatError(f"{source}: the point coordinates contain NaN or inf")
    xy = points[:, :2]
    if points.shape[1] == 2:
        return xy
    diameter = float(np.max(np.ptp(points, axis=0)))
    tol = 1e-9 * max(diameter, np.finfo(float).tiny)
    z = points[:, 2]
    if np.ptp(z) <= tol:
        return xy
    centred = points - points.mean(axis=0)
    normal = np.linalg.svd(centred, full_matrices=False)[2][-1]
    normal = normal * np.sign(normal[np.argmax(np.abs(normal))])
    deviation = float(np.max(np.abs(centred @ normal)))
    where = f"z varies over [{z.min():.6g}, {z.max():.6g}] m"
    if deviation <= tol:
        raise MeshFormatError(
            f"{source}: the cells lie in a tilted plane with unit normal "
            f"({normal[0]:.4g}, {normal[1]:.4g}, {normal[2]:.4g}), {where}; only planes "
            f"z = const are accepted: rotate the mesh into the x-y plane; {what}")
    raise MeshFormatError(
        f"{source}: the surface is not planar: {where} and the points deviate up to "
        f"{deviation:.3g} m from the best-fit plane; the gap must be a plane z = const; {what}")


def _face_type(m: meshio.Mesh, source: str, what: str) -> str:
    """Return the one usable 2-D cell type of ``m``; raise for anything else."""
    types = {b.type for b in m.cells if len(b.data)}
    volume = sorted(t for t in types if t.startswith(_VOLUME_PREFIXES))
    faces = sorted(t for t in types if t.startswith(_SURFACE_PREFIXES))
    if len(m.points) == 0 or not types:
        raise MeshFormatError(f"{source}: the mesh is empty; {what}")
    if volume:
        raise MeshFormatError(
            f"{source}: a 3-D volume mesh ({', '.join(volume)} cells) is not a gap domain; "
            f"give the 2-D mesh of the gap (Gmsh: only a Physical Surface); {what}")
    if not faces:
        raise MeshFormatError(
            f"{source}: no 2-D cells (triangle or quad); a Gmsh file with physical curves but "
            f"no Physical Surface holds only the curves -- add Physical Surface(\"gap\"); {what}")
    if len(faces) > 1:
        raise MeshFormatError(
            f"{source}: mixed 2-D cell types {' and '.join(faces)} cannot form one scikit-fem "
            "mesh; mesh with one type (Gmsh: recombine all surfaces, or none); " + what)
    if faces[0] not in _FACE_TYPES:
        raise MeshFormatError(f"{source}: cell type {faces[0]!r} is not supported; supported "
                              f"2-D types: {', '.join(_FACE_TYPES)}; {what}")
    return faces[0]


def _check_areas(p: np.ndarray, corners: np.ndarray, source: str, face_type: str) -> None:
    """Raise if a cell (corner indices in the rows of ``corners``) has zero area."""
    c = p[corners]
    area = 0.5 * np.sum(c[:, :, 0] * np.roll(c[:, :, 1], -1, axis=1)
                        - np.roll(c[:, :, 0], -1, axis=1) * c[:, :, 1], axis=1)
    small = np.abs(area) <= 1e-12 * float(np.max(np.ptp(p, axis=0))) ** 2
    if np.any(small):
        raise MeshFormatError(f"{source}: {np.count_nonzero(small)} of {len(c)} {face_type} "
                              f"cells have zero area (first: cell {np.flatnonzero(small)[0]})")


def _unique_rows(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unique rows in order of first appearance, their first indices and the inverse map."""
    u, first, inverse = np.unique(a, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)
    return u[order], first[order], np.argsort(order)[inverse.ravel()]


def _convert(m: meshio.Mesh, source: str) -> skfem.Mesh:
    if not isinstance(m, meshio.Mesh):
        raise TypeError(f"{source} must be a meshio.Mesh, got {type(m).__name__}")
    what = _describe(m)
    face_type = _face_type(m, source, what)
    ncorner = _FACE_TYPES[face_type]

    # concatenate the blocks, keep the corners of the edges, merge duplicated cells
    blocks = {"face": [i for i, b in enumerate(m.cells) if b.type == face_type],
              "edge": [i for i, b in enumerate(m.cells) if b.type.startswith("line")]}
    offsets = {}
    for kind, ids in blocks.items():
        sizes = [len(m.cells[i].data) for i in ids]
        offsets[kind] = dict(zip(ids, np.cumsum([0] + sizes)[:-1], strict=True))
    t, keep, t_inv = _unique_rows(
        np.concatenate([m.cells[i].data for i in blocks["face"]]).astype(np.int64))
    edges = np.zeros((0, 2), dtype=np.int64)
    if blocks["edge"]:
        edges = np.sort(np.concatenate([m.cells[i].data[:, :2] for i in blocks["edge"]]), axis=1)
    edges, _, e_inv = _unique_rows(edges.astype(np.int64))

    # renumber: corner vertices first, then the higher-order nodes; drop unused points
    corners = np.unique(t[:, :ncorner])
    nodes = np.concatenate([corners, np.setdiff1d(np.unique(t), corners)])
    new = np.full(len(m.points), -1, dtype=np.int64)
    new[nodes] = np.arange(len(nodes))
    t, edges = new[t], new[edges]
    p = _check_planar(np.asarray(m.points, dtype=float)[nodes], source, what)
    _check_areas(p, t[:, :ncorner], source, face_type)
    on_mesh = np.all((edges >= 0) & (edges < len(corners)), axis=1)
    edge_new = np.cumsum(on_mesh) - 1  # index among the edges kept (those on the mesh)

    # a clean meshio.Mesh for scikit-fem: one 2-D block first, then one "line" block
    cells = [(face_type, t)]
    cell_data = {  # scikit-fem's own encoding of names (Mesh.save), one int per 2-D cell
        k: [np.concatenate([v[i] for i in blocks["face"]])[keep]]
        for k, v in m.cell_data.items() if k.startswith("skfem:")}
    if np.any(on_mesh):
        cells.append(("line", edges[on_mesh]))
        for v in cell_data.values():
            v.append(np.zeros(np.count_nonzero(on_mesh), dtype=v[0].dtype))
    cell_sets, expected = {}, {}
    for name, by_kind in _named_sets(m, face_type).items():
        idx = {kind: np.unique(np.concatenate([
            (t_inv if kind == "face" else e_inv)[offsets[kind][i] + j] for i, j in parts]))
            for kind, parts in by_kind.items()}
        members = [idx.get("face", np.zeros(0, dtype=np.int64))]
        if "edge" in idx:
            expected[name] = len(idx["edge"])
            members.append(edge_new[idx["edge"][on_mesh[idx["edge"]]]])
        elif len(cells) > 1:
            members.append(np.zeros(0, dtype=np.int64))
        cell_sets[name] = members[: len(cells)]
    mesh = _skfem_from_meshio(meshio.Mesh(p, cells, cell_data=cell_data, cell_sets=cell_sets))
    for name, n in expected.items():
        found = len((mesh.boundaries or {}).get(name, ()))
        if found != n:
            raise MeshFormatError(
                f"{source}: {n - found} of the {n} edges of boundary {name!r} are not edges of "
                f"the {face_type} cells (non-conforming, or from another mesh); {what}")
    return mesh


def from_meshio(m: meshio.Mesh, boundaries: Iterable[str] | None = None) -> skfem.Mesh:
    """Convert a 2-D :class:`meshio.Mesh` to a scikit-fem mesh with named boundaries.

    Parameters
    ----------
    m
        Mesh with one 2-D cell type: ``triangle`` -> :class:`skfem.MeshTri1`, ``quad`` ->
        :class:`skfem.MeshQuad1`, ``triangle6`` -> :class:`skfem.MeshTri2`, ``quad9`` ->
        :class:`skfem.MeshQuad2`; points (m) with 2 coordinates or 3 with z = const.
        Named edge sets (Gmsh physical curves, meshio cell sets of ``line``/``line3`` cells,
        scikit-fem's ``skfem:b:`` cell data) become ``mesh.boundaries``; named 2-D cell sets
        become ``mesh.subdomains``.  Unnamed Gmsh physical groups are named by their tag.
    boundaries
        Names that must be present, see :func:`require_boundaries`.

    Returns
    -------
    skfem.Mesh
        The mesh in the x-y plane, points used by no cell removed.

    Raises
    ------
    MeshFormatError
        Empty, volume, mixed-type, tilted or curved mesh, degenerate cells, or named edges
        which are not edges of the mesh; the message lists the cell types and groups.
    BoundaryNotFoundError
        A name in ``boundaries`` is missing.
    """
    return require_boundaries(_convert(m, "meshio.Mesh"), boundaries or ())


def load_mesh(path: str | PathLike, boundaries: Iterable[str] | None = None,
              file_format: str | None = None) -> skfem.Mesh:
    """Read a 2-D gap mesh from any file meshio reads (Gmsh .msh 2.2/4.1, .vtk, .vtu, ...).

    Parameters
    ----------
    path
        The mesh file; coordinates in m.
    boundaries
        Names that must be present (e.g. ``["left", "right"]``), see :func:`require_boundaries`.
    file_format
        meshio format name, if the file suffix does not tell it.

    Returns
    -------
    skfem.Mesh
        See :func:`from_meshio`.

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    MeshFormatError
        meshio cannot read the file, or the mesh is no 2-D gap domain (see :func:`from_meshio`).
    BoundaryNotFoundError
        A name in ``boundaries`` is missing.
    """
    path = str(path)
    if file_format is None and path.lower().endswith(".msh"):
        file_format = "gmsh"  # else meshio tries ANSYS first and prints its failure
    try:
        m = meshio.read(path, file_format=file_format)
    except meshio.ReadError as exc:
        if not Path(path).exists():
            raise FileNotFoundError(f"mesh file not found: {path}") from exc
        raise MeshFormatError(f"meshio cannot read {path}: {exc}") from exc
    return require_boundaries(_convert(m, path), boundaries or ())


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
