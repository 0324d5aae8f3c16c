"""The rigid-panel experiments of sections 3.1 and 3.2 computed with the narrow gap model.

Each function returns plain rows (dicts) so that benchmarks, the reproduction report and the
tests can use them; the gap load comes from the analytical series
(:mod:`skfem_narrowgap.reference.analytical`) or, with ``gap_load_factory``, from any other
source such as the finite element gap. The model curves over the gap width (:func:`gap_sweep`)
are parameter studies (:func:`gap_sweep_studies`: the panels built by :class:`ExperimentPanel`,
the tasks :class:`PhaseAndEigenvalue` and :class:`PhaseResonance`) run
by :func:`~skfem_narrowgap.study.run.run_study`. Time convention ``exp(i omega t)``; SI units,
with the gap width also given in mm (``h0_mm``) as in the paper's tables.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import Executor
from dataclasses import dataclass

import numpy as np

from ..physics.gas import PAPER_AIR, Gas
from ..physics.narrow_gap import Model, shear_wave_number
from ..physics.parameters import check_validity
from ..reference.analytical import rotating_panel_moment, translating_panel_force
from ..reference.rigid import CriticalDampingError, RigidPanel, RigidPanelResponse
from ..study.run import Study, run_study
from ..study.tasks import PointResult
from .data import ROTATING_PANEL, TABLE_I, TABLE_II, TRANSLATING_PANEL

__all__ = [
    "translating_panel",
    "rotating_panel",
    "table1",
    "table2",
    "phase_and_eigenvalue_table",
    "ExperimentPanel",
    "PhaseResonance",
    "PhaseAndEigenvalue",
    "gap_sweep_studies",
    "gap_sweep",
    "once_per_frequency",
    "secant_root",
    "damped_eigenfrequency",
]

GapLoadFactory = Callable[[float, str], Callable[[complex], complex]]


def once_per_frequency(load: Callable) -> Callable:
    """``load`` (a gap load ``Z(omega)``, scalar or 1-D array ``omega`` in rad/s) evaluated
    once per frequency: a second call with the same scalar, or the same array (same dtype,
    shape and values), returns the value of the first (a copy for an array).

    :class:`~skfem_narrowgap.reference.rigid.RigidPanel`'s phase and amplitude resonances
    scan the same grid of frequencies, and the loads of the outer-air models share a gap
    load: with this, each gap load is evaluated on that grid once. The values are the
    load's own, bit for bit.
    """
    values: dict = {}

    def z(omega):
        a = np.asarray(omega)
        key = (a.dtype.str, a.shape, a.tobytes())
        if key not in values:
            values[key] = load(omega)
        v = values[key]
        return v.copy() if isinstance(v, np.ndarray) else v

    return z


def translating_panel(
    h0: float, model: Model | str = Model.VISCOTHERMAL, gas: Gas = PAPER_AIR,
    gap_load_factory: GapLoadFactory | None = None,
) -> RigidPanel:
    """The translating panel of section 3.1 (eq. 22) over a gap of width ``h0`` (m).

    ``gap_load_factory(h0, model)`` may supply the heave load Z(omega) (N/m); by default it
    is the series :func:`~skfem_narrowgap.reference.analytical.translating_panel_force`
    (evaluated :func:`once_per_frequency`).
    """
    e = TRANSLATING_PANEL
    if gap_load_factory is None:
        def series(omega: complex) -> complex:
            return translating_panel_force(omega, h0, e.lx, e.ly, gas, model)
        load = once_per_frequency(series)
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
    the series :func:`~skfem_narrowgap.reference.analytical.rotating_panel_moment`
    (evaluated :func:`once_per_frequency`).
    """
    e = ROTATING_PANEL
    if gap_load_factory is None:
        def series(omega: complex) -> complex:
            return rotating_panel_moment(omega, h0, e.lx, e.ly, gas, model)
        load = once_per_frequency(series)
    else:
        load = gap_load_factory(h0, model)
    return RigidPanel(e.inertia, e.stiffness, load, motion="rotation")


def secant_root(f: Callable, x0, f0, x1, tol: float = 1e-13, maxiter: int = 40):
    """A root of ``f`` (real or complex) by the secant method from ``x0`` (``f(x0) = f0``,
    known) and ``x1``, to the relative step ``tol``; RuntimeError after ``maxiter`` steps."""
    if f0 == 0:
        return x0
    f1 = f(x1)
    for _ in range(maxiter):
        if f1 == 0:
            return x1
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        if abs(x2 - x1) <= tol * abs(x2):
            return x2
        x0, f0, x1, f1 = x1, f1, x2, f(x2)
    raise RuntimeError(f"the secant method did not converge from {x0!r}")


