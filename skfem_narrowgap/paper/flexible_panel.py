"""The flexible solar panel of section 4.4: first coupled mode against the gap width
(figures 11-13) and the generalized added masses quoted in the text.

The panel (eq. 37): 1.675 m x 1.25 m (half-lengths l_x = 0.8375 m, l_y = 0.625 m, centred at
the origin), rho_p = 1122.2 kg/m^3, E_p = 4.5444e13 Pa, nu_p = 0.3, t_p = 1 mm (panel mass
2.3496 kg); simply supported on the short sides x = +-l_x (boundaries ``"left"``,
``"right"``), free on the long sides. The gap: the paper's air (eq. 21), open edges (P = 0
on the whole perimeter), uniform width h0. Plate: Bogner-Fox-Schmit elements; gap: Q1
elements on the same n x n mesh (the paper: 16 x 16 shells and 16 x 16 four-noded acoustic
elements). Time dependence ``exp(i omega t)``.

Definitions (:mod:`skfem_narrowgap.coupled.modes`): ``f1 = |omega_1| / 2 pi``, ``xi = Im omega_1 /
|omega_1|``, shear wave number ``s = h0 sqrt(rho0 |omega_1| / mu)`` at the eigenfrequency,
generalized added mass ``m_a = m_gen (omega_vac^2 / |omega_1|^2 - 1)`` with the mode at unit
mean-square displacement (``m_gen`` = panel mass). The inviscid calculation is the paper's
"modified wave equation": B = 1, n = gamma (model ``"inviscid"``).

The sweeps are parameter studies (:mod:`skfem_narrowgap.study`): one point per gap width
(per mesh and gap width, per ambient pressure), its panel built by :func:`panel_at`, its first
mode computed by the task :class:`FirstMode`. :func:`flexible_panel_study`,
:func:`mesh_refinement_study` and :func:`ascent_pressure_study` make the studies;
:func:`flexible_panel_sweep`, :func:`mesh_refinement` and :func:`ascent_pressure_sweep` run
them with :func:`~skfem_narrowgap.study.run.run_study` (here, on an executor, or into a
results directory that a re-run resumes) and return their rows.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import Executor
from dataclasses import dataclass
from os import PathLike

import numpy as np

from .._checks import check_positive
from ..coupled.modes import coupled_modes
from ..coupled.modes_result import OverdampedModeError
from ..coupled.panel import CoupledPanel
from ..fe.gap.gap_fe import GapFE
from ..fe.meshes.rectangle import rectangle_mesh
from ..fe.plates.kirchhoff import Plate
from ..fe.plates.material import PlateMaterial
from ..fe.plates.vacuum import vacuum_modes
from ..physics.gas import PAPER_AIR, Gas, air
from ..physics.narrow_gap import Model
from ..study.run import Study, run_study
from ..study.tasks import PointResult
from .data import FLEXIBLE_PANEL, QUOTED

__all__ = [
    "PANEL_BCS",
    "panel_material",
    "panel_mass",
    "panel_system",
    "first_mode",
    "panel_at",
    "FirstMode",
    "FIRST_MODE_COLUMNS",
    "flexible_panel_study",
    "flexible_panel_sweep",
    "mesh_refinement_study",
    "mesh_refinement",
    "ascent_pressure_study",
    "ascent_pressure_sweep",
    "ASCENT_PRESSURES_PA",
    "QUOTED_ADDED_MASS_KG",
]

#: Supports of the panel: the short sides x = +-l_x simply supported, the long sides free.
PANEL_BCS = {"left": "simply_supported", "right": "simply_supported"}

#: Ambient pressures of :func:`ascent_pressure_sweep`, Pa: the pad, about 16 km, 40 km and
#: 48 km.
ASCENT_PRESSURES_PA = (101325.0, 10000.0, 300.0, 100.0)

#: The paper's generalized added masses of the first mode, kg, by gap width in mm.
QUOTED_ADDED_MASS_KG = {10: QUOTED["flexible_added_mass_10mm_kg"],
                        3: QUOTED["flexible_added_mass_3mm_kg"]}

#: The columns of :func:`first_mode` in a study's table (``omega``, complex, is left out).
FIRST_MODE_COLUMNS = ("f1_hz", "f1_damped_hz", "xi_pct", "shear_wave_number", "added_mass_kg",
                      "f_vacuum_hz", "residual")


def panel_material() -> PlateMaterial:
    """The equivalent homogeneous plate of eq. (37) (D in N m, mass per area in kg/m^2)."""
    p = FLEXIBLE_PANEL
    return PlateMaterial.isotropic(p["youngs_modulus"], p["poisson_ratio"], p["thickness"],
                                   p["density"])


def panel_mass() -> float:
    """Mass of the panel, kg: rho_p t_p 2 l_x 2 l_y = 2.3496 kg."""
    p = FLEXIBLE_PANEL
    return p["density"] * p["thickness"] * 4 * p["lx"] * p["ly"]


def _check_n(name: str, n) -> int:
    if isinstance(n, bool) or not isinstance(n, int) or n < 2:
        raise ValueError(f"{name} must be an integer >= 2 (elements per side), got {n!r}")
    return n


def panel_system(h0: float, n_elements: int = 16, *, model: Model | str = "viscothermal",
                 gas: Gas = PAPER_AIR, gap_elements: int | None = None) -> CoupledPanel:
    """The coupled panel and gap of section 4.4 for a gap width ``h0`` (m).

    Parameters
    ----------
    h0 : float
        Gap width, m, > 0.
    n_elements : int
        Plate elements per side (BFS), >= 2.
    model : Model or str
        Gap model option (:class:`~skfem_narrowgap.physics.narrow_gap.Model`).
    gas : Gas
        The gas; default the paper's air (eq. 21).
    gap_elements : int, optional
        Q1 gap elements per side; default ``n_elements`` (matching meshes). Otherwise a
        separate gap mesh, coupled through the plate basis evaluated on it.
    """
    n = _check_n("n_elements", n_elements)
    ng = n if gap_elements is None else _check_n("gap_elements", gap_elements)
    p = FLEXIBLE_PANEL
    mesh = rectangle_mesh(p["lx"], p["ly"], n, n)
    gap_mesh = mesh if ng == n else rectangle_mesh(p["lx"], p["ly"], ng, ng)
    plate = Plate(mesh, panel_material())
    gap = GapFE(gap_mesh, h0=h0, gas=gas, model=model, open=("perimeter",))
    return CoupledPanel(plate, PANEL_BCS, gap)


def first_mode(system: CoupledPanel) -> dict:
    """First coupled mode of ``system`` as a row: ``f1_hz``, ``f1_damped_hz``, ``xi_pct``,
    ``shear_wave_number``, ``added_mass_kg``, ``f_vacuum_hz``, ``residual``.

    The first mode is the oscillatory root whose plate motion is mostly the fundamental
    vacuum mode (the lowest root, unless that mode is overdamped and a higher one is lower).

    Raises
    ------
    OverdampedModeError
        None of the lowest four roots is the fundamental: it is overdamped (damping ratio
        above ``sin(eigen.THETA_MAX)``, no oscillatory eigenvalue).
    """
    for n in (1, 4):
        m = coupled_modes(system, n)
        hits = np.nonzero(m.vacuum_mode == 0)[0]
        if hits.size:
            j = int(hits[0])
            break
    else:
        f_vac1 = float(vacuum_modes(system.plates[0], system.fixed[0], 1)[0][0])
        raise OverdampedModeError(
            f"the fundamental mode ({f_vac1:.5g} Hz in vacuum) is overdamped: none of the "
            f"four lowest oscillatory roots "
            f"({', '.join(f'{f:.4g}' for f in m.frequency_hz)} Hz) has its shape, so it has "
            "no oscillatory eigenvalue")
    m = m.select([j])
    return {
        "f1_hz": float(m.frequency_hz[0]),
        "f1_damped_hz": float(m.damped_frequency_hz[0]),
        "xi_pct": float(100 * m.damping_ratio[0]),
        "shear_wave_number": float(m.shear_wave_number[0]),
        "added_mass_kg": float(m.added_mass[0]),
        "f_vacuum_hz": float(m.vacuum_frequency_hz[0]),
        "residual": float(m.residual[0]),
        "omega": complex(m.omega[0]),
    }


@functools.cache
def _assembled_panel(n_elements: int) -> CoupledPanel:
    """The panel on ``n_elements`` x ``n_elements`` elements, assembled once per process: the
    points of the studies on this mesh are its copies with other gap scalars (its matrices
    do not depend on h0, the gas or the model)."""
    return panel_system(3e-3, n_elements)


def panel_at(params: Mapping) -> CoupledPanel:
    """The panel of section 4.4 at a point of a study (the build function of the sweeps).

    Parameters
    ----------
    params : mapping
        ``h0_m`` (gap width, m, > 0) and ``n_elements`` (plate and gap elements per side,
        >= 2); optionally ``model`` (the gap model option, default ``"viscothermal"``) and
        ``pressure_pa`` (Pa) with ``temperature_k`` (K, default 288.15): the gap's air is then
        :func:`~skfem_narrowgap.physics.gas.air` at that state instead of the paper's air.

    Returns
    -------
    CoupledPanel
        ``panel_system(h0_m, n_elements, model=model, gas=gas)``, without wall slip; the
        plate and gap matrices are assembled once per process and mesh and shared by the
        points (:meth:`~skfem_narrowgap.coupled.panel.CoupledPanel.with_gap_parameters`).
    """
    gas = (air(params["pressure_pa"], params.get("temperature_k", 288.15))
           if "pressure_pa" in params else PAPER_AIR)
    return _assembled_panel(params["n_elements"]).with_gap_parameters(
        h0=params["h0_m"], gas=gas, model=params.get("model", "viscothermal"), rarefaction=None)


def _variant_column(column: str, variant: str) -> str:
    """``f1_hz`` of variant ``slip`` is ``f1_slip_hz``: the variant's name before the unit."""
    if not variant:
        return column
    for unit in ("_hz", "_pct", "_kg"):
        if column.endswith(unit):
            return f"{column.removesuffix(unit)}_{variant}{unit}"
    return f"{column}_{variant}"


