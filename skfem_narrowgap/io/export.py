"""Plate displacements, gap pressures and mode shapes to files ParaView opens (via meshio).

Complex amplitudes (``exp(i omega t)``) are written as four real point arrays per field:
``<name>_re``, ``<name>_im``, ``<name>_abs`` and ``<name>_phase_deg`` (degrees), plus for plate
displacements the vector ``<name>_re_vector = (0, 0, Re w)`` for ParaView's *Warp By Vector*.
Points are the mesh vertices, lifted to z = 0 (m); the values there are the vertex DOFs
``u`` (w in m for the plates; P in Pa for the gap; for quadratic pressure elements the
midside DOFs are not written).

Formats: ``.vtu`` (one field set per file, :func:`write_fields`) and ``.xdmf`` for series
(frequency sweeps, mode sets: :func:`write_series`; each step's "time" is the frequency in Hz
or the mode number). The XDMF files carry their data inline as XML (meshio's
``data_format="XML"``), so neither h5py nor HDF5 is needed; meshio's plain (non-series) XDMF
writer always imports h5py, so a single field set in ``.xdmf`` is written as a series of one
step. Plate and gap meshes may differ, so each goes to its own file.

Paths: a file path must end in the format's suffix (``.vtu``, ``.xdmf``); an existing
directory (or a path ending in ``/``) instead writes a file of a fixed name inside it
(:func:`write_fields` ``fields.vtu``, :func:`write_plate` ``plate.vtu``, :func:`write_pressure`
``pressure.vtu``, :func:`write_series` ``series.xdmf``). The *prefix* of :func:`write_modes`
and :func:`write_response` names files ``<prefix>_plate.<fmt>`` (``_upper``/``_lower`` for two
plates; ``_plate_i`` and ``_gap_j`` for a stack) and ``<prefix>_gap.<fmt>``, or, for an
existing directory, ``<prefix>/plate.<fmt>`` and ``<prefix>/gap.<fmt>``; a prefix ending in
the format's suffix loses it (``"b.vtu"`` ->
``b_plate.vtu``, not ``b.vtu_plate.vtu``). Missing folders on the way to a file are created
(``write_modes("out/L_modes", ...)`` creates ``out/``).

Mode files: :func:`write_modes` numbers the modes from 0, as ``print(modes)``,
:meth:`~skfem_narrowgap.coupled.modes_result.CoupledModes.select` and
:meth:`~skfem_narrowgap.coupled.modes_result.CoupledModes.to_csv` do (``mode_0``, ``mode_1``,
...), and a VTU mode file carries each mode's numbers as VTK field data (one value per mode,
in ParaView's *Information* panel): ``frequency_hz``, ``damped_frequency_hz`` (Hz),
``damping_ratio`` (dimensionless, not %), ``added_mass_kg`` (kg) and ``vacuum_frequency_hz``
(Hz).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from os import PathLike
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np
import skfem
from meshio.xdmf import TimeSeriesWriter

from ..coupled.harmonic_result import HarmonicResponse
from ..coupled.modes_result import CoupledModes
from ..coupled.stack import PanelStack
from ..coupled.system import CoupledSystem
from ..fe.gap.gap_fe import GapFE
from ..structures.contract import Structure, check_structure

__all__ = [
    "vertex_values",
    "complex_point_data",
    "write_fields",
    "write_series",
    "write_plate",
    "write_pressure",
    "write_modes",
    "write_response",
]

_CELL_TYPES = {skfem.MeshTri1: "triangle", skfem.MeshQuad1: "quad"}


def _cells(mesh: skfem.Mesh) -> tuple[np.ndarray, list[tuple[str, np.ndarray]]]:
    kind = _CELL_TYPES.get(type(mesh))
    if kind is None:
        raise ValueError(f"mesh must be a MeshTri1 or MeshQuad1, got {type(mesh).__name__}")
    points = np.column_stack([mesh.p.T, np.zeros(mesh.nvertices)])
    return points, [(kind, mesh.t.T.astype(np.int64))]


def vertex_values(basis: skfem.CellBasis, dofs: np.ndarray) -> np.ndarray:
    """Values of the DOF vector(s) ``dofs`` (shape (N,) or (N, k)) at the mesh vertices: the
    vertex DOFs named ``u`` (the field value for the plate and pressure elements)."""
    dofs = np.asarray(dofs)
    if dofs.shape[0] != basis.N:
        raise ValueError(f"dofs must have {basis.N} rows (the basis DOFs), got {dofs.shape}")
    idx = basis.get_dofs(nodes=np.arange(basis.mesh.nvertices)).nodal["u"]
    return dofs[idx]


def complex_point_data(name: str, values: np.ndarray, vector: bool = False) -> dict:
    """``{name_re, name_im, name_abs, name_phase_deg}`` (and ``name_re_vector`` = (0, 0, Re)
    if ``vector``) of a complex array of vertex values."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"field names must be non-empty strings, got {name!r}")
    z = np.asarray(values, dtype=complex)
    out = {f"{name}_re": z.real.copy(), f"{name}_im": z.imag.copy(), f"{name}_abs": np.abs(z),
           f"{name}_phase_deg": np.degrees(np.angle(z))}
    if vector:
        out[f"{name}_re_vector"] = np.column_stack([np.zeros_like(z.real),
                                                    np.zeros_like(z.real), z.real])
    return out


