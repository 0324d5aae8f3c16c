"""Gap meshes read from files: 2-D meshes with named boundaries, into scikit-fem, checked.

The gap between a panel and the wall is a plane 2-D domain (the panel outline, coordinates in
m) meshed with triangles or quadrilaterals.  Its edges carry names (``mesh.boundaries[name]``,
facet indices) so that a user can declare them open (p = 0) or closed; element sets are
``mesh.subdomains[name]``.  Any file meshio reads is accepted (Gmsh ``.msh`` 2.2 / 4.1, VTK,
VTU, ...); Gmsh physical groups become the names.  The conversion itself is scikit-fem's
:func:`skfem.io.meshio.from_meshio`; this module cleans the meshio data first and checks it:

* points with z = const are projected to the x-y plane; a tilted or curved surface, a volume
  mesh, mixed or unsupported 2-D cell types and an empty mesh raise
  :class:`~skfem_narrowgap.fe.meshes.MeshFormatError`, whose message lists what the file holds;
* Gmsh 2.2 physical groups are matched by (dimension, tag) -- Gmsh numbers them per dimension,
  and scikit-fem's own 2.2 parser matches the tag only (``Physical Surface(1)`` then takes the
  name of ``Physical Curve(1)``); scikit-fem's ``gmsh:bounding_entities`` pseudo-subdomain
  is dropped;
* points used by no 2-D cell are removed (they would be singular degrees of freedom), cells
  listed twice (Gmsh 2.2 writes an element once per physical group) are merged;
* coincident nodes -- closer than 1e-8 of the shortest cell edge; an internal crack, where
  cells meet without sharing nodes, would disconnect the pressure field -- are merged, with a
  :class:`~skfem_narrowgap.fe.meshes.MeshWarning` (a ``UserWarning``) naming the file and the
  number merged;
* other duplicate cells (the same nodes), overlapping cells (an edge of three cells, cells
  folded over their common edge, boundary edges crossing, one part lying on another) and
  non-conforming meshes (a node on another cell's edge) raise
  :class:`~skfem_narrowgap.fe.meshes.MeshFormatError`; several disconnected parts, and a mesh
  larger than 100 m (in mm?), warn;
* boundaries of quadratic meshes (``line3`` edges, which scikit-fem 12 ignores) are kept;
* every named edge must be an edge of the mesh, every element must have a nonzero area
  relative to its own size (so meshes far from the origin and strongly graded ones pass),
  every quadrilateral must be convex.

:func:`load_mesh` turns every failure of meshio's readers -- including the ``sys.exit(1)``
with which meshio ends the process on an empty, garbage or wrong-format file -- into a
:class:`~skfem_narrowgap.fe.meshes.MeshFormatError` naming the file and the format tried.
:func:`~skfem_narrowgap.fe.meshes.checks.check_mesh_scales` compares the sizes of a plate mesh and
a gap mesh.

The checks are those of :mod:`~skfem_narrowgap.fe.meshes.checks` (nodes and cells: planar,
cell types, areas, coincident nodes, duplicates, size; mesh scales) and
:mod:`~skfem_narrowgap.fe.meshes.overlaps` (overlapping cells, disconnected parts).
"""

from __future__ import annotations

import contextlib
import io
import sys
from collections.abc import Iterable
from os import PathLike
from pathlib import Path

import meshio
import numpy as np
import skfem
from skfem.io.meshio import from_meshio as _skfem_from_meshio

from .checks import (
    FACE_TYPES,
    check_areas,
    check_duplicates,
    check_face_type,
    check_planar,
    check_size,
    merge_coincident,
    unique_rows,
)
from .errors import MeshFormatError
from .overlaps import check_overlaps
from .parts import require_boundaries

__all__ = ["load_mesh", "from_meshio"]

_GMSH_DIM_NAMES = {0: "point", 1: "curve", 2: "surface", 3: "volume"}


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