def damped_eigenfrequency(mass: float, stiffness: float, load: Callable, omega_p: float
                          ) -> complex | None:
    """The complex eigenfrequency (rad/s, ``exp(i omega t)``) of :meth:`RigidPanel.eigenfrequency
    <skfem_narrowgap.reference.rigid.RigidPanel.eigenfrequency>`, the root of ``D(omega) = K -
    omega^2 m - Z(omega)``, by the secant method from the root ``omega_p (sqrt(1 - xi_p^2) +
    i xi_p)`` of the oscillator with the loss ``xi_p = Im D(omega_p) / 2K`` at the phase
    resonance ``omega_p`` (rad/s), about 8 evaluations of the load instead of the
    continuation's 40-50; else (no convergence, a root off the first quadrant, or ``xi_p >=
    1``) by the panel's continuation. None if overdamped.

    ``mass`` in kg (kg m^2), ``stiffness`` in N/m (N m/rad), ``load(omega)`` the gap load
    ``Z`` in N/m (N m/rad) at complex ``omega``.
    """
    def d(w):
        return stiffness - w * w * mass - complex(load(w))
    xi_p = d(omega_p).imag / (2 * stiffness)
    if xi_p < 1:
        guess = omega_p * complex(math.sqrt(1 - xi_p**2), xi_p)
        try:
            root = secant_root(d, guess, d(guess), guess * (1 + 1e-3))
        except (RuntimeError, ZeroDivisionError):
            root = None
        if root is not None and root.real > 0 and root.imag > 0:
            return complex(root)
    try:
        return RigidPanel(mass, stiffness, load).eigenfrequency()
    except CriticalDampingError:
        return None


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


def phase_and_eigenvalue_table(kind: str, gas: Gas = PAPER_AIR,
                               gap_load_factory: GapLoadFactory | None = None,
                               progress: Callable[[str], None] | None = None) -> list[dict]:
    """Table I (``kind`` "translating") or II ("rotating"), the phase resonance and the
    eigenvalue only: per measured gap ``h0_mm``, ``f_phase_hz``, ``f_eig_hz`` (Hz) and
    ``xi_eig_pct`` (%, None where the mode is overdamped), the numbers of :func:`table1` and
    :func:`table2` (:class:`PhaseAndEigenvalue` of the same panels) without the amplitude
    resonance and the inviscid gap they compute too: for a costly gap load (the finite
    element gap of :func:`fe_gap_load_factory`) where only these are wanted."""
    if kind not in ("translating", "rotating"):
        raise ValueError(f"kind must be 'translating' or 'rotating', got {kind!r}")
    measured, make, label = ((TABLE_I, translating_panel, "Table I") if kind == "translating"
                             else (TABLE_II, rotating_panel, "Table II"))
    rows = []
    for i, (h0_mm, _, _) in enumerate(measured):
        if progress:
            progress(f"{label}: h0 = {h0_mm} mm ({i + 1}/{len(measured)})")
        c = PhaseAndEigenvalue()(make(h0_mm * 1e-3, Model.VISCOTHERMAL, gas,
                                      gap_load_factory)).columns
        xi = c["xi_eig"][0]
        rows.append({"h0_mm": float(h0_mm), "f_phase_hz": c["f_phase_hz"][0],
                     "f_eig_hz": c["f_eig_hz"][0],
                     "xi_eig_pct": None if xi is None else 100 * xi})
    return rows


@dataclass(frozen=True)
class ExperimentPanel:
    """Build function of a study of the rigid panels of sections 3.1 and 3.2 (series gap
    loads in ``gas``): the point's ``kind`` (``"translating"``, :func:`translating_panel`, or
    ``"rotating"``, :func:`rotating_panel`), ``h0_m`` (gap width, m) and ``model`` (default
    ``"viscothermal"``)."""

    gas: Gas = PAPER_AIR

    def __call__(self, params: Mapping) -> RigidPanel:
        """The panel of the point ``params``."""
        make = {"translating": translating_panel, "rotating": rotating_panel}.get(
            params["kind"])
        if make is None:
            raise ValueError(f"kind must be 'translating' or 'rotating', got "
                             f"{params['kind']!r}")
        return make(params["h0_m"], params.get("model", Model.VISCOTHERMAL.value), self.gas)


@dataclass(frozen=True)
class PhaseResonance:
    """Study task: the phase resonance of a :class:`~skfem_narrowgap.reference.rigid.RigidPanel`
    alone, one row with the column ``f_phase_hz`` (Hz, where ``Re D = 0``); cheaper than
    :class:`~skfem_narrowgap.study.tasks.RigidResponse` where nothing else is wanted."""

    kind = "phase_resonance"

    def request(self) -> dict:
        """The task's description for the point keys."""
        return {"kind": self.kind}

    def __call__(self, panel: RigidPanel) -> PointResult:
        """``panel.phase_resonance()`` in Hz as one table row."""
        return PointResult({"f_phase_hz": [panel.phase_resonance() / (2 * math.pi)]})