def _point_data(mesh: skfem.Mesh, fields: Mapping[str, np.ndarray], vector: bool) -> dict:
    out = {}
    for name, v in fields.items():
        v = np.asarray(v)
        if v.shape[0] != mesh.nvertices:
            raise ValueError(f"field {name!r} must have one value per vertex "
                             f"({mesh.nvertices}), got shape {v.shape}")
        if np.iscomplexobj(v):
            out.update(complex_point_data(name, v, vector))
        else:
            out[name] = v.astype(float)
    return out


#: Suffixes of the formats written, stripped from a file-name prefix (``"b.vtu"`` -> ``"b"``).
_FORMAT_SUFFIXES = (".vtu", ".xdmf")


def _is_directory(path) -> bool:
    """An existing directory, or a path written with a trailing separator (``"out/"``); the
    empty string is neither (not the current directory)."""
    text = os.fspath(path)
    if not text:
        return False
    return Path(path).is_dir() or text.endswith(("/", os.sep))


def _path(path, suffixes: Sequence[str], default_name: str) -> Path:
    """The file to write: ``path`` itself if it ends in one of ``suffixes`` (any case), or
    ``path / (default_name + suffixes[0])`` if ``path`` is a directory (module docstring)."""
    if _is_directory(path):
        return Path(path) / f"{default_name}{suffixes[0]}"
    p = Path(path)
    if p.suffix.lower() not in suffixes:
        raise ValueError(f"path must end in one of {list(suffixes)}, got {str(path)!r} "
                         f"(or name an existing directory, to write "
                         f"{default_name}{suffixes[0]} inside it)")
    return p


def _create_folder(path: Path) -> Path:
    """Create the folder ``path`` will be written in (and its parents), if missing; a file
    where a folder is needed is an error naming both."""
    folder = path.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise ValueError(f"cannot write {str(path)!r}: a part of its folder {str(folder)!r} is "
                         "a file, not a folder") from None
    return path


def _write_vtu(path: Path, mesh: skfem.Mesh, point_data: Mapping[str, np.ndarray],
               field_data: Mapping[str, np.ndarray] | None = None) -> Path:
    """Write a ``.vtu`` file of the vertex fields ``point_data`` and, as VTK ``FieldData``
    (values that belong to the whole data set, one value per mode), ``field_data``.

    meshio's VTU writer drops ``field_data``; the ``<FieldData>`` element (ASCII, full
    precision) is put in the file after it, where VTK, ParaView and ``meshio.read`` read it.
    """
    points, cells = _cells(mesh)
    meshio.write(_create_folder(path), meshio.Mesh(points, cells, point_data=point_data))
    if field_data:
        arrays = []
        for name, values in field_data.items():
            v = np.atleast_1d(np.asarray(values, dtype=float))
            text = " ".join(repr(float(x)) for x in v)
            arrays.append(f'<DataArray type="Float64" Name={quoteattr(name)} '
                          f'NumberOfTuples="{v.size}" format="ascii">{text}</DataArray>')
        xml = path.read_text()
        tag = "<UnstructuredGrid>"
        if xml.count(tag) != 1:  # meshio writes exactly one
            raise RuntimeError(f"unexpected VTU layout in {str(path)!r}: no single {tag}")
        path.write_text(xml.replace(tag, f"{tag}\n<FieldData>\n" + "\n".join(arrays)
                                    + "\n</FieldData>", 1))
    return path