@dataclass(frozen=True)
class FirstMode:
    """Study task: the first coupled mode (:func:`first_mode`) of the point's panel, and of
    variants of it, as one row of the table.

    Parameters
    ----------
    variants : tuple of (str, dict)
        ``(name, changes)``: the first mode of ``panel.with_gap_parameters(**changes)`` too,
        its columns named with ``_<name>`` before the unit, e.g.
        ``(("inviscid", {"model": "inviscid"}),)`` adds ``f1_inviscid_hz``, ...,
        ``added_mass_inviscid_kg``.

    Notes
    -----
    Columns: ``n_dofs`` (unknowns of the panel), then those of :func:`first_mode` but the
    complex ``omega`` (:data:`FIRST_MODE_COLUMNS`: ``f1_hz``, ``f1_damped_hz``, ``xi_pct``,
    ``shear_wave_number``, ``added_mass_kg``, ``f_vacuum_hz``, ``residual``) and the same
    of each variant. An overdamped fundamental fails the point (``OverdampedModeError``).
    """

    variants: tuple[tuple[str, dict], ...] = ()

    kind = "first_mode"

    def request(self) -> dict:
        """The task's description for the point keys."""
        return {"kind": self.kind,
                "variants": [[name, dict(changes)] for name, changes in self.variants]}

    def __call__(self, panel: CoupledPanel) -> PointResult:
        """The first mode of ``panel`` and of its variants as one table row."""
        columns: dict[str, list] = {"n_dofs": [int(panel.n)]}
        systems = [("", panel)] + [(name, panel.with_gap_parameters(**changes))
                                   for name, changes in self.variants]
        for name, system in systems:
            row = first_mode(system)
            columns.update({_variant_column(k, name): [row[k]] for k in FIRST_MODE_COLUMNS})
        return PointResult(columns)


