"""Regenerate the mesh library from its Gmsh sources: ``python meshes/generate.py``.

Every ``meshes/*.geo`` and ``tests/meshes/*.geo`` is meshed in 2-D with the gmsh Python API
(a developer tool, not a dependency of skfem-narrowgap) and written beside its source as
``<name>.msh`` in MSH 4.1 (ASCII).  The meshes in ``EXTRA_FORMATS`` are also written as
``<name>_v22.msh`` (MSH 2.2) and ``<name>.vtu`` (VTU via meshio; VTU has no physical groups,
so the names are stored as scikit-fem's ``skfem:b:<name>`` / ``skfem:s:<name>`` cell data,
as :meth:`skfem.Mesh.save` writes them).  One thread and fixed options make the output
deterministic: rerunning leaves the files byte-identical.  Pass names (without suffix) to
regenerate only some meshes, e.g. ``python meshes/generate.py circular_panel_tri``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import gmsh
import meshio
import numpy as np
from skfem.io.meshio import to_meshio

from skfem_narrowgap.fe.meshes.read import load_mesh

HERE = Path(__file__).resolve().parent
SOURCES = sorted(HERE.glob("*.geo")) + sorted((HERE.parent / "tests" / "meshes").glob("*.geo"))
EXTRA_FORMATS = ("translating_panel_tri", "translating_panel_quad")


def mesh_geo(geo: Path, versions: tuple[float, ...]) -> list[Path]:
    """Mesh ``geo`` in 2-D and write it in the MSH ``versions``; return the files written."""
    written = []
    gmsh.initialize(["gmsh", "-nopopup"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.open(str(geo))
        gmsh.model.mesh.generate(2)
        for version in versions:
            suffix = "" if version == 4.1 else f"_v{str(version).replace('.', '')}"
            out = geo.with_name(f"{geo.stem}{suffix}.msh")
            gmsh.option.setNumber("Mesh.MshFileVersion", version)
            gmsh.write(str(out))
            written.append(out)
    finally:
        gmsh.finalize()
    return written


def write_vtu(msh: Path) -> Path:
    """Write ``msh`` as VTU with scikit-fem's encoding of the boundary and subdomain names."""
    mesh = load_mesh(msh)
    m = to_meshio(mesh)
    m.points = np.column_stack([m.points, np.zeros(len(m.points))])  # VTU needs 3-D points
    out = msh.with_suffix(".vtu")
    meshio.write(out, m)
    return out


def main(names: list[str]) -> None:
    sources = [g for g in SOURCES if not names or g.stem in names]
    unknown = set(names) - {g.stem for g in SOURCES}
    if unknown:
        raise SystemExit(f"unknown mesh name(s) {sorted(unknown)}; "
                         f"available: {[g.stem for g in SOURCES]}")
    for geo in sources:
        extra = geo.stem in EXTRA_FORMATS
        files = mesh_geo(geo, (4.1, 2.2) if extra else (4.1,))
        if extra:
            files.append(write_vtu(files[0]))
        for f in files:
            mesh = load_mesh(f)
            print(f"{f.relative_to(HERE.parent)}: {type(mesh).__name__}, "
                  f"{mesh.nelements} elements, {f.stat().st_size / 1024:.0f} kB, "
                  f"boundaries {sorted(mesh.boundaries)}")


if __name__ == "__main__":
    main(sys.argv[1:])