def write_fields(path: str | PathLike, mesh: skfem.Mesh, fields: Mapping[str, np.ndarray],
                 *, vector: bool = False) -> Path:
    """Write vertex fields (real or complex, one value per vertex) on ``mesh``.

    Parameters
    ----------
    path : str or path-like
        A file ending in ``.vtu`` or ``.xdmf`` (XML inline data, a series of one step), or an
        existing directory: then ``<path>/fields.vtu`` (the module docstring's path rule).
    mesh : skfem.MeshTri1 or skfem.MeshQuad1
        Coordinates in m.
    fields : mapping of str to ndarray
        Name to values (nvertices,) or (nvertices, k); complex ones are split as in the
        module docstring.
    vector : bool
        Also write ``<name>_re_vector`` for complex fields (for plate displacements).

    Returns
    -------
    Path
        The file written.
    """
    p = _path(path, (".vtu", ".xdmf"), "fields")
    _cells(mesh)  # the mesh type first: a MeshTri1 or MeshQuad1
    data = _point_data(mesh, fields, vector)
    if p.suffix.lower() == ".vtu":
        _write_vtu(p, mesh, data)
    else:
        write_series(p, mesh, [(0.0, fields)], vector=vector)
    return p


def write_series(path: str | PathLike, mesh: skfem.Mesh,
                 steps: Sequence[tuple[float, Mapping[str, np.ndarray]]], *,
                 vector: bool = False) -> Path:
    """Write a series of vertex field sets to an ``.xdmf`` file (XML data, no HDF5).

    ``path``: a file ending in ``.xdmf``, or an existing directory (then
    ``<path>/series.xdmf``). ``steps``: pairs ``(time, fields)``, the "time" being e.g. the
    frequency in Hz or the mode number; ParaView shows them as time steps. Returns the file
    written.
    """
    p = _path(path, (".xdmf",), "series")
    if not steps:
        raise ValueError("steps must hold at least one (time, fields) pair")
    points, cells = _cells(mesh)
    with TimeSeriesWriter(_create_folder(p), data_format="XML") as writer:
        writer.write_points_cells(points, cells)
        for t, fields in steps:
            writer.write_data(float(t), point_data=_point_data(mesh, fields, vector))
    return p


def write_plate(path: str | PathLike, plate: Structure, fields: Mapping[str, np.ndarray] |
                np.ndarray, name: str = "w") -> Path:
    """A structure's displacement DOF vector(s) (a Plate's, or any structure's of the
    contract) as the vertex fields of ``w`` (m) on its face mesh: a mapping name -> DOF
    vector, or one DOF vector written as ``name``.

    ``path``: a ``.vtu`` or ``.xdmf`` file, or an existing directory (then
    ``<path>/plate.vtu``). Returns the file written.
    """
    try:
        check_structure(plate, "plate")
    except TypeError:
        raise TypeError(f"plate must be a Plate or another structure, got "
                        f"{type(plate).__name__}") from None
    p = _path(path, (".vtu", ".xdmf"), "plate")
    if not isinstance(fields, Mapping):
        fields = {name: fields}
    data = {}
    for k, v in fields.items():
        v = np.asarray(v)
        if v.shape[0] != plate.ndofs:
            raise ValueError(f"dofs must have {plate.ndofs} rows (the basis DOFs), got "
                             f"{v.shape}")
        data[k] = plate.face.vertex_values(v)
    return write_fields(p, plate.face.mesh, data, vector=True)


def write_pressure(path: str | PathLike, gap: GapFE, fields: Mapping[str, np.ndarray] |
                   np.ndarray, name: str = "p") -> Path:
    """Gap pressure DOF vector(s) (Pa) as vertex fields (mapping or one vector ``name``).

    ``path``: a ``.vtu`` or ``.xdmf`` file, or an existing directory (then
    ``<path>/pressure.vtu``). Returns the file written.
    """
    if not isinstance(gap, GapFE):
        raise TypeError(f"gap must be a GapFE, got {type(gap).__name__}")
    p = _path(path, (".vtu", ".xdmf"), "pressure")
    if not isinstance(fields, Mapping):
        fields = {name: fields}
    data = {k: vertex_values(gap.basis, np.asarray(v)) for k, v in fields.items()}
    return write_fields(p, gap.mesh, data)