@dataclass(frozen=True)
class PhaseAndEigenvalue:
    """Study task: what the model curves draw of a
    :class:`~skfem_narrowgap.reference.rigid.RigidPanel`, the phase resonance and the
    complex eigenfrequency; the values of
    :class:`~skfem_narrowgap.study.tasks.RigidResponse`
    (:meth:`RigidPanel.phase_and_eigenvalue
    <skfem_narrowgap.reference.rigid.RigidPanel.phase_and_eigenvalue>`, the first part of
    its ``response()``) without the amplitude resonance, a third of its gap loads.

    One row: ``f_phase_hz`` (Hz, ``Re D = 0``), ``xi_phase`` (``Im D / 2K`` there), and from
    the root of ``D(omega) = 0`` (:meth:`RigidPanel.eigenfrequency
    <skfem_narrowgap.reference.rigid.RigidPanel.eigenfrequency>`, ``exp(i omega t)``)
    ``f_eig_hz`` (``|omega_e| / 2 pi``, Hz) and ``xi_eig`` (``Im omega_e / |omega_e|``), both
    None where the mode is critically damped or overdamped. Damping ratios dimensionless,
    not %.
    """

    kind = "phase_and_eigenvalue"

    def request(self) -> dict:
        """The task's description for the point keys."""
        return {"kind": self.kind}

    def __call__(self, panel: RigidPanel) -> PointResult:
        """The phase resonance and the eigenvalue of ``panel`` as one table row."""
        wp, xi_p, we = panel.phase_and_eigenvalue()
        two_pi = 2 * math.pi
        return PointResult({"f_phase_hz": [wp / two_pi], "xi_phase": [xi_p],
                            "f_eig_hz": [None if we is None else abs(we) / two_pi],
                            "xi_eig": [None if we is None else we.imag / abs(we)]})


def gap_sweep_studies(kind: str, h0_values: Iterable[float],
                      gas: Gas = PAPER_AIR) -> tuple[Study, Study]:
    """The studies of :func:`gap_sweep`: one point per gap width (``kind``, ``h0_m``,
    ``model``), the phase resonance and the eigenvalue of the viscothermal panel
    (:class:`PhaseAndEigenvalue`) and the phase resonance of the inviscid one
    (:class:`PhaseResonance`)."""
    if kind not in ("translating", "rotating"):
        raise ValueError(f"kind must be 'translating' or 'rotating', got {kind!r}")
    h0 = [float(h) for h in h0_values]
    build = ExperimentPanel(gas)

    def points(model: Model) -> list[dict]:
        return [{"kind": kind, "h0_m": h, "model": model.value} for h in h0]

    return (Study(build, points(Model.VISCOTHERMAL), PhaseAndEigenvalue(),
                  name=f"{kind} panel"),
            Study(build, points(Model.INVISCID), PhaseResonance(),
                  name=f"{kind} panel, inviscid"))


def gap_sweep(kind: str, h0_values: Iterable[float], gas: Gas = PAPER_AIR, *,
              executor: Executor | None = None) -> dict:
    """Model curves over gap width (figures 5, 6, 8, 9): ``kind`` "translating"/"rotating".

    The studies :func:`gap_sweep_studies` run by :func:`~skfem_narrowgap.study.run.run_study`,
    here or on ``executor`` (a :class:`concurrent.futures.Executor`, e.g.
    :func:`~skfem_narrowgap.study.run.process_pool`).

    Returns lists ``h0_mm``, ``f_phase_hz``, ``f_eig_hz``, ``xi_eig_pct``, ``xi_phase_pct``
    and ``f_inviscid_hz`` over ``h0_values`` (m); the eigenvalue entries are None where the
    mode is critically damped or overdamped.
    """
    h0 = [float(h) for h in h0_values]
    viscous, inviscid = (list(run_study(s, executor=executor).check().table.rows())
                         for s in gap_sweep_studies(kind, h0, gas))
    return {"h0_mm": [1e3 * h for h in h0],
            "f_phase_hz": [r["f_phase_hz"] for r in viscous],
            "f_eig_hz": [r["f_eig_hz"] for r in viscous],
            "xi_eig_pct": [None if r["xi_eig"] is None else 100 * r["xi_eig"] for r in viscous],
            "xi_phase_pct": [100 * r["xi_phase"] for r in viscous],
            "f_inviscid_hz": [r["f_phase_hz"] for r in inviscid]}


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
        return once_per_frequency(rigid.heave_load if kind == "translating"
                                  else rigid.rotation_load)

    return factory
