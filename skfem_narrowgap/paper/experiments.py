"""The rigid-panel experiments of sections 3.1 and 3.2 computed with the narrow gap model.

Each function returns plain rows (dicts) so that benchmarks, the reproduction report and the
tests can use them; the gap load comes from the analytical series
(:mod:`skfem_narrowgap.reference.analytical`) or, with ``gap_load_factory``, from any other
source such as the finite element gap. Time convention ``exp(i omega t)``; SI units, with
the gap width also given in mm (``h0_mm``) as in the paper's tables.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

from ..physics.gas import PAPER_AIR, Gas
from ..physics.narrow_gap import Model, shear_wave_number
from ..physics.parameters import check_validity
from ..reference.analytical import rotating_panel_moment, translating_panel_force
from ..reference.rigid import RigidPanel, RigidPanelResponse
from .data import ROTATING_PANEL, TABLE_I, TABLE_II, TRANSLATING_PANEL

__all__ = [
    "translating_panel",
    "rotating_panel",
    "table1",
    "table2",
    "gap_sweep",
]

GapLoadFactory = Callable[[float, str], Callable[[complex], complex]]


def translating_panel(
    h0: float, model: Model | str = Model.VISCOTHERMAL, gas: Gas = PAPER_AIR,
    gap_load_factory: GapLoadFactory | None = None,
) -> RigidPanel:
    """The translating panel of section 3.1 (eq. 22) over a gap of width ``h0`` (m).

    ``gap_load_factory(h0, model)`` may supply the heave load Z(omega) (N/m); by default it
    is the series :func:`~skfem_narrowgap.reference.analytical.translating_panel_force`.
    """
    e = TRANSLATING_PANEL
    if gap_load_factory is None:
        def load(omega: complex) -> complex:
            return translating_panel_force(omega, h0, e.lx, e.ly, gas, model)
    else:
        load = gap_load_factory(h0, model)
    return RigidPanel(e.mass, e.stiffness, load)


def rotating_panel(
    h0: float, model: Model | str = Model.VISCOTHERMAL, gas: Gas = PAPER_AIR,
    gap_load_factory: GapLoadFactory | None = None,
) -> RigidPanel:
    """The rotating panel of section 3.2 (eq. 29) over a gap of width ``h0`` (m).

    The rotational stiffness follows from the stated vacuum frequency 2.96 Hz (the spring
    data of eq. 29 would give 10.4 Hz; see :class:`~skfem_narrowgap.paper.data.RotatingExperiment`).
    ``gap_load_factory(h0, model)`` may supply the moment load Z(omega) (N m/rad); by default
    the series :func:`~skfem_narrowgap.reference.analytical.rotating_panel_moment`.
    """
    e = ROTATING_PANEL
    if gap_load_factory is None:
        def load(omega: complex) -> complex:
            return rotating_panel_moment(omega, h0, e.lx, e.ly, gas, model)
    else:
        load = gap_load_factory(h0, model)
    return RigidPanel(e.inertia, e.stiffness, load)


def _row(h0: float, r: RigidPanelResponse, f_inviscid_hz: float, gas: Gas,
         mass_key: str, lx: float) -> dict:
    omega_p = 2 * math.pi * r.f_phase_hz
    return {
        "h0_mm": h0 * 1e3,
        "f_phase_hz": r.f_phase_hz,
        "xi_phase_pct": 100 * r.xi_phase,
        "f_eig_hz": r.f_eig_hz,
        "f_damped_hz": r.f_damped_hz,
        "xi_eig_pct": None if r.xi_eig is None else 100 * r.xi_eig,
        "f_amplitude_hz": r.f_amplitude_hz,
        "f_inviscid_hz": f_inviscid_hz,
        "shear_wave_number": float(shear_wave_number(omega_p, h0, gas)),
        mass_key: r.added_mass,
        "validity_warnings": check_validity(omega_p, h0, lx, gas, warn=False),
    }


def _table(measured, make_panel, gas, mass_key, lx, progress, label) -> list[dict]:
    rows = []
    for i, (h0_mm, f_meas, xi_meas) in enumerate(measured):
        if progress:
            progress(f"{label}: h0 = {h0_mm} mm ({i + 1}/{len(measured)})")
        h0 = h0_mm * 1e-3
        r = make_panel(h0, Model.VISCOTHERMAL).response()
        f_inv = make_panel(h0, Model.INVISCID).phase_resonance() / (2 * math.pi)
        row = {"h0_mm": float(h0_mm), "f_measured_hz": f_meas, "xi_measured_pct": xi_meas}
        row.update(_row(h0, r, f_inv, gas, mass_key, lx))
        row["f_phase_diff_pct"] = 100 * (row["f_phase_hz"] - f_meas) / f_meas
        row["xi_eig_diff_pct"] = (None if row["xi_eig_pct"] is None
                                  else 100 * (row["xi_eig_pct"] - xi_meas) / xi_meas)
        rows.append(row)
    return rows


def table1(gas: Gas = PAPER_AIR, gap_load_factory: GapLoadFactory | None = None,
           progress: Callable[[str], None] | None = None) -> list[dict]:
    """Table I (translating panel) with the model beside the measurements.

    One dict per measured gap with ``h0_mm``, ``f_measured_hz``, ``xi_measured_pct``,
    ``f_phase_hz`` (phase resonance), ``xi_phase_pct``, ``f_eig_hz`` (abs(omega_e)/2 pi),
    ``f_damped_hz`` (Re omega_e / 2 pi), ``xi_eig_pct``, ``f_amplitude_hz`` (None where the
    FRF has no peak), ``f_inviscid_hz`` (phase resonance with B = 1, n = gamma),
    ``shear_wave_number`` (at the phase resonance), ``added_mass_kg``, the relative
    differences ``f_phase_diff_pct`` and ``xi_eig_diff_pct``, and ``validity_warnings``.
    Definitions: :mod:`skfem_narrowgap.reference.rigid`.
    """
    def make(h0, model):
        return translating_panel(h0, model, gas, gap_load_factory)
    return _table(TABLE_I, make, gas, "added_mass_kg", TRANSLATING_PANEL.lx, progress,
                  "Table I")


def table2(gas: Gas = PAPER_AIR, gap_load_factory: GapLoadFactory | None = None,
           progress: Callable[[str], None] | None = None) -> list[dict]:
    """Table II (rotating panel), as :func:`table1` with ``added_inertia_kgm2``.

    Validity is judged with the smaller half-length l_y = 0.645 m.
    """
    def make(h0, model):
        return rotating_panel(h0, model, gas, gap_load_factory)
    return _table(TABLE_II, make, gas, "added_inertia_kgm2", ROTATING_PANEL.ly, progress,
                  "Table II")


def gap_sweep(kind: str, h0_values: Iterable[float], gas: Gas = PAPER_AIR) -> dict:
    """Model curves over gap width (figures 5, 6, 8, 9): ``kind`` "translating"/"rotating".

    Returns lists ``h0_mm``, ``f_phase_hz``, ``f_eig_hz``, ``xi_eig_pct``, ``xi_phase_pct``
    and ``f_inviscid_hz`` over ``h0_values`` (m); the eigenvalue entries are None where the
    mode is critically damped or overdamped.
    """
    make = {"translating": translating_panel, "rotating": rotating_panel}.get(kind)
    if make is None:
        raise ValueError(f"kind must be 'translating' or 'rotating', got {kind!r}")
    out: dict[str, list] = {k: [] for k in ("h0_mm", "f_phase_hz", "f_eig_hz", "xi_eig_pct",
                                             "xi_phase_pct", "f_inviscid_hz")}
    for h0 in h0_values:
        r = make(h0, Model.VISCOTHERMAL, gas).response()
        out["h0_mm"].append(1e3 * h0)
        out["f_phase_hz"].append(r.f_phase_hz)
        out["f_eig_hz"].append(r.f_eig_hz)
        out["xi_eig_pct"].append(None if r.xi_eig is None else 100 * r.xi_eig)
        out["xi_phase_pct"].append(100 * r.xi_phase)
        f_inv = make(h0, Model.INVISCID, gas).phase_resonance() / (2 * math.pi)
        out["f_inviscid_hz"].append(f_inv)
    return out


def fe_gap_load_factory(kind: str, n_elements: int = 16, element: str = "Q2",
                        gas: Gas = PAPER_AIR, end_correction: bool = False) -> GapLoadFactory:
    """Gap loads of the finite element gap for :func:`translating_panel`/:func:`rotating_panel`.

    The experiment's rectangle is meshed with ``n_elements`` x ``n_elements`` quadrilaterals
    (``element`` "Q1" or "Q2"), all edges open; one :class:`~skfem_narrowgap.fe.gap.gap_fe.GapFE` is
    assembled (and its acoustic modes computed) once and shared by every gap width and model
    option through :meth:`~skfem_narrowgap.fe.gap.gap_fe.GapFE.with_parameters`. With
    ``end_correction`` the open edges are lengthened by Veijola's elongation (a Robin
    condition, :func:`~skfem_narrowgap.fe.gap.edges.edge_elongation`), which depends on h0:
    the gap is then assembled again for each gap width.

    Parameters
    ----------
    kind : {"translating", "rotating"}
        Heave load Z (N/m) or the moment load about x = 0 (N m/rad).
    n_elements : int
        Elements per side.
    element : {"Q1", "Q2"}
        Pressure element.
    gas : Gas
        Gas in the gap.
    end_correction : bool
        False: ``P = 0`` on the open edges (the paper); True: ``P + dl dP/dn = 0`` with
        ``dl = 0.8488 (1 + 2.676 Kn^0.659) h0``.
    """
    from skfem import ElementQuad1, ElementQuad2

    from ..fe.gap.edges import VEIJOLA
    from ..fe.gap.gap_fe import GapFE
    from ..fe.gap.rigid_wall import RigidGapFE
    from ..fe.meshes.rectangle import rectangle_mesh

    elements = {"Q1": ElementQuad1, "Q2": ElementQuad2}
    if element not in elements:
        raise ValueError(f"element must be 'Q1' or 'Q2', got {element!r}")
    if kind not in ("translating", "rotating"):
        raise ValueError(f"kind must be 'translating' or 'rotating', got {kind!r}")
    e = TRANSLATING_PANEL if kind == "translating" else ROTATING_PANEL
    mesh = rectangle_mesh(e.lx, e.ly, n_elements, n_elements, "quad")
    base: list = []

    def factory(h0: float, model: Model | str) -> Callable[[complex], complex]:
        if not base:
            edges = ({"open": (), "end_correction": {"perimeter": VEIJOLA}} if end_correction
                     else {"open": ("perimeter",)})
            base.append(GapFE(mesh, elements[element](), h0=h0, gas=gas, model=model,
                              **edges))
        rigid = RigidGapFE(base[0].with_parameters(h0=h0, model=model))
        return rigid.heave_load if kind == "translating" else rigid.rotation_load

    return factory
