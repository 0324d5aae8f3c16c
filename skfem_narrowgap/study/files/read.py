"""Study files: a TOML file describing a panel, the parameters to sweep and what to compute.

:func:`read_study` reads and checks a file (:mod:`tomllib`) and returns a
:class:`StudyFile`, whose ``study`` is a :class:`~skfem_narrowgap.study.run.Study` over a
:class:`~skfem_narrowgap.study.files.builder.PanelBuilder`. Every number is in SI units, the unit in
the key's name. A key marked *sweepable* takes one value or a list of values; the points are
every combination of the lists (``[study] grid = "product"``) or the lists side by side
(``"zip"``). The format, key by key, is in the user guide ("Parameter studies"). A mistake
raises :class:`~skfem_narrowgap.study.files.keys.StudyFileError` (a ``ValueError``) naming
the file, the key, its value and what is valid. The keys and their checks are in
:mod:`~skfem_narrowgap.study.files.keys`, the ``[compute]`` table in
:mod:`~skfem_narrowgap.study.files.compute`.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path

from ...fe.meshes.location import locate_points
from ...fe.meshes.read import load_mesh
from ...fe.meshes.rectangle import rectangle_mesh
from ..points import grid, zipped
from ..run import Study
from .builder import PanelBuilder
from .compute import compute_task
from .keys import (
    COMPUTE,
    DEFAULT_PRESSURE_PA,
    DEFAULT_TEMPERATURE_K,
    FILE_KEY,
    SECTIONS,
    SUPPORTS,
    SWEEPABLE,
    KeyChecker,
    StudyFileError,
)

__all__ = ["StudyFile", "read_study"]


@dataclass
class StudyFile:
    """A study file, read and checked.

    Attributes
    ----------
    path : pathlib.Path
        The TOML file.
    study : Study
        The study it describes (build: a
        :class:`~skfem_narrowgap.study.files.builder.PanelBuilder`).
    swept : list of str
        The swept parameters (more than one value), in file order.
    fixed : dict
        The values every point shares (SI units), for the report.
    workers, scheduler, out
        The ``[run]`` defaults (the command line overrides them); ``out`` resolved against
        the file's folder.
    """

    path: Path
    study: Study
    swept: list[str]
    fixed: dict
    workers: int | None = None
    scheduler: str | None = None
    out: Path | None = None


@dataclass
class _Values:
    """The values of a file being read: fixed (one value) or swept (a list of several)."""

    checker: KeyChecker
    fixed: dict = field(default_factory=dict)
    axes: dict = field(default_factory=dict)

    def take(self, name: str, section: dict, default=None, required: bool = True) -> None:
        """Read the sweepable key ``name`` of ``section`` into ``fixed`` or ``axes``."""
        key = KeyChecker.key_of(name).split(".", 1)[1]
        if key not in section:
            if required and default is None:
                raise self.checker.missing(KeyChecker.key_of(name),
                                           self.checker.describe(name))
            self.fixed[name] = default
            return
        values = self.checker.sweepable(name, section[key])
        if len(values) > 1:
            self.axes[name] = values
        else:
            self.fixed[name] = values[0]

    def all(self, name: str) -> list:
        """Every value of ``name`` (swept or fixed)."""
        return self.axes.get(name, [self.fixed.get(name)])


def _mesh_files(c: KeyChecker, files: list[str]) -> dict:
    """Per mesh file, its mesh (read and checked)."""
    out = {}
    for i, name in enumerate(files):
        key = "mesh.file" if len(files) == 1 else f"mesh.file[{i}]"
        path = c.path.parent / name
        if not path.is_file():
            raise c.fail(key, name, f"no such file {path} (a relative path is read from the "
                                    f"study file's folder)")
        try:
            out[name] = load_mesh(path)
        except Exception as exc:  # any reader's error: the file is not a usable mesh
            raise c.fail(key, name, f"the mesh does not read ({type(exc).__name__}: "
                                    f"{exc})") from None
    return out


def _mesh(c: KeyChecker, v: _Values, mesh: dict) -> tuple[dict[str, bytes], dict]:
    """The ``[mesh]`` table: the mesh files' bytes and every mesh (for a rectangle, one of
    its outline), by name."""
    if ("file" in mesh) == ("rectangle_m" in mesh):
        raise c.error(f"[mesh] needs either file = \"panel.msh\" (any format meshio reads) "
                      f"or rectangle_m = [lx, ly] (half-lengths, m), not "
                      f"{'both' if 'file' in mesh else 'neither'}")
    if "file" in mesh:
        for k in ("elements", "elements_y", "kind"):
            if k in mesh:
                raise c.fail(f"mesh.{k}", mesh[k], "applies to rectangle_m only (a mesh file "
                                                   "has its own elements)")
        v.take("mesh", mesh)
        files = v.all("mesh")
        meshes = _mesh_files(c, files)
        v.fixed.update(rectangle_m=None, elements=None, elements_y=None, element_kind=None)
        return {f: (c.path.parent / f).read_bytes() for f in files}, meshes
    rect = mesh["rectangle_m"]
    if not (isinstance(rect, list) and len(rect) == 2):
        raise c.fail("mesh.rectangle_m", rect, "must be the half-lengths [lx, ly] in m, each "
                                               "> 0")
    v.fixed["rectangle_m"] = [float(c.number(f"mesh.rectangle_m[{i}]", x, "m", 0.0, True))
                              for i, x in enumerate(rect)]
    v.take("elements", mesh, default=8)
    ey = mesh.get("elements_y")
    v.fixed["elements_y"] = (None if ey is None
                             else c.number("mesh.elements_y", ey, "", 1, False, integer=True))
    v.fixed["element_kind"] = c.text("mesh.kind", mesh.get("kind", "quad"), ("quad", "tri"))
    v.fixed["mesh"] = None
    per_cell = 2 if v.fixed["element_kind"] == "tri" else 1
    for nx in v.all("elements"):
        ny = nx if ey is None else ey
        key = "mesh.elements" if ey is None else "mesh.elements x mesh.elements_y"
        c.size(key, nx if ey is None else [nx, ey], per_cell * nx * ny, "mesh cells")
    lx, ly = v.fixed["rectangle_m"]
    return {}, {"rectangle": rectangle_mesh(lx, ly, 1, 1)}


def _check_edge(c: KeyChecker, meshes: dict, key: str, value, edge: str) -> None:
    for mesh_name, m in meshes.items():
        have = set(m.boundaries or {})
        if edge not in have:
            raise c.fail(key, value, f"the mesh {mesh_name} has no edge {edge!r}; its edges: "
                                     f"{', '.join(sorted(have)) or 'none'}")


def _panel(c: KeyChecker, v: _Values, plate: dict, rigid: dict, what: str,
           edges: dict) -> None:
    """``[plate]`` (a coupled panel) or ``[rigid]`` (a rigid panel on springs)."""
    if what == "rigid":
        if plate:
            raise c.error("[plate] does not apply to what = 'rigid' (the panel is a rigid "
                          "mass on springs: give [rigid])")
        v.take("mass_kg", rigid)
        v.take("stiffness_n_m", rigid)
        return
    if rigid:
        raise c.error("[rigid] applies to what = 'rigid' only")
    for name in ("youngs_modulus_pa", "poisson_ratio", "thickness_m", "density_kg_m3"):
        v.take(name, plate)
    v.take("nonstructural_mass_kg_m2", plate, default=0.0, required=False)
    supports = plate.get("supports", {})
    if not isinstance(supports, dict):
        raise c.fail("plate.supports", supports, "must be a table edge = condition, e.g. "
                                                 "{ left = \"clamped\" }")
    for edge, cond in supports.items():
        c.text(f"plate.supports.{edge}", cond, SUPPORTS)
        _check_edge(c, edges, f"plate.supports.{edge}", cond, edge)
    v.fixed["supports"] = dict(supports)


def _gap_and_gas(c: KeyChecker, v: _Values, gap: dict, gas: dict, edges: dict) -> None:
    """``[gap]`` and ``[gas]``."""
    v.take("h0_m", gap)
    v.take("model", gap, default="viscothermal", required=False)
    if "rarefaction" in gap:  # only then a parameter (the keys of earlier studies unchanged)
        v.take("rarefaction", gap)
    for side, default in (("open", ["perimeter"]), ("closed", [])):
        names = c.names(f"gap.{side}", gap.get(side, default))
        for i, edge in enumerate(names):
            key = f"gap.{side}" if len(names) == 1 else f"gap.{side}[{i}]"
            _check_edge(c, edges, key if side in gap else f"{key} (the default)", edge, edge)
        v.fixed[side] = names
    both = set(v.fixed["open"]) & set(v.fixed["closed"])
    if both:
        raise c.fail("gap.closed", sorted(both)[0], "an edge is open or closed, not both")
    kind = gas.get("air")
    if kind is not None:
        c.text("gas.air", kind, ("paper",))
        extra = [k for k in ("pressure_pa", "temperature_k") if k in gas]
        if extra:
            raise c.fail(f"gas.{extra[0]}", gas[extra[0]], "does not apply to air = "
                         "'paper' (the paper's air, eq. 21, p0 = 98 928 Pa, T0 = 290 K); "
                         "remove air = 'paper' for dry air at another state")
    if kind == "paper" or not gas:
        v.fixed.update(gas="paper", pressure_pa=None, temperature_k=None)
    else:
        v.fixed["gas"] = "air"
        v.take("pressure_pa", gas, default=DEFAULT_PRESSURE_PA)
        v.take("temperature_k", gas, default=DEFAULT_TEMPERATURE_K)


def _points(c: KeyChecker, axes: dict, grid_kind: str) -> list[dict]:
    if not axes:
        return [{}]
    lengths = {KeyChecker.key_of(k): len(x) for k, x in axes.items()}
    if grid_kind == "product":
        c.size("study.grid", grid_kind, math.prod(lengths.values()),
               f"points ({' x '.join(f'{n} values of {k}' for k, n in lengths.items())})")
        return grid(**axes)
    if len(set(lengths.values())) > 1:
        raise c.error(f"study.grid = 'zip' needs the swept keys to have one length, got "
                      f"{', '.join(f'{k}: {n} values' for k, n in lengths.items())}")
    return zipped(**axes)


def _plate_dofs(v: _Values, meshes: dict) -> dict[str, int]:
    """Per mesh of the study, the DOFs of the plate the builder makes on it (the default
    elements: Bogner-Fox-Schmit on quadrilaterals, 4 per vertex; Morley on triangles, one per
    vertex and one per edge)."""
    def count(nverts: int, nfacets: int, tri: bool) -> int:
        return nverts + nfacets if tri else 4 * nverts

    if "rectangle" not in meshes:
        return {name: count(m.nvertices, m.nfacets, m.t.shape[0] == 3)
                for name, m in meshes.items()}
    tri = v.fixed["element_kind"] == "tri"
    out = {}
    for nx in v.all("elements"):
        ny = nx if v.fixed["elements_y"] is None else v.fixed["elements_y"]
        edges = nx * (ny + 1) + ny * (nx + 1) + (nx * ny if tri else 0)
        out[f"the rectangle of {nx} x {ny} elements"] = count((nx + 1) * (ny + 1), edges, tri)
    return out


def _check_modes(c: KeyChecker, v: _Values, task, meshes: dict) -> None:
    """``compute.n_modes`` no more than the DOFs of the plate on every mesh (a mode per DOF
    at most; the supports take some more)."""
    n = getattr(task, "n_modes", None)
    if n is None:
        return
    for name, dofs in _plate_dofs(v, meshes).items():
        if n > dofs:
            raise c.fail("compute.n_modes", n, f"the plate on {name} has {dofs} degrees of "
                                               f"freedom, so {dofs} modes at most (fewer once "
                                               f"the supports take theirs)")


def _check_count_early(c: KeyChecker, data: dict, grid_kind: str) -> None:
    """The number of points from the lengths of the swept lists as written, checked before
    any mesh file is read (the same check as :func:`_points`, which follows)."""
    lengths = {}
    for name, s in SWEEPABLE.items():
        section = data.get(s.section)
        value = section.get(FILE_KEY if name == "mesh" else name) \
            if isinstance(section, dict) else None
        if isinstance(value, list) and len(value) > 1:
            lengths[KeyChecker.key_of(name)] = len(value)
    if grid_kind == "product" and lengths:
        c.size("study.grid", grid_kind, math.prod(lengths.values()),
               f"points ({' x '.join(f'{n} values of {k}' for k, n in lengths.items())})")


def _check_models(c: KeyChecker, fixed: dict, points: list[dict]) -> None:
    """Every point's model option and rarefaction model go together (the transition regime
    is a flow factor of the Reynolds model only)."""
    for i, p in enumerate(points):
        v = {**fixed, **p}
        if v.get("rarefaction") == "transition" and v.get("model") != "reynolds":
            where = "" if len(points) == 1 else f" (point {i}: {p})"
            raise c.error(f"gap.rarefaction = 'transition' needs gap.model = 'reynolds' "
                          f"(Veijola's flow factor of the squeeze-film model), got "
                          f"gap.model = {v.get('model')!r}{where}; use rarefaction = 'slip' "
                          f"with the other models, or grid = 'zip' to pair 'transition' with "
                          f"'reynolds' only")


def _check_points_on_plate(c: KeyChecker, compute: dict, meshes: dict) -> None:
    """The force and the output points of ``[compute]`` lie on every mesh of the study."""
    for key, what in (("force_at_m", "the plate mesh"), ("plate_points_m", "the plate mesh"),
                      ("pressure_points_m", "the gap mesh")):
        if key not in compute:
            continue
        value = compute[key]
        points = [tuple(p) for p in ([value] if key == "force_at_m" else value)]
        for name, m in meshes.items():
            label = "the rectangle" if name == "rectangle" else f"the mesh {name}"
            try:
                locate_points(m, points, f"compute.{key}", f"{what} ({label})")
            except ValueError as exc:
                raise c.error(str(exc)) from None


def _run_defaults(c: KeyChecker, run: dict) -> tuple[int | None, str | None, Path | None]:
    """``[run]``: workers, scheduler and the results directory (from the file's folder)."""
    workers = run.get("workers")
    if workers is not None:
        c.number("run.workers", workers, "", 1, False, integer=True)
    scheduler = run.get("scheduler")
    if scheduler is not None:
        c.text("run.scheduler", scheduler)
    if workers is not None and scheduler is not None:
        raise c.error("give run.workers or run.scheduler, not both")
    out = run.get("out")
    return workers, scheduler, None if out is None else c.path.parent / c.text("run.out", out)


def read_study(path: str | PathLike) -> StudyFile:
    """Read and check a study file (module docstring; the format is in the user guide).

    Every number of the file is in SI units, the unit in the key's name; the study's results
    are too (time dependence ``exp(i omega t)``).

    Parameters
    ----------
    path : str or path-like
        The TOML file. Relative mesh paths and ``[run] out`` are read from its folder.

    Returns
    -------
    StudyFile

    Raises
    ------
    StudyFileError
        The file is not TOML, or a key is unknown, missing, or has a value out of range (the
        message names the key, its value and the valid range or choices).
    FileNotFoundError
        The study file does not exist.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"study file not found: {path}")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise StudyFileError(f"{path.name}: not a valid TOML file: {exc}") from None
    c = KeyChecker(path, data)
    for name in data:
        if name not in SECTIONS:
            raise c.error(f"unknown section [{name}]; valid sections: "
                          f"{', '.join(f'[{s}]' for s in SECTIONS)}")
    st, mesh, plate, gap, gas, rigid, compute, run = (
        c.section(s) for s in ("study", "mesh", "plate", "gap", "gas", "rigid", "compute",
                               "run"))
    name = c.text("study.name", st.get("name", path.stem))
    grid_kind = c.text("study.grid", st.get("grid", "product"), ("product", "zip"))
    tag = c.text("study.tag", st.get("tag", ""))
    if "what" not in compute:
        raise c.missing("compute.what", f"one of {', '.join(repr(w) for w in COMPUTE)}")
    what = c.text("compute.what", compute["what"], COMPUTE)

    _check_count_early(c, data, grid_kind)
    v = _Values(c, {"what": "rigid" if what == "rigid" else "coupled"})
    mesh_files, edges = _mesh(c, v, mesh)
    _panel(c, v, plate, rigid, what, edges)
    _gap_and_gas(c, v, gap, gas, edges)
    task = compute_task(c, compute, what)
    _check_points_on_plate(c, compute, edges)
    _check_modes(c, v, task, edges)
    points = _points(c, v.axes, grid_kind)
    _check_models(c, v.fixed, points)
    workers, scheduler, out = _run_defaults(c, run)
    study = Study(PanelBuilder(v.fixed, mesh_files), points, task, name=name, tag=tag)
    return StudyFile(path, study, list(v.axes), v.fixed, workers, scheduler, out)