def _names(system: CoupledSystem) -> tuple[list[str], list[str]]:
    """The file names of the plates and the gaps: ``plate`` / ``upper``, ``lower`` and
    ``gap`` for a :class:`CoupledPanel`; ``plate_0``, ... (from the wall outwards) and
    ``gap_0``, ... for a :class:`~skfem_narrowgap.coupled.stack.PanelStack` (none in vacuum)."""
    if len(system.gaps) != 1 or isinstance(system, PanelStack):  # a stack (in vacuum: none)
        return ([f"plate_{i}" for i in range(len(system.plates))],
                [f"gap_{j}" for j in range(len(system.gaps))])
    return (["plate"] if len(system.plates) == 1 else ["upper", "lower"]), ["gap"]


def _outputs(prefix, system: CoupledSystem, fmt: str,
             what: str = "fmt") -> tuple[list[Path], list[Path]]:
    """The plate files and the gap files of ``prefix`` (the rule of the module docstring)."""
    if fmt not in ("vtu", "xdmf"):
        raise ValueError(f"fmt must be 'vtu' or 'xdmf', got {fmt!r}")
    names, gaps = _names(system)
    if _is_directory(prefix):
        d = Path(prefix)
        return [d / f"{n}.{fmt}" for n in names], [d / f"{g}.{fmt}" for g in gaps]
    p = Path(prefix)
    suffix = p.suffix.lower()
    if suffix in _FORMAT_SUFFIXES:
        if suffix != f".{fmt}":
            raise ValueError(f"prefix {str(prefix)!r} ends in {p.suffix} but {what} is "
                             f"{fmt!r}: give the prefix without a suffix, or with .{fmt}")
        p = p.with_suffix("")
    if not p.name:
        raise ValueError(f"prefix must name a file prefix or a directory, got {str(prefix)!r}")
    return ([p.with_name(f"{p.name}_{n}.{fmt}") for n in names],
            [p.with_name(f"{p.name}_{g}.{fmt}") for g in gaps])


def _check_fingerprint(system: CoupledSystem, result, what: str) -> None:
    """Raise unless ``result`` (modes or a response) was computed on a panel whose meshes,
    elements and DOF maps are those of ``system`` (its ``panel_fingerprint``; None: not
    known, not checked)."""
    if not isinstance(system, CoupledSystem):
        raise TypeError(f"system must be a CoupledPanel or PanelStack (a CoupledSystem), got "
                        f"{type(system).__name__}")
    fp = result.panel_fingerprint
    if fp is not None and fp != system.fingerprint:
        these = "these modes were" if what == "modes" else f"this {what} was"
        raise ValueError(
            f"{these} computed on another panel: {what}.panel_fingerprint = {fp!r}, but "
            f"system.fingerprint = {system.fingerprint!r} (valid: the CoupledPanel that "
            f"computed them, or one with the same meshes, elements and DOF maps); the DOFs "
            "would be written on the wrong vertices: pass that panel as system")


