"""Gap and plate meshes: read (any meshio format, Gmsh physical groups as names), checked,
built (a rectangle), and asked about (named parts, points, field values at points).

* :mod:`~skfem_narrowgap.fe.meshes.read`: :func:`load_mesh`, :func:`from_meshio`;
* :mod:`~skfem_narrowgap.fe.meshes.checks`, :mod:`~skfem_narrowgap.fe.meshes.overlaps`: what
  the readers check (planar, cell types, areas, duplicates, overlaps), and
  :func:`check_mesh_scales`;
* :mod:`~skfem_narrowgap.fe.meshes.rectangle`: :func:`rectangle_mesh`;
* :mod:`~skfem_narrowgap.fe.meshes.parts`: named boundaries and subdomains;
* :mod:`~skfem_narrowgap.fe.meshes.location`: points given by a user, located on a mesh;
* :mod:`~skfem_narrowgap.fe.meshes.interpolation`: field values at points, and on another
  mesh's quadrature;
* :mod:`~skfem_narrowgap.fe.meshes.errors`: the errors.

Coordinates in m.
"""

from .checks import LARGE_MESH_SIZE, MESH_SCALE_FACTOR, MeshWarning, check_mesh_scales
from .errors import BoundaryNotFoundError, MeshFormatError, SubdomainNotFoundError
from .location import PointSnapWarning, as_points
from .parts import boundary_length, mesh_area, require_boundaries, union_boundary
from .read import from_meshio, load_mesh
from .rectangle import rectangle_mesh

__all__ = ["BoundaryNotFoundError", "LARGE_MESH_SIZE", "MESH_SCALE_FACTOR", "MeshFormatError",
           "MeshWarning", "PointSnapWarning", "SubdomainNotFoundError", "as_points",
           "boundary_length", "check_mesh_scales", "from_meshio", "load_mesh", "mesh_area",
           "rectangle_mesh", "require_boundaries", "union_boundary"]
