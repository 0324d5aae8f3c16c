"""The errors of the mesh modules, and the listing of a mesh's named parts in their messages.

Every error reports :mod:`skfem_narrowgap.fe.meshes` as its module (tracebacks, ``repr``,
pickles): the folder that exports and documents them.
"""

from __future__ import annotations

import skfem

__all__ = ["MeshFormatError", "BoundaryNotFoundError", "SubdomainNotFoundError"]

#: The module the errors report (tracebacks, ``repr``, pickles) and are documented in.
PUBLIC_MODULE = "skfem_narrowgap.fe.meshes"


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


def available_parts(mesh: skfem.Mesh) -> str:
    bnd = ", ".join(f"{k!r} ({len(v)} facets)" for k, v in (mesh.boundaries or {}).items())
    sub = ", ".join(f"{k!r} ({len(v)} elements)" for k, v in (mesh.subdomains or {}).items())
    return f"available boundaries: {bnd or 'none'}; subdomains: {sub or 'none'}"