def _gap_widths(gaps_mm) -> list[float]:
    gaps = [float(g) for g in gaps_mm]
    if not gaps or any(not g > 0 for g in gaps):
        raise ValueError(f"gaps_mm must be gap widths > 0 mm, got {gaps_mm!r}")
    return gaps


def _rows(study: Study, out, executor, on_point=None) -> list[dict]:
    """The table rows of ``study`` run by :func:`run_study` (StudyError if a point failed)."""
    result = run_study(study, out, executor=executor, on_point=on_point).check()
    return list(result.table.rows())


def flexible_panel_study(gaps_mm: Iterable[float] = FLEXIBLE_PANEL["gaps_mm"],
                         n_elements: int = 16, model: Model | str = "viscothermal") -> Study:
    """The study of :func:`flexible_panel_sweep`: one point per gap width (``h0_m``,
    ``n_elements``, ``model``), its first mode with the model and the inviscid one
    (:class:`FirstMode` with the variant ``inviscid``)."""
    n = _check_n("n_elements", n_elements)
    points = [{"h0_m": g * 1e-3, "n_elements": n, "model": Model.parse(model).value}
              for g in _gap_widths(gaps_mm)]
    return Study(panel_at, points, FirstMode((("inviscid", {"model": "inviscid"}),)),
                 name="flexible panel")