def _gather_cells(m: meshio.Mesh, face_type: str):
    """The 2-D cells (of type ``face_type``) and the edges (``line`` cells) of ``m``.

    Returns ``(blocks, offsets, raw, tags, edges)``: the indices of the 2-D and of the edge
    blocks (``blocks["face"]``, ``blocks["edge"]``), the offset of each block in their
    concatenation, the concatenated 2-D cells (all their nodes), their ``gmsh:physical`` tags
    (None without) and the end nodes of the edges.
    """
    # concatenate the blocks, keep the corners of the edges
    blocks = {"face": [i for i, b in enumerate(m.cells) if b.type == face_type],
              "edge": [i for i, b in enumerate(m.cells) if b.type.startswith("line")]}
    offsets = {}
    for kind, ids in blocks.items():
        sizes = [len(m.cells[i].data) for i in ids]
        offsets[kind] = dict(zip(ids, np.cumsum([0] + sizes)[:-1], strict=True))
    raw = np.concatenate([m.cells[i].data for i in blocks["face"]]).astype(np.int64)
    tags = m.cell_data.get("gmsh:physical")
    if tags is not None and len(tags) == len(m.cells):
        tags = np.concatenate([np.asarray(tags[i]).ravel() for i in blocks["face"]])
        tags = tags.astype(np.int64) if len(tags) == len(raw) else None
    else:
        tags = None
    edges = np.zeros((0, 2), dtype=np.int64)
    if blocks["edge"]:
        edges = np.concatenate([m.cells[i].data[:, :2] for i in blocks["edge"]])
    edges = edges.astype(np.int64)
    return blocks, offsets, raw, tags, edges


def _renumber(xy: np.ndarray, t: np.ndarray, edges: np.ndarray, ncorner: int):
    """Renumber the nodes: corner vertices first, then the higher-order nodes; drop unused
    points. Returns ``(p, t, edges, ncorners)``: the coordinates of the nodes kept, the cells
    and edges renumbered (-1 for edge nodes that are no node of the cells) and the number of
    corner vertices."""
    npoints = len(xy)
    corners = np.unique(t[:, :ncorner])
    nodes = np.concatenate([corners, np.setdiff1d(np.unique(t), corners)])
    new = np.full(npoints, -1, dtype=np.int64)
    new[nodes] = np.arange(len(nodes))
    t = new[t]
    edges = np.where((edges >= 0) & (edges < npoints), new[np.clip(edges, 0, npoints - 1)], -1)
    return xy[nodes], t, edges, len(corners)


def _cell_sets(m: meshio.Mesh, face_type: str, offsets: dict, t_inv: np.ndarray,
               e_inv: np.ndarray, on_mesh: np.ndarray, edge_new: np.ndarray, ncells: int):
    """The named groups of ``m`` as cell sets of the clean mesh (``ncells`` blocks: the 2-D
    cells, then the edges on the mesh) and, for each named edge set, its number of edges.

    ``t_inv``, ``e_inv``: the unique cell and edge of every cell and edge of ``m``;
    ``on_mesh``: whether a unique edge joins two corners of the cells; ``edge_new``: its
    index among those.
    """
    cell_sets, expected = {}, {}
    for name, by_kind in _named_sets(m, face_type).items():
        idx = {kind: np.unique(np.concatenate([
            (t_inv if kind == "face" else e_inv)[offsets[kind][i] + j] for i, j in parts]))
            for kind, parts in by_kind.items()}
        members = [idx.get("face", np.zeros(0, dtype=np.int64))]
        if "edge" in idx:
            expected[name] = len(idx["edge"])
            members.append(edge_new[idx["edge"][on_mesh[idx["edge"]]]])
        elif ncells > 1:
            members.append(np.zeros(0, dtype=np.int64))
        cell_sets[name] = members[:ncells]
    return cell_sets, expected


def _check_named_edges(mesh: skfem.Mesh, expected: dict, source: str, face_type: str,
                       what: str) -> None:
    """Raise unless every edge of each named edge set became a facet of ``mesh``."""
    for name, n in expected.items():
        found = len((mesh.boundaries or {}).get(name, ()))
        if found != n:
            raise MeshFormatError(
                f"{source}: {n - found} of the {n} edges of boundary {name!r} are not edges of "
                f"the {face_type} cells (non-conforming, or from another mesh); {what}")