def write_modes(prefix: str | PathLike, system: CoupledSystem, modes: CoupledModes,
                fmt: str = "vtu") -> list[Path]:
    """Complex mode shapes: ``<prefix>_plate.<fmt>`` (``_upper``/``_lower`` for two plates,
    ``_plate_i``/``_gap_j`` for a :class:`~skfem_narrowgap.coupled.stack.PanelStack`)
    and ``<prefix>_gap.<fmt>``; a prefix that is an existing directory gives
    ``<prefix>/plate.<fmt>`` and ``<prefix>/gap.<fmt>``, and a prefix ending in ``.<fmt>``
    loses it (``"m.vtu"`` -> ``m_plate.vtu``; the other format's suffix is an error).

    ``vtu``: one file per mesh with the fields ``mode_0``, ``mode_1``, ... in the order of
    ``modes`` and numbered as ``print(modes)`` numbers them (w in m at unit mean-square
    displacement; pressure in Pa per unit RMS displacement), and each mode's
    ``frequency_hz``, ``damped_frequency_hz``, ``damping_ratio`` (not %), ``added_mass_kg``
    and ``vacuum_frequency_hz`` as field data (arrays over the modes,
    ``meshio.read(file).field_data``; ParaView's *Information* panel). ``xdmf``: a series
    whose steps hold one mode each as ``mode``, the step's "time" being the mode's frequency
    ``|omega| / 2 pi`` in Hz. One mode alone:
    ``write_modes(prefix, system, modes.select([k]))``.

    ``modes.panel_fingerprint``, when set, must be ``system.fingerprint`` (``ValueError``
    otherwise: the shapes belong to another panel). Missing folders of ``prefix`` are
    created.
    """
    if not isinstance(modes, CoupledModes):
        raise TypeError(f"modes must be CoupledModes, got {type(modes).__name__}")
    _check_fingerprint(system, modes, "modes")
    plate_paths, gap_paths = _outputs(prefix, system, fmt)
    written = []
    # a structure's face (its w on the face mesh's vertices), a gap's pressure
    targets = [(pth, pl.face.mesh, pl.face.vertex_values(sh), True) for pth, pl, sh in
               zip(plate_paths, system.plates, modes.plate_shapes, strict=True)]
    targets += [(pth, g.mesh, vertex_values(g.basis, sh), False) for pth, g, sh in
                zip(gap_paths, system.gaps, system.split_pressure(modes.pressure_shapes),
                    strict=True)]
    numbers = {"frequency_hz": modes.frequency_hz,
               "damped_frequency_hz": modes.damped_frequency_hz,
               "damping_ratio": modes.damping_ratio, "added_mass_kg": modes.added_mass,
               "vacuum_frequency_hz": modes.vacuum_frequency_hz}
    for pth, mesh, vals, vec in targets:
        if fmt == "vtu":
            data = _point_data(mesh, {f"mode_{j}": vals[:, j] for j in range(len(modes))}, vec)
            _write_vtu(pth, mesh, data, numbers)
        else:
            write_series(pth, mesh, [(modes.frequency_hz[j], {"mode": vals[:, j]})
                                     for j in range(len(modes))], vector=vec)
        written.append(pth)
    return written


def write_response(prefix: str | PathLike, system: CoupledSystem, response: HarmonicResponse,
                   indices: Sequence[int] | None = None) -> list[Path]:
    """A harmonic response as XDMF series over frequency ("time" = f in Hz):
    ``<prefix>_plate.xdmf`` (``w``, m; ``_upper``/``_lower`` for two plates, ``_plate_i`` for
    a stack) and
    ``<prefix>_gap.xdmf`` (``p``, Pa); a prefix that is an existing directory gives
    ``<prefix>/plate.xdmf`` and ``<prefix>/gap.xdmf``, and a trailing ``.xdmf`` is dropped from
    a prefix (``.vtu`` is an error: the response is always written as XDMF).

    ``indices`` selects frequencies of the sweep (default all); the sweep must have been run
    with ``fields=True``, on ``system`` (``response.panel_fingerprint``, set by the sweep,
    must be ``system.fingerprint``: ``ValueError`` otherwise).
    """
    if not isinstance(response, HarmonicResponse):
        raise TypeError(f"response must be a HarmonicResponse, got {type(response).__name__}")
    _check_fingerprint(system, response, "response")
    if response.displacement is None or response.pressure is None:
        raise ValueError("the response has no fields: run harmonic_response(..., fields=True)")
    nf = len(response.frequency_hz)
    idx = list(range(nf)) if indices is None else [int(i) for i in indices]
    if any(not 0 <= i < nf for i in idx):
        raise ValueError(f"indices must lie in [0, {nf - 1}], got {indices!r}")
    plate_paths, gap_paths = _outputs(prefix, system, "xdmf", "the format of write_response")
    written = []
    for pth, pl, U in zip(plate_paths, system.plates, response.displacement, strict=True):
        vals = pl.face.vertex_values(U.T)
        write_series(pth, pl.face.mesh,
                     [(response.frequency_hz[i], {"w": vals[:, i]}) for i in idx], vector=True)
        written.append(pth)
    for pth, g, P in zip(gap_paths, system.gaps, system.split_pressure(response.pressure.T),
                         strict=True):
        vals = vertex_values(g.basis, P)
        write_series(pth, g.mesh, [(response.frequency_hz[i], {"p": vals[:, i]}) for i in idx])
        written.append(pth)
    return written