def flexible_panel_sweep(gaps_mm: Iterable[float] = FLEXIBLE_PANEL["gaps_mm"],
                         n_elements: int = 16,
                         progress: Callable[[str], None] | None = None,
                         model: Model | str = "viscothermal", *,
                         out: str | PathLike | None = None,
                         executor: Executor | None = None) -> list[dict]:
    """First eigenfrequency, damping and added mass of the panel against the gap width.

    Figures 11 (f1 viscous and inviscid), 12 (damping) and 13 (shear wave number at the
    eigenfrequency); the added masses quoted in the text. The study
    :func:`flexible_panel_study` run by :func:`~skfem_narrowgap.study.run.run_study`.

    Parameters
    ----------
    gaps_mm : iterable of float
        Gap widths in mm (> 0); default the paper's 2 ... 50 mm.
    n_elements : int
        Elements per side for plate and gap (16 in the paper).
    progress : callable(str), optional
        Called with a message as each gap width is done.
    model : Model or str
        The "viscous" model (default viscothermal); the inviscid one is always B = 1,
        n = gamma.
    out : str or path-like, optional
        Results directory of the study: each point is stored as it finishes, and a re-run
        computes only the points not found there.
    executor : concurrent.futures.Executor, optional
        Run the points on it (e.g. :func:`~skfem_narrowgap.study.run.process_pool`);
        default here, one after the other.

    Returns
    -------
    list of dict
        Per gap width: ``h0_mm``; ``f1_hz`` = ``|omega_1| / 2 pi`` (Hz), ``f1_damped_hz`` =
        ``Re omega_1 / 2 pi``, ``xi_pct`` (damping ratio, %), ``shear_wave_number`` (at 2 pi f1),
        ``added_mass_kg`` (generalized, unit mean-square mode), ``f1_inviscid_hz`` and
        ``added_mass_inviscid_kg`` (inviscid model), ``f_vacuum_hz`` (Hz),
        ``quoted_added_mass_kg`` (the paper's value at 3 and 10 mm, else None), and
        ``seconds`` (wall time of the point).

    Raises
    ------
    ~skfem_narrowgap.study.result.StudyError
        A point failed (e.g. its fundamental is overdamped); the message names it.
    """
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be a callable(str) or None, got {progress!r}")
    gaps = _gap_widths(gaps_mm)

    def report(i: int, record: dict) -> None:
        if progress is not None and record["status"] == "done":
            c = {k: v[0] for k, v in record["columns"].items()}
            progress(f"flexible panel h0 = {gaps[i]:g} mm: f1 = {c['f1_hz']:.4f} Hz, xi = "
                     f"{c['xi_pct']:.3f} %, m_a = {c['added_mass_kg']:.2f} kg")

    study = flexible_panel_study(gaps, n_elements, model)
    rows = []
    for g, r in zip(gaps, _rows(study, out, executor, report), strict=True):
        quoted = QUOTED_ADDED_MASS_KG.get(int(g) if g == int(g) else None)
        rows.append({"h0_mm": g, **{k: r[k] for k in FIRST_MODE_COLUMNS},
                     "f1_inviscid_hz": r["f1_inviscid_hz"],
                     "added_mass_inviscid_kg": r["added_mass_inviscid_kg"],
                     "quoted_added_mass_kg": quoted, "seconds": r["wall_time_s"]})
    return rows


def mesh_refinement_study(gaps_mm: Iterable[float] = (3, 10),
                          n_elements: Iterable[int] = (8, 16, 32)) -> Study:
    """The study of :func:`mesh_refinement`: one point per mesh and gap width (``h0_m``,
    ``n_elements``; the mesh varies slowest), its first mode (:class:`FirstMode`)."""
    gaps = _gap_widths(gaps_mm)
    points = [{"h0_m": g * 1e-3, "n_elements": n} for n in
              [_check_n("n_elements", n) for n in n_elements] for g in gaps]
    return Study(panel_at, points, FirstMode(), name="flexible panel, mesh refinement")


