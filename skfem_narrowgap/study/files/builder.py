"""The model a study file describes, built per point: a plate over a finite element gap, or
a rigid panel on springs over it.

:class:`PanelBuilder` is the ``build`` function of the studies that
:func:`~skfem_narrowgap.study.files.read.read_study` makes. It carries the fixed values of the
file and the bytes of its mesh files (so that a worker on another machine needs no shared
file system), takes the swept parameters of a point, and returns the model. Each worker
process keeps the meshes it has read and the panels it has assembled: points that differ
only in the gap width, the gas or the model option reuse the assembled matrices
(:meth:`~skfem_narrowgap.coupled.panel.CoupledPanel.with_gap_parameters`). SI units.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections import OrderedDict
from dataclasses import dataclass, field

from ...coupled.panel import CoupledPanel
from ...fe.gap.gap_fe import GapFE
from ...fe.gap.rigid_wall import RigidGapFE
from ...fe.meshes.read import load_mesh
from ...fe.meshes.rectangle import rectangle_mesh
from ...fe.plates.kirchhoff import Plate
from ...fe.plates.material import PlateMaterial
from ...physics.gas import PAPER_AIR, air
from ...reference.rigid import RigidPanel
from ..points import canonical_json

__all__ = ["PanelBuilder", "GAP_PARAMETERS", "mesh_digest"]

#: Parameters that change only the gap's complex scalars (the assembled matrices are kept).
GAP_PARAMETERS = ("h0_m", "model", "rarefaction", "pressure_pa", "temperature_k")

#: Panels (and meshes) a worker process keeps, most recently used last.
CACHE_SIZE = 8
_MESHES: OrderedDict = OrderedDict()
_BASES: OrderedDict = OrderedDict()


def mesh_digest(data: bytes) -> str:
    """SHA-256 of a mesh file's bytes (hex): the mesh's identity in the point keys."""
    return hashlib.sha256(data).hexdigest()


def _remember(cache: OrderedDict, key, make):
    if key in cache:
        cache.move_to_end(key)
        return cache[key]
    value = make()
    cache[key] = value
    while len(cache) > CACHE_SIZE:
        cache.popitem(last=False)
    return value


def _read_mesh(name: str, data: bytes):
    """The mesh of a file's bytes (written to a temporary file of the same suffix)."""
    suffix = os.path.splitext(name)[1]
    fd, tmp = tempfile.mkstemp(suffix=suffix)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        return load_mesh(tmp)
    finally:
        os.unlink(tmp)


def _rarefaction(v: dict) -> str | None:
    """The ``rarefaction=`` of GapFE for the values ``v`` (``"none"`` or absent: None)."""
    r = v.get("rarefaction", "none")
    return None if r == "none" else r


@dataclass(frozen=True, eq=False)
class PanelBuilder:
    """``build(params)`` of a study file (module docstring).

    Parameters
    ----------
    fixed : dict
        The values of the file that every point shares, by parameter name (``h0_m``,
        ``model``, ``thickness_m``, ...; SI units) and the structure: ``what``
        (``"coupled"`` or ``"rigid"``), ``mesh`` (a file name, a key of ``mesh_files``) or
        ``rectangle_m`` (half-lengths) with ``elements``, ``elements_y``, ``element_kind``;
        ``supports``, ``open``, ``closed``, ``gas`` (``"paper"`` or ``"air"``).
    mesh_files : dict of str to bytes
        The mesh files by the name the study file gives them.
    """

    fixed: dict
    mesh_files: dict = field(default_factory=dict)

    def request(self) -> dict:
        """The fixed values and the SHA-256 of each mesh file: part of every point key."""
        return {"fixed": self.fixed,
                "mesh_files": {k: mesh_digest(v) for k, v in sorted(self.mesh_files.items())}}

    def values(self, params: dict) -> dict:
        """The fixed values with the point's parameters over them."""
        return {**self.fixed, **params}

    def mesh(self, v: dict):
        """The mesh of values ``v`` (cached per process)."""
        if v.get("mesh") is not None:
            name = v["mesh"]
            if name not in self.mesh_files:
                raise ValueError(f"mesh {name!r} is not among the study's mesh files "
                                 f"{sorted(self.mesh_files)}")
            data = self.mesh_files[name]
            return _remember(_MESHES, mesh_digest(data), lambda: _read_mesh(name, data))
        lx, ly = v["rectangle_m"]
        nx = int(v["elements"])
        ny = nx if v.get("elements_y") is None else int(v["elements_y"])
        key = ("rectangle", float(lx), float(ly), nx, ny, v["element_kind"])
        return _remember(_MESHES, key,
                         lambda: rectangle_mesh(lx, ly, nx, ny, kind=v["element_kind"]))

    @staticmethod
    def gas(v: dict):
        """The gas of values ``v``: the paper's air, or dry air at ``pressure_pa`` (Pa) and
        ``temperature_k`` (K)."""
        if v["gas"] == "paper":
            return PAPER_AIR
        return air(v["pressure_pa"], v["temperature_k"])

    def _base(self, v: dict):
        """The model at the first gap parameters seen, for these non-gap values (cached)."""
        structure = {k: x for k, x in v.items() if k not in GAP_PARAMETERS}
        if structure.get("mesh") is not None:
            structure["mesh"] = mesh_digest(self.mesh_files[structure["mesh"]])
        key = canonical_json(structure)

        def make():
            mesh = self.mesh(v)
            gap = GapFE(mesh, h0=v["h0_m"], gas=self.gas(v), model=v["model"],
                        rarefaction=_rarefaction(v), open=tuple(v["open"]),
                        closed=tuple(v["closed"]))
            if v["what"] == "rigid":
                return gap
            material = PlateMaterial.isotropic(
                v["youngs_modulus_pa"], v["poisson_ratio"], v["thickness_m"],
                v["density_kg_m3"], nonstructural_mass=v["nonstructural_mass_kg_m2"])
            return CoupledPanel(Plate(mesh, material), dict(v["supports"]), gap)

        return _remember(_BASES, key, make)

    def __call__(self, params: dict):
        """The model of the point ``params``: a CoupledPanel, or for ``what = "rigid"`` a
        RigidPanel heaving over the gap (its load the gap force per unit heave, N/m)."""
        v = self.values(params)
        base = self._base(v)
        gas = self.gas(v)
        if v["what"] == "rigid":
            gap = base.with_parameters(h0=v["h0_m"], gas=gas, model=v["model"],
                                       rarefaction=_rarefaction(v))
            return RigidPanel(v["mass_kg"], v["stiffness_n_m"], RigidGapFE(gap).heave_load)
        return base.with_gap_parameters(h0=v["h0_m"], gas=gas, model=v["model"],
                                        rarefaction=_rarefaction(v))