def _convert(m: meshio.Mesh, source: str, stacklevel: int = 3) -> skfem.Mesh:
    """The checked scikit-fem mesh; warnings point ``stacklevel`` frames up (3: the caller of
    the public function that called this one)."""
    if not isinstance(m, meshio.Mesh):
        raise TypeError(f"{source} must be a meshio.Mesh, got {type(m).__name__}")
    what = _describe(m)
    face_type = check_face_type(m, source, what)
    ncorner = FACE_TYPES[face_type]
    blocks, offsets, raw, tags, edges = _gather_cells(m, face_type)

    # planar coordinates of the points in use; merge coincident points
    if raw.min() < 0 or raw.max() >= len(m.points):
        raise MeshFormatError(f"{source}: the cells refer to points that do not exist (indices "
                              f"{raw.min()} to {raw.max()}, {len(m.points)} points); {what}")
    used = np.unique(raw)
    xy = np.zeros((len(m.points), 2))
    xy[used] = check_planar(np.asarray(m.points, dtype=float)[used], source, what)
    raw, edges, merged, tol = merge_coincident(xy, used, raw, edges, ncorner, source,
                                               stacklevel + 1)

    # Gmsh 2.2 repeats of an element are merged; real duplicates are an error
    t, keep, t_inv = unique_rows(raw)
    check_duplicates(raw, tags, t, t_inv, ncorner, source, face_type, merged)
    edges, _, e_inv = unique_rows(np.sort(edges, axis=1))

    p, t, edges, ncorners = _renumber(xy, t, edges, ncorner)
    check_areas(p, t[:, :ncorner], source, face_type)  # all from coordinate differences
    check_overlaps(p, t[:, :ncorner], source, face_type, tol, stacklevel + 1)
    check_size(p, source, stacklevel + 1)
    on_mesh = np.all((edges >= 0) & (edges < ncorners), axis=1)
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
    cell_sets, expected = _cell_sets(m, face_type, offsets, t_inv, e_inv, on_mesh, edge_new,
                                     len(cells))
    mesh = _skfem_from_meshio(meshio.Mesh(p, cells, cell_data=cell_data, cell_sets=cell_sets))
    _check_named_edges(mesh, expected, source, face_type, what)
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
        The mesh in the x-y plane, points used by no cell removed, coincident nodes merged.

    Raises
    ------
    MeshFormatError
        Empty, volume, mixed-type, tilted or curved mesh, degenerate or non-convex cells,
        duplicate or overlapping cells, a non-conforming mesh (a node on another cell's edge),
        or named edges which are not edges of the mesh; the message lists the cell types and
        groups, or the cells concerned.
    BoundaryNotFoundError
        A name in ``boundaries`` is missing.

    Warns
    -----
    MeshWarning
        (a :class:`UserWarning`) when nodes closer than 1e-8 of the shortest cell edge were
        merged (an internal crack: the cells met there without sharing nodes), when the mesh
        has several disconnected parts, and when it is larger than 100 m (in mm?).
    """
    return require_boundaries(_convert(m, "meshio.Mesh"), boundaries or ())


def _formats_for(path: Path, file_format: str | None) -> list[str]:
    """The meshio formats meshio tries for ``path`` (as its reader deduces them)."""
    if file_format is not None:
        return [file_format]
    out, ext = [], ""
    for suffix in reversed(path.suffixes):
        ext = (suffix + ext).lower()
        out += meshio.extension_to_filetypes.get(ext, [])
    return out


def _read_xdmf_series(path: str) -> meshio.Mesh:
    """The mesh of an XDMF time series (as :mod:`skfem_narrowgap.io.export` writes them:
    XML data, which meshio's series reader reads without h5py)."""
    from meshio.xdmf import TimeSeriesReader

    with TimeSeriesReader(path) as reader:
        points, cells = reader.read_points_cells()
    return meshio.Mesh(points, cells)


def _h5py_import_error(exc: BaseException | None) -> ImportError | None:
    """The failed import of h5py in ``exc`` or its chain of causes, else None."""
    seen = 0
    while exc is not None and seen < 10:
        if isinstance(exc, ImportError) and (exc.name == "h5py" or "h5py" in str(exc)):
            return exc
        exc, seen = exc.__cause__ or exc.__context__, seen + 1
    return None


def _read_error(path: str, formats: list[str], exc: BaseException,
                printed: str) -> MeshFormatError:
    tried = " or ".join(formats)
    if _h5py_import_error(exc) is not None:
        return MeshFormatError(
            f"meshio cannot read {path} as {tried}: meshio's XDMF reader needs h5py (even for "
            "XML data), and h5py is not installed -- it is no dependency of skfem-narrowgap: "
            "pip install h5py, or save the mesh as .vtu or .msh (this package's own .xdmf "
            "output, a time series with XML data, is read without h5py)")
    lines = [ln.strip() for ln in printed.splitlines()
             if ln.strip() and not ln.strip().startswith("Error: Couldn't read")]
    if isinstance(exc, SystemExit):
        reason = "; ".join(lines) or "no reader accepted the file"
    else:
        reason = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
        if lines:
            reason += " (meshio: " + "; ".join(lines) + ")"
    return MeshFormatError(
        f"meshio cannot read {path} as {tried}: {reason}; the file is truncated, damaged or "
        "in another format (give file_format=...)")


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
        See :func:`from_meshio`. For an ``.xdmf`` time series (as
        :func:`skfem_narrowgap.io.export.write_series` writes them) the mesh of the series.

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    MeshFormatError
        meshio cannot read the file (empty, truncated, garbage, another format than its suffix
        says: the message names the file and the formats tried; meshio's own reader would end
        the Python process with ``sys.exit(1)`` there), a plain ``.xdmf`` file needs h5py and
        it is not installed, or the mesh is no 2-D gap domain (see :func:`from_meshio`).
    BoundaryNotFoundError
        A name in ``boundaries`` is missing.

    Warns
    -----
    MeshWarning
        See :func:`from_meshio`; the message names the file.

    Notes
    -----
    meshio's XDMF reader imports h5py for every XDMF file, even one with XML data, and reads
    no time series; h5py is not a dependency of this package. A time series with XML data
    (this package's own ``.xdmf`` output) is read with meshio's series reader instead, which
    needs no h5py; any other XDMF file needs ``pip install h5py``.
    """
    path = str(path)
    if not Path(path).exists():
        raise FileNotFoundError(f"mesh file not found: {path}")
    if Path(path).is_dir():
        raise MeshFormatError(f"{path} is a directory, not a mesh file")
    if file_format is None and path.lower().endswith(".msh"):
        file_format = "gmsh"  # else meshio tries ANSYS first and prints its failure
    formats = _formats_for(Path(path), file_format)
    if not formats:
        known = ", ".join(sorted(meshio.extension_to_filetypes))
        raise MeshFormatError(f"meshio cannot read {path}: the suffix does not tell the format "
                              f"(known suffixes: {known}); give file_format=...")
    if Path(path).stat().st_size == 0:
        raise MeshFormatError(f"meshio cannot read {path} as {' or '.join(formats)}: the file "
                              "is empty (0 bytes)")
    out, err = io.StringIO(), io.StringIO()
    try:  # meshio prints its reasons and calls sys.exit(1) when no reader succeeds
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            m = meshio.read(path, file_format=file_format)
    except (Exception, SystemExit) as exc:
        printed = out.getvalue() + err.getvalue()
        if "xdmf" not in formats:
            raise _read_error(path, formats, exc, printed) from exc
        try:
            m = _read_xdmf_series(path)
        except Exception as series_exc:  # a series with HDF5 data needs h5py as well
            cause = _h5py_import_error(series_exc) or exc
            raise _read_error(path, formats, cause, printed) from cause
    else:
        printed = err.getvalue()
        if printed.strip():  # meshio's warnings for a file it did read: pass them on
            print(printed, end="", file=sys.stderr)
    return require_boundaries(_convert(m, path), boundaries or ())