def mesh_refinement(gaps_mm: Iterable[float] = (3, 10),
                    n_elements: Iterable[int] = (8, 16, 32), *,
                    out: str | PathLike | None = None,
                    executor: Executor | None = None) -> list[dict]:
    """First mode on refined meshes (plate and gap n x n), for the convergence check: the
    study :func:`mesh_refinement_study` run by :func:`~skfem_narrowgap.study.run.run_study`
    (``out`` and ``executor`` as for :func:`flexible_panel_sweep`).

    Returns
    -------
    list of dict
        Per (mesh, gap width), the gap width varying fastest: ``h0_mm``, ``n_elements``,
        ``n_dofs`` (unknowns of T), ``f1_hz``, ``xi_pct``, ``added_mass_kg``, ``f_vacuum_hz``,
        ``seconds``.
    """
    gaps = _gap_widths(gaps_mm)
    study = mesh_refinement_study(gaps, n_elements)
    return [{"h0_mm": gaps[i % len(gaps)], "n_elements": r["n_elements"], "n_dofs": r["n_dofs"],
             "f1_hz": r["f1_hz"], "xi_pct": r["xi_pct"], "added_mass_kg": r["added_mass_kg"],
             "f_vacuum_hz": r["f_vacuum_hz"], "seconds": r["wall_time_s"]}
            for i, r in enumerate(_rows(study, out, executor))]


def ascent_pressure_study(pressures_pa: Iterable[float] = ASCENT_PRESSURES_PA,
                          h0_mm: float = 3.0, n_elements: int = 16,
                          temperature: float = 288.15) -> Study:
    """The study of :func:`ascent_pressure_sweep`: one point per ambient pressure
    (``pressure_pa``, ``temperature_k``, ``h0_m``, ``n_elements``), its first mode without
    and with wall slip (:class:`FirstMode` with the variant ``slip``)."""
    ps = [float(p) for p in pressures_pa]
    if not ps or any(not p > 0 for p in ps):
        raise ValueError(f"pressures_pa must be pressures > 0 Pa, got {pressures_pa!r}")
    if not float(h0_mm) > 0:
        raise ValueError(f"h0_mm must be a gap width > 0 mm, got {h0_mm!r}")
    check_positive("temperature", temperature, "K")
    n = _check_n("n_elements", n_elements)
    points = [{"pressure_pa": p, "temperature_k": float(temperature),
               "h0_m": float(h0_mm) * 1e-3, "n_elements": n} for p in ps]
    return Study(panel_at, points, FirstMode((("slip", {"rarefaction": "slip"}),)),
                 name="flexible panel, ascent")


def ascent_pressure_sweep(pressures_pa: Iterable[float] = ASCENT_PRESSURES_PA,
                          h0_mm: float = 3.0, n_elements: int = 16,
                          temperature: float = 288.15, *,
                          out: str | PathLike | None = None,
                          executor: Executor | None = None) -> list[dict]:
    """First coupled mode of the panel over the mean (ambient) pressure of the launch ascent,
    without and with wall slip.

    The gap's air at each pressure is :func:`~skfem_narrowgap.physics.gas.air` at
    ``temperature`` (the gaps vent: their pressure follows the ambient one); the mode is
    computed with the no-slip viscothermal model and with first-order wall slip
    (``rarefaction="slip"``, full accommodation; valid to Kn of about 0.1). The study
    :func:`ascent_pressure_study` run by :func:`~skfem_narrowgap.study.run.run_study`; its
    points' validity warnings (Kn > 0.01 at the lowest pressures) are kept in their records,
    not shown. Time dependence ``exp(i omega t)``.

    Parameters
    ----------
    pressures_pa : iterable of float
        Ambient pressures, Pa, > 0.
    h0_mm : float
        Gap width, mm, > 0.
    n_elements : int
        Elements per side, plate and gap (>= 2).
    temperature : float
        Gas temperature, K, > 0.
    out, executor
        As for :func:`flexible_panel_sweep`.

    Returns
    -------
    list of dict
        Per pressure: ``p0_pa``, ``h0_mm``, ``knudsen`` (mean free path / h0), ``f1_hz``,
        ``xi_pct``, ``added_mass_kg`` (no slip), ``f1_slip_hz``, ``xi_slip_pct``,
        ``added_mass_slip_kg`` (with slip); definitions as in :func:`first_mode`.

    Raises
    ------
    ~skfem_narrowgap.study.result.StudyError
        A point failed: e.g. the fundamental is overdamped at one of the pressures
        (``OverdampedModeError``; at 3 mm: about 2.5-4 kPa).
    """
    study = ascent_pressure_study(pressures_pa, h0_mm, n_elements, temperature)
    h0 = float(h0_mm) * 1e-3
    rows = []
    for r in _rows(study, out, executor):
        p = r["pressure_pa"]
        rows.append({"p0_pa": p, "h0_mm": float(h0_mm),
                     "knudsen": air(p, temperature).mean_free_path() / h0,
                     **{k: r[k] for k in ("f1_hz", "xi_pct", "added_mass_kg", "f1_slip_hz",
                                          "xi_slip_pct", "added_mass_slip_kg")}})
    return rows
